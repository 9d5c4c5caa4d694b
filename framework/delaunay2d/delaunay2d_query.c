/* Queries that change nothing: the cavity of a point, locked edges violating the
 * Delaunay / Gabriel conditions, and the vertices inside a diametral circle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d_impl.h"
#include "predicates/predicates.h"
#include "util/error.h"

static int cav_push(nof_idx **a, nof_idx *n, nof_idx *cap, nof_idx x)
{
    if (*n == *cap) {
        nof_idx c = *cap ? 2 * *cap : 16;
        nof_idx *p = nof_xrealloc_array(*a, (size_t)c, sizeof *p);
        if (!p)
            return NOF_ENOMEM;
        *a = p;
        *cap = c;
    }
    (*a)[(*n)++] = x;
    return 0;
}

static int cmp_idx(const void *a, const void *b)
{
    nof_idx x = *(const nof_idx *)a, y = *(const nof_idx *)b;
    return (x > y) - (x < y);
}

void dt2_cavity_free(nof_dt2_cavity *cav)
{
    if (!cav)
        return;
    free(cav->tri);
    free(cav->edge);
    memset(cav, 0, sizeof *cav);
}

int dt2_cavity(const nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_cavity *cav)
{
    nof_dt2 *w = (nof_dt2 *)dt; /* stamps only */
    cav->ntri = cav->nedge = 0;
    cav->vertex = cav->split_a = cav->split_b = NOF_NONE;
    cav->split_tag = -1;
    if (!isfinite(xy[0]) || !isfinite(xy[1]))
        return dt2_fail(dt, NOF_EGEOM, "cavity: point (%g, %g) is not finite", xy[0], xy[1]);
    int32_t where;
    nof_idx h = dt2_locate(dt, xy, hint, &where);
    if (h < 0)
        return (int)h;
    cav->where = where;
    if (where == NOF_DT2_ON_VERTEX) {
        cav->vertex = dt->tv[h];
        return 0;
    }
    uint32_t stamp = dt2_new_stamp(w);
    if (!stamp)
        return dt2_fail(dt, NOF_ENOMEM, "cavity: out of memory");
    nof_idx t0 = h / 3;
    int rc = cav_push(&cav->tri, &cav->ntri, &cav->tri_cap, t0);
    w->mark[t0] = stamp;
    if (where == NOF_DT2_ON_EDGE) {
        nof_idx t1 = dt->tn[h] / 3;
        if (rc == 0)
            rc = cav_push(&cav->tri, &cav->ntri, &cav->tri_cap, t1);
        w->mark[t1] = stamp;
        if (dt->hf[h] & HF_LOCKED) {
            nof_idx hh = (dt->hf[h] & HF_FORWARD) ? h : dt->tn[h];
            cav->split_a = dt->tv[3 * (hh / 3) + dt2_next((int)(hh % 3))];
            cav->split_b = dt->tv[3 * (hh / 3) + dt2_prev((int)(hh % 3))];
            cav->split_tag = dt->etag ? dt->etag[hh] : -1;
        }
    }
    /* grow across unlocked edges into triangles whose circumcircle holds the point */
    for (nof_idx k = 0; k < cav->ntri && rc == 0; k++) {
        nof_idx t = cav->tri[k];
        for (int e = 0; e < 3 && rc == 0; e++) {
            nof_idx n = dt->tn[3 * t + e] / 3;
            if (w->mark[n] == stamp || (dt->hf[3 * t + e] & HF_LOCKED) || !dt2_conflict(dt, n, xy))
                continue;
            w->mark[n] = stamp;
            rc = cav_push(&cav->tri, &cav->ntri, &cav->tri_cap, n);
        }
    }
    /* boundary half-edges, then chained counter-clockwise: each starts where the
     * previous one ends (the cavity is star-shaped around the point) */
    for (nof_idx k = 0; k < cav->ntri && rc == 0; k++) {
        nof_idx t = cav->tri[k];
        for (int e = 0; e < 3 && rc == 0; e++)
            if (w->mark[dt->tn[3 * t + e] / 3] != stamp)
                rc = cav_push(&cav->edge, &cav->nedge, &cav->edge_cap, 3 * t + e);
    }
    if (rc)
        return dt2_fail(dt, NOF_ENOMEM, "cavity: out of memory");
    qsort(cav->tri, (size_t)cav->ntri, sizeof *cav->tri, cmp_idx);
    qsort(cav->edge, (size_t)cav->nedge, sizeof *cav->edge, cmp_idx);
    for (nof_idx k = 0; k + 1 < cav->nedge; k++) {
        nof_idx e = cav->edge[k];
        nof_idx end = dt->tv[3 * (e / 3) + dt2_prev((int)(e % 3))];
        for (nof_idx m = k + 1; m < cav->nedge; m++) {
            nof_idx f = cav->edge[m];
            if (dt->tv[3 * (f / 3) + dt2_next((int)(f % 3))] == end) {
                cav->edge[m] = cav->edge[k + 1];
                cav->edge[k + 1] = f;
                break;
            }
        }
    }
    return 0;
}

nof_idx dt2_locked_violations(const nof_dt2 *dt, nof_dt2_violation *out, nof_idx cap)
{
    nof_idx n = 0;
    for (nof_idx h = 0; h < 3 * dt->nt; h++) {
        if ((dt->hf[h] & (HF_LOCKED | HF_FORWARD)) != (HF_LOCKED | HF_FORWARD))
            continue;
        nof_idx t = h / 3;
        int i = (int)(h % 3);
        nof_idx a = dt->tv[3 * t + dt2_next(i)], b = dt->tv[3 * t + dt2_prev(i)];
        if (a < 0 || b < 0)
            continue;
        nof_idx c = dt->tv[h], d = dt->tv[dt->tn[h]];
        uint32_t kind = 0;
        if (c >= 0 && d >= 0 && dt2_edge_illegal(dt, h))
            kind |= NOF_DT2_V_NOT_DELAUNAY;
        if (c >= 0 && nof_in_diametral(2, dt2_xy(dt, a), dt2_xy(dt, b), dt2_xy(dt, c)) > 0)
            kind |= NOF_DT2_V_LEFT_INTRUDES;
        if (d >= 0 && nof_in_diametral(2, dt2_xy(dt, a), dt2_xy(dt, b), dt2_xy(dt, d)) > 0)
            kind |= NOF_DT2_V_RIGHT_INTRUDES;
        if (!kind)
            continue;
        if (n < cap) {
            out[n].a = a;
            out[n].b = b;
            out[n].tag = dt->etag ? dt->etag[h] : -1;
            out[n].kind = kind;
            out[n].left = c;
            out[n].right = d;
        }
        n++;
    }
    return n;
}

/* Floating-point test whether segment pq comes closer to centre c than r (inflated, so
 * the search it steers never misses a triangle; the exact test decides membership). */
static int segment_near(const double *p, const double *q, const double *c, double r)
{
    double dx = q[0] - p[0], dy = q[1] - p[1];
    double l2 = dx * dx + dy * dy, s = 0;
    if (l2 > 0)
        s = ((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / l2;
    if (s < 0)
        s = 0;
    if (s > 1)
        s = 1;
    double ex = p[0] + s * dx - c[0], ey = p[1] + s * dy - c[1];
    double lim = r * (1 + 1e-6) + 1e-300;
    return ex * ex + ey * ey <= lim * lim;
}

nof_idx dt2_diametral_intruders(const nof_dt2 *dt, nof_idx a, nof_idx b, nof_idx *out, nof_idx cap)
{
    nof_dt2 *w = (nof_dt2 *)dt;
    if (a < 0 || a >= dt->nv || b < 0 || b >= dt->nv || dt->vtri[a] < 0)
        return 0;
    const double *pa = dt2_xy(dt, a), *pb = dt2_xy(dt, b);
    double c[2] = {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])};
    double r = 0.5 * hypot(pb[0] - pa[0], pb[1] - pa[1]);
    uint32_t stamp = dt2_new_stamp(w);
    if (!stamp)
        return 0;
    nof_idx *queue = NULL, nq = 0, qcap = 0, n = 0;
    /* start from every triangle around a */
    nof_idx t0 = dt->vtri[a], t = t0;
    do {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        int k = v[0] == a ? 0 : v[1] == a ? 1 : 2;
        if (w->mark[t] != stamp) {
            w->mark[t] = stamp;
            if (cav_push(&queue, &nq, &qcap, t))
                goto done;
        }
        t = dt->tn[3 * t + dt2_next(k)] / 3;
    } while (t != t0);
    for (nof_idx k = 0; k < nq; k++) {
        t = queue[k];
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        for (int e = 0; e < 3; e++) {
            nof_idx x = v[dt2_next(e)], y = v[dt2_prev(e)];
            if (x == DT2_INF || y == DT2_INF)
                continue;
            nof_idx nt = dt->tn[3 * t + e] / 3;
            if (w->mark[nt] == stamp || dt2_tri_has_inf(dt, nt) ||
                !segment_near(dt2_xy(dt, x), dt2_xy(dt, y), c, r))
                continue;
            w->mark[nt] = stamp;
            if (cav_push(&queue, &nq, &qcap, nt))
                goto done;
        }
    }
    /* collect the vertices of the visited triangles that are strictly inside */
    nof_idx *cand = NULL, nc = 0, ccap = 0;
    for (nof_idx k = 0; k < nq; k++)
        for (int e = 0; e < 3; e++) {
            nof_idx x = dt->tv[3 * (size_t)queue[k] + e];
            if (x >= 0 && x != a && x != b &&
                nof_in_diametral(2, pa, pb, dt2_xy(dt, x)) > 0 && cav_push(&cand, &nc, &ccap, x))
                goto cand_done;
        }
    if (nc > 1)
        qsort(cand, (size_t)nc, sizeof *cand, cmp_idx);
    for (nof_idx k = 0; k < nc; k++)
        if (k == 0 || cand[k] != cand[k - 1]) {
            if (n < cap)
                out[n] = cand[k];
            n++;
        }
cand_done:
    free(cand);
done:
    free(queue);
    return n;
}
