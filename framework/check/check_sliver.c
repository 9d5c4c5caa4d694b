/* Sliver deviations (3D): the local, bounded departures from Delaunay that sliver
 * suppression (3d-bmcdt, thesis 4.7) leaves on purpose, told apart from real violations.
 *
 * A point q strictly inside the open circumsphere of tetrahedron T (the exact insphere of
 * the Delaunay check) is a sliver deviation when
 *   (a) q is the vertex opposite T across one of T's faces F (the fourth vertex of the
 *       tetrahedron on the other side of F): the face F is locally non-Delaunay;
 *   (b) F is an interior facet: no hull, interface or explicit boundary facet, so both
 *       tetrahedra lie in one region and no constraint is involved;
 *   (c) its depth r - |q - centre| is at most NOF_CHECK_SLIVER_DEPTH times T's longest
 *       edge (floating point: the figure the thesis bounds, the error of the Voronoi
 *       vertex is of the order of the sliver's thickness).
 * T is a sliver-deviation element when every point inside its sphere is one.  A point
 * across a boundary, one farther away than T's neighbours or one deeper than the bound
 * keeps T a real violation.  The boundary-sphere conditions are not affected. */
#include <math.h>
#include <string.h>

#include "check/check_internal.h"

int chk_sliver_deviation(const chk_ctx *c, int64_t t, nof_idx q, const double *centre,
                         double r, double *depth)
{
    if (c->dim != 3 || !(r > 0) || !isfinite(r)) /* no trusted centre: not decidable */
        return 0;
    const nof_idx *v = c->tv + t * c->nv;
    int opposite = 0;
    for (int k = 0; k < 4 && !opposite; k++) {
        const chk_facet *f = &c->fc[c->tface[t * c->nv + k]];
        if ((f->kind & (CHK_FK_BOUNDARY | CHK_FK_NONMANIFOLD)) || f->t[1] < 0)
            continue;
        int side = f->t[0] == t ? 1 : 0;
        opposite = c->tv[(int64_t)f->t[side] * c->nv + f->f[side]] == q;
    }
    if (!opposite)
        return 0;
    double l2 = 0.0, d2 = 0.0;
    for (int i = 0; i < 4; i++)
        for (int j = i + 1; j < 4; j++) {
            const double *a = chk_point(c, v[i]), *b = chk_point(c, v[j]);
            l2 = fmax(l2, (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                              (a[2] - b[2]) * (a[2] - b[2]));
        }
    const double *Q = chk_point(c, q);
    for (int k = 0; k < 3; k++)
        d2 += (Q[k] - centre[k]) * (Q[k] - centre[k]);
    *depth = (r - sqrt(d2)) / sqrt(l2);
    return *depth <= NOF_CHECK_SLIVER_DEPTH;
}

int nof_check_allow_from_name(const char *name, uint32_t *bits)
{
    if (name && strcmp(name, "sliver-deviations") == 0) {
        *bits |= NOF_CHECK_ALLOW_SLIVER_DEVIATIONS;
        return 0;
    }
    return NOF_EINVAL;
}
