"""A vehicle rolling over a track section, solved monolithically
(docs/vehicle-track.md): the vehicle (``vehicles``), the nonlinear Hertz
contacts and the track section (``TrackSection``, with its absorbing ends)
in one implicit step loop.

Displacements are positive downward. Contact i at x_i(t) = x0 + offset_i + v t
has the compression delta_i = z_i - w_rail(x_i) - r_i(x_i) (z_i the wheel,
r_i the irregularity under it: positive where the running surface lies
lower) and the force F_i = k_H max(delta_i, 0)^(3/2) (no tension: a wheel
may lose contact).

Each step (Newmark's average acceleration for the rail and the vehicle,
the same step h) is solved exactly. The rail's step is affine in the contact
forces, u = u0 + sum_i g_i F_i (1 + n solves with the factorised rail matrix:
``TrackSection.trial`` and ``solve_load``, consistent loads from the
element's shape functions), and so is the vehicle's, q = q0 - G F. Hence
delta = delta0 - C F with C the contact compliance (rail + local element
deflection + vehicle; symmetric positive definite), and the forces solve
F = phi(delta0 - C F), phi the Hertz law: one monotone scalar equation for
one contact (bracketed root), Newton's method with a backtracking line
search for several (I + diag(phi') C is nonsingular, so the root is unique).
"""
from __future__ import annotations

import csv
import math
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm.std import TqdmExperimentalWarning

with warnings.catch_warnings():  # tqdm.auto's bar (console or notebook) without its asyncio, 0.06 s to import
    warnings.simplefilter("ignore", category=TqdmExperimentalWarning)
    from tqdm.autonotebook import tqdm

from ..blas_threads import one_blas_thread
from ..checks import check_choice, check_real
from ..exceptions import InfiniteBeamError, ParameterError

__all__ = ["ENGINES", "VehicleTrackResult", "simulate", "ContactSolveError", "hertz_forces", "rail_response",
           "RailResponse", "VehicleIntegrator", "rolling_wheel_response"]


class ContactSolveError(InfiniteBeamError, RuntimeError):
    """The contact equations of a step did not converge."""


@dataclass
class VehicleTrackResult:
    """Arrays of a run (SI units): t [s] (n,), x the vehicle's reference point [m] (n,),
    F contact forces [N] (n_c, n), w rail displacement under each contact [m] (n_c, n),
    r irregularity under each contact [m] (n_c, n), q vehicle DOFs (n_q, n) named by
    ``names``; rail deflection snapshots [m] (n_s, n_nodes) at ``snapshot_t`` along ``section_x``;
    ``engine``: the step loop that ran ("c", "numba" or "numpy", ``simulate``)."""

    t: np.ndarray
    x: np.ndarray
    F: np.ndarray
    w: np.ndarray
    r: np.ndarray
    q: np.ndarray
    names: tuple
    snapshot_t: np.ndarray
    snapshots: np.ndarray
    section_x: np.ndarray
    static_loads: np.ndarray = field(default=None)
    engine: str = "numpy"

    def write_csv(self, path, *, chunk: int = 10000) -> Path:
        """t, x, F1.., w1.., r1.., and the vehicle DOFs, one row per step (10 significant digits),
        formatted ``chunk`` rows at a time: the text of a whole long run at once peaked at 435 MB for
        500 000 rows of 12 columns, 9 MB in chunks of 10 000 (tracemalloc), the file the same."""
        n_c = self.F.shape[0]
        cols = {"t": self.t, "x": self.x}
        cols.update({f"F{i + 1}": self.F[i] for i in range(n_c)})
        cols.update({f"w{i + 1}": self.w[i] for i in range(n_c)})
        cols.update({f"r{i + 1}": self.r[i] for i in range(n_c)})
        cols.update({name: self.q[k] for k, name in enumerate(self.names)})
        path = Path(path)
        with open(path, "w", newline="") as fh:
            out = csv.writer(fh)
            out.writerow(cols)
            for start in range(0, self.t.size, chunk):
                out.writerows(zip(*(np.char.mod("%.10g", v[start:start + chunk]) for v in cols.values())))
        return path


def hertz_forces(delta0, Cm, k_H, F_start):
    """The contact forces F = k_H max(delta0 - Cm F, 0)^1.5 (module docstring)."""
    with np.errstate(over="ignore", invalid="ignore"):
        scale = max(1.0, float(np.max(k_H * np.maximum(delta0, 0.0) ** 1.5)))
    if not np.isfinite(scale) or not np.all(np.isfinite(delta0)):  # (a compression no contact force can hold)
        raise ContactSolveError(f"the contact compression [m] must be finite and its Hertz force representable; "
                                f"received {delta0} m")
    if delta0.size == 1:
        d0, c, k = float(delta0[0]), float(Cm[0, 0]), float(k_H[0])
        if d0 <= 0:
            return np.zeros(1)
        F0 = d0 / c
        from scipy.optimize import brentq  # (where used: the compiled loop has its own Newton)

        return np.array([brentq(lambda f: f - k * max(d0 - f * c, 0.0) ** 1.5, 0.0, F0,
                                               xtol=1e-14 * max(F0, 1.0), rtol=1e-14)])
    F = np.maximum(F_start, 0.0)

    def residual(F):
        return F - k_H * np.maximum(delta0 - Cm @ F, 0.0) ** 1.5

    g = residual(F)
    for _ in range(100):
        if np.max(np.abs(g)) <= 1e-12 * scale:
            return F
        d = np.maximum(delta0 - Cm @ F, 0.0)
        J = np.eye(F.size) + (1.5 * k_H * np.sqrt(d))[:, None] * Cm
        dF = _solve_small(J, -g)
        t, norm = 1.0, math.sqrt(g @ g)
        while True:
            g_new = residual(F + t * dF)
            if math.sqrt(g_new @ g_new) <= (1.0 - 1e-4 * t) * norm or t < 1e-10:
                break
            t *= 0.5
        F, g = F + t * dF, g_new
    raise ContactSolveError(f"the contact forces did not converge (residual {np.max(np.abs(g)):.3g} N)")


def newton_start(F_prev, F_prev2):
    """The contact forces the step's Newton starts from: the last two steps' extrapolated, 2 F_(k-1) - F_(k-2)
    (``hertz_forces`` takes its positive part). On the example it is within 5.5e-6 of the step's forces
    (median, relative; the last step's: 8.8e-4), which saves one of the Newton's two iterations (measured
    on a 12 m section)."""
    return 2.0 * F_prev - F_prev2


def _solve_small(J, b):
    """J^-1 b; two contacts (a bogie) by Cramer's rule (J = I + diag(phi') C: well conditioned)."""
    if J.shape == (2, 2):
        det = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
        return np.array([(J[1, 1] * b[0] - J[0, 1] * b[1]) / det, (J[0, 0] * b[1] - J[1, 0] * b[0]) / det])
    return np.linalg.solve(J, b)


def _irregularities(irregularity, n_c):
    if irregularity is None or callable(irregularity):
        return [irregularity] * n_c
    irr = list(irregularity)
    if len(irr) != n_c:
        raise ParameterError(f"irregularity: one r(x) per contact ({n_c}) or one for all; received {len(irr)}")
    return irr


ENGINES = ("auto", "compiled", "c", "numba", "numpy")


def simulate(section, vehicle, *, speed: float, x0: float, t_end: float, ramp: float = 0.2,
             irregularity=None, snapshots=(), progress: bool = False, engine: str = "auto",
             output_every: int = 1) -> VehicleTrackResult:
    """Roll ``vehicle`` (a ``Wheel``, ``Bogie`` or anything with ``system()``) over
    ``section`` (a ``TrackSection``) from its reference point at x0 [m] at
    ``speed`` [m/s] for t_end [s]; the static loads ramp in over ``ramp`` [s]
    (raised cosine) from rest, the wheels just touching: the suspended DOFs
    start in their static equilibrium on the wheels held at 0, and a support
    force on the wheels that holds them there ramps out (so the suspension does
    not ring on after the ramp). ``irregularity``: r(x)
    [m] for every contact, or one per contact (None: smooth). ``snapshots``:
    times [s] at which to keep the rail's deflection along the section.
    ``progress``: show a progress bar (tqdm) on stderr. ``engine``: "numpy" (this module's
    step), "c" or "numba" (the same step compiled, in the project's C or with Numba, ``compiled``;
    equal to rounding, docs/vehicle-track.md "Speed"), "compiled" (C where a C compiler is, else
    Numba) or "auto" (compiled where it can run: a backend and time-invariant ends; else numpy);
    the result says which ran ("c", "numba" or "numpy").
    ``output_every``: keep every m-th step in the result (t = 0, m h, 2 m h, ...); the per-step
    inputs are made a chunk of steps at a time, so memory does not grow with the run beyond
    the kept output."""
    sysv = vehicle.system()
    v = check_real("speed", speed, "m/s")
    ramp = check_real("ramp time", ramp, "s", low=0.0)
    m = output_every
    if isinstance(m, bool) or not isinstance(m, (int, np.integer)) or m < 1:
        raise ParameterError(f"output_every [-] must be an integer >= 1; received {m!r}")
    h = section.h
    n = int(round(check_real("end time", t_end, "s", low=0.0, low_open=True) / h))
    drive = _Drive(h=h, x0=x0, v=v, offsets=np.asarray(sysv.offsets, dtype=float), ramp=ramp,
                   irregularities=_irregularities(irregularity, sysv.n_contacts))
    ends = [x0 + o + v * tt for o in drive.offsets for tt in (0.0, n * h)]
    if min(ends) < 0 or max(ends) > section.length:
        raise ParameterError(f"a wheel leaves the section: x in [{min(ends):g}, {max(ends):g}] m, the section is "
                             f"[0, {section.length:g}] m; shorten t_end [s] or lengthen the section")
    snap_k = sorted({min(max(int(round(check_real("snapshot time", ts, "s", low=0.0) / h)), 0), n)
                     for ts in snapshots})
    engine = _engine(check_choice("engine", engine, ENGINES), section,
                     note=(lambda text: print(text, file=sys.stderr)) if progress else None)
    stepper = _Stepper(section, sysv, h)
    hold = stepper.vehicle.start_static()
    section.reset()
    kept = np.arange(0, n + 1, m)
    with tqdm(total=n, disable=not progress, unit="step", mininterval=0.5, desc="vehicle-track") as bar, \
            one_blas_thread():  # (a step's BLAS work is small: blas_threads)
        if engine != "numpy":
            from .compiled import run_compiled

            F, w, q, snap_u = run_compiled(section, stepper.vehicle, drive=drive, hold=hold, snap_k=snap_k, n=n,
                                           every=m, progress=bar.update, note=bar.set_postfix_str, loop=engine)
        else:
            F, w, q, snap_u = _run_numpy(stepper, drive, hold, snap_k, n, m, bar.update)
    t = h * kept
    static = getattr(vehicle, "static_wheel_loads", None)
    return VehicleTrackResult(t=t, x=x0 + v * t, F=F, w=w, r=drive.chunk(kept)[1], q=q, names=sysv.names,
                              snapshot_t=h * np.array(snap_k, dtype=float), snapshots=snap_u,
                              section_x=section.x.copy(), static_loads=static, engine=engine)


#: steps per chunk of the per-step inputs (and per call of the compiled loop)
CHUNK = 4000


@dataclass
class _Drive:
    """What a step needs that does not depend on the solution, for any steps k: the contact
    positions xc [m] (n_c, k.size), the irregularity under them r [m] and the load ramp factor."""

    h: float
    x0: float
    v: float
    offsets: np.ndarray
    ramp: float
    irregularities: list

    def chunk(self, k) -> tuple:
        t = self.h * np.asarray(k, dtype=float)
        xc = self.x0 + self.v * t[None, :] + self.offsets[:, None]
        r = np.zeros_like(xc)
        for i, ri in enumerate(self.irregularities):
            if ri is not None:
                r[i] = np.asarray(ri(xc[i]), dtype=float)
        ramp_f = np.where(t < self.ramp, 0.5 * (1.0 - np.cos(np.pi * t / max(self.ramp, 1e-300))), 1.0)
        return xc, r, ramp_f


def _engine(engine, section, note=None) -> str:
    """The engine that runs: "c", "numba" or "numpy" (``simulate``); ``note(text)``: told when the C loop is
    built (the first run on a machine)."""
    if engine == "numpy":
        return engine
    from . import compiled

    name = "compiled" if engine == "auto" else engine
    why = compiled.unsupported(section, name, note)
    if why is None:
        return compiled.backend(name)[0]
    if engine != "auto":
        raise ParameterError(f"engine {engine!r} cannot run this case: {why}")
    return "numpy"


def _run_numpy(stepper, drive, hold, snap_k, n, every, progress):
    """The step loop in NumPy: (F, w, q, snapshots), every ``every``-th step kept."""
    section, sysv = stepper.sec, stepper.vehicle.sys
    n_c, n_out = len(drive.offsets), n // every + 1
    F = np.zeros((n_c, n_out))
    w = np.zeros((n_c, n_out))
    q = np.zeros((len(sysv.names), n_out))
    q[:, 0] = stepper.vehicle.qv[0]
    snaps = {0: np.zeros(section.x.size)}
    F_prev = F_prev2 = np.zeros(n_c)  # the last two steps' contact forces (the Newton's start: ``newton_start``)
    for k0 in range(1, n + 1, CHUNK):
        ks = np.arange(k0, min(k0 + CHUNK, n + 1))
        xc, r, ramp_f = drive.chunk(ks)
        for j, k in enumerate(ks):
            f_ext = sysv.f + (1.0 - ramp_f[j]) * hold
            Fk, wk, qk = stepper.step(xc[:, j], r[:, j], f_ext, newton_start(F_prev, F_prev2))
            F_prev, F_prev2 = Fk, F_prev
            if k % every == 0:
                F[:, k // every], w[:, k // every], q[:, k // every] = Fk, wk, qk
            if k in snap_k:
                snaps[k] = section.u[0:section.n_rail:2].copy()
            progress()
    return F, w, q, np.array([snaps[k] for k in snap_k]).reshape(len(snap_k), section.x.size)


class VehicleIntegrator:
    """A linear vehicle stepped by Newmark's average acceleration with the
    contact forces F [N] (upward on the wheels) at the step end: ``predict(f)``
    the step without them, ``commit(q0, F)`` the step taken; ``G`` the response
    of the DOFs to unit contact forces, ``B`` picks the wheels."""

    def __init__(self, sysv, h):
        self.sys, self.h = sysv, h
        B = np.zeros((len(sysv.names), sysv.n_contacts))
        B[list(sysv.contact_dofs), np.arange(sysv.n_contacts)] = 1.0
        self.B = B
        self.A_inv = np.linalg.inv(sysv.K + 2.0 / h * sysv.C + 4.0 / h**2 * sysv.M)
        self.G = self.A_inv @ B  # the vehicle's response to upward unit contact forces
        n_q = len(sysv.names)
        self.qv = [np.zeros(n_q), np.zeros(n_q), np.zeros(n_q)]  # q, q', q''

    def start_static(self) -> np.ndarray:
        """Put the suspended DOFs in their static equilibrium with the wheels held at 0;
        returns the holding force on the wheels (the external load that keeps them there)."""
        sysv = self.sys
        c = list(sysv.contact_dofs)
        s_ = [i for i in range(len(sysv.names)) if i not in c]
        q = np.zeros(len(sysv.names))
        if s_:
            q[s_] = np.linalg.solve(sysv.K[np.ix_(s_, s_)], sysv.f[s_])
        self.qv = [q, np.zeros_like(q), np.zeros_like(q)]
        return sysv.K @ q - sysv.f  # zero on the suspended DOFs

    def predict(self, f_ext) -> np.ndarray:
        """The DOFs at the step end under the external load f_ext [N] without contact forces."""
        h, (q, dq, ddq) = self.h, self.qv
        return self.A_inv @ (f_ext + self.sys.M @ (4.0 / h**2 * q + 4.0 / h * dq + ddq)
                             + self.sys.C @ (2.0 / h * q + dq))

    def commit(self, q0, F) -> np.ndarray:
        """Take the step: q = q0 - G F; returns q."""
        h, (q, dq, ddq) = self.h, self.qv
        q1 = q0 - self.G @ F
        dq1 = 2.0 / h * (q1 - q) - dq
        ddq1 = 4.0 / h**2 * (q1 - q) - 4.0 / h * dq - ddq
        self.qv = [q1, dq1, ddq1]
        return q1


class _Stepper:
    """One implicit step of vehicle + contacts + section (module docstring)."""

    def __init__(self, section, sysv, h):
        self.sec, self.vehicle = section, VehicleIntegrator(sysv, h)
        self.k_H = np.asarray(sysv.k_H, dtype=float)

    def step(self, xc, r, f_ext, F_prev):
        veh, sec = self.vehicle, self.sec
        rail = rail_response(sec, xc, np.zeros(sec.n_dof))
        q0 = veh.predict(f_ext)
        F = hertz_forces(veh.B.T @ q0 - rail.w0 - r, rail.C + veh.B.T @ veh.G, self.k_H, F_prev)
        w = rail.commit(F)
        return F, w, veh.commit(q0, F)


@dataclass
class RailResponse:
    """The rail's next step as an affine function of the contact forces F [N]
    (``rail_response``): w = w0 + C F under the contacts [m]; ``commit(F)``
    takes the step (u = u0 + A^-1 sum N_i F_i: one solve) and returns w."""

    section: object
    u0: np.ndarray
    g: list
    N: list
    dofs: list
    loc: np.ndarray
    w0: np.ndarray
    C: np.ndarray

    def commit(self, F) -> np.ndarray:
        load = np.zeros(self.u0.size)  # the contact forces on their windows: one more solve
        for N, d, f in zip(self.N, self.dofs, F):
            load[d] += N * f
        u = self.u0 + self.section.solve_load(load)
        self.section.commit(u)
        return np.array([N @ u[d] for N, d in zip(self.N, self.dofs)]) + self.loc * F


def rail_response(section, xc, f) -> RailResponse:
    """The section's next step under the nodal loads f plus unit contact forces at
    xc [m] (each spread over the mesh and read by the section's ``contact`` kernel, plus its
    local compliance): one solve with its factorised matrix, and the unit responses of the DOFs
    under the contacts (``TrackSection.unit_responses``: new solves only for DOFs a contact
    reaches for the first time)."""
    u0 = section.trial(f)
    dofs, Ns, gs, loc = [], [], [], np.zeros(len(xc))
    for i, x in enumerate(xc):
        first, N, loc[i] = section.contact.at(x)
        dofs.append(slice(first, first + N.size))
        Ns.append(N)
        gs.append(section.unit_responses(first, N.size) @ N)
    n_c = len(xc)
    C = np.array([[Ns[i] @ gs[j][dofs[i]] for j in range(n_c)] for i in range(n_c)]) + np.diag(loc)
    w0 = np.array([Ns[i] @ u0[dofs[i]] for i in range(n_c)])
    return RailResponse(section, u0, gs, Ns, dofs, loc, w0, C)


def rolling_wheel_response(section, wheel, *, speed: float, x0: float, t_end: float, ramp: float = 0.0,
                           irregularity=None) -> dict:
    """The wheel rolling from x0 [m] (section coordinates) at ``speed`` [m/s]
    over ``section`` (a ``TrackSection``); its static load ramped in over
    ``ramp`` [s] (raised cosine); ``irregularity`` r(x) [m] (default none).
    Returns arrays t, x (contact point), F (contact force [N]), z (wheel [m]),
    w (rail under the contact point [m]). (``simulate`` with one wheel, a ``vehicles.Wheel``.)"""
    res = simulate(section, wheel, speed=speed, x0=x0, t_end=t_end, ramp=ramp, irregularity=irregularity)
    return {"t": res.t, "x": res.x, "F": res.F[0], "z": res.q[0], "w": res.w[0]}
