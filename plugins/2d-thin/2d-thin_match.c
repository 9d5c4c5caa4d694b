/* Algorithm 3.2 for one thinlayer block (see 2d-thin.c for the overview).
 *
 * Vocabulary: the SOURCE face is A|B (its grid is kept), the TARGET face is B|C (its grid
 * is replaced by the images of the source grid where B is thin).  The target is split
 * into chains: maximal paths of target edges through vertices where exactly two target
 * edges meet, parametrised by arc length s.  Every source point P gets its image: the
 * closest point Q of the target (the foot of the perpendicular; for faces parallel within
 * `angle` this is the mirror image at the medial axis).  A source edge PR whose two
 * images lie on the same chain, in the same order and at a comparable spacing, COVERS
 * the chain between them: old target points strictly inside are replaced by the images,
 * unless they must stay. */
#include "2d-thin_match.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../2d-boundary/2d-boundary_grid.h"
#include "2d-thin_index.h"

void thin_totals_add(thin_totals *t, const thin_block_result *r)
{
    t->matched += r->matched;
    t->removed += r->removed;
    t->partnered += r->partnered;
    t->approximate += r->approximate;
    if (r->max_deviation > t->max_deviation)
        t->max_deviation = r->max_deviation;
    if (r->max_stretch > t->max_stretch)
        t->max_stretch = r->max_stretch;
}

double thin_closest_on_segment(const double *a, const double *b, const double *p, double q[2])
{
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double u = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
    if (!(u > 0)) {
        q[0] = a[0];
        q[1] = a[1];
        return 0;
    }
    if (!(u < 1)) {
        q[0] = b[0];
        q[1] = b[1];
        return 1;
    }
    q[0] = a[0] + u * dx;
    q[1] = a[1] + u * dy;
    return u;
}

static double dist2d(const double *a, const double *b) { return hypot(b[0] - a[0], b[1] - a[1]); }

/* ---- the work state of one block ---- */

/* An image close to a target point that stays is made to coincide with it: */
enum {
    MOVE_NONE = 0,   /* the two coincide (or are accepted as approximate partners) */
    MOVE_SOURCE = 1, /* the source point is re-placed onto the foot of the target point */
    MOVE_TARGET = 2  /* the (non-input) target point is re-placed onto the image */
};

typedef struct image {
    double s;        /* arc-length parameter on the chain */
    double q[2];     /* the image point */
    double d;        /* local thickness |PQ| */
    nof_idx src;     /* source point */
    int32_t chain;
    int32_t edge;    /* chain edge holding q */
    nof_idx at;      /* chain vertex position the image coincides with, or NOF_NONE */
    int move;        /* MOVE_*: how the image came to sit on vertex `at` */
    int no_snap;     /* sitting on a close vertex made a new edge too long: do not */
    double move_to[2];
} image;

typedef struct block {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    const nof_thinlayer *tl;
    int32_t ra, rb, rc;
    double sin_angle;
    boundary_grid g;
    /* target chains: chain c has edges cedge[coff[c] .. coff[c+1]-1 - c ... ] stored as
     * vertices cvert[voff[c] .. voff[c+1]-1] (n + 1 of them for n edges; closed chains
     * repeat the first vertex last), parameters cpar[] alongside, entities cent[] (one per
     * edge, at the index of the edge's first vertex) */
    int32_t nchains;
    nof_idx *voff;
    nof_idx *cvert;
    double *cpar;
    nof_idx *cent;
    unsigned char *closed;
    nof_idx *ent_k;      /* per entity: its slot k in cvert/cent when a target edge, else -1 */
    int32_t *k_chain;    /* per slot k: its chain */
    thin_edge_index ix;  /* all entities, for the local queries of image_of */
    /* per point: source image index or NOF_NONE */
    nof_idx *img_of;
    image *img;
    nof_idx nimg;
} block;

static int block_nomem(block *b) { return b->h->fail(b->st, NOF_ENOMEM, "2d-thin: out of memory"); }

static int is_pair(const nof_mesh *m, nof_idx j, int32_t x, int32_t y)
{
    const int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
    return (l == x && r == y) || (l == y && r == x);
}

static int is_source(const block *b, nof_idx j) { return is_pair(b->m, j, b->ra, b->rb); }
static int is_target(const block *b, nof_idx j) { return is_pair(b->m, j, b->rb, b->rc); }

static int32_t target_degree(const block *b, nof_idx v)
{
    int32_t n = 0;
    for (int32_t i = 0; i < b->g.ninc[v]; i++)
        n += is_target(b, b->g.inc[v][i]);
    return n;
}

static void free_chains(block *b)
{
    free(b->ent_k);
    free(b->k_chain);
    b->ent_k = NULL;
    b->k_chain = NULL;
    free(b->voff);
    free(b->cvert);
    free(b->cpar);
    free(b->cent);
    free(b->closed);
    b->voff = b->cvert = b->cent = NULL;
    b->cpar = NULL;
    b->closed = NULL;
    b->nchains = 0;
}

/* Walks the target edges into chains. */
static int build_chains(block *b)
{
    const nof_mesh *m = b->m;
    free_chains(b);
    nof_idx nt = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        nt += is_target(b, j);
    /* at most nt chains, at most 2 nt vertex slots */
    b->voff = malloc((size_t)(nt + 2) * sizeof *b->voff);
    b->cvert = malloc((size_t)(2 * nt + 2) * sizeof *b->cvert);
    b->cpar = malloc((size_t)(2 * nt + 2) * sizeof *b->cpar);
    b->cent = malloc((size_t)(2 * nt + 2) * sizeof *b->cent);
    b->closed = malloc((size_t)(nt + 2));
    unsigned char *used = calloc((size_t)m->nb + 1, 1);
    if (!b->voff || !b->cvert || !b->cpar || !b->cent || !b->closed || !used) {
        free(used);
        return block_nomem(b);
    }
    nof_idx nv = 0;
    b->voff[0] = 0;
    /* pass 0: chains starting at vertices where the target does not simply continue;
     * pass 1: the remaining closed loops */
    for (int pass = 0; pass < 2; pass++)
        for (nof_idx j0 = 0; j0 < m->nb; j0++) {
            if (used[j0] || !is_target(b, j0))
                continue;
            nof_idx start = NOF_NONE;
            if (pass == 0) {
                for (int k = 0; k < 2 && start == NOF_NONE; k++)
                    if (target_degree(b, m->bverts[2 * j0 + k]) != 2)
                        start = m->bverts[2 * j0 + k];
                if (start == NOF_NONE)
                    continue;
            } else {
                start = m->bverts[2 * j0];
            }
            nof_idx v = start, j = j0;
            b->cvert[nv] = v;
            b->cpar[nv] = 0;
            for (;;) {
                used[j] = 1;
                const nof_idx w = boundary_grid_other(m, j, v);
                b->cent[nv] = j;
                nv++;
                b->cvert[nv] = w;
                b->cpar[nv] = b->cpar[nv - 1] + dist2d(m->xyz + 2 * v, m->xyz + 2 * w);
                v = w;
                if (v == start || target_degree(b, v) != 2)
                    break;
                nof_idx nj = NOF_NONE;
                for (int32_t i = 0; i < b->g.ninc[v] && nj == NOF_NONE; i++) {
                    const nof_idx f = b->g.inc[v][i];
                    if (f != j && is_target(b, f) && !used[f])
                        nj = f;
                }
                if (nj == NOF_NONE)
                    break;
                j = nj;
            }
            b->cent[nv] = NOF_NONE;
            b->closed[b->nchains] = b->cvert[nv] == start && nv > b->voff[b->nchains];
            nv++;
            b->voff[++b->nchains] = nv;
        }
    free(used);
    /* slot lookups for the spatial queries */
    b->ent_k = malloc((size_t)(m->nb + 1) * sizeof *b->ent_k);
    b->k_chain = malloc((size_t)(nv + 1) * sizeof *b->k_chain);
    if (!b->ent_k || !b->k_chain)
        return block_nomem(b);
    for (nof_idx j = 0; j < m->nb; j++)
        b->ent_k[j] = NOF_NONE;
    for (int32_t c = 0; c < b->nchains; c++)
        for (nof_idx k = b->voff[c]; k < b->voff[c + 1]; k++) {
            b->k_chain[k] = c;
            if (b->cent[k] != NOF_NONE)
                b->ent_k[b->cent[k]] = k;
        }
    return 0;
}

static double chain_length(const block *b, int32_t c) { return b->cpar[b->voff[c + 1] - 1]; }
static nof_idx chain_edges(const block *b, int32_t c) { return b->voff[c + 1] - b->voff[c] - 1; }

/* Unit direction of chain edge e of chain c, in chain order. */
static void chain_tangent(const block *b, int32_t c, nof_idx e, double t[2])
{
    const double *p = b->m->xyz + 2 * b->cvert[b->voff[c] + e],
                 *q = b->m->xyz + 2 * b->cvert[b->voff[c] + e + 1];
    const double l = dist2d(p, q);
    t[0] = (q[0] - p[0]) / l;
    t[1] = (q[1] - p[1]) / l;
}

static int parallel_enough(const block *b, const double *ts, const double *tt)
{
    return fabs(ts[0] * tt[1] - ts[1] * tt[0]) <= b->sin_angle;
}

/* Does the open segment pq cross a boundary edge other than those in `skip`? (exact
 * orientation signs of the floating end points) */
static int crosses_boundary(block *b, const double *p, const double *q, const nof_idx *skip,
                            int nskip, int *crosses)
{
    const nof_mesh *m = b->m;
    const nof_predicates *pr = b->h->pred;
    const double lo[2] = {fmin(p[0], q[0]), fmin(p[1], q[1])}, hi[2] = {fmax(p[0], q[0]), fmax(p[1], q[1])};
    *crosses = 0;
    if (thin_index_query(&b->ix, m, lo, hi))
        return block_nomem(b);
    for (size_t f = 0; f < b->ix.nfound; f++) {
        const nof_idx j = b->ix.found[f];
        int skipped = 0;
        for (int k = 0; k < nskip; k++)
            skipped |= skip[k] == j;
        if (skipped)
            continue;
        const double *a = m->xyz + 2 * m->bverts[2 * j], *c = m->xyz + 2 * m->bverts[2 * j + 1];
        if (fmax(a[0], c[0]) < fmin(p[0], q[0]) || fmin(a[0], c[0]) > fmax(p[0], q[0]) ||
            fmax(a[1], c[1]) < fmin(p[1], q[1]) || fmin(a[1], c[1]) > fmax(p[1], q[1]))
            continue;
        const double o1 = pr->orient2d(p, q, a), o2 = pr->orient2d(p, q, c);
        const double o3 = pr->orient2d(a, c, p), o4 = pr->orient2d(a, c, q);
        if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
            *crosses = 1;
            return 0;
        }
    }
    return 0;
}

/* The image of source point p, when B is thin and the faces are parallel there: *found
 * = 1 and *out filled.  0 or an error code. */
static int image_of(block *b, nof_idx p, image *out, int *found)
{
    const nof_mesh *m = b->m;
    const double *xp = m->xyz + 2 * p;
    const double r = b->tl->thickness;
    double best = HUGE_VAL;
    nof_idx best_k = NOF_NONE;
    *found = 0;
    const double lo[2] = {xp[0] - r, xp[1] - r}, hi[2] = {xp[0] + r, xp[1] + r};
    if (thin_index_query(&b->ix, m, lo, hi))
        return block_nomem(b);
    for (size_t f = 0; f < b->ix.nfound; f++) {
        const nof_idx k = b->ent_k[b->ix.found[f]];
        if (k == NOF_NONE)
            continue;
        const int32_t c = b->k_chain[k];
        const nof_idx e = k - b->voff[c];
        {
            const double *xa = m->xyz + 2 * b->cvert[k], *xb = m->xyz + 2 * b->cvert[k + 1];
            if (fmin(xa[0], xb[0]) > xp[0] + r || fmax(xa[0], xb[0]) < xp[0] - r ||
                fmin(xa[1], xb[1]) > xp[1] + r || fmax(xa[1], xb[1]) < xp[1] - r)
                continue;
            double q[2];
            const double u = thin_closest_on_segment(xa, xb, xp, q), d = dist2d(xp, q);
            /* ties: the first slot, as a scan in chain order would find it */
            if (d < best || (d == best && k < best_k)) {
                best_k = k;
                best = d;
                out->q[0] = q[0];
                out->q[1] = q[1];
                out->d = d;
                out->chain = c;
                out->edge = (int32_t)e;
                out->s = b->cpar[k] + u * (b->cpar[k + 1] - b->cpar[k]);
                out->at = u == 0 ? k - b->voff[c] : u == 1 ? k + 1 - b->voff[c] : NOF_NONE;
            }
        }
    }
    if (!(best < b->tl->thickness) || !(best > 0))
        return 0;
    out->src = p;
    out->move = 0;
    out->no_snap = 0;
    /* parallel: every source edge at p against the target edge(s) at q */
    double tt[2][2];
    int ntt = 0;
    const int32_t c = out->chain;
    const nof_idx ne = chain_edges(b, c);
    if (out->at == NOF_NONE) {
        chain_tangent(b, c, out->edge, tt[ntt++]);
    } else {
        const nof_idx pos = out->at;
        if (pos > 0 || b->closed[c])
            chain_tangent(b, c, pos > 0 ? pos - 1 : ne - 1, tt[ntt++]);
        if (pos < ne)
            chain_tangent(b, c, pos, tt[ntt++]);
    }
    nof_idx src_edge = NOF_NONE;
    for (int32_t i = 0; i < b->g.ninc[p]; i++) {
        const nof_idx j = b->g.inc[p][i];
        if (!is_source(b, j))
            continue;
        const nof_idx w = boundary_grid_other(m, j, p);
        const double l = dist2d(xp, m->xyz + 2 * w);
        const double ts[2] = {(m->xyz[2 * w] - xp[0]) / l, (m->xyz[2 * w + 1] - xp[1]) / l};
        for (int k = 0; k < ntt; k++)
            if (!parallel_enough(b, ts, tt[k]))
                return 0;
        if (src_edge == NOF_NONE)
            src_edge = j;
    }
    if (src_edge == NOF_NONE)
        return 0;
    /* pq runs through B: its midpoint lies on B's side of the source edge */
    const double mid[2] = {0.5 * (xp[0] + out->q[0]), 0.5 * (xp[1] + out->q[1])};
    const double o = b->h->pred->orient2d(m->xyz + 2 * m->bverts[2 * src_edge],
                                          m->xyz + 2 * m->bverts[2 * src_edge + 1], mid);
    const int b_left = m->bregion[2 * src_edge] == b->rb;
    if (!(b_left ? o > 0 : o < 0))
        return 0;
    /* and crosses nothing on the way (the edges at p and q touch it) */
    nof_idx skip[8];
    int nskip = 0;
    for (int32_t i = 0; i < b->g.ninc[p] && nskip < 4; i++)
        skip[nskip++] = b->g.inc[p][i];
    const nof_idx k0 = b->voff[c];
    if (out->at == NOF_NONE) {
        /* the edge holding q, and its chain neighbours: q may be a hair off its edge and
         * arbitrarily close to an end of it */
        skip[nskip++] = b->cent[k0 + out->edge];
        if (out->edge > 0 || b->closed[c])
            skip[nskip++] = b->cent[k0 + (out->edge > 0 ? out->edge - 1 : ne - 1)];
        if (out->edge + 1 < ne || b->closed[c])
            skip[nskip++] = b->cent[k0 + (out->edge + 1 < ne ? out->edge + 1 : 0)];
    } else {
        const nof_idx v = b->cvert[k0 + out->at];
        for (int32_t i = 0; i < b->g.ninc[v] && nskip < 8; i++)
            skip[nskip++] = b->g.inc[v][i];
    }
    int crosses;
    int rc = crosses_boundary(b, xp, out->q, skip, nskip, &crosses);
    if (rc == 0 && !crosses)
        *found = 1;
    return rc;
}

static int cmp_image(const void *x, const void *y)
{
    const image *a = x, *c = y;
    if (a->chain != c->chain)
        return a->chain < c->chain ? -1 : 1;
    if (a->s != c->s)
        return a->s < c->s ? -1 : 1;
    return a->src < c->src ? -1 : a->src > c->src;
}

/* Images of every source point, sorted by (chain, s); duplicates at one s dropped. */
static int compute_images(block *b)
{
    const nof_mesh *m = b->m;
    free(b->img);
    free(b->img_of);
    b->img = malloc((size_t)(m->np + 1) * sizeof *b->img);
    b->img_of = malloc((size_t)(m->np + 1) * sizeof *b->img_of);
    if (!b->img || !b->img_of)
        return block_nomem(b);
    b->nimg = 0;
    /* cells about the size of the queries (2 thickness) or of the edges */
    double total = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        total += boundary_grid_length(m, j);
    thin_index_free(&b->ix);
    if (thin_index_build(&b->ix, m, fmax(2 * b->tl->thickness, m->nb ? total / m->nb : 1)))
        return block_nomem(b);
    for (nof_idx p = 0; p < m->np; p++) {
        b->img_of[p] = NOF_NONE;
        int on_source = 0, on_target = 0;
        for (int32_t i = 0; i < b->g.ninc[p]; i++) {
            on_source |= is_source(b, b->g.inc[p][i]);
            on_target |= is_target(b, b->g.inc[p][i]);
        }
        int found = 0;
        if (on_source && !on_target) {
            int rc = image_of(b, p, &b->img[b->nimg], &found);
            if (rc)
                return rc;
        }
        b->nimg += found;
    }
    qsort(b->img, (size_t)b->nimg, sizeof *b->img, cmp_image);
    nof_idx n = 0;
    for (nof_idx i = 0; i < b->nimg; i++) {
        if (n > 0 && b->img[n - 1].chain == b->img[i].chain && b->img[n - 1].s == b->img[i].s) {
            if (b->img[i].d < b->img[n - 1].d)
                b->img[n - 1] = b->img[i];
            continue;
        }
        b->img[n++] = b->img[i];
    }
    b->nimg = n;
    for (nof_idx i = 0; i < n; i++)
        b->img_of[b->img[i].src] = i;
    return 0;
}

/* Does source edge j cover the chain between the images of its end points?  Yields the
 * covered parameter range (lo, lo + len) on the chain (mod its length when closed). */
static int edge_interval(const block *b, nof_idx j, int32_t *chain, double *lo, double *len)
{
    const nof_mesh *m = b->m;
    const nof_idx ip = b->img_of[m->bverts[2 * j]], ir = b->img_of[m->bverts[2 * j + 1]];
    if (ip == NOF_NONE || ir == NOF_NONE || b->img[ip].chain != b->img[ir].chain)
        return 0;
    const int32_t c = b->img[ip].chain;
    double s0 = b->img[ip].s, s1 = b->img[ir].s;
    if (s1 < s0) {
        const double t = s0;
        s0 = s1;
        s1 = t;
    }
    double gap = s1 - s0, start = s0;
    if (b->closed[c] && gap > 0.5 * chain_length(b, c)) {
        gap = chain_length(b, c) - gap;
        start = s1;
    }
    /* images in order at a spacing comparable to the source edge: a real strip */
    const double l = boundary_grid_length(m, j);
    if (!(gap > 0) || gap > 1.5 * l + 2 * b->tl->deviationdist || gap < l / 1.5)
        return 0;
    *chain = c;
    *lo = start;
    *len = gap;
    return 1;
}

/* Splits source edges whose images would be longer than the target's hglob there. */
static int refine_for_target(block *b, long *splits)
{
    nof_mesh *m = b->m;
    const nof_idx nb = m->nb;
    *splits = 0;
    for (nof_idx j = 0; j < nb; j++) {
        int32_t c;
        double lo, len;
        if (!is_source(b, j) || !edge_interval(b, j, &c, &lo, &len))
            continue;
        const nof_idx ip = b->img_of[m->bverts[2 * j]], ir = b->img_of[m->bverts[2 * j + 1]];
        const double cap = fmin(b->g.cap[b->cent[b->voff[c] + b->img[ip].edge]],
                                b->g.cap[b->cent[b->voff[c] + b->img[ir].edge]]);
        const double img_len = dist2d(b->img[ip].q, b->img[ir].q);
        /* an image as long as its source up to rounding is not worth a split */
        if (!(img_len > cap * (1 + 1e-13)))
            continue;
        double k = ceil(img_len / cap);
        while (img_len / k > cap)
            k += 1;
        int rc = boundary_grid_subdivide(&b->g, j, (int32_t)k, NULL);
        if (rc)
            return rc;
        (*splits)++;
    }
    return 0;
}

/* ---- per chain: which old points go, which stay, where the new ones are ---- */

typedef struct entry { /* one point of the new chain */
    double s;
    nof_idx pos;   /* chain vertex position, or NOF_NONE for an image */
    nof_idx img;   /* image index, or NOF_NONE */
} entry;

static int cmp_entry(const void *x, const void *y)
{
    const entry *a = x, *c = y;
    if (a->s != c->s)
        return a->s < c->s ? -1 : 1;
    return (a->pos == NOF_NONE) - (c->pos == NOF_NONE);
}

typedef struct chain_plan {
    nof_idx nv;              /* chain vertex positions 0 .. nv-1 (closed: without repeat) */
    unsigned char *covered;  /* strictly inside a covered range */
    unsigned char *kept;
    double *dloc;            /* local thickness at covered positions */
    nof_idx *cover_edge;     /* a source edge covering it */
    nof_idx *moved_by;       /* image that re-places the vertex (MOVE_TARGET), or NOF_NONE */
    nof_idx i0, i1;          /* images of this chain: b->img[i0 .. i1-1] */
    entry *list;
    nof_idx nlist;
} chain_plan;

static double point_segment_distance(const double *p, const double *a, const double *c)
{
    double q[2];
    thin_closest_on_segment(a, c, p, q);
    return dist2d(p, q);
}

static double deviation_limit(const block *b, double dloc)
{
    return fmin(b->tl->deviationdist, b->tl->deviationportion * dloc);
}

/* Turning angle at chain position pos (interior vertex), radians. */
static double bend_at(const block *b, int32_t c, nof_idx pos, nof_idx ne)
{
    double t0[2], t1[2];
    chain_tangent(b, c, pos > 0 ? pos - 1 : ne - 1, t0);
    chain_tangent(b, c, pos < ne ? pos : 0, t1);
    double dot = t0[0] * t1[0] + t0[1] * t1[1];
    dot = dot > 1 ? 1 : dot < -1 ? -1 : dot;
    return acos(dot);
}

/* The new point list: kept vertices and the images not sitting on one. */
static int make_list(const block *b, chain_plan *cp, int32_t c)
{
    cp->nlist = 0;
    for (nof_idx pos = 0; pos < cp->nv; pos++)
        if (cp->kept[pos])
            cp->list[cp->nlist++] = (entry){b->cpar[b->voff[c] + pos], pos, NOF_NONE};
    for (nof_idx i = cp->i0; i < cp->i1; i++)
        if (b->img[i].at == NOF_NONE)
            cp->list[cp->nlist++] = (entry){b->img[i].s, NOF_NONE, i};
    qsort(cp->list, (size_t)cp->nlist, sizeof *cp->list, cmp_entry);
    return 0;
}

static const double *entry_xy(const block *b, const chain_plan *cp, int32_t c, const entry *e)
{
    if (e->pos == NOF_NONE)
        return b->img[e->img].q;
    if (cp->moved_by[e->pos] != NOF_NONE)
        return b->img[cp->moved_by[e->pos]].q;
    return b->m->xyz + 2 * b->cvert[b->voff[c] + e->pos];
}

/* Distance of the removed chain vertex at pos from the new face: the new edge between
 * its neighbours in the list.  *cursor: list index to start from (positions are visited
 * in increasing s, so the search is linear overall). */
static double removal_deviation(const block *b, const chain_plan *cp, int32_t c, nof_idx pos,
                                nof_idx *cursor)
{
    const double s = b->cpar[b->voff[c] + pos];
    nof_idx hi = *cursor;
    while (hi < cp->nlist && cp->list[hi].s < s)
        hi++;
    *cursor = hi;
    /* before the first or after the last entry: only on closed chains, wrap around */
    const nof_idx lo = (hi == 0 || hi == cp->nlist) ? cp->nlist - 1 : hi - 1;
    if (hi == cp->nlist)
        hi = 0;
    return point_segment_distance(b->m->xyz + 2 * b->cvert[b->voff[c] + pos],
                                  entry_xy(b, cp, c, &cp->list[lo]), entry_xy(b, cp, c, &cp->list[hi]));
}

/* Re-placing source point src onto the foot of target point x: allowed when src is not an
 * input vertex, the foot lies on one of its two source edges strictly away from the far
 * end, and src sits on a straight run (moving it changes nothing beyond rounding). */
static int replace_source(const block *b, nof_idx src, const double *x, double limit,
                          double to[2])
{
    const nof_mesh *m = b->m;
    if (m->pflags[src] & NOF_PF_INPUT)
        return 0;
    if (b->g.ninc[src] != 2)
        return 0;
    const nof_idx e_[2] = {b->g.inc[src][0], b->g.inc[src][1]};
    const nof_idx nb_[2] = {boundary_grid_other(m, e_[0], src), boundary_grid_other(m, e_[1], src)};
    const double *xs = m->xyz + 2 * src, *x0 = m->xyz + 2 * nb_[0], *x1 = m->xyz + 2 * nb_[1];
    if (point_segment_distance(xs, x0, x1) > limit)
        return 0;
    double best = HUGE_VAL;
    for (int k = 0; k < 2; k++) {
        const double *far = k ? x1 : x0;
        double q[2];
        const double u = thin_closest_on_segment(far, xs, x, q);
        if (!(u > 0.05 && u < 1)) /* u = 1: the foot is beyond this edge, not a move */
            continue;
        const double d = dist2d(q, x);
        /* the two source edges must stay within their hglob */
        if (!(dist2d(q, x0) <= b->g.cap[e_[0]] * (1 + 1e-12)) ||
            !(dist2d(q, x1) <= b->g.cap[e_[1]] * (1 + 1e-12)))
            continue;
        if (d < best) {
            best = d;
            to[0] = q[0];
            to[1] = q[1];
        }
    }
    return best < HUGE_VAL;
}

/* hglob of the target between chain parameters s0 and s1: the cap of the old chain edge
 * holding their middle (the shorter way round on a closed chain). */
static double chain_cap_between(const block *b, int32_t c, double s0, double s1)
{
    const nof_idx k0 = b->voff[c], ne = chain_edges(b, c);
    const double L = chain_length(b, c);
    double mid = 0.5 * (s0 + s1);
    if (b->closed[c] && fabs(s1 - s0) > 0.5 * L)
        mid = fmod(mid + 0.5 * L, L);
    nof_idx a = 0, z = ne - 1; /* last edge e with cpar[k0 + e] <= mid */
    while (a < z) {
        const nof_idx e = a + (z - a + 1) / 2;
        if (b->cpar[k0 + e] <= mid)
            a = e;
        else
            z = e - 1;
    }
    return b->g.cap[b->cent[k0 + a]];
}

/* May the target point at chain position pos be re-placed along its own straight run?
 * Not an input vertex, only two edges (both of the target), and straight up to `limit`. */
static int target_movable(const block *b, int32_t c, nof_idx pos, double limit)
{
    const nof_mesh *m = b->m;
    const nof_idx k0 = b->voff[c], ne = chain_edges(b, c), v = b->cvert[k0 + pos];
    if ((m->pflags[v] & NOF_PF_INPUT) || b->g.ninc[v] != 2 || target_degree(b, v) != 2)
        return 0;
    if (!b->closed[c] && (pos == 0 || pos == ne))
        return 0;
    const nof_idx prev = b->cvert[k0 + (pos > 0 ? pos - 1 : ne - 1)], next = b->cvert[k0 + pos + 1];
    return point_segment_distance(m->xyz + 2 * v, m->xyz + 2 * prev, m->xyz + 2 * next) <= limit;
}

/* Decides the plan of chain c; iterates until no removal breaks the deviation limits. */
static void plan_chain(block *b, chain_plan *cp, int32_t c, int move_input)
{
    const nof_mesh *m = b->m;
    const nof_idx k0 = b->voff[c], ne = chain_edges(b, c);
    for (nof_idx pos = 0; pos < cp->nv; pos++) {
        const nof_idx v = b->cvert[k0 + pos];
        int removable = cp->covered[pos] && b->g.ninc[v] == 2 && target_degree(b, v) == 2 &&
                        (pos > 0 || b->closed[c]);
        if (removable && (m->pflags[v] & NOF_PF_INPUT))
            removable = move_input && bend_at(b, c, pos, ne) <= asin(b->sin_angle);
        cp->kept[pos] = !removable;
    }
    for (int changed = 1; changed;) {
        changed = 0;
        /* images onto kept vertices close to them: re-place the source point, else the
         * target point, else (very close) accept the two as approximate partners, so that
         * no sliver edge forces the balancing to refine around it */
        for (nof_idx pos = 0; pos < cp->nv; pos++)
            cp->moved_by[pos] = NOF_NONE;
        for (nof_idx i = cp->i0; i < cp->i1; i++) {
            image *im = &b->img[i];
            im->move = MOVE_NONE;
            nof_idx cand[2] = {im->edge, im->edge + 1};
            if (im->at != NOF_NONE) {
                cand[0] = cand[1] = im->at;
            }
            im->at = NOF_NONE;
            double gap = HUGE_VAL;
            if (i > cp->i0)
                gap = fmin(gap, im->s - b->img[i - 1].s);
            if (i + 1 < cp->i1)
                gap = fmin(gap, b->img[i + 1].s - im->s);
            for (int k = 0; k < 2; k++) {
                nof_idx pos = cand[k];
                if (b->closed[c] && pos == ne)
                    pos = 0;
                if (!cp->kept[pos])
                    continue;
                const double *xv = m->xyz + 2 * b->cvert[k0 + pos];
                const double dv = dist2d(xv, im->q);
                if (dv <= 1e-9 * b->tl->thickness) {
                    im->at = pos;
                    break;
                }
                if (!(dv <= 0.3 * gap) || im->no_snap)
                    continue;
                const double limit = deviation_limit(b, im->d);
                if (replace_source(b, im->src, xv, limit, im->move_to))
                    im->move = MOVE_SOURCE;
                else if (target_movable(b, c, pos, limit))
                    im->move = MOVE_TARGET;
                else if (!(dv <= 0.15 * gap))
                    continue;
                im->at = pos;
                break;
            }
        }
        /* one image per vertex: a later one on the same vertex stays where it is */
        nof_idx last_at = NOF_NONE; /* images are sorted by s: repeats are neighbours */
        for (nof_idx i = cp->i0; i < cp->i1; i++) {
            if (b->img[i].at == NOF_NONE)
                continue;
            if (b->img[i].at == last_at) {
                b->img[i].at = NOF_NONE;
                b->img[i].move = MOVE_NONE;
                continue;
            }
            last_at = b->img[i].at;
            if (b->img[i].move == MOVE_TARGET)
                cp->moved_by[last_at] = i;
        }
        make_list(b, cp, c);
        /* an image sitting on a close vertex (not exactly on it) changes the length of the
         * new edges there: they must stay within the target's hglob */
        for (nof_idx i = 0; i < cp->nlist; i++) {
            const entry *en = &cp->list[i];
            if (en->pos == NOF_NONE)
                continue;
            nof_idx snapped = NOF_NONE;
            for (nof_idx k = cp->i0; k < cp->i1 && snapped == NOF_NONE; k++)
                if (b->img[k].at == en->pos &&
                    dist2d(b->img[k].q, b->m->xyz + 2 * b->cvert[k0 + en->pos]) > 1e-9 * b->tl->thickness)
                    snapped = k;
            if (snapped == NOF_NONE)
                continue;
            for (int side = -1; side <= 1; side += 2) {
                const nof_idx o = (nof_idx)(((int64_t)i + side + cp->nlist) % cp->nlist);
                if (!b->closed[c] && (i + side < 0 || i + side >= cp->nlist))
                    continue;
                const entry *eo = &cp->list[o];
                const double len = dist2d(entry_xy(b, cp, c, en), entry_xy(b, cp, c, eo));
                if (len > chain_cap_between(b, c, en->s, eo->s) * (1 + 1e-12)) {
                    b->img[snapped].no_snap = 1;
                    changed = 1;
                }
            }
        }
        if (changed)
            continue;
        /* removed vertices: distance to the new face */
        nof_idx cursor = 0;
        for (nof_idx pos = 0; pos < cp->nv && cp->nlist >= 2; pos++) {
            if (cp->kept[pos])
                continue;
            const double dev = removal_deviation(b, cp, c, pos, &cursor);
            if (dev > deviation_limit(b, cp->dloc[pos])) {
                cp->kept[pos] = 1;
                changed = 1;
            }
        }
    }
}

static void free_plan(chain_plan *cp)
{
    free(cp->covered);
    free(cp->kept);
    free(cp->dloc);
    free(cp->cover_edge);
    free(cp->moved_by);
    free(cp->list);
}

/* Marks what the covering source edges cover on chain c. */
static int init_plan(block *b, chain_plan *cp, int32_t c)
{
    const nof_mesh *m = b->m;
    memset(cp, 0, sizeof *cp);
    cp->nv = chain_edges(b, c) + (b->closed[c] ? 0 : 1);
    const size_t nv = (size_t)cp->nv + 1;
    cp->covered = calloc(nv, 1);
    cp->kept = calloc(nv, 1);
    cp->dloc = calloc(nv, sizeof *cp->dloc);
    cp->cover_edge = malloc(nv * sizeof *cp->cover_edge);
    cp->moved_by = malloc(nv * sizeof *cp->moved_by);
    if (!cp->covered || !cp->kept || !cp->dloc || !cp->cover_edge || !cp->moved_by)
        return block_nomem(b);
    cp->i0 = 0;
    while (cp->i0 < b->nimg && b->img[cp->i0].chain < c)
        cp->i0++;
    cp->i1 = cp->i0;
    while (cp->i1 < b->nimg && b->img[cp->i1].chain == c)
        cp->i1++;
    cp->list = malloc((nv + (size_t)(cp->i1 - cp->i0) + 1) * sizeof *cp->list);
    if (!cp->list)
        return block_nomem(b);
    const nof_idx k0 = b->voff[c];
    const double L = chain_length(b, c);
    for (nof_idx j = 0; j < m->nb; j++) {
        int32_t cc;
        double lo, len;
        if (!is_source(b, j) || !edge_interval(b, j, &cc, &lo, &len) || cc != c)
            continue;
        const double dl = 0.5 * (b->img[b->img_of[m->bverts[2 * j]]].d +
                                 b->img[b->img_of[m->bverts[2 * j + 1]]].d);
        /* positions with lo < s < lo + len (mod L): binary search for the first */
        for (int wrap = 0; wrap < (b->closed[c] ? 2 : 1); wrap++) {
            const double from = lo - wrap * L, to = lo + len - wrap * L;
            nof_idx a = 0, z = cp->nv;
            while (a < z) {
                const nof_idx mid = a + (z - a) / 2;
                if (b->cpar[k0 + mid] <= from)
                    a = mid + 1;
                else
                    z = mid;
            }
            for (nof_idx pos = a; pos < cp->nv && b->cpar[k0 + pos] < to; pos++) {
                cp->covered[pos] = 1;
                cp->dloc[pos] = dl;
                cp->cover_edge[pos] = j;
            }
        }
    }
    return 0;
}

/* Partners on the source face for kept covered target points without an image. */
static int insert_partners(block *b, chain_plan *plans, long *inserted)
{
    nof_mesh *m = b->m;
    /* gather (source edge, parameter) pairs first: splitting renumbers nothing but adds */
    typedef struct foot { nof_idx j; double u; } foot;
    nof_idx nf = 0, cap = 16;
    foot *f = malloc((size_t)cap * sizeof *f);
    if (!f)
        return block_nomem(b);
    for (int32_t c = 0; c < b->nchains; c++) {
        chain_plan *cp = &plans[c];
        for (nof_idx pos = 0; pos < cp->nv; pos++) {
            if (!cp->covered[pos] || !cp->kept[pos])
                continue;
            int has = 0;
            for (nof_idx i = cp->i0; i < cp->i1 && !has; i++)
                has = b->img[i].at == pos;
            if (has)
                continue;
            const nof_idx j = cp->cover_edge[pos];
            const double *xv = m->xyz + 2 * b->cvert[b->voff[c] + pos];
            double q[2];
            const double u = thin_closest_on_segment(m->xyz + 2 * m->bverts[2 * j],
                                                     m->xyz + 2 * m->bverts[2 * j + 1], xv, q);
            if (!(u > 1e-6 && u < 1 - 1e-6))
                continue;
            if (nf == cap) {
                cap *= 2;
                foot *p = realloc(f, (size_t)cap * sizeof *p);
                if (!p) {
                    free(f);
                    return block_nomem(b);
                }
                f = p;
            }
            f[nf++] = (foot){j, u};
        }
    }
    /* per source edge, all its feet in increasing order in one split */
    int rc = 0;
    for (nof_idx i = 0; i < nf && rc == 0; i++) {
        if (f[i].j == NOF_NONE)
            continue;
        double ts[64];
        int32_t k = 0;
        for (nof_idx l = i; l < nf && k < 63; l++)
            if (f[l].j == f[i].j) {
                ts[k++] = f[l].u;
                if (l != i)
                    f[l].j = NOF_NONE;
            }
        for (int32_t a = 1; a < k; a++) /* insertion sort, then drop repeats */
            for (int32_t z = a; z > 0 && ts[z] < ts[z - 1]; z--) {
                const double t = ts[z];
                ts[z] = ts[z - 1];
                ts[z - 1] = t;
            }
        int32_t n = 0;
        for (int32_t a = 0; a < k; a++)
            if (n == 0 || ts[a] > ts[n - 1])
                ts[n++] = ts[a];
        rc = boundary_grid_split_many(&b->g, f[i].j, n + 1, ts, NULL);
        *inserted += n;
    }
    free(f);
    return rc;
}

/* Compacts points and entities: drops points flagged in dead_pt and entities in dead_ent. */
static int compact(block *b, unsigned char *dead_pt, unsigned char *dead_ent)
{
    nof_mesh *m = b->m;
    nof_idx *map = malloc((size_t)(m->np + 1) * sizeof *map);
    if (!map)
        return block_nomem(b);
    nof_idx n = 0;
    for (nof_idx i = 0; i < m->np; i++) {
        map[i] = dead_pt[i] ? NOF_NONE : n;
        if (!dead_pt[i]) {
            m->xyz[2 * n] = m->xyz[2 * i];
            m->xyz[2 * n + 1] = m->xyz[2 * i + 1];
            m->layer[n] = m->layer[i];
            m->parent[n] = m->parent[i];
            m->pflags[n] = m->pflags[i];
            n++;
        }
    }
    m->np = n;
    for (nof_idx i = 0; i < n; i++)
        if (m->parent[i] != NOF_NONE)
            m->parent[i] = map[m->parent[i]];
    nof_idx e = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        if (dead_ent[j])
            continue;
        m->bverts[2 * e] = map[m->bverts[2 * j]];
        m->bverts[2 * e + 1] = map[m->bverts[2 * j + 1]];
        m->bmarker[e] = m->bmarker[j];
        m->bregion[2 * e] = m->bregion[2 * j];
        m->bregion[2 * e + 1] = m->bregion[2 * j + 1];
        m->bflags[e] = m->bflags[j];
        if (m->bfacet)
            m->bfacet[e] = m->bfacet[j];
        e++;
    }
    m->nb = e;
    free(map);
    return 0;
}

/* Replaces the entities of every chain that changes by its new point list. */
static int rebuild_chains(block *b, chain_plan *plans, thin_block_result *res)
{
    nof_mesh *m = b->m;
    const nof_host *h = b->h;
    /* the dead marks must cover what is added below: size them generously */
    nof_idx add_pts = 0, add_ents = 0;
    for (int32_t c = 0; c < b->nchains; c++)
        add_pts += plans[c].i1 - plans[c].i0, add_ents += plans[c].nlist + 1;
    int rc = h->mesh_reserve(m, m->np + add_pts, m->nb + add_ents, m->ne, m->ncell, m->ncellv);
    if (rc)
        return h->fail(b->st, rc, "2d-thin: cannot grow the mesh");
    unsigned char *dead_pt = calloc((size_t)(m->np + add_pts + 1), 1);
    unsigned char *dead_ent = calloc((size_t)(m->nb + add_ents + 1), 1);
    if (!dead_pt || !dead_ent) {
        free(dead_pt);
        free(dead_ent);
        return block_nomem(b);
    }
    /* re-placed points move first: then every image sitting on a vertex coincides */
    for (int32_t c = 0; c < b->nchains; c++)
        for (nof_idx i = plans[c].i0; i < plans[c].i1; i++) {
            const image *im = &b->img[i];
            if (im->at == NOF_NONE)
                continue;
            const nof_idx v = b->cvert[b->voff[c] + im->at];
            if (im->move == MOVE_SOURCE) {
                /* a partner inserted in an earlier round sits at the foot already */
                res->replaced += dist2d(m->xyz + 2 * im->src, im->move_to) > 1e-9 * b->tl->thickness;
                m->xyz[2 * im->src] = im->move_to[0];
                m->xyz[2 * im->src + 1] = im->move_to[1];
            } else if (im->move == MOVE_TARGET) {
                m->xyz[2 * v] = im->q[0];
                m->xyz[2 * v + 1] = im->q[1];
                res->replaced_target++;
            } else if (dist2d(m->xyz + 2 * v, im->q) > 1e-9 * b->tl->thickness) {
                res->approximate++;
            }
        }
    for (int32_t c = 0; c < b->nchains && rc == 0; c++) {
        chain_plan *cp = &plans[c];
        const nof_idx k0 = b->voff[c], ne = chain_edges(b, c);
        int changes = cp->i1 > cp->i0;
        for (nof_idx pos = 0; pos < cp->nv; pos++)
            changes |= !cp->kept[pos];
        if (!changes || cp->nlist < 2)
            continue;
        make_list(b, cp, c);
        nof_idx cursor = 0;
        for (nof_idx pos = 0; pos < cp->nv; pos++) {
            if (cp->kept[pos])
                continue;
            const nof_idx v = b->cvert[k0 + pos];
            dead_pt[v] = 1;
            res->removed++;
            res->removed_input += (m->pflags[v] & NOF_PF_INPUT) != 0;
            res->max_deviation = fmax(res->max_deviation, removal_deviation(b, cp, c, pos, &cursor));
        }
        for (nof_idx e = 0; e < ne; e++)
            dead_ent[b->cent[k0 + e]] = 1;
        /* mesh indices of the list */
        nof_idx *ids = malloc((size_t)cp->nlist * sizeof *ids);
        if (!ids) {
            rc = block_nomem(b);
            break;
        }
        for (nof_idx i = 0; i < cp->nlist && rc == 0; i++) {
            const entry *en = &cp->list[i];
            if (en->pos != NOF_NONE) {
                ids[i] = b->cvert[k0 + en->pos];
            } else {
                rc = h->mesh_add_point(m, b->img[en->img].q, NOF_LAYER_NONE, NOF_NONE,
                                       NOF_PF_BOUNDARY, &ids[i]);
                if (rc)
                    rc = h->fail(b->st, rc, "2d-thin: cannot add a point");
            }
        }
        const nof_idx nedges = b->closed[c] ? cp->nlist : cp->nlist - 1;
        for (nof_idx i = 0; i < nedges && rc == 0; i++) {
            const nof_idx i2 = (i + 1) % cp->nlist;
            double s0 = cp->list[i].s, s1 = cp->list[i2].s;
            if (i2 == 0)
                s1 += chain_length(b, c);
            double smid = 0.5 * (s0 + s1);
            if (smid >= chain_length(b, c))
                smid -= chain_length(b, c);
            nof_idx e = 0; /* the old chain edge holding the middle of the new edge */
            while (e + 1 < ne && b->cpar[k0 + e + 1] <= smid)
                e++;
            const nof_idx old = b->cent[k0 + e];
            const int forward = m->bverts[2 * old] == b->cvert[k0 + e];
            const nof_idx v[2] = {forward ? ids[i] : ids[i2], forward ? ids[i2] : ids[i]};
            nof_idx added = NOF_NONE;
            rc = h->mesh_add_boundary(m, v, m->bmarker[old], m->bregion[2 * old],
                                      m->bregion[2 * old + 1], m->bflags[old], &added);
            if (rc)
                rc = h->fail(b->st, rc, "2d-thin: cannot add a boundary entity");
            else if (m->bfacet) /* on the input segment of the old edge it replaces */
                m->bfacet[added] = m->bfacet[old];
        }
        free(ids);
    }
    if (rc == 0)
        rc = compact(b, dead_pt, dead_ent);
    free(dead_pt);
    free(dead_ent);
    return rc;
}

int thin_match_block(const nof_host *h, nof_stage *st, nof_mesh *m, const nof_thinlayer *tl,
                     int move_input, int balance, int64_t max_points, thin_block_result *res)
{
    memset(res, 0, sizeof *res);
    res->min_thickness = HUGE_VAL;
    block b = {.h = h, .st = st, .m = m, .tl = tl, .ra = tl->region[0], .rb = tl->region[1],
               .rc = tl->region[2], .sin_angle = sin(tl->angle * (M_PI / 180.0))};
    chain_plan *plans = NULL;
    int rc = boundary_grid_init(&b.g, h, st, m, max_points);
    if (rc == 0)
        rc = boundary_grid_load_hglob(&b.g, "2d-thin");
    nof_idx nsrc = 0, ntgt = 0;
    for (nof_idx j = 0; rc == 0 && j < m->nb; j++)
        nsrc += is_source(&b, j), ntgt += is_target(&b, j);
    if (rc == 0 && (nsrc == 0 || ntgt == 0)) {
        const nof_region_info *ra = h->region_by_id(m, b.ra), *rb = h->region_by_id(m, b.rb),
                              *rc_ = h->region_by_id(m, b.rc);
        rc = h->fail(st, NOF_EINVAL, "2d-thin: thinlayer %s | %s | %s: regions '%s' and '%s' "
                                     "share no interface",
                     ra->name, rb->name, rc_->name, nsrc == 0 ? ra->name : rb->name,
                     nsrc == 0 ? rb->name : rc_->name);
    }
    /* Rounds: images, then (a) split source edges whose images would exceed the target's
     * hglob, or (b) plan the target and insert partners on the source for the points that
     * stay; after either, re-balance and start again, so that the new source points get
     * images of their own (a partner lies at the foot of its target point, so next round
     * it sits on it).  Lengths only shrink; the round limit bounds the rare rest. */
    for (int round = 0; rc == 0; round++) {
        const int last = round == 12;
        if ((rc = build_chains(&b)) || (rc = compute_images(&b)))
            break;
        long splits = 0;
        if (!last && (rc = refine_for_target(&b, &splits)))
            break;
        if (splits > 0) {
            res->refined += splits;
            if (balance)
                rc = boundary_grid_balance(&b.g);
            continue;
        }
        if (!(plans = calloc((size_t)b.nchains + 1, sizeof *plans))) {
            rc = block_nomem(&b);
            break;
        }
        for (int32_t c = 0; rc == 0 && c < b.nchains; c++)
            if ((rc = init_plan(&b, &plans[c], c)) == 0)
                plan_chain(&b, &plans[c], c, move_input);
        long inserted = 0;
        if (rc == 0)
            rc = insert_partners(&b, plans, &inserted);
        res->inserted += inserted;
        if (rc || inserted == 0 || last)
            break;
        for (int32_t c = 0; c < b.nchains; c++)
            free_plan(&plans[c]);
        free(plans);
        plans = NULL;
        if (balance)
            rc = boundary_grid_balance(&b.g);
    }
    /* how much mirroring stretches lengths (curved layers): the re-balancing allows it */
    for (nof_idx j = 0; rc == 0 && j < m->nb; j++) {
        int32_t c;
        double lo, len;
        if (!is_source(&b, j) || !edge_interval(&b, j, &c, &lo, &len))
            continue;
        const double l = boundary_grid_length(m, j);
        const double img = dist2d(b.img[b.img_of[m->bverts[2 * j]]].q, b.img[b.img_of[m->bverts[2 * j + 1]]].q);
        res->max_stretch = fmax(res->max_stretch, fabs(img / l - 1));
    }
    if (rc == 0) {
        res->matched = b.nimg;
        for (nof_idx i = 0; i < b.nimg; i++)
            res->min_thickness = fmin(res->min_thickness, b.img[i].d);
        rc = rebuild_chains(&b, plans, res);
        res->partnered = res->replaced + res->inserted + res->replaced_target + res->approximate;
    }
    for (int32_t c = 0; plans && c < b.nchains; c++)
        free_plan(&plans[c]);
    free(plans);
    free_chains(&b);
    free(b.img);
    free(b.img_of);
    thin_index_free(&b.ix);
    boundary_grid_free(&b.g);
    return rc;
}
