"""The vehicle-track step loop compiled (docs/vehicle-track.md, "Speed"): the arrays of a run and the
loop's backends, the project's C (``c_loop``, built once per machine with its C compiler) or Numba
(``numba_loop``, where there is no compiler), the same step function for function.

The same step as ``solver`` (the NumPy path, which stays the reference): per step
the rail's trial under the ends' history forces (the product with M by its band diagonals,
the damping's few entries; then the solve on a middle block of the band's unknowns that holds the
wheels' windows: the unknowns before it go forward through the factor ``TrackSection`` made, those
after it through the factor of the band reversed, side by side, ``_sweep_pair``, and the block through
its Schur complement S = S_U^T S_U, made again when a window leaves it, ``_middle``), the block's
forward sweep of the trial's right-hand side together with the wheels' load vectors (``_block_forward``),
whose dot products are the contact compliance and the trial's rail under the wheels (``_contacts``),
the vehicle's prediction, the Hertz contact forces (one monotone scalar equation per wheel, Newton's
method with a backtracking line search for several, as ``solver.hertz_forces``), then the step taken:
the block's backward sweep with the contact forces and the sweeps taken back out of it through both
factors, the ends' state s <- P s + Q q_end (``EndBoundary.linear_super_element``), Newmark's
velocities and accelerations (docs/vehicle-track.md, "What a step sweeps"); the names are
``numba_loop``'s functions and steps.c's.
Every per-step quantity that does not depend on the solution (each wheel's load vector and
local compliance, the irregularity, the ramp) is computed a chunk of steps ahead by
``LoadKernel.at_many`` of the section's ``contact``.

Both backends give the NumPy path's results to rounding (tests/test_vehicle_track_compiled.py).
Numba is an optional dependency (``pip install infinite-beam[fast]``); with neither a compiler nor
Numba ``simulate`` takes the NumPy path.
"""
from __future__ import annotations

import importlib.util
import sys

import numpy as np

from ..exceptions import ParameterError

__all__ = ["BACKENDS", "available", "backend", "unsupported", "run_compiled", "band_rows", "factor_rows",
           "sweep_rows", "KD"]

#: the compiled loop's backends, in the order "compiled" takes them (``backend``)
BACKENDS = ("c", "numba")

#: the middle block's unknowns behind the wheels' windows and ahead of them (in the direction they left the
#: last block by) when it is made (``_steps``: passed to either backend with each chunk, so that neither keeps
#: a copy): made again when a window leaves it, about every
#: MIDDLE_AHEAD / 0.08 steps at 40 m/s and 5e-5 s
MIDDLE_BEHIND, MIDDLE_AHEAD = 8, 40

#: the band of the compiled loop: the section's step matrix in node order has bandwidth 4 (per node
#: the sleeper, w, phi) or 3 (no sleepers); narrower bands are padded with zeros, which changes no sum
KD = 4

#: the diagonals each side of the ends' state matrices' band (``_state_rows``: the modes' 2 x 2 blocks pair
#: the states j and j + 2)
PW = 2


def _why_not(name: str, note=None) -> str | None:
    """Why backend ``name`` cannot run in this process (None: it can)."""
    if name == "c":
        from . import c_loop

        return c_loop.unavailable(note)
    return None if importlib.util.find_spec("numba") else "Numba is not installed (pip install infinite-beam[fast])"


def backend(name: str = "compiled", note=None) -> tuple[str | None, str | None]:
    """(the backend that runs, None) for ``name`` "c", "numba" or "compiled" (the first of ``BACKENDS`` that
    can run here), or (None, why not). ``note(text)``: told when the C loop is built."""
    names = BACKENDS if name == "compiled" else (name,)
    why = []
    for b in names:
        w = _why_not(b, note)
        if w is None:
            return b, None
        why.append(w)
    return None, "; ".join(why)


def available() -> bool:
    """True when a backend of the compiled loop can run here (``backend``)."""
    return backend()[0] is not None


def unsupported(section, name: str = "compiled", note=None) -> str | None:
    """Why the compiled loop (backend ``name``: ``backend``) cannot step ``section`` (None: it can);
    ``note(text)``: told when the C loop is built."""
    why = backend(name, note)[1]
    if why is not None:
        return why
    try:
        d = section.linear_description()
    except ParameterError as exc:  # the reason, by name
        return str(exc)
    if d["bandwidth"] > KD:
        return f"the step matrix's bandwidth is {d['bandwidth']} (the compiled loop takes at most {KD})"
    return None


def band_rows(X, rows, pos):
    """The sparse matrix X on the band's unknowns as (n_band, 2 KD + 1) rows: B[i, t] = X[rows[i],
    rows[i + t - KD]] (entries outside the band refused)."""
    X = X.tocoo()
    i, j = pos[X.row], pos[X.col]
    keep = (i < rows.size) & (j < rows.size) & (X.data != 0.0)
    i, j, val = i[keep], j[keep], X.data[keep]
    if np.any(np.abs(j - i) > KD):
        raise ValueError("a matrix entry lies outside the band")
    B = np.zeros((rows.size, 2 * KD + 1))
    np.add.at(B, (i, j - i + KD), val)
    return B


def factor_rows(U, kd):
    """(L, R, 1 / diag U) of the LAPACK factor (upper storage U[kd + i - j, j] = U_ij) padded to
    the band KD: L[j, t] = U_(j-KD+t, j), R[i, t] = U_(i, i+t), zero outside the matrix."""
    nb = U.shape[1]
    L = np.zeros((nb, KD + 1))
    for t in range(KD + 1):
        r = kd - KD + t
        if r >= 0:
            L[KD - t:, t] = U[r, KD - t:]
    R = np.zeros((nb, KD + 1))
    for t in range(KD + 1):
        R[:nb - t, t] = L[t:, KD - t]
    return L, R, 1.0 / L[:, KD]


def sweep_rows(U, kd):
    """``factor_rows`` in the form the compiled sweeps take: each row of L and R divided by its diagonal
    entry (so that a sweep's recursion is one multiply-add long), and 1 / diag U."""
    L, R, dinv = factor_rows(U, kd)
    return L * dinv[:, None], R * dinv[:, None], dinv


def twisted_rows(U, kd):
    """What the step's solve with a middle block needs besides ``sweep_rows`` (docs/vehicle-track.md,
    "What a step sweeps"): R0, the factor's rows undivided (R0[i, t] = U_(i, i+t)); Ab, the band of
    A = U^T U (Ab[i, t] = A_(i, i+t)); and the factor V of the band reversed (A = V^T V, V lower
    triangular), its rows in the unknowns' order: in the sweeps' form (VL, VR, Vdinv) for
    ``_sweep_up`` (V^-T b, from the band's last unknown) and ``_sweep_down`` (V^-1 z) as U's, and
    undivided (V0[i, s] = V_(i, i-s))."""
    import scipy.linalg

    nb = U.shape[1]
    R0 = factor_rows(U, kd)[1]
    Ab = np.zeros((nb, KD + 1))
    for t in range(KD + 1):
        for s in range(KD + 1 - t):  # A_(i, i+t) = sum over r = i - s of U_(r, i) U_(r, i+t)
            i = np.arange(s, nb - t)
            Ab[i, t] += R0[i - s, s] * R0[i - s, s + t]
    ab = np.zeros((KD + 1, nb))  # A reversed in LAPACK's upper band storage: ab[KD + i - j, j] = A'_(i, j)
    for t in range(KD + 1):
        i = np.arange(nb - t)
        ab[KD - t, i + t] = Ab[nb - 1 - i - t, t]
    Ur = scipy.linalg.cholesky_banded(ab, lower=False)  # V_(i, j) = Ur_(n-1-i, n-1-j)
    Lr, Rr, dinvr = sweep_rows(Ur, KD)
    # reversed back to the unknowns' order, V's forward sweep (from the band's end) takes the form of U's
    # backward one and the other way round: row i of VR is row n-1-i of Lr, its terms in reverse order
    flip = lambda X: np.ascontiguousarray(X[::-1, ::-1])  # noqa: E731
    return R0, Ab, flip(Rr), flip(Lr), np.ascontiguousarray(dinvr[::-1]), \
        np.ascontiguousarray(factor_rows(Ur, KD)[1][::-1])


def _state_rows(P, Q, n_s: int) -> tuple:
    """The ends' state update s <- P s + Q q_end (``EndBoundary.linear_super_element``; each P n_s x n_s and
    mostly zero: for the end fits made so far the modes' 2 x 2 blocks on the diagonals -2, 0 and 2, and two
    dense columns, the last step's end displacement and rotation; the periodic end's M = 120 makes n_s about
    250) as rows of coefficients over the states, for loops that vectorise (``_commit``): D (n_ends,
    2 PW + 3 + n_dc, n_s), D[e, t, j] = P_(j, j+t-PW) for the band's diagonals t = 0 .. 2 PW, then Q's two
    columns, then the n_dc columns of P with more than n_s / 8 entries outside the band (their indices dc
    (n_ends, n_dc); padded with zeros); the entries left by themselves: ptr (n_ends + 1) into rc (rows,
    columns) and val. Each entry of P is taken once, so the sums are the dense ones but for the order."""
    n_e = len(P)
    nd = 2 * PW + 1
    band, cols, rest = [], [], []
    for Pe in P:
        i, j = np.nonzero(Pe)
        inb = np.abs(j - i) <= PW
        out_cols = np.bincount(j[~inb], minlength=n_s)
        dense = np.nonzero(out_cols > n_s / 8)[0]
        band.append((i[inb], j[inb]))
        cols.append(dense)
        left = ~inb & ~np.isin(j, dense)
        rest.append((i[left], j[left], Pe[i[left], j[left]]))
    n_dc = max((c.size for c in cols), default=0)
    D = np.zeros((n_e, nd + 2 + n_dc, n_s))
    dc = np.zeros((n_e, n_dc), dtype=np.int64)
    for e in range(n_e):
        i, j = band[e]
        D[e, j - i + PW, i] = P[e][i, j]
        D[e, nd:nd + 2] = Q[e].T
        for c, col in enumerate(cols[e]):
            dc[e, c] = col
            keep = np.abs(np.arange(n_s) - col) > PW  # (the band's entries are the band's)
            D[e, nd + 2 + c, keep] = P[e][keep, col]
    ptr = np.cumsum([0] + [r[0].size for r in rest]).astype(np.int64)
    rc = np.concatenate([np.column_stack(r[:2]) for r in rest] or [np.zeros((0, 2))]).astype(np.int64).reshape(-1, 2)
    val = np.concatenate([r[2] for r in rest] or [np.zeros(0)]).astype(float)
    return D, dc, ptr, rc, val


def _mass_and_damping(section, rows, pos) -> tuple:
    """M and C for ``_rail_trial``: MT (2, KD + 1, n_band + KD), their upper band diagonals (both are symmetric),
    KD zeros in front, MT[j, t, KD + i] = X_(i, i+t); the damping as a list of its entries (C_ij rows and
    columns, C_v values) when it has few (pads, ballast: fewer than the band's unknowns), and then MT[1] = 0,
    else by its diagonals too (c_band; a viscous bed, every node's: as a list it took 4 of the 8 us of a
    step on a 622-unknown section)."""
    nb = rows.size
    MT = np.zeros((2, KD + 1, nb + KD))
    MT[0, :, KD:] = band_rows(section.M, rows, pos)[:, KD:].T
    Cb = band_rows(section.C, rows, pos)
    ci, ct = np.nonzero(Cb)
    c_band = ci.size > nb
    if c_band:
        MT[1, :, KD:] = Cb[:, KD:].T
        ci, ct = ci[:0], ct[:0]
    return MT, np.column_stack([ci, ci + ct - KD]).astype(np.int64), Cb[ci, ct], c_band


def steps_function(name: str):
    """The loop of backend ``name`` ("c" or "numba"): ``numba_loop._steps``'s arguments and return value."""
    if name == "c":
        from . import c_loop

        return c_loop.steps
    from . import numba_loop

    return numba_loop._steps


def run_compiled(section, vehicle, *, drive, hold, snap_k, n, every=1, progress=None, note=None, loop="c"):
    """Run the n steps of ``solver.simulate`` compiled by backend ``loop`` ("c" or "numba", ``backend``);
    returns (F, w, q, snapshots) as the NumPy path fills them (every ``every``-th step; ``vehicle`` a
    ``VehicleIntegrator`` after ``start_static``; ``drive`` the per-step inputs, made a chunk at a time) and leaves the section
    and the vehicle in the state of the last step. The loop runs on the band's unknowns (the
    section's DOFs in the factor's order; a held DOF maps to a slot that stays 0). ``progress(k)``:
    k more steps done; ``note(text)``: a status line (the progress bar's), told when the loop is
    about to be loaded or compiled."""
    from .solver import CHUNK, ContactSolveError

    d = section.linear_description()
    rows = d["rows"]
    nb = rows.size
    pos = np.full(section.n_dof, nb, dtype=np.int64)
    pos[rows] = np.arange(nb)
    L, R, dinv = sweep_rows(d["U"], d["bandwidth"])
    R0, Ab, VL, VR, Vdinv, V0 = twisted_rows(d["U"], d["bandwidth"])
    S_L, S_R, S_dinv, S_U, S_b = (np.zeros((nb, KD + 1)), np.zeros((nb, KD + 1)), np.zeros(nb), np.zeros((nb, KD + 1)),
                                  np.zeros((nb, KD + 1)))  # the middle block's factor (``_middle``)
    seg = np.array([-1, -1], dtype=np.int64)  # the middle block [p, q) of the band's unknowns (-1: none yet)
    MT, C_ij, C_v, c_band = _mass_and_damping(section, rows, pos)
    n_c = drive.offsets.size
    ends = d["ends"]
    n_s = max((H.shape[1] for _, H, _, _ in ends), default=0)
    E_pos = np.array([[pos[o], pos[o + 1]] for o, *_ in ends], dtype=np.int64).reshape(len(ends), 2)
    E_H = np.zeros((len(ends), 2, n_s))
    E_P, E_Q = [], []
    for j, (_, H, P, Q) in enumerate(ends):
        E_H[j] = H
        E_P.append(np.pad(P, ((0, n_s - P.shape[0]), (0, n_s - P.shape[1]))))
        E_Q.append(np.pad(Q, ((0, n_s - Q.shape[0]), (0, 0))))
    E_D, E_dc, P_ptr, P_rc, P_val = _state_rows(E_P, E_Q, n_s)
    st = section.step_state()
    u, v, a = (np.append(st[k][rows], 0.0) for k in ("u", "v", "a"))  # + the held slot
    E_s = np.array(st["ends"], dtype=float).reshape(len(ends), n_s)
    sysv = vehicle.sys
    qv = np.array(vehicle.qv, dtype=float)  # (3, n_q): q, q', q''
    n_out = n // every + 1
    F = np.zeros((n_c, n_out))
    w = np.zeros((n_c, n_out))
    q = np.zeros((qv.shape[1], n_out))
    q[:, 0] = qv[0]
    snap_k = np.asarray(snap_k, dtype=np.int64)
    snaps = np.zeros((snap_k.size, section.x.size))
    Fp = np.zeros((2, n_c))  # the last two steps' contact forces (the Newton's start: ``solver.newton_start``)
    if loop == "numba" and note is not None and f"{__package__}.numba_loop" not in sys.modules:
        note("loading the compiled loop (the first run on a machine compiles it: about 20 s)")
    _steps = steps_function(loop)
    for k0 in range(1, n + 1, CHUNK):
        k1 = min(k0 + CHUNK, n + 1)
        xc, r, ramp_f = drive.chunk(np.arange(k0, k1))
        e, N, loc = (np.ascontiguousarray(x) for x in section.contact.at_many(xc))  # first DOFs, load vectors
        r = np.ascontiguousarray(r, dtype=float)  # (n_c, chunk, window), C-ordered for either loop
        bad = _steps(k0, k1, every, section.h, MT, C_ij, C_v, c_band, L, R, dinv, R0, Ab, VL, VR, Vdinv, V0, S_L, S_R, S_dinv,
                     S_U, S_b, seg, pos, E_pos, E_H, E_D, E_dc, P_ptr, P_rc, P_val, E_s, u, v, a,
                     e, N, loc, r, vehicle.A_inv, sysv.M, sysv.C, vehicle.G,
                     np.asarray(sysv.contact_dofs, dtype=np.int64), np.asarray(sysv.f, dtype=float),
                     np.asarray(hold, dtype=float), ramp_f, np.asarray(sysv.k_H, dtype=float), qv, snap_k,
                     snaps, Fp, F, w, q, MIDDLE_BEHIND, MIDDLE_AHEAD)
        if bad < 0:  # (the Schur complement of a positive definite matrix is one: only rounding could do this)
            raise ParameterError(f"the step matrix's block under the wheels lost positive definiteness at step {-bad} "
                                 f"(t = {-bad * section.h:g} s)")
        if bad:
            raise ContactSolveError(f"the contact forces did not converge at step {bad} (t = {bad * section.h:g} s)")
        if note is not None and k0 == 1:
            note("")
        if progress is not None:
            progress(k1 - k0)
    full = [np.zeros(section.n_dof) for _ in range(3)]
    for x, y in zip(full, (u, v, a)):
        x[rows] = y[:nb]
    section.set_step_state({"u": full[0], "v": full[1], "a": full[2], "n_steps": n, "ends": list(E_s)})
    vehicle.qv = [qv[0].copy(), qv[1].copy(), qv[2].copy()]
    return F, w, q, snaps


