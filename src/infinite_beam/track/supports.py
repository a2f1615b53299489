"""Discrete rail supports: rail pad, sleeper and ballast at a constant spacing
(docs/track.md, "Discrete supports").

Each support is, per rail, a rail pad (spring k_p [N/m] and dashpot c_p
[N s/m]) between the rail and a (half-)sleeper of mass m_s [kg], and the
ballast (k_b [N/m], c_b [N s/m]) between the sleeper and rigid ground. The
supports sit at x = offset + j * spacing inside a section.

The equivalent continuous bed (what the absorbing ends of a discretely
supported section use, since the end boundaries are continuously supported)
smears one support over its spacing a and keeps the support's dynamic
stiffness to first order in the frequency: the pad and the ballast in series,

    k_s = k_p k_b / (k_p + k_b),   c_s = (c_p k_b^2 + c_b k_p^2) / (k_p + k_b)^2,

b = k_s / a [N/m^2], c = c_s / a [N s/m^2] (the sleeper mass enters only at
second order and is left out: a Kelvin bed has no mass).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..checks import check_fields, check_model, check_real

__all__ = ["DiscreteSupports"]


@dataclass(frozen=True)
class DiscreteSupports:
    """Rail pad, sleeper and ballast per rail seat (module docstring); SI units.

    Defaults: a typical ballasted track with concrete sleepers, one rail's
    share: spacing 0.6 m, pad 1.2e8 N/m and 2.5e4 N s/m, half-sleeper 150 kg,
    ballast 5e7 N/m and 5e4 N s/m. ``offset`` [m]: the first support's x in a
    section (default: half a spacing, so a section of whole bays ends at mid-span).
    """

    spacing: float = 0.6
    k_p: float = 1.2e8
    c_p: float = 2.5e4
    m_s: float = 150.0
    k_b: float = 5.0e7
    c_b: float = 5.0e4
    offset: float | None = None

    def __post_init__(self):
        fields = (("spacing", "support spacing a", "m", True), ("k_p", "pad stiffness k_p", "N/m", True),
                  ("c_p", "pad damping c_p", "N s/m", False), ("m_s", "sleeper mass m_s", "kg", False),
                  ("k_b", "ballast stiffness k_b", "N/m", True), ("c_b", "ballast damping c_b", "N s/m", False))
        check_fields(self, fields)
        if self.offset is None:
            object.__setattr__(self, "offset", 0.5 * self.spacing)
        object.__setattr__(self, "offset", check_real("support offset", self.offset, "m", low=0.0))

    def with_(self, **changes) -> "DiscreteSupports":
        """A copy with some values changed (checked again)."""
        return replace(self, **changes)

    @property
    def support_stiffness(self) -> float:
        """k_s = k_p k_b / (k_p + k_b) [N/m]: one support's static stiffness."""
        return self.k_p * self.k_b / (self.k_p + self.k_b)

    @property
    def support_damping(self) -> float:
        """c_s = (c_p k_b^2 + c_b k_p^2) / (k_p + k_b)^2 [N s/m]: one support's
        damping to first order in the frequency."""
        return (self.c_p * self.k_b**2 + self.c_b * self.k_p**2) / (self.k_p + self.k_b) ** 2

    def equivalent_bed(self) -> tuple:
        """(b, c) [N/m^2, N s/m^2] of the equivalent continuous Kelvin bed."""
        return self.support_stiffness / self.spacing, self.support_damping / self.spacing

    def pinned_pinned_frequency(self, beam, model: str = "timoshenko", n: int = 1) -> float:
        """f_pp [Hz]: the n-th mode of one span of the rail ``beam`` pinned at two
        supports (w = 0, free rotation; the wave sin(n pi x / a)), the beam's own bed b
        included. Euler-Bernoulli: sqrt((EI k^4 + b) / rhoA) / (2 pi), k = n pi / a;
        Timoshenko: the lower root of
        det [[kGA k^2 + b - rhoA w^2, kGA k], [kGA k, EI k^2 + kGA - rhoI w^2]] = 0."""
        k = n * math.pi / self.spacing
        if check_model(model) == "euler-bernoulli":
            return math.sqrt((beam.EI * k**4 + beam.b) / beam.rhoA) / (2.0 * math.pi)
        A = beam.rhoA * beam.rhoI  # A x^2 - B x + C = 0 in x = w^2
        B = beam.rhoA * (beam.EI * k * k + beam.kGA) + beam.rhoI * (beam.kGA * k * k + beam.b)
        C = (beam.kGA * k * k + beam.b) * (beam.EI * k * k + beam.kGA) - (beam.kGA * k) ** 2
        w2 = 2.0 * C / (B + math.sqrt(B * B - 4.0 * A * C))  # the lower root, without cancellation
        return math.sqrt(w2) / (2.0 * math.pi)

    def positions(self, length: float) -> list:
        """x [m] of the supports inside 0 <= x <= length [m]."""
        n = int(math.floor((length - self.offset) / self.spacing + 1e-9)) + 1
        return [self.offset + j * self.spacing for j in range(max(n, 0))]
