import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.special import gamma

from infinite_beam import (
    ParameterError,
    dynamic_stiffness,
    exact_response,
    rectangular_pulse,
    relative_l2_error,
    sampled_load,
)

PULSE = rectangular_pulse(1.0, 1e-6)  # Eq. (82)

CASES = [
    # model, dof, b [N/m^2], spring
    ("timoshenko", "force", 0.0, 5e8),  # Fig. 5 system
    ("timoshenko", "force", 4.375e6, 0.0),  # slow ring-down at the cut-off
    ("timoshenko", "force", 0.0, 0.0),  # no static stiffness: w ~ sqrt(t)
    ("timoshenko", "moment", 0.0, 1e6),
    ("euler-bernoulli", "force", 0.0, 5e8),  # Fig. 6 system
    ("euler-bernoulli", "force", 4.375e6, 0.0),
    ("euler-bernoulli", "moment", 4.375e6, 1e6),
]


@pytest.mark.parametrize("model, dof, b, spring", CASES)
def test_aliasing_and_truncation_below_1e8_of_peak(beam_b, model, dof, b, spring):
    # Doubling the period (wrap-around) and halving the internal step
    # (truncation of the frequency sum) changes the result by < 1e-8 of the
    # peak; measured 1e-14 .. 3e-9.
    beam = beam_b.with_(b=b)
    kw = dict(model=model, dof=dof, spring=spring, t_end=5e-3, dt=1e-7)
    r = exact_response(beam, PULSE, **kw)
    peak = np.max(np.abs(r.w))
    r_long = exact_response(beam, PULSE, period_factor=8.0, **kw)
    r_fine = exact_response(beam, PULSE, oversample=2, **kw)
    assert np.max(np.abs(r_long.w - r.w)) < 1e-8 * peak
    assert np.max(np.abs(r_fine.w - r.w)) < 1e-8 * peak
    assert r.info["wraparound_bound"] < 1e-12


def test_fig5_peak(beam0):
    # Fig. 5 of the paper: peak about 4e-6 m shortly after the pulse
    r = exact_response(beam0, PULSE, spring=5e8, t_end=4.5e-3, dt=1e-7)
    i = np.argmax(r.w)
    assert 3.9e-6 < r.w[i] < 4.3e-6
    assert 0.1e-3 < r.t[i] < 0.4e-3
    assert r.w[0] == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_static_limit_with_long_constant_load(beam_b, model):
    # a constant force F0 held long enough gives w -> F0 / (k + K_F(0)); what
    # is left at 0.2 s is the slow ring-down at the cut-off omega~1 (measured
    # 1.8e-5 relative for both models)
    k, F0, dt = 5e8, 1e3, 1e-5
    load = sampled_load(np.full(20002, F0), dt, hold="zoh")
    r = exact_response(beam_b, load, model=model, spring=k, t_end=0.2, dt=dt)
    K0 = dynamic_stiffness(beam_b, [0.0], model=model)[0].real
    assert r.w[-1] == pytest.approx(F0 / (k + K0), rel=5e-5)


def test_sampled_load_equals_analytic_pulse(beam0):
    # the Eq. (82) pulse as 10 held samples of 1e6 N on h = 1e-7 s
    load = sampled_load(np.full(10, 1e6), 1e-7, hold="zoh")
    kw = dict(spring=5e8, t_end=2e-3, dt=1e-7)
    r1 = exact_response(beam0, load, **kw)
    r2 = exact_response(beam0, PULSE, **kw)
    assert relative_l2_error(r1.w, r2.w) < 1e-10


def test_euler_bernoulli_free_beam_is_closed_form(beam0):
    # b = 0, k = 0: w = (F0 / c) [t^(3/2) - (t - h0)^(3/2)] / Gamma(5/2), Eq. (76)
    c = 2 * np.sqrt(2) * beam0.EI * (beam0.rhoA / beam0.EI) ** 0.75
    r = exact_response(beam0, PULSE, model="euler-bernoulli", t_end=1e-3, dt=1e-7)
    F0, h0 = 1e6, 1e-6
    w = F0 / c * (r.t**1.5 - np.maximum(r.t - h0, 0) ** 1.5) / gamma(2.5)
    assert_allclose(r.w, w, rtol=1e-12, atol=1e-12 * w.max())


def test_timoshenko_free_beam_grows_like_sqrt_t(beam0):
    # without spring and bed the late response follows the EB one: w ~ sqrt(t)
    kw = dict(t_end=0.02, dt=1e-6)
    wT = exact_response(beam0, PULSE, **kw).w
    wE = exact_response(beam0, PULSE, model="euler-bernoulli", **kw).w
    assert wT[-1] / wE[-1] == pytest.approx(1.0, abs=0.01)
    assert wT[-1] / wT[len(wT) // 4] == pytest.approx(2.0, rel=0.01)


def test_bad_yardstick_input(beam0):
    with pytest.raises(ParameterError, match=r"support spring k \[N/m\].*received -1.0"):
        exact_response(beam0, PULSE, spring=-1.0, t_end=1e-3, dt=1e-7)
    with pytest.raises(ParameterError, match=r"time step dt \[s\]"):
        exact_response(beam0, PULSE, t_end=1e-3, dt=0.0)
    with pytest.raises(ParameterError, match=r"impulse \[N s\] must be nonzero"):
        rectangular_pulse(0.0, 1e-6)
    with pytest.raises(ParameterError, match="differ in shape"):
        relative_l2_error(np.zeros(3), np.ones(4))
