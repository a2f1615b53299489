"""What both port boundaries share: the causalities, the checks of a step
change and of the inputs, and the one rule for ``spring`` and ``h`` when a
boundary is built from a fit."""
from __future__ import annotations

import numpy as np

from ..checks import CAUSALITIES, check_choice, check_real, dof_quantities
from ..exceptions import InputError, ParameterError

__all__ = ["CAUSALITIES", "check_causality", "check_step", "check_step_change", "springs_of", "spring_of",
           "check_fit_step", "check_loads"]


def check_causality(causality) -> str:
    return check_choice("causality", causality, CAUSALITIES)


def check_step(h) -> float:
    """A valid time step h [s] > 0."""
    return check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)


def check_step_change(boundary, h) -> float:
    """A valid new step h [s], allowed only while the boundary is at rest."""
    h = check_step(h)
    if boundary.n_steps != 0:
        raise InputError(
            f"time step h [s] cannot change mid-run (from {boundary.h!r} to {h!r} after "
            f"{boundary.n_steps} steps): call reset() first")
    return h


def springs_of(fit, springs, names, group: str | None = None) -> tuple:
    """The springs of a boundary built from ``fit``: the fit's own (``fit.springs``,
    what its weights were made for) when ``springs`` is None; other explicit values
    are refused. A fit without recorded springs (the paper's fit, which does not
    depend on them) takes any (default 0). ``names``: (quantity, unit) per spring;
    ``group``: what the error calls several springs. The one rule for the point
    ports and the ends (docs/design.md)."""
    fitted = None if fit is None else fit.springs
    if springs is None:
        return tuple(0.0 for _ in names) if fitted is None else tuple(float(k) for k in fitted)
    springs = tuple(check_real(n, k, u, low=0.0) for k, (n, u) in zip(springs, names))
    if fitted is None or springs == tuple(fitted):
        return springs
    if group is None:
        (n, u), = names
        raise ParameterError(
            f"{n} [{u}] = {springs[0]:g} differs from the {n.split()[-1]} = {fitted[0]:g} the fit was weighted for: "
            f"fit with spring={springs[0]:g}, or pass spring=None to use the fit's")
    labels = ", ".join(f"{n.split()[-1]} [{u}]" for n, u in names)
    raise ParameterError(f"{group} ({labels}) = {springs} differ from the {tuple(fitted)} the fit was weighted for: "
                         "fit with these springs, or pass springs=None")


def spring_of(fit, spring, dof) -> float:
    """The support spring of a point port built from ``fit`` (``springs_of``)."""
    return springs_of(fit, None if spring is None else (spring,),
                      (("support spring k", dof_quantities(dof).stiffness_unit),))[0]


def check_fit_step(fit, h) -> None:
    """Refuse a step h [s] other than the one a fit's grid was cut for: when
    the fit's grid ends at pi/h_fit (``fit.h``, recorded only then), the model
    depends on h_fit, and a boundary must step with it."""
    h_fit = None if fit is None else fit.h
    if h_fit is not None and h != h_fit:
        raise ParameterError(
            f"time step h [s] = {h:g} differs from the h = {h_fit:g} the fit's grid was cut for "
            f"(pi/h below 10 omega~2): fit with h={h:g}")


def check_loads(loads, loads_end, unit):
    """The per-step loads of ``run`` (and their step-end values) as arrays."""
    u = np.asarray(loads, dtype=float)
    ue = u if loads_end is None else np.asarray(loads_end, dtype=float)
    if u.shape != ue.shape or u.ndim != 1:
        raise InputError("loads and loads_end must be 1-D arrays of equal length")
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(ue))):
        raise InputError(f"loads [{unit}] must be finite")
    return u, ue
