/* Test support shared by the unit tests of 2d-bmcdt and 2d-refine: layered meshes as
 * 2D-Noffset leaves them (points with layer and parent, locked front edges, geometry
 * segments), running a plugin on them, and the framework's exact BMCDT verdict.
 * Header-only: each test program includes it once. */
#ifndef NOFFSET_BMCDT_TEST_SUPPORT_H
#define NOFFSET_BMCDT_TEST_SUPPORT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "check/check.h"
#include "host/host.h"
#include "mesh/mesh.h"

/* Deterministic uniform numbers in [0, 1). */
static double support_rand(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (*state >> 8) / 16777216.0;
}

/* The boundary entities of a stack whose layer k has the points k (nx + 1) + i,
 * i = 0 .. nx, and whose top face the points top0 + i: the bottom face (marker 1), the
 * top face (marker 3) and the sides (marker 2, cut at the layers) as geometry segments of
 * region 1, the front edges of layers 1..K as locked pure constraints (NOF_BF_FRONT). */
static void support_stack_entities(nof_mesh *m, int nx, int K, nof_idx top0)
{
    const int cols = nx + 1;
    for (int i = 0; i < nx; i++) {
        nof_idx v[2] = {i, i + 1};
        nof_mesh_add_boundary(m, v, 1, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
        nof_idx w[2] = {top0 + i + 1, top0 + i};
        nof_mesh_add_boundary(m, w, 3, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    }
    for (int k = 0; k <= K; k++) {
        nof_idx up_r[2] = {k * cols + nx, k < K ? (k + 1) * cols + nx : top0 + nx};
        nof_idx dn_l[2] = {k < K ? (k + 1) * cols : top0, k * cols};
        nof_mesh_add_boundary(m, up_r, 2, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
        nof_mesh_add_boundary(m, dn_l, 2, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    }
    for (int k = 1; k <= K; k++)
        for (int i = 0; i < nx; i++) {
            nof_idx v[2] = {k * cols + i, k * cols + i + 1};
            nof_mesh_add_boundary(m, v, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
        }
}

/* A W x H box (region 1, material Silicon) with K layers grown from its bottom face
 * (marker 1): column points x_i = i W / nx, layer k at y_k = h (f^k - 1) / (f - 1), the
 * top face (marker 3) cut at the same x_i, the sides (marker 2) cut at the layer heights.
 * Layer points (not on the sides) are moved sideways by up to jitter * W / nx.  Front
 * edges of layers 1..K are locked pure constraints (NOF_BF_FRONT). */
static nof_mesh *support_layered_box(int nx, int K, double W, double H, double h, double f,
                                     double jitter, unsigned seed)
{
    nof_mesh *m = nof_mesh_new(2);
    if (!m)
        return NULL;
    nof_mesh_add_region(m, 1, "silicon", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "interface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "sides", NOF_BK_ARTIFICIAL);
    nof_mesh_add_boundary_info(m, 3, "top", NOF_BK_CONTACT);
    const int cols = nx + 1;
    double y = 0, t = h;
    for (int k = 0; k <= K; k++) {
        for (int i = 0; i <= nx; i++) {
            double x[2] = {W * i / nx, y};
            if (k > 0 && i > 0 && i < nx)
                x[0] += jitter * (2 * support_rand(&seed) - 1) * W / nx;
            nof_mesh_add_point(m, x, k, k ? (k - 1) * cols + i : NOF_NONE,
                               k ? NOF_PF_FRONT : NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
        }
        y += t;
        t *= f;
    }
    const nof_idx top0 = m->np;
    for (int i = 0; i <= nx; i++) {
        double x[2] = {W * i / nx, H};
        nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
    }
    support_stack_entities(m, nx, K, top0);
    double s[2] = {W / 2, (y + H) / 2};
    nof_mesh_add_seed(m, s, 1);
    return m;
}

/* Runs plugin p on m; returns its code, *msg receives the stage's message. */
static int support_run(const nof_plugin *p, const char *params, const char *sizing, nof_mesh *m,
                       char *msg, size_t msglen, double *figure, const char *key)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(p, params, sizing, m, &err);
    if (!st) {
        if (msg)
            snprintf(msg, msglen, "%s", err.msg);
        return err.code ? err.code : NOF_EINVAL;
    }
    int rc = p->run(nof_host_get(), st, m);
    if (msg)
        snprintf(msg, msglen, "%s", nof_stage_error(st));
    if (figure && key)
        *figure = nof_stage_figure(st, key);
    nof_stage_destroy(st);
    return rc;
}

/* The framework verifier's verdict on m (1 = BMCDT); *obtuse and *max_angle optional. */
static int support_is_bmcdt(const nof_mesh *m, int64_t *obtuse, double *max_angle,
                            int64_t *negative_box)
{
    nof_check_options o = {0};
    nof_check_report r;
    nof_error err = {0};
    int rc = nof_check_mesh(m, &o, &r, &err);
    int ok = rc == 0 && r.bmcdt == 1;
    if (rc == 0 && !ok)
        fprintf(stderr, "check: valid %d conforming %d delaunay %d (%lld elements) boundary "
                        "%d (%lld), missing entities %lld\n",
                (int)r.valid, (int)r.conforming, (int)r.delaunay, (long long)r.delaunay_elements,
                (int)r.boundary_spheres, (long long)r.boundary_violations,
                (long long)r.missing_boundary_entities);
    if (rc)
        fprintf(stderr, "check failed: %s\n", err.msg);
    if (obtuse)
        *obtuse = r.obtuse;
    if (max_angle)
        *max_angle = r.max_angle;
    if (negative_box)
        *negative_box = r.box_negative_interior + r.box_negative_halves;
    nof_check_report_free(&r);
    return ok;
}

#endif
