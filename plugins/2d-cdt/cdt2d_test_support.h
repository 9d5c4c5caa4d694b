/* Test support of the 2d-cdt and 2d-conforming unit tests: small PSLGs, running a stage
 * and exact checks of the result (validity, conformity, Delaunay, Gabriel) by brute force
 * with the host's predicates.  Header-only: each test program includes it once. */
#ifndef CDT2D_TEST_SUPPORT_H
#define CDT2D_TEST_SUPPORT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "host/host.h"
#include "mesh/mesh.h"

/* Appends the closed polygon xy[0..n-1] (counter-clockwise) as segments with `marker`,
 * region `inside` on the left and `outside` on the right; returns the first point id. */
static inline nof_idx cdt_test_polygon(nof_mesh *m, int n, const double *xy, int32_t marker,
                                       int32_t inside, int32_t outside)
{
    nof_idx first = m->np;
    for (int i = 0; i < n; i++)
        if (nof_mesh_add_point(m, xy + 2 * i, NOF_LAYER_NONE, NOF_NONE,
                               NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL))
            return NOF_NONE;
    for (int i = 0; i < n; i++) {
        nof_idx v[2] = {first + i, first + (i + 1) % n};
        if (nof_mesh_add_boundary(m, v, marker, inside, outside, NOF_BF_GEOMETRY, NULL))
            return NOF_NONE;
    }
    return first;
}

/* Runs p on m; *figure (optional) receives the figure `key` the stage reported. */
static inline int cdt_test_run(const nof_plugin *p, const char *params, nof_mesh *m, char *msg,
                               size_t msglen, const char *key, double *figure)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(p, params, NULL, m, &err);
    if (!st) {
        snprintf(msg, msglen, "%s", err.msg);
        return err.code ? err.code : NOF_EINVAL;
    }
    int rc = p->run(nof_host_get(), st, m);
    snprintf(msg, msglen, "%s", nof_stage_error(st));
    if (key && figure)
        *figure = nof_stage_figure(st, key);
    nof_stage_destroy(st);
    return rc;
}

/* The first violated property of the mesh, or NULL: triangles counter-clockwise,
 * adjacency symmetric, every boundary entity an element edge with its region on the
 * left, (delaunay) no point strictly inside a circumcircle, (gabriel) none strictly
 * inside a boundary entity's diametral circle.  why holds details. */
static inline const char *cdt_test_violation(const nof_mesh *m, int delaunay, int gabriel,
                                             char *why, size_t whylen)
{
    const nof_predicates *pr = nof_host_get()->pred;
    const double *x = m->xyz;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 3 * t;
        if (!(pr->orient2d(x + 2 * v[0], x + 2 * v[1], x + 2 * v[2]) > 0)) {
            snprintf(why, whylen, "triangle %d", (int)t);
            return "triangle not counter-clockwise";
        }
        for (int f = 0; f < 3; f++) {
            nof_idx n = m->adj[3 * t + f];
            if (n != NOF_NONE && m->adj[n] != 3 * t + f) {
                snprintf(why, whylen, "triangle %d face %d", (int)t, f);
                return "adjacency not symmetric";
            }
        }
        if (delaunay)
            for (nof_idx p = 0; p < m->np; p++)
                if (pr->incircle(x + 2 * v[0], x + 2 * v[1], x + 2 * v[2], x + 2 * p) > 0) {
                    snprintf(why, whylen, "point %d in triangle %d's circle", (int)p, (int)t);
                    return "not Delaunay";
                }
    }
    for (nof_idx j = 0; j < m->nb; j++) {
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        int found = 0;
        for (nof_idx t = 0; t < m->ne && !found; t++)
            for (int f = 0; f < 3; f++) {
                nof_idx u = m->elem[3 * t + (f + 1) % 3], w = m->elem[3 * t + (f + 2) % 3];
                if ((u == a && w == b && m->eregion[t] == m->bregion[2 * j]) ||
                    (u == b && w == a && m->eregion[t] == m->bregion[2 * j + 1]))
                    found = 1;
            }
        if (!found && !(m->bregion[2 * j] == NOF_NONE && m->bregion[2 * j + 1] == NOF_NONE)) {
            snprintf(why, whylen, "entity %d (%d-%d)", (int)j, (int)a, (int)b);
            return "boundary entity is no element edge with its regions";
        }
        if (gabriel)
            for (nof_idx p = 0; p < m->np; p++)
                if (pr->in_diametral(2, x + 2 * a, x + 2 * b, x + 2 * p) > 0) {
                    snprintf(why, whylen, "point %d in entity %d's circle", (int)p, (int)j);
                    return "boundary edge not Gabriel";
                }
    }
    return NULL;
}

static inline double cdt_test_area(const nof_mesh *m, int32_t region)
{
    double s = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        if (m->eregion[t] == region)
            s += nof_mesh_element_measure(m, t);
    return s;
}

#endif
