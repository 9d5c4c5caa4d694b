/* Quality figures (reported, not part of the BMCDT verdict): angles (2D) / dihedral
 * angles (3D), the aspect ratio l_max / inradius of Definition 2.7, obtuse triangles per
 * region (exact), and the anisotropy of the elements standing on each interface. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"

#define NOMEM(c) nof_error_set((c)->err, NOF_ENOMEM, "check: out of memory")

static double dist(const double *p, const double *q, int d)
{
    double s = 0.0;
    for (int k = 0; k < d; k++)
        s += (p[k] - q[k]) * (p[k] - q[k]);
    return sqrt(s);
}

static void cross3(const double *u, const double *v, double *w)
{
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

static double norm3(const double *u) { return sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]); }

/* area (2D) or volume (3D) of simplex t, >= 0 */
static double measure(const chk_ctx *c, int64_t t)
{
    const nof_idx *v = c->tv + t * c->nv;
    const double *a = chk_point(c, v[0]);
    if (c->dim == 2) {
        const double *b = chk_point(c, v[1]), *cc = chk_point(c, v[2]);
        return 0.5 * fabs((b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0]));
    }
    double u[3], w[3], x[3], n[3];
    for (int k = 0; k < 3; k++) {
        u[k] = chk_point(c, v[1])[k] - a[k];
        w[k] = chk_point(c, v[2])[k] - a[k];
        x[k] = chk_point(c, v[3])[k] - a[k];
    }
    cross3(w, x, n);
    return fabs(u[0] * n[0] + u[1] * n[1] + u[2] * n[2]) / 6.0;
}

static double face_area(const double *a, const double *b, const double *cc)
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
    double n[3];
    cross3(u, w, n);
    return 0.5 * norm3(n);
}

typedef struct aniso_rec {
    int32_t marker, ra, rb, side;
    double value;
} aniso_rec;

static int cmp_aniso(const void *x, const void *y)
{
    const aniso_rec *p = x, *q = y;
    if (p->marker != q->marker)
        return p->marker < q->marker ? -1 : 1;
    if (p->ra != q->ra)
        return p->ra < q->ra ? -1 : 1;
    if (p->rb != q->rb)
        return p->rb < q->rb ? -1 : 1;
    if (p->side != q->side)
        return p->side < q->side ? -1 : 1;
    return (p->value > q->value) - (p->value < q->value);
}

static int anisotropy(chk_ctx *c)
{
    nof_check_report *r = c->r;
    int64_t n = 0;
    for (int64_t i = 0; i < c->nf; i++)
        if (c->fc[i].kind & CHK_FK_BOUNDARY)
            n += c->fc[i].t[1] >= 0 ? 2 : 1;
    aniso_rec *a = malloc(((size_t)n + 1) * sizeof *a);
    double *vals = malloc(((size_t)n + 1) * sizeof *vals);
    if (!a || !vals) {
        free(a);
        free(vals);
        return NOMEM(c);
    }
    int64_t k = 0;
    for (int64_t i = 0; i < c->nf; i++) {
        const chk_facet *f = &c->fc[i];
        if (!(f->kind & CHK_FK_BOUNDARY))
            continue;
        int32_t r0 = c->treg[f->t[0]], r1 = f->t[1] >= 0 ? c->treg[f->t[1]] : NOF_NONE;
        int32_t ra = r1 == NOF_NONE || r0 < r1 ? r0 : r1, rb = ra == r0 ? r1 : r0;
        if (r1 == NOF_NONE) {
            ra = r0;
            rb = NOF_NONE;
        }
        double emax = 0.0, fmeas;
        if (c->dim == 2) {
            fmeas = dist(chk_point(c, f->v[0]), chk_point(c, f->v[1]), 2);
            emax = fmeas;
        } else {
            const double *p0 = chk_point(c, f->v[0]), *p1 = chk_point(c, f->v[1]),
                         *p2 = chk_point(c, f->v[2]);
            fmeas = face_area(p0, p1, p2);
            emax = fmax(fmax(dist(p0, p1, 3), dist(p1, p2, 3)), dist(p0, p2, 3));
        }
        for (int s = 0; s < 2; s++) {
            int64_t t = f->t[s];
            if (t < 0)
                continue;
            double m = measure(c, t);
            /* |e| / h with h the height of the element over the facet: h = d m / |facet| */
            double h = (c->dim == 2 ? 2.0 : 3.0) * m / fmeas;
            a[k].marker = (f->kind & CHK_FK_EXPLICIT) ? f->marker : NOF_NONE;
            a[k].ra = ra;
            a[k].rb = rb;
            a[k].side = c->treg[t];
            a[k].value = h > 0 ? emax / h : INFINITY;
            k++;
        }
    }
    qsort(a, (size_t)k, sizeof *a, cmp_aniso);
    int32_t ng = 0;
    for (int64_t i = 0; i < k; i++)
        if (i == 0 || cmp_aniso(&(aniso_rec){a[i].marker, a[i].ra, a[i].rb, a[i].side, 0.0},
                                &(aniso_rec){a[i - 1].marker, a[i - 1].ra, a[i - 1].rb,
                                             a[i - 1].side, 0.0}))
            ng++;
    r->interfaces = calloc((size_t)ng + 1, sizeof *r->interfaces);
    if (!r->interfaces) {
        free(a);
        free(vals);
        return NOMEM(c);
    }
    r->ninterfaces = ng;
    int32_t g = -1;
    for (int64_t i = 0; i < k;) {
        int64_t j = i;
        while (j < k && a[j].marker == a[i].marker && a[j].ra == a[i].ra && a[j].rb == a[i].rb &&
               a[j].side == a[i].side) {
            vals[j - i] = a[j].value;
            j++;
        }
        g++;
        r->interfaces[g].marker = a[i].marker;
        for (int32_t q = 0; q < c->m->nboundaries && a[i].marker != NOF_NONE; q++)
            if (c->m->boundaries[q].marker == a[i].marker && c->m->boundaries[q].name)
                snprintf(r->interfaces[g].name, sizeof r->interfaces[g].name, "%s",
                         c->m->boundaries[q].name);
        r->interfaces[g].region_a = a[i].ra;
        r->interfaces[g].region_b = a[i].rb;
        r->interfaces[g].side = a[i].side;
        chk_stats(vals, j - i, &r->interfaces[g].aniso);
        i = j;
    }
    free(a);
    free(vals);
    return 0;
}

int chk_quality(chk_ctx *c)
{
    nof_check_report *r = c->r;
    int rc = chk_regions(c);
    if (rc)
        return rc;
    double *aspect = malloc(((size_t)c->nt + 1) * sizeof *aspect);
    if (!aspect)
        return NOMEM(c);
    int64_t na = 0;
    double amin = INFINITY, amax = -INFINITY;
    /* 2D: the directions of amin and amax, so that an angle clearly between them needs no
     * atan2 (the extremes are the same atan2 values as taking every angle's) */
    double cmin = -1.0, smin = 0.0, cmax = 1.0, smax = 0.0;
    for (int64_t t = 0; t < c->nt; t++) {
        const nof_idx *v = c->tv + t * c->nv;
        double lmax = 0.0, m = measure(c, t), rho;
        for (int i = 0; i < c->nv; i++)
            for (int j = i + 1; j < c->nv; j++)
                lmax = fmax(lmax, dist(chk_point(c, v[i]), chk_point(c, v[j]), c->dim));
        if (c->dim == 2) {
            double per = 0.0;
            for (int i = 0; i < 3; i++) {
                const double *p = chk_point(c, v[i]), *q = chk_point(c, v[(i + 1) % 3]),
                             *o = chk_point(c, v[(i + 2) % 3]);
                per += dist(p, q, 2);
                double u[2] = {q[0] - p[0], q[1] - p[1]}, w[2] = {o[0] - p[0], o[1] - p[1]};
                double y = fabs(u[0] * w[1] - u[1] * w[0]), x = u[0] * w[0] + u[1] * w[1];
                /* (x, y) turns from (cmin, smin) counter-clockwise and from (cmax, smax)
                 * clockwise by more than rounding: strictly between the extremes */
                double margin = 1e-9 * (fabs(x) + y);
                if (cmin * y - smin * x > margin && smax * x - cmax * y > margin)
                    continue;
                double ang = atan2(y, x);
                if (ang < amin) {
                    amin = ang;
                    cmin = cos(ang);
                    smin = sin(ang);
                }
                if (ang > amax) {
                    amax = ang;
                    cmax = cos(ang);
                    smax = sin(ang);
                }
            }
            rho = 2.0 * m / per;
            int obtuse = 0;
            for (int i = 0; i < 3 && !obtuse; i++)
                obtuse = nof_in_diametral(2, chk_point(c, v[(i + 1) % 3]),
                                          chk_point(c, v[(i + 2) % 3]), chk_point(c, v[i])) > 0;
            if (obtuse) {
                r->obtuse++;
                r->regions[chk_region_slot(c, c->treg[t])].obtuse++;
                chk_flag(c, t, NOF_CHECK_F_OBTUSE);
            }
        } else {
            double sa = 0.0;
            static const int F[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
            for (int f = 0; f < 4; f++)
                sa += face_area(chk_point(c, v[F[f][0]]), chk_point(c, v[F[f][1]]),
                                chk_point(c, v[F[f][2]]));
            rho = 3.0 * m / sa;
            static const int E[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                        {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
            for (int e = 0; e < 6; e++) { /* dihedral angle at edge ij between faces ijk, ijl */
                const double *pi = chk_point(c, v[E[e][0]]), *pj = chk_point(c, v[E[e][1]]);
                const double *pk = chk_point(c, v[E[e][2]]), *pl = chk_point(c, v[E[e][3]]);
                double ij[3], ik[3], il[3], n1[3], n2[3], x[3];
                for (int q = 0; q < 3; q++) {
                    ij[q] = pj[q] - pi[q];
                    ik[q] = pk[q] - pi[q];
                    il[q] = pl[q] - pi[q];
                }
                cross3(ij, ik, n1);
                cross3(ij, il, n2);
                cross3(n1, n2, x);
                double ang = atan2(norm3(x), n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]);
                amin = fmin(amin, ang);
                amax = fmax(amax, ang);
            }
        }
        if (m > 0)
            aspect[na++] = lmax / rho;
    }
    chk_stats(aspect, na, &r->aspect);
    free(aspect);
    if (c->nt > 0) {
        r->min_angle = amin * 180.0 / M_PI;
        r->max_angle = amax * 180.0 / M_PI;
    }
    return anisotropy(c);
}
