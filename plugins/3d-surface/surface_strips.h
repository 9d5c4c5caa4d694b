/* Extruded facets meshed as exact strips.
 *
 * A facet that is not perpendicular to an axis has, once its points are rounded to
 * doubles, no two triangles exactly coplanar: every edge of its mesh becomes a fold edge of
 * the BMCDT (its diametral sphere must be empty, as the exact checkers decide), and
 * bisecting to repair one makes new rounded points that break the next.  Facets made by
 * extruding a 2D edge along an axis d (sloped walls, the strips of a faceted curve) avoid
 * that: every point is put on one of m+1 lines parallel to d, L_k = line0 + (k/m) (line1 -
 * line0) in the other two coordinates, and every triangle has its vertices on two
 * neighbouring lines.  Points that differ only in d are exactly on their line, so each
 * strip between L_k and L_k+1 is exactly planar: its edges are not folds, its rectangles
 * are exactly cocircular, and only the edges along the lines are folds, with tiny
 * diametral spheres when the spacing along d is at most the strips' width.  Bisection of
 * such an edge keeps the structure (the midpoint differs only in d).
 *
 * Points are computed from the canonical order of the two lines, so the cross edges at
 * both ends of a facet and every facet sharing them get bit-identical points. */
#ifndef NOFFSET_SURFACE_STRIPS_H
#define NOFFSET_SURFACE_STRIPS_H

#include <noffset/noffset.h>

typedef struct nof3d_strip_shape {
    int axis;         /* d: direction of the lines */
    double line0[3];  /* the two lines (their d coordinate is 0), in canonical order */
    double line1[3];
    double dmin, dmax; /* the facet's extent along d */
    /* mirrored spacing (a facet at an acute wedge with another strip facet): lines at k
     * times this fraction of the distance between the lines from both lines, the middle
     * strip(s) taking the rest, so that the facets at a wedge have their lines at the same
     * distances from it; 0: evenly spaced */
    double mirror_frac;
} nof3d_strip_shape;

/* 1 when the facet with PLC vertices vert[0..nv-1] is an extruded rectangle: its vertices
 * lie on exactly two lines parallel to an axis, both spanning the same range of it, and
 * the facet is not perpendicular to an axis. */
int nof3d_strip_detect(const double *xyz, const nof_idx *vert, nof_idx nv, nof3d_strip_shape *sh);

/* Do a and b have the same two lines (facets of one shape share their strips)? */
int nof3d_strip_same_lines(const nof3d_strip_shape *a, const nof3d_strip_shape *b);

/* Is x on line0 (its coordinates other than the axis equal line0's)? */
int nof3d_strip_on_line0(const nof3d_strip_shape *sh, const double *x);

/* Distance between the two lines. */
double nof3d_strip_width(const nof3d_strip_shape *sh);

/* Point of line k of m at coordinate d along the axis (k = 0 and k = m: the lines
 * themselves, exactly); evenly spaced, or mirrored (mirror_frac, with m from
 * nof3d_strip_mirror_count). */
void nof3d_strip_line_point(const nof3d_strip_shape *sh, nof_idx k, nof_idx m, double d,
                            double *x);

/* The number of strips of a mirrored spacing with fraction f (0 < f <= 1): n lines at k f
 * from each side and one middle strip, or two halves of it when it is wider than 2 f. */
nof_idx nof3d_strip_mirror_count(double f);

/* Is ab a cross edge (from one line to the other at one d) / on one of the lines? */
int nof3d_strip_cross_edge(const nof3d_strip_shape *sh, const double *a, const double *b);
int nof3d_strip_long_edge(const nof3d_strip_shape *sh, const double *a, const double *b);

/* Triangulates the strip between the points A[0..na-1] of one line and B[0..nb-1] of the
 * next, both sorted along the axis and starting and ending at the same d: na + nb - 2
 * triangles (A_i, A_i+1, B_j) / (A_i, B_j+1, B_j) into tri, Delaunay in the strip's plane
 * (exact).  Returns their number. */
nof_idx nof3d_strip_zip(const nof_host *h, const double *xyz, int axis, const nof_idx *A,
                        nof_idx na, const nof_idx *B, nof_idx nb, nof_idx *tri);

#endif
