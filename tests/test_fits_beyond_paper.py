"""Fits beyond the paper: accuracy against the yardstick, stability, passivity."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from infinite_beam import (
    ParameterError,
    TimoshenkoBoundary,
    discretize,
    dynamic_stiffness,
    exact_response,
    fit_paper,
    rectangular_pulse,
    relative_l2_error,
)
from infinite_beam import EulerBernoulliBoundary
from infinite_beam.cases import TARGETS
from infinite_beam.ports.response import held_samples, port_response
from infinite_beam.rational import fit_stiffness, impulse_error, step_error
from infinite_beam.rational.grids import default_grid, line_quadrature
from infinite_beam.reference.loads import raised_cosine_pulse, sampled_load
from infinite_beam.stiffness import stiffness_laplace
from infinite_beam.reproduction.paper import target_errors

H = 1e-7
T_END = 4.5e-3


def stepped_error(beam, fit, spring, dof="force"):
    load = rectangular_pulse(1.0, 1e-6, unit="N" if dof == "force" else "N m")
    ref = exact_response(beam, load, dof=dof, spring=spring, t_end=T_END, dt=H)
    bd = TimoshenkoBoundary(fit, h=H, spring=spring)
    n = ref.t.size - 1
    w = np.concatenate([[0.0], bd.run(load(H * np.arange(n) + 0.5 * H))])
    return relative_l2_error(w, ref.w)


@pytest.mark.parametrize("case", list(TARGETS))
def test_targets_against_yardstick(case):
    # issue targets: rel. L2 error <= 1e-4 against the yardstick from t = 0, 0-4.5 ms,
    # with the default fit (passive, order auto, tol 1e-4). Measured (README table):
    # Fig. 5 6.1e-5 (M = 12), b > 0 k = 0 8.8e-5 (M = 18), b > 0 k = 5e8 4.5e-5 (M = 16),
    # moment b = 0 6.3e-5 (M = 34), moment b > 0 7.1e-5 (M = 47), EB b > 0 k = 0 6.7e-5 (M = 16),
    # EB b > 0 k = 5e8 2.7e-5 (M = 11), EB moment b > 0 4.3e-5 (M = 22) (the EB rows with the grid's
    # tail of the tempered asymptote, rational.grids.asymptote_tail; 7.8e-5, 4.6e-5, 6.1e-5 without)
    (row,) = target_errors([case])
    assert row["time_error"] < 1e-4
    assert row["passive"] and row["tol_met"]
    assert row["impulse_error"] <= 1e-4 and row["step_error"] <= 1e-4
    # tol bounds the larger of the two; the measured pulse errors are 0.63-1.03 times it
    bound = max(row["impulse_error"], row["step_error"])
    assert 0.3 * bound < row["time_error"] < 2.0 * bound
    if case.startswith("Fig. 5"):
        assert row["M"] <= 12


@pytest.mark.parametrize("duration", [2e-5, 2e-4])
@pytest.mark.parametrize("case", list(TARGETS))
def test_targets_under_a_band_limited_pulse(case, duration):
    # the default fit under a raised-cosine pulse, held at step midpoints as the ports are driven,
    # against the yardstick of that held load (the port's own error), 0-4.5 ms: <= 1e-4 (issue
    # target). Measured 1.4e-5 .. 8.8e-5 over the cases; with the impulse error alone as the search's
    # bound the EB moment case (M = 20) was 1.29e-4 under the 0.2 ms pulse (its step error 1.5e-4)
    c = TARGETS[case]
    beam, unit = c.beam(), "N" if c.dof == "force" else "N m"
    fit = fit_stiffness(beam, model=c.model, dof=c.dof, spring=c.spring)
    smooth = raised_cosine_pulse(1.0, duration, c.h, unit=unit)
    held = sampled_load(held_samples(smooth, c.h, int(round(duration / c.h)) + 1), c.h, hold="zoh", unit=unit)
    ref = exact_response(beam, held, model=c.model, dof=c.dof, spring=c.spring, t_end=c.t_end, dt=c.h)
    if c.model == "euler-bernoulli":
        bd = EulerBernoulliBoundary(beam, h=c.h, dof=c.dof, spring=c.spring, history="fast", fit=fit)
    else:
        bd = TimoshenkoBoundary(fit, h=c.h, spring=c.spring)
    w = port_response(bd, held, t_end=c.t_end).w
    assert relative_l2_error(w, ref.w) < 1e-4


def test_step_error_bounds_every_pulse_between_an_impulse_and_a_step(beam_b):
    # the mediant inequality behind tol bounding both errors (docs/fits.md): for |P|^2 = a + b/w^2
    # the error of the pulse response is at most the larger of the impulse and the step error
    fit = fit_stiffness(beam_b, order=10, spring=0.0)
    e_imp, e_step = impulse_error(fit, beam_b), step_error(fit, beam_b)
    omega = default_grid(beam_b, horizon=0.01)
    wl, q = line_quadrature(omega)
    s = 100.0 + 1j * wl
    Y = 1.0 / stiffness_laplace(beam_b, s)
    dY = 1.0 / fit.stiffness_laplace(s) - Y
    for a, b in [(1.0, 0.0), (1.0, 1e4), (1.0, 1e8), (0.0, 1.0), (1.0, 1e12)]:
        P = np.sqrt(a + b / np.abs(s) ** 2)
        e = np.linalg.norm(q * P * dY) / np.linalg.norm(q * P * Y)
        assert e <= max(e_imp, e_step) * (1 + 1e-12)
    assert impulse_error(fit, beam_b) == pytest.approx(fit.report["impulse_error"], rel=1e-9)
    assert e_step == pytest.approx(fit.report["step_error"], rel=1e-9)


def test_margin_vanishing_at_zero_frequency_is_what_makes_b_positive_cheap(beam_b):
    # b = 4.375e6, k = 0, M = 15: the passivity margin scales like w near 0;
    # measured fit error 3.5e-4 after enforcement (2.9e-4 before), 1.9e-4 in
    # the time domain. With a constant margin the QP had to add a loss slope
    # below the cut-off: 5e-3 after enforcement (measured before the change).
    fit = fit_stiffness(beam_b, order=15, spring=0.0)
    assert fit.fit_error < 2.0 * fit.report["fit_error_before_passivity"]
    assert fit.check()["passive"]
    assert stepped_error(beam_b, fit, 0.0) < 5e-4


@pytest.mark.parametrize("method", ["vf", "sk"])
@pytest.mark.parametrize("b", [0.0, 4.375e6])
def test_static_consistency_and_guarantees(method, b, beam_b):
    beam = beam_b.with_(b=b)
    fit = fit_stiffness(beam, method=method, order=8, spring=5e8)
    K0 = dynamic_stiffness(beam, [0.0])[0].real
    assert fit.stiffness(np.array([0.0]))[0].real == pytest.approx(K0, abs=1e-6 * max(K0, 1.0) + 1e-3)
    assert np.all(fit.poles.real <= -1e-4 * np.abs(fit.poles) * (1 - 1e-9))  # default margin
    chk = fit.check()
    assert chk["passive"], chk
    assert fit.report["passivity_margin"] >= 0


def test_paper_fit_with_bed_is_not_passive(beam_b):
    # the paper's procedure for b > 0: negative static stiffness (README finding)
    chk = fit_paper(beam_b, order=7).check()
    assert chk["static_stiffness"] < 0 and not chk["passive"]


def test_passivity_enforcement_reports_its_perturbation(beam_b):
    fit = fit_stiffness(beam_b, order=8, spring=5e8)
    rep = fit.report
    assert rep["passivity_violations_found"] > 0  # the unconstrained fit was not passive
    assert 0 < rep["passivity_perturbation"] < 1e-2
    assert fit.check()["passive"]


def test_passive_boundary_absorbs_energy(beam_b):
    # property test: over many random (seeded) force histories, held per step,
    # the work done on the boundary, sum F_n (w_{n+1} - w_n) (exact for a held
    # force), is never negative
    rng = np.random.default_rng(7)
    fits = [(fit_stiffness(beam_b, order=8, spring=spring), spring) for spring in (0.0, 5e8)]
    fits += [(fit_stiffness(beam_b, spring=0.0), 0.0),  # the defaults: M = 15
             (fit_stiffness(beam_b, dof="moment"), 0.0)]  # M = 32
    for fit, spring in fits:
        bd = TimoshenkoBoundary(fit, h=1e-6, spring=spring)
        for trial in range(20):
            bd.reset()
            n = 400
            F = rng.normal(size=n) * 10.0 ** rng.uniform(2, 6)
            F *= rng.uniform(size=n) < rng.uniform(0.05, 1.0)  # sparse, bursty histories
            w = np.concatenate([[0.0], bd.run(F)])
            work = np.cumsum(F * np.diff(w))
            scale = np.max(np.abs(F)) * np.max(np.abs(w))
            assert work.min() >= -1e-9 * scale, (spring, trial, work.min())


@pytest.mark.parametrize("fit_kw", [dict(order=10), dict(), dict(dof="moment")],
                         ids=["M=10", "default force (M=15)", "default moment (M=32)"])
def test_coupled_mass_and_spring_stay_stable(beam_b, fit_kw):
    # any mass m > 0 and spring k >= 0 on the port (an inertia and a
    # rotational spring for the moment DOF): the coupled system
    # m w'' + k w + K_fit w = 0 has all its eigenvalues in the left half-plane
    rng = np.random.default_rng(11)
    fit = fit_stiffness(beam_b, **fit_kw)
    bd = TimoshenkoBoundary(fit, h=1e-6, causality="impedance", realization="state-space")
    ss = bd.internal
    n = ss.order
    worst = -np.inf
    for _ in range(200):
        m = 10.0 ** rng.uniform(-2, 4)
        k = 0.0 if rng.uniform() < 0.2 else 10.0 ** rng.uniform(4, 10)
        A = np.zeros((n + 2, n + 2))  # state [w, v, x]
        A[0, 1] = 1.0
        A[1, 0] = -k / m
        A[1, 1] = -fit.c_inf / m
        A[1, 2:] = -ss.C[0] / m
        A[2:, 0] = ss.B[:, 0]
        A[2:, 2:] = ss.A
        worst = max(worst, np.max(np.linalg.eigvals(A).real))
    assert worst < 0
    # and one such system stepped 1e6 times stays bounded (exact discretisation)
    m, k = 600.0, 0.0
    A[1, 0], A[1, 1], A[1, 2:] = -k / m, -fit.c_inf / m, -ss.C[0] / m
    d = discretize(A, np.zeros(n + 2), 1e-6)
    z = np.zeros(n + 2)
    z[1] = 1.0  # initial velocity 1 m/s
    Phi = d.Phi
    peak = 0.0
    for _ in range(20):  # 2^20 > 1e6 steps, by repeated squaring of the step
        Phi = Phi @ Phi
    zN = Phi @ z
    for _ in range(1000):
        z = d.Phi @ z
        peak = max(peak, abs(z[0]))
    assert np.all(np.isfinite(zN)) and np.linalg.norm(zN) < 1.0
    assert peak < 1.0


@pytest.mark.parametrize("kw, match", [
    (dict(method="magic"), r"method must be one of"),
    (dict(weight="heavy"), r"weight must be one of"),
    (dict(tol=0.0), r"fit tolerance tol \[-\].*received 0.0"),
    (dict(horizon=-1.0), r"fit horizon \[s\].*received -1.0"),
    (dict(spring=-5.0), r"support spring k \[N/m\].*received -5.0"),
    (dict(order=0), r"rational order M \[-\]"),
    (dict(stability_margin=0.9), r"stability_margin \[-\].*received 0.9"),
])
def test_bad_fit_options(beam_b, kw, match):
    with pytest.raises(ParameterError, match=match):
        fit_stiffness(beam_b, **kw)


def test_euler_bernoulli_rational_part(beam_b, beam0):
    # EB with b > 0: the rational part of Eq. (72) fits K - c s^(3/2) with a
    # passive total; for b = 0 there is no rational part (Eq. 76)
    # (measured: M = 11 with the asymptote's tail in the grid, 9 without; at tol 5e-4 M = 7 had max
    # relative error of k + K on 10..1e5 rad/s 2.5e-3, at the cut-off
    # omega~1 = 269 rad/s where K has its branch point, 1.4e-3 away from it)
    fit = fit_stiffness(beam_b, model="euler-bernoulli", spring=5e8)
    assert fit.order <= 12 and fit.report["impulse_error"] <= 1e-4
    w = np.logspace(1, 5, 400)
    K = dynamic_stiffness(beam_b, w, model="euler-bernoulli")
    rel = np.abs(fit.stiffness(w) - K) / np.abs(5e8 + K)
    assert np.max(rel) < 4e-3
    assert np.max(rel[np.abs(w / beam_b.omega1 - 1) > 0.1]) < 2e-3
    assert fit.check()["passive"]
    empty = fit_stiffness(beam0, model="euler-bernoulli")
    assert empty.order == 0
    assert_allclose(empty.stiffness(w), dynamic_stiffness(beam0, w, model="euler-bernoulli"), rtol=1e-13)


def test_impulse_error_predicts_the_time_domain_error_for_any_fit(beam0):
    # the paper's fit M = 7 on the Fig. 5 system: measured impulse error
    # 0.0999, time-stepped error against the yardstick 0.1102 (README)
    fit = fit_paper(beam0, order=7, p0_zero=True)
    e_imp = impulse_error(fit, beam0, spring=5e8)
    e_time = stepped_error(beam0, fit, 5e8)
    assert 0.8 < e_time / e_imp < 1.25
    # and for the default fit it is the quantity the order search bounded
    vf = fit_stiffness(beam0, spring=5e8)
    assert impulse_error(vf, beam0, spring=5e8) == pytest.approx(vf.report["impulse_error"], rel=1e-9)
    assert vf.report["impulse_error"] <= 1e-4 and vf.report["step_error"] <= 1e-4


@pytest.mark.parametrize("kw", [dict(order=8), dict(order=16), dict(dof="moment", order=32)])
def test_crossings_are_the_sign_changes_of_im_k(beam_b, kw):
    # the eigenvalue test finds exactly the sign changes of Im K_fit(i w) of
    # an unconstrained (not passive) fit: Im K vanishes there, and a fine grid
    # between 1 rad/s and 1e6 rad/s changes sign exactly as often
    from infinite_beam.rational.passivity import crossing_frequencies

    fit = fit_stiffness(beam_b, passive=False, **kw)
    poles, res = fit.pole_residue
    cr = np.array(crossing_frequencies(poles, res, fit.c_inf, 1e6))
    cr = cr[cr > 1.0]
    assert cr.size > 0  # these fits are not passive below the cut-off
    K = fit.stiffness(cr)
    assert np.max(np.abs(K.imag) / np.abs(K)) < 1e-6
    w = np.unique(np.concatenate([np.logspace(0, 6, 200001), cr * (1 - 1e-7), cr * (1 + 1e-7)]))
    im = fit.stiffness(w).imag
    assert np.count_nonzero(np.diff(np.sign(im)) != 0) == cr.size
