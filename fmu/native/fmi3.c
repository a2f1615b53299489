/* infinite-beam native FMU: the FMI 3.0 co-simulation shell around the model of model.h (the same
 * models, numbers and semantics as the FMI 2.0 shell fmi2.c; shell.h holds what both share).
 *
 * Co-simulation only, no event mode, no clocks: every step is one or more internal steps of
 * IB_H (declared as fixedInternalStepSize); communication steps any positive multiple of it. A
 * non-finite input or a bad step gives fmi3Discard with the state unchanged (lastSuccessfulTime is the
 * current point); illegal calls and functions of other interface types give fmi3Error with a message;
 * parameters are fixed at build (setting another value is fmi3Error). Float64 variables: time (the
 * independent variable, get only), parameters, inputs, outputs; Int32: the integer parameters. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi3Functions.h"
#include "shell.h"

enum { MODE_INSTANTIATED, MODE_INIT, MODE_STEP, MODE_TERMINATED, MODE_ERROR };

typedef struct {
    ib_state st;
    int64_t last_n_sub; /* internal steps of the last communication step (1 before the first) */
    int mode, mode_before_error, logging_on;
    double start_time;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    char name[200];
} ib_instance;

static const char *mode_names[] = {"instantiated", "initialization mode", "step mode", "terminated", "error"};

static void logmsg(ib_instance *c, fmi3Status status, const char *fmt, ...) {
    static const char *cats[] = {"logAll", "logStatusWarning", "logStatusDiscard", "logStatusError",
                                 "logStatusFatal"};
    char buf[1024];
    va_list ap;
    if (!c || !c->log || (status == fmi3OK && !c->logging_on)) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->log(c->env, status, cats[status], buf);
}

static int allowed(ib_instance *c, const char *fn, unsigned modes) {
    if (!c) return 0;
    if (modes & (1u << c->mode)) return 1;
    logmsg(c, fmi3Error, "%s is not allowed in %s", fn, mode_names[c->mode]);
    return 0;
}
#define M_ANY 0x1Fu
#define M_(x) (1u << (x))
#define M_SETTABLE (M_(MODE_INSTANTIATED) | M_(MODE_INIT) | M_(MODE_STEP))

/* a function this FMU does not provide (another interface type, clocks, event mode, other types) */
static fmi3Status unsupported(fmi3Instance inst, const char *fn) {
    logmsg((ib_instance *)inst, fmi3Error, "%s: not supported by this FMU (co-simulation, Float64 and Int32 "
           "variables, no event mode, no clocks)", fn);
    return fmi3Error;
}

/* ------------------------------------------------------------ inquiry, logging, instances */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance inst, fmi3Boolean on, size_t n, const fmi3String cats[]) {
    ib_instance *c = (ib_instance *)inst;
    (void)n; (void)cats;
    if (!c) return fmi3Error;
    c->logging_on = on ? 1 : 0;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                          fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                          fmi3LogMessageCallback log) {
    (void)name; (void)token; (void)resources; (void)visible; (void)loggingOn;
    if (log) log(env, fmi3Error, "logStatusError", "fmi3InstantiateModelExchange: this FMU supports co-simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference required[],
                                         size_t nRequired, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update) {
    ib_instance tmp, *c;
    (void)resources; (void)visible; (void)earlyReturnAllowed; (void)required; (void)update;
    memset(&tmp, 0, sizeof tmp);
    tmp.env = env;
    tmp.log = log;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "?");
    tmp.logging_on = loggingOn ? 1 : 0;
    if (!token || strcmp(token, IB_GUID) != 0) {
        logmsg(&tmp, fmi3Error, "fmi3InstantiateCoSimulation: instantiation token %s does not match this FMU (%s)",
               token ? token : "(null)", IB_GUID);
        return NULL;
    }
    if (eventModeUsed || nRequired) {
        logmsg(&tmp, fmi3Error, "fmi3InstantiateCoSimulation: this FMU has no event mode and no intermediate "
               "variables (hasEventMode = false)");
        return NULL;
    }
    c = (ib_instance *)calloc(1, sizeof *c);
    if (!c) {
        logmsg(&tmp, fmi3Error, "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    memcpy(c, &tmp, sizeof tmp);
    ib_reset_state(&c->st, 0.0);
    c->last_n_sub = 1;
    c->mode = MODE_INSTANTIATED;
    return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String name, fmi3String token, fmi3String resources,
                                               fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lock, fmi3UnlockPreemptionCallback unlock) {
    (void)name; (void)token; (void)resources; (void)visible; (void)loggingOn; (void)clockUpdate; (void)lock;
    (void)unlock;
    if (log) log(env, fmi3Error, "logStatusError", "fmi3InstantiateScheduledExecution: this FMU supports co-simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance inst) { free(inst); }

/* ------------------------------------------------------------ modes */
fmi3Status fmi3EnterInitializationMode(fmi3Instance inst, fmi3Boolean tolDefined, fmi3Float64 tol,
                                       fmi3Float64 start, fmi3Boolean stopDefined, fmi3Float64 stop) {
    ib_instance *c = (ib_instance *)inst;
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    if (!allowed(c, "fmi3EnterInitializationMode", M_(MODE_INSTANTIATED))) return fmi3Error;
    if (!isfinite(start)) {
        logmsg(c, fmi3Error, "start time [s] must be finite; received %g", start);
        return fmi3Error;
    }
    c->start_time = start;
    c->st.t0 = start;
    c->mode = MODE_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance inst) {
    ib_instance *c = (ib_instance *)inst;
    double in[IB_N_IN];
    if (!allowed(c, "fmi3ExitInitializationMode", M_(MODE_INIT))) return fmi3Error;
    memcpy(in, c->st.in, sizeof in);
    ib_reset_state(&c->st, c->start_time);
    memcpy(c->st.in, in, sizeof in);
    c->mode = MODE_STEP;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance inst) { return unsupported(inst, "fmi3EnterEventMode"); }

fmi3Status fmi3Terminate(fmi3Instance inst) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3Terminate", M_(MODE_STEP) | M_(MODE_ERROR))) return fmi3Error;
    c->mode = MODE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance inst) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3Reset", M_ANY)) return fmi3Error;
    ib_reset_state(&c->st, 0.0);
    c->start_time = 0.0;
    c->last_n_sub = 1;
    c->mode = MODE_INSTANTIATED;
    return fmi3OK;
}

/* ------------------------------------------------------------ variables */
static const ib_param *param_of(fmi3ValueReference vr) { return vr < IB_N_PARAMS ? &ib_params[vr] : NULL; }

static fmi3Status scalar_count(ib_instance *c, const char *fn, size_t nvr, size_t nv) {
    if (nvr == nv) return fmi3OK;
    logmsg(c, fmi3Error, "%s: %lu values for %lu value references (every Int32 variable is a scalar)", fn,
           (unsigned long)nv, (unsigned long)nvr);
    return fmi3Error;
}

/* the array variable of a value reference, or NULL */
static const ib_array *array_of(fmi3ValueReference vr) {
    return vr >= IB_VR_ARR && vr < IB_VR_ARR + IB_N_ARRAYS ? &ib_arrays[vr - IB_VR_ARR] : NULL;
}

/* the values a list of Float64 value references holds (an array its elements, a scalar one) must be nv */
static fmi3Status float64_count(ib_instance *c, const char *fn, const fmi3ValueReference vr[], size_t nvr, size_t nv) {
    size_t total = 0;
    for (size_t k = 0; k < nvr; ++k) total += array_of(vr[k]) ? (size_t)array_of(vr[k])->n : 1;
    if (total == nv) return fmi3OK;
    logmsg(c, fmi3Error, "%s: %lu values for value references that hold %lu", fn, (unsigned long)nv,
           (unsigned long)total);
    return fmi3Error;
}

fmi3Status fmi3GetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[], size_t nv) {
    ib_instance *c = (ib_instance *)inst;
    size_t m = 0;
    if (!allowed(c, "fmi3GetFloat64", M_ANY) || float64_count(c, "fmi3GetFloat64", vr, nvr, nv) != fmi3OK)
        return fmi3Error;
    for (size_t k = 0; k < nvr; ++k) {
        const ib_param *p = param_of(vr[k]);
        const ib_array *a = array_of(vr[k]);
        if (p && !p->is_integer) v[m++] = p->value;
        else if (vr[k] == IB_VR_TIME) v[m++] = ib_port_time(&c->st);
        else if (vr[k] >= IB_VR_IN && vr[k] < IB_VR_IN + IB_N_IN) v[m++] = c->st.in[vr[k] - IB_VR_IN];
        else if (vr[k] >= IB_VR_OUT && vr[k] < IB_VR_OUT + IB_N_OUT) v[m++] = c->st.out[vr[k] - IB_VR_OUT];
        else if (a)
            for (int e = 0; e < a->n; ++e) v[m++] = a->is_output ? c->st.out[a->index[e]] : c->st.in[a->index[e]];
        else {
            logmsg(c, fmi3Error, "fmi3GetFloat64: no Float64 variable with value reference %u", (unsigned)vr[k]);
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 v[], size_t nv) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3GetInt32", M_ANY) || scalar_count(c, "fmi3GetInt32", nvr, nv) != fmi3OK) return fmi3Error;
    for (size_t k = 0; k < nvr; ++k) {
        const ib_param *p = param_of(vr[k]);
        if (!p || !p->is_integer) {
            logmsg(c, fmi3Error, "fmi3GetInt32: no Int32 variable with value reference %u", (unsigned)vr[k]);
            return fmi3Error;
        }
        v[k] = (fmi3Int32)p->value;
    }
    return fmi3OK;
}

/* parameters are fixed at build: the same value is accepted, another is an error */
static fmi3Status set_param(ib_instance *c, const ib_param *p, double v) {
    char msg[512];
    if (v == p->value) return fmi3OK;
    ib_fixed_message(p, v, " --fmi 3", msg, sizeof msg);
    logmsg(c, fmi3Error, "%s", msg);
    return fmi3Error;
}

fmi3Status fmi3SetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 v[],
                          size_t nv) {
    ib_instance *c = (ib_instance *)inst;
    size_t m = 0;
    if (!allowed(c, "fmi3SetFloat64", M_SETTABLE) || float64_count(c, "fmi3SetFloat64", vr, nvr, nv) != fmi3OK)
        return fmi3Error;
    for (size_t k = 0; k < nvr; ++k) {
        const ib_param *p = param_of(vr[k]);
        const ib_array *a = array_of(vr[k]);
        if (p && !p->is_integer) {
            if (set_param(c, p, v[m++]) != fmi3OK) return fmi3Error;
        } else if (vr[k] >= IB_VR_IN && vr[k] < IB_VR_IN + IB_N_IN) {
            c->st.in[vr[k] - IB_VR_IN] = v[m++]; /* checked at doStep: non-finite -> fmi3Discard */
        } else if (a && !a->is_output) {
            for (int e = 0; e < a->n; ++e) c->st.in[a->index[e]] = v[m++]; /* (a view of the scalar inputs) */
        } else {
            logmsg(c, fmi3Error, "fmi3SetFloat64: no settable Float64 variable with value reference %u",
                   (unsigned)vr[k]);
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 v[], size_t nv) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3SetInt32", M_SETTABLE) || scalar_count(c, "fmi3SetInt32", nvr, nv) != fmi3OK) return fmi3Error;
    for (size_t k = 0; k < nvr; ++k) {
        const ib_param *p = param_of(vr[k]);
        if (!p || !p->is_integer) {
            logmsg(c, fmi3Error, "fmi3SetInt32: no Int32 variable with value reference %u", (unsigned)vr[k]);
            return fmi3Error;
        }
        if (set_param(c, p, (double)v[k]) != fmi3OK) return fmi3Error;
    }
    return fmi3OK;
}

/* the variable types this FMU has none of: a call with values is an error */
#define IB_NO_TYPE(fn, T, CONST)                                                                           \
    fmi3Status fn(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, CONST T v[], size_t nv) {  \
        (void)vr; (void)v; (void)nv;                                                                       \
        return nvr ? unsupported(inst, #fn) : fmi3OK;                                                      \
    }
IB_NO_TYPE(fmi3GetFloat32, fmi3Float32, )
IB_NO_TYPE(fmi3GetInt8, fmi3Int8, )
IB_NO_TYPE(fmi3GetUInt8, fmi3UInt8, )
IB_NO_TYPE(fmi3GetInt16, fmi3Int16, )
IB_NO_TYPE(fmi3GetUInt16, fmi3UInt16, )
IB_NO_TYPE(fmi3GetUInt32, fmi3UInt32, )
IB_NO_TYPE(fmi3GetInt64, fmi3Int64, )
IB_NO_TYPE(fmi3GetUInt64, fmi3UInt64, )
IB_NO_TYPE(fmi3GetBoolean, fmi3Boolean, )
IB_NO_TYPE(fmi3GetString, fmi3String, )
IB_NO_TYPE(fmi3SetFloat32, fmi3Float32, const)
IB_NO_TYPE(fmi3SetInt8, fmi3Int8, const)
IB_NO_TYPE(fmi3SetUInt8, fmi3UInt8, const)
IB_NO_TYPE(fmi3SetInt16, fmi3Int16, const)
IB_NO_TYPE(fmi3SetUInt16, fmi3UInt16, const)
IB_NO_TYPE(fmi3SetUInt32, fmi3UInt32, const)
IB_NO_TYPE(fmi3SetInt64, fmi3Int64, const)
IB_NO_TYPE(fmi3SetUInt64, fmi3UInt64, const)
IB_NO_TYPE(fmi3SetBoolean, fmi3Boolean, const)
IB_NO_TYPE(fmi3SetString, fmi3String, const)

fmi3Status fmi3GetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
                         fmi3Binary v[], size_t nv) {
    (void)vr; (void)sizes; (void)v; (void)nv;
    return nvr ? unsupported(inst, "fmi3GetBinary") : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[],
                         const fmi3Binary v[], size_t nv) {
    (void)vr; (void)sizes; (void)v; (void)nv;
    return nvr ? unsupported(inst, "fmi3SetBinary") : fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Clock v[]) {
    (void)vr; (void)v;
    return nvr ? unsupported(inst, "fmi3GetClock") : fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock v[]) {
    (void)vr; (void)v;
    return nvr ? unsupported(inst, "fmi3SetClock") : fmi3OK;
}

/* no output depends on an input at the same communication point (as the model description declares) */
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance inst, fmi3ValueReference vr, size_t *n) {
    ib_instance *c = (ib_instance *)inst;
    if (!c || !n) return fmi3Error;
    if (vr < IB_VR_OUT || vr >= IB_VR_OUT + IB_N_OUT) {
        logmsg(c, fmi3Error, "fmi3GetNumberOfVariableDependencies: %u is not an output", (unsigned)vr);
        return fmi3Error;
    }
    *n = 0;
    return fmi3OK;
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance inst, fmi3ValueReference dependent, size_t elementsOfDependent[],
                                       fmi3ValueReference independents[], size_t elementsOfIndependents[],
                                       fmi3DependencyKind kinds[], size_t n) {
    size_t count = 0;
    (void)elementsOfDependent; (void)independents; (void)elementsOfIndependents; (void)kinds;
    if (fmi3GetNumberOfVariableDependencies(inst, dependent, &count) != fmi3OK) return fmi3Error;
    return n == count ? fmi3OK : fmi3Error;
}

/* ------------------------------------------------------------ state */
fmi3Status fmi3GetFMUState(fmi3Instance inst, fmi3FMUState *state) {
    ib_instance *c = (ib_instance *)inst;
    ib_state *s;
    if (!allowed(c, "fmi3GetFMUState", M_ANY) || !state) return fmi3Error;
    s = (ib_state *)*state;
    if (!s && !(s = (ib_state *)calloc(1, sizeof *s))) {
        logmsg(c, fmi3Error, "fmi3GetFMUState: out of memory");
        return fmi3Error;
    }
    *s = c->st;
    *state = s;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance inst, fmi3FMUState state) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3SetFMUState", M_ANY)) return fmi3Error;
    if (!state) {
        logmsg(c, fmi3Error, "fmi3SetFMUState: no state given");
        return fmi3Error;
    }
    if (!ib_steps_finitely((const ib_state *)state)) {
        logmsg(c, fmi3Error, "fmi3SetFMUState: the state does not step to finite outputs (values too large); "
               "the state is unchanged");
        return fmi3Error;
    }
    c->st = *(const ib_state *)state;
    if (c->mode == MODE_ERROR) c->mode = c->mode_before_error; /* a restored state ends the error */
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance inst, fmi3FMUState *state) {
    if (!inst || !state) return fmi3Error;
    free(*state);
    *state = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance inst, fmi3FMUState state, size_t *size) {
    (void)state;
    if (!inst || !size) return fmi3Error;
    *size = IB_SERIALIZED_SIZE;
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance inst, fmi3FMUState state, fmi3Byte data[], size_t size) {
    ib_instance *c = (ib_instance *)inst;
    if (!allowed(c, "fmi3SerializeFMUState", M_ANY)) return fmi3Error;
    if (!state || !data || size < IB_SERIALIZED_SIZE) {
        logmsg(c, fmi3Error, "fmi3SerializeFMUState: no state or a buffer of %lu bytes (need %lu)",
               (unsigned long)size, (unsigned long)IB_SERIALIZED_SIZE);
        return fmi3Error;
    }
    ib_serialize((const ib_state *)state, (unsigned char *)data);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance inst, const fmi3Byte data[], size_t size, fmi3FMUState *state) {
    ib_instance *c = (ib_instance *)inst;
    ib_state *tmp;
    const char *why;
    fmi3Status status;
    if (!allowed(c, "fmi3DeserializeFMUState", M_ANY) || !state) return fmi3Error;
    if (!(tmp = (ib_state *)calloc(1, sizeof *tmp))) { /* (on the heap: a component's state may be large) */
        logmsg(c, fmi3Error, "fmi3DeserializeFMUState: out of memory");
        return fmi3Error;
    }
    why = ib_deserialize((const unsigned char *)data, size, tmp);
    if (why) {
        logmsg(c, fmi3Error, "fmi3DeserializeFMUState: %lu bytes refused: %s", (unsigned long)size, why);
        free(tmp);
        return fmi3Error;
    }
    status = fmi3GetFMUState(c, state);
    if (status == fmi3OK) *(ib_state *)*state = *tmp;
    free(tmp);
    return status;
}

/* ------------------------------------------------------------ derivatives */
/* the scalar slots of value references of one role (outputs, or inputs), arrays expanded: their count, or
   -1 (logged) when one is not of that role or there are more than IB_N_OUT + IB_N_IN */
static long expand(ib_instance *c, const char *fn, const fmi3ValueReference vr[], size_t n, int outputs,
                   int slot[IB_N_OUT + IB_N_IN]) {
    const fmi3ValueReference lo = outputs ? IB_VR_OUT : IB_VR_IN;
    const int count = outputs ? IB_N_OUT : IB_N_IN;
    long m = 0;
    for (size_t k = 0; k < n; ++k) {
        const ib_array *a = array_of(vr[k]);
        const int size = a ? a->n : 1;
        if (!((vr[k] >= lo && vr[k] < lo + (fmi3ValueReference)count) || (a && a->is_output == outputs)) ||
            m + size > IB_N_OUT + IB_N_IN) {
            logmsg(c, fmi3Error, "%s: %u is not an %s", fn, (unsigned)vr[k], outputs ? "output" : "input");
            return -1;
        }
        for (int e = 0; e < size; ++e) slot[m++] = a ? a->index[e] : (int)(vr[k] - lo);
    }
    return m;
}

static fmi3Status step_jacobian(ib_instance *c, const char *fn, double J[IB_N_OUT][IB_N_IN]) {
    if (!allowed(c, fn, M_(MODE_INIT) | M_(MODE_STEP))) return fmi3Error;
    if (!IB_HAS_JACOBIAN) { /* a co-simulation component: its step is not affine in its inputs */
        logmsg(c, fmi3Error, "%s: this FMU provides no directional derivatives (providesDirectionalDerivatives = "
               "false)", fn);
        return fmi3Error;
    }
    ib_jacobian(&c->st, c->last_n_sub, J); /* of a step as long as the last one (h before the first) */
    return fmi3OK;
}

/* sensitivity = J seed (directional) or J^T seed (adjoint) over the expanded unknowns and knowns */
static fmi3Status derivative(ib_instance *c, const char *fn, int adjoint, const fmi3ValueReference unknowns[],
                             size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns,
                             const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    double J[IB_N_OUT][IB_N_IN];
    int out[IB_N_OUT + IB_N_IN], in[IB_N_OUT + IB_N_IN];
    long nu, nk;
    if (!c) return fmi3Error;
    nu = expand(c, fn, unknowns, nUnknowns, 1, out);
    nk = expand(c, fn, knowns, nKnowns, 0, in);
    if (nu < 0 || nk < 0) return fmi3Error;
    if ((size_t)(adjoint ? nu : nk) != nSeed || (size_t)(adjoint ? nk : nu) != nSensitivity) {
        logmsg(c, fmi3Error, "%s: %lu seed and %lu sensitivity values for %ld unknown and %ld known values", fn,
               (unsigned long)nSeed, (unsigned long)nSensitivity, nu, nk);
        return fmi3Error;
    }
    if (step_jacobian(c, fn, J) != fmi3OK) return fmi3Error;
    if (!adjoint)
        for (long i = 0; i < nu; ++i) {
            sensitivity[i] = 0.0;
            for (long j = 0; j < nk; ++j) sensitivity[i] += J[out[i]][in[j]] * seed[j];
        }
    else
        for (long j = 0; j < nk; ++j) {
            sensitivity[j] = 0.0;
            for (long i = 0; i < nu; ++i) sensitivity[j] += J[out[i]][in[j]] * seed[i];
        }
    return fmi3OK;
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance inst, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    return derivative((ib_instance *)inst, "fmi3GetDirectionalDerivative", 0, unknowns, nUnknowns, knowns, nKnowns,
                      seed, nSeed, sensitivity, nSensitivity);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance inst, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    return derivative((ib_instance *)inst, "fmi3GetAdjointDerivative", 1, unknowns, nUnknowns, knowns, nKnowns,
                      seed, nSeed, sensitivity, nSensitivity);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues;
    return unsupported(inst, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder = 0)");
}

/* ------------------------------------------------------------ co-simulation */
fmi3Status fmi3EnterStepMode(fmi3Instance inst) { return unsupported(inst, "fmi3EnterStepMode"); }

fmi3Status fmi3DoStep(fmi3Instance inst, fmi3Float64 t, fmi3Float64 dt, fmi3Boolean noSetPrior,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    ib_instance *c = (ib_instance *)inst;
    int64_t n_sub = 0;
    int bad = 0, why;
    (void)noSetPrior;
    if (!allowed(c, "fmi3DoStep", M_(MODE_STEP))) return fmi3Error;
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = ib_port_time(&c->st);
    why = ib_check_step(&c->st, t, dt, &n_sub, &bad);
    if (why != IB_STEP_OK) {
        char msg[512];
        ib_step_message(why, &c->st, t, dt, bad, msg, sizeof msg);
        logmsg(c, fmi3Discard, "%s", msg);
        return fmi3Discard;
    }
    {
        char msg[512];
        if (ib_port_step(&c->st, n_sub, msg, sizeof msg) != 0) { /* a component's step refused, nothing changed */
            logmsg(c, fmi3Discard, "doStep(t = %.17g s) rejected: %s (the state is unchanged)", t, msg);
            return fmi3Discard;
        }
    }
    c->last_n_sub = n_sub;
    if (!ib_outputs_finite(&c->st)) { /* finite inputs so large that the step overflowed */
        logmsg(c, fmi3Error, "doStep(t = %.17g s): the outputs are no longer finite (an input too large); "
               "restore a state (fmi3SetFMUState) or reset", t);
        c->mode_before_error = c->mode;
        c->mode = MODE_ERROR;
        return fmi3Error;
    }
    if (lastSuccessfulTime) *lastSuccessfulTime = ib_port_time(&c->st);
    return fmi3OK;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance inst, fmi3ValueReference clock, fmi3Float64 t) {
    (void)clock; (void)t;
    return unsupported(inst, "fmi3ActivateModelPartition");
}

/* ------------------------------------------------------------ what other interface types need */
fmi3Status fmi3EnterConfigurationMode(fmi3Instance i) { return unsupported(i, "fmi3EnterConfigurationMode"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance i) { return unsupported(i, "fmi3ExitConfigurationMode"); }

fmi3Status fmi3GetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[],
                                  fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)v; (void)q;
    return unsupported(i, "fmi3GetIntervalDecimal");
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[],
                                   fmi3UInt64 r[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)n; (void)c; (void)r; (void)q;
    return unsupported(i, "fmi3GetIntervalFraction");
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[]) {
    (void)vr; (void)n; (void)v;
    return unsupported(i, "fmi3GetShiftDecimal");
}
fmi3Status fmi3GetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, fmi3UInt64 c[],
                                fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(i, "fmi3GetShiftFraction");
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[]) {
    (void)vr; (void)n; (void)v;
    return unsupported(i, "fmi3SetIntervalDecimal");
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[],
                                   const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(i, "fmi3SetIntervalFraction");
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[]) {
    (void)vr; (void)n; (void)v;
    return unsupported(i, "fmi3SetShiftDecimal");
}
fmi3Status fmi3SetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[], size_t n, const fmi3UInt64 c[],
                                const fmi3UInt64 r[]) {
    (void)vr; (void)n; (void)c; (void)r;
    return unsupported(i, "fmi3SetShiftFraction");
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance i) { return unsupported(i, "fmi3EvaluateDiscreteStates"); }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance i, fmi3Boolean *a, fmi3Boolean *b, fmi3Boolean *c, fmi3Boolean *d,
                                    fmi3Boolean *e, fmi3Float64 *f) {
    (void)a; (void)b; (void)c; (void)d; (void)e; (void)f;
    return unsupported(i, "fmi3UpdateDiscreteStates");
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance i) { return unsupported(i, "fmi3EnterContinuousTimeMode"); }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance i, fmi3Boolean a, fmi3Boolean *b, fmi3Boolean *c) {
    (void)a; (void)b; (void)c;
    return unsupported(i, "fmi3CompletedIntegratorStep");
}
fmi3Status fmi3SetTime(fmi3Instance i, fmi3Float64 t) {
    (void)t;
    return unsupported(i, "fmi3SetTime");
}
fmi3Status fmi3SetContinuousStates(fmi3Instance i, const fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(i, "fmi3SetContinuousStates");
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance i, fmi3Float64 d[], size_t n) {
    (void)d; (void)n;
    return unsupported(i, "fmi3GetContinuousStateDerivatives");
}
fmi3Status fmi3GetEventIndicators(fmi3Instance i, fmi3Float64 e[], size_t n) {
    (void)e; (void)n;
    return unsupported(i, "fmi3GetEventIndicators");
}
fmi3Status fmi3GetContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(i, "fmi3GetContinuousStates");
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return unsupported(i, "fmi3GetNominalsOfContinuousStates");
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance i, size_t *n) {
    (void)n;
    return unsupported(i, "fmi3GetNumberOfEventIndicators");
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance i, size_t *n) {
    (void)n;
    return unsupported(i, "fmi3GetNumberOfContinuousStates");
}
