"""Rational fit of the low-frequency part K - K_inf of the dynamic stiffness.

Stage 3 of the pipeline. ``fit_paper`` is the paper's procedure (Sec. 3,
Eqs. 48-51): Levy's linearised least squares

    min  sum_j | Q(i w_j) [K(w_j) - K_inf(w_j)] - P(i w_j) |^2

on the linear grid w_j = j dw, j = 1 .. round(w_end / dw), with

    P(s) = P0 + P1 s + ... + P_{M-1} s^{M-1},   Q(s) = 1 + Q1 s + ... + Q_M s^M.

The least-squares problem is solved in scaled variables (s~ = s / w_end,
K~ = K / max|K - K_inf|) with column scaling, which leaves the minimiser
unchanged but keeps the matrix well conditioned; the condition number of the
scaled matrix is recorded.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .beam import Beam
from .exceptions import ParameterError, check_real
from .stiffness import (
    asymptotic_coefficient,
    asymptotic_exponent,
    check_dof,
    check_model,
    dynamic_stiffness,
)

__all__ = ["RationalFit", "fit_paper", "check_order"]


def check_order(order) -> int:
    """Return the rational degree M as int, or raise ParameterError."""
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)):
        if isinstance(order, (float, np.floating)) and float(order).is_integer():
            order = int(order)
        else:
            raise ParameterError(
                f"rational order M [-] must be an integer in [1, 40]; received {order!r}"
            )
    if not 1 <= int(order) <= 40:
        raise ParameterError(f"rational order M [-] must be an integer in [1, 40]; received {order!r}")
    return int(order)


@dataclass(frozen=True)
class RationalFit:
    """A rational approximation K(s) ~ K_inf(s) + P(s)/Q(s).

    Attributes
    ----------
    P : ndarray, shape (M,)
        Numerator coefficients, lowest power first (P0 .. P_{M-1}); P_k in
        [N/m s^k] for the force DOF.
    Q : ndarray, shape (M + 1,)
        Denominator coefficients, lowest power first, Q[0] = 1; Q_k in [s^k].
    c_inf, alpha : float
        High-frequency part K_inf(s) = c_inf s^alpha.
    model, dof : str
    omega : ndarray, shape (n,)
        Fit grid [rad/s].
    fit_error : float
        Relative RMS error of the fitted low-frequency part on the grid,
        ||(K - K_inf) - P/Q||_2 / ||K - K_inf||_2 [-].
    condition_number : float
        2-norm condition number of the scaled least-squares matrix.
    method : str
    """

    P: np.ndarray
    Q: np.ndarray
    c_inf: float
    alpha: float
    model: str
    dof: str
    omega: np.ndarray = field(repr=False)
    fit_error: float
    condition_number: float
    method: str = "paper"

    @property
    def order(self) -> int:
        """Rational degree M."""
        return len(self.Q) - 1

    @property
    def poles(self) -> np.ndarray:
        """Roots of Q(s) [1/s], sorted by imaginary part."""
        r = np.polynomial.polynomial.polyroots(self.Q)
        return r[np.lexsort((r.real, r.imag))]

    @property
    def is_stable(self) -> bool:
        """True if every pole has a negative real part."""
        return bool(np.all(self.poles.real < 0))

    def rational(self, s) -> np.ndarray:
        """P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        pv = np.polynomial.polynomial.polyval(s, self.P)
        qv = np.polynomial.polynomial.polyval(s, self.Q)
        return pv / qv

    def stiffness_laplace(self, s) -> np.ndarray:
        """The fitted stiffness K_inf(s) + P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        return self.c_inf * s**self.alpha + self.rational(s)

    def stiffness(self, omega) -> np.ndarray:
        """The fitted stiffness on the frequency axis, omega [rad/s]."""
        return self.stiffness_laplace(1j * np.asarray(omega, dtype=float))

    def as_dict(self) -> dict:
        """JSON-friendly summary (coefficients lowest power first)."""
        poles = self.poles
        return {
            "model": self.model,
            "dof": self.dof,
            "method": self.method,
            "order": self.order,
            "P": self.P.tolist(),
            "Q": self.Q.tolist(),
            "c_inf": self.c_inf,
            "alpha": self.alpha,
            "poles": [[float(p.real), float(p.imag)] for p in poles],
            "fit_error": self.fit_error,
            "condition_number": self.condition_number,
            "stable": self.is_stable,
        }


def frequency_grid(omega_end: float, omega_step: float) -> np.ndarray:
    """The paper's grid w_j = j dw, j = 1 .. round(w_end / dw) [rad/s]."""
    n = int(round(omega_end / omega_step))
    if n < 1:
        raise ParameterError(
            f"omega_end / omega_step must be >= 1; received {omega_end!r} / {omega_step!r}"
        )
    return omega_step * np.arange(1, n + 1, dtype=float)


def fit_paper(
    beam: Beam,
    *,
    model: str = "timoshenko",
    dof: str = "force",
    order: int = 5,
    omega_end: float = 80000.0,
    omega_step: float = 100.0,
    p0_zero: bool = False,
) -> RationalFit:
    """The paper's Levy fit of K - K_inf (Eqs. 48-51).

    Parameters
    ----------
    beam : Beam
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}
    order : int
        Degree M of the rational function, 1 .. 40.
    omega_end : float
        Upper end of the fit grid [rad/s], > 0. Paper: 80000.
    omega_step : float
        Grid spacing [rad/s], > 0. Paper: 100.
    p0_zero : bool
        Fix P0 = 0, so that K_fit(0) = 0 exactly (right for b = 0, as in
        Table 1 of the paper).

    Returns
    -------
    RationalFit
    """
    model, dof = check_model(model), check_dof(dof)
    order = check_order(order)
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
