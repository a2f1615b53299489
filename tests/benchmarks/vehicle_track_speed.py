"""Speed of the monolithic vehicle-track solver (docs/vehicle-track.md, "Speed"), one run:
steps per second, the real-time factor and the cost of a step in units of one banded
back-substitution of the same section (the floor of an implicit FE step), for the example,
a bogie on a 200 m section, and the example with the sparse LU the section used before
(the ratio side by side). The end fit is made (or read from the cache) before timing.

    python tests/benchmarks/vehicle_track_speed.py [--steps N]
"""
import argparse
import time
from pathlib import Path

import numpy as np

from infinite_beam.track import section as track
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.case import build_case, load_config, with_overrides

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"


def _backsub_time(section, repeat=2000) -> float:
    section._factorize()
    b = np.random.default_rng(0).normal(size=section._free.size)
    lu = section._lu
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(repeat):
            lu.solve(b)
        best = min(best, (time.perf_counter() - t0) / repeat)
    return best


def _run(case, t_end=None):
    t_end = case["t_end"] if t_end is None else t_end
    t0 = time.perf_counter()
    res = simulate(case["section"], case["vehicle"], speed=case["speed"], x0=case["x0"], t_end=t_end,
                   ramp=case["ramp"], irregularity=case["irregularity"])
    return time.perf_counter() - t0, res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--steps", type=int, default=2000, help="steps of the 200 m run (default %(default)s)")
    a = p.parse_args(argv)
    cfg = load_config(CONFIG)
    rows = []
    case = build_case(cfg)
    wall, res = _run(case)
    rows.append(("example (banded Cholesky, unit responses)", case, wall, res))
    factorize = track.factorize
    track.factorize = lambda A: track._SuperLU(A)  # the section's former sparse LU, same step otherwise
    try:
        case_lu = build_case(cfg, end_fit=case["section"].end_fit)
        wall_lu, res_lu = _run(case_lu)
    finally:
        track.factorize = factorize
    rows.append(("example, sparse LU (SuperLU)", case_lu, wall_lu, res_lu))
    long_cfg = with_overrides(cfg, {"irregularity.kind": "none", "section.margin": 95.0, "run.t_end": 0.2})
    long_case = build_case(long_cfg, end_fit=case["section"].end_fit)
    h = long_cfg["run"]["dt"]
    wall_long, res_long = _run(long_case, t_end=a.steps * h)
    rows.append((f"bogie on a {long_case['section'].length:.0f} m section", long_case, wall_long, res_long))
    print("| run | DOFs | steps | wall [s] | steps/s | real-time factor (simulated / wall time) | "
          "step / back-substitution |")
    print("|---|---|---|---|---|---|---|")
    for name, c, w_s, r in rows:
        n = r.t.size - 1
        sub = _backsub_time(c["section"])
        rtf = (r.t[-1] - r.t[0]) / w_s
        band = c["section"]._lu.bandwidth
        print(f"| {name} | {c['section'].n_dof} | {n} | {w_s:.2f} | {n / w_s:.0f} | {rtf:.3f} | "
              f"{w_s / n / sub:.1f} (one back-substitution {sub * 1e6:.1f} µs"
              + (f", bandwidth {band})" if band is not None else ")") + " |")
    diff = float(np.max(np.abs(res.F - res_lu.F)) / np.max(np.abs(res_lu.F)))
    print(f"\nbanded vs sparse LU: contact forces agree to {diff:.2e} (max |difference| / max |F|); "
          f"speed-up {wall_lu / wall:.2f}x")


if __name__ == "__main__":
    main()
