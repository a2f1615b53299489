"""Speed-up of ``infinite-beam sweep`` with 1 and 2 Dask workers, and the two kinds of local
worker side by side (threads of this process, processes), one run.

    python tests/benchmarks/sweep.py [--config examples/moving_load_study.toml]
    python tests/benchmarks/sweep.py --config examples/vehicle_track_study.toml

Runs the command end to end (a cold process each, ``--no-plots``): on a local cluster of 1 worker,
then 2, of the kind ``sweep.local_workers`` picks for the study, then on 2 workers of the other kind
(``--processes``, or threads through ``run_sweep(processes=False)``); checks that the tables are
identical and prints the wall times and their ratios. The study's end fits are made first (into
the cache the commands read), so that no run pays for them.
"""
from __future__ import annotations

import argparse
import csv
import io
import sys
import tempfile
import warnings
from pathlib import Path

from infinite_beam.sweep import end_fit, fit_key, load_study, local_workers, study_cases
from readme_numbers import _timed  # (this folder: a cold process's wall time)

#: a study on worker threads from the command line's own functions (the CLI has --processes only)
_THREADS = """
import sys
from infinite_beam.sweep import load_study, run_sweep, write_results
print(write_results(run_sweep(load_study(sys.argv[1]), workers=int(sys.argv[2]), processes=False, progress=None),
                    sys.argv[3], plot=False))
"""



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("--config", default=str(Path(__file__).resolve().parents[2] / "examples" / "moving_load_study.toml"))
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    study = load_study(a.config)
    for case in study_cases(study):
        end_fit(fit_key(study, case))
    processes, why = local_workers(study)
    kind = {True: "processes", False: "threads"}
    runs = [(1, processes), (2, processes), (2, not processes)]
    times, tables = {}, {}
    with tempfile.TemporaryDirectory() as d:
        for n, p in runs:
            out = Path(d) / f"{n}{kind[p]}"
            cli = [sys.executable, "-m", "infinite_beam.cli", "sweep", "--config", a.config, "--workers", str(n),
                   "--no-plots", "--out", str(out)]
            if p:
                argv = cli + ["--processes"]
            elif not processes:  # (threads: the command's default for this study)
                argv = cli
            else:
                argv = [sys.executable, "-c", _THREADS, a.config, str(n), str(out)]
            times[n, p] = _timed(argv)
            tables[n, p] = (out / "results.csv").read_text()
    print(f"{len(study_cases(study))} cases of {a.config}; the default local workers: {kind[processes]} ({why})")
    print(f"{'workers':>7} {'kind':>9} {'wall [s]':>9}")
    for n, p in runs:
        print(f"{n:>7} {kind[p]:>9} {times[n, p]:>9.1f}")
    same = len(set(tables.values())) == 1
    print(f"speed-up with 2 workers: {times[runs[0]] / times[runs[1]]:.2f}x; 2 {kind[not processes]} take "
          f"{times[runs[2]] / times[runs[1]]:.2f}x the time of 2 {kind[processes]}; tables identical: {same}")
    rows = list(csv.DictReader(io.StringIO(tables[runs[0]])))
    if "error" in rows[0]:
        worst = max(float(r["error"]) for r in rows)
        print(f"largest error against the steady state over the study: {worst:.2e}")


if __name__ == "__main__":
    main()
