"""Discrete supports (supports.py, track.py) and the reflection of their
equivalent-bed ends (reflection.py). References: the series spring of pad and
ballast (by hand), the exact end stiffness of the continuous beam (a periodic
bay of a uniform beam must give it), the pinned-pinned frequency in closed
form (a Timoshenko span pinned at both ends), and a long section whose end
reflections arrive after the window (the truth for a truncated one)."""
import numpy as np
import pytest
import scipy.sparse.linalg

from infinite_beam import raised_cosine_pulse, relative_l2_error, uic60
from infinite_beam.end_stiffness import end_stiffness_laplace
from infinite_beam.exceptions import ParameterError
from infinite_beam.track.moving_load import steady_deflection
from infinite_beam.track.periodic import periodic_end_stiffness
from infinite_beam.track.reflection import _bloch_waves, _cell, periodic_reflection
from infinite_beam.track.supports import DiscreteSupports
from infinite_beam.track.section import TrackSection

pytestmark = pytest.mark.xdist_group("periodic_fit")  # one fit of the periodic end (M = 120), shared

RAIL = uic60(b=0.0)


def test_equivalent_bed_is_the_series_support_over_the_spacing():
    s = DiscreteSupports(spacing=0.6, k_p=1.2e8, c_p=2.5e4, m_s=150.0, k_b=5e7, c_b=5e4)
    b, c = s.equivalent_bed()
    k_s = 1.0 / (1.0 / 1.2e8 + 1.0 / 5e7)  # two springs in series, by hand
    assert b == pytest.approx(k_s / 0.6, rel=1e-14)
    # the support's dynamic stiffness to first order: d/d(i omega) of the series Kelvin pair at 0
    Z = lambda w: 1.0 / (1.0 / (1.2e8 + 1j * w * 2.5e4) + 1.0 / (5e7 + 1j * w * 5e4))  # noqa: E731
    assert c == pytest.approx(((Z(1e-3) - Z(0.0)) / 1e-3).imag / 0.6, rel=1e-6)


def test_section_has_one_dof_per_sleeper_and_refuses_a_bed_of_its_own():
    sec = TrackSection(RAIL, length=3.0, element_size=0.05, h=1e-4, ends="free", supports=DiscreteSupports())
    assert len(sec.sleepers) == 5 and sec.n_dof == sec.n_rail + 5
    assert np.allclose(sec.x[sec.sleepers], [0.3, 0.9, 1.5, 2.1, 2.7])
    with pytest.raises(ParameterError, match=r"b = c = 0.*N/m\^2"):
        TrackSection(uic60(), length=3.0, element_size=0.05, h=1e-4, supports=DiscreteSupports())
    with pytest.raises(ParameterError, match="pad stiffness k_p.*N/m"):
        DiscreteSupports(k_p=-1.0)


def test_static_deflection_between_the_continuous_bed_values():
    # a load over a sleeper deflects less than one at mid-span; the equivalent bed lies between
    # (measured: 1.067, 1.087 and 1.075 mm under 100 kN)
    sup = DiscreteSupports()
    sec = TrackSection(RAIL, length=30.0, element_size=0.05, h=1e-4, ends="clamped", supports=sup)
    K = sec.K.tocsc()[sec._free][:, sec._free]
    w = {}
    for x in (15.0, 15.3):
        f = np.zeros(sec.n_dof)
        f[2 * sec.node(x)] = 1e5
        u = np.zeros(sec.n_dof)
        u[sec._free] = scipy.sparse.linalg.spsolve(K, f[sec._free])
        w[x] = u[2 * sec.node(x)]
    b, _ = sup.equivalent_bed()
    w_eq = steady_deflection(RAIL.with_(b=b), load=1e5, speed=0.0)  # the Fourier integral at v = 0
    assert w[15.3] < w_eq < w[15.0]


def test_bloch_waves_of_a_uniform_beam_give_its_exact_end_stiffness():
    # a bay of the continuous beam repeated: its end stiffness from the right-decaying waves is the
    # exact one to the FE error (5 cm elements: 1.4e-5 at 50 Hz, 6.9e-4 at 1 kHz, measured; 2.5 cm: /4)
    beam = uic60(b=5e7, c=4e4)
    for n, bound in ((12, 1e-3), (24, 3e-4)):
        cell = _cell(beam, None, n, 0.6)
        s = 2j * np.pi * 1000.0
        lam, V = _bloch_waves(*cell, s)
        assert np.all(np.abs(lam[:2]) < 1) and np.all(np.abs(lam[2:]) > 1)
        Z = V[2:, :2] @ np.linalg.inv(V[:2, :2])
        Ze = end_stiffness_laplace(beam, np.array([s]), side="right")[0]
        assert np.abs(Z - Ze).max() / np.abs(Ze).max() < bound


def test_equivalent_bed_reflects_most_at_the_pinned_pinned_frequency():
    sup = DiscreteSupports()
    f = np.arange(20.0, 3000.0, 5.0)
    r = periodic_reflection(RAIL, sup, 2 * np.pi * f)
    f_pp = sup.pinned_pinned_frequency(RAIL)  # 1192.7 Hz (closed form)
    assert abs(f[np.argmax(r["R"])] - f_pp) < 10.0
    assert r["R"].max() > 0.5  # measured 0.94: nearly total there
    away = (f > 400) & (np.abs(f - f_pp) > 300)
    assert r["R"][away].max() < 0.2  # measured 0.11 (the band where waves propagate, away from f_pp)
    Zp = periodic_end_stiffness(RAIL, sup, np.array([2 * np.pi * 200.0]))[0]
    assert np.allclose(Zp, Zp.T, rtol=1e-8, atol=1e-8 * np.abs(Zp).max())  # reciprocity


def test_truncated_discrete_section_against_a_long_one():
    # 1 ms Hann pulse (10 N s) at mid-span of the section centre, 0-20 ms, h = 2e-5: a 90 m section
    # (its reflections arrive after the window; 150 m gives the same to 1e-12) is the truth.
    # Measured: equivalent-bed absorbing ends 2.1e-2 (6 m), free ends 4.6e-2 (12 m); periodic ends below.
    sup = DiscreteSupports()
    load = raised_cosine_pulse(10.0, 1e-3, 2e-5)

    def run(L, ends):
        sec = TrackSection(RAIL, length=L, element_size=0.05, h=2e-5, ends=ends, supports=sup, end_track="equivalent-bed")
        return sec.point_response(load, x=L / 2, t_end=0.02)[1]

    ref = run(90.0, "free")
    absorbing, free = relative_l2_error(run(6.0, "absorbing"), ref), relative_l2_error(run(12.0, "free"), ref)
    assert absorbing < 3e-2 and free > 2 * absorbing
    # the periodic end (track.periodic, the sleepered rail beyond; its default M = 120): measured 1.05e-3, as with
    # M = 80 (the section's own mesh and step set it; issue 20: <= 2e-3)
    sec = TrackSection(RAIL, length=6.0, element_size=0.05, h=2e-5, supports=sup, end_track="periodic")
    assert sec.length == pytest.approx(6.0, rel=1e-12)  # whole bays: the cuts at mid-span
    periodic = relative_l2_error(sec.point_response(load, x=3.0, t_end=0.02)[1], ref)
    assert periodic <= 2e-3 and periodic < absorbing / 10


def test_a_sleepered_section_continues_the_sleepered_track_by_default():
    # TrackSection(supports=...) takes the periodic end (the default supports' fit ships at h = 5e-5), for
    # either rail model, and the equivalent bed when asked or when its end fit is a uniform-bed one
    from infinite_beam.rational.cache import cached_fit

    sup = DiscreteSupports()
    kw = dict(length=6.0, element_size=0.05, h=5e-5, supports=sup)
    sec = TrackSection(RAIL, **kw)
    assert sec.end_track == "periodic" and sec.end_fit.supports is not None
    assert TrackSection(RAIL, **kw, end_track="equivalent-bed").end_fit.supports is None
    b, c = sup.equivalent_bed()
    uniform = cached_fit(RAIL.with_(b=b, c=c), kind="end", model="timoshenko", side="right", h=5e-5)
    assert TrackSection(RAIL, **kw, end_fit=uniform).end_track == "equivalent-bed"
    eb = TrackSection(RAIL, **kw, model="euler-bernoulli")
    assert eb.end_track == "periodic" and eb.end_fit.supports is not None and eb.end_fit.model == "euler-bernoulli"
