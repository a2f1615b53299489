"""Vehicles on a track section, solved monolithically (vehicle.py, vehicle_track.py,
impact.py, vehicle_track_case.py, the vehicle-track CLI). References: on a smooth
rail the steady state of two moving loads (the closed form of moving_load.py,
superposed) and the bogie's static wheel loads (statics by hand); the scalar
Hertz root (bracketing) for uncoupled contacts; Jenkins' P2 formula as a
plausibility check at a dipped joint."""
import json
from pathlib import Path

import numpy as np
import pytest

from infinite_beam import ParameterError, uic60
from infinite_beam.cli import main
from infinite_beam.vehicle_track.impact import equivalent_track, jenkins_p2, track_receptance
from infinite_beam.track.moving_load import steady_deflection
from infinite_beam.rational.cache import cached_fit
from infinite_beam.track.supports import DiscreteSupports
from infinite_beam.track.section import TrackSection
from infinite_beam.vehicle_track.vehicles import GRAVITY, Bogie
from infinite_beam.vehicle_track.solver import hertz_forces, simulate
from infinite_beam.vehicle_track.case import Case


def testhertz_forces_solve_the_contact_equations():
    rng = np.random.default_rng(3)
    k_H = np.array([9.4e10, 9.4e10, 5e10])
    # uncoupled contacts: the scalar roots
    C = np.diag([2e-9, 3e-9, 1e-9])
    d0 = np.array([1e-4, -1e-5, 5e-5])
    F = hertz_forces(d0, C, k_H, np.zeros(3))
    for i in range(3):
        Fi = hertz_forces(d0[i:i + 1], C[i:i + 1, i:i + 1], k_H[i:i + 1], np.zeros(1))[0]
        assert F[i] == pytest.approx(Fi, rel=1e-11, abs=1e-6)
    assert F[1] == 0.0
    for _ in range(20):  # coupled (symmetric positive definite compliance)
        A = rng.normal(size=(3, 3)) * 1e-9
        C = A @ A.T + np.diag(rng.uniform(1e-9, 3e-9, 3))
        d0 = rng.uniform(-5e-5, 2e-4, 3)
        F = hertz_forces(d0, C, k_H, rng.uniform(0, 1e5, 3))
        assert np.all(F >= 0)
        assert np.allclose(F, k_H * np.maximum(d0 - C @ F, 0) ** 1.5, rtol=0, atol=1e-9 * max(F.max(), 1.0))


def test_bogie_static_loads_by_hand():
    b = Bogie()
    assert b.static_wheel_loads == pytest.approx([0.5 * (98.1e3 + 1300 * GRAVITY) + 600 * GRAVITY] * 2, rel=1e-14)
    s = b.system()
    # the suspension carries the frame: a rigid lift of frame and wheels costs nothing
    assert np.allclose(s.K @ np.array([1.0, 1.0, 1.0, 0.0]), 0.0)
    assert np.allclose(s.K @ np.array([1.25, -1.25, 0.0, 1.0]), 0.0)  # and a rigid pitch
    with pytest.raises(ParameterError, match="primary stiffness k_1.*N/m"):
        Bogie(k_1=0.0)


def test_bogie_on_a_smooth_rail_is_two_moving_loads():
    # continuous Kelvin bed b = 4e7, c = 1e5; 50 m/s; measured: F within 1.5e-3 of the static wheel loads
    # and w under each wheel 2.6e-4 from the two superposed steady-state moving loads, 0.4-0.5 s
    beam, H, V, T = uic60(b=4e7, c=1e5), 5e-5, 50.0, 0.5
    bogie = Bogie()
    sec = TrackSection(beam, length=V * T + 12.0, element_size=0.05, h=H, end_fit=cached_fit(beam, kind="end", model="timoshenko", side="right", h=H))
    res = simulate(sec, bogie, speed=V, x0=6.0, t_end=T, ramp=0.2, snapshots=(0.25, 0.5))
    after = res.t >= 0.4
    W = bogie.static_wheel_loads
    assert np.max(np.abs(res.F[:, after] / W[:, None] - 1.0)) <= 3e-3
    two_a = 2 * bogie.half_wheelbase
    for i, xi_other in enumerate((two_a, -two_a)):  # the other wheel behind (xi > 0: ahead of a load)
        ws = steady_deflection(beam, load=W[0], speed=V) + steady_deflection(beam, load=W[0], speed=V, xi=xi_other)
        assert np.max(np.abs(res.w[i, after] / ws - 1.0)) <= 1e-3
    assert res.snapshots.shape == (2, sec.x.size)
    assert np.argmax(res.snapshots[1]) in range(sec.node(6.0 + V * 0.5 - 2.0), sec.node(6.0 + V * 0.5 + 2.0))


def test_steady_deflection_away_from_the_load_is_hetenyis():
    beam = uic60(b=4e7)
    beta = (4e7 / (4 * beam.EI)) ** 0.25
    for x in (0.5, 1.0, 2.5):
        exact = 1e5 * beta / (2 * 4e7) * np.exp(-beta * x) * (np.cos(beta * x) + np.sin(beta * x))
        assert steady_deflection(beam, load=1e5, speed=0.0, xi=-x, model="euler-bernoulli") == \
            pytest.approx(exact, rel=1e-9)


def test_equivalent_track_and_jenkins():
    rail, sup = uic60(b=0.0), DiscreteSupports()
    eq = equivalent_track(rail, sup)
    # the static track stiffness under a wheel at mid-span: from the Bloch waves, against the FE section
    # (a long clamped section, 5 cm elements; 1.087 mm under 100 kN, test_supports): 9.2e7 N/m
    assert eq["K_t"] == pytest.approx(1e5 / 1.0871137e-3, rel=2e-3)
    assert 100.0 < eq["M_t"] < 400.0 and eq["C_t"] > 0  # measured 221 kg, 7.7e4 N s/m
    # the formula by hand for round numbers
    P2 = jenkins_p2(1e5, 0.01, 30.0, 500.0, K_t=1e8, C_t=5e4, M_t=200.0)
    M = 700.0
    assert P2 == pytest.approx(1e5 + 0.3 * np.sqrt(500 / M) * (1 - 5e4 * np.pi / (4 * np.sqrt(1e8 * M)))
                               * np.sqrt(1e8 * 500), rel=1e-14)
    assert abs(track_receptance(rail, [1e-3], sup)[0].imag) < 1e-6 * abs(track_receptance(rail, [1e-3], sup)[0])


def test_dipped_joint_p1_p2_against_jenkins_and_converged():
    # the example case (examples/vehicle_track.toml) at 20 m/s: measured P1 98.3 kN, P2 90.5 kN,
    # Jenkins 92.6 kN (0.98); dt halved: P1 98.1, P2 90.5 (tests/benchmarks/dipped_joint.py)
    cfg = Case({}).with_({"vehicle.speed": 20.0, "run.snapshots": 0})
    rows = []
    for dt in (5e-5, 2.5e-5):
        c = cfg.with_({"run.dt": dt})
        built, res = c.run()
        rows.append(c.metrics(built, res))
    m = rows[0]
    assert m["P1"] > m["P2"] > m["P0"] and m["contact_lost"] == 0.0
    assert 0.8 < m["P2"] / m["P2_jenkins"] < 1.2
    for key in ("P1", "P2"):
        assert abs(rows[1][key] / m[key] - 1.0) < 1e-2


def test_vehicle_track_cli(tmp_path):
    cfg = tmp_path / "case.toml"
    cfg.write_text('[support]\nkind = "continuous"\nb = 4e7\nc = 1e5\n[vehicle]\nkind = "wheel"\nspeed = 30.0\n'
                   '[irregularity]\nkind = "cosine-dip"\ndepth = 1e-3\nlength = 0.5\n'
                   '[run]\ndt = 1e-4\nramp = 0.1\nsettle = 0.05\nafter = 0.02\n[section]\nelement_size = 0.1\n')
    out = tmp_path / "out"
    assert main(["vehicle-track", "--config", str(cfg), "--set", "vehicle.speed=40", "--quiet", "--out",
                 str(out)]) == 0
    for name in ("results.csv", "snapshots.csv", "summary.json", "contact_forces.png", "displacements.png",
                 "snapshots.png"):
        assert (out / name).stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"]["vehicle"]["speed"] == 40.0 and summary["F_max"] > summary["P0"] > summary["F_min"]
    from infinite_beam.vehicle_track import compiled  # (run.engine "auto": the step loop that ran is said)

    assert summary["config"]["run"]["engine"] == "auto" and summary["engine"] == (compiled.backend()[0] or "numpy")
    header = (out / "results.csv").read_text().splitlines()[0]
    assert header == "t,x,F1,w1,r1,z_w"
    cfg.write_text('[vehicle]\nkind = "bogie"\nspeeed = 3.0\n')
    assert main(["vehicle-track", "--config", str(cfg), "--out", str(out)]) == 2
    with pytest.raises(ParameterError, match=r"unknown key\(s\) \['speeed'\] in \[vehicle\]"):
        Case({"vehicle": {"speeed": 3.0}})


def test_the_docs_list_every_case_setting_as_the_library_defines_it():
    # docs/vehicle-track.md carries the table of vehicle_track.settings.SETTINGS, regenerated with
    # settings.markdown_table() when a setting changes
    from infinite_beam.vehicle_track.settings import markdown_table

    text = (Path(__file__).resolve().parents[1] / "docs" / "vehicle-track.md").read_text()
    block = text.split("<!-- settings -->\n", 1)[1].split("\n<!-- /settings -->", 1)[0]
    assert block == markdown_table()


def test_a_case_refuses_a_missing_required_setting_and_a_value_out_of_range():
    with pytest.raises(ParameterError, match=r"kind = 'cosine-dip' needs length \[m\]"):
        Case({"irregularity": {"kind": "cosine-dip", "depth": 1e-3}})
    with pytest.raises(ParameterError, match=r"\[support\] k_p \[N/m\] must be finite and in \(0, inf\); received -1"):
        Case({}).with_({"support.k_p": -1.0})
    with pytest.raises(ParameterError, match=r"\[irregularity\] seed \[-\] must be an integer >= 0; received -3"):
        Case({"irregularity": {"kind": "roughness", "seed": -3}})
    case = Case({})
    assert case.with_({"vehicle.speed": 60.0})["vehicle"]["speed"] == 60.0 and case["vehicle"]["speed"] == 40.0
    with pytest.raises(TypeError):
        case["vehicle"]["speed"] = 1.0  # read-only: a changed case is a new one


def test_the_cosimulation_fmus_take_the_case_settings():
    # one source: each FMU parameter that is a case setting has its unit, range and (but for the
    # FMU's own defaults of the track FMU's irregularity) its default
    from infinite_beam.cosim.models import TRACK_PARAMETERS, VEHICLE_PARAMETERS
    from infinite_beam.vehicle_track.settings import FMU_CODES, SETTINGS

    names = {"vehicle": {**{n: f"vehicle.{n}" for n in ("m_w", "M_b", "J_b", "k_1", "c_1", "W_c", "m", "W")},
                         "kind": "vehicle.kind", "ramp": "run.ramp", "h": "run.dt"},
             "track": {**{n: f"rail.{n}" for n in ("E", "nu", "I", "A", "rhoA", "kappa")}, "model": "rail.model",
                       **{n: f"support.{n}" for n in ("b", "c", "spacing", "k_p", "c_p", "m_s", "k_b", "c_b")},
                       "support": "support.kind", "element_size": "section.element_size", "k_H": "vehicle.k_H",
                       "angle": "irregularity.angle", "ramp_length": "irregularity.ramp_length"}}
    for table, fmu in (("vehicle", VEHICLE_PARAMETERS), ("track", TRACK_PARAMETERS)):
        for name, key in names[table].items():
            p, s = fmu[name], SETTINGS[key]
            assert p.unit == s.unit, name
            if s.type == "String":
                assert p.default == FMU_CODES[key][s.default] and set(p.range) == set(FMU_CODES[key].values())
            else:
                assert (p.default, p.range) == (s.default, s.range), name


def test_the_results_file_is_written_in_chunks_with_the_same_text(tmp_path):
    # VehicleTrackResult.write_csv formats chunk rows at a time (bounded memory for long runs): any chunk
    # size gives the same file, byte for byte
    from infinite_beam.vehicle_track.solver import VehicleTrackResult

    rng = np.random.default_rng(1)
    n = 103
    res = VehicleTrackResult(t=np.arange(n) * 5e-5, x=rng.normal(size=n), F=rng.normal(size=(2, n)),
                             w=rng.normal(size=(2, n)), r=rng.normal(size=(2, n)), q=rng.normal(size=(4, n)),
                             names=("z_1", "z_2", "z_b", "theta_b"), snapshot_t=np.zeros(0),
                             snapshots=np.zeros((0, 0)), section_x=np.zeros(0))
    one = res.write_csv(tmp_path / "one.csv", chunk=n).read_bytes()
    assert res.write_csv(tmp_path / "seven.csv", chunk=7).read_bytes() == one
    assert res.write_csv(tmp_path / "default.csv").read_bytes() == one
    assert one.count(b"\n") == n + 1
