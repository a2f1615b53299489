import json
import subprocess
import sys

import numpy as np
import pytest

from infinite_beam.cli import main
from infinite_beam.reproduction.paper import TABLE1_PAPER


def test_stiffness_csv(tmp_path, beam_b):
    out = tmp_path / "k.csv"
    assert main(["stiffness", "--omega-max", "1000", "--omega-step", "100", "--out", str(out)]) == 0
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert out.read_text().splitlines()[0] == "omega,re,im"
    assert data.shape == (11, 3)
    from infinite_beam import dynamic_stiffness

    K = dynamic_stiffness(beam_b, data[:, 0])
    np.testing.assert_allclose(data[:, 1], K.real, rtol=1e-14)


def test_stiffness_to_stdout_moment_eb(capsys):
    assert main(["stiffness", "--model", "euler-bernoulli", "--dof", "moment", "--b", "0",
                 "--omega-max", "10", "--omega-step", "5"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "omega,re,im" and len(lines) == 4


def test_ctrl_c_ends_a_command_with_status_130_and_no_traceback(capsys, monkeypatch):
    import infinite_beam.cli as cli

    def interrupted(_):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "cmd_stiffness", interrupted)
    assert main(["stiffness", "--omega-max", "10", "--omega-step", "5"]) == 130
    err = capsys.readouterr().err
    assert err.strip() == "infinite-beam stiffness: interrupted" and "Traceback" not in err


def test_fit_json_reproduces_table1(capsys):
    # Table 1 of the paper
    assert main(["fit", "--b", "0", "--order", "5", "--omega-end", "80000", "--omega-step", "100",
                 "--p0-zero", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"P", "Q", "S0", "S1", "poles", "fit_error"} <= set(d)
    np.testing.assert_allclose(d["Q"], TABLE1_PAPER["Q"], rtol=1e-3)
    np.testing.assert_allclose(d["S1"], TABLE1_PAPER["S1"], rtol=1e-3)
    assert len(d["poles"]) == 5


def test_response_stepped_and_exact(tmp_path):
    common = ["response", "--b", "0", "--spring", "5e8", "--impulse", "1",
              "--duration", "1e-6", "--dt", "1e-7", "--t-end", "1e-3"]
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    assert main(common + ["--out", str(a)]) == 0
    assert main(common + ["--exact", "--out", str(b)]) == 0
    assert main(common + ["--method", "paper", "--order", "7", "--out", str(c)]) == 0
    wa, wb, wc = (np.loadtxt(f, delimiter=",", skiprows=1) for f in (a, b, c))
    assert a.read_text().splitlines()[0] == "t,w"
    assert wa.shape == wb.shape == wc.shape == (10001, 2)

    def err(w):
        return np.linalg.norm(w[:, 1] - wb[:, 1]) / np.linalg.norm(wb[:, 1])

    # default fit (vector fitting, order auto): measured 5.7e-4 over 1 ms
    assert err(wa) < 1e-3
    # the paper's M = 7 fit is ~10 % off the yardstick (see README)
    assert 0.01 < err(wc) < 0.2


def test_response_euler_bernoulli(tmp_path):
    common = ["response", "--model", "euler-bernoulli", "--b", "0", "--spring", "5e8", "--t-end", "1e-3"]
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(common + ["--history", "fast", "--out", str(a)]) == 0
    assert main(common + ["--exact", "--out", str(b)]) == 0
    wa, wb = (np.loadtxt(f, delimiter=",", skiprows=1)[:, 1] for f in (a, b))
    assert np.linalg.norm(wa - wb) / np.linalg.norm(wb) < 1e-3  # measured 2.7e-4 over 5 ms


def test_response_moment_header(tmp_path):
    out = tmp_path / "m.csv"
    assert main(["response", "--dof", "moment", "--b", "0", "--order", "5", "--spring", "1e6",
                 "--t-end", "1e-4", "--out", str(out)]) == 0
    assert out.read_text().splitlines()[0] == "t,phi"


@pytest.mark.parametrize("argv, match", [
    (["fit", "--nu", "0.6"], r"Poisson's ratio nu \[-\] must be finite and in \(-1, 0.5\); received 0.6"),
    (["fit", "--order", "0"], r"rational order M \[-\] must be an integer in \[1, 60\]; received 0"),
    (["fit", "--tol", "2"], r"fit tolerance tol \[-\].*received 2.0"),
    (["fit", "--omega-step", "10", "--method", "vf"], r"belong to --method paper"),
    (["stiffness", "--omega-max", "-5", "--omega-step", "1"], r"--omega-max and --omega-step \[rad/s\]"),
    (["response", "--spring", "-1", "--t-end", "1e-5"], r"support spring k \[N/m\].*received -1.0"),
    (["response", "--horizon", "0", "--t-end", "1e-5"], r"fit horizon \[s\].*received 0.0"),
    (["response", "--model", "euler-bernoulli", "--b", "0", "--history-tol", "0.5", "--t-end", "1e-5"],
     r"history tolerance history_tol \[-\] must be finite and in \(0, 0.01\]; received 0.5"),
    (["response", "--dt", "0", "--t-end", "1e-5", "--exact"], r"time step --dt \[s\]"),
])
def test_cli_errors(argv, match, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    import re

    assert re.search(match, err), err


def test_console_script_help():
    out = subprocess.run([sys.executable, "-m", "infinite_beam.cli", "response", "--help"],
                         capture_output=True, text=True, check=True).stdout
    assert "--spring" in out and "examples:" in out


def test_console_exits_with_the_status_and_all_its_output(tmp_path, capsys):
    # the command's process (cli.console: gc.freeze before the exit) writes what main writes in process, to
    # the last line on stdout and in its --out file, and exits with main's status
    argv = ["stiffness", "--omega-max", "20000", "--omega-step", "1"]
    assert main(argv) == 0
    expected = capsys.readouterr().out
    run = subprocess.run([sys.executable, "-m", "infinite_beam.cli", *argv], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout == expected and len(expected.splitlines()) == 20002
    out = tmp_path / "s.csv"
    run = subprocess.run([sys.executable, "-m", "infinite_beam.cli", *argv, "--out", str(out)], capture_output=True,
                         text=True)
    assert run.returncode == 0 and out.read_text() == expected
    bad = subprocess.run([sys.executable, "-m", "infinite_beam.cli", "stiffness", "--omega-max", "-5",
                          "--omega-step", "1"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--omega-max" in bad.stderr and "Traceback" not in bad.stderr


def test_console_runs_the_command_with_its_collector_thresholds():
    # cli.console sets the command's thresholds (GC_THRESHOLDS) before main runs (Python's default: 700, 10, 10)
    code = ("import gc\nfrom infinite_beam import cli\nprint(gc.get_threshold())\n"
            "cli.main = lambda: print(gc.get_threshold()) or 0\ncli.console()")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    from infinite_beam.cli import GC_THRESHOLDS

    assert out[0] == "(700, 10, 10)" and out[1] == str(GC_THRESHOLDS) and GC_THRESHOLDS[0] > 700


def test_end_stiffness_csv(tmp_path):
    from infinite_beam import uic60
    from infinite_beam.end_stiffness import end_stiffness

    out = tmp_path / "s.csv"
    assert main(["end-stiffness", "--side", "left", "--omega-max", "1000", "--omega-step", "250",
                 "--out", str(out)]) == 0
    assert out.read_text().splitlines()[0] == "omega,s11_re,s11_im,s12_re,s12_im,s22_re,s22_im"
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    S = end_stiffness(uic60(), data[:, 0], side="left")
    np.testing.assert_allclose(data[:, 3] + 1j * data[:, 4], S[:, 0, 1], rtol=1e-14)
    np.testing.assert_allclose(data[:, 5] + 1j * data[:, 6], S[:, 1, 1], rtol=1e-14)


def test_end_response_stepped_against_exact(tmp_path):
    # the time-stepped end (order auto) against the yardstick, b = 0 with end springs, 1 ms
    args = ["end-response", "--b", "0", "--k", "5e8", "--k-phi", "1e6", "--force-impulse", "1",
            "--moment-impulse", "0.1", "--t-end", "1e-3"]
    assert main(args + ["--out", str(tmp_path / "s.csv")]) == 0
    assert main(args + ["--exact", "--out", str(tmp_path / "e.csv")]) == 0
    assert (tmp_path / "s.csv").read_text().splitlines()[0] == "t,w,phi"
    s = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=1)
    e = np.loadtxt(tmp_path / "e.csv", delimiter=",", skiprows=1)
    for j in (1, 2):  # measured (force alone) 1.7e-4 on w, 3.6e-4 on phi
        assert np.linalg.norm(s[:, j] - e[:, j]) / np.linalg.norm(e[:, j]) <= 1e-3


def test_end_response_needs_a_load(capsys):
    assert main(["end-response", "--exact"]) == 2
    assert "--force-impulse [N s] and --moment-impulse [N m s] are both 0" in capsys.readouterr().err


def test_track_response_csv(tmp_path, beam_b):
    from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error

    out = tmp_path / "t.csv"
    assert main(["track-response", "--length", "2", "--element-size", "0.02", "--spring", "5e8", "--impulse", "1",
                 "--duration", "2e-4", "--dt", "2e-6", "--t-end", "2e-3", "--out", str(out)]) == 0
    assert out.read_text().splitlines()[0] == "t,w"
    d = np.loadtxt(out, delimiter=",", skiprows=1)
    ref = exact_response(beam_b, raised_cosine_pulse(1.0, 2e-4, 2e-6), spring=5e8, t_end=2e-3, dt=2e-6)
    assert relative_l2_error(d[:, 1], ref.w) <= 2e-3  # absorbing ends by default


def test_track_response_on_sleepers_has_periodic_ends(tmp_path, capsys):
    # --support discrete: the rail on the default sleepers; its absorbing ends are the periodic end (the
    # issue's measure: a 6 m section under a 1 ms Hann pulse against a 90 m one over 20 ms, which nothing
    # returns to; measured 1.05e-3, the equivalent-bed ends 2.09e-2, free ends 0.13), and the command
    # is the library's TrackSection with those ends
    from infinite_beam import raised_cosine_pulse, relative_l2_error, uic60
    from infinite_beam.track import DiscreteSupports, TrackSection

    args = ["track-response", "--support", "discrete", "--element-size", "0.05", "--impulse", "1",
            "--duration", "1e-3", "--dt", "2e-5", "--t-end", "2e-2"]
    w = {}
    for name, extra in (("periodic", ["--length", "6"]), ("equivalent", ["--length", "6", "--ends", "equivalent-bed"]),
                        ("long", ["--length", "90"])):
        assert main(args + extra + ["--out", str(tmp_path / f"{name}.csv")]) == 0
        w[name] = np.loadtxt(tmp_path / f"{name}.csv", delimiter=",", skiprows=1)[:, 1]
    assert relative_l2_error(w["periodic"], w["long"]) <= 2e-3
    assert relative_l2_error(w["equivalent"], w["long"]) >= 1e-2
    sec = TrackSection(uic60(b=0.0, c=0.0), length=6.0, element_size=0.05, h=2e-5, supports=DiscreteSupports(),
                       end_track="periodic")
    _, w_lib = sec.point_response(raised_cosine_pulse(1.0, 1e-3, 2e-5), x=3.0, t_end=2e-2)
    assert np.array_equal(w_lib, w["periodic"])
    # the Euler-Bernoulli rail on the same sleepers, its periodic end: measured 1.21e-3 from the 90 m
    # section (1.17e-3 before its fit weighed the band edge), the equivalent-bed ends 1.12e-2
    eb = {}
    for name, extra in (("periodic", ["--length", "6"]), ("equivalent", ["--length", "6", "--ends", "equivalent-bed"]),
                        ("long", ["--length", "90"])):
        assert main(args + extra + ["--model", "euler-bernoulli", "--out", str(tmp_path / f"eb-{name}.csv")]) == 0
        eb[name] = np.loadtxt(tmp_path / f"eb-{name}.csv", delimiter=",", skiprows=1)[:, 1]
    assert relative_l2_error(eb["periodic"], eb["long"]) <= 2e-3
    assert relative_l2_error(eb["equivalent"], eb["long"]) >= 5 * relative_l2_error(eb["periodic"], eb["long"])
    capsys.readouterr()
    for bad, says in ((["--b", "1e7"], "the rail has no bed of its own"),
                      (["--cut-offset", "0.7"], "cut offset [m] must be finite and in [0, 0.6]; received 0.7")):
        assert main(args + ["--length", "6", "--out", str(tmp_path / "x.csv")] + bad) == 2
        assert says in capsys.readouterr().err
    assert main(["track-response", "--length", "6", "--element-size", "0.05", "--ends", "equivalent-bed",
                 "--out", str(tmp_path / "x.csv")]) == 2
    assert "give --support discrete" in capsys.readouterr().err


def test_moving_load_csv(tmp_path):
    from infinite_beam import uic60
    from infinite_beam.track.moving_load import steady_deflection

    out = tmp_path / "m.csv"
    assert main(["moving-load", "--model", "euler-bernoulli", "--b", "4e7", "--c", "2e5", "--speed", "200",
                 "--load", "1e5", "--length", "44", "--element-size", "0.05", "--dt", "5e-5", "--t-end", "0.18",
                 "--ramp", "0.12", "--out", str(out)]) == 0
    assert out.read_text().splitlines()[0] == "t,x,w"
    d = np.loadtxt(out, delimiter=",", skiprows=1)
    assert d[0, 1] == pytest.approx(-200 * 0.18 / 2) and d[-1, 1] == pytest.approx(200 * 0.18 / 2)
    ws = steady_deflection(uic60(b=4e7, c=2e5), load=1e5, speed=200.0, model="euler-bernoulli")
    assert abs(d[-1, 2] - ws) <= 2e-3 * ws  # measured 7e-6 for this case (0.3 v_cr)
