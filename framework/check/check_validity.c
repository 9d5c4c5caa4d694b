/* Validity: orientation, manifoldness, folds, duplicate points, and the measure argument
 * that rules out overlapping elements (docs/check.md, "Why no two elements overlap"):
 *
 *   with every element positive and every interior facet shared by two elements on
 *   opposite sides, the number of elements covering a point equals the winding number of
 *   the hull chain around it; if the hull loops (2D) / shells (3D) are simple, disjoint
 *   and each oriented as its nesting depth demands (even: counter-clockwise / outward,
 *   odd: clockwise / inward), that winding number is 0 or 1 everywhere.
 *
 * 2D decides all of it exactly (exact crossing test of hull edges, exact even-odd ray
 * casting from a hull vertex).  3D checks that the hull is closed and consistently
 * oriented, that hull faces without a common vertex are disjoint, and nests the shells
 * exactly; faces that share a vertex are left to the local checks. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"

#define NOMEM(c) nof_error_set((c)->err, NOF_ENOMEM, "check: out of memory")

/* outward faces of a positive tetrahedron, indexed by the opposite vertex */
static const int OUTF[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

/* The hull facet i oriented with its element on the left (2D) / outward (3D). */
static void hull_oriented(const chk_ctx *c, int64_t i, nof_idx *v)
{
    const chk_facet *f = &c->fc[i];
    const nof_idx *tv = c->tv + f->t[0] * c->nv;
    int lf = f->f[0];
    if (c->dim == 2) {
        v[0] = tv[(lf + 1) % 3];
        v[1] = tv[(lf + 2) % 3];
    } else {
        for (int k = 0; k < 3; k++)
            v[k] = tv[OUTF[lf][k]];
    }
}

/* ---- duplicates ----------------------------------------------------------------------- */

/* Exact coordinates as hash key (-0 counts as +0, so equal points hash alike). */
static uint64_t point_hash(const double *x, int dim)
{
    uint64_t h = 0x9e3779b97f4a7c15u;
    for (int k = 0; k < dim; k++) {
        double v = x[k] + 0.0;
        uint64_t b;
        memcpy(&b, &v, sizeof b);
        h = (h ^ b) * 0xff51afd7ed558ccdu;
        h ^= h >> 32;
    }
    return h;
}

/* Points used by some element that equal an earlier one: open addressing over the used
 * points (linear time; the count does not depend on the table's order). */
static int count_duplicates(chk_ctx *c)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)c->np + 2)
        cap *= 2;
    nof_idx *slot = malloc(cap * sizeof *slot);
    if (!slot)
        return NOMEM(c);
    for (size_t i = 0; i < cap; i++)
        slot[i] = NOF_NONE;
    for (nof_idx i = 0; i < c->np; i++) {
        if (!c->used[i])
            continue;
        const double *x = chk_point(c, i);
        size_t h = (size_t)point_hash(x, c->dim) & (cap - 1);
        for (;; h = (h + 1) & (cap - 1)) {
            if (slot[h] == NOF_NONE) {
                slot[h] = i;
                break;
            }
            const double *y = chk_point(c, slot[h]);
            int same = 1;
            for (int k = 0; k < c->dim; k++)
                same &= x[k] == y[k];
            if (same) {
                c->r->duplicate_points++;
                break;
            }
        }
    }
    free(slot);
    return 0;
}

/* ---- 2D hull: crossings ------------------------------------------------------------------ */

/* Exact: do hull edges (a,b) and (p,q) touch anywhere but at a shared end point? */
static int edges_touch(const chk_ctx *c, nof_idx a, nof_idx b, nof_idx p, nof_idx q)
{
    const double *A = chk_point(c, a), *B = chk_point(c, b), *P = chk_point(c, p),
                 *Q = chk_point(c, q);
    nof_idx shared = NOF_NONE, x = NOF_NONE, y = NOF_NONE;
    if (a == p || a == q) {
        shared = a;
        x = b;
        y = a == p ? q : p;
    } else if (b == p || b == q) {
        shared = b;
        x = a;
        y = b == p ? q : p;
    }
    if (shared != NOF_NONE) {
        if ((a == p && b == q) || (a == q && b == p))
            return 1;
        const double *S = chk_point(c, shared), *X = chk_point(c, x), *Y = chk_point(c, y);
        /* they overlap iff collinear and on the same side of the shared point */
        return nof_orient2d(S, X, Y) == 0 && nof_in_diametral(2, X, Y, S) < 0;
    }
    double o1 = nof_orient2d(A, B, P), o2 = nof_orient2d(A, B, Q);
    double o3 = nof_orient2d(P, Q, A), o4 = nof_orient2d(P, Q, B);
    if (o1 == 0 && o2 == 0) { /* collinear: overlap of the projections (exact compares) */
        int ax = fabs(B[0] - A[0]) >= fabs(B[1] - A[1]) ? 0 : 1;
        double lo1 = fmin(A[ax], B[ax]), hi1 = fmax(A[ax], B[ax]);
        double lo2 = fmin(P[ax], Q[ax]), hi2 = fmax(P[ax], Q[ax]);
        return lo1 <= hi2 && lo2 <= hi1;
    }
    return ((o1 >= 0 && o2 <= 0) || (o1 <= 0 && o2 >= 0)) &&
           ((o3 >= 0 && o4 <= 0) || (o3 <= 0 && o4 >= 0));
}

typedef int (*touch_fn)(const chk_ctx *c, const nof_idx *x, const nof_idx *y);

/* Counts the pairs of hull items (per = 2: edges, 3: triangles) that touch(), testing the
 * pairs that share a cell of a uniform grid over their bounding boxes, each pair once (in
 * the first cell both occupy). */
static int count_touching(chk_ctx *c, const nof_idx *it, int per, int64_t nh, touch_fn touch,
                          int64_t *count)
{
    int d = c->dim;
    if (nh < 2)
        return 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double len = 0.0;
    for (int64_t e = 0; e < nh; e++)
        for (int q = 0; q < per; q++) {
            const double *a = chk_point(c, it[per * e + q]);
            const double *b = chk_point(c, it[per * e + (q + 1) % per]);
            double l2 = 0.0;
            for (int k = 0; k < d; k++) {
                lo[k] = fmin(lo[k], a[k]);
                hi[k] = fmax(hi[k], a[k]);
                l2 += (b[k] - a[k]) * (b[k] - a[k]);
            }
            len += sqrt(l2);
        }
    double cell = 2.0 * len / (double)(nh * per), ext = 0.0;
    for (int k = 0; k < d; k++)
        ext = fmax(ext, hi[k] - lo[k]);
    if (!(cell > 0.0))
        cell = ext > 0.0 ? ext : 1.0;
    /* at most about 4 cells per item: a few long items must not make a huge grid */
    double cells = 1.0, cap = fmax(4.0 * (double)nh, 1024.0);
    for (int k = 0; k < d; k++)
        cells *= (hi[k] - lo[k]) / cell + 1.0;
    if (cells > cap)
        cell *= pow(cells / cap, 1.0 / d);
    int64_t n[3] = {1, 1, 1};
    for (int k = 0; k < d; k++)
        n[k] = (int64_t)fmin(floor((hi[k] - lo[k]) / cell) + 1.0, 4096.0);
    for (int k = 0; k < d; k++)
        cell = fmax(cell, (hi[k] - lo[k]) / (double)n[k]);
    int64_t ncell = n[0] * n[1] * n[2];
    int64_t (*rng)[6] = malloc((size_t)nh * sizeof *rng);
    int64_t *start = calloc((size_t)ncell + 1, sizeof *start);
    int64_t *fill = NULL, *items = NULL;
    int rc = 0;
    if (!rng || !start) {
        rc = NOMEM(c);
        goto out;
    }
    int64_t total = 0;
    for (int64_t e = 0; e < nh; e++) {
        for (int k = 0; k < 3; k++) {
            rng[e][2 * k] = rng[e][2 * k + 1] = 0;
            if (k >= d)
                continue;
            double mn = INFINITY, mx = -INFINITY;
            for (int q = 0; q < per; q++) {
                mn = fmin(mn, chk_point(c, it[per * e + q])[k]);
                mx = fmax(mx, chk_point(c, it[per * e + q])[k]);
            }
            int64_t i0 = (int64_t)floor((mn - lo[k]) / cell), i1 = (int64_t)floor((mx - lo[k]) / cell);
            rng[e][2 * k] = i0 < 0 ? 0 : (i0 >= n[k] ? n[k] - 1 : i0);
            rng[e][2 * k + 1] = i1 < 0 ? 0 : (i1 >= n[k] ? n[k] - 1 : i1);
        }
        int64_t span = 1;
        for (int k = 0; k < 3; k++)
            span *= rng[e][2 * k + 1] - rng[e][2 * k] + 1;
        total += span;
        for (int64_t z = rng[e][4]; z <= rng[e][5]; z++)
            for (int64_t y = rng[e][2]; y <= rng[e][3]; y++)
                for (int64_t x = rng[e][0]; x <= rng[e][1]; x++)
                    start[(z * n[1] + y) * n[0] + x + 1]++;
    }
    for (int64_t k = 0; k < ncell; k++)
        start[k + 1] += start[k];
    fill = malloc(((size_t)ncell + 1) * sizeof *fill);
    items = malloc(((size_t)total + 1) * sizeof *items);
    if (!fill || !items) {
        rc = NOMEM(c);
        goto out;
    }
    memcpy(fill, start, ((size_t)ncell + 1) * sizeof *fill);
    for (int64_t e = 0; e < nh; e++)
        for (int64_t z = rng[e][4]; z <= rng[e][5]; z++)
            for (int64_t y = rng[e][2]; y <= rng[e][3]; y++)
                for (int64_t x = rng[e][0]; x <= rng[e][1]; x++)
                    items[fill[(z * n[1] + y) * n[0] + x]++] = e;
    for (int64_t z = 0; z < n[2]; z++)
        for (int64_t y = 0; y < n[1]; y++)
            for (int64_t x = 0; x < n[0]; x++) {
                int64_t cc = (z * n[1] + y) * n[0] + x;
                for (int64_t i = start[cc]; i < start[cc + 1]; i++)
                    for (int64_t j = i + 1; j < start[cc + 1]; j++) {
                        int64_t e = items[i], g = items[j];
                        int64_t first[3];
                        for (int k = 0; k < 3; k++)
                            first[k] = rng[e][2 * k] > rng[g][2 * k] ? rng[e][2 * k] : rng[g][2 * k];
                        if (first[0] != x || first[1] != y || first[2] != z)
                            continue;
                        if (touch(c, it + per * e, it + per * g))
                            (*count)++;
                    }
            }
out:
    free(rng);
    free(start);
    free(fill);
    free(items);
    return rc;
}

static int hull_edges_touch(const chk_ctx *c, const nof_idx *x, const nof_idx *y)
{
    return edges_touch(c, x[0], x[1], y[0], y[1]);
}

/* ---- 3D hull: faces that intersect --------------------------------------------------- */

/* Orientation of x y z inside the plane of a triangle, seen from the point w off it. */
static double in_plane_orient(const double *x, const double *y, const double *z, const double *w)
{
    return nof_orient3d(x, y, z, w);
}

/* Exact: does the segment pq, lying in the plane of triangle abc, meet the closed
 * triangle?  w is a point off that plane. */
static int coplanar_segment_meets(const double *p, const double *q, const double *a,
                                  const double *b, const double *cc, const double *w)
{
    const double *T[3] = {a, b, cc};
    double st = in_plane_orient(a, b, cc, w);
    for (int e = 0; e < 2; e++) { /* an end point inside the closed triangle */
        const double *x = e ? q : p;
        int in = 1;
        for (int k = 0; k < 3 && in; k++) {
            double o = in_plane_orient(T[k], T[(k + 1) % 3], x, w);
            in = o == 0 || (o > 0) == (st > 0);
        }
        if (in)
            return 1;
    }
    for (int k = 0; k < 3; k++) { /* pq crosses an edge (closed) */
        const double *u = T[k], *v = T[(k + 1) % 3];
        double o1 = in_plane_orient(u, v, p, w), o2 = in_plane_orient(u, v, q, w);
        double o3 = in_plane_orient(p, q, u, w), o4 = in_plane_orient(p, q, v, w);
        if (((o1 >= 0 && o2 <= 0) || (o1 <= 0 && o2 >= 0)) &&
            ((o3 >= 0 && o4 <= 0) || (o3 <= 0 && o4 >= 0)) &&
            !(o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0))
            return 1;
        if (o1 == 0 && o2 == 0) { /* collinear: overlap of the projections */
            int ax = 0;
            double best = -1.0;
            for (int k2 = 0; k2 < 3; k2++)
                if (fabs(v[k2] - u[k2]) > best) {
                    best = fabs(v[k2] - u[k2]);
                    ax = k2;
                }
            if (fmin(p[ax], q[ax]) <= fmax(u[ax], v[ax]) &&
                fmin(u[ax], v[ax]) <= fmax(p[ax], q[ax]))
                return 1;
        }
    }
    return 0;
}

/* Exact: does the closed segment pq meet the closed triangle abc? */
static int segment_meets_triangle(const double *p, const double *q, const double *a,
                                  const double *b, const double *cc)
{
    double s1 = nof_orient3d(a, b, cc, p), s2 = nof_orient3d(a, b, cc, q);
    if ((s1 > 0 && s2 > 0) || (s1 < 0 && s2 < 0))
        return 0;
    if (s1 == 0 && s2 == 0) {
        double u[3], v[3], w[3];
        for (int k = 0; k < 3; k++) {
            u[k] = b[k] - a[k];
            v[k] = cc[k] - a[k];
        }
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
        for (int k = 0; k < 3; k++)
            w[k] = a[k] + n[k];
        if (nof_orient3d(a, b, cc, w) == 0)
            return 0; /* degenerate triangle: reported as a degenerate element already */
        return coplanar_segment_meets(p, q, a, b, cc, w);
    }
    double t1 = nof_orient3d(p, q, a, b), t2 = nof_orient3d(p, q, b, cc),
           t3 = nof_orient3d(p, q, cc, a);
    return (t1 >= 0 && t2 >= 0 && t3 >= 0) || (t1 <= 0 && t2 <= 0 && t3 <= 0);
}

/* Hull triangles without a common vertex must be disjoint (closed sets): two triangles
 * meet iff an edge of one meets the other.  Triangles that share a vertex or an edge are
 * left to the local checks (balanced hull edges, folds). */
static int hull_faces_touch(const chk_ctx *c, const nof_idx *x, const nof_idx *y)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (x[i] == y[j])
                return 0;
    const double *X[3], *Y[3];
    for (int k = 0; k < 3; k++) {
        X[k] = chk_point(c, x[k]);
        Y[k] = chk_point(c, y[k]);
    }
    for (int k = 0; k < 3; k++)
        if (segment_meets_triangle(X[k], X[(k + 1) % 3], Y[0], Y[1], Y[2]) ||
            segment_meets_triangle(Y[k], Y[(k + 1) % 3], X[0], X[1], X[2]))
            return 1;
    return 0;
}

/* ---- 2D hull: loops ---------------------------------------------------------------------- */

typedef struct hull2 {
    int64_t nh;
    nof_idx *he;      /* 2 * nh: oriented hull edges */
    int64_t *out_start, *out_e; /* per vertex: outgoing hull edges (CSR) */
    int32_t *outdeg, *indeg;
} hull2;

/* At v, arrived from u: the unused outgoing edge with the smallest clockwise angle from
 * the direction v->u (the next edge around the same meshed sector of a pinched vertex). */
static int64_t next_edge(const chk_ctx *c, const hull2 *h, const uint8_t *done, nof_idx v,
                         nof_idx u)
{
    int64_t best = -1;
    int best_cls = 0;
    const double *V = chk_point(c, v), *U = chk_point(c, u);
    for (int64_t k = h->out_start[v]; k < h->out_start[v + 1]; k++) {
        int64_t e = h->out_e[k];
        if (done[e])
            continue;
        const double *W = chk_point(c, h->he[2 * e + 1]);
        double o = nof_orient2d(V, U, W);
        int cls = o < 0 ? 0 : (o == 0 ? (nof_in_diametral(2, U, W, V) > 0 ? 1 : 3) : 2);
        if (best < 0 || cls < best_cls) {
            best = e;
            best_cls = cls;
            continue;
        }
        if (cls == best_cls && (cls == 0 || cls == 2)) {
            const double *B = chk_point(c, h->he[2 * best + 1]);
            if (nof_orient2d(V, B, W) > 0) /* W is before B clockwise */
                best = e;
        }
    }
    return best;
}

static int check_hull2(chk_ctx *c, chk_acc *hull_sum)
{
    nof_check_report *r = c->r;
    hull2 h = {0};
    int rc = 0;
    for (int64_t i = 0; i < c->nf; i++)
        h.nh += (c->fc[i].kind & CHK_FK_HULL) != 0;
    h.he = malloc(((size_t)h.nh + 1) * 2 * sizeof *h.he);
    h.out_start = calloc((size_t)c->np + 2, sizeof *h.out_start);
    h.out_e = malloc(((size_t)h.nh + 1) * sizeof *h.out_e);
    h.outdeg = calloc((size_t)c->np + 1, sizeof *h.outdeg);
    h.indeg = calloc((size_t)c->np + 1, sizeof *h.indeg);
    uint8_t *done = calloc((size_t)h.nh + 1, 1);
    int64_t *order = malloc(((size_t)h.nh + 1) * sizeof *order);
    int64_t *loop_off = malloc(((size_t)h.nh + 2) * sizeof *loop_off);
    if (!h.he || !h.out_start || !h.out_e || !h.outdeg || !h.indeg || !done || !order ||
        !loop_off) {
        rc = NOMEM(c);
        goto out;
    }
    int64_t e = 0;
    for (int64_t i = 0; i < c->nf; i++)
        if (c->fc[i].kind & CHK_FK_HULL) {
            hull_oriented(c, i, h.he + 2 * e);
            chk_acc_add_cross2(hull_sum, chk_point(c, h.he[2 * e]),
                               chk_point(c, h.he[2 * e + 1]), 1);
            h.outdeg[h.he[2 * e]]++;
            h.indeg[h.he[2 * e + 1]]++;
            h.out_start[h.he[2 * e] + 1]++;
            e++;
        }
    for (nof_idx v = 0; v < c->np; v++) {
        h.out_start[v + 1] += h.out_start[v];
        if (h.outdeg[v] != h.indeg[v])
            r->boundary_open_edges += abs(h.outdeg[v] - h.indeg[v]);
        if (h.outdeg[v] > 1)
            r->pinched_vertices++;
    }
    {
        int64_t *fill = malloc(((size_t)c->np + 1) * sizeof *fill);
        if (!fill) {
            rc = NOMEM(c);
            goto out;
        }
        memcpy(fill, h.out_start, ((size_t)c->np + 1) * sizeof *fill);
        for (e = 0; e < h.nh; e++)
            h.out_e[fill[h.he[2 * e]]++] = e;
        free(fill);
    }
    if ((rc = count_touching(c, h.he, 2, h.nh, hull_edges_touch, &r->boundary_crossings)))
        goto out;

    /* chain the edges into closed loops */
    int64_t nloop = 0, no = 0;
    for (int64_t s = 0; s < h.nh; s++) {
        if (done[s])
            continue;
        loop_off[nloop] = no;
        int64_t cur = s;
        while (cur >= 0) {
            done[cur] = 1;
            order[no++] = cur;
            nof_idx v = h.he[2 * cur + 1];
            if (v == h.he[2 * s])
                break;
            cur = next_edge(c, &h, done, v, h.he[2 * cur]);
            /* cur < 0: the chain does not close, already counted as an open edge */
        }
        nloop++;
    }
    loop_off[nloop] = no;
    r->boundary_loops = nloop;

    /* orientation and even-odd depth of each loop */
    double *bb = malloc(((size_t)nloop + 1) * 4 * sizeof *bb);
    double *area = malloc(((size_t)nloop + 1) * sizeof *area);
    int8_t *sgn = malloc((size_t)nloop + 1);
    if (!bb || !area || !sgn) {
        free(bb);
        free(area);
        free(sgn);
        rc = NOMEM(c);
        goto out;
    }
    for (int64_t l = 0; l < nloop; l++) {
        chk_acc acc;
        chk_acc_init(&acc);
        bb[4 * l] = bb[4 * l + 1] = INFINITY;
        bb[4 * l + 2] = bb[4 * l + 3] = -INFINITY;
        for (int64_t k = loop_off[l]; k < loop_off[l + 1]; k++) {
            const double *a = chk_point(c, h.he[2 * order[k]]);
            const double *b = chk_point(c, h.he[2 * order[k] + 1]);
            chk_acc_add_cross2(&acc, a, b, 1);
            bb[4 * l] = fmin(bb[4 * l], a[0]);
            bb[4 * l + 1] = fmin(bb[4 * l + 1], a[1]);
            bb[4 * l + 2] = fmax(bb[4 * l + 2], a[0]);
            bb[4 * l + 3] = fmax(bb[4 * l + 3], a[1]);
        }
        sgn[l] = (int8_t)chk_acc_sign(&acc);
        area[l] = 0.5 * chk_acc_value(&acc);
    }
    double enclosed = 0.0;
    for (int64_t l = 0; l < nloop; l++) {
        nof_idx pv = NOF_NONE;
        for (int64_t k = loop_off[l]; k < loop_off[l + 1] && pv == NOF_NONE; k++) {
            nof_idx v = h.he[2 * order[k]];
            if (h.outdeg[v] == 1 && h.indeg[v] == 1)
                pv = v;
        }
        int depth = 0;
        if (pv != NOF_NONE) {
            const double *P = chk_point(c, pv);
            for (int64_t j = 0; j < nloop; j++) {
                if (j == l || P[1] < bb[4 * j + 1] || P[1] > bb[4 * j + 3] ||
                    P[0] > bb[4 * j + 2])
                    continue;
                for (int64_t k = loop_off[j]; k < loop_off[j + 1]; k++) {
                    const double *a = chk_point(c, h.he[2 * order[k]]);
                    const double *b = chk_point(c, h.he[2 * order[k] + 1]);
                    if ((a[1] > P[1]) == (b[1] > P[1]))
                        continue;
                    double o = a[1] < b[1] ? nof_orient2d(a, b, P) : nof_orient2d(b, a, P);
                    depth += o > 0;
                }
            }
        }
        int want = depth % 2 ? -1 : 1;
        if (sgn[l] != want)
            r->misnested_loops++;
        enclosed += (depth % 2 ? -1.0 : 1.0) * fabs(area[l]);
    }
    r->enclosed_measure = enclosed;
    free(bb);
    free(area);
    free(sgn);
out:
    free(h.he);
    free(h.out_start);
    free(h.out_e);
    free(h.outdeg);
    free(h.indeg);
    free(done);
    free(order);
    free(loop_off);
    return rc;
}

/* ---- 3D hull: closed, oriented shells, nested ----------------------------------------- */

typedef struct dedge {
    nof_idx lo, hi;
    int64_t face;
    int8_t fwd; /* 1: lo -> hi in the outward face */
} dedge;

static int cmp_dedge(const void *a, const void *b)
{
    const dedge *x = a, *y = b;
    if (x->lo != y->lo)
        return x->lo < y->lo ? -1 : 1;
    if (x->hi != y->hi)
        return x->hi < y->hi ? -1 : 1;
    return (x->face > y->face) - (x->face < y->face);
}

static int64_t uf_find(int64_t *p, int64_t x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

/* Exact: does the segment pq cross the open triangle abc?  -1 when degenerate. */
static int segment_crosses(const double *p, const double *q, const double *a, const double *b,
                           const double *cc)
{
    double s1 = nof_orient3d(a, b, cc, p), s2 = nof_orient3d(a, b, cc, q);
    if (s1 == 0 || s2 == 0)
        return -1;
    if ((s1 > 0) == (s2 > 0))
        return 0;
    double t1 = nof_orient3d(p, q, a, b), t2 = nof_orient3d(p, q, b, cc),
           t3 = nof_orient3d(p, q, cc, a);
    if ((t1 > 0 && t2 > 0 && t3 > 0) || (t1 < 0 && t2 < 0 && t3 < 0))
        return 1;
    if ((t1 >= 0 && t2 >= 0 && t3 >= 0) || (t1 <= 0 && t2 <= 0 && t3 <= 0))
        return -1; /* through an edge or a vertex */
    return 0;
}

static int check_hull3(chk_ctx *c, chk_acc *hull_sum)
{
    nof_check_report *r = c->r;
    int64_t nh = 0;
    for (int64_t i = 0; i < c->nf; i++)
        nh += (c->fc[i].kind & CHK_FK_HULL) != 0;
    nof_idx *hf = malloc(((size_t)nh + 1) * 3 * sizeof *hf);
    dedge *de = malloc(((size_t)nh + 1) * 3 * sizeof *de);
    int64_t *uf = malloc(((size_t)nh + 1) * sizeof *uf);
    int64_t *shell = malloc(((size_t)nh + 1) * sizeof *shell);
    int64_t *vshell = malloc(((size_t)c->np + 1) * sizeof *vshell);
    int rc = 0;
    if (!hf || !de || !uf || !shell || !vshell) {
        rc = NOMEM(c);
        goto out;
    }
    int64_t k = 0;
    for (int64_t i = 0; i < c->nf; i++)
        if (c->fc[i].kind & CHK_FK_HULL) {
            hull_oriented(c, i, hf + 3 * k);
            chk_acc_add_triple3(hull_sum, chk_point(c, hf[3 * k]), chk_point(c, hf[3 * k + 1]),
                                chk_point(c, hf[3 * k + 2]), 1);
            k++;
        }
    for (int64_t f = 0; f < nh; f++) {
        uf[f] = f;
        for (int q = 0; q < 3; q++) {
            nof_idx a = hf[3 * f + q], b = hf[3 * f + (q + 1) % 3];
            dedge *d = &de[3 * f + q];
            d->lo = a < b ? a : b;
            d->hi = a < b ? b : a;
            d->fwd = a < b;
            d->face = f;
        }
    }
    if ((rc = count_touching(c, hf, 3, nh, hull_faces_touch, &r->boundary_crossings)))
        goto out;
    qsort(de, (size_t)nh * 3, sizeof *de, cmp_dedge);
    for (int64_t i = 0; i < 3 * nh;) {
        int64_t j = i, fw = 0, bw = 0;
        while (j < 3 * nh && de[j].lo == de[i].lo && de[j].hi == de[i].hi) {
            fw += de[j].fwd;
            bw += !de[j].fwd;
            int64_t a = uf_find(uf, de[i].face), b = uf_find(uf, de[j].face);
            if (a != b)
                uf[a < b ? b : a] = a < b ? a : b;
            j++;
        }
        if (fw != bw)
            r->boundary_open_edges++;
        if (fw > 1)
            r->pinched_vertices++; /* a pinched edge, counted with the pinches */
        i = j;
    }
    /* shells */
    int64_t ns = 0;
    for (int64_t f = 0; f < nh; f++)
        shell[f] = -1;
    for (int64_t f = 0; f < nh; f++) {
        int64_t root = uf_find(uf, f);
        if (shell[root] < 0)
            shell[root] = ns++;
        shell[f] = shell[root];
    }
    r->boundary_loops = ns;
    for (nof_idx v = 0; v < c->np; v++)
        vshell[v] = -1;
    for (int64_t f = 0; f < nh; f++)
        for (int q = 0; q < 3; q++) {
            nof_idx v = hf[3 * f + q];
            vshell[v] = vshell[v] == -1 || vshell[v] == shell[f] ? shell[f] : -2;
        }
    chk_acc *acc = malloc(((size_t)ns + 1) * sizeof *acc);
    nof_idx *sample = malloc(((size_t)ns + 1) * sizeof *sample);
    int32_t *depth = calloc((size_t)ns + 1, sizeof *depth);
    if (!acc || !sample || !depth) {
        free(acc);
        free(sample);
        free(depth);
        rc = NOMEM(c);
        goto out;
    }
    for (int64_t s = 0; s < ns; s++) {
        chk_acc_init(&acc[s]);
        sample[s] = NOF_NONE;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int64_t f = 0; f < nh; f++) {
        chk_acc_add_triple3(&acc[shell[f]], chk_point(c, hf[3 * f]),
                            chk_point(c, hf[3 * f + 1]), chk_point(c, hf[3 * f + 2]), 1);
        for (int q = 0; q < 3; q++) {
            nof_idx v = hf[3 * f + q];
            if (vshell[v] >= 0 && sample[shell[f]] == NOF_NONE)
                sample[shell[f]] = v;
            for (int d = 0; d < 3; d++) {
                lo[d] = fmin(lo[d], chk_point(c, v)[d]);
                hi[d] = fmax(hi[d], chk_point(c, v)[d]);
            }
        }
    }
    /* even-odd depth: a ray from a vertex of the shell, exact segment/triangle tests; a
     * direction that hits an edge or vertex is replaced by the next one */
    static const double dirs[6][3] = {{1.0, 0.3183098861837907, 0.1591549430918953},
                                      {-0.2718281828459045, 1.0, 0.4142135623730950},
                                      {0.5772156649015329, -0.6931471805599453, 1.0},
                                      {-1.0, -0.2360679774997897, 0.7320508075688772},
                                      {0.1412135623730950, 0.8660254037844386, -1.0},
                                      {0.9, -1.0, -0.3819660112501051}};
    double diag = 0.0;
    for (int d = 0; d < 3; d++)
        diag = fmax(diag, hi[d] - lo[d]);
    double enclosed = 0.0;
    for (int64_t s = 0; s < ns && ns > 1; s++) {
        if (sample[s] == NOF_NONE)
            continue;
        const double *p = chk_point(c, sample[s]);
        for (int di = 0; di < 6; di++) {
            double q[3];
            for (int d = 0; d < 3; d++)
                q[d] = p[d] + 4.0 * (diag + 1.0) * dirs[di][d];
            int cnt = 0, degenerate = 0;
            for (int64_t f = 0; f < nh && !degenerate; f++) {
                if (shell[f] == s)
                    continue;
                int x = segment_crosses(p, q, chk_point(c, hf[3 * f]),
                                        chk_point(c, hf[3 * f + 1]), chk_point(c, hf[3 * f + 2]));
                if (x < 0)
                    degenerate = 1;
                cnt += x > 0;
            }
            if (!degenerate) {
                depth[s] = cnt;
                break;
            }
        }
    }
    for (int64_t s = 0; s < ns; s++) {
        int want = depth[s] % 2 ? -1 : 1;
        if (chk_acc_sign(&acc[s]) != want)
            r->misnested_loops++;
        enclosed += (depth[s] % 2 ? -1.0 : 1.0) * fabs(chk_acc_value(&acc[s]) / 6.0);
    }
    r->enclosed_measure = enclosed;
    free(acc);
    free(sample);
    free(depth);
out:
    free(hf);
    free(de);
    free(uf);
    free(shell);
    free(vshell);
    return rc;
}

/* 2D: the exact sum over the triangles of a x b + b x c + c x a (twice their signed
 * areas) as a sum over edges: each directed edge p -> q contributes p x q, so an edge
 * used once in each direction contributes exactly nothing, and only the edges whose uses
 * do not cancel (the hull, folds, non-manifold edges) are added, with their multiplicity.
 * The same exact value as adding every triangle's three products, without the twelve
 * accumulator additions per triangle. */
static int element_sum2(chk_ctx *c, chk_acc *sum)
{
    int32_t *uses = calloc((size_t)c->nf + 1, sizeof *uses); /* lo -> hi minus hi -> lo */
    if (!uses)
        return NOMEM(c);
    for (int64_t t = 0; t < c->nt; t++) {
        const nof_idx *v = c->tv + 3 * t;
        for (int f = 0; f < 3; f++) { /* the edge opposite v[f] runs v[f + 1] -> v[f + 2] */
            nof_idx a = v[(f + 1) % 3], b = v[(f + 2) % 3];
            uses[c->tface[3 * t + f]] += a <= b ? 1 : -1;
        }
    }
    for (int64_t i = 0; i < c->nf; i++) /* the facet's key is sorted: v[0] <= v[1] */
        for (int32_t k = 0; k < (uses[i] < 0 ? -uses[i] : uses[i]); k++) /* +-1: exact */
            chk_acc_add_cross2(sum, chk_point(c, c->fc[i].v[0]), chk_point(c, c->fc[i].v[1]),
                               uses[i] < 0 ? -1 : 1);
    free(uses);
    return 0;
}

/* ---- the geometry's measure ------------------------------------------------------------ */

/* From the geometry's segments/facets whose regions are known (bregion): those with a
 * region on one side only bound the domain.  NaN when no side is known.  The tolerance
 * covers the Steiner points a generator rounds onto segments/facets (docs/check.md). */
static void geometry_measure(chk_ctx *c)
{
    const nof_mesh *g = c->o->geometry;
    if (!g || !g->bregion)
        return;
    int d = g->dim, known = 0;
    double M = 0.0;
    for (nof_idx i = 0; i < g->np * d; i++)
        M = fmax(M, fabs(g->xyz[i]));
    chk_acc acc;
    chk_acc_init(&acc);
    double tol = 0.0;
    for (nof_idx j = 0; j < g->nb; j++) {
        int32_t left = g->bregion[2 * j], right = g->bregion[2 * j + 1];
        if (left != NOF_NONE || right != NOF_NONE)
            known = 1;
        if ((left == NOF_NONE) == (right == NOF_NONE))
            continue;
        int sign = left != NOF_NONE ? 1 : -1;
        const double *a = g->xyz + (size_t)d * g->bverts[(size_t)d * j];
        const double *b = g->xyz + (size_t)d * g->bverts[(size_t)d * j + 1];
        if (d == 2) {
            chk_acc_add_cross2(&acc, a, b, sign);
            double len = hypot(b[0] - a[0], b[1] - a[1]);
            tol += len * (1e-10 * len + 64.0 * DBL_EPSILON * M);
        } else {
            const double *cc = g->xyz + 3 * (size_t)g->bverts[3 * (size_t)j + 2];
            /* region on the normal side: the face points inward */
            chk_acc_add_triple3(&acc, a, b, cc, -sign);
            double u[3], v[3], w[3];
            for (int k = 0; k < 3; k++) {
                u[k] = b[k] - a[k];
                v[k] = cc[k] - a[k];
            }
            w[0] = u[1] * v[2] - u[2] * v[1];
            w[1] = u[2] * v[0] - u[0] * v[2];
            w[2] = u[0] * v[1] - u[1] * v[0];
            double area = 0.5 * sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            double diam = fmax(sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]),
                               sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
            tol += area * (1e-10 * diam + 64.0 * DBL_EPSILON * M);
        }
    }
    if (!known)
        return;
    c->r->geometry_measure = chk_acc_value(&acc) / (d == 2 ? 2.0 : 6.0);
    c->r->measure_tolerance = tol;
}

int chk_validity(chk_ctx *c)
{
    nof_check_report *r = c->r;
    chk_acc elements, hull;
    chk_acc_init(&elements);
    chk_acc_init(&hull);
    int rc;
    for (int64_t t = 0; t < c->nt; t++) {
        const nof_idx *v = c->tv + t * c->nv;
        if (c->tsign[t] < 0) {
            r->inverted++;
            chk_flag(c, t, NOF_CHECK_F_INVERTED);
        } else if (c->tsign[t] == 0) {
            r->degenerate++;
            chk_flag(c, t, NOF_CHECK_F_DEGENERATE);
        }
        if (c->dim == 3)
            for (int f = 0; f < 4; f++)
                chk_acc_add_triple3(&elements, chk_point(c, v[OUTF[f][0]]),
                                    chk_point(c, v[OUTF[f][1]]), chk_point(c, v[OUTF[f][2]]), 1);
    }
    if (c->dim == 2 && (rc = element_sum2(c, &elements)))
        return rc;
    /* the cells that could not be split are degenerate elements */
    if (r->bad_cells && c->flags) {
        int64_t *pieces = calloc((size_t)c->m->ncell + 1, sizeof *pieces);
        if (!pieces)
            return NOMEM(c);
        for (int64_t t = c->m->ne; t < c->nt; t++)
            pieces[chk_orig(c, t) - c->m->ne]++;
        for (nof_idx k = 0; k < c->m->ncell; k++) {
            nof_idx n = c->m->cell_off[k + 1] - c->m->cell_off[k];
            int64_t want = c->dim == 2 ? n - 2 : 3;
            if (pieces[k] != want || (c->dim == 3 && n != 6))
                chk_flag_element(c, (int64_t)c->m->ne + k, NOF_CHECK_F_DEGENERATE);
        }
        free(pieces);
    }
    /* interior facets: the two elements on opposite sides */
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (f->t[1] < 0)
            continue;
        const double *P[2];
        for (int s = 0; s < 2; s++)
            P[s] = chk_point(c, c->tv[f->t[s] * c->nv + f->f[s]]);
        double s0, s1;
        if (c->dim == 2) {
            s0 = nof_orient2d(chk_point(c, f->v[0]), chk_point(c, f->v[1]), P[0]);
            s1 = nof_orient2d(chk_point(c, f->v[0]), chk_point(c, f->v[1]), P[1]);
        } else {
            const double *a = chk_point(c, f->v[0]), *b = chk_point(c, f->v[1]),
                         *cc = chk_point(c, f->v[2]);
            s0 = nof_orient3d(a, b, cc, P[0]);
            s1 = nof_orient3d(a, b, cc, P[1]);
        }
        if ((s0 > 0 && s1 > 0) || (s0 < 0 && s1 < 0)) {
            r->folded_facets++;
            chk_flag(c, f->t[0], NOF_CHECK_F_FOLDED);
            chk_flag(c, f->t[1], NOF_CHECK_F_FOLDED);
        }
    }
    rc = count_duplicates(c);
    if (!rc)
        rc = c->dim == 2 ? check_hull2(c, &hull) : check_hull3(c, &hull);
    if (rc)
        return rc;
    r->measure = chk_acc_value(&elements) / (c->dim == 2 ? 2.0 : 6.0);
    chk_acc diff = elements;
    chk_acc_add_acc(&diff, &hull, -1);
    r->measure_exact = chk_acc_sign(&diff) == 0;
    geometry_measure(c);
    int measure_ok = r->measure_exact &&
                     (isnan(r->geometry_measure) ||
                      fabs(r->measure - r->geometry_measure) <= r->measure_tolerance);
    r->valid = c->nt > 0 && r->inverted == 0 && r->degenerate == 0 && r->bad_cells == 0 &&
               r->nonmanifold_facets == 0 && r->folded_facets == 0 &&
               r->duplicate_points == 0 && r->boundary_crossings == 0 &&
               r->boundary_open_edges == 0 && r->misnested_loops == 0 && measure_ok;
    return 0;
}
