"""The held-load correction of the Euler-Bernoulli admittance ports (docs/theory.md, "Held loads from
the first step").

The convolution quadrature collocates the port equation at the step end and reads the loads as point
values there. A load held over each step (what an FMU master and ``port_response`` give) jumps at the
step starts, and the quadrature's response to such a jump is, to leading order, the exact one delayed
by half a step (the step response's error is -(h/2) w'(t), relative h / 2t: 2.5e-2 at the end of a
pulse of 20 steps), plus a start transient of 28 % at the first step. The correction makes the
output that of the held load:

    q_out,n = (3 q_n - q_{n-1}) / 2 + sum_{m=1}^{N_HELD} delta_m dF_{n-m+1},

with q the quadrature's own sequence (its state is not changed), the half-step advance first, and
dF_k the jump of the held load at the start of step k. delta_m (p x p) is the remainder for a unit
jump m steps back: the exact step response of the fractional asymptote's admittance (c (s + a)^nu,
or the end's 2 x 2 S_inf(s + a)) minus its advanced quadrature response, computed here once per port;
it decays like m^-2 relative to the response (1.6e-5 at m = 64), so a window of N_HELD jumps is
exact for the asymptote to that level. The rational part and the springs are smooth at the jump
(the asymptote dominates the first microseconds), so the same delta serves the whole port. The rate
output is the BDF2 difference of q_out; ramped loads (a first-order hold, the point values the
quadrature reads) take no correction.
"""
from __future__ import annotations

import numpy as np
from scipy.special import gamma, gammainc

from ..exceptions import InputError
from ..fractional import FractionalDerivative

__all__ = ["N_HELD", "HeldLoadCorrection", "asymptote_step_response", "point_delta", "end_delta"]

#: jumps of the held load the correction remembers (delta_m beyond: < 1.6e-5 of the response)
N_HELD = 64


def asymptote_step_response(beta: float, a: float, t) -> np.ndarray:
    """The step response of (s + a)^-beta at times t >= 0: t^beta / Gamma(beta + 1), or
    a^-beta P(beta, a t) (the regularised lower incomplete gamma function) for a > 0."""
    t = np.asarray(t, dtype=float)
    if a == 0:
        return t**beta / gamma(beta + 1.0)
    return gammainc(beta, a * t) / a**beta


def _quadrature_step(matrix, history, ops, u, n):
    """q_1..q_n of the asymptote-only port under the unit held load u (collocated, as the ports)."""
    out = np.zeros((n + 1, u.size))
    for k in range(1, n + 1):
        q = np.linalg.solve(matrix(ops), u - history(ops))
        for D, value in _ops_values(ops, q):
            D.push(float(value))
        out[k] = q
    return out


def _ops_values(ops, q):
    """(operator, the value it differentiates): w for the point port's one operator, and the end's
    (D^3/2 w, D^1 w, D^1 phi, D^1/2 phi)."""
    if len(ops) == 1:
        return ((ops[0], q[0]),)
    return tuple(zip(ops, (q[0], q[0], q[1], q[1])))


def _delta(exact, discrete):
    """delta_m = exact - advanced discrete, m = 0..N_HELD (delta_0 = 0)."""
    adv = discrete.copy()
    adv[1:] = 0.5 * (3.0 * discrete[1:] - discrete[:-1])
    return exact - adv


def point_delta(c: float, nu: float, a: float, h: float, scheme: str = "bdf2") -> np.ndarray:
    """delta (N_HELD + 1, 1, 1) of a point port's asymptote c (s + a)^nu at step h [s]."""
    ops = [FractionalDerivative(nu, h, scheme=scheme, history="full", shift=a)]
    disc = _quadrature_step(lambda o: np.array([[c * o[0].implicit_coefficient()]]),
                            lambda o: np.array([c * o[0].history_term()]), ops, np.ones(1), N_HELD)
    exact = asymptote_step_response(nu, a, h * np.arange(N_HELD + 1)) / c
    return _delta(exact[:, None, None], disc[:, :, None])


def end_delta(c, a: float, h: float) -> np.ndarray:
    """delta (N_HELD + 1, 2, 2) of the Euler-Bernoulli end's asymptote c o (s + a)^[[3/2, 1], [1, 1/2]]
    (its inverse has the entries c22/det (s + a)^-3/2, -c12/det (s + a)^-1, c11/det (s + a)^-1/2, det =
    c11 c22 - c12^2): column j for a unit held F (j = 0) or M (j = 1)."""
    c = np.asarray(c, dtype=float)

    def matrix(o):
        return np.array([[c[0, 0] * o[0].implicit_coefficient(), c[0, 1] * o[2].implicit_coefficient()],
                         [c[0, 1] * o[1].implicit_coefficient(), c[1, 1] * o[3].implicit_coefficient()]])

    def history(o):
        return np.array([c[0, 0] * o[0].history_term() + c[0, 1] * o[2].history_term(),
                         c[0, 1] * o[1].history_term() + c[1, 1] * o[3].history_term()])

    disc = np.zeros((N_HELD + 1, 2, 2))
    for j in range(2):
        ops = [FractionalDerivative(nu, h, history="full", shift=a) for nu in (1.5, 1.0, 1.0, 0.5)]
        disc[:, :, j] = _quadrature_step(matrix, history, ops, np.eye(2)[j], N_HELD)
    t = h * np.arange(N_HELD + 1)
    det = c[0, 0] * c[1, 1] - c[0, 1] ** 2
    exact = np.zeros_like(disc)
    exact[:, 0, 0] = c[1, 1] / det * asymptote_step_response(1.5, a, t)
    exact[:, 0, 1] = exact[:, 1, 0] = -c[0, 1] / det * asymptote_step_response(1.0, a, t)
    exact[:, 1, 1] = c[0, 0] / det * asymptote_step_response(0.5, a, t)
    return _delta(exact, disc)


class HeldLoadCorrection:
    """The output correction of one admittance port with p inputs (module docstring): ``output(q, u)``
    after each held step gives (q_out, rate) from the quadrature's q and the held load u; its state
    (the last N_HELD jumps, the last load, the last raw q, the last two outputs) is part of the port's.

    Parameters
    ----------
    delta : ndarray, shape (N_HELD + 1, p, p)
    h : float
        Step [s] (the rate's BDF2 difference).
    """

    def __init__(self, delta, h: float):
        self.delta = np.asarray(delta, dtype=float)
        self.p = self.delta.shape[1]
        self.h = float(h)
        # the window's products as one matrix: out += Dm @ dF_window (newest first), Dm[:, m-1 block] = delta_m
        self._Dm = np.concatenate([self.delta[m] for m in range(1, N_HELD + 1)], axis=1)  # p x (p N_HELD)
        self._buf = np.empty_like(self._Dm)  # the products of the window (scratch)
        self.reset()

    def reset(self) -> None:
        self.jumps = np.zeros(N_HELD * self.p)  # dF of the last N_HELD steps, newest first
        self.u_prev = np.zeros(self.p)
        self.q_prev = np.zeros(self.p)  # the quadrature's q_{n-1}
        self.out = np.zeros((2, self.p))  # the outputs q_out,{n-2}, q_out,{n-1}
        self.n = 0

    def output(self, q, u) -> tuple:
        """(q_out, rate) after a step with the held load u (p values) that gave the quadrature's q."""
        q = np.array(q, dtype=float, ndmin=1)
        u = np.array(u, dtype=float, ndmin=1)
        p, j, buf = self.p, self.jumps, self._buf
        j[p:] = j[:-p]  # (numpy copies overlapping slices as memmove does)
        np.subtract(u, self.u_prev, out=j[:p])
        np.multiply(self._Dm, j, out=buf)
        corr = np.add.accumulate(buf, axis=1, out=buf)[:, -1]  # (left to right, as the C loop)
        out = (0.5 * (3.0 * q - self.q_prev)) + corr
        o = self.out
        if self.n >= 1:
            rate = (3.0 * out - 4.0 * o[1] + o[0]) / (2.0 * self.h)
        else:
            rate = (out - o[1]) / self.h
        self.u_prev, self.q_prev = u, q
        o[0] = o[1]
        o[1] = out
        self.n += 1
        return out, rate

    def get_state(self) -> dict:
        return {"jumps": self.jumps.copy(), "u_prev": self.u_prev.copy(), "q_prev": self.q_prev.copy(),
                "out": self.out.copy(), "n": self.n}

    def set_state(self, st: dict) -> None:
        try:
            parts = [np.array(st[k], dtype=float) for k in ("jumps", "u_prev", "q_prev", "out")]
            n = int(st["n"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a held-load correction state: {exc}") from None
        shapes = [(N_HELD * self.p,), (self.p,), (self.p,), (2, self.p)]
        if [x.shape for x in parts] != shapes or not all(np.all(np.isfinite(x)) for x in parts) or n < 0:
            raise InputError("the held-load correction state has the wrong size or is not finite")
        self.jumps, self.u_prev, self.q_prev, self.out = parts
        self.n = n

    def export(self) -> dict:
        """For the C export: the window's matrix Dm (p x p N_HELD, row-major) and N_HELD."""
        return {"Dm": self._Dm.copy(), "n_held": N_HELD, "p": self.p}
