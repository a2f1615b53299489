"""A rail on a layered ground: a frequency-dependent bed (docs/user-stiffness.md).

The ground under one rail, per unit length of track, is a Kelvin-Voigt layer (the ballast
and sub-ballast: stiffness k_l [N/m^2], damping c_l [N s/m^2]) in series with the
homogeneous half-space beneath it. The half-space is Wolf's translational cone (J. P. Wolf,
Foundation Vibration Analysis Using Simple Physical Models, 1994) under a rigid disk of
radius r0 [m], one per support spacing d [m]: a spring K_g, a dashpot C_g and, for
nu > 1/3, a trapped mass Delta M,

    K_g = rho c^2 pi r0^2 / z0,  C_g = rho c pi r0^2,  z0 / r0 = (pi / 4) (1 - nu) (c / c_s)^2,
    c = c_p (nu <= 1/3) or 2 c_s (nu > 1/3),  Delta M = 2.4 (nu - 1/3) rho pi r0^3 (nu > 1/3),

so that the bed per unit length is k(s) = kv g / (kv + g) with kv = k_l + c_l s and
g = (K_g + C_g s + Delta M s^2) / d. The rail on this bed (``stiffness.stiffness_laplace``
with ``bed``) has an exact point stiffness K(s) for every Re s >= 0, so its fit, port and
FMU have an exact yardstick (``point_stiffness.PointStiffness.exact_response``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .beam import Beam
from .checks import check_fields, check_real
from .point_stiffness import PointStiffness

__all__ = ["LayeredGround"]


@dataclass(frozen=True)
class LayeredGround:
    """A Kelvin-Voigt layer on a half-space cone, per rail (module docstring); SI units.
    Defaults: ballast k_l = 1.2e8 N/m^2, c_l = 5e4 N s/m^2 on a soft soil (rho = 1800 kg/m^3,
    c_s = 100 m/s, nu = 0.3) loaded through disks of r0 = 0.5 m every d = 0.6 m."""

    k_l: float = 1.2e8
    c_l: float = 5.0e4
    rho: float = 1800.0
    c_s: float = 100.0
    nu: float = 0.3
    r0: float = 0.5
    spacing: float = 0.6

    def __post_init__(self):
        check_fields(self, (("k_l", "layer stiffness k_l", "N/m^2", True), ("c_l", "layer damping c_l", "N s/m^2", False),
                            ("rho", "soil density rho", "kg/m^3", True), ("c_s", "soil shear-wave speed c_s", "m/s", True),
                            ("r0", "cone disk radius r0", "m", True), ("spacing", "cone spacing d", "m", True)))
        object.__setattr__(self, "nu", check_real("soil Poisson's ratio nu", self.nu, "-", low=0.0, high=0.5,
                                                  high_open=True))

    @property
    def cone(self) -> tuple:
        """(K_g [N/m], C_g [N s/m], Delta M [kg]) of one disk's cone."""
        r0, nu, cs = self.r0, self.nu, self.c_s
        if nu <= 1.0 / 3.0:
            c, dM = cs * np.sqrt(2.0 * (1.0 - nu) / (1.0 - 2.0 * nu)), 0.0
        else:
            c, dM = 2.0 * cs, 2.4 * (nu - 1.0 / 3.0) * self.rho * np.pi * r0**3
        z0 = 0.25 * np.pi * (1.0 - nu) * (c / cs) ** 2 * r0
        area = np.pi * r0**2
        return self.rho * c * c * area / z0, self.rho * c * area, dM

    def bed(self, s):
        """(k(s) [N/m^2], dk/ds [N s/m^2]) of the bed per unit length of rail, complex s."""
        s = np.asarray(s, dtype=complex)
        K_g, C_g, dM = self.cone
        kv, dkv = self.k_l + self.c_l * s, self.c_l
        g, dg = (K_g + C_g * s + dM * s * s) / self.spacing, (C_g + 2.0 * dM * s) / self.spacing
        total = kv + g
        return kv * g / total, (dkv * g * g + dg * kv * kv) / (total * total)

    @property
    def static_bed(self) -> float:
        """k(0) [N/m^2]."""
        return float(self.bed(np.array([0.0]))[0][0].real)

    def rail_stiffness(self, rail: Beam) -> PointStiffness:
        """The point stiffness of the infinite Timoshenko ``rail`` (its own bed ignored) on this ground,
        on the fit grid of the same rail on the static bed (``rational.grids.default_grid``)."""
        from .rational.grids import default_grid
        from .stiffness import asymptotic_coefficient, stiffness_laplace

        bare = rail.with_(b=0.0, c=0.0)
        return PointStiffness.from_function(
            lambda s: stiffness_laplace(bare, s, bed=self.bed), c_inf=asymptotic_coefficient(bare),
            omega=default_grid(rail.with_(b=self.static_bed, c=0.0)), name="rail on a layered ground")
