/* The boundary-grid engine: edge splitting under caps, end limits and 2:1 balance. */
#include "2d-boundary_grid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int grid_nomem(const boundary_grid *g)
{
    return g->h->fail(g->st, NOF_ENOMEM, "boundary grid: out of memory");
}

/* Grows the per-entity arrays to hold n entities. */
static int ensure_entities(boundary_grid *g, nof_idx n)
{
    if (n <= g->ent_cap)
        return 0;
    size_t c = (size_t)g->ent_cap * 2;
    if (c < (size_t)n)
        c = (size_t)n;
    if (c < 64)
        c = 64;
    double *cap = realloc(g->cap, c * sizeof *cap);
    if (cap)
        g->cap = cap;
    double *lim = realloc(g->lim, 2 * c * sizeof *lim);
    if (lim)
        g->lim = lim;
    nof_idx *next = realloc(g->next, c * sizeof *next);
    if (next)
        g->next = next;
    uint32_t *version = realloc(g->version, c * sizeof *version);
    if (version)
        g->version = version;
    if (!cap || !lim || !next || !version)
        return grid_nomem(g);
    g->ent_cap = (nof_idx)c;
    return 0;
}

static int ensure_points(boundary_grid *g, nof_idx n)
{
    if (n <= g->pt_cap)
        return 0;
    size_t c = (size_t)g->pt_cap * 2;
    if (c < (size_t)n)
        c = (size_t)n;
    if (c < 64)
        c = 64;
    nof_idx **inc = realloc(g->inc, c * sizeof *inc);
    if (inc)
        g->inc = inc;
    int32_t *ninc = realloc(g->ninc, c * sizeof *ninc);
    if (ninc)
        g->ninc = ninc;
    int32_t *cinc = realloc(g->cinc, c * sizeof *cinc);
    if (cinc)
        g->cinc = cinc;
    if (!inc || !ninc || !cinc)
        return grid_nomem(g);
    for (size_t i = (size_t)g->pt_cap; i < c; i++) {
        g->inc[i] = NULL;
        g->ninc[i] = 0;
        g->cinc[i] = 0;
    }
    g->pt_cap = (nof_idx)c;
    return 0;
}

static int incidence_add(boundary_grid *g, nof_idx v, nof_idx j)
{
    if (g->ninc[v] == g->cinc[v]) {
        int32_t c = g->cinc[v] ? 2 * g->cinc[v] : 4;
        nof_idx *p = realloc(g->inc[v], (size_t)c * sizeof *p);
        if (!p)
            return grid_nomem(g);
        g->inc[v] = p;
        g->cinc[v] = c;
    }
    g->inc[v][g->ninc[v]++] = j;
    return 0;
}

static void incidence_replace(boundary_grid *g, nof_idx v, nof_idx old_j, nof_idx new_j)
{
    for (int32_t i = 0; i < g->ninc[v]; i++)
        if (g->inc[v][i] == old_j) {
            g->inc[v][i] = new_j;
            return;
        }
}

int boundary_grid_init(boundary_grid *g, const nof_host *h, nof_stage *st, nof_mesh *m,
                       int64_t max_points)
{
    memset(g, 0, sizeof *g);
    g->h = h;
    g->st = st;
    g->m = m;
    g->nb_input = m->nb;
    g->max_points = max_points;
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "boundary grid: the mesh is %dD, only 2D is supported",
                       (int)m->dim);
    int rc = ensure_entities(g, m->nb);
    if (rc == 0)
        rc = ensure_points(g, m->np);
    if (rc)
        return rc;
    for (nof_idx j = 0; j < m->nb; j++) {
        g->cap[j] = HUGE_VAL;
        g->lim[2 * j] = g->lim[2 * j + 1] = HUGE_VAL;
        g->next[j] = NOF_NONE;
        g->version[j] = 0;
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        if (a < 0 || a >= m->np || b < 0 || b >= m->np || a == b)
            return h->fail(st, NOF_EGEOM, "boundary entity %d has invalid vertices %d, %d",
                           (int)j, (int)a, (int)b);
        if ((rc = incidence_add(g, a, j)) || (rc = incidence_add(g, b, j)))
            return rc;
    }
    return 0;
}

int boundary_grid_load_hglob(boundary_grid *g, const char *who)
{
    const nof_host *h = g->h;
    const nof_mesh *m = g->m;
    for (nof_idx j = 0; j < m->nb; j++) {
        const int32_t left = m->bregion[2 * j], right = m->bregion[2 * j + 1];
        nof_boundary_sizing s;
        int rc = h->sizing_boundary(g->st, m->bmarker[j], left, right,
                                    left != NOF_NONE ? left : right, &s);
        if (rc)
            return h->fail(g->st, rc, "%s: no sizing for boundary marker %d", who,
                           (int)m->bmarker[j]);
        if (!(s.hglob > 0)) {
            const nof_boundary_info *bi = h->boundary_by_marker(m, m->bmarker[j]);
            return h->fail(g->st, NOF_EINVAL,
                           "%s: hglob = %g for boundary '%s' (marker %d) must be positive", who,
                           s.hglob, bi && bi->name ? bi->name : "?", (int)m->bmarker[j]);
        }
        g->cap[j] = s.hglob;
    }
    return 0;
}

void boundary_grid_free(boundary_grid *g)
{
    for (nof_idx i = 0; i < g->pt_cap; i++)
        free(g->inc[i]);
    free(g->inc);
    free(g->ninc);
    free(g->cinc);
    free(g->cap);
    free(g->lim);
    free(g->next);
    free(g->version);
    memset(g, 0, sizeof *g);
}

double boundary_grid_length(const nof_mesh *m, nof_idx j)
{
    const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
    return hypot(b[0] - a[0], b[1] - a[1]);
}

double boundary_grid_allowed(const boundary_grid *g, nof_idx j)
{
    double l = g->cap[j];
    if (g->lim[2 * j] < l)
        l = g->lim[2 * j];
    if (g->lim[2 * j + 1] < l)
        l = g->lim[2 * j + 1];
    return l;
}

nof_idx boundary_grid_other(const nof_mesh *m, nof_idx j, nof_idx v)
{
    return m->bverts[2 * j] == v ? m->bverts[2 * j + 1] : m->bverts[2 * j];
}

int32_t boundary_grid_ccw_region(const nof_mesh *m, nof_idx j, nof_idx v)
{
    /* leaving v along a -> b, the left side is bregion[2j]; along b -> a it is the right */
    return m->bverts[2 * j] == v ? m->bregion[2 * j] : m->bregion[2 * j + 1];
}

static int split_params(boundary_grid *g, nof_idx j, int32_t k, const double *ts, nof_idx *last);

int boundary_grid_split_many(boundary_grid *g, nof_idx j, int32_t k, const double *ts,
                             nof_idx *last)
{
    for (int32_t i = 0; i + 1 < k; i++)
        if (!(ts[i] > 0 && ts[i] < 1) || (i > 0 && !(ts[i] > ts[i - 1])))
            return g->h->fail(g->st, NOF_EINVAL,
                              "boundary grid: split parameters must increase inside (0, 1)");
    return split_params(g, j, k, ts, last);
}

int boundary_grid_subdivide(boundary_grid *g, nof_idx j, int32_t k, nof_idx *last)
{
    return split_params(g, j, k, NULL, last);
}

static int split_params(boundary_grid *g, nof_idx j, int32_t k, const double *ts, nof_idx *last)
{
    nof_mesh *m = g->m;
    const nof_host *h = g->h;
    if (k < 2) {
        if (last)
            *last = j;
        return 0;
    }
    if ((int64_t)m->np + k - 1 > g->max_points)
        return h->fail(g->st, NOF_EALGO,
                       "boundary grid: more than max_points = %lld points would be needed",
                       (long long)g->max_points);
    int rc = h->mesh_reserve(m, m->np + k - 1, m->nb + k - 1, m->ne, m->ncell, m->ncellv);
    if (rc)
        return h->fail(g->st, rc, "boundary grid: cannot grow the mesh");
    if ((rc = ensure_entities(g, m->nb + k - 1)) || (rc = ensure_points(g, m->np + k - 1)))
        return rc;
    const nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
    const double xa = m->xyz[2 * a], ya = m->xyz[2 * a + 1];
    const double dx = m->xyz[2 * b] - xa, dy = m->xyz[2 * b + 1] - ya;
    const int32_t marker = m->bmarker[j], left = m->bregion[2 * j],
                  right = m->bregion[2 * j + 1];
    const uint32_t flags = m->bflags[j];
    const int32_t facet = m->bfacet ? m->bfacet[j] : NOF_NONE; /* the pieces lie on it too */
    const double cap = g->cap[j], lim_b = g->lim[2 * j + 1];
    const nof_idx after = g->next[j];
    nof_idx prev_ent = j, prev_pt = a;
    for (int32_t i = 1; i <= k; i++) {
        nof_idx pt = b;
        if (i < k) {
            const double t = ts ? ts[i - 1] : (double)i / (double)k;
            const double x[2] = {xa + t * dx, ya + t * dy};
            rc = h->mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_BOUNDARY, &pt);
            if (rc)
                return h->fail(g->st, rc, "boundary grid: cannot add a point");
        }
        nof_idx ent = j;
        if (i == 1) {
            m->bverts[2 * j + 1] = pt;
            g->lim[2 * j + 1] = HUGE_VAL;
            g->version[j]++;
        } else {
            const nof_idx v[2] = {prev_pt, pt};
            rc = h->mesh_add_boundary(m, v, marker, left, right, flags, &ent);
            if (rc)
                return h->fail(g->st, rc, "boundary grid: cannot add a boundary entity");
            if (m->bfacet)
                m->bfacet[ent] = facet;
            g->cap[ent] = cap;
            g->lim[2 * ent] = HUGE_VAL;
            g->lim[2 * ent + 1] = (i == k) ? lim_b : HUGE_VAL;
            g->version[ent] = 0;
            g->next[prev_ent] = ent;
            g->next[ent] = NOF_NONE;
            if ((rc = incidence_add(g, prev_pt, ent)))
                return rc;
            if (i == k)
                incidence_replace(g, b, j, ent);
            else if ((rc = incidence_add(g, pt, ent)))
                return rc;
        }
        if (i == 1 && i < k && (rc = incidence_add(g, pt, j)))
            return rc;
        prev_ent = ent;
        prev_pt = pt;
    }
    g->next[prev_ent] = after;
    if (last)
        *last = prev_ent;
    return 0;
}

int boundary_grid_enforce_caps(boundary_grid *g)
{
    const nof_idx nb = g->m->nb; /* pieces appended below already fit */
    for (nof_idx j = 0; j < nb; j++) {
        const double len = boundary_grid_length(g->m, j), cap = g->cap[j];
        if (!(len > cap))
            continue;
        double pieces = ceil(len / cap);
        /* rounding of len / cap must not leave a piece a hair longer than cap */
        while (len / pieces > cap)
            pieces += 1;
        if (pieces > (double)g->max_points)
            return g->h->fail(g->st, NOF_EALGO,
                              "boundary grid: edge %d (length %g um) would need %.0f pieces "
                              "of at most %g um, beyond max_points = %lld",
                              (int)j, len, pieces, cap, (long long)g->max_points);
        int rc = boundary_grid_subdivide(g, j, (int32_t)pieces, NULL);
        if (rc)
            return rc;
    }
    return 0;
}

/* Halves the piece of entity j that touches its end `end` (0: a, 1: b) until it is no
 * longer than `limit`; j may be replaced by pieces, the one at that end is returned. */
static int halve_towards(boundary_grid *g, nof_idx j, int end, double limit, nof_idx *piece)
{
    while (boundary_grid_length(g->m, j) > limit) {
        nof_idx last;
        int rc = boundary_grid_subdivide(g, j, 2, &last);
        if (rc)
            return rc;
        if (end == 1)
            j = last;
    }
    *piece = j;
    return 0;
}

int boundary_grid_enforce_end_limits(boundary_grid *g)
{
    /* The bound is re-read: appended pieces carry the limit of the end they touch, so
     * the walk reaches them too. */
    for (nof_idx j = 0; j < g->m->nb; j++)
        for (int end = 0; end < 2; end++) {
            const double limit = g->lim[2 * j + end];
            if (!(boundary_grid_length(g->m, j) > limit))
                continue;
            nof_idx piece;
            int rc = halve_towards(g, j, end, limit, &piece);
            if (rc)
                return rc;
        }
    return 0;
}

/* ---- balancing: binary min-heap of (length, entity, version) ---- */

typedef struct heap_item {
    double len;
    nof_idx ent;
    uint32_t version;
} heap_item;

typedef struct heap {
    heap_item *a;
    size_t n, cap;
} heap;

static int heap_less(const heap_item *x, const heap_item *y)
{
    if (x->len != y->len)
        return x->len < y->len;
    return x->ent < y->ent; /* deterministic order among equal lengths */
}

static int heap_push(heap *hp, heap_item it)
{
    if (hp->n == hp->cap) {
        size_t c = hp->cap ? 2 * hp->cap : 256;
        heap_item *p = realloc(hp->a, c * sizeof *p);
        if (!p)
            return NOF_ENOMEM;
        hp->a = p;
        hp->cap = c;
    }
    size_t i = hp->n++;
    while (i > 0) {
        size_t parent = (i - 1) / 2;
        if (!heap_less(&it, &hp->a[parent]))
            break;
        hp->a[i] = hp->a[parent];
        i = parent;
    }
    hp->a[i] = it;
    return 0;
}

static heap_item heap_pop(heap *hp)
{
    heap_item top = hp->a[0], last = hp->a[--hp->n];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= hp->n)
            break;
        if (c + 1 < hp->n && heap_less(&hp->a[c + 1], &hp->a[c]))
            c++;
        if (!heap_less(&hp->a[c], &last))
            break;
        hp->a[i] = hp->a[c];
        i = c;
    }
    if (hp->n)
        hp->a[i] = last;
    return top;
}

static int push_entity(boundary_grid *g, heap *hp, nof_idx j)
{
    heap_item it = {boundary_grid_length(g->m, j), j, g->version[j]};
    return heap_push(hp, it) ? grid_nomem(g) : 0;
}

int boundary_grid_balance(boundary_grid *g)
{
    heap hp = {0};
    int rc = 0;
    for (nof_idx j = 0; j < g->m->nb && rc == 0; j++)
        rc = push_entity(g, &hp, j);
    while (rc == 0 && hp.n > 0) {
        const heap_item it = heap_pop(&hp);
        if (it.version != g->version[it.ent])
            continue; /* split since it was pushed: its pieces are in the heap */
        const double bound = 2.0 * (1.0 + g->balance_slack) * it.len;
        for (int end = 0; end < 2 && rc == 0; end++) {
            const nof_idx v = g->m->bverts[2 * it.ent + end];
            /* the incidence list of v changes only by replacement while we split */
            for (int32_t i = 0; i < g->ninc[v] && rc == 0; i++) {
                nof_idx f = g->inc[v][i];
                if (f == it.ent || !(boundary_grid_length(g->m, f) > bound))
                    continue;
                const int f_end = g->m->bverts[2 * f] == v ? 0 : 1;
                const nof_idx first_new = g->m->nb;
                nof_idx piece;
                rc = halve_towards(g, f, f_end, bound, &piece);
                /* the shortened f and every appended piece go back into the heap */
                if (rc == 0)
                    rc = push_entity(g, &hp, f);
                for (nof_idx k = first_new; k < g->m->nb && rc == 0; k++)
                    rc = push_entity(g, &hp, k);
            }
        }
    }
    free(hp.a);
    return rc;
}

int boundary_grid_finish(boundary_grid *g)
{
    nof_mesh *m = g->m;
    const nof_idx nb = m->nb;
    nof_idx *order = malloc((size_t)(nb ? nb : 1) * sizeof *order);
    unsigned char *placed = calloc((size_t)(nb ? nb : 1), 1);
    nof_idx *bv = malloc((size_t)(nb ? nb : 1) * 2 * sizeof *bv);
    int32_t *bm = malloc((size_t)(nb ? nb : 1) * sizeof *bm);
    int32_t *br = malloc((size_t)(nb ? nb : 1) * 2 * sizeof *br);
    uint32_t *bf = malloc((size_t)(nb ? nb : 1) * sizeof *bf);
    int32_t *bfc = malloc((size_t)(nb ? nb : 1) * sizeof *bfc);
    double *cap = malloc((size_t)(nb ? nb : 1) * sizeof *cap);
    double *lim = malloc((size_t)(nb ? nb : 1) * 2 * sizeof *lim);
    int rc = 0;
    if (!order || !placed || !bv || !bm || !br || !bf || !bfc || !cap || !lim) {
        rc = grid_nomem(g);
        goto out;
    }
    nof_idx n = 0;
    for (nof_idx j = 0; j < g->nb_input; j++)
        for (nof_idx e = j; e != NOF_NONE && !placed[e]; e = g->next[e]) {
            placed[e] = 1;
            order[n++] = e;
        }
    for (nof_idx j = 0; j < nb; j++)
        if (!placed[j])
            order[n++] = j;
    for (nof_idx i = 0; i < nb; i++) {
        const nof_idx e = order[i];
        bv[2 * i] = m->bverts[2 * e];
        bv[2 * i + 1] = m->bverts[2 * e + 1];
        bm[i] = m->bmarker[e];
        br[2 * i] = m->bregion[2 * e];
        br[2 * i + 1] = m->bregion[2 * e + 1];
        bf[i] = m->bflags[e];
        bfc[i] = m->bfacet ? m->bfacet[e] : NOF_NONE;
        cap[i] = g->cap[e];
        lim[2 * i] = g->lim[2 * e];
        lim[2 * i + 1] = g->lim[2 * e + 1];
    }
    memcpy(m->bverts, bv, (size_t)nb * 2 * sizeof *bv);
    memcpy(m->bmarker, bm, (size_t)nb * sizeof *bm);
    memcpy(m->bregion, br, (size_t)nb * 2 * sizeof *br);
    memcpy(m->bflags, bf, (size_t)nb * sizeof *bf);
    if (m->bfacet)
        memcpy(m->bfacet, bfc, (size_t)nb * sizeof *bfc);
    memcpy(g->cap, cap, (size_t)nb * sizeof *cap);
    memcpy(g->lim, lim, (size_t)nb * 2 * sizeof *lim);
    /* the new order is the order of the input: rebuild links and incidence to match */
    for (nof_idx i = 0; i < nb; i++) {
        g->next[i] = NOF_NONE;
        g->version[i]++;
    }
    for (nof_idx v = 0; v < m->np; v++)
        g->ninc[v] = 0;
    for (nof_idx i = 0; i < nb && rc == 0; i++)
        if ((rc = incidence_add(g, m->bverts[2 * i], i)) == 0)
            rc = incidence_add(g, m->bverts[2 * i + 1], i);
    g->nb_input = nb;
out:
    free(order);
    free(placed);
    free(bv);
    free(bm);
    free(br);
    free(bf);
    free(bfc);
    free(cap);
    free(lim);
    return rc;
}

void boundary_grid_stats(const boundary_grid *g, double *max_over_allowed, double *max_ratio)
{
    const nof_mesh *m = g->m;
    double over = 0, ratio = 1;
    for (nof_idx j = 0; j < m->nb; j++) {
        const double len = boundary_grid_length(m, j), allowed = boundary_grid_allowed(g, j);
        if (isfinite(allowed) && allowed > 0 && len / allowed > over)
            over = len / allowed;
    }
    for (nof_idx v = 0; v < m->np; v++) {
        double lo = HUGE_VAL, hi = 0;
        for (int32_t i = 0; i < g->ninc[v]; i++) {
            const double len = boundary_grid_length(m, g->inc[v][i]);
            lo = len < lo ? len : lo;
            hi = len > hi ? len : hi;
        }
        if (g->ninc[v] >= 2 && lo > 0 && hi / lo > ratio)
            ratio = hi / lo;
    }
    *max_over_allowed = over;
    *max_ratio = ratio;
}

/* 0 for directions in the upper half plane [0, pi), 1 for [pi, 2 pi): exact. */
static int direction_half(const double *v, const double *w)
{
    if (w[1] > v[1])
        return 0;
    if (w[1] < v[1])
        return 1;
    return w[0] > v[0] ? 0 : 1;
}

/* insertion sort: incidence lists are short, and qsort has no context argument */
void boundary_grid_sorted_incidence(const boundary_grid *g, nof_idx v, nof_idx *out)
{
    const nof_mesh *m = g->m;
    const double *pv = m->xyz + 2 * v;
    const int32_t n = g->ninc[v];
    for (int32_t i = 0; i < n; i++) {
        const nof_idx e = g->inc[v][i];
        const double *pe = m->xyz + 2 * boundary_grid_other(m, e, v);
        const int he = direction_half(pv, pe);
        int32_t k = i;
        while (k > 0) {
            const nof_idx f = out[k - 1];
            const double *pf = m->xyz + 2 * boundary_grid_other(m, f, v);
            const int hf = direction_half(pv, pf);
            /* f comes after e when it is in a later half, or in the same half and e is
             * clockwise of f */
            const int f_after = hf > he || (hf == he && g->h->pred->orient2d(pv, pe, pf) > 0);
            if (!f_after)
                break;
            out[k] = f;
            k--;
        }
        out[k] = e;
    }
}
