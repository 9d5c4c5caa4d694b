/* Benchmark of the 3D Delaunay kernel: the Delaunay tetrahedralisation of the points of
 * a TetGen .node file, read by framework/io (as `noffset run` reads it: parsed and checked
 * for duplicates in two halves at once) and exported to a nof_mesh (what `noffset run
 * pipelines/3d-delaunay.json -o none` does).  tests/bench/delaunay3d.sh runs it under /usr/bin/time next to
 * `tetgen -NEF` on the same file.
 *
 *   bench_delaunay3d FILE.node          triangulate, print one line of figures
 *   bench_delaunay3d --generate N FILE  write N uniformly random points in the unit cube
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "delaunay3d/delaunay3d.h"
#include "io/io.h"
#include "mesh/mesh.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int generate(long n, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench_delaunay3d: cannot write %s\n", path);
        return 1;
    }
    uint64_t s = 12345;
    fprintf(f, "%ld 3 0 0\n", n);
    for (long i = 0; i < n; i++) {
        double x[3];
        for (int k = 0; k < 3; k++) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            x[k] = (double)(s >> 11) * (1.0 / 9007199254740992.0);
        }
        fprintf(f, "%ld %.15g %.15g %.15g\n", i, x[0], x[1], x[2]);
    }
    return fclose(f) != 0;
}

int main(int argc, char **argv)
{
    if (argc == 4 && !strcmp(argv[1], "--generate"))
        return generate(atol(argv[2]), argv[3]);
    if (argc != 2) {
        fprintf(stderr, "usage: bench_delaunay3d FILE.node | --generate N FILE.node\n");
        return 2;
    }
    double t0 = now();
    nof_mesh *m = NULL;
    nof_error err;
    nof_error_clear(&err);
    if (nof_read_geometry(argv[1], &m, NULL, &err)) {
        fprintf(stderr, "bench_delaunay3d: %s\n", err.msg);
        return 1;
    }
    if (m->dim != 3) {
        fprintf(stderr, "bench_delaunay3d: %s is not a 3D point set\n", argv[1]);
        return 1;
    }
    long n = (long)m->np;
    double t1 = now();
    nof_dt3 *dt = nof_dt3_create();
    if (!dt || nof_dt3_insert_points(dt, m->xyz, m->np, NULL)) {
        fprintf(stderr, "bench_delaunay3d: %s\n", dt ? nof_dt3_error(dt) : "out of memory");
        return 1;
    }
    double t2 = now();
    if (nof_dt3_to_mesh(dt, m, 0)) {
        fprintf(stderr, "bench_delaunay3d: %s\n", nof_dt3_error(dt));
        return 1;
    }
    double t3 = now();
    nof_dt3_destroy(dt);
    printf("points %ld tets %ld read_s %.3f delaunay_s %.3f export_s %.3f\n", n, (long)m->ne,
           t1 - t0, t2 - t1, t3 - t2);
    nof_mesh_free(m);
    return 0;
}
