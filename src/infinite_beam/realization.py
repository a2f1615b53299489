"""Realisation of a rational fit: the paper's algebraic splitting and state space.

Stage 4 of the pipeline.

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

State space: the strictly proper part P/Q as x' = A x + B u, y = C x + D u
(D = 0), either from the splitting (``StateSpace.from_splitting``) or directly
from the coefficients (``StateSpace.from_rational``, a real block-diagonal
pole/residue form). Both realise the same transfer function.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from .exceptions import FitError

__all__ = ["Splitting", "split_continued_fraction", "StateSpace"]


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


@dataclass(frozen=True)
class StateSpace:
    """Strictly proper LTI system x' = A x + B u, y = C x + D u.

    Shapes: A (n, n), B (n, 1), C (1, n), D (1, 1). Here u is the port
    displacement w [m] (or rotation) and y = v1 = (P/Q) u [N] (or [N m]).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    @property
    def order(self) -> int:
        return self.A.shape[0]

    @property
    def poles(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def transfer(self, s) -> np.ndarray:
        """C (sI - A)^{-1} B + D evaluated at complex s, shape like s."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        n = self.order
        eye = np.eye(n)
        out = np.empty(s.shape, dtype=complex)
        for i, si in enumerate(s.flat):
            out.flat[i] = (self.C @ np.linalg.solve(si * eye - self.A, self.B))[0, 0] + self.D[0, 0]
        return out

    @classmethod
    def from_splitting(cls, splitting: Splitting) -> "StateSpace":
        """Rows 1..M of Eq. (59) solved for v': B_s v' = -A_s v + e1 w."""
        A_full, B_full = splitting.matrices()
        As = A_full[1:, 1:]
        bs = np.diag(B_full)[1:]
        if np.any(bs == 0):
            raise FitError("a coefficient S1^(j) is zero: the splitting has no state-space form")
        A = -As / bs[:, None]
        B = (A_full[1:, :1]) * -1.0 / bs[:, None]
        C = np.zeros((1, len(bs)))
        C[0, 0] = 1.0
        return cls(A=A, B=B, C=C, D=np.zeros((1, 1)))

    @classmethod
    def from_rational(cls, P, Q) -> "StateSpace":
        """Real modal realisation of P/Q via the roots of Q (Newton-polished).

        Raises
        ------
        FitError
            If Q has (numerically) repeated roots, where residues do not exist.
        """
        from .vector_fitting import rational_to_pole_residue

        poles, res = rational_to_pole_residue(np.asarray(P, dtype=float), np.asarray(Q, dtype=float))
        scale = np.max(np.abs(poles)) if poles.size else 1.0
        sep = min((abs(p - q) for i, p in enumerate(poles) for q in poles[i + 1:]), default=np.inf)
        if sep <= 1e-8 * scale:
            raise FitError("the denominator has repeated roots: no pole/residue realisation")
        return cls.from_pole_residue(poles, res)

    @classmethod
    def from_pole_residue(cls, poles, residues) -> "StateSpace":
        """Real modal (block-diagonal) realisation of sum r / (s - p).

        Each real pole p with residue r gives x' = p x + u, y = r x; each
        complex pair a +- ib with residue r (of a + ib) gives the block
        [[a, b], [-b, a]], B = [1, 0], C = [2 Re r, 2 Im r]. Poles that
        (nearly) coincide are fine here: every term is its own block (poles
        clustered toward a branch point at omega~1 came within 1e-8 max|p|
        of each other in an Euler-Bernoulli moment fit with the plain
        asymptote, M = 32).
        """
        poles = np.asarray(poles, dtype=complex)
        res = np.asarray(residues, dtype=complex)
        scale = np.max(np.abs(poles)) if poles.size else 1.0
        n = len(poles)
        A = np.zeros((n, n))
        B = np.zeros((n, 1))
        C = np.zeros((1, n))
        tol = 1e-9 * scale
        used = np.zeros(n, dtype=bool)
        i = 0
        for j in np.argsort(-np.abs(poles.imag)):
            if used[j]:
                continue
            p, r = poles[j], res[j]
            used[j] = True
            if abs(p.imag) <= tol:
                A[i, i] = p.real
                B[i, 0] = 1.0
                C[0, i] = r.real
                i += 1
                continue
            free = np.where(~used)[0]
            used[free[np.argmin(np.abs(poles[free] - np.conj(p)))]] = True
            if p.imag < 0:
                p, r = np.conj(p), np.conj(r)
            A[i:i + 2, i:i + 2] = [[p.real, p.imag], [-p.imag, p.real]]
            B[i, 0] = 1.0
            C[0, i], C[0, i + 1] = 2 * r.real, 2 * r.imag
            i += 2
        return cls(A=A, B=B, C=C, D=np.zeros((1, 1)))
