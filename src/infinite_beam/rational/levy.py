"""The paper's fit (Ruge & Birk 2007, Sec. 3, Eqs. 48-51) and its defaults.

Levy's linearised least squares

    min  sum_j | Q(i w_j) [K(w_j) - K_inf(w_j)] - P(i w_j) |^2

on the linear grid w_j = j dw, j = 1 .. round(w_end / dw), with

    P(s) = P0 + P1 s + ... + P_{M-1} s^{M-1},   Q(s) = 1 + Q1 s + ... + Q_M s^M.

The least-squares problem is solved in scaled variables (s~ = s / w_end,
K~ = K / max|K - K_inf|) with column scaling, which leaves the minimiser
unchanged but keeps the matrix well conditioned; the condition number of the
scaled matrix is recorded.

This module owns the paper fit's policy: ``order="auto"`` means M = 8
(``PAPER_AUTO_ORDER``), and P0 = 0 (K_fit(0) = 0) exactly when b = 0.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from ..beam import Beam
from ..checks import check_dof, check_model, check_order, check_real
from ..exceptions import ParameterError
from ..stiffness import asymptotic_coefficient, asymptotic_exponent, dynamic_stiffness
from .grids import frequency_grid
from .model import RationalFit

__all__ = ["fit_paper", "levy", "PAPER_AUTO_ORDER"]

#: the degree of the paper fit when the order is "auto": the highest of the paper fits compared
#: for Fig. 5 (M = 5, 7, 8)
PAPER_AUTO_ORDER = 8


def fit_paper(
    beam: Beam,
    *,
    model: str = "timoshenko",
    dof: str = "force",
    order=5,
    omega_end: float = 80000.0,
    omega_step: float = 100.0,
    p0_zero: bool | None = None,
) -> RationalFit:
    """The paper's Levy fit of K - K_inf (Eqs. 48-51).

    Parameters
    ----------
    beam : Beam
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}
    order : int or "auto"
        Degree M of the rational function, 1 .. 40 ("auto": PAPER_AUTO_ORDER).
    omega_end : float
        Upper end of the fit grid [rad/s], > 0. Paper: 80000.
    omega_step : float
        Grid spacing [rad/s], > 0. Paper: 100.
    p0_zero : bool or None
        Fix P0 = 0, so that K_fit(0) = 0 exactly (right for b = 0, as in
        Table 1 of the paper). None (default): exactly when b = 0.

    Returns
    -------
    RationalFit
    """
    model, dof = check_model(model), check_dof(dof)
    order = PAPER_AUTO_ORDER if order == "auto" else check_order(order)
    if p0_zero is None:
        p0_zero = beam.b == 0
    omega_end = check_real("fit upper frequency omega_end", omega_end, "rad/s", low=0.0, low_open=True)
    omega_step = check_real("fit frequency step omega_step", omega_step, "rad/s", low=0.0, low_open=True)
    omega = frequency_grid(omega_end, omega_step)
    if omega.size < 2 * order:
        raise ParameterError(
            f"fit grid has {omega.size} points, fewer than the {2 * order} unknowns of order "
            f"M = {order}; decrease omega_step [rad/s] (received {omega_step!r})"
        )
    c_inf = asymptotic_coefficient(beam, model=model, dof=dof)
    alpha = asymptotic_exponent(model, dof)
    H = dynamic_stiffness(beam, omega, model=model, dof=dof) - c_inf * (1j * omega) ** alpha
    P, Q, cond = levy(omega, H, order, p0_zero=p0_zero)
    fit = RationalFit(P=P, Q=Q, c_inf=c_inf, alpha=alpha, model=model, dof=dof, omega=omega,
                      fit_error=0.0, condition_number=cond, method="paper")
    err = np.linalg.norm(fit.rational(1j * omega) - H) / np.linalg.norm(H)
    object.__setattr__(fit, "fit_error", float(err))
    return fit


def levy(omega, H, order, *, p0_zero=False, weight=None):
    """Levy's linearised least squares for H(i w) ~ P(i w)/Q(i w), Q0 = 1.

    Parameters
    ----------
    omega : ndarray, shape (n,)
        Frequencies [rad/s].
    H : complex ndarray, shape (n,)
        Data.
    order : int
        Degree M of Q; P has degree M - 1.
    p0_zero : bool
        Fix P0 = 0.
    weight : ndarray, shape (n,), optional
        Positive weights of the residuals (default 1).

    Returns
    -------
    P : ndarray, shape (M,)
    Q : ndarray, shape (M + 1,)
    cond : float
        Condition number of the scaled, column-normalised matrix.
    """
    omega = np.asarray(omega, dtype=float)
    H = np.asarray(H, dtype=complex)
    w0 = float(np.max(omega))
    h0 = float(np.max(np.abs(H)))
    if h0 == 0:
        raise ParameterError("the data to fit are identically zero")
    st = 1j * omega / w0
    Ht = H / h0
    wt = np.ones_like(omega) if weight is None else np.asarray(weight, dtype=float)
    p_pows = list(range(1 if p0_zero else 0, order))
    q_pows = list(range(1, order + 1))
    cols = [st**k for k in p_pows] + [-Ht * st**k for k in q_pows]
    Ac = np.stack(cols, axis=1) * wt[:, None]
    rhs = Ht * wt
    Ar = np.concatenate([Ac.real, Ac.imag])
    br = np.concatenate([rhs.real, rhs.imag])
    scale = np.linalg.norm(Ar, axis=0)
    scale[scale == 0] = 1.0
    As = Ar / scale
    x, *_ = scipy.linalg.lstsq(As, br)
    sv = np.linalg.svd(As, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    x = x / scale
    P = np.zeros(order)
    Q = np.zeros(order + 1)
    Q[0] = 1.0
    npk = len(p_pows)
    for i, k in enumerate(p_pows):
        P[k] = x[i] * h0 / w0**k
    for i, k in enumerate(q_pows):
        Q[k] = x[npk + i] / w0**k
    return P, Q, cond
