/* infinite-beam native FMU: the semi-infinite beam end (Timoshenko or Euler-Bernoulli), without FMI.
 *
 * C99, libm only. The stepping mirrors the library's EndPortModel, TimoshenkoEnd and EulerBernoulliEnd
 * operation by operation (docs/native-fmu.md): sub-steps of h with the inputs held (admittance, plus the built-in
 * end pulses) or reached linearly (impedance), the work done on the end, and after every
 * communication step of the impedance end its super-element (K_eff, the history force) and the
 * lagged super-element a Jacobi master needs (K_lag, and f_lag from a trial commit). */
#include <math.h>
#include <string.h>

#include "model.h"

/* outputs of the impedance end: F, M, energy, K11..K22, F_hist, M_hist, KL11..KL22, F_lag, M_lag */
enum { O_F, O_M, O_E, O_K, O_FH = O_K + 4, O_KL = O_FH + 2, O_FL = O_KL + 4 };

/* one compressed z' row on [z; u]: its state columns (sorted, < m) on z, then its input columns on u
   (the sums in column order) */
static double kernel_row(int r, const double *z, const double u[4]) {
    const int m = ib_end.m, split = ib_end.split[r], end = ib_end.ptr[r + 1];
    double a = 0.0;
    for (int k = ib_end.ptr[r]; k < split; ++k) a += ib_end.val[k] * z[ib_end.col[k]];
    for (int k = split; k < end; ++k) a += ib_end.val[k] * u[ib_end.col[k] - m];
    return a;
}

/* the kernel's two y rows on [z; u] (post's first two; zero entries add exact zeros, so the sums are the
   compressed rows' in column order) */
static void y_rows(const double *z, const double u[4], double y[2]) {
    const double *P = ib_end.post;
    double a0 = 0.0, a1 = 0.0;
    for (int k = 0; k < ib_end.m; ++k) {
        a0 += P[4 * k] * z[k];
        a1 += P[4 * k + 1] * z[k];
    }
    for (int j = 0; j < 4; ++j) {
        a0 += ib_end.post_in[j] * u[j];
        a1 += ib_end.post_in[4 + j] * u[j];
    }
    y[0] = a0;
    y[1] = a1;
}

/* one kernel product: znew (m values) and y (2) for the input u0 at the start and u0 + du at the end */
static void kernel(const ib_end_state *s, const double u0[2], const double du[2], double *znew, double y[2]) {
    const int m = ib_end.m;
    const double u[4] = {u0[0], u0[1], du[0], du[1]};
    for (int r = 0; r < m; ++r)  /* the dense z' rows ([w, phi]; the pairs' rows are empty here) */
        if (ib_end.ptr[r] != ib_end.ptr[r + 1]) znew[r] = kernel_row(r, s->z, u);
    for (int p = 0; p < ib_end.n_pair; ++p) {  /* the modes' rows */
        const double *v = ib_end.pair_val + 4 * p;
        const int *c = ib_end.pair_col + 2 * p, *i = ib_end.pair_in + 2 * p;
        znew[ib_end.pair_row[p]] = v[0] * s->z[c[0]] + v[1] * s->z[c[1]] + v[2] * u[i[0]] + v[3] * u[i[1]];
    }
    y_rows(s->z, u, y);
}

static void mat2(const double A[4], const double x[2], double out[2]) {
    out[0] = A[0] * x[0] + A[1] * x[1];
    out[1] = A[2] * x[0] + A[3] * x[1];
}

/* admittance: the load u = [F, M] held over the step -> q = [w, phi], v */
static void tim_admittance(ib_end_state *s, const double u[2]) {
    const double zero[2] = {0.0, 0.0};
    double znew[IB_NZ_MAX], y[2], r[2];
    kernel(s, u, zero, znew, y);
    memcpy(s->z, znew, (size_t)ib_end.m * sizeof(double));
    r[0] = u[0] - y[0]; r[1] = u[1] - y[1];
    s->q[0] = znew[0]; s->q[1] = znew[1];
    mat2(ib_end.Dinv, r, s->v);
    memcpy(s->qo, s->q, sizeof s->qo);
    memcpy(s->vo, s->v, sizeof s->vo);
    s->n_steps++;
}

/* impedance: q, v at the step end (q linear from the last step) -> [F, M] */
static void tim_impedance(ib_end_state *s, const double q[2], const double v[2], double F[2]) {
    double znew[IB_NZ_MAX], y[2], dq[2] = {q[0] - s->q[0], q[1] - s->q[1]}, a[2], b[2];
    kernel(s, s->q, dq, znew, y);
    memcpy(s->z, znew, (size_t)ib_end.m * sizeof(double));
    mat2(ib_end.D, v, a);
    mat2(ib_end.EK, q, b);
    F[0] = a[0] + b[0] + y[0];
    F[1] = a[1] + b[1] + y[1];
    s->q[0] = q[0]; s->q[1] = q[1]; s->v[0] = v[0]; s->v[1] = v[1];
    s->n_steps++;
}

/* the super-element's two products on the committed state in one pass over z: the history force's y rows
   (f_hist of the next step: [F, M]_n = K_eff q_n + f_hist, the step with q_n = 0) and the lagged history
   force's precomputed rows (ib_end.lag); each sum in the compressed rows' order (zero entries add exact
   zeros) */
static void tim_super_products(const ib_end_state *s, double f[2], double yl[2]) {
    const int m = ib_end.m;
    const double *P = ib_end.post, *L0 = ib_end.lag, *L1 = ib_end.lag + (m + 4);
    const double u[4] = {s->q[0], s->q[1], -s->q[0], -s->q[1]};
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, w[2], d[2];
    for (int k = 0; k < m; ++k) {
        const double z = s->z[k];
        a0 += P[4 * k] * z;
        a1 += P[4 * k + 1] * z;
        a2 += P[4 * k + 2] * z;
        a3 += P[4 * k + 3] * z;
    }
    for (int j = 0; j < 4; ++j) {
        a0 += ib_end.post_in[j] * u[j];
        a1 += ib_end.post_in[4 + j] * u[j];
    }
    w[0] = 2.0 * s->q[0] / ib_end.h + s->v[0];
    w[1] = 2.0 * s->q[1] / ib_end.h + s->v[1];
    mat2(ib_end.D, w, d);
    f[0] = -d[0] + a0;
    f[1] = -d[1] + a1;
    yl[0] = a2 + (L0[m] * s->q[0] + L0[m + 1] * s->q[1] - L0[m + 2] * s->q[0] - L0[m + 3] * s->q[1]);
    yl[1] = a3 + (L1[m] * s->q[0] + L1[m + 1] * s->q[1] - L1[m + 2] * s->q[0] - L1[m + 3] * s->q[1]);
}

/* ------------------------------------------------------------ Euler-Bernoulli */
/* the 2 x 2 implicit coefficient of q_n in [F, M]_n (the step's stiffness) */
static void eb_matrix(const ib_end_state *s, double A[4]) {
    const ib_frac_op *o = ib_end.ops;
    const double f[4] = {ib_end.c11 * frac_implicit(&o[IB_OP_W15], &s->ops[IB_OP_W15]),
                         ib_end.c12 * frac_implicit(&o[IB_OP_P1], &s->ops[IB_OP_P1]),
                         ib_end.c12 * frac_implicit(&o[IB_OP_W1], &s->ops[IB_OP_W1]),
                         ib_end.c22 * frac_implicit(&o[IB_OP_P05], &s->ops[IB_OP_P05])};
    for (int k = 0; k < 4; ++k) A[k] = ib_end.Ks[k] + ib_end.CG1[k] + f[k];
}

/* [F, M]_n minus the coefficient times q_n: the fractional histories and the rational prediction
   (xp = Phi x + G0 q_{n-1} + G2 q_{n-2}, y = C xp, sums left to right as stepping.RationalPart) */
static void eb_history(const ib_end_state *s, double hist[2], double *xp) {
    const ib_frac_op *o = ib_end.ops;
    const int n = ib_end.n;
    hist[0] = ib_end.c11 * frac_history(&o[IB_OP_W15], &s->ops[IB_OP_W15])
              + ib_end.c12 * frac_history(&o[IB_OP_P1], &s->ops[IB_OP_P1]);
    hist[1] = ib_end.c12 * frac_history(&o[IB_OP_W1], &s->ops[IB_OP_W1])
              + ib_end.c22 * frac_history(&o[IB_OP_P05], &s->ops[IB_OP_P05]);
    if (n == 0) return;
    for (int i = 0; i < n; ++i) {
        double a = 0.0;
        for (int j = 0; j < n; ++j) a += ib_end.Phi[i * n + j] * s->z[j];
        a += ib_end.G0[2 * i] * s->q[0];
        a += ib_end.G0[2 * i + 1] * s->q[1];
        a += ib_end.G2[2 * i] * s->q_prev[0];
        a += ib_end.G2[2 * i + 1] * s->q_prev[1];
        xp[i] = a;
    }
    for (int r = 0; r < 2; ++r) {
        double y = 0.0;
        for (int i = 0; i < n; ++i) y += ib_end.C[r * n + i] * xp[i];
        hist[r] = hist[r] + y;
    }
}

/* record q_n in the histories and the rational part; returns q_{n-2} in q2 */
static void eb_advance(ib_end_state *s, const double q[2], const double *xp, double q2[2]) {
    const ib_frac_op *o = ib_end.ops;
    frac_commit(&o[IB_OP_W15], &s->ops[IB_OP_W15], q[0]);
    frac_commit(&o[IB_OP_W1], &s->ops[IB_OP_W1], q[0]);
    frac_commit(&o[IB_OP_P1], &s->ops[IB_OP_P1], q[1]);
    frac_commit(&o[IB_OP_P05], &s->ops[IB_OP_P05], q[1]);
    for (int i = 0; i < ib_end.n; ++i)
        s->z[i] = xp[i] + (ib_end.G1[2 * i] * q[0] + ib_end.G1[2 * i + 1] * q[1]);
    q2[0] = s->q_prev[0]; q2[1] = s->q_prev[1];
    s->q_prev[0] = s->q[0]; s->q_prev[1] = s->q[1];
}

static void eb_admittance(ib_end_state *s, const double u[2]) {
    double hist[2], xp[IB_NZ_MAX], A[4], r[2], q[2], q2[2];
    eb_history(s, hist, xp);
    eb_matrix(s, A);
    r[0] = u[0] - hist[0];
    r[1] = u[1] - hist[1];
    {   /* the 2 x 2 solve (Cramer; A is the step stiffness, far from singular) */
        const double det = A[0] * A[3] - A[1] * A[2];
        q[0] = (A[3] * r[0] - A[1] * r[1]) / det;
        q[1] = (A[0] * r[1] - A[2] * r[0]) / det;
    }
    eb_advance(s, q, xp, q2);
    for (int k = 0; k < 2; ++k)  /* BDF2 from the second step on (stepping.backward_velocity) */
        s->v[k] = s->n_steps >= 1 ? (3.0 * q[k] - 4.0 * s->q[k] + q2[k]) / (2.0 * ib_end.h) : (q[k] - s->q[k]) / ib_end.h;
    s->q[0] = q[0]; s->q[1] = q[1];
    s->n_steps++;
    held_output(&ib_end.H, &s->held, s->q, u, ib_end.h, s->qo, s->vo);  /* the outputs of the held load */
}

/* the impedance step from the state's history force hist, prediction xp and step stiffness A (eb_history,
   eb_matrix): the super-element's trial commits start from the state these were just computed for */
static void eb_impedance_from(ib_end_state *s, const double q[2], const double v[2], const double hist[2],
                              const double *xp, const double A[4], double F[2]) {
    double q2[2], Aq[2];
    mat2(A, q, Aq);
    F[0] = Aq[0] + hist[0];
    F[1] = Aq[1] + hist[1];
    eb_advance(s, q, xp, q2);
    s->q[0] = q[0]; s->q[1] = q[1]; s->v[0] = v[0]; s->v[1] = v[1];
    s->n_steps++;
}

static void eb_impedance(ib_end_state *s, const double q[2], const double v[2], double F[2]) {
    double hist[2], xp[IB_NZ_MAX], A[4];
    eb_history(s, hist, xp);
    eb_matrix(s, A);
    eb_impedance_from(s, q, v, hist, xp, A, F);
}

/* ------------------------------------------------------------ either model */
static void step_admittance(ib_end_state *s, const double u[2]) {
    if (ib_end.model == IB_END_EB) eb_admittance(s, u);
    else tim_admittance(s, u);
}

static void step_impedance(ib_end_state *s, const double q[2], const double v[2], double F[2]) {
    if (ib_end.model == IB_END_EB) eb_impedance(s, q, v, F);
    else tim_impedance(s, q, v, F);
}

/* the Euler-Bernoulli end's lagged super-element by trial commits, as the library's lagged_super_element:
   after committing q_next (trapezoidal velocity) the next history force is K_lag q_next + f_lag. After the
   first step K_lag is a constant (ib_end.Klag, the library's steady_lagged_stiffness) and f_lag one trial.
   f, xp and K: the state's history force, prediction and step stiffness, which every trial starts from */
static void eb_lagged(const ib_end_state *s, const double f[2], const double *xp, const double K[4],
                      double Klag[4], double flag[2]) {
    double hist[3][2];
    const int trials = s->n_steps >= 1 ? 1 : 3;
    for (int j = 0; j < trials; ++j) {
        ib_end_state trial = *s;
        const double q[2] = {j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
        double v[2], F[2], xt[IB_NZ_MAX];
        for (int k = 0; k < 2; ++k) v[k] = 2.0 * (q[k] - trial.q[k]) / ib_end.h - trial.v[k];
        eb_impedance_from(&trial, q, v, f, xp, K, F);
        eb_history(&trial, hist[j], xt);
    }
    if (trials == 1) {
        memcpy(Klag, ib_end.Klag, 4 * sizeof(double));
    } else {
        Klag[0] = hist[1][0] - hist[0][0]; Klag[1] = hist[2][0] - hist[0][0];
        Klag[2] = hist[1][1] - hist[0][1]; Klag[3] = hist[2][1] - hist[0][1];
    }
    flag[0] = hist[0][0]; flag[1] = hist[0][1];
}

/* the super-element outputs after a step (and at rest) */
static void super_outputs(ib_state *st) {
    const ib_end_state *s = &st->e;
    double f[2], vt[2], a[2], y[2] = {0.0, 0.0};
    if (ib_end.model == IB_END_EB) {
        double K[4], KL[4], fl[2], xp[IB_NZ_MAX];
        eb_matrix(s, K);
        eb_history(s, f, xp);
        eb_lagged(s, f, xp, K, KL, fl);
        for (int k = 0; k < 4; ++k) {
            st->out[O_K + k] = K[k];
            st->out[O_KL + k] = KL[k];
        }
        st->out[O_FH] = f[0]; st->out[O_FH + 1] = f[1];
        st->out[O_FL] = fl[0]; st->out[O_FL + 1] = fl[1];
        return;
    }
    for (int k = 0; k < 4; ++k) {
        st->out[O_K + k] = ib_end.Keff[k];
        st->out[O_KL + k] = ib_end.Klag[k];
    }
    /* f_lag: the history force after a trial commit of q_next = 0 (trapezoidal velocity), as the library's
       lagged_super_element. The trial's kernel states are K_z [z; q; -q], and the history force reads them
       through the y rows only, so both products are one precomputed 2 x (m + 4) matrix (ib_end.lag) */
    tim_super_products(s, f, y);
    st->out[O_FH] = f[0];
    st->out[O_FH + 1] = f[1];
    vt[0] = 2.0 * (0.0 - s->q[0]) / ib_end.h - s->v[0];  /* the trial's velocity; its q is 0 */
    vt[1] = 2.0 * (0.0 - s->q[1]) / ib_end.h - s->v[1];
    mat2(ib_end.D, vt, a);
    st->out[O_FL] = -a[0] + y[0];
    st->out[O_FL + 1] = -a[1] + y[1];
}

static void port_admittance(ib_state *st, int64_t n_sub) {
    const int pulsed = IB_PULSE_IMPULSE != 0.0 || IB_PULSE_MOMENT_IMPULSE != 0.0;
    double q0 = st->out[0], q1 = st->out[2], E = st->energy;
    for (int64_t j = 0; j < n_sub; ++j) {
        double u[2] = {st->in[0], st->in[1]};
        if (pulsed) {
            u[0] += ib_pulse_force(st->n_internal + j, IB_PULSE_IMPULSE);
            u[1] += ib_pulse_force(st->n_internal + j, IB_PULSE_MOMENT_IMPULSE);
        }
        step_admittance(&st->e, u);
        E += u[0] * (st->e.qo[0] - q0) + u[1] * (st->e.qo[1] - q1);
        q0 = st->e.qo[0];
        q1 = st->e.qo[1];
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[0] = st->e.qo[0]; st->out[1] = st->e.vo[0]; st->out[2] = st->e.qo[1]; st->out[3] = st->e.vo[1];
    st->out[4] = E;
}

static void port_impedance(ib_state *st, int64_t n_sub) {
    const double *i = st->in, *p = st->prev_in;  /* w, v, phi, phi_dot */
    double F = st->out[O_F], M = st->out[O_M], E = st->energy;
    for (int64_t j = 1; j <= n_sub; ++j) {
        const double a = (double)j / (double)n_sub, b = a - 1.0 / (double)n_sub;
        double lin[4], q[2], v[2], FM[2];
        for (int k = 0; k < 4; ++k) lin[k] = p[k] + a * (i[k] - p[k]);
        const double w0 = p[0] + b * (i[0] - p[0]), f0 = p[2] + b * (i[2] - p[2]);
        q[0] = lin[0]; q[1] = lin[2]; v[0] = lin[1]; v[1] = lin[3];
        step_impedance(&st->e, q, v, FM);
        E += 0.5 * (F + FM[0]) * (lin[0] - w0) + 0.5 * (M + FM[1]) * (lin[2] - f0);
        F = FM[0];
        M = FM[1];
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[O_F] = F; st->out[O_M] = M; st->out[O_E] = E;
    memcpy(st->prev_in, st->in, sizeof st->prev_in);
    super_outputs(st);
}

int ib_port_step(ib_state *st, int64_t n_sub, char *why, size_t n_why) {
    (void)why; (void)n_why;  /* (a port's step is always taken) */
    if (IB_CAUSALITY == 1) port_admittance(st, n_sub);
    else port_impedance(st, n_sub);
    return 0;
}

double ib_port_time(const ib_state *st) { return st->t0 + (double)st->n_internal * IB_H; }

void ib_reset_state(ib_state *st, double t0) {
    memset(st, 0, sizeof *st);
    st->t0 = t0;
    if (IB_CAUSALITY == 2) super_outputs(st);
}

static int finite_all(const double *x, size_t n) {
    for (size_t k = 0; k < n; ++k)
        if (!isfinite(x[k])) return 0;
    return 1;
}

static int bounded_all(const double *x, size_t n) {
    for (size_t k = 0; k < n; ++k)
        if (!(fabs(x[k]) <= IB_STATE_BOUND)) return 0;
    return 1;
}

/* the Euler-Bernoulli end's states within IB_STATE_BOUND (frac.h): its steps are affine in them with
   coefficients far below 1e150, so what passes stays finite (the Timoshenko end: ib_steps_finitely, and
   its kernel state bounded too: the admittance end's [w, phi] slots are recomputed from the modes) */
static int eb_state_valid(const ib_end_state *s) {
    if (ib_end.model != IB_END_EB) return 1;
    if (!bounded_all(s->z, IB_NZ_MAX) || !bounded_all(s->q, 2) || !bounded_all(s->v, 2) || !bounded_all(s->q_prev, 2)
        || !bounded_all(s->qo, 2) || !bounded_all(s->vo, 2) || !held_valid(&s->held))
        return 0;
    for (int k = 0; k < IB_END_OPS; ++k)
        if (!frac_valid(&s->ops[k])) return 0;
    return 1;
}

int ib_state_valid(const ib_state *st) {
    const ib_end_state *s = &st->e;
    return finite_all(st->in, IB_N_IN) && finite_all(st->out, IB_N_OUT) && finite_all(st->prev_in, IB_N_IN) &&
           isfinite(st->energy) && isfinite(st->t0) && st->n_internal >= 0 && bounded_all(s->z, IB_NZ_MAX) &&
           finite_all(s->q, 2) && finite_all(s->v, 2) && finite_all(s->q_prev, 2) && s->n_steps >= 0 && eb_state_valid(s);
}

int ib_outputs_finite(const ib_state *st) { return finite_all(st->out, IB_N_OUT); }

/* a state from which one internal step stays finite (a crafted state of huge finite numbers does not) */
int ib_steps_finitely(const ib_state *st) {
    ib_state trial = *st;
    ib_port_step(&trial, 1, NULL, 0);
    return ib_outputs_finite(&trial);
}
