"""Frequency grids of the fits and their quadrature weights [rad/s]."""
from __future__ import annotations

import numpy as np

from ..beam import Beam
from ..checks import check_model
from ..exceptions import ParameterError
from ..fit_options import FIT_DEFAULTS

__all__ = ["frequency_grid", "default_grid", "asymptote_tail", "fit_grid", "cut_at_step", "line_quadrature"]

#: points per decade of the tempered asymptote's tail (``asymptote_tail``: the stiffness is smooth there)
TAIL_POINTS_PER_DECADE = 20


def frequency_grid(omega_end: float, omega_step: float) -> np.ndarray:
    """The paper's grid w_j = j dw, j = 1 .. round(w_end / dw) [rad/s]."""
    n = int(round(omega_end / omega_step))
    if n < 1:
        raise ParameterError(
            f"omega_end / omega_step must be >= 1; received {omega_end!r} / {omega_step!r}"
        )
    return omega_step * np.arange(1, n + 1, dtype=float)


def default_grid(beam: Beam, *, model: str = "timoshenko", h: float | None = None,
                 horizon: float = FIT_DEFAULTS.horizon, points_per_decade: int = 100) -> np.ndarray:
    """Fit grid chosen from the beam, the time step and the horizon [rad/s].

    Logarithmic from w_lo to w_hi = min(10 omega~2, pi / h), plus points
    clustered (log distance 1e-6 .. 0.5 relative) on both sides of the
    square-root points omega~1 (b > 0) and omega~2 (Timoshenko), where K
    changes fastest. w_lo = min(1e-3 omega~2, 0.05 omega~1) for the
    Timoshenko beam with b > 0 (K is regular at w = 0); otherwise, where the
    fitted part behaves like a fractional power of w down to w = 0 (K itself
    for b = 0; K - c s^nu of the Euler-Bernoulli beam for any b),
    w_lo = min(1e-3 omega~2, 0.01 / horizon), so that the slowest part of the
    response within the horizon [s] is in the grid (measured: Timoshenko
    moment DOF, b = 0, M = 24: time-domain error 6.7e-4 instead of 1.2e-3
    with 46 rad/s; Euler-Bernoulli moment DOF, b = 4.375e6, plain asymptote,
    M = 32: impulse error 7.0e-3 instead of 1.9e-2 with 13.5 rad/s).
    """
    w2 = beam.omega2
    w_lo = min(1e-3 * w2, 0.01 / horizon)
    if beam.b > 0 and check_model(model) == "timoshenko":
        w_lo = min(1e-3 * w2, 0.05 * beam.omega1)
    w_hi = 10.0 * w2
    if h is not None:
        w_hi = min(w_hi, np.pi / h)
    n = max(int(round(points_per_decade * np.log10(w_hi / w_lo))), 10)
    pts = [np.logspace(np.log10(w_lo), np.log10(w_hi), n)]
    offs = np.logspace(-6, np.log10(0.5), 40)
    centres = ([beam.omega1] if beam.b > 0 else []) + ([w2] if check_model(model) == "timoshenko" else [])
    for wc in centres:
        pts += [wc * (1 - offs), wc * (1 + offs)]
    w = np.unique(np.concatenate(pts))
    return w[(w >= w_lo) & (w <= w_hi)]


def asymptote_tail(omega, shift: float, tol: float, h: float | None = None) -> np.ndarray:
    """The grid ``omega`` [rad/s] extended over the tail of a tempered asymptote c (s + a)^alpha.

    The Euler-Bernoulli fits (b > 0) split off c (s + a)^alpha with a = omega~1, which is regular at
    s = 0 but differs from the exact stiffness by a relative alpha a / w at high frequency (the
    exact one goes as s^alpha (1 + alpha gamma / 2s), gamma = c / rho A): 1e-3 at the top of the
    default grid (10 omega~2, a Timoshenko frequency) for b = 4.375e6. The rational part must take
    that up wherever it exceeds the tolerance, i.e. up to w = 1.5 a / tol (alpha <= 3/2), capped at
    pi / h: the tail adds points there (``TAIL_POINTS_PER_DECADE``). Measured (Euler-Bernoulli end,
    b = 4.375e6, h = 1e-7, 1 us pulses, tol 1e-4): phi under the moment 1.10e-4 with the grid ending
    at 4.6e5 rad/s, 8.0e-5 with the tail to 4.0e6 rad/s (M 28 -> 32); a smaller a moves the
    difficulty to low frequency (a = omega~1 / 10: 1.0e-3, no fit within tol up to M = 60)."""
    omega = np.asarray(omega, dtype=float)
    if shift <= 0:
        return omega
    top = 1.5 * shift / tol
    if h is not None:
        top = min(top, np.pi / h)
    w_max = float(omega.max())
    if top <= w_max * (1.0 + 1e-9):
        return omega
    n = max(int(round(TAIL_POINTS_PER_DECADE * np.log10(top / w_max))), 2)
    return np.unique(np.concatenate([omega, np.logspace(np.log10(w_max), np.log10(top), n + 1)]))


def fit_grid(beam: Beam, *, model: str, h: float | None, horizon: float, shift: float, tol: float) -> np.ndarray:
    """The grid of a fit [rad/s]: ``default_grid`` and the tempered asymptote's tail (``asymptote_tail``)."""
    return asymptote_tail(default_grid(beam, model=model, h=h, horizon=horizon), shift, tol, h)


def cut_at_step(omega, h: float | None) -> tuple:
    """(the grid [rad/s] up to pi/h, the h it was cut for or None): a given grid (a table's, a
    stiffness's own) cut where the step h [s] cannot resolve it; ParameterError if fewer than 8
    points remain."""
    omega = np.asarray(omega, dtype=float)
    if h is None:
        return omega, None
    from ..checks import check_real

    h = check_real("time step h", h, "s", low=0.0, low_open=True)
    if np.pi / h >= omega.max():
        return omega, None
    omega = omega[omega <= np.pi / h]
    if omega.size < 8:
        raise ParameterError(f"time step h [s] leaves fewer than 8 grid points below pi/h = {np.pi / h:g} rad/s; "
                             f"received {h!r}")
    return omega, h


def line_quadrature(omega):
    """sqrt of trapezoidal weights on [0] + omega [rad/s]."""
    wl = np.concatenate([[0.0], np.asarray(omega, dtype=float)])
    dw = np.diff(wl)
    return wl, np.sqrt(0.5 * (np.concatenate([dw, [0.0]]) + np.concatenate([[0.0], dw])))
