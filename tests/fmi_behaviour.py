"""The FMI behaviour table (docs/fmi-behaviour.md): every FMU kind of the project driven as
masters drive it, one check per row. ``tests/test_fmi_behaviour.py`` asserts every cell;
``python tests/fmi_behaviour.py`` runs the same checks and writes the table.

A cell is "yes", "n/a" (the row does not apply), or "limit" — a measured limit of pythonfmu 0.7
that the project cannot remove (``LIMITS`` says which and why); anything else fails.
"""
from __future__ import annotations

import math
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from fmpy.fmi1 import FMICallException  # noqa: E402

from fmu_helpers import Slave, fmutool_check  # noqa: E402

#: (kind, row) -> why the cell is a limit of a third-party tool: pythonfmu 0.7 (it answers a Python call
#: with fmi2OK, fmi2Discard or fmi2Fatal, never fmi2Error; docs/native-fmu.md) or fmpy
_PYTHONFMU = ("pythonfmu admittance", "pythonfmu impedance", "pythonfmu end", "pythonfmu end-impedance",
              "pythonfmu vehicle", "pythonfmu track", "pythonfmu wheel")
LIMITS = {
    **{(k, "garbled state blob"): "refused and logged with status error, the state kept; the call returns "
                                  "fmi2OK (pythonfmu has no fmi2Error)" for k in _PYTHONFMU},
    **{(k, "bad parameter"): "logged with status error at exitInitializationMode, which returns fmi2OK; "
                             "every doStep is then fmi2Discard" for k in _PYTHONFMU},
    **{(k, "crafted state blob"): "refused, logged with status error, the state kept; the call returns "
                                  "fmi2OK (pythonfmu has no fmi2Error)" for k in _PYTHONFMU},
    **{(k, "set after initialisation"): "refused, logged with status error, the value kept; the call returns "
                                        "fmi2OK (pythonfmu has no fmi2Error)" for k in _PYTHONFMU},
    **{(k, "fmpy defaults"): "fmpy's simulate_fmu ignores canHandleVariableCommunicationStepSize = false and "
                             "steps with its output interval, which the FMU refuses (fmi2Discard, the run ends); "
                             "pass output_interval=h (docs/cosimulation.md)"
       for k in ("pythonfmu vehicle", "pythonfmu track")},
}


class Kind:
    """An FMU kind: how to build it, its start values, inputs (with amplitudes) and step."""

    def __init__(self, name, build, *, params=None, inputs, h, bad, internal_step=True):
        self.name, self.build, self.params, self.inputs, self.h, self.bad = name, build, params or {}, inputs, h, bad
        self.internal_step = internal_step  # False: no internal step h (any communication step is exact)
        self.path = None

    @property
    def native(self) -> bool:
        return self.name.startswith("native")

    @property
    def component(self) -> bool:
        """A co-simulation component (the vehicle, the track): dt = h only."""
        return "vehicle" in self.name or "track" in self.name

    @property
    def fmi3(self) -> bool:
        return self.name.endswith("FMI 3")


def kinds():
    from infinite_beam.cosim.system import component_parameters
    from infinite_beam.fmu.build import build_fmu
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.vehicle_track.case import Case

    quick = component_parameters(Case({}).with_({
        "support.kind": "continuous", "irregularity.kind": "none", "run.dt": 1e-4, "run.ramp": 0.05,
        "run.t_end": 0.06, "section.element_size": 0.1, "run.snapshots": 0}))
    force = {"F": 1e3, "M": 10.0}
    END_QUICK = {"c": 1e4, "h": 1e-6, "order": 8}  # the native ends: a damped bed, a short fit
    motion = {"w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}
    return [
        Kind("pythonfmu admittance", lambda d: build_fmu("admittance", d), inputs=force, h=1e-7,
             bad=("E", -1.0)),
        Kind("pythonfmu impedance", lambda d: build_fmu("impedance", d), inputs=motion, h=1e-7, bad=("E", -1.0)),
        Kind("pythonfmu end", lambda d: build_fmu("end", d), inputs=force, h=1e-7, bad=("E", -1.0)),
        Kind("pythonfmu end-impedance", lambda d: build_fmu("end-impedance", d), inputs=motion, h=1e-7,
             bad=("E", -1.0)),
        Kind("pythonfmu vehicle", lambda d: build_fmu("vehicle", d), params=quick["vehicle"],
             inputs={"F_1": 6e4, "F_2": 6e4}, h=1e-4, bad=("m_w", -1.0)),
        Kind("pythonfmu track", lambda d: build_fmu("track", d), params=quick["track"],
             inputs={"z00_1": 1e-4, "z00_2": 1e-4}, h=1e-4, bad=("k_p", -1.0)),
        Kind("pythonfmu wheel", lambda d: build_fmu("wheel", d), inputs={"w_rail": 1e-5}, h=1e-6,
             bad=("m", -1.0), internal_step=False),
        Kind("native admittance", lambda d: build_native_fmu("admittance", Path(d) / "na.fmu",
                                                             params={"b": 0.0, "k": 5e8}),
             inputs=force, h=1e-7, bad=("E", 1.0)),
        Kind("native impedance", lambda d: build_native_fmu("impedance", Path(d) / "ni.fmu",
                                                            params={"b": 0.0, "k": 5e8}),
             inputs=motion, h=1e-7, bad=("E", 1.0)),
        Kind("native end", lambda d: build_native_fmu("admittance", Path(d) / "ne.fmu", kind="end",
                                                      params={**END_QUICK, "k": 1e6}),
             inputs=force, h=1e-6, bad=("E", 1.0)),
        Kind("native end-impedance", lambda d: build_native_fmu("impedance", Path(d) / "nei.fmu", kind="end",
                                                                params=END_QUICK),
             inputs=motion, h=1e-6, bad=("E", 1.0)),
        # the co-simulation's vehicle and track as native FMUs (their parameters baked in; dt = h only)
        Kind("native vehicle", lambda d: build_native_fmu("component", Path(d) / "nv.fmu", kind="vehicle",
                                                          params=quick["vehicle"]),
             params=quick["vehicle"], inputs={"F_1": 6e4, "F_2": 6e4}, h=1e-4, bad=("m_w", -1.0)),
        Kind("native track", lambda d: build_native_fmu("component", Path(d) / "nt.fmu", kind="track",
                                                        params=quick["track"]),
             params=quick["track"], inputs={"z00_1": 1e-4, "z00_2": 1e-4}, h=1e-4, bad=("k_p", -1.0)),
        # the FMI 3.0 variants (build-fmu --native --fmi 3): the same models under the FMI 3.0 shell
        Kind("native admittance FMI 3", lambda d: build_native_fmu("admittance", Path(d) / "na3.fmu", fmi=3,
                                                                   params={"b": 0.0, "k": 5e8}),
             inputs=force, h=1e-7, bad=("E", 1.0)),
        Kind("native impedance FMI 3", lambda d: build_native_fmu("impedance", Path(d) / "ni3.fmu", fmi=3,
                                                                  params={"model": 2, "k": 5e8, "order": 8}),
             inputs=motion, h=1e-7, bad=("E", 1.0)),
        # (the FMI 3.0 ends are the Euler-Bernoulli end: its four fractional histories and trial commits)
        Kind("native EB end FMI 3", lambda d: build_native_fmu("admittance", Path(d) / "ne3.fmu", kind="end", fmi=3,
                                                               params={**END_QUICK, "model": 2, "k": 1e6}),
             inputs=force, h=1e-6, bad=("E", 1.0)),
        Kind("native EB end-impedance FMI 3", lambda d: build_native_fmu("impedance", Path(d) / "nei3.fmu",
                                                                         kind="end", fmi=3,
                                                                         params={**END_QUICK, "model": 2}),
             inputs=motion, h=1e-6, bad=("E", 1.0)),
        Kind("native track FMI 3", lambda d: build_native_fmu("component", Path(d) / "nt3.fmu", kind="track", fmi=3,
                                                              params=quick["track"]),
             params=quick["track"], inputs={"z00_1": 1e-4, "z00_2": 1e-4}, h=1e-4, bad=("k_p", -1.0)),
    ]


# ------------------------------------------------------------------------------------------ driving
def _open(kind, name="x", start_time=0.0, init=True):
    s = Slave(kind.path, name=name, params=kind.params, init=False, start_time=start_time)
    if init:
        s.s.exitInitializationMode()
    return s


def _inputs(kind, i):
    return {k: a * math.sin(0.3 * i + j) for j, (k, a) in enumerate(kind.inputs.items())}


def _outputs(s):
    names = [v.name for v in s.md.modelVariables if v.causality == "output" and not v.dimensions]
    return s.get(*names)


def _run(s, kind, k0, k1, t0=0.0, record=True, offset=0):
    out = []
    for i in range(k0, k1):
        s.set(**_inputs(kind, i + offset))
        s.s.doStep(t0 + i * kind.h, kind.h)
        if record:
            out.append(_outputs(s))
    return out


def _close(s):
    s.s.terminate()
    s.s.freeInstance()


# ------------------------------------------------------------------------------------------- rows
def row_fmpy(kind):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(kind.path))
    return ("yes", "") if not problems else ("NO", "; ".join(problems)[:200])


def row_fmutool(kind):
    report = fmutool_check(kind.path)
    return ("yes", "") if not report else ("NO", report[-200:])


def row_units(kind):
    from fmpy import read_model_description

    from infinite_beam.fmu.description import UNITS

    md = read_model_description(str(kind.path))
    missing = [v.name for v in md.modelVariables if v.type in ("Real", "Float64") and v.unit is None
               and (m := re.search(r"\[([^\]]+)\]\s*$", v.description or "")) and m.group(1) in UNITS]
    return ("yes", "") if not missing else ("NO", f"no unit: {missing[:5]}")


def row_dependencies(kind):
    """Declared: no output depends on an input; probed: no output changes between setReal and doStep."""
    from fmpy import read_model_description

    md = read_model_description(str(kind.path))
    if not md.outputs or any(u.dependencies for u in md.outputs):
        return "NO", "an output is declared to depend on inputs"
    s = _open(kind)
    _run(s, kind, 0, 3, record=False)
    before = _outputs(s)
    s.set(**{k: 2.0 * a for k, a in kind.inputs.items()})
    after = _outputs(s)
    _close(s)
    return ("yes", "") if before == after else ("NO", "an output changed on setReal")


def row_start_time(kind):
    """t0 = 1.0000001, 3.7 and 3600 s with fmpy's communication points (t0 + k h): every step taken, equal
    to the t0 = 0 run."""
    runs = []
    for t0 in START_TIMES:
        s = _open(kind, start_time=t0)
        t = t0 + kind.h * np.arange(21)
        out = []
        for i in range(20):
            s.set(**_inputs(kind, i))
            s.s.doStep(float(t[i]), float(t[i + 1] - t[i]))
            out.append(_outputs(s))
        runs.append(out)
        _close(s)
    if all(r == runs[0] for r in runs[1:]):
        return "yes", ""
    if not kind.internal_step:  # its steps are fmpy's differences of times, which differ by ~1e-12 s at 3600 s
        a = np.array(runs[0])
        diff = max(float(np.max(np.abs(a - np.array(r))) / max(np.max(np.abs(a)), 1e-300)) for r in runs[1:])
        if diff <= 1e-6:
            return "yes", f"to {diff:.0e} (steps of t_k+1 - t_k)"
    return "NO", "differs from the t0 = 0 run"


START_TIMES = (0.0, 1.0000001, 3.7, 3600.0)


def row_bad_step(kind):
    """A step that is no multiple of h is fmi2Discard; the retry with a right step and the steps after it
    equal a run that never saw the refused step, bit for bit."""
    if not kind.internal_step:
        return "n/a", "no internal step: every step size is exact"
    s = _open(kind)
    _run(s, kind, 0, 3, record=False)
    s.set(**_inputs(kind, 3))
    try:
        s.s.doStep(3 * kind.h, 1.5 * kind.h)
        return "NO", "1.5 h accepted"
    except FMICallException as exc:
        if exc.status != 2:
            return "NO", f"status {exc.status}"
    after = _run(s, kind, 3, 8)
    _close(s)
    ref = _open(kind, "ref")
    _run(ref, kind, 0, 3, record=False)
    clean = _run(ref, kind, 3, 8)
    _close(ref)
    return ("yes", "") if after == clean else ("NO", "the retry differs from a run without the refused step")


def row_variable_step(kind):
    """As declared: steps of h, 2h, 3h taken (or, declared fixed, 2h refused with fmi2Discard)."""
    from fmpy import read_model_description

    variable = read_model_description(str(kind.path)).coSimulation.canHandleVariableCommunicationStepSize
    s = _open(kind)
    t = 0.0
    try:
        for m in (1, 2, 3, 1):
            s.set(**_inputs(kind, m))
            s.s.doStep(t, m * kind.h)
            t += m * kind.h
        ok = variable
    except FMICallException as exc:
        ok = not variable and exc.status == 2
    _close(s)
    return ("yes", "variable" if variable else "fixed (declared)") if ok else ("NO", "not as declared")


def _crafted(kind, blob: bytes) -> bytes:
    """A blob of the right format with one value made wrong: native, the first number of the state record
    (after the 24-byte header) set to 1e300, finite but too large to step; pythonfmu, the first number
    of the JSON body made a string (the header and the JSON stay valid)."""
    import struct

    if kind.native:
        return blob[:24] + struct.pack("<d", 1e300) + blob[32:]
    head, body = blob.split(b"\n", 1)
    crafted = re.sub(rb'(": *)(-?[0-9][0-9.eE+-]*)', rb'\1"abc"', body, count=1)
    assert crafted != body
    return head + b"\n" + crafted


def row_crafted(kind):
    """A crafted blob (``_crafted``) is refused, named in the log with status error, and the state kept
    (native: fmi2Error at deserialisation, the status FMI prescribes)."""
    s = _open(kind, "c")
    _run(s, kind, 0, 5, record=False)
    st = s.s.getFMUstate()
    ref = _run(s, kind, 5, 10)
    s.s.setFMUstate(st)
    bad = _crafted(kind, bytes(s.s.serializeFMUstate(st)))
    status = "yes"
    try:
        s.s.setFMUstate(s.s.deSerializeFMUstate(bad))
        status = "limit"  # returned fmi2OK
    except FMICallException as exc:
        if exc.status != 3:
            return "NO", f"status {exc.status}"
    if not any(st_ == 3 for st_, _ in s.log):
        return "NO", "accepted without an error in the log"
    after = _run(s, kind, 5, 10)
    _close(s)
    if after != ref:
        return "NO", "the state changed"
    return (status, "fmi2Error") if status == "yes" else ("limit", "")


def _rollback(kind, k0):
    """A state taken after k0 steps, 10 steps, restored directly and through serialise/deserialise: the
    repeated steps are bit-identical."""
    s = _open(kind, f"r{k0}")
    _run(s, kind, 0, k0, record=False)
    st = s.s.getFMUstate()
    blob = s.s.serializeFMUstate(st)
    ref = _run(s, kind, k0, k0 + 10)
    s.s.setFMUstate(st)
    again = _run(s, kind, k0, k0 + 10)
    s.s.setFMUstate(s.s.deSerializeFMUstate(blob))
    third = _run(s, kind, k0, k0 + 10)
    s.s.freeFMUstate(st)
    _close(s)
    return ("yes", "") if ref == again == third else ("NO", "not bit-identical")


def row_rollback(kind):
    """get/set and serialise/deserialise mid-run (after 10 steps): the repeated steps are bit-identical."""
    return _rollback(kind, 10)


def row_rollback_at_start(kind):
    """A state taken right after initialisation (t = 0): the repeated steps are bit-identical."""
    return _rollback(kind, 0)


def row_garbled(kind):
    """A garbled blob is refused and the state kept."""
    s = _open(kind, "g")
    _run(s, kind, 0, 5, record=False)
    st = s.s.getFMUstate()
    ref = _run(s, kind, 5, 10)
    s.s.setFMUstate(st)
    status = "yes"
    try:
        bad = s.s.deSerializeFMUstate(b"\x00garbage" * 8)
        s.s.setFMUstate(bad)
        status = "limit"  # returned fmi2OK
    except FMICallException as exc:
        if exc.status != 3:
            return "NO", f"status {exc.status}"
    if status == "limit" and not any(st_ == 3 and ("rejected" in m or "failed" in m) for st_, m in s.log):
        return "NO", "accepted without an error in the log"
    after = _run(s, kind, 5, 10)
    _close(s)
    return (status, "") if after == ref else ("NO", "the state changed")


def row_set_after_init(kind):
    """A parameter set after initialisation is refused, named in the log, and keeps its value (native:
    fmi2Error, the status FMI prescribes); the instance steps on."""
    name, _ = kind.bad
    s = _open(kind, "late")
    _run(s, kind, 0, 2, record=False)
    before = s.s.getReal([s.vr[name]])
    status = "limit"
    try:
        s.s.setReal([s.vr[name]], [2.0 * before[0] + 1.0])
    except FMICallException as exc:
        if not (kind.native and exc.status == 3):
            return "NO", f"status {exc.status}"
        status = "yes"
    named = any(name in m and st == 3 for st, m in s.log)
    kept = s.s.getReal([s.vr[name]]) == before
    _run(s, kind, 2, 4, record=False)
    _close(s)
    if not (named and kept):
        return "NO", f"named in the log: {named}, value kept: {kept}"
    return (status, "fmi2Error") if status == "yes" else ("limit", "")


def row_instances(kind):
    """Two instances stepped interleaved, with other inputs, equal their solo runs."""
    solo = []
    for j in range(2):
        s = _open(kind, f"solo{j}")
        solo.append(_run(s, kind, 0, 10, offset=100 * j))
        _close(s)
    a, b = _open(kind, "a"), _open(kind, "b")
    ra, rb = [], []
    for i in range(10):
        ra += _run(a, kind, i, i + 1)
        rb += _run(b, kind, i, i + 1, offset=100)
    _close(a)
    _close(b)
    return ("yes", "") if ra == solo[0] and rb == solo[1] else ("NO", "instances interfere")


def row_reset(kind):
    """fmi2Reset, then a new run: equal to a fresh instance's."""
    s = _open(kind, "r")
    _run(s, kind, 0, 5, record=False)
    s.s.reset()
    s.s.setupExperiment(startTime=0.0)
    s.s.enterInitializationMode()
    for k, v in kind.params.items():
        (s.s.setInteger if isinstance(v, int) else s.s.setReal)([s.vr[k]], [v])
    s.s.exitInitializationMode()
    again = _run(s, kind, 0, 5)
    _close(s)
    f = _open(kind, "fresh")
    fresh = _run(f, kind, 0, 5)
    _close(f)
    return ("yes", "") if again == fresh else ("NO", "differs from a fresh instance")


def row_state_before_init(kind):
    """get, serialise, deserialise, set and free a state before initialisation; then a normal run."""
    s = _open(kind, "pre", init=False)
    st = s.s.getFMUstate()
    s.s.setFMUstate(s.s.deSerializeFMUstate(s.s.serializeFMUstate(st)))
    s.s.freeFMUstate(st)
    s.s.exitInitializationMode()
    _run(s, kind, 0, 3, record=False)
    _close(s)
    return "yes", ""


def row_bad_parameter(kind):
    """A refused parameter: named in the log with its unit; the status FMI prescribes (native: fmi2Error)."""
    name, value = kind.bad
    s = _open(kind, "bad", init=False)
    try:
        s.s.setReal([s.vr[name]], [value])
        s.s.exitInitializationMode()
    except FMICallException as exc:
        ok = kind.native and exc.status == 3 and any(name in m for _, m in s.log)
        s.s.freeInstance()
        return ("yes", "fmi2Error at setReal") if ok else ("NO", f"status {exc.status}")
    named = any(name in m and st == 3 for st, m in s.log)
    try:
        s.s.doStep(0.0, kind.h)
        refused = False
    except FMICallException as exc:
        refused = exc.status == 2
    s.s.freeInstance()
    if kind.native:
        return "NO", "accepted"
    return ("limit", "") if named and refused else ("NO", "not refused or not named")


def row_directional_derivatives(kind):
    """d(outputs)/d(inputs) of the step taken against finite differences of real steps (native)."""
    if not kind.native:
        return "n/a", "pythonfmu has none"
    if kind.component:
        from fmpy import read_model_description

        cs = read_model_description(str(kind.path)).coSimulation
        declared = getattr(cs, "providesDirectionalDerivative", None) or getattr(cs, "providesDirectionalDerivatives",
                                                                                 None)
        return ("n/a", "none declared: the Hertz contact makes the step nonlinear") if not declared else \
            ("NO", "a component declares directional derivatives")
    s = _open(kind, "dd")
    t = 0.0
    for i in range(10):
        s.set(**_inputs(kind, i))
        s.s.doStep(t, 2 * kind.h)
        t += 2 * kind.h
    st = s.s.getFMUstate()
    outs = [v.name for v in s.md.modelVariables if v.causality == "output" and not v.dimensions]
    name, amp = next(iter(kind.inputs.items()))
    base = _inputs(kind, 99)
    got = []
    for sign in (1, -1):
        s.s.setFMUstate(st)
        s.set(**{**base, name: base[name] + sign * 1e-3 * amp})
        s.s.doStep(t, 2 * kind.h)
        got.append(np.array(s.get(*outs)))
    fd = (got[0] - got[1]) / (2e-3 * amp)
    s.s.setFMUstate(st)
    s.set(**base)
    dd = np.array(s.s.getDirectionalDerivative([s.vr[o] for o in outs], [s.vr[name]], [1.0]))
    _close(s)
    ok = np.all(np.abs(dd - fd) <= 1e-6 * np.abs(fd) + 1e-12 * np.max(np.abs(fd)))
    return ("yes", "at dt = 2h") if ok else ("NO", f"{dd} vs {fd}")


def row_fmpy_defaults(kind):
    """``fmpy.simulate_fmu`` with its defaults (the DefaultExperiment; output_interval doubled to at most
    1000 steps) runs to the stop time."""
    from fmpy import read_model_description, simulate_fmu

    md = read_model_description(str(kind.path))
    stop = float(md.defaultExperiment.stopTime)
    res = simulate_fmu(str(kind.path), start_values=kind.params, validate=False)
    reached = abs(float(res["time"][-1]) - stop) <= 1e-9 * max(stop, 1.0)
    if reached:
        return "yes", ""
    if not md.coSimulation.canHandleVariableCommunicationStepSize:
        return "limit", f"stopped at t = {float(res['time'][-1]):g} s"
    return "NO", f"stopped at t = {float(res['time'][-1]):g} s of {stop:g}"


_EXIT_SCRIPT = """
import sys
sys.path.insert(0, sys.argv[4])
from fmu_helpers import Slave
path, h, params = sys.argv[1], float(sys.argv[2]), eval(sys.argv[3])
s = Slave(path, name="exit", params=params)
st = s.s.getFMUstate()
for i in range(5):
    s.s.doStep(i * h, h)
s.s.setFMUstate(s.s.deSerializeFMUstate(s.s.serializeFMUstate(st)))
s.s.freeFMUstate(st)
s.s.terminate()
s.s.freeInstance()
print("OK", flush=True)
"""


def row_clean_exit(kind):
    """A Python host (fmpy) that ran the FMU ends with exit status 0, in each of two fresh processes for a
    pythonfmu kind (pythonfmu 0.7 double-freed at exit before the exit guard: SIGABRT in 3 to 10 of 20
    runs, tests/benchmarks/pythonfmu_exit.py), one for a native kind."""
    import subprocess

    runs = 1 if kind.native else 2
    for _ in range(runs):
        r = subprocess.run([sys.executable, "-c", _EXIT_SCRIPT, str(kind.path), repr(kind.h), repr(kind.params),
                            str(HERE)], capture_output=True, text=True, timeout=300)
        if r.returncode != 0 or "OK" not in r.stdout:
            return "NO", f"exit status {r.returncode}: {r.stderr[-150:]}"
    return "yes", f"{runs} of {runs} runs"


def _external_master(kind, script, step_arg, dt):
    """Run ``script`` (a master in a process of its own: 20 steps, the parameters and constant inputs, the
    outputs as JSON) and compare with fmpy's run of the same 20 steps of dt: bit for bit, or for a kind
    without an internal step (its result follows the step sizes the master computes as differences of
    its times) to 1e-9 of each output's peak."""
    import json
    import subprocess

    inputs = {k: 0.5 * a for k, a in kind.inputs.items()}
    s = _open(kind, "fmpy")
    outs = [v.name for v in s.md.modelVariables if v.causality == "output" and not v.dimensions]
    ref = []
    for i in range(20):
        s.set(**inputs)
        s.s.doStep(i * dt, dt)
        ref.append(s.get(*outs))
    _close(s)
    r = subprocess.run([sys.executable, "-c", script, str(kind.path), step_arg, "20", repr(kind.params),
                        repr(inputs), repr(outs)], capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        return "NO", f"exit status {r.returncode}: {(r.stdout + r.stderr)[-150:]}"
    got = json.loads(r.stdout.strip().splitlines()[-1])
    if got == ref:
        return "yes", ""
    a, b = np.array(ref), np.array(got)
    diff = float(np.max(np.abs(a - b) / np.maximum(np.max(np.abs(a), axis=0), 1e-300)))
    if not kind.internal_step and diff <= 1e-9:
        return "yes", f"to {diff:.0e} (steps of t_k+1 - t_k)"
    return "NO", f"differs from the fmpy run by {diff:.1e}"


_LIBCOSIM_SCRIPT = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
path, step_ns, n, params, inputs, outputs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), *map(eval, sys.argv[4:])
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_step_size(step_size=step_ns)
i = ex.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name="x"))
ref = {v.name.decode(): v.reference for v in ex.slave_variables(i)}
for k, v in {**params, **inputs}.items():
    (ex.integer_initial_value if isinstance(v, int) else ex.real_initial_value)(i, ref[k], v)
obs = CosimObserver.create_last_value()
ex.add_observer(obs)
rows = []
for _ in range(n):
    if not ex.step():
        print("STEP FAILED", flush=True)
        sys.exit(3)
    rows.append(obs.last_real_values(i, [ref[o] for o in outputs]))
print(json.dumps(rows), flush=True)
"""


def row_libcosim(kind):
    """libcosim (libcosimpy's fixed-step master, in a process of its own: it aborts the process when an
    initialisation fails) runs 20 steps of h with the parameters and constant inputs as initial values;
    the outputs equal fmpy's run of the same steps bit for bit (a kind without an internal step, whose
    result follows the step sizes libcosim computes, to rounding)."""
    if kind.fmi3:  # measured: libcosimpy 0.0.6 dies with SIGSEGV loading an FMI 3.0 FMU
        return "n/a", "libcosim loads FMI 1.0/2.0 only, libcosim issue #741"
    step_ns = round(kind.h * 1e9)
    if abs(step_ns * 1e-9 - kind.h) > 1e-12 * kind.h:
        return "NO", "h is no whole number of nanoseconds (libcosim's clock)"
    return _external_master(kind, _LIBCOSIM_SCRIPT, str(step_ns), step_ns * 1e-9)


_ECOS_SCRIPT = """
import json, sys
from ecospy import EcosSimulation, EcosSimulationStructure
path, h, n, params, inputs, outputs = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), *map(eval, sys.argv[4:])
ss = EcosSimulationStructure()
ss.add_model("x", path)
if params:
    ss.add_parameter_set("start", {f"x::{k}": v for k, v in params.items()})
sim = EcosSimulation(structure=ss, step_size=h)
sim.init(parameter_set="start" if params else None)
for k, v in inputs.items():
    sim.set_real(f"x::{k}", v)
rows = []
for _ in range(n):
    sim.step()
    rows.append([sim.get_real(f"x::{o}") for o in outputs])
sim.terminate()
sim.free()
print(json.dumps(rows), flush=True)
"""


def row_ecos(kind):
    """Ecos (ecospy's fixed-step master, in a process of its own) runs 20 steps of h, the parameters as a
    parameter set and the inputs set after initialisation; the outputs equal fmpy's run of the same steps
    (bit for bit; a kind without an internal step to rounding)."""
    import importlib.util

    if importlib.util.find_spec("ecospy") is None:
        return "NO", "ecospy is not installed (the test extra has it)"
    return _external_master(kind, _ECOS_SCRIPT, repr(kind.h), kind.h)


#: steps of the long random run: the native FMI 2.0 kinds in the C host (~1 s per 1e6 steps); through fmpy
#: (~5 to 30 us per step, the vehicle and the track ~1 ms) fewer, so that a cell takes seconds
RANDOM_STEPS = {"C host": 1_000_000, "native": 20_000, "pythonfmu": 5_000, "component": 2_000}


def row_random(kind):
    """A long run of steps of 1, 2 or 3 h with random inputs, every 100th (C host: 1000th) repeated after
    a rollback: every call OK, the repeat bit-identical, the outputs finite (RANDOM_STEPS says how many)."""
    import subprocess

    if kind.native and not kind.fmi3:
        n = RANDOM_STEPS["component" if kind.component else "C host"]  # (the wheels cross the section)
        exe = _c_host()
        if exe is None:
            return "NO", "no C compiler to build the host"
        from fmu_helpers import no_python_env, unpack

        d, ident, guid = unpack(kind.path, _HOST["dir"])
        amps = ",".join(repr(a) for a in kind.inputs.values())
        r = subprocess.run([str(exe), "random", str(d), ident, guid, str(n), repr(kind.h), amps,
                            *(["one-step"] if kind.component else [])], capture_output=True,
                           text=True, env=no_python_env(), timeout=300)
        ok = r.returncode == 0 and r.stdout.startswith(f"ok {n} steps")
        return ("yes", f"{n:,} steps, C host") if ok else ("NO", (r.stdout + r.stderr)[-200:])
    n = RANDOM_STEPS["component" if kind.component else "native" if kind.native else "pythonfmu"]
    rng = np.random.default_rng(7)
    s = _open(kind, "random")
    outs = [v.name for v in s.md.modelVariables if v.causality == "output" and not v.dimensions]
    variable = kind.internal_step and s.md.coSimulation.canHandleVariableCommunicationStepSize  # else steps of h
    t = 0.0
    for i in range(n):
        m = int(rng.integers(1, 4)) if variable else 1
        s.set(**{k: a * float(rng.uniform(-1, 1)) for k, a in kind.inputs.items()})
        st = s.s.getFMUstate() if i % 100 == 0 else None
        s.s.doStep(t, m * kind.h)
        y = s.get(*outs)
        if st is not None:
            s.s.setFMUstate(st)
            s.s.doStep(t, m * kind.h)
            if s.get(*outs) != y:
                return "NO", f"step {i} repeated after a rollback differs"
            s.s.freeFMUstate(st)
        if not np.all(np.isfinite(y)):
            return "NO", f"step {i}: outputs not finite"
        t += m * kind.h
    _close(s)
    return "yes", f"{n:,} steps, fmpy"


def _c_host():
    import atexit
    import shutil

    if shutil.which("cc") is None:
        return None
    if "exe" not in _HOST:
        from infinite_beam.fmu.native import compile_c_host

        _HOST["dir"] = tempfile.mkdtemp()
        atexit.register(shutil.rmtree, _HOST["dir"], True)  # (as fmu.validation.unzipped: nothing left behind)
        _HOST["exe"] = compile_c_host(Path(_HOST["dir"]) / "fmu_host")
    return _HOST["exe"]


_HOST = {}


def row_c_host(kind):
    """The C host (fmu/native/fmu_host.c) in a process without Python: its behaviour list (rollback before
    the first step, start time, NaN input, bad steps, state into another instance, corrupt blobs, fixed
    parameters, reset) all ok."""
    import subprocess

    from fmu_helpers import no_python_env, unpack

    if not kind.native:
        return "n/a", "a pythonfmu FMU needs Python in the host"
    if kind.fmi3:
        return "n/a", "the project's C host is an FMI 2.0 master; fmusim runs the FMI 3.0 FMUs (test_fmusim.py)"
    if _c_host() is None:
        return "NO", "no C compiler to build the host"
    d, ident, guid = unpack(kind.path, _HOST["dir"])
    r = subprocess.run([str(_HOST["exe"]), "check", str(d), ident, guid, repr(kind.h),
                        *(["one-step"] if kind.component else [])], capture_output=True, text=True,
                       env=no_python_env(), timeout=120)
    ok = r.returncode == 0 and "FAIL" not in r.stdout and r.stdout.count("ok ") >= 20
    return ("yes", f"{r.stdout.count('ok ')} checks") if ok else ("NO", (r.stdout + r.stderr)[-200:])


ROWS = {
    "fmpy validation": row_fmpy, "fmutool -check": row_fmutool, "fmpy defaults": row_fmpy_defaults,
    "units": row_units,
    "dependencies = behaviour": row_dependencies, "start times 1.0000001 / 3.7 / 3600 s": row_start_time,
    "step ≠ n h: fmi2Discard, retry exact": row_bad_step, "variable step as declared": row_variable_step,
    "rollback at t = 0": row_rollback_at_start, "rollback mid-run": row_rollback,
    "garbled state blob": row_garbled, "crafted state blob": row_crafted,
    "set after initialisation": row_set_after_init, "two instances": row_instances,
    "reset": row_reset, "state before initialisation": row_state_before_init, "bad parameter": row_bad_parameter,
    "directional derivatives": row_directional_derivatives, "C host without Python": row_c_host,
    "libcosim": row_libcosim, "Ecos": row_ecos, "random steps, rollbacks": row_random,
    "Python host exits cleanly": row_clean_exit,
}


def cell(kind, row):
    """(status, note) of one cell; an exception is a failed cell."""
    try:
        return ROWS[row](kind)
    except Exception as exc:  # noqa: BLE001 - a cell that raises has failed
        return "NO", f"{type(exc).__name__}: {exc}"[:200]


def table(directory) -> str:
    ks = kinds()
    for k in ks:
        k.path = k.build(directory)
    lines = ["| check | " + " | ".join(k.name for k in ks) + " |", "|---|" + "---|" * len(ks)]
    for row in ROWS:
        cells = []
        for k in ks:
            status, note = cell(k, row)
            cells.append(status + (f" ({note})" if note and status != "yes" else ""))
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    lines.append("")
    lines += [f"* limit, {row}: {why}" for row, why in sorted({(r, w) for (_, r), w in LIMITS.items()})]
    return "\n".join(lines)


if __name__ == "__main__":
    out = Path(__file__).resolve().parents[1] / "docs" / "fmi-behaviour.md"
    with tempfile.TemporaryDirectory() as d:
        body = table(d)
    text = out.read_text()
    start, end = "<!-- table -->\n", "<!-- /table -->"
    out.write_text(text[:text.index(start) + len(start)] + body + "\n" + text[text.index(end):])
    print(body)
