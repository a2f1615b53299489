"""A probe for the periodic end's rational fit (docs/end.md, "The periodic end"; not yet a library
function): the exact end stiffness of the default sleepered track (track.periodic) fitted by the end
fits' engine (rational.matrix_fit, the free rail's asymptote s D + E, the default grid for h = 5e-5
plus 3000 points 20 Hz - 10 kHz, passive, statically exact) at fixed orders above the library's
limit of 40; per order the impulse-response error and, for the last, the reflection of the fitted
end against the exact Bloch waves, the finite-element rail's (5 cm and 1.25 cm elements) and, for
comparison, the equivalent bed's (what TrackSection uses today). One run, a few minutes.

    python tests/benchmarks/periodic_fit_probe.py [--orders 20 40 60 80]
"""
import argparse
import dataclasses
import time

import numpy as np

import infinite_beam.checks as checks
from infinite_beam.beam import uic60
from infinite_beam.end_stiffness import end_asymptote
from infinite_beam.fit_options import END_FIT_DEFAULTS
from infinite_beam.rational.grids import default_grid
from infinite_beam.rational.matrix_fit import MatrixStiffness, _EndFitProblem
from infinite_beam.rational.search import _line_and_step, _one_blas_thread, _search
from infinite_beam.track.periodic import bay_stiffness, bloch_waves, periodic_end_stiffness_laplace
from infinite_beam.track.reflection import periodic_reflection
from infinite_beam.track.supports import DiscreteSupports

H = 5e-5
BANDS = ((10, 400), (400, 1100), (1100, 1300), (1300, 2000), (2000, 5000))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--orders", type=int, nargs="+", default=[20, 40, 60, 80])
    a = p.parse_args(argv)
    checks.MAX_ORDER = max(checks.MAX_ORDER, max(a.orders))  # (the probe goes beyond the library's limit)
    rail, sup = uic60(b=0.0), DiscreteSupports()
    b, c = sup.equivalent_bed()
    eq = rail.with_(b=b, c=c)
    asym = end_asymptote(rail)
    data = MatrixStiffness(laplace=lambda s: periodic_end_stiffness_laplace(rail, sup, s), model="timoshenko",
                           D=asym["D"], E=asym["E"], c=np.zeros((2, 2)), alpha=np.ones((2, 2)), cutoff=None)
    sigma, _, _ = _line_and_step(eq, END_FIT_DEFAULTS.horizon, H, None)
    omega = np.unique(np.concatenate([default_grid(eq, model="timoshenko", h=H, horizon=END_FIT_DEFAULTS.horizon),
                                      2 * np.pi * np.linspace(20.0, 1e4, 3000)]))
    print("| M | impulse-response error | fit error | passivity intervals left | fit time [s] |\n|---|---|---|---|---|")
    for M in a.orders:
        st = dataclasses.replace(END_FIT_DEFAULTS, order=M, max_order=M).checked()
        t0 = time.perf_counter()
        with _one_blas_thread():
            problem = _EndFitProblem(data, omega, (0.0, 0.0), sigma)
            best = _search(problem, st)
        print(f"| {M} | {best.impulse_error:.2e} | {best.err:.2e} | {best.violations_left} | "
              f"{time.perf_counter() - t0:.1f} |")
    fit = problem.result(best, (0.0, 0.0), H, END_FIT_DEFAULTS.horizon, eq, "right")
    f = np.arange(10.0, 5000.0, 5.0)
    w = 2 * np.pi * f
    _, V = bloch_waves(bay_stiffness(rail, sup, 1j * w))
    Z = fit.stiffness_laplace(1j * w)
    plus, minus = V[..., :2], V[..., 2:]
    Rm = -np.linalg.solve(minus[:, 2:] - Z @ minus[:, :2], plus[:, 2:] - Z @ plus[:, :2])
    rows = {"exact Bloch waves": np.abs(Rm[:, 0, 1]),
            "FE rail, 5 cm elements": periodic_reflection(rail, sup, w, fit=fit)["R"],
            "FE rail, 1.25 cm elements": periodic_reflection(rail, sup, w, fit=fit, elements_per_bay=48)["R"],
            "equivalent-bed end (today), FE 5 cm": periodic_reflection(rail, sup, w)["R"]}
    print(f"\nlargest |R| of the M = {a.orders[-1]} periodic end per band [Hz]:\n")
    print("| waves | " + " | ".join(f"{lo}-{hi}" for lo, hi in BANDS) + " |\n|---|" + "---|" * len(BANDS))
    for name, R in rows.items():
        print(f"| {name} | " + " | ".join(f"{R[(f >= lo) & (f < hi)].max():.2e}" for lo, hi in BANDS) + " |")


if __name__ == "__main__":
    main()
