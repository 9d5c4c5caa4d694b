/* ns per call of each exact predicate on several input families:
 *   random   uniform in [-1,1]: the filter decides
 *   near     points rounded onto a line/circle/plane/sphere (nearly degenerate; the
 *            differences are inexact, so the tail stages decide)
 *   grid     small integers: many exact degeneracies, exact differences
 *   box      corners of thin axis-aligned rectangles/boxes (aspect 1e4..1e8) near 1000:
 *            exactly cocircular/cospherical, with exact differences
 *   offset   corners of thin rotated rectangles/boxes (aspect 1e4..1e8), as normal
 *            offsetting makes them: rounded, so nearly cocircular/cospherical/coplanar/
 *            right-angled with inexact differences
 * Times are CPU time of this process (the machine is shared), best of several rounds.
 * Usage: bench_predicates [seconds per measurement, default 0.2] */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "predicates/predicates.h"

#define NSETS 4096
#define MAXC 15

static uint64_t rng_state = 0x9E3779B97F4A7C15ULL;

static double rng_unit(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53;
}

static double rng_range(double lo, double hi)
{
    return lo + (hi - lo) * rng_unit();
}

enum family { RANDOM, NEAR, GRID, BOX, OFFSET, NFAMILIES };
static const char *family_name[NFAMILIES] = {"random", "near", "grid", "box", "offset"};

enum pred { ORIENT2D, INCIRCLE, ORIENT3D, INSPHERE, DIAMETRAL2, DIAMETRAL3, EQUATORIAL, NPREDS };
static const char *pred_name[NPREDS] = {"orient2d", "incircle", "orient3d", "insphere",
                                        "in_diametral 2D", "in_diametral 3D", "in_equatorial"};
static const int pred_dim[NPREDS] = {2, 2, 3, 3, 2, 3, 3};
static const int pred_npts[NPREDS] = {3, 4, 4, 5, 3, 3, 4};

static void unit_vector(int dim, double *v)
{
    double n = 0;
    for (int j = 0; j < dim; j++) {
        v[j] = rng_range(-1, 1);
        n += v[j] * v[j];
    }
    n = sqrt(n) + 1e-300;
    for (int j = 0; j < dim; j++)
        v[j] /= n;
}

/* Corner k (bit j: + size[j] along axis j) of a thin box with a random orientation. */
static void rotated_box_corners(int dim, double corner[8][3])
{
    double axis[3][3], size[3], origin[3];
    for (int j = 0; j < dim; j++) {
        origin[j] = 100.0 * rng_range(-1, 1);
        size[j] = j == dim - 1 ? pow(10.0, -rng_range(4, 8)) : rng_range(0.5, 1);
    }
    /* Gram-Schmidt on random vectors */
    for (int i = 0; i < dim; i++) {
        unit_vector(dim, axis[i]);
        for (int k = 0; k < i; k++) {
            double d = 0;
            for (int j = 0; j < dim; j++)
                d += axis[i][j] * axis[k][j];
            for (int j = 0; j < dim; j++)
                axis[i][j] -= d * axis[k][j];
        }
        double len = 0;
        for (int j = 0; j < dim; j++)
            len += axis[i][j] * axis[i][j];
        len = sqrt(len) + 1e-300;
        for (int j = 0; j < dim; j++)
            axis[i][j] /= len;
    }
    for (int k = 0; k < (1 << dim); k++)
        for (int j = 0; j < dim; j++) {
            double v = origin[j];
            for (int i = 0; i < dim; i++)
                if ((k >> i) & 1)
                    v += size[i] * axis[i][j];
            corner[k][j] = v;
        }
}

/* Which corners of the rotated box each predicate gets: a rectangle, five box corners, a
 * face, a diagonal with a right-angle corner, three face corners and the fourth. */
static const int offset_corners[NPREDS][5] = {
    {0, 1, 3}, {0, 1, 3, 2}, {0, 1, 3, 2}, {0, 1, 2, 4, 7}, {0, 3, 1}, {0, 7, 1}, {0, 1, 3, 2}};

/* Fills one input set. */
static void make_set(enum pred p, enum family f, double *x)
{
    int dim = pred_dim[p], npts = pred_npts[p], n = dim * npts;
    double c[3], e1[3], e2[3], t[3];
    switch (f) {
    case RANDOM:
        for (int i = 0; i < n; i++)
            x[i] = rng_range(-1, 1);
        return;
    case GRID:
        for (int i = 0; i < n; i++)
            x[i] = floor(rng_range(-3, 4));
        return;
    case OFFSET: {
        double corner[8][3];
        rotated_box_corners(dim, corner);
        for (int k = 0; k < npts; k++)
            for (int j = 0; j < dim; j++)
                x[k * dim + j] = corner[offset_corners[p][k]][j];
        return;
    }
    case BOX: {
        double lo[3], hi[3], len = 1.0;
        for (int j = 0; j < dim; j++) {
            lo[j] = 1000.0 + rng_range(-1, 1);
            hi[j] = lo[j] + (j == dim - 1 ? len * pow(10.0, -rng_range(4, 8)) : len);
        }
        for (int k = 0; k < npts; k++) /* distinct corners where possible */
            for (int j = 0; j < dim; j++)
                x[k * dim + j] = ((k >> j) & 1) ? hi[j] : lo[j];
        return;
    }
    default: /* NEAR */
        break;
    }
    for (int j = 0; j < dim; j++)
        c[j] = rng_range(-1, 1);
    unit_vector(dim, e1);
    unit_vector(dim, e2);
    if (dim == 3) { /* e2 orthonormal to e1: a, b, c on a true circle */
        double d = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2], len = 0;
        for (int j = 0; j < 3; j++) {
            e2[j] -= d * e1[j];
            len += e2[j] * e2[j];
        }
        len = sqrt(len) + 1e-300;
        for (int j = 0; j < 3; j++)
            e2[j] /= len;
    }
    for (int k = 0; k < npts; k++) {
        double *q = x + k * dim;
        double s = rng_range(-1, 1), r = rng_range(-1, 1);
        switch (p) {
        case ORIENT2D:
            for (int j = 0; j < dim; j++)
                q[j] = c[j] + s * e1[j];
            break;
        case ORIENT3D:
            for (int j = 0; j < dim; j++)
                q[j] = c[j] + s * e1[j] + r * e2[j];
            break;
        case EQUATORIAL: /* a, b, c on a circle in a plane, q on the sphere */
            if (k < 3) {
                double ang = rng_range(0, 6.283185307179586);
                for (int j = 0; j < dim; j++)
                    q[j] = c[j] + 0.5 * (cos(ang) * e1[j] + sin(ang) * e2[j]);
                break;
            }
            /* fall through */
        default: /* on the circle / sphere of radius 0.5 around c */
            unit_vector(dim, t);
            for (int j = 0; j < dim; j++)
                q[j] = c[j] + 0.5 * t[j];
            break;
        }
    }
    if (p == DIAMETRAL2 || p == DIAMETRAL3) { /* q on the sphere with diameter ab */
        double r2 = 0;
        for (int j = 0; j < dim; j++)
            r2 += (x[dim + j] - x[j]) * (x[dim + j] - x[j]);
        unit_vector(dim, t);
        for (int j = 0; j < dim; j++)
            x[2 * dim + j] = 0.5 * (x[j] + x[dim + j]) + 0.5 * sqrt(r2) * t[j];
    }
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double run_once(enum pred p, const double *sets)
{
    double sum = 0;
    for (int i = 0; i < NSETS; i++) {
        const double *x = sets + (size_t)i * MAXC;
        double v;
        switch (p) {
        case ORIENT2D: v = nof_orient2d(x, x + 2, x + 4); break;
        case INCIRCLE: v = nof_incircle(x, x + 2, x + 4, x + 6); break;
        case ORIENT3D: v = nof_orient3d(x, x + 3, x + 6, x + 9); break;
        case INSPHERE: v = nof_insphere(x, x + 3, x + 6, x + 9, x + 12); break;
        case DIAMETRAL2: v = nof_in_diametral(2, x, x + 2, x + 4); break;
        case DIAMETRAL3: v = nof_in_diametral(3, x, x + 3, x + 6); break;
        default: v = nof_in_equatorial(x, x + 3, x + 6, x + 9); break;
        }
        sum += v > 0 ? 1 : (v < 0 ? -1 : 0);
    }
    return sum;
}

int main(int argc, char **argv)
{
    double budget = argc > 1 ? atof(argv[1]) : 0.2;
    static double sets[NSETS * MAXC];
    volatile double sink = 0;
    printf("%-16s", "predicate");
    for (int f = 0; f < NFAMILIES; f++)
        printf(" %10s", family_name[f]);
    printf("   (ns per call)\n");
    for (int p = 0; p < NPREDS; p++) {
        printf("%-16s", pred_name[p]);
        for (int f = 0; f < NFAMILIES; f++) {
            for (int i = 0; i < NSETS; i++)
                make_set(p, f, sets + (size_t)i * MAXC);
            sink += run_once(p, sets); /* warm up */
            double best = INFINITY, start = now();
            do { /* the best round: least disturbed by other load */
                double t0 = now();
                sink += run_once(p, sets);
                double ns = 1e9 * (now() - t0) / NSETS;
                if (ns < best)
                    best = ns;
            } while (now() - start < budget);
            printf(" %10.1f", best);
        }
        printf("\n");
    }
    return sink == 12345.678; /* keeps the calls alive */
}
