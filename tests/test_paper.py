import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from infinite_beam.cli import main as cli_main
from infinite_beam.cases import TARGETS

ROOT = Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(f"ib_example_{name}", ROOT / "examples" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_paper_command_writes_everything(tmp_path, capsys):
    assert cli_main(["paper", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "table1.csv").stat().st_size > 0
    for name in ("fig3a", "fig3b", "fig4", "fig5"):
        assert (tmp_path / f"{name}.csv").stat().st_size > 0
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    assert "rel. L2 error" in out and "[7/7]" in out
    f6 = np.loadtxt(tmp_path / "fig6.csv", delimiter=",", skiprows=1)
    assert (tmp_path / "fig6.png").stat().st_size > 10_000
    # Fig. 6: EB (BDF2, fast history) and Timoshenko against their yardsticks
    # (measured 2.75e-4 and 3.7e-4)
    for stepped, exact in ((4, 1), (5, 2)):
        assert np.linalg.norm(f6[:, stepped] - f6[:, exact]) / np.linalg.norm(f6[:, exact]) < 1e-3
    assert f6[:, 1].max() > f6[:, 2].max()  # the EB beam has the larger extremes (paper)
    fits = np.genfromtxt(tmp_path / "fits.csv", delimiter=",", names=True, dtype=None, encoding=None)
    vf8 = fits[(fits["method"] == "vf") & (fits["M"] == 8)][0]
    assert vf8["time_error"] < 1e-3 and vf8["passive"] == 1  # measured 3.1e-4
    # the impulse error predicts the time-stepped error for every row (measured ratio 0.99-1.12)
    assert np.all(np.abs(np.log(fits["time_error"] / fits["impulse_error"])) < np.log(1.5))
    with open(tmp_path / "targets.csv", newline="") as fh:
        targ = list(csv.DictReader(fh))  # case names are quoted (they hold commas)
    assert len(targ) == len(TARGETS)  # (cases.TARGETS: every target case, a row each)
    assert all(float(r["time_error"]) < 1e-3 and r["passive"] == "1" for r in targ), targ
    assert (tmp_path / "targets.png").stat().st_size > 10_000
    data = np.loadtxt(tmp_path / "fig5.csv", delimiter=",", skiprows=1)
    exact, m5, m7, m8 = data[:, 1], data[:, 2], data[:, 3], data[:, 4]
    err = {M: np.linalg.norm(w - exact) / np.linalg.norm(exact) for M, w in ((5, m5), (7, m7), (8, m8))}
    # Finding reported in the README (measured 2026-12-14): the paper's Levy fit
    # on a linear grid leaves 16 %, 11 %, 11 % error against the exact response,
    # although M = 7 and M = 8 agree with each other to 0.3 %.
    assert err[5] == pytest.approx(0.1645, abs=0.005)
    assert err[7] == pytest.approx(0.1102, abs=0.005)
    assert err[8] == pytest.approx(0.1126, abs=0.005)
    assert np.linalg.norm(m8 - m7) / np.linalg.norm(m7) < 0.01


def test_example_paper_figures(tmp_path):
    mod = _load("paper_figures")
    res = mod.main(show_plot=False, out_dir=str(tmp_path))
    assert set(res["errors"]) == {5, 7, 8}


def test_example_timoshenko_port():
    mod = _load("timoshenko_port")
    res = mod.main(show_plot=False, h=2e-6)
    # measured: coupling (explicit, first order in h) 1.2e-4 at h = 2e-6 s,
    # total against the exact coupled response 4.6e-4 over 10 ms (M = 12)
    assert res["coupling_error"] < 2e-4
    assert res["error"] < 1e-3
    # the paper's fit (negative static stiffness with b > 0): the wheel drifts off
    bad = mod.main(show_plot=False, h=2e-6, paper=True)
    assert bad["error"] > 0.5


def test_readme_library_example_runs(capsys):
    # the README's first Python example, as written: it prints the fit and
    # the error against the yardstick (README: 3.1e-4)
    text = (ROOT / "README.md").read_text()
    start = text.index("```python\n", text.index("## Quick start")) + len("```python\n")
    code = text[start:text.index("```", start)]
    exec(compile(code, "README.md", "exec"), {})
    err = float(capsys.readouterr().out.split()[-1])
    assert err < 1e-3
