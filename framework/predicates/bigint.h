/* Signed multi-precision integers for the last stage of the predicates: every finite
 * double is an integer multiple of 2^-1074, so after scaling all coordinates of one call
 * by the same power of two they are integers of at most 2098 bits, and a predicate of
 * degree <= 6 is evaluated exactly in at most ~12650 bits, whatever the input range. */
#ifndef NOF_PREDICATES_BIGINT_H
#define NOF_PREDICATES_BIGINT_H

#include <stdint.h>

/* 64-bit limbs: degree 6 in differences of 2099-bit integers, plus carries. */
#define PRED_BIG_LIMBS 200

typedef struct pred_big {
    int len;  /* limbs in use; 0 for zero; limb[len - 1] != 0 */
    int neg;  /* 1 when negative (never for zero) */
    uint64_t limb[PRED_BIG_LIMBS];
} pred_big;

/* Exponent of the lowest set bit of a finite non-zero double: x is an odd integer times
 * 2^pred_lsb_exponent(x). */
int pred_lsb_exponent(double x);
/* Exponent e with 2^e <= |x| < 2^(e+1), for a finite non-zero double. */
int pred_top_exponent(double x);

/* r = x / 2^lsb, exact: x must be a multiple of 2^lsb (finite). */
void pred_big_from_double(pred_big *r, double x, int lsb);
/* r = (x - y) / 2^lsb, exact (x and y multiples of 2^lsb). */
void pred_big_from_diff(pred_big *r, double x, double y, int lsb);
/* r = a + b, r = a - b; r may be a or b. */
void pred_big_add(pred_big *r, const pred_big *a, const pred_big *b);
void pred_big_sub(pred_big *r, const pred_big *a, const pred_big *b);
/* r = a * b; r must be neither a nor b. */
void pred_big_mul(pred_big *r, const pred_big *a, const pred_big *b);
/* -1, 0 or 1. */
int pred_big_sign(const pred_big *a);
/* A double with the exact sign of a * 2^exp2 and about its magnitude (clamped to
 * [DBL_TRUE_MIN, DBL_MAX] in absolute value so that the sign survives). */
double pred_big_approx(const pred_big *a, long exp2);

/* v * 2^e for a non-zero finite v, clamped the same way; 0 stays 0. */
double pred_ldexp_keep_sign(double v, long e);

#endif
