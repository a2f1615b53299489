"""A finite track section: Timoshenko (or Euler-Bernoulli) beam elements on a Winkler bed, stepped
by Newmark's average acceleration, truncated by absorbing ends (docs/end.md).

The section occupies 0 <= x <= L with nodes every ``element_size``; DOFs per
node [w, phi] (phi ~ w', the rotation of the end stiffness). Elements: the
shear-locking-free Timoshenko element with interdependent cubic
interpolation (stiffness with Phi = 12 EI / (kGA l^2); consistent
translational and rotary mass of Friedman & Kosmatka 1993; the Winkler bed
b and its damping c (a Kelvin bed) with the translational pattern), exact for
the static beam. Point springs
and masses at nodes; a point force at a node. Support: the continuous bed of
``beam`` (b, c), or ``supports`` (``DiscreteSupports``: pad, sleeper mass and
ballast at a spacing; one vertical DOF per sleeper after the rail's DOFs;
the rail then has no bed of its own, and the absorbing ends see the
supports' equivalent continuous bed).

Ends (``ends``): "absorbing" (the semi-infinite beam beyond, as the
super-element of ``ports.end``: K_eff added to the end node, the history
force to its load; left end "left", right end "right"), "free", "clamped"
(w = phi = 0) or "dashpot" (the classical viscous end, the end asymptote's
dashpots diag(sqrt(kGA rhoA), sqrt(EI rhoI))).

Newmark average acceleration (trapezoidal rule): unconditionally stable,
second order, no numerical damping; its velocity update
v_n = 2 (u_n - u_{n-1})/h - v_{n-1} is the one the super-element assumes.
"""
from __future__ import annotations

from collections import OrderedDict

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from scipy.linalg import lapack
from scipy.sparse.csgraph import reverse_cuthill_mckee

from ..beam import Beam
from ..checks import check_choice, check_model, check_real
from ..end_stiffness import end_asymptote
from ..exceptions import ParameterError
from ..ports.end import EndBoundary
from ..rational.cache import cached_fit
from .element import BeamElement, shear_parameter
from .load_kernel import LoadKernel, kernel_local_compliance
from .supports import DiscreteSupports

__all__ = ["ENDS", "END_TRACKS", "TrackSection", "BandedCholesky", "factorize", "periodic_end_fit_args",
           "periodic_end_fit_kwargs"]

ENDS = ("absorbing", "free", "clamped", "dashpot")
#: what the absorbing ends of a discretely supported section continue: the supports' equivalent bed
#: (``ports.end`` on b, c of ``DiscreteSupports.equivalent_bed``) or the sleepered rail itself
#: (``track.periodic``; the section then is whole bays long)
END_TRACKS = ("equivalent-bed", "periodic")


def periodic_end_fit_kwargs(supports: DiscreteSupports, h: float, offset: float | None = None,
                            model: str = "timoshenko") -> dict:
    """The ``cached_fit(rail, kind="periodic-end", **kwargs)`` arguments of the right-side periodic end of
    the sleepered track ``supports``, cut ``offset`` [m] before its first support (None: mid-span), for
    the step h [s]: the one spelling of that end, so that a section's end, an end FMU and the CLI of the
    same track share one cache entry (a cut at mid-span is None; where a section places its supports is
    not the track's)."""
    a = supports.spacing
    mid = offset is None or abs(offset - 0.5 * a) <= 1e-12 * a
    out = {"supports": supports.with_(offset=None), "side": "right", "h": h, "offset": None if mid else offset}
    return out if model == "timoshenko" else {**out, "model": model}  # (the Timoshenko rail's: the default)


def periodic_end_fit_args(supports: DiscreteSupports, h: float, model: str = "timoshenko") -> dict:
    """The ``cached_fit`` arguments (``periodic_end_fit_kwargs``) of a section's two periodic ends,
    {"right": args, "left": args}: the sleepered rail beyond, cut where the section ends; the right
    end's first support beyond lies at the supports' offset past L (whole bays), the left one's at
    spacing - offset before 0; each a right-side fit (the left one is mirrored), so at mid-span one fit
    serves both."""
    a = supports.spacing
    cuts = {"right": supports.offset % a, "left": (a - supports.offset) % a}
    return {k: periodic_end_fit_kwargs(supports, h, e, model) for k, e in cuts.items()}


class BandedCholesky:
    """A sparse symmetric positive definite matrix factorised once as a band: the DOFs in
    the narrower of two orders — ``order`` if given (the section's node order: per node the
    sleeper, w, phi; bandwidth 4) and reverse Cuthill-McKee (bandwidth 7 for a sleepered
    section) — then LAPACK's banded Cholesky A = U^T U (pbtrf, upper storage);
    ``solve`` is one banded back-substitution (pbtrs), for one right-hand side or the
    columns of a matrix. ``p`` (the band's unknowns as rows of A), ``bandwidth`` and the
    factor ``c`` are public for compiled steppers (``vehicle_track.compiled``)."""

    def __init__(self, A, order=None):
        A = scipy.sparse.csr_matrix(A)
        n = A.shape[0]
        best = None
        for p in ([] if order is None else [np.asarray(order, dtype=np.intp)]) + \
                [reverse_cuthill_mckee(A, symmetric_mode=True)]:
            Ap = A[p][:, p].tocoo()
            Ap.sum_duplicates()
            upper = Ap.row <= Ap.col
            kd = int(np.max(Ap.col[upper] - Ap.row[upper], initial=0))
            if best is None or kd < best[0]:
                best = (kd, p, Ap, upper)
        self.bandwidth, self.p, Ap, upper = best
        self.inv = np.empty(n, dtype=np.intp)
        self.inv[self.p] = np.arange(n)
        ab = np.zeros((self.bandwidth + 1, n))
        ab[self.bandwidth + Ap.row[upper] - Ap.col[upper], Ap.col[upper]] = Ap.data[upper]
        self.c, info = lapack.dpbtrf(ab)
        if info != 0:
            raise np.linalg.LinAlgError(f"not positive definite (pbtrf info {info})")

    def solve(self, b):
        x, info = lapack.dpbtrs(self.c, b[self.p])
        return x[self.inv]


class _SuperLU:
    """``scipy.sparse.linalg.splu`` with the ``solve`` of ``BandedCholesky`` (any nonsingular matrix)."""

    def __init__(self, A):
        self.lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(A))
        self.bandwidth = None

    def solve(self, b):
        return self.lu.solve(b)


def factorize(A, order=None):
    """The step matrix factorised for repeated solves: ``BandedCholesky`` (in ``order`` or
    reverse Cuthill-McKee) when it is symmetric positive definite with a narrow band (every
    section of this module: Newmark's matrix K + 2/h C + 4/h^2 M with the ends' symmetric
    K_eff), else sparse LU."""
    A = scipy.sparse.csc_matrix(A)
    n = A.shape[0]
    scale = abs(A).max()
    if n > 8 and abs(A - A.T).max() <= 1e-14 * scale:
        try:
            f = BandedCholesky(A, order)
            if f.bandwidth <= max(16, n // 8):
                return f
        except np.linalg.LinAlgError:
            pass
    return _SuperLU(A)


def _end_track(end_track, supports, end_fit) -> str:
    """The end track of a section (``TrackSection``'s ``end_track``): as given, else what ``end_fit``
    continues, else the periodic end for a rail on discrete supports."""
    if end_track is not None:
        return end_track
    if end_fit is not None:
        return "periodic" if getattr(end_fit, "supports", None) is not None else "equivalent-bed"
    return "periodic" if supports is not None else "equivalent-bed"


class TrackSection:
    """A finite section 0 <= x <= L stepped with step h (module docstring).

    Parameters
    ----------
    beam : Beam
    length, element_size : float
        L [m] and the element length [m] (L / element_size rounded to whole elements).
    h : float
        Time step [s].
    ends : {"absorbing", "free", "clamped", "dashpot"}
    springs, masses : dict, optional
        x [m] -> vertical point spring [N/m] / point mass [kg] at the nearest node.
    model : {"timoshenko", "euler-bernoulli"}
        The elements and the absorbing ends.
    end_fit : EndFit, optional
        A right-side ``fit_end_stiffness`` of this beam and model to use for
        both absorbing ends (the left one mirrored); default: fitted here.
    end_options : dict
        Options of ``fit_end_stiffness`` for absorbing ends (order, tol, ...).
    supports : DiscreteSupports, optional
        Discrete supports instead of the beam's continuous bed (``beam`` must
        then have b = c = 0); the element size is rounded so that the supports
        fall on nodes, the length to whole elements (``length`` holds it).
    end_track : {"equivalent-bed", "periodic"}, optional
        With ``supports``: what the absorbing ends continue (``END_TRACKS``); "periodic" rounds
        the length up to whole bays and fits the ends to the sleepered rail (either model; fitted once
        for each support set and step, 8-60 s, then cached). Default: "periodic", or "equivalent-bed"
        when ``end_fit`` is a uniform-bed fit.
    contact_width : float, optional
        sigma [m] of the kernel that spreads a wheel's force over the mesh and reads the rail
        under it (``load_kernel.LoadKernel``; default: the element size, which keeps a wheel on a
        smooth rail from feeling the mesh); 0: a point force on the element's shape functions.
    """

    def __init__(self, beam: Beam, *, length: float, element_size: float, h: float, ends: str = "absorbing",
                 springs=None, masses=None, model: str = "timoshenko", end_fit=None, end_options=None,
                 supports: DiscreteSupports | None = None, end_track: str | None = None,
                 contact_width: float | None = None):
        self.beam = beam
        self.model = check_model(model)
        self.length = check_real("section length L", length, "m", low=0.0, low_open=True)
        dx = check_real("element size", element_size, "m", low=0.0, low_open=True)
        self.h = check_real("time step h", h, "s", low=0.0, low_open=True)
        self.ends = check_choice("ends", ends, ENDS)
        self.end_track = check_choice("end_track", _end_track(end_track, supports, end_fit), END_TRACKS)
        self.supports = supports
        self.end_beam = beam  # what the absorbing ends continue
        if supports is not None:
            if not isinstance(supports, DiscreteSupports):
                raise ParameterError(f"supports must be a DiscreteSupports; received {type(supports).__name__}")
            if beam.b != 0 or beam.c != 0:
                raise ParameterError(f"a discretely supported section takes its support from `supports`: the "
                                     f"beam's bed must be b = c = 0; received b = {beam.b!r} N/m^2, "
                                     f"c = {beam.c!r} N s/m^2")
            dx = supports.spacing / max(int(round(supports.spacing / dx)), 1)
            n_el = max(int(round(self.length / dx)), 2)
            if self.end_track == "periodic" and self.ends == "absorbing":  # whole bays: both cuts alike
                per_bay = int(round(supports.spacing / dx))
                n_el = per_bay * max(int(np.ceil(n_el / per_bay - 1e-9)), 1)
            self.length = n_el * dx
            b_eq, c_eq = supports.equivalent_bed()
            self.end_beam = beam.with_(b=b_eq, c=c_eq)
        n_el = max(int(round(self.length / dx)), 2)
        self.x = np.linspace(0.0, self.length, n_el + 1)
        self.element_size = self.length / n_el  # [m], the rounded one
        self.shear_parameter = shear_parameter(beam, self.element_size, self.model)  # Phi of its elements
        self.n_rail = 2 * (n_el + 1)
        self.sleepers = self._support_nodes(supports)
        self.n_dof = self.n_rail + len(self.sleepers)
        self.element = BeamElement(beam, self.element_size, self.model)  # exact statically, also on a bed
        width = self.element_size if contact_width is None else check_real("contact width", contact_width, "m",
                                                                            low=0.0)
        self.contact = LoadKernel(self.element, n_el, width, kernel_local_compliance(
            beam, self.model, self.element_size, width) if width > 0 else 0.0)
        rows = (2 * np.arange(n_el)[:, None, None] + np.arange(4)[None, :, None]) * np.ones((1, 1, 4), dtype=int)
        cols = np.swapaxes(rows, 1, 2)

        def assemble(block, extra=()):
            data = [np.tile(block, (n_el, 1, 1)).ravel()]
            r, c = [rows.ravel()], [cols.ravel()]
            for i, j, val in extra:
                data.append([val]), r.append([i]), c.append([j])
            return scipy.sparse.csc_matrix((np.concatenate(data), (np.concatenate(r), np.concatenate(c))),
                                           shape=(self.n_dof, self.n_dof))

        point = [(2 * self.node(xs), 2 * self.node(xs), check_real("point spring", k, "N/m", low=0.0))
                 for xs, k in (springs or {}).items()]
        pads_k, pads_c, sleeper_m = self._support_entries(supports)
        K = assemble(self.element.K, point + pads_k)
        lumped = [(2 * self.node(xs), 2 * self.node(xs), check_real("point mass", m, "kg", low=0.0))
                  for xs, m in (masses or {}).items()]
        M = assemble(self.element.M, lumped + sleeper_m)
        C_bed = assemble(self.element.bed_pattern * beam.c, pads_c)
        self._left, self._right = slice(0, 2), slice(self.n_rail - 2, self.n_rail)
        ends_extra = []
        self._bounds = []
        if self.ends == "dashpot":  # (Euler-Bernoulli: the Timoshenko beam's dashpots, as a classical end)
            D = end_asymptote(beam, model="timoshenko")["D"]
            ends_extra = [(o + i, o + j, D[i, j]) for o in (0, self.n_rail - 2) for i in range(2) for j in range(2)]
        C = C_bed if not ends_extra else C_bed + \
            scipy.sparse.csc_matrix(([v for *_, v in ends_extra], ([i for i, *_ in ends_extra],
                                     [j for _, j, _ in ends_extra])), shape=(self.n_dof, self.n_dof))
        if self.ends == "absorbing":
            self._bounds = self._absorbing_ends(end_fit, end_options or {})
        self.K, self.M, self.C = K, M, C
        self._A0 = (K + 2.0 / self.h * C + 4.0 / self.h**2 * M).tolil()
        self._free = np.arange(self.n_dof)
        if self.ends == "clamped":
            self._free = np.setdiff1d(np.arange(self.n_dof), [0, 1, self.n_rail - 2, self.n_rail - 1])
        self._K_eff = None
        self._checked_at = -1
        self.reset()

    def _factorize(self):
        """LU of the step matrix with the ends' current K_eff (refactored only when it changes)."""
        if self._K_eff is not None and self._checked_at == self.n_steps:
            return  # the ends' K_eff change only when they step (or are reset)
        K_eff = [bd.K_eff for _, bd in self._bounds]
        self._checked_at = self.n_steps
        if self._K_eff is not None and all(np.array_equal(a, b) for a, b in zip(K_eff, self._K_eff)):
            return
        A = self._A0.copy()
        for (sl, _), Ke in zip(self._bounds, K_eff):
            A[sl, sl] = A[sl, sl].toarray() + Ke
        for sl, Ke in zip((self._left, self._right), getattr(self, "_external", ())):
            A[sl, sl] = A[sl, sl].toarray() + Ke
        self._lu = factorize(A.tocsc()[self._free][:, self._free], order=self._node_order())
        self._K_eff = K_eff
        self._units = OrderedDict()  # DOF -> its unit response (they depend on the factorisation)

    def _node_order(self) -> np.ndarray:
        """The free DOFs (positions in ``_free``) in node order: per node its sleeper, w, phi."""
        node = np.concatenate([np.repeat(np.arange(self.x.size), 2), np.asarray(self.sleepers, dtype=float)])
        sub = np.concatenate([np.tile([1, 2], self.x.size), np.zeros(len(self.sleepers))])
        key = (3 * node + sub)[self._free]
        return np.argsort(key, kind="stable")

    def _support_nodes(self, supports) -> list:
        """The rail nodes of the sleepers (they must fall on nodes)."""
        if supports is None:
            return []
        nodes = []
        for xs in supports.positions(self.length):
            i = int(np.argmin(np.abs(self.x - xs)))
            if abs(self.x[i] - xs) > 1e-9 * supports.spacing:
                raise ParameterError(f"the support at x = {xs:g} m falls between nodes: the support offset "
                                     f"{supports.offset:g} m must be a multiple of the element size "
                                     f"{self.x[1]:g} m (spacing / a whole number)")
            nodes.append(i)
        return nodes

    def _support_entries(self, supports) -> tuple:
        """Sparse entries (i, j, value) of the pads and ballast (stiffness, damping) and sleeper masses."""
        if supports is None:
            return [], [], []
        k, c, m = [], [], []
        for j, node in enumerate(self.sleepers):
            r, s = 2 * node, self.n_rail + j
            for out, pad, ballast in ((k, supports.k_p, supports.k_b), (c, supports.c_p, supports.c_b)):
                out += [(r, r, pad), (r, s, -pad), (s, r, -pad), (s, s, pad + ballast)]
            m.append((s, s, supports.m_s))
        return k, c, m

    def _absorbing_ends(self, fit, options):
        if fit is not None:
            if fit.side != "right" or fit.model != self.model:
                raise ParameterError(f"end_fit must be a right-side {self.model} EndFit; received {fit.side}, "
                                     f"{fit.model}")
            if (fit.supports is not None) != (self.end_track == "periodic" and self.supports is not None):
                raise ParameterError(f"end_fit must continue the section's end track ({self.end_track}): a "
                                     f"{'periodic' if fit.supports is not None else 'uniform-bed'} end fit was given")
            right = left = fit
        elif self.end_track == "periodic" and self.supports is not None:
            fits = {k: cached_fit(self.beam, kind="periodic-end", **kw, **options)
                    for k, kw in periodic_end_fit_args(self.supports, self.h, self.model).items()}
            right, left = fits["right"], fits["left"]
        else:
            # from the fit cache (rational.cache) when this end was fitted before: a second run never fits
            right = left = cached_fit(self.end_beam, kind="end", model=self.model, side="right", h=self.h, **options)
        self.end_fit = right
        return [(sl, EndBoundary(f, h=self.h, causality="impedance"))
                for sl, f in ((self._left, left.mirrored()), (self._right, right))]

    def set_end_stiffness(self, left=None, right=None) -> None:
        """Stiffnesses [2 x 2] added to the end nodes' step matrix: the K_eff of end
        super-elements held outside this section (e.g. end FMUs; their history
        forces then go into the load of ``trial``). Refactors when they change."""
        K = [np.zeros((2, 2)) if k is None else np.asarray(k, dtype=float).reshape(2, 2) for k in (left, right)]
        if any(not np.all(np.isfinite(k)) for k in K):
            raise ParameterError(f"end stiffness [N/m, N/rad; N, N m/rad] must be finite; received {K}")
        self._external = K
        self._K_eff = None
        self._factorize()

    def linear_description(self) -> dict:
        """The step as arrays, for a compiled stepper (``vehicle_track.compiled``) that does what
        ``trial`` and ``commit`` do with M and C: the banded factor of the step matrix (``U``, LAPACK's
        upper band storage of ``BandedCholesky``, ``bandwidth``; ``rows``: the DOF of each band
        unknown, the others held at 0) and the absorbing ends as (first DOF, H, P, Q) of
        ``EndBoundary.linear_super_element``. Raises ParameterError when the step is not of that
        form (an end that is not time-invariant, a matrix that is not banded positive definite)."""
        self._factorize()
        if not isinstance(self._lu, BandedCholesky):
            raise ParameterError("the section's step matrix is not a banded positive definite matrix")
        ends = [(sl.start,) + bd.linear_super_element() for sl, bd in self._bounds]
        return {"U": self._lu.c, "bandwidth": self._lu.bandwidth, "rows": self._free[self._lu.p].astype(np.int64),
                "ends": ends}

    def step_state(self) -> dict:
        """u, v, a, n_steps and the ends' state vectors (copies)."""
        return {"u": self.u.copy(), "v": self.v.copy(), "a": self.a.copy(), "n_steps": self.n_steps,
                "ends": [bd.state_vector() for _, bd in self._bounds]}

    def set_step_state(self, st: dict) -> None:
        """Take over a ``step_state`` (e.g. after a compiled stepper ran the steps)."""
        self.u, self.v, self.a = (np.array(st[k], dtype=float) for k in ("u", "v", "a"))
        self.n_steps = int(st["n_steps"])
        for (_, bd), s in zip(self._bounds, st["ends"]):
            bd.set_state_vector(s)
            bd.n_steps = self.n_steps

    def element_at(self, x):
        """(e, xi): the element holding x [m] (the last one at x = L) and x's distance from its first
        node [m]; for a float or an array of positions."""
        l = self.element_size
        if np.ndim(x) == 0:
            e = min(int(x // l), self.x.size - 2)
        else:
            e = np.minimum(np.floor_divide(x, l).astype(np.int64), self.x.size - 2)
        return e, x - e * l

    def node(self, x: float) -> int:
        """The node nearest to x [m]."""
        x = check_real("position x", x, "m", low=0.0, high=self.length)
        return int(np.argmin(np.abs(self.x - x)))

    def reset(self) -> None:
        self.u = np.zeros(self.n_dof)
        self.v = np.zeros(self.n_dof)
        self.a = np.zeros(self.n_dof)
        self.n_steps = 0
        for _, bd in self._bounds:
            bd.reset()
        self._checked_at = -1
        self._factorize()

    def solve_load(self, f) -> np.ndarray:
        """The part of the next step's displacements due to the nodal loads f alone
        (the step is affine in f: ``trial(f) = trial(0) + solve_load(f)``)."""
        self._factorize()
        u = np.zeros(self.n_dof)
        u[self._free] = self._lu.solve(np.asarray(f, dtype=float)[self._free])
        return u

    def unit_responses(self, first: int, count: int = 4) -> np.ndarray:
        """(n_dof, count): the next step's displacements under unit nodal loads at the DOFs
        first .. first + count - 1 (``solve_load`` of each; each DOF's kept until the step matrix
        changes, for the last few hundred DOFs asked for): a load f F on those DOFs (a wheel's
        ``contact`` vector) moves the section by ``unit_responses(first, f.size) @ f F``."""
        self._factorize()
        dofs = range(first, first + count)
        new = [d for d in dofs if d not in self._units]
        if new:
            E = np.zeros((self.n_dof, len(new)))
            E[new, np.arange(len(new))] = 1.0
            G = np.zeros((self.n_dof, len(new)))
            G[self._free] = self._lu.solve(E[self._free])
            for j, d in enumerate(new):
                self._units[d] = G[:, j]
        for d in dofs:
            self._units.move_to_end(d)
        while len(self._units) > 16 * max(count, 4):  # the DOFs under the wheels now and just before
            self._units.popitem(last=False)
        return np.column_stack([self._units[d] for d in dofs])

    def trial(self, f) -> np.ndarray:
        """The displacements the next step would give under the nodal loads f
        [N, N m] at its end, without taking the step (affine in f)."""
        h = self.h
        rhs = np.asarray(f, dtype=float) + self.M @ (4.0 / h**2 * self.u + 4.0 / h * self.v + self.a) \
            + self.C @ (2.0 / h * self.u + self.v)
        for sl, bd in self._bounds:
            rhs[sl] -= bd.history_force()
        return self.solve_load(rhs)

    def step(self, f) -> np.ndarray:
        """Advance one step with the nodal load vector f [N, N m] at the step end;
        returns the displacements u (a view; [w0, phi0, w1, phi1, ...])."""
        return self.commit(self.trial(f))

    def commit(self, u) -> np.ndarray:
        """Take the step to the displacements u of ``trial`` (the ends and the
        Newmark velocities and accelerations follow); returns them."""
        h = self.h
        for sl, bd in self._bounds:
            bd.commit(u[sl])
        v = 2.0 / h * (u - self.u) - self.v
        self.a = 4.0 / h**2 * (u - self.u) - 4.0 / h * self.v - self.a
        self.u, self.v = u, v
        self.n_steps += 1
        return self.u

    def point_response(self, load, *, x: float, t_end: float) -> tuple:
        """w(t) at the node nearest x [m] under the point force ``load`` (a Load, [N])
        there, 0 <= t <= t_end [s]: returns (t, w)."""
        i = 2 * self.node(x)
        n = int(round(t_end / self.h))
        t = self.h * np.arange(n + 1)
        F = load(t)
        w = np.zeros(n + 1)
        f = np.zeros(self.n_dof)
        self.reset()
        for k in range(1, n + 1):
            f[i] = F[k]
            w[k] = self.step(f)[i]
        return t, w

    def energy(self) -> float:
        """Kinetic + strain (beam, bed, springs) energy of the section [J] (the ends' excluded)."""
        return 0.5 * float(self.v @ (self.M @ self.v) + self.u @ (self.K @ self.u))

