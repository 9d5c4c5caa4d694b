/* Node creation (thesis 3.2.1), see noffset2d_image.h. */
#include <math.h>

#include "noffset2d_image.h"

void noffset2d_left_normal(const double *a, const double *b, double n[2])
{
    double dx = b[0] - a[0], dy = b[1] - a[1];
    double l = hypot(dx, dy);
    n[0] = -dy / l;
    n[1] = dx / l;
}

/* s_par by Cramer's rule: exact where the normals agree in a coordinate, but for nearly
 * parallel normals det(n1, n2) and h1 R90(n2) - h2 R90(n1) are both rounding noise. */
void noffset2d_shift(const double n1[2], double h1, const double n2[2], double h2,
                     double s[2])
{
    /* R90(v) = (-v.y, v.x);  kappa = n1 . R90(n2) */
    double r1[2] = {-n1[1], n1[0]}, r2[2] = {-n2[1], n2[0]};
    double kappa = n1[0] * r2[0] + n1[1] * r2[1];
    /* s_par = u / kappa with u = h1 R90(n2) - h2 R90(n1) */
    double u[2] = {h1 * r2[0] - h2 * r1[0], h1 * r2[1] - h2 * r1[1]};
    double u2 = u[0] * u[0] + u[1] * u[1];
    double sav[2] = {0.5 * (h1 * n1[0] + h2 * n2[0]), 0.5 * (h1 * n1[1] + h2 * n2[1])};
    double sav2 = sav[0] * sav[0] + sav[1] * sav[1];
    double k2 = kappa * kappa;
    /* w_par = k^2 (h1+h2)^2 / |u/k|^2 = k^4 (h1+h2)^2 / |u|^2, and w_par s_par =
     * k^3 (h1+h2)^2 u / |u|^2: no division by kappa, continuous at kappa = 0 */
    double hs2 = (h1 + h2) * (h1 + h2);
    double wpar = u2 > 0 ? k2 * k2 * hs2 / u2 : 0;
    double wpar_s[2] = {0, 0};
    if (u2 > 0) {
        double c = k2 * kappa * hs2 / u2;
        wpar_s[0] = c * u[0];
        wpar_s[1] = c * u[1];
    }
    double one_k2 = 1 - k2 > 0 ? 1 - k2 : 0;
    double wav = sav2 > 0 ? one_k2 * (h1 - h2) * (h1 - h2) / sav2 : 0;
    double w = wpar + wav;
    if (!(w > 0)) {
        /* h1 = h2 and parallel normals: both formulas give the common normal shift */
        s[0] = sav[0];
        s[1] = sav[1];
        return;
    }
    s[0] = (wpar_s[0] + wav * sav[0]) / w;
    s[1] = (wpar_s[1] + wav * sav[1]) / w;
}

/* The same with s_par in the frame of the normals' bisector nb and its left turn tau:
 * n1 = c nb + sg tau and n2 = c nb - sg tau give s_par = (h1 + h2) / (2c) nb +
 * (h1 - h2) / (2 sg) tau, whose tangential part is exactly 0 for h1 = h2. */
static void shift_symmetric(const double n1[2], double h1, const double n2[2], double h2,
                            double s[2])
{
    double sav[2] = {0.5 * (h1 * n1[0] + h2 * n2[0]), 0.5 * (h1 * n1[1] + h2 * n2[1])};
    double sav2 = sav[0] * sav[0] + sav[1] * sav[1];
    double mid[2] = {n1[0] + n2[0], n1[1] + n2[1]}, lm = hypot(mid[0], mid[1]);
    s[0] = sav[0];
    s[1] = sav[1];
    if (!(lm > 1e-12)) /* opposite normals: no bisector (the caller's corner rules) */
        return;
    double nb[2] = {mid[0] / lm, mid[1] / lm}, tau[2] = {-nb[1], nb[0]};
    double c = n1[0] * nb[0] + n1[1] * nb[1], sg = n1[0] * tau[0] + n1[1] * tau[1];
    double k2 = 4 * sg * sg * c * c; /* det(n1, n2)^2 */
    double a = (h1 + h2) / (2 * c);
    /* w_par = k^2 (h1 + h2)^2 / |s_par|^2, which tends to 0 as s_par grows unbounded */
    double wpar = 0, wpar_s[2] = {0, 0};
    if (h1 == h2 || sg != 0) {
        double b = h1 == h2 ? 0 : (h1 - h2) / (2 * sg);
        wpar = k2 * (h1 + h2) * (h1 + h2) / (a * a + b * b);
        wpar_s[0] = wpar * (a * nb[0] + b * tau[0]);
        wpar_s[1] = wpar * (a * nb[1] + b * tau[1]);
    }
    double wav = sav2 > 0 && k2 < 1 ? (1 - k2) * (h1 - h2) * (h1 - h2) / sav2 : 0;
    double w = wpar + wav;
    if (w > 0) {
        s[0] = (wpar_s[0] + wav * sav[0]) / w;
        s[1] = (wpar_s[1] + wav * sav[1]) / w;
    }
}

void noffset2d_shift_sound(const double n1[2], double h1, const double n2[2], double h2,
                           double s[2])
{
    /* Cramer's rule where it is sound (it agrees with the symmetric form to 1e-9: it
     * keeps the growth lines of axis-aligned fronts exact), the symmetric form where
     * rounding has taken it over */
    double sc[2], ss[2];
    noffset2d_shift(n1, h1, n2, h2, sc);
    shift_symmetric(n1, h1, n2, h2, ss);
    const int cramer = hypot(sc[0] - ss[0], sc[1] - ss[1]) <= 1e-9 * hypot(ss[0], ss[1]);
    s[0] = cramer ? sc[0] : ss[0];
    s[1] = cramer ? sc[1] : ss[1];
}

int noffset2d_corner_exceeds_270(const nof_predicates *pr, const double *o, const double *p,
                                 const double *q)
{
    /* above pi the front turns right at p; above 3 pi / 2 the turn is sharper than a right
     * angle, i.e. (p - o) . (q - p) < 0, i.e. p lies strictly outside the circle on o-q.
     * A front folding back on itself (collinear, p not between o and q) is the tip of a
     * slit: 2 pi (an angle 0 would need two coincident segments). */
    double turn = pr->orient2d(o, p, q);
    if (turn == 0)
        return pr->in_diametral(2, o, q, p) <= 0;
    return turn < 0 && pr->in_diametral(2, o, q, p) < 0;
}

int noffset2d_node_images(const nof_predicates *pr, const double *o, const double *p,
                          const double *q, double h1, double h2, int first_layer,
                          double img[3][2])
{
    double n1[2], n2[2], s[2];
    if (!o || !q) {
        if (o)
            noffset2d_left_normal(o, p, n1);
        else
            noffset2d_left_normal(p, q, n1);
        double h = o ? h1 : h2;
        img[0][0] = p[0] + h * n1[0];
        img[0][1] = p[1] + h * n1[1];
        return 1;
    }
    noffset2d_left_normal(o, p, n1);
    noffset2d_left_normal(p, q, n2);
    /* a slit tip has no single image (the normals cancel): several in every layer */
    int folded = pr->orient2d(o, p, q) == 0 && pr->in_diametral(2, o, q, p) <= 0;
    if ((first_layer || folded) && noffset2d_corner_exceeds_270(pr, o, p, q)) {
        img[0][0] = p[0] + h1 * n1[0];
        img[0][1] = p[1] + h1 * n1[1];
        if (n1[0] * n2[0] + n1[1] * n2[1] > -0.7071067811865476) {
            img[1][0] = p[0] + h2 * n2[0];
            img[1][1] = p[1] + h2 * n2[1];
            return 2;
        }
        /* beyond 7 pi / 4 the corner triangle would be flat: a third image on the outer
         * bisector (away from both edges) splits it in two */
        double u[2] = {p[0] - o[0], p[1] - o[1]}, w[2] = {p[0] - q[0], p[1] - q[1]};
        double lu = hypot(u[0], u[1]), lw = hypot(w[0], w[1]);
        double b[2] = {u[0] / lu + w[0] / lw, u[1] / lu + w[1] / lw};
        double lb = hypot(b[0], b[1]), h = 0.5 * (h1 + h2);
        img[1][0] = p[0] + h * b[0] / lb;
        img[1][1] = p[1] + h * b[1] / lb;
        img[2][0] = p[0] + h2 * n2[0];
        img[2][1] = p[1] + h2 * n2[1];
        return 3;
    }
    noffset2d_shift(n1, h1, n2, h2, s);
    img[0][0] = p[0] + s[0];
    img[0][1] = p[1] + s[1];
    return 1;
}

int noffset2d_quad_twist(const nof_predicates *pr, const double *p, const double *q,
                         const double *a, const double *b, double factor, int predict)
{
    int convex = pr->orient2d(p, q, b) > 0 && pr->orient2d(q, b, a) > 0 &&
                 pr->orient2d(b, a, p) > 0 && pr->orient2d(a, p, q) > 0;
    if (!convex)
        return NOFFSET2D_TWISTED;
    if (!predict)
        return 0;
    /* the next layer's images, extrapolated along the growth lines */
    double a2[2] = {a[0] + factor * (a[0] - p[0]), a[1] + factor * (a[1] - p[1])};
    double b2[2] = {b[0] + factor * (b[0] - q[0]), b[1] + factor * (b[1] - q[1])};
    return (b2[0] - a2[0]) * (b[0] - a[0]) + (b2[1] - a2[1]) * (b[1] - a[1]) <= 0
               ? NOFFSET2D_TWIST_NEXT
               : 0;
}
