"""The exact end stiffness of a semi-infinite discretely supported rail (docs/end.md,
"The periodic end").

A rail (Timoshenko or Euler-Bernoulli beam with no bed of its own) rests on supports at
spacing a (``DiscreteSupports``: per support a pad k_p + c_p s in series with the sleeper
mass and the ballast, m_s s^2 + k_b + c_b s, the pad's force on the rail

    k_sup(s) = (k_p + c_p s) Z_b / (k_p + c_p s + Z_b),   Z_b = m_s s^2 + k_b + c_b s).

The track is cut at distance ``offset`` before a support (default a / 2: mid-span) and
continues to infinity beyond the cut. A bay — cut to cut, the support inside — is two
rail pieces of lengths ``offset`` and a - ``offset`` joined at the support; each piece
enters by its exact dynamic stiffness (from the transfer matrix e^{A l} of the beam's
first-order equations, no mesh), the support's node is condensed out, and the bay's 4 x 4
stiffness gives the transfer matrix T of the state [w, phi, F, M] across a bay. Its
eigenvalues come in pairs lambda, 1/lambda (Floquet multipliers); the two waves with
|lambda| < 1 are the ones that decay away from the cut, and the end stiffness is

    S(s) = P_F P_w^-1,   [P_w; P_F] the states [w, phi; F, M] of those two waves at the cut.

Selection by |lambda| is the energy criterion in the damping limit: with any loss (c_p,
c_b > 0, or Re s > 0) no wave keeps |lambda| = 1, and a propagating wave that carries
energy away from the cut decays in the direction it travels; undamped and exactly on the
axis, |lambda| = 1 is ambiguous, so s = i omega is evaluated at i omega + 1e-9 omega
(the limit of light damping) when the supports have none.

F, M are the force and moment on the cut end (the work-conjugates of w, phi), as for the
uniform end (``end_stiffness``); the left end (the track continuing to x < 0) is the mirror
image, cut at ``offset`` before its first support on that side.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg

from ..beam import Beam
from ..checks import check_model, check_real
from ..end_stiffness import check_side, end_asymptote
from ..fit_options import PERIODIC_END_FIT_DEFAULTS as _D
from ..fit_options import PERIODIC_MAX_ORDER, periodic_end_fit_defaults
from ..exceptions import ParameterError
from ..stiffness import _as_s
from .supports import DiscreteSupports

__all__ = ["support_stiffness", "element_dynamic_stiffness", "bay_stiffness", "condense", "bloch_waves",
           "pinned_pinned_frequencies",
           "periodic_end_stiffness_laplace", "periodic_end_stiffness", "periodic_data", "fit_periodic_end"]


def support_stiffness(supports: DiscreteSupports, s) -> np.ndarray:
    """k_sup(s) [N/m]: the vertical force of one support on the rail per unit rail
    displacement (module docstring), shape s.shape."""
    s = _as_s(s)
    pad = supports.k_p + supports.c_p * s
    base = supports.m_s * s * s + supports.k_b + supports.c_b * s
    return pad * base / (pad + base)


def _first_order(beam: Beam, s, model: str) -> np.ndarray:
    """A(s) of y' = A y, shape s.shape + (4, 4): Timoshenko y = [w, phi, w', phi'], Euler-Bernoulli
    y = [w, w', w'', w'''] (the beam's own bed b + c s included)."""
    M_Tb = beam.b + beam.c * s + beam.rhoA * s * s
    A = np.zeros(s.shape + (4, 4), dtype=complex)
    if model == "euler-bernoulli":
        A[..., 0, 1] = A[..., 1, 2] = A[..., 2, 3] = 1.0
        A[..., 3, 0] = -M_Tb / beam.EI
        return A
    A[..., 0, 2] = A[..., 1, 3] = 1.0
    A[..., 2, 0] = M_Tb / beam.kGA
    A[..., 2, 3] = 1.0
    A[..., 3, 1] = (beam.kGA + beam.rhoI * s * s) / beam.EI
    A[..., 3, 2] = -beam.kGA / beam.EI
    return A


def element_dynamic_stiffness(beam: Beam, length: float, s, *, model: str = "timoshenko") -> np.ndarray:
    """The exact dynamic stiffness of a beam piece 0 <= x <= ``length`` [m]: [F0, M0, F1, M1] =
    K(s) [w0, phi0, w1, phi1] (end forces and moments on the piece), shape s.shape + (4, 4).
    From the transfer matrix T = e^{A l}: the end slopes follow from the end displacements,
    the forces from Q = kGA (w' - phi), M = EI phi' (Euler-Bernoulli: phi = w', M = EI w'',
    Q = -EI w'''). At s = 0 it is the finite element's stiffness (exact for the static beam)."""
    model = check_model(model)
    l = check_real("piece length", length, "m", low=0.0, low_open=True)
    s = _as_s(s)
    return _euler_bernoulli_piece(beam, l, s) if model == "euler-bernoulli" else _transfer_piece(beam, l, s, model)


def _transfer_piece(beam: Beam, l: float, s, model: str) -> np.ndarray:
    """``element_dynamic_stiffness`` from the transfer matrix e^{A l} (module docstring)."""
    T = scipy.linalg.expm(_first_order(beam, s, model) * l)
    T11, T12, T21, T22 = T[..., :2, :2], T[..., :2, 2:], T[..., 2:, :2], T[..., 2:, 2:]
    X = np.linalg.inv(T12)
    # the derivatives at both ends per unit end displacement: d0 = X (q1 - T11 q0), d1 = T21 q0 + T22 d0
    d0 = np.concatenate([-X @ T11, X], axis=-1)  # (..., 2, 4)
    d1 = np.concatenate([T21, np.zeros_like(T21)], axis=-1) + T22 @ d0
    q = np.eye(4)
    K = np.empty(s.shape + (4, 4), dtype=complex)
    if model == "euler-bernoulli":  # d = [w'', w''']: Q = -EI w''', M = EI w''
        K[..., 0, :] = beam.EI * d0[..., 1, :]
        K[..., 1, :] = -beam.EI * d0[..., 0, :]
        K[..., 2, :] = -beam.EI * d1[..., 1, :]
        K[..., 3, :] = beam.EI * d1[..., 0, :]
        return K
    # d = [w', phi']: F0 = -kGA (w'0 - phi0), M0 = -EI phi'0, F1 = kGA (w'1 - phi1), M1 = EI phi'1
    K[..., 0, :] = -beam.kGA * (d0[..., 0, :] - q[1])
    K[..., 1, :] = -beam.EI * d0[..., 1, :]
    K[..., 2, :] = beam.kGA * (d1[..., 0, :] - q[3])
    K[..., 3, :] = beam.EI * d1[..., 1, :]
    return K


def _euler_bernoulli_piece(beam: Beam, l: float, s) -> np.ndarray:
    """``element_dynamic_stiffness`` of an Euler-Bernoulli piece. Where the decaying roots mu1, mu2
    (``stiffness.decaying_roots``) give |mu| l > 1, from the bounded basis e^{-mu x}, e^{-mu (l - x)}
    (every entry at most 1: well conditioned at any frequency, where e^{A l} holds e^{|mu| l} and its
    T12 loses every digit above about 1e6 rad/s for a 0.3 m piece of the 60E1 rail); below, from
    e^{A l} (exact at s = 0, where the roots vanish)."""
    from ..stiffness import decaying_roots

    K = np.empty(s.shape + (4, 4), dtype=complex)
    _, mu1, mu2 = decaying_roots(beam, s, "euler-bernoulli")
    big = np.minimum(np.abs(mu1), np.abs(mu2)) * l > 1.0
    if not np.all(big):
        K[~big] = _transfer_piece(beam, l, s[~big], "euler-bernoulli")
    if np.any(big):
        mu = np.stack([mu1[big], mu2[big]], axis=-1)  # (n, 2)
        E = np.exp(-mu * l)
        one = np.ones_like(mu)
        # columns: A_j (e^{-mu_j x}) then B_j (e^{-mu_j (l - x)}); rows w0, phi0 = w'0, w1, phi1
        disp = np.concatenate([np.stack([one, -mu, E, -mu * E], axis=-2), np.stack([E, mu * E, one, mu], axis=-2)],
                              axis=-1)
        # F0 = EI w3(0), M0 = -EI w2(0), F1 = -EI w3(l), M1 = EI w2(l) (w2, w3: the 2nd, 3rd derivatives)
        m2, m3 = mu**2, mu**3
        force = beam.EI * np.concatenate([np.stack([-m3, -m2, m3 * E, m2 * E], axis=-2),
                                          np.stack([m3 * E, -m2 * E, -m3, m2], axis=-2)], axis=-1)
        K[big] = force @ np.linalg.inv(disp)
    return K


def bay_stiffness(beam: Beam, supports: DiscreteSupports, s, *, model: str = "timoshenko",
                  offset: float | None = None) -> np.ndarray:
    """The 4 x 4 dynamic stiffness of one bay, cut to cut ([w, phi] at its start and end), the
    support at ``offset`` [m] from the start (default a / 2), its node condensed out:
    shape s.shape + (4, 4)."""
    a = supports.spacing
    e = 0.5 * a if offset is None else check_real("cut offset", offset, "m", low=0.0, high=a)
    if not 0.0 < e < a:
        raise ParameterError(f"cut offset [m] must lie strictly between 0 and the spacing {a:g} m; received {e!r}")
    s = _as_s(s)
    K1 = element_dynamic_stiffness(beam, e, s, model=model)
    K2 = element_dynamic_stiffness(beam, a - e, s, model=model)
    K = np.zeros(s.shape + (6, 6), dtype=complex)
    K[..., :4, :4] += K1
    K[..., 2:, 2:] += K2
    K[..., 2, 2] += support_stiffness(supports, s)
    return condense(K, [0, 1, 4, 5])


def condense(D, keep) -> np.ndarray:
    """The dynamic stiffness D (..., n, n) condensed onto the DOFs ``keep`` (the others free of
    load: D_kk - D_kr D_rr^-1 D_rk), shape (..., len(keep), len(keep))."""
    keep = list(keep)
    rest = [i for i in range(D.shape[-1]) if i not in keep]
    Dkk, Dkr, Drk, Drr = (D[..., r, :][..., :, c] for r, c in ((keep, keep), (keep, rest), (rest, keep), (rest, rest)))
    return Dkk - Dkr @ np.linalg.solve(Drr, Drk)


def bloch_waves(Db) -> tuple:
    """The Bloch waves of a periodic structure whose cell has the 4 x 4 stiffness Db ([w, phi]
    at its left then right boundary): eigenvalues lambda (the state [w, phi, F, M] at a
    cell's right boundary = lambda x the left one's; F, M the forces on the left boundary's
    cut) and the states, sorted by |lambda| (the first two decay to the right), each
    normalised to w = 1. Shapes (..., 4) and (..., 4, 4)."""
    Db = np.asarray(Db)
    LL, LR, RL, RR = Db[..., :2, :2], Db[..., :2, 2:], Db[..., 2:, :2], Db[..., 2:, 2:]
    X = np.linalg.inv(LR)  # qR = X (pL - LL qL); pR = -(RL qL + RR qR)
    T = np.block([[-X @ LL, X], [-RL + RR @ X @ LL, -RR @ X]])
    lam, V = np.linalg.eig(T)
    order = np.argsort(np.abs(lam), axis=-1)
    lam = np.take_along_axis(lam, order, axis=-1)
    V = np.take_along_axis(V, order[..., None, :], axis=-1)
    return lam, V / V[..., :1, :]


def periodic_end_stiffness_laplace(beam: Beam, supports: DiscreteSupports, s, *, model: str = "timoshenko",
                                   side: str = "right", offset: float | None = None) -> np.ndarray:
    """S(s) [[N/m, N/rad], [N, N m/rad]] of the semi-infinite discretely supported rail cut at
    ``offset`` [m] before its first support (default mid-span), continuing to the right
    (``side="right"``: the track lies at x > 0 beyond the cut) or to the left: shape
    s.shape + (2, 2), for Re s >= 0 (module docstring). ``beam`` is the rail (its own bed b,
    c, normally zero, is kept)."""
    if not isinstance(supports, DiscreteSupports):
        raise ParameterError(f"supports must be a DiscreteSupports; received {type(supports).__name__}")
    model, side = check_model(model), check_side(side)
    s = _as_s(s)
    lossless = supports.c_p == 0 and supports.c_b == 0 and beam.c == 0
    s_eval = s + 1e-9 * np.abs(s) if lossless else s  # the light-damping limit on the axis
    Db = bay_stiffness(beam, supports, s_eval, model=model, offset=offset)
    if model == "euler-bernoulli":
        S = doubled_end_stiffness(Db)
    else:
        _, V = bloch_waves(Db)
        Pw, PF = V[..., :2, :2], V[..., 2:, :2]
        S = PF @ np.linalg.inv(Pw)
    if side == "left":
        S = S * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return S


def doubled_end_stiffness(Db, *, rtol: float = 1e-15, max_doublings: int = 64) -> np.ndarray:
    """The end stiffness S of the semi-infinite chain of cells Db (4 x 4, [w, phi] at the left then
    right boundary) by doubling: two cells condensed into one (their middle node free of load),
    repeated until the block of 2^n cells no longer couples its ends (|LR| <= rtol |LL|); then
    S = LL - LR (RR + S)^-1 RL holds with LR = 0, S = LL. Only sums and condensations: it stays exact
    where the Bloch waves' transfer matrix is ill conditioned (the Euler-Bernoulli rail's evanescent
    waves at high frequency, growing as e^{|mu| a} over a bay)."""
    D = np.array(Db, dtype=complex)
    LL, LR, RL, RR = D[..., :2, :2], D[..., :2, 2:], D[..., 2:, :2], D[..., 2:, 2:]
    for _ in range(max_doublings):
        if np.all(np.linalg.norm(LR, axis=(-2, -1)) <= rtol * np.linalg.norm(LL, axis=(-2, -1))):
            break
        Z_RL = np.linalg.solve(RR + LL, RL)
        Z_LR = np.linalg.solve(RR + LL, LR)
        LL, LR, RL, RR = LL - LR @ Z_RL, -LR @ Z_LR, -RL @ Z_RL, RR - RL @ Z_LR
    else:
        raise ParameterError(f"the end stiffness did not converge in {max_doublings} doublings: a wave that does not "
                             "decay along the track (a lossless track exactly on the frequency axis)")
    return LL


def periodic_end_stiffness(beam: Beam, supports: DiscreteSupports, omega, **kwargs) -> np.ndarray:
    """``periodic_end_stiffness_laplace`` at s = i omega (omega [rad/s] >= 0)."""
    return periodic_end_stiffness_laplace(beam, supports, 1j * np.asarray(omega, dtype=float), **kwargs)


#: the periodic end is fitted up to 10 kHz [rad/s] (or pi/h, if lower): above, the rail's stop bands
#: only cost poles (measured on a 5 Hz grid, docs/end.md: with h = 2e-5 and the grid to pi/h = 25 kHz,
#: M = 80 left |R| = 7.7e-2 at 3.6 kHz; to 10 kHz, 3.6e-3 beyond 2 Hz of the pinned-pinned frequency,
#: before the fit knew the band edges: docs/end.md), and the fit is held passive there
PERIODIC_FIT_BAND = 2 * np.pi * 1e4
#: the fit grid's relative distances to each pinned-pinned frequency, on both sides (its branch point:
#: ``pinned_pinned_frequencies``; measured, docs/end.md)
BAND_EDGE_GRID = np.logspace(-9.0, np.log10(2e-2), 80)


def pinned_pinned_frequencies(rail: Beam, supports: DiscreteSupports, omega_max: float, *,
                              model: str = "timoshenko") -> np.ndarray:
    """The pinned-pinned frequencies [rad/s] up to ``omega_max`` of the rail on ``supports``
    (``DiscreteSupports.pinned_pinned_frequency``, n = 1, 2, ...; docs/end.md, "The pinned-pinned band
    edges"): the rail's modes w = sin(n pi x / a), with their nodes at the supports, which the supports
    (acting on w only) neither load nor damp. There the Bloch multiplier is (-1)^n (a band edge) and, with
    no loss in the rail itself (its c = 0), the end stiffness has a square-root branch point on the
    frequency axis."""
    out = []
    for n in range(1, 10000):
        w = 2 * np.pi * supports.pinned_pinned_frequency(rail, model, n)
        if w > omega_max:
            break
        out.append(w)
    return np.array(out)


def periodic_data(rail: Beam, supports: DiscreteSupports, *, model: str = "timoshenko", side: str = "right",
                  offset: float | None = None, omega_max: float = PERIODIC_FIT_BAND):
    """The periodic end stiffness as fit data (``rational.matrix_fit.MatrixStiffness``): S(s) above
    and the asymptote of the free rail's end (at high frequency the waves leave the cut before they
    meet a support, and what the supports add stays bounded): s D + E (Timoshenko), or the fractional
    c o (s + a)^alpha (Euler-Bernoulli), tempered with a = omega~1 of the supports' equivalent bed so
    that it is regular at s = 0, as the uniform end's (``rational.search._asymptote_shift``). Its band
    edges: the pinned-pinned frequencies below ``omega_max`` [rad/s] (the fit grid's end)."""
    from ..rational.matrix_fit import MatrixStiffness

    model = check_model(model)
    asym = end_asymptote(rail.with_(b=0.0, c=0.0), model=model, side=side)
    edges = tuple(pinned_pinned_frequencies(rail, supports, omega_max, model=model))

    def laplace(s):
        return periodic_end_stiffness_laplace(rail, supports, s, model=model, side=side, offset=offset)

    if model == "euler-bernoulli":
        b, c = supports.equivalent_bed()
        return MatrixStiffness(laplace=laplace, model=model, D=np.zeros((2, 2)), E=np.zeros((2, 2)), c=asym["c"],
                               alpha=asym["alpha"], shift=rail.with_(b=b, c=c).omega1, cutoff=None,
                               band_edges=edges)
    return MatrixStiffness(laplace=laplace, model=model, D=asym["D"], E=asym["E"], c=np.zeros((2, 2)),
                           alpha=np.ones((2, 2)), cutoff=None, band_edges=edges)


def fit_periodic_end(rail: Beam, supports: DiscreteSupports, *, model: str = "timoshenko", side: str = "right",
                     offset: float | None = None, h: float | None = None, order=None, tol: float = _D.tol,
                     max_order: int | None = None, horizon: float = _D.horizon, passive: bool = _D.passive,
                     n_iter: int = _D.n_iter):
    """Passive, statically exact rational fit of the periodic end stiffness (the engine of
    ``fit_end_stiffness``, common poles): an ``EndFit`` whose ``supports`` says what it fits, for
    ``EndBoundary``, ``TrackSection`` and the caches; ``offset`` [m] the cut's distance to the first
    support beyond it (default: mid-span). The grid: the end fits' default grid of the rail on the
    supports' equivalent bed, to pi/h or ``PERIODIC_FIT_BAND`` (10 kHz), whichever is lower, plus
    3000 points from 20 Hz to its end (the stop bands), plus ``BAND_EDGE_GRID`` on both sides of each
    pinned-pinned frequency (the band edges that no loss moves off the axis). Options as
    ``fit_end_stiffness``; defaults ``fit_options.periodic_end_fit_defaults(model)`` (Timoshenko M = 120;
    Euler-Bernoulli M = 80; at most PERIODIC_MAX_ORDER).
    The Euler-Bernoulli rail's end takes the tempered fractional asymptote (``periodic_data``) and its
    grid the asymptote's tail (``rational.grids.asymptote_tail``), as the uniform Euler-Bernoulli end."""
    from ..rational.grids import asymptote_tail, default_grid
    from ..rational.matrix_fit import fit_matrix_stiffness

    model = check_model(model)
    if not isinstance(supports, DiscreteSupports):
        raise ParameterError(f"supports must be a DiscreteSupports; received {type(supports).__name__}")
    side = check_side(side)
    d = periodic_end_fit_defaults(model)
    st = dataclasses.replace(d, order=d.order if order is None else order, tol=tol,
                             max_order=d.max_order if max_order is None else max_order, horizon=horizon,
                             passive=passive, n_iter=n_iter).checked(PERIODIC_MAX_ORDER)
    h = None if h is None else check_real("time step h", h, "s", low=0.0, low_open=True)
    rail0 = rail.with_(b=0.0, c=0.0)
    b, c = supports.equivalent_bed()
    base = default_grid(rail0.with_(b=b, c=c), model=model, h=h, horizon=st.horizon)
    base = base[base <= PERIODIC_FIT_BAND]
    bay_stiffness(rail0, supports, np.array([1j]), offset=offset)  # the offset checked before the fit
    data = periodic_data(rail0, supports, model=model, side=side, offset=offset, omega_max=float(base.max()))
    omega = np.unique(np.concatenate([base, np.linspace(2 * np.pi * 20.0, base.max(), 3000)]
                                     + [we * (1 + sign * BAND_EDGE_GRID) for we in data.band_edges
                                        for sign in (-1, 1)]))
    omega = asymptote_tail(omega, data.shift, st.tol, h)
    return fit_matrix_stiffness(data, omega, st, beam=rail0, side=side, springs=(0.0, 0.0), h=h,
                                what="periodic end fit", supports=supports, report_extra={"cut_offset": offset})
