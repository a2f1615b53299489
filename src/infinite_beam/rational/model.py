"""The rational model of a boundary stiffness and its conversions.

A fit is K(s) ~ K_inf(s) + P(s)/Q(s): the high-frequency asymptote
K_inf = c_inf (s + shift)^alpha (docs/theory.md, "asymptotes") plus a strictly
proper rational remainder, held as coefficients P, Q (lowest power first,
Q0 = 1) and, when the fitting method produced them, as poles and residues.
The pole/residue form is matrix-valued from the start (``PoleResidue``:
residues of shape (n_poles, p, p), common poles), so a coupled p x p port is
the same code as the scalar one (p = 1).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .forms import StateSpace, rational_to_pole_residue
from .passivity import crossing_frequencies, violation_intervals

__all__ = ["RationalFit", "PoleResidue", "FitReport"]


@dataclass(frozen=True)
class PoleResidue:
    """H(s) = D s + sum_k R_k / (s - p_k), matrix-valued with common poles.

    Attributes
    ----------
    poles : complex ndarray, shape (n,)
        All poles [1/s] (conjugate pairs both listed).
    residues : complex ndarray, shape (n, p, p)
        Residue matrices (a scalar response: shape (n, 1, 1)).
    D : ndarray, shape (p, p)
        Coefficient of the proper dashpot term D s (zero if absent).
    """

    poles: np.ndarray
    residues: np.ndarray
    D: np.ndarray

    @classmethod
    def of(cls, poles, residues, D=None) -> "PoleResidue":
        """From scalar residues (n,) or matrices (n, p, p); D scalar or (p, p)."""
        poles = np.asarray(poles, dtype=complex).reshape(-1)
        res = np.asarray(residues, dtype=complex)
        if res.ndim == 1:
            res = res[:, None, None]
        p = res.shape[1] if res.ndim == 3 else 1
        D = np.zeros((p, p)) if D is None else np.asarray(D, dtype=float) * np.ones((p, p))
        return cls(poles=poles, residues=res.reshape(poles.size, p, p), D=D)

    @property
    def size(self) -> int:
        """p: the number of port quantities."""
        return self.D.shape[0]

    def __call__(self, s) -> np.ndarray:
        """H at complex s [1/s]: shape s.shape + (p, p)."""
        s = np.asarray(s, dtype=complex)
        out = s[..., None, None] * self.D
        for p, R in zip(self.poles, self.residues):
            out = out + R / (s[..., None, None] - p)
        return out

    def state_space(self) -> StateSpace:
        """Real modal realisation of the rational part (D s excluded)."""
        return StateSpace.from_pole_residue(self.poles, self.residues)

    def crossings(self, w_max: float) -> list:
        """Frequencies in (0, w_max) where an eigenvalue of the Hermitian part
        of Im H(i w) changes sign (``passivity.crossing_frequencies``)."""
        return crossing_frequencies(self.poles, self.residues, self.D, w_max)


@dataclass(frozen=True)
class FitReport:
    """Diagnostics of a fit (``RationalFit.report`` holds ``as_dict()``)."""

    weight: str
    spring: float
    horizon: float
    omega_min: float
    omega_max: float
    n_points: int
    iterations: int
    iteration_condition_number: float
    fit_error_before_passivity: float
    impulse_error: float
    step_error: float
    stability_margin: float
    stability_margin_required: float
    poles_moved_for_stability: int
    passivity_violations_found: int
    passivity_points_enforced: int
    passivity_poles_added: int
    passivity_perturbation: float
    passivity_margin: float
    static_error: float
    h: float | None = None  # the time step the grid was cut for (pi/h below 10 omega~2), else None

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class RationalFit:
    """A rational approximation K(s) ~ K_inf(s) + P(s)/Q(s).

    Attributes
    ----------
    P : ndarray, shape (M,)
        Numerator coefficients, lowest power first (P0 .. P_{M-1}); P_k in
        [N/m s^k] for the force DOF. (For pole/residue fits derived from the
        poles and residues, which are then used for evaluation.)
    Q : ndarray, shape (M + 1,)
        Denominator coefficients, lowest power first, Q[0] = 1; Q_k in [s^k].
    c_inf, alpha : float
        High-frequency part K_inf(s) = c_inf (s + shift)^alpha.
    model, dof : str
    omega : ndarray, shape (n,)
        Fit grid [rad/s].
    fit_error : float
        Relative RMS error of the fitted low-frequency part on the grid,
        ||(K - K_inf) - P/Q||_2 / ||K - K_inf||_2 [-].
    condition_number : float
        2-norm condition number of the scaled least-squares matrix.
    method : str
        "paper" (Levy), "vf" (relaxed vector fitting) or "sk"
        (Sanathanan-Koerner).
    pole_residue : (poles, residues) or None
        All poles [1/s] and residues of P/Q, when the fit produced them.
    report : dict
        Diagnostics: grid, weighting, stability and passivity margins,
        enforcement, condition numbers.
    shift : float
        a [1/s] of the tempered asymptote c (s + a)^alpha (Euler-Bernoulli
        with b > 0; 0 otherwise).
    """

    P: np.ndarray
    Q: np.ndarray
    c_inf: float
    alpha: float
    model: str
    dof: str
    omega: np.ndarray = field(repr=False)
    fit_error: float
    condition_number: float
    method: str = "paper"
    pole_residue: tuple | None = field(default=None, repr=False)
    report: dict = field(default_factory=dict, repr=False)
    shift: float = 0.0

    @property
    def order(self) -> int:
        """Rational degree M."""
        return len(self.Q) - 1

    @property
    def springs(self) -> tuple | None:
        """What the fit was made for: (k,), the support spring its weights were made
        for [N/m] or [N m/rad]; None for a fit that does not depend on one (the
        paper's). The ends' ``EndFit.springs`` is (k, k_phi); ``ports.common``
        reads both."""
        k = self.report.get("spring")
        return None if k is None else (float(k),)

    @property
    def h(self) -> float | None:
        """What the fit was made for: the step [s] its grid was cut for (pi/h below
        10 omega~2), or None (the fit serves any step)."""
        h = self.report.get("h")
        return None if h is None else float(h)

    @property
    def poles(self) -> np.ndarray:
        """Poles of P/Q (roots of Q) [1/s], sorted by imaginary part."""
        if self.pole_residue is not None:
            r = np.asarray(self.pole_residue[0])
        else:
            r = np.polynomial.polynomial.polyroots(self.Q)
        return r[np.lexsort((r.real, r.imag))]

    @property
    def is_stable(self) -> bool:
        """True if every pole has a negative real part."""
        return bool(np.all(self.poles.real < 0))

    def rational(self, s) -> np.ndarray:
        """P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        if self.pole_residue is not None:
            poles, res = self.pole_residue
            out = np.zeros(s.shape, dtype=complex)
            for p, r in zip(poles, res):
                out = out + r / (s - p)
            return out
        pv = np.polynomial.polynomial.polyval(s, self.P)
        qv = np.polynomial.polynomial.polyval(s, self.Q)
        return pv / qv

    def stiffness_laplace(self, s) -> np.ndarray:
        """The fitted stiffness K_inf(s) + P(s)/Q(s) for complex s [1/s]."""
        s = np.asarray(s, dtype=complex)
        return self.c_inf * (s + self.shift) ** self.alpha + self.rational(s)

    def stiffness(self, omega) -> np.ndarray:
        """The fitted stiffness on the frequency axis, omega [rad/s]."""
        return self.stiffness_laplace(1j * np.asarray(omega, dtype=float))

    def check(self, *, n_grid: int = 20000) -> dict:
        """Stability and passivity of the fitted stiffness, for any method.

        Returns
        -------
        dict
            ``stability_margin``: min(-Re p / |p|) over the poles (> 0:
            stable); ``passivity_margin``: min Im K_fit / |K_fit| on a
            logarithmic grid from 1e-3 to 1e3 times the fit grid's range (>= 0:
            passive there); ``violations``: intervals (rad/s) where
            Im K_fit < 0, from the imaginary-axis zeros of K_fit(s) - K_fit(-s)
            (an eigenvalue test; dashpot asymptote) and the grids of
            ``passivity.violation_intervals``; ``static_stiffness``: K_fit(0) (a negative value is
            a negative spring: K_fit(s)/s is then not positive real and a mass
            coupled to the port diverges); ``passive``: stable, no violation
            and K_fit(0) >= 0.
        """
        poles = self.poles
        stab = float(np.min(-poles.real / np.abs(poles))) if poles.size else 1.0
        lo, hi = float(self.omega.min()) * 1e-3, float(self.omega.max()) * 1e3
        wg = np.logspace(np.log10(lo), np.log10(hi), n_grid)
        Kg = self.stiffness(wg)
        rel = Kg.imag / np.abs(Kg)
        roots = []
        if self.alpha == 1.0 and self.order > 0:
            pf, rf = self.pole_residue if self.pole_residue is not None else \
                rational_to_pole_residue(self.P, self.Q)
            roots = crossing_frequencies(pf, rf, self.c_inf, hi)
        ints = violation_intervals(lambda w: self.stiffness(w).imag, poles, lo, hi, roots=roots, n_grid=n_grid)
        K0 = float(self.stiffness_laplace(np.array([0.0 + 0.0j]))[0].real)
        scale = float(np.max(np.abs(Kg)))
        return {"stability_margin": stab, "passivity_margin": float(rel.min()),
                "violations": ints, "static_stiffness": K0,
                "passive": bool(stab > 0 and not ints and rel.min() >= 0 and K0 >= -1e-12 * scale)}

    @property
    def diagnostics(self) -> "FitReport | None":
        """The typed report of a ``fit_stiffness`` fit (``report`` is its dict
        view); None for fits without one (the paper's, the exact b = 0 case)."""
        names = [f.name for f in dataclasses.fields(FitReport)]
        if not all(n in self.report for n in names if n != "h"):
            return None
        return FitReport(**{n: self.report.get(n) for n in names})

    def state_space(self) -> StateSpace:
        """The real modal realisation of P/Q: from the poles and residues when
        the fit has them, else from the roots of Q."""
        if self.pole_residue is not None:
            return StateSpace.from_pole_residue(*self.pole_residue)
        return StateSpace.from_rational(self.P, self.Q)

    def as_dict(self) -> dict:
        """JSON-friendly summary (coefficients lowest power first)."""
        poles = self.poles
        return {
            "model": self.model,
            "dof": self.dof,
            "method": self.method,
            "order": self.order,
            "P": self.P.tolist(),
            "Q": self.Q.tolist(),
            "c_inf": self.c_inf,
            "alpha": self.alpha,
            "shift": self.shift,
            "poles": [[float(p.real), float(p.imag)] for p in poles],
            "fit_error": self.fit_error,
            "condition_number": self.condition_number,
            "stable": self.is_stable,
            **{k: v for k, v in self.report.items() if isinstance(v, (int, float, str, bool))},
        }
