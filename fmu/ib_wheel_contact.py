"""FMI 2.0 co-simulation slave: a wheel on a contact spring (coupling partner
of InfiniteBeam in the tests and examples). A thin shell over
``infinite_beam.cosim.wheel.WheelContact``: input w_rail [m]; outputs F_contact
[N] (force on the rail), x [m], x_dot [m/s]."""
import math

import numpy as np
from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real
from pythonfmu.enums import Fmi2Status

from infinite_beam.fmu import slave as fmu_slave
from infinite_beam.cosim.wheel import WHEEL_PARAMETERS, WheelContact

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class WheelOnContactSpring(fmu_slave.SafeAccess, Fmi2Slave):
    author = "infinite-beam"
    description = "Wheel mass on a linear contact spring, excited by a force pulse and/or an irregularity"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=0.01, step_size=1e-6)
        self.params = {k: v[0] for k, v in WHEEL_PARAMETERS.items()}
        self.w_rail = 0.0
        self.wheel = None
        for name, (_, unit, desc, _) in WHEEL_PARAMETERS.items():
            self.register_variable(Real(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{desc} [{unit}]", getter=(lambda n=name: self.params[n]),
                setter=(lambda v, n=name: self.params.__setitem__(n, v))))
        self.register_variable(Real("w_rail", causality=Fmi2Causality.input,
                                    variability=Fmi2Variability.continuous,
                                    description="rail displacement under the wheel [m]"))
        for name, desc in (("F_contact", "contact force on the rail [N]"), ("x", "wheel displacement [m]"),
                           ("x_dot", "wheel velocity [m/s]")):
            self.register_variable(Real(name, causality=Fmi2Causality.output,
                                        variability=Fmi2Variability.continuous, initial=Fmi2Initial.exact,
                                        description=desc, getter=(lambda n=name: self._out(n))))

    def _out(self, name):
        if self.wheel is None:
            return 0.0
        return {"F_contact": self.wheel.F_contact, "x": self.wheel.z[0], "x_dot": self.wheel.z[1]}[name]

    def exit_initialization_mode(self):
        try:
            self.wheel = WheelContact(**self.params)
        except Exception as exc:  # logged; doStep is refused (raising would be fmi2Fatal)
            self.wheel = None
            self.log(f"initialisation failed: {exc}", Fmi2Status.error)

    # ------------------------------------------------------------ state (rollback)
    def _get_fmu_state(self):
        w = self.wheel
        return {"params": dict(self.params), "ready": w is not None, "w_rail": float(self.w_rail),
                **({"z": w.z.tolist(), "t": w.t, "F_contact": w.F_contact} if w is not None else {})}

    def _set_fmu_state(self, state):
        """Restore ``_get_fmu_state``; a state that is not one of this wheel is logged and changes nothing
        (raising here would make pythonfmu 0.7 return fmi2Fatal)."""
        try:
            if "rejected_state" in state:
                raise ValueError(f"the deserialised state was rejected: {state['rejected_state']}")
            if state.get("params") != self.params or bool(state.get("ready")) != (self.wheel is not None):
                raise ValueError("the state belongs to an instance with other parameters or another mode")
            values = [float(state["w_rail"])]
            if self.wheel is not None:
                z = [float(v) for v in state["z"]]
                values += [*z, float(state["t"]), float(state["F_contact"])]
                if len(z) != 2:
                    raise ValueError("not a wheel state")
            if not all(math.isfinite(v) for v in values):
                raise ValueError("a state value is not finite")
        except (KeyError, TypeError, ValueError) as exc:
            self.log(f"setFMUstate failed, state unchanged: {exc}", Fmi2Status.error)
            return
        self.w_rail = values[0]
        if self.wheel is not None:
            self.wheel.z, self.wheel.t, self.wheel.F_contact = np.array(values[1:3]), values[3], values[4]

    _fmu_state_to_bytes = staticmethod(fmu_slave.state_to_bytes)
    _fmu_state_from_bytes = staticmethod(fmu_slave.state_from_bytes)

    def do_step(self, current_time, step_size):
        if self.wheel is None:
            self.log("doStep refused: the initialisation failed", Fmi2Status.discard)
            return False
        try:
            self.wheel.step(step_size, self.w_rail)
            return True
        except Exception as exc:
            self.log(f"doStep rejected: {exc}", Fmi2Status.discard)
            return False
