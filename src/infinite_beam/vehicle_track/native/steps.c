/* The vehicle-track step loop in C (docs/vehicle-track.md, "Speed"): the step of
 * vehicle_track/numba_loop.py, function for function, built by vehicle_track/c_loop.py with the
 * machine's C compiler and called through ctypes. Every name below is the Numba function's of the
 * same name in numba_loop.py, whose docstrings say what each computes; the arrays are made by
 * vehicle_track/compiled.py; the NumPy path (vehicle_track/solver.py) stays the reference
 * (tests/test_vehicle_track_compiled.py).
 *
 * Arrays are C-ordered float64 / int64, their shapes in the comments of ib_loop. The constants KD (the
 * band's diagonals each side) and PW (the ends' state matrices') are compiled.py's, passed by c_loop.py
 * at the build (-D); the middle block's reach (behind, ahead) comes with the arguments. No allocation
 * escapes a call, no global state: threads may step cases side by side. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#if defined(_WIN32)
#define IB_EXPORT __declspec(dllexport)
#else
#define IB_EXPORT __attribute__((visibility("default")))
#endif

#if !defined(KD) || !defined(PW)
#error "built by vehicle_track/c_loop.py, which defines KD and PW (compiled.py's)"
#endif
#if KD != 4 || PW != 2
#error "the sweeps, the products with M and the ends' state update are written out for KD = 4 and PW = 2"
#endif
#define W5 (KD + 1)

typedef int64_t i64;

/* The loop's arguments (c_loop.FIELDS lists them in this order). n_*: sizes; nb the band's unknowns. */
typedef struct {
    i64 k0, k1, every;
    double h;
    i64 nb, n_c, n_q, n_e, n_s, n_dc, n_cv, win, chunk, n_snap, n_x, n_out, c_band;
    i64 behind, ahead;                      /* the middle block's unknowns behind the windows and ahead */
    const double *MT;                       /* (2, 5, nb + 4) */
    const i64 *C_ij;                        /* (n_cv, 2) */
    const double *C_v;                      /* (n_cv) */
    const double *L, *R, *dinv, *R0, *Ab;   /* (nb, 5), (nb, 5), (nb), (nb, 5), (nb, 5) */
    const double *VL, *VR, *Vdinv, *V0;     /* (nb, 5), (nb, 5), (nb), (nb, 5) */
    double *SL, *SR, *Sdinv, *SU, *Sb;      /* (nb, 5) but Sdinv (nb): the middle block's factor */
    i64 *seg;                               /* (2) */
    const i64 *pos;                         /* (n_dof) */
    const i64 *E_pos;                       /* (n_e, 2) */
    const double *E_H;                      /* (n_e, 2, n_s) */
    const double *E_D;                      /* (n_e, 7 + n_dc, n_s) */
    const i64 *E_dc, *P_ptr, *P_rc;         /* (n_e, n_dc), (n_e + 1), (., 2) */
    const double *P_val;
    double *E_s, *u, *v, *a;                /* (n_e, n_s), (nb + 1) x 3 */
    const i64 *first;                       /* (n_c, chunk) */
    const double *N, *loc, *r;              /* (n_c, chunk, win), (n_c, chunk), (n_c, chunk) */
    const double *A_inv, *Mv, *Cv, *Gv;     /* (n_q, n_q) x 3, (n_q, n_c) */
    const i64 *cdofs;                       /* (n_c) */
    const double *f_sys, *hold, *ramp_f, *kH; /* (n_q), (n_q), (chunk), (n_c) */
    double *qv;                             /* (3, n_q) */
    const i64 *snap_k;                      /* (n_snap) */
    double *snaps, *Fp, *F_out, *w_out, *q_out; /* (n_snap, n_x), (2, n_c), (n_c, n_out) x 2, (n_q, n_out) */
} ib_loop;

static i64 imin(i64 a, i64 b) { return a < b ? a : b; }
static i64 imax(i64 a, i64 b) { return a > b ? a : b; }

static void sweep_down(const double *L, const double *dinv, const double *b, double *y, i64 i0, i64 i1,
                       double r1, double r2, double r3, double r4)
{
    double y0 = r4, y1 = r3, y2 = r2, y3 = r1;
    for (i64 j = i0; j < i1; j++) {
        const double *l = L + j * W5;
        double yn = b[j] * dinv[j] - l[0] * y0 - l[1] * y1 - l[2] * y2 - l[3] * y3;
        y[j] = yn;
        y0 = y1; y1 = y2; y2 = y3; y3 = yn;
    }
}

static void sweep_up(const double *R, const double *dinv, const double *b, double *y, i64 i1, i64 i0,
                     double r1, double r2, double r3, double r4)
{
    double y0 = r4, y1 = r3, y2 = r2, y3 = r1;
    for (i64 i = i1 - 1; i >= i0; i--) {
        const double *rr = R + i * W5;
        double yn = b[i] * dinv[i] - rr[4] * y0 - rr[3] * y1 - rr[2] * y2 - rr[1] * y3;
        y[i] = yn;
        y0 = y1; y1 = y2; y2 = y3; y3 = yn;
    }
}

static void sweep_pair(const double *Ld, const double *dd, const double *Ru, const double *du, const double *b,
                       double *y, i64 d0, i64 d1, i64 u1, i64 u0, double rd1, double rd2, double rd3, double rd4,
                       double ru1, double ru2, double ru3, double ru4)
{
    double a0 = rd4, a1 = rd3, a2 = rd2, a3 = rd1;
    double c0 = ru4, c1 = ru3, c2 = ru2, c3 = ru1;
    i64 m = imin(d1 - d0, u1 - u0);
    for (i64 k = 0; k < m; k++) {
        i64 j = d0 + k, i = u1 - 1 - k;
        const double *l = Ld + j * W5, *rr = Ru + i * W5;
        double an = b[j] * dd[j] - l[0] * a0 - l[1] * a1 - l[2] * a2 - l[3] * a3;
        double cn = b[i] * du[i] - rr[4] * c0 - rr[3] * c1 - rr[2] * c2 - rr[1] * c3;
        y[j] = an;
        y[i] = cn;
        a0 = a1; a1 = a2; a2 = a3; a3 = an;
        c0 = c1; c1 = c2; c2 = c3; c3 = cn;
    }
    sweep_down(Ld, dd, b, y, d0 + m, d1, a3, a2, a1, a0);
    sweep_up(Ru, du, b, y, u1 - m, u0, c3, c2, c1, c0);
}

static int middle(const ib_loop *s, i64 p, i64 q)
{
    i64 n = s->nb;
    double *Sb = s->Sb, *SU = s->SU, *SL = s->SL, *SR = s->SR, *Sdinv = s->Sdinv;
    const double *Ab = s->Ab, *R0 = s->R0, *V0 = s->V0;
    for (i64 i = p; i < q; i++)
        for (i64 t = 0; t <= KD; t++)
            Sb[i * W5 + t] = i + t < q ? Ab[i * W5 + t] : 0.0;
    for (i64 r = imax(0, p - KD); r < p; r++)
        for (i64 c1 = p; c1 < imin(r + KD + 1, q); c1++)
            for (i64 c2 = c1; c2 < imin(r + KD + 1, q); c2++)
                Sb[c1 * W5 + c2 - c1] -= R0[r * W5 + c1 - r] * R0[r * W5 + c2 - r];
    for (i64 r = q; r < imin(n, q + KD); r++)
        for (i64 c1 = imax(p, r - KD); c1 < q; c1++)
            for (i64 c2 = c1; c2 < q; c2++)
                Sb[c1 * W5 + c2 - c1] -= V0[r * W5 + r - c1] * V0[r * W5 + r - c2];
    for (i64 j = p; j < q; j++) {
        double d = Sb[j * W5];
        for (i64 r = imax(p, j - KD); r < j; r++)
            d -= SU[r * W5 + j - r] * SU[r * W5 + j - r];
        if (!(d > 0.0))
            return 0;
        d = sqrt(d);
        SU[j * W5] = d;
        for (i64 t = 1; t <= KD; t++) {
            i64 c = j + t;
            double e = 0.0;
            if (c < q) {
                e = Sb[j * W5 + t];
                for (i64 r = imax(p, c - KD); r < j; r++)
                    e -= SU[r * W5 + j - r] * SU[r * W5 + c - r];
                e /= d;
            }
            SU[j * W5 + t] = e;
        }
    }
    for (i64 j = p; j < q; j++) {
        Sdinv[j] = 1.0 / SU[j * W5];
        for (i64 t = 0; t <= KD; t++) {
            SR[j * W5 + t] = SU[j * W5 + t] * Sdinv[j];
            i64 r = j - KD + t;
            SL[j * W5 + t] = r >= p ? SU[r * W5 + KD - t] * Sdinv[j] : 0.0;
        }
    }
    return 1;
}

static void sweep_down2(const double *L, const double *dinv, double *Ya, double *Yb, i64 i0, i64 i1)
{
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, b0 = 0.0, b1 = 0.0, b2 = 0.0, b3 = 0.0;
    for (i64 j = i0; j < i1; j++) {
        const double *l = L + j * W5;
        double dj = dinv[j];
        double an = Ya[j] * dj - l[0] * a0 - l[1] * a1 - l[2] * a2 - l[3] * a3;
        double bn = Yb[j] * dj - l[0] * b0 - l[1] * b1 - l[2] * b2 - l[3] * b3;
        Ya[j] = an;
        Yb[j] = bn;
        a0 = a1; a1 = a2; a2 = a3; a3 = an;
        b0 = b1; b1 = b2; b2 = b3; b3 = bn;
    }
}

/* sum of x_i y_i over i0 .. i1 - 1 in four partial sums (numba_loop._contacts sums in any order too: its
 * fastmath; one running sum waits an addition's latency per term) */
static double dot(const double *x, const double *y, i64 i0, i64 i1)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    i64 i = i0;
    for (; i + 4 <= i1; i += 4) {
        s0 += x[i] * y[i];
        s1 += x[i + 1] * y[i + 1];
        s2 += x[i + 2] * y[i + 2];
        s3 += x[i + 3] * y[i + 3];
    }
    for (; i < i1; i++)
        s0 += x[i] * y[i];
    return (s0 + s1) + (s2 + s3);
}

/* work: rows of n_c (0 g, 1 trial g / Newton rhs, 2 Newton step, 3 trial point, 4 and 5 square roots) */
static double residual(i64 n_c, const double *d0, const double *Cm, const double *kH, const double *x, double *g,
                       double *rt)
{
    double norm = 0.0;
    for (i64 i = 0; i < n_c; i++) {
        double s = d0[i];
        for (i64 j = 0; j < n_c; j++)
            s -= Cm[i * n_c + j] * x[j];
        s = s > 0.0 ? s : 0.0;
        double r = sqrt(s);
        rt[i] = r;
        double gi = x[i] - kH[i] * (s * r);
        g[i] = gi;
        norm += gi * gi;
    }
    return sqrt(norm);
}

static void solve_small(i64 n, double *J, double *b, double *x)
{
    for (i64 c = 0; c < n; c++) {
        i64 p = c;
        for (i64 i = c + 1; i < n; i++)
            if (fabs(J[i * n + c]) > fabs(J[p * n + c]))
                p = i;
        for (i64 j = 0; j < n; j++) {
            double t = J[c * n + j];
            J[c * n + j] = J[p * n + j];
            J[p * n + j] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (i64 i = c + 1; i < n; i++) {
            double f = J[i * n + c] / J[c * n + c];
            for (i64 j = c; j < n; j++)
                J[i * n + j] -= f * J[c * n + j];
            b[i] -= f * b[c];
        }
    }
    for (i64 i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (i64 j = i + 1; j < n; j++)
            s -= J[i * n + j] * x[j];
        x[i] = s / J[i * n + i];
    }
}

static int hertz(i64 n_c, const double *d0, const double *Cm, const double *kH, const double *F_start, double *F,
                 double *work, double *J)
{
    if (n_c == 1) {
        double m = d0[0] > 0.0 ? d0[0] : 0.0;
        if (!isfinite(d0[0]) || !isfinite(kH[0] * (m * sqrt(m))))
            return 0;
        if (d0[0] <= 0.0) {
            F[0] = 0.0;
            return 1;
        }
        double c = Cm[0], k = kH[0], F0 = d0[0] / c, lo = 0.0, hi = F0;
        double f = F_start[0] > 0.0 ? F_start[0] : 0.0;
        f = f < F0 ? f : F0;
        double tol = 1e-14 * (F0 > 1.0 ? F0 : 1.0);
        for (int it = 0; it < 200; it++) {
            double dlt = d0[0] - f * c;
            dlt = dlt > 0.0 ? dlt : 0.0;
            double rt = sqrt(dlt), g = f - k * (dlt * rt);
            if (g == 0.0) {
                F[0] = f;
                return 1;
            }
            if (g < 0.0)
                lo = f;
            else
                hi = f;
            double fn = f - g / (1.0 + 1.5 * k * rt * c);
            if (!(lo < fn && fn < hi))
                fn = 0.5 * (lo + hi);
            if (fabs(fn - f) <= tol || hi - lo <= tol) {
                F[0] = fn;
                return 1;
            }
            f = fn;
        }
        return 0;
    }
    double scale = 1.0;
    for (i64 i = 0; i < n_c; i++) {
        double m = d0[i] > 0.0 ? d0[i] : 0.0, sc = kH[i] * (m * sqrt(m));
        scale = sc > scale ? sc : scale;
        F[i] = F_start[i] > 0.0 ? F_start[i] : 0.0;
        if (!isfinite(d0[i]))
            return 0;
    }
    if (!isfinite(scale))
        return 0;
    double *g = work, *g1 = work + n_c, *dx = work + 2 * n_c, *xt = work + 3 * n_c, *rt = work + 4 * n_c,
           *rt1 = work + 5 * n_c;
    double norm = residual(n_c, d0, Cm, kH, F, g, rt);
    for (int it = 0; it < 100; it++) {
        double gmax = 0.0;
        for (i64 i = 0; i < n_c; i++)
            gmax = gmax > fabs(g[i]) ? gmax : fabs(g[i]);
        if (gmax <= 1e-12 * scale)
            return 1;
        for (i64 i = 0; i < n_c; i++) {
            double phi1 = 1.5 * kH[i] * rt[i];
            for (i64 j = 0; j < n_c; j++)
                J[i * n_c + j] = phi1 * Cm[i * n_c + j] + (i == j ? 1.0 : 0.0);
            g1[i] = -g[i];
        }
        solve_small(n_c, J, g1, dx);
        double t = 1.0, norm_t;
        for (;;) {
            for (i64 i = 0; i < n_c; i++)
                xt[i] = F[i] + t * dx[i];
            norm_t = residual(n_c, d0, Cm, kH, xt, g1, rt1);
            if (norm_t <= (1.0 - 1e-4 * t) * norm || t < 1e-10)
                break;
            t *= 0.5;
        }
        for (i64 i = 0; i < n_c; i++) {
            F[i] = xt[i];
            g[i] = g1[i];
            rt[i] = rt1[i];
        }
        norm = norm_t;
    }
    return 0;
}

/* y = A^-1 b, A = U^T U (compiled.sweep_rows's L, R, dinv on n unknowns), ``repeat`` times: the yardstick
 * of a step's cost, one banded back-substitution (tests/benchmarks/vehicle_track_speed.py) */
IB_EXPORT void ib_band_solve(const double *L, const double *R, const double *dinv, const double *b, double *y, i64 n,
                             i64 repeat)
{
    for (i64 k = 0; k < repeat; k++) {
        sweep_down(L, dinv, b, y, 0, n, 0.0, 0.0, 0.0, 0.0);
        sweep_up(R, dinv, y, y, n, 0, 0.0, 0.0, 0.0, 0.0);
    }
}

/* scratch of one call: x1 (2, nb + 8), extra, yt, gc (nb), Z (n_c + 2, nb) */
typedef struct {
    double *x1, *extra, *yt, *gc, *Z;
} scratch;

/* y += X x for the symmetric band matrix X by its upper diagonals T[t * stride + KD + i] = X_(i, i+t) (KD
 * zeros in front), x padded by KD each side: a loop that vectorises (its arguments restrict: no overlap) */
static void band_product(i64 n, const double *restrict T, i64 stride, const double *restrict x, double *restrict y)
{
    const double *T0 = T, *T1 = T + stride, *T2 = T + 2 * stride, *T3 = T + 3 * stride, *T4 = T + 4 * stride;
    for (i64 i = 0; i < n; i++) {
        i64 c = i + KD;
        y[i] += T0[c] * x[c] + T1[c] * x[c + 1] + T2[c] * x[c + 2] + T3[c] * x[c + 3] + T4[c] * x[c + 4]
                + T1[c - 1] * x[c - 1] + T2[c - 2] * x[c - 2] + T3[c - 3] * x[c - 3] + T4[c - 4] * x[c - 4];
    }
}

static void rail_trial(const ib_loop *s, scratch *w, i64 p, i64 q)
{
    i64 n = s->nb, n_s = s->n_s;
    double *extra = w->extra, *yt = w->yt, *Z0 = w->Z;
    double h = s->h;
    for (i64 c = 0; c < s->n_cv; c++) {
        i64 j = s->C_ij[2 * c + 1];
        extra[s->C_ij[2 * c]] += s->C_v[c] * (2.0 / h * s->u[j] + s->v[j]);
    }
    for (i64 e = 0; e < s->n_e; e++)
        for (i64 c = 0; c < 2; c++) {
            double sum = 0.0;
            for (i64 j = 0; j < n_s; j++)
                sum += s->E_H[(e * 2 + c) * n_s + j] * s->E_s[e * n_s + j];
            extra[s->E_pos[e * 2 + c]] -= sum;
        }
    for (i64 m = 0; m < (s->c_band ? 2 : 1); m++)
        band_product(n, s->MT + m * W5 * (n + KD), n + KD, w->x1 + m * (n + 2 * KD), extra);
    sweep_pair(s->L, s->dinv, s->VR, s->Vdinv, extra, yt, 0, p, n, q, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (i64 j = p; j < q; j++)
        Z0[j] = extra[j];
    for (i64 r = imax(0, p - KD); r < p; r++)
        for (i64 c = p; c < imin(r + KD + 1, q); c++)
            Z0[c] -= s->R0[r * W5 + c - r] * yt[r];
    for (i64 r = q; r < imin(n, q + KD); r++)
        for (i64 c = imax(p, r - KD); c < q; c++)
            Z0[c] -= s->V0[r * W5 + r - c] * yt[r];
    for (i64 i = 0; i < n; i++)
        extra[i] = 0.0;
}

static void block_forward(const ib_loop *s, scratch *w, i64 k, i64 p, i64 q, const i64 *cp, i64 *start, i64 *order)
{
    i64 nb = s->nb, n_c = s->n_c, win = s->win;
    double *Z = w->Z;
    start[0] = p;
    for (i64 i = 0; i < n_c; i++) {
        double *Zi = Z + (1 + i) * nb;
        for (i64 j = p; j < q; j++)
            Zi[j] = 0.0;
        i64 st = q;
        for (i64 dof = 0; dof < win; dof++) {
            i64 c = cp[i * win + dof];
            if (c < nb) {
                Zi[c] = s->N[(i * s->chunk + k) * win + dof];
                st = imin(st, c);
            }
        }
        start[1 + i] = st;
    }
    i64 n_l = n_c + 1;
    for (i64 l = 0; l < n_l; l++) {
        i64 m = l;
        while (m > 0 && start[order[m - 1]] > start[l]) {
            order[m] = order[m - 1];
            m--;
        }
        order[m] = l;
    }
    if (n_l % 2) {
        order[n_l] = n_l;
        start[n_l] = q;
    }
    for (i64 l = 0; l < n_l; l += 2)
        sweep_down2(s->SL, s->Sdinv, Z + order[l] * nb, Z + order[l + 1] * nb, start[order[l]], q);
}

static void windows(const ib_loop *s, i64 k, i64 *cp, i64 *lo, i64 *hi)
{
    i64 nb = s->nb;
    *lo = nb;
    *hi = -1;
    for (i64 i = 0; i < s->n_c; i++)
        for (i64 dof = 0; dof < s->win; dof++) {
            i64 pp = s->pos[s->first[i * s->chunk + k] + dof];
            cp[i * s->win + dof] = pp;
            if (pp < nb) {
                *lo = imin(*lo, pp);
                *hi = imax(*hi, pp);
            }
        }
}

static void contacts(const ib_loop *s, const scratch *w, i64 k, const i64 *start, i64 q, double *Cm, double *d0)
{
    i64 n_c = s->n_c, nb = s->nb;
    const double *Z = w->Z;
    for (i64 i = 0; i < n_c; i++) {
        d0[i] = -dot(Z + (1 + i) * nb, Z, start[1 + i], q) - s->r[i * s->chunk + k];
        for (i64 j = i; j < n_c; j++) {
            double v = dot(Z + (1 + i) * nb, Z + (1 + j) * nb, imax(start[1 + i], start[1 + j]), q);
            Cm[j * n_c + i] = v;
            Cm[i * n_c + j] = v + (i == j ? s->loc[i * s->chunk + k] : 0.0);
        }
    }
}

static void vehicle_predict(const ib_loop *s, const double *f_ext, double *rv, double *q0)
{
    i64 n_q = s->n_q;
    double h = s->h;
    const double *qv = s->qv;
    for (i64 i = 0; i < n_q; i++) {
        double sum = f_ext[i];
        for (i64 j = 0; j < n_q; j++)
            sum += s->Mv[i * n_q + j] * (4.0 / (h * h) * qv[j] + 4.0 / h * qv[n_q + j] + qv[2 * n_q + j])
                   + s->Cv[i * n_q + j] * (2.0 / h * qv[j] + qv[n_q + j]);
        rv[i] = sum;
    }
    for (i64 i = 0; i < n_q; i++) {
        double sum = 0.0;
        for (i64 j = 0; j < n_q; j++)
            sum += s->A_inv[i * n_q + j] * rv[j];
        q0[i] = sum;
    }
}

/* Newmark's update from the step's displacements un, and the next step's x1 rows (4/h^2 u + 4/h v + a, 2/h u + v) */
static void newmark(i64 n, double h, const double *restrict un, double *restrict u, double *restrict v,
                    double *restrict a, double *restrict x1a, double *restrict x1b)
{
    double c4 = 4.0 / (h * h), c2 = 2.0 / h, c4h = 4.0 / h;
    for (i64 j = 0; j < n; j++) {
        double uj = un[j], du = uj - u[j];
        double an = c4 * du - c4h * v[j] - a[j];
        double vn = c2 * du - v[j];
        a[j] = an;
        v[j] = vn;
        u[j] = uj;
        x1a[j] = c4 * uj + c4h * vn + an;
        x1b[j] = c2 * uj + vn;
    }
}

static void commit(const ib_loop *s, scratch *w, const double *F, const i64 *start, i64 p, i64 q, double *sn,
                   const double *q0)
{
    i64 nb = s->nb, n_c = s->n_c, n_s = s->n_s, nx = nb + 2 * KD, n_q = s->n_q;
    double h = s->h;
    double *restrict gc = w->gc, *restrict Z = w->Z, *restrict u = s->u, *restrict v = s->v, *restrict a = s->a,
           *restrict x1 = w->x1;
    for (i64 j = p; j < q; j++)
        gc[j] = Z[j];
    for (i64 i = 0; i < n_c; i++) {
        double f = F[i];
        const double *Zi = Z + (1 + i) * nb;
        for (i64 j = start[1 + i]; j < q; j++)
            gc[j] += f * Zi[j];
    }
    sweep_up(s->SR, s->Sdinv, gc, gc, q, p, 0.0, 0.0, 0.0, 0.0);
    sweep_pair(s->VL, s->Vdinv, s->R, s->dinv, w->yt, gc, q, nb, p, 0, gc[q - 1], gc[q - 2], gc[q - 3], gc[q - 4],
               gc[p], gc[p + 1], gc[p + 2], gc[p + 3]);
    newmark(nb, h, gc, u, v, a, x1 + KD, x1 + nx + KD);
    i64 nd = 2 * PW + 1, ns2 = n_s + 2 * PW, nrow = nd + 2 + s->n_dc;
    double *restrict s0 = sn, *restrict s1 = sn + ns2;
    for (i64 e = 0; e < s->n_e; e++) {
        double *restrict Es = s->E_s + e * n_s;
        const double *restrict D = s->E_D + e * nrow * n_s;
        for (i64 j = 0; j < n_s; j++)
            s0[PW + j] = Es[j];
        double ua = u[s->E_pos[2 * e]], ub = u[s->E_pos[2 * e + 1]];
        for (i64 j = 0; j < n_s; j++)
            s1[j] = D[j] * s0[j] + D[n_s + j] * s0[j + 1] + D[2 * n_s + j] * s0[j + 2] + D[3 * n_s + j] * s0[j + 3]
                    + D[4 * n_s + j] * s0[j + 4] + D[nd * n_s + j] * ua + D[(nd + 1) * n_s + j] * ub;
        for (i64 c = 0; c < s->n_dc; c++) {
            double sc = Es[s->E_dc[e * s->n_dc + c]];
            for (i64 j = 0; j < n_s; j++)
                s1[j] += D[(nd + 2 + c) * n_s + j] * sc;
        }
        for (i64 t = s->P_ptr[e]; t < s->P_ptr[e + 1]; t++)
            s1[s->P_rc[2 * t]] += s->P_val[t] * Es[s->P_rc[2 * t + 1]];
        for (i64 j = 0; j < n_s; j++)
            Es[j] = s1[j];
    }
    double *qv = s->qv;
    for (i64 i = 0; i < n_q; i++) {
        double sum = q0[i];
        for (i64 j = 0; j < n_c; j++)
            sum -= s->Gv[i * n_c + j] * F[j];
        double dq = sum - qv[i];
        qv[2 * n_q + i] = 4.0 / (h * h) * dq - 4.0 / h * qv[n_q + i] - qv[2 * n_q + i];
        qv[n_q + i] = 2.0 / h * dq - qv[n_q + i];
        qv[i] = sum;
    }
}

/* Steps k0 .. k1 - 1 (numba_loop._steps): 0, the step whose contact forces did not converge, minus the step
 * whose middle block was not positive definite, or IB_NO_MEMORY. */
#define IB_NO_MEMORY INT64_MIN
IB_EXPORT i64 ib_steps(const ib_loop *s)
{
    i64 nb = s->nb, n_c = s->n_c, n_q = s->n_q, nx = nb + 2 * KD;
    double h = s->h;
    size_t nd_ = (size_t)(2 * nx + 3 * nb + (n_c + 2) * nb + 2 * n_c * n_c + 9 * n_c + 3 * n_q
                          + 2 * (s->n_s + 2 * PW));
    double *buf = calloc(nd_ ? nd_ : 1, sizeof(double));
    i64 *ibuf = calloc((size_t)(2 * (n_c + 2) + n_c * s->win + 1), sizeof(i64));
    if (!buf || !ibuf) {
        free(buf);
        free(ibuf);
        return IB_NO_MEMORY;
    }
    scratch w;
    double *at = buf;
    w.x1 = at; at += 2 * nx;
    w.extra = at; at += nb;
    w.yt = at; at += nb;
    w.gc = at; at += nb;
    w.Z = at; at += (n_c + 2) * nb;
    double *Cm = at; at += n_c * n_c;
    double *J = at; at += n_c * n_c;
    double *d0 = at; at += n_c;
    double *F = at; at += n_c;
    double *Fs = at; at += n_c;
    double *work = at; at += 6 * n_c;
    double *f_ext = at; at += n_q;
    double *rv = at; at += n_q;
    double *q0 = at; at += n_q;
    double *sn = at;
    i64 *start = ibuf, *order = ibuf + n_c + 2, *cp = ibuf + 2 * (n_c + 2);
    i64 p = s->seg[0], q = s->seg[1], ret = 0;
    for (i64 j = 0; j < nb; j++) {
        w.x1[j + KD] = 4.0 / (h * h) * s->u[j] + 4.0 / h * s->v[j] + s->a[j];
        w.x1[nx + j + KD] = 2.0 / h * s->u[j] + s->v[j];
    }
    i64 m = 0;
    while (m < s->n_snap && s->snap_k[m] < s->k0)
        m++;
    for (i64 k = s->k0; k < s->k1; k++) {
        i64 c = k - s->k0, lo, hi;
        windows(s, c, cp, &lo, &hi);
        if (hi < 0) {
            lo = 0;
            hi = imin(nb, 2 * KD) - 1;
        }
        if (p < 0 || lo < p || hi >= q) {
            int back = p >= 0 && lo < p;
            p = imax(0, lo - (back ? s->ahead : s->behind));
            q = imin(nb, hi + 1 + (back ? s->behind : s->ahead));
            if (!middle(s, p, q)) {
                ret = -k;
                break;
            }
            s->seg[0] = p;
            s->seg[1] = q;
        }
        rail_trial(s, &w, p, q);
        block_forward(s, &w, c, p, q, cp, start, order);
        contacts(s, &w, c, start, q, Cm, d0);
        for (i64 i = 0; i < n_q; i++)
            f_ext[i] = s->f_sys[i] + (1.0 - s->ramp_f[c]) * s->hold[i];
        vehicle_predict(s, f_ext, rv, q0);
        for (i64 i = 0; i < n_c; i++) {
            d0[i] += q0[s->cdofs[i]];
            for (i64 j = 0; j < n_c; j++)
                Cm[i * n_c + j] += s->Gv[s->cdofs[i] * n_c + j];
        }
        for (i64 i = 0; i < n_c; i++)
            Fs[i] = 2.0 * s->Fp[i] - s->Fp[n_c + i];
        if (!hertz(n_c, d0, Cm, s->kH, Fs, F, work, J)) {
            ret = k;
            break;
        }
        commit(s, &w, F, start, p, q, sn, q0);
        for (i64 i = 0; i < n_c; i++) {
            s->Fp[n_c + i] = s->Fp[i];
            s->Fp[i] = F[i];
        }
        if (k % s->every == 0) {
            i64 o = k / s->every;
            for (i64 i = 0; i < n_c; i++) {
                double wi = s->loc[i * s->chunk + c] * F[i];
                for (i64 dof = 0; dof < s->win; dof++)
                    wi += s->N[(i * s->chunk + c) * s->win + dof] * s->u[cp[i * s->win + dof]];
                s->w_out[i * s->n_out + o] = wi;
                s->F_out[i * s->n_out + o] = F[i];
            }
            for (i64 i = 0; i < n_q; i++)
                s->q_out[i * s->n_out + o] = s->qv[i];
        }
        while (m < s->n_snap && s->snap_k[m] == k) {
            for (i64 j = 0; j < s->n_x; j++)
                s->snaps[m * s->n_x + j] = s->u[s->pos[2 * j]];
            m++;
        }
    }
    free(buf);
    free(ibuf);
    return ret;
}
