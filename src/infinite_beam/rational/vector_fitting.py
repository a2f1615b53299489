"""Relaxed vector fitting (Gustavsen & Semlyen 1999; Gustavsen 2006) in
scaled frequency, for scalar or matrix-valued data with common poles.

Poles are relocated iteratively as zeros of a weighting function sigma(s); the
partial-fraction basis (``basis``) uses real coefficients for real poles and
conjugate pairs, so the realisation is real. Unstable poles are reflected
into the left half-plane after every iteration. Data of shape (n, m) are m
responses (e.g. the independent entries of a symmetric p x p matrix) fitted
with one set of poles; (n,) is the case m = 1.

Frequencies are scaled by the caller and the data by their largest
magnitude before any least squares; columns are normalised; the condition
numbers of the least-squares matrices are recorded.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from .basis import canonical, real_basis

__all__ = ["relaxed_vector_fit", "weighted_system", "fit_coefficients", "lstsq_scaled"]


def lstsq_scaled(Ac, b_c, extra_rows=None, extra_rhs=None):
    """Real least squares of a complex system, with column scaling."""
    Ar = np.concatenate([Ac.real, Ac.imag])
    br = np.concatenate([b_c.real, b_c.imag])
    if extra_rows is not None:
        Ar = np.vstack([Ar, extra_rows])
        br = np.concatenate([br, extra_rhs])
    scale = np.linalg.norm(Ar, axis=0)
    scale[scale == 0] = 1.0
    As = Ar / scale
    x, _, _, sv = scipy.linalg.lstsq(As, br, lapack_driver="gelsd")
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    return x / scale, cond


def _columns(H, weight):
    """Data and weights as (n, m) arrays."""
    H = np.asarray(H, dtype=complex)
    H2 = H[:, None] if H.ndim == 1 else H
    w = np.asarray(weight, dtype=float)
    w2 = np.broadcast_to(w[:, None] if w.ndim == 1 else w, H2.shape)
    return H2, w2


def _sigma_system(s, H2, w2, poles):
    """The pole-identification least squares: unknowns c_1 .. c_m (N each),
    d~ (1), c~ (N), rows Phi c_j - H_j (d~ + Phi c~) = 0 per response j, plus
    the relaxation Re sum_k (d~ + Phi c~) = n (non-triviality)."""
    Phi = real_basis(s, poles)
    n, N = Phi.shape
    m = H2.shape[1]
    blocks = []
    for j in range(m):
        own = np.zeros((n, m * N), dtype=complex)
        own[:, j * N:(j + 1) * N] = Phi
        blocks.append(np.hstack([own, -H2[:, j:j + 1] * np.hstack([np.ones((n, 1)), Phi])]) * w2[:, j:j + 1])
    Ac = blocks[0] if m == 1 else np.vstack(blocks)
    scale_row = np.linalg.norm(H2 * w2) / n
    rel = np.zeros(m * N + N + 1)
    rel[m * N] = n
    rel[m * N + 1:] = np.sum(Phi.real, axis=0)
    return Ac, rel[None, :] * scale_row, np.array([n * scale_row]), m * N


def _sigma_zeros(poles, dt, ct):
    """Zeros of sigma = d~ + Phi c~: eig(A - b c~^T / d~) in real block form."""
    N = ct.size
    A = np.zeros((N, N))
    bvec = np.zeros(N)
    i = 0
    for a in poles:
        if a.imag == 0:
            A[i, i] = a.real
            bvec[i] = 1.0
            i += 1
        else:
            A[i:i + 2, i:i + 2] = [[a.real, a.imag], [-a.imag, a.real]]
            bvec[i] = 2.0
            i += 2
    return canonical(np.linalg.eigvals(A - np.outer(bvec, ct) / dt))


def relaxed_vector_fit(s, H, weight, poles, *, n_iter: int = 30, rtol: float = 1e-6, score=None):
    """Relocate ``poles`` by relaxed vector fitting.

    Parameters
    ----------
    s : complex ndarray, shape (n,)
        Scaled Laplace variable (i w / omega_scale).
    H : complex ndarray, shape (n,) or (n, m)
        Scaled data (m responses with common poles).
    weight : ndarray, shape (n,) or (n, m)
    poles : complex ndarray
        Starting poles (canonical form).
    score : callable, optional
        poles -> error of the fit with these poles; if given, the poles of
        the best-scoring iterate are returned (the iteration need not
        improve monotonically once it is near convergence).

    Returns
    -------
    poles : complex ndarray
    info : dict
        ``iterations``, ``condition_number`` (last pole-identification step),
        ``best_iteration``.
    """
    s = np.asarray(s, dtype=complex)
    H2, w2 = _columns(H, weight)
    cond = np.nan
    it = 0
    best = (np.inf, poles, 0)
    for it in range(1, n_iter + 1):
        Ac, rel_row, rel_rhs, n_own = _sigma_system(s, H2, w2, poles)
        x, cond = lstsq_scaled(Ac, np.zeros(Ac.shape[0], dtype=complex), rel_row, rel_rhs)
        dt = x[n_own]
        if abs(dt) < 1e-8:
            dt = 1e-8 if dt >= 0 else -1e-8
        new = _sigma_zeros(poles, dt, x[n_own + 1:])
        converged = (len(new) == len(poles)
                     and np.max(np.abs(np.sort_complex(new) - np.sort_complex(poles))
                                / np.abs(np.sort_complex(poles))) < rtol)
        poles = new
        if score is not None:
            err = score(poles)
            if err < best[0]:
                best = (err, poles, it)
        if converged:
            break
    if score is not None and np.isfinite(best[0]):
        return best[1], {"iterations": it, "condition_number": cond, "best_iteration": best[2]}
    return poles, {"iterations": it, "condition_number": cond, "best_iteration": it}


def weighted_system(s, H, weight, poles):
    """The real-stacked, column-scaled weighted least-squares system of the
    coefficients for fixed poles: minimise ||As x - br||, c = x / scale.

    Returns
    -------
    As : ndarray, shape (2 n, n_coef)
    br : ndarray, shape (2 n,)
    scale : ndarray, shape (n_coef,)
    """
    Phi = real_basis(s, poles) * weight[:, None]
    b = H * weight
    Ar = np.concatenate([Phi.real, Phi.imag])
    br = np.concatenate([b.real, b.imag])
    scale = np.linalg.norm(Ar, axis=0)
    scale[scale == 0] = 1.0
    return Ar / scale, br, scale


def fit_coefficients(s, H, weight, poles, *, eq_rows=None, eq_rhs=None):
    """Weighted least-squares coefficients c for fixed poles, with optional
    linear equality constraints eq_rows @ c = eq_rhs (KKT system).

    H of shape (n, m) gives one coefficient vector per response (columns of
    c, shape (n_coef, m)), each fitted alone with the common poles.

    Returns
    -------
    c : ndarray, shape (n_coef,) or (n_coef, m)
    cond : float
    """
    if np.ndim(H) == 2:
        H2, w2 = _columns(H, weight)
        rhs = np.zeros((H2.shape[1],)) if eq_rhs is None else np.asarray(eq_rhs, dtype=float)
        cols = [fit_coefficients(s, H2[:, j], w2[:, j], poles, eq_rows=eq_rows,
                                 eq_rhs=None if eq_rhs is None else rhs[..., j]) for j in range(H2.shape[1])]
        return np.stack([c for c, _ in cols], axis=1), max(k for _, k in cols)
    As, br, scale = weighted_system(s, H, weight, poles)
    if eq_rows is None or len(eq_rows) == 0:
        x, _, _, sv = scipy.linalg.lstsq(As, br, lapack_driver="gelsd")
        return x / scale, float(sv[0] / sv[-1])
    E = np.atleast_2d(eq_rows) / scale
    e = np.atleast_1d(eq_rhs)
    # normalise constraint rows
    en = np.linalg.norm(E, axis=1)
    en[en == 0] = 1.0
    E = E / en[:, None]
    e = e / en
    n, m = As.shape[1], E.shape[0]
    K = np.zeros((n + m, n + m))
    K[:n, :n] = As.T @ As
    K[:n, n:] = E.T
    K[n:, :n] = E
    rhs = np.concatenate([As.T @ br, e])
    sol, *_ = scipy.linalg.lstsq(K, rhs, lapack_driver="gelsd")
    sv = scipy.linalg.svdvals(As)
    return sol[:n] / scale, float(sv[0] / sv[-1])
