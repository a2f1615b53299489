"""Error measures of a fit: the impulse and step errors (the order search bounds
the larger of the two), the compliance error (the default objective) and the
residual weights."""
from __future__ import annotations

import numpy as np

from ..beam import Beam
from ..exceptions import ParameterError
from ..fit_options import FIT_DEFAULTS
from ..stiffness import dynamic_stiffness, stiffness_laplace
from .grids import default_grid, line_quadrature
from .model import RationalFit

__all__ = ["WEIGHTS", "weights", "compliance_error", "impulse_error", "step_error", "line_errors"]

from ..checks import WEIGHTS  # noqa: E402  (defined with the other choices)


def compliance_error(fit: RationalFit, beam: Beam, *, spring: float = 0.0, horizon: float = FIT_DEFAULTS.horizon,
                     omega=None) -> float:
    """Weighted relative RMS error of the port compliance, the default
    objective of ``fit_stiffness``, for any fit (to compare methods) [-]."""
    if omega is None:
        omega = default_grid(beam, model=fit.model)
    K = dynamic_stiffness(beam, omega, model=fit.model, dof=fit.dof)
    Z = np.abs(spring + stiffness_laplace(beam, 1.0 / horizon + 1j * omega, model=fit.model, dof=fit.dof))
    w = weights("compliance", Z, 0.0) * np.sqrt(np.gradient(omega))
    return float(np.linalg.norm(w * (fit.stiffness(omega) - K)) / np.linalg.norm(w * np.abs(spring + K)))


def impulse_error(fit: RationalFit, beam: Beam, *, spring: float = 0.0, horizon: float = FIT_DEFAULTS.horizon,
                  omega=None) -> float:
    """Relative L2 error of the port's impulse response, weighted by
    exp(-t / horizon), for any fit [-]: by Parseval,

        || 1/(k + K_fit) - 1/(k + K) || / || 1/(k + K) ||  on s = 1/horizon + i w,

    integrated by the trapezoidal rule on [0] + omega (default
    ``default_grid``). ``fit_stiffness(order="auto")`` bounds this and
    ``step_error`` by ``tol``.
    """
    return _errors(fit, beam, spring, horizon, omega)[0]


def step_error(fit: RationalFit, beam: Beam, *, spring: float = 0.0, horizon: float = FIT_DEFAULTS.horizon,
               omega=None) -> float:
    """Relative L2 error of the port's step response, weighted by exp(-t / horizon), for any
    fit [-]: ``impulse_error`` with both compliances divided by s (docs/fits.md: with the
    impulse error it bounds the error of every pulse whose spectrum lies between the two)."""
    return _errors(fit, beam, spring, horizon, omega)[1]


def _errors(fit, beam, spring, horizon, omega):
    if omega is None:
        omega = default_grid(beam, model=fit.model, horizon=horizon)
    wl, q = line_quadrature(omega)
    s = 1.0 / horizon + 1j * wl
    Y = 1.0 / (spring + stiffness_laplace(beam, s, model=fit.model, dof=fit.dof))
    return line_errors(q, s, Y, spring + fit.stiffness_laplace(s))


def line_errors(q, s, Y, Z_fit=None, *, Y_fit=None) -> tuple:
    """The impulse and step errors on the line s (quadrature weights q) of the exact compliance Y
    against 1/Z_fit (or Y_fit): ||q (Y_fit - Y)|| / ||q Y||, and the same with q / |s|. For p x p
    compliances (shape (n, p, p)) each entry is measured against its own norm and the largest is
    returned: every response of the port (w and phi under a force and under a moment) is bounded."""
    Y_fit = 1.0 / Z_fit if Y_fit is None else Y_fit
    d, Y = Y_fit - Y, np.asarray(Y)
    q = q.reshape(q.shape + (1,) * (Y.ndim - 1))
    qs = q / np.abs(s).reshape(q.shape)
    return (float(np.max(np.linalg.norm(q * d, axis=0) / np.linalg.norm(q * Y, axis=0))),
            float(np.max(np.linalg.norm(qs * d, axis=0) / np.linalg.norm(qs * Y, axis=0))))


def weights(kind, Z, Z0):
    """Residual weights of ``kind`` for the port stiffness magnitudes Z."""
    if kind == "uniform":
        return np.ones_like(Z)
    eps = 0.05 * Z0
    if kind == "relative":
        return 1.0 / (Z + eps)
    if kind == "compliance":
        return 1.0 / (Z + eps) ** 2
    raise ParameterError(f"weight must be one of {WEIGHTS}; received {kind!r}")
