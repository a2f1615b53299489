"""infinite-beam: infinite beams on a Winkler bed as absorbing time-domain boundaries.

Two pipelines, as the tree shows them. The point port: ``beam`` (data) ->
``stiffness`` (exact dynamic stiffness; ``end_stiffness`` of the semi-infinite
end) -> ``rational/`` (the fitted rational model: fits, passivity, forms,
cache) -> ``realization`` (the paper's continued-fraction splitting) ->
``stepping`` (exact discretisation and the step kernels) and ``fractional``
(convolution quadrature) -> ``ports/`` (time-stepped boundaries: point ports
and ends) -> ``fmu/`` (FMU port models, slaves, native export, validation).
The track: ``track/`` (supports -> element -> section -> reflection -> moving
load) -> ``vehicle_track/`` (vehicles, irregularities, solver, case, impact,
plots) -> ``cosim/`` (the same system as FMUs; the wheel on a contact spring
for the point port) -> ``sweep`` (studies of many cases on Dask).
``reference/`` holds the loads and the exact yardsticks, ``reproduction/``
the paper's results, ``checks`` the input checks and unit labels, ``plotting``
the figure helper, ``cli`` the command line. docs/ has the theory and the design.
"""
from ._lazy import lazy_exports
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
__getattr__, __dir__, _PUBLIC = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "BeamParameterError",
    "FitError",
    "InfiniteBeamError",
    "InputError",
    "ParameterError",
    *_PUBLIC,
    "__version__",
]
