/* Box index (see noffset2d_boxes.h): a quadtree over the boxes' centres whose every node
 * keeps the union of the boxes below it.
 *
 * A box goes to the leaf whose cell holds its centre; a leaf with more than LEAF boxes
 * is split into its four quadrants.  The cells only place the boxes: a query descends
 * from the root and skips a node when the union of its boxes (min and max of stored
 * coordinates, so exact) misses the query box, and the boxes of a visited leaf are
 * tested as they are.  Long thin boxes (layer elements, boundary segments) keep the
 * unions tight, so a query costs its depth plus the few leaves near it, whatever the
 * sizes and aspect ratios in the mesh (a tree over the 4-D points (xmin, ymin, xmax,
 * ymax), the Alternating Digital Tree of thesis 3.2.2, prunes one side of each
 * coordinate only).  Cells stop at 1e-9 of the coordinates' scale: boxes with one
 * centre stay in one (long) leaf.
 */
#include <math.h>
#include <stdlib.h>

#include <noffset/abi.h>

#include "noffset2d_boxes.h"

#define LEAF 8
#define MAX_DEPTH 40

typedef struct box_node {
    double u[4];      /* union of the boxes below: xmin ymin xmax ymax */
    int32_t child[4]; /* quadrant q: x half q & 1, y half q >> 1; child[0] < 0: leaf */
    int32_t first;    /* leaf: its entries, newest first */
    int32_t count;    /* leaf: number of entries */
} box_node;

typedef struct box_entry {
    double box[4];
    int32_t item;
    int32_t next; /* next entry of the same leaf, -1 none */
} box_entry;

struct noffset2d_boxes {
    double lo[2], side; /* root cell */
    double min_side;
    box_node *node;
    int32_t nnode, capnode;
    box_entry *ent;
    int32_t nent, capent;
};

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

static int32_t new_leaf(noffset2d_boxes *t)
{
    if (t->nnode == t->capnode && grow((void **)&t->node, &t->capnode, sizeof *t->node))
        return -1;
    box_node *n = &t->node[t->nnode];
    n->u[0] = n->u[1] = HUGE_VAL;
    n->u[2] = n->u[3] = -HUGE_VAL;
    n->child[0] = n->child[1] = n->child[2] = n->child[3] = -1;
    n->first = -1;
    n->count = 0;
    return t->nnode++;
}

noffset2d_boxes *noffset2d_boxes_new(const double lo[2], const double hi[2])
{
    noffset2d_boxes *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->lo[0] = isfinite(lo[0]) ? lo[0] : 0.0;
    t->lo[1] = isfinite(lo[1]) ? lo[1] : 0.0;
    t->side = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    if (!(t->side > 0) || !isfinite(t->side))
        t->side = 1.0;
    t->min_side = 1e-9 * (fabs(t->lo[0]) + fabs(t->lo[1]) + t->side);
    if (new_leaf(t) < 0) {
        free(t);
        return NULL;
    }
    return t;
}

void noffset2d_boxes_free(noffset2d_boxes *t)
{
    if (!t)
        return;
    free(t->node);
    free(t->ent);
    free(t);
}

int32_t noffset2d_boxes_size(const noffset2d_boxes *t) { return t->nent; }

static void unite(double *u, const double *b)
{
    u[0] = fmin(u[0], b[0]);
    u[1] = fmin(u[1], b[1]);
    u[2] = fmax(u[2], b[2]);
    u[3] = fmax(u[3], b[3]);
}

/* quadrant of the cell (x0, y0, half side h) that holds the centre of box b (centres
 * outside the root cell, or not finite, go to the nearest quadrant: cells only place) */
static int quadrant(const double *b, double x0, double y0, double h)
{
    return (0.5 * (b[0] + b[2]) >= x0 + h) | (0.5 * (b[1] + b[3]) >= y0 + h) << 1;
}

/* leaf nd (cell x0, y0, side S) has too many entries: hand them to four new leaves */
static int split(noffset2d_boxes *t, int32_t nd, double x0, double y0, double S)
{
    int32_t kids[4];
    for (int q = 0; q < 4; q++)
        if ((kids[q] = new_leaf(t)) < 0)
            return NOF_ENOMEM;
    box_node *n = &t->node[nd];
    int32_t e = n->first;
    n->first = -1;
    n->count = 0;
    /* the list is newest first: rebuilt newest first in each child by appending */
    int32_t last[4] = {-1, -1, -1, -1};
    while (e >= 0) {
        int32_t next = t->ent[e].next;
        int q = quadrant(t->ent[e].box, x0, y0, 0.5 * S);
        box_node *c = &t->node[kids[q]];
        t->ent[e].next = -1;
        if (last[q] < 0)
            c->first = e;
        else
            t->ent[last[q]].next = e;
        last[q] = e;
        c->count++;
        unite(c->u, t->ent[e].box);
        e = next;
    }
    for (int q = 0; q < 4; q++)
        n->child[q] = kids[q];
    return 0;
}

int noffset2d_boxes_insert(noffset2d_boxes *t, const double box[4], int32_t item)
{
    if (t->nent == t->capent && grow((void **)&t->ent, &t->capent, sizeof *t->ent))
        return NOF_ENOMEM;
    int32_t e = t->nent;
    for (int k = 0; k < 4; k++)
        t->ent[e].box[k] = box[k];
    t->ent[e].item = item;
    double x0 = t->lo[0], y0 = t->lo[1], S = t->side;
    int32_t nd = 0;
    int depth = 0;
    for (;;) {
        unite(t->node[nd].u, box);
        if (t->node[nd].child[0] < 0)
            break;
        double h = 0.5 * S;
        int q = quadrant(box, x0, y0, h);
        x0 += (q & 1) ? h : 0.0;
        y0 += (q & 2) ? h : 0.0;
        S = h;
        nd = t->node[nd].child[q];
        depth++;
    }
    box_node *n = &t->node[nd];
    t->ent[e].next = n->first;
    n->first = e;
    n->count++;
    t->nent++;
    if (n->count > LEAF && depth < MAX_DEPTH && 0.5 * S >= t->min_side &&
        split(t, nd, x0, y0, S))
        return NOF_ENOMEM; /* the tree stays whole: the leaf keeps its entries */
    return 0;
}

int noffset2d_boxes_query_boxed(const noffset2d_boxes *t, const double box[4],
                                int (*visit)(void *ctx, int32_t item, const double *box),
                                void *ctx)
{
    int32_t stack[3 * MAX_DEPTH + 8];
    int sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
        const box_node *n = &t->node[stack[--sp]];
        if (!noffset2d_box_meets(n->u, box))
            continue;
        if (n->child[0] >= 0) {
            for (int q = 3; q >= 0; q--) /* pushed in reverse: quadrant 0 first */
                stack[sp++] = n->child[q];
            continue;
        }
        for (int32_t e = n->first; e >= 0; e = t->ent[e].next)
            if (noffset2d_box_meets(t->ent[e].box, box)) {
                int r = visit(ctx, t->ent[e].item, t->ent[e].box);
                if (r)
                    return r;
            }
    }
    return 0;
}

typedef struct plain_visit {
    int (*visit)(void *ctx, int32_t item);
    void *ctx;
} plain_visit;

static int visit_plain(void *vctx, int32_t item, const double *box)
{
    (void)box;
    const plain_visit *p = vctx;
    return p->visit(p->ctx, item);
}

int noffset2d_boxes_query(const noffset2d_boxes *t, const double box[4],
                          int (*visit)(void *ctx, int32_t item), void *ctx)
{
    plain_visit p = {visit, ctx};
    return noffset2d_boxes_query_boxed(t, box, visit_plain, &p);
}
