"""The power-bond system (cosim.ecco: vehicle and track, its absorbing ends inside, the two contacts
as force-velocity bonds) in libcosim's variable-step ECCO, against the monolithic solver on the
example case: the largest |F_1 - F_1,monolithic| / max |F_1,monolithic| at the points each run chose,
and the steps it took; beside it the same components at fixed steps (in-process Jacobi master) and the
implicit predictor coupling of the four-FMU system (libcosim, fixed step). One run; prints the table.

    python tests/benchmarks/ecco.py
"""
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from infinite_beam.cosim import ecco
from infinite_beam.cosim.system import component_parameters, cosimulate
from infinite_beam.fmu.build import build_fmu
from infinite_beam.vehicle_track.case import Case
from infinite_beam.vehicle_track.solver import simulate

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"


def main():
    warnings.simplefilter("ignore")
    case = Case.load(CONFIG)
    params = component_parameters(case, coupling=5)
    b = params.case
    h = params["track"]["h"]
    ref = simulate(b.section, b.vehicle, speed=b.speed, x0=b.x0, t_end=b.t_end, ramp=b.ramp,
                   irregularity=b.irregularity)
    scale = np.max(np.abs(ref.F[0]))

    def err(run):
        return np.max(np.abs(run["F_1"] - np.interp(run["t"], ref.t, ref.F[0]))) / scale

    rows = []
    for m in (1, 2):
        t0 = time.perf_counter()
        run = ecco.run_in_process(params, iter(lambda: m * h, None), b.t_end)
        rows.append((f"fixed step {m} h, in process", run["t"].size - 1, err(run), time.perf_counter() - t0))
    with tempfile.TemporaryDirectory() as tmp:
        fmus = {c: build_fmu(c, Path(tmp) / "fmus") for c in ("vehicle", "track")}
        for label, settings in (("ECCO, largest step 2 h (default)", ecco.EccoSettings()),
                                ("ECCO, largest step 5 h", ecco.EccoSettings(max_step_size=5 * h)),
                                ("ECCO, largest step 20 h", ecco.EccoSettings(max_step_size=20 * h)),
                                ("ECCO, 20 h, tolerances 1e-2", ecco.EccoSettings(
                                    max_step_size=20 * h, abs_tolerance=1e-2, rel_tolerance=1e-2))):
            path = ecco.write_osp(params, fmus, Path(tmp) / label.split(",")[1].strip().replace(" ", "_"), settings)
            t0 = time.perf_counter()
            run = ecco.run_osp(path, b.t_end)
            sec = time.perf_counter() - t0
            st = run["steps"] / h
            same = ecco.run_in_process(params, run["steps"], run["t"][-1])
            rows.append((f"{label} (steps {st.min():.2f}-{st.max():.2f} h; = in process to "
                         f"{np.max(np.abs(same['F_1'] - run['F_1'])) / scale:.1e})", st.size, err(run), sec))
        res = cosimulate(case, Path(tmp) / "implicit", masters=("libcosim",), progress=None)
        rows.append(("implicit predictors, four FMUs, libcosim fixed step h", ref.t.size - 1,
                     res["errors"]["libcosim"], res["seconds"]["libcosim"]))
    print(f"example case, {b.t_end:g} s, h = {h:g} s; contact force of wheel 1 against the monolithic solver\n")
    print("| run | steps | error | run time [s] |\n|---|---|---|---|")
    for label, n, e, sec in rows:
        print(f"| {label} | {n} | {e:.2e} | {sec:.1f} |")


if __name__ == "__main__":
    main()
