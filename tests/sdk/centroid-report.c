/* An out-of-tree plugin, built by tests/sdk/sdk.sh against a staged install with only
 *     cc -shared -fPIC $(pkg-config --cflags noffset) centroid-report.c -o centroid-report.so
 * It reports the centroid and bounding box of the points and may translate the geometry
 * so that its centroid sits at the origin: a real, small use of parameters, logging,
 * figures and mesh access through the ABI. */
#include <math.h>

#include <noffset/noffset.h>

enum { P_CENTER };

static const nof_param_decl params[] = {
    [P_CENTER] = {"center", NOF_PT_BOOL, "", .def = 0,
                  .doc = "move the points so that their centroid is the origin"},
};

static int centroid_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->np == 0)
        return h->fail(st, NOF_EGEOM, "the mesh has no points");
    double c[3] = {0, 0, 0};
    for (nof_idx i = 0; i < m->np; i++)
        for (int k = 0; k < m->dim; k++)
            c[k] += m->xyz[(size_t)m->dim * i + k];
    for (int k = 0; k < m->dim; k++)
        c[k] /= m->np;
    h->report(st, "centroid_x", c[0]);
    h->report(st, "centroid_y", c[1]);
    h->log(st, NOF_LOG_INFO, "centroid of %d points: (%g, %g)", m->np, c[0], c[1]);
    if (h->param_bool(st, P_CENTER)) {
        for (nof_idx i = 0; i < m->np; i++)
            for (int k = 0; k < m->dim; k++)
                m->xyz[(size_t)m->dim * i + k] -= c[k];
        for (nof_idx i = 0; i < m->nseeds; i++)
            for (int k = 0; k < m->dim; k++)
                m->seed_xyz[(size_t)m->dim * i + k] -= c[k];
    }
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "centroid-report",
    .version = "0.1",
    .summary = "reports the centroid of the points, optionally moves it to the origin",
    .dims = NOF_DIM_2D | NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = centroid_run,
};
NOF_PLUGIN_DEFINE(plugin)
