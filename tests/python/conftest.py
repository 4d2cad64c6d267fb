"""Shared pieces of the Python module's tests: the paper's pendulum-sine case (Fig. 5), a Python
twin of InvertedPendulumPlant, and the relative difference the tolerances are stated in."""
import math
import os

import numpy as np
import pytest

import lookahead

A, B = 1.0, 0.2  # the paper's pendulum (Sec. III.B)


def paper_target():
    """r(t) = pi/6 + (pi/8) sin t, the target of Fig. 5."""
    return lookahead.SinusoidReference(offset=math.pi / 6, amplitude=math.pi / 8, omega=1.0)


def relative_difference(a, b):
    """max |a - b| / max(max |a|, max |b|), the library's RelativeMaxNormDifference."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)))
    return np.max(np.abs(a - b)) / scale if scale > 0 else np.max(np.abs(a - b))


class PythonPendulum(lookahead.Plant):
    """InvertedPendulumPlant written in Python: the same operations in the same order
    (a sin x1 - b x2 + u), so every value equals the C++ plant's to rounding."""

    def __init__(self, a=A, b=B):
        super().__init__(state_dimension=2, input_dimension=1, name="python-pendulum")
        self.a, self.b = a, b

    def f(self, t, x, u):
        return [x[1], self.a * math.sin(x[0]) - self.b * x[1] + u[0]]

    def h(self, x):
        return [x[0]]

    def jacobians(self, t, x, u):
        return [[0.0, 1.0], [self.a * math.cos(x[0]), -self.b]], [[0.0], [1.0]]

    def output_jacobian(self, x):
        return [[1.0, 0.0]]


class PythonPendulumWithoutJacobians(lookahead.Plant):
    """The same plant with f and h only: the library differences them."""

    def __init__(self, a=A, b=B):
        super().__init__(2, 1, name="python-pendulum-fd")
        self.a, self.b = a, b

    def f(self, t, x, u):
        return np.array([x[1], self.a * math.sin(x[0]) - self.b * x[1] + u[0]])

    def h(self, x):
        return x[:1]


@pytest.fixture
def pendulum():
    return lookahead.InvertedPendulumPlant(a=A, b=B)


@pytest.fixture
def target():
    return paper_target()


def source_dir():
    """The repository (LOOKAHEAD_SOURCE_DIR, set by CTest; else two levels above this file)."""
    return os.environ.get("LOOKAHEAD_SOURCE_DIR",
                          os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
