/* Unit tests of the sliver deviations of `noffset check` (framework/check/check_sliver.c):
 * two tetrahedra on one face whose face is not locally Delaunay.  A shallow deviation
 * across an interior face is listed as a sliver deviation and passes only when allowed;
 * a deep one, one across an interface and one of a point that is not the neighbour's
 * apex stay real violations even when allowed. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "check/check.h"
#include "mesh/mesh.h"

/* Triangle a b c in z = 0 with d above and e below: the sphere through a, b, c, d has
 * its centre at (0.5, 0.5, 0.29) and radius sqrt(0.5841); e sits on the axis, `depth`
 * inside that sphere.  regions: of the upper and lower tetrahedron.  far: a third
 * tetrahedron (b, f, c, d) beside the first whose apex f is not across a face of the
 * lower one, placed inside the lower tetrahedron's sphere (far > 0) or well outside. */
static nof_mesh *pair(double depth, int32_t r_up, int32_t r_low, int far)
{
    double zc = 0.29, r = sqrt(0.5 + zc * zc);
    double x[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}, {0.5, 0.5, zc - r + depth},
                      {far ? 0.62 : 2.0, far ? 0.62 : 2.0, far ? -0.30 : 0.5}};
    nof_idx e[3][4] = {{1, 0, 2, 3}, {0, 1, 2, 4}, {5, 1, 2, 3}};
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    for (int i = 0; i < 6; i++)
        assert_int_equal(nof_mesh_add_point(m, x[i], NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    assert_int_equal(nof_mesh_add_element(m, e[0], r_up, NULL), 0);
    assert_int_equal(nof_mesh_add_element(m, e[1], r_low, NULL), 0);
    if (far >= 0)
        assert_int_equal(nof_mesh_add_element(m, e[2], r_up, NULL), 0);
    return m;
}

static void run(const nof_mesh *m, uint32_t allow, nof_check_report *r)
{
    nof_check_options o = {.checks = NOF_CHECK_ALL, .allow = allow};
    nof_error err = {0};
    if (nof_check_mesh(m, &o, r, &err))
        fail_msg("nof_check_mesh: %s", err.msg);
    cJSON *j = nof_check_report_json(r);
    assert_non_null(j);
    const cJSON *sl = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "delaunay"), "sliver_deviations");
    assert_non_null(sl);
    assert_int_equal((int)cJSON_GetObjectItem(sl, "elements")->valuedouble, (int)r->sliver_elements);
    cJSON_Delete(j);
    assert_int_equal(r->valid, 1);
}

static void test_shallow_deviation_listed_and_allowed(void **state)
{
    (void)state;
    nof_mesh *m = pair(0.01, 1, 1, -1);
    nof_check_report r;
    run(m, 0, &r);
    /* both tetrahedra hold the other's apex: two sliver deviations, not allowed */
    assert_int_equal(r.delaunay_elements, 2);
    assert_int_equal(r.sliver_elements, 2);
    assert_int_equal(r.sliver_pairs, 2);
    assert_true(r.sliver_max_depth > 0.0 && r.sliver_max_depth <= NOF_CHECK_SLIVER_DEPTH);
    assert_int_equal(r.delaunay, 0);
    assert_int_equal(r.bmcdt, 0);
    int32_t spheres = r.boundary_spheres;
    nof_check_report_free(&r);
    run(m, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS, &r);
    assert_int_equal(r.sliver_allowed, 1);
    assert_int_equal(r.sliver_elements, 2);
    assert_int_equal(r.delaunay, 1);
    /* the boundary spheres are judged as before (the hull faces' ones hold apexes here) */
    assert_int_equal(r.boundary_spheres, spheres);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_deep_deviation_is_a_violation(void **state)
{
    (void)state;
    nof_mesh *m = pair(0.3, 1, 1, -1);
    nof_check_report r;
    run(m, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS, &r);
    assert_int_equal(r.delaunay_elements, 2);
    assert_true(r.sliver_elements < 2);
    assert_int_equal(r.delaunay, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_interface_deviation_is_a_violation(void **state)
{
    (void)state;
    nof_mesh *m = pair(0.01, 1, 2, -1); /* the face is an interface */
    nof_check_report r;
    run(m, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS, &r);
    assert_int_equal(r.delaunay_elements, 2);
    assert_int_equal(r.sliver_elements, 0);
    assert_int_equal(r.delaunay, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_point_not_across_a_face_is_a_violation(void **state)
{
    (void)state;
    nof_check_report r;
    nof_mesh *m = pair(0.01, 1, 1, 0); /* f far away: the two deviations only */
    run(m, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS, &r);
    int64_t base = r.delaunay_elements;
    assert_int_equal(r.sliver_elements, base);
    assert_int_equal(r.delaunay, 1);
    nof_check_report_free(&r);
    nof_mesh_free(m);
    m = pair(0.01, 1, 1, 1); /* f inside the lower tetrahedron's sphere, not its neighbour */
    run(m, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS, &r);
    assert_true(r.delaunay_elements > r.sliver_elements);
    assert_int_equal(r.delaunay, 0);
    nof_check_report_free(&r);
    nof_mesh_free(m);
}

static void test_allow_names(void **state)
{
    (void)state;
    uint32_t bits = 0;
    assert_int_equal(nof_check_allow_from_name("sliver-deviations", &bits), 0);
    assert_int_equal(bits, NOF_CHECK_ALLOW_SLIVER_DEVIATIONS);
    assert_int_not_equal(nof_check_allow_from_name("delaunay", &bits), 0);
    assert_int_not_equal(nof_check_allow_from_name(NULL, &bits), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shallow_deviation_listed_and_allowed),
        cmocka_unit_test(test_deep_deviation_is_a_violation),
        cmocka_unit_test(test_interface_deviation_is_a_violation),
        cmocka_unit_test(test_point_not_across_a_face_is_a_violation),
        cmocka_unit_test(test_allow_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
