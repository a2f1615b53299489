import math

import pytest

from infinite_beam import Beam, BeamParameterError, uic60


def test_eq78_characteristic_frequencies():
    # Eq. (78) of the paper: omega~1 = 269.3 1/s, omega~2 = 46445.3 1/s.
    # The paper's omega~2 corresponds to slightly different rounding of the
    # section data; 46443.4 is what Eq. (77) gives, 4e-5 relative off.
    beam = uic60()
    assert beam.omega1 == pytest.approx(269.3, rel=2e-4)
    assert beam.omega2 == pytest.approx(46445.3, rel=1e-4)


def test_derived_quantities():
    beam = uic60()
    assert beam.G == pytest.approx(2.1e11 / 2.6)
    assert beam.EI == pytest.approx(2.1e11 * 3.055e-5)
    assert beam.kGA == pytest.approx(5 / 6 * 2.1e11 / 2.6 * 7.686e-3)
    assert beam.rho == pytest.approx(60.34 / 7.686e-3)
    assert beam.c_T == pytest.approx(math.sqrt(beam.kappa * beam.G / beam.rho))
    assert beam.c_R == pytest.approx(math.sqrt(beam.E / beam.rho))
    assert beam.rhoI == pytest.approx(beam.rho * beam.I)


def test_beam_is_immutable():
    beam = uic60()
    with pytest.raises(AttributeError):
        beam.E = 1.0
    assert beam.with_(b=0.0).b == 0.0 and beam.b == 4.375e6


GOOD = dict(E=2.1e11, nu=0.3, I=3.055e-5, A=7.686e-3, rhoA=60.34, kappa=5 / 6, b=0.0)


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("E", 0.0, r"Young's modulus E \[Pa\] must be finite and in \(0, inf\); received 0.0"),
        ("E", -1.0, r"Young's modulus E \[Pa\].*received -1.0"),
        ("nu", 0.6, r"Poisson's ratio nu \[-\] must be finite and in \(-1, 0.5\); received 0.6"),
        ("nu", 0.5, r"Poisson's ratio nu \[-\].*received 0.5"),
        ("nu", -1.0, r"Poisson's ratio nu \[-\].*received -1.0"),
        ("kappa", 0.0, r"shear coefficient kappa \[-\].*\(0, inf\); received 0.0"),
        ("I", -3e-5, r"second moment of area I \[m\^4\].*received -3e-05"),
        ("A", 0.0, r"cross-section area A \[m\^2\].*received 0.0"),
        ("rhoA", -60.0, r"mass per unit length rhoA \[kg/m\].*received -60.0"),
        ("b", -1.0, r"Winkler stiffness b \[N/m\^2\] must be finite and in \[0, inf\); received -1.0"),
        ("E", float("nan"), r"Young's modulus E \[Pa\].*received nan"),
        ("b", float("inf"), r"Winkler stiffness b \[N/m\^2\].*received inf"),
        ("E", "2e11", r"Young's modulus E \[Pa\] must be a real number.*received '2e11'"),
    ],
)
def test_bad_beam_input(field, value, match):
    with pytest.raises(BeamParameterError, match=match):
        Beam(**{**GOOD, field: value})


def test_error_is_a_value_error():
    with pytest.raises(ValueError):
        Beam(**{**GOOD, "nu": 0.7})
