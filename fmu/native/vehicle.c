/* infinite-beam native FMU, the vehicle of a vehicle-track co-simulation (vehicle_types.h): one step as
 * cosim.models.VehicleModel.do_step, in C. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

#define V ib_vehicle
typedef char ib_check_io[(IB_IN_F_2 == IB_IN_F_1 + 1 && IB_OUT_z00_2 == IB_OUT_z00_1 + 1 &&
                          IB_OUT_G0_22 == IB_OUT_G0_11 + 3 && IB_OUT_G1_22 == IB_OUT_G1_11 + 3 &&
                          IB_OUT_z_2 == IB_OUT_z_1 + 1 && IB_OUT_v_2 == IB_OUT_v_1 + 1) ? 1 : -1];

static double ramp(double t) {
    return t >= V.ramp ? 1.0 : 0.5 * (1.0 - cos(3.14159265358979323846 * t / V.ramp));
}

/* q0: the step to internal step k without contact forces (VehicleIntegrator.predict) */
static void predict(double q[3][IB_NQ_MAX], int64_t k, double *q0) {
    const int n = V.n_q;
    const double h = V.h, r = 1.0 - ramp((double)k * h);
    double rv[IB_NQ_MAX];
    for (int i = 0; i < n; ++i) {
        double s = V.f[i] + r * V.hold[i];
        for (int j = 0; j < n; ++j)
            s += V.M[i * n + j] * (4.0 / (h * h) * q[0][j] + 4.0 / h * q[1][j] + q[2][j])
                 + V.C[i * n + j] * (2.0 / h * q[0][j] + q[1][j]);
        rv[i] = s;
    }
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int j = 0; j < n; ++j) s += V.A_inv[i * n + j] * rv[j];
        q0[i] = s;
    }
}

/* take the step: q = q0 - G F (VehicleIntegrator.commit) */
static void commit(double q[3][IB_NQ_MAX], const double *q0, const double *F) {
    const double h = V.h;
    for (int i = 0; i < V.n_q; ++i) {
        double s = q0[i], dq;
        for (int j = 0; j < V.n_c; ++j) s -= V.G[i * 2 + j] * F[j];
        dq = s - q[0][i];
        q[2][i] = 4.0 / (h * h) * dq - 4.0 / h * q[1][i] - q[2][i];
        q[1][i] = 2.0 / h * dq - q[1][i];
        q[0][i] = s;
    }
}

static void outputs(ib_state *st) {
    double z00[2] = {0.0, 0.0};
    const int64_t k = st->lagging ? st->n_internal - 1 : st->n_internal;  /* the step the state is at */
    if (V.implicit) {  /* the wheels two steps ahead (one, before the first step) without contact forces */
        double q[3][IB_NQ_MAX], q0[IB_NQ_MAX], zero[2] = {0.0, 0.0};
        memcpy(q, st->q, sizeof q);
        predict(q, k + 1, q0);
        if (st->lagging) {
            commit(q, q0, zero);
            predict(q, k + 2, q0);
        }
        for (int i = 0; i < V.n_c; ++i) z00[i] = q0[V.cdof[i]];
    }
    for (int i = 0; i < 2; ++i) {
        st->out[IB_OUT_z00_1 + i] = z00[i];
        st->out[IB_OUT_z_1 + i] = i < V.n_c ? st->q[0][i] : 0.0;
        st->out[IB_OUT_v_1 + i] = i < V.n_c ? st->q[1][i] : 0.0;  /* the wheels' velocities */
        for (int j = 0; j < 2; ++j) {
            st->out[IB_OUT_G0_11 + 2 * i + j] = V.G0[2 * i + j];
            st->out[IB_OUT_G1_11 + 2 * i + j] = st->lagging ? V.G1[2 * i + j] : 0.0;
        }
    }
    st->out[IB_OUT_z_b] = V.n_q == 4 ? st->q[0][2] : 0.0;
    st->out[IB_OUT_theta_b] = V.n_q == 4 ? st->q[0][3] : 0.0;
}

int ib_port_step(ib_state *st, int64_t n_sub, char *why, size_t n_why) {
    double F[2], q0[IB_NQ_MAX];
    if (n_sub != 1) {  /* (the shell refuses it first: IB_ONE_STEP) */
        if (why) snprintf(why, n_why, "the vehicle takes one internal step per communication step");
        return -1;
    }
    F[0] = st->in[IB_IN_F_1];
    F[1] = st->in[IB_IN_F_2];
    if (!V.implicit) {  /* explicit: the forces just received, held over the step */
        predict(st->q, st->n_internal + 1, q0);
        commit(st->q, q0, F);
    } else if (st->lagging) {  /* implicit: the step to t_n with the forces F_n of that time */
        predict(st->q, st->n_internal, q0);
        commit(st->q, q0, F);
    }
    st->lagging = V.implicit;
    st->n_internal += 1;
    outputs(st);
    return 0;
}

double ib_port_time(const ib_state *st) { return st->t0 + (double)st->n_internal * IB_H; }

void ib_reset_state(ib_state *st, double t0) {
    memset(st, 0, sizeof *st);
    st->t0 = t0;
    memcpy(st->q[0], V.q_static, sizeof V.q_static);
    outputs(st);
}

static int bounded_all(const double *x, size_t n) {
    for (size_t k = 0; k < n; ++k)
        if (!(fabs(x[k]) <= IB_STATE_BOUND)) return 0;
    return 1;
}

/* the vehicle's step is affine in its state with coefficients far below 1e150: a state within
   IB_STATE_BOUND steps finitely */
int ib_state_valid(const ib_state *st) {
    return bounded_all(st->in, IB_N_IN) && bounded_all(st->out, IB_N_OUT) && isfinite(st->t0) && st->n_internal >= 0 &&
           (st->lagging == 0 || (st->lagging == 1 && st->n_internal >= 1)) && bounded_all(&st->q[0][0], sizeof st->q / sizeof(double));
}

int ib_outputs_finite(const ib_state *st) {
    for (int o = 0; o < IB_N_OUT; ++o)
        if (!isfinite(st->out[o])) return 0;
    return 1;
}

int ib_steps_finitely(const ib_state *st) { return ib_state_valid(st); }
