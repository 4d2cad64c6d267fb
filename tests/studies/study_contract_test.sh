#!/bin/sh
# study_contract_test.sh BIN_DIR SCRATCH_DIR
#
# The study executables against the inputs new users broke: each check
# runs a study as a user would and fails (exit 1, naming the check) when a setting is not
# honoured, a usage error is found after output exists, outputs mix or stay stale, or a signal
# leaves temporaries or an orphaned child.
set -u
bin=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch" || exit 1
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect_usage_error NAME STUDY ARGS...: exit status 2, one line on stderr naming something,
# no progress printed, and nothing at all under ./out-NAME (not even the directory).
expect_usage_error() {
  name=$1
  shift
  study=$1
  shift
  "$bin/$study" --out "out-$name" "$@" > "$name.stdout" 2> "$name.stderr"
  status=$?
  [ $status -eq 2 ] || fail "$name: exit status $status, want 2 ($(cat "$name.stderr"))"
  [ -e "out-$name" ] && fail "$name: --out was created"
  grep -q '^\[' "$name.stderr" && fail "$name: progress printed before the usage error"
  [ "$(wc -l < "$name.stderr")" -eq 1 ] || fail "$name: stderr is not one line"
  ls -a | grep -q "\.out-$name\." && fail "$name: temporaries left beside --out"
}

# expect_in FILE TEXT NAME
expect_in() {
  grep -q -- "$2" "$1" || fail "$3: '$2' not in $1 ($(head -c 300 "$1"))"
}

# Item 1: --dt longer than the recording step is taken (it was ignored), and recorded.
"$bin/pendulum_sine" --quick --T 0.2 --alpha 8 --preview t --dt 0.05 --out dt > /dev/null 2>&1 ||
  fail "dt: pendulum_sine --dt 0.05 failed"
expect_in dt/summary.json '"dt": 0.05' "dt"
expect_in dt/summary.json '"output_step": 0.05' "dt"
sed -n 3p dt/T0.2_alpha8_previewt.csv | grep -q '^0.05,' || fail "dt: second CSV row is not t = 0.05"
expect_usage_error dt_longer_than_run pendulum_sine --quick --dt 100
expect_in dt_longer_than_run.stderr "--dt 100" "dt_longer_than_run"

# Item 9: usage errors before any output, naming the flag typed.
expect_usage_error analytic_pendulum pendulum_sine --quick --sensitivity analytic
expect_in analytic_pendulum.stderr "--sensitivity analytic" "analytic_pendulum"
expect_usage_error analytic_boundary stability_boundary --quick --sensitivity analytic
expect_in analytic_boundary.stderr "--sensitivity analytic" "analytic_boundary"
expect_usage_error analytic_comparison integrator_comparison --quick --sensitivity analytic
expect_in analytic_comparison.stderr "--sensitivity analytic" "analytic_comparison"
expect_usage_error memoryless_dt16 memoryless --dt 16
expect_in memoryless_dt16.stderr "--dt" "memoryless_dt16"
expect_usage_error adaptive_loop_dt pendulum_constant --quick --loop-integrator cvodes-bdf --dt 0.05
expect_in adaptive_loop_dt.stderr "--dt: dt = 0.05: not read by this case: it is read when the loop is fixed-step or sampled-data, and the case has loop \"cvodes-bdf\" without a sample period (from --loop-integrator)" "adaptive_loop_dt"
# --rtol / --atol with only fixed-step integrators would change nothing: refused, not ignored.
expect_usage_error rtol_fixed_step pendulum_constant --quick --rtol 1e-8
expect_in rtol_fixed_step.stderr "--rtol: rtol = 1e-08: not read" "rtol_fixed_step"
expect_usage_error atol_fixed_step position_ramp --quick --atol 1e-9
expect_in atol_fixed_step.stderr "--atol: atol = 1e-09: not read" "atol_fixed_step"
expect_usage_error adaptive_steps position_ramp --quick --lookahead-integrator cvodes-bdf \
  --lookahead-steps 5
expect_in adaptive_steps.stderr "--lookahead-steps: lookahead.step_count = 5: not read by this case" "adaptive_steps"

# Item 10: NaN and friends in study-specific flags.
expect_usage_error agreement_nan integrator_comparison --quick --reference-agreement nan
if [ -x "$bin/performance" ]; then
  expect_usage_error min_time_nan performance --quick --min-time nan
fi
expect_usage_error leader_speed_hex platoon --quick --leader-speed 0x1

# Item 11: sizes range-checked before use.
expect_usage_error tiny_dt pendulum_sine --quick --dt 1e-12
expect_usage_error memoryless_tiny_dt memoryless --quick --dt 1e-12
expect_usage_error huge_steps pendulum_sine --quick --lookahead-steps 2000000000
expect_usage_error huge_platoon platoon --robots 2147483647
expect_usage_error run_all_no_jobs run_all --quick --jobs 0
expect_in run_all_no_jobs.stderr "--jobs" "run_all_no_jobs"

# Item 13: seeds and convergence_table.
expect_usage_error seed_negative platoon --quick --seed -1
expect_usage_error seed_empty platoon --quick --seed ""
expect_usage_error table_a0 convergence_table --a 0
# Settings accepted and silently unused: refused, naming the flag and its value.
expect_usage_error platoon_rtol platoon --quick --rtol 1e-6
expect_in platoon_rtol.stderr "--rtol: rtol = 1e-06: not read" "platoon_rtol"
expect_usage_error platoon_atol platoon --quick --atol 1e-6
expect_in platoon_atol.stderr "--atol: atol = 1e-06: not read" "platoon_atol"
expect_usage_error platoon_dt platoon --quick --dt 1e12
expect_in platoon_dt.stderr "--dt 1e+12" "platoon_dt"
expect_usage_error seed_unused pendulum_sine --quick --seed 0
expect_in seed_unused.stderr "--seed 0" "seed_unused"
"$bin/convergence_table" --quick --out table > table.stdout 2> table.stderr ||
  fail "table: convergence_table --quick --out failed ($(cat table.stderr))"
[ -f table/summary.json ] || fail "table: no summary.json"
grep -qi 'nan\|inf' table.stdout && fail "table: nan or inf printed"

# Item 12: a case that stops at its start is diverged with its reason, figures rendered.
"$bin/position_sine" --quick --T 1e-300 --out stop > stop.stdout 2> stop.stderr
status=$?
[ $status -eq 0 ] || fail "stop: position_sine --T 1e-300 exit status $status ($(cat stop.stderr))"
expect_in stop/summary.json '"diverged": true' "stop"
for figure in position_sine position_sine_input_rate position_sine_error; do
  [ -f "stop/$figure.png" ] || fail "stop: $figure.png not rendered"
done

# Item 6: exactly this run's outputs, each listed in summary.json: a rerun with fewer cases
# leaves none of the earlier run's files.
"$bin/pendulum_constant" --quick --out stale > /dev/null 2>&1 || fail "stale: first run failed"
first_files=$(ls stale | wc -l)
"$bin/pendulum_constant" --quick --T 2 --alpha 1 --out stale > /dev/null 2>&1 ||
  fail "stale: second run failed"
[ "$(ls stale | wc -l)" -lt "$first_files" ] || fail "stale: an earlier run's files survived"
for file in $(ls stale); do
  grep -q "\"$file\"" stale/summary.json || fail "stale: $file not listed in summary.json"
done
# A file of the user's put into an earlier output: the folder is no longer ours, it is kept.
echo mine > stale/mine.txt
"$bin/pendulum_constant" --quick --out stale > /dev/null 2> stale_mine.stderr
status=$?
[ $status -eq 2 ] || fail "stale_mine: exit status $status, want 2"
expect_in stale_mine.stderr "mine.txt, which its summary.json does not list" "stale_mine"
[ -e stale/mine.txt ] || fail "stale_mine: the user's file was deleted"
rm -f stale/mine.txt
"$bin/pendulum_constant" --quick --out stale > /dev/null 2>&1 || fail "stale: third run failed"

# Items 5 and 7: a concurrent run is refused; SIGTERM and SIGINT leave the previous outputs
# whole and no temporaries. The slow run: a million lookahead steps per prediction.
cp stale/summary.json before.json
"$bin/pendulum_constant" --lookahead-steps 1000000 --out stale > /dev/null 2> slow.stderr &
slow=$!
sleep 1
"$bin/pendulum_constant" --quick --out stale > /dev/null 2> second.stderr
status=$?
[ $status -eq 2 ] || fail "concurrent: second run exit status $status, want 2"
expect_in second.stderr "another run (pid $slow)" "concurrent"
kill -TERM $slow
wait $slow
status=$?
[ $status -eq 143 ] || fail "sigterm: exit status $status, want 143"
cmp -s before.json stale/summary.json || fail "sigterm: the previous summary.json changed"
ls -a | grep -q '^\.stale\.' && fail "sigterm: temporaries or lock left beside --out"
"$bin/pendulum_constant" --lookahead-steps 1000000 --out stale > /dev/null 2>&1 &
slow=$!
sleep 1
kill -INT $slow
wait $slow
status=$?
[ $status -eq 130 ] || fail "sigint: exit status $status, want 130"
ls -a | grep -q '^\.stale\.' && fail "sigint: temporaries or lock left beside --out"

# Item 8: run_all forwards the signal to its study and waits for it (the full
# stability_boundary study takes far longer than the second before the signal).
"$bin/run_all" --studies stability_boundary --bin-dir "$bin" --out all > /dev/null 2> all.stderr &
driver=$!
sleep 2
kill -TERM $driver
wait $driver
status=$?
[ $status -eq 143 ] || fail "run_all: exit status $status, want 143 ($(cat all.stderr))"
expect_in all.stderr "stability_boundary was stopped" "run_all"
pgrep -f "$bin/stability_boundary --out all" > /dev/null && fail "run_all: the study was orphaned"
ls -a all 2>/dev/null | grep -q 'staging\|lock\|stdout.tmp' && fail "run_all: temporaries left"
[ -e all/stability_boundary ] && fail "run_all: the stopped study's outputs appeared"

# The controller variants' flags, honoured (recorded in summary.json) or refused.
"$bin/pendulum_sine" --quick --T 0.2 --alpha 8 --preview t+T --law feedforward --newton pinv \
  --input-limits 2 --barrier-gamma 50 --out variants_flags > /dev/null 2>&1 ||
  fail "variants_flags: pendulum_sine with --law, --newton, --input-limits failed"
expect_in variants_flags/summary.json '"law": "feedforward"' "variants_flags"
expect_in variants_flags/summary.json '"newton": "pinv"' "variants_flags"
expect_in variants_flags/summary.json '"input_limits": "box \[-2, 2\], gamma = 50"' "variants_flags"
expect_usage_error damping_with_lu pendulum_sine --quick --newton-damping 0.1
expect_in damping_with_lu.stderr "--newton-damping" "damping_with_lu"
expect_usage_error cutoff_with_damped pendulum_sine --quick --newton damped --newton-cutoff 0.5
expect_in cutoff_with_damped.stderr "--newton-cutoff" "cutoff_with_damped"
expect_usage_error bad_law pendulum_sine --quick --law enhanced
expect_in bad_law.stderr "--law" "bad_law"
expect_usage_error limits_per_input pendulum_sine --quick --input-limits 1,2
expect_in limits_per_input.stderr "--input-limits" "limits_per_input"
expect_usage_error limits_junk pendulum_sine --quick --input-limits 2:1
expect_in limits_junk.stderr "--input-limits" "limits_junk"
expect_usage_error gamma_without_limits pendulum_constant --quick --barrier-gamma 5
expect_in gamma_without_limits.stderr "--barrier-gamma" "gamma_without_limits"
expect_usage_error law_memoryless memoryless --law feedforward
expect_in law_memoryless.stderr "--law: controller.law = \"feedforward\": a memoryless plant" "law_memoryless"
expect_usage_error law_platoon platoon --quick --newton damped
expect_in law_platoon.stderr "--newton: controller.newton = \"damped\": platoon runs no case" "law_platoon"
expect_usage_error law_variants variants --quick --law paper
expect_in law_variants.stderr "--law" "law_variants"

# --out a folder that is not ours: important.txt beside a summary.json that is not this
# program's ("{}", not JSON, another program's): exit 2 naming --out, the folder as it was,
# before anything is computed. Every program with --out, by the one mechanism.
cat > case.toml <<'TOML'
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
t_final = 1.0
x0 = [0.0, 0.0]
TOML
"$bin/position_ramp" --quick --T 1 --out theirs > /dev/null 2>&1 || fail "theirs: position_ramp failed"
cp theirs/summary.json theirs.json
# program_args PROGRAM: the arguments a program needs besides --out.
program_args() {
  case $1 in
    track | boundary | compare) echo "case.toml" ;;
    sweep) echo "case.toml --grid controller.T=1,2" ;;
    *) echo "--quick" ;;
  esac
}
for program in position_ramp position_sine pendulum_constant pendulum_sine platoon memoryless \
               stability_boundary integrator_comparison robustness variants convergence_table \
               performance track boundary compare sweep; do
  [ -x "$bin/$program" ] || continue
  n=0
  for summary in '{}' 'not json' theirs; do
    n=$((n + 1))
    dir="foreign-$program-$n"
    mkdir "$dir"
    echo mine > "$dir/important.txt"
    if [ "$summary" = theirs ]; then cp theirs.json "$dir/summary.json"; else printf '%s' "$summary" > "$dir/summary.json"; fi
    cp "$dir/summary.json" "$dir.expected"
    # shellcheck disable=SC2046
    "$bin/$program" $(program_args $program) --out "$dir" > "$dir.stdout" 2> "$dir.stderr"
    status=$?
    [ $status -eq 2 ] || fail "$dir ($summary): exit status $status, want 2 ($(cat "$dir.stderr"))"
    expect_in "$dir.stderr" "Invalid output directory: --out = .*/$dir; must be new, empty or the output of an earlier run of $program" "$dir"
    grep -q '^\[' "$dir.stderr" && fail "$dir: progress printed before the refusal"
    [ "$(cat "$dir/important.txt" 2>/dev/null)" = mine ] || fail "$dir: important.txt is gone"
    cmp -s "$dir/summary.json" "$dir.expected" || fail "$dir: summary.json changed"
    [ "$(ls -A "$dir" | wc -l)" -eq 2 ] || fail "$dir: the folder changed ($(ls -A "$dir"))"
    ls -a | grep -q "^\.$dir\." && fail "$dir: lock or staging left beside it"
  done
  # An empty --out, and an empty value after "=", are refused naming the flag.
  # shellcheck disable=SC2046
  "$bin/$program" $(program_args $program) --out "" > /dev/null 2> "empty-$program.stderr"
  status=$?
  [ $status -eq 2 ] || fail "empty --out: $program exit status $status, want 2 ($(cat "empty-$program.stderr"))"
  expect_in "empty-$program.stderr" "--out: empty value" "empty --out $program"
done
expect_usage_error empty_after_equals pendulum_sine --quick --loop-integrator=
expect_in empty_after_equals.stderr "--loop-integrator: loop.name = \"\": must be one of euler" "empty_after_equals"
expect_usage_error empty_after_equals_first pendulum_sine --loop-integrator= --quick
expect_in empty_after_equals_first.stderr "--loop-integrator: loop.name = \"\": must be one of" "empty_after_equals_first"

# A symbolic link as --out is followed: the outputs land in the directory it names, the link
# stays (it was replaced by a real folder, its target left empty).
mkdir linked_target
ln -s linked_target linked
"$bin/pendulum_constant" --quick --T 2 --alpha 1 --out linked > /dev/null 2> linked.stderr ||
  fail "linked: pendulum_constant --out LINK failed ($(cat linked.stderr))"
[ -L linked ] || fail "linked: the symbolic link was replaced"
[ -f linked_target/summary.json ] || fail "linked: nothing written into the link's target"
"$bin/pendulum_constant" --quick --T 2 --alpha 1 --out linked > /dev/null 2>&1 ||
  fail "linked: a rerun into the link failed"
[ -L linked ] && [ -f linked_target/summary.json ] || fail "linked: the rerun replaced the link"
ln -s nowhere dangling
"$bin/pendulum_constant" --quick --out dangling > /dev/null 2> dangling.stderr
status=$?
[ $status -eq 2 ] || fail "dangling: exit status $status, want 2"
expect_in dangling.stderr "--out = .*dangling; must be a directory or a symbolic link to one" "dangling"
[ -L dangling ] && [ ! -e nowhere ] || fail "dangling: the link or its target changed"

# SIGKILL to run_all (no handler can forward it): its study dies with it (it was left running,
# reparented, holding the lock, and wrote its folder later), and an immediate rerun is not
# refused by the dead study's lock.
"$bin/run_all" --studies stability_boundary --bin-dir "$bin" --out killed > /dev/null 2>&1 &
driver=$!
sleep 2
pgrep -f "$bin/stability_boundary --out killed" > /dev/null || fail "killed: the study did not start"
kill -KILL $driver
wait $driver
waited=0
while pgrep -f "$bin/stability_boundary --out killed" > /dev/null && [ $waited -lt 20 ]; do
  sleep 0.1
  waited=$((waited + 1))
done
# A zombie (state Z) waiting for init to reap it has stopped: only a live one counts.
for pid in $(pgrep -f "$bin/stability_boundary --out killed"); do
  state=$(sed 's/.*) //' "/proc/$pid/stat" 2>/dev/null | cut -c1)
  [ "$state" = Z ] || [ -z "$state" ] || fail "killed: the study outlived run_all by 2 s (pid $pid)"
done
"$bin/stability_boundary" --quick --T 1 --out killed/stability_boundary > /dev/null 2> rerun.stderr ||
  fail "killed: the rerun was refused ($(cat rerun.stderr))"
ls -a killed | grep -q 'staging\|lock' && fail "killed: the dead study's lock or staging left"

# run_all: a --paper-values file that is missing is a usage error before any study runs.
"$bin/run_all" --studies position_ramp --bin-dir "$bin" --paper-values missing.csv --out paper \
  > /dev/null 2> paper.stderr
status=$?
[ $status -eq 2 ] || fail "paper: exit status $status, want 2"
expect_in paper.stderr "--paper-values missing.csv" "paper"
grep -q '^\[run_all\]' paper.stderr && fail "paper: a study ran before the refusal"
[ -e paper ] && fail "paper: --out was created"

if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
