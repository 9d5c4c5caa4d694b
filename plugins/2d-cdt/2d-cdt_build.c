/* Building and labelling the constrained Delaunay triangulation of a PSLG (see
 * cdt2d_build.h). */
#include "cdt2d_build.h"

#include <stdint.h>
#include <stdlib.h>

/* a label no region uses: an area nothing reached yet */
#define UNSET_LABEL INT32_MIN

/* Floods the region recorded on each side of every constraint into the areas that no
 * region point reached: real regions first, then NOF_NONE sides (holes, exterior). */
static int label_from_sides(const nof_host *h, nof_stage *st, const nof_mesh *m, nof_dt2 *dt)
{
    const nof_dt2_api *k = h->dt2;
    nof_idx n = k->locked_edges(dt, NULL, NULL, 0);
    nof_idx *ab = malloc(sizeof *ab * 2 * (size_t)(n + 1));
    int32_t *tag = malloc(sizeof *tag * (size_t)(n + 1));
    if (!ab || !tag) {
        free(ab);
        free(tag);
        return h->fail(st, NOF_ENOMEM, "out of memory labelling regions");
    }
    k->locked_edges(dt, ab, tag, n);
    for (int holes = 0; holes < 2; holes++)
        for (nof_idx e = 0; e < n; e++) {
            if (tag[e] < 0 || tag[e] >= m->nb)
                continue;
            nof_idx he = k->find_edge(dt, ab[2 * e], ab[2 * e + 1]);
            nof_idx side[2] = {he / 3, k->neighbor(dt, he) / 3};
            for (int s = 0; s < 2; s++) {
                int32_t want = m->bregion[2 * tag[e] + s];
                if ((want == NOF_NONE) == holes && !k->is_infinite(dt, side[s]) &&
                    k->tri_label(dt, side[s]) == UNSET_LABEL)
                    k->flood_label(dt, side[s], want);
            }
        }
    free(ab);
    free(tag);
    return 0;
}

int cdt2d_build(const nof_host *h, nof_stage *st, const nof_mesh *m, nof_dt2 **out)
{
    const nof_dt2_api *k = h->dt2;
    *out = NULL;
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "needs a 2D geometry, got %dD", (int)m->dim);
    if (!k)
        return h->fail(st, NOF_EUNSUP, "the host offers no 2D Delaunay kernel");
    nof_dt2 *dt = NULL;
    char msg[600];
    int rc = k->import_mesh(m, 0, &dt, msg, sizeof msg);
    if (rc)
        return h->fail(st, rc, "%s", msg);
    int32_t single = m->nregions == 1 ? m->regions[0].id : 0;
    if (m->nb == 0 && m->nseeds == 0) {
        /* a plain point set: its convex hull is one region (labels default to 0) */
        if (single != 0 && (rc = k->label_regions(dt, 0, NULL, NULL, 0, single, NULL)))
            rc = h->fail(st, rc, "%s", k->error(dt));
        if (rc)
            k->destroy(dt);
        else
            *out = dt;
        return rc;
    }
    /* without constraints there is no exterior to remove: the convex hull is meshed */
    nof_idx unused = 0;
    rc = k->label_regions(dt, m->nb > 0, m->seed_xyz, m->seed_region, m->nseeds, UNSET_LABEL,
                          &unused);
    int any_region_info = m->nseeds > 0;
    for (nof_idx j = 0; j < m->nb && !any_region_info; j++)
        any_region_info = m->bregion[2 * j] != NOF_NONE || m->bregion[2 * j + 1] != NOF_NONE;
    if (rc)
        rc = h->fail(st, rc, "%s", k->error(dt));
    else if (any_region_info)
        rc = label_from_sides(h, st, m, dt);
    if (unused > 0 && rc == 0)
        h->log(st, NOF_LOG_WARN, "%d region point(s) lie outside the geometry or in an area "
               "labelled before", (int)unused);
    /* a PSLG without any region information is one region; with it, every area touches
     * a constraint whose side says what it is, so nothing is left unlabelled */
    nof_idx nt = k->ntriangles(dt);
    for (nof_idx t = 0; t < nt && rc == 0 && !any_region_info; t++)
        if (!k->is_infinite(dt, t) && k->tri_label(dt, t) == UNSET_LABEL)
            k->flood_label(dt, t, single);
    nof_idx kept = 0;
    for (nof_idx t = 0; t < nt && rc == 0; t++)
        kept += !k->is_infinite(dt, t) && k->tri_label(dt, t) != NOF_NONE;
    if (rc == 0 && kept == 0)
        rc = h->fail(st, NOF_EGEOM, "no triangle is left: the segments enclose no area that a "
                     "region point or a segment side claims");
    if (rc) {
        k->destroy(dt);
        return rc;
    }
    *out = dt;
    return 0;
}
