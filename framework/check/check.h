/* `noffset check`: exact verification that a mesh is a Box-Method Conforming Delaunay
 * Triangulation (BMCDT, thesis Definition 2.5), with the Box-method certificate and
 * quality figures.  docs/check.md explains every check and why it is sound.
 *
 * Every yes/no decision that enters a verdict is made with the exact predicates
 * (predicates/predicates.h); floating point only gathers candidates (with conservative
 * radii) and produces the reported figures.  The two documented exceptions are the
 * Steiner-point tolerance of the conformity check (points generated on a segment/facet
 * are rounded) and the 3D Box coefficients (see docs/check.md).
 *
 * The mesh is checked as given: simplices first, then its cells split into simplices
 * (2D polygons: a Delaunay split, each chord's apex the vertex whose circle holds no other;
 * 3D prisms: three tetrahedra with the smallest-vertex-index diagonal rule, keeping the
 * prism's orientation).  A cell without a split into positive pieces, or of another kind,
 * is an invalid element.
 */
#ifndef NOF_CHECK_CHECK_H
#define NOF_CHECK_CHECK_H

#include <stdint.h>
#include <stdio.h>

#include <cjson/cJSON.h>

#include <noffset/mesh.h>

#include "util/error.h"

/* Which checks to run (nof_check_options.checks). */
#define NOF_CHECK_VALIDITY 0x01u   /* orientation, manifoldness, duplicates, overlap, measure */
#define NOF_CHECK_CONFORMITY 0x02u /* geometry segments/facets, region ids, boundary entities */
#define NOF_CHECK_DELAUNAY 0x04u   /* open circumspheres, diametral/equatorial, feature edges */
#define NOF_CHECK_BOX 0x08u        /* Box-method couplings and control volumes */
#define NOF_CHECK_QUALITY 0x10u    /* angles, aspect ratio (Def. 2.7), obtuse, anisotropy */
#define NOF_CHECK_ALL 0x1fu

/* Per-element violation bits (nof_check_report.flags). */
#define NOF_CHECK_F_INVERTED 0x001u    /* negative orientation */
#define NOF_CHECK_F_DEGENERATE 0x002u  /* zero area / volume (or an unsplittable cell) */
#define NOF_CHECK_F_NONMANIFOLD 0x004u /* has a facet shared by more than two elements */
#define NOF_CHECK_F_FOLDED 0x008u      /* has a facet whose other element is on its side */
#define NOF_CHECK_F_DELAUNAY 0x010u    /* open circumcircle/sphere contains a mesh point */
#define NOF_CHECK_F_BOUNDARY 0x020u    /* stands on a boundary/interface facet whose open
                                        * diametral circle / equatorial sphere is not empty */
#define NOF_CHECK_F_FEATURE 0x040u     /* has a feature edge with a non-empty open
                                        * diametral sphere (3D) */
#define NOF_CHECK_F_REGION 0x080u      /* region id differs from the geometry's */
#define NOF_CHECK_F_BOX 0x100u         /* has an edge with a negative Box coupling */
#define NOF_CHECK_F_OBTUSE 0x200u      /* 2D: an angle > 90 degrees */

/* Deviations a verdict may accept (nof_check_options.allow). */
#define NOF_CHECK_ALLOW_SLIVER_DEVIATIONS 0x1u /* 3D: sliver deviations (check_sliver.c,
                                                 * docs/check.md) do not fail delaunay */
/* Largest depth of a sliver deviation, relative to the tetrahedron's longest edge. */
#define NOF_CHECK_SLIVER_DEPTH 0.05

typedef struct nof_check_options {
    uint32_t checks;            /* NOF_CHECK_* bits; 0 means NOF_CHECK_ALL */
    int32_t want_flags;         /* 1: fill nof_check_report.flags */
    const nof_mesh *geometry;   /* the input PSLG/PLC (borrowed; NULL: none), as
                                 * nof_read_geometry makes it: points, segments/facet
                                 * triangles as boundary entities, seeds */
    int32_t max_offenders;      /* worst offenders kept per kind; 0 means 10 */
    uint32_t allow;             /* NOF_CHECK_ALLOW_* bits; 0: every violation fails */
} nof_check_options;

/* Distribution of a per-element figure. */
typedef struct nof_check_stats {
    int64_t n;
    double min, p10, median, p90, max;
} nof_check_stats;

/* One violation, for the report's worst-offender lists. */
typedef struct nof_check_offender {
    nof_idx element;            /* element index (simplices, then cells), NOF_NONE if n/a */
    nof_idx point;              /* offending point, NOF_NONE if n/a */
    nof_idx a, b, c;            /* the facet/edge concerned (unused: NOF_NONE) */
    double depth;               /* relative penetration (r - |q - centre|) / r, float */
} nof_check_offender;

/* Per-region figures. */
typedef struct nof_check_region {
    int32_t region;
    char name[64];              /* from the mesh's region table ("" when absent) */
    char material[64];
    int64_t elements;
    int64_t obtuse;             /* 2D: triangles with an angle > 90 degrees */
    double measure;             /* area / volume of its elements (float sum) */
    double box_volume;          /* sum over edges of |coupling| |e|^2 / dim: the control
                                 * volumes clipped to the region (= measure in a BMCDT) */
    int64_t negative_halves;    /* edges / sides with a negative coupling in it */
    double geometry_measure;    /* the region's area / volume from the geometry's
                                 * segments / facets with known sides (NaN: unknown) */
} nof_check_region;

/* Anisotropy |e|/h of the elements standing on one interface / boundary.  The key is the
 * boundary marker of explicit boundary entities, otherwise the sorted region pair. */
typedef struct nof_check_interface {
    int32_t marker;             /* NOF_NONE when keyed by the region pair */
    char name[64];              /* the marker's name in the mesh's boundary table, or "" */
    int32_t region_a, region_b; /* region_b NOF_NONE at the outer boundary */
    int32_t side;               /* the region whose elements are measured: each side of an
                                 * interface has its own entry (a first layer grows into one) */
    nof_check_stats aniso;
} nof_check_interface;

typedef struct nof_check_report {
    int32_t dim;
    uint32_t checks;            /* the checks that ran */

    /* verdicts: 1 pass, 0 fail, -1 not run.  delaunay: open circumspheres of the elements
     * empty; boundary_spheres: open diametral circles (2D) / equatorial spheres and
     * feature-edge diametral spheres (3D) empty; bmcdt = valid && conforming && delaunay
     * && boundary_spheres (Definition 2.5).  box_ok is reported, not part of bmcdt. */
    int32_t valid, conforming, delaunay, boundary_spheres, bmcdt, box_ok;

    /* sizes */
    int64_t points, used_points, elements, simplices, cells, cell_simplices;
    int64_t boundary_facets;    /* hull + interface + explicit (union) */
    int64_t hull_facets, interface_facets, explicit_facets;

    /* validity */
    int64_t inverted, degenerate, bad_cells, duplicate_points;
    int64_t nonmanifold_facets, folded_facets;
    int64_t boundary_crossings;  /* 2D: hull edge pairs that touch other than at a shared
                                  * end point; 3D: hull face pairs without a common vertex
                                  * that meet */
    int64_t boundary_open_edges; /* 3D: hull edges not used exactly twice, opposite */
    int64_t boundary_loops;      /* 2D loops / 3D shells of the hull */
    int64_t misnested_loops;     /* loops oriented against their nesting depth */
    int64_t pinched_vertices;
    int32_t measure_exact;       /* 1: elements' measure == measure enclosed by the hull */
    double measure;              /* area / volume of the elements (float of the exact sum) */
    double enclosed_measure;     /* even-odd measure enclosed by the hull */
    double geometry_measure;     /* from the geometry (NaN when not available) */
    double measure_tolerance;    /* allowed |measure - geometry_measure| (Steiner rounding) */

    /* conformity */
    int64_t geometry_facets, missing_geometry_facets; /* segments (2D) / triangles (3D) */
    int64_t missing_boundary_entities; /* mesh boundary entities that are no mesh facet */
    int64_t wrong_region_elements;
    int64_t uncovered_seeds;     /* region seeds in no element */
    int64_t covered_holes;       /* hole seeds inside an element */
    int64_t hull_off_geometry;   /* hull facets not on a geometry segment/facet */

    /* Delaunay / BMCDT */
    int64_t delaunay_elements, delaunay_pairs, cospherical_pairs;
    int64_t boundary_tested, boundary_violations, boundary_pairs;
    int64_t feature_edges, feature_violations;
    int64_t candidates;          /* (sphere, point) pairs decided exactly */
    /* 3D: of the violating elements, those whose every point inside is a sliver deviation
     * (counted whether allowed or not), their pairs and the largest depth / longest edge
     * (0 when none); sliver_allowed 1 when the verdict accepted them */
    int64_t sliver_elements, sliver_pairs;
    double sliver_max_depth;
    int32_t sliver_allowed;

    /* Box method */
    int64_t box_edges, box_negative_interior, box_negative_halves;
    double box_min_coupling;
    int32_t box_exact;           /* 1 in 2D (exact signs), 0 in 3D (floating point) */
    int32_t nregions;
    nof_check_region *regions;

    /* quality */
    double min_angle, max_angle; /* degrees: 2D angles, 3D dihedral angles */
    nof_check_stats aspect;      /* l_max / inradius (Def. 2.7) */
    int64_t obtuse;
    int32_t ninterfaces;
    nof_check_interface *interfaces;

    /* worst offenders */
    int32_t n_delaunay_off, n_boundary_off, n_feature_off;
    nof_check_offender *delaunay_off, *boundary_off, *feature_off;

    /* per element (simplices, then cells; a split cell ORs its pieces); NULL unless
     * want_flags */
    int64_t nflags;
    int32_t *flags;
} nof_check_report;

/* Adds the NOF_CHECK_ALLOW_* bit named name ("sliver-deviations", the spelling of the
 * CLI's --allow and the pipeline's check.allow) to *bits; NOF_EINVAL for another name. */
int nof_check_allow_from_name(const char *name, uint32_t *bits);

/* Checks m.  Returns 0 when the checks ran (whatever their verdict: read r->bmcdt), or a
 * negative nof_status when they could not (NOF_EUNSUP for dim not 2/3 or a geometry of
 * another dimension, NOF_ENOMEM, NOF_EINVAL for indices out of range) with a message in
 * *err.  *r is always initialised and must be released with nof_check_report_free. */
int nof_check_mesh(const nof_mesh *m, const nof_check_options *o, nof_check_report *r,
                   nof_error *err);

/* The report as a JSON object (the caller cJSON_Delete()s it; NULL on allocation
 * failure).  Flags are not included. */
cJSON *nof_check_report_json(const nof_check_report *r);

/* Human summary: one verdict line per check, then counts and figures. */
void nof_check_report_print(const nof_check_report *r, FILE *f);

void nof_check_report_free(nof_check_report *r);

#endif
