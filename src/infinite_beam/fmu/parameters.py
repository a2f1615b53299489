"""The FMU parameters and variables, and how parameters become boundaries.

One table (``PARAMETERS``: type, default, SI unit, description, allowed range)
serves both FMU kinds, the model descriptions, the CLI's ``build-fmu`` flags
and the checks; ``build_boundaries`` is the one place where parameters become
library objects (the pythonfmu FMU steps them, the native FMU exports them).
"""
from __future__ import annotations

import math

import numpy as np

from ..beam import Beam, uic60
from ..checks import check_real
from ..exceptions import ParameterError
from ..fit_options import FIT_DEFAULTS, PERIODIC_EB_END_FIT_DEFAULTS, PERIODIC_END_FIT_DEFAULTS, PERIODIC_MAX_ORDER
from ..track.supports import DiscreteSupports
from .component import Parameter

__all__ = ["PARAMETERS", "VARIABLES", "END_PARAMETERS", "END_VARIABLES", "END_ARRAYS", "DEFAULT_STEP", "STEP_RTOL", "STEP_ULPS",
           "TIME_TOL", "internal_steps",
           "beam_from", "fit_options", "validated", "build_boundaries", "build_end_boundary"]

_D = uic60()
#: the DefaultExperiment step of both FMU kinds, and the default internal step h [s]
DEFAULT_STEP = 1e-7
#: a communication step dt is accepted as n * h when |dt - n h| <= STEP_RTOL * dt + STEP_ULPS ulp(|t| + dt):
#: the relative part for a step the master computed as a ratio, the ulps for one it computed as the
#: difference of two times near t (fmpy: t_{k+1} - t_k, which at t = 3600 s is off by ~1e-12 s)
STEP_RTOL = 1e-6
STEP_ULPS = 8
#: the current communication point must be within this fraction of h of the port's own time
TIME_TOL = 0.25


def internal_steps(t: float, dt: float, h: float) -> int | None:
    """The n with dt = n h within the tolerance of STEP_RTOL and STEP_ULPS at the time t, or None."""
    n = int(round(dt / h))
    slack = STEP_RTOL * dt + STEP_ULPS * math.ulp(abs(t) + dt)
    return n if n >= 1 and abs(dt - n * h) <= slack else None

#: name -> (type, default, unit, description, check kwargs for check_real or allowed ints)
PARAMETERS = {
    "model": Parameter("Integer", 1, "-", "beam model: 1 Timoshenko, 2 Euler-Bernoulli", (1, 2)),
    "E": Parameter("Real", _D.E, "Pa", "Young's modulus", dict(low=0.0, low_open=True)),
    "nu": Parameter("Real", _D.nu, "-", "Poisson's ratio", dict(low=-1.0, high=0.5, low_open=True, high_open=True)),
    "I": Parameter("Real", _D.I, "m^4", "second moment of area", dict(low=0.0, low_open=True)),
    "A": Parameter("Real", _D.A, "m^2", "cross-section area", dict(low=0.0, low_open=True)),
    "rhoA": Parameter("Real", _D.rhoA, "kg/m", "mass per unit length", dict(low=0.0, low_open=True)),
    "kappa": Parameter("Real", _D.kappa, "-", "shear coefficient", dict(low=0.0, low_open=True)),
    "b": Parameter("Real", _D.b, "N/m^2", "Winkler bed stiffness", dict(low=0.0)),
    "k": Parameter("Real", 0.0, "N/m", "support spring at the port (vertical)", dict(low=0.0)),
    "k_phi": Parameter("Real", 0.0, "N m/rad", "rotational support spring at the port", dict(low=0.0)),
    "order": Parameter("Integer", 0, "-", "rational degree M of the fit; 0 = auto (smallest M meeting fit_tol)",
              tuple(range(0, FIT_DEFAULTS.max_order + 1))),
    "h": Parameter("Real", DEFAULT_STEP, "s", "internal time step (communication steps are multiples of it)",
          dict(low=0.0, low_open=True)),
    "history": Parameter("Integer", 1, "-", "Euler-Bernoulli fractional history: 0 full (exact), 1 fast", (0, 1)),
    "history_tol": Parameter("Real", 1e-8, "-", "relative tolerance of the fast history",
                    dict(low=0.0, high=1e-2, low_open=True)),
    "scheme": Parameter("Integer", 1, "-", "Euler-Bernoulli quadrature: 1 BDF2 (order 2), 2 Gruenwald-Letnikov (order 1)",
               (1, 2)),
    "fit_method": Parameter("Integer", 1, "-", "fit: 1 vector fitting, 2 Sanathanan-Koerner, 3 the paper's Levy fit",
                   (1, 2, 3)),
    "fit_tol": Parameter("Real", FIT_DEFAULTS.tol, "-", "fit tolerance for order = 0 (impulse- and step-response errors)",
                dict(low=0.0, high=1.0, low_open=True, high_open=True)),
    "fit_horizon": Parameter("Real", FIT_DEFAULTS.horizon, "s", "time horizon of the fit weighting", dict(low=0.0, low_open=True)),
    "pulse_impulse": Parameter("Real", 0.0, "N s", "built-in force pulse added to F: impulse (0 = off)", dict()),
    "pulse_duration": Parameter("Real", 1e-6, "s", "built-in force pulse: duration", dict(low=0.0, low_open=True)),
}

_IN_ADM = {"F": ("N", "vertical force on the beam at the port"),
           "M": ("N m", "moment on the beam at the port")}
_OUT_ADM = {"w": ("m", "vertical displacement at the port"),
            "v": ("m/s", "vertical velocity at the port"),
            "phi": ("rad", "rotation at the port"),
            "phi_dot": ("rad/s", "rotation rate at the port")}
_IN_IMP = _OUT_ADM
_OUT_IMP = {"F": ("N", "vertical force the beam (and support spring) exerts on the port, F = (k + K) w"),
            "M": ("N m", "moment the beam (and rotational spring) exerts on the port")}
_ENERGY = {"energy": ("J", "net work done on the beam through the port since the start, "
                           "integral of F v + M phi_dot dt")}

#: causality -> (inputs, outputs), each name -> (unit, description)
VARIABLES = {
    "admittance": (_IN_ADM, {**_OUT_ADM, **_ENERGY}),
    "impedance": (_IN_IMP, {**_OUT_IMP, **_ENERGY}),
}

_SUP = DiscreteSupports()
#: the end FMU (the semi-infinite beam end, docs/end.md): the beam and fit parameters of the point
#: FMU where they mean the same, the side, end springs, the track beyond (a continuous bed or discrete
#: supports: the periodic end, track.periodic) and the built-in end pulses
END_PARAMETERS = {
    **{n: PARAMETERS[n] for n in ("model", "E", "nu", "I", "A", "rhoA", "kappa")},
    "b": Parameter("Real", _D.b, "N/m^2", "Winkler bed stiffness (support = 1)", dict(low=0.0)),
    "c": Parameter("Real", 0.0, "N s/m^2", "bed damping, a Kelvin bed b + c s (support = 1)", dict(low=0.0)),
    "support": Parameter("Integer", 1, "-", "the track beyond the end: 1 the continuous bed b, c; 2 discrete supports "
                         "(rail pad, sleeper, ballast at the spacing; the periodic end, either model; b, c unused)",
                         (1, 2)),
    "spacing": Parameter("Real", _SUP.spacing, "m", "support = 2: support spacing", dict(low=0.0, low_open=True)),
    "k_p": Parameter("Real", _SUP.k_p, "N/m", "support = 2: rail pad stiffness", dict(low=0.0, low_open=True)),
    "c_p": Parameter("Real", _SUP.c_p, "N s/m", "support = 2: rail pad damping", dict(low=0.0)),
    "m_s": Parameter("Real", _SUP.m_s, "kg", "support = 2: sleeper mass (one rail's share)", dict(low=0.0)),
    "k_b": Parameter("Real", _SUP.k_b, "N/m", "support = 2: ballast stiffness", dict(low=0.0, low_open=True)),
    "c_b": Parameter("Real", _SUP.c_b, "N s/m", "support = 2: ballast damping", dict(low=0.0)),
    "cut_offset": Parameter("Real", 0.0, "m", "support = 2: distance from the end to the first support beyond it, "
                            "strictly between 0 and the spacing; 0 = mid-span (half the spacing)", dict(low=0.0)),
    "side": Parameter("Integer", 1, "-", "where the semi-infinite beam lies: 1 right (x >= 0), 2 left (x <= 0)", (1, 2)),
    "k": Parameter("Real", 0.0, "N/m", "end spring on w", dict(low=0.0)),
    "k_phi": Parameter("Real", 0.0, "N m/rad", "end spring on phi", dict(low=0.0)),
    "order": Parameter("Integer", 0, "-", f"rational degree M of the fit; 0 = the default (the uniform end: "
                       f"auto, M <= {FIT_DEFAULTS.max_order}; the periodic end: M = "
                       f"{PERIODIC_END_FIT_DEFAULTS.order} for the Timoshenko rail, "
                       f"{PERIODIC_EB_END_FIT_DEFAULTS.order} for the Euler-Bernoulli rail; at most {PERIODIC_MAX_ORDER})",
                       tuple(range(0, PERIODIC_MAX_ORDER + 1))),
    **{n: PARAMETERS[n] for n in ("h", "history")},
    "fit_tol": Parameter("Real", FIT_DEFAULTS.tol, "-", "fit tolerance for order = 0 (impulse- and step-response errors; the "
                         "uniform end)", dict(low=0.0, high=1.0, low_open=True, high_open=True)),
    "fit_horizon": PARAMETERS["fit_horizon"],
    "pulse_impulse": Parameter("Real", 0.0, "N s", "built-in end force pulse added to F: impulse (0 = off)", dict()),
    "pulse_moment_impulse": Parameter("Real", 0.0, "N m s", "built-in end moment pulse added to M: impulse (0 = off)",
                             dict()),
    "pulse_duration": PARAMETERS["pulse_duration"],
}

_IN_END = {"F": ("N", "force on the end of the semi-infinite beam"),
           "M": ("N m", "moment on the end of the semi-infinite beam")}
_OUT_END = {"w": ("m", "displacement of the end"), "v": ("m/s", "velocity of the end"),
            "phi": ("rad", "rotation of the end"), "phi_dot": ("rad/s", "rotation rate of the end")}
_SUPER = {"K11": ("N/m", "super-element: dF/dw of the next step"),
          "K12": ("N/rad", "super-element: dF/dphi of the next step"),
          "K21": ("N", "super-element: dM/dw of the next step"),
          "K22": ("N m/rad", "super-element: dM/dphi of the next step"),
          "F_hist": ("N", "super-element: history force of the next step, F = K11 w + K12 phi + F_hist"),
          "M_hist": ("N m", "super-element: history moment of the next step, M = K21 w + K22 phi + M_hist"),
          "KL11": ("N/m", "lagged super-element: dF_hist/dw of the step after the next, for a Jacobi master"),
          "KL12": ("N/rad", "lagged super-element: dF_hist/dphi of the step after the next"),
          "KL21": ("N", "lagged super-element: dM_hist/dw of the step after the next"),
          "KL22": ("N m/rad", "lagged super-element: dM_hist/dphi of the step after the next"),
          "F_lag": ("N", "lagged super-element: F of the step after the next = K11 w + K12 phi + KL11 w_next + "
                         "KL12 phi_next + F_lag (w_next, phi_next: the values set as the next input)"),
          "M_lag": ("N m", "lagged super-element: the same for M")}
_OUT_END_IMP = {"F": ("N", "force the end exerts, [F, M] = (S + K_s) [w, phi]"),
                "M": ("N m", "moment the end exerts")}
_ENERGY_END = {"energy": ("J", "net work done on the end since the start, integral of F v + M phi_dot dt")}
END_VARIABLES = {
    "admittance": (_IN_END, {**_OUT_END, **_ENERGY_END}),
    "impedance": (_OUT_END, {**_OUT_END_IMP, **_ENERGY_END, **_SUPER}),
}
#: the end FMUs' 2 x 2 port quantities as FMI 3.0 arrays, beside the scalars (views of them: setting an
#: array input sets its scalars): causality -> name -> (its elements, row-major, dimensions, description)
_Q = (("w", "phi"), (2,), "[w, phi] of the end")
_QD = (("v", "phi_dot"), (2,), "[v, phi_dot] of the end")
_FM = (("F", "M"), (2,))
END_ARRAYS = {
    "admittance": {"FM": (*_FM, "[F, M] on the end"), "q": _Q, "q_dot": _QD},
    "impedance": {"q": _Q, "q_dot": _QD, "FM": (*_FM, "[F, M] the end exerts"),
                  "K": (("K11", "K12", "K21", "K22"), (2, 2), "super-element: the step stiffness K_eff"),
                  "f_hist": (("F_hist", "M_hist"), (2,), "super-element: the history force [F_hist, M_hist]"),
                  "KL": (("KL11", "KL12", "KL21", "KL22"), (2, 2), "lagged super-element: K_L"),
                  "f_lag": (("F_lag", "M_lag"), (2,), "lagged super-element: [F_lag, M_lag]")},
}

_METHODS = {1: "vf", 2: "sk", 3: "paper"}
_SCHEMES = {1: "bdf2", 2: "gl"}


def beam_from(p: dict) -> Beam:
    """The beam of validated parameters ``p``."""
    return Beam(E=p["E"], nu=p["nu"], I=p["I"], A=p["A"], rhoA=p["rhoA"], kappa=p["kappa"], b=p["b"],
                c=p.get("c", 0.0))


def fit_options(p: dict, dof: str) -> dict:
    """The ``fit_stiffness`` options (beam aside) of one DOF for validated
    parameters ``p`` (vector fitting or Sanathanan-Koerner)."""
    return dict(model="timoshenko" if p["model"] == 1 else "euler-bernoulli", dof=dof,
                method=_METHODS[p["fit_method"]], order="auto" if p["order"] == 0 else p["order"],
                tol=p["fit_tol"], spring=p["k"] if dof == "force" else p["k_phi"], horizon=p["fit_horizon"],
                h=p["h"])


def _check_int(name, value, unit, allowed, desc):
    """An integer parameter in ``allowed``, else ParameterError naming it."""
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) and int(value) in allowed
    if not ok:
        rng = f"[{min(allowed)}, {max(allowed)}]" if len(allowed) > 3 else "{" + ", ".join(map(str, allowed)) + "}"
        raise ParameterError(f"parameter {name} ({desc}) [{unit}] must be an integer in {rng}; received {value!r}")
    return int(value)

def validated(params: dict, table: dict = PARAMETERS) -> dict:
    """The parameters of ``table``, checked; raises ParameterError naming the first bad one."""
    out = {}
    for name, (typ, _, unit, desc, rng) in table.items():
        v = params[name]
        if typ == "Integer":
            out[name] = _check_int(name, v, unit, rng, desc)
        else:
            out[name] = check_real(f"parameter {name} ({desc})", v, unit, **rng)
    return out


def build_boundaries(p: dict, causality: str, force=None) -> dict:
    """The two port boundaries ("force", "moment") of validated parameters
    ``p``: the one place where FMU parameters become library objects (the
    pythonfmu FMU steps them, the native FMU exports their matrices). ``force``: a
    ``point_stiffness.PointStiffness`` for the force port instead of the beam's (Timoshenko,
    fitted with the FMU's fit parameters; the moment port stays the beam's)."""
    from ..ports import EulerBernoulliBoundary, TimoshenkoBoundary
    from ..rational import fit_stiffness
    from ..rational.cache import cached_fit

    beam = beam_from(p)
    model = "timoshenko" if p["model"] == 1 else "euler-bernoulli"
    out = {}
    if force is not None and model != "timoshenko":
        raise ParameterError("parameter model [-]: a stiffness of your own has the Timoshenko port (model = 1); "
                             f"received {p['model']}")
    for dof, spring in (("force", p["k"]), ("moment", p["k_phi"])):
        if dof == "force" and force is not None:
            fit = fit_stiffness(force, **{k: v for k, v in fit_options(p, dof).items() if k not in ("model", "dof")})
        elif model == "euler-bernoulli" and beam.b == 0:
            fit = None
        else:  # the paper's fit is fast and never cached
            opts = fit_options(p, dof)
            fit = (fit_stiffness if opts["method"] == "paper" else cached_fit)(beam, **opts)
        if model == "timoshenko":
            out[dof] = TimoshenkoBoundary(fit, h=p["h"], causality=causality, spring=spring)
        else:
            out[dof] = EulerBernoulliBoundary(beam, h=p["h"], dof=dof, causality=causality, spring=spring,
                                              scheme=_SCHEMES[p["scheme"]],
                                              history="fast" if p["history"] == 1 else "full",
                                              history_tol=p["history_tol"], fit=fit)
    return out


def end_fit_options(p: dict) -> dict:
    """The ``fit_end_stiffness`` options (beam aside) of validated end parameters ``p``."""
    return dict(model="timoshenko" if p["model"] == 1 else "euler-bernoulli",
                side="right" if p["side"] == 1 else "left", order="auto" if p["order"] == 0 else p["order"],
                tol=p["fit_tol"], springs=(p["k"], p["k_phi"]), horizon=p["fit_horizon"], h=p["h"])


def end_supports(p: dict):
    """(DiscreteSupports, cut offset [m] or None for mid-span) of validated end parameters with
    support = 2; ParameterError naming what the periodic end cannot take."""
    sup = DiscreteSupports(spacing=p["spacing"], k_p=p["k_p"], c_p=p["c_p"], m_s=p["m_s"], k_b=p["k_b"], c_b=p["c_b"])
    cut = p["cut_offset"]
    if cut != 0.0 and not cut < sup.spacing:
        raise ParameterError(f"parameter cut_offset (distance from the end to the first support beyond it) [m] must "
                             f"lie strictly between 0 and the spacing {sup.spacing:g} m (0 = mid-span); received {cut!r}")
    return sup, (None if cut == 0.0 else cut)


def build_end_boundary(p: dict, causality: str, table=None) -> dict:
    """The end boundary ("end") of validated end parameters ``p``: the fit for
    the end springs and h (``fit_end_stiffness``; with support = 2 the periodic
    end, ``track.periodic.fit_periodic_end``, right side, mirrored for the left;
    with ``table``, the end-stiffness table of that path, ``end_table.fit_end_table``,
    its asymptote the rail's), then ``EndBoundary``."""
    from ..ports.end import EndBoundary
    from ..rational.cache import cached_fit

    history = "fast" if p["history"] == 1 else "full"
    if table is not None:
        from ..end_table import fit_end_table

        if p["model"] != 1 or p["support"] != 1:
            raise ParameterError("an end table is the Timoshenko rail's end (model = 1, support = 1: the table is the "
                                 f"support); received model = {p['model']}, support = {p['support']}")
        fit = fit_end_table(table, beam_from(p), **{k: v for k, v in end_fit_options(p).items() if k != "model"})
        return {"end": EndBoundary(fit, h=p["h"], causality=causality, history=history)}
    if p["support"] == 2:
        from ..track.section import periodic_end_fit_kwargs

        sup, cut = end_supports(p)
        # only the options that differ from the periodic defaults: one cache entry with a section's same end
        opts = {} if p["order"] == 0 else {"order": p["order"]}
        if p["fit_horizon"] != PERIODIC_END_FIT_DEFAULTS.horizon:
            opts["horizon"] = p["fit_horizon"]
        fit = cached_fit(beam_from(p).with_(b=0.0, c=0.0), kind="periodic-end",
                         **periodic_end_fit_kwargs(sup, p["h"], cut, "timoshenko" if p["model"] == 1 else
                                                   "euler-bernoulli"), **opts)
        if p["side"] == 2:
            fit = fit.mirrored()
        springs = (p["k"], p["k_phi"])
        return {"end": EndBoundary(fit, h=p["h"], causality=causality, springs=springs, history=history)}
    fit = cached_fit(beam_from(p), kind="end", **end_fit_options(p))
    return {"end": EndBoundary(fit, h=p["h"], causality=causality, history=history)}
