"""FMI 2.0 co-simulation slave: the end of a semi-infinite beam, admittance port.

Inputs F [N], M [N m] on the end; outputs w [m], v [m/s], phi [rad], phi_dot [rad/s], energy [J].
Everything is ``infinite_beam.fmu.slave.Slave`` with the component
``end`` (bundled in the FMU's resources). Build with ``infinite-beam build-fmu --end``.
"""
import ib_bootstrap

ib_bootstrap.own_package()  # not a copy of the package from a deleted FMU folder

from infinite_beam.fmu import slave as fmu_slave  # noqa: E402

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class InfiniteBeamEnd(fmu_slave.Slave):
    kind = "end"
    causality = "admittance"
