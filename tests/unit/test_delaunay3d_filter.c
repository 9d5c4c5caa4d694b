/* The static filters of the 3D kernel (nof_orient3d_box_bound, nof_insphere_box_bound):
 * wherever the stage-A determinant of points in a box exceeds the box's bound, its sign
 * must be the exact one (nof_orient3d / nof_insphere, themselves tested against GMP in
 * test_predicates).  Inputs: uniform points in boxes of many scales and offsets (the
 * filter should decide nearly all), points rounded onto a plane or sphere and nudged a
 * few ulps (the stage-A sign is often wrong there: the bound must reject those), and
 * tiny boxes where products underflow. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "predicates/predicates.h"
#include "predicates/predicates_filter.h"

static uint64_t rng_state = 0x3d5f17e2a9c4b681ULL;

static uint64_t rng_u64(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double rng_unit(void) { return (double)(rng_u64() >> 11) * 0x1p-53; }

static double nudge(double x, int ulps)
{
    double dir = (rng_u64() & 1) ? INFINITY : -INFINITY;
    for (int k = 0; k < ulps; k++)
        x = nextafter(x, dir);
    return x;
}

static int sgn(double x) { return (x > 0) - (x < 0); }

/* The extent the kernel computes for the box of the n points p[3i..3i+2]. */
static double box_extent(const double *p, int n)
{
    double extent = 0;
    for (int k = 0; k < 3; k++) {
        double lo = p[k], hi = p[k];
        for (int i = 1; i < n; i++) {
            lo = fmin(lo, p[3 * i + k]);
            hi = fmax(hi, p[3 * i + k]);
        }
        if (hi - lo > extent)
            extent = hi - lo;
    }
    return extent;
}

enum kind { UNIFORM, NEAR, TINY, NKINDS };

/* n points (4 for orient3d, 5 for insphere) of the given kind in a random box; NEAR puts
 * the last one on the plane / sphere of the others, rounded, then a few ulps off. */
static void gen(enum kind kind, int n, double *p)
{
    int e = kind == TINY ? -1000 - (int)(rng_u64() % 60) : (int)(rng_u64() % 80) - 40;
    double scale = ldexp(1.0, e), off[3];
    for (int k = 0; k < 3; k++)
        off[k] = (rng_u64() & 3) ? 0 : ldexp(rng_unit() - 0.5, e + (int)(rng_u64() % 8));
    if (kind != NEAR) {
        for (int i = 0; i < 3 * n; i++)
            p[i] = off[i % 3] + scale * rng_unit();
        return;
    }
    if (n == 4) { /* on the plane of three points: p = a + s (b - a) + t (c - a) */
        for (int i = 0; i < 9; i++)
            p[i] = off[i % 3] + scale * rng_unit();
        double s = rng_unit(), t = rng_unit();
        for (int k = 0; k < 3; k++)
            p[9 + k] = nudge(p[k] + s * (p[3 + k] - p[k]) + t * (p[6 + k] - p[k]),
                             (int)(rng_u64() % 4));
        return;
    }
    /* five points on a sphere of centre c and radius r */
    double c[3], r = 0.5 * scale;
    for (int k = 0; k < 3; k++)
        c[k] = off[k] + scale * rng_unit();
    for (int i = 0; i < 5; i++) {
        double u[3], len;
        do {
            for (int k = 0; k < 3; k++)
                u[k] = 2 * rng_unit() - 1;
            len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        } while (len < 0.1 || len > 1);
        for (int k = 0; k < 3; k++)
            p[3 * i + k] = nudge(c[k] + r * u[k] / len, i == 4 ? (int)(rng_u64() % 4) : 0);
    }
}

static void run(int n, double (*bound_of)(double), int *decided, int *total)
{
    int rounds = getenv("NOF_TEST_QUICK") ? 20000 : 200000;
    for (int kind = 0; kind < NKINDS; kind++) {
        decided[kind] = total[kind] = 0;
        for (int r = 0; r < rounds; r++) {
            double p[15], permanent, amp;
            gen((enum kind)kind, n, p);
            double bound = bound_of(box_extent(p, n));
            double det = n == 4 ? pred_orient3d_approx(p, p + 3, p + 6, p + 9, &permanent, &amp)
                                : pred_insphere_approx(p, p + 3, p + 6, p + 9, p + 12, &permanent,
                                                       &amp);
            total[kind]++;
            if (!(fabs(det) > bound))
                continue;
            decided[kind]++;
            double exact = n == 4 ? nof_orient3d(p, p + 3, p + 6, p + 9)
                                  : nof_insphere(p, p + 3, p + 6, p + 9, p + 12);
            if (sgn(det) != sgn(exact))
                fail_msg("kind %d: static filter sign %d, exact %d (det %.17g, bound %.17g)", kind,
                         sgn(det), sgn(exact), det, bound);
        }
    }
}

static void orient3d_box_filter(void **state)
{
    (void)state;
    int decided[NKINDS], total[NKINDS];
    run(4, nof_orient3d_box_bound, decided, total);
    /* useful: well-spread points are decided; near-coplanar ones mostly are not */
    assert_true(decided[UNIFORM] > 0.9 * total[UNIFORM]);
    assert_true(decided[NEAR] < 0.5 * total[NEAR]);
}

static void insphere_box_filter(void **state)
{
    (void)state;
    int decided[NKINDS], total[NKINDS];
    run(5, nof_insphere_box_bound, decided, total);
    assert_true(decided[UNIFORM] > 0.8 * total[UNIFORM]);
    assert_true(decided[NEAR] < 0.5 * total[NEAR]);
}

static void bounds_of_odd_extents(void **state)
{
    (void)state;
    assert_true(isinf(nof_orient3d_box_bound(NAN)));
    assert_true(isinf(nof_insphere_box_bound(INFINITY)));
    assert_true(isinf(nof_insphere_box_bound(0x1p300))); /* the bound itself overflows */
    /* one point (extent 0): still above the underflow floor, never 0 */
    assert_true(nof_orient3d_box_bound(0) > 0);
    assert_true(nof_insphere_box_bound(0) > 0);
    /* it grows with the box */
    assert_true(nof_insphere_box_bound(2.0) > nof_insphere_box_bound(1.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orient3d_box_filter),
        cmocka_unit_test(insphere_box_filter),
        cmocka_unit_test(bounds_of_odd_extents),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
