/* Huge-page advice for the large arrays of the kernels and the check. */
#ifndef NOFFSET_UTIL_MEMORY_H
#define NOFFSET_UTIL_MEMORY_H

#include <stddef.h>

/* Advises transparent huge pages for the whole pages inside [p, p + bytes) when the block
 * is at least a few huge pages (below, the advice buys nothing; above, a fault per 2 MiB
 * instead of per 4 KiB, and fewer TLB misses for random accesses).  Advice only: where the
 * system does not offer it, or refuses, nothing changes. */
void nof_advise_huge(void *p, size_t bytes);

#endif
