#!/bin/sh
# tracking_boundary_program_test.sh BIN_DIR SCRATCH_DIR
#
# boundary on a case with a sinusoidal reference (an LTI plant written in the file, not a
# shipped case: y' = v, v' = -0.6 v + u) gives the tracking boundary: its rows in summary.json,
# tracking_boundaries.csv and the table, one crossing in T and one in alpha, both confirmed, at
# the boundary at rest of the mean target (T* = 1/(alpha - a) for the RK4 loop within the
# window's transient term: 2 %), the map and its figure; the case's values recorded.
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

cat > drag_sine.toml <<'TOML'
label = "drag sine"

[plant]
type = "lti"
A = [[0.0, 1.0], [0.0, -0.6]]
B = [[0.0], [1.0]]
C = [[1.0, 0.0]]

[reference]
type = "sinusoid"
offset = [0.2]
amplitude = [0.5]
omega = 0.9

[controller]
T = 0.2
alpha = 4.0

[loop]
name = "rk4"
step_size = 0.02

[lookahead]
name = "euler"
step_count = 20

[simulation]
t_final = 60.0

[analysis]
lyapunov_window = [20.0, 60.0]
T_range = { min = 0.1, max = 0.5, points = 9, logarithmic = false }
alpha_range = { min = 2.0, max = 8.0, points = 7, logarithmic = false }
map_T = { min = 0.1, max = 0.6, points = 6, logarithmic = false }
map_alpha = { min = 1.0, max = 8.0, points = 6, logarithmic = false }
TOML

"$bin/boundary" drag_sine.toml --quick --out out > table.txt 2> stderr.txt ||
  fail "boundary exited $? ($(cat stderr.txt))"
for file in summary.json tracking_boundaries.csv boundaries.csv tracking_map.csv; do
  [ -s "out/$file" ] || fail "out/$file missing"
done
grep -q "tracking boundary" table.txt || fail "no tracking table on stdout"
/usr/bin/python3 - out/summary.json <<'PY' || fail "summary.json's tracking rows"
import json, sys
s = json.load(open(sys.argv[1]))
rows = s["tracking_boundaries"]
assert len(rows) == 2, rows
in_T, in_alpha = rows
assert in_T["alpha"] == 4.0 and in_alpha["T"] == 0.2, (in_T, in_alpha)
assert len(in_T["T_star"]) == 1 and len(in_alpha["alpha_star"]) == 1, rows
# The boundary at rest: T* = 1/(alpha - a), alpha* = 1/T + a; the window's transient term
# (lambda_1 - rest rate, of order 1/40 1/s after the 20 s warm-up, over the rest rate's slope,
# of order 1 1/s per unit of T or alpha near the crossing) is below 2 %.
assert abs(in_T["T_star"][0] - 1 / 4.6) < 0.02 / 4.6, in_T["T_star"]
assert abs(in_alpha["alpha_star"][0] - 4.4) < 0.02 * 4.4, in_alpha["alpha_star"]
# Both stable above the crossing (T > 1/(alpha - a)).
assert in_T["crossing_directions"] == [-1] and in_alpha["crossing_directions"] == [-1]
for row in rows:
    assert all(c["confirmed"] for c in row["simulation_checks"]), row["simulation_checks"]
assert s["mean_target"] == [0.2], s["mean_target"]
assert s["lyapunov_window"] == [20.0, 60.0]
rest_T = [r for r in s["rest_boundaries"] if "alpha" in r and r["loop_integrator"] == "rk4"][0]
assert abs(rest_T["T_star"][-1] - in_T["T_star"][0]) < 0.02 / 4.6, (rest_T, in_T)
m = s["tracking_map"]
assert len(m["largest_exponent"]) == 6 and len(m["largest_exponent"][0]) == 6
PY
if [ -x "$(command -v gnuplot)" ]; then
  [ -s out/tracking_map.png ] || fail "tracking_map.png missing"
fi
# A usage error in tracking mode: exit 2, nothing written.
"$bin/boundary" drag_sine.toml --quick --T -1 --out out-bad > /dev/null 2> bad.stderr
status=$?
[ $status -eq 2 ] || fail "--T -1: exit $status, want 2"
[ -e out-bad ] && fail "--T -1: --out was created"
grep -q -- "--T\|controller.T" bad.stderr || fail "--T -1: not named ($(cat bad.stderr))"

[ $failures -eq 0 ] || exit 1
echo "tracking_boundary_program_test: all checks passed"
