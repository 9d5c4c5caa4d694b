/* Layer growth of 2D-Reconnect (thesis 3.5), see reconnect2d_grow.h.
 *
 * The mesh under construction IS the constrained Delaunay triangulation of the boundary
 * grid (h->dt2, built by 2d-cdt's cdt2d_build), so there is no intersection test at all:
 *   1. every front node gets its image with 2d-noffset's node creation
 *      (noffset2d_node_images: the thesis' weights, two images at corners above 3 pi / 2);
 *      the local tests of 3.2.2 act on the images: a twisted quadrilateral (or one whose
 *      top edge would invert in the next layer) collapses its two images into one,
 *      2D-Terminateline drops the image of a node between two quadrilaterals, top edges
 *      longer than the region's maxedgelength get extra points, an isotropic candidate is
 *      not built;
 *   2. the images are inserted one by one, in front order, with local reconnection
 *      (Lawson flips).  Before a point is inserted its cavity is queried: the point is
 *      rejected when it lies outside its region or behind a locked edge (a walk along
 *      its growth line), on a vertex or a locked edge, inside the diametral circle of a
 *      boundary / interface edge on the cavity's rim, or when it would make a locked
 *      front edge on the rim non-Delaunay.  All of it is a local search around the point;
 *   3. as soon as both end points of a new front edge are in and the edge exists it is
 *      locked; an edge the reconnection did not produce is recovered by swapping
 *      (insert_segment), and the front stops there when that is impossible (a locked edge
 *      crosses it).
 * A chain end next to a wall (a boundary that does not grow) slides along the wall when
 * the point at the layer's distance from the front can be placed exactly on it; the
 * point then splits the wall.  Every decision is an exact predicate.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/delaunay2d.h>

#include "../2d-cdt/cdt2d_build.h"
#include "../2d-noffset/noffset2d_image.h"
#include "reconnect2d_grow.h"

#define FRONT_TAG(k) (-2 - (int32_t)(k)) /* locked front edges; geometry tags are >= 0 */
#define WALK_LIMIT 1000000                /* steps of a walk: only a corrupted mesh hits it */
#define MAXTOP 17                         /* points of a top chain (<= 16 pieces) */

static int reserve(void **p, int32_t *cap, int64_t need, size_t el)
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
#define RESERVE(arr, cap, need) reserve((void **)&(arr), &(cap), (need), sizeof *(arr))

typedef struct rc_edge {
    nof_idx a, b;        /* front edge a->b, its region on the left, a locked dt edge */
    int32_t level;       /* layers below it (0: on the geometry) */
    int32_t region, ridx;/* region id and its index in the region tables */
    double hloc, factor;
    int32_t maxlevel;
    int32_t prev, next;  /* neighbouring front edges at a and b, -1 at a chain end */
    int active;
} rc_edge;

enum { IMG_PENDING = 0, IMG_IN = 1, IMG_REJECTED = -1 };

typedef struct rc_img {
    double x[2], sum[2];  /* position (of the cluster, at a root) */
    int32_t count, uf;    /* union-find of collapsed images */
    nof_idx origin;       /* the front node it grows from (its parent) */
    nof_idx base[2];      /* the far ends of the front edges at origin (its base), or NONE */
    int32_t region;
    double h;             /* thickness of the layer it tops (for the proximity test) */
    nof_idx wall_a, wall_b; /* the wall edge the point lies exactly on, else NOF_NONE */
    int32_t status;
    nof_idx vertex;
} rc_img;

typedef struct rg {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    const nof_dt2_api *k;
    nof_dt2 *dt;
    const nof_predicates *pr;
    const reconnect2d_options *opt;
    reconnect2d_figures *fig;
    nof_idx nb0;
    uint8_t *grows;              /* 2 * nb0: entity j grows into its left / right side */
    nof_boundary_sizing *bsize;  /* 2 * nb0 */
    int32_t nreg;
    double *maxedge;             /* per region index */
    int32_t *termline;
    rc_edge *e;
    int32_t ne, necap;
    rc_img *img;
    int32_t nimg, nimgcap;
    int32_t *ia, *ib, *pent, *corner, *act;
    double *eh;
    int32_t scap;
    int32_t *start_of;
    int32_t start_cap;
    nof_dt2_cavity cav;
} rg;

enum { PENT_NONE = -1, PENT_ABSORBED = -2, PENT_KILLED = -3 };
/* corner[e]: no corner at e->a, two images there, or (>= 0) the middle of three */
enum { CORNER_NONE = -1, CORNER_PLAIN = -2 };

static const double *vxy(const rg *g, nof_idx v) { return g->k->vertex_xy(g->dt, v); }

static int32_t region_index(const rg *g, int32_t id)
{
    for (int32_t i = 0; i < g->m->nregions; i++)
        if (g->m->regions[i].id == id)
            return i;
    return -1;
}

/* ---------------------------------------------------------------- navigation */

/* 1 when half-edge he is locked; *side: 0 when he's triangle lies on the constraint's
 * left, 1 on its right. */
static int locked_side(const rg *g, nof_idx he, int32_t *tag, int *side)
{
    int32_t fwd = 0;
    if (!g->k->edge_locked(g->dt, he, tag, &fwd))
        return 0;
    *side = fwd ? 0 : 1;
    return 1;
}

/* The locked half-edge leaving the head of `he` on the face left of `he` (turning
 * around the head clockwise), or NOF_NONE. */
static nof_idx next_locked(const rg *g, nof_idx he)
{
    nof_idx t = he / 3;
    int i = (int)(he % 3);
    for (int step = 0; step < WALK_LIMIT; step++) {
        if (g->k->is_infinite(g->dt, t))
            return NOF_NONE;
        nof_idx hj = 3 * t + (i + 1) % 3;
        int32_t tag;
        int side;
        if (locked_side(g, hj, &tag, &side))
            return hj;
        nof_idx n = g->k->neighbor(g->dt, hj);
        if (n < 0)
            return NOF_NONE;
        t = n / 3;
        i = (int)(n % 3);
    }
    return NOF_NONE;
}

/* The locked half-edge arriving at the tail of `he` on the face left of `he`. */
static nof_idx prev_locked(const rg *g, nof_idx he)
{
    nof_idx t = he / 3;
    int i = (int)(he % 3);
    for (int step = 0; step < WALK_LIMIT; step++) {
        if (g->k->is_infinite(g->dt, t))
            return NOF_NONE;
        nof_idx hj = 3 * t + (i + 2) % 3;
        int32_t tag;
        int side;
        if (locked_side(g, hj, &tag, &side))
            return hj;
        nof_idx n = g->k->neighbor(g->dt, hj);
        if (n < 0)
            return NOF_NONE;
        t = n / 3;
        i = (int)(n % 3);
    }
    return NOF_NONE;
}

static nof_idx he_from(const rg *g, nof_idx he)
{
    return g->k->tri_vertex(g->dt, he / 3, (int)(he % 3 + 1) % 3);
}
static nof_idx he_to(const rg *g, nof_idx he)
{
    return g->k->tri_vertex(g->dt, he / 3, (int)(he % 3 + 2) % 3);
}

/* 1 when collinear points v and p lie on the same side of P (P differs from both). */
static int same_ray(const rg *g, const double *P, const double *v, const double *p)
{
    return g->pr->in_diametral(2, p, v, P) < 0;
}

/* Walks from vertex P along the segment to point p through the triangulation.  Returns the
 * triangle containing p (p inside it or on one of its unlocked edges), or NOF_NONE when
 * the segment meets a locked edge, passes through a vertex, or leaves the triangulation:
 * p is not visible from P. */
static nof_idx walk_to(const rg *g, nof_idx P, const double *p)
{
    const nof_dt2_api *k = g->k;
    const double *xP = vxy(g, P);
    nof_idx t = k->vertex_triangle(g->dt, P);
    if (t < 0)
        return NOF_NONE;
    /* the triangle of P's fan whose wedge holds the direction P->p */
    int i = -1;
    for (int step = 0; step < WALK_LIMIT; step++) {
        i = -1;
        for (int j = 0; j < 3; j++)
            if (k->tri_vertex(g->dt, t, j) == P)
                i = j;
        if (i < 0)
            return NOF_NONE;
        nof_idx v1 = k->tri_vertex(g->dt, t, (i + 1) % 3), v2 = k->tri_vertex(g->dt, t, (i + 2) % 3);
        if (!k->is_infinite(g->dt, t)) {
            double o1 = g->pr->orient2d(xP, vxy(g, v1), p);
            double o2 = g->pr->orient2d(xP, vxy(g, v2), p);
            if (o1 > 0 && o2 < 0)
                break;
            /* along an edge of the fan: on the edge itself (fine when it is unlocked), or
             * through its far vertex (not visible) */
            for (int side = 0; side < 2; side++) {
                nof_idx v = side ? v2 : v1;
                if ((side ? o2 : o1) != 0 || !same_ray(g, xP, vxy(g, v), p))
                    continue;
                int32_t tag;
                int sd;
                nof_idx he = 3 * t + (side ? (i + 1) % 3 : (i + 2) % 3);
                if (g->pr->in_diametral(2, xP, vxy(g, v), p) > 0 && !locked_side(g, he, &tag, &sd))
                    return t;
                return NOF_NONE;
            }
        }
        /* rotate counter-clockwise around P: across the edge v2 -> P */
        nof_idx n = k->neighbor(g->dt, 3 * t + (i + 1) % 3);
        if (n < 0)
            return NOF_NONE;
        t = n / 3;
        if (step == WALK_LIMIT - 1)
            return NOF_NONE;
    }
    /* in triangle t = (P, v1, v2): is p before the far edge? */
    {
        nof_idx v1 = k->tri_vertex(g->dt, t, (i + 1) % 3), v2 = k->tri_vertex(g->dt, t, (i + 2) % 3);
        double o = g->pr->orient2d(vxy(g, v1), vxy(g, v2), p);
        if (o > 0)
            return t;
        nof_idx he = 3 * t + i;
        int32_t tag;
        int side;
        if (locked_side(g, he, &tag, &side))
            return NOF_NONE;
        if (o == 0)
            return t;
        nof_idx n = k->neighbor(g->dt, he);
        for (int step = 0; step < WALK_LIMIT && n >= 0; step++) {
            nof_idx u = he_from(g, n), w = he_to(g, n); /* entered through u->w */
            nof_idx tt = n / 3;
            int j = (int)(n % 3);
            if (k->is_infinite(g->dt, tt))
                return NOF_NONE;
            nof_idx z = k->tri_vertex(g->dt, tt, j);
            const double *xu = vxy(g, u), *xw = vxy(g, w), *xz = vxy(g, z);
            double ow = g->pr->orient2d(xw, xz, p), ou = g->pr->orient2d(xz, xu, p);
            if (ow >= 0 && ou >= 0) {
                if (ow == 0 && ou == 0)
                    return NOF_NONE; /* p is z */
                nof_idx hon = ow == 0 ? 3 * tt + (j + 1) % 3 : ou == 0 ? 3 * tt + (j + 2) % 3 : NOF_NONE;
                if (hon != NOF_NONE && locked_side(g, hon, &tag, &side))
                    return NOF_NONE;
                return tt;
            }
            double oz = g->pr->orient2d(xP, p, xz);
            if (oz == 0)
                return NOF_NONE; /* through the vertex z */
            double ouside = g->pr->orient2d(xP, p, xu);
            if (ouside == 0)
                return NOF_NONE; /* through the vertex u */
            /* exit through the edge between z and the one of u, w on the other side */
            nof_idx hx = (oz > 0) == (ouside > 0) ? 3 * tt + (j + 1) % 3 : 3 * tt + (j + 2) % 3;
            if (locked_side(g, hx, &tag, &side))
                return NOF_NONE;
            n = k->neighbor(g->dt, hx);
        }
    }
    return NOF_NONE;
}

/* ---------------------------------------------------------------- images */

static int new_img(rg *g, const double *x, nof_idx origin, int32_t region, double h,
                   int32_t *out)
{
    if (RESERVE(g->img, g->nimgcap, g->nimg + 1))
        return NOF_ENOMEM;
    rc_img *im = &g->img[g->nimg];
    im->x[0] = im->sum[0] = x[0];
    im->x[1] = im->sum[1] = x[1];
    im->count = 1;
    im->uf = g->nimg;
    im->origin = origin;
    im->base[0] = im->base[1] = NOF_NONE;
    im->region = region;
    im->h = h;
    im->wall_a = im->wall_b = NOF_NONE;
    im->status = IMG_PENDING;
    im->vertex = NOF_NONE;
    *out = g->nimg++;
    return 0;
}

static int32_t find(rg *g, int32_t k)
{
    while (g->img[k].uf != k) {
        g->img[k].uf = g->img[g->img[k].uf].uf;
        k = g->img[k].uf;
    }
    return k;
}

static int on_wall(const rg *g, int32_t k) { return g->img[k].wall_a != NOF_NONE; }

/* an image that must stay where it is: on a wall, or an existing wall vertex */
static int pinned(const rg *g, int32_t k)
{
    return on_wall(g, k) || g->img[k].status == IMG_IN;
}

/* merges two image clusters: the lower index is the root, the position the centroid */
static void unite(rg *g, int32_t a, int32_t b)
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
    rc_img *ra = &g->img[a], *rb = &g->img[b];
    rb->uf = a;
    ra->sum[0] += rb->sum[0];
    ra->sum[1] += rb->sum[1];
    ra->count += rb->count;
    ra->x[0] = ra->sum[0] / ra->count;
    ra->x[1] = ra->sum[1] / ra->count;
}

/* 1 when the locked half-edge w (its triangle on the region side) is a wall: a geometry
 * edge that does not grow into the region. */
static int is_wall(const rg *g, nof_idx w)
{
    int32_t tag;
    int side;
    return w != NOF_NONE && locked_side(g, w, &tag, &side) && tag >= 0 && tag < g->nb0 &&
           !g->grows[2 * tag + side];
}

/* Where chain end P of a front edge (normal n, layer thickness h) goes along the wall that
 * starts with half-edge w (the region on its left; leaving P when forward, arriving at P
 * otherwise): the point of the wall at distance h from the front edge's line.  Walks up
 * to 4 wall pieces.  The point lies EXACTLY on a piece (the rounded point or a neighbour
 * by one ulp that orient2d puts on it), or is the wall vertex at an end of the piece
 * when it is within a tenth of it (not P itself).  1 when found: *exist is that vertex, or
 * NOF_NONE and x, (*pa, *pb) the point and the piece it splits. */
static int slide_on_wall(const rg *g, nof_idx P, nof_idx w, int forward, const double *n,
                         double h, double x[2], nof_idx *exist, nof_idx *pa, nof_idx *pb)
{
    const double *xp = vxy(g, P);
    nof_idx cur = P;
    for (int piece = 0; piece < 4 && is_wall(g, w); piece++) {
        nof_idx far = forward ? he_to(g, w) : he_from(g, w);
        if ((forward ? he_from(g, w) : he_to(g, w)) != cur || far < 0)
            return 0;
        const double *xc = vxy(g, cur), *xf = vxy(g, far);
        double dc = (xc[0] - xp[0]) * n[0] + (xc[1] - xp[1]) * n[1];
        double df = (xf[0] - xp[0]) * n[0] + (xf[1] - xp[1]) * n[1];
        double len = hypot(xf[0] - xc[0], xf[1] - xc[1]);
        if (!(df - dc > 0.17364817766693033 * len)) /* rises less than 10 degrees */
            return 0;
        if (df < h) {
            cur = far;
            w = forward ? next_locked(g, w) : prev_locked(g, w);
            continue;
        }
        double u = (h - dc) / (df - dc);
        if (u >= 0.9 || (u <= 0.1 && cur != P)) {
            *exist = u >= 0.9 ? far : cur;
            return 1;
        }
        double c[2] = {xc[0] + u * (xf[0] - xc[0]), xc[1] + u * (xf[1] - xc[1])};
        for (int q = 0; q < 9; q++) {
            double y[2] = {c[0], c[1]};
            int sx = q % 3 - 1, sy = q / 3 - 1;
            if (sx)
                y[0] = nextafter(y[0], sx > 0 ? HUGE_VAL : -HUGE_VAL);
            if (sy)
                y[1] = nextafter(y[1], sy > 0 ? HUGE_VAL : -HUGE_VAL);
            if (g->pr->orient2d(xc, xf, y) == 0 && g->pr->in_diametral(2, xc, xf, y) > 0) {
                x[0] = y[0];
                x[1] = y[1];
                *exist = NOF_NONE;
                *pa = cur;
                *pb = far;
                return 1;
            }
        }
        return 0;
    }
    return 0;
}

/* The image of chain end p of edge ei (its start when at_start): on the wall next to it
 * when possible, else along the edge's normal. */
static int chain_end_image(rg *g, int32_t ei, int at_start, int32_t *out)
{
    const rc_edge *e = &g->e[ei];
    double n[2], img[3][2], x[2];
    nof_idx p = at_start ? e->a : e->b;
    noffset2d_left_normal(vxy(g, e->a), vxy(g, e->b), n);
    nof_idx he = g->opt->slide ? g->k->find_edge(g->dt, e->a, e->b) : NOF_NONE;
    nof_idx w = he == NOF_NONE ? NOF_NONE : at_start ? prev_locked(g, he) : next_locked(g, he);
    nof_idx exist = NOF_NONE, pa = NOF_NONE, pb = NOF_NONE;
    if (w != NOF_NONE && slide_on_wall(g, p, w, !at_start, n, g->eh[ei], x, &exist, &pa, &pb)) {
        if (new_img(g, exist != NOF_NONE ? vxy(g, exist) : x, p, e->region, g->eh[ei], out))
            return NOF_ENOMEM;
        rc_img *im = &g->img[*out];
        im->base[0] = at_start ? e->b : e->a;
        if (exist != NOF_NONE) {
            im->status = IMG_IN; /* an existing wall vertex: nothing to insert */
            im->vertex = exist;
            g->fig->wall_slides++;
        } else {
            im->wall_a = pa;
            im->wall_b = pb;
        }
        return 0;
    }
    if (at_start)
        noffset2d_node_images(g->pr, NULL, vxy(g, e->a), vxy(g, e->b), 0, g->eh[ei], 0, img);
    else
        noffset2d_node_images(g->pr, vxy(g, e->a), vxy(g, e->b), NULL, g->eh[ei], 0, 0, img);
    int rc = new_img(g, img[0], p, e->region, g->eh[ei], out);
    if (!rc)
        g->img[*out].base[0] = at_start ? e->b : e->a;
    return rc;
}

/* ---------------------------------------------------------------- insertion */

/* Counts a rejected point (and says where at debug level); returns 0 for the caller. */
static int reject(rg *g, int32_t *counter, const char *why, const rc_img *im)
{
    (*counter)++;
    g->h->log(g->st, NOF_LOG_DEBUG, "2d-reconnect: point (%.9g, %.9g) from %d rejected: %s",
              im->x[0], im->x[1], (int)im->origin, why);
    return 0;
}

/* How deep d lies inside the circle through a, b, c (floating point, for the slack of the
 * Delaunay rule only; the exact incircle sign has decided that it is inside). */
static double intrusion(const double *a, const double *b, const double *c, const double *d)
{
    double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    double den = 2 * (bx * cy - by * cx);
    if (den == 0)
        return HUGE_VAL;
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double ux = (cy * b2 - by * c2) / den, uy = (bx * c2 - cx * b2) / den;
    return hypot(ux, uy) - hypot(d[0] - a[0] - ux, d[1] - a[1] - uy);
}

static int own_base(const rc_img *im, nof_idx v)
{
    return v == im->origin || v == im->base[0] || v == im->base[1];
}

static double point_segment_distance(const double *q, const double *a, const double *b)
{
    double d[2] = {b[0] - a[0], b[1] - a[1]}, w[2] = {q[0] - a[0], q[1] - a[1]};
    double l2 = d[0] * d[0] + d[1] * d[1];
    double t = l2 > 0 ? (w[0] * d[0] + w[1] * d[1]) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(w[0] - t * d[0], w[1] - t * d[1]);
}

/* The verdict on image root k, decided on its cavity; inserts it when accepted. */
static int insert_image(rg *g, int32_t k, int32_t layer)
{
    rc_img *im = &g->img[k];
    if (im->status != IMG_PENDING)
        return 0;
    const nof_dt2_api *kk = g->k;
    const double *p = im->x;
    im->status = IMG_REJECTED;
    nof_idx t = NOF_NONE;
    if (on_wall(g, k)) {
        /* on the wall piece at its origin: the triangle on the region's side of it */
        for (int side = 0; side < 2 && t == NOF_NONE; side++) {
            nof_idx he = kk->find_edge(g->dt, side ? im->wall_b : im->wall_a,
                                       side ? im->wall_a : im->wall_b);
            if (he != NOF_NONE && kk->tri_label(g->dt, he / 3) == im->region)
                t = he / 3;
        }
    } else {
        t = walk_to(g, im->origin, p);
    }
    if (t == NOF_NONE || kk->tri_label(g->dt, t) != im->region) {
        return reject(g, &g->fig->rej_region, "not visible in its region", im);
    }
    int rc = kk->cavity(g->dt, p, t, &g->cav);
    if (rc)
        return g->h->fail(g->st, rc, "2d-reconnect: %s", kk->error(g->dt));
    const nof_dt2_cavity *cv = &g->cav;
    if (cv->where == NOF_DT2_ON_VERTEX || cv->where == NOF_DT2_OUTSIDE)
        return reject(g, &g->fig->rej_duplicate, "on a vertex", im);
    if (cv->split_a != NOF_NONE &&
        !(on_wall(g, k) && ((cv->split_a == im->wall_a && cv->split_b == im->wall_b) ||
                            (cv->split_a == im->wall_b && cv->split_b == im->wall_a))))
        return reject(g, &g->fig->rej_duplicate, "on a locked edge", im);
    /* proximity (a quality criterion, floating point): a vertex of the cavity or a locked
     * edge on its rim closer than proximity * thickness would leave a sliver */
    double delta = g->opt->proximity * im->h;
    for (nof_idx i = 0; i < cv->ntri && delta > 0; i++)
        for (int j = 0; j < 3; j++) {
            nof_idx v = kk->tri_vertex(g->dt, cv->tri[i], j);
            if (v < 0)
                continue;
            const double *xv = vxy(g, v);
            if (hypot(xv[0] - p[0], xv[1] - p[1]) < delta)
                return reject(g, &g->fig->rej_proximity, "close to a vertex", im);
        }
    for (nof_idx i = 0; i < cv->nedge; i++) {
        nof_idx he = cv->edge[i];
        nof_idx a = he_from(g, he), b = he_to(g, he);
        int32_t tag;
        int side;
        if (a < 0 || b < 0 || !locked_side(g, he, &tag, &side))
            continue;
        const double *xa = vxy(g, a), *xb = vxy(g, b);
        if (delta > 0 && point_segment_distance(p, xa, xb) < delta)
            return reject(g, &g->fig->rej_proximity, "close to a locked edge", im);
        /* the boundary edges the point's own base lies on carry its layer: images over
         * them are expected (at corners they lean over them), and 2d-bmcdt restores
         * their diametral circles afterwards, as in the 2d-noffset flow */
        if (tag >= 0 && tag < g->nb0 && g->grows[2 * tag + side] && (own_base(im, a) || own_base(im, b)))
            continue;
        if (tag < 0) {
            /* after the insertion the rim edge a->b has the triangle (a, b, p) on this
             * side and keeps its apex c on the other; the point's own base edges are
             * exempt when own_base_free (their cell's shape, not a collision) */
            if (g->opt->own_base_free && (a == im->origin || b == im->origin))
                continue;
            nof_idx n = kk->neighbor(g->dt, he);
            if (n < 0 || kk->is_infinite(g->dt, n / 3))
                continue;
            nof_idx c = kk->tri_vertex(g->dt, n / 3, (int)(n % 3));
            if (c >= 0 && g->pr->incircle(xa, xb, p, vxy(g, c)) > 0 &&
                intrusion(xa, xb, p, vxy(g, c)) > g->opt->slack * im->h)
                return reject(g, &g->fig->rej_delaunay, "a locked front edge would not be Delaunay", im);
        } else if (g->pr->in_diametral(2, xa, xb, p) > 0) {
            return reject(g, &g->fig->rej_diametral, "in the diametral circle of a boundary edge", im);
        }
    }
    nof_dt2_insert_info info;
    rc = kk->insert(g->dt, p, t, &info);
    if (rc)
        return g->h->fail(g->st, rc, "2d-reconnect: %s", kk->error(g->dt));
    if (info.vertex != g->m->np)
        return g->h->fail(g->st, NOF_EALGO, "2d-reconnect: the kernel numbered point %d as %d",
                          (int)g->m->np, (int)info.vertex);
    nof_idx id;
    uint32_t fl = NOF_PF_FRONT | (on_wall(g, k) ? NOF_PF_BOUNDARY : 0u);
    rc = g->h->mesh_add_point(g->m, p, layer, im->origin, fl, &id);
    if (rc)
        return rc;
    im->status = IMG_IN;
    im->vertex = id;
    g->fig->inserted++;
    if (on_wall(g, k))
        g->fig->wall_slides++;
    if (layer > g->fig->max_layer)
        g->fig->max_layer = layer;
    return 0;
}

/* Unlocks the pieces of the last insert_segment that carry `tag`. */
static void unlock_chain(rg *g, int32_t tag)
{
    nof_idx n = 0;
    const nof_idx *ch = g->k->segment_chain(g->dt, &n);
    nof_idx buf[64];
    nof_idx cnt = n < 64 ? n : 64;
    memcpy(buf, ch, (size_t)cnt * sizeof *buf);
    for (nof_idx i = 0; i + 1 < cnt; i++) {
        nof_idx he = g->k->find_edge(g->dt, buf[i], buf[i + 1]);
        int32_t t;
        int side;
        if (he != NOF_NONE && locked_side(g, he, &t, &side) && t == tag)
            g->k->unlock_edge(g->dt, buf[i], buf[i + 1]);
    }
}

/* Locks the new front edge u->v (recovering it by swapping when allowed); appends it to
 * the front as a child of base edge bi.  *made = 1 when it is a front edge now. */
static int make_front_edge(rg *g, nof_idx u, nof_idx v, int32_t bi, int32_t bi2, int *made)
{
    *made = 0;
    int32_t tag = FRONT_TAG(g->ne);
    nof_idx he = g->k->find_edge(g->dt, u, v);
    int rc = 0;
    if (he != NOF_NONE) {
        rc = g->k->lock_edge(g->dt, u, v, tag);
        if (rc)
            return g->h->fail(g->st, rc, "2d-reconnect: %s", g->k->error(g->dt));
        g->fig->locked_auto++;
    } else if (g->opt->recover) {
        rc = g->k->insert_segment(g->dt, u, v, tag);
        nof_idx n = 0;
        g->k->segment_chain(g->dt, &n);
        if (rc == NOF_ENOMEM)
            return g->h->fail(g->st, rc, "2d-reconnect: out of memory recovering an edge");
        if (rc || n != 2) {
            unlock_chain(g, tag);
            g->fig->lost++;
            return 0;
        }
        g->fig->locked_swapped++;
    } else {
        g->fig->lost++;
        return 0;
    }
    if (RESERVE(g->e, g->necap, g->ne + 1))
        return NOF_ENOMEM;
    const rc_edge *b1 = &g->e[bi], *b2 = &g->e[bi2];
    rc_edge *x = &g->e[g->ne++];
    x->a = u;
    x->b = v;
    x->level = b1->level + 1;
    x->region = b1->region;
    x->ridx = b1->ridx;
    x->hloc = 0.5 * (b1->hloc + b2->hloc);
    x->factor = 0.5 * (b1->factor + b2->factor);
    x->maxlevel = b1->maxlevel < b2->maxlevel ? b1->maxlevel : b2->maxlevel;
    x->prev = x->next = -1;
    x->active = 1;
    *made = 1;
    return 0;
}

/* Inserts the points of the top chain top[0..n-1] (image roots) in order and makes the
 * front edges between them. */
static int build_chain(rg *g, const int32_t *top, int n, int32_t bi, int32_t bi2,
                       int32_t layer)
{
    for (int i = 0; i + 1 < n; i++) {
        int rc = insert_image(g, top[i], layer);
        if (!rc)
            rc = insert_image(g, top[i + 1], layer);
        if (rc)
            return rc;
        const rc_img *a = &g->img[top[i]], *b = &g->img[top[i + 1]];
        if (a->status != IMG_IN || b->status != IMG_IN || a->vertex == b->vertex)
            continue;
        int made;
        rc = make_front_edge(g, a->vertex, b->vertex, bi, bi2, &made);
        if (rc)
            return rc;
    }
    return 0;
}

/* ---------------------------------------------------------------- the initial front */

typedef struct dir_edge {
    nof_idx a, b;
    int32_t idx;
} dir_edge;

static int cmp_dir_edge(const void *x, const void *y)
{
    const dir_edge *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return (p->idx > q->idx) - (p->idx < q->idx);
}

static int init_front(rg *g)
{
    const nof_mesh *m = g->m;
    const nof_host *h = g->h;
    int rc = 0;
    for (nof_idx j = 0; j < g->nb0 && !rc; j++)
        for (int side = 0; side < 2 && !rc; side++) {
            int32_t r = m->bregion[2 * j + side];
            g->grows[2 * j + side] = 0;
            if (r == NOF_NONE || (m->bmarker[j] == NOF_NONE && (m->bflags[j] & NOF_BF_FRONT)))
                continue;
            nof_boundary_sizing *s = &g->bsize[2 * j + side];
            rc = h->sizing_boundary(g->st, m->bmarker[j], m->bregion[2 * j],
                                    m->bregion[2 * j + 1], r, s);
            if (rc)
                return h->fail(g->st, rc, "2d-reconnect: no sizing for boundary entity %d",
                               (int)j);
            g->grows[2 * j + side] = s->grows && s->hloc > 0 && s->factor > 0 && s->maxlevel > 0 &&
                                     region_index(g, r) >= 0;
        }
    nof_idx nl = g->k->locked_edges(g->dt, NULL, NULL, 0);
    nof_idx *ab = malloc((size_t)(2 * nl + 2) * sizeof *ab);
    int32_t *tags = malloc((size_t)(nl + 1) * sizeof *tags);
    dir_edge *de = NULL;
    if (!ab || !tags) {
        rc = NOF_ENOMEM;
        goto done;
    }
    g->k->locked_edges(g->dt, ab, tags, nl);
    for (nof_idx i = 0; i < nl && !rc; i++) {
        int32_t j = tags[i];
        if (j < 0 || j >= g->nb0)
            continue;
        for (int side = 0; side < 2; side++) {
            if (!g->grows[2 * j + side])
                continue;
            if (RESERVE(g->e, g->necap, g->ne + 1)) {
                rc = NOF_ENOMEM;
                break;
            }
            const nof_boundary_sizing *s = &g->bsize[2 * j + side];
            rc_edge *e = &g->e[g->ne++];
            e->a = side == 0 ? ab[2 * i] : ab[2 * i + 1];
            e->b = side == 0 ? ab[2 * i + 1] : ab[2 * i];
            e->level = 0;
            e->region = m->bregion[2 * j + side];
            e->ridx = region_index(g, e->region);
            e->hloc = s->hloc;
            e->factor = s->factor;
            e->maxlevel = s->maxlevel;
            e->prev = e->next = -1;
            e->active = 1;
        }
    }
    if (rc)
        goto done;
    g->fig->front_edges0 = g->ne;
    for (int32_t j = 0; j < 2 * g->nb0; j++)
        if (g->grows[j] && g->bsize[j].subdivide > 0) {
            h->log(g->st, NOF_LOG_WARN, "2d-reconnect: subdivide (anisotropy enhancement) is "
                   "not implemented in this flow; the layers are grown as given");
            break;
        }
    /* link along each region's boundary: the next locked edge around the head */
    de = malloc((size_t)(g->ne + 1) * sizeof *de);
    if (!de) {
        rc = NOF_ENOMEM;
        goto done;
    }
    for (int32_t i = 0; i < g->ne; i++) {
        de[i].a = g->e[i].a;
        de[i].b = g->e[i].b;
        de[i].idx = i;
    }
    if (g->ne > 0)
        qsort(de, (size_t)g->ne, sizeof *de, cmp_dir_edge);
    for (int32_t i = 0; i < g->ne; i++) {
        rc_edge *e = &g->e[i];
        nof_idx he = g->k->find_edge(g->dt, e->a, e->b);
        nof_idx nx = he == NOF_NONE ? NOF_NONE : next_locked(g, he);
        if (nx == NOF_NONE)
            continue;
        dir_edge key = {he_from(g, nx), he_to(g, nx), -1};
        int32_t lo = 0, hi = g->ne;
        while (lo < hi) {
            int32_t mid = (lo + hi) / 2;
            if (cmp_dir_edge(&de[mid], &key) < 0)
                lo = mid + 1;
            else
                hi = mid;
        }
        for (int32_t q = lo; q < g->ne && de[q].a == key.a && de[q].b == key.b; q++) {
            rc_edge *f = &g->e[de[q].idx];
            if (f->region == e->region && de[q].idx != i && f->prev < 0) {
                e->next = de[q].idx;
                f->prev = i;
                break;
            }
        }
    }
done:
    free(ab);
    free(tags);
    free(de);
    return rc;
}

/* ---------------------------------------------------------------- one layer */

static int reserve_scratch(rg *g)
{
    if (g->ne <= g->scap)
        return 0;
    int32_t cap = g->ne * 2;
    int32_t **arr[5] = {&g->ia, &g->ib, &g->pent, &g->corner, &g->act};
    for (int i = 0; i < 5; i++) {
        int32_t *q = realloc(*arr[i], (size_t)cap * sizeof *q);
        if (!q)
            return NOF_ENOMEM;
        *arr[i] = q;
    }
    double *eh = realloc(g->eh, (size_t)cap * sizeof *eh);
    if (!eh)
        return NOF_ENOMEM;
    g->eh = eh;
    g->scap = cap;
    return 0;
}

/* interior angle of the front o->p->q at p, on the region side, in (0, 2 pi) */
static double interior_angle(const double *o, const double *p, const double *q)
{
    double d1[2] = {p[0] - o[0], p[1] - o[1]}, d2[2] = {q[0] - p[0], q[1] - p[1]};
    return M_PI - atan2(d1[0] * d2[1] - d1[1] * d2[0], d1[0] * d2[0] + d1[1] * d2[1]);
}

/* The top chain from image root A to B with extra points where it is longer than the
 * region's maxedgelength; 0 when it would need more than MAXTOP points. */
static int top_chain(rg *g, int32_t A, int32_t B, double maxedge, int32_t *top, int *n)
{
    const double *a = g->img[A].x, *b = g->img[B].x;
    double len = hypot(b[0] - a[0], b[1] - a[1]);
    int pieces = len > maxedge ? (int)ceil(len / maxedge) : 1;
    if (pieces + 1 > MAXTOP)
        return 0;
    top[0] = A;
    double pa[2] = {a[0], a[1]}, pb[2] = {b[0], b[1]};
    nof_idx oa = g->img[A].origin, ob = g->img[B].origin;
    int32_t region = g->img[A].region;
    double h = 0.5 * (g->img[A].h + g->img[B].h);
    for (int i = 1; i < pieces; i++) {
        double t = (double)i / pieces;
        double x[2] = {pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])};
        if (new_img(g, x, t < 0.5 ? oa : ob, region, h, &top[i]))
            return -1;
        g->img[top[i]].base[0] = t < 0.5 ? ob : oa;
    }
    if (pieces > 1)
        g->fig->split_edges++;
    top[pieces] = B;
    *n = pieces + 1;
    return 1;
}

/* Grows one layer on every active front edge; *grown = new front edges. */
static int grow_layer(rg *g, int32_t *grown)
{
    int rc = reserve_scratch(g);
    if (rc)
        return rc;
    int32_t nact = 0, layer = -1;
    for (int32_t i = 0; i < g->ne; i++) {
        rc_edge *e = &g->e[i];
        if (!e->active)
            continue;
        if (e->level >= e->maxlevel) {
            e->active = 0;
            continue;
        }
        g->act[nact++] = i;
        g->eh[i] = e->hloc * pow(e->factor, e->level);
        g->ia[i] = g->ib[i] = -1;
        g->pent[i] = PENT_NONE;
        g->corner[i] = CORNER_NONE;
        layer = e->level + 1;
    }
    *grown = 0;
    if (nact == 0)
        return 0;
    g->nimg = 0;

    /* 1. node creation */
    for (int32_t q = 0; q < nact; q++) {
        int32_t ei = g->act[q];
        const rc_edge *e = &g->e[ei];
        int32_t f = e->prev;
        if (f >= 0 && g->e[f].active && g->e[f].level >= g->e[f].maxlevel)
            f = -1;
        if (f >= 0 && g->e[f].active) {
            const rc_edge *fe = &g->e[f];
            double img[3][2];
            int first = fe->level == 0 && e->level == 0;
            int n = noffset2d_node_images(g->pr, vxy(g, fe->a), vxy(g, e->a), vxy(g, e->b),
                                          g->eh[f], g->eh[ei], first, img);
            int32_t k0, kn, kmid;
            if (new_img(g, img[0], e->a, e->region, 0.5 * (g->eh[f] + g->eh[ei]), &k0))
                return NOF_ENOMEM;
            g->ib[f] = g->ia[ei] = k0;
            g->img[k0].base[0] = fe->a;
            g->img[k0].base[1] = e->b;
            if (n >= 2) {
                if (new_img(g, img[n - 1], e->a, e->region, g->eh[ei], &kn))
                    return NOF_ENOMEM;
                g->ia[ei] = kn;
                g->img[kn].base[0] = fe->a;
                g->img[kn].base[1] = e->b;
                g->corner[ei] = CORNER_PLAIN;
                if (n == 3) {
                    if (new_img(g, img[1], e->a, e->region, 0.5 * (g->eh[f] + g->eh[ei]), &kmid))
                        return NOF_ENOMEM;
                    g->img[kmid].base[0] = fe->a;
                    g->img[kmid].base[1] = e->b;
                    g->corner[ei] = kmid;
                }
            }
        } else if ((rc = chain_end_image(g, ei, 1, &g->ia[ei]))) {
            return rc;
        }
        int32_t nx = e->next;
        if (nx < 0 || !g->e[nx].active || g->e[nx].level >= g->e[nx].maxlevel)
            if ((rc = chain_end_image(g, ei, 0, &g->ib[ei])))
                return rc;
    }

    /* 2a. twisted and predicted-twisted quadrilaterals collapse to triangles */
    for (int round = 0; round < nact; round++) {
        int changed = 0;
        for (int32_t q = 0; q < nact; q++) {
            int32_t ei = g->act[q];
            const rc_edge *e = &g->e[ei];
            int32_t A = find(g, g->ia[ei]), B = find(g, g->ib[ei]);
            if (A == B || g->pent[ei] == PENT_KILLED)
                continue;
            const double *p = vxy(g, e->a), *qq = vxy(g, e->b), *a = g->img[A].x,
                         *b = g->img[B].x;
            int twist = noffset2d_quad_twist(g->pr, p, qq, a, b, e->factor,
                                             e->level + 2 <= e->maxlevel);
            int convex = twist != NOFFSET2D_TWISTED, predicted = twist == NOFFSET2D_TWIST_NEXT;
            if (!convex || predicted) {
                if (pinned(g, A) || pinned(g, B)) {
                    /* a point on a wall stays there: a twist stops the edge */
                    if (!convex)
                        g->pent[ei] = PENT_KILLED;
                    continue;
                }
                unite(g, A, B);
                g->fig->collapses++;
                changed = 1;
            }
        }
        if (!changed)
            break;
    }

    /* 2b. 2D-Terminateline (Fig. 3.5): the mesh line at P ends, L' and R' are joined */
    for (int32_t q = 0; q < nact; q++) {
        int32_t ei = g->act[q];
        const rc_edge *e = &g->e[ei];
        int32_t f = e->prev;
        if (f < 0 || !g->e[f].active || g->ia[f] < 0 || g->corner[ei] != CORNER_NONE)
            continue;
        const rc_edge *fe = &g->e[f];
        int32_t tl = g->termline[e->ridx];
        if (fe->level < tl || e->level < tl)
            continue;
        if (g->pent[f] != PENT_NONE || g->pent[ei] != PENT_NONE)
            continue;
        int32_t Lp = find(g, g->ia[f]), Pp = find(g, g->ib[f]), Pp2 = find(g, g->ia[ei]),
                Rp = find(g, g->ib[ei]);
        if (Pp != Pp2 || Lp == Pp || Rp == Pp || Lp == Rp || g->img[Pp].count != 1)
            continue;
        const double *L = vxy(g, fe->a), *P = vxy(g, e->a), *R = vxy(g, e->b);
        const double *lp = g->img[Lp].x, *rp = g->img[Rp].x;
        if (!(g->pr->in_diametral(2, lp, rp, P) < 0)) /* angle L'PR' < pi/2 */
            continue;
        if (!(interior_angle(L, P, R) > 0.75 * M_PI))
            continue;
        if (hypot(rp[0] - lp[0], rp[1] - lp[1]) > g->maxedge[e->ridx])
            continue;
        g->pent[f] = ei;
        g->pent[ei] = PENT_ABSORBED;
        g->fig->terminated++;
    }

    /* 3. insertion in front order, each new front edge locked once it exists */
    int32_t ne_before = g->ne;
    nof_idx np_before = g->m->np;
    for (int32_t q = 0; q < nact; q++) {
        int32_t ei = g->act[q];
        if (g->corner[ei] != CORNER_NONE) {
            /* the corner's top: image for the previous edge (-> the middle one) -> image
             * for this one */
            int32_t f = g->e[ei].prev;
            int32_t top[3], n = 0;
            top[n++] = find(g, g->ib[f]);
            if (g->corner[ei] >= 0)
                top[n++] = find(g, g->corner[ei]);
            top[n++] = find(g, g->ia[ei]);
            if (top[0] != top[n - 1] && (rc = build_chain(g, top, n, f, ei, layer)))
                return rc;
        }
        if (g->pent[ei] == PENT_ABSORBED || g->pent[ei] == PENT_KILLED)
            continue;
        int32_t e2 = g->pent[ei] >= 0 ? g->pent[ei] : ei;
        int32_t A = find(g, g->ia[ei]), B = find(g, g->ib[e2]);
        if (A == B)
            continue; /* collapsed: a triangle, no front edge above it */
        const double *a = g->img[A].x, *b = g->img[B].x;
        if (g->eh[ei] >= g->opt->isotropy * hypot(b[0] - a[0], b[1] - a[1])) {
            g->fig->isotropic++;
            continue;
        }
        int32_t top[MAXTOP];
        int n = 0;
        int ok = top_chain(g, A, B, g->maxedge[g->e[ei].ridx], top, &n);
        if (ok < 0)
            return NOF_ENOMEM;
        if (ok && (rc = build_chain(g, top, n, ei, e2, layer)))
            return rc;
    }
    for (int32_t q = 0; q < nact; q++)
        g->e[g->act[q]].active = 0;
    *grown = g->ne - ne_before;

    /* link the new edges through their shared new points */
    int32_t nnew = g->m->np - np_before;
    if (nnew > 0 && *grown > 0) {
        if (RESERVE(g->start_of, g->start_cap, nnew))
            return NOF_ENOMEM;
        for (int32_t i = 0; i < nnew; i++)
            g->start_of[i] = -1;
        for (int32_t i = ne_before; i < g->ne; i++)
            if (g->e[i].a >= np_before && g->start_of[g->e[i].a - np_before] < 0)
                g->start_of[g->e[i].a - np_before] = i;
        for (int32_t i = ne_before; i < g->ne; i++) {
            if (g->e[i].b < np_before)
                continue;
            int32_t nx = g->start_of[g->e[i].b - np_before];
            if (nx >= 0 && nx != i && g->e[nx].prev < 0) {
                g->e[i].next = nx;
                g->e[nx].prev = i;
            }
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- driver */

static void rc_free(rg *g)
{
    if (g->dt)
        g->k->destroy(g->dt);
    g->k->cavity_free(&g->cav);
    free(g->grows);
    free(g->bsize);
    free(g->maxedge);
    free(g->termline);
    free(g->e);
    free(g->img);
    free(g->ia);
    free(g->ib);
    free(g->pent);
    free(g->corner);
    free(g->act);
    free(g->eh);
    free(g->start_of);
}

static int grow_all(rg *g)
{
    const nof_host *h = g->h;
    nof_mesh *m = g->m;
    int rc = cdt2d_build(h, g->st, m, &g->dt);
    if (rc)
        return rc;
    g->nb0 = m->nb;
    g->nreg = m->nregions;
    g->grows = calloc((size_t)(2 * m->nb + 2), 1);
    g->bsize = calloc((size_t)(2 * m->nb + 2), sizeof *g->bsize);
    g->maxedge = calloc((size_t)(m->nregions + 1), sizeof *g->maxedge);
    g->termline = calloc((size_t)(m->nregions + 1), sizeof *g->termline);
    if (!g->grows || !g->bsize || !g->maxedge || !g->termline)
        return NOF_ENOMEM;
    for (int32_t r = 0; r < m->nregions; r++) {
        nof_region_sizing rs;
        rc = h->sizing_region(g->st, m->regions[r].id, &rs);
        if (rc)
            return h->fail(g->st, rc, "2d-reconnect: no sizing for region %s",
                           m->regions[r].name);
        g->maxedge[r] = rs.maxedgelength > 0 ? rs.maxedgelength : HUGE_VAL;
        g->termline[r] = rs.terminateline;
    }
    rc = init_front(g);
    for (int32_t layers = 0; !rc; layers++) {
        int32_t grown = 0;
        rc = grow_layer(g, &grown);
        if (rc || grown == 0)
            break;
        h->log(g->st, NOF_LOG_DEBUG, "2d-reconnect: layer %d: %d front edges", (int)(layers + 1),
               (int)grown);
    }
    return rc;
}

static int publish(rg *g)
{
    nof_mesh *m = g->m;
    nof_idx nb_before = m->nb;
    (void)nb_before;
    /* the locked edges become the boundary entities: the geometry's (split where a chain
     * end slid along a wall) and the front edges, which are pure constraints; all of them
     * are locked, as they were in the triangulation */
    int rc = g->k->export_mesh(g->dt, m, NOF_DT2_EXPORT_BOUNDARY);
    if (rc)
        return g->h->fail(g->st, rc, "2d-reconnect: %s", g->k->error(g->dt));
    for (nof_idx j = 0; j < m->nb; j++) {
        m->bflags[j] |= NOF_BF_LOCKED; /* every entity is a constraint of the triangulation */
        if (m->bmarker[j] == NOF_NONE && !(m->bflags[j] & NOF_BF_GEOMETRY))
            m->bflags[j] |= NOF_BF_FRONT;
    }
    return 0;
}

int reconnect2d_grow(const nof_host *h, nof_stage *st, nof_mesh *m,
                     const reconnect2d_options *opt, reconnect2d_figures *fig)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-reconnect: needs a 2D mesh, got dimension %d",
                       (int)m->dim);
    if (m->ncell > 0)
        return h->fail(st, NOF_EINVAL, "2d-reconnect: the mesh already has layers (cells); run "
                       "it on the boundary grid or after 2d-cdt");
    if (!h->dt2)
        return h->fail(st, NOF_EUNSUP, "2d-reconnect: the host offers no 2D Delaunay kernel");
    rg g;
    memset(&g, 0, sizeof g);
    memset(fig, 0, sizeof *fig);
    g.h = h;
    g.st = st;
    g.m = m;
    g.k = h->dt2;
    g.pr = h->pred;
    g.opt = opt;
    g.fig = fig;
    int rc = grow_all(&g);
    if (!rc)
        rc = publish(&g);
    rc_free(&g);
    if (rc == NOF_ENOMEM)
        return h->fail(st, rc, "2d-reconnect: out of memory");
    return rc;
}
