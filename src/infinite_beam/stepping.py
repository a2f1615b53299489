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

__all__ = ["ExactDiscretization", "discretize", "real_modal_form", "StepKernel", "RationalPart", "backward_velocity"]

#: the largest condition number of a modal basis that ``StepKernel(modal=True)`` uses (else it stays dense)
MODAL_COND_MAX = 1e10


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
    G2 : ndarray, shape (n, m), or None
        (``discretize(..., quadratic=True)``) the response to the input's curvature: for u quadratic over
        the step through u_{n-1}, u_n, u_{n+1} (the step from t_n to t_{n+1}),
        u(t_n + tau) = u_n + (tau/h) du + (tau/h)(tau/h - 1) d2u / 2 with du = u_{n+1} - u_n and
        d2u = u_{n+1} - 2 u_n + u_{n-1}, x_{n+1} = Phi x_n + G0 u_n + G1 du + G2 d2u.
    """

    h: float
    Phi: np.ndarray
    G0: np.ndarray
    G1: np.ndarray
    G2: np.ndarray | None = None


def discretize(A, B, h: float, *, quadratic: bool = False) -> ExactDiscretization:
    """Exact (zero- and first-order hold) discretisation for step h [s] > 0; with ``quadratic`` also
    G2, the response to the input's curvature (``ExactDiscretization.G2``)."""
    h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.asarray(B, dtype=float)
    if B.ndim == 1:
        B = B[:, None]
    n, m = B.shape
    k = 3 if quadratic else 2  # the input's polynomial chain: 1, t/h (, (t/h)^2 / 2)
    Aug = np.zeros((n + k * m, n + k * m))
    Aug[:n, :n] = A * h
    Aug[:n, n:n + m] = B * h
    for j in range(1, k):
        Aug[n + (j - 1) * m:n + j * m, n + j * m:n + (j + 1) * m] = np.eye(m)
    # a diagonal similarity (balancing) keeps expm accurate for badly scaled
    # realisations such as high-order continued fractions
    _, (scale, _) = scipy.linalg.matrix_balance(Aug, permute=False, separate=True)
    E = scipy.linalg.expm(Aug * (1.0 / scale)[:, None] * scale[None, :])
    E = E * scale[:, None] * (1.0 / scale)[None, :]
    G1 = E[:n, n + m:n + 2 * m]
    G2 = E[:n, n + 2 * m:] - 0.5 * G1 if quadratic else None  # int e^{A(h-t)} (t/h)(t/h - 1)/2 dt B
    return ExactDiscretization(h=h, Phi=E[:n, :n], G0=E[:n, n:n + m], G1=G1, G2=G2)


def real_modal_form(A):
    """(T, Am) with A = T Am T^-1, Am real block diagonal (a for a real eigenvalue, [[a, b], [-b, a]]
    for a pair a +- ib) and the columns of T of unit norm (a pair's two together), or None when A is
    not diagonalisable to within ``MODAL_COND_MAX``."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    lam, V = np.linalg.eig(A)
    n = lam.size
    T, Am, used, i = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n, dtype=bool), 0
    for j in np.argsort(-np.abs(lam), kind="stable"):
        if used[j]:
            continue
        if abs(lam[j].imag) <= 1e-13 * abs(lam[j]):
            v = V[:, j].real
            T[:, i], Am[i, i], used[j] = v / np.linalg.norm(v), lam[j].real, True
            i += 1
            continue
        free = np.flatnonzero(~used & (np.arange(n) != j))
        k = free[np.argmin(np.abs(lam[free] - np.conj(lam[j])))]
        used[j] = used[k] = True
        jj = j if lam[j].imag > 0 else k
        v = V[:, jj]
        v = v / np.linalg.norm(np.concatenate([v.real, v.imag]))
        T[:, i], T[:, i + 1] = v.real, v.imag
        a, b = lam[jj].real, lam[jj].imag
        Am[i:i + 2, i:i + 2] = [[a, b], [-b, a]]
        i += 2
    if i != n or not np.isfinite(T).all() or np.linalg.cond(T) > MODAL_COND_MAX:
        return None
    return T, Am


class StepKernel:
    """One exact step of z' = A z + B u (p inputs, linear over the step) with
    the output rows y = c z, as a single matrix-vector product.

    The buffers hold [z; u0; du; y] (m + 3p values). A step writes u0 and du
    = u1 - u0 into the current buffer and multiplies

        [z_new; 0; 0; c z_new] = K [z; u0; du],
        K = [[Phi, G0, G1], [0], [0], [c Phi, c G0, c G1]],

    into the other buffer, which then holds the next step's z in place (the
    two zero row blocks keep the input slots), so a step allocates nothing.
    Every port that steps a linear system exactly composes this kernel (the
    point Timoshenko port, p = 1; the Timoshenko end, p = 2).

    ``modal=True`` steps the same system in its real modal form
    (``real_modal_form``: z = T eta, the modes decoupled): the state is then
    [z_0 .. z_{p-1}; eta], the first p physical states (an admittance port's
    displacements, z = [q; x]) recomputed from the modes at every step, and Phi
    is block diagonal, so the kernel has about (3 + 2 p) m nonzeros instead of m^2
    (the native FMU skips the zeros: docs/fits.md, cost per step). The modes'
    step weights come from the block-diagonal system itself, not from T^-1
    Phi T. A matrix without a well-conditioned modal basis keeps the dense
    kernel (``self.modal`` says which)."""

    def __init__(self, A, B, c_out, h: float, *, modal: bool = False):
        A = np.atleast_2d(np.asarray(A, dtype=float))
        B = np.asarray(B, dtype=float)
        B = B[:, None] if B.ndim == 1 else B
        c_out = np.atleast_2d(np.asarray(c_out, dtype=float))
        n, p = B.shape
        form = real_modal_form(A) if modal and n else None
        self.modal = form is not None
        if form is None:
            m, rows, first, c_state = n, np.eye(n), None, c_out
        else:  # z = T eta; state [z_0 .. z_{p-1}; eta]
            T, A = form
            B = np.linalg.solve(T, B)
            m, rows, first, c_state = n + p, T, T[:p], np.hstack([np.zeros((c_out.shape[0], p)), c_out @ T])
        K = np.zeros((m + 2 * p + c_out.shape[0], m + 2 * p))
        if n:
            d = discretize(A, B, h)
            Phi = d.Phi if form is None else np.where((A != 0) | np.eye(n, dtype=bool), d.Phi, 0.0)
            core = np.hstack([Phi, d.G0, d.G1])  # the modes (or z): new = core [state; u0; du]
            o = m - n  # p with the recomputed leading states in front
            K[o:m, o:] = core
            if first is not None:
                K[:o, o:] = first @ core
            K[m + 2 * p:, o:] = (c_out @ rows) @ core
        self.matrix, self.m, self.p, self.h = K, m, p, float(h)
        self.c_state = c_state  # the output rows on the kernel's state: y = c_state z
        # the input slots: an index for one input (scalar stores are cheapest), a slice for more
        self._iu0 = m if p == 1 else slice(m, m + p)
        self._idu = m + 1 if p == 1 else slice(m + p, m + 2 * p)
        self.reset()

    def reset(self) -> None:
        """Zero state."""
        n = self.m + 3 * self.p
        self._bufs = (np.zeros(n), np.zeros(n))
        self._ins = (self._bufs[0][:-self.p], self._bufs[1][:-self.p])  # [z; u0; du] views, made once
        self._cur = 0

    @property
    def z(self) -> np.ndarray:
        """The state (a view into the current buffer: assign with ``z[:] = ...``)."""
        return self._bufs[self._cur][:self.m]

    @property
    def y(self) -> np.ndarray:
        """The outputs c z of the last step (a view)."""
        return self._bufs[self._cur][-self.p:]

    def advance(self, u0, du) -> np.ndarray:
        """Step with the input u0 at the start and u0 + du at the end; returns
        the new buffer [z_new; 0; 0; c z_new] (a view, valid until the next step)."""
        cur = self._cur
        b_in = self._bufs[cur]
        b_in[self._iu0] = u0
        b_in[self._idu] = du
        b = self._bufs[1 - cur]
        self.matrix.dot(self._ins[cur], out=b)  # ndarray.dot: far less call overhead than matmul
        self._cur = 1 - cur
        return b

    def trial(self, u0, du) -> np.ndarray:
        """The buffer a step would give, the state unchanged (a new array)."""
        p = self.p
        return self.matrix @ np.concatenate([self.z, np.broadcast_to(u0, (p,)), np.broadcast_to(du, (p,))])

    def export(self) -> dict:
        """The kernel's matrices for the C export: K, and Phi, G0, G1, c of it."""
        m, p, K = self.m, self.p, self.matrix
        return {"K": K.copy(), "Phi": K[:m, :m].copy(), "G0": K[:m, m:m + p].copy(),
                "G1": K[:m, m + p:m + 2 * p].copy(), "m": m, "p": p}


class RationalPart:
    """The rational part x' = A x + B q, y = C x of an implicitly collocated
    port, stepped exactly for q polynomial over the step, ending at the step
    end's q, which is solved for only after the prediction.

    Linear (the default) from q_{n-1} to q_n:

        xp = Phi x + (G0 - G1) q_{n-1},   x_new = xp + G1 q_n,   y = C xp + (C G1) q_n;

    ``quadratic``: through q_{n-2}, q_{n-1}, q_n (``discretize``'s G2; at rest before the start, so
    q_{-1} = q_0 = 0):

        xp = Phi x + (G0 - G1 - 2 G2) q_{n-1} + G2 q_{n-2},   x_new = xp + (G1 + G2) q_n.

    The Euler-Bernoulli end steps its rational part quadratically: with a fit exact to 1e-5 its
    stepped response converges as h^2 instead of about h^1.5 (docs/end.md, "Stepping the rational
    part"); the point port keeps the linear step, which measured closer to its yardstick.

    ``predict`` gives (xp, C xp) with its sums taken left to right, as the
    native FMU's C loops take them (so both agree bit for bit with any BLAS);
    ``commit`` stores x_new. Composed by the Euler-Bernoulli point port (p = 1)
    and end (p = 2)."""

    def __init__(self, ss, h: float, *, quadratic: bool = False):
        d = discretize(ss.A, ss.B, h, quadratic=quadratic)
        self.n, self.p, self.quadratic = ss.A.shape[0], ss.B.shape[1], bool(quadratic)
        self.Phi, self.C = d.Phi, np.atleast_2d(ss.C)
        if quadratic:
            self.G_prev, self.G_prev2, self.G_new = d.G0 - d.G1 - 2.0 * d.G2, d.G2, d.G1 + d.G2
        else:
            self.G_prev, self.G_prev2, self.G_new = d.G0 - d.G1, np.zeros_like(d.G1), d.G1
        self.CG_new = self.C @ self.G_new  # p x p: the step end's q in y
        # xp = K [x; q_{n-1}(; q_{n-2})]
        self.K = np.hstack([d.Phi, self.G_prev, self.G_prev2] if quadratic else [d.Phi, self.G_prev])
        self._kbuf, self._cbuf = np.empty_like(self.K), np.empty_like(self.C)
        self._xq = np.zeros(self.K.shape[1])
        self.reset()

    def reset(self) -> None:
        self.x = np.zeros(self.n)

    def predict(self, q_prev, q_prev2=0.0):
        """(xp, C xp) for the step from q_{n-1} = ``q_prev`` (a float or p values); ``q_prev2`` =
        q_{n-2} (used by the quadratic step only)."""
        xq, n, p = self._xq, self.n, self.p
        xq[:n] = self.x
        xq[n:n + p] = q_prev
        if self.quadratic:
            xq[n + p:] = q_prev2
        kb, cb = self._kbuf, self._cbuf  # scratch: no allocation per step but the returned xp
        np.add.accumulate(np.multiply(self.K, xq, out=kb), axis=1, out=kb)
        xp = kb[:, -1].copy()
        y = np.add.accumulate(np.multiply(self.C, xp, out=cb), axis=1, out=cb)[:, -1]
        return xp, y

    def commit(self, xp, q) -> None:
        """Store x_new = xp + G_new q (xp is taken over; G_new q summed left to right, as the native
        FMU's C)."""
        if self.p == 1:
            xp += self.G_new[:, 0] * q
        else:
            q = np.atleast_1d(q)
            xp += np.add.accumulate(self.G_new * q, axis=1)[:, -1]
        self.x = xp

    def export(self) -> dict:
        """For the C export: Phi, the columns of q_{n-1} (G_prev), q_{n-2} (G_prev2; zeros for the
        linear step) and q_n (G_new), C and C G_new."""
        return {"Phi": self.Phi.copy(), "G_prev": self.G_prev.copy(), "G_prev2": self.G_prev2.copy(),
                "G_new": self.G_new.copy(), "C": self.C.copy(), "CG_new": self.CG_new.copy(),
                "quadratic": self.quadratic}


def backward_velocity(q, q1, q2, h: float, n_steps: int, bdf2: bool = True):
    """The rate at the step end from the last values (q_n, q_{n-1}, q_{n-2}):
    BDF2 (3 q_n - 4 q_{n-1} + q_{n-2}) / (2 h) from the second step on (with
    ``bdf2``), else the backward difference (q_n - q_{n-1}) / h."""
    if bdf2 and n_steps >= 1:
        return (3.0 * q - 4.0 * q1 + q2) / (2.0 * h)
    return (q - q1) / h
