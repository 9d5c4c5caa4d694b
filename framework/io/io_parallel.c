/* The second thread of framework/io: large .node sections are parsed, and checked for
 * duplicate vertices, in two halves at once. */
#define _GNU_SOURCE /* sched_getaffinity */
#include "io/io_internal.h"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

void io_run_pair(void *(*fn)(void *), void *a, void *b)
{
    pthread_t t;
    /* the processors this thread may run on (a CPU set or container limit counts) */
    cpu_set_t set;
    int two = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) >= 2
                                                          : sysconf(_SC_NPROCESSORS_ONLN) >= 2;
    if (!two || pthread_create(&t, NULL, fn, a) != 0) {
        fn(a);
        fn(b);
        return;
    }
    fn(b);
    pthread_join(t, NULL);
}
