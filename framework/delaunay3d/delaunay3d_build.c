/* The 3D Delaunay kernel's life cycle and the unconstrained construction: create/destroy,
 * Bowyer-Watson insertion in BRIO order, export to and import from nof_mesh, queries. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"
#include "util/parallel.h"
#include "util/memory.h"

nof_dt3 *nof_dt3_create(void)
{
    nof_dt3 *dt = calloc(1, sizeof *dt);
    if (!dt)
        return NULL;
    dt->free_head = NOF_NONE;
    dt->hint = NOF_NONE;
    dt->stamp_cur = 2;
    dt->rng = 0x853c49e6748fea9bull;
    dt->o3d_bound = dt->isp_bound = INFINITY; /* no point yet */
    return dt;
}

static void free_tets(nof_dt3 *dt)
{
    dt3_big_free(dt->tt);
    dt3_big_free(dt->stamp);
    dt3_big_free(dt->tflags);
    free(dt->treg);
    dt->tt = NULL;
    dt->stamp = NULL;
    dt->tflags = NULL;
    dt->treg = NULL;
    dt->nslots = dt->cap = 0;
    dt->free_head = NOF_NONE;
    dt->nfinite = dt->nghost = 0;
    dt->has_boundary = 0;
    dt->hint = NOF_NONE;
    dt->stamp_cur = 2;
}

void nof_dt3_destroy(nof_dt3 *dt)
{
    if (!dt)
        return;
    free_tets(dt);
    free(dt->xyz);
    free(dt->vtet);
    free(dt->ext);
    free(dt->intl);
    free(dt->cav);
    free(dt->bf);
    free(dt->eh);
    free(dt->split);
    free(dt);
}

const char *nof_dt3_error(const nof_dt3 *dt) { return dt ? dt->err.msg : "no triangulation"; }
nof_idx nof_dt3_npoints(const nof_dt3 *dt) { return dt->np; }
nof_idx nof_dt3_ntets(const nof_dt3 *dt) { return dt->nfinite; }
nof_idx nof_dt3_tet_slots(const nof_dt3 *dt) { return dt->nslots; }

const double *nof_dt3_point(const nof_dt3 *dt, nof_idx i)
{
    return i >= 0 && i < dt->np ? dt3_xyz(dt, dt->intl[i]) : NULL;
}

int nof_dt3_tet(const nof_dt3 *dt, nof_idx t, nof_idx v[4], nof_idx n[4], uint32_t *lockbits)
{
    if (t < 0 || t >= dt->nslots || (dt->tflags[t] & DT3_FREE) || dt3_is_ghost(dt, t))
        return NOF_EINVAL;
    for (int f = 0; f < 4; f++) {
        if (v)
            v[f] = dt->ext[DT3_V(dt, t)[f]];
        if (n) {
            nof_idx c = DT3_NF(dt, t, f);
            n[f] = c != NOF_NONE && dt3_is_ghost(dt, c >> 2) ? NOF_NONE : c;
        }
    }
    if (lockbits)
        *lockbits = dt->tflags[t] & DT3_LOCKS;
    return 0;
}

int32_t nof_dt3_tet_region(const nof_dt3 *dt, nof_idx t)
{
    if (t < 0 || t >= dt->nslots || (dt->tflags[t] & DT3_FREE) || dt3_is_ghost(dt, t))
        return NOF_NONE;
    return dt->treg ? dt->treg[t] : 0;
}

static int same_point(const double *a, const double *b)
{
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

static int collinear(const double *a, const double *b, const double *c)
{
    static const int axes[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    for (int k = 0; k < 3; k++) {
        int x = axes[k][0], y = axes[k][1];
        double A[2] = {a[x], a[y]}, B[2] = {b[x], b[y]}, C[2] = {c[x], c[y]};
        if (nof_orient2d(A, B, C) != 0)
            return 0;
    }
    return 1;
}

/* The first tetrahedron and its four ghosts, from the first four of the points
 * base .. base+n-1 (internal ids, in insertion order) that span space.  used[] receives
 * their offsets. */
static int start_triangulation(nof_dt3 *dt, nof_idx base, nof_idx n, nof_idx used[4])
{
    nof_idx k0 = 0, k1 = NOF_NONE, k2 = NOF_NONE, k3 = NOF_NONE;
    const double *a = dt3_xyz(dt, base + k0);
    for (nof_idx k = 1; k < n && k1 == NOF_NONE; k++)
        if (!same_point(a, dt3_xyz(dt, base + k)))
            k1 = k;
    if (k1 == NOF_NONE)
        return nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: all points coincide");
    const double *b = dt3_xyz(dt, base + k1);
    for (nof_idx k = k1 + 1; k < n && k2 == NOF_NONE; k++)
        if (!collinear(a, b, dt3_xyz(dt, base + k)))
            k2 = k;
    if (k2 == NOF_NONE)
        return nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: all points are collinear");
    const double *c = dt3_xyz(dt, base + k2);
    double o = 0;
    for (nof_idx k = k2 + 1; k < n && k3 == NOF_NONE; k++)
        if ((o = nof_orient3d(a, b, c, dt3_xyz(dt, base + k))) != 0)
            k3 = k;
    if (k3 == NOF_NONE)
        return nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: all points are coplanar");
    int rc = dt3_reserve_slots(dt, 5);
    if (rc)
        return rc;
    nof_idx v[4] = {base + k0, base + k1, base + k2, base + k3};
    if (o < 0) {
        nof_idx t = v[0];
        v[0] = v[1];
        v[1] = t;
    }
    nof_idx t0 = dt3_new_slot(dt);
    memcpy(DT3_V(dt, t0), v, sizeof v);
    nof_idx slots[5] = {t0};
    for (int f = 0; f < 4; f++) {
        /* the ghost over face f: INF in place of v[f], two others swapped so that a point
         * beyond the face in place of INF makes it positive */
        nof_idx g = dt3_new_slot(dt);
        nof_idx *w = DT3_V(dt, g);
        memcpy(w, v, sizeof v);
        w[f] = DT3_INF;
        int i = (f + 1) & 3, j = (f + 2) & 3;
        nof_idx t = w[i];
        w[i] = w[j];
        w[j] = t;
        slots[f + 1] = g;
    }
    static const nof_idx none_key[1][3] = {{0, 0, 0}};
    static const nof_idx none_out[1] = {NOF_NONE};
    static const uint32_t none_lock[1] = {0};
    dt3_link_faces(dt, slots, 5, none_key, none_out, none_lock, 0);
    dt->nfinite = 1;
    dt->nghost = 4;
    dt->hint = t0;
    used[0] = k0;
    used[1] = k1;
    used[2] = k2;
    used[3] = k3;
    return 0;
}

/* Starts fetching the records and stamps of t's neighbours (t's own record is in cache):
 * by the time the cavity search reaches t, their cache misses have overlapped. */
static inline void prefetch_neighbours(const nof_dt3 *dt, nof_idx t)
{
    for (int f = 0; f < 4; f++) {
        nof_idx n = DT3_NF(dt, t, f) >> 2;
        __builtin_prefetch(DT3_V(dt, n));
        __builtin_prefetch(&dt->stamp[n]);
    }
}

/* Bowyer-Watson insertion of point ip; *merged = the vertex it coincides with or ip. */
static int insert_delaunay(nof_dt3 *dt, nof_idx ip, nof_idx *merged)
{
    const double *p = dt3_xyz(dt, ip);
    nof_idx t;
    int rc = dt3_walk(dt, p, &t);
    if (rc)
        return rc;
    *merged = ip;
    if (!dt3_is_ghost(dt, t)) {
        const nof_idx *v = DT3_V(dt, t);
        for (int i = 0; i < 4; i++)
            if (same_point(p, dt3_xyz(dt, v[i]))) {
                *merged = v[i];
                return 0;
            }
    }
    dt3_bump_stamp(dt);
    const uint32_t in = dt->stamp_cur, out = in + 1;
    dt->ncav = 0;
    dt->nbf = 0;
    if ((rc = dt3_push_cav(dt, t)))
        return rc;
    dt->stamp[t] = in;
    prefetch_neighbours(dt, t);
    /* every face of every cavity tetrahedron is classified here, so the outline is
     * collected on the way (a tetrahedron found outside stays outside) */
    for (size_t k = 0; k < dt->ncav; k++) {
        nof_idx c = dt->cav[k];
        for (int f = 0; f < 4; f++) {
            nof_idx code = DT3_NF(dt, c, f), n = code >> 2;
            uint32_t s = dt->stamp[n];
            if (s == in)
                continue;
            if (s != out) {
                if (dt3_conflict(dt, n, ip)) {
                    dt->stamp[n] = in;
                    prefetch_neighbours(dt, n);
                    if ((rc = dt3_push_cav(dt, n)))
                        return rc;
                    continue;
                }
                dt->stamp[n] = out;
            }
            if ((rc = dt3_push_bface(dt, c, f, code)))
                return rc;
        }
    }
    dt->nsplit = 0;
    return dt3_fill_cavity(dt, ip, 1, NULL);
}

static int has_constraints(nof_dt3 *dt)
{
    if (dt->has_boundary)
        return 1;
    if (!dt->maybe_locked)
        return 0;
    for (nof_idx t = 0; t < dt->nslots; t++)
        if (!(dt->tflags[t] & DT3_FREE) && (dt->tflags[t] & DT3_LOCKS))
            return 1;
    dt->maybe_locked = 0;
    return 0;
}

int nof_dt3_insert_points(nof_dt3 *dt, const double *xyz, nof_idx n, nof_idx *merged)
{
    nof_error_clear(&dt->err);
    if (n < 0 || (n > 0 && !xyz))
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: bad point array");
    if (n == 0)
        return 0;
    if (has_constraints(dt))
        return nof_error_set(&dt->err, NOF_EINVAL,
                             "delaunay3d: insert_points needs an unconstrained triangulation "
                             "(use cdk_insert)");
    if (n > INT32_MAX - dt->np)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: too many points");
    for (nof_idx i = 0; i < 3 * n; i++)
        if (!(xyz[i] - xyz[i] == 0))
            return nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: point %d is not finite",
                                 (int)(i / 3));
    nof_idx base = dt->np;
    int rc = dt3_reserve_points(dt, base + n);
    if (rc)
        return rc;
    nof_idx *order = malloc((size_t)n * sizeof *order);
    if (!order)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory");
    if (dt3_brio_order(xyz, n, order)) {
        free(order);
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory");
    }
    /* store the points in insertion order (memory locality of the cavities) */
    for (nof_idx k = 0; k < n; k++) {
        if (k + 16 < n) { /* a random gather: fetch ahead */
            const double *ahead = xyz + 3 * (size_t)order[k + 16];
            __builtin_prefetch(ahead);
            __builtin_prefetch(ahead + 2);
            __builtin_prefetch(dt->intl + base + order[k + 16], 1);
        }
        nof_idx i = base + k, e = base + order[k];
        memcpy(dt->xyz + 3 * (size_t)i, xyz + 3 * (size_t)order[k], 3 * sizeof *xyz);
        dt->ext[i] = e;
        dt->intl[e] = i;
        dt->vtet[i] = NOF_NONE;
    }
    dt->np = base + n;
    dt3_extend_box(dt, base, base + n);
    if (n > 64)
        dt->vtet_valid = 0; /* rebuilt on demand: cheaper than maintaining it in bulk */
    nof_idx used[4] = {NOF_NONE, NOF_NONE, NOF_NONE, NOF_NONE};
    if (dt->nfinite == 0 && (rc = start_triangulation(dt, base, n, used))) {
        dt->np = base;
        free(order);
        return rc;
    }
    /* about 6.7 tetrahedra per point in random sets: reserve once, grow if needed */
    if (dt3_reserve_slots(dt, dt->nslots + (nof_idx)((double)n * 6.9) + 64))
        nof_error_clear(&dt->err); /* growing on demand is still possible */
    for (nof_idx k = 0; k < n && !rc; k++) {
        nof_idx id = base + k, m = id;
        if (k != used[0] && k != used[1] && k != used[2] && k != used[3])
            rc = insert_delaunay(dt, id, &m);
        if (merged)
            merged[order[k]] = dt->ext[m];
    }
    free(order);
    return rc;
}

static inline int popcount64(uint64_t x)
{
    /* SWAR: without -mpopcnt the builtin is a libgcc call */
    x -= (x >> 1) & UINT64_C(0x5555555555555555);
    x = (x & UINT64_C(0x3333333333333333)) + ((x >> 2) & UINT64_C(0x3333333333333333));
    x = (x + (x >> 4)) & UINT64_C(0x0f0f0f0f0f0f0f0f);
    return (int)((x * UINT64_C(0x0101010101010101)) >> 56);
}

/* One half of the export: the bitmap words [w0, w1) of the live finite slots (pass 0), or
 * the elements of those words' slots (pass 1). */
typedef struct export_job {
    const nof_dt3 *dt;
    nof_mesh *m;
    uint64_t *live;
    const nof_idx *before; /* live finite slots before each word */
    size_t w0, w1;
    int32_t region;
    int pass;
} export_job;

static void *export_half(void *arg)
{
    const export_job *j = arg;
    const nof_dt3 *dt = j->dt;
    nof_idx t0 = (nof_idx)(64 * j->w0);
    nof_idx t1 = (size_t)dt->nslots < 64 * j->w1 ? dt->nslots : (nof_idx)(64 * j->w1);
    if (j->pass == 0) {
        for (nof_idx t = t0; t < t1; t++)
            if (!(dt->tflags[t] & DT3_FREE) && !dt3_is_ghost(dt, t))
                j->live[t >> 6] |= 1ull << (t & 63);
        return NULL;
    }
    nof_mesh *m = j->m;
    const uint64_t *live = j->live;
    nof_idx e = t0 < t1 ? j->before[j->w0] : 0;
    for (nof_idx t = t0; t < t1; t++) {
        if (!((live[t >> 6] >> (t & 63)) & 1u))
            continue;
        const nof_idx *v = DT3_V(dt, t);
        for (int f = 0; f < 4; f++) {
            m->elem[4 * (size_t)e + f] = dt->ext[v[f]];
            nof_idx c = v[4 + f], a = NOF_NONE;
            if (c != NOF_NONE) {
                nof_idx u = c >> 2;
                uint64_t word = live[u >> 6], bit = 1ull << (u & 63);
                if (word & bit)
                    a = 4 * (j->before[u >> 6] + (nof_idx)popcount64(word & (bit - 1))) + (c & 3);
            }
            m->adj[4 * (size_t)e + f] = a;
        }
        m->eregion[e] = j->region >= 0 || !dt->treg ? j->region : dt->treg[t];
        m->elock[e] = dt->tflags[t] & DT3_LOCKS;
        e++;
    }
    return NULL;
}

int nof_dt3_to_mesh(nof_dt3 *dt, nof_mesh *m, int32_t region)
{
    nof_error_clear(&dt->err);
    if (!m || m->dim != 3)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: to_mesh needs a 3D mesh");
    if (m->np > dt->np)
        return nof_error_set(&dt->err, NOF_EINVAL,
                             "delaunay3d: the mesh has %d points, the triangulation only %d",
                             (int)m->np, (int)dt->np);
    if (nof_mesh_reserve(m, dt->np, m->nb, dt->nfinite, m->ncell, m->ncellv))
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory for the mesh");
    for (nof_idx i = m->np; i < dt->np; i++)
        if (nof_mesh_add_point(m, dt3_xyz(dt, dt->intl[i]), NOF_LAYER_NONE, NOF_NONE, NOF_PF_STEINER, NULL))
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory for the mesh");
    /* slot -> element number: live finite slots keep their order; a bitmap with per-word
     * prefix counts (cache-resident) gives the number of any slot */
    size_t nw = ((size_t)dt->nslots + 63) / 64;
    uint64_t *live = calloc(nw ? nw : 1, sizeof *live);
    nof_idx *before = malloc((nw ? nw : 1) * sizeof *before);
    if (!live || !before) {
        free(live);
        free(before);
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory for the mesh");
    }
    /* fresh arrays filled once, front to back: huge pages halve the cost of the faults */
    size_t ne_max = (size_t)dt->nfinite;
    nof_advise_huge(m->elem, 4 * ne_max * sizeof *m->elem);
    nof_advise_huge(m->adj, 4 * ne_max * sizeof *m->adj);
    nof_advise_huge(m->eregion, ne_max * sizeof *m->eregion);
    nof_advise_huge(m->elock, ne_max * sizeof *m->elock);
    /* two halves split at a bitmap word: pass 0 marks, pass 1 writes the elements */
    export_job half[2] = {{dt, m, live, before, 0, nw / 2, region, 0},
                          {dt, m, live, before, nw / 2, nw, region, 0}};
    int two = dt->nslots >= DT3_PARALLEL_MIN;
    if (two)
        nof_run_pair(export_half, &half[0], &half[1]);
    else {
        half[0].w1 = nw;
        export_half(&half[0]);
    }
    nof_idx ne = 0;
    for (size_t w = 0; w < nw; w++) {
        before[w] = ne;
        ne += (nof_idx)popcount64(live[w]);
    }
    m->ne = ne;
    half[0].pass = half[1].pass = 1;
    if (two)
        nof_run_pair(export_half, &half[0], &half[1]);
    else
        export_half(&half[0]);
    free(live);
    free(before);
    m->adj_valid = 1;
    return 0;
}

typedef struct face_rec {
    nof_idx s[3];
    nof_idx code;
} face_rec;

static int cmp_face(const void *x, const void *y)
{
    const face_rec *a = x, *b = y;
    for (int i = 0; i < 3; i++)
        if (a->s[i] != b->s[i])
            return a->s[i] < b->s[i] ? -1 : 1;
    return a->code < b->code ? -1 : a->code > b->code;
}

/* Face adjacency of the slots by sorting all faces by their vertex triples. */
static int build_adjacency(nof_dt3 *dt)
{
    size_t nf = 4 * (size_t)dt->nslots;
    face_rec *r = malloc((nf ? nf : 1) * sizeof *r);
    if (!r)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory");
    for (size_t c = 0; c < nf; c++) {
        const nof_idx *v = DT3_V(dt, c >> 2);
        nof_idx w[3];
        int n = 0;
        for (int i = 0; i < 4; i++)
            if (i != (int)(c & 3))
                w[n++] = v[i];
        if (w[0] > w[1]) { nof_idx t = w[0]; w[0] = w[1]; w[1] = t; }
        if (w[1] > w[2]) { nof_idx t = w[1]; w[1] = w[2]; w[2] = t; }
        if (w[0] > w[1]) { nof_idx t = w[0]; w[0] = w[1]; w[1] = t; }
        memcpy(r[c].s, w, sizeof w);
        r[c].code = (nof_idx)c;
        DT3_N(dt, c) = NOF_NONE;
    }
    qsort(r, nf, sizeof *r, cmp_face);
    int rc = 0;
    for (size_t i = 0; i < nf;) {
        size_t j = i + 1;
        while (j < nf && !memcmp(r[j].s, r[i].s, sizeof r[i].s))
            j++;
        if (j - i == 2) {
            DT3_N(dt, r[i].code) = r[i + 1].code;
            DT3_N(dt, r[i + 1].code) = r[i].code;
        } else if (j - i > 2)
            rc = nof_error_set(&dt->err, NOF_EGEOM,
                               "delaunay3d: face (%d, %d, %d) is shared by %d tetrahedra",
                               (int)r[i].s[0], (int)r[i].s[1], (int)r[i].s[2], (int)(j - i));
        i = j;
    }
    free(r);
    return rc;
}

int nof_dt3_from_mesh(nof_dt3 *dt, const nof_mesh *m)
{
    nof_error_clear(&dt->err);
    if (!m || m->dim != 3)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: from_mesh needs a 3D mesh");
    free_tets(dt);
    dt->np = 0;
    int rc = dt3_reserve_points(dt, m->np);
    if (!rc)
        rc = dt3_reserve_slots(dt, m->ne + 64);
    if (rc)
        return rc;
    dt->treg = malloc((size_t)dt->cap * sizeof *dt->treg);
    if (!dt->treg)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory");
    memcpy(dt->xyz, m->xyz, 3 * (size_t)m->np * sizeof *dt->xyz);
    dt->np = m->np;
    dt3_extend_box(dt, 0, dt->np);
    for (nof_idx i = 0; i < m->np; i++) {
        dt->vtet[i] = NOF_NONE;
        dt->ext[i] = dt->intl[i] = i;
    }
    dt->vtet_valid = 1;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 4 * (size_t)t;
        for (int i = 0; i < 4; i++)
            if (v[i] < 0 || v[i] >= m->np)
                return nof_error_set(&dt->err, NOF_EINVAL,
                                     "delaunay3d: tetrahedron %d has a bad vertex %d", (int)t,
                                     (int)v[i]);
        if (nof_orient3d(dt3_xyz(dt, v[0]), dt3_xyz(dt, v[1]), dt3_xyz(dt, v[2]),
                         dt3_xyz(dt, v[3])) <= 0)
            return nof_error_set(&dt->err, NOF_EGEOM,
                                 "delaunay3d: tetrahedron %d is not positive", (int)t);
        memcpy(DT3_V(dt, t), v, 4 * sizeof *v);
        dt->tflags[t] = (uint8_t)(m->elock[t] & DT3_LOCKS);
        if (m->elock[t] & DT3_LOCKS)
            dt->maybe_locked = 1;
        dt->stamp[t] = 0;
        dt->treg[t] = m->eregion[t];
        for (int i = 0; i < 4; i++)
            dt->vtet[v[i]] = t;
    }
    dt->nslots = m->ne;
    dt->nfinite = m->ne;
    if (m->adj_valid)
        for (size_t c = 0; c < 4 * (size_t)m->ne; c++)
            DT3_N(dt, c) = m->adj[c];
    else if ((rc = build_adjacency(dt)))
        return rc;
    for (size_t c = 0; c < 4 * (size_t)m->ne; c++)
        if (DT3_N(dt, c) == NOF_NONE)
            dt->has_boundary = 1;
    dt->hint = m->ne > 0 ? 0 : NOF_NONE;
    return 0;
}

/* Containment by exhaustive search, for walks stopped by the boundary of a non-convex
 * domain. */
static int locate_scan(nof_dt3 *dt, const double *x, nof_idx *tet)
{
    for (nof_idx t = 0; t < dt->nslots; t++) {
        if ((dt->tflags[t] & DT3_FREE) || dt3_is_ghost(dt, t))
            continue;
        int f = 0;
        while (f < 4 && dt3_orient_sub(dt, t, f, x) >= 0)
            f++;
        if (f == 4) {
            *tet = t;
            dt->hint = t;
            return 0;
        }
    }
    return nof_error_set(&dt->err, NOF_EGEOM,
                         "delaunay3d: point (%g, %g, %g) is outside the triangulation", x[0],
                         x[1], x[2]);
}

int nof_dt3_locate(nof_dt3 *dt, const double *x, nof_idx *tet)
{
    nof_error_clear(&dt->err);
    if (dt->nfinite == 0)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: empty triangulation");
    nof_idx t;
    int rc = dt3_walk(dt, x, &t);
    if (rc == NOF_EALGO || rc == NOF_EINVAL)
        return rc;
    if (rc == NOF_EGEOM) {
        nof_error_clear(&dt->err);
        return locate_scan(dt, x, tet);
    }
    if (dt3_is_ghost(dt, t))
        return nof_error_set(&dt->err, NOF_EGEOM,
                             "delaunay3d: point (%g, %g, %g) is outside the convex hull", x[0],
                             x[1], x[2]);
    *tet = t;
    return 0;
}

/* ---- vertex stars, faces and edges ---- */

/* Visits the slots around vertex a (through faces containing a) until one has vertices b
 * and c (c = NOF_NONE: edge a-b); *tet receives it or NOF_NONE. */
static int find_in_star(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, nof_idx *tet)
{
    *tet = NOF_NONE;
    dt3_build_vtet(dt);
    if (a < 0 || a >= dt->np || dt->vtet[a] == NOF_NONE)
        return 0;
    dt3_bump_stamp(dt);
    const uint32_t in = dt->stamp_cur;
    dt->ncav = 0;
    nof_idx t0 = dt->vtet[a];
    int rc = dt3_push_cav(dt, t0);
    if (rc)
        return rc;
    dt->stamp[t0] = in;
    for (size_t k = 0; k < dt->ncav; k++) {
        nof_idx t = dt->cav[k];
        const nof_idx *v = DT3_V(dt, t);
        int hb = 0, hc = c == NOF_NONE;
        for (int i = 0; i < 4; i++) {
            hb |= v[i] == b;
            hc |= v[i] == c;
        }
        if (hb && hc) {
            *tet = t;
            break;
        }
        for (int f = 0; f < 4; f++) {
            if (v[f] == a)
                continue;
            nof_idx code = DT3_NF(dt, t, f);
            if (code == NOF_NONE || dt->stamp[code >> 2] == in)
                continue;
            dt->stamp[code >> 2] = in;
            if ((rc = dt3_push_cav(dt, code >> 2)))
                return rc;
        }
    }
    dt->ncav = 0;
    return 0;
}

/* Caller id -> internal id, NOF_NONE when out of range. */
static nof_idx internal_id(const nof_dt3 *dt, nof_idx e)
{
    return e >= 0 && e < dt->np ? dt->intl[e] : NOF_NONE;
}

int dt3_find_edge(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx *tet)
{
    return find_in_star(dt, a, b, NOF_NONE, tet);
}

int nof_dt3_find_edge(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx *tet)
{
    nof_error_clear(&dt->err);
    *tet = NOF_NONE;
    a = internal_id(dt, a);
    b = internal_id(dt, b);
    if (a == NOF_NONE || b == NOF_NONE)
        return 0;
    return find_in_star(dt, a, b, NOF_NONE, tet);
}

int nof_dt3_find_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, nof_idx *face)
{
    nof_error_clear(&dt->err);
    nof_idx t;
    *face = NOF_NONE;
    a = internal_id(dt, a);
    b = internal_id(dt, b);
    c = internal_id(dt, c);
    if (a == NOF_NONE || b == NOF_NONE || c == NOF_NONE)
        return 0;
    int rc = find_in_star(dt, a, b, c, &t);
    if (rc || t == NOF_NONE)
        return rc;
    const nof_idx *v = DT3_V(dt, t);
    for (int f = 0; f < 4; f++)
        if (v[f] != a && v[f] != b && v[f] != c)
            *face = 4 * t + f;
    return 0;
}

static int set_lock(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, int on)
{
    nof_idx face;
    int rc = nof_dt3_find_face(dt, a, b, c, &face);
    if (rc)
        return rc;
    if (face == NOF_NONE)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: face (%d, %d, %d) is not in the "
                             "triangulation", (int)a, (int)b, (int)c);
    nof_idx codes[2] = {face, DT3_N(dt, face)};
    for (int i = 0; i < 2; i++) {
        if (codes[i] == NOF_NONE)
            continue;
        uint8_t bit = (uint8_t)(1u << (codes[i] & 3));
        if (on) {
            dt->tflags[codes[i] >> 2] |= bit;
            dt->maybe_locked = 1;
        }
        else
            dt->tflags[codes[i] >> 2] &= (uint8_t)~bit;
    }
    return 0;
}

int nof_dt3_lock_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c) { return set_lock(dt, a, b, c, 1); }
int nof_dt3_unlock_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c) { return set_lock(dt, a, b, c, 0); }

/* ---- validation ---- */

int nof_dt3_validate(nof_dt3 *dt, int delaunay, nof_idx *bad)
{
    nof_error_clear(&dt->err);
    nof_idx nbad = 0, nfin = 0, ngh = 0;
    for (nof_idx t = 0; t < dt->nslots; t++) {
        if (dt->tflags[t] & DT3_FREE)
            continue;
        const nof_idx *v = DT3_V(dt, t);
        int ghost = dt3_is_ghost(dt, t);
        ghost ? ngh++ : nfin++;
        if (!ghost && nof_orient3d(dt3_xyz(dt, v[0]), dt3_xyz(dt, v[1]), dt3_xyz(dt, v[2]),
                                   dt3_xyz(dt, v[3])) <= 0) {
            nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: tetrahedron %d is not positive", (int)t);
            nbad++;
        }
        for (int f = 0; f < 4; f++) {
            nof_idx c = DT3_NF(dt, t, f);
            if (c == NOF_NONE)
                continue;
            nof_idx u = c >> 2;
            if (u >= dt->nslots || (dt->tflags[u] & DT3_FREE) || DT3_N(dt, c) != 4 * t + f) {
                nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: adjacency of %d face %d is not "
                              "symmetric", (int)t, f);
                nbad++;
                continue;
            }
            /* the shared face must have the same vertices, and the lock bit on both sides */
            nof_idx apex = DT3_VC(dt, c);
            int shared = 0;
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    if (i != f && DT3_V(dt, u)[j] == v[i] &&
                        DT3_V(dt, u)[j] != apex)
                        shared++;
            if (shared != 3 || (((dt->tflags[t] >> f) ^ (dt->tflags[u] >> (c & 3))) & 1u)) {
                nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: face %d of %d does not match its "
                              "neighbour", f, (int)t);
                nbad++;
                continue;
            }
            if (delaunay && !ghost && !((dt->tflags[t] >> f) & 1u) && t < u &&
                apex != DT3_INF && dt3_conflict(dt, t, apex)) {
                nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: face %d of %d is not Delaunay",
                              f, (int)t);
                nbad++;
            }
        }
    }
    if (nfin != dt->nfinite || ngh != dt->nghost) {
        nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: tetrahedron counts are off");
        nbad++;
    }
    if (bad)
        *bad = nbad;
    return nbad ? NOF_EGEOM : 0;
}
