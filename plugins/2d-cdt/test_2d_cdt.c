/* Unit tests of 2d-cdt: regions from region points and from the boundary entities, holes
 * and exterior removed, input points on segments, crossing segments and unlabelled areas
 * refused, a plain point set triangulated over its convex hull. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cdt2d_test_support.h"

const nof_plugin *nof_plugin_entry(void);

static void assert_valid(const nof_mesh *m, int gabriel)
{
    char why[200];
    const char *v = cdt_test_violation(m, 0, gabriel, why, sizeof why);
    if (v)
        fail_msg("%s: %s", v, why);
}

/* An L-shaped region 1 around a square region 2, a square hole in region 1. */
static nof_mesh *l_shape(int with_seeds)
{
    nof_mesh *m = nof_mesh_new(2);
    assert_non_null(m);
    double outer[] = {0, 0, 6, 0, 6, 3, 3, 3, 3, 6, 0, 6};
    double inner[] = {1, 1, 2, 1, 2, 2, 1, 2};
    double hole[] = {4, 1, 5, 1, 5, 2, 4, 2};
    assert_true(cdt_test_polygon(m, 6, outer, 1, with_seeds ? NOF_NONE : 1, NOF_NONE) >= 0);
    assert_true(cdt_test_polygon(m, 4, inner, 2, with_seeds ? NOF_NONE : 2, with_seeds ? NOF_NONE : 1) >= 0);
    assert_true(cdt_test_polygon(m, 4, hole, 3, with_seeds ? NOF_NONE : NOF_NONE, with_seeds ? NOF_NONE : 1) >= 0);
    if (with_seeds) {
        double s1[2] = {0.5, 5}, s2[2] = {1.5, 1.5}, sh[2] = {4.5, 1.5};
        assert_int_equal(nof_mesh_add_seed(m, s1, 1), 0);
        assert_int_equal(nof_mesh_add_seed(m, s2, 2), 0);
        assert_int_equal(nof_mesh_add_seed(m, sh, NOF_NONE), 0);
    }
    return m;
}

static void check_l_shape(nof_mesh *m)
{
    char msg[1100];
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), 0);
    assert_int_equal(m->adj_valid, 1);
    assert_valid(m, 0);
    assert_true(fabs(cdt_test_area(m, 1) - (27.0 - 1 - 1)) < 1e-12);
    assert_true(fabs(cdt_test_area(m, 2) - 1.0) < 1e-12);
    for (nof_idx t = 0; t < m->ne; t++)
        assert_true(m->eregion[t] == 1 || m->eregion[t] == 2);
    assert_int_equal(m->nb, 14);
}

static void test_regions_from_seeds(void **state)
{
    (void)state;
    nof_mesh *m = l_shape(1);
    check_l_shape(m);
    nof_mesh_free(m);
}

static void test_regions_from_sides(void **state)
{
    (void)state;
    nof_mesh *m = l_shape(0);
    check_l_shape(m);
    nof_mesh_free(m);
}

static void test_point_on_segment(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    double sq[] = {0, 0, 2, 0, 2, 2, 0, 2};
    assert_true(cdt_test_polygon(m, 4, sq, 7, 4, NOF_NONE) >= 0);
    double on[2] = {1, 0}, in[2] = {1, 1};
    assert_int_equal(nof_mesh_add_point(m, on, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL), 0);
    assert_int_equal(nof_mesh_add_point(m, in, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL), 0);
    char msg[1100];
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), 0);
    assert_int_equal(m->nb, 5); /* the bottom segment is split at (1, 0) */
    for (nof_idx j = 0; j < m->nb; j++) {
        assert_int_equal(m->bmarker[j], 7);
        assert_int_equal(m->bregion[2 * j], 4);
    }
    assert_int_equal(m->bverts[0], 0); /* order and orientation along the parent kept */
    assert_int_equal(m->bverts[1], 4);
    assert_int_equal(m->bverts[2], 4);
    assert_int_equal(m->bverts[3], 1);
    assert_int_equal(m->ne, 5); /* 6 points, 5 of them on the hull */
    assert_valid(m, 0);
    nof_mesh_free(m);
}

static void test_errors(void **state)
{
    (void)state;
    char msg[1100];
    /* crossing segments */
    nof_mesh *m = nof_mesh_new(2);
    double sq[] = {0, 0, 2, 0, 2, 2, 0, 2};
    assert_true(cdt_test_polygon(m, 4, sq, 1, 1, NOF_NONE) >= 0);
    nof_idx d1[2] = {0, 2}, d2[2] = {1, 3};
    assert_int_equal(nof_mesh_add_boundary(m, d1, 2, 1, 1, 0, NULL), 0);
    assert_int_equal(nof_mesh_add_boundary(m, d2, 2, 1, 1, 0, NULL), 0);
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), NOF_EGEOM);
    assert_non_null(strstr(msg, "crosses"));
    nof_mesh_free(m);
    /* an enclosed area that no region point reaches and whose segments record no region
     * on that side is a hole */
    m = nof_mesh_new(2);
    double in[] = {0.5, 0.5, 1.5, 0.5, 1.5, 1.5, 0.5, 1.5};
    assert_true(cdt_test_polygon(m, 4, sq, 1, NOF_NONE, NOF_NONE) >= 0);
    assert_true(cdt_test_polygon(m, 4, in, 1, NOF_NONE, NOF_NONE) >= 0);
    double s[2] = {0.1, 0.1};
    assert_int_equal(nof_mesh_add_seed(m, s, 3), 0);
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), 0);
    assert_true(fabs(cdt_test_area(m, 3) - 3.0) < 1e-12);
    assert_int_equal(m->ne, 8);
    nof_mesh_free(m);
    /* an open polyline encloses nothing */
    m = nof_mesh_new(2);
    double zig[] = {0, 0, 1, 1, 2, 0};
    for (int i = 0; i < 3; i++)
        assert_int_equal(nof_mesh_add_point(m, zig + 2 * i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    nof_idx z1[2] = {0, 1}, z2[2] = {1, 2};
    assert_int_equal(nof_mesh_add_boundary(m, z1, 1, NOF_NONE, NOF_NONE, 0, NULL), 0);
    assert_int_equal(nof_mesh_add_boundary(m, z2, 1, NOF_NONE, NOF_NONE, 0, NULL), 0);
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), NOF_EGEOM);
    assert_non_null(strstr(msg, "enclose no area"));
    nof_mesh_free(m);
    /* 3D refused */
    m = nof_mesh_new(3);
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), NOF_EUNSUP);
    nof_mesh_free(m);
}

static void test_point_set(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    uint64_t r = 5;
    for (int i = 0; i < 300; i++) {
        double p[2];
        for (int k = 0; k < 2; k++) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            p[k] = (double)(r >> 11) / 9007199254740992.0;
        }
        assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    }
    char msg[1100];
    assert_int_equal(cdt_test_run(nof_plugin_entry(), NULL, m, msg, sizeof msg, NULL, NULL), 0);
    assert_true(m->ne > 500);
    assert_int_equal(m->nb, 0);
    char why[200];
    const char *v = cdt_test_violation(m, 1, 0, why, sizeof why);
    if (v)
        fail_msg("%s: %s", v, why);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regions_from_seeds),
        cmocka_unit_test(test_regions_from_sides),
        cmocka_unit_test(test_point_on_segment),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_point_set),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
