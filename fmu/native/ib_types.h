/* infinite-beam native FMU: data types of the discretised boundary.
 *
 * The numbers themselves are generated at build time (ib_model.h, written by
 * `infinite-beam build-fmu --native`): the exact discrete state space of the
 * Timoshenko port, or the convolution quadrature with its sum-of-exponentials
 * history of the Euler-Bernoulli port (docs/native-fmu.md). Nothing here is
 * mutable: every instance owns its state (ib_state), so any number of
 * instances can run in one process, one per thread. */
#ifndef IB_TYPES_H
#define IB_TYPES_H

#include <stdint.h>

#define IB_N_LOCAL 32                   /* exact local window of the fast history */
#define IB_N_BATCH 32                   /* values folded into the exponentials together */
#define IB_W (IB_N_LOCAL + IB_N_BATCH)  /* ring of recent values */

enum { IB_TIM_ADM = 1, IB_TIM_IMP = 2, IB_EB = 3 };

/* D^nu (or the tempered (s + a)^nu) with the fast history */
typedef struct {
    int L;               /* exponential terms */
    double scale;        /* h^-nu */
    double w0;           /* first weight (h = 1) */
    const double *Cm;    /* IB_N_BATCH x (IB_W + L): history row per batch position */
    const double *E;     /* L x IB_N_BATCH: folding of the oldest batch */
    const double *rB;    /* L: rates to the power IB_N_BATCH */
} ib_frac_data;

/* one degree of freedom (force/w or moment/phi) of the port */
typedef struct {
    int kind;            /* IB_TIM_ADM, IB_TIM_IMP or IB_EB */
    int n;               /* states: Timoshenko admittance [w; x] (n), otherwise x (n) */
    const double *Mzoh;  /* Timoshenko admittance: (n + 2) x (n + 1), [z; u] -> [z'; 0; c.z'] */
    const double *Phi, *G0, *G1, *C;  /* rational part: n x n, n, n, n */
    double d;            /* Timoshenko dashpot [N s/m] or [N m s/rad] */
    double spring;       /* support spring [N/m] or [N m/rad] */
    double c, nu, cg1;   /* Euler-Bernoulli: c (s + a)^nu, C . G1 */
    int bdf2;            /* velocity by BDF2 (1) or backward difference (0) */
    double h;            /* internal step [s] */
    ib_frac_data D;      /* Euler-Bernoulli fractional part */
    int has_corr;        /* starting correction (impedance) */
    double gamma, exact_coef, rho, h_gamma;
    ib_frac_data S;      /* the correction's untempered shadow operator */
} ib_dof_data;

typedef struct {
    const char *name, *unit, *description;
    int is_integer;
    double value;        /* the value baked in at build time */
} ib_param;

#endif
