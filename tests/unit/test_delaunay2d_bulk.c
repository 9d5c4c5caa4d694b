/* Unit tests of the 2D kernel's bulk paths on inputs large enough for two threads
 * (DT2_PARALLEL_MIN): the ordering, its radix sort, the renumbering and export_mesh run in
 * halves there.  The Delaunay triangulation of points in general position is unique, so
 * the bulk result must equal the one built from batches below the threshold (the serial
 * code); the export must be a valid mesh, byte-identical whether one or two threads
 * built it (a lattice: cocircular everywhere, so any change of the insertion order would
 * show). */
#define _GNU_SOURCE /* sched_setaffinity */
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "delaunay2d/delaunay2d.h"
#include "delaunay2d/delaunay2d_impl.h"
#include "mesh/mesh.h"

#define NPTS (DT2_PARALLEL_MIN + 12345)
#define BATCH (DT2_PARALLEL_MIN / 2)

static double *random_points(nof_idx n, uint64_t seed)
{
    double *xy = malloc(sizeof *xy * 2 * (size_t)n);
    assert_non_null(xy);
    for (nof_idx i = 0; i < 2 * n; i++) {
        seed = seed * 6364136223846793005u + 1442695040888963407u;
        xy[i] = (double)(seed >> 11) / 9007199254740992.0;
    }
    return xy;
}

typedef struct tri3 {
    nof_idx v[3];
} tri3;

static int cmp_tri(const void *a, const void *b)
{
    return memcmp(a, b, sizeof(tri3));
}

/* The finite triangles, each rotated to start at its smallest vertex, sorted. */
static tri3 *canonical(const nof_dt2 *dt, nof_idx *nout)
{
    nof_idx nt = dt2_ntriangles(dt), k = 0;
    tri3 *t = malloc(sizeof *t * (size_t)nt);
    assert_non_null(t);
    for (nof_idx i = 0; i < nt; i++) {
        if (dt2_is_infinite(dt, i))
            continue;
        nof_idx a = dt2_tri_vertex(dt, i, 0), b = dt2_tri_vertex(dt, i, 1), c = dt2_tri_vertex(dt, i, 2);
        while (a > b || a > c) {
            nof_idx x = a;
            a = b;
            b = c;
            c = x;
        }
        t[k++] = (tri3){{a, b, c}};
    }
    qsort(t, (size_t)k, sizeof *t, cmp_tri);
    *nout = k;
    return t;
}

static void test_bulk_equals_batches(void **state)
{
    (void)state;
    double *xy = random_points(NPTS, 7);
    nof_dt2 *bulk = dt2_create(), *batches = dt2_create();
    assert_int_equal(dt2_insert_points(bulk, xy, NPTS, NULL), 0);
    for (nof_idx at = 0; at < NPTS; at += BATCH) {
        nof_idx n = NPTS - at < BATCH ? NPTS - at : BATCH;
        assert_int_equal(dt2_insert_points(batches, xy + 2 * (size_t)at, n, NULL), 0);
    }
    assert_int_equal(dt2_check(bulk, 1), 0);
    assert_int_equal(dt2_check(batches, 1), 0);
    nof_idx na, nb;
    tri3 *ta = canonical(bulk, &na), *tb = canonical(batches, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(ta, tb, sizeof *ta * (size_t)na);
    for (nof_idx v = 0; v < NPTS; v++) /* the caller's numbering */
        assert_memory_equal(dt2_vertex_xy(bulk, v), xy + 2 * (size_t)v, 2 * sizeof(double));
    free(ta);
    free(tb);
    dt2_destroy(bulk);
    dt2_destroy(batches);
    free(xy);
}

static nof_mesh *export_of(const double *xy, nof_idx n)
{
    nof_mesh *m = nof_mesh_new(2);
    assert_non_null(m);
    for (nof_idx i = 0; i < n; i++)
        assert_int_equal(nof_mesh_add_point(m, xy + 2 * (size_t)i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    nof_dt2 *dt = NULL;
    char msg[256];
    assert_int_equal(dt2_import_mesh(m, 0, &dt, msg, sizeof msg), 0);
    assert_int_equal(dt2_export_mesh(dt, m, 0), 0);
    dt2_destroy(dt);
    return m;
}

/* Every element's neighbours point back; one and two threads give the same bytes. */
static void test_export_valid_and_deterministic(void **state)
{
    (void)state;
    /* random points and a lattice (cocircular squares: ties everywhere) */
    double *xy[2] = {random_points(NPTS, 11), malloc(sizeof(double) * 2 * 300 * 300)};
    assert_non_null(xy[1]);
    for (int i = 0; i < 300 * 300; i++) {
        xy[1][2 * i] = i % 300;
        xy[1][2 * i + 1] = i / 300;
    }
    nof_idx n[2] = {NPTS, 300 * 300};
    for (int k = 0; k < 2; k++) {
        nof_mesh *a = export_of(xy[k], n[k]);
        /* again on one processor: every bulk step runs serially */
        cpu_set_t all, one;
        assert_int_equal(sched_getaffinity(0, sizeof all, &all), 0);
        CPU_ZERO(&one);
        for (int c = 0; c < CPU_SETSIZE; c++)
            if (CPU_ISSET(c, &all)) {
                CPU_SET(c, &one);
                break;
            }
        assert_int_equal(sched_setaffinity(0, sizeof one, &one), 0);
        nof_mesh *b = export_of(xy[k], n[k]);
        assert_int_equal(sched_setaffinity(0, sizeof all, &all), 0);
        assert_true(a->ne > n[k]);
        assert_int_equal(a->adj_valid, 1);
        nof_idx boundary = 0;
        for (nof_idx e = 0; e < a->ne; e++)
            for (int f = 0; f < 3; f++) {
                nof_idx o = a->adj[3 * e + f];
                if (o == NOF_NONE) {
                    boundary++;
                    continue;
                }
                assert_int_equal(a->adj[o], 3 * e + f);
                /* the shared edge, reversed: vertices f+1, f+2 of e are o+2, o+1 of its element */
                nof_idx oe = o / 3, of = o % 3;
                assert_int_equal(a->elem[3 * e + (f + 1) % 3], a->elem[3 * oe + (of + 2) % 3]);
                assert_int_equal(a->elem[3 * e + (f + 2) % 3], a->elem[3 * oe + (of + 1) % 3]);
            }
        /* Euler: ne = 2 np - 2 - hull edges */
        assert_int_equal(a->ne, 2 * n[k] - 2 - boundary);
        assert_int_equal(a->ne, b->ne);
        assert_memory_equal(a->elem, b->elem, sizeof *a->elem * 3 * (size_t)a->ne);
        assert_memory_equal(a->adj, b->adj, sizeof *a->adj * 3 * (size_t)a->ne);
        nof_mesh_free(a);
        nof_mesh_free(b);
        free(xy[k]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bulk_equals_batches),
        cmocka_unit_test(test_export_valid_and_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
