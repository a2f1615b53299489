/* infinite-beam native FMU: the model's interface (the FMI shell, fmi2.c, calls only this).
 *
 * A model is the discretised boundary of one FMU kind (docs/native-fmu.md): the point port (port.c,
 * port_types.h), the semi-infinite end (end.c, end_types.h), or a co-simulation component: the track
 * section (track.c, track_types.h) or the vehicle (vehicle.c, vehicle_types.h); config.h names its
 * types header.
 * Every model's ib_state has in[IB_N_IN], out[IB_N_OUT] and t0, which the shell reads. The numbers
 * are generated at build time by `infinite-beam build-fmu --native` (config.h: sizes and constants;
 * model_data.c: the arrays), from the boundaries' public export(). Nothing here is mutable: every
 * instance owns its state (ib_state), so any number of instances can run in one process, one per
 * thread. */
#ifndef IB_MODEL_H
#define IB_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "config.h"

typedef struct {
    const char *name, *unit, *description;
    int is_integer;
    double value;        /* the value baked in at build time */
} ib_param;

#include IB_MODEL_TYPES  /* config.h: port_types.h, end_types.h, track_types.h or vehicle_types.h */

/* an FMI 3.0 array variable (value reference IB_VR_ARR + its index): a view of n scalar inputs or outputs,
   their slots in in[] or out[] (row-major); the FMI 2.0 shell has none */
typedef struct {
    int n, is_output;
    int index[4];
} ib_array;

/* the generated data (model_data.c) */
extern const ib_param ib_params[IB_N_PARAMS];
extern const ib_array ib_arrays[IB_N_ARRAYS > 0 ? IB_N_ARRAYS : 1];
extern const char *const ib_in_names[IB_N_IN];
extern const char *const ib_in_units[IB_N_IN];

/* the model (port.c, end.c, track.c or vehicle.c) */
void ib_reset_state(ib_state *st, double t0);          /* rest at time t0 */
/* n_sub internal steps with the held inputs: 0, or -1 when the step cannot be taken (a co-simulation
   component: a wheel leaves the section, the contact does not converge), with the reason in why[n_why]
   (why may be NULL) and st unchanged */
int ib_port_step(ib_state *st, int64_t n_sub, char *why, size_t n_why);
double ib_port_time(const ib_state *st);               /* t0 + n_internal h */
int ib_state_valid(const ib_state *st);                /* finite, in range (a deserialised state) */
int ib_outputs_finite(const ib_state *st);
int ib_steps_finitely(const ib_state *st);             /* one step from st stays finite */

#ifdef IB_PULSE_DURATION  /* (the ports; the co-simulation components have no built-in pulse) */
/* the built-in pulse's mean load over internal step j (``impulse`` [N s] or [N m s] over
   IB_PULSE_DURATION): its exact integral over the step divided by h, as fmu.port.PortModel.pulse_force */
static inline double ib_pulse_force(int64_t j, double impulse) {
    const double T = IB_PULSE_DURATION, F0 = impulse / IB_PULSE_DURATION;
    const double a = (double)j * IB_H;
    if (a >= T * (1.0 - 1e-9)) return 0.0;
    if (a + IB_H <= T * (1.0 + 1e-9)) return F0;
    return F0 * (T - a) / IB_H;
}
#endif

#endif
