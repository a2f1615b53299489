"""A stiffness of the user's own (docs/user-stiffness.md): a function K(s), a table from CSV, the
layered ground; through the fit, the port, the command line and the native FMU, each against an
exact yardstick."""
import json
import warnings

import numpy as np
import pytest

from infinite_beam import ParameterError, uic60
from infinite_beam.cli import main
from infinite_beam.ground import LayeredGround
from infinite_beam.point_stiffness import PointStiffness, write_stiffness_csv
from infinite_beam.ports import TimoshenkoBoundary, port_response
from infinite_beam.rational import fit_stiffness
from infinite_beam.reference.loads import rectangular_pulse
from infinite_beam.stiffness import stiffness_laplace

# a damped track (the table's weights and errors are on the frequency axis, where an undamped bed's
# receptance is infinite at omega~1): the 60E1 rail on b = 4.375e6 N/m^2, c = 1e4 N s/m^2
TRACK = uic60(b=4.375e6, c=1e4)
SPRING, H, T_END = 5e8, 1e-7, 4.5e-3
PULSE = rectangular_pulse(1.0, 1e-6)


def _rel(w, ref):
    return float(np.linalg.norm(w - ref) / np.linalg.norm(ref))


@pytest.fixture(scope="module")
def exact():
    return PointStiffness.from_beam(TRACK).exact_response(PULSE, spring=SPRING, t_end=T_END, dt=H)


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "track.csv"
    PointStiffness.from_beam(TRACK).to_csv(path)
    return path


def test_the_beam_as_a_point_stiffness_is_fitted_as_the_beam_bit_for_bit():
    # the same data through the same engine (rational.problem.BeamStiffness and PointStiffness share
    # the protocol): the fits are one
    a = fit_stiffness(TRACK, spring=SPRING)
    b = fit_stiffness(PointStiffness.from_beam(TRACK), spring=SPRING)
    assert a.order == b.order
    for x, y in zip(a.pole_residue, b.pole_residue):
        assert np.array_equal(x, y)
    assert a.c_inf == b.c_inf and a.report["impulse_error"] == b.report["impulse_error"]


def test_a_table_read_back_is_the_stiffness_written(table):
    src = PointStiffness.from_beam(TRACK)
    tab = PointStiffness.from_csv(table, c_inf=src.c_inf)
    assert tab.on_axis and tab.K0 == src.K0
    assert np.array_equal(tab.omega, src.omega)
    assert np.array_equal(tab.axis(tab.omega), src.axis(src.omega))  # %.17g: exact round trip


@pytest.mark.parametrize("h", [None, 1e-7, 2e-5])
def test_a_table_written_with_the_fit_line_gives_the_beam_fit_and_response_bit_for_bit(tmp_path, h):
    # the round trip (the built-in K written to CSV and read back: the same fit and response,
    # <= 1e-9): an axis table cannot give it (the beam's fit weighs and measures on s = 1/horizon + i w,
    # the test below), the table with that line does, exactly
    src = PointStiffness.from_beam(TRACK, h=h)
    path = src.to_csv(tmp_path / "line.csv", sigma=1.0 / 0.01)  # FIT_DEFAULTS.horizon = 0.01 s
    tab = PointStiffness.from_csv(path, c_inf=src.c_inf)
    assert not tab.on_axis and tab.K0 == src.K0
    a, b = fit_stiffness(TRACK, spring=SPRING, h=h), fit_stiffness(tab, spring=SPRING, h=h)
    assert a.order == b.order
    for x, y in zip(a.pole_residue, b.pole_residue):
        assert np.array_equal(x, y)
    step = h or H
    ra, rb = (port_response(TimoshenkoBoundary(f, h=step), PULSE, t_end=1e-3) for f in (a, b))
    assert np.array_equal(ra.w, rb.w)
    axis = fit_stiffness(PointStiffness.from_csv(src.to_csv(tmp_path / "axis.csv"), c_inf=src.c_inf),
                         spring=SPRING, h=h)
    assert not all(np.array_equal(x, y) for x, y in zip(a.pole_residue, axis.pole_residue))


def test_a_table_line_is_used_on_its_line_only_and_refused_by_name(tmp_path):
    src = PointStiffness.from_beam(TRACK)
    path = src.to_csv(tmp_path / "line.csv", sigma=100.0)
    tab = PointStiffness.from_csv(path, c_inf=src.c_inf)
    s = 100.0 + 1j * src.omega[:5]
    assert np.array_equal(tab.laplace(s), src.laplace(s))
    with pytest.raises(ParameterError, match=r"line Re s = sigma = 100 1/s.*horizon = 0.01 s"):
        fit_stiffness(tab, spring=SPRING, horizon=0.02)
    with pytest.raises(ParameterError, match="at its rows only"):
        tab.laplace(100.0 + 1j * (src.omega[:2] + 1.0))
    with pytest.raises(ParameterError, match="no exact yardstick"):
        tab.exact_response(PULSE, t_end=1e-3, dt=H)
    text = path.read_text().splitlines()
    header, rows = text[0], text[1:]
    n = len(rows) // 2
    for body, match in ((rows[:n] + rows[n + 1:], "missing omega = 0 rad/s"),
                        (rows + [rows[-1].rsplit(",", 1)[0] + ",50"], "one value > 0"),
                        (rows[:n] + [r.rsplit(",", 1)[0] + ",-1" for r in rows[n:]], "one value > 0"),
                        (rows + ["1e9," + rows[-1].split(",", 1)[1]],
                         "is not an axis row")):
        bad = tmp_path / "bad.csv"
        bad.write_text("\n".join([header, *body]) + "\n")
        with pytest.raises(ParameterError, match=match):
            PointStiffness.from_csv(bad, c_inf=1.0)
    bad.write_text("omega,re,im,s\n" + "\n".join(r for r in rows) + "\n")
    with pytest.raises(ParameterError, match="or omega,re,im,sigma"):
        PointStiffness.from_csv(bad, c_inf=1.0)


def test_the_command_line_writes_a_line_table_whose_fit_is_the_function_fit(tmp_path, capsys):
    path = tmp_path / "k.csv"
    assert main(["stiffness", "--b", "4.375e6", "--c", "1e4", "--omega-max", "4.6e4", "--omega-step", "500",
                 "--sigma", "100", "--out", str(path)]) == 0
    c_inf = PointStiffness.from_beam(TRACK).c_inf
    assert main(["fit", "--data", str(path), "--c-inf", repr(c_inf), "--spring", "5e8", "--order", "12",
                 "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    grid = 500.0 * np.arange(1, 93)  # the table's rows above omega = 0
    ref = fit_stiffness(PointStiffness.from_function(lambda s: stiffness_laplace(TRACK, s), c_inf=c_inf,
                                                     omega=grid), spring=SPRING, order=12)
    assert cli["impulse_error"] == ref.report["impulse_error"]
    assert np.array_equal(cli["P"], ref.P) and np.array_equal(cli["Q"], ref.Q)
    assert main(["stiffness", "--omega-max", "10", "--omega-step", "1", "--sigma", "-1"]) == 2
    assert "--sigma (the line Re s) [1/s] must be finite and in (0, inf); received -1.0" in capsys.readouterr().err


def test_a_table_fit_steps_within_the_tolerance_of_the_exact_response(table, exact):
    # the fit of the table measures its impulse and step errors on the frequency axis (sigma = 0);
    # measured: M = 12, 5.7e-5 from the exact response (the beam's own fit: M = 11, 9.0e-5)
    tab = PointStiffness.from_csv(table, c_inf=PointStiffness.from_beam(TRACK).c_inf)
    fit = fit_stiffness(tab, spring=SPRING, h=H)
    assert fit.report["impulse_error"] <= 1e-4 and fit.report["step_error"] <= 1e-4
    r = port_response(TimoshenkoBoundary(fit, h=H), PULSE, t_end=T_END)
    assert _rel(r.w, exact.w) <= 1e-4


def test_a_table_warns_what_it_estimates(table):
    # without the row at omega = 0 and without c_inf: both estimated, both said
    rows = np.loadtxt(table, delimiter=",", skiprows=1)
    short = table.parent / "short.csv"
    write_stiffness_csv(short, rows[1:, 0], rows[1:, 1] + 1j * rows[1:, 2])
    with pytest.warns(UserWarning) as caught:
        tab = PointStiffness.from_csv(short)
    text = " ".join(str(w.message) for w in caught)
    assert "extrapolated" in text and "estimated" in text
    src = PointStiffness.from_beam(TRACK)
    assert tab.K0 == pytest.approx(src.K0, rel=1e-3)  # the lowest rows lie 2 decades below omega~1
    assert tab.c_inf == pytest.approx(src.c_inf, rel=1e-2)  # measured 0.2 %: 10 omega~2 is near the asymptote
    assert len(tab.notes) == 2


@pytest.mark.parametrize("text, match", [
    ("w,re,im\n", r"header omega,re,im"),
    ("omega,re,im\n" + "1,2,x\n" * 9, r"every value must be a number"),
    ("omega,re,im\n" + "".join(f"{i},1,1\n" for i in range(5)), r">= 8 rows"),
    ("omega,re,im\n" + "".join(f"{i % 4},1,1\n" for i in range(9)), r"each value must occur once"),
    ("omega,re,im\n" + "".join(f"{i - 1},1,1\n" for i in range(9)), r"must be >= 0"),
    ("omega,re,im\n" + "".join(f"{i},1,nan\n" for i in range(9)), r"must be finite"),
    ("omega,re,im\n" + "".join(f"{i},1e6,{1e5 if i == 5 else -1e5}\n" for i in range(9)), r"not passive.*omega = 1 "
     r"rad/s \(7 of 8 rows\).*sign convention"),
])
def test_a_bad_table_is_refused_by_name(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ParameterError, match=match), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        PointStiffness.from_csv(path, c_inf=1.0)


def test_a_table_active_at_a_few_frequencies_is_taken_with_a_warning(tmp_path):
    # noise where Im K is small: noted, and the fit enforces passivity
    path = tmp_path / "noisy.csv"
    path.write_text("omega,re,im\n" + "".join(f"{i},1e6,{-1e5 if i == 5 else 1e5 * i}\n" for i in range(9)))
    with pytest.warns(UserWarning, match=r"not passive everywhere: Im K = -1e\+05 N/m < 0 at omega = 5 rad/s"):
        PointStiffness.from_csv(path, c_inf=1.0)


def test_a_table_has_no_exact_yardstick_and_says_why(table):
    tab = PointStiffness.from_csv(table, c_inf=1.0)
    with pytest.raises(ParameterError, match="no exact yardstick"):
        tab.exact_response(PULSE, t_end=1e-3, dt=1e-6)
    with pytest.raises(ParameterError, match="frequency axis only"):
        tab.laplace(np.array([1.0 + 1j]))


def test_the_ground_bed_is_passive_and_statically_the_series_of_its_springs():
    g = LayeredGround()
    K_g, C_g, dM = g.cone
    assert dM == 0.0  # nu = 0.3 <= 1/3: no trapped mass
    assert g.static_bed == pytest.approx(1.0 / (1.0 / g.k_l + g.spacing / K_g), rel=1e-14)
    w = np.logspace(0, 6, 400)
    k, _ = g.bed(1j * w)
    assert np.all(k.imag > 0)  # the layer's and the half-space's dashpots take energy at every frequency
    K = g.rail_stiffness(uic60()).axis(w)
    assert np.all(K.imag > 0)
    # a frequency-independent Kelvin bed through the same path is the built-in stiffness to rounding
    s = np.array([0.0, 30j, 2.0 + 800j, 4e4j])
    kelvin = stiffness_laplace(uic60(b=0.0), s, bed=lambda s: (4e7 + 1e5 * s, 1e5))
    assert np.array_equal(kelvin, stiffness_laplace(uic60(b=4e7, c=1e5), s))


def test_the_rail_on_the_layered_ground_steps_within_the_fit_tolerance_of_its_exact_response():
    # the fit tolerance 1e-4 (the target was 1e-3); measured 2.1e-5 (1 ms pulse, h = 2e-5) and 9.1e-5 (1 us pulse, h = 1e-7)
    src = LayeredGround().rail_stiffness(uic60())
    h, load = 2e-5, rectangular_pulse(1.0, 1e-3)
    fit = fit_stiffness(src, h=h)
    r = port_response(TimoshenkoBoundary(fit, h=h), load, t_end=2e-2)
    assert _rel(r.w, src.exact_response(load, t_end=2e-2, dt=h).w) <= 1e-4


def test_the_command_line_fits_and_steps_a_table_as_the_library(table, tmp_path, capsys):
    c_inf = PointStiffness.from_beam(TRACK).c_inf
    out = tmp_path / "r.csv"
    args = ["--data", str(table), "--c-inf", repr(c_inf), "--spring", "5e8"]
    assert main(["response", *args, "--dt", "1e-7", "--t-end", "1e-3", "--out", str(out)]) == 0
    fit = fit_stiffness(PointStiffness.from_csv(table, c_inf=c_inf), spring=SPRING, h=1e-7)
    ref = port_response(TimoshenkoBoundary(fit, h=1e-7), PULSE, t_end=1e-3)
    assert np.array_equal(np.loadtxt(out, delimiter=",", skiprows=1)[:, 1], ref.w)
    assert main(["fit", *args, "--json"]) == 0
    assert capsys.readouterr().out.count('"P"') == 1
    for argv, match in ((["fit", "--data", str(table), "--b", "0"], "leave out --b"),
                        (["fit", "--data", str(table), "--method", "paper"], "paper's fit"),
                        (["response", "--data", str(table), "--exact", "--out", str(tmp_path / "x.csv")],
                         "no exact yardstick"),
                        (["fit", "--c-inf", "1"], "belongs to --data"),
                        (["build-fmu", "--data", str(table)], "--data builds a --native FMU")):
        assert main(argv) == 2
        assert match in capsys.readouterr().err


def test_a_native_fmu_of_a_table_runs_in_fmpy_within_the_tolerance_of_the_exact_response(table, tmp_path, exact):
    # measured 8.6e-5 (M = 14, the asymptote estimated from the table); the moment port stays the beam's
    fmpy = pytest.importorskip("fmpy")
    fmu = tmp_path / "user.fmu"
    assert main(["build-fmu", "--native", "--data", str(table), "--k", "5e8", "--h", "1e-7",
                 "--pulse-impulse", "1", "--pulse-duration", "1e-6", "--out", str(fmu)]) == 0
    assert "force port: the point stiffness track.csv" in fmpy.read_model_description(str(fmu)).description
    r = fmpy.simulate_fmu(str(fmu), stop_time=T_END, output_interval=H, output=["w"])
    assert _rel(r["w"], exact.w) <= 1e-4


def test_the_example_shows_the_response_error_below_the_noise_of_a_measurement():
    # examples/user_stiffness.py: the ground model measured with 0.1, 1 and 5 % noise on the receptance;
    # measured response errors 2.1e-4, 1.6e-3, 8.4e-3 (a fifth of the noise), 2.8e-5 without noise
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "user_stiffness.py"
    spec = importlib.util.spec_from_file_location("user_stiffness", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    rows = example.main([])
    errors = {name: err for name, _, _, err in rows}
    assert errors["the ground model K(s) (exact)"] <= 1e-4 and errors["measured, noise 0 %"] <= 1e-4
    for noise in (0.1, 1, 5):
        assert errors[f"measured, noise {noise:g} %"] <= 0.5 * noise / 100


# ---------------------------------------------------------------- an end of your own (2 x 2 tables)
END_H, END_T = 1e-7, 1e-3
END_PULSE = rectangular_pulse(1.0, 1e-6)


@pytest.fixture(scope="module")
def end_table(tmp_path_factory):
    # the end of the damped track (TRACK) on the end fit's own grid, with the static row
    from infinite_beam.end_stiffness import end_stiffness
    from infinite_beam.end_table import write_end_table
    from infinite_beam.rational.grids import fit_grid

    w = np.concatenate([[0.0], fit_grid(TRACK, model="timoshenko", h=END_H, horizon=0.01, shift=0.0, tol=1e-4)])
    path = tmp_path_factory.mktemp("end") / "end.csv"
    write_end_table(path, w, end_stiffness(TRACK, w))
    return path


@pytest.fixture(scope="module")
def end_exact():
    from infinite_beam.reference.end_yardstick import end_response

    return end_response(TRACK, force=END_PULSE, t_end=END_T, dt=END_H)


def test_an_end_table_fit_steps_within_the_tolerance_of_the_exact_end(end_table, end_exact):
    # the table of the built-in end, its asymptote the rail's (end_stiffness.end_asymptote); measured over
    # 4.5 ms: M = 27, w 6.2e-6, phi 2.2e-5 (the end's own fit: M = 25, 6.6e-6, 2.9e-5)
    from infinite_beam.end_table import fit_end_table
    from infinite_beam.ports import held_samples
    from infinite_beam.ports.end import EndBoundary

    fit = fit_end_table(end_table, uic60(), h=END_H)
    assert fit.check()["passive"] and fit.report["impulse_error"] <= 1e-4
    n = int(round(END_T / END_H))
    w, phi = EndBoundary(fit, h=END_H).run(held_samples(END_PULSE, END_H, n), np.zeros(n))
    assert _rel(np.concatenate([[0.0], w]), end_exact.w) <= 1e-4
    assert _rel(np.concatenate([[0.0], phi]), end_exact.phi) <= 1e-4


def test_a_bad_end_table_is_refused_by_name(end_table, tmp_path):
    from infinite_beam.end_table import read_end_table, write_end_table

    w, S, S0, notes = read_end_table(end_table)
    assert notes == () and np.array_equal(S0, S0.real)
    bad = tmp_path / "minus.csv"
    write_end_table(bad, w, S.conj())  # the other sign convention
    with pytest.raises(ParameterError, match=r"not passive.*sign convention"):
        read_end_table(bad)
    (tmp_path / "point.csv").write_text(end_table.read_text().replace("s11_re", "re", 1))
    with pytest.raises(ParameterError, match=r"header omega,s11_re,s11_im"):
        read_end_table(tmp_path / "point.csv")
    write_end_table(tmp_path / "nozero.csv", w, S)
    assert "extrapolated" in read_end_table(tmp_path / "nozero.csv")[3][0]


def test_the_command_line_steps_an_end_table_as_the_library_and_refuses_what_does_not_apply(end_table, tmp_path,
                                                                                            capsys):
    from infinite_beam.end_table import fit_end_table
    from infinite_beam.ports import held_samples
    from infinite_beam.ports.end import EndBoundary

    out = tmp_path / "end.csv"
    argv = ["end-response", "--data", str(end_table), "--force-impulse", "1", "--dt", "1e-7", "--t-end", "2e-4"]
    assert main([*argv, "--out", str(out)]) == 0
    n = 2000
    w, _ = EndBoundary(fit_end_table(end_table, uic60(), h=1e-7), h=1e-7).run(held_samples(END_PULSE, 1e-7, n),
                                                                               np.zeros(n))
    assert np.array_equal(np.loadtxt(out, delimiter=",", skiprows=1)[1:, 1], w)
    for extra, match in ((["--exact"], "no exact yardstick"), (["--b", "0"], "leave out --b"),
                         (["--support", "discrete"], "leave out --support discrete")):
        assert main([*argv, *extra, "--out", str(tmp_path / "x.csv")]) == 2
        assert match in capsys.readouterr().err


def test_a_native_end_fmu_of_an_end_table_runs_in_fmpy_within_the_tolerance_of_the_exact_end(end_table, end_exact,
                                                                                            tmp_path):
    fmpy = pytest.importorskip("fmpy")
    from fmpy.fmi2 import FMU2Slave

    fmu = tmp_path / "end.fmu"
    assert main(["build-fmu", "--end", "--native", "--data", str(end_table), "--h", "1e-7", "--out", str(fmu)]) == 0
    md = fmpy.read_model_description(str(fmu))
    assert "the end stiffness of the table end.csv" in md.description
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = fmpy.extract(str(fmu), unzipdir=str(tmp_path / "x"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="end")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    n = int(round(END_T / END_H))
    F = PULSE(END_H * np.arange(n) + 0.5 * END_H)
    w, phi = np.zeros(n + 1), np.zeros(n + 1)
    for k in range(n):
        s.setReal([vr["F"]], [F[k]])
        s.doStep(k * END_H, END_H)
        w[k + 1], phi[k + 1] = s.getReal([vr["w"], vr["phi"]])
    s.terminate()
    s.freeInstance()
    assert _rel(w, end_exact.w) <= 1e-4 and _rel(phi, end_exact.phi) <= 1e-4


def test_a_track_section_truncated_by_an_end_table_is_truncated_as_by_the_library_end(tmp_path):
    # the rail on b = 4e7, c = 1e5: its end as a table, fitted, as both ends of a 6 m section under a 1 ms
    # raised-cosine pulse at the centre, 0-20 ms, against a 90 m section (nothing returns in that time):
    # measured 1.197e-5 with the table's ends, 1.196e-5 with the library's own end fit
    from infinite_beam import raised_cosine_pulse, relative_l2_error
    from infinite_beam.end_stiffness import end_stiffness
    from infinite_beam.end_table import fit_end_table, write_end_table
    from infinite_beam.rational.grids import fit_grid
    from infinite_beam.track import TrackSection

    beam, h = uic60(b=4e7, c=1e5), 2e-5
    w = np.concatenate([[0.0], fit_grid(beam, model="timoshenko", h=h, horizon=0.01, shift=0.0, tol=1e-4)])
    path = write_end_table(tmp_path / "end.csv", w, end_stiffness(beam, w))
    load = raised_cosine_pulse(1.0, 1e-3, h)
    short = TrackSection(beam, length=6.0, element_size=0.05, h=h, end_fit=fit_end_table(path, beam, h=h))
    _, w6 = short.point_response(load, x=3.0, t_end=2e-2)
    _, w90 = TrackSection(beam, length=90.0, element_size=0.05, h=h).point_response(load, x=45.0, t_end=2e-2)
    assert relative_l2_error(w6, w90) <= 5e-5
