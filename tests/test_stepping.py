import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose

from infinite_beam import InputError, discretize


def test_zoh_matches_scipy_cont2discrete(rng):
    A = rng.normal(size=(4, 4)) - 3 * np.eye(4)
    B = rng.normal(size=(4, 1))
    h = 0.05
    d = discretize(A, B, h)
    Ad, Bd, *_ = scipy.signal.cont2discrete((A, B, np.eye(4), np.zeros((4, 1))), h, method="zoh")
    assert_allclose(d.Phi, Ad, rtol=1e-12)
    assert_allclose(d.G0, Bd, rtol=1e-12)


def test_first_order_hold_is_exact_for_a_ramp():
    # x' = a x + u, u = t: x(h) = (e^{a h} - 1 - a h) / a^2 from x(0) = 0
    a, h = -3.0, 0.2
    d = discretize([[a]], [1.0], h)
    x1 = d.G1[0, 0] * h  # u0 = 0, u1 = h
    assert_allclose(x1, (np.exp(a * h) - 1 - a * h) / a**2, rtol=1e-14)
    assert_allclose(d.G0[0, 0], (np.exp(a * h) - 1) / a, rtol=1e-14)


def test_badly_scaled_system_is_accurate():
    # balancing keeps expm accurate when rows differ by many decades
    A = np.array([[-1.0, 1e12], [-1e-12, -2.0]])
    B = np.array([1.0, 0.0])
    T = np.diag([1.0, 1e-12])  # A = T A0 T^-1 with A0 well scaled
    A0 = np.linalg.solve(T, A @ T)
    d = discretize(A, B, 0.1)
    d0 = discretize(A0, np.linalg.solve(T, B), 0.1)
    assert_allclose(d.Phi, T @ d0.Phi @ np.linalg.inv(T), rtol=1e-10)


@pytest.mark.parametrize("h", [0.0, -1e-7, float("nan")])
def test_bad_step(h):
    with pytest.raises(InputError, match=r"time step h \[s\]"):
        discretize([[-1.0]], [1.0], h)
