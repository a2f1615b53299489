"""Euler-Bernoulli boundary: fractional derivatives, history, accuracy."""
import numpy as np
import pytest
from numpy.testing import assert_array_equal
from scipy.special import gamma

from infinite_beam import (
    EulerBernoulliBoundary,
    InputError,
    ParameterError,
    exact_response,
    raised_cosine_pulse,
    rectangular_pulse,
    relative_l2_error,
)
from infinite_beam.rational import fit_stiffness
from infinite_beam.fractional import FractionalDerivative, cq_weights, soe_weights

H = 1e-7
PULSE = rectangular_pulse(1.0, 1e-6)  # Eq. (82)


def _run(bd, load, n):
    return np.concatenate([[0.0], bd.run(load(H * np.arange(n) + 0.5 * H))])


def d_nu_sin(nu, t):
    """RL derivative of sin with zero history: sum (-1)^k t^(2k+1-nu) / Gamma(2k+2-nu)."""
    k = np.arange(60)
    return np.sum((-1.0) ** k * t ** (2 * k + 1 - nu) / gamma(2 * k + 2 - nu))


def test_weights_recurrences():
    # GL: binomial coefficients of (1 - z)^nu; BDF2: of ((3 - 4z + z^2)/2)^nu
    # (reference: direct power-series product computed with numpy.polynomial)
    for nu in (1.5, 0.5):
        g = cq_weights(nu, 6, "gl")
        assert g[0] == 1.0 and g[1] == pytest.approx(-nu) and g[2] == pytest.approx(nu * (nu - 1) / 2)
        b = cq_weights(nu, 200, "bdf2")
        # sum of the weights is the generating function at z = 1: 0 (slowly)
        assert abs(np.sum(cq_weights(nu, 200000, "bdf2"))) < abs(b[0]) * 2e-3
        assert b[0] == pytest.approx(1.5**nu)
        assert b[1] == pytest.approx(-2 * nu * 1.5 ** (nu - 1))


@pytest.mark.parametrize("scheme", ["gl", "bdf2"])
@pytest.mark.parametrize("nu", [1.5, 0.5])
@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10])
def test_sum_of_exponentials_meets_tolerance(scheme, nu, tol):
    amp, rate = soe_weights(nu, scheme, tol)
    w = cq_weights(nu, 300000, scheme)
    j = np.unique(np.logspace(np.log10(32), np.log10(w.size - 1), 200).astype(int))
    approx = (amp[None, :] * rate[None, :] ** j[:, None]).sum(axis=1)
    assert np.max(np.abs(approx / w[j] - 1)) <= tol
    assert amp.size < 160


@pytest.mark.parametrize("nu", [1.5, 0.5])
def test_convergence_order_of_operators_on_smooth_data(nu):
    # D^nu sin(t) against its series: at t = 1, GL is order 1 and BDF2 order 2;
    # in the max norm over (0, 1] BDF2 is order 2 only with the starting
    # correction (exact for w = t), which is what it is for
    at_1 = {"gl": [], "bdf2": []}
    sup = {True: [], False: []}
    for N in (100, 200, 400):
        h = 1.0 / N
        t = h * np.arange(1, N + 1)
        exact = np.array([d_nu_sin(nu, ti) for ti in t])
        for scheme, corr in (("gl", False), ("bdf2", True), ("bdf2", False)):
            D = FractionalDerivative(nu, h, scheme=scheme, correction=corr)
            vals = []
            for ti in t:
                vals.append(D.value(np.sin(ti)))
                D.push(np.sin(ti))
            # relative to the leading behaviour t^(1-nu) / Gamma(2-nu) of D^nu sin
            err = np.abs(np.array(vals) - exact) / (t ** (1 - nu) / gamma(2 - nu))
            if scheme == "gl":
                at_1["gl"].append(err[-1])
            else:
                sup[corr].append(err.max())
                if corr:
                    at_1["bdf2"].append(err[-1])

    def order(e):
        return np.log2(e[-2] / e[-1])

    assert 0.9 < order(at_1["gl"]) < 1.1
    assert 1.9 < order(at_1["bdf2"]) < 2.1
    assert 1.8 < order(sup[True]) < 2.1
    assert order(sup[False]) < 0.5  # without the correction the start does not converge


@pytest.mark.parametrize("scheme", ["gl", "bdf2"])
@pytest.mark.parametrize("history", ["full", "fast"])
def test_fig6_system_against_yardstick(beam0, scheme, history):
    # Fig. 6 system (Eq. 83): b = 0, k = 5e8 N/m, pulse of Eq. (82), h = 1e-7,
    # 0-5 ms. Issue bound 1e-3; measured 2.5e-4 (GL) and 2.7e-4 (BDF2), the
    # error being the pulse's two jumps.
    ref = exact_response(beam0, PULSE, model="euler-bernoulli", spring=5e8, t_end=5e-3, dt=H)
    bd = EulerBernoulliBoundary(beam0, h=H, spring=5e8, scheme=scheme, history=history)
    w = _run(bd, PULSE, ref.t.size - 1)
    assert relative_l2_error(w, ref.w) < 1e-3


@pytest.mark.parametrize("scheme, order", [("gl", 1.0), ("bdf2", 2.0)])
@pytest.mark.parametrize("held", [True, False])
def test_measured_convergence_order_smooth_load(beam0, scheme, order, held):
    # raised-cosine pulse (0.2 ms), b = 0, k = 5e8, the load held over each step at its midpoint
    # value (BDF2: the held-load correction) or ramped between the step ends (read there, no correction):
    # measured 1.00 (GL), 2.00 (BDF2) either way
    k, dt0, t_end = 5e8, 2.5e-8, 2e-3
    load = raised_cosine_pulse(1.0, 2e-4, dt0)
    ref = exact_response(beam0, load, model="euler-bernoulli", spring=k, t_end=t_end, dt=dt0)
    errs = []
    for m in (16, 8, 4):
        h = dt0 * m
        n = int(round(t_end / h))
        bd = EulerBernoulliBoundary(beam0, h=h, spring=k, scheme=scheme, history="fast",
                                    held_correction=held and scheme == "bdf2")  # (GL: the quadrature's own)
        u = bd.run(load(h * (np.arange(n) + 0.5))) if held else bd.run(load(h * np.arange(n)),
                                                                          load(h * np.arange(1, n + 1)))
        errs.append(relative_l2_error(np.concatenate([[0.0], u]), ref.w[::m]))
    p = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(p - order) < 0.1), (p, errs)


@pytest.mark.parametrize("spring", [5e8, 0.0])
def test_winkler_bed_against_yardstick(beam_b, spring):
    # Eq. (72) with b = 4.375e6: rational part (the boundary's default fit) +
    # tempered fractional term c (s + omega~1)^(3/2); issue target 1e-3.
    # Measured 3.7e-4 (k = 5e8, M = 7) and 3.3e-4 (k = 0, M = 13).
    ref = exact_response(beam_b, PULSE, model="euler-bernoulli", spring=spring, t_end=4.5e-3, dt=H)
    bd = EulerBernoulliBoundary(beam_b, h=H, spring=spring, history="fast")
    w = _run(bd, PULSE, ref.t.size - 1)
    assert relative_l2_error(w, ref.w) < 1e-3


@pytest.mark.parametrize("scheme, total, after", [("gl", 0.02, 4e-4), ("bdf2", 0.045, 8e-4)])
def test_moment_dof(beam0, scheme, total, after):
    # b = 0 moment/rotation (Eq. 76, nu = 1/2), rotational spring 1e6 N m/rad,
    # moment pulse 1 N m s over 1 us. Measured: 1.5e-2 (GL) and 3.5e-2 (BDF2)
    # over 0-2 ms, nearly all of it during the pulse, where phi starts like
    # t^(1/2) and 10 steps resolve it; after 20 us 2.2e-4 and 4.3e-4.
    load = rectangular_pulse(1.0, 1e-6, unit="N m")
    ref = exact_response(beam0, load, model="euler-bernoulli", dof="moment", spring=1e6, t_end=2e-3, dt=H)
    bd = EulerBernoulliBoundary(beam0, h=H, dof="moment", spring=1e6, scheme=scheme, history="fast")
    w = _run(bd, load, ref.t.size - 1)
    late = ref.t > 2e-5
    assert relative_l2_error(w, ref.w) < total
    assert relative_l2_error(w[late], ref.w[late]) < after


@pytest.mark.parametrize("nu", [0.5, 1.5])
def test_fast_history_weights_are_the_convolution_weights_over_1e5_steps(nu):
    # the fast history's response to one unit value is the CQ weight of every lag (fractional.cq_weights,
    # the full history's): measured relative 1.2e-10 (nu = 0.5), 1.5e-9 (nu = 1.5) beyond the exact local
    # window for history_tol = 1e-8; so any input is reproduced to ~tol over 1e5 steps (the run below)
    from infinite_beam.fractional import N_LOCAL, FractionalDerivative, cq_weights

    f = FractionalDerivative(nu, H, history="fast", tol=1e-8)
    n = 100_000
    hist = np.empty(n)
    f.push(1.0)
    for k in range(n):
        hist[k] = f.history_term()
        f.push(0.0)
    ref = (cq_weights(nu, n + 2) * f.scale)[1:n + 1]
    assert np.all(hist[:N_LOCAL] == ref[:N_LOCAL])  # the local window is exact
    assert np.max(np.abs(hist[N_LOCAL:] - ref[N_LOCAL:]) / np.abs(ref[N_LOCAL:])) <= 1e-8


def test_fast_history_matches_full_over_a_run(beam0):
    # issue bound: max difference <= 1e-6 of the peak (the weights above hold it for any length)
    rng = np.random.default_rng(3)
    F = np.zeros(10000)
    F[:10] = 1e6
    F[rng.integers(0, F.size, 50)] = rng.normal(size=50) * 1e5
    a = EulerBernoulliBoundary(beam0, h=H, spring=5e8, history="full")
    b = EulerBernoulliBoundary(beam0, h=H, spring=5e8, history="fast")
    m0 = b.memory_bytes
    wa, wb = a.run(F), b.run(F)
    assert np.max(np.abs(wa - wb)) <= 1e-6 * np.max(np.abs(wa))
    # fixed memory (70 kB, independent of the number of steps) vs 8 bytes per step and more
    assert b.memory_bytes == m0 < 100_000 and a.memory_bytes > 8 * 1e4


def test_impedance_matches_admittance(beam_b):
    # feed the admittance port's w into an impedance port (same discrete
    # operator, no starting correction, the quadrature's own output): it returns the force
    adm = EulerBernoulliBoundary(beam_b, h=H, spring=5e8, scheme="bdf2", held_correction=False)
    imp = EulerBernoulliBoundary(beam_b, h=H, spring=5e8, causality="impedance", fit=adm.fit,
                                 correction=None)
    F = PULSE(H * np.arange(2000) + 0.5 * H)
    for f in F:
        w, v = adm.step(f)
        assert imp.step(w, v) == pytest.approx(f, abs=1e-6 * 1e6)


@pytest.mark.parametrize("history", ["full", "fast"])
def test_state_restore_is_bit_identical(beam_b, history):
    bd = EulerBernoulliBoundary(beam_b, h=H, spring=5e8, history=history)
    rng = np.random.default_rng(5)
    F = rng.normal(size=400) * 1e4
    bd.run(F[:150])
    snap = bd.get_state()
    first = bd.run(F[150:])
    bd.set_state(snap)
    assert_array_equal(first, bd.run(F[150:]))
    bd.reset()
    again = bd.run(F[:50])
    bd.reset()
    assert_array_equal(again, bd.run(F[:50]))


@pytest.mark.parametrize("args, match", [
    ((float("nan"),), r"force F \[N\] must be finite"),
    ((float("inf"),), r"force F \[N\] must be finite"),
])
def test_bad_input_leaves_state_unchanged(beam0, args, match):
    bd = EulerBernoulliBoundary(beam0, h=H, spring=5e8, history="fast")
    bd.run(np.full(40, 1e5))
    before = bd.get_state()
    with pytest.raises(InputError, match=match):
        bd.step(*args)
    ref = EulerBernoulliBoundary(beam0, h=H, spring=5e8, history="fast")
    ref.run(np.full(40, 1e5))
    assert bd.step(2e5) == ref.step(2e5)
    assert before["n_steps"] == 40


def test_impedance_bad_displacement(beam0):
    bd = EulerBernoulliBoundary(beam0, h=H, causality="impedance")
    bd.step(1e-9, 0.0)
    with pytest.raises(InputError, match=r"displacement w \[m\] must be finite"):
        bd.step(float("nan"), 0.0)
    assert bd.n_steps == 1


@pytest.mark.parametrize("kw, exc, match", [
    (dict(h=0.0), InputError, r"time step h \[s\] must be finite and in \(0, inf\); received 0.0"),
    (dict(h=-1e-7), InputError, r"time step h \[s\].*received -1e-07"),
    (dict(h=H, history_tol=0.0), ParameterError, r"history tolerance history_tol \[-\].*\(0, 0.01\]; received 0.0"),
    (dict(h=H, history_tol=0.05), ParameterError, r"history_tol \[-\].*received 0.05"),
    (dict(h=H, history="lazy"), ParameterError, r"history must be one of"),
    (dict(h=H, scheme="rk4"), ParameterError, r"scheme must be one of"),
    (dict(h=H, spring=-1.0), ParameterError, r"support spring k \[N/m\].*received -1.0"),
])
def test_bad_parameters(beam0, kw, exc, match):
    with pytest.raises(exc, match=match):
        EulerBernoulliBoundary(beam0, **kw)


def test_changing_step_mid_run_is_rejected(beam0):
    bd = EulerBernoulliBoundary(beam0, h=H, spring=5e8)
    bd.run(np.full(5, 1e5))
    before = bd.get_state()
    with pytest.raises(InputError, match=r"cannot change mid-run .* call reset\(\) first"):
        bd.set_step(2e-7)
    assert bd.h == H and bd.get_state()["n_steps"] == before["n_steps"]
    bd.reset()
    bd.set_step(2e-7)
    assert bd.h == 2e-7


def test_moment_dof_with_bed_tempered_asymptote(beam_b):
    # K_M with b = 4.375e6: the default fit takes the tempered asymptote
    # c (s + omega~1)^(1/2), so that the fitted remainder is regular at s = 0.
    # Measured: M = 14, impulse error 4.3e-4 (tol 5e-4); a moment pulse on
    # k = 0 is 6.8e-4 from the yardstick after the first 20 us (3.4e-2
    # overall: the t^(1/2) start, as for b = 0, test_moment_dof). With the
    # plain asymptote (shift 0) M = 32 reached only 7.0e-3 (README).
    fit = fit_stiffness(beam_b, model="euler-bernoulli", dof="moment")
    assert fit.shift == pytest.approx(beam_b.omega1)
    assert fit.check()["passive"] and fit.report["impulse_error"] <= 5e-4
    plain = fit_stiffness(beam_b, model="euler-bernoulli", dof="moment", order=fit.order, shift=0.0)
    assert plain.report["impulse_error"] > 10 * fit.report["impulse_error"]
    load = rectangular_pulse(1.0, 1e-6, unit="N m")
    ref = exact_response(beam_b, load, model="euler-bernoulli", dof="moment", t_end=4.5e-3, dt=H)
    bd = EulerBernoulliBoundary(beam_b, h=H, dof="moment", fit=fit, history="fast")
    phi = _run(bd, load, ref.t.size - 1)
    late = ref.t > 2e-5
    assert relative_l2_error(phi[late], ref.w[late]) < 1e-3
    # and the FMU's port model with model = 2 and the defaults initialises
    from infinite_beam.fmu.port import PortModel

    port = PortModel("admittance")
    port.set_parameter("model", 2)
    port.initialize()
    port.inputs["M"] = 1.0
    port.do_step(0.0, 1e-7)
    assert port.outputs["phi"] > 0


@pytest.mark.parametrize("history", ["full", "fast"])
@pytest.mark.parametrize("scheme, order", [("gl", 1.0), ("bdf2", 1.93)])
def test_tempered_derivative_converges(scheme, order, history):
    # (s + a)^(1/2) of w = t^2 e^{-at} is e^{-at} 2 t^(3/2) / Gamma(5/2)
    # (modulation); measured orders 1.00 (GL) and 1.92-1.93 (BDF2), a = 300 1/s
    a, T, nu = 300.0, 5e-3, 0.5
    errs = []
    for n in (250, 500, 1000):
        h = T / n
        D = FractionalDerivative(nu, h, scheme=scheme, history=history, shift=a)
        t = h * np.arange(1, n + 1)
        w = t**2 * np.exp(-a * t)
        out = np.empty(n)
        for k in range(n):
            out[k] = D.value(w[k])
            D.push(w[k])
        exact = np.exp(-a * t) * 2 * t ** (2 - nu) / gamma(3 - nu)
        errs.append(np.linalg.norm(out - exact) / np.linalg.norm(exact))
    p = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(p - order) < 0.1), p


def test_tempered_correction_is_exact_for_modulated_ramp():
    # with the linear starting correction the tempered quadrature is exact
    # for w = t e^{-at}: (s + a)^nu w = e^{-at} t^(1 - nu) / Gamma(2 - nu)
    a, h, nu = 300.0, 2e-5, 1.5
    D = FractionalDerivative(nu, h, scheme="bdf2", history="fast", shift=a, correction="linear")
    t = h * np.arange(1, 301)
    w = t * np.exp(-a * t)
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = D.value(w[k])
        D.push(w[k])
    exact = np.exp(-a * t) * t ** (1 - nu) / gamma(2 - nu)
    assert np.max(np.abs(out - exact) / np.abs(exact)) < 1e-9
    other = FractionalDerivative(nu, h, scheme="bdf2", history="fast", shift=0.0, correction="linear")
    with pytest.raises(InputError, match="shift"):
        other.set_state(D.get_state())
