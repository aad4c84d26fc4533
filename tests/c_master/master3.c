/* A small FMI 3.0 Co-Simulation master in C, run under valgrind by tests/fmu3.rs (the FMI 3
 * counterpart of master.c): it loads the FMU's shared library with dlopen and, through the
 * raw fmi3 functions, steps GearPump and DeliveryLine, gets a scalar and (pump) the chamber
 * pressure array pG, a UInt64 count, a Boolean and a String, takes, restores, serializes and
 * deserializes states (the continuation from a restored state must equal the first one bit
 * for bit), makes the misuse calls of the FMI 3.0 state machine (out of order, wrong number
 * of values, NULL pointers: each must return fmi3Error and log a line), and frees everything
 * but one state per instance, which fmi3FreeInstance must free. Any other status where one
 * is due ends it with exit code 1.
 *
 * usage: master3 LIBRARY PUMP_TOKEN PUMP_RESOURCES LINE_TOKEN OUT_VR ARRAY_VR ARRAY_SIZE
 *                COUNT_VR BOOL_VR STRING_VR TABLE_STEP_VR LINE_OUT_VR */
#include "library.h"
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *I;
typedef void *S;
typedef uint32_t VR;
enum { OK = 0, WARNING = 1, DISCARD = 2, ERROR = 3, FATAL = 4 };

static int logged; /* messages of status Error seen since the last reset */

static void log_message(void *env, int status, const char *category, const char *message) {
    fprintf(stderr, "[%s status %d %s] %s\n", (const char *)env, status, category, message);
    if (status == ERROR) logged++;
}

#define EXPECT(want, call)                                                            \
    do {                                                                              \
        int st_ = (call);                                                             \
        if (st_ != (want)) {                                                          \
            fprintf(stderr, "%s:%d: %s returned %d, not %d\n", __FILE__, __LINE__, #call, \
                    st_, (want));                                                     \
            exit(1);                                                                  \
        }                                                                             \
    } while (0)
#define CHECK(call) EXPECT(OK, call)
/* A misuse call: fmi3Error and at least one logged line. */
#define REFUSED(call)                                                                 \
    do {                                                                              \
        logged = 0;                                                                   \
        EXPECT(ERROR, call);                                                          \
        if (logged == 0) {                                                            \
            fprintf(stderr, "%s:%d: %s logged nothing\n", __FILE__, __LINE__, #call);  \
            exit(1);                                                                  \
        }                                                                             \
    } while (0)

typedef I (*Instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                         const VR *, size_t, void *,
                         void (*)(void *, int, const char *, const char *), void *);
typedef int (*EnterInit)(I, bool, double, double, bool, double);
typedef int (*Fn)(I);
typedef int (*DoStep)(I, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*GetF64)(I, const VR *, size_t, double *, size_t);
typedef int (*SetF64)(I, const VR *, size_t, const double *, size_t);
typedef int (*GetU64)(I, const VR *, size_t, uint64_t *, size_t);
typedef int (*GetBool)(I, const VR *, size_t, bool *, size_t);
typedef int (*GetStr)(I, const VR *, size_t, const char **, size_t);
typedef int (*GetState)(I, S *);
typedef int (*SetState)(I, S);
typedef int (*SizeState)(I, S, size_t *);
typedef int (*Serialize)(I, S, unsigned char *, size_t);
typedef int (*Deserialize)(I, const unsigned char *, size_t, S *);
typedef void (*FreeInstance)(I);

#define MAXN 64

/* The values read after each step: the scalar output and the array (if any). */
static void read_out(GetF64 get, I c, VR out, VR array, size_t n, double *v) {
    CHECK(get(c, &out, 1, v, 1));
    if (n) CHECK(get(c, &array, 1, v + 1, n));
}

static void run(const char *name, const char *token, const char *resources, VR out, VR array,
                size_t n, VR count, VR flag, VR text, VR table_step, double h) {
    Instantiate instantiate = (Instantiate)sym("fmi3InstantiateCoSimulation");
    EnterInit enter = (EnterInit)sym("fmi3EnterInitializationMode");
    Fn exit_init = (Fn)sym("fmi3ExitInitializationMode");
    Fn terminate = (Fn)sym("fmi3Terminate");
    Fn enter_step_mode = (Fn)sym("fmi3EnterStepMode");
    DoStep step = (DoStep)sym("fmi3DoStep");
    GetF64 get = (GetF64)sym("fmi3GetFloat64");
    SetF64 set = (SetF64)sym("fmi3SetFloat64");
    GetU64 get_u64 = (GetU64)sym("fmi3GetUInt64");
    GetBool get_bool = (GetBool)sym("fmi3GetBoolean");
    GetStr get_str = (GetStr)sym("fmi3GetString");
    GetState get_state = (GetState)sym("fmi3GetFMUState");
    SetState set_state = (SetState)sym("fmi3SetFMUState");
    GetState free_state = (GetState)sym("fmi3FreeFMUState");
    SizeState size_state = (SizeState)sym("fmi3SerializedFMUStateSize");
    Serialize serialize = (Serialize)sym("fmi3SerializeFMUState");
    Deserialize deserialize = (Deserialize)sym("fmi3DeserializeFMUState");
    FreeInstance free_instance = (FreeInstance)sym("fmi3FreeInstance");

    I c = instantiate(name, token, resources, false, false, false, false, NULL, 0,
                      (void *)name, log_message, NULL);
    if (!c) {
        fprintf(stderr, "%s: fmi3InstantiateCoSimulation returned NULL\n", name);
        exit(1);
    }
    double v[MAXN + 1], first[MAXN + 1], again[MAXN + 1];
    /* Out of order: a get and a step before initialisation. */
    bool event = true, stop = true, early = true;
    double reached = -1.0;
    REFUSED(get(c, &out, 1, v, 1));
    REFUSED(step(c, 0.0, h, true, &event, &stop, &early, &reached));
    if (table_step) {
        /* A coarse table (2 deg) keeps the run short under valgrind. */
        double dphi = 2.0 * 3.14159265358979 / 180.0;
        CHECK(set(c, &table_step, 1, &dphi, 1));
    }
    CHECK(enter(c, false, 0.0, 0.0, true, 1.0));
    CHECK(exit_init(c));
    REFUSED(enter(c, false, 0.0, 0.0, false, 0.0)); /* already initialised */
    REFUSED(enter_step_mode(c));                     /* no event mode */
    double t = 0.0;
    for (int k = 0; k < 5; k++, t += h) {
        CHECK(step(c, t, h, true, &event, &stop, &early, &reached));
        if (event || stop || early || reached < t + h - 1e-12 || reached > t + h + 1e-12) {
            fprintf(stderr, "%s: doStep outputs %d %d %d %.17g at t = %.17g\n", name, event,
                    stop, early, reached, t + h);
            exit(1);
        }
    }
    /* Misuse of the get/set calls. */
    REFUSED(get(c, &out, 1, v, 2));                   /* nValues too large */
    if (n) REFUSED(get(c, &array, 1, v, n - 1));      /* an array, too few values */
    REFUSED(get(c, &out, 1, NULL, 1));                /* values NULL */
    REFUSED(get(c, NULL, 1, v, 1));                   /* valueReferences NULL */
    REFUSED(step(c, t, h, true, &event, &stop, &early, NULL)); /* lastSuccessfulTime NULL */
    REFUSED(set(c, &out, 1, v, 1));                   /* an output cannot be set */
    REFUSED(get_u64(c, &out, 1, (uint64_t *)v, 1));   /* a Float64 read as UInt64 */

    S saved = NULL, restored = NULL, kept = NULL;
    CHECK(get_state(c, &saved));
    double t_saved = t;
    for (int k = 0; k < 3; k++, t += h) CHECK(step(c, t, h, true, &event, &stop, &early, &reached));
    read_out(get, c, out, array, n, first);
    /* Back to the saved state in memory, the same three steps again. */
    CHECK(set_state(c, saved));
    t = t_saved;
    for (int k = 0; k < 3; k++, t += h) CHECK(step(c, t, h, true, &event, &stop, &early, &reached));
    read_out(get, c, out, array, n, again);
    if (memcmp(first, again, (n + 1) * sizeof(double)) != 0) {
        fprintf(stderr, "%s: the continuation from fmi3SetFMUState differs\n", name);
        exit(1);
    }
    /* And through bytes. */
    size_t bytes_n = 0;
    CHECK(size_state(c, saved, &bytes_n));
    unsigned char *bytes = malloc(bytes_n);
    CHECK(serialize(c, saved, bytes, bytes_n));
    REFUSED(deserialize(c, bytes, bytes_n - 1, &restored)); /* truncated */
    CHECK(deserialize(c, bytes, bytes_n, &restored));
    free(bytes);
    CHECK(set_state(c, restored));
    t = t_saved;
    for (int k = 0; k < 3; k++, t += h) CHECK(step(c, t, h, true, &event, &stop, &early, &reached));
    read_out(get, c, out, array, n, again);
    if (memcmp(first, again, (n + 1) * sizeof(double)) != 0) {
        fprintf(stderr, "%s: the continuation from the deserialized state differs\n", name);
        exit(1);
    }
    for (size_t k = 0; k <= n; k++) {
        if (!(first[k] == first[k])) {
            fprintf(stderr, "%s: value %zu is NaN\n", name, k);
            exit(1);
        }
    }
    uint64_t counted = 0;
    bool flag_value = false;
    const char *string_value = NULL;
    if (count) CHECK(get_u64(c, &count, 1, &counted, 1));
    if (flag) CHECK(get_bool(c, &flag, 1, &flag_value, 1));
    if (text) {
        CHECK(get_str(c, &text, 1, &string_value, 1));
        if (!string_value) {
            fprintf(stderr, "%s: fmi3GetString gave NULL\n", name);
            exit(1);
        }
    }
    /* The string lives until the next call of the instance: copied before more calls. */
    char string_copy[256] = "";
    if (string_value) snprintf(string_copy, sizeof string_copy, "%s", string_value);
    CHECK(get_state(c, &kept)); /* left for fmi3FreeInstance to free */
    CHECK(free_state(c, &saved));
    CHECK(free_state(c, &restored));
    CHECK(terminate(c));
    REFUSED(step(c, t, h, true, &event, &stop, &early, &reached)); /* after terminate */
    free_instance(c);
    printf("%s: output %.9g", name, first[0]);
    if (n) printf(", %s[1] %.9g", "array", first[1]);
    if (count) printf(", count %llu", (unsigned long long)counted);
    if (flag) printf(", flag %d", flag_value);
    if (text) printf(", string \"%s\"", string_copy);
    printf(", continuations equal\n");
}

int main(int argc, char **argv) {
    if (argc != 13) {
        fprintf(stderr, "usage: %s LIBRARY PUMP_TOKEN PUMP_RESOURCES LINE_TOKEN OUT_VR ARRAY_VR "
                        "ARRAY_SIZE COUNT_VR BOOL_VR STRING_VR TABLE_STEP_VR LINE_OUT_VR\n",
                argv[0]);
        return 2;
    }
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    size_t n = (size_t)atoi(argv[7]);
    if (n > MAXN) return 2;
    run("pump", argv[2], argv[3], (VR)atoi(argv[5]), (VR)atoi(argv[6]), n,
        (VR)atoi(argv[8]), (VR)atoi(argv[9]), (VR)atoi(argv[10]), (VR)atoi(argv[11]), 1e-4);
    run("line", argv[4], NULL, (VR)atoi(argv[12]), 0, 0, 0, 0, 0, 0, 1e-4);
    /* The library stays loaded until the process exits, as in a master that runs it:
       its one-time tables (the parameter list, built at first use) stay reachable from
       its statics, so that valgrind's "definitely lost" counts only what an instance or
       a state leaves behind. */
    (void)lib;
    return 0;
}
