"""A wheel on a smooth rail and on a small roughness: what the mesh adds (docs/vehicle-track.md,
"The moving contact on the mesh"), as two tables.

    python tests/benchmarks/mesh_ripple.py

Table 1: a 600 kg wheel under 100 kN on the smooth continuously supported 60E1 rail (b = 4e7 N/m^2,
c = 1e5 N s/m^2, absorbing ends, 5 cm elements, h = 5e-5 s, 0.25-0.35 s): the contact-force RMS
about its mean with the point contact (the element's shape functions, ``contact_width=0``) and with
the load kernel (the default), and the cost of a step of each (compiled loop and NumPy loop, one
run each, side by side).

Table 2: the same wheel over a small roughness (wavelengths speed / 3 kHz to 3 m): the contact-force change per octave
band against the exact linear moving-irregularity model (``reference.moving_irregularity``): band
level ratio - 1 and the RMS of the difference relative to the band, at 10 and 30 m/s, h = 5e-5 and
2.5e-5 s (tests/test_moving_contact.py ``roughness_comparison``).
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from test_moving_contact import OCTAVES, RAIL, roughness_comparison  # noqa: E402

from infinite_beam.track.section import TrackSection  # noqa: E402
from infinite_beam.vehicle_track.solver import simulate  # noqa: E402
from infinite_beam.vehicle_track.vehicles import Wheel  # noqa: E402


def ripple(speed, width, engine):
    t_end = 0.35
    sec = TrackSection(RAIL, length=12.0 + speed * t_end, element_size=0.05, h=5e-5, contact_width=width)
    simulate(sec, Wheel(), speed=speed, x0=6.0, t_end=0.01, engine=engine)  # (compiles, loads)
    t0 = time.perf_counter()
    res = simulate(sec, Wheel(), speed=speed, x0=6.0, t_end=t_end, ramp=0.2, engine=engine)
    cost = (time.perf_counter() - t0) / (res.t.size - 1)
    return float(np.std(res.F[0][res.t > 0.25])), cost


def main():
    argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False).parse_args()
    md = True  # markdown tables (the README's block)
    head = ["v [m/s]", "contact", "F RMS about mean [N]", "compiled [µs/step]", "NumPy [µs/step]"]
    rows = []
    for v in (10.0, 30.0):
        for name, width in (("point", 0.0), ("kernel (default)", None)):
            rms, c_comp = ripple(v, width, "compiled")
            _, c_np = ripple(v, width, "numpy")
            rows.append([f"{v:g}", name, f"{rms:.2f}", f"{c_comp * 1e6:.1f}", f"{c_np * 1e6:.0f}"])
    _table(head, rows, md)
    print()
    head = ["v [m/s]", "h [s]"] + [f"{fc:g} Hz" for fc in OCTAVES]
    rows = []
    for v in (10.0, 30.0):
        for h in (5e-5, 2.5e-5):
            res = roughness_comparison(v, h=h)
            rows.append([f"{v:g}", f"{h:g}"] + [f"{s / l - 1:+.2%} / {d / l:.1%}" for _, s, l, d in res])
    print("Contact force under the roughness against the exact linear model, per octave band: "
          "level ratio - 1 / RMS of the difference:\n")
    _table(head, rows, md)


def _table(head, rows, md):
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        print("  ".join(h.ljust(n) for h, n in zip(head, w)))
        for r in rows:
            print("  ".join(c.ljust(n) for c, n in zip(r, w)))


if __name__ == "__main__":
    main()
