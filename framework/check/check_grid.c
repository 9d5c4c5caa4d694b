/* Uniform grid over the mesh points for ball queries (candidate gathering only: the
 * caller passes a conservative radius and decides with the exact predicates). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check/check_internal.h"

static int cmp_x(const void *a, const void *b)
{
    const x_rec *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

int chk_grid_build(chk_grid *g, int dim, const double *xyz, nof_idx np, const uint8_t *use)
{
    memset(g, 0, sizeof *g);
    g->dim = dim;
    g->xyz = xyz;
    double hi[3] = {0, 0, 0};
    int64_t count = 0;
    for (nof_idx i = 0; i < np; i++) {
        if (use && !use[i])
            continue;
        for (int k = 0; k < dim; k++) {
            double x = xyz[(size_t)dim * i + k];
            if (count == 0 || x < g->lo[k])
                g->lo[k] = x;
            if (count == 0 || x > hi[k])
                hi[k] = x;
        }
        count++;
    }
    double ext = 0.0, vol = 1.0;
    for (int k = 0; k < dim; k++)
        ext = fmax(ext, hi[k] - g->lo[k]);
    if (ext <= 0.0)
        ext = 1.0;
    for (int k = 0; k < dim; k++)
        vol *= fmax(hi[k] - g->lo[k], ext * 1e-6);
    /* about two points per cell, at most 2^22 cells */
    double cells = fmin(fmax((double)count / 2.0, 1.0), 4194304.0);
    g->cell = pow(vol / cells, 1.0 / dim);
    if (!(g->cell > 0.0) || !isfinite(g->cell))
        g->cell = ext;
    int64_t total = 1;
    for (int k = 0; k < 3; k++) {
        g->n[k] = 1;
        if (k < dim) {
            double nk = floor((hi[k] - g->lo[k]) / g->cell) + 1.0;
            g->n[k] = (int64_t)fmin(fmax(nk, 1.0), 4194304.0);
        }
        total *= g->n[k];
    }
    if (total > ((int64_t)1 << 24)) { /* flat point sets: coarsen */
        g->cell *= cbrt((double)total / (double)((int64_t)1 << 24)) * 2.0;
        total = 1;
        for (int k = 0; k < dim; k++) {
            g->n[k] = (int64_t)floor((hi[k] - g->lo[k]) / g->cell) + 1;
            total *= g->n[k];
        }
    }
    g->start = calloc((size_t)total + 1, sizeof *g->start);
    g->pts = malloc(((size_t)count + 1) * sizeof *g->pts);
    int64_t *cellof = malloc(((size_t)np + 1) * sizeof *cellof);
    if (!g->start || !g->pts || !cellof) {
        free(cellof);
        chk_grid_free(g);
        return NOF_ENOMEM;
    }
    for (nof_idx i = 0; i < np; i++) {
        cellof[i] = -1;
        if (use && !use[i])
            continue;
        int64_t c = 0;
        for (int k = dim - 1; k >= 0; k--) {
            int64_t ik = (int64_t)((xyz[(size_t)dim * i + k] - g->lo[k]) / g->cell);
            if (ik < 0)
                ik = 0;
            if (ik >= g->n[k])
                ik = g->n[k] - 1;
            c = c * g->n[k] + ik;
        }
        cellof[i] = c;
        g->start[c + 1]++;
    }
    for (int64_t c = 0; c < total; c++)
        g->start[c + 1] += g->start[c];
    int64_t *fill = malloc(((size_t)total + 1) * sizeof *fill);
    if (!fill) {
        free(cellof);
        chk_grid_free(g);
        return NOF_ENOMEM;
    }
    memcpy(fill, g->start, ((size_t)total + 1) * sizeof *fill);
    for (nof_idx i = 0; i < np; i++)
        if (cellof[i] >= 0)
            g->pts[fill[cellof[i]]++] = i;
    free(fill);
    free(cellof);
    /* each cell's points by x, so that a query scans only the x range of its ball: the
     * cells of a graded mesh hold hundreds of layer points near an interface */
    x_rec *xr = malloc(((size_t)count + 1) * sizeof *xr);
    g->co = malloc(((size_t)count * (size_t)dim + 1) * sizeof *g->co);
    if (!xr || !g->co) {
        free(xr);
        chk_grid_free(g);
        return NOF_ENOMEM;
    }
    for (int64_t j = 0; j < count; j++)
        xr[j] = (x_rec){xyz[(size_t)dim * g->pts[j]], g->pts[j]};
    for (int64_t c = 0; c < total; c++)
        if (g->start[c + 1] - g->start[c] > 1)
            qsort(xr + g->start[c], (size_t)(g->start[c + 1] - g->start[c]), sizeof *xr, cmp_x);
    for (int64_t j = 0; j < count; j++) {
        g->pts[j] = xr[j].i;
        memcpy(g->co + (size_t)dim * j, xyz + (size_t)dim * xr[j].i, (size_t)dim * sizeof *g->co);
    }
    free(xr);
    return 0;
}

void chk_grid_free(chk_grid *g)
{
    free(g->start);
    free(g->pts);
    free(g->co);
    g->start = NULL;
    g->pts = NULL;
    g->co = NULL;
}

static int64_t clamp_index(const chk_grid *g, int k, double x)
{
    double f = floor((x - g->lo[k]) / g->cell);
    if (f < 0.0)
        return 0;
    if (f >= (double)g->n[k])
        return g->n[k] - 1;
    return (int64_t)f;
}

int chk_grid_ball(const chk_grid *g, const double *c, double radius, chk_visit_fn visit,
                  void *ctx)
{
    int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int k = 0; k < g->dim; k++) {
        lo[k] = clamp_index(g, k, c[k] - radius);
        hi[k] = clamp_index(g, k, c[k] + radius);
    }
    double r2 = radius * radius;
    /* the x range, wide enough for the rounding of c +- radius and of d2 */
    double xr = radius * (1.0 + 1e-9) + 4.0 * DBL_EPSILON * fabs(c[0]);
    const int d = g->dim;
    const double *co = g->co;
    for (int64_t z = lo[2]; z <= hi[2]; z++)
        for (int64_t y = lo[1]; y <= hi[1]; y++) {
            int64_t row = (z * g->n[1] + y) * g->n[0];
            for (int64_t cc = row + lo[0]; cc <= row + hi[0]; cc++) {
                /* the cell's points with x >= c - radius (sorted by x), up to c + radius */
                int64_t j = g->start[cc], end = g->start[cc + 1], top = end;
                while (j < top) {
                    int64_t mid = j + (top - j) / 2;
                    if (co[(size_t)d * mid] < c[0] - xr)
                        j = mid + 1;
                    else
                        top = mid;
                }
                for (; j < end && co[(size_t)d * j] <= c[0] + xr; j++) {
                    const double *p = co + (size_t)d * j;
                    double d2 = 0.0;
                    for (int k = 0; k < d; k++)
                        d2 += (p[k] - c[k]) * (p[k] - c[k]);
                    if (d2 <= r2) {
                        int rc = visit(ctx, g->pts[j]);
                        if (rc)
                            return rc;
                    }
                }
            }
        }
    return 0;
}
