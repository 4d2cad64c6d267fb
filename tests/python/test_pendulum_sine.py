"""The paper's pendulum-sine case (Fig. 5, T = 0.15, alpha = 20, the paper's settings) from
Python gives the C++ numbers: the pendulum_sine study run in this test (its summary.json) and the
golden values of its --quick run."""
import json
import os
import subprocess

import numpy as np
import pytest

import lookahead
from conftest import relative_difference, source_dir

# The same C++ calls on the same inputs (RunClosedLoopCase with the study's case): the numbers
# can differ only if the module computed something else. 1e-12 relative is the required bound and
# leaves room for nothing but a changed evaluation order.
SAME_COMPUTATION = 1e-12


def run_study(tmp_path, *flags):
    executable = os.environ.get("LOOKAHEAD_PENDULUM_SINE")
    if not executable:
        pytest.skip("the pendulum_sine study is not built (LOOKAHEAD_PENDULUM_SINE unset)")
    out = tmp_path / "pendulum_sine"
    subprocess.run([executable, "--out", str(out), *flags], check=True,
                   stdout=subprocess.DEVNULL)
    with open(out / "summary.json") as summary:
        return json.load(summary)["cases"]


def case_of(cases, label_start):
    matches = [c for c in cases if c["label"].startswith(label_start)]
    assert len(matches) == 1, [c["label"] for c in cases]
    return matches[0]


@pytest.mark.parametrize("preview", ["t+T", "t"])
def test_error_integral_equals_the_study(tmp_path, pendulum, target, preview):
    cpp = case_of(run_study(tmp_path, "--T", "0.15", "--alpha", "20", "--preview", preview),
                  "T = 0.15, alpha = 20")
    run = lookahead.simulate(pendulum, target, T=0.15, alpha=20, preview=preview, t_final=35,
                             error_window=(5, 35))
    assert not run.diverged
    assert abs(run.metrics.error_integral - cpp["metrics"]["error_integral"]) <= \
        SAME_COMPUTATION * cpp["metrics"]["error_integral"]
    for key in ("max_abs_output", "peak_abs_input", "peak_abs_input_rate", "mean_abs_error"):
        assert relative_difference(getattr(run.metrics, key), cpp["metrics"][key]) <= \
            SAME_COMPUTATION, key
    # The case's own summary from Python has the study's shape and numbers.
    mine = run.to_json()
    assert mine["params"]["T"] == 0.15 and mine["params"]["preview"] == preview
    assert relative_difference(mine["metrics"]["error_integral"],
                               cpp["metrics"]["error_integral"]) <= SAME_COMPUTATION


def test_all_four_paper_cases_equal_the_golden_quick_run(pendulum, target):
    with open(os.path.join(source_dir(), "data", "golden", "pendulum_sine.json")) as golden:
        values = json.load(golden)["values"]
    checked = 0
    for T, alpha in [(2.0, 1.0), (0.15, 1.0), (0.15, 20.0), (0.2, 8.0)]:
        run = lookahead.simulate(pendulum, target, T=T, alpha=alpha, t_final=10,
                                 error_window=(5, 10))
        label = f"T = {T:g}" + (f", alpha = {alpha:g}" if alpha != 1.0 else "") + ", preview t+T"
        for value in values:
            if value["case"] != label or value["key"] != "metrics.error_integral":
                continue
            # The golden file's own tolerance, with its reason (1e-9; 1e-6 for the unstable case).
            assert relative_difference(run.metrics.error_integral, value["value"]) <= \
                value["rel_tol"], label
            checked += 1
    assert checked == 4


def test_result_arrays_are_views_of_one_consistent_run(pendulum, target):
    run = lookahead.simulate(pendulum, target, T=0.15, alpha=20, t_final=35,
                             error_window=(5, 35))
    n = len(run)
    assert n == 3501 and run.time.shape == (n,)
    assert run.states.shape == (n, 2) and run.inputs.shape == (n, 1)
    assert run.outputs.shape == (n, 1) and run.references.shape == (n, 1)
    assert run.errors.shape == (n,) and run.input_rates.shape == (n, 1)
    assert not run.states.flags.writeable and not run.states.flags.owndata
    np.testing.assert_array_equal(run.outputs[:, 0], run.states[:, 0])  # y = x1
    np.testing.assert_array_equal(run.errors, np.abs(run.references[:, 0] - run.outputs[:, 0]))
    expected_r = np.pi / 6 + np.pi / 8 * np.sin(run.time)
    # r(t) from the C++ sinusoid against NumPy's sine: libm and NumPy differ in the last bit.
    np.testing.assert_allclose(run.references[:, 0], expected_r, rtol=0, atol=4e-16)
    # The trapezoid rule on the recorded grid over [5, 35] (both on the grid) is the metric.
    window = (run.time >= 5 - 1e-12) & (run.time <= 35 + 1e-12)
    trapezoid = np.trapz(run.errors[window], run.time[window])
    assert relative_difference(trapezoid, run.metrics.error_integral) <= 1e-12
    kept = run.states
    del run  # the arrays keep the result alive
    assert kept.shape == (n, 2) and np.isfinite(kept).all()
