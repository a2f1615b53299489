"""The main job, ``infinite-beam demo``: build the pythonfmu and native FMUs into one
folder, validate each against the exact yardstick, run the native Fig. 5 FMU in a C
host process without Python, and plot the FMU output against the yardstick.

Everything is written into the folder given; nothing goes into the source tree.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..cases import FIG5, FIG6, IMPEDANCE_FIG5
from ..reference.yardstick import relative_l2_error

__all__ = ["run_demo", "C_HOST_BOUND"]

#: the Fig. 5 response in the C host against the yardstick: the fit's own bound (validation.py uses
#: the same 1e-3 for every case through fmpy)
C_HOST_BOUND = 1e-3


def _builds(out: Path):
    from .build import build_fmu
    from .native import build_native_fmu

    builds = [(f"pythonfmu {c}", c, lambda c=c: build_fmu(c, out)) for c in ("admittance", "impedance")]
    builds += [(f"native {name}", name, lambda c=c, prm=prm, name=name: build_native_fmu(
        c, out / f"{name}.fmu", params=prm)) for name, c, prm in (
        ("InfiniteBeamNativeFig5", "admittance", FIG5.fmu_parameters()),
        ("InfiniteBeamNativeFig6", "admittance", FIG6.fmu_parameters()),
        ("InfiniteBeamImpedanceNative", "impedance", IMPEDANCE_FIG5.fmu_parameters(pulse=False)))]
    return builds


def _build_and_validate(out: Path, progress, written: list) -> tuple[int, dict]:
    from .validation import validate

    n_problems, results = 0, {}
    for label, key, build in _builds(out):
        progress(f"building the {label} FMU")
        path = build()
        written.append(path)
        problems, rows = validate(path, progress=None)
        results[key] = rows
        for r in rows:
            lib = r.get("library_difference")
            progress(f"  {r['case']}: relative L2 error against the exact yardstick {r['error']:.3e}"
                     + ("" if lib is None else f", FMU vs library {lib:.1e}"))
        for p in problems:
            progress(f"  problem: {p}")
        n_problems += len(problems)
    return n_problems, results


def _c_host(out: Path, progress, written: list) -> int:
    from .native import compile_c_host, run_in_c_host

    progress("running the native Fig. 5 FMU in a C host process without Python (fmu/native/fmu_host.c)")
    host = compile_c_host(out / "fmu_host")
    written.append(host)
    rows = run_in_c_host(host, out / "InfiniteBeamNativeFig5.fmu", dt=FIG5.h, n_steps=FIG5.n_steps)
    ref = FIG5.exact()
    err = relative_l2_error(np.concatenate([[0.0], rows[:, 1]])[:ref.w.size], ref.w)
    progress(f"  Fig. 5 in the C host: relative L2 error against the exact yardstick {err:.3e}")
    if err > C_HOST_BOUND:
        progress(f"  problem: C host result above {C_HOST_BOUND:g}")
        return 1
    return 0


def _plot(results: dict, out: Path, progress, written: list) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - plots are optional
        progress("matplotlib not installed (pip install 'infinite-beam[plot]'): no plot")
        return
    from ..plotting import finish

    fig, axs = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, r in zip(axs, results["admittance"]):
        ax.plot(r["t"] * 1e3, r["w_exact"] * 1e6, "k-", lw=2.2, label="exact (yardstick)")
        ax.plot(r["t"] * 1e3, r["w"] * 1e6, "--", label=f"FMU through fmpy (relative L2 error {r['error']:.1e})")
        ax.set_xlabel("time t [ms]")
        ax.set_ylabel("w(0, t) [10⁻⁶ m]")
        ax.set_title(f"InfiniteBeam.fmu, {r['case']}")
    finish(fig, axs, out / "demo_fmu.png")
    written.append(out / "demo_fmu.png")


def run_demo(out, *, progress=print) -> tuple[int, list]:
    """Build, validate, run in the C host and plot into the folder ``out`` (which must
    exist); returns (number of problems, the paths written)."""
    out = Path(out)
    written: list = []
    n_problems, results = _build_and_validate(out, progress, written)
    n_problems += _c_host(out, progress, written)
    _plot(results, out, progress, written)
    return n_problems, written
