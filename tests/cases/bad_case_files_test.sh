#!/bin/sh
# bad_case_files_test.sh BIN_DIR SCRATCH_DIR WITH_EXPRESSIONS(ON|OFF)
#
# The case-file programs on bad case files and bad flags, one per class of bad input (unknown
# key, missing key, wrong type, wrong dimension, TOML syntax, a setting the case cannot take,
# and with expression plants an undefined symbol and a division by zero): each must exit with
# status 2, print one line on stderr that starts with FILE:LINE:COLUMN of the offending value
# and names the key (or symbol), print no progress and create nothing at --out.
set -u
bin=$1
scratch=$2
expressions=$3
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch" || exit 1
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# A good case, edited per check (sed expressions applied to it).
cat > good.toml <<'TOML'
[plant]
type = "inverted-pendulum"
a = 1.0
b = 0.2

[reference]
type = "constant"
value = [0.5]

[controller]
T = 2.0
alpha = 1.0

[simulation]
t_final = 5.0
x0 = [0.0, 0.0]
TOML

# expect_bad NAME PROGRAM FILE EXPECTED_PREFIX [FLAGS...]: exit 2, stderr one line starting with
# "PROGRAM: " EXPECTED_PREFIX, nothing at ./out-NAME.
expect_bad() {
  name=$1 program=$2 file=$3 prefix=$4
  shift 4
  "$bin/$program" "$file" --out "out-$name" "$@" > "$name.stdout" 2> "$name.stderr"
  status=$?
  [ $status -eq 2 ] || fail "$name: exit status $status, want 2 ($(cat "$name.stderr"))"
  [ -e "out-$name" ] && fail "$name: --out was created"
  grep -q '^\[' "$name.stderr" && fail "$name: progress printed before the error"
  [ "$(wc -l < "$name.stderr")" -eq 1 ] || fail "$name: stderr is not one line"
  case "$(cat "$name.stderr")" in
    "$program: $prefix"*) ;;
    *) fail "$name: stderr '$(cat "$name.stderr")' does not start with '$program: $prefix'" ;;
  esac
}

# bad NAME SED_EXPRESSION: good.toml edited into NAME.toml.
bad() { sed "$2" good.toml > "$1.toml"; }

"$bin/track" good.toml --out out-good > /dev/null 2>&1 || fail "good: track failed on the good file"
[ -f out-good/summary.json ] || fail "good: no summary.json"

bad unknown_key 's/^alpha = 1.0/alhpa = 1.0/'
expect_bad unknown_key track unknown_key.toml "unknown_key.toml:12:1: controller.alhpa: unknown key"
bad missing_key '/^T = 2.0/d'
expect_bad missing_key track missing_key.toml "missing_key.toml:10:1: controller.T: missing required key"
bad wrong_type 's/^T = 2.0/T = "2"/'
expect_bad wrong_type track wrong_type.toml "wrong_type.toml:11:5: controller.T = \"2\": must be a number > 0"
bad wrong_dimension 's/^x0 = .*/x0 = [0.0, 0.0, 0.0]/'
expect_bad wrong_dimension boundary wrong_dimension.toml "wrong_dimension.toml:16:6: simulation.x0 = [0, 0, 0]: wrong dimension: 3 entries; must be 2"
bad syntax 's/^a = 1.0/a = = 1.0/'
expect_bad syntax compare syntax.toml "syntax.toml:3:"
bad bad_name 's/^type = "inverted-pendulum"/type = "pendulum"/'
expect_bad bad_name track bad_name.toml "bad_name.toml:2:8: plant.type: \"pendulum\" is not one of"
bad analytic_pendulum 's/^alpha = 1.0/derivative_method = "analytic"/'
expect_bad analytic_pendulum track analytic_pendulum.toml "analytic_pendulum.toml:12:21: controller.derivative_method"
# A varying target gets boundary's tracking analysis (tracking_boundary_program_test.sh); its
# window must lie in the run.
bad varying_window 's/^type = "constant"/type = "ramp"\nslope = [1.0]/; s/^value = /offset = /; $a [analysis]\nlyapunov_window = [1.0, 1e9]'
expect_bad varying_window boundary varying_window.toml "varying_window.toml:19:19: analysis.lyapunov_window: must be inside [0, t_final = 5]"
expect_bad missing_file track no-such-file.toml "no-such-file.toml: cannot read"
# Input limits: only a regular file within the size limit is read (/dev/zero was read until
# bad_alloc; a directory read as an empty file), a (T, alpha) map within its points.
expect_bad dev_zero track /dev/zero "/dev/zero: not a regular file"
[ -x "$bin/sweep" ] &&
  expect_bad dev_zero_sweep sweep /dev/zero "/dev/zero: not a regular file" --grid controller.T=1,2
mkdir -p directory.toml
expect_bad directory boundary directory.toml "directory.toml: a directory, not a case file"
{ cat good.toml; printf '#'; head -c 1048576 /dev/zero | tr '\0' ' '; echo; } > large.toml
expect_bad large compare large.toml "large.toml: the case file is larger than the limit of 1048576 bytes"
{ cat good.toml; printf '[analysis]\nmap_T = { min = 0.1, max = 1, points = 100000 }\nmap_alpha = { min = 0.1, max = 1, points = 100000 }\n'; } > large_map.toml
expect_bad large_map boundary large_map.toml "large_map.toml:19:13: analysis.map_alpha: the (T, alpha) map would have 100000 x 100000 points; the limit is 1000000"
{ cat good.toml; printf '[analysis]\nlyapunov_window = [1.0, 9.0]\n'; } > lyapunov_late.toml
expect_bad lyapunov_late track lyapunov_late.toml "lyapunov_late.toml:18:19: analysis.lyapunov_window: must be inside [0, t_final = 5]"
{ cat good.toml; printf '[analysis]\nfloquet = "yes"\n'; } > floquet_value.toml
expect_bad floquet_value track floquet_value.toml "floquet_value.toml:18:11: analysis.floquet: is \"yes\"; must be \"loop\" or \"continuous\""
{ cat good.toml; printf '[analysis]\nfloquet = "loop"\n'; } > floquet_constant.toml
expect_bad floquet_constant track floquet_constant.toml "floquet_constant.toml:18:11: analysis.floquet: Invalid ComputeFloquetMultipliers: reference = constant"
# Flags over the file: named, never ignored.
expect_bad flag_T track good.toml "Invalid command line: --T" --T 0
expect_bad flag_analytic track good.toml "Invalid command line: --sensitivity analytic" --sensitivity analytic
expect_bad flag_preview boundary good.toml "Invalid command line: --preview" --preview t
expect_bad flag_quick track good.toml "Invalid command line: --quick" --quick
# The controller variants: bad [controller] keys at their position, flags checked
# against the file's keys, and boundary refusing what its analysis does not model.
bad bad_law 's/^alpha = 1.0/alpha = 1.0\nlaw = "enhanced"/'
expect_bad bad_law track bad_law.toml "bad_law.toml:13:7: controller.law = \"enhanced\": must be one of paper, feedforward"
bad damping_with_lu 's/^alpha = 1.0/alpha = 1.0\nnewton_damping = 0.1/'
expect_bad damping_with_lu track damping_with_lu.toml "damping_with_lu.toml:13:18: controller.newton_damping = 0.1: not read by this case: it is read when controller.newton = \"damped\", and the case has \"lu\""
bad bad_box 's/^alpha = 1.0/alpha = 1.0\n[controller.input_limits]\nlower = 1\nupper = -1/'
expect_bad bad_box compare bad_box.toml "bad_box.toml:15:9: controller.input_limits.upper: upper[0] = -1 must be > lower[0] = 1"
bad damped 's/^alpha = 1.0/alpha = 1.0\nnewton = "damped"\nnewton_damping = 0.1/'
"$bin/track" damped.toml --out out-damped --newton-damping 0.05 > /dev/null 2>&1 ||
  fail "damped: --newton-damping over a file's newton = \"damped\" was refused"
grep -q '"newton_damping": 0.05' out-damped/summary.json 2>/dev/null ||
  fail "damped: the flag's damping is not in the summary"
expect_bad newton_over_damping track damped.toml "Invalid command line: damped.toml:14:18: controller.newton_damping = 0.1: not read by this case: it is read when controller.newton = \"damped\", and the case has \"lu\" (from --newton)" --newton lu
expect_bad cutoff_with_damped track damped.toml "Invalid command line: --newton-cutoff: controller.newton_cutoff = 0.1: not read by this case: it is read when controller.newton = \"pinv\", and the case has \"damped\" (from damped.toml:13:10)" --newton-cutoff 0.1
expect_bad damping_over_default_lu track good.toml "Invalid command line: --newton-damping: controller.newton_damping = 0.1: not read by this case: it is read when controller.newton = \"damped\", and the case has \"lu\"; drop it" --newton-damping 0.1
expect_bad flag_gamma_without_limits track good.toml "Invalid command line: --barrier-gamma: controller.input_limits.gamma = 5: not read by this case: it is read when the case has input limits, and the case has no input limits" --barrier-gamma 5
bad feedforward 's/^alpha = 1.0/alpha = 1.0\nlaw = "feedforward"/'
expect_bad boundary_feedforward boundary feedforward.toml "feedforward.toml:13:7: controller.law: feedforward: boundary's stability analysis"
expect_bad boundary_law_flag boundary good.toml "Invalid command line: --law feedforward: boundary's stability analysis" --law feedforward
expect_bad boundary_limits_flag boundary good.toml "Invalid command line: --input-limits 3: boundary's stability analysis" --input-limits 3
expect_bad bad_law_flag track good.toml "Invalid command line: --law" --law x
"$bin/track" --out out-no-case > no_case.stdout 2> no_case.stderr
[ $? -eq 2 ] || fail "no_case: a missing CASE.toml is not a usage error"
[ -e out-no-case ] && fail "no_case: --out was created"

# A memoryless plant: track runs the flow; boundary and compare need a state and a lookahead.
cat > memoryless.toml <<'TOML'
[plant]
type = "memoryless-cubic"
c = 1.0

[reference]
type = "constant"
value = [2.0]

[controller]
alpha = 5.0

[simulation]
t_final = 4.0
TOML
"$bin/track" memoryless.toml --out out-memoryless > /dev/null 2>&1 ||
  fail "memoryless: track failed on the memoryless file"
grep -q '"limsup_error"' out-memoryless/summary.json 2>/dev/null ||
  fail "memoryless: no limsup_error in the summary"
expect_bad memoryless_boundary boundary memoryless.toml "memoryless.toml:2:8: plant.type: boundary needs a plant with state"
expect_bad memoryless_T track memoryless.toml "Invalid command line: --T" --T 1
expect_bad memoryless_law track memoryless.toml "Invalid command line: --law: controller.law = \"feedforward\": a memoryless plant" --law feedforward

if [ "$expressions" = ON ]; then
  cat > expression.toml <<'TOML'
[plant]
type = "expression"
states = ["x1", "x2"]
inputs = ["u1"]
f = ["x2", "a*sin(x1) - b*x2 + u1"]
h = ["x1"]
[plant.parameters]
a = 1.0
b = 0.2

[reference]
type = "constant"
value = [0.5]

[controller]
T = 2.0

[simulation]
t_final = 2.0
TOML
  "$bin/track" expression.toml --out out-expression > /dev/null 2>&1 ||
    fail "expression: track failed on the good expression file"
  sed 's/- b\*x2/- w*x2/' expression.toml > undefined_symbol.toml
  expect_bad undefined_symbol track undefined_symbol.toml "undefined_symbol.toml:5:12: plant.f[1]:"
  grep -q "'w'" undefined_symbol.stderr || fail "undefined_symbol: the symbol w is not named"
  sed 's/^h = .*/h = ["x1\/(x2 - x2)"]/' expression.toml > zero_division.toml
  expect_bad zero_division compare zero_division.toml "zero_division.toml:6:6: plant.h[0]:"
  # Input limits of expression plants: the nesting (10,000 deep crashed with a stack overflow,
  # exit 139), the dimension; a subnormal parameter is used as given ("floating point
  # underflow." before), a number in the text beyond the normal doubles is refused.
  deep=$(awk 'BEGIN { for (i = 0; i < 10000; i++) printf "("; printf "u1"; for (i = 0; i < 10000; i++) printf ")" }')
  sed "s/^f = .*/f = [\"x2\", \"$deep\"]/" expression.toml > deep.toml
  for program in track boundary compare; do
    expect_bad "deep_$program" "$program" deep.toml "deep.toml:5:12: plant.f[1]: Invalid expression plant: f[1] = "
    grep -q "nested 10000 deep (brackets and unary signs); the limit is 100" "deep_$program.stderr" ||
      fail "deep_$program: the depth and its limit are not named"
  done
  [ -x "$bin/sweep" ] &&
    expect_bad deep_sweep sweep deep.toml "deep.toml:5:12: plant.f[1]:" --grid controller.T=1,2
  states=$(awk 'BEGIN { for (i = 0; i <= 1000; i++) printf "%s\"x%d\"", (i ? ", " : ""), i }')
  rates=$(awk 'BEGIN { for (i = 0; i <= 1000; i++) printf "%s\"u1 - x%d\"", (i ? ", " : ""), i }')
  sed "s/^states = .*/states = [$states]/; s/^f = .*/f = [$rates]/; s/^h = .*/h = [\"x0\"]/" expression.toml > many_states.toml
  expect_bad many_states track many_states.toml "many_states.toml:3:10: plant.states: Invalid expression plant: states: has 1001 entries; the limit is 1000"
  sed 's/^a = 1.0/a = 1e-320/' expression.toml > subnormal.toml
  "$bin/track" subnormal.toml --out out-subnormal > subnormal.stdout 2> subnormal.stderr ||
    fail "subnormal: a subnormal parameter was refused ($(cat subnormal.stderr))"
  sed 's/- b\*x2/- 1e-320*x2/' expression.toml > subnormal_text.toml
  expect_bad subnormal_text track subnormal_text.toml "subnormal_text.toml:5:12: plant.f[1]:"
  grep -q "below the normal doubles" subnormal_text.stderr ||
    fail "subnormal_text: the number is not named as below the normal doubles"
  # The evaluator key: an unknown one refused by name; "compiled" without a compiler refused
  # by name (never the tape instead); "compiled" with one tracks exactly as the tape does. Its
  # shared objects are cached here, not in the home directory.
  export XDG_CACHE_HOME="$PWD/xdg-cache"
  sed 's/^h = .*/h = ["x1"]\nevaluator = "bogus"/' expression.toml > bad_evaluator.toml
  expect_bad bad_evaluator track bad_evaluator.toml "bad_evaluator.toml:7:13: plant.evaluator: Invalid expression plant: evaluator: unknown evaluator 'bogus'"
  sed 's/^h = .*/h = ["x1"]\nevaluator = "compiled"/' expression.toml > compiled.toml
  export LOOKAHEAD_CC=/nonexistent/cc
  expect_bad no_compiler track compiled.toml "compiled.toml:7:13: plant.evaluator: Invalid expression plant: evaluator: compiled: LOOKAHEAD_CC='/nonexistent/cc' cannot be run"
  unset LOOKAHEAD_CC
  "$bin/track" compiled.toml --out out-compiled > compiled.stdout 2> compiled.stderr ||
    fail "compiled: track failed with the evaluator compiled ($(cat compiled.stderr))"
  cmp -s out-expression/expression.csv out-compiled/compiled.csv ||
    fail "compiled: the trajectory (compiled.csv) differs from the tape's (expression.csv)"
  sed 's/^value = .*/value = [0.5]\ntype_ = 1/' expression.toml > unknown_reference_key.toml
  expect_bad unknown_reference_key track unknown_reference_key.toml "unknown_reference_key.toml:14:1: reference.type_: unknown key"
fi

[ $failures -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "every bad case file and flag was refused with its position"
