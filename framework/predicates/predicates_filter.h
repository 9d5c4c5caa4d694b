/* Stage A of orient3d and insphere: the determinant in doubles, the permanent its error
 * bound scales with and the amplification of underflow losses (predicates.c explains the
 * acceptance test).  Inline, so that the 3D kernel's static filter evaluates exactly the
 * same expression as nof_orient3d / nof_insphere. */
#ifndef NOF_PREDICATES_PREDICATES_FILTER_H
#define NOF_PREDICATES_PREDICATES_FILTER_H

#include <math.h>

static inline double pred_max2(double a, double b)
{
    return a > b ? a : b;
}

static inline double pred_orient3d_approx(const double *a, const double *b, const double *c,
                                          const double *d, double *permanent, double *amplification)
{
    double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
    double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
    double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
    double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    double cdxady = cdx * ady, adxcdy = adx * cdy;
    double adxbdy = adx * bdy, bdxady = bdx * ady;
    double az = fabs(adz), bz = fabs(bdz), cz = fabs(cdz);
    *permanent = (fabs(bdxcdy) + fabs(cdxbdy)) * az + (fabs(cdxady) + fabs(adxcdy)) * bz +
                 (fabs(adxbdy) + fabs(bdxady)) * cz;
    /* an underflowed xy product is multiplied by a z difference */
    *amplification = pred_max2(pred_max2(az, bz), cz);
    return adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
}

static inline double pred_insphere_approx(const double *a, const double *b, const double *c,
                                          const double *d, const double *e, double *permanent,
                                          double *amplification)
{
    double aex = a[0] - e[0], bex = b[0] - e[0], cex = c[0] - e[0], dex = d[0] - e[0];
    double aey = a[1] - e[1], bey = b[1] - e[1], cey = c[1] - e[1], dey = d[1] - e[1];
    double aez = a[2] - e[2], bez = b[2] - e[2], cez = c[2] - e[2], dez = d[2] - e[2];
    double aexbey = aex * bey, bexaey = bex * aey, ab = aexbey - bexaey;
    double bexcey = bex * cey, cexbey = cex * bey, bc = bexcey - cexbey;
    double cexdey = cex * dey, dexcey = dex * cey, cd = cexdey - dexcey;
    double dexaey = dex * aey, aexdey = aex * dey, da = dexaey - aexdey;
    double aexcey = aex * cey, cexaey = cex * aey, ac = aexcey - cexaey;
    double bexdey = bex * dey, dexbey = dex * bey, bd = bexdey - dexbey;
    double abc = aez * bc - bez * ac + cez * ab;
    double bcd = bez * cd - cez * bd + dez * bc;
    double cda = cez * da + dez * ac + aez * cd;
    double dab = dez * ab + aez * bd + bez * da;
    double alift = aex * aex + aey * aey + aez * aez;
    double blift = bex * bex + bey * bey + bez * bez;
    double clift = cex * cex + cey * cey + cez * cez;
    double dlift = dex * dex + dey * dey + dez * dez;
    double az = fabs(aez), bz = fabs(bez), cz = fabs(cez), dz = fabs(dez);
    double pab = fabs(aexbey) + fabs(bexaey), pbc = fabs(bexcey) + fabs(cexbey);
    double pcd = fabs(cexdey) + fabs(dexcey), pda = fabs(dexaey) + fabs(aexdey);
    double pac = fabs(aexcey) + fabs(cexaey), pbd = fabs(bexdey) + fabs(dexbey);
    *permanent = (pcd * bz + pbd * cz + pbc * dz) * alift + (pda * cz + pac * dz + pcd * az) * blift +
                 (pab * dz + pbd * az + pda * bz) * clift + (pbc * az + pac * bz + pab * cz) * dlift;
    /* an underflowed product is multiplied by at most 6 M^3 with M^2 <= max lift, and
     * M^3 <= L + L^2 */
    double maxlift = pred_max2(pred_max2(alift, blift), pred_max2(clift, dlift));
    *amplification = maxlift * (1.0 + maxlift);
    return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
}

#endif
