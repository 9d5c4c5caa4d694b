/* Randomized 2d-thin runs on rectilinear layouts with a thin row: r2 cells (the thin
 * layer) between r1 below and r3 above, with random other cells in the rows that cut the
 * layer into pieces and create junctions where it ends.  Every run must leave a valid
 * PSLG, move no face by more than deviationdist, keep the source face, stay balanced and
 * within hglob, and match the faces where the layer is whole.  Fixed seed;
 * NOF_TEST_QUICK runs fewer cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "../2d-boundary/boundary_test_support.h"

const nof_plugin *nof_plugin_entry(void);


static void thin_row_layout(support_layout *L, double d)
{
    L->nx = 2 + support_below(4);
    L->ny = 3 + support_below(2);
    const int row = 1 + support_below(L->ny - 2); /* the thin row, never the first or last */
    L->x[0] = L->y[0] = 0;
    for (int i = 1; i <= L->nx; i++)
        L->x[i] = L->x[i - 1] + support_log_uniform(-1.5, -0.7);
    for (int j = 1; j <= L->ny; j++)
        L->y[j] = L->y[j - 1] + (j - 1 == row ? d : support_log_uniform(-1.5, -0.5));
    for (int i = 0; i < L->nx; i++)
        for (int j = 0; j < L->ny; j++) {
            L->cell[i][j] = j < row ? 1 : j == row ? 2 : 3;
            if (support_uniform() < 0.15) /* interruptions and junctions */
                L->cell[i][j] = 1 + support_below(3);
        }
}

/* Points of face `from` with face `to` closer than `near` (*facing), and of those the
 * ones with a vertex of `to` at their foot (*partnered). */
static void count_partners(const nof_mesh *m, int from, int to, double near, long *facing,
                           long *partnered)
{
    *facing = *partnered = 0;
    char *on = calloc((size_t)m->np + 1, 1);
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bmarker[j] == from)
            on[m->bverts[2 * j]] = on[m->bverts[2 * j + 1]] = 1;
    for (nof_idx p = 0; p < m->np; p++) {
        if (!on[p])
            continue;
        const double *xp = m->xyz + 2 * p;
        double best = HUGE_VAL, foot[2] = {0, 0};
        for (nof_idx j = 0; j < m->nb; j++) {
            if (m->bmarker[j] != to)
                continue;
            double q[2];
            support_closest(m->xyz + 2 * m->bverts[2 * j], m->xyz + 2 * m->bverts[2 * j + 1], xp, q);
            const double dq = hypot(q[0] - xp[0], q[1] - xp[1]);
            if (dq < best)
                best = dq, foot[0] = q[0], foot[1] = q[1];
        }
        if (!(best < near))
            continue;
        (*facing)++;
        int has = 0;
        for (nof_idx j = 0; j < m->nb && !has; j++)
            if (m->bmarker[j] == to)
                for (int k = 0; k < 2; k++) {
                    const double *v = m->xyz + 2 * m->bverts[2 * j + k];
                    has |= hypot(v[0] - foot[0], v[1] - foot[1]) < 1e-9 * near;
                }
        *partnered += has;
    }
    free(on);
}

static void test_random_thin_rows(void **state)
{
    (void)state;
    const int cases = getenv("NOF_TEST_QUICK") ? 12 : 60;
    const nof_host *h = nof_host_get();
    long matched = 0, total_facing = 0, total_partnered = 0;
    for (int c = 0; c < cases; c++) {
        const double d = support_log_uniform(-3, -2.3);
        support_layout L;
        thin_row_layout(&L, d);
        nof_mesh *m = support_layout_mesh(&L);
        assert_non_null(m);
        char sizing[1024];
        snprintf(sizing, sizeof sizing,
                 "{\"global\": {\"hglob\": %.17g}, \"thinlayer\": [{\"regions\": [\"r1\", \"r2\", "
                 "\"r3\"], \"thickness\": %.17g, \"deviationdist\": %.17g, "
                 "\"deviationportion\": 0.2, \"angle\": 10}]}",
                 d * support_log_uniform(0.3, 1.5), 2 * d, d / 4);
        assert_int_equal(support_discretise(nof_plugin_entry(), m, sizing), 0);
        nof_mesh *before = nof_mesh_clone(m);
        nof_error err = {0};
        nof_stage *st = nof_stage_create(nof_plugin_entry(), c % 2 ? "{\"move_input\": true}" : NULL,
                                          sizing, m, &err);
        assert_non_null(st);
        const int rc = nof_plugin_entry()->run(h, st, m);
        if (rc == NOF_EINVAL && strstr(nof_stage_error(st), "share no interface")) {
            nof_stage_destroy(st); /* the random cells left no r1|r2 or r2|r3 face */
            nof_mesh_free(before);
            nof_mesh_free(m);
            continue;
        }
        if (rc)
            fail_msg("case %d: %s", c, nof_stage_error(st));
        matched += (long)nof_stage_figure(st, "matched");
        const int src = support_pair_marker(1, 2), tgt = support_pair_marker(2, 3);
        const double moved = fmax(support_face_distance(before, m, tgt), support_face_distance(m, before, tgt));
        if (!(moved <= d / 4))
            fail_msg("case %d: target moved %g > %g (%s)", c, moved, d / 4, sizing);
        assert_true(support_face_distance(m, before, src) < 1e-12);
        assert_true(support_face_distance(before, m, src) < 1e-12);
        assert_int_equal(support_pslg_conflicts(m), 0);
        assert_int_equal(support_grid_consistent(before, m), 0);
        const double ratio = support_max_neighbour_ratio(m);
        if (!(ratio <= 2 * (1 + nof_stage_figure(st, "balance_slack"))))
            fail_msg("case %d: neighbour ratio %g (%s)", c, ratio, sizing);
        for (nof_idx j = 0; j < m->nb; j++) {
            nof_boundary_sizing s;
            const int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
            h->sizing_boundary(st, m->bmarker[j], l, r, l != NOF_NONE ? l : r, &s);
            if (!(support_len(m, j) <= s.hglob * (1 + 1e-12)))
                fail_msg("case %d: edge %d longer than hglob (%g > %g)", c, (int)j, support_len(m, j),
                         s.hglob);
        }
        /* source points facing the target across the layer, and those with an exact
         * partner (the faces are flat: the partner is straight across) */
        long facing, partnered;
        count_partners(m, src, tgt, 1.01 * d, &facing, &partnered);
        total_facing += facing;
        total_partnered += partnered;
        nof_stage_destroy(st);
        nof_mesh_free(before);
        nof_mesh_free(m);
    }
    printf("%d random thin rows, %ld points matched; %ld of %ld facing source points have a "
           "partner straight across\n",
           cases, matched, total_partnered, total_facing);
    assert_true(matched > 0);
    assert_true(total_partnered >= 0.9 * total_facing);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_thin_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
