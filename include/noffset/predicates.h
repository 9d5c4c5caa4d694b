/* Exact geometric predicates, offered to plugins through nof_host.pred.
 *
 * Every function returns a double whose SIGN is exact for any finite double input
 * (filtered floating point with an adaptive exact fallback); its magnitude is only an
 * approximation of the determinant.  Points are arrays of 2 or 3 doubles.
 */
#ifndef NOFFSET_PREDICATES_H
#define NOFFSET_PREDICATES_H

#include "abi.h"

typedef struct nof_predicates {
    uint32_t struct_size;
    /* > 0 when a, b, c are counter-clockwise, < 0 clockwise, 0 collinear. */
    double (*orient2d)(const double *a, const double *b, const double *c);
    /* > 0 when d lies strictly inside the circle through a, b, c (a, b, c counter-
     * clockwise; the sign flips for clockwise a, b, c), 0 on it. */
    double (*incircle)(const double *a, const double *b, const double *c, const double *d);
    /* > 0 when d lies below the plane through a, b, c, where a, b, c appear counter-
     * clockwise seen from above (Shewchuk's convention: det[a-d; b-d; c-d]).  A tetrahedron
     * (v0, v1, v2, v3) of the mesh is positive when orient3d(v0, v1, v2, v3) > 0. */
    double (*orient3d)(const double *a, const double *b, const double *c, const double *d);
    /* > 0 when e lies strictly inside the sphere through a, b, c, d, given
     * orient3d(a, b, c, d) > 0 (the sign flips otherwise), 0 on it. */
    double (*insphere)(const double *a, const double *b, const double *c, const double *d,
                       const double *e);
    /* > 0 when q lies strictly inside the diametral circle (2D, dim = 2) or sphere
     * (dim = 3) of segment ab, i.e. (q - a).(q - b) < 0; 0 on it. */
    double (*in_diametral)(int dim, const double *a, const double *b, const double *q);
    /* > 0 when q lies strictly inside the equatorial sphere of triangle abc in 3D (the
     * smallest sphere through a, b, c, centred at their circumcentre); 0 on it.
     * Independent of the orientation of abc. */
    double (*in_equatorial)(const double *a, const double *b, const double *c,
                            const double *q);
} nof_predicates;

#endif
