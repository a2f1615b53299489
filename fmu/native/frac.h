/* infinite-beam native FMU: the fractional derivative of the Euler-Bernoulli models (the point port's
 * DOF, port.c, and the end's four entries, end.c), without FMI.
 *
 * One operator is the library's FractionalDerivative with its fast history (fractional.py): a convolution
 * quadrature D^nu w(t_n) ~ h^-nu sum omega_j w_{n-j} whose older values live in a sum of exponentials,
 * and, optionally, the starting correction c_n w_1 computed by an untempered shadow operator on the
 * sequence t_j^gamma. The data (weights, rows, rates) are generated from the operator's export(); the
 * sums here are taken left to right, as the library takes them, so both agree to rounding. */
#ifndef IB_FRAC_H
#define IB_FRAC_H

#include <math.h>
#include <string.h>

#define IB_W (IB_N_LOCAL + IB_N_BATCH)  /* ring of recent values of the fast history */

typedef struct {
    int L;               /* exponential terms */
    double scale;        /* h^-nu */
    double w0;           /* first weight (h = 1) */
    const double *Cm;    /* IB_N_BATCH x (IB_W + L): history row per batch position */
    const double *E;     /* L x IB_N_BATCH: folding of the oldest batch */
    const double *rB;    /* L: rates to the power IB_N_BATCH */
} ib_frac_data;

/* one operator: the quadrature D and, with a starting correction, its constants and shadow S */
typedef struct {
    ib_frac_data D;
    int has_corr;
    double gamma, exact_coef, rho, h_gamma, h, nu;
    ib_frac_data S;
} ib_frac_op;

typedef struct {
    double z[IB_FZ_MAX];
    int64_t n, delta;
    double w1;
} ib_frac;

/* an operator's state: its own history and its shadow's */
typedef struct {
    ib_frac D, S;
} ib_frac_state;

static inline double frac_hist(const ib_frac_data *fd, const ib_frac *f) {
    const int n = IB_W + fd->L;
    const double *row = fd->Cm + (size_t)f->delta * (size_t)n;
    double s = 0.0;
    for (int k = 0; k < n; ++k) s += row[k] * f->z[k];
    return s;
}

static inline void frac_push(const ib_frac_data *fd, ib_frac *f, double w) {
    f->z[IB_N_LOCAL + f->delta] = w;
    if (++f->delta == IB_N_BATCH) { /* fold the oldest batch into the exponentials */
        double *S = f->z + IB_W;
        for (int l = 0; l < fd->L; ++l) {
            const double *Er = fd->E + (size_t)l * IB_N_BATCH;
            double e = 0.0;
            for (int i = 0; i < IB_N_BATCH; ++i) e += Er[i] * f->z[i];
            S[l] = S[l] * fd->rB[l] + e;
        }
        memmove(f->z, f->z + IB_N_BATCH, IB_N_LOCAL * sizeof(double));
        memset(f->z + IB_N_LOCAL, 0, IB_N_BATCH * sizeof(double));
        f->delta = 0;
    }
}

/* the starting correction's coefficient c_n of w_1 */
static inline double frac_corr_coef(const ib_frac_op *op, const ib_frac_state *s, int64_t n) {
    const double t_n = (double)n * op->h;
    const double exact = op->exact_coef * pow(t_n, op->gamma - op->nu);
    const double cq = op->S.scale * op->S.w0 * pow(t_n, op->gamma) + op->S.scale * frac_hist(&op->S, &s->S);
    return (exact - cq) / op->h_gamma * pow(op->rho, (double)(n - 1));
}

/* the coefficient of the unknown w_n in D^nu w(t_n), n = s->D.n + 1 */
static inline double frac_implicit(const ib_frac_op *op, const ib_frac_state *s) {
    double a = op->D.scale * op->D.w0;
    if (op->has_corr && s->D.n == 0) a += frac_corr_coef(op, s, 1);
    return a;
}

/* the part of D^nu w(t_n) that does not involve w_n */
static inline double frac_history(const ib_frac_op *op, const ib_frac_state *s) {
    const int64_t n = s->D.n + 1;
    double out = op->D.scale * frac_hist(&op->D, &s->D);
    if (op->has_corr && n >= 2) out += frac_corr_coef(op, s, n) * s->D.w1;
    return out;
}

/* record w_n and advance */
static inline void frac_commit(const ib_frac_op *op, ib_frac_state *s, double w) {
    const int64_t n = s->D.n + 1;
    frac_push(&op->D, &s->D, w);
    if (n == 1) s->D.w1 = w;
    s->D.n = n;
    if (op->has_corr) {
        frac_push(&op->S, &s->S, pow((double)n * op->h, op->gamma));
        s->S.n = n;
    }
}

/* the largest magnitude a deserialised state value may have: a displacement, rate or history sum of
   1e150 is no state a step ever produced, and products of two such values with the step's coefficients
   stay finite, so a crafted blob of huge finite numbers is refused rather than stepped into overflow */
#define IB_STATE_BOUND 1e150

static inline int frac_valid(const ib_frac_state *s) {
    const ib_frac *f[2] = {&s->D, &s->S};
    for (int m = 0; m < 2; ++m) {
        for (int k = 0; k < IB_FZ_MAX; ++k)
            if (!(fabs(f[m]->z[k]) <= IB_STATE_BOUND)) return 0;
        if (!isfinite(f[m]->w1) || f[m]->n < 0 || f[m]->delta < 0 || f[m]->delta >= IB_N_BATCH) return 0;
    }
    return 1;
}

#endif
