#!/bin/sh
# Fresh set-up time: clones a commit into a new folder and runs the README's main
# command, then its test command, exactly as written there (with bash, as .ci/run does), timing
# each command and every compiler run (CMAKE_CXX_COMPILER_LAUNCHER, also inherited by the
# consumer projects that CTest builds).
#
# Usage: sh studies/tools/setup_time.sh OUTDIR [COMMIT]
#   OUTDIR  a new or empty directory; receives clone/ (the fresh clone and its build), the two
#           commands' logs, compile_main.tsv / compile_test.tsv (one row per compiler run:
#           user_s, sys_s, wall_s, output) and setup_time.json:
#           {"commit", "main_command": {"wall_s", "compiler_cpu_s", "exit_status"},
#            "test_command": {...}, "largest_compiles": [[cpu_s, output], ...]}
#   COMMIT  what to clone from this checkout (default HEAD)
# No compiler cache is used (CCACHE_DISABLE=1); run it on a machine that is otherwise idle.
# The figures in studies/FINDINGS.md ("Set-up time") come from this script.
set -eu
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: sh studies/tools/setup_time.sh OUTDIR [COMMIT]" >&2
  exit 2
fi
if [ ! -x /usr/bin/time ]; then
  echo "setup_time.sh: needs /usr/bin/time (Debian package time: apt-get install time)" >&2
  exit 2
fi
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
out=$1
commit=${2:-HEAD}
if [ -e "$out" ] && [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
  echo "setup_time.sh: OUTDIR '$out' exists and is not empty" >&2
  exit 2
fi
if ! sha=$(git -C "$source_dir" rev-parse --verify --quiet "$commit^{commit}"); then
  echo "setup_time.sh: COMMIT '$commit' is not a commit of $source_dir" >&2
  exit 2
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)

git clone --quiet --no-checkout "$source_dir" "$out/clone"
git -C "$out/clone" checkout --quiet "$sha"

# The compiler launcher: runs the compiler under /usr/bin/time and appends one row per run.
launcher=$out/time_compiler.sh
cat > "$launcher" <<'EOF'
#!/bin/sh
output=""; previous=""
for argument in "$@"; do
  [ "$previous" = "-o" ] && output=$argument
  previous=$argument
done
times=$(mktemp)
status=0
/usr/bin/time -f "%U	%S	%e" -o "$times" "$@" || status=$?
printf '%s\t%s\n' "$(tail -n 1 "$times")" "$output" >> "$SETUP_TIME_LOG"
rm -f "$times"
exit $status
EOF
chmod +x "$launcher"

readme_command() {
  awk -v marker="<!-- $1 -->" '$0 == marker {getline; getline; print; exit}' "$out/clone/README.md"
}

# Runs README command $1 in the clone; prints {"wall_s", "compiler_cpu_s", "exit_status"}.
run_command() {
  name=$1
  command=$(readme_command "$name")
  if [ -z "$command" ]; then
    echo "setup_time.sh: no <!-- $name --> block in README.md" >&2
    exit 1
  fi
  log=$out/compile_${name%-command}.tsv
  : > "$log"
  echo "[setup_time] $name: $command" >&2
  start=$(date +%s.%N)
  status=0
  (cd "$out/clone" && CCACHE_DISABLE=1 CMAKE_CXX_COMPILER_LAUNCHER=$launcher \
     SETUP_TIME_LOG=$log bash -c "$command") > "$out/${name}.log" 2>&1 || status=$?
  end=$(date +%s.%N)
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
  cpu=$(awk -F '\t' '{s += $1 + $2} END {printf "%.1f", s}' "$log")
  echo "[setup_time] $name: $wall s wall, $cpu s compiler CPU, exit status $status" >&2
  printf '{"wall_s": %s, "compiler_cpu_s": %s, "exit_status": %s}' "$wall" "$cpu" "$status"
}

main_json=$(run_command main-command)
test_json=$(run_command test-command)

largest=$(cat "$out/compile_main.tsv" "$out/compile_test.tsv" |
  awk -F '\t' '{printf "%.1f\t%s\n", $1 + $2, $4}' | sort -rn | head -n 10 |
  awk -F '\t' 'BEGIN {printf "["} NR > 1 {printf ", "} {printf "[%s, \"%s\"]", $1, $2}
               END {printf "]"}')
cat > "$out/setup_time.json" <<EOF
{"commit": "$sha", "main_command": $main_json, "test_command": $test_json,
 "largest_compiles": $largest}
EOF
cat "$out/setup_time.json"
