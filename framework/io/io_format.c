/* Number formatting for the writers: the bytes of printf's "%d", "%.17g" and "%.3f"
 * without printf.  printf's format parsing and its multi-precision digit generation were
 * a third of a small 2D run (three output files).  Each conversion here is exact: the
 * digits come from the double's exact value m * 2^e in 128-bit integers with
 * round-half-even, as glibc's printf rounds; values outside the ranges where that fits
 * go to snprintf, so every output byte is printf's (tests/unit/test_io_format.c compares
 * millions of values). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/io_internal.h"

typedef unsigned __int128 u128;

char *io_fmt_int(char *p, long long v)
{
    char tmp[24];
    int n = 0;
    unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
    do {
        tmp[n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (v < 0)
        *p++ = '-';
    while (n)
        *p++ = tmp[--n];
    return p;
}

/* |x| = m * 2^e with m an integer (m < 2^53); x finite and nonzero */
static void decompose(double x, uint64_t *m, int *e)
{
    int ex;
    double f = frexp(fabs(x), &ex); /* |x| = f 2^ex, f in [0.5, 1) */
    *m = (uint64_t)ldexp(f, 53);    /* exact: f has at most 53 significant bits */
    *e = ex - 53;
}

/* n >> s rounded half to even (s >= 0, s < 128) */
static u128 shift_round(u128 n, int s)
{
    if (s == 0)
        return n;
    u128 q = n >> s, r = n & (((u128)1 << s) - 1), half = (u128)1 << (s - 1);
    return (r > half || (r == half && (q & 1))) ? q + 1 : q;
}

/* 10^k for k in 0 ... 20 */
static u128 pow10_u128(int k)
{
    static const uint64_t p19[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull,
                                     1000000ull, 10000000ull, 100000000ull, 1000000000ull,
                                     10000000000ull, 100000000000ull, 1000000000000ull,
                                     10000000000000ull, 100000000000000ull,
                                     1000000000000000ull, 10000000000000000ull,
                                     100000000000000000ull, 1000000000000000000ull,
                                     10000000000000000000ull};
    return k < 20 ? (u128)p19[k] : (u128)p19[19] * 10u;
}

char *io_fmt_g17(char *p, double x)
{
    double a = fabs(x);
    if (x == 0.0) {
        if (signbit(x))
            *p++ = '-';
        *p++ = '0';
        return p;
    }
    /* fast range: the fixed notation of %g (decimal exponent -4 ... 16) and
     * |x| 10^k < 2^120 for the k used below */
    if (!(a >= 1e-4 && a < 1e16))
        return p + sprintf(p, "%.17g", x);
    uint64_t m;
    int e;
    decompose(x, &m, &e);
    /* X = floor(log10 a): from log10, corrected exactly below */
    int X = (int)floor(log10(a));
    const u128 lo = pow10_u128(16), hi = pow10_u128(17);
    u128 D = 0;
    for (int tries = 0; tries < 4; tries++) {
        int k = 16 - X; /* a 10^k in [10^16, 10^17), k in 0 ... 20 */
        if (k < 0 || k > 20)
            return p + sprintf(p, "%.17g", x);
        u128 n = (u128)m * pow10_u128(k);
        u128 fl;
        if (e >= 0) {
            if (e > 7) /* a < 1e16 < 2^54: never reached */
                return p + sprintf(p, "%.17g", x);
            n <<= e;
            fl = n;
            D = n;
        } else {
            fl = n >> -e;
            D = shift_round(n, -e);
        }
        if (fl < lo)
            X--;
        else if (fl >= hi)
            X++;
        else
            break;
        if (tries == 3)
            return p + sprintf(p, "%.17g", x);
    }
    if (D == hi) { /* rounded up to the next power of ten */
        D = lo;
        X++;
    }
    if (X < -4 || X >= 17)
        return p + sprintf(p, "%.17g", x);
    char dig[17];
    uint64_t d = (uint64_t)D; /* < 10^17: 64-bit divisions */
    for (int i = 16; i >= 0; i--) {
        dig[i] = (char)('0' + (int)(d % 10));
        d /= 10;
    }
    int nd = 17; /* significant digits left after removing trailing zeros */
    while (nd > 1 && dig[nd - 1] == '0')
        nd--;
    if (x < 0)
        *p++ = '-';
    if (X >= 0) {
        for (int i = 0; i <= X; i++)
            *p++ = dig[i];
        if (nd > X + 1) {
            *p++ = '.';
            for (int i = X + 1; i < nd; i++)
                *p++ = dig[i];
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -X - 1; i++)
            *p++ = '0';
        for (int i = 0; i < nd; i++)
            *p++ = dig[i];
    }
    return p;
}

char *io_fmt_f3(char *p, double x)
{
    double a = fabs(x);
    if (!(a < 1e15)) /* also NaN and infinities */
        return p + sprintf(p, "%.3f", x);
    u128 q = 0;
    if (a != 0.0) {
        uint64_t m;
        int e;
        decompose(x, &m, &e);
        u128 n = (u128)m * 1000u;
        if (e >= 0)
            q = n << e; /* a < 1e15 < 2^50: e < 0, kept for completeness */
        else if (-e < 127)
            q = shift_round(n, -e);
        /* else: a 1000 < 2^63 < half of 2^-e: rounds to 0 */
    }
    if (signbit(x))
        *p++ = '-';
    unsigned long long ip = (unsigned long long)(q / 1000u);
    unsigned frac = (unsigned)(q % 1000u);
    p = io_fmt_int(p, (long long)ip);
    *p++ = '.';
    *p++ = (char)('0' + frac / 100);
    *p++ = (char)('0' + frac / 10 % 10);
    *p++ = (char)('0' + frac % 10);
    return p;
}

void io_wbuf_init(io_wbuf *w, FILE *f)
{
    w->f = f;
    w->p = w->buf;
}

char *io_wbuf_flush(io_wbuf *w)
{
    if (w->p > w->buf)
        fwrite(w->buf, 1, (size_t)(w->p - w->buf), w->f);
    w->p = w->buf;
    return w->p;
}

void io_wbuf_str(io_wbuf *w, const char *s)
{
    size_t n = strlen(s);
    if (n > IO_WBUF_ROOM) {
        io_wbuf_flush(w);
        fwrite(s, 1, n, w->f);
        return;
    }
    char *p = io_wbuf_room(w);
    memcpy(p, s, n);
    w->p = p + n;
}
