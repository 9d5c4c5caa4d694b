/* 3d-surface (thesis 4.2, minimal 3D-Boundary): a conforming surface mesh of a 3D PLC
 * with graded, local sizes.
 *
 * The reader hands every facet over as triangles of one polygon with the same bfacet id.
 * 1. Facets: the triangles are grouped by bfacet; the PLC edges are the boundary edges of
 *    a facet's triangle set and the edges shared by two or more facets.
 * 2. Every PLC edge is discretised ONCE, by recursive bisection with the size function,
 *    so that every facet at it uses the same points.
 * 3. Per facet: the constrained Delaunay triangulation (host kernel dt2) of its vertices
 *    and edge points in an orthonormal frame of its plane, the PLC sub-segments locked,
 *    the outside removed, then Delaunay refinement by circumcentres (the centroid when
 *    the circumcentre would encroach a sub-segment or leave the facet) of triangles that
 *    are too large, whose equatorial sphere may reach a feature not incident to the facet,
 *    or of poor quality.  Sub-segments are never split: they are shared.
 * 4. The triangles are written back as boundary entities of the facet (marker, regions,
 *    flags, bfacet kept).
 *
 * Size at x on facet F: h(x) = min(c * lfs_F(x), min over facets G of (hglob_G +
 * g * dist(x, G))), lfs_F(x) = distance to the nearest PLC vertex, edge or facet that
 * shares no vertex with F.  On a PLC edge lfs is taken against the features sharing no
 * vertex with the edge (never larger than the facets').  See docs/3d.md.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "surface_strips.h"

enum { P_LFS, P_GRADING, P_QUALITY, P_HGLOB, P_MAXPOINTS };

static const nof_param_decl params[] = {
    [P_LFS] = {"lfs", NOF_PT_REAL, "", .def = 0.65, .min = 0.01, .max = 1e6,
               .doc = "edges at most this times the local feature size (0.65 keeps the "
                      "equatorial spheres of quality triangles clear of non-incident features)"},
    [P_GRADING] = {"grading", NOF_PT_REAL, "", .def = 0.4, .min = 0.01, .max = 1e6,
                   .doc = "size growth per unit distance from a facet with a smaller hglob"},
    [P_QUALITY] = {"quality", NOF_PT_REAL, "", .def = 1.415, .min = 0, .max = 1e6,
                   .doc = "largest circumradius / shortest edge of a triangle where its "
                          "circumcentre may be inserted (0 = off; below sqrt(2) refinement "
                          "may not terminate)"},
    [P_HGLOB] = {"hglob", NOF_PT_BOOL, "", .def = 1,
                 .doc = "no edge longer than the sizing's hglob of its facets"},
    [P_MAXPOINTS] = {"maxpoints", NOF_PT_INT, "", .def = 5000000, .min = 0, .max = 1e9,
                     .doc = "budget of new surface points; the stage fails when it is exhausted"},
};

/* A primitive of the PLC for distance queries: a point, a segment or a triangle. */
typedef struct prim {
    int nv;
    nof_idx v[3];
    double lo[3], hi[3];
} prim;

typedef struct facet {
    int32_t id, marker, left, right; /* bfacet and the reference entity's data */
    uint32_t flags;
    nof_idx *tri;  /* input triangles, 3 per */
    nof_idx ntri;
    nof_idx ref;   /* the input triangle of largest area: frame and orientation */
    nof_idx *vert; /* its PLC vertices, ascending */
    nof_idx nvert;
    nof_idx prim0, nprim; /* its triangles in the primitive table */
    nof_idx *lfs;  /* primitives sharing no vertex with the facet, nearest first */
    double *lfs_lb;/* their distances to the facet's bounding box (lower bounds) */
    nof_idx nlfs;
    int32_t sizing_side[2]; /* regions on the two sides, for the sizing only */
    double hglob;
    double lo[3], hi[3];
    /* an extruded facet meshed as exact strips (surface_strips.h): its shape, its number of
     * strips m (shared by the facets of one shape), their width and the spacing along the
     * lines */
    int strip;
    nof3d_strip_shape shape;
    nof_idx strip_m;
    double strip_w, strip_s;
} facet;

/* An incidence of a PLC edge and a facet. */
typedef struct incidence {
    nof_idx edge, facet;
    nof_idx third; /* the facet triangle's third vertex when the edge bounds the facet,
                    * NOF_NONE when the facet lies on both sides */
} incidence;

typedef struct plc_edge {
    nof_idx a, b;     /* mesh ids, a < b */
    nof_idx off, n;   /* its interior points: pts[off .. off+n-1], from a to b */
} plc_edge;

typedef struct surf {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    double c, g, quality;
    int64_t budget, added;
    facet *f;
    nof_idx nf;
    prim *pr;
    nof_idx npr;
    plc_edge *e;
    nof_idx ne;
    incidence *inc;
    nof_idx ninc;
    struct wedge *wedges; /* acute wedges at strip facets, in edge order (acute_wedges) */
    nof_idx nwedges;
    nof_idx *pts;
    nof_idx npts, pts_cap;
    double edge_cap; /* largest spacing of the edge being discretised (strip lines) */
    uint8_t *mark; /* per mesh point (np0), scratch */
    nof_idx np0;
} surf;

typedef struct frame {
    int axis;        /* 0..2: the facet is exactly perpendicular to this axis; -1: general */
    double o[3], u[3], v[3];
} frame;

/* ---- small geometry ---- */

static const double *X(const surf *s, nof_idx i) { return s->m->xyz + 3 * (size_t)i; }

static void sub3(const double *a, const double *b, double *r)
{
    for (int k = 0; k < 3; k++)
        r[k] = a[k] - b[k];
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *r)
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}
static double dist3(const double *a, const double *b)
{
    double d[3];
    sub3(a, b, d);
    return sqrt(dot3(d, d));
}

static double dist_segment(const double *x, const double *a, const double *b)
{
    double ab[3], ax[3];
    sub3(b, a, ab);
    sub3(x, a, ax);
    double l = dot3(ab, ab), t = l > 0 ? dot3(ax, ab) / l : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double p[3] = {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
    return dist3(x, p);
}

/* Distance from x to triangle abc (closest point by Voronoi regions, Ericson 5.1.5). */
static double dist_triangle(const double *x, const double *a, const double *b, const double *c)
{
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(x, a, ap);
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return dist3(x, a);
    sub3(x, b, bp);
    double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return dist3(x, b);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return dist_segment(x, a, b);
    sub3(x, c, cp);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return dist3(x, c);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return dist_segment(x, a, c);
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return dist_segment(x, b, c);
    double den = va + vb + vc;
    if (!(den > 0))
        return fmin(dist_segment(x, a, b), fmin(dist_segment(x, b, c), dist_segment(x, a, c)));
    double v = vb / den, w = vc / den, p[3];
    for (int k = 0; k < 3; k++)
        p[k] = a[k] + ab[k] * v + ac[k] * w;
    return dist3(x, p);
}

static double box_dist(const double *x, const double *lo, const double *hi)
{
    double s = 0;
    for (int k = 0; k < 3; k++) {
        double d = x[k] < lo[k] ? lo[k] - x[k] : x[k] > hi[k] ? x[k] - hi[k] : 0;
        s += d * d;
    }
    return sqrt(s);
}

static double prim_dist(const surf *s, const prim *p, const double *x)
{
    if (p->nv == 1)
        return dist3(x, X(s, p->v[0]));
    if (p->nv == 2)
        return dist_segment(x, X(s, p->v[0]), X(s, p->v[1]));
    return dist_triangle(x, X(s, p->v[0]), X(s, p->v[1]), X(s, p->v[2]));
}

/* Distance to the nearest of the primitives list[0..n-1], or `bound` when none is nearer.
 * lb (optional) holds ascending lower bounds of their distances to the points of a box
 * that x is `slack` away from. */
static double nearest(const surf *s, const nof_idx *list, const double *lb, double slack,
                      nof_idx n, const double *x, double bound)
{
    for (nof_idx i = 0; i < n; i++) {
        if (lb && lb[i] - slack >= bound)
            break;
        const prim *p = s->pr + list[i];
        if (box_dist(x, p->lo, p->hi) >= bound)
            continue;
        double d = prim_dist(s, p, x);
        if (d < bound)
            bound = d;
    }
    return bound;
}

/* The size at x with the local feature size taken against primitives list[0..n-1]. */
static double size_at(const surf *s, const nof_idx *list, nof_idx n, const double *x)
{
    double best = HUGE_VAL;
    for (nof_idx j = 0; j < s->nf; j++) { /* grading from every facet's hglob */
        const facet *G = s->f + j;
        if (G->hglob >= best || G->hglob + s->g * box_dist(x, G->lo, G->hi) >= best)
            continue;
        for (nof_idx q = 0; q < G->nprim; q++) {
            const prim *p = s->pr + G->prim0 + q;
            if (G->hglob + s->g * box_dist(x, p->lo, p->hi) >= best)
                continue;
            double hv = G->hglob + s->g * prim_dist(s, p, x);
            if (hv < best)
                best = hv;
        }
    }
    double l = nearest(s, list, NULL, 0, n, x, best / s->c);
    return fmin(best, s->c * l);
}

/* Is the size at x on facet F (as size_at with F's primitives) below L?  Stops at the
 * first term below it. */
static int size_below(const surf *s, const facet *F, const double *x, double L)
{
    for (nof_idx j = 0; j < s->nf; j++) {
        const facet *G = s->f + j;
        if (G->hglob >= L || G->hglob + s->g * box_dist(x, G->lo, G->hi) >= L)
            continue;
        for (nof_idx q = 0; q < G->nprim; q++) {
            const prim *p = s->pr + G->prim0 + q;
            if (G->hglob + s->g * box_dist(x, p->lo, p->hi) < L &&
                G->hglob + s->g * prim_dist(s, p, x) < L)
                return 1;
        }
    }
    return nearest(s, F->lfs, F->lfs_lb, box_dist(x, F->lo, F->hi), F->nlfs, x, L / s->c) <
           L / s->c;
}

/* ---- tables ---- */


static int cmp_idx(const void *x, const void *y)
{
    nof_idx a = *(const nof_idx *)x, b = *(const nof_idx *)y;
    return a < b ? -1 : a > b;
}

typedef struct ent_key {
    int32_t facet;
    nof_idx ent;
} ent_key;

static int cmp_ent(const void *x, const void *y)
{
    const ent_key *p = x, *q = y;
    if (p->facet != q->facet)
        return p->facet < q->facet ? -1 : 1;
    return p->ent < q->ent ? -1 : p->ent > q->ent;
}

typedef struct edge_rec {
    nof_idx a, b, facet, third;
} edge_rec;

static int cmp_edge_rec(const void *x, const void *y)
{
    const edge_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    if (p->facet != q->facet)
        return p->facet < q->facet ? -1 : 1;
    return p->third < q->third ? -1 : p->third > q->third;
}

static void prim_box(const surf *s, prim *p)
{
    for (int k = 0; k < 3; k++) {
        p->lo[k] = HUGE_VAL;
        p->hi[k] = -HUGE_VAL;
    }
    for (int i = 0; i < p->nv; i++)
        for (int k = 0; k < 3; k++) {
            p->lo[k] = fmin(p->lo[k], X(s, p->v[i])[k]);
            p->hi[k] = fmax(p->hi[k], X(s, p->v[i])[k]);
        }
}

static double tri_area2(const surf *s, const nof_idx *t)
{
    double ab[3], ac[3], n[3];
    sub3(X(s, t[1]), X(s, t[0]), ab);
    sub3(X(s, t[2]), X(s, t[0]), ac);
    cross3(ab, ac, n);
    return dot3(n, n);
}

/* Groups the boundary triangles into facets (by bfacet) and reads their sizing. */
static int build_facets(surf *s)
{
    const nof_host *h = s->h;
    nof_mesh *m = s->m;
    ent_key *k = malloc((size_t)m->nb * sizeof *k);
    if (!k)
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    for (nof_idx j = 0; j < m->nb; j++) {
        if (m->bfacet[j] == NOF_NONE) {
            free(k);
            return h->fail(s->st, NOF_EINVAL, "boundary triangle %d has no facet id (bfacet): "
                           "3d-surface needs the facets of a .poly PLC", (int)j);
        }
        for (int i = 0; i < 3; i++)
            if (m->bverts[3 * j + i] < 0 || m->bverts[3 * j + i] >= m->np) {
                free(k);
                return h->fail(s->st, NOF_EGEOM, "boundary triangle %d has a bad vertex", (int)j);
            }
        k[j] = (ent_key){m->bfacet[j], j};
    }
    qsort(k, (size_t)m->nb, sizeof *k, cmp_ent);
    nof_idx nf = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        if (j == 0 || k[j].facet != k[j - 1].facet)
            nf++;
    s->f = calloc((size_t)nf, sizeof *s->f);
    s->pr = malloc((size_t)(m->nb + m->np) * sizeof *s->pr); /* triangles, later edges, points */
    if (!s->f || !s->pr) {
        free(k);
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    }
    s->nf = nf;
    int rc = 0;
    for (nof_idx j = 0, fi = 0; j < m->nb && !rc; fi++) {
        nof_idx j1 = j;
        while (j1 < m->nb && k[j1].facet == k[j].facet)
            j1++;
        facet *F = s->f + fi;
        F->id = k[j].facet;
        F->ntri = j1 - j;
        F->tri = malloc(3 * (size_t)F->ntri * sizeof *F->tri);
        F->vert = malloc(3 * (size_t)F->ntri * sizeof *F->vert);
        if (!F->tri || !F->vert) {
            rc = h->fail(s->st, NOF_ENOMEM, "out of memory");
            break;
        }
        double best = -1;
        F->prim0 = s->npr;
        for (nof_idx q = 0; q < F->ntri; q++) {
            nof_idx e = k[j + q].ent;
            memcpy(F->tri + 3 * q, m->bverts + 3 * e, 3 * sizeof *F->tri);
            memcpy(F->vert + 3 * q, m->bverts + 3 * e, 3 * sizeof *F->vert);
            if (m->bmarker[e] != m->bmarker[k[j].ent]) {
                rc = h->fail(s->st, NOF_EGEOM, "facet %d has triangles with different markers",
                             (int)F->id);
                break;
            }
            double a = tri_area2(s, F->tri + 3 * q);
            if (a > best) {
                best = a;
                F->ref = q;
                F->marker = m->bmarker[e];
                F->left = m->bregion[2 * e];
                F->right = m->bregion[2 * e + 1];
                F->flags = m->bflags[e];
            }
            prim *p = s->pr + s->npr++;
            p->nv = 3;
            memcpy(p->v, F->tri + 3 * q, sizeof p->v);
            prim_box(s, p);
        }
        if (!rc && !(best > 0))
            rc = h->fail(s->st, NOF_EGEOM, "facet %d is degenerate (no triangle with an area)",
                         (int)F->id);
        F->nprim = F->ntri;
        qsort(F->vert, 3 * (size_t)F->ntri, sizeof *F->vert, cmp_idx);
        F->nvert = 0;
        for (nof_idx q = 0; q < 3 * F->ntri; q++)
            if (F->nvert == 0 || F->vert[q] != F->vert[F->nvert - 1])
                F->vert[F->nvert++] = F->vert[q];
        for (int d = 0; d < 3; d++) {
            F->lo[d] = HUGE_VAL;
            F->hi[d] = -HUGE_VAL;
        }
        for (nof_idx q = 0; q < F->nprim; q++)
            for (int d = 0; d < 3; d++) {
                F->lo[d] = fmin(F->lo[d], s->pr[F->prim0 + q].lo[d]);
                F->hi[d] = fmax(F->hi[d], s->pr[F->prim0 + q].hi[d]);
            }
        F->hglob = HUGE_VAL;
        j = j1;
    }
    free(k);
    return rc;
}

/* The PLC edges (boundary edges of a facet's triangle set, and edges of two or more
 * facets), their incidences, and the edge and vertex primitives. */
static int build_edges(surf *s)
{
    const nof_host *h = s->h;
    size_t n = 0;
    for (nof_idx fi = 0; fi < s->nf; fi++)
        n += 3 * (size_t)s->f[fi].ntri;
    edge_rec *r = malloc((n ? n : 1) * sizeof *r);
    if (!r)
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    n = 0;
    for (nof_idx fi = 0; fi < s->nf; fi++)
        for (nof_idx q = 0; q < s->f[fi].ntri; q++) {
            const nof_idx *t = s->f[fi].tri + 3 * q;
            for (int i = 0; i < 3; i++) {
                nof_idx a = t[i], b = t[(i + 1) % 3];
                if (a == b || a == t[(i + 2) % 3] || b == t[(i + 2) % 3]) {
                    free(r);
                    return h->fail(s->st, NOF_EGEOM, "facet %d has a triangle with a repeated "
                                   "vertex", (int)s->f[fi].id);
                }
                r[n++] = (edge_rec){a < b ? a : b, a < b ? b : a, fi, t[(i + 2) % 3]};
            }
        }
    qsort(r, n, sizeof *r, cmp_edge_rec);
    nof_idx ecap = 0, icap = 0;
    int rc = 0;
    for (size_t i = 0; i < n && !rc;) {
        size_t j = i + 1;
        while (j < n && r[j].a == r[i].a && r[j].b == r[i].b)
            j++;
        int nfacets = 0, bounds = 0;
        for (size_t q = i; q < j; q++) {
            int first = q == i || r[q].facet != r[q - 1].facet;
            int once = first && (q + 1 == j || r[q + 1].facet != r[q].facet);
            nfacets += first;
            bounds |= once;
            if (first && !once && q + 2 < j && r[q + 2].facet == r[q].facet) {
                rc = h->fail(s->st, NOF_EGEOM, "facet %d has three triangles at edge (%d, %d)",
                             (int)s->f[r[q].facet].id, (int)r[i].a, (int)r[i].b);
                break;
            }
        }
        if (!rc && (bounds || nfacets >= 2)) {
            if (nof_array_reserve((void **)&s->e, &ecap, s->ne + 1, sizeof *s->e)) {
                rc = NOF_ENOMEM;
                break;
            }
            s->e[s->ne] = (plc_edge){r[i].a, r[i].b, 0, 0};
            for (size_t q = i; q < j && !rc; q++) {
                if (q > i && r[q].facet == r[q - 1].facet)
                    continue;
                int once = q + 1 == j || r[q + 1].facet != r[q].facet;
                if (nof_array_reserve((void **)&s->inc, &icap, s->ninc + 1, sizeof *s->inc))
                    rc = NOF_ENOMEM;
                else
                    s->inc[s->ninc++] = (incidence){s->ne, r[q].facet, once ? r[q].third : NOF_NONE};
            }
            s->ne++;
        }
        i = j;
    }
    free(r);
    if (rc == NOF_ENOMEM)
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    if (rc)
        return rc;
    prim *pr = realloc(s->pr, (size_t)(s->npr + s->ne + s->m->np) * sizeof *pr);
    if (!pr)
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    s->pr = pr;
    for (nof_idx i = 0; i < s->ne; i++) {
        prim *p = s->pr + s->npr++;
        p->nv = 2;
        p->v[0] = s->e[i].a;
        p->v[1] = s->e[i].b;
        prim_box(s, p);
    }
    /* the PLC vertices: every vertex of a facet */
    memset(s->mark, 0, (size_t)s->np0);
    for (nof_idx fi = 0; fi < s->nf; fi++)
        for (nof_idx q = 0; q < s->f[fi].nvert; q++)
            s->mark[s->f[fi].vert[q]] = 1;
    for (nof_idx v = 0; v < s->np0; v++)
        if (s->mark[v]) {
            prim *p = s->pr + s->npr++;
            p->nv = 1;
            p->v[0] = v;
            prim_box(s, p);
        }
    return 0;
}

/* The primitives that share no vertex with the vertex set marked in s->mark: triangles of
 * facets without a marked vertex, edges and points without one.  *out is allocated. */
static int untouched_prims(surf *s, nof_idx **out, nof_idx *nout)
{
    nof_idx *l = malloc((size_t)(s->npr ? s->npr : 1) * sizeof *l), n = 0;
    if (!l)
        return NOF_ENOMEM;
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        const facet *G = s->f + fi;
        int touch = 0;
        for (nof_idx q = 0; q < G->nvert && !touch; q++)
            touch = s->mark[G->vert[q]];
        for (nof_idx q = 0; q < G->nprim && !touch; q++)
            l[n++] = G->prim0 + q;
    }
    for (nof_idx i = s->f[s->nf - 1].prim0 + s->f[s->nf - 1].nprim; i < s->npr; i++) {
        const prim *p = s->pr + i;
        int touch = 0;
        for (int k = 0; k < p->nv; k++)
            touch |= s->mark[p->v[k]];
        if (!touch)
            l[n++] = i;
    }
    *out = l;
    *nout = n;
    return 0;
}

/* ---- regions next to the facets (for the sizing only) ---- */

static nof_idx uf_find(nof_idx *up, nof_idx i)
{
    while (up[i] != i)
        i = up[i] = up[up[i]];
    return i;
}

/* Normal of facet F: that of its reference triangle (the output is oriented as it). */
static void facet_normal(const surf *s, const facet *F, double *n)
{
    const nof_idx *t = F->tri + 3 * F->ref;
    double ab[3], ac[3];
    sub3(X(s, t[1]), X(s, t[0]), ab);
    sub3(X(s, t[2]), X(s, t[0]), ac);
    cross3(ab, ac, n);
}

/* Distance along the ray x + t d to triangle abc (Moller-Trumbore), HUGE_VAL when missed. */
static double ray_triangle(const double *x, const double *d, const double *a, const double *b,
                           const double *c)
{
    double e1[3], e2[3], p[3], q[3], tv[3];
    sub3(b, a, e1);
    sub3(c, a, e2);
    cross3(d, e2, p);
    double det = dot3(e1, p);
    if (det == 0)
        return HUGE_VAL;
    sub3(x, a, tv);
    double u = dot3(tv, p) / det;
    if (u < 0 || u > 1)
        return HUGE_VAL;
    cross3(tv, e1, q);
    double v = dot3(d, q) / det;
    if (v < 0 || u + v > 1)
        return HUGE_VAL;
    double t = dot3(e2, q) / det;
    return t > 0 ? t : HUGE_VAL;
}

/* The regions on the two sides of every facet, when the input does not give them: the
 * facet sides that bound one volume are joined around every PLC edge (the facets there in
 * angular order), and each region point names the volume of the facet side its ray hits
 * first.  Sides no region point reaches stay NOF_NONE.  This only selects the sizing
 * (the regions' maxedgelength caps hglob); it does not change the geometry, so floating
 * point suffices. */
static int facet_regions(surf *s)
{
    nof_idx nside = 2 * s->nf;
    nof_idx *up = malloc((size_t)nside * sizeof *up);
    int32_t *reg = malloc((size_t)nside * sizeof *reg);
    typedef struct around { double angle; nof_idx facet; int plus_ccw; } around;
    around *ar = malloc((size_t)(s->ninc ? s->ninc : 1) * sizeof *ar);
    if (!up || !reg || !ar) {
        free(up);
        free(reg);
        free(ar);
        return s->h->fail(s->st, NOF_ENOMEM, "out of memory");
    }
    for (nof_idx i = 0; i < nside; i++) {
        up[i] = i;
        reg[i] = NOF_NONE;
    }
    /* side 2f is the side facet f's normal points to, 2f+1 the other */
    for (nof_idx i0 = 0; i0 < s->ninc;) {
        nof_idx i1 = i0;
        while (i1 < s->ninc && s->inc[i1].edge == s->inc[i0].edge)
            i1++;
        const plc_edge *e = s->e + s->inc[i0].edge;
        double ed[3], w1[3] = {0, 0, 0}, w2[3];
        sub3(X(s, e->b), X(s, e->a), ed);
        double le = sqrt(dot3(ed, ed));
        for (int k = 0; k < 3; k++)
            ed[k] /= le;
        int kmin = 0;
        for (int k = 1; k < 3; k++)
            if (fabs(ed[k]) < fabs(ed[kmin]))
                kmin = k;
        w1[kmin] = 1;
        cross3(ed, w1, w2);
        cross3(w2, ed, w1);
        nof_idx n = 0;
        for (nof_idx i = i0; i < i1; i++) {
            if (s->inc[i].third == NOF_NONE)
                continue; /* the facet on both sides: it divides no volume here */
            const facet *F = s->f + s->inc[i].facet;
            double d[3], nf[3], rot[3];
            sub3(X(s, s->inc[i].third), X(s, e->a), d);
            double along = dot3(d, ed);
            for (int k = 0; k < 3; k++)
                d[k] -= along * ed[k];
            facet_normal(s, F, nf);
            cross3(ed, d, rot); /* direction of increasing angle at d */
            ar[n++] = (around){atan2(dot3(d, w2), dot3(d, w1)), s->inc[i].facet,
                               dot3(nf, rot) > 0};
        }
        /* insertion sort: few facets meet at an edge */
        for (nof_idx i = 1; i < n; i++)
            for (nof_idx j = i; j > 0 && ar[j].angle < ar[j - 1].angle; j--) {
                around t = ar[j];
                ar[j] = ar[j - 1];
                ar[j - 1] = t;
            }
        for (nof_idx i = 0; n >= 2 && i < n; i++) {
            const around *p = ar + i, *q = ar + (i + 1) % n;
            /* the side of p facing increasing angle and the side of q facing back */
            nof_idx sp = 2 * p->facet + (p->plus_ccw ? 0 : 1);
            nof_idx sq = 2 * q->facet + (q->plus_ccw ? 1 : 0);
            up[uf_find(up, sp)] = uf_find(up, sq);
        }
        i0 = i1;
    }
    static const double dir[3] = {0.5773502691896258, 0.5812381937190965, 0.5734623443633283};
    for (nof_idx k = 0; k < s->m->nseeds; k++) {
        const double *x = s->m->seed_xyz + 3 * (size_t)k;
        double best = HUGE_VAL;
        nof_idx side = NOF_NONE;
        for (nof_idx fi = 0; fi < s->nf; fi++) {
            const facet *F = s->f + fi;
            for (nof_idx q = 0; q < F->ntri; q++) {
                const nof_idx *t = F->tri + 3 * q;
                double d = ray_triangle(x, dir, X(s, t[0]), X(s, t[1]), X(s, t[2]));
                if (d < best) {
                    double nf[3];
                    facet_normal(s, F, nf);
                    best = d;
                    side = 2 * fi + (dot3(nf, dir) < 0 ? 0 : 1); /* the side facing x */
                }
            }
        }
        if (side != NOF_NONE)
            reg[uf_find(up, side)] = s->m->seed_region[k];
    }
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        facet *F = s->f + fi;
        int known = F->left != NOF_NONE || F->right != NOF_NONE;
        F->sizing_side[0] = known ? F->left : reg[uf_find(up, 2 * fi)];
        F->sizing_side[1] = known ? F->right : reg[uf_find(up, 2 * fi + 1)];
    }
    free(up);
    free(reg);
    free(ar);
    return 0;
}

/* hglob of every facet from the sizing, with the regions on both sides when known. */
static void facet_hglob(surf *s)
{
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        facet *F = s->f + fi;
        nof_boundary_sizing bs;
        if (!s->h->sizing_boundary(s->st, F->marker, F->sizing_side[0], F->sizing_side[1], NOF_NONE,
                                   &bs) && bs.hglob > 0)
            F->hglob = bs.hglob;
    }
}

static double boxes_dist(const double *alo, const double *ahi, const double *blo,
                         const double *bhi)
{
    double s = 0;
    for (int k = 0; k < 3; k++) {
        double d = blo[k] > ahi[k] ? blo[k] - ahi[k] : alo[k] > bhi[k] ? alo[k] - bhi[k] : 0;
        s += d * d;
    }
    return sqrt(s);
}

typedef struct ranked {
    double lb;
    nof_idx prim;
} ranked;

static int cmp_ranked(const void *x, const void *y)
{
    const ranked *p = x, *q = y;
    if (p->lb != q->lb)
        return p->lb < q->lb ? -1 : 1;
    return p->prim < q->prim ? -1 : p->prim > q->prim;
}

/* Orders F's feature-size primitives by the distance of their boxes to F's box, a lower
 * bound of their distance to any point of F: nearest() stops at the first too far. */
static int sort_by_box_distance(surf *s, facet *F)
{
    ranked *r = malloc((size_t)(F->nlfs ? F->nlfs : 1) * sizeof *r);
    F->lfs_lb = malloc((size_t)(F->nlfs ? F->nlfs : 1) * sizeof *F->lfs_lb);
    if (!r || !F->lfs_lb) {
        free(r);
        return NOF_ENOMEM;
    }
    for (nof_idx i = 0; i < F->nlfs; i++) {
        const prim *p = s->pr + F->lfs[i];
        r[i] = (ranked){boxes_dist(F->lo, F->hi, p->lo, p->hi), F->lfs[i]};
    }
    qsort(r, (size_t)F->nlfs, sizeof *r, cmp_ranked);
    for (nof_idx i = 0; i < F->nlfs; i++) {
        F->lfs[i] = r[i].prim;
        F->lfs_lb[i] = r[i].lb;
    }
    free(r);
    return 0;
}

/* ---- edge discretisation ---- */

static int push_point(surf *s, const double *x, nof_idx *id)
{
    if (s->added >= s->budget)
        return s->h->fail(s->st, NOF_EALGO, "the surface needs more than maxpoints = %lld new "
                          "points", (long long)s->budget);
    if (s->h->mesh_add_point(s->m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_BOUNDARY | NOF_PF_STEINER,
                             id))
        return s->h->fail(s->st, NOF_ENOMEM, "out of memory");
    s->added++;
    return 0;
}

/* A new point at x appended to the edge being discretised (s->pts). */
static int push_edge_point(surf *s, const double *x)
{
    nof_idx id;
    int rc = push_point(s, x, &id);
    if (!rc && nof_array_reserve((void **)&s->pts, &s->pts_cap, s->npts + 1, sizeof *s->pts))
        rc = s->h->fail(s->st, NOF_ENOMEM, "out of memory");
    if (!rc)
        s->pts[s->npts++] = id;
    return rc;
}

/* Point at parameter t of edge e; equal end coordinates stay exact. */
static void edge_point(const surf *s, const plc_edge *e, double t, double *x)
{
    const double *a = X(s, e->a), *b = X(s, e->b);
    for (int k = 0; k < 3; k++)
        x[k] = a[k] == b[k] ? a[k] : a[k] + t * (b[k] - a[k]);
}

/* Bisects [t0, t1] of edge e while a piece is longer than the size at its ends and middle;
 * appends the interior points in order from a to b. */
static int bisect_edge(surf *s, const plc_edge *e, const nof_idx *list, nof_idx nl, double t0,
                       double t1, const double *h01, int depth)
{
    double x0[3], x1[3], xm[3], tm = 0.5 * (t0 + t1);
    edge_point(s, e, t0, x0);
    edge_point(s, e, t1, x1);
    edge_point(s, e, tm, xm);
    double hm = fmin(size_at(s, list, nl, xm), s->edge_cap);
    double hmin = fmin(fmin(h01[0], h01[1]), hm);
    if (dist3(x0, x1) <= hmin)
        return 0;
    if (depth > 60 || !(dist3(x0, xm) > 0 && dist3(xm, x1) > 0))
        return s->h->fail(s->st, NOF_EGEOM, "edge (%d, %d): the size goes to zero (features "
                          "that share no vertex touch)", (int)e->a, (int)e->b);
    double hl[2] = {h01[0], hm}, hr[2] = {hm, h01[1]};
    int rc = bisect_edge(s, e, list, nl, t0, tm, hl, depth + 1);
    if (!rc)
        rc = push_edge_point(s, xm);
    if (!rc)
        rc = bisect_edge(s, e, list, nl, tm, t1, hr, depth + 1);
    return rc;
}

/* A cross edge of an extruded facet gets the points of its strip lines (the same at both
 * ends of the facet), from a to b. */
static int strip_cross_points(surf *s, plc_edge *e, const facet *F)
{
    double a[3]; /* a copy: adding points may move the coordinates */
    memcpy(a, X(s, e->a), sizeof a);
    int from0 = nof3d_strip_on_line0(&F->shape, a);
    e->off = s->npts;
    for (nof_idx q = 1; q < F->strip_m; q++) {
        double x[3];
        nof3d_strip_line_point(&F->shape, from0 ? q : F->strip_m - q, F->strip_m,
                               a[F->shape.axis], x);
        int rc = push_edge_point(s, x);
        if (rc)
            return rc;
    }
    e->n = s->npts - e->off;
    return 0;
}

/* ---- acute edges between strips and flat facets ---- */

/* Unit vector at PLC edge e perpendicular to it, in the plane of the facet incidence `in`,
 * pointing into the facet (towards its triangle's third vertex); 0 when the facet lies on
 * both sides of the edge. */
static int into_facet(const surf *s, const plc_edge *e, const incidence *in, double *u)
{
    if (in->third == NOF_NONE)
        return 0;
    double d[3], t[3];
    sub3(X(s, e->b), X(s, e->a), d);
    sub3(X(s, in->third), X(s, e->a), t);
    double dd = dot3(d, d), td = dot3(t, d) / dd;
    for (int k = 0; k < 3; k++)
        u[k] = d[k] == 0 ? t[k] : t[k] - td * d[k]; /* exact zeros stay (axis-aligned edges) */
    double l = sqrt(dot3(u, u));
    if (!(l > 0))
        return 0;
    for (int k = 0; k < 3; k++)
        u[k] /= l;
    return 1;
}

/* The cosine of the angle between the strip facet of incidence `fs` along edge e (e on one
 * of its lines) and the facet of incidence `g` (a flat facet, or a strip with e on one of
 * its lines too); -2 when the pair does not apply.  A positive value is an acute wedge,
 * where the equatorial spheres of the two facets' triangles at e reach across to the
 * other facet. */
static double wedge_cos(const surf *s, const plc_edge *e, const incidence *fs, const incidence *g)
{
    const facet *F = s->f + fs->facet, *G = s->f + g->facet;
    double uf[3], ug[3];
    if (!F->strip || fs->facet == g->facet ||
        !nof3d_strip_long_edge(&F->shape, X(s, e->a), X(s, e->b)) ||
        (G->strip && !nof3d_strip_long_edge(&G->shape, X(s, e->a), X(s, e->b))) ||
        !into_facet(s, e, fs, uf) || !into_facet(s, e, g, ug))
        return -2;
    return dot3(uf, ug);
}

/* The largest spacing along an edge on a strip line at an acute wedge of angle t with a
 * flat facet, for strips of width w: the flat facet gets a row of points at distance w
 * (facet_acute_rows), and the triangles between the edge and that row, of length l along
 * the edge, keep the next strip line out of their equatorial spheres when
 * l < 2 w sqrt(1 - cos t) (and the row out of the strip triangles' alike). */
static double acute_spacing(double w, double cos_t)
{
    return 0.9 * 2 * w * sqrt(1 - cos_t);
}

/* An acute wedge at PLC edge `edge` between a strip facet and another facet, a flat one or
 * a strip (other_strip); the incidences are copies (s->inc is re-sorted by facet later). */
typedef struct wedge {
    nof_idx edge;
    incidence strip, other;
    int other_strip;
    double cos_t;
} wedge;

/* s->wedges: every acute wedge at a strip facet, both orders of a strip/strip pair, in
 * edge order (s->inc must be in edge order and the strips detected). */
static int acute_wedges(surf *s)
{
    nof_idx cap = 0;
    for (nof_idx q = 0; q < s->ninc;) {
        nof_idx q1 = q;
        while (q1 < s->ninc && s->inc[q1].edge == s->inc[q].edge)
            q1++;
        for (nof_idx f = q; f < q1; f++)
            for (nof_idx g = q; g < q1; g++) {
                double c = wedge_cos(s, s->e + s->inc[q].edge, s->inc + f, s->inc + g);
                if (!(c > 0))
                    continue;
                if (nof_array_reserve((void **)&s->wedges, &cap, s->nwedges + 1, sizeof *s->wedges))
                    return s->h->fail(s->st, NOF_ENOMEM, "out of memory");
                s->wedges[s->nwedges++] = (wedge){s->inc[q].edge, s->inc[f], s->inc[g],
                                                  s->f[s->inc[g].facet].strip, c};
            }
        q = q1;
    }
    return 0;
}

/* The first wedge at edge `edge` (s->wedges is in edge order). */
static nof_idx first_wedge(const surf *s, nof_idx edge)
{
    nof_idx lo = 0, hi = s->nwedges;
    while (lo < hi) {
        nof_idx mid = lo + (hi - lo) / 2;
        if (s->wedges[mid].edge < edge)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* A flat facet's edge E that starts at an end of an acute strip/flat edge e and runs
 * along the flat facet's row direction there (the end of a rectangle at a sloped wall)
 * gets the row point itself (the row at e stops short of its ends: a row point on the
 * facet's border is not insertable, and without it the corner triangle's equatorial sphere
 * reaches the strip's first line).  Returns the number of parameters along E (from E->a,
 * ascending, at most 2) written to t.  q0: E's first incidence (s->inc in edge order). */
static int acute_row_params(const surf *s, nof_idx E, nof_idx q0, double *t)
{
    const plc_edge *pe = s->e + E;
    int n = 0;
    for (nof_idx i = 0; i < s->nwedges && n < 2; i++) {
        const wedge *wg = s->wedges + i;
        const plc_edge *e = s->e + wg->edge;
        int shared = e->a == pe->a || e->b == pe->a ? 0 : e->a == pe->b || e->b == pe->b ? 1 : -1;
        if (wg->other_strip || wg->edge == E || shared < 0)
            continue;
        const incidence *g = &wg->other;
        int on_flat = 0; /* is E an edge of the flat facet? */
        for (nof_idx r = q0; r < s->ninc && s->inc[r].edge == E; r++)
            on_flat |= s->inc[r].facet == g->facet;
        double u[3];
        if (!on_flat || !into_facet(s, e, g, u))
            continue;
        const double *v = X(s, shared ? pe->b : pe->a), *o = X(s, shared ? pe->a : pe->b);
        double w = s->f[wg->strip.facet].strip_w, d[3], r3[3];
        sub3(o, v, d);
        double dd = dot3(d, d), off = 0;
        for (int k = 0; k < 3; k++)
            r3[k] = w * u[k];
        double along = dot3(r3, d) / dd;
        for (int k = 0; k < 3; k++) {
            double c = r3[k] - along * d[k];
            off += c * c;
        }
        if (!(along > 0 && along < 2.0 / 3) || off > 1e-18 * dd)
            continue; /* not along E, or the rest of E would be shorter than half the width */
        double ta = shared ? 1 - along : along;
        int dup = 0;
        for (int k = 0; k < n; k++)
            dup |= fabs(t[k] - ta) < 1e-9;
        if (!dup)
            t[n++] = ta;
    }
    if (n == 2 && t[0] > t[1]) {
        double x = t[0];
        t[0] = t[1];
        t[1] = x;
    }
    return n;
}

static int discretise_edges(surf *s)
{
    for (nof_idx i = 0, q = 0; i < s->ne; i++) {
        plc_edge *e = s->e + i;
        /* the incidences are in edge order here: strip facets at this edge */
        const facet *cross = NULL;
        s->edge_cap = HUGE_VAL;
        nof_idx q0 = q;
        for (; q < s->ninc && s->inc[q].edge == i; q++) {
            const facet *F = s->f + s->inc[q].facet;
            if (!F->strip)
                continue;
            if (nof3d_strip_cross_edge(&F->shape, X(s, e->a), X(s, e->b)))
                cross = F;
            else if (nof3d_strip_long_edge(&F->shape, X(s, e->a), X(s, e->b)))
                s->edge_cap = fmin(s->edge_cap, F->strip_s);
        }
        for (nof_idx k = first_wedge(s, i); k < s->nwedges && s->wedges[k].edge == i; k++)
            s->edge_cap = fmin(s->edge_cap, acute_spacing(s->f[s->wedges[k].strip.facet].strip_w,
                                                          s->wedges[k].cos_t));
        if (cross) {
            int rc = strip_cross_points(s, e, cross);
            if (rc)
                return rc;
            continue;
        }
        memset(s->mark, 0, (size_t)s->np0);
        s->mark[e->a] = s->mark[e->b] = 1;
        nof_idx *list, nl;
        if (untouched_prims(s, &list, &nl))
            return s->h->fail(s->st, NOF_ENOMEM, "out of memory");
        /* pieces between the row points forced on it (acute_row_params), each bisected */
        double t[4] = {0, 0, 0, 1};
        int nt = 1 + acute_row_params(s, i, q0, t + 1);
        t[nt] = 1;
        e->off = s->npts;
        int rc = 0;
        for (int k = 0; k < nt && !rc; k++) {
            double x0[3], x1[3]; /* the edge's own ends exactly */
            edge_point(s, e, t[k], x0);
            edge_point(s, e, t[k + 1], x1);
            if (k == 0)
                memcpy(x0, X(s, e->a), sizeof x0);
            if (k + 1 == nt)
                memcpy(x1, X(s, e->b), sizeof x1);
            double h01[2] = {fmin(size_at(s, list, nl, x0), s->edge_cap),
                             fmin(size_at(s, list, nl, x1), s->edge_cap)};
            rc = bisect_edge(s, e, list, nl, t[k], t[k + 1], h01, 0);
            if (!rc && k + 1 < nt)
                rc = push_edge_point(s, x1);
        }
        e->n = s->npts - e->off;
        free(list);
        if (rc)
            return rc;
    }
    return 0;
}


/* ---- one facet ---- */

static void frame_make(const surf *s, const facet *F, frame *fr)
{
    const nof_idx *t = F->tri + 3 * F->ref;
    fr->axis = -1;
    for (int k = 0; k < 3 && fr->axis < 0; k++) {
        int same = 1;
        for (nof_idx q = 1; q < F->nvert && same; q++)
            same = X(s, F->vert[q])[k] == X(s, F->vert[0])[k];
        if (same)
            fr->axis = k;
    }
    memcpy(fr->o, X(s, t[0]), sizeof fr->o);
    if (fr->axis >= 0)
        return;
    double ab[3], ac[3], n[3];
    sub3(X(s, t[1]), X(s, t[0]), ab);
    sub3(X(s, t[2]), X(s, t[0]), ac);
    cross3(ab, ac, n);
    double ln = sqrt(dot3(n, n)), lu = sqrt(dot3(ab, ab));
    for (int k = 0; k < 3; k++) {
        n[k] /= ln;
        fr->u[k] = ab[k] / lu;
    }
    cross3(n, fr->u, fr->v);
    double lv = sqrt(dot3(fr->v, fr->v));
    for (int k = 0; k < 3; k++)
        fr->v[k] /= lv;
}

static void to2d(const frame *fr, const double *p, double *q)
{
    if (fr->axis >= 0) {
        q[0] = p[(fr->axis + 1) % 3];
        q[1] = p[(fr->axis + 2) % 3];
        return;
    }
    double d[3];
    sub3(p, fr->o, d);
    q[0] = dot3(d, fr->u);
    q[1] = dot3(d, fr->v);
}

static void to3d(const frame *fr, const double *q, double *p)
{
    if (fr->axis >= 0) {
        p[fr->axis] = fr->o[fr->axis]; /* axis-aligned facets stay exactly planar */
        p[(fr->axis + 1) % 3] = q[0];
        p[(fr->axis + 2) % 3] = q[1];
        return;
    }
    for (int k = 0; k < 3; k++)
        p[k] = fr->o[k] + q[0] * fr->u[k] + q[1] * fr->v[k];
}

/* The frame's normal, u x v (+axis for an axis-aligned facet). */
static void frame_normal(const frame *fr, double *n)
{
    if (fr->axis >= 0) {
        n[0] = n[1] = n[2] = 0;
        n[fr->axis] = 1;
        return;
    }
    cross3(fr->u, fr->v, n);
}

typedef struct facet_work {
    surf *s;
    const facet *F;
    frame fr;
    nof_dt2 *dt;
    nof_idx *loc2mesh; /* kernel vertex -> mesh id for the boundary points */
    nof_idx nloc;
    double *newxyz;    /* 3D coordinates of the kernel vertices nloc.. */
    nof_idx nnew, new_cap;
    nof_dt2_cavity cav;
} facet_work;

enum { INSIDE = 1, OUTSIDE = 2 };

static int fw_fail(facet_work *w, int rc, const char *what)
{
    const nof_host *h = w->s->h;
    if (rc == NOF_ENOMEM)
        return h->fail(w->s->st, rc, "out of memory");
    return h->fail(w->s->st, rc, "facet %d: %s: %s", (int)w->F->id, what, h->dt2->error(w->dt));
}

static nof_idx local_of(const facet_work *w, nof_idx mesh_id)
{
    const nof_idx *p = bsearch(&mesh_id, w->loc2mesh, (size_t)w->nloc, sizeof *p, cmp_idx);
    return p ? (nof_idx)(p - w->loc2mesh) : NOF_NONE;
}

/* The boundary points of the facet (its vertices and the points of its PLC edges), the
 * constrained triangulation with the sub-segments locked, inside labelled INSIDE. */
static int facet_cdt(facet_work *w, const incidence *inc, nof_idx ninc)
{
    surf *s = w->s;
    const nof_host *h = s->h;
    const nof_dt2_api *k = h->dt2;
    nof_idx n = w->F->nvert;
    for (nof_idx i = 0; i < ninc; i++)
        n += s->e[inc[i].edge].n;
    w->loc2mesh = malloc((size_t)n * sizeof *w->loc2mesh);
    double *xy = malloc(2 * (size_t)n * sizeof *xy);
    nof_idx *of = malloc((size_t)n * sizeof *of);
    int rc = w->loc2mesh && xy && of ? 0 : NOF_ENOMEM;
    if (!rc) {
        memcpy(w->loc2mesh, w->F->vert, (size_t)w->F->nvert * sizeof *w->loc2mesh);
        w->nloc = w->F->nvert;
        for (nof_idx i = 0; i < ninc; i++) {
            const plc_edge *e = s->e + inc[i].edge;
            memcpy(w->loc2mesh + w->nloc, s->pts + e->off, (size_t)e->n * sizeof *s->pts);
            w->nloc += e->n;
        }
        qsort(w->loc2mesh, (size_t)w->nloc, sizeof *w->loc2mesh, cmp_idx);
        for (nof_idx i = 0; i < w->nloc; i++)
            to2d(&w->fr, X(s, w->loc2mesh[i]), xy + 2 * i);
        w->dt = k->create();
        if (!w->dt)
            rc = NOF_ENOMEM;
    }
    if (!rc && (rc = k->insert_points(w->dt, xy, w->nloc, of)))
        rc = fw_fail(w, rc, "triangulation of its boundary points");
    for (nof_idx i = 0; i < w->nloc && !rc; i++)
        if (of[i] != i)
            rc = h->fail(s->st, NOF_EGEOM, "facet %d: points %d and %d coincide in its plane",
                         (int)w->F->id, (int)w->loc2mesh[of[i]], (int)w->loc2mesh[i]);
    free(xy);
    free(of);
    if (rc == NOF_ENOMEM)
        return h->fail(s->st, rc, "out of memory");
    /* the sub-segments */
    for (nof_idx i = 0; i < ninc && !rc; i++) {
        const plc_edge *e = s->e + inc[i].edge;
        nof_idx prev = local_of(w, e->a);
        for (nof_idx q = 0; q <= e->n && !rc; q++) {
            nof_idx next = local_of(w, q < e->n ? s->pts[e->off + q] : e->b);
            if ((rc = k->insert_segment(w->dt, prev, next, (int32_t)inc[i].edge)))
                rc = fw_fail(w, rc, "its edges cross in its plane");
            prev = next;
        }
    }
    if (!rc && k->nvertices(w->dt) != w->nloc)
        rc = h->fail(s->st, NOF_EGEOM, "facet %d: its edges cross in its plane", (int)w->F->id);
    if (rc)
        return rc;
    /* inside: the side of the facet's own triangle at each bounding sub-segment */
    for (int pass = 0; pass < 2; pass++)
        for (nof_idx i = 0; i < ninc; i++) {
            if (inc[i].third == NOF_NONE)
                continue;
            const plc_edge *e = s->e + inc[i].edge;
            double c2[2];
            to2d(&w->fr, X(s, inc[i].third), c2);
            nof_idx prev = local_of(w, e->a);
            for (nof_idx q = 0; q <= e->n; q++) {
                nof_idx next = local_of(w, q < e->n ? s->pts[e->off + q] : e->b);
                nof_idx he = k->find_edge(w->dt, prev, next);
                if (he == NOF_NONE)
                    return h->fail(s->st, NOF_EGEOM, "facet %d: a vertex lies on its edge (%d, "
                                   "%d)", (int)w->F->id, (int)e->a, (int)e->b);
                double o = h->pred->orient2d(k->vertex_xy(w->dt, prev), k->vertex_xy(w->dt, next), c2);
                if (o == 0)
                    return h->fail(s->st, NOF_EGEOM, "facet %d is degenerate at edge (%d, %d)",
                                   (int)w->F->id, (int)e->a, (int)e->b);
                nof_idx tin = o > 0 ? he / 3 : k->neighbor(w->dt, he) / 3;
                nof_idx tout = o > 0 ? k->neighbor(w->dt, he) / 3 : he / 3;
                nof_idx t = pass == 0 ? tin : tout;
                int32_t want = pass == 0 ? INSIDE : OUTSIDE, have = k->tri_label(w->dt, t);
                if (have == 0)
                    k->flood_label(w->dt, t, want);
                else if (have != want)
                    return h->fail(s->st, NOF_EGEOM, "facet %d: its polygon is not simple in its "
                                   "plane", (int)w->F->id);
                prev = next;
            }
        }
    /* areas enclosed by shared edges only are inside */
    for (nof_idx t = 0; t < k->ntriangles(w->dt); t++)
        if (!k->is_infinite(w->dt, t) && k->tri_label(w->dt, t) == 0)
            k->flood_label(w->dt, t, INSIDE);
    return 0;
}

static void vertex3d(const facet_work *w, nof_idx v, double *x)
{
    if (v < w->nloc)
        memcpy(x, X(w->s, w->loc2mesh[v]), 3 * sizeof *x);
    else
        memcpy(x, w->newxyz + 3 * (size_t)(v - w->nloc), 3 * sizeof *x);
}

/* May a point at xy be inserted for triangle t?  Only strictly inside the facet, not on a
 * vertex or a sub-segment, and (when `check_encroach`) not inside the diametral circle
 * of a sub-segment on its cavity's boundary. */
static int insertable(facet_work *w, nof_idx t, const double *xy, int check_encroach, int *rc)
{
    const nof_host *h = w->s->h;
    const nof_dt2_api *k = h->dt2;
    if (!isfinite(xy[0]) || !isfinite(xy[1]))
        return 0;
    if ((*rc = k->cavity(w->dt, xy, t, &w->cav)))
        return 0;
    if (w->cav.where == NOF_DT2_ON_VERTEX || w->cav.where == NOF_DT2_OUTSIDE ||
        w->cav.split_a != NOF_NONE || w->cav.ntri == 0)
        return 0;
    for (nof_idx i = 0; i < w->cav.ntri; i++)
        if (k->is_infinite(w->dt, w->cav.tri[i]) || k->tri_label(w->dt, w->cav.tri[i]) != INSIDE)
            return 0;
    if (!check_encroach)
        return 1;
    for (nof_idx i = 0; i < w->cav.nedge; i++) {
        nof_idx he = w->cav.edge[i];
        if (!k->edge_locked(w->dt, he, NULL, NULL))
            continue;
        nof_idx a = k->tri_vertex(w->dt, he / 3, (he % 3 + 1) % 3),
                b = k->tri_vertex(w->dt, he / 3, (he % 3 + 2) % 3);
        if (a < 0 || b < 0)
            continue;
        if (h->pred->in_diametral(2, k->vertex_xy(w->dt, a), k->vertex_xy(w->dt, b), xy) > 0)
            return 0;
    }
    return 1;
}

static int insert_at(facet_work *w, nof_idx t, const double *xy)
{
    const nof_dt2_api *k = w->s->h->dt2;
    double x[3];
    to3d(&w->fr, xy, x);
    if (w->s->added >= w->s->budget)
        return w->s->h->fail(w->s->st, NOF_EALGO, "the surface needs more than maxpoints = %lld "
                             "new points", (long long)w->s->budget);
    if (nof_array_reserve((void **)&w->newxyz, &w->new_cap, w->nnew + 1, 3 * sizeof *w->newxyz))
        return w->s->h->fail(w->s->st, NOF_ENOMEM, "out of memory");
    nof_dt2_insert_info info;
    int rc = k->insert(w->dt, xy, t, &info);
    if (rc)
        return fw_fail(w, rc, "refinement");
    if (info.vertex != w->nloc + w->nnew)
        return w->s->h->fail(w->s->st, NOF_EALGO, "facet %d: refinement point not inserted",
                             (int)w->F->id);
    memcpy(w->newxyz + 3 * (size_t)w->nnew++, x, sizeof x);
    w->s->added++;
    return 0;
}

/* Delaunay refinement of the inside triangles, sweeping the slots until none is bad. */
static int facet_refine(facet_work *w)
{
    surf *s = w->s;
    const nof_dt2_api *k = s->h->dt2;
    nof_idx *good = NULL, good_cap = 0; /* per slot: the vertices it was found good with */
    int rc = 0;
    for (int changed = 1; changed && !rc;) {
        changed = 0;
        for (nof_idx t = 0; t < k->ntriangles(w->dt) && !rc; t++) {
            if (k->is_infinite(w->dt, t) || k->tri_label(w->dt, t) != INSIDE)
                continue;
            nof_idx v[3];
            for (int i = 0; i < 3; i++)
                v[i] = k->tri_vertex(w->dt, t, i);
            if (t < good_cap / 3 && !memcmp(good + 3 * (size_t)t, v, sizeof v))
                continue; /* unchanged since it was found good */
            nof_idx old_cap = good_cap;
            if (nof_array_reserve((void **)&good, &good_cap, 3 * (t + 1), sizeof *good)) {
                rc = s->h->fail(s->st, NOF_ENOMEM, "out of memory");
                break;
            }
            memset(good + old_cap, 0xff, (size_t)(good_cap - old_cap) * sizeof *good);
            memset(good + 3 * (size_t)t, 0xff, 3 * sizeof *good);
            const double *p[3];
            double x3[3][3];
            for (int i = 0; i < 3; i++) {
                p[i] = k->vertex_xy(w->dt, v[i]);
                vertex3d(w, v[i], x3[i]);
            }
            double lmin = HUGE_VAL, lfree = 0, lcons = 0;
            for (int i = 0; i < 3; i++) {
                const double *a = p[(i + 1) % 3], *b = p[(i + 2) % 3];
                double l = hypot(a[0] - b[0], a[1] - b[1]);
                lmin = fmin(lmin, l);
                if (k->edge_locked(w->dt, 3 * t + i, NULL, NULL))
                    lcons = fmax(lcons, l);
                else
                    lfree = fmax(lfree, l);
            }
            double g[3];
            for (int q = 0; q < 3; q++)
                g[q] = (x3[0][q] + x3[1][q] + x3[2][q]) / 3;
            int too_large = lfree > lcons && size_below(s, w->F, g, lfree);
            /* circumcentre */
            double bx = p[1][0] - p[0][0], by = p[1][1] - p[0][1], cx = p[2][0] - p[0][0],
                   cy = p[2][1] - p[0][1], d = 2 * (bx * cy - by * cx);
            double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
            double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
            double cc[2] = {p[0][0] + ux, p[0][1] + uy}, R = hypot(ux, uy);
            int poor = s->quality > 0 && R > s->quality * lmin;
            int sphere = 0;
            if (!too_large && !poor) {
                /* the equatorial sphere must not reach a feature not incident to the facet */
                double c3[3];
                to3d(&w->fr, cc, c3);
                sphere = nearest(s, w->F->lfs, w->F->lfs_lb, box_dist(c3, w->F->lo, w->F->hi),
                                 w->F->nlfs, c3, R) < R;
            }
            if (!too_large && !poor && !sphere) {
                memcpy(good + 3 * (size_t)t, v, sizeof v);
                continue;
            }
            if (insertable(w, t, cc, 1, &rc)) {
                if ((rc = insert_at(w, t, cc)))
                    break;
                changed = 1;
                continue;
            }
            if (rc) {
                rc = fw_fail(w, rc, "refinement");
                break;
            }
            if (!too_large)
                continue; /* quality and spheres only where the circumcentre may go */
            double gc[2] = {(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
            if (!insertable(w, t, gc, 0, &rc)) {
                if (rc)
                    rc = fw_fail(w, rc, "refinement");
                continue;
            }
            if ((rc = insert_at(w, t, gc)))
                break;
            changed = 1;
        }
    }
    free(good);
    return rc;
}

/* The inside triangles as boundary entities of the facet, oriented as its reference
 * input triangle; the new points go into the mesh in kernel order. */
static int facet_output(facet_work *w, nof_idx **out, nof_idx *nout, nof_idx *cap)
{
    surf *s = w->s;
    const nof_host *h = s->h;
    const nof_dt2_api *k = h->dt2;
    nof_idx *newid = malloc((size_t)(w->nnew ? w->nnew : 1) * sizeof *newid);
    if (!newid)
        return h->fail(s->st, NOF_ENOMEM, "out of memory");
    for (nof_idx i = 0; i < w->nnew; i++)
        if (h->mesh_add_point(s->m, w->newxyz + 3 * (size_t)i, NOF_LAYER_NONE, NOF_NONE,
                              NOF_PF_BOUNDARY | NOF_PF_STEINER, &newid[i])) {
            free(newid);
            return h->fail(s->st, NOF_ENOMEM, "out of memory");
        }
    const nof_idx *rt = w->F->tri + 3 * w->F->ref;
    double ab[3], ac[3], nin[3], nfr[3];
    sub3(X(s, rt[1]), X(s, rt[0]), ab);
    sub3(X(s, rt[2]), X(s, rt[0]), ac);
    cross3(ab, ac, nin);
    frame_normal(&w->fr, nfr);
    int flip = dot3(nin, nfr) < 0;
    for (nof_idx t = 0; t < k->ntriangles(w->dt); t++) {
        if (k->is_infinite(w->dt, t) || k->tri_label(w->dt, t) != INSIDE)
            continue;
        if (nof_array_reserve((void **)out, cap, *nout + 1, 3 * sizeof **out)) {
            free(newid);
            return h->fail(s->st, NOF_ENOMEM, "out of memory");
        }
        nof_idx *o = *out + 3 * (size_t)(*nout)++;
        for (int i = 0; i < 3; i++) {
            nof_idx v = k->tri_vertex(w->dt, t, flip ? 2 - i : i);
            o[i] = v < w->nloc ? w->loc2mesh[v] : newid[v - w->nloc];
        }
    }
    free(newid);
    return 0;
}


/* A flat facet at an acute wedge with a strip facet: a row of points at the strip width
 * from the common edge, one beside each edge point, so that the triangles on both sides of
 * the edge have matching widths (each one's equatorial sphere then holds none of the other
 * facet's points, whatever the angle). */
static int facet_acute_rows(facet_work *w, const incidence *inc, nof_idx ninc)
{
    surf *s = w->s;
    const nof_dt2_api *k = s->h->dt2;
    for (nof_idx i = 0; i < ninc; i++) {
        const plc_edge *e = s->e + inc[i].edge;
        double width = HUGE_VAL, ug[3];
        nof_idx added = 0;
        for (nof_idx q = first_wedge(s, inc[i].edge); q < s->nwedges &&
             s->wedges[q].edge == inc[i].edge; q++)
            if (!s->wedges[q].other_strip && s->wedges[q].other.facet == inc[i].facet)
                width = fmin(width, s->f[s->wedges[q].strip.facet].strip_w);
        if (width == HUGE_VAL || !into_facet(s, e, inc + i, ug))
            continue;
        for (nof_idx q = 0; q <= e->n + 1; q++) {
            nof_idx id = q == 0 ? e->a : q <= e->n ? s->pts[e->off + q - 1] : e->b;
            double x[3], xy[2];
            for (int c = 0; c < 3; c++)
                x[c] = ug[c] == 0 ? X(s, id)[c] : X(s, id)[c] + width * ug[c];
            to2d(&w->fr, x, xy);
            /* start the walk at the edge's sub-segment next to the point */
            nof_idx v = local_of(w, id), t = NOF_NONE;
            nof_idx nb = local_of(w, q <= e->n ? (q < e->n ? s->pts[e->off + q] : e->b)
                                                : s->pts[e->off + e->n - 1]);
            if (e->n == 0)
                nb = local_of(w, id == e->a ? e->b : e->a);
            if (v != NOF_NONE && nb != NOF_NONE) {
                nof_idx he = k->find_edge(w->dt, v, nb);
                if (he != NOF_NONE)
                    t = k->tri_label(w->dt, he / 3) == INSIDE ? he / 3 : k->neighbor(w->dt, he) / 3;
            }
            if (t == NOF_NONE || k->is_infinite(w->dt, t))
                continue;
            int rc = 0;
            if (insertable(w, t, xy, 1, &rc)) {
                if ((rc = insert_at(w, t, xy)))
                    return rc;
                added++;
            } else if (rc)
                return fw_fail(w, rc, "a row at an acute edge");
        }
        s->h->log(s->st, NOF_LOG_DEBUG, "facet %d: %d of %d row points at the acute edge (%d, "
                  "%d), %g from it", (int)w->F->id, (int)added, (int)e->n + 2, (int)e->a,
                  (int)e->b, width);
    }
    return 0;
}

/* Extruded facets (surface_strips.h): the shape of each, its size (the smallest of the
 * size function at its vertices and input triangles' centroids), and per shape the number
 * of strips, so that every facet of one shape and both ends of each agree. */
enum { STRIP_LFS_PERCENT = 65 };
#define STRIP_LFS (STRIP_LFS_PERCENT / 100.0)

/* Strip facets at acute wedges with each other (a star prism's tips, chained around it):
 * in a triangle of width a on one side lies a point of the other side's line at distance w
 * when w < a cos t, and so on outwards, unless both sides have their lines at the same
 * distances from the edge.  So every facet of such a chain gets the chain's narrowest
 * width w0 as a mirrored spacing (lines at k w0 from both of its edges), and the spacing
 * along the lines is at most w0. */
static int strips_match_acute(surf *s)
{
    nof_idx *up = malloc((size_t)(s->nf ? s->nf : 1) * sizeof *up);
    double *w0 = malloc((size_t)(s->nf ? s->nf : 1) * sizeof *w0);
    uint8_t *in = calloc((size_t)(s->nf ? s->nf : 1), 1);
    if (!up || !w0 || !in) {
        free(up);
        free(w0);
        free(in);
        return s->h->fail(s->st, NOF_ENOMEM, "out of memory");
    }
    for (nof_idx fi = 0; fi < s->nf; fi++)
        up[fi] = fi;
    for (nof_idx q = 0; q < s->nwedges; q++)
        if (s->wedges[q].other_strip) {
            nof_idx f = s->wedges[q].strip.facet, g = s->wedges[q].other.facet;
            nof_idx a = uf_find(up, f), b = uf_find(up, g);
            up[a > b ? a : b] = a < b ? a : b;
            in[f] = in[g] = 1;
        }
    /* facets of one shape share their lines: one chain */
    for (nof_idx fi = 0; fi < s->nf; fi++)
        for (nof_idx gi = fi + 1; gi < s->nf && in[fi]; gi++)
            if (s->f[gi].strip && nof3d_strip_same_lines(&s->f[gi].shape, &s->f[fi].shape)) {
                nof_idx a = uf_find(up, fi), b = uf_find(up, gi);
                up[a > b ? a : b] = a < b ? a : b;
                in[gi] = 1;
            }
    for (nof_idx fi = 0; fi < s->nf; fi++)
        w0[fi] = HUGE_VAL;
    for (nof_idx fi = 0; fi < s->nf; fi++)
        if (in[fi]) {
            nof_idx r = uf_find(up, fi);
            w0[r] = fmin(w0[r], s->f[fi].strip_w);
        }
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        facet *F = s->f + fi;
        if (!in[fi])
            continue;
        double w = w0[uf_find(up, fi)], W = nof3d_strip_width(&F->shape);
        F->shape.mirror_frac = w / W;
        F->strip_m = nof3d_strip_mirror_count(F->shape.mirror_frac);
        F->strip_w = w;
        F->strip_s = fmin(F->strip_s, w);
    }
    free(up);
    free(w0);
    free(in);
    return 0;
}

static void strips_prepare(surf *s)
{
    /* a strip cannot be refined later without leaving its exact planes, so its size always
     * keeps the equatorial spheres clear of non-incident features (the sphere argument's
     * factor), whatever looser factor the flat facets use */
    double c = s->c;
    s->c = fmin(c, STRIP_LFS);
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        facet *F = s->f + fi;
        F->strip = nof3d_strip_detect(s->m->xyz, F->vert, F->nvert, &F->shape);
        if (!F->strip)
            continue;
        double h = HUGE_VAL;
        for (nof_idx q = 0; q < F->nvert; q++)
            h = fmin(h, size_at(s, F->lfs, F->nlfs, X(s, F->vert[q])));
        for (nof_idx q = 0; q < F->ntri; q++) {
            double g[3] = {0, 0, 0};
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++)
                    g[k] += X(s, F->tri[3 * q + i])[k] / 3;
            h = fmin(h, size_at(s, F->lfs, F->nlfs, g));
        }
        /* legs of h / sqrt 2: the strips' right triangles then have edges of at most h */
        F->strip_s = h * M_SQRT1_2;
    }
    s->c = c;
    for (nof_idx fi = 0; fi < s->nf; fi++) {
        facet *F = s->f + fi;
        if (!F->strip || F->strip_m)
            continue;
        double h = HUGE_VAL;
        for (nof_idx gi = fi; gi < s->nf; gi++) {
            const facet *G = s->f + gi;
            if (G->strip && nof3d_strip_same_lines(&G->shape, &F->shape))
                h = fmin(h, G->strip_s);
        }
        double w = nof3d_strip_width(&F->shape);
        double m = ceil(w / h);
        nof_idx nm = !(m >= 1) ? 1 : m > 1e6 ? 1000000 : (nof_idx)m;
        for (nof_idx gi = fi; gi < s->nf; gi++) {
            facet *G = s->f + gi;
            if (G->strip && nof3d_strip_same_lines(&G->shape, &F->shape)) {
                G->strip_m = nm;
                G->strip_w = w / (double)nm;
                /* along the lines at most the strips' width: the diametral spheres of the
                 * fold edges on the lines then hold no point of the next line */
                G->strip_s = fmin(G->strip_s, G->strip_w);
            }
        }
    }
}

static const double *sort_xyz;
static int sort_axis;
static int cmp_along_axis(const void *x, const void *y)
{
    double p = sort_xyz[3 * (size_t)*(const nof_idx *)x + sort_axis];
    double q = sort_xyz[3 * (size_t)*(const nof_idx *)y + sort_axis];
    return p < q ? -1 : p > q;
}

/* An extruded facet as exact strips: its boundary points sorted onto the m+1 lines, the
 * interior lines filled at the strips' spacing, every strip zipped (Delaunay in its plane),
 * oriented as the reference input triangle. */
static int strip_facet_output(surf *s, const facet *F, const incidence *inc, nof_idx ninc,
                              nof_idx **out, nof_idx *nout, nof_idx *cap)
{
    const nof_host *h = s->h;
    const nof3d_strip_shape *sh = &F->shape;
    nof_idx m = F->strip_m, nb = F->nvert;
    for (nof_idx i = 0; i < ninc; i++)
        nb += s->e[inc[i].edge].n;
    double len = sh->dmax - sh->dmin, nd = ceil(len / F->strip_s);
    nof_idx ninner = !(nd >= 1) ? 1 : nd > 1e7 ? 10000000 : (nof_idx)nd;
    /* lines: line k holds ids lin[start[k] .. start[k] + cnt[k]) */
    size_t total = (size_t)nb + (size_t)(m > 1 ? m - 1 : 0) * ninner;
    nof_idx *lin = malloc((total ? total : 1) * sizeof *lin);
    nof_idx *line_of = malloc((size_t)(nb ? nb : 1) * sizeof *line_of);
    nof_idx *bid = malloc((size_t)(nb ? nb : 1) * sizeof *bid);
    size_t *start = calloc((size_t)m + 2, sizeof *start);
    nof_idx *tri = NULL;
    int rc = lin && line_of && bid && start ? 0 : h->fail(s->st, NOF_ENOMEM, "out of memory");
    nof_idx n = 0;
    if (!rc) {
        memcpy(bid, F->vert, (size_t)F->nvert * sizeof *bid);
        n = F->nvert;
        for (nof_idx i = 0; i < ninc; i++) {
            const plc_edge *e = s->e + inc[i].edge;
            memcpy(bid + n, s->pts + e->off, (size_t)e->n * sizeof *bid);
            n += e->n;
        }
    }
    int c0 = (sh->axis + 1) % 3, c1 = (sh->axis + 2) % 3;
    for (nof_idx i = 0; i < n && !rc; i++) {
        const double *x = X(s, bid[i]);
        nof_idx k = NOF_NONE;
        for (nof_idx q = 0; q <= m; q++) {
            double y[3];
            nof3d_strip_line_point(sh, q, m, x[sh->axis], y);
            if (y[c0] == x[c0] && y[c1] == x[c1]) {
                k = q;
                break;
            }
        }
        if (k == NOF_NONE)
            rc = h->fail(s->st, NOF_EALGO, "facet %d: boundary point %d is on none of its strip "
                         "lines", (int)F->id, (int)bid[i]);
        else
            line_of[i] = k;
    }
    for (nof_idx i = 0; i < n && !rc; i++)
        start[line_of[i] + 1]++;
    for (nof_idx k = 1; k < m && !rc; k++)
        start[k + 1] += ninner - 1;
    for (nof_idx k = 0; k <= m && !rc; k++)
        start[k + 1] += start[k];
    size_t *fill = NULL;
    if (!rc && !(fill = malloc(((size_t)m + 1) * sizeof *fill)))
        rc = h->fail(s->st, NOF_ENOMEM, "out of memory");
    if (!rc) {
        memcpy(fill, start, ((size_t)m + 1) * sizeof *fill);
        for (nof_idx i = 0; i < n; i++)
            lin[fill[line_of[i]]++] = bid[i];
        for (nof_idx k = 1; k < m && !rc; k++)
            for (nof_idx j = 1; j < ninner && !rc; j++) {
                double x[3], d = sh->dmin + ((double)j / (double)ninner) * len;
                nof3d_strip_line_point(sh, k, m, d, x);
                nof_idx id;
                if (!(rc = push_point(s, x, &id)))
                    lin[fill[k]++] = id;
            }
    }
    free(fill);
    /* the lines sorted along the axis, from dmin to dmax */
    sort_xyz = s->m->xyz;
    sort_axis = sh->axis;
    for (nof_idx k = 0; k <= m && !rc; k++) {
        nof_idx *L = lin + start[k], cnt = (nof_idx)(start[k + 1] - start[k]);
        qsort(L, (size_t)cnt, sizeof *L, cmp_along_axis);
        if (cnt < 2 || X(s, L[0])[sh->axis] != sh->dmin || X(s, L[cnt - 1])[sh->axis] != sh->dmax)
            rc = h->fail(s->st, NOF_EALGO, "facet %d: strip line %d does not span the facet",
                         (int)F->id, (int)k);
    }
    if (!rc && !(tri = malloc(3 * (total ? total : 1) * sizeof *tri)))
        rc = h->fail(s->st, NOF_ENOMEM, "out of memory");
    const nof_idx *rt = F->tri + 3 * F->ref;
    double ab[3], ac[3], nin[3];
    sub3(X(s, rt[1]), X(s, rt[0]), ab);
    sub3(X(s, rt[2]), X(s, rt[0]), ac);
    cross3(ab, ac, nin);
    for (nof_idx k = 0; k < m && !rc; k++) {
        nof_idx nt = nof3d_strip_zip(h, s->m->xyz, sh->axis, lin + start[k],
                                     (nof_idx)(start[k + 1] - start[k]), lin + start[k + 1],
                                     (nof_idx)(start[k + 2] - start[k + 1]), tri);
        if (nof_array_reserve((void **)out, cap, *nout + nt, 3 * sizeof **out)) {
            rc = h->fail(s->st, NOF_ENOMEM, "out of memory");
            break;
        }
        for (nof_idx t = 0; t < nt; t++) {
            nof_idx *o = *out + 3 * (size_t)(*nout)++;
            memcpy(o, tri + 3 * t, 3 * sizeof *o);
            double u[3], v[3], nt3[3];
            sub3(X(s, o[1]), X(s, o[0]), u);
            sub3(X(s, o[2]), X(s, o[0]), v);
            cross3(u, v, nt3);
            if (dot3(nt3, nin) < 0) {
                nof_idx tmp = o[1];
                o[1] = o[2];
                o[2] = tmp;
            }
        }
    }
    free(lin);
    free(line_of);
    free(bid);
    free(start);
    free(tri);
    return rc;
}

static int cmp_inc_facet(const void *x, const void *y)
{
    const incidence *p = x, *q = y;
    if (p->facet != q->facet)
        return p->facet < q->facet ? -1 : 1;
    return p->edge < q->edge ? -1 : p->edge > q->edge;
}

static int surface_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 3)
        return h->fail(st, NOF_EUNSUP, "3d-surface needs a 3D geometry (the mesh is %dD)", (int)m->dim);
    if (m->ne > 0 || m->ncell > 0)
        return h->fail(st, NOF_EINVAL, "3d-surface works on a PLC: the mesh already has elements");
    if (m->nb == 0)
        return h->fail(st, NOF_EINVAL, "3d-surface needs a geometry with facets (no boundary "
                       "triangles)");
    double t0 = h->wtime();
    surf s = {.h = h, .st = st, .m = m, .c = h->param_real(st, P_LFS), .edge_cap = HUGE_VAL,
              .g = h->param_real(st, P_GRADING), .quality = h->param_real(st, P_QUALITY),
              .budget = h->param_int(st, P_MAXPOINTS), .np0 = m->np};
    s.mark = malloc((size_t)(m->np ? m->np : 1));
    nof_idx *out = NULL, nout = 0, ocap = 0;
    nof_idx *outfacet = NULL, ofcap = 0;
    int rc = s.mark ? 0 : h->fail(st, NOF_ENOMEM, "out of memory");
    if (!rc)
        rc = build_facets(&s);
    if (!rc)
        rc = build_edges(&s);
    if (!rc && h->param_bool(st, P_HGLOB) && !(rc = facet_regions(&s)))
        facet_hglob(&s);
    for (nof_idx fi = 0; fi < s.nf && !rc; fi++) {
        facet *F = s.f + fi;
        memset(s.mark, 0, (size_t)s.np0);
        for (nof_idx q = 0; q < F->nvert; q++)
            s.mark[F->vert[q]] = 1;
        if (untouched_prims(&s, &F->lfs, &F->nlfs) || sort_by_box_distance(&s, F))
            rc = h->fail(st, NOF_ENOMEM, "out of memory");
    }
    if (!rc)
        strips_prepare(&s);
    if (!rc && !(rc = acute_wedges(&s)))
        rc = strips_match_acute(&s);
    if (!rc)
        rc = discretise_edges(&s);
    nof_idx nedgepts = s.npts;
    if (!rc)
        qsort(s.inc, (size_t)s.ninc, sizeof *s.inc, cmp_inc_facet);
    for (nof_idx fi = 0, i0 = 0; fi < s.nf && !rc; fi++) {
        nof_idx i1 = i0;
        while (i1 < s.ninc && s.inc[i1].facet == fi)
            i1++;
        facet_work w = {.s = &s, .F = s.f + fi};
        frame_make(&s, w.F, &w.fr);
        nof_idx before = nout;
        if (w.F->strip) {
            rc = strip_facet_output(&s, w.F, s.inc + i0, i1 - i0, &out, &nout, &ocap);
            if (!rc)
                h->log(st, NOF_LOG_DEBUG, "facet %d (marker %d): %d strips, %d triangles",
                       (int)w.F->id, (int)w.F->marker, (int)w.F->strip_m, (int)(nout - before));
            if (!rc && nof_array_reserve((void **)&outfacet, &ofcap, nout, sizeof *outfacet))
                rc = h->fail(st, NOF_ENOMEM, "out of memory");
            for (nof_idx q = before; q < nout && !rc; q++)
                outfacet[q] = fi;
            i0 = i1;
            continue;
        }
        rc = facet_cdt(&w, s.inc + i0, i1 - i0);
        if (!rc)
            rc = facet_acute_rows(&w, s.inc + i0, i1 - i0);
        if (!rc)
            rc = facet_refine(&w);
        if (!rc)
            rc = facet_output(&w, &out, &nout, &ocap);
        if (!rc)
            h->log(st, NOF_LOG_DEBUG, "facet %d (marker %d, regions %d|%d, hglob %g): %d "
                   "triangles, %d interior points", (int)w.F->id, (int)w.F->marker,
                   (int)w.F->sizing_side[0], (int)w.F->sizing_side[1], w.F->hglob,
                   (int)(nout - before), (int)w.nnew);
        if (!rc && nof_array_reserve((void **)&outfacet, &ofcap, nout, sizeof *outfacet))
            rc = h->fail(st, NOF_ENOMEM, "out of memory");
        for (nof_idx q = before; q < nout && !rc; q++)
            outfacet[q] = fi;
        if (w.dt)
            h->dt2->destroy(w.dt);
        h->dt2->cavity_free(&w.cav);
        free(w.loc2mesh);
        free(w.newxyz);
        h->progress(st, (double)(fi + 1) / (double)s.nf);
        i0 = i1;
    }
    /* the new surface replaces the facet triangles */
    if (!rc) {
        m->nb = 0;
        for (nof_idx q = 0; q < nout && !rc; q++) {
            const facet *F = s.f + outfacet[q];
            if (h->mesh_add_boundary(m, out + 3 * q, F->marker, F->left, F->right, F->flags, NULL))
                rc = h->fail(st, NOF_ENOMEM, "out of memory");
            else
                m->bfacet[m->nb - 1] = F->id;
        }
    }
    if (!rc) {
        h->log(st, NOF_LOG_INFO, "%d surface triangles on %d facets, %lld new points (%d on "
               "%d PLC edges) (%.3f s)", (int)m->nb, (int)s.nf, (long long)s.added,
               (int)nedgepts, (int)s.ne, h->wtime() - t0);
        h->report(st, "surface_triangles", m->nb);
        h->report(st, "points_added", (double)s.added);
        h->report(st, "edge_points", nedgepts);
    }
    for (nof_idx fi = 0; fi < s.nf; fi++) {
        free(s.f[fi].tri);
        free(s.f[fi].vert);
        free(s.f[fi].lfs);
        free(s.f[fi].lfs_lb);
    }
    free(s.f);
    free(s.pr);
    free(s.e);
    free(s.inc);
    free(s.wedges);
    free(s.pts);
    free(s.mark);
    free(out);
    free(outfacet);
    return rc;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "3d-surface",
    .version = "1.0",
    .summary = "conforming surface mesh of a 3D PLC: every facet triangulated in its plane "
               "with graded sizes (hglob, local feature size), shared edges split alike",
    .dims = NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = surface_run,
};

NOF_PLUGIN_DEFINE(plugin)
