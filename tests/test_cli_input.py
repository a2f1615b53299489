"""Bad input never costs a run (docs/cli.md, "Input checks"): every subcommand, driven
with generated bad values, answers with status 2 and one line on stderr, before any
work (no traceback, no hang, never status 0)."""
import contextlib
import io
import shutil
import signal
import time
import zipfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from infinite_beam.cli import main

# (flag, kind): what a value must be; "pos" > 0, "nonneg" >= 0, "finite" any finite number
BEAM = [("--E", "pos"), ("--nu", "nu"), ("--I", "pos"), ("--A", "pos"), ("--rhoA", "pos"), ("--kappa", "pos"),
        ("--b", "nonneg"), ("--c", "nonneg")]
COMMANDS = {
    "stiffness": (["--omega-max", "100", "--omega-step", "10"],
                  [("--omega-max", "pos"), ("--omega-step", "pos")] + BEAM),
    "end-stiffness": (["--omega-max", "100", "--omega-step", "10"],
                      [("--omega-max", "pos"), ("--omega-step", "pos")] + BEAM),
    "fit": ([], [("--tol", "pos"), ("--horizon", "pos"), ("--h", "pos"), ("--spring", "nonneg")] + BEAM),
    "response": (["--t-end", "1e-5"],
                 [("--dt", "pos"), ("--t-end", "pos"), ("--duration", "pos"), ("--impulse", "finite"),
                  ("--spring", "nonneg"), ("--tol", "pos"), ("--horizon", "pos"), ("--history-tol", "pos")] + BEAM),
    "end-response": (["--force-impulse", "1", "--t-end", "1e-5"],
                     [("--dt", "pos"), ("--t-end", "pos"), ("--duration", "pos"), ("--force-impulse", "finite"),
                      ("--moment-impulse", "finite"), ("--k", "nonneg"), ("--k-phi", "nonneg")] + BEAM),
    "track-response": (["--length", "2", "--element-size", "0.1", "--t-end", "1e-5"],
                       [("--length", "pos"), ("--element-size", "pos"), ("--dt", "pos"), ("--t-end", "pos"),
                        ("--duration", "pos"), ("--impulse", "finite"), ("--spring", "nonneg")] + BEAM),
    "moving-load": (["--speed", "10", "--load", "1e5", "--length", "10", "--element-size", "0.1", "--dt", "1e-4",
                     "--t-end", "0.1"],
                    [("--speed", "nonneg"), ("--load", "finite"), ("--length", "pos"), ("--element-size", "pos"),
                     ("--dt", "pos"), ("--t-end", "pos"), ("--ramp", "nonneg"), ("--x0", "finite")] + BEAM),
}
# --set TABLE.KEY=VALUE of a vehicle-track case
CASE_KEYS = [("run.dt", "pos"), ("run.ramp", "nonneg"), ("run.settle", "nonneg"), ("run.after", "nonneg"),
             ("vehicle.speed", "pos"), ("section.element_size", "pos"), ("section.margin", "nonneg"),
             ("support.k_p", "nonneg"), ("support.spacing", "pos"), ("rail.E", "pos"), ("vehicle.M_b", "pos"),
             ("run.snapshots", "count")]
BAD = {
    "pos": ["-1", "0", "nan", "inf", "-inf", "abc", "-5e8", "1e400"],
    "nonneg": ["-1", "nan", "inf", "-inf", "abc", "-5e8", "-1e-300"],
    "finite": ["nan", "inf", "-inf", "abc", "1e400"],
    "nu": ["0.6", "-1.5", "nan", "abc"],
    "count": ["-1", "2.5", "1e9", "abc"],
}


def _run(argv, seconds=20):
    """rc, stdout, stderr and the wall time of ``main(argv)``; a hang fails after ``seconds``."""
    def hang(*_):
        raise TimeoutError(f"{argv} did not answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, hang)
    signal.alarm(seconds)
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(argv)
            except SystemExit as exc:  # argparse's own refusals
                rc = exc.code
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return rc, out.getvalue(), err.getvalue(), time.perf_counter() - t0


def _assert_refused(argv, rc, err, seconds):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2, (argv, rc, err)
    assert len(lines) == 1 and "Traceback" not in err and "error:" in lines[0], (argv, err)
    assert seconds < 5.0, (argv, seconds)  # checked before any work (measured: milliseconds)


_FLAG_CASES = [(cmd, flag, bad) for cmd, (_, flags) in COMMANDS.items() for flag, kind in flags
               for bad in BAD[kind]]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=st.sampled_from(_FLAG_CASES))
def test_every_command_refuses_a_bad_flag_value_at_once(case, tmp_path):
    cmd, flag, bad = case
    base, _ = COMMANDS[cmd]
    argv = [cmd, *base, flag, bad]
    if cmd != "fit":
        argv += ["--out", str(tmp_path / f"never-{time.perf_counter_ns()}.csv")]
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)
    assert not any(tmp_path.glob("never-*")), "a refused command wrote its output"


CASE_TOML = ('[support]\nkind = "discrete"\n[vehicle]\nkind = "bogie"\nspeed = 30.0\n[irregularity]\nkind = "none"\n'
             '[run]\ndt = 1e-4\nramp = 0.01\nt_end = 0.02\nsnapshots = 0\n')


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=st.sampled_from([(cmd, key, bad) for cmd in ("vehicle-track", "cosim") for key, kind in CASE_KEYS
                             for bad in BAD[kind]]))
def test_case_commands_refuse_a_bad_case_value_at_once(case, tmp_path):
    cmd, key, bad = case
    cfg = tmp_path / "case.toml"
    cfg.write_text(CASE_TOML)
    out = tmp_path / f"out-{time.perf_counter_ns()}"
    argv = [cmd, "--config", str(cfg), "--set", f"{key}={bad}", "--out", str(out)]
    if cmd == "cosim":
        argv += ["--masters", "python"]
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)


def _bad_outputs(tmp_path):
    (tmp_path / "exists.csv").write_text("keep me\n")
    (tmp_path / "adir").mkdir()
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    return {"file": [tmp_path / "exists.csv", tmp_path / "adir", "/proc/nope/x.csv", tmp_path / "no" / "x.csv"],
            "folder": [tmp_path / "exists.csv", tmp_path / "full", "/proc/nope"]}


def test_every_command_refuses_a_bad_output_path_before_it_works(tmp_path):
    cfg = tmp_path / "case.toml"
    cfg.write_text(CASE_TOML)
    study = tmp_path / "study.toml"
    study.write_text('[study]\nkind = "moving-load"\n[grid]\nspeed = [10.0]\n')
    outs = _bad_outputs(tmp_path)
    commands = [(COMMANDS[c][0] and [c, *COMMANDS[c][0]], "file") for c in COMMANDS if c != "fit"]
    commands += [(["vehicle-track", "--config", str(cfg)], "folder"), (["cosim", "--config", str(cfg)], "folder"),
                 (["sweep", "--config", str(study)], "folder"), (["paper"], "folder")]
    if shutil.which("cc"):
        commands.append((["demo"], "folder"))
    if shutil.which("cc"):
        commands.append((["build-fmu", "--native"], "file"))
    for argv, kind in commands:
        for out in outs[kind]:
            if argv[0] == "build-fmu" and out == tmp_path / "adir":
                continue  # an existing folder is where build-fmu puts <model identifier>.fmu
            rc, _, err, seconds = _run([*argv, "--out", str(out)])
            _assert_refused(argv, rc, err, seconds)
    assert (tmp_path / "exists.csv").read_text() == "keep me\n"


@pytest.mark.parametrize("argv, match", [
    (["response", "--t-end", "1e-4", "--dt", "1e-3"], r"must be >= the time step --dt"),
    (["stiffness", "--omega-max", "1e12", "--omega-step", "1e-3"], r"needs about .* more than --max-memory = 4 GiB"),
    (["response", "--dt", "1e-12", "--t-end", "100"], r"needs about .* PiB, more than --max-memory"),
    (["response", "--t-end", "1e-5", "--max-memory", "0"], r"--max-memory \[GiB\] must be finite and in \(0, inf\)"),
    (["validate-fmu", "x.fmu", "--max-memory", "-1"], r"--max-memory \[GiB\] must be finite"),
    (["paper", "--max-memory", "nan", "--out", "p"], r"--max-memory \[GiB\] must be finite"),
    (["track-response", "--length", "2", "--element-size", "1e-7"], r"2e\+07 elements .* more than --max-memory"),
    (["track-response", "--length", "2", "--element-size", "3"], r"at most half of --length\) \[m\].*received 3.0"),
    (["track-response", "--length", "2", "--element-size", "0.4"], r"even number of elements"),
    (["moving-load", "--speed", "100", "--load", "1e5", "--length", "10", "--element-size", "0.05", "--dt", "5e-5",
      "--t-end", "0.2"], r"leaves the section: .* -L/2 <= x <= L/2 = \[-5, 5\] m"),
    (["moving-load", "--speed", "10", "--load", "nan", "--length", "10", "--element-size", "0.05", "--dt", "5e-5",
      "--t-end", "0.1"], r"--load \[N\] must be finite"),
    (["response", "--spring", "-5e8", "--t-end", "1e-5"], r"support spring k \[N/m\].*received -500000000.0"),
    (["sweep", "--config", "x.toml", "--workers", "-3", "--out", "o"], r"--workers \[-\] must be an integer >= 1"),
    (["bogus-command"], r"invalid choice"),
    (["response", "--bogus", "1"], r"unrecognized arguments"),
])
def test_bad_input_messages(argv, match, tmp_path, monkeypatch):
    import re

    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.toml").write_text('[study]\nkind = "moving-load"\n[grid]\nspeed = [10.0]\n')
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)
    assert re.search(match, err), err


@pytest.mark.parametrize("grid, match", [
    ('speed = "fast"', r"\[grid\] speed must be a non-empty list of values; received 'fast'"),
    ('speed = ["fast"]', r"\[grid\] speed: every value must be a number; received 'fast'"),
    ("speed = []", r"non-empty list"),
    ("speed = [-5.0]", r"speed \[m/s\] must be finite and in \[0, inf\); received -5.0"),
])
def test_sweep_refuses_bad_grids_before_it_starts_workers(grid, match, tmp_path):
    import re

    study = tmp_path / "s.toml"
    study.write_text(f'[study]\nkind = "moving-load"\n[grid]\n{grid}\n')
    argv = ["sweep", "--config", str(study), "--out", str(tmp_path / "o")]
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)
    assert re.search(match, err), err


def test_sweep_refuses_an_unreachable_scheduler(tmp_path):
    study = tmp_path / "s.toml"
    study.write_text('[study]\nkind = "moving-load"\n[grid]\nspeed = [10.0]\n')
    argv = ["sweep", "--config", str(study), "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path / "o")]
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)
    assert "no scheduler answers there" in err


def _fmu_like_files(tmp_path, good_fmu):
    files = {}
    files["random bytes"] = tmp_path / "random.fmu"
    files["random bytes"].write_bytes(bytes(range(256)) * 8)
    files["not an FMU"] = tmp_path / "notfmu.fmu"
    with zipfile.ZipFile(files["not an FMU"], "w") as z:
        z.writestr("hello.txt", "hello")
    raw = good_fmu.read_bytes()
    files["truncated"] = tmp_path / "truncated.fmu"
    files["truncated"].write_bytes(raw[: len(raw) // 2])
    files["byte-flipped"] = tmp_path / "flipped.fmu"
    with zipfile.ZipFile(good_fmu) as z:
        info = z.getinfo("modelDescription.xml")
    flipped = bytearray(raw)
    pos = info.header_offset + 30 + len(info.filename) + 10  # inside the stored description's data
    flipped[pos] ^= 0xFF
    files["byte-flipped"].write_bytes(bytes(flipped))
    files["bad description"] = tmp_path / "baddesc.fmu"
    with zipfile.ZipFile(files["bad description"], "w") as z:
        z.writestr("modelDescription.xml", "<fmiModelDescription fmiVersion='2.0'><oops")
    return files


@pytest.fixture(scope="module")
def wheel_fmu(tmp_path_factory):
    from infinite_beam.fmu.build import build_fmu

    return build_fmu("wheel", tmp_path_factory.mktemp("wheel"))


def test_validate_fmu_takes_any_file(wheel_fmu, tmp_path):
    for label, path in _fmu_like_files(tmp_path, wheel_fmu).items():
        rc, _, err, seconds = _run(["validate-fmu", str(path)])
        _assert_refused([label], rc, err, seconds)
    rc, _, err, _ = _run(["validate-fmu", str(tmp_path / "missing.fmu")])
    assert rc == 2 and "no such FMU" in err


def test_validate_fmu_of_the_end_impedance_fmu_and_a_foreign_fmu(wheel_fmu, tmp_path):
    # the end impedance FMU has no library column (was a KeyError); a co-simulation component, which
    # has no yardstick case, gets the structural check with a note
    from infinite_beam.fmu.build import build_fmu

    end = build_fmu("end-impedance", tmp_path)
    rc, out, err, _ = _run(["validate-fmu", str(end)], seconds=300)
    assert rc == 0 and "end impedance, F" in out and "n/a" in out and "0 problem(s)" in out, (out, err)
    rc, out, err, _ = _run(["validate-fmu", str(wheel_fmu)], seconds=120)
    assert rc == 0 and "not an infinite-beam port or end FMU" in out and "0 problem(s)" in out, (out, err)


def test_missing_extra_is_an_error_not_a_result(tmp_path, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "libcosimpy" else real(name, *a))
    cfg = tmp_path / "case.toml"
    cfg.write_text(CASE_TOML)
    argv = ["cosim", "--config", str(cfg), "--masters", "libcosim", "--out", str(tmp_path / "o")]
    rc, _, err, seconds = _run(argv)
    _assert_refused(argv, rc, err, seconds)
    assert "pip install 'infinite-beam[cosim]'" in err


def test_negative_values_reach_their_check():
    # argparse alone reads "-5e8" as an option ("expected one argument"); the check names the quantity
    rc, _, err, _ = _run(["fit", "--spring", "-5e8"])
    assert rc == 2 and "support spring" in err and "expected one argument" not in err
