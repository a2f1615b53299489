"""The native end FMU (the semi-infinite Timoshenko and Euler-Bernoulli ends, both causalities, the
super-element outputs)
as outside masters use it: equal to the library's end port model, a track truncated by two of them in a
plain fmpy master, a C host without Python under valgrind, the CLI. The FMI behaviour table
(tests/fmi_behaviour.py: rollback, start time, bad input, instances, reset, directional derivatives,
fmpy defaults, fmutool, the C host's checks) has both kinds as rows.

Reference values: the library's own ``EndPortModel`` with the same parameters, the library's section
with absorbing ends, and the exact infinite beam (``exact_response``)."""
import shutil
import subprocess

import numpy as np
import pytest

pytest.importorskip("fmpy")

from fmu_helpers import drive_with_library, example, no_python_env, unpack  # noqa: E402
from infinite_beam.fmu.end_port import EndPortModel  # noqa: E402
from infinite_beam.fmu.native import build_native_fmu, compile_c_host  # noqa: E402

CC = shutil.which("cc") or shutil.which("gcc")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler: the native FMU is compiled at build time")
#: a left end on a damped bed with end springs, a short step and a fixed order (quick fits)
PARAMS = {"b": 4e7, "c": 1e5, "k": 1e7, "k_phi": 1e5, "side": 2, "h": 1e-6, "order": 8}
AMP = {"F": 1e4, "M": 1e3, "w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}


def _drive(path, caus, params=PARAMS, n=3000, t0=0.3):
    """Native FMU (through fmpy) and EndPortModel under the same inputs and communication steps of 1,
    2 and 3 internal steps from t0 = 0.3 s; max |difference| / peak per output."""
    port = EndPortModel(caus)
    for k, v in params.items():
        port.set_parameter(k, v)
    outs, A, B = drive_with_library(path, port, AMP.get, n=n, t0=t0)
    assert np.all(np.max(np.abs(B), axis=0) > 0), dict(zip(outs, np.max(np.abs(B), axis=0)))  # nothing trivial
    return dict(zip(outs, np.max(np.abs(A - B), axis=0) / np.max(np.abs(B), axis=0)))


@pytest.mark.parametrize("caus", ["admittance", "impedance"])
def test_native_end_equals_the_library(caus, tmp_path):
    # the same operations as the library's TimoshenkoEnd and EndPortModel; only the summation order of
    # the kernel's dot products (BLAS vs C loops) differs: measured <= 1.9e-13 (phi_dot, admittance)
    path = build_native_fmu(caus, tmp_path / f"{caus}.fmu", kind="end", params=PARAMS)
    diff = _drive(path, caus)
    assert max(diff.values()) <= 1e-12, diff
    if caus == "impedance":  # the super-element outputs are there
        assert set(diff) >= {"K11", "K22", "F_hist", "M_hist", "KL11", "F_lag", "M_lag"}


@pytest.mark.parametrize("caus", ["admittance", "impedance"])
@pytest.mark.parametrize("b", [4e7, 0.0])
def test_native_euler_bernoulli_end_equals_the_library(caus, b, tmp_path):
    # the Euler-Bernoulli end: four fractional histories (D^3/2, D^1 of w; D^1, D^1/2 of phi, tempered by
    # the bed damping), the rational part for b > 0, the 2 x 2 solve, the lagged super-element by trial
    # commits. The library takes every sum in the C code's order (left to right, Cramer's 2 x 2 solve),
    # so both agree bit for bit (measured: 0 in every output, both causalities, b = 4e7 and 0, over 3000 steps)
    params = {**PARAMS, "model": 2, "b": b, "c": 1e5 if b else 0.0}
    path = build_native_fmu(caus, tmp_path / f"eb-{caus}.fmu", kind="end", params=params, platforms=("linux64",))
    diff = _drive(path, caus, params, n=1200)  # (1200 communication steps: 1900 internal, 59 history folds)
    assert max(diff.values()) <= 1e-12, diff
    if caus == "impedance":
        assert set(diff) >= {"K11", "K22", "F_hist", "M_hist", "KL11", "KL22", "F_lag", "M_lag"}


def test_track_truncated_by_two_native_end_fmus(tmp_path):
    # examples/track_with_end_fmus.py --native: the FE section in a plain fmpy master, its ends two native
    # end FMUs (one per side) coupled through their super-element outputs; against the library's section
    # with absorbing ends (measured 2.2e-8, as with the pythonfmu end FMUs) and the exact infinite beam
    # over 2 ms (measured 6.4e-5)
    from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error, uic60
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.track.section import TrackSection

    ex = example("track_with_end_fmus")
    load = raised_cosine_pulse(1.0, 2e-4, ex.H)
    t, w = ex.run_with_end_fmus(ex.build_end_fmus(tmp_path, native=True), load, 2e-3)
    lib = TrackSection(uic60(), length=ex.L, element_size=ex.DX, h=ex.H, springs={ex.L / 2: ex.K_CENTRE},
                       end_fit=cached_fit(uic60(), kind="end", model="timoshenko", side="right", h=ex.H, order=30))
    _, w_lib = lib.point_response(load, x=ex.L / 2, t_end=2e-3)
    assert np.max(np.abs(w - w_lib)) <= 1e-6 * np.max(np.abs(w_lib))
    ref = exact_response(uic60(), load, spring=ex.K_CENTRE, t_end=2e-3, dt=ex.H)
    assert relative_l2_error(w, ref.w) <= 2e-3


#: the C host's pulse run against the exact end yardstick (reference.end_yardstick, the same beam, springs
#: and pulses), relative L2 over 4 ms, (w, phi); measured: Timoshenko 4.2e-3, 9.8e-3 (the quick fit: order
#: 8 at h = 1e-6); Euler-Bernoulli 7.6e-6, 2.0e-5 (with the held-load correction; 1.8e-3, 2.0e-2 without)
YARDSTICK = {1: (5e-3, 1.2e-2), 2: (2e-5, 5e-5)}


@pytest.mark.parametrize("model", [1, 2])
def test_c_host_without_python_and_valgrind(model, tmp_path):
    # the built-in end pulses in a C process with no Python variables: no Python symbol in the binary,
    # the response equal to the library's and near the exact end, and valgrind-clean over a run and 200
    # instance cycles
    from infinite_beam import relative_l2_error
    from infinite_beam.fmu.parameters import beam_from, validated
    from infinite_beam.reference.end_yardstick import end_response
    from infinite_beam.reference.loads import rectangular_pulse

    pulses = {"pulse_impulse": 1.0, "pulse_moment_impulse": 0.1, "pulse_duration": 1e-5}
    params = {**PARAMS, "model": model, **pulses}
    path = build_native_fmu("admittance", tmp_path / "pulse.fmu", kind="end", params=params)
    host = compile_c_host(tmp_path / "fmu_host", cc=CC)
    d, ident, guid = unpack(path, tmp_path)
    so = next((d / "binaries").rglob("*.so"))
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True).stdout
    assert "fmi2DoStep" in nm and "Py" not in nm and " ib_" not in nm  # the FMI functions only
    r = subprocess.run([str(host), "run", str(d), ident, guid, "1e-6", "4000", "0", "5"], capture_output=True,
                       text=True, env=no_python_env())
    assert r.returncode == 0, r.stderr
    rows = np.loadtxt(r.stdout.splitlines(), delimiter=",", ndmin=2)
    port = EndPortModel("admittance")
    for k, v in params.items():
        port.set_parameter(k, v)
    port.initialize(0.0)
    lib = []
    for i in range(2000):
        port.do_step(i * 1e-6, 1e-6)
        lib.append([port.outputs[k] for k in ("w", "v", "phi", "phi_dot", "energy")])
    lib = np.array(lib)
    assert np.max(np.abs(rows[:2000, 1:] - lib) / np.max(np.abs(lib), axis=0)) <= 1e-12
    p = validated({**{n: q.default for n, q in EndPortModel.PARAMETERS.items()}, **params}, EndPortModel.PARAMETERS)
    ref = end_response(beam_from(p), force=rectangular_pulse(1.0, 1e-5),
                       moment=rectangular_pulse(0.1, 1e-5, unit="N m"),
                       model="timoshenko" if model == 1 else "euler-bernoulli", side="left",
                       springs=(p["k"], p["k_phi"]), t_end=4e-3, dt=1e-6)
    err = (relative_l2_error(rows[:, 1], ref.w[1:]), relative_l2_error(rows[:, 3], ref.phi[1:]))
    assert err[0] <= YARDSTICK[model][0] and err[1] <= YARDSTICK[model][1], err
    vg = shutil.which("valgrind")
    if vg is None:
        pytest.skip("valgrind is not installed (apt-get install valgrind)")
    for args in (["run", str(d), ident, guid, "1e-6", "20000", "0", "1"], ["cycles", str(d), ident, guid, "200", "1e-6"]):
        r = subprocess.run([vg, "--error-exitcode=9", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
                            str(host), *args], capture_output=True, text=True, env=no_python_env())
        assert r.returncode == 0, r.stderr[-2000:]
        assert "ERROR SUMMARY: 0 errors" in r.stderr


def test_cli_builds_the_native_end_and_refuses_what_it_does_not_implement(tmp_path, capsys):
    from infinite_beam.cli import main

    out = tmp_path / "end.fmu"
    assert main(["build-fmu", "--end", "--native", "--causality", "impedance", "--h", "1e-6", "--order", "8",
                 "--side", "left", "--c", "1e5", "--out", str(out)]) == 0
    assert out.is_file()
    from fmpy import read_model_description

    md = read_model_description(str(out))
    v = {x.name: x for x in md.modelVariables}
    assert md.coSimulation.modelIdentifier == "InfiniteBeamEndImpedanceNative"
    assert v["side"].start == "2" and float(v["c"].start) == 1e5 and v["K11"].unit == "N/m"
    assert md.buildConfigurations[0].sourceFileSets[0].sourceFiles == ["fmi2.c", "end.c", "model_data.c"]
    capsys.readouterr()
    # the Euler-Bernoulli end (b = 0: the fractional asymptote alone, no fit)
    out = tmp_path / "eb.fmu"
    assert main(["build-fmu", "--end", "--native", "--model", "euler-bernoulli", "--b", "0", "--h", "1e-6",
                 "--out", str(out)]) == 0
    v = {x.name: x for x in read_model_description(str(out)).modelVariables}
    assert v["model"].start == "2" and float(v["b"].start) == 0.0
    capsys.readouterr()
    # a flag of the other kind is named
    assert main(["build-fmu", "--end", "--native", "--history-tol", "1e-9", "--out", str(tmp_path / "y.fmu")]) == 2
    assert "history_tol is not a parameter of the end FMU" in capsys.readouterr().err
