"""Time stepping: exact discretisation of linear first-order systems.

For x' = A x + B u with the input u piecewise linear
over a step of length h,

    u(t_n + tau) = u_n + (tau / h) (u_{n+1} - u_n),   0 <= tau <= h,

the exact solution is x_{n+1} = Phi x_n + G0 u_n + G1 (u_{n+1} - u_n) with
Phi = e^{A h}, G0 = int_0^h e^{A (h - t)} dt B, G1 = int_0^h e^{A (h - t)} (t/h) dt B,
all taken from one matrix exponential of an augmented matrix
(``scipy.linalg.expm``). A held input (zero-order hold) is the case
u_{n+1} = u_n. The scheme is exact for piecewise-linear input, so it adds no
error of its own and is stable for any h whenever the continuous system is.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .checks import check_real
from .exceptions import InputError

__all__ = ["ExactDiscretization", "discretize"]


@dataclass(frozen=True)
class ExactDiscretization:
    """Discrete-time matrices of x' = A x + B u for a step h.

    Attributes
    ----------
    h : float
        Step [s].
    Phi : ndarray, shape (n, n)
    G0, G1 : ndarray, shape (n, m)
        Responses to the held and to the ramp part of the input.
    """

    h: float
    Phi: np.ndarray
    G0: np.ndarray
    G1: np.ndarray


def discretize(A, B, h: float) -> ExactDiscretization:
    """Exact (zero- and first-order hold) discretisation for step h [s] > 0."""
    h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.asarray(B, dtype=float)
    if B.ndim == 1:
        B = B[:, None]
    n, m = B.shape
    Aug = np.zeros((n + 2 * m, n + 2 * m))
    Aug[:n, :n] = A * h
    Aug[:n, n:n + m] = B * h
    Aug[n:n + m, n + m:] = np.eye(m)
    # a diagonal similarity (balancing) keeps expm accurate for badly scaled
    # realisations such as high-order continued fractions
    _, (scale, _) = scipy.linalg.matrix_balance(Aug, permute=False, separate=True)
    E = scipy.linalg.expm(Aug * (1.0 / scale)[:, None] * scale[None, :])
    E = E * scale[:, None] * (1.0 / scale)[None, :]
    return ExactDiscretization(h=h, Phi=E[:n, :n], G0=E[:n, n:n + m], G1=E[:n, n + m:])
