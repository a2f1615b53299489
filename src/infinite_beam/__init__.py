"""infinite-beam: infinite beams on a Winkler bed as absorbing time-domain boundaries.

The pipeline, as the tree shows it: ``beam`` (data) -> ``stiffness`` (exact
dynamic stiffness) -> ``rational/`` (the fitted rational model: fits,
passivity, forms, cache) -> ``realization`` (the paper's continued-fraction
splitting) -> ``stepping`` (exact discretisation) and ``fractional``
(convolution quadrature) -> ``ports/`` (time-stepped boundaries) ->
``fmu/`` (FMU port model, slaves, native export, validation).
``reference/`` holds the loads and the exact yardstick, ``reproduction/``
the paper's results, ``wheel`` a wheel on a contact spring (the coupling
partner of the examples), ``checks`` the input checks and unit labels,
``cli`` the command line. docs/ has the theory and the design.
"""
from .exceptions import (
    BeamParameterError,
    FitError,
    InfiniteBeamError,
    InputError,
    ParameterError,
)

__version__ = "0.1.0"

#: the public names and the modules that define them, imported on first use (PEP 562), so that
#: ``import infinite_beam`` and the command line start without loading scipy's signal and stats
_EXPORTS = {
    "beam": ("Beam", "uic60"),
    "ports": ("TimoshenkoBoundary", "EulerBernoulliBoundary", "port_response"),
    "rational": ("PoleResidue", "RationalFit", "compliance_error", "default_grid", "fit_paper", "fit_stiffness",
                 "impulse_error"),
    "reference": ("Load", "raised_cosine_pulse", "rectangular_pulse", "sampled_load", "Response", "exact_response",
                  "inverse_response", "relative_l2_error"),
    "rational.forms": ("StateSpace",),
    "realization": ("Splitting", "split_continued_fraction"),
    "stepping": ("ExactDiscretization", "discretize"),
    "stiffness": ("asymptotic_coefficient", "asymptotic_stiffness", "dynamic_stiffness", "stiffness_laplace"),
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}


def __getattr__(name):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "BeamParameterError",
    "FitError",
    "InfiniteBeamError",
    "InputError",
    "ParameterError",
    *_WHERE,
    "__version__",
]
