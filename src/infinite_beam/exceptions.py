"""Exceptions raised by infinite-beam.

Every error raised for bad user input subclasses a built-in exception so that
callers can catch it either specifically or generically.
"""
from __future__ import annotations

import math
from numbers import Real

import numpy as np

__all__ = [
    "InfiniteBeamError",
    "ParameterError",
    "BeamParameterError",
    "InputError",
    "FitError",
    "check_real",
    "check_finite_array",
]


class InfiniteBeamError(Exception):
    """Base class of all errors raised by infinite-beam."""


class ParameterError(InfiniteBeamError, ValueError):
    """A parameter is outside its allowed range."""


class BeamParameterError(ParameterError):
    """A beam property (E, nu, I, A, rhoA, kappa, b) is invalid."""


class InputError(InfiniteBeamError, ValueError):
    """A time-stepping input (force, displacement, step size) is invalid."""


class FitError(InfiniteBeamError, ArithmeticError):
    """A rational fit or its realisation cannot be built."""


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
