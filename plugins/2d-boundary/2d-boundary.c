/* 2d-boundary (thesis 3.6, module 2D-Boundary): the 1D grid on every boundary and
 * interface.  Every segment is cut into the fewest equal pieces no longer than its hglob
 * (the host caps hglob by the maxedgelength of the regions on both sides); with balancing
 * on, edges sharing a vertex - along a polyline or at a junction of three regions - are
 * then split until their lengths differ by at most a factor of two, the shorter edge
 * grading its neighbours by halving towards it.  Input vertices are never moved. */
#include <math.h>

#include <noffset/noffset.h>

#include "2d-boundary_grid.h"

enum { P_BALANCE, P_MAX_POINTS };

static const nof_param_decl boundary_params[] = {
    [P_BALANCE] = {"balance", NOF_PT_BOOL, "", .def = 1,
                   .doc = "when given, overrides the sizing's balance switch: neighbouring "
                          "boundary edges differ by at most a factor of 2"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 10000000, .min = 1,
                      .max = 2000000000,
                      .doc = "budget: fail instead of creating more points than this"},
};

static int boundary_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-boundary: the mesh is %dD, expected 2D", (int)m->dim);
    nof_global_sizing gs;
    int rc = h->sizing_global(st, &gs);
    if (rc)
        return h->fail(st, rc, "2d-boundary: no global sizing");
    const int balance = h->param_is_set(st, P_BALANCE) ? h->param_bool(st, P_BALANCE)
                                                       : gs.balance != 0;
    const int64_t max_points = h->param_int(st, P_MAX_POINTS);
    if (max_points < m->np)
        return h->fail(st, NOF_EINVAL,
                       "2d-boundary: max_points = %lld is below the %d points of the input",
                       (long long)max_points, (int)m->np);

    const nof_idx edges_before = m->nb, points_before = m->np;
    boundary_grid g;
    rc = boundary_grid_init(&g, h, st, m, max_points);
    if (rc == 0)
        rc = boundary_grid_load_hglob(&g, "2d-boundary");
    double over_before = 0, ratio_before = 1;
    if (rc == 0)
        boundary_grid_stats(&g, &over_before, &ratio_before);
    if (rc == 0)
        rc = boundary_grid_enforce_caps(&g);
    const nof_idx points_from_hglob = m->np - points_before;
    if (rc == 0 && balance)
        rc = boundary_grid_balance(&g);
    if (rc == 0)
        rc = boundary_grid_finish(&g);
    if (rc == 0) {
        double over = 0, ratio = 1;
        boundary_grid_stats(&g, &over, &ratio);
        h->log(st, NOF_LOG_INFO,
               "2d-boundary: %d -> %d boundary edges (%d points for hglob, %d for balance "
               "%s); longest edge / hglob %.4g (was %.4g); largest neighbour ratio %.4g "
               "(was %.4g)",
               (int)edges_before, (int)m->nb, (int)points_from_hglob,
               (int)(m->np - points_before - points_from_hglob), balance ? "on" : "off", over,
               over_before, ratio, ratio_before);
        h->report(st, "edges_before", edges_before);
        h->report(st, "edges_after", m->nb);
        h->report(st, "points_added", m->np - points_before);
        h->report(st, "max_edge_over_hglob", over);
        h->report(st, "max_neighbour_ratio", ratio);
    }
    boundary_grid_free(&g);
    return rc;
}

static const nof_plugin boundary_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-boundary",
    .version = "1.0",
    .summary = "1D boundary grid: segments cut to hglob, neighbours balanced to a factor 2",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(boundary_params),
    .params = boundary_params,
    .run = boundary_run,
};

NOF_PLUGIN_DEFINE(boundary_plugin)
