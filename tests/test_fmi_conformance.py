"""FMI to the letter (docs/native-fmu.md, "Behaviour"): declarations that match behaviour and
calls that never crash a host. References: the FMI 2.0 standard (inclusive min/max, state
functions allowed after instantiation, dependencies of co-simulation outputs), the FMUs'
own t0 = 0 runs (start times), and the parameter checks the FMUs apply."""
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from infinite_beam.cosim.models import TrackModel, VehicleModel
from infinite_beam.exceptions import InputError
from infinite_beam.fmu.description import _range
from infinite_beam.fmu.parameters import (END_PARAMETERS, PARAMETERS, STEP_RTOL, STEP_ULPS, internal_steps,
                                          validated)
from infinite_beam.fmu.port import PortModel

pytest.importorskip("pythonfmu")
TABLES = {"point": PARAMETERS, "end": END_PARAMETERS, "vehicle": VehicleModel.PARAMETERS,
          "track": TrackModel.PARAMETERS}


@pytest.mark.parametrize("kind", sorted(TABLES))
def test_declared_ranges_are_exactly_the_accepted_ones(kind):
    # FMI min/max are inclusive: the declared bounds are accepted, the next double outside refused
    table = TABLES[kind]
    defaults = {n: spec[1] for n, spec in table.items()}
    for name, (typ, _, _, _, rng) in table.items():
        if typ != "Real":
            continue
        for key, outward in (("min", -math.inf), ("max", math.inf)):
            bound = _range(name, table).get(key)
            if bound is None:
                continue
            v = float(bound)
            validated({**defaults, name: v}, table)  # accepted
            with pytest.raises(ValueError):
                validated({**defaults, name: math.nextafter(v, outward)}, table)


def _fmpy_times(t0, dt, n):
    """Communication points and steps as fmpy's simulate_fmu computes them (t_k = t0 + k dt, step t_{k+1} - t_k)."""
    t = t0 + dt * np.arange(n + 1)
    return t[:-1], np.diff(t)


@pytest.mark.parametrize("t0", [1.0000001, 3.7, 3600.0])
def test_any_start_time_steps_like_t0_zero(t0):
    # the step check is relative to the time value: every fmpy step is taken, and the port equals
    # its own t0 = 0 run bit for bit (the dynamics do not depend on t0)
    runs = []
    for start in (0.0, t0):
        port = PortModel("admittance")
        port.initialize(start)
        ts, dts = _fmpy_times(start, 2e-7, 400)
        out = []
        for i, (t, dt) in enumerate(zip(ts, dts)):
            port.inputs["F"] = float(np.sin(0.05 * i)) * 1e3
            port.do_step(float(t), float(dt))
            out.append(port.outputs["w"])
        runs.append(out)
    assert runs[0] == runs[1]


def test_step_tolerance_after_1e7_steps_and_at_3600_s():
    h = 1e-7
    for t0 in (0.0, 3600.0):
        ts, dts = _fmpy_times(t0, h, 10)
        ts2, dts2 = _fmpy_times(t0 + 1e7 * h, 3 * h, 10)
        assert all(internal_steps(t, dt, h) == 1 for t, dt in zip(ts, dts))
        assert all(internal_steps(t, dt, h) == 3 for t, dt in zip(ts2, dts2))
    assert internal_steps(0.0, 1.5 * h, h) is None and internal_steps(3600.0, 0.5 * h, h) is None


def test_native_step_tolerance_constants_are_the_library_ones():
    # one source of truth: the fixed C sources define none of the library's settings, the generated
    # config.h carries them from the library
    import re

    from infinite_beam.fmu.native import FIXED_SOURCES, model_config, native_sources_dir
    from infinite_beam.fmu.parameters import TIME_TOL, build_boundaries
    from infinite_beam.fractional import N_BATCH, N_LOCAL

    names = {"IB_STEP_RTOL": STEP_RTOL, "IB_STEP_ULPS": STEP_ULPS, "IB_TIME_TOL": TIME_TOL,
             "IB_N_LOCAL": N_LOCAL, "IB_N_BATCH": N_BATCH}
    for f in {f for files in FIXED_SOURCES.values() for f in files}:
        fixed = (native_sources_dir() / f).read_text()
        assert not set(re.findall(r"#define (IB_\w+)", fixed)) & set(names), f
    port = PortModel("admittance")
    port.set_parameter("model", 2)  # Euler-Bernoulli: the fast history's sizes are used
    p = port.validated()
    config, _ = model_config(p, "admittance", build_boundaries(p, "admittance"))
    defined = {k: float(v) for k, v in re.findall(r"#define (IB_\w+) (\S+)", config) if k in names}
    assert defined == names


def test_port_state_with_nan_is_refused_and_changes_nothing():
    port = PortModel("admittance")
    port.initialize(0.0)
    port.inputs["F"] = 10.0
    port.do_step(0.0, port.h)
    good = port.get_state()
    blob = PortModel.to_bytes(good).decode()
    for crafted in (blob.replace(f'"energy": {good["energy"]!r}', '"energy": NaN'),
                    blob.replace(f'"w": {good["outputs"]["w"]!r}', '"w": Infinity')):
        assert crafted != blob
        with pytest.raises(InputError):
            PortModel.from_bytes(crafted.encode())
    for key, sub, value in (("energy", None, float("nan")), ("outputs", "w", float("inf")),
                            ("inputs", "F", "abc")):
        st = PortModel.from_bytes(blob.encode())
        if sub is None:
            st[key] = value
        else:
            st[key][sub] = value
        with pytest.raises(InputError):
            port.set_state(st)
        assert port.get_state() == good


def test_component_states_before_initialisation_and_crafted_ones():
    for cls in (VehicleModel, TrackModel):
        m = cls()
        st = m.get_state()  # before initialisation: was an AttributeError (fmi2Fatal, then a host crash)
        assert st["ready"] is False
        m.set_state(st)
        bad = {**st, "inputs": {**st["inputs"], next(iter(st["inputs"])): "abc"}}
        with pytest.raises(InputError):
            m.set_state(bad)
        bad = {**st, "outputs": {**st["outputs"], next(iter(st["outputs"])): float("nan")}}
        with pytest.raises(InputError):
            m.set_state(bad)
        assert m.get_state() == st


@pytest.fixture(scope="module")
def components(tmp_path_factory):
    from infinite_beam.fmu.build import build_fmu

    d = tmp_path_factory.mktemp("components")
    return {k: build_fmu(k, d) for k in ("vehicle", "track", "end")}


def test_component_descriptions_declare_units_steps_and_no_feedthrough(components):
    from fmpy import read_model_description

    for kind in ("vehicle", "track"):
        md = read_model_description(str(components[kind]))
        assert md.coSimulation.canHandleVariableCommunicationStepSize is False
        table = {**TABLES[kind]}
        for v in md.modelVariables:
            if v.type != "Real":
                continue
            unit = table[v.name][2] if v.name in table else None
            if unit in ("-", "N/m^1.5"):
                continue  # dimensionless; k_H's exponent is not an integer (the description says it)
            assert v.unit is not None, (kind, v.name)
        assert md.outputs and all(u.dependencies == [] for u in md.outputs), kind
    md = read_model_description(str(components["end"]))
    assert {v.name: v for v in md.modelVariables}["c"].unit == "N s/m^2"


def test_state_calls_before_initialisation_do_not_crash_a_host(components, tmp_path):
    # in fresh processes, as a host would: get/serialise/deserialise/set/free state before
    # initialisation, then initialise and step (was fmi2Fatal, then a segfault at the next call), and
    # then exit as a user's script does. Before the exit guard (fmu.exit_guard) pythonfmu 0.7 double-
    # freed its interpreter state at exit: SIGABRT in 2 of 20 runs of this script, and in 2 of 5 here
    # (tests/benchmarks/pythonfmu_exit.py measures the rates); each guarded binary is reported.
    script = textwrap.dedent(f"""
        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave

        from infinite_beam.fmu.validation import unzipped
        for path in {[str(components['vehicle']), str(components['track'])]!r}:
            md = read_model_description(path)
            s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(path), modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName="x")
            s.instantiate()
            st = s.getFMUstate()
            blob = s.serializeFMUstate(st)
            s.setFMUstate(s.deSerializeFMUstate(blob))
            s.freeFMUstate(st)
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.exitInitializationMode()
            s.terminate()
            s.freeInstance()
        from infinite_beam.fmu import exit_guard
        print("OK", len(exit_guard._GUARDED), flush=True)
    """)
    for _ in range(4):
        r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
        assert r.returncode == 0 and "OK 2" in r.stdout, (r.returncode, r.stdout[-500:], r.stderr[-2000:])


def test_native_fmu_at_any_start_time_equals_its_t0_zero_run(tmp_path):
    # fmpy's communication points at t0 = 3600 s: 1e-7 s steps off by up to ~1e-12 s (was: 652 of
    # 1000 Discarded); every step is taken and the outputs equal the t0 = 0 run bit for bit
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.fmu.validation import open_slave

    path = build_native_fmu("admittance", tmp_path / "n.fmu", params={"b": 0.0, "k": 5e8})
    runs = []
    for t0 in (0.0, 3600.0):
        s, vr = open_slave(path, name=f"t{t0:g}", start_time=t0)
        ts, dts = _fmpy_times(t0, 1e-7, 1000)
        out = []
        for i, (t, dt) in enumerate(zip(ts, dts)):
            s.setReal([vr["F"]], [float(np.sin(0.05 * i)) * 1e3])
            s.doStep(float(t), float(dt))  # fmpy raises on anything but fmi2OK
            out.append(s.getReal([vr["w"]])[0])
        s.terminate()
        s.freeInstance()
        runs.append(out)
    assert runs[0] == runs[1]


@pytest.mark.parametrize("caus", ["impedance", "admittance"])
@pytest.mark.parametrize("m", [1, 2, 10])
def test_native_directional_derivatives_are_those_of_the_step_taken(caus, m, tmp_path_factory):
    # d(outputs after doStep)/d(inputs), checked by finite differences of real steps of m internal
    # steps (was: the one-step Jacobian for any step, off by 2x at 2h for Timoshenko)
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.fmu.validation import open_slave
    from infinite_beam.fmu.parameters import VARIABLES

    path = build_native_fmu(caus, tmp_path_factory.mktemp("dd") / "n.fmu", params={"b": 0.0, "k": 5e8})
    s, vr = open_slave(path, name="dd")
    ins, outs = VARIABLES[caus]
    h = 1e-7
    amp = {"impedance": 1e-6, "admittance": 1e3}[caus]
    t = 0.0
    for i in range(30):
        s.setReal([vr[k] for k in ins], [amp * np.sin(0.1 * i + j) for j in range(len(ins))])
        s.doStep(t, m * h)
        t += m * h
    st = s.getFMUstate()
    base = [amp * np.sin(3.0 + j) for j in range(len(ins))]
    for j, name in enumerate(ins):
        d = amp * 1e-3
        got = []
        for sign in (1.0, -1.0):
            s.setFMUstate(st)
            u = list(base)
            u[j] += sign * d
            s.setReal([vr[k] for k in ins], u)
            s.doStep(t, m * h)
            got.append(np.array(s.getReal([vr[k] for k in outs])))
        fd = (got[0] - got[1]) / (2 * d)
        s.setFMUstate(st)
        s.setReal([vr[k] for k in ins], base)
        dd = np.array(s.getDirectionalDerivative([vr[k] for k in outs], [vr[name]], [1.0]))
        scale = np.maximum(np.abs(fd), 1e-300)
        assert np.all(np.abs(dd - fd) <= 1e-6 * scale + 1e-12 * np.max(np.abs(fd))), (name, dd, fd)
    s.terminate()
    s.freeInstance()


def test_native_euler_bernoulli_is_the_library_bit_for_bit_over_150000_steps(tmp_path):
    # the default rail (b > 0: fractional history and rational part), force and moment: the
    # library sums the rational predictor left to right, as the C loops (with BLAS gemv/dot the two
    # parted at step 138 663, 2e-11 after 3e5 steps, measured)
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.fmu.validation import open_slave

    path = build_native_fmu("admittance", tmp_path / "eb.fmu", params={"model": 2})
    s, vr = open_slave(path, name="eb")
    port = PortModel("admittance")
    port.set_parameter("model", 2)
    port.initialize(0.0)
    h, n = port.h, 150_000
    A, B = np.empty((n, 2)), np.empty((n, 2))
    for i in range(n):
        F = float(np.sin(1e-4 * i)) * 1e3
        s.setReal([vr["F"], vr["M"]], [F, 0.1 * F])
        port.inputs.update(F=F, M=0.1 * F)
        s.doStep(i * h, h)
        port.do_step(i * h, h)
        A[i] = s.getReal([vr["w"], vr["phi"]])
        B[i] = port.outputs["w"], port.outputs["phi"]
    s.terminate()
    s.freeInstance()
    assert np.array_equal(A, B)


def test_fmutool_finds_nothing_in_the_components(components):
    from fmu_helpers import fmutool_check

    for path in components.values():
        assert fmutool_check(path) == "", path


def test_native_fmu_refuses_huge_states_and_inputs_and_recovers(tmp_path):
    # a crafted state of finite but huge numbers (was: accepted, then inf with fmi2OK) is fmi2Error at
    # deserialisation; an input so large that the step overflows is fmi2Error, and a restored state
    # steps on exactly as before
    import struct

    from fmpy.fmi1 import FMICallException

    from fmu_helpers import Slave
    from infinite_beam.fmu.native import build_native_fmu

    path = build_native_fmu("impedance", tmp_path / "n.fmu", params={"b": 0.0, "k": 5e8})
    s = Slave(path, name="huge")
    h = 1e-7
    for i in range(20):
        s.set(w=1e-6 * np.sin(0.1 * i), v=1e-4 * np.cos(0.1 * i))
        s.s.doStep(i * h, h)
    st = s.s.getFMUstate()
    blob = bytes(s.s.serializeFMUstate(st))
    # the record after its 24-byte header starts with the force DOF's rational state z[0] (ib_state)
    z0 = struct.unpack_from("d", blob, 24)[0]
    assert z0 != 0.0 and np.isfinite(z0)
    crafted = blob[:24] + struct.pack("d", 1e300) + blob[32:]
    with pytest.raises(FMICallException) as exc:
        s.s.deSerializeFMUstate(crafted)
    assert exc.value.status == 3 and any("too large" in m for _, m in s.log)
    ref = []
    for i in range(20, 25):
        s.set(w=1e-6, v=0.0)
        s.s.doStep(i * h, h)
        ref.append(s.get("F", "energy"))
    s.s.setFMUstate(st)
    s.set(w=1e300, v=1e300)
    with pytest.raises(FMICallException) as exc:
        s.s.doStep(20 * h, h)
    assert exc.value.status == 3 and any("no longer finite" in m for _, m in s.log)
    s.s.setFMUstate(st)  # ends the error
    again = []
    for i in range(20, 25):
        s.set(w=1e-6, v=0.0)
        s.s.doStep(i * h, h)
        again.append(s.get("F", "energy"))
    assert again == ref
    s.s.freeFMUstate(st)
    s.s.terminate()
    s.s.freeInstance()
