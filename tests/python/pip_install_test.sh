#!/bin/sh
# `pip install .` as documented (lib/python/README.md): a fresh virtual environment that sees
# the system's NumPy, then `pip install --no-build-isolation SOURCE_DIR`, then the installed
# module imported from outside the source tree and one closed loop run with it.
# Usage: pip_install_test.sh PYTHON SOURCE_DIR WORK
set -eu
python=$1
source_dir=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --no-build-isolation --no-index "$source_dir" > "$work/pip.log" 2>&1 || {
  tail -n 40 "$work/pip.log" >&2
  exit 1
}
cd "$work"
"$work/venv/bin/python" - "$work/venv" <<'PY'
import math, os, sys
import lookahead
venv = os.path.realpath(sys.argv[1])
assert os.path.realpath(lookahead.__file__).startswith(venv), lookahead.__file__
plant = lookahead.InvertedPendulumPlant(a=1.0, b=0.2)
target = lookahead.SinusoidReference(offset=math.pi / 6, amplitude=math.pi / 8, omega=1.0)
run = lookahead.simulate(plant, target, T=0.15, alpha=20, t_final=35, error_window=(5, 35))
assert not run.diverged and run.metrics.error_integral < 0.01, run.metrics.error_integral
print(f"pip_install_test: lookahead from {lookahead.__file__}, E = {run.metrics.error_integral:.6g}")
PY
