"""What both port boundaries share: the causalities, the checks of a step
change and of the inputs, and the one rule for ``spring`` and ``h`` when a
boundary is built from a fit."""
from __future__ import annotations

import numpy as np

from ..checks import CAUSALITIES, check_choice, check_real, dof_quantities
from ..exceptions import InputError, ParameterError

__all__ = ["CAUSALITIES", "check_causality", "check_step", "check_step_change", "spring_of", "check_fit_step",
           "check_loads"]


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


def spring_of(fit, spring, dof) -> float:
    """The support spring of a boundary built from ``fit``: the fit's own
    (``fit.report["spring"]``, the spring its weights were made for) when
    ``spring`` is None; a different explicit value is refused. Fits without a
    recorded spring (the paper's fit, which does not depend on it) take any."""
    unit = dof_quantities(dof).stiffness_unit
    fitted = None if fit is None else fit.report.get("spring")
    if spring is None:
        return 0.0 if fitted is None else float(fitted)
    spring = check_real("support spring k", spring, unit, low=0.0)
    if fitted is not None and spring != fitted:
        raise ParameterError(
            f"support spring k [{unit}] = {spring:g} differs from the k = {fitted:g} the fit was weighted "
            f"for: fit with spring={spring:g}, or pass spring=None to use the fit's")
    return spring


def check_fit_step(fit, h) -> None:
    """Refuse a step h [s] other than the one a fit's grid was cut for: when
    the fit's grid ends at pi/h_fit (``fit.report["h"]``, recorded only then),
    the model depends on h_fit, and a boundary must step with it."""
    h_fit = None if fit is None else fit.report.get("h")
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
