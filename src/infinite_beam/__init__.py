"""infinite-beam: infinite beams on a Winkler bed as absorbing time-domain boundaries.

Pipeline (one module per stage): ``beam`` (data) -> ``stiffness`` (exact
dynamic stiffness) -> ``fitting`` (rational fit) -> ``realization``
(continued-fraction splitting, state space) -> ``stepping`` (exact
discretisation) -> ``boundary`` (time-stepped ports); ``loads`` and
``yardstick`` give the exact transient reference; ``paper`` reproduces
Ruge & Birk (2007); ``cli`` is the command line.
"""
from .beam import Beam, uic60
from .boundary import EulerBernoulliBoundary, TimoshenkoBoundary
from .exceptions import (
    BeamParameterError,
    FitError,
    InfiniteBeamError,
    InputError,
    ParameterError,
)
from .fitting import RationalFit, compliance_error, default_grid, fit_paper, fit_stiffness, impulse_error
from .loads import Load, raised_cosine_pulse, rectangular_pulse, sampled_load
from .realization import Splitting, StateSpace, split_continued_fraction
from .stepping import ExactDiscretization, discretize
from .stiffness import (
    asymptotic_coefficient,
    asymptotic_stiffness,
    dynamic_stiffness,
    stiffness_laplace,
)
from .yardstick import Response, exact_response, inverse_response, relative_l2_error

__version__ = "0.1.0"

__all__ = [
    "Beam",
    "uic60",
    "TimoshenkoBoundary",
    "EulerBernoulliBoundary",
    "BeamParameterError",
    "FitError",
    "InfiniteBeamError",
    "InputError",
    "ParameterError",
    "RationalFit",
    "fit_paper",
    "fit_stiffness",
    "compliance_error",
    "impulse_error",
    "default_grid",
    "Load",
    "raised_cosine_pulse",
    "rectangular_pulse",
    "sampled_load",
    "Splitting",
    "StateSpace",
    "split_continued_fraction",
    "ExactDiscretization",
    "discretize",
    "asymptotic_coefficient",
    "asymptotic_stiffness",
    "dynamic_stiffness",
    "stiffness_laplace",
    "Response",
    "exact_response",
    "inverse_response",
    "relative_l2_error",
    "__version__",
]
