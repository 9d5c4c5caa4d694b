/* Test support shared by the unit tests of 2d-boundary, 2d-refine-curvature and 2d-thin:
 * building small PSLGs, running a plugin on them, and checking the properties every
 * boundary grid must have (exactly, with the host's predicates).  Header-only: each test
 * program includes it once. */
#ifndef NOFFSET_BOUNDARY_TEST_SUPPORT_H
#define NOFFSET_BOUNDARY_TEST_SUPPORT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "2d-boundary_grid.h"
#include "host/host.h"
#include "loader/loader.h"
#include "mesh/mesh.h"

/* A 2D mesh with the given points (input vertices) and segments
 * {a, b, marker, left, right}. */
static inline nof_mesh *support_pslg(int np, const double (*xy)[2], int ns, const int (*seg)[5])
{
    nof_mesh *m = nof_mesh_new(2);
    if (!m)
        return NULL;
    for (int i = 0; i < np; i++)
        if (nof_mesh_add_point(m, xy[i], NOF_LAYER_NONE, NOF_NONE,
                               NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL))
            goto fail;
    for (int j = 0; j < ns; j++) {
        const nof_idx v[2] = {seg[j][0], seg[j][1]};
        if (nof_mesh_add_boundary(m, v, seg[j][2], seg[j][3], seg[j][4],
                                  NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL))
            goto fail;
    }
    return m;
fail:
    nof_mesh_free(m);
    return NULL;
}

/* Runs plugin p on m with the given params and sizing JSON.  Returns the plugin's code;
 * *msg (optional) receives a copy of the stage's error message. */
static inline int support_run(const nof_plugin *p, const char *params, const char *sizing, nof_mesh *m,
                       char *msg, size_t msglen)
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
    nof_stage_destroy(st);
    return rc;
}

static inline double support_len(const nof_mesh *m, nof_idx j)
{
    const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
    return hypot(b[0] - a[0], b[1] - a[1]);
}

/* Exact: do the closed segments ab and cd share a point other than a common end point? */
static inline int support_segments_conflict(const nof_predicates *pr, const double *a, const double *b,
                                     const double *c, const double *d)
{
    const int share_ac = a[0] == c[0] && a[1] == c[1], share_ad = a[0] == d[0] && a[1] == d[1];
    const int share_bc = b[0] == c[0] && b[1] == c[1], share_bd = b[0] == d[0] && b[1] == d[1];
    const double o1 = pr->orient2d(a, b, c), o2 = pr->orient2d(a, b, d);
    const double o3 = pr->orient2d(c, d, a), o4 = pr->orient2d(c, d, b);
    if (o1 == 0 && o2 == 0) { /* collinear: overlap beyond a shared end point? */
        const int ax = a[0] != b[0] ? 0 : 1;
        double lo1 = fmin(a[ax], b[ax]), hi1 = fmax(a[ax], b[ax]);
        double lo2 = fmin(c[ax], d[ax]), hi2 = fmax(c[ax], d[ax]);
        double lo = fmax(lo1, lo2), hi = fmin(hi1, hi2);
        return lo < hi || (lo == hi && !(share_ac || share_ad || share_bc || share_bd));
    }
    if ((share_ac || share_ad || share_bc || share_bd))
        return 0; /* not collinear and sharing an end point: they meet only there */
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
        return 1;
    /* touching: an end point on the other segment */
#define ON_SEG(p, q, r) ((r)[0] >= fmin((p)[0], (q)[0]) && (r)[0] <= fmax((p)[0], (q)[0]) && \
                         (r)[1] >= fmin((p)[1], (q)[1]) && (r)[1] <= fmax((p)[1], (q)[1]))
    if ((o1 == 0 && ON_SEG(a, b, c)) || (o2 == 0 && ON_SEG(a, b, d)) ||
        (o3 == 0 && ON_SEG(c, d, a)) || (o4 == 0 && ON_SEG(c, d, b)))
        return 1;
#undef ON_SEG
    return 0;
}

/* Number of conflicting pairs of boundary entities (crossing, overlapping, a vertex
 * inside another edge, duplicate point positions used by edges). */
static inline long support_pslg_conflicts(const nof_mesh *m)
{
    const nof_predicates *pr = nof_host_get()->pred;
    long bad = 0;
    for (nof_idx i = 0; i < m->nb; i++) {
        const double *a = m->xyz + 2 * m->bverts[2 * i], *b = m->xyz + 2 * m->bverts[2 * i + 1];
        if (a[0] == b[0] && a[1] == b[1])
            bad++;
        for (nof_idx j = i + 1; j < m->nb; j++) {
            const double *c = m->xyz + 2 * m->bverts[2 * j],
                         *d = m->xyz + 2 * m->bverts[2 * j + 1];
            if (fmax(c[0], d[0]) < fmin(a[0], b[0]) || fmin(c[0], d[0]) > fmax(a[0], b[0]) ||
                fmax(c[1], d[1]) < fmin(a[1], b[1]) || fmin(c[1], d[1]) > fmax(a[1], b[1]))
                continue;
            if (support_segments_conflict(pr, a, b, c, d))
                bad++;
        }
    }
    return bad;
}

/* Largest ratio of the lengths of two boundary edges sharing a vertex. */
static inline double support_max_neighbour_ratio(const nof_mesh *m)
{
    double *lo = malloc((size_t)m->np * sizeof *lo), *hi = malloc((size_t)m->np * sizeof *hi);
    for (nof_idx v = 0; v < m->np; v++) {
        lo[v] = HUGE_VAL;
        hi[v] = 0;
    }
    for (nof_idx j = 0; j < m->nb; j++) {
        const double l = support_len(m, j);
        for (int k = 0; k < 2; k++) {
            const nof_idx v = m->bverts[2 * j + k];
            lo[v] = fmin(lo[v], l);
            hi[v] = fmax(hi[v], l);
        }
    }
    double r = 1;
    for (nof_idx v = 0; v < m->np; v++)
        if (hi[v] > 0 && lo[v] < HUGE_VAL && hi[v] / lo[v] > r)
            r = hi[v] / lo[v];
    free(lo);
    free(hi);
    return r;
}

/* Every point of `before` with NOF_PF_INPUT is in `after` at the same index, same place,
 * still flagged input.  Returns the number of violations. */
static inline long support_inputs_kept(const nof_mesh *before, const nof_mesh *after)
{
    long bad = 0;
    for (nof_idx i = 0; i < before->np; i++) {
        if (!(before->pflags[i] & NOF_PF_INPUT))
            continue;
        if (i >= after->np || !(after->pflags[i] & NOF_PF_INPUT) ||
            after->xyz[2 * i] != before->xyz[2 * i] ||
            after->xyz[2 * i + 1] != before->xyz[2 * i + 1])
            bad++;
    }
    return bad;
}

/* Every point is used by a boundary edge and every edge keeps a marker / region pair /
 * flags / input segment (bfacet) combination that existed in `before`.  Returns the number of violations. */
static inline long support_grid_consistent(const nof_mesh *before, const nof_mesh *after)
{
    long bad = 0;
    char *used = calloc((size_t)after->np + 1, 1);
    for (nof_idx j = 0; j < after->nb; j++) {
        used[after->bverts[2 * j]] = used[after->bverts[2 * j + 1]] = 1;
        int found = 0;
        for (nof_idx i = 0; i < before->nb && !found; i++)
            found = before->bmarker[i] == after->bmarker[j] &&
                    before->bregion[2 * i] == after->bregion[2 * j] &&
                    before->bregion[2 * i + 1] == after->bregion[2 * j + 1] &&
                    before->bflags[i] == after->bflags[j] &&
                    (!before->bfacet || before->bfacet[i] == after->bfacet[j]);
        bad += !found;
    }
    for (nof_idx v = 0; v < after->np; v++)
        bad += !used[v];
    free(used);
    return bad;
}

/* A plugin of the build tree ($BUILD/plugins/<name>.so, BUILD defaulting to "build"),
 * loaded through the host's loader; NULL with a message on stderr when it is missing. */
static inline const nof_plugin *support_load_plugin(const char *name)
{
    static int loader_ready = 0;
    nof_error err = {0};
    if (!loader_ready) {
        if (nof_loader_init(&err)) {
            fprintf(stderr, "loader: %s\n", err.msg);
            return NULL;
        }
        loader_ready = 1;
    }
    const char *build = getenv("BUILD");
    char path[4096];
    snprintf(path, sizeof path, "%s/plugins/%s.so", build && *build ? build : "build", name);
    const nof_loaded_plugin *lp = NULL;
    if (nof_loader_load(path, &lp, &err)) {
        fprintf(stderr, "cannot load %s: %s\n", path, err.msg);
        return NULL;
    }
    return lp->desc;
}

/* Closest point q of p on segment ab (floating point). */
static inline void support_closest(const double *a, const double *b, const double *p, double q[2])
{
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double u = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    q[0] = a[0] + u * dx;
    q[1] = a[1] + u * dy;
}

/* Largest distance of a vertex of the marker-mk edges of mesh a from the marker-mk
 * polyline of mesh b (one direction of the Hausdorff distance of the two faces). */
static inline double support_face_distance(const nof_mesh *a, const nof_mesh *b, int mk)
{
    double worst = 0;
    for (nof_idx i = 0; i < a->nb; i++) {
        if (a->bmarker[i] != mk)
            continue;
        for (int k = 0; k < 2; k++) {
            const double *p = a->xyz + 2 * a->bverts[2 * i + k];
            double best = HUGE_VAL;
            for (nof_idx j = 0; j < b->nb; j++) {
                if (b->bmarker[j] != mk)
                    continue;
                double q[2];
                support_closest(b->xyz + 2 * b->bverts[2 * j], b->xyz + 2 * b->bverts[2 * j + 1], p, q);
                best = fmin(best, hypot(q[0] - p[0], q[1] - p[1]));
            }
            worst = fmax(worst, best);
        }
    }
    return worst;
}

/* For every vertex P of face `from` with x in [x0, x1] and the face `to` closer than
 * `near`: the distance from the foot of P on `to` to the nearest vertex of `to` (0 when
 * P has a partner exactly across).  Returns the worst; *count (optional) gets the number
 * of points looked at. */
static inline double support_partner_offset(const nof_mesh *m, int from, int to, double x0, double x1,
                                     double near, long *count)
{
    double worst = 0;
    long n = 0;
    char *on = calloc((size_t)m->np + 1, 1);
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bmarker[j] == from)
            on[m->bverts[2 * j]] = on[m->bverts[2 * j + 1]] = 1;
    for (nof_idx p = 0; p < m->np; p++) {
        const double *xp = m->xyz + 2 * p;
        if (!on[p] || xp[0] < x0 || xp[0] > x1)
            continue;
        double best = HUGE_VAL, foot[2] = {0, 0};
        for (nof_idx j = 0; j < m->nb; j++) {
            if (m->bmarker[j] != to)
                continue;
            double q[2];
            support_closest(m->xyz + 2 * m->bverts[2 * j], m->xyz + 2 * m->bverts[2 * j + 1], xp, q);
            const double d = hypot(q[0] - xp[0], q[1] - xp[1]);
            if (d < best) {
                best = d;
                foot[0] = q[0];
                foot[1] = q[1];
            }
        }
        if (!(best < near))
            continue;
        n++;
        double nearest = HUGE_VAL;
        for (nof_idx j = 0; j < m->nb; j++)
            if (m->bmarker[j] == to)
                for (int k = 0; k < 2; k++) {
                    const double *v = m->xyz + 2 * m->bverts[2 * j + k];
                    nearest = fmin(nearest, hypot(v[0] - foot[0], v[1] - foot[1]));
                }
        worst = fmax(worst, nearest);
    }
    free(on);
    if (count)
        *count = n;
    return worst;
}

/* 2d-boundary's work done with the shared engine, for tests of the later stages: hglob
 * caps, then balancing.  p is the plugin whose stage context is used.  0 or an error. */
static inline int support_discretise(const nof_plugin *p, nof_mesh *m, const char *sizing)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(p, NULL, sizing, m, &err);
    if (!st)
        return err.code ? err.code : NOF_EINVAL;
    boundary_grid g;
    int rc = boundary_grid_init(&g, nof_host_get(), st, m, 100000000);
    if (rc == 0)
        rc = boundary_grid_load_hglob(&g, "test");
    if (rc == 0)
        rc = boundary_grid_enforce_caps(&g);
    if (rc == 0)
        rc = boundary_grid_balance(&g);
    if (rc == 0)
        rc = boundary_grid_finish(&g);
    boundary_grid_free(&g);
    nof_stage_destroy(st);
    return rc;
}

/* ---- random rectilinear layouts: nx x ny cells (up to 5 x 5) with region ids 1..3;
 * every cell side between different regions (or the outside) is a segment with marker
 * support_pair_marker(left, right) (0 = outside), named "b<marker>"; regions "r1".."r3".
 * Deterministic pseudo-random numbers (one LCG per test program). */

static uint64_t support_rng_state = 0x2d0b0a9d5eedULL;

static inline double support_uniform(void)
{
    support_rng_state = support_rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(support_rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static inline int support_below(int n) { return (int)(support_uniform() * n) % n; }

/* 10^[lo, hi] */
static inline double support_log_uniform(double lo, double hi)
{
    return pow(10, lo + (hi - lo) * support_uniform());
}

static inline int support_pair_marker(int a, int b) /* a, b in 0..3, 0 = outside */
{
    return a < b ? 1 + 4 * a + b : 1 + 4 * b + a;
}

typedef struct support_layout {
    int nx, ny;
    double x[6], y[6];
    int cell[5][5]; /* region id 1..3 */
} support_layout;

static inline int support_cell_region(const support_layout *L, int i, int j)
{
    return i < 0 || j < 0 || i >= L->nx || j >= L->ny ? NOF_NONE : L->cell[i][j];
}

static inline nof_mesh *support_layout_mesh(const support_layout *L)
{
    nof_mesh *m = nof_mesh_new(2);
    if (!m)
        return NULL;
    nof_idx id[6][6];
    for (int i = 0; i <= L->nx; i++)
        for (int j = 0; j <= L->ny; j++)
            id[i][j] = NOF_NONE;
    /* edges between cells of different regions (or the outside) */
    for (int dir = 0; dir < 2; dir++)
        for (int i = 0; i <= L->nx; i++)
            for (int j = 0; j <= L->ny; j++) {
                /* dir 0: horizontal edge (i,j)-(i+1,j): below cell (i,j-1), above (i,j)
                 * dir 1: vertical edge (i,j)-(i,j+1): left cell (i-1,j), right (i,j) */
                if ((dir == 0 && i == L->nx) || (dir == 1 && j == L->ny))
                    continue;
                const int p = dir == 0 ? support_cell_region(L, i, j) : support_cell_region(L, i - 1, j);
                const int q =
                    dir == 0 ? support_cell_region(L, i, j - 1) : support_cell_region(L, i, j);
                if (p == q)
                    continue;
                const int ia = i, ja = j, ib = dir == 0 ? i + 1 : i, jb = dir == 0 ? j : j + 1;
                nof_idx v[2];
                const int ij[2][2] = {{ia, ja}, {ib, jb}};
                for (int k = 0; k < 2; k++) {
                    nof_idx *slot = &id[ij[k][0]][ij[k][1]];
                    if (*slot == NOF_NONE) {
                        const double xy[2] = {L->x[ij[k][0]], L->y[ij[k][1]]};
                        if (nof_mesh_add_point(m, xy, NOF_LAYER_NONE, NOF_NONE,
                                               NOF_PF_INPUT | NOF_PF_BOUNDARY, slot))
                            goto fail;
                    }
                    v[k] = *slot;
                }
                /* a -> b runs +x (dir 0: left side is above = p) or +y (dir 1: left side
                 * is x smaller = p) */
                const int mk = support_pair_marker(p == NOF_NONE ? 0 : p, q == NOF_NONE ? 0 : q);
                if (nof_mesh_add_boundary(m, v, mk, p, q, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL))
                    goto fail;
            }
    char name[32];
    for (int r = 1; r <= 3; r++) {
        snprintf(name, sizeof name, "r%d", r);
        if (nof_mesh_add_region(m, r, name, r == 2 ? "Oxide" : "Silicon"))
            goto fail;
    }
    for (int a = 0; a <= 3; a++)
        for (int b = a + 1; b <= 3; b++) {
            snprintf(name, sizeof name, "b%d", support_pair_marker(a, b));
            if (nof_mesh_add_boundary_info(m, support_pair_marker(a, b), name,
                                           a ? NOF_BK_INTERFACE : NOF_BK_ARTIFICIAL))
                goto fail;
        }
    return m;
fail:
    nof_mesh_free(m);
    return NULL;
}

static inline void support_random_layout(support_layout *L)
{
    L->nx = 1 + support_below(4);
    L->ny = 1 + support_below(4);
    L->x[0] = L->y[0] = 0;
    for (int i = 1; i <= L->nx; i++)
        L->x[i] = L->x[i - 1] + support_log_uniform(-3, 0);
    for (int j = 1; j <= L->ny; j++)
        L->y[j] = L->y[j - 1] + support_log_uniform(-3, 0);
    for (int i = 0; i < L->nx; i++)
        for (int j = 0; j < L->ny; j++)
            L->cell[i][j] = 1 + support_below(3);
}

#endif
