/* infinite-beam native FMU: what the FMI 2.0 and FMI 3.0 shells (fmi2.c, fmi3.c) share — the check of a
 * communication step, the serialised state record, and the step's Jacobian. Only model.h below it; the
 * shells add the FMI API, modes, logging and statuses of their version. */
#ifndef IB_SHELL_H
#define IB_SHELL_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"

#define IB_STATE_VERSION 3u  /* 2: the held-load correction's state; 3: the Timoshenko admittance port in modal form */

typedef struct {
    char magic[8];
    uint32_t version, size;
    uint64_t model_hash;
} ib_header;

#define IB_SERIALIZED_SIZE (sizeof(ib_header) + sizeof(ib_state))

/* how a communication step from t of length dt is taken */
enum { IB_STEP_OK, IB_STEP_BAD_SIZE, IB_STEP_NOT_MULTIPLE, IB_STEP_NOT_ONE, IB_STEP_WRONG_TIME, IB_STEP_BAD_INPUT };

/* IB_STEP_OK and *n_sub internal steps, or why not (the state is not touched); *bad_input is the index of
 * a non-finite input */
static int ib_check_step(const ib_state *st, double t, double dt, int64_t *n_sub, int *bad_input) {
    int64_t n;
    if (!(dt > 0.0) || !isfinite(dt)) return IB_STEP_BAD_SIZE;
    n = (int64_t)llround(dt / IB_H);
    if (n < 1 || fabs(dt - (double)n * IB_H) >
                 IB_STEP_RTOL * dt + IB_STEP_ULPS * (nextafter(fabs(t) + dt, INFINITY) - (fabs(t) + dt)))
        return IB_ONE_STEP ? IB_STEP_NOT_ONE : IB_STEP_NOT_MULTIPLE;
    if (IB_ONE_STEP && n != 1) return IB_STEP_NOT_ONE;
    if (!(fabs(t - ib_port_time(st)) <= IB_TIME_TOL * IB_H)) return IB_STEP_WRONG_TIME;
    for (int k = 0; k < IB_N_IN; ++k)
        if (!isfinite(st->in[k])) {
            *bad_input = k;
            return IB_STEP_BAD_INPUT;
        }
    *n_sub = n;
    return IB_STEP_OK;
}

/* the message of a refused step (IB_STEP_*, from ib_check_step) into buf */
static void ib_step_message(int why, const ib_state *st, double t, double dt, int bad, char *buf, size_t n) {
    switch (why) {
    case IB_STEP_BAD_SIZE:
        snprintf(buf, n, "doStep(t = %.17g s): communication step size dt [s] must be finite and in (0, inf); "
                 "received %.17g", t, dt);
        break;
    case IB_STEP_NOT_MULTIPLE:
        snprintf(buf, n, "doStep(t = %.17g s): communication step size dt [s] must be a positive multiple of the "
                 "internal step h = %.17g s; received %.17g (ratio %.9g; tolerance %g relative + %d ulp of t + dt)",
                 t, IB_H, dt, dt / IB_H, IB_STEP_RTOL, IB_STEP_ULPS);
        break;
    case IB_STEP_NOT_ONE:
        snprintf(buf, n, "doStep(t = %.17g s): communication step size dt [s] must equal the internal step h = %.17g s "
                 "(the coupling exchanges once per step; canHandleVariableCommunicationStepSize = false); received "
                 "%.17g (ratio %.9g)", t, IB_H, dt, dt / IB_H);
        break;
    case IB_STEP_WRONG_TIME:
        snprintf(buf, n, "doStep: current communication point [s] must continue from %.17g; received %.17g",
                 ib_port_time(st), t);
        break;
    default:
        snprintf(buf, n, "doStep(t = %.17g s) rejected: input %s [%s] must be finite; received %g (the state is "
                 "unchanged)", t, ib_in_names[bad], ib_in_units[bad], st->in[bad]);
    }
}

/* the message of a parameter set to another value than the one baked in at build */
static void ib_fixed_message(const ib_param *p, double v, const char *how, char *buf, size_t n) {
    snprintf(buf, n, "parameter %s (%s) [%s] is fixed at %.17g in this native FMU; received %.17g: build another "
             "FMU with infinite-beam build-fmu --native%s and the wanted value", p->name, p->description, p->unit,
             p->value, v, how);
}

static void ib_serialize(const ib_state *st, unsigned char *data) {
    ib_header hd;
    memset(&hd, 0, sizeof hd);
    memcpy(hd.magic, "IBSTATE", 8);
    hd.version = IB_STATE_VERSION;
    hd.size = (uint32_t)sizeof(ib_state);
    hd.model_hash = IB_MODEL_HASH;
    memcpy(data, &hd, sizeof hd);
    memcpy(data + sizeof hd, st, sizeof(ib_state));
}

/* NULL and the state in *out, or the reason a blob is refused (out: heap memory, as a state may be large) */
static const char *ib_deserialize(const unsigned char *data, size_t size, ib_state *out) {
    ib_header hd;
    if (!data || size != IB_SERIALIZED_SIZE) return "the size is not that of a state of this FMU";
    memcpy(&hd, data, sizeof hd);
    if (memcmp(hd.magic, "IBSTATE", 8) != 0 || hd.version != IB_STATE_VERSION || hd.size != sizeof(ib_state))
        return "not an infinite-beam state of this format version";
    if (hd.model_hash != IB_MODEL_HASH) return "the state belongs to an FMU with other parameters";
    memcpy(out, data + sizeof hd, sizeof *out);
    if (!ib_state_valid(out) || !ib_steps_finitely(out))
        return "corrupt state (non-finite, out-of-range or too large values)";
    return NULL;
}

/* d(outputs after a step of n_sub internal steps)/d(inputs set before it): the step's stiffness
 * (impedance) or compliance (admittance). The outputs are affine in the inputs over a step and the
 * energy quadratic, so central differences of two trial steps on copies of the state are exact up to
 * rounding (unit perturbations). */
static void ib_jacobian(const ib_state *st, int64_t n_sub, double J[IB_N_OUT][IB_N_IN]) {
    for (int k = 0; k < IB_N_IN; ++k) {
        ib_state plus = *st, minus = *st;
        const double d = fmax(1.0, fabs(st->in[k]));
        plus.in[k] += d;
        minus.in[k] -= d;
        ib_port_step(&plus, n_sub, NULL, 0);
        ib_port_step(&minus, n_sub, NULL, 0);
        for (int o = 0; o < IB_N_OUT; ++o) J[o][k] = (plus.out[o] - minus.out[o]) / (2.0 * d);
    }
}

#endif
