import numpy as np
import pytest
from numpy.testing import assert_allclose

from infinite_beam import FitError, StateSpace, fit_paper, split_continued_fraction
from infinite_beam.reproduction.paper import TABLE1_PAPER


def test_table1_splitting(beam0):
    # Table 1 of the paper, columns S0^(i-1), S1^(i-1), 3 significant digits.
    # Signs as the splitting of the (verified) P, Q gives them; the text kept
    # the signs of S0^(0,2,4) and S1^(2,3,4), which agree.
    fit = fit_paper(beam0, order=5, p0_zero=True)
    sp = split_continued_fraction(fit.P, fit.Q)
    assert_allclose(sp.S0, TABLE1_PAPER["S0"], rtol=1e-3)
    assert_allclose(sp.S1, TABLE1_PAPER["S1"], rtol=1e-3)


@pytest.mark.parametrize("order", [3, 5, 7, 8])
@pytest.mark.parametrize("b", [0.0, 4.375e6])
def test_splitting_reproduces_P_over_Q(order, b, beam_b):
    fit = fit_paper(beam_b.with_(b=b), order=order, p0_zero=(b == 0))
    sp = split_continued_fraction(fit.P, fit.Q)
    s = 1j * np.linspace(1.0, 1.2e5, 301) + 7.0
    assert_allclose(sp.rational(s), fit.rational(s), rtol=1e-9)


def test_tridiagonal_matrices_structure(beam0):
    fit = fit_paper(beam0, order=5, p0_zero=True)
    sp = split_continued_fraction(fit.P, fit.Q)
    A, B = sp.matrices(k=5e8, d=fit.c_inf)
    assert A[0, 0] == 5e8 and A[0, 1] == 1.0  # Eq. (81)
    assert_allclose(np.diag(A)[1:], sp.S0)
    assert_allclose(np.diag(A, -1), -1.0)
    assert_allclose(np.diag(A, 1), 1.0)
    assert_allclose(np.diag(B), np.concatenate([[fit.c_inf], sp.S1]))  # Eq. (62)
    assert np.count_nonzero(A - np.diag(np.diag(A)) - np.diag(np.diag(A, 1), 1)
                            - np.diag(np.diag(A, -1), -1)) == 0
    # (A + s B) z = r reproduces F/w = k + d s + P/Q (Eq. 59)
    for s in (3.0 + 200j, 10 + 3e4j):
        z = np.linalg.solve(A + s * B, np.eye(6)[0])
        assert_allclose(1 / z[0], 5e8 + fit.stiffness_laplace(s), rtol=1e-9)


@pytest.mark.parametrize("order", [2, 5, 8, 12])
def test_state_space_routes_agree(order, beam_b):
    fit = fit_paper(beam_b, order=order)
    s = 1j * np.linspace(1.0, 1e5, 101) + 3.0
    ss_r = StateSpace.from_rational(fit.P, fit.Q)
    assert_allclose(ss_r.transfer(s), fit.rational(s), rtol=1e-9)
    try:
        sp = split_continued_fraction(fit.P, fit.Q)
    except FitError:
        return
    ss_s = StateSpace.from_splitting(sp)
    assert_allclose(ss_s.transfer(s), ss_r.transfer(s), rtol=1e-8)
    assert_allclose(np.sort_complex(ss_s.poles), np.sort_complex(fit.poles), rtol=1e-6)


def test_zero_divisor_is_reported():
    # P/Q = 1/(1 + s^2): the first division has no s-term to divide by
    with pytest.raises(FitError, match="zero divisor"):
        split_continued_fraction([1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 1.0])
