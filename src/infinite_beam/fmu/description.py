"""The FMI 2.0 model description of the port FMUs: units, ranges, dependencies.

One owner for what both FMU kinds declare: SI units with UnitDefinitions, the
min/max of every parameter from its range in ``fmu.parameters.PARAMETERS``, and the
output dependencies (none: every output is computed by doStep, ``dependencies``). ``model_description`` writes the
native FMU's XML; ``annotate`` adds the same declarations to the XML that
pythonfmu writes (pythonfmu 0.7 has no unit attributes and no dependencies).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from .component import component
from .parameters import END_ARRAYS, END_PARAMETERS, END_VARIABLES, PARAMETERS, VARIABLES

__all__ = ["UNITS", "model_description", "annotate", "dependencies", "arrays"]

#: unit -> SI base-unit exponents (kg, m, s, rad); "-" is dimensionless (no unit attribute)
UNITS = {
    "Pa": dict(kg=1, m=-1, s=-2), "N/m^2": dict(kg=1, m=-1, s=-2), "m^4": dict(m=4), "m^2": dict(m=2),
    "kg/m": dict(kg=1, m=-1), "N/m": dict(kg=1, s=-2), "N m/rad": dict(kg=1, m=2, s=-2, rad=-1),
    "s": dict(s=1), "N s": dict(kg=1, m=1, s=-1), "N": dict(kg=1, m=1, s=-2), "N m": dict(kg=1, m=2, s=-2),
    "m": dict(m=1), "m/s": dict(m=1, s=-1), "rad": dict(rad=1), "rad/s": dict(rad=1, s=-1),
    "J": dict(kg=1, m=2, s=-2), "N/rad": dict(kg=1, m=1, s=-2, rad=-1), "N m s": dict(kg=1, m=2, s=-1),
    "N s/m^2": dict(kg=1, m=-1, s=-1), "N s/m": dict(kg=1, s=-1), "kg": dict(kg=1), "kg m^2": dict(kg=1, m=2),
    "m/N": dict(kg=-1, s=2),
}
# (the Hertz constant k_H [N/m^1.5] has a non-integer exponent, which FMI's BaseUnit cannot state: it keeps its
# unit in the description only)

#: port kind -> (parameter table, variable table): the point port and the 2 x 2 end
TABLES = {"point": (PARAMETERS, VARIABLES), "end": (END_PARAMETERS, END_VARIABLES)}


def _tables(kind: str):
    """(parameter table, causality -> (inputs, outputs)) of a port kind or a component (``component``)."""
    if kind in TABLES:
        return TABLES[kind]
    m = component(kind)
    return m.parameter_table(), {"component": (m.input_table(), m.output_table())}


def dependencies(causality: str, kind: str = "point") -> dict:
    """output -> the inputs it depends on at the same communication point: none, for every FMU of
    the project. doStep computes every output; an input set at a communication point acts in the
    next step (the impedance ports take it as the value at that step's end), and no output changes
    between setReal and the next doStep, so none is declared to feed through (a master then sees no
    algebraic loop). The native FMU's directional derivatives are those of that step (docs/native-fmu.md)."""
    _, outs = _tables(kind)[1][causality]
    return {o: [] for o in outs}


def _range(name, table=PARAMETERS) -> dict:
    """min/max of a parameter. FMI bounds are inclusive: an open bound (E > 0, nu < 0.5) is
    declared as the nearest double inside it, so that every declared value is accepted."""
    typ, _, _, _, rng = table[name]
    if typ == "Integer":
        return {"min": str(min(rng)), "max": str(max(rng))}
    out = {}
    if "low" in rng:
        low = float(rng["low"])
        out["min"] = repr(math.nextafter(low, math.inf) if rng.get("low_open") else low)
    if "high" in rng:
        high = float(rng["high"])
        out["max"] = repr(math.nextafter(high, -math.inf) if rng.get("high_open") else high)
    return out


def _unit_definitions(used) -> ET.Element:
    ud = ET.Element("UnitDefinitions")
    for u in sorted(used):
        e = ET.SubElement(ud, "Unit", name=u)
        ET.SubElement(e, "BaseUnit", {k: str(v) for k, v in UNITS[u].items()})
    return ud


def _typed(parent, typ, unit, **attrs):
    a = {k: v for k, v in attrs.items() if v is not None}
    if typ == "Real" and unit in UNITS:
        a["unit"] = unit
    return ET.SubElement(parent, typ, a)


def _description(kind, causality, note) -> str:
    if kind not in TABLES:  # a co-simulation component
        return f"{component(kind).description}; native C, parameters fixed at build"
    what = "port" if kind == "point" else "end of a semi-infinite beam"
    return (f"Infinite beam on a Winkler bed as an absorbing {what} ({causality}); native C, parameters fixed at "
            f"build" + (f"; {note}" if note else ""))


def _capabilities(kind) -> dict:
    """What a native FMU of this kind declares beyond the common: a port takes any multiple of its step
    and has the step's derivatives; a co-simulation component exchanges once per step and its step is
    not affine in its inputs (the Hertz contact), so it has neither; its outputs at the start are its
    own (the vehicle at rest under its load), so they are calculated, not a start value."""
    port = kind in TABLES
    flag = "true" if port else "false"
    return {"variable_step": flag, "derivatives": flag,
            "output_start": {"initial": "exact", "start": "0.0"} if port else {"initial": "calculated"}}


def model_description(causality, p, *, identifier, guid, parameters, vr_in, vr_out, step, stop,
                      kind: str = "point", fmi: int = 2, note: str = "") -> str:
    """The native FMU's modelDescription.xml (parameters fixed at the values ``p``; ``kind`` "point"
    or "end"; ``fmi`` 2 or 3, the FMI version; ``note`` appended to its description)."""
    from .. import __version__

    if fmi == 3:
        return _model_description_3(causality, p, identifier=identifier, token=guid, parameters=parameters,
                                    vr_in=vr_in, vr_out=vr_out, step=step, stop=stop, kind=kind, note=note)

    table, variables = _tables(kind)
    ins, outs = variables[causality]
    cap = _capabilities(kind)
    root = ET.Element("fmiModelDescription", fmiVersion="2.0", modelName=identifier, guid=guid,
                      description=_description(kind, causality, note),
                      generationTool=f"infinite-beam {__version__}", variableNamingConvention="flat",
                      numberOfEventIndicators="0")
    cs = ET.SubElement(root, "CoSimulation", modelIdentifier=identifier, needsExecutionTool="false",
                       canHandleVariableCommunicationStepSize=cap["variable_step"], canInterpolateInputs="false",
                       maxOutputDerivativeOrder="0", canRunAsynchronuously="false",
                       canBeInstantiatedOnlyOncePerProcess="false", canNotUseMemoryManagementFunctions="false",
                       canGetAndSetFMUstate="true", canSerializeFMUstate="true",
                       providesDirectionalDerivative=cap["derivatives"])
    sf = ET.SubElement(cs, "SourceFiles")
    from .native import C_FILES

    for name in C_FILES[kind, 2]:
        ET.SubElement(sf, "File", name=name)
    _units_logs_experiment(root, table, parameters, ins, outs, step, stop)
    mv = ET.SubElement(root, "ModelVariables")
    index = {}
    for vr, name in enumerate(parameters):
        typ, _, unit, desc, _ = table[name]
        sv = ET.SubElement(mv, "ScalarVariable", name=name, valueReference=str(vr), causality="parameter",
                           variability="fixed", description=f"{desc} [{unit}]")
        start = str(int(p[name])) if typ == "Integer" else repr(float(p[name]))
        _typed(sv, typ, unit, start=start, **_range(name, table))
    for k, (name, (unit, desc)) in enumerate(ins.items()):
        sv = ET.SubElement(mv, "ScalarVariable", name=name, valueReference=str(vr_in + k), causality="input",
                           variability="continuous", description=f"{desc} [{unit}]")
        _typed(sv, "Real", unit, start="0.0")
    for k, (name, (unit, desc)) in enumerate(outs.items()):
        sv = ET.SubElement(mv, "ScalarVariable", name=name, valueReference=str(vr_out + k), causality="output",
                           variability="continuous", initial=cap["output_start"]["initial"],
                           description=f"{desc} [{unit}]")
        _typed(sv, "Real", unit, start=cap["output_start"].get("start"))
    for i, sv in enumerate(mv, start=1):
        index[sv.get("name")] = i
    ms = ET.SubElement(root, "ModelStructure")
    ms.append(_outputs(causality, index, kind))
    if cap["output_start"]["initial"] == "calculated":  # (listed without dependencies: on every known)
        iu = ET.SubElement(ms, "InitialUnknowns")
        for name in outs:
            ET.SubElement(iu, "Unknown", index=str(index[name]))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _units_logs_experiment(root, table, parameters, ins, outs, step, stop) -> None:
    """The native description's UnitDefinitions, LogCategories and DefaultExperiment (both FMI versions)."""
    used = {table[n].unit for n in parameters} | {u for u, _ in ins.values()} | {u for u, _ in outs.values()}
    root.append(_unit_definitions(used & set(UNITS)))
    lc = ET.SubElement(root, "LogCategories")
    for cat in ("logStatusWarning", "logStatusDiscard", "logStatusError", "logAll"):
        ET.SubElement(lc, "Category", name=cat)
    ET.SubElement(root, "DefaultExperiment", startTime="0.0", stopTime=repr(stop), stepSize=repr(step))


def arrays(kind: str, causality: str) -> list:
    """The FMI 3.0 array variables of a native FMU kind (``parameters.END_ARRAYS``: the end's 2 x 2 port
    quantities; none for the others), in value-reference order from ``native.VR_ARR``: (name, value
    reference, "input" or "output", the indices of its elements among the inputs or outputs, dimensions,
    description with the elements' units)."""
    from .native import VR_ARR

    if kind != "end":
        return []
    ins, outs = _tables(kind)[1][causality]
    rows = []
    for k, (name, (elements, dims, desc)) in enumerate(END_ARRAYS[causality].items()):
        table, role = (ins, "input") if elements[0] in ins else (outs, "output")
        units = ", ".join(table[e][0] for e in elements)
        rows.append((name, VR_ARR + k, role, [list(table).index(e) for e in elements], dims,
                     f"{desc} (the variables {', '.join(elements)}) [{units}]"))
    return rows


def _model_description_3(causality, p, *, identifier, token, parameters, vr_in, vr_out, step, stop, kind, note):
    """FMI 3.0: the same variables, units, ranges and (no) dependencies as the FMI 2.0 description;
    Float64 and Int32 variables, the internal step as ``fixedInternalStepSize``, no event mode."""
    from .. import __version__

    table, variables = _tables(kind)
    ins, outs = variables[causality]
    cap = _capabilities(kind)
    root = ET.Element("fmiModelDescription", fmiVersion="3.0", modelName=identifier, instantiationToken=token,
                      description=_description(kind, causality, note),
                      generationTool=f"infinite-beam {__version__}", variableNamingConvention="flat")
    ET.SubElement(root, "CoSimulation", modelIdentifier=identifier, needsExecutionTool="false",
                  canBeInstantiatedOnlyOncePerProcess="false", canGetAndSetFMUState="true",
                  canSerializeFMUState="true", providesDirectionalDerivatives=cap["derivatives"],
                  providesAdjointDerivatives=cap["derivatives"], canHandleVariableCommunicationStepSize=cap["variable_step"],
                  fixedInternalStepSize=repr(float(step)), maxOutputDerivativeOrder="0",
                  hasEventMode="false", canReturnEarlyAfterIntermediateUpdate="false")
    _units_logs_experiment(root, table, parameters, ins, outs, step, stop)
    mv = ET.SubElement(root, "ModelVariables")
    from .native import VR_TIME

    ET.SubElement(mv, "Float64", name="time", valueReference=str(VR_TIME), causality="independent",
                  variability="continuous", description="simulation time [s]", unit="s")
    for vr, name in enumerate(parameters):
        typ, _, unit, desc, _ = table[name]
        attrs = dict(name=name, valueReference=str(vr), causality="parameter", variability="fixed",
                     description=f"{desc} [{unit}]",
                     start=str(int(p[name])) if typ == "Integer" else repr(float(p[name])), **_range(name, table))
        if typ != "Integer" and unit in UNITS:
            attrs["unit"] = unit
        ET.SubElement(mv, "Int32" if typ == "Integer" else "Float64", attrs)
    for k, (name, (unit, desc)) in enumerate(ins.items()):
        ET.SubElement(mv, "Float64", dict(name=name, valueReference=str(vr_in + k), causality="input",
                                          variability="continuous", description=f"{desc} [{unit}]", start="0.0",
                                          **({"unit": unit} if unit in UNITS else {})))
    for k, (name, (unit, desc)) in enumerate(outs.items()):
        ET.SubElement(mv, "Float64", dict(name=name, valueReference=str(vr_out + k), causality="output",
                                          variability="continuous", description=f"{desc} [{unit}]",
                                          **cap["output_start"], **({"unit": unit} if unit in UNITS else {})))
    for name, vr, role, elements, dims, desc in arrays(kind, causality):  # views of the scalars above
        attrs = dict(name=name, valueReference=str(vr), causality=role, variability="continuous",
                     description=desc, start=" ".join(["0.0"] * len(elements)))
        if role == "output":
            attrs["initial"] = "exact"
        var = ET.SubElement(mv, "Float64", attrs)
        for d in dims:
            ET.SubElement(var, "Dimension", start=str(d))
    ms = ET.SubElement(root, "ModelStructure")
    vrs = {name: str(vr_out + k) for k, name in enumerate(outs)} | {name: str(vr_in + k) for k, name in enumerate(ins)}
    for name, deps in dependencies(causality, kind).items():
        ET.SubElement(ms, "Output", valueReference=vrs[name], dependencies=" ".join(vrs[d] for d in deps))
    for name, vr, role, *_ in arrays(kind, causality):
        if role == "output":  # (no output depends on an input: dependencies)
            ET.SubElement(ms, "Output", valueReference=str(vr), dependencies="")
    if cap["output_start"]["initial"] == "calculated":  # (listed without dependencies: on every known)
        for name in outs:
            ET.SubElement(ms, "InitialUnknown", valueReference=vrs[name])
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _outputs(causality, index, kind="point") -> ET.Element:
    out = ET.Element("Outputs")
    for name, deps in dependencies(causality, kind).items():
        ET.SubElement(out, "Unknown", index=str(index[name]),
                      dependencies=" ".join(str(index[d]) for d in deps))
    return out


def annotate(xml: str, causality: str, kind: str = "point") -> str:
    """Add units, UnitDefinitions, parameter ranges and output dependencies
    to a pythonfmu model description (pythonfmu 0.7 writes none of them);
    ``kind`` "point", "end", or a component ("vehicle", "track": causality "component")."""
    root = ET.fromstring(xml)
    mv = root.find("ModelVariables")
    table, variables = _tables(kind)
    ins, outs = variables[causality]
    units, index = set(), {}
    for i, sv in enumerate(mv.findall("ScalarVariable"), start=1):
        name = sv.get("name")
        index[name] = i
        child = sv[0]
        if name in table:
            unit = table[name][2]
            for k, v in _range(name, table).items():
                child.set(k, v)
        else:
            unit = {**ins, **outs}[name][0]
        if child.tag == "Real" and unit in UNITS:
            child.set("unit", unit)
            units.add(unit)
    pos = [i for i, e in enumerate(root) if e.tag in ("CoSimulation", "ModelExchange")][-1] + 1
    root.insert(pos, _unit_definitions(units))
    ms = root.find("ModelStructure")
    old = ms.find("Outputs")
    if old is not None:
        ms.remove(old)
    ms.insert(0, _outputs(causality, index, kind))  # Outputs come first in ModelStructure
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
