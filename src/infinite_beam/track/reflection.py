"""Reflection of a travelling wave at the end of a truncated beam (docs/end.md).

A wave runs along the continuous beam toward its end at x = 0, where an end
condition [F, M] = Z(s) [w, phi] acts (F, M: the force and moment the beam
exerts on whatever truncates it). The field is the incident propagating
mode plus the two modes that travel (or decay) away from the end; the end
condition fixes their amplitudes, and |R(omega)| is the amplitude of the
reflected propagating mode per unit incident amplitude (modes normalised to
w = 1; the energy reflected is |R|^2). Z = the exact end stiffness gives
R = 0: the beam beyond is then exactly what was cut away.

Modes are eigen-solutions e^{lambda x} of the first-order system of the
Timoshenko beam, y = [w, phi, w', phi'], at s = i omega (1 - 1e-7 i): the
small damping tells incoming from outgoing where waves propagate.
"""
from __future__ import annotations

import numpy as np

from ..beam import Beam
from ..checks import check_choice, check_finite_array
from ..end_stiffness import end_asymptote, end_stiffness_laplace
from ..exceptions import ParameterError
from .periodic import bay_stiffness, bloch_waves, condense

__all__ = ["END_CONDITIONS", "reflection_coefficient", "periodic_reflection"]

END_CONDITIONS = ("absorbing", "exact", "free", "clamped", "dashpot")


def _system(beam: Beam, s):
    kGA, EI = beam.kGA, beam.EI
    M_Tb, M_R = beam.b + beam.rhoA * s * s, beam.rhoI * s * s
    return np.array([[0, 0, 1, 0], [0, 0, 0, 1], [M_Tb / kGA, 0, 0, 1], [0, (kGA + M_R) / EI, -kGA / EI, 0]],
                    dtype=complex)


def reflection_coefficient(beam: Beam, omega, end: str, *, fit=None) -> np.ndarray:
    """|R(omega)| at the right end (the beam is x <= 0) for the end condition ``end``:
    "absorbing" (the fitted end stiffness ``fit``, an ``EndFit`` of the right
    side), "exact" (the exact end stiffness: R = 0 up to rounding), "free"
    (Z = 0), "clamped" (w = phi = 0) or "dashpot" (Z = s diag(sqrt(kGA rhoA),
    sqrt(EI rhoI))). NaN where no wave propagates (below omega~1)."""
    end = check_choice("end condition", end, END_CONDITIONS)
    if end == "absorbing" and (fit is None or fit.side != "right" or fit.model != "timoshenko"):
        raise ParameterError("an absorbing end needs fit = a right-side Timoshenko EndFit (fit_end_stiffness)")
    omega = check_finite_array("angular frequency omega", omega, "rad/s", error=ParameterError, low=0.0)
    D = end_asymptote(beam, model="timoshenko")["D"]
    out = np.full(omega.shape, np.nan)
    for k, w in enumerate(omega.flat):
        s = 1j * w * (1.0 - 1e-7j)
        lam, V = np.linalg.eig(_system(beam, s))
        V = V / V[0]  # w = 1
        inc = np.argsort(lam.real)[:2]  # decaying toward +x: waves travelling to the end, and their tails
        out_ = np.argsort(lam.real)[2:]  # away from the end
        prop_in = inc[np.argmax(lam.real[inc])]  # the least decaying: the propagating one
        if abs(lam[prop_in].real) > 1e-3 * abs(lam[prop_in]):
            continue  # no propagating wave at this frequency
        prop_out = out_[np.argmin(lam.real[out_])]
        # the beam's action on the end: F = -Q, M = -EI phi' with Q = kGA (w' - phi)
        act = np.array([[0, beam.kGA, -beam.kGA, 0], [0, 0, 0, -beam.EI]], dtype=complex)
        pick = np.array([[1, 0, 0, 0], [0, 1, 0, 0]], dtype=complex)
        if end == "clamped":
            cond = pick
        else:
            if end == "free":
                Z = np.zeros((2, 2))
            elif end == "dashpot":
                Z = s * D
            elif end == "exact":
                Z = end_stiffness_laplace(beam, np.array([s]), side="right")[0]
            else:
                Z = fit.stiffness_laplace(np.array([s]))[0]
            cond = act - Z @ pick
        b = np.linalg.solve(cond @ V[:, out_], -cond @ V[:, prop_in])
        out.flat[k] = abs(b[list(out_).index(prop_out)])
    return out


def _cell(beam: Beam, supports, elements_per_bay: int, spacing: float | None = None, model: str = "timoshenko"):
    """K, C, M of one bay of a discretely supported rail, mid-span to mid-span
    (the support in the middle), and the indices of its two boundary nodes' DOFs;
    with supports None, a length ``spacing`` [m] of the beam on its own bed."""
    from .section import TrackSection  # (track imports this module's siblings; no cycle at import time)
    a = supports.spacing if supports is not None else spacing
    bay = TrackSection(beam, length=a, element_size=a / elements_per_bay, h=1.0, ends="free", model=model,
                       supports=None if supports is None else supports.with_(offset=0.5 * a))
    return bay.K.toarray(), bay.C.toarray(), bay.M.toarray(), [0, 1], [bay.n_rail - 2, bay.n_rail - 1]


def _bloch_waves(K, C, M, left, right, s):
    """The Bloch waves (``periodic.bloch_waves``) of the finite-element bay K, C, M at s: the
    bay condensed to its boundary nodes' DOFs ``left``, ``right``."""
    return bloch_waves(condense(K + s * C + s * s * M, left + right))


def periodic_reflection(beam: Beam, supports, omega, *, fit=None, elements_per_bay: int | None = 12,
                        model: str = "timoshenko") -> dict:
    """How an end reflects the waves of a discretely supported rail cut at mid-span
    (docs/vehicle-track.md, docs/end.md): the rail in finite elements as in a ``TrackSection``
    (``elements_per_bay``; None: the exact rail, ``periodic.bay_stiffness``); the end condition
    the exact end stiffness of the rail on the supports' equivalent bed or, with ``fit``, that fit
    (an end ``TrackSection`` uses: equivalent-bed or periodic). Per omega [rad/s]: "R", the
    amplitude of the reflected least-decaying Bloch wave per unit incident one (waves normalised
    to w = 1 at the cut), and "decay", the incident wave's attenuation per bay [Np] (large:
    nothing propagates; R is then a near field). ``model``: the rail's (the exact waves of the
    Euler-Bernoulli rail by the Bloch construction hold to about 1e5 rad/s: ``periodic``)."""
    omega = check_finite_array("angular frequency omega", omega, "rad/s", error=ParameterError, low=0.0)
    s = 1j * omega.ravel()
    if elements_per_bay is None:
        lam, V = bloch_waves(bay_stiffness(beam, supports, s, model=model))
    else:
        cell = _cell(beam, supports, elements_per_bay, model=model)
        lam, V = (np.array(x) for x in zip(*(_bloch_waves(*cell, sk) for sk in s)))
    b_eq, c_eq = supports.equivalent_bed()
    Z = fit.stiffness_laplace(s) if fit is not None else \
        end_stiffness_laplace(beam.with_(b=b_eq, c=c_eq), s, model=model, side="right")
    plus, minus = V[..., :2], V[..., 2:]  # right-going (decaying to the right) and left-going
    Rm = -np.linalg.solve(minus[:, 2:] - Z @ minus[:, :2], plus[:, 2:] - Z @ plus[:, :2])
    # incident: the least decaying right-going wave; reflected: its partner
    return {"R": np.abs(Rm[:, 0, 1]).reshape(omega.shape), "decay": -np.log(np.abs(lam[:, 1])).reshape(omega.shape)}
