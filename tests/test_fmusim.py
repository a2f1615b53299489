"""The native FMUs in a second C master: the Modelica Reference-FMUs' `fmusim` (C, built from its
vendored source, tests/third_party/fmusim), for FMI 2.0 and FMI 3.0.

Reference values: fmpy's run of the same FMU with the same output interval (fmusim prints 16
significant digits), the FMI 2.0 run for the FMI 3.0 FMU (bit for bit: the CSVs are byte-identical),
and for the Fig. 5 point port the exact yardstick (``exact_response``; measured 3.1e-4 in fmusim, as
through fmpy; bound 1e-3)."""
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fmpy")

from fmpy import simulate_fmu  # noqa: E402

from fmu_helpers import build_fmusim  # noqa: E402
from infinite_beam.fmu.native import build_native_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler: the native FMU is compiled at build")

#: kind -> build arguments; every one with its built-in pulse, so the outputs are not zero
KINDS = {
    "point Fig. 5": dict(causality="admittance", params={"b": 0.0, "k": 5e8, "order": 8, "pulse_impulse": 1.0}),
    "point Euler-Bernoulli": dict(causality="admittance", params={"model": 2, "k": 5e8, "order": 8,
                                                                 "pulse_impulse": 1.0}),
    "end": dict(causality="admittance", kind="end", params={"c": 1e4, "h": 1e-6, "order": 8, "pulse_impulse": 1.0,
                                                           "pulse_moment_impulse": 0.1}),
}


@pytest.fixture(scope="module")
def fmusim(tmp_path_factory):
    return build_fmusim(tmp_path_factory.mktemp("fmusim"))


def _same_csv(v2, v3, fmu3):
    """fmusim's FMI 3.0 output equals its FMI 2.0 output character for character: the scalar columns, and
    the end's arrays (fmu.parameters.END_ARRAYS; fmusim writes an array as one column of its elements,
    space-separated) equal to the scalars they view."""
    import csv

    from fmpy import read_model_description

    views = {v.name: v.description.split("(the variables ")[1].split(")")[0].split(", ")
             for v in read_model_description(str(fmu3)).modelVariables if v.dimensions}
    a, b = (list(csv.DictReader(Path(p).read_text().splitlines())) for p in (v2, v3))
    written = set(b[0]) - set(a[0])  # (fmusim writes the outputs: the output arrays)
    assert len(a) == len(b) and set(a[0]) <= set(b[0]) and written <= set(views)
    for ra, rb in zip(a, b):
        assert all(rb[k] == ra[k] for k in ra)
        assert all(rb[k].split(" ") == [ra[e] for e in views[k]] for k in written)


def _run(fmusim, path, out, interval):
    r = subprocess.run([str(fmusim), "--interface-type", "cs", "--output-interval", repr(interval),
                        "--output-file", str(out), str(path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return np.genfromtxt(out, delimiter=",", names=True)


@pytest.mark.parametrize("name", list(KINDS))
def test_fmusim_runs_fmi2_and_fmi3_as_fmpy_does(name, fmusim, tmp_path):
    fmus = {v: build_native_fmu(out=tmp_path / f"v{v}.fmu", fmi=v, **KINDS[name]) for v in (2, 3)}
    h = 1e-6 if KINDS[name].get("kind") == "end" else 1e-7
    runs = {v: _run(fmusim, p, tmp_path / f"v{v}.csv", 2 * h) for v, p in fmus.items()}
    _same_csv(tmp_path / "v2.csv", tmp_path / "v3.csv", fmus[3])  # FMI 3.0 == 2.0
    ref = simulate_fmu(str(fmus[2]), output_interval=2 * h)
    # the two masters end differently near the stop time (fmusim: 5 points before fmpy here); compare
    # the common communication points
    n = min(len(runs[2]), len(ref))
    a, ref = runs[2][:n], ref[:n]
    assert n > 0.99 * len(runs[2]) and np.allclose(a["time"], ref["time"], rtol=1e-15, atol=0)
    for col in ("w", "v", "phi", "phi_dot", "energy"):
        peak = np.max(np.abs(ref[col]))
        if peak > 0:
            assert np.max(np.abs(a[col] - ref[col])) <= 1e-15 * peak, col
    assert np.max(np.abs(ref["w"])) > 0


def test_fmusim_fig5_against_the_exact_yardstick(fmusim, tmp_path):
    from infinite_beam import exact_response, rectangular_pulse, relative_l2_error, uic60

    path = build_native_fmu(out=tmp_path / "fig5.fmu", fmi=3, **KINDS["point Fig. 5"])
    a = _run(fmusim, path, tmp_path / "fig5.csv", 1e-7)
    ref = exact_response(uic60(b=0.0), rectangular_pulse(1.0, 1e-6), spring=5e8, t_end=a["time"][-1] + 1e-7,
                         dt=1e-7)
    assert relative_l2_error(a["w"], np.interp(a["time"], ref.t, ref.w)) < 1e-3


@pytest.mark.parametrize("component", ["vehicle", "track"])
def test_fmusim_runs_the_co_simulation_components(component, fmusim, tmp_path):
    # the native vehicle and track (FMI 2.0 and 3.0) over their DefaultExperiment (1000 steps of h, fmusim's
    # and fmpy's interval h) with zero inputs: the vehicle settles under its ramped load, the track stays
    # at rest without contact; both versions alike bit for bit, the two masters to fmusim's 16 printed digits
    from infinite_beam.cosim.system import component_parameters
    from infinite_beam.vehicle_track.case import Case

    params = component_parameters(Case({}).with_({"support.kind": "continuous", "irregularity.kind": "none",
                                                  "run.dt": 1e-4, "run.ramp": 0.05,
                                                  "section.element_size": 0.1}))[component]
    fmus = {v: build_native_fmu("component", tmp_path / f"v{v}.fmu", kind=component, fmi=v, params=params)
            for v in (2, 3)}
    runs = {v: _run(fmusim, p, tmp_path / f"v{v}.csv", params["h"]) for v, p in fmus.items()}
    _same_csv(tmp_path / "v2.csv", tmp_path / "v3.csv", fmus[3])  # FMI 3.0 == 2.0
    ref = simulate_fmu(str(fmus[2]))  # fmpy's defaults
    n = min(len(runs[2]), len(ref))
    assert n >= 990 and np.allclose(runs[2]["time"][:n], ref["time"][:n], rtol=1e-15, atol=0)
    for col in ref.dtype.names[1:]:
        assert np.max(np.abs(runs[2][col][:n] - ref[col][:n])) <= 1e-15 * np.max(np.abs(ref[col][:n])), col
    if component == "vehicle":
        assert np.max(np.abs(ref["z_1"])) > 1e-4  # (it moved: the free wheels under the car body's load)
