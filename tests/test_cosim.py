"""Vehicle, track section and two ends as four co-simulation components
(cosim/, the end FMU's lagged super-element, the cosim CLI). Reference: the
monolithic solver (vehicle_track.simulate) on the same case and step: the
implicit coupling must take its steps (rounding only), in process and as FMUs
in fmpy's SSP runner and libcosim; the explicit couplings show what the
implicit one removes."""
from pathlib import Path

import numpy as np
import pytest

from infinite_beam import uic60
from infinite_beam.cli import main
from infinite_beam.cosim.models import TrackModel, VehicleModel
from infinite_beam.cosim.system import (component_parameters, cosimulate, run_in_process, structure_texts)
from infinite_beam.exceptions import InputError, ParameterError
from infinite_beam.ports.end import EndBoundary
from infinite_beam.rational.cache import cached_fit
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.case import Case

ROOT = Path(__file__).resolve().parents[1]
# a short case: continuous Kelvin bed, bogie at 40 m/s over a 1 mm cosine dip, step 1e-4 s (0.26 s)
QUICK = {"support.kind": "continuous", "support.b": 4e7, "support.c": 1e5, "irregularity.kind": "cosine-dip",
         "irregularity.depth": 1e-3, "irregularity.length": 0.5, "run.dt": 1e-4, "run.ramp": 0.1,
         "run.settle": 0.05, "run.after": 0.02, "section.element_size": 0.1, "run.snapshots": 0}


@pytest.fixture(scope="module")
def quick():
    cfg = Case({}).with_(QUICK)
    params = component_parameters(cfg)
    built = params.case
    ref = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.t_end,
                   ramp=built.ramp, irregularity=built.irregularity)
    return cfg, params, ref


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_lagged_super_element_predicts_the_history_force(model):
    # after commit(q), history_force() = K_lag q + f_lag, for any q (linearity; rounding only)
    beam, h = uic60(b=4e7, c=1e5), 1e-4
    bd = EndBoundary(cached_fit(beam, kind="end", model=model, side="right", h=h), h=h, causality="impedance")
    rng = np.random.default_rng(1)
    for q in rng.normal(size=(30, 2)) * 1e-4:
        K_lag, f_lag = bd.lagged_super_element()
        before = bd.get_state()
        bd.commit(q)
        f = bd.history_force()
        assert np.allclose(f, K_lag @ q + f_lag, rtol=1e-11, atol=1e-11 * np.abs(f).max())
        assert before["n_steps"] + 1 == bd.n_steps  # the trial commits left no trace


def test_implicit_coupling_takes_the_monolithic_steps(quick):
    cfg, params, ref = quick
    out = run_in_process(params, params.t_end)
    scale = np.abs(ref.F[0]).max()
    # measured 3.0e-12 (both wheels)
    for i in (1, 2):
        assert np.max(np.abs(out[f"F_{i}"] - ref.F[i - 1])) <= 1e-9 * scale
    # the explicit contact (plain wheel displacement / contact force) is stable here but first order:
    # measured 3.9e-2 at 1e-4 s; explicit ends (plain end forces) diverge
    expl = run_in_process(component_parameters(cfg, coupling=3), params.t_end)
    assert 1e-2 < np.max(np.abs(expl["F_1"] - ref.F[0])) / scale < 0.2
    with pytest.raises(Exception), np.errstate(all="ignore"):  # (the contact solve fails on the blown-up rail)
        run_in_process(component_parameters(cfg, coupling=4), params.t_end)


def test_fmus_in_fmpy_and_libcosim(quick, tmp_path):
    cfg, params, ref = quick
    res = cosimulate(cfg, tmp_path, masters=("fmpy", "libcosim"), progress=None)
    # measured 3.0e-12 (fmpy) and 4.1e-12 (libcosim)
    assert res["errors"]["fmpy"] <= 1e-9 and res["errors"]["libcosim"] <= 1e-9
    assert np.array_equal(res["monolithic"], ref.F[0])
    assert (tmp_path / "vehicle_track.ssp").is_file() and (tmp_path / "osp" / "OspSystemStructure.xml").is_file()
    assert (tmp_path / "cosim.png").stat().st_size > 0
    table = np.loadtxt(tmp_path / "cosim.csv", delimiter=",", skiprows=1)
    assert table.shape == (ref.t.size, 4)


def test_shipped_structures_are_the_example_case():
    texts = structure_texts(component_parameters(Case.load(ROOT / "examples" / "vehicle_track.toml")))
    for name, text in texts.items():
        assert (ROOT / "examples" / "cosim" / name).read_text() == text, name


def test_component_errors_leave_the_state(quick):
    _, params, _ = quick
    track = TrackModel()
    for k, v in params["track"].items():
        track.set_parameter(k, v)
    with pytest.raises(ParameterError, match="unknown parameter 'spead'"):
        track.set_parameter("spead", 1.0)
    track.initialize(0.0)
    with pytest.raises(ParameterError, match=r"parameter speed \(vehicle speed\) \[m/s\] is fixed"):
        track.set_parameter("speed", 1.0)
    h = params["track"]["h"]
    with pytest.raises(InputError, match=r"must equal the internal step h = 0.0001 s \(the coupling exchanges once per step\); received 0.0002"):
        track.do_step(0.0, 2 * h)
    track.inputs["z00_1"] = float("nan")
    with pytest.raises(InputError, match=r"input z00_1 \[m\] must be finite"):
        track.do_step(0.0, h)
    track.inputs["z00_1"] = 0.0
    track.do_step(0.0, h)
    st = track.get_state()
    track.do_step(h, h)
    after = dict(track.outputs)
    track.set_state(st)  # rollback, and the same step again
    track.do_step(h, h)
    assert track.outputs == after
    v = VehicleModel()
    v.set_parameter("k_1", -1.0)
    with pytest.raises(ParameterError, match=r"parameter k_1 \(bogie: primary stiffness per wheel\) \[N/m\]"):
        v.initialize(0.0)


def test_cosim_cli_in_process(tmp_path):
    cfg = tmp_path / "case.toml"
    cfg.write_text('[support]\nkind = "continuous"\n[irregularity]\nkind = "none"\n[run]\ndt = 1e-4\nramp = 0.05\n'
                   't_end = 0.06\nsnapshots = 0\n[section]\nelement_size = 0.1\n')
    assert main(["cosim", "--config", str(cfg), "--masters", "python", "--out", str(tmp_path / "o")]) == 0
    assert (tmp_path / "o" / "cosim.csv").is_file()
    cfg.write_text('[irregularity]\nkind = "roughness"\n')
    assert main(["cosim", "--config", str(cfg), "--masters", "python", "--out", str(tmp_path / "p")]) == 2


def test_track_and_vehicle_fmus_as_masters_drive_them(quick, tmp_path):
    # through fmpy as a master drives them: a rejected parameter is logged and every doStep refused
    # (fmi2Discard, never fatal); a wrong step is refused and the instance steps on; get/set state
    # rolls back exactly
    pytest.importorskip("pythonfmu")
    from fmpy.fmi1 import FMICallException

    from fmu_helpers import Slave
    from infinite_beam.fmu.build import build_fmu

    _, params, _ = quick
    track_fmu, vehicle_fmu = build_fmu("track", tmp_path), build_fmu("vehicle", tmp_path)
    bad = Slave(track_fmu, "bad", params={**params["track"], "k_p": -1.0})
    with pytest.raises(FMICallException) as exc:
        bad.s.doStep(0.0, 1e-4)
    assert exc.value.status == 2
    assert any("initialisation failed" in m and "k_p" in m for _, m in bad.log), bad.log
    bad.s.freeInstance()
    t = Slave(track_fmu, "track", params=params["track"])
    v = Slave(vehicle_fmu, "vehicle", params=params["vehicle"])
    h = params["track"]["h"]
    with pytest.raises(FMICallException):
        t.s.doStep(0.0, 2 * h)
    assert any("must equal the internal step h = 0.0001 s" in m for _, m in t.log)

    def step(k):
        for name in ("z00_1", "z00_2", "G0_11", "G0_12", "G0_21", "G0_22", "G1_11", "G1_12", "G1_21", "G1_22"):
            t.set(**{name: v.get(name)[0]})
        v.set(F_1=t.get("F_1")[0], F_2=t.get("F_2")[0])
        t.s.doStep(k * h, h)
        v.s.doStep(k * h, h)

    for k in range(20):
        step(k)
    st_t, st_v = t.s.getFMUstate(), v.s.getFMUstate()
    for k in range(20, 40):
        step(k)
    after = t.get("F_1", "w_1", "right_w")
    t.s.setFMUstate(st_t)
    v.s.setFMUstate(st_v)
    for k in range(20, 40):
        step(k)
    assert t.get("F_1", "w_1", "right_w") == after and after[0] > 0.0


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_implicit_coupling_with_one_wheel_and_both_rail_models(model):
    # a single wheel (one contact, no suspension) on both rail models: the same steps as the monolithic
    # solver (measured 3.5e-13 Timoshenko, 5.9e-13 Euler-Bernoulli ends and elements)
    cfg = Case({}).with_({**QUICK, "rail.model": model, "vehicle.kind": "wheel", "vehicle.W": 6e4})
    params = component_parameters(cfg)
    built = params.case
    ref = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.t_end,
                   ramp=built.ramp, irregularity=built.irregularity)
    out = run_in_process(params, params.t_end)
    assert np.max(np.abs(out["F_1"] - ref.F[0])) <= 1e-9 * np.max(np.abs(ref.F[0]))
    assert np.all(out["F_2"] == 0.0)  # the unused second contact slot
