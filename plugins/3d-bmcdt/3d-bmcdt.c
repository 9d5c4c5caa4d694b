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
#include "3d-bmcdt_sliver.h"

enum { P_MAXSTEINER, P_BOX, P_SLIVER, P_SLIVER_ANGLE, P_SLIVER_DEVIATION };

static const nof_param_decl params[] = {
    [P_MAXSTEINER] = {"maxsteiner", NOF_PT_INT, "", .def = 2000000, .min = 0, .max = 1e9,
                      .doc = "budget of Steiner points on the surface; the stage fails with a "
                             "message when it is exhausted"},
    [P_BOX] = {"box", NOF_PT_REAL, "", .def = 3.0, .min = 1.01, .max = 1e6,
               .doc = "size of the enclosing box relative to the bounding box"},
    [P_SLIVER] = {"sliver_suppression", NOF_PT_BOOL, "", .def = 0,
                  .doc = "remove slivers by flips that accept small local deviations from "
                         "Delaunay (thesis 4.7); off: the output is exactly Delaunay"},
    [P_SLIVER_ANGLE] = {"sliver_min_dihedral", NOF_PT_REAL, "deg", .def = 10.0, .min = 0.0,
                        .max = 60.0,
                        .doc = "sliver criterion: a tetrahedron whose smallest dihedral angle "
                               "is below this is flipped away where the deviation bound allows"},
    [P_SLIVER_DEVIATION] = {"sliver_max_deviation", NOF_PT_REAL, "", .def = 0.04, .min = 0.0,
                            .max = 0.045,
                            .doc = "largest accepted depth (r - |q - centre|) of a vertex q inside "
                                   "a neighbour's circumsphere, relative to that tetrahedron's "
                                   "longest edge (noffset check --allow sliver-deviations "
                                   "accepts up to 0.05; the margin covers rounding)"},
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
    if (h->param_bool(st, P_SLIVER)) {
        bmcdt_sliver_options so = {.min_dihedral = h->param_real(st, P_SLIVER_ANGLE),
                                   .max_deviation = h->param_real(st, P_SLIVER_DEVIATION),
                                   .maxpasses = 10};
        bmcdt_sliver_result sr;
        if ((rc = bmcdt_suppress_slivers(h, st, m, &so, &sr)))
            return rc;
        h->log(st, NOF_LOG_INFO, "slivers below %g deg: %lld -> %lld (%lld 2-3 and %lld 3-2 "
               "flips, %d passes); smallest dihedral %.3f -> %.3f deg, 1st percentile %.3f -> "
               "%.3f deg; tetrahedra with a point in their circumsphere: %lld (%lld pairs), "
               "deepest %.3g of the longest edge",
               so.min_dihedral, (long long)sr.before.slivers, (long long)sr.after.slivers,
               (long long)sr.flips23, (long long)sr.flips32, sr.passes, sr.before.min_dihedral,
               sr.after.min_dihedral, sr.before.p1_dihedral, sr.after.p1_dihedral,
               (long long)sr.after.deviation_tets, (long long)sr.after.deviation_pairs,
               sr.after.max_deviation);
        if (sr.after.forbidden_tets) /* cannot happen: every flip was tested for it */
            h->log(st, NOF_LOG_WARN, "%lld tetrahedra with a deviation that is no sliver "
                   "deviation", (long long)sr.after.forbidden_tets);
        h->report(st, "slivers_before", (double)sr.before.slivers);
        h->report(st, "slivers_after", (double)sr.after.slivers);
        h->report(st, "min_dihedral_before", sr.before.min_dihedral);
        h->report(st, "min_dihedral_after", sr.after.min_dihedral);
        h->report(st, "p1_dihedral_before", sr.before.p1_dihedral);
        h->report(st, "p1_dihedral_after", sr.after.p1_dihedral);
        h->report(st, "sliver_flips", (double)(sr.flips23 + sr.flips32));
        h->report(st, "deviation_tetrahedra", (double)sr.after.deviation_tets);
        h->report(st, "deviation_pairs", (double)sr.after.deviation_pairs);
        h->report(st, "max_deviation", sr.after.max_deviation);
        h->report(st, "tetrahedra", m->ne);
    }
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
