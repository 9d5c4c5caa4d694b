/* Region labels (flood fill that stops at locked edges) and the exchange with nof_mesh. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d_impl.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/memory.h"

static int ensure_labels(nof_dt2 *dt)
{
    if (dt->tlabel)
        return 0;
    dt->tlabel = calloc((size_t)(dt->tcap > 0 ? dt->tcap : 1), sizeof *dt->tlabel);
    return dt->tlabel ? 0 : dt2_fail(dt, NOF_ENOMEM, "out of memory for triangle labels");
}

int32_t dt2_tri_label(const nof_dt2 *dt, nof_idx t) { return dt->tlabel ? dt->tlabel[t] : 0; }

/* Floods `label` from the triangles already on dt->stack (as triangle ids, marked with
 * stamp) across unlocked edges into unmarked triangles accepted by `same` (old label
 * equal to `old`, when only_old).  Returns the number labelled. */
static nof_idx flood(nof_dt2 *dt, uint32_t stamp, int32_t label, int only_old, int32_t old)
{
    nof_idx n = 0;
    while (dt->nstack > 0) {
        nof_idx t = dt->stack[--dt->nstack];
        dt->tlabel[t] = label;
        n++;
        for (int e = 0; e < 3; e++) {
            if (dt->hf[3 * t + e] & HF_LOCKED)
                continue;
            nof_idx u = dt->tn[3 * t + e] / 3;
            if (dt->mark[u] == stamp || (only_old && dt->tlabel[u] != old))
                continue;
            dt->mark[u] = stamp;
            if (dt2_stack_push(dt, u))
                return -1;
        }
    }
    return n;
}

nof_idx dt2_flood_label(nof_dt2 *dt, nof_idx t, int32_t label)
{
    if (t < 0 || t >= dt->nt || ensure_labels(dt))
        return 0;
    uint32_t stamp = dt2_new_stamp(dt);
    if (!stamp)
        return 0;
    dt->nstack = 0;
    dt->mark[t] = stamp;
    if (dt2_stack_push(dt, t))
        return 0;
    nof_idx n = flood(dt, stamp, label, 1, dt->tlabel[t]);
    dt->nstack = 0;
    return n < 0 ? 0 : n;
}

int dt2_label_regions(nof_dt2 *dt, int remove_exterior, const double *seed_xy,
                      const int32_t *seed_label, nof_idx nseeds, int32_t unset, nof_idx *nunused)
{
    if (nunused)
        *nunused = 0;
    if (dt->nt == 0)
        return dt2_fail(dt, NOF_EINVAL, "label_regions: the triangulation is empty");
    if (ensure_labels(dt))
        return NOF_ENOMEM;
    uint32_t stamp = dt2_new_stamp(dt);
    if (!stamp)
        return dt2_fail(dt, NOF_ENOMEM, "label_regions: out of memory");
    dt->nstack = 0;
    for (nof_idx t = 0; t < dt->nt; t++)
        if (dt2_tri_is_outside(dt, t)) {
            dt->mark[t] = stamp;
            dt->tlabel[t] = NOF_NONE;
            if (remove_exterior && dt2_stack_push(dt, t))
                return NOF_ENOMEM;
        }
    if (remove_exterior && flood(dt, stamp, NOF_NONE, 0, 0) < 0)
        return dt2_fail(dt, NOF_ENOMEM, "label_regions: out of memory");
    for (nof_idx s = 0; s < nseeds; s++) {
        int32_t where;
        nof_idx h = dt2_locate(dt, seed_xy + 2 * s, NOF_NONE, &where);
        if (h < 0)
            return (int)h;
        nof_idx t = h / 3;
        if (where == NOF_DT2_OUTSIDE || dt->mark[t] == stamp) {
            if (nunused)
                (*nunused)++;
            continue;
        }
        dt->mark[t] = stamp;
        if (dt2_stack_push(dt, t) || flood(dt, stamp, seed_label[s], 0, 0) < 0)
            return dt2_fail(dt, NOF_ENOMEM, "label_regions: out of memory");
    }
    for (nof_idx t = 0; t < dt->nt; t++)
        if (dt->mark[t] != stamp)
            dt->tlabel[t] = unset;
    return 0;
}

int dt2_import_mesh(const nof_mesh *m, uint32_t flags, nof_dt2 **out, char *msg, size_t msg_cap)
{
    *out = NULL;
    if (msg && msg_cap)
        msg[0] = 0;
    if (m->dim != 2) {
        if (msg && msg_cap)
            snprintf(msg, msg_cap, "import_mesh: the mesh is %dD, not 2D", (int)m->dim);
        return NOF_EUNSUP;
    }
    nof_dt2 *dt = dt2_create();
    nof_idx *vof = dt ? nof_xrealloc_array(NULL, (size_t)(m->np > 0 ? m->np : 1), sizeof *vof) : NULL;
    if (!vof) {
        if (msg && msg_cap)
            snprintf(msg, msg_cap, "import_mesh: out of memory");
        dt2_destroy(dt);
        return NOF_ENOMEM;
    }
    int rc = dt2_insert_points(dt, m->xyz, m->np, vof);
    if (rc == 0 && m->nb > 0) /* so that the exterior holds no flat slivers along the hull */
        rc = dt2_add_bounding_box(dt);
    for (nof_idx j = 0; j < m->nb && rc == 0; j++) {
        if ((flags & NOF_DT2_IMPORT_LOCKED_ONLY) && !(m->bflags[j] & NOF_BF_LOCKED))
            continue;
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        if (a < 0 || a >= m->np || b < 0 || b >= m->np) {
            rc = dt2_fail(dt, NOF_EGEOM, "boundary segment %d has a bad vertex", (int)j);
            break;
        }
        if (vof[a] == vof[b]) {
            rc = dt2_fail(dt, NOF_EGEOM, "boundary segment %d has zero length (points %d, %d)",
                          (int)j, (int)a, (int)b);
            break;
        }
        rc = dt2_insert_segment(dt, vof[a], vof[b], (int32_t)j);
        if (rc) {
            char tmp[sizeof dt->msg];
            snprintf(tmp, sizeof tmp, "%s", dt->msg);
            dt2_fail(dt, rc, "boundary segment %d (%g, %g)-(%g, %g): %s", (int)j, m->xyz[2 * a],
                     m->xyz[2 * a + 1], m->xyz[2 * b], m->xyz[2 * b + 1], tmp);
        }
    }
    free(vof);
    if (rc) {
        if (msg && msg_cap)
            snprintf(msg, msg_cap, "%s", dt->msg);
        dt2_destroy(dt);
        return rc;
    }
    *out = dt;
    return 0;
}

/* The kept slots as a bit set with a running count per 64-bit word: slot u becomes
 * element before[u / 64] + (kept slots below u in its word).  A few hundred kilobytes for
 * millions of triangles, and lookups stay in cache. */
typedef struct kept_set {
    uint64_t *bits;
    nof_idx *before;
} kept_set;

static inline int kept(const kept_set *k, nof_idx u) { return (int)((k->bits[u >> 6] >> (u & 63)) & 1u); }

/* bit count without a library call (the build targets x86-64 without POPCNT) */
static inline int popcount64(uint64_t x)
{
    x -= (x >> 1) & UINT64_C(0x5555555555555555);
    x = (x & UINT64_C(0x3333333333333333)) + ((x >> 2) & UINT64_C(0x3333333333333333));
    x = (x + (x >> 4)) & UINT64_C(0x0f0f0f0f0f0f0f0f);
    return (int)((x * UINT64_C(0x0101010101010101)) >> 56);
}

static inline nof_idx kept_index(const kept_set *k, nof_idx u)
{
    uint64_t below = k->bits[u >> 6] & ((UINT64_C(1) << (u & 63)) - 1);
    return k->before[u >> 6] + (nof_idx)popcount64(below);
}

static int exported(const nof_dt2 *dt, nof_idx t)
{
    return !dt2_tri_is_outside(dt, t) && (!dt->tlabel || dt->tlabel[t] != NOF_NONE);
}

/* One exported sub-segment and its sort key: the parent entity, then the position along
 * it, so the entities keep the order of the entities they came from. */
typedef struct bnd_rec {
    int64_t parent;     /* tag, or nb_old + k for pure constraints (slot order) */
    double along;       /* (a - parent start) . (parent direction), for ordering only */
    nof_idx a, b;
    int32_t marker, left, right;
    uint32_t flags;
    int32_t facet;      /* bfacet of the parent entity */
} bnd_rec;

static int cmp_bnd(const void *x, const void *y)
{
    const bnd_rec *p = x, *q = y;
    if (p->parent != q->parent)
        return p->parent < q->parent ? -1 : 1;
    return (p->along > q->along) - (p->along < q->along);
}

static int export_boundary(const nof_dt2 *dt, nof_mesh *m)
{
    nof_idx n = dt2_locked_edges(dt, NULL, NULL, 0), nb_old = m->nb;
    bnd_rec *r = nof_xrealloc_array(NULL, (size_t)(n + 1), sizeof *r);
    if (!r)
        return dt2_fail(dt, NOF_ENOMEM, "export_mesh: out of memory");
    nof_idx k = 0;
    for (nof_idx h = 0; h < 3 * dt->nt; h++) {
        if ((dt->hf[h] & (HF_LOCKED | HF_FORWARD)) != (HF_LOCKED | HF_FORWARD))
            continue;
        int i = (int)(h % 3);
        nof_idx t = h / 3, o = dt->tn[h] / 3;
        int32_t tag = dt->etag[h];
        bnd_rec *e = &r[k];
        e->a = dt->tv[3 * t + dt2_next(i)];
        e->b = dt->tv[3 * t + dt2_prev(i)];
        if (tag >= 0 && tag < nb_old) {
            const double *p0 = m->xyz + 2 * (size_t)m->bverts[2 * tag];
            const double *p1 = m->xyz + 2 * (size_t)m->bverts[2 * tag + 1];
            const double *pa = dt2_xy(dt, e->a);
            e->parent = tag;
            e->along = (pa[0] - p0[0]) * (p1[0] - p0[0]) + (pa[1] - p0[1]) * (p1[1] - p0[1]);
            e->marker = m->bmarker[tag];
            e->left = m->bregion[2 * tag];
            e->right = m->bregion[2 * tag + 1];
            e->flags = m->bflags[tag];
            e->facet = m->bfacet[tag];
        } else {
            e->parent = (int64_t)nb_old + k;
            e->along = 0;
            e->marker = NOF_NONE;
            e->left = exported(dt, t) ? dt2_tri_label(dt, t) : NOF_NONE;
            e->right = exported(dt, o) ? dt2_tri_label(dt, o) : NOF_NONE;
            e->flags = NOF_BF_LOCKED;
            e->facet = NOF_NONE;
        }
        k++;
    }
    qsort(r, (size_t)n, sizeof *r, cmp_bnd);
    int rc = nof_mesh_reserve(m, m->np, n, m->ne, m->ncell, m->ncellv);
    if (rc == 0) {
        for (nof_idx j = 0; j < n; j++) {
            m->bverts[2 * j] = r[j].a;
            m->bverts[2 * j + 1] = r[j].b;
            m->bmarker[j] = r[j].marker;
            m->bregion[2 * j] = r[j].left;
            m->bregion[2 * j + 1] = r[j].right;
            m->bflags[j] = r[j].flags;
            m->bfacet[j] = r[j].facet;
        }
        m->nb = n;
    }
    free(r);
    return rc ? dt2_fail(dt, rc, "export_mesh: out of memory") : 0;
}

/* Elements of the kept triangle slots from .. to-1 (one half of the export). */
typedef struct export_job {
    const nof_dt2 *dt;
    nof_mesh *m;
    const kept_set *ks;
    nof_idx from, to;
} export_job;

static void *export_elements(void *arg)
{
    const export_job *j = arg;
    const nof_dt2 *dt = j->dt;
    nof_mesh *m = j->m;
    const kept_set *ks = j->ks;
    nof_idx e = j->from < j->to ? kept_index(ks, j->from) : 0;
    for (nof_idx t = j->from; t < j->to; t++) {
        if (!kept(ks, t))
            continue;
        uint32_t lock = 0;
        for (int f = 0; f < 3; f++) {
            nof_idx h = 3 * t + f;
            m->elem[3 * e + f] = dt->tv[h];
            nof_idx n = dt->tn[h], u = n / 3;
            m->adj[3 * e + f] = kept(ks, u) ? 3 * kept_index(ks, u) + n % 3 : NOF_NONE;
            if (dt->hf[h] & HF_LOCKED)
                lock |= 1u << f;
        }
        m->eregion[e] = dt2_tri_label(dt, t);
        m->elock[e] = lock;
        e++;
    }
    return NULL;
}

int dt2_export_mesh(const nof_dt2 *dt, nof_mesh *m, uint32_t flags)
{
    if (m->dim != 2)
        return dt2_fail(dt, NOF_EUNSUP, "export_mesh: the mesh is %dD, not 2D", (int)m->dim);
    /* new kernel vertices become mesh points */
    nof_idx np_old = m->np;
    if (dt->nv > np_old) {
        if (nof_mesh_reserve(m, dt->nv, m->nb, m->ne, m->ncell, m->ncellv))
            return dt2_fail(dt, NOF_ENOMEM, "export_mesh: out of memory for %d points", (int)dt->nv);
        for (nof_idx v = np_old; v < dt->nv; v++) {
            m->xyz[2 * v] = dt->xy[2 * v];
            m->xyz[2 * v + 1] = dt->xy[2 * v + 1];
            m->layer[v] = NOF_LAYER_NONE;
            m->parent[v] = NOF_NONE;
            m->pflags[v] = NOF_PF_STEINER;
        }
        for (nof_idx h = 0; h < 3 * dt->nt; h++)
            if (dt->hf[h] & HF_LOCKED) {
                nof_idx v = dt->tv[3 * (h / 3) + dt2_next((int)(h % 3))];
                if (v >= np_old)
                    m->pflags[v] |= NOF_PF_BOUNDARY;
            }
        m->np = dt->nv;
    }
    if ((flags & NOF_DT2_EXPORT_BOUNDARY) && export_boundary(dt, m))
        return NOF_ENOMEM;
    size_t nw = ((size_t)dt->nt + 63) / 64;
    kept_set ks = {calloc(nw + 1, sizeof *ks.bits), malloc((nw + 1) * sizeof *ks.before)};
    if (!ks.bits || !ks.before) {
        free(ks.bits);
        free(ks.before);
        return dt2_fail(dt, NOF_ENOMEM, "export_mesh: out of memory");
    }
    nof_idx ne = 0;
    for (size_t w = 0; w < nw; w++) {
        ks.before[w] = ne;
        for (nof_idx t = (nof_idx)(64 * w); t < dt->nt && t < (nof_idx)(64 * w + 64); t++)
            if (exported(dt, t))
                ks.bits[w] |= UINT64_C(1) << (t & 63);
        ne += (nof_idx)popcount64(ks.bits[w]);
    }
    nof_mesh_clear_elements(m);
    if (nof_mesh_reserve(m, m->np, m->nb, ne, m->ncell, m->ncellv)) {
        free(ks.bits);
        free(ks.before);
        return dt2_fail(dt, NOF_ENOMEM, "export_mesh: out of memory for %d triangles", (int)ne);
    }
    /* fresh arrays filled once, front to back */
    nof_advise_huge(m->elem, 3 * sizeof *m->elem * (size_t)ne);
    nof_advise_huge(m->adj, 3 * sizeof *m->adj * (size_t)ne);
    nof_advise_huge(m->eregion, sizeof *m->eregion * (size_t)ne);
    nof_advise_huge(m->elock, sizeof *m->elock * (size_t)ne);
    /* halves split at a word of the kept set, so each knows its first element */
    nof_idx mid = (nof_idx)(64 * (nw / 2));
    export_job half[2] = {{dt, m, &ks, 0, mid}, {dt, m, &ks, mid, dt->nt}};
    if (dt->nt >= DT2_PARALLEL_MIN)
        nof_run_pair(export_elements, &half[0], &half[1]);
    else {
        half[0].to = dt->nt;
        export_elements(&half[0]);
    }
    free(ks.bits);
    free(ks.before);
    m->ne = ne;
    m->adj_valid = 1;
    return 0;
}
