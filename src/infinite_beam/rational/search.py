"""``fit_stiffness``: accurate, stable and passive fits with the order chosen
for a bound on the impulse- and step-response errors (docs/fits.md has the why and the
measurements behind every default)."""
from __future__ import annotations

import inspect
import warnings
import numpy as np

from ..beam import Beam
from ..blas_threads import one_blas_thread
from ..checks import check_choice, check_dof, check_fit_horizon, check_model, check_real, dof_quantities
from ..exceptions import FitError, ParameterError
from ..fit_options import FIT_DEFAULTS as _D
from ..fit_options import FitOptions
from ..stiffness import asymptotic_coefficient, asymptotic_exponent
from .grids import cut_at_step, fit_grid
from .levy import fit_paper
from .metrics import WEIGHTS
from .model import RationalFit
from .problem import BeamStiffness, Candidate, FitProblem

__all__ = ["fit_stiffness", "FIT_METHODS"]

from ..checks import FIT_METHODS  # noqa: E402  (defined with the other choices)


def _line_and_step(beam, horizon, h, omega):
    """sigma = 1/horizon [1/s], the checked step h [s] and the h the grid is cut
    for (pi/h below 10 omega~2 with the default grid; else None)."""
    sigma = 1.0 / check_fit_horizon(horizon)
    if h is not None:
        h = check_real("time step h", h, "s", low=0.0, low_open=True)
    h_cut = h if omega is None and h is not None and np.pi / h < 10.0 * beam.omega2 else None
    return sigma, h, h_cut


def _grid(beam, model, h, horizon, omega, shift, tol):
    if omega is None:
        return fit_grid(beam, model=model, h=h, horizon=horizon, shift=shift, tol=tol)
    return _user_grid(omega)


def _user_grid(omega) -> np.ndarray:
    """A fit grid given by the caller [rad/s], checked."""
    omega = np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size < 4 or np.any(~np.isfinite(omega)) or np.any(omega <= 0):
        raise ParameterError("fit grid omega [rad/s] must be a 1-D array of >= 4 positive values")
    return omega


def _asymptote_shift(beam, model, shift):
    """The tempered asymptote's a [1/s]: default omega~1 for Euler-Bernoulli with b > 0."""
    if shift is None:
        shift = beam.omega1 if model == "euler-bernoulli" and beam.b > 0 else 0.0
    shift = check_real("asymptote shift a", shift, "1/s", low=0.0)
    if shift > 0 and model != "euler-bernoulli":
        raise ParameterError(f"asymptote shift a [1/s] must be 0 for the Timoshenko beam (its asymptote is "
                             f"a dashpot); received {shift!r}")
    return shift


def _search(problem: FitProblem, st: FitOptions) -> Candidate | None:
    """The candidate of the given order, or the order search: doubling
    (4, 8, 16, ...), then bisection between the last order that failed and the
    first that met tol (the error falls with M, though not strictly). A
    candidate is made passive only once it meets tol before the enforcement
    (which only raises the error); if none meets tol, the best one missing it
    is enforced and compared with the best enforced one."""
    def attempt(M):
        cand = problem.fit(M, st.method, st.n_iter, st.stability_margin, st.static)
        if cand is None:
            return None
        enforce = st.passive and (st.order != "auto" or max(problem.line_errors(cand)) <= st.tol)
        return problem.finish(cand, enforce, st.passivity_margin)

    if st.order != "auto":
        return attempt(st.order)
    done = {}  # enforced (or passivity not asked) candidates by order
    raw = []  # candidates that missed tol before the enforcement

    def meets(M):
        cand = attempt(M)
        if cand is not None:
            (done.__setitem__(M, cand) if cand.enforced or not st.passive else raw.append(cand))
        return M in done and done[M].response_error <= st.tol

    failed, found, M = 1, None, min(4, st.max_order)
    while True:
        if meets(M):
            found = M
            break
        failed = M
        if M >= st.max_order:
            break
        M = min(2 * M, st.max_order)
    while found is not None and found - failed > 1:
        M = (failed + found) // 2
        if meets(M):
            found = M
        else:
            failed = M
    best = done[found] if found is not None else min(done.values(), key=lambda c: c.response_error, default=None)
    if (best is None or best.response_error > st.tol) and raw:
        extra = problem.finish(min(raw, key=lambda c: c.response_error), st.passive, st.passivity_margin)
        if best is None or extra.response_error < best.response_error:
            best = extra
    return best


def _fit_stiffness(beam: Beam, *, model: str = "timoshenko", dof: str = "force", method: str = _D.method,
                   order=_D.order, tol: float = _D.tol, max_order: int = _D.max_order, spring: float = 0.0,
                   weight: str = _D.weight, horizon: float = _D.horizon, h: float | None = None, omega=None,
                   static: bool = _D.static, passive: bool = _D.passive, stability_margin: float = _D.stability_margin,
                   passivity_margin: float = _D.passivity_margin, n_iter: int = _D.n_iter, shift=None) -> RationalFit:
    model, dof = check_model(model), check_dof(dof)
    check_choice("method", method, FIT_METHODS)
    source = None if isinstance(beam, Beam) else beam  # a point_stiffness.PointStiffness (its protocol)
    if method == "paper":
        if source is not None:
            raise ParameterError("the paper's fit (method 'paper') is for the beam only; use 'vf' or 'sk'")
        return fit_paper(beam, model=model, dof=dof, order=order)
    check_choice("weight", weight, WEIGHTS)
    spring = check_real("support spring k", spring, dof_quantities(dof if source is None else source.dof)
                        .stiffness_unit, low=0.0)
    st = FitOptions(method=method, order=order, tol=tol, max_order=max_order, horizon=horizon, weight=weight,
                    passive=passive, static=static, stability_margin=stability_margin,
                    passivity_margin=passivity_margin, n_iter=n_iter).checked()
    if source is not None:
        return _fit_source(source, st, spring=spring, h=h, omega=omega)
    sigma, h, h_cut = _line_and_step(beam, horizon, h, omega)
    shift = _asymptote_shift(beam, model, shift)
    omega = _grid(beam, model, h, horizon, omega, shift, st.tol)
    c_inf = asymptotic_coefficient(beam, model=model, dof=dof)
    alpha = asymptotic_exponent(model, dof)
    if model == "euler-bernoulli" and beam.b == 0 and shift == 0:
        # the asymptote is exact (docs/theory.md), there is no rational part
        empty = np.zeros(0, dtype=complex)
        return RationalFit(P=np.zeros(0), Q=np.ones(1), c_inf=c_inf, alpha=alpha, model=model, dof=dof,
                           omega=omega, fit_error=0.0, condition_number=1.0, method=method,
                           pole_residue=(empty, empty),
                           report={"note": "b = 0: K = K_inf exactly", "impulse_error": 0.0, "step_error": 0.0, "spring": spring})
    problem = FitProblem(BeamStiffness(beam, model, dof), omega, spring, weight, sigma, c_inf, alpha, shift)
    return _searched(problem, st, spring, h_cut)


def _fit_source(source, st: FitOptions, *, spring, h, omega) -> RationalFit:
    """The fit of a ``PointStiffness`` (a function or a table): its grid (cut at pi/h if that is
    below its top: the fit is then for h), its dashpot asymptote, the beam's search."""
    sigma = 1.0 / check_fit_horizon(st.horizon)
    omega, h_cut = cut_at_step(source.omega if omega is None else _user_grid(omega), h)
    problem = FitProblem(source, omega, spring, st.weight, sigma, source.c_inf, 1.0)
    return _searched(problem, st, spring, h_cut)


def _searched(problem, st: FitOptions, spring, h_cut) -> RationalFit:
    """The order search's fit of ``problem`` with its warnings."""
    best = _search(problem, st)
    if best is None:
        raise FitError("no fit could be built: the poles collapsed at every order; give `order` explicitly")
    if st.order == "auto" and best.response_error > st.tol:
        warnings.warn(
            f"impulse/step error {best.impulse_error:.3g}/{best.step_error:.3g} does not meet tol = {st.tol:g} "
            f"up to order {st.max_order} "
            f"(best: M = {best.M}); returning that fit. Raise max_order, or use a coarser tol",
            RuntimeWarning, stacklevel=4)
    if st.passive and best.violations_left:
        warnings.warn(f"passivity could not be enforced: {best.violations_left} violating "
                      "interval(s) remain", RuntimeWarning, stacklevel=4)
    return problem.result(best, st.method, st.weight, spring, st.horizon, st.stability_margin, h=h_cut)


def fit_stiffness(beam: Beam, **kwargs) -> RationalFit:
    """Accurate, stable and passive rational fit K ~ K_inf + P/Q (docs/fits.md).

    ``beam``: the beam, or a stiffness of the user's own (``point_stiffness.PointStiffness``: a
    function K(s) or a table; its dashpot asymptote, its grid, its DOF; ``model`` and ``dof`` then
    do not apply, and a table's errors are measured on the frequency axis: docs/user-stiffness.md).

    Parameters (keyword only; SI units)
    -----------------------------------
    model : {"timoshenko", "euler-bernoulli"}; dof : {"force", "moment"}
    method : {"vf", "sk", "paper"}
        Relaxed vector fitting (default), Sanathanan-Koerner, or the paper's
        Levy fit (``fit_paper``, its own defaults; other options ignored).
    order : int in [1, 60] or "auto"
        "auto" (default): the smallest M <= ``max_order`` (default 60) whose
        impulse and step errors after the passivity enforcement meet ``tol``, found by
        doubling then bisection (so a smaller M may meet tol by chance).
    tol : float in (0, 1)
        Bound [-] (default 1e-4) on the impulse and the step error: the relative L2
        errors of the port's exp(-t/horizon)-weighted impulse and step responses
        (``impulse_error``, ``step_error``; together they bound every pulse whose
        spectrum lies between the two, docs/fits.md); the stepped error against the
        yardstick came out at 0.6-1.0 times the larger on the target cases.
    spring : float >= 0
        Support spring at the port [N/m] or [N m/rad] the fit is weighted for;
        a boundary built from the fit uses this spring.
    weight : {"compliance", "relative", "uniform"}
        Residual weight 1/|k+K|^2 (default), 1/|k+K| or 1, on s = 1/horizon + i w.
    horizon : float > 0
        Time over which the response matters [s] (default 0.01).
    h : float > 0, optional
        Time step [s]; the grid ends at pi/h if that is below 10 omega~2. A
        boundary built from the fit uses this step.
    omega : ndarray, optional
        Fit grid [rad/s] (default ``grids.fit_grid``: ``default_grid`` and the tempered asymptote's tail).
    static, passive : bool
        Impose K_fit(0) = K(0); enforce Im K_fit(i w) >= passivity_margin |K|
        w / (w + w_min) by the smallest residue change (both default True).
    stability_margin : float in [0, 0.5]
        Every pole has Re p <= -margin |p| (default 1e-4).
    passivity_margin : float in [0, 0.1]
        Relative margin of the enforced passivity (default 1e-6).
    n_iter : int
        Pole relocations of vector fitting (the best is kept; default 12).
    shift : float >= 0 or None
        Euler-Bernoulli only: the tempered asymptote c (s + shift)^nu
        (None: omega~1 for b > 0, 0 for b = 0).

    Returns
    -------
    RationalFit
        ``report``: grid, weighting, iterations, condition numbers, stability
        and passivity margins, enforcement, impulse and static errors
        (``problem.FitReport``). Defaults: ``fit_options.FIT_DEFAULTS``.

    Warns
    -----
    RuntimeWarning
        If ``order="auto"`` cannot meet ``tol`` up to ``max_order`` (the best
        fit is returned), or if passivity cannot be enforced.
    """
    with one_blas_thread():
        return _fit_stiffness(beam, **kwargs)


fit_stiffness.__signature__ = inspect.signature(_fit_stiffness)
