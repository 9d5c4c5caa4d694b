/* Spatial index of 2D bounding boxes: a quadtree over their centres with the union box
 * of every node (2d-noffset_boxes.c).  A query returns every stored
 * box that overlaps a closed query box, so an exact test run on the results never misses
 * a candidate (thesis 3.2.2, where an Alternating Digital Tree plays this part).
 * Shared by 2d-noffset and 2d-triangulation: link plugins/2d-noffset/2d-noffset_boxes.c.
 */
#ifndef NOFFSET2D_BOXES_H
#define NOFFSET2D_BOXES_H

#include <stdint.h>

typedef struct noffset2d_boxes noffset2d_boxes;

/* An index whose root cell is the square at lo of side max(hi - lo) (boxes outside it
 * work too, only slower).  Returns NULL when out of memory. */
noffset2d_boxes *noffset2d_boxes_new(const double lo[2], const double hi[2]);
void noffset2d_boxes_free(noffset2d_boxes *t);

/* Stores `item` with box[4] = {xmin, ymin, xmax, ymax}.  0 or NOF_ENOMEM. */
int noffset2d_boxes_insert(noffset2d_boxes *t, const double box[4], int32_t item);

/* Calls visit(ctx, item) for every stored box meeting the closed query box, in a
 * deterministic order; stops at the first nonzero return of visit and returns it. */
int noffset2d_boxes_query(const noffset2d_boxes *t, const double box[4],
                          int (*visit)(void *ctx, int32_t item), void *ctx);
/* The same, with the stored box of each item passed along (so that a caller can gather
 * once for several query boxes and select with noffset2d_box_meets). */
int noffset2d_boxes_query_boxed(const noffset2d_boxes *t, const double box[4],
                                int (*visit)(void *ctx, int32_t item, const double *box),
                                void *ctx);

/* 1 when the closed boxes b and q meet: the test of the queries. */
static inline int noffset2d_box_meets(const double *b, const double *q)
{
    return b[0] <= q[2] && b[1] <= q[3] && b[2] >= q[0] && b[3] >= q[1];
}

/* Number of stored items. */
int32_t noffset2d_boxes_size(const noffset2d_boxes *t);

#endif
