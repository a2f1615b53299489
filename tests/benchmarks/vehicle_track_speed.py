"""Speed of the monolithic vehicle-track solver (docs/vehicle-track.md, "Speed"), one run:
steps per second, the real-time factor (simulated / wall time) and the cost of a step in
units of one banded back-substitution of the same section (the floor of an implicit FE step),
measured in the same run (the faster of the C and the Numba back-substitution): the compiled loop
(vehicle_track/compiled.py) in both its backends (the project's C, Numba) and the NumPy path on the
example, the compiled loop (engine "compiled": C where a compiler is) for a bogie on sections of 10 m to
200 m (the cost per DOF) and for a case of the example study (examples/vehicle_track_study.toml: its last,
60 m/s on stiff pads), and the start-up of a second run in a fresh process (fit from the cache, the
compiled loop built). The end fit is made (or read from the cache) before timing.

    python tests/benchmarks/vehicle_track_speed.py [--steps N]
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from infinite_beam.sweep import load_study, study_cases
from infinite_beam.vehicle_track import c_loop, compiled
from infinite_beam.vehicle_track.case import Case
from infinite_beam.vehicle_track.solver import simulate

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"
STUDY = CONFIG.with_name("vehicle_track_study.toml")

_STARTUP = """
import json, sys, time
t0 = time.perf_counter()
from infinite_beam.vehicle_track.case import Case
from infinite_beam.vehicle_track.solver import simulate
t1 = time.perf_counter()
built = Case.load(sys.argv[1]).build()
t2 = time.perf_counter()
simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.section.h)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "build": t2 - t1, "first_step": t3 - t2}))
"""

#: the example's compiled row (``_run``) in a process of its own: µs/step, set-up excluded
_SIDE_BY_SIDE = """
import sys
sys.path.insert(0, sys.argv[1])
from vehicle_track_speed import CONFIG, _run
from infinite_beam.vehicle_track.case import Case
wall, setup, res = _run(Case.load(CONFIG).build(), "compiled", repeat=5)
print((wall - setup) / (res.t.size - 2) * 1e6)
"""


def _side_by_side(n=2) -> list:
    """µs/step of the example in n processes started together (each its best of three)."""
    here = str(Path(__file__).resolve().parent)
    procs = [subprocess.Popen([sys.executable, "-c", _SIDE_BY_SIDE, here], stdout=subprocess.PIPE, text=True)
             for _ in range(n)]
    return [float(p.communicate()[0].strip().splitlines()[-1]) for p in procs]


def _backsub_times(section, repeat=2000) -> tuple:
    """(C, Numba, LAPACK through scipy) seconds of one back-substitution of the section's factor (the C
    loop's ``c_loop.band_solve``, Numba's ``numba_loop._band_solve``; inf for a backend that cannot run here)."""
    d = section.linear_description()
    nb = d["rows"].size
    L, R, dinv = compiled.sweep_rows(d["U"], d["bandwidth"])
    b = np.random.default_rng(0).normal(size=nb)
    y = np.zeros(nb)
    runs = {}
    if compiled.backend("c")[0]:
        runs["c"] = lambda m: c_loop.band_solve(L, R, dinv, b, y, m)
    if compiled.backend("numba")[0]:
        from numba import njit

        from infinite_beam.vehicle_track import numba_loop

        @njit
        def loop(L, R, dinv, b, y, m):
            for _ in range(m):
                numba_loop._band_solve(L, R, dinv, b, y)

        loop(L, R, dinv, b, y, 1)
        runs["numba"] = lambda m: loop(L, R, dinv, b, y, m)
    lu = section._lu
    runs["lapack"] = lambda m: [lu.solve(b) for _ in range(m)]
    best = {k: np.inf for k in ("c", "numba", "lapack")}
    for _ in range(3):
        for name, run in runs.items():
            m = repeat // 4 if name == "lapack" else repeat
            t0 = time.perf_counter()
            run(m)
            best[name] = min(best[name], (time.perf_counter() - t0) / m)
    return best["c"], best["numba"], best["lapack"]


def _run(case, engine, t_end=None, repeat=1):
    """(wall time of the run [s], set-up time of a run [s], result): the set-up (the precomputed
    positions, the section's arrays) is the wall time of a one-step run; the run's wall time the
    best of ``repeat`` runs (as the back-substitution's: the machine is shared; the compiled rows take five,
    a run of theirs is 0.02-0.2 s)."""
    t_end = case.t_end if t_end is None else t_end
    kw = dict(speed=case.speed, x0=case.x0, ramp=case.ramp, irregularity=case.irregularity)
    simulate(case.section, case.vehicle, t_end=case.section.h, engine=engine, **kw)  # loads the loop
    setup = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        simulate(case.section, case.vehicle, t_end=case.section.h, engine=engine, **kw)
        setup = min(setup, time.perf_counter() - t0)
    wall = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = simulate(case.section, case.vehicle, t_end=t_end, engine=engine, **kw)
        wall = min(wall, time.perf_counter() - t0)
    return wall, setup, res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--steps", type=int, default=4000, help="steps of the section-length runs (default %(default)s)")
    a = p.parse_args(argv)
    loop, why = compiled.backend()
    if loop is None:
        sys.exit(f"no compiled loop here: {why}")
    cfg = Case.load(CONFIG)
    case = cfg.build()
    fit = case.section.end_fit
    rows = []
    wall_c, setup_c, res_c = _run(case, "compiled", repeat=5)
    rows.append((f"example, compiled loop ({loop})", case, wall_c, setup_c, res_c))
    others = {}
    for other in compiled.BACKENDS:
        if other != loop and compiled.backend(other)[0] is not None:
            others[other] = _run(case, other, repeat=5)
            rows.append((f"example, compiled loop ({other})", case, *others[other]))
    wall_n, setup_n, res_n = _run(case, "numpy")
    rows.append(("example, NumPy path (the reference)", case, wall_n, setup_n, res_n))
    h = cfg["run"]["dt"]
    per_dof = []
    for margin in (1.0, 20.0, 95.0):  # sections of about 10, 50 and 200 m
        long_cfg = cfg.with_({"irregularity.kind": "none", "section.margin": margin, "run.t_end": 0.2})
        long_case = long_cfg.build(end_fit=fit)
        wall, setup, res = _run(long_case, "compiled", t_end=min(a.steps * h, long_case.t_end), repeat=5)
        rows.append((f"bogie on a {long_case.section.length:.0f} m section, compiled", long_case, wall, setup, res))
        per_dof.append((long_case.section.n_dof, (wall - setup) / (res.t.size - 2)))
    study = load_study(STUDY)
    last = study_cases(study)[-1]
    sweep_case = study["_base"].with_(last).build()
    wall, setup, res = _run(sweep_case, "compiled", repeat=5)
    what = ", ".join(f"{k} = {v:g}" for k, v in last.items())
    rows.append((f"a case of the study ({what}), compiled", sweep_case, wall, setup, res))
    print("| run | DOFs | steps | wall [s] | set-up [s] | steps/s | real-time factor | µs/step (set-up excluded) | "
          "step / back-substitution |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, c, w_s, setup, r in rows:
        n = r.t.size - 1
        step = (w_s - setup) / (n - 1)
        sub_c, sub_n, sub_l = _backsub_times(c.section)
        sub = min(sub_c, sub_n)
        subs = ", ".join(f"{t * 1e6:.1f} µs {k}" for k, t in (("C", sub_c), ("Numba", sub_n)) if np.isfinite(t))
        print(f"| {name} | {c.section.n_dof} | {n} | {w_s:.2f} | {setup:.3f} | {n / w_s:.0f} | "
              f"{(r.t[-1] - r.t[0]) / w_s:.2f} | {step * 1e6:.1f} | {step / sub:.1f} (one back-substitution "
              f"{subs}, {sub_l * 1e6:.1f} µs LAPACK pbtrs through scipy; bandwidth {c.section._lu.bandwidth}) |")
    rel = lambda res: float(np.max(np.abs(res.F - res_n.F)) / np.max(np.abs(res_n.F)))  # noqa: E731
    diff = rel(res_c)
    also = "".join(f", {k} {rel(v[2]):.2e}" for k, v in others.items())
    (n_a, s_a), (n_b, s_b) = per_dof[0], per_dof[-1]
    pair = _side_by_side()
    starts = []  # three fresh processes (the machine is shared: their best and their range)
    for _ in range(3):
        out = subprocess.run([sys.executable, "-c", _STARTUP, str(CONFIG)], capture_output=True, text=True, check=True)
        starts.append(json.loads(out.stdout.strip().splitlines()[-1]))
    total = [sum(x.values()) for x in starts]
    st = starts[int(np.argmin(total))]
    print(f"\ncompiled ({loop}) vs NumPy: contact forces agree to {diff:.2e} (max |difference| / max |F|{also}); "
          f"speed-up {wall_n / wall_c:.1f}x. Cost per DOF and step: {s_a / n_a * 1e9:.1f} ns ({n_a} DOFs), "
          f"{s_b / n_b * 1e9:.1f} ns ({n_b} DOFs). Second run in a fresh process (the best of three): imports "
          f"{st['import']:.2f} s, case built (end fit from the cache) {st['build']:.2f} s, first step (the compiled "
          f"loop loaded) {st['first_step']:.2f} s: {min(total):.2f} s to the first step "
          f"({min(total):.2f}–{max(total):.2f} s in the three). Two runs of the example side by side (two "
          f"processes on the machine's {os.cpu_count()} cores): {pair[0]:.1f} and {pair[1]:.1f} µs/step.")


if __name__ == "__main__":
    main()
