"""The settings of a vehicle-track case, each defined once (docs/vehicle-track.md).

Every TABLE.KEY of a case file (``case.Case``) is one ``fmu.component.Parameter``
here: its type ("Real", "Integer" or a choice, "String"), default, SI unit,
description and allowed range (``checks.check_real`` keywords, the allowed
integers, the allowed choices). Both
schemas are read from this table: the TOML tables of ``case`` (the keys, their
units, the defaults a case starts from) and the parameters of the
co-simulation's vehicle and track FMUs (``cosim.models``), which take a setting
with ``fmu_parameter``. A choice ("String") is an Integer in an FMU, coded by
``FMU_CODES``.

``when`` says which kind of its table a setting belongs to (``[support] kind``,
``[vehicle] kind``, ``[irregularity] kind``); ``FILLED`` lists the settings
every case carries (the others are the defaults of the kind's own class:
``beam.uic60``, ``track.supports.DiscreteSupports``, ``vehicles.Bogie``,
``vehicles.Wheel``).
"""
from __future__ import annotations

import inspect

from ..beam import uic60
from ..fmu.component import Parameter
from ..track.section import END_TRACKS
from ..track.supports import DiscreteSupports
from .solver import ENGINES
from .irregularities import fra_psd, random_roughness, wheel_flat
from .vehicles import Bogie, Wheel

__all__ = ["SETTINGS", "TABLES", "FILLED", "WHEN", "FMU_CODES", "IRREGULARITIES", "fmu_parameter", "fmu_code", "fmu_choice", "markdown_table",
           "units"]

_POS = dict(low=0.0, low_open=True)
_INT_MAX = 2**31  # (an FMI Integer is 32 bits)
_NONNEG = dict(low=0.0)
_RAIL, _SUP, _BOGIE, _WHEEL = uic60(b=0.0), DiscreteSupports(), Bogie(), Wheel()
#: the irregularity kinds, in the order of their FMU codes (the track FMU models the first three)
IRREGULARITIES = ("none", "dipped-joint", "cosine-dip", "wheel-flat", "roughness")


def _real(default, unit, description, rng=_POS):
    return Parameter("Real", None if default is None else float(default), unit, description, rng)


def _default(function, name):
    """A keyword's default in a function's signature (the function owns it)."""
    return inspect.signature(function).parameters[name].default


def _choice(default, choices, description):
    return Parameter("String", default, "-", description, tuple(choices))


SETTINGS = {
    "rail.model": _choice("timoshenko", ("timoshenko", "euler-bernoulli"), "rail elements"),
    **{f"rail.{n}": _real(getattr(_RAIL, n), u, d, r) for n, u, d, r in (
        ("E", "Pa", "rail Young's modulus", _POS), ("nu", "-", "rail Poisson's ratio", dict(low=-1.0, high=0.5)),
        ("I", "m^4", "rail second moment of area", _POS), ("A", "m^2", "rail cross-section area", _POS),
        ("rhoA", "kg/m", "rail mass per unit length", _POS), ("kappa", "-", "rail shear coefficient", _POS))},
    "support.kind": _choice("discrete", ("discrete", "continuous"),
                            "support (continuous: a Kelvin bed; discrete: pad, sleeper, ballast)"),
    "support.b": _real(4e7, "N/m^2", "continuous bed stiffness", _NONNEG),
    "support.c": _real(1e5, "N s/m^2", "continuous bed damping", _NONNEG),
    **{f"support.{n}": _real(getattr(_SUP, n), u, d, r) for n, u, d, r in (
        ("spacing", "m", "support spacing", _POS), ("k_p", "N/m", "rail pad stiffness", _POS),
        ("c_p", "N s/m", "rail pad damping", _NONNEG), ("m_s", "kg", "sleeper mass per rail", _NONNEG),
        ("k_b", "N/m", "ballast stiffness", _POS), ("c_b", "N s/m", "ballast damping", _NONNEG))},
    "vehicle.kind": _choice("bogie", ("bogie", "wheel"), "vehicle (per rail)"),
    "vehicle.speed": _real(40.0, "m/s", "vehicle speed", _POS),
    **{f"vehicle.{n}": _real(getattr(_BOGIE, n), u, d, r) for n, u, d, r in (
        ("m_w", "kg", "bogie: wheel mass (unsprung, per rail)", _POS),
        ("M_b", "kg", "bogie: frame mass per rail", _POS), ("J_b", "kg m^2", "bogie: frame pitch inertia per rail", _POS),
        ("half_wheelbase", "m", "bogie: half wheelbase", _POS), ("k_1", "N/m", "bogie: primary stiffness per wheel", _POS),
        ("c_1", "N s/m", "bogie: primary damping per wheel", _NONNEG),
        ("W_c", "N", "bogie: car-body load on the frame per rail", _NONNEG))},
    "vehicle.m": _real(_WHEEL.m, "kg", "wheel: mass"),
    "vehicle.W": _real(_WHEEL.W, "N", "wheel: static load", _NONNEG),
    "vehicle.k_H": _real(_BOGIE.k_H, "N/m^1.5", "Hertz constant"),
    "irregularity.kind": _choice("dipped-joint", IRREGULARITIES, "rail irregularity"),
    "irregularity.angle": _real(0.01, "rad", "dipped joint: total angle 2 alpha", _NONNEG),
    "irregularity.ramp_length": _real(1.0, "m", "dipped joint: ramp length each side"),
    "irregularity.depth": _real(None, "m", "cosine dip or wheel flat: depth", dict()),
    "irregularity.length": _real(None, "m", "cosine dip or wheel flat: length"),
    "irregularity.radius": _real(_default(wheel_flat, "radius"), "m", "wheel flat: wheel radius"),
    "irregularity.seed": Parameter("Integer", 0, "-", "roughness: random seed", range(0, _INT_MAX)),
    "irregularity.A_v": _real(_default(fra_psd, "A_v"), "m^2 rad/m", "roughness: FRA amplitude A_v"),
    "irregularity.Omega_c": _real(_default(fra_psd, "Omega_c"), "rad/m", "roughness: FRA cut-off wavenumber"),
    "irregularity.shortest": _real(_default(random_roughness, "wavelengths")[0], "m",
                                   "roughness: shortest wavelength"),
    "irregularity.longest": _real(_default(random_roughness, "wavelengths")[1], "m", "roughness: longest wavelength"),
    "irregularity.at": _real(None, "m", "joint, dip or flat ahead of the leading wheel's start "
                                       "(default: the first mid-span after ramp + settle)", _NONNEG),
    "section.element_size": _real(0.05, "m", "rail element size"),
    "section.margin": _real(6.0, "m", "section beyond the wheels' path", _NONNEG),
    "section.end_track": _choice("equivalent-bed", END_TRACKS,
                                 "what a discretely supported section's absorbing ends continue"),
    "run.dt": _real(5e-5, "s", "time step h"),
    "run.ramp": _real(0.2, "s", "the static loads ramp in over this time (raised cosine)", _NONNEG),
    "run.settle": _real(0.1, "s", "after the ramp, before the irregularity", _NONNEG),
    "run.after": _real(0.03, "s", "run on after the last wheel passed the irregularity", _NONNEG),
    "run.t_end": _real(0.5, "s", "end time (roughness and smooth rails)"),
    "run.snapshots": Parameter("Integer", 4, "-", "number of deflection snapshots", range(0, 1001)),
    "run.engine": _choice("auto", ENGINES, "the step loop of vehicle_track.simulate"),
    "run.output_every": Parameter("Integer", 1, "-", "keep every m-th step in the results and the metrics",
                                range(1, _INT_MAX)),
}
#: the tables of a case, in file order
TABLES = ("rail", "support", "vehicle", "irregularity", "section", "run")
#: the kinds of its table a setting belongs to (absent: every kind); one without a default (None) is
#: required for them, except ``irregularity.at`` (computed when absent)
WHEN = {**{f"support.{k}": ("continuous",) for k in ("b", "c")},
        **{f"support.{k}": ("discrete",) for k in ("spacing", "k_p", "c_p", "m_s", "k_b", "c_b")},
        **{f"vehicle.{k}": ("bogie",) for k in ("m_w", "M_b", "J_b", "half_wheelbase", "k_1", "c_1", "W_c")},
        **{f"vehicle.{k}": ("wheel",) for k in ("m", "W")},
        "irregularity.angle": ("dipped-joint",), "irregularity.ramp_length": ("dipped-joint",),
        "irregularity.depth": ("cosine-dip", "wheel-flat"), "irregularity.length": ("cosine-dip", "wheel-flat"),
        **{f"irregularity.{k}": ("roughness",) for k in ("seed", "A_v", "Omega_c", "shortest", "longest")},
        "irregularity.radius": ("wheel-flat",), "irregularity.at": ("dipped-joint", "cosine-dip", "wheel-flat")}
#: the settings every case carries with their defaults (the others come from the kind's class when absent)
FILLED = ("rail.model", "support.kind", "vehicle.kind", "vehicle.speed", "irregularity.kind",
          "irregularity.angle", "irregularity.ramp_length", "section.element_size", "section.margin",
          "section.end_track", "run.dt", "run.ramp", "run.settle", "run.after", "run.t_end", "run.snapshots",
          "run.engine", "run.output_every")
#: a choice's code in an FMU (an Integer parameter)
FMU_CODES = {
    "rail.model": {"timoshenko": 1, "euler-bernoulli": 2},
    "support.kind": {"continuous": 1, "discrete": 2},
    "vehicle.kind": {"bogie": 1, "wheel": 2},
    "irregularity.kind": {k: i for i, k in enumerate(IRREGULARITIES)},
}


def units() -> dict:
    """The SI unit of every numeric TABLE.KEY."""
    return {k: p.unit for k, p in SETTINGS.items() if p.type != "String"}


def fmu_code(key: str, value: str) -> int:
    """The FMU's Integer code of a choice."""
    return FMU_CODES[key][value]


def fmu_choice(key: str, code: int) -> str:
    """The choice an FMU's Integer code stands for."""
    return {v: c for c, v in FMU_CODES[key].items()}[code]


def fmu_parameter(key: str, *, choices: tuple | None = None, **changes) -> Parameter:
    """The FMU parameter of a setting: a Real as it is, a choice as its Integer code (``choices``: the
    values the FMU models, default all); ``changes`` (description, default, range) where the FMU's
    parameter differs from the case's setting."""
    p = SETTINGS[key]
    if p.type == "String":
        codes = dict(sorted(((c, FMU_CODES[key][c]) for c in (choices or p.range)), key=lambda cv: cv[1]))
        text = ", ".join(f"{v} {c}" for c, v in codes.items())
        p = Parameter("Integer", FMU_CODES[key][p.default], "-", f"{p.description}: {text}", tuple(codes.values()))
    return p._replace(**changes)


def _allowed(p: Parameter) -> str:
    if p.type == "String":
        return ", ".join(f"`{c}`" for c in p.range)
    if p.type == "Integer":
        return f"{p.range.start} … {p.range.stop - 1}" if p.range.stop < _INT_MAX else f"≥ {p.range.start}"
    low, high = p.range.get("low"), p.range.get("high")
    if low is None and high is None:
        return "finite"
    left = "(" if p.range.get("low_open") else "["
    return f"{left}{low:g}, {'∞)' if high is None else f'{high:g}]'}"


def markdown_table() -> str:
    """Every setting as a Markdown table row (docs/vehicle-track.md carries this table)."""
    rows = ["| setting | unit | default | allowed | for | meaning |", "|---|---|---|---|---|---|"]
    for key, p in SETTINGS.items():
        default = ("(see meaning)" if key == "irregularity.at" else "required") if p.default is None else (f"`{p.default}`" if p.type == "String"
                                                              else f"{p.default:g}")
        rows.append(f"| `{key}` | {p.unit} | {default} | {_allowed(p)} | {', '.join(WHEN.get(key, ('every kind',)))} "
                    f"| {p.description} |")
    return "\n".join(rows)
