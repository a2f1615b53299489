"""One source of truth for the support spring and the time step: the library,
the CLI and the FMU port model build the same model for the same parameters
(docs/design.md, "spring and h")."""
import json

import numpy as np
import pytest

from infinite_beam import EulerBernoulliBoundary, ParameterError, TimoshenkoBoundary, fit_stiffness, uic60
from infinite_beam.cli import main as cli_main
from infinite_beam.fmu.port import PortModel
from infinite_beam.rational.cache import cached_fit

H = 1e-5  # pi/h = 3.1e5 rad/s is below 10 omega~2, so the step shapes the fit grid


def test_library_cli_and_fmu_build_the_same_model_at_h_1e_5(capsys):
    beam = uic60()
    lib = TimoshenkoBoundary.from_beam(beam, h=H)
    port = PortModel("admittance")
    port.set_parameter("h", H)
    port.initialize()
    fmu = port.bd["force"]
    assert cli_main(["fit", "--h", str(H), "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    # the same fit: order and poles bit for bit between the library and the CLI (fitted afresh here);
    # the FMU's comes through the fit cache, seeded with fits recorded on another machine, where the
    # same code gives the same poles to rounding; through the library's own cache it is bit for bit
    assert fmu.fit.order == lib.fit.order == cli["order"]
    assert np.array_equal(np.array(cli["poles"]), np.array([[p.real, p.imag] for p in lib.fit.poles]))
    assert np.array_equal(fmu.fit.poles, cached_fit(beam, h=H).poles)
    assert np.max(np.abs(fmu.fit.poles - lib.fit.poles) / np.abs(lib.fit.poles)) <= 1e-8  # measured 0 .. 2e-11
    # and the same steps: the FMU is the library boundary of its fit, bit for bit
    lib = TimoshenkoBoundary(fmu.fit, h=H)
    F = np.sin(np.arange(200) * 0.3) * 1e3
    w_lib = lib.run(F)
    w_fmu = []
    for i, f in enumerate(F):
        port.inputs["F"] = float(f)
        port.do_step(i * H, H)
        w_fmu.append(port.outputs["w"])
    assert np.array_equal(np.array(w_fmu), w_lib)


def test_boundary_takes_spring_and_step_from_its_fit():
    beam = uic60()
    fit = fit_stiffness(beam, spring=5e8, h=H, order=8)
    bd = TimoshenkoBoundary(fit, h=H)
    assert bd.spring == 5e8
    with pytest.raises(ParameterError, match=r"support spring k \[N/m\] = 0 differs from the k = 5e\+08"):
        TimoshenkoBoundary(fit, h=H, spring=0.0)
    with pytest.raises(ParameterError, match=r"time step h \[s\] = 2e-05 differs from the h = 1e-05"):
        TimoshenkoBoundary(fit, h=2 * H)
    bd.reset()
    with pytest.raises(ParameterError, match="differs from the h"):
        bd.set_step(2 * H)
    assert bd.h == H  # unchanged after the refused call
    # a fit whose grid the step did not cut (h = 1e-7: pi/h above 10 omega~2) takes any step
    loose = fit_stiffness(beam, spring=5e8, h=1e-7, order=8)
    assert loose.report["h"] is None
    TimoshenkoBoundary(loose, h=1e-6)
    eb_fit = fit_stiffness(beam, model="euler-bernoulli", spring=5e8, h=H, order=6)
    with pytest.raises(ParameterError, match="differs from the k"):
        EulerBernoulliBoundary(beam, h=H, spring=1e8, fit=eb_fit)
    assert EulerBernoulliBoundary(beam, h=H, fit=eb_fit).spring == 5e8
