/* FMI 3.0 session host for valgrind memcheck (scripts/memcheck.sh): drives an FMU's FMI 3.0
 * functions as a host does. Co-simulation: Configuration Mode (the structural parameter,
 * if any, set to 7), 200 doSteps reading every output and the arrays, FMU state get,
 * serialize, deserialize and set, a call in a wrong state (ends in Terminated), reset and
 * a second run; model exchange: initialisation, continuous-time mode, derivatives; then
 * instantiate/free churn.
 *
 *   session_host3 <library.so> <token> <input_vr> <input_start> <structural_vr|-1>
 *                 <n_arrays> <array_vr>... <output_vr>...
 *
 * Exit status: 0 when every call returned what the standard says it must.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "load.h"

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef int fmi3Status;
typedef uint32_t fmi3ValueReference;
typedef void (*Log)(void *, fmi3Status, const char *, const char *);

static void log_message(void *env, fmi3Status s, const char *cat, const char *msg) {
    (void)env;
    (void)cat;
    if (s > 1) fprintf(stderr, "[%d] %s\n", s, msg);
}

#define LOAD(type, name)                                                                   \
    type name = (type)lib_sym(lib, #name);                                                   \
    if (!name) {                                                                           \
        fprintf(stderr, "missing %s\n", #name);                                            \
        return 2;                                                                          \
    }
#define EXPECT(call, want)                                                                 \
    do {                                                                                   \
        fmi3Status s_ = (call);                                                            \
        if (s_ != (want)) {                                                                \
            fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, \
                    s_, (want));                                                           \
            return 3;                                                                      \
        }                                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s lib token input_vr input_start structural_vr n_arrays arrays... outputs...\n", argv[0]);
        return 1;
    }
    void *lib = lib_open(argv[1]);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", lib_error());
        return 2;
    }
    const char *token = argv[2];
    fmi3ValueReference vr_in = (fmi3ValueReference)atol(argv[3]);
    double u0 = atof(argv[4]);
    long structural = atol(argv[5]);
    int n_arrays = atoi(argv[6]);
    fmi3ValueReference arrays[8];
    for (int i = 0; i < n_arrays && i < 8; i++) arrays[i] = (fmi3ValueReference)atol(argv[7 + i]);
    int n_out = argc - 7 - n_arrays;
    fmi3ValueReference *outs = malloc(sizeof *outs * (size_t)(n_out > 0 ? n_out : 1));
    double *vals = malloc(sizeof *vals * (size_t)(n_out > 0 ? n_out : 1));
    for (int i = 0; i < n_out; i++) outs[i] = (fmi3ValueReference)atol(argv[7 + n_arrays + i]);

    typedef fmi3Instance (*InstCS)(const char *, const char *, const char *, bool, bool, bool,
                                   bool, const fmi3ValueReference *, size_t, void *, Log, void *);
    typedef fmi3Instance (*InstME)(const char *, const char *, const char *, bool, bool, void *,
                                   Log);
    typedef fmi3Status (*EnterInit)(fmi3Instance, bool, double, double, bool, double);
    typedef fmi3Status (*Mode)(fmi3Instance);
    typedef fmi3Status (*DoStep)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
    typedef fmi3Status (*GetF64)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
    typedef fmi3Status (*SetF64)(fmi3Instance, const fmi3ValueReference *, size_t, const double *, size_t);
    typedef fmi3Status (*SetU64)(fmi3Instance, const fmi3ValueReference *, size_t, const uint64_t *, size_t);
    typedef fmi3Status (*GetState)(fmi3Instance, fmi3FMUState *);
    typedef fmi3Status (*SetState)(fmi3Instance, fmi3FMUState);
    typedef fmi3Status (*Size)(fmi3Instance, fmi3FMUState, size_t *);
    typedef fmi3Status (*Ser)(fmi3Instance, fmi3FMUState, uint8_t *, size_t);
    typedef fmi3Status (*Deser)(fmi3Instance, const uint8_t *, size_t, fmi3FMUState *);
    typedef fmi3Status (*Vec)(fmi3Instance, double *, size_t);
    typedef fmi3Status (*SetVec)(fmi3Instance, const double *, size_t);
    typedef fmi3Status (*SetTime)(fmi3Instance, double);
    typedef fmi3Status (*NStates)(fmi3Instance, size_t *);
    typedef void (*Free)(fmi3Instance);
    LOAD(InstCS, fmi3InstantiateCoSimulation);
    LOAD(InstME, fmi3InstantiateModelExchange);
    LOAD(EnterInit, fmi3EnterInitializationMode);
    LOAD(Mode, fmi3ExitInitializationMode);
    LOAD(Mode, fmi3EnterConfigurationMode);
    LOAD(Mode, fmi3ExitConfigurationMode);
    LOAD(Mode, fmi3EnterContinuousTimeMode);
    LOAD(Mode, fmi3Terminate);
    LOAD(Mode, fmi3Reset);
    LOAD(DoStep, fmi3DoStep);
    LOAD(GetF64, fmi3GetFloat64);
    LOAD(SetF64, fmi3SetFloat64);
    LOAD(SetU64, fmi3SetUInt64);
    LOAD(GetState, fmi3GetFMUState);
    LOAD(SetState, fmi3SetFMUState);
    LOAD(GetState, fmi3FreeFMUState);
    LOAD(Size, fmi3SerializedFMUStateSize);
    LOAD(Ser, fmi3SerializeFMUState);
    LOAD(Deser, fmi3DeserializeFMUState);
    LOAD(Vec, fmi3GetContinuousStateDerivatives);
    LOAD(Vec, fmi3GetContinuousStates);
    LOAD(SetVec, fmi3SetContinuousStates);
    LOAD(SetTime, fmi3SetTime);
    LOAD(NStates, fmi3GetNumberOfContinuousStates);
    LOAD(Free, fmi3FreeInstance);

    uint64_t strips = 7;
    double *arr = malloc(sizeof *arr * strips * 8);
    for (int run = 0; run < 2; run++) {
        fmi3Instance c = fmi3InstantiateCoSimulation("s3", token, NULL, false, true, false, false,
                                                     NULL, 0, NULL, log_message, NULL);
        if (!c) return 3;
        if (structural >= 0) {
            fmi3ValueReference vs = (fmi3ValueReference)structural;
            EXPECT(fmi3EnterConfigurationMode(c), 0);
            EXPECT(fmi3SetUInt64(c, &vs, 1, &strips, 1), 0);
            EXPECT(fmi3ExitConfigurationMode(c), 0);
        } else {
            EXPECT(fmi3EnterConfigurationMode(c), 3); /* nothing to configure */
            EXPECT(fmi3Reset(c), 0);
        }
        EXPECT(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), 0);
        EXPECT(fmi3ExitInitializationMode(c), 0);
        fmi3FMUState st = NULL;
        double t = 0.0;
        for (int k = 0; k < 200; k++) {
            bool e, s, r;
            double last;
            EXPECT(fmi3SetFloat64(c, &vr_in, 1, &u0, 1), 0);
            EXPECT(fmi3DoStep(c, t, 1e-3, true, &e, &s, &r, &last), 0);
            t += 1e-3;
            EXPECT(fmi3GetFloat64(c, outs, (size_t)n_out, vals, (size_t)n_out), 0);
            if (n_arrays > 0)
                EXPECT(fmi3GetFloat64(c, arrays, (size_t)n_arrays, arr, strips * (size_t)n_arrays), 0);
            if (k == 100) EXPECT(fmi3GetFMUState(c, &st), 0);
        }
        size_t size = 0;
        EXPECT(fmi3SerializedFMUStateSize(c, st, &size), 0);
        uint8_t *blob = malloc(size);
        EXPECT(fmi3SerializeFMUState(c, st, blob, size), 0);
        fmi3FMUState st2 = NULL;
        EXPECT(fmi3DeserializeFMUState(c, blob, size, &st2), 0);
        blob[size / 2] ^= 1;
        fmi3FMUState bad = NULL;
        EXPECT(fmi3DeserializeFMUState(c, blob, size, &bad), 3);
        free(blob);
        EXPECT(fmi3SetFMUState(c, st2), 0);
        EXPECT(fmi3FreeFMUState(c, &st2), 0);
        EXPECT(fmi3FreeFMUState(c, &st), 0);
        {
            bool e, s, r;
            double last;
            EXPECT(fmi3DoStep(c, 0.101, -1.0, true, &e, &s, &r, &last), 3); /* -> Terminated */
            EXPECT(fmi3GetFloat64(c, outs, 1, vals, 1), 0);              /* getters remain */
        }
        EXPECT(fmi3Reset(c), 0);
        fmi3FreeInstance(c);
    }

    fmi3Instance m = fmi3InstantiateModelExchange("m3", token, NULL, false, true, NULL, log_message);
    if (!m) return 3;
    EXPECT(fmi3EnterInitializationMode(m, false, 0.0, 0.0, false, 0.0), 0);
    EXPECT(fmi3ExitInitializationMode(m), 0);
    /* In Event Mode: FMI 3.0 lists fmi3GetNumberOfContinuousStates in Instantiated and Event
       Mode only (sections 2.3.2 and 2.3.5). */
    size_t nx = 0;
    EXPECT(fmi3GetNumberOfContinuousStates(m, &nx), 0);
    EXPECT(fmi3EnterContinuousTimeMode(m), 0);
    double *x = malloc(sizeof *x * (nx ? nx : 1)), *dx = malloc(sizeof *dx * (nx ? nx : 1));
    EXPECT(fmi3GetContinuousStates(m, x, nx), 0);
    for (int k = 0; k < 50; k++) {
        EXPECT(fmi3SetTime(m, 1e-3 * k), 0);
        EXPECT(fmi3SetContinuousStates(m, x, nx), 0);
        EXPECT(fmi3GetContinuousStateDerivatives(m, dx, nx), 0);
        for (size_t i = 0; i < nx; i++) x[i] += 1e-3 * dx[i];
    }
    EXPECT(fmi3Terminate(m), 0);
    fmi3FreeInstance(m);
    free(x);
    free(dx);

    for (int k = 0; k < 50; k++) {
        fmi3Instance c = fmi3InstantiateCoSimulation("churn", token, NULL, false, false, false,
                                                     false, NULL, 0, NULL, NULL, NULL);
        if (!c) return 3;
        fmi3FreeInstance(c);
    }
    free(arr);
    free(outs);
    free(vals);
    lib_close(lib);
    printf("FMI 3.0 session: ok\n");
    return 0;
}
