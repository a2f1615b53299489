"""Sanathanan-Koerner iteration: Levy's linearised problem re-weighted by
1/|Q_prev|, which converges to the true (nonlinear) weighted least-squares
fit H ~ P/Q, in scaled frequency."""
from __future__ import annotations

import numpy as np

from .vector_fitting import lstsq_scaled

__all__ = ["sk_fit"]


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
        x, cond = lstsq_scaled(Ac, H * ww)
        Q = np.concatenate([[1.0], x[len(p_pows):]])
        Qprev = np.polynomial.polynomial.polyval(s, Q)
        if x_old is not None and np.linalg.norm(x - x_old) <= rtol * np.linalg.norm(x):
            break
        x_old = x
    P = np.zeros(order)
    for i, k in enumerate(p_pows):
        P[k] = x[i]
    return P, Q, {"iterations": it, "condition_number": cond}
