"""Run first by every slave script of the project's pythonfmu FMUs (it sits at
the top of each FMU's resources, beside the bundled package).

A Python host keeps the first ``infinite_beam`` it imported in ``sys.modules``
for every later FMU. When that copy came from an FMU whose folder is gone —
fmpy's ``simulate_fmu`` extracts an FMU to a temporary folder and deletes it
afterwards — the next FMU of the project in the same process could not import
the modules it needs ("No module named 'infinite_beam.fmu.end_port'", and
fmi2Instantiate failed). ``own_package`` drops such a copy, so this FMU
imports its own; a live copy (the host's installed package, or a sibling FMU
that is still running) is kept.
"""
import os
import sys


def own_package() -> None:
    package = sys.modules.get("infinite_beam")
    if package is None or os.path.isdir(os.path.dirname(getattr(package, "__file__", "") or "")):
        return
    for name in [n for n in sys.modules if n == "infinite_beam" or n.startswith("infinite_beam.")]:
        del sys.modules[name]
