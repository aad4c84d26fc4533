/* What the C masters of FMI 2.0 (master.c, soak.c) share: the types of the fmi2 functions
 * they call, the callbacks (a logger that prints the messages of status `log_from` and
 * above), the library (library.h), and CHECK, which ends the master with exit
 * code 1 when a call does not return fmi2OK. */
#ifndef GEARPUMP_FMI2_MASTER_H
#define GEARPUMP_FMI2_MASTER_H
#include "library.h"
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *C;
typedef void *S;
typedef unsigned int VR;
typedef void (*Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*release)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;

/* The lowest status whose messages are printed (0: all). */
static int log_from = 0;

static void logger(void *env, const char *name, int status, const char *category,
                   const char *format, ...) {
    (void)env;
    if (status < log_from) return;
    va_list ap;
    va_start(ap, format);
    fprintf(stderr, "[%s status %d %s] ", name, status, category);
    vfprintf(stderr, format, ap);
    fputc('\n', stderr);
    va_end(ap);
}

#define CHECK(call)                                                                     \
    do {                                                                                \
        int st_ = (call);                                                               \
        if (st_ != 0) {                                                                 \
            fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #call, st_); \
            exit(1);                                                                    \
        }                                                                               \
    } while (0)

typedef C (*Instantiate)(const char *, int, const char *, const char *, const Callbacks *,
                         int, int);
typedef int (*Setup)(C, int, double, double, int, double);
typedef int (*Fn)(C);
typedef int (*DoStep)(C, double, double, int);
typedef int (*Reals)(C, const VR *, size_t, double *);
typedef int (*SetReals)(C, const VR *, size_t, const double *);
typedef int (*GetState)(C, S *);
typedef int (*SetState)(C, S);
typedef int (*SizeState)(C, S, size_t *);
typedef int (*Serialize)(C, S, char *, size_t);
typedef int (*Deserialize)(C, const char *, size_t, S *);
typedef void (*FreeInstance)(C);

#endif
