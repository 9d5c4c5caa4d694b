/* Exact sums of products of doubles: a fixed-point superaccumulator.
 *
 * Every finite double is m 2^e with an integer 0 <= m < 2^53 and -1074 <= e <= 971, so
 * it is an integer multiple of 2^-1074 that fits, with carries, into 80 signed 32-bit
 * digits starting at 2^-1152.  A product of two or three doubles is split into two or four
 * doubles without rounding (fma), so sums of areas and volumes are exact unless a
 * product underflows. */
#include <math.h>
#include <string.h>

#include "check/check_internal.h"



void chk_acc_init(chk_acc *a) { memset(a, 0, sizeof *a); }

static void normalize(chk_acc *a)
{
    for (int k = 0; k + 1 < CHK_ACC_BINS; k++) {
        int64_t low = a->bin[k] & (int64_t)0xffffffff;
        int64_t carry = (a->bin[k] - low) / ((int64_t)1 << 32);
        a->bin[k] = low;
        a->bin[k + 1] += carry;
    }
    a->pending = 0;
}

void chk_acc_add(chk_acc *a, double x)
{
    if (x == 0.0)
        return;
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int neg = (int)(bits >> 63);
    int be = (int)((bits >> 52) & 0x7ff);
    uint64_t m = bits & (((uint64_t)1 << 52) - 1);
    int ex; /* x = +-m 2^ex exactly */
    if (be == 0) {
        ex = -1074; /* subnormal */
    } else {
        m |= (uint64_t)1 << 52;
        ex = be - 1075;
    }
    int o = ex - CHK_ACC_BASE; /* >= 78 for every finite double */
    int k = o >> 5, s = o & 31;
    unsigned __int128 v = (unsigned __int128)m << s;
    int64_t d0 = (int64_t)(uint64_t)(v & 0xffffffffu);
    int64_t d1 = (int64_t)(uint64_t)((v >> 32) & 0xffffffffu);
    int64_t d2 = (int64_t)(uint64_t)((v >> 64) & 0xffffffffu);
    if (neg) {
        a->bin[k] -= d0;
        a->bin[k + 1] -= d1;
        a->bin[k + 2] -= d2;
    } else {
        a->bin[k] += d0;
        a->bin[k + 1] += d1;
        a->bin[k + 2] += d2;
    }
    if (++a->pending >= ((int64_t)1 << 30))
        normalize(a);
}

void chk_acc_add_prod2(chk_acc *a, double x, double y, int sign)
{
    double p = x * y;
    double e = fma(x, y, -p);
    chk_acc_add(a, sign * p);
    chk_acc_add(a, sign * e);
}

void chk_acc_add_prod3(chk_acc *a, double x, double y, double z, int sign)
{
    double p = x * y;
    double e = fma(x, y, -p);
    double q = p * z, qe = fma(p, z, -q);
    double r = e * z, re = fma(e, z, -r);
    chk_acc_add(a, sign * q);
    chk_acc_add(a, sign * qe);
    chk_acc_add(a, sign * r);
    chk_acc_add(a, sign * re);
}

void chk_acc_add_acc(chk_acc *a, const chk_acc *b, int sign)
{
    normalize(a);
    for (int k = 0; k < CHK_ACC_BINS; k++)
        a->bin[k] += sign * b->bin[k];
    a->pending = (int64_t)1 << 29; /* b may be unnormalised: force a carry pass soon */
    normalize(a);
}

int chk_acc_sign(chk_acc *a)
{
    normalize(a);
    if (a->bin[CHK_ACC_BINS - 1] != 0)
        return a->bin[CHK_ACC_BINS - 1] > 0 ? 1 : -1;
    for (int k = CHK_ACC_BINS - 2; k >= 0; k--)
        if (a->bin[k] != 0)
            return 1;
    return 0;
}

double chk_acc_value(chk_acc *a)
{
    /* digits are non-negative below a signed top digit: convert |sum| and restore the sign */
    int s = chk_acc_sign(a);
    chk_acc m = *a;
    if (s < 0) {
        for (int k = 0; k < CHK_ACC_BINS; k++)
            m.bin[k] = -m.bin[k];
        normalize(&m);
    }
    double v = 0.0;
    for (int k = CHK_ACC_BINS - 1; k >= 0; k--)
        if (m.bin[k] != 0)
            v += ldexp((double)m.bin[k], 32 * k + CHK_ACC_BASE);
    return s < 0 ? -v : v;
}

void chk_acc_add_cross2(chk_acc *a, const double *p, const double *q, int sign)
{
    chk_acc_add_prod2(a, p[0], q[1], sign);
    chk_acc_add_prod2(a, p[1], q[0], -sign);
}

void chk_acc_add_triple3(chk_acc *a, const double *p, const double *q, const double *r,
                         int sign)
{
    chk_acc_add_prod3(a, p[0], q[1], r[2], sign);
    chk_acc_add_prod3(a, p[0], q[2], r[1], -sign);
    chk_acc_add_prod3(a, p[1], q[2], r[0], sign);
    chk_acc_add_prod3(a, p[1], q[0], r[2], -sign);
    chk_acc_add_prod3(a, p[2], q[0], r[1], sign);
    chk_acc_add_prod3(a, p[2], q[1], r[0], -sign);
}
