import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose

from infinite_beam import InputError, discretize
from infinite_beam.stepping import StepKernel, real_modal_form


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


def test_the_quadratic_rational_step_is_exact_for_a_parabola(rng):
    # x' = A x + B q, y = C x with q(t) = 1 + 2 t - 3 t^2 / 2 on the steps t_n = n h (from x(0) = 0, with
    # q(-h) given by the same parabola): the quadratic step (through q_{n-2}, q_{n-1}, q_n) is exact to
    # rounding, the reference the exact solution by one matrix exponential of the system driven by its
    # input's polynomial chain [q, q', q''] (an independent augmentation); the linear step is not
    from types import SimpleNamespace

    import scipy.linalg

    from infinite_beam.stepping import RationalPart

    n, h = 5, 0.07
    A = rng.normal(size=(n, n)) - 3 * np.eye(n)
    ss = SimpleNamespace(A=A, B=rng.normal(size=(n, 1)), C=rng.normal(size=(1, n)))
    q = lambda t: 1.0 + 2.0 * t - 1.5 * t * t  # noqa: E731
    big = np.zeros((n + 3, n + 3))
    big[:n, :n], big[:n, n] = A, ss.B[:, 0]
    big[n, n + 1] = big[n + 1, n + 2] = 1.0  # [q, q', q''] of the parabola
    z0 = np.concatenate([np.zeros(n), [q(0.0), 2.0, -3.0]])
    errs = {}
    for quadratic in (True, False):
        rp = RationalPart(ss, h, quadratic=quadratic)
        qs = [q(-h), q(0.0)]
        for k in range(1, 11):
            xp, y = rp.predict(qs[-1], qs[-2])
            qn = q(k * h)
            y = y + rp.CG_new @ [qn]
            rp.commit(xp, qn)
            qs.append(qn)
        exact = (scipy.linalg.expm(big * 10 * h) @ z0)[:n]
        errs[quadratic] = np.abs(rp.x - exact).max() / np.abs(exact).max()
        assert_allclose(y, ss.C @ rp.x, rtol=1e-12)
    assert errs[True] <= 1e-12 and errs[False] >= 1e-6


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


def test_real_modal_form_reconstructs_the_matrix(rng):
    # real and complex eigenvalues: A = T Am T^-1 with Am real block diagonal
    A = rng.normal(size=(7, 7)) - 2 * np.eye(7)
    T, Am = real_modal_form(A)
    assert_allclose(T @ Am @ np.linalg.inv(T), A, atol=1e-12 * np.abs(A).max())
    off = Am.copy()
    i = 0
    while i < 7:  # strip the 1 x 1 and 2 x 2 blocks: nothing may be left
        k = 2 if i + 1 < 7 and Am[i, i + 1] != 0 else 1
        off[i:i + k, i:i + k] = 0
        i += k
    assert np.all(off == 0)
    # a Jordan block has no modal basis: None, and the kernel stays dense
    J = np.array([[-1.0, 1.0], [0.0, -1.0]])
    assert real_modal_form(J) is None
    assert not StepKernel(J, [0.0, 1.0], [1.0, 0.0], 0.1, modal=True).modal


def test_modal_kernel_steps_the_dense_kernel(rng):
    # the same system through both kernels under a random ramped input: the first p states and the
    # outputs agree to rounding (measured <= 1.0e-13 of the peak over five random systems; the port fits:
    # 3.6e-14 .. 1.0e-11)
    n, p = 9, 2
    A = rng.normal(size=(n, n)) - 3 * np.eye(n)
    B, c = rng.normal(size=(n, p)), rng.normal(size=(p, n))
    dense, modal = StepKernel(A, B, c, 0.05), StepKernel(A, B, c, 0.05, modal=True)
    assert modal.modal and modal.m == n + p
    nnz = np.count_nonzero(modal.matrix[:modal.m, :modal.m])
    assert nnz <= 2 * n + p * (n + p)  # blocks of <= 2 per mode, p dense rows for the kept states
    for _ in range(200):
        u0, du = rng.normal(size=p), rng.normal(size=p)
        bd, bm = dense.advance(u0, du), modal.advance(u0, du)
        assert_allclose(bm[:p], bd[:p], rtol=0, atol=1e-11 * np.abs(bd[:p]).max())
        assert_allclose(bm[-p:], bd[-p:], rtol=0, atol=1e-11 * np.abs(bd[-p:]).max())
