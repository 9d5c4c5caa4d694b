/* A uniform cell grid over the bounding boxes of the boundary entities of a mesh, for the
 * local queries of 2d-thin (closest target edge, crossing test).  Cells are kept as a
 * sorted array of (cell key, entity) pairs, so queries are deterministic. */
#ifndef NOFFSET_PLUGIN_THIN_INDEX_H
#define NOFFSET_PLUGIN_THIN_INDEX_H

#include <stddef.h>
#include <stdint.h>

#include <noffset/mesh.h>

typedef struct thin_edge_index {
    double x0, y0, inv_cell; /* cell (i, j) covers x0 + [i, i+1) / inv_cell, ... */
    size_t n;                /* (key, entity) pairs */
    uint64_t *key;
    nof_idx *ent;
    uint32_t *mark;          /* per entity: query stamp, to report each entity once */
    uint32_t stamp;
    nof_idx *found;          /* result of the last query, ascending */
    size_t nfound, capfound;
} thin_edge_index;

/* Indexes every boundary entity of m with cells of the given size (> 0).  0 or
 * NOF_ENOMEM. */
int thin_index_build(thin_edge_index *ix, const nof_mesh *m, double cell);
void thin_index_free(thin_edge_index *ix);
/* Entities whose bounding box meets the box [lo, hi] (and maybe a few more whose cells
 * do): ix->found[0 .. ix->nfound-1], in ascending order.  0 or NOF_ENOMEM. */
int thin_index_query(thin_edge_index *ix, const nof_mesh *m, const double lo[2],
                     const double hi[2]);

#endif
