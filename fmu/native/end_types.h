/* infinite-beam native FMU, the semi-infinite beam end: its data and state types (end.c).
 *
 * The Timoshenko end S(s) = s D + E + C (sI - A)^-1 B plus the end springs, stepped exactly by the
 * library's kernel (stepping.StepKernel with two inputs): [z'; 0 (4 rows); y] = K [z; u0; du], with
 * z = [w, phi, x] and the load [F, M] held (admittance) or z = x driven by [w, phi] linear over the
 * step (impedance, y = C x). The data are generated (model_data.c) from TimoshenkoEnd.export().
 *
 * The Euler-Bernoulli end S(s) = the tempered fractional asymptote [[c11 D^3/2, c12 D], [c12 D, c22 D^1/2]]
 * (four operators, frac.h) plus the rational part x' = A x + B q, y = C x (q linear over the step, as
 * stepping.RationalPart), plus the end springs; the 2 x 2 port equation collocated at the step end. From
 * EulerBernoulliEnd.export(). */
#ifndef IB_END_TYPES_H
#define IB_END_TYPES_H

#include "frac.h"
#include "held.h"

enum { IB_END_TIM = 1, IB_END_EB = 2 };
/* the Euler-Bernoulli end's operators: D^3/2 and D^1 of w, D^1 and D^1/2 of phi */
enum { IB_OP_W15, IB_OP_W1, IB_OP_P1, IB_OP_P05 };

typedef struct {
    int model;             /* IB_END_TIM or IB_END_EB */
    /* ---- Timoshenko */
    int m;                 /* kernel states */
    /* the kernel's z' rows but the modes' (below: [w, phi] of the admittance end, dense), compressed (CSR:
       the nonzeros of row r are val[ptr[r] .. ptr[r + 1]) in columns col[]); skipping exact zeros changes
       no sum. Its y rows are post's first two (below) */
    const int *ptr, *col;
    const double *val;
    const int *split;      /* row r's entries in the state columns (< m) are ptr[r] .. split[r], then the inputs' */
    /* the modes' z' rows (two state columns: a 2 x 2 or 1 x 1 block; two input columns: the admittance end's
       held load, or the impedance end's u0 and du of the mode's channel) apart from the compressed rows:
       row pair_row[p] = pair_val[4 p ..] . [z_c0, z_c1, u_i0, u_i1] with (c0, c1) = pair_col[2 p ..] and
       (i0, i1) = pair_in[2 p ..] in u = [u0, du] (a zero value where a row has fewer entries) */
    int n_pair;
    const int *pair_row, *pair_col, *pair_in;
    const double *pair_val;
    /* the lagged history force's kernel part in one product: lag = K_y[:, :m] K_z (2 x (m + 4), row-major),
       K_z and K_y the kernel's z' and y rows; applied to [z; q; -q] */
    const double *lag;
    /* the kernel's y rows and lag's, interleaved for one pass over z: post[4 k + r] is row r's state column k
       (r = 0, 1: the y rows; 2, 3: lag's), post_in the y rows' four input columns (2 x 4) */
    const double *post, *post_in;
    double Dinv[4], D[4];  /* the end dashpots D [N s/m ...] and their inverse, row-major 2 x 2 */
    double EK[4];          /* E + K_s: the constant coupling and the end springs */
    double Keff[4];        /* super-element: [F, M]_n = K_eff q_n + f_hist (trapezoidal velocity) */
    double Klag[4];        /* lagged super-element: the next history force = K_lag q_next + f_lag */
    double h;              /* internal step [s] */
    /* ---- Euler-Bernoulli */
    int n;                 /* states of the rational part */
    /* the rational part, q quadratic over the step (stepping.RationalPart): xp = Phi x + G0 q_{n-1} + G2 q_{n-2},
       x_n = xp + G1 q_n; Phi n x n, G0, G2, G1 n x 2, C 2 x n (row-major) */
    const double *Phi, *G0, *G2, *G1, *C;
    double CG1[4], Ks[4];  /* C G1 and the end springs diag(k, k_phi), 2 x 2 */
    double c11, c12, c22;  /* the asymptote's coefficients */
    ib_frac_op ops[IB_END_OPS];
    ib_held_data H;        /* the admittance end: the held-load correction of the outputs (held.h) */
} ib_end_data;

extern const ib_end_data ib_end;

typedef struct {
    double z[IB_NZ_MAX];   /* Timoshenko: the kernel's states; Euler-Bernoulli: the rational part's x */
    double q[2], v[2];     /* [w, phi] and their rates at the last step */
    double q_prev[2];      /* Euler-Bernoulli: [w, phi] one step before (q_{n-2} of the BDF2 velocity and the
                              rational part's quadratic step) */
    ib_frac_state ops[IB_END_OPS];
    ib_held held;
    double qo[2], vo[2];   /* the admittance outputs: q, v (Timoshenko) or their held-load correction */
    int64_t n_steps;
} ib_end_state;

typedef struct {
    ib_end_state e;
    double in[IB_N_IN], out[IB_N_OUT], prev_in[IB_N_IN];
    double energy, t0;
    int64_t n_internal;
} ib_state;

#endif
