"""Impact forces at a dipped rail joint (docs/vehicle-track.md, "Dipped joint"):
the P1 and P2 forces of a simulated contact force, and Jenkins' P2 formula
for comparison.

P1 is the high-frequency peak right after the joint (the unsprung mass and
the rail's contact-near mass on the Hertz spring, a fraction of a
millisecond), P2 the lower-frequency one a few milliseconds later (the
unsprung mass and the track's mass on the track's stiffness). Here P1 is
the maximum of the contact force in the first ``p1_window`` (default 1 ms)
after the wheel reaches the joint, P2 the maximum of the force low-pass
filtered at ``cutoff`` (default 100 Hz; 4th-order Butterworth, zero phase)
within ``p2_window`` (default 15 ms).

Jenkins' formula (Jenkins et al., Railway Engineering Journal 3 (1974) 2-16,
in the form it is commonly quoted) for a joint of total dip angle 2 alpha:

    P2 = P0 + 2 alpha V sqrt(M_u / (M_u + M_t)) [1 - C_t pi / (4 sqrt(K_t (M_u + M_t)))] sqrt(K_t M_u)

with P0 the static wheel load, V the speed, M_u the unsprung mass per wheel
and M_t, K_t, C_t the track's equivalent mass, stiffness and damping under
the wheel; here those three are fitted to this track's exact point receptance
(a single-DOF K_t + i omega C_t - omega^2 M_t, least squares up to
``f_max``, default 80 Hz: the P2 band, K_t its static value). The formula is a
plausibility check, not a bound: it linearises the contact and lumps the track.
"""
from __future__ import annotations

import numpy as np

from ..checks import check_real
from ..track.periodic import periodic_end_stiffness
from ..stiffness import dynamic_stiffness

__all__ = ["track_receptance", "equivalent_track", "jenkins_p2", "low_passed", "impact_forces", "P2_CUTOFF"]

#: the low-pass cutoff of the P2 force [Hz] (module docstring)
P2_CUTOFF = 100.0


def track_receptance(rail, omega, supports=None, model: str = "timoshenko") -> np.ndarray:
    """The point receptance w/F [m/N] of the infinite track at omega [rad/s]:
    the rail on its continuous bed, or (``supports``) the discretely supported
    rail (a b = c = 0 rail) at mid-span, from its two ends' Bloch-wave stiffness."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if supports is None:
        return 1.0 / dynamic_stiffness(rail, omega, model=model)
    Z = periodic_end_stiffness(rail, supports, np.maximum(omega, 1e-3))
    T = np.diag([1.0, -1.0])  # the left half: the mirror image
    return np.array([np.linalg.inv(z + T @ z @ T)[0, 0] for z in Z])


def equivalent_track(rail, supports=None, *, f_max: float = 80.0, model: str = "timoshenko") -> dict:
    """{"K_t" [N/m], "C_t" [N s/m], "M_t" [kg]}: the single-DOF track under the
    wheel fitted to the exact receptance (module docstring)."""
    f_max = check_real("f_max", f_max, "Hz", low=0.0, low_open=True)
    omega = 2.0 * np.pi * np.linspace(f_max / 60.0, f_max, 60)
    Kd = 1.0 / track_receptance(rail, np.concatenate([[1e-3], omega]), supports, model)
    K_t = float(Kd[0].real)
    M_t = float(np.linalg.lstsq(-(omega**2)[:, None], Kd[1:].real - K_t, rcond=None)[0][0])
    C_t = float(np.linalg.lstsq(omega[:, None], Kd[1:].imag, rcond=None)[0][0])
    return {"K_t": K_t, "C_t": C_t, "M_t": M_t}


def jenkins_p2(P0: float, angle: float, speed: float, M_u: float, K_t: float, C_t: float, M_t: float) -> float:
    """Jenkins' P2 [N] (module docstring): P0 [N], total dip angle 2 alpha [rad],
    speed [m/s], unsprung mass per wheel M_u [kg], track K_t [N/m], C_t [N s/m], M_t [kg]."""
    M = M_u + M_t
    return P0 + angle * speed * np.sqrt(M_u / M) * (1.0 - C_t * np.pi / (4.0 * np.sqrt(K_t * M))) \
        * np.sqrt(K_t * M_u)


def low_passed(t, F, cutoff: float = P2_CUTOFF) -> np.ndarray:
    """F(t) low-pass filtered at ``cutoff`` [Hz] (4th-order Butterworth, zero phase): the signal P2 is
    the maximum of."""
    t, F = np.asarray(t, dtype=float), np.asarray(F, dtype=float)
    import scipy.signal  # (1 s to import: only where P2 is asked for)

    sos = scipy.signal.butter(4, cutoff, fs=1.0 / (t[1] - t[0]), output="sos")
    return scipy.signal.sosfiltfilt(sos, F)


def impact_forces(t, F, t_joint: float, *, p1_window: float = 1e-3, p2_window: float = 15e-3,
                  cutoff: float = P2_CUTOFF) -> dict:
    """{"P1", "P2"} [N] of the contact force F(t) for the wheel reaching the joint at t_joint [s]
    (module docstring), and their times after the joint "t_P1", "t_P2" [s]."""
    t, F = np.asarray(t, dtype=float), np.asarray(F, dtype=float)
    low = low_passed(t, F, cutoff)
    one = (t >= t_joint) & (t <= t_joint + p1_window)
    two = (t >= t_joint) & (t <= t_joint + p2_window)
    if not one.any() or not two.any():
        raise ValueError(f"the run does not reach t_joint + {p2_window:g} s (t_joint = {t_joint:g} s)")
    i1, i2 = np.argmax(np.where(one, F, -np.inf)), np.argmax(np.where(two, low, -np.inf))
    return {"P1": float(F[i1]), "t_P1": float(t[i1] - t_joint), "P2": float(low[i2]), "t_P2": float(t[i2] - t_joint)}
