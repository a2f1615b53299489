import numpy as np
import pytest
from numpy.testing import assert_allclose

from infinite_beam import ParameterError, asymptotic_stiffness, dynamic_stiffness, fit_paper, uic60
from infinite_beam.rational import levy
from infinite_beam.reproduction.paper import TABLE1_PAPER


def test_table1_coefficients(beam0):
    # Table 1 of the paper: b = 0, M = 5, dw = 100 1/s, w_end = 80000 1/s, P0 = 0.
    # Signs were lost in the text; P < 0 and Q > 0 are what the fit gives and
    # what Fig. 4 shows (Re, Im of K - K_inf start negative).
    fit = fit_paper(beam0, order=5, omega_end=80000.0, omega_step=100.0, p0_zero=True)
    assert fit.P[0] == 0.0
    assert_allclose(fit.P[1:], TABLE1_PAPER["P"][1:], rtol=1e-3)  # 3 significant digits
    assert_allclose(fit.Q, TABLE1_PAPER["Q"], rtol=1e-3)
    assert fit.is_stable
    assert fit.poles.shape == (5,)
    # the paper's procedure fits its grid to a few per cent (measured 0.0362)
    assert 0.03 < fit.fit_error < 0.04


def test_levy_recovers_exact_rational(rng):
    # recovery of an exactly rational function: stable poles, random residues
    poles = np.array([-300.0, -1000 + 4000j, -1000 - 4000j, -2500 + 9000j, -2500 - 9000j])
    Q = np.real(np.polynomial.polynomial.polyfromroots(poles))
    Q = Q / Q[0]
    P = rng.normal(size=5) * np.array([1e6, 1e3, 1.0, 1e-3, 1e-6])
    w = np.linspace(10.0, 20000.0, 400)
    H = np.polynomial.polynomial.polyval(1j * w, P) / np.polynomial.polynomial.polyval(1j * w, Q)
    Pf, Qf, cond = levy(w, H, 5)
    assert_allclose(Qf, Q, rtol=1e-7)
    assert_allclose(Pf, P, rtol=1e-6)
    assert np.isfinite(cond)


def test_fit_reports_error_and_poles(beam_b):
    fit = fit_paper(beam_b, order=7)
    d = fit.as_dict()
    assert set(d) >= {"P", "Q", "poles", "fit_error", "condition_number"}
    assert len(d["P"]) == 7 and len(d["Q"]) == 8 and len(d["poles"]) == 7
    H = dynamic_stiffness(beam_b, fit.omega) - asymptotic_stiffness(beam_b, fit.omega)
    assert fit.fit_error == pytest.approx(
        np.linalg.norm(fit.rational(1j * fit.omega) - H) / np.linalg.norm(H))


@pytest.mark.parametrize("kw, match", [
    (dict(order=0), r"rational order M \[-\] must be an integer in \[1, 60\]; received 0"),
    (dict(order=2.5), r"rational order M \[-\].*received 2.5"),
    (dict(omega_end=-1.0), r"fit upper frequency omega_end \[rad/s\].*received -1.0"),
    (dict(omega_step=0.0), r"fit frequency step omega_step \[rad/s\].*received 0.0"),
    (dict(order=30, omega_end=1000.0, omega_step=100.0), r"fit grid has 10 points"),
])
def test_bad_fit_input(beam_b, kw, match):
    with pytest.raises(ParameterError, match=match):
        fit_paper(beam_b, **kw)


def test_asymptote_tail_covers_the_tempered_asymptotes_error():
    # the Euler-Bernoulli fits' asymptote c (s + a)^alpha errs by ~alpha a / w relative at high frequency
    # (measured from the exact end compliance, b = 4.375e6, a = omega~1: 4.0e-4 at 1e6 rad/s for alpha =
    # 3/2, i.e. 1.49 a / w); the grid reaches where that is below tol, capped at pi / h
    from infinite_beam.end_stiffness import end_stiffness_laplace
    from infinite_beam.rational.grids import asymptote_tail, default_grid
    from infinite_beam.rational.matrix_fit import end_data

    beam = uic60(b=4.375e6)
    base = default_grid(beam, model="euler-bernoulli", h=1e-7)
    a = beam.omega1
    tail = asymptote_tail(base, a, 1e-4, h=1e-7)
    assert np.all(np.isin(base, tail)) and tail.max() == pytest.approx(1.5 * a / 1e-4)
    assert asymptote_tail(base, a, 1e-4, h=1e-6).max() == pytest.approx(np.pi / 1e-6)
    assert np.array_equal(asymptote_tail(base, 0.0, 1e-4, h=1e-7), base)  # no tempering, no tail
    d = end_data(beam, "euler-bernoulli", "right", a)
    for w, inside in ((base.max(), False), (tail.max(), True)):
        s = 1j * np.array([w])
        Y, Yi = np.linalg.inv(end_stiffness_laplace(beam, s, model="euler-bernoulli")), np.linalg.inv(d.s_inf(s))
        assert (np.max(np.abs(Y - Yi) / np.abs(Y)) <= 1e-4) == inside
