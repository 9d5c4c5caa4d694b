/* The 1D boundary-grid engine shared by 2d-boundary and 2d-refine-curvature (thesis 3.6).
 *
 * It works on the boundary entities (2D segments) of a nof_mesh and only ever SPLITS them:
 * a split adds one point on the straight edge and one entity carrying the marker, the
 * regions and the flags of the edge it came from, so input vertices stay where they are.
 * Each edge has a length cap (hglob) and a limit at each of its two ends (the corner rule
 * of 2d-refine-curvature); balancing makes edges that share a vertex - along a polyline or
 * at a junction of three or more edges - differ in length by at most a factor of two.
 *
 * Typical use:
 *     boundary_grid g;
 *     boundary_grid_init(&g, h, st, m, max_points);   set g.cap[j] / g.lim[2j+k] ...
 *     boundary_grid_enforce_caps(&g); boundary_grid_enforce_end_limits(&g);
 *     boundary_grid_balance(&g); boundary_grid_finish(&g); boundary_grid_free(&g);
 * Every function returns 0 or the negative code of h->fail (message already recorded).
 */
#ifndef NOFFSET_PLUGIN_BOUNDARY_GRID_H
#define NOFFSET_PLUGIN_BOUNDARY_GRID_H

#include <noffset/noffset.h>

typedef struct boundary_grid {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    nof_idx nb_input;   /* entities when the grid was made: their pieces are re-ordered */
    nof_idx ent_cap;    /* capacity of the per-entity arrays below */
    double *cap;        /* per entity: longest allowed length (HUGE_VAL: none) */
    double *lim;        /* per entity end k (vertex bverts[2j+k]): longest allowed length
                         * of the edge touching that vertex (HUGE_VAL: none) */
    nof_idx *next;      /* next piece of the same original entity, a -> b order */
    uint32_t *version;  /* bumped at every change of an entity (stale heap entries) */
    nof_idx pt_cap;     /* capacity of the incidence lists below */
    nof_idx **inc;      /* per point: incident entities */
    int32_t *ninc, *cinc;
    int64_t max_points; /* budget: fail with NOF_EALGO beyond this many points */
    double balance_slack; /* balancing accepts ratios up to 2 (1 + slack); 0 after init */
} boundary_grid;

int boundary_grid_init(boundary_grid *g, const nof_host *h, nof_stage *st, nof_mesh *m,
                       int64_t max_points);
void boundary_grid_free(boundary_grid *g);

/* Sets cap[j] of every entity to its hglob from the host's sizing (the host caps hglob by
 * the maxedgelength of the regions on both sides); a hglob that is not positive is refused
 * naming the boundary.  `who` prefixes messages. */
int boundary_grid_load_hglob(boundary_grid *g, const char *who);

/* Euclidean length of entity j (floating point; for sizes, never for decisions of
 * topology). */
double boundary_grid_length(const nof_mesh *m, nof_idx j);
/* Longest allowed length of entity j: min of its cap and its two end limits. */
double boundary_grid_allowed(const boundary_grid *g, nof_idx j);

/* Replaces entity j by k >= 2 equal pieces (points interpolated from its end points).
 * Entity j keeps the first piece; the others are appended.  *last (optional) receives the
 * piece that ends at the old second vertex. */
int boundary_grid_subdivide(boundary_grid *g, nof_idx j, int32_t k, nof_idx *last);

/* Splits entity j at the parameters ts[0] < ... < ts[k-2] in (0, 1) into k pieces
 * (pieces linked by g->next from j; *last as in boundary_grid_subdivide). */
int boundary_grid_split_many(boundary_grid *g, nof_idx j, int32_t k, const double *ts,
                             nof_idx *last);

/* Splits every edge longer than its cap into the fewest equal pieces that fit. */
int boundary_grid_enforce_caps(boundary_grid *g);
/* Halves the edge at a limited end until the piece touching the vertex fits: the pieces
 * grow by factors of two away from the vertex. */
int boundary_grid_enforce_end_limits(boundary_grid *g);
/* Splits until any two edges sharing a vertex differ by at most a factor of 2
 * (times 1 + g->balance_slack).  The
 * shortest edge is processed first (binary heap); it halves every neighbour longer than
 * twice itself at the shared vertex until the piece there fits.  New pieces are longer
 * than the edge being processed, so a processed edge is never split again and the loop
 * ends: every edge stays at least as long as the shortest edge it started with. */
int boundary_grid_balance(boundary_grid *g);
/* Re-orders the entities so that the pieces of each original entity are consecutive
 * and in a -> b order (original entity order kept); entities added after init follow. */
int boundary_grid_finish(boundary_grid *g);

/* Figures of the current grid: longest length / allowed length over all edges, and the
 * largest length ratio of two edges sharing a vertex (1 when none). */
void boundary_grid_stats(const boundary_grid *g, double *max_over_allowed, double *max_ratio);

/* Sorts the entities incident to point v counter-clockwise by the direction in which
 * they leave v (exact: half-plane test, then orient2d).  out must hold g->ninc[v]. */
void boundary_grid_sorted_incidence(const boundary_grid *g, nof_idx v, nof_idx *out);
/* The other vertex of entity j than v. */
nof_idx boundary_grid_other(const nof_mesh *m, nof_idx j, nof_idx v);
/* Region on the counter-clockwise side of entity j as seen leaving v (the region of the
 * wedge that starts at j when turning counter-clockwise around v). */
int32_t boundary_grid_ccw_region(const nof_mesh *m, nof_idx j, nof_idx v);

#endif
