"""The forms of a rational function and the conversions between them:
coefficients P/Q (lowest power first, Q0 = 1), poles and residues, and a
real state space (scalar or p x p with common poles)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import FitError

if TYPE_CHECKING:
    from ..realization import Splitting

__all__ = ["StateSpace", "pole_residue_to_rational", "rational_to_pole_residue"]


def pole_residue_to_rational(poles_full, residues_full):
    """P, Q (lowest power first, Q0 = 1) of sum r/(s - p); real parts kept."""
    poles_full = np.asarray(poles_full, dtype=complex)
    Q = np.array([1.0 + 0j])
    for p in poles_full:
        Q = np.polynomial.polynomial.polymul(Q, [1.0, -1.0 / p])
    P = np.zeros(len(poles_full), dtype=complex)
    for i, (p, r) in enumerate(zip(poles_full, residues_full)):
        term = np.array([-r / p])
        for j, q in enumerate(poles_full):
            if j != i:
                term = np.polynomial.polynomial.polymul(term, [1.0, -1.0 / q])
        P[: len(term)] += term
    return P.real, Q.real


def rational_to_pole_residue(P, Q):
    """Poles (all) and residues of P/Q via the roots of Q (Newton-polished)."""
    poles = np.polynomial.polynomial.polyroots(Q)
    dQ = np.polynomial.polynomial.polyder(Q)
    for _ in range(3):
        poles = poles - np.polynomial.polynomial.polyval(poles, Q) / np.polynomial.polynomial.polyval(poles, dQ)
    res = np.polynomial.polynomial.polyval(poles, P) / np.polynomial.polynomial.polyval(poles, dQ)
    return poles, res


@dataclass(frozen=True)
class StateSpace:
    """Strictly proper LTI system x' = A x + B u, y = C x + D u.

    Shapes: A (n, n), B (n, p), C (p, n), D (p, p); p = 1 for a point port,
    where u is the port displacement w [m] (or rotation) and y = v1 = (P/Q) u
    [N] (or [N m]).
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
        """C (sI - A)^{-1} B + D evaluated at complex s: shape like s for one
        input and output, s.shape + (p, p) otherwise."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        eye = np.eye(self.order)
        p = self.D.shape[0]
        out = np.empty(s.shape + (p, p), dtype=complex)
        for i, si in enumerate(s.flat):
            out.reshape(-1, p, p)[i] = self.C @ np.linalg.solve(si * eye - self.A, self.B) + self.D
        return out[..., 0, 0] if p == 1 else out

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
        poles, res = rational_to_pole_residue(np.asarray(P, dtype=float), np.asarray(Q, dtype=float))
        scale = np.max(np.abs(poles)) if poles.size else 1.0
        sep = min((abs(p - q) for i, p in enumerate(poles) for q in poles[i + 1:]), default=np.inf)
        if sep <= 1e-8 * scale:
            raise FitError("the denominator has repeated roots: no pole/residue realisation")
        return cls.from_pole_residue(poles, res)

    @classmethod
    def from_pole_residue(cls, poles, residues) -> "StateSpace":
        """Real modal (block-diagonal) realisation of sum R / (s - p).

        Residues are scalars (shape (n,): one input, one output) or p x p
        matrices (shape (n, p, p): p inputs and outputs, common poles). Each
        real pole gives x' = p x + u, y = R x (a block p I); each complex
        pair a +- ib with residue R (of a + ib) gives [[a I, b I], [-b I, a I]],
        B = [I; 0], C = [2 Re R, 2 Im R]. Poles that (nearly) coincide are
        fine here: every term is its own block (poles clustered toward a
        branch point at omega~1 came within 1e-8 max|p| of each other in an
        Euler-Bernoulli moment fit with the plain asymptote, M = 32).
        """
        poles = np.asarray(poles, dtype=complex)
        res = np.asarray(residues, dtype=complex)
        res = res.reshape(poles.size, 1, 1) if res.ndim == 1 else res
        m = res.shape[-1]
        scale = np.max(np.abs(poles)) if poles.size else 1.0
        n = len(poles)
        A = np.zeros((n * m, n * m))
        B = np.zeros((n * m, m))
        C = np.zeros((m, n * m))
        eye = np.eye(m)
        tol = 1e-9 * scale
        used = np.zeros(n, dtype=bool)
        i = 0
        for j in np.argsort(-np.abs(poles.imag)):
            if used[j]:
                continue
            p, R = poles[j], res[j]
            used[j] = True
            if abs(p.imag) <= tol:
                A[i:i + m, i:i + m] = p.real * eye
                B[i:i + m] = eye
                C[:, i:i + m] = R.real
                i += m
                continue
            free = np.where(~used)[0]
            used[free[np.argmin(np.abs(poles[free] - np.conj(p)))]] = True
            if p.imag < 0:
                p, R = np.conj(p), np.conj(R)
            A[i:i + 2 * m, i:i + 2 * m] = np.block([[p.real * eye, p.imag * eye], [-p.imag * eye, p.real * eye]])
            B[i:i + m] = eye
            C[:, i:i + m], C[:, i + m:i + 2 * m] = 2 * R.real, 2 * R.imag
            i += 2 * m
        return cls(A=A, B=B, C=C, D=np.zeros((m, m)))
