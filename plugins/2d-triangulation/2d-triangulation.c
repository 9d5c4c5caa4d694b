/* 2d-triangulation (thesis 3.3): triangulates what the normal offsetting left empty in
 * every region, directly and without new points, and splits the layer cells into
 * triangles (quadrilaterals whose four vertices are cocircular, such as rectangles, may
 * stay cells with keep_quads).
 *
 * The void of region R is bounded by the half-edges that have the void on their left:
 * the region's boundary half-edges (R on the left) that no element edge covers, and the
 * reversed element edges that no other element of R shares.  They are linked into loops
 * by face tracing (exact angular order) and handed to the polygon triangulator. */
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "../2d-noffset/noffset2d_geom.h"
#include "triangulation2d_polygon.h"

enum { P_KEEP_QUADS };

static const nof_param_decl params[] = {
    [P_KEEP_QUADS] = {"keep_quads", NOF_PT_BOOL, "", .def = 0,
                      .doc = "keep layer quadrilaterals with cocircular vertices (rectangles) "
                             "as quad cells instead of splitting them"},
};

typedef struct dedge {
    nof_idx a, b;
    int used;
} dedge;

static int cmp_dedge(const void *x, const void *y)
{
    const dedge *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

static dedge *find_dedge(dedge *t, int32_t n, nof_idx a, nof_idx b)
{
    dedge k = {a, b, 0};
    return n > 0 ? bsearch(&k, t, (size_t)n, sizeof *t, cmp_dedge) : NULL;
}

typedef struct vec {
    dedge *d;
    int32_t n, cap;
} vec;

static int vpush(vec *v, nof_idx a, nof_idx b)
{
    if (v->n == v->cap) {
        int32_t cap = v->cap ? 2 * v->cap : 256;
        dedge *d = realloc(v->d, (size_t)cap * sizeof *d);
        if (!d)
            return NOF_ENOMEM;
        v->d = d;
        v->cap = cap;
    }
    v->d[v->n].a = a;
    v->d[v->n].b = b;
    v->d[v->n++].used = 0;
    return 0;
}

/* A copy of the elements present before this stage (the mesh is rebuilt at the end). */
typedef struct input_elems {
    nof_idx ne;
    nof_idx *elem;
    int32_t *eregion;
    nof_idx ncell;
    nof_idx *off, *verts;
    int32_t *cregion;
} input_elems;

/* the half-edges of region r's void, in *out (sorted by start) */
static int void_half_edges(const nof_mesh *m, const input_elems *in, int32_t r, vec *out)
{
    vec el = {0}, dom = {0};
    int rc = 0;
    for (nof_idx t = 0; t < in->ne && !rc; t++)
        if (in->eregion[t] == r)
            for (int k = 0; k < 3 && !rc; k++)
                rc = vpush(&el, in->elem[3 * t + k], in->elem[3 * t + (k + 1) % 3]);
    for (nof_idx c = 0; c < in->ncell && !rc; c++)
        if (in->cregion[c] == r) {
            nof_idx o = in->off[c], n = in->off[c + 1] - o;
            for (nof_idx k = 0; k < n && !rc; k++)
                rc = vpush(&el, in->verts[o + k], in->verts[o + (k + 1) % n]);
        }
    for (nof_idx j = 0; j < m->nb && !rc; j++) {
        if (m->bregion[2 * j] == m->bregion[2 * j + 1] && m->bmarker[j] == NOF_NONE)
            continue; /* a constraint inside the region (a locked front edge) */
        if (m->bregion[2 * j] == r)
            rc = vpush(&dom, m->bverts[2 * j], m->bverts[2 * j + 1]);
        if (!rc && m->bregion[2 * j + 1] == r)
            rc = vpush(&dom, m->bverts[2 * j + 1], m->bverts[2 * j]);
    }
    if (!rc) {
        if (el.n > 0)
            qsort(el.d, (size_t)el.n, sizeof *el.d, cmp_dedge);
        if (dom.n > 0)
            qsort(dom.d, (size_t)dom.n, sizeof *dom.d, cmp_dedge);
    }
    for (int32_t i = 0; i < el.n && !rc; i++) {
        dedge *e = &el.d[i];
        /* on the region's boundary first: both sides of a slit are boundary, though the
         * two element edges there are each other's reverse */
        dedge *d = find_dedge(dom.d, dom.n, e->a, e->b);
        if (d)
            d->used = 1;
        else if (!find_dedge(el.d, el.n, e->b, e->a))
            rc = vpush(out, e->b, e->a); /* not shared by two elements: faces the void */
    }
    for (int32_t i = 0; i < dom.n && !rc; i++)
        if (!dom.d[i].used)
            rc = vpush(out, dom.d[i].a, dom.d[i].b);
    if (!rc && out->n > 0)
        qsort(out->d, (size_t)out->n, sizeof *out->d, cmp_dedge);
    free(el.d);
    free(dom.d);
    return rc;
}

/* links the void half-edges into loops (the face left of u->v continues with the first
 * outgoing half-edge clockwise from v->u) */
static int trace_loops(const nof_host *h, const nof_mesh *m, vec *he, nof_idx **ids,
                       int32_t **off, int32_t *nloops)
{
    const double *xy = m->xyz;
    nof_idx *v = malloc((size_t)(he->n ? he->n : 1) * sizeof *v);
    int32_t *o = malloc((size_t)(he->n + 1) * sizeof *o);
    if (!v || !o) {
        free(v);
        free(o);
        return NOF_ENOMEM;
    }
    int32_t nv = 0, nl = 0;
    o[0] = 0;
    for (int32_t s = 0; s < he->n; s++) {
        if (he->d[s].used)
            continue;
        int32_t cur = s;
        for (;;) {
            he->d[cur].used = 1;
            v[nv++] = he->d[cur].a;
            nof_idx u = he->d[cur].a, w = he->d[cur].b;
            int32_t lo = 0, hi = he->n;
            while (lo < hi) {
                int32_t mid = (lo + hi) / 2;
                if (he->d[mid].a < w)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            int32_t best = -1;
            for (int32_t j = lo; j < he->n && he->d[j].a == w; j++)
                if (best < 0 || noffset2d_cw_before(h->pred, &xy[2 * w], &xy[2 * u],
                                                    &xy[2 * he->d[j].b], &xy[2 * he->d[best].b]))
                    best = j;
            if (best < 0 || (he->d[best].used && best != s)) {
                free(v);
                free(o);
                return NOF_EGEOM;
            }
            if (best == s)
                break;
            cur = best;
        }
        o[++nl] = nv;
    }
    *ids = v;
    *off = o;
    *nloops = nl;
    return 0;
}

static int keep_as_quad(const nof_host *h, const nof_mesh *m, const nof_idx *v, nof_idx n)
{
    if (n != 4)
        return 0;
    const double *x[4];
    for (int k = 0; k < 4; k++)
        x[k] = &m->xyz[2 * v[k]];
    for (int k = 0; k < 4; k++)
        if (h->pred->orient2d(x[k], x[(k + 1) % 4], x[(k + 2) % 4]) <= 0)
            return 0;
    return h->pred->incircle(x[0], x[1], x[2], x[3]) == 0;
}

static void free_input(input_elems *in)
{
    free(in->elem);
    free(in->eregion);
    free(in->off);
    free(in->verts);
    free(in->cregion);
}

static int triangulation2d_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-triangulation: needs a 2D mesh, got dimension %d",
                       m->dim);
    int keep_quads = h->param_bool(st, P_KEEP_QUADS);
    input_elems in = {0};
    in.ne = m->ne;
    in.ncell = m->ncell;
    in.elem = malloc((size_t)(3 * m->ne + 1) * sizeof *in.elem);
    in.eregion = malloc((size_t)(m->ne + 1) * sizeof *in.eregion);
    in.off = malloc((size_t)(m->ncell + 1) * sizeof *in.off);
    in.verts = malloc((size_t)(m->ncellv + 1) * sizeof *in.verts);
    in.cregion = malloc((size_t)(m->ncell + 1) * sizeof *in.cregion);
    triangulation2d_out out = {0};
    int rc = 0;
    if (!in.elem || !in.eregion || !in.off || !in.verts || !in.cregion) {
        rc = NOF_ENOMEM;
        goto done;
    }
    if (m->ne > 0) {
        memcpy(in.elem, m->elem, (size_t)(3 * m->ne) * sizeof *in.elem);
        memcpy(in.eregion, m->eregion, (size_t)m->ne * sizeof *in.eregion);
    }
    in.off[0] = 0;
    if (m->ncell > 0) {
        memcpy(in.off, m->cell_off, (size_t)(m->ncell + 1) * sizeof *in.off);
        memcpy(in.verts, m->cell_verts, (size_t)m->ncellv * sizeof *in.verts);
        memcpy(in.cregion, m->cell_region, (size_t)m->ncell * sizeof *in.cregion);
    }
    /* the voids, region by region; the triangles of region k are out[rstart[k] ..] */
    int32_t *rstart = malloc((size_t)(m->nregions + 2) * sizeof *rstart);
    if (!rstart) {
        rc = NOF_ENOMEM;
        goto done;
    }
    for (int32_t r = 0; r < m->nregions && !rc; r++) {
        rstart[r] = out.ntri;
        vec he = {0};
        rc = void_half_edges(m, &in, m->regions[r].id, &he);
        nof_idx *ids = NULL;
        int32_t *off = NULL, nloops = 0;
        if (!rc)
            rc = trace_loops(h, m, &he, &ids, &off, &nloops);
        if (rc == NOF_EGEOM)
            rc = h->fail(st, rc, "2d-triangulation: region %s: the unmeshed part is not bounded "
                         "by closed loops (overlapping or crossing elements?)",
                         m->regions[r].name);
        else if (!rc && nloops > 0) {
            rc = triangulation2d_domain(h->pred, h->dt2, m->xyz, ids, off, nloops, &out);
            if (rc == NOF_EGEOM || rc == NOF_EALGO)
                rc = h->fail(st, rc, "2d-triangulation: region %s: the unmeshed part (%d loops) "
                             "is not a valid polygonal domain", m->regions[r].name, (int)nloops);
        }
        free(ids);
        free(off);
        free(he.d);
    }
    rstart[m->nregions] = out.ntri;
    int32_t nvoid = out.ntri;
    /* the cells: kept, or split like any polygon */
    char *keep = calloc((size_t)(in.ncell + 1), 1);
    int32_t *cstart = malloc((size_t)(in.ncell + 1) * sizeof *cstart);
    if (!rc && (!keep || !cstart))
        rc = NOF_ENOMEM;
    for (nof_idx c = 0; c < in.ncell && !rc; c++) {
        cstart[c] = out.ntri;
        nof_idx o = in.off[c], n = in.off[c + 1] - o;
        if (keep_quads && keep_as_quad(h, m, in.verts + o, n)) {
            keep[c] = 1;
            continue;
        }
        int32_t loff[2] = {(int32_t)o, (int32_t)(o + n)};
        rc = triangulation2d_domain(h->pred, h->dt2, m->xyz, in.verts, loff, 1, &out);
        if (rc == NOF_EGEOM || rc == NOF_EALGO)
            rc = h->fail(st, rc, "2d-triangulation: cell %d is not a simple polygon", (int)c);
    }
    if (!rc) {
        cstart[in.ncell] = out.ntri;
        nof_idx nkept = 0, nkeptv = 0;
        for (nof_idx c = 0; c < in.ncell; c++)
            if (keep[c]) {
                nkept++;
                nkeptv += in.off[c + 1] - in.off[c];
            }
        h->mesh_clear_elements(m);
        rc = h->mesh_reserve(m, m->np, m->nb, in.ne + out.ntri, nkept, nkeptv);
        nof_idx id;
        for (nof_idx t = 0; t < in.ne && !rc; t++)
            rc = h->mesh_add_element(m, &in.elem[3 * t], in.eregion[t], &id);
        for (nof_idx c = 0; c < in.ncell && !rc; c++) {
            nof_idx o = in.off[c], n = in.off[c + 1] - o;
            if (keep[c])
                rc = h->mesh_add_cell(m, in.verts + o, (int32_t)n, in.cregion[c],
                                      NOF_CELL_POLYGON, &id);
            else
                for (int32_t t = cstart[c]; t < cstart[c + 1] && !rc; t++)
                    rc = h->mesh_add_element(m, &out.tri[3 * t], in.cregion[c], &id);
        }
        for (int32_t r = 0; r < m->nregions && !rc; r++)
            for (int32_t t = rstart[r]; t < rstart[r + 1] && !rc; t++)
                rc = h->mesh_add_element(m, &out.tri[3 * t], m->regions[r].id, &id);
        if (!rc) {
            h->report(st, "void_triangles", (double)nvoid);
            h->report(st, "cell_triangles", (double)(out.ntri - nvoid));
            h->report(st, "kept_quads", (double)nkept);
            h->log(st, NOF_LOG_INFO, "2d-triangulation: %d triangles in the voids, %d from %d "
                   "cells, %d quads kept", (int)nvoid, (int)(out.ntri - nvoid), (int)in.ncell,
                   (int)nkept);
        }
    }
    free(keep);
    free(cstart);
    free(rstart);
done:
    free_input(&in);
    free(out.tri);
    if (rc == NOF_ENOMEM)
        return h->fail(st, rc, "2d-triangulation: out of memory");
    return rc;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-triangulation",
    .version = "1.0",
    .summary = "triangulates the unmeshed voids without new points and splits the layer "
               "cells (thesis 3.3)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = triangulation2d_run,
};

NOF_PLUGIN_DEFINE(plugin)
