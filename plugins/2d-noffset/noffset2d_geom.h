/* Exact conflict tests between the closed segments and triangles of a 2D mesh under
 * construction, aware of vertex identity: two items may share vertices (given by equal
 * ids) and then touch exactly there, nowhere else.  Every decision is made with the
 * exact orient2d / in_diametral predicates, so an overlooked touching or crossing is
 * impossible.  Shared by 2d-noffset (global intersection test) and 2d-triangulation
 * (diagonal and bridge validity): link plugins/2d-noffset/2d-noffset_geom.c.
 *
 * Points are arrays of 2 doubles; ids are any integers, equal ids mean the same vertex
 * (and the same coordinates).  Triangles are counter-clockwise.
 */
#ifndef NOFFSET2D_GEOM_H
#define NOFFSET2D_GEOM_H

#include <noffset/noffset.h>

/* 1 when the closed segments a-b and c-d have a point in common other than a shared
 * endpoint (same id): crossing, touching, overlapping, or a vertex on the other. */
int noffset2d_seg_seg_conflict(const nof_predicates *p, const double *a, nof_idx ia,
                               const double *b, nof_idx ib, const double *c, nof_idx ic,
                               const double *d, nof_idx id);

/* 1 when q lies in the closed triangle t (counter-clockwise). */
int noffset2d_point_in_closed_triangle(const nof_predicates *p, const double *const t[3],
                                       const double *q);

/* 1 when closed triangles t and u (both counter-clockwise, non-degenerate) intersect
 * anywhere but in the vertex or edge they share by id. */
int noffset2d_tri_tri_conflict(const nof_predicates *p, const double *const t[3],
                               const nof_idx it[3], const double *const u[3],
                               const nof_idx iu[3]);

/* 1 when the closed segment s meets the closed triangle t anywhere but in a shared vertex
 * or along a shared edge. */
int noffset2d_tri_seg_conflict(const nof_predicates *p, const double *const t[3],
                               const nof_idx it[3], const double *const s[2],
                               const nof_idx is[2]);

/* Euclidean distance of point q to segment a-b, and between two segments (floating
 * point: used for the proximity criterion, never for a validity decision). */
double noffset2d_point_seg_dist(const double *q, const double *a, const double *b);
double noffset2d_seg_seg_dist(const double *a, const double *b, const double *c,
                              const double *d);

/* Angular order around v, for tracing the faces of a planar graph: 1 when w1 is met
 * before w2 rotating clockwise from the direction v->u (directions along v->u itself
 * come last).  Exact.  The face left of an incoming edge u->v continues along the
 * outgoing edge v->w that comes first in this order. */
int noffset2d_cw_before(const nof_predicates *p, const double *v, const double *u,
                        const double *w1, const double *w2);

#endif
