"""FMI 2.0 co-simulation slave: the track section of a vehicle-track co-simulation.

The vehicle's predictors and the end FMUs' super-elements in, contact forces and end-node motion out
(docs/cosimulation.md).
Everything is ``infinite_beam.fmu.slave.Slave`` with the component
``track`` (bundled in the FMU's resources). Build with ``infinite-beam build-fmu --component track``.
"""
import ib_bootstrap

ib_bootstrap.own_package()  # not a copy of the package from a deleted FMU folder

from infinite_beam.fmu import slave as fmu_slave  # noqa: E402

fmu_slave.pin_module_globals(globals())  # works around a reference-count bug of pythonfmu 0.7


class InfiniteBeamTrack(fmu_slave.Slave):
    kind = "track"
