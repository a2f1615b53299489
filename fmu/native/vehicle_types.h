/* infinite-beam native FMU, the vehicle of a vehicle-track co-simulation: its data and state types
 * (vehicle.c; docs/cosimulation.md, docs/native-fmu.md).
 *
 * A linear vehicle (a two-axle bogie or a wheel, per rail) stepped by Newmark's average acceleration as
 * the library's VehicleIntegrator: predict q0 = A^-1 (f_ext + M (4/h^2 q + 4/h q' + q'') + C (2/h q + q')),
 * commit q = q0 - G F. With the implicit coupling it is one step behind and sends the two-step predictor
 * of its wheels, z_{n+1} = z00 - G1 F_n - G0 F_{n+1} (cosim.models.VehicleModel). The data are generated
 * (model_data.c) from cosim.export.vehicle_export. */
#ifndef IB_VEHICLE_TYPES_H
#define IB_VEHICLE_TYPES_H

#include "frac.h"  /* (IB_STATE_BOUND) */

#define IB_NQ_MAX 4

typedef struct {
    int n_q, n_c;                       /* DOFs (bogie 4: wheel 1, wheel 2, frame bounce, pitch; wheel 1), contacts */
    double A_inv[IB_NQ_MAX * IB_NQ_MAX]; /* (K + 2/h C + 4/h^2 M)^-1, row-major */
    double M[IB_NQ_MAX * IB_NQ_MAX], C[IB_NQ_MAX * IB_NQ_MAX];
    double G[IB_NQ_MAX * 2];            /* A^-1 B: the DOFs' response to unit upward contact forces, n_q x 2 */
    int cdof[2];                        /* the wheels' DOFs */
    double f[IB_NQ_MAX], hold[IB_NQ_MAX], q_static[IB_NQ_MAX];  /* the loads, the holding force, the rest */
    double G0[4], G1[4];                /* the predictor's constant matrices, 2 x 2 (zero beyond n_c) */
    double h, ramp;                     /* [s]: the step and the static loads' ramp-in time */
    int implicit;                       /* coupling 1 (lag-compensated predictors) or 2 (plain) */
} ib_vehicle_data;

extern const ib_vehicle_data ib_vehicle;

typedef struct {
    double in[IB_N_IN], out[IB_N_OUT];
    double t0;
    int64_t n_internal;                 /* communication steps taken (the vehicle's state is one behind when lagging) */
    int64_t lagging;
    double q[3][IB_NQ_MAX];             /* q, q', q'' */
} ib_state;

#endif
