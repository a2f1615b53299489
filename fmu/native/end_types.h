/* infinite-beam native FMU, the semi-infinite beam end: its data and state types (end.c).
 *
 * The Timoshenko end S(s) = s D + E + C (sI - A)^-1 B plus the end springs, stepped exactly by the
 * library's kernel (stepping.StepKernel with two inputs): [z'; 0 (4 rows); y] = K [z; u0; du], with
 * z = [w, phi, x] and the load [F, M] held (admittance) or z = x driven by [w, phi] linear over the
 * step (impedance, y = C x). The data are generated (model_data.c) from TimoshenkoEnd.export(). */
#ifndef IB_END_TYPES_H
#define IB_END_TYPES_H

typedef struct {
    int m;                 /* kernel states */
    /* the kernel's m + 2 rows that are not zero (z' and y), compressed (CSR: the nonzeros of row r are
       val[ptr[r] .. ptr[r + 1]) in columns col[]): the impedance end's block-diagonal Phi makes it ~10x
       sparser than dense, and skipping exact zeros changes no sum */
    const int *ptr, *col;
    const double *val;
    /* the lagged history force's kernel part in one product: lag = K_y[:, :m] K_z (2 x (m + 4), row-major),
       K_z and K_y the kernel's z' and y rows; applied to [z; q; -q] */
    const double *lag;
    double Dinv[4], D[4];  /* the end dashpots D [N s/m ...] and their inverse, row-major 2 x 2 */
    double EK[4];          /* E + K_s: the constant coupling and the end springs */
    double Keff[4];        /* super-element: [F, M]_n = K_eff q_n + f_hist (trapezoidal velocity) */
    double Klag[4];        /* lagged super-element: the next history force = K_lag q_next + f_lag */
    double h;              /* internal step [s] */
} ib_end_data;

extern const ib_end_data ib_end;

typedef struct {
    double z[IB_NZ_MAX];
    double q[2], v[2];     /* [w, phi] and their rates at the last step */
    int64_t n_steps;
} ib_end_state;

typedef struct {
    ib_end_state e;
    double in[IB_N_IN], out[IB_N_OUT], prev_in[IB_N_IN];
    double energy, t0;
    int64_t n_internal;
} ib_state;

#endif
