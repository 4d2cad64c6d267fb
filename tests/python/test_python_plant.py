"""A Python subclass of Plant: the built-in plant's trajectory to 1e-12, its f, h and Jacobians
reached from C++, central differences when it gives no Jacobians, and its mistakes reported."""
import math

import numpy as np
import pytest

import lookahead
from conftest import PythonPendulum, PythonPendulumWithoutJacobians, relative_difference

# The same arithmetic (the Python plant repeats the C++ plant's operations in order), but the
# built-in plant runs the compiled fixed-size Euler loop and the Python one the virtual loop:
# rounding may differ in the last bit and a stable loop keeps that below 1e-15; 1e-12 is the
# issue's bound.
SAME_ARITHMETIC = 1e-12


def test_evaluations_equal_the_built_in_plant(pendulum):
    python = PythonPendulum()
    x, u = np.array([0.3, -0.7]), np.array([0.25])
    np.testing.assert_array_equal(python.f(0.0, x, u), pendulum.f(0.0, x, u))
    assert python.has_analytic_jacobians and python.has_analytic_output_jacobian
    assert (python.state_dimension, python.input_dimension, python.output_dimension) == (2, 1, 1)
    assert python.name == "python-pendulum"


@pytest.mark.parametrize("T, alpha", [(0.15, 20.0), (0.2, 8.0), (2.0, 1.0)])
def test_trajectory_equals_the_built_in_plant(pendulum, target, T, alpha):
    built_in = lookahead.simulate(pendulum, target, T=T, alpha=alpha, t_final=35,
                                  error_window=(5, 35))
    python = lookahead.simulate(PythonPendulum(), target, T=T, alpha=alpha, t_final=35,
                                error_window=(5, 35))
    assert relative_difference(python.states, built_in.states) <= SAME_ARITHMETIC
    assert relative_difference(python.inputs, built_in.inputs) <= SAME_ARITHMETIC
    assert relative_difference(python.metrics.error_integral,
                               built_in.metrics.error_integral) <= SAME_ARITHMETIC
    assert python.lookahead_statistics.rhs_evaluations == \
        built_in.lookahead_statistics.rhs_evaluations


@pytest.mark.parametrize("method", ["rk4", "cvodes-bdf"])
def test_prediction_equals_the_built_in_plant(pendulum, method):
    x, u = np.array([0.3, -0.7]), np.array([0.25])
    expected = lookahead.Predictor(pendulum, T=0.5, lookahead=method).predict(1.0, x, u)
    actual = lookahead.Predictor(PythonPendulum(), T=0.5, lookahead=method).predict(1.0, x, u)
    for e, a in zip(expected, actual):
        assert relative_difference(a, e) <= SAME_ARITHMETIC


def test_without_jacobians_the_library_differences_f_and_h(pendulum):
    plant = PythonPendulumWithoutJacobians()
    assert not plant.has_analytic_jacobians and not plant.has_analytic_output_jacobian
    x, u = np.array([0.3, -0.7]), np.array([0.25])
    dfdx, dfdu = plant.jacobians(0.0, x, u)
    exact_dfdx, exact_dfdu = pendulum.jacobians(0.0, x, u)
    # Central differences with h = cbrt(eps) max(1, |z|): error about eps^(2/3) ~ 4e-11.
    np.testing.assert_allclose(dfdx, exact_dfdx, rtol=0, atol=1e-9)
    np.testing.assert_allclose(dfdu, exact_dfdu, rtol=0, atol=1e-9)
    np.testing.assert_allclose(plant.output_jacobian(x), [[1.0, 0.0]], rtol=0, atol=1e-9)
    prediction = lookahead.Predictor(plant, T=0.15, lookahead="euler").predict(0.0, x, u)
    exact = lookahead.Predictor(pendulum, T=0.15, lookahead="euler").predict(0.0, x, u)
    assert relative_difference(prediction.g, exact.g) <= SAME_ARITHMETIC  # g needs no Jacobian
    # dg/du through 100 differenced Jacobians: each about 1e-10 off, summed over the steps.
    assert relative_difference(prediction.dg_du, exact.dg_du) <= 1e-8


def test_callbacks_receive_copies_and_may_keep_them():
    class Recording(PythonPendulum):
        def __init__(self):
            super().__init__()
            self.seen = []

        def f(self, t, x, u):
            self.seen.append((t, x, u))
            return super().f(t, x, u)

    plant = Recording()
    lookahead.Predictor(plant, T=0.1, lookahead=lookahead.IntegratorConfig(
        "euler", step_count=4)).predict(0.0, [0.1, 0.0], [0.0], with_state_jacobian=False)
    # Euler from x = (0.1, 0): each step moves x, so the kept states must all differ.
    states = [tuple(x) for _, x, _ in plant.seen]
    assert len(states) >= 4 and len(set(states)) == len(states)
    assert states[0] == (0.1, 0.0)


def test_wrong_shapes_from_python_methods_are_value_errors_naming_the_method(target):
    class WrongF(PythonPendulum):
        def f(self, t, x, u):
            return [0.0, 0.0, 0.0]

    class WrongJacobian(PythonPendulum):
        def jacobians(self, t, x, u):
            return [[0.0, 1.0]], [[0.0], [1.0]]

    with pytest.raises(ValueError, match=r"Plant\.f returned shape \(3,\); must be \(2,\)"):
        lookahead.simulate(WrongF(), target, T=0.15, t_final=0.1)
    with pytest.raises(ValueError, match=r"Plant\.jacobians \(df_dx\) returned shape \(1, 2\)"):
        lookahead.Predictor(WrongJacobian(), T=0.1).predict(0.0, [0.0, 0.0], [0.0])


def test_an_exception_in_a_callback_reaches_the_caller(target):
    class Failing(PythonPendulum):
        def f(self, t, x, u):
            if t > 0.5:
                raise ZeroDivisionError("model undefined beyond t = 0.5")
            return super().f(t, x, u)

    with pytest.raises(ZeroDivisionError, match="beyond t = 0.5"):
        lookahead.simulate(Failing(), target, T=0.15, t_final=2.0)
    # Through CVODES (a C library) too: its callbacks never throw through C frames.
    with pytest.raises(ZeroDivisionError):
        lookahead.Predictor(Failing(), T=1.0, lookahead="cvodes-bdf").predict(0.0, [0, 0], [0])


class InterruptedOnConversion:
    """A number whose conversion to float raises KeyboardInterrupt, as a Ctrl-C does when its
    handler runs while NumPy converts a callback's result."""

    def __float__(self):
        raise KeyboardInterrupt


def test_a_keyboard_interrupt_while_converting_a_result_reaches_the_caller(target):
    class Interrupted(PythonPendulum):
        def f(self, t, x, u):
            return [x[1], InterruptedOnConversion()]

    # Not swallowed into "Plant.f returned a list; must be (2,)".
    with pytest.raises(KeyboardInterrupt):
        lookahead.simulate(Interrupted(), target, T=0.15, t_final=1.0)
    with pytest.raises(KeyboardInterrupt):
        lookahead.Predictor(Interrupted(), T=0.5).predict(0.0, [0.0, 0.0], [0.0])


def test_a_subclass_without_f_says_what_is_missing(target):
    class Empty(lookahead.Plant):
        def __init__(self):
            super().__init__(2, 1)

    with pytest.raises(NotImplementedError, match=r"must define (f\(t, x, u\)|h\(x\))"):
        lookahead.simulate(Empty(), target, t_final=0.1)
    with pytest.raises(NotImplementedError, match=r"must define f\(t, x, u\)"):
        Empty().f(0.0, [0.0, 0.0], [0.0])

    class NoState(lookahead.Plant):
        def __init__(self):
            super().__init__(0, 1)

    with pytest.raises(ValueError, match="state_dimension = 0; must be >= 1"):
        NoState()
