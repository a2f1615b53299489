"""FMI 2.0 co-simulation slave: the end of a semi-infinite beam, impedance port.

Inputs w, v, phi, phi_dot at the end; outputs F [N], M [N m], energy [J] and the
super-element of the next step (K11..K22, F_hist, M_hist).
Everything is ``infinite_beam.fmu.slave.Slave`` with the component
``end`` (bundled in the FMU's resources). Build with ``infinite-beam build-fmu --end --causality impedance``.
"""
import ib_bootstrap

ib_bootstrap.own_package()  # not a copy of the package from a deleted FMU folder

from infinite_beam.fmu import slave as fmu_slave  # noqa: E402

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class InfiniteBeamEndImpedance(fmu_slave.Slave):
    kind = "end"
    causality = "impedance"
