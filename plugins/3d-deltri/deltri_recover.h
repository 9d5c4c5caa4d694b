/* Conforming recovery of a 3D surface as Delaunay faces with empty equatorial spheres
 * (3d-deltri's engine, compiled into 3d-bmcdt too). */
#ifndef NOFFSET_DELTRI_RECOVER_H
#define NOFFSET_DELTRI_RECOVER_H

#include <noffset/noffset.h>

typedef struct nof3d_recover_options {
    int64_t maxsteiner; /* budget of Steiner points: the stage fails when it is exhausted */
    double box;         /* enclosing box relative to the bounding box */
    int use_hglob;      /* also bisect surface edges longer than the sizing's hglob */
} nof3d_recover_options;

typedef struct nof3d_recover_result {
    int64_t steiner; /* Steiner points added on the surface */
} nof3d_recover_result;

/* Replaces m's elements by the Delaunay tetrahedralisation of its points plus Steiner
 * points on the surface (m's boundary entities, split where needed; pieces keep marker,
 * flags and bfacet), labelled from m's region points, or from m's
 * elements when it has none; the outside is removed and the surface faces are locked
 * (elock).  Fails through h->fail with a one-line message. */
int nof3d_recover_surface(const nof_host *h, nof_stage *st, nof_mesh *m,
                          const nof3d_recover_options *opt, nof3d_recover_result *res);

#endif
