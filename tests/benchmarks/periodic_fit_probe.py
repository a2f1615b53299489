"""The periodic end's fit against its order (docs/end.md, "The periodic end"): the exact end
stiffness of the default sleepered track fitted (``track.periodic.fit_periodic_end``, h = 5e-5) at
fixed orders; per order the impulse-response error, and for the last the reflection of the fitted
end against the rail's exact Bloch waves, the finite-element rail's (5 cm and 1.25 cm elements)
and, for comparison, the equivalent bed's end (TrackSection's default). One run, a few minutes.

    python tests/benchmarks/periodic_fit_probe.py [--orders 20 40 60 80]
"""
import argparse
import time

import numpy as np

from infinite_beam.beam import uic60
from infinite_beam.track.periodic import fit_periodic_end
from infinite_beam.track.reflection import periodic_reflection
from infinite_beam.track.supports import DiscreteSupports

H = 5e-5
BANDS = ((10, 400), (400, 1100), (1100, 1300), (1300, 2000), (2000, 5000))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--orders", type=int, nargs="+", default=[20, 40, 60, 80])
    a = p.parse_args(argv)
    rail, sup = uic60(b=0.0), DiscreteSupports()
    print("| M | impulse-response error | fit error | passivity intervals left | fit time [s] |\n|---|---|---|---|---|")
    for M in a.orders:
        t0 = time.perf_counter()
        fit = fit_periodic_end(rail, sup, h=H, order=M)
        r = fit.report
        print(f"| {M} | {r['impulse_error']:.2e} | {r['fit_error']:.2e} | {r['passivity_violations_left']} | "
              f"{time.perf_counter() - t0:.1f} |")
    w = 2 * np.pi * np.arange(10.0, 5000.0, 5.0)
    rows = {"exact Bloch waves": periodic_reflection(rail, sup, w, fit=fit, elements_per_bay=None)["R"],
            "FE rail, 5 cm elements": periodic_reflection(rail, sup, w, fit=fit)["R"],
            "FE rail, 1.25 cm elements": periodic_reflection(rail, sup, w, fit=fit, elements_per_bay=48)["R"],
            "equivalent-bed end (today), FE 5 cm": periodic_reflection(rail, sup, w)["R"]}
    f = w / (2 * np.pi)
    print(f"\nlargest |R| of the M = {a.orders[-1]} periodic end per band [Hz]:\n")
    print("| waves | " + " | ".join(f"{lo}-{hi}" for lo, hi in BANDS) + " |\n|---|" + "---|" * len(BANDS))
    for name, R in rows.items():
        print(f"| {name} | " + " | ".join(f"{R[(f >= lo) & (f < hi)].max():.2e}" for lo, hi in BANDS) + " |")


if __name__ == "__main__":
    main()
