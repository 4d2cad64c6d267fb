"""LTI plants: Predictor's g and dg/du (and dg/dx) equal the closed form of paper Eqs. 17-18,
g = C (e^{AT} x + Gamma_T u + gamma_T), dg/du = C Gamma_T, dg/dx = C e^{AT}, computed here
independently by NumPy's eigendecomposition (A with distinct eigenvalues, none zero)."""
import numpy as np
import pytest

import lookahead
from conftest import relative_difference

# A 3-state, 2-input, 2-output plant with an offset; eigenvalues of A are distinct and nonzero.
A = np.array([[-1.0, 0.5, 0.0], [0.2, -2.0, 1.0], [0.3, 0.0, -0.5]])
B = np.array([[1.0, 0.0], [0.5, 1.0], [0.0, 2.0]])
C = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, -1.0]])
D = np.array([0.1, -0.2, 0.3])
X = np.array([0.4, -0.3, 1.2])
U = np.array([0.7, -0.1])
T = 0.8


def closed_form(A, B, C, d, x, u, T):
    """e^{AT} = V diag(e^{lambda T}) V^-1 and int_0^T e^{As} ds = V diag((e^{lambda T} - 1) /
    lambda) V^-1, so g = C (e^{AT} x + int e^{As} ds (B u + d))."""
    eigenvalues, V = np.linalg.eig(A)
    V_inverse = np.linalg.inv(V)
    transition = (V @ np.diag(np.exp(eigenvalues * T)) @ V_inverse).real
    integral = (V @ np.diag(np.expm1(eigenvalues * T) / eigenvalues) @ V_inverse).real
    g = C @ (transition @ x + integral @ (B @ u + d))
    return g, C @ integral @ B, C @ transition


@pytest.fixture
def plant():
    return lookahead.LtiPlant(A, B, C, d=D)


def test_the_plant_holds_the_matrices_given(plant):
    np.testing.assert_array_equal(plant.A, A)
    np.testing.assert_array_equal(plant.B, B)
    np.testing.assert_array_equal(plant.C, C)
    np.testing.assert_array_equal(plant.d, D)
    assert (plant.state_dimension, plant.input_dimension, plant.output_dimension) == (3, 2, 2)
    np.testing.assert_allclose(plant.f(0.0, X, U), A @ X + B @ U + D, rtol=1e-15, atol=1e-15)


def test_analytic_method_is_the_closed_form(plant):
    g, dg_du, dg_dx = closed_form(A, B, C, D, X, U, T)
    prediction = lookahead.Predictor(plant, T=T, derivative_method="analytic").predict(0.0, X, U)
    # Two exact formulas (the library's block matrix exponential, NumPy's eigenvectors): both
    # round to about cond(V) eps ~ 1e-15; 1e-12 leaves a margin of 1000.
    assert relative_difference(prediction.g, g) <= 1e-12
    assert relative_difference(prediction.dg_du, dg_du) <= 1e-12
    assert relative_difference(prediction.dg_dx, dg_dx) <= 1e-12


@pytest.mark.parametrize("lookahead_config, tolerance", [
    # RK4 with h = T / 1000: global error about T h^4 max|lambda|^5 / 120 ~ 1e-13 here.
    (lookahead.IntegratorConfig("rk4", step_count=1000), 1e-11),
    # CVODES BDF at rtol 1e-12: the solver's error, about 100 rtol at most over [0, T].
    (lookahead.IntegratorConfig("cvodes-bdf", rtol=1e-12, atol=1e-14), 1e-9),
    (lookahead.IntegratorConfig("odeint-dopri5", rtol=1e-12, atol=1e-14), 1e-9),
])
def test_integrator_sensitivities_converge_to_the_closed_form(plant, lookahead_config, tolerance):
    g, dg_du, dg_dx = closed_form(A, B, C, D, X, U, T)
    prediction = lookahead.Predictor(plant, T=T, lookahead=lookahead_config).predict(0.0, X, U)
    assert relative_difference(prediction.g, g) <= tolerance
    assert relative_difference(prediction.dg_du, dg_du) <= tolerance
    assert relative_difference(prediction.dg_dx, dg_dx) <= tolerance


def test_euler_is_the_exact_discrete_map(plant):
    """Forward Euler with N steps: x_N = M^N x + sum_i M^i h (B u + d), M = I + h A; its dg/du
    is the exact derivative of that map."""
    N = 100
    h = T / N
    M = np.eye(3) + h * A
    x, dx_du = X.copy(), np.zeros((3, 2))
    for _ in range(N):
        x, dx_du = M @ x + h * (B @ U + D), M @ dx_du + h * B
    prediction = lookahead.Predictor(plant, T=T, lookahead="euler").predict(0.0, X, U)
    # The same N steps in another order of operations: rounding only, N eps ~ 2e-14.
    assert relative_difference(prediction.g, C @ x) <= 1e-13
    assert relative_difference(prediction.dg_du, C @ dx_du) <= 1e-13


def test_position_example_continuous_boundary_is_one_over_alpha_minus_a():
    """Proposition 2: the continuous loop of the position example is stable iff
    T > 1 / (alpha - a); with the exact (analytic) lookahead that is where T* lies."""
    a, alpha = -1.0, 1.0
    plant = lookahead.make_position_with_drag(a, ramp_slope=2.0)
    rows = lookahead.find_case_boundaries(
        plant, [0.0], alpha=alpha, T_range=lookahead.BoundaryRange(0.1, 2.0, 60, False),
        loops=[("continuous", 0.0)], sensitivity="analytic")
    assert len(rows) == 1 and len(rows[0]["T_star"]) == 1
    # TOMS 748 to 1e-12 absolute on an indicator evaluated through expm: 1e-10 is ample.
    assert abs(rows[0]["T_star"][0] - 1.0 / (alpha - a)) <= 1e-10
