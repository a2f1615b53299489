"""Rational-fit algorithms beyond the paper: relaxed vector fitting and
Sanathanan-Koerner iteration, in scaled frequency.

Stage 3 of the pipeline (algorithms). Both fit a strictly proper rational
function H(s) ~ P(s)/Q(s) of degree M to samples H(i w_k) with weights w_k,
minimising sum_k |w_k (H_fit(i w_k) - H_k)|^2.

* Relaxed vector fitting (Gustavsen & Semlyen 1999; Gustavsen 2006): poles
  are relocated iteratively as zeros of a weighting function sigma(s); the
  partial-fraction basis uses real coefficients for real poles and conjugate
  pairs, so the realisation is real. Unstable poles are reflected into the
  left half-plane after every iteration.
* Sanathanan-Koerner: Levy's linearised problem re-weighted by 1/|Q_prev|,
  which converges to the true (nonlinear) least-squares fit.

Frequencies are scaled by ``omega_scale`` and the data by their largest
magnitude before any least squares; columns are normalised; the condition
numbers of the least-squares matrices are recorded.

Pole/residue convention: ``poles`` holds one entry per real pole and one per
conjugate pair (the member with Im > 0); the real coefficient vector ``c``
has one entry per real pole and two per pair, H(s) = Phi(s) c with
Phi = [1/(s-a)] or [1/(s-a) + 1/(s-a*), i/(s-a) - i/(s-a*)]; the complex
residue of a pair's upper pole is c1 + i c2.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

__all__ = [
    "real_basis",
    "expand",
    "initial_poles",
    "relaxed_vector_fit",
    "fit_coefficients",
    "sk_fit",
    "pole_residue_to_rational",
    "rational_to_pole_residue",
]


def real_basis(s, poles) -> np.ndarray:
    """Partial-fraction basis Phi(s), shape (len(s), n_coef)."""
    s = np.asarray(s, dtype=complex)
    cols = []
    for a in poles:
        if a.imag == 0:
            cols.append(1.0 / (s - a.real))
        else:
            g1 = 1.0 / (s - a)
            g2 = 1.0 / (s - np.conj(a))
            cols.append(g1 + g2)
            cols.append(1j * g1 - 1j * g2)
    return np.stack(cols, axis=1) if cols else np.zeros((s.size, 0), dtype=complex)


def n_coefficients(poles) -> int:
    return sum(1 if a.imag == 0 else 2 for a in poles)


def expand(poles, c):
    """Complex poles and residues, all of them (pairs expanded)."""
    P, R = [], []
    i = 0
    for a in poles:
        if a.imag == 0:
            P.append(complex(a.real))
            R.append(complex(c[i]))
            i += 1
        else:
            r = complex(c[i], c[i + 1])
            P += [complex(a), complex(np.conj(a))]
            R += [r, np.conj(r)]
            i += 2
    return np.array(P), np.array(R)


def _canonical(z, tol=1e-10):
    """Keep real poles and the Im > 0 member of each pair; reflect unstable ones."""
    z = np.asarray(z, dtype=complex)
    z = np.where(z.real > 0, -z.real + 1j * z.imag, z)
    out = []
    for p in z:
        if abs(p.imag) <= tol * abs(p):
            out.append(complex(p.real, 0.0))
        elif p.imag > 0:
            out.append(p)
    return np.array(out)


def initial_poles(order: int, w_lo: float, w_hi: float) -> np.ndarray:
    """Starting poles: complex pairs -w/100 +- i w, log-spaced over [w_lo, w_hi]
    (plus one real pole for odd order), in the scaled variable."""
    n_pairs = order // 2
    w = np.logspace(np.log10(w_lo), np.log10(w_hi), max(n_pairs, 1))[:n_pairs]
    poles = list(-w / 100.0 + 1j * w)
    if order % 2:
        poles.append(complex(-np.sqrt(w_lo * w_hi), 0.0))
    return np.array(poles)


def _lstsq(Ac, b_c, extra_rows=None, extra_rhs=None):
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


def relaxed_vector_fit(s, H, weight, poles, *, n_iter: int = 30, rtol: float = 1e-6, score=None):
    """Relocate ``poles`` by relaxed vector fitting.

    Parameters
    ----------
    s : complex ndarray, shape (n,)
        Scaled Laplace variable (i w / omega_scale).
    H : complex ndarray, shape (n,)
        Scaled data.
    weight : ndarray, shape (n,)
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
    H = np.asarray(H, dtype=complex)
    w = np.asarray(weight, dtype=float)
    cond = np.nan
    it = 0
    best = (np.inf, poles, 0)
    for it in range(1, n_iter + 1):
        Phi = real_basis(s, poles)
        N = Phi.shape[1]
        # unknowns: c (N), d~ (1), c~ (N):  Phi c - H (d~ + Phi c~) = 0
        Ac = np.hstack([Phi, -H[:, None] * np.hstack([np.ones((s.size, 1)), Phi])]) * w[:, None]
        # relaxation: Re sum_k (d~ + Phi c~) = n  (non-triviality)
        scale_row = np.linalg.norm(H * w) / s.size
        rel = np.zeros(2 * N + 1)
        rel[N] = s.size
        rel[N + 1:] = np.sum(Phi.real, axis=0)
        x, cond = _lstsq(Ac, np.zeros(s.size, dtype=complex), rel[None, :] * scale_row,
                         np.array([s.size * scale_row]))
        dt = x[N]
        ct = x[N + 1:]
        if abs(dt) < 1e-8:
            dt = 1e-8 if dt >= 0 else -1e-8
        # zeros of sigma = d~ + Phi c~: eig(A - b c~^T / d~) in real block form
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
        new = _canonical(np.linalg.eigvals(A - np.outer(bvec, ct) / dt))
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

    Returns
    -------
    c : ndarray, shape (n_coef,)
    cond : float
    """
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


def sk_fit(s, H, weight, order, *, n_iter: int = 30, p0_zero: bool = False, rtol: float = 1e-10):
    """Sanathanan-Koerner iteration for H ~ P/Q (Q0 = 1), scaled variables.

    Returns
    -------
    P : ndarray, shape (order,)
    Q : ndarray, shape (order + 1,)
    info : dict
    """
    s = np.asarray(s, dtype=complex)
    H = np.asarray(H, dtype=complex)
    w = np.asarray(weight, dtype=float)
    p_pows = list(range(1 if p0_zero else 0, order))
    q_pows = list(range(1, order + 1))
    Qprev = np.ones(s.size, dtype=complex)
    x_old = None
    cond = np.nan
    it = 0
    for it in range(1, n_iter + 1):
        ww = w / np.abs(Qprev)
        cols = [s**k for k in p_pows] + [-H * s**k for k in q_pows]
        Ac = np.stack(cols, axis=1) * ww[:, None]
        x, cond = _lstsq(Ac, H * ww)
        Q = np.concatenate([[1.0], x[len(p_pows):]])
        Qprev = np.polynomial.polynomial.polyval(s, Q)
        if x_old is not None and np.linalg.norm(x - x_old) <= rtol * np.linalg.norm(x):
            break
        x_old = x
    P = np.zeros(order)
    for i, k in enumerate(p_pows):
        P[k] = x[i]
    return P, Q, {"iterations": it, "condition_number": cond}


def pole_residue_to_rational(poles_full, residues_full):
    """P, Q (lowest power first, Q0 = 1) of sum r/(s - p); real parts kept."""
    poles_full = np.asarray(poles_full, dtype=complex)
    Q = np.array([1.0 + 0j])
    for p in poles_full:
        Q = np.polynomial.polynomial.polymul(Q, [1.0, -1.0 / p])
    P = np.zeros(len(poles_full), dtype=complex)
    for i, (p, r) in enumerate(zip(poles_full, residues_full)):
        term = np.array([-r / p])
        for j, q in enumerate(poles_full):
            if j != i:
                term = np.polynomial.polynomial.polymul(term, [1.0, -1.0 / q])
        P[: len(term)] += term
    return P.real, Q.real


def rational_to_pole_residue(P, Q):
    """Poles (all) and residues of P/Q via the roots of Q (Newton-polished)."""
    poles = np.polynomial.polynomial.polyroots(Q)
    dQ = np.polynomial.polynomial.polyder(Q)
    for _ in range(3):
        poles = poles - np.polynomial.polynomial.polyval(poles, Q) / np.polynomial.polynomial.polyval(poles, dQ)
    res = np.polynomial.polynomial.polyval(poles, P) / np.polynomial.polynomial.polyval(poles, dQ)
    return poles, res
