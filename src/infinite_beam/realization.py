"""Realisation of a rational fit by the paper's algebraic splitting (continued fraction).

Algebraic splitting (Eqs. 52-58): with v1 = (P/Q) w,

    Q/P        = S0^(0) + s S1^(0) + R^(0)/P,
    P/R^(0)    = S0^(1) + s S1^(1) + R^(1)/R^(0),   ...

(polynomial division from the highest power), M pairs (S0^(j), S1^(j)) in all.
The result is the tridiagonal system of Eq. (59):

    row 0:  (k + K_inf) w + v1            = F
    row 1:  -w  + (S0^(0) + s S1^(0)) v1 + v2 = 0
    row j:  -v_{j-1} + (S0^(j-1) + s S1^(j-1)) v_j + v_{j+1} = 0,  v_{M+1} = 0

For a dashpot K_inf = d s (Timoshenko) this is the first-order system
A z + B z' = r of Eqs. (61)-(65), with A tridiagonal and
B = diag(d, S1^(0), ..., S1^(M-1)).

The internal variables alternate in kind: v1, v3, ... are forces (S^(0),
S^(2), ... are compliances), v2, v4, ... are displacements.

The splitting's state-space form is ``rational.StateSpace.from_splitting``;
the same transfer function realised from the poles and residues is
``RationalFit.state_space()``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from .exceptions import FitError

__all__ = ["Splitting", "split_continued_fraction", "StateSpace"]

# the state space lives with the other forms of a rational function
from .rational.forms import StateSpace  # noqa: E402


@dataclass(frozen=True)
class Splitting:
    """Continued-fraction coefficients of Eq. (59).

    Attributes
    ----------
    S0, S1 : ndarray, shape (M,)
        S0^(j), S1^(j), j = 0 .. M-1. Even j: compliances [m/N], [m s/N];
        odd j: stiffnesses [N/m], [N s/m] (force DOF).
    """

    S0: np.ndarray
    S1: np.ndarray

    @property
    def order(self) -> int:
        return len(self.S0)

    def rational(self, s) -> np.ndarray:
        """Evaluate the continued fraction v1/w = 1/(a0 + 1/(a1 + 1/(...))) at s."""
        s = np.asarray(s, dtype=complex)
        val = np.zeros_like(s)
        for j in range(self.order - 1, -1, -1):
            a = self.S0[j] + s * self.S1[j]
            val = 1.0 / (a + val) if j < self.order - 1 else 1.0 / a
        return val

    def matrices(self, *, k: float = 0.0, d: float = 0.0):
        """Tridiagonal A and diagonal B of Eqs. (59)/(61)/(81).

        Parameters
        ----------
        k : float
            Support spring at the port, entered at A[0, 0] (Eq. 81).
        d : float
            Dashpot K_inf = d s of the Timoshenko beam (B[0, 0], Eq. 62).

        Returns
        -------
        A, B : ndarray, shape (M + 1, M + 1)
        """
        M = self.order
        A = np.zeros((M + 1, M + 1))
        A[0, 0] = k
        A[0, 1] = 1.0
        for j in range(M):
            A[j + 1, j] = -1.0
            A[j + 1, j + 1] = self.S0[j]
            if j + 2 <= M:
                A[j + 1, j + 2] = 1.0
        B = np.diag(np.concatenate([[d], self.S1]))
        return A, B


def split_continued_fraction(P, Q, *, rtol: float = 1e-9) -> Splitting:
    """Algebraic splitting of P/Q into the continued fraction of Eqs. (52)-(58).

    Parameters
    ----------
    P : ndarray, shape (M,)
        Numerator, lowest power first.
    Q : ndarray, shape (M + 1,)
        Denominator, lowest power first.
    rtol : float
        A leading coefficient smaller than ``rtol`` times the largest
        (frequency-scaled) coefficient of its polynomial counts as a zero
        divisor.

    Returns
    -------
    Splitting

    Raises
    ------
    FitError
        If a division step meets a zero (or numerically zero) leading
        coefficient: the continued fraction does not exist; use
        ``StateSpace.from_rational`` instead.
    """
    P = np.asarray(P, dtype=float)
    Q = np.asarray(Q, dtype=float)
    M = len(Q) - 1
    if len(P) != M:
        raise FitError(f"P must have {M} coefficients for a Q of degree {M}; got {len(P)}")
    # Work in scaled frequency s~ = s / w0 so the coefficients are O(1).
    roots = np.polynomial.polynomial.polyroots(Q) if M > 0 else np.array([1.0])
    w0 = float(np.exp(np.mean(np.log(np.abs(roots))))) if np.all(roots != 0) else 1.0
    num = Q * w0 ** np.arange(M + 1)  # dividend
    den = P * w0 ** np.arange(M)  # divisor
    S0 = np.zeros(M)
    S1 = np.zeros(M)
    for j in range(M):
        nd = len(num) - 1  # degree of dividend
        dd = len(den) - 1
        lead = den[dd]
        if abs(lead) <= rtol * np.max(np.abs(den)) or dd != nd - 1:
            raise FitError(
                f"continued-fraction splitting breaks down at step {j}: zero divisor "
                f"(leading coefficient {lead:.3e}); use the state-space realisation"
            )
        s1 = num[nd] / lead
        rem = num.copy()
        rem[1:] -= s1 * den  # subtract s1 * s * den
        s0 = rem[nd - 1] / lead
        rem[: dd + 1] -= s0 * den
        S0[j], S1[j] = s0, s1
        rem = rem[: nd - 1]  # degree nd - 2
        num, den = den, rem
        if j == M - 1:
            break
        if len(den) == 0 or np.max(np.abs(den)) == 0:
            raise FitError(f"continued-fraction splitting ends early at step {j}: zero remainder")
    S1 = S1 / w0
    return Splitting(S0=S0, S1=S1)
