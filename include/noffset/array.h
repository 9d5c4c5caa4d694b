/* Growable arrays for plugins: header-only (no host call, no ABI), so every plugin sizes its
 * work arrays the same way. */
#ifndef NOFFSET_ARRAY_H
#define NOFFSET_ARRAY_H

#include <stdlib.h>

#include "abi.h"

/* Makes *p (elements of `size` bytes, *cap of them allocated) hold at least `want`: the
 * capacity doubles from 64, so appending one at a time is amortised O(1).  0, or
 * NOF_ENOMEM with *p and *cap unchanged. */
static inline int nof_array_reserve(void **p, nof_idx *cap, nof_idx want, size_t size)
{
    if (want <= *cap)
        return 0;
    nof_idx n = *cap ? *cap : 64;
    while (n < want)
        n *= 2;
    void *q = realloc(*p, (size_t)n * size);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    *cap = n;
    return 0;
}

#endif
