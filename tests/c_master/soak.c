/* The soak of scripts/soak.py (GearPump alone) as a C master, to measure the resident
 * memory of the FMU without an interpreter's allocations: a random walk of the inputs over
 * the envelope (speed 0-3500 rev/min with stops and start-ups, outlet 1-300 bar, inlet
 * 0.5-3 bar), communication steps log-uniform in [H_MIN, H_MAX], a state taken in place
 * before every step into a ring of 8, a rollback of one or several steps after 20 % of the
 * steps (in memory, through bytes, or through bytes into a fresh instance) replayed and
 * compared bit for bit, a discarded step restored and retried at half the step. Prints the
 * resident memory (VmRSS, trimmed) and the heap in use (malloc'd, not freed: what a leak
 * grows) every STEPS/20 steps, and at the end the figures and the growth of both: the
 * largest reading (the ring full) over the second half of the steps after the warm-up
 * (STEPS/4) against the first half's; exit code 1 on a status other than OK/Discard, a
 * non-finite output or a replay that differs.
 *
 * usage: soak LIBRARY GUID RESOURCES STEPS SEED [H_MIN H_MAX]
 * (value references of the reference GearPump: inlet.p 1, outlet.p 2, shaft.w 3, outlet.Q
 * 10, shaft.tau 15, Q_mean 20: the defaults of VR_* below; tests/fmu_binary.rs passes the
 * catalogue's with -D.) */
#include <malloc.h>
#include <math.h>
#include <time.h>

#include "fmi2_master.h"

#ifndef VR_INLET_P
#define VR_INLET_P 1
#define VR_OUTLET_P 2
#define VR_SHAFT_W 3
#define VR_OUTLET_Q 10
#define VR_SHAFT_TAU 15
#define VR_Q_MEAN 20
#endif

static Instantiate instantiate;
static Setup setup;
static Fn enter, exit_init, terminate;
static DoStep step;
static Reals get;
static SetReals set;
static GetState get_state, free_state;
static SetState set_state;
static SizeState size_state;
static Serialize serialize;
static Deserialize deserialize;
static FreeInstance free_instance;
static const char *guid, *resources;
static Callbacks cb = {logger, calloc, free, NULL, NULL};

/* Bytes allocated through malloc and not freed (what a leak grows; the resident memory
 * also holds freed memory that the allocator keeps). */
static long heap_kb(void) { return (long)(mallinfo2().uordblks / 1024); }

/* The resident memory after the allocator returned what it can (malloc_trim): without it
 * the figure swings by several MB with the freed memory glibc keeps (measured: 15.8 to
 * 25.1 MB between two reports 100 steps apart, the heap in use within 0.2 MB). */
static long rss_kb(void) {
    malloc_trim(0);
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (!strncmp(line, "VmRSS:", 6)) kb = atol(line + 6);
    if (f) fclose(f);
    return kb;
}

/* xorshift64*: a fixed seed gives the same run. */
static unsigned long long rng_state;
static double uniform(void) {
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}
static double gauss(void) {
    double u = uniform(), v = uniform();
    return sqrt(-2.0 * log(u + 1e-300)) * cos(6.283185307179586 * v);
}

static C started(void) {
    static int count = 0;
    char name[32];
    snprintf(name, sizeof name, "soak-%d", ++count);
    C c = instantiate(name, 1, guid, resources, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate returned NULL\n");
        exit(1);
    }
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(enter(c));
    CHECK(exit_init(c));
    return c;
}

#define RING 8
#define NOUT 3
typedef struct {
    double t, h, in[3], out[NOUT];
} Step;

static const VR inputs_vr[3] = {VR_SHAFT_W, VR_OUTLET_P, VR_INLET_P};
static const VR outputs_vr[NOUT] = {VR_OUTLET_Q, VR_SHAFT_TAU, VR_Q_MEAN};

/* One step: the inputs, fmi2DoStep; its status, the outputs in out. */
static int one_step(C c, const Step *s, double *out) {
    CHECK(set(c, inputs_vr, 3, s->in));
    int st = step(c, s->t, s->h, 1);
    if (st == 0) CHECK(get(c, outputs_vr, NOUT, out));
    return st;
}

static C restore(C c, S state, int kind, S *ring) {
    if (kind == 0) {
        CHECK(set_state(c, state));
        return c;
    }
    size_t n = 0;
    CHECK(size_state(c, state, &n));
    char *bytes = malloc(n);
    CHECK(serialize(c, state, bytes, n));
    if (kind == 2) {
        /* A fresh instance; the old one's states go with it. */
        CHECK(terminate(c));
        free_instance(c);
        for (int i = 0; i < RING; i++) ring[i] = NULL;
        c = started();
    }
    S copy = NULL;
    CHECK(deserialize(c, bytes, n, &copy));
    free(bytes);
    CHECK(set_state(c, copy));
    CHECK(free_state(c, &copy));
    return c;
}

int main(int argc, char **argv) {
    if (argc != 6 && argc != 8) {
        fprintf(stderr, "usage: %s LIBRARY GUID RESOURCES STEPS SEED [H_MIN H_MAX]\n", argv[0]);
        return 2;
    }
    log_from = 3; /* discards are expected (and retried): only errors are printed */
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    guid = argv[2];
    resources = argv[3];
    long steps = atol(argv[4]);
    rng_state = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)atoll(argv[5]);
    double h_min = argc == 8 ? atof(argv[6]) : 1e-5, h_max = argc == 8 ? atof(argv[7]) : 1e-2;
    instantiate = (Instantiate)sym("fmi2Instantiate");
    setup = (Setup)sym("fmi2SetupExperiment");
    enter = (Fn)sym("fmi2EnterInitializationMode");
    exit_init = (Fn)sym("fmi2ExitInitializationMode");
    terminate = (Fn)sym("fmi2Terminate");
    step = (DoStep)sym("fmi2DoStep");
    get = (Reals)sym("fmi2GetReal");
    set = (SetReals)sym("fmi2SetReal");
    get_state = (GetState)sym("fmi2GetFMUstate");
    set_state = (SetState)sym("fmi2SetFMUstate");
    free_state = (GetState)sym("fmi2FreeFMUstate");
    size_state = (SizeState)sym("fmi2SerializedFMUstateSize");
    serialize = (Serialize)sym("fmi2SerializeFMUstate");
    deserialize = (Deserialize)sym("fmi2DeSerializeFMUstate");
    free_instance = (FreeInstance)sym("fmi2FreeInstance");

    const double rpm = 6.283185307179586 / 60.0, bar = 1e5;
    double w = 1500 * rpm, p_out = 100 * bar, p_in = 1 * bar, stopped = 0.0, t = 0.0;
    long rollbacks[3] = {0, 0, 0}, replayed = 0, discards = 0, valid_from = 0;
    C c = started();
    S ring[RING] = {NULL};
    Step hist[RING];
    long report = steps / 20 > 0 ? steps / 20 : 1;
    /* The memory baseline after a warm-up (the tables of the process and the first
       revolutions' buffers are built, the ring of states filled). */
    long warmup = steps / 4 > RING ? steps / 4 : RING;
    long mid = warmup + (steps - warmup) / 2;
    long rss0 = rss_kb(), heap0 = heap_kb(), heap_max[2] = {-1, -1}, rss_max[2] = {-1, -1};
    long heap_floor[2] = {1L << 60, 1L << 60};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    printf("soak: seed %s, %ld steps, h in [%g, %g] s; resident memory %ld kB at the start\n",
           argv[5], steps, h_min, h_max, rss0);
    for (long k = 0; k < steps; k++) {
        /* Memory is read with the ring full (after a rollback into a fresh instance it
           refills), and compared as the smallest reading of the first and of the second
           half after the warm-up: a state's size follows the revolution in progress (its
           trace), so the readings swing by several MB with the states the ring happens to
           hold, while a leak raises every reading, the smallest too. */
        if (k >= warmup && k - valid_from >= RING) {
            long heap = heap_kb(), rss = rss_kb();
            int second = k >= mid;
            if (heap > heap_max[second]) heap_max[second] = heap;
            if (heap < heap_floor[second]) heap_floor[second] = heap;
            if (rss > rss_max[second]) rss_max[second] = rss;
        }
        Step s;
        s.h = exp(log(h_min) + uniform() * (log(h_max) - log(h_min)));
        if (stopped > 0.0) {
            stopped -= s.h;
            w = stopped > 0.0 ? 0.0 : (50 + 3450 * uniform()) * rpm;
        } else if (uniform() < 0.01) {
            stopped = 0.005 + 0.045 * uniform();
            w = 0.0;
        } else {
            w = fmin(fmax(w + 50 * rpm * gauss(), 0.0), 3500 * rpm);
        }
        p_out = fmin(fmax(p_out * exp(0.05 * gauss()), 1 * bar), 300 * bar);
        p_in = fmin(fmax(p_in + 0.02 * bar * gauss(), 0.5 * bar), 3 * bar);
        s.in[0] = w;
        s.in[1] = p_out;
        s.in[2] = p_in;
        int slot = (int)(k % RING);
        CHECK(get_state(c, &ring[slot]));
        for (;;) {
            s.t = t;
            int st = one_step(c, &s, s.out);
            if (st == 0) break;
            if (st != 2) {
                fprintf(stderr, "step %ld at t = %.9g s, h = %g s: status %d\n", k, t, s.h, st);
                return 1;
            }
            discards++;
            CHECK(set_state(c, ring[slot]));
            s.h /= 2.0;
            if (s.h < 1e-9) {
                fprintf(stderr, "step %ld: discarded down to h = %g s\n", k, s.h);
                return 1;
            }
        }
        for (int i = 0; i < NOUT; i++)
            if (!isfinite(s.out[i])) {
                fprintf(stderr, "step %ld: output %d is %g\n", k, i, s.out[i]);
                return 1;
            }
        hist[slot] = s;
        t += s.h;
        /* Roll back at random, one or several steps (within the ring's states). */
        long held = k + 1 - valid_from < RING ? k + 1 - valid_from : RING;
        if (uniform() < 0.2) {
            long back = uniform() < 0.5 ? 1 : 1 + (long)(uniform() * held);
            if (back > held) back = held;
            long from = k + 1 - back;
            double r = uniform();
            int kind = r < 0.6 ? 0 : r < 0.95 ? 1 : 2;
            S state = ring[from % RING];
            c = restore(c, state, kind, ring);
            if (kind == 2) {
                /* The ring's states went with the old instance: retaken while replaying. */
                valid_from = from;
                CHECK(get_state(c, &ring[from % RING]));
            }
            rollbacks[kind]++;
            for (long j = from; j <= k; j++) {
                Step *h = &hist[j % RING];
                double again[NOUT];
                if (one_step(c, h, again) != 0) {
                    fprintf(stderr, "replay of step %ld did not complete\n", j);
                    return 1;
                }
                if (memcmp(again, h->out, sizeof again) != 0) {
                    fprintf(stderr, "replay of step %ld after a rollback (kind %d) of %ld steps "
                                    "differs\n", j, kind, back);
                    return 1;
                }
                if (kind == 2 && j < k) CHECK(get_state(c, &ring[(j + 1) % RING]));
                replayed++;
            }
            t = hist[k % RING].t + hist[k % RING].h;
        }
        if ((k + 1) % report == 0) {
            clock_gettime(CLOCK_MONOTONIC, &t1);
            printf("  step %ld, t = %.4f s: resident memory %ld kB (%+ld kB), heap in use %ld kB, "
                   "%.0f s\n", k + 1, t, rss_kb(), rss_kb() - rss0, heap_kb(),
                   (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));
            fflush(stdout);
        }
    }
    for (int i = 0; i < RING; i++)
        if (ring[i]) CHECK(free_state(c, &ring[i]));
    CHECK(terminate(c));
    free_instance(c);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("soak: %ld steps to t = %.4f s, %ld rollbacks (%ld in memory, %ld through bytes, %ld "
           "into fresh instances; %ld steps replayed bit for bit), %ld discards; wall time %.1f s\n",
           steps, t, rollbacks[0] + rollbacks[1] + rollbacks[2], rollbacks[0], rollbacks[1],
           rollbacks[2], replayed, discards,
           (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));
    printf("memory: heap in use %ld kB at the start; smallest with the ring full %ld kB over "
           "steps %ld-%ld, %ld kB over steps %ld-%ld: growth %+ld kB (largest %ld and %ld kB); "
           "resident memory (trimmed) %ld kB at the start, largest %ld and %ld kB: %+ld kB\n",
           heap0, heap_floor[0], warmup, mid - 1, heap_floor[1], mid, steps - 1,
           heap_floor[1] - heap_floor[0], heap_max[0], heap_max[1], rss0, rss_max[0], rss_max[1],
           rss_max[1] - rss_max[0]);
    /* The library stays loaded until the process exits, as in a master that runs it:
       its one-time tables (the parameter list, built at first use) stay reachable from
       its statics, so that valgrind's "definitely lost" counts only what an instance or
       a state leaves behind. */
    (void)lib;
    return 0;
}
