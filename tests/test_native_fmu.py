"""The native FMU as outside masters use it: a C host without Python, fmpy with
its defaults, libcosim, valgrind; and native == library.

Reference values: the exact yardstick (``exact_response``) and the library's
own boundary objects (``fmu_port.PortModel`` with the same parameters)."""
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

from fmpy import read_model_description  # noqa: E402
from fmu_helpers import drive_with_library, no_python_env, unpack  # noqa: E402

from infinite_beam import exact_response, rectangular_pulse, relative_l2_error, uic60  # noqa: E402
from infinite_beam import cases  # noqa: E402
from infinite_beam.cli import main as cli_main  # noqa: E402
from infinite_beam.fmu.port import PortModel  # noqa: E402
from infinite_beam.fmu.validation import open_slave  # noqa: E402
from infinite_beam.fmu.native import build_native_fmu, compile_c_host, run_in_c_host  # noqa: E402

FIG5 = cases.FIG5.fmu_parameters()  # the paper's Fig. 5 / Fig. 6 systems as FMU parameters
FIG6 = cases.FIG6.fmu_parameters()
CC = shutil.which("cc") or shutil.which("gcc")
pytestmark = [pytest.mark.skipif(CC is None, reason="no C compiler: the native FMU is compiled at build time"),
              pytest.mark.xdist_group("native_fmus")]


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    d = tmp_path_factory.mktemp("native")
    out = {}
    for name, caus, params in (("fig5", "admittance", FIG5), ("fig6", "admittance", FIG6),
                               ("imp", "impedance", {"b": 0.0, "k": 5e8}),
                               ("imp_eb", "impedance", {"model": 2}), ("default", "admittance", {})):
        out[name] = build_native_fmu(caus, d / f"{name}.fmu", params=params)
    return out


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    return compile_c_host(tmp_path_factory.mktemp("host") / "fmu_host", cc=CC)


def test_model_description_declares_units_dependencies_and_fixed_parameters(native):
    from fmpy.validation import validate_fmu

    for path in native.values():
        assert validate_fmu(str(path)) == []
    md = read_model_description(str(native["imp"]))
    cs = md.coSimulation
    assert not cs.needsExecutionTool and cs.providesDirectionalDerivative and cs.canSerializeFMUstate
    v = {x.name: x for x in md.modelVariables}
    assert v["F"].unit == "N" and v["w"].unit == "m" and v["E"].unit == "Pa" and v["k_phi"].unit == "N m/rad"
    # FMI bounds are inclusive: nu < 0.5 is declared as the largest double below 0.5
    assert v["b"].variability == "fixed" and float(v["b"].start) == 0.0 and float(v["nu"].max) == np.nextafter(0.5, 0)
    # every output is computed by doStep: none changes between setReal and the next doStep (FMI: no
    # feedthrough at a communication point; was declared F <- w, v, which a master could not observe)
    assert md.outputs and all(not u.dependencies for u in md.outputs)
    md = read_model_description(str(native["fig5"]))
    assert all(not u.dependencies for u in md.outputs)  # admittance: no feedthrough
    assert float(md.defaultExperiment.stepSize) == 1e-7
    assert {u.name for u in md.unitDefinitions} >= {"N", "m", "rad", "J", "Pa"}
    # the C files a master compiles (the FMI shell, the model, the generated data), all in sources/
    listed = md.buildConfigurations[0].sourceFileSets[0].sourceFiles
    assert listed == ["fmi2.c", "port.c", "model_data.c"]
    with zipfile.ZipFile(native["fig5"]) as z:
        names = set(z.namelist())
    assert {f"sources/{f}" for f in listed + ["model.h", "port_types.h", "config.h"]} <= names


def test_c_host_without_python_runs_figs_5_and_6(native, host, tmp_path):
    # Fig. 5 / Fig. 6 in a C process with no Python variables; against the
    # yardstick (library: 3.1e-4 / 2.75e-4, README)
    beam = uic60(b=0.0)
    load = rectangular_pulse(1.0, 1e-6)
    for key, model, t_end, bound in (("fig5", "timoshenko", 4.5e-3, 1e-3), ("fig6", "euler-bernoulli", 5e-3, 1e-3)):
        rows = run_in_c_host(host, native[key], dt=1e-7, n_steps=int(round(t_end / 1e-7)))  # no PYTHON* variables
        w = np.concatenate([[0.0], rows[:, 1]])
        ref = exact_response(beam, load, model=model, spring=5e8, t_end=t_end, dt=1e-7)
        assert relative_l2_error(w[:ref.w.size], ref.w) < bound


def test_c_host_fmi_behaviour(native, host, tmp_path):
    # rollback before the first step, start time 0.25 s, NaN -> Discard and go
    # on, bad steps, serialised state into another instance, corrupt blobs,
    # fixed parameters, reset (the list is in fmu/native/fmu_host.c)
    for key in ("fig5", "fig6", "imp", "imp_eb"):
        d, ident, guid = unpack(native[key], tmp_path)
        r = subprocess.run([str(host), "check", str(d), ident, guid], capture_output=True, text=True,
                           env=no_python_env())
        assert r.returncode == 0 and "FAIL" not in r.stdout and r.stdout.count("ok ") >= 20, r.stdout + r.stderr


def test_c_host_threads(native, host, tmp_path):
    # four instances on four threads give what one gives alone, bit for bit
    d, ident, guid = unpack(native["fig6"], tmp_path)
    r = subprocess.run([str(host), "threads", str(d), ident, guid, "4"], capture_output=True, text=True,
                       env=no_python_env())
    assert r.returncode == 0 and r.stdout.count("ok") == 4, r.stdout


def test_valgrind_no_invalid_access_no_leak(native, host, tmp_path):
    vg = shutil.which("valgrind")
    if vg is None:
        pytest.skip("valgrind is not installed (apt-get install valgrind)")
    d, ident, guid = unpack(native["fig6"], tmp_path)
    for args in (["run", str(d), ident, guid, "1e-7", "100000", "0", "1"], ["cycles", str(d), ident, guid, "200"]):
        r = subprocess.run([vg, "--error-exitcode=9", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
                            str(host), *args], capture_output=True, text=True, env=no_python_env())
        assert r.returncode == 0, r.stderr[-2000:]
        assert "ERROR SUMMARY: 0 errors" in r.stderr


def _drive(path, caus, params, n=3000, t0=0.3):
    """Native FMU (through fmpy) and PortModel under the same inputs and
    communication steps of 1, 2 and 3 internal steps; max |difference| / peak."""
    port = PortModel(caus)
    for k, v in params.items():
        port.set_parameter(k, v)
    amp = 1e4 if caus == "admittance" else 1e-6
    _, A, B = drive_with_library(path, port, lambda name: amp, n=n, t0=t0)
    return np.max(np.abs(A - B) / np.max(np.abs(B), axis=0))


def test_native_equals_library_timoshenko(native):
    # the same operations as the library's boundaries; only the summation
    # order of the dot products (BLAS vs C loops) differs: measured <= 3e-14
    assert _drive(native["fig5"], "admittance", FIG5) <= 1e-12
    assert _drive(native["default"], "admittance", {}) <= 1e-12
    assert _drive(native["imp"], "impedance", {"b": 0.0, "k": 5e8}) <= 1e-12


def test_native_equals_library_euler_bernoulli(native):
    # the library sums the fractional history left to right (fractional.py), as the C loops do:
    # the same arithmetic, bit for bit, whatever BLAS numpy uses (with BLAS dot products the
    # history's cancellation, ~3e4, moved w by 1.8e-11 of its peak); the impedance port's rational
    # part is still a numpy matrix product (measured 4e-18)
    assert _drive(native["fig6"], "admittance", FIG6) == 0.0
    assert _drive(native["imp_eb"], "impedance", {"model": 2}) <= 1e-12


def test_sources_rebuild_with_fmpy_and_give_the_same_numbers(native, tmp_path):
    # a master on another platform compiles the FMU from its sources/ (the model description's
    # SourceFiles); fmpy does that with CMake. The rebuilt binary must give the shipped one's numbers
    if shutil.which("cmake") is None:
        pytest.fail("cmake is needed to rebuild an FMU from its sources (apt-get install cmake)")
    from fmpy import simulate_fmu
    from fmpy.build import build_platform_binary

    for name, u, y in (("fig6", "F", "w"), ("imp", "w", "F")):
        d, _, _ = unpack(native[name], tmp_path)
        shutil.rmtree(d / "binaries")
        (tmp_path / f"build-{name}").mkdir()
        build_platform_binary(d, build_dir=tmp_path / f"build-{name}")  # (its own temporary folder leaks)
        sig = np.array([(0.0, 1e3 if u == "F" else 1e-6), (1.0, 1e3 if u == "F" else 1e-6)],
                       dtype=[("time", float), (u, float)])
        kw = dict(stop_time=2e-5, output_interval=1e-7, input=sig, output=[y])
        a, b = simulate_fmu(str(native[name]), **kw), simulate_fmu(str(d), **kw)
        assert np.all(a[y][1:] != 0.0)
        assert np.array_equal(a[y], b[y])


def yardstick_at(t):
    """The exact Fig. 5 response (yardstick, dt = 1e-7 s) at the times t [s]."""
    ref = exact_response(uic60(b=0.0), rectangular_pulse(1.0, 1e-6), spring=5e8, t_end=float(t[-1]) + 1e-7,
                         dt=1e-7)
    return np.interp(t, ref.t, ref.w)


def test_fmpy_defaults_and_long_runs(native):
    from fmpy import simulate_fmu

    # fmpy's default settings: its output interval is the communication step
    # (h = 1e-7 s divides it); against the yardstick sampled at the same times
    r = simulate_fmu(str(native["fig5"]))
    assert relative_l2_error(r["w"], yardstick_at(r["time"])) < 1e-3
    # a long run where fmpy's communication points are rounded at the ulp of the time (3600 s): 2e5
    # steps of 1e-6 s, every one taken and finite (was 2e6 steps from t = 0, ten times the time)
    r = simulate_fmu(str(native["default"]), start_time=3600.0, stop_time=3600.2, output_interval=1e-6,
                     output=["w"])
    assert r["time"][-1] == pytest.approx(3600.2, rel=1e-9)  # fmpy's own end test (isclose, rel 1e-9)
    assert len(r) == round((r["time"][-1] - 3600.0) / 1e-6) + 1 and np.all(np.isfinite(r["w"]))


def test_directional_derivative_is_the_step_stiffness(native):
    # impedance: dF/dw of one internal step, checked against a finite difference of two real steps
    s, vr = open_slave(native["imp"], name="dd")
    for i in range(50):
        s.setReal([vr["w"], vr["v"]], [1e-6 * np.sin(0.1 * i), 1e-4 * np.cos(0.1 * i)])
        s.doStep(i * 1e-7, 1e-7)
    dF = s.getDirectionalDerivative([vr["F"]], [vr["w"]], [1.0])[0]
    st = s.getFMUstate()
    F = []
    for dw in (0.0, 1e-9):
        s.setFMUstate(st)
        s.setReal([vr["w"], vr["v"]], [2e-6 + dw, 0.0])
        s.doStep(50 * 1e-7, 1e-7)
        F.append(s.getReal([vr["F"]])[0])
    assert dF == pytest.approx((F[1] - F[0]) / 1e-9, rel=1e-6)


def test_wheel_on_native_rail_in_libcosim_and_fmpy(tmp_path):
    # the native rail (b = 4.375e6, k = 0, M = 8) under the wheel FMU, Jacobi
    # coupling at dt = 1e-6 s over 2 ms, as test_fmu does with the pythonfmu
    # rail: both masters agree to rounding and stay within the coupling error
    # of the monolithic library solution (3.0e-3 over 10 ms, README)
    pytest.importorskip("libcosimpy")
    pytest.importorskip("pythonfmu")
    from infinite_beam.cosim.wheel import monolithic
    from infinite_beam.cosim.masters import cosimulate_fmpy, cosimulate_libcosim
    from infinite_beam.rational import fit_stiffness
    from infinite_beam.fmu.build import build_fmu

    rail = build_native_fmu("admittance", tmp_path / "rail.fmu", params={"order": 8})
    wheel = build_fmu("wheel", tmp_path)
    t_end, dt = 2e-3, 1e-6
    _, w_mono, _ = monolithic(fit_stiffness(uic60(), order=8), t_end=t_end, h=dt)
    _, w1, _ = cosimulate_fmpy(rail, wheel, dt=dt, t_end=t_end)
    _, w2, _ = cosimulate_libcosim(rail, wheel, dt=dt, t_end=t_end)
    assert relative_l2_error(w1, w_mono) < 5e-3
    assert np.max(np.abs(w1 - w2)) <= 1e-12 * np.max(np.abs(w1))


def test_cli_build_native_and_h_flag(tmp_path, capsys):
    out = tmp_path / "n.fmu"
    assert cli_main(["build-fmu", "--native", "--h", "2e-7", "--b", "0", "--k", "5e8", "--out", str(out)]) == 0
    md = read_model_description(str(out))
    assert float({v.name: v for v in md.modelVariables}["h"].start) == 2e-7
    assert cli_main(["build-fmu", "--native", "--nu", "0.6", "--out", str(out)]) == 2
    assert "parameter nu (Poisson's ratio) [-] must be finite and in (-1, 0.5); received 0.6" in capsys.readouterr().err


def test_fmutool_finds_nothing(native):
    from fmu_helpers import fmutool_check

    for path in native.values():
        assert fmutool_check(path) == "", path
