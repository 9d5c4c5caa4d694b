/* Exact predicates against a GMP oracle: random inputs of several kinds (uniform, rounded
 * degenerate configurations a few ulps off, exact grids, extreme exponents, thin boxes),
 * and constructed degenerate and near-degenerate cases.  The oracle works on mpz
 * integers: every coordinate of one call is scaled by the same power of two, which keeps
 * every sign; its formulas are written independently of the library's. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <gmp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "predicates/predicates.h"

/* ---- random numbers (splitmix64: deterministic) ---------------------------------------- */

static uint64_t rng_state = 0x2545F4914F6CDD1DULL;

static uint64_t rng_u64(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/* uniform in [0, 1) with 53 random bits */
static double rng_unit(void)
{
    return (double)(rng_u64() >> 11) * 0x1p-53;
}

static double rng_range(double lo, double hi)
{
    return lo + (hi - lo) * rng_unit();
}

static int rng_int(int n)
{
    return (int)(rng_u64() % (uint64_t)n);
}

/* a few ulps away, in a random direction */
static double nudge(double x, int ulps)
{
    double dir = (rng_u64() & 1) ? INFINITY : -INFINITY;
    for (int k = 0; k < ulps; k++)
        x = nextafter(x, dir);
    return x;
}

/* ---- the oracle ------------------------------------------------------------------------ */

#define MAXC 16
static mpz_t oc[MAXC];  /* coordinates as integers */
static mpz_t ot[64];    /* scratch */

static void oracle_init(void)
{
    for (int i = 0; i < MAXC; i++)
        mpz_init2(oc[i], 256);
    for (int i = 0; i < 64; i++)
        mpz_init2(ot[i], 512);
}

/* Loads n coordinates as integers in units of 2^lsb (lsb = the smallest ulp exponent). */
static void oracle_load(const double *x, int n)
{
    int lsb = 0, have = 0;
    for (int i = 0; i < n; i++) {
        if (x[i] == 0.0)
            continue;
        int e;
        frexp(x[i], &e);
        if (!have || e - 53 < lsb)
            lsb = e - 53;
        have = 1;
    }
    for (int i = 0; i < n; i++) {
        if (x[i] == 0.0) {
            mpz_set_ui(oc[i], 0);
            continue;
        }
        int e;
        double m = ldexp(frexp(x[i], &e), 53); /* an integer below 2^53 */
        mpz_set_d(oc[i], m);
        mpz_mul_2exp(oc[i], oc[i], (mp_bitcnt_t)(e - 53 - lsb));
    }
}

/* det of the 3x3 matrix of row pointers */
static void det3(mpz_t out, mpz_t *r0, mpz_t *r1, mpz_t *r2)
{
    mpz_t *t = ot + 48;
    mpz_set_ui(out, 0);
    for (int j = 0; j < 3; j++) {
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        mpz_mul(t[0], r1[j1], r2[j2]);
        mpz_submul(t[0], r1[j2], r2[j1]);
        mpz_addmul(out, r0[j], t[0]);
    }
}

static int oracle_orient2d(const double *a, const double *b, const double *c)
{
    double x[6] = {a[0], a[1], b[0], b[1], c[0], c[1]};
    oracle_load(x, 6);
    for (int j = 0; j < 2; j++) {
        mpz_sub(ot[j], oc[j], oc[4 + j]);
        mpz_sub(ot[2 + j], oc[2 + j], oc[4 + j]);
    }
    mpz_mul(ot[4], ot[0], ot[3]);
    mpz_submul(ot[4], ot[1], ot[2]);
    return mpz_sgn(ot[4]);
}

static int oracle_incircle(const double *a, const double *b, const double *c, const double *d)
{
    double x[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
    oracle_load(x, 8);
    mpz_t *row = ot; /* 3 rows of 3 */
    for (int k = 0; k < 3; k++) {
        mpz_sub(row[3 * k], oc[2 * k], oc[6]);
        mpz_sub(row[3 * k + 1], oc[2 * k + 1], oc[7]);
        mpz_mul(row[3 * k + 2], row[3 * k], row[3 * k]);
        mpz_addmul(row[3 * k + 2], row[3 * k + 1], row[3 * k + 1]);
    }
    det3(ot[20], row, row + 3, row + 6);
    return mpz_sgn(ot[20]);
}

static int oracle_orient3d(const double *a, const double *b, const double *c, const double *d)
{
    double x[12];
    memcpy(x, a, 3 * sizeof *x);
    memcpy(x + 3, b, 3 * sizeof *x);
    memcpy(x + 6, c, 3 * sizeof *x);
    memcpy(x + 9, d, 3 * sizeof *x);
    oracle_load(x, 12);
    for (int i = 0; i < 9; i++)
        mpz_sub(ot[i], oc[i], oc[9 + i % 3]);
    det3(ot[20], ot, ot + 3, ot + 6);
    return mpz_sgn(ot[20]);
}

static int oracle_insphere(const double *a, const double *b, const double *c, const double *d,
                           const double *e)
{
    double x[15];
    const double *p[5] = {a, b, c, d, e};
    for (int k = 0; k < 5; k++)
        memcpy(x + 3 * k, p[k], 3 * sizeof *x);
    oracle_load(x, 15);
    mpz_t *row = ot; /* 4 rows of 4: x y z lift */
    for (int k = 0; k < 4; k++) {
        mpz_set_ui(row[4 * k + 3], 0);
        for (int j = 0; j < 3; j++) {
            mpz_sub(row[4 * k + j], oc[3 * k + j], oc[12 + j]);
            mpz_addmul(row[4 * k + 3], row[4 * k + j], row[4 * k + j]);
        }
    }
    /* Laplace expansion along the lift column */
    mpz_set_ui(ot[40], 0);
    for (int k = 0; k < 4; k++) {
        mpz_t *r[3];
        for (int i = 0, n = 0; i < 4; i++)
            if (i != k)
                r[n++] = row + 4 * i;
        det3(ot[41], r[0], r[1], r[2]);
        mpz_mul(ot[42], ot[41], row[4 * k + 3]);
        if ((k + 3) % 2 == 0)
            mpz_add(ot[40], ot[40], ot[42]);
        else
            mpz_sub(ot[40], ot[40], ot[42]);
    }
    return mpz_sgn(ot[40]);
}

static int oracle_in_diametral(int dim, const double *a, const double *b, const double *q)
{
    double x[9];
    memcpy(x, a, (size_t)dim * sizeof *x);
    memcpy(x + dim, b, (size_t)dim * sizeof *x);
    memcpy(x + 2 * dim, q, (size_t)dim * sizeof *x);
    oracle_load(x, 3 * dim);
    mpz_set_ui(ot[10], 0);
    for (int j = 0; j < dim; j++) {
        mpz_sub(ot[0], oc[2 * dim + j], oc[j]);
        mpz_sub(ot[1], oc[2 * dim + j], oc[dim + j]);
        mpz_submul(ot[10], ot[0], ot[1]);
    }
    return mpz_sgn(ot[10]);
}

/* Independent of the library's cross-product form: the circumcentre is a + R/(2D) from
 * the Gram system [u.u u.v; u.v v.v] (alpha, beta) = (u.u, v.v)/2, with
 * R = v.v (u.u - u.v) u + u.u (v.v - u.v) v and D = u.u v.v - (u.v)^2; q is inside iff
 * p.R - D |p|^2 > 0.  D = 0 (collinear) gives 0 by the library's definition. */
static int oracle_in_equatorial(const double *a, const double *b, const double *c,
                                const double *q)
{
    double x[12];
    const double *p[4] = {a, b, c, q};
    for (int k = 0; k < 4; k++)
        memcpy(x + 3 * k, p[k], 3 * sizeof *x);
    oracle_load(x, 12);
    mpz_t *u = ot, *v = ot + 3, *pv = ot + 6;
    mpz_t *uu = &ot[9], *vv = &ot[10], *uv = &ot[11], *D = &ot[12], *pp = &ot[13];
    mpz_t *ca = &ot[14], *cb = &ot[15], *pr = &ot[16], *t = &ot[17];
    for (int j = 0; j < 3; j++) {
        mpz_sub(u[j], oc[3 + j], oc[j]);
        mpz_sub(v[j], oc[6 + j], oc[j]);
        mpz_sub(pv[j], oc[9 + j], oc[j]);
    }
    mpz_set_ui(*uu, 0);
    mpz_set_ui(*vv, 0);
    mpz_set_ui(*uv, 0);
    mpz_set_ui(*pp, 0);
    for (int j = 0; j < 3; j++) {
        mpz_addmul(*uu, u[j], u[j]);
        mpz_addmul(*vv, v[j], v[j]);
        mpz_addmul(*uv, u[j], v[j]);
        mpz_addmul(*pp, pv[j], pv[j]);
    }
    mpz_mul(*D, *uu, *vv);
    mpz_submul(*D, *uv, *uv);
    if (mpz_sgn(*D) == 0)
        return 0;
    mpz_sub(*ca, *uu, *uv);
    mpz_mul(*ca, *ca, *vv); /* coefficient of u */
    mpz_sub(*cb, *vv, *uv);
    mpz_mul(*cb, *cb, *uu); /* coefficient of v */
    mpz_set_ui(*pr, 0);
    for (int j = 0; j < 3; j++) {
        mpz_mul(*t, *ca, u[j]);
        mpz_addmul(*t, *cb, v[j]);
        mpz_addmul(*pr, pv[j], *t);
    }
    mpz_submul(*pr, *D, *pp);
    return mpz_sgn(*pr);
}

static int sgn(double v)
{
    return (v > 0) - (v < 0);
}

/* ---- checking helpers: report the first mismatch with the exact inputs ------------------ */

static int mismatches;

static void report(const char *what, int got, int want, const double *x, int n)
{
    if (mismatches++ >= 3)
        return;
    fprintf(stderr, "%s: got %d, exact %d for", what, got, want);
    for (int i = 0; i < n; i++)
        fprintf(stderr, " %a", x[i]);
    fprintf(stderr, "\n");
}

static void check_orient2d(const double *p) /* a b c */
{
    int got = sgn(nof_orient2d(p, p + 2, p + 4)), want = oracle_orient2d(p, p + 2, p + 4);
    if (got != want)
        report("orient2d", got, want, p, 6);
}

static void check_incircle(const double *p) /* a b c d */
{
    int got = sgn(nof_incircle(p, p + 2, p + 4, p + 6));
    int want = oracle_incircle(p, p + 2, p + 4, p + 6);
    if (got != want)
        report("incircle", got, want, p, 8);
}

static void check_orient3d(const double *p)
{
    int got = sgn(nof_orient3d(p, p + 3, p + 6, p + 9));
    int want = oracle_orient3d(p, p + 3, p + 6, p + 9);
    if (got != want)
        report("orient3d", got, want, p, 12);
}

static void check_insphere(const double *p)
{
    int got = sgn(nof_insphere(p, p + 3, p + 6, p + 9, p + 12));
    int want = oracle_insphere(p, p + 3, p + 6, p + 9, p + 12);
    if (got != want)
        report("insphere", got, want, p, 15);
}

static void check_diametral(int dim, const double *p) /* a b q */
{
    int got = sgn(nof_in_diametral(dim, p, p + dim, p + 2 * dim));
    int want = oracle_in_diametral(dim, p, p + dim, p + 2 * dim);
    if (got != want)
        report(dim == 2 ? "in_diametral 2D" : "in_diametral 3D", got, want, p, 3 * dim);
}

static void check_equatorial(const double *p) /* a b c q */
{
    int got = sgn(nof_in_equatorial(p, p + 3, p + 6, p + 9));
    int want = oracle_in_equatorial(p, p + 3, p + 6, p + 9);
    if (got != want)
        report("in_equatorial", got, want, p, 12);
}

/* ---- input generators -------------------------------------------------------------------
 * Each fills npts points of dimension dim; `kind` selects the family. */

enum { KIND_UNIFORM, KIND_NEAR, KIND_GRID, KIND_WILD, KIND_SCALED_GRID, KIND_BOX, KIND_COUNT };

/* A degenerate configuration in real numbers, rounded: the last point is placed on the
 * line / circle / plane / sphere (shape) of the others, then some coordinates nudged. */
enum shape { ON_LINE, ON_CIRCLE, ON_PLANE, ON_SPHERE, ON_DIAMETRAL, ON_EQUATORIAL };

static void random_unit_vector(int dim, double *v)
{
    double n;
    do {
        n = 0;
        for (int j = 0; j < dim; j++) {
            v[j] = rng_range(-1, 1);
            n += v[j] * v[j];
        }
    } while (n < 1e-3 || n > 1);
    n = sqrt(n);
    for (int j = 0; j < dim; j++)
        v[j] /= n;
}

static double random_scale(void)
{
    /* 1e-9 .. 1e6 */
    return pow(10.0, rng_range(-9, 6));
}

static void gen_near(enum shape shape, int dim, int npts, double *p)
{
    double scale = random_scale();
    double centre[3], radius = scale * rng_range(0.1, 1);
    double off = rng_int(3) == 0 ? scale * 1e3 * rng_range(-1, 1) : 0.0; /* far from 0 */
    for (int j = 0; j < dim; j++)
        centre[j] = off + scale * rng_range(-1, 1);
    double e1[3], e2[3], t[3];
    random_unit_vector(dim, e1);
    random_unit_vector(dim, e2);
    if (dim == 3) { /* e2 orthonormal to e1: circles in the plane are true circles */
        double dot = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2], n = 0;
        for (int j = 0; j < 3; j++) {
            e2[j] -= dot * e1[j];
            n += e2[j] * e2[j];
        }
        n = sqrt(n) + 1e-300;
        for (int j = 0; j < 3; j++)
            e2[j] /= n;
    }
    for (int k = 0; k < npts; k++) {
        double *q = p + k * dim;
        switch (shape) {
        case ON_LINE: {
            double s = rng_range(-1, 1) * scale;
            for (int j = 0; j < dim; j++)
                q[j] = centre[j] + s * e1[j];
            break;
        }
        case ON_PLANE: {
            double s = rng_range(-1, 1) * scale, r = rng_range(-1, 1) * scale;
            for (int j = 0; j < dim; j++)
                q[j] = centre[j] + s * e1[j] + r * e2[j];
            break;
        }
        case ON_CIRCLE:
        case ON_SPHERE:
            random_unit_vector(dim, t);
            for (int j = 0; j < dim; j++)
                q[j] = centre[j] + radius * t[j];
            break;
        case ON_DIAMETRAL:
        case ON_EQUATORIAL:
            /* the first points anywhere; the query set below */
            random_unit_vector(dim, t);
            for (int j = 0; j < dim; j++)
                q[j] = centre[j] + radius * t[j];
            break;
        }
    }
    double *q = p + (npts - 1) * dim;
    if (shape == ON_DIAMETRAL) { /* q on the circle with diameter ab */
        double r2 = 0;
        for (int j = 0; j < dim; j++)
            r2 += (p[dim + j] - p[j]) * (p[dim + j] - p[j]);
        random_unit_vector(dim, t);
        for (int j = 0; j < dim; j++)
            q[j] = 0.5 * (p[j] + p[dim + j]) + 0.5 * sqrt(r2) * t[j];
    } else if (shape == ON_EQUATORIAL) { /* a, b, c on a circle in a random plane */
        for (int k = 0; k < 3; k++) {
            double ang = rng_range(0, 6.283185307179586);
            for (int j = 0; j < 3; j++)
                p[3 * k + j] = centre[j] + radius * (cos(ang) * e1[j] + sin(ang) * e2[j]);
        }
        random_unit_vector(3, t);
        for (int j = 0; j < 3; j++)
            q[j] = centre[j] + radius * t[j];
    }
    /* nudge a few coordinates by 0..3 ulps */
    int m = rng_int(3);
    for (int i = 0; i < m; i++) {
        int c = rng_int(npts * dim);
        p[c] = nudge(p[c], rng_int(4));
    }
}

/* Any finite double: random sign, mantissa and exponent in [base - spread, base + spread]
 * (below -1022 it is subnormal, above 1023 clamped), sometimes 0; with a full-range
 * spread also explicit subnormals. */
static double wild_double(int base, int spread)
{
    int r = rng_int(16);
    if (r == 0)
        return 0.0;
    double v;
    if (r == 1 && spread >= 1000)
        v = ldexp((double)(rng_u64() >> 12), -1074 + rng_int(8));
    else {
        int e = base - spread + rng_int(2 * spread + 1);
        e = e < -1100 ? -1100 : (e > 1023 ? 1023 : e);
        v = ldexp(1.0 + rng_unit(), e) * (e == 1023 ? 0.5 : 1.0);
    }
    return (rng_u64() & 1) ? -v : v;
}

static void gen_points(int kind, enum shape shape, int dim, int npts, double *p)
{
    int n = dim * npts;
    switch (kind) {
    case KIND_UNIFORM:
        for (int i = 0; i < n; i++)
            p[i] = rng_range(-1, 1);
        break;
    case KIND_NEAR:
        gen_near(shape, dim, npts, p);
        break;
    case KIND_GRID: /* small integers: exact degeneracies are frequent */
        for (int i = 0; i < n; i++)
            p[i] = (double)(rng_int(7) - 3);
        break;
    case KIND_WILD: { /* huge or tiny magnitudes, with a moderate spread */
        int base = -1074 + rng_int(2098), spread = rng_int(64);
        for (int i = 0; i < n; i++)
            p[i] = wild_double(base, spread);
        break;
    }
    case KIND_SCALED_GRID: { /* a grid at an extreme scale, maybe translated */
        int e = -1060 + rng_int(1900);
        double t = rng_int(2) ? ldexp(1.0, e + 40 + rng_int(10)) : 0.0;
        for (int i = 0; i < n; i++)
            p[i] = t + ldexp((double)(rng_int(9) - 4), e);
        break;
    }
    case KIND_BOX: { /* corners of a thin axis-aligned box, aspect 1e4 .. 1e8 */
        double lo[3], hi[3], len = random_scale();
        double off = rng_int(2) ? 1e3 * len * rng_range(-1, 1) : 0.0;
        for (int j = 0; j < dim; j++) {
            double size = j == 0 ? len : len * pow(10.0, -rng_range(4, 8));
            lo[j] = off + rng_range(-1, 1) * len;
            hi[j] = lo[j] + size;
        }
        for (int k = 0; k < npts; k++)
            for (int j = 0; j < dim; j++)
                p[k * dim + j] = rng_int(2) ? hi[j] : lo[j];
        if (rng_int(2)) {
            int c = rng_int(n);
            p[c] = nudge(p[c], 1 + rng_int(3));
        }
        break;
    }
    }
}

/* ---- random comparison tests ------------------------------------------------------------ */

#define NRANDOM 1000000

static void run_random(void (*check)(const double *), enum shape shape, int dim, int npts)
{
    double p[16];
    mismatches = 0;
    /* valgrind runs (NOF_TEST_QUICK) check memory use, not coverage: a tenth of the inputs;
     * the plain and sanitizer runs keep the 10^6 of the issue */
    int n = getenv("NOF_TEST_QUICK") ? NRANDOM / 10 : NRANDOM;
    for (int i = 0; i < n; i++) {
        gen_points(i % KIND_COUNT, shape, dim, npts, p);
        check(p);
    }
    assert_int_equal(mismatches, 0);
}

static void test_random_orient2d(void **state)
{
    (void)state;
    run_random(check_orient2d, ON_LINE, 2, 3);
}

static void test_random_incircle(void **state)
{
    (void)state;
    run_random(check_incircle, ON_CIRCLE, 2, 4);
}

static void test_random_orient3d(void **state)
{
    (void)state;
    run_random(check_orient3d, ON_PLANE, 3, 4);
}

static void test_random_insphere(void **state)
{
    (void)state;
    run_random(check_insphere, ON_SPHERE, 3, 5);
}

static void check_diametral2(const double *p)
{
    check_diametral(2, p);
}

static void check_diametral3(const double *p)
{
    check_diametral(3, p);
}

static void test_random_diametral(void **state)
{
    (void)state;
    run_random(check_diametral2, ON_DIAMETRAL, 2, 3);
    run_random(check_diametral3, ON_DIAMETRAL, 3, 3);
}

static void test_random_equatorial(void **state)
{
    (void)state;
    run_random(check_equatorial, ON_EQUATORIAL, 3, 4);
}

/* ---- conventions -------------------------------------------------------------------------- */

static void test_conventions(void **state)
{
    (void)state;
    double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, in[2] = {0.25, 0.25}, out[2] = {2, 2};
    assert_true(nof_orient2d(a, b, c) > 0);
    assert_true(nof_orient2d(a, c, b) < 0);
    assert_true(nof_incircle(a, b, c, in) > 0);
    assert_true(nof_incircle(a, b, c, out) < 0);
    assert_true(nof_incircle(b, a, c, in) < 0); /* clockwise flips the sign */
    double on[2] = {1, 1};
    assert_true(nof_incircle(a, b, c, on) == 0);

    double A[3] = {0, 0, 0}, B[3] = {1, 0, 0}, C[3] = {0, 1, 0}, below[3] = {0, 0, -1};
    double above[3] = {0, 0, 1};
    assert_true(nof_orient3d(A, B, C, below) > 0);
    assert_true(nof_orient3d(A, B, C, above) < 0);
    double centroid[3] = {0.25, 0.25, -0.25}, far[3] = {5, 5, 5}, onsph[3] = {1, 1, -1};
    assert_true(nof_insphere(A, B, C, below, centroid) > 0);
    assert_true(nof_insphere(A, B, C, below, far) < 0);
    assert_true(nof_insphere(B, A, C, below, centroid) < 0);
    assert_true(nof_insphere(A, B, C, below, onsph) == 0);

    double mid[2] = {0.5, 0.01}, corner[2] = {0, 1};
    assert_true(nof_in_diametral(2, a, b, mid) > 0);
    assert_true(nof_in_diametral(2, a, b, out) < 0);
    assert_true(nof_in_diametral(2, b, corner, a) == 0); /* right angle at a */
    double M3[3] = {0.5, 0.1, 0.1};
    assert_true(nof_in_diametral(3, A, B, M3) > 0);
    assert_true(nof_in_diametral(3, A, B, above) < 0);

    /* equatorial sphere of the right triangle (0,0,0) (6,0,0) (6,8,0): centre (3,4,0), r 5 */
    double E0[3] = {0, 0, 0}, E1[3] = {6, 0, 0}, E2[3] = {6, 8, 0};
    double top[3] = {3, 4, 5}, inside[3] = {3, 4, 4.9}, outside[3] = {3, 4, 5.1}, corner3[3] = {0, 8, 0};
    const double *T[3] = {E0, E1, E2};
    static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < 6; k++) { /* independent of the orientation and order of abc */
        const double *x = T[perm[k][0]], *y = T[perm[k][1]], *z = T[perm[k][2]];
        assert_true(nof_in_equatorial(x, y, z, top) == 0);
        assert_true(nof_in_equatorial(x, y, z, corner3) == 0);
        assert_true(nof_in_equatorial(x, y, z, inside) > 0);
        assert_true(nof_in_equatorial(x, y, z, outside) < 0);
        assert_true(nof_in_equatorial(x, y, z, E0) == 0);
    }
    double L0[3] = {0, 0, 0}, L1[3] = {1, 1, 1}, L2[3] = {3, 3, 3};
    assert_true(nof_in_equatorial(L0, L1, L2, inside) == 0); /* collinear: no sphere */
    assert_true(nof_in_equatorial(L0, L0, L0, L0) == 0);
}

static void test_table(void **state)
{
    (void)state;
    assert_int_equal(nof_predicates_table.struct_size, sizeof(nof_predicates));
    assert_ptr_equal(nof_predicates_table.orient2d, nof_orient2d);
    assert_ptr_equal(nof_predicates_table.incircle, nof_incircle);
    assert_ptr_equal(nof_predicates_table.orient3d, nof_orient3d);
    assert_ptr_equal(nof_predicates_table.insphere, nof_insphere);
    assert_ptr_equal(nof_predicates_table.in_diametral, nof_in_diametral);
    assert_ptr_equal(nof_predicates_table.in_equatorial, nof_in_equatorial);
}

static void test_nonfinite(void **state)
{
    (void)state;
    double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {NAN, 0, 1};
    double e[3] = {INFINITY, 1, 1};
    /* never a confident sign from garbage, never a crash */
    assert_true(isnan(nof_orient2d(a, b, d)));
    assert_true(isnan(nof_incircle(a, b, c, e)));
    assert_true(isnan(nof_orient3d(a, b, c, d)));
    assert_true(isnan(nof_insphere(a, b, c, e, d)));
    assert_true(isnan(nof_in_diametral(3, a, b, d)));
    assert_true(isnan(nof_in_diametral(4, a, b, c)));
    assert_true(isnan(nof_in_equatorial(a, b, c, e)));
}

/* ---- constructed degenerate and near-degenerate inputs ------------------------------------ */

/* Every ordering of the points of p (npts of dim) must agree with the oracle. */
static void check_all_orders(void (*check)(const double *), int dim, int npts, const double *p)
{
    int idx[6] = {0, 1, 2, 3, 4, 5};
    double q[18] = {0};
    /* Heap's algorithm over npts points */
    int cnt[6] = {0};
    for (int k = 0; k < npts; k++)
        memcpy(q + k * dim, p + idx[k] * dim, (size_t)dim * sizeof *q);
    check(q);
    int i = 0;
    while (i < npts) {
        if (cnt[i] < i) {
            int j = (i % 2 == 0) ? 0 : cnt[i];
            int t = idx[j];
            idx[j] = idx[i];
            idx[i] = t;
            for (int k = 0; k < npts; k++)
                memcpy(q + k * dim, p + idx[k] * dim, (size_t)dim * sizeof *q);
            check(q);
            cnt[i]++;
            i = 0;
        } else {
            cnt[i] = 0;
            i++;
        }
    }
}

static const double magnitudes[] = {1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6};

static void test_rectangles(void **state)
{
    (void)state;
    mismatches = 0;
    int zeros = 0;
    for (int m = 0; m < 6; m++)
        for (int aspect = 4; aspect <= 8; aspect++)
            for (int rep = 0; rep < 40; rep++) {
                double len = magnitudes[m], h = len * pow(10.0, -aspect);
                double x0 = rng_range(-1, 1) * len * (rep % 3 == 0 ? 1e4 : 1.0);
                double y0 = rng_range(-1, 1) * len;
                double p[8] = {x0, y0, x0 + len, y0, x0 + len, y0 + h, x0, y0 + h};
                /* the corners of an axis-aligned rectangle are exactly cocircular */
                assert_true(nof_incircle(p, p + 2, p + 4, p + 6) == 0);
                zeros++;
                check_all_orders(check_incircle, 2, 4, p);
                /* a few ulps off */
                double q[8];
                memcpy(q, p, sizeof q);
                int c = rng_int(8);
                q[c] = nudge(q[c], 1 + rng_int(3));
                check_all_orders(check_incircle, 2, 4, q);
                /* rotated: near-cocircular after rounding */
                double ang = rng_range(0, 3.14159), cs = cos(ang), sn = sin(ang);
                for (int k = 0; k < 4; k++) {
                    double x = p[2 * k] - x0, y = p[2 * k + 1] - y0;
                    q[2 * k] = x0 + cs * x - sn * y;
                    q[2 * k + 1] = y0 + sn * x + cs * y;
                }
                check_all_orders(check_incircle, 2, 4, q);
                /* nearly collinear triples of the thin rectangle */
                check_all_orders(check_orient2d, 2, 3, q);
                check_all_orders(check_orient2d, 2, 3, p);
                /* the far corner is on the diametral circle of the diagonal */
                double dq[6] = {p[0], p[1], p[4], p[5], p[2], p[3]};
                assert_true(nof_in_diametral(2, dq, dq + 2, dq + 4) == 0);
                check_diametral(2, dq);
                dq[4] = nudge(dq[4], 1);
                check_diametral(2, dq);
            }
    assert_int_equal(mismatches, 0);
    assert_true(zeros > 0);
}

static void test_boxes(void **state)
{
    (void)state;
    mismatches = 0;
    for (int m = 0; m < 6; m++)
        for (int aspect = 4; aspect <= 8; aspect++)
            for (int rep = 0; rep < 10; rep++) {
                double len = magnitudes[m];
                double lo[3], hi[3];
                for (int j = 0; j < 3; j++) {
                    lo[j] = rng_range(-1, 1) * len * (rep % 2 ? 1e3 : 1);
                    hi[j] = lo[j] + (j == 2 ? len * pow(10.0, -aspect) : len * rng_range(0.5, 1));
                }
                double corner[8][3];
                for (int k = 0; k < 8; k++)
                    for (int j = 0; j < 3; j++)
                        corner[k][j] = (k >> j) & 1 ? hi[j] : lo[j];
                /* any five corners are exactly cospherical, any four of a face coplanar */
                double p[15];
                for (int trial = 0; trial < 8; trial++) {
                    int used = 0;
                    for (int k = 0; k < 5; k++) {
                        int c;
                        do
                            c = rng_int(8);
                        while (used & (1 << c));
                        used |= 1 << c;
                        memcpy(p + 3 * k, corner[c], sizeof corner[c]);
                    }
                    assert_true(nof_insphere(p, p + 3, p + 6, p + 9, p + 12) == 0);
                    check_all_orders(check_insphere, 3, 5, p);
                    check_orient3d(p);
                    check_orient3d(p + 3);
                    /* equatorial sphere of three corners: the other corners of that face
                     * or of the box diagonal plane lie on it */
                    check_equatorial(p);
                    check_equatorial(p + 3);
                    check_diametral(3, p);
                    double q[15];
                    memcpy(q, p, sizeof q);
                    int c = rng_int(15);
                    q[c] = nudge(q[c], 1 + rng_int(2));
                    check_all_orders(check_insphere, 3, 5, q);
                    check_orient3d(q);
                    check_equatorial(q);
                    check_equatorial(q + 3);
                }
                /* a face: coplanar, and the equatorial sphere of three face corners holds
                 * the fourth */
                double f[12];
                int face[4] = {0, 1, 3, 2};
                for (int k = 0; k < 4; k++)
                    memcpy(f + 3 * k, corner[face[k]], sizeof corner[0]);
                assert_true(nof_orient3d(f, f + 3, f + 6, f + 9) == 0);
                assert_true(nof_in_equatorial(f, f + 3, f + 6, f + 9) == 0);
                check_all_orders(check_orient3d, 3, 4, f);
                check_all_orders(check_equatorial, 3, 4, f);
                f[9] = nudge(f[9], 1);
                check_all_orders(check_orient3d, 3, 4, f);
                check_all_orders(check_equatorial, 3, 4, f);
            }
    assert_int_equal(mismatches, 0);
}

/* Exactly cocircular / cospherical integer points, scaled and translated exactly, then a
 * few ulps off. */
static void test_integer_spheres(void **state)
{
    (void)state;
    mismatches = 0;
    /* on x^2 + y^2 = 25 and x^2 + y^2 + z^2 = 9 */
    static const double circ[][2] = {{5, 0}, {3, 4}, {0, 5}, {-4, 3}, {-5, 0}, {-3, -4}, {4, -3}};
    static const double sph[][3] = {{3, 0, 0}, {0, 3, 0}, {1, 2, 2}, {2, -1, 2}, {-2, 2, 1},
                                    {2, 2, -1}, {0, 0, -3}, {-1, -2, 2}};
    for (int rep = 0; rep < 2000; rep++) {
        int e = -1000 + rng_int(1900);
        double t = rng_int(2) ? ldexp(1.0, e + rng_int(45)) : 0.0;
        double p[15];
        int used = 0;
        for (int k = 0; k < 4; k++) {
            int c;
            do
                c = rng_int(7);
            while (used & (1 << c));
            used |= 1 << c;
            p[2 * k] = t + ldexp(circ[c][0], e);
            p[2 * k + 1] = t + ldexp(circ[c][1], e);
        }
        assert_true(nof_incircle(p, p + 2, p + 4, p + 6) == 0);
        check_incircle(p);
        {
            int c = rng_int(8);
            p[c] = nudge(p[c], 1);
        }
        check_incircle(p);
        used = 0;
        for (int k = 0; k < 5; k++) {
            int c;
            do
                c = rng_int(8);
            while (used & (1 << c));
            used |= 1 << c;
            for (int j = 0; j < 3; j++)
                p[3 * k + j] = t + ldexp(sph[c][j], e);
        }
        assert_true(nof_insphere(p, p + 3, p + 6, p + 9, p + 12) == 0);
        check_insphere(p);
        check_orient3d(p);
        {
            int c = rng_int(15);
            p[c] = nudge(p[c], 1);
        }
        check_insphere(p);
        check_orient3d(p);
    }
    assert_int_equal(mismatches, 0);
}

/* Points exactly on a line (small integer multiples of a direction), scaled to every
 * magnitude and moved a few ulps. */
static void test_lines(void **state)
{
    (void)state;
    mismatches = 0;
    for (int rep = 0; rep < 20000; rep++) {
        double dir[3] = {rng_int(7) - 3.0, rng_int(7) - 3.0, rng_int(7) - 3.0};
        double base[3] = {rng_range(-1, 1), rng_range(-1, 1), rng_range(-1, 1)};
        double scale = ldexp(1.0, -40 + rng_int(60)); /* ~1e-12 .. 1e6 */
        double p[12];
        for (int k = 0; k < 4; k++)
            for (int j = 0; j < 3; j++)
                p[3 * k + j] = ldexp(base[j], rng_int(3)) + (rng_int(9) - 4) * dir[j] * scale;
        double q2[6] = {p[0], p[1], p[3], p[4], p[6], p[7]};
        check_orient2d(q2);
        check_orient3d(p);
        check_equatorial(p);
        /* exactly collinear: integer multiples of dir from base */
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++)
                p[3 * k + j] = (k + 1) * dir[j] * scale;
        q2[0] = p[0], q2[1] = p[1], q2[2] = p[3], q2[3] = p[4], q2[4] = p[6], q2[5] = p[7];
        assert_true(nof_orient2d(q2, q2 + 2, q2 + 4) == 0);
        assert_true(nof_in_equatorial(p, p + 3, p + 6, p + 9) == 0);
        check_equatorial(p);
        {
            int c = rng_int(6);
            q2[c] = nudge(q2[c], 1 + rng_int(2));
        }
        check_orient2d(q2);
    }
    assert_int_equal(mismatches, 0);
}

/* Extreme magnitudes: huge, tiny, subnormal, differences that overflow. */
static void test_extremes(void **state)
{
    (void)state;
    mismatches = 0;
    const double big = DBL_MAX, tiny = DBL_TRUE_MIN;
    double p[15] = {big, 0, -big, 0, 0, tiny, 0, -tiny, tiny, tiny, big, big, -big, tiny, 0};
    check_orient2d(p);
    check_incircle(p);
    check_orient3d(p);
    check_insphere(p);
    check_diametral(2, p);
    check_diametral(3, p);
    check_equatorial(p);
    double s[6] = {tiny, 0, 0, tiny, 2 * tiny, tiny};
    assert_true(nof_orient2d(s, s + 2, s + 4) < 0);
    double t[6] = {0, 0, 0x1p-600, 0, 0, 0x1p-600}; /* the products underflow */
    assert_true(nof_orient2d(t, t + 2, t + 4) > 0);
    check_orient2d(t);
    /* the whole double range in one call (the slow, integer stage) */
    for (int rep = 0; rep < 5000; rep++) {
        for (int i = 0; i < 15; i++)
            p[i] = rng_int(4) ? wild_double(0, 1100) : p[rng_int(15)]; /* repeated values */
        check_orient2d(p);
        check_incircle(p);
        check_orient3d(p);
        check_insphere(p);
        check_diametral(3, p);
        check_equatorial(p);
    }
    assert_int_equal(mismatches, 0);
}

/* The reference point at the origin makes every difference exact, so the expansion stage
 * B decides, also with a wide spread of magnitudes (many limbs for stage D). */
static void test_exact_differences(void **state)
{
    (void)state;
    mismatches = 0;
    double p[15];
    for (int rep = 0; rep < 300000; rep++) {
        int spread = rng_int(80);
        for (int i = 0; i < 15; i++)
            p[i] = rng_int(5) ? wild_double(rng_int(40) - 20, spread) : p[rng_int(i + 1)];
        double q[15];
        memcpy(q, p, sizeof q);
        memset(q + 4, 0, 2 * sizeof *q); /* orient2d: c = 0 */
        check_orient2d(q);
        memset(q + 6, 0, 2 * sizeof *q); /* incircle: d = 0 */
        check_incircle(q);
        memcpy(q, p, sizeof q);
        memset(q + 9, 0, 3 * sizeof *q); /* orient3d: d = 0 */
        check_orient3d(q);
        memset(q + 12, 0, 3 * sizeof *q); /* insphere: e = 0 */
        check_insphere(q);
        memcpy(q, p, sizeof q);
        memset(q + 6, 0, 3 * sizeof *q); /* in_diametral: q = 0 */
        check_diametral(3, q);
    }
    assert_int_equal(mismatches, 0);
}

/* Thin boxes in a random orientation, as normal offsetting makes them: the corners are
 * rounded, so nearly cospherical, coplanar, right-angled. */
static void test_rotated_boxes(void **state)
{
    (void)state;
    mismatches = 0;
    for (int rep = 0; rep < 20000; rep++) {
        double axis[3][3], size[3], origin[3], corner[8][3];
        double len = magnitudes[rng_int(6)];
        for (int j = 0; j < 3; j++) {
            origin[j] = len * rng_range(-1, 1) * (rep % 2 ? 1e3 : 1);
            size[j] = len * (j == 2 ? pow(10.0, -rng_range(4, 8)) : rng_range(0.5, 1));
        }
        random_unit_vector(3, axis[0]);
        random_unit_vector(3, axis[1]);
        double dot = 0, n = 0;
        for (int j = 0; j < 3; j++)
            dot += axis[0][j] * axis[1][j];
        for (int j = 0; j < 3; j++) {
            axis[1][j] -= dot * axis[0][j];
            n += axis[1][j] * axis[1][j];
        }
        n = sqrt(n) + 1e-300;
        for (int j = 0; j < 3; j++)
            axis[1][j] /= n;
        for (int j = 0; j < 3; j++)
            axis[2][j] = axis[0][(j + 1) % 3] * axis[1][(j + 2) % 3] -
                         axis[0][(j + 2) % 3] * axis[1][(j + 1) % 3];
        for (int k = 0; k < 8; k++)
            for (int j = 0; j < 3; j++) {
                corner[k][j] = origin[j];
                for (int i = 0; i < 3; i++)
                    if ((k >> i) & 1)
                        corner[k][j] += size[i] * axis[i][j];
            }
        static const int sel[5][5] = {{0, 1, 2, 4, 7}, {0, 1, 3, 2, 5}, {0, 7, 1, 3, 6},
                                      {0, 1, 3, 2, 4}, {1, 2, 4, 7, 0}};
        double p[15];
        const int *c = sel[rng_int(5)];
        for (int k = 0; k < 5; k++)
            memcpy(p + 3 * k, corner[c[k]], sizeof corner[0]);
        check_insphere(p);
        check_orient3d(p);
        check_equatorial(p);
        check_diametral(3, p);
        /* their xy projections: parallelograms, thin and nearly degenerate */
        double r[8] = {corner[0][0], corner[0][1], corner[1][0], corner[1][1],
                       corner[3][0], corner[3][1], corner[2][0], corner[2][1]};
        check_incircle(r);
        check_orient2d(r);
        double dq[6] = {r[0], r[1], r[4], r[5], r[2], r[3]};
        check_diametral(2, dq);
    }
    assert_int_equal(mismatches, 0);
}

int main(void)
{
    oracle_init();
    if (getenv("PRED_TEST_FILTER")) /* e.g. PRED_TEST_FILTER='test_random_*' */
        cmocka_set_test_filter(getenv("PRED_TEST_FILTER"));
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conventions),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_nonfinite),
        cmocka_unit_test(test_rectangles),
        cmocka_unit_test(test_boxes),
        cmocka_unit_test(test_integer_spheres),
        cmocka_unit_test(test_lines),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_exact_differences),
        cmocka_unit_test(test_rotated_boxes),
        cmocka_unit_test(test_random_orient2d),
        cmocka_unit_test(test_random_incircle),
        cmocka_unit_test(test_random_orient3d),
        cmocka_unit_test(test_random_insphere),
        cmocka_unit_test(test_random_diametral),
        cmocka_unit_test(test_random_equatorial),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
