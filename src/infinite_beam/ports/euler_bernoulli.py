"""The infinite Euler-Bernoulli beam as a time-stepped port (docs/theory.md):
K(s) = c (s + a)^nu + P(s)/Q(s), a fractional asymptote plus, for b > 0, a
fitted rational remainder.

The port equation is collocated at the step end and solved for the current
value (implicit, stable for any h). The fractional term is a convolution
quadrature (``fractional``); the rational part is advanced exactly with w
linear over each step (``stepping.RationalPart``: xp = [Phi, G0 - G1] [x; w_prev],
then x = xp + G1 w once w is known, v1 = C xp + (C G1) w).
"""
from __future__ import annotations

import numpy as np

from ..beam import Beam
from ..checks import check_dof, check_real, dof_quantities
from ..exceptions import InputError, ParameterError
from ..fractional import FractionalDerivative
from ..rational import RationalFit, fit_stiffness
from ..stepping import RationalPart, backward_velocity
from ..stiffness import asymptotic_coefficient, asymptotic_exponent
from .common import check_causality, check_fit_step, check_loads, check_step, check_step_change, spring_of
from .held_load import HeldLoadCorrection, point_delta

__all__ = ["EulerBernoulliBoundary"]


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
    spring : float or None
        Support spring at the port [N/m] or [N m/rad], >= 0 (None: the fit's,
        if one is given, else 0; a value other than the fit's is refused).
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
    held_correction : bool or None
        Admittance with BDF2: the outputs are those of the load held over each
        step, exact for the asymptote from the first step (``ports.held_load``;
        None, the default: on for the BDF2 admittance port). Off, the outputs
        are the quadrature's, which reads the loads as point values at the step
        ends (ramped loads need that; the first-order GL scheme has it off: its
        lag is not the half step the correction advances).

    Inputs over a step: ``step(F)``, the load held over the step (with the
    held-load correction); ``step(F, F_end)``, ramped to F_end (read at the
    step end; only with ``held_correction=False``). Outputs: w [m] and v [m/s]
    (rotation [rad], rate [rad/s]); v is the BDF2 (or backward, for GL)
    difference of w.
    """

    def __init__(self, beam: Beam, *, h: float, dof: str = "force", causality: str = "admittance",
                 spring: float | None = None, scheme: str = "bdf2", history: str = "full",
                 history_tol: float = 1e-8, fit: RationalFit | None = None, correction="default",
                 held_correction: bool | None = None, **fit_options):
        if not isinstance(beam, Beam):
            raise ParameterError(f"beam must be a Beam; received {type(beam).__name__}")
        dof = check_dof(dof)
        self.causality = check_causality(causality)
        self._q = dof_quantities(dof)
        self.spring = spring_of(fit, spring, dof)
        self.h = check_step(h)
        self.beam, self.dof = beam, dof
        self.scheme, self.history, self.history_tol = scheme, history, history_tol
        self.c = float(asymptotic_coefficient(beam, model="euler-bernoulli", dof=dof))
        self.nu = asymptotic_exponent("euler-bernoulli", dof)
        # starting correction (exact for w = t) for prescribed displacements
        # (impedance), which are smooth with w(0) = 0. Under a load none: a
        # correction for the t^nu start of a jump response (correction=nu)
        # mends the first jump only (measured 5e-2 against 2.7e-4 on Fig. 6); the
        # held-load correction (ports.held_load) mends every jump
        if correction == "default":
            correction = "linear" if causality == "impedance" else None
        self._correction = correction
        self.fit = self.internal = None
        if beam.b > 0:
            if fit is None:
                fit = fit_stiffness(beam, model="euler-bernoulli", dof=dof, spring=self.spring, h=self.h,
                                    **fit_options)
            if fit.model != "euler-bernoulli" or fit.dof != dof:
                raise ParameterError("fit must be an Euler-Bernoulli fit of the same dof")
            check_fit_step(fit, self.h)
            self.fit = fit
            self.internal = fit.state_space()
        # the asymptote c (s + a)^nu: a = fit.shift (tempered quadrature) or 0
        self.shift = float(fit.shift) if fit is not None else 0.0
        if held_correction and (scheme != "bdf2" or self.causality != "admittance"):
            raise ParameterError(f"held_correction is made for the BDF2 admittance port; received scheme {scheme!r}, "
                                 f"causality {self.causality!r}")
        self.held_correction = (scheme == "bdf2" and self.causality == "admittance" if held_correction is None
                                else bool(held_correction))
        self._D = self._fractional(self.h)
        self._discretize()
        self.reset()

    def _fractional(self, h) -> FractionalDerivative:
        return FractionalDerivative(self.nu, h, scheme=self.scheme, history=self.history, tol=self.history_tol,
                                    correction=self._correction, shift=self.shift)

    def _discretize(self):
        self._rat = None if self.internal is None else RationalPart(self.internal, self.h)
        self._cg1 = 0.0 if self._rat is None else float(self._rat.CG_new[0, 0])
        self._held = (HeldLoadCorrection(point_delta(self.c, self.nu, self.shift, self.h, self.scheme), self.h)
                      if self.held_correction else None)

    @property
    def matrices(self) -> tuple:
        """(Phi, G0 - G1, G1, C) of the rational part (None without one)."""
        if self._rat is None:
            return None
        e = self._rat.export()
        return e["Phi"], e["G_prev"][:, 0], e["G_new"][:, 0], e["C"][0]

    def export(self) -> dict:
        """What the C export needs (``fmu.native``), by name: n, spring, c, nu,
        C G1, BDF2 or not, h, the rational part (Phi, G0 - G1, G1, C; None for
        b = 0), the fractional operator's ``export()`` (fast history only) and
        the held-load correction's (None without one)."""
        return {"model": "euler-bernoulli", "causality": self.causality, "n": self.n_states,
                "spring": self.spring, "c": self.c, "nu": float(self.nu), "cg1": self._cg1,
                "bdf2": self.scheme == "bdf2", "h": self.h, "rational": self.matrices,
                "fractional": self._D.export(), "held": self._held.export() if self._held is not None else None}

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
        if self._rat is not None:
            self._rat.reset()
        self._wh = (0.0, 0.0)  # (w_{n-1}, w_n)
        self._out = (0.0, 0.0)
        self.n_steps = 0
        if self._held is not None:
            self._held.reset()

    def set_step(self, h: float) -> None:
        """Change the time step; allowed only at rest (after ``reset``)."""
        h = check_step_change(self, h)
        check_fit_step(self.fit, h)
        self.h, self._D = h, self._fractional(h)
        self._a_steady = None
        self._discretize()

    def get_state(self) -> dict:
        return {"D": self._D.get_state(), "x": np.zeros(0) if self._rat is None else self._rat.x.copy(), "wh": self._wh, "out": self._out,
                "n_steps": self.n_steps, "n_states": self.n_states, "h": self.h,
                "held": self._held.get_state() if self._held is not None else None}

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
        held_saved = self._held.get_state() if self._held is not None else None
        try:
            self._D.set_state(Dst)
            if self._held is not None:
                self._held.set_state(state.get("held"))
        except InputError:
            self._D.set_state(saved)
            if held_saved is not None:
                self._held.set_state(held_saved)
            raise
        if self._rat is not None:
            self._rat.x = x
        self._wh, self._out, self.n_steps = wh, out, n_steps

    # ---------------------------------------------------------------- stepping
    def _rational_pred(self):
        """x_n and v1_n as affine functions of w_n: x = xp + G1 w, v1 = C xp + cg1 w."""
        if self._rat is None:
            return None, 0.0
        xp, y = self._rat.predict(self._wh[1])
        return xp, float(y[0])

    def _commit(self, w, xp):
        self._D.push(w)
        if xp is not None:
            self._rat.commit(xp, w)
        v = backward_velocity(w, self._wh[1], self._wh[0], self.h, self.n_steps, self.scheme == "bdf2")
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
            q = self._q
            u = check_real(q.load, args[0], q.load_unit, error=InputError)
            if len(args) == 2:
                u = check_real(q.load + " at step end", args[1], q.load_unit, error=InputError)
                if self._held is not None:
                    raise InputError("a ramped load (F, F_end) is read at the step end, but this port corrects for "
                                     "held loads: build it with held_correction=False for ramped loads")
            xp, v1p = self._rational_pred()
            a = self._a_steady
            if a is None or self.n_steps == 0:  # the coefficient only differs at the first step
                a = self.spring + self.c * self._D.implicit_coefficient() + self._cg1
                self._a_steady = a if self.n_steps > 0 else None
            w = (u - self.c * self._D.history_term() - v1p) / a
            v = self._commit(w, xp)
            if self._held is not None:
                w, v = (float(x[0]) for x in self._held.output(w, u))
            self._out = (float(w), float(v))
            return self._out
        if len(args) != 2:
            raise InputError("impedance step takes (w_end, v_end)")
        q = self._q
        w = check_real(q.disp, args[0], q.disp_unit, error=InputError)
        check_real(q.rate, args[1], q.rate_unit, error=InputError)
        xp, v1p = self._rational_pred()
        F = self.spring * w + self.c * self._D.value(w) + v1p + self._cg1 * w
        self._commit(w, xp)
        self._out = (float(F), 0.0)
        return float(F)

    def run(self, loads, loads_end=None) -> np.ndarray:
        """Admittance: step through ``loads`` and return w after each step,
        shape (n,) [m] (or [rad]): ``loads`` held over each step (with the
        held-load correction), or ramped to ``loads_end`` (read at the step
        end; ``held_correction=False``). Both are checked."""
        if self.causality != "admittance":
            raise ParameterError("run() is for the admittance causality; use step() for impedance")
        u, ue = check_loads(loads, loads_end, self._q.load_unit)
        out = np.empty(ue.size)
        for i in range(ue.size):
            out[i] = (self.step(float(u[i])) if loads_end is None else self.step(float(u[i]), float(ue[i])))[0]
        return out

    def transfer(self, s) -> np.ndarray:
        """The modelled stiffness spring + c (s + a)^nu + P/Q at complex s."""
        s = np.asarray(s, dtype=complex)
        out = self.spring + self.c * (s + self.shift) ** self.nu
        if self.internal is not None:
            out = out + self.internal.transfer(s)
        return out
