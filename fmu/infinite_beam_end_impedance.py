"""FMI 2.0 co-simulation slave: the end of a semi-infinite beam, impedance port.

Inputs w [m], v [m/s], phi [rad], phi_dot [rad/s] of the end; outputs F [N], M [N m], energy [J] and the
super-element of the next step K11 [N/m], K12 [N/rad], K21 [N], K22 [N m/rad], F_hist [N], M_hist [N m].
Everything is ``infinite_beam.fmu.slave.EndSlave`` (bundled in the FMU's
resources). Build with ``infinite-beam build-fmu --end --causality impedance``.
"""
from infinite_beam.fmu import slave as fmu_slave

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class InfiniteBeamEndImpedance(fmu_slave.EndSlave):
    causality = "impedance"
