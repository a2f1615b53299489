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

pytestmark = pytest.mark.xdist_group("periodic_fit")  # one fit of the periodic end (M = 120), shared

RAIL = uic60(b=0.0)
SUP = DiscreteSupports()
OMEGA = 2 * np.pi * np.geomspace(10.0, 5000.0, 60)  # 10 Hz - 5 kHz, the pinned-pinned frequency inside


def _bay_transfer(beam, sup, s, model, offset):
    """The state transfer matrix across a bay by the transfer construction (module docstring)."""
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
    return piece(sup.spacing - offset) @ J @ piece(offset)


def _transfer_construction(beam, sup, s, model, offset):
    """S(s) from state transfer matrices (module docstring): the independent construction."""
    lam, V = np.linalg.eig(_bay_transfer(beam, sup, s, model, offset))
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


def _transfer_multipliers(beam, sup, s, model):
    """The Bloch multipliers of a bay by the transfer construction (``_bay_transfer``)."""
    return np.linalg.eigvals(_bay_transfer(beam, sup, s, model, 0.5 * sup.spacing))


def pinned_pinned_frequencies(model: str) -> np.ndarray:
    """The default track's pinned-pinned frequencies below 5 kHz [Hz] (the library's closed form)."""
    from infinite_beam.track.periodic import pinned_pinned_frequencies as pp

    return pp(RAIL, SUP, 2 * np.pi * 5000.0, model=model) / (2 * np.pi)


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_the_pinned_pinned_frequencies_are_undamped_band_edges(model):
    # at the closed-form pinned-pinned frequencies the transfer construction's Bloch multipliers include
    # (-1)^n twice (a band edge; a double root, so the pair is found to ~ sqrt(rounding)), though the
    # supports are damped: the mode has its nodes at the supports. 1 Hz away no multiplier has |lambda| = 1.
    # Expected: 1192.7 and 3553.6 Hz (Timoshenko), (pi / a)^2 sqrt(EI / rhoA) / 2 pi = 1422.75 Hz (E-B)
    f = pinned_pinned_frequencies(model)
    if model == "timoshenko":
        assert f.size == 2 and abs(f[0] - 1192.72) < 0.01 and abs(f[1] - 3553.62) < 0.01
    else:
        k = np.pi / SUP.spacing
        assert f.size == 1 and f[0] == pytest.approx(k * k * np.sqrt(RAIL.EI / RAIL.rhoA) / (2 * np.pi), rel=1e-14)
    for n, fn in enumerate(f, start=1):
        lam = _transfer_multipliers(RAIL, SUP, 2j * np.pi * fn, model)
        d = np.sort(np.abs(lam - (-1) ** n))
        assert d[1] <= 1e-6, (fn, lam)
        lam_off = _transfer_multipliers(RAIL, SUP, 2j * np.pi * (fn + 1.0), model)
        assert np.min(np.abs(np.abs(lam_off) - 1.0)) > 1e-4


def reflection_grid(f_edges) -> np.ndarray:
    """10 Hz - 5 kHz every 0.5 Hz, 4001 points within 5 Hz of each band edge and 300 on each side at
    relative distances 1e-9 .. 1e-2 (so that the test sees the band edge's neighbourhood) [Hz]."""
    f = [np.arange(10.0, 5000.0, 0.5)]
    for fe in f_edges:
        d = np.logspace(-9, -2, 300)
        f += [fe + np.linspace(-5.0, 5.0, 4001), fe * (1 + d), fe * (1 - d)]
    return np.unique(np.concatenate(f))


@pytest.fixture(scope="module")
def periodic_fit():
    # the end of the sleepered track for h = 2e-5 at its default order (M = 120); from the fit cache when
    # it was made before
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.track.section import periodic_end_fit_args

    # the arguments a TrackSection asks with (test_supports.py's section finds the same fit)
    return cached_fit(RAIL, kind="periodic-end", **periodic_end_fit_args(SUP, 2e-5)["right"])


def test_the_fitted_periodic_end_is_passive_and_absorbs(periodic_fit):
    from infinite_beam.track.reflection import periodic_reflection

    fit = periodic_fit
    assert fit.order == 120 and fit.supports == SUP and fit.h == 2e-5
    chk = fit.check()
    assert chk["passive"] and chk["stability_margin"] > 0
    S0 = periodic_end_stiffness_laplace(RAIL, SUP, np.array([0j]))[0]
    assert np.max(np.abs(fit.stiffness_laplace(np.array([0j]))[0] - S0)) <= 1e-9 * np.max(np.abs(S0))  # static
    # the reflection of the rail's exact Bloch waves at the fitted end (the equivalent bed's: up to 0.99), on a
    # grid that closes in on the pinned-pinned band edges f_e (1192.7 and 3553.6 Hz: square-root branch points
    # on the axis, where the incident and the reflected wave become one). Issue 20's bound 2e-2 at every
    # frequency but within 1e-6 of f_e (1.2 and 3.6 mHz); measured: <= 6.3e-4 beyond 2 Hz of them, 1.41e-2 /
    # 8.1e-3 beyond 1e-6 of them, above 2e-2 within -0.24..+0.65 mHz and -0.48..+0.13 mHz of them
    # (M = 80 before the band-edge weights and poles: 0.96, above 2e-2 over 1191.7-1193.4 Hz)
    f_e = pinned_pinned_frequencies("timoshenko")
    f = reflection_grid(f_e)
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=fit, elements_per_bay=None)["R"]
    rel = np.min(np.abs(f[:, None] / f_e[None, :] - 1.0), axis=1)
    assert R[rel >= 1e-6].max() <= 2e-2
    assert R[np.min(np.abs(f[:, None] - f_e[None, :]), axis=1) > 2.0].max() <= 1e-3
    assert np.all(rel[R > 2e-2] <= 1e-6)  # (the band edge itself: test_how_a_band_edge_amplifies_an_end_error)


def test_how_a_band_edge_amplifies_an_end_error():
    # why the bound above leaves 1e-6 around f_e. At the edge the incident and the reflected wave become the
    # pinned-pinned mode (w = 1, phi = 0, no shear at mid-span), apart by ~ sqrt(|f / f_e - 1|): an error in
    # the moment an end puts on that mode is divided by that. The exact end times (1 + 1e-2) reflects as
    # 1e-2 / sqrt(distance) until it saturates (measured 0.966 at 1e-14, 0.199 at 1e-10, 2.39e-2 at 1e-8);
    # an error of S11 alone (which vanishes at the edge: no shear) reflects eps / 2 at any distance.
    from infinite_beam.track.reflection import periodic_reflection

    class Perturbed:
        def __init__(self, scale):
            self.scale = scale

        def stiffness_laplace(self, s):
            return self.scale * periodic_end_stiffness_laplace(RAIL, SUP, s)

    eps = 1e-2
    f_e = pinned_pinned_frequencies("timoshenko")[0]
    f = f_e * (1 + np.array([1e-14, 1e-10, 1e-8, 1e-4]))
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=Perturbed(1 + eps), elements_per_bay=None)["R"]
    assert R[0] > 0.9 and 5.0 < R[1] / R[2] < 15.0 and R[3] < 1e-3
    R11 = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=Perturbed(np.array([[1 + eps, 1], [1, 1]])),
                              elements_per_bay=None)["R"]
    assert np.allclose(R11[:3], eps / 2, rtol=1e-2)

    # and no end that is analytic at the edge does better there, not even one exact at the edge itself: the
    # exact S has a square root there, S_out,in = S_e +- B sqrt(.), so (Z - S_out) / (Z - S_in) -> -1 for
    # Z = S_e + O(.). The constant S(i w_e) reflects 0.99-1.0 from 1e-10 to 1e-6 of it (measured)
    S_e = periodic_end_stiffness_laplace(RAIL, SUP, np.array([2j * np.pi * f_e]))[0]

    class Constant:
        def stiffness_laplace(self, s):
            return np.broadcast_to(S_e, np.shape(s) + (2, 2))

    f = f_e * (1 + np.array([1e-10, 1e-8, 1e-6, -1e-10, -1e-6]))
    assert periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=Constant(), elements_per_bay=None)["R"].min() > 0.98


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
    # the fitted periodic end (M = 120, h = 2e-5), both sides (the left one mirrored), under the 1 ms
    # raised-cosine pulses held over each step at their midpoint values, 0-20 ms, against the inverse
    # transform of the exact S_per. Measured (w, phi): force 1.05e-4, 2.0e-4; moment 2.0e-4, 7.1e-4 (M = 80: alike)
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
    # order of the M = 120 kernel's products differs: measured 1.5e-15 / 7.9e-15), the native admittance end,
    # driven through fmpy by the 1 ms moment pulse, meets the exact yardstick as the library does (the
    # pythonfmu end FMU steps the EndPortModel these are compared with, its parameters as start values)
    from fmu_helpers import drive_with_library
    from infinite_beam.fmu.end_port import EndPortModel
    from infinite_beam.fmu.native import build_native_fmu
    from infinite_beam.fmu.validation import open_slave

    params = {"support": 2, "h": H_P, "order": 0, "side": 2}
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
    # end-response --support discrete: the stepped periodic end (its cached M = 120 fit) against --exact
    # (its yardstick), a 1 ms rectangular force pulse, 0-20 ms: measured 4.3e-5 (w), 2.1e-4 (phi) (M = 80: 4.8e-5)
    from infinite_beam import relative_l2_error
    from infinite_beam.cli import main

    base = ["end-response", "--support", "discrete", "--force-impulse", "1", "--duration", "1e-3", "--dt", "2e-5",
            "--t-end", "2e-2"]
    assert main(base + ["--out", str(tmp_path / "s.csv")]) == 0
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
    # asymptote, a = omega~1 of the equivalent bed; its default M = 80, impulse error 4.1e-5) and stepped
    # (its rational part with q quadratic over the step) under a 1 ms force pulse, h = 2e-5 s, 0-20 ms:
    # measured 7.6e-4 (w), 8.1e-4 (phi) from the exact end (with q linear over the step 2.2e-3 / 2.7e-3;
    # the order search's M = 34 with the linear step 1.37e-3 / 1.76e-3)
    from infinite_beam import relative_l2_error
    from infinite_beam.ports import held_samples
    from infinite_beam.ports.end import EndBoundary
    from infinite_beam.rational.cache import cached_fit
    from infinite_beam.reference.end_yardstick import end_response
    from infinite_beam.reference.loads import rectangular_pulse
    from infinite_beam.track.section import periodic_end_fit_kwargs

    h, t_end = 2e-5, 2e-2
    fit = cached_fit(RAIL, kind="periodic-end", **periodic_end_fit_kwargs(SUP, h, model="euler-bernoulli"))
    assert fit.model == "euler-bernoulli" and fit.order == 80 and fit.check()["passive"]
    assert fit.report["impulse_error"] <= 1e-4
    load = rectangular_pulse(1.0, 1e-3)
    ex = end_response(RAIL, force=load, supports=SUP, model="euler-bernoulli", t_end=t_end, dt=h)
    n = int(round(t_end / h))
    w, phi = EndBoundary(fit, h=h).run(held_samples(load, h, n), np.zeros(n))
    assert relative_l2_error(np.concatenate([[0.0], w]), ex.w) <= 1e-3
    assert relative_l2_error(np.concatenate([[0.0], phi]), ex.phi) <= 1e-3
    # its reflection of the rail's exact waves on a grid that closes in on the pinned-pinned band edge (1422.75
    # Hz for this rail; the next, 5691 Hz, lies above 5 kHz), the Timoshenko end's measure: issue 20's 2e-2 at
    # every frequency but within 1e-6 of the edge (1.4 mHz); measured 1.0e-2 beyond 1e-6 of it, 2.5e-4 beyond
    # 2 Hz, above 2e-2 within -0.39..+0.30 mHz (the order search's M = 34: above 2e-2 over about -3..+6 Hz)
    from infinite_beam.track.reflection import periodic_reflection

    f_e = pinned_pinned_frequencies("euler-bernoulli")
    f = reflection_grid(f_e)
    R = periodic_reflection(RAIL, SUP, 2 * np.pi * f, fit=fit, elements_per_bay=None, model="euler-bernoulli")["R"]
    rel = np.min(np.abs(f[:, None] / f_e[None, :] - 1.0), axis=1)
    assert R[rel >= 1e-6].max() <= 2e-2
    assert R[np.abs(f - f_e[0]) > 2.0].max() <= 1e-3
    assert np.all(rel[R > 2e-2] <= 1e-6)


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
