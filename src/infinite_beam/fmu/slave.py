"""The one pythonfmu slave class of the port FMUs.

The slave scripts under ``fmu/`` only name the causality; everything else
(variables, statuses, state) is here (``SlaveShell`` binds a ``port.PortModel``
to pythonfmu) and in ``port``. Imported only when an FMU is built or run (it
needs pythonfmu).
"""
from __future__ import annotations

import warnings

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from ..exceptions import InputError
from .end_port import EndPortModel
from .parameters import DEFAULT_STEP
from .port import PortModel

__all__ = ["PortSlave", "EndSlave", "SlaveShell", "SafeAccess", "pin_module_globals", "state_to_bytes", "state_from_bytes"]

_PINNED = []


def state_to_bytes(state: dict) -> bytes:
    """The serialised FMU state: ``PortModel.to_bytes`` (one format for every FMU of the package)."""
    return PortModel.to_bytes(state)


def state_from_bytes(data) -> dict:
    """``PortModel.from_bytes``, or a marker that fmi2SetFMUstate refuses (fmi2Error with the
    message): an exception here crashes pythonfmu 0.7's wrapper."""
    try:
        return PortModel.from_bytes(data)
    except Exception as exc:
        return {"rejected_state": str(exc)}


def pin_module_globals(g: dict) -> None:
    """Hold one reference to a slave script's globals per execution of it.

    pythonfmu 0.7 (``findClass``, run at every ``fmi2Instantiate``) executes
    the script once more and then releases a reference to the script
    module's dict that it never took. Each execution calls this once, so the
    two balance; without it the dict is freed after a few instances and the
    next ``fmi2Instantiate`` in the process fails ("module has no attribute")
    or crashes the host. Costs one list slot per instantiation.
    """
    _PINNED.append(g)


class SafeAccess:
    """Get/set of variables that never raise into pythonfmu (mixed into every slave).

    pythonfmu 0.7 answers any Python exception with fmi2Fatal *and* releases
    its reference to the slave instance (``cleanPyObject``), so the host's
    next call uses a freed object and crashes, sooner or later (after a
    garbage collection). An unknown value reference, a variable of another
    type or a refused value (a parameter after initialisation) is therefore
    logged as an error and skipped: the call returns, the instance stays
    whole, and a getter gives 0 for the reference it does not know."""

    def _access(self, kind, vrs, values=None):
        out = []
        for i, vr in enumerate(vrs):
            var = self.vars.get(vr)
            try:
                if var is None or type(var).__name__ != kind:
                    raise InputError(f"no {kind} variable has the value reference {vr}")
                if values is None:
                    out.append(_CAST[kind](var.getter()))
                elif var.setter is None:
                    raise InputError(f"{var.name} is an output: it cannot be set")
                else:
                    var.setter(values[i])
            except Exception as exc:  # logged; never into pythonfmu (see the class docstring)
                self.log(f"{'get' if values is None else 'set'}{kind}(vr = {vr}) refused: {exc}", Fmi2Status.error)
                out.append(_CAST[kind]())
        return out if values is None else None

    def get_real(self, vrs):
        return self._access("Real", vrs)

    def set_real(self, vrs, values):
        self._access("Real", vrs, values)

    def get_integer(self, vrs):
        return self._access("Integer", vrs)

    def set_integer(self, vrs, values):
        self._access("Integer", vrs, values)

    def get_boolean(self, vrs):
        return self._access("Boolean", vrs)

    def set_boolean(self, vrs, values):
        self._access("Boolean", vrs, values)

    def get_string(self, vrs):
        return self._access("String", vrs)

    def set_string(self, vrs, values):
        self._access("String", vrs, values)


_CAST = {"Real": float, "Integer": int, "Boolean": bool, "String": str}


class SlaveShell:
    """Bind a ``PortModel`` to a pythonfmu ``Fmi2Slave``: declare the variables
    and turn every exception into a logged FMI status.

    pythonfmu turns an exception raised at initialisation into fmi2Fatal (after
    which hosts crash on free/re-instantiate), so initialisation never raises
    here: a rejected parameter is logged as an error at initialisation and
    every later doStep is refused with that message (fmi2Discard)."""

    def __init__(self, slave, causality: str, port_class=PortModel):
        self.slave = slave
        self.port = port_class(causality)
        self._status = Fmi2Status
        self._start_time = 0.0
        self._init_error = None
        port = self.port
        for name, (typ, default, unit, desc, _) in port.PARAMETERS.items():
            if causality == "impedance" and name.startswith("pulse_"):
                continue  # the built-in pulse is a force input
            cls = Integer if typ == "Integer" else Real
            slave.register_variable(cls(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{desc} [{unit}]",
                getter=(lambda n=name: port.params[n]),
                setter=(lambda v, n=name: self._set_parameter(n, v))))
        ins, outs = port.VARIABLES[causality]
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
        """Refused values raise ParameterError: ``SafeAccess`` logs them as errors
        and leaves the value unchanged (raising into pythonfmu would be fatal)."""
        self.port.set_parameter(name, value)

    def setup_experiment(self, start_time):
        self._start_time = float(start_time)

    def exit_initialization_mode(self):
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
            self.slave.log(f"doStep refused: {self._init_error}", self._status.discard)
            return False
        try:
            self.port.do_step(t, dt)
            return True
        except Exception as exc:  # -> fmi2Discard with a message; the state is unchanged
            self.slave.log(f"doStep(t = {t!r} s, dt = {dt!r} s) rejected: {exc}", self._status.discard)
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


_DESCRIPTION = {
    "admittance": "force and moment in, displacement and rotation out",
    "impedance": "displacement, rotation and their rates in, force and moment out",
}


class PortSlave(SafeAccess, Fmi2Slave):
    """FMI 2.0 co-simulation slave of the infinite beam at a port."""

    causality = "admittance"
    port_class = PortModel
    what = "port"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.author = "infinite-beam"
        self.description = (f"Infinite Timoshenko / Euler-Bernoulli beam on a Winkler bed as an absorbing "
                            f"{self.what} ({self.causality}: {_DESCRIPTION[self.causality]})")
        # Fig. 5 of Ruge & Birk (2007) with the start values b = 0, k = 5e8,
        # pulse_impulse = 1, pulse_duration = 1e-6 (docs/fmu.md)
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=4.5e-3, step_size=DEFAULT_STEP)
        self.shell = SlaveShell(self, self.causality, self.port_class)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.shell.setup_experiment(start_time)

    def exit_initialization_mode(self):
        self.shell.exit_initialization_mode()

    def do_step(self, current_time, step_size):
        return self.shell.do_step(current_time, step_size)

    def _get_fmu_state(self):
        return self.shell.get_state()

    def _set_fmu_state(self, state):
        self.shell.set_state(state)

    _fmu_state_to_bytes = staticmethod(state_to_bytes)
    _fmu_state_from_bytes = staticmethod(state_from_bytes)


class EndSlave(PortSlave):
    """FMI 2.0 co-simulation slave of the semi-infinite beam end (the 2 x 2 end;
    impedance: with the super-element outputs)."""

    port_class = EndPortModel
    what = "end of a semi-infinite beam"
