"""FMI 2.0 co-simulation slave: the infinite beam, impedance port.

A thin shell: the variables and all behaviour come from
``infinite_beam.fmu_port`` (bundled in the FMU's resources). Inputs w [m], v [m/s], phi [rad], phi_dot [rad/s];
outputs F [N], M [N m], energy [J].
Build with ``infinite-beam build-fmu``.
"""
from pythonfmu import DefaultExperiment, Fmi2Slave

from infinite_beam.fmu_port import PortModel, SlaveShell


class InfiniteBeamImpedance(Fmi2Slave):
    author = "infinite-beam"
    description = ("Infinite Timoshenko / Euler-Bernoulli beam on a Winkler bed as an absorbing port "
                   "(impedance: displacement, rotation and their rates in, force and moment out)")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=4.5e-3, step_size=1e-7)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.shell = SlaveShell(self, "impedance")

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
        return PortModel.from_bytes(data)
