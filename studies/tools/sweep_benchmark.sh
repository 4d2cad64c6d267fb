#!/bin/sh
# sweep_benchmark.sh BUILD_DIR [OUT_DIR [ROUNDS]]
# The speed of the sweep program: the paper's pendulum_sine case (T = 0.2, alpha = 8,
# Euler loop dt = 0.01 and Euler lookahead with 100 steps, 35 s) over a 2000-point grid
# (controller.T = lin:0.15:1:40 x controller.alpha = lin:1:20:50), run as 1 process with
# 1 thread, 1 process with 2 threads and 2 MPI ranks of 1 thread each, ROUNDS times (default 1)
# in turn. Prints the wall and CPU seconds of each run (GNU time), each rank's thread figures
# (points, busy and CPU seconds, when the first and the last thread ran out of work) and the
# wall-time ratios to 1 x 1 of each round and of the fastest runs; checks that every sweep.csv
# is identical. Run it on a quiet machine: the ratios are wall times (under other load they
# measure the scheduler's shares rather than the sweep).
set -eu
build=$1
out=${2:-results/sweep_benchmark}
rounds=${3:-1}
here=$(cd "$(dirname "$0")/../.." && pwd)
case_file="$here/data/cases/pendulum_sine_T0.2_alpha8_preview_ahead.toml"
grid="--grid controller.T=lin:0.15:1:40 --grid controller.alpha=lin:1:20:50"
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1}
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
mkdir -p "$out"
best_serial=0 best_threads=0 best_ranks=0
run() {  # name, command...
  name=$1
  shift
  rm -rf "$out/$name" "$out/$name.checkpoint"
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$@" --out "$out/$name" > /dev/null 2> "$out/$name.stderr"
  set -- $(cat "$out/$name.time")
  echo "$name: wall $1 s, cpu $(awk "BEGIN {print $2 + $3}") s"
  grep '^\[sweep\] rank ' "$out/$name.stderr" | sed 's/^/  /' || true
  eval "wall_$name=$1"
  eval "best=\$best_$name"
  if awk "BEGIN {exit !($best == 0 || $1 < $best)}"; then eval "best_$name=$1"; fi
}
ratio() { awk "BEGIN {printf \"%.3f\", $1 / $2}"; }
round=1
while [ "$round" -le "$rounds" ]; do
  [ "$rounds" -eq 1 ] || echo "round $round of $rounds"
  run serial "$build/studies/sweep" "$case_file" $grid --threads 1
  run threads "$build/studies/sweep" "$case_file" $grid --threads 2
  run ranks mpirun --oversubscribe -np 2 "$build/studies/sweep" "$case_file" $grid --threads 1
  cmp "$out/serial/sweep.csv" "$out/threads/sweep.csv"
  cmp "$out/serial/sweep.csv" "$out/ranks/sweep.csv"
  echo "ratio 1 rank x 2 threads / 1 x 1: $(ratio "$wall_threads" "$wall_serial")"
  echo "ratio 2 ranks x 1 thread / 1 x 1: $(ratio "$wall_ranks" "$wall_serial")"
  round=$((round + 1))
done
if [ "$rounds" -gt 1 ]; then
  echo "fastest runs: 1 x 1 $best_serial s, 1 x 2 $best_threads s, 2 x 1 $best_ranks s"
  echo "ratio of the fastest, 1 rank x 2 threads / 1 x 1: $(ratio "$best_threads" "$best_serial")"
  echo "ratio of the fastest, 2 ranks x 1 thread / 1 x 1: $(ratio "$best_ranks" "$best_serial")"
fi
echo "sweep.csv identical in every run"
