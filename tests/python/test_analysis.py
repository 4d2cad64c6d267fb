"""The analysis calls from Python: the stability boundary of a case (a Python plant gives the
built-in plant's T*, its confirming simulations run on the library's worker threads) and the
lookahead comparison (observed orders of the fixed-step schemes)."""
import math

import numpy as np
import pytest

import lookahead
from conftest import PythonPendulum, relative_difference


def boundaries(plant):
    return lookahead.find_case_boundaries(
        plant, [math.pi / 6], alpha=1.0,
        T_range=lookahead.BoundaryRange(0.2, 3.0, 40, True),
        loops=[("continuous", 0.0), ("euler", 0.01)],
        lookahead=lookahead.IntegratorConfig("euler", step_count=10),
        confirmation=lookahead.BoundaryConfirmation(t_final=12.0, fit_start=4.0, threads=2))


def test_python_plant_has_the_built_in_plants_boundaries(pendulum):
    expected, actual = boundaries(pendulum), boundaries(PythonPendulum())
    assert [row["loop_integrator"] for row in actual] == ["continuous", "euler"]
    for e, a in zip(expected, actual):
        assert len(e["T_star"]) >= 1 and len(a["T_star"]) == len(e["T_star"])
        # The same lookahead arithmetic (see test_python_plant), refined by TOMS 748 to 1e-12.
        assert relative_difference(a["T_star"], e["T_star"]) <= 1e-9
        assert a["crossing_directions"] == e["crossing_directions"]
    euler_checks = actual[1]["simulation_checks"]
    assert euler_checks and all(check["confirmed"] for check in euler_checks)
    assert [c["confirmed"] for c in euler_checks] == \
        [c["confirmed"] for c in expected[1]["simulation_checks"]]


def test_boundary_in_alpha_of_the_position_example():
    """Proposition 2 at fixed T: stable iff alpha > a + 1 / T (continuous loop, exact lookahead)."""
    a, T = -1.0, 0.8
    rows = lookahead.find_case_boundaries_in_alpha(
        lookahead.make_position_with_drag(a, ramp_slope=2.0), [0.0], T=T,
        alpha_range=lookahead.BoundaryRange(0.05, 5.0, 80, True),
        loops=[("continuous", 0.0)], sensitivity="analytic")
    assert abs(rows[0]["alpha_star"][0] - (a + 1.0 / T)) <= 1e-9
    # The row's keys are summary.json's: the keyword sensitivity is recorded as derivative_method.
    assert rows[0]["derivative_method"] == "analytic" and "sensitivity_method" not in rows[0]


def test_bad_boundary_settings_name_the_field(pendulum):
    with pytest.raises(ValueError, match=r"T_range.min"):
        lookahead.find_case_boundaries(pendulum, [0.5],
                                       T_range=lookahead.BoundaryRange(-1.0, 2.0, 10))
    with pytest.raises(ValueError, match=r"loops\[1\].integrator"):
        lookahead.find_case_boundaries(pendulum, [0.5], loops=[("continuous", 0), ("verlet", 0.01)])
    with pytest.raises(ValueError, match=r"target size = 2; must be 1|target"):
        lookahead.find_case_boundaries(pendulum, [0.5, 0.1])


def test_comparison_orders_on_an_lti_plant():
    plant = lookahead.make_random_stable_lti(4, 2, seed=7)
    # h = T / N from 1/40 (h |lambda| <= 0.075: the asymptotic range, where the error's next
    # term is small) down to 1/320, errors still far above the round-off floor.
    steps = (40, 80, 160, 320)
    settings = [("euler", n) for n in steps] + [("rk4", n) for n in steps]
    settings.append(("cvodes-bdf", 1e-8))
    result = lookahead.compare_lookaheads(plant, 0.0, np.ones(4), np.array([0.5, -0.5]), 1.0,
                                          settings, timing_batches=1, batch_seconds=0.0)
    assert result["reference_description"].startswith("closed form")
    assert len(result["work_precision"]) == len(settings)
    orders = {(row["integrator"], row["quantity"]): row["order"] for row in result["orders"]}
    # Step halving in the asymptotic range: within 0.1 of the nominal order (the rule of the C++ convergence tests).
    for quantity in ("g", "dg/du"):
        assert abs(orders[("euler", quantity)] - 1.0) <= 0.1
        assert abs(orders[("rk4", quantity)] - 4.0) <= 0.1
    cvodes = result["work_precision"][-1]
    assert cvodes["integrator"] == "cvodes-bdf" and cvodes["error_g"] < 1e-6
    # The row's prediction is that setting's, and its error is measured against the reference.
    reference = result["reference"]
    row = result["work_precision"][3]
    error_g = np.max(np.abs(row["prediction"].g - reference.g)) / np.max(np.abs(reference.g))
    assert abs(error_g - row["error_g"]) <= 1e-15 * error_g  # the library's RelativeMaxNormError


def test_comparison_of_a_nonlinear_plant_needs_a_reference(pendulum):
    with pytest.raises(ValueError, match="reference: required"):
        lookahead.compare_lookaheads(pendulum, 0.0, [0.1, 0.0], [0.0], 0.5, [("rk4", 10)])
    result = lookahead.compare_lookaheads(
        pendulum, 0.0, [0.1, 0.0], [0.0], 0.5, [("rk4", 10), ("rk4", 20)],
        reference=lookahead.IntegratorConfig("cvodes-bdf", rtol=1e-12, atol=1e-14),
        agreement=True, timing_batches=0)
    assert result["work_precision"][1]["error_g"] < result["work_precision"][0]["error_g"]
    assert result["agreement"] and all(row["max_rel_diff_dgdu"] < 1e-6
                                       for row in result["agreement"])
