/* Unit tests of `noffset check` (framework/check): hand-made meshes with known verdicts,
 * randomized jittered grids (Delaunay by construction) and their flipped variants, 3D
 * meshes from the Delaunay kernel, split cells, the exact accumulator, JSON. */
#define _GNU_SOURCE /* sched_setaffinity */
#include <math.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "check/check.h"
#include "check/check_internal.h"
#include "delaunay3d/delaunay3d.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static int quick(void) { return getenv("NOF_TEST_QUICK") != NULL; }

/* A mesh from arrays; region NULL means region 1 everywhere. */
static nof_mesh *make_mesh(int dim, const double *x, int np, const nof_idx *e, int ne,
                           const int32_t *region)
{
    nof_mesh *m = nof_mesh_new(dim);
    assert_non_null(m);
    for (int i = 0; i < np; i++)
        assert_int_equal(nof_mesh_add_point(m, x + dim * i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    for (int t = 0; t < ne; t++)
        assert_int_equal(nof_mesh_add_element(m, e + (dim + 1) * t, region ? region[t] : 1, NULL),
                         0);
    return m;
}

static void run(const nof_mesh *m, const nof_mesh *geometry, nof_check_report *r)
{
    nof_check_options o = {.checks = NOF_CHECK_ALL, .want_flags = 1, .geometry = geometry};
    nof_error err = {0};
    int rc = nof_check_mesh(m, &o, r, &err);
    if (rc)
        fail_msg("nof_check_mesh: %s", err.msg);
    /* the JSON and the summary must be producible for every report */
    cJSON *j = nof_check_report_json(r);
    assert_non_null(j);
    char *s = cJSON_PrintUnformatted(j);
    assert_non_null(s);
    free(s);
    cJSON_Delete(j);
    FILE *dev = fopen("/dev/null", "w");
    assert_non_null(dev);
    nof_check_report_print(r, dev);
    fclose(dev);
}

/* ---- 2D hand-made ------------------------------------------------------------------------ */

static void test_cocircular_square_passes(void **state)
{
    (void)state;
    double x[] = {0, 0, 1, 0, 1, 1, 0, 1};
    nof_idx both[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 1, 3, 1, 2, 3}};
    for (int d = 0; d < 2; d++) {
        nof_mesh *m = make_mesh(2, x, 4, both[d], 2, NULL);
        nof_check_report r;
        run(m, NULL, &r);
        assert_int_equal(r.bmcdt, 1);
        assert_int_equal(r.valid, 1);
        assert_int_equal(r.delaunay, 1);
        assert_int_equal(r.boundary_spheres, 1);
        assert_int_equal(r.measure_exact, 1);
        assert_true(r.cospherical_pairs >= 2);
        assert_int_equal(r.box_ok, 1);
        assert_int_equal(r.hull_facets, 4);
        assert_int_equal(r.boundary_loops, 1);
        assert_true(fabs(r.measure - 1.0) < 1e-15);
        assert_true(fabs(r.min_angle - 45.0) < 1e-9 && fabs(r.max_angle - 90.0) < 1e-9);
        assert_int_equal(r.obtuse, 0);
        /* Definition 2.7: the right isosceles triangle has l/rho = sqrt2 / (1 - 1/sqrt2) */
        assert_true(fabs(r.aspect.median - sqrt(2.0) / (1.0 - sqrt(0.5))) < 1e-9);
        nof_check_report_free(&r);
        nof_mesh_free(m);
    }
}

static void test_nondelaunay_kite_fails(void **state)
{
    (void)state;
    /* a=(0,0) b=(4,0) c=(2,1) d=(2,-1): the diagonal ab is the wrong one */
    double x[] = {0, 0, 4, 0, 2, 1, 2, -1};
    nof_idx bad[] = {0, 1, 2, 1, 0, 3};
    nof_mesh *m = make_mesh(2, x, 4, bad, 2, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 0);
    assert_int_equal(r.delaunay_elements, 2);
    assert_int_equal(r.delaunay_pairs, 2);
    assert_int_equal(r.box_negative_interior, 1);
    assert_int_equal(r.bmcdt, 0);
    assert_true(r.flags[0] & NOF_CHECK_F_DELAUNAY);
    assert_true(r.flags[1] & NOF_CHECK_F_DELAUNAY);
    assert_int_equal(r.n_delaunay_off, 2);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* the other diagonal is Delaunay */
    nof_idx good[] = {0, 3, 2, 3, 1, 2};
    m = make_mesh(2, x, 4, good, 2, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.box_negative_interior, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_obtuse_boundary_edge_fails(void **state)
{
    (void)state;
    double x[] = {0, 0, 2, 0, 1, 0.2};
    nof_idx e[] = {0, 1, 2};
    nof_mesh *m = make_mesh(2, x, 3, e, 1, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.boundary_spheres, 0);
    assert_int_equal(r.boundary_violations, 1);
    assert_int_equal(r.box_negative_halves, 1);
    assert_int_equal(r.obtuse, 1);
    assert_int_equal(r.bmcdt, 0);
    assert_true(r.flags[0] & NOF_CHECK_F_BOUNDARY);
    assert_true(r.flags[0] & NOF_CHECK_F_OBTUSE);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_interface_by_region_ids(void **state)
{
    (void)state;
    /* an interior edge with an obtuse angle (147 deg) on one side and 23 deg on the other:
     * locally Delaunay, so fine inside one region, but not Gabriel as an interface */
    double x[] = {0, 0, 2, 0, 1, 0.3, 1, -5};
    nof_idx e[] = {0, 1, 2, 1, 0, 3};
    int32_t one[] = {1, 1}, two[] = {1, 2};
    nof_mesh *m = make_mesh(2, x, 4, e, 2, one);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.interface_facets, 0);
    assert_int_equal(r.boundary_spheres, 1);
    assert_int_equal(r.delaunay, 1);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    m = make_mesh(2, x, 4, e, 2, two);
    run(m, NULL, &r);
    assert_int_equal(r.interface_facets, 1);
    assert_int_equal(r.boundary_spheres, 0);
    assert_int_equal(r.boundary_violations, 1);
    assert_int_equal(r.box_negative_halves, 1);
    assert_int_equal(r.nregions, 2);
    /* the interface seen from each side, and each region's outer boundary */
    assert_int_equal(r.ninterfaces, 4);
    int sides = 0;
    for (int32_t i = 0; i < r.ninterfaces; i++)
        if (r.interfaces[i].region_b != NOF_NONE) {
            assert_true(r.interfaces[i].side == 1 || r.interfaces[i].side == 2);
            assert_int_equal(r.interfaces[i].aniso.n, 1);
            sides |= 1 << r.interfaces[i].side;
        }
    assert_int_equal(sides, 6);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_inverted_and_degenerate(void **state)
{
    (void)state;
    double x[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0};
    nof_idx inv[] = {0, 1, 2, 0, 3, 2}; /* second triangle clockwise */
    nof_mesh *m = make_mesh(2, x, 5, inv, 2, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.inverted, 1);
    assert_int_equal(r.valid, 0);
    assert_int_equal(r.bmcdt, 0);
    assert_true(r.flags[1] & NOF_CHECK_F_INVERTED);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    nof_idx deg[] = {0, 1, 2, 0, 2, 3, 0, 4, 1};
    m = make_mesh(2, x, 5, deg, 3, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.degenerate, 1);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_overlaps_are_invalid(void **state)
{
    (void)state;
    /* crossing: two triangles whose edges cross */
    double x[] = {0, 0, 2, 0, 0, 2, 1, -0.5, 2.5, 1, 1, 1.5};
    nof_idx e[] = {0, 1, 2, 3, 4, 5};
    nof_mesh *m = make_mesh(2, x, 6, e, 2, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_true(r.boundary_crossings > 0);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* nested without crossing: the inner loop is counter-clockwise at depth 1 */
    double y[] = {0, 0, 10, 0, 0, 10, 1, 1, 2, 1, 1, 2};
    m = make_mesh(2, y, 6, e, 2, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.boundary_crossings, 0);
    assert_int_equal(r.boundary_loops, 2);
    assert_int_equal(r.misnested_loops, 1);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* a fold: both triangles on the same side of their shared edge */
    double z[] = {0, 0, 2, 0, 1, 1, 1, 0.5};
    nof_idx f[] = {0, 1, 2, 0, 1, 3};
    m = make_mesh(2, z, 4, f, 2, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.folded_facets, 1);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_duplicate_and_nonmanifold(void **state)
{
    (void)state;
    double x[] = {0, 0, 1, 0, 0, 1, 1, 0};
    nof_idx e[] = {0, 1, 2, 3, 2, 0}; /* 3 duplicates 1: two triangles on the same points */
    nof_mesh *m = make_mesh(2, x, 4, e, 2, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.duplicate_points, 1);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    double y[] = {0, 0, 1, 0, 0.5, 1, 0.5, -1, 0.5, 2};
    nof_idx n[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    m = make_mesh(2, y, 5, n, 3, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.nonmanifold_facets, 1);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_pinched_and_empty(void **state)
{
    (void)state;
    /* two triangles touching at one vertex: valid, one pinched vertex, two loops */
    double x[] = {0, 0, 1, 0, 0.5, 1, 1.5, 1, 1, 2, 2, 2, 2, 1.2};
    nof_idx e[] = {0, 1, 2, 2, 3, 4};
    nof_mesh *m = make_mesh(2, x, 7, e, 2, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.pinched_vertices, 1);
    assert_int_equal(r.boundary_loops, 2);
    assert_int_equal(r.misnested_loops, 0);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.used_points, 5);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* no elements: nothing is proven */
    m = make_mesh(3, x, 2, NULL, 0, NULL);
    run(m, NULL, &r);
    assert_int_equal(r.valid, 0);
    assert_int_equal(r.bmcdt, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_ring_with_hole(void **state)
{
    (void)state;
    /* outer square 3x3, hole [1,2]^2: area 8, two loops, the hole's loop clockwise */
    double x[] = {0, 0, 3, 0, 3, 3, 0, 3, 1, 1, 2, 1, 2, 2, 1, 2};
    nof_idx e[] = {0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    nof_mesh *m = make_mesh(2, x, 8, e, 8, NULL);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.boundary_loops, 2);
    assert_int_equal(r.misnested_loops, 0);
    assert_int_equal(r.measure_exact, 1);
    assert_true(fabs(r.measure - 8.0) < 1e-14);
    assert_true(fabs(r.enclosed_measure - 8.0) < 1e-14);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* geometry: the unit square with its diagonal (0,0)-(1,1) as a segment, two regions */
static nof_mesh *square_geometry(int with_diagonal, int sides)
{
    nof_mesh *g = nof_mesh_new(2);
    assert_non_null(g);
    double x[] = {0, 0, 1, 0, 1, 1, 0, 1};
    for (int i = 0; i < 4; i++)
        assert_int_equal(nof_mesh_add_point(g, x + 2 * i, NOF_LAYER_NONE, NOF_NONE,
                                            NOF_PF_INPUT, NULL), 0);
    for (int i = 0; i < 4; i++) {
        nof_idx s[2] = {i, (i + 1) % 4};
        int32_t inside = !sides ? NOF_NONE : (i < 2 ? 1 : 2);
        assert_int_equal(nof_mesh_add_boundary(g, s, 1, inside, NOF_NONE, NOF_BF_GEOMETRY, NULL),
                         0);
    }
    if (with_diagonal) {
        nof_idx s[2] = {0, 2};
        assert_int_equal(nof_mesh_add_boundary(g, s, 2, sides ? 2 : NOF_NONE,
                                               sides ? 1 : NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    }
    double s1[] = {0.7, 0.2}, s2[] = {0.2, 0.7};
    assert_int_equal(nof_mesh_add_seed(g, s1, 1), 0);
    assert_int_equal(nof_mesh_add_seed(g, s2, with_diagonal ? 2 : 1), 0);
    return g;
}

static void test_conformity_to_geometry(void **state)
{
    (void)state;
    nof_mesh *g = square_geometry(1, 1);
    /* Steiner point on the diagonal, rounded: still conforming */
    double x[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.1 * 3, 0.3};
    nof_idx e[] = {0, 1, 4, 1, 2, 4, 0, 4, 3, 4, 2, 3};
    int32_t reg[] = {1, 1, 2, 2};
    nof_mesh *m = make_mesh(2, x, 5, e, 4, reg);
    assert_int_equal(nof_mesh_add_region(m, 2, "upper", "Oxide"), 0);
    nof_check_report r;
    run(m, g, &r);
    assert_string_equal(r.regions[1].name, "upper");
    assert_string_equal(r.regions[1].material, "Oxide");
    assert_string_equal(r.regions[0].name, "");
    assert_int_equal(r.missing_geometry_facets, 0);
    assert_int_equal(r.hull_off_geometry, 0);
    assert_int_equal(r.wrong_region_elements, 0);
    assert_int_equal(r.conforming, 1);
    assert_int_equal(r.valid, 1);
    assert_true(fabs(r.geometry_measure - 1.0) < 1e-15);
    assert_int_equal(r.nregions, 2);
    assert_true(r.regions[0].geometry_measure == 0.5 && r.regions[1].geometry_measure == 0.5);
    nof_check_report_free(&r);
    /* wrong region ids */
    int32_t wrong[] = {1, 2, 2, 2};
    nof_mesh *m2 = make_mesh(2, x, 5, e, 4, wrong);
    run(m2, g, &r);
    assert_int_equal(r.wrong_region_elements, 1);
    assert_true(r.flags[1] & NOF_CHECK_F_REGION);
    assert_int_equal(r.conforming, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m2);
    nof_mesh_free(m);
    /* missing segment: the mesh uses the other diagonal */
    double y[] = {0, 0, 1, 0, 1, 1, 0, 1};
    nof_idx f[] = {0, 1, 3, 1, 2, 3};
    m = make_mesh(2, y, 4, f, 2, NULL);
    run(m, g, &r);
    assert_int_equal(r.missing_geometry_facets, 1);
    assert_int_equal(r.conforming, 0);
    assert_int_equal(r.bmcdt, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    nof_mesh_free(g);
    /* a mesh that covers only half of the geometry's area */
    g = square_geometry(0, 1);
    double z[] = {0, 0, 1, 0, 1, 1};
    nof_idx h[] = {0, 1, 2};
    m = make_mesh(2, z, 3, h, 1, NULL);
    run(m, g, &r);
    assert_int_equal(r.valid, 0); /* area 1/2 against the geometry's 1 */
    assert_int_equal(r.conforming, 0);
    assert_true(r.hull_off_geometry == 1 && r.missing_geometry_facets == 2);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    nof_mesh_free(g);
}

static void test_explicit_entity_not_in_mesh(void **state)
{
    (void)state;
    double x[] = {0, 0, 1, 0, 1, 1, 0, 1};
    nof_idx e[] = {0, 1, 2, 0, 2, 3};
    nof_mesh *m = make_mesh(2, x, 4, e, 2, NULL);
    nof_idx s[2] = {1, 3};
    assert_int_equal(nof_mesh_add_boundary(m, s, 7, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.missing_boundary_entities, 1);
    assert_int_equal(r.conforming, 0);
    nof_check_report_free(&r);
    nof_idx ok[2] = {0, 2};
    assert_int_equal(nof_mesh_add_boundary(m, ok, 8, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    run(m, NULL, &r);
    assert_int_equal(r.explicit_facets, 1);
    assert_int_equal(r.interface_facets, 0);
    assert_int_equal(r.boundary_tested, 5);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_polygon_cells_split(void **state)
{
    (void)state;
    /* a 2x1 rectangle of two quads and a pentagon with a hanging node */
    double x[] = {0, 0, 1, 0, 2, 0, 2, 1, 1, 1, 0, 1, 1.5, 1};
    nof_mesh *m = make_mesh(2, x, 7, NULL, 0, NULL);
    nof_idx q[] = {0, 1, 4, 5};
    nof_idx p[] = {1, 2, 3, 6, 4};
    assert_int_equal(nof_mesh_add_cell(m, q, 4, 1, NOF_CELL_POLYGON, NULL), 0);
    assert_int_equal(nof_mesh_add_cell(m, p, 5, 1, NOF_CELL_POLYGON, NULL), 0);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.cells, 2);
    assert_int_equal(r.cell_simplices, 5);
    assert_int_equal(r.bad_cells, 0);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.nflags, 2);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* a simple non-convex quad splits into two positive triangles: valid */
    double y[] = {0, 0, 2, 0, 1, 0.2, 0, 2};
    m = make_mesh(2, y, 4, NULL, 0, NULL);
    nof_idx reflex[] = {0, 1, 2, 3};
    assert_int_equal(nof_mesh_add_cell(m, reflex, 4, 1, NOF_CELL_POLYGON, NULL), 0);
    run(m, NULL, &r);
    assert_int_equal(r.bad_cells, 0);
    assert_int_equal(r.valid, 1);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* a clockwise quad has no positive split: an invalid cell */
    m = make_mesh(2, y, 4, NULL, 0, NULL);
    nof_idx cw[] = {3, 2, 1, 0};
    assert_int_equal(nof_mesh_add_cell(m, cw, 4, 1, NOF_CELL_POLYGON, NULL), 0);
    run(m, NULL, &r);
    assert_int_equal(r.bad_cells, 1);
    assert_int_equal(r.valid, 0);
    assert_true(r.flags[0] & NOF_CHECK_F_DEGENERATE);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* jittered k x k grid, each square cut by its Delaunay diagonal: Delaunay and a BMCDT */
static nof_mesh *jittered_grid(int k, uint64_t seed, int32_t regions)
{
    rng_state = seed;
    nof_mesh *m = nof_mesh_new(2);
    assert_non_null(m);
    for (int j = 0; j <= k; j++)
        for (int i = 0; i <= k; i++) {
            double p[2] = {i, j};
            if (i > 0 && i < k)
                p[0] += 0.2 * (urand() - 0.5);
            if (j > 0 && j < k)
                p[1] += 0.2 * (urand() - 0.5);
            assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
        }
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) {
            nof_idx a = j * (k + 1) + i, b = a + 1, c = a + k + 2, d = a + k + 1;
            int32_t reg = regions > 1 && i >= k / 2 ? 2 : 1;
            nof_idx t1[3], t2[3];
            if (nof_incircle(m->xyz + 2 * a, m->xyz + 2 * b, m->xyz + 2 * c, m->xyz + 2 * d) > 0) {
                nof_idx u[3] = {a, b, d}, v[3] = {b, c, d};
                memcpy(t1, u, sizeof u);
                memcpy(t2, v, sizeof v);
            } else {
                nof_idx u[3] = {a, b, c}, v[3] = {a, c, d};
                memcpy(t1, u, sizeof u);
                memcpy(t2, v, sizeof v);
            }
            assert_int_equal(nof_mesh_add_element(m, t1, reg, NULL), 0);
            assert_int_equal(nof_mesh_add_element(m, t2, reg, NULL), 0);
        }
    return m;
}

/* Flips the diagonal of the square made of triangles t and t + 1 of a jittered grid. */
static void flip_square(nof_mesh *m, nof_idx t)
{
    nof_idx *A = m->elem + 3 * t, *B = m->elem + 3 * (t + 1);
    if (A[2] == B[2]) { /* a b d + b c d -> a b c + a c d */
        nof_idx a = A[0], b = A[1], d = A[2], cc = B[1];
        nof_idx n1[3] = {a, b, cc}, n2[3] = {a, cc, d};
        memcpy(A, n1, sizeof n1);
        memcpy(B, n2, sizeof n2);
    } else { /* a b c + a c d -> a b d + b c d */
        nof_idx a = A[0], b = A[1], cc = A[2], d = B[2];
        nof_idx n1[3] = {a, b, d}, n2[3] = {b, cc, d};
        memcpy(A, n1, sizeof n1);
        memcpy(B, n2, sizeof n2);
    }
}

static void test_random_grids(void **state)
{
    (void)state;
    int k = quick() ? 20 : 120;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        nof_mesh *m = jittered_grid(k, seed, 1);
        nof_check_report r;
        run(m, NULL, &r);
        assert_int_equal(r.valid, 1);
        assert_int_equal(r.delaunay, 1);
        assert_int_equal(r.box_negative_interior, 0);
        assert_int_equal(r.measure_exact, 1);
        assert_int_equal(r.elements, 2 * k * k);
        assert_int_equal(r.nregions, 1); /* a BMCDT: control volumes tile the region */
        assert_true(fabs(r.regions[0].box_volume - (double)(k * k)) < 1e-9 * k * k);
        nof_check_report_free(&r);
        /* flip the diagonal of one square: exactly its two triangles violate */
        nof_idx t = 2 * (k * (k / 2) + k / 3);
        flip_square(m, t);
        run(m, NULL, &r);
        assert_int_equal(r.valid, 1);
        assert_int_equal(r.delaunay_elements, 2);
        assert_int_equal(r.box_negative_interior, 1);
        assert_true(r.regions[0].box_volume > (double)(k * k) * (1 + 1e-12));
        assert_int_equal(r.bmcdt, 0);
        assert_true(r.flags[t] & NOF_CHECK_F_DELAUNAY);
        nof_check_report_free(&r);
        nof_mesh_free(m);
    }
    /* two regions: the interface x = k/2 has jittered points next to it, it stays a BMCDT
     * only if every interface edge is Gabriel; the checker and a direct test must agree */
    nof_mesh *m = jittered_grid(quick() ? 10 : 40, 9, 2);
    nof_check_report r;
    run(m, NULL, &r);
    assert_true(r.interface_facets > 0);
    int64_t expect = 0;
    for (nof_idx i = 0; i < m->np; i++)
        (void)i;
    {
        /* brute force: every interface edge against every point */
        nof_mesh_build_adjacency(m);
        for (nof_idx t = 0; t < m->ne; t++)
            for (int f = 0; f < 3; f++) {
                nof_idx o = m->adj[3 * t + f];
                if (o == NOF_NONE || o / 3 < t || m->eregion[o / 3] == m->eregion[t])
                    continue;
                const double *a = m->xyz + 2 * m->elem[3 * t + (f + 1) % 3];
                const double *b = m->xyz + 2 * m->elem[3 * t + (f + 2) % 3];
                int bad = 0;
                for (nof_idx p = 0; p < m->np; p++)
                    bad |= nof_in_diametral(2, a, b, m->xyz + 2 * p) > 0;
                expect += bad;
            }
    }
    assert_int_equal(r.boundary_violations, expect);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* The check's steps run on two threads for large meshes (CHK_PARALLEL_MIN simplices):
 * restricted to one processor it runs them one after the other, and the report (JSON,
 * offenders) and the element flags must be the same, violations included. */
static char *report_text(const nof_check_report *r)
{
    cJSON *j = nof_check_report_json(r);
    assert_non_null(j);
    char *s = cJSON_PrintUnformatted(j);
    assert_non_null(s);
    cJSON_Delete(j);
    return s;
}

static void test_two_threads_same_report(void **state)
{
    (void)state;
    nof_mesh *m = jittered_grid(170, 5, 2); /* 57800 triangles, two regions */
    /* plant violations: a flipped diagonal (Delaunay, Box) and an inverted triangle */
    flip_square(m, 2 * (170 * 60 + 20));
    nof_idx *I = m->elem + 3 * (2 * (170 * 120 + 90));
    nof_idx s = I[1];
    I[1] = I[2];
    I[2] = s;
    cpu_set_t all, one;
    assert_int_equal(sched_getaffinity(0, sizeof all, &all), 0);
    CPU_ZERO(&one);
    for (int k = 0; k < CPU_SETSIZE; k++)
        if (CPU_ISSET(k, &all)) {
            CPU_SET(k, &one);
            break;
        }
    nof_check_report r1, r2;
    assert_int_equal(sched_setaffinity(0, sizeof one, &one), 0);
    run(m, NULL, &r1);
    assert_int_equal(sched_setaffinity(0, sizeof all, &all), 0);
    run(m, NULL, &r2);
    assert_int_equal(r1.valid, 0);
    assert_int_equal(r1.inverted, 1);
    assert_true(r1.delaunay_elements >= 2);
    assert_true(r1.n_delaunay_off > 0);
    assert_int_equal(r1.bmcdt, 0);
    char *s1 = report_text(&r1), *s2 = report_text(&r2);
    assert_string_equal(s1, s2);
    assert_int_equal(r1.nflags, r2.nflags);
    assert_memory_equal(r1.flags, r2.flags, (size_t)r1.nflags * sizeof *r1.flags);
    free(s1);
    free(s2);
    nof_check_report_free(&r1);
    nof_check_report_free(&r2);
    nof_mesh_free(m);
}

/* near-cocircular points (a rounded circle) fanned from one vertex: slivers with almost
 * every other point within rounding of their circumcircle.  The grid query must find every
 * pair that the brute force over all (element, point) pairs finds. */
static void test_near_cocircular_against_brute_force(void **state)
{
    (void)state;
    int n = quick() ? 60 : 240;
    nof_mesh *m = nof_mesh_new(2);
    assert_non_null(m);
    rng_state = 7;
    for (int i = 0; i < n; i++) {
        double a = 2.0 * M_PI * (i + 0.3 * urand()) / n;
        double p[2] = {1e3 + cos(a), -2e3 + sin(a)}; /* offset: rounding in the centre */
        assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    }
    for (int i = 1; i + 1 < n; i++) {
        nof_idx t[3] = {0, i, i + 1};
        assert_int_equal(nof_mesh_add_element(m, t, 1, NULL), 0);
    }
    nof_check_report r;
    run(m, NULL, &r);
    int64_t inside = 0, on = 0, bad = 0, enc = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 3 * t;
        int viol = 0;
        for (nof_idx q = 0; q < m->np; q++) {
            if (q == v[0] || q == v[1] || q == v[2])
                continue;
            double d = nof_incircle(m->xyz + 2 * v[0], m->xyz + 2 * v[1], m->xyz + 2 * v[2],
                                    m->xyz + 2 * q);
            inside += d > 0;
            on += d == 0;
            viol |= d > 0;
        }
        bad += viol;
    }
    /* hull edges: (i, i+1) and (n-1, 0) */
    for (int i = 0; i < n; i++) {
        nof_idx a = i, b = (i + 1) % n;
        for (nof_idx q = 0; q < m->np; q++)
            if (q != a && q != b)
                enc += nof_in_diametral(2, m->xyz + 2 * a, m->xyz + 2 * b, m->xyz + 2 * q) > 0;
    }
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay_pairs, inside);
    assert_int_equal(r.delaunay_elements, bad);
    assert_int_equal(r.cospherical_pairs, on);
    assert_int_equal(r.boundary_pairs, enc);
    assert_true(inside > 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* ---- 3D -------------------------------------------------------------------------------------- */

static const double cube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

/* the Kuhn cube: six tetrahedra around the diagonal 0-6 */
static nof_mesh *kuhn_cube(void)
{
    nof_mesh *m = make_mesh(3, &cube[0][0], 8, NULL, 0, NULL);
    static const nof_idx path[6][2] = {{1, 2}, {2, 3}, {3, 7}, {7, 4}, {4, 5}, {5, 1}};
    for (int k = 0; k < 6; k++) {
        nof_idx t[4] = {0, path[k][0], path[k][1], 6};
        if (nof_orient3d(cube[t[0]], cube[t[1]], cube[t[2]], cube[t[3]]) < 0) {
            nof_idx s = t[2];
            t[2] = t[3];
            t[3] = s;
        }
        assert_int_equal(nof_mesh_add_element(m, t, 1, NULL), 0);
    }
    return m;
}

static void test_kuhn_cube_passes(void **state)
{
    (void)state;
    nof_mesh *m = kuhn_cube();
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.boundary_spheres, 1);
    assert_int_equal(r.bmcdt, 1);
    assert_int_equal(r.feature_edges, 12);
    assert_int_equal(r.hull_facets, 12);
    assert_int_equal(r.boundary_loops, 1);
    assert_int_equal(r.measure_exact, 1);
    assert_true(fabs(r.measure - 1.0) < 1e-15);
    assert_true(r.cospherical_pairs > 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* the unit cube as a PLC: six square facets, each cut along the diagonal NOT used by the
 * Kuhn cube where possible, two region seeds optional */
static nof_mesh *cube_geometry(int extra_facet)
{
    nof_mesh *g = nof_mesh_new(3);
    assert_non_null(g);
    for (int i = 0; i < 8; i++)
        assert_int_equal(nof_mesh_add_point(g, cube[i], NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT,
                                            NULL), 0);
    static const nof_idx quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                        {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    for (int f = 0; f < 6; f++) {
        const nof_idx *q = quads[f];
        nof_idx t1[3] = {q[1], q[2], q[3]}, t2[3] = {q[1], q[3], q[0]};
        assert_int_equal(nof_mesh_add_boundary(g, t1, f + 1, NOF_NONE, NOF_NONE, 0, NULL), 0);
        assert_int_equal(nof_mesh_add_boundary(g, t2, f + 1, NOF_NONE, NOF_NONE, 0, NULL), 0);
    }
    if (extra_facet) { /* the triangle 1 3 4 cuts through the Kuhn cube: no union of faces */
        nof_idx t[3] = {1, 3, 4};
        assert_int_equal(nof_mesh_add_boundary(g, t, 9, NOF_NONE, NOF_NONE, 0, NULL), 0);
    }
    double seed[3] = {0.6, 0.3, 0.2};
    assert_int_equal(nof_mesh_add_seed(g, seed, 1), 0);
    return g;
}

static void test_3d_conformity_to_geometry(void **state)
{
    (void)state;
    nof_mesh *m = kuhn_cube();
    nof_mesh *g = cube_geometry(0);
    nof_check_report r;
    run(m, g, &r);
    assert_int_equal(r.geometry_facets, 6);
    assert_int_equal(r.missing_geometry_facets, 0);
    assert_int_equal(r.hull_off_geometry, 0);
    assert_int_equal(r.wrong_region_elements, 0);
    assert_int_equal(r.conforming, 1);
    assert_int_equal(r.bmcdt, 1);
    nof_check_report_free(&r);
    nof_mesh_free(g);
    g = cube_geometry(1);
    run(m, g, &r);
    assert_int_equal(r.geometry_facets, 7);
    assert_int_equal(r.missing_geometry_facets, 1);
    assert_int_equal(r.conforming, 0);
    nof_check_report_free(&r);
    /* wrong region id on one tetrahedron */
    nof_mesh_free(g);
    g = cube_geometry(0);
    m->eregion[3] = 2;
    run(m, g, &r);
    assert_int_equal(r.wrong_region_elements, 1);
    assert_int_equal(r.conforming, 0);
    nof_check_report_free(&r);
    nof_mesh_free(g);
    nof_mesh_free(m);
}

static void test_3d_nondelaunay_pair(void **state)
{
    (void)state;
    /* two tetrahedra on a shared triangle whose apexes are far from it: the shared face is
     * not locally Delaunay (the 2-3 flip would fix it) */
    double x[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 0.1, 0.3, 0.3, -0.1};
    nof_idx e[] = {0, 1, 2, 4, 0, 2, 1, 3};
    nof_mesh *m = make_mesh(3, x, 5, e, 2, NULL);
    for (nof_idx t = 0; t < 2; t++) {
        nof_idx *v = m->elem + 4 * t;
        if (nof_orient3d(m->xyz + 3 * v[0], m->xyz + 3 * v[1], m->xyz + 3 * v[2],
                         m->xyz + 3 * v[3]) < 0) {
            nof_idx s = v[2];
            v[2] = v[3];
            v[3] = s;
        }
    }
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 0);
    assert_int_equal(r.delaunay_elements, 2);
    assert_int_equal(r.bmcdt, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_equatorial_violation(void **state)
{
    (void)state;
    /* one flat tetrahedron: its apex is inside the open equatorial sphere of the base */
    double x[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, -0.1};
    nof_idx e[] = {0, 1, 2, 3};
    nof_mesh *m = make_mesh(3, x, 4, e, 1, NULL);
    if (nof_orient3d(x, x + 3, x + 6, x + 9) < 0) {
        m->elem[2] = 3;
        m->elem[3] = 2;
    }
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_true(r.boundary_violations >= 1);
    assert_int_equal(r.boundary_spheres, 0);
    assert_int_equal(r.bmcdt, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_3d_overlap_nested(void **state)
{
    (void)state;
    /* a small tetrahedron inside a big one, both positive: shells nest wrongly */
    double x[] = {0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10,
                  1, 1, 1, 2, 1, 1, 1, 2, 1, 1, 1, 2};
    nof_idx e[] = {0, 1, 2, 3, 4, 5, 6, 7};
    nof_mesh *m = make_mesh(3, x, 8, e, 2, NULL);
    for (nof_idx t = 0; t < 2; t++) {
        nof_idx *v = m->elem + 4 * t;
        if (nof_orient3d(m->xyz + 3 * v[0], m->xyz + 3 * v[1], m->xyz + 3 * v[2],
                         m->xyz + 3 * v[3]) < 0) {
            nof_idx s = v[2];
            v[2] = v[3];
            v[3] = s;
        }
    }
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.boundary_loops, 2);
    assert_int_equal(r.misnested_loops, 1);
    assert_int_equal(r.boundary_crossings, 0);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    /* a thin tetrahedron pierces a flat one: no vertex of either is inside the other, so
     * only the hull intersection test sees it */
    double y[] = {0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 1,
                  1, 1, -1, 2, 1, -1, 1, 2, -1, 1.2, 1.2, 3};
    m = make_mesh(3, y, 8, e, 2, NULL);
    for (nof_idx t = 0; t < 2; t++) {
        nof_idx *v = m->elem + 4 * t;
        if (nof_orient3d(m->xyz + 3 * v[0], m->xyz + 3 * v[1], m->xyz + 3 * v[2],
                         m->xyz + 3 * v[3]) < 0) {
            nof_idx s = v[2];
            v[2] = v[3];
            v[3] = s;
        }
    }
    run(m, NULL, &r);
    assert_int_equal(r.misnested_loops, 0);
    assert_int_equal(r.measure_exact, 1);
    assert_true(r.boundary_crossings > 0);
    assert_int_equal(r.valid, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* k^3 Kuhn cubes: every tetrahedron has the 8 corners of its cube on its sphere */
static void test_3d_kuhn_lattice(void **state)
{
    (void)state;
    int k = quick() ? 3 : 8;
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    for (int z = 0; z <= k; z++)
        for (int y = 0; y <= k; y++)
            for (int x = 0; x <= k; x++) {
                double p[3] = {x, y, z};
                assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
            }
    static const nof_idx path[6][2] = {{1, 2}, {2, 3}, {3, 7}, {7, 4}, {4, 5}, {5, 1}};
    for (int z = 0; z < k; z++)
        for (int y = 0; y < k; y++)
            for (int x = 0; x < k; x++) {
                nof_idx c[8];
                for (int q = 0; q < 8; q++)
                    c[q] = (nof_idx)(((z + (int)cube[q][2]) * (k + 1) + y + (int)cube[q][1]) *
                                         (k + 1) + x + (int)cube[q][0]);
                for (int q = 0; q < 6; q++) {
                    nof_idx t[4] = {c[0], c[path[q][0]], c[path[q][1]], c[6]};
                    if (nof_orient3d(m->xyz + 3 * t[0], m->xyz + 3 * t[1], m->xyz + 3 * t[2],
                                     m->xyz + 3 * t[3]) < 0) {
                        nof_idx sw = t[2];
                        t[2] = t[3];
                        t[3] = sw;
                    }
                    assert_int_equal(nof_mesh_add_element(m, t, x < k / 2 ? 1 : 2, NULL), 0);
                }
            }
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.boundary_spheres, 1);
    assert_int_equal(r.bmcdt, 1);
    assert_true(r.cospherical_pairs > 0);
    assert_true(r.interface_facets > 0);
    assert_int_equal(r.box_negative_interior + r.box_negative_halves, 0);
    assert_true(fabs(r.measure - (double)(k * k * k)) < 1e-9);
    for (int32_t i = 0; i < r.nregions; i++) /* control volumes tile each region */
        assert_true(fabs(r.regions[i].box_volume - r.regions[i].measure) <
                    1e-9 * r.regions[i].measure);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_3d_random_kernel(void **state)
{
    (void)state;
    int n = quick() ? 300 : 4000;
    rng_state = 42;
    double *x = malloc(3 * (size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < 3 * n; i++)
        x[i] = urand();
    nof_dt3 *dt = nof_dt3_create();
    assert_non_null(dt);
    assert_int_equal(nof_dt3_insert_points(dt, x, n, NULL), 0);
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    assert_int_equal(nof_dt3_to_mesh(dt, m, 1), 0);
    nof_dt3_destroy(dt);
    free(x);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.measure_exact, 1);
    assert_int_equal(r.boundary_loops, 1);
    assert_int_equal(r.box_negative_interior, 0); /* Delaunay: interior dual faces are positive */
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_prism_cell(void **state)
{
    (void)state;
    /* a0 a1 a2 clockwise seen from b0's side: orient3d(a0, a1, a2, b0) > 0 as the ABI
     * orders prisms; every labelling (the smallest index anywhere) must split validly */
    double x[] = {0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1};
    assert_true(nof_orient3d(x, x + 3, x + 6, x + 9) > 0);
    static const nof_idx rot[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4},
                                      {3, 5, 4, 0, 2, 1}, {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};
    for (int k = 0; k < 6; k++) {
        nof_mesh *m = make_mesh(3, x, 6, NULL, 0, NULL);
        /* the same positive prism listed from another corner (the bottom may be the top) */
        assert_int_equal(nof_mesh_add_cell(m, rot[k], 6, 1, NOF_CELL_PRISM, NULL), 0);
        const double *v[6];
        for (int i = 0; i < 6; i++)
            v[i] = x + 3 * rot[k][i];
        assert_true(nof_orient3d(v[0], v[1], v[2], v[3]) > 0);
        nof_check_report r;
        run(m, NULL, &r);
        assert_int_equal(r.cell_simplices, 3);
        assert_int_equal(r.bad_cells, 0);
        assert_int_equal(r.inverted, 0);
        assert_int_equal(r.valid, 1);
        assert_true(fabs(r.measure - 0.5) < 1e-15);
        nof_check_report_free(&r);
        nof_mesh_free(m);
    }
    /* the mirrored labelling is a left-handed prism: its pieces are inverted */
    nof_mesh *m = make_mesh(3, x, 6, NULL, 0, NULL);
    nof_idx mir[6] = {0, 2, 1, 3, 5, 4};
    assert_int_equal(nof_mesh_add_cell(m, mir, 6, 1, NOF_CELL_PRISM, NULL), 0);
    nof_check_report r;
    run(m, NULL, &r);
    assert_int_equal(r.inverted, 3);
    assert_int_equal(r.valid, 0);
    assert_true(r.flags[0] & NOF_CHECK_F_INVERTED);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

/* ---- exact sums, errors ---------------------------------------------------------------- */

static void test_exact_accumulator(void **state)
{
    (void)state;
    chk_acc a;
    chk_acc_init(&a);
    chk_acc_add(&a, 1e300);
    chk_acc_add(&a, 1e-300);
    chk_acc_add(&a, -1e300);
    assert_int_equal(chk_acc_sign(&a), 1);
    assert_true(chk_acc_value(&a) == 1e-300);
    chk_acc_add(&a, -1e-300);
    assert_int_equal(chk_acc_sign(&a), 0);
    /* (1 + 2^-52)^2 - 1 - 2^-51 = 2^-104 exactly */
    double u = 1.0 + ldexp(1.0, -52);
    chk_acc_init(&a);
    chk_acc_add_prod2(&a, u, u, 1);
    chk_acc_add(&a, -1.0);
    chk_acc_add(&a, -ldexp(1.0, -51));
    assert_true(chk_acc_value(&a) == ldexp(1.0, -104));
    chk_acc_init(&a);
    chk_acc_add_prod3(&a, u, u, u, 1);
    chk_acc_add(&a, -1.0);
    chk_acc_add(&a, -3.0 * ldexp(1.0, -52));
    chk_acc_add(&a, -3.0 * ldexp(1.0, -104));
    assert_true(chk_acc_value(&a) == ldexp(1.0, -156));
    /* subnormals and the largest doubles are exact too */
    chk_acc b;
    chk_acc_init(&b);
    double tiny = ldexp(1.0, -1074), big = 1.7976931348623157e308;
    for (int i = 0; i < 3; i++)
        chk_acc_add(&b, tiny);
    chk_acc_add(&b, big);
    chk_acc_add(&b, -big);
    assert_true(chk_acc_value(&b) == 3 * tiny);
    chk_acc_add(&b, -4 * tiny);
    assert_int_equal(chk_acc_sign(&b), -1);
    assert_true(chk_acc_value(&b) == -tiny);
    for (int i = 0; i < 1000; i++)
        chk_acc_add(&a, -0.1);
    for (int i = 0; i < 1000; i++)
        chk_acc_add(&a, 0.1);
    assert_true(chk_acc_value(&a) == ldexp(1.0, -156));
}

static void test_bad_input(void **state)
{
    (void)state;
    double x[] = {0, 0, 1, 0, 0, NAN};
    nof_idx e[] = {0, 1, 2};
    nof_mesh *m = make_mesh(2, x, 3, e, 1, NULL);
    nof_check_report r;
    nof_error err = {0};
    assert_int_equal(nof_check_mesh(m, NULL, &r, &err), NOF_EGEOM);
    assert_non_null(strstr(err.msg, "non-finite"));
    nof_check_report_free(&r);
    m->xyz[5] = 1;
    m->elem[2] = 7;
    nof_error_clear(&err);
    assert_int_equal(nof_check_mesh(m, NULL, &r, &err), NOF_EINVAL);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cocircular_square_passes),
        cmocka_unit_test(test_nondelaunay_kite_fails),
        cmocka_unit_test(test_obtuse_boundary_edge_fails),
        cmocka_unit_test(test_interface_by_region_ids),
        cmocka_unit_test(test_inverted_and_degenerate),
        cmocka_unit_test(test_overlaps_are_invalid),
        cmocka_unit_test(test_duplicate_and_nonmanifold),
        cmocka_unit_test(test_pinched_and_empty),
        cmocka_unit_test(test_ring_with_hole),
        cmocka_unit_test(test_conformity_to_geometry),
        cmocka_unit_test(test_explicit_entity_not_in_mesh),
        cmocka_unit_test(test_polygon_cells_split),
        cmocka_unit_test(test_random_grids),
        cmocka_unit_test(test_two_threads_same_report),
        cmocka_unit_test(test_near_cocircular_against_brute_force),
        cmocka_unit_test(test_kuhn_cube_passes),
        cmocka_unit_test(test_3d_conformity_to_geometry),
        cmocka_unit_test(test_3d_nondelaunay_pair),
        cmocka_unit_test(test_equatorial_violation),
        cmocka_unit_test(test_3d_overlap_nested),
        cmocka_unit_test(test_3d_kuhn_lattice),
        cmocka_unit_test(test_3d_random_kernel),
        cmocka_unit_test(test_prism_cell),
        cmocka_unit_test(test_exact_accumulator),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
