/* infinite-beam native FMU: the model's interface (the FMI shell, fmi2.c, calls only this).
 *
 * The discretised boundary (docs/native-fmu.md): the exact discrete state space of the Timoshenko
 * port, or the convolution quadrature with its sum-of-exponentials history of the Euler-Bernoulli
 * port. Its numbers are generated at build time by `infinite-beam build-fmu --native` (config.h:
 * sizes and constants; model_data.c: the arrays), from the boundaries' public export(). Nothing
 * here is mutable: every instance owns its state (ib_state), so any number of instances can run in
 * one process, one per thread. */
#ifndef IB_MODEL_H
#define IB_MODEL_H

#include <stdint.h>

#include "config.h"

#define IB_W (IB_N_LOCAL + IB_N_BATCH)  /* ring of recent values of the fast history */

enum { IB_TIM_ADM = 1, IB_TIM_IMP = 2, IB_EB = 3 };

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

/* ------------------------------------------------------------------ state */
typedef struct {
    double z[IB_FZ_MAX];
    int64_t n, delta;
    double w1;
} ib_frac;

typedef struct {
    double z[IB_NZ_MAX + 2];
    double u_prev;
    ib_frac D, S;
    double wh0, wh1;
    int64_t n_steps;
} ib_dof_state;

typedef struct {
    ib_dof_state dof[2];
    double in[4], out[5], prev_in[4];
    double energy, t0;
    int64_t n_internal;
} ib_state;

/* the generated data (model_data.c) */
extern const ib_dof_data ib_dofs[2];
extern const ib_param ib_params[IB_N_PARAMS];
extern const char *const ib_in_names[IB_N_IN];
extern const char *const ib_in_units[IB_N_IN];

/* the model (model.c) */
void ib_reset_state(ib_state *st, double t0);          /* rest at time t0 */
void ib_port_step(ib_state *st, int64_t n_sub);        /* n_sub internal steps with the held inputs */
double ib_port_time(const ib_state *st);               /* t0 + n_internal h */
int ib_state_valid(const ib_state *st);                /* finite, in range (a deserialised state) */
int ib_outputs_finite(const ib_state *st);
int ib_steps_finitely(const ib_state *st);             /* one step from st stays finite */

#endif
