/* Triangulation of a polygonal domain by cutting at reflex vertices (thesis 3.3, after
 * Preparata & Shamos), see triangulation2d_polygon.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../2d-noffset/noffset2d_boxes.h"
#include "../2d-noffset/noffset2d_geom.h"
#include "triangulation2d_polygon.h"

typedef struct poly {
    nof_idx *v;
    int32_t n;
} poly;

typedef struct ctx {
    const nof_predicates *p;
    const double *xy;
    noffset2d_boxes *boxes;
    nof_idx *edge; /* 2 ids per blocking edge (domain edges, bridges, diagonals) */
    int32_t nedge, edgecap;
    poly *stack;
    int32_t nstack, stackcap;
    struct partner *cand; /* scratch: candidate partners by distance */
    int32_t scratchcap;
} ctx;

static const double *X(const ctx *c, nof_idx id) { return &c->xy[2 * id]; }

static int add_edge(ctx *c, nof_idx a, nof_idx b)
{
    if (c->nedge == c->edgecap) {
        int32_t cap = c->edgecap ? 2 * c->edgecap : 256;
        nof_idx *e = realloc(c->edge, (size_t)cap * 2 * sizeof *e);
        if (!e)
            return NOF_ENOMEM;
        c->edge = e;
        c->edgecap = cap;
    }
    c->edge[2 * c->nedge] = a;
    c->edge[2 * c->nedge + 1] = b;
    const double *x = X(c, a), *y = X(c, b);
    double box[4] = {fmin(x[0], y[0]), fmin(x[1], y[1]), fmax(x[0], y[0]), fmax(x[1], y[1])};
    if (noffset2d_boxes_insert(c->boxes, box, c->nedge))
        return NOF_ENOMEM;
    c->nedge++;
    return 0;
}

typedef struct diag_query {
    const ctx *c;
    nof_idx a, b;
} diag_query;

static int visit_diag(void *vq, int32_t item)
{
    const diag_query *q = vq;
    const ctx *c = q->c;
    nof_idx u = c->edge[2 * item], v = c->edge[2 * item + 1];
    if ((u == q->a && v == q->b) || (u == q->b && v == q->a))
        return 1; /* the segment already is an edge: it cannot cut the polygon */
    return noffset2d_seg_seg_conflict(c->p, X(c, q->a), q->a, X(c, q->b), q->b, X(c, u), u,
                                      X(c, v), v);
}

/* the segment a-b meets no blocking edge except at shared endpoints */
static int diagonal_free(const ctx *c, nof_idx a, nof_idx b)
{
    const double *x = X(c, a), *y = X(c, b);
    double box[4] = {fmin(x[0], y[0]), fmin(x[1], y[1]), fmax(x[0], y[0]), fmax(x[1], y[1])};
    diag_query q = {c, a, b};
    return noffset2d_boxes_query(c->boxes, box, visit_diag, &q) == 0;
}

/* target lies strictly inside the domain's angle at cur (domain on the left of
 * prev->cur->next) */
static int in_cone(const ctx *c, nof_idx prev, nof_idx cur, nof_idx next, nof_idx target)
{
    const double *a = X(c, prev), *b = X(c, cur), *d = X(c, next), *v = X(c, target);
    if (c->p->orient2d(a, b, d) > 0)
        return c->p->orient2d(a, b, v) > 0 && c->p->orient2d(b, d, v) > 0;
    return c->p->orient2d(a, b, v) > 0 || c->p->orient2d(b, d, v) > 0;
}

typedef struct partner {
    double d; /* squared distance */
    int32_t j; /* position */
} partner;

/* (distance, position) order: deterministic among equal distances */
static int partner_less(const partner *x, const partner *y)
{
    return x->d < y->d || (x->d == y->d && x->j < y->j);
}

static int cmp_partner(const void *x, const void *y)
{
    const partner *p = x, *q = y;
    return partner_less(p, q) ? -1 : partner_less(q, p) ? 1 : 0;
}

/* moves the k smallest of a[0..n-1] to the front (quickselect, middle pivot) */
static void select_smallest(partner *a, int32_t n, int32_t k)
{
    int32_t lo = 0, hi = n - 1;
    while (lo < hi) {
        partner pv = a[lo + (hi - lo) / 2];
        int32_t i = lo, j = hi;
        while (i <= j) {
            while (partner_less(&a[i], &pv))
                i++;
            while (partner_less(&pv, &a[j]))
                j--;
            if (i <= j) {
                partner t = a[i];
                a[i++] = a[j];
                a[j--] = t;
            }
        }
        if (k - 1 <= j)
            hi = j;
        else if (k - 1 >= i)
            lo = i;
        else
            break;
    }
}

static int scratch(ctx *c, int32_t n)
{
    if (n <= c->scratchcap)
        return 0;
    partner *p = realloc(c->cand, (size_t)n * sizeof *p);
    if (!p)
        return NOF_ENOMEM;
    c->cand = p;
    c->scratchcap = n;
    return 0;
}

static double d2(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return dx * dx + dy * dy;
}

/* smallest angle between the segment from->w and the edges at its two ends (floating
 * point: a quality preference among exactly valid diagonals) */
static double min_split_angle(const ctx *c, nof_idx fp, nof_idx f, nof_idx fn, nof_idx wp,
                              nof_idx w, nof_idx wn)
{
    const nof_idx ends[2][3] = {{fp, f, fn}, {wp, w, wn}};
    const nof_idx other[2] = {w, f};
    double best = M_PI;
    for (int e = 0; e < 2; e++) {
        const double *o = X(c, ends[e][1]), *t = X(c, other[e]);
        double dt = atan2(t[1] - o[1], t[0] - o[0]);
        for (int k = 0; k < 3; k += 2) {
            const double *q = X(c, ends[e][k]);
            double a = fabs(atan2(q[1] - o[1], q[0] - o[0]) - dt);
            if (a > M_PI)
                a = 2 * M_PI - a;
            if (a < best)
                best = a;
        }
    }
    return best;
}

/* A diagonal making an angle below this with an edge at its ends is taken only when no
 * better one is among the nearest candidates. */
#define SLIVER_ANGLE (10.0 * M_PI / 180.0)
#define PARTNER_TRIES 48

/* A position j of qv whose id can be joined to id `from` (cone fprev, from, fnext) by a
 * valid diagonal: the nearest one that makes no sliver angle, else the valid one with the
 * widest angle among the candidates tried (skipping r_self and its neighbours when qv is
 * the polygon of `from`; only among the nearest few unless exhaustive).  Returns j, -1
 * when none exists, -2 when out of memory. */
static int32_t nearest_partner(ctx *c, nof_idx fprev, nof_idx from, nof_idx fnext,
                               const nof_idx *qv, int32_t qn, int32_t r_self, int exhaustive)
{
    if (scratch(c, qn))
        return -2;
    int32_t nc = 0;
    for (int32_t j = 0; j < qn; j++) {
        if (qv[j] == from)
            continue;
        if (r_self >= 0 && (j == r_self || j == (r_self + 1) % qn || j == (r_self + qn - 1) % qn))
            continue;
        c->cand[nc].d = d2(X(c, from), X(c, qv[j]));
        c->cand[nc++].j = j;
    }
    /* the nearest few first (selected, then sorted); the rest only when none of them
     * gives a valid diagonal */
    int32_t head = nc < PARTNER_TRIES + 16 ? nc : PARTNER_TRIES + 16;
    select_smallest(c->cand, nc, head);
    qsort(c->cand, (size_t)head, sizeof *c->cand, cmp_partner);
    int32_t fallback = -1;
    double fallback_angle = -1;
    for (int32_t t = 0; t < nc; t++) {
        if (t == head && !exhaustive)
            break;
        if (t == head)
            qsort(c->cand + head, (size_t)(nc - head), sizeof *c->cand, cmp_partner);
        int32_t best = c->cand[t].j;
        nof_idx w = qv[best];
        nof_idx wp = qv[(best + qn - 1) % qn], wn = qv[(best + 1) % qn];
        if (!(in_cone(c, fprev, from, fnext, w) && in_cone(c, wp, w, wn, from) &&
              diagonal_free(c, from, w)))
            continue;
        double angle = min_split_angle(c, fprev, from, fnext, wp, w, wn);
        if (angle >= SLIVER_ANGLE)
            return best;
        if (angle > fallback_angle) {
            fallback = best;
            fallback_angle = angle;
        }
        if (t >= PARTNER_TRIES)
            return fallback;
    }
    return fallback;
}

static int push(ctx *c, nof_idx *v, int32_t n)
{
    if (c->nstack == c->stackcap) {
        int32_t cap = c->stackcap ? 2 * c->stackcap : 32;
        poly *s = realloc(c->stack, (size_t)cap * sizeof *s);
        if (!s)
            return NOF_ENOMEM;
        c->stack = s;
        c->stackcap = cap;
    }
    c->stack[c->nstack].v = v;
    c->stack[c->nstack++].n = n;
    return 0;
}

static int emit(triangulation2d_out *out, nof_idx a, nof_idx b, nof_idx d)
{
    if (out->ntri == out->cap) {
        int32_t cap = out->cap ? 2 * out->cap : 256;
        nof_idx *t = realloc(out->tri, (size_t)cap * 3 * sizeof *t);
        if (!t)
            return NOF_ENOMEM;
        out->tri = t;
        out->cap = cap;
    }
    out->tri[3 * out->ntri] = a;
    out->tri[3 * out->ntri + 1] = b;
    out->tri[3 * out->ntri + 2] = d;
    out->ntri++;
    return 0;
}

/* A strictly convex polygon gets its Delaunay triangulation (the max-min-angle one, so a
 * run of nearly collinear vertices does not become slivers): the triangle on the chord
 * v[i]-v[j] takes the vertex between them whose circle through v[i], v[j] holds no other,
 * then both sides recurse. */
static int emit_convex(ctx *c, const nof_idx *v, int32_t n, triangulation2d_out *out)
{
    int32_t *st = malloc((size_t)(2 * n) * sizeof *st);
    if (!st)
        return NOF_ENOMEM;
    int32_t top = 0;
    st[top++] = 0;
    st[top++] = n - 1;
    int rc = 0;
    while (top > 0 && !rc) {
        int32_t j = st[--top], i = st[--top];
        if (j - i < 2)
            continue;
        int32_t k = i + 1;
        for (int32_t m = i + 2; m < j; m++)
            if (c->p->incircle(X(c, v[i]), X(c, v[k]), X(c, v[j]), X(c, v[m])) > 0)
                k = m;
        rc = emit(out, v[i], v[k], v[j]);
        st[top++] = i;
        st[top++] = k;
        st[top++] = k;
        st[top++] = j;
    }
    free(st);
    return rc;
}

/* A vertex whose angle is within this of pi is cut like a reflex one when a diagonal
 * exists: a fan over a run of nearly collinear vertices would give slivers. */
#define NEARLY_STRAIGHT (M_PI / 180.0)

static int nearly_straight(const double *a, const double *b, const double *d)
{
    double u[2] = {b[0] - a[0], b[1] - a[1]}, w[2] = {d[0] - b[0], d[1] - b[1]};
    double turn = atan2(u[0] * w[1] - u[1] * w[0], u[0] * w[0] + u[1] * w[1]);
    return fabs(turn) < NEARLY_STRAIGHT;
}

/* cuts one polygon at a reflex (or straight, or nearly straight) vertex; the pieces go
 * back on the stack.  A strictly convex polygon is triangulated at once. */
static int cut(ctx *c, nof_idx *v, int32_t n, triangulation2d_out *out)
{
    if (n < 3)
        return NOF_EALGO;
    int must = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int32_t r = 0; r < n; r++) {
            nof_idx a = v[(r + n - 1) % n], b = v[r], d = v[(r + 1) % n];
            int reflex = c->p->orient2d(X(c, a), X(c, b), X(c, d)) <= 0;
            /* pass 0: the vertices that must be cut, pass 1: the nearly straight ones */
            if (pass == 0 ? !reflex : (reflex || n == 3 || !nearly_straight(X(c, a), X(c, b), X(c, d))))
                continue;
            if (reflex)
                must = 1;
            /* a reflex vertex must be cut (a diagonal always exists); a nearly straight
             * one only when a near partner is valid */
            int32_t j = nearest_partner(c, a, b, d, v, n, r, reflex);
            if (j == -2)
                return NOF_ENOMEM;
            if (j < 0)
                continue;
            int rc = add_edge(c, b, v[j]);
            if (rc)
                return rc;
            int32_t i = r < j ? r : j, k = r < j ? j : r;
            int32_t n1 = k - i + 1, n2 = n - k + i + 1;
            nof_idx *p1 = malloc((size_t)n1 * sizeof *p1), *p2 = malloc((size_t)n2 * sizeof *p2);
            if (!p1 || !p2) {
                free(p1);
                free(p2);
                return NOF_ENOMEM;
            }
            memcpy(p1, v + i, (size_t)n1 * sizeof *p1);
            memcpy(p2, v + k, (size_t)(n - k) * sizeof *p2);
            memcpy(p2 + (n - k), v, (size_t)(i + 1) * sizeof *p2);
            if (push(c, p1, n1)) {
                free(p1);
                free(p2);
                return NOF_ENOMEM;
            }
            if (push(c, p2, n2)) {
                free(p2);
                return NOF_ENOMEM;
            }
            return 0;
        }
    if (must)
        return NOF_EALGO;
    return emit_convex(c, v, n, out);
}

/* shoelace area (orientation of a loop that touches itself) */
static double loop_area(const ctx *c, const nof_idx *v, int32_t n)
{
    double s = 0;
    for (int32_t i = 0; i < n; i++) {
        const double *a = X(c, v[i]), *b = X(c, v[(i + 1) % n]);
        s += a[0] * b[1] - a[1] * b[0];
    }
    return 0.5 * s;
}

/* +1 counter-clockwise, -1 clockwise: exact at the lowest-leftmost vertex when it occurs
 * once, the shoelace sign otherwise */
static int loop_orientation(const ctx *c, const nof_idx *v, int32_t n)
{
    int32_t lo = 0;
    for (int32_t i = 1; i < n; i++) {
        const double *a = X(c, v[i]), *b = X(c, v[lo]);
        if (a[1] < b[1] || (a[1] == b[1] && a[0] < b[0]))
            lo = i;
    }
    int once = 1;
    for (int32_t i = 0; i < n; i++)
        if (i != lo && v[i] == v[lo])
            once = 0;
    if (once) {
        double o = c->p->orient2d(X(c, v[(lo + n - 1) % n]), X(c, v[lo]), X(c, v[(lo + 1) % n]));
        if (o != 0)
            return o > 0 ? 1 : -1;
    }
    return loop_area(c, v, n) > 0 ? 1 : -1;
}

/* winding number of q around the loop; *on = 1 when q lies on it */
static int winding(const ctx *c, const nof_idx *v, int32_t n, const double *q, int *on)
{
    int wn = 0;
    *on = 0;
    for (int32_t i = 0; i < n; i++) {
        const double *a = X(c, v[i]), *b = X(c, v[(i + 1) % n]);
        double o = c->p->orient2d(a, b, q);
        if (o == 0 && c->p->in_diametral(2, a, b, q) >= 0)
            *on = 1;
        if (a[1] <= q[1]) {
            if (b[1] > q[1] && o > 0)
                wn++;
        } else if (b[1] <= q[1] && o < 0) {
            wn--;
        }
    }
    return wn;
}

/* joins loop h into polygon *o by a bridge; 1 when done, 0 when no bridge exists */
static int bridge(ctx *c, nof_idx **o, int32_t *on, const nof_idx *h, int32_t hn)
{
    for (int32_t hi = 0; hi < hn; hi++) {
        nof_idx from = h[hi];
        int32_t j = nearest_partner(c, h[(hi + hn - 1) % hn], from, h[(hi + 1) % hn], *o, *on, -1,
                                    1);
        if (j == -2)
            return NOF_ENOMEM;
        if (j < 0)
            continue;
        if (add_edge(c, from, (*o)[j]))
            return NOF_ENOMEM;
        int32_t n = *on + hn + 2;
        nof_idx *m = malloc((size_t)n * sizeof *m);
        if (!m)
            return NOF_ENOMEM;
        int32_t k = 0;
        for (int32_t i = 0; i <= j; i++)
            m[k++] = (*o)[i];
        for (int32_t i = 0; i <= hn; i++)
            m[k++] = h[(hi + i) % hn];
        for (int32_t i = j; i < *on; i++)
            m[k++] = (*o)[i];
        free(*o);
        *o = m;
        *on = n;
        return 1;
    }
    return 0;
}

static int cmp_id(const void *x, const void *y)
{
    nof_idx a = *(const nof_idx *)x, b = *(const nof_idx *)y;
    return (a > b) - (a < b);
}

/* position of id in the sorted unique ids u[0..n-1] (present by construction) */
static nof_idx id_index(const nof_idx *u, nof_idx n, nof_idx id)
{
    const nof_idx *f = bsearch(&id, u, (size_t)n, sizeof *u, cmp_id);
    return f ? (nof_idx)(f - u) : NOF_NONE;
}

enum { TRI_UNKNOWN = 0, TRI_IN = 1, TRI_OUT = 2 };

/* The domain as the constrained Delaunay triangulation of its loop vertices with every
 * loop edge locked, keeping the triangles reachable without crossing a loop edge from
 * the left side of one (the domain side).  A triangle right of a loop edge that is not
 * also left of one (a slit), or the hull, reached that way means the loops do not bound
 * a domain: NOF_EALGO.  O(n log n) where the cutting is quadratic in the loop length. */
static int domain_cdt(const nof_dt2_api *k, const double *xy, const nof_idx *ids,
                      const int32_t *off, int32_t nloops, triangulation2d_out *out)
{
    nof_idx n = off[nloops] - off[0], nu = 0;
    nof_idx *u = malloc((size_t)n * sizeof *u);
    double *uxy = malloc(2 * (size_t)n * sizeof *uxy);
    nof_idx *vof = malloc((size_t)n * sizeof *vof);
    nof_idx *pieces = NULL, npieces = 0, piece_cap = 0; /* vertex pairs of loop pieces */
    uint8_t *state = NULL;
    nof_idx *stack = NULL;
    nof_dt2 *dt = NULL;
    int rc = u && uxy && vof ? 0 : NOF_ENOMEM;
    if (!rc) {
        memcpy(u, ids + off[0], (size_t)n * sizeof *u);
        qsort(u, (size_t)n, sizeof *u, cmp_id);
        for (nof_idx i = 0; i < n; i++)
            if (nu == 0 || u[i] != u[nu - 1])
                u[nu++] = u[i];
        for (nof_idx i = 0; i < nu; i++) {
            uxy[2 * i] = xy[2 * u[i]];
            uxy[2 * i + 1] = xy[2 * u[i] + 1];
        }
        dt = k->create();
        rc = dt ? k->insert_points(dt, uxy, nu, vof) : NOF_ENOMEM;
        if (rc == NOF_EGEOM)
            rc = NOF_EALGO; /* all collinear: no domain */
    }
    for (nof_idx i = 0; i < nu && !rc; i++)
        if (vof[i] != i)
            rc = NOF_EALGO; /* two loop vertices at one place */
    for (int32_t l = 0; l < nloops && !rc; l++) {
        int32_t ln = off[l + 1] - off[l];
        for (int32_t i = 0; i < ln && !rc; i++) {
            nof_idx a = id_index(u, nu, ids[off[l] + i]);
            nof_idx b = id_index(u, nu, ids[off[l] + (i + 1) % ln]);
            if (a == b || (rc = k->insert_segment(dt, a, b, 0))) {
                rc = rc == NOF_ENOMEM ? rc : NOF_EALGO;
                break;
            }
            /* a vertex on the segment splits it: every piece has the domain on its left */
            nof_idx nc;
            const nof_idx *chain = k->segment_chain(dt, &nc);
            for (nof_idx c = 0; c + 1 < nc && !rc; c++) {
                if (npieces == piece_cap) {
                    nof_idx cap = piece_cap ? 2 * piece_cap : 256;
                    nof_idx *g = realloc(pieces, 2 * (size_t)cap * sizeof *g);
                    if (!g) {
                        rc = NOF_ENOMEM;
                        break;
                    }
                    pieces = g;
                    piece_cap = cap;
                }
                pieces[2 * npieces] = chain[c];
                pieces[2 * npieces++ + 1] = chain[c + 1];
            }
        }
    }
    nof_idx nt = rc ? 0 : k->ntriangles(dt);
    if (!rc) {
        state = calloc((size_t)nt + 1, 1);
        stack = malloc(((size_t)nt + 1) * sizeof *stack);
        rc = state && stack ? 0 : NOF_ENOMEM;
    }
    /* the half-edges now (later segments flip triangles, so slots change): their
     * triangles are inside, the ones across outside unless inside by another piece */
    for (nof_idx i = 0; i < npieces && !rc; i++) {
        pieces[i] = k->find_edge(dt, pieces[2 * i], pieces[2 * i + 1]);
        if (pieces[i] == NOF_NONE) /* locked edges stay */
            rc = NOF_EALGO;
    }
    nof_idx top = 0;
    for (nof_idx i = 0; i < npieces && !rc; i++)
        if (state[pieces[i] / 3] != TRI_IN) {
            state[pieces[i] / 3] = TRI_IN;
            stack[top++] = pieces[i] / 3;
        }
    for (nof_idx i = 0; i < npieces && !rc; i++) {
        nof_idx r = k->neighbor(dt, pieces[i]) / 3;
        if (state[r] == TRI_UNKNOWN)
            state[r] = TRI_OUT;
    }
    while (top > 0 && !rc) {
        nof_idx t = stack[--top];
        if (k->is_infinite(dt, t)) {
            rc = NOF_EALGO; /* a loop edge with the hull on its left */
            break;
        }
        for (int e = 0; e < 3; e++) {
            if (k->edge_locked(dt, 3 * t + e, NULL, NULL))
                continue;
            nof_idx o = k->neighbor(dt, 3 * t + e) / 3;
            if (state[o] == TRI_OUT) {
                rc = NOF_EALGO;
                break;
            }
            if (state[o] == TRI_UNKNOWN) {
                state[o] = TRI_IN;
                stack[top++] = o;
            }
        }
    }
    for (nof_idx t = 0; t < nt && !rc; t++)
        if (state[t] == TRI_IN)
            rc = emit(out, u[k->tri_vertex(dt, t, 0)], u[k->tri_vertex(dt, t, 1)],
                      u[k->tri_vertex(dt, t, 2)]);
    if (dt)
        k->destroy(dt);
    free(u);
    free(uxy);
    free(vof);
    free(pieces);
    free(state);
    free(stack);
    return rc;
}

int triangulation2d_domain(const nof_predicates *p, const nof_dt2_api *kernel, const double *xy,
                           const nof_idx *ids, const int32_t *off, int32_t nloops,
                           triangulation2d_out *out)
{
    if (kernel && off[nloops] - off[0] >= TRIANGULATION2D_CDT_MIN)
        return domain_cdt(kernel, xy, ids, off, nloops, out);
    if (nloops == 1) { /* a layer cell: mostly a strictly convex quadrilateral */
        ctx q = {.p = p, .xy = xy};
        const nof_idx *v = ids + off[0];
        int32_t n = off[1] - off[0];
        /* what the cutting below does with it when no vertex is reflex or nearly
         * straight, without its box index: the convex piece's Delaunay triangulation */
        int convex = n >= 3 && loop_orientation(&q, v, n) > 0;
        for (int32_t r = 0; r < n && convex; r++) {
            const double *a = X(&q, v[(r + n - 1) % n]), *b = X(&q, v[r]), *d = X(&q, v[(r + 1) % n]);
            convex = p->orient2d(a, b, d) > 0 && (n == 3 || !nearly_straight(a, b, d));
        }
        if (convex)
            return emit_convex(&q, v, n, out);
    }
    ctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.xy = xy;
    int rc = 0;
    int32_t total = off[nloops] - off[0];
    if (total == 0)
        return 0;
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (int32_t i = off[0]; i < off[nloops]; i++)
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], xy[2 * ids[i] + k]);
            hi[k] = fmax(hi[k], xy[2 * ids[i] + k]);
        }
    c.boxes = noffset2d_boxes_new(lo, hi);
    int *orient = calloc((size_t)nloops, sizeof *orient);
    int32_t *owner = malloc((size_t)nloops * sizeof *owner);
    nof_idx **merged = calloc((size_t)nloops, sizeof *merged);
    int32_t *mn = calloc((size_t)nloops, sizeof *mn);
    if (!c.boxes || !orient || !owner || !merged || !mn) {
        rc = NOF_ENOMEM;
        goto done;
    }
    for (int32_t k = 0; k < nloops && !rc; k++) {
        int32_t n = off[k + 1] - off[k];
        if (n < 3) {
            rc = NOF_EGEOM;
            break;
        }
        for (int32_t i = 0; i < n && !rc; i++)
            rc = add_edge(&c, ids[off[k] + i], ids[off[k] + (i + 1) % n]);
        orient[k] = loop_orientation(&c, ids + off[k], n);
    }
    /* every hole belongs to the smallest outer loop that contains it */
    for (int32_t k = 0; k < nloops && !rc; k++) {
        owner[k] = k;
        if (orient[k] > 0)
            continue;
        owner[k] = -1;
        double best = HUGE_VAL;
        const nof_idx *h = ids + off[k];
        int32_t hn = off[k + 1] - off[k];
        for (int32_t o = 0; o < nloops; o++) {
            if (orient[o] < 0)
                continue;
            const nof_idx *v = ids + off[o];
            int32_t n = off[o + 1] - off[o];
            for (int32_t i = 0; i < hn; i++) {
                int on;
                int w = winding(&c, v, n, X(&c, h[i]), &on);
                if (on)
                    continue; /* decide with another vertex of the hole */
                double a = loop_area(&c, v, n);
                if (w != 0 && a < best) {
                    best = a;
                    owner[k] = o;
                }
                break;
            }
        }
        if (owner[k] < 0)
            rc = NOF_EGEOM;
    }
    for (int32_t o = 0; o < nloops && !rc; o++) {
        if (orient[o] < 0)
            continue;
        int32_t n = off[o + 1] - off[o];
        merged[o] = malloc((size_t)n * sizeof **merged);
        if (!merged[o]) {
            rc = NOF_ENOMEM;
            break;
        }
        memcpy(merged[o], ids + off[o], (size_t)n * sizeof **merged);
        mn[o] = n;
    }
    /* holes into their outer loop, one bridge each; a hole that cannot see the outer
     * polygon yet waits until a neighbouring hole has been joined */
    for (int32_t o = 0; o < nloops && !rc; o++) {
        if (orient[o] < 0)
            continue;
        for (int progress = 1; progress && !rc;) {
            progress = 0;
            int pending = 0;
            for (int32_t k = 0; k < nloops && !rc; k++) {
                if (orient[k] > 0 || owner[k] != o)
                    continue;
                int r = bridge(&c, &merged[o], &mn[o], ids + off[k], off[k + 1] - off[k]);
                if (r < 0)
                    rc = r;
                else if (r == 1) {
                    owner[k] = -2; /* joined */
                    progress = 1;
                } else
                    pending = 1;
            }
            if (!progress && pending)
                rc = NOF_EALGO;
        }
    }
    for (int32_t o = 0; o < nloops && !rc; o++) {
        if (orient[o] < 0)
            continue;
        rc = push(&c, merged[o], mn[o]);
        if (!rc)
            merged[o] = NULL;
        while (!rc && c.nstack > 0) {
            poly q = c.stack[--c.nstack];
            rc = cut(&c, q.v, q.n, out);
            free(q.v);
        }
    }
done:
    while (c.nstack > 0)
        free(c.stack[--c.nstack].v);
    if (merged)
        for (int32_t o = 0; o < nloops; o++)
            free(merged[o]);
    free(merged);
    free(mn);
    free(orient);
    free(owner);
    free(c.stack);
    free(c.edge);
    free(c.cand);
    noffset2d_boxes_free(c.boxes);
    return rc;
}
