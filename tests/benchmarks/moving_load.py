"""The moving-load check of docs/moving-load.md, as a table (and a figure).

    python tests/benchmarks/moving_load.py [--figures DIR]

A constant 100 kN load on the 60E1 rail (b = 4e7 N/m^2), raised-cosine ramp
of 0.12 s, 0.18 s in all, moving over a section with absorbing ends (5 cm
elements, h = 5e-5 s): the largest error of w under the load after the ramp
and 30 ms more, against the closed-form steady state of the infinite beam;
then the same with free and clamped ends.
"""
from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from infinite_beam import uic60
from infinite_beam.track.moving_load import critical_speed, moving_load_response, steady_deflection
from infinite_beam.track.section import TrackSection

RAMP, SETTLE, H, DX = 0.12, 0.06, 5e-5, 0.05


def case(model, frac, c, ends="absorbing"):
    beam = uic60(b=4e7, c=c)
    v = frac * critical_speed(beam)
    T = RAMP + SETTLE
    t0 = time.perf_counter()
    sec = TrackSection(beam, length=v * T + 8.0, element_size=DX, h=H, model=model, ends=ends)
    t, x, w = moving_load_response(sec, load=1e5, speed=v, x0=4.0, ramp=RAMP, t_end=T)
    ws = steady_deflection(beam, load=1e5, speed=v, model=model)
    after = t >= RAMP + SETTLE / 2
    return t, w, ws, float(np.max(np.abs(w[after] - ws)) / abs(ws)), sec.n_dof, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("--figures", help="folder for moving_load.png")
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    print(f"v_cr = {critical_speed(uic60(b=4e7)):.1f} m/s (Euler-Bernoulli)")
    print(f"{'model':<16} {'v/v_cr':>6} {'c [N s/m^2]':>12} {'w_steady [m]':>13} {'absorbing':>10} {'free':>8} "
          f"{'clamped':>8} {'DOFs':>5} {'wall [s]':>8}")
    curves = []
    for model in ("timoshenko", "euler-bernoulli"):
        for frac in (0.3, 0.7):
            for c in (0.0, 2e5):
                t, w, ws, e, n, dt = case(model, frac, c)
                ef, ec = case(model, frac, c, "free")[3], case(model, frac, c, "clamped")[3]
                print(f"{model:<16} {frac:>6.1f} {c:>12.0e} {ws:>13.4e} {e:>10.1e} {ef:>8.1e} {ec:>8.1e} {n:>5} "
                      f"{dt:>8.1f}")
                if model == "timoshenko" and c == 0.0:
                    curves.append((frac, t, w, ws))
    if a.figures:
        from pathlib import Path

        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from infinite_beam.plotting import finish

        fig, ax = plt.subplots(figsize=(8, 4.5))
        for frac, t, w, ws in curves:
            ax.plot(t * 1e3, w * 1e3, label=f"v = {frac} v_cr, absorbing ends")
            ax.axhline(ws * 1e3, ls="--", color="k", lw=0.8)
        ax.set_xlabel("time t [ms]")
        ax.set_ylabel("w under the load [mm]")
        ax.set_title("Moving 100 kN load (Timoshenko, b = 4e7 N/m²): FE section vs the steady state (dashed)")
        finish(fig, [ax], Path(a.figures) / "moving_load.png")


if __name__ == "__main__":
    main()
