#!/bin/sh
# studies/tools/setup_time.sh refuses bad arguments with exit status 2 and writes nothing.
# Usage: sh setup_time_usage_test.sh SCRIPT SCRATCH_DIR
set -u
script=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" || exit 1
failures=0

# expect_usage_error DESCRIPTION MESSAGE ARGS...: exit status 2, MESSAGE on stderr.
expect_usage_error() {
  description=$1
  message=$2
  shift 2
  sh "$script" "$@" > "$scratch/stdout" 2> "$scratch/stderr"
  status=$?
  if [ "$status" -ne 2 ] || ! grep -q -- "$message" "$scratch/stderr"; then
    echo "FAIL $description: exit status $status, stderr: $(cat "$scratch/stderr")"
    failures=$((failures + 1))
  else
    echo "ok   $description: $(head -n 1 "$scratch/stderr")"
  fi
}

expect_usage_error "no arguments" "usage:"
expect_usage_error "three arguments" "usage:" "$scratch/a" HEAD extra
mkdir -p "$scratch/full" && touch "$scratch/full/kept"
expect_usage_error "non-empty OUTDIR" "is not empty" "$scratch/full"
if [ ! -f "$scratch/full/kept" ] || [ "$(ls -A "$scratch/full")" != "kept" ]; then
  echo "FAIL non-empty OUTDIR: its contents changed"
  failures=$((failures + 1))
fi
expect_usage_error "unknown COMMIT" "is not a commit" "$scratch/new" no-such-commit-anywhere
if [ -e "$scratch/new" ]; then
  echo "FAIL unknown COMMIT: OUTDIR was created"
  failures=$((failures + 1))
fi
exit "$failures"
