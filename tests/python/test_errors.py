"""Errors: wrong shapes, NaN and unknown names raise ValueError naming the argument (the C++
message); numerical failures raise SolverError / SingularJacobianError with time and flag; a
diverging run returns diverged = True with its time."""
import math
import warnings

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


def run_short(pendulum, target, **kwargs):
    settings = dict(T=0.15, alpha=20.0, t_final=1.0)
    settings.update(kwargs)
    return lookahead.simulate(pendulum, target, **settings)


def test_a_complex_x0_is_refused_naming_x0_without_a_warning(pendulum, target):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning: nothing is dropped
        for x0 in ([0.1 + 0.2j, 0.0], np.array([0.1, 0.0], dtype=complex), [0.1, 1j]):
            with pytest.raises(ValueError, match=r"x0\[\d\] = .*j.* is complex; must be a real"):
                run_short(pendulum, target, x0=x0)


def test_none_inside_x0_is_reported_as_none_not_nan(pendulum, target):
    with pytest.raises(ValueError, match=r"x0\[1\] is None; must be a number") as raised:
        run_short(pendulum, target, x0=[0.1, None])
    assert "nan" not in str(raised.value)
    with pytest.raises(ValueError, match=r"u0\[0\] = 'a' is a str; must be a number"):
        run_short(pendulum, target, u0=["a"])


def test_a_keyboard_interrupt_while_converting_x0_is_raised_not_reported_as_a_bad_type(
        pendulum, target):
    class InterruptedOnConversion:
        def __float__(self):
            raise KeyboardInterrupt  # as a Ctrl-C handler running inside NumPy's conversion

    with pytest.raises(KeyboardInterrupt):
        run_short(pendulum, target, x0=[0.1, InterruptedOnConversion()])


def test_nan_t_final_is_blamed_on_t_final_not_error_window(pendulum, target):
    with pytest.raises(ValueError, match=r"^t_final = nan; must be a number, not NaN$"):
        run_short(pendulum, target, t_final=math.nan)


def test_a_step_count_beyond_int_is_a_value_error_naming_it_its_value_and_range():
    with pytest.raises(ValueError, match=r"^step_count = 1000000000000 is out of range; must be "
                                         r"an integer in \[1, 2147483647\]$"):
        lookahead.IntegratorConfig("euler", step_count=10**12)


@pytest.mark.parametrize("call, message", [
    (lambda p, r: run_short(p, r, T=math.nan), r"^T = nan"),
    (lambda p, r: run_short(p, r, T=1 + 2j), r"^T = \(1\+2j\) is complex"),
    (lambda p, r: run_short(p, r, output_step=None), r"^output_step is None"),
    (lambda p, r: run_short(p, r, t_final=True), r"^t_final = True is a bool"),
    (lambda p, r: run_short(p, r, sample_period=math.nan), r"^sample_period = nan"),
    (lambda p, r: run_short(p, r, alpha=math.nan), r"^alpha = nan"),
    (lambda p, r: run_short(p, r, alpha=2j), r"^alpha = 2j is complex"),
    (lambda p, r: run_short(p, r, t_final=10**400), r"^t_final = 1000.* is out of the double range"),
    (lambda p, r: lookahead.simulate(lookahead.NewtonFlowController(p, r, T=0.15),
                                     divergence_bound=math.nan), r"^divergence_bound = nan"),
    (lambda p, r: lookahead.NewtonFlowController(p, r, T=np.complex128(0.15)), r"^T = .* is complex"),
    (lambda p, r: lookahead.Predictor(p, T=math.nan), r"^T = nan"),
    (lambda p, r: lookahead.Predictor(p, T=0.5, derivative_method="finite-difference",
                                      finite_difference_step=1j), r"^finite_difference_step = 1j"),
    (lambda p, r: lookahead.IntegratorConfig("euler", step_count=2.0), r"^step_count = 2.0 is a float"),
    (lambda p, r: lookahead.IntegratorConfig("euler", step_count=-(2**70)), r"^step_count = -1180.* out of range"),
    (lambda p, r: lookahead.IntegratorConfig("euler", step_size=math.nan), r"^step_size = nan"),
    (lambda p, r: lookahead.IntegratorConfig("cvodes-bdf", rtol=None), r"^rtol is None"),
    (lambda p, r: lookahead.IntegratorConfig("cvodes-bdf", max_steps=2**64), r"^max_steps = 18446744073709551616 is out of range"),
    (lambda p, r: lookahead.BoundaryRange(0.1, 2.0, 2**40), r"^points = 1099511627776 is out of range; must be an integer in \[2, "),
    (lambda p, r: lookahead.BoundaryRange(math.nan, 2.0), r"^min = nan"),
    (lambda p, r: lookahead.BoundaryConfirmation(threads=2**31), r"^threads = 2147483648 is out of range"),
    (lambda p, r: lookahead.BoundaryConfirmation(t_final=1j), r"^t_final = 1j is complex"),
    (lambda p, r: lookahead.find_case_boundaries(p, [0.5], alpha=math.nan), r"^alpha = nan"),
    (lambda p, r: lookahead.find_case_boundaries(p, [0.5], analytic=math.nan), r"^analytic = nan"),
    (lambda p, r: lookahead.find_case_boundaries_in_alpha(p, [0.5], T=None), r"^T is None"),
    (lambda p, r: lookahead.find_case_boundaries(p, [None]), r"^target\[0\] is None"),
    (lambda p, r: lookahead.compare_lookaheads(p, math.nan, [0.3, 0.0], [0.0], 0.5, [("rk4", 10)]),
     r"^t = nan"),
    (lambda p, r: lookahead.compare_lookaheads(p, 0.0, [0.3, 0.0], [0.0], 0.5, [("rk4", 10**12)]),
     r"^settings\[0\].step_count = 1000000000000 is out of range"),
    (lambda p, r: lookahead.compare_lookaheads(p, 0.0, [0.3, 0.0], [0.0], 0.5,
                                               [("cvodes-bdf", 1e-6j)]),
     r"^settings\[0\].tolerance = 1e-06j is complex"),
    (lambda p, r: lookahead.compare_lookaheads(p, 0.0, [0.3, 0.0], [0.0], 0.5, [("rk4", 10)],
                                               timing_batches=2**40),
     r"^timing_batches = 1099511627776 is out of range"),
    (lambda p, r: lookahead.LtiPlant([[1.0, 1j]], [[1.0]], [[1.0]]), r"^A\[0, 1\] = 1j is complex"),
    (lambda p, r: lookahead.InvertedPendulumPlant(a=1j), r"^a = 1j is complex"),
    (lambda p, r: lookahead.InvertedPendulumPlant(b=None), r"^b is None"),
    (lambda p, r: lookahead.UnicyclePointAheadPlant(lookahead_distance=math.nan),
     r"^lookahead_distance = nan"),
    (lambda p, r: lookahead.make_position_with_drag(1j), r"^a = 1j is complex"),
    (lambda p, r: lookahead.make_single_integrator(10**12), r"^dimension = 1000000000000 is out of range"),
    (lambda p, r: lookahead.make_random_stable_lti(3, 1, seed=-1),
     r"^seed = -1 is out of range; must be an integer in \[0, 4294967295\]"),
    (lambda p, r: lookahead.Plant(10**12, 1), r"^state_dimension = 1000000000000 is out of range"),
    (lambda p, r: lookahead.GainSchedule(math.nan), r"^alpha = nan"),
    (lambda p, r: lookahead.GainSchedule.ramp(1.0, 2.0, 1j), r"^ramp_time = 1j is complex"),
    (lambda p, r: lookahead.GainSchedule(2.0).value(None), r"^t is None"),
    (lambda p, r: r.value(1j), r"^t = 1j is complex"),
    (lambda p, r: p.f(math.nan, [0.0, 0.0], [0.0]), r"^t = nan"),
    (lambda p, r: lookahead.Predictor(p, T=0.5).predict(1j, [0.0, 0.0], [0.0]), r"^t = 1j is complex"),
    (lambda p, r: lookahead.NewtonFlowController(p, r, T=0.15).input_rate(None, [0.0, 0.0], [0.0]),
     r"^t is None"),
    (lambda p, r: lookahead.find_case_boundaries(p, [0.5], loops=[("euler", 1j)]),
     r"^loops\[0\].dt = 1j is complex"),
    (lambda p, r: lookahead.compare_lookaheads(p, 0.0, [0.3, 0.0], [0.0], 0.5, [("rk4", 10)],
                                               agreement=True, agreement_horizons=[0.5, math.nan]),
     r"^agreement_horizons\[1\] = nan"),
])
def test_every_number_keyword_refuses_nan_complex_none_and_out_of_range_by_name(
        pendulum, target, call, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=message):
            call(pendulum, target)


@pytest.mark.parametrize("make, field, value, message", [
    (lambda: lookahead.IntegratorConfig("euler"), "step_count", 10**12,
     r"^step_count = 1000000000000 is out of range; must be an integer in \[-2147483648, "),
    (lambda: lookahead.IntegratorConfig("euler"), "step_size", 1j, r"^step_size = 1j is complex"),
    (lambda: lookahead.IntegratorConfig("cvodes-bdf"), "rtol", math.nan, r"^rtol = nan"),
    (lambda: lookahead.IntegratorConfig("cvodes-bdf"), "max_steps", 2.5, r"^max_steps = 2.5 is a float"),
    (lambda: lookahead.BoundaryRange(), "points", 10**12, r"^points = 1000000000000 is out of range"),
    (lambda: lookahead.BoundaryRange(), "min", None, r"^min is None"),
    (lambda: lookahead.BoundaryConfirmation(), "threads", 1.5, r"^threads = 1.5 is a float"),
    (lambda: lookahead.BoundaryConfirmation(), "t_final", math.nan, r"^t_final = nan"),
])
def test_number_attributes_refuse_what_their_constructors_refuse(make, field, value, message):
    settings = make()
    with pytest.raises(ValueError, match=message):
        setattr(settings, field, value)
    setattr(settings, field, None if field == "step_size" else getattr(settings, field))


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
