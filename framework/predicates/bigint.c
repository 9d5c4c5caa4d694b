/* Sign-magnitude integers, schoolbook multiplication: numbers here are small (a few
 * limbs for ordinary coordinates) and the stage is rare, so simplicity wins.  The
 * 64x64 -> 128-bit limb product uses the GCC/Clang unsigned __int128. */
#include "predicates/bigint.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

static uint64_t double_bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* x == mant * 2^exp with mant < 2^53 an integer. */
static void decompose(double x, uint64_t *mant, int *exp)
{
    uint64_t u = double_bits(x);
    int biased = (int)((u >> 52) & 0x7ff);
    uint64_t frac = u & ((UINT64_C(1) << 52) - 1);
    if (biased == 0) {
        *mant = frac;
        *exp = -1074;
    } else {
        *mant = frac | (UINT64_C(1) << 52);
        *exp = biased - 1075;
    }
}

int pred_lsb_exponent(double x)
{
    uint64_t mant;
    int exp;
    decompose(x, &mant, &exp);
    assert(mant != 0);
    return exp + __builtin_ctzll(mant);
}

int pred_top_exponent(double x)
{
    uint64_t mant;
    int exp;
    decompose(x, &mant, &exp);
    assert(mant != 0);
    return exp + 63 - __builtin_clzll(mant);
}

static void trim(pred_big *r)
{
    while (r->len > 0 && r->limb[r->len - 1] == 0)
        r->len--;
    if (r->len == 0)
        r->neg = 0;
}

void pred_big_from_double(pred_big *r, double x, int lsb)
{
    uint64_t mant;
    int exp;
    r->len = 0;
    r->neg = 0;
    if (x == 0.0)
        return;
    decompose(x, &mant, &exp);
    int tz = __builtin_ctzll(mant);
    mant >>= tz;
    exp += tz;
    int shift = exp - lsb;
    assert(shift >= 0 && shift / 64 + 2 <= PRED_BIG_LIMBS);
    int word = shift / 64, bit = shift % 64;
    for (int k = 0; k < word; k++)
        r->limb[k] = 0;
    /* mant << bit spans at most 116 bits: two limbs */
    r->limb[word] = mant << bit;
    r->limb[word + 1] = bit ? mant >> (64 - bit) : 0;
    r->len = word + 2;
    r->neg = x < 0.0;
    trim(r);
}

/* x / 2^lsb as a magnitude below 2^117 when that fits, else 0 (*fits = 0). */
static u128 small_integer(double x, int lsb, int *fits)
{
    uint64_t mant;
    int exp;
    if (x == 0.0)
        return 0;
    decompose(x, &mant, &exp);
    int tz = __builtin_ctzll(mant);
    int shift = exp + tz - lsb;
    assert(shift >= 0);
    if (shift > 63) {
        *fits = 0;
        return 0;
    }
    return (u128)(mant >> tz) << shift;
}

void pred_big_from_diff(pred_big *r, double x, double y, int lsb)
{
    int fits = 1;
    u128 xm = small_integer(x, lsb, &fits), ym = small_integer(y, lsb, &fits);
    if (!fits) {
        pred_big t;
        pred_big_from_double(r, x, lsb);
        pred_big_from_double(&t, y, lsb);
        pred_big_sub(r, r, &t);
        return;
    }
    int xneg = x < 0.0, yneg = y < 0.0;
    u128 m;
    if (xneg != yneg) { /* |x - y| = |x| + |y| */
        m = xm + ym;
        r->neg = xneg;
    } else if (xm >= ym) {
        m = xm - ym;
        r->neg = xneg;
    } else {
        m = ym - xm;
        r->neg = !xneg;
    }
    r->limb[0] = (uint64_t)m;
    r->limb[1] = (uint64_t)(m >> 64);
    r->len = 2;
    trim(r);
}

static int mag_cmp(const pred_big *a, const pred_big *b)
{
    if (a->len != b->len)
        return a->len < b->len ? -1 : 1;
    for (int k = a->len - 1; k >= 0; k--)
        if (a->limb[k] != b->limb[k])
            return a->limb[k] < b->limb[k] ? -1 : 1;
    return 0;
}

/* |r| = |a| + |b|; r may alias a or b. */
static void mag_add(pred_big *r, const pred_big *a, const pred_big *b)
{
    if (a->len < b->len) { /* a is the longer one */
        const pred_big *t = a;
        a = b;
        b = t;
    }
    int alen = a->len, blen = b->len, k = 0;
    uint64_t carry = 0;
    assert(alen + 1 <= PRED_BIG_LIMBS);
    for (; k < blen; k++) {
        u128 s = (u128)a->limb[k] + b->limb[k] + carry;
        r->limb[k] = (uint64_t)s;
        carry = (uint64_t)(s >> 64);
    }
    for (; k < alen; k++) {
        uint64_t s = a->limb[k] + carry;
        carry = s < carry;
        r->limb[k] = s;
    }
    r->limb[alen] = carry;
    r->len = alen + 1;
}

/* |r| = |a| - |b| for |a| >= |b|; r may alias a or b. */
static void mag_sub(pred_big *r, const pred_big *a, const pred_big *b)
{
    int alen = a->len, blen = b->len, k = 0;
    uint64_t borrow = 0;
    for (; k < blen; k++) {
        uint64_t av = a->limb[k], bv = b->limb[k];
        uint64_t d = av - bv;
        uint64_t nb = av < bv;
        r->limb[k] = d - borrow;
        borrow = nb + (d < borrow);
    }
    for (; k < alen; k++) {
        uint64_t av = a->limb[k];
        r->limb[k] = av - borrow;
        borrow = av < borrow;
    }
    r->len = alen;
}

/* r = a + (bneg ? -|b| : |b|) */
static void signed_add(pred_big *r, const pred_big *a, const pred_big *b, int bneg)
{
    int aneg = a->neg;
    if (aneg == bneg) {
        mag_add(r, a, b);
        r->neg = aneg;
    } else if (mag_cmp(a, b) >= 0) {
        mag_sub(r, a, b);
        r->neg = aneg;
    } else {
        mag_sub(r, b, a);
        r->neg = bneg;
    }
    trim(r);
}

void pred_big_add(pred_big *r, const pred_big *a, const pred_big *b)
{
    signed_add(r, a, b, b->neg);
}

void pred_big_sub(pred_big *r, const pred_big *a, const pred_big *b)
{
    signed_add(r, a, b, b->len ? !b->neg : 0);
}

void pred_big_mul(pred_big *r, const pred_big *a, const pred_big *b)
{
    assert(r != a && r != b);
    if (a->len == 0 || b->len == 0) {
        r->len = 0;
        r->neg = 0;
        return;
    }
    int n = a->len + b->len;
    assert(n <= PRED_BIG_LIMBS);
    r->neg = a->neg != b->neg;
    if (n == 2) { /* the common case of one-limb factors */
        u128 t = (u128)a->limb[0] * b->limb[0];
        r->limb[0] = (uint64_t)t;
        r->limb[1] = (uint64_t)(t >> 64);
        r->len = r->limb[1] ? 2 : 1;
        return;
    }
    uint64_t carry = 0;
    for (int j = 0; j < b->len; j++) { /* the first row initialises r */
        u128 t = (u128)a->limb[0] * b->limb[j] + carry;
        r->limb[j] = (uint64_t)t;
        carry = (uint64_t)(t >> 64);
    }
    r->limb[b->len] = carry;
    for (int i = 1; i < a->len; i++) {
        uint64_t ai = a->limb[i];
        carry = 0;
        for (int j = 0; j < b->len; j++) {
            u128 t = (u128)ai * b->limb[j] + r->limb[i + j] + carry;
            r->limb[i + j] = (uint64_t)t;
            carry = (uint64_t)(t >> 64);
        }
        r->limb[i + b->len] = carry;
    }
    r->len = n;
    trim(r);
}

int pred_big_sign(const pred_big *a)
{
    return a->len == 0 ? 0 : (a->neg ? -1 : 1);
}

double pred_ldexp_keep_sign(double v, long e)
{
    if (v == 0.0)
        return 0.0;
    int ve;
    double m = frexp(v, &ve); /* 0.5 <= |m| < 1 */
    long total = e + ve;
    double r;
    if (total > DBL_MAX_EXP)
        r = DBL_MAX;
    else if (total < DBL_MIN_EXP - DBL_MANT_DIG)
        r = DBL_TRUE_MIN;
    else {
        r = fabs(ldexp(m, (int)total));
        if (r == 0.0)
            r = DBL_TRUE_MIN;
    }
    return v < 0.0 ? -r : r;
}

double pred_big_approx(const pred_big *a, long exp2)
{
    if (a->len == 0)
        return 0.0;
    /* the top two limbs carry >= 65 significant bits: plenty for an approximation */
    int k = a->len - 1;
    double top = (double)a->limb[k];
    if (k > 0)
        top = top * 0x1p64 + (double)a->limb[k - 1];
    long e = exp2 + 64L * (k > 0 ? k - 1 : 0);
    return pred_ldexp_keep_sign(a->neg ? -top : top, e);
}
