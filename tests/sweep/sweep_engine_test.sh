#!/bin/sh
# sweep_engine_test.sh MODE DRIVER WORK_DIR [MPIRUN]
# The sweep engine across processes, byte for byte:
#   threads          1 thread and 2 threads write the same CSV
#   kill_resume      a run killed (SIGKILL) mid-sweep and started again equals an uninterrupted
#                    run, and the second start computes only the missing points
#   mpi_ranks        2 MPI ranks (mpirun --oversubscribe) equal 1 process
#   mpi_kill_resume  2 ranks killed mid-sweep (SIGTERM to mpirun), resumed on 2 ranks
# OpenMPI refuses to run as root without --allow-run-as-root; the test sets its environment
# variables, the user's command needs neither.
set -eu
mode=$1
driver=$2
work=$3
mpirun=${4:-}
rm -rf "$work"
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fail() { echo "FAIL: $*" >&2; exit 1; }

# Waits until the checkpoint holds at least $2 rows (2 header lines), at most 60 s.
wait_for_rows() {
  i=0
  while [ "$(cat "$1" 2>/dev/null | wc -l)" -lt $(( $2 + 2 )) ]; do
    i=$((i + 1))
    [ $i -lt 600 ] || fail "no $2 rows in $1 after 60 s"
    sleep 0.1
  done
}

case "$mode" in
threads)
  "$driver" "$work/one.csv" "$work/one.ck" --threads 1 > /dev/null
  "$driver" "$work/two.csv" "$work/two.ck" --threads 2 > /dev/null
  cmp "$work/one.csv" "$work/two.csv" || fail "1 and 2 threads differ"
  [ "$(wc -l < "$work/one.csv")" -eq 41 ] || fail "expected 40 rows"
  ;;
kill_resume)
  "$driver" "$work/whole.csv" "$work/whole.ck" --threads 2 > /dev/null
  "$driver" "$work/resumed.csv" "$work/resumed.ck" --threads 2 --sleep-ms 40 > /dev/null 2>&1 &
  pid=$!
  wait_for_rows "$work/resumed.ck" 8
  kill -KILL $pid
  wait $pid 2>/dev/null || true
  [ ! -e "$work/resumed.csv" ] || fail "the killed run wrote its CSV"
  done_rows=$(( $(wc -l < "$work/resumed.ck") - 2 ))
  [ "$done_rows" -lt 40 ] || fail "the kill came after the last point"
  "$driver" "$work/resumed.csv" "$work/resumed.ck" --threads 2 > "$work/resumed.out"
  grep -q "resumed $done_rows" "$work/resumed.out" || fail "not resumed: $(cat "$work/resumed.out")"
  cmp "$work/whole.csv" "$work/resumed.csv" || fail "resumed run differs"
  [ ! -e "$work/resumed.ck" ] || fail "checkpoint left behind"
  ;;
mpi_ranks)
  "$driver" "$work/one.csv" "$work/one.ck" --threads 1 > /dev/null
  "$mpirun" --oversubscribe -np 2 "$driver" "$work/two.csv" "$work/two.ck" --threads 1 > "$work/two.out"
  grep -q "ranks 2" "$work/two.out" || fail "not 2 ranks: $(cat "$work/two.out")"
  cmp "$work/one.csv" "$work/two.csv" || fail "1 rank and 2 ranks differ"
  ;;
mpi_kill_resume)
  # 60 points of 100 ms on 2 ranks: 3 s, so that the kill (forwarded by mpirun) lands mid-run.
  "$driver" "$work/whole.csv" "$work/whole.ck" --threads 1 --points 60 > /dev/null
  "$mpirun" --oversubscribe -np 2 "$driver" "$work/resumed.csv" "$work/resumed.ck" --threads 1 \
    --points 60 --sleep-ms 100 > /dev/null 2>&1 &
  pid=$!
  wait_for_rows "$work/resumed.ck" 8
  kill -TERM $pid
  wait $pid 2>/dev/null || true
  [ ! -e "$work/resumed.csv" ] || fail "the killed run wrote its CSV"
  "$mpirun" --oversubscribe -np 2 "$driver" "$work/resumed.csv" "$work/resumed.ck" --threads 1 \
    --points 60 > "$work/resumed.out"
  grep -q "ranks 2" "$work/resumed.out" || fail "not 2 ranks"
  grep -q "resumed 0" "$work/resumed.out" && fail "nothing was resumed"
  cmp "$work/whole.csv" "$work/resumed.csv" || fail "resumed run differs"
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac
echo "PASS $mode"
