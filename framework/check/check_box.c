/* Box-method certificate.
 *
 * 2D: the coupling of an edge inside a region is (cot a + cot b) / 2 = |dual| / |e|; its
 * exact sign is that of -incircle of the two triangles.  At a region boundary the control
 * volumes are clipped, so each side contributes cot / 2 on its own, with the exact sign
 * of -in_diametral of its apex.  The kite between an edge and its dual has the area
 * coupling |e|^2 / 2; summed with signs these kites tile each region exactly, so the sum
 * of their absolute values equals the region's area iff no kite is negative: that sum is
 * the control volume a Box-method code integrates, reported against the area.
 *
 * 3D: the coupling |dual face| / |e| of edge ij in region R is the signed area of the
 * part of its Voronoi face in R's tetrahedra (from circumcentres, not the cotangent
 * formula: in 3D that is the finite-element coupling, which a Delaunay mesh does not keep
 * positive), in floating point (not exact: see docs/check.md); a sum below -1e-10 of its
 * terms' magnitude (plus 64 ulps of the edge length, for couplings that are exactly zero)
 * counts as negative. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"

#define NOMEM(c) nof_error_set((c)->err, NOF_ENOMEM, "check: out of memory")

static int region_index(chk_ctx *c, int32_t reg)
{
    nof_check_report *r = c->r;
    int lo = 0, hi = r->nregions;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (r->regions[mid].region < reg)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < r->nregions && r->regions[lo].region == reg ? lo : -1;
}

/* Each region's measure from the geometry: the exact sum over the segments / facets that
 * bound it, oriented by the side it lies on (only when the sides are known). */
static int region_geometry_measures(chk_ctx *c)
{
    nof_check_report *r = c->r;
    const nof_mesh *g = c->o->geometry;
    if (!g || !g->bregion || r->nregions == 0)
        return 0;
    int d = g->dim, known = 0;
    chk_acc *acc = malloc((size_t)r->nregions * sizeof *acc);
    if (!acc)
        return NOMEM(c);
    for (int k = 0; k < r->nregions; k++)
        chk_acc_init(&acc[k]);
    for (nof_idx j = 0; j < g->nb; j++)
        for (int side = 0; side < 2; side++) {
            int k = g->bregion[2 * j + side] == NOF_NONE
                        ? -1
                        : region_index(c, g->bregion[2 * j + side]);
            if (k < 0)
                continue;
            known = 1;
            const double *a = g->xyz + (size_t)d * g->bverts[(size_t)d * j];
            const double *b = g->xyz + (size_t)d * g->bverts[(size_t)d * j + 1];
            if (d == 2) /* left of a->b: counter-clockwise around the region */
                chk_acc_add_cross2(&acc[k], a, b, side == 0 ? 1 : -1);
            else /* the normal points into side 0: inward there */
                chk_acc_add_triple3(&acc[k], a, b, g->xyz + 3 * (size_t)g->bverts[3 * (size_t)j + 2],
                                    side == 0 ? -1 : 1);
        }
    for (int k = 0; k < r->nregions && known; k++)
        r->regions[k].geometry_measure = chk_acc_value(&acc[k]) / (d == 2 ? 2.0 : 6.0);
    free(acc);
    return 0;
}

/* The table of regions present in the mesh, sorted by id (shared with the quality). */
static int build_regions(chk_ctx *c)
{
    nof_check_report *r = c->r;
    if (r->regions)
        return 0;
    /* the distinct ids, kept sorted as they are met (a mesh has a few regions; runs of
     * one id are skipped at the cost of a comparison) */
    int32_t *ids = NULL;
    int n = 0, cap = 0;
    for (int64_t t = 0; t < c->nt; t++) {
        int32_t id = c->treg[t];
        if (t > 0 && id == c->treg[t - 1])
            continue;
        int lo = 0, hi = n;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (ids[mid] < id)
                lo = mid + 1;
            else
                hi = mid;
        }
        if (lo < n && ids[lo] == id)
            continue;
        if (n == cap) {
            int32_t *g = realloc(ids, (size_t)(cap = cap ? 2 * cap : 16) * sizeof *g);
            if (!g) {
                free(ids);
                return NOMEM(c);
            }
            ids = g;
        }
        memmove(ids + lo + 1, ids + lo, (size_t)(n - lo) * sizeof *ids);
        ids[lo] = id;
        n++;
    }
    r->regions = calloc((size_t)n + 1, sizeof *r->regions);
    if (!r->regions) {
        free(ids);
        return NOMEM(c);
    }
    r->nregions = n;
    for (int k = 0; k < n; k++)
        r->regions[k].region = ids[k];
    free(ids);
    for (int k = 0; k < n; k++) {
        r->regions[k].geometry_measure = NAN;
        for (int32_t q = 0; q < c->m->nregions; q++)
            if (c->m->regions[q].id == r->regions[k].region) {
                const nof_region_info *ri = &c->m->regions[q];
                snprintf(r->regions[k].name, sizeof r->regions[k].name, "%s",
                         ri->name ? ri->name : "");
                snprintf(r->regions[k].material, sizeof r->regions[k].material, "%s",
                         ri->material ? ri->material : "");
            }
    }
    int rc = region_geometry_measures(c);
    if (rc)
        return rc;
    for (int64_t t = 0; t < c->nt; t++) {
        nof_check_region *g = &r->regions[region_index(c, c->treg[t])];
        g->elements++;
        if (c->tsign[t] != 0) {
            const nof_idx *v = c->tv + t * c->nv;
            double m;
            if (c->dim == 2) {
                const double *a = chk_point(c, v[0]), *b = chk_point(c, v[1]),
                             *cc = chk_point(c, v[2]);
                m = 0.5 * ((b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0]));
            } else {
                const double *a = chk_point(c, v[0]);
                double u[3], w[3], x[3];
                for (int k = 0; k < 3; k++) {
                    u[k] = chk_point(c, v[1])[k] - a[k];
                    w[k] = chk_point(c, v[2])[k] - a[k];
                    x[k] = chk_point(c, v[3])[k] - a[k];
                }
                /* positive tetrahedra have det[u w x] < 0 (orient3d convention) */
                m = -(u[0] * (w[1] * x[2] - w[2] * x[1]) - u[1] * (w[0] * x[2] - w[2] * x[0]) +
                      u[2] * (w[0] * x[1] - w[1] * x[0])) / 6.0;
            }
            g->measure += m;
        }
    }
    return 0;
}

int chk_regions(chk_ctx *c) { return build_regions(c); }
int chk_region_slot(chk_ctx *c, int32_t reg) { return region_index(c, reg); }

/* cot of the angle at p in the triangle (a, b, p) */
static double cot_at(const double *a, const double *b, const double *p)
{
    double u[2] = {a[0] - p[0], a[1] - p[1]}, w[2] = {b[0] - p[0], b[1] - p[1]};
    return (u[0] * w[0] + u[1] * w[1]) / fabs(u[0] * w[1] - u[1] * w[0]);
}

static void box2(chk_ctx *c)
{
    nof_check_report *r = c->r;
    double minc = INFINITY;
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (f->kind & CHK_FK_NONMANIFOLD)
            continue;
        const double *A = chk_point(c, f->v[0]), *B = chk_point(c, f->v[1]);
        double e2 = (B[0] - A[0]) * (B[0] - A[0]) + (B[1] - A[1]) * (B[1] - A[1]);
        int sides = f->t[1] >= 0 ? 2 : 1;
        if (sides == 2 && (c->tsign[f->t[0]] <= 0 || c->tsign[f->t[1]] <= 0))
            continue;
        if (sides == 1 && c->tsign[f->t[0]] <= 0)
            continue;
        r->box_edges++;
        if (sides == 2 && !(f->kind & CHK_FK_INTERFACE)) {
            const nof_idx *tv = c->tv + f->t[0] * 3;
            const double *p0 = chk_point(c, tv[f->f[0]]);
            const double *p1 = chk_point(c, c->tv[f->t[1] * 3 + f->f[1]]);
            double coupling = 0.5 * (cot_at(A, B, p0) + cot_at(A, B, p1));
            double s = -nof_incircle(chk_point(c, tv[0]), chk_point(c, tv[1]),
                                     chk_point(c, tv[2]), p1);
            nof_check_region *g = &r->regions[region_index(c, c->treg[f->t[0]])];
            g->box_volume += fabs(coupling) * e2 / 2.0;
            if (s < 0) {
                r->box_negative_interior++;
                g->negative_halves++;
                chk_flag(c, f->t[0], NOF_CHECK_F_BOX);
                chk_flag(c, f->t[1], NOF_CHECK_F_BOX);
                coupling = fmin(coupling, -0.0);
            } else {
                coupling = fmax(coupling, 0.0);
            }
            minc = fmin(minc, coupling);
            continue;
        }
        for (int s = 0; s < sides; s++) {
            int64_t t = f->t[s];
            const double *p = chk_point(c, c->tv[t * 3 + f->f[s]]);
            double half = 0.5 * cot_at(A, B, p);
            nof_check_region *g = &r->regions[region_index(c, c->treg[t])];
            g->box_volume += fabs(half) * e2 / 2.0;
            if (nof_in_diametral(2, A, B, p) > 0) {
                r->box_negative_halves++;
                g->negative_halves++;
                chk_flag(c, t, NOF_CHECK_F_BOX);
                half = fmin(half, -0.0);
            } else {
                half = fmax(half, 0.0);
            }
            minc = fmin(minc, half);
        }
    }
    r->box_min_coupling = isfinite(minc) ? minc : NAN;
    r->box_exact = 1;
}

typedef struct edge_part {
    nof_idx a, b;
    int32_t region;
    double w, mag;
    int64_t t;
} edge_part;

static int cmp_part(const void *x, const void *y)
{
    const edge_part *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    if (p->region != q->region)
        return p->region < q->region ? -1 : 1;
    return (p->t > q->t) - (p->t < q->t);
}

static int cmp_pair(const void *x, const void *y)
{
    const nof_idx *p = x, *q = y;
    if (p[0] != q[0])
        return p[0] < q[0] ? -1 : 1;
    return (p[1] > q[1]) - (p[1] < q[1]);
}

static void sub3(const double *p, const double *q, double *d)
{
    for (int k = 0; k < 3; k++)
        d[k] = p[k] - q[k];
}

static void cross3(const double *u, const double *v, double *w)
{
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

/* The piece of edge ij's Voronoi face inside one tetrahedron is the quadrilateral
 * (midpoint of ij, circumcentre of face ijk, of the tetrahedron, of face ijl); its area,
 * signed along ij (positive when the tetrahedron holds its circumcentre's side), summed
 * over a region's tetrahedra around ij, is that region's share of the dual face. */
static int box3(chk_ctx *c)
{
    nof_check_report *r = c->r;
    static const int E[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
    /* pieces indexed by tetrahedron and local edge; gathered per smallest vertex below
     * (a global sort of all pieces costs more than everything else) */
    edge_part *ep = malloc(((size_t)c->nt * 6 + 1) * sizeof *ep);
    if (!ep)
        return NOMEM(c);
    for (int64_t t = 0; t < c->nt; t++) {
        if (c->tsign[t] <= 0) {
            for (int e = 0; e < 6; e++)
                ep[t * 6 + e].a = NOF_NONE;
            continue;
        }
        const nof_idx *v = c->tv + t * 4;
        const double *P[4];
        for (int k = 0; k < 4; k++)
            P[k] = chk_point(c, v[k]);
        double off[3], L, det, ct[3], cf[4][3];
        chk_circumcentre(3, 4, P, off, &L, &det);
        for (int k = 0; k < 3; k++)
            ct[k] = P[0][k] + off[k];
        for (int f = 0; f < 4; f++) { /* circumcentre of the face opposite vertex f */
            const double *Q[3];
            for (int k = 0, q = 0; k < 4; k++)
                if (k != f)
                    Q[q++] = P[k];
            chk_circumcentre(3, 3, Q, off, &L, &det);
            for (int k = 0; k < 3; k++)
                cf[f][k] = Q[0][k] + off[k];
        }
        for (int e = 0; e < 6; e++) {
            int i = E[e][0], j = E[e][1], k = E[e][2], l = E[e][3];
            double m[3], d[3], a1[3], a2[3], a3[3], x1[3], x2[3], ki[3], li[3], kl[3];
            for (int q = 0; q < 3; q++) {
                m[q] = 0.5 * (P[i][q] + P[j][q]);
                d[q] = P[j][q] - P[i][q];
                a1[q] = cf[l][q] - m[q]; /* face ijk is opposite l */
                a2[q] = ct[q] - m[q];
                a3[q] = cf[k][q] - m[q]; /* face ijl is opposite k */
                ki[q] = P[k][q] - P[i][q];
                li[q] = P[l][q] - P[i][q];
            }
            cross3(a1, a2, x1);
            cross3(a2, a3, x2);
            cross3(ki, li, kl);
            double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double side = d[0] * kl[0] + d[1] * kl[1] + d[2] * kl[2];
            double area = 0.5 * ((x1[0] + x2[0]) * d[0] + (x1[1] + x2[1]) * d[1] +
                                 (x1[2] + x2[2]) * d[2]) / len;
            if (side < 0)
                area = -area;
            edge_part *p = &ep[t * 6 + e];
            nof_idx a = v[i], b = v[j];
            p->a = a < b ? a : b;
            p->b = a < b ? b : a;
            p->region = c->treg[t];
            p->w = area / len;
            p->mag = fabs(p->w);
            p->t = t;
        }
    }
    /* edges of boundary/interface faces: their dual faces are clipped there */
    int64_t nbe = 0;
    for (int64_t i = 0; i < c->nf; i++)
        nbe += (c->fc[i].kind & CHK_FK_BOUNDARY) ? 3 : 0;
    nof_idx *be = malloc(((size_t)nbe + 1) * 2 * sizeof *be);
    if (!be) {
        free(ep);
        return NOMEM(c);
    }
    nbe = 0;
    for (int64_t i = 0; i < c->nf; i++)
        if (c->fc[i].kind & CHK_FK_BOUNDARY) {
            const nof_idx *v = c->fc[i].v; /* sorted */
            nof_idx pairs[3][2] = {{v[0], v[1]}, {v[0], v[2]}, {v[1], v[2]}};
            memcpy(be + 2 * nbe, pairs, sizeof pairs);
            nbe += 3;
        }
    qsort(be, (size_t)nbe, 2 * sizeof *be, cmp_pair);
    double minc = INFINITY;
    edge_part *loc = NULL;
    int64_t cap = 0;
    for (nof_idx a = 0; a < c->np; a++) {
        int64_t n = 0;
        for (int64_t q = c->vstart[a]; q < c->vstart[a + 1]; q++)
            for (int e = 0; e < 6; e++) {
                const edge_part *p = &ep[c->vinc[q] * 6 + e];
                if (p->a != a)
                    continue;
                if (n == cap) {
                    int64_t nc = cap ? 2 * cap : 64;
                    edge_part *nl = nof_xrealloc_array(loc, (size_t)nc, sizeof *nl);
                    if (!nl) {
                        free(loc);
                        free(ep);
                        free(be);
                        return NOMEM(c);
                    }
                    loc = nl;
                    cap = nc;
                }
                loc[n++] = *p;
            }
        if (n > 1)
            qsort(loc, (size_t)n, sizeof *loc, cmp_part);
        for (int64_t i = 0; i < n;) {
            int64_t j = i;
            double w = 0.0, mag = 0.0;
            while (j < n && loc[j].b == loc[i].b && loc[j].region == loc[i].region) {
                w += loc[j].w;
                mag += loc[j].mag;
                j++;
            }
            const double *A = chk_point(c, a), *B = chk_point(c, loc[i].b);
            double d[3];
            sub3(B, A, d);
            double e2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            nof_check_region *g = &r->regions[region_index(c, loc[i].region)];
            g->box_volume += fabs(w) * e2 / 3.0;
            r->box_edges++;
            minc = fmin(minc, w);
            /* relative to the terms, and to the edge for the rounding of couplings that are
             * exactly zero (cospherical tetrahedra: all Voronoi vertices coincide) */
            if (w < -(1e-10 * mag + 64.0 * DBL_EPSILON * sqrt(e2))) {
                nof_idx key[2] = {a, loc[i].b};
                if (bsearch(key, be, (size_t)nbe, 2 * sizeof *be, cmp_pair))
                    r->box_negative_halves++;
                else
                    r->box_negative_interior++;
                g->negative_halves++;
                for (int64_t q = i; q < j; q++)
                    chk_flag(c, loc[q].t, NOF_CHECK_F_BOX);
            }
            i = j;
        }
    }
    free(loc);
    free(ep);
    free(be);
    r->box_min_coupling = isfinite(minc) ? minc : NAN;
    r->box_exact = 0;
    return 0;
}

int chk_box(chk_ctx *c)
{
    int rc = build_regions(c);
    if (rc)
        return rc;
    if (c->dim == 2)
        box2(c);
    else if ((rc = box3(c)))
        return rc;
    c->r->box_ok = c->r->box_negative_interior == 0 && c->r->box_negative_halves == 0;
    return 0;
}
