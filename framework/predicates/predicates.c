/* Exact geometric predicates: a floating-point filter with a proven error bound, then
 * adaptive expansion arithmetic, then exact integer arithmetic (docs/predicates.md).
 *
 * Stage A (filter): the determinant in doubles, accepted when
 *     |det| > errA * permanent   and   |det| > 2^-1000 * (1 + amplification)
 * errA is the published relative bound (Shewchuk 1997) or one derived here by counting
 * roundings, times (1 + 2^-30).  Products that underflow lose up to 2^-1075 each, later
 * multiplied by factors that `amplification` bounds; the second test makes those losses
 * (at most 2^20 of them) smaller than 2^-55 |det|, which the 2^-30 slack covers.  Both
 * tests stay in normal-range arithmetic (subnormal operands are slow).  Overflow gives
 * inf or NaN, which never passes.
 * Stage N (narrow integers), first on the exact path: when the coordinates of the call
 * span few bits (top - lsb), they are small integers in units of 2^lsb and the
 * determinant is evaluated in 128-bit integers (incircle, orient3d and insphere up to a
 * 60-bit span with a 320-bit accumulator).
 * Stage B/C (expansions): valid when every coordinate is a multiple of 2^lsb and below
 * 2^(top+1) with degree*lsb >= -950 and degree*(top+2) <= 960: then every product error
 * term is representable and nothing overflows.  Coordinates are scaled by a power of two
 * (which keeps every sign) to get there when possible.  B is the determinant of the
 * rounded differences as an expansion, exact when the differences were exact.  For
 * orient2d and orient3d, inexact differences go on to Shewchuk's B estimate and stage C
 * (first-order tail terms) with his bounds; for incircle, insphere and in_diametral they
 * go straight to stage D, which is faster there than long tail expansions (measured);
 * incircle and insphere also prefer D when the integers fit in one limb.
 * Stage D (integers): all coordinates as integers in units of 2^lsb, any finite input.
 * in_equatorial (degree 6, rarely hot) goes from the filter straight to stage D.
 */
#include "predicates/predicates.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "predicates/bigint.h"
#include "predicates/expansion.h"
#include "predicates/predicates_filter.h"

#define EPS 0x1p-53
/* Absorbs the underflow losses in the relative filter bound (see the top). */
#define SLACK (1.0 + 0x1p-30)
/* The filter's floor per unit of amplification: 2^75 times the largest loss of one
 * underflowing product. */
#define UNDERFLOW_FLOOR 0x1p-1000

#define RESULT_ERR ((3.0 + 8.0 * EPS) * EPS)

#define O2D_ERR_A ((3.0 + 16.0 * EPS) * EPS * SLACK)
#define O2D_ERR_B ((2.0 + 12.0 * EPS) * EPS)
#define O2D_ERR_C ((9.0 + 64.0 * EPS) * EPS * EPS)

#define ICC_ERR_A ((10.0 + 96.0 * EPS) * EPS * SLACK)

#define O3D_ERR_A ((7.0 + 56.0 * EPS) * EPS * SLACK)
#define O3D_ERR_B ((3.0 + 28.0 * EPS) * EPS)
#define O3D_ERR_C ((26.0 + 288.0 * EPS) * EPS * EPS)

#define ISP_ERR_A ((16.0 + 224.0 * EPS) * EPS * SLACK)

/* A straight-line program whose every monomial carries at most K roundings has error
 * <= gamma_K * permanent; with the permanent itself evaluated in floating point,
 * (K + 1) * EPS bounds it (docs/predicates.md).  K = 5 for in_diametral, 19 for
 * in_equatorial. */
#define DIAM_ERR_A (6.0 * EPS * SLACK)
#define EQU_ERR_A (20.0 * EPS * SLACK)

static inline double max2(double a, double b)
{
    return a > b ? a : b;
}

static inline int passes(double det, double bound)
{
    return det > bound || -det > bound;
}

/* Stage A's acceptance test (see the top of the file). */
static inline int filter_passes(double det, double relative_bound, double amplification)
{
    double a = fabs(det);
    return a > relative_bound && a > UNDERFLOW_FLOOR * (1.0 + amplification);
}

/* ---- input range, scaling ------------------------------------------------------------ */

enum range_kind { RANGE_ZERO, RANGE_FINITE, RANGE_NONFINITE };

typedef struct coord_range {
    enum range_kind kind;
    int lsb; /* every coordinate is a multiple of 2^lsb */
    int top; /* every coordinate is below 2^(top+1) in magnitude */
} coord_range;

static coord_range scan_range(const double *x, int n)
{
    coord_range r = {RANGE_ZERO, 0, 0};
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            r.kind = RANGE_NONFINITE;
            return r;
        }
        if (x[i] == 0.0)
            continue;
        int lsb = pred_lsb_exponent(x[i]), top = pred_top_exponent(x[i]);
        if (r.kind == RANGE_ZERO) {
            r.kind = RANGE_FINITE;
            r.lsb = lsb;
            r.top = top;
        } else {
            if (lsb < r.lsb)
                r.lsb = lsb;
            if (top > r.top)
                r.top = top;
        }
    }
    return r;
}

/* Scales x[0..n) by a power of two 2^*scale (possibly 0) so that expansion arithmetic on a
 * polynomial of the given degree in these coordinates is exact; 0 when no scale fits. */
static int fit_for_expansions(double *x, int n, int degree, const coord_range *r, int *scale)
{
    int lo = -(950 / degree) - r->lsb;     /* smallest s with degree*(lsb+s) >= -950 */
    int hi = 960 / degree - 2 - r->top;    /* largest s with degree*(top+s+2) <= 960 */
    if (lo > hi)
        return 0;
    int s = lo > 0 ? lo : (hi < 0 ? hi : 0);
    *scale = s;
    if (s != 0) {
        double f = ldexp(1.0, s);
        for (int i = 0; i < n; i++)
            x[i] *= f;
    }
    return 1;
}

/* ---- stage N: narrow integers -----------------------------------------------------------
 * When the coordinates of a call span few bits (top - lsb small: integer grids, values
 * with few significant bits), they are small integers in units of 2^lsb and the whole
 * determinant fits in a signed 128-bit integer: the cheapest exact evaluation.  With
 * B = top - lsb + 2, differences are below 2^B; each limit below keeps every
 * intermediate below 2^127. */

__extension__ typedef __int128 i128;

#define NARROW_ORIENT2D 61  /* 2B + 1 <= 127 */
#define NARROW_INCIRCLE 28  /* minors, lifts < 2^(2B+1); det < 2^(4B+4) */
#define NARROW_ORIENT3D 39  /* det < 2^(3B+3) */
#define NARROW_INSPHERE 22  /* cofactors < 2^(3B+3), lifts < 2^(2B+2); det < 2^(5B+7) */
#define NARROW_DIAMETRAL 60 /* det < 2^(2B+2) */

/* The coordinates in units of 2^lsb, when they span at most max_spread bits. */
static int narrow_integers(const double *x, int n, const coord_range *r, int max_spread,
                           int64_t *out)
{
    if (r->top - r->lsb > max_spread || r->lsb < -1022 || r->lsb > 1022)
        return 0;
    /* 2^-lsb, built from its bits; x * 2^-lsb is an exact integer below 2^62 */
    uint64_t bits = (uint64_t)(1023 - r->lsb) << 52;
    double f;
    memcpy(&f, &bits, sizeof f);
    for (int i = 0; i < n; i++)
        out[i] = (int64_t)(x[i] * f);
    return 1;
}

static double narrow_result(i128 det, int degree, int lsb)
{
    return pred_ldexp_keep_sign((double)det, (long)degree * lsb);
}

/* Up to 60-bit spans, incircle, orient3d and insphere still fit in 320 bits: minors and
 * lifts in i128, the products in a 320-bit two's complement accumulator. */
#define WIDE_SPREAD 60 /* B <= 62: minors < 2^125, lifts < 2^126, insphere < 2^317 */
#define WIDE_WORDS 5

typedef struct wide_acc {
    uint64_t w[WIDE_WORDS]; /* two's complement, least significant word first */
} wide_acc;

__extension__ typedef unsigned __int128 u128;

static u128 magnitude(i128 a)
{
    return a < 0 ? -(u128)a : (u128)a;
}

/* acc += (neg ? -1 : 1) * m, for a magnitude m of WIDE_WORDS words below 2^318. */
static void wide_add(wide_acc *acc, uint64_t *m, int neg)
{
    if (neg) { /* two's complement of the magnitude */
        uint64_t carry = 1;
        for (int k = 0; k < WIDE_WORDS; k++) {
            m[k] = ~m[k] + carry;
            carry = carry && m[k] == 0;
        }
    }
    uint64_t carry = 0;
    for (int k = 0; k < WIDE_WORDS; k++) {
        u128 sum = (u128)acc->w[k] + m[k] + carry;
        acc->w[k] = (uint64_t)sum;
        carry = (uint64_t)(sum >> 64);
    }
}

/* m = |a| * |b| (four words, the fifth 0) for |a|, |b| < 2^127. */
static void wide_product(uint64_t *m, u128 ua, u128 ub)
{
    uint64_t a0 = (uint64_t)ua, a1 = (uint64_t)(ua >> 64);
    uint64_t b0 = (uint64_t)ub, b1 = (uint64_t)(ub >> 64);
    u128 p00 = (u128)a0 * b0, p01 = (u128)a0 * b1, p10 = (u128)a1 * b0, p11 = (u128)a1 * b1;
    u128 t = (u128)(uint64_t)(p00 >> 64) + (uint64_t)p01 + (uint64_t)p10;
    m[0] = (uint64_t)p00;
    m[1] = (uint64_t)t;
    t = (t >> 64) + (uint64_t)(p01 >> 64) + (uint64_t)(p10 >> 64) + (uint64_t)p11;
    m[2] = (uint64_t)t;
    m[3] = (uint64_t)(t >> 64) + (uint64_t)(p11 >> 64);
    m[4] = 0;
}

/* acc += a * b */
static void wide_addmul(wide_acc *acc, i128 a, i128 b)
{
    uint64_t m[WIDE_WORDS];
    wide_product(m, magnitude(a), magnitude(b));
    wide_add(acc, m, (a < 0) != (b < 0));
}

/* acc += a * b * c */
static void wide_addmul3(wide_acc *acc, i128 a, i128 b, int64_t c)
{
    uint64_t m[WIDE_WORDS];
    wide_product(m, magnitude(a), magnitude(b));
    uint64_t uc = c < 0 ? -(uint64_t)c : (uint64_t)c, carry = 0;
    for (int k = 0; k < WIDE_WORDS; k++) {
        u128 t = (u128)m[k] * uc + carry;
        m[k] = (uint64_t)t;
        carry = (uint64_t)(t >> 64);
    }
    wide_add(acc, m, ((a < 0) != (b < 0)) != (c < 0));
}

/* The sign of acc times about its magnitude, times 2^exp2. */
static double wide_result(const wide_acc *acc, long exp2)
{
    int neg = (int64_t)acc->w[WIDE_WORDS - 1] < 0;
    uint64_t m[WIDE_WORDS], carry = 1;
    for (int k = 0; k < WIDE_WORDS; k++) { /* magnitude */
        m[k] = neg ? ~acc->w[k] + carry : acc->w[k];
        if (neg)
            carry = carry && m[k] == 0;
    }
    double v = 0.0;
    for (int k = WIDE_WORDS - 1; k >= 0; k--)
        v = v * 0x1p64 + (double)m[k];
    return pred_ldexp_keep_sign(neg ? -v : v, exp2);
}

/* r = a*b - c*d */
static void big_det2(pred_big *r, const pred_big *a, const pred_big *b, const pred_big *c,
                     const pred_big *d, pred_big *tmp)
{
    pred_big_mul(r, a, b);
    pred_big_mul(tmp, c, d);
    pred_big_sub(r, r, tmp);
}

/* r = a*a + b*b (+ c*c when c) */
static void big_norm2(pred_big *r, const pred_big *a, const pred_big *b, const pred_big *c,
                      pred_big *tmp)
{
    pred_big_mul(r, a, a);
    pred_big_mul(tmp, b, b);
    pred_big_add(r, r, tmp);
    if (c) {
        pred_big_mul(tmp, c, c);
        pred_big_add(r, r, tmp);
    }
}

/* r += s * a * b  (s = +1 or -1) */
static void big_addmul(pred_big *r, int s, const pred_big *a, const pred_big *b, pred_big *tmp)
{
    pred_big_mul(tmp, a, b);
    if (s > 0)
        pred_big_add(r, r, tmp);
    else
        pred_big_sub(r, r, tmp);
}

/* ---- orient2d ------------------------------------------------------------------------ */

static double orient2d_approx(const double *a, const double *b, const double *c,
                              double *permanent)
{
    double detleft = (a[0] - c[0]) * (b[1] - c[1]);
    double detright = (a[1] - c[1]) * (b[0] - c[0]);
    *permanent = fabs(detleft) + fabs(detright);
    return detleft - detright;
}

/* x holds the coordinates scaled by 2^s, all multiples of 2^lsb. */
static double orient2d_big(const double *x, int lsb, int s)
{
    pred_big acx, acy, bcx, bcy, det, tmp;
    pred_big_from_diff(&acx, x[0], x[4], lsb);
    pred_big_from_diff(&acy, x[1], x[5], lsb);
    pred_big_from_diff(&bcx, x[2], x[4], lsb);
    pred_big_from_diff(&bcy, x[3], x[5], lsb);
    big_det2(&det, &acx, &bcy, &acy, &bcx, &tmp);
    return pred_big_approx(&det, 2L * (lsb - s));
}

static double orient2d_exact(const double *pa, const double *pb, const double *pc)
{
    double x[6] = {pa[0], pa[1], pb[0], pb[1], pc[0], pc[1]};
    coord_range r = scan_range(x, 6);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    int64_t X[6];
    if (narrow_integers(x, 6, &r, NARROW_ORIENT2D, X)) {
        int64_t acx = X[0] - X[4], acy = X[1] - X[5], bcx = X[2] - X[4], bcy = X[3] - X[5];
        return narrow_result((i128)acx * bcy - (i128)acy * bcx, 2, r.lsb);
    }
    int s = 0;
    if (fit_for_expansions(x, 6, 2, &r, &s)) {
        const double *a = x, *b = x + 2, *c = x + 4;
        double permanent;
        orient2d_approx(a, b, c, &permanent);
        double acx = a[0] - c[0], bcx = b[0] - c[0], acy = a[1] - c[1], bcy = b[1] - c[1];
        double e[4];
        int n = pred_exp_two_two_diff(acx, bcy, acy, bcx, e);
        double acxt = pred_exp_diff_tail(a[0], c[0], acx);
        double bcxt = pred_exp_diff_tail(b[0], c[0], bcx);
        double acyt = pred_exp_diff_tail(a[1], c[1], acy);
        double bcyt = pred_exp_diff_tail(b[1], c[1], bcy);
        if (acxt == 0.0 && bcxt == 0.0 && acyt == 0.0 && bcyt == 0.0)
            return pred_ldexp_keep_sign(pred_exp_top(n, e), -2L * s);
        double det = pred_exp_estimate(n, e);
        if (passes(det, O2D_ERR_B * permanent))
            return pred_ldexp_keep_sign(det, -2L * s);
        double bound = O2D_ERR_C * permanent + RESULT_ERR * fabs(det);
        det += (acx * bcyt + bcy * acxt) - (acy * bcxt + bcx * acyt);
        if (passes(det, bound))
            return pred_ldexp_keep_sign(det, -2L * s);
    }
    return orient2d_big(x, r.lsb + s, s);
}

double nof_orient2d(const double *a, const double *b, const double *c)
{
    double detleft = (a[0] - c[0]) * (b[1] - c[1]);
    double detright = (a[1] - c[1]) * (b[0] - c[0]);
    double det = detleft - detright;
    /* no cancellation: the sign is that of the larger term (rounding keeps signs, and an
     * underflow to zero only hides a term smaller than any non-zero one) */
    if ((detleft > 0.0 && detright <= 0.0) || (detleft < 0.0 && detright >= 0.0) ||
        (detleft == 0.0 && (detright > 0.0 || detright < 0.0)))
        return det;
    double permanent = fabs(detleft) + fabs(detright);
    if (filter_passes(det, O2D_ERR_A * permanent, 0.0))
        return det;
    return orient2d_exact(a, b, c);
}

/* ---- shared expansion helpers ---------------------------------------------------------- */

static void negate(int n, double *e)
{
    for (int i = 0; i < n; i++)
        e[i] = -e[i];
}

/* h = (v[0]^2 + ... + v[dim-1]^2) * e, for elen <= 24 and dim <= 3; h holds 12 elen. */
static int lift_times(int elen, const double *e, const double *v, int dim, double *h)
{
    double tmp[48], sq[3][96], sum2[192];
    int n[3];
    for (int k = 0; k < dim; k++)
        n[k] = pred_exp_scale2(elen, e, v[k], tmp, sq[k]);
    int ns = pred_exp_sum(n[0], sq[0], n[1], sq[1], dim == 3 ? sum2 : h);
    if (dim == 3)
        ns = pred_exp_sum(ns, sum2, n[2], sq[2], h);
    return ns;
}

/* h = z1 e1 + z2 e2 + z3 e3 for 4-component e's; h holds 24. */
static int combine3(const double *e1, int n1, double z1, const double *e2, int n2, double z2,
                    const double *e3, int n3, double z3, double *h)
{
    double t1[8], t2[8], t3[8], t12[16];
    int m1 = pred_exp_scale(n1, e1, z1, t1);
    int m2 = pred_exp_scale(n2, e2, z2, t2);
    int m3 = pred_exp_scale(n3, e3, z3, t3);
    int m12 = pred_exp_sum(m1, t1, m2, t2, t12);
    return pred_exp_sum(m12, t12, m3, t3, h);
}

/* Whether stage D's coordinate differences fit in one 64-bit limb. */
static int one_limb(const coord_range *r)
{
    return r->top - r->lsb <= 62;
}

static int all_zero(const double *t, int n)
{
    for (int i = 0; i < n; i++)
        if (t[i] != 0.0)
            return 0;
    return 1;
}

/* ---- incircle ------------------------------------------------------------------------ */

static double incircle_approx(const double *a, const double *b, const double *c,
                              const double *d, double *permanent, double *amplification)
{
    double adx = a[0] - d[0], ady = a[1] - d[1];
    double bdx = b[0] - d[0], bdy = b[1] - d[1];
    double cdx = c[0] - d[0], cdy = c[1] - d[1];
    double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, alift = adx * adx + ady * ady;
    double cdxady = cdx * ady, adxcdy = adx * cdy, blift = bdx * bdx + bdy * bdy;
    double adxbdy = adx * bdy, bdxady = bdx * ady, clift = cdx * cdx + cdy * cdy;
    *permanent = (fabs(bdxcdy) + fabs(cdxbdy)) * alift + (fabs(cdxady) + fabs(adxcdy)) * blift +
                 (fabs(adxbdy) + fabs(bdxady)) * clift;
    /* an underflowed minor product is multiplied by a lift, an underflowed square by a
     * minor, and |minor| <= (sum of two lifts) / 2 */
    *amplification = max2(max2(alift, blift), clift);
    return alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
}

static double incircle_big(const double *x, int lsb, int s)
{
    pred_big d[6], bc, ca, ab, lift, det, tmp, tmp2;
    for (int i = 0; i < 6; i++)
        pred_big_from_diff(&d[i], x[i], x[6 + i % 2], lsb);
    /* d[0..5] = adx ady bdx bdy cdx cdy */
    big_det2(&bc, &d[2], &d[5], &d[4], &d[3], &tmp);
    big_det2(&ca, &d[4], &d[1], &d[0], &d[5], &tmp);
    big_det2(&ab, &d[0], &d[3], &d[2], &d[1], &tmp);
    det.len = 0;
    det.neg = 0;
    const pred_big *minor[3] = {&bc, &ca, &ab};
    for (int k = 0; k < 3; k++) {
        big_norm2(&lift, &d[2 * k], &d[2 * k + 1], NULL, &tmp);
        big_addmul(&det, 1, &lift, minor[k], &tmp2);
    }
    return pred_big_approx(&det, 4L * (lsb - s));
}

static double incircle_exact(const double *pa, const double *pb, const double *pc,
                             const double *pd)
{
    double x[8] = {pa[0], pa[1], pb[0], pb[1], pc[0], pc[1], pd[0], pd[1]};
    coord_range r = scan_range(x, 8);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    int64_t X[8];
    if (narrow_integers(x, 8, &r, NARROW_INCIRCLE, X)) {
        int64_t adx = X[0] - X[6], ady = X[1] - X[7], bdx = X[2] - X[6], bdy = X[3] - X[7];
        int64_t cdx = X[4] - X[6], cdy = X[5] - X[7];
        i128 bc = (i128)bdx * cdy - (i128)cdx * bdy;
        i128 ca = (i128)cdx * ady - (i128)adx * cdy;
        i128 ab = (i128)adx * bdy - (i128)bdx * ady;
        i128 alift = (i128)adx * adx + (i128)ady * ady;
        i128 blift = (i128)bdx * bdx + (i128)bdy * bdy;
        i128 clift = (i128)cdx * cdx + (i128)cdy * cdy;
        return narrow_result(alift * bc + blift * ca + clift * ab, 4, r.lsb);
    }
    if (narrow_integers(x, 8, &r, WIDE_SPREAD, X)) {
        int64_t adx = X[0] - X[6], ady = X[1] - X[7], bdx = X[2] - X[6], bdy = X[3] - X[7];
        int64_t cdx = X[4] - X[6], cdy = X[5] - X[7];
        wide_acc acc = {{0, 0, 0, 0, 0}};
        wide_addmul(&acc, (i128)adx * adx + (i128)ady * ady, (i128)bdx * cdy - (i128)cdx * bdy);
        wide_addmul(&acc, (i128)bdx * bdx + (i128)bdy * bdy, (i128)cdx * ady - (i128)adx * cdy);
        wide_addmul(&acc, (i128)cdx * cdx + (i128)cdy * cdy, (i128)adx * bdy - (i128)bdx * ady);
        return wide_result(&acc, 4L * r.lsb);
    }
    int s = 0;
    if (fit_for_expansions(x, 8, 4, &r, &s)) {
        const double *a = x, *b = x + 2, *c = x + 4, *d = x + 6;
        double adx = a[0] - d[0], ady = a[1] - d[1];
        double bdx = b[0] - d[0], bdy = b[1] - d[1];
        double cdx = c[0] - d[0], cdy = c[1] - d[1];
        double t[6] = {
            pred_exp_diff_tail(a[0], d[0], adx), pred_exp_diff_tail(a[1], d[1], ady),
            pred_exp_diff_tail(b[0], d[0], bdx), pred_exp_diff_tail(b[1], d[1], bdy),
            pred_exp_diff_tail(c[0], d[0], cdx), pred_exp_diff_tail(c[1], d[1], cdy)};
        /* The expansion is exact when the differences are; but with inexact ones, or
         * coordinates that are one-limb integers, stage D is faster (measured:
         * docs/predicates.md). */
        if (all_zero(t, 6) && !one_limb(&r)) {
            double bc[4], ca[4], ab[4], adet[32], bdet[32], cdet[32], abdet[64], det_e[96];
            int nbc = pred_exp_two_two_diff(bdx, cdy, cdx, bdy, bc);
            int nca = pred_exp_two_two_diff(cdx, ady, adx, cdy, ca);
            int nab = pred_exp_two_two_diff(adx, bdy, bdx, ady, ab);
            double av[2] = {adx, ady}, bv[2] = {bdx, bdy}, cv[2] = {cdx, cdy};
            int na = lift_times(nbc, bc, av, 2, adet);
            int nb = lift_times(nca, ca, bv, 2, bdet);
            int nc = lift_times(nab, ab, cv, 2, cdet);
            int nabd = pred_exp_sum(na, adet, nb, bdet, abdet);
            int n = pred_exp_sum(nabd, abdet, nc, cdet, det_e);
            return pred_ldexp_keep_sign(pred_exp_top(n, det_e), -4L * s);
        }
    }
    return incircle_big(x, r.lsb + s, s);
}

double nof_incircle(const double *a, const double *b, const double *c, const double *d)
{
    double permanent, amp;
    double det = incircle_approx(a, b, c, d, &permanent, &amp);
    if (filter_passes(det, ICC_ERR_A * permanent, amp))
        return det;
    return incircle_exact(a, b, c, d);
}

/* ---- orient3d ------------------------------------------------------------------------ */

static double orient3d_big(const double *x, int lsb, int s)
{
    pred_big d[9], minor, det, tmp, tmp2;
    for (int i = 0; i < 9; i++)
        pred_big_from_diff(&d[i], x[i], x[9 + i % 3], lsb);
    /* d[3k + j] = coordinate j of point k minus that of the fourth point */
    det.len = 0;
    det.neg = 0;
    for (int k = 0; k < 3; k++) {
        const pred_big *p = &d[3 * ((k + 1) % 3)], *q = &d[3 * ((k + 2) % 3)];
        big_det2(&minor, &p[0], &q[1], &q[0], &p[1], &tmp);
        big_addmul(&det, 1, &d[3 * k + 2], &minor, &tmp2);
    }
    return pred_big_approx(&det, 3L * (lsb - s));
}

static double orient3d_exact(const double *pa, const double *pb, const double *pc,
                             const double *pd)
{
    double x[12] = {pa[0], pa[1], pa[2], pb[0], pb[1], pb[2],
                    pc[0], pc[1], pc[2], pd[0], pd[1], pd[2]};
    coord_range r = scan_range(x, 12);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    int64_t X[12];
    if (narrow_integers(x, 12, &r, NARROW_ORIENT3D, X)) {
        int64_t v[9];
        for (int i = 0; i < 9; i++)
            v[i] = X[i] - X[9 + i % 3];
        /* v[3k + j]: coordinate j of point k minus that of d */
        i128 bc = (i128)v[3] * v[7] - (i128)v[6] * v[4];
        i128 ca = (i128)v[6] * v[1] - (i128)v[0] * v[7];
        i128 ab = (i128)v[0] * v[4] - (i128)v[3] * v[1];
        return narrow_result(v[2] * bc + v[5] * ca + v[8] * ab, 3, r.lsb);
    }
    if (narrow_integers(x, 12, &r, WIDE_SPREAD, X)) {
        int64_t v[9];
        for (int i = 0; i < 9; i++)
            v[i] = X[i] - X[9 + i % 3];
        wide_acc acc = {{0, 0, 0, 0, 0}};
        wide_addmul(&acc, v[2], (i128)v[3] * v[7] - (i128)v[6] * v[4]);
        wide_addmul(&acc, v[5], (i128)v[6] * v[1] - (i128)v[0] * v[7]);
        wide_addmul(&acc, v[8], (i128)v[0] * v[4] - (i128)v[3] * v[1]);
        return wide_result(&acc, 3L * r.lsb);
    }
    int s = 0;
    if (fit_for_expansions(x, 12, 3, &r, &s)) {
        const double *a = x, *b = x + 3, *c = x + 6, *d = x + 9;
        double permanent, amp;
        pred_orient3d_approx(a, b, c, d, &permanent, &amp);
        double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
        double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
        double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
        double bc[4], ca[4], ab[4], adet[8], bdet[8], cdet[8], abdet[16], det_e[24];
        int nbc = pred_exp_two_two_diff(bdx, cdy, cdx, bdy, bc);
        int nca = pred_exp_two_two_diff(cdx, ady, adx, cdy, ca);
        int nab = pred_exp_two_two_diff(adx, bdy, bdx, ady, ab);
        int na = pred_exp_scale(nbc, bc, adz, adet);
        int nb = pred_exp_scale(nca, ca, bdz, bdet);
        int nc = pred_exp_scale(nab, ab, cdz, cdet);
        int nabd = pred_exp_sum(na, adet, nb, bdet, abdet);
        int n = pred_exp_sum(nabd, abdet, nc, cdet, det_e);
        double t[9];
        for (int k = 0; k < 3; k++) {
            t[3 * k] = pred_exp_diff_tail(x[3 * k], d[0], x[3 * k] - d[0]);
            t[3 * k + 1] = pred_exp_diff_tail(x[3 * k + 1], d[1], x[3 * k + 1] - d[1]);
            t[3 * k + 2] = pred_exp_diff_tail(x[3 * k + 2], d[2], x[3 * k + 2] - d[2]);
        }
        if (all_zero(t, 9))
            return pred_ldexp_keep_sign(pred_exp_top(n, det_e), -3L * s);
        double det = pred_exp_estimate(n, det_e);
        if (passes(det, O3D_ERR_B * permanent))
            return pred_ldexp_keep_sign(det, -3L * s);
        double adxt = t[0], adyt = t[1], adzt = t[2], bdxt = t[3], bdyt = t[4], bdzt = t[5];
        double cdxt = t[6], cdyt = t[7], cdzt = t[8];
        double bound = O3D_ERR_C * permanent + RESULT_ERR * fabs(det);
        det += (adz * ((bdx * cdyt + cdy * bdxt) - (bdy * cdxt + cdx * bdyt)) +
                adzt * (bdx * cdy - bdy * cdx)) +
               (bdz * ((cdx * adyt + ady * cdxt) - (cdy * adxt + adx * cdyt)) +
                bdzt * (cdx * ady - cdy * adx)) +
               (cdz * ((adx * bdyt + bdy * adxt) - (ady * bdxt + bdx * adyt)) +
                cdzt * (adx * bdy - ady * bdx));
        if (passes(det, bound))
            return pred_ldexp_keep_sign(det, -3L * s);
    }
    return orient3d_big(x, r.lsb + s, s);
}

double nof_orient3d(const double *a, const double *b, const double *c, const double *d)
{
    double permanent, amp;
    double det = pred_orient3d_approx(a, b, c, d, &permanent, &amp);
    if (filter_passes(det, O3D_ERR_A * permanent, amp))
        return det;
    return orient3d_exact(a, b, c, d);
}

/* ---- insphere ------------------------------------------------------------------------ */

static double insphere_big(const double *x, int lsb, int s)
{
    pred_big d[12], minor[6], cof, lift, det, tmp, tmp2;
    for (int i = 0; i < 12; i++)
        pred_big_from_diff(&d[i], x[i], x[12 + i % 3], lsb);
    /* d[3k + j]: coordinate j of point k (a, b, c, d) minus that of e.  The xy minors
     * m(p, q) = p.x q.y - q.x p.y for the pairs ab bc cd da ac bd. */
    static const int pair[6][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}, {1, 3}};
    for (int k = 0; k < 6; k++) {
        const pred_big *p = &d[3 * pair[k][0]], *q = &d[3 * pair[k][1]];
        big_det2(&minor[k], &p[0], &q[1], &q[0], &p[1], &tmp);
    }
    enum { AB, BC, CD, DA, AC, BD };
    /* det = dlift abc - clift dab + blift cda - alift bcd, each cofactor z1 m1 + z2 m2 +
     * z3 m3 with the signs below */
    static const struct { int lift, sign, z[3], m[3], ms[3]; } term[4] = {
        {3, +1, {0, 1, 2}, {BC, AC, AB}, {+1, -1, +1}}, /* abc */
        {2, -1, {3, 0, 1}, {AB, BD, DA}, {+1, +1, +1}}, /* dab */
        {1, +1, {2, 3, 0}, {DA, AC, CD}, {+1, +1, +1}}, /* cda */
        {0, -1, {1, 2, 3}, {CD, BD, BC}, {+1, -1, +1}}, /* bcd */
    };
    det.len = 0;
    det.neg = 0;
    for (int t = 0; t < 4; t++) {
        cof.len = 0;
        cof.neg = 0;
        for (int j = 0; j < 3; j++)
            big_addmul(&cof, term[t].ms[j], &d[3 * term[t].z[j] + 2], &minor[term[t].m[j]], &tmp);
        int p = term[t].lift;
        big_norm2(&lift, &d[3 * p], &d[3 * p + 1], &d[3 * p + 2], &tmp);
        big_addmul(&det, term[t].sign, &lift, &cof, &tmp2);
    }
    return pred_big_approx(&det, 5L * (lsb - s));
}

static double insphere_exact(const double *pa, const double *pb, const double *pc,
                             const double *pd, const double *pe)
{
    double x[15];
    const double *p[5] = {pa, pb, pc, pd, pe};
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 3; j++)
            x[3 * k + j] = p[k][j];
    coord_range r = scan_range(x, 15);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    int64_t X[15];
    if (narrow_integers(x, 15, &r, NARROW_INSPHERE, X)) {
        int64_t v[4][3];
        for (int k = 0; k < 4; k++)
            for (int j = 0; j < 3; j++)
                v[k][j] = X[3 * k + j] - X[12 + j];
        i128 m[4][4]; /* m[i][k]: xy minor of points i and k */
        for (int i = 0; i < 4; i++)
            for (int k = 0; k < 4; k++)
                m[i][k] = (i128)v[i][0] * v[k][1] - (i128)v[k][0] * v[i][1];
        i128 lift[4];
        for (int k = 0; k < 4; k++)
            lift[k] = (i128)v[k][0] * v[k][0] + (i128)v[k][1] * v[k][1] + (i128)v[k][2] * v[k][2];
        /* cofactor of points i j k: det[i; j; k] = iz m(j,k) - jz m(i,k) + kz m(i,j) */
        i128 abc = v[0][2] * m[1][2] - v[1][2] * m[0][2] + v[2][2] * m[0][1];
        i128 abd = v[0][2] * m[1][3] - v[1][2] * m[0][3] + v[3][2] * m[0][1];
        i128 acd = v[0][2] * m[2][3] - v[2][2] * m[0][3] + v[3][2] * m[0][2];
        i128 bcd = v[1][2] * m[2][3] - v[2][2] * m[1][3] + v[3][2] * m[1][2];
        i128 det = (lift[3] * abc - lift[2] * abd) + (lift[1] * acd - lift[0] * bcd);
        return narrow_result(det, 5, r.lsb);
    }
    if (narrow_integers(x, 15, &r, WIDE_SPREAD, X)) {
        int64_t v[4][3];
        for (int k = 0; k < 4; k++)
            for (int j = 0; j < 3; j++)
                v[k][j] = X[3 * k + j] - X[12 + j];
        i128 m[4][4], lift[4];
        for (int i = 0; i < 4; i++) {
            for (int k = 0; k < 4; k++)
                m[i][k] = (i128)v[i][0] * v[k][1] - (i128)v[k][0] * v[i][1];
            lift[i] = (i128)v[i][0] * v[i][0] + (i128)v[i][1] * v[i][1] + (i128)v[i][2] * v[i][2];
        }
        /* det = Σ ± lift_l det[i; j; k] over the other three points i < j < k, with
         * det[i; j; k] = iz m(j,k) - jz m(i,k) + kz m(i,j) */
        static const int others[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
        wide_acc acc = {{0, 0, 0, 0, 0}};
        for (int l = 0; l < 4; l++) {
            int i = others[l][0], j = others[l][1], k = others[l][2];
            i128 sl = (l % 2) ? lift[l] : -lift[l]; /* -alift, +blift, -clift, +dlift */
            wide_addmul3(&acc, sl, m[j][k], v[i][2]);
            wide_addmul3(&acc, sl, m[i][k], -v[j][2]);
            wide_addmul3(&acc, sl, m[i][j], v[k][2]);
        }
        return wide_result(&acc, 5L * r.lsb);
    }
    int s = 0;
    if (fit_for_expansions(x, 15, 5, &r, &s)) {
        const double *e = x + 12;
        double v[4][3], t[12];
        for (int k = 0; k < 4; k++)
            for (int j = 0; j < 3; j++) {
                v[k][j] = x[3 * k + j] - e[j];
                t[3 * k + j] = pred_exp_diff_tail(x[3 * k + j], e[j], v[k][j]);
            }
        /* as in incircle_exact */
        if (!all_zero(t, 12) || one_limb(&r))
            return insphere_big(x, r.lsb + s, s);
        static const int pair[6][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}, {1, 3}};
        double m[6][4];
        int nm[6];
        for (int k = 0; k < 6; k++) {
            const double *p0 = v[pair[k][0]], *q0 = v[pair[k][1]];
            nm[k] = pred_exp_two_two_diff(p0[0], q0[1], q0[0], p0[1], m[k]);
        }
        enum { AB, BC, CD, DA, AC, BD };
        double cof[24], part[4][288], half[2][576], det_e[1152];
        int ncof, npart[4];
        /* abc = aez bc - bez ac + cez ab, bcd = bez cd - cez bd + dez bc,
         * cda = cez da + dez ac + aez cd, dab = dez ab + aez bd + bez da;
         * det = dlift abc - clift dab + blift cda - alift bcd */
        ncof = combine3(m[BC], nm[BC], v[0][2], m[AC], nm[AC], -v[1][2], m[AB], nm[AB], v[2][2], cof);
        npart[0] = lift_times(ncof, cof, v[3], 3, part[0]);
        ncof = combine3(m[AB], nm[AB], v[3][2], m[BD], nm[BD], v[0][2], m[DA], nm[DA], v[1][2], cof);
        npart[1] = lift_times(ncof, cof, v[2], 3, part[1]);
        negate(npart[1], part[1]);
        ncof = combine3(m[DA], nm[DA], v[2][2], m[AC], nm[AC], v[3][2], m[CD], nm[CD], v[0][2], cof);
        npart[2] = lift_times(ncof, cof, v[1], 3, part[2]);
        ncof = combine3(m[CD], nm[CD], v[1][2], m[BD], nm[BD], -v[2][2], m[BC], nm[BC], v[3][2], cof);
        npart[3] = lift_times(ncof, cof, v[0], 3, part[3]);
        negate(npart[3], part[3]);
        int nh0 = pred_exp_sum(npart[0], part[0], npart[1], part[1], half[0]);
        int nh1 = pred_exp_sum(npart[2], part[2], npart[3], part[3], half[1]);
        int n = pred_exp_sum(nh0, half[0], nh1, half[1], det_e);
        return pred_ldexp_keep_sign(pred_exp_top(n, det_e), -5L * s);
    }
    return insphere_big(x, r.lsb + s, s);
}

double nof_insphere(const double *a, const double *b, const double *c, const double *d,
                    const double *e)
{
    double permanent, amp;
    double det = pred_insphere_approx(a, b, c, d, e, &permanent, &amp);
    if (filter_passes(det, ISP_ERR_A * permanent, amp))
        return det;
    return insphere_exact(a, b, c, d, e);
}

/* ---- static filters for points in a box ------------------------------------------------
 * Every operation of stage A is monotone on non-negative operands, so evaluating its
 * permanent and amplification with every coordinate difference at its largest possible
 * magnitude `extent` gives values at least as large as any call in the box would compute:
 * a determinant beyond the bound below passes stage A's own test for every such call. */

double nof_orient3d_box_bound(double extent)
{
    if (!(extent >= 0) || !isfinite(extent))
        return INFINITY;
    const double far[3] = {extent, extent, extent}, zero[3] = {0, 0, 0};
    double permanent, amp;
    pred_orient3d_approx(far, far, far, zero, &permanent, &amp);
    return max2(O3D_ERR_A * permanent, UNDERFLOW_FLOOR * (1.0 + amp));
}

double nof_insphere_box_bound(double extent)
{
    if (!(extent >= 0) || !isfinite(extent))
        return INFINITY;
    const double far[3] = {extent, extent, extent}, zero[3] = {0, 0, 0};
    double permanent, amp;
    pred_insphere_approx(far, far, far, far, zero, &permanent, &amp);
    double b = max2(ISP_ERR_A * permanent, UNDERFLOW_FLOOR * (1.0 + amp));
    return isfinite(b) ? b : INFINITY;
}

/* ---- in_diametral -------------------------------------------------------------------- */

static double diametral_big(int dim, const double *x, int lsb, int s)
{
    pred_big qa, qb, det, tmp;
    det.len = 0;
    det.neg = 0;
    for (int j = 0; j < dim; j++) {
        pred_big_from_diff(&qa, x[2 * dim + j], x[j], lsb);
        pred_big_from_diff(&qb, x[2 * dim + j], x[dim + j], lsb);
        big_addmul(&det, -1, &qa, &qb, &tmp);
    }
    return pred_big_approx(&det, 2L * (lsb - s));
}

static double diametral_exact(int dim, const double *pa, const double *pb, const double *pq)
{
    double x[9];
    for (int j = 0; j < dim; j++) {
        x[j] = pa[j];
        x[dim + j] = pb[j];
        x[2 * dim + j] = pq[j];
    }
    int n = 3 * dim;
    coord_range r = scan_range(x, n);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    int64_t X[9];
    if (narrow_integers(x, n, &r, NARROW_DIAMETRAL, X)) {
        i128 det = 0;
        for (int j = 0; j < dim; j++)
            det -= (i128)(X[2 * dim + j] - X[j]) * (X[2 * dim + j] - X[dim + j]);
        return narrow_result(det, 2, r.lsb);
    }
    int s = 0;
    if (fit_for_expansions(x, n, 2, &r, &s)) {
        const double *a = x, *b = x + dim, *q = x + 2 * dim;
        double acc[2][6], term[2];
        int len = 0, cur = 0, exact_diffs = 1;
        for (int j = 0; j < dim; j++) {
            double qa = q[j] - a[j], qb = q[j] - b[j];
            if (pred_exp_diff_tail(q[j], a[j], qa) != 0.0 || pred_exp_diff_tail(q[j], b[j], qb) != 0.0)
                exact_diffs = 0;
            pred_exp_two_product(-qa, qb, &term[1], &term[0]);
            len = pred_exp_sum(len, acc[cur], 2, term, acc[1 - cur]);
            cur = 1 - cur;
        }
        if (exact_diffs)
            return pred_ldexp_keep_sign(pred_exp_top(len, acc[cur]), -2L * s);
    }
    return diametral_big(dim, x, r.lsb + s, s);
}

double nof_in_diametral(int dim, const double *a, const double *b, const double *q)
{
    if (dim != 2 && dim != 3)
        return NAN;
    double det = 0.0, permanent = 0.0;
    for (int j = 0; j < dim; j++) {
        double t = (q[j] - a[j]) * (q[j] - b[j]);
        det -= t;
        permanent += fabs(t);
    }
    if (filter_passes(det, DIAM_ERR_A * permanent, 0.0))
        return det;
    return diametral_exact(dim, a, b, q);
}

/* ---- in_equatorial ------------------------------------------------------------------- */

/* With p = q - a, u = b - a, v = c - a, w = u x v, the circumcentre of abc is
 * a + N / (2 |w|^2), N = |u|^2 (v x w) + |v|^2 (w x u), so q is strictly inside the
 * equatorial sphere iff |p - N/(2|w|^2)|^2 < |N|^2 / (4 |w|^4), i.e. iff
 * p.N - |w|^2 |p|^2 > 0.  For collinear a, b, c (w = 0) the expression vanishes: 0. */
static double equatorial_approx(const double *a, const double *b, const double *c,
                                const double *q, double *permanent, double *amplification)
{
    double p[3], u[3], v[3], ap[3], au[3], av[3];
    double m = 0.0;
    for (int j = 0; j < 3; j++) {
        p[j] = q[j] - a[j];
        u[j] = b[j] - a[j];
        v[j] = c[j] - a[j];
        ap[j] = fabs(p[j]);
        au[j] = fabs(u[j]);
        av[j] = fabs(v[j]);
        m = max2(m, max2(ap[j], max2(au[j], av[j])));
    }
    /* every value comes with its permanent (the same program on absolute values, with
     * subtractions turned into additions) */
    double w[3], pw[3];
    for (int j = 0; j < 3; j++) {
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        double t1 = u[j1] * v[j2], t2 = u[j2] * v[j1];
        w[j] = t1 - t2;
        pw[j] = fabs(t1) + fabs(t2);
    }
    double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    double pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double pww = pw[0] * pw[0] + pw[1] * pw[1] + pw[2] * pw[2];
    double pn = 0.0, ppn = 0.0;
    for (int j = 0; j < 3; j++) {
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        double vxw = v[j1] * w[j2] - v[j2] * w[j1];
        double pvxw = av[j1] * pw[j2] + av[j2] * pw[j1];
        double wxu = w[j1] * u[j2] - w[j2] * u[j1];
        double pwxu = pw[j1] * au[j2] + pw[j2] * au[j1];
        double n = uu * vxw + vv * wxu;
        double pnj = uu * pvxw + vv * pwxu;
        pn += p[j] * n;
        ppn += ap[j] * pnj;
    }
    *permanent = ppn + pww * pp;
    /* degree 6: an underflowed product is multiplied by at most ~100 M^4 */
    double m2 = m * m;
    *amplification = 1024.0 * m2 * m2;
    return pn - ww * pp;
}

static double equatorial_big(const double *x, int lsb, int s)
{
    /* x: a b c q */
    pred_big p[3], u[3], v[3], w[3], uu, vv, pp, ww, pn, t1, t2, n, tmp, tmp2;
    for (int j = 0; j < 3; j++) {
        pred_big_from_diff(&p[j], x[9 + j], x[j], lsb);
        pred_big_from_diff(&u[j], x[3 + j], x[j], lsb);
        pred_big_from_diff(&v[j], x[6 + j], x[j], lsb);
    }
    for (int j = 0; j < 3; j++) {
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        big_det2(&w[j], &u[j1], &v[j2], &u[j2], &v[j1], &tmp);
    }
    big_norm2(&uu, &u[0], &u[1], &u[2], &tmp);
    big_norm2(&vv, &v[0], &v[1], &v[2], &tmp);
    big_norm2(&pp, &p[0], &p[1], &p[2], &tmp);
    big_norm2(&ww, &w[0], &w[1], &w[2], &tmp);
    pn.len = 0;
    pn.neg = 0;
    for (int j = 0; j < 3; j++) {
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        big_det2(&t1, &v[j1], &w[j2], &v[j2], &w[j1], &tmp); /* (v x w)_j */
        big_det2(&t2, &w[j1], &u[j2], &w[j2], &u[j1], &tmp); /* (w x u)_j */
        pred_big_mul(&n, &uu, &t1);
        big_addmul(&n, 1, &vv, &t2, &tmp);
        big_addmul(&pn, 1, &p[j], &n, &tmp2);
    }
    big_addmul(&pn, -1, &ww, &pp, &tmp);
    return pred_big_approx(&pn, 6L * (lsb - s));
}

static double equatorial_exact(const double *pa, const double *pb, const double *pc,
                               const double *pq)
{
    double x[12];
    const double *pt[4] = {pa, pb, pc, pq};
    for (int k = 0; k < 4; k++)
        for (int j = 0; j < 3; j++)
            x[3 * k + j] = pt[k][j];
    coord_range r = scan_range(x, 12);
    if (r.kind != RANGE_FINITE)
        return r.kind == RANGE_ZERO ? 0.0 : NAN;
    return equatorial_big(x, r.lsb, 0);
}

double nof_in_equatorial(const double *a, const double *b, const double *c, const double *q)
{
    double permanent, amp;
    double det = equatorial_approx(a, b, c, q, &permanent, &amp);
    if (filter_passes(det, EQU_ERR_A * permanent, amp))
        return det;
    return equatorial_exact(a, b, c, q);
}

const nof_predicates nof_predicates_table = {
    .struct_size = sizeof(nof_predicates),
    .orient2d = nof_orient2d,
    .incircle = nof_incircle,
    .orient3d = nof_orient3d,
    .insphere = nof_insphere,
    .in_diametral = nof_in_diametral,
    .in_equatorial = nof_in_equatorial,
};
