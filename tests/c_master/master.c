/* A small FMI 2.0 Co-Simulation master in C, run under valgrind by tests/fmu_binary.rs: it
 * loads the FMU's shared library with dlopen, steps GearPump and DeliveryLine, gets and sets
 * and serializes states, rolls back at every step for ten steps (in memory and through
 * bytes, each replay bit for bit), and frees everything but one state per instance, which
 * fmi2FreeInstance must free. Any status but fmi2OK where OK is due ends it with exit
 * code 1.
 *
 * usage: master LIBRARY PUMP_GUID PUMP_RESOURCES PUMP_VR LINE_GUID LINE_VR TABLE_STEP_VR */
#include "fmi2_master.h"

static void run(const char *name, const char *guid, const char *resources, VR out,
                VR table_step, double h) {
    Instantiate instantiate = (Instantiate)sym("fmi2Instantiate");
    Setup setup = (Setup)sym("fmi2SetupExperiment");
    Fn enter = (Fn)sym("fmi2EnterInitializationMode");
    Fn exit_init = (Fn)sym("fmi2ExitInitializationMode");
    Fn terminate = (Fn)sym("fmi2Terminate");
    DoStep step = (DoStep)sym("fmi2DoStep");
    Reals get = (Reals)sym("fmi2GetReal");
    SetReals set = (SetReals)sym("fmi2SetReal");
    GetState get_state = (GetState)sym("fmi2GetFMUstate");
    SetState set_state = (SetState)sym("fmi2SetFMUstate");
    GetState free_state = (GetState)sym("fmi2FreeFMUstate");
    SizeState size_state = (SizeState)sym("fmi2SerializedFMUstateSize");
    Serialize serialize = (Serialize)sym("fmi2SerializeFMUstate");
    Deserialize deserialize = (Deserialize)sym("fmi2DeSerializeFMUstate");
    FreeInstance free_instance = (FreeInstance)sym("fmi2FreeInstance");

    Callbacks cb = {logger, calloc, free, NULL, NULL};
    C c = instantiate(name, 1 /* fmi2CoSimulation */, guid, resources, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "%s: fmi2Instantiate returned NULL\n", name);
        exit(1);
    }
    CHECK(setup(c, 0, 0.0, 0.0, 1, 1.0));
    if (table_step) {
        /* A coarse table (2 deg) keeps the run short under valgrind. */
        double dphi = 2.0 * 3.14159265358979 / 180.0;
        CHECK(set(c, &table_step, 1, &dphi));
    }
    CHECK(enter(c));
    CHECK(exit_init(c));
    double t = 0.0, y = 0.0, y_again = 0.0;
    for (int k = 0; k < 5; k++, t += h) CHECK(step(c, t, h, 1));
    S saved = NULL, restored = NULL, kept = NULL;
    CHECK(get_state(c, &saved));
    double t_saved = t;
    for (int k = 0; k < 3; k++, t += h) CHECK(step(c, t, h, 1));
    CHECK(get(c, &out, 1, &y));
    /* Back to the saved state through bytes, and the same three steps again. */
    size_t n = 0;
    CHECK(size_state(c, saved, &n));
    char *bytes = malloc(n);
    CHECK(serialize(c, saved, bytes, n));
    CHECK(deserialize(c, bytes, n, &restored));
    free(bytes);
    CHECK(set_state(c, restored));
    t = t_saved;
    for (int k = 0; k < 3; k++, t += h) CHECK(step(c, t, h, 1));
    CHECK(get(c, &out, 1, &y_again));
    if (!(y == y) || !(y_again == y_again)) {
        fprintf(stderr, "%s: output is NaN\n", name);
        exit(1);
    }
    /* A rollback at every step, as a variable-step master does: take a state (in place),
       step, restore it (in memory, or through bytes every other step), step again; the
       replay must give the same output bit for bit. */
    S roll = NULL, roll_bytes = NULL;
    for (int k = 0; k < 10; k++, t += h) {
        double first = 0.0, again = 0.0;
        CHECK(get_state(c, &roll));
        CHECK(step(c, t, h, 1));
        CHECK(get(c, &out, 1, &first));
        if (k % 2) {
            size_t m = 0;
            CHECK(size_state(c, roll, &m));
            char *b = malloc(m);
            CHECK(serialize(c, roll, b, m));
            CHECK(deserialize(c, b, m, &roll_bytes));
            free(b);
            CHECK(set_state(c, roll_bytes));
        } else {
            CHECK(set_state(c, roll));
        }
        CHECK(step(c, t, h, 1));
        CHECK(get(c, &out, 1, &again));
        if (memcmp(&first, &again, sizeof first) != 0) {
            fprintf(stderr, "%s: step %d replayed %.17g, first %.17g\n", name, k, again, first);
            exit(1);
        }
    }
    CHECK(free_state(c, &roll));
    CHECK(free_state(c, &roll_bytes));
    printf("%s: 10 rollbacks, every replay bit for bit\n", name);
    CHECK(get_state(c, &kept)); /* left for fmi2FreeInstance to free */
    CHECK(free_state(c, &saved));
    CHECK(free_state(c, &restored));
    CHECK(terminate(c));
    free_instance(c);
    printf("%s: output %.9g after the steps, %.9g after the serialized state\n", name, y,
           y_again);
}

int main(int argc, char **argv) {
    if (argc != 8) {
        fprintf(stderr, "usage: %s LIBRARY PUMP_GUID PUMP_RESOURCES PUMP_VR LINE_GUID LINE_VR TABLE_STEP_VR\n", argv[0]);
        return 2;
    }
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    run("pump", argv[2], argv[3], (VR)atoi(argv[4]), (VR)atoi(argv[7]), 1e-4);
    run("line", argv[5], NULL, (VR)atoi(argv[6]), 0, 1e-4);
    /* The library stays loaded until the process exits, as in a master that runs it:
       its one-time tables (the parameter list, built at first use) stay reachable from
       its statics, so that valgrind's "definitely lost" counts only what an instance or
       a state leaves behind. */
    (void)lib;
    return 0;
}
