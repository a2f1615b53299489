"""Measurement: how often a Python host that ran a pythonfmu FMU of the project
dies at exit, with the exit guard (``infinite_beam.fmu.exit_guard``) and
without it, side by side in one run.

    python tests/benchmarks/pythonfmu_exit.py [RUNS]

Each run is a fresh ``python`` process (fmpy as the host) doing one of two
scripts a user writes: (a) instantiate the vehicle and the track FMU, take,
serialise and restore a state, initialise, terminate, free; (b) fmpy's
``simulate_fmu`` of the point FMU and of the end FMU with their defaults.
"Without the guard" runs the same script and unregisters the guard's atexit
handler before the interpreter exits (what every run did before the guard).
The table gives the runs that ended with a non-zero status (SIGABRT is -6).
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from infinite_beam.fmu.build import build_fmu

RUNS = int(sys.argv[1]) if len(sys.argv) > 1 else 20

STATE = """
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
for path in sys.argv[2:]:
    md = read_model_description(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="x")
    s.instantiate()
    blob = s.serializeFMUstate(s.getFMUstate())
    s.setFMUstate(s.deSerializeFMUstate(blob))
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.terminate()
    s.freeInstance()
"""
SIMULATE = """
import sys
import fmpy
for path in sys.argv[2:]:
    fmpy.simulate_fmu(path, stop_time=2e-4)
"""
UNGUARD = """
if sys.argv[1] == "off":
    import atexit
    from infinite_beam.fmu import exit_guard
    atexit.unregister(exit_guard._release)
"""


def crashes(script: str, guard: str, fmus: list[str]) -> tuple[int, set]:
    bad, codes = 0, set()
    for _ in range(RUNS):
        r = subprocess.run([sys.executable, "-c", script + UNGUARD, guard, *fmus], capture_output=True,
                           text=True, timeout=600)
        if r.returncode != 0:
            bad, codes = bad + 1, codes | {r.returncode}
    return bad, codes


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        fmus = {k: str(build_fmu(k, Path(d) / f"{k}.fmu")) for k in ("vehicle", "track", "admittance", "end")}
        cases = [("state: vehicle + track", STATE, [fmus["vehicle"], fmus["track"]]),
                 ("simulate_fmu: point + end", SIMULATE, [fmus["admittance"], fmus["end"]])]
        print(f"| script ({RUNS} runs each) | without the guard | with the guard |")
        print("|---|---|---|")
        for name, script, paths in cases:
            cells = []
            for guard in ("off", "on"):
                bad, codes = crashes(script, guard, paths)
                cells.append(f"{bad} of {RUNS}" + (f" (status {sorted(codes)})" if codes else ""))
            print(f"| {name} | {cells[0]} | {cells[1]} |", flush=True)


if __name__ == "__main__":
    main()
