"""The beam element of the track section, in one place: the shear-locking-free
Timoshenko element with interdependent cubic interpolation (Friedman & Kosmatka
1993; Euler-Bernoulli is the same with Phi = 0 and no rotary inertia), DOFs
[w1, phi1, w2, phi2]: its shear parameter, stiffness, consistent mass and bed
matrices, shape functions, and the local deflection under a load inside it.
"""
from __future__ import annotations

import numpy as np

from ..beam import Beam

__all__ = ["shear_parameter", "element_matrices", "element_stiffness", "shape_functions", "local_deflection"]


def shear_parameter(beam: Beam, l: float, model: str = "timoshenko") -> float:
    """Phi = 12 EI / (kGA l^2) of an element of length l [m] (0 for Euler-Bernoulli)."""
    return 12.0 * beam.EI / (beam.kGA * l * l) if model == "timoshenko" else 0.0


def element_matrices(beam: Beam, l: float, model: str = "timoshenko") -> tuple:
    """(K, M, K_bed) of one element of length l [m], DOFs [w1, phi1, w2, phi2]:
    Timoshenko, or Euler-Bernoulli (the same with no shear deformation, Phi = 0,
    and no rotary inertia)."""
    rhoA, rhoI = beam.rhoA, beam.rhoI
    P = shear_parameter(beam, l, model)
    if model != "timoshenko":
        rhoI = 0.0
    K = element_stiffness(beam, l, model)
    a = 13 / 35 + 7 * P / 10 + P * P / 3
    b = (11 / 210 + 11 * P / 120 + P * P / 24) * l
    c = 9 / 70 + 3 * P / 10 + P * P / 6
    d = (13 / 420 + 3 * P / 40 + P * P / 24) * l
    e = (1 / 105 + P / 60 + P * P / 120) * l * l
    f = (1 / 140 + P / 60 + P * P / 120) * l * l
    Mt = np.array([[a, b, c, -d], [b, e, d, -f], [c, d, a, -b], [-d, -f, -b, e]]) * l / (1 + P) ** 2
    g = (1 / 10 - P / 2) * l
    p = (2 / 15 + P / 6 + P * P / 3) * l * l
    q = (-1 / 30 - P / 6 + P * P / 6) * l * l
    Mr = np.array([[6 / 5, g, -6 / 5, g], [g, p, -g, q], [-6 / 5, -g, 6 / 5, -g], [g, q, -g, p]]) / ((1 + P) ** 2 * l)
    return K, rhoA * Mt + rhoI * Mr, beam.b * Mt


def element_stiffness(beam: Beam, l, model: str = "timoshenko") -> np.ndarray:
    """The stiffness K of ``element_matrices`` alone: (4, 4), or (4, 4) + l.shape for an
    array of element lengths l [m]."""
    EI = beam.EI
    if np.ndim(l) == 0:  # (floats: a tenth of the time of 0-d arrays in the per-step NumPy path)
        l, one = float(l), 1.0
    else:
        l = np.asarray(l, dtype=float)
        one = np.ones_like(l)
    P = shear_parameter(beam, l, model)
    return EI / ((1.0 + P) * l**3) * np.array([
        [12.0 * one, 6 * l, -12.0 * one, 6 * l],
        [6 * l, (4 + P) * l * l, -6 * l, (2 - P) * l * l],
        [-12.0 * one, -6 * l, 12.0 * one, -6 * l],
        [6 * l, (2 - P) * l * l, -6 * l, (4 + P) * l * l]])


def shape_functions(xi, l, P=0.0):
    """The element's displacement shape functions [N_w1, N_phi1, N_w2, N_phi2]
    at local xi in [0, l]: the interdependent cubic interpolation of the
    Timoshenko element with P = 12 EI / (kGA l^2) (Friedman & Kosmatka), the
    cubic Hermite functions for P = 0 (Euler-Bernoulli)."""
    r = xi / l
    d = 1.0 + P
    return np.array([(2 * r**3 - 3 * r * r - P * r + 1 + P) / d,
                     l * (r**3 - (2 + P / 2) * r * r + (1 + P / 2) * r) / d,
                     (-2 * r**3 + 3 * r * r + P * r) / d,
                     l * (r**3 - (1 - P / 2) * r * r - (P / 2) * r) / d])


def local_deflection(beam, model, xi, l):
    """The deflection [m/N] under a unit load at xi inside an element with its ends
    held (the part the element's shape functions cannot show: for the
    Timoshenko element it is mostly shear, P l / (4 kGA) at mid-element, 1.7e-3
    of the rail's deflection with 5 cm elements, measured): the two exact
    sub-elements of length xi and l - xi, condensed to the load point. A float for
    a float xi, an array for an array of positions (0 at the nodes)."""
    if np.ndim(xi) == 0:
        xi = float(xi)
        inside = 1e-12 * l < xi < l * (1 - 1e-12)
        xs = xi if inside else 0.5 * l
    else:
        xi = np.asarray(xi, dtype=float)
        inside = (xi > 1e-12 * l) & (xi < l * (1 - 1e-12))
        xs = np.where(inside, xi, 0.5 * l)
    S = element_stiffness(beam, xs, model)[2:, 2:] + element_stiffness(beam, l - xs, model)[:2, :2]
    out = np.where(inside, S[1, 1] / (S[0, 0] * S[1, 1] - S[0, 1] * S[1, 0]), 0.0)  # (S^-1)[0, 0]
    return float(out) if out.ndim == 0 else out
