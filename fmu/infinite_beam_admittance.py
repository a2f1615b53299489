"""FMI 2.0 co-simulation slave: the infinite beam, admittance port.

A thin shell: the variables and all behaviour come from
``infinite_beam.fmu_port`` (bundled in the FMU's resources). Inputs F [N],
M [N m]; outputs w [m], v [m/s], phi [rad], phi_dot [rad/s], energy [J].
Build with ``infinite-beam build-fmu``.
"""
from pythonfmu import DefaultExperiment, Fmi2Slave

from infinite_beam.fmu_port import PortModel, SlaveShell


class InfiniteBeam(Fmi2Slave):
    author = "infinite-beam"
    description = ("Infinite Timoshenko / Euler-Bernoulli beam on a Winkler bed as an absorbing port "
                   "(admittance: force and moment in, displacement and rotation out)")
    # Fig. 5 of Ruge & Birk (2007) with the start values b = 0, k = 5e8,
    # pulse_impulse = 1, pulse_duration = 1e-6 (see README)
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=4.5e-3, step_size=1e-7)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.shell = SlaveShell(self, "admittance")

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
