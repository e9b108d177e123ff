/* A small FMI 2.0 host for valgrind memcheck (scripts/memcheck.sh): loads an FMU's shared
 * library, runs a co-simulation session (steps, outputs, FMU states saved, serialized and
 * restored, a refused call and the error state left by fmi2Reset), a short model-exchange
 * session and instantiate/free churn, and frees everything. Exits non-zero on any status
 * other than the one expected.
 *
 * usage: session_host LIB.so GUID INPUT_VR INPUT_VALUE OUTPUT_VR...
 * The FMI 2.0 types are declared here (they are plain C types), so no header is needed. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "load.h"

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef int fmi2Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending */
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static int messages = 0;
static void logger(void *env, const char *name, fmi2Status s, const char *cat, const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    (void)env; (void)name; (void)s; (void)cat;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    messages++;
}

static void *lib;
static void *sym(const char *n) {
    void *p = lib_sym(lib, n);
    if (!p) { fprintf(stderr, "missing symbol %s\n", n); exit(2); }
    return p;
}
static int failures = 0;
#define EXPECT(call, want) do { fmi2Status s_ = (call); if (s_ != (want)) { \
    fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, s_, want); failures++; } } while (0)

int main(int argc, char **argv) {
    if (argc < 6) { fprintf(stderr, "usage: %s LIB GUID INPUT_VR INPUT_VALUE OUTPUT_VR...\n", argv[0]); return 2; }
    lib = lib_open(argv[1]);
    if (!lib) { fprintf(stderr, "%s\n", lib_error()); return 2; }
    const char *guid = argv[2];
    fmi2ValueReference in_vr = (fmi2ValueReference)strtoul(argv[3], 0, 10);
    fmi2Real in_value = strtod(argv[4], 0);
    size_t nout = (size_t)(argc - 5);
    fmi2ValueReference *out = malloc(nout * sizeof *out);
    fmi2Real *val = malloc(nout * sizeof *val);
    for (size_t i = 0; i < nout; i++) out[i] = (fmi2ValueReference)strtoul(argv[5 + i], 0, 10);

    fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean) = sym("fmi2Instantiate");
    void (*FreeInstance)(fmi2Component) = sym("fmi2FreeInstance");
    fmi2Status (*Setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) = sym("fmi2SetupExperiment");
    fmi2Status (*Enter)(fmi2Component) = sym("fmi2EnterInitializationMode");
    fmi2Status (*Exit)(fmi2Component) = sym("fmi2ExitInitializationMode");
    fmi2Status (*Terminate)(fmi2Component) = sym("fmi2Terminate");
    fmi2Status (*Reset)(fmi2Component) = sym("fmi2Reset");
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *) = sym("fmi2GetReal");
    fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *) = sym("fmi2SetReal");
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = sym("fmi2DoStep");
    fmi2Status (*GetState)(fmi2Component, fmi2FMUstate *) = sym("fmi2GetFMUstate");
    fmi2Status (*SetState)(fmi2Component, fmi2FMUstate) = sym("fmi2SetFMUstate");
    fmi2Status (*FreeState)(fmi2Component, fmi2FMUstate *) = sym("fmi2FreeFMUstate");
    fmi2Status (*StateSize)(fmi2Component, fmi2FMUstate, size_t *) = sym("fmi2SerializedFMUstateSize");
    fmi2Status (*Serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t) = sym("fmi2SerializeFMUstate");
    fmi2Status (*DeSerialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *) = sym("fmi2DeSerializeFMUstate");
    fmi2Status (*GetStatus)(fmi2Component, int, fmi2Status *) = sym("fmi2GetStatus");
    fmi2Status (*EnterCT)(fmi2Component) = sym("fmi2EnterContinuousTimeMode");
    fmi2Status (*GetDerivatives)(fmi2Component, fmi2Real *, size_t) = sym("fmi2GetDerivatives");
    fmi2Status (*GetNx)(fmi2Component, fmi2Real *, size_t) = sym("fmi2GetContinuousStates");

    fmi2CallbackFunctions cb = { logger, calloc, free, NULL, NULL };

    /* Co-simulation session. */
    fmi2Component c = Instantiate("memcheck", 1, guid, "file:///tmp/", &cb, 0, 1);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 1; }
    EXPECT(Setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
    EXPECT(Enter(c), 0);
    EXPECT(SetReal(c, &in_vr, 1, &in_value), 0);
    EXPECT(Exit(c), 0);
    double h = 1e-3, t = 0.0;
    fmi2FMUstate saved = NULL;
    for (int k = 0; k < 200; k++) {
        EXPECT(DoStep(c, t, h, 1), 0);
        t = (k + 1) * h;
        EXPECT(GetReal(c, out, nout, val), 0);
        if (k == 99) EXPECT(GetState(c, &saved), 0);
    }
    size_t size = 0;
    EXPECT(StateSize(c, saved, &size), 0);
    fmi2Byte *blob = malloc(size);
    EXPECT(Serialize(c, saved, blob, size), 0);
    fmi2FMUstate copy = NULL;
    EXPECT(DeSerialize(c, blob, size, &copy), 0);
    blob[size / 2] ^= 1; /* damaged: refused, and the instance enters the error state */
    fmi2FMUstate bad = NULL;
    EXPECT(DeSerialize(c, blob, size, &bad), 3);
    EXPECT(DoStep(c, t, h, 1), 3); /* not allowed in Error */
    EXPECT(SetState(c, copy), 0);  /* leaves Error: back at t = 0.1 s */
    fmi2Status st = 0;
    EXPECT(GetStatus(c, 1, &st), 2); /* fmi2PendingStatus: Discard */
    for (int k = 100; k < 150; k++) EXPECT(DoStep(c, k * h, h, 1), 0);
    EXPECT(FreeState(c, &copy), 0);
    EXPECT(FreeState(c, &saved), 0);
    free(blob);
    EXPECT(SetReal(c, &in_vr, 1, &(fmi2Real){0.0 / 0.0}), 3); /* NaN input */
    EXPECT(Reset(c), 0);
    EXPECT(Enter(c), 0);
    EXPECT(Exit(c), 0);
    EXPECT(DoStep(c, 0.0, h, 1), 0);
    EXPECT(Terminate(c), 0);
    FreeInstance(c);

    /* Model exchange: a few derivative evaluations. */
    c = Instantiate("memcheck-me", 0, guid, NULL, &cb, 0, 0);
    if (!c) { fprintf(stderr, "fmi2Instantiate (ME) failed\n"); return 1; }
    EXPECT(Enter(c), 0);
    EXPECT(Exit(c), 0);
    EXPECT(EnterCT(c), 0);
    fmi2Real x[16], dx[16];
    size_t nx = 0;
    while (nx < 16 && GetNx(c, x, nx) != 0) nx++; /* finds nx; the wrong ones enter Error */
    EXPECT(Reset(c), 0);
    EXPECT(Enter(c), 0);
    EXPECT(Exit(c), 0);
    EXPECT(EnterCT(c), 0);
    for (int k = 0; k < 20; k++) EXPECT(GetDerivatives(c, dx, nx), 0);
    FreeInstance(c);

    /* Churn: instantiate and free, in every state. */
    for (int k = 0; k < 100; k++) {
        c = Instantiate("churn", 1, guid, NULL, &cb, 0, 0);
        if (k % 2) { Enter(c); Exit(c); DoStep(c, 0.0, h, 1); }
        FreeInstance(c);
    }
    FreeInstance(NULL);
    free(out);
    free(val);
    lib_close(lib);
    printf("session_host: %d failures, %d log messages, nx = %zu\n", failures, messages, nx);
    return failures != 0;
}
