"""Passivity and stability of a fitted boundary stiffness.

A boundary with stiffness
K_fit(s) = c s^alpha + P(s)/Q(s) never delivers net energy through its port
iff it is stable and Im K_fit(i w) >= 0 for every w > 0 (then K_fit(s)/s is
positive real: coupled to any mass and spring k >= 0 it stays stable).

For the dashpot asymptote (alpha = 1) the sign changes of Im K_fit(i w) are
found exactly, as the imaginary-axis zeros of K_fit(s) - K_fit(-s): the
eigenvalues of a pencil of the size of the realisation
(``crossing_frequencies``). For the fractional asymptotes there is no such
test. In both cases ``violation_intervals`` decides every sign from the
pole/residue form itself, on the union of a dense logarithmic grid, a grid
around every resonant pole on the scale of its damping (where Im K_fit
varies fastest), and the crossings with their neighbours. The fit (during
enforcement) and ``RationalFit.check`` call the same function, so they agree.

Enforcement (``enforce``, the point fits; the end fit's own cutting-plane
method is ``matrix_fit``) perturbs the residues (poles fixed): at the
worst frequency of each violating interval the constraint
Im K_fit >= margin |K| w / (w + w_min) is added to a least-squares problem of
the residues with inequality constraints (solved exactly), and the check is
repeated until none is left.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg

from .basis import real_basis
from .vector_fitting import weighted_system

__all__ = ["crossing_frequencies", "violation_intervals", "hermitian_imag_min", "enforce", "residue_qp",
           "constrained_lsq"]


def violation_intervals(imag, poles, w_lo: float, w_hi: float, *, roots=(), n_grid: int = 20000) -> list:
    """Intervals within [w_lo, w_hi] where ``imag(w)`` (Im K_fit) is negative.

    Parameters
    ----------
    imag : callable
        w -> Im K_fit(i w), vectorised, in the units of ``poles`` and w.
    poles : complex array
        Poles of the fit (same frequency unit).
    w_lo, w_hi : float
        Range checked (> 0).
    roots : sequence of float
        Candidate sign changes (e.g. ``crossing_frequencies``).

    Returns
    -------
    list of (lo, hi)
        Each interval is bracketed by the nearest checked points where
        ``imag`` is not negative (or the range ends).
    """
    pts = [np.logspace(np.log10(w_lo), np.log10(w_hi), int(n_grid))]
    for p in np.asarray(poles, dtype=complex):
        if p.imag > 0:
            a = max(-p.real, 1e-12 * abs(p))
            pts.append(p.imag + a * np.linspace(-40.0, 40.0, 161))
    r = np.sort(np.asarray([x for x in roots if w_lo < x < w_hi], dtype=float))
    if r.size:
        pts += [r * (1 - 1e-9), r * (1 + 1e-9), np.sqrt(r[:-1] * r[1:])]
    w = np.unique(np.concatenate(pts))
    w = w[(w >= w_lo) & (w <= w_hi)]
    neg = np.where(np.asarray(imag(w)) < 0)[0]
    out = []
    if neg.size:
        for part in np.split(neg, np.where(np.diff(neg) > 1)[0] + 1):
            out.append((float(w[max(part[0] - 1, 0)]), float(w[min(part[-1] + 1, w.size - 1)])))
    return out


def hermitian_imag_min(K) -> np.ndarray:
    """Smallest eigenvalue of the Hermitian part (K - K^H)/(2i) of each p x p
    matrix in K (shape (..., p, p)); for scalars (any other shape) Im K."""
    K = np.asarray(K, dtype=complex)
    if K.ndim < 2 or K.shape[-1] != K.shape[-2] or K.shape[-1] == 1:
        return K.imag if K.ndim < 2 or K.shape[-1] != 1 else K[..., 0, 0].imag
    herm = (K - np.conj(np.swapaxes(K, -1, -2))) / 2j
    return np.linalg.eigvalsh(herm)[..., 0]


def crossing_frequencies(poles, residues, c_inf, w_max: float) -> list:
    """Frequencies in (0, w_max) where Im K_fit(i w) changes sign, for
    K_fit(s) = D s + sum R / (s - p) (all poles; residues scalar, shape (n,),
    or p x p matrices, shape (n, p, p); D = c_inf, a scalar or p x p).

    Phi(s) = K_fit(s) - K_fit(-s)^T = 2 D s + sum R/(s - p) + sum R^T/(s + p)
    is 2i times the Hermitian part of Im K_fit on the imaginary axis; the
    zeros of det Phi are the finite generalised eigenvalues of the pencil
    ([[A, B], [C, 0]], [[I, 0], [0, -2 D]]) with A = diag(p I, -p I),
    B = [I; I], C = [R.., R^T..]: an eigenvalue test in the size of the
    realisation ((2M + 1) p). Frequencies are scaled by max|p| and K by
    max|R/p| first (measured, scalar: the crossings then lie within 1e-9
    relative of the imaginary axis, also at M = 32, where the roots of the
    polynomial Im K_fit |Q|^2 of degree 2M + 1 are meaningless). The purely
    imaginary eigenvalues (|Re| <= 1e-6 |lambda|) are returned.
    """
    p = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    if r.ndim == 1:
        r = r[:, None, None]
    m = r.shape[-1]
    D = np.asarray(c_inf, dtype=float) * np.eye(m) if np.ndim(c_inf) == 0 else np.asarray(c_inf, dtype=float)
    if p.size == 0 or np.min(np.linalg.eigvalsh(0.5 * (D + D.T))) <= 0:
        return []
    ws = float(np.max(np.abs(p)))
    hs = float(np.max(np.abs(r / p[:, None, None]))) or 1.0
    q = np.repeat(np.concatenate([p, -p]) / ws, m)
    n = q.size
    M1 = np.zeros((n + m, n + m), dtype=complex)
    M1[:n, :n] = np.diag(q)
    M1[:n, n:] = np.tile(np.eye(m), (2 * p.size, 1))
    M1[n:, :n] = np.hstack(list(r) + [R.T for R in r]) / (ws * hs)
    M2 = np.zeros((n + m, n + m), dtype=complex)
    M2[:n, :n] = np.eye(n)
    M2[n:, n:] = -2.0 * D * ws / hs
    lam = scipy.linalg.eigvals(M1, M2) * ws
    lam = lam[np.isfinite(lam)]
    w = lam.imag[(np.abs(lam.real) <= 1e-6 * np.abs(lam)) & (lam.imag > 0)]
    return sorted(float(x) for x in w if x < w_max)


# --------------------------------------------------------------- enforcement
def enforce(problem, cand, margin):
    """The candidate (``problem.Candidate``) of a ``problem.FitProblem`` made passive (a new one).

    First the residues alone are perturbed (``residue_qp``). If that
    costs more than half the fit error again and violations lie below the
    lowest pole, the enforcement is repeated with real poles added at hi,
    hi/3, hi/9 of those intervals, and that result is kept if its fit
    error is 1.5 times smaller. Below the lowest pole the remainder
    K - K_inf of a fractional asymptote behaves like -c s^alpha, which no
    pole of the fit resolves, and the residues alone could only lift it
    by a global change; the added poles keep the change local, where the
    port compliance matters least (measured: Euler-Bernoulli with the
    plain asymptote, shift = 0, b = 4.375e6, k = 0, M = 12: fit error
    1.1e-2 -> 8.7e-4 after enforcement, time-domain error 6.1e-3 ->
    3.6e-4; the default tempered asymptote avoids the cause). Damped
    pairs placed on violations between poles were tried as well: they
    added up to 13 poles for no gain.
    """
    poles = cand.poles
    ints = problem.violations(poles, cand.c)
    cand = dataclasses.replace(cand, violations_found=len(ints))
    if not ints:
        return cand
    plain = residue_qp(problem, cand, ints, margin)
    if not plain.violations_left and plain.err <= 1.5 * cand.err:
        return plain
    cplx = poles[poles.imag != 0]
    low = float(np.min(np.abs(cplx if cplx.size else poles)))  # real poles may sit in the band
    w_floor = 1e-3 * float(problem.st.imag.min())
    extra = sorted({hi / 3.0**j for lo, hi in ints if hi < 0.5 * low for j in range(3)
                    if hi / 3.0**j > max(lo, w_floor)})
    if not extra:
        return plain
    aug = dataclasses.replace(problem.set_poles(cand, np.concatenate([poles, -np.asarray(extra) + 0j])),
                              poles_added=len(extra))
    ints = problem.violations(aug.poles, aug.c)
    if ints:
        aug = residue_qp(problem, aug, ints, margin)
    if aug.violations_left <= plain.violations_left and \
            (plain.violations_left or aug.err < plain.err / 1.5):
        return aug
    return plain


def residue_qp(problem, cand, ints, margin):
    """The candidate with its residues perturbed (QP, poles fixed) until no violation is left."""
    poles, c0 = cand.poles, cand.c
    c = c0
    cands = np.logspace(np.log10(problem.st.imag.min()) - 3, np.log10(problem.st.imag.max()) + 3, 600)
    n_pts = 0
    for _ in range(10):
        extra = [problem.worst_in(poles, c, lo, hi) for lo, hi in ints]
        n_pts += len(extra)
        cands = np.unique(np.concatenate([cands, extra]))
        c = passivity_qp(problem.st, problem.Ht, problem.wt, poles, c, cand.rows, cand.rhs,
                          real_basis(1j * cands, poles).imag, problem.targets(cands, margin))
        ints = problem.violations(poles, c)
        if not ints:
            break
    H0 = real_basis(problem.st, poles) @ c0
    H1 = real_basis(problem.st, poles) @ c
    return dataclasses.replace(
        cand, c=c, err=problem.error(poles, c), points_enforced=n_pts, violations_left=len(ints),
        perturbation=float(np.linalg.norm(problem.wt * (H1 - H0)) / np.linalg.norm(problem.wt * H0)))


def passivity_qp(st, Ht, wt, poles, c0, eq_rows, eq_rhs, G, g):
    """min ||wt (Phi c - Ht)||^2  s.t.  eq_rows c = eq_rhs,  G c >= g, for the
    coefficients c of one response with ``poles`` (``constrained_lsq``)."""
    As, bb, scale = weighted_system(st, Ht, wt, poles)
    return constrained_lsq(As, bb, scale, c0, eq_rows, eq_rhs, G, g)


def constrained_lsq(As, bb, scale, c0, eq_rows, eq_rhs, G, g, *, cache=None):
    """min ||As x - bb||^2 with c = x / scale, s.t. eq_rows c = eq_rhs, G c >= g.

    Solved exactly as a least-distance problem (Lawson & Hanson, "Solving
    Least Squares Problems", ch. 23): the equality constraint is eliminated
    by its null space, the objective is whitened by the SVD of the
    least-squares matrix, and the dual is a non-negative least-squares
    problem (``scipy.optimize.nnls``). If that is numerically infeasible,
    SLSQP from ``c0`` is used instead. Any stacked system works (a p x p
    response: the coefficient vectors of its entries one after the other).
    ``cache``: a dict kept between calls with the same As, bb and equality
    constraints (only G, g change): the null space and the SVD are reused.
    """
    Gs = G / scale
    gn = np.linalg.norm(Gs, axis=1)
    gn[gn == 0] = 1.0
    Gs, gs = Gs / gn[:, None], np.asarray(g, dtype=float) / gn
    cache = {} if cache is None else cache
    if "N" not in cache:
        n = As.shape[1]
        x0, N = np.zeros(n), np.eye(n)
        if eq_rows is not None and len(eq_rows):
            E = np.atleast_2d(eq_rows) / scale
            e = np.asarray(eq_rhs, dtype=float)
            x0 = np.linalg.lstsq(E, e, rcond=None)[0]
            N = scipy.linalg.null_space(E)
        cache.update(x0=x0, N=N, svd=np.linalg.svd(As @ N, full_matrices=False), b=bb - As @ x0)
    x0, N = cache["x0"], cache["N"]
    x = _lsi(cache["svd"], cache["b"], Gs @ N, gs - Gs @ x0)
    if x is not None:
        x = x0 + N @ x
        if np.all(Gs @ x >= gs - 1e-9 * max(1.0, float(np.max(np.abs(gs))))):
            return x / scale
    return _slsqp(As, bb, Gs, gs, eq_rows, eq_rhs, scale, c0)


def _lsi(svd, b, G, h):
    """min ||A y - b|| s.t. G y >= h via LDP/NNLS, A = U S Vt given as ``svd``; None if it fails."""
    U, S, Vt = svd
    if S.size == 0 or S[-1] <= 1e-14 * S[0]:
        return None
    T = Vt.T / S  # y = T (z + U^T b)
    ub = U.T @ b
    Gh = G @ T
    hh = h - Gh @ ub
    if np.all(hh <= 0):
        return T @ ub  # the unconstrained minimiser is feasible
    Em = np.vstack([Gh.T, hh[None, :]])
    f = np.zeros(Em.shape[0])
    f[-1] = 1.0
    import scipy.optimize  # (where used: a run from cached fits never needs it)

    u, _ = scipy.optimize.nnls(Em, f, maxiter=50 * Em.shape[1])
    r = Em @ u - f
    if abs(r[-1]) < 1e-12:
        return None  # infeasible (numerically)
    z = -r[:-1] / r[-1]
    return T @ (z + ub)


def _slsqp(As, bb, Gs, gs, eq_rows, eq_rhs, scale, c0):
    nb = np.linalg.norm(bb)
    cons = [{"type": "ineq", "fun": lambda x: Gs @ x - gs, "jac": lambda x: Gs}]
    if eq_rows is not None and len(eq_rows):
        E = np.atleast_2d(eq_rows) / scale
        e = np.asarray(eq_rhs, dtype=float)
        en = np.linalg.norm(E, axis=1)
        cons.append({"type": "eq", "fun": lambda x: (E @ x - e) / en, "jac": lambda x: E / en[:, None]})

    def f(x):
        r = As @ x - bb
        return float(r @ r) / nb**2, 2.0 * (As.T @ r) / nb**2

    res = scipy.optimize.minimize(f, c0 * scale, jac=True, constraints=cons, method="SLSQP",
                                  options={"maxiter": 500, "ftol": 1e-14})
    return res.x / scale
