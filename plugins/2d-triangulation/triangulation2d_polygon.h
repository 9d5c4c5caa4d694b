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

/* Domains with at least this many loop vertices are triangulated by the 2D kernel
 * (constrained Delaunay, O(n log n)) when one is given: cutting is quadratic in the
 * length of a loop, and the voids of a fine layered mesh have loops of 10^5 vertices.
 * Smaller ones (layer cells, small voids) are cut, which costs no kernel set-up. */
#define TRIANGULATION2D_CDT_MIN 64

/* xy: coordinates of the ids (2 doubles each, borrowed).  loops: nloops loops, loop k
 * being ids[off[k] .. off[k+1]-1].  kernel: the host's 2D kernel, or NULL to always cut.
 * Appends triangles to *out.  0, NOF_ENOMEM, NOF_EGEOM (a hole outside every outer loop,
 * a loop with fewer than three vertices) or NOF_EALGO (no valid diagonal, crossing loop
 * edges, a loop vertex twice at one place: the loops were not a valid polygonal
 * domain). */
int triangulation2d_domain(const nof_predicates *p, const nof_dt2_api *kernel, const double *xy,
                           const nof_idx *ids, const int32_t *off, int32_t nloops,
                           triangulation2d_out *out);

#endif
