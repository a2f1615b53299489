"""Regenerate the README's measured blocks from runs, so that they cannot go stale.

Each block of README.md between ``<!-- readme_numbers: NAME -->`` and
``<!-- /readme_numbers: NAME -->`` is the output of ``BLOCKS[NAME]`` (a run of the
library, the CLI or a benchmark). Timings are stated with the machine's load
average at the time they were taken.

    python tests/benchmarks/readme_numbers.py                 # every block, README.md rewritten
    python tests/benchmarks/readme_numbers.py results cosim   # some blocks
    python tests/benchmarks/readme_numbers.py --check         # recompute, print the differences, write nothing
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.1f} on {os.cpu_count()} cores"


def _e(x: float, digits: int = 2) -> str:
    """3.1e-4 (not 3.1e-04)."""
    m, e = f"{x:.{digits - 1}e}".split("e")
    return f"{m}e{int(e)}"


def block_results() -> str:
    """The results table: the paper's fits and the default fit on every target case (reproduction.paper)."""
    from infinite_beam.reference.yardstick import relative_l2_error
    from infinite_beam.reproduction.paper import fig5_responses, fig6_responses, target_errors

    t, exact, stepped = fig5_responses()
    paper = ", ".join(f"{relative_l2_error(stepped[M], exact):.4f} (M = {M})" for M in sorted(stepped))
    f6 = fig6_responses()
    rows = ["| case (0–4.5 ms, h = 1e-7 s, the paper's pulse) | the paper's fit | the default fit (M chosen) |",
            "|---|---|---|"]
    for r in target_errors():
        extra = paper if r["case"].startswith("Fig. 5") else ""
        rows.append(f"| {r['case']} ({'Euler–Bernoulli' if r['case'].startswith('EB') else 'Timoshenko'}, "
                    f"{r['dof']}) | {extra} | **{_e(r['time_error'])}** (M = {r['M']}) |")
    rows.append(f"| **Fig. 6**: Euler–Bernoulli, b = 0, k = 5e8 N/m (fractional, exact asymptote; 0–5 ms) | | "
                f"**{_e(f6['errors']['eb_bdf2'], 3)}** (BDF2), {_e(f6['errors']['eb_gl'], 3)} (GL) |")
    return "\n".join(rows)


def _timed(argv) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def block_timings() -> str:
    """Wall times of the example commands (a cold process each, the fit cache of a fresh checkout)."""
    exe = [sys.executable, "-m", "infinite_beam.cli"]
    with tempfile.TemporaryDirectory() as d:
        load = _load()
        vt = _timed(exe + ["vehicle-track", "--config", str(ROOT / "examples/vehicle_track.toml"), "--quiet",
                           "--out", f"{d}/vt"])
        t_sim = _sim_time(f"{d}/vt")  # [s] simulated: the last time of results.csv
        sweep1 = _timed(exe + ["sweep", "--config", str(ROOT / "examples/vehicle_track_study.toml"), "--workers", "1",
                               "--no-plots", "--out", f"{d}/s1"])
        sweep2 = _timed(exe + ["sweep", "--config", str(ROOT / "examples/vehicle_track_study.toml"), "--workers", "2",
                               "--no-plots", "--out", f"{d}/s2"])
        same = Path(f"{d}/s1/results.csv").read_text() == Path(f"{d}/s2/results.csv").read_text()
    return (f"Measured by `python tests/benchmarks/readme_numbers.py timings` ({load} at the start):\n\n"
            "| command | wall time [s] | note |\n|---|---|---|\n"
            f"| `vehicle-track --config examples/vehicle_track.toml` | {vt:.1f} | {t_sim:.2f} s simulated: "
            f"{vt / t_sim:.0f}× slower than real time, end fit included |\n"
            f"| `sweep --config examples/vehicle_track_study.toml --workers 1` | {sweep1:.1f} | 6 cases |\n"
            f"| `sweep ... --workers 2` | {sweep2:.1f} | {sweep1 / sweep2:.2f}× faster; tables "
            f"{'identical' if same else 'DIFFERENT'} |")


def _sim_time(folder) -> float:
    import numpy as np

    t = np.loadtxt(Path(folder) / "results.csv", delimiter=",", skiprows=1, usecols=0)
    return float(t[-1])


def block_cosim() -> str:
    """The example as four FMUs in fmpy and libcosim against the monolithic solver (the cosim CLI)."""
    from infinite_beam.cosim.system import cosimulate
    from infinite_beam.vehicle_track_case import load_config

    with tempfile.TemporaryDirectory() as d:
        res = cosimulate(load_config(ROOT / "examples/vehicle_track.toml"), d, progress=None)
    e = res["errors"]
    return (f"The example (`infinite-beam cosim --config examples/vehicle_track.toml`), contact force of the leading "
            f"wheel, largest |co-simulation − monolithic| / max |F|: **{_e(e['fmpy'])}** in fmpy (SSP), "
            f"**{_e(e['libcosim'])}** in libcosim (OSP).")


BLOCKS = {"results": block_results, "cosim": block_cosim, "timings": block_timings}


def _pattern(name):
    return re.compile(rf"(<!-- readme_numbers: {name} -->\n)(.*?)(<!-- /readme_numbers: {name} -->)", re.S)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("blocks", nargs="*", help=f"blocks to regenerate, of {tuple(BLOCKS)} (default: all)")
    p.add_argument("--check", action="store_true", help="print the differences, write nothing")
    a = p.parse_args(argv)
    text = README.read_text()
    changed = 0
    unknown = set(a.blocks) - set(BLOCKS)
    if unknown:
        print(f"unknown block(s) {sorted(unknown)}; one of {tuple(BLOCKS)}", file=sys.stderr)
        return 2
    for name in a.blocks or BLOCKS:
        pat = _pattern(name)
        m = pat.search(text)
        if m is None:
            print(f"README.md has no block {name!r}", file=sys.stderr)
            return 2
        print(f"[{name}] running ...", flush=True)
        new = BLOCKS[name]() + "\n"
        if new != m.group(2):
            changed += 1
            print(f"[{name}] was:\n{m.group(2)}\n[{name}] now:\n{new}\n")
        text = pat.sub(lambda mm: mm.group(1) + new + mm.group(3), text)
    if not a.check:
        README.write_text(text)
    print(f"{changed} block(s) changed" + (" (not written: --check)" if a.check else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
