/* Error-free transformations and floating-point expansion arithmetic, after Priest (1991)
 * and Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
 * Predicates" (1997).  An expansion is an array of doubles, ordered by increasing
 * magnitude, pairwise non-overlapping, whose exact sum is the value it represents; the
 * routines here eliminate zero components, so the empty expansion is 0 and the sign of an
 * expansion is the sign of its last (largest) component.
 *
 * Everything here is exact only when no product error term underflows and nothing
 * overflows; the predicates check the input range before they use it (predicates.c).
 * The file must be compiled without contraction of a*b+c into fma (pragmas below) and
 * without -ffast-math, with plain double evaluation. */
#ifndef NOF_PREDICATES_EXPANSION_H
#define NOF_PREDICATES_EXPANSION_H

#include <float.h>
#include <math.h>

#if defined(__FAST_MATH__)
#error "the exact predicates need IEEE arithmetic: do not build them with -ffast-math"
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "the exact predicates need plain double evaluation (FLT_EVAL_METHOD == 0, e.g. SSE2)"
#endif

/* A fused a*b+c would break every error-free transformation below.  Each including
 * source file gets contraction switched off from here on. */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

/* x + y == a + b exactly, x = fl(a + b). */
static inline void pred_exp_two_sum(double a, double b, double *x, double *y)
{
    double s = a + b;
    double bv = s - a;
    double av = s - bv;
    *x = s;
    *y = (a - av) + (b - bv);
}

/* Same, when |a| >= |b| (or a == 0). */
static inline void pred_exp_fast_two_sum(double a, double b, double *x, double *y)
{
    double s = a + b;
    *x = s;
    *y = b - (s - a);
}

/* x + y == a - b exactly, x = fl(a - b). */
static inline void pred_exp_two_diff(double a, double b, double *x, double *y)
{
    double s = a - b;
    double bv = a - s;
    double av = s + bv;
    *x = s;
    *y = (a - av) + (bv - b);
}

/* The rounding error of x = fl(a - b): a - b == x + tail. */
static inline double pred_exp_diff_tail(double a, double b, double x)
{
    double bv = a - x;
    double av = x + bv;
    return (a - av) + (bv - b);
}

#if defined(FP_FAST_FMA)
/* x + y == a * b exactly, x = fl(a * b), with a hardware fma. */
static inline void pred_exp_two_product(double a, double b, double *x, double *y)
{
    double p = a * b;
    *x = p;
    *y = fma(a, b, -p);
}
#else
/* Dekker's split: a == hi + lo, each with at most 26 significant bits. */
static inline void pred_exp_split(double a, double *hi, double *lo)
{
    double c = 134217729.0 * a; /* 2^27 + 1 */
    double big = c - a;
    double h = c - big;
    *hi = h;
    *lo = a - h;
}

/* x + y == a * b exactly, x = fl(a * b) (Dekker / Veltkamp). */
static inline void pred_exp_two_product(double a, double b, double *x, double *y)
{
    double p = a * b;
    double ahi, alo, bhi, blo;
    pred_exp_split(a, &ahi, &alo);
    pred_exp_split(b, &bhi, &blo);
    *x = p;
    *y = alo * blo - (((p - ahi * bhi) - alo * bhi) - ahi * blo);
}
#endif

/* h = a*b - c*d as an expansion; returns its length (<= 4). */
int pred_exp_two_two_diff(double a, double b, double c, double d, double *h);

/* h = e + f; h must not overlap e or f; returns the length (<= elen + flen). */
int pred_exp_sum(int elen, const double *e, int flen, const double *f, double *h);

/* h = e * b; h must not overlap e; returns the length (<= 2 elen). */
int pred_exp_scale(int elen, const double *e, double b, double *h);

/* h = e * b * b (<= 4 elen components); tmp holds 2 elen doubles. */
int pred_exp_scale2(int elen, const double *e, double b, double *tmp, double *h);

/* An approximation of the value (the rounded sum of the components). */
double pred_exp_estimate(int elen, const double *e);

/* The largest component: it has the exact sign of the value (0 for the empty expansion)
 * and approximates its magnitude. */
static inline double pred_exp_top(int elen, const double *e)
{
    return elen == 0 ? 0.0 : e[elen - 1];
}

#endif
