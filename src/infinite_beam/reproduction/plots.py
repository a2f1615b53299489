"""The figures of ``paper.reproduce_paper`` (matplotlib, the ``plot`` extra)."""
from __future__ import annotations

import numpy as np

from ..plotting import finish
from ..reference.yardstick import relative_l2_error

__all__ = ["plot_all"]


def plot_all(plt, out, stiff, t, exact, stepped, errors, w_vf, M_vf, f6, targ) -> list:
    """Every figure; returns the file names written in ``out``."""
    _plot_paper_figures(plt, out, stiff["fig3"], stiff["w4"], stiff["H"], stiff["R4"], t, exact, stepped, errors)
    _plot_improved(plt, out, t, exact, stepped[8], w_vf, M_vf)
    _plot_fig6(plt, out, f6)
    _plot_targets(plt, out, targ)
    return ["fig3a.png", "fig3b.png", "fig4.png", "fig5.png", "fig5_improved.png", "fig6.png", "targets.png"]


def _plot_targets(plt, out, targ):
    fig, axes = plt.subplots(4, 2, figsize=(11, 11), sharex=True)
    axes = axes.ravel()
    for ax, r in zip(axes, targ):
        scale, unit = (1e6, "µm") if r["dof"] == "force" else (1e6, "µrad")
        ax.plot(r["t"] * 1e3, r["exact"] * scale, "k-", lw=2, label="exact (yardstick)")
        ax.plot(r["t"] * 1e3, r["w"] * scale, "--", color="tab:orange", lw=1.2,
                label="time-stepped, default fit")
        ax.set_title(f"{r['case']}: M = {r['M']}, error {r['time_error']:.1e}", fontsize=9)
        ax.set_ylabel(("w" if r["dof"] == "force" else "φ") + f" [{unit}]")
    for ax in axes[len(targ):]:
        ax.axis("off")
    for ax in axes[len(targ) - 2:len(targ)]:
        ax.set_xlabel("time t [ms]")
        ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle("Target cases: default fit (order auto, passive) against the exact response, h = 1e-7 s")
    finish(fig, axes[:len(targ)], out / "targets.png")


def _plot_fig6(plt, out, f6):
    t = f6["t"] * 1e3
    e = f6["errors"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, f6["exact_t"] * 1e6, "k-", lw=2.2, label="Timoshenko, exact")
    ax.plot(t, f6["timoshenko"] * 1e6, "c:", lw=2,
            label=f"Timoshenko, stepped (M = {f6['timoshenko_order']}): relative L2 error {e['timoshenko']:.1e}")
    ax.plot(t, f6["exact_eb"] * 1e6, "r-", lw=2.2, alpha=0.6, label="Euler-Bernoulli, exact")
    ax.plot(t, f6["eb_bdf2"] * 1e6, "b--", lw=1.2,
            label=f"Euler-Bernoulli, BDF2 fast history: relative L2 error {e['eb_bdf2']:.1e}")
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("vertical displacement w(0, t) [10⁻⁶ m]")
    ax.set_title("Fig. 6: beam models on a spring k = 5e8 N/m, unit impulse, h = 1e-7 s")
    finish(fig, [ax], out / "fig6.png")


def _plot_improved(plt, out, t, exact, w_paper, w_vf, M_vf):
    e_p = relative_l2_error(w_paper, exact)
    e_v = relative_l2_error(w_vf, exact)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    ax.plot(t * 1e3, exact * 1e6, "k-", lw=2.2, label="exact (yardstick)")
    ax.plot(t * 1e3, w_paper * 1e6, "--", label=f"paper's fit, M = 8: rel. L2 error {e_p:.3f}")
    ax.plot(t * 1e3, w_vf * 1e6, ":", lw=2, label=f"vector fitting (default), M = {M_vf}: rel. L2 error {e_v:.1e}")
    ax.set_ylabel("w(0, t) [10⁻⁶ m]")
    ax.set_title("Fig. 5 system: paper's fit vs the default fit, against the exact response")
    ax2.semilogy(t * 1e3, np.abs(w_paper - exact) * 1e6, "--", label="|paper M = 8 − exact|")
    ax2.semilogy(t * 1e3, np.abs(w_vf - exact) * 1e6 + 1e-12, ":", lw=2, label=f"|vector fitting M = {M_vf} − exact|")
    ax2.set_xlabel("time t [ms]")
    ax2.set_ylabel("error [10⁻⁶ m]")
    ax2.set_ylim(1e-6, 1)
    finish(fig, [ax, ax2], out / "fig5_improved.png")


def _plot_paper_figures(plt, out, fig3, w4, H, R4, t, exact, stepped, errors):
    """Figs. 3a, 3b, 4 and 5 as the paper shows them."""
    for tag, (w, KT, KE) in fig3.items():
        fig, ax = plt.subplots(figsize=(7, 4.2))
        ax.plot(w, KT.real, "b-", label="Timoshenko, real part")
        ax.plot(w, KT.imag, "r-", label="Timoshenko, imaginary part")
        ax.plot(w, KE.real, "b--", label="Euler-Bernoulli, real part")
        ax.plot(w, KE.imag, "r--", label="Euler-Bernoulli, imaginary part")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel("vertical dynamic stiffness K_F [N/m]")
        ax.set_title(f"Fig. {tag}: exact K_F, 60E1 rail, b = 4.375e6 N/m²")
        finish(fig, [ax], out / f"fig{tag}.png")
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, part, name in ((axs[0], np.real, "real"), (axs[1], np.imag, "imaginary")):
        ax.plot(w4, part(H), "k-", lw=2, label="exact K_F − K_F,∞")
        for M, R in R4.items():
            ax.plot(w4, part(R), "--", label=f"rational, M = {M}")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel(f"{name} part of K_F − K_F,∞ [N/m]")
    fig.suptitle("Fig. 4: low-frequency part of K_F, Timoshenko, b = 0 (paper's Levy fit)")
    finish(fig, axs, out / "fig4.png")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t * 1e3, exact * 1e6, "k-", lw=2.2, label="exact (inverse FFT yardstick)")
    for M, w in stepped.items():
        ax.plot(t * 1e3, w * 1e6, "--", lw=1.2, label=f"paper's fit M = {M}: rel. L2 error {errors[M]:.3f}")
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("vertical displacement w(0, t) [10⁻⁶ m]")
    ax.set_title("Fig. 5: Timoshenko beam on a spring k = 5e8 N/m, unit impulse, h = 1e-7 s")
    finish(fig, [ax], out / "fig5.png")
