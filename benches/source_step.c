/* The cost of one communication step of GearPump.fmu at fidelity = source or mean, from
 * the thinnest possible master: the FMU's library loaded with dlopen, one fmi2DoStep and
 * one fmi2GetReal of outlet.Q and shaft.tau per step, nothing else (no importer crate, no
 * logging). Prints the wall and the thread CPU time per step; the CPU time is the figure on
 * a shared machine, where the wall time counts the time the process waits for a core.
 * Run under `valgrind --tool=callgrind` it gives the instructions of each part of a step
 * (docs/source.md, "Cost").
 *
 *   cc -O2 -o /tmp/source_step benches/source_step.c -ldl
 *   gearpump fmu --fmi 2 --out /tmp/fmu && (cd /tmp/fmu && unzip -o -q GearPump.fmu -d x)
 *   gearpump source --speeds 1500 --pressures 101.12,251.12 --no-centre-check --out /tmp/tab
 *   /tmp/source_step /tmp/fmu/x/binaries/linux64/GearPump.so file:///tmp/fmu/x/resources \
 *       "$(grep -o 'guid="[^"]*"' /tmp/fmu/x/modelDescription.xml | cut -d'"' -f2)" \
 *       source /tmp/tab/source.json 1000000 1e-4
 *
 * The value references are GearPump's (its modelDescription.xml): Real inputs inlet.p 1,
 * outlet.p 2, shaft.w 3; outputs outlet.Q 10, shaft.tau 15; String parameters fidelity 2,
 * sourceFile 3. The run is at 1500 rev/min, 1.12 bar in, 200 bar out. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *Component;
typedef unsigned int ValueReference;
typedef int Status;
typedef void (*Logger)(void *, const char *, Status, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, Status);
    void *environment;
} Callbacks;

static void logger(void *env, const char *name, Status s, const char *category,
                   const char *message, ...) {
    va_list a;
    va_start(a, message);
    fprintf(stderr, "[%s %d %s] ", name, s, category);
    vfprintf(stderr, message, a);
    fprintf(stderr, "\n");
    va_end(a);
    (void)env;
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "the library has no %s\n", name);
        exit(1);
    }
    return f;
}

static double seconds(clockid_t clock) {
    struct timespec t;
    clock_gettime(clock, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 8) {
        fprintf(stderr, "usage: %s GearPump.so RESOURCE_URI GUID source|mean SOURCE_JSON "
                        "STEPS STEP_S\n", argv[0]);
        return 2;
    }
    const char *level = argv[4], *table = argv[5];
    long n = atol(argv[6]);
    double h = atof(argv[7]);
    void *lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 1;
    }
    Component (*instantiate)(const char *, int, const char *, const char *,
                             const Callbacks *, int, int) = symbol(lib, "fmi2Instantiate");
    Status (*setup)(Component, int, double, double, int, double) =
        symbol(lib, "fmi2SetupExperiment");
    Status (*enter)(Component) = symbol(lib, "fmi2EnterInitializationMode");
    Status (*exit_init)(Component) = symbol(lib, "fmi2ExitInitializationMode");
    Status (*set_real)(Component, const ValueReference *, size_t, const double *) =
        symbol(lib, "fmi2SetReal");
    Status (*get_real)(Component, const ValueReference *, size_t, double *) =
        symbol(lib, "fmi2GetReal");
    Status (*set_string)(Component, const ValueReference *, size_t, const char *const *) =
        symbol(lib, "fmi2SetString");
    Status (*do_step)(Component, double, double, int) = symbol(lib, "fmi2DoStep");
    void (*free_instance)(Component) = symbol(lib, "fmi2FreeInstance");

    Callbacks callbacks = {logger, calloc, free, NULL, NULL};
    Component c = instantiate("source_step", 1, argv[3], argv[2], &callbacks, 0, 0);
    if (!c) return 1;
    const ValueReference strings[2] = {2, 3};
    const char *values[2] = {level, table};
    const ValueReference inputs[3] = {1, 2, 3};
    const double operating[3] = {1.12e5, 200e5, 1500.0 * 6.283185307179586 / 60.0};
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) || set_string(c, strings, 2, values) ||
        set_real(c, inputs, 3, operating) || enter(c) || exit_init(c))
        return 1;
    const ValueReference outputs[2] = {10, 15};
    double y[2], sum = 0.0, t = 0.0;
    double wall = seconds(CLOCK_MONOTONIC), cpu = seconds(CLOCK_THREAD_CPUTIME_ID);
    for (long i = 0; i < n; i++) {
        if (do_step(c, t, h, 1) || get_real(c, outputs, 2, y)) return 1;
        sum += y[0];
        t += h;
    }
    wall = seconds(CLOCK_MONOTONIC) - wall;
    cpu = seconds(CLOCK_THREAD_CPUTIME_ID) - cpu;
    printf("%s: %ld steps of %g s: %.1f ns/step CPU (real-time factor %.0f), %.1f ns/step "
           "wall; mean outlet.Q %.17e m3/s\n",
           level, n, h, 1e9 * cpu / n, n * h / cpu, 1e9 * wall / n, sum / n);
    free_instance(c);
    return 0;
}
