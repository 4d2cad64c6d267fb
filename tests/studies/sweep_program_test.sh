#!/bin/sh
# sweep_program_test.sh MODE SWEEP CASE_DIR WORK_DIR [MPIRUN]
# The sweep program on a paper case file, outputs compared byte for byte:
#   threads      --threads 1 and --threads 2 write the same sweep.csv
#   mpi          mpirun --oversubscribe -np 2 writes the 1-process sweep.csv
#   kill_resume  killed (SIGKILL) mid-sweep, the same command again computes only the missing
#                points and writes the uninterrupted sweep.csv; the checkpoint is then removed
#   tampered     a checkpoint row edited to a plausible wrong number (its checksum no longer
#                matching) is refused on resume: exit 2 naming the file and the line, the
#                checkpoint left as it was, no output written
#   bad_grid     bad grid specs exit 2 naming the field, with nothing written; a checkpoint of
#                another grid is refused (exit 2)
#   law          --law feedforward is applied to every point (recorded, every row changed);
#                --newton-damping over the file's lu step is refused
# OpenMPI refuses root without --allow-run-as-root: the test sets its environment variables.
set -eu
mode=$1
sweep=$2
cases=$3
work=$4
mpirun=${5:-}
rm -rf "$work"
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fail() { echo "FAIL: $*" >&2; exit 1; }
case_file="$cases/pendulum_sine_T0.2_alpha8_preview_ahead.toml"
grid="--grid controller.T=lin:0.15:0.6:4 --grid controller.alpha=4,8,20"

case "$mode" in
threads)
  "$sweep" "$case_file" $grid --threads 1 --out "$work/one" > /dev/null 2>&1
  "$sweep" "$case_file" $grid --threads 2 --out "$work/two" > /dev/null 2>&1
  cmp "$work/one/sweep.csv" "$work/two/sweep.csv" || fail "1 and 2 threads differ"
  [ "$(wc -l < "$work/one/sweep.csv")" -eq 13 ] || fail "expected 12 rows"
  [ -e "$work/one/sweep.png" ] || fail "no figure of the 2-D grid"
  [ ! -e "$work/one.checkpoint" ] || fail "checkpoint left behind"
  ;;
mpi)
  "$sweep" "$case_file" $grid --threads 1 --out "$work/one" > /dev/null 2>&1
  "$mpirun" --oversubscribe -np 2 "$sweep" "$case_file" $grid --threads 1 --out "$work/two" \
    > "$work/two.stdout" 2> "$work/two.stderr" || fail "mpirun failed: $(cat "$work/two.stderr")"
  grep -q '"ranks": 2' "$work/two/summary.json" || fail "not 2 ranks"
  cmp "$work/one/sweep.csv" "$work/two/sweep.csv" || fail "1 rank and 2 ranks differ"
  ;;
kill_resume)
  # 800 lookahead steps: about 0.05 s per point, so that the kill lands mid-sweep.
  slow="--lookahead-steps 800 --threads 1"
  "$sweep" "$case_file" $grid $slow --out "$work/whole" > /dev/null 2>&1
  "$sweep" "$case_file" $grid $slow --out "$work/resumed" > /dev/null 2>&1 &
  pid=$!
  i=0
  while [ "$(cat "$work/resumed.checkpoint" 2>/dev/null | wc -l)" -lt 5 ]; do
    i=$((i + 1)); [ $i -lt 600 ] || fail "no checkpoint rows after 60 s"; sleep 0.1
  done
  kill -KILL $pid
  wait $pid 2>/dev/null || true
  [ ! -e "$work/resumed/sweep.csv" ] || fail "the killed run wrote its outputs"
  rows=$(( $(wc -l < "$work/resumed.checkpoint") - 2 ))
  [ "$rows" -lt 12 ] || fail "the kill came after the last point"
  "$sweep" "$case_file" $grid $slow --out "$work/resumed" > "$work/resumed.stdout" 2>&1
  grep -q "($rows from the checkpoint)" "$work/resumed.stdout" || fail "not resumed: $(cat "$work/resumed.stdout")"
  cmp "$work/whole/sweep.csv" "$work/resumed/sweep.csv" || fail "resumed run differs"
  [ ! -e "$work/resumed.checkpoint" ] || fail "checkpoint left behind"
  ;;
tampered)
  slow="--lookahead-steps 800 --threads 1"
  "$sweep" "$case_file" $grid $slow --out "$work/run" > /dev/null 2>&1 &
  pid=$!
  i=0
  while [ "$(cat "$work/run.checkpoint" 2>/dev/null | wc -l)" -lt 4 ]; do
    i=$((i + 1)); [ $i -lt 600 ] || fail "no checkpoint rows after 60 s"; sleep 0.1
  done
  kill -KILL $pid
  wait $pid 2>/dev/null || true
  # Line 3 is the first row: its first value times 1.01, the rest of the line (checksum) kept.
  awk 'BEGIN { FS = OFS = "\t" } NR == 3 { $3 = sprintf("%.17g", $3 * 1.01) } { print }' \
    "$work/run.checkpoint" > "$work/edited"
  cmp -s "$work/run.checkpoint" "$work/edited" && fail "the edit changed nothing"
  cp "$work/edited" "$work/run.checkpoint"
  status=0
  "$sweep" "$case_file" $grid $slow --out "$work/run" > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 2 ] || fail "edited checkpoint: exit $status, expected 2: $(cat "$work/stderr")"
  grep -qF "$work/run.checkpoint line 3" "$work/stderr" || fail "file and line not named: $(cat "$work/stderr")"
  grep -q "checksum" "$work/stderr" || fail "no reason given: $(cat "$work/stderr")"
  cmp "$work/edited" "$work/run.checkpoint" || fail "the checkpoint was changed"
  [ ! -e "$work/run/sweep.csv" ] || fail "outputs written from an edited checkpoint"
  ;;
bad_grid)
  for spec in "controller.T=lin:1:2" "controller.T=0,0.5" "plant.zzz=1" "controller.T=log:0:1:3" \
              "simulation.x0[5]=1" "lookahead.step_count=2.5"; do
    field=${spec%%=*}
    status=0
    "$sweep" "$case_file" --grid "$spec" --out "$work/bad" > /dev/null 2> "$work/stderr" || status=$?
    [ $status -eq 2 ] || fail "--grid $spec: exit $status, expected 2"
    grep -qF "$field" "$work/stderr" || fail "--grid $spec: $(cat "$work/stderr") does not name $field"
    [ ! -e "$work/bad" ] || fail "--grid $spec: output written"
  done
  status=0
  "$sweep" "$case_file" --grid controller.T=0.5 --zip --grid controller.alpha=1,2 \
    --out "$work/bad" > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 2 ] && grep -q controller.alpha "$work/stderr" || fail "unequal zip accepted"
  status=0
  "$sweep" "$case_file" --grid controller.T=0.5 --T 1 --out "$work/bad" > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 2 ] || fail "--T with --grid controller.T accepted"
  # A flag and a grid field of the same setting, or of one the flag's setting excludes (the
  # schema's sweep keys and excludes): refused, naming both.
  for pair in "--sensitivity finite-difference controller.derivative_method=integrator,analytic" \
              "--dt 0.005 loop.step_size=0.01,0.02" "--alpha 2 controller.alpha=1,3"; do
    set -- $pair
    status=0
    "$sweep" "$case_file" "$1" "$2" --grid "$3" --out "$work/bad" > /dev/null 2> "$work/stderr" || status=$?
    [ $status -eq 2 ] && grep -q -- "$1 and --grid ${3%%=*} set the same setting" "$work/stderr" ||
      fail "$1 with --grid $3: exit $status, $(cat "$work/stderr")"
  done
  printf '# lookahead sweep checkpoint, format 1\n# another sweep\n' > "$work/other.checkpoint"
  status=0
  "$sweep" "$case_file" --grid controller.T=0.5 --out "$work/other" > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 2 ] && grep -q "another sweep" "$work/stderr" || fail "foreign checkpoint accepted: $status $(cat "$work/stderr")"
  ;;
law)
  # The controller variants' flags apply to every point: --law feedforward is recorded and
  # changes every row's error integral (the paper law's rows differ from it).
  "$sweep" "$case_file" --grid controller.alpha=4,8 --threads 1 --out "$work/paper" > /dev/null 2>&1 \
    || fail "the paper sweep failed"
  status=0
  "$sweep" "$case_file" --grid controller.alpha=4,8 --law feedforward --threads 1 \
    --out "$work/feedforward" > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 0 ] || fail "--law feedforward: exit $status: $(cat "$work/stderr")"
  grep -q '"law": "feedforward"' "$work/feedforward/summary.json" || fail "--law not recorded"
  paper_rows=$(tail -n +2 "$work/paper/sweep.csv" | cut -d, -f4)
  law_rows=$(tail -n +2 "$work/feedforward/sweep.csv" | cut -d, -f4)
  [ -n "$law_rows" ] || fail "no rows"
  for a in $paper_rows; do
    for b in $law_rows; do [ "$a" != "$b" ] || fail "a row's error integral did not change: $a"; done
  done
  grep -c ',ok,' "$work/feedforward/sweep.csv" | grep -qx 2 || fail "not 2 ok rows: $(cat "$work/feedforward/sweep.csv")"
  # --newton-damping where the file's Newton step is lu: refused, never ignored.
  status=0
  "$sweep" "$case_file" --grid controller.alpha=4 --newton-damping 0.1 --out "$work/bad" \
    > /dev/null 2> "$work/stderr" || status=$?
  [ $status -eq 2 ] && grep -q "newton.damping.* 0.1" "$work/stderr" \
    || fail "--newton-damping over lu: exit $status: $(cat "$work/stderr")"
  [ ! -e "$work/bad" ] || fail "output written"
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac
echo "PASS $mode"
