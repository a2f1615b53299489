"""The infinite beam at an FMU port: parameters, sub-stepping, energy, state.

Stage "FMU slave" of the pipeline. ``PortModel`` is everything an FMI 2.0
co-simulation slave needs, with no dependency on pythonfmu: the FMU scripts
under ``fmu/`` are thin shells that declare the variables (``VARIABLES``)
and forward to it through ``SlaveShell``.

Both degrees of freedom are ports at once: vertical (F/w) and rotational
(M/phi), each its own boundary object (Timoshenko or Euler-Bernoulli).

Inputs inside a communication step [t, t + dt]:

* admittance (``InfiniteBeam``): F and M are held constant over the step
  (zero-order hold); the work F * (w(t+dt) - w(t)) is then exact.
* impedance (``InfiniteBeamImpedance``): w, v, phi, phi_dot set before the
  step are taken as the values at its end, reached linearly from the
  previous step's values (displacements are continuous).
* The internal step h (default 1e-7 s, the DefaultExperiment step) divides
  dt within a relative STEP_RTOL; dt may change from step to step. Any
  start time; the port's time is t0 + n h.
* An optional built-in pulse (``pulse_impulse`` [N s] over
  ``pulse_duration`` [s], added to F; its exact mean over each internal
  step, so the full impulse arrives for any h) reproduces the paper's
  Eq. (82) load without an input file.

Outputs after doStep(t, dt) are the port quantities at t + dt, and
``energy`` = integral of F v + M phi_dot dt since the start [J] (exact for the
admittance port, trapezoidal in the impedance port).
"""
from __future__ import annotations

import hashlib
import json
import math

import numpy as np

from ..beam import Beam, uic60
from ..checks import check_real
from ..exceptions import InputError, ParameterError

__all__ = ["PortModel", "PARAMETERS", "VARIABLES", "SlaveShell"]

_D = uic60()
#: the DefaultExperiment step of both FMU kinds, and the default internal step h [s]
DEFAULT_STEP = 1e-7
#: a communication step dt is accepted as n * h when |dt / h - n| <= STEP_RTOL * dt / h
STEP_RTOL = 1e-6
#: the current communication point must be within this fraction of h of the port's own time
TIME_TOL = 0.25

#: name -> (type, default, unit, description, check kwargs for check_real or allowed ints)
PARAMETERS = {
    "model": ("Integer", 1, "-", "beam model: 1 Timoshenko, 2 Euler-Bernoulli", (1, 2)),
    "E": ("Real", _D.E, "Pa", "Young's modulus", dict(low=0.0, low_open=True)),
    "nu": ("Real", _D.nu, "-", "Poisson's ratio", dict(low=-1.0, high=0.5, low_open=True, high_open=True)),
    "I": ("Real", _D.I, "m^4", "second moment of area", dict(low=0.0, low_open=True)),
    "A": ("Real", _D.A, "m^2", "cross-section area", dict(low=0.0, low_open=True)),
    "rhoA": ("Real", _D.rhoA, "kg/m", "mass per unit length", dict(low=0.0, low_open=True)),
    "kappa": ("Real", _D.kappa, "-", "shear coefficient", dict(low=0.0, low_open=True)),
    "b": ("Real", _D.b, "N/m^2", "Winkler bed stiffness", dict(low=0.0)),
    "k": ("Real", 0.0, "N/m", "support spring at the port (vertical)", dict(low=0.0)),
    "k_phi": ("Real", 0.0, "N m/rad", "rotational support spring at the port", dict(low=0.0)),
    "order": ("Integer", 0, "-", "rational degree M of the fit; 0 = auto (smallest M meeting fit_tol)",
              tuple(range(0, 41))),
    "h": ("Real", DEFAULT_STEP, "s", "internal time step (communication steps are multiples of it)",
          dict(low=0.0, low_open=True)),
    "history": ("Integer", 1, "-", "Euler-Bernoulli fractional history: 0 full (exact), 1 fast", (0, 1)),
    "history_tol": ("Real", 1e-8, "-", "relative tolerance of the fast history",
                    dict(low=0.0, high=1e-2, low_open=True)),
    "scheme": ("Integer", 1, "-", "Euler-Bernoulli quadrature: 1 BDF2 (order 2), 2 Gruenwald-Letnikov (order 1)",
               (1, 2)),
    "fit_method": ("Integer", 1, "-", "fit: 1 vector fitting, 2 Sanathanan-Koerner, 3 the paper's Levy fit",
                   (1, 2, 3)),
    "fit_tol": ("Real", 5e-4, "-", "fit tolerance for order = 0 (impulse-response error)",
                dict(low=0.0, high=1.0, low_open=True, high_open=True)),
    "fit_horizon": ("Real", 0.01, "s", "time horizon of the fit weighting", dict(low=0.0, low_open=True)),
    "pulse_impulse": ("Real", 0.0, "N s", "built-in force pulse added to F: impulse (0 = off)", dict()),
    "pulse_duration": ("Real", 1e-6, "s", "built-in force pulse: duration", dict(low=0.0, low_open=True)),
}

_IN_ADM = {"F": ("N", "vertical force on the beam at the port"),
           "M": ("N m", "moment on the beam at the port")}
_OUT_ADM = {"w": ("m", "vertical displacement at the port"),
            "v": ("m/s", "vertical velocity at the port"),
            "phi": ("rad", "rotation at the port"),
            "phi_dot": ("rad/s", "rotation rate at the port")}
_IN_IMP = _OUT_ADM
_OUT_IMP = {"F": ("N", "vertical force the beam (and support spring) exerts on the port, F = (k + K) w"),
            "M": ("N m", "moment the beam (and rotational spring) exerts on the port")}
_ENERGY = {"energy": ("J", "net work done on the beam through the port since the start, "
                           "integral of F v + M phi_dot dt")}

#: causality -> (inputs, outputs), each name -> (unit, description)
VARIABLES = {
    "admittance": (_IN_ADM, {**_OUT_ADM, **_ENERGY}),
    "impedance": (_IN_IMP, {**_OUT_IMP, **_ENERGY}),
}

_METHODS = {1: "vf", 2: "sk", 3: "paper"}
_SCHEMES = {1: "bdf2", 2: "gl"}


def beam_from(p: dict) -> Beam:
    """The beam of validated parameters ``p``."""
    return Beam(E=p["E"], nu=p["nu"], I=p["I"], A=p["A"], rhoA=p["rhoA"], kappa=p["kappa"], b=p["b"])


def fit_options(p: dict, dof: str) -> dict:
    """The ``fit_stiffness`` options (beam aside) of one DOF for validated
    parameters ``p`` (vector fitting or Sanathanan-Koerner)."""
    return dict(model="timoshenko" if p["model"] == 1 else "euler-bernoulli", dof=dof,
                method=_METHODS[p["fit_method"]], order="auto" if p["order"] == 0 else p["order"],
                tol=p["fit_tol"], spring=p["k"] if dof == "force" else p["k_phi"], horizon=p["fit_horizon"],
                h=p["h"])


def _check_int(name, value, unit, allowed, desc):
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) and int(value) in allowed
    if not ok:
        rng = f"[{min(allowed)}, {max(allowed)}]" if len(allowed) > 3 else "{" + ", ".join(map(str, allowed)) + "}"
        raise ParameterError(f"parameter {name} ({desc}) [{unit}] must be an integer in {rng}; received {value!r}")
    return int(value)


class PortModel:
    """Both DOFs of the infinite beam at one port, stepped as an FMU needs.

    Parameters
    ----------
    causality : {"admittance", "impedance"}
    """

    def __init__(self, causality: str = "admittance"):
        if causality not in VARIABLES:
            raise ParameterError(f"causality must be one of {tuple(VARIABLES)}; received {causality!r}")
        self.causality = causality
        self.params = {name: spec[1] for name, spec in PARAMETERS.items()}
        ins, outs = VARIABLES[causality]
        self._units = {name: spec[0] for name, spec in ins.items()}
        self.inputs = {name: 0.0 for name in ins}
        self.outputs = {name: 0.0 for name in outs}
        self.ready = False
        self.bd = None
        self.t0 = 0.0
        self._reset_run()

    def _reset_run(self):
        self.n_internal = 0
        self._prev_in = {name: 0.0 for name in self.inputs}
        self._energy = 0.0
        for name in self.outputs:
            self.outputs[name] = 0.0

    # -------------------------------------------------------------- parameters
    def set_parameter(self, name, value):
        """Set a parameter before initialisation; afterwards it is fixed
        (setting another value raises ParameterError, nothing changes)."""
        if name not in PARAMETERS:
            raise ParameterError(f"unknown parameter {name!r}")
        if self.ready and value != self.params[name]:
            typ, _, unit, desc, _ = PARAMETERS[name]
            raise ParameterError(
                f"parameter {name} ({desc}) [{unit}] is fixed after initialisation (value "
                f"{self.params[name]!r}); received {value!r}: call fmi2Reset and set it before initialising")
        self.params[name] = value

    def validated(self) -> dict:
        """The parameters, checked; raises ParameterError naming the first bad one."""
        out = {}
        for name, (typ, _, unit, desc, rng) in PARAMETERS.items():
            v = self.params[name]
            if typ == "Integer":
                out[name] = _check_int(name, v, unit, rng, desc)
            else:
                out[name] = check_real(f"parameter {name} ({desc})", v, unit, **rng)
        return out

    def initialize(self, start_time: float = 0.0) -> None:
        """Validate the parameters and build the boundaries (fits included);
        the run starts at ``start_time`` [s] (any finite value)."""
        from ..reference.loads import rectangular_pulse

        start_time = check_real("start time", start_time, "s")
        p = self.validated()
        self.beam, self.p, self.h = beam_from(p), p, p["h"]
        self.model = "timoshenko" if p["model"] == 1 else "euler-bernoulli"
        self.bd = build_boundaries(p, self.causality)
        self.pulse = (rectangular_pulse(p["pulse_impulse"], p["pulse_duration"])
                      if p["pulse_impulse"] != 0 else None)
        self.t0 = start_time
        self._reset_run()
        self.ready = True

    @property
    def t(self) -> float:
        """The port's time [s]: start time + internal steps * h."""
        return self.t0 + self.n_internal * self.h if self.ready else self.t0

    def pulse_force(self, j: int) -> float:
        """The built-in pulse's mean force over internal step j (from the start
        time) [N]: its exact integral over the step divided by h, so that the
        full impulse is delivered for any h."""
        T = self.p["pulse_duration"]
        F0 = self.p["pulse_impulse"] / T
        a = j * self.h
        if a >= T * (1.0 - 1e-9):
            return 0.0
        if a + self.h <= T * (1.0 + 1e-9):
            return F0
        return F0 * (T - a) / self.h

    # ---------------------------------------------------------------- stepping
    def substeps(self, current_time, dt) -> int:
        """The number of internal steps in [current_time, current_time + dt];
        raises InputError unless dt is a positive multiple of h (relative
        tolerance STEP_RTOL) and current_time continues the port's time
        (within TIME_TOL * h)."""
        if not (type(dt) is float and 0.0 < dt < math.inf):
            dt = check_real("communication step size dt", dt, "s", low=0.0, low_open=True, error=InputError)
        current_time = check_real("current communication point", current_time, "s", error=InputError)
        m = dt / self.h
        n_sub = int(round(m))
        if n_sub < 1 or abs(m - n_sub) > STEP_RTOL * m:
            raise InputError(
                f"communication step size dt [s] must be a positive multiple of the internal step "
                f"h = {self.h!r} s; received {dt!r} (ratio {m:.9g}; relative tolerance {STEP_RTOL:g})")
        if abs(current_time - self.t) > TIME_TOL * self.h:
            raise InputError(
                f"current communication point [s] must continue from {self.t!r}; received {current_time!r}")
        return n_sub

    def do_step(self, current_time: float, dt: float) -> None:
        """Advance from current_time by dt; raises InputError (state unchanged)."""
        if self.ready and dt == self.h and self.causality == "admittance" and self.pulse is None:
            # the common case, kept lean (the general path below gives the same
            # result): one internal step, finite float inputs, the rotational
            # port at rest with zero moment, on time
            i = self.inputs
            F, M = i["F"], i["M"]
            bd = self.bd
            if (type(F) is float and F - F == 0.0 and M == 0.0 and bd["moment"].n_steps == 0
                    and abs(current_time - self.t0 - self.n_internal * dt) <= TIME_TOL * dt):
                o = self.outputs
                w1, o["v"] = bd["force"].step(F)
                self._energy += F * (w1 - o["w"])
                o["w"] = w1
                o["energy"] = self._energy
                self.n_internal += 1
                return
        if not self.ready:
            raise InputError("the port is not initialised (parameters were rejected)")
        n_sub = self.substeps(current_time, dt)
        for name, value in self.inputs.items():
            if type(value) is not float or value - value != 0.0:  # NaN and inf give nan
                check_real(f"input {name}", value, self._units[name], error=InputError)
        if self.causality == "admittance":
            self._step_admittance(n_sub)
        else:
            self._step_impedance(n_sub)
        self.outputs["energy"] = self._energy

    def _step_admittance(self, n_sub):
        bf, bm = self.bd["force"], self.bd["moment"]
        F_in, M_in = self.inputs["F"], self.inputs["M"]
        o = self.outputs
        rot = not (M_in == 0.0 and bm.n_steps == 0)  # a rotational port at rest with zero moment stays at rest
        w, v, phi, phid = o["w"], o["v"], o["phi"], o["phi_dot"]
        E = self._energy
        for j in range(n_sub):
            F = F_in
            if self.pulse is not None:
                F += self.pulse_force(self.n_internal + j)
            w1, v = bf.step(F)
            E += F * (w1 - w)
            w = w1
            if rot:
                phi1, phid = bm.step(M_in)
                E += M_in * (phi1 - phi)
                phi = phi1
        self.n_internal += n_sub
        self._energy = E
        o["w"], o["v"], o["phi"], o["phi_dot"] = w, v, phi, phid

    def _step_impedance(self, n_sub):
        bf, bm = self.bd["force"], self.bd["moment"]
        i, p = self.inputs, self._prev_in
        F, M = self.outputs["F"], self.outputs["M"]
        E = self._energy
        for j in range(1, n_sub + 1):
            a = j / n_sub
            w0 = p["w"] + (a - 1.0 / n_sub) * (i["w"] - p["w"])
            w1 = p["w"] + a * (i["w"] - p["w"])
            F1 = bf.step(w1, p["v"] + a * (i["v"] - p["v"]))
            E += 0.5 * (F + F1) * (w1 - w0)
            F = F1
            f0 = p["phi"] + (a - 1.0 / n_sub) * (i["phi"] - p["phi"])
            f1 = p["phi"] + a * (i["phi"] - p["phi"])
            M1 = bm.step(f1, p["phi_dot"] + a * (i["phi_dot"] - p["phi_dot"]))
            E += 0.5 * (M + M1) * (f1 - f0)
            M = M1
        self.n_internal += n_sub
        self._energy = E
        self.outputs["F"], self.outputs["M"] = F, M
        self._prev_in = {k: float(v) for k, v in i.items()}

    # ------------------------------------------------------------------- state
    def get_state(self) -> dict:
        """The full state, as plain numbers and lists (any time after construction)."""
        return {"t0": self.t0, "n_internal": self.n_internal, "energy": self._energy,
                "outputs": dict(self.outputs), "inputs": dict(self.inputs), "prev_in": dict(self._prev_in),
                "params": dict(self.params), "ready": self.ready,
                "bd": None if self.bd is None else {k: _plain(b.get_state()) for k, b in self.bd.items()}}

    def set_state(self, st: dict) -> None:
        """Restore a state of ``get_state``; raises InputError (nothing changed)
        if it does not belong to an instance with these parameters."""
        try:
            same = st["params"] == self.params and bool(st["ready"]) == self.ready
            scalars = (float(st["t0"]), int(st["n_internal"]), float(st["energy"]))
            io = [{k: float(d[k]) for k in ref} for d, ref in
                  ((st["outputs"], self.outputs), (st["inputs"], self.inputs), (st["prev_in"], self._prev_in))]
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a port state: {exc!r}") from None
        if not same:
            raise InputError("the state belongs to an instance with other parameters or another mode "
                             "(initialised or not)")
        if self.bd is not None:
            saved = {k: b.get_state() for k, b in self.bd.items()}
            try:
                for k, b in self.bd.items():
                    b.set_state(_restore(st["bd"][k], saved[k]))
            except (InputError, KeyError, TypeError, ValueError) as exc:
                for k, b in self.bd.items():
                    b.set_state(saved[k])
                raise InputError(f"not a boundary state: {exc}") from None
        self.t0, self.n_internal, self._energy = scalars
        self.outputs.update(io[0])
        self.inputs.update(io[1])
        self._prev_in = io[2]

    @staticmethod
    def to_bytes(state: dict) -> bytes:
        """The documented, versioned state format: a header line
        ``infinite-beam-port-state <version> <sha256 of the parameters>`` and
        the state as JSON (numbers and lists only; floats round-trip exactly)."""
        body = json.dumps(state, sort_keys=True, allow_nan=False)
        return f"{STATE_MAGIC} {STATE_VERSION} {_params_hash(state.get('params', {}))}\n{body}".encode()

    @staticmethod
    def from_bytes(data: bytes) -> dict:
        """Parse ``to_bytes`` output; raises InputError for anything else (it
        never executes or unpickles data)."""
        try:
            head, body = bytes(data).decode("utf-8").split("\n", 1)
            magic, version, digest = head.split(" ")
        except (UnicodeDecodeError, ValueError, TypeError):
            raise InputError("not an infinite-beam port state (no header)") from None
        if magic != STATE_MAGIC or version != str(STATE_VERSION):
            raise InputError(f"not an infinite-beam port state of version {STATE_VERSION} "
                             f"(header {head[:60]!r})")
        try:
            state = json.loads(body)
        except ValueError as exc:
            raise InputError(f"corrupt port state: {exc}") from None
        if not isinstance(state, dict) or _params_hash(state.get("params", {})) != digest:
            raise InputError("corrupt port state: the parameter hash does not match")
        return state


STATE_MAGIC = "infinite-beam-port-state"
STATE_VERSION = 1


def _params_hash(params) -> str:
    return hashlib.sha256(json.dumps(params, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _plain(x):
    """A boundary state as JSON-able numbers and lists."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (np.ndarray, tuple, list)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating,)):
        return float(x)
    return x


def _restore(plain, template):
    """Arrays and tuples of ``template`` rebuilt from their plain lists."""
    if isinstance(template, dict):
        if not isinstance(plain, dict):
            raise TypeError("state entry is not a mapping")
        return {k: _restore(plain[k], v) for k, v in template.items()}
    if isinstance(template, np.ndarray):
        return np.array(plain, dtype=float)
    if isinstance(template, tuple):
        return tuple(plain)
    return plain


def build_boundaries(p: dict, causality: str) -> dict:
    """The two port boundaries ("force", "moment") of validated parameters
    ``p``: the one place where FMU parameters become library objects (the
    pythonfmu FMU steps them, the native FMU exports their matrices)."""
    from ..ports import EulerBernoulliBoundary, TimoshenkoBoundary
    from ..rational.cache import cached_fit
    from ..rational import fit_paper

    beam = beam_from(p)
    model = "timoshenko" if p["model"] == 1 else "euler-bernoulli"
    out = {}
    for dof, spring in (("force", p["k"]), ("moment", p["k_phi"])):
        if model == "euler-bernoulli" and beam.b == 0:
            fit = None
        elif _METHODS[p["fit_method"]] == "paper":
            fit = fit_paper(beam, model=model, dof=dof, order=8 if p["order"] == 0 else p["order"],
                            p0_zero=beam.b == 0)
        else:
            fit = cached_fit(beam, **fit_options(p, dof))
        if model == "timoshenko":
            out[dof] = TimoshenkoBoundary(fit, h=p["h"], causality=causality, spring=spring)
        else:
            out[dof] = EulerBernoulliBoundary(beam, h=p["h"], dof=dof, causality=causality, spring=spring,
                                              scheme=_SCHEMES[p["scheme"]],
                                              history="fast" if p["history"] == 1 else "full",
                                              history_tol=p["history_tol"], fit=fit)
    return out


class SlaveShell:
    """Bind a ``PortModel`` to a pythonfmu ``Fmi2Slave``: declare the variables
    and turn every exception into a logged FMI status.

    pythonfmu turns an exception raised at initialisation into fmi2Fatal (after
    which hosts crash on free/re-instantiate), so initialisation never raises
    here: a rejected parameter is logged as an error at initialisation and
    every later doStep is refused with that message (fmi2Discard)."""

    def __init__(self, slave, causality: str):
        from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Variability, Integer, Real
        from pythonfmu.enums import Fmi2Status

        self.slave = slave
        self.port = PortModel(causality)
        self._status = Fmi2Status
        self._start_time = 0.0
        self._init_error = None
        port = self.port
        for name, (typ, default, unit, desc, _) in PARAMETERS.items():
            if causality == "impedance" and name.startswith("pulse_"):
                continue  # the built-in pulse is a force input
            cls = Integer if typ == "Integer" else Real
            slave.register_variable(cls(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{desc} [{unit}]",
                getter=(lambda n=name: port.params[n]),
                setter=(lambda v, n=name: self._set_parameter(n, v))))
        ins, outs = VARIABLES[causality]
        for name, (unit, desc) in ins.items():
            slave.register_variable(Real(
                name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                description=f"{desc} [{unit}]", getter=(lambda n=name: port.inputs[n]),
                setter=(lambda v, n=name: port.inputs.__setitem__(n, v))))
        for name, (unit, desc) in outs.items():
            slave.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                initial=Fmi2Initial.exact, description=f"{desc} [{unit}]",
                getter=(lambda n=name: port.outputs[n])))

    def _set_parameter(self, name, value):
        try:
            self.port.set_parameter(name, value)
        except ParameterError as exc:  # -> fmi2Error for this call; the value is unchanged
            self.slave.log(str(exc), self._status.error)
            raise

    def setup_experiment(self, start_time):
        self._start_time = float(start_time)

    def exit_initialization_mode(self):
        import warnings

        self._init_error = None
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", RuntimeWarning)
                self.port.initialize(self._start_time)
        except Exception as exc:  # reported, and every doStep is refused (never fmi2Fatal)
            self._init_error = f"initialisation failed: {exc}"
            self.slave.log(self._init_error, self._status.error)
            return
        for w in caught:  # e.g. a fit that does not meet fit_tol: the master's log says so
            self.slave.log(f"warning: {w.message}", self._status.warning)

    def do_step(self, t, dt) -> bool:
        if self._init_error is not None:
            self.slave.log(f"doStep refused: {self._init_error}", self._status.error)
            return False
        try:
            self.port.do_step(t, dt)
            return True
        except Exception as exc:  # -> fmi2Discard with a message; the state is unchanged
            self.slave.log(f"doStep(t = {t!r} s, dt = {dt!r} s) rejected: {exc}", self._status.error)
            return False

    def get_state(self):
        return self.port.get_state()

    def set_state(self, state):
        """Restore a state; a rejected one is logged as an error and changes
        nothing (raising here would make pythonfmu 0.7 return fmi2Fatal)."""
        try:
            if "rejected_state" in state:
                raise InputError(f"the deserialised state was rejected: {state['rejected_state']}")
            self.port.set_state(state)
        except Exception as exc:
            self.slave.log(f"setFMUstate failed, state unchanged: {exc}", self._status.error)

    def state_from_bytes(self, data):
        try:
            return PortModel.from_bytes(data)
        except Exception as exc:
            self.slave.log(f"deSerializeFMUstate failed: {exc}", self._status.error)
            raise
