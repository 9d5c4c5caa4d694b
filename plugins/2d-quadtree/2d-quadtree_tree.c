/* The balanced dyadic quadtree of 2d-quadtree (quadtree2d.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quadtree2d.h"

#define HASH_MARK (UINT64_C(1) << 63) /* a used slot (key 0 is the root) */

void qt2_init(qt2_tree *t, const double *box, int max_level)
{
    memset(t, 0, sizeof *t);
    double w = fmax(box[2] - box[0], box[3] - box[1]);
    double side = ldexp(1.0, w > 0 ? ilogb(w) : 0);
    /* the corner on a grid of side / 256 (not side: a root straddling 0 must fit), which
     * keeps every leaf corner on the finest grid once max_level >= 8 */
    for (;;) {
        const double q = side / 256;
        double x0 = floor(box[0] / q) * q, y0 = floor(box[1] / q) * q;
        if (x0 + side >= box[2] && y0 + side >= box[3]) {
            t->x0 = x0;
            t->y0 = y0;
            break;
        }
        side *= 2;
    }
    t->side = side;
    t->max_level = max_level < 0 ? 0 : max_level > QT2_MAX_LEVEL ? QT2_MAX_LEVEL : max_level;
}

int qt2_exact_levels(const qt2_tree *t)
{
    /* corners are x0 + i side 2^-l with |x0| + side < 2^(53 - l) side 2^-l */
    double span = fmax(fabs(t->x0), fabs(t->y0)) / t->side + 1;
    int need = ilogb(span) + 2;
    int l = 52 - need;
    return l < 0 ? 0 : l > QT2_MAX_LEVEL ? QT2_MAX_LEVEL : l;
}

void qt2_free(qt2_tree *t)
{
    free(t->leaf);
    free(t->hkey);
    free(t->hstate);
    memset(t, 0, sizeof *t);
}

/* ---- the hash of leaf keys ---- */

static size_t hash_slot(uint64_t key, size_t cap)
{
    uint64_t x = key * UINT64_C(0x9e3779b97f4a7c15);
    x ^= x >> 29;
    return (size_t)(x & (cap - 1));
}

static int hash_grow(qt2_tree *t)
{
    size_t cap = t->hcap ? 2 * t->hcap : 1024;
    uint64_t *k = calloc(cap, sizeof *k);
    uint8_t *s = calloc(cap, 1);
    if (!k || !s) {
        free(k);
        free(s);
        return NOF_ENOMEM;
    }
    for (size_t i = 0; i < t->hcap; i++)
        if (t->hkey[i]) {
            size_t j = hash_slot(t->hkey[i], cap);
            while (k[j])
                j = (j + 1) & (cap - 1);
            k[j] = t->hkey[i];
            s[j] = t->hstate[i];
        }
    free(t->hkey);
    free(t->hstate);
    t->hkey = k;
    t->hstate = s;
    t->hcap = cap;
    return 0;
}

/* Slot of key, or of the empty slot where it would go. */
static size_t hash_find(const qt2_tree *t, uint64_t key)
{
    uint64_t k = key | HASH_MARK;
    size_t j = hash_slot(k, t->hcap);
    while (t->hkey[j] && t->hkey[j] != k)
        j = (j + 1) & (t->hcap - 1);
    return j;
}

static int hash_state(const qt2_tree *t, uint64_t key)
{
    if (!t->hcap)
        return 0;
    size_t j = hash_find(t, key);
    return t->hkey[j] ? t->hstate[j] : 0;
}

static int hash_set(qt2_tree *t, uint64_t key, uint8_t state)
{
    if (2 * (t->hcount + 1) > t->hcap) {
        int rc = hash_grow(t);
        if (rc)
            return rc;
    }
    size_t j = hash_find(t, key);
    if (!t->hkey[j]) {
        t->hkey[j] = key | HASH_MARK;
        t->hcount++;
    }
    t->hstate[j] = state;
    return 0;
}

/* Room for one more key in *k (n used, *cap allocated; size_t counts: a tree may hold
 * more keys than nof_array_reserve's nof_idx). */
static int push_key(uint64_t **k, size_t *n, size_t *cap, uint64_t key)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 256;
        uint64_t *nk = realloc(*k, c * sizeof *nk);
        if (!nk)
            return NOF_ENOMEM;
        *k = nk;
        *cap = c;
    }
    (*k)[(*n)++] = key;
    return 0;
}

int qt2_add_leaf(qt2_tree *t, uint64_t key)
{
    if (push_key(&t->leaf, &t->nleaf, &t->leaf_cap, key))
        return NOF_ENOMEM;
    int rc = hash_set(t, key, 1);
    /* its ancestors as split squares, so that balancing stops at the first square it
     * knows (up to the first ancestor already marked: amortised O(1)) */
    for (int l = QT2_LEVEL(key) - 1; l >= 0 && rc == 0; l--) {
        const int sh = QT2_LEVEL(key) - l;
        const uint64_t anc = QT2_KEY(l, QT2_IX(key) >> sh, QT2_IY(key) >> sh);
        if (hash_state(t, anc) == 2)
            break;
        rc = hash_set(t, anc, 2);
    }
    return rc;
}

void qt2_leaf_box(const qt2_tree *t, uint64_t key, double *box)
{
    const int l = QT2_LEVEL(key);
    const double s = ldexp(t->side, -l);
    box[0] = t->x0 + QT2_IX(key) * s;
    box[1] = t->y0 + QT2_IY(key) * s;
    box[2] = t->x0 + (QT2_IX(key) + 1.0) * s;
    box[3] = t->y0 + (QT2_IY(key) + 1.0) * s;
}

int qt2_leaf_at(const qt2_tree *t, const double *xy, uint64_t *key)
{
    for (int l = t->max_level; l >= 0; l--) {
        const double n = ldexp(1.0, l);
        const double fx = floor((xy[0] - t->x0) / t->side * n), fy = floor((xy[1] - t->y0) / t->side * n);
        if (fx < 0 || fy < 0 || fx >= n || fy >= n)
            return 0;
        const uint64_t k = QT2_KEY(l, (uint32_t)fx, (uint32_t)fy);
        if (hash_state(t, k) == 1) {
            *key = k;
            return 1;
        }
    }
    return 0;
}

/* ---- geometry ---- */

int qt2_box_touches_segment(const nof_predicates *pred, const double *box, const double *a,
                            const double *b)
{
    if (fmax(a[0], b[0]) < box[0] || fmin(a[0], b[0]) > box[2] || fmax(a[1], b[1]) < box[1] ||
        fmin(a[1], b[1]) > box[3])
        return 0;
    /* separated by the segment's line when all four corners lie strictly on one side */
    const double c[4][2] = {{box[0], box[1]}, {box[2], box[1]}, {box[2], box[3]}, {box[0], box[3]}};
    int pos = 0, neg = 0;
    for (int i = 0; i < 4; i++) {
        double o = pred->orient2d(a, b, c[i]);
        pos += o > 0;
        neg += o < 0;
    }
    return !(pos == 4 || neg == 4);
}

static double point_box_dist2(const double *p, const double *box)
{
    double dx = p[0] < box[0] ? box[0] - p[0] : p[0] > box[2] ? p[0] - box[2] : 0;
    double dy = p[1] < box[1] ? box[1] - p[1] : p[1] > box[3] ? p[1] - box[3] : 0;
    return dx * dx + dy * dy;
}

static double point_segment_dist2(const double *p, const double *a, const double *b)
{
    double ux = b[0] - a[0], uy = b[1] - a[1], wx = p[0] - a[0], wy = p[1] - a[1];
    double uu = ux * ux + uy * uy, f = uu > 0 ? (wx * ux + wy * uy) / uu : 0;
    f = f < 0 ? 0 : f > 1 ? 1 : f;
    double dx = wx - f * ux, dy = wy - f * uy;
    return dx * dx + dy * dy;
}

/* Approximate distance between a box and a segment (sizing only, never a decision about
 * the geometry: the clearance of a kept leaf is tested exactly). */
static double box_segment_dist(const double *box, const double *a, const double *b)
{
    double d = fmin(point_box_dist2(a, box), point_box_dist2(b, box));
    if (d == 0)
        return 0;
    const double c[4][2] = {{box[0], box[1]}, {box[2], box[1]}, {box[2], box[3]}, {box[0], box[3]}};
    int pos = 0, neg = 0;
    for (int i = 0; i < 4; i++) {
        double o = (b[0] - a[0]) * (c[i][1] - a[1]) - (b[1] - a[1]) * (c[i][0] - a[0]);
        pos += o > 0;
        neg += o < 0;
        d = fmin(d, point_segment_dist2(c[i], a, b));
    }
    if (pos && neg && !(fmax(a[0], b[0]) < box[0] || fmin(a[0], b[0]) > box[2] ||
                        fmax(a[1], b[1]) < box[1] || fmin(a[1], b[1]) > box[3]))
        return 0;
    return sqrt(d);
}

/* A cheap lower bound of the distance between the box and the segment: from its
 * midpoint, less half its length. */
static double dist_lower_bound(const double *box, const qt2_segment *e)
{
    const double mid[2] = {0.5 * (e->a[0] + e->b[0]), 0.5 * (e->a[1] + e->b[1])};
    return sqrt(point_box_dist2(mid, box)) - 0.5 * e->len * (1 + 1e-12);
}

/* ---- building ---- */

typedef struct build {
    qt2_tree *t;
    const qt2_segment *seg;
    const qt2_params *p;
    qt2_classify_fn classify;
    void *ctx;
    uint32_t *list; /* segment lists of the squares on the current path */
    size_t nlist, list_cap;
} build;

/* Distance within which segment e still matters for a square of size s or smaller:
 * its size demand or the clearance of a leaf. */
static double reach(const build *B, const qt2_segment *e, double s)
{
    double r = B->p->margin * s * M_SQRT2; /* the grown square reaches this far at its corners */
    if (B->p->gradient > 0) {
        double g = (s - B->p->size_factor * e->len) / B->p->gradient;
        r = fmax(r, g);
    }
    if (e->guard)
        r = fmax(r, 0.5 * e->len); /* its diametral circle */
    return r * (1 + 1e-9) + 1e-12 * s;
}

/* 1 when a point of the leaf's 3 x 3 grid (its corners, side midpoints and centre: the
 * corners of its children after balancing) lies in or on the diametral circle of ab,
 * where 2d-bmcdt would split ab: a guarded (front) edge, whose split disturbs its layers. */
static int near_diametral(const nof_predicates *pred, const double *box, const double *a,
                          const double *b)
{
    const double x[3] = {box[0], 0.5 * (box[0] + box[2]), box[2]};
    const double y[3] = {box[1], 0.5 * (box[1] + box[3]), box[3]};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const double p[2] = {x[i], y[j]};
            if (pred->in_diametral(2, a, b, p) >= 0)
                return 1;
        }
    return 0;
}

static int too_big(double s, double cap) { return 2 * s * s > cap * cap; }

static int keep(build *B, uint64_t key)
{
    if (B->t->nleaf >= B->p->max_leaves)
        return NOF_EALGO;
    return qt2_add_leaf(B->t, key);
}

/* Every descendant of (l, ix, iy) at the level where the cap is met: all kept. */
static int keep_uniform(build *B, int l, uint32_t ix, uint32_t iy, double cap)
{
    int lt = l;
    while (lt < B->t->max_level && too_big(ldexp(B->t->side, -lt), cap))
        lt++;
    const uint32_t n = UINT32_C(1) << (lt - l);
    if ((double)n * n + (double)B->t->nleaf > (double)B->p->max_leaves)
        return NOF_EALGO;
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = 0; j < n; j++) {
            int rc = keep(B, QT2_KEY(lt, (ix << (lt - l)) + i, (iy << (lt - l)) + j));
            if (rc)
                return rc;
        }
    return 0;
}

static int descend(build *B, int l, uint32_t ix, uint32_t iy, size_t off, size_t n)
{
    qt2_tree *t = B->t;
    const qt2_params *p = B->p;
    const double s = ldexp(t->side, -l);
    double box[4];
    qt2_leaf_box(t, QT2_KEY(l, ix, iy), box);
    const double centre[2] = {0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])};
    if (n == 0) { /* nothing within reach: one area, one classification */
        double cap = B->classify(B->ctx, centre);
        return cap > 0 ? keep_uniform(B, l, ix, iy, cap) : 0;
    }
    int split = too_big(s, p->cap);
    for (size_t k = 0; k < n && !split; k++) {
        const qt2_segment *e = &B->seg[B->list[off + k]];
        const double fl = p->size_factor * e->len;
        if (fl + p->gradient * dist_lower_bound(box, e) >= s)
            continue;
        split = fl + p->gradient * box_segment_dist(box, e->a, e->b) < s;
    }
    if (!split || l >= t->max_level) {
        if (split)
            return 0; /* finer than the deepest level allows: left to the refinement */
        const double m = p->margin * s;
        const double grown[4] = {box[0] - m, box[1] - m, box[2] + m, box[3] + m};
        for (size_t k = 0; k < n; k++) {
            const qt2_segment *e = &B->seg[B->list[off + k]];
            if (qt2_box_touches_segment(p->pred, grown, e->a, e->b) ||
                (e->guard && near_diametral(p->pred, box, e->a, e->b)))
                return 0;
        }
        double cap = B->classify(B->ctx, centre);
        return cap > 0 && !too_big(s, cap) ? keep(B, QT2_KEY(l, ix, iy))
               : cap > 0 ? keep_uniform(B, l, ix, iy, cap) : 0;
    }
    for (int c = 0; c < 4; c++) {
        const uint32_t cx = 2 * ix + (uint32_t)(c & 1), cy = 2 * iy + (uint32_t)(c >> 1);
        double cbox[4];
        qt2_leaf_box(t, QT2_KEY(l + 1, cx, cy), cbox);
        if (B->nlist + n > B->list_cap) {
            size_t cap = 2 * (B->nlist + n) + 1024;
            uint32_t *nl = realloc(B->list, cap * sizeof *nl);
            if (!nl)
                return NOF_ENOMEM;
            B->list = nl;
            B->list_cap = cap;
        }
        const size_t coff = B->nlist;
        size_t cn = 0;
        for (size_t k = 0; k < n; k++) {
            const uint32_t id = B->list[off + k];
            const qt2_segment *e = &B->seg[id];
            /* a lower bound suffices: an edge handed down needlessly costs time only */
            if (dist_lower_bound(cbox, e) <= reach(B, e, 0.5 * s))
                B->list[coff + cn++] = id;
        }
        B->nlist += cn;
        int rc = descend(B, l + 1, cx, cy, coff, cn);
        B->nlist = coff;
        if (rc)
            return rc;
    }
    return 0;
}

int qt2_build(qt2_tree *t, const qt2_segment *seg, size_t nseg, const qt2_params *p,
              qt2_classify_fn classify, void *ctx)
{
    build B = {t, seg, p, classify, ctx, NULL, 0, 0};
    if (nseg > UINT32_MAX)
        return NOF_ENOMEM;
    B.list = malloc((nseg + 1) * sizeof *B.list);
    if (!B.list)
        return NOF_ENOMEM;
    B.list_cap = nseg + 1;
    for (size_t k = 0; k < nseg; k++)
        B.list[k] = (uint32_t)k;
    B.nlist = nseg;
    int rc = descend(&B, 0, 0, 0, 0, nseg);
    free(B.list);
    return rc;
}

/* ---- balancing ---- */

static int cmp_u64(const void *x, const void *y)
{
    uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
    return (a > b) - (a < b);
}

typedef struct level_list {
    uint64_t *k;
    size_t n, cap;
} level_list;

static int list_push(level_list *L, uint64_t key) { return push_key(&L->k, &L->n, &L->cap, key); }

/* Splits the kept leaf `key` into its four children (kept). */
static int split_leaf(qt2_tree *t, level_list *lists, uint64_t key, size_t *alive, size_t max)
{
    const int l = QT2_LEVEL(key);
    const uint32_t ix = QT2_IX(key), iy = QT2_IY(key);
    int rc = hash_set(t, key, 2);
    for (int c = 0; c < 4 && rc == 0; c++) {
        uint64_t ck = QT2_KEY(l + 1, 2 * ix + (uint32_t)(c & 1), 2 * iy + (uint32_t)(c >> 1));
        rc = hash_set(t, ck, 1);
        if (rc == 0)
            rc = list_push(&lists[l + 1], ck);
    }
    *alive += 3;
    return rc ? rc : *alive > max ? NOF_EALGO : 0;
}

int qt2_balance(qt2_tree *t, size_t max_leaves)
{
    level_list lists[QT2_MAX_LEVEL + 2];
    memset(lists, 0, sizeof lists);
    int rc = 0;
    for (size_t i = 0; i < t->nleaf && rc == 0; i++)
        rc = list_push(&lists[QT2_LEVEL(t->leaf[i])], t->leaf[i]);
    size_t alive = t->nleaf;
    /* finest first: a leaf at level l needs every kept leaf along its sides at level l - 1
     * or finer; the leaves this splits are coarser, so they are handled later */
    for (int l = t->max_level; l >= 2 && rc == 0; l--) {
        for (size_t i = 0; i < lists[l].n && rc == 0; i++) {
            const uint64_t key = lists[l].k[i];
            if (hash_state(t, key) != 1)
                continue;
            const int64_t ix = QT2_IX(key), iy = QT2_IY(key), lim = INT64_C(1) << l;
            static const int dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
            for (int d = 0; d < 4 && rc == 0; d++) {
                const int64_t nx = ix + dir[d][0], ny = iy + dir[d][1];
                if (nx < 0 || ny < 0 || nx >= lim || ny >= lim)
                    continue;
                /* the square of the neighbour's size or the first coarser one known:
                 * a kept leaf or a split square ends the search */
                if (hash_state(t, QT2_KEY(l, (uint64_t)nx, (uint64_t)ny)) ||
                    hash_state(t, QT2_KEY(l - 1, (uint64_t)nx >> 1, (uint64_t)ny >> 1)))
                    continue;
                for (int a = l - 2; a >= 0; a--) {
                    uint64_t anc = QT2_KEY(a, (uint64_t)nx >> (l - a), (uint64_t)ny >> (l - a));
                    const int st = hash_state(t, anc);
                    if (st == 0)
                        continue;
                    if (st == 2)
                        break;
                    /* split down the path to the neighbour until level l - 1 */
                    for (int b = a; b < l - 1 && rc == 0; b++)
                        rc = split_leaf(t, lists,
                                        QT2_KEY(b, (uint64_t)nx >> (l - b), (uint64_t)ny >> (l - b)),
                                        &alive, max_leaves);
                    break;
                }
            }
        }
    }
    /* the kept leaves now alive, ascending */
    size_t n = 0;
    for (int l = 0; l <= QT2_MAX_LEVEL && rc == 0; l++)
        for (size_t i = 0; i < lists[l].n; i++)
            if (hash_state(t, lists[l].k[i]) == 1)
                n++;
    if (rc == 0 && n > t->leaf_cap) {
        uint64_t *nl = realloc(t->leaf, n * sizeof *nl);
        if (!nl)
            rc = NOF_ENOMEM;
        else {
            t->leaf = nl;
            t->leaf_cap = n;
        }
    }
    if (rc == 0) {
        t->nleaf = 0;
        for (int l = 0; l <= QT2_MAX_LEVEL; l++)
            for (size_t i = 0; i < lists[l].n; i++)
                if (hash_state(t, lists[l].k[i]) == 1)
                    t->leaf[t->nleaf++] = lists[l].k[i];
        if (t->nleaf > 1) /* no leaf kept: t->leaf may be NULL, which qsort must not get */
            qsort(t->leaf, t->nleaf, sizeof *t->leaf, cmp_u64);
        size_t u = 0;
        for (size_t i = 0; i < t->nleaf; i++)
            if (u == 0 || t->leaf[i] != t->leaf[u - 1])
                t->leaf[u++] = t->leaf[i];
        t->nleaf = u;
    }
    for (int l = 0; l <= QT2_MAX_LEVEL + 1; l++)
        free(lists[l].k);
    return rc;
}

/* ---- vertices ---- */

int qt2_vertices(const qt2_tree *t, double **xy, size_t *n)
{
    *xy = NULL;
    *n = 0;
    const int D = t->max_level;
    uint64_t *c = malloc((4 * t->nleaf + 1) * sizeof *c);
    if (!c)
        return NOF_ENOMEM;
    size_t nc = 0;
    for (size_t i = 0; i < t->nleaf; i++) {
        const uint64_t key = t->leaf[i];
        const int sh = D - QT2_LEVEL(key);
        const uint64_t X = (uint64_t)QT2_IX(key) << sh, Y = (uint64_t)QT2_IY(key) << sh,
                       w = UINT64_C(1) << sh;
        c[nc++] = (X << 32) | Y;
        c[nc++] = ((X + w) << 32) | Y;
        c[nc++] = (X << 32) | (Y + w);
        c[nc++] = ((X + w) << 32) | (Y + w);
    }
    qsort(c, nc, sizeof *c, cmp_u64);
    size_t u = 0;
    for (size_t i = 0; i < nc; i++)
        if (u == 0 || c[i] != c[u - 1])
            c[u++] = c[i];
    double *out = malloc((2 * u + 1) * sizeof *out);
    if (!out) {
        free(c);
        return NOF_ENOMEM;
    }
    const double step = ldexp(t->side, -D);
    for (size_t i = 0; i < u; i++) {
        out[2 * i] = t->x0 + (double)(c[i] >> 32) * step;
        out[2 * i + 1] = t->y0 + (double)(c[i] & 0xffffffffu) * step;
    }
    free(c);
    *xy = out;
    *n = u;
    return 0;
}
