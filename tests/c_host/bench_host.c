/* Measurement host for the FlappingWing FMU (issue 8): dlopens the FMU's shared library,
 * instantiates a co-simulation instance, initialises it at the defaults (tolerance unset)
 * and runs N fmi2DoStep calls of a fixed communication step.
 *
 *   bench_host <library.so> <guid> <steps> [step_size_s] [prescribed:0|1] [strips]
 *
 * Prints the wall-clock time per doStep [us], the real-time factor and the final crank
 * angle and crank work (so that a run can be checked against another). Under valgrind the
 * difference of two runs with different N gives the cost per doStep (scripts/bench.sh).
 * Exit status is non-zero if any FMI call does not return fmi2OK.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Boolean;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status; /* 0 = fmi2OK */
typedef int fmi2Type;   /* 1 = fmi2CoSimulation */

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    vfprintf(stderr, message, ap);
    fputc('\n', stderr);
    va_end(ap);
}

#define LOAD(type, name)                                                                   \
    type name = (type)dlsym(lib, #name);                                                   \
    if (!name) {                                                                           \
        fprintf(stderr, "missing symbol %s\n", #name);                                     \
        return 2;                                                                          \
    }

#define CHECK(call)                                                                        \
    do {                                                                                   \
        fmi2Status s_ = (call);                                                            \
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

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s <library.so> <guid> <steps> [step_size] [prescribed] [strips] [read_lift] [vary_torque]\n",
                argv[0]);
        return 1;
    }
    const char *path = argv[1];
    const char *guid = argv[2];
    long steps = atol(argv[3]);
    double h = argc > 4 ? atof(argv[4]) : 1e-3;
    int prescribed = argc > 5 ? atoi(argv[5]) : 0;
    int strips = argc > 6 ? atoi(argv[6]) : 0;
    /* read_lift != 0: fmi2GetReal of lift after every doStep, as a host that records
     * outputs each step (fmpy simulate_fmu) does; it makes the FMU compute its outputs. */
    int read_lift = argc > 7 ? atoi(argv[7]) : 0;
    /* vary_torque != 0: fmi2SetReal of crankTorque before every doStep, a slightly
     * different value each time, as a host coupling a motor model does. */
    int vary_torque = argc > 8 ? atoi(argv[8]) : 0;

    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                         const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    typedef fmi2Status (*Setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                fmi2Real);
    typedef fmi2Status (*Mode)(fmi2Component);
    typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t,
                                  const fmi2Real *);
    typedef fmi2Status (*SetBoolean)(fmi2Component, const fmi2ValueReference *, size_t,
                                     const fmi2Boolean *);
    typedef fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference *, size_t,
                                     const fmi2Integer *);
    typedef void (*Free)(fmi2Component);
    LOAD(Instantiate, fmi2Instantiate);
    LOAD(Setup, fmi2SetupExperiment);
    LOAD(Mode, fmi2EnterInitializationMode);
    LOAD(Mode, fmi2ExitInitializationMode);
    LOAD(DoStep, fmi2DoStep);
    LOAD(GetReal, fmi2GetReal);
    LOAD(SetReal, fmi2SetReal);
    LOAD(SetBoolean, fmi2SetBoolean);
    LOAD(SetInteger, fmi2SetInteger);
    LOAD(Mode, fmi2Terminate);
    LOAD(Free, fmi2FreeInstance);

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("bench", 1, guid, "", &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 3;
    }
    /* prescribedSpeed (Boolean 200), strips (Integer 100). */
    const fmi2ValueReference vr_prescribed = 200, vr_strips = 100;
    fmi2Boolean p = prescribed != 0;
    CHECK(fmi2SetBoolean(c, &vr_prescribed, 1, &p));
    if (strips > 0) {
        fmi2Integer n = strips;
        CHECK(fmi2SetInteger(c, &vr_strips, 1, &n));
    }
    CHECK(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(fmi2EnterInitializationMode(c));
    CHECK(fmi2ExitInitializationMode(c));

    double t = 0.0;
    double t0 = now_s();
    for (long k = 0; k < steps; k++) {
        if (vary_torque) {
            const fmi2ValueReference vr_torque = VR_CRANK_TORQUE;
            fmi2Real u = 0.0627 + 1e-4 * sin(0.01 * (double)k);
            CHECK(fmi2SetReal(c, &vr_torque, 1, &u));
        }
        CHECK(fmi2DoStep(c, t, h, 1));
        t = (k + 1) * h;
        if (read_lift) {
            const fmi2ValueReference vr_lift = VR_LIFT;
            fmi2Real lift;
            CHECK(fmi2GetReal(c, &vr_lift, 1, &lift));
        }
    }
    double wall = now_s() - t0;

    /* crankAngle and crankWork: looked up by name would need XML; their value references
     * are fixed by the variable table (flapping-wing-fmu/tests/fmi2.rs checks the table). */
    fmi2Real out[2] = {0.0, 0.0};
    const fmi2ValueReference vrs[2] = {VR_CRANK_ANGLE, VR_CRANK_WORK};
    CHECK(fmi2GetReal(c, vrs, 2, out));
    double us = steps > 0 ? 1e6 * wall / steps : 0.0;
    printf("steps %ld h %g prescribed %d us_per_step %.3f realtime_factor %.1f "
           "crankAngle %.12g crankWork %.12g\n",
           steps, h, prescribed, us, us > 0 ? 1e6 * h / us : 0.0, out[0], out[1]);
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
    dlclose(lib);
    return 0;
}
