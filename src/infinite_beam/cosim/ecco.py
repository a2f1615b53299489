"""The vehicle-track co-simulation with power bonds, for libcosim's
energy-conservation-based algorithm ECCO (Sadjina & Pedersen 2020), which
chooses each communication step from the energy the bonds fail to conserve
(docs/cosimulation.md, "Power bonds and ECCO").

Two components (``models``, the power-bond couplings: vehicle 3, track 5): the
vehicle, and the track section with its absorbing ends inside (an explicit end
interface diverges at any step above 2e-6 s, so the ends cannot be bonded). Each
contact is a force-velocity bond: the vehicle sends its wheel's velocity v_i
(and displacement z_i, an ordinary connection), the track its contact force
F_i; the power F_i v_i is what both sides see. The OSP system structure
(``write_osp``) declares the bonds (``powerBond`` attributes) and the
algorithm's settings (``EccoSettings``); ``run_osp`` runs it in libcosim
(libcosimpy), ``run_in_process`` the same components under a plain
variable-step Jacobi master with given steps (no FMUs), the reference the FMUs
are tested against.
"""
from __future__ import annotations

import shutil
from dataclasses import dataclass, fields, replace
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from ..checks import check_real
from ..exceptions import ParameterError
from .models import TRACK_POWER_BOND, TrackModel, VehicleModel

__all__ = ["EccoSettings", "BONDS", "connections", "power_bond_parameters", "write_osp", "structure_text", "read_osp", "run_osp",
           "run_in_process"]

#: the bonds: name -> (vehicle output, track input, track output, vehicle input)
BONDS = {f"contact_{i}": (f"v_{i}", f"v_{i}", f"F_{i}", f"F_{i}") for i in (1, 2)}


@dataclass(frozen=True)
class EccoSettings:
    """ECCO's settings (libcosim's names; steps in s). The defaults: the first and smallest step the
    components' internal step h (0 = h), the largest 2 h (0 = 2 h; on the example 5 h and 20 h took
    4-5 % fewer steps and were 7-9 times further from the monolithic solver: docs/cosimulation.md); the
    tolerances on the bonds' energy residual (relative, and absolute in J) and the controller's gains
    those of libcosimpy's example."""

    step_size: float = 0.0
    min_step_size: float = 0.0
    max_step_size: float = 0.0
    safety_factor: float = 0.8
    min_change_rate: float = 0.2
    max_change_rate: float = 1.5
    abs_tolerance: float = 1e-4
    rel_tolerance: float = 1e-4
    p_gain: float = 0.2
    i_gain: float = 0.15

    def resolved(self, h: float) -> "EccoSettings":
        """The settings with the steps of 0 made h, h and 2 h, checked (the smallest step at least h: the
        track steps on its own grid of h)."""
        step = self.step_size or h
        lo = self.min_step_size or h
        hi = self.max_step_size or 2.0 * h
        lo = check_real("ECCO's smallest step min_step_size", lo, "s", low=h * (1 - 1e-12), error=ParameterError)
        hi = check_real("ECCO's largest step max_step_size", hi, "s", low=lo, error=ParameterError)
        step = check_real("ECCO's first step step_size", step, "s", low=lo, high=hi, error=ParameterError)
        for name in ("safety_factor", "min_change_rate", "max_change_rate", "abs_tolerance", "rel_tolerance",
                     "p_gain", "i_gain"):
            check_real(f"ECCO's {name}", getattr(self, name), "-", low=0.0, low_open=True, error=ParameterError)
        return replace(self, step_size=step, min_step_size=lo, max_step_size=hi)


#: OSP's element names of the settings
_OSP_NAMES = {"safety_factor": "SafetyFactor", "step_size": "StepSize", "min_step_size": "MinimumStepSize",
              "max_step_size": "MaximumStepSize", "min_change_rate": "MinimumChangeRate",
              "max_change_rate": "MaximumChangeRate", "p_gain": "ProportionalGain", "i_gain": "IntegralGain",
              "rel_tolerance": "RelativeTolerance", "abs_tolerance": "AbsoluteTolerance"}


def power_bond_parameters(params) -> dict:
    """The vehicle's and the track's start values of a case (``system.component_parameters(case,
    coupling=5)``): {"vehicle": ..., "track": ...}."""
    if params["track"]["coupling"] != TRACK_POWER_BOND:
        raise ParameterError(f"the power-bond system takes the track's coupling {TRACK_POWER_BOND}; "
                             f"received {params['track']['coupling']}")
    return {"vehicle": params["vehicle"], "track": params["track"]}


def connections(n_contacts: int = 2) -> list:
    """(from component, output, to component, input, bond or None) of the power-bond system."""
    out = []
    for i in range(1, n_contacts + 1):
        v_out, v_in, f_out, f_in = BONDS[f"contact_{i}"]
        out += [("vehicle", f"z_{i}", "track", f"z_{i}", None),
                ("vehicle", v_out, "track", v_in, f"contact_{i}"), ("track", f_out, "vehicle", f_in, f"contact_{i}")]
    return out


def _osp(params, names: dict, settings: EccoSettings) -> str:
    from .system import osp_simulator

    sims = [osp_simulator(c, f"{names[c]}.fmu", params[c]) for c in ("vehicle", "track")]
    conns = []
    for a, x, b, y, bond in connections(params["track"]["n_contacts"]):
        if bond is None:
            conns.append(f'    <VariableConnection><Variable simulator="{a}" name="{x}"/>'
                         f'<Variable simulator="{b}" name="{y}"/></VariableConnection>')
        else:
            conns.append(f'    <VariableConnection powerBond="{bond}"><Variable simulator="{a}" name="{x}" '
                         f'causality="output"/><Variable simulator="{b}" name="{y}" causality="input"/>'
                         f'</VariableConnection>')
    conf = "\n".join(f"    <{_OSP_NAMES[k]}>{getattr(settings, k)!r}</{_OSP_NAMES[k]}>" for k in _OSP_NAMES)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{settings.step_size!r}</BaseStepSize>
  <Algorithm>ecco</Algorithm>
  <Simulators>
{chr(10).join(sims)}
  </Simulators>
  <Connections>
{chr(10).join(conns)}
  </Connections>
  <EccoConfiguration>
{conf}
  </EccoConfiguration>
</OspSystemStructure>
"""


def write_osp(params, fmus: dict, directory, settings: EccoSettings = EccoSettings()) -> Path:
    """The power-bond system as an OSP system structure for ECCO: OspSystemStructure.xml beside copies of
    the vehicle and track FMUs (``fmus``: component -> pythonfmu FMU file)."""
    p = power_bond_parameters(params)
    settings = settings.resolved(p["track"]["h"])
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    for c in ("vehicle", "track"):
        f = Path(fmus[c])
        if f.resolve() != (d / f.name).resolve():
            shutil.copy(f, d / f.name)
    (d / "OspSystemStructure.xml").write_text(_osp(p, {c: Path(fmus[c]).stem for c in p}, settings))
    return d / "OspSystemStructure.xml"


def structure_text(params, settings: EccoSettings = EccoSettings()) -> str:
    """The OSP structure's text for the pythonfmu FMUs' names (what ``examples/cosim/ecco`` ships)."""
    from .system import fmu_names

    p = power_bond_parameters(params)
    return _osp(p, {c: fmu_names()[c] for c in p}, settings.resolved(p["track"]["h"]))


def read_osp(path) -> dict:
    """The power-bond system of an OSP structure (``write_osp``): {"simulators": name -> (FMU path,
    {variable: value}), "connections": [(a, x, b, y, bond or None)], "settings": EccoSettings}."""
    root = ElementTree.parse(path).getroot()
    sims = {}
    for sim in root.iterfind(".//{*}Simulator"):
        values = {}
        for iv in sim.iterfind(".//{*}InitialValue"):
            (el,) = list(iv)
            values[iv.get("variable")] = int(el.get("value")) if el.tag.endswith("Integer") else float(el.get("value"))
        sims[sim.get("name")] = (Path(path).parent / sim.get("source"), values)
    conns = []
    for vc in root.iterfind(".//{*}VariableConnection"):
        a, b = list(vc)
        conns.append((a.get("simulator"), a.get("name"), b.get("simulator"), b.get("name"), vc.get("powerBond")))
    names = {v: k for k, v in _OSP_NAMES.items()}
    settings = EccoSettings(**{names[el.tag.split("}")[-1]]: float(el.text) for el in root.find("{*}EccoConfiguration")})
    return {"simulators": sims, "connections": conns, "settings": settings}


def run_osp(path, t_end: float) -> dict:
    """Run the OSP structure (``write_osp``) in libcosim with ECCO to t_end [s]: t (the communication
    points ECCO chose; its last step ends at or beyond t_end), the track's contact forces F_1, F_2 there,
    and the steps' sizes. The execution
    is built through libcosimpy's API from the file (``read_osp``): libcosim's own reader
    (``CosimExecution.from_osp_config_file``, libcosimpy 0.0.6) refuses two bonds between the same two
    simulators ("The number of powerbonds (1) is not equal to the number of unique power bond names
    (2)"), and with the single wheel's one bond the execution it builds steps one FMU twice in its first
    step, so that the next is refused ("must continue from 0.0002; received 0.0001"; measured)."""
    from libcosimpy.CosimAlgorithm import CosimAlgorithm, EccoParams
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    osp = read_osp(path)
    s = osp["settings"]
    algorithm = CosimAlgorithm.create_ecco_algorithm(EccoParams(**{f.name: getattr(s, f.name) for f in fields(s)}))
    ex = CosimExecution.from_algorithm(algorithm)
    index, refs = {}, {}
    for name, (fmu, values) in osp["simulators"].items():
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name=name))
        refs[name] = {v.name.decode(): v.reference for v in ex.slave_variables(index[name])}
        for k, v in values.items():
            (ex.integer_initial_value if isinstance(v, int) else ex.real_initial_value)(index[name], refs[name][k], v)
    bonds = {}
    for a, x, b, y, bond in osp["connections"]:
        ex.connect_real_variables(index[a], refs[a][x], index[b], refs[b][y])
        if bond is not None:
            bonds.setdefault(bond, {})[a] = (x, y)  # the side a sends x, and b receives it as y
    for bond, sides in bonds.items():
        if len(sides) != 2:
            raise ParameterError(f"the power bond {bond} must join two simulators by two connections, one each way")
        (a, (a_out, b_in)), (b, (b_out, a_in)) = sides.items()  # each side's output is the other's input
        if algorithm.add_power_bond(index[a], refs[a][a_out], refs[a][a_in], index[b], refs[b][b_out],
                                    refs[b][b_in]) != 0:
            raise RuntimeError(f"libcosim refused the power bond {bond}")
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    t, F1, F2 = [0.0], [0.0], [0.0]
    end_ns = int(round(t_end * 1e9))
    while ex.status().current_time < end_ns:
        if not ex.step():
            raise RuntimeError(f"libcosim's ECCO step failed at t = {ex.status().current_time * 1e-9!r} s")
        t.append(ex.status().current_time * 1e-9)
        a, b = obs.last_real_values(index["track"], [refs["track"]["F_1"], refs["track"]["F_2"]])
        F1.append(a)
        F2.append(b)
    t = np.array(t)
    return {"t": t, "F_1": np.array(F1), "F_2": np.array(F2), "steps": np.diff(t)}


def run_in_process(params, steps, t_end: float) -> dict:
    """The two power-bond components as library models under a Jacobi master that takes the communication
    steps ``steps`` [s] (an iterable; the last one cut at t_end [s]): t and the track's F_1, F_2 there."""
    p = power_bond_parameters(params)
    comps = {"vehicle": VehicleModel(), "track": TrackModel()}
    for name, comp in comps.items():
        for k, v in p[name].items():
            comp.set_parameter(k, v)
        comp.initialize(0.0)
    conns = connections(p["track"]["n_contacts"])
    h = p["track"]["h"]
    t, out = 0.0, {"t": [0.0], "F_1": [0.0], "F_2": [0.0]}
    for dt in steps:
        if t >= t_end - 0.5 * h:
            break
        dt = min(float(dt), t_end - t)
        for a, x, b, y, _ in conns:
            comps[b].inputs[y] = comps[a].outputs[x]
        for comp in comps.values():
            comp.do_step(t, dt)
        t += dt
        out["t"].append(t)
        for k in ("F_1", "F_2"):
            out[k].append(comps["track"].outputs[k])
    return {k: np.array(v) for k, v in out.items()}
