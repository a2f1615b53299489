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
    """Wall times of the example commands (a cold process each, the fit cache of a fresh checkout; the
    study's end fits that do not ship are made first, so that neither sweep run pays for them)."""
    from infinite_beam import sweep

    study = sweep.load_study(ROOT / "examples/vehicle_track_study.toml")
    for case in sweep.study_cases(study):
        sweep.end_fit(sweep.fit_key(study, case))  # (into the user cache the commands read)
    exe = [sys.executable, "-m", "infinite_beam.cli"]
    vt_cmd = exe + ["vehicle-track", "--config", str(ROOT / "examples/vehicle_track.toml"), "--quiet"]
    with tempfile.TemporaryDirectory() as d:
        load = _load()
        vt = _timed(vt_cmd + ["--out", f"{d}/vt"])
        t_sim = _sim_time(f"{d}/vt")  # [s] simulated: the last time of results.csv
        vt_np = _timed(vt_cmd + ["--set", "run.engine=numpy", "--no-plots", "--out", f"{d}/vt_np"])
        vt_c = _timed(vt_cmd + ["--no-plots", "--out", f"{d}/vt_c"])
        vt_nb = _timed(vt_cmd + ["--set", "run.engine=numba", "--no-plots", "--out", f"{d}/vt_nb"])
        study_cmd = exe + ["sweep", "--config", str(ROOT / "examples/vehicle_track_study.toml"), "--no-plots"]
        sweep1 = _timed(study_cmd + ["--workers", "1", "--out", f"{d}/s1"])
        sweep2 = _timed(study_cmd + ["--workers", "2", "--out", f"{d}/s2"])
        sweep_p = _timed(study_cmd + ["--workers", "2", "--processes", "--out", f"{d}/s3"])
        same = len({Path(f"{d}/{o}/results.csv").read_text() for o in ("s1", "s2", "s3")}) == 1
    return (f"Measured by `python tests/benchmarks/readme_numbers.py timings` ({load} at the start):\n\n"
            "| command | wall time [s] | note |\n|---|---|---|\n"
            f"| `vehicle-track --config examples/vehicle_track.toml` | {vt:.1f} | {t_sim:.2f} s simulated; the whole "
            "command: start-up, the run, CSV and three figures (its end fit ships with the package: no fit) |\n"
            f"| `vehicle-track ... --no-plots` | {vt_c:.1f} | the compiled step loop (the project's C) |\n"
            f"| `vehicle-track ... --no-plots --set run.engine=numba` | {vt_nb:.1f} | Numba's loop: Numba's import and "
            "its first load from its cache in the process |\n"
            f"| `vehicle-track ... --no-plots --set run.engine=numpy` | {vt_np:.1f} | the NumPy path: "
            f"{vt_np / vt_c:.1f}× the compiled command |\n"
            f"| `sweep --config examples/vehicle_track_study.toml --workers 1` | {sweep1:.1f} | 6 cases on a worker "
            "thread of the command's process (the compiled loop releases the GIL) |\n"
            f"| `sweep ... --workers 2` | {sweep2:.1f} | {sweep2 / sweep1:.2f}× the one-worker time (six short cases: "
            "most of the time is the imports) |\n"
            f"| `sweep ... --workers 2 --processes` | {sweep_p:.1f} | {sweep_p / sweep2:.2f}× the two threads' time "
            f"(two processes to start); the three tables {'identical' if same else 'DIFFERENT'} |")


def _sim_time(folder) -> float:
    import numpy as np

    t = np.loadtxt(Path(folder) / "results.csv", delimiter=",", skiprows=1, usecols=0)
    return float(t[-1])


def _script(name, *args) -> str:
    """The stdout of ``tests/benchmarks/<name> args`` (a fresh process)."""
    r = subprocess.run([sys.executable, str(ROOT / "tests" / "benchmarks" / name), *args], capture_output=True,
                       text=True, check=True, cwd=ROOT)
    return r.stdout.strip()


def _printed(name, *args, markdown=False) -> str:
    load = _load()
    out = _script(name, *args)
    cmd = " ".join(["python tests/benchmarks/" + name, *args])
    body = out if markdown else f"```text\n{out}\n```"
    return f"`{cmd}` ({load} at the start):\n\n{body}"


def block_demo() -> str:
    """What ``infinite-beam demo`` reports: the FMUs through fmpy and the native one in a C host."""
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([sys.executable, "-m", "infinite_beam.cli", "demo", "--out", f"{d}/demo"],
                           capture_output=True, text=True, cwd=ROOT)
    keep = [ln.strip() for ln in r.stdout.splitlines()
            if ln.startswith("building") or "error against" in ln or "problem" in ln]
    return "`infinite-beam demo`:\n\n```text\n" + "\n".join(keep) + "\n```"


def block_smooth_rail() -> str:
    """The bogie on a smooth continuously supported rail against two superposed closed-form moving loads
    (the case of tests/test_vehicle_track.py::test_bogie_on_a_smooth_rail_is_two_moving_loads)."""
    import numpy as np

    from infinite_beam import uic60
    from infinite_beam.track.moving_load import steady_deflection
    from infinite_beam.track.section import TrackSection
    from infinite_beam.vehicle_track.vehicles import Bogie
    from infinite_beam.vehicle_track.solver import simulate

    beam, h, v, t_end = uic60(b=4e7, c=1e5), 5e-5, 50.0, 0.5
    bogie = Bogie()
    sec = TrackSection(beam, length=v * t_end + 12.0, element_size=0.05, h=h)
    res = simulate(sec, bogie, speed=v, x0=6.0, t_end=t_end, ramp=0.2)
    after = res.t >= 0.4
    W = bogie.static_wheel_loads
    force = float(np.max(np.abs(res.F[:, after] / W[:, None] - 1.0)))
    two_a = 2 * bogie.half_wheelbase
    rail = max(float(np.max(np.abs(res.w[i, after] / (steady_deflection(beam, load=W[0], speed=v)
                                                       + steady_deflection(beam, load=W[0], speed=v, xi=xi)) - 1.0)))
               for i, xi in enumerate((two_a, -two_a)))
    return (f"The bogie at {v:g} m/s on a smooth continuously supported rail (b = 4e7 N/m², c = 1e5 N s/m², "
            f"absorbing ends, h = {h:g} s, 5 cm elements), 0.4–0.5 s: contact forces within **{_e(force)}** of the "
            f"static wheel loads ({W[0] / 1e3:.1f} kN), the rail under each wheel within **{_e(rail)}** of two "
            f"superposed closed-form moving loads.")


def block_user_stiffness() -> str:
    """examples/user_stiffness.py: the rail on a layered ground, exact and measured with noise."""
    load = _load()
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "user_stiffness.py")], capture_output=True, text=True,
                       check=True, cwd=ROOT)
    return f"`python examples/user_stiffness.py` ({load} at the start):\n\n{r.stdout.strip()}"


BLOCKS = {
    "results": block_results, "demo": block_demo,
    "throughput": lambda: _printed("native_throughput.py"),
    "tolerance_cost": lambda: _printed("default_tol.py"),
    "truncation": lambda: _printed("truncation.py"),
    "moving_load": lambda: _printed("moving_load.py"),
    "smooth_rail": block_smooth_rail,
    "mesh_ripple": lambda: _printed("mesh_ripple.py", markdown=True),
    "dipped_joint": lambda: _printed("dipped_joint.py", markdown=True),
    "vehicle_speed": lambda: _printed("vehicle_track_speed.py", markdown=True),
    "cosim_couplings": lambda: _printed("cosim.py", markdown=True),
    "timings": block_timings,
    "user_stiffness": block_user_stiffness,
}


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
