/* Unit tests of the writers' number formatting (framework/io/io_format.c): the bytes of
 * io_fmt_int, io_fmt_g17 and io_fmt_f3 equal snprintf's "%lld", "%.17g" and "%.3f" for
 * edge cases (zeros, powers of ten and their neighbours, ties of the rounding, range
 * limits, infinities, NaN) and millions of random values of every magnitude; and io_wbuf
 * writes exactly what it was given across its flushes. */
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

/* valgrind runs set NOF_TEST_QUICK: a tenth of the random cases */
static int quick(void) { return getenv("NOF_TEST_QUICK") != NULL; }

static uint64_t rng_state = 0x2545f4914f6cdd1du;
static uint64_t rnd(void)
{
    rng_state = rng_state * 6364136223846793005u + 1442695040888963407u;
    uint64_t z = rng_state;
    z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdu;
    return z ^ (z >> 29);
}

static void same_g17(double x)
{
    char want[IO_WBUF_ROOM], got[IO_WBUF_ROOM];
    snprintf(want, sizeof want, "%.17g", x);
    *io_fmt_g17(got, x) = 0;
    if (strcmp(want, got) != 0)
        fail_msg("%%.17g of %a: printf '%s', io_fmt_g17 '%s'", x, want, got);
}

static void same_f3(double x)
{
    char want[IO_WBUF_ROOM], got[IO_WBUF_ROOM];
    snprintf(want, sizeof want, "%.3f", x);
    *io_fmt_f3(got, x) = 0;
    if (strcmp(want, got) != 0)
        fail_msg("%%.3f of %a: printf '%s', io_fmt_f3 '%s'", x, want, got);
}

static void same_int(long long v)
{
    char want[32], got[32];
    snprintf(want, sizeof want, "%lld", v);
    *io_fmt_int(got, v) = 0;
    if (strcmp(want, got) != 0)
        fail_msg("%%lld of %lld: printf '%s', io_fmt_int '%s'", v, want, got);
}

static void both(double x)
{
    same_g17(x);
    same_g17(-x);
    same_f3(x);
    same_f3(-x);
}

static void test_edge_cases(void **state)
{
    (void)state;
    static const double cases[] = {0.0, 1.0, 0.1, 0.2, 0.3, 0.5, 1.5, 2.5, 0.05, 0.25,
                                   0.0005, 0.0015, 0.0025, 0.0035, 1.0005, 2.0005, 0.125,
                                   1e-4, 9.9999999999999991e-5, 1.0000000000000001e-4,
                                   1e-5, 1e15, 1e16, 1e17, 9999999999999998.0,
                                   9999999999999999.0, 99999999999999984.0, 1e22, 1e-300,
                                   4.9e-324, DBL_MIN, DBL_MAX, 9007199254740991.0,
                                   9007199254740992.0, 4503599627370495.5, 123456.789,
                                   0.30000000000000004, 999.9995, 999.9994999999999,
                                   0.99999999999999989, 9.9999999999999982, 1e15 - 0.5,
                                   999999999999999.875, 1e15 + 0.125, 2.2250738585072014e-308};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        both(cases[i]);
        both(nextafter(cases[i], 0.0));
        both(nextafter(cases[i], INFINITY));
    }
    for (int k = -30; k <= 30; k++) { /* powers of ten and their neighbours */
        double p = pow(10.0, k);
        both(p);
        both(nextafter(p, 0.0));
        both(nextafter(p, INFINITY));
        for (int j = 1; j < 20; j++) /* ties of %.3f near p: (2j+1) / 2000 scaled */
            both(p * (2 * j + 1) / 2000.0);
    }
    for (int i = 0; i < 100000; i++) { /* exact ties of %.3f: halves of thousandths */
        both((2.0 * i + 1.0) / 2000.0);
        both(i / 8.0);
    }
    both(INFINITY);
    same_g17(NAN);
    same_f3(NAN);
    static const long long ints[] = {0, 1, -1, 9, 10, -10, 99, 100, 2147483647, -2147483647 - 1,
                                     9223372036854775807ll, -9223372036854775807ll - 1};
    for (size_t i = 0; i < sizeof ints / sizeof ints[0]; i++)
        same_int(ints[i]);
}

static void test_random(void **state)
{
    (void)state;
    long n = quick() ? 100000 : 1000000;
    for (long i = 0; i < n; i++) {
        if (i % 8 == 0) { /* every bit pattern: all magnitudes, NaNs, infinities */
            uint64_t b = rnd();
            double x;
            memcpy(&x, &b, sizeof x);
            same_g17(x);
            same_f3(x);
        }
        /* magnitudes of mesh coordinates: 1e-6 ... 1e6, and integers */
        double y = ldexp((double)(rnd() >> 11), -53) * pow(10.0, (double)(rnd() % 13) - 6.0);
        same_g17(y);
        same_f3(y);
        same_g17(-y);
        same_f3(-y);
        same_g17((double)(int64_t)(rnd() >> (rnd() % 64)));
        same_int((long long)rnd() >> (rnd() % 64));
        /* thousandths near ties, as SVG pixel coordinates are */
        double t = (double)(rnd() % 2000000) / 2000.0;
        same_f3(t);
        same_f3(-t);
    }
}

static void test_wbuf(void **state)
{
    (void)state;
    char *mem = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&mem, &len);
    assert_non_null(f);
    io_wbuf *w = malloc(sizeof *w);
    assert_non_null(w);
    io_wbuf_init(w, f);
    size_t want_len = 0;
    char *want = malloc(16u << 20);
    assert_non_null(want);
    for (int i = 0; i < 200000; i++) { /* several buffers' worth */
        char tmp[64];
        int n = snprintf(tmp, sizeof tmp, "%d %.17g,", i, i / 7.0);
        memcpy(want + want_len, tmp, (size_t)n);
        want_len += (size_t)n;
        w->p = io_fmt_int(io_wbuf_room(w), i);
        io_wbuf_char(w, ' ');
        w->p = io_fmt_g17(io_wbuf_room(w), i / 7.0);
        io_wbuf_str(w, ",");
    }
    io_wbuf_flush(w);
    fclose(f);
    assert_int_equal(len, want_len);
    assert_memory_equal(mem, want, want_len);
    free(mem);
    free(want);
    free(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_cases),
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_wbuf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
