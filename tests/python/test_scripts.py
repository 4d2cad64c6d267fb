"""The Python studies run: studies/python/pendulum_sine.py draws Fig. 5 into a PNG,
studies/python/benchmark.py measures, and the README's "From Python" example works as shown."""
import json
import os
import re
import subprocess
import sys

from conftest import source_dir

STUDIES = os.path.join(source_dir(), "studies", "python")


def run_script(name, *arguments):
    return subprocess.run([sys.executable, os.path.join(STUDIES, name), *arguments], check=True,
                          capture_output=True, text=True).stdout


def test_pendulum_sine_draws_fig_5(tmp_path):
    table = run_script("pendulum_sine.py", "--quick", "--out", str(tmp_path))
    with open(tmp_path / "pendulum_sine.png", "rb") as png:
        assert png.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(tmp_path / "pendulum_sine.png") > 20000  # three drawn panels
    assert table.count("| T = ") == 8  # four cases, two previews


def test_benchmark_measures_both_quantities(tmp_path):
    out = tmp_path / "benchmark.json"
    run_script("benchmark.py", "--quick", "--json", str(out))
    with open(out) as numbers:
        result = json.load(numbers)
    assert [row["output_step"] for row in result["simulate"]] == [35.0, 0.01]
    for row in result["simulate"]:
        # The Python call contains the C++ run it reports, so it cannot take less time.
        assert row["median_cpp_seconds"] > 0 and row["median_ratio"] >= 1.0
    assert result["lookahead_seconds"]["Python plant with Jacobians"] > \
        result["lookahead_seconds"]["built-in InvertedPendulumPlant"]
    # The library's closed loop of a Python plant and the same algorithm by hand in NumPy do the
    # same arithmetic: their final states agree to rounding (a few eps of |x| ~ 1).
    loop = result["python_plant_closed_loop"]
    assert loop["median_library_seconds"] > 0 and loop["median_plain_numpy_seconds"] > 0
    assert loop["final_state_difference"] <= 1e-13


def test_readme_example_runs_as_shown(tmp_path, monkeypatch):
    with open(os.path.join(source_dir(), "README.md")) as readme:
        text = readme.read()
    match = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", text, re.S)
    assert match, "README.md has no python-example block"
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(match.group(1), "README.md (From Python)", "exec"), namespace)
    run = namespace["run"]
    assert not run.diverged and 0.0 < run.metrics.error_integral < 1.0
    with open(tmp_path / "fig5.png", "rb") as png:
        assert png.read(8) == b"\x89PNG\r\n\x1a\n"
