"""The exact yardstick of the semi-infinite beam end: [w, phi](t) under an end
force F(t) and moment M(t) (docs/theory.md, "The semi-infinite beam end"),

    [w, phi](t) = L^{-1} [ (S(s) + K_s)^{-1} [F^(s), M^(s)] ],

with the exact end stiffness S and optional end springs K_s = diag(k, k_phi).
The exponential-window inverse FFT of ``yardstick`` is used, with a
reference term R(s) of closed-form time response subtracted first:

* Timoshenko: R = (s D + E0)^{-1}, D the end dashpots and E0 the constant
  high-frequency limit of S - s D plus the springs (shifted to be positive
  definite); R is a 2 x 2 first-order system, diagonalised into scalar
  first-order kernels. The remainder decays like omega^-3.
* Euler-Bernoulli: R = S_inf(s + a)^{-1}, the inverse of the fractional
  asymptote, tempered with a = omega~1 for b > 0 (so its response stays
  bounded) and exact (a = 0, R = S^{-1} when there are no springs) for b = 0;
  its entries are c (s + a)^-beta with beta = 3/2, 1, 1/2
  (incomplete gamma functions).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.special import gamma, gammainc

from ..beam import Beam
from ..checks import check_model, check_real
from ..end_stiffness import check_side, end_asymptote, end_stiffness_laplace
from ..exceptions import ParameterError
from .loads import Load, first_order_kernels
from .yardstick import _fft_length

__all__ = ["EndResponse", "end_response"]


@dataclass(frozen=True)
class EndResponse:
    """End displacement w [m] and rotation phi [rad] at t_n = n dt [s]."""

    t: np.ndarray
    w: np.ndarray
    phi: np.ndarray
    info: dict = field(default_factory=dict)


def _power_kernels(beta: float, a: float):
    """Step and ramp responses of (s + a)^-beta (a = 0: t^beta / Gamma(beta + 1))."""
    if a == 0:
        return ((lambda tau: np.asarray(tau, dtype=float) ** beta / gamma(beta + 1.0)),
                (lambda tau: np.asarray(tau, dtype=float) ** (beta + 1.0) / gamma(beta + 2.0)))

    def step(tau):
        return a**-beta * gammainc(beta, a * np.asarray(tau, dtype=float))

    def ramp(tau):
        tau = np.asarray(tau, dtype=float)
        return a**-beta * (tau * gammainc(beta, a * tau) - beta / a * gammainc(beta + 1.0, a * tau))

    return step, ramp


def _timoshenko_reference(beam, side, Ks):
    """R(s) = (s D + E0)^{-1} as modes: R = sum_i v_i u_i^T / (s + lam_i)."""
    asym = end_asymptote(beam, model="timoshenko", side=side)
    D, E0 = asym["D"], asym["E"] + Ks
    lo = np.min(np.linalg.eigvalsh(E0))
    if lo <= 0:
        E0 = E0 + (abs(lo) + 1e-3 * np.max(np.abs(E0))) * np.eye(2)
    lam, V = np.linalg.eig(np.linalg.solve(D, E0))  # real, positive (similar to a PD matrix)
    U = np.linalg.inv(V) @ np.linalg.inv(D)
    modes = [(np.outer(V[:, i], U[i]).real, float(lam[i].real)) for i in range(2)]

    def laplace(s):
        return sum(P[None] / (s[:, None, None] + la) for P, la in modes)

    terms = [(P, first_order_kernels(1.0, la)) for P, la in modes]
    return laplace, terms


def _euler_bernoulli_reference(beam, side, Ks, supports=None):
    """R(s) = S_inf(s + a)^{-1} entrywise: coef (s + a)^-beta; a = omega~1 of the bed (of the supports'
    equivalent bed for the periodic end), so that R is bounded where S(0) is."""
    asym = end_asymptote(beam, model="euler-bernoulli", side=side)
    c = asym["c"]
    C = beam.rhoA / beam.EI
    if supports is not None:
        b, cb = supports.equivalent_bed()
        beam = beam.with_(b=b, c=cb)
    a = beam.omega1 if beam.b > 0 or np.any(Ks > 0) else 0.0
    if a == 0 and np.any(Ks > 0):
        a = 1.0  # a bounded reference; any a > 0 keeps the remainder regular
    det = beam.EI**2 * C  # det S_inf = EI^2 C s^2
    entries = {(0, 0): (c[1, 1] / det, 1.5), (0, 1): (-c[0, 1] / det, 1.0), (1, 1): (c[0, 0] / det, 0.5)}

    def laplace(s):
        out = np.zeros(s.shape + (2, 2), dtype=complex)
        for (i, j), (co, beta) in entries.items():
            out[..., i, j] = out[..., j, i] = co * (s + a) ** -beta
        return out

    terms = []
    for (i, j), (co, beta) in entries.items():
        P = np.zeros((2, 2))
        P[i, j] = P[j, i] = co
        terms.append((P, _power_kernels(beta, a)))
    return laplace, terms


def _end_stiffness(beam, s, model, side, supports, cut_offset):
    """The exact S(s): the uniform end, or the periodic end of ``supports``."""
    if supports is None:
        return end_stiffness_laplace(beam, s, model=model, side=side)
    from ..track.periodic import periodic_end_stiffness_laplace

    return periodic_end_stiffness_laplace(beam, supports, s, model=model, side=side, offset=cut_offset)


def end_response(beam: Beam, *, force: Load | None = None, moment: Load | None = None,
                 model: str = "timoshenko", side: str = "right", springs=(0.0, 0.0), t_end: float,
                 dt: float, period_factor: float = 4.0, sigma_T: float = 30.0, oversample: int | None = None,
                 supports=None, cut_offset: float | None = None) -> EndResponse:
    """Exact [w, phi](t) of the semi-infinite beam end under ``force`` [N] and
    ``moment`` [N m] (``Load`` objects; either may be None), with end springs
    ``springs`` = (k [N/m], k_phi [N m/rad]) >= 0, at t_n = n dt <= t_end [s].

    ``supports`` (a ``track.DiscreteSupports``): the end of the discretely
    supported rail instead (the periodic end, ``track.periodic``), cut
    ``cut_offset`` [m] before its first support (default mid-span); ``beam`` is
    the rail (its bed b, c are not used), of either model. The reference term
    is that of the rail's own end (the supports act at cut_offset and beyond),
    so the remainder decays as for the uniform end (Euler-Bernoulli: tempered
    with omega~1 of the supports' equivalent bed).

    ``oversample``: the internal grid is ``oversample`` times finer than dt
    (default: fine enough that its Nyquist frequency is at least 40 omega~2
    for the Timoshenko beam; 1 for Euler-Bernoulli, whose reference leaves a
    remainder that is zero for b = 0 without springs; 4 for the Euler-Bernoulli
    periodic end, whose supports fade slowly with frequency, 6e-4 of S at 1e8
    rad/s: measured, the default track, 1 ms pulse, dt = 2e-5 s, 1 -> 4 moves
    phi by 3.1e-5, 4 -> 16 by 2e-8)."""
    model, side = check_model(model), check_side(side)
    if supports is not None:
        beam = beam.with_(b=0.0, c=0.0)
    t_end = check_real("end time t_end", t_end, "s", low=0.0, low_open=True)
    dt = check_real("time step dt", dt, "s", low=0.0, low_open=True)
    k = check_real("end spring k", springs[0], "N/m", low=0.0)
    k_phi = check_real("end spring k_phi", springs[1], "N m/rad", low=0.0)
    if force is None and moment is None:
        raise ParameterError("end_response needs a force or a moment load")
    none = np.zeros(0)
    zero = Load(step_times=none, steps=none, ramp_times=none, ramps=none)
    force, moment = force or zero, moment or zero
    Ks = np.diag([k, k_phi])
    if oversample is None:
        if model == "timoshenko":
            oversample = max(1, int(np.ceil(dt * 40.0 * beam.omega2 / np.pi)))
        else:
            oversample = 1 if supports is None else 4
    n_out = int(round(t_end / dt)) + 1
    dt_f = dt / oversample
    grids = {L.grid for L in (force, moment) if L.grid is not None}
    if len(grids) > 1:
        raise ParameterError(f"sampled force and moment loads must share one sample spacing; received {grids}")
    n_fft = _fft_length(force if force.grid is not None else moment, period_factor, n_out, oversample, dt_f)
    T = n_fft * dt_f
    sigma = sigma_T / T
    s = sigma + 2j * np.pi * np.arange(n_fft // 2 + 1) / T
    ref_laplace, terms = (_timoshenko_reference(beam, side, Ks) if model == "timoshenko" else
                          _euler_bernoulli_reference(beam, side, Ks, supports))
    U = np.stack([force.laplace(s, period=T), moment.laplace(s, period=T)], axis=-1)
    S = _end_stiffness(beam, s, model, side, supports, cut_offset) + Ks
    W = np.linalg.solve(S, U[..., None])[..., 0] - (ref_laplace(s) @ U[..., None])[..., 0]
    g = np.fft.irfft(W, n=n_fft, axis=0) / dt_f
    idx = oversample * np.arange(n_out)
    t = dt_f * idx
    out = np.exp(sigma * t)[:, None] * g[idx]
    for P, (step_k, ramp_k) in terms:
        rF, rM = force.response(t, step_k, ramp_k), moment.response(t, step_k, ramp_k)
        out += np.stack([P[0, 0] * rF + P[0, 1] * rM, P[1, 0] * rF + P[1, 1] * rM], axis=-1)
    info = dict(period=T, sigma=sigma, n_fft=n_fft, oversample=oversample, wraparound_bound=float(np.exp(-sigma_T)))
    return EndResponse(t=t, w=out[:, 0], phi=out[:, 1], info=info)
