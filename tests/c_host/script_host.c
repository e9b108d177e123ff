/* A scripted FMI host for comparing platforms (tests/test_platforms.py): it loads an FMU's
 * shared library, runs the commands of a script on one instance through the FMI 2.0 or the
 * FMI 3.0 functions (the instantiate command says which) and prints every status, every value
 * and every logged message. Doubles go in and out as the 16 hex digits of their bits, so the
 * C library's number parsing and printing never enter: the same script gives the same text on
 * every platform exactly when the FMU computed the same doubles.
 *
 *   script_host LIBRARY... SCRIPT
 *
 * The script has one command per line (blank lines and lines starting with '#' skipped). The
 * commands act on the current slot (slot 0 at first, with the first library):
 *   use K                        makes slot K, with the K-th library, the current one
 *   link A VR_A B VR_B           cosim sets input VR_B of slot B to output VR_A of slot A
 *   cosim N T0 H                 N Jacobi steps of every slot's instance, the links printed
 *   i2 cs|me NAME GUID           fmi2Instantiate (loggingOn, resource location file:///)
 *   i3 cs|me NAME TOKEN          fmi3InstantiateCoSimulation / ...ModelExchange
 *   logging 0|1                  fmi2SetDebugLogging / fmi3SetDebugLogging, no categories
 *   init TOL START STOP          2.0: fmi2SetupExperiment, fmi2EnterInitializationMode;
 *                                3.0: fmi3EnterInitializationMode (TOL, STOP '-': undefined)
 *   exit_init | terminate | reset | free
 *   config | exit_config         fmi3EnterConfigurationMode / fmi3ExitConfigurationMode
 *   set_real VR X                fmi2SetReal / fmi3SetFloat64 of one value
 *   set_int VR N | set_bool VR 0|1 | set_u64 VR N
 *   get_real VR...               fmi2GetReal / fmi3GetFloat64, the values printed
 *   get_int VR... | get_bool VR... | get_u64 VR...
 *   get_array VR N               fmi3GetFloat64 of one array variable of N elements
 *   step T H                     fmi2DoStep / fmi3DoStep
 *   steps N T0 H VR...           N steps from T0 (t = T0 + k H), VR... read after each
 *   time T | states N X... | get_states N | derivs N | indicators N
 *   event | cont | discrete | completed   the model-exchange mode changes and updates
 *   get_state | set_state | free_state | serialize | deserialize
 * Numbers: X and T, H, TOL as 16 hex digits of the double's bits; VR and N decimal.
 * Output: one line per command, "<command> <status> [values...]", and "log <status>
 * <category> <message>" for each message. Exit status 0 unless the script itself is bad. */
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "load.h"

typedef void *Inst;
typedef void *State;
typedef uint32_t VR;

typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} Fmi2Callbacks;

/* One FMU instance and what the host keeps of it; the script's `use K` picks slot K, whose
 * library is the command line's K-th. */
typedef struct {
    void *lib;
    int standard; /* 2 or 3 */
    Inst inst;
    State state;
    char *blob;
    size_t blob_size;
} Slot;
#define SLOTS 4
static Slot slots[SLOTS];
static int nslots;
static Slot *cur = &slots[0];
/* The connections of `cosim`: output (slot, vr) to input (slot, vr). */
static struct {
    int from, to;
    VR from_vr, to_vr;
} links[16];
static int nlinks;

static void *sym(const char *n) {
    void *p = lib_sym(cur->lib, n);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", n);
        exit(2);
    }
    return p;
}

static void print_hex(uint64_t u) {
    static const char digits[] = "0123456789abcdef";
    char s[17];
    for (int i = 15; i >= 0; i--) {
        s[i] = digits[u & 15];
        u >>= 4;
    }
    s[16] = 0;
    printf(" %s", s);
}
static void print_double(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    print_hex(u);
}
static double parse_double(const char *s) {
    if (!s || strlen(s) != 16) {
        fprintf(stderr, "bad double '%s' (16 hex digits)\n", s ? s : "");
        exit(2);
    }
    uint64_t u = 0;
    for (int i = 0; i < 16; i++) {
        char c = s[i];
        int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0) {
            fprintf(stderr, "bad double '%s'\n", s);
            exit(2);
        }
        u = u << 4 | (uint64_t)d;
    }
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* The messages of the current command, printed after its line, each on one line (newlines
 * shown as spaces). */
static char messages[1 << 16];
static size_t messages_len;
static void print_message(int status, const char *category, const char *msg) {
    char line[4200];
    int n = snprintf(line, sizeof line, "log %d %s %s\n", status, category ? category : "-",
                     msg ? msg : "");
    if (n < 0) return;
    if ((size_t)n >= sizeof line) n = (int)sizeof line - 1;
    for (int i = 0; i < n - 1; i++)
        if (line[i] == '\n' || line[i] == '\r') line[i] = ' ';
    if (messages_len + (size_t)n < sizeof messages) {
        memcpy(messages + messages_len, line, (size_t)n);
        messages_len += (size_t)n;
    }
}
static void flush_messages(void) {
    fwrite(messages, 1, messages_len, stdout);
    messages_len = 0;
}
static void logger2(void *env, const char *name, int status, const char *category, const char *fmt,
                    ...) {
    char buf[4096];
    va_list ap;
    (void)env;
    (void)name;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    print_message(status, category, buf);
}
static void logger3(void *env, int status, const char *category, const char *msg) {
    (void)env;
    print_message(status, category, msg);
}

/* Tokens of the current line. */
static char *tok[4096];
static int ntok;
static VR vr_at(int i) {
    if (i >= ntok) {
        fprintf(stderr, "missing argument %d\n", i);
        exit(2);
    }
    return (VR)strtoul(tok[i], 0, 10);
}
static double x_at(int i) {
    if (i >= ntok) {
        fprintf(stderr, "missing argument %d\n", i);
        exit(2);
    }
    return parse_double(tok[i]);
}

typedef int (*Fn1)(Inst);
static int call1(const char *f2, const char *f3) {
    const char *f = cur->standard == 2 ? f2 : f3;
    if (!f) {
        fprintf(stderr, "the command has no FMI %d.0 function\n", cur->standard);
        exit(2);
    }
    return ((Fn1)sym(f))(cur->inst);
}

static void get_reals(const VR *vrs, size_t n) {
    double v[4096];
    int s;
    if (cur->standard == 2)
        s = ((int (*)(Inst, const VR *, size_t, double *))sym("fmi2GetReal"))(cur->inst, vrs, n, v);
    else
        s = ((int (*)(Inst, const VR *, size_t, double *, size_t))sym("fmi3GetFloat64"))(cur->inst, vrs,
                                                                                        n, v, n);
    printf(" %d", s);
    if (s <= 1)
        for (size_t i = 0; i < n; i++) print_double(v[i]);
}

static int do_step(double t, double h) {
    if (cur->standard == 2)
        return ((int (*)(Inst, double, double, int))sym("fmi2DoStep"))(cur->inst, t, h, 1);
    bool event = false, terminate = false, early = false;
    double last = 0;
    int s = ((int (*)(Inst, double, double, bool, bool *, bool *, bool *, double *))sym(
        "fmi3DoStep"))(cur->inst, t, h, true, &event, &terminate, &early, &last);
    if (s <= 2) {
        printf(" %d %d %d", event, terminate, early);
        print_double(last);
    }
    return s;
}

static void run(const char *cmd) {
    if (!strcmp(cmd, "use")) {
        int k = atoi(tok[1]);
        if (k < 0 || k >= nslots) {
            fprintf(stderr, "no library %d\n", k);
            exit(2);
        }
        cur = &slots[k];
        printf(" %d", k);
    } else if (!strcmp(cmd, "link")) {
        if (nlinks == 16) exit(2);
        links[nlinks].from = atoi(tok[1]);
        links[nlinks].from_vr = vr_at(2);
        links[nlinks].to = atoi(tok[3]);
        links[nlinks].to_vr = vr_at(4);
        if (links[nlinks].from >= nslots || links[nlinks].to >= nslots) exit(2);
        nlinks++;
    } else if (!strcmp(cmd, "cosim")) {
        /* N communication steps of every slot's instance: the links' outputs read and set
         * as inputs (Jacobi), then each instance steps; the linked values printed. */
        int n = atoi(tok[1]);
        double t0 = x_at(2), h = x_at(3);
        Slot *keep = cur;
        for (int k = 0; k < n; k++) {
            printf("\nstep %d", k);
            double v[16];
            int bad = 0;
            for (int l = 0; l < nlinks; l++) {
                cur = &slots[links[l].from];
                int s = cur->standard == 2
                            ? ((int (*)(Inst, const VR *, size_t, double *))sym("fmi2GetReal"))(
                                  cur->inst, &links[l].from_vr, 1, &v[l])
                            : ((int (*)(Inst, const VR *, size_t, double *, size_t))sym(
                                  "fmi3GetFloat64"))(cur->inst, &links[l].from_vr, 1, &v[l], 1);
                bad |= s > 1;
                print_double(v[l]);
            }
            for (int l = 0; l < nlinks && !bad; l++) {
                cur = &slots[links[l].to];
                int s = cur->standard == 2
                            ? ((int (*)(Inst, const VR *, size_t, const double *))sym(
                                  "fmi2SetReal"))(cur->inst, &links[l].to_vr, 1, &v[l])
                            : ((int (*)(Inst, const VR *, size_t, const double *, size_t))sym(
                                  "fmi3SetFloat64"))(cur->inst, &links[l].to_vr, 1, &v[l], 1);
                bad |= s > 1;
            }
            for (int j = 0; j < nslots && !bad; j++) {
                cur = &slots[j];
                if (!cur->inst) continue;
                int s = do_step(t0 + k * h, h);
                printf(" %d", s);
                bad |= s > 1;
            }
            if (messages_len) {
                printf("\n");
                flush_messages();
                printf("cosim");
            }
            if (bad) break;
        }
        cur = keep;
    } else if (!strcmp(cmd, "i2")) {
        static Fmi2Callbacks cb;
        cb.logger = logger2;
        cb.allocateMemory = calloc;
        cb.freeMemory = free;
        cur->standard = 2;
        cur->inst = ((Inst(*)(const char *, int, const char *, const char *, const Fmi2Callbacks *, int,
                         int))sym("fmi2Instantiate"))(tok[2], strcmp(tok[1], "me") ? 1 : 0, tok[3],
                                                      "file:///", &cb, 0, 1);
        printf(" %s", cur->inst ? "instance" : "null");
    } else if (!strcmp(cmd, "i3")) {
        cur->standard = 3;
        if (strcmp(tok[1], "me"))
            cur->inst = ((Inst(*)(const char *, const char *, const char *, bool, bool, bool, bool,
                             const VR *, size_t, void *, void *, void *))sym(
                "fmi3InstantiateCoSimulation"))(tok[2], tok[3], "file:///", false, true, false,
                                                false, 0, 0, 0, (void *)logger3, 0);
        else
            cur->inst = ((Inst(*)(const char *, const char *, const char *, bool, bool, void *,
                             void *))sym("fmi3InstantiateModelExchange"))(
                tok[2], tok[3], "file:///", false, true, 0, (void *)logger3);
        printf(" %s", cur->inst ? "instance" : "null");
    } else if (!strcmp(cmd, "logging")) {
        int on = atoi(tok[1]);
        if (cur->standard == 2)
            printf(" %d", ((int (*)(Inst, int, size_t, const char *const *))sym(
                              "fmi2SetDebugLogging"))(cur->inst, on, 0, 0));
        else
            printf(" %d", ((int (*)(Inst, bool, size_t, const char *const *))sym(
                              "fmi3SetDebugLogging"))(cur->inst, on != 0, 0, 0));
    } else if (!strcmp(cmd, "init")) {
        bool tol_defined = strcmp(tok[1], "-") != 0;
        double tol = tol_defined ? x_at(1) : 0, t0 = x_at(2);
        bool stop_defined = strcmp(tok[3], "-") != 0;
        double t1 = stop_defined ? x_at(3) : 0;
        if (cur->standard == 2) {
            int s = ((int (*)(Inst, int, double, double, int, double))sym("fmi2SetupExperiment"))(
                cur->inst, tol_defined, tol, t0, stop_defined, t1);
            printf(" %d", s);
            printf(" %d", call1("fmi2EnterInitializationMode", 0));
        } else {
            printf(" %d", ((int (*)(Inst, bool, double, double, bool, double))sym(
                              "fmi3EnterInitializationMode"))(cur->inst, tol_defined, tol, t0,
                                                             stop_defined, t1));
        }
    } else if (!strcmp(cmd, "exit_init")) {
        printf(" %d", call1("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"));
    } else if (!strcmp(cmd, "terminate")) {
        printf(" %d", call1("fmi2Terminate", "fmi3Terminate"));
    } else if (!strcmp(cmd, "reset")) {
        printf(" %d", call1("fmi2Reset", "fmi3Reset"));
    } else if (!strcmp(cmd, "free")) {
        ((void (*)(Inst))sym(cur->standard == 2 ? "fmi2FreeInstance" : "fmi3FreeInstance"))(cur->inst);
        cur->inst = 0;
    } else if (!strcmp(cmd, "config")) {
        printf(" %d", call1(0, "fmi3EnterConfigurationMode"));
    } else if (!strcmp(cmd, "exit_config")) {
        printf(" %d", call1(0, "fmi3ExitConfigurationMode"));
    } else if (!strcmp(cmd, "set_real")) {
        VR vr = vr_at(1);
        double x = x_at(2);
        if (cur->standard == 2)
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const double *))sym("fmi2SetReal"))(
                              cur->inst, &vr, 1, &x));
        else
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const double *, size_t))sym(
                              "fmi3SetFloat64"))(cur->inst, &vr, 1, &x, 1));
    } else if (!strcmp(cmd, "set_int")) {
        VR vr = vr_at(1);
        int v = atoi(tok[2]);
        if (cur->standard == 2)
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const int *))sym("fmi2SetInteger"))(
                              cur->inst, &vr, 1, &v));
        else
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const int32_t *, size_t))sym(
                              "fmi3SetInt32"))(cur->inst, &vr, 1, &v, 1));
    } else if (!strcmp(cmd, "set_bool")) {
        VR vr = vr_at(1);
        int v = atoi(tok[2]);
        if (cur->standard == 2) {
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const int *))sym("fmi2SetBoolean"))(
                              cur->inst, &vr, 1, &v));
        } else {
            bool b = v != 0;
            printf(" %d", ((int (*)(Inst, const VR *, size_t, const bool *, size_t))sym(
                              "fmi3SetBoolean"))(cur->inst, &vr, 1, &b, 1));
        }
    } else if (!strcmp(cmd, "set_u64")) {
        VR vr = vr_at(1);
        uint64_t v = strtoull(tok[2], 0, 10);
        printf(" %d", ((int (*)(Inst, const VR *, size_t, const uint64_t *, size_t))sym(
                          "fmi3SetUInt64"))(cur->inst, &vr, 1, &v, 1));
    } else if (!strcmp(cmd, "get_real")) {
        VR vrs[4096];
        for (int i = 1; i < ntok; i++) vrs[i - 1] = vr_at(i);
        get_reals(vrs, (size_t)(ntok - 1));
    } else if (!strcmp(cmd, "get_int") || !strcmp(cmd, "get_bool") || !strcmp(cmd, "get_u64")) {
        VR vrs[4096];
        size_t n = (size_t)(ntok - 1);
        for (int i = 1; i < ntok; i++) vrs[i - 1] = vr_at(i);
        int s;
        long long out[4096];
        if (!strcmp(cmd, "get_u64")) {
            uint64_t v[4096];
            s = ((int (*)(Inst, const VR *, size_t, uint64_t *, size_t))sym("fmi3GetUInt64"))(
                cur->inst, vrs, n, v, n);
            for (size_t i = 0; i < n; i++) out[i] = (long long)v[i];
        } else if (cur->standard == 2) {
            int v[4096];
            s = ((int (*)(Inst, const VR *, size_t, int *))sym(
                strcmp(cmd, "get_int") ? "fmi2GetBoolean" : "fmi2GetInteger"))(cur->inst, vrs, n, v);
            for (size_t i = 0; i < n; i++) out[i] = v[i];
        } else if (!strcmp(cmd, "get_int")) {
            int32_t v[4096];
            s = ((int (*)(Inst, const VR *, size_t, int32_t *, size_t))sym("fmi3GetInt32"))(
                cur->inst, vrs, n, v, n);
            for (size_t i = 0; i < n; i++) out[i] = v[i];
        } else {
            bool v[4096];
            s = ((int (*)(Inst, const VR *, size_t, bool *, size_t))sym("fmi3GetBoolean"))(
                cur->inst, vrs, n, v, n);
            for (size_t i = 0; i < n; i++) out[i] = v[i];
        }
        printf(" %d", s);
        if (s <= 1)
            for (size_t i = 0; i < n; i++) printf(" %lld", out[i]);
    } else if (!strcmp(cmd, "get_array")) {
        VR vr = vr_at(1);
        size_t n = (size_t)atoi(tok[2]);
        double v[4096];
        if (n > 4096) n = 4096;
        int s = ((int (*)(Inst, const VR *, size_t, double *, size_t))sym("fmi3GetFloat64"))(
            cur->inst, &vr, 1, v, n);
        printf(" %d", s);
        if (s <= 1)
            for (size_t i = 0; i < n; i++) print_double(v[i]);
    } else if (!strcmp(cmd, "step")) {
        printf(" %d", do_step(x_at(1), x_at(2)));
    } else if (!strcmp(cmd, "steps")) {
        int n = atoi(tok[1]);
        double t0 = x_at(2), h = x_at(3);
        VR vrs[4096];
        size_t nv = (size_t)(ntok - 4);
        for (int i = 4; i < ntok; i++) vrs[i - 4] = vr_at(i);
        for (int k = 0; k < n; k++) {
            printf("\nstep %d", k);
            int s = do_step(t0 + k * h, h);
            printf(" %d", s);
            if (s <= 1) get_reals(vrs, nv);
            if (messages_len) {
                printf("\n");
                flush_messages();
                printf("steps");
            }
            if (s > 1) break;
        }
    } else if (!strcmp(cmd, "time")) {
        printf(" %d", ((int (*)(Inst, double))sym(cur->standard == 2 ? "fmi2SetTime" : "fmi3SetTime"))(
                          cur->inst, x_at(1)));
    } else if (!strcmp(cmd, "states")) {
        size_t n = (size_t)atoi(tok[1]);
        double x[64];
        for (size_t i = 0; i < n && i < 64; i++) x[i] = x_at(2 + (int)i);
        printf(" %d", ((int (*)(Inst, const double *, size_t))sym(
                          cur->standard == 2 ? "fmi2SetContinuousStates" : "fmi3SetContinuousStates"))(
                          cur->inst, x, n));
    } else if (!strcmp(cmd, "get_states") || !strcmp(cmd, "derivs") ||
               !strcmp(cmd, "indicators")) {
        size_t n = (size_t)atoi(tok[1]);
        double x[64];
        if (n > 64) n = 64;
        const char *f = !strcmp(cmd, "get_states")
                            ? (cur->standard == 2 ? "fmi2GetContinuousStates" : "fmi3GetContinuousStates")
                        : !strcmp(cmd, "derivs")
                            ? (cur->standard == 2 ? "fmi2GetDerivatives"
                                             : "fmi3GetContinuousStateDerivatives")
                            : (cur->standard == 2 ? "fmi2GetEventIndicators" : "fmi3GetEventIndicators");
        int s = ((int (*)(Inst, double *, size_t))sym(f))(cur->inst, x, n);
        printf(" %d", s);
        if (s <= 1)
            for (size_t i = 0; i < n; i++) print_double(x[i]);
    } else if (!strcmp(cmd, "event")) {
        printf(" %d", call1("fmi2EnterEventMode", "fmi3EnterEventMode"));
    } else if (!strcmp(cmd, "cont")) {
        printf(" %d", call1("fmi2EnterContinuousTimeMode", "fmi3EnterContinuousTimeMode"));
    } else if (!strcmp(cmd, "discrete")) {
        if (cur->standard == 2) {
            struct {
                int newDiscreteStatesNeeded, terminateSimulation, nominalsChanged, valuesChanged,
                    nextEventTimeDefined;
                double nextEventTime;
            } info;
            int s = ((int (*)(Inst, void *))sym("fmi2NewDiscreteStates"))(cur->inst, &info);
            printf(" %d %d %d", s, info.newDiscreteStatesNeeded, info.nextEventTimeDefined);
        } else {
            bool a = 0, b = 0, c = 0, d = 0, e = 0;
            double t = 0;
            int s = ((int (*)(Inst, bool *, bool *, bool *, bool *, bool *, double *))sym(
                "fmi3UpdateDiscreteStates"))(cur->inst, &a, &b, &c, &d, &e, &t);
            printf(" %d %d %d", s, a, e);
        }
    } else if (!strcmp(cmd, "completed")) {
        if (cur->standard == 2) {
            int enter = 0, term = 0;
            int s = ((int (*)(Inst, int, int *, int *))sym("fmi2CompletedIntegratorStep"))(
                cur->inst, 1, &enter, &term);
            printf(" %d %d %d", s, enter, term);
        } else {
            bool enter = 0, term = 0;
            int s = ((int (*)(Inst, bool, bool *, bool *))sym("fmi3CompletedIntegratorStep"))(
                cur->inst, true, &enter, &term);
            printf(" %d %d %d", s, enter, term);
        }
    } else if (!strcmp(cmd, "get_state")) {
        printf(" %d", ((int (*)(Inst, State *))sym(cur->standard == 2 ? "fmi2GetFMUstate"
                                                                 : "fmi3GetFMUState"))(cur->inst, &cur->state));
    } else if (!strcmp(cmd, "set_state")) {
        printf(" %d", ((int (*)(Inst, State))sym(cur->standard == 2 ? "fmi2SetFMUstate"
                                                               : "fmi3SetFMUState"))(cur->inst, cur->state));
    } else if (!strcmp(cmd, "free_state")) {
        printf(" %d", ((int (*)(Inst, State *))sym(cur->standard == 2 ? "fmi2FreeFMUstate"
                                                                 : "fmi3FreeFMUState"))(cur->inst, &cur->state));
    } else if (!strcmp(cmd, "serialize")) {
        size_t n = 0;
        int s = ((int (*)(Inst, State, size_t *))sym(cur->standard == 2 ? "fmi2SerializedFMUstateSize"
                                                                   : "fmi3SerializedFMUStateSize"))(
            cur->inst, cur->state, &n);
        printf(" %d", s);
        if (s > 1) return;
        free(cur->blob);
        cur->blob = calloc(n ? n : 1, 1);
        cur->blob_size = n;
        s = ((int (*)(Inst, State, char *, size_t))sym(cur->standard == 2 ? "fmi2SerializeFMUstate"
                                                                     : "fmi3SerializeFMUState"))(
            cur->inst, cur->state, cur->blob, n);
        /* The cur->blob itself: its size and FNV-1a hash (the bytes must agree across platforms). */
        uint64_t h = 1469598103934665603ull;
        for (size_t i = 0; i < n; i++) h = (h ^ (unsigned char)cur->blob[i]) * 1099511628211ull;
        printf(" %d %lu", s, (unsigned long)n);
        print_hex(h);
    } else if (!strcmp(cmd, "deserialize")) {
        printf(" %d", ((int (*)(Inst, const char *, size_t, State *))sym(
                          cur->standard == 2 ? "fmi2DeSerializeFMUstate" : "fmi3DeserializeFMUState"))(
                          cur->inst, cur->blob, cur->blob_size, &cur->state));
    } else {
        fprintf(stderr, "unknown command '%s'\n", cmd);
        exit(2);
    }
}

int main(int argc, char **argv) {
    if (argc < 3 || argc > 2 + SLOTS) {
        fprintf(stderr, "usage: %s LIBRARY... SCRIPT (at most %d libraries)\n", argv[0], SLOTS);
        return 2;
    }
    nslots = argc - 2;
    for (int k = 0; k < nslots; k++) {
        slots[k].lib = lib_open(argv[1 + k]);
        if (!slots[k].lib) {
            fprintf(stderr, "%s: %s\n", argv[1 + k], lib_error());
            return 2;
        }
    }
    FILE *f = fopen(argv[argc - 1], "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", argv[argc - 1]);
        return 2;
    }
    static char line[1 << 16];
    while (fgets(line, sizeof line, f)) {
        ntok = 0;
        for (char *t = strtok(line, " \t\r\n"); t && ntok < 4096; t = strtok(0, " \t\r\n"))
            tok[ntok++] = t;
        if (ntok == 0 || tok[0][0] == '#') continue;
        printf("%s", tok[0]);
        run(tok[0]);
        printf("\n");
        flush_messages();
        fflush(stdout);
    }
    fclose(f);
    for (int k = 0; k < nslots; k++) {
        free(slots[k].blob);
        lib_close(slots[k].lib);
    }
    return 0;
}
