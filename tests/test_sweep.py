"""Studies on Dask (sweep.py): the same table with 1 and 2 workers, bit for
bit and in case order; each row is the moving-load check of its case."""
import csv

import numpy as np

import pytest

pytest.importorskip("distributed")

from infinite_beam import ParameterError  # noqa: E402
from infinite_beam.cli import main  # noqa: E402
from infinite_beam.sweep import load_study, local_workers, run_sweep, study_cases  # noqa: E402
from infinite_beam.vehicle_track import compiled  # noqa: E402

STUDY = """
[study]
kind = "moving-load"
[beam]
b = 4e7
[run]
model = "euler-bernoulli"
element_size = 0.1
dt = 1e-4
ramp = 0.06
settle = 0.03
margin = 4.0
[grid]
speed = [100.0, 300.0]
c = [1e5, 2e5]
"""


def test_sweep_is_the_same_with_one_and_two_workers(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(STUDY)
    study = load_study(path)
    assert study_cases(study) == [{"c": 1e5, "speed": 100.0}, {"c": 1e5, "speed": 300.0},
                                  {"c": 2e5, "speed": 100.0}, {"c": 2e5, "speed": 300.0}]
    one = run_sweep(study, workers=1, progress=None)
    two = run_sweep(study, workers=2, progress=None)
    assert one == two  # every float bit for bit, rows in case order
    assert [(r["c"], r["speed"]) for r in one] == [(c["c"], c["speed"]) for c in study_cases(study)]
    for r in one:  # a coarse study (10 cm, 1e-4 s, short ramp): still the steady state to 1e-2
        assert r["error"] < 1e-2 and r["w_steady"] > 0
    out = tmp_path / "out"
    assert main(["sweep", "--config", str(path), "--workers", "2", "--out", str(out)]) == 0
    with open(out / "results.csv") as fh:
        table = list(csv.DictReader(fh))
    assert [float(t["error"]) for t in table] == [r["error"] for r in one]
    assert (out / "summary.png").stat().st_size > 0


def test_study_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[study]\nkind = "moving-load"\n[grid]\nspeeds = [1.0]\n')
    with pytest.raises(ParameterError, match="unknown case parameter 'speeds'"):
        load_study(bad)
    bad.write_text('[study]\nkind = "vehicle"\n[grid]\nspeed = [1.0]\n')
    with pytest.raises(ParameterError, match="study kind must be one of"):
        load_study(bad)


VT_STUDY = """
[study]
kind = "vehicle-track"
[base.support]
kind = "continuous"
b = 4e7
c = 1e5
[base.vehicle]
kind = "wheel"
W = 6e4
[base.irregularity]
kind = "roughness"
shortest = 0.5
[base.run]
t_end = 0.2
dt = 1e-4
ramp = 0.1
settle = 0.05
snapshots = 0
[base.section]
element_size = 0.1
[grid]
"vehicle.speed" = [30.0, 50.0]
"irregularity.seed" = [1, 2]
"""


def _same_rows(one, two):
    """Every value bit for bit (NaN where the other is NaN), rows in the same order."""
    return len(one) == len(two) and all(a.keys() == b.keys() for a, b in zip(one, two)) and all(
        a[k] == b[k] or (isinstance(a[k], float) and np.isnan(a[k]) and np.isnan(b[k]))
        for a, b in zip(one, two) for k in a)


def test_vehicle_track_sweep_is_the_same_with_one_and_two_workers(tmp_path):
    path = tmp_path / "vt.toml"
    path.write_text(VT_STUDY)
    study = load_study(path)
    one = run_sweep(study, workers=1, progress=None)
    two = run_sweep(study, workers=2, progress=None)
    assert _same_rows(one, two)
    if not local_workers(study)[0]:  # the default ran worker threads: worker processes give the same table
        assert _same_rows(one, run_sweep(study, workers=2, processes=True, progress=None))
    assert [(r["irregularity.seed"], r["vehicle.speed"]) for r in one] == [(1, 30.0), (1, 50.0), (2, 30.0), (2, 50.0)]
    for r in one:  # roughness on a smooth-ish rail: the force varies about the static load
        assert r["F_min"] < r["P0"] < r["F_max"] and r["F_rms"] > 0 and np.isnan(r["P1"])
    assert one[0]["F_rms"] != one[2]["F_rms"]  # the seed matters
    path.write_text(VT_STUDY.replace('"vehicle.speed"', '"vehicle.sped"'))
    with pytest.raises(ParameterError, match=r"unknown key\(s\) \['sped'\] in \[vehicle\]"):
        load_study(path)


def test_the_local_cluster_runs_threads_only_for_the_compiled_loop(tmp_path):
    """Threads where the cases' work releases the GIL (the compiled vehicle-track loop), processes where
    the NumPy path holds it (docs/sweep.md, "Threads or processes"); --processes with --scheduler refused."""
    path = tmp_path / "vt.toml"
    path.write_text(VT_STUDY)
    vt = load_study(path)
    assert local_workers(vt)[0] is (not compiled.available())
    path.write_text(VT_STUDY.replace("snapshots = 0", 'snapshots = 0\nengine = "numpy"'))
    assert local_workers(load_study(path)) == (True, "run.engine = numpy: the NumPy path holds the GIL")
    ml = tmp_path / "ml.toml"
    ml.write_text(STUDY)
    assert local_workers(load_study(ml)) == (True, "the NumPy path holds the GIL")
    assert main(["sweep", "--config", str(ml), "--processes", "--scheduler", "tcp://127.0.0.1:9",
                 "--out", str(tmp_path / "o")]) == 2


@pytest.mark.skipif(not compiled.available(), reason="the vehicle-track study runs on worker threads with Numba only")
def test_a_failing_case_is_named(tmp_path, monkeypatch):
    # the study stops with the case's own error, prefixed by which case it was (worker threads: the
    # patched case function is the one the workers call)
    from infinite_beam import sweep

    path = tmp_path / "vt.toml"
    path.write_text(VT_STUDY)
    study = load_study(path)

    def failing(study, case, fit=None):
        raise ParameterError("contact: a failure of this test")

    monkeypatch.setattr(sweep, "run_case", failing)
    with pytest.raises(ParameterError, match=r"^case \d of 4 \(irregularity.seed = [12], vehicle.speed = [35]0.0\): "
                                             r"contact: a failure of this test$"):
        run_sweep(study, workers=1, progress=None)


@pytest.mark.skipif(not compiled.available(), reason="the vehicle-track study runs on worker threads with Numba only")
def test_the_local_workers_run_without_the_statistical_profiler(tmp_path, monkeypatch):
    # sweep.run_sweep: the local cluster's workers do not sample the threads' stacks (no dashboard is shown);
    # the setting is the cluster's only: the process's Dask configuration is unchanged after the study
    import dask
    from distributed import get_worker

    from infinite_beam import sweep

    path = tmp_path / "vt.toml"
    path.write_text(VT_STUDY)
    study = load_study(path)
    before = dask.config.get("distributed.worker.profile.enabled")

    def callbacks(study, case, fit=None):
        return {"profile": "profile" in get_worker().periodic_callbacks}

    monkeypatch.setattr(sweep, "run_case", callbacks)
    rows = run_sweep(study, workers=1, progress=None)
    assert rows == [{"profile": False}] * len(study_cases(study))
    assert dask.config.get("distributed.worker.profile.enabled") == before is True  # (Dask's default)


@pytest.mark.parametrize("name, n", [("moving_load_study.toml", 10), ("vehicle_track_study.toml", 6),
                                     ("vehicle_track_grid_study.toml", 24)])
def test_the_example_studies_load_with_their_cases(name, n):
    # the studies docs/sweep.md measures (examples/): each loads, its cases pass the checks, and it has the
    # number of cases the docs give
    from pathlib import Path

    from infinite_beam.sweep import check_cases

    study = load_study(Path(__file__).resolve().parents[1] / "examples" / name)
    assert check_cases(study) == n and len(study_cases(study)) == n
