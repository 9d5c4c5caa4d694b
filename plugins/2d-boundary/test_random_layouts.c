/* Randomized 2d-boundary runs: rectilinear layouts of cells with random widths over three
 * orders of magnitude and random region ids, so that T-junctions and four-way crossings
 * of interfaces, short segments next to long ones and per-interface hglob all occur.
 * Every run must give edges within hglob, neighbours balanced to 2, inputs kept, no
 * crossings.  Deterministic (fixed seed); NOF_TEST_QUICK runs fewer cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "boundary_test_support.h"

const nof_plugin *nof_plugin_entry(void);

static void random_sizing(char *buf, size_t cap)
{
    int n = snprintf(buf, cap, "{\"global\": {\"hglob\": %.17g}, \"interfaces\": [",
                     support_log_uniform(-2.5, 0));
    int first = 1;
    for (int a = 0; a <= 3; a++)
        for (int b = a + 1; b <= 3; b++)
            if (support_below(2))
                n += snprintf(buf + n, cap - (size_t)n, "%s{\"boundary\": \"b%d\", \"hglob\": %.17g}",
                              first ? "" : ", ", support_pair_marker(a, b), support_log_uniform(-3, 0)), first = 0;
    n += snprintf(buf + n, cap - (size_t)n, "], \"regions\": [{\"region\": \"r%d\", "
                                            "\"maxedgelength\": %.17g}]}",
                  1 + support_below(3), support_log_uniform(-2, 0));
}

static void test_random_layouts(void **state)
{
    (void)state;
    const int cases = getenv("NOF_TEST_QUICK") ? 40 : 300;
    const nof_host *h = nof_host_get();
    long edges = 0;
    for (int c = 0; c < cases; c++) {
        support_layout L;
        support_random_layout(&L);
        nof_mesh *m = support_layout_mesh(&L);
        assert_non_null(m);
        if (m->nb == 0) { /* one region everywhere: only the outer box, never empty */
            nof_mesh_free(m);
            continue;
        }
        char sizing[2048], msg[1024];
        random_sizing(sizing, sizeof sizing);
        nof_mesh *before = nof_mesh_clone(m);
        int rc = support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg);
        if (rc)
            fprintf(stderr, "case %d: %s\n", c, msg);
        assert_int_equal(rc, 0);
        nof_error err = {0};
        nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, sizing, m, &err);
        assert_non_null(st);
        for (nof_idx j = 0; j < m->nb; j++) {
            nof_boundary_sizing s;
            const int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
            h->sizing_boundary(st, m->bmarker[j], l, r, l != NOF_NONE ? l : r, &s);
            if (!(support_len(m, j) <= s.hglob * (1 + 1e-12)))
                fail_msg("case %d: edge %d length %g > hglob %g (%s)", c, (int)j,
                         support_len(m, j), s.hglob, sizing);
        }
        const double ratio = support_max_neighbour_ratio(m);
        if (!(ratio <= 2 * (1 + 1e-12)))
            fail_msg("case %d: neighbour ratio %g (%s)", c, ratio, sizing);
        assert_int_equal(support_inputs_kept(before, m), 0);
        assert_int_equal(support_grid_consistent(before, m), 0);
        if (m->nb < 3000)
            assert_int_equal(support_pslg_conflicts(m), 0);
        edges += m->nb;
        nof_stage_destroy(st);
        nof_mesh_free(before);
        nof_mesh_free(m);
    }
    printf("%d random layouts, %ld boundary edges in all\n", cases, edges);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_layouts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
