"""One fit problem: the data, weights and scaling of a fit, and the candidates
of any order built from it.

The fitted part is H = K - K_inf on the grid, in scaled variables
(s~ = s / ws, H~ = H / Hs). A ``Candidate`` is one set of poles with its
least-squares coefficients and what happened to it (stability clamp,
passivity enforcement, errors); the order search (``search``) compares them,
``FitProblem.result`` turns the chosen one into a ``RationalFit``
(with its ``FitReport``).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from ..stiffness import dynamic_stiffness, stiffness_laplace
from .basis import clamp_stability, expand, initial_poles, n_coefficients, real_basis
from .grids import line_quadrature
from .metrics import line_errors, weights
from .forms import pole_residue_to_rational, rational_to_pole_residue
from .model import FitReport, RationalFit
from .passivity import crossing_frequencies, enforce, violation_intervals
from .sk import sk_fit
from .vector_fitting import fit_coefficients, relaxed_vector_fit

__all__ = ["Candidate", "FitProblemBase", "FitProblem", "BeamStiffness"]


@dataclass(frozen=True)
class Candidate:
    """One candidate fit in scaled variables, with its history. Immutable: every
    step of a fit (coefficients, passivity enforcement, the impulse and step errors)
    returns a new candidate (``dataclasses.replace``)."""

    poles: np.ndarray
    static: bool
    info: dict = field(default_factory=dict)  # iterations, condition number of the pole identification
    c: np.ndarray | None = None
    rows: list = field(default_factory=list)  # static-consistency constraint rows c = rhs
    rhs: object = field(default_factory=list)
    cond: float = float("nan")
    err: float = float("nan")
    M: int = 0
    n_moved: int = 0  # poles moved onto the stability margin
    err_before: float = float("nan")  # fit error before the passivity enforcement
    violations_found: int = 0
    points_enforced: int = 0
    perturbation: float = 0.0
    violations_left: int = 0
    poles_added: int = 0
    enforced: bool = False
    impulse_error: float = float("nan")
    step_error: float = float("nan")

    @property
    def response_error(self) -> float:
        """What the order search bounds by ``tol``: the larger of the impulse and the step error."""
        return max(self.impulse_error, self.step_error)


class FitProblemBase:
    """What every fit problem does (the scalar point fit, p = 1, and the
    symmetric p x p end fit): the data H~ (n, or n x entries) in scaled
    variables with their weights, the least-squares coefficients of a set of
    poles (with the static constraint), the fit error, the pole relocation by
    vector fitting, the stability clamp, and the enforcement and impulse and step errors
    of a candidate. A subclass sets ``st``, ``Ht``, ``wt``, ``ref_norm`` and
    ``H0t`` (the rational part's scaled static value) and provides
    ``line_errors`` (the impulse and step errors) and ``enforce`` (a new, passive candidate)."""

    def error(self, poles, c) -> float:
        """Weighted relative fit error of H on the grid."""
        return float(np.linalg.norm(self.wt * (real_basis(self.st, poles) @ c - self.Ht)) / self.ref_norm)

    def set_poles(self, cand: Candidate, poles) -> Candidate:
        """The candidate with ``poles`` and their least-squares coefficients (with
        the static constraint if the candidate has it)."""
        rows, rhs = [], []
        if cand.static:
            rows = [real_basis(np.array([0.0 + 0j]), poles)[0].real]
            rhs = [self.H0t] if np.ndim(self.H0t) == 0 else np.asarray(self.H0t)[None, :]
        c, cond = fit_coefficients(self.st, self.Ht, self.wt, poles, eq_rows=rows or None,
                                   eq_rhs=rhs if cand.static else None)
        return dataclasses.replace(cand, poles=poles, c=c, rows=rows, rhs=rhs, cond=cond, err=self.error(poles, c),
                                   M=n_coefficients(poles))

    def relocate(self, M, n_iter, stability_margin, static):
        """Poles of order M by relaxed vector fitting from log-spaced starting
        poles, keeping the iterate whose clamped poles fit best."""
        def score(p):
            p = clamp_stability(p, stability_margin)
            if n_coefficients(p) != M:
                return np.inf
            return self.set_poles(Candidate(poles=p, static=static), p).err

        return relaxed_vector_fit(self.st, self.Ht, self.wt, self.starting_poles(M), n_iter=n_iter, score=score)

    def starting_poles(self, M):
        """The relocation's starting poles (scaled): ``initial_poles``, log-spaced over the grid."""
        return initial_poles(M, self.st.imag.min(), self.st.imag.max())

    def candidate(self, poles, info, M, stability_margin, static) -> Candidate | None:
        """The candidate of ``poles`` clamped to Re p <= -margin |p|; None if a
        conjugate pair collapsed onto the real axis (the order changed)."""
        moved = poles.real > -stability_margin * np.abs(poles)
        poles = clamp_stability(poles, stability_margin)
        if n_coefficients(poles) != M:
            return None
        cand = self.set_poles(Candidate(poles=poles, static=static, info=info, n_moved=int(np.sum(moved))), poles)
        return dataclasses.replace(cand, err_before=cand.err)

    def finish(self, cand: Candidate, passive: bool, margin: float) -> Candidate:
        """The candidate made passive (if asked), with its impulse and step errors."""
        if passive:
            cand = dataclasses.replace(self.enforce(cand, margin), enforced=True)
        impulse, step = self.line_errors(cand)
        return dataclasses.replace(cand, impulse_error=impulse, step_error=step)


class BeamStiffness:
    """The infinite beam's exact point stiffness as a fit's data: K on the axis (``axis``), off it
    (``laplace``) and at s = 0 (``K0``); ``point_stiffness.PointStiffness`` has the same protocol."""

    on_axis = False  # K is known off the frequency axis too

    def __init__(self, beam, model, dof):
        self.beam, self.model, self.dof = beam, model, dof
        self.K0 = float(dynamic_stiffness(beam, [0.0], model=model, dof=dof)[0].real)

    def axis(self, omega):
        return dynamic_stiffness(self.beam, omega, model=self.model, dof=self.dof)

    def laplace(self, s):
        return stiffness_laplace(self.beam, s, model=self.model, dof=self.dof)


class FitProblem(FitProblemBase):
    """Data, weights and scaling of one fit; builds candidates of any order. ``source``: the
    stiffness (``BeamStiffness`` or a ``point_stiffness.PointStiffness``). A source known on the
    frequency axis only (``on_axis``, a table) has its weights and its impulse and step errors
    measured on the axis (sigma = 0) over the grid, without the point w = 0."""

    def __init__(self, source, omega, spring, weight, sigma, c_inf, alpha, shift=0.0):
        self.source, self.model, self.dof, self.omega = source, source.model, source.dof, omega
        self.c_inf, self.alpha, self.shift = c_inf, alpha, shift
        K = source.axis(omega)
        H = K - c_inf * (1j * omega + shift) ** alpha
        self.K0 = source.K0
        self.K0_rational = self.K0 - c_inf * shift**alpha  # what the rational part must give at s = 0
        # weights from the port stiffness on s = sigma + i w (smooths the
        # square-root zeros of K), times sqrt(grid interval) (Parseval)
        Z = np.abs(spring + (K if source.on_axis else source.laplace(sigma + 1j * omega)))
        wts = weights(weight, Z, 0.0) * np.sqrt(np.gradient(omega))
        # scaled variables
        self.ws = float(omega.max()) / 10 if alpha == 1.0 else float(np.sqrt(omega.min() * omega.max()))
        self.Hs = float(np.max(np.abs(H)))
        self.st = 1j * omega / self.ws
        self.Ht = H / self.Hs
        self.H0t = self.K0_rational / self.Hs
        self.wt = wts / np.max(wts)
        self.ref_norm = float(np.linalg.norm(self.wt * np.abs(spring + K) / self.Hs))
        # impulse and step errors: port compliance on s = sigma + i w, trapezoidal rule from w = 0
        self.spring = spring
        wl, self.q_line = line_quadrature(omega)
        if source.on_axis:  # (the step error's 1/|s| is infinite at s = 0)
            wl, self.q_line, sigma = wl[1:], self.q_line[1:], 0.0
        self.s_line = sigma + 1j * wl
        self.Y_line = 1.0 / (spring + (source.axis(wl) if source.on_axis else source.laplace(self.s_line)))
        self.Kinf_line = c_inf * (self.s_line + shift) ** alpha
        self.dt_scaled = c_inf * self.ws / self.Hs if alpha == 1.0 else 0.0

    # ------------------------------------------------------------- errors
    def line_errors(self, cand: Candidate) -> tuple:
        """The impulse and step errors of the port compliance 1/(k + K_fit): relative L2 errors
        of its exp(-sigma t)-weighted impulse and step responses (Parseval on s = sigma + i w)."""
        Kf = self.Kinf_line + self.Hs * (real_basis(self.s_line / self.ws, cand.poles) @ cand.c)
        return line_errors(self.q_line, self.s_line, self.Y_line, self.spring + Kf)

    # ---------------------------------------------------------- candidates
    def _initial_fit(self, M, method, n_iter, stability_margin, static):
        """Poles of order M from vector fitting or Sanathanan-Koerner."""
        if method == "vf":
            return self.relocate(M, n_iter, stability_margin, static)
        P_, Q_, info = sk_fit(self.st, self.Ht, self.wt, M, n_iter=n_iter)
        pf, _ = rational_to_pole_residue(P_, Q_)
        pf = np.where(pf.real > 0, -np.conj(pf), pf)
        poles = np.array([complex(p.real, 0.0) if abs(p.imag) <= 1e-10 * abs(p) else p
                          for p in pf if p.imag >= -1e-10 * abs(p)])
        return poles, info

    def fit(self, M, method, n_iter, stability_margin, static) -> Candidate | None:
        """A candidate of order M, poles clamped to the stability margin
        Re p <= -margin |p|; None if a conjugate pair collapsed onto the real axis."""
        poles, info = self._initial_fit(M, method, n_iter, stability_margin, static)
        return self.candidate(poles, info, M, stability_margin, static)

    def enforce(self, cand: Candidate, margin: float) -> Candidate:
        """The candidate made passive (``passivity.enforce``)."""
        return enforce(self, cand, margin)

    # ----------------------------------------------------------- passivity
    def imag(self, poles, c, w_scaled, relative=False):
        """Im K_fit(i w) / Hs on a scaled grid (or Im K / |K| if relative)."""
        s = 1j * np.asarray(w_scaled)
        Hf = real_basis(s, poles) @ c
        if self.alpha == 1.0:
            Kf = self.dt_scaled * s + Hf
        else:
            Kf = self.c_inf * (s * self.ws + self.shift) ** self.alpha / self.Hs + Hf
        return Kf.imag / np.abs(Kf) if relative else Kf.imag

    def violations(self, poles, c) -> list:
        """Intervals (scaled w) where Im K_fit < 0: eigenvalue crossings + grids."""
        w_lo, w_hi = 1e-3 * float(self.st.imag.min()), 1e3 * float(self.st.imag.max())
        roots = []
        if self.alpha == 1.0:
            roots = crossing_frequencies(*expand(poles, c), self.dt_scaled, w_hi)
        return violation_intervals(lambda w: self.imag(poles, c, w), poles, w_lo, w_hi, roots=roots)

    def worst_in(self, poles, c, lo, hi) -> float:
        """The scaled frequency of the most negative Im K_fit in [lo, hi]."""
        lo = max(lo, 1e-9 * hi)
        wg = np.logspace(np.log10(lo), np.log10(hi), 400)
        return float(wg[np.argmin(self.imag(poles, c, wg))])

    def targets(self, w_scaled, margin):
        """Lower bound of Im(Phi c) at scaled w: margin |K| w/(w + w_min)
        - Im K_inf (scaled); the margin vanishes like Im K as w -> 0."""
        Kex = self.source.axis(w_scaled * self.ws)
        Kinf = self.c_inf * (1j * w_scaled * self.ws + self.shift) ** self.alpha
        w_min = float(self.omega.min()) / self.ws
        return (margin * np.abs(Kex) * w_scaled / (w_scaled + w_min) - Kinf.imag) / self.Hs

    # --------------------------------------------------------------- result
    def result(self, best: Candidate, method, weight, spring, horizon, stability_margin, h=None) -> RationalFit:
        """The candidate in physical units, with its report."""
        poles, c, ws, Hs = best.poles, best.c, self.ws, self.Hs
        pf, rf = expand(poles, c)
        poles_phys = pf * ws
        res_phys = rf * ws * Hs
        P, Q = pole_residue_to_rational(pf, rf)
        M = len(Q) - 1
        P = P * Hs / ws ** np.arange(M)
        Q = Q / ws ** np.arange(M + 1)
        wg = np.logspace(np.log10(self.omega.min()) - 3, np.log10(self.omega.max()) + 3, 4000) / ws
        report = FitReport(
            weight=weight, spring=spring, horizon=horizon,
            omega_min=float(self.omega.min()), omega_max=float(self.omega.max()), n_points=int(self.omega.size),
            iterations=int(best.info["iterations"]),
            iteration_condition_number=float(best.info["condition_number"]),
            fit_error_before_passivity=best.err_before, impulse_error=best.impulse_error,
            step_error=best.step_error,
            stability_margin=float(np.min(-poles_phys.real / np.abs(poles_phys))),
            stability_margin_required=stability_margin, poles_moved_for_stability=best.n_moved,
            passivity_violations_found=best.violations_found, passivity_points_enforced=best.points_enforced,
            passivity_poles_added=best.poles_added, passivity_perturbation=best.perturbation,
            passivity_margin=float(np.min(self.imag(poles, c, wg, relative=True))),
            static_error=float(abs(np.sum(-res_phys / poles_phys).real - self.K0_rational) / max(abs(self.K0), 1.0)),
            h=h,
        )
        return RationalFit(P=P, Q=Q, c_inf=self.c_inf, alpha=self.alpha, model=self.model, dof=self.dof,
                           omega=self.omega, fit_error=best.err, condition_number=float(best.cond),
                           method=method, pole_residue=(poles_phys, res_phys), report=report.as_dict(),
                           shift=self.shift)
