"""Passivity and stability of a fitted boundary stiffness.

Stage 3 of the pipeline (guarantees). A boundary with stiffness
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

Enforcement (in ``fitting``) perturbs the residues (poles fixed): at the
worst frequency of each violating interval the constraint
Im K_fit >= margin |K| w / (w + w_min) is added to a least-squares problem of
the residues with inequality constraints (solved exactly), and the check is
repeated until none is left.
"""
from __future__ import annotations

import numpy as np

__all__ = ["crossing_frequencies", "violation_intervals"]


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


def crossing_frequencies(poles, residues, c_inf: float, w_max: float) -> list:
    """Frequencies in (0, w_max) where Im K_fit(i w) changes sign, for
    K_fit(s) = c_inf s + sum r / (s - p) (all poles and residues).

    Phi(s) = K_fit(s) - K_fit(-s) = 2 c s + sum r/(s - p) + sum r/(s + p) is
    2i Im K_fit on the imaginary axis; its zeros are the finite generalised
    eigenvalues of the pencil ([[A, B], [C, 0]], [[I, 0], [0, -2c]]) with
    A = diag(p, -p), B = 1, C = [r, r]: an eigenvalue test in the size of the
    realisation (2M + 1). Frequencies are scaled by max|p| and K by
    max|r/p| first (measured: the crossings then lie within 1e-9 relative of
    the imaginary axis, also at M = 32, where the roots of the polynomial
    Im K_fit |Q|^2 of degree 2M + 1 are meaningless). The purely imaginary
    eigenvalues (|Re| <= 1e-6 |lambda|) are returned.
    """
    import scipy.linalg

    p = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    if p.size == 0 or c_inf <= 0:
        return []
    ws = float(np.max(np.abs(p)))
    hs = float(np.max(np.abs(r / p))) or 1.0
    q = np.concatenate([p, -p]) / ws
    n = q.size
    M1 = np.zeros((n + 1, n + 1), dtype=complex)
    M1[:n, :n] = np.diag(q)
    M1[:n, n] = 1.0
    M1[n, :n] = np.concatenate([r, r]) / (ws * hs)
    M2 = np.zeros((n + 1, n + 1), dtype=complex)
    M2[:n, :n] = np.eye(n)
    M2[n, n] = -2.0 * c_inf * ws / hs
    lam = scipy.linalg.eigvals(M1, M2) * ws
    lam = lam[np.isfinite(lam)]
    w = lam.imag[(np.abs(lam.real) <= 1e-6 * np.abs(lam)) & (lam.imag > 0)]
    return sorted(float(x) for x in w if x < w_max)
