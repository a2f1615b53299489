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

import functools
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .beam import Beam
from .exceptions import FitError, ParameterError, check_real
from .stiffness import (
    asymptotic_coefficient,
    asymptotic_exponent,
    check_dof,
    check_model,
    dynamic_stiffness,
    stiffness_laplace,
)

__all__ = ["RationalFit", "fit_paper", "fit_stiffness", "default_grid", "compliance_error", "impulse_error",
           "check_order",
           "FIT_METHODS", "WEIGHTS"]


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
        [N/m s^k] for the force DOF. (For pole/residue fits derived from the
        poles and residues, which are then used for evaluation.)
    Q : ndarray, shape (M + 1,)
        Denominator coefficients, lowest power first, Q[0] = 1; Q_k in [s^k].
    c_inf, alpha : float
        High-frequency part K_inf(s) = c_inf (s + shift)^alpha.
    model, dof : str
    omega : ndarray, shape (n,)
        Fit grid [rad/s].
    fit_error : float
        Relative RMS error of the fitted low-frequency part on the grid,
        ||(K - K_inf) - P/Q||_2 / ||K - K_inf||_2 [-].
    condition_number : float
        2-norm condition number of the scaled least-squares matrix.
    method : str
        "paper" (Levy), "vf" (relaxed vector fitting) or "sk"
        (Sanathanan-Koerner).
    pole_residue : (poles, residues) or None
        All poles [1/s] and residues of P/Q, when the fit produced them.
    report : dict
        Diagnostics: grid, weighting, stability and passivity margins,
        enforcement, condition numbers.
    shift : float
        a [1/s] of the tempered asymptote c (s + a)^alpha (Euler-Bernoulli
        with b > 0; 0 otherwise).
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
    pole_residue: tuple | None = field(default=None, repr=False)
    report: dict = field(default_factory=dict, repr=False)
    shift: float = 0.0

    @property
    def order(self) -> int:
        """Rational degree M."""
        return len(self.Q) - 1

    @property
    def poles(self) -> np.ndarray:
        """Poles of P/Q (roots of Q) [1/s], sorted by imaginary part."""
        if self.pole_residue is not None:
            r = np.asarray(self.pole_residue[0])
        else:
            r = np.polynomial.polynomial.polyroots(self.Q)
        return r[np.lexsort((r.real, r.imag))]

    @property
    def is_stable(self) -> bool:
        """True if every pole has a negative real part."""
        return bool(np.all(self.poles.real < 0))

    def rational(self, s) -> np.ndarray:
        """P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        if self.pole_residue is not None:
            poles, res = self.pole_residue
            out = np.zeros(s.shape, dtype=complex)
            for p, r in zip(poles, res):
                out = out + r / (s - p)
            return out
        pv = np.polynomial.polynomial.polyval(s, self.P)
        qv = np.polynomial.polynomial.polyval(s, self.Q)
        return pv / qv

    def stiffness_laplace(self, s) -> np.ndarray:
        """The fitted stiffness K_inf(s) + P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        return self.c_inf * (s + self.shift) ** self.alpha + self.rational(s)

    def stiffness(self, omega) -> np.ndarray:
        """The fitted stiffness on the frequency axis, omega [rad/s]."""
        return self.stiffness_laplace(1j * np.asarray(omega, dtype=float))

    def check(self, *, n_grid: int = 20000) -> dict:
        """Stability and passivity of the fitted stiffness, for any method.

        Returns
        -------
        dict
            ``stability_margin``: min(-Re p / |p|) over the poles (> 0:
            stable); ``passivity_margin``: min Im K_fit / |K_fit| on a
            logarithmic grid from 1e-3 to 1e3 times the fit grid's range (>= 0:
            passive there); ``violations``: intervals (rad/s) where
            Im K_fit < 0, from the imaginary-axis zeros of K_fit(s) - K_fit(-s)
            (an eigenvalue test; dashpot asymptote) and the grids of
            ``passivity.violation_intervals``; ``static_stiffness``: K_fit(0) (a negative value is
            a negative spring: K_fit(s)/s is then not positive real and a mass
            coupled to the port diverges); ``passive``: stable, no violation
            and K_fit(0) >= 0.
        """
        from .passivity import crossing_frequencies, violation_intervals

        poles = self.poles
        stab = float(np.min(-poles.real / np.abs(poles))) if poles.size else 1.0
        lo, hi = float(self.omega.min()) * 1e-3, float(self.omega.max()) * 1e3
        wg = np.logspace(np.log10(lo), np.log10(hi), n_grid)
        Kg = self.stiffness(wg)
        rel = Kg.imag / np.abs(Kg)
        roots = []
        if self.alpha == 1.0 and self.order > 0:
            pf, rf = self.pole_residue if self.pole_residue is not None else \
                _pole_residue_of(self.P, self.Q)
            roots = crossing_frequencies(pf, rf, self.c_inf, hi)
        ints = violation_intervals(lambda w: self.stiffness(w).imag, poles, lo, hi, roots=roots, n_grid=n_grid)
        K0 = float(self.stiffness_laplace(np.array([0.0 + 0.0j]))[0].real)
        scale = float(np.max(np.abs(Kg)))
        return {"stability_margin": stab, "passivity_margin": float(rel.min()),
                "violations": ints, "static_stiffness": K0,
                "passive": bool(stab > 0 and not ints and rel.min() >= 0 and K0 >= -1e-12 * scale)}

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
            "shift": self.shift,
            "poles": [[float(p.real), float(p.imag)] for p in poles],
            "fit_error": self.fit_error,
            "condition_number": self.condition_number,
            "stable": self.is_stable,
            **{k: v for k, v in self.report.items() if isinstance(v, (int, float, str, bool))},
        }


def _pole_residue_of(P, Q):
    from .vector_fitting import rational_to_pole_residue

    return rational_to_pole_residue(np.asarray(P, dtype=float), np.asarray(Q, dtype=float))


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


# --------------------------------------------------------------------------
# Fits beyond the paper: vector fitting / Sanathanan-Koerner with guarantees
# --------------------------------------------------------------------------

FIT_METHODS = ("vf", "sk", "paper")
WEIGHTS = ("compliance", "relative", "uniform")


def default_grid(beam: Beam, *, model: str = "timoshenko", h: float | None = None,
                 horizon: float = 0.01, points_per_decade: int = 100) -> np.ndarray:
    """Fit grid chosen from the beam, the time step and the horizon [rad/s].

    Logarithmic from w_lo to w_hi = min(10 omega~2, pi / h), plus points
    clustered (log distance 1e-6 .. 0.5 relative) on both sides of the
    square-root points omega~1 (b > 0) and omega~2 (Timoshenko), where K
    changes fastest. w_lo = min(1e-3 omega~2, 0.05 omega~1) for the
    Timoshenko beam with b > 0 (K is regular at w = 0); otherwise, where the
    fitted part behaves like a fractional power of w down to w = 0 (K itself
    for b = 0; K - c s^nu of the Euler-Bernoulli beam for any b),
    w_lo = min(1e-3 omega~2, 0.01 / horizon), so that the slowest part of the
    response within the horizon [s] is in the grid (measured: Timoshenko
    moment DOF, b = 0, M = 24: time-domain error 6.7e-4 instead of 1.2e-3
    with 46 rad/s; Euler-Bernoulli moment DOF, b = 4.375e6, plain asymptote,
    M = 32: impulse error 7.0e-3 instead of 1.9e-2 with 13.5 rad/s).
    """
    w2 = beam.omega2
    w_lo = min(1e-3 * w2, 0.01 / horizon)
    if beam.b > 0 and check_model(model) == "timoshenko":
        w_lo = min(1e-3 * w2, 0.05 * beam.omega1)
    w_hi = 10.0 * w2
    if h is not None:
        w_hi = min(w_hi, np.pi / h)
    n = max(int(round(points_per_decade * np.log10(w_hi / w_lo))), 10)
    pts = [np.logspace(np.log10(w_lo), np.log10(w_hi), n)]
    offs = np.logspace(-6, np.log10(0.5), 40)
    centres = ([beam.omega1] if beam.b > 0 else []) + ([w2] if check_model(model) == "timoshenko" else [])
    for wc in centres:
        pts += [wc * (1 - offs), wc * (1 + offs)]
    w = np.unique(np.concatenate(pts))
    return w[(w >= w_lo) & (w <= w_hi)]


def compliance_error(fit: RationalFit, beam: Beam, *, spring: float = 0.0, horizon: float = 0.01,
                     omega=None) -> float:
    """Weighted relative RMS error of the port compliance, the default
    objective of ``fit_stiffness``, for any fit (to compare methods) [-]."""
    if omega is None:
        omega = default_grid(beam, model=fit.model)
    K = dynamic_stiffness(beam, omega, model=fit.model, dof=fit.dof)
    Z = np.abs(spring + stiffness_laplace(beam, 1.0 / horizon + 1j * omega, model=fit.model, dof=fit.dof))
    w = _weights("compliance", Z, 0.0) * np.sqrt(np.gradient(omega))
    return float(np.linalg.norm(w * (fit.stiffness(omega) - K)) / np.linalg.norm(w * np.abs(spring + K)))


def _line_quadrature(omega):
    """sqrt of trapezoidal weights on [0] + omega [rad/s]."""
    wl = np.concatenate([[0.0], np.asarray(omega, dtype=float)])
    dw = np.diff(wl)
    return wl, np.sqrt(0.5 * (np.concatenate([dw, [0.0]]) + np.concatenate([[0.0], dw])))


def impulse_error(fit: RationalFit, beam: Beam, *, spring: float = 0.0, horizon: float = 0.01,
                  omega=None) -> float:
    """Relative L2 error of the port's impulse response, weighted by
    exp(-t / horizon), for any fit [-]: by Parseval,

        || 1/(k + K_fit) - 1/(k + K) || / || 1/(k + K) ||  on s = 1/horizon + i w,

    integrated by the trapezoidal rule on [0] + omega (default
    ``default_grid``). ``fit_stiffness(order="auto")`` bounds this by ``tol``.
    """
    if omega is None:
        omega = default_grid(beam, model=fit.model, horizon=horizon)
    wl, q = _line_quadrature(omega)
    s = 1.0 / horizon + 1j * wl
    Y = 1.0 / (spring + stiffness_laplace(beam, s, model=fit.model, dof=fit.dof))
    return _relative_compliance_error(q, Y, spring + fit.stiffness_laplace(s))


def _relative_compliance_error(q, Y, Z_fit):
    """||q (1/Z_fit - Y)|| / ||q Y||: the impulse error's quadrature."""
    return float(np.linalg.norm(q * (1.0 / Z_fit - Y)) / np.linalg.norm(q * Y))


def _weights(kind, Z, Z0):
    if kind == "uniform":
        return np.ones_like(Z)
    eps = 0.05 * Z0
    if kind == "relative":
        return 1.0 / (Z + eps)
    if kind == "compliance":
        return 1.0 / (Z + eps) ** 2
    raise ParameterError(f"weight must be one of {WEIGHTS}; received {kind!r}")


def _one_blas_thread():
    """Limit BLAS to one thread while fitting: the least-squares matrices are
    small (~1300 x 65), and on a 2-core machine threaded BLAS made the fits
    4-6 times slower (measured: moment DOF, order auto, 2.5-3.7 s against
    0.63 s). Needs threadpoolctl (a dependency); without it, nothing changes."""
    import contextlib

    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # e.g. an FMU host with numpy and scipy only: same result, slower
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


def _fit_stiffness(
    beam: Beam,
    *,
    model: str = "timoshenko",
    dof: str = "force",
    method: str = "vf",
    order="auto",
    tol: float = 5e-4,
    max_order: int = 40,
    spring: float = 0.0,
    weight: str = "compliance",
    horizon: float = 0.01,
    h: float | None = None,
    omega=None,
    static: bool = True,
    passive: bool = True,
    stability_margin: float = 1e-4,
    passivity_margin: float = 1e-6,
    n_iter: int = 12,
    shift=None,
) -> RationalFit:
    """Accurate, stable and passive rational fit K ~ K_inf + P/Q.

    Parameters
    ----------
    beam : Beam
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}
    method : {"vf", "sk", "paper"}
        "vf": relaxed vector fitting (default); "sk": Sanathanan-Koerner;
        "paper": the paper's Levy fit (``fit_paper``; other options ignored).
    order : int or "auto"
        Degree M, or "auto": the smallest M <= ``max_order`` whose impulse
        error (after the passivity enforcement) meets ``tol``, searched by
        doubling (4, 8, 16, ...) and then bisection between the last order
        that failed and the first that met ``tol`` (M - 1 always fails; the
        error falls with M, though not strictly, so a smaller order may meet
        ``tol`` by chance).
    tol : float
        Target impulse error for ``order="auto"`` [-], in (0, 1): the
        relative L2 error of the port's impulse response, weighted by
        exp(-t / horizon), computed exactly from the frequency domain
        (Parseval on s = 1/horizon + i w; ``impulse_error``). Measured on the
        paper's test cases (pulse, 0-4.5 ms), the time-stepped error against
        the yardstick comes out at 0.95 to 1.5 times it.
    max_order : int
        Largest M tried by ``order="auto"`` (default 40, the largest allowed;
        the Timoshenko moment DOF needs M = 25-32 for the default tol).
    spring : float
        Support spring at the port the fit should be accurate for [N/m] or
        [N m/rad], >= 0 (enters the weighting only).
    weight : {"compliance", "relative", "uniform"}
        Residual weight: 1/|k+K|^2 (error of the port compliance, which is
        what the time response feels; default), 1/|k+K| (relative stiffness
        error) or 1 (as the paper). |k+K| is taken on the line
        s = 1/horizon + i omega, and every point also carries the square root
        of its grid interval, so the weighted sum approximates the frequency
        integral of Parseval's theorem.
    horizon : float
        Time over which the response matters [s], > 0 (default 0.01 s). It
        smooths the square-root zeros of K at omega~1 and omega~2 in the
        weights; longer horizons weight the slow ring-down near them more.
    h : float, optional
        Time step [s]; the grid then ends at the Nyquist frequency pi/h if
        that is below 10 omega~2.
    omega : ndarray, optional
        Fit grid [rad/s] (default ``default_grid``).
    static : bool
        Impose K_fit(0) = K(0) exactly (static consistency; default).
    passive : bool
        Enforce Im K_fit(i w) >= passivity_margin |K| w / (w + w_min) for
        all w > 0 (w_min: lowest grid frequency) by the smallest weighted
        change of the residues (a least-squares problem with inequality
        constraints, solved exactly; see ``_passivity_qp``); checked by an
        eigenvalue test of the sign changes (dashpot asymptote) and on dense
        and pole-local grids (``passivity.violation_intervals``).
        The factor w / (w + w_min) lets the margin vanish like Im K of any
        passive stiffness as w -> 0: a margin that does not would force a
        loss slope Im K_fit'(0) that the exact stiffness below the cut-off
        omega~1 does not have (measured: b = 4.375e6, k = 0, M = 14:
        5.0e-3 fit error instead of 5.8e-4).
    stability_margin : float
        Every pole satisfies Re p <= -stability_margin |p| [-], in [0, 0.5]
        (default 1e-4: the exact stiffness has square-root branch points on
        the imaginary axis at omega~1 and omega~2, undamped cut-off
        resonances, that the poles must approach; measured: moment DOF,
        b = 0, M = 24: 6.7e-4 in the time domain with 1e-4, 1.2e-3 with 1e-3).
    passivity_margin : float
        Relative margin of the enforced passivity [-], >= 0.
    n_iter : int
        Pole relocations of vector fitting (the best is kept).
    shift : float or None
        Euler-Bernoulli only: the asymptote becomes the tempered c (s + a)^nu
        with a = shift [1/s] >= 0 (stepped by ``FractionalDerivative(shift=a)``).
        None (default): a = omega~1 for b > 0, so that the fitted remainder
        K - c (s + a)^nu is regular at s = 0 -- with a = 0 it behaves like
        -c s^nu there, which the poles can only follow down to the lowest
        one (measured: moment DOF, b = 4.375e6: impulse error 7.0e-3 at
        M = 32 with a = 0, see README); 0 for b = 0 (Eq. 76, exact).

    Returns
    -------
    RationalFit
        ``report`` holds the grid, weighting, iterations and condition
        numbers, the stability margin min(-Re p/|p|), the passivity margin
        min Im K_fit/|K_fit|, the violations found and the perturbation that
        removed them (weighted, relative), and the static error.

    Warns
    -----
    RuntimeWarning
        If ``order="auto"`` cannot meet ``tol`` up to ``max_order`` (the best
        fit is returned, with its achieved error), or if passivity cannot be
        enforced.
    """
    import warnings

    model, dof = check_model(model), check_dof(dof)
    if method not in FIT_METHODS:
        raise ParameterError(f"method must be one of {FIT_METHODS}; received {method!r}")
    if method == "paper":
        M = 8 if order == "auto" else order
        return fit_paper(beam, model=model, dof=dof, order=M, p0_zero=beam.b == 0)
    if weight not in WEIGHTS:
        raise ParameterError(f"weight must be one of {WEIGHTS}; received {weight!r}")
    unit = "N/m" if dof == "force" else "N m/rad"
    spring = check_real("support spring k", spring, unit, low=0.0)
    tol = check_real("fit tolerance tol", tol, "-", low=0.0, high=1.0, low_open=True, high_open=True)
    max_order = check_order(max_order)
    sigma = 1.0 / check_real("fit horizon", horizon, "s", low=0.0, low_open=True)
    if h is not None:
        h = check_real("time step h", h, "s", low=0.0, low_open=True)
    stability_margin = check_real("stability_margin", stability_margin, "-", low=0.0, high=0.5)
    passivity_margin = check_real("passivity_margin", passivity_margin, "-", low=0.0, high=0.1)
    if order != "auto":
        order = check_order(order)
    if omega is None:
        omega = default_grid(beam, model=model, h=h, horizon=horizon)
    omega = np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size < 4 or np.any(~np.isfinite(omega)) or np.any(omega <= 0):
        raise ParameterError("fit grid omega [rad/s] must be a 1-D array of >= 4 positive values")

    c_inf = asymptotic_coefficient(beam, model=model, dof=dof)
    alpha = asymptotic_exponent(model, dof)
    if shift is None:
        shift = beam.omega1 if model == "euler-bernoulli" and beam.b > 0 else 0.0
    shift = check_real("asymptote shift a", shift, "1/s", low=0.0)
    if shift > 0 and model != "euler-bernoulli":
        raise ParameterError(f"asymptote shift a [1/s] must be 0 for the Timoshenko beam (its asymptote is "
                             f"a dashpot); received {shift!r}")
    if model == "euler-bernoulli" and beam.b == 0 and shift == 0:
        # Eq. (45)/(76): the asymptote is exact, there is no rational part
        empty = np.zeros(0, dtype=complex)
        return RationalFit(P=np.zeros(0), Q=np.ones(1), c_inf=c_inf, alpha=alpha, model=model, dof=dof,
                           omega=omega, fit_error=0.0, condition_number=1.0, method=method,
                           pole_residue=(empty, empty),
                           report={"note": "b = 0: K = K_inf exactly", "impulse_error": 0.0})
    problem = _FitProblem(beam, model, dof, omega, spring, weight, sigma, c_inf, alpha, shift)

    def attempt(M):
        cand = problem.fit(M, method, n_iter, stability_margin, static)
        if cand is None:
            return None
        if passive and (order != "auto" or problem.impulse_error(cand) <= tol):
            problem.enforce_passivity(cand, passivity_margin)
            cand["enforced"] = True
        cand["impulse_error"] = problem.impulse_error(cand)
        return cand

    if order != "auto":
        best = attempt(order)
    else:
        best = None  # best candidate after the passivity enforcement
        best_raw = None  # best candidate that missed tol before it

        def meets(cand):
            return cand is not None and cand["impulse_error"] <= tol and (cand["enforced"] or not passive)

        def record(cand):
            nonlocal best, best_raw
            if cand is None:
                return
            if cand["enforced"] or not passive:
                if best is None or cand["impulse_error"] < best["impulse_error"]:
                    best = cand
            elif best_raw is None or cand["impulse_error"] < best_raw["impulse_error"]:
                best_raw = cand

        # doubling, then bisection between the last failing and the first
        # meeting order (the error falls with M, though not strictly)
        failed, found, M = 1, None, min(4, max_order)
        while True:
            cand = attempt(M)
            record(cand)
            if meets(cand):
                found = (M, cand)
                break
            failed = M
            if M >= max_order:
                break
            M = min(2 * M, max_order)
        while found is not None and found[0] - failed > 1:
            M = (failed + found[0]) // 2
            cand = attempt(M)
            record(cand)
            if meets(cand):
                found = (M, cand)
            else:
                failed = M
        if found is not None:
            best = found[1]
        if (best is None or best["impulse_error"] > tol) and best_raw is not None:
            if passive:
                problem.enforce_passivity(best_raw, passivity_margin)
                best_raw["enforced"] = True
            best_raw["impulse_error"] = problem.impulse_error(best_raw)
            if best is None or best_raw["impulse_error"] < best["impulse_error"]:
                best = best_raw
    if best is None:
        raise FitError("no fit could be built: the poles collapsed at every order; give `order` explicitly")
    if order == "auto" and best["impulse_error"] > tol:
        warnings.warn(
            f"impulse error {best['impulse_error']:.3g} does not meet tol = {tol:g} up to order {max_order} "
            f"(best: M = {best['M']}); returning that fit. Raise max_order, or use a coarser tol",
            RuntimeWarning, stacklevel=3)
    if passive and best.get("violations_left"):
        warnings.warn(f"passivity could not be enforced: {best['violations_left']} violating "
                      "interval(s) remain", RuntimeWarning, stacklevel=3)
    return problem.result(best, method, weight, spring, horizon, stability_margin)


@functools.wraps(_fit_stiffness)
def fit_stiffness(beam: Beam, **kwargs) -> RationalFit:
    with _one_blas_thread():
        return _fit_stiffness(beam, **kwargs)


def _clamp_stability(poles, margin):
    """Move poles with Re p > -margin |p| onto Re p = -margin |p| (Im kept)."""
    return np.where(poles.real > -margin * np.abs(poles), -margin * np.abs(poles) + 1j * poles.imag, poles)


class _FitProblem:
    """Data, weights and scaling of one fit; builds candidates of any order."""

    def __init__(self, beam, model, dof, omega, spring, weight, sigma, c_inf, alpha, shift=0.0):
        self.beam, self.model, self.dof, self.omega = beam, model, dof, omega
        self.c_inf, self.alpha, self.shift = c_inf, alpha, shift
        K = dynamic_stiffness(beam, omega, model=model, dof=dof)
        H = K - c_inf * (1j * omega + shift) ** alpha
        self.K0 = float(dynamic_stiffness(beam, [0.0], model=model, dof=dof)[0].real)
        self.K0_rational = self.K0 - c_inf * shift**alpha  # what the rational part must give at s = 0
        # weights from the port stiffness on s = sigma + i w (smooths the
        # square-root zeros of K), times sqrt(grid interval) (Parseval)
        Z = np.abs(spring + stiffness_laplace(beam, sigma + 1j * omega, model=model, dof=dof))
        wts = _weights(weight, Z, 0.0) * np.sqrt(np.gradient(omega))
        # scaled variables
        self.ws = float(omega.max()) / 10 if alpha == 1.0 else float(np.sqrt(omega.min() * omega.max()))
        self.Hs = float(np.max(np.abs(H)))
        self.st = 1j * omega / self.ws
        self.Ht = H / self.Hs
        self.wt = wts / np.max(wts)
        self.ref_norm = float(np.linalg.norm(self.wt * np.abs(spring + K) / self.Hs))
        # impulse error: port compliance on s = sigma + i w, trapezoidal rule from w = 0
        self.spring = spring
        wl, self.q_line = _line_quadrature(omega)
        self.s_line = sigma + 1j * wl
        self.Y_line = 1.0 / (spring + stiffness_laplace(beam, self.s_line, model=model, dof=dof))
        self.Kinf_line = c_inf * (self.s_line + shift) ** alpha
        self.dt_scaled = c_inf * self.ws / self.Hs if alpha == 1.0 else 0.0

    def impulse_error(self, cand):
        """Relative L2 error of the exp(-sigma t)-weighted impulse response of
        the port compliance 1/(k + K_fit) (Parseval on s = sigma + i w)."""
        from .vector_fitting import real_basis

        Kf = self.Kinf_line + self.Hs * (real_basis(self.s_line / self.ws, cand["poles"]) @ cand["c"])
        return _relative_compliance_error(self.q_line, self.Y_line, self.spring + Kf)

    def error(self, poles, c):
        from .vector_fitting import real_basis

        return float(np.linalg.norm(self.wt * (real_basis(self.st, poles) @ c - self.Ht)) / self.ref_norm)

    def fit(self, M, method, n_iter, stability_margin, static):
        from .vector_fitting import (
            initial_poles,
            n_coefficients,
            rational_to_pole_residue,
            relaxed_vector_fit,
            sk_fit,
        )

        st, Ht, wt = self.st, self.Ht, self.wt
        if method == "vf":
            def score(p):
                p = _clamp_stability(p, stability_margin)
                if n_coefficients(p) != M:
                    return np.inf
                trial = dict(static=static)
                self.set_poles(trial, p)
                return trial["err"]

            poles, info = relaxed_vector_fit(st, Ht, wt, initial_poles(M, st.imag.min(), st.imag.max()),
                                             n_iter=n_iter, score=score)
        else:
            P_, Q_, info = sk_fit(st, Ht, wt, M, n_iter=n_iter)
            pf, _ = rational_to_pole_residue(P_, Q_)
            pf = np.where(pf.real > 0, -np.conj(pf), pf)
            poles = np.array([complex(p.real, 0.0) if abs(p.imag) <= 1e-10 * abs(p) else p
                              for p in pf if p.imag >= -1e-10 * abs(p)])
        # stability margin: Re p <= -margin |p|
        moved = poles.real > -stability_margin * np.abs(poles)
        poles = _clamp_stability(poles, stability_margin)
        if n_coefficients(poles) != M:
            return None  # a conjugate pair collapsed onto the real axis
        cand = dict(M=M, info=info, static=static, n_moved=int(np.sum(moved)), violations_found=0,
                    points_enforced=0, perturbation=0.0, violations_left=0, poles_added=0, enforced=False)
        self.set_poles(cand, poles)
        cand["err_before"] = cand["err"]
        return cand

    def set_poles(self, cand, poles):
        """Least-squares coefficients of ``poles`` (with the static constraint
        if the candidate has it); updates cand."""
        from .vector_fitting import fit_coefficients, n_coefficients, real_basis

        rows, rhs = [], []
        if cand["static"]:
            rows.append(real_basis(np.array([0.0 + 0j]), poles)[0].real)
            rhs.append(self.K0_rational / self.Hs)
        c, cond = fit_coefficients(self.st, self.Ht, self.wt, poles, eq_rows=rows or None, eq_rhs=rhs or None)
        cand.update(poles=poles, c=c, rows=rows, rhs=rhs, cond=cond, err=self.error(poles, c),
                    M=n_coefficients(poles))

    def imag(self, poles, c, w_scaled, relative=False):
        """Im K_fit(i w) / Hs on a scaled grid (or Im K / |K| if relative)."""
        from .vector_fitting import real_basis

        s = 1j * np.asarray(w_scaled)
        Hf = real_basis(s, poles) @ c
        if self.alpha == 1.0:
            Kf = self.dt_scaled * s + Hf
        else:
            Kf = self.c_inf * (s * self.ws + self.shift) ** self.alpha / self.Hs + Hf
        return Kf.imag / np.abs(Kf) if relative else Kf.imag

    def violations(self, poles, c):
        """Intervals (scaled w) where Im K_fit < 0: eigenvalue crossings + grids."""
        from .passivity import crossing_frequencies, violation_intervals
        from .vector_fitting import expand

        w_lo, w_hi = 1e-3 * float(self.st.imag.min()), 1e3 * float(self.st.imag.max())
        roots = []
        if self.alpha == 1.0:
            roots = crossing_frequencies(*expand(poles, c), self.dt_scaled, w_hi)
        return violation_intervals(lambda w: self.imag(poles, c, w), poles, w_lo, w_hi, roots=roots)

    def worst_in(self, poles, c, lo, hi):
        lo = max(lo, 1e-9 * hi)
        wg = np.logspace(np.log10(lo), np.log10(hi), 400)
        return float(wg[np.argmin(self.imag(poles, c, wg))])

    def targets(self, w_scaled):
        """Lower bound of Im(Phi c) at scaled w: margin |K| w/(w + w_min)
        - Im K_inf (scaled); the margin vanishes like Im K as w -> 0."""
        Kex = dynamic_stiffness(self.beam, w_scaled * self.ws, model=self.model, dof=self.dof)
        Kinf = self.c_inf * (1j * w_scaled * self.ws + self.shift) ** self.alpha
        w_min = float(self.omega.min()) / self.ws
        return (self._margin * np.abs(Kex) * w_scaled / (w_scaled + w_min) - Kinf.imag) / self.Hs

    def enforce_passivity(self, cand, margin):
        """Make the candidate passive; updates cand.

        First the residues alone are perturbed (``_residue_qp``). If that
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
        self._margin = margin
        poles = cand["poles"]
        ints = self.violations(poles, cand["c"])
        cand["violations_found"] = len(ints)
        if not ints:
            return
        plain = dict(cand)
        self._residue_qp(plain, ints)
        if not plain["violations_left"] and plain["err"] <= 1.5 * cand["err"]:
            cand.update(plain)
            return
        cplx = poles[poles.imag != 0]
        low = float(np.min(np.abs(cplx if cplx.size else poles)))  # real poles may sit in the band
        w_floor = 1e-3 * float(self.st.imag.min())
        extra = sorted({hi / 3.0**j for lo, hi in ints if hi < 0.5 * low for j in range(3)
                        if hi / 3.0**j > max(lo, w_floor)})
        if not extra:
            cand.update(plain)
            return
        aug = dict(cand)
        self.set_poles(aug, np.concatenate([poles, -np.asarray(extra) + 0j]))
        aug["poles_added"] = len(extra)
        ints = self.violations(aug["poles"], aug["c"])
        if ints:
            self._residue_qp(aug, ints)
        if aug["violations_left"] <= plain["violations_left"] and \
                (plain["violations_left"] or aug["err"] < plain["err"] / 1.5):
            cand.update(aug)
        else:
            cand.update(plain)

    def _residue_qp(self, cand, ints):
        """Residue perturbation (QP, poles fixed) until no violation is left."""
        from .vector_fitting import real_basis

        poles, c0 = cand["poles"], cand["c"]
        c = c0
        cands = np.logspace(np.log10(self.st.imag.min()) - 3, np.log10(self.st.imag.max()) + 3, 600)
        n_pts = 0
        for _ in range(10):
            extra = [self.worst_in(poles, c, lo, hi) for lo, hi in ints]
            n_pts += len(extra)
            cands = np.unique(np.concatenate([cands, extra]))
            c = _passivity_qp(self.st, self.Ht, self.wt, poles, c, cand["rows"], cand["rhs"],
                              real_basis(1j * cands, poles).imag, self.targets(cands))
            ints = self.violations(poles, c)
            if not ints:
                break
        H0 = real_basis(self.st, poles) @ c0
        H1 = real_basis(self.st, poles) @ c
        cand.update(c=c, err=self.error(poles, c), points_enforced=n_pts, violations_left=len(ints),
                    perturbation=float(np.linalg.norm(self.wt * (H1 - H0)) / np.linalg.norm(self.wt * H0)))

    def result(self, best, method, weight, spring, horizon, stability_margin):
        from .vector_fitting import expand, pole_residue_to_rational

        poles, c, ws, Hs = best["poles"], best["c"], self.ws, self.Hs
        pf, rf = expand(poles, c)
        poles_phys = pf * ws
        res_phys = rf * ws * Hs
        P, Q = pole_residue_to_rational(pf, rf)
        M = len(Q) - 1
        P = P * Hs / ws ** np.arange(M)
        Q = Q / ws ** np.arange(M + 1)
        wg = np.logspace(np.log10(self.omega.min()) - 3, np.log10(self.omega.max()) + 3, 4000) / ws
        report = {
            "weight": weight,
            "spring": spring,
            "horizon": horizon,
            "omega_min": float(self.omega.min()),
            "omega_max": float(self.omega.max()),
            "n_points": int(self.omega.size),
            "iterations": int(best["info"]["iterations"]),
            "iteration_condition_number": float(best["info"]["condition_number"]),
            "fit_error_before_passivity": best["err_before"],
            "impulse_error": best["impulse_error"],
            "stability_margin": float(np.min(-poles_phys.real / np.abs(poles_phys))),
            "stability_margin_required": stability_margin,
            "poles_moved_for_stability": best["n_moved"],
            "passivity_violations_found": best["violations_found"],
            "passivity_points_enforced": best["points_enforced"],
            "passivity_poles_added": best["poles_added"],
            "passivity_perturbation": best["perturbation"],
            "passivity_margin": float(np.min(self.imag(poles, c, wg, relative=True))),
            "static_error": float(abs(np.sum(-res_phys / poles_phys).real - self.K0_rational)
                                  / max(abs(self.K0), 1.0)),
        }
        return RationalFit(P=P, Q=Q, c_inf=self.c_inf, alpha=self.alpha, model=self.model, dof=self.dof,
                           omega=self.omega, fit_error=best["err"], condition_number=float(best["cond"]),
                           method=method, pole_residue=(poles_phys, res_phys), report=report, shift=self.shift)


def _passivity_qp(st, Ht, wt, poles, c0, eq_rows, eq_rhs, G, g):
    """min ||wt (Phi c - Ht)||^2  s.t.  eq_rows c = eq_rhs,  G c >= g.

    Solved exactly as a least-distance problem (Lawson & Hanson, "Solving
    Least Squares Problems", ch. 23): the equality constraint is eliminated
    by its null space, the objective is whitened by the SVD of the
    least-squares matrix, and the dual is a non-negative least-squares
    problem (``scipy.optimize.nnls``). If that is numerically infeasible,
    SLSQP from ``c0`` is used instead.
    """
    from .vector_fitting import weighted_system

    As, bb, scale = weighted_system(st, Ht, wt, poles)
    Gs = G / scale
    gn = np.linalg.norm(Gs, axis=1)
    gn[gn == 0] = 1.0
    Gs, gs = Gs / gn[:, None], np.asarray(g, dtype=float) / gn
    n = As.shape[1]
    x0, N = np.zeros(n), np.eye(n)
    if eq_rows:
        E = np.atleast_2d(eq_rows) / scale
        e = np.asarray(eq_rhs, dtype=float)
        x0 = np.linalg.lstsq(E, e, rcond=None)[0]
        N = scipy.linalg.null_space(E)
    x = _lsi(As @ N, bb - As @ x0, Gs @ N, gs - Gs @ x0)
    if x is not None:
        x = x0 + N @ x
        if np.all(Gs @ x >= gs - 1e-9 * max(1.0, float(np.max(np.abs(gs))))):
            return x / scale
    return _passivity_slsqp(As, bb, Gs, gs, eq_rows, eq_rhs, scale, c0)


def _lsi(A, b, G, h):
    """min ||A y - b|| s.t. G y >= h via LDP/NNLS; None if it fails."""
    import scipy.optimize

    U, S, Vt = np.linalg.svd(A, full_matrices=False)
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
    u, _ = scipy.optimize.nnls(Em, f, maxiter=50 * Em.shape[1])
    r = Em @ u - f
    if abs(r[-1]) < 1e-12:
        return None  # infeasible (numerically)
    z = -r[:-1] / r[-1]
    return T @ (z + ub)


def _passivity_slsqp(As, bb, Gs, gs, eq_rows, eq_rhs, scale, c0):
    import scipy.optimize

    nb = np.linalg.norm(bb)
    cons = [{"type": "ineq", "fun": lambda x: Gs @ x - gs, "jac": lambda x: Gs}]
    if eq_rows:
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
