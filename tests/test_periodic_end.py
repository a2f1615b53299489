"""The exact end stiffness of the semi-infinite discretely supported rail (track/periodic.py).

References, none of them the code under test:
* an independent construction of the same Bloch problem: the state [w, phi, Q, M] carried
  through the rail pieces by their transfer matrices and across the support by the jump of
  the shear force (Q+ - Q- = k_sup w), instead of condensed dynamic stiffnesses;
* the finite-element bay of ``TrackSection`` (12 to 96 elements): its static end stiffness is
  exact (the element is exact for the static beam) and its dynamic one converges to this one;
* the uniform end (end_stiffness.py, closed form) of the rail on a continuous Kelvin bed, the
  limit of supports at a vanishing spacing a with k = b a, c = c_bed a.
"""
import numpy as np
import pytest
import scipy.linalg

from infinite_beam import ParameterError, uic60
from infinite_beam.end_stiffness import end_stiffness_laplace
from infinite_beam.track.element import element_stiffness
from infinite_beam.track.periodic import (element_dynamic_stiffness, periodic_end_stiffness,
                                          periodic_end_stiffness_laplace, support_stiffness)
from infinite_beam.track.supports import DiscreteSupports

pytestmark = pytest.mark.xdist_group("periodic_fit")  # one fit of the periodic end (M = 80), shared

RAIL = uic60(b=0.0)
SUP = DiscreteSupports()
OMEGA = 2 * np.pi * np.geomspace(10.0, 5000.0, 60)  # 10 Hz - 5 kHz, the pinned-pinned frequency inside


def _transfer_construction(beam, sup, s, model, offset):
    """S(s) from state transfer matrices (module docstring): the independent construction."""
    kGA, EI = beam.kGA, beam.EI
    M_Tb = beam.rhoA * s * s
    if model == "timoshenko":  # y = [w, phi, w', phi'], z = [w, phi, Q, M]
        A = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [M_Tb / kGA, 0, 0, 1],
                      [0, (kGA + beam.rhoI * s * s) / EI, -kGA / EI, 0]], dtype=complex)
        C = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, -kGA, kGA, 0], [0, 0, 0, EI]], dtype=complex)
    else:  # y = [w, w', w'', w''']
        A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-M_Tb / EI, 0, 0, 0]], dtype=complex)
        C = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, -EI], [0, 0, EI, 0]], dtype=complex)
    Ci = np.linalg.inv(C)

    def piece(length):
        return C @ scipy.linalg.expm(A * length) @ Ci

    J = np.eye(4, dtype=complex)
    J[2, 0] = support_stiffness(sup, np.array([s]))[0]  # Q+ = Q- + k_sup w
    T = piece(sup.spacing - offset) @ J @ piece(offset)
    lam, V = np.linalg.eig(T)
    dec = np.argsort(np.abs(lam))[:2]
    Z = V[:, dec]
    return -Z[2:] @ np.linalg.inv(Z[:2])  # the force and moment on the cut end: -Q, -M


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_the_pieces_are_the_static_element_at_rest(model):
    for l in (0.05, 0.3):
        K = element_dynamic_stiffness(RAIL, l, np.array([0j]), model=model)[0]
        Ke = element_stiffness(RAIL, l, model)
        assert np.max(np.abs(K - Ke)) <= 1e-12 * np.max(np.abs(Ke))  # measured 3e-16
        K = element_dynamic_stiffness(RAIL, l, np.array([2j * np.pi * 3000.0]), model=model)[0]
        assert np.max(np.abs(K - K.T)) <= 1e-10 * np.max(np.abs(K))  # reciprocity


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("offset", [0.3, 0.12])
def test_equals_the_transfer_matrix_construction(model, offset):
    S = periodic_end_stiffness(RAIL, SUP, OMEGA, model=model, offset=offset)
    ref = np.array([_transfer_construction(RAIL, SUP, 1j * w, model, offset) for w in OMEGA])
    err = np.max(np.abs(S - ref), axis=(1, 2)) / np.max(np.abs(ref), axis=(1, 2))
    assert err.max() <= 1e-10, err.max()  # measured 5e-14 to 2.8e-12
    left = periodic_end_stiffness(RAIL, SUP, OMEGA, model=model, offset=offset, side="left")
    assert np.allclose(left, S * np.array([[1, -1], [-1, 1]]), rtol=1e-14, atol=0)


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_symmetric_and_passive(model):
    S = periodic_end_stiffness(RAIL, SUP, OMEGA, model=model)
    scale = np.max(np.abs(S), axis=(1, 2))
    assert np.max(np.abs(S[:, 0, 1] - S[:, 1, 0]) / scale) <= 1e-10
    # passivity: the power into the end, Re(conj(v) . F) with v = i omega q, is omega q^H Im(S) q >= 0
    herm = (S - np.conj(np.swapaxes(S, 1, 2))) / 2j
    assert np.min(np.linalg.eigvalsh(herm)) > 0
    # off the axis (Re s > 0, real s): real and positive definite
    Sr = periodic_end_stiffness_laplace(RAIL, SUP, np.array([10.0, 1e3, 1e5]), model=model)
    assert np.max(np.abs(Sr.imag)) <= 1e-9 * np.max(np.abs(Sr))
    assert np.all(np.linalg.eigvalsh(Sr.real) > 0)


def _fe_end(sup, s, n):
    """S(s) of the finite-element bay (n elements, TrackSection matrices) by the same Bloch step."""
    from infinite_beam.track.reflection import _bloch_waves, _cell

    _, V = _bloch_waves(*_cell(RAIL, sup, n), s)
    return V[2:, :2] @ np.linalg.inv(V[:2, :2])


def test_the_finite_element_bay_statically_and_converging():
    S0 = periodic_end_stiffness_laplace(RAIL, SUP, np.array([0j]))[0]
    assert np.max(np.abs(S0 - _fe_end(SUP, 0j, 12))) <= 1e-9 * np.max(np.abs(S0))  # measured 6.7e-14
    s = 2j * np.pi * 1000.0
    S = periodic_end_stiffness_laplace(RAIL, SUP, np.array([s]))[0]
    errs = [np.max(np.abs(_fe_end(SUP, s, n) - S)) / np.max(np.abs(S)) for n in (24, 48, 96)]
    assert errs[0] > errs[1] > errs[2] and errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5  # h^2
    assert errs[2] <= 2e-5  # measured 1.1e-5 at 96 elements per bay


def test_the_uniform_bed_is_the_limit_of_close_supports():
    b, c, a = 4e7, 1e5, 1.25e-3  # a rigid pad, no sleeper mass: the bed itself, support by support
    close = DiscreteSupports(spacing=a, k_p=1e16, c_p=0.0, m_s=0.0, k_b=b * a, c_b=c * a)
    s = 1j * OMEGA[::6]
    S = periodic_end_stiffness_laplace(RAIL, close, s)
    ref = end_stiffness_laplace(uic60(b=b, c=c), s)
    err = np.max(np.abs(S - ref), axis=(1, 2)) / np.max(np.abs(ref), axis=(1, 2))
    assert err.max() <= 1e-6, err.max()  # O(a^2): measured 4.6e-7 (10 Hz - 5 kHz)


def test_bad_input_is_named():
    with pytest.raises(ParameterError, match="cut offset .*between 0 and the spacing 0.6 m"):
        periodic_end_stiffness(RAIL, SUP, OMEGA, offset=0.6)
    with pytest.raises(ParameterError, match="supports must be a DiscreteSupports"):
        periodic_end_stiffness(RAIL, None, OMEGA)


@pytest.fixture(scope="module")
def periodic_fit():
    # the end of the sleepered track for h = 2e-5 at a fixed order (the order search takes ~40 s);
    # from the fit cache when it was made before
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.track.section import periodic_end_fit_args

    # the arguments a TrackSection asks with (test_supports.py's section finds the same fit)
    return cached_fit(RAIL, kind="periodic-end", **periodic_end_fit_args(SUP, 2e-5)["right"], order=80)


def test_the_fitted_periodic_end_is_passive_and_absorbs(periodic_fit):
    from infinite_beam.track.reflection import periodic_reflection

    fit = periodic_fit
    assert fit.order == 80 and fit.supports == SUP and fit.h == 2e-5
    chk = fit.check()
    assert chk["passive"] and chk["stability_margin"] > 0
    S0 = periodic_end_stiffness_laplace(RAIL, SUP, np.array([0j]))[0]
    assert np.max(np.abs(fit.stiffness_laplace(np.array([0j]))[0] - S0)) <= 1e-9 * np.max(np.abs(S0))  # static
    # the reflection of the rail's exact Bloch waves at the fitted end (the equivalent bed's: up to 0.9)
    f = np.arange(10.0, 5000.0, 5.0)
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=fit, elements_per_bay=None)["R"]
    assert R.max() <= 2e-2, R.max()  # issue 20's bound; measured 2.0e-3 (at 1195 Hz, the pinned-pinned frequency)


def test_fit_periodic_end_refuses_what_it_cannot_fit():
    from infinite_beam.track.periodic import fit_periodic_end

    with pytest.raises(ParameterError, match="Timoshenko rail only"):
        fit_periodic_end(RAIL, SUP, model="euler-bernoulli", h=5e-5)
    with pytest.raises(ParameterError, match=r"rational order M \[-\] must be an integer in \[1, 120\]"):
        fit_periodic_end(RAIL, SUP, h=5e-5, order=121)
    with pytest.raises(ParameterError, match="cut offset"):
        fit_periodic_end(RAIL, SUP, h=5e-5, offset=0.0)
