"""The vehicle-track step loop compiled with Numba: the step of ``compiled`` (its module docstring says
what a step does; ``run_compiled`` makes the arrays and calls ``_steps`` a chunk of steps at a time), the
backend "numba" there, for machines without a C compiler (the project's C loop, ``c_loop``, is the same
step function for function and starts without Numba's import and its first load, 0.45-0.65 s a process).

The whole loop runs in one compiled function, the step's functions inlined into it (``inline="always"``:
a call took two atomic reference counts per array passed; no array views in the step for the same
reason, and loops from a variable start on unsigned counters, which Numba does not wrap around;
``cache=True``: compiled once per machine, then loaded from Numba's cache; ``nogil``: a study's worker
threads step cases side by side, ``sweep.local_workers``).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .compiled import KD, PW

@njit(cache=True, inline="always")
def _sweep_down(L, dinv, b, y, i0, i1, r1, r2, r3, r4):
    """y_i = b_i / U_ii - sum_t U_(i-t, i) y_(i-t) / U_ii for i = i0 .. i1 - 1 (y = U^-T b; ``sweep_rows``:
    L[j, t] = U_(j-4+t, j) / U_jj, zero outside the matrix; dinv = 1 / diag U), with y_(i0 - t) = r_t
    the values before the range (zero: a b that is zero before i0; b may be y). The last four unknowns
    stay in registers and the newest is taken last: the recursion's latency is one multiply-add per
    unknown (with the division by the diagonal inside it, two: 1.5 times slower)."""
    y0, y1, y2, y3 = r4, r3, r2, r1
    for j in range(i0, i1):
        yn = b[j] * dinv[j] - L[j, 0] * y0 - L[j, 1] * y1 - L[j, 2] * y2 - L[j, 3] * y3
        y[j] = yn
        y0, y1, y2, y3 = y1, y2, y3, yn

@njit(cache=True, inline="always")
def _sweep_up(R, dinv, b, y, i1, i0, r1, r2, r3, r4):
    """y_i = b_i / U_ii - sum_t U_(i, i+t) y_(i+t) / U_ii for i = i1 - 1 down to i0 (y = U^-1 b;
    ``sweep_rows``: R[i, t] = U_(i, i+t) / U_ii), with y_(i1 - 1 + t) = r_t the values after the range;
    as ``_sweep_down``."""
    y0, y1, y2, y3 = r4, r3, r2, r1
    for i in range(i1 - 1, i0 - 1, -1):
        yn = b[i] * dinv[i] - R[i, 4] * y0 - R[i, 3] * y1 - R[i, 2] * y2 - R[i, 1] * y3
        y[i] = yn
        y0, y1, y2, y3 = y1, y2, y3, yn

@njit(cache=True, inline="always")
def _sweep_pair(Ld, dd, Ru, du, b, y, d0, d1, u1, u0, rd1, rd2, rd3, rd4, ru1, ru2, ru3, ru4):
    """``_sweep_down`` over d0 .. d1 - 1 (Ld, dd; y_(d0 - t) = rd_t) and ``_sweep_up`` from u1 - 1 down to
    u0 (Ru, du; y_(u1 - 1 + t) = ru_t) at once, for ranges that do not meet (the unknowns before the middle
    block and after it): the two recursions interleaved run in the latency of the longer one
    (``_sweep_down2``)."""
    a0, a1, a2, a3 = rd4, rd3, rd2, rd1
    c0, c1, c2, c3 = ru4, ru3, ru2, ru1
    m = min(d1 - d0, u1 - u0)
    od, ou = np.uint64(d0), np.uint64(u1 - 1)  # (unsigned indices: ``_dot``; the two recursions side by side
    for k in range(np.uint64(m)):  # fill the core's issue width, and the wrap-around took a fifth of it)
        j, i = od + k, ou - k
        an = b[j] * dd[j] - Ld[j, 0] * a0 - Ld[j, 1] * a1 - Ld[j, 2] * a2 - Ld[j, 3] * a3
        cn = b[i] * du[i] - Ru[i, 4] * c0 - Ru[i, 3] * c1 - Ru[i, 2] * c2 - Ru[i, 1] * c3
        y[j] = an
        y[i] = cn
        a0, a1, a2, a3 = a1, a2, a3, an
        c0, c1, c2, c3 = c1, c2, c3, cn
    _sweep_down(Ld, dd, b, y, d0 + m, d1, a3, a2, a1, a0)
    _sweep_up(Ru, du, b, y, u1 - m, u0, c3, c2, c1, c0)

@njit(cache=True)
def _band_solve(L, R, dinv, b, y):
    """y = A^-1 b, A = U^T U of bandwidth KD = 4: one forward and one backward sweep of the band."""
    n = dinv.size
    _sweep_down(L, dinv, b, y, 0, n, 0.0, 0.0, 0.0, 0.0)
    _sweep_up(R, dinv, y, y, n, 0, 0.0, 0.0, 0.0, 0.0)

@njit(cache=True)
def _middle(Ab, R0, V0, p, q, Sb, SU, SL, SR, Sdinv):
    """The Schur complement S of the unknowns outside [p, q) (S = A_MM - U_TM^T U_TM - V_BM^T V_BM: T
    before p, B from q, which A does not couple) and its banded Cholesky factor in the sweeps' form
    (SL, SR, Sdinv on the rows p .. q - 1; zero outside the block). False if S is not positive definite."""
    n = Ab.shape[0]
    for i in range(p, q):
        for t in range(KD + 1):
            Sb[i, t] = Ab[i, t] if i + t < q else 0.0
    for r in range(max(0, p - KD), p):  # the rows of U before p reach the block's first columns
        for c1 in range(p, min(r + KD + 1, q)):
            for c2 in range(c1, min(r + KD + 1, q)):
                Sb[c1, c2 - c1] -= R0[r, c1 - r] * R0[r, c2 - r]
    for r in range(q, min(n, q + KD)):  # the rows of V from q reach its last columns: V_(r, c) = V0[r, r-c]
        for c1 in range(max(p, r - KD), q):
            for c2 in range(c1, q):
                Sb[c1, c2 - c1] -= V0[r, r - c1] * V0[r, r - c2]
    for j in range(p, q):  # S = SU^T SU, SU[j, t] = SU_(j, j+t)
        d = Sb[j, 0]
        for r in range(max(p, j - KD), j):
            d -= SU[r, j - r] * SU[r, j - r]
        if not d > 0.0:
            return False
        d = np.sqrt(d)
        SU[j, 0] = d
        for t in range(1, KD + 1):
            c = j + t
            e = 0.0
            if c < q:
                e = Sb[j, t]
                for r in range(max(p, c - KD), j):
                    e -= SU[r, j - r] * SU[r, c - r]
                e /= d
            SU[j, t] = e
    for j in range(p, q):  # the sweeps' form (``sweep_rows``)
        Sdinv[j] = 1.0 / SU[j, 0]
        for t in range(KD + 1):
            SR[j, t] = SU[j, t] * Sdinv[j]
            r = j - KD + t
            SL[j, t] = SU[r, KD - t] * Sdinv[j] if r >= p else 0.0
    return True

@njit(cache=True, inline="always")
def _sweep_down2(L, dinv, Y, a, b, i0, i1):
    """``_sweep_down`` of the rows a and b of Y at once, in place, from zero before i0 (a second recursion
    beside the first runs in the first's latency: two cost what one does, measured; three 1.45 times)."""
    a0 = a1 = a2 = a3 = 0.0
    b0 = b1 = b2 = b3 = 0.0
    o = np.uint64(i0)  # (unsigned indices: ``_sweep_pair``)
    for k in range(np.uint64(max(i1 - i0, 0))):
        j = o + k
        l0, l1, l2, l3, dj = L[j, 0], L[j, 1], L[j, 2], L[j, 3], dinv[j]
        an = Y[a, j] * dj - l0 * a0 - l1 * a1 - l2 * a2 - l3 * a3
        bn = Y[b, j] * dj - l0 * b0 - l1 * b1 - l2 * b2 - l3 * b3
        Y[a, j] = an
        Y[b, j] = bn
        a0, a1, a2, a3 = a1, a2, a3, an
        b0, b1, b2, b3 = b1, b2, b3, bn

@njit(cache=True, inline="always")
def _dot(Z, a, b, i0, i1):
    """sum of Z_ai Z_bi over i = i0 .. i1 - 1 (inlined into ``_contacts``, whose fastmath lets it vectorise:
    in any order). The index is unsigned: one from a variable start might be negative, and Numba's
    wrap-around for it kept the loop scalar (five times slower, measured); a slice would do too, but each
    view of an array takes two atomic reference counts (in the step loop's profile they were a fifth of
    its time), so the loop takes none."""
    s = 0.0
    o = np.uint64(i0)
    for k in range(np.uint64(max(i1 - i0, 0))):
        s += Z[a, o + k] * Z[b, o + k]
    return s

@njit(cache=True, inline="always")
def _residual(d0, Cm, kH, F, work, o, ro, xr):
    """work[o] = x - k_H max(d0 - Cm x, 0)^1.5 (the power as s sqrt(s): a fifth of pow's time) and work[ro]
    = sqrt(max(d0 - Cm x, 0)), which the Jacobian takes, for x = F (xr < 0) or work[xr]; returns
    work[o]'s Euclidean norm."""
    n_c, norm = d0.size, 0.0
    for i in range(n_c):
        s = d0[i]
        for j in range(n_c):
            s -= Cm[i, j] * (F[j] if xr < 0 else work[xr, j])
        s = max(s, 0.0)
        r = np.sqrt(s)
        work[ro, i] = r
        g = (F[i] if xr < 0 else work[xr, i]) - kH[i] * (s * r)
        work[o, i] = g
        norm += g * g
    return np.sqrt(norm)

@njit(cache=True, inline="always")
def _solve_small(J, W, b, x):
    """W[x] = J^-1 W[b] by Gaussian elimination with partial pivoting (J, W[b] overwritten; rows of W
    indexed: ``_dot``)."""
    n = J.shape[0]
    for c in range(n):
        p = c
        for i in range(c + 1, n):
            if abs(J[i, c]) > abs(J[p, c]):
                p = i
        for j in range(n):
            J[c, j], J[p, j] = J[p, j], J[c, j]
        W[b, c], W[b, p] = W[b, p], W[b, c]
        for i in range(c + 1, n):
            f = J[i, c] / J[c, c]
            for j in range(c, n):
                J[i, j] -= f * J[c, j]
            W[b, i] -= f * W[b, c]
    for i in range(n - 1, -1, -1):
        s = W[b, i]
        for j in range(i + 1, n):
            s -= J[i, j] * W[x, j]
        W[x, i] = s / J[i, i]

@njit(cache=True, inline="always")
def _hertz(d0, Cm, kH, F_start, F, work, J):
    """The contact forces F = k_H max(d0 - Cm F, 0)^1.5 into F (``solver.hertz_forces``: one
    contact by a bracketed Newton iteration to 1e-14 of d0 / Cm, several by Newton's method
    with a backtracking line search to a residual of 1e-12 of the largest force); False if
    they did not converge; F_start the Newton's start (``solver.newton_start``); work (6, n_c) and J (n_c, n_c) its scratch, made once per chunk (made per
    call, they took 0.04-0.06 us of its 0.6 us at two contacts, measured)."""
    n_c = d0.size
    if n_c == 1:
        m = max(d0[0], 0.0)
        if not np.isfinite(d0[0]) or not np.isfinite(kH[0] * (m * np.sqrt(m))):
            return False
        if d0[0] <= 0.0:
            F[0] = 0.0
            return True
        c, k = Cm[0, 0], kH[0]
        F0 = d0[0] / c
        lo, hi = 0.0, F0
        f = min(max(F_start[0], 0.0), F0)
        tol = 1e-14 * max(F0, 1.0)
        for _ in range(200):
            dlt = max(d0[0] - f * c, 0.0)
            rt = np.sqrt(dlt)
            g = f - k * (dlt * rt)
            if g == 0.0:
                F[0] = f
                return True
            if g < 0.0:
                lo = f
            else:
                hi = f
            fn = f - g / (1.0 + 1.5 * k * rt * c)
            if not (lo < fn < hi):
                fn = 0.5 * (lo + hi)
            if abs(fn - f) <= tol or hi - lo <= tol:
                F[0] = fn
                return True
            f = fn
        return False
    scale = 1.0
    for i in range(n_c):
        m = max(d0[i], 0.0)
        scale = max(scale, kH[i] * (m * np.sqrt(m)))
        F[i] = max(F_start[i], 0.0)
        if not np.isfinite(d0[i]):
            return False
    if not np.isfinite(scale):  # (a compression no contact force can hold: as solver.hertz_forces)
        return False
    # work's rows: 0 the residual g, 1 the trial point's (and the Newton step's right-hand side), 2 the
    # Newton step, 3 the trial point, 4 and 5 the square roots at the point and at the trial point (rows of
    # work indexed, not taken as views: ``_dot``)
    norm = _residual(d0, Cm, kH, F, work, 0, 4, -1)
    for _ in range(100):
        gmax = 0.0
        for i in range(n_c):
            gmax = max(gmax, abs(work[0, i]))
        if gmax <= 1e-12 * scale:
            return True
        for i in range(n_c):
            phi1 = 1.5 * kH[i] * work[4, i]
            for j in range(n_c):
                J[i, j] = phi1 * Cm[i, j] + (1.0 if i == j else 0.0)
            work[1, i] = -work[0, i]
        _solve_small(J, work, 1, 2)
        t = 1.0
        while True:
            for i in range(n_c):
                work[3, i] = F[i] + t * work[2, i]
            norm_t = _residual(d0, Cm, kH, F, work, 1, 5, 3)
            if norm_t <= (1.0 - 1e-4 * t) * norm or t < 1e-10:
                break
            t *= 0.5
        for i in range(n_c):
            F[i] = work[3, i]
            work[0, i] = work[1, i]
            work[4, i] = work[5, i]
        norm = norm_t
    return False

@njit(cache=True, inline="always")
def _rail_trial(h, MT, C_ij, C_v, c_band, L, dinv, R0, VR, Vdinv, V0, p, q, E_pos, E_H, E_s, u, v, x1, extra, yt,
                Z):
    """The rail's next step without contact forces (``TrackSection.trial``) up to the middle block [p, q)
    of the unknowns, which holds the wheels' windows (docs/vehicle-track.md, "What a step sweeps"): its
    right-hand side b, gathered in ``extra`` (the ends' few terms and the damping's listed ones, then the
    products with M, and with C when ``c_band``, by their diagonals, a loop that vectorises; taken inside
    the sweep's recursion it measured 1.4 times slower; left zero), goes forward through the unknowns before the block (yt = U^-T b
    there) and, in the reversed factor, through those after it (yt = V^-T b there); into Z[0] the block's
    right-hand side wM = b_M - U_TM^T yt_T - V_BM^T yt_B (``_block_forward`` takes it on). x1[0] = 4/h^2 u +
    4/h v + a and x1[1] = 2/h u + v padded by the band (``_commit`` leaves them for the next step)."""
    n = dinv.size
    for c in range(C_v.size):
        j = C_ij[c, 1]
        extra[C_ij[c, 0]] += C_v[c] * (2.0 / h * u[j] + v[j])
    for e in range(E_pos.shape[0]):
        for c in range(2):
            s = 0.0
            for j in range(E_s.shape[1]):
                s += E_H[e, c, j] * E_s[e, j]
            extra[E_pos[e, c]] -= s
    # M x1[0] (and C x1[1]) by the upper band diagonals (MT[0, t, KD + i] = M_(i, i+t) = M_(i+t, i); x1 and MT
    # padded by KD in front: vectorised over i; half of the diagonals read, the other half again from the cache,
    # 1-4 rows later)
    for m in range(2 if c_band else 1):
        for i in range(n):
            c = i + KD
            extra[i] += MT[m, 0, c] * x1[m, c] + MT[m, 1, c] * x1[m, c + 1] + MT[m, 2, c] * x1[m, c + 2] \
                + MT[m, 3, c] * x1[m, c + 3] + MT[m, 4, c] * x1[m, c + 4] + MT[m, 1, c - 1] * x1[m, c - 1] \
                + MT[m, 2, c - 2] * x1[m, c - 2] + MT[m, 3, c - 3] * x1[m, c - 3] + MT[m, 4, c - 4] * x1[m, c - 4]
    _sweep_pair(L, dinv, VR, Vdinv, extra, yt, 0, p, n, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    o = np.uint64(p)  # (unsigned: ``_dot``)
    for j in range(np.uint64(q - p)):
        Z[0, o + j] = extra[o + j]
    for r in range(max(0, p - KD), p):
        for c in range(p, min(r + KD + 1, q)):
            Z[0, c] -= R0[r, c - r] * yt[r]
    for r in range(q, min(n, q + KD)):
        for c in range(max(p, r - KD), q):
            Z[0, c] -= V0[r, r - c] * yt[r]
    for i in range(n):
        extra[i] = 0.0

@njit(cache=True, inline="always")
def _block_forward(k, SL, Sdinv, p, q, N, cp, Z, start, order):
    """The forward sweep of the middle block (S = SU^T SU, ``_middle``) for the trial and every wheel at
    once: Z[0] (the block's right-hand side wM, ``_rail_trial``) and Z[1 + i], wheel i's load vector
    N[i, k] on its window cp[i] (``_windows``; a held DOF's slot skipped), become SU^-T of themselves on
    [p, q), two rows to a sweep (``_sweep_down2``), paired in the order of their first nonzero unknown
    start[l] (a wheel's row is zero before its window; order: scratch), each pair from its first's."""
    nb, n_c, W = Sdinv.size, cp.shape[0], cp.shape[1]
    start[0] = p
    for i in range(n_c):
        for j in range(np.uint64(q - p)):
            Z[1 + i, np.uint64(p) + j] = 0.0
        s = q
        for dof in range(W):
            c = cp[i, dof]
            if c < nb:
                Z[1 + i, c] = N[i, k, dof]
                s = min(s, c)
        start[1 + i] = s
    n_l = n_c + 1
    for l in range(n_l):  # the rows by their start (insertion: a few rows; row 0 starts at p, first)
        m = l
        while m > 0 and start[order[m - 1]] > start[l]:
            order[m] = order[m - 1]
            m -= 1
        order[m] = l
    if n_l % 2:  # (Z's spare last row, zero, beside the odd one: a recursion beside another is free)
        order[n_l] = n_l
        start[n_l] = q
    for l in range(0, n_l, 2):
        _sweep_down2(SL, Sdinv, Z, order[l], order[l + 1], start[order[l]], q)

@njit(cache=True, inline="always")
def _windows(k, pos, first, cp, nb):
    """The wheels' windows of step k on the band's nb unknowns into cp (a held DOF: the slot nb);
    returns their first and last unknown (nb and -1 if every one is held)."""
    lo, hi = nb, -1
    for i in range(cp.shape[0]):
        for dof in range(cp.shape[1]):
            p = pos[first[i, k] + dof]
            cp[i, dof] = p
            if p < nb:
                lo = min(lo, p)
                hi = max(hi, p)
    return lo, hi

@njit(cache=True, fastmath={"reassoc", "contract"})  # (not inlined: its dot products take its fastmath)
def _contacts(k, Z, start, q, loc, r, Cm, d0):
    """The rail's side of the contact equations of step k (``solver.rail_response``) from the block's
    forward sweep (``_block_forward``): with S = SU^T SU, wheel i's load vector f_i and z_i = SU^-T f_i,
    the compliance Cm_ij = f_i^T S^-1 f_j = z_i . z_j (plus the local compliance) and the trial's rail
    under wheel i f_i^T S^-1 wM = z_i . Z[0], so d0 = -(w0 + r); the windows' unit responses are never
    formed."""
    n_c = d0.size
    for i in range(n_c):
        d0[i] = -_dot(Z, 1 + i, 0, start[1 + i], q) - r[i, k]
        for j in range(i, n_c):  # (Cm is symmetric)
            s = _dot(Z, 1 + i, 1 + j, max(start[1 + i], start[1 + j]), q)
            Cm[j, i] = s
            Cm[i, j] = s + (loc[i, k] if i == j else 0.0)

@njit(cache=True, inline="always")
def _vehicle_predict(h, f_ext, A_inv, Mv, Cv, qv, rv, q0):
    """q0: the vehicle's step without contact forces (``VehicleIntegrator.predict``)."""
    n_q = q0.size
    for i in range(n_q):
        s = f_ext[i]
        for j in range(n_q):
            s += Mv[i, j] * (4.0 / h**2 * qv[0, j] + 4.0 / h * qv[1, j] + qv[2, j]) \
                + Cv[i, j] * (2.0 / h * qv[0, j] + qv[1, j])
        rv[i] = s
    for i in range(n_q):
        s = 0.0
        for j in range(n_q):
            s += A_inv[i, j] * rv[j]
        q0[i] = s

@njit(cache=True, inline="always")
def _commit(h, F, Z, start, p, q, R, dinv, VL, Vdinv, SR, Sdinv, yt, gc, u, v, a, x1, E_pos, E_D, E_dc, P_ptr,
            P_rc, P_val, E_s, sn, q0, Gv, qv):
    """Take the step with the contact forces F: the rail on the middle block u_M = S^-1 (wM + sum_i f_i F_i)
    = SU^-1 (Z[0] + sum_i F_i Z[1 + i]) (``_block_forward``: one backward sweep of the block), then out
    of it through the sweeps ``_rail_trial`` took in (the factor's backward sweep before the block, the
    reversed factor's after it; ``TrackSection.commit``), and the next step's x1, its ends, the vehicle
    (``VehicleIntegrator.commit``)."""
    nb, n_c, n_s = u.size - 1, F.size, E_s.shape[1]
    c4, c2, c4h = 4.0 / (h * h), 2.0 / h, 4.0 / h
    o = np.uint64(p)  # (unsigned: ``_dot``)
    for j in range(np.uint64(q - p)):
        gc[o + j] = Z[0, o + j]
    for i in range(n_c):
        f, o = F[i], np.uint64(start[1 + i])
        for j in range(np.uint64(max(q - start[1 + i], 0))):
            gc[o + j] += f * Z[1 + i, o + j]
    _sweep_up(SR, Sdinv, gc, gc, q, p, 0.0, 0.0, 0.0, 0.0)
    _sweep_pair(VL, Vdinv, R, dinv, yt, gc, q, nb, p, 0, gc[q - 1], gc[q - 2], gc[q - 3], gc[q - 4], gc[p], gc[p + 1],
                gc[p + 2], gc[p + 3])  # (the block holds at least 2 KD unknowns: the reads are in it)
    # Newmark's update (a loop of its own vectorises: inside the sweep's recursion it measured 1.6 times
    # slower)
    for j in range(nb):
        un, uj, vj, aj = gc[j], u[j], v[j], a[j]
        an = c4 * (un - uj) - c4h * vj - aj
        vn = c2 * (un - uj) - vj
        a[j], v[j], u[j] = an, vn, un
        x1[0, j + KD] = c4 * un + c4h * vn + an
        x1[1, j + KD] = c2 * un + vn
    nd = 2 * PW + 1  # sn[0]: the state padded by the band (PW = 2 diagonals each side); sn[1]: the new state
    for e in range(E_pos.shape[0]):  # s <- P s + Q q_end (``_state_rows``; rows indexed, not viewed: ``_dot``)
        for j in range(n_s):
            sn[0, PW + j] = E_s[e, j]
        ua, ub = u[E_pos[e, 0]], u[E_pos[e, 1]]
        for j in range(n_s):
            sn[1, j] = E_D[e, 0, j] * sn[0, j] + E_D[e, 1, j] * sn[0, j + 1] + E_D[e, 2, j] * sn[0, j + 2] \
                + E_D[e, 3, j] * sn[0, j + 3] + E_D[e, 4, j] * sn[0, j + 4] + E_D[e, nd, j] * ua \
                + E_D[e, nd + 1, j] * ub
        for c in range(E_dc.shape[1]):
            sc = E_s[e, E_dc[e, c]]
            for j in range(n_s):
                sn[1, j] += E_D[e, nd + 2 + c, j] * sc
        for t in range(P_ptr[e], P_ptr[e + 1]):
            sn[1, P_rc[t, 0]] += P_val[t] * E_s[e, P_rc[t, 1]]
        for j in range(n_s):
            E_s[e, j] = sn[1, j]
    for i in range(qv.shape[1]):
        s = q0[i]
        for j in range(n_c):
            s -= Gv[i, j] * F[j]
        dq = s - qv[0, i]
        qv[2, i] = 4.0 / h**2 * dq - 4.0 / h * qv[1, i] - qv[2, i]
        qv[1, i] = 2.0 / h * dq - qv[1, i]
        qv[0, i] = s

@njit(cache=True, nogil=True)
def _steps(k0, k1, every, h, MT, C_ij, C_v, c_band, L, R, dinv, R0, Ab, VL, VR, Vdinv, V0, SL, SR, Sdinv, SU, Sb, seg,
           pos, E_pos, E_H, E_D, E_dc, P_ptr, P_rc, P_val, E_s, u, v, a, first, N, loc, r, A_inv, Mv, Cv, Gv, cdofs,
           f_sys, hold, ramp_f, kH, qv, snap_k, snaps, Fp, F_out, w_out, q_out, behind, ahead):
    """Steps k0 .. k1 - 1 (module docstring): the per-step inputs (first, N, loc, r, ramp_f) of the
    chunk, index k - k0; u, v, a on the band's unknowns plus the held slot; Fp the last two steps'
    contact forces (updated); every ``every``-th step stored at k // every, the rail at the (sorted)
    snapshot steps snap_k; seg the middle block [p, q) and SL, SR, Sdinv its factor (``_middle``,
    made again when a window leaves it, with ``behind`` unknowns behind the windows and ``ahead`` ahead:
    ``compiled.MIDDLE_BEHIND``, ``MIDDLE_AHEAD``). Returns 0, the step whose contact forces did not converge,
    or minus the step whose middle block was not positive definite."""
    nb, n_c, n_q = dinv.size, first.shape[0], qv.shape[1]
    x1, extra, yt, gc = np.zeros((2, nb + 2 * KD)), np.zeros(nb), np.zeros(nb), np.zeros(nb)  # x1: padded
    Z = np.zeros((n_c + 2, nb))  # the block's forward sweep (``_block_forward``; the last row a spare, zero)
    start, order = np.empty(n_c + 2, dtype=np.int64), np.empty(n_c + 2, dtype=np.int64)
    cp = np.empty((n_c, N.shape[2]), dtype=np.int64)
    p, q = seg[0], seg[1]
    for j in range(nb):
        x1[0, j + KD] = 4.0 / h**2 * u[j] + 4.0 / h * v[j] + a[j]
        x1[1, j + KD] = 2.0 / h * u[j] + v[j]
    Cm, d0, F, Fs = np.empty((n_c, n_c)), np.empty(n_c), np.empty(n_c), np.empty(n_c)
    work, J = np.empty((6, n_c)), np.empty((n_c, n_c))  # (the Hertz Newton's scratch)
    f_ext, rv, q0, sn = np.empty(n_q), np.empty(n_q), np.empty(n_q), np.zeros((2, E_s.shape[1] + 2 * PW))
    m = 0
    while m < snap_k.size and snap_k[m] < k0:
        m += 1
    for k in range(k0, k1):
        c = k - k0
        lo, hi = _windows(c, pos, first, cp, nb)
        if hi < 0:  # (every DOF under the wheels held: any block will do)
            lo, hi = 0, min(nb, 2 * KD) - 1
        if p < 0 or lo < p or hi >= q:  # a window leaves the block: a new one, ahead in the direction of travel
            back = p >= 0 and lo < p  # (a vehicle running back: towards the band's first unknown)
            p = max(0, lo - (ahead if back else behind))
            q = min(nb, hi + 1 + (behind if back else ahead))
            if not _middle(Ab, R0, V0, p, q, Sb, SU, SL, SR, Sdinv):
                return -k
            seg[0], seg[1] = p, q
        _rail_trial(h, MT, C_ij, C_v, c_band, L, dinv, R0, VR, Vdinv, V0, p, q, E_pos, E_H, E_s, u, v, x1, extra, yt, Z)
        _block_forward(c, SL, Sdinv, p, q, N, cp, Z, start, order)
        _contacts(c, Z, start, q, loc, r, Cm, d0)
        for i in range(n_q):
            f_ext[i] = f_sys[i] + (1.0 - ramp_f[c]) * hold[i]
        _vehicle_predict(h, f_ext, A_inv, Mv, Cv, qv, rv, q0)
        for i in range(n_c):
            d0[i] += q0[cdofs[i]]
            for j in range(n_c):
                Cm[i, j] += Gv[cdofs[i], j]
        for i in range(n_c):  # (``solver.newton_start``)
            Fs[i] = 2.0 * Fp[0, i] - Fp[1, i]
        if not _hertz(d0, Cm, kH, Fs, F, work, J):
            return k
        _commit(h, F, Z, start, p, q, R, dinv, VL, Vdinv, SR, Sdinv, yt, gc, u, v, a, x1, E_pos, E_D, E_dc, P_ptr,
                P_rc, P_val, E_s, sn, q0, Gv, qv)
        for i in range(n_c):
            Fp[1, i] = Fp[0, i]
            Fp[0, i] = F[i]
        if k % every == 0:
            o = k // every
            for i in range(n_c):
                wi = loc[i, c] * F[i]
                for dof in range(N.shape[2]):
                    wi += N[i, c, dof] * u[cp[i, dof]]
                w_out[i, o] = wi
                F_out[i, o] = F[i]
            for i in range(n_q):
                q_out[i, o] = qv[0, i]
        while m < snap_k.size and snap_k[m] == k:  # (sorted: the next one to take)
            for j in range(snaps.shape[1]):
                snaps[m, j] = u[pos[2 * j]]
            m += 1
    return 0
