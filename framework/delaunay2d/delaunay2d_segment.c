/* Constraint insertion.  The segment is walked from its first vertex: a vertex exactly on
 * it ends the current piece, the edges it crosses are collected, then removed by Sloan's
 * flip recovery (flip a crossing edge whose quadrilateral is strictly convex; a new
 * diagonal that still crosses goes back in the queue; this always terminates) and the
 * triangles around the recovered piece are made Delaunay again by Lawson flips.
 */
#include <stdlib.h>

#include "delaunay2d/delaunay2d_impl.h"
#include "predicates/predicates.h"
#include "util/error.h"

static int chain_push(nof_dt2 *dt, nof_idx v)
{
    if (dt->nchain == dt->chain_cap) {
        nof_idx cap = dt->chain_cap ? 2 * dt->chain_cap : 16;
        nof_idx *c = nof_xrealloc_array(dt->chain, (size_t)cap, sizeof *c);
        if (!c)
            return dt2_fail(dt, NOF_ENOMEM, "out of memory for a segment chain");
        dt->chain = c;
        dt->chain_cap = cap;
    }
    dt->chain[dt->nchain++] = v;
    return 0;
}

const nof_idx *dt2_segment_chain(const nof_dt2 *dt, nof_idx *n)
{
    *n = dt->nchain;
    return dt->chain;
}

/* Locks half-edge h (running along the constraint) unless a different constraint owns it. */
static int lock_piece(nof_dt2 *dt, nof_idx h, int32_t tag, nof_idx a, nof_idx b)
{
    if ((dt->hf[h] & HF_LOCKED) && dt->etag[h] != tag)
        return dt2_fail(dt, NOF_EGEOM,
                        "segment %d-%d (tag %d) overlaps the locked edge %d-%d of tag %d",
                        (int)a, (int)b, (int)tag, (int)dt->tv[3 * (h / 3) + dt2_next((int)(h % 3))],
                        (int)dt->tv[3 * (h / 3) + dt2_prev((int)(h % 3))], (int)dt->etag[h]);
    return dt2_set_lock(dt, h, tag);
}

/* Edge list of the recovery queue: vertex pairs, because flips move half-edge handles. */
typedef struct edge_queue {
    nof_idx *uv;
    size_t head, tail, cap; /* ring buffer of pairs */
} edge_queue;

static int queue_push(edge_queue *q, nof_idx u, nof_idx v)
{
    if (q->tail - q->head == q->cap) {
        size_t cap = q->cap ? 2 * q->cap : 32;
        nof_idx *n = nof_xrealloc_array(NULL, 2 * cap, sizeof *n);
        if (!n)
            return NOF_ENOMEM;
        for (size_t k = q->head; k < q->tail; k++) {
            n[2 * (k - q->head)] = q->uv[2 * (k % q->cap)];
            n[2 * (k - q->head) + 1] = q->uv[2 * (k % q->cap) + 1];
        }
        free(q->uv);
        q->uv = n;
        q->tail -= q->head;
        q->head = 0;
        q->cap = cap;
    }
    q->uv[2 * (q->tail % q->cap)] = u;
    q->uv[2 * (q->tail % q->cap) + 1] = v;
    q->tail++;
    return 0;
}

static int quad_convex(const nof_dt2 *dt, nof_idx h)
{
    int i = (int)(h % 3);
    const nof_idx *v = dt->tv + 3 * (size_t)(h / 3);
    nof_idx c = v[i], v1 = v[dt2_next(i)], v2 = v[dt2_prev(i)], d = dt->tv[dt->tn[h]];
    if (c == DT2_INF || v1 == DT2_INF || v2 == DT2_INF || d == DT2_INF)
        return 0;
    return nof_orient2d(dt2_xy(dt, c), dt2_xy(dt, v1), dt2_xy(dt, d)) > 0 &&
           nof_orient2d(dt2_xy(dt, d), dt2_xy(dt, v2), dt2_xy(dt, c)) > 0;
}

static int push_triangle_edges(nof_dt2 *dt, nof_idx h)
{
    nof_idx t = h / 3;
    int rc = 0;
    for (int e = 0; e < 3 && rc == 0; e++)
        rc = dt2_stack_push(dt, 3 * t + e);
    return rc;
}

/* Makes cur-end (no vertex strictly between them) an edge by flipping the crossing edges,
 * locks it, and re-legalises around it. */
static int recover_piece(nof_dt2 *dt, nof_idx cur, nof_idx end, edge_queue *cross,
                         edge_queue *made, int32_t tag)
{
    const double *pa = dt2_xy(dt, cur), *pb = dt2_xy(dt, end);
    size_t k0 = cross->tail - cross->head;
    size_t budget = 64 + 16 * k0 * k0 + 1000 * k0, iter = 0;
    made->head = made->tail = 0;
    while (cross->head < cross->tail) {
        if (++iter > budget)
            return dt2_fail(dt, NOF_EALGO, "segment %d-%d: flip recovery did not converge",
                            (int)cur, (int)end);
        size_t s = cross->head++ % cross->cap;
        nof_idx u = cross->uv[2 * s], v = cross->uv[2 * s + 1];
        nof_idx h = dt2_find_edge(dt, u, v);
        if (h < 0)
            return dt2_fail(dt, NOF_EALGO, "segment %d-%d: lost crossing edge %d-%d", (int)cur,
                            (int)end, (int)u, (int)v);
        if (!quad_convex(dt, h)) {
            if (queue_push(cross, u, v))
                return dt2_fail(dt, NOF_ENOMEM, "out of memory recovering a segment");
            continue;
        }
        nof_idx c = dt->tv[h], d = dt->tv[dt->tn[h]];
        dt2_flip_raw(dt, h);
        double oc = c == cur || c == end ? 0 : nof_orient2d(pa, pb, dt2_xy(dt, c));
        double od = d == cur || d == end ? 0 : nof_orient2d(pa, pb, dt2_xy(dt, d));
        int rc = (oc > 0 && od < 0) || (oc < 0 && od > 0) ? queue_push(cross, c, d)
                                                         : queue_push(made, c, d);
        if (rc)
            return dt2_fail(dt, NOF_ENOMEM, "out of memory recovering a segment");
    }
    nof_idx h = dt2_find_edge(dt, cur, end);
    if (h < 0)
        return dt2_fail(dt, NOF_EALGO, "segment %d-%d: not recovered", (int)cur, (int)end);
    int rc = lock_piece(dt, h, tag, cur, end);
    /* every retriangulated triangle has a new diagonal or the piece as an edge */
    for (size_t k = made->head; k < made->tail && rc == 0; k++) {
        nof_idx e = dt2_find_edge(dt, made->uv[2 * (k % made->cap)], made->uv[2 * (k % made->cap) + 1]);
        if (e >= 0)
            rc = push_triangle_edges(dt, e) || push_triangle_edges(dt, dt->tn[e]) ? NOF_ENOMEM : 0;
    }
    if (rc == 0)
        rc = push_triangle_edges(dt, h) || push_triangle_edges(dt, dt->tn[h]) ? NOF_ENOMEM : 0;
    if (rc) {
        dt->nstack = 0;
        return rc == NOF_ENOMEM ? dt2_fail(dt, rc, "out of memory legalising a segment") : rc;
    }
    dt2_legalize(dt);
    return 0;
}

static int same_sign(double p, double q) { return (p > 0 && q > 0) || (p < 0 && q < 0) || (p == 0 && q == 0); }

/* Collinear x lies on the ray from c through b: the differences agree in sign on both
 * axes (exact: the sign of a floating-point difference is always right). */
static int same_direction(const double *c, const double *b, const double *x)
{
    return same_sign(b[0] - c[0], x[0] - c[0]) && same_sign(b[1] - c[1], x[1] - c[1]);
}

/* One step from cur towards b: either finds a vertex on the segment adjacent to cur (an
 * existing edge, *next = it, *h_edge = that half-edge) or the edge of cur's star that the
 * segment crosses (*h_edge, *next = NOF_NONE). */
static int leave_vertex(nof_dt2 *dt, nof_idx cur, nof_idx b, nof_idx *next, nof_idx *h_edge)
{
    const double *pc = dt2_xy(dt, cur), *pb = dt2_xy(dt, b);
    nof_idx t0 = dt->vtri[cur], t = t0;
    do {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        int k = v[0] == cur ? 0 : v[1] == cur ? 1 : 2;
        nof_idx x = v[dt2_next(k)], y = v[dt2_prev(k)];
        if (x != DT2_INF) {
            double ox = nof_orient2d(pc, dt2_xy(dt, x), pb);
            if (x == b || (ox == 0 && same_direction(pc, pb, dt2_xy(dt, x)))) {
                /* x on the ray from cur towards b, and no farther than b, since b is a
                 * vertex and cannot lie inside the edge cur-x */
                *next = x;
                *h_edge = 3 * t + dt2_prev(k);
                return 0;
            }
            if (y != DT2_INF && ox > 0 && nof_orient2d(pc, dt2_xy(dt, y), pb) < 0) {
                *next = NOF_NONE;
                *h_edge = 3 * t + k;
                return 0;
            }
        }
        t = dt->tn[3 * t + dt2_next(k)] / 3;
    } while (t != t0);
    return dt2_fail(dt, NOF_EALGO, "segment %d-%d: no triangle at %d points towards %d", (int)cur,
                    (int)b, (int)cur, (int)b);
}

int dt2_insert_segment(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag)
{
    dt->nchain = 0;
    if (a < 0 || a >= dt->nv || b < 0 || b >= dt->nv || a == b || dt->vtri[a] < 0 ||
        dt->vtri[b] < 0)
        return dt2_fail(dt, NOF_EINVAL, "insert_segment: bad vertices %d-%d", (int)a, (int)b);
    edge_queue cross = {0}, made = {0};
    int rc = chain_push(dt, a);
    nof_idx cur = a;
    while (rc == 0 && cur != b) {
        nof_idx next = NOF_NONE, h = NOF_NONE;
        rc = leave_vertex(dt, cur, b, &next, &h);
        if (rc)
            break;
        if (next != NOF_NONE) { /* an existing edge along the segment */
            rc = lock_piece(dt, h, tag, a, b);
            if (rc == 0)
                rc = chain_push(dt, next);
            cur = next;
            continue;
        }
        /* walk through the crossed triangles up to b or a vertex on the segment */
        const double *pa = dt2_xy(dt, cur), *pb = dt2_xy(dt, b);
        cross.head = cross.tail = 0;
        nof_idx end = NOF_NONE;
        while (rc == 0 && end == NOF_NONE) {
            nof_idx t = h / 3;
            int i = (int)(h % 3);
            nof_idx u = dt->tv[3 * t + dt2_next(i)], v = dt->tv[3 * t + dt2_prev(i)];
            if (dt->hf[h] & HF_LOCKED) {
                rc = dt2_fail(dt, NOF_EGEOM, "segment %d-%d crosses the locked edge %d-%d",
                              (int)a, (int)b, (int)u, (int)v);
                break;
            }
            if (queue_push(&cross, u, v)) {
                rc = dt2_fail(dt, NOF_ENOMEM, "out of memory inserting a segment");
                break;
            }
            nof_idx h2 = dt->tn[h];
            int j = (int)(h2 % 3);
            nof_idx z = dt->tv[h2];
            if (z == DT2_INF) {
                rc = dt2_fail(dt, NOF_EALGO, "segment %d-%d leaves the convex hull", (int)a, (int)b);
                break;
            }
            if (z == b) {
                end = b;
                break;
            }
            double o = nof_orient2d(pa, pb, dt2_xy(dt, z));
            if (o == 0)
                end = z; /* a vertex on the segment: this piece ends there */
            else
                h = 3 * (h2 / 3) + (o > 0 ? dt2_next(j) : dt2_prev(j));
        }
        if (rc == 0)
            rc = recover_piece(dt, cur, end, &cross, &made, tag);
        if (rc == 0)
            rc = chain_push(dt, end);
        cur = end;
    }
    free(cross.uv);
    free(made.uv);
    return rc;
}
