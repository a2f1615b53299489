"""The vehicle-track system as four co-simulation components (docs/cosimulation.md):
parameters from a vehicle-track case (``vehicle_track.case``), the
connections, a plain in-process Jacobi master (the models without FMUs),
and the system structure files: SSP (``.ssp``: SystemStructure.ssd with the
four FMUs and their start values, run by fmpy's ``simulate_ssp``) and OSP
(``OspSystemStructure.xml`` beside the FMUs, run by libcosim).

All masters here are Jacobi schemes with the communication step = every
component's internal step h; the implicit coupling of ``models`` makes them
take the monolithic solver's steps.
"""
from __future__ import annotations

import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree
from xml.sax.saxutils import quoteattr

import numpy as np

from ..exceptions import ParameterError
from ..fmu.end_port import EndPortModel
from ..checks import check_model
from ..vehicle_track.case import Case
from ..vehicle_track.settings import IRREGULARITIES, WHEN, fmu_code
from .models import (END_OUTPUTS, TRACK_COUPLINGS, TRACK_PARAMETERS, TRACK_POWER_BOND, VEHICLE_PARAMETERS,
                     VEHICLE_POWER_BOND, TrackModel, VehicleModel)

__all__ = ["SystemParameters", "COMPONENTS", "MASTERS", "COUPLINGS", "component_parameters", "connections", "library_components",
           "run_in_process", "osp_simulator",
           "write_ssp", "run_ssp", "write_osp", "run_osp", "fmu_names", "build_system_fmus", "write_structures",
           "structure_texts", "write_c_system", "run_c_system", "cosimulate"]

#: component -> FMU kind of ``fmu.build.build_fmu``
COMPONENTS = {"vehicle": "vehicle", "track": "track", "left": "end-impedance", "right": "end-impedance"}
_END_IN = ("w", "v", "phi", "phi_dot")
_SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"


def fmu_names() -> dict:
    from ..fmu.build import FMU_NAMES

    return {c: FMU_NAMES[k][1] for c, k in COMPONENTS.items()}


@dataclass(frozen=True)
class SystemParameters:
    """The start values of the four components of a case (``params["track"]``: by component name),
    the case's end time ``t_end`` [s] and the built case (``vehicle_track.case.BuiltCase``)."""

    components: dict
    t_end: float
    case: object

    def __getitem__(self, name: str) -> dict:
        return self.components[name]


def component_parameters(case: Case, *, coupling: int = 1) -> SystemParameters:
    """Start values of the four components for a vehicle-track case (``vehicle_track.case.Case``;
    ``models.TRACK_COUPLINGS``: 1 implicit, 2 explicit, 3 explicit contact, 4 explicit ends):
    the components "vehicle", "track", "left", "right" with the case's end time and the built case.
    The values are the case's settings under their FMU names (``vehicle_track.settings``)."""
    built = case.build()
    sec, veh, rail, sup = built.section, built.vehicle, built.rail, built.supports
    h = sec.h
    kind = case["irregularity"]["kind"]
    modelled = TRACK_PARAMETERS["irregularity"].range
    if fmu_code("irregularity.kind", kind) not in modelled:
        raise ParameterError(f"the co-simulation's track FMU models the irregularities "
                             f"{tuple(k for k in IRREGULARITIES if fmu_code('irregularity.kind', k) in modelled)}; "
                             f"received {kind!r}")
    offsets = list(veh.system().offsets)
    vehicle = {"kind": fmu_code("vehicle.kind", case["vehicle"]["kind"]), "ramp": float(built.ramp), "h": h,
               "coupling": 1 if TRACK_COUPLINGS[coupling][0] else VEHICLE_POWER_BOND if coupling == TRACK_POWER_BOND else 2}
    vehicle.update({k: float(getattr(veh, k)) for k in VEHICLE_PARAMETERS
                    if case["vehicle"]["kind"] in WHEN.get(f"vehicle.{k}", ())})
    model = fmu_code("rail.model", check_model(case["rail"]["model"]))
    track = {"model": model, **{k: float(getattr(rail, k)) for k in ("E", "nu", "I", "A", "rhoA", "kappa")},
             "length": float(sec.length), "element_size": float(sec.element_size), "h": h,
             "speed": float(built.speed), "x0": float(built.x0), "n_contacts": len(offsets),
             "offset_1": float(offsets[0]), "offset_2": float(offsets[1] if len(offsets) > 1 else 0.0),
             "k_H": float(veh.system().k_H[0]), "irregularity": fmu_code("irregularity.kind", kind),
             "coupling": coupling, "support": fmu_code("support.kind", case["support"]["kind"])}
    if sup is None:
        track.update(b=float(rail.b), c=float(rail.c))
        end_beam = rail
    else:
        track.update({k: float(getattr(sup, k)) for k in ("spacing", "k_p", "c_p", "m_s", "k_b", "c_b")})
        end_beam = sec.end_beam
    if kind == "dipped-joint":
        track.update(x_irregularity=float(built.x_irregularity), angle=float(case.setting("irregularity.angle")),
                     ramp_length=float(case.setting("irregularity.ramp_length")))
    elif kind == "cosine-dip":
        track.update(x_irregularity=float(built.x_irregularity), depth=float(case.setting("irregularity.depth")),
                     dip_length=float(case.setting("irregularity.length")))
    end = {"model": model, **{k: float(getattr(end_beam, k)) for k in ("E", "nu", "I", "A", "rhoA", "kappa", "b", "c")},
           "h": h}
    return SystemParameters({"vehicle": vehicle, "track": track, "left": {**end, "side": 2},
                             "right": {**end, "side": 1}}, float(built.t_end), built)


def connections(n_contacts: int = 2) -> list:
    """(from component, output, to component, input) of the system."""
    out = []
    for i in range(1, 3):
        out += [("vehicle", f"z00_{i}", "track", f"z00_{i}"), ("vehicle", f"z_{i}", "track", f"z_{i}"),
                ("track", f"F_{i}", "vehicle", f"F_{i}")]
        out += [("vehicle", f"{g}_{i}{j}", "track", f"{g}_{i}{j}") for g in ("G0", "G1") for j in (1, 2)]
    for side in ("left", "right"):
        out += [(side, name, "track", f"{side}_{name}") for name in END_OUTPUTS]
        out += [("track", f"{side}_{name}", side, name) for name in _END_IN]
    return out


def library_components(params) -> dict:
    """The four components as library models (``models``, ``fmu.end_port``), given their start values
    ``params`` (``component_parameters``) and initialised at t = 0: component -> model."""
    comps = {"vehicle": VehicleModel(), "track": TrackModel(), "left": EndPortModel("impedance"),
             "right": EndPortModel("impedance")}
    for name, comp in comps.items():
        for k, v in params[name].items():
            comp.set_parameter(k, v)
        comp.initialize(0.0)
    return comps


def run_in_process(params: dict, t_end: float, *, initial_transfer: bool = False, record=("F_1", "F_2")) -> dict:
    """The four components as library models under a Jacobi master (no FMUs):
    returns t and the track's outputs ``record`` per communication point. Without
    ``initial_transfer`` the first step sees zero inputs, as under fmpy's SSP runner."""
    comps = library_components(params)
    conns = connections()
    h = params["track"]["h"]
    n = int(round(t_end / h))
    out = {k: np.zeros(n + 1) for k in record}
    if initial_transfer:
        for a, x, b, y in conns:
            comps[b].inputs[y] = comps[a].outputs[x]
    for k in range(n):
        for c in comps.values():
            c.do_step(k * h, h)
        for a, x, b, y in conns:
            comps[b].inputs[y] = comps[a].outputs[x]
        for r in record:
            out[r][k + 1] = comps["track"].outputs[r]
    return {"t": h * np.arange(n + 1), **out}


def _ssd(params: dict, names: dict) -> str:
    def connectors(comp):
        model = {"vehicle": VehicleModel, "track": TrackModel}.get(comp)
        if model is None:
            from ..fmu.parameters import END_VARIABLES

            ins, outs = END_VARIABLES["impedance"]
        else:
            ins, outs = model.INPUTS, model.OUTPUTS
        rows = [f'        <ssd:Connector name="{n}" kind="input"><ssc:Real/></ssd:Connector>' for n in ins]
        rows += [f'        <ssd:Connector name="{n}" kind="output"><ssc:Real/></ssd:Connector>' for n in outs]
        return "\n".join(rows)

    def bindings(comp):
        values = []
        for k, v in params[comp].items():
            typ = "Integer" if isinstance(v, int) else "Real"
            values.append(f'              <ssv:Parameter name="{k}"><ssv:{typ} value="{v!r}"/></ssv:Parameter>')
        return ("        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n"
                '          <ssv:ParameterSet version="1.0" name="start">\n            <ssv:Parameters>\n'
                + "\n".join(values) + "\n            </ssv:Parameters>\n          </ssv:ParameterSet>\n"
                "        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>")

    comps = "\n".join(
        f'      <ssd:Component name="{c}" type="application/x-fmu-sharedlibrary" source="resources/{names[c]}.fmu">\n'
        f'        <ssd:Connectors>\n{connectors(c)}\n        </ssd:Connectors>\n{bindings(c)}\n      </ssd:Component>'
        for c in COMPONENTS)
    conns = "\n".join(f'      <ssd:Connection startElement="{a}" startConnector="{x}" endElement="{b}" '
                      f'endConnector="{y}"/>' for a, x, b, y in connections())
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="vehicle-track"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="vehicle_track">
    <ssd:Elements>
{comps}
    </ssd:Elements>
    <ssd:Connections>
{conns}
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime={quoteattr(repr(params.t_end))}/>
</ssd:SystemStructureDescription>
"""


def write_ssp(params: dict, fmus: dict, path) -> Path:
    """The system as an SSP archive: SystemStructure.ssd and resources/<FMU>.fmu
    (``fmus``: component -> FMU file; the two ends share one)."""
    path = Path(path)
    names = {c: Path(f).stem for c, f in fmus.items()}
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", _ssd(params, names))
        for f in dict.fromkeys(Path(f) for f in fmus.values()):
            z.write(f, f"resources/{f.name}")
    return path


def run_ssp(path, t_end: float | None = None) -> dict:
    """Simulate the SSP archive with fmpy (``fmpy.ssp.simulation.simulate_ssp``, a
    fixed-step Jacobi master) at the step h of its track component, to its
    DefaultExperiment stop time (or t_end [s]). The start values are the SSD's
    parameter bindings (fmpy's runner reads them but applies only a
    ``parameter_set``, so they are passed as one). Returns t and the contact
    forces F_1, F_2."""
    from fmpy.ssp.simulation import find_components, read_ssd, simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    ssd = read_ssd(str(path))
    values = [Parameter(name=f"{c.name}.{par.name}", type=par.type, value=par.value)
              for c in find_components(ssd.system) for b in c.parameterBindings for ps in b.parameterValues
              for par in ps.parameters]
    h = next(float(v.value) for v in values if v.name == "track.h")
    if t_end is None:  # (fmpy does not read the DefaultExperiment)
        with zipfile.ZipFile(path) as z:
            root = ElementTree.fromstring(z.read("SystemStructure.ssd"))
        t_end = float(root.find("ssd:DefaultExperiment", {"ssd": _SSD_NS}).get("stopTime"))
    res = simulate_ssp(str(path), start_time=0.0, stop_time=t_end - 0.5 * h, step_size=h,
                       parameter_set=ParameterSet(parameters=values))
    t = np.concatenate([[0.0], res["time"] + h])
    return {"t": t, **{f"F_{i}": np.concatenate([[0.0], res[f"track.F_{i}"]]) for i in (1, 2)}}


def osp_simulator(name: str, source: str, values: dict, step_size: float | None = None) -> str:
    """One <Simulator> element of an OSP system structure: its FMU file and start values (an int is an
    Integer, else a Real)."""
    vals = "\n".join(
        f'        <InitialValue variable="{k}"><{"Integer" if isinstance(v, int) else "Real"} value="{v!r}"/>'
        f'</InitialValue>' for k, v in values.items())
    step = "" if step_size is None else f' stepSize="{step_size!r}"'
    return (f'    <Simulator name="{name}" source="{source}"{step}>\n'
            f'      <InitialValues>\n{vals}\n      </InitialValues>\n    </Simulator>')


def _osp(params: dict, names: dict) -> str:
    sims = [osp_simulator(c, f"{names[c]}.fmu", params[c], params["track"]["h"]) for c in COMPONENTS]
    conns = "\n".join(f'    <VariableConnection><Variable simulator="{a}" name="{x}"/>'
                      f'<Variable simulator="{b}" name="{y}"/></VariableConnection>' for a, x, b, y in connections())
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{params["track"]["h"]!r}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
{chr(10).join(sims)}
  </Simulators>
  <Connections>
{conns}
  </Connections>
</OspSystemStructure>
"""


def write_osp(params: dict, fmus: dict, directory) -> Path:
    """The system as an OSP system structure: OspSystemStructure.xml beside copies of the FMUs."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    names = {c: Path(f).stem for c, f in fmus.items()}
    for f in dict.fromkeys(Path(f) for f in fmus.values()):
        if f.resolve() != (d / f.name).resolve():
            shutil.copy(f, d / f.name)
    (d / "OspSystemStructure.xml").write_text(_osp(params, names))
    return d / "OspSystemStructure.xml"


def run_osp(path, params: dict, t_end: float | None = None) -> dict:
    """Simulate an OSP system structure with libcosim (libcosimpy; its fixed-step
    algorithm) at the step h; returns t and the contact forces F_1, F_2."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    h = params["track"]["h"]
    t_end = params.t_end if t_end is None else t_end
    ex = CosimExecution.from_osp_config_file(str(Path(path).parent))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(index["track"])}
    n = int(round(t_end / h))
    out = {"t": h * np.arange(n + 1), "F_1": np.zeros(n + 1), "F_2": np.zeros(n + 1)}
    for k in range(1, n + 1):
        ex.step()
        F = obs.last_real_values(index["track"], [refs["F_1"], refs["F_2"]])
        out["F_1"][k], out["F_2"][k] = F
    return out


def build_system_fmus(directory, params: SystemParameters | None = None, *, native: bool = False) -> dict:
    """Build the vehicle, track and end (impedance) FMUs into directory; component -> path. ``native``:
    native C FMUs (``fmu.native``) with the parameters ``params`` baked in, one end FMU per side
    (``<identifier>_left.fmu``, ``_right.fmu``: the side is one of its parameters); else the pythonfmu
    FMUs, which take ``params`` as start values."""
    d = Path(directory)
    if native:
        from ..fmu.native import END_NATIVE_NAMES, build_native_fmu

        if params is None:
            raise ParameterError("native FMUs are built for the parameters of a case: pass params")
        out = {c: build_native_fmu("component", d, params=params[c], kind=c) for c in ("vehicle", "track")}
        for side in ("left", "right"):
            out[side] = build_native_fmu("impedance", d / f"{END_NATIVE_NAMES['impedance']}_{side}.fmu",
                                         params=params[side], kind="end")
        return out
    from ..fmu.build import build_fmu

    built = {k: build_fmu(k, d) for k in dict.fromkeys(COMPONENTS.values())}
    return {c: built[k] for c, k in COMPONENTS.items()}


def write_c_system(params: SystemParameters, fmus: dict, directory) -> Path:
    """The system for the project's C master (``fmu_host system``, a Jacobi master in C: fmu/native/fmu_host.c):
    the native FMUs unpacked into directory/<component>/ and directory/system.txt (the FMUs, their
    connections by value reference, the track's contact forces recorded; the native FMUs carry their
    parameters)."""
    from fmpy import read_model_description

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    lines = [f"step {params['track']['h']!r}", f"stop {params.t_end!r}"]
    refs = {}
    for c in COMPONENTS:
        target = d / c
        shutil.rmtree(target, ignore_errors=True)
        with zipfile.ZipFile(fmus[c]) as z:
            z.extractall(target)
        md = read_model_description(str(target))
        refs[c] = {v.name: v.valueReference for v in md.modelVariables}
        lines.append(f"fmu {c} {target.resolve()} {md.coSimulation.modelIdentifier} {md.guid}")
    lines += [f"connect {a} {refs[a][x]} {b} {refs[b][y]}" for a, x, b, y in connections()]
    lines += [f"record track {refs['track'][f'F_{i}']}" for i in (1, 2)]
    (d / "system.txt").write_text("\n".join(lines) + "\n")
    return d / "system.txt"


def run_c_system(path, *, host=None) -> dict:
    """Run ``write_c_system``'s system in the project's C master, in a process without Python variables
    (compiled beside the system file unless ``host`` is given); returns t, the contact forces F_1, F_2
    and the seconds its steps took."""
    import subprocess

    from ..fmu.native import compile_c_host, host_command

    path = Path(path)
    host = compile_c_host(path.parent / "fmu_host") if host is None else Path(host)
    prefix, env = host_command(host)
    out = path.parent / "system.csv"
    r = subprocess.run([*prefix, "system", str(path), str(out)], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise ParameterError(f"the C master failed: {r.stderr[-500:]}")
    rows = np.loadtxt(out, delimiter=",", ndmin=2)
    seconds = float(r.stdout.split()[3])
    return {"t": np.concatenate([[0.0], rows[:, 0]]), "F_1": np.concatenate([[0.0], rows[:, 1]]),
            "F_2": np.concatenate([[0.0], rows[:, 2]]), "seconds": seconds}


#: "ecco": libcosim's variable-step ECCO on the power-bond system (``cosim.ecco``: vehicle and track, the ends
#: inside the track; the pythonfmu FMUs, whatever the coupling)
MASTERS = ("fmpy", "libcosim", "python", "c-host", "ecco")
COUPLINGS = {"implicit": 1, "explicit": 2, "explicit-contact": 3, "explicit-ends": 4}


def write_structures(params: dict, fmus: dict, out_dir) -> dict:
    """out_dir/vehicle_track.ssp (SSD + FMUs) and out_dir/osp/OspSystemStructure.xml (+ FMUs)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return {"ssp": write_ssp(params, fmus, out / "vehicle_track.ssp"),
            "osp": write_osp(params, fmus, out / "osp")}


def structure_texts(params: dict) -> dict:
    """The two system structure files as text (what ``examples/cosim`` ships)."""
    names = fmu_names()
    return {"SystemStructure.ssd": _ssd(params, names), "OspSystemStructure.xml": _osp(params, names)}


def check_masters(masters, *, native: bool = False) -> list:
    """The masters, each one of ``MASTERS`` with its optional packages installed (a
    missing one is an error naming the extra that installs it, never a result); c-host only with
    ``native`` FMUs."""
    from ..cli_checks import require_extra

    masters = list(masters)
    for m in masters:
        if m not in MASTERS:
            raise ParameterError(f"master must be one of {MASTERS}; received {m!r}")
    if {"fmpy", "libcosim", "c-host"} & set(masters):
        require_extra("fmpy" if native else ("pythonfmu", "fmpy"), "fmu", "building and running the FMUs")
    if "c-host" in masters and not native:
        raise ParameterError("master c-host (the project's C master) runs native FMUs: add --native (a pythonfmu "
                             "FMU needs Python in the host)")
    if "ecco" in masters and native:
        raise ParameterError("master ecco runs the power-bond system, whose vehicle and track are pythonfmu FMUs "
                             "(the native ones keep a fixed step): leave out --native")
    if "ecco" in masters:
        require_extra(("pythonfmu", "libcosimpy"), "fmu,cosim", "running the power-bond system in libcosim's ECCO")
    if "libcosim" in masters:
        require_extra("libcosimpy", "cosim", "the libcosim master")
    return masters


def cosimulate(case: Case, out_dir, *, masters=("fmpy", "libcosim"), coupling: str = "implicit",
               native: bool = False, progress=print, ecco_settings=None) -> dict:
    """Build the FMUs (``native``: native C FMUs with the case's parameters baked in), write the SSP
    and OSP structures of the case, run them in ``masters`` and the monolithic solver; returns {"t",
    "monolithic": F, master: F or the error text, "errors": master -> largest |F - F_mono| / max
    |F_mono|, "seconds": master -> its run time [s]} and writes cosim.csv (and cosim.png with
    matplotlib) in out_dir. The master "c-host" (native only) is the project's C master; "ecco" runs the
    power-bond system (``cosim.ecco``, whatever ``coupling``) in libcosim's ECCO with ``ecco_settings``
    (``cosim.ecco.EccoSettings``; None: the defaults):
    its F is interpolated onto the monolithic grid, its error taken at the points it chose, "steps":
    master -> the steps it took and "step_sizes": master -> (t, dt) of them (cosim.png's third panel)."""
    import time

    from ..vehicle_track.solver import simulate

    if coupling not in COUPLINGS:
        raise ParameterError(f"coupling must be one of {tuple(COUPLINGS)}; received {coupling!r}")
    check_masters(masters, native=native)
    progress = progress or (lambda *_: None)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    params = component_parameters(case, coupling=COUPLINGS[coupling])
    built = params.case
    progress("monolithic solver ...")
    ref = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.t_end,
                   ramp=built.ramp, irregularity=built.irregularity)
    result = {"t": ref.t, "monolithic": ref.F[0], "errors": {}, "seconds": {}}
    files = {}
    if {"fmpy", "libcosim", "c-host"} & set(masters):
        progress("building the " + ("native " if native else "") + "FMUs ...")
        fmus = build_system_fmus(out / "fmus", params, native=native)
        files = write_structures(params, fmus, out)
        if "c-host" in masters:
            files["c-host"] = write_c_system(params, fmus, out / "c-host")
    if "ecco" in masters:
        from . import ecco

        pb = component_parameters(case, coupling=TRACK_POWER_BOND)
        if files:  # (the pythonfmu FMUs of the other masters)
            pb_fmus = fmus
        else:
            from ..fmu.build import build_fmu

            progress("building the FMUs ...")
            pb_fmus = {c: build_fmu(c, out / "fmus") for c in ("vehicle", "track")}
        files["ecco"] = ecco.write_osp(pb, pb_fmus, out / "ecco", ecco_settings if ecco_settings is not None
                                       else ecco.EccoSettings())
    runners = {"fmpy": lambda: run_ssp(files["ssp"]), "libcosim": lambda: run_osp(files["osp"], params),
               "python": lambda: run_in_process(params, params.t_end), "c-host": lambda: run_c_system(files["c-host"]),
               "ecco": lambda: _on_grid(ecco.run_osp(files["ecco"], params.t_end), ref)}
    for m in masters:
        progress(f"{m} ...")
        try:
            with np.errstate(all="ignore"):
                start = time.perf_counter()
                run = runners[m]()
                result["seconds"][m] = run.get("seconds", time.perf_counter() - start)
                F = run["F_1"][:ref.t.size]
            err = float(np.max(np.abs(F - ref.F[0][:F.size])) / np.max(np.abs(ref.F[0])))
            if F.size < ref.t.size or not np.isfinite(err):
                raise FloatingPointError("the run diverged")
        except Exception as exc:  # an explicit coupling diverging is a result, not a crash
            result[m], result["errors"][m] = f"diverged ({type(exc).__name__}: {exc})"[:200], float("inf")
            continue
        result[m], result["errors"][m] = F, err
        if "steps" in run:  # (ecco: its error at the points it chose, how many, and their sizes)
            result["errors"][m] = run["error"]
            result.setdefault("steps", {})[m] = run["steps"]
            result.setdefault("step_sizes", {})[m] = run["step_sizes"]
    _write(result, masters, out)
    return result


def _on_grid(run: dict, ref) -> dict:
    """A variable-step run's F on the monolithic solver's grid (linear interpolation, for the table and the
    plot), its error at its own communication points against the monolithic F there, and its step count."""
    scale = np.max(np.abs(ref.F[0]))
    err = float(np.max(np.abs(run["F_1"] - np.interp(run["t"], ref.t, ref.F[0]))) / scale)
    return {"F_1": np.interp(ref.t, run["t"], run["F_1"]), "F_2": np.interp(ref.t, run["t"], run["F_2"]),
            "error": err, "steps": int(run["t"].size - 1), "step_sizes": (run["t"][1:], run["steps"])}


def _write(result, masters, out):
    cols = ["t", "monolithic"] + [m for m in masters if isinstance(result[m], np.ndarray)]
    np.savetxt(out / "cosim.csv", np.column_stack([result[c] for c in cols]), delimiter=",", fmt="%.12g",
               header=",".join(["t"] + [f"F1_{c}" for c in cols[1:]]), comments="")
    try:
        import matplotlib
    except ImportError:  # pragma: no cover - plots are optional
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting import finish

    variable = result.get("step_sizes", {})  # (ecco: the steps it chose)
    fig, axs = plt.subplots(1, 3 if variable else 2, figsize=(18 if variable else 12, 4.2))
    axs[0].plot(result["t"], result["monolithic"] / 1e3, "k", lw=1.5, label="monolithic")
    for m in cols[2:]:
        axs[0].plot(result["t"], result[m] / 1e3, "--", lw=0.9, label=m)
        axs[1].semilogy(result["t"], np.abs(result[m] - result["monolithic"]) / np.max(np.abs(result["monolithic"]))
                        + 1e-17, lw=0.8, label=m)
    for m, (t, dt) in variable.items():
        axs[2].plot(t, dt / result["t"][1], lw=0.8, label=m)
        axs[2].set_ylabel("communication step / h [-]")
    axs[0].set_ylabel("contact force, wheel 1 [kN]")
    axs[1].set_ylabel("|co-simulation - monolithic| / max [-]")
    for ax in axs:
        ax.set_xlabel("t [s]")
    fig.suptitle("Vehicle, track and two ends as four FMUs vs the monolithic solver")
    finish(fig, axs, out / "cosim.png")
