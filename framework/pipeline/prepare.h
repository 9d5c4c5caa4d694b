/* Host preparation of an input geometry before the first stage. */
#ifndef NOF_PIPELINE_PREPARE_H
#define NOF_PIPELINE_PREPARE_H

#include <noffset/mesh.h>

#include "util/error.h"

/* 2D: decides which region lies left and right of every segment (bregion), by a
 * constrained Delaunay triangulation of the PSLG flooded from the region points, and
 * rejects geometries whose regions are not closed (a region point reachable from the
 * outside), areas without a region point, and region points that share an area.
 * 3D: nothing yet (the volume mesher labels regions itself).
 * A geometry without segments (a .node point set) is left as it is. */
int nof_prepare_geometry(nof_mesh *m, nof_error *err);
/* The same, naming the geometry file in messages. */
int nof_prepare_geometry_named(nof_mesh *m, const char *path, nof_error *err);

#endif
