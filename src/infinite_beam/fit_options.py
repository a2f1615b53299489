"""The options of a rational fit and their defaults, defined once.

``FIT_DEFAULTS`` is what ``fit_stiffness`` (the point fits) uses when an
option is not given, ``END_FIT_DEFAULTS`` what ``fit_end_stiffness`` uses (a
smaller passivity margin, docs/end.md); the command line, the FMU parameter
table and the fit cache take their defaults from here. docs/fits.md has the
measurements behind each value. Pure Python: the command line reads it
without loading the numerics.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .checks import MAX_ORDER, check_fit_horizon, check_fit_tol, check_order, check_real

__all__ = ["FitOptions", "FIT_DEFAULTS", "END_FIT_DEFAULTS", "PERIODIC_END_FIT_DEFAULTS",
           "PERIODIC_EB_END_FIT_DEFAULTS", "PERIODIC_MAX_ORDER", "periodic_end_fit_defaults"]


@dataclass(frozen=True)
class FitOptions:
    """The options of one fit (SI units).

    method : "vf" (vector fitting), "sk" (Sanathanan-Koerner) or "paper"
    order : int in [1, MAX_ORDER] or "auto" (the smallest order meeting ``tol``)
    tol : bound on the impulse- and step-response errors [-], in (0, 1)
    max_order : the largest order the search tries
    horizon : the time over which the response matters [s] (the weighting line 1/horizon + i w)
    weight : residual weight ("compliance", "relative", "uniform")
    static, passive : impose K_fit(0) = K(0); enforce passivity
    stability_margin : every pole has Re p <= -margin |p| [-]
    passivity_margin : the relative margin of the enforced passivity [-]
    n_iter : pole relocations of vector fitting
    """

    method: str = "vf"
    order: object = "auto"
    tol: float = 1e-4
    max_order: int = MAX_ORDER
    horizon: float = 0.01
    weight: str = "compliance"
    static: bool = True
    passive: bool = True
    stability_margin: float = 1e-4
    passivity_margin: float = 1e-6
    n_iter: int = 12

    def checked(self, order_limit: int | None = None) -> "FitOptions":
        """The same options, each checked (ParameterError naming it; orders up to ``order_limit``,
        default ``MAX_ORDER``)."""
        return dataclasses.replace(
            self, order=self.order if self.order == "auto" else check_order(self.order, order_limit),
            tol=check_fit_tol(self.tol), max_order=check_order(self.max_order, order_limit),
            horizon=check_fit_horizon(self.horizon),
            stability_margin=check_real("stability_margin", self.stability_margin, "-", low=0.0, high=0.5),
            passivity_margin=check_real("passivity_margin", self.passivity_margin, "-", low=0.0, high=0.1))


#: the point fits' defaults
FIT_DEFAULTS = FitOptions()
#: the end fits' defaults: the exact Im S is singular wherever one end mode does not radiate, so the
#: passivity margin is extra loss in that direction (measured, docs/end.md: M = 40 could not meet
#: tol = 5e-4 with 1e-6 on the Euler-Bernoulli end with b = 4.375e6; M = 20 meets it with 1e-8)
END_FIT_DEFAULTS = dataclasses.replace(FIT_DEFAULTS, passivity_margin=1e-8)
#: the periodic (sleepered) end's defaults (``track.periodic.fit_periodic_end``): a fixed M = 120, the
#: order that keeps its reflection of the rail's waves within 2e-2 up to about 1 mHz from the pinned-pinned
#: band edges (measured, docs/end.md: M = 80 leaves 14 mHz, M = 100 8 mHz; the impulse error, 2.6e-4 at
#: M = 120, would stop a search at a lower order); ``order="auto"`` searches to 120 for the bound 2e-3.
#: Its poles may come within 1e-8 |p| of the axis (the stability margin): the pinned-pinned waves are not
#: damped at all, and a fit that follows their band edges needs poles that close.
PERIODIC_END_FIT_DEFAULTS = dataclasses.replace(END_FIT_DEFAULTS, order=120, tol=2e-3, max_order=120,
                                                stability_margin=1e-8)
#: the Euler-Bernoulli rail's periodic end at M = 80: poles enough to close in on its pinned-pinned band
#: edge (|R| > 2e-2 within +-0.4 mHz of it, against -3..+6 Hz at the order search's M = 34), its rational
#: part stepped with q quadratic over the step (stepping.RationalPart), so that the better fit also steps
#: better (measured, docs/end.md)
PERIODIC_EB_END_FIT_DEFAULTS = dataclasses.replace(PERIODIC_END_FIT_DEFAULTS, order=80, max_order=80)
PERIODIC_MAX_ORDER = 120


def periodic_end_fit_defaults(model: str) -> FitOptions:
    """The periodic end's fit defaults for the rail ``model``."""
    return PERIODIC_EB_END_FIT_DEFAULTS if model == "euler-bernoulli" else PERIODIC_END_FIT_DEFAULTS
