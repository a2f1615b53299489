"""Exact end stiffness of the semi-infinite beam: the coupled 2 x 2 relation
[F, M] = S(s) [w, phi] at the end of a beam that continues to infinity
(docs/theory.md, "The semi-infinite beam end").

F and M are the external force and moment on the end, doing work on the end
displacement w and rotation phi. For the right end (the beam occupies
x >= 0), with mu1, mu2 the decaying roots of the point stiffness (same branch
rule) and M_Tb = b + rhoA s^2:

* Timoshenko, den = M_Tb + kGA mu1 mu2:
  S11 = kGA M_Tb (mu1 + mu2) / den,  S12 = kGA M_Tb / den,
  S22 = EI kGA mu1 mu2 (mu1 + mu2) / den  (= K_F / 2, K_M / 2);
* Euler-Bernoulli: S = EI [[mu1 mu2 (mu1 + mu2), mu1 mu2], [mu1 mu2, mu1 + mu2]].

The left end (x <= 0) has S12 with the opposite sign. A damped (Kelvin) bed
is b + c s (``c`` [N s/m^2]).
"""
from __future__ import annotations

import numpy as np

from .beam import Beam
from .checks import check_choice, check_finite_array, check_model, check_real
from .exceptions import ParameterError
from .stiffness import _as_s, decaying_roots

__all__ = ["SIDES", "end_stiffness", "end_stiffness_laplace", "end_asymptote", "check_side"]

SIDES = ("right", "left")


def check_side(side) -> str:
    """"right" (the beam is x >= 0 beyond the end) or "left" (x <= 0)."""
    return check_choice("side", side, SIDES)


def end_stiffness_laplace(beam: Beam, s, *, model: str = "timoshenko", side: str = "right",
                          c: float | None = None) -> np.ndarray:
    """Exact end stiffness S(s) for complex s, Re s >= 0: shape s.shape + (2, 2).

    Parameters
    ----------
    beam : Beam
    s : complex or ndarray
        Laplace variable [1/s]; s = i omega on the frequency axis.
    model : {"timoshenko", "euler-bernoulli"}
    side : {"right", "left"}
        Where the semi-infinite beam lies: x >= 0 ("right": it continues a
        finite model to the right of its end) or x <= 0 ("left").
    c : float or None
        Bed damping [N s/m^2], >= 0 (Kelvin bed b + c s; default: ``beam.c``).

    Returns
    -------
    S : complex ndarray, shape s.shape + (2, 2)
        [[S_ww [N/m], S_wphi [N/rad]], [S_phiw [N], S_phiphi [N m/rad]]].
    """
    model = check_model(model)
    side = check_side(side)
    c = beam.c if c is None else check_real("bed damping c", c, "N s/m^2", low=0.0)
    s = _as_s(s)
    M_Tb, mu1, mu2 = decaying_roots(beam, s, model, c)
    S = np.empty(s.shape + (2, 2), dtype=complex)
    if model == "euler-bernoulli":
        p = mu1 * mu2
        S[..., 0, 0] = beam.EI * p * (mu1 + mu2)
        S[..., 0, 1] = S[..., 1, 0] = beam.EI * p
        S[..., 1, 1] = beam.EI * (mu1 + mu2)
    else:
        kGA, EI = beam.kGA, beam.EI
        den = M_Tb + kGA * mu1 * mu2
        degenerate = den == 0  # b = c = 0 at s = 0: the free beam has no static stiffness
        den = np.where(degenerate, 1.0, den)
        S[..., 0, 0] = np.where(degenerate, 0.0, kGA * M_Tb * (mu1 + mu2) / den)
        S[..., 0, 1] = S[..., 1, 0] = np.where(degenerate, 0.0, kGA * M_Tb / den)
        S[..., 1, 1] = np.where(degenerate, 0.0, EI * kGA * mu1 * mu2 * (mu1 + mu2) / den)
    if side == "left":
        S[..., 0, 1] *= -1.0
        S[..., 1, 0] *= -1.0
    return S


def end_stiffness(beam: Beam, omega, *, model: str = "timoshenko", side: str = "right",
                  c: float | None = None) -> np.ndarray:
    """Exact end stiffness on the frequency axis (s = i omega), omega [rad/s] >= 0:
    shape omega.shape + (2, 2)."""
    omega = check_finite_array("angular frequency omega", omega, "rad/s", error=ParameterError, low=0.0)
    return end_stiffness_laplace(beam, 1j * omega, model=model, side=side, c=c)


def end_asymptote(beam: Beam, *, model: str = "timoshenko", side: str = "right") -> dict:
    """The high-frequency limit of S (docs/theory.md).

    Timoshenko: S ~ s D + E with D = diag(sqrt(kGA rhoA), sqrt(EI rhoI))
    [N s/m, N m s/rad] (half the point dashpots) and E the constant limit of
    S - s D (computed at large real s; E12 carries the side's sign).
    Euler-Bernoulli: S ~ EI [[sqrt2 C^(3/4) s^(3/2), C^(1/2) s], [C^(1/2) s,
    sqrt2 C^(1/4) s^(1/2)]], C = rhoA / EI, exact for b = 0: returned as the
    coefficients ``c`` (2 x 2) and exponents ``alpha`` (2 x 2).
    """
    model, side = check_model(model), check_side(side)
    sgn = 1.0 if side == "right" else -1.0
    if model == "timoshenko":
        D = np.diag([np.sqrt(beam.kGA * beam.rhoA), np.sqrt(beam.EI * beam.rhoI)])
        s_big = 1e5 * beam.omega2
        E = (end_stiffness_laplace(beam, np.array([s_big + 0j]), model=model, side=side)[0] - s_big * D).real
        E = 0.5 * (E + E.T)
        return {"D": D, "E": E}
    C = beam.rhoA / beam.EI
    coef = beam.EI * np.array([[np.sqrt(2.0) * C**0.75, sgn * C**0.5], [sgn * C**0.5, np.sqrt(2.0) * C**0.25]])
    return {"c": coef, "alpha": np.array([[1.5, 1.0], [1.0, 0.5]])}
