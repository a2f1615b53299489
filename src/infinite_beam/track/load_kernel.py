"""How a wheel's force enters a track section's mesh, and how the rail under the wheel is read
(docs/vehicle-track.md, "The moving contact on the mesh").

A point force at x moving over a mesh of beam elements is felt by the mesh as a vector of nodal
loads that changes with x in steps of one element: with the element's shape functions the loads
are exact statically, but for the shear-flexible Timoshenko rail they are nearly the hat functions
of a shear beam, kinked at every node, and a wheel rolling over a smooth rail on a continuous bed
then feels the mesh (a contact-force ripple at the element-passing frequency v / l: 7.5 N RMS at
10 m/s, 31 N at 30 m/s for a 600 kg wheel under 100 kN on 5 cm elements, measured).

``LoadKernel`` spreads the force over the mesh with a smooth kernel of width sigma,

    chi(z) = g(z) (3/2 - z^2 / (2 sigma^2)),  g the normal density of standard deviation sigma

(unit force, zero second moment: its transform 1 - chi_hat(k) = O(k^4)), as consistent nodal
loads (Gauss-Legendre, 10 points per element), and reads the rail's displacement under the wheel
with the same kernel (so the contact compliance stays symmetric). The loads then vary smoothly with
x: what the mesh sees of the element-passing harmonics is chi_hat(2 pi / l) = 5.5e-8 of a point
force for sigma = l. The part of the point compliance that a smooth load does not reach (the short
waves k >~ 1 / sigma, mostly the shear deflection right under the force) is one constant,
``local_compliance``: the exact static point compliance of the uniform rail on its bed minus the
kernel's static compliance of the same mesh (``kernel_local_compliance``); independent of where the
wheel is, so nothing ripples. Statically the contact compliance is the exact one; dynamically the
constant leaves the inertia of the short waves out (measured: the contact force under a small
roughness within 0.6 % of the exact receptance model in every octave band to 2 kHz).

``width = 0`` is the point force of the element's shape functions with the element's local
deflection (position-dependent), the contact of earlier versions.
"""
from __future__ import annotations

import functools

import numpy as np

from ..checks import check_real
from ..exceptions import ParameterError
from .element import BeamElement

__all__ = ["LoadKernel", "KERNEL_RADIUS", "kernel_local_compliance"]

#: the kernel is cut at |z| = KERNEL_RADIUS sigma (|chi| < 3e-10 chi(0) beyond)
KERNEL_RADIUS = 7.0
#: the Chebyshev degree of the load vector in the position within an element (tested: equal to the
#: quadrature to 1e-10 of its largest entry, measured 3.5e-11: the cut at KERNEL_RADIUS)
_TABLE_DEGREE = 24
_GAUSS = np.polynomial.legendre.leggauss(10)


def _chi(z, sigma):
    q = (z / sigma) ** 2
    return np.exp(-0.5 * q) * (1.5 - 0.5 * q) / (sigma * np.sqrt(2.0 * np.pi))


class LoadKernel:
    """The load vector of a unit force at x [m] on a mesh of ``n_el`` elements ``element`` from
    x = 0 (module docstring): ``at(x)`` and ``at_many(x)`` give (first DOF, f over ``window``
    consecutive DOFs, local compliance [m/N]); a force F there loads the DOFs first .. first +
    window - 1 with f F, and the rail under it is f . u + local compliance F."""

    def __init__(self, element: BeamElement, n_el: int, width: float, local_compliance: float = 0.0):
        self.element, self.n_el = element, int(n_el)
        self.width = check_real("contact kernel width", width, "m", low=0.0)
        l = element.l
        if self.width == 0.0:
            self.n_window = 1
        else:
            self.n_window = min(int(np.ceil(2.0 * KERNEL_RADIUS * self.width / l)) + 1, self.n_el)
        self.window = 2 * self.n_window + 2
        self.local_compliance = float(local_compliance)
        g, wg = _GAUSS
        self._xi = 0.5 * l * (g + 1.0)  # Gauss points in an element
        self._Nw = element.shape_functions(self._xi).T * (0.5 * l * wg)[:, None]  # (10, 4)
        self._z0 = np.arange(self.n_window)[:, None] * l + self._xi  # the Gauss points from the window's start
        if self.width > 0.0:  # the load vector as a function of the position in its element (uniform mesh)
            u = 0.5 * (np.polynomial.chebyshev.chebpts1(_TABLE_DEGREE + 1) + 1.0)
            f = np.array([self._direct(KERNEL_RADIUS * self.width + ui * l, 0) for ui in u])
            self._table = np.polynomial.chebyshev.chebfit(2.0 * u - 1.0, f, _TABLE_DEGREE)

    def at(self, x: float) -> tuple:
        """(first DOF, f (window,), local compliance [m/N]) of a unit force at x [m] (``at_many``'s
        values; a scalar path, since the NumPy step loop asks for one position at a time)."""
        x = float(x)
        if self.width == 0.0:
            first, f, c = self.at_many(np.array([x]))
            return int(first[0]), f[0], float(c[0])
        q = (x - KERNEL_RADIUS * self.width) / self.element.l
        e0 = int(np.floor(q))
        if not 0 <= e0 <= self.n_el - self.n_window:
            e0 = min(max(e0, 0), self.n_el - self.n_window)
            return 2 * e0, self._direct(x, e0), self.local_compliance
        t = 2.0 * (q - e0) - 1.0
        V = np.empty(_TABLE_DEGREE + 1)  # the Chebyshev polynomials at t (chebvander's recurrence)
        V[0], V[1] = 1.0, t
        for k in range(2, _TABLE_DEGREE + 1):
            V[k] = 2.0 * t * V[k - 1] - V[k - 2]
        return 2 * e0, V @ self._table, self.local_compliance

    def at_many(self, x) -> tuple:
        """``at`` for an array of positions x [m]: (first (x.shape), f (x.shape + (window,)),
        local compliance (x.shape)). Away from the section's ends f is the Chebyshev series in the
        position within its element (``_TABLE_DEGREE``; equal to the quadrature to 3.5e-11), near
        them the quadrature with the cut kernel rescaled to the unit force."""
        x = np.asarray(x, dtype=float)
        el, l = self.element, self.element.l
        if self.width == 0.0:
            e = np.minimum(np.floor_divide(x, l).astype(np.int64), self.n_el - 1)
            xi = x - e * l
            f = np.moveaxis(np.asarray(el.shape_functions(xi), dtype=float), 0, -1)
            return 2 * e, np.ascontiguousarray(f), np.asarray(el.local_deflection(xi), dtype=float).reshape(x.shape)
        q = (x - KERNEL_RADIUS * self.width) / l
        e0 = np.floor(q).astype(np.int64)
        V = np.polynomial.chebyshev.chebvander(2.0 * (q - e0) - 1.0, _TABLE_DEGREE)
        f = (V.reshape(-1, _TABLE_DEGREE + 1) @ self._table).reshape(x.shape + (self.window,))  # (one BLAS call)
        edge = (e0 < 0) | (e0 > self.n_el - self.n_window)
        if np.any(edge):
            e0 = np.clip(e0, 0, self.n_el - self.n_window)
            f = np.array(f)
            f[edge] = self._direct(x[edge], e0[edge])  # (all of them in one evaluation)
        return 2 * e0, np.ascontiguousarray(f), np.full(x.shape, self.local_compliance)

    def export(self) -> dict:
        """The kernel as numbers, for a compiled reader (the native track FMU, fmu/native/track.c): the
        mesh (n_el, element length l [m]), the window (n_window elements, ``window`` DOFs), width [m],
        radius (KERNEL_RADIUS), local compliance [m/N], the Chebyshev ``table`` ((degree + 1) x window)
        and, for the quadrature near the section's ends, the Gauss points ``xi`` [m] in an element and
        ``Nw`` (10 x 4) the shape functions there times the weights."""
        if self.width == 0.0:
            raise ParameterError("contact width [m]: a compiled reader takes a smooth kernel (width > 0); "
                                 "received 0 (the point force of the shape functions)")
        return {"n_el": self.n_el, "n_window": self.n_window, "window": self.window, "degree": _TABLE_DEGREE,
                "l": float(self.element.l), "width": self.width, "radius": KERNEL_RADIUS,
                "local_compliance": self.local_compliance, "table": self._table.copy(), "Nw": self._Nw.copy(),
                "xi": self._xi.copy()}

    def _direct(self, x, e0):
        """The load vector of a unit force at x [m] on the window from element e0: the kernel's
        consistent loads by Gauss-Legendre, rescaled to the unit force (the kernel cut at the
        section's ends, or at KERNEL_RADIUS sigma). x and e0 of one shape (scalars: one position),
        f of that shape + (window,)."""
        s, l, nw = self.width, self.element.l, self.n_window
        d = np.asarray(e0 * l - x, dtype=float)
        z = d[..., None, None] + self._z0  # (..., nw, 10)
        chi = np.where(np.abs(z) <= KERNEL_RADIUS * s, _chi(z, s), 0.0)
        parts = chi @ self._Nw  # (..., nw, 4)
        f = np.zeros(d.shape + (self.window,))
        f[..., :2 * nw] = parts[..., :2].reshape(d.shape + (2 * nw,))
        f[..., 2:] += parts[..., 2:].reshape(d.shape + (2 * nw,))
        return f / f[..., 0::2].sum(axis=-1, keepdims=True)


@functools.lru_cache(maxsize=32)
def kernel_local_compliance(beam, model: str, element_size: float, width: float) -> float:
    """The point compliance [m/N] a kernel of ``width`` [m] leaves out on elements of
    ``element_size`` [m] (module docstring): exact static point compliance of the rail on a bed
    minus the kernel's static compliance (load and reading) at a node of a long clamped mesh of
    the same elements, 25 decay lengths each side. The bed: the beam's own if it has one, else
    4 EI / (1 m)^4 (a rail on sleepers: the constant belongs to the short waves, which do not
    feel the bed — the beam's bed changes it by about b sigma^4 / EI, 4e-5 of itself)."""
    from ..stiffness import stiffness_laplace
    from .section import TrackSection  # (the section builds its kernel with this function)

    ref = beam.with_(c=0.0) if beam.b > 0 else beam.with_(b=4.0 * beam.EI, c=0.0)
    exact = 1.0 / float(np.real(stiffness_laplace(ref, 0.0, model=model)))
    beta = (ref.b / (4.0 * ref.EI)) ** 0.25
    half = element_size * np.ceil((25.0 / beta + KERNEL_RADIUS * width) / element_size)
    sec = TrackSection(ref, length=2.0 * half, element_size=element_size, h=1.0, ends="clamped", model=model,
                       contact_width=0.0)
    import scipy.sparse.linalg

    K = scipy.sparse.csc_matrix(sec.K)[sec._free][:, sec._free]
    kern = LoadKernel(sec.element, sec.x.size - 1, width)
    first, f, _ = kern.at(half)
    load = np.zeros(sec.n_dof)
    load[first:first + f.size] = f
    u = np.zeros(sec.n_dof)
    u[sec._free] = scipy.sparse.linalg.spsolve(K, load[sec._free])
    return exact - float(f @ u[first:first + f.size])
