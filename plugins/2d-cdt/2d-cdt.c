/* 2d-cdt: the constrained Delaunay triangulation of the input PSLG.  Every boundary
 * entity is a constraint (kept as an edge, split only where an input point lies on it),
 * the exterior and the holes are removed, each triangle carries the region of its area
 * (region points first, then the regions recorded on the boundary entities). */
#include <noffset/noffset.h>

#include "cdt2d_build.h"

static int cdt_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    double t0 = h->wtime();
    nof_dt2 *dt = NULL;
    int rc = cdt2d_build(h, st, m, &dt);
    if (rc)
        return rc;
    nof_idx nb_before = m->nb;
    /* with boundary entities they are rewritten as the locked edges (identical unless an
     * input point split one); a plain point set keeps none */
    rc = h->dt2->export_mesh(dt, m, m->nb > 0 ? NOF_DT2_EXPORT_BOUNDARY : 0);
    if (rc)
        rc = h->fail(st, rc, "%s", h->dt2->error(dt));
    h->dt2->destroy(dt);
    if (rc)
        return rc;
    if (m->nb != nb_before)
        h->log(st, NOF_LOG_INFO, "input points split %d boundary segment(s)",
               (int)(m->nb - nb_before));
    h->log(st, NOF_LOG_INFO, "%d triangles on %d points, %d boundary segments (%.3f s)",
           (int)m->ne, (int)m->np, (int)m->nb, h->wtime() - t0);
    h->report(st, "triangles", m->ne);
    h->report(st, "points", m->np);
    h->report(st, "segments", m->nb);
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-cdt",
    .version = "1.0",
    .summary = "constrained Delaunay triangulation of the 2D geometry, regions labelled, "
               "exterior and holes removed",
    .dims = NOF_DIM_2D,
    .nparams = 0,
    .params = NULL,
    .run = cdt_run,
};

NOF_PLUGIN_DEFINE(plugin)
