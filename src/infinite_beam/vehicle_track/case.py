"""A vehicle-track case (``Case``) from a TOML configuration (docs/vehicle-track.md):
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
  engine ("auto", "compiled", "c", "numba" or "numpy": the step loop of ``simulate``), output_every (keep every
  m-th step in the results and the metrics; long runs).
"""
from __future__ import annotations

import copy
import json
import tomllib
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..beam import uic60
from ..checks import check_choice, check_model, check_real
from ..exceptions import ParameterError
from .impact import equivalent_track, impact_forces, jenkins_p2
from ..track.supports import DiscreteSupports
from ..track.section import TrackSection, periodic_end_fit_args
from .vehicles import Bogie, Wheel
from .solver import simulate
from .irregularities import dipped_joint, dipped_joint_angle, fra_psd, random_roughness, wheel_flat
from .settings import FILLED, SETTINGS, TABLES, WHEN, units

__all__ = ["Case", "Geometry", "BuiltCase", "SHIPPED_END_FITS", "shipped_end_fits", "DEFAULTS", "METRICS", "UNITS"]

#: what every case starts from (``settings.FILLED``), by table
DEFAULTS = {t: {k.split(".", 1)[1]: SETTINGS[k].default for k in FILLED if k.startswith(t + ".")} for t in TABLES}
_KEYS = {t: {k.split(".", 1)[1] for k in SETTINGS if k.startswith(t + ".")} for t in TABLES}
#: the unit of every numeric TABLE.KEY of a case (SI)
UNITS = units()
#: the result columns of a case
METRICS = ("F_max", "F_min", "F_rms", "P0", "P1", "P2", "P2_jenkins", "contact_lost")


def _checked(config) -> dict:
    """The tables with their defaults, unknown tables and keys refused by name."""
    if isinstance(config, Case):
        return config.to_dict()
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
    check_model(out["rail"]["model"])  # (and its aliases)
    for key, p in SETTINGS.items():
        table, name = key.split(".", 1)
        if name not in out[table] or key == "rail.model":
            continue
        value, label = out[table][name], f"[{table}] {name}"
        if p.type == "String":
            check_choice(label if name != "kind" else f"{table} kind", value, p.range)
        elif p.type == "Integer":
            _integer(label, value, p.range)
        elif value is not None or p.default is not None:
            check_real(label, value, p.unit, **p.range)
    for key, kinds in WHEN.items():
        table, name = key.split(".", 1)
        if SETTINGS[key].default is None and key != "irregularity.at" and out[table]["kind"] in kinds \
                and name not in out[table]:
            raise ParameterError(f"[{table}] kind = {out[table]['kind']!r} needs {name} "
                                 f"[{SETTINGS[key].unit}] ({SETTINGS[key].description})")
    return out


@dataclass(frozen=True)
class Geometry:
    """Where and how long a case runs (``Case.geometry``): SI units."""

    vehicle: object
    speed: float
    h: float
    x0: float
    lead0: float
    offsets: np.ndarray
    x_irr: float | None
    t_end: float
    length: float
    n_steps: int
    n_elements: int
    n_snapshots: int


@dataclass(frozen=True)
class BuiltCase:
    """A case's section, vehicle and the arguments of ``simulate`` (``Case.build``)."""

    section: TrackSection
    vehicle: object
    rail: object
    supports: DiscreteSupports | None
    speed: float
    x0: float
    t_end: float
    ramp: float
    irregularity: object
    x_irregularity: float | None
    t_irregularity: float | None
    snapshots: tuple


@dataclass(frozen=True)
class Case:
    """A vehicle-track case (module docstring): its TOML tables, checked, with the defaults filled in.
    ``case["run"]["dt"]`` reads a value (read-only), ``case.setting("run.dt")`` a value or its
    default, ``case.with_({"vehicle.speed": 60.0})`` a changed copy; ``Case.load(path)`` reads a file.
    The tables' keys, units and defaults are ``settings.SETTINGS``."""

    tables: dict

    def __post_init__(self):
        object.__setattr__(self, "tables", _checked(self.tables))

    @classmethod
    def load(cls, path) -> "Case":
        """The case of a TOML file."""
        try:
            return cls(tomllib.loads(Path(path).read_text()))
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ParameterError(f"cannot read the configuration {path}: {exc}") from None

    def __getitem__(self, table: str):
        return MappingProxyType(self.tables[table])

    def setting(self, key: str):
        """The value of TABLE.KEY, or its default (``settings.SETTINGS``)."""
        table, name = key.split(".", 1)
        return self.tables[table].get(name, SETTINGS[key].default)

    def with_(self, overrides: dict) -> "Case":
        """This case with dotted keys ("vehicle.speed": 40.0) set, checked like a file."""
        out = copy.deepcopy(self.tables)
        for key, value in overrides.items():
            table, _, name = key.partition(".")
            out.setdefault(table, {})[name] = value
        return Case(out)

    def to_dict(self) -> dict:
        """The tables as plain data (a copy)."""
        return copy.deepcopy(self.tables)

    def geometry(self) -> "Geometry":
        """Where and how long the case runs, every value checked, without building anything."""
        return _geometry(self)

    def build(self, end_fit=None) -> "BuiltCase":
        """The section (with ``end_fit``, default: its own) and the vehicle."""
        return _build(self, end_fit)

    def run(self, *, end_fit=None, progress: bool = False) -> tuple:
        """(built case, result): ``build`` and ``simulate``."""
        built = self.build(end_fit)
        res = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.t_end,
                       ramp=built.ramp, irregularity=built.irregularity, snapshots=built.snapshots,
                       progress=progress, engine=self["run"]["engine"], output_every=int(self["run"]["output_every"]))
        return built, res

    def metrics(self, built: "BuiltCase", res) -> dict:
        """The result row (``METRICS``) of a run."""
        return _metrics(self, built, res)

    def write(self, built: "BuiltCase", res, out_dir, *, plot: bool = True) -> dict:
        """The run's files and figures in out_dir; returns the summary."""
        return _write(self, built, res, out_dir, plot=plot)

    def end_fit_key(self) -> tuple:
        """(end beam, model, dt): what the case's end fit depends on."""
        return _end_fit_key(self)


def _rail_support(case: Case):
    rail_args = {k: v for k, v in case["rail"].items() if k != "model"}
    sup = {k: v for k, v in case["support"].items() if k != "kind"}
    if case["support"]["kind"] == "continuous":
        rail = uic60(b=sup.pop("b", SETTINGS["support.b"].default), c=sup.pop("c", SETTINGS["support.c"].default))
        if sup:
            raise ParameterError(f"a continuous support takes b, c; received {sorted(sup)}")
        return (rail.with_(**rail_args) if rail_args else rail), None
    if {"b", "c"} & set(sup):
        raise ParameterError("a discrete support takes spacing, k_p, c_p, m_s, k_b, c_b (not b, c)")
    rail = uic60(b=0.0)
    return (rail.with_(**rail_args) if rail_args else rail), DiscreteSupports(**sup)


def _vehicle(case: Case):
    args = {k: v for k, v in case["vehicle"].items() if k not in ("kind", "speed")}
    cls = Bogie if case["vehicle"]["kind"] == "bogie" else Wheel
    try:
        return cls(**args)
    except TypeError as exc:
        raise ParameterError(f"[vehicle] kind = {case['vehicle']['kind']!r}: {exc}") from None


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
        case = Case(changes)
        if case["section"]["end_track"] == "periodic":
            rail, supports = _rail_support(case)
            out += [(rail, {"kind": "periodic-end", **kw})
                    for kw in periodic_end_fit_args(supports, case["run"]["dt"]).values()][:1]  # (mid-span: one)
            continue
        beam, model, dt = _end_fit_key(case)
        out.append((beam, {"kind": "end", "model": model, "side": "right", "h": dt}))
    return out


def _end_fit_key(case: Case) -> tuple:
    """(end beam, model, dt): what the case's end fit depends on."""
    rail, supports = _rail_support(case)
    if supports is not None:
        b, c = supports.equivalent_bed()
        rail = rail.with_(b=b, c=c)
    return rail, check_model(case["rail"]["model"]), float(case["run"]["dt"])


def _integer(label, value, allowed: range):
    """An integer (an integral float too, as ``--set`` gives) in ``allowed``, else ParameterError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not float(value).is_integer() \
            or int(value) not in allowed:
        top = allowed.stop - 1
        text = f">= {allowed.start}" if top >= 2**31 - 1 else f"in [{allowed.start}, {top}]"
        raise ParameterError(f"{label} [-] must be an integer {text}; received {value!r}")
    return int(value)


def _geometry(case: Case) -> Geometry:
    """Where and how long a case runs, without building anything: the vehicle, start x0 [m],
    irregularity position [m], t_end [s], section length [m], the number of steps and of rail
    elements. Each value was checked with its setting's range when the case was made; here what
    depends on several: at least one step, two elements, the vehicle's and support's own checks."""
    _, supports = _rail_support(case)  # the rail's and the support's own checks
    vehicle = _vehicle(case)
    run = case["run"]
    v, h, dx = float(case["vehicle"]["speed"]), float(run["dt"]), float(case["section"]["element_size"])
    n_snap = int(run["snapshots"])
    offsets = np.asarray(vehicle.system().offsets)
    margin = float(case["section"]["margin"])
    x0 = margin - offsets.min()  # the trailing wheel starts at the margin
    lead0 = x0 + offsets.max()
    kind = case["irregularity"]["kind"]
    x_irr, t_end = None, float(run["t_end"])
    if kind in ("dipped-joint", "cosine-dip", "wheel-flat"):
        x_irr = case.setting("irregularity.at")
        if x_irr is None:
            x_irr = lead0 + v * (run["ramp"] + run["settle"])
            if supports is not None:  # the next mid-span (supports at offset + j a)
                a = supports.spacing
                x_irr = supports.offset + a * (np.ceil((x_irr - supports.offset - a / 2) / a) + 0.5)
        else:
            x_irr = lead0 + float(x_irr)
        span = offsets.max() - offsets.min()
        reach = {"dipped-joint": "ramp_length", "cosine-dip": "length"}.get(kind)
        reach = case.setting(f"irregularity.{reach}") if reach else 0.0
        t_end = (x_irr + reach - lead0 + span) / v + run["after"]
    if t_end < h:
        raise ParameterError(f"[run] dt [s] must be at most the run's length, t_end = {t_end:g} s; received {h!r}")
    length = x0 + offsets.max() + v * t_end + margin + 1e-9
    if dx > length / 2:
        raise ParameterError(f"[section] element_size [m] must be at most half the section ({length:g} m) "
                             f"= {length / 2:g}; received {dx!r}")
    return Geometry(vehicle=vehicle, speed=v, h=h, x0=x0, lead0=lead0, offsets=offsets, x_irr=x_irr, t_end=t_end,
                    length=length, n_steps=int(round(t_end / h)), n_elements=max(int(round(length / dx)), 2),
                    n_snapshots=n_snap)


def _build(case: Case, end_fit=None) -> BuiltCase:
    """Section, vehicle and the arguments of ``simulate`` for a checked case."""
    g = _geometry(case)
    rail, supports = _rail_support(case)
    section = TrackSection(rail, length=g.length, element_size=case["section"]["element_size"], h=g.h,
                           model=case["rail"]["model"], supports=supports, end_fit=end_fit,
                           end_track=case["section"]["end_track"])
    return BuiltCase(section=section, vehicle=g.vehicle, rail=rail, supports=supports, speed=g.speed, x0=g.x0,
                     t_end=g.t_end, ramp=case["run"]["ramp"], irregularity=_irregularity(case, g),
                     x_irregularity=g.x_irr, t_irregularity=None if g.x_irr is None else (g.x_irr - g.lead0) / g.speed,
                     snapshots=tuple(np.linspace(0.0, g.t_end, g.n_snapshots + 1)[1:]) if g.n_snapshots > 0 else ())


def _irregularity(case: Case, g: Geometry):
    kind, x_irr = case["irregularity"]["kind"], g.x_irr
    get = {k: case.setting(f"irregularity.{k}") for k in ("angle", "ramp_length", "depth", "length", "radius", "A_v",
                                                          "Omega_c", "seed", "shortest", "longest")}
    if kind == "none":
        return None
    if kind == "dipped-joint":
        return dipped_joint_angle(x_irr, get["angle"], get["ramp_length"])
    if kind == "cosine-dip":
        return dipped_joint(x_irr - 0.5 * get["length"], get["depth"], get["length"])
    if kind == "wheel-flat":  # on the leading wheel only
        flat = wheel_flat(x_irr, get["length"], get["depth"], get["radius"])
        return [flat if o == g.offsets.max() else None for o in g.offsets]
    psd = fra_psd(A_v=get["A_v"], Omega_c=get["Omega_c"])
    return random_roughness(psd, seed=int(get["seed"]),
                            wavelengths=(get["shortest"], get["longest"]))


def _metrics(case: Case, built: BuiltCase, res) -> dict:
    """The case's result row: for the leading wheel, F_max, F_min, F_rms (of F - P0 after
    ramp + settle) [N], P0 (static wheel load), P1, P2 and Jenkins' P2 at a dipped joint
    (NaN otherwise) [N], and the fraction of steps without contact."""
    run = case["run"]
    lead = int(np.argmax(built.vehicle.system().offsets))
    P0 = float(built.vehicle.static_wheel_loads[lead])
    after = res.t >= run["ramp"] + run["settle"]
    F = res.F[lead][after]
    row = {"F_max": float(F.max()), "F_min": float(F.min()), "F_rms": float(np.sqrt(np.mean((F - P0) ** 2))),
           "P0": P0, "P1": np.nan, "P2": np.nan, "P2_jenkins": np.nan, "contact_lost": float(np.mean(F == 0.0)),
           "lead_wheel": lead}
    if case["irregularity"]["kind"] == "dipped-joint":
        imp = impact_forces(res.t, res.F[lead], built.t_irregularity)
        eq = equivalent_track(built.rail, built.supports, model=case["rail"]["model"])
        m_u = getattr(built.vehicle, "m_w", getattr(built.vehicle, "m", None))
        row.update(P1=imp["P1"], P2=imp["P2"], P2_jenkins=float(jenkins_p2(
            P0, case.setting("irregularity.angle"), built.speed, m_u, **eq)))
        row["equivalent_track"] = eq
    return row


def _write(case: Case, built: BuiltCase, res, out_dir, *, plot: bool = True) -> dict:
    """results.csv, snapshots.csv, summary.json and (``plot``) the figures in out_dir; returns the summary (the
    metrics, the case's settings, and ``engine``: the step loop that ran, "c", "numba" or "numpy")."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    res.write_csv(out / "results.csv")
    snap = np.column_stack([res.section_x, res.snapshots.T]) if res.snapshots.size else res.section_x[:, None]
    np.savetxt(out / "snapshots.csv", snap, delimiter=",", fmt="%.10g",
               header="x," + ",".join(f"w(t={t:.4g} s)" for t in res.snapshot_t), comments="")
    summary = _metrics(case, built, res)
    summary.update(config=case.to_dict(), t_irregularity=built.t_irregularity, x_irregularity=built.x_irregularity,
                   section_length=built.section.length, n_dof=built.section.n_dof, engine=res.engine)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    if plot:
        from .plots import plot_case

        plot_case(res, summary, out)
    return summary
