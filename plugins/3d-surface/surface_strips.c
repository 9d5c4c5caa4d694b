/* Extruded facets as exact strips (see surface_strips.h). */
#include "surface_strips.h"

#include <math.h>
#include <string.h>

/* The two coordinates other than the axis. */
static void cross_axes(int axis, int c[2])
{
    c[0] = axis == 0 ? 1 : 0;
    c[1] = axis == 2 ? 1 : 2;
}

static int same_line(const nof3d_strip_shape *sh, const double *x, const double *line)
{
    int c[2];
    cross_axes(sh->axis, c);
    return x[c[0]] == line[c[0]] && x[c[1]] == line[c[1]];
}

int nof3d_strip_same_lines(const nof3d_strip_shape *a, const nof3d_strip_shape *b)
{
    return a->axis == b->axis && !memcmp(a->line0, b->line0, sizeof a->line0) &&
           !memcmp(a->line1, b->line1, sizeof a->line1);
}

int nof3d_strip_on_line0(const nof3d_strip_shape *sh, const double *x)
{
    return same_line(sh, x, sh->line0);
}

int nof3d_strip_detect(const double *xyz, const nof_idx *vert, nof_idx nv, nof3d_strip_shape *sh)
{
    if (nv < 4)
        return 0;
    for (int axis = 0; axis < 3; axis++) {
        int c[2];
        cross_axes(axis, c);
        const double *p = xyz + 3 * (size_t)vert[0], *q = NULL;
        int ok = 1;
        for (nof_idx i = 1; i < nv && ok; i++) {
            const double *x = xyz + 3 * (size_t)vert[i];
            if (x[c[0]] == p[c[0]] && x[c[1]] == p[c[1]])
                continue;
            if (!q)
                q = x;
            else if (!(x[c[0]] == q[c[0]] && x[c[1]] == q[c[1]]))
                ok = 0;
        }
        /* two lines that are not in one axis plane (else the facet is axis-aligned, exactly
         * flat with any points: the general mesher handles it) */
        if (!ok || !q || p[c[0]] == q[c[0]] || p[c[1]] == q[c[1]])
            continue;
        /* canonical order of the lines, so every facet and edge computes the same points */
        const double *l0 = p, *l1 = q;
        if (q[c[0]] < p[c[0]] || (q[c[0]] == p[c[0]] && q[c[1]] < p[c[1]])) {
            l0 = q;
            l1 = p;
        }
        double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
        for (nof_idx i = 0; i < nv; i++) {
            const double *x = xyz + 3 * (size_t)vert[i];
            int k = x[c[0]] == l0[c[0]] && x[c[1]] == l0[c[1]] ? 0 : 1;
            lo[k] = fmin(lo[k], x[axis]);
            hi[k] = fmax(hi[k], x[axis]);
        }
        /* a rectangle: both lines span the same range, so the ends are cross edges */
        if (lo[0] != lo[1] || hi[0] != hi[1] || !(lo[0] < hi[0]))
            return 0;
        memset(sh, 0, sizeof *sh);
        sh->axis = axis;
        memcpy(sh->line0, l0, sizeof sh->line0);
        memcpy(sh->line1, l1, sizeof sh->line1);
        sh->line0[axis] = sh->line1[axis] = 0;
        sh->dmin = lo[0];
        sh->dmax = hi[0];
        return 1;
    }
    return 0;
}

double nof3d_strip_width(const nof3d_strip_shape *sh)
{
    int c[2];
    cross_axes(sh->axis, c);
    return hypot(sh->line1[c[0]] - sh->line0[c[0]], sh->line1[c[1]] - sh->line0[c[1]]);
}

void nof3d_strip_line_point(const nof3d_strip_shape *sh, nof_idx k, nof_idx m, double d,
                            double *x)
{
    int c[2];
    cross_axes(sh->axis, c);
    const double *p = k == m ? sh->line1 : sh->line0;
    double t = (double)k / (double)m, f = sh->mirror_frac;
    if (f > 0) {
        /* m = 2n + 1 (one middle strip) or 2n + 2 (its two halves, line n + 1 at 1/2) */
        nof_idx n = m % 2 ? (m - 1) / 2 : (m - 2) / 2;
        t = k <= n ? (double)k * f : k >= m - n ? 1 - (double)(m - k) * f : 0.5;
    }
    x[sh->axis] = d;
    for (int i = 0; i < 2; i++)
        x[c[i]] = k == 0 || k == m ? p[c[i]]
                                   : sh->line0[c[i]] + t * (sh->line1[c[i]] - sh->line0[c[i]]);
}

nof_idx nof3d_strip_mirror_count(double f)
{
    if (!(f > 0) || f >= 0.5)
        return 1;
    double n = floor((1 / f - 1) / 2);
    if (n > 1e6)
        n = 1e6;
    double rest = 1 - 2 * n * f;
    return (nof_idx)(2 * n + (rest > 2 * f ? 2 : 1));
}

int nof3d_strip_cross_edge(const nof3d_strip_shape *sh, const double *a, const double *b)
{
    return a[sh->axis] == b[sh->axis] &&
           ((same_line(sh, a, sh->line0) && same_line(sh, b, sh->line1)) ||
            (same_line(sh, a, sh->line1) && same_line(sh, b, sh->line0)));
}

int nof3d_strip_long_edge(const nof3d_strip_shape *sh, const double *a, const double *b)
{
    return (same_line(sh, a, sh->line0) && same_line(sh, b, sh->line0)) ||
           (same_line(sh, a, sh->line1) && same_line(sh, b, sh->line1));
}

nof_idx nof3d_strip_zip(const nof_host *h, const double *xyz, int axis, const nof_idx *A,
                        nof_idx na, const nof_idx *B, nof_idx nb, nof_idx *tri)
{
    nof_idx i = 0, j = 0, n = 0;
#define PT(id) (xyz + 3 * (size_t)(id))
    while (i + 1 < na || j + 1 < nb) {
        int advance_a;
        if (i + 1 == na)
            advance_a = 0;
        else if (j + 1 == nb)
            advance_a = 1;
        else {
            /* (A_i, A_i+1, B_j) unless B_j+1 lies strictly inside its circle (exactly
             * coplanar points: the equatorial sphere is the circle) */
            double in = h->pred->in_equatorial(PT(A[i]), PT(A[i + 1]), PT(B[j]), PT(B[j + 1]));
            if (in == 0) /* cocircular: the shorter step along the axis, then A */
                advance_a = PT(A[i + 1])[axis] <= PT(B[j + 1])[axis];
            else
                advance_a = in < 0;
        }
        if (advance_a) {
            tri[3 * n] = A[i];
            tri[3 * n + 1] = A[i + 1];
            tri[3 * n + 2] = B[j];
            i++;
        } else {
            tri[3 * n] = A[i];
            tri[3 * n + 1] = B[j + 1];
            tri[3 * n + 2] = B[j];
            j++;
        }
        n++;
    }
#undef PT
    return n;
}
