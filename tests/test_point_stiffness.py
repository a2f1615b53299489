"""A stiffness of the user's own (docs/user-stiffness.md): a function K(s), a table from CSV, the
layered ground; through the fit, the port, the command line and the native FMU, each against an
exact yardstick."""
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
                        (["build-fmu", "--data", str(table)], "--native point FMU")):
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
