"""Benchmark: fit time for M = 4 .. 12, per method, on the paper's rail.

    python tests/benchmarks/fit_time.py

Prints one table (seconds per fit, best of 3 runs; goal < 0.5 s each). The
fits include the stability and passivity guarantees; the Winkler bed case
(b = 4.375e6) is the one that needs passivity enforcement. A second table
times the default fit (order auto) on the README's target cases.
"""
from __future__ import annotations

import time
import warnings

from infinite_beam import fit_paper, uic60
from infinite_beam.rational import fit_stiffness
from infinite_beam.cases import TARGETS

GOAL = 0.5


def best_of(fn, n=3):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main():
    rows = []
    for b in (0.0, 4.375e6):
        beam = uic60(b=b)
        for M in range(4, 13):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                t_vf = best_of(lambda: fit_stiffness(beam, method="vf", order=M, spring=5e8))
                t_sk = best_of(lambda: fit_stiffness(beam, method="sk", order=M, spring=5e8))
                t_p = best_of(lambda: fit_paper(beam, order=M, p0_zero=b == 0))
            rows.append((b, M, t_vf, t_sk, t_p))
    print(f"{'b [N/m^2]':>10} {'M':>3} {'vf [s]':>8} {'sk [s]':>8} {'paper [s]':>9}   goal < {GOAL} s")
    worst = 0.0
    for b, M, t_vf, t_sk, t_p in rows:
        worst = max(worst, t_vf, t_sk)
        print(f"{b:>10.4g} {M:>3} {t_vf:>8.3f} {t_sk:>8.3f} {t_p:>9.4f}")
    print(f"slowest guaranteed fit: {worst:.3f} s -> {'meets' if worst < GOAL else 'MISSES'} the goal")
    # the default (order auto) on the target cases of the README (no goal)
    print(f"\n{'order auto, target case':<32} {'M':>3} {'impulse err':>11} {'fit [s]':>8}")
    for name, case in TARGETS.items():
        beam, model, dof, spring = case.beam(), case.model, case.dof, case.spring
        t = best_of(lambda: fit_stiffness(beam, model=model, dof=dof, spring=spring), n=2)
        fit = fit_stiffness(beam, model=model, dof=dof, spring=spring)
        print(f"{name:<32} {fit.order:>3} {fit.report['impulse_error']:>11.2e} {t:>8.3f}")


if __name__ == "__main__":
    main()
