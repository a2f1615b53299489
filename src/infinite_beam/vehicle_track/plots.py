"""Figures of a vehicle-track run (docs/vehicle-track.md): contact forces,
rail and wheel displacements, deflection snapshots. Needs matplotlib (the
``plot`` extra)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import finish

__all__ = ["plot_case", "contact_force_figure", "displacement_figure", "snapshot_figure"]


def _plt():
    try:
        import matplotlib
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("figures need matplotlib: pip install 'infinite-beam[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _zoom_panel(ax, res, summary, t_irr):
    """The leading wheel's force around the irregularity: raw, low-passed (the signal P2 is the
    maximum of), the unfiltered peak, P1, P2, Jenkins' P2 and the moment the wheel reaches it."""
    from .impact import P2_CUTOFF, low_passed

    lead = int(summary.get("lead_wheel", 0))
    m = (res.t >= t_irr - 0.005) & (res.t <= t_irr + 0.03)
    tm = (res.t[m] - t_irr) * 1e3
    F = res.F[lead]
    ax.plot(tm, F[m] / 1e3, lw=1.0, label=f"wheel {lead + 1}")
    ax.plot(tm, low_passed(res.t, F)[m] / 1e3, lw=1.4, color="tab:purple", label=f"low-passed at {P2_CUTOFF:g} Hz")
    i = int(np.argmax(np.where(m, F, -np.inf)))
    ax.plot([(res.t[i] - t_irr) * 1e3], [F[i] / 1e3], "k^", label=f"unfiltered peak {F[i] / 1e3:.1f} kN")
    ax.axvline(0.0, color="0.4", lw=0.8, ls="-", label="irregularity reached")
    for key, color, ls in (("P1", "r", "--"), ("P2", "b", "--"), ("P2_jenkins", "g", "-.")):
        if np.isfinite(summary.get(key, np.nan)):
            name = "Jenkins P2" if key == "P2_jenkins" else key
            ax.axhline(summary[key] / 1e3, color=color, ls=ls, lw=0.8, label=f"{name} = {summary[key] / 1e3:.1f} kN")
    ax.set_xlabel("time after the leading wheel reaches the irregularity [ms]")
    ax.set_ylabel("contact force [kN]")


def contact_force_figure(res, summary: dict):
    """The contact forces over the run (and, with an irregularity, the zoom of ``_zoom_panel``)."""
    plt = _plt()
    t_irr = summary.get("t_irregularity")
    fig, axs = plt.subplots(1, 2 if t_irr is not None else 1, figsize=(12 if t_irr is not None else 8, 4.2),
                            squeeze=False)
    axs = list(axs[0])
    for i in range(res.F.shape[0]):
        axs[0].plot(res.t, res.F[i] / 1e3, lw=0.8, label=f"wheel {i + 1}")
    axs[0].axhline(summary["P0"] / 1e3, color="k", ls=":", lw=0.8, label="static load P0")
    axs[0].set_xlabel("t [s]")
    axs[0].set_ylabel("contact force [kN]")
    if t_irr is not None:
        _zoom_panel(axs[1], res, summary, t_irr)
    fig.suptitle("Wheel-rail contact forces")
    return fig, axs


def displacement_figure(res):
    """Rail and wheels [mm]; the vehicle body's DOFs, each on an axis of its own unit; the contact
    compressions [mm]."""
    plt = _plt()
    n_c = res.F.shape[0]
    body = list(range(n_c, len(res.names)))
    fig, axs = plt.subplots(1, 3 if body else 2, figsize=(15 if body else 11, 4.2))
    axs = list(axs)
    for i in range(n_c):
        axs[0].plot(res.t, res.w[i] * 1e3, lw=0.8, label=f"rail under wheel {i + 1}")
        axs[0].plot(res.t, res.q[i] * 1e3, lw=0.8, ls="--", label=f"{res.names[i]} (wheel)")
    axs[0].set_ylabel("displacement, down [mm]")
    comp = axs[-1]
    for i in range(n_c):
        comp.plot(res.t, (res.q[i] - res.w[i] - res.r[i]) * 1e3, lw=0.8, label=f"contact {i + 1}")
    comp.set_ylabel("contact compression [mm]")
    if body:
        ax, twin = axs[1], None
        for k in body:
            if res.names[k].startswith("theta"):
                twin = twin or ax.twinx()
                twin.plot(res.t, res.q[k] * 1e3, lw=0.8, color="tab:red", label=f"{res.names[k]} [mrad]")
                twin.set_ylabel("body rotation [mrad]")
            else:
                ax.plot(res.t, res.q[k] * 1e3, lw=0.8, label=f"{res.names[k]} [mm]")
        ax.set_ylabel("body displacement, down [mm]")
        if twin is not None:
            twin.legend(fontsize=8, loc="lower right")
    for ax in axs:
        ax.set_xlabel("t [s]")
    fig.suptitle("Rail and vehicle displacements")
    return fig, axs


def snapshot_figure(res):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 4))
    for ts, w in zip(res.snapshot_t, res.snapshots):
        ax.plot(res.section_x, w * 1e3, lw=0.8, label=f"t = {ts:.3f} s")
    ax.set_xlabel("x along the section [m]")
    ax.set_ylabel("rail deflection, down [mm]")
    ax.invert_yaxis()
    fig.suptitle("Rail deflection snapshots (absorbing ends at both section ends)")
    return fig, [ax]


def plot_case(res, summary: dict, out_dir) -> list:
    """contact_forces.png, displacements.png, snapshots.png in out_dir; returns their paths."""
    out = Path(out_dir)
    paths = [out / "contact_forces.png", out / "displacements.png", out / "snapshots.png"]
    for (fig, axs), path in zip((contact_force_figure(res, summary), displacement_figure(res), snapshot_figure(res)),
                                paths):
        finish(fig, axs, path)
    return paths
