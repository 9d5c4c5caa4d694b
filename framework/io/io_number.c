/* Decimal text to double, bit-identical to strtod (C locale) and several times faster for
 * the plain decimals mesh files hold.
 *
 * A decimal with w significant digits (w < 10^19) and exponent e (|e| <= 27) is
 * w * 5^e * 2^e.  For e >= 0 the product w * 5^e is exact in 128 bits; for e < 0 the
 * quotient (w << s) / 5^-e is computed in 128-bit integers with its remainder.  Either way
 * all bits of the exact value that round-to-nearest-even needs (the first 53, the next
 * one and whether anything nonzero follows) are known, so the result is the correctly
 * rounded double, as strtod's is.  Everything else (more digits, larger exponents, hex,
 * inf, nan, malformed text) goes to strtod itself.
 */
#include "io/io_internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

#define MAX_DIGITS 19 /* 10^19 - 1 < 2^64 */
#define MAX_EXP10 27  /* 5^27 < 2^63 */

static const uint64_t pow5[MAX_EXP10 + 1] = {
    UINT64_C(1),
    UINT64_C(5),
    UINT64_C(25),
    UINT64_C(125),
    UINT64_C(625),
    UINT64_C(3125),
    UINT64_C(15625),
    UINT64_C(78125),
    UINT64_C(390625),
    UINT64_C(1953125),
    UINT64_C(9765625),
    UINT64_C(48828125),
    UINT64_C(244140625),
    UINT64_C(1220703125),
    UINT64_C(6103515625),
    UINT64_C(30517578125),
    UINT64_C(152587890625),
    UINT64_C(762939453125),
    UINT64_C(3814697265625),
    UINT64_C(19073486328125),
    UINT64_C(95367431640625),
    UINT64_C(476837158203125),
    UINT64_C(2384185791015625),
    UINT64_C(11920928955078125),
    UINT64_C(59604644775390625),
    UINT64_C(298023223876953125),
    UINT64_C(1490116119384765625),
    UINT64_C(7450580596923828125)
};

static int bitlen128(u128 q)
{
    uint64_t hi = (uint64_t)(q >> 64);
    return hi ? 128 - __builtin_clzll(hi) : 64 - __builtin_clzll((uint64_t)q);
}

/* (q + f) * 2^e2 rounded to nearest even, where 0 <= f < 1 and f > 0 iff sticky; q > 0.
 * 0 when the result would not be a normal double (strtod decides then). */
static int round_to_double(u128 q, int e2, int sticky, double *out)
{
    int nb = bitlen128(q);
    uint64_t mant;
    if (nb <= 53) {
        mant = (uint64_t)q << (53 - nb); /* sticky is 0 here: q carries every bit */
        e2 -= 53 - nb;
    } else {
        int sh = nb - 53;
        u128 rem = q & (((u128)1 << sh) - 1), half = (u128)1 << (sh - 1);
        mant = (uint64_t)(q >> sh);
        e2 += sh;
        if (rem > half || (rem == half && (sticky || (mant & 1u)))) {
            mant++;
            if (mant == UINT64_C(1) << 53) {
                mant >>= 1;
                e2++;
            }
        }
    }
    int biased = e2 + 52 + 1023; /* mant * 2^e2 = 1.f * 2^(e2 + 52) */
    if (biased <= 0 || biased >= 2047)
        return 0;
    uint64_t bits = (uint64_t)biased << 52 | (mant & ((UINT64_C(1) << 52) - 1));
    memcpy(out, &bits, sizeof *out);
    return 1;
}

/* w * 10^e10 correctly rounded, w > 0; 0 outside the exact range. */
static int exact_decimal(uint64_t w, int e10, double *out)
{
    if (e10 > MAX_EXP10 || e10 < -MAX_EXP10)
        return 0;
    if (e10 >= 0)
        return round_to_double((u128)w * pow5[e10], e10, 0, out);
    uint64_t d = pow5[-e10];
    int lz = __builtin_clzll(w);
    u128 n = (u128)(w << lz) << 64; /* quotient >= 2^64: far more than 54 bits */
    u128 q = n / d;
    int sticky = n - q * d != 0;
    return round_to_double(q, e10 - 64 - lz, sticky, out);
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

double io_strtod(const char *s, char **end)
{
    const char *p = s;
    int neg = *p == '-';
    if (*p == '-' || *p == '+')
        p++;
    uint64_t w = 0;
    int nd = 0, e10 = 0, any = 0;
    while (*p == '0') {
        p++;
        any = 1;
    }
    for (; is_digit(*p); p++, any = 1) {
        if (nd == MAX_DIGITS)
            return strtod(s, end);
        w = 10 * w + (uint64_t)(*p - '0');
        nd++;
    }
    if (*p == '.') {
        p++;
        if (nd == 0)
            for (; *p == '0'; p++, any = 1)
                e10--;
        for (; is_digit(*p); p++, any = 1) {
            if (nd == MAX_DIGITS)
                return strtod(s, end);
            w = 10 * w + (uint64_t)(*p - '0');
            nd++;
            e10--;
        }
    }
    /* no digits (inf, nan, ".", malformed) or hexadecimal ("0x"): strtod's business */
    if (!any || *p == 'x' || *p == 'X')
        return strtod(s, end);
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        int eneg = *q == '-';
        if (*q == '-' || *q == '+')
            q++;
        if (is_digit(*q)) { /* else the exponent is not part of the number */
            int x = 0;
            for (; is_digit(*q); q++)
                if (x < 100000)
                    x = 10 * x + (*q - '0');
            e10 += eneg ? -x : x;
            p = q;
        }
    }
    double v = 0;
    if (w != 0 && !exact_decimal(w, e10, &v))
        return strtod(s, end);
    if (end)
        *end = (char *)p;
    return neg ? -v : v;
}
