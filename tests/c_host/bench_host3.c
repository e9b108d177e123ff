/* FMI 3.0 measurement host for the FlappingWing FMU: bench_host.c through the FMI 3.0
 * functions of the same binary (fmi3InstantiateCoSimulation, fmi3EnterInitializationMode,
 * fmi3DoStep), so that scripts/bench.sh prints the cost of a doStep in both standards.
 *
 *   bench_host3 <library.so> <token> <steps> [step_size_s] [prescribed:0|1] [strips] [read_lift]
 *
 * Prints the wall-clock time per doStep [us], the real-time factor and the final crank
 * angle and crank work (to compare with bench_host's). Exit status is non-zero if any FMI
 * call does not return fmi3OK.
 */
#include <dlfcn.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *fmi3Instance;
typedef int fmi3Status; /* 0 = fmi3OK */
typedef uint32_t fmi3ValueReference;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

static void log_message(void *env, fmi3Status status, const char *category, const char *msg) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category ? category : "", msg);
}

#define LOAD(type, name)                                                                   \
    type name = (type)dlsym(lib, #name);                                                   \
    if (!name) {                                                                           \
        fprintf(stderr, "missing symbol %s\n", #name);                                     \
        return 2;                                                                          \
    }

#define CHECK(call)                                                                        \
    do {                                                                                   \
        fmi3Status s_ = (call);                                                            \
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
        fprintf(stderr, "usage: %s <library.so> <token> <steps> [step_size] [prescribed] [strips] [read_lift]\n",
                argv[0]);
        return 1;
    }
    const char *path = argv[1];
    const char *token = argv[2];
    long steps = atol(argv[3]);
    double h = argc > 4 ? atof(argv[4]) : 1e-3;
    int prescribed = argc > 5 ? atoi(argv[5]) : 0;
    int strips = argc > 6 ? atoi(argv[6]) : 0;
    int read_lift = argc > 7 ? atoi(argv[7]) : 0;

    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    typedef fmi3Instance (*Instantiate)(const char *, const char *, const char *, bool, bool,
                                        bool, bool, const fmi3ValueReference *, size_t, void *,
                                        fmi3LogMessageCallback, void *);
    typedef fmi3Status (*EnterInit)(fmi3Instance, bool, double, double, bool, double);
    typedef fmi3Status (*Mode)(fmi3Instance);
    typedef fmi3Status (*DoStep)(fmi3Instance, double, double, bool, bool *, bool *, bool *,
                                 double *);
    typedef fmi3Status (*GetF64)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
    typedef fmi3Status (*SetBool)(fmi3Instance, const fmi3ValueReference *, size_t, const bool *,
                                  size_t);
    typedef fmi3Status (*SetU64)(fmi3Instance, const fmi3ValueReference *, size_t,
                                 const uint64_t *, size_t);
    typedef void (*Free)(fmi3Instance);
    LOAD(Instantiate, fmi3InstantiateCoSimulation);
    LOAD(EnterInit, fmi3EnterInitializationMode);
    LOAD(Mode, fmi3ExitInitializationMode);
    LOAD(Mode, fmi3EnterConfigurationMode);
    LOAD(Mode, fmi3ExitConfigurationMode);
    LOAD(DoStep, fmi3DoStep);
    LOAD(GetF64, fmi3GetFloat64);
    LOAD(SetBool, fmi3SetBoolean);
    LOAD(SetU64, fmi3SetUInt64);
    LOAD(Mode, fmi3Terminate);
    LOAD(Free, fmi3FreeInstance);

    fmi3Instance c = fmi3InstantiateCoSimulation("bench3", token, NULL, false, false, false,
                                                 false, NULL, 0, NULL, log_message, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        return 3;
    }
    /* prescribedSpeed (Boolean 200), strips (UInt64 structural parameter 100). */
    const fmi3ValueReference vr_prescribed = 200, vr_strips = 100;
    if (strips > 0) {
        uint64_t n = (uint64_t)strips;
        CHECK(fmi3EnterConfigurationMode(c));
        CHECK(fmi3SetUInt64(c, &vr_strips, 1, &n, 1));
        CHECK(fmi3ExitConfigurationMode(c));
    }
    bool p = prescribed != 0;
    CHECK(fmi3SetBoolean(c, &vr_prescribed, 1, &p, 1));
    CHECK(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0));
    CHECK(fmi3ExitInitializationMode(c));

    double t = 0.0;
    double t0 = now_s();
    for (long k = 0; k < steps; k++) {
        bool event, stop, early;
        double last;
        CHECK(fmi3DoStep(c, t, h, true, &event, &stop, &early, &last));
        t = (k + 1) * h;
        if (read_lift) {
            const fmi3ValueReference vr_lift = VR_LIFT;
            double lift;
            CHECK(fmi3GetFloat64(c, &vr_lift, 1, &lift, 1));
        }
    }
    double wall = now_s() - t0;

    double out[2] = {0.0, 0.0};
    const fmi3ValueReference vrs[2] = {VR_CRANK_ANGLE, VR_CRANK_WORK};
    CHECK(fmi3GetFloat64(c, vrs, 2, out, 2));
    double us = steps > 0 ? 1e6 * wall / steps : 0.0;
    printf("steps %ld h %g prescribed %d us_per_step %.3f realtime_factor %.1f "
           "crankAngle %.12g crankWork %.12g\n",
           steps, h, prescribed, us, us > 0 ? 1e6 * h / us : 0.0, out[0], out[1]);
    CHECK(fmi3Terminate(c));
    fmi3FreeInstance(c);
    dlclose(lib);
    return 0;
}
