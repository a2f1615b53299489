"""A wheel rolling over a track section with absorbing ends, with nonlinear
Hertz contact, solved monolithically (docs/moving-load.md, "A rolling wheel").

The wheel: mass m [kg] under a static load W [N] (its share of the vehicle),
rolling at speed v. Displacements are positive downward (as the load on the
rail). The contact compression is delta = z - w_rail(x_c) - r(x_c), z the
wheel's displacement, w_rail the rail's under the contact point, r the
irregularity (positive: the running surface lies lower, e.g. in a dip); the
contact force is F = k_H max(delta, 0)^(3/2) (Hertz; no tension, so the
wheel may lose contact).

Each step (Newmark's average acceleration for the rail and the wheel) is
solved exactly: with the rail's response u = u0 + g F to the contact force
(two solves with the factorised rail matrix, ``TrackSection.trial`` and
``solve_load``), the wheel's z = (b - F)/a, and
delta decreasing in F, the contact force is the unique root of
F = k_H max(delta(F), 0)^(3/2) on [0, F0], found by bracketing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from .checks import check_real
from .exceptions import ParameterError
from .moving_load import local_deflection, shape_functions

__all__ = ["Wheel", "dipped_joint", "wheel_flat", "fra_psd", "random_roughness", "rolling_wheel_response"]


@dataclass(frozen=True)
class Wheel:
    """A wheel: mass m [kg] > 0, static load W [N] >= 0, Hertz constant k_H [N/m^1.5] > 0."""

    m: float = 600.0
    W: float = 1e5
    k_H: float = 9.4e10

    def __post_init__(self):
        for name, low_open, unit in (("m", True, "kg"), ("W", False, "N"), ("k_H", True, "N/m^1.5")):
            object.__setattr__(self, name, check_real(f"wheel {name}", getattr(self, name), unit, low=0.0,
                                                      low_open=low_open))

    @property
    def static_compression(self) -> float:
        """(W / k_H)^(2/3) [m]: the contact compression under the static load."""
        return (self.W / self.k_H) ** (2.0 / 3.0)


def dipped_joint(x_joint: float, depth: float, length: float):
    """r(x) of a cosine dip [m] of ``depth`` [m] over ``length`` [m] starting at x_joint [m]."""
    depth = check_real("dip depth", depth, "m")
    length = check_real("dip length", length, "m", low=0.0, low_open=True)

    def r(x):
        x = np.asarray(x, dtype=float)
        inside = (x >= x_joint) & (x <= x_joint + length)
        return np.where(inside, 0.5 * depth * (1.0 - np.cos(2.0 * np.pi * (x - x_joint) / length)), 0.0)

    return r


def wheel_flat(x_first: float, length: float, depth: float, radius: float = 0.46):
    """r(x) of a rounded wheel flat [m]: a haversine dip of ``depth`` [m] over
    ``length`` [m] of the running circle, first met at x_first [m] and again every
    wheel circumference 2 pi ``radius`` [m] (default 0.46 m)."""
    length = check_real("flat length", length, "m", low=0.0, low_open=True)
    depth = check_real("flat depth", depth, "m")
    circ = 2.0 * np.pi * check_real("wheel radius", radius, "m", low=0.0, low_open=True)
    if length >= circ:
        raise ParameterError(f"flat length [m] must be shorter than the wheel circumference {circ:g} m; "
                             f"received {length!r}")

    def r(x):
        s = np.mod(np.asarray(x, dtype=float) - x_first, circ)
        on = (np.asarray(x) >= x_first) & (s <= length)
        return np.where(on, 0.5 * depth * (1.0 - np.cos(2.0 * np.pi * s / length)), 0.0)

    return r


def fra_psd(A_v: float = 0.0339e-4, Omega_c: float = 0.8245, k: float = 0.25):
    """The one-sided vertical track-irregularity PSD of the FRA track classes,
    S(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)) [m^2/(rad/m)],
    Omega [rad/m]. Defaults: the values commonly quoted for FRA class 6,
    A_v = 0.0339 cm^2 rad/m and Omega_c = 0.8245 rad/m, k = 0.25 (check them
    against your source; any A_v, Omega_c may be given)."""
    A_v = check_real("A_v", A_v, "m^2 rad/m", low=0.0, low_open=True)
    Omega_c = check_real("Omega_c", Omega_c, "rad/m", low=0.0, low_open=True)

    def S(Omega):
        Om = np.asarray(Omega, dtype=float)
        return k * A_v * Omega_c**2 / (Om**2 * (Om**2 + Omega_c**2))

    return S


def random_roughness(psd, *, seed: int, wavelengths=(0.1, 30.0), n: int = 2000):
    """r(x) [m] of a random profile with the one-sided PSD ``psd`` [m^2/(rad/m)]
    between the given wavelengths [m]: a sum of n cosines on a logarithmic
    wavenumber grid, amplitudes sqrt(2 S dOmega), phases uniform from ``seed``
    (the same seed gives the same profile)."""
    lo, hi = (check_real("wavelength", w, "m", low=0.0, low_open=True) for w in wavelengths)
    if not lo < hi:
        raise ParameterError(f"wavelengths [m] must be (shortest, longest); received {wavelengths!r}")
    edges = np.geomspace(2.0 * np.pi / hi, 2.0 * np.pi / lo, int(n) + 1)
    Om = np.sqrt(edges[:-1] * edges[1:])
    amp = np.sqrt(2.0 * psd(Om) * np.diff(edges))
    phase = np.random.default_rng(int(seed)).uniform(0.0, 2.0 * np.pi, Om.size)

    def r(x):
        x = np.asarray(x, dtype=float)
        return np.cos(np.multiply.outer(x, Om) + phase) @ amp

    r.variance = float(np.sum(amp**2) / 2.0)  # of the profile: the PSD's integral over the band
    return r


def rolling_wheel_response(section, wheel: Wheel, *, speed: float, x0: float, t_end: float, ramp: float = 0.0,
                           irregularity=None) -> dict:
    """The wheel rolling from x0 [m] (section coordinates) at ``speed`` [m/s]
    over ``section`` (a ``TrackSection``); its static load ramped in over
    ``ramp`` [s] (raised cosine); ``irregularity`` r(x) [m] (default none).
    Returns arrays t, x (contact point), F (contact force [N]), z (wheel [m]),
    w (rail under the contact point [m])."""
    v = check_real("speed", speed, "m/s")
    ramp = check_real("ramp time", ramp, "s", low=0.0)
    h = section.h
    n = int(round(check_real("end time", t_end, "s", low=0.0, low_open=True) / h))
    t = h * np.arange(n + 1)
    x = x0 + v * t
    if x.min() < 0 or x.max() > section.length:
        raise ParameterError(f"the wheel leaves the section: x(t) in [{x.min():g}, {x.max():g}] m, the section "
                             f"is [0, {section.length:g}] m")
    r = np.zeros(n + 1) if irregularity is None else np.asarray(irregularity(x), dtype=float)
    W = np.where(t < ramp, 0.5 * (1.0 - np.cos(np.pi * t / max(ramp, 1e-300))), 1.0) * wheel.W
    beam, l = section.beam, section.length / (section.x.size - 1)
    Phi = 12.0 * beam.EI / (beam.kGA * l * l) if section.model == "timoshenko" else 0.0
    a_w = 4.0 * wheel.m / h**2
    out = {k: np.zeros(n + 1) for k in ("F", "z", "w")}
    zw, vw, aw = 0.0, 0.0, 0.0  # at rest, just touching (the static load ramps in)
    section.reset()
    for k in range(1, n + 1):
        e = min(int(x[k] // l), section.x.size - 2)
        xi = x[k] - e * l
        N = shape_functions(xi, l, Phi)
        dofs = slice(2 * e, 2 * e + 4)
        u0 = section.trial(np.zeros(section.n_dof))  # the rail's step without the contact force
        unit = np.zeros(section.n_dof)
        unit[dofs] = N
        g = section.solve_load(unit)  # its response to a unit contact force
        loc = local_deflection(beam, section.model, xi, l)
        b_w = W[k] + wheel.m * (4.0 / h**2 * zw + 4.0 / h * vw + aw)
        w0 = float(N @ u0[dofs])
        cw = float(N @ g[dofs]) + loc  # rail deflection under the contact per unit force
        delta0 = b_w / a_w - w0 - r[k]  # the compression with F = 0
        F = 0.0
        if delta0 > 0:
            F0 = delta0 / (1.0 / a_w + cw)  # delta(F0) = 0
            F = scipy.optimize.brentq(
                lambda f: f - wheel.k_H * max(delta0 - f * (1.0 / a_w + cw), 0.0) ** 1.5, 0.0, F0,
                xtol=1e-14 * max(F0, 1.0), rtol=1e-14)
        section.commit(u0 + g * F)
        z1 = (b_w - F) / a_w
        v1 = 2.0 / h * (z1 - zw) - vw
        aw = 4.0 / h**2 * (z1 - zw) - 4.0 / h * vw - aw
        zw, vw = z1, v1
        out["F"][k], out["z"][k] = F, zw
        out["w"][k] = float(N @ section.u[dofs]) + loc * F
    return {"t": t, "x": x, **out}
