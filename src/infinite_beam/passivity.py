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

Enforcement perturbs the residues (poles fixed): at the worst frequency of
each violating interval the constraint Im K_fit = margin |K| is added to the
weighted least-squares problem of the residues (a KKT system), and the check
is repeated until none is left.
"""
from __future__ import annotations

import numpy as np

__all__ = ["passivity_polynomial", "negative_intervals"]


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


def negative_intervals(N, w_max: float) -> list:
    """Intervals (w_lo, w_hi) within (0, w_max] where the polynomial N < 0."""
    roots = np.polynomial.polynomial.polyroots(N)
    tol = 1e-7
    real = np.sort(roots[(np.abs(roots.imag) <= tol * np.maximum(1.0, np.abs(roots))) & (roots.real > 0)].real)
    real = real[real < w_max]
    edges = np.concatenate([[0.0], real, [w_max]])
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi <= lo:
            continue
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 2
        if np.polynomial.polynomial.polyval(mid, N) < 0:
            out.append((float(lo), float(hi)))
    return out
