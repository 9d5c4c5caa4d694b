/* The corner rule of thesis 3.6.2: image point and limiting edge lengths. */
#include "2d-refine-curvature_corner.h"

#include <math.h>

int refine_curvature_image(const double t1[2], const double t2[2], double h1, double h2,
                           double s[2])
{
    /* inward normals: the region lies counter-clockwise of t1 and clockwise of t2 */
    const double n1[2] = {-t1[1], t1[0]}, n2[2] = {t2[1], -t2[0]};
    const double kappa = n1[0] * n2[1] - n1[1] * n2[0];
    if (kappa == 0)
        return -1;
    /* parallel lines (x - P).n1 = h1, (x - P).n2 = h2, solved by Cramer's rule */
    const double sp[2] = {(h1 * n2[1] - h2 * n1[1]) / kappa, (n1[0] * h2 - n2[0] * h1) / kappa};
    const double sa[2] = {0.5 * (h1 * n1[0] + h2 * n2[0]), 0.5 * (h1 * n1[1] + h2 * n2[1])};
    const double sp2 = sp[0] * sp[0] + sp[1] * sp[1], sa2 = sa[0] * sa[0] + sa[1] * sa[1];
    const double w_par = kappa * kappa * (h1 + h2) * (h1 + h2) / sp2;
    const double w_av = sa2 > 0 ? (1 - kappa * kappa) * (h1 - h2) * (h1 - h2) / sa2 : 0;
    s[0] = (w_par * sp[0] + w_av * sa[0]) / (w_par + w_av);
    s[1] = (w_par * sp[1] + w_av * sa[1]) / (w_par + w_av);
    return 0;
}

static double limit_along(const double s[2], const double t[2])
{
    const double st = s[0] * t[0] + s[1] * t[1];
    return st > 0 ? (s[0] * s[0] + s[1] * s[1]) / st : HUGE_VAL;
}

int refine_curvature_corner_limits(const double t1[2], const double t2[2], double h1,
                                   double h2, double *lim1, double *lim2)
{
    double s[2];
    if (refine_curvature_image(t1, t2, h1, h2, s))
        return -1;
    *lim1 = limit_along(s, t1);
    *lim2 = limit_along(s, t2);
    return 0;
}
