"""Dipped joint, the bogie of examples/vehicle_track.toml at 20-60 m/s: P1 and P2 of the leading wheel on
a short section (margin 1.2 m beyond the wheels' path: two bays) with periodic ends and with ends on the
equivalent continuous bed, against a long section (margin 60 m, periodic ends) that no wave from the
joint comes back from within the run (docs/vehicle-track.md, "Which end"). One run; prints a table.

    python tests/benchmarks/dipped_joint_ends.py [--speeds 20 40 60] [--short 1.2] [--long 60]
"""
import argparse
import time
from pathlib import Path

from infinite_beam.vehicle_track.case import Case

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "vehicle_track.toml"


def _run(base, v, end_track, margin):
    cfg = base.with_({"vehicle.speed": v, "section.end_track": end_track, "section.margin": margin})
    t0 = time.perf_counter()
    built, res = cfg.run()
    m = cfg.metrics(built, res)
    return m["P1"], m["P2"], built.section.length, time.perf_counter() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--speeds", type=float, nargs="+", default=[20.0, 40.0, 60.0], help="speeds [m/s]")
    p.add_argument("--short", type=float, default=1.2, help="margin of the short sections [m] (default 1.2)")
    p.add_argument("--long", type=float, default=60.0, help="margin of the long section [m] (default 60)")
    a = p.parse_args()
    base = Case.load(CONFIG)
    print(f"| V [m/s] | ends (margin) | section [m] | P1 [kN] | P2 [kN] | P1 vs long | P2 vs long | run [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for v in a.speeds:
        ref = _run(base, v, "periodic", a.long)
        rows = [(f"periodic ({a.long:g} m), the reference", ref)]
        rows += [(f"{end} ({a.short:g} m)", _run(base, v, end, a.short)) for end in ("periodic", "equivalent-bed")]
        for name, (P1, P2, L, t) in rows:
            print(f"| {v:g} | {name} | {L:.1f} | {P1 / 1e3:.3f} | {P2 / 1e3:.3f} | {(P1 / ref[0] - 1) * 100:+.3f} % | "
                  f"{(P2 / ref[1] - 1) * 100:+.3f} % | {t:.1f} |", flush=True)


if __name__ == "__main__":
    main()
