/* infinite-beam native FMU: FMI 2.0 co-simulation of the infinite beam at a port.
 *
 * C99, no dependency but libm. The boundary data (ib_model.h) are generated
 * by `infinite-beam build-fmu --native`; this file is the same for every
 * build. The stepping mirrors the library's PortModel operation by operation
 * (docs/native-fmu.md), so the FMU and the library agree to rounding.
 *
 * Semantics: any start time; communication steps any positive multiple of
 * the internal step IB_H (relative tolerance IB_STEP_RTOL); a non-finite input
 * or a bad step gives fmi2Discard with the state unchanged and the instance
 * usable; illegal calls give fmi2Error; parameters are fixed at build (setting
 * another value is fmi2Error); the state serialises to a versioned,
 * parameter-hashed binary record of numbers only. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "ib_model.h"

#define IB_STEP_RTOL 1e-6   /* dt = n h within this relative tolerance ... */
#define IB_STEP_ULPS 8      /* ... plus this many ulp of |t| + dt (fmu.parameters.internal_steps) */
#define IB_TIME_TOL 0.25    /* the communication point may differ from the FMU's time by this * h */
#define IB_STATE_VERSION 1u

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

typedef struct {
    char magic[8];
    uint32_t version, size;
    uint64_t model_hash;
} ib_header;

enum { MODE_INSTANTIATED, MODE_INIT, MODE_STEP, MODE_TERMINATED, MODE_ERROR };

typedef struct {
    ib_state st;
    int64_t last_n_sub; /* internal steps of the last communication step (1 before the first) */
    int mode, mode_before_error, logging_on;
    double start_time;
    fmi2CallbackFunctions cb;
    char name[200];
} ib_instance;

static const char *mode_names[] = {"instantiated", "initialization mode", "step mode", "terminated", "error"};

static void logmsg(ib_instance *c, fmi2Status status, const char *fmt, ...) {
    static const char *cats[] = {"logAll", "logStatusWarning", "logStatusDiscard", "logStatusError",
                                 "logStatusFatal", "logAll"};
    char buf[1024];
    va_list ap;
    if (!c || !c->cb.logger || (status == fmi2OK && !c->logging_on)) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cb.logger(c->cb.componentEnvironment, c->name, status, cats[status], "%s", buf);
}

/* -------------------------------------------------------- fractional part */
static double frac_hist(const ib_frac_data *fd, const ib_frac *f) {
    const int n = IB_W + fd->L;
    const double *row = fd->Cm + (size_t)f->delta * (size_t)n;
    double s = 0.0;
    for (int k = 0; k < n; ++k) s += row[k] * f->z[k];
    return s;
}

static void frac_push(const ib_frac_data *fd, ib_frac *f, double w) {
    f->z[IB_N_LOCAL + f->delta] = w;
    if (++f->delta == IB_N_BATCH) { /* fold the oldest batch into the exponentials */
        double *S = f->z + IB_W;
        for (int l = 0; l < fd->L; ++l) {
            const double *Er = fd->E + (size_t)l * IB_N_BATCH;
            double e = 0.0;
            for (int i = 0; i < IB_N_BATCH; ++i) e += Er[i] * f->z[i];
            S[l] = S[l] * fd->rB[l] + e;
        }
        memmove(f->z, f->z + IB_N_BATCH, IB_N_LOCAL * sizeof(double));
        memset(f->z + IB_N_LOCAL, 0, IB_N_BATCH * sizeof(double));
        f->delta = 0;
    }
}

/* the starting correction's coefficient c_n of w_1 */
static double corr_coef(const ib_dof_data *d, const ib_dof_state *s, int64_t n) {
    const double t_n = (double)n * d->h;
    const double exact = d->exact_coef * pow(t_n, d->gamma - d->nu);
    const double cq = d->S.scale * d->S.w0 * pow(t_n, d->gamma) + d->S.scale * frac_hist(&d->S, &s->S);
    return (exact - cq) / d->h_gamma * pow(d->rho, (double)(n - 1));
}

static double implicit_coefficient(const ib_dof_data *d, const ib_dof_state *s) {
    double a = d->D.scale * d->D.w0;
    if (d->has_corr && s->D.n == 0) a += corr_coef(d, s, 1);
    return a;
}

static double history_term(const ib_dof_data *d, const ib_dof_state *s) {
    const int64_t n = s->D.n + 1;
    double out = d->D.scale * frac_hist(&d->D, &s->D);
    if (d->has_corr && n >= 2) out += corr_coef(d, s, n) * s->D.w1;
    return out;
}

/* x_n = xp + G1 w_n with w linear over the step, xp = Phi x + (G0 - G1) w_{n-1}
   (the G0 slot of an Euler-Bernoulli DOF holds G0 - G1, as the library's kernel); returns C . xp */
static double rational_pred(const ib_dof_data *d, const ib_dof_state *s, double *xp) {
    const double w0 = s->wh1;
    double v = 0.0;
    for (int i = 0; i < d->n; ++i) {
        double a = 0.0;
        for (int j = 0; j < d->n; ++j) a += d->Phi[i * d->n + j] * s->z[j];
        xp[i] = a + d->G0[i] * w0;
    }
    for (int i = 0; i < d->n; ++i) v += d->C[i] * xp[i];
    return v;
}

static double eb_commit(const ib_dof_data *d, ib_dof_state *s, double w, const double *xp) {
    const int64_t n = s->D.n + 1;
    double v;
    frac_push(&d->D, &s->D, w);
    if (n == 1) s->D.w1 = w;
    s->D.n = n;
    if (d->has_corr) {
        frac_push(&d->S, &s->S, pow((double)n * d->h, d->gamma));
        s->S.n = n;
    }
    for (int i = 0; i < d->n; ++i) s->z[i] = xp[i] + d->G1[i] * w;
    if (d->bdf2 && s->n_steps >= 1) v = (3.0 * w - 4.0 * s->wh1 + s->wh0) / (2.0 * d->h);
    else v = (w - s->wh1) / d->h;
    s->wh0 = s->wh1;
    s->wh1 = w;
    s->n_steps++;
    return v;
}

/* ------------------------------------------------------ one internal step */
static void step_admittance(const ib_dof_data *d, ib_dof_state *s, double u, double *w, double *v) {
    if (d->kind == IB_TIM_ADM) {
        const int n = d->n;
        double out[IB_NZ_MAX + 2];
        s->z[n] = u;
        for (int i = 0; i < n + 2; ++i) {
            const double *row = d->Mzoh + (size_t)i * (size_t)(n + 1);
            double a = 0.0;
            if (i == n) { out[i] = 0.0; continue; }
            for (int j = 0; j < n + 1; ++j) a += row[j] * s->z[j];
            out[i] = a;
        }
        memcpy(s->z, out, (size_t)n * sizeof(double));
        *w = out[0];
        *v = (u - out[n + 1]) / d->d;
        s->n_steps++;
    } else {
        double xp[IB_NZ_MAX + 1];
        const double v1p = rational_pred(d, s, xp);
        const double a = d->spring + d->c * implicit_coefficient(d, s) + d->cg1;
        const double ww = (u - d->c * history_term(d, s) - v1p) / a;
        *v = eb_commit(d, s, ww, xp);
        *w = ww;
    }
}

static double step_impedance(const ib_dof_data *d, ib_dof_state *s, double w1, double v1) {
    if (d->kind == IB_TIM_IMP) {
        const int n = d->n;
        double x[IB_NZ_MAX + 1], cx = 0.0;
        for (int i = 0; i < n; ++i) {
            double a = 0.0;
            for (int j = 0; j < n; ++j) a += d->Phi[i * n + j] * s->z[j];
            x[i] = a + d->G0[i] * s->u_prev + d->G1[i] * (w1 - s->u_prev);
        }
        for (int i = 0; i < n; ++i) cx += d->C[i] * x[i];
        memcpy(s->z, x, (size_t)n * sizeof(double));
        s->u_prev = w1;
        s->n_steps++;
        return d->spring * w1 + d->d * v1 + cx;
    } else {
        double xp[IB_NZ_MAX + 1];
        const double v1p = rational_pred(d, s, xp);
        const double val = implicit_coefficient(d, s) * w1 + history_term(d, s);
        const double F = d->spring * w1 + d->c * val + v1p + d->cg1 * w1;
        eb_commit(d, s, w1, xp);
        return F;
    }
}

/* ------------------------------------------------------------ port level */
static double pulse_force(int64_t j) {
    const double T = IB_PULSE_DURATION, F0 = IB_PULSE_IMPULSE / IB_PULSE_DURATION;
    const double a = (double)j * IB_H;
    if (a >= T * (1.0 - 1e-9)) return 0.0;
    if (a + IB_H <= T * (1.0 + 1e-9)) return F0;
    return F0 * (T - a) / IB_H;
}

static void port_admittance(ib_state *st, int64_t n_sub) {
    const double F_in = st->in[0], M_in = st->in[1];
    const int rot = !(M_in == 0.0 && st->dof[1].n_steps == 0);
    double w = st->out[0], v = st->out[1], phi = st->out[2], phid = st->out[3], E = st->energy;
    for (int64_t j = 0; j < n_sub; ++j) {
        double F = F_in, w1, phi1;
        if (IB_PULSE_IMPULSE != 0.0) F += pulse_force(st->n_internal + j);
        step_admittance(&ib_dofs[0], &st->dof[0], F, &w1, &v);
        E += F * (w1 - w);
        w = w1;
        if (rot) {
            step_admittance(&ib_dofs[1], &st->dof[1], M_in, &phi1, &phid);
            E += M_in * (phi1 - phi);
            phi = phi1;
        }
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[0] = w; st->out[1] = v; st->out[2] = phi; st->out[3] = phid; st->out[4] = E;
}

static void port_impedance(ib_state *st, int64_t n_sub) {
    const double *i = st->in, *p = st->prev_in;
    double F = st->out[0], M = st->out[1], E = st->energy;
    for (int64_t j = 1; j <= n_sub; ++j) {
        const double a = (double)j / (double)n_sub, b = a - 1.0 / (double)n_sub;
        const double w0 = p[0] + b * (i[0] - p[0]), w1 = p[0] + a * (i[0] - p[0]);
        const double f0 = p[2] + b * (i[2] - p[2]), f1 = p[2] + a * (i[2] - p[2]);
        const double F1 = step_impedance(&ib_dofs[0], &st->dof[0], w1, p[1] + a * (i[1] - p[1]));
        double M1;
        E += 0.5 * (F + F1) * (w1 - w0);
        F = F1;
        M1 = step_impedance(&ib_dofs[1], &st->dof[1], f1, p[3] + a * (i[3] - p[3]));
        E += 0.5 * (M + M1) * (f1 - f0);
        M = M1;
    }
    st->n_internal += n_sub;
    st->energy = E;
    st->out[0] = F; st->out[1] = M; st->out[2] = E;
    memcpy(st->prev_in, st->in, sizeof st->prev_in);
}

static double port_time(const ib_state *st) { return st->t0 + (double)st->n_internal * IB_H; }

static void reset_state(ib_state *st, double t0) {
    memset(st, 0, sizeof *st);
    st->t0 = t0;
}

/* ---------------------------------------------------------------- checks */
static int finite_all(const double *x, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

static int state_valid(const ib_state *st) {
    if (!finite_all(st->in, 4) || !finite_all(st->out, 5) || !finite_all(st->prev_in, 4)) return 0;
    if (!isfinite(st->energy) || !isfinite(st->t0) || st->n_internal < 0) return 0;
    for (int k = 0; k < 2; ++k) {
        const ib_dof_state *s = &st->dof[k];
        const ib_frac *f[2] = {&s->D, &s->S};
        if (!finite_all(s->z, IB_NZ_MAX + 2) || !isfinite(s->u_prev) || !isfinite(s->wh0) || !isfinite(s->wh1))
            return 0;
        if (s->n_steps < 0) return 0;
        for (int m = 0; m < 2; ++m)
            if (!finite_all(f[m]->z, IB_FZ_MAX) || !isfinite(f[m]->w1) || f[m]->n < 0 || f[m]->delta < 0 ||
                f[m]->delta >= IB_N_BATCH)
                return 0;
    }
    return 1;
}

static int allowed(ib_instance *c, const char *fn, unsigned modes) {
    if (!c) return 0;
    if (modes & (1u << c->mode)) return 1;
    logmsg(c, fmi2Error, "%s is not allowed in %s", fn, mode_names[c->mode]);
    return 0;
}
#define M_ANY 0x1Fu
#define M_(x) (1u << (x))

/* ------------------------------------------------------------ FMI 2.0 API */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats;
    if (!c) return fmi2Error;
    ((ib_instance *)c)->logging_on = on ? 1 : 0;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    ib_instance tmp, *c;
    (void)resources; (void)visible; /* the native FMU needs no resources */
    memset(&tmp, 0, sizeof tmp);
    if (functions) tmp.cb = *functions;
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "?");
    tmp.logging_on = loggingOn ? 1 : 0;
    if (type != fmi2CoSimulation) {
        logmsg(&tmp, fmi2Error, "fmi2Instantiate: this FMU supports co-simulation only");
        return NULL;
    }
    if (!guid || strcmp(guid, IB_GUID) != 0) {
        logmsg(&tmp, fmi2Error, "fmi2Instantiate: GUID %s does not match this FMU (%s)", guid ? guid : "(null)",
               IB_GUID);
        return NULL;
    }
    c = tmp.cb.allocateMemory ? (ib_instance *)tmp.cb.allocateMemory(1, sizeof *c)
                              : (ib_instance *)calloc(1, sizeof *c);
    if (!c) {
        logmsg(&tmp, fmi2Error, "fmi2Instantiate: out of memory");
        return NULL;
    }
    memcpy(c, &tmp, sizeof tmp);
    reset_state(&c->st, 0.0);
    c->last_n_sub = 1;
    c->mode = MODE_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    ib_instance *c = (ib_instance *)comp;
    if (!c) return;
    if (c->cb.freeMemory) c->cb.freeMemory(c);
    else free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDefined, fmi2Real stop) {
    ib_instance *c = (ib_instance *)comp;
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    if (!allowed(c, "fmi2SetupExperiment", M_(MODE_INSTANTIATED))) return fmi2Error;
    if (!isfinite(start)) {
        logmsg(c, fmi2Error, "start time [s] must be finite; received %g", start);
        return fmi2Error;
    }
    c->start_time = start;
    c->st.t0 = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2EnterInitializationMode", M_(MODE_INSTANTIATED))) return fmi2Error;
    c->mode = MODE_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    ib_instance *c = (ib_instance *)comp;
    double in[4];
    if (!allowed(c, "fmi2ExitInitializationMode", M_(MODE_INIT))) return fmi2Error;
    memcpy(in, c->st.in, sizeof in);
    reset_state(&c->st, c->start_time);
    memcpy(c->st.in, in, sizeof in);
    c->mode = MODE_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2Terminate", M_(MODE_STEP) | M_(MODE_ERROR))) return fmi2Error;
    c->mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2Reset", M_ANY)) return fmi2Error;
    reset_state(&c->st, 0.0);
    c->start_time = 0.0;
    c->last_n_sub = 1;
    c->mode = MODE_INSTANTIATED;
    return fmi2OK;
}

static const ib_param *param_of(fmi2ValueReference vr) {
    return vr < IB_N_PARAMS ? &ib_params[vr] : NULL;
}

static fmi2Status get_values(ib_instance *c, const fmi2ValueReference vr[], size_t n, double *out,
                             int want_integer) {
    for (size_t k = 0; k < n; ++k) {
        const ib_param *p = param_of(vr[k]);
        if (p && p->is_integer == want_integer) out[k] = p->value;
        else if (!want_integer && vr[k] >= IB_VR_IN && vr[k] < IB_VR_IN + IB_N_IN) out[k] = c->st.in[vr[k] - IB_VR_IN];
        else if (!want_integer && vr[k] >= IB_VR_OUT && vr[k] < IB_VR_OUT + IB_N_OUT)
            out[k] = c->st.out[vr[k] - IB_VR_OUT];
        else {
            logmsg(c, fmi2Error, "no %s variable with value reference %u", want_integer ? "Integer" : "Real",
                   (unsigned)vr[k]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2GetReal", M_ANY)) return fmi2Error;
    if (n && (!vr || !value)) return fmi2Error;
    return get_values(c, vr, n, value, 0);
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2GetInteger", M_ANY)) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        double v;
        if (get_values(c, &vr[k], 1, &v, 1) != fmi2OK) return fmi2Error;
        value[k] = (fmi2Integer)v;
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v;
    if (n) logmsg((ib_instance *)c, fmi2Error, "this FMU has no Boolean variables");
    return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v;
    if (n) logmsg((ib_instance *)c, fmi2Error, "this FMU has no String variables");
    return n ? fmi2Error : fmi2OK;
}

/* parameters are fixed at build: the same value is accepted, another is an error */
static fmi2Status set_param(ib_instance *c, const ib_param *p, double v) {
    if (v == p->value) return fmi2OK;
    logmsg(c, fmi2Error,
           "parameter %s (%s) [%s] is fixed at %.17g in this native FMU; received %.17g: build another FMU "
           "with infinite-beam build-fmu --native and the wanted value",
           p->name, p->description, p->unit, p->value, v);
    return fmi2Error;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2SetReal", M_(MODE_INSTANTIATED) | M_(MODE_INIT) | M_(MODE_STEP))) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        const ib_param *p = param_of(vr[k]);
        if (p && !p->is_integer) {
            if (set_param(c, p, value[k]) != fmi2OK) return fmi2Error;
        } else if (vr[k] >= IB_VR_IN && vr[k] < IB_VR_IN + IB_N_IN) {
            c->st.in[vr[k] - IB_VR_IN] = value[k]; /* checked at doStep: non-finite -> fmi2Discard */
        } else {
            logmsg(c, fmi2Error, "no settable Real variable with value reference %u", (unsigned)vr[k]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer value[]) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2SetInteger", M_(MODE_INSTANTIATED) | M_(MODE_INIT) | M_(MODE_STEP))) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        const ib_param *p = param_of(vr[k]);
        if (!p || !p->is_integer) {
            logmsg(c, fmi2Error, "no Integer variable with value reference %u", (unsigned)vr[k]);
            return fmi2Error;
        }
        if (set_param(c, p, (double)value[k]) != fmi2OK) return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v;
    if (n) logmsg((ib_instance *)c, fmi2Error, "this FMU has no Boolean variables");
    return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v;
    if (n) logmsg((ib_instance *)c, fmi2Error, "this FMU has no String variables");
    return n ? fmi2Error : fmi2OK;
}

/* ----------------------------------------------------------------- state */
static void port_step(ib_state *st, int64_t n_sub);

static int outputs_finite(const ib_state *st) {
    for (int o = 0; o < IB_N_OUT; ++o)
        if (!isfinite(st->out[o])) return 0;
    return 1;
}

/* a state from which one internal step stays finite (a crafted state of huge finite numbers does not) */
static int steps_finitely(const ib_state *st) {
    ib_state trial = *st;
    port_step(&trial, 1);
    return outputs_finite(&trial);
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    ib_instance *c = (ib_instance *)comp;
    ib_state *s;
    if (!allowed(c, "fmi2GetFMUstate", M_ANY) || !state) return fmi2Error;
    s = (ib_state *)*state;
    if (!s) {
        s = c->cb.allocateMemory ? (ib_state *)c->cb.allocateMemory(1, sizeof *s) : (ib_state *)calloc(1, sizeof *s);
        if (!s) {
            logmsg(c, fmi2Error, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
    }
    *s = c->st;
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    ib_instance *c = (ib_instance *)comp;
    if (!allowed(c, "fmi2SetFMUstate", M_ANY)) return fmi2Error;
    if (!state) {
        logmsg(c, fmi2Error, "fmi2SetFMUstate: no state given");
        return fmi2Error;
    }
    if (!steps_finitely((const ib_state *)state)) {
        logmsg(c, fmi2Error, "fmi2SetFMUstate: the state does not step to finite outputs (values too large); "
               "the state is unchanged");
        return fmi2Error;
    }
    c->st = *(const ib_state *)state;
    if (c->mode == MODE_ERROR) c->mode = c->mode_before_error; /* a restored state ends the error */
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    ib_instance *c = (ib_instance *)comp;
    if (!c || !state) return fmi2Error;
    if (*state) {
        if (c->cb.freeMemory) c->cb.freeMemory(*state);
        else free(*state);
    }
    *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)state;
    if (!comp || !size) return fmi2Error;
    *size = sizeof(ib_header) + sizeof(ib_state);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte data[], size_t size) {
    ib_instance *c = (ib_instance *)comp;
    ib_header hd;
    if (!allowed(c, "fmi2SerializeFMUstate", M_ANY)) return fmi2Error;
    if (!state || !data || size < sizeof hd + sizeof(ib_state)) {
        logmsg(c, fmi2Error, "fmi2SerializeFMUstate: no state or a buffer of %lu bytes (need %lu)",
               (unsigned long)size, (unsigned long)(sizeof hd + sizeof(ib_state)));
        return fmi2Error;
    }
    memset(&hd, 0, sizeof hd);
    memcpy(hd.magic, "IBSTATE", 8);
    hd.version = IB_STATE_VERSION;
    hd.size = (uint32_t)sizeof(ib_state);
    hd.model_hash = IB_MODEL_HASH;
    memcpy(data, &hd, sizeof hd);
    memcpy(data + sizeof hd, state, sizeof(ib_state));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte data[], size_t size, fmi2FMUstate *state) {
    ib_instance *c = (ib_instance *)comp;
    ib_header hd;
    ib_state tmp;
    if (!allowed(c, "fmi2DeSerializeFMUstate", M_ANY) || !state) return fmi2Error;
    if (!data || size != sizeof hd + sizeof tmp) {
        logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: %lu bytes is not a state of this FMU (%lu bytes)",
               (unsigned long)size, (unsigned long)(sizeof hd + sizeof tmp));
        return fmi2Error;
    }
    memcpy(&hd, data, sizeof hd);
    if (memcmp(hd.magic, "IBSTATE", 8) != 0 || hd.version != IB_STATE_VERSION || hd.size != sizeof tmp) {
        logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: not an infinite-beam state of format version %u",
               IB_STATE_VERSION);
        return fmi2Error;
    }
    if (hd.model_hash != IB_MODEL_HASH) {
        logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: the state belongs to an FMU with other parameters");
        return fmi2Error;
    }
    memcpy(&tmp, data + sizeof hd, sizeof tmp);
    if (!state_valid(&tmp) || !steps_finitely(&tmp)) {
        logmsg(c, fmi2Error, "fmi2DeSerializeFMUstate: corrupt state (non-finite, out-of-range or too large "
               "values)");
        return fmi2Error;
    }
    return fmi2GetFMUstate(comp, state) == fmi2OK ? (*(ib_state *)*state = tmp, fmi2OK) : fmi2Error;
}

/* --------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real dt, fmi2Boolean noSetPrior) {
    ib_instance *c = (ib_instance *)comp;
    double m, t_port;
    int64_t n_sub;
    (void)noSetPrior;
    if (!allowed(c, "fmi2DoStep", M_(MODE_STEP))) return fmi2Error;
    if (!(dt > 0.0) || !isfinite(dt)) {
        logmsg(c, fmi2Discard, "doStep(t = %.17g s): communication step size dt [s] must be finite and in "
               "(0, inf); received %.17g", t, dt);
        return fmi2Discard;
    }
    m = dt / IB_H;
    n_sub = (int64_t)llround(m);
    if (n_sub < 1 || fabs(dt - (double)n_sub * IB_H) >
                     IB_STEP_RTOL * dt + IB_STEP_ULPS * (nextafter(fabs(t) + dt, INFINITY) - (fabs(t) + dt))) {
        logmsg(c, fmi2Discard, "doStep(t = %.17g s): communication step size dt [s] must be a positive multiple "
               "of the internal step h = %.17g s; received %.17g (ratio %.9g; tolerance %g relative + %d ulp of t + dt)",
               t, IB_H, dt, m, IB_STEP_RTOL, IB_STEP_ULPS);
        return fmi2Discard;
    }
    t_port = port_time(&c->st);
    if (!(fabs(t - t_port) <= IB_TIME_TOL * IB_H)) {
        logmsg(c, fmi2Discard, "doStep: current communication point [s] must continue from %.17g; received "
               "%.17g", t_port, t);
        return fmi2Discard;
    }
    for (int k = 0; k < IB_N_IN; ++k)
        if (!isfinite(c->st.in[k])) {
            logmsg(c, fmi2Discard, "doStep(t = %.17g s) rejected: input %s [%s] must be finite; received %g "
                   "(the state is unchanged)", t, ib_in_names[k], ib_in_units[k], c->st.in[k]);
            return fmi2Discard;
        }
    port_step(&c->st, n_sub);
    c->last_n_sub = n_sub;
    if (!outputs_finite(&c->st)) { /* finite inputs so large that the step overflowed */
        logmsg(c, fmi2Error, "doStep(t = %.17g s): the outputs are no longer finite (an input too large); "
               "restore a state (fmi2SetFMUstate) or reset", t);
        c->mode_before_error = c->mode;
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    return fmi2OK;
}

static void port_step(ib_state *st, int64_t n_sub) {
    if (IB_CAUSALITY == 1) port_admittance(st, n_sub);
    else port_impedance(st, n_sub);
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    logmsg((ib_instance *)comp, fmi2Error, "fmi2CancelStep: doStep never runs asynchronously");
    return fmi2Error;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vU[], size_t nU,
                                        const fmi2ValueReference vK[], size_t nK, const fmi2Real dvK[],
                                        fmi2Real dvU[]) {
    /* d(outputs after the next doStep)/d(inputs set before it), for a communication step of the length
     * of the last one (h before the first): the step's stiffness (impedance) or compliance (admittance).
     * The outputs are affine in the inputs over a step and the energy quadratic, so central differences
     * of two trial steps on copies of the state are exact up to rounding (unit perturbations). */
    ib_instance *c = (ib_instance *)comp;
    double J[IB_N_OUT][IB_N_IN];
    if (!allowed(c, "fmi2GetDirectionalDerivative", M_(MODE_INIT) | M_(MODE_STEP))) return fmi2Error;
    for (size_t i = 0; i < nU; ++i)
        if (vU[i] < IB_VR_OUT || vU[i] >= IB_VR_OUT + IB_N_OUT) {
            logmsg(c, fmi2Error, "fmi2GetDirectionalDerivative: %u is not an output", (unsigned)vU[i]);
            return fmi2Error;
        }
    for (size_t j = 0; j < nK; ++j)
        if (vK[j] < IB_VR_IN || vK[j] >= IB_VR_IN + IB_N_IN) {
            logmsg(c, fmi2Error, "fmi2GetDirectionalDerivative: %u is not an input", (unsigned)vK[j]);
            return fmi2Error;
        }
    for (int k = 0; k < IB_N_IN; ++k) {
        ib_state plus = c->st, minus = c->st;
        const double d = fmax(1.0, fabs(c->st.in[k]));
        plus.in[k] += d;
        minus.in[k] -= d;
        port_step(&plus, c->last_n_sub);
        port_step(&minus, c->last_n_sub);
        for (int o = 0; o < IB_N_OUT; ++o) J[o][k] = (plus.out[o] - minus.out[o]) / (2.0 * d);
    }
    for (size_t i = 0; i < nU; ++i) {
        dvU[i] = 0.0;
        for (size_t j = 0; j < nK; ++j) dvU[i] += J[vU[i] - IB_VR_OUT][vK[j] - IB_VR_IN] * dvK[j];
    }
    return fmi2OK;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    logmsg((ib_instance *)c, fmi2Error, "input derivatives are not supported (canInterpolateInputs = false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    logmsg((ib_instance *)c, fmi2Error, "output derivatives are not supported (maxOutputDerivativeOrder = 0)");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    if (!c || !value || s != fmi2DoStepStatus) return fmi2Discard;
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    ib_instance *c = (ib_instance *)comp;
    if (!c || !value || s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = port_time(&c->st);
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    if (!c || !value || s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}
