/* See parallel.h. */
#define _GNU_SOURCE /* sched_getaffinity */
#include "util/parallel.h"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

int nof_two_cpus(void)
{
    cpu_set_t set;
    return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) >= 2
                                                       : sysconf(_SC_NPROCESSORS_ONLN) >= 2;
}

void nof_run_pair(void *(*fn)(void *), void *a, void *b)
{
    pthread_t t;
    if (!nof_two_cpus() || pthread_create(&t, NULL, fn, a) != 0) {
        fn(a);
        fn(b);
        return;
    }
    fn(b);
    pthread_join(t, NULL);
}
