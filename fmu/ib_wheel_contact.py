"""FMI 2.0 co-simulation slave: a wheel on a contact spring (coupling partner of
InfiniteBeam in the tests and examples).

Input w_rail [m]; outputs F_contact [N] (force on the rail), x [m], x_dot [m/s].
Everything is ``infinite_beam.fmu.slave.Slave`` with the component
``wheel`` (bundled in the FMU's resources). Build with ``infinite-beam build-fmu --component wheel``.
"""
import ib_bootstrap

ib_bootstrap.own_package()  # not a copy of the package from a deleted FMU folder

from infinite_beam.fmu import slave as fmu_slave  # noqa: E402

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class WheelOnContactSpring(fmu_slave.Slave):
    kind = "wheel"
