/* The FMU's shared library of a C master (master.c, master3.c, soak.c): `lib`, opened by
 * main with dlopen, and `sym`, one of its functions by name (exit code 1 if it is
 * missing). */
#ifndef GEARPUMP_LIBRARY_H
#define GEARPUMP_LIBRARY_H
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

static void *lib;
static void *sym(const char *name) {
    void *p = dlsym(lib, name);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(1);
    }
    return p;
}

#endif
