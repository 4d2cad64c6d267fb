#!/bin/sh
# nmpc_case_test.sh BIN_DIR CASES_DIR SCRATCH_DIR
#
# track on the NMPC case file data/cases/nmpc_pendulum_sine.toml (controller.kind = "nmpc"):
# it runs, writes summary.json with the NMPC's options, its compute per step (as many solves
# as samples) and the box kept; a Newton-flow flag on it and boundary / compare on it exit 2
# naming the flag or the key, with nothing written.
set -u
bin=$1
cases=$2
scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
case_file=$cases/nmpc_pendulum_sine.toml

"$bin/track" "$case_file" --out "$scratch/run" > "$scratch/run.stdout" 2> "$scratch/run.stderr" \
  || fail "track exited $? ($(cat "$scratch/run.stderr"))"
python3 - "$scratch/run/summary.json" <<'PY' || fail "summary.json"
import json, sys
summary = json.load(open(sys.argv[1]))
case = summary["cases"][0]
params, metrics = case["params"], case["metrics"]
assert params["controller"] == "nmpc", params
assert params["nmpc"]["horizon_steps"] == 20, params["nmpc"]
assert summary["case_file"]["nmpc"]["hessian"] == "gauss-newton"
compute = metrics["compute"]
samples = round(params["t_final"] / params["sample_period"]) + 1
assert compute["solves"] == samples, (compute["solves"], samples)
assert sum(compute["statuses"].values()) == samples, compute["statuses"]
assert compute["median_cpu_us"] <= compute["p95_cpu_us"] <= compute["p99_cpu_us"] <= compute["max_cpu_us"]
assert metrics["input_limit_violation"] == 0.0, metrics["input_limit_violation"]
assert metrics["peak_abs_input"] <= 2.0, metrics["peak_abs_input"]
assert not metrics["diverged"]
PY
grep -q "nmpc, N = 20" "$scratch/run.stdout" || fail "track's table line"

expect_usage() {  # name, expected fragment of stderr, program and arguments
  name=$1
  words=$2
  shift 2
  "$@" --out "$scratch/$name" > "$scratch/$name.stdout" 2> "$scratch/$name.stderr"
  status=$?
  [ "$status" -eq 2 ] || fail "$name: exit status $status, expected 2"
  grep -qF -e "$words" "$scratch/$name.stderr" || fail "$name: stderr lacks '$words': $(cat "$scratch/$name.stderr")"
  [ ! -e "$scratch/$name" ] || fail "$name: wrote $scratch/$name"
}
expect_usage T_flag "--T: controller.T = 1: controller.kind = \"nmpc\" has no Newton-flow controller" \
  "$bin/track" "$case_file" --T 1
expect_usage law_flag "--law: controller.law = \"feedforward\": controller.kind = \"nmpc\"" \
  "$bin/track" "$case_file" --law feedforward
# An adaptive lookahead's name replaces the file's step_size (the old scheme's setting): the
# NMPC's own reason refuses it, with and without the key.
expect_usage adaptive_lookahead_step "lookahead.name: \"cvodes-bdf\": the NMPC's shooting intervals need a fixed-step scheme" \
  "$bin/track" "$case_file" --lookahead-integrator cvodes-bdf
sed '/^step_size = 0.01$/d' "$case_file" > "$scratch/no_step.toml"
expect_usage adaptive_lookahead "lookahead.name: \"cvodes-bdf\": the NMPC's shooting intervals need a fixed-step scheme" \
  "$bin/track" "$scratch/no_step.toml" --lookahead-integrator cvodes-bdf
expect_usage boundary "controller.kind: \"nmpc\": this program analyses the Newton-flow loop" \
  "$bin/boundary" "$case_file"
expect_usage compare "controller.kind: \"nmpc\": this program analyses the Newton-flow loop" \
  "$bin/compare" "$case_file"

[ "$failures" -eq 0 ] || exit 1
echo "nmpc case: all checks passed"
