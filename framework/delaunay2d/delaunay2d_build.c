/* Bulk construction: a biased randomised insertion order (BRIO) whose rounds follow a
 * Hilbert curve, so each walk starts next to the point it looks for and the expected
 * work stays O(n log n) even for adversarial input orders.
 *
 * Round r holds the points whose index hash has r trailing one bits (probability
 * 2^-(r+1)); rounds with larger r (smaller, sparser samples) go first.  Inside a round the
 * points follow the Hilbert curve of a 2^28 x 2^28 grid laid over the bounding box, each
 * axis scaled on its own so thin layered inputs still spread over the whole curve.  The
 * order is a pure function of the input, so the triangulation is deterministic.
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d_impl.h"
#include "predicates/predicates.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/memory.h"

#define HILBERT_BITS 28
#define BRIO_MAX_ROUND 24

typedef struct sort_item {
    uint64_t key;
    nof_idx idx;
} sort_item;

/* Position of cell (x, y) along the Hilbert curve, four levels per step.  Going down the
 * levels the curve's orientation is a transposition and/or a reflection of both axes (they
 * commute), a state of two bits; hilbert_step[state][4 bits of x][4 bits of y] holds the
 * next eight bits of the index and the state after those four levels. */
#define HILBERT_STEP 4
_Static_assert(HILBERT_BITS % HILBERT_STEP == 0, "whole steps");
typedef struct hilbert_table {
    uint16_t step[4][1u << (2 * HILBERT_STEP)]; /* digits << 2 | next state */
} hilbert_table;

static void hilbert_table_init(hilbert_table *t)
{
    for (uint32_t state = 0; state < 4; state++)
        for (uint32_t xy = 0; xy < (1u << (2 * HILBERT_STEP)); xy++) {
            uint32_t x = xy >> HILBERT_STEP, y = xy & ((1u << HILBERT_STEP) - 1);
            uint32_t transpose = state & 1u, reflect = state >> 1, digits = 0;
            for (int level = HILBERT_STEP - 1; level >= 0; level--) {
                uint32_t bx = (x >> level) & 1u, by = (y >> level) & 1u;
                uint32_t rx = (transpose ? by : bx) ^ reflect, ry = (transpose ? bx : by) ^ reflect;
                digits = (digits << 2) | ((3u * rx) ^ ry);
                /* reflect when rx && !ry, transpose when !ry */
                reflect ^= rx & (ry ^ 1u);
                transpose ^= ry ^ 1u;
            }
            t->step[state][xy] = (uint16_t)(digits << 2 | reflect << 1 | transpose);
        }
}

static uint64_t hilbert_index(const hilbert_table *t, uint32_t x, uint32_t y)
{
    const uint32_t m = (1u << HILBERT_STEP) - 1;
    uint64_t d = 0;
    uint32_t state = 0;
    for (int level = HILBERT_BITS - HILBERT_STEP; level >= 0; level -= HILBERT_STEP) {
        uint32_t e = t->step[state][((x >> level) & m) << HILBERT_STEP | ((y >> level) & m)];
        d = (d << (2 * HILBERT_STEP)) | (e >> 2);
        state = e & 3u;
    }
    return d;
}

static uint32_t index_hash(uint32_t i)
{
    i += 0x9e3779b9u;
    i = (i ^ (i >> 16)) * 0x85ebca6bu;
    i = (i ^ (i >> 13)) * 0xc2b2ae35u;
    return i ^ (i >> 16);
}

static uint32_t brio_round(uint32_t i)
{
    uint32_t h = index_hash(i), r = 0;
    while ((h & 1u) && r < BRIO_MAX_ROUND) {
        h >>= 1;
        r++;
    }
    return BRIO_MAX_ROUND - r;
}

static uint32_t quantize(double x, double lo, double scale)
{
    double q = (x - lo) * scale;
    if (!(q > 0))
        return 0;
    const double top = (double)((1u << HILBERT_BITS) - 1);
    return q >= top ? (uint32_t)top : (uint32_t)q;
}

/* LSD radix sort of the 64-bit keys, 8 bits per pass; stable, so equal keys keep the
 * input order.  Passes where every key has the same digit are skipped.  With two threads
 * each counts and moves one half of the items; the first half's items of a digit go
 * before the second's, so the result is the serial sort's. */
#define RADIX_PASSES 8

typedef struct radix_job {
    sort_item *a, *b; /* items, scratch */
    size_t n;
    int nparts;
    size_t count[2][256]; /* per part, of the current pass */
    pthread_barrier_t *barrier;
} radix_job;

typedef struct radix_part {
    radix_job *job;
    int part;
} radix_part;

static void *radix_sort_part(void *arg)
{
    radix_part *rp = arg;
    radix_job *j = rp->job;
    const int p = rp->part;
    const size_t lo = j->n * (size_t)p / (size_t)j->nparts, hi = j->n * (size_t)(p + 1) / (size_t)j->nparts;
    sort_item *src = j->a, *dst = j->b;
    for (int shift = 0; shift < 8 * RADIX_PASSES; shift += 8) {
        size_t *count = j->count[p];
        memset(count, 0, sizeof j->count[p]);
        for (size_t i = lo; i < hi; i++)
            count[(src[i].key >> shift) & 0xffu]++;
        if (j->nparts > 1)
            pthread_barrier_wait(j->barrier);
        unsigned d0 = (unsigned)((src[0].key >> shift) & 0xffu);
        size_t same = 0;
        for (int q = 0; q < j->nparts; q++)
            same += j->count[q][d0];
        size_t pos[256], at = 0;
        for (int d = 0; d < 256; d++) {
            for (int q = 0; q < j->nparts; q++) {
                if (q == p)
                    pos[d] = at;
                at += j->count[q][d];
            }
        }
        if (j->nparts > 1)
            pthread_barrier_wait(j->barrier); /* every part has read every count */
        if (same == j->n)
            continue;
        for (size_t i = lo; i < hi; i++)
            dst[pos[(src[i].key >> shift) & 0xffu]++] = src[i];
        if (j->nparts > 1)
            pthread_barrier_wait(j->barrier);
        sort_item *t = src;
        src = dst;
        dst = t;
    }
    if (p == 0 && src != j->a)
        memcpy(j->a, src, j->n * sizeof *j->a);
    return NULL;
}

static int radix_sort(sort_item *a, size_t n)
{
    if (n == 0)
        return 0;
    sort_item *b = nof_xrealloc_array(NULL, n, sizeof *b);
    if (!b)
        return NOF_ENOMEM;
    nof_advise_huge(b, n * sizeof *b);
    pthread_barrier_t barrier;
    radix_job job = {a, b, n, 1, {{0}}, &barrier};
    radix_part part[2] = {{&job, 0}, {&job, 1}};
    pthread_t t;
    if (n >= DT2_PARALLEL_MIN && nof_two_cpus() && pthread_barrier_init(&barrier, NULL, 2) == 0) {
        job.nparts = 2;
        if (pthread_create(&t, NULL, radix_sort_part, &part[1]) == 0) {
            radix_sort_part(&part[0]);
            pthread_join(t, NULL);
        } else {
            job.nparts = 1;
        }
        pthread_barrier_destroy(&barrier);
        if (job.nparts == 2) {
            free(b);
            return 0;
        }
    }
    radix_sort_part(&part[0]);
    free(b);
    return 0;
}

/* Sort keys of items lo .. hi-1 (one half of brio_order's loop). */
typedef struct key_job {
    const double *xy;
    double lo[2], scale[2];
    const hilbert_table *ht;
    sort_item *items;
    nof_idx first, from, to;
} key_job;

static void *make_keys(void *arg)
{
    const key_job *k = arg;
    for (nof_idx i = k->from; i < k->to; i++) {
        uint32_t qx = quantize(k->xy[2 * (size_t)i], k->lo[0], k->scale[0]);
        uint32_t qy = quantize(k->xy[2 * (size_t)i + 1], k->lo[1], k->scale[1]);
        k->items[i].key = ((uint64_t)brio_round((uint32_t)i) << (2 * HILBERT_BITS)) |
                          hilbert_index(k->ht, qx, qy);
        k->items[i].idx = k->first + i;
    }
    return NULL;
}

/* The insertion order of the n points xy, to be vertices first .. first+n-1. */
static int brio_order(const double *xy, nof_idx first, nof_idx n, nof_idx *order)
{
    double lo[2] = {xy[0], xy[1]}, hi[2] = {xy[0], xy[1]};
    for (nof_idx i = 1; i < n; i++)
        for (int k = 0; k < 2; k++) {
            double c = xy[2 * (size_t)i + k];
            if (c < lo[k])
                lo[k] = c;
            if (c > hi[k])
                hi[k] = c;
        }
    double scale[2];
    for (int k = 0; k < 2; k++)
        scale[k] = hi[k] > lo[k] ? (double)((1u << HILBERT_BITS) - 1) / (hi[k] - lo[k]) : 0;
    sort_item *items = nof_xrealloc_array(NULL, (size_t)n, sizeof *items);
    if (!items)
        return NOF_ENOMEM;
    nof_advise_huge(items, (size_t)n * sizeof *items);
    hilbert_table ht;
    hilbert_table_init(&ht);
    key_job half[2] = {{xy, {lo[0], lo[1]}, {scale[0], scale[1]}, &ht, items, first, 0, n / 2},
                       {xy, {lo[0], lo[1]}, {scale[0], scale[1]}, &ht, items, first, n / 2, n}};
    if (n >= DT2_PARALLEL_MIN)
        nof_run_pair(make_keys, &half[0], &half[1]);
    else {
        half[0].to = n;
        make_keys(&half[0]);
    }
    int rc = radix_sort(items, (size_t)n);
    if (rc == 0)
        for (nof_idx i = 0; i < n; i++)
            order[i] = items[i].idx;
    free(items);
    return rc;
}

/* Starts an empty triangulation from the first three non-collinear of vertices
 * first .. first+n-1 (in that order); their positions go to used[3].  NOF_EGEOM when all
 * are collinear. */
static int start_triangulation(nof_dt2 *dt, nof_idx first, nof_idx n, nof_idx used[3])
{
    nof_idx ib = NOF_NONE, ic = NOF_NONE;
    const double *pa = dt2_xy(dt, first);
    for (nof_idx i = 1; i < n && ib < 0; i++) {
        const double *p = dt2_xy(dt, first + i);
        if (p[0] != pa[0] || p[1] != pa[1])
            ib = i;
    }
    if (ib < 0)
        return dt2_fail(dt, NOF_EGEOM, "insert_points: all %d points coincide", (int)n);
    const double *pb = dt2_xy(dt, first + ib);
    double o = 0;
    for (nof_idx i = ib + 1; i < n && ic < 0; i++) {
        o = nof_orient2d(pa, pb, dt2_xy(dt, first + i));
        if (o != 0)
            ic = i;
    }
    if (ic < 0)
        return dt2_fail(dt, NOF_EGEOM, "insert_points: all %d points are collinear", (int)n);
    if (o > 0)
        dt2_init_triangle(dt, first, first + ib, first + ic);
    else
        dt2_init_triangle(dt, first, first + ic, first + ib);
    used[0] = 0;
    used[1] = ib;
    used[2] = ic;
    return 0;
}

int dt2_add_bounding_box(nof_dt2 *dt)
{
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    int any = 0;
    for (nof_idx v = 0; v < dt->nv; v++) {
        if (dt->vtri[v] < 0)
            continue;
        for (int k = 0; k < 2; k++) {
            double c = dt->xy[2 * v + k];
            if (!any || c < lo[k])
                lo[k] = c;
            if (!any || c > hi[k])
                hi[k] = c;
        }
        any = 1;
    }
    if (!any || dt->naux > 0)
        return dt2_fail(dt, NOF_EINVAL, "add_bounding_box: %s", any ? "already has one" : "empty");
    double s = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    if (!(s > 0))
        s = 1;
    const double corner[4][2] = {{lo[0] - 2 * s, lo[1] - 2 * s}, {hi[0] + 2 * s, lo[1] - 2 * s},
                                 {hi[0] + 2 * s, hi[1] + 2 * s}, {lo[0] - 2 * s, hi[1] + 2 * s}};
    for (int k = 0; k < 4; k++) {
        dt->aux[2 * k] = corner[k][0];
        dt->aux[2 * k + 1] = corner[k][1];
        dt->naux = k + 1;
        int32_t where;
        nof_idx h = dt2_locate(dt, corner[k], NOF_NONE, &where);
        if (h < 0)
            return (int)h;
        int rc = where == NOF_DT2_ON_VERTEX ? dt2_fail(dt, NOF_EGEOM, "box corner is a vertex")
                                            : dt2_insert_located(dt, dt2_aux_id(k), h, where, NULL);
        if (rc)
            return rc;
    }
    return 0;
}

/* Vertex v (same coordinates) replaces vertex w in every triangle around w. */
static void take_over_vertex(nof_dt2 *dt, nof_idx w, nof_idx v)
{
    nof_idx t0 = dt->vtri[w], t = t0;
    do {
        nof_idx *tv = dt->tv + 3 * (size_t)t;
        int k = tv[0] == w ? 0 : tv[1] == w ? 1 : 2;
        tv[k] = v;
        t = dt->tn[3 * t + dt2_next(k)] / 3;
    } while (t != t0);
    dt->vtri[v] = t0;
    dt->last = t0;
}

/* tv[from .. to-1]: build ids (insertion order) back to the caller's */
typedef struct renumber_job {
    nof_idx *tv;
    const nof_idx *order;
    nof_idx first;
    size_t from, to;
} renumber_job;

static void *renumber(void *arg)
{
    const renumber_job *r = arg;
    for (size_t k = r->from; k < r->to; k++)
        if (r->tv[k] >= r->first)
            r->tv[k] = r->order[r->tv[k] - r->first];
    return NULL;
}

int dt2_insert_points(nof_dt2 *dt, const double *xy, nof_idx n, nof_idx *vertex_of)
{
    if (n < 0 || n > INT32_MAX / 3 - dt->nv)
        return dt2_fail(dt, NOF_EINVAL, "insert_points: bad number of points %d", (int)n);
    if (n == 0)
        return 0;
    for (nof_idx i = 0; i < n; i++)
        if (!isfinite(xy[2 * (size_t)i]) || !isfinite(xy[2 * (size_t)i + 1]))
            return dt2_fail(dt, NOF_EGEOM, "insert_points: point %d (%g, %g) is not finite",
                            (int)i, xy[2 * (size_t)i], xy[2 * (size_t)i + 1]);
    if (dt->nt == 0 && n < 3)
        return dt2_fail(dt, NOF_EGEOM, "insert_points: a triangulation needs three points, got %d",
                        (int)n);
    nof_idx first = dt->nv;
    int rc = dt2_reserve_vertices(dt, first + n);
    if (rc)
        return rc;
    for (nof_idx i = 0; i < n; i++)
        dt->vtri[first + i] = NOF_NONE;
    nof_idx *order = nof_xrealloc_array(NULL, (size_t)n, sizeof *order);
    nof_idx *inverse_vtri = order ? nof_xrealloc_array(NULL, (size_t)n, sizeof *order) : NULL;
    if (!inverse_vtri) {
        free(order);
        return dt2_fail(dt, NOF_ENOMEM, "insert_points: out of memory for %d points", (int)n);
    }
    nof_advise_huge(order, (size_t)n * sizeof *order);
    nof_advise_huge(inverse_vtri, (size_t)n * sizeof *order);
    rc = brio_order(xy, first, n, order);
    if (rc) {
        free(order);
        free(inverse_vtri);
        return dt2_fail(dt, rc, "insert_points: out of memory sorting %d points", (int)n);
    }
    /* Euler: n vertices plus the infinite one give 2n - 2 triangles, infinite included */
    rc = dt2_reserve_triangles(dt, dt->nt + 2 * (n + 1));
    if (rc) {
        free(order);
        free(inverse_vtri);
        return rc;
    }
    /* Build with the vertices numbered in insertion order, so that vertices near each
     * other in the plane are near each other in memory (a third faster for 10^6 random
     * points); the caller's numbering is restored at the end. */
    for (nof_idx r = 0; r < n; r++) {
        const double *p = xy + 2 * (size_t)(order[r] - first);
        dt->xy[2 * (size_t)(first + r)] = p[0];
        dt->xy[2 * (size_t)(first + r) + 1] = p[1];
    }
    nof_idx used[3] = {NOF_NONE, NOF_NONE, NOF_NONE};
    if (dt->nt == 0)
        rc = start_triangulation(dt, first, n, used);
    dt->nv = first + n;
    nof_idx hint = dt->last;
    nof_idx ndup = 0;
    for (nof_idx r = 0; r < n && rc == 0; r++) {
        if (r == used[0] || r == used[1] || r == used[2])
            continue;
        nof_idx v = first + r;
        int32_t where;
        nof_idx h = dt2_locate(dt, dt2_xy(dt, v), hint, &where);
        if (h < 0) {
            rc = (int)h;
            break;
        }
        if (where == NOF_DT2_ON_VERTEX) {
            /* of coincident points of this batch the lowest input id stays the vertex */
            nof_idx w = dt->tv[h];
            int take = w >= first && order[v - first] < order[w - first];
            if (take)
                take_over_vertex(dt, w, v);
            dt->vtri[take ? w : v] = NOF_NONE;
            ndup++;
            continue;
        }
        rc = dt2_insert_located(dt, v, h, where, NULL);
        hint = dt->last;
    }
    /* back to the caller's numbering (also after a failure: the structure stays valid) */
    size_t ntv = 3 * (size_t)dt->nt;
    renumber_job rn[2] = {{dt->tv, order, first, 0, ntv / 2}, {dt->tv, order, first, ntv / 2, ntv}};
    if (n >= DT2_PARALLEL_MIN)
        nof_run_pair(renumber, &rn[0], &rn[1]);
    else {
        rn[0].to = ntv;
        renumber(&rn[0]);
    }
    for (nof_idx r = 0; r < n; r++)
        inverse_vtri[order[r] - first] = dt->vtri[first + r];
    memcpy(dt->vtri + first, inverse_vtri, sizeof *inverse_vtri * (size_t)n);
    free(inverse_vtri);
    memcpy(dt->xy + 2 * (size_t)first, xy, 2 * sizeof(double) * (size_t)n);
    if (vertex_of && rc == 0)
        for (nof_idx i = 0; i < n; i++) {
            nof_idx v = first + i;
            vertex_of[i] = v;
            if (dt->vtri[v] < 0 && ndup > 0) { /* a duplicate: the vertex at its place */
                int32_t where;
                nof_idx h = dt2_locate(dt, dt2_xy(dt, v), NOF_NONE, &where);
                vertex_of[i] = h >= 0 && where == NOF_DT2_ON_VERTEX ? dt->tv[h] : NOF_NONE;
            }
        }
    free(order);
    return rc;
}
