"""Boundary objects: the infinite beam as a time-stepped port.

Stage 6 of the pipeline. A boundary holds the realised rational model of the
infinite beam's point stiffness, an optional support spring at the port, and
the time-stepping state. Two causalities:

* ``"admittance"``: the load at the port (force F [N] or moment M [N m]) is the
  input, the port displacement w [m] and velocity v [m/s] (rotation phi [rad]
  and rate [rad/s]) are outputs. With a support spring k the port equation is
  Eq. (81): k w + K(s) w = F.
* ``"impedance"``: the port displacement and velocity are inputs, the load the
  beam (plus spring) exerts is the output, F = k w + K(s) w.

Timoshenko beam: K(s) = d s + P(s)/Q(s) (Eq. 61), realised either by the
paper's continued-fraction splitting (``realization="splitting"``, the
tridiagonal A z + B z' = r of Eq. 59/61) or by a real modal (pole/residue) state space
(``realization="state-space"``). Both give the same transfer function; the
splitting is the paper's form, the state space is better conditioned for high
orders. Time stepping is the exact discretisation of ``stepping``.

Inputs over a step: ``step(u)`` holds u constant over the step (zero-order
hold, right for the paper's rectangular pulse), ``step(u, u_end)`` ramps it
linearly from u to u_end (first-order hold). The impedance port drives the
internal variables with w interpolated linearly from the previous step's w.
"""
from __future__ import annotations

import numpy as np

from .beam import Beam
from .exceptions import InputError, ParameterError, check_real
from .exceptions import FitError
from .fitting import RationalFit, fit_stiffness
from .realization import StateSpace, split_continued_fraction
from .stepping import discretize

__all__ = ["TimoshenkoBoundary", "EulerBernoulliBoundary", "CAUSALITIES"]

CAUSALITIES = ("admittance", "impedance")
REALIZATIONS = ("splitting", "state-space")


def _check_step_change(boundary, h):
    """A valid new step h [s], allowed only while the boundary is at rest."""
    h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
    if boundary.n_steps != 0:
        raise InputError(
            f"time step h [s] cannot change mid-run (from {boundary.h!r} to {h!r} after "
            f"{boundary.n_steps} steps): call reset() first")
    return h


def _check_input(name, value, unit):
    """A finite real input (check_real has the fast path for floats)."""
    return check_real(name, value, unit, error=InputError)


class TimoshenkoBoundary:
    """Time-stepped infinite Timoshenko beam at a port, K(s) = d s + P/Q.

    Parameters
    ----------
    fit : RationalFit
        Rational model of the stiffness with a dashpot asymptote (alpha = 1).
    h : float
        Time step [s], > 0.
    causality : {"admittance", "impedance"}
    spring : float
        Support spring at the port [N/m] (force DOF) or [N m/rad] (moment
        DOF), >= 0. Included in the port equation (Eq. 81).
    realization : {"state-space", "splitting"}
        How P/Q is realised: a real modal (pole/residue) state space
        (default), or the paper's continued fraction (Eq. 59). If the
        continued fraction does not exist or is ill conditioned (it does not
        reproduce P/Q to 1e-8), the state space is used and a RuntimeWarning
        says so; ``self.realization`` tells which one is in use.
    """

    def __init__(self, fit: RationalFit, *, h: float, causality: str = "admittance",
                 spring: float = 0.0, realization: str = "state-space"):
        if not isinstance(fit, RationalFit):
            raise ParameterError(f"fit must be a RationalFit; received {type(fit).__name__}")
        if fit.alpha != 1.0:
            raise ParameterError(
                "TimoshenkoBoundary needs a dashpot asymptote (alpha = 1); "
                f"the fit has alpha = {fit.alpha}"
            )
        if fit.shift != 0:
            raise ParameterError(f"TimoshenkoBoundary needs an unshifted asymptote; the fit has shift {fit.shift!r}")
        if causality not in CAUSALITIES:
            raise ParameterError(f"causality must be one of {CAUSALITIES}; received {causality!r}")
        if realization not in REALIZATIONS:
            raise ParameterError(f"realization must be one of {REALIZATIONS}; received {realization!r}")
        unit = "N/m" if fit.dof == "force" else "N m/rad"
        self.spring = check_real("support spring k", spring, unit, low=0.0)
        self.h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
        self.fit = fit
        self.causality = causality
        self.realization = realization
        self.dof = fit.dof
        self.d = float(fit.c_inf)
        self.splitting = None
        if realization == "splitting":
            try:
                sp = split_continued_fraction(fit.P, fit.Q)
                s_chk = 1j * np.geomspace(1.0, 1e6, 61) + 1.0
                if not np.allclose(sp.rational(s_chk), fit.rational(s_chk), rtol=1e-8,
                                   atol=1e-8 * np.max(np.abs(fit.rational(s_chk)))):
                    raise FitError("the continued fraction does not reproduce P/Q to 1e-8")
                self.splitting = sp
                self.internal = StateSpace.from_splitting(sp)
            except FitError as exc:
                import warnings

                warnings.warn(f"continued-fraction splitting not used ({exc}); "
                              "using the state-space realisation", RuntimeWarning, stacklevel=2)
                self.realization = realization = "state-space"
        if realization == "state-space":
            if fit.pole_residue is not None:
                self.internal = StateSpace.from_pole_residue(*fit.pole_residue)
            else:
                self.internal = StateSpace.from_rational(fit.P, fit.Q)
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
        else:
            self._A, self._B = ss.A, ss.B
        self._C = ss.C[0]
        self._set_discretization(self.h)
        self.reset()

    def _set_discretization(self, h):
        self._disc = discretize(self._A, self._B, h)
        self._Phi = self._disc.Phi
        self._G0 = self._disc.G0[:, 0]
        self._G1 = self._disc.G1[:, 0]
        n = self._Phi.shape[0]
        # held-input step in one product into a second buffer:
        # [z_new; 0; c_v . z_new] = M @ [z; u], with c_v . z = k w + C x
        # (admittance: v = (u - c_v . z) / d); row n stays free for the next u
        M = np.zeros((n + 2, n + 1))
        M[:n, :n] = self._Phi
        M[:n, n] = self._G0
        if self.causality == "admittance":
            cv = np.concatenate([[self.spring], self._C])
            M[n + 1, :] = cv @ M[:n, :]
        self._M_zoh = M

    # ------------------------------------------------------------------ build
    @classmethod
    def from_beam(cls, beam: Beam, *, dof: str = "force", h: float, causality: str = "admittance",
                  spring: float = 0.0, realization: str = "state-space", method: str = "vf",
                  order="auto", **fit_options):
        """Fit (``fit_stiffness``: by default vector fitting, stable, passive,
        statically exact, error-controlled order; ``method="paper"`` for the
        paper's Levy fit) and build the boundary. The fit is weighted for the
        given support ``spring``; ``fit_options`` go to ``fit_stiffness``."""
        if method == "paper":
            from .fitting import fit_paper

            fit = fit_paper(beam, dof=dof, order=8 if order == "auto" else order,
                            p0_zero=fit_options.pop("p0_zero", beam.b == 0), **fit_options)
        else:
            fit = fit_stiffness(beam, model="timoshenko", dof=dof, method=method, order=order,
                                spring=spring, h=h, **fit_options)
        return cls(fit, h=h, causality=causality, spring=spring, realization=realization)

    # ------------------------------------------------------------------ state
    @property
    def n_states(self) -> int:
        return self._A.shape[0]

    @property
    def _z(self):
        """The state vector (a view into the current buffer)."""
        return self._bufs[self._cur][: self._A.shape[0]]

    def reset(self) -> None:
        """Return to rest: zero state, t = 0."""
        n = self.n_states
        self._bufs = (np.zeros(n + 2), np.zeros(n + 2))  # [z; u; c_v . z], double-buffered
        self._ins = (self._bufs[0][:-1], self._bufs[1][:-1])  # [z; u] views, made once
        self._cur = 0
        self._u_prev = 0.0  # impedance: w at the last step end
        self._out = (0.0, 0.0)
        self.n_steps = 0

    @property
    def t(self) -> float:
        """Time since the last reset [s]."""
        return self.n_steps * self.h

    def set_step(self, h: float) -> None:
        """Change the time step (re-discretises); allowed only at rest (after ``reset``)."""
        h = _check_step_change(self, h)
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
        if self.causality == "admittance":
            if len(args) not in (1, 2):
                raise InputError("admittance step takes (F) or (F, F_end)")
            u0 = args[0]
            if type(u0) is not float or u0 - u0 != 0.0:  # not a finite float: full check
                name, unit = ("force F", "N") if self.dof == "force" else ("moment M", "N m")
                u0 = _check_input(name, u0, unit)
            if len(args) == 1:  # held input: one matrix-vector product
                cur = self._cur
                b = self._bufs[1 - cur]
                self._bufs[cur][-2] = u0
                self._M_zoh.dot(self._ins[cur], out=b)  # ndarray.dot: far less call overhead than matmul
                self._cur = 1 - cur
                self._out = (float(b[0]), (u0 - float(b[-1])) / self.d)
                self.n_steps += 1
                return self._out
            name, unit = ("force F", "N") if self.dof == "force" else ("moment M", "N m")
            u1 = _check_input(name + " at step end", args[1], unit)
            z = self._Phi @ self._z + self._G0 * u0 + self._G1 * (u1 - u0)
            v = (u1 - self.spring * z[0] - self._C @ z[1:]) / self.d
            self._z[:] = z
            self._out = (float(z[0]), float(v))
            self.n_steps += 1
            return self._out
        if len(args) != 2:
            raise InputError("impedance step takes (w_end, v_end)")
        un = ("displacement w", "m", "velocity v", "m/s") if self.dof == "force" else \
            ("rotation phi", "rad", "rotation rate phi_dot", "rad/s")
        w1 = _check_input(un[0], args[0], un[1])
        v1 = _check_input(un[2], args[1], un[3])
        x = self._Phi @ self._z + self._G0 * self._u_prev + self._G1 * (w1 - self._u_prev)
        F = self.spring * w1 + self.d * v1 + float(self._C @ x)
        self._z[:] = x
        self._u_prev = w1
        self._out = (F, 0.0)
        self.n_steps += 1
        return F

    def run(self, loads, loads_end=None) -> np.ndarray:
        """Admittance: step through ``loads`` (shape (n,), held per step, or
        ramped to ``loads_end``) and return the port displacement after each
        step, shape (n,) [m] (or [rad])."""
        if self.causality != "admittance":
            raise ParameterError("run() is for the admittance causality; use step() for impedance")
        u = np.asarray(loads, dtype=float)
        ue = u if loads_end is None else np.asarray(loads_end, dtype=float)
        if u.shape != ue.shape or u.ndim != 1:
            raise InputError("loads and loads_end must be 1-D arrays of equal length")
        if not (np.all(np.isfinite(u)) and np.all(np.isfinite(ue))):
            raise InputError("loads [N] must be finite")
        Phi, G0, G1 = self._Phi, self._G0, self._G1
        z = self._z.copy()
        out = np.empty(u.size)
        for i in range(u.size):
            z = Phi @ z + G0 * u[i] + G1 * (ue[i] - u[i])
            out[i] = z[0]
        v = (ue[-1] - self.spring * z[0] - self._C @ z[1:]) / self.d if u.size else 0.0
        self._z[:] = z
        if u.size:
            self._out = (float(z[0]), float(v))
        self.n_steps += u.size
        return out

    def transfer(self, s) -> np.ndarray:
        """The realised stiffness spring + d s + C (sI - A)^{-1} B at complex s."""
        s = np.asarray(s, dtype=complex)
        return self.spring + self.d * s + self.internal.transfer(s)


class EulerBernoulliBoundary:
    """Time-stepped infinite Euler-Bernoulli beam at a port (Eqs. 72-76).

    K(s) = c s^nu + P(s)/Q(s): the fractional asymptote (nu = 3/2 for the
    force DOF, 1/2 for the moment DOF, c from Eqs. 43, 44) as a
    Riemann-Liouville derivative with zero initial history, plus, for b > 0,
    the rational part of K - c s^nu (Eq. 72; default ``fit_stiffness`` with
    ``model="euler-bernoulli"``: stable, passive, K_fit(0) = K(0)). For b = 0
    the fractional term is exact (Eq. 76).

    The port equation is collocated at the step end and solved for the
    current value (implicit, stable for any h): admittance
    (k + c D^nu + P/Q) w_n = F_n; impedance F_n = (k + c D^nu + P/Q) w_n.
    The rational part is advanced exactly with w linear over each step.

    Parameters
    ----------
    beam : Beam
    h : float
        Time step [s], > 0 (change it only at rest: ``set_step``).
    dof : {"force", "moment"}
    causality : {"admittance", "impedance"}
    spring : float
        Support spring at the port [N/m] or [N m/rad], >= 0.
    scheme : {"bdf2", "gl"}
        Convolution quadrature: BDF2 (second order, default) or
        Gruenwald-Letnikov (first order).
    history : {"full", "fast"}
        Exact full history (reference) or sum-of-exponentials fast history
        (fixed memory, streaming).
    history_tol : float
        Relative tolerance of the fast history's weights, in (0, 1e-2].
    fit : RationalFit, optional
        Rational part for b > 0 (default: ``fit_stiffness`` for this beam,
        weighted for ``spring``); ``fit_options`` go to it.
    correction : "default", None, "linear" or float
        Starting correction of the fractional quadrature (see
        ``FractionalDerivative``); default: "linear" for the impedance port
        (smooth prescribed w), none for the admittance port.

    Inputs over a step: the load is taken at the step end (``step(F)``: the
    held value; ``step(F, F_end)``: F_end). Outputs: w [m] and v [m/s]
    (rotation [rad], rate [rad/s]); v is the BDF2 (or backward, for GL)
    difference of w.
    """

    def __init__(self, beam: Beam, *, h: float, dof: str = "force", causality: str = "admittance",
                 spring: float = 0.0, scheme: str = "bdf2", history: str = "full",
                 history_tol: float = 1e-8, fit: RationalFit | None = None, correction="default",
                 **fit_options):
        from .fractional import FractionalDerivative
        from .stiffness import asymptotic_coefficient, asymptotic_exponent, check_dof

        if not isinstance(beam, Beam):
            raise ParameterError(f"beam must be a Beam; received {type(beam).__name__}")
        dof = check_dof(dof)
        if causality not in CAUSALITIES:
            raise ParameterError(f"causality must be one of {CAUSALITIES}; received {causality!r}")
        unit = "N/m" if dof == "force" else "N m/rad"
        self.spring = check_real("support spring k", spring, unit, low=0.0)
        self.h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
        self.beam, self.dof, self.causality = beam, dof, causality
        self.scheme, self.history, self.history_tol = scheme, history, history_tol
        self.c = float(asymptotic_coefficient(beam, model="euler-bernoulli", dof=dof))
        self.nu = asymptotic_exponent("euler-bernoulli", dof)
        # starting correction (exact for w = t) for prescribed displacements
        # (impedance), which are smooth with w(0) = 0. Under a load none: a
        # correction for the t^nu start of a jump response (correction=nu)
        # makes pulses worse (measured 5e-2 against 2.7e-4 on Fig. 6), as the
        # errors of a pulse's two jumps cancel without it
        if correction == "default":
            correction = "linear" if causality == "impedance" else None
        self._correction = correction
        if beam.b > 0:
            if fit is None:
                fit = fit_stiffness(beam, model="euler-bernoulli", dof=dof, spring=self.spring, h=self.h,
                                    **fit_options)
            if fit.model != "euler-bernoulli" or fit.dof != dof:
                raise ParameterError("fit must be an Euler-Bernoulli fit of the same dof")
            self.fit = fit
            self.internal = StateSpace.from_pole_residue(*fit.pole_residue) if fit.pole_residue is not None \
                else StateSpace.from_rational(fit.P, fit.Q)
        else:
            self.fit = None
            self.internal = None
        # the asymptote c (s + a)^nu: a = fit.shift (tempered quadrature) or 0
        self.shift = float(fit.shift) if fit is not None else 0.0
        self._D = FractionalDerivative(self.nu, self.h, scheme=scheme, history=history, tol=history_tol,
                                       correction=self._correction, shift=self.shift)
        self._discretize()
        self.reset()

    def _discretize(self):
        if self.internal is None:
            self._Phi = self._G0 = self._G1 = self._C = None
            self._cg1 = 0.0
            return
        d = discretize(self.internal.A, self.internal.B, self.h)
        self._Phi, self._G0, self._G1 = d.Phi, d.G0[:, 0], d.G1[:, 0]
        self._C = self.internal.C[0]
        self._cg1 = float(self._C @ self._G1)

    # ------------------------------------------------------------------ state
    @property
    def n_states(self) -> int:
        return 0 if self.internal is None else self.internal.order

    @property
    def t(self) -> float:
        return self.n_steps * self.h

    @property
    def memory_bytes(self) -> int:
        """Bytes held by the fractional history."""
        return self._D.memory_bytes

    def reset(self) -> None:
        self._D.reset()
        self._a_steady = None
        self._x = np.zeros(self.n_states)
        self._wh = (0.0, 0.0)  # (w_{n-1}, w_n)
        self._out = (0.0, 0.0)
        self.n_steps = 0

    def set_step(self, h: float) -> None:
        """Change the time step; allowed only at rest (after ``reset``)."""
        h = _check_step_change(self, h)
        from .fractional import FractionalDerivative

        D = FractionalDerivative(self.nu, h, scheme=self.scheme, history=self.history, tol=self.history_tol,
                                 correction=self._correction, shift=self.shift)
        self.h, self._D = h, D
        self._a_steady = None
        self._discretize()

    def get_state(self) -> dict:
        return {"D": self._D.get_state(), "x": self._x.copy(), "wh": self._wh, "out": self._out,
                "n_steps": self.n_steps, "n_states": self.n_states, "h": self.h}

    def set_state(self, state: dict) -> None:
        try:
            x = np.array(state["x"], dtype=float)
            wh = tuple(float(v) for v in state["wh"])
            out = tuple(float(v) for v in state["out"])
            n_steps, n_states, h = int(state["n_steps"]), int(state["n_states"]), float(state["h"])
            Dst = state["D"]
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a boundary state: {exc}") from None
        if n_states != self.n_states or x.shape != (self.n_states,) or h != self.h:
            raise InputError("state belongs to a boundary with another size or time step")
        saved = self._D.get_state()
        try:
            self._D.set_state(Dst)
        except InputError:
            self._D.set_state(saved)
            raise
        self._x, self._wh, self._out, self.n_steps = x, wh, out, n_steps

    # ---------------------------------------------------------------- stepping
    def _rational_pred(self):
        """x_n and v1_n as affine functions of w_n: x = xp + G1 w, v1 = C xp + cg1 w."""
        if self.internal is None:
            return None, 0.0
        w0 = self._wh[1]
        xp = self._Phi @ self._x + self._G0 * w0 - self._G1 * w0
        return xp, float(self._C @ xp)

    def _velocity(self, w):
        w1, w2 = self._wh[1], self._wh[0]
        if self.scheme == "bdf2" and self.n_steps >= 1:
            return (3.0 * w - 4.0 * w1 + w2) / (2.0 * self.h)
        return (w - w1) / self.h

    def _commit(self, w, xp):
        self._D.push(w)
        if xp is not None:
            self._x = xp + self._G1 * w
        v = self._velocity(w)
        self._wh = (self._wh[1], w)
        self.n_steps += 1
        return v

    def step(self, *args):
        """Advance one step h; see TimoshenkoBoundary.step for the call forms.

        Admittance returns (w, v); impedance (``step(w_end, v_end)``; v_end is
        checked but not needed, the fractional term uses the w history)
        returns the port load. Non-finite inputs raise InputError and leave
        the state unchanged."""
        if self.causality == "admittance":
            if len(args) not in (1, 2):
                raise InputError("admittance step takes (F) or (F, F_end)")
            name, unit = ("force F", "N") if self.dof == "force" else ("moment M", "N m")
            u = _check_input(name, args[0], unit)
            if len(args) == 2:
                u = _check_input(name + " at step end", args[1], unit)
            xp, v1p = self._rational_pred()
            a = self._a_steady
            if a is None or self.n_steps == 0:  # the coefficient only differs at the first step
                a = self.spring + self.c * self._D.implicit_coefficient() + self._cg1
                self._a_steady = a if self.n_steps > 0 else None
            w = (u - self.c * self._D.history_term() - v1p) / a
            v = self._commit(w, xp)
            self._out = (float(w), float(v))
            return self._out
        if len(args) != 2:
            raise InputError("impedance step takes (w_end, v_end)")
        un = ("displacement w", "m", "velocity v", "m/s") if self.dof == "force" else \
            ("rotation phi", "rad", "rotation rate phi_dot", "rad/s")
        w = _check_input(un[0], args[0], un[1])
        _check_input(un[2], args[1], un[3])
        xp, v1p = self._rational_pred()
        F = self.spring * w + self.c * self._D.value(w) + v1p + self._cg1 * w
        self._commit(w, xp)
        self._out = (float(F), 0.0)
        return float(F)

    def run(self, loads, loads_end=None) -> np.ndarray:
        """Admittance: step through ``loads`` (held per step) and return w after
        each step, shape (n,) [m] (or [rad])."""
        if self.causality != "admittance":
            raise ParameterError("run() is for the admittance causality; use step() for impedance")
        u = np.asarray(loads, dtype=float) if loads_end is None else np.asarray(loads_end, dtype=float)
        if u.ndim != 1 or not np.all(np.isfinite(u)):
            raise InputError("loads [N] must be a finite 1-D array")
        out = np.empty(u.size)
        for i in range(u.size):
            out[i] = self.step(u[i])[0]
        return out

    def transfer(self, s) -> np.ndarray:
        """The modelled stiffness spring + c (s + a)^nu + P/Q at complex s."""
        s = np.asarray(s, dtype=complex)
        out = self.spring + self.c * (s + self.shift) ** self.nu
        if self.internal is not None:
            out = out + self.internal.transfer(s)
        return out
