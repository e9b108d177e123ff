/* Measurement host for the FlappingWing FMU (issue 8), FMI 2.0 or FMI 3.0 (the same
 * binary): dlopens the FMU's shared library, instantiates a co-simulation instance,
 * initialises it at the defaults (tolerance unset) and runs N doStep calls of a fixed
 * communication step.
 *
 *   bench_host <2|3> <library.so> <guid|token> <steps> [step_size_s] [prescribed:0|1]
 *              [strips] [read_lift] [vary_torque]
 *
 * Prints the wall-clock time per doStep [us], the real-time factor and the final crank
 * angle and crank work (so that a run can be checked against another, and FMI 3.0 against
 * FMI 2.0). Under valgrind the difference of two runs with different N gives the cost per
 * doStep (scripts/bench.sh). Exit status is non-zero if any FMI call does not return OK.
 * The value references VR_CRANK_ANGLE, VR_CRANK_WORK, VR_LIFT and VR_CRANK_TORQUE come from
 * the command line (-D), read from the modelDescription.xml by scripts/bench.sh.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef int Status; /* fmi2Status and fmi3Status: 0 = OK */
typedef unsigned int ValueReference; /* fmi2ValueReference and fmi3ValueReference */

/* FMI 2.0 */
typedef int fmi2Boolean;
typedef struct {
    void (*logger)(void *, const char *, Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef void *(*Instantiate2)(const char *, int, const char *, const char *,
                              const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef Status (*Setup2)(void *, fmi2Boolean, double, double, fmi2Boolean, double);
typedef Status (*DoStep2)(void *, double, double, fmi2Boolean);
typedef Status (*GetReal2)(void *, const ValueReference *, size_t, double *);
typedef Status (*SetReal2)(void *, const ValueReference *, size_t, const double *);
typedef Status (*SetBoolean2)(void *, const ValueReference *, size_t, const fmi2Boolean *);
typedef Status (*SetInteger2)(void *, const ValueReference *, size_t, const int *);

/* FMI 3.0 */
typedef void (*fmi3LogMessageCallback)(void *, Status, const char *, const char *);
typedef void *(*Instantiate3)(const char *, const char *, const char *, bool, bool, bool, bool,
                              const ValueReference *, size_t, void *, fmi3LogMessageCallback,
                              void *);
typedef Status (*EnterInit3)(void *, bool, double, double, bool, double);
typedef Status (*DoStep3)(void *, double, double, bool, bool *, bool *, bool *, double *);
typedef Status (*GetF64)(void *, const ValueReference *, size_t, double *, size_t);
typedef Status (*SetF64)(void *, const ValueReference *, size_t, const double *, size_t);
typedef Status (*SetBool3)(void *, const ValueReference *, size_t, const bool *, size_t);
typedef Status (*SetU64)(void *, const ValueReference *, size_t, const uint64_t *, size_t);

typedef Status (*Mode)(void *);
typedef void (*Free)(void *);

/* The functions the host calls, and their names in each standard (NULL: none). */
enum { INSTANTIATE, SETUP, ENTER_CONFIGURATION, EXIT_CONFIGURATION, ENTER_INIT, EXIT_INIT,
       DO_STEP, GET_REALS, SET_REALS, SET_BOOLEAN, SET_STRIPS, TERMINATE, FREE, N_FUNCTIONS };
static const char *const names[N_FUNCTIONS][2] = {
    [INSTANTIATE] = {"fmi2Instantiate", "fmi3InstantiateCoSimulation"},
    [SETUP] = {"fmi2SetupExperiment", NULL},
    [ENTER_CONFIGURATION] = {NULL, "fmi3EnterConfigurationMode"},
    [EXIT_CONFIGURATION] = {NULL, "fmi3ExitConfigurationMode"},
    [ENTER_INIT] = {"fmi2EnterInitializationMode", "fmi3EnterInitializationMode"},
    [EXIT_INIT] = {"fmi2ExitInitializationMode", "fmi3ExitInitializationMode"},
    [DO_STEP] = {"fmi2DoStep", "fmi3DoStep"},
    [GET_REALS] = {"fmi2GetReal", "fmi3GetFloat64"},
    [SET_REALS] = {"fmi2SetReal", "fmi3SetFloat64"},
    [SET_BOOLEAN] = {"fmi2SetBoolean", "fmi3SetBoolean"},
    [SET_STRIPS] = {"fmi2SetInteger", "fmi3SetUInt64"},
    [TERMINATE] = {"fmi2Terminate", "fmi3Terminate"},
    [FREE] = {"fmi2FreeInstance", "fmi3FreeInstance"},
};

/* One instance of the standard `standard` (2 or 3) and the functions of its library. */
typedef struct {
    int standard;
    void *c;
    void *fn[N_FUNCTIONS];
} Fmu;

static void logger2(void *env, const char *name, Status status, const char *category,
                    const char *message, ...) {
    (void)env;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    vfprintf(stderr, message, ap);
    fputc('\n', stderr);
    va_end(ap);
}

static void logger3(void *env, Status status, const char *category, const char *msg) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category ? category : "", msg);
}

#define CHECK(call)                                                                        \
    do {                                                                                   \
        Status s_ = (call);                                                                \
        if (s_ != 0) {                                                                     \
            fprintf(stderr, "%s returned %d\n", #call, s_);                                \
            return 3;                                                                      \
        }                                                                                  \
    } while (0)

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* prescribedSpeed (Boolean 200) and strips (Integer 100; in FMI 3.0 the UInt64 structural
 * parameter, set in Configuration Mode). */
static const ValueReference vr_prescribed = 200, vr_strips = 100;

/* Loads the standard's functions, instantiates and initialises (co-simulation, the
 * defaults, tolerance unset); 0 or the exit status. */
static int open_fmu(void *lib, const char *id, int prescribed, int strips, Fmu *f) {
    for (int i = 0; i < N_FUNCTIONS; i++) {
        const char *name = names[i][f->standard - 2];
        f->fn[i] = name ? dlsym(lib, name) : NULL;
        if (name && !f->fn[i]) {
            fprintf(stderr, "missing symbol %s\n", name);
            return 2;
        }
    }
    void *const *fn = f->fn;
    if (f->standard == 2) {
        static fmi2CallbackFunctions cb = {logger2, calloc, free, NULL, NULL};
        f->c = ((Instantiate2)fn[INSTANTIATE])("bench", 1, id, "", &cb, 0, 0);
    } else {
        f->c = ((Instantiate3)fn[INSTANTIATE])("bench3", id, NULL, false, false, false, false,
                                                NULL, 0, NULL, logger3, NULL);
    }
    if (!f->c) {
        fprintf(stderr, "%s failed\n", names[INSTANTIATE][f->standard - 2]);
        return 3;
    }
    void *c = f->c;
    if (f->standard == 2) {
        fmi2Boolean p = prescribed != 0;
        int n = strips;
        CHECK(((SetBoolean2)fn[SET_BOOLEAN])(c, &vr_prescribed, 1, &p));
        if (strips > 0) {
            CHECK(((SetInteger2)fn[SET_STRIPS])(c, &vr_strips, 1, &n));
        }
        CHECK(((Setup2)fn[SETUP])(c, 0, 0.0, 0.0, 0, 0.0));
        CHECK(((Mode)fn[ENTER_INIT])(c));
    } else {
        bool p = prescribed != 0;
        uint64_t n = (uint64_t)strips;
        if (strips > 0) {
            CHECK(((Mode)fn[ENTER_CONFIGURATION])(c));
            CHECK(((SetU64)fn[SET_STRIPS])(c, &vr_strips, 1, &n, 1));
            CHECK(((Mode)fn[EXIT_CONFIGURATION])(c));
        }
        CHECK(((SetBool3)fn[SET_BOOLEAN])(c, &vr_prescribed, 1, &p, 1));
        CHECK(((EnterInit3)fn[ENTER_INIT])(c, false, 0.0, 0.0, false, 0.0));
    }
    CHECK(((Mode)fn[EXIT_INIT])(c));
    return 0;
}

static Status do_step(const Fmu *f, double t, double h) {
    if (f->standard == 2) {
        return ((DoStep2)f->fn[DO_STEP])(f->c, t, h, 1);
    }
    bool event, stop, early;
    double last;
    return ((DoStep3)f->fn[DO_STEP])(f->c, t, h, true, &event, &stop, &early, &last);
}

static Status get_reals(const Fmu *f, const ValueReference *vr, size_t n, double *v) {
    return f->standard == 2 ? ((GetReal2)f->fn[GET_REALS])(f->c, vr, n, v)
                            : ((GetF64)f->fn[GET_REALS])(f->c, vr, n, v, n);
}

static Status set_reals(const Fmu *f, const ValueReference *vr, size_t n, const double *v) {
    return f->standard == 2 ? ((SetReal2)f->fn[SET_REALS])(f->c, vr, n, v)
                            : ((SetF64)f->fn[SET_REALS])(f->c, vr, n, v, n);
}

int main(int argc, char **argv) {
    if (argc < 5 || (atoi(argv[1]) != 2 && atoi(argv[1]) != 3)) {
        fprintf(stderr,
                "usage: %s <2|3> <library.so> <guid|token> <steps> [step_size] [prescribed] "
                "[strips] [read_lift] [vary_torque]\n",
                argv[0]);
        return 1;
    }
    int standard = atoi(argv[1]);
    const char *path = argv[2];
    const char *id = argv[3];
    long steps = atol(argv[4]);
    double h = argc > 5 ? atof(argv[5]) : 1e-3;
    int prescribed = argc > 6 ? atoi(argv[6]) : 0;
    int strips = argc > 7 ? atoi(argv[7]) : 0;
    /* read_lift != 0: lift read after every doStep, as a host that records outputs each
     * step (fmpy simulate_fmu) does; it makes the FMU compute its outputs. */
    int read_lift = argc > 8 ? atoi(argv[8]) : 0;
    /* vary_torque != 0: crankTorque set before every doStep, a slightly different value
     * each time, as a host coupling a motor model does. */
    int vary_torque = argc > 9 ? atoi(argv[9]) : 0;

    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    Fmu f = {.standard = standard};
    int opened = open_fmu(lib, id, prescribed, strips, &f);
    if (opened != 0) {
        return opened;
    }

    double t = 0.0;
    double t0 = now_s();
    for (long k = 0; k < steps; k++) {
        if (vary_torque) {
            const ValueReference vr_torque = VR_CRANK_TORQUE;
            double u = 0.0627 + 1e-4 * sin(0.01 * (double)k);
            CHECK(set_reals(&f, &vr_torque, 1, &u));
        }
        CHECK(do_step(&f, t, h));
        t = (k + 1) * h;
        if (read_lift) {
            const ValueReference vr_lift = VR_LIFT;
            double lift;
            CHECK(get_reals(&f, &vr_lift, 1, &lift));
        }
    }
    double wall = now_s() - t0;

    double out[2] = {0.0, 0.0};
    const ValueReference vrs[2] = {VR_CRANK_ANGLE, VR_CRANK_WORK};
    CHECK(get_reals(&f, vrs, 2, out));
    double us = steps > 0 ? 1e6 * wall / steps : 0.0;
    printf("steps %ld h %g prescribed %d us_per_step %.3f realtime_factor %.1f "
           "crankAngle %.12g crankWork %.12g\n",
           steps, h, prescribed, us, us > 0 ? 1e6 * h / us : 0.0, out[0], out[1]);
    CHECK(((Mode)f.fn[TERMINATE])(f.c));
    ((Free)f.fn[FREE])(f.c);
    dlclose(lib);
    return 0;
}
