/* Conformity: boundary entities of the mesh are mesh facets; every segment (2D) / facet
 * triangle (3D) of the geometry is a union of mesh edges / faces; every hull or
 * interface facet lies on the geometry; every element carries the region of the
 * geometry face it lies in (flood fill between geometry facets, seeded by the region
 * points).
 *
 * The one tolerance: a generator rounds the Steiner points it puts on a segment or
 * facet, so "on the segment/facet" means within 1e-10 |s| + 64 eps max|coord| of it
 * (|s| the segment length / the facet's longest edge).  Geometry vertices themselves
 * must be mesh points with identical coordinates. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"

#define NOMEM(c) nof_error_set((c)->err, NOF_ENOMEM, "check: out of memory")

typedef struct pt_key {
    double x[3];
    nof_idx i;
} pt_key;

static int cmp_pt_key(const void *a, const void *b)
{
    const pt_key *p = a, *q = b;
    for (int k = 0; k < 3; k++)
        if (p->x[k] != q->x[k])
            return p->x[k] < q->x[k] ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* First of keys[0..n) with exactly the coordinates x, or n. */
static int64_t find_key(const pt_key *keys, int64_t n, int dim, const double *x)
{
    pt_key k = {{x[0], x[1], dim == 3 ? x[2] : 0.0}, -1};
    int64_t lo = 0, hi = n;
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (cmp_pt_key(&keys[mid], &k) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && memcmp(keys[lo].x, k.x, sizeof k.x) == 0 ? lo : n;
}

/* For every geometry vertex the used mesh point with exactly its coordinates (the lowest
 * index among several), or NOF_NONE: the geometry's few vertices are sorted and every
 * mesh point looked up among them, rather than sorting the mesh's points. */
static nof_idx *match_geometry_points(chk_ctx *c, const nof_mesh *g)
{
    int d = c->dim;
    int64_t n = g->np;
    pt_key *keys = malloc(((size_t)n + 1) * sizeof *keys);
    nof_idx *first = malloc(((size_t)n + 1) * sizeof *first); /* per key position */
    nof_idx *match = malloc(((size_t)n + 1) * sizeof *match); /* per geometry vertex */
    if (!keys || !first || !match) {
        free(keys);
        free(first);
        free(match);
        return NULL;
    }
    for (int64_t i = 0; i < n; i++) {
        const double *x = g->xyz + (size_t)d * i;
        keys[i] = (pt_key){{x[0], x[1], d == 3 ? x[2] : 0.0}, (nof_idx)i};
        first[i] = NOF_NONE;
    }
    qsort(keys, (size_t)n, sizeof *keys, cmp_pt_key);
    for (nof_idx i = 0; i < c->np && n > 0; i++) /* ascending: the first match is the lowest */
        if (c->used[i]) {
            int64_t k = find_key(keys, n, d, chk_point(c, i));
            if (k < n && first[k] == NOF_NONE)
                first[k] = i;
        }
    for (int64_t i = 0; i < n; i++)
        match[i] = first[find_key(keys, n, d, g->xyz + (size_t)d * i)];
    free(keys);
    free(first);
    return match;
}

static void mark_geometry(chk_ctx *c, nof_idx a, nof_idx b, nof_idx d)
{
    nof_idx key[3] = {a, b, d};
    for (int i = 1; i < c->dim; i++)
        for (int j = i; j > 0 && key[j - 1] > key[j]; j--) {
            nof_idx s = key[j];
            key[j] = key[j - 1];
            key[j - 1] = s;
        }
    int64_t f = chk_find_facet(c, key);
    if (f >= 0)
        c->fc[f].on_geometry = 1;
}

/* 2D: walk the mesh edges from a to b through points on the segment. */
static int segment_recovered(chk_ctx *c, nof_idx A, nof_idx B, double M)
{
    const double *a = chk_point(c, A), *b = chk_point(c, B);
    double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy, len = sqrt(len2);
    double tol = 1e-10 * len + 64.0 * DBL_EPSILON * M;
    nof_idx v = A;
    double tv = 0.0;
    for (int64_t steps = 0; v != B && steps <= c->np; steps++) {
        nof_idx best = NOF_NONE;
        double bt = INFINITY;
        for (int64_t p = c->vstart[v]; p < c->vstart[v + 1]; p++) {
            const nof_idx *tvv = c->tv + c->vinc[p] * c->nv;
            for (int k = 0; k < c->nv; k++) {
                nof_idx w = tvv[k];
                double t;
                if (w == B) {
                    t = 1.0;
                } else {
                    const double *x = chk_point(c, w);
                    double ex = x[0] - a[0], ey = x[1] - a[1];
                    t = (ex * dx + ey * dy) / len2;
                    if (!(t > tv && t < 1.0) || fabs(ex * dy - ey * dx) / len > tol)
                        continue;
                }
                if (t > tv && t < bt) {
                    bt = t;
                    best = w;
                }
            }
        }
        if (best == NOF_NONE)
            return 0;
        mark_geometry(c, v, best, NOF_NONE);
        v = best;
        tv = bt;
    }
    return v == B;
}

/* One geometry triangle with its tolerance band (see the file comment). */
typedef struct tri_geom {
    const double *a, *b, *cc;
    double n[3], len, tol, ctr[3], rad, area, L;
} tri_geom;

static void tri_geom_init(tri_geom *g, const double *a, const double *b, const double *cc,
                          double M)
{
    g->a = a;
    g->b = b;
    g->cc = cc;
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = cc[k] - a[k];
        g->ctr[k] = (a[k] + b[k] + cc[k]) / 3.0;
    }
    g->n[0] = u[1] * v[2] - u[2] * v[1];
    g->n[1] = u[2] * v[0] - u[0] * v[2];
    g->n[2] = u[0] * v[1] - u[1] * v[0];
    g->len = sqrt(g->n[0] * g->n[0] + g->n[1] * g->n[1] + g->n[2] * g->n[2]);
    g->area = 0.5 * g->len;
    const double *V[3] = {a, b, cc};
    g->L = g->rad = 0.0;
    for (int k = 0; k < 3; k++) {
        double e = 0.0, d = 0.0;
        for (int q = 0; q < 3; q++) {
            double x = V[(k + 1) % 3][q] - V[k][q];
            e += x * x;
            d += (V[k][q] - g->ctr[q]) * (V[k][q] - g->ctr[q]);
        }
        g->L = fmax(g->L, sqrt(e));
        g->rad = fmax(g->rad, sqrt(d));
    }
    g->tol = 1e-10 * g->L + 64.0 * DBL_EPSILON * M;
}

/* x within tol of the plane and of the inside of the triangle */
static int on_triangle(const tri_geom *g, const double *x)
{
    if (!(g->len > 0))
        return 0;
    double e[3] = {x[0] - g->a[0], x[1] - g->a[1], x[2] - g->a[2]};
    if (fabs(e[0] * g->n[0] + e[1] * g->n[1] + e[2] * g->n[2]) / g->len > g->tol)
        return 0;
    const double *V[3] = {g->a, g->b, g->cc};
    for (int k = 0; k < 3; k++) {
        const double *p = V[k], *r = V[(k + 1) % 3];
        double u[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double w[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
        double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                        u[0] * w[1] - u[1] * w[0]};
        double side = (cr[0] * g->n[0] + cr[1] * g->n[1] + cr[2] * g->n[2]) / g->len;
        double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        if (side < -g->tol * ul)
            return 0;
    }
    return 1;
}

typedef struct facet_gather {
    chk_ctx *c;
    const tri_geom *tg;
    nof_idx *pts;
    int64_t npts, cap;
    int rc;
} facet_gather;

static int gather_visit(void *ctx, nof_idx q)
{
    facet_gather *g = ctx;
    if (!on_triangle(g->tg, chk_point(g->c, q)))
        return 0;
    if (g->npts == g->cap) {
        int64_t cap = g->cap ? 2 * g->cap : 64;
        nof_idx *p = nof_xrealloc_array(g->pts, (size_t)cap, sizeof *p);
        if (!p)
            return g->rc = NOF_ENOMEM;
        g->pts = p;
        g->cap = cap;
    }
    g->pts[g->npts++] = q;
    return 0;
}

static int cmp_idx(const void *a, const void *b)
{
    nof_idx x = *(const nof_idx *)a, y = *(const nof_idx *)b;
    return (x > y) - (x < y);
}

static int in_set(const nof_idx *s, int64_t n, nof_idx v)
{
    return bsearch(&v, s, (size_t)n, sizeof *s, cmp_idx) != NULL;
}

static double tri_area(const double *a, const double *b, const double *cc)
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
    double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                   u[0] * v[1] - u[1] * v[0]};
    return 0.5 * sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

typedef struct tg_by_x {
    double x;
    int64_t k;
} tg_by_x;

static int cmp_tg_x(const void *a, const void *b)
{
    const tg_by_x *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->k > q->k) - (p->k < q->k);
}

/* 3D: the mesh faces lying in one planar geometry facet (its triangles tg[0..n)) cover its
 * area.  A face lies in the facet when its vertices and its centroid do (tolerance).  The
 * facet, not each of its triangles, is the unit: a mesh need not keep the diagonals the
 * facet was cut with. */
static int facet_recovered(chk_ctx *c, const tri_geom *tg, int64_t n, int64_t *stamp,
                           int64_t id, int *rc)
{
    facet_gather g = {.c = c};
    double area = 0.0, slack = 0.0;
    for (int64_t i = 0; i < n && !g.rc; i++) {
        g.tg = &tg[i];
        area += tg[i].area;
        slack += 3.0 * tg[i].L * tg[i].tol;
        chk_grid_ball(&c->grid, tg[i].ctr, tg[i].rad * (1.0 + 1e-9) + 2.0 * tg[i].tol,
                      gather_visit, &g);
    }
    if (g.rc) {
        free(g.pts);
        *rc = NOMEM(c);
        return 0;
    }
    qsort(g.pts, (size_t)g.npts, sizeof *g.pts, cmp_idx);
    /* the facet's triangles by centroid x: a face centroid is tested only against those
     * whose ball can hold it (a geometry that is itself a fine surface mesh has 1e5 of
     * them in one facet) */
    tg_by_x *byx = malloc((size_t)(n ? n : 1) * sizeof *byx);
    if (!byx) {
        free(g.pts);
        *rc = NOMEM(c);
        return 0;
    }
    double reach = 0.0;
    for (int64_t k = 0; k < n; k++) {
        byx[k] = (tg_by_x){tg[k].ctr[0], k};
        reach = fmax(reach, tg[k].rad + 2.0 * tg[k].tol);
    }
    qsort(byx, (size_t)n, sizeof *byx, cmp_tg_x);
    double covered = 0.0;
    for (int64_t i = 0; i < g.npts; i++) {
        nof_idx p = g.pts[i];
        if (i > 0 && p == g.pts[i - 1])
            continue;
        for (int64_t q = c->vstart[p]; q < c->vstart[p + 1]; q++) {
            int64_t t = c->vinc[q];
            for (int f = 0; f < 4; f++) {
                int64_t fi = c->tface[t * 4 + f];
                const chk_facet *F = &c->fc[fi];
                if (stamp[fi] == id || !in_set(g.pts, g.npts, F->v[0]) ||
                    !in_set(g.pts, g.npts, F->v[1]) || !in_set(g.pts, g.npts, F->v[2]))
                    continue;
                stamp[fi] = id;
                const double *A = chk_point(c, F->v[0]), *B = chk_point(c, F->v[1]),
                             *C = chk_point(c, F->v[2]);
                double ctr[3] = {(A[0] + B[0] + C[0]) / 3.0, (A[1] + B[1] + C[1]) / 3.0,
                                 (A[2] + B[2] + C[2]) / 3.0};
                int inside = 0;
                int64_t lo = 0, hi = n;
                while (lo < hi) { /* first triangle with centroid x >= ctr x - reach */
                    int64_t mid = lo + (hi - lo) / 2;
                    if (byx[mid].x < ctr[0] - reach)
                        lo = mid + 1;
                    else
                        hi = mid;
                }
                for (int64_t q2 = lo; q2 < n && !inside && byx[q2].x <= ctr[0] + reach; q2++)
                    inside = on_triangle(&tg[byx[q2].k], ctr);
                if (!inside)
                    continue;
                c->fc[fi].on_geometry = 1;
                covered += tri_area(A, B, C);
            }
        }
    }
    free(g.pts);
    free(byx);
    return area > 0 && fabs(covered - area) <= 1e-9 * area + slack;
}

/* Is the point x in the closed simplex t?  Exact. */
static int simplex_contains(const chk_ctx *c, int64_t t, const double *x)
{
    const nof_idx *v = c->tv + t * c->nv;
    for (int f = 0; f < c->nv; f++) {
        const double *P[4];
        for (int k = 0; k < c->nv; k++)
            P[k] = k == f ? x : chk_point(c, v[k]);
        double s = c->dim == 2 ? nof_orient2d(P[0], P[1], P[2])
                               : nof_orient3d(P[0], P[1], P[2], P[3]);
        if (s < 0)
            return 0;
    }
    return 1;
}

static int64_t uf_root(int64_t *p, int64_t x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

/* Region ids: components of elements connected across facets that are neither on the
 * geometry (or, without a geometry, on the mesh's boundary set) nor the hull; each
 * component must hold exactly the region of the seed inside it. */
static int check_regions(chk_ctx *c, const nof_mesh *seeds, int barrier_geometry)
{
    nof_check_report *r = c->r;
    int64_t *uf = malloc(((size_t)c->nt + 1) * sizeof *uf);
    int32_t *creg = malloc(((size_t)c->nt + 1) * sizeof *creg);
    uint8_t *cset = calloc((size_t)c->nt + 1, 1);
    if (!uf || !creg || !cset) {
        free(uf);
        free(creg);
        free(cset);
        return NOMEM(c);
    }
    for (int64_t t = 0; t < c->nt; t++)
        uf[t] = t;
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (f->t[1] < 0 || (f->kind & CHK_FK_NONMANIFOLD))
            continue;
        if (barrier_geometry ? f->on_geometry : (f->kind & CHK_FK_BOUNDARY))
            continue;
        int64_t a = uf_root(uf, f->t[0]), b = uf_root(uf, f->t[1]);
        if (a != b)
            uf[a < b ? b : a] = a < b ? a : b;
    }
    int dim = c->dim, region_seeds = 0;
    /* the first positive simplex containing each seed, all seeds in one pass */
    int64_t *seed_in = malloc(((size_t)seeds->nseeds + 1) * sizeof *seed_in);
    if (!seed_in) {
        free(uf);
        free(creg);
        free(cset);
        return NOMEM(c);
    }
    nof_idx left = seeds->nseeds;
    for (nof_idx s = 0; s < seeds->nseeds; s++)
        seed_in[s] = -1;
    for (int64_t t = 0; t < c->nt && left > 0; t++) {
        if (c->tsign[t] <= 0)
            continue;
        const nof_idx *v = c->tv + t * c->nv;
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int q = 0; q < c->nv; q++)
            for (int k = 0; k < dim; k++) {
                lo[k] = fmin(lo[k], chk_point(c, v[q])[k]);
                hi[k] = fmax(hi[k], chk_point(c, v[q])[k]);
            }
        for (nof_idx s = 0; s < seeds->nseeds; s++) {
            if (seed_in[s] >= 0)
                continue;
            const double *x = seeds->seed_xyz + (size_t)dim * s;
            int out = 0;
            for (int k = 0; k < dim && !out; k++)
                out = x[k] < lo[k] || x[k] > hi[k];
            if (!out && simplex_contains(c, t, x)) {
                seed_in[s] = t;
                left--;
            }
        }
    }
    for (nof_idx s = 0; s < seeds->nseeds; s++) {
        int32_t reg = seeds->seed_region[s];
        region_seeds += reg != NOF_NONE;
        int64_t found = seed_in[s];
        if (reg == NOF_NONE) {
            r->covered_holes += found >= 0;
            continue;
        }
        if (found < 0) {
            r->uncovered_seeds++;
            continue;
        }
        int64_t root = uf_root(uf, found);
        if (!cset[root]) {
            cset[root] = 1;
            creg[root] = reg;
        } else if (creg[root] != reg) {
            cset[root] = 2; /* two regions' seeds in one component: none of them holds */
        }
    }
    if (region_seeds > 0)
        for (int64_t t = 0; t < c->nt; t++) {
            int64_t root = uf_root(uf, t);
            if (cset[root] != 1 || creg[root] != c->treg[t]) {
                r->wrong_region_elements++; /* counted in simplices (split cells: pieces) */
                chk_flag(c, t, NOF_CHECK_F_REGION);
            }
        }
    free(seed_in);
    free(uf);
    free(creg);
    free(cset);
    return 0;
}

typedef struct gedge {
    nof_idx lo, hi;
    int64_t tri;
} gedge;

static int cmp_gedge(const void *x, const void *y)
{
    const gedge *p = x, *q = y;
    if (p->lo != q->lo)
        return p->lo < q->lo ? -1 : 1;
    if (p->hi != q->hi)
        return p->hi < q->hi ? -1 : 1;
    return (p->tri > q->tri) - (p->tri < q->tri);
}

static int cmp_i64_pair(const void *x, const void *y)
{
    const int64_t *p = x, *q = y;
    if (p[0] != q[0])
        return p[0] < q[0] ? -1 : 1;
    return (p[1] > q[1]) - (p[1] < q[1]);
}

/* 3D: the geometry's triangles grouped into its planar facets (edge-adjacent, coplanar
 * (exact), same marker), each facet checked for recovery. */
static int geometry_facets3(chk_ctx *c, const nof_mesh *g, const nof_idx *match, double M,
                            int64_t *stamp)
{
    nof_check_report *r = c->r;
    int64_t nt = g->nb;
    gedge *ge = malloc(((size_t)nt * 3 + 1) * sizeof *ge);
    int64_t *uf = malloc(((size_t)nt + 1) * sizeof *uf);
    int64_t (*order)[2] = malloc(((size_t)nt + 1) * sizeof *order);
    tri_geom *tg = malloc(((size_t)nt + 1) * sizeof *tg);
    if (!ge || !uf || !order || !tg) {
        free(ge);
        free(uf);
        free(order);
        free(tg);
        return NOMEM(c);
    }
    const nof_idx *bv = g->bverts;
    for (int64_t t = 0; t < nt; t++) {
        uf[t] = t;
        for (int k = 0; k < 3; k++) {
            nof_idx a = bv[3 * t + k], b = bv[3 * t + (k + 1) % 3];
            ge[3 * t + k] = (gedge){a < b ? a : b, a < b ? b : a, t};
        }
    }
    qsort(ge, (size_t)nt * 3, sizeof *ge, cmp_gedge);
    for (int64_t i = 0; i < 3 * nt;) {
        int64_t j = i + 1;
        while (j < 3 * nt && ge[j].lo == ge[i].lo && ge[j].hi == ge[i].hi)
            j++;
        for (int64_t p = i; p < j; p++)
            for (int64_t q = p + 1; q < j; q++) {
                int64_t s = ge[p].tri, t = ge[q].tri;
                int32_t ms = g->bmarker ? g->bmarker[s] : 0, mt = g->bmarker ? g->bmarker[t] : 0;
                if (ms != mt)
                    continue;
                const double *X = g->xyz;
                int coplanar = 1;
                for (int k = 0; k < 3 && coplanar; k++)
                    coplanar = nof_orient3d(X + 3 * (size_t)bv[3 * s], X + 3 * (size_t)bv[3 * s + 1],
                                            X + 3 * (size_t)bv[3 * s + 2],
                                            X + 3 * (size_t)bv[3 * t + k]) == 0;
                if (!coplanar)
                    continue;
                int64_t a = uf_root(uf, s), b = uf_root(uf, t);
                if (a != b)
                    uf[a < b ? b : a] = a < b ? a : b;
            }
        i = j;
    }
    for (int64_t t = 0; t < nt; t++) {
        order[t][0] = uf_root(uf, t);
        order[t][1] = t;
    }
    qsort(order, (size_t)nt, sizeof *order, cmp_i64_pair);
    int rc = 0;
    for (int64_t i = 0; i < nt && !rc;) {
        int64_t j = i, n = 0;
        int ok = 1;
        while (j < nt && order[j][0] == order[i][0]) {
            int64_t t = order[j][1];
            const double *P[3];
            for (int k = 0; k < 3 && ok; k++) {
                nof_idx v = match[bv[3 * t + k]];
                ok = v != NOF_NONE;
                P[k] = ok ? chk_point(c, v) : NULL;
            }
            if (ok)
                tri_geom_init(&tg[n++], P[0], P[1], P[2], M);
            j++;
        }
        r->geometry_facets++;
        if (ok)
            ok = facet_recovered(c, tg, n, stamp, order[i][0], &rc);
        r->missing_geometry_facets += !ok;
        i = j;
    }
    free(ge);
    free(uf);
    free(order);
    free(tg);
    return rc;
}

int chk_conformity(chk_ctx *c)
{
    nof_check_report *r = c->r;
    const nof_mesh *g = c->o->geometry;
    int rc = 0;
    if (g) {
        int d = c->dim;
        double M = 0.0;
        for (nof_idx i = 0; i < g->np * d; i++)
            M = fmax(M, fabs(g->xyz[i]));
        nof_idx *match = match_geometry_points(c, g);
        int64_t *stamp = malloc(((size_t)c->nf + 1) * sizeof *stamp);
        if (!match || !stamp) {
            free(match);
            free(stamp);
            return NOMEM(c);
        }
        for (int64_t i = 0; i < c->nf; i++)
            stamp[i] = -1;
        if (d == 2) {
            r->geometry_facets = g->nb;
            for (nof_idx j = 0; j < g->nb; j++) {
                nof_idx a = match[g->bverts[2 * (size_t)j]], b = match[g->bverts[2 * (size_t)j + 1]];
                int ok = a != NOF_NONE && b != NOF_NONE && segment_recovered(c, a, b, M);
                r->missing_geometry_facets += !ok;
            }
        } else {
            rc = geometry_facets3(c, g, match, M, stamp);
        }
        free(match);
        free(stamp);
        if (rc)
            return rc;
        for (int64_t i = 0; i < c->nf; i++) {
            if ((c->fc[i].kind & (CHK_FK_HULL | CHK_FK_INTERFACE)) && !c->fc[i].on_geometry)
                r->hull_off_geometry++;
        }
    }
    const nof_mesh *seeds = g ? g : c->m;
    if (seeds->nseeds > 0 && (rc = check_regions(c, seeds, g != NULL)))
        return rc;
    r->conforming = r->missing_boundary_entities == 0 && r->missing_geometry_facets == 0 &&
                    r->hull_off_geometry == 0 && r->wrong_region_elements == 0 &&
                    r->uncovered_seeds == 0 && r->covered_holes == 0;
    return 0;
}
