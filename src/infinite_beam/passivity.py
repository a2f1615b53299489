"""Passivity and stability of a fitted boundary stiffness.

Stage 3 of the pipeline (guarantees). A boundary with stiffness
K_fit(s) = c s^alpha + P(s)/Q(s) never delivers net energy through its port
iff it is stable and Im K_fit(i w) >= 0 for every w > 0 (then K_fit(s)/s is
positive real: coupled to any mass and spring k >= 0 it stays stable).

For the dashpot asymptote (alpha = 1) the check is exact: with s = i w,

    Im K_fit(i w) |Q(i w)|^2 = Pi Qr - Pr Qi + c w (Qr^2 + Qi^2) =: N(w),

a real polynomial in w; its positive real roots bound the intervals where
Im K_fit < 0. For the fractional asymptotes the polynomial trick does not
apply, and a dense logarithmic grid with local refinement is used.

The polynomial's roots are only candidate sign changes (they lose accuracy
as the degree grows): ``violation_intervals`` decides every sign from the
pole/residue form itself, on the union of a dense logarithmic grid, a grid
around every resonant pole on the scale of its damping (where Im K_fit varies
fastest), and the candidate roots with their neighbours. The fit (during
enforcement) and ``RationalFit.check`` call the same function, so they agree.

Enforcement (in ``fitting``) perturbs the residues (poles fixed): at the
worst frequency of each violating interval the constraint
Im K_fit >= margin |K| is added to a quadratic programme of the residues,
and the check is repeated until none is left.
"""
from __future__ import annotations

import numpy as np

__all__ = ["passivity_polynomial", "polynomial_roots", "violation_intervals"]


def passivity_polynomial(P, Q, c_inf: float) -> np.ndarray:
    """Coefficients (lowest power first) of N(w) = Im K_fit(i w) |Q(i w)|^2
    for K_fit = c_inf s + P/Q (all in the same, preferably scaled, variable)."""
    P = np.asarray(P, dtype=float)
    Q = np.asarray(Q, dtype=float)
    k = np.arange(max(len(P), len(Q)) + 1)
    ik = 1j ** k
    Qr = Q * ik[: len(Q)].real
    Qi = Q * ik[: len(Q)].imag
    Pr = P * ik[: len(P)].real
    Pi = P * ik[: len(P)].imag
    pm = np.polynomial.polynomial
    N = pm.polysub(pm.polymul(Pi, Qr), pm.polymul(Pr, Qi))
    N = pm.polyadd(N, c_inf * pm.polymul([0.0, 1.0], pm.polyadd(pm.polymul(Qr, Qr), pm.polymul(Qi, Qi))))
    return np.real_if_close(N).real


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
        Candidate sign changes (e.g. real roots of ``passivity_polynomial``).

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


def polynomial_roots(N, w_max: float) -> list:
    """Positive real roots below w_max of the polynomial N (candidates)."""
    roots = np.polynomial.polynomial.polyroots(N)
    tol = 1e-7
    real = roots[(np.abs(roots.imag) <= tol * np.maximum(1.0, np.abs(roots))) & (roots.real > 0)].real
    return sorted(float(x) for x in real if x < w_max)
