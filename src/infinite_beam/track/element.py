"""The beam element of the track section, in one place: the shear-locking-free
Timoshenko element with interdependent cubic interpolation (Friedman & Kosmatka
1993; Euler-Bernoulli is the same with Phi = 0 and no rotary inertia), DOFs
[w1, phi1, w2, phi2]: its shear parameter, stiffness, consistent mass and bed
matrices, shape functions, and the local deflection under a load inside it.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from ..beam import Beam

__all__ = ["shear_parameter", "element_matrices", "element_stiffness", "shape_functions", "local_deflection",
           "BeamElement", "exact_bed_element"]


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


class BeamElement:
    """The section's element of length l [m] on the beam's bed, one object for everything that uses
    it: ``K`` (stiffness with the bed, 4 x 4), ``M`` (consistent mass), ``bed_pattern`` (the bed's
    translational pattern: the bed damping c times it), ``shape_functions(xi)`` (consistent loads of
    a point force at xi, and the interpolation of w there) and ``local_deflection(xi)``
    (``load_kernel`` builds a wheel's load on the mesh from them).

    Without a bed (b = 0: a discretely supported rail, a free beam) it is the element of
    ``element_matrices`` (exact for the static beam). On a bed (b > 0) the shape functions are the
    beam's exact static solutions on the bed (``exact_bed_element``; docs/vehicle-track.md, "The
    element on a bed"), so that the point compliance of the static section under a load at any xi
    inside an element is the exact one — with the cubic (Timoshenko: interdependent) interpolation it
    varied by 4.8e-5 across a 5 cm element, which a rolling wheel feels as a force ripple at the
    element-passing frequency v / l."""

    def __init__(self, beam: Beam, l: float, model: str = "timoshenko"):
        self.beam, self.l, self.model = beam, float(l), model
        self.shear_parameter = shear_parameter(beam, self.l, model)
        self.exact_bed = beam.b > 0
        K, self.M, _ = element_matrices(beam, self.l, model)
        self.bed_pattern = element_matrices(beam.with_(b=1.0), self.l, model)[2]
        self.K = K + beam.b * self.bed_pattern
        if self.exact_bed:
            self.K, self._N, self._loc = exact_bed_element(beam, self.l, model)

    def shape_functions(self, xi):
        """[N_w1, N_phi1, N_w2, N_phi2] at xi [m] in [0, l] (``shape_functions``: (4,) + xi's shape)."""
        if not self.exact_bed:
            return shape_functions(xi, self.l, self.shear_parameter)
        return _chebval(xi, self.l, self._N)

    def local_deflection(self, xi):
        """The deflection [m/N] under a unit load at xi [m] with the element's nodes held (0 at the
        nodes; ``local_deflection``; on a bed, the bed included)."""
        if not self.exact_bed:
            return local_deflection(self.beam, self.model, xi, self.l)
        out = _chebval(xi, self.l, self._loc)
        return float(out) if np.ndim(out) == 0 else out


def _chebval(xi, l, coef):
    """A Chebyshev series in r = xi / l on [0, 1] (``np.polynomial.chebyshev``)."""
    return np.polynomial.chebyshev.chebval(2.0 * np.asarray(xi, dtype=float) / l - 1.0, coef)


def _transfer(beam: Beam, l: float, model: str, r=1.0) -> np.ndarray:
    """The static transfer matrix over r l of the beam on its bed, for the scaled state
    [w / l, phi, M l / EI, Q l^2 / EI] (w' = phi + Q / kGA, phi' = M / EI, M' = -Q, Q' = b w):
    entries of order one, so the matrix exponential keeps full precision for short elements."""
    shear = beam.EI / (beam.kGA * l * l) if model == "timoshenko" else 0.0
    A = np.array([[0.0, 1.0, 0.0, shear], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, -1.0],
                  [beam.b * l**4 / beam.EI, 0.0, 0.0, 0.0]])
    return scipy.linalg.expm(A * r)


def _exact_parts(beam: Beam, l: float, model: str) -> tuple:
    """(K, G): the exact static stiffness [w1, phi1, w2, phi2] of a length l on the bed, and the
    map G from the scaled nodal DOFs [w1 / l, phi1, w2 / l, phi2] to the scaled state at x = 0."""
    T = _transfer(beam, l, model)
    T11, T12, T21, T22 = T[:2, :2], T[:2, 2:], T[2:, :2], T[2:, 2:]
    X = np.linalg.solve(T12, np.hstack([-T11, np.eye(2)]))  # [M, Q](0) from the nodal DOFs
    G = np.vstack([np.hstack([np.eye(2), np.zeros((2, 2))]), X])
    end = T21 @ G[:2] + T22 @ X  # [M, Q](l)
    EI = beam.EI
    forces = np.vstack([-X[1] * EI / l**2, -X[0] * EI / l, end[1] * EI / l**2, end[0] * EI / l])
    K = forces * np.array([1.0 / l, 1.0, 1.0 / l, 1.0])[None, :]
    return 0.5 * (K + K.T), G


#: Chebyshev degree of the exact element's shape functions and local deflection (entire functions
#: of xi / l varying on the scale of the bed's wavelength, many elements long: converged to rounding,
#: tested against the direct evaluation)
_DEGREE = 24


def exact_bed_element(beam: Beam, l: float, model: str = "timoshenko") -> tuple:
    """(K, N_coef, loc_coef) of the element of length l [m] whose shape functions are the exact
    static solutions of the beam on its Winkler bed b > 0 (``_transfer``): K the exact static
    stiffness with the bed, and the Chebyshev coefficients in r = xi / l of the shape functions
    (4 columns) and of the local deflection (the element held at its nodes, the bed included: two
    exact sub-elements condensed to the load). (The mass and the bed damping keep the cubic
    patterns of ``element_matrices``, which hold a rigid motion's inertia exactly; the shapes
    differ from them by O(b l^4 / EI).)"""
    K, G = _exact_parts(beam, l, model)
    scale = np.array([1.0 / l, 1.0, 1.0 / l, 1.0])

    def shapes(r):  # (r.size, 4): N_w at r
        return np.array([l * (_transfer(beam, l, model, ri) @ G)[0] * scale for ri in np.atleast_1d(r)])

    def loc(r):
        out = []
        for ri in np.atleast_1d(r):
            Ka, _ = _exact_parts(beam, ri * l, model)
            Kb, _ = _exact_parts(beam, (1.0 - ri) * l, model)
            S = Ka[2:, 2:] + Kb[:2, :2]
            out.append(S[1, 1] / (S[0, 0] * S[1, 1] - S[0, 1] * S[1, 0]))
        return np.array(out)

    nodes = np.polynomial.chebyshev.chebpts1(_DEGREE + 1)
    cheb = np.polynomial.chebyshev.chebfit
    return K, cheb(nodes, shapes(0.5 * (nodes + 1.0)), _DEGREE), cheb(nodes, loc(0.5 * (nodes + 1.0)), _DEGREE)
