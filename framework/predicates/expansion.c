/* Expansion arithmetic with zero elimination (Shewchuk 1997, sections 2.4-2.5). */
#include "predicates/expansion.h"

int pred_exp_two_two_diff(double a, double b, double c, double d, double *h)
{
    double p[2], q[2];
    pred_exp_two_product(a, b, &p[1], &p[0]);
    pred_exp_two_product(c, d, &q[1], &q[0]);
    q[0] = -q[0];
    q[1] = -q[1];
    return pred_exp_sum(2, p, 2, q, h);
}

/* Fast-Expansion-Sum: merge the components of e and f by increasing magnitude, then
 * sweep them into a running sum Q, emitting the non-zero rounding errors.  Correct under
 * round-to-nearest-even for strongly non-overlapping inputs (Shewchuk's Theorem 13),
 * which all expansions built from two-product and these routines are. */
int pred_exp_sum(int elen, const double *e, int flen, const double *f, double *h)
{
    int i = 0, j = 0, n = 0;
    double q, qnew, err, g;
    if (elen == 0 || flen == 0) {
        const double *src = elen ? e : f;
        int len = elen ? elen : flen;
        for (int k = 0; k < len; k++)
            h[k] = src[k];
        return len;
    }
    /* g_1 and g_2, the two smallest components */
    double g1, g2;
    if (fabs(f[0]) > fabs(e[0]))
        g1 = e[i++];
    else
        g1 = f[j++];
    if (i < elen && (j >= flen || fabs(f[j]) > fabs(e[i])))
        g2 = e[i++];
    else
        g2 = f[j++];
    pred_exp_fast_two_sum(g2, g1, &q, &err);
    if (err != 0.0)
        h[n++] = err;
    while (i < elen || j < flen) {
        if (i < elen && (j >= flen || fabs(f[j]) > fabs(e[i])))
            g = e[i++];
        else
            g = f[j++];
        pred_exp_two_sum(q, g, &qnew, &err);
        q = qnew;
        if (err != 0.0)
            h[n++] = err;
    }
    if (q != 0.0)
        h[n++] = q;
    return n;
}

/* Scale-Expansion (Shewchuk's Theorem 19): the output is strongly non-overlapping when e
 * is. */
int pred_exp_scale(int elen, const double *e, double b, double *h)
{
    int n = 0;
    double q, sum, hi, lo, err;
    if (elen == 0 || b == 0.0)
        return 0;
    pred_exp_two_product(e[0], b, &q, &err);
    if (err != 0.0)
        h[n++] = err;
    for (int i = 1; i < elen; i++) {
        pred_exp_two_product(e[i], b, &hi, &lo);
        pred_exp_two_sum(q, lo, &sum, &err);
        if (err != 0.0)
            h[n++] = err;
        pred_exp_fast_two_sum(hi, sum, &q, &err);
        if (err != 0.0)
            h[n++] = err;
    }
    if (q != 0.0)
        h[n++] = q;
    return n;
}

int pred_exp_scale2(int elen, const double *e, double b, double *tmp, double *h)
{
    int tlen = pred_exp_scale(elen, e, b, tmp);
    return pred_exp_scale(tlen, tmp, b, h);
}

double pred_exp_estimate(int elen, const double *e)
{
    double s = 0.0;
    for (int i = 0; i < elen; i++)
        s += e[i];
    return s;
}
