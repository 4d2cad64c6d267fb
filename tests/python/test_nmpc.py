"""The NMPC baseline from Python (lookahead::nmpc): NmpcController's solve and simulate, its
keywords checked by name, run_case on a case file of controller.kind = "nmpc"."""
import math
import os

import numpy as np
import pytest

import lookahead
from conftest import relative_difference, source_dir

CASES = os.path.join(source_dir(), "data", "cases")
# The same library calls on the same settings: equal but for a changed evaluation order.
SAME_COMPUTATION = 1e-12


def nmpc(pendulum, target, **settings):
    options = dict(sample_period=0.05, interval_integrator=lookahead.IntegratorConfig(
        name="rk4", step_size=0.01), horizon_steps=20, Q=100.0, R=0.01, tolerance=1e-6,
        hessian="gauss-newton", input_lower=-2.0, input_upper=2.0)
    options.update(settings)
    return lookahead.NmpcController(pendulum, target, **options)


def test_solve_reports_ipopts_status_and_keeps_the_box(pendulum, target):
    controller = nmpc(pendulum, target)
    report = controller.solve(0.0, np.zeros(2), np.zeros(1))
    assert report["applied"] and report["status"] in ("Solve_Succeeded",
                                                      "Solved_To_Acceptable_Level")
    assert report["iterations"] >= 1 and report["cpu_seconds"] > 0
    assert report["input"].shape == (1,) and abs(report["input"][0]) <= 2.0


def test_exact_hessian_reaches_the_gauss_newton_optimum(pendulum, target):
    # One solve to a tight tolerance from the same start: the same KKT point either way.
    tight = dict(tolerance=1e-10, max_iterations=500)
    exact = nmpc(pendulum, target, hessian="exact", **tight).solve(0.0, np.zeros(2), np.zeros(1))
    gauss = nmpc(pendulum, target, **tight).solve(0.0, np.zeros(2), np.zeros(1))
    assert exact["applied"] and gauss["applied"]
    assert abs(exact["input"][0] - gauss["input"][0]) <= 1e-6


def test_a_starved_solve_holds_the_previous_input(pendulum, target):
    controller = nmpc(pendulum, target, time_budget=1e-9)
    report = controller.solve(0.0, np.zeros(2), np.array([0.25]))
    assert report["budget_exceeded"] and not report["applied"]
    assert report["input"][0] == 0.25


def test_run_case_equals_the_controllers_simulate(pendulum, target):
    run = lookahead.run_case(os.path.join(CASES, "nmpc_pendulum_sine.toml"))
    loop = lookahead.IntegratorConfig(name="rk4", step_size=0.01)
    direct = nmpc(pendulum, target).simulate(t_final=35, loop=loop, error_window=(5, 35))
    assert run.compute["solves"] == len(run.solves) == run.result.time.size
    assert sum(run.compute["statuses"].values()) == run.compute["solves"]
    assert relative_difference(run.result.metrics.error_integral,
                               direct.result.metrics.error_integral) <= SAME_COMPUTATION
    assert relative_difference(run.result.inputs, direct.result.inputs) <= SAME_COMPUTATION
    assert np.max(np.abs(run.result.inputs)) <= 2.0


def test_bad_settings_are_refused_by_name(pendulum, target):
    with pytest.raises(ValueError, match="horizon_steps = 0"):
        nmpc(pendulum, target, horizon_steps=0)
    with pytest.raises(ValueError, match='hessian = "newton"'):
        nmpc(pendulum, target, hessian="newton")
    # The exact Hessian needs the plant's second derivatives: the unicycle has none.
    unicycle = lookahead.UnicyclePointAheadPlant()
    circle = lookahead.SinusoidReference(offset=[0.0, 0.0], amplitude=[1.0, 1.0], omega=1.0)
    with pytest.raises(ValueError, match='hessian = "exact"'):
        lookahead.NmpcController(unicycle, circle, sample_period=0.05, hessian="exact")
    with pytest.raises(ValueError, match="output_weight size = 2"):
        nmpc(pendulum, target, Q=[1.0, 2.0])
    with pytest.raises(ValueError, match="interval_integrator.name"):
        nmpc(pendulum, target, interval_integrator="cvodes-bdf")
    with pytest.raises(TypeError):
        nmpc(pendulum, target, horizon_steps="ten")
    with pytest.raises(ValueError, match="T: controller.kind"):
        lookahead.run_case(os.path.join(CASES, "nmpc_pendulum_sine.toml"), T=1.0)
    # Every Newton-flow controller keyword of the schema, not a hand-kept list: the NMPC would
    # not read it.
    for keyword, value in [("law", "feedforward"), ("newton", "damped"), ("alpha_schedule",
                           {"initial": 1.0, "final": 2.0, "ramp_time": 1.0}),
                           ("barrier_gamma", 10.0), ("sensitivity", "analytic")]:
        with pytest.raises(ValueError, match=rf"^keyword {keyword}: controller\.[a-z_.]+: "
                                             r"controller.kind = \"nmpc\" has no Newton-flow"):
            lookahead.run_case(os.path.join(CASES, "nmpc_pendulum_sine.toml"), **{keyword: value})
