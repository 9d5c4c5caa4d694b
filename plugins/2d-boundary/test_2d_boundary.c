/* Unit tests of 2d-boundary on constructed PSLGs: hglob caps, balancing along a polyline
 * and through T-junctions, parameter overrides and refusals. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "boundary_test_support.h"
#include "2d-boundary_grid.h"

const nof_plugin *nof_plugin_entry(void);

#define TOL 1e-12

/* The unit square (region 1) with an extra bottom vertex 0.01 from the corner. */
static nof_mesh *square_with_short_edge(void)
{
    static const double xy[][2] = {{0, 0}, {0.99, 0}, {1, 0}, {1, 1}, {0, 1}};
    static const int seg[][5] = {{0, 1, 1, 1, NOF_NONE}, {1, 2, 1, 1, NOF_NONE},
                                 {2, 3, 1, 1, NOF_NONE}, {3, 4, 1, 1, NOF_NONE},
                                 {4, 0, 1, 1, NOF_NONE}};
    nof_mesh *m = support_pslg(5, xy, 5, seg);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, 1, "body", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 1, "outer", NOF_BK_ARTIFICIAL), 0);
    return m;
}

/* [0,2]x[0,1]: region 1 left of x = 1, region 2 right; the interface x = 1 (marker 2)
 * meets the outer boundary (marker 1) in two T-junctions. */
static nof_mesh *two_blocks(void)
{
    static const double xy[][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
    static const int seg[][5] = {
        {0, 1, 1, 1, NOF_NONE}, {1, 2, 1, 2, NOF_NONE}, {2, 3, 1, 2, NOF_NONE},
        {3, 4, 1, 2, NOF_NONE}, {4, 5, 1, 1, NOF_NONE}, {5, 0, 1, 1, NOF_NONE},
        {1, 4, 2, 1, 2}, /* going up x = 1: region 1 on the left, region 2 on the right */
    };
    nof_mesh *m = support_pslg(6, xy, 7, seg);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, 1, "left_block", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_region(m, 2, "right_block", "Oxide"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 1, "outer", NOF_BK_ARTIFICIAL), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 2, "mid", NOF_BK_INTERFACE), 0);
    return m;
}

static void assert_grid_ok(const nof_mesh *before, const nof_mesh *after)
{
    assert_int_equal(support_inputs_kept(before, after), 0);
    assert_int_equal(support_grid_consistent(before, after), 0);
    assert_int_equal(support_pslg_conflicts(after), 0);
}

static void test_caps_equal_pieces(void **state)
{
    (void)state;
    nof_mesh *m = square_with_short_edge(), *before = nof_mesh_clone(m);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), "{\"balance\": false}",
                                 "{\"global\": {\"hglob\": 0.3}}", m, msg, sizeof msg),
                     0);
    assert_grid_ok(before, m);
    /* 0.99 -> 4 pieces, 0.01 stays, three sides of 1 -> 4 pieces each */
    assert_int_equal(m->nb, 4 + 1 + 4 + 4 + 4);
    for (nof_idx j = 0; j < m->nb; j++)
        assert_true(support_len(m, j) <= 0.3 * (1 + TOL));
    /* pieces of the first segment come first, in order, with equal lengths */
    assert_int_equal(m->bverts[0], 0);
    for (int j = 0; j < 4; j++) {
        assert_true(fabs(support_len(m, j) - 0.99 / 4) < 1e-15);
        if (j)
            assert_int_equal(m->bverts[2 * j], m->bverts[2 * j - 1]);
    }
    assert_int_equal(m->bverts[7], 1);
    nof_mesh_free(m);
    nof_mesh_free(before);
}

static void test_balance_along_polyline(void **state)
{
    (void)state;
    nof_mesh *m = square_with_short_edge(), *before = nof_mesh_clone(m);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), NULL, "{\"global\": {\"hglob\": 1.0}}", m,
                                 msg, sizeof msg),
                     0);
    assert_grid_ok(before, m);
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + TOL));
    /* the short edge stays; grading towards it needs about log2(99) pieces on the bottom
     * and on the right side, not a uniform refinement to 0.01 */
    int shortest_kept = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        shortest_kept |= fabs(support_len(m, j) - 0.01) < 1e-15;
    assert_true(shortest_kept);
    assert_true(m->nb < 40);
    assert_true(m->nb > 5 + 2 * 5);
    nof_mesh_free(m);
    nof_mesh_free(before);
}

static void test_balance_t_junction(void **state)
{
    (void)state;
    nof_mesh *m = two_blocks(), *before = nof_mesh_clone(m);
    char msg[1024];
    const char *sizing =
        "{\"global\": {\"hglob\": 1.0}, \"interfaces\": [{\"boundary\": \"mid\", \"hglob\": 0.01}]}";
    assert_int_equal(support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg), 0);
    assert_grid_ok(before, m);
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + TOL));
    /* the interface: 100 pieces of 0.01; the three edges at each junction are <= 0.02 */
    int mid = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        if (m->bmarker[j] == 2) {
            mid++;
            assert_true(support_len(m, j) <= 0.01 * (1 + TOL));
        }
        for (int k = 0; k < 2; k++) {
            const double *p = m->xyz + 2 * m->bverts[2 * j + k];
            if (p[0] == 1 && (p[1] == 0 || p[1] == 1))
                assert_true(support_len(m, j) <= 0.02 * (1 + TOL));
        }
    }
    assert_int_equal(mid, 100);

    /* without balancing, the outer edges stay whole */
    nof_mesh *m2 = nof_mesh_clone(before);
    assert_int_equal(support_run(nof_plugin_entry(), "{\"balance\": false}", sizing, m2, msg,
                                 sizeof msg),
                     0);
    assert_int_equal(m2->nb, 6 + 100);
    assert_true(support_max_neighbour_ratio(m2) > 50);
    nof_mesh_free(m2);
    nof_mesh_free(m);
    nof_mesh_free(before);
}

static void test_balance_switch_from_sizing(void **state)
{
    (void)state;
    nof_mesh *m = two_blocks();
    char msg[1024];
    const char *sizing = "{\"global\": {\"hglob\": 1.0, \"balance\": 0}, "
                         "\"interfaces\": [{\"boundary\": \"mid\", \"hglob\": 0.01}]}";
    int rc = support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg);
    if (rc == 0) {
        assert_int_equal(m->nb, 6 + 100);
    } else {
        /* a host that wants a JSON bool for balance names the key */
        assert_non_null(strstr(msg, "balance"));
    }
    nof_mesh_free(m);
}

/* The engine directly: the heap processes the shortest edge first, so a chain
 * 1, 64, 1 ends with ratio <= 2 and a graded middle (pieces 2, 4, 8, 16, 32 ... ). */
static void test_engine_grading(void **state)
{
    (void)state;
    static const double xy[][2] = {{0, 0}, {1, 0}, {65, 0}, {66, 0}, {66, 1}, {0, 1}};
    static const int seg[][5] = {{0, 1, 1, 1, NOF_NONE}, {1, 2, 1, 1, NOF_NONE},
                                 {2, 3, 1, 1, NOF_NONE}, {3, 4, 1, 1, NOF_NONE},
                                 {4, 5, 1, 1, NOF_NONE}, {5, 0, 1, 1, NOF_NONE}};
    nof_mesh *m = support_pslg(6, xy, 6, seg);
    assert_int_equal(nof_mesh_add_region(m, 1, "body", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, 1, "outer", NOF_BK_ARTIFICIAL), 0);
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, NULL, m, &err);
    assert_non_null(st);
    boundary_grid g;
    assert_int_equal(boundary_grid_init(&g, nof_host_get(), st, m, 1000), 0);
    assert_int_equal(boundary_grid_balance(&g), 0);
    assert_int_equal(boundary_grid_finish(&g), 0);
    double over, ratio;
    boundary_grid_stats(&g, &over, &ratio);
    assert_true(ratio <= 2);
    /* the 64-long edge: halves towards both unit edges: 2,4,8,16,16,8,4,2 plus ... */
    double total = 0;
    int pieces = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->xyz[2 * m->bverts[2 * j] + 1] == 0 && m->xyz[2 * m->bverts[2 * j + 1] + 1] == 0 &&
            m->xyz[2 * m->bverts[2 * j]] >= 1 && m->xyz[2 * m->bverts[2 * j + 1]] <= 65) {
            total += support_len(m, j);
            pieces++;
            assert_true(support_len(m, j) >= 2 - 1e-12);
        }
    assert_true(fabs(total - 64) < 1e-12);
    assert_true(pieces <= 12);
    boundary_grid_free(&g);
    nof_stage_destroy(st);
    nof_mesh_free(m);
}

static void test_refuses_budget(void **state)
{
    (void)state;
    nof_mesh *m = two_blocks();
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), "{\"max_points\": 3}", NULL, m, msg, sizeof msg),
                     NOF_EINVAL);
    assert_non_null(strstr(msg, "max_points"));
    assert_int_equal(support_run(nof_plugin_entry(), "{\"max_points\": 50}",
                                 "{\"global\": {\"hglob\": 0.001}}", m, msg, sizeof msg),
                     NOF_EALGO);
    assert_non_null(strstr(msg, "max_points"));
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_caps_equal_pieces),
        cmocka_unit_test(test_balance_along_polyline),
        cmocka_unit_test(test_balance_t_junction),
        cmocka_unit_test(test_balance_switch_from_sizing),
        cmocka_unit_test(test_engine_grading),
        cmocka_unit_test(test_refuses_budget),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
