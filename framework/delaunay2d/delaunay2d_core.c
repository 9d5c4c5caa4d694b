/* Core of the 2D kernel: storage, walking point location, point insertion by triangle /
 * edge split followed by Lawson flips, the flip itself and the conflict tests.
 *
 * The vertex at infinity makes every triangle have three neighbours: a point outside the
 * convex hull lies in an infinite triangle, splitting it is the same code as splitting a
 * finite one, and the flips of infinite edges that follow restore the hull's convexity.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d_impl.h"
#include "predicates/predicates.h"
#include "util/error.h"
#include "util/memory.h"

int dt2_fail(const nof_dt2 *dt, int code, const char *fmt, ...)
{
    /* the message buffer is the one field a const query writes */
    nof_dt2 *w = (nof_dt2 *)dt;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->msg, sizeof w->msg, fmt, ap);
    va_end(ap);
    return code;
}

nof_dt2 *dt2_create(void)
{
    nof_dt2 *dt = calloc(1, sizeof *dt);
    if (!dt)
        return NULL;
    dt->last = NOF_NONE;
    dt->rng = 0x2545f491u;
    return dt;
}

void dt2_destroy(nof_dt2 *dt)
{
    if (!dt)
        return;
    free(dt->xy);
    free(dt->vtri);
    free(dt->tv);
    free(dt->tn);
    free(dt->hf);
    free(dt->etag);
    free(dt->tlabel);
    free(dt->stack);
    free(dt->chain);
    free(dt->mark);
    free(dt);
}

const char *dt2_error(const nof_dt2 *dt) { return dt ? dt->msg : "no triangulation"; }

/* Capacity growth: exact when asked for a large block, doubling for one-by-one growth. */
static nof_idx grown_cap(nof_idx cap, nof_idx want)
{
    size_t n = (size_t)cap * 2;
    if (n < (size_t)want)
        n = (size_t)want;
    if (n < 16)
        n = 16;
    if (n > INT32_MAX / 3)
        n = INT32_MAX / 3;
    return (nof_idx)n;
}

int dt2_reserve_vertices(nof_dt2 *dt, nof_idx nv)
{
    if (nv <= dt->vcap)
        return 0;
    if (nv > INT32_MAX / 3)
        return dt2_fail(dt, NOF_ENOMEM, "too many vertices (%d)", (int)nv);
    nof_idx cap = grown_cap(dt->vcap, nv);
    double *xy = nof_xrealloc_array(dt->xy, 2 * (size_t)cap, sizeof *xy);
    if (!xy)
        return dt2_fail(dt, NOF_ENOMEM, "out of memory for %d vertices", (int)cap);
    dt->xy = xy;
    nof_advise_huge(xy, 2 * (size_t)cap * sizeof *xy);
    nof_idx *vt = nof_xrealloc_array(dt->vtri, (size_t)cap, sizeof *vt);
    if (!vt)
        return dt2_fail(dt, NOF_ENOMEM, "out of memory for %d vertices", (int)cap);
    dt->vtri = vt;
    nof_advise_huge(vt, (size_t)cap * sizeof *vt);
    dt->vcap = cap;
    return 0;
}

static int grow_array(void **p, size_t n, size_t size)
{
    void *q = nof_xrealloc_array(*p, n, size);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    nof_advise_huge(q, n * size);
    return 0;
}

int dt2_reserve_triangles(nof_dt2 *dt, nof_idx nt)
{
    if (nt <= dt->tcap)
        return 0;
    if (nt > INT32_MAX / 3)
        return dt2_fail(dt, NOF_ENOMEM, "too many triangles (%d)", (int)nt);
    nof_idx cap = grown_cap(dt->tcap, nt);
    size_t n3 = 3 * (size_t)cap;
    if (grow_array((void **)&dt->tv, n3, sizeof *dt->tv) ||
        grow_array((void **)&dt->tn, n3, sizeof *dt->tn) ||
        grow_array((void **)&dt->hf, n3, sizeof *dt->hf) ||
        (dt->etag && grow_array((void **)&dt->etag, n3, sizeof *dt->etag)) ||
        (dt->tlabel && grow_array((void **)&dt->tlabel, (size_t)cap, sizeof *dt->tlabel)))
        return dt2_fail(dt, NOF_ENOMEM, "out of memory for %d triangles", (int)cap);
    dt->tcap = cap;
    return 0;
}

int dt2_stack_push(nof_dt2 *dt, nof_idx h)
{
    if (dt->nstack == dt->stack_cap) {
        nof_idx cap = grown_cap(dt->stack_cap, dt->nstack + 1);
        if (grow_array((void **)&dt->stack, (size_t)cap, sizeof *dt->stack))
            return dt2_fail(dt, NOF_ENOMEM, "out of memory for the flip stack");
        dt->stack_cap = cap;
    }
    dt->stack[dt->nstack++] = h;
    return 0;
}

uint32_t dt2_new_stamp(nof_dt2 *dt)
{
    if (dt->mark_cap < dt->tcap) {
        uint32_t *m = nof_xrealloc_array(dt->mark, (size_t)dt->tcap, sizeof *m);
        if (!m)
            return 0;
        memset(m + dt->mark_cap, 0, sizeof *m * (size_t)(dt->tcap - dt->mark_cap));
        dt->mark = m;
        dt->mark_cap = dt->tcap;
    }
    if (++dt->stamp == 0) { /* wrapped: clear all old stamps */
        memset(dt->mark, 0, sizeof *dt->mark * (size_t)dt->mark_cap);
        dt->stamp = 1;
    }
    return dt->stamp;
}

/* Half-edge h gets neighbour n (and n gets h), with constraint bits f and tag. */
static inline void link_edge(nof_dt2 *dt, nof_idx h, nof_idx n, uint8_t f, int32_t tag)
{
    dt->tn[h] = n;
    dt->tn[n] = h;
    dt->hf[h] = f;
    if (dt->etag)
        dt->etag[h] = tag;
}

static inline void set_tri(nof_dt2 *dt, nof_idx t, nof_idx a, nof_idx b, nof_idx c)
{
    nof_idx *v = dt->tv + 3 * (size_t)t;
    v[0] = a;
    v[1] = b;
    v[2] = c;
}

static inline void set_vtri(nof_dt2 *dt, nof_idx v, nof_idx t)
{
    if (v >= 0)
        dt->vtri[v] = t;
}

static inline int32_t tag_of(const nof_dt2 *dt, nof_idx h) { return dt->etag ? dt->etag[h] : -1; }

/* A new triangle slot (capacity reserved by the caller) with the label of `like`. */
static nof_idx new_tri(nof_dt2 *dt, nof_idx like)
{
    nof_idx t = dt->nt++;
    dt->hf[3 * t] = dt->hf[3 * t + 1] = dt->hf[3 * t + 2] = 0;
    if (dt->etag)
        dt->etag[3 * t] = dt->etag[3 * t + 1] = dt->etag[3 * t + 2] = -1;
    if (dt->tlabel)
        dt->tlabel[t] = like >= 0 ? dt->tlabel[like] : 0;
    return t;
}

void dt2_init_triangle(nof_dt2 *dt, nof_idx a, nof_idx b, nof_idx c)
{
    nof_idx t0 = new_tri(dt, NOF_NONE), t1 = new_tri(dt, NOF_NONE), t2 = new_tri(dt, NOF_NONE),
            t3 = new_tri(dt, NOF_NONE);
    set_tri(dt, t0, a, b, c);
    set_tri(dt, t1, b, a, DT2_INF);
    set_tri(dt, t2, c, b, DT2_INF);
    set_tri(dt, t3, a, c, DT2_INF);
    link_edge(dt, 3 * t0 + 2, 3 * t1 + 2, 0, -1);
    link_edge(dt, 3 * t0 + 0, 3 * t2 + 2, 0, -1);
    link_edge(dt, 3 * t0 + 1, 3 * t3 + 2, 0, -1);
    link_edge(dt, 3 * t1 + 0, 3 * t3 + 1, 0, -1);
    link_edge(dt, 3 * t2 + 0, 3 * t1 + 1, 0, -1);
    link_edge(dt, 3 * t3 + 0, 3 * t2 + 1, 0, -1);
    dt->hf[3 * t0 + 2] = dt->hf[3 * t0 + 0] = dt->hf[3 * t0 + 1] = 0;
    dt->vtri[a] = dt->vtri[b] = dt->vtri[c] = t0;
    dt->last = t0;
}

int dt2_conflict(const nof_dt2 *dt, nof_idx t, const double *q)
{
    const nof_idx *v = dt->tv + 3 * (size_t)t;
    int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : v[2] == DT2_INF ? 2 : -1;
    if (k < 0)
        return nof_incircle(dt2_xy(dt, v[0]), dt2_xy(dt, v[1]), dt2_xy(dt, v[2]), q) > 0;
    /* the circumcircle of an infinite triangle degenerates to the open half-plane beyond
     * its hull edge plus the open edge itself */
    const double *u = dt2_xy(dt, v[dt2_next(k)]), *w = dt2_xy(dt, v[dt2_prev(k)]);
    double o = nof_orient2d(u, w, q);
    if (o != 0)
        return o > 0;
    int ax = u[0] != w[0] ? 0 : 1; /* collinear: compare along a coordinate that varies */
    return (q[ax] - u[ax] > 0) == (w[ax] - u[ax] > 0) && (w[ax] - q[ax] > 0) == (w[ax] - u[ax] > 0) &&
           q[ax] != u[ax] && q[ax] != w[ax];
}

int dt2_edge_illegal(const nof_dt2 *dt, nof_idx h)
{
    nof_idx t1 = h / 3;
    int i = (int)(h % 3);
    nof_idx d = dt->tv[dt->tn[h]];
    if (d == DT2_INF)
        return 0;
    const nof_idx *v = dt->tv + 3 * (size_t)t1;
    if (v[0] != DT2_INF && v[1] != DT2_INF && v[2] != DT2_INF)
        return nof_incircle(dt2_xy(dt, v[0]), dt2_xy(dt, v[1]), dt2_xy(dt, v[2]), dt2_xy(dt, d)) > 0;
    if (v[i] == DT2_INF)
        return 0; /* a hull edge: the apex beyond it is inside the hull */
    /* an edge to the vertex at infinity: flip only when the hull is not convex there,
     * strictly, so the new finite triangle is never flat */
    int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : 2;
    return nof_orient2d(dt2_xy(dt, v[dt2_next(k)]), dt2_xy(dt, v[dt2_prev(k)]), dt2_xy(dt, d)) > 0;
}

void dt2_flip_raw(nof_dt2 *dt, nof_idx h)
{
    nof_idx t1 = h / 3, h2 = dt->tn[h], t2 = h2 / 3;
    int i = (int)(h % 3), j = (int)(h2 % 3);
    nof_idx *v1p = dt->tv + 3 * (size_t)t1, *v2p = dt->tv + 3 * (size_t)t2;
    nof_idx c1 = v1p[i], v1 = v1p[dt2_next(i)], v2 = v1p[dt2_prev(i)], d = v2p[j];
    nof_idx hA = 3 * t1 + dt2_prev(i), hB = 3 * t1 + dt2_next(i);
    nof_idx hC = 3 * t2 + dt2_next(j), hD = 3 * t2 + dt2_prev(j);
    nof_idx nA = dt->tn[hA], nB = dt->tn[hB], nC = dt->tn[hC], nD = dt->tn[hD];
    uint8_t fA = dt->hf[hA], fB = dt->hf[hB], fC = dt->hf[hC], fD = dt->hf[hD];
    int32_t gA = tag_of(dt, hA), gB = tag_of(dt, hB), gC = tag_of(dt, hC), gD = tag_of(dt, hD);
    set_tri(dt, t1, c1, v1, d);
    set_tri(dt, t2, d, v2, c1);
    link_edge(dt, 3 * t1 + 0, nC, fC, gC);
    link_edge(dt, 3 * t1 + 2, nA, fA, gA);
    link_edge(dt, 3 * t2 + 0, nB, fB, gB);
    link_edge(dt, 3 * t2 + 2, nD, fD, gD);
    link_edge(dt, 3 * t1 + 1, 3 * t2 + 1, 0, -1);
    dt->hf[3 * t2 + 1] = 0;
    if (dt->etag)
        dt->etag[3 * t2 + 1] = -1;
    set_vtri(dt, v1, t1);
    set_vtri(dt, v2, t2);
}

nof_idx dt2_legalize(nof_dt2 *dt)
{
    nof_idx nflips = 0;
    while (dt->nstack > 0) {
        nof_idx h = dt->stack[--dt->nstack];
        if ((dt->hf[h] & HF_LOCKED) || !dt2_edge_illegal(dt, h))
            continue;
        dt2_flip_raw(dt, h);
        nflips++;
        nof_idx t1 = h / 3, t2 = dt->tn[3 * t1 + 1] / 3;
        /* the four edges of the quadrilateral may have become illegal */
        dt2_stack_push(dt, 3 * t1 + 0);
        dt2_stack_push(dt, 3 * t1 + 2);
        dt2_stack_push(dt, 3 * t2 + 0);
        dt2_stack_push(dt, 3 * t2 + 2);
    }
    return nflips;
}

/* Lawson flips after inserting a point: only the edges opposite the new point can become
 * illegal, and after a flip only the two new ones opposite it. */
static nof_idx legalize_around_point(nof_dt2 *dt)
{
    nof_idx nflips = 0;
    while (dt->nstack > 0) {
        nof_idx h = dt->stack[--dt->nstack];
        if ((dt->hf[h] & HF_LOCKED) || !dt2_edge_illegal(dt, h))
            continue;
        nof_idx t1 = h / 3, t2 = dt->tn[h] / 3;
        dt2_flip_raw(dt, h);
        nflips++;
        /* new t1 = (p, v1, d), new t2 = (d, v2, p) */
        dt->stack[dt->nstack++] = 3 * t1 + 0; /* room: we just popped one, push two */
        if (dt2_stack_push(dt, 3 * t2 + 2))
            return -1;
    }
    return nflips;
}

/* Splits triangle t at new vertex p into three. */
static void split_triangle(nof_dt2 *dt, nof_idx t, nof_idx p)
{
    nof_idx *v = dt->tv + 3 * (size_t)t;
    nof_idx a = v[0], b = v[1], c = v[2];
    nof_idx n0 = dt->tn[3 * t], n1 = dt->tn[3 * t + 1], n2 = dt->tn[3 * t + 2];
    uint8_t f0 = dt->hf[3 * t], f1 = dt->hf[3 * t + 1], f2 = dt->hf[3 * t + 2];
    int32_t g0 = tag_of(dt, 3 * t), g1 = tag_of(dt, 3 * t + 1), g2 = tag_of(dt, 3 * t + 2);
    nof_idx t0 = t, t1 = new_tri(dt, t), t2 = new_tri(dt, t);
    set_tri(dt, t0, a, b, p);
    set_tri(dt, t1, b, c, p);
    set_tri(dt, t2, c, a, p);
    link_edge(dt, 3 * t0 + 2, n2, f2, g2);
    link_edge(dt, 3 * t1 + 2, n0, f0, g0);
    link_edge(dt, 3 * t2 + 2, n1, f1, g1);
    link_edge(dt, 3 * t0 + 0, 3 * t1 + 1, 0, -1);
    link_edge(dt, 3 * t0 + 1, 3 * t2 + 0, 0, -1);
    link_edge(dt, 3 * t1 + 0, 3 * t2 + 1, 0, -1);
    dt->hf[3 * t1 + 1] = dt->hf[3 * t2 + 0] = dt->hf[3 * t2 + 1] = 0;
    if (dt->etag)
        dt->etag[3 * t1 + 1] = dt->etag[3 * t2 + 0] = dt->etag[3 * t2 + 1] = -1;
    set_vtri(dt, p, t0);
    set_vtri(dt, c, t1);
    dt->last = t0;
    dt->stack[0] = 3 * t0 + 2;
    dt->stack[1] = 3 * t1 + 2;
    dt->stack[2] = 3 * t2 + 2;
    dt->nstack = 3;
}

/* Splits the edge h (and both triangles beside it) at new vertex p; a locked edge stays
 * locked in both pieces. */
static void split_edge(nof_dt2 *dt, nof_idx h, nof_idx p, nof_dt2_insert_info *info)
{
    nof_idx t1 = h / 3, h2 = dt->tn[h], t2 = h2 / 3;
    int i = (int)(h % 3), j = (int)(h2 % 3);
    nof_idx c1 = dt->tv[3 * t1 + i], v1 = dt->tv[3 * t1 + dt2_next(i)],
            v2 = dt->tv[3 * t1 + dt2_prev(i)], d = dt->tv[3 * t2 + j];
    nof_idx hA = 3 * t1 + dt2_prev(i), hB = 3 * t1 + dt2_next(i);
    nof_idx hC = 3 * t2 + dt2_next(j), hD = 3 * t2 + dt2_prev(j);
    nof_idx nA = dt->tn[hA], nB = dt->tn[hB], nC = dt->tn[hC], nD = dt->tn[hD];
    uint8_t fA = dt->hf[hA], fB = dt->hf[hB], fC = dt->hf[hC], fD = dt->hf[hD];
    int32_t gA = tag_of(dt, hA), gB = tag_of(dt, hB), gC = tag_of(dt, hC), gD = tag_of(dt, hD);
    uint8_t f1 = dt->hf[h], f2 = dt->hf[h2];
    int32_t g = tag_of(dt, h);
    if (info && (f1 & HF_LOCKED)) {
        info->split_a = (f1 & HF_FORWARD) ? v1 : v2;
        info->split_b = (f1 & HF_FORWARD) ? v2 : v1;
        info->split_tag = g;
    }
    nof_idx t3 = new_tri(dt, t1), t4 = new_tri(dt, t2);
    set_tri(dt, t1, c1, v1, p);
    set_tri(dt, t3, c1, p, v2);
    set_tri(dt, t2, d, v2, p);
    set_tri(dt, t4, d, p, v1);
    link_edge(dt, 3 * t1 + 2, nA, fA, gA);
    link_edge(dt, 3 * t3 + 1, nB, fB, gB);
    link_edge(dt, 3 * t2 + 2, nD, fD, gD);
    link_edge(dt, 3 * t4 + 1, nC, fC, gC);
    link_edge(dt, 3 * t1 + 1, 3 * t3 + 2, 0, -1);
    link_edge(dt, 3 * t2 + 1, 3 * t4 + 2, 0, -1);
    dt->hf[3 * t3 + 2] = dt->hf[3 * t4 + 2] = 0;
    link_edge(dt, 3 * t1 + 0, 3 * t4 + 0, f1, g);
    link_edge(dt, 3 * t3 + 0, 3 * t2 + 0, f1, g);
    dt->hf[3 * t4 + 0] = dt->hf[3 * t2 + 0] = f2;
    if (dt->etag)
        dt->etag[3 * t3 + 2] = dt->etag[3 * t4 + 2] = dt->etag[3 * t4 + 0] = dt->etag[3 * t2 + 0] =
            f1 ? g : -1;
    set_vtri(dt, p, t1);
    set_vtri(dt, v1, t1);
    set_vtri(dt, v2, t3);
    dt->last = t1;
    dt->stack[0] = 3 * t1 + 2;
    dt->stack[1] = 3 * t3 + 1;
    dt->stack[2] = 3 * t2 + 2;
    dt->stack[3] = 3 * t4 + 1;
    dt->nstack = 4;
}

int dt2_insert_located(nof_dt2 *dt, nof_idx v, nof_idx h, int32_t where, nof_dt2_insert_info *info)
{
    if (info) {
        info->where = where;
        info->vertex = v;
        info->split_a = info->split_b = NOF_NONE;
        info->split_tag = -1;
        info->nflips = 0;
    }
    if (where == NOF_DT2_ON_VERTEX) {
        dt->vtri[v] = NOF_NONE;
        if (info)
            info->vertex = dt->tv[h];
        return 0;
    }
    int rc = dt2_reserve_triangles(dt, dt->nt + 2);
    if (rc == 0 && dt->stack_cap < 8) {
        nof_idx *s = nof_xrealloc_array(dt->stack, 64, sizeof *s);
        if (!s)
            rc = dt2_fail(dt, NOF_ENOMEM, "out of memory for the flip stack");
        else {
            dt->stack = s;
            dt->stack_cap = 64;
        }
    }
    if (rc)
        return rc;
    if (where == NOF_DT2_ON_EDGE)
        split_edge(dt, h, v, info);
    else
        split_triangle(dt, h / 3, v);
    nof_idx nf = legalize_around_point(dt);
    if (nf < 0) {
        dt->nstack = 0;
        return dt2_fail(dt, NOF_ENOMEM, "out of memory for the flip stack");
    }
    if (info)
        info->nflips = nf;
    if (v >= 0)
        dt->last = dt->vtri[v];
    return 0;
}

/* ---- point location ---- */

static inline uint32_t next_random(nof_dt2 *dt)
{
    uint32_t x = dt->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    dt->rng = x;
    return x;
}

/* Position of collinear q relative to segment uw: -1 before u, 0 at u, 1 strictly
 * between, 2 at w, 3 beyond w.  Exact: coordinate comparisons only. */
static int collinear_position(const double *u, const double *w, const double *q)
{
    if (q[0] == u[0] && q[1] == u[1])
        return 0;
    if (q[0] == w[0] && q[1] == w[1])
        return 2;
    int ax = u[0] != w[0] ? 0 : 1;
    double s = w[ax] > u[ax] ? 1 : -1;
    if (s * (q[ax] - u[ax]) < 0)
        return -1;
    if (s * (q[ax] - w[ax]) > 0)
        return 3;
    return 1;
}

/* Brute force over every triangle: the fallback when a walk takes too long (it cannot
 * cycle in a Delaunay triangulation, and with the randomised start edge practically never
 * elsewhere, but library code must not loop forever). */
static nof_idx locate_scan(const nof_dt2 *dt, const double *p, int32_t *where)
{
    nof_idx best_out = NOF_NONE;
    for (nof_idx t = 0; t < dt->nt; t++) {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        if (dt2_tri_has_inf(dt, t)) {
            int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : 2;
            if (best_out == NOF_NONE &&
                nof_orient2d(dt2_xy(dt, v[dt2_next(k)]), dt2_xy(dt, v[dt2_prev(k)]), p) > 0)
                best_out = 3 * t + k;
            continue;
        }
        int zmask = 0, neg = 0;
        for (int e = 0; e < 3 && !neg; e++) {
            double o = nof_orient2d(dt2_xy(dt, v[dt2_next(e)]), dt2_xy(dt, v[dt2_prev(e)]), p);
            if (o < 0)
                neg = 1;
            else if (o == 0)
                zmask |= 1 << e;
        }
        if (neg)
            continue;
        if (zmask == 0) {
            *where = NOF_DT2_IN_TRIANGLE;
            return 3 * t;
        }
        for (int e = 0; e < 3; e++)
            if (zmask == (1 << e)) {
                *where = NOF_DT2_ON_EDGE;
                return 3 * t + e;
            }
        for (int k = 0; k < 3; k++)
            if (!(zmask & (1 << k))) {
                *where = NOF_DT2_ON_VERTEX;
                return 3 * t + k;
            }
    }
    *where = NOF_DT2_OUTSIDE;
    return best_out;
}

nof_idx dt2_locate(const nof_dt2 *dt, const double *p, nof_idx hint, int32_t *where)
{
    nof_dt2 *w = (nof_dt2 *)dt; /* only the walk's random state changes */
    if (dt->nt == 0)
        return dt2_fail(dt, NOF_EINVAL, "locate: the triangulation is empty");
    nof_idx t = hint >= 0 && hint < dt->nt ? hint : dt->last >= 0 && dt->last < dt->nt ? dt->last : 0;
    if (dt2_tri_has_inf(dt, t)) {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : 2;
        t = dt->tn[3 * t + k] / 3;
    }
    int from = -1;
    size_t steps = 0, limit = 4 * (size_t)dt->nt + 64;
    for (;;) {
        if (++steps > limit)
            return locate_scan(dt, p, where);
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        if (v[0] == DT2_INF || v[1] == DT2_INF || v[2] == DT2_INF) {
            int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : 2;
            const double *u = dt2_xy(dt, v[dt2_next(k)]), *x = dt2_xy(dt, v[dt2_prev(k)]);
            double o = nof_orient2d(u, x, p);
            if (o > 0) {
                *where = NOF_DT2_OUTSIDE;
                return 3 * t + k;
            }
            nof_idx n;
            if (o < 0) {
                n = dt->tn[3 * t + k];
            } else {
                switch (collinear_position(u, x, p)) {
                case 0:
                    *where = NOF_DT2_ON_VERTEX;
                    return 3 * t + dt2_next(k);
                case 2:
                    *where = NOF_DT2_ON_VERTEX;
                    return 3 * t + dt2_prev(k);
                case 1:
                    *where = NOF_DT2_ON_EDGE;
                    return 3 * t + k;
                case 3: /* along the hull, past x */
                    n = dt->tn[3 * t + dt2_next(k)];
                    break;
                default:
                    n = dt->tn[3 * t + dt2_prev(k)];
                    break;
                }
            }
            t = n / 3;
            from = (int)(n % 3);
            continue;
        }
        int r = (int)(next_random(w) % 3u), zmask = 0;
        nof_idx n = NOF_NONE;
        for (int j = 0; j < 3; j++) {
            int e = r + j >= 3 ? r + j - 3 : r + j;
            if (e == from)
                continue;
            double o = nof_orient2d(dt2_xy(dt, v[dt2_next(e)]), dt2_xy(dt, v[dt2_prev(e)]), p);
            if (o < 0) {
                n = dt->tn[3 * t + e];
                break;
            }
            if (o == 0)
                zmask |= 1 << e;
        }
        if (n != NOF_NONE) {
            t = n / 3;
            from = (int)(n % 3);
            continue;
        }
        if (zmask == 0) {
            *where = NOF_DT2_IN_TRIANGLE;
            return 3 * t;
        }
        for (int e = 0; e < 3; e++)
            if (zmask == (1 << e)) {
                *where = NOF_DT2_ON_EDGE;
                return 3 * t + e;
            }
        for (int k = 0; k < 3; k++)
            if (!(zmask & (1 << k))) {
                *where = NOF_DT2_ON_VERTEX;
                return 3 * t + k;
            }
    }
}

int dt2_insert(nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_insert_info *info)
{
    if (dt->nt == 0)
        return dt2_fail(dt, NOF_EINVAL,
                        "insert: empty triangulation (start with insert_points of three or more "
                        "non-collinear points)");
    if (!isfinite(xy[0]) || !isfinite(xy[1]))
        return dt2_fail(dt, NOF_EGEOM, "insert: point (%g, %g) is not finite", xy[0], xy[1]);
    int32_t where;
    nof_idx h = dt2_locate(dt, xy, hint, &where);
    if (h < 0)
        return (int)h;
    if (where == NOF_DT2_ON_VERTEX) {
        if (info) {
            info->where = where;
            info->vertex = dt->tv[h];
            info->split_a = info->split_b = NOF_NONE;
            info->split_tag = -1;
            info->nflips = 0;
        }
        return 0;
    }
    int rc = dt2_reserve_vertices(dt, dt->nv + 1);
    if (rc)
        return rc;
    nof_idx v = dt->nv++;
    dt->xy[2 * v] = xy[0];
    dt->xy[2 * v + 1] = xy[1];
    dt->vtri[v] = NOF_NONE;
    rc = dt2_insert_located(dt, v, h, where, info);
    if (rc)
        dt->nv--;
    return rc;
}

int dt2_insert_on_edge(nof_dt2 *dt, nof_idx a, nof_idx b, const double *xy,
                       nof_dt2_insert_info *info)
{
    nof_idx h = dt2_find_edge(dt, a, b);
    if (h < 0)
        return dt2_fail(dt, NOF_EINVAL, "insert_on_edge: %d-%d is not an edge", (int)a, (int)b);
    if (!isfinite(xy[0]) || !isfinite(xy[1]))
        return dt2_fail(dt, NOF_EGEOM, "insert_on_edge: point (%g, %g) is not finite", xy[0], xy[1]);
    /* the triangles (apex, a, p), (apex, p, b) of a finite apex must be positive; beside
     * the vertex at infinity any position is valid (the flips that follow restore the
     * hull's convexity) */
    const double *pa = dt2_xy(dt, a), *pb = dt2_xy(dt, b);
    nof_idx c = dt->tv[h], d = dt->tv[dt->tn[h]];
    int ok = 1;
    if (c != DT2_INF)
        ok = nof_orient2d(dt2_xy(dt, c), pa, xy) > 0 && nof_orient2d(dt2_xy(dt, c), xy, pb) > 0;
    if (ok && d != DT2_INF)
        ok = nof_orient2d(dt2_xy(dt, d), pb, xy) > 0 && nof_orient2d(dt2_xy(dt, d), xy, pa) > 0;
    if (!ok)
        return dt2_fail(dt, NOF_EGEOM, "insert_on_edge: (%.17g, %.17g) does not split edge %d-%d",
                        xy[0], xy[1], (int)a, (int)b);
    int rc = dt2_reserve_vertices(dt, dt->nv + 1);
    if (rc)
        return rc;
    nof_idx v = dt->nv++;
    dt->xy[2 * v] = xy[0];
    dt->xy[2 * v + 1] = xy[1];
    dt->vtri[v] = NOF_NONE;
    rc = dt2_insert_located(dt, v, h, NOF_DT2_ON_EDGE, info);
    if (rc)
        dt->nv--;
    return rc;
}

/* ---- flips and locks ---- */

int dt2_flip(nof_dt2 *dt, nof_idx h)
{
    if (h < 0 || h >= 3 * dt->nt)
        return dt2_fail(dt, NOF_EINVAL, "flip: no half-edge %d", (int)h);
    if (dt->hf[h] & HF_LOCKED)
        return dt2_fail(dt, NOF_EINVAL, "flip: edge %d is locked", (int)h);
    nof_idx h2 = dt->tn[h];
    int i = (int)(h % 3);
    const nof_idx *v = dt->tv + 3 * (size_t)(h / 3);
    nof_idx c1 = v[i], v1 = v[dt2_next(i)], v2 = v[dt2_prev(i)], d = dt->tv[h2];
    if (c1 == DT2_INF || v1 == DT2_INF || v2 == DT2_INF || d == DT2_INF)
        return dt2_fail(dt, NOF_EINVAL, "flip: edge %d is on the convex hull", (int)h);
    const double *pc = dt2_xy(dt, c1), *p1 = dt2_xy(dt, v1), *p2 = dt2_xy(dt, v2), *pd = dt2_xy(dt, d);
    if (!(nof_orient2d(pc, p1, pd) > 0 && nof_orient2d(pd, p2, pc) > 0))
        return dt2_fail(dt, NOF_EINVAL, "flip: the quadrilateral of edge %d-%d is not strictly convex",
                        (int)v1, (int)v2);
    dt2_flip_raw(dt, h);
    return 0;
}

int dt2_edge_is_delaunay(const nof_dt2 *dt, nof_idx h)
{
    if (h < 0 || h >= 3 * dt->nt)
        return 0;
    return !dt2_edge_illegal(dt, h);
}

int dt2_make_delaunay(nof_dt2 *dt, nof_idx *nflips)
{
    for (nof_idx h = 0; h < 3 * dt->nt; h++)
        if (h < dt->tn[h] && !(dt->hf[h] & HF_LOCKED))
            if (dt2_stack_push(dt, h)) {
                dt->nstack = 0;
                return NOF_ENOMEM;
            }
    nof_idx n = dt2_legalize(dt);
    if (nflips)
        *nflips = n;
    return 0;
}

int dt2_set_lock(nof_dt2 *dt, nof_idx h, int32_t tag)
{
    if (!dt->etag) {
        dt->etag = nof_xrealloc_array(NULL, 3 * (size_t)dt->tcap, sizeof *dt->etag);
        if (!dt->etag)
            return dt2_fail(dt, NOF_ENOMEM, "out of memory for edge tags");
        for (size_t k = 0; k < 3 * (size_t)dt->tcap; k++)
            dt->etag[k] = -1;
    }
    nof_idx h2 = dt->tn[h];
    dt->hf[h] = HF_LOCKED | HF_FORWARD;
    dt->hf[h2] = HF_LOCKED;
    dt->etag[h] = dt->etag[h2] = tag;
    return 0;
}

int dt2_lock_edge(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag)
{
    nof_idx h = dt2_find_edge(dt, a, b);
    if (h < 0)
        return dt2_fail(dt, NOF_EINVAL, "lock_edge: %d-%d is not an edge", (int)a, (int)b);
    return dt2_set_lock(dt, h, tag);
}

int dt2_unlock_edge(nof_dt2 *dt, nof_idx a, nof_idx b)
{
    nof_idx h = dt2_find_edge(dt, a, b);
    if (h < 0)
        return dt2_fail(dt, NOF_EINVAL, "unlock_edge: %d-%d is not an edge", (int)a, (int)b);
    nof_idx h2 = dt->tn[h];
    dt->hf[h] = dt->hf[h2] = 0;
    if (dt->etag)
        dt->etag[h] = dt->etag[h2] = -1;
    return 0;
}

int dt2_edge_locked(const nof_dt2 *dt, nof_idx h, int32_t *tag, int32_t *forward)
{
    if (h < 0 || h >= 3 * dt->nt || !(dt->hf[h] & HF_LOCKED))
        return 0;
    if (tag)
        *tag = tag_of(dt, h);
    if (forward)
        *forward = (dt->hf[h] & HF_FORWARD) != 0;
    return 1;
}

nof_idx dt2_locked_edges(const nof_dt2 *dt, nof_idx *ab, int32_t *tags, nof_idx cap)
{
    nof_idx n = 0;
    for (nof_idx h = 0; h < 3 * dt->nt; h++) {
        if ((dt->hf[h] & (HF_LOCKED | HF_FORWARD)) != (HF_LOCKED | HF_FORWARD))
            continue;
        if (n < cap) {
            nof_idx t = h / 3;
            int i = (int)(h % 3);
            if (ab) {
                ab[2 * n] = dt->tv[3 * t + dt2_next(i)];
                ab[2 * n + 1] = dt->tv[3 * t + dt2_prev(i)];
            }
            if (tags)
                tags[n] = tag_of(dt, h);
        }
        n++;
    }
    return n;
}

/* ---- navigation ---- */

nof_idx dt2_nvertices(const nof_dt2 *dt) { return dt->nv; }
nof_idx dt2_ntriangles(const nof_dt2 *dt) { return dt->nt; }

const double *dt2_vertex_xy(const nof_dt2 *dt, nof_idx v)
{
    return v >= 0 && v < dt->nv ? dt2_xy(dt, v) : NULL;
}

nof_idx dt2_tri_vertex(const nof_dt2 *dt, nof_idx t, int i) { return dt->tv[3 * (size_t)t + i]; }
nof_idx dt2_neighbor(const nof_dt2 *dt, nof_idx h) { return dt->tn[h]; }
int dt2_is_infinite(const nof_dt2 *dt, nof_idx t) { return dt2_tri_is_outside(dt, t); }

nof_idx dt2_vertex_triangle(const nof_dt2 *dt, nof_idx v)
{
    return v >= 0 && v < dt->nv ? dt->vtri[v] : NOF_NONE;
}

nof_idx dt2_find_edge(const nof_dt2 *dt, nof_idx a, nof_idx b)
{
    nof_idx lowest = dt2_aux_id(dt->naux - 1); /* the lowest valid id: a box corner or INF */
    if (a < lowest || a >= dt->nv || b < lowest || b >= dt->nv || a == b)
        return NOF_NONE;
    if (a < 0) { /* no vertex -> triangle link for INF and box corners: look from b */
        nof_idx h = b >= 0 ? dt2_find_edge(dt, b, a) : NOF_NONE;
        return h >= 0 ? dt->tn[h] : NOF_NONE;
    }
    nof_idx t0 = dt->vtri[a];
    if (t0 < 0)
        return NOF_NONE;
    nof_idx t = t0;
    do {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        int k = v[0] == a ? 0 : v[1] == a ? 1 : 2;
        if (v[dt2_next(k)] == b)
            return 3 * t + dt2_prev(k); /* edge a->b is opposite the third vertex */
        /* turn counter-clockwise around a: cross the edge a - v[k+2] */
        t = dt->tn[3 * t + dt2_next(k)] / 3;
    } while (t != t0);
    return NOF_NONE;
}
