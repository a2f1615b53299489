"""Reproduction of the paper's example (Sec. 4, Table 1, Figs. 3-6) and the fit tables.

``reproduce_paper(out_dir)`` writes CSV files (always) and PNG figures (with
matplotlib, the ``plot`` extra), prints Table 1 next to the paper's values,
and measures the time-stepped Timoshenko boundary (M = 5, 7, 8, the paper's
procedure) against the exact yardstick.
"""
from __future__ import annotations

import csv
import time
from pathlib import Path

import numpy as np

from ..beam import uic60
from ..cases import FIG5, FIG6, TARGETS
from ..ports import EulerBernoulliBoundary, TimoshenkoBoundary, port_response
from ..rational import compliance_error, fit_paper, fit_stiffness, impulse_error
from ..realization import split_continued_fraction
from ..stiffness import asymptotic_stiffness, dynamic_stiffness
from ..reference.yardstick import exact_response, relative_l2_error

__all__ = ["TABLE1_PAPER", "TARGETS", "FIG5", "table1", "fig5_responses", "fig6_responses", "fit_comparison",
           "target_errors", "default_fit_fig5", "reproduce_paper"]

#: Table 1 of the paper (M = 5, b = 0, P0 = 0); signs as printed where the
#: text kept them, otherwise the signs this library's fit reproduces.
TABLE1_PAPER = {
    "P": [0.0, -2.4059e5, -7.0732, -1.515e-4, -2.4293e-9],
    "Q": [1.0, 1.4276e-4, 6.00998e-9, 1.95476e-13, 2.91726e-18, 5.05336e-23],
    "S0": [9.6198e-11, -1.3731e9, 4.2453e-10, 1.8656e8, 3.2199e-10],
    "S1": [-2.0802e-14, -3.8614e4, 3.8183e-14, 1.6073e4, 7.9140e-14],
}

#: The time-domain example (Fig. 2, Eq. 82): spring [N/m], impulse [N s],
#: pulse length [s], time step [s], end time [s].


def table1():
    """Fit and split as in Table 1; returns (fit, splitting)."""
    fit = fit_paper(uic60(b=0.0), order=5, omega_end=80000.0, omega_step=100.0, p0_zero=True)
    return fit, split_continued_fraction(fit.P, fit.Q)


def fig5_responses(orders=(5, 7, 8), *, t_end=FIG5.t_end, h=FIG5.h, progress=None):
    """Time-stepped Fig. 5 responses and the yardstick.

    Returns
    -------
    t : ndarray, shape (n,)  [s]
    exact : ndarray, shape (n,)  yardstick w(0, t) [m]
    stepped : dict  M -> ndarray, shape (n,) [m]
    """
    beam = uic60(b=0.0)
    load = FIG5.load()
    ref = exact_response(beam, load, spring=FIG5.spring, t_end=t_end, dt=h)
    n = ref.t.size - 1
    stepped = {}
    for M in orders:
        if progress:
            progress(f"  time stepping M = {M} ({n} steps)")
        bd = TimoshenkoBoundary(fit_paper(beam, order=M, p0_zero=True), h=h, spring=FIG5.spring)
        stepped[M] = port_response(bd, load, t_end=n * h).w
    return ref.t, ref.w, stepped


def fig6_responses(*, t_end: float = FIG6.t_end, h: float = FIG6.h, progress=None) -> dict:
    """Fig. 6: Euler-Bernoulli (Eq. 83) against Timoshenko on the Fig. 2 system.

    Returns a dict with ``t`` [s], the yardsticks ``exact_eb``, ``exact_t``
    and the time-stepped ``eb_gl``, ``eb_bdf2`` (fast history) and
    ``timoshenko`` (default fit) [m], and their relative L2 errors ``errors``.
    """
    beam = uic60(b=0.0)
    k = FIG5.spring
    load = FIG5.load()
    out = {}
    ref_e = exact_response(beam, load, model="euler-bernoulli", spring=k, t_end=t_end, dt=h)
    ref_t = exact_response(beam, load, model="timoshenko", spring=k, t_end=t_end, dt=h)
    n = ref_e.t.size - 1
    for scheme in ("gl", "bdf2"):
        if progress:
            progress(f"  Euler-Bernoulli, {scheme}, fast history ({n} steps)")
        bd = EulerBernoulliBoundary(beam, h=h, spring=k, scheme=scheme, history="fast")
        out[f"eb_{scheme}"] = port_response(bd, load, t_end=n * h).w
    if progress:
        progress(f"  Timoshenko, default fit ({n} steps)")
    bd = TimoshenkoBoundary(fit_stiffness(beam, spring=k), h=h, spring=k)
    out["timoshenko"] = port_response(bd, load, t_end=n * h).w
    out["errors"] = {"eb_gl": relative_l2_error(out["eb_gl"], ref_e.w),
                     "eb_bdf2": relative_l2_error(out["eb_bdf2"], ref_e.w),
                     "timoshenko": relative_l2_error(out["timoshenko"], ref_t.w),
                     "eb_vs_timoshenko_exact": relative_l2_error(ref_e.w, ref_t.w)}
    out.update(t=ref_e.t, exact_eb=ref_e.w, exact_t=ref_t.w, timoshenko_order=bd.fit.order)
    return out


def _stepped_error(beam, fit, spring, dof, ref, h=FIG5.h, *, series=False):
    load = FIG5.with_(dof=dof).load()
    if fit.model == "euler-bernoulli":
        bd = EulerBernoulliBoundary(beam, h=h, dof=dof, spring=spring, history="fast", fit=fit)
    else:
        bd = TimoshenkoBoundary(fit, h=h, spring=spring)
    w = port_response(bd, load, t_end=(ref.t.size - 1) * h).w
    return (relative_l2_error(w, ref.w), w) if series else relative_l2_error(w, ref.w)


def fit_comparison(rows=(("paper", 5), ("paper", 7), ("paper", 8), ("vf", 4), ("vf", 6), ("vf", 8),
                         ("vf", 12), ("sk", 4), ("sk", 6), ("sk", 8), ("sk", 12)),
                   *, b: float = 0.0, spring: float = FIG5.spring, progress=None) -> list:
    """Method x M on the Fig. 5 system: compliance fit error, time-stepped
    error against the yardstick, stability and passivity margins, K_fit(0).

    Returns a list of dicts (one per row)."""
    import time as _time
    import warnings

    beam = uic60(b=b)
    load = FIG5.load()
    ref = exact_response(beam, load, spring=spring, t_end=FIG5.t_end, dt=FIG5.h)
    out = []
    for method, M in rows:
        if progress:
            progress(f"  {method} M = {M}")
        t0 = _time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            fit = (fit_paper(beam, order=M, p0_zero=b == 0) if method == "paper"
                   else fit_stiffness(beam, method=method, order=M, spring=spring))
        t_fit = _time.perf_counter() - t0
        chk = fit.check()
        out.append(dict(method=method, M=M, compliance_error=compliance_error(fit, beam, spring=spring),
                        impulse_error=impulse_error(fit, beam, spring=spring),
                        time_error=_stepped_error(beam, fit, spring, "force", ref),
                        stability_margin=chk["stability_margin"], passivity_margin=chk["passivity_margin"],
                        static_stiffness=chk["static_stiffness"], passive=chk["passive"], fit_time=t_fit))
    return out


def target_errors(cases=None, *, progress=None) -> list:
    """The default fit (vector fitting, order auto) on the TARGETS cases
    (all, or the names given): chosen M, fit error, impulse and step errors
    (what ``tol`` bounds), time-stepped error against the yardstick,
    passivity, fit time [s], and the series ``t`` [s], ``w`` (stepped) and
    ``exact`` [m or rad]."""
    import warnings

    out = []
    for name in (TARGETS if cases is None else cases):
        case = TARGETS[name]
        b, spring, dof, model = case.b, case.spring, case.dof, case.model
        if progress:
            progress(f"  {name}")
        beam = case.beam()
        ref = case.exact()
        t0 = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            fit = fit_stiffness(beam, model=model, dof=dof, spring=spring)
        t_fit = time.perf_counter() - t0
        err, w = _stepped_error(beam, fit, spring, dof, ref, series=True)
        out.append(dict(case=name, M=fit.order, fit_error=fit.fit_error,
                        impulse_error=fit.report["impulse_error"], step_error=fit.report["step_error"],
                        time_error=err,
                        tol_met=not any("does not meet" in str(w.message) for w in caught),
                        passive=fit.check()["passive"], fit_time=t_fit, dof=dof, t=ref.t, w=w, exact=ref.w))
    return out


def _table(progress, path, rows, columns):
    """Print rows as a table and write them to a CSV file (booleans: yes/NO
    printed, 1/0 written; text quoted). columns: (key, header, format)."""
    def shown(v, fmt):
        return fmt.format(("yes" if v else "NO") if isinstance(v, bool) else v)

    widths = ["{:" + f[2:].split(".")[0].rstrip("}") + "}" for _, _, f in columns]  # "{:>14.3e}" -> "{:>14}"
    progress("  " + " ".join(wf.format(h) for (_, h, _), wf in zip(columns, widths)))
    for r in rows:
        progress("  " + " ".join(shown(r[k], f) for k, _, f in columns))
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([k for k, _, _ in columns])
        for r in rows:
            w.writerow([int(r[k]) if isinstance(r[k], bool) else
                        (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k, _, _ in columns])


def _savecsv(path, header, cols):
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(header), comments="")


def _matplotlib(progress):
    """pyplot with the Agg backend, or None (with a message) without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - depends on the environment
        progress("matplotlib not installed (pip install 'infinite-beam[plot]'): CSV only")
        return None
    return plt


def _write_table1(out, progress):
    progress("[1/7] Table 1: Levy fit, b = 0, M = 5, dw = 100 1/s, w_end = 80000 1/s, P0 = 0")
    fit, sp = table1()
    rows = []
    lines = [f"{'i':>2} {'P_(i-1)':>12} {'paper':>12} {'Q_i':>12} {'paper':>12} "
             f"{'S0^(i-1)':>12} {'paper':>12} {'S1^(i-1)':>12} {'paper':>12}"]
    for i in range(1, 6):
        r = [i, fit.P[i - 1], TABLE1_PAPER["P"][i - 1], fit.Q[i], TABLE1_PAPER["Q"][i],
             sp.S0[i - 1], TABLE1_PAPER["S0"][i - 1], sp.S1[i - 1], TABLE1_PAPER["S1"][i - 1]]
        rows.append(r)
        lines.append(f"{i:>2} " + " ".join(f"{v:>12.5e}" for v in r[1:]))
    for line in lines:
        progress("  " + line)
    progress(f"  fit error (relative RMS on the grid) = {fit.fit_error:.4f}; "
             f"poles [1/s]: " + ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" for p in fit.poles))
    _savecsv(out / "table1.csv", ["i", "P_im1", "P_im1_paper", "Q_i", "Q_i_paper", "S0_im1",
                                  "S0_im1_paper", "S1_im1", "S1_im1_paper"], np.array(rows).T)
    return fit, sp


def _write_stiffness_figures(out, progress):
    """Fig. 3 (exact K_F, b > 0) and Fig. 4 (K_F - K_F,inf and the paper fits, b = 0)."""
    progress("[2/7] Fig. 3: exact vertical dynamic stiffness, b = 4.375e6 N/m^2")
    beam_b = uic60()
    fig3 = {}
    for tag, wmax in (("3a", 400.0), ("3b", 70000.0)):
        w = np.linspace(0.0, wmax, 1401)
        KT = dynamic_stiffness(beam_b, w, model="timoshenko")
        KE = dynamic_stiffness(beam_b, w, model="euler-bernoulli")
        fig3[tag] = (w, KT, KE)
        _savecsv(out / f"fig{tag}.csv", ["omega", "timoshenko_re", "timoshenko_im", "eb_re", "eb_im"],
                 [w, KT.real, KT.imag, KE.real, KE.imag])
    progress("[3/7] Fig. 4: K_F - K_F,inf, exact and rational M = 5, 7 (b = 0)")
    beam0 = uic60(b=0.0)
    w4 = np.linspace(0.0, 80000.0, 1601)
    H = dynamic_stiffness(beam0, w4) - asymptotic_stiffness(beam0, w4)
    R4 = {M: fit_paper(beam0, order=M).rational(1j * w4) for M in (5, 7)}
    _savecsv(out / "fig4.csv", ["omega", "exact_re", "exact_im", "M5_re", "M5_im", "M7_re", "M7_im"],
             [w4, H.real, H.imag, R4[5].real, R4[5].imag, R4[7].real, R4[7].imag])
    return {"fig3": fig3, "w4": w4, "H": H, "R4": R4}


def _write_fig5(out, progress):
    progress("[4/7] Fig. 5: beam + spring k = 5e8 N/m, unit impulse (Eq. 82), h = 1e-7 s")
    progress("  exact yardstick (inverse FFT of F/(k + K_F))")
    t, exact, stepped = fig5_responses(progress=progress)
    errors = {M: relative_l2_error(w, exact) for M, w in stepped.items()}
    _savecsv(out / "fig5.csv", ["t", "exact"] + [f"M{M}" for M in stepped],
             [t, exact] + list(stepped.values()))
    progress("")
    progress("  Fig. 5 system, paper's fit: error of w(0, t) against the exact yardstick, 0-4.5 ms")
    progress(f"  {'M':>3} {'rel. L2 error':>14} {'max |w - w_exact| / max|w_exact|':>34} {'fit error':>10}")
    peak = np.max(np.abs(exact))
    for M, w in stepped.items():
        f = fit_paper(uic60(b=0.0), order=M)
        progress(f"  {M:>3} {errors[M]:>14.4f} {np.max(np.abs(w - exact)) / peak:>34.4f} "
                 f"{f.fit_error:>10.4f}")
    progress(f"  yardstick peak {peak:.4e} m at t = {t[np.argmax(np.abs(exact))] * 1e3:.4f} ms")
    return t, exact, stepped, errors


def _write_fig6(out, progress):
    progress("[5/7] Fig. 6: Euler-Bernoulli (Eq. 83) vs Timoshenko, k = 5e8 N/m, 0-5 ms")
    f6 = fig6_responses(progress=progress)
    _savecsv(out / "fig6.csv", ["t", "exact_eb", "exact_timoshenko", "eb_gl", "eb_bdf2", "timoshenko"],
             [f6["t"], f6["exact_eb"], f6["exact_t"], f6["eb_gl"], f6["eb_bdf2"], f6["timoshenko"]])
    e6 = f6["errors"]
    progress(f"  relative L2 error against the yardstick: Euler-Bernoulli GL {e6['eb_gl']:.2e}, "
             f"BDF2 {e6['eb_bdf2']:.2e}; Timoshenko (M = {f6['timoshenko_order']}) {e6['timoshenko']:.2e}")
    pk_e, pk_t = np.max(f6["exact_eb"]), np.max(f6["exact_t"])
    progress(f"  exact peaks: Euler-Bernoulli {pk_e:.4e} m, Timoshenko {pk_t:.4e} m; the two beam models "
             f"differ by {e6['eb_vs_timoshenko_exact']:.3f} (relative L2)")
    return f6


def _write_fit_tables(out, progress):
    progress("[6/7] fits beyond the paper, Fig. 5 system: method x M")
    comp = fit_comparison(progress=progress)
    _table(progress, out / "fits.csv", comp, [
        ("method", "method", "{:>6}"), ("M", "M", "{:>3}"), ("compliance_error", "compliance err", "{:>14.3e}"),
        ("impulse_error", "impulse err", "{:>11.3e}"), ("time_error", "time err", "{:>10.3e}"),
        ("stability_margin", "stab. margin", "{:>12.3e}"), ("passivity_margin", "pass. margin", "{:>12.3e}"),
        ("static_stiffness", "K_fit(0) [N/m]", "{:>15.4g}"), ("passive", "passive", "{:>7}"),
        ("fit_time", "fit [s]", "{:>7.2f}")])
    progress("[7/7] default fit (vector fitting, order auto, tol 1e-4 on the impulse and step errors) on the target "
             "cases, 0-4.5 ms")
    targ = target_errors(progress=progress)
    _table(progress, out / "targets.csv", targ, [
        ("case", "case", "{:<30}"), ("M", "M", "{:>3}"), ("fit_error", "fit err", "{:>9.2e}"),
        ("impulse_error", "impulse", "{:>9.2e}"), ("step_error", "step", "{:>9.2e}"),
        ("time_error", "time err", "{:>9.2e}"), ("tol_met", "tol met", "{:>7}"), ("passive", "passive", "{:>7}"), ("fit_time", "fit [s]", "{:>7.2f}")])
    return comp, targ


def default_fit_fig5(t):
    """The Fig. 5 response with the default fit (vector fitting, order auto) at the times t [s]."""
    beam0 = uic60(b=0.0)
    bd = TimoshenkoBoundary(fit_stiffness(beam0, spring=FIG5.spring), h=FIG5.h)
    load = FIG5.load()
    w = port_response(bd, load, t_end=(t.size - 1) * FIG5.h).w
    return w, bd.fit.order


def reproduce_paper(out_dir, *, plots: bool = True, progress=print) -> dict:
    """Write Table 1, Figs. 3a/3b, 4, 5 and 6 and the fit tables (CSV, and PNG
    with matplotlib) to ``out_dir``.

    Returns a dict with the fit, splitting, and the relative L2 errors of the
    time-stepped responses against the yardstick (``errors[M]``).
    """
    progress = progress or (lambda *_: None)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    plt = _matplotlib(progress) if plots else None
    fit, sp = _write_table1(out, progress)
    stiff = _write_stiffness_figures(out, progress)
    t, exact, stepped, errors = _write_fig5(out, progress)
    f6 = _write_fig6(out, progress)
    comp, targ = _write_fit_tables(out, progress)
    if plt is not None:
        from .plots import plot_all

        w_vf, M_vf = default_fit_fig5(t)
        names = plot_all(plt, out, stiff, t, exact, stepped, errors, w_vf, M_vf, f6, targ)
        progress(f"figures written to {out}/ ({', '.join(names)})")
    progress(f"done in {time.perf_counter() - t0:.1f} s; CSV files in {out}/")
    return {"fit": fit, "splitting": sp, "errors": errors, "t": t, "exact": exact,
            "stepped": stepped, "comparison": comp, "targets": targ, "fig6": f6}
