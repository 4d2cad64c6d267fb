#!/bin/sh
# late_failures_test.sh BIN_DIR CASES_DIR SCRATCH_DIR
#
# The case-file programs on inputs that used to fail late, after computing, or to say nothing:
# each run must either be refused up front (exit 2, the argument named, nothing written) or
# finish with every output written and the degenerate part said in summary.json and on stderr.
#   compare --T 100      euler at coarse steps goes non-finite: those rows are "diverged"
#   track --alpha 1e308  a run stopped at its first sample: the figures cannot fail the run
#   a 5000-character label: the file names derived from it are bounded
#   compare at a rest point (Van der Pol at the equilibrium of its target): detected, said,
#                        and the comparison made where the state moves
#   sweep --what boundary on a sinusoid target; sweep --dt 1e12: refused, naming the reason
#   sweep, a diverged point: its error integral up to the divergence, not inf
#   settings accepted and silently unused, each refused naming the setting and the value (or,
#   for the label, marked): a tolerance on a fixed-step scheme (case file, sweep flags, sweep
#   grid), a noise seed without noise, --threads beyond kMaxSweepThreads, a u0 outside the
#   input limits, max_steps or sensitivity_error_control on a fixed-step scheme (file, grid),
#   --rtol with a grid point whose integrators are all fixed-step; track --alpha 1e6 marks the
#   file's label "alpha = 8" as overridden, once with --newton pinv too
set -u
bin=$1
cases=$2
scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch" || exit 1
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
# expect_ok NAME PROGRAM ARGS...: exit 0 and a summary.json at out-NAME.
expect_ok() {
  name=$1
  shift
  "$bin/$@" --out "out-$name" > "$name.stdout" 2> "$name.stderr"
  status=$?
  [ $status -eq 0 ] || fail "$name: exit status $status ($(tail -c 400 "$name.stderr"))"
  [ -f "out-$name/summary.json" ] || fail "$name: no summary.json"
}
# expect_refused NAME TEXT PROGRAM ARGS...: exit 2, TEXT on stderr, nothing at out-NAME.
expect_refused() {
  name=$1 text=$2
  shift 2
  "$bin/$@" --out "out-$name" > "$name.stdout" 2> "$name.stderr"
  status=$?
  [ $status -eq 2 ] || fail "$name: exit status $status, want 2 ($(cat "$name.stderr"))"
  grep -qF -- "$text" "$name.stderr" || fail "$name: stderr '$(cat "$name.stderr")' lacks '$text'"
  [ -e "out-$name" ] && fail "$name: --out was created"
}

tanks="$cases/two_tanks.toml"
expect_ok compare_T100 compare "$tanks" --quick --T 100
grep -q '"status": "diverged"' out-compare_T100/summary.json 2>/dev/null ||
  fail "compare_T100: no work-precision row marked diverged"
grep -q 'diverged (non-finite' compare_T100.stderr || fail "compare_T100: stderr does not say diverged"
[ -f out-compare_T100/work_precision.csv ] || fail "compare_T100: no work_precision.csv"

expect_ok track_alpha track "$tanks" --alpha 1e308
grep -q '"alpha": 1e+308' out-track_alpha/summary.json 2>/dev/null ||
  grep -q '"alpha": 1e308' out-track_alpha/summary.json 2>/dev/null ||
  fail "track_alpha: alpha 1e308 not recorded"

label=$(awk 'BEGIN { for (i = 0; i < 250; i++) printf "a long label, "; }')
sed "s/^label = .*/label = \"$label\"/" "$tanks" > long_label.toml
expect_ok long_label track long_label.toml
longest=$(ls out-long_label 2>/dev/null | awk '{ if (length($0) > m) m = length($0) } END { print m }')
[ "${longest:-999}" -le 110 ] || fail "long_label: a file name of $longest characters"

cat > van_der_pol.toml <<'TOML'
# Van der Pol with an input, started at the rest point of its constant target r = 0.5:
# x = (0.5, 0) with u = 0.5, where f(x, u) = 0 and nothing moves.
label = "van der pol at rest"
[plant]
type = "expression"
states = ["x1", "x2"]
inputs = ["u1"]
f = ["x2", "mu*(1 - x1^2)*x2 - x1 + u1"]
h = ["x1"]
[plant.parameters]
mu = 1.0
[reference]
type = "constant"
value = [0.5]
[controller]
T = 1.5
[simulation]
t_final = 2.0
x0 = [0.5, 0.0]
u0 = [0.5]
TOML
expect_ok rest_point compare van_der_pol.toml --quick
summary=out-rest_point/summary.json
grep -q '"initial_point_at_rest": true' "$summary" 2>/dev/null || fail "rest_point: not detected"
grep -q '"source": "initial state with the input moved"' "$summary" 2>/dev/null ||
  fail "rest_point: the point used is not recorded"
grep -q 'is a rest point' rest_point.stderr || fail "rest_point: stderr does not say so"
python3 - "$summary" <<'PY' || fail "rest_point: every error of g is still at the floor"
import json, sys
rows = json.load(open(sys.argv[1]))["work_precision"]
sys.exit(0 if any((r["error_g"] or 0) > 1e-10 for r in rows) else 1)
PY

sine="$cases/pendulum_sine_T0.15_preview_ahead.toml"
expect_refused sweep_boundary "reference: the equilibrium analysis needs a constant target" \
  sweep "$sine" --what boundary --grid controller.T=0.5,1
expect_refused sweep_dt "--dt 1e+12" sweep "$tanks" --dt 1e12 --grid controller.alpha=1,2
grep -q 'grid field' sweep_dt.stderr && fail "sweep_dt: a grid field is blamed: $(cat sweep_dt.stderr)"

expect_ok sweep_diverged sweep "$sine" --grid controller.T=0.01 --threads 1
row=$(sed -n 2p out-sweep_diverged/sweep.csv)
case "$row" in
  0,0.01,diverged,inf*) fail "sweep_diverged: error integral inf: $row" ;;
  0,0.01,diverged,*) ;;
  *) fail "sweep_diverged: not a diverged row: $row" ;;
esac

# Settings accepted and silently unused: honoured or refused, never dropped.
alpha8="$cases/pendulum_sine_T0.2_alpha8_preview_ahead.toml"
sed 's/^\[lookahead\].*/&\nrtol = 1e-6/; /^\[lookahead\]/,/^\[/ s/^name = .*/name = "rk4"/' \
  "$alpha8" > rk4_rtol.toml
grep -q '^rtol = 1e-6' rk4_rtol.toml && grep -q '^name = "rk4"' rk4_rtol.toml ||
  fail "rk4_rtol: the test's case file was not made: $(cat rk4_rtol.toml)"
expect_refused rk4_rtol "rk4_rtol.toml:26:8: lookahead.rtol = 1e-06: not read by this case: it is read when the lookahead integrator is adaptive (and runs), and the case has \"rk4\"" track rk4_rtol.toml
sed '/^rtol = 1e-6/d' rk4_rtol.toml > rk4.toml
expect_refused sweep_rtol "--rtol: rtol = 1e+12: not read" sweep "$alpha8" --rtol 1e12 --grid controller.alpha=1,2
expect_refused sweep_atol "--atol: atol = 1e+12: not read" sweep "$alpha8" --atol 1e12 --grid controller.alpha=1,2
expect_refused grid_rtol "lookahead.rtol" sweep rk4.toml --grid lookahead.rtol=1e-6,1e-8
sed 's/^\[lookahead\].*/&\nmax_steps = 5000/' rk4.toml > rk4_max_steps.toml
expect_refused rk4_max_steps "lookahead.max_steps = 5000: not read by this case: it is read when the lookahead integrator is adaptive" \
  track rk4_max_steps.toml
sed 's/^\[lookahead\].*/&\nsensitivity_error_control = false/' rk4.toml > rk4_control.toml
expect_refused rk4_control "lookahead.sensitivity_error_control = false: not read by this case" \
  track rk4_control.toml
expect_refused grid_max_steps "lookahead.max_steps" sweep rk4.toml --grid lookahead.max_steps=10,20
# A grid over the integrators' names with --rtol: the point that runs fixed-step schemes only
# (the file's euler loop with an rk4 lookahead) is refused up front, named.
sed '/^step_count = 100/d' "$alpha8" > lookahead_steps_unset.toml
expect_refused sweep_rtol_point "Invalid grid point lookahead.integrator=rk4: --rtol: rtol = 1e-06: not read" \
  sweep lookahead_steps_unset.toml --rtol 1e-6 --grid lookahead.integrator=cvodes-bdf,rk4
expect_refused sweep_rtol_zip "Invalid grid point lookahead.integrator=euler controller.alpha=1: --rtol: rtol = 1e-06: not read" \
  sweep lookahead_steps_unset.toml --rtol 1e-6 --zip \
  --grid lookahead.integrator=cvodes-bdf,euler --grid controller.alpha=1,2
expect_refused grid_seed "Invalid grid point noise.seed=1: noise_seed = 1: not read by this case: it is read when simulation.sample_period is set" sweep "$alpha8" --grid noise.seed=1,2
expect_refused sweep_threads "--threads 1000000000" sweep "$alpha8" --threads 1000000000 \
  --grid controller.alpha=1,2
limits="$cases/pendulum_feedforward_limits.toml"
sed 's/^t_final = 35.0/t_final = 35.0\nu0 = [3.0]/' "$limits" > u0_outside.toml
expect_refused u0_outside "simulation.u0: " track u0_outside.toml
grep -qF "u0[0] = 3" u0_outside.stderr || fail "u0_outside: the value is not named: $(cat u0_outside.stderr)"
sed 's/^t_final = 35.0/t_final = 1.0/; s/^error_window = .*/error_window = [0.0, 1.0]/' "$alpha8" \
  > short_alpha8.toml
expect_ok relabelled track short_alpha8.toml --alpha 1e6
grep -qF '"label": "T = 0.2, alpha = 8, preview t+T (overridden: alpha = 1e+06)"' \
  out-relabelled/summary.json 2>/dev/null || fail "relabelled: the label states alpha = 8 unmarked"
ls out-relabelled | grep -q 'overriddenalpha1e06' ||
  fail "relabelled: the CSV name is the file label's: $(ls out-relabelled | tr '\n' ' ')"
# Overridden by a shared flag and a controller flag: marked once, with both.
expect_ok relabelled_twice track short_alpha8.toml --alpha 1e6 --newton pinv
grep -qF '"label": "T = 0.2, alpha = 8, preview t+T (overridden: alpha = 1e+06, newton = pinv)"' \
  out-relabelled_twice/summary.json 2>/dev/null ||
  fail "relabelled_twice: $(grep -o '"label": "[^"]*"' out-relabelled_twice/summary.json | head -1)"

[ $failures -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "every late failure is refused up front or its run written whole"
