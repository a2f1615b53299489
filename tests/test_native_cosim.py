"""The co-simulation as native FMUs (docs/cosimulation.md, "Native FMUs"; fmu/native/track.c, vehicle.c):
the native track and vehicle against the library's components they are exported from, step by step;
the four native FMUs (vehicle, track, two ends) in fmpy, libcosim and the project's C master against
the monolithic solver; the component FMUs in a C host without Python, under valgrind, as FMI 3.0 and
as win64 binaries under Wine. The reference of every comparison is the library: the components
(``cosim.models``) and the monolithic solver (``vehicle_track.simulate``), which tests/test_cosim.py and
tests/test_vehicle_track.py check against their own yardsticks."""
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmu_helpers import Slave, no_python_env, unpack
from infinite_beam.cli import main
from infinite_beam.cosim.system import (build_system_fmus, component_parameters, connections, cosimulate,
                                        library_components, run_c_system, write_c_system)
from infinite_beam.fmu.native import WIN64_CC, build_native_fmu, compile_c_host
from infinite_beam.vehicle_track.case import Case

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "vehicle_track.toml"
# one worker builds this module's FMUs (pytest-xdist, --dist loadgroup in pyproject.toml)
pytestmark = pytest.mark.xdist_group("native-cosim")


@pytest.fixture(scope="module")
def example():
    return component_parameters(Case.load(EXAMPLE))


@pytest.fixture(scope="module")
def system(example, tmp_path_factory):
    """The example's four native FMUs (FMI 2.0; linux64, and win64 where the cross compiler is)."""
    d = tmp_path_factory.mktemp("native-cosim")
    return d, build_system_fmus(d / "fmus", example, native=True)


def test_native_track_and_vehicle_equal_the_library_components(example, system):
    # two systems under the in-process Jacobi master (cosim.system.run_in_process): the library's four
    # components, and the same with the native track and vehicle in place of theirs (the ends the
    # library's in both). Driven open loop, with the library track's inputs, the native track would not
    # do: the lagged super-element feeds each end's force back through the track's own end motion.
    _, fmus = system
    lib, mixed = library_components(example), library_components(example)
    native = {c: Slave(fmus[c], name=f"eq-{c}") for c in ("track", "vehicle")}
    h, n = example["track"]["h"], int(round(example.t_end / example["track"]["h"]))
    peak = {c: {o: 0.0 for o in lib[c].outputs} for c in native}
    diff = {c: {o: 0.0 for o in lib[c].outputs} for c in native}
    for k in range(n):
        for comp in (*lib.values(), mixed["left"], mixed["right"]):
            comp.do_step(k * h, h)
        for c, s in native.items():
            s.set(**mixed[c].inputs)
            s.s.doStep(k * h, h)
            mixed[c].outputs.update(zip(mixed[c].outputs, s.get(*mixed[c].outputs)))
            for o, v in lib[c].outputs.items():
                peak[c][o] = max(peak[c][o], abs(v))
                diff[c][o] = max(diff[c][o], abs(mixed[c].outputs[o] - v))
        for comps in (lib, mixed):
            for a, x, b, y in connections():
                comps[b].inputs[y] = comps[a].outputs[x]
    worst = {c: max(diff[c][o] / peak[c][o] for o in diff[c] if peak[c][o] > 0) for c in native}
    # measured 2.5e-11 (track) and 2.6e-11 (vehicle) of each output's peak, the worst over the 8600 steps:
    # rounding (the Woodbury identity for the ends' K instead of refactoring, the kernel's Chebyshev sum in
    # another order) carried around the loop, as the co-simulation's 1.1e-11 from the monolithic solver
    assert worst["track"] <= 1e-10 and worst["vehicle"] <= 1e-10, worst
    assert peak["track"]["F_1"] > 5e4  # (a run with contact: the bogie's static load and the joint's P1/P2)


def test_four_native_fmus_in_three_masters_equal_the_monolithic_solver(tmp_path):
    # the target: the example as four native FMUs in a C master (the project's), fmpy and libcosim
    # within 1e-10 of the monolithic solver; measured 1.5e-11 (C master and fmpy), 2.0e-11 (libcosim)
    pytest.importorskip("libcosimpy")
    res = cosimulate(Case.load(EXAMPLE), tmp_path, masters=("c-host", "fmpy", "libcosim"), native=True, progress=None)
    for m in ("c-host", "fmpy", "libcosim"):
        assert res["errors"][m] <= 1e-10, (m, res["errors"][m])
    # the C master ran as a process of its own, without Python (host_command strips the variables)
    assert (tmp_path / "c-host" / "system.txt").is_file() and res["seconds"]["c-host"] > 0
    names = sorted(p.name for p in (tmp_path / "fmus").glob("*.fmu"))
    assert names == ["InfiniteBeamEndImpedanceNative_left.fmu", "InfiniteBeamEndImpedanceNative_right.fmu",
                     "InfiniteBeamTrackNative.fmu", "InfiniteBeamVehicleNative.fmu"]


# a short case: continuous Kelvin bed, 1 mm cosine dip, step 1e-4 s (tests/test_cosim.py's QUICK)
QUICK = {"support.kind": "continuous", "support.b": 4e7, "support.c": 1e5, "irregularity.kind": "cosine-dip",
         "irregularity.depth": 1e-3, "irregularity.length": 0.5, "run.dt": 1e-4, "run.ramp": 0.1,
         "run.settle": 0.05, "run.after": 0.02, "section.element_size": 0.1, "run.snapshots": 0}


@pytest.mark.parametrize("vehicle", ["wheel", "bogie"])
def test_native_system_on_the_euler_bernoulli_rail(vehicle, tmp_path):
    # the other rail model (its elements, and the native Euler-Bernoulli ends with their fractional
    # histories), one wheel or a bogie, over a cosine dip: the C master against the monolithic solver;
    # measured 5.8e-13 (wheel) and 5.3e-12 (bogie), as the library's own components in process
    case = Case({}).with_({**QUICK, "rail.model": "euler-bernoulli", "vehicle.kind": vehicle})
    res = cosimulate(case, tmp_path, masters=("c-host",), native=True, progress=None)
    assert res["errors"]["c-host"] <= 1e-10


def test_the_c_master_refuses_pythonfmu_and_needs_native():
    from infinite_beam.cosim.system import check_masters
    from infinite_beam.exceptions import ParameterError

    with pytest.raises(ParameterError, match="c-host .* runs native FMUs: add --native"):
        check_masters(["c-host"])
    assert check_masters(["c-host"], native=True) == ["c-host"]


def test_component_fmus_have_no_python_and_run_valgrind_clean(example, system, tmp_path):
    d, fmus = system
    for c in ("track", "vehicle"):
        with zipfile.ZipFile(fmus[c]) as z:
            so = [n for n in z.namelist() if n.endswith(".so")]
            z.extract(so[0], tmp_path / c)
        syms = subprocess.run(["nm", "-D", "--undefined-only", str(tmp_path / c / so[0])], capture_output=True,
                              text=True).stdout
        assert "Py" not in syms and "libpython" not in syms, syms
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed (.ci/run installs it)")
    short = example.__class__({**example.components}, 200 * example["track"]["h"], example.case)
    path = write_c_system(short, fmus, tmp_path / "sys")
    host = compile_c_host(tmp_path / "fmu_host")
    r = subprocess.run(["valgrind", "--error-exitcode=9", "--leak-check=full", "--errors-for-leak-kinds=definite",
                        str(host), "system", str(path), str(tmp_path / "out.csv")], capture_output=True, text=True,
                       env=no_python_env(), timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    assert np.loadtxt(tmp_path / "out.csv", delimiter=",").shape == (200, 3)


def test_native_track_refuses_what_it_cannot_step(tmp_path):
    # a wheel leaving the section, a step other than h: fmi2Discard with the reason, the state unchanged
    from fmpy.fmi1 import FMICallException

    case = Case({}).with_({"support.kind": "continuous", "irregularity.kind": "none", "run.dt": 1e-4,
                           "section.element_size": 0.1})
    p = dict(component_parameters(case)["track"])
    p.update(x0=p["length"] - 1.25 - 4e-3, speed=40.0)  # wheel 1 leaves after 1e-4 s
    fmu = build_native_fmu("component", tmp_path / "t.fmu", kind="track", params=p, platforms=["linux64"])
    s = Slave(fmu, name="refuse")
    h = p["h"]
    with pytest.raises(FMICallException):
        s.s.doStep(0.0, 2 * h)
    assert any("must equal the internal step h = 0.0001 s" in m for _, m in s.log)
    s.set(z00_1=1e-4, z00_2=1e-4)
    s.s.doStep(0.0, h)
    before = s.get("F_1", "w_1", "left_w")
    state = bytes(s.s.serializeFMUstate(s.s.getFMUstate()))
    with pytest.raises(FMICallException):
        s.s.doStep(h, h)
    assert any("wheel 1 leaves the section" in m and "(the state is unchanged)" in m for _, m in s.log)
    assert s.get("F_1", "w_1", "left_w") == before
    assert bytes(s.s.serializeFMUstate(s.s.getFMUstate())) == state
    with pytest.raises(FMICallException):  # parameters are baked in
        s.s.setReal([s.vr["speed"]], [10.0])
    assert any("parameter speed" in m and "is fixed at 40" in m for _, m in s.log)


def test_a_compression_no_force_holds_is_refused(system):
    # a finite predictor so large that the Hertz force overflows (1e300 m into the rail) used to "converge"
    # to no force at all, in the library and in the native track alike; both refuse it now, and the
    # native track keeps its state
    from fmpy.fmi1 import FMICallException

    from infinite_beam.vehicle_track.solver import ContactSolveError, hertz_forces

    for d0 in ([1e300, 1e300], [1e300]):
        with pytest.raises(ContactSolveError, match=r"contact compression \[m\] must be finite and its Hertz force"):
            hertz_forces(np.array(d0), 1e-9 * np.eye(len(d0)), np.full(len(d0), 9.4e10), np.zeros(len(d0)))
    _, fmus = system
    s = Slave(fmus["track"], name="overflow")
    s.set(z00_1=1e-4, z00_2=1e-4)
    s.s.doStep(0.0, 5e-5)
    before = s.get("F_1", "F_2", "left_w")
    s.set(z00_1=1e300, z00_2=1e300)
    with pytest.raises(FMICallException):
        s.s.doStep(5e-5, 5e-5)
    assert any("its Hertz force representable" in m and "(the state is unchanged)" in m for _, m in s.log)
    assert s.get("F_1", "F_2", "left_w") == before and before[0] > 0
    s.set(z00_1=1e-4, z00_2=1e-4)
    s.s.doStep(5e-5, 5e-5)  # and steps on


def _drive(path, inputs, n, h):
    s = Slave(path, name=f"drive-{Path(path).stem}")
    outs = [v.name for v in s.md.modelVariables if v.causality == "output"]
    rows = []
    for k in range(n):
        s.set(**{name: a * np.sin(0.01 * k + j) ** 2 for j, (name, a) in enumerate(inputs.items())})
        s.s.doStep(k * h, h)
        rows.append(s.get(*outs))
    return np.array(rows)


@pytest.mark.parametrize("kind, inputs", [("track", {"z00_1": 2e-4, "z00_2": 2e-4}),
                                          ("vehicle", {"F_1": 6e4, "F_2": 6e4})])
def test_fmi3_components_equal_fmi2_bit_for_bit(example, system, tmp_path, kind, inputs):
    _, fmus = system
    f3 = build_native_fmu("component", tmp_path / f"{kind}3.fmu", kind=kind, params=example[kind], fmi=3,
                          platforms=["linux64"])
    h = example["track"]["h"]
    a, b = _drive(fmus[kind], inputs, 400, h), _drive(f3, inputs, 400, h)
    assert np.array_equal(a, b) and np.max(np.abs(a)) > 0


def test_win64_system_under_wine_equals_linux64(example, system, tmp_path):
    # the four win64 DLLs in a win64 build of the C master under Wine, against the linux64 run
    if shutil.which(WIN64_CC) is None or shutil.which("wine") is None:
        pytest.fail("the MinGW-w64 cross compiler and Wine are needed (.ci/run installs them)")
    _, fmus = system
    short = example.__class__({**example.components}, 2000 * example["track"]["h"], example.case)
    lin = run_c_system(write_c_system(short, fmus, tmp_path / "lin"))
    host = compile_c_host(tmp_path / "fmu_host.exe", target="win64")
    win = run_c_system(write_c_system(short, fmus, tmp_path / "win"), host=host)
    # measured 1.2e-11 of the peak over 2000 steps (1.5e-14 over the first 400): the same C code, but the C
    # libraries' pow and cos (the Hertz law, the vehicle's ramp) differ in the last bit, and the coupled
    # system carries rounding as the co-simulation does (the point and end FMUs, which call neither in a
    # step, are bit for bit equal: test_native_win64.py)
    assert np.max(np.abs(win["F_1"] - lin["F_1"])) <= 1e-10 * np.max(np.abs(lin["F_1"]))
    assert np.max(np.abs(lin["F_1"])) > 1e4


def test_build_fmu_cli_builds_the_case_components(tmp_path):
    for c in ("track", "vehicle"):
        out = tmp_path / f"{c}.fmu"
        assert main(["build-fmu", "--native", "--component", c, "--config", str(EXAMPLE), "--out", str(out)]) == 0
        s = Slave(out, name=f"cli-{c}")
        key = "speed" if c == "track" else "W_c"
        assert s.s.getReal([s.vr[key]])[0] == component_parameters(Case.load(EXAMPLE))[c][key]
    assert main(["build-fmu", "--native", "--component", "wheel", "--out", str(tmp_path / "w.fmu")]) == 2
    assert main(["build-fmu", "--component", "track", "--config", str(EXAMPLE), "--out", str(tmp_path / "p.fmu")]) == 2


def test_component_fmus_rebuild_from_their_sources(system, tmp_path):
    # a master on another platform compiles the FMU from its sources/ (SourceFiles); fmpy does it with CMake,
    # and the rebuilt binary gives the shipped one's numbers bit for bit (the track with a constant predictor
    # of its wheels, 0.2 mm into the rail: in contact)
    if shutil.which("cmake") is None:
        pytest.fail("cmake is needed to rebuild an FMU from its sources (apt-get install cmake)")
    from fmpy import simulate_fmu
    from fmpy.build import build_platform_binary

    _, fmus = system
    for c, inputs, out in (("vehicle", None, "z_1"), ("track", ("z00_1", "z00_2"), "F_1")):
        d, _, _ = unpack(fmus[c], tmp_path)
        shutil.rmtree(d / "binaries")
        (tmp_path / f"build-{c}").mkdir()
        build_platform_binary(d, build_dir=tmp_path / f"build-{c}")
        kw = {}
        if inputs:
            kw["input"] = np.array([(0.0, 2e-4, 2e-4), (1.0, 2e-4, 2e-4)],
                                   dtype=[("time", float)] + [(n, float) for n in inputs])
        a, b = simulate_fmu(str(fmus[c]), output=[out], **kw), simulate_fmu(str(d), output=[out], **kw)
        assert np.max(np.abs(a[out])) > 0 and np.array_equal(a[out], b[out]), c
