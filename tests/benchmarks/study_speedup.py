"""The vehicle-track study end to end against an earlier revision of the project, and the floor under
it that no code of the project can take off, in interleaved rounds of one run:

    git worktree add /tmp/base 2babf45     # the solver before the compiled loop (docs/sweep.md)
    python tests/benchmarks/study_speedup.py --baseline /tmp/base [--rounds 3] [--config STUDY]

After one untimed run of each revision (the end fits either lacks made, and the compiled loop built, so
that no round pays for them), each round runs, each in a cold process (wall time of the process):

- the study's command, ``infinite-beam sweep --config STUDY --workers 1 --no-plots``, on the
  baseline's sources (``PYTHONPATH=BASELINE/src``) and on this tree's, both compiled to bytecode first
  (``compileall``, as an installed package is: a machine with PYTHONDONTWRITEBYTECODE set would
  otherwise compile the project's modules in every process);
- the libraries' start: a process that only does what the study's process needs of its libraries and
  nothing of the project's (with the command's collector thresholds, ``cli.GC_THRESHOLDS``) -- Python; numpy
  and scipy's linalg, sparse and special; ctypes (the C step loop's caller, ``vehicle_track.c_loop``);
  scipy.signal (P2's low-pass filter); dask.distributed's local cluster of one worker thread running one
  task; the exit with the collector frozen, as the command exits (``cli.console``).

The floor of the study is the libraries' start plus the cases' steps at one banded back-substitution of
each case's section a step (the physical floor of an implicit step, docs/vehicle-track.md, measured here
with the faster of the compiled back-substitutions, ``vehicle_track_speed._backsub_times``). The table gives the ratios baseline / study (the speed-up) and
baseline / floor (the most any code of the project could reach in that round); then the ratio of the
best times over the rounds (the estimate least moved by the shared machine's load, as timeit takes)
and of the median times; and how far the two tables differ (largest relative difference per column).
"""
from __future__ import annotations

import argparse
import csv
import io
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

from infinite_beam.cli import GC_THRESHOLDS
from infinite_beam.sweep import end_fit, fit_key, load_study, study_cases
from vehicle_track_speed import _backsub_times  # (this folder)

ROOT = Path(__file__).resolve().parents[2]

#: the libraries' start (module docstring); argv[1:4]: the collector's thresholds
_FLOOR = textwrap.dedent("""
    import gc, sys
    gc.set_threshold(*map(int, sys.argv[1:4]))  # (the command's, cli.GC_THRESHOLDS)
    import numpy, scipy.linalg, scipy.sparse, scipy.special
    import ctypes
    import scipy.signal
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as c:
        with Client(c) as client:
            client.submit(abs, -1.0).result()
    gc.freeze()
    """)


def _wall(argv, env=None) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t0


def _steps_floor(study) -> float:
    """Seconds of the study's steps at one compiled back-substitution of each case's section a step."""
    total = 0.0
    for case in study_cases(study):
        built = study["_base"].with_(case).build(end_fit=end_fit(fit_key(study, case)))
        n = int(round(built.t_end / built.section.h))
        total += n * min(_backsub_times(built.section)[:2])
    return total


def _table_difference(old: str, new: str) -> dict:
    """{column: largest relative difference} of two results tables of the same cases."""
    a, b = (list(csv.DictReader(io.StringIO(t))) for t in (old, new))
    out = {}
    for col in ("F_max", "P1", "P2", "P2_jenkins"):
        if col in a[0] and col in b[0]:
            x = np.array([float(r[col]) for r in a])
            y = np.array([float(r[col]) for r in b])
            out[col] = float(np.max(np.abs(x - y) / np.abs(x)))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    p.add_argument("--baseline", required=True, help="a source tree of the earlier revision (its src/ is run)")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds, at least 1 (default %(default)s)")
    p.add_argument("--config", default=str(ROOT / "examples" / "vehicle_track_study.toml"))
    a = p.parse_args(argv)
    if a.rounds < 1:
        p.error(f"--rounds [-] must be at least 1; received {a.rounds}")
    base_src = Path(a.baseline).resolve() / "src"
    if not (base_src / "infinite_beam" / "__init__.py").is_file():
        sys.exit(f"--baseline {a.baseline}: no src/infinite_beam in it (a checkout of the project, e.g. git worktree)")
    env_base = {**os.environ, "PYTHONPATH": str(base_src)}
    where = subprocess.run([sys.executable, "-c", "import infinite_beam; print(infinite_beam.__file__)"],
                           env=env_base, capture_output=True, text=True, check=True).stdout.strip()
    if not Path(where).is_relative_to(base_src):
        sys.exit(f"the baseline's process imports {where}, not the baseline's sources")
    for src in (base_src, ROOT / "src"):  # (bytecode as an installation has it: this machine may set
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(src)], check=True)  # PYTHONDONTWRITEBYTECODE)
    study = load_study(a.config)
    floor_steps = _steps_floor(study)  # (makes the end fits first: no run pays for them)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        floor_cmd = [sys.executable, "-c", _FLOOR, *map(str, GC_THRESHOLDS)]
        _wall(floor_cmd)
        cmd = [sys.executable, "-m", "infinite_beam.cli", "sweep", "--config", a.config, "--workers", "1",
               "--no-plots", "--force"]
        for env in (env_base, None):  # (untimed: fits either revision lacks, Numba's cache, the C loop)
            _wall(cmd + ["--out", f"{d}/warm"], env=env)
        for r in range(a.rounds):
            old = _wall(cmd + ["--out", f"{d}/old"], env=env_base)
            new = _wall(cmd + ["--out", f"{d}/new"])
            libs = _wall(floor_cmd)
            rows.append((r + 1, old, new, libs))
            print(f"  round {r + 1}/{a.rounds}: baseline {old:.1f} s, now {new:.2f} s", file=sys.stderr)
        diff = _table_difference(Path(d, "old", "results.csv").read_text(), Path(d, "new", "results.csv").read_text())
    n = len(study_cases(study))
    print(f"{n} cases of {a.config}, one worker, no plots; baseline: {a.baseline}")
    print("| round | baseline [s] | now [s] | libraries' start [s] | floor [s] | speed-up | "
          "baseline / floor |")
    print("|---|---|---|---|---|---|---|")
    for r, old, new, libs in rows:
        floor = libs + floor_steps
        print(f"| {r} | {old:.1f} | {new:.2f} | {libs:.2f} | {floor:.2f} | {old / new:.1f}x | {old / floor:.1f}x |")
    old_t, new_t, floor_t = (np.array([row[i] for row in rows]) for i in (1, 2, 3))
    floor_t = floor_t + floor_steps
    print(f"over the rounds: the best times {old_t.min():.1f} s and {new_t.min():.2f} s, "
          f"{old_t.min() / new_t.min():.1f}x (the floor's best {floor_t.min():.2f} s, {old_t.min() / floor_t.min():.1f}x); "
          f"the median times {np.median(old_t):.1f} s and {np.median(new_t):.2f} s, "
          f"{np.median(old_t) / np.median(new_t):.1f}x; the rounds' speed-ups "
          f"{(old_t / new_t).min():.1f}-{(old_t / new_t).max():.1f}x")
    print(f"floor = the libraries' start + the {n} cases' steps at one back-substitution each "
          f"({floor_steps:.2f} s); the tables differ by at most "
          + ", ".join(f"{k} {v:.1e}" for k, v in diff.items()) + " (relative)")


if __name__ == "__main__":
    main()
