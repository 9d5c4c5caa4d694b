/* 3d-deltri (thesis 4.3.1, 3D-Triangulation): the Delaunay tetrahedralisation of the
 * mesh's points, and for a 3D geometry a conforming boundary recovery.
 *
 * Points only (no boundary triangles): the Delaunay tetrahedralisation of all points,
 * region 0 (pipelines/3d-delaunay.json).
 *
 * Geometry: the surface triangles (the boundary entities) are recovered as Delaunay faces
 * by Steiner points ON them (conforming, Shewchuk's approach): the points are inserted in
 * a box three times the bounding box; a surface triangle that is missing, or whose
 * equatorial sphere holds one of the two apexes next to it, has its longest edge bisected;
 * a fold edge (its surface triangles not coplanar) that is missing or whose diametral
 * sphere holds a vertex around it is bisected.  A bisection splits every surface triangle
 * at that edge, so the surface stays conforming.  Then every triangle is a Delaunay face
 * with an empty equatorial sphere and every fold edge has an empty diametral sphere.
 * Regions are labelled by flooding from the region points without crossing the surface;
 * the outside (and holes) is removed.  The surface triangles are written back as boundary
 * entities with their regions on both sides and locked faces on the elements.
 */
#include <noffset/delaunay3d.h>
#include <noffset/noffset.h>

#include "deltri_recover.h"

enum { P_MAXSTEINER, P_BOX, P_HGLOB };

static const nof_param_decl params[] = {
    [P_MAXSTEINER] = {"maxsteiner", NOF_PT_INT, "", .def = 2000000, .min = 0, .max = 1e9,
                      .doc = "budget of Steiner points for the boundary recovery"},
    [P_BOX] = {"box", NOF_PT_REAL, "", .def = 3.0, .min = 1.01, .max = 1e6,
               .doc = "size of the enclosing box relative to the bounding box"},
    [P_HGLOB] = {"hglob", NOF_PT_BOOL, "", .def = 1,
                 .doc = "bisect surface edges longer than the sizing's hglob at their marker"},
};

static int points_only(const nof_host *h, nof_stage *st, nof_mesh *m, nof_dt3 *dt)
{
    int rc = h->dt3->insert_points(dt, m->xyz, m->np, NULL);
    if (!rc)
        rc = h->dt3->to_mesh(dt, m, 0);
    if (rc)
        return h->fail(st, rc, "%s", h->dt3->error(dt));
    h->log(st, NOF_LOG_INFO, "%d tetrahedra on %d points", (int)m->ne, (int)m->np);
    return 0;
}

static int deltri_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 3)
        return h->fail(st, NOF_EUNSUP, "3d-deltri needs a 3D mesh");
    double t0 = h->wtime();
    if (m->nb == 0) {
        nof_dt3 *dt = h->dt3->create();
        if (!dt)
            return h->fail(st, NOF_ENOMEM, "out of memory");
        int rc = points_only(h, st, m, dt);
        h->dt3->destroy(dt);
        if (!rc) {
            h->report(st, "tetrahedra", m->ne);
            h->report(st, "seconds", h->wtime() - t0);
        }
        return rc;
    }
    nof3d_recover_options opt = {.maxsteiner = h->param_int(st, P_MAXSTEINER),
                                 .box = h->param_real(st, P_BOX),
                                 .use_hglob = h->param_bool(st, P_HGLOB)};
    nof3d_recover_result res = {0};
    int rc = nof3d_recover_surface(h, st, m, &opt, &res);
    if (rc)
        return rc;
    h->log(st, NOF_LOG_INFO, "%d tetrahedra, %d points (%lld Steiner points on the surface), "
           "%d surface triangles (%.3f s)", (int)m->ne, (int)m->np, (long long)res.steiner,
           (int)m->nb, h->wtime() - t0);
    h->report(st, "tetrahedra", m->ne);
    h->report(st, "steiner_points", (double)res.steiner);
    h->report(st, "surface_triangles", m->nb);
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "3d-deltri",
    .version = "1.0",
    .summary = "3D Delaunay tetrahedralisation; for a geometry: conforming recovery of the "
               "surface by Steiner points, regions labelled, outside removed",
    .dims = NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = deltri_run,
};

NOF_PLUGIN_DEFINE(plugin)
