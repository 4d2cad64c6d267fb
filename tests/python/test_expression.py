"""Expression plants and references from strings (lookahead::expression): the expression
pendulum gives the built-in plant's trajectory, a bad expression raises ExpressionError (a
ValueError) with field, index and symbol."""
import math

import numpy as np
import pytest

import lookahead
from conftest import relative_difference

# The expression a*sin(x1) - b*x2 + u1 is evaluated as written (the tape keeps the order of
# the sum's terms), the same operations as the C++ plant; 1e-12 is the required bound.
SAME_ARITHMETIC = 1e-12


def expression_pendulum(evaluator="tape"):
    return lookahead.ExpressionPlant(
        states=["x1", "x2"], inputs=["u1"], parameters={"a": 1.0, "b": 0.2},
        f=["x2", "a*sin(x1) - b*x2 + u1"], h=["x1"], name="expression-pendulum",
        evaluator=evaluator)


@pytest.mark.parametrize("evaluator", ["tape", "muparser", "compiled"])
def test_expression_pendulum_tracks_as_the_built_in_plant(pendulum, target, evaluator,
                                                          tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))  # "compiled" caches here, not in home
    plant = expression_pendulum(evaluator)
    assert plant.has_analytic_jacobians and plant.name == "expression-pendulum"
    expected = lookahead.simulate(pendulum, target, T=0.15, alpha=20, t_final=35,
                                  error_window=(5, 35))
    actual = lookahead.simulate(plant, target, T=0.15, alpha=20, t_final=35,
                                error_window=(5, 35))
    assert relative_difference(actual.states, expected.states) <= SAME_ARITHMETIC
    assert relative_difference(actual.metrics.error_integral,
                               expected.metrics.error_integral) <= SAME_ARITHMETIC


def test_compiled_evaluator_without_a_compiler_is_a_value_error(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("LOOKAHEAD_CC", "/nonexistent/cc")
    with pytest.raises(lookahead.ExpressionError) as error:
        expression_pendulum("compiled")
    assert isinstance(error.value, ValueError)
    assert "LOOKAHEAD_CC='/nonexistent/cc' cannot be run" in str(error.value)
    assert error.value.field == "evaluator"
    assert list((tmp_path / "lookahead").iterdir()) == []  # nothing left behind


def test_symbolic_jacobians(pendulum):
    plant = expression_pendulum()
    x, u = np.array([0.4, -0.1]), np.array([0.2])
    for exact, symbolic in zip(pendulum.jacobians(0.0, x, u), plant.jacobians(0.0, x, u)):
        assert relative_difference(symbolic, exact) <= SAME_ARITHMETIC
    assert "cos(x1)" in plant.derivatives["dfdx"][1][0]


def test_expression_reference_equals_the_sinusoid(pendulum, target):
    reference = lookahead.ExpressionReference("r0 + amp*sin(t)",
                                              parameters={"r0": math.pi / 6, "amp": math.pi / 8})
    for t in (0.0, 0.7, 12.5):
        assert abs(reference.value(t)[0] - target.value(t)[0]) <= 1e-15
        # r'(t) = amp cos t, by symbolic differentiation.
        assert abs(reference.derivative(t)[0] - math.pi / 8 * math.cos(t)) <= 1e-15
    a = lookahead.simulate(pendulum, reference, T=0.15, alpha=20, t_final=10)
    b = lookahead.simulate(pendulum, target, T=0.15, alpha=20, t_final=10)
    assert relative_difference(a.states, b.states) <= SAME_ARITHMETIC


def test_a_bad_expression_names_field_index_and_symbol():
    with pytest.raises(lookahead.ExpressionError) as raised:
        lookahead.ExpressionPlant(states=["x1", "x2"], inputs=["u1"], f=["x2", "sin(x1) + w"],
                                  h=["x1"])
    error = raised.value
    assert isinstance(error, ValueError)
    assert (error.field, error.index, error.symbol) == ("f", 1, "w")
    assert "w" in str(error)
    with pytest.raises(lookahead.ExpressionError) as raised:
        lookahead.ExpressionPlant(states=["x1"], inputs=["u1"], f=["u1"], h=["x1 + u1"])
    assert raised.value.field == "h"


def test_a_deeply_nested_expression_is_a_value_error_not_a_crash():
    # GiNaC's parser recursed once per level: 10,000 parentheses overflowed the stack and
    # killed the interpreter. The nesting is checked before GiNaC sees the text.
    deep = "(" * 10000 + "x1" + ")" * 10000
    with pytest.raises(lookahead.ExpressionError) as raised:
        lookahead.ExpressionPlant(states=["x1"], inputs=["u1"], f=["u1 + " + deep], h=["x1"])
    assert isinstance(raised.value, ValueError)
    assert (raised.value.field, raised.value.index) == ("f", 0)
    assert "nested 10000 deep" in str(raised.value)
    with pytest.raises(lookahead.ExpressionError) as raised:
        lookahead.ExpressionReference(r=[deep.replace("x1", "t")])
    assert (raised.value.field, raised.value.index) == ("r", 0)


def test_a_subnormal_parameter_is_used_as_given():
    # It raised RuntimeError "floating point underflow." (CLN's floats have no subnormals).
    a = 5e-324 * 7
    plant = lookahead.ExpressionPlant(states=["x1"], inputs=["u1"], parameters={"a": a},
                                      f=["a*x1 + u1"], h=["x1"])
    assert plant.f(0.0, np.array([1.0]), np.array([0.0]))[0] == a
    with pytest.raises(lookahead.ExpressionError) as raised:
        lookahead.ExpressionPlant(states=["x1"], inputs=["u1"], f=["1e-320*x1 + u1"], h=["x1"])
    assert raised.value.field == "f" and "below the normal doubles" in str(raised.value)
