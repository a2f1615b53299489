"""Benchmark: the cost of the default fit tolerance (1e-4) against the former 5e-4, side by side in
one run, per target case of docs/fits.md (``cases.TARGETS``).

    python tests/benchmarks/default_tol.py [N]

For each case: the order M of the default fit at each tolerance, microseconds per step of the
library's port (``TimoshenkoBoundary``/``EulerBernoulliBoundary.step``, one DOF, fastest of 5
blocks of N/10 steps) and of the native point FMU of the case's system in a C host process
without Python (setReal + doStep of one internal step + getReal; the FMU steps both DOFs, the
force fit for k and the moment fit for k_phi; fastest of 3 interleaved runs of N steps). The goal
(issue: the default 1e-4) is a native cost at most 1.5 times the 5e-4 cost.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

REPEATS = 3
OLD_TOL, NEW_TOL = 5e-4, 1e-4


def library_us(case, tol, n):
    """(M, us per step) of the library port of ``case`` with the default fit at ``tol``."""
    from infinite_beam import EulerBernoulliBoundary, TimoshenkoBoundary, fit_stiffness

    beam = case.beam()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        fit = fit_stiffness(beam, model=case.model, dof=case.dof, spring=case.spring, tol=tol)
    if case.model == "euler-bernoulli":
        bd = EulerBernoulliBoundary(beam, h=case.h, dof=case.dof, spring=case.spring, history="fast", fit=fit)
    else:
        bd = TimoshenkoBoundary(fit, h=case.h, spring=case.spring)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for i in range(n):
            bd.step(1.0 if i < 10 else 0.0)
        best = min(best, time.perf_counter() - t0)
    return fit.order, best / n * 1e6


def main(n=200000):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from native_throughput import host_us

    from infinite_beam.cases import TARGETS
    from infinite_beam.fmu.native import build_native_fmu, compile_c_host

    clean = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        host = compile_c_host(tmp / "fmu_host")
        fmus = {}  # one native FMU per system (model, b, k, k_phi) and tolerance
        for name, case in TARGETS.items():
            p = case.fmu_parameters(pulse=False)
            key = tuple(sorted(p.items()))
            for tol in (OLD_TOL, NEW_TOL):
                if (key, tol) not in fmus:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", RuntimeWarning)
                        fmus[key, tol] = build_native_fmu("admittance", tmp / f"f{len(fmus)}.fmu",
                                                          params={**p, "fit_tol": tol}, platforms=("linux64",))
            io = ("F", "w") if case.dof == "force" else ("M", "phi")
            res = {tol: [] for tol in (OLD_TOL, NEW_TOL)}
            for _ in range(REPEATS):
                for tol in (OLD_TOL, NEW_TOL):
                    res[tol].append(host_us(host, fmus[key, tol], n, clean, io=io))
            lib = {tol: library_us(case, tol, n // 10) for tol in (OLD_TOL, NEW_TOL)}
            rows.append((name, lib, {tol: min(v) for tol, v in res.items()}))
    print(f"the default fit at tol = {OLD_TOL:g} and {NEW_TOL:g}: order M, us per step (library port, one DOF; "
          f"native point FMU in a C host, both DOFs); load average {os.getloadavg()[0]:.1f} at the end")
    print(f"{'case':<34} {'M':>9} {'library us':>14} {'native us':>14} {'native ratio':>13}  goal")
    for name, lib, nat in rows:
        (m0, l0), (m1, l1) = lib[OLD_TOL], lib[NEW_TOL]
        print(f"{name:<34} {m0:>4} {m1:>4} {l0:>6.2f} {l1:>6.2f} {nat[OLD_TOL]:>6.3f} {nat[NEW_TOL]:>6.3f} "
              f"{nat[NEW_TOL] / nat[OLD_TOL]:>12.2f}x  <= 1.5x")
    return rows


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200000)
