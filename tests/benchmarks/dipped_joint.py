"""Dipped joint, the bogie of examples/vehicle_track.toml at 20-60 m/s: P1 and P2 of
the leading wheel against Jenkins' P2, and their convergence in the time step
and the element size (docs/vehicle-track.md). One run; prints a table.

    python tests/benchmarks/dipped_joint.py [--speeds 20 40 60]
"""
import argparse
import time
from pathlib import Path

from infinite_beam.vehicle_track.case import Case

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"


def main():
    p = argparse.ArgumentParser(allow_abbrev=False)
    p.add_argument("--speeds", type=float, nargs="+", default=[20.0, 40.0, 60.0])
    a = p.parse_args()
    base = Case.load(CONFIG)
    print("| V [m/s] | dt [s] | dx [m] | P0 [kN] | P1 [kN] | P2 [kN] | Jenkins P2 [kN] | P2 / Jenkins | run [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for v in a.speeds:
        for dt, dx in ((5e-5, 0.05), (2.5e-5, 0.05), (5e-5, 0.025)):
            cfg = base.with_({"vehicle.speed": v, "run.dt": dt, "section.element_size": dx})
            t0 = time.perf_counter()
            built, res = cfg.run()
            m = cfg.metrics(built, res)
            print(f"| {v:g} | {dt:g} | {dx:g} | {m['P0'] / 1e3:.1f} | {m['P1'] / 1e3:.1f} | {m['P2'] / 1e3:.1f} | "
                  f"{m['P2_jenkins'] / 1e3:.1f} | {m['P2'] / m['P2_jenkins']:.2f} | {time.perf_counter() - t0:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
