"""Benchmark: microseconds per step of the native FMU and of the pythonfmu FMU,
side by side in one run, (a) in a C host process and (b) through fmpy, and of
a hand-written dense C loop of the M = 8 update (the kernel before the modal form), for scale.

    python tests/benchmarks/native_throughput.py [N]

Case: the paper's Fig. 5 system (Timoshenko, b = 0, k = 5e8, order 8, h =
1e-7 s); a step is setReal(F) + doStep(one internal step) + getReal(w).
The pythonfmu FMU in the C host needs what any C host needs for it: libpython
preloaded (LD_PRELOAD), PYTHONHOME and a PYTHONPATH with numpy/scipy (and
this package, for the fit cache); the script sets them as docs/fmu.md says.
Goals: native in the C host <= 0.2 us per step and >= 100x faster than the
pythonfmu FMU there; through fmpy >= 1.8x faster than the pythonfmu FMU.
Each case is timed REPEATS times, interleaved, and the fastest run is kept.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from infinite_beam.fmu.build import build_fmu, c_host_environment
from infinite_beam.fmu.validation import open_slave
from infinite_beam.fmu.end_port import EndPortModel
from infinite_beam.fmu.native import build_native_fmu, compile_c_host

FIG5 = {"b": 0.0, "k": 5e8, "order": 8}
REPEATS = 3
EXIT_FAILURES = []  # (FMU, exit status, stderr) of host runs that measured and then died at exit

LOOP = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
int main(int argc, char **argv) {
    int n = atoi(argv[1]); long N = atol(argv[2]);
    double *M = malloc(sizeof(double) * (n + 2) * (n + 1)), z[64] = {0}, out[64], v = 0, t;
    struct timespec a, b;
    for (int i = 0; i < (n + 2) * (n + 1); ++i) M[i] = 0.9 / (n + 1) * ((i % 7) - 3) / 3.0;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long k = 0; k < N; ++k) {
        z[n] = (k % 10 == 0) ? 1.0 : 0.0;
        for (int i = 0; i < n + 2; ++i) { double s = 0; if (i == n) continue;
            for (int j = 0; j < n + 1; ++j) s += M[i * (n + 1) + j] * z[j]; out[i] = s; }
        for (int i = 0; i < n; ++i) z[i] = out[i];
        v += (z[n] - out[n + 1]) * 1e-3;
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    t = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    printf("%.6f %g\n", t / N * 1e6, v);
    return 0;
}
"""


def fmpy_us(path, n, start=None):
    s, vr = open_slave(path, name="b", start_values=start)
    F, w = [vr["F"]], [vr["w"]]
    t0 = time.perf_counter()
    for i in range(n):
        s.setReal(F, [1e6 if i < 10 else 0.0])
        s.doStep(i * 1e-7, 1e-7)
        s.getReal(w)
    dt = (time.perf_counter() - t0) / n * 1e6
    s.terminate()
    s.freeInstance()
    return dt


def host_us(host, path, n, env, io=("F", "w")):
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(path) as z:
            z.extractall(tmp)
        md = read_model_description(tmp)
        vr = {v.name: v.valueReference for v in md.modelVariables}  # (the two FMU kinds number them differently)
        r = subprocess.run([str(host), "bench", tmp, md.coSimulation.modelIdentifier, md.guid, str(n), "1e-7",
                            str(vr[io[0]]), str(vr[io[1]])], capture_output=True, text=True, env=env)
    if not r.stdout.strip():
        return float("nan")  # the host process died before it measured (reported in the table)
    if r.returncode != 0:
        EXIT_FAILURES.append((Path(path).name, r.returncode, r.stderr.strip()[-200:]))
    return float(r.stdout.split()[0])


def main(n=200000):
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        native = build_native_fmu("admittance", tmp / "native.fmu", params=FIG5)
        native_imp = build_native_fmu("impedance", tmp / "native_imp.fmu", params=FIG5)
        end = build_native_fmu("admittance", tmp / "end.fmu", kind="end")  # the default end (order auto)
        end_imp = build_native_fmu("impedance", tmp / "end_imp.fmu", kind="end")
        eb_imp = build_native_fmu("impedance", tmp / "eb_imp.fmu", kind="end", params={"model": 2})
        eb_order = EndPortModel("impedance")
        eb_order.set_parameter("model", 2)
        eb_order.initialize()
        eb_order = eb_order.bd["end"].fit.order
        end_port = EndPortModel("admittance")
        end_port.initialize()
        end_order = end_port.bd["end"].fit.order  # the same fit as the FMU's (the fit cache)
        pyfmu = build_fmu("admittance", tmp)
        host = compile_c_host(tmp / "fmu_host")
        loop_src = tmp / "loop.c"
        loop_src.write_text(LOOP)
        subprocess.run(["cc", "-O2", "-std=c99", "-D_POSIX_C_SOURCE=200809L", str(loop_src), "-o",
                        str(tmp / "loop")], check=True)
        md = read_model_description(str(native))
        n_states = 1 + 8  # [w; x] of the M = 8 fit
        clean = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
        pyenv = c_host_environment()
        # the pythonfmu FMU in the C host runs with its defaults (start values are
        # not set by the host): Timoshenko, b = 4.375e6, order auto (M = 15, shipped fit)
        res = {k: [] for k in ("loop", "nat_host", "nat_imp_host", "py_host", "nat_fmpy", "py_fmpy", "end_host",
                                 "end_imp_host", "eb_imp_host")}
        n_py = max(n // 20, 2000)
        for _ in range(REPEATS):
            r = subprocess.run([str(tmp / "loop"), str(n_states), str(10 * n)], capture_output=True, text=True)
            res["loop"].append(float(r.stdout.split()[0]))
            res["nat_host"].append(host_us(host, native, 10 * n, clean))
            res["nat_imp_host"].append(host_us(host, native_imp, 10 * n, clean, io=("w", "F")))
            res["py_host"].append(host_us(host, pyfmu, n_py, pyenv))
            res["nat_fmpy"].append(fmpy_us(native, n))
            res["py_fmpy"].append(fmpy_us(pyfmu, n_py, {**FIG5}))
            res["end_host"].append(host_us(host, end, 10 * n, clean))
            res["end_imp_host"].append(host_us(host, end_imp, 10 * n, clean, io=("w", "F")))
            res["eb_imp_host"].append(host_us(host, eb_imp, n, clean, io=("w", "F")))
    best = {k: (min(v) if not np.all(np.isnan(v)) else float("nan")) for k, v in res.items()}
    print(f"native FMU {md.coSimulation.modelIdentifier} (Fig. 5, M = 8) vs the pythonfmu FMU; "
          f"fastest of {REPEATS} interleaved runs, us per set + doStep + get")
    print(f"{'how':<44} {'native':>10} {'pythonfmu':>10} {'ratio':>8}  goal")
    print(f"{'hand-written dense C loop (M = 8, for scale)':<44} {best['loop']:>10.4f} {'':>10} {'':>8}")
    print(f"{'C host process (fmu/native/fmu_host.c)':<44} {best['nat_host']:>10.4f} {best['py_host']:>10.2f} "
          f"{best['py_host'] / best['nat_host']:>7.0f}x  native <= 0.2 us, >= 100x")
    print(f"{'native impedance FMU (Fig. 5, M = 8), C host':<44} {best['nat_imp_host']:>10.4f} {'':>10} {'':>8}")
    print(f"{'fmpy (FMU2Slave, ctypes)':<44} {best['nat_fmpy']:>10.2f} {best['py_fmpy']:>10.2f} "
          f"{best['py_fmpy'] / best['nat_fmpy']:>7.2f}x  >= 1.8x")
    print(f"{'native end InfiniteBeamEndNative, C host':<44} {best['end_host']:>10.4f} {'':>10} {'':>8}  "
          f"<= 0.3 us (the default end, Timoshenko, M = {end_order})")
    print(f"{'native end, impedance (+ super-element), C host':<44} {best['end_imp_host']:>10.4f} {'':>10} {'':>8}  "
          "<= 0.3 us (the same end; one kernel product per step, and one pass over z for f_hist, f_lag)")
    print(f"{'native Euler-Bernoulli end, impedance, C host':<44} {best['eb_imp_host']:>10.4f} {'':>10} {'':>8}  "
          f"(the default EB end, M = {eb_order}: four fractional histories; f_lag by one trial commit)")
    if np.isnan(best["py_host"]):
        print("the pythonfmu FMU did not run in the C host (libpython preloaded, PYTHONHOME/PYTHONPATH set)")
    for name, code, err in dict.fromkeys(EXIT_FAILURES):
        print(f"{name}: the C host process measured, then died at exit (status {code}: {err!r}); docs/native-fmu.md")
    return best


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200000)
