"""The rational model is matrix-valued from the start (docs/design.md): p x p
pole/residue forms, their state space, passivity crossings of the Hermitian
part of Im K, and vector fitting of several responses with common poles. The
reference values are built from known rational functions, evaluated directly."""
import numpy as np

from infinite_beam.rational import PoleResidue
from infinite_beam.rational.basis import expand, real_basis
from infinite_beam.rational.passivity import crossing_frequencies, hermitian_imag_min
from infinite_beam.rational.vector_fitting import fit_coefficients, relaxed_vector_fit


def _pairs(rng, n_pairs, p):
    """Stable poles in conjugate pairs and symmetric real-rational residues (n, p, p)."""
    w = np.sort(rng.uniform(1.0, 10.0, n_pairs))
    up = -0.05 * w + 1j * w
    R = rng.normal(size=(n_pairs, p, p)) + 1j * rng.normal(size=(n_pairs, p, p))
    R = 0.5 * (R + np.swapaxes(R, 1, 2))
    return np.concatenate([up, up.conj()]), np.concatenate([R, R.conj()])


def test_matrix_state_space_realises_the_pole_residue_form(rng):
    poles, res = _pairs(rng, 4, 2)
    poles = np.concatenate([poles, [-3.0 + 0j]])
    res = np.concatenate([res, [[[1.0, 0.5], [0.5, 2.0]]]])
    H = PoleResidue.of(poles, res, D=np.diag([2.0, 0.5]))
    s = 0.3 + 1j * np.linspace(0.1, 20.0, 57)
    ss = H.state_space()
    assert ss.A.shape == (18, 18) and ss.B.shape == (18, 2) and ss.C.shape == (2, 18)
    direct = H(s) - s[:, None, None] * H.D
    assert np.max(np.abs(ss.transfer(s) - direct)) <= 1e-12 * np.max(np.abs(direct))


def test_scalar_crossings_unchanged_by_the_matrix_form(rng):
    poles, res = _pairs(rng, 5, 1)
    a = crossing_frequencies(poles, res[:, 0, 0], 0.01, 1e3)
    b = crossing_frequencies(poles, res, np.array([[0.01]]), 1e3)
    assert a == b and len(a) > 0


def test_matrix_crossings_are_the_sign_changes_of_the_smallest_hermitian_eigenvalue(rng):
    poles, res = _pairs(rng, 3, 2)
    H = PoleResidue.of(poles, res, D=np.diag([0.05, 0.02]))
    w = np.linspace(1e-3, 40.0, 400001)
    lam = hermitian_imag_min(H(1j * w))
    grid = w[np.where(np.diff(np.sign(lam)) != 0)[0]]
    found = np.array(H.crossings(40.0))
    assert grid.size > 0
    # every grid sign change of the smallest eigenvalue is an eigenvalue crossing of the pencil
    for x in grid:
        assert np.min(np.abs(found - x)) <= 2e-4 * x
    # (the pencil also finds where the larger eigenvalue crosses zero: det changes sign there too)


def test_vector_fitting_of_two_responses_with_common_poles(rng):
    # two responses of one set of poles (e.g. S11 and S22 of a 2 x 2 end): recovered from data
    poles_true = np.array([-0.2 + 2.0j, -0.5 + 5.0j, -1.5 + 0j])
    s = 1j * np.geomspace(0.1, 50.0, 300)
    Phi = real_basis(s, poles_true)
    c_true = rng.normal(size=(Phi.shape[1], 2))
    H = Phi @ c_true
    start = np.array([-0.05 + 1.0j, -0.1 + 10.0j, -3.0 + 0j])
    poles, info = relaxed_vector_fit(s, H, np.ones(s.size), start, n_iter=30)
    fit = np.sort_complex(expand(poles, np.zeros(5))[0])
    truth = np.sort_complex(expand(poles_true, np.zeros(5))[0])
    assert np.max(np.abs(fit - truth) / np.abs(truth)) <= 1e-8
    c, _ = fit_coefficients(s, H, np.ones(s.size), poles)
    assert c.shape == (5, 2)
    assert np.max(np.abs(real_basis(s, poles) @ c - H)) <= 1e-8 * np.max(np.abs(H))
    # one column as (n,) or (n, 1): the same relocation, bit for bit
    p1, _ = relaxed_vector_fit(s, H[:, 0], np.ones(s.size), start, n_iter=5)
    p2, _ = relaxed_vector_fit(s, H[:, :1], np.ones(s.size), start, n_iter=5)
    assert np.array_equal(p1, p2)
