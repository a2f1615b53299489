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
import re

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


def pinned_pinned_frequency(model: str) -> float:
    """The pinned-pinned frequency [Hz] of the default track: where the least-decaying Bloch wave decays
    least (the rail's mode with its nodes at the supports, which the supports hardly damp)."""
    from infinite_beam.track.reflection import periodic_reflection

    lo, hi = (1100.0, 1300.0) if model == "timoshenko" else (1300.0, 1550.0)
    f = np.linspace(lo, hi, 4001)
    decay = periodic_reflection(RAIL, SUP, 2 * np.pi * f, elements_per_bay=None, model=model)["decay"]
    return float(f[np.argmin(decay)])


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
    # the reflection of the rail's exact Bloch waves at the fitted end (the equivalent bed's: up to 0.9), on a
    # grid that resolves the pinned-pinned frequency f_pp (where the least-decaying wave hardly decays: a
    # 5 Hz grid missed what follows). Issue 20's bound 2e-2 holds but within a band of 1.7 Hz at f_pp, where
    # the fit (an L2 fit of the compliance, which a 1 Hz feature hardly weighs) reflects up to 0.96:
    # measured 3.6e-3 elsewhere (10 Hz - 5 kHz), 0.958 at 1192.723 Hz, |R| > 2e-2 over 1191.74-1193.40 Hz
    f_pp = pinned_pinned_frequency("timoshenko")
    f = np.unique(np.concatenate([np.arange(10.0, 5000.0, 5.0), np.linspace(f_pp - 5.0, f_pp + 5.0, 2001)]))
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=fit, elements_per_bay=None)["R"]
    assert R[np.abs(f - f_pp) > 2.0].max() <= 2e-2
    over = f[R > 2e-2]
    assert over.max() - over.min() <= 2.0 and abs(f_pp - 1192.7) < 0.5  # (the limitation: docs/end.md)


def test_fit_periodic_end_refuses_what_it_cannot_fit():
    from infinite_beam.track.periodic import fit_periodic_end

    with pytest.raises(ParameterError, match=r"rational order M \[-\] must be an integer in \[1, 120\]"):
        fit_periodic_end(RAIL, SUP, h=5e-5, order=121)
    with pytest.raises(ParameterError, match="cut offset"):
        fit_periodic_end(RAIL, SUP, h=5e-5, offset=0.0)


H_P, T_P = 2e-5, 0.02  # the periodic end's time-domain runs: step [s], end time [s]


@pytest.fixture(scope="module")
def yardsticks():
    """The periodic end's exact responses (reference.end_yardstick with supports=) to a 1 ms raised-cosine
    force (1 N s) and moment (1 N m s) pulse, right side, 0-20 ms; the left side's follow from
    S_left = P S_right P, P = diag(1, -1) (track.periodic): w and -phi under F, -w and phi under M."""
    from infinite_beam import raised_cosine_pulse
    from infinite_beam.reference.end_yardstick import end_response

    load = raised_cosine_pulse(1.0, 1e-3, H_P)
    return load, {which: end_response(RAIL, force=load if which == "F" else None,
                                      moment=load if which == "M" else None, supports=SUP, t_end=T_P, dt=H_P)
                  for which in "FM"}


def _exact(yardsticks, which, side):
    ref = yardsticks[1][which]
    sign = np.array([1.0, -1.0] if which == "F" else [-1.0, 1.0]) if side == "left" else np.ones(2)
    return sign[0] * ref.w, sign[1] * ref.phi


def _errors(w, phi, exact):
    from infinite_beam import relative_l2_error

    return relative_l2_error(np.concatenate([[0.0], w]), exact[0]), relative_l2_error(np.concatenate([[0.0], phi]), exact[1])


def test_the_periodic_yardstick_is_converged(yardsticks):
    # the inverse transform of the exact S_per: another damping window (sigma 1.3 times larger) gives
    # the same response (measured 6.7e-10, the rounding the larger window amplifies), so what it
    # measures below is the fitted end
    from infinite_beam import relative_l2_error
    from infinite_beam.reference.end_yardstick import end_response

    load, ref = yardsticks
    b = end_response(RAIL, moment=load, supports=SUP, t_end=T_P, dt=H_P, sigma_T=40.0)
    assert max(relative_l2_error(ref["M"].w, b.w), relative_l2_error(ref["M"].phi, b.phi)) <= 5e-9
    assert np.max(np.abs(ref["M"].w)) > 0 and np.max(np.abs(ref["F"].phi)) > 0


@pytest.mark.parametrize("which", ["F", "M"])
def test_the_periodic_end_against_its_exact_yardstick(periodic_fit, yardsticks, which):
    # the fitted periodic end (M = 80, h = 2e-5), both sides (the left one mirrored), under the 1 ms
    # raised-cosine pulses held over each step at their midpoint values, 0-20 ms, against the inverse
    # transform of the exact S_per. Measured (w, phi): force 1.1e-4, 2.1e-4; moment 2.1e-4, 7.1e-4
    from infinite_beam.ports.end import EndBoundary

    bound = {"F": (2e-4, 3e-4), "M": (3e-4, 1e-3)}[which]
    load = yardsticks[0]
    u = load(H_P * np.arange(int(round(T_P / H_P))) + 0.5 * H_P)
    for fit, side in ((periodic_fit, "right"), (periodic_fit.mirrored(), "left")):
        w, phi = EndBoundary(fit, h=H_P).run(u if which == "F" else 0 * u, u if which == "M" else 0 * u)
        err = _errors(w, phi, _exact(yardsticks, which, side))
        assert err[0] <= bound[0] and err[1] <= bound[1], (side, err)


def test_the_periodic_end_fmus(periodic_fit, yardsticks, tmp_path):
    # the end FMUs with support = 2 (the track beyond the end on sleepers): the native ones equal the
    # library's end port (both causalities, the left side; the same operations, only the summation
    # order of the M = 80 kernel's products differs: measured <= 1.1e-12), the native admittance end,
    # driven through fmpy by the 1 ms moment pulse, meets the exact yardstick as the library does (the
    # pythonfmu end FMU steps the EndPortModel these are compared with, its parameters as start values)
    from fmu_helpers import drive_with_library
    from infinite_beam.fmu.end_port import EndPortModel
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.fmu.validation import open_slave

    params = {"support": 2, "h": H_P, "order": 80, "side": 2}
    amp = {"F": 1e4, "M": 1e3, "w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}
    paths = {}
    for caus in ("admittance", "impedance"):
        paths[caus] = build_native_fmu(caus, tmp_path / f"{caus}.fmu", kind="end", params=params,
                                       platforms=("linux64",))  # (the win64 binaries: test_native_win64.py)
        port = EndPortModel(caus)
        for k, v in params.items():
            port.set_parameter(k, v)
        outs, A, B = drive_with_library(paths[caus], port, amp.get, n=300)
        assert np.max(np.abs(A - B) / np.max(np.abs(B), axis=0)) <= 1e-11
    load = yardsticks[0]

    def run(path, n):
        s, vr = open_slave(path, start_values=params)
        out = []
        for i in range(n):
            s.setReal([vr["M"]], [float(load(H_P * i + 0.5 * H_P))])
            s.doStep(i * H_P, H_P)
            out.append(s.getReal([vr["w"], vr["phi"]]))
        s.terminate()
        s.freeInstance()
        return np.array(out)

    nat = run(paths["admittance"], int(round(T_P / H_P)))
    err = _errors(nat[:, 0], nat[:, 1], _exact(yardsticks, "M", "left"))
    assert err[0] <= 3e-4 and err[1] <= 1e-3, err


def test_end_fmu_parameters_of_the_periodic_end():
    from infinite_beam.fmu.parameters import END_PARAMETERS, end_supports, validated

    base = {n: q.default for n, q in END_PARAMETERS.items()}
    p = validated({**base, "support": 2, "cut_offset": 0.1}, END_PARAMETERS)
    assert end_supports(p) == (SUP, 0.1)
    assert end_supports(validated({**base, "support": 2}, END_PARAMETERS))[1] is None  # 0 = mid-span
    with pytest.raises(ParameterError, match=r"cut_offset .*\[m\] must lie strictly between 0 and the spacing"):
        end_supports(validated({**base, "support": 2, "cut_offset": 0.6}, END_PARAMETERS))
    with pytest.raises(ParameterError, match=r"parameter k_p .*\[N/m\]"):
        validated({**base, "support": 2, "k_p": 0.0}, END_PARAMETERS)


def test_cli_builds_the_periodic_end_fmu(periodic_fit, tmp_path, capsys):
    from fmpy import read_model_description

    from infinite_beam.cli import main

    out = tmp_path / "per.fmu"
    assert main(["build-fmu", "--end", "--native", "--support", "discrete", "--h", "2e-5", "--order", "80",
                 "--side", "left", "--out", str(out)]) == 0
    v = {x.name: x for x in read_model_description(str(out)).modelVariables}
    assert v["support"].start == "2" and float(v["spacing"].start) == SUP.spacing and v["k_p"].unit == "N/m"
    capsys.readouterr()


def test_cli_end_response_of_the_periodic_end(periodic_fit, tmp_path, capsys):
    # end-response --support discrete: the stepped periodic end (its cached M = 80 fit) against --exact
    # (its yardstick), a 1 ms rectangular force pulse, 0-20 ms: measured 4.8e-5 (w), 2.1e-4 (phi)
    from infinite_beam import relative_l2_error
    from infinite_beam.cli import main

    base = ["end-response", "--support", "discrete", "--force-impulse", "1", "--duration", "1e-3", "--dt", "2e-5",
            "--t-end", "2e-2"]
    assert main(base + ["--order", "80", "--out", str(tmp_path / "s.csv")]) == 0
    assert main(base + ["--exact", "--out", str(tmp_path / "e.csv")]) == 0
    s, e = (np.loadtxt(tmp_path / f, delimiter=",", skiprows=1) for f in ("s.csv", "e.csv"))
    assert relative_l2_error(s[:, 1], e[:, 1]) <= 1e-4 and relative_l2_error(s[:, 2], e[:, 2]) <= 4e-4
    capsys.readouterr()
    for extra, match in ((["--k", "1e7"], "fitted without end springs"), (["--b", "1e7"], "no bed of its own"),
                         (["--cut-offset", "0.6"], r"cut offset \[m\] must lie strictly between 0 and the spacing")):
        assert main(base + extra + ["--out", str(tmp_path / "x.csv")]) == 2
        assert re.search(match, capsys.readouterr().err), extra


def test_the_euler_bernoulli_periodic_end_holds_at_any_frequency():
    # The Euler-Bernoulli rail's evanescent wave grows as e^{|mu| a} over a bay, so the Bloch waves'
    # transfer matrix loses every digit above about 1e6 rad/s (measured: S off by 5e7 relative at 3e6).
    # Its end is taken by doubling (periodic.doubled_end_stiffness) with the pieces in a bounded basis:
    # equal to the Bloch construction where that holds, and finite, symmetric and passive at any
    # frequency, tending to the free rail's end (the supports fade: 1.3e-4 of S at 1e9 rad/s, measured)
    from infinite_beam.track.periodic import bay_stiffness, bloch_waves

    w = np.geomspace(2 * np.pi * 10.0, 1e5, 40)
    _, V = bloch_waves(bay_stiffness(RAIL, SUP, 1j * w, model="euler-bernoulli"))
    bloch = V[..., 2:, :2] @ np.linalg.inv(V[..., :2, :2])
    S = periodic_end_stiffness(RAIL, SUP, w, model="euler-bernoulli")
    assert np.max(np.abs(S - bloch) / np.abs(bloch).max(axis=(1, 2))[:, None, None]) <= 1e-10
    high = np.geomspace(1e5, 1e9, 30)
    S = periodic_end_stiffness(RAIL, SUP, high, model="euler-bernoulli")
    free = end_stiffness_laplace(RAIL, 1j * high, model="euler-bernoulli")
    assert np.all(np.isfinite(S)) and np.allclose(S, np.swapaxes(S, 1, 2), rtol=1e-12, atol=0)
    scale = np.linalg.norm(S, axis=(1, 2), ord=2)
    assert np.all(np.linalg.eigvalsh(S.imag)[:, 0] >= -1e-12 * scale)
    rel = np.abs(S - free).max(axis=(1, 2)) / np.abs(free).max(axis=(1, 2))
    assert rel[-1] <= 1e-3 and rel[-1] < rel[0]


def test_the_euler_bernoulli_periodic_end_against_its_exact_yardstick():
    # the Euler-Bernoulli rail on the default sleepers, its periodic end fitted (tempered fractional
    # asymptote, a = omega~1 of the equivalent bed; M = 30, impulse error 1.8e-3 against the periodic
    # fits' tolerance 2e-3) and stepped under a 1 ms force pulse, h = 2e-5 s, 0-20 ms: measured 1.35e-3 (w),
    # 1.72e-3 (phi) from the exact end (the uniform Euler-Bernoulli end on the equivalent bed steps within
    # 7.9e-4 / 9.7e-4 at this step: the fractional quadrature's share)
    from infinite_beam import relative_l2_error
    from infinite_beam.ports import held_samples
    from infinite_beam.ports.end import EndBoundary
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.reference.end_yardstick import end_response
    from infinite_beam.reference.loads import rectangular_pulse
    from infinite_beam.track.section import periodic_end_fit_kwargs

    h, t_end = 2e-5, 2e-2
    fit = cached_fit(RAIL, kind="periodic-end", **periodic_end_fit_kwargs(SUP, h, model="euler-bernoulli"))
    assert fit.model == "euler-bernoulli" and fit.check()["passive"] and fit.report["impulse_error"] <= 2e-3
    load = rectangular_pulse(1.0, 1e-3)
    ex = end_response(RAIL, force=load, supports=SUP, model="euler-bernoulli", t_end=t_end, dt=h)
    n = int(round(t_end / h))
    w, phi = EndBoundary(fit, h=h).run(held_samples(load, h, n), np.zeros(n))
    assert relative_l2_error(np.concatenate([[0.0], w]), ex.w) <= 2e-3
    assert relative_l2_error(np.concatenate([[0.0], phi]), ex.phi) <= 2e-3
    # its reflection of the rail's exact waves, resolved at the pinned-pinned frequency (1422.7 Hz for this
    # rail): measured max 0.835 at 1422.75 Hz, |R| > 2e-2 over 1418.6-1427.7 Hz, 0.11 at 2 Hz from it; beyond
    # 10 Hz from it within issue 20's 2e-2 (the equivalent bed's ends reflect up to 0.68, over a wide band)
    from infinite_beam.track.reflection import periodic_reflection

    f_pp = pinned_pinned_frequency("euler-bernoulli")
    f = np.unique(np.concatenate([np.arange(10.0, 5000.0, 5.0), np.linspace(f_pp - 12.0, f_pp + 12.0, 2401)]))
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=fit, elements_per_bay=None, model="euler-bernoulli")["R"]
    assert R[np.abs(f - f_pp) > 10.0].max() <= 2e-2 and abs(f_pp - 1422.7) < 0.5


@pytest.mark.parametrize("caus", ["admittance", "impedance"])
def test_the_native_euler_bernoulli_periodic_end_equals_the_library(caus, tmp_path):
    # the end FMU's support = 2 with model = 2: the Euler-Bernoulli periodic end as C (fractional
    # histories with the shift a, the rational part): measured 0 in every output over 1200 steps
    import shutil

    if shutil.which("cc") is None:
        pytest.skip("no C compiler: the native FMU is compiled at build time")
    pytest.importorskip("fmpy")
    from fmu_helpers import drive_with_library
    from infinite_beam.fmu.end_port import EndPortModel
    from infinite_beam.fmu.native import build_native_fmu

    params = {"model": 2, "support": 2, "h": 2e-5, "b": 0.0, "c": 0.0}
    path = build_native_fmu(caus, tmp_path / f"{caus}.fmu", kind="end", params=params, platforms=("linux64",))
    port = EndPortModel(caus)
    for k, v in params.items():
        port.set_parameter(k, v)
    amp = {"F": 1e4, "M": 1e3, "w": 1e-6, "v": 1e-3, "phi": 1e-6, "phi_dot": 1e-3}
    outs, A, B = drive_with_library(path, port, amp.get, n=1200, t0=0.3)
    assert np.all(np.max(np.abs(B), axis=0) > 0)
    assert np.max(np.abs(A - B) / np.max(np.abs(B), axis=0)) <= 1e-12
