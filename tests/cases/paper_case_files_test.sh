#!/bin/sh
# paper_case_files_test.sh BIN_DIR CASES_DIR COMPARE SCRATCH_DIR
#
# Every case file of data/cases/ named after a paper study (position_ramp_*, position_sine_*,
# pendulum_constant_*, pendulum_sine_*) run with `track`, against the study's own run with the
# paper's settings (not --quick): the metrics and params of the case of the same label must
# agree to 1e-12 relative (the same objects are built, so they are expected to agree exactly;
# 1e-12 leaves room for nothing but the last bits of a differently ordered sum). Each study
# must also have as many cases as it has case files.
set -u
bin=$1
cases=$2
compare=$3
scratch=$4
rm -rf "$scratch"
mkdir -p "$scratch"
failures=0
for study in position_ramp position_sine pendulum_constant pendulum_sine; do
  "$bin/$study" --out "$scratch/$study" > "$scratch/$study.stdout" 2> "$scratch/$study.stderr" ||
    { echo "FAIL: $study exited $?"; failures=$((failures + 1)); continue; }
  files=0
  for file in "$cases/$study"_*.toml; do
    files=$((files + 1))
    name=$(basename "$file" .toml)
    if ! "$bin/track" "$file" --out "$scratch/track-$name" > "$scratch/$name.stdout" \
        2> "$scratch/$name.stderr"; then
      echo "FAIL: track $file: $(cat "$scratch/$name.stderr")"
      failures=$((failures + 1))
      continue
    fi
    "$compare" "$scratch/$study/summary.json" "$scratch/track-$name/summary.json" 1e-12 ||
      failures=$((failures + 1))
  done
  study_cases=$(grep -c '"label":' "$scratch/$study/summary.json")
  [ "$files" -eq "$study_cases" ] ||
    { echo "FAIL: $study has $study_cases cases, data/cases has $files files"; failures=$((failures + 1)); }
done
[ $failures -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "every paper case file agrees with its study"
