/* The corner rule of thesis 3.6.2: image point and limiting edge lengths. */
#include "2d-refine-curvature_corner.h"

#include <math.h>

int refine_curvature_image(const double t1[2], const double t2[2], double h1, double h2,
                           double s[2])
{
    /* inward normals: the region lies counter-clockwise of t1 and clockwise of t2 */
    const double n1[2] = {-t1[1], t1[0]}, n2[2] = {t2[1], -t2[0]};
    /* 1 - n1.n2 and 1 + n1.n2 from differences, not from the dot product: near a straight
     * corner the dot product is 1 up to rounding and Cramer's rule would amplify that */
    const double dm[2] = {n1[0] - n2[0], n1[1] - n2[1]}, dp[2] = {n1[0] + n2[0], n1[1] + n2[1]};
    const double one_minus_c = 0.5 * (dm[0] * dm[0] + dm[1] * dm[1]);
    const double one_plus_c = 0.5 * (dp[0] * dp[0] + dp[1] * dp[1]);
    if (one_minus_c == 0 || one_plus_c == 0)
        return -1;
    const double kappa2 = one_minus_c * one_plus_c; /* det(n1, n2)^2 = 1 - c^2 */
    /* parallel lines (x - P).n1 = h1, (x - P).n2 = h2 with x - P = a n1 + b n2; the
     * singular part is proportional to h1 - h2 */
    const double a = (h1 - h2) / kappa2 + h2 / one_plus_c;
    const double b = (h2 - h1) / kappa2 + h1 / one_plus_c;
    const double sp[2] = {a * n1[0] + b * n2[0], a * n1[1] + b * n2[1]};
    const double sa[2] = {0.5 * (h1 * n1[0] + h2 * n2[0]), 0.5 * (h1 * n1[1] + h2 * n2[1])};
    const double sp2 = sp[0] * sp[0] + sp[1] * sp[1], sa2 = sa[0] * sa[0] + sa[1] * sa[1];
    /* the thesis' weights (3.2.1): continuous as the normals become parallel */
    const double w_par = sp2 > 0 ? kappa2 * (h1 + h2) * (h1 + h2) / sp2 : 0;
    const double w_av = sa2 > 0 ? (1 - kappa2) * (h1 - h2) * (h1 - h2) / sa2 : 0;
    if (!(w_par + w_av > 0))
        return -1;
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
