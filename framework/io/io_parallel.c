/* The second thread of framework/io: large .node sections are parsed, and checked for
 * duplicate vertices, in two halves at once. */
#include "io/io_internal.h"

#include <pthread.h>
#include <unistd.h>

void io_run_pair(void *(*fn)(void *), void *a, void *b)
{
    pthread_t t;
    if (sysconf(_SC_NPROCESSORS_ONLN) < 2 || pthread_create(&t, NULL, fn, a) != 0) {
        fn(a);
        fn(b);
        return;
    }
    fn(b);
    pthread_join(t, NULL);
}
