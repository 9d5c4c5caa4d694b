/* Helpers for the unit tests of 2d-noffset and 2d-triangulation (header only, included
 * by their test_*.c): building PSLGs, running a plugin in a stage context, loading the
 * other plugin of the flow from the build tree, and the exact validity verdict. */
#ifndef NOFFSET2D_TESTUTIL_H
#define NOFFSET2D_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check.h"
#include "host/host.h"
#include "loader/loader.h"
#include "mesh/mesh.h"

static nof_idx tu_point(nof_mesh *m, double x, double y)
{
    double p[2] = {x, y};
    nof_idx id = NOF_NONE;
    if (nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, &id))
        return NOF_NONE;
    return id;
}

/* segment a->b cut into `pieces` equal sub-segments (new points in between) */
static int tu_segment(nof_mesh *m, nof_idx a, nof_idx b, int32_t marker, int32_t left,
                      int32_t right, int pieces)
{
    nof_idx prev = a;
    for (int i = 1; i <= pieces; i++) {
        nof_idx cur = b;
        if (i < pieces) {
            double t = (double)i / pieces;
            const double *pa = &m->xyz[2 * a], *pb = &m->xyz[2 * b];
            double x = pa[0] + t * (pb[0] - pa[0]), y = pa[1] + t * (pb[1] - pa[1]);
            double p[2] = {x, y};
            if (nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_BOUNDARY, &cur))
                return -1;
        }
        nof_idx v[2] = {prev, cur}, id;
        if (nof_mesh_add_boundary(m, v, marker, left, right, NOF_BF_GEOMETRY, &id))
            return -1;
        prev = cur;
    }
    return 0;
}

/* closed polygon through the points v[0..n-1], each side cut into pieces */
static int tu_loop(nof_mesh *m, const nof_idx *v, int n, int32_t marker, int32_t left,
                   int32_t right, int pieces)
{
    for (int i = 0; i < n; i++)
        if (tu_segment(m, v[i], v[(i + 1) % n], marker, left, right, pieces))
            return -1;
    return 0;
}

/* Runs plugin p on m; returns the stage (caller destroys it) and *rc. */
static nof_stage *tu_run(const nof_plugin *p, nof_mesh *m, const char *params,
                         const char *sizing, int *rc)
{
    nof_error err;
    memset(&err, 0, sizeof err);
    nof_stage *st = nof_stage_create(p, params, sizing, m, &err);
    if (!st) {
        fprintf(stderr, "stage: %s\n", err.msg);
        *rc = err.code ? err.code : -1;
        return NULL;
    }
    *rc = p->run(nof_host_get(), st, m);
    if (*rc)
        fprintf(stderr, "%s: %s\n", p->name, nof_stage_error(st));
    return st;
}

/* The other plugin of the flow, from $BUILD/plugins (built by `make` before the tests). */
static const nof_plugin *tu_load(const char *name)
{
    nof_error err;
    memset(&err, 0, sizeof err);
    static int init;
    if (!init && nof_loader_init(&err)) {
        fprintf(stderr, "loader: %s\n", err.msg);
        return NULL;
    }
    init = 1;
    char path[512];
    const char *b = getenv("BUILD");
    snprintf(path, sizeof path, "%s/plugins/%s.so", b ? b : "build", name);
    const nof_loaded_plugin *lp;
    if (nof_loader_load(path, &lp, &err)) {
        fprintf(stderr, "loader: %s\n", err.msg);
        return NULL;
    }
    return lp->desc;
}

/* Exact verdict: 1 when m is a valid, conforming mesh of geometry g. */
static int tu_valid_conforming(const nof_mesh *m, const nof_mesh *g)
{
    nof_check_options o;
    memset(&o, 0, sizeof o);
    o.checks = NOF_CHECK_VALIDITY | NOF_CHECK_CONFORMITY;
    o.geometry = g;
    nof_check_report r;
    nof_error err;
    memset(&err, 0, sizeof err);
    int rc = nof_check_mesh(m, &o, &r, &err);
    int ok = rc == 0 && r.valid == 1 && r.conforming == 1;
    if (!ok) {
        if (rc)
            fprintf(stderr, "check: %s\n", err.msg);
        else
            nof_check_report_print(&r, stderr);
    }
    nof_check_report_free(&r);
    return ok;
}

/* Sum of the triangle areas (cells must have been split). */
static double tu_area(const nof_mesh *m, int32_t region)
{
    double s = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        if (region == NOF_NONE || m->eregion[t] == region)
            s += nof_mesh_element_measure(m, t);
    return s;
}

#endif
