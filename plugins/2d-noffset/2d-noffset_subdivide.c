/* Anisotropy enhancement of 2d-noffset (thesis 3.2.2, Fig. 3.6 / 6.7), after the growth:
 * see noffset2d_subdivide_cells below. */
#include <stdlib.h>
#include <string.h>

#include "noffset2d_state.h"

typedef struct edge_ref {
    nof_idx lo, hi; /* sorted vertex pair */
    int32_t cell;
} edge_ref;

static int cmp_edge_ref(const void *x, const void *y)
{
    const edge_ref *p = x, *q = y;
    if (p->lo != q->lo)
        return p->lo < q->lo ? -1 : 1;
    if (p->hi != q->hi)
        return p->hi < q->hi ? -1 : 1;
    return (p->cell > q->cell) - (p->cell < q->cell);
}

/* first entry of edge (a, b) in the sorted table, or -1 */
static int32_t find_edge(const edge_ref *t, int32_t n, nof_idx a, nof_idx b)
{
    edge_ref k = {a < b ? a : b, a < b ? b : a, -1};
    int32_t lo = 0, hi = n;
    while (lo < hi) {
        int32_t mid = (lo + hi) / 2;
        if (cmp_edge_ref(&t[mid], &k) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && t[lo].lo == k.lo && t[lo].hi == k.hi ? lo : -1;
}

typedef struct lateral {
    nof_idx lo, hi;    /* key */
    nof_idx base, top; /* growth direction base -> top */
    int32_t level;     /* 2^level pieces */
    nof_idx first;     /* first of the 2^level - 1 inner points, base to top */
} lateral;

static int cmp_lateral(const void *x, const void *y)
{
    const lateral *p = x, *q = y;
    if (p->lo != q->lo)
        return p->lo < q->lo ? -1 : 1;
    return (p->hi > q->hi) - (p->hi < q->hi);
}

static const lateral *find_lateral(const lateral *t, int32_t n, nof_idx a, nof_idx b)
{
    lateral k = {a < b ? a : b, a < b ? b : a, 0, 0, 0, 0};
    const lateral *r = n > 0 ? bsearch(&k, t, (size_t)n, sizeof *t, cmp_lateral) : NULL;
    return r;
}

/* points of lateral edge l from vertex `from` (base or top) to the other end, inclusive;
 * returns their number */
static int lateral_points(const lateral *l, nof_idx from, nof_idx *out)
{
    int n = 1 << l->level, k = 0;
    int up = from == l->base;
    for (int i = 0; i <= n; i++) {
        int j = up ? i : n - i;
        out[k++] = j == 0 ? l->base : j == n ? l->top : l->first + j - 1;
    }
    return k;
}

/* Anisotropy enhancement (thesis 3.2.2, Fig. 3.6 / 6.7): a quadrilateral of a front with
 * `subdivide` = s is cut parallel to the front into 2^s thinner ones; neighbours across a
 * lateral edge differ by at most one level, so a coarser neighbour gets at most one
 * extra (hanging) vertex per slice and no node is highly connected.  Rebuilds g->c/g->cv
 * and returns the new inner layer edges in *se. */
int noffset2d_subdivide_cells(nf *g, slice_edge **se, int32_t *nse)
{
    *se = NULL;
    *nse = 0;
    int any = 0;
    for (int32_t c = 0; c < g->nc; c++)
        if (g->c[c].quad && g->c[c].subdiv > 0)
            any = 1;
    if (!any)
        return 0;
    int rc = 0;
    edge_ref *t = malloc((size_t)g->ncv * sizeof *t);
    int32_t *lev = malloc((size_t)g->nc * sizeof *lev);
    lateral *lat = malloc((size_t)(2 * g->nc) * sizeof *lat);
    nof_idx *ncv = NULL;
    int32_t nncv = 0, ncvcap = 0;
    slice_edge *out = NULL;
    int32_t nout = 0, outcap = 0;
    int32_t nlat = 0;
    if (!t || !lev || !lat) {
        rc = NOF_ENOMEM;
        goto done;
    }
    int32_t nt = 0;
    for (int32_t c = 0; c < g->nc; c++) {
        const nf_cell *cl = &g->c[c];
        lev[c] = cl->quad ? (cl->subdiv > 20 ? 20 : cl->subdiv) : 0;
        for (int i = 0; i < cl->nv; i++) {
            nof_idx a = g->cv[cl->off + i], b = g->cv[cl->off + (i + 1) % cl->nv];
            t[nt].lo = a < b ? a : b;
            t[nt].hi = a < b ? b : a;
            t[nt++].cell = c;
        }
    }
    qsort(t, (size_t)nt, sizeof *t, cmp_edge_ref);
    /* a lateral edge on a wall (a chain end that slid) cannot take inner points: they
     * would not lie exactly on the wall */
    for (int32_t i = 0; i < g->nit; i++) {
        const nf_item *it = &g->it[i];
        if (it->kind != IT_SEG)
            continue;
        nof_idx lo = it->v[0] < it->v[1] ? it->v[0] : it->v[1];
        nof_idx hi = it->v[0] < it->v[1] ? it->v[1] : it->v[0];
        for (int32_t k = find_edge(t, nt, lo, hi); k >= 0 && k < nt && t[k].lo == lo && t[k].hi == hi;
             k++) {
            const nf_cell *cl = &g->c[t[k].cell];
            const nof_idx *v = &g->cv[cl->off];
            int left = (v[0] == lo || v[3] == lo) && (v[0] == hi || v[3] == hi);
            int right = (v[1] == lo || v[2] == lo) && (v[1] == hi || v[2] == hi);
            if (cl->quad && (left || right))
                lev[t[k].cell] = 0;
        }
    }
    /* neighbours across a lateral edge differ by at most one level */
    for (int changed = 1; changed;) {
        changed = 0;
        for (int32_t c = 0; c < g->nc; c++) {
            const nf_cell *cl = &g->c[c];
            if (!cl->quad || lev[c] == 0)
                continue;
            for (int s = 0; s < 2; s++) {
                nof_idx a = g->cv[cl->off + (s ? 1 : 0)], b = g->cv[cl->off + (s ? 2 : 3)];
                for (int32_t k = find_edge(t, nt, a, b); k >= 0 && k < nt && t[k].lo == (a < b ? a : b) &&
                                                         t[k].hi == (a < b ? b : a);
                     k++)
                    if (t[k].cell != c && lev[c] > lev[t[k].cell] + 1) {
                        lev[c] = lev[t[k].cell] + 1;
                        changed = 1;
                    }
            }
        }
    }
    /* lateral edges and their inner points */
    for (int32_t c = 0; c < g->nc; c++) {
        const nf_cell *cl = &g->c[c];
        if (!cl->quad || lev[c] == 0)
            continue;
        for (int s = 0; s < 2; s++) {
            nof_idx a = g->cv[cl->off + (s ? 1 : 0)], b = g->cv[cl->off + (s ? 2 : 3)];
            lateral k = {a < b ? a : b, a < b ? b : a, a, b, lev[c], NOF_NONE};
            lat[nlat++] = k;
        }
    }
    if (nlat > 0)
        qsort(lat, (size_t)nlat, sizeof *lat, cmp_lateral);
    int32_t w = 0;
    for (int32_t i = 0; i < nlat; i++) {
        if (w > 0 && lat[w - 1].lo == lat[i].lo && lat[w - 1].hi == lat[i].hi) {
            if (lat[i].level > lat[w - 1].level)
                lat[w - 1].level = lat[i].level;
            continue;
        }
        lat[w++] = lat[i];
    }
    nlat = w;
    for (int32_t i = 0; i < nlat && !rc; i++) {
        lateral *l = &lat[i];
        int n = 1 << l->level;
        l->first = g->np;
        for (int j = 1; j < n && !rc; j++) {
            const double *p = &g->xy[2 * l->base], *q = &g->xy[2 * l->top];
            double tt = (double)j / n;
            double x[2] = {p[0] + tt * (q[0] - p[0]), p[1] + tt * (q[1] - p[1])};
            nof_idx id;
            rc = noffset2d_add_point(g, x, g->layer[l->top], l->base, &id);
        }
    }
    if (rc)
        goto done;
    /* the new cell list */
    nf_cell *cells = NULL;
    int32_t ncells = 0, ccap = 0;
    for (int32_t c = 0; c < g->nc && !rc; c++) {
        const nf_cell *cl = &g->c[c];
        const nof_idx *v = &g->cv[cl->off];
        if (cl->quad && lev[c] > 0) {
            const lateral *lp = find_lateral(lat, nlat, v[0], v[3]);
            const lateral *lq = find_lateral(lat, nlat, v[1], v[2]);
            int np_ = (1 << lp->level) + 1, nq = (1 << lq->level) + 1;
            nof_idx *ps = malloc((size_t)(np_ + nq) * sizeof *ps);
            if (!ps) {
                rc = NOF_ENOMEM;
                break;
            }
            nof_idx *qs = ps + np_;
            lateral_points(lp, v[0], ps);
            lateral_points(lq, v[1], qs);
            int n = 1 << lev[c], sp = (np_ - 1) / n, sq = (nq - 1) / n;
            for (int i = 0; i < n && !rc; i++) {
                int need = sp + sq + 2;
                if (RESERVE(ncv, ncvcap, nncv + need) || RESERVE(cells, ccap, ncells + 1)) {
                    rc = NOF_ENOMEM;
                    break;
                }
                nf_cell *nc = &cells[ncells++];
                *nc = *cl;
                nc->off = nncv;
                for (int j = i * sq; j <= (i + 1) * sq; j++)
                    ncv[nncv++] = qs[j];
                for (int j = (i + 1) * sp; j >= i * sp; j--)
                    ncv[nncv++] = ps[j];
                nc->nv = nncv - nc->off;
                nc->quad = 0;
                if (i + 1 < n) {
                    if (RESERVE(out, outcap, nout + 1)) {
                        rc = NOF_ENOMEM;
                        break;
                    }
                    out[nout].a = ps[(i + 1) * sp];
                    out[nout].b = qs[(i + 1) * sq];
                    out[nout++].region = cl->region;
                }
            }
            free(ps);
            continue;
        }
        /* any other cell: insert the inner points of its subdivided edges */
        int need = cl->nv;
        for (int i = 0; i < cl->nv; i++) {
            const lateral *l = find_lateral(lat, nlat, v[i], v[(i + 1) % cl->nv]);
            if (l)
                need += (1 << l->level) - 1;
        }
        if (RESERVE(ncv, ncvcap, nncv + need) || RESERVE(cells, ccap, ncells + 1)) {
            rc = NOF_ENOMEM;
            break;
        }
        nf_cell *nc = &cells[ncells++];
        *nc = *cl;
        nc->off = nncv;
        for (int i = 0; i < cl->nv; i++) {
            nof_idx a = v[i], b = v[(i + 1) % cl->nv];
            const lateral *l = find_lateral(lat, nlat, a, b);
            if (!l) {
                ncv[nncv++] = a;
                continue;
            }
            int n = 1 << l->level;
            int up = a == l->base;
            for (int j = 0; j < n; j++) {
                int k = up ? j : n - j;
                ncv[nncv++] = k == 0 ? l->base : k == n ? l->top : l->first + k - 1;
            }
        }
        nc->nv = nncv - nc->off;
        if (nc->nv != cl->nv)
            nc->quad = 0;
    }
    if (!rc) {
        free(g->c);
        free(g->cv);
        g->c = cells;
        g->nc = g->nccap = ncells;
        g->cv = ncv;
        g->ncv = g->ncvcap = nncv;
        ncv = NULL;
        cells = NULL;
        *se = out;
        *nse = nout;
        out = NULL;
    }
    free(cells);
done:
    free(t);
    free(lev);
    free(lat);
    free(ncv);
    free(out);
    return rc;
}

