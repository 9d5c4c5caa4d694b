/* Unit tests of 3d-refine: a tetrahedralised unit cube with random interior points and an
 * internal locked square is refined to a maxedgelength; afterwards every edge inside the
 * region is short enough, the tetrahedra are positive and fill the cube, the locked faces
 * still cover the square, and the budget stops cleanly with a valid mesh. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <noffset/delaunay3d.h>

#include "host/host.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

const nof_plugin *nof_plugin_entry(void);

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* Unit cube: a 6x6 grid of points on each face (so the surface edges are at most 0.29
 * long), the square [0.3, 0.7]^2 at z = 0.5 (a 3x3 grid, its 8 triangles locked) and up to
 * n random points away from that plane, tetrahedralised, region 1. */
static nof_mesh *cube_mesh(int n, uint64_t seed)
{
    const nof_host *h = nof_host_get();
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, 1, "bulk", "Silicon"), 0);
    for (int k = 0; k <= 5; k++)
        for (int j = 0; j <= 5; j++)
            for (int i = 0; i <= 5; i++) {
                if (i % 5 && j % 5 && k % 5)
                    continue;
                double p[3] = {0.2 * i, 0.2 * j, 0.2 * k};
                assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT,
                                                    NULL), 0);
            }
    nof_idx sq = m->np;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) {
            double p[3] = {0.3 + 0.2 * i, 0.3 + 0.2 * j, 0.5};
            assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
        }
    rng_state = seed;
    for (int k = 0; k < n; k++) {
        double p[3] = {urand(), urand(), urand()};
        if (fabs(p[2] - 0.5) < 0.25) /* keeps the square's equatorial spheres empty */
            continue;
        assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    }
    nof_dt3 *dt = h->dt3->create();
    assert_non_null(dt);
    assert_int_equal(h->dt3->insert_points(dt, m->xyz, m->np, NULL), 0);
    /* the square's triangles: grid ids sq + 3j + i */
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            nof_idx a = sq + 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
            nof_idx f;
            /* whichever diagonal the Delaunay tetrahedralisation has */
            if (!h->dt3->find_face(dt, a, b, c, &f) && f != NOF_NONE) {
                assert_int_equal(h->dt3->lock_face(dt, a, b, c), 0);
                assert_int_equal(h->dt3->lock_face(dt, a, c, d), 0);
            } else {
                assert_int_equal(h->dt3->lock_face(dt, a, b, d), 0);
                assert_int_equal(h->dt3->lock_face(dt, b, c, d), 0);
            }
        }
    assert_int_equal(h->dt3->to_mesh(dt, m, 1), 0);
    h->dt3->destroy(dt);
    return m;
}

static int run(nof_mesh *m, const char *params, const char *sizing, double *added, double *left)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, sizing, m, &err);
    assert_non_null(st);
    int rc = nof_plugin_entry()->run(nof_host_get(), st, m);
    *added = nof_stage_figure(st, "points_added");
    *left = nof_stage_figure(st, "long_edges_left");
    nof_stage_destroy(st);
    return rc;
}

static double dist(const double *p, const double *q)
{
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
}

/* Valid: positive tetrahedra filling the cube; locked faces covering the square's area.
 * Returns the longest edge that is on no boundary or locked face. */
static double check_mesh(const nof_mesh *m)
{
    double vol = 0, locked_area = 0;
    double longest = 0;
    for (nof_idx e = 0; e < m->ne; e++) {
        const double *p[4];
        for (int i = 0; i < 4; i++)
            p[i] = m->xyz + 3 * m->elem[4 * e + i];
        assert_true(nof_orient3d(p[0], p[1], p[2], p[3]) > 0);
        double u[3], v[3], w[3];
        for (int k = 0; k < 3; k++) {
            u[k] = p[1][k] - p[0][k];
            v[k] = p[2][k] - p[0][k];
            w[k] = p[3][k] - p[0][k];
        }
        /* nof_orient3d > 0 means a negative triple product (b-a).((c-a)x(d-a)) */
        vol -= (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
        uint32_t surface_vertex_pairs = 0; /* bit per edge: on a locked or boundary face */
        static const int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
        for (int f = 0; f < 4; f++) {
            int locked = (m->elock[e] >> f) & 1u;
            if (locked) {
                const double *q[3];
                for (int i = 0, n = 0; i < 4; i++)
                    if (i != f)
                        q[n++] = p[i];
                assert_true(q[0][2] == 0.5 && q[1][2] == 0.5 && q[2][2] == 0.5);
                double a = fabs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) -
                                (q[1][1] - q[0][1]) * (q[2][0] - q[0][0])) / 2;
                locked_area += a / 2; /* each locked face is seen from both sides */
            }
            if (locked || m->adj[4 * e + f] == NOF_NONE)
                for (int k = 0; k < 6; k++)
                    if (edges[k][0] != f && edges[k][1] != f)
                        surface_vertex_pairs |= 1u << k;
        }
        for (int k = 0; k < 6; k++)
            if (!((surface_vertex_pairs >> k) & 1u))
                longest = fmax(longest, dist(p[edges[k][0]], p[edges[k][1]]));
    }
    assert_true(fabs(vol - 1) < 1e-12);
    assert_true(fabs(locked_area - 0.16) < 1e-12);
    return longest;
}

static void test_refines_to_maxedgelength(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 5; seed++) {
        nof_mesh *m = cube_mesh(30, seed);
        check_mesh(m);
        nof_idx np0 = m->np;
        double added, left;
        assert_int_equal(run(m, NULL, "{\"global\": {\"maxedgelength\": 0.3}}", &added, &left), 0);
        assert_true(added > 0);
        assert_int_equal((nof_idx)added, m->np - np0);
        assert_true(left == 0);
        /* edges inside the region are short; surface edges (cube faces, square) were left */
        double longest = check_mesh(m);
        assert_true(longest <= 0.3);
        for (nof_idx i = np0; i < m->np; i++)
            assert_true(m->pflags[i] & NOF_PF_STEINER);
        nof_mesh_free(m);
    }
}

static void test_budget_stops_with_valid_mesh(void **state)
{
    (void)state;
    nof_mesh *m = cube_mesh(30, 7);
    double added, left;
    assert_int_equal(run(m, "{\"maxpoints\": 10}", "{\"global\": {\"maxedgelength\": 0.1}}",
                         &added, &left), 0);
    assert_true(added == 10);
    assert_true(left > 0);
    check_mesh(m);
    nof_mesh_free(m);
}

static void test_no_maxedgelength_changes_nothing(void **state)
{
    (void)state;
    nof_mesh *m = cube_mesh(30, 3);
    nof_idx np = m->np, ne = m->ne;
    double added, left;
    assert_int_equal(run(m, NULL, NULL, &added, &left), 0);
    assert_true(added == 0);
    assert_int_equal(m->np, np);
    assert_int_equal(m->ne, ne);
    nof_mesh_free(m);
}

static void test_refuses_2d_and_empty(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    double added, left;
    assert_int_not_equal(run(m, NULL, NULL, &added, &left), 0);
    nof_mesh_free(m);
    m = nof_mesh_new(3);
    assert_int_not_equal(run(m, NULL, NULL, &added, &left), 0);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refines_to_maxedgelength),
        cmocka_unit_test(test_budget_stops_with_valid_mesh),
        cmocka_unit_test(test_no_maxedgelength_changes_nothing),
        cmocka_unit_test(test_refuses_2d_and_empty),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
