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
from .beam import Beam, uic60
from .ports import EulerBernoulliBoundary, TimoshenkoBoundary
from .exceptions import (
    BeamParameterError,
    FitError,
    InfiniteBeamError,
    InputError,
    ParameterError,
)
from .rational import PoleResidue, RationalFit, compliance_error, default_grid, fit_paper, fit_stiffness, impulse_error
from .reference import Load, raised_cosine_pulse, rectangular_pulse, sampled_load
from .rational.forms import StateSpace
from .realization import Splitting, split_continued_fraction
from .stepping import ExactDiscretization, discretize
from .stiffness import (
    asymptotic_coefficient,
    asymptotic_stiffness,
    dynamic_stiffness,
    stiffness_laplace,
)
from .reference import Response, exact_response, inverse_response, relative_l2_error

__version__ = "0.1.0"

# the module paths before the package layout (0.1.0 development); importing
# one warns and gives the new module
_MOVED = {
    "fitting": "rational", "vector_fitting": "rational.vector_fitting", "passivity": "rational.passivity",
    "fit_cache": "rational.cache", "boundary": "ports", "loads": "reference.loads",
    "yardstick": "reference.yardstick", "fmu_port": "fmu.port", "fmu_slave": "fmu.slave",
    "fmu_description": "fmu.description", "fmu_build": "fmu.build", "native_fmu": "fmu.native",
    "fmu_validation": "fmu.validation", "paper": "reproduction.paper", "coupling": "wheel",
}


class _MovedFinder:
    """Import hook for the old module paths in ``_MOVED``: the old name is an
    alias of the new module (the same object; its own ``__spec__`` kept)."""

    _specs: dict = {}

    @staticmethod
    def find_spec(fullname, path=None, target=None):
        import importlib.util

        prefix = __name__ + "."
        if not fullname.startswith(prefix) or fullname[len(prefix):] not in _MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, _MovedFinder)

    @staticmethod
    def create_module(spec):
        import importlib
        import warnings

        new = f"{__name__}.{_MOVED[spec.name.rsplit('.', 1)[1]]}"
        warnings.warn(f"{spec.name} is deprecated: use {new}", DeprecationWarning, stacklevel=2)
        module = importlib.import_module(new)
        _MovedFinder._specs[new] = module.__spec__
        return module

    @staticmethod
    def exec_module(module):
        # the import system has just set the alias's spec on the module: give it back its own
        module.__spec__ = _MovedFinder._specs[module.__name__]


def _install_moved_finder():
    import sys

    if not any(isinstance(f, type) and f.__name__ == "_MovedFinder" for f in sys.meta_path):
        sys.meta_path.append(_MovedFinder)


_install_moved_finder()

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
    "PoleResidue",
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
