"""The one pythonfmu slave class of every FMU of the project (``Slave``).

The slave scripts under ``fmu/`` only name the component (``component``) and
the causality; everything else (variables, statuses, state) is here and in the
component. Imported only when an FMU is built or run (it needs pythonfmu).
"""
from __future__ import annotations

import warnings

import scipy.signal  # noqa: F401  imported when the FMU loads: fmu/exit_guard.py, "Module order"
from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from ..exceptions import InputError
from .component import component
from .exit_guard import guard_library_exit
from .port import PortModel

__all__ = ["Slave", "SafeAccess", "pin_module_globals", "state_to_bytes", "state_from_bytes"]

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


class Slave(SafeAccess, Fmi2Slave):
    """The one pythonfmu slave of the project: any component (``component``:
    the point port, the end, the vehicle, the track, the wheel) as an FMI 2.0
    co-simulation slave. A slave script under ``fmu/`` only names the kind and
    the causality.

    Nothing raises into pythonfmu (which would answer fmi2Fatal, after which
    hosts crash on free or re-instantiate): a rejected parameter is logged as an
    error at initialisation and every later doStep is refused with that message
    (fmi2Discard); a rejected step (fmi2Discard) or state (logged as an error)
    changes nothing; warnings at initialisation (a fit missing its tolerance)
    reach the master's log."""

    kind = "point"
    causality = None

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        try:  # a clean exit of a Python host (pythonfmu 0.7 double-frees at exit otherwise)
            guard_library_exit(self.resources)
        except Exception as exc:  # never into pythonfmu; the run itself is unaffected
            self.log(f"warning: exit guard not installed: {exc}", Fmi2Status.warning)
        m = self.m = component(self.kind, self.causality)
        self.author = "infinite-beam"
        self.description = m.description
        start, stop, step = m.EXPERIMENT
        self.default_experiment = DefaultExperiment(start_time=start, stop_time=stop, step_size=step)
        self._start, self._error = 0.0, None
        for name, spec in m.parameter_table().items():
            cls = Integer if spec.type == "Integer" else Real
            self.register_variable(cls(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{spec.description} [{spec.unit}]", getter=(lambda n=name: m.params[n]),
                setter=(lambda v, n=name: m.set_parameter(n, v))))  # refused: logged by SafeAccess
        for name, (unit, desc) in m.input_table().items():
            self.register_variable(Real(
                name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                description=f"{desc} [{unit}]", getter=(lambda n=name: m.inputs[n]),
                setter=(lambda v, n=name: m.inputs.__setitem__(n, v))))
        for name, (unit, desc) in m.output_table().items():
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                initial=Fmi2Initial.exact, description=f"{desc} [{unit}]", getter=(lambda n=name: m.outputs[n])))

    def setup_experiment(self, start_time, stop_time, tolerance):
        self._start = float(start_time)

    def exit_initialization_mode(self):
        self._error = None
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", RuntimeWarning)
                self.m.initialize(self._start)
        except Exception as exc:  # reported, and every doStep is refused (never fmi2Fatal)
            self._error = f"initialisation failed: {exc}"
            self.log(self._error, Fmi2Status.error)
            return
        for w in caught:  # e.g. a fit that does not meet fit_tol: the master's log says so
            self.log(f"warning: {w.message}", Fmi2Status.warning)

    def do_step(self, current_time, step_size):
        if self._error is not None:
            self.log(f"doStep refused: {self._error}", Fmi2Status.discard)
            return False
        try:
            self.m.do_step(current_time, step_size)
            return True
        except Exception as exc:  # -> fmi2Discard with a message; the state is unchanged
            self.log(f"doStep(t = {current_time!r} s, dt = {step_size!r} s) rejected: {exc}", Fmi2Status.discard)
            return False

    def _get_fmu_state(self):
        return self.m.get_state()

    def _set_fmu_state(self, state):
        """Restore a state; a rejected one is logged as an error and changes nothing
        (raising here would make pythonfmu 0.7 return fmi2Fatal)."""
        try:
            if "rejected_state" in state:
                raise InputError(f"the deserialised state was rejected: {state['rejected_state']}")
            self.m.set_state(state)
        except Exception as exc:
            self.log(f"setFMUstate failed, state unchanged: {exc}", Fmi2Status.error)

    _fmu_state_to_bytes = staticmethod(state_to_bytes)
    _fmu_state_from_bytes = staticmethod(state_from_bytes)
