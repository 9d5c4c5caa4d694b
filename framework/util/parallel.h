/* Two threads for the bulk steps of the kernels and the readers (sort keys, renumbering,
 * export, parsing): one place decides whether a second processor is there. */
#ifndef NOFFSET_UTIL_PARALLEL_H
#define NOFFSET_UTIL_PARALLEL_H

/* 1 when this thread may run on two or more processors (its CPU set, so a container or
 * taskset limit counts). */
int nof_two_cpus(void);

/* fn(a) and fn(b), at the same time when there are two processors (fn(a) on a new thread),
 * one after the other otherwise or when no thread can be made.  The results must not
 * depend on which it was. */
void nof_run_pair(void *(*fn)(void *), void *a, void *b);

#endif
