"""The one pythonfmu slave class of the port FMUs.

The slave scripts under ``fmu/`` only name the causality; everything else
(variables, statuses, state) is here and in ``fmu_port``. Imported only when
an FMU is built or run (it needs pythonfmu).
"""
from __future__ import annotations

from pythonfmu import DefaultExperiment, Fmi2Slave

from .port import DEFAULT_STEP, PortModel, SlaveShell

__all__ = ["PortSlave", "pin_module_globals"]

_PINNED = []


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

_DESCRIPTION = {
    "admittance": "force and moment in, displacement and rotation out",
    "impedance": "displacement, rotation and their rates in, force and moment out",
}


class PortSlave(Fmi2Slave):
    """FMI 2.0 co-simulation slave of the infinite beam at a port."""

    causality = "admittance"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.author = "infinite-beam"
        self.description = ("Infinite Timoshenko / Euler-Bernoulli beam on a Winkler bed as an absorbing "
                            f"port ({self.causality}: {_DESCRIPTION[self.causality]})")
        # Fig. 5 of Ruge & Birk (2007) with the start values b = 0, k = 5e8,
        # pulse_impulse = 1, pulse_duration = 1e-6 (docs/fmu.md)
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=4.5e-3, step_size=DEFAULT_STEP)
        self.shell = SlaveShell(self, self.causality)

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

    @staticmethod
    def _fmu_state_to_bytes(state):
        return PortModel.to_bytes(state)

    @staticmethod
    def _fmu_state_from_bytes(data):
        # an exception here crashes pythonfmu 0.7's wrapper: a bad blob becomes
        # a marker that fmi2SetFMUstate refuses (fmi2Error with the message)
        try:
            return PortModel.from_bytes(data)
        except Exception as exc:
            return {"rejected_state": str(exc)}
