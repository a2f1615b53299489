"""Truncating a track model: the measurements of docs/end.md, as tables.

    python tests/benchmarks/truncation.py [--figures DIR]

(a) centre response of a finite section (Timoshenko, b = 4.375e6 N/m^2,
    k = 5e8 N/m at the centre, 1 N s Hann pulse over 0.2 ms, 1 cm elements,
    h = 1e-6 s, 0-10 ms) against the exact infinite-beam yardstick, for each
    end condition, and the FE error alone (a 60 m section with absorbing ends,
    whose reflections would return after the end of the run);
(b) the reflection coefficient |R(omega)| of a travelling wave at the end,
    over the band a 1 us pulse excites;
(c) the length a section with free ends needs for the same accuracy, and the
    cost (DOFs, wall time) against the 2 m section with absorbing ends.
"""
from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error, uic60
from infinite_beam.rational.matrix_fit import fit_end_stiffness
from infinite_beam.track.reflection import reflection_coefficient
from infinite_beam.track.section import TrackSection

H, T_END, DX = 1e-6, 1e-2, 0.01


def run(beam, load, length, ends, fit=None):
    t0 = time.perf_counter()
    sec = TrackSection(beam, length=length, element_size=DX, h=H, ends=ends, springs={length / 2: 5e8},
                       end_fit=fit)
    _, w = sec.point_response(load, x=length / 2, t_end=T_END)
    return w, sec.n_dof, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("--figures", help="folder for truncation.png and reflection.png")
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    beam = uic60()
    load = raised_cosine_pulse(1.0, 2e-4, H)
    ref = exact_response(beam, load, spring=5e8, t_end=T_END, dt=H)
    t0 = time.perf_counter()
    fit = fit_end_stiffness(beam, h=H)
    t_fit = time.perf_counter() - t0
    print(f"end fit: M = {fit.order}, impulse error {fit.report['impulse_error']:.2e}, {t_fit:.1f} s (once)")
    print("\n(a) L = 2 m, centre response against the exact infinite beam, 0-10 ms")
    print(f"{'ends':<12} {'rel. L2 error':>14} {'DOFs':>6} {'wall [s]':>9}")
    runs = {}
    for ends in ("absorbing", "dashpot", "free", "clamped"):
        w, n, dt = run(beam, load, 2.0, ends, fit)
        runs[ends] = w
        print(f"{ends:<12} {relative_l2_error(w, ref.w):>14.3e} {n:>6} {dt:>9.1f}")
    w_long, n, dt = run(beam, load, 60.0, "absorbing", fit)
    e_abs = relative_l2_error(runs["absorbing"], ref.w)
    print(f"{'FE alone':<12} {relative_l2_error(w_long, ref.w):>14.3e} {n:>6} {dt:>9.1f}   (60 m, nothing returns)")
    print("\n(b) |R(omega)| of the flexural wave at the end (max over the band)")
    bands = ((1.01 * beam.omega1, 1e3), (1e3, 1e4), (1e4, beam.omega2), (beam.omega2, 3e6))
    print(f"{'ends':<12}" + "".join(f"{f'{lo:.3g}-{hi:.3g} rad/s':>22}" for lo, hi in bands))
    wr = np.geomspace(1.01 * beam.omega1, 3e6, 400)
    R = {e: reflection_coefficient(beam, wr, e, fit=fit) for e in ("absorbing", "dashpot", "free", "clamped")}
    for e, r in R.items():
        print(f"{e:<12}" + "".join(f"{np.nanmax(r[(wr >= lo) & (wr <= hi)]):>22.2e}" for lo, hi in bands))
    print(f"\n(c) free ends: the length for the accuracy of the absorbing 2 m section ({e_abs:.2e})")
    print(f"{'L [m]':>6} {'rel. L2 error':>14} {'DOFs':>6} {'wall [s]':>9}")
    for L in (4.0, 8.0, 16.0, 24.0, 32.0, 40.0):
        w, n, dt = run(beam, load, L, "free")
        e = relative_l2_error(w, ref.w)
        print(f"{L:>6.0f} {e:>14.3e} {n:>6} {dt:>9.1f}")
    if a.figures:
        _figures(a.figures, ref, runs, wr, R)


def _figures(folder, ref, runs, wr, R):
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from infinite_beam.plotting import finish

    out = Path(folder)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(ref.t * 1e3, ref.w * 1e6, "k-", lw=2.2, label="exact infinite beam")
    for ends, w in runs.items():
        ax.plot(ref.t * 1e3, w * 1e6, "--", lw=1.1, label=f"2 m section, {ends} ends: {relative_l2_error(w, ref.w):.1e}")
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("centre displacement w [10⁻⁶ m]")
    ax.set_title("Finite section (1 cm Timoshenko elements) vs the infinite beam, Hann pulse 0.2 ms")
    finish(fig, [ax], out / "truncation.png")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for e, r in R.items():
        ax.loglog(wr, np.maximum(r, 1e-12), label=e)
    ax.set_xlabel("frequency ω [rad/s]")
    ax.set_ylabel("|R(ω)|, flexural wave")
    ax.set_title("Reflection at the end of a truncated beam (b = 4.375e6 N/m²)")
    finish(fig, [ax], out / "reflection.png")


if __name__ == "__main__":
    main()
