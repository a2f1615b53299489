"""The power-bond co-simulation (cosim/ecco.py; the vehicle's coupling 3 and the track's 5 in
cosim/models.py) and libcosim's variable-step ECCO on it. References: the monolithic solver
(vehicle_track.simulate) on the same case, which the power bonds' explicit contact approaches to first
order in the step; for the FMUs in libcosim, the same components under the in-process master with the
steps ECCO chose (the FMUs run the same Python, so rounding only); for the track's grid, the same
motion taken in one step of h."""
import numpy as np
import pytest

from infinite_beam.cli import main
from infinite_beam.cosim import ecco
from infinite_beam.cosim.models import TrackModel, VehicleModel
from infinite_beam.cosim.system import component_parameters
from infinite_beam.exceptions import InputError, ParameterError
from infinite_beam.vehicle_track.case import Case
from infinite_beam.vehicle_track.solver import simulate

from test_cosim import QUICK  # the short case of test_cosim.py (continuous bed, cosine dip, 1e-4 s)


@pytest.fixture(scope="module")
def quick():
    cfg = Case({}).with_(QUICK)
    params = component_parameters(cfg, coupling=5)
    b = params.case
    ref = simulate(b.section, b.vehicle, speed=b.speed, x0=b.x0, t_end=b.t_end, ramp=b.ramp,
                   irregularity=b.irregularity)
    return cfg, params, ref


def _error(run, ref):
    return np.max(np.abs(run["F_1"] - np.interp(run["t"], ref.t, ref.F[0]))) / np.max(np.abs(ref.F[0]))


def _components(params):
    comps = {"vehicle": VehicleModel(), "track": TrackModel()}
    for name, comp in comps.items():
        for k, v in params[name].items():
            comp.set_parameter(k, v)
        comp.initialize(0.0)
    return comps


def test_the_power_bonds_converge_to_the_monolithic_solver(quick):
    # the explicit contact with the wheels extrapolated by their velocities: first order in the step;
    # measured 1.9e-2 at h = 1e-4 s, 4.7e-2 at 2 h, 7.2e-2 at steps drawn from [h, 3 h)
    _, params, ref = quick
    h = params["track"]["h"]
    e = {m: _error(ecco.run_in_process(params, iter(lambda m=m: m * h, None), params.t_end), ref) for m in (1, 2)}
    rng = np.random.default_rng(3)
    e["r"] = _error(ecco.run_in_process(params, h * rng.uniform(1.0, 3.0, 10 ** 5), params.t_end), ref)
    assert 1e-3 <= e[1] <= 5e-2 and e[2] >= 1.5 * e[1] and e["r"] <= 3 * e[2]


def test_the_track_keeps_its_grid_under_any_step(quick):
    # steps of 0.4 h and 0.6 h (no step of h, then one) with the wheels moving as z + v t give the state
    # that one step of h gives (rounding: the extrapolation's sums); before the grid point the outputs are
    # the last step's forces extrapolated to the communication point
    _, params, _ = quick
    h = params["track"]["h"]
    one, two = _components(params)["track"], _components(params)["track"]
    z, v = np.array([2e-5, 1e-5]), np.array([1e-3, -2e-3])
    for tr in (one, two):
        for i in (0, 1):
            tr.inputs[f"z_{i + 1}"], tr.inputs[f"v_{i + 1}"] = float(z[i]), float(v[i])
    one.do_step(0.0, h)
    two.do_step(0.0, 0.4 * h)
    assert two.n == 0 and two.t_comm == 0.4 * h
    for i in (0, 1):
        two.inputs[f"z_{i + 1}"] = float(z[i] + v[i] * 0.4 * h)
    two.do_step(0.4 * h, 0.6 * h)
    assert two.n == 1 and np.allclose(two.F, one.F, rtol=1e-12, atol=0) and np.all(one.F > 0)
    a, b = one.section.step_state(), two.section.step_state()
    assert np.allclose(a["u"], b["u"], rtol=0, atol=1e-12 * np.abs(a["u"]).max())
    with pytest.raises(InputError, match=r"current communication point \[s\] must continue from"):
        two.do_step(0.0, h)


def test_the_power_bond_components_roll_back_and_refuse_without_loss(quick):
    _, params, _ = quick
    h = params["track"]["h"]
    comps = _components(params)
    t = 0.0
    for dt in (h, 1.7 * h, 2.3 * h):
        for i in (1, 2):
            comps["track"].inputs[f"z_{i}"] = comps["vehicle"].outputs[f"z_{i}"]
            comps["track"].inputs[f"v_{i}"] = comps["vehicle"].outputs[f"v_{i}"]
            comps["vehicle"].inputs[f"F_{i}"] = comps["track"].outputs[f"F_{i}"] + 1e4
        for c in comps.values():
            c.do_step(t, dt)
        t += dt
    saved = {k: c.get_state() for k, c in comps.items()}
    for c in comps.values():
        c.do_step(t, 1.3 * h)
    after = {k: dict(c.outputs) for k, c in comps.items()}
    for k, c in comps.items():
        c.set_state(saved[k])
        c.do_step(t, 1.3 * h)
        assert c.outputs == after[k]  # (the track's absorbing ends are in its state)
    # a step that would carry a wheel off the section is refused, and the state is as before
    tr = comps["track"]
    before = tr.get_state()
    with pytest.raises(InputError, match="a wheel leaves the section"):
        tr.do_step(tr.t_comm, 10.0)
    assert tr.get_state() == before
    # the native FMUs keep a fixed step; the power-bond track takes the Timoshenko rail
    with pytest.raises(ParameterError, match="the power-bond coupling"):
        tr.export()
    with pytest.raises(ParameterError, match="the power-bond coupling"):
        comps["vehicle"].export()
    eb = TrackModel()
    for k, v in {**params["track"], "model": 2}.items():
        eb.set_parameter(k, v)
    with pytest.raises(ParameterError, match=r"takes the Timoshenko rail \(model = 1\)"):
        eb.initialize(0.0)


def test_the_power_bond_fmus_as_a_variable_step_master_drives_them(quick, tmp_path):
    # the pythonfmu FMUs through fmpy from a start time of 3.7 s, with steps of 1 h to 3 h: they equal the
    # in-process components under the same steps (the FMUs run the same Python: bit for bit here); get/set
    # state rolls back exactly; a step that would carry a wheel off the section is fmi2Discard with the
    # reason, and the instance steps on from where it was
    pytest.importorskip("pythonfmu")
    from fmpy.fmi1 import FMICallException

    from fmu_helpers import Slave
    from infinite_beam.fmu.build import build_fmu

    _, params, _ = quick
    h, t0 = params["track"]["h"], 3.7
    fmus = {c: build_fmu(c, tmp_path) for c in ("vehicle", "track")}
    sl = {c: Slave(fmus[c], c, params=params[c], start_time=t0) for c in fmus}
    lib = {c: comp for c, comp in _components(params).items()}
    for c in lib.values():
        c.initialize(t0)
    steps = h * np.random.default_rng(5).uniform(1.0, 3.0, 60)

    def run(dts, t):
        for dt in dts:
            for a, x, b, y, _ in ecco.connections(2):
                sl[b].set(**{y: sl[a].get(x)[0]})
                lib[b].inputs[y] = lib[a].outputs[x]
            for c in sl:
                sl[c].s.doStep(t, dt)
                lib[c].do_step(t, dt)
            t += dt
        return t

    t = run(steps[:30], t0)
    saved = {c: sl[c].s.getFMUstate() for c in sl}
    lib_saved = {c: lib[c].get_state() for c in lib}
    t_end = run(steps[30:], t)
    after = list(sl["track"].get("F_1", "F_2", "w_1"))
    assert after == [lib["track"].outputs[k] for k in ("F_1", "F_2", "w_1")] and after[0] > 0
    for c in sl:
        sl[c].s.setFMUstate(saved[c])
        lib[c].set_state(lib_saved[c])
    run(steps[30:], t)
    assert list(sl["track"].get("F_1", "F_2", "w_1")) == after
    with pytest.raises(FMICallException) as exc:
        sl["track"].s.doStep(t_end, 10.0)
    assert exc.value.status == 2 and any("a wheel leaves the section" in m for _, m in sl["track"].log)
    sl["track"].s.doStep(t_end, h)  # (steps on)


def test_ecco_settings_are_checked():
    h = 5e-5
    s = ecco.EccoSettings().resolved(h)
    assert (s.step_size, s.min_step_size, s.max_step_size) == (h, h, 2 * h)
    with pytest.raises(ParameterError, match=r"ECCO's smallest step min_step_size \[s\] must be"):
        ecco.EccoSettings(min_step_size=0.5 * h).resolved(h)
    with pytest.raises(ParameterError, match=r"ECCO's rel_tolerance \[-\] must be"):
        ecco.EccoSettings(rel_tolerance=0.0).resolved(h)


def test_ecco_in_libcosim(quick, tmp_path):
    # the pythonfmu vehicle and track in libcosim's ECCO (the structure file's two bonds): it chooses
    # steps from h to its largest, 2 h; the FMUs equal the in-process components under the same steps
    # (measured 3.9e-12 of the peak), and the run is 1.9e-2 from the monolithic solver in 2283 steps (fixed h:
    # 2450 steps, 1.9e-2)
    pytest.importorskip("pythonfmu")
    pytest.importorskip("libcosimpy")
    from infinite_beam.fmu.build import build_fmu

    _, params, ref = quick
    h = params["track"]["h"]
    fmus = {c: build_fmu(c, tmp_path) for c in ("vehicle", "track")}
    path = ecco.write_osp(params, fmus, tmp_path / "ecco")
    text = path.read_text()
    assert "<Algorithm>ecco</Algorithm>" in text and text.count('powerBond="contact_') == 4
    osp = ecco.read_osp(path)
    assert osp["settings"] == ecco.EccoSettings().resolved(h)
    run = ecco.run_osp(path, params.t_end)
    steps = run["steps"] / h
    # (ECCO chooses the last step too: it ends at or beyond t_end)
    assert run["t"][-2] < params.t_end <= run["t"][-1] and steps.min() >= 1 - 1e-9 and steps.max() <= 2 + 1e-9
    assert steps.max() > 1.5  # it did vary the step
    same = ecco.run_in_process(params, run["steps"], run["t"][-1])
    scale = np.max(np.abs(ref.F[0]))
    assert np.max(np.abs(same["F_1"] - run["F_1"])) <= 1e-9 * scale
    assert _error(run, ref) <= 5e-2 and steps.size < round(params.t_end / h)


def test_the_shipped_ecco_structure_is_the_example_case():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    params = component_parameters(Case.load(root / "examples" / "vehicle_track.toml"), coupling=5)
    assert (root / "examples" / "cosim" / "ecco" / "OspSystemStructure.xml").read_text() == ecco.structure_text(params)


def test_cosim_cli_runs_ecco(tmp_path, capsys):
    pytest.importorskip("pythonfmu")
    pytest.importorskip("libcosimpy")
    cfg = tmp_path / "case.toml"
    cfg.write_text('[support]\nkind = "continuous"\n[irregularity]\nkind = "none"\n[run]\ndt = 1e-4\nramp = 0.02\n'
                   't_end = 0.03\nsnapshots = 0\n[section]\nelement_size = 0.1\n')
    assert main(["cosim", "--config", str(cfg), "--masters", "ecco", "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "ecco" in out and "(the power bonds: " in out and "variable steps)" in out
    assert (tmp_path / "o" / "ecco" / "OspSystemStructure.xml").is_file() and (tmp_path / "o" / "cosim.png").stat().st_size > 0
    text = (tmp_path / "o" / "ecco" / "OspSystemStructure.xml").read_text()
    assert "<MaximumStepSize>0.0002</MaximumStepSize>" in text  # (the default 2 h)
    assert main(["cosim", "--config", str(cfg), "--masters", "ecco", "--ecco-max-step", "5e-4", "--ecco-tolerance",
                 "1e-3", "--out", str(tmp_path / "p")]) == 0
    text = (tmp_path / "p" / "ecco" / "OspSystemStructure.xml").read_text()
    assert "<MaximumStepSize>0.0005</MaximumStepSize>" in text and "<RelativeTolerance>0.001</RelativeTolerance>" in text
    capsys.readouterr()
    assert main(["cosim", "--config", str(cfg), "--masters", "ecco", "--native", "--out", str(tmp_path / "n")]) == 2
    assert "master ecco runs the power-bond system" in capsys.readouterr().err
    assert main(["cosim", "--config", str(cfg), "--masters", "ecco", "--ecco-max-step", "5e-5", "--out",
                 str(tmp_path / "q")]) == 2
    assert "ECCO's largest step max_step_size [s] must be" in capsys.readouterr().err
    assert main(["cosim", "--config", str(cfg), "--masters", "python", "--ecco-tolerance", "1e-3", "--out",
                 str(tmp_path / "r")]) == 2
    assert "add ecco to --masters" in capsys.readouterr().err
