/* Alternating Digital Tree (Bonet & Peraire 1991) over 2D bounding boxes, stored as
 * points (xmin, ymin, xmax, ymax) of a 4-dimensional cell that is halved along the four
 * coordinates in turn.  A query returns every stored box that overlaps a closed query
 * box, so an exact test run on the results never misses a candidate (thesis 3.2.2).
 * Shared by 2d-noffset and 2d-triangulation: link plugins/2d-noffset/2d-noffset_adt.c.
 */
#ifndef NOFFSET2D_ADT_H
#define NOFFSET2D_ADT_H

#include <stdint.h>

typedef struct noffset2d_adt noffset2d_adt;

/* A tree for boxes inside [lo, hi] (boxes outside still work, on a linear list).
 * Returns NULL when out of memory. */
noffset2d_adt *noffset2d_adt_new(const double lo[2], const double hi[2]);
void noffset2d_adt_free(noffset2d_adt *t);

/* Stores `item` with box[4] = {xmin, ymin, xmax, ymax}.  0 or NOF_ENOMEM. */
int noffset2d_adt_insert(noffset2d_adt *t, const double box[4], int32_t item);

/* Calls visit(ctx, item) for every stored box meeting the closed query box, in a
 * deterministic order; stops at the first nonzero return of visit and returns it. */
int noffset2d_adt_query(const noffset2d_adt *t, const double box[4],
                        int (*visit)(void *ctx, int32_t item), void *ctx);

/* Number of stored items. */
int32_t noffset2d_adt_size(const noffset2d_adt *t);

#endif
