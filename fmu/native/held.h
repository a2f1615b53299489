/* infinite-beam native FMU: the held-load correction of the Euler-Bernoulli admittance outputs (the
 * point port's DOF, port.c, and the end, end.c), without FMI; ports/held_load.py operation by operation.
 *
 * q_out = (3 q_n - q_{n-1}) / 2 + sum_m delta_m dF_{n-m+1} over the last IB_N_HELD jumps of the held
 * load, the rate the BDF2 difference of q_out. Dm = [delta_1 ... delta_N] (p x p IB_N_HELD, row-major),
 * the jumps newest first; the data are generated from HeldLoadCorrection.export(). */
#ifndef IB_HELD_H
#define IB_HELD_H

#include "frac.h"  /* (IB_STATE_BOUND) */

typedef struct {
    int p;               /* inputs (1: a point DOF, 2: the end) */
    const double *Dm;
} ib_held_data;

typedef struct {
    double jumps[2 * IB_N_HELD];
    double u_prev[2], q_prev[2], out0[2], out1[2];  /* out0, out1: the outputs q_out,{n-2}, q_out,{n-1} */
    int64_t n;
} ib_held;

static inline void held_output(const ib_held_data *d, ib_held *s, const double *q, const double *u, double h,
                               double *out, double *rate) {
    const int p = d->p, n = p * IB_N_HELD;
    memmove(s->jumps + p, s->jumps, (size_t)(n - p) * sizeof(double));
    for (int r = 0; r < p; ++r) s->jumps[r] = u[r] - s->u_prev[r];
    for (int r = 0; r < p; ++r) {
        const double *row = d->Dm + (size_t)r * (size_t)n;
        double c = 0.0;
        for (int k = 0; k < n; ++k) c += row[k] * s->jumps[k];
        out[r] = (0.5 * (3.0 * q[r] - s->q_prev[r])) + c;
        rate[r] = s->n >= 1 ? (3.0 * out[r] - 4.0 * s->out1[r] + s->out0[r]) / (2.0 * h) : (out[r] - s->out1[r]) / h;
        s->u_prev[r] = u[r];
        s->q_prev[r] = q[r];
        s->out0[r] = s->out1[r];
        s->out1[r] = out[r];
    }
    s->n++;
}

static inline int held_valid(const ib_held *s) {
    const double *x[5] = {s->jumps, s->u_prev, s->q_prev, s->out0, s->out1};
    const int len[5] = {2 * IB_N_HELD, 2, 2, 2, 2};
    for (int m = 0; m < 5; ++m)
        for (int k = 0; k < len[m]; ++k)
            if (!(fabs(x[m][k]) <= IB_STATE_BOUND)) return 0;
    return s->n >= 0;
}

#endif
