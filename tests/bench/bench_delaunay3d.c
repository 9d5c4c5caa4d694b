/* Benchmark of the 3D Delaunay kernel: the Delaunay tetrahedralisation of the points of
 * a TetGen .node file, exported to a nof_mesh (what `noffset run pipelines/3d-delaunay.json
 * -o none` does).  tests/bench/delaunay3d.sh runs it under /usr/bin/time next to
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

/* Skips blanks and '#' comments. */
static char *skip(char *p)
{
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
            p++;
        if (*p != '#')
            return p;
        while (*p && *p != '\n')
            p++;
    }
}

/* strtod with a fast exact path for decimals of at most 15 digits and a small exponent
 * (mantissa and power of ten are exact doubles, so one division or multiplication rounds
 * correctly, Clinger's fast path); anything else goes to strtod. */
static double parse_double(char *p, char **end)
{
    static const double pow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    char *q = p;
    while (*q == ' ' || *q == '\t')
        q++;
    int neg = *q == '-';
    if (*q == '-' || *q == '+')
        q++;
    uint64_t mant = 0;
    int digits = 0, scale = 0, any = 0;
    while (*q >= '0' && *q <= '9') {
        if (mant || *q != '0')
            digits++;
        mant = mant * 10 + (uint64_t)(*q++ - '0');
        any = 1;
        if (digits > 15)
            return strtod(p, end);
    }
    if (*q == '.') {
        q++;
        while (*q >= '0' && *q <= '9') {
            if (mant || *q != '0')
                digits++;
            mant = mant * 10 + (uint64_t)(*q++ - '0');
            scale--;
            any = 1;
            if (digits > 15)
                return strtod(p, end);
        }
    }
    if (!any || *q == 'e' || *q == 'E' || *q == 'n' || *q == 'N' || *q == 'i' || *q == 'I')
        return strtod(p, end);
    if (scale < -22)
        return strtod(p, end);
    double v = (double)mant / pow10[-scale];
    *end = q;
    return neg ? -v : v;
}

static int read_node(const char *path, double **xyz, long *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)size + 1);
    if (!buf || fread(buf, 1, (size_t)size, f) != (size_t)size) {
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    buf[size] = '\0';
    char *p = skip(buf), *e;
    long np = strtol(p, &e, 10), dim = strtol(e, &e, 10), nattr = strtol(e, &e, 10),
         nmark = strtol(e, &e, 10);
    if (np <= 0 || dim != 3 || nattr < 0 || nmark < 0) {
        free(buf);
        return -1;
    }
    double *x = malloc(3 * (size_t)np * sizeof *x);
    if (!x) {
        free(buf);
        return -1;
    }
    p = e;
    for (long i = 0; i < np; i++) {
        p = skip(p);
        strtol(p, &p, 10);
        for (int k = 0; k < 3; k++)
            x[3 * i + k] = parse_double(p, &p);
        for (long k = 0; k < nattr + nmark; k++)
            parse_double(p, &p);
    }
    free(buf);
    *xyz = x;
    *n = np;
    return 0;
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
    double *x;
    long n;
    if (read_node(argv[1], &x, &n)) {
        fprintf(stderr, "bench_delaunay3d: cannot read %s\n", argv[1]);
        return 1;
    }
    nof_mesh *m = nof_mesh_new(3);
    if (!m || nof_mesh_reserve(m, (nof_idx)n, 0, 0, 0, 0))
        return 1;
    for (long i = 0; i < n; i++)
        nof_mesh_add_point(m, x + 3 * i, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL);
    free(x);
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
