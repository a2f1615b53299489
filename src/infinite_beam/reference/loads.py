"""Load histories with exact Laplace transforms.

A load is written as a sum of steps and ramps,

    F(t) = sum_m a_m H(t - t_m) + sum_m b_m (t - t_m)_+ ,

which covers the rectangular pulse of Eq. (82) exactly, and any sampled
history held piecewise constant (``hold="zoh"``) or interpolated piecewise
linearly (``hold="foh"``) between samples. Its transform is
F^(s) = sum a_m e^{-s t_m}/s + sum b_m e^{-s t_m}/s^2, and its response through
simple kernels (first-order lag, fractional integral) is known in closed form,
which the yardstick uses to remove the slowly decaying high-frequency tail.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import erfcx, gamma, gammainc

from ..checks import check_finite_array, check_real
from ..exceptions import ParameterError

__all__ = ["Load", "rectangular_pulse", "sampled_load", "raised_cosine_pulse"]


@dataclass(frozen=True)
class Load:
    """F(t) = sum a_m H(t - m dt_grid ...) as steps ``a`` and ramp changes ``b``.

    Attributes
    ----------
    step_times, steps : ndarray, shape (n_a,)
        Times [s] (>= 0) and heights [N] of the steps.
    ramp_times, ramps : ndarray, shape (n_b,)
        Times [s] (>= 0) and slope changes [N/s] of the ramps.
    grid : float or None
        If every time is a multiple of ``grid`` [s], transforms and responses
        use FFTs on that grid (fast for long sampled histories).
    unit : str
        Unit of the load ("N" or "N m").
    """

    step_times: np.ndarray
    steps: np.ndarray
    ramp_times: np.ndarray
    ramps: np.ndarray
    grid: float | None = None
    unit: str = "N"

    # ------------------------------------------------------------ evaluation
    def __call__(self, t) -> np.ndarray:
        """The load F(t) at times t [s] (right-continuous)."""
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        for tm, a in zip(self.step_times, self.steps):
            out += a * (t >= tm)
        for tm, b in zip(self.ramp_times, self.ramps):
            out += b * np.maximum(t - tm, 0.0)
        return out

    def _grid_sum(self, times, amps, s, period):
        """sum_m amps_m exp(-s t_m) for s = sigma + 2 pi i k / period."""
        if times.size == 0:
            return np.zeros(s.shape, dtype=complex)
        if self.grid is None or times.size <= 64:
            out = np.zeros(s.shape, dtype=complex)
            for tm, a in zip(times, amps):
                out += a * np.exp(-s * tm)
            return out
        g = self.grid
        idx = np.rint(times / g).astype(int)
        n_c = int(round(period / g))
        if abs(n_c * g - period) > 1e-9 * period or idx.max() >= n_c:
            raise ParameterError("period must be a multiple of the load grid and exceed the load")
        sigma = float(s.real.flat[0])
        seq = np.zeros(n_c, dtype=complex)
        np.add.at(seq, idx, amps * np.exp(-sigma * idx * g))
        spec = np.fft.fft(seq)
        k = np.rint((s.imag * period) / (2 * np.pi)).astype(int)
        return spec[k % n_c]

    def laplace(self, s, *, period: float | None = None) -> np.ndarray:
        """Exact transform F^(s) at complex s (Re s > 0).

        ``period`` [s]: when s lies on sigma + 2 pi i k / period (the FFT grid of
        the yardstick), grid loads are transformed by one FFT.
        """
        s = np.asarray(s, dtype=complex)
        out = self._grid_sum(self.step_times, self.steps, s, period) / s
        if self.ramps.size:
            out = out + self._grid_sum(self.ramp_times, self.ramps, s, period) / s**2
        return out

    def response(self, t, step_response, ramp_response) -> np.ndarray:
        """Response sum a_m u(t - t_m) + sum b_m u2(t - t_m) for kernels u, u2.

        ``step_response`` and ``ramp_response`` map an array of times tau >= 0
        [s] to the responses to H(tau) and tau_+ (zero for tau < 0 is applied
        here). With a grid load and t on the same grid, a discrete convolution
        (exact up to rounding) is used.
        """
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        for times, amps, kern in ((self.step_times, self.steps, step_response),
                                  (self.ramp_times, self.ramps, ramp_response)):
            if times.size == 0:
                continue
            if self.grid is not None and times.size > 64 and _on_grid(t, self.grid):
                g = self.grid
                n = t.size
                idx = np.rint(times / g).astype(int)
                seq = np.zeros(n)
                keep = idx < n
                np.add.at(seq, idx[keep], amps[keep])
                tau = g * np.arange(n)
                ker = kern(tau)
                i0 = int(np.rint(t[0] / g))
                if i0 != 0:
                    raise ParameterError("response times must start at 0 for grid loads")
                from scipy.signal import fftconvolve  # (0.3 s to import: where used)

                out += fftconvolve(seq, ker)[:n]
            else:
                for tm, a in zip(times, amps):
                    tau = t - tm
                    m = tau >= 0
                    out[m] += a * kern(tau[m])
        return out


def _on_grid(t, g):
    return t.size > 1 and np.allclose(np.diff(t), g, rtol=1e-9, atol=0) and abs(t[0]) < 1e-12 * g


def rectangular_pulse(impulse: float = 1.0, duration: float = 1e-6, *, unit: str = "N") -> Load:
    """Rectangular pulse of height impulse/duration on [0, duration] (Eq. 82).

    Parameters
    ----------
    impulse : float
        Time integral of the load [N s] (or [N m s] for a moment), nonzero.
    duration : float
        Pulse length h0 [s], > 0. Paper: 1e-6 s with impulse 1 N s.
    """
    impulse = check_real("impulse", impulse, unit + " s")
    if impulse == 0:
        raise ParameterError(f"impulse [{unit} s] must be nonzero; received 0.0")
    duration = check_real("pulse duration", duration, "s", low=0.0, low_open=True)
    F0 = impulse / duration
    return Load(step_times=np.array([0.0, duration]), steps=np.array([F0, -F0]),
                ramp_times=np.zeros(0), ramps=np.zeros(0), grid=None, unit=unit)


def sampled_load(values, dt: float, *, hold: str = "zoh", unit: str = "N") -> Load:
    """A sampled force history F_n = F(n dt), n = 0 .. N-1, zero afterwards.

    Parameters
    ----------
    values : ndarray, shape (N,)
        Samples [N] (or [N m]).
    dt : float
        Sample spacing [s], > 0.
    hold : {"zoh", "foh"}
        "zoh": F = F_n on [n dt, (n+1) dt); "foh": linear between samples,
        from F_0 at t = 0 to F_{N-1} at (N-1) dt, then 0 (a final step down
        only if F_{N-1} != 0).
    """
    dt = check_real("sample spacing dt", dt, "s", low=0.0, low_open=True)
    F = check_finite_array("load samples", values, unit, error=ParameterError)
    if F.ndim != 1 or F.size == 0:
        raise ParameterError(f"load samples must be a non-empty 1-D array; got shape {F.shape}")
    n = F.size
    if hold == "zoh":
        jumps = np.diff(np.concatenate([[0.0], F, [0.0]]))
        times = dt * np.arange(n + 1)
        keep = jumps != 0
        return Load(step_times=times[keep], steps=jumps[keep], ramp_times=np.zeros(0),
                    ramps=np.zeros(0), grid=dt, unit=unit)
    if hold == "foh":
        slopes = np.diff(F) / dt
        changes = np.diff(np.concatenate([[0.0], slopes, [0.0]]))
        rtimes = dt * np.arange(n)
        st = np.array([0.0, dt * (n - 1)])
        sa = np.array([F[0], -F[-1]])
        keep_r = changes != 0
        keep_s = sa != 0
        return Load(step_times=st[keep_s], steps=sa[keep_s], ramp_times=rtimes[keep_r],
                    ramps=changes[keep_r], grid=dt, unit=unit)
    raise ParameterError(f"hold must be 'zoh' or 'foh'; received {hold!r}")


def raised_cosine_pulse(impulse: float, duration: float, dt: float, *, unit: str = "N") -> Load:
    """A smooth pulse F = F0 (1 - cos(2 pi t / duration)) / 2 on [0, duration],
    sampled on ``dt`` and interpolated linearly (hold="foh").
    The integral of the sampled load equals ``impulse`` [N s] up to O(dt^2)."""
    duration = check_real("pulse duration", duration, "s", low=0.0, low_open=True)
    n = int(round(duration / dt))
    t = dt * np.arange(n + 1)
    F = impulse / duration * (1.0 - np.cos(2 * np.pi * t / duration))
    return sampled_load(F, dt, hold="foh", unit=unit)


def fractional_kernels(c: float, alpha: float, k: float = 0.0, n_terms: int = 1):
    """Step and ramp responses of R(s) = sum_{j<n_terms} (-k)^j / (c^{j+1} s^{alpha (j+1)}),
    the first terms of the expansion of 1 / (k + c s^alpha) for large s.
    The step response of s^-beta is t^beta / Gamma(beta + 1)."""
    betas = alpha * np.arange(1, n_terms + 1)
    coef = (-k) ** np.arange(n_terms) / c ** np.arange(1, n_terms + 1)
    g1, g2 = gamma(betas + 1.0), gamma(betas + 2.0)

    def step(tau):
        tau = np.asarray(tau, dtype=float)
        return sum(a * tau**bt / g for a, bt, g in zip(coef, betas, g1))

    def ramp(tau):
        tau = np.asarray(tau, dtype=float)
        return sum(a * tau ** (bt + 1.0) / g for a, bt, g in zip(coef, betas, g2))

    def laplace(s):
        return sum(a / s**bt for a, bt in zip(coef, betas))

    return step, ramp, laplace


def half_order_kernels(c: float, k: float):
    """Step and ramp responses of R(s) = 1 / (k + c s^(1/2)), with laplace(s).

    The step response is (1 - E_{1/2}(-lam sqrt(t))) / k with lam = k / c and
    E_{1/2}(-x) = erfcx(x); near t = 0 (lam sqrt(t) < 0.05) the series of
    ``fractional_kernels`` (14 terms) is used instead, which avoids cancellation.
    """
    if k == 0:
        return fractional_kernels(c, 0.5)
    lam = k / c
    ser_step, ser_ramp, _ = fractional_kernels(c, 0.5, k, 14)

    def step(tau):
        tau = np.asarray(tau, dtype=float)
        X = lam * np.sqrt(tau)
        small = X < 0.05
        out = (1.0 - erfcx(np.where(small, 1.0, X))) / k
        return np.where(small, ser_step(np.where(small, tau, 0.0)), out)

    def ramp(tau):
        tau = np.asarray(tau, dtype=float)
        X = lam * np.sqrt(tau)
        small = X < 0.05
        Xs = np.where(small, 1.0, X)
        out = tau / k - (2.0 / (k * lam**2)) * ((erfcx(Xs) - 1.0) / 2.0 + Xs / np.sqrt(np.pi))
        return np.where(small, ser_ramp(np.where(small, tau, 0.0)), out)

    def laplace(s):
        return 1.0 / (k + c * np.sqrt(s))

    return step, ramp, laplace


def shifted_fractional_kernels(c: float, alpha: float, a: float):
    """Step and ramp responses of R(s) = [(s+a)^-alpha + alpha a (s+a)^-(alpha+1)] / c,
    with laplace(s).

    R equals 1 / (c s^alpha) up to O(s^-(alpha+2)) at high frequency but is
    bounded at s = 0 (R(0) = (1 + alpha) / (c a^alpha)), so its time response
    does not grow. The step response of (s+a)^-beta is a^-beta P(beta, a t)
    (regularised lower incomplete gamma function).
    """
    terms = ((1.0 / c, alpha), (alpha * a / c, alpha + 1.0))

    def step(tau):
        tau = np.asarray(tau, dtype=float)
        return sum(co * a**-bt * gammainc(bt, a * tau) for co, bt in terms)

    def ramp(tau):
        tau = np.asarray(tau, dtype=float)
        return sum(co * a**-bt * (tau * gammainc(bt, a * tau) - bt / a * gammainc(bt + 1.0, a * tau))
                   for co, bt in terms)

    def laplace(s):
        return sum(co * (s + a) ** -bt for co, bt in terms)

    return step, ramp, laplace


def first_order_kernels(d: float, k: float):
    """Step and ramp responses of 1 / (d s + k) [m/N]."""
    if k == 0:
        return (lambda tau: tau / d), (lambda tau: tau**2 / (2.0 * d))
    r = k / d
    return ((lambda tau: -np.expm1(-r * tau) / k),
            (lambda tau: (tau + np.expm1(-r * tau) / r) / k))
