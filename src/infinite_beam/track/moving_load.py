"""A constant load moving along the rail: the closed-form steady state on the
infinite beam, and the same load on a finite section with absorbing ends
(docs/moving-load.md).

Steady state: in the moving frame xi = x - v t a constant load P gives
w(xi) = (1/2 pi) int e^{i k xi} P / D(k) dk, with, for the Kelvin bed b + c s,

* Euler-Bernoulli (Fryba): D = EI k^4 - rhoA v^2 k^2 - i c v k + b;
* Timoshenko: D = kGA k^2 e / (e + kGA) + b - i c v k - rhoA v^2 k^2,
  e = (EI - rhoI v^2) k^2.

Under the load (xi = 0) this is (P/pi) int_0^inf Re(1/D(k)) dk, integrated
here by adaptive quadrature (independent of the finite elements). The
critical speed of the Euler-Bernoulli beam is v_cr = (4 b EI / rhoA^2)^(1/4).
"""
from __future__ import annotations

import numpy as np

from ..beam import Beam
from ..checks import check_model, check_real
from ..exceptions import ParameterError

__all__ = ["critical_speed", "steady_deflection", "moving_load_response"]


def critical_speed(beam: Beam) -> float:
    """v_cr = (4 b EI / rhoA^2)^(1/4) [m/s] of the Euler-Bernoulli beam on its bed (b > 0)."""
    if beam.b <= 0:
        raise ParameterError("the critical speed needs a bed: Winkler stiffness b [N/m^2] must be > 0")
    return (4.0 * beam.b * beam.EI / beam.rhoA**2) ** 0.25


def _D(beam, model, v, k):
    if model == "euler-bernoulli":
        return beam.EI * k**4 - beam.rhoA * v * v * k * k - 1j * beam.c * v * k + beam.b
    e = (beam.EI - beam.rhoI * v * v) * k * k
    return beam.kGA * k * k * e / (e + beam.kGA) + beam.b - 1j * beam.c * v * k - beam.rhoA * v * v * k * k


def steady_deflection(beam: Beam, *, load: float, speed: float, model: str = "timoshenko", xi: float = 0.0) -> float:
    """w [m] at xi = x - v t [m] (default 0: under the load) of a constant load P [N]
    moving at v [m/s] on the infinite beam, steady state:
    (P/pi) int_0^inf [cos(k xi) Re(1/D) - sin(k xi) Im(1/D)] dk."""
    model = check_model(model)
    P = check_real("load P", load, "N")
    v = check_real("speed v", speed, "m/s", low=0.0)
    xi = check_real("moving coordinate xi", xi, "m")
    if beam.b <= 0:
        raise ParameterError("a steady state under a moving load needs a bed: b [N/m^2] must be > 0")
    import scipy.integrate  # (1 s to import: only where a steady state is asked for)

    beta = (beam.b / (4.0 * beam.EI)) ** 0.25  # the static wavenumber scale
    edges = beta * np.array([0.0, 0.5, 1.0, 2.0, 4.0, 10.0, 100.0])
    re = (lambda k: (1.0 / _D(beam, model, v, k)).real)
    im = (lambda k: (1.0 / _D(beam, model, v, k)).imag)
    scale = sum(scipy.integrate.quad(re, a, b, limit=400, epsabs=0.0, epsrel=1e-12)[0]
                for a, b in zip(edges[:-1], edges[1:]))
    scale += scipy.integrate.quad(re, edges[-1], np.inf, limit=400, epsabs=0.0, epsrel=1e-12)[0]
    if abs(xi) * beta < 1e-6:  # under the load (w varies by O(|xi|) there, below 1e-6 of w)
        return P * scale / np.pi
    # finite pieces with Fourier weights to k2 = max(100 beta, 2 pi / |xi|), then Fourier integrals (QAWF)
    k2 = max(edges[-1], 2.0 * np.pi / abs(xi))
    edges = np.append(edges, k2) if k2 > edges[-1] else edges
    tol = dict(limit=400, epsabs=1e-13 * abs(scale))
    total = 0.0
    for f, weight, sign in ((re, "cos", 1.0), (im, "sin", -1.0)):
        part = sum(scipy.integrate.quad(f, a, b, weight=weight, wvar=xi, epsrel=1e-12, **tol)[0]
                   for a, b in zip(edges[:-1], edges[1:]))
        total += sign * (part + scipy.integrate.quad(f, edges[-1], np.inf, weight=weight, wvar=xi, **tol)[0])
    return P * total / np.pi


def moving_load_response(section, *, load: float, speed: float, x0: float, ramp: float = 0.0,
                         t_end: float) -> tuple:
    """A constant load P [N] moving at v [m/s] from x0 [m] (section coordinates,
    0 <= x <= L) over ``section`` (a ``TrackSection``), switched on by a
    raised-cosine ramp over ``ramp`` [s]; the load enters the mesh, and w under it
    is read, by the section's ``contact`` kernel plus its local compliance (exact statically;
    ``load_kernel``). Returns (t, x, w): w [m] the rail displacement under the
    load at t [s] and x [m]."""
    P = check_real("load P", load, "N")
    v = check_real("speed v", speed, "m/s")
    ramp = check_real("ramp time", ramp, "s", low=0.0)
    n = int(round(check_real("end time", t_end, "s", low=0.0, low_open=True) / section.h))
    t = section.h * np.arange(n + 1)
    x = x0 + v * t
    if x.min() < 0 or x.max() > section.length:
        raise ParameterError(f"the load leaves the section: x(t) in [{x.min():g}, {x.max():g}] m, the section "
                             f"is [0, {section.length:g}] m; shorten t_end [s] or lengthen the section")
    amp = np.where(t < ramp, 0.5 * (1.0 - np.cos(np.pi * t / max(ramp, 1e-300))), 1.0) * P
    w = np.zeros(n + 1)
    section.reset()
    f = np.zeros(section.n_dof)
    firsts, Ns, locals_ = section.contact.at_many(x)
    for k in range(1, n + 1):
        first, N = firsts[k], Ns[k]
        f[:] = 0.0
        f[first:first + N.size] = amp[k] * N
        u = section.step(f)
        w[k] = float(N @ u[first:first + N.size]) + amp[k] * locals_[k]
    return t, x, w
