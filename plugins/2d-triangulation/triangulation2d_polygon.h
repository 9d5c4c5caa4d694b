/* Triangulation of a polygonal domain without new points (thesis 3.3): the domain is
 * given by closed loops of point ids (outer loops counter-clockwise, holes clockwise,
 * the domain always on the left; loops may touch themselves at vertices).  Holes are
 * bridged into their outer loop, then every polygon is cut at reflex (and straight)
 * vertices by diagonals until strictly convex pieces remain, which are fanned (a
 * quadrilateral gets its Delaunay diagonal).  Every decision uses exact predicates:
 * a diagonal is taken only inside both vertex cones and when it meets no edge of the
 * domain or an earlier diagonal, found through a quadtree of boxes. */
#ifndef TRIANGULATION2D_POLYGON_H
#define TRIANGULATION2D_POLYGON_H

#include <noffset/noffset.h>

typedef struct triangulation2d_out {
    nof_idx *tri; /* 3 ids per triangle, counter-clockwise */
    int32_t ntri, cap;
} triangulation2d_out;

/* xy: coordinates of the ids (2 doubles each, borrowed).  loops: nloops loops, loop k
 * being ids[off[k] .. off[k+1]-1].  Appends triangles to *out.  0, NOF_ENOMEM, NOF_EGEOM
 * (a hole outside every outer loop, a loop with fewer than three vertices) or NOF_EALGO
 * (no valid diagonal: the loops were not a valid polygonal domain). */
int triangulation2d_domain(const nof_predicates *p, const double *xy, const nof_idx *ids,
                      const int32_t *off, int32_t nloops, triangulation2d_out *out);

#endif
