/* Alternating Digital Tree over 4-D box points (see noffset2d_adt.h).
 *
 * Each node holds one item; a node at depth d splits its cell at the midpoint of
 * coordinate d % 4.  Keys below the midpoint go left, the others right, so the left
 * cell is [lo, mid] and the right one [mid, hi] (closed: pruning stays conservative).
 * A box meets the query q when xmin <= q.xmax, ymin <= q.ymax, xmax >= q.xmin and
 * ymax >= q.ymin: a subtree is skipped when its cell rules that out.
 */
#include <stdlib.h>

#include <noffset/abi.h>

#include "noffset2d_adt.h"

typedef struct adt_node {
    double key[4];
    int32_t item;
    int32_t child[2];
} adt_node;

struct noffset2d_adt {
    double lo[4], hi[4];
    adt_node *node;
    int32_t n, cap;
    int32_t *outside; /* items whose box is not inside the root cell */
    int32_t nout, capout;
    double *outbox;
};

noffset2d_adt *noffset2d_adt_new(const double lo[2], const double hi[2])
{
    noffset2d_adt *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    for (int k = 0; k < 4; k++) {
        t->lo[k] = lo[k % 2];
        t->hi[k] = hi[k % 2];
    }
    return t;
}

void noffset2d_adt_free(noffset2d_adt *t)
{
    if (!t)
        return;
    free(t->node);
    free(t->outside);
    free(t->outbox);
    free(t);
}

int32_t noffset2d_adt_size(const noffset2d_adt *t) { return t->n + t->nout; }

static int grow(void **p, int32_t *cap, size_t elsize)
{
    int32_t nc = *cap ? 2 * *cap : 64;
    void *q = realloc(*p, (size_t)nc * elsize);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    *cap = nc;
    return 0;
}

int noffset2d_adt_insert(noffset2d_adt *t, const double box[4], int32_t item)
{
    int inside = 1;
    for (int k = 0; k < 4; k++)
        if (!(box[k] >= t->lo[k] && box[k] <= t->hi[k]))
            inside = 0;
    if (!inside) {
        if (t->nout == t->capout) {
            int32_t c = t->capout;
            if (grow((void **)&t->outside, &c, sizeof *t->outside))
                return NOF_ENOMEM;
            c = t->capout;
            if (grow((void **)&t->outbox, &c, 4 * sizeof *t->outbox))
                return NOF_ENOMEM;
            t->capout = c;
        }
        for (int k = 0; k < 4; k++)
            t->outbox[4 * t->nout + k] = box[k];
        t->outside[t->nout++] = item;
        return 0;
    }
    if (t->n == t->cap && grow((void **)&t->node, &t->cap, sizeof *t->node))
        return NOF_ENOMEM;
    adt_node *nd = &t->node[t->n];
    for (int k = 0; k < 4; k++)
        nd->key[k] = box[k];
    nd->item = item;
    nd->child[0] = nd->child[1] = -1;
    int32_t self = t->n++;
    if (self == 0)
        return 0;
    double lo[4], hi[4];
    for (int k = 0; k < 4; k++) {
        lo[k] = t->lo[k];
        hi[k] = t->hi[k];
    }
    int32_t cur = 0;
    for (int depth = 0;; depth++) {
        int k = depth % 4;
        double mid = 0.5 * (lo[k] + hi[k]);
        int side = box[k] < mid ? 0 : 1;
        if (side)
            lo[k] = mid;
        else
            hi[k] = mid;
        if (t->node[cur].child[side] < 0) {
            t->node[cur].child[side] = self;
            return 0;
        }
        cur = t->node[cur].child[side];
    }
}

static int overlaps(const double *b, const double *q)
{
    return b[0] <= q[2] && b[1] <= q[3] && b[2] >= q[0] && b[3] >= q[1];
}

/* visits the subtree of node nd at depth `depth` with cell [clo, chi] */
static int query_node(const noffset2d_adt *t, int32_t nd, int depth, const double *clo,
                      const double *chi, const double *box,
                      int (*visit)(void *ctx, int32_t item), void *ctx)
{
    double lo[4], hi[4];
    for (int k = 0; k < 4; k++) {
        lo[k] = clo[k];
        hi[k] = chi[k];
    }
    for (;;) {
        const adt_node *n = &t->node[nd];
        if (overlaps(n->key, box)) {
            int r = visit(ctx, n->item);
            if (r)
                return r;
        }
        int k = depth % 4;
        double mid = 0.5 * (lo[k] + hi[k]);
        /* the cell holds keys in [lo, hi]: a child is skipped when no key there can meet
         * the box (only the upper half can fail on a minimum, the lower on a maximum) */
        int32_t c0 = n->child[0], c1 = n->child[1];
        if (k >= 2 && mid < box[k - 2])
            c0 = -1;
        if (k < 2 && mid > box[k + 2])
            c1 = -1;
        if (c0 >= 0 && c1 >= 0) {
            double save = hi[k];
            hi[k] = mid;
            int r = query_node(t, c0, depth + 1, lo, hi, box, visit, ctx);
            hi[k] = save;
            if (r)
                return r;
        } else if (c0 >= 0) {
            hi[k] = mid; /* the only child: descend in place */
            nd = c0;
            depth++;
            continue;
        }
        if (c1 < 0)
            return 0;
        lo[k] = mid;
        nd = c1;
        depth++;
    }
}

int noffset2d_adt_query(const noffset2d_adt *t, const double box[4],
                        int (*visit)(void *ctx, int32_t item), void *ctx)
{
    for (int32_t i = 0; i < t->nout; i++)
        if (overlaps(&t->outbox[4 * i], box)) {
            int r = visit(ctx, t->outside[i]);
            if (r)
                return r;
        }
    if (t->n == 0)
        return 0;
    double lo[4], hi[4];
    for (int k = 0; k < 4; k++) {
        lo[k] = t->lo[k];
        hi[k] = t->hi[k];
    }
    return query_node(t, 0, 0, lo, hi, box, visit, ctx);
}
