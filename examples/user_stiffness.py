"""A stiffness of your own: a rail on a layered ground, and the same ground measured with noise.

1. The 60E1 rail on a layered ground (``ground.LayeredGround``: a ballast layer in series with a
   soft half-space, Wolf's cone) has an exact point stiffness K(s). It is fitted, stepped as a
   port under a 1 ms pulse, and compared with its exact response.
2. A synthetic measurement of the same track: K(i w) from 0 to 5 kHz every 2 Hz, with complex
   Gaussian noise of a given relative level on the receptance 1/K, written to CSV and read back
   (``PointStiffness.from_csv``, as ``infinite-beam fit --data`` does). The fit is measured
   against the data on the frequency axis (a table says nothing off it), so it cannot get below
   the noise: the order search runs to its limit and warns. The table shows what the noise does to
   the time response, against the exact one of the ground model.

    python examples/user_stiffness.py [--plot user_stiffness.png]
"""
from __future__ import annotations

import argparse
import tempfile
import warnings
from pathlib import Path

import numpy as np

from infinite_beam import uic60
from infinite_beam.ground import LayeredGround
from infinite_beam.point_stiffness import PointStiffness, write_stiffness_csv
from infinite_beam.ports import TimoshenkoBoundary, port_response
from infinite_beam.rational import fit_stiffness
from infinite_beam.reference.loads import rectangular_pulse

H, T_END = 2e-5, 2e-2  # [s]: the step and the end of the run
PULSE = rectangular_pulse(1.0, 1e-3)  # 1 N s over 1 ms
NOISE = (0.0, 1e-3, 1e-2, 5e-2)


def measured(source: PointStiffness, noise: float, path: Path, seed: int = 1) -> Path:
    """K(i w) of ``source`` at 0 .. 5 kHz every 2 Hz, its receptance with relative complex noise."""
    w = 2.0 * np.pi * np.arange(0.0, 5001.0, 2.0)
    K = source.axis(w)
    rng = np.random.default_rng(seed)
    Y = 1.0 / K[1:] * (1.0 + noise * (rng.normal(size=w.size - 1) + 1j * rng.normal(size=w.size - 1)) / np.sqrt(2))
    return write_stiffness_csv(path, w, np.concatenate([[K[0]], 1.0 / Y]))


def run(source: PointStiffness, exact) -> tuple:
    """(fit, stepped response, its relative L2 error against ``exact``)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a noisy table cannot meet the tolerance
        fit = fit_stiffness(source, h=H)
    r = port_response(TimoshenkoBoundary(fit, h=H), PULSE, t_end=T_END)
    return fit, r, float(np.linalg.norm(r.w - exact.w) / np.linalg.norm(exact.w))


def main(argv=None) -> list:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    p.add_argument("--plot", default=None, help="write the figure to this file (needs matplotlib)")
    a = p.parse_args(argv)
    ground = LayeredGround()
    source = ground.rail_stiffness(uic60())
    exact = source.exact_response(PULSE, t_end=T_END, dt=H)
    rows = [("the ground model K(s) (exact)", *run(source, exact))]
    with tempfile.TemporaryDirectory() as d:
        for noise in NOISE:
            path = measured(source, noise, Path(d) / "measured.csv")
            with warnings.catch_warnings():  # noise makes Im K < 0 where it is small: noted, made passive
                warnings.simplefilter("ignore", UserWarning)
                table = PointStiffness.from_csv(path, c_inf=source.c_inf)  # c_inf: the rail's (known)
            rows.append((f"measured, noise {100 * noise:g} %", *run(table, exact)))
    print(f"The 60E1 rail on a layered ground (static bed {ground.static_bed:.3g} N/m^2), 1 N s over 1 ms, "
          f"h = {H:g} s, 0-{1e3 * T_END:g} ms:\n")
    print("| stiffness | M | impulse / step error of the fit (against its data) | response vs exact |")
    print("|---|---|---|---|")
    for name, fit, _, err in rows:
        print(f"| {name} | {fit.order} | {fit.report['impulse_error']:.2g} / {fit.report['step_error']:.2g} | "
              f"{err:.2g} |")
    if a.plot:
        figure(source, rows, exact, a.plot)
    return rows


def figure(source, rows, exact, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from infinite_beam.plotting import finish

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    w = 2.0 * np.pi * np.arange(2.0, 5001.0, 2.0)
    with tempfile.TemporaryDirectory() as d, warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        noisy = PointStiffness.from_csv(measured(source, 1e-2, Path(d) / "m.csv"), c_inf=source.c_inf)
    ax1.loglog(w / (2 * np.pi), np.abs(1.0 / noisy.axis(w)), ".", ms=1, color="0.6", label="measured, 1 % noise")
    ax1.loglog(w / (2 * np.pi), np.abs(1.0 / source.axis(w)), "k", label="ground model (exact)")
    ax1.loglog(w / (2 * np.pi), np.abs(1.0 / rows[3][1].stiffness(w)), "C1--", label=f"fit of the measurement (M = {rows[3][1].order})")
    ax1.set(xlabel="frequency [Hz]", ylabel="receptance |w/F| [m/N]", title="point receptance")
    ax2.plot(1e3 * exact.t, 1e9 * exact.w, "k", label="exact")
    for name, fit, r, err in rows[1::2]:
        ax2.plot(1e3 * r.t, 1e9 * r.w, "--", label=f"{name} (error {err:.1g})")
    ax2.set(xlabel="time t [ms]", ylabel="displacement w [nm]", title="response to 1 N s over 1 ms")
    finish(fig, (ax1, ax2), path)


if __name__ == "__main__":
    main()
