"""Exact end stiffness of the semi-infinite beam (docs/theory.md, "The
semi-infinite beam end"). References: an independent computation from the
4 x 4 first-order system of the beam ODE and its decaying eigen-solutions;
the point stiffness (the infinite beam is two halves); Hetényi's static
compliance of the semi-infinite beam on an elastic foundation."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from infinite_beam import Beam, uic60
from infinite_beam.end_stiffness import end_asymptote, end_stiffness, end_stiffness_laplace
from infinite_beam.rational.passivity import hermitian_imag_min
from infinite_beam.stiffness import stiffness_laplace

S_TEST = np.array([30.0 + 100.0j, 200.0 + 260.0j, 1e3 + 5e3j, 2e3 + 4.6e4j, 1e4 + 2e5j])


def ode_end_stiffness(beam, s, model):
    """S from the decaying eigen-solutions of y' = A y (y = [w, phi, w', phi']
    for Timoshenko, [w, w', w'', w'''] for Euler-Bernoulli) at the end x = 0
    of the beam x >= 0: [F, M] = [-Q(0), -M(0)] against [w(0), phi(0)]."""
    M_Tb = beam.b + beam.rhoA * s * s
    if model == "timoshenko":
        kGA, EI, MR = beam.kGA, beam.EI, beam.rhoI * s * s
        # kGA (w'' - phi') = M_Tb w ;  EI phi'' + kGA (w' - phi) - MR phi = 0
        A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                      [M_Tb / kGA, 0, 0, 1], [0, (kGA + MR) / EI, -kGA / EI, 0]], dtype=complex)
    else:
        A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-M_Tb / beam.EI, 0, 0, 0]], dtype=complex)
    lam, V = np.linalg.eig(A)
    V = V[:, np.argsort(lam.real)[:2]]  # the two decaying solutions
    if model == "timoshenko":
        disp = V[[0, 1], :]
        force = np.array([-beam.kGA * (V[2] - V[1]), -beam.EI * V[3]])  # Q = kGA (w' - phi), M = EI phi'
    else:
        disp = V[[0, 1], :]  # w, phi = w'
        force = np.array([beam.EI * V[3], -beam.EI * V[2]])  # F = -Q = EI w''', M = -EI w''
    return force @ np.linalg.inv(disp)


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("b", [0.0, 4.375e6])
def test_end_stiffness_equals_the_ode_solution(model, b):
    beam = uic60(b=b)
    S = end_stiffness_laplace(beam, S_TEST, model=model)
    for k, s in enumerate(S_TEST):
        ref = ode_end_stiffness(beam, s, model)
        assert_allclose(S[k], ref, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref)))


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("b", [0.0, 4.375e6])
def test_point_stiffness_is_two_halves_and_left_end_mirrors(model, b):
    beam = uic60(b=b)
    w = np.concatenate([np.linspace(0.0, 600.0, 301), np.geomspace(600.0, 5e5, 300)])
    S = end_stiffness(beam, w, model=model)
    KF = stiffness_laplace(beam, 1j * w, model=model, dof="force")
    KM = stiffness_laplace(beam, 1j * w, model=model, dof="moment")
    assert_allclose(2 * S[:, 0, 0], KF, rtol=1e-12, atol=1e-12 * np.max(np.abs(KF)))
    assert_allclose(2 * S[:, 1, 1], KM, rtol=1e-12, atol=1e-12 * np.max(np.abs(KM)))
    assert np.array_equal(S[:, 0, 1], S[:, 1, 0])
    L = end_stiffness(beam, w, model=model, side="left")
    assert np.array_equal(L[:, 0, 1], -S[:, 0, 1]) and np.array_equal(L[:, 0, 0], S[:, 0, 0])


def test_static_euler_bernoulli_matches_hetenyi(beam_b):
    # Hetényi, the semi-infinite beam on an elastic foundation under an end force and
    # moment: compliance magnitudes |C11| = 2 beta / b, |C12| = 2 beta^2 / b,
    # |C22| = 4 beta^3 / b with beta = (b / 4 EI)^(1/4)
    S0 = end_stiffness(beam_b, [0.0], model="euler-bernoulli")[0]
    assert np.max(np.abs(S0.imag)) <= 1e-12 * np.max(np.abs(S0))
    C = np.linalg.inv(S0.real)
    beta = (beam_b.b / (4 * beam_b.EI)) ** 0.25
    assert_allclose(np.abs([C[0, 0], C[0, 1], C[1, 1]]),
                    [2 * beta / beam_b.b, 2 * beta**2 / beam_b.b, 4 * beta**3 / beam_b.b], rtol=1e-12)


def test_timoshenko_tends_to_euler_bernoulli_for_stiff_shear_and_no_rotary_inertia(beam_b):
    # I -> I / lam, E -> E lam: EI fixed, kGA ~ lam -> inf, rhoI ~ 1 / lam -> 0
    s = np.array([100.0 + 300.0j, 1e3 + 2e3j])
    ref = end_stiffness_laplace(beam_b, s, model="euler-bernoulli")
    errs = []
    for lam in (1e2, 1e4, 1e6):
        beam = Beam(E=beam_b.E * lam, nu=beam_b.nu, I=beam_b.I / lam, A=beam_b.A, rhoA=beam_b.rhoA,
                    kappa=beam_b.kappa, b=beam_b.b)
        S = end_stiffness_laplace(beam, s, model="timoshenko")
        errs.append(np.max(np.abs(S - ref)) / np.max(np.abs(ref)))
    assert errs[2] < 1e-5 and errs[0] > errs[1] > errs[2]


def test_high_frequency_limits(beam0):
    a = end_asymptote(beam0, model="timoshenko")
    s = 1j * 1e4 * beam0.omega2
    S = end_stiffness_laplace(beam0, np.array([s]))[0]
    assert_allclose(np.diag(S).imag / s.imag, np.diag(a["D"]), rtol=1e-3)
    assert abs(S[0, 1] - a["E"][0, 1]) <= 1e-3 * abs(a["E"][0, 1])
    # Euler-Bernoulli with b = 0: the asymptote is exact at every frequency
    e = end_asymptote(beam0, model="euler-bernoulli")
    s = 1j * np.geomspace(1.0, 1e6, 13)
    S = end_stiffness_laplace(beam0, s, model="euler-bernoulli")
    asym = e["c"] * s[:, None, None] ** e["alpha"]
    assert_allclose(S, asym, rtol=1e-12)


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("b", [0.0, 4.375e6])
def test_end_is_passive(model, b):
    beam = uic60(b=b)
    w = np.geomspace(1e-2, 1e7, 4000)
    S = end_stiffness(beam, w, model=model)
    lam = hermitian_imag_min(S)
    assert np.all(lam >= -1e-10 * np.max(np.abs(S), axis=(1, 2)))
