"""pythonfmu slaves of the co-simulation components (``models``): the slave
scripts ``fmu/infinite_beam_vehicle.py`` and ``fmu/infinite_beam_track.py``
only name the model class. As for the port FMUs, nothing raises into
pythonfmu at initialisation (a rejected parameter is logged and every doStep
refused with fmi2Discard), a rejected step leaves the state unchanged, and the
serialised state is the documented JSON format of the port FMUs."""
from __future__ import annotations

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from ..exceptions import InputError
from ..fmu.slave import SafeAccess, state_from_bytes, state_to_bytes
from .models import TrackModel, VehicleModel

__all__ = ["ComponentSlave", "VehicleSlave", "TrackSlave"]


class ComponentSlave(SafeAccess, Fmi2Slave):
    """A co-simulation component (``model_class``) as an FMI 2.0 slave."""

    model_class = VehicleModel
    what = ""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.author = "infinite-beam"
        self.description = self.what
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=0.5, step_size=5e-5)
        m = self.m = self.model_class()
        self._start, self._error = 0.0, None
        for name, (typ, _, unit, desc, _) in m.PARAMETERS.items():
            cls = Integer if typ == "Integer" else Real
            self.register_variable(cls(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                       description=f"{desc} [{unit}]", getter=(lambda n=name: m.params[n]),
                                       setter=(lambda v, n=name: self._set_parameter(n, v))))
        for name, (unit, desc) in m.INPUTS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                                        description=f"{desc} [{unit}]", getter=(lambda n=name: m.inputs[n]),
                                        setter=(lambda v, n=name: m.inputs.__setitem__(n, v))))
        for name, (unit, desc) in m.OUTPUTS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                                        initial=Fmi2Initial.exact, description=f"{desc} [{unit}]",
                                        getter=(lambda n=name: m.outputs[n])))

    def _set_parameter(self, name, value):
        self.m.set_parameter(name, value)  # a refused value: logged by SafeAccess, unchanged

    def setup_experiment(self, start_time, stop_time, tolerance):
        self._start = float(start_time)

    def exit_initialization_mode(self):
        self._error = None
        try:
            self.m.initialize(self._start)
        except Exception as exc:  # logged; every doStep is then refused (never fmi2Fatal)
            self._error = f"initialisation failed: {exc}"
            self.log(self._error, Fmi2Status.error)

    def do_step(self, current_time, step_size):
        if self._error is not None:
            self.log(f"doStep refused: {self._error}", Fmi2Status.discard)
            return False
        try:
            self.m.do_step(current_time, step_size)
            return True
        except Exception as exc:  # -> fmi2Discard; the model raises before it changes its state
            self.log(f"doStep(t = {current_time!r} s, dt = {step_size!r} s) rejected: {exc}", Fmi2Status.discard)
            return False

    def _get_fmu_state(self):
        return self.m.get_state()

    def _set_fmu_state(self, state):
        try:
            if "rejected_state" in state:
                raise InputError(f"the deserialised state was rejected: {state['rejected_state']}")
            if state.get("params") != self.m.params:
                raise InputError("the state belongs to an instance with other parameters")
            self.m.set_state(state)
        except Exception as exc:
            self.log(f"setFMUstate failed, state unchanged: {exc}", Fmi2Status.error)

    _fmu_state_to_bytes = staticmethod(state_to_bytes)
    _fmu_state_from_bytes = staticmethod(state_from_bytes)


class VehicleSlave(ComponentSlave):
    model_class = VehicleModel
    what = ("Vehicle (two-axle bogie or wheel, per rail) for vehicle-track co-simulation: contact forces in, "
            "wheel predictors out (docs/cosimulation.md)")


class TrackSlave(ComponentSlave):
    model_class = TrackModel
    what = ("Track section (rail elements, continuous or discrete supports, Hertz contacts, rail irregularity) "
            "coupled to end FMUs and a vehicle FMU (docs/cosimulation.md)")
