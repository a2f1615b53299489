"""Command line: ``infinite-beam {stiffness,end-stiffness,fit,response,end-response,track-response,moving-load,
vehicle-track,cosim,sweep,build-fmu,validate-fmu,demo,paper}``.

Flags equal the library's keyword arguments; SI units (omega in rad/s); beam
defaults are the paper's 60E1 rail (Eq. 77), b = 4.375e6 N/m^2.
"""
from __future__ import annotations

import argparse
import gc
import json
import logging
import math
import re
import shutil
import sys
from pathlib import Path

import numpy as np

from .beam import Beam, uic60
from . import cli_checks as chk
from .checks import CAUSALITIES, FIT_METHODS, MODELS, REALIZATIONS, WEIGHTS
from .exceptions import InfiniteBeamError, ParameterError
from .fit_options import FIT_DEFAULTS
from .fmu.parameters import END_PARAMETERS, PARAMETERS

__all__ = ["main", "build_parser"]

_D = uic60()

EPILOG_STIFFNESS = """examples:
  infinite-beam stiffness --omega-max 80000 --omega-step 100 --out kf.csv
  infinite-beam stiffness --model euler-bernoulli --dof moment --b 0 --omega-max 1e4 --omega-step 10
  # also on the line s = 100 + i omega (column sigma): a table whose fit is the function's (horizon 0.01 s)
  infinite-beam stiffness --c 1e4 --omega-max 4.6e5 --omega-step 50 --sigma 100 --out k.csv
"""
EPILOG_FIT = """examples:
  # Table 1 of the paper (b = 0, M = 5, P0 = 0): the paper's Levy fit
  infinite-beam fit --b 0 --order 5 --omega-end 80000 --omega-step 100 --p0-zero --json
  # the default fit: vector fitting, stable, passive, K_fit(0) = K(0), order chosen for --tol
  infinite-beam fit --b 0 --spring 5e8 --json
"""
EPILOG_END_STIFFNESS = """examples:
  infinite-beam end-stiffness --omega-max 80000 --omega-step 100 --out S.csv
  infinite-beam end-stiffness --model euler-bernoulli --side left --omega-max 1e4 --omega-step 10
  infinite-beam end-stiffness --support discrete --k-p 3e8 --omega-max 31416 --omega-step 10 --out S.csv

columns: omega [rad/s], s11 [N/m], s12 [N/rad] (= s21 [N]), s22 [N m/rad], real and imaginary
parts; [F, M] = S [w, phi] at the end, F and M acting on the beam"""

EPILOG_END_RESPONSE = """examples:
  infinite-beam end-response --b 0 --k 5e8 --k-phi 1e6 --force-impulse 1 --duration 1e-6 --dt 1e-7 --t-end 4.5e-3 --out end.csv
  infinite-beam end-response --force-impulse 1 --moment-impulse 0.1 --duration 1e-6 --dt 1e-7 --t-end 4.5e-3 --exact --out exact.csv
  infinite-beam end-response --support discrete --force-impulse 1 --duration 1e-3 --dt 2e-5 --t-end 2e-2 --out sleepers.csv

time-stepped with the end fit (fit_end_stiffness, order auto; --support discrete: the periodic end's fit,
cached) or, with --exact, the yardstick"""

EPILOG_TRACK = """examples:
  infinite-beam track-response --length 2 --element-size 0.01 --spring 5e8 --impulse 1 --duration 2e-4 --pulse hann --dt 1e-6 --t-end 1e-2 --out track.csv
  infinite-beam track-response --length 2 --element-size 0.01 --spring 5e8 --impulse 1 --duration 2e-4 --pulse hann --dt 1e-6 --t-end 1e-2 --ends free --out free.csv
  infinite-beam track-response --support discrete --length 6 --element-size 0.05 --impulse 1 --duration 1e-3 --dt 2e-5 --t-end 2e-2 --out sleepers.csv

--support discrete: the rail (no bed of its own) on pads, sleepers and ballast; the absorbing ends are then
the sleepered track's periodic end (fitted once, ~20-60 s, then cached), --ends equivalent-bed the uniform
end on the supports' equivalent bed. The section is rounded to whole elements between supports and, with
periodic ends, to whole bays; the load acts at its centre."""

EPILOG_MOVING = """examples:
  infinite-beam moving-load --b 4e7 --speed 500 --load 1e5 --length 100 --element-size 0.05 --dt 5e-5 \\
      --t-end 0.18 --ramp 0.12 --out moving.csv
  infinite-beam moving-load --model euler-bernoulli --b 4e7 --c 2e5 --speed 200 --load 1e5 --length 50 \\
      --element-size 0.05 --dt 5e-5 --t-end 0.18 --ramp 0.12 --out damped.csv

w is the rail displacement under the load [m]; compare with the steady state of the infinite beam
(infinite_beam.track.moving_load.steady_deflection) once the ramp's transient has gone
"""

EPILOG_SWEEP = """examples:
  infinite-beam sweep --config examples/moving_load_study.toml --workers 2 --out study_out
  infinite-beam sweep --config study.toml --scheduler tcp://10.0.0.5:8786 --out study_out
"""

EPILOG_VEHICLE = """examples:
  infinite-beam vehicle-track --config examples/vehicle_track.toml --out vt_out
  infinite-beam vehicle-track --config examples/vehicle_track.toml --set vehicle.speed=60 --set support.k_p=3e8 --out vt60

writes results.csv (t, x, F1.., w1.., r1.., vehicle DOFs), snapshots.csv, summary.json (P1, P2, Jenkins' P2,
peak and RMS contact force) and contact_forces.png, displacements.png, snapshots.png (docs/vehicle-track.md)
"""

EPILOG_COSIM = """examples:
  infinite-beam cosim --config examples/vehicle_track.toml --out cosim_out
  infinite-beam cosim --config examples/vehicle_track.toml --masters python --coupling explicit-contact --out expl
  infinite-beam cosim --config examples/vehicle_track.toml --native --masters fmpy,libcosim,c-host --out native
  infinite-beam cosim --config examples/vehicle_track.toml --masters libcosim,ecco --out ecco

the system structures written (vehicle_track.ssp, osp/OspSystemStructure.xml) are those of examples/cosim
for the example case; docs/cosimulation.md
"""

EPILOG_RESPONSE = """examples:
  # Fig. 5 system, default fit (vector fitting, order auto), and the paper's fit M = 7
  infinite-beam response --b 0 --spring 5e8 --impulse 1 --duration 1e-6 \\
      --dt 1e-7 --t-end 4.5e-3 --out vf.csv
  infinite-beam response --b 0 --method paper --order 7 --spring 5e8 --impulse 1 --duration 1e-6 \\
      --dt 1e-7 --t-end 4.5e-3 --out m7.csv
  infinite-beam response --b 0 --spring 5e8 --impulse 1 --duration 1e-6 \\
      --dt 1e-7 --t-end 4.5e-3 --exact --out exact.csv
  # Fig. 6: the Euler-Bernoulli beam (fractional derivative, fast history)
  infinite-beam response --model euler-bernoulli --b 0 --spring 5e8 --t-end 5e-3 \\
      --history fast --history-tol 1e-8 --out eb.csv
"""


def _beam_args(p):
    g = p.add_argument_group("beam (defaults: 60E1 rail, Eq. 77)")
    g.add_argument("--E", type=float, default=_D.E, help="Young's modulus [Pa] (default %(default)g)")
    g.add_argument("--nu", type=float, default=_D.nu, help="Poisson's ratio [-] (default %(default)g)")
    g.add_argument("--I", type=float, default=_D.I, help="second moment of area [m^4] (default %(default)g)")
    g.add_argument("--A", type=float, default=_D.A, help="cross-section area [m^2] (default %(default)g)")
    g.add_argument("--rhoA", type=float, default=_D.rhoA, help="mass per length [kg/m] (default %(default)g)")
    g.add_argument("--kappa", type=float, default=_D.kappa, help="shear coefficient [-] (default %(default)g)")
    g.add_argument("--b", type=float, default=_D.b, help="Winkler stiffness [N/m^2] (default %(default)g)")
    g.add_argument("--c", type=float, default=_D.c, help="bed damping [N s/m^2] (a Kelvin bed b + c s; default 0)")


def _beam(a) -> Beam:
    return Beam(E=a.E, nu=a.nu, I=a.I, A=a.A, rhoA=a.rhoA, kappa=a.kappa, b=a.b, c=a.c)


def _data_args(p, *, end=False, both=False):
    g = p.add_argument_group("a stiffness of your own (instead of the beam; docs/user-stiffness.md)")
    point = ("point stiffness table (without --end): columns omega,re,im (omega [rad/s] >= 0, K [N/m]); "
             if not end else "")
    ends = ("end stiffness table" + (" (--end)" if both else "") + ": the columns of end-stiffness "
            "(omega,s11_re,...,s22_im), its asymptote the rail's (the beam flags but --b, --c); " if end or both else "")
    g.add_argument("--data", default=None, metavar="FILE.csv",
                   help=point + ends + "a row at omega = 0 gives the static stiffness")
    if end:
        return
    g.add_argument("--c-inf", type=float, default=None,
                   help="its dashpot asymptote K ~ c_inf s [N s/m] (default: estimated from the table's top tenth)")
    g.add_argument("--k0", type=float, default=None,
                   help="its static stiffness [N/m] (default: the row at omega = 0, else extrapolated)")


def _stiffness(a):
    """The beam, or with --data the table (``PointStiffness``; its notes on stderr), checked once."""
    if getattr(a, "data", None) is None:
        for flag in ("c_inf", "k0"):
            if getattr(a, flag, None) is not None:
                raise ParameterError(f"--{flag.replace('_', '-')} belongs to --data")
        return _beam(a)
    if getattr(a, "source", None) is not None:
        return a.source
    given = [f"--{k}" for k in ("E", "nu", "I", "A", "rhoA", "kappa", "b", "c") if getattr(a, k) != getattr(_D, k)]
    if given or a.model != "timoshenko":
        raise ParameterError(f"--data: the stiffness is the table's (with the Timoshenko port's dashpot asymptote); "
                             f"leave out {', '.join(given) or '--model'}")
    if a.method == "paper" or any(getattr(a, k, None) is not None for k in ("omega_end", "omega_step", "p0_zero")):
        raise ParameterError("--data: the paper's fit (--method paper) is for the beam only; use vf or sk")
    a.source = _data_source(a)
    return a.source


def _no_table_yardstick(a):
    if a.data is not None and a.exact:
        raise ParameterError("--data --exact: a table has no exact yardstick (it gives the stiffness at its rows "
                             "only, the yardstick needs it everywhere off the frequency axis; docs/user-stiffness.md)")


def _noting(read, *args, **kwargs):
    """``read(*args, **kwargs)`` with the warnings it gives (what a table's reader estimated) as notes on stderr."""
    import warnings

    with warnings.catch_warnings(record=True) as notes:
        warnings.simplefilter("always")
        out = read(*args, **kwargs)
    for note in notes:
        print(f"note: {note.message}", file=sys.stderr)
    return out


def _end_table(a):
    """The end table of --data, read and checked (its notes on stderr): its path. The rail's flags give the
    asymptote; --b, --c, --support discrete and --model euler-bernoulli do not apply."""
    from .end_table import end_table_data

    given = [f"--{k}" for k in ("b", "c") if getattr(a, k) is not None and getattr(a, k) != getattr(_D, k)]
    given += ["--support discrete"] if getattr(a, "support", None) == "discrete" else []
    given += ["--model euler-bernoulli"] if getattr(a, "model", None) == "euler-bernoulli" else []
    if given:
        raise ParameterError(f"--data: the end stiffness is the table's, its asymptote the Timoshenko rail's; leave "
                             f"out {', '.join(given)}")
    _noting(end_table_data, a.data, uic60(), side=a.side or "right")  # (the reader's checks; the rail's asymptote later)
    return Path(a.data)


def _data_source(a):
    """The table of --data (``PointStiffness.from_csv``), its notes on stderr."""
    from .point_stiffness import PointStiffness

    return _noting(PointStiffness.from_csv, a.data, c_inf=a.c_inf, K0=a.k0, dof=getattr(a, "dof", "force"))


def _model_dof(p, models=MODELS):
    p.add_argument("--model", choices=models, default="timoshenko")
    p.add_argument("--dof", choices=("force", "moment"), default="force",
                   help="force: K_F = F/w [N/m]; moment: K_M = M/phi [N m/rad]")


def _order(text):
    if text == "auto":
        return "auto"
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"order must be an integer or 'auto'; received {text!r}") from None


def _fit_args(p):
    g = p.add_argument_group("rational fit")
    g.add_argument("--method", choices=FIT_METHODS, default=None,
                   help="vf: vector fitting, stable, passive and statically exact (default); sk: "
                        "Sanathanan-Koerner with the same guarantees; paper: the paper's Levy fit "
                        "(default when --omega-end, --omega-step or --p0-zero is given)")
    g.add_argument("--order", type=_order, default=FIT_DEFAULTS.order,
                   help="rational degree M, or 'auto' (smallest M meeting --tol; default)")
    g.add_argument("--tol", type=float, default=FIT_DEFAULTS.tol,
                   help="bound on the impulse- and step-response errors for --order auto [-] (default %(default)g)")
    g.add_argument("--max-order", type=int, default=FIT_DEFAULTS.max_order, help="largest M for --order auto (default %(default)s)")
    g.add_argument("--horizon", type=float, default=FIT_DEFAULTS.horizon,
                   help="time over which the response matters [s] (weighting; default %(default)g)")
    g.add_argument("--weight", choices=WEIGHTS, default=FIT_DEFAULTS.weight, help="residual weight (default %(default)s)")
    g.add_argument("--omega-end", type=float, default=None,
                   help="paper method: upper end of the linear fit grid [rad/s] (default 80000)")
    g.add_argument("--omega-step", type=float, default=None,
                   help="paper method: fit grid spacing [rad/s] (default 100)")
    g.add_argument("--p0-zero", action="store_true", default=None,
                   help="paper method: fix P0 = 0 (K_fit(0) = 0; right for b = 0; default for b = 0)")


def _make_fit(a, beam, *, spring=0.0, h=None):
    from .rational import fit_paper, fit_stiffness

    paper_opts = {k: v for k, v in (("omega_end", a.omega_end), ("omega_step", a.omega_step),
                                    ("p0_zero", a.p0_zero)) if v is not None}
    method = a.method or ("paper" if paper_opts else "vf")
    if method == "paper":  # the paper fit's defaults are its own (rational.levy)
        return fit_paper(beam, model=a.model, dof=a.dof, order=a.order, **paper_opts)
    if paper_opts:
        raise InfiniteBeamError("--omega-end, --omega-step and --p0-zero belong to --method paper")
    return fit_stiffness(beam, model=a.model, dof=a.dof, method=method, order=a.order, tol=a.tol,
                         max_order=a.max_order, spring=spring, weight=a.weight, horizon=a.horizon, h=h)


def _write_csv(path, header, cols):
    data = np.column_stack(cols)
    if path:
        np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.16e")
    else:
        np.savetxt(sys.stdout, data, delimiter=",", header=",".join(header), comments="", fmt="%.16e")


def cmd_stiffness(a):
    from .point_stiffness import stiffness_rows
    from .stiffness import dynamic_stiffness, stiffness_laplace

    w = _omega_grid(a)
    K = dynamic_stiffness(_beam(a), w, model=a.model, dof=a.dof)
    line = None if a.sigma is None else stiffness_laplace(_beam(a), a.sigma + 1j * w, model=a.model, dof=a.dof)
    columns, rows = stiffness_rows(w, K, sigma=a.sigma, K_line=line)
    _write_csv(a.out, columns, rows.T)
    return 0


def _omega_count(a) -> float:
    """The number of frequency steps of --omega-max / --omega-step (checked, not allocated)."""
    ok = a.omega_step > 0 and a.omega_max >= a.omega_step and math.isfinite(a.omega_max) \
        and math.isfinite(a.omega_step)
    if not ok:
        raise InfiniteBeamError(
            f"--omega-max and --omega-step [rad/s] must be finite and > 0 with omega-max >= omega-step; "
            f"received {a.omega_max!r}, {a.omega_step!r}")
    return a.omega_max / a.omega_step


def _omega_grid(a):
    return a.omega_step * np.arange(int(round(_omega_count(a))) + 1)


def cmd_end_stiffness(a):
    from .end_stiffness import end_stiffness
    from .track.periodic import periodic_end_stiffness

    w = _omega_grid(a)
    if a.support == "discrete":
        S = periodic_end_stiffness(_beam(a).with_(b=0.0, c=0.0), _supports(a), w, model=a.model, side=a.side,
                                   offset=a.cut_offset)
    else:
        S = end_stiffness(_beam(a), w, model=a.model, side=a.side)
    _write_csv(a.out, ["omega", "s11_re", "s11_im", "s12_re", "s12_im", "s22_re", "s22_im"],
               [w, S[:, 0, 0].real, S[:, 0, 0].imag, S[:, 0, 1].real, S[:, 0, 1].imag, S[:, 1, 1].real,
                S[:, 1, 1].imag])
    return 0


def cmd_fit(a):
    from .realization import split_continued_fraction

    beam = _stiffness(a)
    fit = _make_fit(a, beam, spring=a.spring, h=a.h)
    d = fit.as_dict()
    try:
        sp = split_continued_fraction(fit.P, fit.Q)
        d["S0"], d["S1"] = sp.S0.tolist(), sp.S1.tolist()
    except InfiniteBeamError as exc:
        d["S0"] = d["S1"] = None
        d["splitting_error"] = str(exc)
    if a.json:
        print(json.dumps(d, indent=2))
    else:
        imp, stp = fit.report.get("impulse_error"), fit.report.get("step_error")
        print(f"M = {fit.order}, fit error = {fit.fit_error:.4g}"
              + ("" if imp is None else f", impulse error = {imp:.3g}")
              + ("" if stp is None else f", step error = {stp:.3g}")
              + f", condition = {fit.condition_number:.3g}")
        print(f"K_inf = {fit.c_inf:.6g} (s + {fit.shift:.6g})^{fit.alpha:g}" if fit.shift else
              f"K_inf = {fit.c_inf:.6g} s^{fit.alpha:g}")
        for key in ("P", "Q", "S0", "S1"):
            print(f"{key:>3}: " + ("n/a" if d[key] is None else " ".join(f"{v:.6e}" for v in d[key])))
        print("poles [1/s]: " + ", ".join(f"{p.real:.5g}{p.imag:+.5g}j" for p in fit.poles))
    return 0


def cmd_response(a):
    from .ports import TimoshenkoBoundary, port_response
    from .reference.loads import rectangular_pulse
    from .reference.yardstick import exact_response

    beam = _stiffness(a)
    unit = "N" if a.dof == "force" else "N m"
    load = rectangular_pulse(a.impulse, a.duration, unit=unit)
    col = "w" if a.dof == "force" else "phi"
    if a.exact:
        r = exact_response(beam, load, model=a.model, dof=a.dof, spring=a.spring, t_end=a.t_end, dt=a.dt) \
            if isinstance(beam, Beam) else beam.exact_response(load, spring=a.spring, t_end=a.t_end, dt=a.dt)
        _write_csv(a.out, ["t", col], [r.t, r.w])
        return 0
    if a.model == "euler-bernoulli":
        from .ports import EulerBernoulliBoundary

        fit = _make_fit(a, beam, spring=a.spring, h=a.dt) if beam.b > 0 else None
        bd = EulerBernoulliBoundary(beam, h=a.dt, dof=a.dof, spring=a.spring, scheme=a.scheme,
                                    history=a.history, history_tol=a.history_tol, fit=fit)
    else:
        fit = _make_fit(a, beam, spring=a.spring, h=a.dt)
        bd = TimoshenkoBoundary(fit, h=a.dt, spring=a.spring, realization=a.realization)
    if abs(a.duration / a.dt - round(a.duration / a.dt)) > 1e-9:
        print("warning: --duration is not a multiple of --dt; the pulse is sampled at step "
              "midpoints", file=sys.stderr)
    r = port_response(bd, load, t_end=a.t_end)
    _write_csv(a.out, ["t", col], [r.t, r.w])
    return 0


def cmd_end_response(a):
    from .ports import held_samples
    from .ports.end import EndBoundary
    from .rational.cache import cached_fit
    from .reference.end_yardstick import end_response
    from .reference.loads import rectangular_pulse

    beam = _beam(a)
    F = rectangular_pulse(a.force_impulse, a.duration) if a.force_impulse else None
    M = rectangular_pulse(a.moment_impulse, a.duration, unit="N m") if a.moment_impulse else None
    springs = (a.k, a.k_phi)
    discrete = a.support == "discrete"
    sup = _supports(a) if discrete else None
    if a.exact:
        r = end_response(beam, force=F, moment=M, model=a.model, side=a.side, springs=springs, t_end=a.t_end,
                         dt=a.dt, supports=sup, cut_offset=a.cut_offset if discrete else None)
        _write_csv(a.out, ["t", "w", "phi"], [r.t, r.w, r.phi])
        return 0
    opts = {} if a.order == "auto" else {"order": a.order}
    if a.data is not None:  # a table: fitted now (seconds), never cached
        from .end_table import fit_end_table

        fit = fit_end_table(a.data, beam, side=a.side, springs=springs, h=a.dt, **opts)
    elif discrete:  # the periodic end: a right-side fit with a TrackSection's arguments (one cache entry), mirrored
        from .track.section import periodic_end_fit_kwargs

        fit = cached_fit(beam.with_(b=0.0, c=0.0), kind="periodic-end",
                         **periodic_end_fit_kwargs(sup, a.dt, a.cut_offset, a.model), **opts)
        fit = fit.mirrored() if a.side == "left" else fit
    else:  # through the fit cache too: a second run with the same flags does not fit again
        fit = cached_fit(beam, kind="end", model=a.model, side=a.side, springs=springs, h=a.dt, **opts)
    n = int(round(a.t_end / a.dt))
    t = a.dt * np.arange(n + 1)
    w, phi = EndBoundary(fit, h=a.dt).run(held_samples(F, a.dt, n) if F else np.zeros(n),
                                          held_samples(M, a.dt, n) if M else np.zeros(n))
    _write_csv(a.out, ["t", "w", "phi"], [t, np.concatenate([[0.0], w]), np.concatenate([[0.0], phi])])
    return 0


def cmd_track_response(a):
    from .reference.loads import raised_cosine_pulse, rectangular_pulse
    from .track.section import TrackSection

    load = (raised_cosine_pulse(a.impulse, a.duration, a.dt) if a.pulse == "hann"
            else rectangular_pulse(a.impulse, a.duration))
    sec = TrackSection(**_track_section_args(a))
    if abs(sec.length - a.length) > 1e-9 * a.length:  # discrete supports: whole elements between supports (and whole bays)
        print(f"note: the section is {sec.length:g} m long (--length {a.length:g} rounded so that the supports "
              "fall on nodes and, with periodic ends, to whole bays); the load acts at its centre", file=sys.stderr)
    t, w = sec.point_response(load, x=sec.length / 2, t_end=a.t_end)
    _write_csv(a.out, ["t", "w"], [t, w])
    return 0


def _track_section_args(a) -> dict:
    """``TrackSection`` arguments of track-response: the bed --b, --c, or (--support discrete) the rail on
    discrete supports whose absorbing ends continue the sleepered track (the periodic end) or, with --ends
    equivalent-bed, its equivalent continuous bed; the centre spring at L/2."""
    kw = dict(length=a.length, element_size=a.element_size, h=a.dt, model=a.model,
              ends="absorbing" if a.ends == "equivalent-bed" else a.ends)
    if a.support == "discrete":
        sup = _supports(a)
        if a.cut_offset is not None:
            sup = sup.with_(offset=a.cut_offset)
        kw.update(supports=sup, end_track="equivalent-bed" if a.ends == "equivalent-bed" else "periodic")
        beam = _beam(a).with_(b=0.0, c=0.0)
    else:
        beam = _beam(a)
    kw["springs"] = {a.length / 2: a.spring}
    return dict(beam=beam, **kw)


def cmd_moving_load(a):
    from .track.moving_load import moving_load_response
    from .track.section import TrackSection

    x0 = -a.speed * a.t_end / 2 if a.x0 is None else a.x0  # the section is -L/2 <= x <= L/2
    sec = TrackSection(_beam(a), length=a.length, element_size=a.element_size, h=a.dt, model=a.model)
    t, x, w = moving_load_response(sec, load=a.load, speed=a.speed, x0=x0 + a.length / 2, ramp=a.ramp,
                                   t_end=a.t_end)
    _write_csv(a.out, ["t", "x", "w"], [t, x - a.length / 2, w])
    return 0


def _override(text):
    key, sep, value = text.partition("=")
    if not sep or "." not in key:
        raise argparse.ArgumentTypeError(f"--set takes TABLE.KEY=VALUE (e.g. vehicle.speed=60); received {text!r}")
    try:
        value = float(value)
    except ValueError:
        pass
    return key.strip(), value


def cmd_vehicle_track(a):
    case = a.case  # checked by check_vehicle_track
    built, res = case.run(progress=not a.quiet)
    summary = case.write(built, res, a.out, plot=not a.no_plots)
    keys = ("P0", "F_max", "F_min", "F_rms", "P1", "P2", "P2_jenkins", "contact_lost")
    print("  ".join(f"{k} = {summary[k]:.5g}" for k in keys if np.isfinite(summary[k])))
    print(f"written to {a.out}")
    return 0


def cmd_cosim(a):
    from .cosim.system import cosimulate

    cfg = a.case  # checked by check_cosim
    res = cosimulate(cfg, a.out, masters=a.masters.split(","), coupling=a.coupling, native=a.native, ecco_settings=a.ecco)
    print(f"contact force of wheel 1 against the monolithic solver ({a.coupling} coupling of the four FMUs, "
          f"step {cfg['run']['dt']:g} s, {'native' if a.native else 'pythonfmu'} FMUs), largest |difference| / "
          f"max |F| and run time:")
    for m, e in res["errors"].items():
        steps = f"  (the power bonds: {res['steps'][m]} variable steps)" if m in res.get("steps", {}) else ""
        print(f"  {m:9s} {e:.3g}  {res['seconds'][m]:.3g} s{steps}" if np.isfinite(e) else f"  {m:9s} {res[m]}")
    print(f"written to {a.out}")
    return 0


def cmd_sweep(a):
    from .sweep import local_workers, run_sweep, study_cases, write_results

    study = a.study  # checked by check_sweep
    processes = None
    if a.scheduler:
        where = f"the scheduler {a.scheduler}"
    else:
        processes, why = (True, "--processes") if a.processes else local_workers(study)
        n = a.workers or 1
        kind = "worker process" + "es" * (n > 1) if processes else "worker thread" + "s" * (n > 1) + " of this process"
        where = f"a local cluster of {n} {kind} ({why})"
    print(f"{len(study_cases(study))} cases on {where}")
    rows = run_sweep(study, scheduler=a.scheduler, workers=a.workers, processes=processes)
    print(write_results(rows, a.out, plot=not a.no_plots))
    return 0


#: build-fmu float flags, named as the FMU parameters (SI units; the native FMU bakes them in)
_FMU_FLAGS = ("E", "nu", "I", "A", "rhoA", "kappa", "b", "k", "k_phi", "h", "pulse_impulse", "pulse_duration",
              "history_tol", "fit_tol", "fit_horizon")
# the end FMU's own (fmu.parameters.END_PARAMETERS): the bed damping, the moment pulse, the discrete supports
_END_FLAGS = ("c", "pulse_moment_impulse", "spacing", "k_p", "c_p", "m_s", "k_b", "c_b", "cut_offset")


def _fmu_params(a) -> dict:
    """The FMU parameters given on the command line (None = the FMU default)."""
    params = {name: getattr(a, name) for name in _FMU_FLAGS + _END_FLAGS if getattr(a, name) is not None}
    if a.side is not None:
        params["side"] = 1 if a.side == "right" else 2
    if getattr(a, "support", None) is not None:
        params["support"] = 1 if a.support == "continuous" else 2
    if a.model is not None:
        params["model"] = 1 if a.model == "timoshenko" else 2
    if a.order is not None:
        params["order"] = 0 if a.order == "auto" else a.order
    if a.scheme is not None:
        params["scheme"] = 1 if a.scheme == "bdf2" else 2
    return params


def cmd_build_fmu(a):
    import warnings

    params = _fmu_params(a)
    if a.native and a.component:
        from .cosim.system import component_parameters
        from .fmu.native import build_native_fmu

        params = component_parameters(a.case)[a.component] if a.case is not None else {}
        print(build_native_fmu("component", a.out, params=params, kind=a.component, fmi=a.fmi))
        return 0
    if a.native:
        from .fmu.native import build_native_fmu

        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            path = build_native_fmu(a.causality, a.out, params=params, kind="end" if a.end else "point", fmi=a.fmi,
                                    stiffness=a.source)
        for w in caught:
            print(f"warning: {w.message}", file=sys.stderr)
    else:
        if a.fmi != 2:
            raise ParameterError(f"FMI version [-] {a.fmi}: only --native FMUs are built for FMI 3.0 (the pythonfmu "
                                 "FMUs are FMI 2.0); add --native")
        if params:
            raise ParameterError(
                f"parameter flags ({', '.join('--' + k.replace('_', '-') for k in params)}) are for --native "
                "builds; the pythonfmu FMU takes every parameter at initialisation (start values)")
        from .fmu.build import build_fmu

        kind = ("end" if a.causality == "admittance" else "end-impedance") if a.end else a.causality
        path = build_fmu(a.component or kind, a.out)
    print(path)
    return 0


def cmd_validate_fmu(a):
    from .fmu.validation import validate

    problems, rows = validate(a.path)  # InputError (status 2) for a file that is not a readable FMU
    if rows:
        print(f"{'case':<52} {'error vs yardstick':>19} {'max |FMU - library| / peak':>27}")
        for r in rows:
            lib = r.get("library_difference")
            print(f"{r['case']:<52} {r['error']:>19.3e} " + (f"{lib:>27.3e}" if lib is not None else f"{'n/a':>27}"))
    for p in problems:
        print(f"problem: {p}")
    print(f"{len(problems)} problem(s)")
    return len(problems)


def cmd_demo(a):
    from .fmu.demo import run_demo

    n_problems, written = run_demo(a.out)  # a.out: checked (and created) by check_demo
    print(f"written to {a.out}:")
    for path in written:
        print(f"  {path}")
    print(f"{n_problems} problem(s)")
    return n_problems


def cmd_paper(a):
    from .reproduction.paper import reproduce_paper

    reproduce_paper(a.out, plots=not a.no_plots)
    return 0


# ---- what each command checks before it works (the primitives: cli_checks) -------------------------------

def _mem(a, n_bytes, what, hint):
    chk.check_memory(chk.BYTES["fixed"] + n_bytes, a.max_memory, what=what, hint=hint)


def _check_supports(a):
    """--support discrete: every support value and the cut offset checked (the periodic end)."""
    from .track.periodic import bay_stiffness

    bay_stiffness(_beam(a).with_(b=0.0, c=0.0), _supports(a), np.array([1j]), model=a.model, offset=a.cut_offset)


def check_stiffness(a):
    from .checks import check_real

    _beam(a)
    if getattr(a, "sigma", None) is not None:
        check_real("--sigma (the line Re s)", a.sigma, "1/s", low=0.0, low_open=True)
    if getattr(a, "support", "continuous") == "discrete":
        _check_supports(a)
    n = (_omega_count(a) + 1) * (2 if getattr(a, "sigma", None) is not None else 1)
    _mem(a, n * chk.BYTES["frequency"], f"{n:.3g} frequencies", "use a larger --omega-step or a smaller --omega-max")
    chk.check_output_file(a.out, force=a.force)


def _check_fit_flags(a):
    from .checks import check_fit_options

    check_fit_options(tol=a.tol, max_order=a.max_order, horizon=a.horizon, order=a.order)


def check_fit(a):
    _stiffness(a)
    _check_fit_flags(a)
    if a.h is not None:
        chk.check_flag("--h", a.h, "s", low=0.0, low_open=True)


def _check_pulse(a, impulses):
    for flag in impulses:
        chk.check_flag(flag, getattr(a, flag.lstrip("-").replace("-", "_")), "N s" if "moment" not in flag else "N m s")
    chk.check_flag("--duration", a.duration, "s", low=0.0, low_open=True)


def _check_series(a, n, *, exact, what="the run"):
    per_step = (chk.BYTES["exact_step"] * max(1.0, a.dt / chk.BYTES["exact_dt_ref"]) if exact
                else chk.BYTES["step"])
    _mem(a, n * per_step, f"{what} ({n:.3g} time steps)", "use a larger --dt or a smaller --t-end")


def check_response(a):
    from .checks import check_history_tol

    _stiffness(a)
    _no_table_yardstick(a)
    _check_fit_flags(a)
    check_history_tol(a.history_tol)
    n = chk.check_time_grid(a.dt, a.t_end)
    _check_pulse(a, ("--impulse",))
    _check_series(a, n, exact=a.exact)
    chk.check_output_file(a.out, force=a.force)


def check_end_response(a):
    _beam(a)
    if a.data is not None:
        a.source = _end_table(a)
        _no_table_yardstick(a)
    if a.support == "discrete":
        _check_supports(a)
        if (a.k or a.k_phi) and not a.exact:
            raise ParameterError("--support discrete: the periodic end is fitted without end springs; leave --k and "
                                 "--k-phi out (the --exact yardstick takes them)")
    chk.check_flag("--k", a.k, "N/m", low=0.0)
    chk.check_flag("--k-phi", a.k_phi, "N m/rad", low=0.0)
    n = chk.check_time_grid(a.dt, a.t_end)
    _check_pulse(a, ("--force-impulse", "--moment-impulse"))
    if a.force_impulse == 0 and a.moment_impulse == 0:
        raise InfiniteBeamError("--force-impulse [N s] and --moment-impulse [N m s] are both 0: nothing moves")
    _check_series(a, n, exact=a.exact)
    chk.check_output_file(a.out, force=a.force)


def _check_section(a, n_steps, *, even=False):
    """--length, --element-size: at least two elements (an even number where the centre must be a node);
    a rounded element size is reported on stderr."""
    L = chk.check_flag("--length", a.length, "m", low=0.0, low_open=True)
    dx = chk.check_flag("element size --element-size (at most half of --length)", a.element_size, "m", low=0.0,
                        low_open=True, high=L / 2)
    n_el = L / dx
    _mem(a, min(n_el, 1e18) * 2 * chk.BYTES["dof"] + n_steps * chk.BYTES["step"],
         f"a section of {n_el:.3g} elements over {n_steps:.3g} steps",
         "use a larger --element-size, a shorter --length or fewer steps")
    n_el = max(int(round(n_el)), 2)
    if even and n_el % 2:
        raise InfiniteBeamError(f"--length / --element-size [-] must give an even number of elements (the load "
                                f"acts at the centre node); received {L:g} m / {dx:g} m = {L / dx:.4g}")
    if abs(L / n_el - dx) > 1e-6 * dx:
        print(f"note: --element-size rounded to {L / n_el:.6g} m ({n_el} elements over {L:g} m)", file=sys.stderr)


def check_track_response(a):
    _beam(a)
    if a.support == "discrete":
        _check_supports(a)  # (the cut offset too)
    elif a.ends == "equivalent-bed":
        raise ParameterError("--ends equivalent-bed: the ends on the equivalent continuous bed of discrete supports; "
                             "give --support discrete (a continuous bed's absorbing ends are --ends absorbing)")
    n = chk.check_time_grid(a.dt, a.t_end)
    _check_pulse(a, ("--impulse",))
    chk.check_flag("--spring", a.spring, "N/m", low=0.0)
    _check_section(a, n, even=True)
    chk.check_output_file(a.out, force=a.force)


def check_moving_load(a):
    _beam(a)
    n = chk.check_time_grid(a.dt, a.t_end)
    chk.check_flag("--load", a.load, "N")
    v = chk.check_flag("--speed", a.speed, "m/s", low=0.0)
    chk.check_flag("--ramp", a.ramp, "s", low=0.0)
    _check_section(a, n)
    half = a.length / 2
    x0 = -v * a.t_end / 2 if a.x0 is None else chk.check_flag("--x0", a.x0, "m", low=-half, high=half)
    x1 = x0 + v * a.t_end
    if x1 > half * (1 + 1e-12):
        raise InfiniteBeamError(f"the load leaves the section: it runs from x0 = {x0:g} m to x0 + speed t_end = "
                                f"{x1:g} m, and the section is -L/2 <= x <= L/2 = [{-half:g}, {half:g}] m; "
                                "shorten --t-end, lower --speed or lengthen --length")
    chk.check_output_file(a.out, force=a.force)


def _case(a):
    from .vehicle_track.case import Case

    case = Case.load(a.config).with_(dict(a.set or ()))
    g = case.geometry()
    _mem(a, 2 * g.n_elements * chk.BYTES["dof"] + g.n_steps * chk.BYTES["step"] * 4,
         f"the case ({g.n_elements} elements, {g.n_steps} steps)",
         "use a larger [run] dt or [section] element_size")
    return case


def _check_plots(a):
    if not a.no_plots:
        chk.require_extra("matplotlib", "plot", "the figures (or pass --no-plots)")


def check_vehicle_track(a):
    a.case = _case(a)
    _check_plots(a)
    chk.check_output_folder(a.out, force=a.force)


def check_cosim(a):
    from .cosim.system import check_masters

    a.masters = ",".join(check_masters((m.strip() for m in a.masters.split(",")), native=a.native))
    a.case = _case(a)
    a.ecco = None
    if a.ecco_max_step is not None or a.ecco_tolerance is not None:
        from .cosim.ecco import EccoSettings

        if "ecco" not in a.masters.split(","):
            raise InfiniteBeamError("--ecco-max-step and --ecco-tolerance set the ecco master: add ecco to --masters")
        tol = {} if a.ecco_tolerance is None else {"abs_tolerance": a.ecco_tolerance, "rel_tolerance": a.ecco_tolerance}
        a.ecco = EccoSettings(max_step_size=a.ecco_max_step or 0.0, **tol)
        a.ecco.resolved(a.case["run"]["dt"])  # (checked now: the step is the case's)
    chk.check_output_folder(a.out, force=a.force)


def check_sweep(a):
    from .sweep import check_cases, load_study

    chk.require_extra("distributed", "dask", "a study")
    _check_plots(a)
    chk.check_workers(a.workers)
    a.study = load_study(a.config)
    check_cases(a.study)  # every case's values, without running one
    if a.scheduler is not None and a.processes:
        raise InfiniteBeamError("--processes sets the workers of the local cluster: not with --scheduler "
                                "(its workers are its own)")
    chk.check_scheduler(a.scheduler)
    chk.check_output_folder(a.out, force=a.force)


def check_build_fmu(a):
    a.case = None
    if a.component is not None and (a.end or (a.native and a.component == "wheel")):
        raise InfiniteBeamError(f"--component {a.component} is a pythonfmu FMU of its own: without "
                                f"{'--end' if a.end else '--native'} (the vehicle and the track are also native)")
    if a.config is not None or a.set:
        if not (a.native and a.component in ("vehicle", "track")):
            raise InfiniteBeamError("--config and --set give the case of a --native --component vehicle|track FMU "
                                    "(a pythonfmu component takes its parameters as start values)")
        a.case = _case(a)
    if a.native and a.component is not None:
        if _fmu_params(a) or a.data is not None:
            raise InfiniteBeamError(f"the rail's parameter flags and --data are not those of the {a.component} FMU: "
                                    "its parameters come from --config (the vehicle-track case)")
        if shutil.which("cc") is None:
            raise InfiniteBeamError("--native needs a C compiler on the PATH (cc); install gcc or clang")
        if a.out is not None and not Path(a.out).is_dir():
            chk.check_output_file(a.out, force=a.force)
        return
    a.source = None
    if a.data is not None:
        if not a.native:
            raise ParameterError("--data builds a --native FMU: the point FMU (its force port from a point table) or, "
                                 "with --end, the end FMU (from an end table); the pythonfmu FMUs take the beam's")
        if a.end and (a.c_inf is not None or a.k0 is not None):
            raise ParameterError("--c-inf and --k0 belong to a point table; an end table's asymptote is the rail's")
        a.source = _end_table(a) if a.end else _data_source(a)
    elif a.c_inf is not None or a.k0 is not None:
        raise ParameterError("--c-inf and --k0 belong to --data")
    if a.native:
        from .fmu.native import native_parameters

        # the parameter values first: the FMU's own checks, and what the native runtime implements
        native_parameters("end" if a.end else "point", a.causality, _fmu_params(a))
        if shutil.which("cc") is None:
            raise InfiniteBeamError("--native needs a C compiler on the PATH (cc); install gcc or clang")
    else:
        chk.require_extra("pythonfmu", "fmu", "building the pythonfmu FMU")
    if a.out is not None and not Path(a.out).is_dir():
        chk.check_output_file(a.out, force=a.force)


def check_validate_fmu(a):
    chk.require_extra("fmpy", "fmu", "validating an FMU")


def check_demo(a):
    chk.require_extra(("pythonfmu", "fmpy"), "fmu", "the demo")
    if shutil.which("cc") is None:
        raise InfiniteBeamError("the demo builds native FMUs and a C host: it needs a C compiler (cc)")
    a.out = chk.check_output_folder(a.out if a.out is not None else chk.fresh_folder("demo_out"), force=a.force)


def check_paper(a):
    _check_plots(a)
    chk.check_output_folder(a.out, force=a.force)


class _Parser(argparse.ArgumentParser):
    """An argument error is one line on stderr (the flag, what it takes, what it got) and status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _sub(sub, name, help, epilog=None):
    p = sub.add_parser(name, allow_abbrev=False, help=help, epilog=epilog,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--max-memory", type=float, default=chk.DEFAULT_MAX_MEMORY_GIB, metavar="GIB",
                   help="refuse a run estimated to need more memory than this [GiB] (default %(default)g)")
    return p


def _add_stiffness(sub):
    s = _sub(sub, "stiffness", "exact dynamic stiffness K(omega) as CSV omega,re,im", EPILOG_STIFFNESS)
    _model_dof(s)
    _beam_args(s)
    s.add_argument("--omega-max", type=float, required=True, help="largest frequency [rad/s]")
    s.add_argument("--omega-step", type=float, required=True, help="frequency step [rad/s]")
    s.add_argument("--sigma", type=float, default=None,
                   help="also tabulate K(sigma + i omega) on this line [1/s] > 0, with a column sigma (0 on the "
                        "axis): a table whose fit with --horizon 1/sigma is the stiffness's own (docs/user-stiffness.md)")
    _out_args(s, help="CSV file (default: stdout)")
    s.set_defaults(execute=cmd_stiffness, check=check_stiffness)


def _out_args(p, **out) -> None:
    """``--out`` (its help and default as given) and ``--force`` (overwrite it), for every command that writes."""
    p.add_argument("--out", **out)
    p.add_argument("--force", action="store_true", help="overwrite existing output")


def _floats(p, rows):
    """Float options from (flag, default, help) rows; the default is shown."""
    for flag, default, text in rows:
        p.add_argument(flag, type=float, default=default, help=f"{text} (default {default:g})")


def _end_args(p):
    p.add_argument("--model", choices=MODELS, default="timoshenko")
    p.add_argument("--side", choices=("right", "left"), default="right",
                   help="where the semi-infinite beam lies: x >= 0 (right, default) or x <= 0 (left)")
    _beam_args(p)


def _support_args(p):
    """--support and the discrete supports' flags (named as the TOML keys; defaults DiscreteSupports')."""
    from .track.supports import DiscreteSupports

    d = DiscreteSupports()
    p.add_argument("--support", choices=("continuous", "discrete"), default="continuous",
                   help="continuous: the beam's own bed --b, --c (default); discrete: the rail (no bed of its own) "
                        "on pads, sleepers and ballast at --spacing")
    g = p.add_argument_group("discrete supports (--support discrete; one rail's share per support)")
    for flag, name, unit, help_ in (("--spacing", "spacing", "m", "support spacing"), ("--k-p", "k_p", "N/m", "pad "
                                    "stiffness"), ("--c-p", "c_p", "N s/m", "pad damping"), ("--m-s", "m_s", "kg",
                                    "sleeper mass"), ("--k-b", "k_b", "N/m", "ballast stiffness"),
                                    ("--c-b", "c_b", "N s/m", "ballast damping")):
        g.add_argument(flag, type=float, default=getattr(d, name), help=f"{help_} [{unit}] (default %(default)g)")
    g.add_argument("--cut-offset", type=float, default=None,
                   help="distance from the cut to the first support beyond it [m] (default: half the spacing, "
                        "a mid-span cut)")


def _supports(a):
    from .track.supports import DiscreteSupports

    if a.b != _D.b or a.c != _D.c:
        raise ParameterError("--support discrete: the rail has no bed of its own (its support is --spacing, --k-p, "
                             "--c-p, --m-s, --k-b, --c-b); leave --b and --c out")
    return DiscreteSupports(spacing=a.spacing, k_p=a.k_p, c_p=a.c_p, m_s=a.m_s, k_b=a.k_b, c_b=a.c_b)


def _add_end_stiffness(sub):
    s = _sub(sub, "end-stiffness", "exact 2 x 2 end stiffness S(omega) of the semi-infinite beam (continuously "
                                   "or discretely supported) as CSV", EPILOG_END_STIFFNESS)
    _end_args(s)
    _support_args(s)
    s.add_argument("--omega-max", type=float, required=True, help="largest frequency [rad/s]")
    s.add_argument("--omega-step", type=float, required=True, help="frequency step [rad/s]")
    _out_args(s, help="CSV file (default: stdout)")
    s.set_defaults(execute=cmd_end_stiffness, check=check_stiffness)


def _add_end_response(sub):
    r = _sub(sub, "end-response", "end response [w, phi](t) of the semi-infinite beam to force and moment "
                                   "pulses, CSV t,w,phi",
             EPILOG_END_RESPONSE)
    _end_args(r)
    _support_args(r)
    _data_args(r, end=True)
    _floats(r, (("--k", 0.0, "end spring on w [N/m]"), ("--k-phi", 0.0, "end spring on phi [N m/rad]"),
                ("--force-impulse", 0.0, "end force pulse: impulse [N s]"),
                ("--moment-impulse", 0.0, "end moment pulse: impulse [N m s]"),
                ("--duration", 1e-6, "pulse length [s]"), ("--dt", 1e-7, "time step [s]"),
                ("--t-end", 4.5e-3, "end time [s]")))
    r.add_argument("--exact", action="store_true", help="the exact yardstick instead of time stepping")
    r.add_argument("--order", type=_order, default="auto", help="rational degree M or auto (default auto)")
    _out_args(r, help="CSV file (default: stdout)")
    r.set_defaults(execute=cmd_end_response, check=check_end_response)


def _add_track_response(sub):
    r = _sub(sub, "track-response", "centre response of a finite track section (beam elements on the bed) to a "
                                     "point force on a spring, with absorbing (or other) ends, CSV t,w",
             EPILOG_TRACK)
    r.add_argument("--model", choices=MODELS, default="timoshenko")
    _beam_args(r)
    r.add_argument("--length", type=float, required=True, help="section length L [m]")
    r.add_argument("--element-size", type=float, required=True, help="element length [m]")
    _floats(r, (("--spring", 0.0, "support spring at the centre [N/m]"), ("--impulse", 1.0, "pulse impulse [N s]"),
                ("--duration", 2e-4, "pulse length [s]")))
    r.add_argument("--pulse", choices=("hann", "rect"), default="hann",
                   help="hann: F = (J/T)(1 - cos 2 pi t/T) on [0, T] (band-limited; default); rect: constant J/T")
    _floats(r, (("--dt", 1e-6, "time step [s]"), ("--t-end", 1e-2, "end time [s]")))
    r.add_argument("--ends", choices=("absorbing", "equivalent-bed", "free", "clamped", "dashpot"), default="absorbing",
                   help="end conditions (default absorbing: the semi-infinite track beyond, as a super-element; with "
                        "--support discrete the sleepered track, the periodic end; equivalent-bed: absorbing ends "
                        "on the discrete supports' equivalent continuous bed)")
    _support_args(r)
    _out_args(r, help="CSV file (default: stdout)")
    r.set_defaults(execute=cmd_track_response, check=check_track_response)


def _add_moving_load(sub):
    r = _sub(sub, "moving-load", "a constant load moving over a section with absorbing ends: w under the load, "
                                  "CSV t,x,w", EPILOG_MOVING)
    r.add_argument("--model", choices=MODELS, default="timoshenko")
    _beam_args(r)
    for flag, text in (("--speed", "load speed [m/s]"), ("--load", "load P [N]"), ("--length", "section length L [m]"),
                       ("--element-size", "element length [m]"), ("--dt", "time step [s]"),
                       ("--t-end", "end time [s]")):
        r.add_argument(flag, type=float, required=True, help=text)
    _floats(r, (("--ramp", 0.0, "raised-cosine ramp of the load from t = 0 [s]"),))
    r.add_argument("--x0", type=float, default=None,
                   help="start position [m] on the section -L/2 <= x <= L/2 (default -speed t_end / 2)")
    _out_args(r, help="CSV file (default: stdout)")
    r.set_defaults(execute=cmd_moving_load, check=check_moving_load)


def _case_args(r, required=True, help="the case (TOML; docs/vehicle-track.md)"):
    """--config and --set: a vehicle-track case (docs/vehicle-track.md)."""
    r.add_argument("--config", required=required, help=help)
    r.add_argument("--set", action="append", type=_override, metavar="TABLE.KEY=VALUE",
                   help="override one value of the configuration (repeatable)")


def _add_vehicle_track(sub):
    r = _sub(sub, "vehicle-track", "a vehicle (bogie or wheel) over a track section with absorbing ends and an "
                                    "irregularity: CSV, summary and figures", EPILOG_VEHICLE)
    _case_args(r)
    _out_args(r, required=True, help="output folder")
    r.add_argument("--no-plots", action="store_true", help="CSV and JSON only")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.set_defaults(execute=cmd_vehicle_track, check=check_vehicle_track)


def _add_cosim(sub):
    r = _sub(sub, "cosim", "the vehicle-track case as four FMUs (vehicle, track, two ends) in fmpy (SSP) and "
                            "libcosim (OSP), against the monolithic solver", EPILOG_COSIM)
    _case_args(r)
    r.add_argument("--masters", default="fmpy,libcosim", help="comma-separated: fmpy, libcosim, python "
                   "(the components in process, no FMUs), c-host (the project's C master, --native), ecco "
                   "(libcosim's variable-step ECCO on the vehicle and the track with its ends inside, the "
                   "contacts as power bonds; pythonfmu FMUs); default %(default)s")
    r.add_argument("--native", action="store_true",
                   help="native C FMUs (no Python at run time; the case's parameters baked in) instead of pythonfmu")
    r.add_argument("--ecco-max-step", type=float, default=None, metavar="S",
                   help="the ecco master's largest step [s] (default: 2 h, h the case's step)")
    r.add_argument("--ecco-tolerance", type=float, default=None, metavar="TOL",
                   help="the ecco master's relative and absolute tolerance on the bonds' energy residual "
                        "(default 1e-4)")
    r.add_argument("--coupling", default="implicit", choices=("implicit", "explicit", "explicit-contact",
                                                              "explicit-ends"),
                   help="implicit: lag-compensated predictors (default); explicit: plain port variables")
    _out_args(r, required=True, help="output folder (FMUs, vehicle_track.ssp, osp/, cosim.csv, cosim.png)")
    r.set_defaults(execute=cmd_cosim, check=check_cosim)


def _add_sweep(sub):
    r = _sub(sub, "sweep", "run a study of many cases (TOML) on Dask: results.csv and summary.png", EPILOG_SWEEP)
    r.add_argument("--config", required=True, help="the study (TOML; docs/sweep.md)")
    r.add_argument("--scheduler", default=None, help="address of a running dask scheduler (default: a local cluster)")
    r.add_argument("--workers", type=int, default=None,
                   help="workers of the local cluster (default 1): threads of this process for a vehicle-track study on "
                        "the compiled step loop, else processes")
    r.add_argument("--processes", action="store_true",
                   help="the local cluster's workers as processes in every case (each imports the libraries itself)")
    _out_args(r, required=True, help="output folder")
    r.add_argument("--no-plots", action="store_true", help="CSV only")
    r.set_defaults(execute=cmd_sweep, check=check_sweep)


def _add_fit(sub):
    f = _sub(sub, "fit", "rational fit of K - K_inf (default vector fitting; --method paper for the paper's) "
                         "and its continued-fraction splitting", EPILOG_FIT)
    _model_dof(f)
    _beam_args(f)
    _data_args(f)
    _fit_args(f)
    f.add_argument("--spring", type=float, default=0.0,
                   help="support spring the fit is weighted for [N/m] (or [N m/rad]; default 0)")
    f.add_argument("--h", type=float, default=None,
                   help="time step the fit is made for [s] (its grid ends at pi/h; as a boundary with this step, "
                        "or an FMU with parameter h, makes it)")
    f.add_argument("--json", action="store_true", help="print JSON (keys P, Q, S0, S1, poles, fit_error)")
    f.set_defaults(execute=cmd_fit, check=check_fit)


def _add_response(sub):
    r = _sub(sub, "response", "port response to a rectangular pulse, CSV t,w", EPILOG_RESPONSE)
    _model_dof(r)
    _beam_args(r)
    _data_args(r)
    _fit_args(r)
    r.add_argument("--spring", type=float, default=0.0,
                   help="support spring at the port [N/m] (rotational [N m/rad] for --dof moment)")
    r.add_argument("--impulse", type=float, default=1.0, help="pulse impulse [N s] or [N m s] (default 1)")
    r.add_argument("--duration", type=float, default=1e-6, help="pulse length [s] (default 1e-6)")
    r.add_argument("--dt", type=float, default=1e-7, help="time step [s] (default 1e-7)")
    r.add_argument("--t-end", type=float, default=4.5e-3, help="end time [s] (default 4.5e-3)")
    r.add_argument("--exact", action="store_true", help="the exact yardstick instead of time stepping")
    r.add_argument("--scheme", choices=("bdf2", "gl"), default="bdf2",
                   help="Euler-Bernoulli: fractional quadrature, BDF2 (order 2) or Gruenwald-Letnikov (order 1)")
    r.add_argument("--history", choices=("full", "fast"), default="fast",
                   help="Euler-Bernoulli: exact full history or sum-of-exponentials fast history (default)")
    r.add_argument("--history-tol", type=float, default=1e-8,
                   help="Euler-Bernoulli: relative tolerance of the fast history, (0, 1e-2] (default %(default)g)")
    r.add_argument("--realization", choices=REALIZATIONS, default="state-space",
                   help="realisation of the rational part (default %(default)s)")
    _out_args(r, help="CSV file (default: stdout)")
    r.set_defaults(execute=cmd_response, check=check_response)


def _add_build_fmu(sub):
    bf = _sub(sub, "build-fmu", "build the FMU (FMI 2.0 co-simulation, pythonfmu or --native C)",
              "examples:\n  infinite-beam build-fmu\n  infinite-beam build-fmu --causality "
              "impedance --out /tmp/InfiniteBeamImpedance.fmu\n"
              "  infinite-beam build-fmu --native --b 0 --k 5e8 --pulse-impulse 1 "
              "--pulse-duration 1e-6 --out Fig5.fmu\n  infinite-beam build-fmu --end --causality impedance\n"
              "  infinite-beam build-fmu --native --component track --config examples/vehicle_track.toml")
    bf.add_argument("--causality", choices=CAUSALITIES, default="admittance")
    bf.add_argument("--native", action="store_true",
                    help="native C FMU: fitted and discretised now, parameters fixed, no Python at run time")
    bf.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                    help="FMI version of a --native FMU: 2 (2.0, default) or 3 (3.0 co-simulation; the same model)")
    bf.add_argument("--component", choices=("wheel", "vehicle", "track"), default=None,
                    help="a co-simulation component instead of the rail: the wheel on a contact spring "
                         "(docs/fmu.md; pythonfmu), the vehicle or the track of the vehicle-track co-simulation "
                         "(docs/cosimulation.md; pythonfmu, or with --native native C for the case of --config)")
    _case_args(bf, required=False, help="--native --component vehicle|track: the vehicle-track case whose "
                                        "component it is (TOML; docs/vehicle-track.md; default: the FMU's defaults)")
    bf.add_argument("--end", action="store_true",
                    help="the end of a semi-infinite beam (2 x 2 port; impedance with super-element outputs; "
                         "docs/end.md) instead of the point port")
    _out_args(bf, help="FMU file or existing folder (default fmu/dist/<model identifier>.fmu)")
    _data_args(bf, both=True)
    g = bf.add_argument_group("parameters of a --native build (defaults: the FMU defaults, 60E1 rail "
                              "on its bed)")
    g.add_argument("--model", choices=MODELS, default=None)
    for name in _FMU_FLAGS + _END_FLAGS:  # units and meanings from the FMU's own parameter tables
        _, default, unit, desc, _ = PARAMETERS[name] if name in PARAMETERS else END_PARAMETERS[name]
        extra = " (not an abbreviation of --help)" if name == "h" else " (--end)" if name in _END_FLAGS else ""
        g.add_argument("--" + name.replace("_", "-"), type=float, default=None,
                       help=f"{desc}{extra} [{unit}] (default {default:g})")
    g.add_argument("--side", choices=("right", "left"), default=None,
                   help="--end: where the semi-infinite beam lies, right (x >= 0, default) or left (x <= 0)")
    g.add_argument("--support", choices=("continuous", "discrete"), default=None,
                   help="--end: the track beyond the end, the continuous bed --b, --c (default) or discrete supports "
                        "(the periodic end: --spacing, --k-p, --c-p, --m-s, --k-b, --c-b, --cut-offset; Timoshenko)")
    g.add_argument("--order", type=_order, default=None, help="rational degree M or auto (default auto)")
    g.add_argument("--scheme", choices=("bdf2", "gl"), default=None,
                   help="Euler-Bernoulli convolution quadrature (default bdf2)")
    bf.set_defaults(execute=cmd_build_fmu, check=check_build_fmu)


def _add_tools(sub):
    vf = _sub(sub, "validate-fmu", "fmpy validation + Figs. 5/6 through the FMU; exit status = number of problems "
                                    "(2 also for a file that is not a readable FMU)",
              "example:\n  infinite-beam validate-fmu fmu/dist/InfiniteBeam.fmu")
    vf.add_argument("path", help="the FMU")
    vf.set_defaults(execute=cmd_validate_fmu, check=check_validate_fmu)
    dm = _sub(sub, "demo", "build both FMUs, validate them, plot FMU output against the yardstick")
    _out_args(dm, default=None, help="folder for the FMUs, the C host and the plot (default: demo_out, or demo_out-2, -3, ... if that holds files)")
    dm.set_defaults(execute=cmd_demo, check=check_demo)
    q = _sub(sub, "paper", "reproduce Table 1 and Figs. 3-6 of the paper, with errors")
    _out_args(q, default="paper_out", help="output folder (default %(default)s)")
    q.add_argument("--no-plots", action="store_true", help="CSV files only")
    q.set_defaults(execute=cmd_paper, check=check_paper)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="infinite-beam", allow_abbrev=False,
        description="Infinite Timoshenko / Euler-Bernoulli beams on a Winkler bed as absorbing "
                    "time-domain boundaries (Ruge & Birk 2007). SI units, omega in rad/s.")
    sub = p.add_subparsers(dest="command", required=True)
    for add in (_add_stiffness, _add_end_stiffness, _add_fit, _add_response, _add_end_response, _add_track_response,
                _add_moving_load, _add_vehicle_track, _add_cosim, _add_sweep, _add_build_fmu, _add_tools):
        add(sub)
    return p


#: a negative number as a flag's value (argparse alone takes "-5e8" for an option)
_NEGATIVE = re.compile(r"^-((\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE)


def _join_negative_values(argv):
    """["--spring", "-5e8"] -> ["--spring=-5e8"], so that a negative value reaches its check."""
    out = []
    for tok in argv:
        if out and _NEGATIVE.match(tok) and out[-1].startswith("--") and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={tok}"
        else:
            out.append(tok)
    return out


class _Notes(logging.Handler):
    """The library's INFO messages (a fit that is not cached yet) as "note:" lines on the current stderr."""

    def emit(self, record):
        print(f"note: {record.getMessage()}", file=sys.stderr)


def _show_notes() -> None:
    log = logging.getLogger("infinite_beam")
    if not any(isinstance(h, _Notes) for h in log.handlers):
        log.addHandler(_Notes())
    log.setLevel(logging.INFO)


def main(argv=None) -> int:
    _show_notes()
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    try:
        chk.check_flag("--max-memory", args.max_memory, "GiB", low=0.0, low_open=True)  # every command's
        if getattr(args, "check", None) is not None:
            args.check(args)  # every input, before any work
        return int(args.execute(args) or 0)
    except InfiniteBeamError as exc:
        print(f"infinite-beam {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # (Ctrl-C: the shell's status for SIGINT, no traceback)
        print(f"infinite-beam {args.command}: interrupted", file=sys.stderr)
        return 130


#: the command's collector thresholds (``console``): young objects collected after 200 000 allocations, not 700
GC_THRESHOLDS = (200_000, 30, 30)


def console() -> None:
    """The ``infinite-beam`` command (and ``python -m infinite_beam.cli``): ``main``, then the process
    exits with its status. The command's process collects reference cycles less often than Python's
    default (``GC_THRESHOLDS``, as mypy's command does): the libraries' imports leave ~190 000 objects
    that each full collection walked again, 0.3-0.4 s of the vehicle-track example and of its study
    (four full collections, measured; docs/sweep.md), one young collection of 0.1 s now. What the run
    made stays frozen for the collector at the exit (``gc.freeze``): the interpreter's exit otherwise
    collects it all again, object by object, in reference cycles that hold nothing left to write
    (every file the commands write is closed when they return); measured 0.4-0.7 s of a run's
    2.5-3.9 s (the vehicle-track example and its study, docs/sweep.md)."""
    gc.set_threshold(*GC_THRESHOLDS)
    status = main()
    sys.stdout.flush()
    gc.freeze()
    sys.exit(status)


if __name__ == "__main__":  # pragma: no cover
    console()
