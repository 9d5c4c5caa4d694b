/* Sliver suppression of 3d-bmcdt (3d-bmcdt_sliver.c). */
#ifndef NOF_3D_BMCDT_SLIVER_H
#define NOF_3D_BMCDT_SLIVER_H

#include <noffset/noffset.h>

typedef struct bmcdt_sliver_options {
    double min_dihedral;  /* degrees: a tetrahedron with a smaller dihedral angle is a sliver */
    double max_deviation; /* largest accepted depth of a point in a circumsphere, relative
                           * to the tetrahedron's longest edge */
    int maxpasses;
} bmcdt_sliver_options;

/* Quality and distance from Delaunay of a tetrahedralisation. */
typedef struct bmcdt_quality {
    int64_t slivers;                /* tetrahedra below min_dihedral */
    double min_dihedral, p1_dihedral; /* degrees: of the tetrahedra's smallest angles */
    int64_t deviation_tets;         /* tetrahedra with a point inside their circumsphere */
    int64_t deviation_pairs;        /* (tetrahedron, point inside its sphere) */
    int64_t forbidden_tets;         /* of them with a point that is no sliver deviation
                                     * (noffset check's definition; never made here) */
    double max_deviation;           /* largest depth / longest edge (0 when none) */
} bmcdt_quality;

typedef struct bmcdt_sliver_result {
    bmcdt_quality before, after;
    int64_t flips23, flips32;
    int passes;
} bmcdt_sliver_result;

/* Smallest dihedral angle (degrees) of the tetrahedron p, floating point. */
double bmcdt_min_dihedral(const double *const p[4]);
/* (r - |q - centre|) / longest edge for the circumsphere of p, floating point (positive:
 * q inside); INFINITY for a degenerate p. */
double bmcdt_sphere_depth(const double *const p[4], const double *q);

/* Removes slivers of the tetrahedral mesh m (locked faces = the surface) by flips, in
 * place (elements renumbered, regions and locks kept).  0 or h->fail's code. */
int bmcdt_suppress_slivers(const nof_host *h, nof_stage *st, nof_mesh *m,
                           const bmcdt_sliver_options *opt, bmcdt_sliver_result *res);

#endif
