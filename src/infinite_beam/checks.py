"""Input checks and the quantities they name: one set for the whole project.

Every check raises a ``ParameterError`` (or the error class given) naming the
quantity, its unit, the allowed range and the value received. The beam
models, the degrees of freedom of a port and their SI unit labels are defined
here once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np

from .exceptions import InputError, ParameterError

__all__ = ["MODELS", "DOFS", "CAUSALITIES", "FIT_METHODS", "WEIGHTS", "REALIZATIONS", "MAX_ORDER", "DofQuantities", "dof_quantities", "check_real",
           "check_finite_array", "check_model", "check_dof", "check_order", "check_choice", "check_fit_tol",
           "check_fit_horizon", "check_fit_options", "check_history_tol"]

MODELS = ("timoshenko", "euler-bernoulli")
DOFS = ("force", "moment")
CAUSALITIES = ("admittance", "impedance")
#: the fit methods of ``fit_stiffness``, its residual weights, and the realisations of the Timoshenko port
FIT_METHODS = ("vf", "sk", "paper")
WEIGHTS = ("compliance", "relative", "uniform")
REALIZATIONS = ("splitting", "state-space")
#: the largest rational degree M of a fit
MAX_ORDER = 60

_MODEL_ALIASES = {
    "timoshenko": "timoshenko",
    "t": "timoshenko",
    "euler-bernoulli": "euler-bernoulli",
    "euler_bernoulli": "euler-bernoulli",
    "eb": "euler-bernoulli",
}
_DOF_ALIASES = {"force": "force", "f": "force", "vertical": "force", "moment": "moment",
                "m": "moment", "rotation": "moment"}


@dataclass(frozen=True)
class DofQuantities:
    """Names and SI units of the port quantities of one degree of freedom."""

    load: str          # e.g. "force F"
    load_unit: str     # "N" or "N m"
    disp: str          # "displacement w" or "rotation phi"
    disp_unit: str     # "m" or "rad"
    rate: str          # "velocity v" or "rotation rate phi_dot"
    rate_unit: str     # "m/s" or "rad/s"
    stiffness_unit: str  # "N/m" or "N m/rad"


_QUANTITIES = {
    "force": DofQuantities("force F", "N", "displacement w", "m", "velocity v", "m/s", "N/m"),
    "moment": DofQuantities("moment M", "N m", "rotation phi", "rad", "rotation rate phi_dot", "rad/s",
                            "N m/rad"),
}


def dof_quantities(dof) -> DofQuantities:
    """The names and units of the port quantities of ``dof``."""
    return _QUANTITIES[check_dof(dof)]


def _fmt_range(low, high, low_open, high_open):
    lo = "(" if low_open else "["
    hi = ")" if high_open else "]"
    low_s = "-inf" if low is None else f"{low:g}"
    high_s = "inf" if high is None else f"{high:g}"
    return f"{lo}{low_s}, {high_s}{hi}"


def check_real(
    name: str,
    value,
    unit: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    error: type[ValueError] = ParameterError,
) -> float:
    """Return ``value`` as a float after checking that it is finite and in range.

    Parameters
    ----------
    name : str
        Name of the quantity, used in the error message.
    value : real
        Value received.
    unit : str
        Unit of the quantity, e.g. ``"Pa"``; ``"-"`` for dimensionless.
    low, high : float or None
        Bounds of the allowed range (``None``: unbounded).
    low_open, high_open : bool
        Whether the bound itself is excluded.
    error : exception class
        Class of the exception raised.

    Raises
    ------
    error
        Naming the quantity, its unit, the allowed range and the value received.
    """
    if type(value) is float and value == value:  # fast path for the per-step calls
        ok = (low is None or (value > low if low_open else value >= low)) and \
             (high is None or (value < high if high_open else value <= high)) and \
             value not in (math.inf, -math.inf)
        if ok:
            return value
    rng = _fmt_range(low, high, low_open or low is None, high_open or high is None)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.integer, np.floating)):
        raise error(
            f"{name} [{unit}] must be a real number in {rng}; received {value!r}"
        )
    v = float(value)
    bad = not math.isfinite(v)
    if not bad and low is not None:
        bad = v <= low if low_open else v < low
    if not bad and high is not None:
        bad = v >= high if high_open else v > high
    if bad:
        raise error(f"{name} [{unit}] must be finite and in {rng}; received {v!r}")
    return v


def check_finite_array(name: str, value, unit: str, *, error=InputError, low=None):
    """Return ``value`` as a float ndarray after checking all entries are finite.

    ``low`` (optional) is an inclusive lower bound for every entry.
    """
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= arr < low
    if np.any(bad):
        first = float(arr[bad].flat[0])
        rng = f"[{low:g}, inf)" if low is not None else "(-inf, inf)"
        raise error(
            f"{name} [{unit}] must be finite and in {rng}; received {first!r} "
            f"({int(bad.sum())} bad of {arr.size} values)"
        )
    return arr


def check_model(model) -> str:
    """Return the canonical model name or raise ParameterError."""
    key = str(model).strip().lower() if isinstance(model, str) else None
    if key not in _MODEL_ALIASES:
        raise ParameterError(f"model must be one of {MODELS}; received {model!r}")
    return _MODEL_ALIASES[key]


def check_dof(dof) -> str:
    """Return the canonical degree-of-freedom name or raise ParameterError."""
    if dof in _QUANTITIES:  # fast path
        return dof
    key = str(dof).strip().lower() if isinstance(dof, str) else None
    if key not in _DOF_ALIASES:
        raise ParameterError(
            f"dof must be one of {DOFS} (force: F/w, moment: M/phi); received {dof!r}"
        )
    return _DOF_ALIASES[key]


def check_choice(name: str, value, allowed) -> str:
    """``value`` if it is one of ``allowed``, else ParameterError naming both."""
    if value not in allowed:
        raise ParameterError(f"{name} must be one of {tuple(allowed)}; received {value!r}")
    return value


def check_order(order, limit: int | None = None) -> int:
    """Return the rational degree M as int in [1, ``limit``] (default ``MAX_ORDER``), or raise
    ParameterError."""
    limit = MAX_ORDER if limit is None else limit
    msg = f"rational order M [-] must be an integer in [1, {limit}]; received {order!r}"
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)):
        if isinstance(order, (float, np.floating)) and float(order).is_integer():
            order = int(order)
        else:
            raise ParameterError(msg)
    if not 1 <= int(order) <= limit:
        raise ParameterError(msg)
    return int(order)


def check_fit_tol(tol) -> float:
    """The bound on a fit's impulse- and step-response errors, in (0, 1)."""
    return check_real("fit tolerance tol", tol, "-", low=0.0, high=1.0, low_open=True, high_open=True)


def check_fit_horizon(horizon) -> float:
    """The time over which a fit's response matters [s], > 0."""
    return check_real("fit horizon", horizon, "s", low=0.0, low_open=True)


def check_fit_options(*, tol, max_order, horizon, order="auto") -> None:
    """The options of ``fit_stiffness`` a caller checks before any work (ParameterError naming each)."""
    check_fit_tol(tol)
    check_order(max_order)
    check_fit_horizon(horizon)
    if order != "auto":
        check_order(order)


def check_history_tol(tol) -> float:
    """The relative tolerance of the fast fractional history, in (0, 1e-2]."""
    return check_real("history tolerance history_tol", tol, "-", low=0.0, high=1e-2, low_open=True)


def check_fields(obj, table) -> None:
    """Check the fields of a frozen dataclass in place: table rows (name, label, unit,
    low_open) for values >= 0 (> 0 where low_open); ParameterError-style messages of ``check_real``."""
    for name, label, unit, low_open in table:
        object.__setattr__(obj, name, check_real(label, getattr(obj, name), unit, low=0.0, low_open=low_open))
