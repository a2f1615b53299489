"""The exact yardstick of the semi-infinite beam end (reference/end_yardstick.py).
References: the point yardstick of the infinite beam (an independent code
path): the infinite beam is two halves, so the end with its rotation held,
half the force and half the support spring moves as the loaded point
(symmetric load); with its displacement held, half the moment and half the
rotational spring it turns as the point under the moment (antisymmetric)."""
import pytest

from infinite_beam import exact_response, rectangular_pulse, relative_l2_error, uic60
from infinite_beam.reference.end_yardstick import end_response

T_END, DT = 4.5e-3, 1e-7


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("b,k", [(0.0, 5e8), (4.375e6, 0.0)])
@pytest.mark.parametrize("side", ["right", "left"])
def test_end_with_rotation_held_is_half_the_infinite_beam(model, b, k, side):
    beam = uic60(b=b)
    ref = exact_response(beam, rectangular_pulse(1.0, 1e-6), model=model, spring=k, t_end=T_END, dt=DT)
    e = end_response(beam, force=rectangular_pulse(0.5, 1e-6), model=model, side=side, springs=(k / 2, 1e13),
                     t_end=T_END, dt=DT)
    # measured 4.8e-7 .. 2.2e-6
    assert relative_l2_error(e.w, ref.w) <= 1e-5


@pytest.mark.parametrize("b,k_phi", [(0.0, 1e6), (4.375e6, 0.0)])
def test_timoshenko_end_with_displacement_held_is_half_the_infinite_beam(b, k_phi):
    beam = uic60(b=b)
    ref = exact_response(beam, rectangular_pulse(1.0, 1e-6, unit="N m"), dof="moment", spring=k_phi,
                         t_end=T_END, dt=DT)
    e = end_response(beam, moment=rectangular_pulse(0.5, 1e-6, unit="N m"), springs=(1e15, k_phi / 2),
                     t_end=T_END, dt=DT)
    assert relative_l2_error(e.phi, ref.w) <= 1e-4  # measured 2.0e-5, 2.1e-5


@pytest.mark.parametrize("model", ["timoshenko", "euler-bernoulli"])
@pytest.mark.parametrize("b,springs", [(0.0, (5e8, 1e6)), (4.375e6, (0.0, 0.0))])
def test_end_yardstick_is_reciprocal_and_converged(model, b, springs):
    beam = uic60(b=b)
    F, M = rectangular_pulse(1.0, 1e-6), rectangular_pulse(1.0, 1e-6, unit="N m")
    kw = dict(model=model, springs=springs, t_end=T_END, dt=DT)
    rF = end_response(beam, force=F, **kw)
    rM = end_response(beam, moment=M, **kw)
    # Maxwell-Betti: the rotation under a unit force is the displacement under a unit moment
    assert relative_l2_error(rF.phi, rM.w) <= 1e-7
    # a twice finer internal grid and a twice longer period change it little (measured <= 9e-6)
    for r, load, key in ((rF, dict(force=F), "w"), (rM, dict(moment=M), "phi")):
        fine = end_response(beam, **load, **kw, oversample=2 * r.info["oversample"], period_factor=8.0)
        assert relative_l2_error(getattr(r, key), getattr(fine, key)) <= 3e-5
