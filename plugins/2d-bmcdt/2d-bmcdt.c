/* 2d-bmcdt (thesis 3.4, module 2D-Delaunay): the layered mesh becomes a Box-Method-
 * Conforming Delaunay Triangulation (Definition 2.5).  The points and the locked
 * boundary entities (geometry segments and normal-offsetting front edges) are
 * triangulated as a constrained Delaunay triangulation - what edge flips of the
 * layered mesh give - and locked edges are then split until every one is a Delaunay edge
 * and every interface / boundary edge has an empty diametral circle (bmcdt_engine.h).
 * Splitting a front edge disturbs its layer and usually the next ones ("point
 * propagation", Fig. 3.10): the report counts the points and the layers they touched. */
#include <noffset/noffset.h>

#include "bmcdt_engine.h"

enum { P_MARGIN, P_MAX_POINTS };

static const nof_param_decl bmcdt_params[] = {
    [P_MARGIN] = {"endpoint_margin", NOF_PT_REAL, "", .def = 0.25, .min = 0.05, .max = 1.0 / 3,
                  .doc = "a locked edge is split at the projection of the point intruding it, "
                         "unless that falls within this fraction of its length from an end "
                         "point: then at the midpoint"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 50000000, .min = 3, .max = 2000000000,
                      .doc = "budget: fail instead of creating more points than this in total"},
};

static int bmcdt_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-bmcdt: the mesh is %dD, expected 2D", (int)m->dim);
    if (m->np < 3)
        return h->fail(st, NOF_EGEOM, "2d-bmcdt: the mesh has %d points, needs at least 3",
                       (int)m->np);
    const int64_t budget = h->param_int(st, P_MAX_POINTS);
    if (budget < m->np)
        return h->fail(st, NOF_EINVAL, "2d-bmcdt: max_points = %lld is below the %d points "
                       "of the input", (long long)budget, (int)m->np);
    const nof_idx np0 = m->np;
    bmcdt_engine e;
    double t0 = h->wtime();
    int rc = bmcdt_engine_init(&e, h, st, m, h->param_real(st, P_MARGIN), (nof_idx)budget);
    double t1 = h->wtime();
    if (rc == 0)
        rc = bmcdt_engine_restore_all(&e);
    double t2 = h->wtime();
    if (rc == 0)
        rc = bmcdt_engine_label(&e, m);
    double t3 = h->wtime();
    h->log(st, NOF_LOG_DEBUG, "2d-bmcdt: triangulation %.2f ms, BMCD %.2f ms, labels %.2f ms",
           1e3 * (t1 - t0), 1e3 * (t2 - t1), 1e3 * (t3 - t2));
    nof_idx fronts = 0, kept = 0;
    if (rc == 0) {
        bmcdt_engine_front_kept(&e, m, &fronts, &kept);
        double t4 = h->wtime();
        rc = bmcdt_engine_export(&e, m);
        h->log(st, NOF_LOG_DEBUG, "2d-bmcdt: front count %.2f ms, export %.2f ms",
               1e3 * (t4 - t3), 1e3 * (h->wtime() - t4));
    }
    if (rc == 0) {
        const bmcdt_counts *c = &e.counts;
        const int32_t layers = bmcdt_engine_layers_disturbed(&e);
        h->log(st, NOF_LOG_INFO,
               "2d-bmcdt: %d points added (%d on interfaces/boundaries, %d on front edges "
               "in %d layers); %d of %d front edges kept; %d triangles",
               (int)c->points, (int)c->on_geometry, (int)c->on_fronts, (int)layers, (int)kept,
               (int)fronts, (int)m->ne);
        if (c->unsplittable)
            h->log(st, NOF_LOG_WARN,
                   "2d-bmcdt: %d locked edges violate the BMCD but could not be split",
                   (int)c->unsplittable);
        h->report(st, "points_before", np0);
        h->report(st, "points_added", c->points);
        h->report(st, "points_on_geometry", c->on_geometry);
        h->report(st, "points_on_fronts", c->on_fronts);
        h->report(st, "layers_disturbed", layers);
        h->report(st, "front_edges", fronts);
        h->report(st, "front_edges_kept", kept);
        h->report(st, "front_edges_kept_fraction", fronts ? (double)kept / fronts : 1.0);
        h->report(st, "kinked_splits", c->kinks);
        h->report(st, "unsplittable_edges", c->unsplittable);
        h->report(st, "triangles", m->ne);
    }
    bmcdt_engine_free(&e);
    return rc;
}

static const nof_plugin bmcdt_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-bmcdt",
    .version = "1.0",
    .summary = "Delaunisation: constrained DT with locked front edges, locked edges split "
               "until the mesh is a BMCDT",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(bmcdt_params),
    .params = bmcdt_params,
    .run = bmcdt_run,
};
NOF_PLUGIN_DEFINE(bmcdt_plugin)
