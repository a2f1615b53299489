"""A vehicle-track case from a TOML configuration (docs/vehicle-track.md):
``infinite-beam vehicle-track --config FILE.toml --out DIR`` and the
vehicle-track studies of ``infinite-beam sweep``.

Tables (every key optional; SI units):

* ``[rail]``: overrides of the 60E1 rail (E, nu, I, A, rhoA, kappa) and
  ``model`` ("timoshenko" or "euler-bernoulli");
* ``[support]``: ``kind = "discrete"`` (spacing, k_p, c_p, m_s, k_b, c_b of
  ``DiscreteSupports``) or ``"continuous"`` (b, c);
* ``[vehicle]``: ``kind = "bogie"`` (the ``Bogie`` fields) or ``"wheel"`` (m, W,
  k_H), and ``speed`` [m/s];
* ``[irregularity]``: ``kind = "none"``, ``"dipped-joint"`` (angle = 2 alpha
  [rad], ramp_length [m]), ``"cosine-dip"`` (depth, length [m]), ``"wheel-flat"``
  (length, depth, radius [m]; on the leading wheel) or ``"roughness"`` (seed,
  A_v, Omega_c, shortest, longest wavelength [m]); a joint, dip or flat lies at
  ``at`` [m] ahead of the leading wheel's start, default: the first mid-span
  the leading wheel reaches after ramp + settle;
* ``[section]``: element_size [m], margin [m] (beyond the wheels' path), end_track
  ("equivalent-bed" or "periodic": what a discretely supported section's absorbing ends continue);
* ``[run]``: dt [s], ramp [s], settle [s] (after the ramp, before the
  irregularity), after [s] (run on after the last wheel passed it), t_end [s]
  (for roughness and smooth rails), snapshots (number of deflection snapshots),
  engine ("auto", "compiled" or "numpy": the step loop of ``simulate``), output_every (keep every
  m-th step in the results and the metrics; long runs).
"""
from __future__ import annotations

import copy
import json
import tomllib
from pathlib import Path

import numpy as np

from ..beam import uic60
from ..checks import check_choice, check_model, check_real
from ..exceptions import ParameterError
from .impact import equivalent_track, impact_forces, jenkins_p2
from ..track.supports import DiscreteSupports
from ..track.section import END_TRACKS, TrackSection, periodic_end_fit_args
from .vehicles import Bogie, Wheel
from .solver import ENGINES, simulate
from .irregularities import dipped_joint, dipped_joint_angle, fra_psd, random_roughness, wheel_flat

__all__ = ["SHIPPED_END_FITS", "shipped_end_fits", "DEFAULTS", "load_config", "with_overrides", "case_geometry", "build_case", "run_case", "case_metrics", "write_case",
           "end_fit_key", "METRICS", "UNITS", "case_geometry"]

DEFAULTS = {
    "rail": {"model": "timoshenko"},
    "support": {"kind": "discrete"},
    "vehicle": {"kind": "bogie", "speed": 40.0},
    "irregularity": {"kind": "dipped-joint", "angle": 0.01, "ramp_length": 1.0},
    "section": {"element_size": 0.05, "margin": 6.0, "end_track": "equivalent-bed"},
    "run": {"dt": 5e-5, "ramp": 0.2, "settle": 0.1, "after": 0.03, "t_end": 0.5, "snapshots": 4, "engine": "auto",
            "output_every": 1},
}
_KEYS = {
    "rail": {"model", "E", "nu", "I", "A", "rhoA", "kappa"},
    "support": {"kind", "spacing", "k_p", "c_p", "m_s", "k_b", "c_b", "b", "c"},
    "vehicle": {"kind", "speed", "m_w", "M_b", "J_b", "half_wheelbase", "k_1", "c_1", "W_c", "k_H", "m", "W"},
    "irregularity": {"kind", "angle", "ramp_length", "depth", "length", "radius", "seed", "A_v", "Omega_c",
                     "shortest", "longest", "at"},
    "section": {"element_size", "margin", "end_track"},
    "run": {"dt", "ramp", "settle", "after", "t_end", "snapshots", "engine", "output_every"},
}
#: the unit of every numeric TABLE.KEY of a case (SI)
UNITS = {
    "rail.E": "Pa", "rail.nu": "-", "rail.I": "m^4", "rail.A": "m^2", "rail.rhoA": "kg/m", "rail.kappa": "-",
    "support.spacing": "m", "support.k_p": "N/m", "support.c_p": "N s/m", "support.m_s": "kg", "support.k_b": "N/m",
    "support.c_b": "N s/m", "support.b": "N/m^2", "support.c": "N s/m^2",
    "vehicle.speed": "m/s", "vehicle.m_w": "kg", "vehicle.M_b": "kg", "vehicle.J_b": "kg m^2",
    "vehicle.half_wheelbase": "m", "vehicle.k_1": "N/m", "vehicle.c_1": "N s/m", "vehicle.W_c": "N",
    "vehicle.k_H": "N/m^1.5", "vehicle.m": "kg", "vehicle.W": "N",
    "irregularity.angle": "rad", "irregularity.ramp_length": "m", "irregularity.depth": "m",
    "irregularity.length": "m", "irregularity.radius": "m", "irregularity.seed": "-", "irregularity.A_v": "m^2 rad/m",
    "irregularity.Omega_c": "rad/m", "irregularity.shortest": "m", "irregularity.longest": "m",
    "irregularity.at": "m", "section.element_size": "m", "section.margin": "m", "run.dt": "s", "run.ramp": "s",
    "run.settle": "s", "run.after": "s", "run.t_end": "s", "run.snapshots": "-", "run.output_every": "-",
}
IRREGULARITIES = ("none", "dipped-joint", "cosine-dip", "wheel-flat", "roughness")
#: the result columns of a case
METRICS = ("F_max", "F_min", "F_rms", "P0", "P1", "P2", "P2_jenkins", "contact_lost")


def with_overrides(config: dict, overrides: dict) -> dict:
    """``config`` with dotted keys ("vehicle.speed": 40.0) set, checked like a file."""
    out = copy.deepcopy(config)
    for key, value in overrides.items():
        table, _, name = key.partition(".")
        out.setdefault(table, {})[name] = value
    return check_config(out)


def check_config(config: dict) -> dict:
    """The configuration with its defaults, unknown tables and keys refused by name."""
    out = {t: dict(v) for t, v in DEFAULTS.items()}
    for table, values in config.items():
        if table not in _KEYS:
            raise ParameterError(f"unknown table [{table}]; one of {sorted(_KEYS)}")
        if not isinstance(values, dict):
            raise ParameterError(f"[{table}] must be a table; received {values!r}")
        unknown = set(values) - _KEYS[table]
        if unknown:
            raise ParameterError(f"unknown key(s) {sorted(unknown)} in [{table}]; allowed: {sorted(_KEYS[table])}")
        if "kind" in values and values["kind"] != out[table].get("kind"):
            out[table] = {k: v for k, v in out[table].items() if k in ("kind", "speed")}
        out[table].update(values)
    check_model(out["rail"]["model"])
    check_choice("support kind", out["support"]["kind"], ("discrete", "continuous"))
    check_choice("vehicle kind", out["vehicle"]["kind"], ("bogie", "wheel"))
    check_choice("irregularity kind", out["irregularity"]["kind"], IRREGULARITIES)
    check_choice("[run] engine", out["run"]["engine"], ENGINES)
    check_choice("[section] end_track", out["section"]["end_track"], END_TRACKS)
    return out


def load_config(path) -> dict:
    """The configuration of a TOML file, checked (defaults filled in)."""
    try:
        return check_config(tomllib.loads(Path(path).read_text()))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"cannot read the configuration {path}: {exc}") from None


def _rail_support(cfg):
    rail_args = {k: v for k, v in cfg["rail"].items() if k != "model"}
    sup = {k: v for k, v in cfg["support"].items() if k != "kind"}
    if cfg["support"]["kind"] == "continuous":
        rail = uic60(b=sup.pop("b", 4e7), c=sup.pop("c", 1e5))
        if sup:
            raise ParameterError(f"a continuous support takes b, c; received {sorted(sup)}")
        return (rail.with_(**rail_args) if rail_args else rail), None
    if {"b", "c"} & set(sup):
        raise ParameterError("a discrete support takes spacing, k_p, c_p, m_s, k_b, c_b (not b, c)")
    rail = uic60(b=0.0)
    return (rail.with_(**rail_args) if rail_args else rail), DiscreteSupports(**sup)


def _vehicle(cfg):
    args = {k: v for k, v in cfg["vehicle"].items() if k not in ("kind", "speed")}
    cls = Bogie if cfg["vehicle"]["kind"] == "bogie" else Wheel
    try:
        return cls(**args)
    except TypeError as exc:
        raise ParameterError(f"[vehicle] kind = {cfg['vehicle']['kind']!r}: {exc}") from None


#: the cases whose end fits ship with the package (``rational.cache.shipped_cache_dir``): the defaults
#: (the example examples/vehicle_track.toml) with both rail models and both supports
SHIPPED_END_FITS = tuple({"rail": {"model": m}, "support": {"kind": k}}
                         for m in ("timoshenko", "euler-bernoulli") for k in ("discrete", "continuous")) + \
    ({"section": {"end_track": "periodic"}},)  # and the example's sleepered track with periodic ends


def shipped_end_fits() -> list:
    """(beam, cached_fit options with ``kind``) of the end fits of ``SHIPPED_END_FITS``, as a section
    asks for them."""
    out = []
    for changes in SHIPPED_END_FITS:
        cfg = check_config(changes)
        if cfg["section"]["end_track"] == "periodic":
            rail, supports = _rail_support(cfg)
            out += [(rail, {"kind": "periodic-end", **kw})
                    for kw in periodic_end_fit_args(supports, cfg["run"]["dt"]).values()][:1]  # (mid-span: one)
            continue
        beam, model, dt = end_fit_key(cfg)
        out.append((beam, {"kind": "end", "model": model, "side": "right", "h": dt}))
    return out


def end_fit_key(cfg: dict) -> tuple:
    """(end beam, model, dt): what the case's end fit depends on."""
    rail, supports = _rail_support(cfg)
    if supports is not None:
        b, c = supports.equivalent_bed()
        rail = rail.with_(b=b, c=c)
    return rail, check_model(cfg["rail"]["model"]), check_real("dt", cfg["run"]["dt"], "s", low=0.0, low_open=True)


def case_geometry(cfg: dict) -> dict:
    """Where and how long a checked configuration runs, without building anything: the
    vehicle, start x0 [m], irregularity position [m], t_end [s], section length [m], the
    number of steps and of rail elements. Every value of [vehicle] speed, [section] and
    [run] is checked here (finite, in range, at least one step and two elements)."""
    _, supports = _rail_support(cfg)  # the rail's and the support's own checks
    vehicle = _vehicle(cfg)
    run, irr = cfg["run"], cfg["irregularity"]
    v = check_real("[vehicle] speed", cfg["vehicle"]["speed"], "m/s", low=0.0, low_open=True)
    h = check_real("[run] dt", run["dt"], "s", low=0.0, low_open=True)
    for key in ("ramp", "settle", "after"):
        check_real(f"[run] {key}", run[key], "s", low=0.0)
    n_snap = run["snapshots"]
    if isinstance(n_snap, bool) or not isinstance(n_snap, (int, float)) or not float(n_snap).is_integer() \
            or not 0 <= n_snap <= 1000:
        raise ParameterError(f"[run] snapshots [-] must be an integer in [0, 1000]; received {n_snap!r}")
    n_snap = int(n_snap)
    every = run["output_every"]
    if isinstance(every, bool) or not isinstance(every, (int, float)) or not float(every).is_integer() or every < 1:
        raise ParameterError(f"[run] output_every [-] must be an integer >= 1; received {every!r}")
    dx = check_real("[section] element_size", cfg["section"]["element_size"], "m", low=0.0, low_open=True)
    offsets = np.asarray(vehicle.system().offsets)
    margin = check_real("[section] margin", cfg["section"]["margin"], "m", low=0.0)
    x0 = margin - offsets.min()  # the trailing wheel starts at the margin
    lead0 = x0 + offsets.max()
    kind = irr["kind"]
    x_irr, t_end = None, check_real("[run] t_end", run["t_end"], "s", low=0.0, low_open=True)
    if kind in ("dipped-joint", "cosine-dip", "wheel-flat"):
        x_irr = irr.get("at")
        if x_irr is None:
            x_irr = lead0 + v * (run["ramp"] + run["settle"])
            if supports is not None:  # the next mid-span (supports at offset + j a)
                a = supports.spacing
                x_irr = supports.offset + a * (np.ceil((x_irr - supports.offset - a / 2) / a) + 0.5)
        else:
            x_irr = lead0 + check_real("[irregularity] at", x_irr, "m", low=0.0)
        span = offsets.max() - offsets.min()
        reach = irr.get("ramp_length", irr.get("length", 0.0)) if kind != "wheel-flat" else 0.0
        t_end = (x_irr + reach - lead0 + span) / v + run["after"]
    if t_end < h:
        raise ParameterError(f"[run] dt [s] must be at most the run's length, t_end = {t_end:g} s; received {h!r}")
    length = x0 + offsets.max() + v * t_end + margin + 1e-9
    if dx > length / 2:
        raise ParameterError(f"[section] element_size [m] must be at most half the section ({length:g} m) "
                             f"= {length / 2:g}; received {dx!r}")
    return {"vehicle": vehicle, "speed": v, "h": h, "x0": x0, "lead0": lead0, "offsets": offsets, "x_irr": x_irr,
            "t_end": t_end, "length": length, "n_steps": int(round(t_end / h)),
            "n_elements": max(int(round(length / dx)), 2), "n_snapshots": n_snap}


def build_case(cfg: dict, end_fit=None) -> dict:
    """Section, vehicle and the arguments of ``simulate`` for a checked configuration."""
    g = case_geometry(cfg)
    rail, supports = _rail_support(cfg)
    vehicle, t_end, x_irr = g["vehicle"], g["t_end"], g["x_irr"]
    section = TrackSection(rail, length=g["length"], element_size=cfg["section"]["element_size"], h=g["h"],
                           model=cfg["rail"]["model"], supports=supports, end_fit=end_fit,
                           end_track=cfg["section"]["end_track"])
    r = _irregularity(cfg["irregularity"], x_irr, vehicle, g["offsets"])
    n_snap = g["n_snapshots"]
    return {"section": section, "vehicle": vehicle, "rail": rail, "supports": supports, "speed": g["speed"],
            "x0": g["x0"], "t_end": t_end, "ramp": cfg["run"]["ramp"], "irregularity": r, "x_irregularity": x_irr,
            "t_irregularity": None if x_irr is None else (x_irr - g["lead0"]) / g["speed"],
            "snapshots": tuple(np.linspace(0.0, t_end, n_snap + 1)[1:]) if n_snap > 0 else ()}


def _irregularity(irr, x_irr, vehicle, offsets):
    kind = irr["kind"]
    if kind == "none":
        return None
    if kind == "dipped-joint":
        return dipped_joint_angle(x_irr, irr["angle"], irr["ramp_length"])
    if kind == "cosine-dip":
        return dipped_joint(x_irr - 0.5 * irr["length"], irr["depth"], irr["length"])
    if kind == "wheel-flat":  # on the leading wheel only
        flat = wheel_flat(x_irr, irr["length"], irr["depth"], irr.get("radius", 0.46))
        return [flat if o == offsets.max() else None for o in offsets]
    psd = fra_psd(**{k: irr[k] for k in ("A_v", "Omega_c") if k in irr})
    return random_roughness(psd, seed=int(irr.get("seed", 0)),
                            wavelengths=(irr.get("shortest", 0.1), irr.get("longest", 30.0)))


def run_case(cfg: dict, *, end_fit=None, progress: bool = False) -> tuple:
    """(case, result): ``build_case`` and ``simulate``."""
    case = build_case(cfg, end_fit=end_fit)
    res = simulate(case["section"], case["vehicle"], speed=case["speed"], x0=case["x0"], t_end=case["t_end"],
                   ramp=case["ramp"], irregularity=case["irregularity"], snapshots=case["snapshots"],
                   progress=progress, engine=cfg["run"]["engine"], output_every=int(cfg["run"]["output_every"]))
    return case, res


def case_metrics(cfg: dict, case: dict, res) -> dict:
    """The case's result row: for the leading wheel, F_max, F_min, F_rms (of F - P0 after
    ramp + settle) [N], P0 (static wheel load), P1, P2 and Jenkins' P2 at a dipped joint
    (NaN otherwise) [N], and the fraction of steps without contact."""
    run = cfg["run"]
    lead = int(np.argmax(case["vehicle"].system().offsets))
    P0 = float(case["vehicle"].static_wheel_loads[lead])
    after = res.t >= run["ramp"] + run["settle"]
    F = res.F[lead][after]
    row = {"F_max": float(F.max()), "F_min": float(F.min()), "F_rms": float(np.sqrt(np.mean((F - P0) ** 2))),
           "P0": P0, "P1": np.nan, "P2": np.nan, "P2_jenkins": np.nan, "contact_lost": float(np.mean(F == 0.0)),
           "lead_wheel": lead}
    if cfg["irregularity"]["kind"] == "dipped-joint":
        imp = impact_forces(res.t, res.F[lead], case["t_irregularity"])
        eq = equivalent_track(case["rail"], case["supports"], model=cfg["rail"]["model"])
        m_u = getattr(case["vehicle"], "m_w", getattr(case["vehicle"], "m", None))
        row.update(P1=imp["P1"], P2=imp["P2"], P2_jenkins=float(jenkins_p2(
            P0, cfg["irregularity"]["angle"], case["speed"], m_u, **eq)))
        row["equivalent_track"] = eq
    return row


def write_case(cfg: dict, case: dict, res, out_dir, *, plot: bool = True) -> dict:
    """results.csv, snapshots.csv, summary.json and (``plot``) the figures in out_dir; returns the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    res.write_csv(out / "results.csv")
    snap = np.column_stack([res.section_x, res.snapshots.T]) if res.snapshots.size else res.section_x[:, None]
    np.savetxt(out / "snapshots.csv", snap, delimiter=",", fmt="%.10g",
               header="x," + ",".join(f"w(t={t:.4g} s)" for t in res.snapshot_t), comments="")
    summary = case_metrics(cfg, case, res)
    summary.update(config=cfg, t_irregularity=case["t_irregularity"], x_irregularity=case["x_irregularity"],
                   section_length=case["section"].length, n_dof=case["section"].n_dof)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    if plot:
        from .plots import plot_case

        plot_case(res, summary, out)
    return summary
