/* 2d-reconnect: normal offsetting without an intersection test (thesis 3.5, module
 * 2D-Reconnect).  The layers grow inside the constrained Delaunay triangulation of the
 * boundary grid: image points (2d-noffset's node creation) are inserted with local
 * reconnection, rejected by a local search when they would intrude the diametral circle
 * of a boundary edge or make a locked front edge non-Delaunay, and each new front edge is
 * locked once it exists (recovered by swapping when it does not).  The growth is in
 * 2d-reconnect_grow.c. */
#include <noffset/noffset.h>

#include "reconnect2d_grow.h"

enum { P_ISOTROPY, P_PROXIMITY, P_SLACK, P_OWN_BASE, P_RECOVER, P_SLIDE };

static const nof_param_decl params[] = {
    [P_ISOTROPY] = {"isotropy", NOF_PT_REAL, "", .def = 1.5, .min = 0.01, .max = 1e6,
                    .doc = "a front edge stops once the layer thickness reaches this multiple "
                           "of its length (the layer has become isotropic)"},
    [P_PROXIMITY] = {"proximity", NOF_PT_REAL, "", .def = 0.5, .min = 0, .max = 10,
                     .doc = "a point closer than this fraction of its layer thickness to a vertex "
                            "or locked edge around it (its cavity) is rejected (0: off)"},
    [P_SLACK] = {"delaunay_slack", NOF_PT_REAL, "", .def = 0.1, .min = 0, .max = 10,
                 .doc = "a point is rejected for making a locked front edge non-Delaunay only when "
                        "the edge's opposite vertex lies deeper than this fraction of the layer "
                        "thickness inside the new circle (0: any violation)"},
    [P_OWN_BASE] = {"own_base_exempt", NOF_PT_BOOL, "", .def = 0,
                     .doc = "the Delaunay rule ignores the front edges at the point's own parent "
                            "(its layer cell's shape at corners; 2d-bmcdt splits them later)"},
    [P_RECOVER] = {"recover", NOF_PT_BOOL, "", .def = 1,
                   .doc = "recover a new front edge by swapping when the reconnection did not "
                          "make it (else the front stops there)"},
    [P_SLIDE] = {"slide", NOF_PT_BOOL, "", .def = 1,
                 .doc = "a chain end next to a boundary that does not grow moves along it"},
};

static int reconnect_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    reconnect2d_options opt;
    opt.isotropy = h->param_real(st, P_ISOTROPY);
    opt.proximity = h->param_real(st, P_PROXIMITY);
    opt.slack = h->param_real(st, P_SLACK);
    opt.own_base_free = h->param_bool(st, P_OWN_BASE);
    opt.recover = h->param_bool(st, P_RECOVER);
    opt.slide = h->param_bool(st, P_SLIDE);
    reconnect2d_figures f;
    double t0 = h->wtime();
    int rc = reconnect2d_grow(h, st, m, &opt, &f);
    if (rc)
        return rc;
    int32_t rejected =
        f.rej_region + f.rej_diametral + f.rej_delaunay + f.rej_duplicate + f.rej_proximity;
    h->log(st, NOF_LOG_INFO,
           "2d-reconnect: %d layers, %d points inserted, %d rejected (%d region, %d diametral, "
           "%d Delaunay, %d proximity, %d on a vertex or edge); front edges: %d locked, %d recovered by "
           "swapping, %d lost (%.3f s)",
           (int)f.max_layer, (int)f.inserted, (int)rejected, (int)f.rej_region,
           (int)f.rej_diametral, (int)f.rej_delaunay, (int)f.rej_proximity, (int)f.rej_duplicate, (int)f.locked_auto,
           (int)f.locked_swapped, (int)f.lost, h->wtime() - t0);
    h->report(st, "points_inserted", f.inserted);
    h->report(st, "points_rejected", rejected);
    h->report(st, "rejected_region", f.rej_region);
    h->report(st, "rejected_diametral", f.rej_diametral);
    h->report(st, "rejected_delaunay", f.rej_delaunay);
    h->report(st, "rejected_proximity", f.rej_proximity);
    h->report(st, "rejected_duplicate", f.rej_duplicate);
    h->report(st, "front_edges_geometry", f.front_edges0);
    h->report(st, "front_edges_locked", f.locked_auto + f.locked_swapped);
    h->report(st, "front_edges_recovered", f.locked_swapped);
    h->report(st, "front_edges_lost", f.lost);
    h->report(st, "isotropic_stops", f.isotropic);
    h->report(st, "collapses", f.collapses);
    h->report(st, "terminated_lines", f.terminated);
    h->report(st, "split_edges", f.split_edges);
    h->report(st, "wall_slides", f.wall_slides);
    h->report(st, "max_layer", f.max_layer);
    h->report(st, "triangles", m->ne);
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-reconnect",
    .version = "1.0",
    .summary = "normal offsetting inside the boundary grid's CDT with local reconnection, no "
               "intersection test (thesis 3.5)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = reconnect_run,
};

NOF_PLUGIN_DEFINE(plugin)
