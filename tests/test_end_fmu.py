"""The end FMUs (pythonfmu; fmu/end_port.py): the semi-infinite beam end as a
2 x 2 port, validated with fmpy against the exact end yardstick, and driven
the way masters drive it (rollback, bad parameters, the super-element)."""
import warnings

import numpy as np
import pytest

pytest.importorskip("pythonfmu")
pytest.importorskip("fmpy")

from fmpy import read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402

from infinite_beam.fmu.build import build_fmu  # noqa: E402
from infinite_beam.fmu.end_port import EndPortModel  # noqa: E402
from infinite_beam.fmu.validation import validate  # noqa: E402
from test_fmu import Slave  # noqa: E402  (the logging fmpy wrapper)


# one worker builds this module's fixture (pytest-xdist, --dist loadgroup in pyproject.toml)
pytestmark = pytest.mark.xdist_group("end_fmus")

@pytest.fixture(scope="module")
def end_fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("end_fmus")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return {c: build_fmu(c, d) for c in ("end", "end-impedance")}


def test_end_fmus_validate_against_the_end_yardstick(end_fmus):
    # fmpy structural validation, then (admittance) the built-in pulses against the end yardstick
    # (measured 4.1e-4 on w, 4.8e-4 on phi; the library end bit for bit) and (impedance) the exact
    # end motion under Hann pulses against the applied loads (measured 4.2e-4, 4.4e-4)
    for path in end_fmus.values():
        problems, rows = validate(path, progress=None)
        assert problems == [] and rows


def test_end_model_description(end_fmus):
    md = read_model_description(str(end_fmus["end-impedance"]))
    units = {v.name: v.unit for v in md.modelVariables}
    assert units["K12"] == "N/rad" and units["K22"] == "N m/rad" and units["F_hist"] == "N"
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    # no output changes between setReal and doStep: none feeds through (was F <- w, v, phi, unobservable)
    assert deps and all(d == [] for d in deps.values()) and units["c"] == "N s/m^2"


def test_end_rollback_and_super_element(end_fmus):
    s = Slave(end_fmus["end-impedance"], "se")
    ref = EndPortModel("impedance")
    ref.initialize()
    assert s.get("K11", "K12", "K22") == [ref.outputs["K11"], ref.outputs["K12"], ref.outputs["K22"]]
    s.set(w=1e-6, v=1e-2, phi=1e-5, phi_dot=0.1)
    s.s.doStep(0.0, 1e-7)
    state = s.s.getFMUstate()
    s.set(w=2e-6, v=1e-2, phi=2e-5, phi_dot=0.1)
    s.s.doStep(1e-7, 1e-7)
    first = s.get("F", "M", "F_hist", "M_hist")
    s.s.setFMUstate(state)  # restores the inputs of that moment too: a master sets them again
    s.set(w=2e-6, v=1e-2, phi=2e-5, phi_dot=0.1)
    s.s.doStep(1e-7, 1e-7)
    assert s.get("F", "M", "F_hist", "M_hist") == first
    s.s.freeInstance()


def test_end_bad_parameter_is_refused_with_its_range(end_fmus):
    s = Slave(end_fmus["end"], "bad", params={"side": 3}, init=False)
    s.s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.s.doStep(0.0, 1e-7)
    msgs = " ".join(m for _, m in s.log)
    assert "parameter side" in msgs and "must be an integer in {1, 2}; received 3" in msgs, msgs
    s.s.freeInstance()
    ok = Slave(end_fmus["end"], "good", params={"pulse_impulse": 1.0})
    ok.s.doStep(0.0, 1e-6)
    assert np.isfinite(ok.get("w")[0]) and ok.get("w")[0] > 0


def test_track_truncated_by_two_end_fmus_in_fmpy(end_fmus):
    # examples/track_with_end_fmus.py: the FE section in a plain fmpy master, its ends two end FMUs
    # coupled through the super-element outputs; against the library's section with absorbing ends
    # (the FMU fits its left end itself instead of mirroring the right: measured 1.3e-8) and the
    # exact infinite beam over 2 ms
    from fmu_helpers import example

    ex = example("track_with_end_fmus")
    H, K_CENTRE, L, run_with_end_fmus = ex.H, ex.K_CENTRE, ex.L, ex.run_with_end_fmus

    from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error, uic60
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.track.section import TrackSection

    load = raised_cosine_pulse(1.0, 2e-4, H)
    t, w = run_with_end_fmus({1: end_fmus["end-impedance"], 2: end_fmus["end-impedance"]}, load, 2e-3)
    lib = TrackSection(uic60(), length=L, element_size=0.01, h=H, springs={L / 2: K_CENTRE},
                       end_fit=cached_fit(uic60(), kind="end", model="timoshenko", side="right", h=H, order=30))
    _, w_lib = lib.point_response(load, x=L / 2, t_end=2e-3)
    assert np.max(np.abs(w - w_lib)) <= 1e-6 * np.max(np.abs(w_lib))
    ref = exact_response(uic60(), load, spring=K_CENTRE, t_end=2e-3, dt=H)
    assert relative_l2_error(w, ref.w) <= 2e-3


def test_fmutool_finds_nothing(end_fmus):
    from fmu_helpers import fmutool_check

    for path in end_fmus.values():
        assert fmutool_check(path) == "", path
