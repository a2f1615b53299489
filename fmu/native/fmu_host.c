/* A minimal FMI 2.0 co-simulation master in C, as hosts without Python use an FMU:
 * dlopen the binary, look the functions up, run. Used by the tests and the
 * benchmark; links nothing of Python.
 *
 *   fmu_host run     DIR ID GUID DT N START   -> CSV of all outputs after each step
 *   fmu_host check   DIR ID GUID [H]          -> one line per FMI behaviour, exit status = failures
 *   fmu_host threads DIR ID GUID N [H]        -> N instances on N threads == one after the other
 *   fmu_host cycles  DIR ID GUID N [H]        -> N instantiate/step/free cycles (for valgrind)
 *   fmu_host random  DIR ID GUID N H AMPS     -> N steps of 1, 2 or 3 H with random inputs (AMPS: their
 *                                                amplitudes, comma-separated, one per input from value
 *                                                reference 100), every 1000th repeated after a state
 *                                                rollback; every call fmi2OK, outputs finite, the repeat
 *                                                bit-identical; prints "ok N steps, t = ..."
 *   (H: the FMU's internal step [s], default 1e-7; every step of these commands is a multiple of it; a last
 *    argument "one-step": the FMU takes dt = H only, so check and random step by H)
 *   fmu_host bench   DIR ID GUID N [DT VR_IN VR_OUT]
 *                                             -> us per setReal + doStep + getReal (one internal step);
 *                                                VR_IN, VR_OUT: the value references of the input set and
 *                                                the output read (default 100, 200: F and w of the native
 *                                                FMU; a pythonfmu FMU numbers its variables otherwise)
 *
 *   fmu_host system  FILE OUT                -> a system of FMUs under a Jacobi master (cmd_system: the
 *                                                FMUs, start values, connections, what to record) into
 *                                                the CSV OUT; prints the steps and seconds taken
 *
 * DIR is the unzipped FMU; ID its model identifier; GUID from its model description.
 * On Windows (built with MinGW-w64, -static) it loads binaries/win64/ID.dll. */
#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#undef IN  /* windows.h's empty annotation macros; IN and OUT are value-reference tables here */
#undef OUT
#define IB_PLATFORM "win64"
#define IB_SUFFIX ".dll"
#else
#include <dlfcn.h>
#define IB_PLATFORM "linux64"
#define IB_SUFFIX ".so"
#endif
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInit;
    fmi2ExitInitializationModeTYPE *exitInit;
    fmi2DoStepTYPE *doStep;
    fmi2GetRealTYPE *getReal;
    fmi2SetRealTYPE *setReal;
    fmi2SetIntegerTYPE *setInteger;
    fmi2GetFMUstateTYPE *getState;
    fmi2SetFMUstateTYPE *setState;
    fmi2FreeFMUstateTYPE *freeState;
    fmi2SerializedFMUstateSizeTYPE *serSize;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
    fmi2ResetTYPE *reset;
    fmi2TerminateTYPE *terminate;
    fmi2GetDirectionalDerivativeTYPE *dirDer;
} api;

static api F;
static char uri[4096];
static const char *guid, *ident;
static int n_logged;
static int one_step;  /* a trailing argument "one-step": the FMU takes dt = h only (a co-simulation component) */
static char last_log[2048];

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st, fmi2String cat,
                   fmi2String msg, ...) {
    va_list ap;
    (void)env; (void)name; (void)cat;
    va_start(ap, msg);
    vsnprintf(last_log, sizeof last_log, msg, ap);
    va_end(ap);
    n_logged++;
    if (getenv("FMU_HOST_VERBOSE")) fprintf(stderr, "[%d] %s\n", (int)st, last_log);
}

static fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

#ifdef _WIN32
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static const char *library_error(void) {
    static char msg[64];
    snprintf(msg, sizeof msg, "LoadLibrary error %lu", (unsigned long)GetLastError());
    return msg;
}
static void *library_symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static const char *library_error(void) { return dlerror(); }
static void *library_symbol(void *lib, const char *name) { return dlsym(lib, name); }
#endif

static void *sym(void *lib, const char *name) {
    void *p = library_symbol(lib, name);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(3);
    }
    return p;
}

/* the FMU's functions into *a and its resource URI into res[n] */
static void load_api(api *a, const char *dir, const char *id, char *res, size_t n) {
    char path[4096];
    void *lib;
    snprintf(path, sizeof path, "%s/binaries/" IB_PLATFORM "/%s" IB_SUFFIX, dir, id);
    lib = open_library(path);
    if (!lib) {
        fprintf(stderr, "loading %s failed: %s\n", path, library_error());
        exit(3);
    }
#define F (*a)
    F.instantiate = sym(lib, "fmi2Instantiate");
    F.freeInstance = sym(lib, "fmi2FreeInstance");
    F.setupExperiment = sym(lib, "fmi2SetupExperiment");
    F.enterInit = sym(lib, "fmi2EnterInitializationMode");
    F.exitInit = sym(lib, "fmi2ExitInitializationMode");
    F.doStep = sym(lib, "fmi2DoStep");
    F.getReal = sym(lib, "fmi2GetReal");
    F.setReal = sym(lib, "fmi2SetReal");
    F.setInteger = sym(lib, "fmi2SetInteger");
    F.getState = sym(lib, "fmi2GetFMUstate");
    F.setState = sym(lib, "fmi2SetFMUstate");
    F.freeState = sym(lib, "fmi2FreeFMUstate");
    F.serSize = sym(lib, "fmi2SerializedFMUstateSize");
    F.serialize = sym(lib, "fmi2SerializeFMUstate");
    F.deserialize = sym(lib, "fmi2DeSerializeFMUstate");
    F.reset = sym(lib, "fmi2Reset");
    F.terminate = sym(lib, "fmi2Terminate");
    F.dirDer = sym(lib, "fmi2GetDirectionalDerivative");
#undef F
    snprintf(res, n, "file://%s/resources", dir);
}

static void load(const char *dir) { load_api(&F, dir, ident, uri, sizeof uri); }

static fmi2Component start(const char *name, double t0) {
    fmi2Component c = F.instantiate(name, fmi2CoSimulation, guid, uri, &cb, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "instantiate failed: %s\n", last_log);
        exit(4);
    }
    if (F.setupExperiment(c, fmi2False, 0.0, t0, fmi2False, 0.0) != fmi2OK || F.enterInit(c) != fmi2OK ||
        F.exitInit(c) != fmi2OK) {
        fprintf(stderr, "initialisation failed: %s\n", last_log);
        exit(4);
    }
    return c;
}

static const fmi2ValueReference OUT[5] = {200, 201, 202, 203, 204};
static const fmi2ValueReference IN[4] = {100, 101, 102, 103};

static int cmd_run(double dt, long n, double t0, int n_out) {
    fmi2Component c = start("run", t0);
    double y[5];
    for (long i = 0; i < n; ++i) {
        if (F.doStep(c, t0 + i * dt, dt, fmi2True) != fmi2OK) {
            fprintf(stderr, "doStep failed at step %ld: %s\n", i, last_log);
            return 5;
        }
        F.getReal(c, OUT, (size_t)n_out, y);
        printf("%.17g", t0 + (i + 1) * dt);
        for (int k = 0; k < n_out; ++k) printf(",%.17g", y[k]);
        printf("\n");
    }
    F.terminate(c);
    F.freeInstance(c);
    return 0;
}

/* a small deterministic generator (the same sequence on every platform) */
static unsigned long long lcg_state = 88172645463325252ULL;
static double uniform(void) {  /* in [-1, 1) */
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) / 4503599627370496.0 - 1.0;
}

static int cmd_random(long n, double h, const char *amps) {
    double amp[4], u[4], y[5], y_again[5];
    int n_in = 0, n_out = 5;
    const char *p = amps;
    long long k = 0;  /* internal steps so far: the communication point is k h */
    fmi2Component c;
    while (n_in < 4 && *p) {
        char *end;
        amp[n_in++] = strtod(p, &end);
        p = *end == ',' ? end + 1 : end;
    }
    c = start("random", 0.0);
    if (F.getReal(c, OUT, 5, y) != fmi2OK) n_out = 3; /* the end impedance has more outputs; 3 suffice */
    for (long i = 0; i < n; ++i) {
        const int draw = 1 + (int)((uniform() + 1.0) * 1.5) % 3, m = one_step ? 1 : draw;
        fmi2FMUstate st = NULL;
        for (int j = 0; j < n_in; ++j) u[j] = amp[j] * uniform();
        for (int j = 0; j < n_in; ++j)
            if (F.setReal(c, &IN[j], 1, &u[j]) != fmi2OK) return fprintf(stderr, "setReal failed\n"), 5;
        if (i % 1000 == 0 && F.getState(c, &st) != fmi2OK) return fprintf(stderr, "getFMUstate failed\n"), 5;
        if (F.doStep(c, (double)k * h, m * h, fmi2True) != fmi2OK || F.getReal(c, OUT, (size_t)n_out, y) != fmi2OK) {
            fprintf(stderr, "step %ld (t = %.17g s, dt = %d h) failed: %s\n", i, (double)k * h, m, last_log);
            return 5;
        }
        if (st) {  /* roll back and repeat: the same outputs bit for bit */
            if (F.setState(c, st) != fmi2OK || F.doStep(c, (double)k * h, m * h, fmi2True) != fmi2OK ||
                F.getReal(c, OUT, (size_t)n_out, y_again) != fmi2OK || memcmp(y, y_again, sizeof(double) * n_out)) {
                fprintf(stderr, "step %ld repeated after a rollback differs\n", i);
                return 5;
            }
            F.freeState(c, &st);
        }
        for (int o = 0; o < n_out; ++o)
            if (!isfinite(y[o])) return fprintf(stderr, "step %ld: output %d not finite\n", i, o), 5;
        k += m;
    }
    printf("ok %ld steps, t = %.17g s\n", n, (double)k * h);
    F.terminate(c);
    F.freeInstance(c);
    return 0;
}

static int failures;
static void expect(int ok, const char *what) {
    printf("%s %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) failures++;
}

static int cmd_check(double h) {
    const int m = one_step ? 1 : 2;  /* the internal steps of a communication step */
    double y0[5], y1[5], y2[5], nan_in = NAN, u = one_step ? 1e-4 : 1e3;
    fmi2FMUstate s = NULL, s2 = NULL;
    size_t size;
    fmi2Byte *buf;
    fmi2Component c, d;

    /* resource URIs of every valid form (the native FMU needs no resources) */
    {
        const char *uris[] = {"file:/tmp/x/resources", "file://localhost/tmp/x/resources", "file:///tmp/x", NULL};
        int ok = 1;
        for (int k = 0; k < 3; ++k) {
            fmi2Component u = F.instantiate("uri", fmi2CoSimulation, guid, uris[k], &cb, fmi2False, fmi2False);
            ok = ok && u != NULL;
            if (u) F.freeInstance(u);
        }
        expect(ok, "file:/, file://localhost/ and file:/// resource URIs instantiate");
    }
    expect(F.instantiate("g", fmi2CoSimulation, "{wrong}", uri, &cb, fmi2False, fmi2False) == NULL,
           "a wrong GUID is refused");
    /* illegal call: doStep before initialisation */
    c = F.instantiate("chk", fmi2CoSimulation, guid, uri, &cb, fmi2False, fmi2False);
    expect(c && F.doStep(c, 0.0, h, fmi2True) == fmi2Error, "doStep before initialisation is fmi2Error");
    /* rollback before the first step: get state, step, set state, step */
    F.setupExperiment(c, fmi2False, 0.0, 0.25, fmi2False, 0.0);
    F.enterInit(c);
    F.exitInit(c);
    expect(F.getState(c, &s) == fmi2OK, "get state before the first step");
    F.setReal(c, IN, 1, &u);
    expect(F.doStep(c, 0.25, m * h, fmi2True) == fmi2OK, "step from start time 0.25 s");
    F.getReal(c, OUT, 3, y0);
    expect(F.setState(c, s) == fmi2OK, "set state back to the start");
    F.setReal(c, IN, 1, &u); /* the state holds the inputs too */
    expect(F.doStep(c, 0.25, m * h, fmi2True) == fmi2OK, "repeat the step");
    F.getReal(c, OUT, 3, y1);
    expect(memcmp(y0, y1, sizeof(double) * 3) == 0, "the repeated step is bit-identical");
    /* a non-finite input: fmi2Discard, state unchanged, instance usable */
    F.setReal(c, IN, 1, &u);
    F.getState(c, &s2);
    F.setReal(c, IN, 1, &nan_in);
    expect(F.doStep(c, 0.25 + m * h, h, fmi2True) == fmi2Discard && strstr(last_log, "must be finite"),
           "NaN input is fmi2Discard with a message");
    F.setReal(c, IN, 1, &u);
    expect(F.doStep(c, 0.25 + m * h, h, fmi2True) == fmi2OK, "the next valid step is accepted");
    F.getReal(c, OUT, 3, y1);
    F.setState(c, s2);
    F.setReal(c, IN, 1, &u);
    F.doStep(c, 0.25 + m * h, h, fmi2True);
    F.getReal(c, OUT, 3, y2);
    expect(memcmp(y1, y2, sizeof(double) * 3) == 0, "and continues as if the bad step never happened");
    /* bad steps */
    expect(F.doStep(c, 0.25 + (m + 1) * h, 1.5 * h, fmi2True) == fmi2Discard, "dt = 1.5 h is fmi2Discard");
    expect(F.doStep(c, 0.25 + (m + 1) * h, 0.0, fmi2True) == fmi2Discard, "dt = 0 is fmi2Discard");
    if (one_step)
        expect(F.doStep(c, 0.25 + (m + 1) * h, 2 * h, fmi2True) == fmi2Discard && strstr(last_log, "must equal"),
               "dt = 2 h is fmi2Discard naming h (the FMU exchanges once per step)");
    expect(F.doStep(c, 0.5, h, fmi2True) == fmi2Discard, "a communication point off the FMU's time is fmi2Discard");
    expect(F.doStep(c, 0.25 + (m + 1) * h, h * (1 + 1e-9), fmi2True) == fmi2OK, "dt = h (1 + 1e-9) is accepted");
    /* serialise, restore into a second instance */
    F.serSize(c, s2, &size);
    buf = malloc(size);
    expect(F.serialize(c, s2, buf, size) == fmi2OK, "serialise a state");
    d = start("other", 0.25);
    F.freeState(c, &s);
    s = NULL;
    expect(F.deserialize(d, buf, size, &s) == fmi2OK && F.setState(d, s) == fmi2OK, "deserialise into another instance");
    F.setReal(d, IN, 1, &u);
    F.doStep(d, 0.25 + m * h, h, fmi2True);
    F.getReal(d, OUT, 3, y0);
    expect(memcmp(y0, y2, sizeof(double) * 3) == 0, "the restored instance continues bit-identically");
    /* corrupt blobs are refused with fmi2Error, never a crash */
    F.freeState(d, &s);
    s = NULL;
    buf[0] ^= 0x5a;
    expect(F.deserialize(d, buf, size, &s) == fmi2Error && s == NULL, "a blob with a wrong header is fmi2Error");
    buf[0] ^= 0x5a;
    expect(F.deserialize(d, buf, size - 1, &s) == fmi2Error, "a truncated blob is fmi2Error");
    memset(buf + 24, 0xff, 64); /* NaNs in the state */
    expect(F.deserialize(d, buf, size, &s) == fmi2Error, "a blob with non-finite numbers is fmi2Error");
    free(buf);
    /* parameters are fixed: a different value is fmi2Error with a message, the same one is OK */
    {
        fmi2ValueReference vr_E = 1;
        double E;
        F.getReal(d, &vr_E, 1, &E);
        expect(F.setReal(d, &vr_E, 1, &E) == fmi2OK, "setting a parameter to its baked value is OK");
        E *= 2;
        expect(F.setReal(d, &vr_E, 1, &E) == fmi2Error && strstr(last_log, "is fixed at"),
               "setting another value is fmi2Error with a message");
    }
    /* reset and run again */
    expect(F.reset(d) == fmi2OK && F.setupExperiment(d, fmi2False, 0, 0.0, fmi2False, 0) == fmi2OK &&
           F.enterInit(d) == fmi2OK && F.exitInit(d) == fmi2OK && F.doStep(d, 0.0, h, fmi2True) == fmi2OK,
           "reset, initialise again, step");
    F.freeState(c, &s2);
    F.freeInstance(c);
    F.freeInstance(d);
    return failures;
}

typedef struct { long n; double h, y[5]; } job;

static void *run_job(void *arg) {
    job *j = (job *)arg;
    fmi2Component c = start("thread", 0.0);
    for (long i = 0; i < j->n; ++i) F.doStep(c, i * j->h, j->h, fmi2True);
    F.getReal(c, OUT, 3, j->y);
    F.freeInstance(c);
    return NULL;
}

static int cmd_threads(int n, double h) {
    pthread_t th[16];
    job jobs[16], ref = {20000, h, {0}};
    if (n > 16) n = 16;
    run_job(&ref);
    for (int k = 0; k < n; ++k) {
        jobs[k].n = 20000;
        jobs[k].h = h;
        pthread_create(&th[k], NULL, run_job, &jobs[k]);
    }
    for (int k = 0; k < n; ++k) pthread_join(th[k], NULL);
    for (int k = 0; k < n; ++k) expect(memcmp(jobs[k].y, ref.y, sizeof(double) * 3) == 0, "thread == sequential");
    return failures;
}

static int cmd_cycles(long n, double h) {
    for (long k = 0; k < n; ++k) {
        fmi2Component c = start("cycle", 0.0);
        fmi2FMUstate s = NULL;
        F.doStep(c, 0.0, h, fmi2True);
        F.getState(c, &s);
        F.freeState(c, &s);
        F.freeInstance(c);
    }
    return 0;
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmd_bench(long n, double dt, fmi2ValueReference vr_in, fmi2ValueReference vr_out) {
    fmi2Component c = start("bench", 0.0);
    double u = 0.0, y, t0;
    long i;
    t0 = now();
    for (i = 0; i < n; ++i) {
        if (F.setReal(c, &vr_in, 1, &u) != fmi2OK || F.doStep(c, i * dt, dt, fmi2True) != fmi2OK ||
            F.getReal(c, &vr_out, 1, &y) != fmi2OK) {
            fprintf(stderr, "bench: a call failed at step %ld: %s\n", i, last_log);
            return 5;
        }
    }
    printf("%.6f\n", (now() - t0) / n * 1e6);
    fflush(stdout);  /* before the teardown: an embedded interpreter may abort the process at exit */
    F.freeInstance(c);
    return 0;
}

/* ------------------------------------------------------------ a system of FMUs (Jacobi) */
#define SYS_FMUS 16
#define SYS_ITEMS 1024
typedef struct {
    char name[64], dir[2048], id[256], guid[128], uri[4096];
    api a;
    fmi2Component c;
} sys_fmu;
typedef struct { int from, to; fmi2ValueReference out, in; double value; } sys_link;
typedef struct { int fmu, is_int; fmi2ValueReference vr; double value; } sys_start;

static int sys_index(sys_fmu *fmus, int n, const char *name) {
    for (int k = 0; k < n; ++k)
        if (!strcmp(fmus[k].name, name)) return k;
    fprintf(stderr, "system: no FMU named %s (declare it with an fmu line first)\n", name);
    exit(2);
}

/* the system file: one item per line ('#' comments), SI units:
 *   step H | stop T | fmu NAME DIR ID GUID | real NAME VR VALUE | integer NAME VR VALUE
 *   | connect FROM VR_OUT TO VR_IN | record NAME VR
 * A Jacobi master as fmpy's SSP runner and libcosim's fixed-step algorithm: at each communication point
 * every FMU steps over h, then every connection carries its output to its input; the recorded outputs
 * go to OUT as CSV (t, values) after each step. Prints the steps and the seconds they took. */
static int cmd_system(const char *file, const char *out_path) {
    static sys_fmu fmus[SYS_FMUS];
    static sys_link links[SYS_ITEMS], rec[SYS_ITEMS];
    static sys_start starts[SYS_ITEMS];
    int n_f = 0, n_l = 0, n_r = 0, n_s = 0;
    double h = 0.0, stop = 0.0, t0;
    char line[8192], a[2048], b[2048];
    FILE *in = fopen(file, "r"), *out;
    long n;
    if (!in) return fprintf(stderr, "system: cannot read %s\n", file), 2;
    while (fgets(line, sizeof line, in)) {
        unsigned long u1, u2;
        double v;
        char key[32];
        if (sscanf(line, "%31s", key) != 1 || key[0] == '#') continue;
        if (!strcmp(key, "step") && sscanf(line, "%*s %lf", &h) == 1) continue;
        if (!strcmp(key, "stop") && sscanf(line, "%*s %lf", &stop) == 1) continue;
        if (!strcmp(key, "fmu") && n_f < SYS_FMUS &&
            sscanf(line, "%*s %63s %2047s %255s %127s", fmus[n_f].name, fmus[n_f].dir, fmus[n_f].id, fmus[n_f].guid) == 4) {
            ++n_f;
            continue;
        }
        if ((!strcmp(key, "real") || !strcmp(key, "integer")) && n_s < SYS_ITEMS &&
            sscanf(line, "%*s %2047s %lu %lf", a, &u1, &v) == 3) {
            starts[n_s++] = (sys_start){sys_index(fmus, n_f, a), key[0] == 'i', (fmi2ValueReference)u1, v};
            continue;
        }
        if (!strcmp(key, "connect") && n_l < SYS_ITEMS && sscanf(line, "%*s %2047s %lu %2047s %lu", a, &u1, b, &u2) == 4) {
            links[n_l++] = (sys_link){sys_index(fmus, n_f, a), sys_index(fmus, n_f, b), (fmi2ValueReference)u1,
                                      (fmi2ValueReference)u2, 0.0};
            continue;
        }
        if (!strcmp(key, "record") && n_r < SYS_ITEMS && sscanf(line, "%*s %2047s %lu", a, &u1) == 2) {
            rec[n_r++] = (sys_link){sys_index(fmus, n_f, a), 0, (fmi2ValueReference)u1, 0, 0.0};
            continue;
        }
        fprintf(stderr, "system: cannot read the line: %s", line);
        return 2;
    }
    fclose(in);
    if (!(h > 0.0) || !(stop > 0.0) || n_f == 0) return fprintf(stderr, "system: step, stop and an fmu are needed\n"), 2;
    for (int k = 0; k < n_f; ++k) {
        sys_fmu *m = &fmus[k];
        load_api(&m->a, m->dir, m->id, m->uri, sizeof m->uri);
        m->c = m->a.instantiate(m->name, fmi2CoSimulation, m->guid, m->uri, &cb, fmi2False, fmi2False);
        if (!m->c || m->a.setupExperiment(m->c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
            m->a.enterInit(m->c) != fmi2OK)
            return fprintf(stderr, "system: %s: instantiation failed: %s\n", m->name, last_log), 4;
    }
    for (int k = 0; k < n_s; ++k) {
        sys_fmu *m = &fmus[starts[k].fmu];
        fmi2Integer iv = (fmi2Integer)starts[k].value;
        if ((starts[k].is_int ? m->a.setInteger(m->c, &starts[k].vr, 1, &iv)
                              : m->a.setReal(m->c, &starts[k].vr, 1, &starts[k].value)) != fmi2OK)
            return fprintf(stderr, "system: %s: start value of %u refused: %s\n", m->name, (unsigned)starts[k].vr,
                           last_log), 4;
    }
    for (int k = 0; k < n_f; ++k)
        if (fmus[k].a.exitInit(fmus[k].c) != fmi2OK)
            return fprintf(stderr, "system: %s: initialisation failed: %s\n", fmus[k].name, last_log), 4;
    if (!(out = fopen(out_path, "w"))) return fprintf(stderr, "system: cannot write %s\n", out_path), 2;
    n = (long)llround(stop / h);
    t0 = now();
    for (long i = 0; i < n; ++i) {
        for (int k = 0; k < n_f; ++k)
            if (fmus[k].a.doStep(fmus[k].c, (double)i * h, h, fmi2True) != fmi2OK)
                return fprintf(stderr, "system: %s: doStep at t = %.17g s failed: %s\n", fmus[k].name, (double)i * h,
                               last_log), 5;
        for (int k = 0; k < n_l; ++k) fmus[links[k].from].a.getReal(fmus[links[k].from].c, &links[k].out, 1, &links[k].value);
        for (int k = 0; k < n_l; ++k) fmus[links[k].to].a.setReal(fmus[links[k].to].c, &links[k].in, 1, &links[k].value);
        fprintf(out, "%.17g", (double)(i + 1) * h);
        for (int k = 0; k < n_r; ++k) {
            fmus[rec[k].from].a.getReal(fmus[rec[k].from].c, &rec[k].out, 1, &rec[k].value);
            fprintf(out, ",%.17g", rec[k].value);
        }
        fprintf(out, "\n");
    }
    printf("steps %ld seconds %.6f\n", n, now() - t0);
    fclose(out);
    for (int k = 0; k < n_f; ++k) {
        fmus[k].a.terminate(fmus[k].c);
        fmus[k].a.freeInstance(fmus[k].c);
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 4 && !strcmp(argv[1], "system")) return cmd_system(argv[2], argv[3]);
    if (argc < 5) {
        fprintf(stderr, "usage: fmu_host run|check|threads|cycles|bench DIR ID GUID [args] | system FILE OUT\n");
        return 2;
    }
    if (!strcmp(argv[argc - 1], "one-step")) {
        one_step = 1;
        --argc;
    }
    ident = argv[3];
    guid = argv[4];
    load(argv[2]);
    if (!strcmp(argv[1], "run") && argc >= 9)
        return cmd_run(atof(argv[5]), atol(argv[6]), atof(argv[7]), argc > 8 ? atoi(argv[8]) : 5);
    if (!strcmp(argv[1], "check")) return cmd_check(argc > 5 ? atof(argv[5]) : 1e-7);
    if (!strcmp(argv[1], "threads")) return cmd_threads(argc > 5 ? atoi(argv[5]) : 4, argc > 6 ? atof(argv[6]) : 1e-7);
    if (!strcmp(argv[1], "random") && argc >= 8) return cmd_random(atol(argv[5]), atof(argv[6]), argv[7]);
    if (!strcmp(argv[1], "cycles")) return cmd_cycles(argc > 5 ? atol(argv[5]) : 100, argc > 6 ? atof(argv[6]) : 1e-7);
    if (!strcmp(argv[1], "bench"))
        return cmd_bench(argc > 5 ? atol(argv[5]) : 100000, argc > 6 ? atof(argv[6]) : 1e-7,
                         argc > 7 ? (fmi2ValueReference)atol(argv[7]) : IN[0],
                         argc > 8 ? (fmi2ValueReference)atol(argv[8]) : OUT[0]);
    fprintf(stderr, "unknown command %s\n", argv[1]);
    return 2;
}
