"""Benchmark: the cost of the default fit tolerance (1e-4) against the former 5e-4, side by side in
one run, per target case of docs/fits.md (``cases.TARGETS``).

    python tests/benchmarks/default_tol.py [N]

For each case: the order M of the default fit at each tolerance, microseconds per step of the
library's port (``TimoshenkoBoundary``/``EulerBernoulliBoundary.step``, one DOF, fastest of 5
blocks of N/10 steps) and of the native point FMU of the case's system in a C host process
without Python (setReal(F) + doStep of one internal step + getReal(w); the FMU steps both DOFs,
the force fit for k and the moment fit for k_phi = 0; fastest of 5 interleaved runs of 10 N steps). The goal
(issue: the default 1e-4) is a native cost at most 1.5 times the 5e-4 cost. Both columns use
the modal kernel of the admittance port (``stepping.StepKernel(modal=True)``).
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

REPEATS = 5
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
    systems = {}  # the native point FMU's system (model, b, k; k_phi = 0) -> the target cases on it
    for name, case in TARGETS.items():
        p = case.fmu_parameters(pulse=False)
        systems.setdefault(tuple(sorted(p.items())), []).append(name)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        host = compile_c_host(tmp / "fmu_host")
        fmus = {}
        for key in systems:
            for tol in (OLD_TOL, NEW_TOL):
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    fmus[key, tol] = build_native_fmu("admittance", tmp / f"f{len(fmus)}.fmu",
                                                      params={**dict(key), "fit_tol": tol}, platforms=("linux64",))
        native = {k: [] for k in fmus}
        for _ in range(REPEATS):  # interleaved: every FMU once per round
            for k, path in fmus.items():
                native[k].append(host_us(host, path, 10 * n, clean))
        lib = {(name, tol): library_us(TARGETS[name], tol, n // 10) for name in TARGETS for tol in (OLD_TOL, NEW_TOL)}
    print(f"the default fit at tol = {OLD_TOL:g} and {NEW_TOL:g} (both errors bounded; the former default bounded the "
          f"impulse error only and chose the same orders but M = 8 for Fig. 5): order M and us per step of the "
          f"library port (one DOF) and of the native point FMU (both DOFs, k_phi = 0) in a C host; fastest of "
          f"{REPEATS} interleaved runs; load average {os.getloadavg()[0]:.1f} at the end")
    print(f"{'case':<34} {'M':>9} {'library us':>14}   {'native FMU us':>14} {'ratio':>7}  goal <= 1.5x")
    for key, names in systems.items():
        n0, n1 = min(native[key, OLD_TOL]), min(native[key, NEW_TOL])
        for j, name in enumerate(names):
            (m0, l0), (m1, l1) = lib[name, OLD_TOL], lib[name, NEW_TOL]
            nat = f"{n0:>6.3f} {n1:>6.3f} {n1 / n0:>6.2f}x" if j == 0 else '  (the same FMU)'
            print(f"{name:<34} {m0:>4} {m1:>4} {l0:>6.2f} {l1:>6.2f}   {nat}")
    return systems, native, lib


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200000)
