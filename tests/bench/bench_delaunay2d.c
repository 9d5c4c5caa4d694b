/* Benchmark driver of the 2D Delaunay kernel.
 *   bench_delaunay2d --generate random|grid|layers N FILE   writes a .node file
 *   bench_delaunay2d FILE.node                               reads it, triangulates, reports
 * random: N uniform points in the unit square; grid: a sqrt(N) x sqrt(N) integer lattice
 * (every square's corners cocircular); layers: sqrt(N) thin layers of rectangles of
 * aspect ratio 1e4, x = i 1e-3, y = k 1e-7 (rounded: nearly cocircular, the stress case
 * of normal offsetting).  The report
 * line gives the triangulation time alone (the whole-process figures come from the
 * script, tests/bench/delaunay2d.sh). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "delaunay2d/delaunay2d.h"

static uint64_t rng = 0x853c49e6748fea9bull;
static double urand(void)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

static int generate(const char *kind, long n, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench_delaunay2d: cannot write %s\n", path);
        return 1;
    }
    long side = (long)llround(sqrt((double)n));
    if (strcmp(kind, "random") != 0)
        n = side * side;
    fprintf(f, "%ld 2 0 0\n", n);
    for (long i = 0; i < n; i++) {
        double x, y;
        if (strcmp(kind, "grid") == 0) {
            x = (double)(i % side);
            y = (double)(i / side);
        } else if (strcmp(kind, "layers") == 0) {
            x = (double)(i % side) * 1e-3;
            y = (double)(i / side) * 1e-7;
        } else {
            x = urand();
            y = urand();
        }
        fprintf(f, "%ld %.17g %.17g\n", i + 1, x, y);
    }
    return fclose(f) ? 1 : 0;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "--generate") == 0)
        return generate(argv[2], atol(argv[3]), argv[4]);
    if (argc != 2) {
        fprintf(stderr, "usage: bench_delaunay2d --generate random|grid|layers N FILE | FILE.node\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    long n = 0;
    int dim = 0;
    if (!f || fscanf(f, "%ld %d %*d %*d", &n, &dim) != 2 || dim != 2 || n < 3) {
        fprintf(stderr, "bench_delaunay2d: cannot read %s\n", argv[1]);
        return 1;
    }
    double *xy = malloc(sizeof *xy * 2 * (size_t)n);
    for (long i = 0; i < n; i++) {
        long id;
        if (fscanf(f, "%ld %lf %lf", &id, &xy[2 * i], &xy[2 * i + 1]) != 3) {
            fprintf(stderr, "bench_delaunay2d: %s: bad point %ld\n", argv[1], i + 1);
            return 1;
        }
    }
    fclose(f);
    double t0 = now();
    nof_dt2 *dt = dt2_create();
    int rc = dt2_insert_points(dt, xy, (nof_idx)n, NULL);
    double t1 = now();
    if (rc) {
        fprintf(stderr, "bench_delaunay2d: %s\n", dt2_error(dt));
        return 1;
    }
    nof_idx finite = 0;
    for (nof_idx t = 0; t < dt2_ntriangles(dt); t++)
        finite += !dt2_is_infinite(dt, t);
    printf("points %ld triangles %d build %.3f s (%.0f ns/point)\n", n, (int)finite, t1 - t0,
           1e9 * (t1 - t0) / (double)n);
    dt2_destroy(dt);
    free(xy);
    return 0;
}
