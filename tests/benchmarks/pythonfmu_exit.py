"""Measurement: how often a host that ran a pythonfmu FMU of the project dies
at exit, with the exit guard (``infinite_beam.fmu.exit_guard``) and without it
(``INFINITE_BEAM_EXIT_GUARD=0``), side by side in one run.

    python tests/benchmarks/pythonfmu_exit.py [RUNS]

Each run is a fresh process: (a) and (b) a ``python`` process (fmpy as the
host) doing a script a user writes — instantiate the vehicle and the track
FMU, take, serialise and restore a state, initialise, terminate, free; or
fmpy's ``simulate_fmu`` of the point FMU and of the end FMU with their
defaults; (c) the project's C host (no Python of its own; libpython preloaded
as ``fmu.build.c_host_environment`` says) doing 200 set/step/get of the point
FMU. The table gives the runs that ended with a non-zero status (SIGABRT is
-6, SIGSEGV -11).
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from infinite_beam.fmu.build import build_fmu, c_host_environment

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


def crashes(argv: list[str], guard: str, env=None) -> tuple[int, set]:
    env = {**(env or os.environ), "INFINITE_BEAM_EXIT_GUARD": "1" if guard == "on" else "0"}
    bad, codes = 0, set()
    for _ in range(RUNS):
        r = subprocess.run(argv, capture_output=True, text=True, timeout=600, env=env)
        if r.returncode != 0:
            bad, codes = bad + 1, codes | {r.returncode}
    return bad, codes


def c_host_argv(directory: Path, fmu: str) -> list[str]:
    from fmpy import read_model_description

    from infinite_beam.fmu.native import compile_c_host

    host = compile_c_host(directory / "fmu_host")
    d = directory / "point"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(d)
    md = read_model_description(str(d))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return [str(host), "bench", str(d), md.coSimulation.modelIdentifier, md.guid, "200", "1e-7", str(vr["F"]),
            str(vr["w"])]


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        fmus = {k: str(build_fmu(k, Path(d) / f"{k}.fmu")) for k in ("vehicle", "track", "admittance", "end")}
        cases = [("fmpy: state of vehicle + track", [sys.executable, "-c", STATE, "-", fmus["vehicle"], fmus["track"]],
                  None),
                 ("fmpy: simulate_fmu of point + end", [sys.executable, "-c", SIMULATE, "-", fmus["admittance"],
                                                        fmus["end"]], None),
                 ("C host: 200 steps of the point FMU", c_host_argv(Path(d), fmus["admittance"]), c_host_environment())]
        print(f"| host and script ({RUNS} runs each) | without the guard | with the guard |")
        print("|---|---|---|")
        for name, argv, env in cases:
            cells = []
            for guard in ("off", "on"):
                bad, codes = crashes(argv, guard, env)
                cells.append(f"{bad} of {RUNS}" + (f" (status {sorted(codes)})" if codes else ""))
            print(f"| {name} | {cells[0]} | {cells[1]} |", flush=True)


if __name__ == "__main__":
    main()
