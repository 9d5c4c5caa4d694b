/* The constrained Delaunay triangulation of a mesh's PSLG with its regions labelled:
 * shared by 2d-cdt and 2d-conforming (which re-triangulates the CDT it is given). */
#ifndef CDT2D_BUILD_H
#define CDT2D_BUILD_H

#include <noffset/delaunay2d.h>
#include <noffset/noffset.h>

/* Triangulates the points of m with every boundary entity as a locked constraint (tag =
 * entity index) and labels the triangles: the exterior and the holes (seeds with region
 * NOF_NONE) get NOF_NONE, each region point floods its region, areas no region point
 * reached take the region recorded on their side of a boundary entity (bregion); a PSLG
 * without region points or region information is one region (its id, or 0).  An area
 * that stays unlabelled is an error.  *out is the kernel triangulation (destroy it with
 * h->dt2->destroy); on failure h->fail has been called and its code is returned. */
int cdt2d_build(const nof_host *h, nof_stage *st, const nof_mesh *m, nof_dt2 **out);

#endif
