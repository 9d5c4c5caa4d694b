/* Layer growth of 2D normal offsetting (thesis 3.2), see noffset2d_front.h.
 *
 * Per region, the front is the set of directed boundary edges that grow into it (region
 * on the left), linked into chains along the region's boundary.  One layer at a time:
 *   1. every front node gets its image (noffset2d_node_images: weights, corner rule);
 *   2. local tests (Fig. 3.4): a twisted quadrilateral, or one whose top edge would
 *      invert in the next layer, collapses its two images into one (a triangle);
 *      2D-Terminateline (Fig. 3.5) merges two quadrilaterals into a pentagon; a top edge
 *      longer than maxedgelength gets extra points (a pentagon or more); an isotropic
 *      candidate (thickness >= isotropy * length) is not built;
 *   3. the global test: each candidate's triangles are tested exactly against every stored
 *      element triangle and boundary segment whose bounding box overlaps, found in a
 *      quadtree of boxes; a candidate closer than proximity * thickness to a
 *      facing front or boundary is a near-miss.  A failing candidate stops the front
 *      locally, the others are committed and their top edges form the next front.
 * Image points are provisional (negative ids) until their candidate is accepted, so
 * nothing unused reaches the mesh.  Everything is published at the end, after the
 * anisotropy-enhancing subdivision of the quadrilaterals (Fig. 3.6,
 * 2d-noffset_subdivide.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "noffset2d_boxes.h"
#include "noffset2d_front.h"
#include "noffset2d_state.h"
#include "noffset2d_geom.h"
#include "noffset2d_image.h"

#define TMP(k) (-(nof_idx)(k)-2)
#define IS_TMP(id) ((id) <= -2)
#define TMP_INDEX(id) (-(id)-2)
#define MAXPOLY 24
#define PENT_ABSORBED (-2)
#define PENT_KILLED (-3) /* twisted next to a wall: the front stops there */ /* vertices of a candidate polygon (a long top edge is cut in <= 16) */

int noffset2d_reserve(void **p, int32_t *cap, int64_t need, size_t el)
{
    if (need <= *cap)
        return 0;
    int64_t nc = *cap ? *cap : 16;
    while (nc < need)
        nc *= 2;
    if (nc > INT32_MAX)
        return NOF_ENOMEM;
    void *q = realloc(*p, (size_t)nc * el);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    *cap = (int32_t)nc;
    return 0;
}
static const double *pos(const nf *g, nof_idx id)
{
    return IS_TMP(id) ? g->img[TMP_INDEX(id)].x : &g->xy[2 * id];
}

/* ---------------------------------------------------------------- points, images */

int noffset2d_add_point(nf *g, const double *x, int32_t layer, nof_idx parent, nof_idx *out)
{
    if (g->np == g->npcap) {
        int32_t cap = g->npcap ? 2 * g->npcap : 64;
        double *nx = realloc(g->xy, (size_t)cap * 2 * sizeof *nx);
        if (nx)
            g->xy = nx;
        int32_t *nl = realloc(g->layer, (size_t)cap * sizeof *nl);
        if (nl)
            g->layer = nl;
        nof_idx *npar = realloc(g->parent, (size_t)cap * sizeof *npar);
        if (npar)
            g->parent = npar;
        uint32_t *nfl = realloc(g->pfl, (size_t)cap * sizeof *nfl);
        if (nfl)
            g->pfl = nfl;
        if (!nx || !nl || !npar || !nfl)
            return NOF_ENOMEM;
        g->npcap = cap;
    }
    g->xy[2 * g->np] = x[0];
    g->xy[2 * g->np + 1] = x[1];
    g->layer[g->np] = layer;
    g->parent[g->np] = parent;
    g->pfl[g->np] = NOF_PF_FRONT;
    *out = g->np++;
    return 0;
}

static int new_img(nf *g, const double *x, nof_idx origin, int32_t layer, int32_t *out)
{
    if (RESERVE(g->img, g->nimgcap, g->nimg + 1))
        return NOF_ENOMEM;
    nf_img *im = &g->img[g->nimg];
    im->x[0] = im->sum[0] = x[0];
    im->x[1] = im->sum[1] = x[1];
    im->count = 1;
    im->uf = g->nimg;
    im->origin = origin;
    im->layer = layer;
    im->wall = -1;
    im->exist = NOF_NONE;
    im->nabs = 0;
    *out = g->nimg++;
    return 0;
}

static double dist2(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return dx * dx + dy * dy;
}

static int32_t find(nf *g, int32_t k)
{
    while (g->img[k].uf != k) {
        g->img[k].uf = g->img[g->img[k].uf].uf;
        k = g->img[k].uf;
    }
    return k;
}

/* the id a candidate uses for image k: the wall vertex it landed on, or provisional */
static nof_idx img_id(const nf *g, int32_t k)
{
    return g->img[k].exist != NOF_NONE ? g->img[k].exist : TMP(k);
}

static int img_on_wall(const nf *g, int32_t k)
{
    return g->img[k].wall >= 0 || g->img[k].exist != NOF_NONE;
}

/* merge two image clusters; the lower index is the root, the position the centroid */
static void unite(nf *g, int32_t a, int32_t b)
{
    a = find(g, a);
    b = find(g, b);
    if (a == b)
        return;
    if (b < a) {
        int32_t t = a;
        a = b;
        b = t;
    }
    nf_img *ra = &g->img[a], *rb = &g->img[b];
    rb->uf = a;
    ra->sum[0] += rb->sum[0];
    ra->sum[1] += rb->sum[1];
    ra->count += rb->count;
    ra->x[0] = ra->sum[0] / ra->count;
    ra->x[1] = ra->sum[1] / ra->count;
}

/* ---------------------------------------------------------------- spatial items */

static void item_box(const nf *g, const nf_item *it, double box[4])
{
    int n = it->kind == IT_TRI ? 3 : 2;
    box[0] = box[2] = pos(g, it->v[0])[0];
    box[1] = box[3] = pos(g, it->v[0])[1];
    for (int i = 1; i < n; i++) {
        const double *x = pos(g, it->v[i]);
        if (x[0] < box[0]) box[0] = x[0];
        if (x[1] < box[1]) box[1] = x[1];
        if (x[0] > box[2]) box[2] = x[0];
        if (x[1] > box[3]) box[3] = x[1];
    }
}

static int add_item(nf *g, const nf_item *it)
{
    if (RESERVE(g->it, g->nitcap, g->nit + 1))
        return NOF_ENOMEM;
    g->it[g->nit] = *it;
    double box[4];
    item_box(g, it, box);
    if (noffset2d_boxes_insert(g->boxes, box, g->nit))
        return NOF_ENOMEM;
    g->nit++;
    return 0;
}

/* ---------------------------------------------------------------- candidate polygons */

static int has(const nof_idx *v, int n, nof_idx x)
{
    for (int i = 0; i < n; i++)
        if (v[i] == x)
            return 1;
    return 0;
}

/* Triangulates the small candidate polygon by ear clipping with exact predicates and
 * checks that it is simple; 0 when it is not a valid counter-clockwise polygon. */
static int triangulate_candidate(const nf *g, nf_cand *c)
{
    int n = c->np;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (c->poly[i] == c->poly[j])
                return 0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            nof_idx a = c->poly[i], b = c->poly[(i + 1) % n], u = c->poly[j],
                    v = c->poly[(j + 1) % n];
            if (noffset2d_seg_seg_conflict(g->pr, pos(g, a), a, pos(g, b), b, pos(g, u), u,
                                           pos(g, v), v))
                return 0;
        }
    nof_idx ring[MAXPOLY];
    memcpy(ring, c->poly, (size_t)n * sizeof *ring);
    c->ntri = 0;
    while (n >= 3) {
        int ear = -1;
        for (int i = 0; i < n && ear < 0; i++) {
            nof_idx a = ring[(i + n - 1) % n], b = ring[i], d = ring[(i + 1) % n];
            const double *t[3] = {pos(g, a), pos(g, b), pos(g, d)};
            if (g->pr->orient2d(t[0], t[1], t[2]) <= 0)
                continue;
            int clear = 1;
            for (int k = 0; k < n && clear; k++) {
                nof_idx q = ring[k];
                if (q != a && q != b && q != d &&
                    noffset2d_point_in_closed_triangle(g->pr, t, pos(g, q)))
                    clear = 0;
            }
            if (clear)
                ear = i;
        }
        if (ear < 0)
            return 0;
        c->tri[3 * c->ntri] = ring[(ear + n - 1) % n];
        c->tri[3 * c->ntri + 1] = ring[ear];
        c->tri[3 * c->ntri + 2] = ring[(ear + 1) % n];
        c->ntri++;
        memmove(&ring[ear], &ring[ear + 1], (size_t)(n - ear - 1) * sizeof *ring);
        n--;
        if (n == 2)
            break;
    }
    return 1;
}

/* ---------------------------------------------------------------- the global test */

typedef struct conflict_ctx {
    nf *g;
    const nf_cand *c;
    const nof_idx *tri; /* the candidate triangle under test */
    const double *x;    /* near-miss: a point, or a segment x-y */
    const double *y;
    double delta;
} conflict_ctx;

static int visit_exact(void *vctx, int32_t item)
{
    conflict_ctx *q = vctx;
    const nf *g = q->g;
    const nf_item *it = &g->it[item];
    const double *t[3] = {pos(g, q->tri[0]), pos(g, q->tri[1]), pos(g, q->tri[2])};
    if (it->kind == IT_TRI) {
        const double *u[3] = {pos(g, it->v[0]), pos(g, it->v[1]), pos(g, it->v[2])};
        return noffset2d_tri_tri_conflict(g->pr, t, q->tri, u, it->v);
    }
    if (it->kind == IT_SEG) {
        for (int k = 0; k < q->c->nwall; k++)
            if (q->c->wall_item[k] == item) {
                /* the candidate splits this wall: test against its two pieces */
                nof_idx T = q->c->wall_pt[k];
                for (int piece = 0; piece < 2; piece++) {
                    nof_idx v[2] = {piece ? T : it->v[0], piece ? it->v[1] : T};
                    const double *s[2] = {pos(g, v[0]), pos(g, v[1])};
                    if (noffset2d_tri_seg_conflict(g->pr, t, q->tri, s, v))
                        return 1;
                }
                return 0;
            }
        const double *s[2] = {pos(g, it->v[0]), pos(g, it->v[1])};
        return noffset2d_tri_seg_conflict(g->pr, t, q->tri, s, it->v);
    }
    return 0; /* front edges are edges of stored triangles */
}

static int visit_near(void *vctx, int32_t item)
{
    conflict_ctx *q = vctx;
    const nf *g = q->g;
    const nf_item *it = &g->it[item];
    double n[2];
    if (it->kind == IT_TRI)
        return 0;
    if (has(q->c->poly, q->c->np, it->v[0]) || has(q->c->poly, q->c->np, it->v[1]))
        return 0;
    for (int k = 0; k < q->c->nwall; k++)
        if (q->c->wall_item[k] == item)
            return 0; /* the wall the candidate slides on */
    const double *a = pos(g, it->v[0]), *b = pos(g, it->v[1]);
    if (it->kind == IT_SEG) {
        /* the side of the boundary that faces the region being grown */
        if (it->left == g->region)
            noffset2d_left_normal(a, b, n);
        else if (it->right == g->region)
            noffset2d_left_normal(b, a, n);
        else
            return 0;
    } else {
        n[0] = it->n[0];
        n[1] = it->n[1];
    }
    if (n[0] * q->c->n[0] + n[1] * q->c->n[1] > -g->opt->facing)
        return 0;
    double d = q->y ? noffset2d_seg_seg_dist(q->x, q->y, a, b)
                    : noffset2d_point_seg_dist(q->x, a, b);
    return d < q->delta;
}

static void box_of(const double *const *x, int n, double grow, double box[4])
{
    box[0] = box[2] = x[0][0];
    box[1] = box[3] = x[0][1];
    for (int i = 1; i < n; i++) {
        if (x[i][0] < box[0]) box[0] = x[i][0];
        if (x[i][1] < box[1]) box[1] = x[i][1];
        if (x[i][0] > box[2]) box[2] = x[i][0];
        if (x[i][1] > box[3]) box[3] = x[i][1];
    }
    box[0] -= grow;
    box[1] -= grow;
    box[2] += grow;
    box[3] += grow;
}

static int gather_near(void *vctx, int32_t item, const double *box)
{
    nf *g = vctx;
    if (RESERVE(g->near, g->nearcap, g->nnear + 1))
        return NOF_ENOMEM;
    g->near[g->nnear].item = item;
    memcpy(g->near[g->nnear].box, box, sizeof g->near[g->nnear].box);
    g->nnear++;
    return 0;
}

/* visit(q, item) for the gathered items whose box meets box; the first nonzero result */
static int visit_gathered(const nf *g, const double box[4], int (*visit)(void *, int32_t),
                          conflict_ctx *q)
{
    for (int32_t i = 0; i < g->nnear; i++)
        if (noffset2d_box_meets(g->near[i].box, box)) {
            int r = visit(q, g->near[i].item);
            if (r)
                return r;
        }
    return 0;
}

/* Test k of a candidate: its triangles (k < ntri), then with a proximity its points and
 * its top edges, grown by delta.  1: box (and for the near-miss tests the point x0 or
 * the edge x0-x1) set; 2: no test (a point of the mesh already); 0: past the last. */
static int test_box(const nf *g, const nf_cand *c, int k, double delta, double box[4],
                    const double **x0, const double **x1)
{
    if (k < c->ntri) {
        const nof_idx *t = &c->tri[3 * k];
        const double *x[3] = {pos(g, t[0]), pos(g, t[1]), pos(g, t[2])};
        box_of(x, 3, 0, box);
        return 1;
    }
    if (!(g->opt->proximity > 0))
        return 0;
    k -= c->ntri;
    if (k < c->np) {
        if (!IS_TMP(c->poly[k]))
            return 2; /* a point of the mesh already: not tested */
        const double *x[1] = {pos(g, c->poly[k])};
        box_of(x, 1, delta, box);
        *x0 = x[0];
        *x1 = NULL;
        return 1;
    }
    k -= c->np;
    if (k + 1 >= c->ntop)
        return 0;
    const double *x[2] = {pos(g, c->top[k]), pos(g, c->top[k + 1])};
    box_of(x, 2, delta, box);
    *x0 = x[0];
    *x1 = x[1];
    return 1;
}

/* 1: conflict (exact), 2: near-miss, 0: free, <0: error.  The stored items are gathered
 * by one query over the union of the test boxes, then each test visits those meeting its
 * own box: the same items as a query per test (a box meeting a test box meets the
 * union), and the verdict does not depend on the order of the visits. */
static int candidate_conflicts(nf *g, const nf_cand *c)
{
    conflict_ctx q = {g, c, NULL, NULL, NULL, 0};
    double delta = g->opt->proximity > 0 ? g->opt->proximity * c->h : 0;
    double u[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, box[4];
    const double *x0 = NULL, *x1 = NULL;
    int kind;
    for (int k = 0; (kind = test_box(g, c, k, delta, box, &x0, &x1)) != 0; k++)
        if (kind == 1) {
            u[0] = fmin(u[0], box[0]);
            u[1] = fmin(u[1], box[1]);
            u[2] = fmax(u[2], box[2]);
            u[3] = fmax(u[3], box[3]);
        }
    g->nnear = 0;
    int r = noffset2d_boxes_query_boxed(g->boxes, u, gather_near, g);
    if (r)
        return r;
    for (int k = 0; k < c->ntri; k++) {
        q.tri = &c->tri[3 * k];
        test_box(g, c, k, delta, box, &x0, &x1);
        if (visit_gathered(g, box, visit_exact, &q))
            return 1;
    }
    q.delta = delta;
    for (int k = c->ntri; (kind = test_box(g, c, k, delta, box, &x0, &x1)) != 0; k++) {
        if (kind != 1)
            continue;
        q.x = x0;
        q.y = x1;
        if (visit_gathered(g, box, visit_near, &q))
            return 2;
    }
    return 0;
}

static int accept_candidate(nf *g, const nf_cand *c)
{
    for (int k = 0; k < c->ntri; k++) {
        nf_item it = {IT_TRI, {c->tri[3 * k], c->tri[3 * k + 1], c->tri[3 * k + 2]}, 0, 0, {0, 0}, -1, -1};
        if (add_item(g, &it))
            return NOF_ENOMEM;
    }
    for (int k = 0; k + 1 < c->ntop; k++) {
        nf_item it = {IT_FRONT, {c->top[k], c->top[k + 1], NOF_NONE}, 0, 0, {0, 0}, -1, -1};
        noffset2d_left_normal(pos(g, c->top[k]), pos(g, c->top[k + 1]), it.n);
        if (add_item(g, &it))
            return NOF_ENOMEM;
    }
    return 0;
}

/* ---------------------------------------------------------------- the initial front */

typedef struct half_edge {
    nof_idx a, b;
    int32_t ent;
    int grows;
    nof_boundary_sizing s;
} half_edge;

static int cmp_half_edge(const void *x, const void *y)
{
    const half_edge *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return (p->ent > q->ent) - (p->ent < q->ent);
}

/* Builds the front edges of region r from the boundary entities that grow into it and
 * links them along the region's boundary (face tracing, so that a region touching itself
 * at a vertex is followed correctly). */
static int init_front(nf *g, int32_t r, int32_t *nfront)
{
    const nof_mesh *m = g->m;
    half_edge *he = NULL;
    int32_t nhe = 0, cap = 0;
    int rc = 0;
    for (nof_idx j = 0; j < m->nb && !rc; j++) {
        if (m->bmarker[j] == NOF_NONE && (m->bflags[j] & NOF_BF_FRONT))
            continue; /* a front of an earlier offsetting stage: no geometry */
        int32_t left = m->bregion[2 * j], right = m->bregion[2 * j + 1];
        for (int side = 0; side < 2 && !rc; side++) {
            if ((side == 0 ? left : right) != r)
                continue;
            if (RESERVE(he, cap, nhe + 1)) {
                rc = NOF_ENOMEM;
                break;
            }
            half_edge *x = &he[nhe++];
            x->a = m->bverts[2 * j + side];
            x->b = m->bverts[2 * j + 1 - side];
            x->ent = j;
            rc = g->h->sizing_boundary(g->st, m->bmarker[j], left, right, r, &x->s);
            if (rc)
                rc = g->h->fail(g->st, rc, "2d-noffset: no sizing for boundary entity %d", j);
            x->grows = x->s.grows && x->s.hloc > 0 && x->s.factor > 0 && x->s.maxlevel > 0;
        }
    }
    if (rc) {
        free(he);
        return rc;
    }
    if (nhe > 0)
        qsort(he, (size_t)nhe, sizeof *he, cmp_half_edge);
    int32_t *edge_of = malloc((nhe > 0 ? (size_t)nhe : 1) * sizeof *edge_of);
    if (!edge_of) {
        free(he);
        return NOF_ENOMEM;
    }
    int32_t first = g->ne;
    for (int32_t i = 0; i < nhe; i++) {
        edge_of[i] = NOF_NONE;
        if (!he[i].grows)
            continue;
        if (RESERVE(g->e, g->necap, g->ne + 1)) {
            rc = NOF_ENOMEM;
            break;
        }
        nf_edge *e = &g->e[g->ne];
        e->a = he[i].a;
        e->b = he[i].b;
        e->level = 0;
        e->region = r;
        e->hloc = he[i].s.hloc;
        e->factor = he[i].s.factor;
        e->subdivide = he[i].s.subdivide;
        e->maxlevel = he[i].s.maxlevel;
        e->prev = e->next = NOF_NONE;
        e->active = 1;
        edge_of[i] = g->ne++;
    }
    for (int32_t i = 0; i < nhe && !rc; i++) {
        if (edge_of[i] == NOF_NONE)
            continue;
        /* the half-edges leaving b form a contiguous run of the sorted array */
        nof_idx v = he[i].b;
        int32_t lo = 0, hi = nhe;
        while (lo < hi) {
            int32_t mid = (lo + hi) / 2;
            if (he[mid].a < v)
                lo = mid + 1;
            else
                hi = mid;
        }
        int32_t best = -1;
        for (int32_t j = lo; j < nhe && he[j].a == v; j++)
            if (best < 0 || noffset2d_cw_before(g->pr, pos(g, v), pos(g, he[i].a),
                                                pos(g, he[j].b), pos(g, he[best].b)))
                best = j;
        if (best >= 0 && edge_of[best] != NOF_NONE && best != i) {
            g->e[edge_of[i]].next = edge_of[best];
            g->e[edge_of[best]].prev = edge_of[i];
        }
    }
    *nfront = g->ne - first;
    free(edge_of);
    free(he);
    return rc;
}

/* ---------------------------------------------------------------- sliding along walls
 *
 * A chain of front edges that ends against a boundary that does not grow (a wall) at an
 * angle below pi would, moving along its normal, run into the wall or along it.  Its end
 * node slides along the wall instead, to the point at distance h from the front edge's
 * line (the parallel-lines solution with the wall as the second line and thickness 0),
 * so the layers reach the wall.  The point must lie EXACTLY on the wall sub-segment (it
 * splits it): it is the rounded point, or one of its neighbours by one ulp, that
 * orient2d puts on the segment; when there is none the node moves along its normal.
 * Only walls that grow on neither side are split, so no layer of the other region stands
 * on them. */

static int set_wall(nf *g, int32_t **map, nof_idx pt, int32_t item)
{
    if (pt >= g->wallcap) {
        int32_t cap = g->wallcap ? g->wallcap : 256;
        while (cap <= pt)
            cap *= 2;
        int32_t *a = realloc(g->wall_in, (size_t)cap * sizeof *a);
        if (a)
            g->wall_in = a;
        int32_t *b = realloc(g->wall_out, (size_t)cap * sizeof *b);
        if (b)
            g->wall_out = b;
        if (!a || !b)
            return NOF_ENOMEM;
        for (int32_t i = g->wallcap; i < cap; i++)
            g->wall_in[i] = g->wall_out[i] = -1;
        g->wallcap = cap;
    }
    (*map == g->wall_in ? g->wall_in : g->wall_out)[pt] = item;
    return 0;
}

static int32_t get_wall(const nf *g, const int32_t *map, nof_idx pt)
{
    return pt >= 0 && pt < g->wallcap ? map[pt] : -1;
}

/* the walls of region r: its boundary half-edges (r on the left) growing on neither side */
static int build_walls(nf *g, int32_t r)
{
    for (int32_t i = 0; i < g->wallcap; i++)
        g->wall_in[i] = g->wall_out[i] = -1;
    for (int32_t i = 0; i < g->nit; i++) {
        const nf_item *it = &g->it[i];
        if (it->kind != IT_SEG || (it->left != r && it->right != r) || it->left == it->right)
            continue;
        int32_t side[2] = {it->left, it->right}, grows = 0;
        for (int k = 0; k < 2 && !grows; k++) {
            if (side[k] == NOF_NONE)
                continue;
            nof_boundary_sizing bs;
            int rc = g->h->sizing_boundary(g->st, g->m->bmarker[it->ent], it->left, it->right,
                                           side[k], &bs);
            if (rc)
                return g->h->fail(g->st, rc, "2d-noffset: no sizing for boundary entity %d",
                                  (int)it->ent);
            grows = bs.grows;
        }
        if (grows)
            continue;
        nof_idx a = it->left == r ? it->v[0] : it->v[1], b = it->left == r ? it->v[1] : it->v[0];
        if (get_wall(g, g->wall_out, a) < 0 && set_wall(g, &g->wall_out, a, i))
            return NOF_ENOMEM;
        if (get_wall(g, g->wall_in, b) < 0 && set_wall(g, &g->wall_in, b, i))
            return NOF_ENOMEM;
    }
    return 0;
}

typedef struct wall_slide {
    int result;     /* 1: slid; 0: no wall in the way; -1: blocked, must not move */
    double t[2];
    int32_t item;   /* the wall piece t splits, -1 when t is an existing wall vertex */
    nof_idx exist;
    nof_idx abs[4]; /* wall vertices passed, from the node on */
    int32_t nabs;
} wall_slide;

/* Slides front node p (normal n, thickness h) up the wall that starts with item wi (and
 * continues through map), to where the distance from the front edge's line is h: on a
 * wall piece (exactly, see above), or on a wall vertex when that is within the last
 * tenth of the way.  Wall vertices passed on the way become vertices of the cell. */
static void slide_on_wall(nf *g, nof_idx p, int32_t wi, const int32_t *map, const double *n,
                          double h, wall_slide *ws)
{
    ws->result = 0;
    ws->item = -1;
    ws->exist = NOF_NONE;
    ws->nabs = 0;
    if (wi < 0 || (g->it[wi].v[0] != p && g->it[wi].v[1] != p))
        return;
    const double *P = pos(g, p);
    nof_idx x0 = g->it[wi].v[0] == p ? g->it[wi].v[1] : g->it[wi].v[0];
    const double *X0 = pos(g, x0);
    double len0 = sqrt(dist2(P, X0));
    double dn = ((X0[0] - P[0]) * n[0] + (X0[1] - P[1]) * n[1]) / len0;
    if (!(dn > 0.17364817766693033)) /* sin(10 deg): the wall does not rise from the front */
        return;
    /* a wall within 30 degrees of the normal: moving along the normal would graze it */
    int blocked = dn > 0.8660254037844386;
    nof_idx cur = p;
    int32_t item = wi, passed[5];
    int npassed = 0;
    for (int step = 0; step < 5; step++) {
        if (g->it[item].stamp == g->stamp)
            break;
        passed[npassed++] = item;
        nof_idx x = g->it[item].v[0] == cur ? g->it[item].v[1] : g->it[item].v[0];
        const double *C = pos(g, cur), *X = pos(g, x);
        double dc = (C[0] - P[0]) * n[0] + (C[1] - P[1]) * n[1];
        double dx = (X[0] - P[0]) * n[0] + (X[1] - P[1]) * n[1];
        if (!(dx > dc))
            break; /* the wall turns back */
        if (dx < h) {
            int32_t next = get_wall(g, map, x);
            if (next < 0 || next == item || ws->nabs == 4)
                break;
            ws->abs[ws->nabs++] = x;
            cur = x;
            item = next;
            continue;
        }
        double u = (h - dc) / (dx - dc);
        if (u >= 0.9) {
            ws->exist = x;
            ws->t[0] = X[0];
            ws->t[1] = X[1];
            ws->result = 1;
        } else {
            double c[2] = {C[0] + u * (X[0] - C[0]), C[1] + u * (X[1] - C[1])};
            for (int k = 0; k < 9 && !ws->result; k++) {
                double q[2] = {c[0], c[1]};
                for (int dim = 0; dim < 2; dim++) {
                    int st = (dim == 0 ? k % 3 : k / 3) - 1;
                    if (st)
                        q[dim] = nextafter(q[dim], st > 0 ? HUGE_VAL : -HUGE_VAL);
                }
                if (g->pr->orient2d(C, X, q) == 0 && g->pr->in_diametral(2, C, X, q) > 0) {
                    ws->t[0] = q[0];
                    ws->t[1] = q[1];
                    ws->item = item;
                    ws->result = 1;
                }
            }
        }
        break;
    }
    if (ws->result == 1) {
        for (int k = 0; k < npassed; k++)
            g->it[passed[k]].stamp = g->stamp; /* one chain end per wall piece and layer */
        return;
    }
    ws->nabs = 0;
    ws->result = blocked ? -1 : 0;
}

/* An accepted image t on wall item wi (from front node p): split the wall into (p, t)
 * and (t, x) and hand the rest of it to t. */
static int split_wall(nf *g, int32_t wi, nof_idx p, nof_idx t)
{
    nf_item piece = g->it[wi];
    int pk = g->it[wi].v[0] == p ? 0 : 1;
    nof_idx x = g->it[wi].v[1 - pk];
    g->it[wi].v[1 - pk] = t; /* (p, t), same orientation */
    piece.v[pk] = t;         /* (t, x) */
    piece.stamp = -1;
    int32_t ni = g->nit;
    if (add_item(g, &piece))
        return NOF_ENOMEM;
    g->pfl[t] |= NOF_PF_BOUNDARY;
    if (get_wall(g, g->wall_in, p) == wi && set_wall(g, &g->wall_in, t, ni))
        return NOF_ENOMEM;
    if (get_wall(g, g->wall_out, p) == wi && set_wall(g, &g->wall_out, t, ni))
        return NOF_ENOMEM;
    /* the far end now sees the new piece */
    if (get_wall(g, g->wall_in, x) == wi && set_wall(g, &g->wall_in, x, ni))
        return NOF_ENOMEM;
    if (get_wall(g, g->wall_out, x) == wi && set_wall(g, &g->wall_out, x, ni))
        return NOF_ENOMEM;
    return 0;
}

/* ---------------------------------------------------------------- one layer */

static int push_cand(nf *g, nf_cand **out)
{
    if (RESERVE(g->cand, g->ncandcap, g->ncand + 1))
        return NOF_ENOMEM;
    nf_cand *c = &g->cand[g->ncand++];
    memset(c, 0, sizeof *c);
    c->edge2 = NOF_NONE;
    c->mid = -1;
    *out = c;
    return 0;
}

/* The top chain from image ta to image tb (front direction) with extra points where it is
 * longer than maxedgelength; appends to c->top.  0, or 1 when too many pieces. */
static int top_chain(nf *g, nf_cand *c, int32_t ta, int32_t tb, nof_idx oa, nof_idx ob,
                     int32_t layer)
{
    const double *a = g->img[ta].x, *b = g->img[tb].x;
    double len = sqrt(dist2(a, b));
    int pieces = 1;
    if (len > g->maxedge)
        pieces = (int)ceil(len / g->maxedge);
    if (pieces > 16 || c->ntop + pieces + 1 > MAXPOLY)
        return 1;
    c->top[c->ntop++] = img_id(g, ta);
    for (int i = 1; i < pieces; i++) {
        double t = (double)i / pieces;
        double x[2] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
        int32_t k;
        if (new_img(g, x, t < 0.5 ? oa : ob, layer, &k))
            return NOF_ENOMEM;
        a = g->img[ta].x; /* the image array may have moved */
        b = g->img[tb].x;
        c->top[c->ntop++] = TMP(k);
    }
    if (pieces > 1)
        g->nsplit++;
    c->top[c->ntop++] = img_id(g, tb);
    return 0;
}

/* interior angle of the front o->p->q at p, on the region side, in (0, 2 pi) */
static double interior_angle(const double *o, const double *p, const double *q)
{
    double d1[2] = {p[0] - o[0], p[1] - o[1]}, d2[2] = {q[0] - p[0], q[1] - p[1]};
    double turn = atan2(d1[0] * d2[1] - d1[1] * d2[0], d1[0] * d2[0] + d1[1] * d2[1]);
    return M_PI - turn;
}

static int reserve_scratch(nf *g)
{
    if (g->ne <= g->scap)
        return 0;
    int32_t cap = g->ne * 2;
    int32_t *a = realloc(g->ia, (size_t)cap * sizeof *a);
    if (a) g->ia = a;
    int32_t *b = realloc(g->ib, (size_t)cap * sizeof *b);
    if (b) g->ib = b;
    int32_t *p = realloc(g->pent, (size_t)cap * sizeof *p);
    if (p) g->pent = p;
    int32_t *ac = realloc(g->act, (size_t)cap * sizeof *ac);
    if (ac) g->act = ac;
    double *h = realloc(g->eh, (size_t)cap * sizeof *h);
    if (h) g->eh = h;
    if (!a || !b || !p || !ac || !h)
        return NOF_ENOMEM;
    g->scap = cap;
    return 0;
}

/* The image of a plain node p between o->p and p->q (one image: noffset2d_node_images'
 * last case) with the shift that is sound for nearly parallel normals. */
static void sound_image(const double *o, const double *p, const double *q, double h1,
                        double h2, double img[2])
{
    double n1[2], n2[2], s[2];
    noffset2d_left_normal(o, p, n1);
    noffset2d_left_normal(p, q, n2);
    noffset2d_shift_sound(n1, h1, n2, h2, s);
    img[0] = p[0] + s[0];
    img[1] = p[1] + s[1];
}

/* Leans the image of node p (shift s = *img - p, between the front edges o->p and p->q
 * with thicknesses h1, h2; o or q NULL at a free chain end) forward along the front by
 * the angle tilt * atan(h / w) of the thinner of its quadrilaterals.  With the legs of a
 * chain leaning alike, a layer quadrilateral with bend kappa at its nodes has the angles
 * 90 -+ (tilt - kappa / 2) degrees at one diagonal and 90 +- ... at the other; the
 * Delaunay diagonal splits the two obtuse corners, and its pieces stay below 90 degrees
 * while kappa / 2 < tilt and kappa / 2 + tilt < atan(h / w): a margin far above rounding,
 * where perpendicular legs leave right angles that rounding makes obtuse about every
 * second time. */
static void lean_forward(const double *o, const double *p, const double *q, double h1,
                         double h2, double tilt, double img[2])
{
    const double *a = o ? o : p, *b = q ? q : p;
    double u1[2] = {p[0] - a[0], p[1] - a[1]}, u2[2] = {b[0] - p[0], b[1] - p[1]};
    if (!o) { /* a chain start: its one edge on both sides */
        u1[0] = u2[0];
        u1[1] = u2[1];
        h1 = h2;
    } else if (!q) {
        u2[0] = u1[0];
        u2[1] = u1[1];
        h2 = h1;
    }
    const double l1 = hypot(u1[0], u1[1]), l2 = hypot(u2[0], u2[1]);
    if (!(l1 > 0) || !(l2 > 0))
        return;
    const double t[2] = {u1[0] / l1 + u2[0] / l2, u1[1] / l1 + u2[1] / l2};
    const double lt = hypot(t[0], t[1]);
    if (!(lt > 1e-3)) /* a front folding back: no forward */
        return;
    /* along an axis the normal shift is exact and so are the right angles: no lean */
    if ((u1[0] == 0 && u2[0] == 0) || (u1[1] == 0 && u2[1] == 0))
        return;
    const double aspect = fmin(atan2(h1, l1), atan2(h2, l2));
    /* a bend of the aspect angle or more leaves an obtuse corner whatever the lean (the
     * randomized suite has fewer obtuse triangles when such nodes keep their legs upright
     * than when they lean up to twice the aspect angle) */
    const double bend = fabs(atan2(u1[0] * u2[1] - u1[1] * u2[0], u1[0] * u2[0] + u1[1] * u2[1]));
    if (bend >= aspect)
        return;
    const double s = hypot(img[0] - p[0], img[1] - p[1]) * tan(tilt * aspect) / lt;
    img[0] += s * t[0];
    img[1] += s * t[1];
}

/* The image of the chain end p of edge ei (at its start when at_start): slid along the
 * wall, or along the edge's normal; a blocked chain end stops its edge. */
static int chain_end_image(nf *g, int32_t ei, nof_idx p, const wall_slide *ws, int at_start,
                           int32_t layer, int32_t *out)
{
    const nf_edge *e = &g->e[ei];
    double img[3][2];
    if (ws->result == 1) {
        img[0][0] = ws->t[0];
        img[0][1] = ws->t[1];
    } else if (at_start) {
        noffset2d_node_images(g->pr, NULL, pos(g, e->a), pos(g, e->b), 0, g->eh[ei], 0, img);
        if (g->opt->tilt > 0) /* a free end leans with its chain; one on a wall cannot */
            lean_forward(NULL, pos(g, e->a), pos(g, e->b), 0, g->eh[ei], g->opt->tilt, img[0]);
    } else {
        noffset2d_node_images(g->pr, pos(g, e->a), pos(g, e->b), NULL, g->eh[ei], 0, 0, img);
        if (g->opt->tilt > 0)
            lean_forward(pos(g, e->a), pos(g, e->b), NULL, g->eh[ei], 0, g->opt->tilt, img[0]);
    }
    if (new_img(g, img[0], p, layer, out))
        return NOF_ENOMEM;
    nf_img *im = &g->img[*out];
    if (ws->result == 1) {
        im->wall = ws->item;
        im->exist = ws->exist;
        im->nabs = ws->nabs;
        memcpy(im->abs, ws->abs, sizeof im->abs);
    } else if (ws->result < 0) {
        g->pent[ei] = PENT_KILLED;
    }
    return 0;
}

/* Grows one layer on the active front edges of g->region; *grown = candidates accepted. */
static int grow_layer(nf *g, int32_t *grown)
{
    int rc = reserve_scratch(g);
    if (rc)
        return rc;
    int32_t nact = 0;
    for (int32_t i = 0; i < g->ne; i++) {
        nf_edge *e = &g->e[i];
        if (!e->active || e->region != g->region)
            continue;
        if (e->level >= e->maxlevel) {
            e->active = 0; /* maxlevel reached: a final front edge */
            continue;
        }
        g->act[nact++] = i;
        g->eh[i] = e->hloc * pow(e->factor, e->level);
        g->ia[i] = g->ib[i] = -1;
        g->pent[i] = NOF_NONE;
    }
    *grown = 0;
    if (nact == 0)
        return 0;
    g->stamp++;
    g->nimg = 0;
    g->ncand = 0;

    /* 1. node creation */
    for (int32_t k = 0; k < nact; k++) {
        int32_t ei = g->act[k];
        nf_edge *e = &g->e[ei];
        nof_idx f = e->prev;
        int fact = f != NOF_NONE && g->e[f].active;
        double img[3][2];
        int32_t layer = e->level + 1;
        if (fact) {
            nf_edge *fe = &g->e[f];
            int first = fe->level == 0 && e->level == 0;
            int n = noffset2d_node_images(g->pr, pos(g, fe->a), pos(g, e->a), pos(g, e->b),
                                          g->eh[f], g->eh[ei], first, img);
            if (n == 1) /* a plain node: the shift that stays sound near parallel normals */
                sound_image(pos(g, fe->a), pos(g, e->a), pos(g, e->b), g->eh[f], g->eh[ei],
                            img[0]);
            if (n == 1 && g->opt->tilt > 0)
                lean_forward(pos(g, fe->a), pos(g, e->a), pos(g, e->b), g->eh[f], g->eh[ei],
                             g->opt->tilt, img[0]);
            int32_t k0, k1, km = -1;
            if (new_img(g, img[0], e->a, layer, &k0))
                return NOF_ENOMEM;
            if (n == 1) {
                g->ib[f] = g->ia[ei] = k0;
            } else {
                if (n == 3 && new_img(g, img[1], e->a, layer, &km))
                    return NOF_ENOMEM;
                if (new_img(g, img[n - 1], e->a, layer, &k1))
                    return NOF_ENOMEM;
                g->ib[f] = k0;
                g->ia[ei] = k1;
                nf_cand *c;
                if (push_cand(g, &c))
                    return NOF_ENOMEM;
                c->kind = C_CORNER;
                c->edge = (int32_t)f;
                c->edge2 = ei;
                c->mid = km;
                c->level = e->level;
                c->h = 0.5 * (g->eh[f] + g->eh[ei]);
            }
        } else {
            double n[2];
            noffset2d_left_normal(pos(g, e->a), pos(g, e->b), n);
            int32_t wi = f == NOF_NONE ? get_wall(g, g->wall_in, e->a) : -1;
            wall_slide ws;
            slide_on_wall(g, e->a, wi, g->wall_in, n, g->eh[ei], &ws);
            rc = chain_end_image(g, ei, e->a, &ws, 1, layer, &g->ia[ei]);
            if (rc)
                return rc;
        }
        nof_idx nx = e->next;
        if (nx == NOF_NONE || !g->e[nx].active) {
            double n[2];
            noffset2d_left_normal(pos(g, e->a), pos(g, e->b), n);
            int32_t wi = nx == NOF_NONE ? get_wall(g, g->wall_out, e->b) : -1;
            wall_slide ws;
            slide_on_wall(g, e->b, wi, g->wall_out, n, g->eh[ei], &ws);
            rc = chain_end_image(g, ei, e->b, &ws, 0, layer, &g->ib[ei]);
            if (rc)
                return rc;
        }
    }

    /* 2a. twisted and predicted-twisted quadrilaterals collapse to triangles */
    for (int round = 0; round < nact; round++) {
        int changed = 0;
        for (int32_t k = 0; k < nact; k++) {
            int32_t ei = g->act[k];
            const nf_edge *e = &g->e[ei];
            int32_t A = find(g, g->ia[ei]), B = find(g, g->ib[ei]);
            if (A == B || g->pent[ei] == PENT_KILLED)
                continue;
            const double *p = pos(g, e->a), *q = pos(g, e->b), *a = g->img[A].x,
                         *b = g->img[B].x;
            int twist = noffset2d_quad_twist(g->pr, p, q, a, b, e->factor,
                                             e->level + 2 <= e->maxlevel);
            int convex = twist != NOFFSET2D_TWISTED, predicted = twist == NOFFSET2D_TWIST_NEXT;
            if ((!convex || predicted) && (img_on_wall(g, A) || img_on_wall(g, B))) {
                /* an image on a wall must stay there: no collapse, the twist stops it */
                if (!convex)
                    g->pent[ei] = PENT_KILLED;
                continue;
            }
            if (!convex || predicted) {
                unite(g, A, B);
                g->ncollapse++;
                changed = 1;
            }
        }
        if (!changed)
            break;
    }

    /* 2b. 2D-Terminateline: end the mesh line at P, merging two quadrilaterals */
    for (int32_t k = 0; k < nact; k++) {
        int32_t ei = g->act[k];
        nf_edge *e = &g->e[ei];
        nof_idx f = e->prev;
        if (f == NOF_NONE || !g->e[f].active || g->ia[f] < 0)
            continue;
        nf_edge *fe = &g->e[f];
        if (fe->level < g->terminateline || e->level < g->terminateline)
            continue;
        if (g->pent[f] != NOF_NONE || g->pent[ei] != NOF_NONE)
            continue;
        int32_t Lp = find(g, g->ia[f]), Pp = find(g, g->ib[f]), Pp2 = find(g, g->ia[ei]),
                Rp = find(g, g->ib[ei]);
        if (Pp != Pp2 || Lp == Pp || Rp == Pp || Lp == Rp || g->img[Pp].count != 1)
            continue;
        /* a merged pair must be two plain quadrilaterals: no collapsed neighbours */
        const double *L = pos(g, fe->a), *P = pos(g, e->a), *R = pos(g, e->b);
        const double *lp = g->img[Lp].x, *rp = g->img[Rp].x;
        if (!(g->pr->in_diametral(2, lp, rp, P) < 0)) /* angle L'PR' < pi/2 */
            continue;
        /* with leaning legs the pentagon's corner at L or R would keep the lean as an
         * obtuse angle: merge only where both are at most pi/2 */
        if (g->opt->tilt > 0 &&
            (g->pr->in_diametral(2, P, lp, L) > 0 || g->pr->in_diametral(2, P, rp, R) > 0))
            continue;
        if (!(interior_angle(L, P, R) > 0.75 * M_PI))
            continue;
        if (sqrt(dist2(lp, rp)) > g->maxedge)
            continue;
        g->pent[f] = ei; /* f's candidate becomes the pentagon L P R R' L' */
        g->pent[ei] = PENT_ABSORBED;
        g->nterminate++;
    }

    /* 2c. candidates */
    for (int32_t k = 0; k < nact; k++) {
        int32_t ei = g->act[k];
        const nf_edge *e = &g->e[ei];
        if (g->pent[ei] == PENT_ABSORBED)
            continue; /* part of the previous edge's pentagon */
        nf_cand *c;
        if (push_cand(g, &c))
            return NOF_ENOMEM;
        c->edge = ei;
        c->level = e->level;
        c->h = g->eh[ei];
        noffset2d_left_normal(pos(g, e->a), pos(g, e->b), c->n);
        int32_t A = find(g, g->ia[ei]), B = find(g, g->ib[ei]);
        int bad = 0;
        if (g->pent[ei] >= 0) {
            int32_t e2 = g->pent[ei];
            const nf_edge *x = &g->e[e2];
            c->kind = C_PENT;
            c->edge2 = e2;
            B = find(g, g->ib[e2]);
            double n2[2];
            noffset2d_left_normal(pos(g, x->a), pos(g, x->b), n2);
            c->n[0] = 0.5 * (c->n[0] + n2[0]);
            c->n[1] = 0.5 * (c->n[1] + n2[1]);
            c->poly[c->np++] = e->a;
            c->poly[c->np++] = e->b;
            c->poly[c->np++] = x->b;
            bad = top_chain(g, c, A, B, e->a, x->b, e->level + 1);
        } else if (A == B) {
            c->kind = C_TRI;
            c->poly[c->np++] = e->a;
            c->poly[c->np++] = e->b;
            c->poly[c->np++] = TMP(A);
        } else {
            c->kind = C_QUAD;
            c->poly[c->np++] = e->a;
            c->poly[c->np++] = e->b;
            bad = top_chain(g, c, A, B, e->a, e->b, e->level + 1);
        }
        if (bad < 0)
            return bad;
        if (c->kind != C_TRI && !bad) {
            /* base, then the wall vertices a sliding end at the base's end passed, the top
             * backwards, and those of a sliding end at the base's start */
            const nf_img *ib_ = &g->img[B], *ia_ = &g->img[A];
            if (c->np + ib_->nabs + c->ntop + ia_->nabs > MAXPOLY) {
                bad = 1;
            } else {
                for (int i = 0; i < ib_->nabs; i++)
                    c->poly[c->np++] = ib_->abs[i];
                for (int i = c->ntop - 1; i >= 0; i--)
                    c->poly[c->np++] = c->top[i];
                for (int i = ia_->nabs - 1; i >= 0; i--)
                    c->poly[c->np++] = ia_->abs[i];
            }
            /* isotropic: the layer is as thick as its edges are long */
            double len = sqrt(dist2(pos(g, c->top[0]), pos(g, c->top[c->ntop - 1])));
            if (c->h >= g->opt->isotropy * len)
                bad = 1;
        }
        if (g->pent[ei] == PENT_KILLED)
            bad = 1;
        for (int i = 0; i < c->np && c->nwall < 2; i++)
            if (IS_TMP(c->poly[i]) && g->img[TMP_INDEX(c->poly[i])].wall >= 0) {
                c->wall_item[c->nwall] = g->img[TMP_INDEX(c->poly[i])].wall;
                const nf_img *wim = &g->img[TMP_INDEX(c->poly[i])];
                /* the wall piece starts at the last wall vertex passed, or at the node */
                c->wall_from[c->nwall] = wim->nabs ? wim->abs[wim->nabs - 1] : wim->origin;
                c->wall_pt[c->nwall++] = c->poly[i];
            }
        c->accepted = !bad; /* provisional: the tests below decide */
    }
    /* the corner elements of the first layer (and of slit tips) */
    for (int32_t k = 0; k < g->ncand; k++) {
        nf_cand *c = &g->cand[k];
        if (c->kind != C_CORNER)
            continue;
        int32_t A = find(g, g->ib[c->edge]), B = find(g, g->ia[c->edge2]);
        const nf_edge *e = &g->e[c->edge2];
        double n1[2], n2[2];
        noffset2d_left_normal(pos(g, g->e[c->edge].a), pos(g, e->a), n1);
        noffset2d_left_normal(pos(g, e->a), pos(g, e->b), n2);
        c->n[0] = 0.5 * (n1[0] + n2[0]);
        c->n[1] = 0.5 * (n1[1] + n2[1]);
        c->accepted = A != B;
        if (!c->accepted)
            continue;
        /* (P, image for e, [middle], image for f); the new front runs A -> [M] -> B */
        c->np = c->ntop = 0;
        c->poly[c->np++] = e->a;
        c->poly[c->np++] = TMP(B);
        if (c->mid >= 0) {
            int32_t M = find(g, c->mid);
            c->poly[c->np++] = TMP(M);
            const double *pm = g->img[M].x, *pp = pos(g, e->a);
            double l = hypot(pm[0] - pp[0], pm[1] - pp[1]);
            c->n[0] = (pm[0] - pp[0]) / l; /* the corner grows along its bisector */
            c->n[1] = (pm[1] - pp[1]) / l;
        }
        c->poly[c->np++] = TMP(A);
        c->top[c->ntop++] = TMP(A);
        if (c->mid >= 0)
            c->top[c->ntop++] = TMP(find(g, c->mid));
        c->top[c->ntop++] = TMP(B);
    }

    /* 3. the local validity of each polygon, then the global test, in order */
    int32_t item0 = g->nit;
    for (int32_t k = 0; k < g->ncand; k++) {
        nf_cand *c = &g->cand[k];
        if (!c->accepted)
            continue;
        if (!triangulate_candidate(g, c)) {
            c->accepted = 0;
            continue;
        }
        int r = candidate_conflicts(g, c);
        if (r < 0)
            return r;
        if (r) {
            c->accepted = 0;
            if (r == 2)
                g->nnearmiss++;
            continue;
        }
        if (accept_candidate(g, c))
            return NOF_ENOMEM;
    }

    /* 4. commit: images of accepted candidates become points */
    int32_t *map = malloc((size_t)(g->nimg ? g->nimg : 1) * sizeof *map);
    if (!map)
        return NOF_ENOMEM;
    for (int32_t i = 0; i < g->nimg; i++)
        map[i] = NOF_NONE;
    nof_idx np_before = g->np;
    rc = 0;
    for (int32_t k = 0; k < g->ncand && !rc; k++) {
        nf_cand *c = &g->cand[k];
        if (!c->accepted) {
            if (c->kind != C_CORNER)
                g->nrejected++;
            continue;
        }
        if (c->kind == C_CORNER)
            g->ncorner++;
        nof_idx *lists[4] = {c->poly, c->top, c->tri, c->wall_pt};
        int counts[4] = {c->np, c->ntop, 3 * c->ntri, c->nwall};
        for (int l = 0; l < 4 && !rc; l++)
            for (int i = 0; i < counts[l] && !rc; i++) {
                nof_idx v = lists[l][i];
                if (!IS_TMP(v))
                    continue;
                int32_t t = TMP_INDEX(v);
                if (map[t] == NOF_NONE) {
                    const nf_img *im = &g->img[t];
                    rc = noffset2d_add_point(g, im->x, im->layer, im->origin, &map[t]);
                    if (im->layer > g->maxlayer)
                        g->maxlayer = im->layer;
                }
                lists[l][i] = map[t];
            }
    }
    for (int32_t i = item0; i < g->nit && !rc; i++)
        for (int k = 0; k < 3; k++)
            if (IS_TMP(g->it[i].v[k]))
                g->it[i].v[k] = map[TMP_INDEX(g->it[i].v[k])];
    free(map);
    for (int32_t k = 0; k < g->ncand && !rc; k++) {
        const nf_cand *c = &g->cand[k];
        for (int w = 0; w < c->nwall && c->accepted && !rc; w++)
            rc = split_wall(g, c->wall_item[w], c->wall_from[w], c->wall_pt[w]);
    }
    if (rc)
        return rc;

    /* cells, and the new front from the top chains */
    for (int32_t k = 0; k < nact; k++)
        g->e[g->act[k]].active = 0;
    int32_t ne_before = g->ne;
    for (int32_t k = 0; k < g->ncand; k++) {
        nf_cand *c = &g->cand[k];
        if (!c->accepted)
            continue;
        (*grown)++;
        if (RESERVE(g->c, g->nccap, g->nc + 1) || RESERVE(g->cv, g->ncvcap, g->ncv + c->np))
            return NOF_ENOMEM;
        nf_cell *cell = &g->c[g->nc++];
        cell->off = g->ncv;
        cell->nv = c->np;
        cell->region = g->region;
        cell->layer = c->level + 1;
        cell->quad = c->kind == C_QUAD && c->np == 4;
        cell->subdiv = cell->quad ? g->e[c->edge].subdivide : 0;
        memcpy(&g->cv[g->ncv], c->poly, (size_t)c->np * sizeof *g->cv);
        g->ncv += c->np;
        for (int i = 0; i + 1 < c->ntop; i++) {
            if (RESERVE(g->e, g->necap, g->ne + 1))
                return NOF_ENOMEM;
            const nf_edge *b1 = &g->e[c->edge];
            const nf_edge *b2 = c->edge2 != NOF_NONE ? &g->e[c->edge2] : b1;
            nf_edge *x = &g->e[g->ne++];
            x->a = c->top[i];
            x->b = c->top[i + 1];
            x->level = c->level + 1;
            x->region = g->region;
            x->hloc = c->kind == C_CORNER ? 0.5 * (b1->hloc + b2->hloc) : b1->hloc;
            x->factor = c->kind == C_CORNER ? 0.5 * (b1->factor + b2->factor) : b1->factor;
            x->subdivide = b1->subdivide < b2->subdivide ? b1->subdivide : b2->subdivide;
            x->maxlevel = b1->maxlevel < b2->maxlevel ? b1->maxlevel : b2->maxlevel;
            x->prev = x->next = NOF_NONE;
            x->active = 1;
        }
    }
    /* link the new edges through their shared new points */
    int32_t nnew = g->np - np_before;
    if (nnew > 0 && g->ne > ne_before) {
        int32_t *start = malloc((size_t)nnew * sizeof *start), *end = malloc((size_t)nnew * sizeof *end);
        if (!start || !end) {
            free(start);
            free(end);
            return NOF_ENOMEM;
        }
        for (int32_t i = 0; i < nnew; i++)
            start[i] = end[i] = NOF_NONE;
        /* (a chain end that landed on an existing wall vertex is no new point: no link) */
        for (int32_t i = ne_before; i < g->ne; i++) {
            if (g->e[i].a >= np_before && start[g->e[i].a - np_before] == NOF_NONE)
                start[g->e[i].a - np_before] = i;
            if (g->e[i].b >= np_before && end[g->e[i].b - np_before] == NOF_NONE)
                end[g->e[i].b - np_before] = i;
        }
        for (int32_t i = ne_before; i < g->ne; i++) {
            if (g->e[i].b < np_before)
                continue;
            nof_idx nx = start[g->e[i].b - np_before];
            if (nx != NOF_NONE && g->e[nx].prev == NOF_NONE && nx != i) {
                g->e[i].next = nx;
                g->e[nx].prev = i;
            }
        }
        free(start);
        free(end);
    }
    return 0;
}

/* ---------------------------------------------------------------- driver */

static int publish(nf *g)
{
    const nof_host *h = g->h;
    nof_mesh *m = g->m;
    slice_edge *se = NULL;
    int32_t nse = 0;
    int rc = noffset2d_subdivide_cells(g, &se, &nse);
    if (rc)
        return rc;
    int32_t nfront = 0, ntri = 0;
    for (int32_t i = 0; i < g->ne; i++)
        if (g->e[i].level > 0)
            nfront++;
    for (int32_t c = 0; c < g->nc; c++)
        if (g->c[c].nv == 3)
            ntri++;
    rc = h->mesh_reserve(m, g->np, m->nb + (g->nit) + nfront + nse, m->ne + ntri, m->ncell + g->nc - ntri,
                         m->ncellv + g->ncv);
    for (nof_idx i = g->np0; i < g->np && !rc; i++) {
        nof_idx id;
        rc = h->mesh_add_point(m, &g->xy[2 * i], g->layer[i], g->parent[i], g->pfl[i], &id);
        if (!rc && id != i)
            rc = NOF_EALGO;
    }
    for (int32_t c = 0; c < g->nc && !rc; c++) {
        const nf_cell *cl = &g->c[c];
        nof_idx id;
        if (cl->nv == 3)
            rc = h->mesh_add_element(m, &g->cv[cl->off], cl->region, &id);
        else
            rc = h->mesh_add_cell(m, &g->cv[cl->off], cl->nv, cl->region, NOF_CELL_POLYGON, &id);
    }
    /* walls split by sliding chain ends: the first piece keeps the entity */
    for (int32_t i = 0; i < g->nit && !rc; i++) {
        const nf_item *it = &g->it[i];
        if (it->kind != IT_SEG)
            continue;
        if (i < g->nb0) {
            m->bverts[2 * i] = it->v[0];
            m->bverts[2 * i + 1] = it->v[1];
            continue;
        }
        nof_idx id;
        rc = h->mesh_add_boundary(m, it->v, m->bmarker[it->ent], it->left, it->right,
                                  m->bflags[it->ent], &id);
    }
    const uint32_t locked = NOF_BF_FRONT | NOF_BF_LOCKED;
    for (int32_t i = 0; i < g->ne && !rc; i++) {
        const nf_edge *e = &g->e[i];
        if (e->level == 0)
            continue;
        nof_idx v[2] = {e->a, e->b}, id;
        rc = h->mesh_add_boundary(m, v, NOF_NONE, e->region, e->region, locked, &id);
    }
    for (int32_t i = 0; i < nse && !rc; i++) {
        nof_idx v[2] = {se[i].a, se[i].b}, id;
        rc = h->mesh_add_boundary(m, v, NOF_NONE, se[i].region, se[i].region, locked, &id);
    }
    free(se);
    return rc;
}

static void nf_free(nf *g)
{
    free(g->xy);
    free(g->layer);
    free(g->parent);
    free(g->pfl);
    free(g->wall_in);
    free(g->wall_out);
    free(g->e);
    free(g->it);
    noffset2d_boxes_free(g->boxes);
    free(g->c);
    free(g->cv);
    free(g->img);
    free(g->cand);
    free(g->ia);
    free(g->ib);
    free(g->pent);
    free(g->act);
    free(g->eh);
    free(g->near);
}

static int grow_all(nf *g)
{
    const nof_mesh *m = g->m;
    const nof_host *h = g->h;
    int rc = 0;
    /* a private copy of the points: the mesh is only grown at the end */
    for (nof_idx i = 0; i < m->np && !rc; i++) {
        nof_idx id;
        rc = noffset2d_add_point(g, &m->xyz[2 * i], m->layer ? m->layer[i] : NOF_LAYER_NONE,
                       m->parent ? m->parent[i] : NOF_NONE, &id);
    }
    if (rc)
        return rc;
    g->np0 = g->np;
    g->nb0 = m->nb;
    g->stamp = 0;
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (nof_idx i = 0; i < m->np; i++)
        for (int k = 0; k < 2; k++) {
            if (m->xyz[2 * i + k] < lo[k]) lo[k] = m->xyz[2 * i + k];
            if (m->xyz[2 * i + k] > hi[k]) hi[k] = m->xyz[2 * i + k];
        }
    if (m->np == 0)
        lo[0] = lo[1] = hi[0] = hi[1] = 0;
    g->boxes = noffset2d_boxes_new(lo, hi);
    if (!g->boxes)
        return NOF_ENOMEM;
    for (nof_idx j = 0; j < m->nb; j++) {
        nf_item it = {IT_SEG, {m->bverts[2 * j], m->bverts[2 * j + 1], NOF_NONE},
                      m->bregion[2 * j], m->bregion[2 * j + 1], {0, 0}, j, -1};
        if (add_item(g, &it))
            return NOF_ENOMEM;
    }
    for (int32_t r = 0; r < m->nregions; r++) {
        g->region = m->regions[r].id;
        nof_region_sizing rs;
        rc = h->sizing_region(g->st, g->region, &rs);
        if (rc)
            return h->fail(g->st, rc, "2d-noffset: no sizing for region %s", m->regions[r].name);
        g->maxedge = rs.maxedgelength > 0 ? rs.maxedgelength : HUGE_VAL;
        g->terminateline = rs.terminateline;
        int32_t nfront = 0;
        rc = init_front(g, g->region, &nfront);
        if (!rc)
            rc = build_walls(g, g->region);
        if (rc)
            return rc;
        int32_t layers = 0, cells = g->nc;
        for (;;) {
            int32_t grown = 0;
            rc = grow_layer(g, &grown);
            if (rc)
                return rc;
            if (grown == 0)
                break;
            layers++;
            /* progress: regions done plus this region's share of its layer budget */
            h->progress(g->st, (r + (double)layers / (rs.maxlevel > layers ? rs.maxlevel : layers + 1)) /
                                   m->nregions);
        }
        h->log(g->st, NOF_LOG_INFO, "2d-noffset: region %s: %d front edges, %d layers, %d cells",
               m->regions[r].name, (int)nfront, (int)layers, (int)(g->nc - cells));
    }
    return 0;
}

int noffset2d_grow(const nof_host *h, nof_stage *st, nof_mesh *m, const noffset2d_options *opt)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-noffset: needs a 2D mesh, got dimension %d", m->dim);
    if (m->ne > 0 || m->ncell > 0)
        return h->fail(st, NOF_EINVAL,
                       "2d-noffset: the mesh already has elements; run it on the boundary grid");
    nf g;
    memset(&g, 0, sizeof g);
    g.h = h;
    g.st = st;
    g.m = m;
    g.pr = h->pred;
    g.opt = opt;
    int rc = grow_all(&g);
    if (!rc)
        rc = publish(&g);
    if (!rc) {
        h->report(st, "points_added", (double)(m->np - g.np0));
        h->report(st, "cells", (double)g.nc);
        h->report(st, "max_layer", (double)g.maxlayer);
        h->report(st, "stopped_edges", (double)g.nrejected);
        h->report(st, "near_misses", (double)g.nnearmiss);
        h->report(st, "collapses", (double)g.ncollapse);
        h->report(st, "terminated_lines", (double)g.nterminate);
        h->report(st, "split_edges", (double)g.nsplit);
        h->report(st, "corner_triangles", (double)g.ncorner);
    }
    nf_free(&g);
    if (rc == NOF_ENOMEM)
        return h->fail(st, rc, "2d-noffset: out of memory");
    if (rc == NOF_EALGO)
        return h->fail(st, rc, "2d-noffset: the mesh did not take the points in order");
    return rc;
}
