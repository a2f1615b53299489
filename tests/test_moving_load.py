"""A constant load moving over a finite section with absorbing ends against
the closed-form steady state on the infinite beam (moving_load.py).
References: the moving-frame Fourier integral (Fryba for Euler-Bernoulli;
Timoshenko likewise), checked at v = 0 against the exact point stiffness and
Hetenyi's static P beta / (2 b)."""
import numpy as np
import pytest

from infinite_beam import ParameterError, stiffness_laplace, uic60
from infinite_beam.track.moving_load import critical_speed, moving_load_response, steady_deflection
from infinite_beam.track.section import TrackSection

RAMP, SETTLE, H, DX = 0.12, 0.06, 5e-5, 0.05


def test_steady_state_at_rest_is_the_static_deflection():
    beam = uic60(b=4e7)
    beta = (beam.b / (4 * beam.EI)) ** 0.25
    assert steady_deflection(beam, load=1e5, speed=0.0, model="euler-bernoulli") == pytest.approx(
        1e5 * beta / (2 * beam.b), rel=1e-12)
    K0 = stiffness_laplace(beam, np.array([0j]))[0].real
    assert steady_deflection(beam, load=1e5, speed=0.0) == pytest.approx(1e5 / K0, rel=1e-12)
    with pytest.raises(ParameterError, match="needs a bed"):
        steady_deflection(uic60(b=0.0), load=1.0, speed=10.0)


@pytest.mark.parametrize("model,frac,c", [("timoshenko", 0.7, 0.0), ("timoshenko", 0.3, 2e5),
                                          ("euler-bernoulli", 0.7, 0.0), ("euler-bernoulli", 0.3, 2e5)])
def test_moving_load_on_a_section_with_absorbing_ends(model, frac, c):
    # b = 4e7 N/m^2, 100 kN, a 0.12 s raised-cosine ramp; after the ramp and 30 ms more, w under the
    # load vs the steady state: target 2e-3 (measured 2.7e-4 .. 1.2e-3)
    beam = uic60(b=4e7, c=c)
    v = frac * critical_speed(beam)
    T = RAMP + SETTLE
    sec = TrackSection(beam, length=v * T + 8.0, element_size=DX, h=H, model=model)
    t, x, w = moving_load_response(sec, load=1e5, speed=v, x0=4.0, ramp=RAMP, t_end=T)
    ws = steady_deflection(beam, load=1e5, speed=v, model=model)
    after = t >= RAMP + SETTLE / 2
    assert np.max(np.abs(w[after] - ws)) <= 2e-3 * abs(ws)
    assert np.allclose(np.diff(x), v * H)


def test_load_must_stay_on_the_section():
    sec = TrackSection(uic60(), length=2.0, element_size=0.1, h=1e-4, ends="free")
    with pytest.raises(ParameterError, match="the load leaves the section"):
        moving_load_response(sec, load=1.0, speed=100.0, x0=1.0, t_end=0.1)


def test_moving_load_on_sleepers_with_periodic_ends_is_the_long_section():
    # issue target: a moving load at 40 m/s on the periodic track, the section with periodic ends equal
    # to a long section to <= 1e-4 over the steady window. The default sleepered track (its periodic
    # end ships with the package at h = 5e-5), 100 kN ramped in over 50 ms, w under the load over
    # 70-120 ms; the long section has 50 bays each side of the load's path. Measured: 2 bays with
    # periodic ends 7.2e-7 (4 bays 1.6e-8, 8 bays 5.0e-9), with ends on the equivalent bed 4.8e-4
    from infinite_beam import relative_l2_error
    from infinite_beam.track import DiscreteSupports

    rail, sup, v, T, ramp = uic60(b=0.0, c=0.0), DiscreteSupports(), 40.0, 0.12, 0.05

    def run(bays, end_track):
        m = bays * sup.spacing
        sec = TrackSection(rail, length=2 * m + v * T, element_size=0.05, h=5e-5, supports=sup, end_track=end_track)
        return moving_load_response(sec, load=1e5, speed=v, x0=m, ramp=ramp, t_end=T)

    t, _, w_long = run(50, "periodic")
    steady = t >= ramp + 0.02
    assert relative_l2_error(run(2, "periodic")[2][steady], w_long[steady]) <= 1e-4
    assert relative_l2_error(run(2, "equivalent-bed")[2][steady], w_long[steady]) >= 1e-4
