"""The infinite Timoshenko beam as a time-stepped port: K(s) = d s + P(s)/Q(s).

The boundary holds the realised rational model of the point stiffness, an
optional support spring at the port, and the time-stepping state. Two
causalities:

* ``"admittance"``: the load at the port (force F [N] or moment M [N m]) is the
  input, the port displacement w [m] and velocity v [m/s] (rotation phi [rad]
  and rate [rad/s]) are outputs. With a support spring k the port equation is
  k w + K(s) w = F (docs/theory.md, "port equation").
* ``"impedance"``: the port displacement and velocity are inputs, the load the
  beam (plus spring) exerts is the output, F = k w + K(s) w.

P/Q is realised either by the paper's continued-fraction splitting
(``realization="splitting"``) or by a real modal (pole/residue) state space
(``realization="state-space"``, default). Both give the same transfer
function; the state space is better conditioned for high orders. Time
stepping is the exact discretisation of ``stepping``.

Inputs over a step: ``step(u)`` holds u constant over the step (zero-order
hold, right for the paper's rectangular pulse), ``step(u, u_end)`` ramps it
linearly from u to u_end (first-order hold). The impedance port drives the
internal variables with w linear from the previous step's w.

One step kernel does every step (``step``, ``run``): ``stepping.StepKernel``,
a single matrix-vector product [z_new; 0; 0; c . z_new] = K [z; u0; u1 - u0]
with c the output row (admittance: c . z = k w + C x, so v = (u1 - c . z) / d;
impedance: C x). ``kernel`` exposes it (the native FMU exports it). The
admittance port steps its system in the real modal form (state [w; modes],
``StepKernel(modal=True)``): the same response to rounding, with a kernel of
about 5 n nonzeros instead of n^2.
"""
from __future__ import annotations

import warnings

import numpy as np

from ..beam import Beam
from ..checks import check_choice, check_real, dof_quantities
from ..exceptions import FitError, InputError, ParameterError
from ..rational import RationalFit, fit_paper, fit_stiffness
from ..realization import StateSpace, split_continued_fraction
from ..stepping import StepKernel
from .common import check_causality, check_fit_step, check_loads, check_step, check_step_change, spring_of

__all__ = ["TimoshenkoBoundary", "REALIZATIONS"]

from ..checks import REALIZATIONS  # noqa: E402  (defined with the other choices)


class TimoshenkoBoundary:
    """Time-stepped infinite Timoshenko beam at a port, K(s) = d s + P/Q.

    Parameters
    ----------
    fit : RationalFit
        Rational model of the stiffness with a dashpot asymptote (alpha = 1).
    h : float
        Time step [s], > 0; must be the fit's if the fit's grid was cut at pi/h.
    causality : {"admittance", "impedance"}
    spring : float or None
        Support spring at the port [N/m] (force DOF) or [N m/rad] (moment
        DOF), >= 0, in the port equation. None (default): the spring the fit
        was made for (``fit.report["spring"]``, 0 if it has none); another
        value than the fit's is refused.
    realization : {"state-space", "splitting"}
        How P/Q is realised: a real modal (pole/residue) state space
        (default), or the paper's continued fraction (Eq. 59). If the
        continued fraction does not exist or is ill conditioned (it does not
        reproduce P/Q to 1e-8), the state space is used and a RuntimeWarning
        says so; ``self.realization`` tells which one is in use.
    """

    def __init__(self, fit: RationalFit, *, h: float, causality: str = "admittance",
                 spring: float | None = None, realization: str = "state-space"):
        if not isinstance(fit, RationalFit):
            raise ParameterError(f"fit must be a RationalFit; received {type(fit).__name__}")
        if fit.alpha != 1.0:
            raise ParameterError(
                "TimoshenkoBoundary needs a dashpot asymptote (alpha = 1); "
                f"the fit has alpha = {fit.alpha}"
            )
        if fit.shift != 0:
            raise ParameterError(f"TimoshenkoBoundary needs an unshifted asymptote; the fit has shift {fit.shift!r}")
        self.causality = check_causality(causality)
        self._admittance = self.causality == "admittance"
        self.realization = check_choice("realization", realization, REALIZATIONS)
        self.spring = spring_of(fit, spring, fit.dof)
        self.h = check_step(h)
        check_fit_step(fit, self.h)
        self.fit = fit
        self.dof = fit.dof
        self._q = dof_quantities(fit.dof)
        self.d = float(fit.c_inf)
        self.splitting = None
        self.internal = self._realize(fit)
        ss = self.internal
        n = ss.order
        if causality == "admittance":
            # z = [w, x]: d w' = F - k w - C x ;  x' = A x + B w
            A = np.zeros((n + 1, n + 1))
            A[0, 0] = -self.spring / self.d
            A[0, 1:] = -ss.C[0] / self.d
            A[1:, 0] = ss.B[:, 0]
            A[1:, 1:] = ss.A
            B = np.zeros((n + 1, 1))
            B[0, 0] = 1.0 / self.d
            self._A, self._B = A, B
            self._c_out = np.concatenate([[self.spring], ss.C[0]])
        else:
            self._A, self._B = ss.A, ss.B
            self._c_out = ss.C[0].copy()
        self._set_discretization(self.h)
        self.reset()

    def _realize(self, fit) -> StateSpace:
        """The state space of P/Q: the splitting's if asked and accurate, else the modal one."""
        if self.realization == "splitting":
            try:
                sp = split_continued_fraction(fit.P, fit.Q)
                s_chk = 1j * np.geomspace(1.0, 1e6, 61) + 1.0
                if not np.allclose(sp.rational(s_chk), fit.rational(s_chk), rtol=1e-8,
                                   atol=1e-8 * np.max(np.abs(fit.rational(s_chk)))):
                    raise FitError("the continued fraction does not reproduce P/Q to 1e-8")
                self.splitting = sp
                return StateSpace.from_splitting(sp)
            except FitError as exc:
                warnings.warn(f"continued-fraction splitting not used ({exc}); "
                              "using the state-space realisation", RuntimeWarning, stacklevel=3)
                self.realization = "state-space"
        return fit.state_space()

    def _set_discretization(self, h):
        # the admittance port in its modal form (state [w; modes]: a sparse kernel, docs/fits.md)
        self._kernel = StepKernel(self._A, self._B, self._c_out, h, modal=self._admittance)
        self._advance_kernel = self._kernel.advance
        self._K = self._kernel.matrix
        self._n = self._kernel.m

    @property
    def kernel(self) -> np.ndarray:
        """The step kernel K, shape (n + 3, n + 2): [z_new; 0; 0; c . z_new] =
        K [z; u0; u1 - u0] (``stepping.StepKernel``); a copy."""
        return self._K.copy()

    @property
    def held_input_kernel(self) -> np.ndarray:
        """K for a held input (u1 = u0), shape (n + 2, n + 1): rows z_new, a
        free row, c . z_new; columns z, u0 (the native FMU's admittance step)."""
        n = self._n
        return self._K[np.r_[0:n + 1, n + 2]][:, :n + 1].copy()

    @property
    def matrices(self) -> tuple:
        """(Phi, G0, G1, C) of the exact discretisation of the kernel's state and its output row."""
        e = self._kernel.export()
        return e["Phi"], e["G0"][:, 0], e["G1"][:, 0], self._kernel.c_state[0].copy()

    def export(self) -> dict:
        """What the C export needs (``fmu.native``), by name: the causality, the
        state count n, the dashpot d, the spring, h, the exact discretisation
        (Phi, G0, G1) with the output row C and, for the admittance, the held-
        input kernel."""
        Phi, G0, G1, C = self.matrices
        out = {"model": "timoshenko", "causality": self.causality, "n": self.n_states, "d": self.d,
               "spring": self.spring, "h": self.h, "Phi": Phi, "G0": G0, "G1": G1, "C": C}
        if self._admittance:
            out["held_input_kernel"] = self.held_input_kernel
        return out

    # ------------------------------------------------------------------ build
    @classmethod
    def from_beam(cls, beam: Beam, *, dof: str = "force", h: float, causality: str = "admittance",
                  spring: float = 0.0, realization: str = "state-space", method: str = "vf",
                  order="auto", **fit_options):
        """Fit (``fit_stiffness``: by default vector fitting, stable, passive,
        statically exact, error-controlled order; ``method="paper"`` for the
        paper's Levy fit with its defaults) and build the boundary. The fit is
        made for the given support ``spring`` and step ``h``; ``fit_options``
        go to the fit."""
        if method == "paper":
            fit = fit_paper(beam, dof=dof, order=order, **fit_options)
        else:
            fit = fit_stiffness(beam, model="timoshenko", dof=dof, method=method, order=order,
                                spring=spring, h=h, **fit_options)
        return cls(fit, h=h, causality=causality, spring=spring, realization=realization)

    # ------------------------------------------------------------------ state
    @property
    def n_states(self) -> int:
        return self._n

    @property
    def _z(self):
        """The state vector (a view into the kernel's current buffer)."""
        return self._kernel.z

    def reset(self) -> None:
        """Return to rest: zero state, t = 0."""
        self._kernel.reset()
        self._u_prev = 0.0  # impedance: w at the last step end
        self._out = (0.0, 0.0)
        self.n_steps = 0

    @property
    def t(self) -> float:
        """Time since the last reset [s]."""
        return self.n_steps * self.h

    def set_step(self, h: float) -> None:
        """Change the time step (re-discretises); allowed only at rest (after ``reset``)."""
        h = check_step_change(self, h)
        check_fit_step(self.fit, h)
        self._set_discretization(h)
        self.h = h

    def get_state(self) -> dict:
        """A copy of the full state (restoring it continues bit-identically)."""
        return {"z": self._z.copy(), "u_prev": self._u_prev, "out": self._out,
                "n_steps": self.n_steps, "n_states": self.n_states}

    def set_state(self, state: dict) -> None:
        """Restore a state from ``get_state``; the boundary is unchanged on error."""
        try:
            z = np.array(state["z"], dtype=float)
            n_states = int(state["n_states"])
            u_prev = float(state["u_prev"])
            out = tuple(float(v) for v in state["out"])
            n_steps = int(state["n_steps"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a boundary state: {exc}") from None
        if n_states != self.n_states or z.shape != (self.n_states,):
            raise InputError(
                f"state has {z.shape} internal variables; this boundary has {self.n_states}"
            )
        if not np.all(np.isfinite(z)):
            raise InputError("state contains non-finite values")
        self._z[:] = z
        self._u_prev, self._out, self.n_steps = u_prev, out, n_steps

    # ---------------------------------------------------------------- stepping
    def _advance(self, u0: float, du: float) -> np.ndarray:
        """One kernel step; returns its buffer [z_new; 0; 0; c . z_new]."""
        self.n_steps += 1
        return self._advance_kernel(u0, du)

    def _load(self, value, end=False) -> float:
        if type(value) is not float or value - value != 0.0:  # not a finite float: full check
            q = self._q
            value = check_real(q.load + (" at step end" if end else ""), value, q.load_unit, error=InputError)
        return value

    def step(self, *args):
        """Advance one step h.

        Admittance: ``step(F)`` (F held over the step) or ``step(F, F_end)``
        (F ramped linearly); F [N] or M [N m]. Returns (w, v) at the step end:
        displacement [m] and velocity [m/s] (rotation [rad], rate [rad/s]);
        v is the velocity just before the end, with the input value there.

        Impedance: ``step(w_end, v_end)`` with the port displacement [m] and
        velocity [m/s] at the step end; w is taken linear over the step from
        the previous step's value. Returns the port load F [N] (or M [N m]).

        Non-finite inputs raise InputError and leave the state unchanged.
        """
        if self._admittance:
            n = len(args)
            if n == 1:
                u0 = u1 = args[0]
                if type(u0) is not float or u0 - u0 != 0.0:  # not a finite float: full check
                    u0 = u1 = self._load(u0)
            elif n == 2:
                u0, u1 = self._load(args[0]), self._load(args[1], end=True)
            else:
                raise InputError("admittance step takes (F) or (F, F_end)")
            b = self._advance(u0, u1 - u0)
            self._out = (b.item(0), (u1 - b.item(-1)) / self.d)
            return self._out
        if len(args) != 2:
            raise InputError("impedance step takes (w_end, v_end)")
        q = self._q
        w1 = check_real(q.disp, args[0], q.disp_unit, error=InputError)
        v1 = check_real(q.rate, args[1], q.rate_unit, error=InputError)
        b = self._advance(self._u_prev, w1 - self._u_prev)
        F = self.spring * w1 + self.d * v1 + float(b[-1])
        self._u_prev = w1
        self._out = (F, 0.0)
        return F

    def run(self, loads, loads_end=None) -> np.ndarray:
        """Admittance: step through ``loads`` (shape (n,), held per step, or
        ramped to ``loads_end``) and return the port displacement after each
        step, shape (n,) [m] (or [rad])."""
        if self.causality != "admittance":
            raise ParameterError("run() is for the admittance causality; use step() for impedance")
        u, ue = check_loads(loads, loads_end, self._q.load_unit)
        advance = self._advance
        out = np.array([advance(u0, du).item(0) for u0, du in zip(u.tolist(), (ue - u).tolist())])
        if u.size:
            k = self._kernel
            self._out = (float(k.z[0]), (float(ue[-1]) - float(k.y[0])) / self.d)
        return out

    def transfer(self, s) -> np.ndarray:
        """The realised stiffness spring + d s + C (sI - A)^{-1} B at complex s."""
        s = np.asarray(s, dtype=complex)
        return self.spring + self.d * s + self.internal.transfer(s)


