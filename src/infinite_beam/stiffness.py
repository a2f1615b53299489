"""Exact dynamic stiffness of the infinite Timoshenko and Euler-Bernoulli beams.

Point stiffness K_F (force / displacement) and K_M
(moment / rotation) of an infinite beam on a Winkler bed loaded at x = 0,
time factor e^{st} with s = i omega (Sec. 2 of Ruge & Birk 2007).

The formulas are evaluated for complex Laplace variable ``s`` with Re s >= 0,
so the same code serves the frequency axis (s = i omega) and the shifted line
of the exponential-window inverse transform (s = sigma + i omega).

Timoshenko closed form
----------------------
With lambda_j = mu_j^2 the roots of Eq. (8) and M_Tb = b + rhoA s^2, the
paper's Eqs. (32), (33) reduce to (eliminating the mode rotations r_j)

    K_F = 2 kGA M_Tb (mu1 + mu2) / (M_Tb + kGA mu1 mu2),
    K_M = 2 EI kGA mu1 mu2 (mu1 + mu2) / (M_Tb + kGA mu1 mu2),

which stay regular at a double root (mu1 = mu2) and at omega~2, where one
root vanishes. The only removable 0/0 points are M_Tb = 0 with mu1 mu2 = 0
(omega = omega~1, and omega = 0 when b = 0), where K_F = 0 exactly; K_M = 0
too when b = 0 and omega = 0.
"""
from __future__ import annotations

import numpy as np

from .beam import Beam
from .checks import DOFS, MODELS, check_dof, check_finite_array, check_model
from .exceptions import ParameterError

__all__ = [
    "decaying_roots",
    "MODELS",
    "DOFS",
    "check_model",
    "check_dof",
    "stiffness_laplace",
    "dynamic_stiffness",
    "asymptotic_coefficient",
    "asymptotic_exponent",
    "asymptotic_stiffness",
]


def _branch_sqrt(lam: np.ndarray, on_axis: np.ndarray, direction=1.0) -> np.ndarray:
    """mu = sqrt(lambda) with the branch rule of Eq. (30).

    Re mu > 0 (decaying mode). Where lambda is real and negative on the
    frequency axis, mu = +-i sqrt(-lambda): the sign is that of
    ``direction`` = Im(d lambda / d sigma), so that mu is the limit
    sigma -> 0+ of the decaying root on s = sigma + i omega. For ordinary
    outgoing waves this is +i (Im mu > 0); it differs only for a backward
    wave, which the Timoshenko beam has just below omega~1, where
    0 < b - rhoA w^2 < (rhoI w^2)^2 / (4 EI): a band of relative width
    (rhoI omega~1^2)^2 / (8 EI b) (1.35e-6 for the paper's rail).
    """
    mu = np.sqrt(lam)
    neg_real = on_axis & (lam.real < 0) & (np.abs(lam.imag) <= 1e-12 * np.abs(lam))
    sign = np.where(np.asarray(direction) < 0, -1.0, 1.0)
    mu = np.where(neg_real, 1j * sign * np.sqrt(np.abs(lam.real)), mu)
    return mu


def _as_s(s):
    s = np.asarray(s, dtype=complex)
    if not np.all(np.isfinite(s)):
        raise ParameterError("Laplace variable s [1/s] must be finite")
    if np.any(s.real < 0):
        raise ParameterError(
            f"Laplace variable s [1/s] must have Re s >= 0; received Re s = {s.real.min()!r}"
        )
    return s


def decaying_roots(beam: Beam, s, model: str, c: float | None = None, bed=None):
    """M_Tb = b + c s + rhoA s^2 and the two roots mu1, mu2 of the decaying
    modes e^{-mu x} at s (Re s >= 0), by the branch rule (docs/theory.md).

    Euler-Bernoulli: the roots of mu^4 = -M_Tb / EI with Re mu > 0.
    Timoshenko: mu_j = sqrt(lambda_j) of the quadratic in lambda (larger root
    first, numerically stable), the sign on the axis from d lambda / d sigma.
    ``c`` [N s/m^2] is the damping of a Kelvin bed (default: the beam's ``c``);
    ``bed`` a frequency-dependent bed instead, (k(s), dk/ds) [N/m^2, N s/m^2] for
    complex s (``ground.LayeredGround.bed``)."""
    c = beam.c if c is None else c
    on_axis = s.real == 0
    k_bed, dk_bed = (beam.b + c * s, c) if bed is None else bed(s)
    M_Tb = k_bed + beam.rhoA * s * s  # = b - rhoA omega^2 on the axis (c = 0)
    if model == "euler-bernoulli":
        root = np.sqrt(-M_Tb / beam.EI)  # mu^2
        return M_Tb, _branch_sqrt(root, on_axis), _branch_sqrt(-root, on_axis)
    kGA, EI = beam.kGA, beam.EI
    M_R = beam.rhoI * s * s  # = -rho I omega^2 on the axis
    a = kGA * EI
    bq = kGA * M_R + EI * M_Tb
    cq = M_Tb * (M_R + kGA)
    sq = np.sqrt(bq * bq - 4.0 * a * cq)
    # numerically stable quadratic formula: the larger root first
    sign = np.where((bq.real * sq.real + bq.imag * sq.imag) >= 0, 1.0, -1.0)
    big = (bq + sign * sq) / (2.0 * a)
    with np.errstate(divide="ignore", invalid="ignore"):
        small = np.where(big != 0, cq / (a * np.where(big != 0, big, 1.0)), 0.0)
    # d lambda / ds = -(df/ds) / (df/dlambda) for f = a lam^2 - bq lam + cq
    dM_Tb = dk_bed + 2.0 * beam.rhoA * s
    dbq = 2.0 * s * kGA * beam.rhoI + EI * dM_Tb
    dcq = dM_Tb * (M_R + kGA) + 2.0 * beam.rhoI * s * M_Tb

    def direction(lam):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.nan_to_num(((dbq * lam - dcq) / (2.0 * a * lam - bq)).imag)

    return M_Tb, _branch_sqrt(big, on_axis, direction(big)), _branch_sqrt(small, on_axis, direction(small))


def stiffness_laplace(beam: Beam, s, *, model: str = "timoshenko", dof: str = "force", bed=None):
    """Exact point stiffness K(s) of the infinite beam for complex s, Re s >= 0.

    Parameters
    ----------
    beam : Beam
        Beam and Winkler bed.
    s : complex or ndarray, shape (n,)
        Laplace variable [1/s]; s = i omega on the frequency axis.
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}
        "force": K_F [N/m] (Eq. 32 / 40); "moment": K_M [N m/rad] (Eq. 33 / 41).
    bed : callable, optional
        A frequency-dependent bed in place of the beam's b + c s: s -> (k(s), dk/ds)
        [N/m^2, N s/m^2] (``ground.LayeredGround.bed``).

    Returns
    -------
    K : complex ndarray, same shape as ``s``
    """
    model = check_model(model)
    dof = check_dof(dof)
    s = _as_s(s)
    M_Tb, mu1, mu2 = decaying_roots(beam, s, model, bed=bed)
    if model == "euler-bernoulli":
        if dof == "force":
            return 2.0 * beam.EI * mu1 * mu2 * (mu1 + mu2)
        return 2.0 * beam.EI * (mu1 + mu2)
    kGA, EI = beam.kGA, beam.EI
    den = M_Tb + kGA * mu1 * mu2
    degenerate = den == 0
    den = np.where(degenerate, 1.0, den)
    if dof == "force":
        K = 2.0 * kGA * M_Tb * (mu1 + mu2) / den
    else:
        K = 2.0 * EI * kGA * mu1 * mu2 * (mu1 + mu2) / den
        # 0/0 only for b = 0 at s = 0, where the beam has no static stiffness
    return np.where(degenerate, 0.0, K)


def dynamic_stiffness(beam: Beam, omega, *, model: str = "timoshenko", dof: str = "force"):
    """Exact dynamic stiffness K(omega) on the frequency axis (s = i omega).

    Parameters
    ----------
    beam : Beam
    omega : float or ndarray, shape (n,)
        Angular frequency [rad/s], >= 0.
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}

    Returns
    -------
    K : complex ndarray, shape (n,)
        K_F [N/m] or K_M [N m/rad]. Real below omega~1; for the Timoshenko beam
        purely imaginary above omega~2.
    """
    omega = check_finite_array("angular frequency omega", omega, "rad/s",
                               error=ParameterError, low=0.0)
    return stiffness_laplace(beam, 1j * omega, model=model, dof=dof)


def asymptotic_exponent(model: str, dof: str) -> float:
    """Power alpha of the high-frequency limit K_inf = c s^alpha."""
    model, dof = check_model(model), check_dof(dof)
    if model == "timoshenko":
        return 1.0
    return 1.5 if dof == "force" else 0.5


def asymptotic_coefficient(beam: Beam, *, model: str = "timoshenko", dof: str = "force") -> float:
    """Coefficient c of the high-frequency limit K_inf(s) = c s^alpha.

    Timoshenko: c = 2 A sqrt(kappa G rho) = 2 kGA / c_T [N s/m] (Eq. 34) or
    2 I sqrt(E rho) = 2 EI / c_R [N m s] (Eq. 35), alpha = 1 (dashpots).
    Euler-Bernoulli: c = 2 sqrt(2) EI C^{3/4} (alpha = 3/2, Eq. 43) or
    2 sqrt(2) EI C^{1/4} (alpha = 1/2, Eq. 44), C = rhoA / EI.
    """
    model, dof = check_model(model), check_dof(dof)
    if model == "timoshenko":
        if dof == "force":
            return 2.0 * beam.A * np.sqrt(beam.kappa * beam.G * beam.rho)
        return 2.0 * beam.I * np.sqrt(beam.E * beam.rho)
    C = beam.rhoA / beam.EI
    if dof == "force":
        return 2.0 * np.sqrt(2.0) * beam.EI * C**0.75
    return 2.0 * np.sqrt(2.0) * beam.EI * C**0.25


def asymptotic_stiffness(beam: Beam, omega, *, model: str = "timoshenko", dof: str = "force"):
    """High-frequency limit K_inf(omega) = c (i omega)^alpha (Eqs. 34, 35, 43, 44).

    Parameters
    ----------
    omega : float or ndarray, shape (n,)
        Angular frequency [rad/s], >= 0.

    Returns
    -------
    K_inf : complex ndarray, shape (n,)
    """
    omega = check_finite_array("angular frequency omega", omega, "rad/s",
                               error=ParameterError, low=0.0)
    c = asymptotic_coefficient(beam, model=model, dof=dof)
    alpha = asymptotic_exponent(model, dof)
    return c * (1j * omega) ** alpha
