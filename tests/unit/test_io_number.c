/* Unit tests of io_strtod (framework/io/io_number.c): the value's bits and the end
 * pointer equal strtod's for edge cases, ties of round-to-nearest-even, every kind of
 * text strtod accepts or refuses, and millions of random decimals. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "io/io_internal.h"

static long nchecked;
/* valgrind runs set NOF_TEST_QUICK: a tenth of the random cases */
static int quick(void) { return getenv("NOF_TEST_QUICK") != NULL; }

static void same_as_strtod(const char *s)
{
    char *e1, *e2;
    double a = strtod(s, &e1), b = io_strtod(s, &e2);
    uint64_t x, y;
    memcpy(&x, &a, sizeof x);
    memcpy(&y, &b, sizeof y);
    if (x != y || e1 != e2)
        fail_msg("'%s': strtod %.17g (%016llx, %d chars), io_strtod %.17g (%016llx, %d chars)", s,
                 a, (unsigned long long)x, (int)(e1 - s), b, (unsigned long long)y, (int)(e2 - s));
    nchecked++;
}

static uint64_t rng_state = 0x853c49e6748fea9bu;
static uint64_t rnd(void)
{
    rng_state = rng_state * 6364136223846793005u + 1442695040888963407u;
    uint64_t z = rng_state;
    z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdu;
    return z ^ (z >> 29);
}

static void test_edge_cases(void **state)
{
    (void)state;
    static const char *cases[] = {
        "0", "-0", "+0", "0.0", "-0.0", "00000.00000e0", "0e999999", "1", "-1", "+1", "1.",
        ".5", "-.5e-3", "1.5", "0.1", "0.2", "0.3", "1e22", "1e23", "1e-22", "1e-23", "1e27",
        "1e28", "1e-27", "1e-28", "9007199254740992", "9007199254740993", "9007199254740994",
        "9007199254740995", "18014398509481983", "18014398509481985", "4503599627370496.5",
        "4503599627370497.5", "2251799813685248.25", "2251799813685248.75",
        "1125899906842624.125", "9999999999999999999", "10000000000000000000",
        "18446744073709551615", "18446744073709551616", "1234567890123456789e-27",
        "1234567890123456789e27", "0.0000000000000000000000000001", "1e-320", "4.9e-324",
        "2.2250738585072014e-308", "2.2250738585072011e-308", "1.7976931348623157e308",
        "1.7976931348623159e308", "1e309", "-1e309", "1e-400", "1e2147483648",
        "1e-2147483649", "1e", "1e+", "1e-", "1ex", "1.5,2", "1.5 x", "1.5#c", "1.5\r",
        "1.5\n2", "12x", "0x1p3", "0X1P-3", "-0x.8", "0x", "inf", "-inf", "INFINITY", "nan",
        "-nan", "nan(123)", ".", "-.", "+", "-", "", " 1", "\t-2.5", "e5", ".e5", "-.e5",
        "0.000000000000000000000000000000000001234", "123456789012345678901234567890",
        "1.00000000000000000000", "0.1000000000000000055511151231257827021181583404541015625",
        "0.30000000000000004", "0.7450580596923828125", "7450580596923828125e-27",
        "3.0517578125e-05", "1--1", "--1", "+-1", "1e+-1", "1.2.3", "1e5.5",
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
        same_as_strtod(cases[i]);
}

/* Exact midpoints between neighbouring doubles, with few enough digits for the fast
 * path, and their decimal neighbours: the tie must go to the even mantissa. */
static void test_ties(void **state)
{
    (void)state;
    char buf[64];
    for (int t = 0; t <= 4; t++)
        for (uint64_t j = 0; j < 2000; j++) {
            /* (2^53 + 2j + 1) / 2^t = (2^53 + 2j + 1) * 5^t / 10^t */
            uint64_t p5 = 1;
            for (int k = 0; k < t; k++)
                p5 *= 5;
            uint64_t w = ((UINT64_C(1) << 53) + 2 * j + 1) * p5;
            for (int d = -1; d <= 1; d++) {
                snprintf(buf, sizeof buf, "%llue-%d", (unsigned long long)(w + (uint64_t)d), t);
                same_as_strtod(buf);
            }
            /* integers: the tie of 2^54 + 2, 2^60 + 2^7, ... */
            int s = (int)(j % 11);
            uint64_t big = ((UINT64_C(1) << 53) + 2 * j + 1) << s;
            snprintf(buf, sizeof buf, "%llu", (unsigned long long)big);
            same_as_strtod(buf);
        }
    /* just above a midpoint, by less than the last bit of the 128-bit quotient: only the
     * remainder of the division tells that it is not a tie (found by an exact search) */
    static const char *above_tie[] = {
        "5599709397629541184e-27", "3545782456708479319e-27", "8197201990642285642e-27",
        "2721951754803760039e-27", "7817237003428632433e-26", "8418210376252904980e-27",
        "8312857692273623397e-27", "9149947697740637135e-27", "5929973350694220696e-26",
        "7970607528345827870e-26", "2473234234582904407e-27", "6913999816398729341e-27",
        "9375939728171126853e-27", "3393872129281967899e-27", "2412790270315037384e-27",
        "4614608903930378757e-25", "3775894944632363176e-27", "8565988244773313684e-27",
        "5366440746347801720e-27", "3186792312195400073e-27",
    };
    for (size_t i = 0; i < sizeof above_tie / sizeof *above_tie; i++) {
        same_as_strtod(above_tie[i]);
        snprintf(buf, sizeof buf, "0.%s", above_tie[i]); /* the same digits, other scale */
        same_as_strtod(buf);
    }
}

/* Round trips of random doubles as %.17g (the writers' format), %.16g and %g. */
static void test_random_doubles(void **state)
{
    (void)state;
    char buf[64];
    for (int i = 0; i < (quick() ? 40000 : 400000); i++) {
        uint64_t bits = rnd();
        double x;
        memcpy(&x, &bits, sizeof x);
        if (!isfinite(x))
            continue;
        double u = (double)(rnd() >> 11) / 9007199254740992.0; /* [0, 1), like the benches */
        const char *fmt[3] = {"%.17g", "%.16g", "%g"};
        for (int f = 0; f < 3; f++) {
            snprintf(buf, sizeof buf, fmt[f], x);
            same_as_strtod(buf);
            snprintf(buf, sizeof buf, fmt[f], u);
            same_as_strtod(buf);
            snprintf(buf, sizeof buf, fmt[f], u * 1e4 - 5e3);
            same_as_strtod(buf);
        }
    }
}

/* Random digit strings: 1 to 24 digits, leading zeros, a point anywhere, exponents near
 * and beyond the fast range, signs, and a separator after. */
static void test_random_strings(void **state)
{
    (void)state;
    char buf[96];
    for (int i = 0; i < (quick() ? 60000 : 600000); i++) {
        char *p = buf;
        uint64_t r = rnd();
        if (r & 1)
            *p++ = (r & 2) ? '-' : '+';
        int nlead = (int)((r >> 2) % 4), ndig = 1 + (int)((r >> 4) % 24);
        int dot = (int)((r >> 9) % (uint64_t)(nlead + ndig + 2)) - 1; /* -1: none */
        int pos = 0;
        for (int k = 0; k < nlead + ndig; k++, pos++) {
            if (pos == dot)
                *p++ = '.';
            *p++ = k < nlead ? '0' : (char)('0' + rnd() % 10);
        }
        if (pos == dot)
            *p++ = '.';
        uint64_t q = rnd();
        if (q & 1) {
            int range = (q & 2) ? 40 : 400;
            int ex = (int)((q >> 2) % (uint64_t)(2 * range + 1)) - range;
            p += sprintf(p, (q & 4) ? "e%d" : "E%+d", ex);
        }
        static const char tail[] = " ,\t#x\n";
        *p++ = tail[(q >> 8) % 6];
        *p = 0;
        same_as_strtod(buf);
    }
    print_message("%ld strings compared with strtod\n", nchecked);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_cases),
        cmocka_unit_test(test_ties),
        cmocka_unit_test(test_random_doubles),
        cmocka_unit_test(test_random_strings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
