#include "pipeline/prepare.h"

#include <noffset/delaunay2d.h>

#include "delaunay2d/delaunay2d.h"

static int32_t side_label(const struct nof_dt2_api *k, const nof_dt2 *dt, nof_idx t)
{
    return k->is_infinite(dt, t) ? NOF_NONE : k->tri_label(dt, t);
}

/* A label no region uses: marks areas that no region point reached. */
#define UNSET_LABEL INT32_MIN

int nof_prepare_geometry_named(nof_mesh *m, const char *path, nof_error *err)
{
    if (m->dim != 2 || m->nb == 0)
        return 0;
    const struct nof_dt2_api *k = &nof_dt2_table;
    nof_dt2 *dt = NULL;
    char msg[512] = "";
    int rc = k->import_mesh(m, 0, &dt, msg, sizeof msg);
    if (rc)
        return nof_error_set(err, rc, "%s: %s", path, msg[0] ? msg : "cannot triangulate");
    for (nof_idx s = 0; s < m->nseeds && rc == 0; s++) {
        /* each region point alone: find what it reaches */
        const double *x = m->seed_xyz + 2 * s;
        int32_t where;
        nof_idx h = k->locate(dt, x, NOF_NONE, &where);
        if (h < 0 || where == NOF_DT2_OUTSIDE) {
            if (m->seed_region[s] != NOF_NONE)
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s: region point %d (%g, %g) of region %d lies outside "
                                   "the geometry",
                                   path, (int)s + 1, x[0], x[1], m->seed_region[s]);
        } else if (m->seed_region[s] != NOF_NONE &&
                   (where == NOF_DT2_ON_VERTEX ||
                    (where == NOF_DT2_ON_EDGE && k->edge_locked(dt, h, NULL, NULL)))) {
            rc = nof_error_set(err, NOF_EGEOM,
                               "%s: region point %d (%g, %g) lies on a segment or vertex",
                               path, (int)s + 1, x[0], x[1]);
        }
    }
    nof_idx unused = 0;
    if (rc == 0)
        rc = k->label_regions(dt, 1, m->seed_xyz, m->seed_region, m->nseeds, UNSET_LABEL, &unused);
    if (rc == 0 && unused > 0) {
        /* find the culprit: a region point that fell into the exterior or into an area
         * already claimed by an earlier point */
        for (nof_idx s = 0; s < m->nseeds; s++) {
            const double *x = m->seed_xyz + 2 * s;
            int32_t where;
            nof_idx h = k->locate(dt, x, NOF_NONE, &where);
            if (h < 0)
                continue;
            int32_t lab = k->tri_label(dt, h / 3);
            if (lab == m->seed_region[s])
                continue;
            if (lab == NOF_NONE && m->seed_region[s] != NOF_NONE) {
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s: region %d is not closed: its region point (%g, %g) "
                                   "can be reached from the outside without crossing a segment",
                                   path, m->seed_region[s], x[0], x[1]);
                break;
            }
            if (lab != UNSET_LABEL) {
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s: region points of regions %d and %d (%g, %g) lie in "
                                   "the same area",
                                   path, lab, m->seed_region[s], x[0], x[1]);
                break;
            }
        }
    }
    if (rc == 0) {
        nof_idx nt = k->ntriangles(dt);
        for (nof_idx t = 0; t < nt; t++)
            if (!k->is_infinite(dt, t) && k->tri_label(dt, t) == UNSET_LABEL) {
                const double *a = k->vertex_xy(dt, k->tri_vertex(dt, t, 0));
                const double *b = k->vertex_xy(dt, k->tri_vertex(dt, t, 1));
                const double *c = k->vertex_xy(dt, k->tri_vertex(dt, t, 2));
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s: the area enclosed by segments around (%g, %g) has no "
                                   "region point",
                                   path, (a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3);
                break;
            }
    }
    for (nof_idx j = 0; j < m->nb && rc == 0; j++) {
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        nof_idx h = k->find_edge(dt, a, b);
        if (h == NOF_NONE) {
            rc = nof_error_set(err, NOF_EGEOM, "%s: segment %d is split by a vertex", path,
                               (int)j + 1);
            break;
        }
        m->bregion[2 * j] = side_label(k, dt, h / 3);
        m->bregion[2 * j + 1] = side_label(k, dt, k->neighbor(dt, h) / 3);
        if (m->bregion[2 * j] == m->bregion[2 * j + 1])
            rc = nof_error_set(err, NOF_EGEOM,
                               "%s: segment %d (%g, %g)-(%g, %g) has the same region %d on "
                               "both sides",
                               path, (int)j + 1, m->xyz[2 * a], m->xyz[2 * a + 1], m->xyz[2 * b],
                               m->xyz[2 * b + 1], m->bregion[2 * j]);
    }
    k->destroy(dt);
    return rc;
}

int nof_prepare_geometry(nof_mesh *m, nof_error *err)
{
    return nof_prepare_geometry_named(m, "geometry", err);
}
