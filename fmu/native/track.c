/* infinite-beam native FMU, the track section of a vehicle-track co-simulation (track_types.h): one step
 * as cosim.models.TrackModel.do_step, in C.
 *
 * Per step: the rail's trial u0 under the ends' history forces (implicit ends: K_L q + f_lag; explicit:
 * the end loads), each wheel's unit response g_i = A^-1 N_i (A = A0 + E K E^T by the Woodbury identity),
 * the contact compliance C_ij = N_i . g_j + loc, the Hertz forces against the vehicle's predictor (or
 * its wheels), then u = u0 + sum g_i F_i and Newmark's velocities and accelerations. A step that cannot
 * be taken (a wheel leaves the section, the contact does not converge) changes nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define T ib_track
/* the inputs and outputs are consecutive in the orders below (cosim.models.TRACK_INPUTS, TRACK_OUTPUTS) */
typedef char ib_check_inputs[(IB_IN_z00_2 == IB_IN_z00_1 + 1 && IB_IN_G0_22 == IB_IN_G0_11 + 3 &&
                              IB_IN_G1_22 == IB_IN_G1_11 + 3 && IB_IN_z_2 == IB_IN_z_1 + 1 &&
                              IB_IN_left_M == IB_IN_left_K11 + 11 && IB_IN_right_M == IB_IN_right_K11 + 11 &&
                              IB_OUT_F_2 == IB_OUT_F_1 + 1 && IB_OUT_w_2 == IB_OUT_w_1 + 1 &&
                              IB_OUT_left_phi_dot == IB_OUT_left_w + 3 && IB_OUT_right_phi_dot == IB_OUT_right_w + 3)
                             ? 1 : -1];
/* the end FMU's outputs in a side's inputs, from its K11 (cosim.models.END_OUTPUTS) */
enum { E_K = 0, E_KL = 4, E_FLAG = 8, E_MLAG = 9, E_F = 10, E_M = 11 };
static const int side_in[2] = {IB_IN_left_K11, IB_IN_right_K11};
static const int side_out[2] = {IB_OUT_left_w, IB_OUT_right_w};

#define IB_W_MAX (2 * 64 + 2)  /* the largest kernel window (track.c refuses a larger one at build) */
typedef char ib_check_window[(IB_WINDOW <= IB_W_MAX) ? 1 : -1];

/* ------------------------------------------------------------------ the band */
/* y = A0^-1 b (U^T U y = b; b may alias y) for a b that is zero before unknown start; the rows divided by
 * their diagonal, so that each recursion is one multiply-add long (vehicle_track.compiled.sweep_rows) */
static void band_solve(const double *b, double *y, int start) {
    const int nb = T.nb;
    const double *L = T.L, *R = T.R, *dinv = T.dinv;
    double y0 = 0.0, y1 = 0.0, y2 = 0.0, y3 = 0.0;
    for (int j = 0; j < start; ++j) y[j] = 0.0;
    for (int j = start; j < nb; ++j) {
        const double *l = L + (size_t)j * (IB_KD + 1);
        double yn = b[j] * dinv[j] - l[0] * y0 - l[1] * y1 - l[2] * y2 - l[3] * y3;
        y[j] = yn;
        y0 = y1; y1 = y2; y2 = y3; y3 = yn;
    }
    y0 = y1 = y2 = y3 = 0.0;
    for (int i = nb - 1; i >= 0; --i) {
        const double *r = R + (size_t)i * (IB_KD + 1);
        double yn = y[i] * dinv[i] - r[4] * y0 - r[3] * y1 - r[2] * y2 - r[1] * y3;
        y[i] = yn;
        y0 = y1; y1 = y2; y2 = y3; y3 = yn;
    }
}

/* the 4 x 4 Woodbury matrix W = I + K ZE (K = blockdiag of the two ends' stiffness), LU with pivots */
typedef struct {
    double K[16], LU[16];
    int piv[4], active;
} ib_wood;

static int wood_factor(ib_wood *w, const double *in) {
    memset(w, 0, sizeof *w);
    for (int s = 0; s < 2; ++s)
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
                double k = T.ends_implicit ? in[side_in[s] + E_K + 2 * i + j] : 0.0;
                w->K[(2 * s + i) * 4 + 2 * s + j] = k;
                if (k != 0.0) w->active = 1;
            }
    if (!w->active) return 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = i == j ? 1.0 : 0.0;
            for (int m = 0; m < 4; ++m) s += w->K[i * 4 + m] * T.ZE[m * 4 + j];
            w->LU[i * 4 + j] = s;
        }
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int i = c + 1; i < 4; ++i)
            if (fabs(w->LU[i * 4 + c]) > fabs(w->LU[p * 4 + c])) p = i;
        w->piv[c] = p;
        if (p != c)
            for (int j = 0; j < 4; ++j) {
                double t = w->LU[c * 4 + j];
                w->LU[c * 4 + j] = w->LU[p * 4 + j];
                w->LU[p * 4 + j] = t;
            }
        if (!(fabs(w->LU[c * 4 + c]) > 0.0) || !isfinite(w->LU[c * 4 + c])) return -1;
        for (int i = c + 1; i < 4; ++i) {
            double f = w->LU[i * 4 + c] / w->LU[c * 4 + c];
            w->LU[i * 4 + c] = f;
            for (int j = c + 1; j < 4; ++j) w->LU[i * 4 + j] -= f * w->LU[c * 4 + j];
        }
    }
    return 0;
}

/* y = A^-1 b, A = A0 + E K E^T: y = A0^-1 b - Z W^-1 K E^T A0^-1 b (b may alias y; zero before start) */
static void solve(const ib_wood *w, const double *b, double *y, int start) {
    double c[4], x[4];
    band_solve(b, y, start);
    if (!w->active) return;
    for (int i = 0; i < 4; ++i) {
        double s = 0.0;
        for (int m = 0; m < 4; ++m) s += w->K[i * 4 + m] * y[T.end_pos[m]];
        c[i] = s;
    }
    for (int i = 0; i < 4; ++i) {  /* W x = c */
        double t = c[w->piv[i]];
        c[w->piv[i]] = c[i];
        c[i] = t;
    }
    for (int i = 0; i < 4; ++i) {
        double s = c[i];
        for (int j = 0; j < i; ++j) s -= w->LU[i * 4 + j] * x[j];
        x[i] = s;
    }
    for (int i = 3; i >= 0; --i) {
        double s = x[i];
        for (int j = i + 1; j < 4; ++j) s -= w->LU[i * 4 + j] * x[j];
        x[i] = s / w->LU[i * 4 + i];
    }
    for (int j = 0; j < T.nb; ++j) {
        const double *z = T.Z + (size_t)j * 4;
        y[j] -= z[0] * x[0] + z[1] * x[1] + z[2] * x[2] + z[3] * x[3];
    }
}

/* ------------------------------------------------------------------ the load kernel */
static double chi(double z, double s) {
    double q = (z / s) * (z / s);
    return exp(-0.5 * q) * (1.5 - 0.5 * q) / (s * sqrt(2.0 * 3.14159265358979323846));
}

/* first DOF and the load vector f[window] of a unit force at x (LoadKernel.at) */
static int kernel_at(double x, double *f) {
    const int W = T.window, nw = T.n_window;
    double q = (x - T.radius * T.width) / T.l;
    int e0 = (int)floor(q);
    if (e0 >= 0 && e0 <= T.n_el - nw) {
        double t = 2.0 * (q - e0) - 1.0, V[64];
        V[0] = 1.0;
        V[1] = t;
        for (int k = 2; k <= T.degree; ++k) V[k] = 2.0 * t * V[k - 1] - V[k - 2];
        for (int d = 0; d < W; ++d) {
            double s = 0.0;
            for (int k = 0; k <= T.degree; ++k) s += V[k] * T.table[(size_t)k * W + d];
            f[d] = s;
        }
        return 2 * e0;
    }
    e0 = e0 < 0 ? 0 : T.n_el - nw;
    {   /* the quadrature with the kernel cut at the section's end, rescaled to the unit force */
        double sum = 0.0;
        for (int d = 0; d < W; ++d) f[d] = 0.0;
        for (int j = 0; j < nw; ++j) {
            double part[4] = {0.0, 0.0, 0.0, 0.0};
            for (int g = 0; g < 10; ++g) {
                double z = (e0 * T.l - x) + (j * T.l + T.xi[g]);
                double c = fabs(z) <= T.radius * T.width ? chi(z, T.width) : 0.0;
                for (int m = 0; m < 4; ++m) part[m] += c * T.Nw[g * 4 + m];
            }
            f[2 * j] += part[0];
            f[2 * j + 1] += part[1];
            f[2 * j + 2] += part[2];
            f[2 * j + 3] += part[3];
        }
        for (int d = 0; d < W; d += 2) sum += f[d];
        for (int d = 0; d < W; ++d) f[d] /= sum;
    }
    return 2 * e0;
}

static double irregularity(double x) {
    if (T.irregularity == 1) return T.alpha * fmax(T.ramp_length - fabs(x - T.x_irr), 0.0);
    if (T.irregularity == 2 && x >= T.x_irr && x <= T.x_irr + T.dip_length)
        return 0.5 * T.depth * (1.0 - cos(2.0 * 3.14159265358979323846 * (x - T.x_irr) / T.dip_length));
    return 0.0;
}

/* ------------------------------------------------------------------ the Hertz contact */
static double residual(int n, const double *d0, double Cm[2][2], const double *F, double *out) {
    double norm = 0.0;
    for (int i = 0; i < n; ++i) {
        double s = d0[i];
        for (int j = 0; j < n; ++j) s -= Cm[i][j] * F[j];
        out[i] = F[i] - T.k_H * pow(fmax(s, 0.0), 1.5);
        norm += out[i] * out[i];
    }
    return sqrt(norm);
}

/* F = k_H max(d0 - Cm F, 0)^1.5 (vehicle_track.solver.hertz_forces; the compiled loop's iterations):
   0, -1 when it does not converge, -2 when the compression is beyond any finite force */
static int hertz(int n, const double *d0, double Cm[2][2], const double *F_prev, double *F) {
    if (n == 1) {
        double c = Cm[0][0], F0, lo = 0.0, hi, f, tol;
        if (!isfinite(d0[0]) || !isfinite(T.k_H * pow(fmax(d0[0], 0.0), 1.5))) return -2;  /* (no force holds it) */
        if (d0[0] <= 0.0) {
            F[0] = 0.0;
            return 0;
        }
        F0 = d0[0] / c;
        hi = F0;
        f = fmin(fmax(F_prev[0], 0.0), F0);
        tol = 1e-14 * fmax(F0, 1.0);
        for (int it = 0; it < 200; ++it) {
            double dlt = fmax(d0[0] - f * c, 0.0), g = f - T.k_H * pow(dlt, 1.5), fn;
            if (g == 0.0) {
                F[0] = f;
                return 0;
            }
            if (g < 0.0) lo = f;
            else hi = f;
            fn = f - g / (1.0 + 1.5 * T.k_H * sqrt(dlt) * c);
            if (!(lo < fn && fn < hi)) fn = 0.5 * (lo + hi);
            if (fabs(fn - f) <= tol || hi - lo <= tol) {
                F[0] = fn;
                return 0;
            }
            f = fn;
        }
        return -1;
    }
    {
        double scale = 1.0, g[2], gt[2], Ft[2], norm, norm_t;
        for (int i = 0; i < 2; ++i) {
            scale = fmax(scale, T.k_H * pow(fmax(d0[i], 0.0), 1.5));
            F[i] = fmax(F_prev[i], 0.0);
        }
        if (!isfinite(scale) || !isfinite(d0[0]) || !isfinite(d0[1])) return -2;  /* (no force holds it) */
        norm = residual(2, d0, Cm, F, g);
        for (int it = 0; it < 100; ++it) {
            double J[2][2], dF[2], det, t = 1.0;
            if (fmax(fabs(g[0]), fabs(g[1])) <= 1e-12 * scale) return 0;
            for (int i = 0; i < 2; ++i) {
                double s = d0[i] - Cm[i][0] * F[0] - Cm[i][1] * F[1];
                double p1 = 1.5 * T.k_H * sqrt(fmax(s, 0.0));
                for (int j = 0; j < 2; ++j) J[i][j] = p1 * Cm[i][j] + (i == j ? 1.0 : 0.0);
            }
            det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
            dF[0] = (J[1][1] * -g[0] - J[0][1] * -g[1]) / det;
            dF[1] = (J[0][0] * -g[1] - J[1][0] * -g[0]) / det;
            for (;;) {
                Ft[0] = F[0] + t * dF[0];
                Ft[1] = F[1] + t * dF[1];
                norm_t = residual(2, d0, Cm, Ft, gt);
                if (norm_t <= (1.0 - 1e-4 * t) * norm || t < 1e-10) break;
                t *= 0.5;
            }
            F[0] = Ft[0]; F[1] = Ft[1];
            g[0] = gt[0]; g[1] = gt[1];
            norm = norm_t;
        }
        return -1;
    }
}

/* ------------------------------------------------------------------ the step */
typedef struct {  /* the work of one step (allocated per call: instances share nothing) */
    double rhs[IB_NB], g[2][IB_NB], x1[IB_NB + 2 * IB_KD];
} ib_work;

static void outputs(ib_state *st, const double *w) {
    for (int i = 0; i < 2; ++i) {
        st->out[IB_OUT_F_1 + i] = i < T.n_c ? st->F[i] : 0.0;
        st->out[IB_OUT_w_1 + i] = i < T.n_c ? w[i] : 0.0;
    }
    for (int s = 0; s < 2; ++s) {
        const int p0 = T.end_pos[2 * s], p1 = T.end_pos[2 * s + 1], o = side_out[s];
        st->out[o] = st->u[p0];
        st->out[o + 1] = st->v[p0];
        st->out[o + 2] = st->u[p1];
        st->out[o + 3] = st->v[p1];
    }
}

static int track_step(ib_state *st, ib_work *wk, char *why, size_t n_why) {
    const int nb = T.nb, n_c = T.n_c, W = T.window;
    const double h = T.h, c4 = 4.0 / (h * h), c4h = 4.0 / h, c2 = 2.0 / h;
    const double *in = st->in;
    double xc[2], f[2][IB_W_MAX], d0[2], Cm[2][2], F[2] = {0.0, 0.0}, w[2];
    int first[2];
    ib_wood wood;
    for (int i = 0; i < n_c; ++i) {
        xc[i] = T.x0 + T.offset[i] + T.speed * (double)(st->n_internal + 1) * h;
        if (!(xc[i] >= 0.0 && xc[i] <= T.length)) {
            if (why) snprintf(why, n_why, "wheel %d leaves the section: x = %.17g m, the section is [0, %.17g] m",
                              i + 1, xc[i], T.length);
            return -1;
        }
    }
    if (wood_factor(&wood, in) != 0) {
        if (why) snprintf(why, n_why, "the end stiffnesses K make the step matrix singular");
        return -1;
    }
    /* the trial: M (4/h^2 u + 4/h v + a) + C (2/h u + v) - the ends' forces (x1 padded by the band) */
    for (int j = 0; j < IB_KD; ++j) wk->x1[j] = wk->x1[nb + IB_KD + j] = 0.0;
    for (int j = 0; j < nb; ++j) wk->x1[j + IB_KD] = c4 * st->u[j] + c4h * st->v[j] + st->a[j];
    for (int i = 0; i < nb; ++i) {
        const double *m = T.Mb + (size_t)i * (2 * IB_KD + 1), *x = wk->x1 + i;
        double s = 0.0;
        for (int t = 0; t <= 2 * IB_KD; ++t) s += m[t] * x[t];
        wk->rhs[i] = s;
    }
    for (int p = 0; p < T.n_c_entries; ++p) wk->rhs[T.ci[p]] += T.cv[p] * (c2 * st->u[T.cj[p]] + st->v[T.cj[p]]);
    for (int s = 0; s < 2; ++s) {
        const int b = side_in[s], p0 = T.end_pos[2 * s], p1 = T.end_pos[2 * s + 1];
        if (T.ends_implicit) {
            const double q0 = st->u[p0], q1 = st->u[p1];
            wk->rhs[p0] -= in[b + E_KL] * q0 + in[b + E_KL + 1] * q1 + in[b + E_FLAG];
            wk->rhs[p1] -= in[b + E_KL + 2] * q0 + in[b + E_KL + 3] * q1 + in[b + E_MLAG];
        } else {
            wk->rhs[p0] -= in[b + E_F];
            wk->rhs[p1] -= in[b + E_M];
        }
    }
    solve(&wood, wk->rhs, wk->rhs, 0);  /* rhs = u0 */
    for (int i = 0; i < n_c; ++i) {  /* the wheels' unit responses (the forward sweep from the load's start) */
        int start = T.nb;
        first[i] = kernel_at(xc[i], f[i]);
        for (int d = 0; d < W; ++d) start = T.pos[first[i] + d] < start ? T.pos[first[i] + d] : start;
        for (int j = start; j < T.nb; ++j) wk->g[i][j] = 0.0;
        for (int d = 0; d < W; ++d) wk->g[i][T.pos[first[i] + d]] += f[i][d];
        solve(&wood, wk->g[i], wk->g[i], start);
    }
    for (int i = 0; i < n_c; ++i) {
        double w0 = 0.0;
        for (int d = 0; d < W; ++d) w0 += f[i][d] * wk->rhs[T.pos[first[i] + d]];
        for (int j = 0; j < n_c; ++j) {
            double s = 0.0;
            for (int d = 0; d < W; ++d) s += f[i][d] * wk->g[j][T.pos[first[i] + d]];
            Cm[i][j] = s + (i == j ? T.local_compliance : 0.0);
        }
        d0[i] = -w0 - irregularity(xc[i]);
    }
    for (int i = 0; i < n_c; ++i) {
        if (T.contact_implicit) {
            d0[i] += in[IB_IN_z00_1 + i];
            for (int j = 0; j < n_c; ++j) {
                d0[i] -= in[IB_IN_G1_11 + 2 * i + j] * st->F[j];
                Cm[i][j] += in[IB_IN_G0_11 + 2 * i + j];
            }
        } else {
            d0[i] += in[IB_IN_z_1 + i];
        }
    }
    {
        const int h_status = hertz(n_c, d0, Cm, st->F, F);
        if (h_status == -2) {
            if (why) snprintf(why, n_why, "the contact compression [m] must be finite and its Hertz force "
                              "representable; received %g, %g m (the inputs: the wheels' predictor, the ends)", d0[0],
                              n_c > 1 ? d0[1] : 0.0);
            return -1;
        }
        if (h_status != 0 || !isfinite(F[0]) || !isfinite(F[1])) {
            if (why) snprintf(why, n_why, "the contact forces did not converge (wheels at x = %.17g, %.17g m)", xc[0],
                              n_c > 1 ? xc[1] : xc[0]);
            return -1;
        }
    }
    /* the step taken: u = u0 + sum g_i F_i, Newmark's velocities and accelerations */
    for (int j = 0; j < nb; ++j) {
        double un = wk->rhs[j], uj = st->u[j], vj = st->v[j], aj = st->a[j];
        for (int i = 0; i < n_c; ++i) un += wk->g[i][j] * F[i];
        st->a[j] = c4 * (un - uj) - c4h * vj - aj;
        st->v[j] = c2 * (un - uj) - vj;
        st->u[j] = un;
    }
    for (int i = 0; i < n_c; ++i) {
        double s = T.local_compliance * F[i];
        for (int d = 0; d < W; ++d) s += f[i][d] * st->u[T.pos[first[i] + d]];
        w[i] = s;
        st->F[i] = F[i];
    }
    st->n_internal += 1;
    outputs(st, w);
    return 0;
}

int ib_port_step(ib_state *st, int64_t n_sub, char *why, size_t n_why) {
    ib_work *wk;
    int r;
    if (n_sub != 1) {  /* (the shell refuses it first: IB_ONE_STEP) */
        if (why) snprintf(why, n_why, "the track takes one internal step per communication step");
        return -1;
    }
    wk = (ib_work *)malloc(sizeof *wk);  /* (track_step writes st only once the step is certain) */
    if (!wk) {
        if (why) snprintf(why, n_why, "out of memory");
        return -1;
    }
    r = track_step(st, wk, why, n_why);
    free(wk);
    return r;
}

double ib_port_time(const ib_state *st) { return st->t0 + (double)st->n_internal * IB_H; }

void ib_reset_state(ib_state *st, double t0) {
    double w[2] = {0.0, 0.0};
    memset(st, 0, sizeof *st);
    st->t0 = t0;
    outputs(st, w);
}

static int bounded_all(const double *x, size_t n) {
    for (size_t k = 0; k < n; ++k)
        if (!(fabs(x[k]) <= IB_STATE_BOUND)) return 0;
    return 1;
}

/* the section's step is affine in its state with coefficients far below 1e150 (4 / h^2 M), and the
   contact forces are bounded by the predictor: a state within IB_STATE_BOUND steps finitely */
int ib_state_valid(const ib_state *st) {
    return bounded_all(st->in, IB_N_IN) && bounded_all(st->out, IB_N_OUT) && isfinite(st->t0) && st->n_internal >= 0 && bounded_all(st->F, 2) &&
           st->F[0] >= 0.0 && st->F[1] >= 0.0 && bounded_all(st->u, IB_NB) && bounded_all(st->v, IB_NB) &&
           bounded_all(st->a, IB_NB);
}

int ib_outputs_finite(const ib_state *st) {
    for (int o = 0; o < IB_N_OUT; ++o)
        if (!isfinite(st->out[o])) return 0;
    return 1;
}

int ib_steps_finitely(const ib_state *st) { return ib_state_valid(st); }
