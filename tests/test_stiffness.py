import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad

from infinite_beam import (
    Beam,
    ParameterError,
    asymptotic_coefficient,
    asymptotic_stiffness,
    dynamic_stiffness,
    stiffness_laplace,
)


def wavenumber_integral(beam, s, dof):
    """Independent reference: point receptance as a wavenumber integral of the
    Timoshenko equations, 1/K = (1/pi) int_0^inf W(xi) dxi (derived from
    Q = kGA (w' - phi), M = EI phi' with a point load at x = 0)."""
    MTb = beam.b + beam.rhoA * s * s
    MR = beam.rhoI * s * s
    k, EI = beam.kGA, beam.EI

    def f(x):
        den = (k * x * x + MTb) * (EI * x * x + k + MR) - k * k * x * x
        return ((EI * x * x + k + MR) if dof == "force" else (k * x * x + MTb)) / den

    re = quad(lambda x: f(x).real, 0, np.inf, limit=500, epsabs=0, epsrel=1e-10)[0]
    im = quad(lambda x: f(x).imag, 0, np.inf, limit=500, epsabs=0, epsrel=1e-10)[0]
    return np.pi / (re + 1j * im)


@pytest.mark.parametrize("b", [4.375e6, 0.0])
@pytest.mark.parametrize("dof", ["force", "moment"])
@pytest.mark.parametrize("s", [50 + 300j, 2000 + 5e3j, 100 + 4e4j, 1e3 + 1e5j, 1.0 + 0j])
def test_timoshenko_matches_wavenumber_integral(b, dof, s, beam_b):
    beam = beam_b.with_(b=b)
    ref = wavenumber_integral(beam, s, dof)
    assert_allclose(stiffness_laplace(beam, s, dof=dof), ref, rtol=1e-9)


def test_timoshenko_matches_theory_r_form(beam_b):
    # docs/theory.md, r-form: K_F = 2 kGA (mu1 r2 - mu2 r1)/(r2 - r1),
    # K_M = 2 EI (mu1 r1 - mu2 r2)/(r1 - r2), r_j = -(kGA lam_j - M_Tb)/(kGA mu_j)
    beam = beam_b
    w = np.array([50.0, 150.0, 400.0, 3000.0, 30000.0, 60000.0, 2e5])
    s = 1j * w
    MTb = beam.b + beam.rhoA * s**2
    MR = beam.rhoI * s**2
    a = beam.kGA * beam.EI
    bq = beam.kGA * MR + beam.EI * MTb
    c = MTb * (MR + beam.kGA)
    lam = np.stack([(bq + np.sqrt(bq**2 - 4 * a * c)) / (2 * a), (bq - np.sqrt(bq**2 - 4 * a * c)) / (2 * a)])
    mu = np.sqrt(lam)
    neg = (np.abs(lam.imag) < 1e-9 * np.abs(lam)) & (lam.real < 0)
    mu[neg] = 1j * np.sqrt(-lam.real[neg])
    r = -(beam.kGA * lam - MTb) / (beam.kGA * mu)
    KF = 2 * beam.kGA * (mu[0] * r[1] - mu[1] * r[0]) / (r[1] - r[0])
    KM = 2 * beam.EI * (mu[0] * r[0] - mu[1] * r[1]) / (r[0] - r[1])
    assert_allclose(dynamic_stiffness(beam, w, dof="force"), KF, rtol=1e-10)
    assert_allclose(dynamic_stiffness(beam, w, dof="moment"), KM, rtol=1e-10)


def test_static_stiffness_euler_bernoulli(beam_b):
    # docs/theory.md, static values: K_F(0) = 2 sqrt(2) EI^(1/4) b^(3/4) for the Euler-Bernoulli beam
    expected = 2 * np.sqrt(2) * beam_b.EI**0.25 * beam_b.b**0.75
    assert_allclose(dynamic_stiffness(beam_b, [0.0], model="euler-bernoulli"), expected, rtol=1e-14)
    # EB K_M(0) = 2 EI (mu1 + mu2) = 2 sqrt(2) EI (b/EI)^(1/4)
    assert_allclose(dynamic_stiffness(beam_b, [0.0], model="euler-bernoulli", dof="moment"),
                    2 * np.sqrt(2) * beam_b.EI * (beam_b.b / beam_b.EI) ** 0.25, rtol=1e-14)


def test_static_stiffness_timoshenko_close_to_eb(beam_b):
    # shear flexibility lowers the static stiffness slightly (0.76 % for 60E1);
    # the Timoshenko value itself is checked by the wavenumber integral (s = 1).
    KT = dynamic_stiffness(beam_b, [0.0]).real[0]
    KE = dynamic_stiffness(beam_b, [0.0], model="euler-bernoulli").real[0]
    assert 0.99 * KE < KT < KE


@pytest.mark.parametrize("model, dof", [("timoshenko", "force"), ("timoshenko", "moment"),
                                        ("euler-bernoulli", "force"), ("euler-bernoulli", "moment")])
def test_high_frequency_asymptotes(beam_b, model, dof):
    # Eqs. (34), (35), (43), (44): K / K_inf -> 1
    w = np.array([1e7, 1e8])
    ratio = dynamic_stiffness(beam_b, w, model=model, dof=dof) / asymptotic_stiffness(
        beam_b, w, model=model, dof=dof)
    assert_allclose(ratio, 1.0, rtol=2e-5)
    # and the error decreases with frequency
    err = np.abs(ratio - 1)
    assert err[1] < err[0]


def test_asymptote_coefficients(beam_b):
    # Eq. (34): d_F = 2 kGA / c_T ; Eq. (35): 2 EI / c_R
    assert asymptotic_coefficient(beam_b) == pytest.approx(2 * beam_b.kGA / beam_b.c_T)
    assert asymptotic_coefficient(beam_b, dof="moment") == pytest.approx(2 * beam_b.EI / beam_b.c_R)


def test_eb_with_b0_equals_asymptote_at_all_frequencies(beam0):
    # Eq. (45): for b = 0 the EB limits are exact at every frequency
    w = np.logspace(-1, 6, 50)
    for dof in ("force", "moment"):
        assert_allclose(dynamic_stiffness(beam0, w, model="euler-bernoulli", dof=dof),
                        asymptotic_stiffness(beam0, w, model="euler-bernoulli", dof=dof), rtol=1e-13)


@pytest.mark.parametrize("dof", ["force", "moment"])
def test_timoshenko_tends_to_eb_at_low_frequency(beam_b, dof):
    w = np.array([10.0, 100.0, 1000.0])
    KT = dynamic_stiffness(beam_b, w, dof=dof)
    KE = dynamic_stiffness(beam_b, w, model="euler-bernoulli", dof=dof)
    rel = np.abs(KT / KE - 1)
    assert np.all(rel < 0.03)
    # closer still for a slender beam: scale the shear stiffness up
    slender = beam_b.with_(kappa=500.0)
    rel_s = np.abs(dynamic_stiffness(slender, w, dof=dof) / KE - 1)
    assert np.all(rel_s < rel / 5)


def test_real_below_cutoff_imaginary_above_omega2(beam_b):
    w_low = np.linspace(0.0, 0.999 * beam_b.omega1, 200)
    for dof in ("force", "moment"):
        K = dynamic_stiffness(beam_b, w_low, dof=dof)
        assert np.all(np.abs(K.imag) <= 1e-12 * np.abs(K))
        w_high = np.linspace(1.001 * beam_b.omega2, 1e6, 200)
        K = dynamic_stiffness(beam_b, w_high, dof=dof)
        assert np.all(np.abs(K.real) <= 1e-12 * np.abs(K))
        # radiation damping: Im K >= 0 above the cut-off
        assert np.all(K.imag > 0)


def test_zero_frequency_without_foundation(beam0):
    for model in ("timoshenko", "euler-bernoulli"):
        for dof in ("force", "moment"):
            K = dynamic_stiffness(beam0, [0.0, 1e-3], model=model, dof=dof)
            assert K[0] == 0
            assert np.isfinite(K[1]) and abs(K[1]) > 0


def test_limits_at_characteristic_frequencies(beam_b):
    # omega~1: K_F = 0 exactly (cut-off); neighbours tend to it
    w1 = beam_b.omega1
    K = dynamic_stiffness(beam_b, [w1, w1 * (1 + 1e-8), w1 * (1 - 1e-8)])
    assert np.all(np.isfinite(K))
    K0 = abs(dynamic_stiffness(beam_b, [0.0])[0])
    assert abs(K[0]) < 1e-8 * K0 and abs(K[1]) < 1e-3 * K0 and abs(K[2]) < 1e-3 * K0
    # omega~2: one root vanishes, K_F = 2 kGA mu1; continuous
    w2 = beam_b.omega2
    for dof in ("force", "moment"):
        K = dynamic_stiffness(beam_b, [w2 * (1 - 1e-9), w2, w2 * (1 + 1e-9)], dof=dof)
        assert np.all(np.isfinite(K))
        # continuous (K_M vanishes there like a square root)
        scale = abs(dynamic_stiffness(beam_b, [w2 / 2], dof=dof)[0])
        assert abs(K[1] - K[0]) < 1e-3 * scale and abs(K[1] - K[2]) < 1e-3 * scale


@settings(max_examples=60, deadline=None)
@given(
    E=st.floats(1e9, 5e11), nu=st.floats(-0.5, 0.49), kappa=st.floats(0.3, 1.0),
    b=st.floats(0.0, 1e8), log_w=st.floats(-1.0, 6.0), model=st.sampled_from(["timoshenko", "euler-bernoulli"]),
    dof=st.sampled_from(["force", "moment"]),
)
def test_exact_stiffness_is_passive(E, nu, kappa, b, log_w, model, dof):
    # an infinite beam only absorbs energy: Im K(omega) >= 0
    beam = Beam(E=E, nu=nu, I=3e-5, A=7.7e-3, rhoA=60.0, kappa=kappa, b=b)
    K = dynamic_stiffness(beam, [10.0**log_w], model=model, dof=dof)[0]
    assert np.isfinite(K)
    assert K.imag >= -1e-12 * abs(K)


@pytest.mark.parametrize("bad, match", [
    (dict(omega=[-1.0]), r"angular frequency omega \[rad/s\] must be finite and in \[0, inf\); received -1.0"),
    (dict(omega=[np.nan]), r"angular frequency omega \[rad/s\].*received nan"),
    (dict(omega=[1.0], model="kirchhoff"), r"model must be one of .*received 'kirchhoff'"),
    (dict(omega=[1.0], dof="shear"), r"dof must be one of .*received 'shear'"),
])
def test_bad_stiffness_input(beam_b, bad, match):
    with pytest.raises(ParameterError, match=match):
        dynamic_stiffness(beam_b, **bad)


@pytest.mark.parametrize("b", [4.375e6, 0.0])
@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("dof", ["force", "moment"])
def test_axis_values_are_the_limit_from_the_right_half_plane(b, model, dof, beam_b):
    # Branch rule (Eq. 30) = limit sigma -> 0+ of the decaying root (docs/theory.md, branch rule);
    # grid avoids the square-root points omega~1, omega~2 themselves.
    beam = beam_b.with_(b=b)
    w = np.linspace(1.0, 1e5, 20001)
    for wc in (beam.omega1, beam.omega2):
        w = w[np.abs(w - wc) > 1e-3 * wc]
    K = dynamic_stiffness(beam, w, model=model, dof=dof)
    Ks = stiffness_laplace(beam, 1e-10 * w + 1j * w, model=model, dof=dof)
    assert_allclose(K, Ks, rtol=1e-6)


def test_backward_wave_band_below_cutoff(beam_b):
    # Just below omega~1 (0 < b - rhoA w^2 < (rhoI w^2)^2 / (4 EI)) both roots of
    # Eq. (8) are real and negative; one is a backward wave. The stiffness there
    # must still be the sigma -> 0+ limit, and passive.
    beam = beam_b
    w = beam.omega1 * (1 - 0.5e-6)
    MTb = beam.b - beam.rhoA * w**2
    assert 0 < MTb < (beam.rhoI * w**2) ** 2 / (4 * beam.EI)
    K = dynamic_stiffness(beam, [w])[0]
    Ks = stiffness_laplace(beam, 1e-9 + 1j * w)
    assert K.imag > 0 and abs(K.real) <= 1e-12 * abs(K)
    assert_allclose(K, Ks, rtol=1e-4)
