"""Cost of one boundary step, per call form, now and (optionally) at an
earlier revision, side by side in one run.

    python tests/benchmarks/step_kernels.py [--before REV]

Cases: Timoshenko Fig. 5 system (b = 0, k = 5e8 N/m, M = 8) through step(F),
step(F, F_end) and run(); Euler-Bernoulli b = 4.375e6, k = 5e8 N/m (rational
part M = 7, fast history) through step(F). Each is the fastest of 5 blocks of
20000 steps. ``--before REV`` extracts src/ of that git revision into a
temporary folder and times the same calls there in a subprocess.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

N = 20000


def _best(fn, reps=5):
    best = float("inf")
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best / N * 1e6


def measure() -> dict:
    import numpy as np

    from infinite_beam import EulerBernoulliBoundary, TimoshenkoBoundary, fit_stiffness, uic60

    h = 1e-7
    tim = TimoshenkoBoundary(fit_stiffness(uic60(b=0.0), spring=5e8, order=8), h=h, spring=5e8)
    F = np.sin(np.arange(N) * 1e-3) * 1e3
    Fl = F.tolist()

    def held():
        for f in Fl:
            tim.step(f)

    def ramped():
        for f in Fl:
            tim.step(f, f)

    def run():
        tim.run(F)

    beam = uic60()
    eb = EulerBernoulliBoundary(beam, h=h, spring=5e8, history="fast",
                                fit=fit_stiffness(beam, model="euler-bernoulli", spring=5e8, order=7))

    def eb_step():
        for f in Fl:
            eb.step(f)

    return {"Timoshenko step(F)": _best(held), "Timoshenko step(F, F_end)": _best(ramped),
            "Timoshenko run()": _best(run), "Euler-Bernoulli step(F)": _best(eb_step)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("--before", help="git revision to compare with (e.g. HEAD~3)")
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    now = measure()
    if a.json:
        print(json.dumps(now))
        return
    before = {}
    if a.before:
        root = Path(__file__).resolve().parents[2]
        with tempfile.TemporaryDirectory() as tmp:
            archive = subprocess.run(["git", "-C", str(root), "archive", a.before, "src"], check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
            env = dict(os.environ, PYTHONPATH=str(Path(tmp) / "src"))
            out = subprocess.run([sys.executable, __file__, "--json"], env=env, check=True,
                                 capture_output=True, text=True).stdout
            before = json.loads(out.strip().splitlines()[-1])
    print(f"{'case':<28} {'now [us/step]':>14}" + (f" {a.before + ' [us/step]':>18} {'speed-up':>9}" if before else ""))
    for k, v in now.items():
        line = f"{k:<28} {v:>14.2f}"
        if before:
            line += f" {before[k]:>18.2f} {before[k] / v:>8.2f}x"
        print(line)


if __name__ == "__main__":
    main()
