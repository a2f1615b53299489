/* infinite-beam native FMU, the point port: its data and state types (port.c). The data are
 * generated (model_data.c): the exact discrete state space of the Timoshenko port, or the
 * convolution quadrature with its sum-of-exponentials history of the Euler-Bernoulli port. */
#ifndef IB_PORT_TYPES_H
#define IB_PORT_TYPES_H

#include "frac.h"
#include "held.h"

enum { IB_TIM_ADM = 1, IB_TIM_IMP = 2, IB_EB = 3 };

/* one degree of freedom (force/w or moment/phi) of the port */
typedef struct {
    int kind;            /* IB_TIM_ADM, IB_TIM_IMP or IB_EB */
    int n;               /* states: Timoshenko admittance [w; modes] (n), otherwise x (n) */
    /* Timoshenko admittance: the held-input kernel (n + 2) x (n + 1), [z; u] -> [z'; 0; c.z'], its nonzeros
       compressed (CSR: row r's are val[ptr[r] .. ptr[r + 1]) in columns col[]); the modal form makes it
       ~5 n instead of n^2, and skipping exact zeros changes no sum. Timoshenko impedance: Phi (n x n, block
       diagonal) the same way */
    const int *ptr, *col;
    const double *val;
    const double *Phi, *G0, *G1, *C;  /* rational part: n x n, n, n, n (Phi: Euler-Bernoulli; Timoshenko
                                         impedance: ptr, col, val) */
    double d;            /* Timoshenko dashpot [N s/m] or [N m s/rad] */
    double spring;       /* support spring [N/m] or [N m/rad] */
    double c, cg1;       /* Euler-Bernoulli: c (s + a)^nu, C . G1 */
    int bdf2;            /* velocity by BDF2 (1) or backward difference (0) */
    double h;            /* internal step [s] */
    ib_frac_op F;        /* Euler-Bernoulli fractional part (frac.h) */
    int has_held;        /* Euler-Bernoulli admittance: the held-load correction of the outputs (held.h) */
    ib_held_data H;
} ib_dof_data;


/* ------------------------------------------------------------------ state */
typedef struct {
    double z[IB_NZ_MAX + 2];
    double u_prev;
    ib_frac_state F;
    ib_held held;
    double wh0, wh1;
    int64_t n_steps;
} ib_dof_state;

typedef struct {
    ib_dof_state dof[2];
    double in[4], out[5], prev_in[4];  /* (IB_N_IN <= 4, IB_N_OUT <= 5 for either causality) */
    double energy, t0;
    int64_t n_internal;
} ib_state;

extern const ib_dof_data ib_dofs[2];

typedef char ib_check_sizes[(IB_N_IN <= 4 && IB_N_OUT <= 5) ? 1 : -1];

#endif
