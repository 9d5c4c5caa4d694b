/* 2d-refine-curvature (thesis 3.6.2, module 2D-RefineCurvature; the sizing's `refine`
 * switch).  At every convex corner of a front - a vertex P where two boundary edges bound
 * a wedge of a region X with an interior angle 2 phi < pi and a front grows into X from
 * both edges - the first image point P' must not intrude the diametral circle of either
 * edge PR, or the anisotropic mesh cannot be Delaunay there (Fig. 3.13).  That limits
 * the edges touching P to 2 h / sin(2 phi) (the general formula of
 * refine_curvature_corner_limits for unequal h on the two edges).  The edge at P is
 * halved until it fits, which grades the grid by factors of two away from the corner,
 * and, with balancing on, neighbours are re-balanced.  Straight runs (2 phi = pi) and
 * reflex corners (2 phi > pi, where P' moves away from PR) are not refined. */
#include <math.h>
#include <stdlib.h>

#include <noffset/noffset.h>

#include "../2d-boundary/2d-boundary_grid.h"
#include "2d-refine-curvature_corner.h"

enum { P_REFINE, P_BALANCE, P_SAFETY, P_MAX_POINTS };

static const nof_param_decl refine_params[] = {
    [P_REFINE] = {"refine", NOF_PT_BOOL, "", .def = 1,
                  .doc = "when given, overrides the sizing's refine switch (false: the stage "
                         "does nothing)"},
    [P_BALANCE] = {"balance", NOF_PT_BOOL, "", .def = 1,
                   .doc = "when given, overrides the sizing's balance switch used to re-balance "
                          "after refining"},
    [P_SAFETY] = {"safety", NOF_PT_REAL, "", .def = 1.0, .min = 0.01, .max = 1.0,
                  .doc = "fraction of the limiting length 2 h / sin(2 phi) the edges are cut "
                         "to (1: the limiting case itself)"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 10000000, .min = 1,
                      .max = 2000000000,
                      .doc = "budget: fail instead of creating more points than this"},
};

typedef struct corner_stats {
    long corners;  /* convex front corners found */
    double min_limit;
} corner_stats;

static void unit_direction(const nof_mesh *m, nof_idx from, nof_idx to, double t[2])
{
    const double dx = m->xyz[2 * to] - m->xyz[2 * from], dy = m->xyz[2 * to + 1] - m->xyz[2 * from + 1];
    const double l = hypot(dx, dy);
    t[0] = dx / l;
    t[1] = dy / l;
}

/* hloc of entity j for a front growing into region x, or 0 when no front grows there. */
static int front_hloc(const nof_host *h, nof_stage *st, const nof_mesh *m, nof_idx j, int32_t x,
                      double *hloc)
{
    nof_boundary_sizing s;
    int rc = h->sizing_boundary(st, m->bmarker[j], m->bregion[2 * j], m->bregion[2 * j + 1], x, &s);
    if (rc)
        return h->fail(st, rc, "2d-refine-curvature: no sizing for boundary marker %d",
                       (int)m->bmarker[j]);
    if (s.grows && !(s.hloc > 0))
        return h->fail(st, NOF_EINVAL,
                       "2d-refine-curvature: hloc = %g at boundary marker %d must be positive",
                       s.hloc, (int)m->bmarker[j]);
    *hloc = s.grows ? s.hloc : 0;
    return 0;
}

/* Sets the end limits of the edges at the convex front corners around vertex v. */
static int limit_corners_at(boundary_grid *g, nof_idx v, double safety, nof_idx *sorted,
                            corner_stats *cs)
{
    const nof_host *h = g->h;
    const nof_mesh *m = g->m;
    const int32_t n = g->ninc[v];
    if (n < 2)
        return 0;
    boundary_grid_sorted_incidence(g, v, sorted);
    for (int32_t i = 0; i < n; i++) {
        const nof_idx e = sorted[i], f = sorted[(i + 1) % n];
        const int32_t x = boundary_grid_ccw_region(m, e, v);
        if (x == NOF_NONE)
            continue;
        const nof_idx pe = boundary_grid_other(m, e, v), pf = boundary_grid_other(m, f, v);
        /* convex wedge from e counter-clockwise to f: f strictly left of e (exact) */
        if (!(h->pred->orient2d(m->xyz + 2 * v, m->xyz + 2 * pe, m->xyz + 2 * pf) > 0))
            continue;
        double he, hf;
        int rc = front_hloc(h, g->st, m, e, x, &he);
        if (rc == 0)
            rc = front_hloc(h, g->st, m, f, x, &hf);
        if (rc)
            return rc;
        if (he == 0 || hf == 0)
            continue;
        double te[2], tf[2], le, lf;
        unit_direction(m, v, pe, te);
        unit_direction(m, v, pf, tf);
        if (refine_curvature_corner_limits(te, tf, he, hf, &le, &lf))
            continue;
        cs->corners++;
        le *= safety;
        lf *= safety;
        const int end_e = m->bverts[2 * e] == v ? 0 : 1, end_f = m->bverts[2 * f] == v ? 0 : 1;
        if (le < g->lim[2 * e + end_e])
            g->lim[2 * e + end_e] = le;
        if (lf < g->lim[2 * f + end_f])
            g->lim[2 * f + end_f] = lf;
        cs->min_limit = fmin(cs->min_limit, fmin(le, lf));
    }
    return 0;
}

static int refine_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-refine-curvature: the mesh is %dD, expected 2D",
                       (int)m->dim);
    nof_global_sizing gs;
    int rc = h->sizing_global(st, &gs);
    if (rc)
        return h->fail(st, rc, "2d-refine-curvature: no global sizing");
    const int refine = h->param_is_set(st, P_REFINE) ? h->param_bool(st, P_REFINE) : gs.refine != 0;
    const int balance = h->param_is_set(st, P_BALANCE) ? h->param_bool(st, P_BALANCE)
                                                       : gs.balance != 0;
    const double safety = h->param_real(st, P_SAFETY);
    const int64_t max_points = h->param_int(st, P_MAX_POINTS);
    if (max_points < m->np)
        return h->fail(st, NOF_EINVAL,
                       "2d-refine-curvature: max_points = %lld is below the %d points of the "
                       "input",
                       (long long)max_points, (int)m->np);
    if (!refine) {
        h->log(st, NOF_LOG_INFO, "2d-refine-curvature: refine is off, grid left alone");
        h->report(st, "corners", 0);
        h->report(st, "points_added", 0);
        return 0;
    }

    const nof_idx edges_before = m->nb, points_before = m->np;
    boundary_grid g;
    corner_stats cs = {0, HUGE_VAL};
    nof_idx *sorted = NULL;
    rc = boundary_grid_init(&g, h, st, m, max_points);
    nof_idx maxdeg = 1;
    for (nof_idx v = 0; rc == 0 && v < m->np; v++)
        maxdeg = g.ninc[v] > maxdeg ? g.ninc[v] : maxdeg;
    if (rc == 0 && !(sorted = malloc((size_t)maxdeg * sizeof *sorted)))
        rc = h->fail(st, NOF_ENOMEM, "2d-refine-curvature: out of memory");
    const nof_idx np_input = m->np;
    for (nof_idx v = 0; rc == 0 && v < np_input; v++)
        rc = limit_corners_at(&g, v, safety, sorted, &cs);
    if (rc == 0)
        rc = boundary_grid_enforce_end_limits(&g);
    const nof_idx points_for_corners = m->np - points_before;
    if (rc == 0 && balance)
        rc = boundary_grid_balance(&g);
    if (rc == 0)
        rc = boundary_grid_finish(&g);
    if (rc == 0) {
        double over, ratio;
        boundary_grid_stats(&g, &over, &ratio);
        h->log(st, NOF_LOG_INFO,
               "2d-refine-curvature: %ld convex front corners, shortest limit %.4g um; "
               "%d -> %d boundary edges (%d points at corners, %d for balance %s); longest "
               "corner edge / limit %.4g; largest neighbour ratio %.4g",
               cs.corners, cs.corners ? cs.min_limit : 0.0, (int)edges_before, (int)m->nb,
               (int)points_for_corners, (int)(m->np - points_before - points_for_corners),
               balance ? "on" : "off", over, ratio);
        h->report(st, "corners", (double)cs.corners);
        h->report(st, "edges_before", edges_before);
        h->report(st, "edges_after", m->nb);
        h->report(st, "points_added", m->np - points_before);
        h->report(st, "max_neighbour_ratio", ratio);
    }
    free(sorted);
    boundary_grid_free(&g);
    return rc;
}

static const nof_plugin refine_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-refine-curvature",
    .version = "1.0",
    .summary = "refines the boundary grid at convex front corners to 2 h / sin(2 phi)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(refine_params),
    .params = refine_params,
    .run = refine_run,
};

NOF_PLUGIN_DEFINE(refine_plugin)
