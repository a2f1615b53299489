"""The infinite beam as an FMI 2.0 co-simulation FMU.

``parameters`` (the parameter and variable table, parameters -> boundaries)
-> ``port`` (``PortModel``: sub-stepping, energy, state format; no pythonfmu)
-> ``component`` (the protocol of every FMU's model) -> ``slave`` (the one
pythonfmu slave) and ``build`` (pythonfmu FMUs),
``native`` (C FMUs with the model compiled in), ``description`` (model
descriptions: units, ranges, dependencies), ``validation`` (the fmpy harness
against the exact yardstick). The slave scripts and C sources are package
data (``fmu/`` of the source tree, ``infinite_beam._fmu`` in a wheel).
"""
