"""FMI 2.0 co-simulation slave: the vehicle of a vehicle-track co-simulation.

Contact forces in, wheel predictors out (docs/cosimulation.md).
Everything is ``infinite_beam.fmu.slave.Slave`` with the component
``vehicle`` (bundled in the FMU's resources). Build with ``infinite-beam build-fmu --component vehicle``.
"""
import ib_bootstrap

ib_bootstrap.own_package()  # not a copy of the package from a deleted FMU folder

from infinite_beam.fmu import slave as fmu_slave  # noqa: E402

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class InfiniteBeamVehicle(fmu_slave.Slave):
    kind = "vehicle"
