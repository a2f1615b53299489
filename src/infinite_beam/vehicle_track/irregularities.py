"""Rail and wheel irregularities r(x) [m] (positive: the running surface lies
lower, e.g. in a dip): a cosine dip, a dipped joint of given angle, a wheel
flat, and random roughness from a PSD (the FRA spectrum). The contact
compression of a wheel is delta = z - w_rail(x_c) - r(x_c) (``solver``;
docs/moving-load.md, "A rolling wheel", and docs/vehicle-track.md).
"""
from __future__ import annotations

import numpy as np

from ..checks import check_real
from ..exceptions import ParameterError

__all__ = ["dipped_joint", "dipped_joint_angle", "wheel_flat", "fra_psd", "random_roughness"]


def dipped_joint(x_joint: float, depth: float, length: float):
    """r(x) of a cosine dip [m] of ``depth`` [m] over ``length`` [m] starting at x_joint [m]."""
    depth = check_real("dip depth", depth, "m")
    length = check_real("dip length", length, "m", low=0.0, low_open=True)

    def r(x):
        x = np.asarray(x, dtype=float)
        inside = (x >= x_joint) & (x <= x_joint + length)
        return np.where(inside, 0.5 * depth * (1.0 - np.cos(2.0 * np.pi * (x - x_joint) / length)), 0.0)

    return r


def dipped_joint_angle(x_joint: float, angle: float, ramp_length: float = 1.0):
    """r(x) of a dipped joint of total angle 2 alpha = ``angle`` [rad] at x_joint [m]:
    the rail slopes down at alpha over ``ramp_length`` [m] (default 1 m) to the
    joint and up again after it, r = alpha max(ramp_length - |x - x_joint|, 0)
    (the geometry of Jenkins' P1/P2 formulae: a kink of 2 alpha at the joint)."""
    alpha = 0.5 * check_real("joint angle 2 alpha", angle, "rad", low=0.0)
    ell = check_real("joint ramp length", ramp_length, "m", low=0.0, low_open=True)

    def r(x):
        return alpha * np.maximum(ell - np.abs(np.asarray(x, dtype=float) - x_joint), 0.0)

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
