"""A wheel rolling over a section with absorbing ends, Hertz contact (vehicle_track.solver, vehicle_track.irregularities).
References: on a smooth rail the steady state is the moving load W (the
closed form of moving_load.py) with the Hertz compression (W/k_H)^(2/3)."""
import numpy as np
import pytest

from infinite_beam import uic60
from infinite_beam.track.moving_load import steady_deflection
from infinite_beam.rational.cache import cached_fit
from infinite_beam.track.section import TrackSection
from infinite_beam.vehicle_track import Wheel, dipped_joint, rolling_wheel_response, wheel_flat

H, RAMP, SETTLE, V = 5e-5, 0.12, 0.06, 50.0


@pytest.fixture(scope="module")
def section():
    beam = uic60(b=4e7, c=1e5)
    return TrackSection(beam, length=V * (RAMP + SETTLE) + 16.0, element_size=0.05, h=H,
                        end_fit=cached_fit(beam, kind="end", model="timoshenko", side="right", h=H))


def test_smooth_rail_is_the_moving_load_with_hertz_compression(section):
    wheel = Wheel()
    res = rolling_wheel_response(section, wheel, speed=V, x0=8.0, t_end=RAMP + SETTLE, ramp=RAMP)
    after = res["t"] >= RAMP + SETTLE / 2
    ws = steady_deflection(section.beam, load=wheel.W, speed=V)
    # measured: F within 1.5e-3 of W, w 1.7e-4 from the steady state, compression 9.7e-4 from Hertz's
    assert np.max(np.abs(res["F"][after] / wheel.W - 1.0)) <= 3e-3
    assert np.max(np.abs(res["w"][after] - ws)) <= 2e-3 * ws
    comp = res["z"][after] - res["w"][after]
    assert np.max(np.abs(comp / wheel.static_compression - 1.0)) <= 3e-3


def test_dipped_joint_and_loss_of_contact(section):
    wheel = Wheel()
    x_joint = 8.0 + V * (RAMP + 0.02)
    mild = rolling_wheel_response(section, wheel, speed=V, x0=8.0, t_end=RAMP + SETTLE, ramp=RAMP,
                                  irregularity=dipped_joint(x_joint, 1e-3, 0.5))
    # 1 mm over 0.5 m at 50 m/s: the wheel unloads entering the dip and hits its far side
    # (measured 0.52 W and 1.77 W)
    assert mild["F"].max() > 1.3 * wheel.W and mild["F"][mild["t"] > RAMP].min() < 0.8 * wheel.W
    deep = rolling_wheel_response(section, wheel, speed=V, x0=8.0, t_end=RAMP + SETTLE, ramp=RAMP,
                                  irregularity=dipped_joint(x_joint, 1e-2, 0.3))
    lost = deep["F"][deep["t"] > RAMP] == 0.0
    assert lost.any() and np.all(np.isfinite(deep["F"])) and deep["F"].min() >= 0.0
    assert deep["F"][-1] > 0  # back in contact


def test_wheel_flat_repeats_every_circumference():
    r = wheel_flat(1.0, 0.05, 2e-3, radius=0.46)
    circ = 2 * np.pi * 0.46
    x = np.array([0.5, 1.0, 1.025, 1.05, 1.025 + circ, 1.025 + 2 * circ, 1.2])
    assert np.allclose(r(x), [0.0, 0.0, 2e-3, 0.0, 2e-3, 2e-3, 0.0], atol=1e-15)


def test_random_roughness_has_its_psd_and_is_seeded():
    from infinite_beam.vehicle_track.irregularities import fra_psd, random_roughness
    from scipy.integrate import quad

    S = fra_psd()
    a, b = random_roughness(S, seed=7), random_roughness(S, seed=7)
    x = np.linspace(0.0, 500.0, 20001)
    assert np.array_equal(a(x), b(x))
    band = quad(S, 2 * np.pi / 30.0, 2 * np.pi / 0.1, limit=200)[0]
    assert a.variance == pytest.approx(band, rel=1e-3)  # the discrete sum of the PSD over the band
    # the sampled profile's variance over 500 m: within the scatter of a random profile (measured -13 %)
    assert np.var(a(x)) == pytest.approx(band, rel=0.3)
    assert not np.array_equal(a(x), random_roughness(S, seed=8)(x))


def test_wheel_flat_impact(section):
    wheel = Wheel()
    flat = wheel_flat(8.0 + V * (RAMP + 0.01), 0.05, 0.5e-3)
    res = rolling_wheel_response(section, wheel, speed=V, x0=8.0, t_end=RAMP + SETTLE, ramp=RAMP,
                                 irregularity=flat)
    after = res["t"] > RAMP
    # a 50 mm, 0.5 mm flat at 50 m/s: the wheel loses contact and lands at 4.2 W (measured)
    assert res["F"][after].max() > 2.0 * wheel.W and res["F"][after].min() == 0.0
    assert np.all(np.isfinite(res["F"]))
