"""Exceptions raised by infinite-beam (the checks that raise them: ``checks``).

Every error raised for bad user input subclasses a built-in exception so that
callers can catch it either specifically or generically.
"""
from __future__ import annotations

__all__ = [
    "InfiniteBeamError",
    "ParameterError",
    "BeamParameterError",
    "InputError",
    "FitError",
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

