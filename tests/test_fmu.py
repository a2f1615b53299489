"""The FMUs: build, fmpy validation, Figs. 5/6 through fmpy, state, errors, masters."""
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from fmpy import read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402

from infinite_beam import relative_l2_error, uic60  # noqa: E402
from infinite_beam.cli import main as cli_main  # noqa: E402
from infinite_beam.cosim.wheel import exact_coupled, monolithic  # noqa: E402
from infinite_beam.cosim.masters import cosimulate_fmpy, cosimulate_libcosim  # noqa: E402
from infinite_beam.rational import fit_stiffness  # noqa: E402
from infinite_beam.fmu.build import build_fmu  # noqa: E402
from infinite_beam.fmu.validation import FIG5_START, validate  # noqa: E402
from fmu_helpers import Slave  # noqa: E402  (tests/fmu_helpers.py)


# one worker builds this module's fixture (pytest-xdist, --dist loadgroup in pyproject.toml)
pytestmark = pytest.mark.xdist_group("pythonfmu_fmus")

@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmus")
    return {c: build_fmu(c, d) for c in ("admittance", "impedance", "wheel")}




def test_build_and_fmpy_validation(fmus):
    from fmpy.validation import validate_fmu

    for path in fmus.values():
        assert validate_fmu(str(path)) == []
    md = read_model_description(str(fmus["admittance"]))
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.defaultExperiment.stopTime == "0.0045" or float(md.defaultExperiment.stopTime) == 4.5e-3
    units = {v.name: v.description for v in md.modelVariables}
    assert "[N]" in units["F"] and "[m]" in units["w"] and "[J]" in units["energy"] and "[Pa]" in units["E"]


def test_validate_harness_figs_5_and_6(fmus):
    # Fig. 5 and Fig. 6 through fmpy: FMU == library (<= 1e-12; measured 0),
    # and against the yardstick (measured 3.6e-4 and 2.7e-4)
    problems, rows = validate(fmus["admittance"], progress=None)
    assert problems == []
    errs = {r["case"]: r for r in rows}
    assert errs["Fig. 5 (Timoshenko)"]["library_difference"] <= 1e-12
    assert errs["Fig. 5 (Timoshenko)"]["error"] < 1e-3
    assert errs["Fig. 6 (Euler-Bernoulli)"]["library_difference"] <= 1e-12
    assert errs["Fig. 6 (Euler-Bernoulli)"]["error"] < 1e-3
    # energy: the pulse does F0 * w(h0) = 2.83 J of work on the Timoshenko beam
    assert errs["Fig. 5 (Timoshenko)"]["energy"] == pytest.approx(1e6 * 2.828e-6, rel=1e-3)


def test_validate_impedance(fmus):
    problems, rows = validate(fmus["impedance"], progress=None)
    assert problems == []
    assert rows[0]["library_difference"] <= 1e-12 and rows[0]["error"] < 1e-2  # measured 1.5e-3


def test_cli_validate_exit_status(fmus, capsys, tmp_path):
    assert cli_main(["validate-fmu", str(fmus["admittance"])]) == 0
    assert "0 problem(s)" in capsys.readouterr().out
    assert cli_main(["validate-fmu", str(tmp_path / "missing.fmu")]) == 2  # unusable input


def test_state_save_restore_bit_identical(fmus):
    for model in (1, 2):
        a = Slave(fmus["admittance"], params={**FIG5_START, "model": model})
        for i in range(200):
            a.s.doStep(i * 1e-7, 1e-7)
        st = a.s.getFMUstate()
        ser = a.s.serializeFMUstate(st)
        first = []
        for i in range(200, 400):
            a.s.doStep(i * 1e-7, 1e-7)
            first.append(a.get("w", "v", "energy"))
        a.s.setFMUstate(st)
        again = []
        for i in range(200, 400):
            a.s.doStep(i * 1e-7, 1e-7)
            again.append(a.get("w", "v", "energy"))
        assert first == again
        # serialised state, restored into a second instance
        b = Slave(fmus["admittance"], name="other", params={**FIG5_START, "model": model})
        b.s.setFMUstate(b.s.deSerializeFMUstate(ser))
        third = []
        for i in range(200, 400):
            b.s.doStep(i * 1e-7, 1e-7)
            third.append(b.get("w", "v", "energy"))
        assert first == third


def test_instances_are_independent_and_reset(fmus):
    a = Slave(fmus["admittance"], "a", params=FIG5_START)
    b = Slave(fmus["admittance"], "b", params={"b": 0.0, "k": 5e8})
    for i in range(50):
        a.s.doStep(i * 1e-7, 1e-7)
        b.s.doStep(i * 1e-7, 1e-7)
    assert a.get("w")[0] > 0 and b.get("w")[0] == 0.0  # b has no pulse
    w_before = a.get("w")[0]
    a.s.reset()
    a.s.setupExperiment(startTime=0.0)
    a.s.enterInitializationMode()
    for k, v in FIG5_START.items():
        (a.s.setInteger if isinstance(v, int) else a.s.setReal)([a.vr[k]], [v])
    a.s.exitInitializationMode()
    assert a.get("w")[0] == 0.0
    for i in range(50):
        a.s.doStep(i * 1e-7, 1e-7)
    assert a.get("w")[0] == w_before


def test_variable_communication_step(fmus):
    # steps of 1, 2 and 5 internal steps h = 1e-7 give the same trajectory
    ref = Slave(fmus["admittance"], "ref", params={**FIG5_START, "h": 1e-7})
    var = Slave(fmus["admittance"], "var", params={**FIG5_START, "h": 1e-7})
    t = 0.0
    for m in [1, 2, 5, 1, 3] * 10:
        var.s.doStep(t, m * 1e-7)
        t += m * 1e-7
    for i in range(int(round(t / 1e-7))):
        ref.s.doStep(i * 1e-7, 1e-7)
    assert var.get("w")[0] == pytest.approx(ref.get("w")[0], rel=1e-12)


def test_bad_parameter_fails_initialisation_with_message(fmus):
    for params, text in (
            ({"nu": 0.6}, "parameter nu (Poisson's ratio) [-] must be finite and in (-1, 0.5); received 0.6"),
            ({"E": -1.0}, "parameter E (Young's modulus) [Pa] must be finite and in (0, inf); received -1.0"),
            ({"order": -1}, "parameter order (rational degree M of the fit; 0 = auto (smallest M meeting "
                            "fit_tol)) [-] must be an integer in [0, 60]; received -1"),
            ({"history_tol": 0.5}, "parameter history_tol (relative tolerance of the fast history) [-]")):
        s = Slave(fmus["admittance"], params=params, init=False)
        # never fmi2Fatal (pythonfmu's Fatal made hosts crash on free/re-instantiate):
        # initialisation logs the error, and every doStep is refused with it (fmi2Discard)
        s.s.exitInitializationMode()
        with pytest.raises(FMICallException) as exc:
            s.s.doStep(0.0, 1e-7)
        assert exc.value.status == 2
        msgs = " ".join(m for _, m in s.log)
        assert "initialisation failed" in msgs and text in msgs, msgs
        s.s.freeInstance()
    for i in range(20):  # free + re-instantiate after a rejected parameter, 20 times
        s = Slave(fmus["admittance"], f"again{i}", params={"nu": 0.6})
        s.s.freeInstance()
    assert Slave(fmus["admittance"], "good", params=FIG5_START).get("w") == [0.0]


def test_non_finite_input_is_discarded_and_state_kept(fmus):
    a = Slave(fmus["admittance"], "nan", params=FIG5_START)
    ref = Slave(fmus["admittance"], "ref2", params=FIG5_START)
    for i in range(20):
        a.s.doStep(i * 1e-7, 1e-7)
        ref.s.doStep(i * 1e-7, 1e-7)
    a.set(F=float("nan"))
    with pytest.raises(FMICallException) as exc:
        a.s.doStep(20 * 1e-7, 1e-7)
    assert exc.value.status == 2  # fmi2Discard
    assert any("input F [N] must be finite" in m for _, m in a.log)
    a.set(F=0.0)
    for i in range(20, 40):
        a.s.doStep(i * 1e-7, 1e-7)
        ref.s.doStep(i * 1e-7, 1e-7)
    assert a.get("w", "energy") == ref.get("w", "energy")


@pytest.mark.parametrize("params, dt, text", [
    ({}, 0.0, "communication step size dt [s] must be finite and in (0, inf); received 0.0"),
    ({}, -1e-7, "communication step size dt [s]"),
    ({"h": 1e-7}, 1.5e-7, "must be a positive multiple of the internal step h = 1e-07 s; received 1.5e-07"),
])
def test_bad_step_size(fmus, params, dt, text):
    a = Slave(fmus["admittance"], "dt", params=params)
    with pytest.raises(FMICallException):
        a.s.doStep(0.0, dt)
    assert any(text in m for _, m in a.log), a.log
    a.s.doStep(0.0, 1e-7)  # and it continues


def test_fmu_runs_without_infinite_beam_installed(fmus, tmp_path):
    # a Python that has numpy, scipy and fmpy but not this package: the FMU brings the library. The
    # interpreter runs without site (-S: no .pth file, so no editable install) on a folder of links to
    # every entry of this environment's site-packages except infinite_beam's own (was a fresh venv and a
    # pip install, 30 s of the suite's time for the same property)
    import site

    env_dir = tmp_path / "site"
    env_dir.mkdir()
    for base in {*site.getsitepackages()}:
        for entry in Path(base).iterdir():
            name = entry.name.lower()
            if name.startswith(("infinite_beam", "infinite-beam", "__editable__")) or name.endswith(".pth") \
                    or (env_dir / entry.name).exists():
                continue
            (env_dir / entry.name).symlink_to(entry)
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(env_dir)!r})
        import importlib.util
        assert importlib.util.find_spec("infinite_beam") is None, "infinite_beam must not be importable"
        from fmpy import simulate_fmu
        r = simulate_fmu({str(fmus['admittance'])!r}, start_values={dict(FIG5_START, order=8)!r}, stop_time=2e-5,
                         output_interval=1e-7, output=["w"])
        print(repr(float(r["w"][-1])))
    """)
    out = subprocess.run([sys.executable, "-S", "-I", "-c", script], capture_output=True, text=True, timeout=300,
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    # the same value as the library here (Fig. 5 response at 20 us), to 1e-8 (as when the check ran
    # in a venv whose numpy/scipy versions could differ in the last digits)
    from infinite_beam import TimoshenkoBoundary, rectangular_pulse

    beam0 = uic60(b=0.0)
    bd = TimoshenkoBoundary(fit_stiffness(beam0, order=8, spring=5e8), h=1e-7, spring=5e8)
    w_lib = bd.run(rectangular_pulse(1.0, 1e-6)((np.arange(200) + 0.5) * 1e-7))[-1]
    assert float(out.stdout.strip().splitlines()[-1]) == pytest.approx(w_lib, rel=1e-8)


def test_coupled_wheel_fmpy_and_libcosim(fmus):
    # wheel (600 kg, k_c = 1.2e9 N/m, 100 N s over 0.1 ms) on the rail FMU
    # (b = 4.375e6, k = 0, M = 8); Jacobi coupling with dt = 1e-6 s over 2 ms.
    # Measured: both masters 3.0e-3 from the monolithic library solution over
    # 10 ms (README); the two masters agree to rounding.
    beam = uic60()
    t_end, dt = 2e-3, 1e-6
    fit = fit_stiffness(beam, order=8)
    _, w_mono, _ = monolithic(fit, t_end=t_end, h=dt)
    t1, w1, _ = cosimulate_fmpy(fmus["admittance"], fmus["wheel"], dt=dt, t_end=t_end, beam_params={"order": 8})
    t2, w2, _ = cosimulate_libcosim(fmus["admittance"], fmus["wheel"], dt=dt, t_end=t_end,
                                    beam_params={"order": 8})
    assert relative_l2_error(w1, w_mono) < 5e-3
    assert np.max(np.abs(w1 - w2)) <= 1e-12 * np.max(np.abs(w1))
    ex = exact_coupled(beam, t_end=t_end, dt=dt)
    assert relative_l2_error(w_mono, ex.w) < 1e-2  # the fit's error (M = 8, b > 0, k = 0)


def test_coupling_becomes_unstable_at_large_step(fmus):
    # measured: stable up to dt = 1e-4 s (error 0.39), unstable from 2e-4 s
    _, w, _ = cosimulate_fmpy(fmus["admittance"], fmus["wheel"], dt=3e-4, t_end=0.02,
                              beam_params={"order": 8})
    assert np.max(np.abs(w)) > 1e-2 or not np.all(np.isfinite(w))


def test_example_wheel_cosimulation():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "wheel_cosimulation.py"
    spec = importlib.util.spec_from_file_location("ib_example_wheel_cosimulation", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.main(show_plot=False, t_end=2e-3, steps=(1e-6, 3e-4), libcosim_steps=(1e-6,))
    rows = {(r["master"], r["dt"]): r for r in res["rows"]}
    assert rows[("fmpy loop", 1e-6)]["stable"] and rows[("fmpy loop", 1e-6)]["error"] < 5e-3
    assert rows[("libcosim", 1e-6)]["master_difference"] <= 1e-12
    assert not rows[("fmpy loop", 3e-4)]["stable"]


def test_fit_warnings_reach_the_master_log(fmus):
    # a fit_tol no fit can meet: the fit warns, and the FMU logs that as a
    # warning at initialisation and runs with the best fit it found
    a = Slave(fmus["admittance"], params={"b": 0.0, "k": 5e8, "fit_tol": 1e-9})
    assert any(status == 1 and "does not meet tol" in m for status, m in a.log), a.log
    a.set(F=1.0)
    a.s.doStep(0.0, 1e-7)
    assert a.get("w")[0] > 0


def test_port_short_path_equals_the_general_path():
    # PortModel.do_step has a short path for the common step (python float
    # inputs, one internal step, rotational port at rest); numpy floats take
    # the general path. Both must give the same outputs, bit for bit.
    from infinite_beam.fmu.port import PortModel

    ports = []
    for _ in range(2):
        p = PortModel("admittance")
        p.set_parameter("b", 0.0)
        p.set_parameter("k", 5e8)
        p.set_parameter("order", 8)
        p.set_parameter("h", 1e-7)
        p.initialize()
        ports.append(p)
    F = np.random.default_rng(3).normal(size=300) * 1e5
    for i, f in enumerate(F):
        ports[0].inputs["F"] = float(f)
        ports[1].inputs["F"] = np.float64(f)
        for p in ports:
            p.do_step(i * 1e-7, 1e-7)
        assert ports[0].outputs == ports[1].outputs
    assert ports[0].outputs["energy"] > 0


def test_start_time_and_rollback_before_the_first_step(fmus):
    # any start time; get state, step, set state, step (an iterative master at t0)
    a = Slave(fmus["admittance"], "t0", params=FIG5_START, init=False)
    a.s.exitInitializationMode()
    b = Slave(fmus["admittance"], "t1", params=FIG5_START, init=False)
    b.s.reset()
    b.s.setupExperiment(startTime=0.25)
    b.s.enterInitializationMode()
    for k, v in FIG5_START.items():
        (b.s.setInteger if isinstance(v, int) else b.s.setReal)([b.vr[k]], [v])
    b.s.exitInitializationMode()
    st = b.s.getFMUstate()
    b.s.doStep(0.25, 3e-7)
    first = b.get("w", "energy")
    b.s.setFMUstate(st)
    b.s.doStep(0.25, 3e-7)
    assert b.get("w", "energy") == first
    a.s.doStep(0.0, 3e-7)
    assert a.get("w", "energy") == first  # the run from 0.25 s is the run from 0 s, shifted


def test_state_blob_is_not_executable(fmus, tmp_path):
    import pickle

    a = Slave(fmus["admittance"], "blob", params=FIG5_START)
    a.s.doStep(0.0, 1e-7)
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    for blob in (pickle.dumps(Evil()), b"infinite-beam-port-state 1 0000\n{}", b"\x00" * 64):
        # pythonfmu 0.7 turns an exception in (de)serialisation or setFMUstate into
        # fmi2Fatal or a crash: the blob is refused at setFMUstate with a logged
        # error, and the state is unchanged (the native FMU returns fmi2Error)
        w_before = a.get("w", "energy")
        a.s.setFMUstate(a.s.deSerializeFMUstate(blob))
        assert a.log[-1][0] == 3 and "the deserialised state was rejected" in a.log[-1][1], a.log[-1]
        assert a.get("w", "energy") == w_before
    assert not marker.exists()
    st = a.s.serializeFMUstate(a.s.getFMUstate())
    assert bytes(st).startswith(b"infinite-beam-port-state 1 ")
    a.s.doStep(1e-7, 1e-7)  # still usable


def test_parameter_after_initialisation_is_refused(fmus):
    # pythonfmu answers an exception with fmi2Fatal and frees the instance (the host crashes at a
    # later call): a refused value is logged as an error, the call returns, the value is unchanged
    import gc

    a = Slave(fmus["admittance"], "late", params=FIG5_START)
    a.s.setReal([a.vr["k"]], [1e9])
    assert any(st == 3 and "parameter k (support spring at the port (vertical)) [N/m] is fixed after "
               "initialisation" in m for st, m in a.log), a.log
    assert a.s.getReal([a.vr["k"]]) == [5e8]
    # an unknown value reference, and a variable of another type: logged, skipped, 0 returned
    a.s.setReal([9999], [1.0])
    assert a.s.getReal([9999, a.vr["k"]]) == [0.0, 5e8]
    a.s.setInteger([a.vr["k"]], [1])
    assert any("no Integer variable has the value reference" in m for _, m in a.log)
    a.s.setReal([a.vr["w"]], [1.0])
    assert any("w is an output: it cannot be set" in m for _, m in a.log)
    gc.collect()  # the instance is whole: it steps on
    for i in range(50):
        a.s.doStep(i * 1e-7, 1e-7)
    assert np.isfinite(a.get("w")[0])


def test_fmpy_defaults_deliver_the_pulse_and_long_runs_do_not_fail(fmus):
    from fmpy import simulate_fmu

    # fmpy's default output interval (6.4e-6 s here) is not a multiple of the
    # pulse duration: the pulse is integrated exactly over each internal step,
    # so the response is the yardstick's (sampled at fmpy's times)
    from infinite_beam import exact_response, rectangular_pulse

    r = simulate_fmu(str(fmus["admittance"]), start_values=FIG5_START)
    ref = exact_response(uic60(b=0.0), rectangular_pulse(1.0, 1e-6), spring=5e8, t_end=r["time"][-1] + 1e-7,
                         dt=1e-7)
    assert relative_l2_error(r["w"], np.interp(r["time"], ref.t, ref.w)) < 1e-3
    # a long run where fmpy's communication points are rounded at the ulp of the time (4.5e-13 s at
    # 3600 s; the step check failed there before its tolerance followed the time value): 2e5 steps of
    # 1e-6 s from t0 = 3600 s, every one taken (h = 1e-6 s to keep it short; the arithmetic of the check
    # after 1e7 steps: test_fmi_conformance.test_step_tolerance_after_1e7_steps_and_at_3600_s)
    r = simulate_fmu(str(fmus["admittance"]), start_values={"h": 1e-6, "order": 8}, start_time=3600.0,
                     stop_time=3600.2, output_interval=1e-6, output=["w"])
    # (fmpy ends where its isclose(time, stop_time), rel 1e-9, holds: 3 steps before 3600.2 s here)
    assert r["time"][-1] == pytest.approx(3600.2, rel=1e-9) and len(r) == round((r["time"][-1] - 3600.0) / 1e-6) + 1


def test_pythonfmu_fmu_in_a_c_host(fmus, tmp_path):
    # the recipe (fmu.build.c_host_environment): libpython preloaded, PYTHONHOME, PYTHONPATH with numpy
    # and scipy; the C host (no Python of its own) sets F, steps and reads w 2000 times, every call fmi2OK,
    # and exits cleanly: before the exit guard (fmu.exit_guard) pythonfmu 0.7's double free of its
    # interpreter state crashed 5 of 58 such runs at exit (SIGSEGV), with it 0 of 52
    # (tests/benchmarks/pythonfmu_exit.py)
    import zipfile

    from infinite_beam.fmu.build import c_host_environment
    from infinite_beam.fmu.native import compile_c_host

    host = compile_c_host(tmp_path / "fmu_host")
    d = tmp_path / "unz"
    with zipfile.ZipFile(fmus["admittance"]) as z:
        z.extractall(d)
    md = read_model_description(str(d))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    r = subprocess.run([str(host), "bench", str(d), md.coSimulation.modelIdentifier, md.guid, "2000", "1e-7",
                        str(vr["F"]), str(vr["w"])], capture_output=True, text=True, env=c_host_environment(),
                       timeout=300)
    assert "a call failed" not in r.stderr, r.stderr
    assert float(r.stdout.split()[0]) > 0  # us per step, printed after the 2000 steps
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])


def test_fmutool_finds_nothing(fmus):
    from fmu_helpers import fmutool_check

    for path in fmus.values():
        assert fmutool_check(path) == "", path


def test_two_kinds_one_after_the_other_in_one_python_process(fmus, tmp_path):
    # fmpy's simulate_fmu extracts each FMU to a temporary folder and deletes it afterwards; the host
    # kept the first FMU's copy of the package in sys.modules, and the next FMU of another kind failed
    # to instantiate ("No module named 'infinite_beam.fmu.end_port'"; fmu/ib_bootstrap.py). A fresh
    # process (none of the package imported by the host), as a user's script: point, end, point.
    end = build_fmu("end", tmp_path)
    script = textwrap.dedent(f"""
        import fmpy
        a = fmpy.simulate_fmu({str(fmus['admittance'])!r}, start_values={FIG5_START!r}, stop_time=2e-5,
                              output_interval=1e-7, output=["w"])
        fmpy.simulate_fmu({str(end)!r}, stop_time=1e-5, output_interval=1e-7)
        b = fmpy.simulate_fmu({str(fmus['admittance'])!r}, start_values={FIG5_START!r}, stop_time=2e-5,
                              output_interval=1e-7, output=["w"])
        assert (a["w"] == b["w"]).all() and abs(a["w"]).max() > 0
        print("OK", flush=True)
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "OK" in r.stdout, (r.returncode, r.stderr[-2000:])


def test_an_extracted_fmu_is_removed_when_the_process_exits(tmp_path):
    # fmu.validation.unzipped (the library's masters and these tests extract every FMU they open): fmpy's
    # extract leaves the folder behind, and runs of the suite had left tens of thousands of them
    import zipfile

    fmu = tmp_path / "any.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", "<fmiModelDescription/>")
    code = ("import os, sys\nfrom infinite_beam.fmu.validation import unzipped\nd = unzipped(sys.argv[1])\n"
            "assert os.path.isfile(os.path.join(d, 'modelDescription.xml'))\nprint(d)")
    out = subprocess.run([sys.executable, "-c", code, str(fmu)], capture_output=True, text=True, check=True)
    folder = Path(out.stdout.strip())
    assert folder.name and not folder.exists()
