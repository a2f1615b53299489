"""The semi-infinite beam end as a time-stepped 2 x 2 port (docs/end.md).

[F, M] = (S(s) + K_s) [w, phi] with S the fitted end stiffness
(``rational.matrix_fit.EndFit``) and K_s = diag(k, k_phi) end springs. Two
causalities, as the point ports:

* admittance: ``step(F, M)`` (held over the step) -> (w, v, phi, phi_dot);
* impedance: ``step(w, v, phi, phi_dot)`` at the step end (w, phi linear over
  the step) -> (F, M).

And the **super-element** for implicit coupling (any Newmark/HHT code): with
the end velocity taken by the trapezoidal rule, v_n = 2 (q_n - q_{n-1})/h -
v_{n-1} (q = [w, phi]), the end force is affine in the end displacement,

    [F, M]_n = K_eff q_n + f_hist,n,

with a constant 2 x 2 ``K_eff`` and a history force from the state
(``history_force()``); the FE code adds K_eff to the end node's stiffness and
-f_hist to its load, solves, and calls ``commit(q_n)``.

One class per beam model, as the point ports: ``EndBoundary(fit, ...)``
builds the one of ``fit.model``. Timoshenko (``TimoshenkoEnd``): S = s D + E +
C (sI - A)^-1 B, stepped exactly by the point port's kernel
(``stepping.StepKernel``, two inputs). Euler-Bernoulli
(``EulerBernoulliEnd``): the tempered fractional asymptote, one convolution
quadrature per entry and DOF (orders 3/2, 1, 1/2), plus the rational part
(``stepping.RationalPart`` with q quadratic over the step, through q_{n-2},
q_{n-1}, q_n); the 2 x 2 port equation is collocated at the step end and
solved each step (implicit).
"""
from __future__ import annotations

import numpy as np

from ..checks import check_real
from ..exceptions import InputError, ParameterError
from ..fractional import FractionalDerivative
from ..rational.matrix_fit import fit_end_stiffness
from ..stepping import RationalPart, StepKernel, backward_velocity, discretize
from .common import check_causality, check_fit_step, check_step, springs_of
from .held_load import HeldLoadCorrection, end_delta

__all__ = ["EndBoundary", "TimoshenkoEnd", "EulerBernoulliEnd", "end_boundary"]

_NAMES = (("force F", "N"), ("moment M", "N m"))
_SPRINGS = (("end spring k", "N/m"), ("end spring k_phi", "N m/rad"))
_DISP = (("displacement w", "m"), ("velocity v", "m/s"), ("rotation phi", "rad"), ("rotation rate phi_dot", "rad/s"))


def _solve2(A, r):
    """The 2 x 2 solve of the Euler-Bernoulli end's step by Cramer's rule: the native FMU's arithmetic
    (A is the step's stiffness, dominated by its diagonal)."""
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    return np.array([(A[1, 1] * r[0] - A[0, 1] * r[1]) / det, (A[0, 0] * r[1] - A[1, 0] * r[0]) / det])


class EndBoundary:
    """Time-stepped semi-infinite beam end (module docstring); ``EndBoundary(fit,
    ...)`` is the ``TimoshenkoEnd`` or ``EulerBernoulliEnd`` of the fit's model.

    Parameters
    ----------
    fit : EndFit
        ``fit_end_stiffness`` result (its model and side).
    h : float
        Time step [s] > 0 (the fit's, if its grid was cut at pi/h).
    causality : {"admittance", "impedance"}
    springs : (k [N/m], k_phi [N m/rad]) or None
        End springs (None: the fit's).
    history : {"fast", "full"}
        Euler-Bernoulli: the fractional history (fast: sum of exponentials).
    """

    def __new__(cls, fit, **kwargs):
        if cls is EndBoundary:
            model = getattr(fit, "model", None)
            if model not in _CLASSES:
                raise ParameterError(f"fit must be an end fit (fit_end_stiffness) of model {tuple(_CLASSES)}; "
                                     f"received {type(fit).__name__} of model {model!r}")
            cls = _CLASSES[model]
        return super().__new__(cls)

    def __init__(self, fit, *, h: float, causality: str = "admittance", springs=None, history: str = "fast"):
        self.fit = fit
        self.model, self.side = fit.model, fit.side
        self.causality = check_causality(causality)
        self.h = check_step(h)
        check_fit_step(fit, self.h)
        self.Ks = np.diag(springs_of(fit, springs, _SPRINGS, group="end springs"))
        self._K_lag = None  # the constant lagged stiffness of a time-invariant end, once found
        self.history = history
        self._ss = fit.rational.state_space() if fit.order else None
        self.n_x = 0 if self._ss is None else self._ss.order
        self._build()
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Return to rest: zero state, t = 0."""
        self._q = np.zeros(2)
        self._v = np.zeros(2)
        self.n_steps = 0
        self._reset_model()

    @property
    def t(self) -> float:
        return self.n_steps * self.h

    def get_state(self) -> dict:
        return {"q": self._q.copy(), "v": self._v.copy(), "n_steps": self.n_steps, **self._model_state()}

    def set_state(self, st: dict) -> None:
        try:
            q, v, n = np.array(st["q"], dtype=float), np.array(st["v"], dtype=float), int(st["n_steps"])
            restore = self._model_restorer(st)
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not an end boundary state: {exc}") from None
        if restore is None or q.shape != (2,) or v.shape != (2,) or not (np.all(np.isfinite(q))
                                                                          and np.all(np.isfinite(v))):
            raise InputError("the state belongs to another end boundary or is not finite")
        restore()
        self._q, self._v, self.n_steps = q, v, n

    # --------------------------------------------------------------- stepping
    def _inputs(self, values, names):
        return np.array([check_real(n, x, u, error=InputError) for x, (n, u) in zip(values, names)])

    def step(self, *args):
        """Admittance: ``step(F, M)`` -> (w, v, phi, phi_dot) at the step end.
        Impedance: ``step(w, v, phi, phi_dot)`` (values at the step end) -> (F, M).
        Non-finite inputs raise InputError and leave the state unchanged."""
        if self.causality == "admittance":
            if len(args) != 2:
                raise InputError("admittance end step takes (F, M)")
            q, v = self._step_admittance(self._inputs(args, _NAMES))
            return float(q[0]), float(v[0]), float(q[1]), float(v[1])
        if len(args) != 4:
            raise InputError("impedance end step takes (w, v, phi, phi_dot)")
        w, v, phi, phid = self._inputs(args, _DISP)
        return tuple(float(x) for x in self._step_impedance(np.array([w, phi]), np.array([v, phid])))

    def _step_admittance(self, u):
        q, v = self._solve_admittance(u)
        self._q, self._v = q.copy(), v
        self.n_steps += 1
        return q, v

    def _step_impedance(self, q, v):
        F = self._force(q, v)
        self._q, self._v = q.copy(), v.copy()
        self.n_steps += 1
        return F

    def run(self, F, M) -> tuple:
        """Admittance: step through the held loads F [N], M [N m] (arrays of one
        length); returns (w [m], phi [rad]) after each step."""
        if self.causality != "admittance":
            raise ParameterError("run() is for the admittance causality")
        F, M = np.asarray(F, dtype=float), np.asarray(M, dtype=float)
        if F.shape != M.shape or F.ndim != 1 or not (np.all(np.isfinite(F)) and np.all(np.isfinite(M))):
            raise InputError("F [N] and M [N m] must be finite 1-D arrays of one length")
        out = np.array([self._step_admittance(np.array([f, m]))[0] for f, m in zip(F, M)])
        return (out[:, 0], out[:, 1]) if out.size else (np.zeros(0), np.zeros(0))

    # ---------------------------------------------------------- super-element
    @property
    def K_eff(self) -> np.ndarray:
        """The 2 x 2 stiffness of the next step [N/m, N/rad; N, N m/rad]:
        [F, M]_n = K_eff q_n + f_hist. Constant for the Timoshenko end; for the
        Euler-Bernoulli end it differs at the first step only (the fractional
        quadrature's first weight)."""
        raise NotImplementedError

    def history_force(self) -> np.ndarray:
        """f_hist [N, N m] of the next step: [F, M]_n = K_eff q_n + f_hist."""
        if self.causality != "impedance":
            raise ParameterError("the super-element is the impedance causality")
        return self._history_force()

    def lagged_super_element(self) -> tuple:
        """(K_lag, f_lag): the super-element of the step after the next, for a
        partner one step ahead (a Jacobi master's exchange, docs/cosimulation.md):
        after ``commit(q_next)``, the next history force is K_lag q_next + f_lag
        (K_lag: 2 x 2; f_lag: with q_next = 0), found by trial commits (the
        history is affine in q_next). The state is unchanged. The Timoshenko end
        is time-invariant, so its K_lag is found once; the Euler-Bernoulli
        end's quadrature weights start differently, so it is found each call."""
        st = self.get_state()
        trials = (np.zeros(2),) if self._K_lag is not None else (np.zeros(2), np.eye(2)[0], np.eye(2)[1])
        try:
            hist = []
            for q in trials:
                self.set_state(st)
                self.commit(q)
                hist.append(self.history_force())
        finally:
            self.set_state(st)
        K_lag = self._K_lag if self._K_lag is not None else np.column_stack([hist[1] - hist[0], hist[2] - hist[0]])
        if self._time_invariant:
            self._K_lag = K_lag
        return K_lag.copy(), hist[0]

    def state_vector(self) -> np.ndarray:
        """The state as one vector s = [q, v, model state] (``linear_super_element``)."""
        return np.concatenate([self._q, self._v, self._model_vector()])

    def set_state_vector(self, s) -> None:
        """Set the state from a ``state_vector`` (n_steps unchanged)."""
        s = np.asarray(s, dtype=float)
        st = self.get_state()
        st.update(q=s[:2], v=s[2:4], **self._model_from_vector(s[4:]))
        self.set_state(st)

    def linear_super_element(self) -> tuple:
        """(H, P, Q) of a time-invariant end in the impedance causality, the super-element
        as a linear map of the state vector s (``state_vector``): f_hist = H s, and
        ``commit(q)`` makes the state P s + Q q. Found by trial steps from unit states (the
        history and the step are linear in the state and q); the state is unchanged. For
        compiled steppers that hold the end as three matrices (``vehicle_track.compiled``)."""
        if self.causality != "impedance" or not self._time_invariant:
            raise ParameterError(f"a linear super-element needs a time-invariant end in the impedance causality; "
                                 f"this is a {self.model} end ({self.causality})")
        if getattr(self, "_linear", None) is None:
            self._linear = self._probe_linear()
        return tuple(X.copy() for X in self._linear)

    def _probe_linear(self) -> tuple:
        st = self.get_state()
        n = self.state_vector().size
        H, P, Q = np.zeros((2, n)), np.zeros((n, n)), np.zeros((n, 2))
        try:
            for k in range(n):
                self.set_state_vector(np.eye(n)[k])
                H[:, k] = self.history_force()
                self.commit(np.zeros(2))
                P[:, k] = self.state_vector()
            for j in range(2):
                self.set_state_vector(np.zeros(n))
                self.commit(np.eye(2)[j])
                Q[:, j] = self.state_vector()
        finally:
            self.set_state(st)
        return H, P, Q

    def commit(self, q) -> np.ndarray:
        """Advance with the end displacement q_n = [w, phi] the FE code solved
        for (trapezoidal velocity); returns [F, M]_n = K_eff q_n + f_hist."""
        q = self._inputs(q, (_DISP[0], _DISP[2]))
        v = 2.0 * (q - self._q) / self.h - self._v
        return self._step_impedance(q, v)

    def transfer(self, s) -> np.ndarray:
        """The modelled stiffness S_fit(s) + K_s at complex s: shape s.shape + (2, 2)."""
        return self.fit.stiffness_laplace(s) + self.Ks


class TimoshenkoEnd(EndBoundary):
    """The Timoshenko end: S = s D + E + C (sI - A)^-1 B, stepped exactly."""

    _time_invariant = True

    def _build(self):
        D, EK, ss, n = self.fit.D, self.fit.E + self.Ks, self._ss, self.n_x
        A_x = ss.A if ss is not None else np.zeros((0, 0))
        B_x = ss.B if ss is not None else np.zeros((0, 2))
        C_x = ss.C if ss is not None else np.zeros((2, 0))
        Dinv = np.linalg.inv(D)
        if self.causality == "admittance":  # z = [q, x]: D q' = F - (E + K) q - C x ; x' = A x + B q
            A = np.block([[-Dinv @ EK, -Dinv @ C_x], [B_x, A_x]])
            B = np.vstack([Dinv, np.zeros((n, 2))])
            c_out = np.hstack([EK, C_x])  # (E + K) q + C x
        else:  # z = x, driven by q linear over the step
            A, B, c_out = A_x, B_x, C_x
        # the admittance end in its modal form (state [w, phi; modes]: a sparse kernel, as the point port)
        self._kernel = StepKernel(A, B, c_out, self.h, modal=self.causality == "admittance")
        self._Dinv, self._EK = Dinv, EK
        # super-element (impedance form, trapezoidal velocity): the x-system's G1
        G1 = discretize(A_x, B_x, self.h).G1 if n else np.zeros((0, 2))
        self._K_eff = 2.0 * D / self.h + self.fit.E + self.Ks + C_x @ G1

    def export(self) -> dict:
        """What the C export needs (``fmu.native``), by name: the kernel (``stepping.StepKernel``,
        p = 2; its matrix K of shape (m + 6, m + 4)), D^-1, D, E + K_s, the super-element's K_eff and
        the (constant) lagged stiffness K_lag, all 2 x 2, and h."""
        st = self.get_state()
        self.reset()
        try:
            K_lag = self.lagged_super_element()[0] if self.causality == "impedance" else np.zeros((2, 2))
        finally:
            self.set_state(st)
        return {"model": "timoshenko", "causality": self.causality, "m": self._kernel.m,
                "K": self._kernel.matrix.copy(), "Dinv": self._Dinv.copy(), "D": np.array(self.fit.D, dtype=float),
                "EK": self._EK.copy(), "K_eff": self._K_eff.copy(), "K_lag": K_lag, "h": self.h}

    def _reset_model(self):
        self._kernel.reset()

    def _model_state(self) -> dict:
        return {"z": self._kernel.z.copy()}

    def _model_vector(self):
        return self._kernel.z.copy()

    def _model_from_vector(self, s) -> dict:
        return {"z": s}

    def _model_restorer(self, st):
        z = np.array(st["z"], dtype=float)
        if z.shape != self._kernel.z.shape or not np.all(np.isfinite(z)):
            return None

        def restore():
            self._kernel.z[:] = z
        return restore

    def _solve_admittance(self, u):
        b = self._kernel.advance(u, 0.0)
        return b[:2].copy(), self._Dinv @ (u - b[-2:])

    def _force(self, q, v):
        b = self._kernel.advance(self._q, q - self._q)
        return self.fit.D @ v + self._EK @ q + b[-2:]

    @property
    def K_eff(self) -> np.ndarray:
        return self._K_eff.copy()

    def _history_force(self):
        y = self._kernel.trial(self._q, -self._q)[-2:]  # the step with q_n = 0
        return -self.fit.D @ (2.0 * self._q / self.h + self._v) + y


class EulerBernoulliEnd(EndBoundary):
    """The Euler-Bernoulli end: the tempered fractional asymptote (one
    quadrature per entry and DOF) plus the rational part, collocated at the
    step end."""

    _time_invariant = False

    def _build(self):
        h, a = self.h, self.fit.shift
        corr = "linear" if self.causality == "impedance" else None

        def frac(nu):
            return FractionalDerivative(nu, h, history=self.history, correction=corr, shift=a)

        # F = c11 D^(3/2) w + c12 D^1 phi ;  M = c12 D^1 w + c22 D^(1/2) phi  (+ rational + springs)
        self._ops = {"w15": frac(1.5), "p1": frac(1.0), "w1": frac(1.0), "p05": frac(0.5)}
        # q quadratic over the step (stepping.RationalPart; docs/end.md, "Stepping the rational part")
        self._rat = RationalPart(self._ss, h, quadratic=True) if self._ss is not None else None
        self._CG1 = self._rat.CG_new if self._rat is not None else np.zeros((2, 2))
        # the admittance end's outputs are those of the held loads (ports.held_load)
        self._held = HeldLoadCorrection(end_delta(self.fit.c, a, h), h) if self.causality == "admittance" else None

    def export(self) -> dict:
        """What the C export needs (``fmu.native``), by name: the asymptote's coefficients c (2 x 2), the
        four operators ("w15", "w1", "p1", "p05": D^3/2 and D^1 of w, D^1 and D^1/2 of phi) with their
        order and ``FractionalDerivative.export()`` (the fast history only), the rational part
        (``RationalPart.export()``; None without one), the end springs K_s (2 x 2), h and the steady
        lagged stiffness (``steady_lagged_stiffness``; impedance)."""
        if self.history != "fast":
            raise ParameterError("the C export needs the fast fractional history (history='fast')")
        return {"model": "euler-bernoulli", "causality": self.causality, "n": self.n_x,
                "c": np.array(self.fit.c, dtype=float), "Ks": self.Ks.copy(), "h": self.h,
                "K_lag": self.steady_lagged_stiffness() if self.causality == "impedance" else np.zeros((2, 2)),
                "ops": {k: (float(D.nu), D.export()) for k, D in self._ops.items()},
                "rational": self._rat.export() if self._rat is not None else None,
                "held": self._held.export() if self._held is not None else None}

    def _reset_model(self):
        for D in self._ops.values():
            D.reset()
        if self._rat is not None:
            self._rat.reset()
        self._q_prev = np.zeros(2)
        if self._held is not None:
            self._held.reset()

    def _step_admittance(self, u):
        q, v = super()._step_admittance(u)  # the quadrature's q, v: the state
        return self._held.output(q, u)

    def _matrix(self):
        """The 2 x 2 implicit coefficient of q_n in [F, M]_n."""
        c, o = self.fit.c, self._ops
        return self.Ks + self._CG1 + np.array([
            [c[0, 0] * o["w15"].implicit_coefficient(), c[0, 1] * o["p1"].implicit_coefficient()],
            [c[0, 1] * o["w1"].implicit_coefficient(), c[1, 1] * o["p05"].implicit_coefficient()]])

    def _history(self):
        """[F, M]_n - (coefficient) q_n: fractional histories and the rational prediction; and xp."""
        c, o = self.fit.c, self._ops
        hist = np.array([c[0, 0] * o["w15"].history_term() + c[0, 1] * o["p1"].history_term(),
                         c[0, 1] * o["w1"].history_term() + c[1, 1] * o["p05"].history_term()])
        xp = None
        if self._rat is not None:
            xp, y = self._rat.predict(self._q, self._q_prev)  # q_{n-1}, q_{n-2}
            hist = hist + y
        return hist, xp

    def _advance_history(self, q, xp):
        o = self._ops
        for key, val in (("w15", q[0]), ("w1", q[0]), ("p1", q[1]), ("p05", q[1])):
            o[key].push(float(val))
        if xp is not None:
            self._rat.commit(xp, q)
        q2, self._q_prev = self._q_prev, self._q.copy()
        return q2

    def _model_vector(self):
        raise ParameterError("the Euler-Bernoulli end's state (fractional histories) is not one fixed vector")

    def _model_state(self) -> dict:
        x = self._rat.x.copy() if self._rat is not None else np.zeros(0)
        return {"x": x, "q_prev": self._q_prev.copy(), "ops": {k: D.get_state() for k, D in self._ops.items()},
                "held": self._held.get_state() if self._held is not None else None}

    def _model_restorer(self, st):
        x, qp = np.array(st["x"], dtype=float), np.array(st["q_prev"], dtype=float)
        if x.shape != (self.n_x,) or qp.shape != (2,) or not (np.all(np.isfinite(x)) and np.all(np.isfinite(qp))):
            return None
        ops_state = st["ops"]

        held_state = st.get("held")

        def restore():
            saved = {k: D.get_state() for k, D in self._ops.items()}
            held_saved = self._held.get_state() if self._held is not None else None
            try:
                for k, D in self._ops.items():
                    D.set_state(ops_state[k])
                if self._held is not None:
                    self._held.set_state(held_state)
            except (InputError, KeyError, TypeError) as exc:
                for k, D in self._ops.items():
                    D.set_state(saved[k])
                if held_saved is not None:
                    self._held.set_state(held_saved)
                raise InputError(f"not an end boundary state: {exc}") from None
            if self._rat is not None:
                self._rat.x = x
            self._q_prev = qp
        return restore

    def _solve_admittance(self, u):
        hist, xp = self._history()
        q = _solve2(self._matrix(), u - hist)
        q2 = self._advance_history(q, xp)  # (the value q_{n-2} it replaced by q_{n-1})
        return q, backward_velocity(q, self._q, q2, self.h, self.n_steps)

    def _force(self, q, v):
        hist, xp = self._history()
        A = self._matrix()
        F = (A[:, 0] * q[0] + A[:, 1] * q[1]) + hist  # (the native FMU's order of the sums)
        self._advance_history(q, xp)
        return F

    @property
    def K_eff(self) -> np.ndarray:
        return self._matrix()

    def _history_force(self):
        return self._history()[0]

    def lagged_super_element(self) -> tuple:
        """As ``EndBoundary.lagged_super_element``. K_lag differs only while the next commit is the first
        (the starting correction's w_1); from then on it is a constant, found once from a state of zeros
        (``steady_lagged_stiffness``), and f_lag takes one trial commit."""
        if self.causality != "impedance" or self.n_steps == 0:
            return super().lagged_super_element()
        st = self.get_state()
        try:
            self.commit(np.zeros(2))
            f_lag = self.history_force()
        finally:
            self.set_state(st)
        return self.steady_lagged_stiffness(), f_lag

    def steady_lagged_stiffness(self) -> np.ndarray:
        """The constant K_lag of every step after the first (the history force's dependence on the last
        committed q, exact: from a state of zeros after one step, where f_lag = 0)."""
        if getattr(self, "_K_lag_steady", None) is None:
            st = self.get_state()
            try:
                self.reset()
                self.commit(np.zeros(2))
                rest = self.get_state()
                cols = []
                for j in range(2):
                    self.set_state(rest)
                    self.commit(np.eye(2)[j])
                    cols.append(self.history_force())
            finally:
                self.set_state(st)
            self._K_lag_steady = np.column_stack(cols)
        return self._K_lag_steady.copy()


_CLASSES = {"timoshenko": TimoshenkoEnd, "euler-bernoulli": EulerBernoulliEnd}


def end_boundary(beam, *, model: str = "timoshenko", side: str = "right", h: float, causality: str = "admittance",
                 springs=(0.0, 0.0), **fit_options) -> EndBoundary:
    """Fit (``fit_end_stiffness`` for these springs and h) and build the end boundary."""
    fit = fit_end_stiffness(beam, model=model, side=side, springs=springs, h=h, **fit_options)
    return EndBoundary(fit, h=h, causality=causality)
