/* Unit tests of 2d-refine-curvature: the corner formula 2 h / sin(2 phi) against the
 * diametral-circle predicate, and the plugin on constructed corners. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "../2d-boundary/boundary_test_support.h"
#include "../2d-boundary/2d-boundary_grid.h"
#include "2d-refine-curvature_corner.h"

const nof_plugin *nof_plugin_entry(void);

#define TOL 1e-12
#define DEG (M_PI / 180.0)

/* Interior angle alpha = 2 phi at P = origin, edges along t1 = (1, 0) and t2 at alpha. */
static void corner_dirs(double alpha, double t1[2], double t2[2])
{
    t1[0] = 1;
    t1[1] = 0;
    t2[0] = cos(alpha);
    t2[1] = sin(alpha);
}

static void test_formula_equal_h(void **state)
{
    (void)state;
    const double h = 0.005;
    const double angles[] = {20, 45, 60, 90, 120, 150, 175};
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        const double alpha = angles[i] * DEG, phi = alpha / 2;
        double t1[2], t2[2], l1, l2;
        corner_dirs(alpha, t1, t2);
        assert_int_equal(refine_curvature_corner_limits(t1, t2, h, h, &l1, &l2), 0);
        const double expect = 2 * h / sin(2 * phi);
        assert_true(fabs(l1 - expect) <= 1e-12 * expect);
        assert_true(fabs(l2 - expect) <= 1e-12 * expect);
    }
    /* the right angle: 2 h exactly (up to rounding) */
    double t1[2], t2[2], l1, l2;
    corner_dirs(90 * DEG, t1, t2);
    refine_curvature_corner_limits(t1, t2, 1.0, 1.0, &l1, &l2);
    assert_true(fabs(l1 - 2.0) < 1e-14);
}

/* The limit is where P' reaches the diametral circle of PR: a slightly shorter edge keeps
 * P' outside, a slightly longer one lets it intrude (exact predicate). */
static void test_formula_is_the_limiting_case(void **state)
{
    (void)state;
    const nof_predicates *pr = nof_host_get()->pred;
    const double cases[][3] = {{60, 0.01, 0.01}, {90, 0.01, 0.02}, {135, 0.003, 0.001},
                               {30, 0.002, 0.002}, {100, 0.5, 0.05}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double t1[2], t2[2], s[2], l1, l2;
        corner_dirs(cases[i][0] * DEG, t1, t2);
        assert_int_equal(refine_curvature_image(t1, t2, cases[i][1], cases[i][2], s), 0);
        assert_int_equal(refine_curvature_corner_limits(t1, t2, cases[i][1], cases[i][2], &l1, &l2), 0);
        const double p[2] = {0, 0};
        const double *t[2] = {t1, t2};
        const double l[2] = {l1, l2};
        for (int k = 0; k < 2; k++) {
            if (!isfinite(l[k]))
                continue;
            const double shorter[2] = {t[k][0] * l[k] * (1 - 1e-6), t[k][1] * l[k] * (1 - 1e-6)};
            const double longer[2] = {t[k][0] * l[k] * (1 + 1e-6), t[k][1] * l[k] * (1 + 1e-6)};
            assert_true(pr->in_diametral(2, p, shorter, s) < 0);
            assert_true(pr->in_diametral(2, p, longer, s) > 0);
        }
    }
    /* equal h: the image lies on the bisector at h / sin(phi) */
    double t1[2], t2[2], s[2];
    corner_dirs(60 * DEG, t1, t2);
    refine_curvature_image(t1, t2, 0.1, 0.1, s);
    assert_true(fabs(hypot(s[0], s[1]) - 0.1 / sin(30 * DEG)) < 1e-14);
    assert_true(fabs(atan2(s[1], s[0]) - 30 * DEG) < 1e-14);
}

static void test_formula_straight_and_reflex(void **state)
{
    (void)state;
    double t1[2], t2[2], l1, l2;
    corner_dirs(M_PI, t1, t2);
    t2[1] = 0; /* exactly straight */
    assert_int_equal(refine_curvature_corner_limits(t1, t2, 0.01, 0.01, &l1, &l2), -1);
    corner_dirs(200 * DEG, t1, t2);
    assert_int_equal(refine_curvature_corner_limits(t1, t2, 0.01, 0.01, &l1, &l2), 0);
    assert_true(l1 == HUGE_VAL && l2 == HUGE_VAL);
    corner_dirs(179.9 * DEG, t1, t2);
    refine_curvature_corner_limits(t1, t2, 0.01, 0.01, &l1, &l2);
    assert_true(l1 > 10); /* nearly straight: practically no limit */
}

/* An L-shaped region (one reflex corner at (1,1)) with a front growing from every side. */
static nof_mesh *l_shape(void)
{
    static const double xy[][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    static const int seg[][5] = {{0, 1, 1, 1, NOF_NONE}, {1, 2, 1, 1, NOF_NONE},
                                 {2, 3, 1, 1, NOF_NONE}, {3, 4, 1, 1, NOF_NONE},
                                 {4, 5, 1, 1, NOF_NONE}, {5, 0, 2, 1, NOF_NONE}};
    nof_mesh *m = support_pslg(6, xy, 6, seg);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, 1, "body", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 1, "surface", NOF_BK_ARTIFICIAL), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 2, "cut", NOF_BK_ARTIFICIAL), 0);
    return m;
}

static double longest_at(const nof_mesh *m, double x, double y)
{
    double l = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        for (int k = 0; k < 2; k++) {
            const double *p = m->xyz + 2 * m->bverts[2 * j + k];
            if (p[0] == x && p[1] == y)
                l = fmax(l, support_len(m, j));
        }
    return l;
}

static void test_plugin_l_shape(void **state)
{
    (void)state;
    nof_mesh *m = l_shape(), *before = nof_mesh_clone(m);
    char msg[1024];
    const char *sizing = "{\"global\": {\"hloc\": 0.01}, \"interfaces\": ["
                         "{\"boundary\": \"surface\", \"sides\": [\"body\"]},"
                         "{\"boundary\": \"cut\", \"sides\": [\"body\"]}]}";
    assert_int_equal(support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg), 0);
    assert_int_equal(support_inputs_kept(before, m), 0);
    assert_int_equal(support_grid_consistent(before, m), 0);
    assert_int_equal(support_pslg_conflicts(m), 0);
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + TOL));
    /* five convex right angles: edges there at most 2 h = 0.02 */
    const double convex[][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 2}, {0, 2}};
    for (int i = 0; i < 5; i++)
        assert_true(longest_at(m, convex[i][0], convex[i][1]) <= 0.02 * (1 + TOL));
    /* the reflex corner gets no limit of its own: its edges are only balanced */
    assert_true(longest_at(m, 1, 1) > 0.1);
    nof_mesh_free(m);
    nof_mesh_free(before);
}

/* A corner needs a front on both edges: with "cut" not growing, (0,0) and (0,2) stay. */
static void test_plugin_one_sided_front(void **state)
{
    (void)state;
    nof_mesh *m = l_shape();
    char msg[1024];
    const char *sizing = "{\"global\": {\"hloc\": 0.01}, \"interfaces\": ["
                         "{\"boundary\": \"surface\", \"sides\": [\"body\"]},"
                         "{\"boundary\": \"cut\", \"sides\": []}]}";
    assert_int_equal(support_run(nof_plugin_entry(), "{\"balance\": false}", sizing, m, msg,
                                 sizeof msg),
                     0);
    assert_true(longest_at(m, 2, 0) <= 0.02 * (1 + TOL));
    /* 'cut' (no front) stays whole; the surface edge at (0,0) is only halved once, from
     * the far corner (2,0) */
    int cut_pieces = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        cut_pieces += m->bmarker[j] == 2;
        const double *a = m->xyz + 2 * m->bverts[2 * j];
        if (m->bmarker[j] == 1 && a[0] == 0 && a[1] == 0)
            assert_true(fabs(support_len(m, j) - 1.0) < 1e-12);
    }
    assert_int_equal(cut_pieces, 1);
    nof_mesh_free(m);
}

/* A 60-degree wedge with unequal hloc on its two edges: each edge is cut to its own limit,
 * and the image point of the corner stays outside both diametral circles. */
static void test_plugin_acute_unequal(void **state)
{
    (void)state;
    const double c = cos(60 * DEG), s = sin(60 * DEG);
    const double xy[][2] = {{0, 0}, {1, 0}, {c, s}};
    static const int seg[][5] = {{0, 1, 1, 1, NOF_NONE}, {1, 2, 2, 1, NOF_NONE}, {2, 0, 3, 1, NOF_NONE}};
    nof_mesh *m = support_pslg(3, xy, 3, seg);
    assert_int_equal(nof_mesh_add_region(m, 1, "wedge", "Oxide"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 1, "bottom", NOF_BK_INTERFACE), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 2, "right", NOF_BK_ARTIFICIAL), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 3, "upper", NOF_BK_INTERFACE), 0);
    char msg[1024];
    const char *sizing = "{\"interfaces\": ["
                         "{\"boundary\": \"bottom\", \"hloc\": 0.01, \"sides\": [\"wedge\"]},"
                         "{\"boundary\": \"upper\", \"hloc\": 0.004, \"sides\": [\"wedge\"]},"
                         "{\"boundary\": \"right\", \"sides\": []}]}";
    assert_int_equal(support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg), 0);
    const double t1[2] = {1, 0}, t2[2] = {c, s};
    double sh[2], l1, l2;
    refine_curvature_image(t1, t2, 0.01, 0.004, sh);
    refine_curvature_corner_limits(t1, t2, 0.01, 0.004, &l1, &l2);
    const nof_predicates *pr = nof_host_get()->pred;
    for (nof_idx j = 0; j < m->nb; j++) {
        const nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        if (a != 0 && b != 0)
            continue;
        const double *far = m->xyz + 2 * (a == 0 ? b : a);
        assert_true(pr->in_diametral(2, m->xyz, far, sh) <= 0);
        assert_true(support_len(m, j) <= (m->bmarker[j] == 1 ? l1 : l2) * (1 + TOL));
    }
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + TOL));
    nof_mesh_free(m);
}

static void test_refine_switch_and_refusals(void **state)
{
    (void)state;
    nof_mesh *m = l_shape();
    char msg[1024];
    const char *sizing = "{\"global\": {\"hloc\": 0.01}, \"interfaces\": ["
                         "{\"boundary\": \"surface\", \"sides\": [\"body\"]}]}";
    assert_int_equal(support_run(nof_plugin_entry(), "{\"refine\": false}", sizing, m, msg,
                                 sizeof msg),
                     0);
    assert_int_equal(m->nb, 6);
    assert_int_equal(support_run(nof_plugin_entry(), "{\"max_points\": 2}", sizing, m, msg,
                                 sizeof msg),
                     NOF_EINVAL);
    assert_non_null(strstr(msg, "max_points"));
    /* the declared range of safety is enforced before the run */
    assert_int_not_equal(support_run(nof_plugin_entry(), "{\"safety\": 1.5}", sizing, m, msg,
                                     sizeof msg),
                         0);
    assert_int_equal(m->nb, 6);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formula_equal_h),
        cmocka_unit_test(test_formula_is_the_limiting_case),
        cmocka_unit_test(test_formula_straight_and_reflex),
        cmocka_unit_test(test_plugin_l_shape),
        cmocka_unit_test(test_plugin_one_sided_front),
        cmocka_unit_test(test_plugin_acute_unequal),
        cmocka_unit_test(test_refine_switch_and_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
