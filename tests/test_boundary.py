import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose, assert_array_equal

from infinite_beam import (
    InputError,
    ParameterError,
    TimoshenkoBoundary,
    fit_paper,
    inverse_response,
    raised_cosine_pulse,
    rectangular_pulse,
    relative_l2_error,
)

H = 1e-7


def _pulse_forces(load, n):
    return load(H * np.arange(n) + 0.5 * H)


@pytest.mark.parametrize("method, order, realization", [
    ("paper", 5, "splitting"), ("paper", 7, "splitting"), ("paper", 8, "splitting"),
    ("paper", 8, "state-space"), ("vf", 8, "state-space"), ("sk", 8, "state-space"),
])
def test_stepping_matches_yardstick_of_same_rational_stiffness(beam0, method, order, realization):
    # Isolates the integrator: the yardstick is computed with the fitted
    # (rational) stiffness itself, so only time-stepping error remains.
    # Issue bound 1e-6; measured about 8e-12 (exact discretisation).
    bd = TimoshenkoBoundary.from_beam(beam0, order=order, h=H, spring=5e8, realization=realization,
                                      method=method)
    load = rectangular_pulse(1.0, 1e-6)
    t_end = 3e-3
    ref = inverse_response(bd.fit.stiffness_laplace, load, t_end=t_end, dt=H, spring=5e8,
                           c_inf=bd.fit.c_inf, alpha=1.0)
    w = np.concatenate([[0.0], bd.run(_pulse_forces(load, ref.t.size - 1))])
    assert relative_l2_error(w, ref.w) < 1e-9


@pytest.mark.parametrize("dof, spring", [("moment", 2e6), ("force", 0.0)])
def test_smooth_load_first_order_hold(beam_b, dof, spring):
    # piecewise-linear (FOH) input: step(u, u_end) is exact for it
    fit = fit_paper(beam_b, dof=dof, order=6)
    bd = TimoshenkoBoundary(fit, h=H, spring=spring)
    load = raised_cosine_pulse(1.0, 2e-5, H, unit="N" if dof == "force" else "N m")
    t_end = 1e-3
    ref = inverse_response(fit.stiffness_laplace, load, t_end=t_end, dt=H, spring=spring,
                           c_inf=fit.c_inf, alpha=1.0)
    t = ref.t
    u = load(t)
    w = np.concatenate([[0.0], bd.run(u[:-1], u[1:])])
    assert relative_l2_error(w, ref.w) < 1e-9


def test_impedance_matches_lsim(beam_b):
    # independent reference: scipy.signal.lsim (linear interpolation of the
    # input, exact) of P/Q, plus spring and dashpot
    fit = fit_paper(beam_b, order=6)
    k = 1e8
    bd = TimoshenkoBoundary(fit, h=H, causality="impedance", spring=k, realization="state-space")
    t = H * np.arange(2001)
    w = 1e-6 * np.sin(2 * np.pi * 3000 * t) * np.exp(-t / 1e-4)
    v = np.gradient(w, t)
    sys = scipy.signal.lti(fit.P[::-1], fit.Q[::-1])
    _, y, _ = scipy.signal.lsim(sys, w, t)
    F_ref = k * w + fit.c_inf * v + y
    F = np.array([bd.step(w[i], v[i]) for i in range(1, t.size)])  # w(0) = 0: at rest
    assert_allclose(F, F_ref[1:], rtol=1e-7, atol=1e-9 * np.max(np.abs(F_ref)))


def test_admittance_impedance_inverse(beam_b):
    # the impedance port fed with the admittance port's w (linear in each step)
    # returns the force, when the force is such that w is piecewise linear:
    # check the transfer functions instead, exactly
    fit = fit_paper(beam_b, order=5)
    a = TimoshenkoBoundary(fit, h=H, spring=3e7)
    z = TimoshenkoBoundary(fit, h=H, spring=3e7, causality="impedance")
    s = 1j * np.linspace(1.0, 1e5, 50)
    assert_allclose(a.transfer(s), z.transfer(s), rtol=1e-12)
    assert_allclose(a.transfer(s), 3e7 + fit.stiffness_laplace(s), rtol=1e-9)


def test_state_get_set_is_bit_identical(beam0):
    bd = TimoshenkoBoundary.from_beam(beam0, order=8, h=H, spring=5e8, method="paper")
    rng = np.random.default_rng(1)
    F = rng.normal(size=300) * 1e5
    bd.run(F[:100])
    snap = bd.get_state()
    first = bd.run(F[100:])
    out1 = bd.step(1.0)
    bd.set_state(snap)
    assert bd.t == pytest.approx(100 * H)
    second = bd.run(F[100:])
    assert_array_equal(first, second)
    assert bd.step(1.0) == out1
    bd.reset()
    assert bd.t == 0 and np.all(bd.get_state()["z"] == 0)
    again = bd.run(F[:100])
    bd.reset()
    assert_array_equal(again, bd.run(F[:100]))


@pytest.mark.parametrize("causality, args, match", [
    ("admittance", (float("nan"),), r"force F \[N\] must be finite"),
    ("admittance", (1.0, float("inf")), r"force F at step end \[N\] must be finite"),
    ("admittance", ("x",), r"force F \[N\] must be a real number"),
    ("impedance", (float("nan"), 0.0), r"displacement w \[m\] must be finite"),
    ("impedance", (0.0, float("inf")), r"velocity v \[m/s\] must be finite"),
])
def test_bad_step_input_leaves_state_unchanged(beam_b, causality, args, match):
    bd = TimoshenkoBoundary.from_beam(beam_b, order=5, h=H, causality=causality)
    good = (1e3,) if causality == "admittance" else (1e-9, 1e-3)
    for _ in range(5):
        bd.step(*good)
    before = bd.get_state()
    with pytest.raises(InputError, match=match):
        bd.step(*args)
    after = bd.get_state()
    assert_array_equal(before["z"], after["z"])
    assert before["n_steps"] == after["n_steps"]
    # and the next valid step continues as if nothing happened
    ref = TimoshenkoBoundary.from_beam(beam_b, order=5, h=H, causality=causality)
    for _ in range(6):
        r = ref.step(*good)
    assert bd.step(*good) == r


def test_moment_dof_names_its_units(beam_b):
    bd = TimoshenkoBoundary.from_beam(beam_b, dof="moment", order=5, h=H)
    with pytest.raises(InputError, match=r"moment M \[N m\]"):
        bd.step(float("nan"))


@pytest.mark.parametrize("kw, exc, match", [
    (dict(h=0.0), InputError, r"time step h \[s\] must be finite and in \(0, inf\); received 0.0"),
    (dict(h=H, spring=-1.0), ParameterError, r"support spring k \[N/m\].*received -1.0"),
    (dict(h=H, causality="both"), ParameterError, r"causality must be one of"),
    (dict(h=H, realization="magic"), ParameterError, r"realization must be one of"),
])
def test_bad_boundary_parameters(beam_b, kw, exc, match):
    fit = fit_paper(beam_b, order=4)
    with pytest.raises(exc, match=match):
        TimoshenkoBoundary(fit, **kw)


def test_set_state_rejects_wrong_shape(beam_b):
    bd = TimoshenkoBoundary.from_beam(beam_b, order=5, h=H)
    other = TimoshenkoBoundary.from_beam(beam_b, order=7, h=H)
    with pytest.raises(InputError, match="internal variables"):
        bd.set_state(other.get_state())


def test_timoshenko_step_change_only_at_rest(beam_b):
    bd = TimoshenkoBoundary.from_beam(beam_b, order=6, h=H)
    bd.step(1e3)
    with pytest.raises(InputError, match=r"cannot change mid-run"):
        bd.set_step(2 * H)
    assert bd.h == H and bd.n_steps == 1
    bd.reset()
    bd.set_step(2 * H)
    ref = TimoshenkoBoundary(bd.fit, h=2 * H)
    assert bd.step(1e3) == ref.step(1e3)
