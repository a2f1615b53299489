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
* The internal step h divides dt (h = 0: h = the first communication step);
  dt may change from step to step as long as it is a multiple of h.
* An optional built-in pulse (``pulse_impulse`` [N s] over
  ``pulse_duration`` [s], added to F; midpoint value per internal step)
  reproduces the paper's Eq. (82) load without an input file.

Outputs after doStep(t, dt) are the port quantities at t + dt, and
``energy`` = integral of F v + M phi_dot dt since the start [J] (exact for the
admittance port, trapezoidal in the impedance port).
"""
from __future__ import annotations

import math
import pickle

import numpy as np

from .beam import Beam, uic60
from .exceptions import InputError, ParameterError, check_real

__all__ = ["PortModel", "PARAMETERS", "VARIABLES", "SlaveShell"]

_D = uic60()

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
    "h": ("Real", 0.0, "s", "internal time step; 0 = the first communication step", dict(low=0.0)),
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
                tol=p["fit_tol"], spring=p["k"] if dof == "force" else p["k_phi"], horizon=p["fit_horizon"])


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

    # -------------------------------------------------------------- parameters
    def set_parameter(self, name, value):
        if name not in PARAMETERS:
            raise ParameterError(f"unknown parameter {name!r}")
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

    def initialize(self) -> None:
        """Validate the parameters and build the boundaries (fits included)."""
        from .boundary import EulerBernoulliBoundary, TimoshenkoBoundary
        from .fit_cache import cached_fit
        from .fitting import fit_paper
        from .loads import rectangular_pulse

        p = self.validated()
        beam = beam_from(p)
        self.beam = beam
        self.p = p
        self.h = p["h"] if p["h"] > 0 else None
        self.model = "timoshenko" if p["model"] == 1 else "euler-bernoulli"
        order = "auto" if p["order"] == 0 else p["order"]
        method = _METHODS[p["fit_method"]]
        self._fits = {}
        for dof, spring in (("force", p["k"]), ("moment", p["k_phi"])):
            if self.model == "euler-bernoulli" and beam.b == 0:
                self._fits[dof] = None
            elif method == "paper":
                self._fits[dof] = fit_paper(beam, model=self.model, dof=dof,
                                            order=8 if order == "auto" else order, p0_zero=beam.b == 0)
            else:
                self._fits[dof] = cached_fit(beam, **fit_options(p, dof))
        self._make = lambda h: {
            dof: (TimoshenkoBoundary(self._fits[dof], h=h, causality=self.causality, spring=spring)
                  if self.model == "timoshenko" else
                  EulerBernoulliBoundary(beam, h=h, dof=dof, causality=self.causality, spring=spring,
                                         scheme=_SCHEMES[p["scheme"]],
                                         history="fast" if p["history"] == 1 else "full",
                                         history_tol=p["history_tol"], fit=self._fits[dof]))
            for dof, spring in (("force", p["k"]), ("moment", p["k_phi"]))}
        self.bd = self._make(self.h) if self.h is not None else None
        self.pulse = (rectangular_pulse(p["pulse_impulse"], p["pulse_duration"])
                      if p["pulse_impulse"] != 0 else None)
        self.t = 0.0
        self.n_internal = 0
        self._prev_in = {name: 0.0 for name in self.inputs}
        self._energy = 0.0
        for name in self.outputs:
            self.outputs[name] = 0.0
        self.ready = True

    # ---------------------------------------------------------------- stepping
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
                    and abs(current_time - self.t) <= 1e-9 * (dt + abs(self.t))):
                o = self.outputs
                w1, o["v"] = bd["force"].step(F)
                self._energy += F * (w1 - o["w"])
                o["w"] = w1
                o["energy"] = self._energy
                self.n_internal += 1
                self.t += dt
                return
        if not self.ready:
            raise InputError("the port is not initialised (parameters were rejected)")
        if not (type(dt) is float and 0.0 < dt < math.inf):
            dt = check_real("communication step size dt", dt, "s", low=0.0, low_open=True, error=InputError)
        for name, value in self.inputs.items():
            if type(value) is not float or value - value != 0.0:  # NaN and inf give nan
                check_real(f"input {name}", value, self._units[name], error=InputError)
        if self.bd is None:  # h = 0: the first communication step sets the internal step
            self.h = dt
            self.bd = self._make(dt)
        if dt == self.h:
            n_sub = 1
        else:
            m = dt / self.h
            n_sub = int(round(m))
            if n_sub < 1 or abs(m - n_sub) > 1e-9 * max(m, 1.0):
                raise InputError(
                    f"communication step size dt [s] must be a positive multiple of the internal step "
                    f"h = {self.h!r} s; received {dt!r} (ratio {m:.9g})")
        if abs(current_time - self.t) > 1e-9 * (dt + abs(self.t)):
            raise InputError(
                f"current communication point [s] must continue from {self.t!r}; received {current_time!r}")
        if self.causality == "admittance":
            self._step_admittance(n_sub)
        else:
            self._step_impedance(n_sub)
        self.t += dt
        self.outputs["energy"] = self._energy

    def _step_admittance(self, n_sub):
        bf, bm = self.bd["force"], self.bd["moment"]
        F_in, M_in = self.inputs["F"], self.inputs["M"]
        o = self.outputs
        pulse = self.pulse
        rot = not (M_in == 0.0 and bm.n_steps == 0)  # a rotational port at rest with zero moment stays at rest
        w, v, phi, phid = o["w"], o["v"], o["phi"], o["phi_dot"]
        E = self._energy
        for j in range(n_sub):
            F = F_in
            if pulse is not None:
                tm = (self.n_internal + j + 0.5) * self.h
                if tm < pulse.step_times[-1]:
                    F += pulse.steps[0]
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
        st = {"t": self.t, "n_internal": self.n_internal, "energy": self._energy, "h": self.h,
              "outputs": dict(self.outputs), "inputs": dict(self.inputs), "prev_in": dict(self._prev_in),
              "params": dict(self.params), "ready": self.ready,
              "bd": None if self.bd is None else {k: b.get_state() for k, b in self.bd.items()}}
        return st

    def set_state(self, st: dict) -> None:
        if not self.ready:
            raise InputError("the port is not initialised")
        if st["params"] != self.params:
            raise InputError("the state belongs to an instance with other parameters")
        if st["bd"] is not None:
            if self.bd is None or self.h != st["h"]:
                self.h = st["h"]
                self.bd = self._make(self.h)
            for k, b in self.bd.items():
                b.set_state(st["bd"][k])
        else:
            self.bd = None if self.p["h"] == 0 else self.bd
        self.t, self.n_internal, self._energy = st["t"], st["n_internal"], st["energy"]
        self.outputs.update(st["outputs"])
        self.inputs.update(st["inputs"])
        self._prev_in = dict(st["prev_in"])

    @staticmethod
    def to_bytes(state: dict) -> bytes:
        return pickle.dumps(state, protocol=4)

    @staticmethod
    def from_bytes(data: bytes) -> dict:
        return pickle.loads(data)


class SlaveShell:
    """Bind a ``PortModel`` to a pythonfmu ``Fmi2Slave``: declare the variables
    (units in the descriptions, outputs exact/continuous) and catch every
    exception, turning it into a logged FMI status."""

    def __init__(self, slave, causality: str):
        from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Variability, Integer, Real
        from pythonfmu.enums import Fmi2Status

        self.slave = slave
        self.port = PortModel(causality)
        self._status = Fmi2Status
        port = self.port
        for name, (typ, default, unit, desc, _) in PARAMETERS.items():
            if causality == "impedance" and name.startswith("pulse_"):
                continue  # the built-in pulse is a force input
            cls = Integer if typ == "Integer" else Real
            slave.register_variable(cls(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{desc} [{unit}]",
                getter=(lambda n=name: port.params[n]),
                setter=(lambda v, n=name: port.set_parameter(n, v))))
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

    def exit_initialization_mode(self):
        import warnings

        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", RuntimeWarning)
                self.port.initialize()
        except Exception as exc:  # every failure is reported, then initialisation fails
            self.slave.log(f"initialisation failed: {exc}", self._status.error)
            raise
        for w in caught:  # e.g. a fit that does not meet fit_tol: the master's log says so
            self.slave.log(f"warning: {w.message}", self._status.warning)

    def do_step(self, t, dt) -> bool:
        try:
            self.port.do_step(t, dt)
            return True
        except Exception as exc:  # -> fmi2Discard with a message; the state is unchanged
            self.slave.log(f"doStep(t = {t!r} s, dt = {dt!r} s) rejected: {exc}", self._status.error)
            return False

    def get_state(self):
        return self.port.get_state()

    def set_state(self, state):
        try:
            self.port.set_state(state)
        except Exception as exc:
            self.slave.log(f"setFMUstate failed: {exc}", self._status.error)
            raise
