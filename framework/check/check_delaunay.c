/* The empty-sphere conditions of Definition 2.5, each decided by a global point query:
 * candidates come from the point grid within a conservative floating-point radius around
 * the floating-point centre, and every candidate is decided by an exact predicate.
 *
 * A global query (not the local flip criterion) because the domain is neither convex nor
 * one region: a locally Delaunay triangulation of a non-convex domain can have
 * circumcircles that reach across a boundary or a hole and contain points there, and
 * Definition 2.5 asks for point-free spheres against all mesh points. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"

typedef struct sphere_query {
    chk_ctx *c;
    int kind;            /* 0 element, 1 facet (diametral / equatorial), 2 feature edge */
    int64_t t;           /* kind 0: the simplex */
    const nof_idx *v;    /* the vertices of the element / facet / edge */
    int nv;
    double centre[3], r;
    int64_t hits, on;    /* points strictly inside, points on the sphere */
    int64_t sliver_hits; /* of the hits, sliver deviations (check_sliver.c) */
    double sliver_depth; /* their largest depth / longest edge */
    nof_check_offender worst;
    int rc;
} sphere_query;

static int visit(void *ctx, nof_idx q)
{
    sphere_query *s = ctx;
    chk_ctx *c = s->c;
    for (int k = 0; k < s->nv; k++)
        if (s->v[k] == q)
            return 0;
    const double *Q = chk_point(c, q);
    const double *A = chk_point(c, s->v[0]), *B = chk_point(c, s->v[1]);
    double d;
    c->r->candidates++;
    if (s->kind == 0)
        d = c->dim == 2 ? nof_incircle(A, B, chk_point(c, s->v[2]), Q)
                        : nof_insphere(A, B, chk_point(c, s->v[2]), chk_point(c, s->v[3]), Q);
    else if (s->kind == 1 && c->dim == 3)
        d = nof_in_equatorial(A, B, chk_point(c, s->v[2]), Q);
    else
        d = nof_in_diametral(c->dim, A, B, Q);
    if (d == 0) {
        s->on++;
        return 0;
    }
    if (d < 0)
        return 0;
    s->hits++;
    double sd;
    if (s->kind == 0 && chk_sliver_deviation(c, s->t, q, s->centre, s->r, &sd)) {
        s->sliver_hits++;
        s->sliver_depth = fmax(s->sliver_depth, sd);
    }
    double dist = 0.0;
    for (int k = 0; k < c->dim; k++)
        dist += (Q[k] - s->centre[k]) * (Q[k] - s->centre[k]);
    double depth = s->r > 0 ? (s->r - sqrt(dist)) / s->r : 0.0;
    /* the deepest point, the smallest index among equals: independent of the visit order */
    if (s->hits == 1 || depth > s->worst.depth ||
        (depth == s->worst.depth && q < s->worst.point)) {
        s->worst.point = q;
        s->worst.depth = depth;
    }
    return 0;
}

static void cross3(const double *u, const double *v, double *w)
{
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

void chk_circumcentre(int dim, int n, const double *const *p, double *off, double *L,
                      double *det)
{
    const double *a = p[0];
    double l2 = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double e = 0.0;
            for (int k = 0; k < dim; k++)
                e += (p[j][k] - p[i][k]) * (p[j][k] - p[i][k]);
            l2 = fmax(l2, e);
        }
    *L = sqrt(l2);
    off[0] = off[1] = off[2] = 0.0;
    if (n == 2) {
        for (int k = 0; k < dim; k++)
            off[k] = 0.5 * (p[1][k] - a[k]);
        *det = 1.0;
    } else if (n == 3 && dim == 2) {
        double u[2] = {p[1][0] - a[0], p[1][1] - a[1]}, w[2] = {p[2][0] - a[0], p[2][1] - a[1]};
        double uu = u[0] * u[0] + u[1] * u[1], ww = w[0] * w[0] + w[1] * w[1];
        double D = 2.0 * (u[0] * w[1] - u[1] * w[0]);
        off[0] = (w[1] * uu - u[1] * ww) / D;
        off[1] = (u[0] * ww - w[0] * uu) / D;
        *det = 0.5 * D;
    } else if (n == 3) { /* triangle in 3D: centre in its plane */
        double u[3], v[3], nn3[3], vn[3], nu[3];
        for (int k = 0; k < 3; k++) {
            u[k] = p[1][k] - a[k];
            v[k] = p[2][k] - a[k];
        }
        cross3(u, v, nn3);
        cross3(v, nn3, vn);
        cross3(nn3, u, nu);
        double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        double nn = nn3[0] * nn3[0] + nn3[1] * nn3[1] + nn3[2] * nn3[2];
        for (int k = 0; k < 3; k++)
            off[k] = (uu * vn[k] + vv * nu[k]) / (2.0 * nn);
        *det = sqrt(nn);
    } else {
        double u[3], v[3], w[3], vw[3], wu[3], uv[3];
        for (int k = 0; k < 3; k++) {
            u[k] = p[1][k] - a[k];
            v[k] = p[2][k] - a[k];
            w[k] = p[3][k] - a[k];
        }
        cross3(v, w, vw);
        cross3(w, u, wu);
        cross3(u, v, uv);
        double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        double D = 2.0 * (u[0] * vw[0] + u[1] * vw[1] + u[2] * vw[2]);
        for (int k = 0; k < 3; k++)
            off[k] = (uu * vw[k] + vv * wu[k] + ww * uv[k]) / D;
        *det = 0.5 * D;
    }
}

/* Circumcentre of the simplex / facet s->v in floating point and a query radius that
 * contains every point of the exact open sphere: the centre's error is bounded by a
 * multiple of eps (|a| + L + r) times the conditioning 1 + r L^(n-2) / |det| (det: twice
 * the area of a triangle, six times the volume of a tetrahedron). */
static double query_radius(sphere_query *s)
{
    chk_ctx *c = s->c;
    int d = c->dim;
    int n = s->kind == 2 || (s->kind == 1 && d == 2) ? 2 : s->nv;
    const double *p[4];
    for (int k = 0; k < n; k++)
        p[k] = chk_point(c, s->v[k]);
    double off[3], L, det;
    chk_circumcentre(d, n, p, off, &L, &det);
    double r = 0.0, M = 0.0;
    for (int k = 0; k < d; k++) {
        s->centre[k] = p[0][k] + off[k];
        r += off[k] * off[k];
        M = fmax(M, fabs(p[0][k]));
    }
    r = sqrt(r);
    s->r = r;
    double cond = n == 2 ? 1.0 : 1.0 + r * (n == 4 ? L * L : L) / fabs(det);
    double err = 64.0 * DBL_EPSILON * (M + L + r) * cond;
    double R = r * (1.0 + 1e-9) + 2.0 * err + 64.0 * DBL_EPSILON * (M + L);
    if (!isfinite(R) || !isfinite(s->centre[0]))
        return INFINITY; /* the grid then visits every point */
    return R;
}

static int run_query(sphere_query *s)
{
    chk_ctx *c = s->c;
    double R = query_radius(s);
    if (!isfinite(R)) { /* centre unknown: test all points */
        for (int k = 0; k < c->dim; k++)
            s->centre[k] = chk_point(c, s->v[0])[k];
        s->r = 0.0;
        for (nof_idx q = 0; q < c->np; q++)
            if (c->used[q])
                visit(s, q);
        return 0;
    }
    return chk_grid_ball(&c->grid, s->centre, R, visit, s);
}

static int elements(chk_ctx *c)
{
    nof_check_report *r = c->r;
    for (int64_t t = 0; t < c->nt; t++) {
        if (c->tsign[t] <= 0)
            continue; /* inverted / degenerate: a validity failure already */
        sphere_query s = {.c = c, .kind = 0, .t = t, .v = c->tv + t * c->nv, .nv = c->nv};
        s.worst.element = chk_orig(c, t);
        s.worst.a = s.worst.b = s.worst.c = NOF_NONE;
        run_query(&s);
        r->cospherical_pairs += s.on;
        if (s.hits) {
            r->delaunay_elements++;
            r->delaunay_pairs += s.hits;
            chk_flag(c, t, NOF_CHECK_F_DELAUNAY);
            if (s.sliver_hits == s.hits) {
                r->sliver_elements++;
                r->sliver_pairs += s.hits;
                r->sliver_max_depth = fmax(r->sliver_max_depth, s.sliver_depth);
            }
            if (chk_offender(c, &r->delaunay_off, &r->n_delaunay_off, &s.worst))
                return c->err->code;
        }
    }
    r->sliver_allowed = (c->o->allow & NOF_CHECK_ALLOW_SLIVER_DEVIATIONS) != 0;
    r->delaunay = r->delaunay_elements == 0 ||
                  (r->sliver_allowed && r->delaunay_elements == r->sliver_elements);
    return 0;
}

static int facets(chk_ctx *c)
{
    nof_check_report *r = c->r;
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (!(f->kind & CHK_FK_BOUNDARY))
            continue;
        sphere_query s = {.c = c, .kind = 1, .v = f->v, .nv = c->dim};
        s.worst.element = chk_orig(c, f->t[0]);
        s.worst.a = f->v[0];
        s.worst.b = f->v[1];
        s.worst.c = c->dim == 3 ? f->v[2] : NOF_NONE;
        r->boundary_tested++;
        run_query(&s);
        if (s.hits) {
            r->boundary_violations++;
            r->boundary_pairs += s.hits;
            chk_flag(c, f->t[0], NOF_CHECK_F_BOUNDARY);
            chk_flag(c, f->t[1], NOF_CHECK_F_BOUNDARY);
            if (chk_offender(c, &r->boundary_off, &r->n_boundary_off, &s.worst))
                return c->err->code;
        }
    }
    return 0;
}

typedef struct edge_face {
    nof_idx a, b;  /* a < b */
    nof_idx apex;  /* third vertex of the boundary face */
    int64_t facet;
} edge_face;

static int cmp_edge_face(const void *x, const void *y)
{
    const edge_face *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return (p->facet > q->facet) - (p->facet < q->facet);
}

/* 3D feature edges: edges of boundary faces where two boundary faces are not coplanar. */
static int feature_edges(chk_ctx *c)
{
    nof_check_report *r = c->r;
    int64_t n = 0;
    for (int64_t i = 0; i < c->nf; i++)
        n += (c->fc[i].kind & CHK_FK_BOUNDARY) ? 3 : 0;
    edge_face *ef = malloc(((size_t)n + 1) * sizeof *ef);
    if (!ef)
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    int64_t k = 0;
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (!(f->kind & CHK_FK_BOUNDARY))
            continue;
        for (int q = 0; q < 3; q++) { /* v sorted: (v0 v1), (v0 v2), (v1 v2) */
            static const int E[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
            ef[k].a = f->v[E[q][0]];
            ef[k].b = f->v[E[q][1]];
            ef[k].apex = f->v[E[q][2]];
            ef[k].facet = i;
            k++;
        }
    }
    qsort(ef, (size_t)n, sizeof *ef, cmp_edge_face);
    for (int64_t i = 0; i < n;) {
        int64_t j = i + 1;
        while (j < n && ef[j].a == ef[i].a && ef[j].b == ef[i].b)
            j++;
        int feature = 0;
        const double *A = chk_point(c, ef[i].a), *B = chk_point(c, ef[i].b);
        for (int64_t q = i + 1; q < j && !feature; q++)
            feature = nof_orient3d(A, B, chk_point(c, ef[i].apex), chk_point(c, ef[q].apex)) != 0;
        if (feature) {
            r->feature_edges++;
            nof_idx v[2] = {ef[i].a, ef[i].b};
            sphere_query s = {.c = c, .kind = 2, .v = v, .nv = 2};
            s.worst.element = NOF_NONE;
            s.worst.a = v[0];
            s.worst.b = v[1];
            s.worst.c = NOF_NONE;
            run_query(&s);
            if (s.hits) {
                r->feature_violations++;
                for (int64_t p = c->vstart[v[0]]; p < c->vstart[v[0] + 1]; p++) {
                    int64_t t = c->vinc[p];
                    for (int q = 0; q < c->nv; q++)
                        if (c->tv[t * c->nv + q] == v[1]) {
                            chk_flag(c, t, NOF_CHECK_F_FEATURE);
                            if (s.worst.element == NOF_NONE)
                                s.worst.element = chk_orig(c, t);
                        }
                }
                if (chk_offender(c, &r->feature_off, &r->n_feature_off, &s.worst)) {
                    free(ef);
                    return c->err->code;
                }
            }
        }
        i = j;
    }
    free(ef);
    return 0;
}

int chk_delaunay(chk_ctx *c)
{
    int rc = elements(c);
    if (!rc)
        rc = facets(c);
    if (!rc && c->dim == 3)
        rc = feature_edges(c);
    if (rc)
        return rc;
    c->r->boundary_spheres = c->r->boundary_violations == 0 && c->r->feature_violations == 0;
    return 0;
}
