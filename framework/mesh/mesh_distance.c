#include <math.h>

#include "mesh/mesh.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double nof_point_segment_distance2d(const nof_mesh *m, nof_idx j, const double *q)
{
    const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
    double ux = b[0] - a[0], uy = b[1] - a[1], wx = q[0] - a[0], wy = q[1] - a[1];
    double uu = ux * ux + uy * uy;
    double t = uu > 0 ? (wx * ux + wy * uy) / uu : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(wx - t * ux, wy - t * uy);
}

/* Closest point on a triangle by its Voronoi regions (vertices, edges, face). */
double nof_point_triangle_distance3d(const nof_mesh *m, nof_idx j, const double *q)
{
    const double *a = m->xyz + 3 * m->bverts[3 * j], *b = m->xyz + 3 * m->bverts[3 * j + 1],
                 *c = m->xyz + 3 * m->bverts[3 * j + 2];
    double ab[3], ac[3], ap[3], p[3];
    for (int k = 0; k < 3; k++) {
        ab[k] = b[k] - a[k];
        ac[k] = c[k] - a[k];
        ap[k] = q[k] - a[k];
    }
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    double v, w;
    if (d1 <= 0 && d2 <= 0) {
        v = w = 0;
    } else {
        double bp[3], cp[3];
        for (int k = 0; k < 3; k++) {
            bp[k] = q[k] - b[k];
            cp[k] = q[k] - c[k];
        }
        double d3 = dot3(ab, bp), d4 = dot3(ac, bp), d5 = dot3(ab, cp), d6 = dot3(ac, cp);
        double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
        if (d3 >= 0 && d4 <= d3) {
            v = 1, w = 0;
        } else if (d6 >= 0 && d5 <= d6) {
            v = 0, w = 1;
        } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
            v = d1 / (d1 - d3), w = 0;
        } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
            v = 0, w = d2 / (d2 - d6);
        } else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
            w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
            v = 1 - w;
        } else {
            /* inside: the distance to the plane, which the barycentric products (they
             * cancel on long thin triangles, the strips of extruded facets) would blur */
            double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                           ab[0] * ac[1] - ab[1] * ac[0]};
            double nn = sqrt(dot3(n, n));
            if (nn > 0)
                return fabs(dot3(n, ap)) / nn;
            double den = va + vb + vc;
            v = den != 0 ? vb / den : 0;
            w = den != 0 ? vc / den : 0;
        }
    }
    for (int k = 0; k < 3; k++)
        p[k] = a[k] + v * ab[k] + w * ac[k] - q[k];
    return sqrt(dot3(p, p));
}
