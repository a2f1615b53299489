/* infinite-beam native FMU: the point port model (the discretised boundary at a port), without FMI.
 *
 * C99, libm only. The stepping mirrors the library's PortModel operation by operation
 * (docs/native-fmu.md), so the FMU and the library agree to rounding. */
#include <math.h>
#include <string.h>

#include "model.h"

/* x_n = xp + G1 w_n with w linear over the step, xp = Phi x + (G0 - G1) w_{n-1}
   (the G0 slot of an Euler-Bernoulli DOF holds G0 - G1, as the library's kernel); returns C . xp */
static double rational_pred(const ib_dof_data *d, const ib_dof_state *s, double *xp) {
    const double w0 = s->wh1;
    double v = 0.0;
    for (int i = 0; i < d->n; ++i) {
        double a = 0.0;
        for (int j = 0; j < d->n; ++j) a += d->Phi[i * d->n + j] * s->z[j];
        xp[i] = a + d->G0[i] * w0;
    }
    for (int i = 0; i < d->n; ++i) v += d->C[i] * xp[i];
    return v;
}

static double eb_commit(const ib_dof_data *d, ib_dof_state *s, double w, const double *xp) {
    double v;
    frac_commit(&d->F, &s->F, w);
    for (int i = 0; i < d->n; ++i) s->z[i] = xp[i] + d->G1[i] * w;
    if (d->bdf2 && s->n_steps >= 1) v = (3.0 * w - 4.0 * s->wh1 + s->wh0) / (2.0 * d->h);
    else v = (w - s->wh1) / d->h;
    s->wh0 = s->wh1;
    s->wh1 = w;
    s->n_steps++;
    return v;
}

/* ------------------------------------------------------ one internal step */
static void step_admittance(const ib_dof_data *d, ib_dof_state *s, double u, double *w, double *v) {
    if (d->kind == IB_TIM_ADM) {
        const int n = d->n;
        double out[IB_NZ_MAX + 2];
        s->z[n] = u;
        for (int i = 0; i < n + 2; ++i) {
            double a = 0.0;
            for (int k = d->ptr[i]; k < d->ptr[i + 1]; ++k) a += d->val[k] * s->z[d->col[k]];
            out[i] = a;
        }
        memcpy(s->z, out, (size_t)n * sizeof(double));
        *w = out[0];
        *v = (u - out[n + 1]) / d->d;
        s->n_steps++;
    } else {
        double xp[IB_NZ_MAX + 1];
        const double v1p = rational_pred(d, s, xp);
        const double a = d->spring + d->c * frac_implicit(&d->F, &s->F) + d->cg1;
        const double ww = (u - d->c * frac_history(&d->F, &s->F) - v1p) / a;
        *v = eb_commit(d, s, ww, xp);
        *w = ww;
        if (d->has_held) held_output(&d->H, &s->held, &ww, &u, d->h, w, v);
    }
}

static double step_impedance(const ib_dof_data *d, ib_dof_state *s, double w1, double v1) {
    if (d->kind == IB_TIM_IMP) {
        const int n = d->n;
        double x[IB_NZ_MAX + 1], cx = 0.0;
        for (int i = 0; i < n; ++i) {
            double a = 0.0;
            for (int k = d->ptr[i]; k < d->ptr[i + 1]; ++k) a += d->val[k] * s->z[d->col[k]];
            x[i] = a + d->G0[i] * s->u_prev + d->G1[i] * (w1 - s->u_prev);
        }
        for (int i = 0; i < n; ++i) cx += d->C[i] * x[i];
        memcpy(s->z, x, (size_t)n * sizeof(double));
        s->u_prev = w1;
        s->n_steps++;
        return d->spring * w1 + d->d * v1 + cx;
    } else {
        double xp[IB_NZ_MAX + 1];
        const double v1p = rational_pred(d, s, xp);
        const double val = frac_implicit(&d->F, &s->F) * w1 + frac_history(&d->F, &s->F);
        const double F = d->spring * w1 + d->c * val + v1p + d->cg1 * w1;
        eb_commit(d, s, w1, xp);
        return F;
    }
}

/* ------------------------------------------------------------ port level */
static void port_admittance(ib_state *st, int64_t n_sub) {
    const double F_in = st->in[0], M_in = st->in[1];
    const int rot = !(M_in == 0.0 && st->dof[1].n_steps == 0);
    double w = st->out[0], v = st->out[1], phi = st->out[2], phid = st->out[3], E = st->energy;
    for (int64_t j = 0; j < n_sub; ++j) {
        double F = F_in, w1, phi1;
        if (IB_PULSE_IMPULSE != 0.0) F += ib_pulse_force(st->n_internal + j, IB_PULSE_IMPULSE);
        step_admittance(&ib_dofs[0], &st->dof[0], F, &w1, &v);
        E += F * (w1 - w);
        w = w1;
        if (rot) {
            step_admittance(&ib_dofs[1], &st->dof[1], M_in, &phi1, &phid);
            E += M_in * (phi1 - phi);
            phi = phi1;
        }
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[0] = w; st->out[1] = v; st->out[2] = phi; st->out[3] = phid; st->out[4] = E;
}

static void port_impedance(ib_state *st, int64_t n_sub) {
    const double *i = st->in, *p = st->prev_in;
    double F = st->out[0], M = st->out[1], E = st->energy;
    for (int64_t j = 1; j <= n_sub; ++j) {
        const double a = (double)j / (double)n_sub, b = a - 1.0 / (double)n_sub;
        const double w0 = p[0] + b * (i[0] - p[0]), w1 = p[0] + a * (i[0] - p[0]);
        const double f0 = p[2] + b * (i[2] - p[2]), f1 = p[2] + a * (i[2] - p[2]);
        const double F1 = step_impedance(&ib_dofs[0], &st->dof[0], w1, p[1] + a * (i[1] - p[1]));
        double M1;
        E += 0.5 * (F + F1) * (w1 - w0);
        F = F1;
        M1 = step_impedance(&ib_dofs[1], &st->dof[1], f1, p[3] + a * (i[3] - p[3]));
        E += 0.5 * (M + M1) * (f1 - f0);
        M = M1;
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[0] = F; st->out[1] = M; st->out[2] = E;
    memcpy(st->prev_in, st->in, sizeof st->prev_in);
}

double ib_port_time(const ib_state *st) { return st->t0 + (double)st->n_internal * IB_H; }

void ib_reset_state(ib_state *st, double t0) {
    memset(st, 0, sizeof *st);
    st->t0 = t0;
}

/* ---------------------------------------------------------------- checks */
static int finite_all(const double *x, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

/* the states within IB_STATE_BOUND (frac.h): the admittance port's w slot is recomputed from the modes at
   every step, so a crafted value there would step finitely and still be nonsense */
static int bounded_all(const double *x, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!(fabs(x[i]) <= IB_STATE_BOUND)) return 0;
    return 1;
}

int ib_state_valid(const ib_state *st) {
    if (!finite_all(st->in, 4) || !finite_all(st->out, 5) || !finite_all(st->prev_in, 4)) return 0;
    if (!isfinite(st->energy) || !isfinite(st->t0) || st->n_internal < 0) return 0;
    for (int k = 0; k < 2; ++k) {
        const ib_dof_state *s = &st->dof[k];
        if (!bounded_all(s->z, IB_NZ_MAX + 2) || !isfinite(s->u_prev) || !isfinite(s->wh0) || !isfinite(s->wh1))
            return 0;
        if (s->n_steps < 0 || !frac_valid(&s->F) || !held_valid(&s->held)) return 0;
    }
    return 1;
}

int ib_port_step(ib_state *st, int64_t n_sub, char *why, size_t n_why) {
    (void)why; (void)n_why;  /* (a port's step is always taken) */
    if (IB_CAUSALITY == 1) port_admittance(st, n_sub);
    else port_impedance(st, n_sub);
    return 0;
}

int ib_outputs_finite(const ib_state *st) {
    for (int o = 0; o < IB_N_OUT; ++o)
        if (!isfinite(st->out[o])) return 0;
    return 1;
}

/* a state from which one internal step stays finite (a crafted state of huge finite numbers does not) */
int ib_steps_finitely(const ib_state *st) {
    ib_state trial = *st;
    ib_port_step(&trial, 1, NULL, 0);
    return ib_outputs_finite(&trial);
}
