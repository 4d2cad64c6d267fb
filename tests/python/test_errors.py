"""Errors: wrong shapes, NaN and unknown names raise ValueError naming the argument (the C++
message); numerical failures raise SolverError / SingularJacobianError with time and flag; a
diverging run returns diverged = True with its time."""
import math

import numpy as np
import pytest

import lookahead
from conftest import PythonPendulum


@pytest.mark.parametrize("kwargs, message", [
    (dict(x0=[0.0, 0.0, 0.0]), r"x0 size = 3; must be 2"),
    (dict(x0=[0.0, math.nan]), r"x0\[1\] = nan"),
    (dict(x0=[[0.0, 0.0]]), r"x0 must be a 1-D array; got shape \(1, 2\)"),
    (dict(x0="zero"), r"x0 must be a 1-D array of numbers; got str"),
    (dict(u0=[0.0, 1.0]), r"u0 size = 2; must be 1"),
    (dict(u0=[math.inf]), r"u0\[0\] = inf"),
    (dict(error_window=(5.0,)), r"error_window size = 1; must be 2"),
    (dict(error_window=(5.0, 40.0), t_final=35.0), r"error_window"),
    (dict(lookahead="rk5"), r"lookahead: .*rk5.*euler, rk4, cvodes-bdf"),
    (dict(loop="leapfrog"), r"loop: .*leapfrog"),
    (dict(sensitivity="adjoint"), r"sensitivity: .*adjoint.*finite-difference"),
    (dict(sensitivity="analytic"), r"analytic"),  # the pendulum is not an LtiPlant
    (dict(preview="t+2T"), r"preview"),
    (dict(T=-1.0), r"horizon = -1; must be finite and > 0"),
    (dict(alpha=0.0), r"alpha = 0"),
    (dict(alpha="fast"), r"alpha must be a number or a GainSchedule"),
    (dict(lookahead=lookahead.IntegratorConfig("euler", step_size=1.0), T=0.15),
     r"lookahead.step_size"),
])
def test_simulate_refuses_bad_arguments_by_name(pendulum, target, kwargs, message):
    settings = dict(T=0.15, alpha=20.0, t_final=1.0)
    settings.update(kwargs)
    with pytest.raises(ValueError, match=message):
        lookahead.simulate(pendulum, target, **settings)


def test_predictor_refuses_bad_arguments_by_name(pendulum):
    predictor = lookahead.Predictor(pendulum, T=0.15)
    with pytest.raises(ValueError, match=r"x size = 3; must be 2"):
        predictor.predict(0.0, [0.0, 0.0, 0.0], [0.0])
    with pytest.raises(ValueError, match=r"x\[1\] = nan"):
        predictor.predict(0.0, [0.0, math.nan], [0.0])
    with pytest.raises(ValueError, match=r"u must be a 1-D array; got shape \(1, 1\)"):
        predictor.predict(0.0, [0.0, 0.0], [[0.0]])
    with pytest.raises(ValueError, match=r"derivative_method: .*backward"):
        lookahead.Predictor(pendulum, derivative_method="backward")
    with pytest.raises(ValueError, match=r"rtol = -1"):
        lookahead.IntegratorConfig("cvodes-bdf", rtol=-1.0)
    with pytest.raises(ValueError, match=r"step_count.*adaptive"):
        lookahead.IntegratorConfig("cvodes-bdf", step_count=10)


def test_the_default_lookahead_is_the_papers():
    assert lookahead.IntegratorConfig().name == "euler"


def test_a_python_plant_with_reference_mp_is_refused_when_the_predictor_is_built():
    reference = lookahead.IntegratorConfig("reference-mp", rtol=1e-20, atol=1e-20)
    with pytest.raises(ValueError, match=r"lookahead.name = \"reference-mp\".*extended-precision"):
        lookahead.Predictor(PythonPendulum(), T=0.15, lookahead=reference)


def test_constructors_refuse_bad_arguments_by_name():
    with pytest.raises(ValueError, match=r"\bA\b"):
        lookahead.LtiPlant([[1.0, 2.0]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError, match=r"B must be a 2-D array; got shape \(2,\)"):
        lookahead.LtiPlant(np.eye(2), [1.0, 0.0], [[1.0, 0.0]])
    with pytest.raises(ValueError, match=r"nan"):
        lookahead.LtiPlant([[math.nan]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError, match=r"amplitude"):
        lookahead.SinusoidReference(offset=[0.0, 1.0], amplitude=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"a = nan"):
        lookahead.InvertedPendulumPlant(a=math.nan)


def test_solver_error_has_time_and_flag(pendulum):
    config = lookahead.IntegratorConfig("cvodes-bdf", max_steps=1)
    predictor = lookahead.Predictor(pendulum, T=1.0, lookahead=config)
    with pytest.raises(lookahead.SolverError) as raised:
        predictor.predict(2.0, [0.3, 0.0], [0.0])
    error = raised.value
    assert isinstance(error, RuntimeError)
    assert error.flag_name == "CV_TOO_MUCH_WORK" and error.flag < 0
    assert error.scheme == "cvodes-bdf"
    assert 2.0 <= error.time < 3.0  # inside the lookahead [t, t + T]
    assert "CV_TOO_MUCH_WORK" in str(error)


def test_singular_jacobian_error_has_time_and_condition():
    # B = 0: the input does not act, dg/du = 0.
    plant = lookahead.LtiPlant([[-1.0]], [[0.0]], [[1.0]])
    controller = lookahead.NewtonFlowController(plant, lookahead.ConstantReference([1.0]), T=0.5)
    with pytest.raises(lookahead.SingularJacobianError) as raised:
        controller.input_rate(1.5, [0.0], [0.0])
    assert raised.value.time == 1.5
    assert raised.value.reciprocal_condition == 0.0
    assert raised.value.threshold == 1e-12
    assert raised.value.flag_name == "SINGULAR_JACOBIAN"
    # Inside a simulation it ends the run as diverged, with the error's message and time.
    run = lookahead.simulate(controller, t_final=1.0)
    assert run.diverged and run.divergence_time == 0.0
    assert "dg/du" in run.divergence_reason or "singular" in run.divergence_reason.lower()


def test_a_diverging_run_returns_diverged_with_its_time(pendulum, target):
    # T = 0.15, alpha = 1 is the paper's unstable case (|x1| about 1e21 at t = 35): with a
    # divergence bound of 1e6 it stops at the end of the first interval with |z|_inf > 1e6.
    controller = lookahead.NewtonFlowController(pendulum, target, T=0.15, alpha=1.0)
    run = lookahead.simulate(controller, t_final=35.0, divergence_bound=1e6)
    assert run.diverged and run.metrics.diverged
    assert 0.0 < run.divergence_time < 35.0
    assert "above divergence_bound" in run.divergence_reason
    z = np.hstack([run.states, run.inputs])
    assert np.max(np.abs(z)) <= 1e6  # every recorded sample is inside the bound
    assert abs(run.divergence_time - (run.time[-1] + run.output_step)) <= 1e-12
    assert run.metrics.error_integral == math.inf  # diverged before the window's end
    # The full run without a bound does not diverge (the paper's 1e21 is far below 1e100).
    full = lookahead.simulate(controller, t_final=35.0)
    assert not full.diverged and math.isnan(full.divergence_time)
    assert 1e18 < abs(full.outputs[-1, 0]) < 1e24
