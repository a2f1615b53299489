"""The exact yardstick of a wheel rolling over a small irregularity on a uniform rail: the linear
moving-irregularity model (docs/vehicle-track.md, "The moving contact on the mesh").

The rail: the infinite beam on its Kelvin bed b + c s (Timoshenko or Euler-Bernoulli). A force
F e^{i omega t} at the point x = v t moving with the wheel gives the rail under it
w = alpha_v(omega) F e^{i omega t}, with the exact moving-point receptance

    alpha_v(omega) = (1 / 2 pi) int dk / D(k, omega - v k)
                   = (1 / 2 pi) int_0^inf [1 / D(k, omega - v k) + 1 / D(k, omega + v k)] dk,

D(k, Omega) the beam's dynamic stiffness for the wave e^{i (k x + Omega t)} (Timoshenko:
kGA k^2 e / (e + kGA) + b + i c Omega - rhoA Omega^2, e = EI k^2 - rhoI Omega^2; Euler-Bernoulli:
EI k^4 + b + i c Omega - rhoA Omega^2). At omega = 0 it is the steady moving-load deflection, at
v = 0 the point receptance 1 / K(i omega) of ``stiffness``.

The wheel (a mass m under its static load W on the Hertz spring, ``vehicles.Wheel``) linearised
about W: contact stiffness k_c = 3/2 k_H^(2/3) W^(1/3); with r the irregularity under the wheel
(positive where the running surface lies lower), the contact-force change is

    dF(omega) = -R(omega) / (1 / k_c - 1 / (m omega^2) + alpha_v(omega)).
"""
from __future__ import annotations

import numpy as np

from ..checks import check_model, check_real
from ..exceptions import ParameterError

__all__ = ["moving_receptance", "linear_contact_force"]

#: composite Gauss-Legendre nodes per wavenumber interval (200 intervals, geometric from 1e-3 to
#: 1e4 times the static wavenumber scale; checked against adaptive quadrature to 1e-10 at v = 0,
#: 4e-8 at 30 m/s, tests/test_moving_contact.py)
_NODES = 64


def _D(beam, model, k, Om):
    if model == "euler-bernoulli":
        return beam.EI * k**4 + beam.b + 1j * beam.c * Om - beam.rhoA * Om**2
    e = beam.EI * k * k - beam.rhoI * Om**2
    return beam.kGA * k * k * e / (e + beam.kGA) + beam.b + 1j * beam.c * Om - beam.rhoA * Om**2


def moving_receptance(beam, omega, *, speed: float, model: str = "timoshenko") -> np.ndarray:
    """alpha_v(omega) [m/N] (module docstring) for the angular frequencies omega [rad/s] >= 0 of a
    force at a point moving at ``speed`` [m/s] on the infinite beam on its bed (b > 0)."""
    model = check_model(model)
    v = check_real("speed", speed, "m/s", low=0.0)
    if beam.b <= 0 or beam.c <= 0:
        raise ParameterError(f"the moving receptance needs a damped bed: b [N/m^2] and c [N s/m^2] must be > 0 "
                             f"(the waves' poles lie on the wavenumber axis without damping); received "
                             f"b = {beam.b!r}, c = {beam.c!r}")
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if np.any(~np.isfinite(omega)) or np.any(omega < 0):
        raise ParameterError("angular frequency omega [rad/s] must be finite and >= 0")
    beta = (beam.b / (4.0 * beam.EI)) ** 0.25
    edges = np.concatenate([[0.0], np.geomspace(1e-3 * beta, 1e4 * beta, 200)])
    g, wg = np.polynomial.legendre.leggauss(_NODES)
    a, b = edges[:-1], edges[1:]
    k = (0.5 * (b - a)[:, None] * (g + 1.0) + a[:, None]).ravel()
    wk = (0.5 * (b - a)[:, None] * wg).ravel()
    out = np.empty(omega.size, dtype=complex)
    for i in range(0, omega.size, 64):  # blocks of frequencies (memory)
        om = omega[i:i + 64, None]
        f = 1.0 / _D(beam, model, k, om - v * k) + 1.0 / _D(beam, model, k, om + v * k)
        out[i:i + 64] = f @ wk
    K = edges[-1]  # the tail beyond K: 1 / D ~ 1 / (kGA k^2) (Timoshenko), 1 / (EI k^4)
    tail = 2.0 / (beam.kGA * K) if model == "timoshenko" else 2.0 / (3.0 * beam.EI * K**3)
    return (out + tail) / (2.0 * np.pi)


def linear_contact_force(beam, wheel, r, *, h: float, speed: float, f_max: float, model: str = "timoshenko",
                         pad: float = 1.0) -> np.ndarray:
    """dF [N] at the samples of r [m] (the irregularity under the wheel every h [s], from rest:
    r = 0 before the first sample) by the linear model of the module docstring up to the frequency
    f_max [Hz] (the response band-limited there: choose it above the band compared and below the
    rail's second cut-on, near sqrt(kGA / rhoI) / 2 pi, 7.4 kHz for a 60E1 rail, where the receptance
    has a sharp peak), through the FFT with ``pad`` [s] of zeros after the record (longer than the
    system's memory, so the circular convolution is the causal one)."""
    h = check_real("time step h", h, "s", low=0.0, low_open=True)
    f_max = check_real("f_max", f_max, "Hz", low=0.0, low_open=True)
    r = np.asarray(r, dtype=float)
    n = r.size
    n_pad = n + int(np.ceil(check_real("pad", pad, "s", low=0.0) / h))
    om = 2.0 * np.pi * np.fft.rfftfreq(n_pad, h)
    H = np.zeros(om.size, dtype=complex)
    pos = (om > 0) & (om <= 2.0 * np.pi * f_max)
    k_c = 1.5 * wheel.k_H ** (2.0 / 3.0) * wheel.W ** (1.0 / 3.0)
    H[pos] = -1.0 / (1.0 / k_c - 1.0 / (wheel.m * om[pos] ** 2) + _receptance_on(beam, om[pos], speed, model))
    return np.fft.irfft(H * np.fft.rfft(r, n_pad), n_pad)[:n]


def _receptance_on(beam, om, speed, model, rtol=1e-7):
    """``moving_receptance`` at many frequencies om > 0: a cubic spline of its real and imaginary
    parts in log omega on a grid refined until the spline meets the direct values to ``rtol`` at
    the midpoints of every interval near a point added (the start: a spacing of a twentieth of the bed's damping
    ratio c / (2 sqrt(b rhoA)), at most 2.5 %; the rail's second cut-on, near sqrt(kGA / rhoI),
    takes a few refinements)."""
    import scipy.interpolate

    zeta = beam.c / (2.0 * np.sqrt(beam.b * beam.rhoA))
    lo, hi = np.log(om.min()), np.log(om.max())
    n = int(np.ceil((hi - lo) / min(0.025, zeta / 20.0))) + 2
    if n >= om.size:
        return moving_receptance(beam, om, speed=speed, model=model)
    x = np.linspace(lo, hi, n)
    a = moving_receptance(beam, np.exp(x), speed=speed, model=model)
    check = np.ones(n - 1, dtype=bool)  # the intervals whose midpoint is to be checked
    for _ in range(16):
        fit = [scipy.interpolate.CubicSpline(x, part(a)) for part in (np.real, np.imag)]
        mid = 0.5 * (x[:-1] + x[1:])[check]
        am = moving_receptance(beam, np.exp(mid), speed=speed, model=model)
        bad = np.abs(fit[0](mid) + 1j * fit[1](mid) - am) > rtol * np.abs(am)
        if not bad.any():
            break
        new = mid[bad]
        x, a = np.concatenate([x, new]), np.concatenate([a, am[bad]])
        order = np.argsort(x)
        x, a = x[order], a[order]
        near = np.zeros(x.size - 1, dtype=bool)  # the intervals next to a new point
        idx = np.searchsorted(x, new)
        for d in (-2, -1, 0, 1):
            near[np.clip(idx + d, 0, near.size - 1)] = True
        check = near
    re, im = (scipy.interpolate.CubicSpline(x, part(a)) for part in (np.real, np.imag))
    return re(np.log(om)) + 1j * im(np.log(om))
