/* 3d-bmcdt (thesis 4.3.4, 3D-BMCDT): restores the Box-Method-conforming Delaunay
 * tetrahedralisation after stages that inserted points with the constrained Delaunay kernel
 * or flipped (3d-refine), by the thesis' second method: the Delaunay construction is run
 * again with all points and the surface triangles as constraints.
 *
 * The points are tetrahedralised from scratch and the surface (the boundary entities) is
 * recovered conformingly by 3d-deltri's engine (deltri_recover.c): surface triangles that
 * are missing or not Delaunay with an empty equatorial sphere, and fold edges whose
 * diametral sphere is not empty, are refined by bisection on the surface.  Regions are
 * labelled from the region points (from the old elements when there are none).  What the
 * input lacked is reported: its locally non-Delaunay interior faces and the surface
 * triangles whose equatorial sphere held a vertex.
 */
#include <stdlib.h>

#include <noffset/delaunay3d.h>
#include <noffset/noffset.h>

#include "../3d-deltri/deltri_recover.h"

enum { P_MAXSTEINER, P_BOX };

static const nof_param_decl params[] = {
    [P_MAXSTEINER] = {"maxsteiner", NOF_PT_INT, "", .def = 2000000, .min = 0, .max = 1e9,
                      .doc = "budget of Steiner points on the surface; the stage fails with a "
                             "message when it is exhausted"},
    [P_BOX] = {"box", NOF_PT_REAL, "", .def = 3.0, .min = 1.01, .max = 1e6,
               .doc = "size of the enclosing box relative to the bounding box"},
};

/* The input's distance from a BMCDT: interior faces that are not Delaunay (perturbed
 * insphere, as the kernel decides) and locked faces whose equatorial sphere holds one of
 * their two apexes. */
static int measure_input(const nof_host *h, nof_stage *st, const nof_mesh *m,
                         nof_idx *nondelaunay, nof_idx *equatorial)
{
    nof_dt3 *dt = h->dt3->create();
    if (!dt)
        return h->fail(st, NOF_ENOMEM, "out of memory");
    nof_idx structural = 0;
    int rc = h->dt3->from_mesh(dt, m);
    if (!rc)
        rc = h->dt3->validate(dt, 0, &structural);
    if (!rc) /* the structure is sound: now count the faces that are not Delaunay */
        h->dt3->validate(dt, 1, nondelaunay);
    if (rc) {
        rc = h->fail(st, rc, "the input tetrahedra: %s", h->dt3->error(dt));
        h->dt3->destroy(dt);
        return rc;
    }
    *equatorial = 0;
    nof_idx nslots = h->dt3->tet_slots(dt);
    for (nof_idx t = 0; t < nslots; t++) {
        nof_idx v[4], n[4];
        uint32_t lock;
        if (h->dt3->tet(dt, t, v, n, &lock))
            continue;
        for (int f = 0; f < 4; f++) {
            if (!((lock >> f) & 1u))
                continue;
            const double *p[3];
            for (int i = 0, q = 0; i < 4; i++)
                if (i != f)
                    p[q++] = h->dt3->point(dt, v[i]);
            /* each locked face is seen from its tetrahedron on each side: test that side's
             * apex only, so every (face, apex) pair counts once */
            if (h->pred->in_equatorial(p[0], p[1], p[2], h->dt3->point(dt, v[f])) > 0)
                ++*equatorial;
        }
    }
    h->dt3->destroy(dt);
    return 0;
}

static int bmcdt_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 3)
        return h->fail(st, NOF_EUNSUP, "3d-bmcdt needs a 3D mesh");
    if (m->nb == 0)
        return h->fail(st, NOF_EINVAL, "3d-bmcdt needs the surface triangles (boundary "
                       "entities) of a geometry");
    double t0 = h->wtime();
    nof_idx nondelaunay = 0, equatorial = 0, np0 = m->np;
    int rc;
    if (m->ne > 0 && (rc = measure_input(h, st, m, &nondelaunay, &equatorial)))
        return rc;
    nof3d_recover_options opt = {.maxsteiner = h->param_int(st, P_MAXSTEINER),
                                 .box = h->param_real(st, P_BOX), .use_hglob = 0};
    nof3d_recover_result res = {0};
    if ((rc = nof3d_recover_surface(h, st, m, &opt, &res)))
        return rc;
    h->log(st, NOF_LOG_INFO, "input: %d non-Delaunay faces, %d equatorial-sphere violations; "
           "rebuilt: %d tetrahedra, %lld Steiner points on the surface (%.3f s)",
           (int)nondelaunay, (int)equatorial, (int)m->ne, (long long)res.steiner,
           h->wtime() - t0);
    h->report(st, "input_nondelaunay_faces", nondelaunay);
    h->report(st, "input_equatorial_violations", equatorial);
    h->report(st, "steiner_points", (double)res.steiner);
    h->report(st, "points_added", (double)(m->np - np0));
    h->report(st, "tetrahedra", m->ne);
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "3d-bmcdt",
    .version = "1.0",
    .summary = "restores the 3D BMCDT: Delaunay construction re-run on all points with the "
               "surface as constraints, non-Delaunay surface triangles refined",
    .dims = NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = bmcdt_run,
};

NOF_PLUGIN_DEFINE(plugin)
