"""The FMI 3.0 variant of every native FMU kind (``build_native_fmu(..., fmi=3)``, ``build-fmu --native
--fmi 3``) as an FMI 3.0 master uses it (fmpy's FMU3Slave and simulate_fmu): valid, checked by
fmutool, and the same numbers as the FMI 2.0 FMU bit for bit (the issue's target) under the same inputs
and communication steps; the FMI 3.0 semantics (Discard and retry, rollback, garbled blobs, fixed
parameters, directional and adjoint derivatives against finite differences, the independent variable).

Reference values: the FMI 2.0 native FMU of the same parameters (itself equal to the library, tests/
test_native_fmu.py, test_native_end_fmu.py); finite differences of real steps."""
import shutil

import numpy as np
import pytest

pytest.importorskip("fmpy")

from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.fmi3 import FMU3Slave  # noqa: E402

from fmu_helpers import fmutool_check  # noqa: E402
from infinite_beam.fmu.native import build_native_fmu  # noqa: E402
from infinite_beam.fmu.validation import unzipped  # noqa: E402

pytestmark = [pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler: the native FMU is compiled at build"),
              pytest.mark.xdist_group("fmi3")]

END = {"c": 1e4, "h": 1e-6, "order": 8}
#: kind -> (build arguments, internal step h [s], input amplitudes)
KINDS = {
    "point admittance": (dict(causality="admittance", params={"b": 0.0, "k": 5e8, "order": 8}), 1e-7,
                         {"F": 1e3, "M": 10.0}),
    "point impedance": (dict(causality="impedance", params={"model": 2, "k": 5e8, "order": 8}), 1e-7,
                        {"w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}),
    "end admittance": (dict(causality="admittance", kind="end", params={**END, "k": 1e6}), 1e-6,
                       {"F": 1e3, "M": 10.0}),
    "end impedance": (dict(causality="impedance", kind="end", params=END), 1e-6,
                      {"w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}),
    "EB end admittance": (dict(causality="admittance", kind="end", params={**END, "model": 2, "k": 1e6}), 1e-6,
                          {"F": 1e3, "M": 10.0}),
    "EB end impedance": (dict(causality="impedance", kind="end", params={**END, "model": 2}), 1e-6,
                         {"w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}),
}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmi3")
    out = {}
    for i, (name, (kw, _, _)) in enumerate(KINDS.items()):
        out[name] = {v: build_native_fmu(out=d / f"{i}_{v}.fmu", fmi=v, **kw) for v in (2, 3)}
    return out


def _slave(path, name="x", t0=0.0):
    md = read_model_description(str(path))
    cls = FMU3Slave if md.fmiVersion == "3.0" else FMU2Slave
    s = cls(guid=md.guid, unzipDirectory=unzipped(path), modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name)
    s.instantiate()
    if md.fmiVersion == "3.0":
        s.enterInitializationMode(startTime=t0)
    else:
        s.setupExperiment(startTime=t0)
        s.enterInitializationMode()
    s.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.name for v in md.modelVariables if v.causality == "output" and not v.dimensions]
    return s, md, vr, outs


def _drive(path, amps, h, n=400, t0=0.3):
    """Inputs sin-shaped, communication steps of 1, 2, 3 h from t0; the outputs after each step."""
    s, md, vr, outs = _slave(path, t0=t0)
    three = md.fmiVersion == "3.0"
    get = s.getFloat64 if three else s.getReal
    set_ = s.setFloat64 if three else s.setReal
    t, rows = t0, []
    for i in range(n):
        m = 1 + i % 3
        set_([vr[k] for k in amps], [a * np.sin(0.05 * i + j) for j, (k, a) in enumerate(amps.items())])
        s.doStep(t, m * h)
        t = t0 + sum(1 + k % 3 for k in range(i + 1)) * h
        rows.append(get([vr[o] for o in outs]))
    s.terminate()
    s.freeInstance()
    return outs, np.array(rows)


@pytest.mark.parametrize("name", list(KINDS))
def test_fmi3_is_valid_checked_and_carries_both_platforms_and_its_build_description(name, built, tmp_path):
    from fmpy.validation import validate_fmu
    import zipfile

    path = built[name][3]
    assert validate_fmu(str(path)) == []
    assert fmutool_check(path) == "", name
    files = set(zipfile.ZipFile(path).namelist())
    ident = read_model_description(str(path)).coSimulation.modelIdentifier
    assert {f"binaries/x86_64-linux/{ident}.so", "sources/buildDescription.xml", "sources/fmi3.c"} <= files
    if shutil.which("x86_64-w64-mingw32-gcc"):
        assert f"binaries/x86_64-windows/{ident}.dll" in files
    md = read_model_description(str(path))
    assert float(md.coSimulation.fixedInternalStepSize) == KINDS[name][1]
    assert all(u.dependencies == [] for u in md.outputs)


@pytest.mark.parametrize("name", list(KINDS))
def test_fmi3_equals_fmi2_bit_for_bit(name, built):
    _, h, amps = KINDS[name]
    outs2, a = _drive(built[name][2], amps, h)
    outs3, b = _drive(built[name][3], amps, h)
    assert outs2 == outs3 and np.max(np.abs(a)) > 0
    assert np.array_equal(a, b)


def test_fmi3_simulate_fmu_defaults_run_to_the_stop_time(built):
    for name in KINDS:
        r3 = simulate_fmu(str(built[name][3]))
        r2 = simulate_fmu(str(built[name][2]))
        assert r3["time"][-1] == pytest.approx(r2["time"][-1]) and np.array_equal(r3["time"], r2["time"])


@pytest.mark.parametrize("name", ["end impedance", "EB end admittance"])
def test_fmi3_end_ports_as_arrays(name, built):
    # the 2 x 2 port quantities as FMI 3.0 arrays beside the scalars (fmu.parameters.END_ARRAYS): the arrays
    # read what the scalars hold, setting an input array sets its scalars, and the derivatives over arrays are
    # those over their elements (reference: the same FMU's scalar variables)
    from infinite_beam.fmu.parameters import END_ARRAYS

    causality = KINDS[name][0]["causality"]
    s, md, vr, _ = _slave(built[name][3], name=f"arr-{name}")
    dims = {v.name: [int(d.start) for d in v.dimensions] for v in md.modelVariables if v.dimensions}
    assert dims == {k: list(d) for k, (_, d, _) in END_ARRAYS[causality].items()}
    h = KINDS[name][1]
    ins = [k for k, (el, _, _) in END_ARRAYS[causality].items() if el[0] in KINDS[name][2]]
    for i in range(30):
        values = [1e-3 * np.sin(0.2 * i + j) for j in range(2 * len(ins))]
        s.setFloat64([vr[k] for k in ins], values)
        assert s.getFloat64([vr[e] for k in ins for e in END_ARRAYS[causality][k][0]]) == values
        s.doStep(i * h, h)
    for k, (elements, _, _) in END_ARRAYS[causality].items():
        assert s.getFloat64([vr[k]], len(elements)) == s.getFloat64([vr[e] for e in elements]), k
    outs = [k for k in END_ARRAYS[causality] if k not in ins]
    n_out = sum(len(END_ARRAYS[causality][k][0]) for k in outs)
    scal_out = [e for k in outs for e in END_ARRAYS[causality][k][0]]
    scal_in = [e for k in ins for e in END_ARRAYS[causality][k][0]]
    seed = [1.0, -2.0] + [0.0] * (len(scal_in) - 2)
    dd = s.getDirectionalDerivative([vr[k] for k in outs], [vr[k] for k in ins], seed, n_out)
    assert dd == s.getDirectionalDerivative([vr[e] for e in scal_out], [vr[e] for e in scal_in], seed, n_out)
    assert np.max(np.abs(dd)) > 0
    with pytest.raises(FMICallException):  # 3 values for an array of 4
        s.getFloat64([vr[outs[0]]], len(END_ARRAYS[causality][outs[0]][0]) + 1)


def test_fmi3_semantics(built):
    path = built["point admittance"][3]
    h = KINDS["point admittance"][1]
    s, md, vr, outs = _slave(path)
    F, w = vr["F"], vr["w"]
    for i in range(5):
        s.setFloat64([F], [1e3 * np.sin(i)])
        s.doStep(i * h, h)
    # the independent variable: the time of the last communication point
    assert s.getFloat64([vr["time"]]) == [pytest.approx(5 * h, rel=1e-12)]
    # a step that is no multiple of h: fmi3Discard, and the retry equals a clean run
    st = s.getFMUState()
    with pytest.raises(FMICallException) as e:
        s.doStep(5 * h, 1.5 * h)
    assert e.value.status == 2
    s.setFloat64([F], [7.0])
    s.doStep(5 * h, 2 * h)
    after = s.getFloat64([w])
    s.setFMUState(st)
    s.setFloat64([F], [7.0])
    s.doStep(5 * h, 2 * h)
    assert s.getFloat64([w]) == after
    # serialise / deserialise, and a garbled blob refused with fmi3Error, the state kept
    blob = s.serializeFMUState(st)
    s.setFMUState(s.deserializeFMUState(blob))
    with pytest.raises(FMICallException) as e:
        s.deserializeFMUState(b"\x00garbage" * 8)
    assert e.value.status == 3
    s.setFloat64([F], [7.0])
    s.doStep(5 * h, 2 * h)
    assert s.getFloat64([w]) == after
    # a fixed parameter: the baked value is accepted, another is fmi3Error
    E = md.modelVariables[[v.name for v in md.modelVariables].index("E")]
    s.setFloat64([vr["E"]], [float(E.start)])
    with pytest.raises(FMICallException) as e:
        s.setFloat64([vr["E"]], [1.0])
    assert e.value.status == 3
    # directional and adjoint derivatives of a step of 2 h (the last one) against finite differences
    s.setFMUState(st)
    s.doStep(5 * h, 2 * h)
    st2 = s.getFMUState()
    ys = []
    for dF in (0.0, 1.0):
        s.setFMUState(st2)
        s.setFloat64([F], [100.0 + dF])
        s.doStep(7 * h, 2 * h)
        ys.append(np.array(s.getFloat64([vr[o] for o in outs])))
    s.setFMUState(st2)
    s.setFloat64([F], [100.0])
    dd = np.array(s.getDirectionalDerivative([vr[o] for o in outs], [F], [1.0]))
    fd = ys[1] - ys[0]
    lin = [i for i, o in enumerate(outs) if o != "energy"]  # energy is quadratic in F
    assert np.allclose(dd[lin], fd[lin], rtol=1e-6, atol=1e-12 * np.max(np.abs(fd)))
    adj = s.getAdjointDerivative([w], [F], [1.0])
    assert adj[0] == pytest.approx(dd[outs.index("w")], rel=1e-12)
    s.terminate()
    s.freeInstance()


def test_fmi3_wrong_token_is_refused(built):
    path = built["point admittance"][3]
    md = read_model_description(str(path))
    s = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped(path),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")
    with pytest.raises(Exception):
        s.instantiate()


def test_cli_builds_fmi3_and_refuses_it_without_native(tmp_path, capsys):
    from fmpy.validation import validate_fmu

    from infinite_beam.cli import main

    out = tmp_path / "cli3.fmu"
    assert main(["build-fmu", "--native", "--fmi", "3", "--out", str(out)]) == 0
    assert read_model_description(str(out)).fmiVersion == "3.0" and validate_fmu(str(out)) == []
    assert main(["build-fmu", "--fmi", "3", "--out", str(tmp_path / "p.fmu")]) == 2
    assert "only --native FMUs are built for FMI 3.0" in capsys.readouterr().err
