"""Beam data: the immutable description of an infinite beam on a Winkler bed.

Holds the material and section properties of the rail
and the Winkler bed, and derives the quantities used by the stiffness formulas
(Sec. 2 of Ruge & Birk 2007).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .checks import check_real
from .exceptions import BeamParameterError

__all__ = ["Beam", "uic60"]


@dataclass(frozen=True)
class Beam:
    """Infinite beam on an elastic (Winkler) foundation. SI units throughout.

    Parameters
    ----------
    E : float
        Young's modulus [Pa], > 0.
    nu : float
        Poisson's ratio [-], in (-1, 0.5).
    I : float
        Second moment of area [m^4], > 0.
    A : float
        Cross-section area [m^2], > 0.
    rhoA : float
        Mass per unit length [kg/m], > 0.
    kappa : float
        Shear coefficient [-], > 0.
    b : float
        Winkler bed stiffness per unit length [N/m^2], >= 0.
    c : float
        Bed damping per unit length [N s/m^2], >= 0: a Kelvin bed b + c s
        (default 0, the Winkler bed of the paper).

    Raises
    ------
    BeamParameterError
        If a value is non-finite or out of range; the message names the
        quantity, its unit, the allowed range and the value received.
    """

    E: float
    nu: float
    I: float  # noqa: E741  (the paper's symbol)
    A: float
    rhoA: float
    kappa: float = 5.0 / 6.0
    b: float = 0.0
    c: float = 0.0

    def __post_init__(self):
        checks = {
            "E": ("Young's modulus E", "Pa", dict(low=0.0, low_open=True)),
            "nu": ("Poisson's ratio nu", "-", dict(low=-1.0, high=0.5, low_open=True, high_open=True)),
            "I": ("second moment of area I", "m^4", dict(low=0.0, low_open=True)),
            "A": ("cross-section area A", "m^2", dict(low=0.0, low_open=True)),
            "rhoA": ("mass per unit length rhoA", "kg/m", dict(low=0.0, low_open=True)),
            "kappa": ("shear coefficient kappa", "-", dict(low=0.0, low_open=True)),
            "b": ("Winkler stiffness b", "N/m^2", dict(low=0.0)),
            "c": ("bed damping c", "N s/m^2", dict(low=0.0)),
        }
        for field, (label, unit, rng) in checks.items():
            v = check_real(label, getattr(self, field), unit, error=BeamParameterError, **rng)
            object.__setattr__(self, field, v)

    # ----------------------------------------------------------------- derived
    @property
    def G(self) -> float:
        """Shear modulus G = E / (2 (1 + nu)) [Pa]."""
        return self.E / (2.0 * (1.0 + self.nu))

    @property
    def rho(self) -> float:
        """Density rho = rhoA / A [kg/m^3]."""
        return self.rhoA / self.A

    @property
    def EI(self) -> float:
        """Bending stiffness [N m^2]."""
        return self.E * self.I

    @property
    def kGA(self) -> float:
        """Shear stiffness kappa G A [N]."""
        return self.kappa * self.G * self.A

    @property
    def rhoI(self) -> float:
        """Rotary inertia per unit length rho I [kg m]."""
        return self.rho * self.I

    @property
    def c_T(self) -> float:
        """Shear wave speed sqrt(kappa G / rho) [m/s]."""
        return math.sqrt(self.kappa * self.G / self.rho)

    @property
    def c_R(self) -> float:
        """Bar (rotation) wave speed sqrt(E / rho) [m/s]."""
        return math.sqrt(self.E / self.rho)

    @property
    def omega1(self) -> float:
        """Cut-off frequency sqrt(b / rhoA) [rad/s], Eq. (78)."""
        return math.sqrt(self.b / self.rhoA)

    @property
    def omega2(self) -> float:
        """Second Timoshenko frequency sqrt(kappa G A / (rho I)) [rad/s], Eq. (78)."""
        return math.sqrt(self.kGA / self.rhoI)

    def with_(self, **changes) -> "Beam":
        """Return a copy with some properties changed (validated again)."""
        return replace(self, **changes)


def uic60(*, b: float = 4.375e6, c: float = 0.0) -> Beam:
    """The 60E1 (UIC60) rail of the paper's example, Eq. (77).

    Parameters
    ----------
    b : float, optional
        Winkler stiffness [N/m^2]. Default 4.375e6 (Eq. 77); the time-domain
        example of Fig. 2 uses b = 0.
    c : float, optional
        Bed damping [N s/m^2] (default 0).
    """
    return Beam(E=2.1e11, nu=0.3, I=3.055e-5, A=7.686e-3, rhoA=60.34, kappa=5.0 / 6.0, b=b, c=c)
