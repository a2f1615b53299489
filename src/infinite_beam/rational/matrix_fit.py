"""Matrix rational fits of the semi-infinite beam's end stiffness S(s) (2 x 2,
symmetric), with common poles (docs/end.md).

S ~ S_inf(s) + sum_k R_k / (s - p_k):

* Timoshenko: S_inf = s D + E, D the end dashpots and E the constant
  high-frequency coupling (``end_asymptote``);
* Euler-Bernoulli: S_inf = c o (s + a)^alpha entrywise, the fractional
  asymptote with exponents [[3/2, 1], [1, 1/2]], tempered with a = omega~1
  for b > 0 (b = 0: exact, no rational part).

The three independent entries (11, 12, 22) are fitted by relaxed vector
fitting with one set of poles; each carries the weight of its effect on the
end compliance Y = (S + K_s)^-1 (|Y e_i| |Y e_j| on s = 1/horizon + i w).
Guarantees, as for the point fits: S_fit(0) = S(0) exactly; poles with
Re p <= -margin |p|; passivity -- Im S_fit(i w) positive semidefinite for all
w > 0 -- checked by the p x p eigenvalue crossings (dashpot asymptote) and
grids of its smallest eigenvalue, and enforced by the smallest weighted change
of the residues (linearised at the eigenvector of each violation, repeated
until none is left). The order is chosen by the search of ``search`` for a
bound on the impulse and step errors: the relative L2 errors of the
exp(-t/horizon)-weighted impulse and step responses of each entry of Y (w and
phi under a force and under a moment), the largest of them.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..beam import Beam
from ..blas_threads import one_blas_thread
from ..checks import check_model, check_real
from ..end_stiffness import check_side, end_asymptote, end_stiffness_laplace
from ..exceptions import FitError, ParameterError
from ..fit_options import END_FIT_DEFAULTS as _D
from ..fit_options import FitOptions
from .basis import expand, initial_poles, n_coefficients, real_basis
from .grids import fit_grid, line_quadrature
from .metrics import line_errors
from .model import PoleResidue
from .passivity import constrained_lsq, crossing_frequencies, hermitian_imag_min, violation_intervals
from .problem import FitProblemBase
from .search import _asymptote_shift, _line_and_step, _search
from .vector_fitting import weighted_system

__all__ = ["EndFit", "fit_end_stiffness", "fit_matrix_stiffness", "MatrixStiffness", "ENTRIES", "band_edge_weight",
           "band_edge_poles"]

#: the independent entries of a symmetric 2 x 2 stiffness, in the coefficient order
ENTRIES = ((0, 0), (0, 1), (1, 1))

#: a band edge's weight reaches this relative distance |w / w_e - 1| (``band_edge_weight``)
BAND_EDGE_WIDTH = 1e-3
#: starting pole pairs placed toward each band edge, at these relative distances (``band_edge_poles``)
BAND_EDGE_POLE_DISTANCES = np.logspace(-6.5, -2.0, 6)


#: Im S_fit counts as indefinite below -PASSIVITY_RTOL |S_fit|: the exact Im S is singular wherever one
#: end mode does not radiate, so rounding alone gives eigenvalues of -1e-17 |S| there
PASSIVITY_RTOL = 1e-12


def _imag_min_tol(S) -> np.ndarray:
    """The smallest eigenvalue of Im S (symmetric S), plus PASSIVITY_RTOL |S|."""
    return np.linalg.eigvalsh(S.imag)[:, 0] + PASSIVITY_RTOL * np.linalg.norm(S, axis=(1, 2), ord=2)


def _sym(cols) -> np.ndarray:
    """(..., 3) entries -> (..., 2, 2) symmetric matrices."""
    cols = np.asarray(cols)
    out = np.empty(cols.shape[:-1] + (2, 2), dtype=cols.dtype)
    out[..., 0, 0], out[..., 1, 1] = cols[..., 0], cols[..., 2]
    out[..., 0, 1] = out[..., 1, 0] = cols[..., 1]
    return out


@dataclass(frozen=True)
class EndFit:
    """A fitted end stiffness S_fit(s) = S_inf(s) + rational(s) (module docstring).

    ``rational`` holds all poles [1/s] and the residue matrices (n, 2, 2);
    ``D`` [N s/m, N s/rad; N s, N m s/rad] and ``E`` (Timoshenko) or ``c``,
    ``alpha`` and ``shift`` [1/s] (Euler-Bernoulli) the asymptote; ``beam``
    the beam it fits; ``springs``
    and ``h`` what the fit was made for; ``report`` its diagnostics."""

    beam: Beam
    model: str
    side: str
    D: np.ndarray
    E: np.ndarray
    c: np.ndarray
    alpha: np.ndarray
    shift: float
    rational: PoleResidue
    omega: np.ndarray = field(repr=False)
    springs: tuple = (0.0, 0.0)
    h: float | None = None
    report: dict = field(default_factory=dict, repr=False)
    #: the discrete supports of a periodic end (``track.periodic``; None: the beam's own bed)
    supports: object = None

    @property
    def order(self) -> int:
        """M: the number of poles."""
        return int(self.rational.poles.size)

    def asymptote(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=complex)
        if self.model == "timoshenko":
            return s[..., None, None] * self.D + self.E
        return self.c * (s[..., None, None] + self.shift) ** self.alpha

    def stiffness_laplace(self, s) -> np.ndarray:
        """S_fit at complex s [1/s]: shape s.shape + (2, 2)."""
        s = np.asarray(s, dtype=complex)
        return self.asymptote(s) + (self.rational(s) if self.order else 0.0)

    def stiffness(self, omega) -> np.ndarray:
        return self.stiffness_laplace(1j * np.asarray(omega, dtype=float))

    def mirrored(self) -> "EndFit":
        """The same fit for the other side: S_left = P S_right P, P = diag(1, -1)
        (the coupling terms change sign; exact, so one fit serves both ends)."""
        P = np.diag([1.0, -1.0])
        rational = PoleResidue.of(self.rational.poles, P @ self.rational.residues @ P)
        return dataclasses.replace(self, side="left" if self.side == "right" else "right", E=P @ self.E @ P,
                                   c=P @ self.c @ P, rational=rational)

    def check(self, *, n_grid: int = 20000) -> dict:
        """Stability margin min(-Re p/|p|), the smallest eigenvalue of
        Im S_fit(i w) relative to |S_fit| on a grid 3 decades beyond the fit
        range, the violation intervals (crossings + grids) and ``passive``."""
        p = self.rational.poles
        stab = float(np.min(-p.real / np.abs(p))) if p.size else 1.0
        lo, hi = float(self.omega.min()) * 1e-3, float(self.omega.max()) * 1e3
        wg = np.logspace(np.log10(lo), np.log10(hi), n_grid)
        Sg = self.stiffness(wg)
        rel = hermitian_imag_min(Sg) / np.linalg.norm(Sg, axis=(1, 2), ord=2)
        roots = crossing_frequencies(p, self.rational.residues, self.D, hi) if self.model == "timoshenko" else []
        ints = violation_intervals(lambda w: _imag_min_tol(self.stiffness(w)), p, lo, hi, roots=roots, n_grid=n_grid)
        return {"stability_margin": stab, "passivity_margin": float(rel.min()), "violations": ints,
                "passive": bool(stab > 0 and not ints and rel.min() >= -PASSIVITY_RTOL)}


@dataclass(frozen=True)
class MatrixStiffness:
    """A symmetric 2 x 2 stiffness to fit, as the fit sees it: its values at any
    complex s (``laplace``: s -> (..., 2, 2) [N/m, N/rad; N, N m/rad]), its
    high-frequency asymptote S_inf (``model`` "timoshenko": s D + E, a dashpot;
    "euler-bernoulli": c o (s + shift)^alpha entrywise) and the cut-off ``cutoff``
    [rad/s] below which it does not radiate (the fit's grid crowds there; None:
    none). ``end_data`` gives the semi-infinite beam's end; any other computed or
    measured stiffness with the same kind of asymptote fits the same way. ``on_axis``: known on
    the frequency axis only (a table, ``end_table``): ``laplace`` takes s = i w, and the fit is
    weighted and measures its impulse and step errors on the axis (sigma = 0, without w = 0).
    ``band_edges`` [rad/s]: square-root branch points on the axis, where a lossless wave's band ends
    (the sleepered track's pinned-pinned frequencies, ``track.periodic.pinned_pinned_frequencies``):
    the fit weighs the data near each as the reflection of an end is sensitive to its error there
    (``band_edge_weight``) and starts with poles placed toward it (``band_edge_poles``)."""

    laplace: object
    model: str
    D: np.ndarray
    E: np.ndarray
    c: np.ndarray
    alpha: np.ndarray
    shift: float = 0.0
    cutoff: float | None = None
    on_axis: bool = False
    band_edges: tuple = ()

    def s_inf(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=complex)
        if self.model == "timoshenko":
            return s[..., None, None] * self.D + self.E
        return self.c * (s[..., None, None] + self.shift) ** self.alpha


def band_edge_weight(omega, edges) -> np.ndarray:
    """The factor on the fit's weights at omega [rad/s] near square-root branch points on the axis
    ``edges`` [rad/s]: max(1, (BAND_EDGE_WIDTH / |w / w_e - 1|)^(1/2)). Near a band edge the incident
    and the reflected wave approach each other as |w - w_e|^(1/2), so an end reflects its stiffness
    error divided by that: the weight makes the fit's least squares the reflection's (docs/end.md)."""
    omega = np.asarray(omega, dtype=float)
    fac = np.ones_like(omega)
    for we in edges:
        d = np.maximum(np.abs(omega / we - 1.0), 1e-15)
        fac = np.maximum(fac, np.sqrt(BAND_EDGE_WIDTH / d))
    return fac


def band_edge_poles(M: int, w_lo: float, w_hi: float, edges) -> np.ndarray:
    """M starting poles (scaled): for each band edge w_e (scaled) the pairs w_e (i - d), d in
    BAND_EDGE_POLE_DISTANCES — geometrically toward the branch point, as a rational approximation of a
    square root needs them ("lightning" placement: relocation from log-spaced poles does not find
    them) — and ``initial_poles`` for the rest; ``initial_poles`` alone if the edges would take more
    than half of them."""
    seeds = [we * (1j - d) for we in edges for d in BAND_EDGE_POLE_DISTANCES]
    if not seeds or 4 * len(seeds) > M:
        return initial_poles(M, w_lo, w_hi)
    return np.concatenate([initial_poles(M - 2 * len(seeds), w_lo, w_hi), np.array(seeds)])


def end_data(beam: Beam, model: str, side: str, shift: float) -> MatrixStiffness:
    """The semi-infinite beam's end stiffness (``end_stiffness``) as fit data."""
    asym = end_asymptote(beam, model=model, side=side)
    zero = np.zeros((2, 2))
    if model == "timoshenko":
        D, E, c, alpha = asym["D"], asym["E"], zero, np.ones((2, 2))
    else:
        D, E, c, alpha = zero, zero, asym["c"], asym["alpha"]
    return MatrixStiffness(laplace=lambda s: end_stiffness_laplace(beam, s, model=model, side=side), model=model,
                           D=D, E=E, c=c, alpha=alpha, shift=shift, cutoff=beam.omega1 if beam.b > 0 else None)


class _EndFitProblem(FitProblemBase):
    """Data, weights and scaling of one fit of a ``MatrixStiffness``; the interface ``search._search`` uses."""

    def __init__(self, data: MatrixStiffness, omega, springs, sigma):
        self.data, self.model, self.omega, self.shift = data, data.model, omega, data.shift
        self.Ks = np.diag(springs)
        self.D, self.E, self.c, self.alpha = data.D, data.E, data.c, data.alpha
        S = data.laplace(1j * omega)
        H = self._cols(S - self.s_inf(1j * omega))
        self.H0 = self._cols(data.laplace(np.array([0j]))[0].real - self.s_inf(np.array([0j]))[0].real)
        self.ws = float(omega.max()) / 10 if self.model == "timoshenko" else float(np.sqrt(omega.min() * omega.max()))
        self.Hs = np.max(np.abs(H), axis=0)
        self.st = 1j * omega / self.ws
        self.Ht = H / self.Hs
        self.H0t = self.H0 / self.Hs
        # weights: the effect of each entry on the end compliance, sqrt(grid interval) (Parseval)
        sigma = 0.0 if data.on_axis else sigma
        Y = np.linalg.inv((S if data.on_axis else data.laplace(sigma + 1j * omega)) + self.Ks)
        col = np.linalg.norm(Y, axis=1)  # |Y e_i|
        wts = np.stack([col[:, i] * col[:, j] for i, j in ENTRIES], axis=1) * self.Hs
        wts[:, 1] *= np.sqrt(2.0)  # the off-diagonal entry appears twice
        wts *= (np.sqrt(np.gradient(omega)) * band_edge_weight(omega, data.band_edges))[:, None]
        self.wt = wts / np.max(wts)
        self.ref_norm = float(np.linalg.norm(self.wt * np.abs(H) / self.Hs))
        wl, self.q_line = line_quadrature(omega)
        if data.on_axis:  # (the step error's 1/|s| is infinite at s = 0)
            wl, self.q_line = wl[1:], self.q_line[1:]
        self.s_line = sigma + 1j * wl
        self.Y_line = np.linalg.inv(data.laplace(self.s_line) + self.Ks)
        self.Sinf_line = self.s_inf(self.s_line)
        self.S_norm = np.linalg.norm(S, axis=(1, 2), ord=2)

    @staticmethod
    def _cols(M):
        return np.stack([M[..., i, j] for i, j in ENTRIES], axis=-1)

    def s_inf(self, s):
        return self.data.s_inf(s)

    def _s_fit(self, poles, c, s):
        """S_fit at s (physical) from scaled poles and coefficients."""
        return self.s_inf(s) + _sym((real_basis(np.asarray(s) / self.ws, poles) @ c) * self.Hs)

    # -------------------------------------------------------------- errors
    def line_errors(self, cand) -> tuple:
        """The impulse and step errors of the compliance, the largest over its entries."""
        Y_fit = np.linalg.inv(self._s_fit(cand.poles, cand.c, self.s_line) + self.Ks)
        return line_errors(self.q_line, self.s_line, self.Y_line, Y_fit=Y_fit)

    # ----------------------------------------------------------- candidates
    def fit(self, M, method, n_iter, stability_margin, static):
        if method != "vf":
            raise ParameterError(f"the end fit uses vector fitting (method 'vf'); received {method!r}")

        poles, info = self.relocate(M, n_iter, stability_margin, static)
        return self.candidate(poles, info, M, stability_margin, static)

    # ------------------------------------------------------------ passivity
    def _imag(self, poles, c, w_scaled):
        """Im S_fit(i w) (physical), w scaled: shape (n, 2, 2)."""
        return self._s_fit(poles, c, 1j * np.asarray(w_scaled) * self.ws).imag

    def _imag_min(self, poles, c, w_scaled):
        """The smallest eigenvalue of Im S_fit(i w) (its Hermitian part), with
        the rounding tolerance of PASSIVITY_RTOL."""
        return _imag_min_tol(self._s_fit(poles, c, 1j * np.asarray(w_scaled) * self.ws))

    def violations(self, poles, c) -> list:
        w_lo, w_hi = 1e-3 * float(self.st.imag.min()), 1e3 * float(self.st.imag.max())
        roots = []
        if self.model == "timoshenko":
            pf, rf = expand(poles, c)  # rf: (n, 3) scaled coefficients of the entries
            R = _sym(rf * self.Hs * self.ws)
            roots = [x / self.ws for x in crossing_frequencies(pf * self.ws, R, self.D, w_hi * self.ws)]
        return violation_intervals(lambda w: self._imag_min(poles, c, w), poles, w_lo, w_hi, roots=roots)

    def _target(self, w_scaled, margin):
        """The passivity target for v^T Im S_fit v (|v| = 1) at scaled w.

        The exact Im S is singular wherever only one end mode radiates
        (Timoshenko below omega~2, Euler-Bernoulli at every frequency) and zero
        below omega~1, so the fit is asked for a little more loss than the exact
        end: margin |S| w/(w + w_min) in the fit range, falling like (w_max / w)^3
        above it, where the rational part decays and the asymptote alone cannot
        give it."""
        S_ex = self.data.laplace(1j * w_scaled * self.ws)
        w_min, w_max = float(self.omega.min()) / self.ws, float(self.omega.max()) / self.ws
        return (margin * np.linalg.norm(S_ex, axis=(1, 2), ord=2) * w_scaled / (w_scaled + w_min)
                * np.minimum(1.0, (w_max / w_scaled) ** 3))

    def _rows(self, poles, w_scaled, v, target):
        """Constraint rows G c >= g for v^T Im S_fit(i w) v >= target (one per w)."""
        Phi = real_basis(1j * w_scaled, poles).imag
        wts = np.stack([v[:, 0] ** 2, 2 * v[:, 0] * v[:, 1], v[:, 1] ** 2], axis=1) * self.Hs
        G = np.concatenate([wts[:, j:j + 1] * Phi for j in range(3)], axis=1)
        Sinf_im = self.s_inf(1j * w_scaled * self.ws).imag
        return G, target - np.einsum("ni,nij,nj->n", v, Sinf_im, v)

    def _stacked_system(self, poles, static):
        """The three entries' weighted least squares as one block system, and
        the static-consistency rows."""
        N = n_coefficients(poles)
        blocks = [weighted_system(self.st, self.Ht[:, j], self.wt[:, j], poles) for j in range(3)]
        As = np.zeros((sum(b[0].shape[0] for b in blocks), 3 * N))
        r = 0
        for j, (A_j, _, _) in enumerate(blocks):
            As[r:r + A_j.shape[0], j * N:(j + 1) * N] = A_j
            r += A_j.shape[0]
        bb = np.concatenate([b[1] for b in blocks])
        scale = np.concatenate([b[2] for b in blocks])
        if not static:
            return As, bb, scale, None, None
        b0 = real_basis(np.array([0j]), poles)[0].real
        return As, bb, scale, np.kron(np.eye(3), b0), self.H0 / self.Hs

    def starting_poles(self, M):
        """Log-spaced starting poles, and pairs placed toward each band edge (``band_edge_poles``)."""
        return band_edge_poles(M, float(self.st.imag.min()), float(self.st.imag.max()),
                               np.asarray(self.data.band_edges, dtype=float) / self.ws)

    def _base_points(self):
        pts = np.logspace(np.log10(self.st.imag.min()) - 3, np.log10(self.st.imag.max()) + 3, 600)
        # the cut-off, where Im S = 0 below, and the band edges: poles crowd these branch points
        edges = ([self.data.cutoff] if self.data.cutoff is not None else []) + list(self.data.band_edges)
        offs = np.logspace(-7, np.log10(0.95), 150)
        for w1 in np.asarray(edges, dtype=float) / self.ws:
            pts = np.unique(np.concatenate([pts, w1 * (1 - offs), w1 * (1 + offs)]))
        return pts

    def enforce(self, cand, margin):
        """The candidate with its residues perturbed (QP, poles fixed, all entries
        at once) until no violation is left: a cutting-plane method. Rows v^T Im S_fit v >= target
        start with v = e1, e2 on a base grid; each round adds, at every point
        (base grid and the worst points of each violating interval) where the
        smallest eigenvalue misses the target, the row of its eigenvector."""
        poles, c0 = cand.poles, cand.c
        ints = self.violations(poles, c0)
        cand = dataclasses.replace(cand, violations_found=len(ints))
        if not ints:
            return cand
        As, bb, scale, eq_rows, eq_rhs = self._stacked_system(poles, cand.static)
        N = n_coefficients(poles)
        base = self._base_points()
        tb = self._target(base, margin)
        G, g = zip(*(self._rows(poles, base, np.tile(e, (base.size, 1)), tb) for e in np.eye(2)))
        G, g = list(G), list(g)
        c, n_pts, qp_cache = c0, 0, {}
        for _ in range(30):
            extra = []
            for lo, hi in ints:  # the worst point of each interval and its neighbourhood
                wg = np.logspace(np.log10(max(lo, 1e-9 * hi)), np.log10(hi), 400)
                k = int(np.argmin(self._imag_min(poles, c, wg)))
                extra += [float(x) for x in wg[max(k - 8, 0):k + 9:4]]
            pts = np.concatenate([base, extra])
            target = self._target(pts, margin)
            lam, vecs = np.linalg.eigh(self._imag(poles, c, pts))
            bad = lam[:, 0] < target * (1 - 1e-9)
            if not bad.any() and not ints:
                break
            n_pts += int(bad.sum())
            G_new, g_new = self._rows(poles, pts[bad], vecs[bad, :, 0], target[bad])
            G.append(G_new)
            g.append(g_new)
            x = constrained_lsq(As, bb, scale, c.T.ravel(), eq_rows, eq_rhs, np.concatenate(G), np.concatenate(g),
                                cache=qp_cache)
            c = x.reshape(3, N).T
            ints = self.violations(poles, c)
        H0, H1 = real_basis(self.st, poles) @ c0, real_basis(self.st, poles) @ c
        return dataclasses.replace(
            cand, c=c, err=self.error(poles, c), points_enforced=n_pts, violations_left=len(ints),
            perturbation=float(np.linalg.norm(self.wt * (H1 - H0)) / np.linalg.norm(self.wt * H0)))

    # --------------------------------------------------------------- result
    def result(self, best, springs, h, horizon, beam, side) -> EndFit:
        pf, rf = expand(best.poles, best.c)
        rational = PoleResidue.of(pf * self.ws, _sym(rf * self.Hs * self.ws))
        report = {"impulse_error": best.impulse_error, "step_error": best.step_error, "fit_error": best.err,
                  "fit_error_before_passivity": best.err_before, "order": int(pf.size),
                  "passivity_violations_found": best.violations_found,
                  "passivity_violations_left": best.violations_left,
                  "passivity_perturbation": best.perturbation, "horizon": horizon,
                  "omega_min": float(self.omega.min()), "omega_max": float(self.omega.max())}
        return EndFit(beam=beam, model=self.model, side=side, D=self.D, E=self.E, c=self.c, alpha=self.alpha,
                      shift=self.shift, rational=rational, omega=self.omega, springs=tuple(springs), h=h,
                      report=report)


def fit_end_stiffness(beam: Beam, *, model: str = "timoshenko", side: str = "right", order=_D.order,
                      tol: float = _D.tol, max_order: int = _D.max_order, springs=(0.0, 0.0),
                      horizon: float = _D.horizon, h: float | None = None, static: bool = _D.static,
                      passive: bool = _D.passive, stability_margin: float = _D.stability_margin,
                      passivity_margin: float = _D.passivity_margin, n_iter: int = _D.n_iter) -> EndFit:
    """Stable, passive, statically exact fit of the 2 x 2 end stiffness.

    Options as ``fit_stiffness`` (SI units): ``order`` (int in [1, 60] or
    "auto": the smallest M whose matrix impulse and step errors meet ``tol``),
    ``springs`` = (k [N/m], k_phi [N m/rad]) the end springs the fit is
    weighted for, ``horizon`` [s], ``h`` [s] (the grid ends at pi/h below
    10 omega~2), the guarantees and margins; defaults ``fit_options.END_FIT_DEFAULTS``
    (its passivity margin 1e-8, against 1e-6 for the point fits, and why).
    Euler-Bernoulli with b = 0 has no rational part (the asymptote is exact).

    Warns (RuntimeWarning) if ``order="auto"`` cannot meet ``tol`` or
    passivity cannot be enforced.
    """
    model, side = check_model(model), check_side(side)
    springs = (check_real("end spring k", springs[0], "N/m", low=0.0),
               check_real("end spring k_phi", springs[1], "N m/rad", low=0.0))
    st = FitOptions(method="vf", order=order, tol=tol, max_order=max_order, horizon=horizon, passive=passive,
                    static=static, stability_margin=stability_margin, passivity_margin=passivity_margin,
                    n_iter=n_iter).checked()
    _, h, h_cut = _line_and_step(beam, horizon, h, None)
    shift = _asymptote_shift(beam, model, None)
    omega = fit_grid(beam, model=model, h=h, horizon=horizon, shift=shift, tol=st.tol)
    if model == "euler-bernoulli" and beam.b == 0:
        asym = end_asymptote(beam, model=model, side=side)
        empty = PoleResidue.of(np.zeros(0), np.zeros((0, 2, 2)))
        return EndFit(beam=beam, model=model, side=side, D=np.zeros((2, 2)), E=np.zeros((2, 2)), c=asym["c"],
                      alpha=asym["alpha"], shift=0.0, rational=empty, omega=omega, springs=springs, h=h_cut,
                      report={"impulse_error": 0.0, "step_error": 0.0, "note": "b = 0: S = S_inf exactly"})
    return fit_matrix_stiffness(end_data(beam, model, side, shift), omega, st, beam=beam, side=side,
                                springs=springs, h=h_cut, what="end fit")


def fit_matrix_stiffness(data: MatrixStiffness, omega, st: FitOptions, *, beam: Beam, side: str, springs, h,
                         what: str, report_extra=None, **fields) -> EndFit:
    """The passive, statically exact fit of any ``MatrixStiffness`` on the grid omega [rad/s] with the
    checked options ``st`` (``fit_end_stiffness`` for the semi-infinite beam; ``track.periodic`` for the
    sleepered rail), weighted on the line s = 1/horizon + i omega: the order search, the warnings (named
    by ``what``) and the ``EndFit`` (``beam``, ``side``, ``springs``, ``h``, further ``fields`` and
    ``report_extra`` entries recorded on it)."""
    with one_blas_thread():
        problem = _EndFitProblem(data, omega, springs, 1.0 / st.horizon)
        best = _search(problem, st)
    if best is None:
        raise FitError(f"no {what} could be built: the poles collapsed at every order; give `order` explicitly")
    if st.order == "auto" and best.response_error > st.tol:
        warnings.warn(f"{what}: impulse/step error {best.impulse_error:.3g}/{best.step_error:.3g} does not meet "
                      f"tol = {st.tol:g} up to "
                      f"order {st.max_order} (best: M = {best.M})", RuntimeWarning, stacklevel=3)
    if st.passive and best.violations_left:
        warnings.warn(f"{what}: passivity could not be enforced ({best.violations_left} interval(s) left)",
                      RuntimeWarning, stacklevel=3)
    fit = problem.result(best, springs, h, st.horizon, beam, side)
    return dataclasses.replace(fit, report={**fit.report, **(report_extra or {})}, **fields)
