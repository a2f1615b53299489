"""The rational model of a boundary stiffness: fits, their guarantees, their cache.

``model`` (the fitted stiffness, pole/residue and P/Q forms, matrix-valued
pole/residue) <- ``levy`` (the paper's fit and its defaults) | ``search``
(``fit_stiffness``: vector fitting or Sanathanan-Koerner, order search) built
on ``problem`` (data, weights, candidates), ``basis`` (real partial
fractions), ``vector_fitting``, ``sk``, ``grids``, ``metrics`` and
``passivity`` (checks and enforcement); ``cache`` stores fits for the FMUs.
"""
from .grids import default_grid, frequency_grid
from .levy import PAPER_AUTO_ORDER, fit_paper, levy
from .metrics import WEIGHTS, compliance_error, impulse_error, step_error
from .model import PoleResidue, RationalFit
from .search import FIT_METHODS, fit_stiffness

__all__ = ["RationalFit", "PoleResidue", "fit_paper", "fit_stiffness", "levy", "default_grid", "frequency_grid",
           "compliance_error", "impulse_error", "step_error", "FIT_METHODS", "WEIGHTS", "PAPER_AUTO_ORDER"]
