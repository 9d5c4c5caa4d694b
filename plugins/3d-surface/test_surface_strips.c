/* Unit tests of the exact strips of extruded facets: detection (sloped rectangles yes;
 * axis-aligned facets and trapezoids no), points exactly on their lines and bit-identical
 * from both ends, every strip exactly planar and Delaunay in its plane, fold edges along the
 * lines with empty diametral spheres. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host/host.h"
#include "predicates/predicates.h"

#include "surface_strips.h"

static uint64_t rng_state = 12345;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void test_detect(void **state)
{
    (void)state;
    /* trench wall: (1.7, z 1.5) -> (1.5, z 2), extruded along y over [0, 2] */
    double xyz[] = {1.7, 0, 1.5, 1.5, 0, 2, 1.5, 2, 2, 1.7, 2, 1.5, 1.7, 1, 1.5};
    nof_idx v[] = {0, 1, 2, 3, 4};
    nof3d_strip_shape sh;
    assert_int_equal(nof3d_strip_detect(xyz, v, 5, &sh), 1);
    assert_int_equal(sh.axis, 1);
    assert_true(sh.dmin == 0 && sh.dmax == 2);
    assert_true(sh.line0[0] == 1.5 && sh.line0[2] == 2); /* canonical: smaller x first */
    /* axis-aligned facet: no */
    double flat[] = {0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    nof_idx w[] = {0, 1, 2, 3};
    assert_int_equal(nof3d_strip_detect(flat, w, 4, &sh), 0);
    /* a trapezoid (the lines span different ranges): no */
    double trap[] = {1.7, 0, 1.5, 1.5, 0.5, 2, 1.5, 2, 2, 1.7, 2, 1.5};
    assert_int_equal(nof3d_strip_detect(trap, w, 4, &sh), 0);
}

static void test_line_points_exact(void **state)
{
    (void)state;
    double xyz[] = {2.2999999999999998, 0, 1.5, 2.5, 0, 2, 2.5, 2, 2, 2.2999999999999998, 2, 1.5};
    nof_idx v[] = {0, 1, 2, 3};
    nof3d_strip_shape sh;
    assert_int_equal(nof3d_strip_detect(xyz, v, 4, &sh), 1);
    for (nof_idx m = 1; m < 40; m++)
        for (nof_idx k = 0; k <= m; k++) {
            double p[3], q[3];
            nof3d_strip_line_point(&sh, k, m, sh.dmin, p);
            nof3d_strip_line_point(&sh, k, m, sh.dmax, q);
            assert_true(p[0] == q[0] && p[2] == q[2] && p[1] == 0 && q[1] == 2);
            if (k == 0)
                assert_true(p[0] == 2.2999999999999998 && p[2] == 1.5);
            if (k == m)
                assert_true(p[0] == 2.5 && p[2] == 2);
        }
}

/* Mirrored spacing: the lines at k w0 from both lines (within rounding), the middle
 * strip(s) between w0 and 3 w0 wide, the end lines exact, for fractions from 1 to 1e-3. */
static void test_mirrored_lines(void **state)
{
    (void)state;
    double corner[] = {1.7, 0, 1.5, 1.5, 0, 2, 1.5, 3, 2, 1.7, 3, 1.5};
    nof_idx v[] = {0, 1, 2, 3};
    nof3d_strip_shape sh;
    assert_int_equal(nof3d_strip_detect(corner, v, 4, &sh), 1);
    assert_int_equal(nof3d_strip_mirror_count(0.6), 1);
    assert_int_equal(nof3d_strip_mirror_count(0.4), 2);   /* two halves of 1 > 2 * 0.4 */
    assert_int_equal(nof3d_strip_mirror_count(0.3), 3);   /* 0.3, 0.4, 0.3 */
    assert_int_equal(nof3d_strip_mirror_count(0.25), 3);  /* 0.25, 0.5, 0.25 */
    assert_int_equal(nof3d_strip_mirror_count(0.2), 5);   /* 0.2 five times */
    assert_int_equal(nof3d_strip_mirror_count(0.15), 6);  /* 0.15 twice, 0.2, 0.2, 0.15 twice */
    double W = nof3d_strip_width(&sh);
    for (int trial = 0; trial < 200; trial++) {
        double f = exp(-urand() * log(1000.0));
        sh.mirror_frac = f;
        nof_idx m = nof3d_strip_mirror_count(f);
        double prev[3], x[3];
        nof3d_strip_line_point(&sh, 0, m, 1, prev);
        assert_true(prev[0] == sh.line0[0] && prev[2] == sh.line0[2] && prev[1] == 1);
        double widest = 0, narrowest = HUGE_VAL;
        for (nof_idx k = 1; k <= m; k++) {
            nof3d_strip_line_point(&sh, k, m, 1, x);
            double w = hypot(x[0] - prev[0], x[2] - prev[2]);
            if (k == 1 || k == m) /* the strips at both lines: w0 (halves for m = 2) */
                assert_true(m <= 2 || fabs(w - f * W) <= 1e-12 * W);
            widest = fmax(widest, w);
            narrowest = fmin(narrowest, w);
            memcpy(prev, x, sizeof x);
        }
        assert_true(x[0] == sh.line1[0] && x[2] == sh.line1[2]);
        if (m > 1) {
            assert_true(narrowest >= f * W * (1 - 1e-9));
            assert_true(widest <= 3 * f * W * (1 + 1e-9) || m == 2);
        }
    }
    sh.mirror_frac = 0;
}

/* A strip between lines k and k+1 with random points along y: planar, Delaunay, and the
 * edges along the lines Gabriel when the spacing is below the width. */
static void test_zip_planar_delaunay(void **state)
{
    (void)state;
    const nof_host *h = nof_host_get();
    double corner[] = {1.7, 0, 1.5, 1.5, 0, 2, 1.5, 3, 2, 1.7, 3, 1.5};
    nof_idx v[] = {0, 1, 2, 3};
    nof3d_strip_shape sh;
    assert_int_equal(nof3d_strip_detect(corner, v, 4, &sh), 1);
    double width = nof3d_strip_width(&sh) / 7;
    for (int trial = 0; trial < 50; trial++) {
        enum { MAXN = 200 };
        double xyz[3 * 2 * MAXN];
        nof_idx A[MAXN], B[MAXN], na = 0, nb = 0;
        nof_idx k = 1 + (nof_idx)(urand() * 5);
        for (int side = 0; side < 2; side++) {
            nof_idx *L = side ? B : A, *n = side ? &nb : &na;
            double d = 0;
            while (1) {
                nof_idx id = (nof_idx)(side * MAXN + *n);
                nof3d_strip_line_point(&sh, k + (nof_idx)side, 7, d, xyz + 3 * id);
                L[(*n)++] = id;
                if (d == 3 || *n == MAXN - 1)
                    break;
                d = fmin(3, d + width * (0.3 + 0.7 * urand()));
                if (trial % 2 == 0 && side == 1) /* same spacing on both: cocircular quads */
                    d = xyz[3 * A[*n] + 1];
            }
        }
        assert_true(xyz[3 * A[na - 1] + 1] == 3 && xyz[3 * B[nb - 1] + 1] == 3);
        nof_idx tri[3 * 2 * MAXN];
        nof_idx nt = nof3d_strip_zip(h, xyz, 1, A, na, B, nb, tri);
        assert_int_equal(nt, na + nb - 2);
        for (nof_idx t = 0; t < nt; t++) {
            const double *p[3] = {xyz + 3 * tri[3 * t], xyz + 3 * tri[3 * t + 1], xyz + 3 * tri[3 * t + 2]};
            for (int s = 0; s < 2; s++) {
                const nof_idx *L = s ? B : A;
                for (nof_idx i = 0; i < (s ? nb : na); i++) {
                    const double *q = xyz + 3 * L[i];
                    assert_true(nof_orient3d(p[0], p[1], p[2], q) == 0);
                    assert_false(nof_in_equatorial(p[0], p[1], p[2], q) > 0);
                }
            }
        }
        /* edges along the lines: diametral spheres hold no point of the strip */
        for (int s = 0; s < 2; s++) {
            const nof_idx *L = s ? B : A;
            for (nof_idx i = 0; i + 1 < (s ? nb : na); i++)
                for (int s2 = 0; s2 < 2; s2++) {
                    const nof_idx *M = s2 ? B : A;
                    for (nof_idx j = 0; j < (s2 ? nb : na); j++)
                        assert_false(nof_in_diametral(3, xyz + 3 * L[i], xyz + 3 * L[i + 1],
                                                      xyz + 3 * M[j]) > 0);
                }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_detect),
        cmocka_unit_test(test_line_points_exact),
        cmocka_unit_test(test_zip_planar_delaunay),
        cmocka_unit_test(test_mirrored_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
