"""The wheel's contact on the mesh (track/element.py BeamElement, track/load_kernel.py) and the
exact linear moving-irregularity yardstick (reference/moving_irregularity.py); docs/vehicle-track.md,
"The moving contact on the mesh". References: the exact stiffness of the infinite beam
(``stiffness_laplace``), the steady moving-load deflection (``steady_deflection``, adaptive
quadrature) and scipy's adaptive quadrature of the receptance integral."""
import numpy as np
import pytest
import scipy.integrate
import scipy.sparse.linalg

from infinite_beam import uic60
from infinite_beam.reference.moving_irregularity import _receptance_on, linear_contact_force, moving_receptance
from infinite_beam.stiffness import stiffness_laplace
from infinite_beam.track import element as E
from infinite_beam.track.moving_load import steady_deflection
from infinite_beam.track.section import TrackSection
from infinite_beam.vehicle_track.irregularities import random_roughness
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.vehicles import Wheel

RAIL = uic60(b=4e7, c=1e5)  # the smooth continuously supported rail of issue 22
L_EL, H = 0.05, 5e-5  # the default element size and step of a vehicle-track case


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_exact_bed_element_without_a_bed_is_the_cubic_element(model):
    # b -> 0: the exact static shapes are the (interdependent) cubic ones of element_matrices
    beam = uic60(b=1e-6)
    K, N_coef, loc_coef = E.exact_bed_element(beam, L_EL, model)
    K0 = E.element_stiffness(beam, L_EL, model)
    assert np.max(np.abs(K - K0)) <= 1e-12 * np.max(np.abs(K0))
    xi = np.linspace(0.0, L_EL, 9)
    N0 = E.shape_functions(xi, L_EL, E.shear_parameter(beam, L_EL, model))
    assert np.max(np.abs(E._chebval(xi, L_EL, N_coef) - N0)) <= 1e-13
    loc0 = E.local_deflection(beam, model, xi[1:-1], L_EL)
    assert np.max(np.abs(E._chebval(xi[1:-1], L_EL, loc_coef) - loc0)) <= 1e-12 * np.max(loc0)


def test_the_chebyshev_form_is_the_direct_evaluation():
    el = E.BeamElement(RAIL, L_EL)
    K, G = E._exact_parts(RAIL, L_EL, "timoshenko")
    r = np.random.default_rng(1).uniform(0.0, 1.0, 5)
    direct = np.array([L_EL * (E._transfer(RAIL, L_EL, "timoshenko", ri) @ G)[0] * [1 / L_EL, 1, 1 / L_EL, 1]
                       for ri in r]).T
    assert np.max(np.abs(el.shape_functions(r * L_EL) - direct)) <= 1e-13
    assert el.local_deflection(0.0) == pytest.approx(0.0, abs=1e-24)


def _static(sec):
    K = scipy.sparse.csc_matrix(sec.K)[sec._free][:, sec._free]
    lu = scipy.sparse.linalg.splu(K)

    def compliance(x):
        first, f, local = sec.contact.at(x)
        load = np.zeros(sec.n_dof)
        load[first:first + f.size] = f
        u = np.zeros(sec.n_dof)
        u[sec._free] = lu.solve(load[sec._free])
        return f @ u[first:first + f.size] + local
    return compliance


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("width", [0.0, None])
def test_the_static_contact_compliance_is_exact_anywhere_in_an_element(model, width):
    # on a bed the point contact (width 0) has the exact element: its compliance under a load
    # anywhere is the exact one (with the cubic element it varied by 4.8e-5 across a 5 cm
    # Timoshenko element, measured); the kernel (default width) is exact at the node it was
    # calibrated at and varies by 4.5e-7 (measured) elsewhere
    sec = TrackSection(RAIL, length=30.0, element_size=L_EL, h=H, ends="clamped", model=model, contact_width=width)
    exact = 1.0 / stiffness_laplace(RAIL.with_(c=0.0), 0.0, model=model).real
    c = _static(sec)
    got = np.array([c(15.0 + xi) for xi in np.linspace(0.0, L_EL, 7)])
    assert np.max(np.abs(got / exact - 1.0)) <= (2e-9 if width == 0.0 else 1e-6)


def _smooth_rail_ripple(speed, width):
    t_end = 0.35
    sec = TrackSection(RAIL, length=12.0 + speed * t_end, element_size=L_EL, h=H, contact_width=width)
    res = simulate(sec, Wheel(), speed=speed, x0=6.0, t_end=t_end, ramp=0.2)
    return float(np.std(res.F[0][res.t > 0.25]))


@pytest.mark.parametrize("speed", [10.0, 30.0])
def test_a_wheel_on_a_smooth_rail_does_not_feel_the_mesh(speed):
    # issue 22: 600 kg, 100 kN, b = 4e7, c = 1e5, 5 cm elements, h = 5e-5: the contact-force RMS about
    # its mean <= 1 N (measured 0.18 and 0.27 N; the point contact on the same mesh 7.5 and 31 N with
    # the cubic element, 5.9 and 25 N with the exact one)
    assert _smooth_rail_ripple(speed, None) <= 1.0


def test_the_point_contact_feels_the_mesh():
    # what the kernel removes (so the test above can fail): measured 25 N at 30 m/s
    assert _smooth_rail_ripple(30.0, 0.0) >= 10.0


def _receptance_by_quad(beam, om, v):
    def f(k):
        return 1 / E_D(beam, k, om - v * k) + 1 / E_D(beam, k, om + v * k)
    beta = (beam.b / (4 * beam.EI)) ** 0.25
    pts = beta * np.array([0, 0.3, 1, 3, 10, 30, 100, 1000])
    out = 0j
    for part, unit in ((np.real, 1.0), (np.imag, 1j)):
        s = sum(scipy.integrate.quad(lambda k: part(f(k)), a, b, limit=500, epsabs=0, epsrel=1e-11)[0]
                for a, b in zip(pts[:-1], pts[1:]))
        s += scipy.integrate.quad(lambda k: part(f(k)), pts[-1], np.inf, limit=500, epsabs=0, epsrel=1e-11)[0]
        out += unit * s
    return out / (2 * np.pi)


def E_D(beam, k, Om):  # the Timoshenko dispersion relation, written out again for the check
    e = beam.EI * k * k - beam.rhoI * Om**2
    return beam.kGA * k * k * e / (e + beam.kGA) + beam.b + 1j * beam.c * Om - beam.rhoA * Om**2


def test_the_moving_receptance_is_its_limits_and_the_adaptive_quadrature():
    om = 2 * np.pi * np.array([50.0, 300.0, 1000.0, 2000.0])
    # v = 0: the point receptance of the exact stiffness
    a0 = moving_receptance(RAIL, om, speed=0.0)
    assert np.max(np.abs(a0 * stiffness_laplace(RAIL, 1j * om) - 1.0)) <= 1e-9
    # omega = 0: the steady moving-load deflection
    for model in ("timoshenko", "euler-bernoulli"):
        w = steady_deflection(RAIL, load=1.0, speed=30.0, model=model)
        assert moving_receptance(RAIL, 0.0, speed=30.0, model=model)[0].real == pytest.approx(w, rel=1e-9)
    # 30 m/s: scipy's adaptive quadrature of the same integral (measured 4e-8)
    a = moving_receptance(RAIL, om, speed=30.0)
    ref = np.array([_receptance_by_quad(RAIL, o, 30.0) for o in om])
    assert np.max(np.abs(a / ref - 1.0)) <= 1e-7
    # the spline the FFT model uses (measured 4.3e-8 on 3000 frequencies to 4 kHz)
    many = 2 * np.pi * np.geomspace(0.05, 4000.0, 700)
    direct = moving_receptance(RAIL, many, speed=30.0)
    assert np.max(np.abs(_receptance_on(RAIL, many, 30.0, "timoshenko") / direct - 1.0)) <= 2e-7


OCTAVES = (31.5, 63.0, 125.0, 250.0, 500.0, 1000.0, 2000.0)


def roughness_comparison(speed, h=H, T=0.5):
    """The contact-force change under a small roughness (equal energy per octave, wavelengths from
    speed / 3 kHz to 3 m: 0.77 um RMS at 30 m/s, faded in after the load ramp) from ``simulate`` (the rough run minus the
    smooth run) and from the exact linear model; per octave band: (centre [Hz], RMS simulated [N],
    RMS linear [N], RMS of the difference [N]) over the T [s] after the fade."""
    ramp, t_on, t_fade = 0.2, 0.22, 0.05
    t_end, x0 = t_on + t_fade + T, 6.0
    profile = random_roughness(lambda Om: 1e-13 / Om, seed=3, wavelengths=(speed / 3000.0, 3.0), n=3000)
    xs = x0 + speed * t_on

    def r(x):
        s = np.clip((np.asarray(x) - xs) / (speed * t_fade), 0.0, 1.0)
        return profile(x) * (0.5 - 0.5 * np.cos(np.pi * s))

    wheel = Wheel()
    runs = []
    for irr in (r, None):
        sec = TrackSection(RAIL, length=12.0 + speed * t_end, element_size=L_EL, h=h)
        runs.append(simulate(sec, wheel, speed=speed, x0=x0, t_end=t_end, ramp=ramp, irregularity=irr))
    t = runs[0].t
    sim = runs[0].F[0] - runs[1].F[0]
    lin = linear_contact_force(RAIL, wheel, r(x0 + speed * t), h=h, speed=speed, f_max=4000.0)
    win = t >= t_on + t_fade
    A, B = np.fft.rfft(sim[win]), np.fft.rfft(lin[win])
    f = np.fft.rfftfreq(int(win.sum()), h)
    rows = []
    for fc in OCTAVES:
        band = (f >= fc / 2**0.5) & (f < fc * 2**0.5)
        rows.append((fc,) + tuple(float(np.sqrt(2 * np.sum(np.abs(X[band]) ** 2)) / win.sum())
                                  for X in (A, B, A - B)))
    return rows


@pytest.mark.parametrize("speed", [10.0, 30.0])
def test_small_roughness_is_the_linear_moving_irregularity_model(speed):
    # issue 22: the contact force from a small roughness equals the linear model (exact moving
    # receptances) within 1 % RMS in every octave band to 2 kHz at the default element and step
    # (measured 0.01-0.62 % at 10 and 30 m/s; the waveforms differ by 0.4-2.2 % of the band RMS,
    # most at 2 kHz: Newmark's phase error ~ (omega h)^2 / 12 there, 0.8 % with h = 2.5e-5)
    for fc, sim, lin, diff in roughness_comparison(speed):
        assert abs(sim / lin - 1.0) <= 0.01, fc
        assert diff <= 0.03 * lin, fc
