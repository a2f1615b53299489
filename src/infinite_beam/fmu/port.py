"""The infinite beam at an FMU port: parameters, sub-stepping, energy, state.

``PortModel`` is everything an FMI 2.0
co-simulation slave needs, with no dependency on pythonfmu: the FMU scripts
under ``fmu/`` are thin shells that declare the variables
(``parameters.VARIABLES``) and forward to it through the one slave ``slave.Slave``
(``component`` is the protocol).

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

from ..checks import check_real
from ..exceptions import InputError, ParameterError
from ..reference.loads import rectangular_pulse
from .parameters import (DEFAULT_STEP, PARAMETERS, STEP_RTOL, STEP_ULPS, TIME_TOL, VARIABLES, beam_from,
                         build_boundaries, internal_steps, validated)

__all__ = ["PortModel", "STATE_MAGIC", "STATE_VERSION"]

class PortModel:
    """Both DOFs of the infinite beam at one port, stepped as an FMU needs.

    Parameters
    ----------
    causality : {"admittance", "impedance"}
    """

    #: the parameter and variable tables of this kind of port (``parameters``)
    PARAMETERS, VARIABLES = PARAMETERS, VARIABLES
    #: the FMU's default experiment (start, stop, step [s]): Fig. 5 of Ruge & Birk (2007) with the start
    #: values of ``cases.FIG5`` (docs/fmu.md)
    EXPERIMENT = (0.0, 4.5e-3, DEFAULT_STEP)
    WHAT = "port"
    _DOING = {"admittance": "force and moment in, displacement and rotation out",
              "impedance": "displacement, rotation and their rates in, force and moment out"}

    def __init__(self, causality: str = "admittance"):
        if causality not in self.VARIABLES:
            raise ParameterError(f"causality must be one of {tuple(self.VARIABLES)}; received {causality!r}")
        self.causality = causality
        self._point_admittance = causality == "admittance" and type(self) is PortModel
        self.params = {name: spec[1] for name, spec in self.PARAMETERS.items()}
        ins, outs = self.VARIABLES[causality]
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

    # ---------------------------------------------------- the component protocol
    @property
    def description(self) -> str:
        return (f"Infinite Timoshenko / Euler-Bernoulli beam on a Winkler bed as an absorbing {self.WHAT} "
                f"({self.causality}: {self._DOING[self.causality]})")

    def parameter_table(self) -> dict:
        """The FMU's parameters (the impedance port has no built-in pulse: its load is an output)."""
        return {n: spec for n, spec in self.PARAMETERS.items()
                if not (self.causality == "impedance" and n.startswith("pulse_"))}

    def input_table(self) -> dict:
        return self.VARIABLES[self.causality][0]

    def output_table(self) -> dict:
        return self.VARIABLES[self.causality][1]

    # -------------------------------------------------------------- parameters
    def set_parameter(self, name, value):
        """Set a parameter before initialisation; afterwards it is fixed
        (setting another value raises ParameterError, nothing changes)."""
        if name not in self.PARAMETERS:
            raise ParameterError(f"unknown parameter {name!r}")
        if self.ready and value != self.params[name]:
            typ, _, unit, desc, _ = self.PARAMETERS[name]
            raise ParameterError(
                f"parameter {name} ({desc}) [{unit}] is fixed after initialisation (value "
                f"{self.params[name]!r}); received {value!r}: call fmi2Reset and set it before initialising")
        self.params[name] = value

    def validated(self) -> dict:
        """The parameters, checked; raises ParameterError naming the first bad one."""
        return validated(self.params, self.PARAMETERS)

    def initialize(self, start_time: float = 0.0) -> None:
        """Validate the parameters and build the boundaries (fits included);
        the run starts at ``start_time`` [s] (any finite value)."""
        start_time = check_real("start time", start_time, "s")
        p = self.validated()
        self.beam, self.p, self.h = beam_from(p), p, p["h"]
        self.model = "timoshenko" if p["model"] == 1 else "euler-bernoulli"
        self.bd = self._build(p)
        self.pulse = (rectangular_pulse(p["pulse_impulse"], p["pulse_duration"])
                      if p["pulse_impulse"] != 0 else None)
        self.t0 = start_time
        self._reset_run()
        self.ready = True

    def _build(self, p: dict) -> dict:
        """The boundary objects of validated parameters p (by name)."""
        return build_boundaries(p, self.causality)

    @property
    def t(self) -> float:
        """The port's time [s]: start time + internal steps * h."""
        return self.t0 + self.n_internal * self.h if self.ready else self.t0

    def pulse_force(self, j: int, impulse: float | None = None) -> float:
        """The built-in pulse's mean force over internal step j (from the start
        time) [N]: its exact integral over the step divided by h, so that the
        full impulse is delivered for any h. ``impulse`` [N s] (default the
        parameter pulse_impulse) over pulse_duration."""
        T = self.p["pulse_duration"]
        F0 = (self.p["pulse_impulse"] if impulse is None else impulse) / T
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
        tolerance of ``parameters.internal_steps``) and current_time continues the port's time
        (within TIME_TOL * h)."""
        if not (type(dt) is float and 0.0 < dt < math.inf):
            dt = check_real("communication step size dt", dt, "s", low=0.0, low_open=True, error=InputError)
        current_time = check_real("current communication point", current_time, "s", error=InputError)
        n_sub = internal_steps(current_time, dt, self.h)
        if n_sub is None:
            raise InputError(
                f"communication step size dt [s] must be a positive multiple of the internal step "
                f"h = {self.h!r} s; received {dt!r} (ratio {dt / self.h:.9g}; tolerance {STEP_RTOL:g} relative "
                f"+ {STEP_ULPS} ulp of t + dt)")
        if abs(current_time - self.t) > TIME_TOL * self.h:
            raise InputError(
                f"current communication point [s] must continue from {self.t!r}; received {current_time!r}")
        return n_sub

    def do_step(self, current_time: float, dt: float) -> None:
        """Advance from current_time by dt; raises InputError (state unchanged)."""
        if self.ready and dt == self.h and self._point_admittance and self.pulse is None:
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
        values = [scalars[0], scalars[2], *(v for d in io for v in d.values())]
        if not all(math.isfinite(v) for v in values) or scalars[1] < 0:
            raise InputError("not a port state: a time, energy, input or output is not finite (or a step count "
                             "is negative)")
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
            state = json.loads(body, parse_constant=_no_constant)  # NaN, Infinity: refused
        except ValueError as exc:
            raise InputError(f"corrupt port state: {exc}") from None
        if not isinstance(state, dict) or _params_hash(state.get("params", {})) != digest:
            raise InputError("corrupt port state: the parameter hash does not match")
        return state


def _no_constant(name):
    raise ValueError(f"{name} is not a number of a state")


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
        arr = np.array(plain, dtype=float)  # (its shape: the boundary's set_state checks it)
        if not np.all(np.isfinite(arr)):
            raise ValueError("a state array holds a value that is not finite")
        return arr
    if isinstance(template, tuple):
        return tuple(plain)
    return plain


