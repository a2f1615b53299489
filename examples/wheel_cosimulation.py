"""Co-simulate InfiniteBeam.fmu with a wheel FMU in two masters, and find
where the coupling converges and where it becomes unstable.

The wheel (600 kg on a 1.2e9 N/m contact spring, 100 N s force pulse over
0.1 ms) sits on the rail (60E1 on its Winkler bed, Eq. 77; Timoshenko, the default fit, order auto: M = 15).
Both FMUs are built with the library's builder; the masters are a plain fmpy
loop (Jacobi: both FMUs step with the other's last output) and libcosim
(libcosimpy). Every co-simulation is compared with the library's monolithic
solution of the same coupled system (same fit, stepped exactly at 1 us) and
with the exact coupled response (exact stiffness).

    python examples/wheel_cosimulation.py [OUT_DIR]
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from infinite_beam import relative_l2_error, uic60
from infinite_beam.cosim.masters import cosimulate_fmpy, cosimulate_libcosim
from infinite_beam.cosim.wheel import exact_coupled, monolithic
from infinite_beam.rational import fit_stiffness
from infinite_beam.fmu.build import build_fmu

STEPS = (1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4)


def main(show_plot: bool = False, out_dir: str | None = None, *, t_end: float = 0.01, steps=STEPS,
         libcosim_steps=(1e-6, 1e-5)) -> dict:
    beam = uic60()
    h_ref = 1e-6
    fit = fit_stiffness(beam)  # the default fit, as in the FMU (order auto)
    t_m, w_m, _ = monolithic(fit, t_end=t_end, h=h_ref)
    ex = exact_coupled(beam, t_end=t_end, dt=h_ref)
    print(f"monolithic (library, M = {fit.order}) vs exact coupled response: {relative_l2_error(w_m, ex.w):.3e}")
    rows = []
    with tempfile.TemporaryDirectory() as d:
        rail = build_fmu("admittance", d)
        wheel = build_fmu("wheel", d)
        for dt in steps:
            m = int(round(dt / h_ref))
            t, w, _ = cosimulate_fmpy(rail, wheel, dt=dt, t_end=t_end)
            stable = w.size == w_m[::m].size and np.max(np.abs(w)) < 10 * np.max(np.abs(w_m))
            err = relative_l2_error(w, w_m[::m]) if w.size == w_m[::m].size else float("inf")
            rows.append(dict(master="fmpy loop", dt=dt, error=err, stable=stable,
                             error_exact=relative_l2_error(w, ex.w[::m]) if w.size == ex.w[::m].size else np.inf))
            if dt in libcosim_steps:
                t2, w2, _ = cosimulate_libcosim(rail, wheel, dt=dt, t_end=t_end)
                rows.append(dict(master="libcosim", dt=dt, error=relative_l2_error(w2, w_m[::m]),
                                 stable=True, error_exact=relative_l2_error(w2, ex.w[::m]),
                                 master_difference=float(np.max(np.abs(w2 - w)) / np.max(np.abs(w)))))
    print(f"{'master':<10} {'dt [s]':>8} {'vs monolithic':>14} {'vs exact':>10} {'stable':>7}")
    for r in rows:
        print(f"{r['master']:<10} {r['dt']:>8.0e} {r['error']:>14.3e} {r['error_exact']:>10.3e} "
              f"{'yes' if r['stable'] else 'NO':>7}")
    if out_dir is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        fmpy_rows = [r for r in rows if r["master"] == "fmpy loop"]
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        ok = [r for r in fmpy_rows if r["stable"]]
        ax.loglog([r["dt"] for r in ok], [r["error"] for r in ok], "o-", label="fmpy loop vs monolithic")
        lc = [r for r in rows if r["master"] == "libcosim"]
        ax.loglog([r["dt"] for r in lc], [r["error"] for r in lc], "s", mfc="none", ms=10, label="libcosim")
        for r in fmpy_rows:
            if not r["stable"]:
                ax.axvline(r["dt"], color="r", alpha=0.3)
        ax.set_xlabel("communication step dt [s]")
        ax.set_ylabel("relative L2 error of w_rail")
        ax.set_title("Wheel on the rail FMU: co-simulation error (red: unstable)")
        from infinite_beam.plotting import finish

        finish(fig, [ax], out / "cosim_error.png")
    return {"rows": rows}


if __name__ == "__main__":
    from infinite_beam import InfiniteBeamError
    from infinite_beam.cli_checks import require_extra

    try:  # a missing extra is said as such, not as a traceback
        require_extra(("pythonfmu", "fmpy"), "fmu", "this example")
        require_extra("libcosimpy", "cosim", "its libcosim master")
        if len(sys.argv) > 1:
            require_extra("matplotlib", "plot", "its figure")
    except InfiniteBeamError as exc:
        print(f"wheel_cosimulation.py: error: {exc}", file=sys.stderr)
        sys.exit(2)
    main(out_dir=sys.argv[1] if len(sys.argv) > 1 else None)
