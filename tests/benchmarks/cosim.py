"""Co-simulation of vehicle, track and two ends (docs/cosimulation.md): the
contact force of the leading wheel against the monolithic solver for the
couplings, over communication steps; and the example case as four pythonfmu and
four native FMUs in fmpy, libcosim and the project's C master, with their run
times side by side. One run; prints the tables.

    python tests/benchmarks/cosim.py [--quick]
"""
import argparse
import tempfile
import warnings
from pathlib import Path

import numpy as np

from infinite_beam.cosim.system import COUPLINGS, component_parameters, cosimulate, run_in_process
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.case import Case

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"
PROBE = 0.02  # [s]: an explicit coupling must stay bounded this long, and over 2000 steps, to count as stable


def error(cfg, coupling, t_end=None):
    params = component_parameters(cfg, coupling=COUPLINGS[coupling])
    built = params.case
    h = cfg["run"]["dt"]
    t_end = built.t_end if t_end is None else min(max(t_end, 2000 * h), built.t_end)
    ref = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=t_end,
                   ramp=built.ramp, irregularity=built.irregularity)
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            F = run_in_process(params, t_end)["F_1"]
    except Exception:
        return float("inf")
    e = float(np.max(np.abs(F - ref.F[0])) / np.max(np.abs(ref.F[0])))
    return e if np.isfinite(e) and e < 1.0 else float("inf")  # beyond 100 %: it has blown up


def main():
    p = argparse.ArgumentParser(allow_abbrev=False)
    p.add_argument("--quick", action="store_true", help="fewer steps")
    a = p.parse_args()
    base = Case.load(CONFIG)
    steps = (1e-3, 1e-4, 2e-5) if a.quick else (1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5)
    print("Contact force of wheel 1, largest |co-simulation - monolithic| / max |F| (in-process Jacobi master;")
    print(f"'diverged': blown up (beyond 100 %); explicit ends probed over max({PROBE} s, 2000 steps))")
    print("| step h [s] | implicit | explicit contact, implicit ends | explicit ends | explicit |")
    print("|---|---|---|---|---|")
    for h in steps:
        cfg = base.with_({"run.dt": h})
        row = [error(cfg, "implicit"), error(cfg, "explicit-contact"), error(cfg, "explicit-ends", PROBE),
               error(cfg, "explicit", PROBE)]
        print(f"| {h:g} | " + " | ".join("diverged" if not np.isfinite(e) else f"{e:.2g}" for e in row) + " |",
              flush=True)
    print()
    print("Plain exchange of the end forces at smaller steps (stable: finite over the first 5 ms):")
    for h in (5e-6, 2e-6):
        e = error(base.with_({"run.dt": h}), "explicit-ends", 0.005)
        print(f"  h = {h:g} s: {'diverged' if not np.isfinite(e) else 'stable'}", flush=True)
    print()
    print("The example case (examples/vehicle_track.toml, step 5e-5 s, 8600 steps) as four FMUs; run: the")
    print("master's run without the FMUs' build; speed-up: the pythonfmu FMUs' fmpy run over this run:")
    print("| FMUs | master | largest difference / max | run [s] | speed-up |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        slow = None
        for native, masters in ((False, ("fmpy", "libcosim")), (True, ("fmpy", "libcosim", "c-host"))):
            res = cosimulate(base, Path(tmp) / str(native), masters=masters, native=native, progress=None)
            for m in masters:
                sec = res["seconds"][m]
                slow = sec if slow is None else slow
                label = {"c-host": "C master (fmu_host system)"}.get(m, m)
                print(f"| {'native' if native else 'pythonfmu'} | {label} | {res['errors'][m]:.2g} | {sec:.3g} | "
                      f"{slow / sec:.0f}x |", flush=True)


if __name__ == "__main__":
    main()
