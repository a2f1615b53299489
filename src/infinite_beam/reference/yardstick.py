"""The exact yardstick: transient response of beam + support spring by inverse FFT.

The port displacement of the infinite beam with
a support spring k at the port, under a load F(t) with exact transform F^(s),
is (docs/theory.md, "The exact yardstick")

    w(t) = L^{-1} [ F^(s) / (k + K(s)) ],

with the exact stiffness K(s). It is evaluated by the exponential-window
method: on the shifted line s = sigma + i omega_k, omega_k = 2 pi k / T,

    w(t_n) = e^{sigma t_n} * IFFT[ W(s_k) ] / dt,

which is exact up to the wrap-around term e^{-sigma T} w(t + T) (made
negligible by sigma T = ``sigma_T``, default 30, and using only t <= T / 2) and
the truncation of the frequency sum. The truncation error is removed by
subtracting a reference term whose time response is known in closed form:
R(s) = 1 / (d s + k) for a dashpot asymptote (Timoshenko) or
R(s) = [(s+a)^(-3/2) + (3a/2)(s+a)^(-5/2)] / c with R(0) = 1/(k + K(0))
(incomplete gamma functions) and R(s) = 1 / (k + c s^(1/2)) (erfcx) for the
fractional ones (Euler-Bernoulli); the remainder F^ (1/(k+K) - R) then decays
like omega^-4, and the grid is refined until its Nyquist frequency lies in the
asymptotic regime of K (``omega_tail``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..beam import Beam
from ..checks import check_real
from ..exceptions import ParameterError
from .loads import (
    Load,
    first_order_kernels,
    fractional_kernels,
    half_order_kernels,
    shifted_fractional_kernels,
)
from ..checks import check_dof, check_model
from ..stiffness import asymptotic_coefficient, asymptotic_exponent, stiffness_laplace

__all__ = ["Response", "exact_response", "inverse_response", "relative_l2_error"]


@dataclass(frozen=True)
class Response:
    """A port response history.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times [s], t_n = n dt.
    w : ndarray, shape (n,)
        Port displacement [m] (or rotation [rad] for the moment DOF).
    info : dict
        How it was computed (period, sigma, number of frequencies, ...).
    """

    t: np.ndarray
    w: np.ndarray
    info: dict = field(default_factory=dict)


def relative_l2_error(w, w_ref) -> float:
    """||w - w_ref||_2 / ||w_ref||_2 on a common time grid [-]."""
    w = np.asarray(w, dtype=float)
    w_ref = np.asarray(w_ref, dtype=float)
    if w.shape != w_ref.shape:
        raise ParameterError(f"histories differ in shape: {w.shape} vs {w_ref.shape}")
    return float(np.linalg.norm(w - w_ref) / np.linalg.norm(w_ref))


def _next_fast_even(n: int) -> int:
    import scipy.fft

    n = scipy.fft.next_fast_len(int(n), real=True)
    return n + (n % 2)


def _fft_length(load, period_factor, n_out, oversample, dt_f) -> int:
    """The FFT length: a fast even length for the period, and a multiple of a
    grid load's sample spacing."""
    n_fft = _next_fast_even(int(np.ceil(period_factor * (n_out - 1) * oversample)) + 2)
    if load.grid is not None:
        ratio = load.grid / dt_f
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ParameterError(
                f"the load's sample spacing {load.grid!r} s must be a multiple of the "
                f"output step dt / oversample = {dt_f!r} s"
            )
        r = int(round(ratio))
        n_fft = int(np.ceil(n_fft / (2 * r))) * 2 * r
    return n_fft


def _reference_kernels(K, c_inf, alpha, spring):
    """The subtracted reference R(s) ~ 1/(k + K(s)) at high frequency, with its
    exact step and ramp responses (docs/theory.md, "yardstick")."""
    if alpha == 1.0:
        step_k, ramp_k = first_order_kernels(c_inf, spring)
        return (lambda s: 1.0 / (c_inf * s + spring)), step_k, ramp_k
    if alpha == 0.5:
        # 1/(k + c s^1/2) exactly (erfcx): the remainder decays like s^-4
        step_k, ramp_k, R_of_s = half_order_kernels(c_inf, spring)
        return R_of_s, step_k, ramp_k
    static = spring + float(K(np.array([0.0 + 0.0j]))[0].real)
    if static > 0:
        # bounded kernel with R(0) = 1/(k + K(0)): the remainder decays
        # in time and like s^-4 in frequency
        a = ((1.0 + alpha) * static / c_inf) ** (1.0 / alpha)
        step_k, ramp_k, R_of_s = shifted_fractional_kernels(c_inf, alpha, a)
    else:
        # no static stiffness: 1/(c s^alpha), exact for b = 0, k = 0
        step_k, ramp_k, R_of_s = fractional_kernels(c_inf, alpha)
    return R_of_s, step_k, ramp_k


def inverse_response(
    K: Callable[[np.ndarray], np.ndarray],
    load: Load,
    *,
    t_end: float,
    dt: float,
    spring: float = 0.0,
    c_inf: float,
    alpha: float,
    period_factor: float = 4.0,
    sigma_T: float = 30.0,
    oversample: int = 1,
    omega_tail: float = 0.0,
) -> Response:
    """Response L^{-1}[F^ / (spring + K)] at t_n = n dt, 0 <= t_n <= t_end.

    Parameters
    ----------
    K : callable
        K(s) for complex s [1/s], Re s > 0, vectorised.
    load : Load
        Load history with exact transform.
    t_end, dt : float
        Output end time and spacing [s].
    spring : float
        Support spring k at the port [N/m] (or [N m/rad]), >= 0.
    c_inf, alpha : float
        High-frequency asymptote K ~ c_inf s^alpha of ``K`` (alpha = 1:
        dashpot; otherwise fractional), used for the tail subtraction.
    period_factor : float
        FFT period T = period_factor * t_end (rounded up to a fast length), >= 2.
    sigma_T : float
        Damping of the window, sigma T [-]; the wrap-around is ~ e^{-sigma T}.
    oversample : int
        Evaluate on a grid at least ``oversample`` times finer than dt (check
        of the truncation error).
    omega_tail : float
        Frequency [rad/s] above which ``c_inf s^alpha`` describes K well; the
        internal grid is refined (oversample raised) until its Nyquist
        frequency pi / dt_internal exceeds it, so the truncated tail is in the
        asymptotic regime where the remainder decays like omega^-4.
    """
    t_end = check_real("end time t_end", t_end, "s", low=0.0, low_open=True)
    dt = check_real("time step dt", dt, "s", low=0.0, low_open=True)
    spring = check_real("support spring k", spring, "N/m", low=0.0)
    period_factor = check_real("period_factor", period_factor, "-", low=2.0)
    sigma_T = check_real("sigma_T", sigma_T, "-", low=1.0, high=40.0)
    n_out = int(round(t_end / dt)) + 1
    if omega_tail > 0:
        oversample = max(int(oversample), int(np.ceil(dt * omega_tail / np.pi)))
    dt_f = dt / int(oversample)
    n_fft = _fft_length(load, period_factor, n_out, oversample, dt_f)
    T = n_fft * dt_f
    sigma = sigma_T / T
    k = np.arange(n_fft // 2 + 1)
    s = sigma + 2j * np.pi * k / T
    R_of_s, step_k, ramp_k = _reference_kernels(K, c_inf, alpha, spring)
    R = R_of_s(s)
    Fs = load.laplace(s, period=T)
    W = Fs * (1.0 / (spring + K(s)) - R)
    g = np.fft.irfft(W, n=n_fft) / dt_f
    t_f = dt_f * np.arange(n_fft)
    idx = oversample * np.arange(n_out)
    t = t_f[idx]
    w = np.exp(sigma * t) * g[idx]
    w = w + load.response(t, step_k, ramp_k)
    info = dict(period=T, sigma=sigma, n_fft=n_fft, oversample=oversample,
                wraparound_bound=float(np.exp(-sigma_T)))
    return Response(t=t, w=w, info=info)


def exact_response(
    beam: Beam,
    load: Load,
    *,
    model: str = "timoshenko",
    dof: str = "force",
    spring: float = 0.0,
    t_end: float,
    dt: float,
    **options,
) -> Response:
    """Exact transient port response of the infinite beam + support spring.

    Parameters
    ----------
    beam : Beam
    load : Load
        Force [N] (dof="force") or moment [N m] (dof="moment") at the port.
    model : {"timoshenko", "euler-bernoulli"}
    dof : {"force", "moment"}
    spring : float
        Support spring at the port, k [N/m] or rotational [N m/rad], >= 0.
    t_end, dt : float
        End time and spacing of the output [s].
    **options
        ``period_factor``, ``sigma_T``, ``oversample``, ``omega_tail`` of
        ``inverse_response``. By default the internal grid is refined so that
        its Nyquist frequency lies in the asymptotic regime of K.

    Returns
    -------
    Response
        w [m] (or phi [rad]) at t_n = n dt.
    """
    model, dof = check_model(model), check_dof(dof)
    c_inf = asymptotic_coefficient(beam, model=model, dof=dof)
    alpha = asymptotic_exponent(model, dof)
    if "omega_tail" not in options:
        # where K ~ c_inf s^alpha holds to ~1e-4: well above omega~2 (Timoshenko),
        # well above omega~1 and the spring's corner frequency (Euler-Bernoulli)
        if model == "timoshenko":
            options["omega_tail"] = 40.0 * beam.omega2
        else:
            options["omega_tail"] = 1000.0 * max(beam.omega1, (float(spring) / c_inf) ** (1.0 / alpha))
    return inverse_response(
        lambda s: stiffness_laplace(beam, s, model=model, dof=dof),
        load, t_end=t_end, dt=dt, spring=spring, c_inf=c_inf, alpha=alpha, **options,
    )
