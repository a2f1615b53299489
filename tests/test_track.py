"""A finite track section truncated by absorbing ends (track.py, reflection.py).
References: the exact infinite-beam yardstick (the point response of the
uncut beam), the static Timoshenko cantilever in closed form, and energy
conservation (a lossless end reflects everything)."""
import numpy as np
import pytest

from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error, uic60
from infinite_beam.rational.cache import cached_fit
from infinite_beam.track.reflection import reflection_coefficient
from infinite_beam.track.element import element_matrices
from infinite_beam.track.section import TrackSection

H = 1e-6


# one worker builds this module's fixture (pytest-xdist, --dist loadgroup in pyproject.toml)
pytestmark = pytest.mark.xdist_group("end_fits")

@pytest.fixture(scope="module")
def end_fits():
    beam = uic60()
    return {m: cached_fit(beam, kind="end", model=m, side="right", h=H) for m in ("timoshenko", "euler-bernoulli")}


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
def test_finite_section_with_absorbing_ends_is_the_infinite_beam(end_fits, model):
    # the case: L = 2 m, b = 4.375e6, k = 5e8 N/m at the centre, 1 N s Hann pulse over
    # 0.2 ms, 1 cm elements, 0-10 ms; target 2e-3 including the FE error (measured 1.3e-4, 1.7e-4)
    beam = uic60()
    load = raised_cosine_pulse(1.0, 2e-4, H)
    ref = exact_response(beam, load, model=model, spring=5e8, t_end=1e-2, dt=H)
    sec = TrackSection(beam, length=2.0, element_size=0.01, h=H, model=model, springs={1.0: 5e8},
                       end_fit=end_fits[model])
    _, w = sec.point_response(load, x=1.0, t_end=1e-2)
    assert relative_l2_error(w, ref.w) <= 2e-3
    # and without them the section rings: free ends are 3.4 from the truth (measured)
    free = TrackSection(beam, length=2.0, element_size=0.01, h=H, model=model, springs={1.0: 5e8}, ends="free")
    assert relative_l2_error(free.point_response(load, x=1.0, t_end=1e-2)[1], ref.w) > 0.5


def test_element_is_exact_for_the_static_cantilever():
    # Timoshenko cantilever, tip load P: tip deflection P l^3 / (3 EI) + P l / (kappa G A)
    beam = uic60(b=0.0)
    for l in (0.05, 0.5, 2.0):
        K, _, _ = element_matrices(beam, l)
        tip = np.linalg.solve(K[2:, 2:], [1.0, 0.0])[0]
        assert tip == pytest.approx(l**3 / (3 * beam.EI) + l / beam.kGA, rel=1e-12)


def test_reflection_coefficients(end_fits):
    beam = uic60()
    w = np.geomspace(1.01 * beam.omega1, 3e6, 60)  # the band a 1 us pulse excites, where waves propagate
    assert np.nanmax(reflection_coefficient(beam, w, "exact")) <= 1e-10
    R = reflection_coefficient(beam, w, "absorbing", fit=end_fits["timoshenko"])
    # measured: amplitude 1.7e-3 at 1.01 omega~1 (next to the branch point, where waves carry little
    # energy: the group velocity vanishes), <= 2.6e-4 above 1.1 omega~1; reflected energy |R|^2 <= 3e-6
    assert np.nanmax(R) <= 3e-3 and np.nanmax(R[w > 1.1 * beam.omega1]) <= 1e-3
    assert np.nanmax(R**2) <= 1e-5
    below = w < 0.9 * beam.omega2  # one propagating wave: a lossless end reflects all of it
    for end in ("free", "clamped"):
        assert np.allclose(reflection_coefficient(beam, w[below], end), 1.0, atol=1e-9)
    assert np.nanmax(reflection_coefficient(beam, w[w < 1e4], "dashpot")) > 0.3


def test_random_sections_with_absorbing_ends_stay_stable(end_fits):
    # coupled stability: random lengths, meshes and point springs; after a pulse the section's
    # energy never grows back above its peak, and it falls away (everything leaves through the ends)
    rng = np.random.default_rng(5)
    beam = uic60()
    load = raised_cosine_pulse(1.0, 2e-4, H)
    for _ in range(3):
        L = float(rng.uniform(0.5, 3.0))
        sec = TrackSection(beam, length=L, element_size=float(rng.uniform(0.01, 0.05)), h=H,
                           springs={float(rng.uniform(0, L)): float(rng.uniform(0, 1e9))},
                           end_fit=end_fits["timoshenko"])
        i = 2 * sec.node(L / 2)
        f = np.zeros(sec.n_dof)
        E = []
        for k in range(1, 6001):
            f[i] = load(k * H)
            sec.step(f)
            E.append(sec.energy())
        E = np.array(E)
        peak = int(np.argmax(E))
        assert np.all(E[peak:] <= E[peak] * (1 + 1e-9)) and E[-1] < 0.2 * E[peak]


def test_point_mass_adds_its_inertia():
    # a rigid-body check: the section's total mass is rhoA L plus the point masses
    beam = uic60()
    sec = TrackSection(beam, length=1.0, element_size=0.1, h=1e-5, ends="free", masses={0.5: 100.0})
    ones = np.zeros(sec.n_dof)
    ones[::2] = 1.0  # unit translation: w = 1, phi = 0
    assert ones @ (sec.M @ ones) == pytest.approx(beam.rhoA * 1.0 + 100.0, rel=1e-12)
