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

static uint64_t rng_state = 0x2d0b0a9d5eedULL;

static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static int below(int n) { return (int)(uniform() * n) % n; }

/* 10^[lo, hi] */
static double log_uniform(double lo, double hi) { return pow(10, lo + (hi - lo) * uniform()); }

static int pair_marker(int a, int b) /* a, b in 0..3, 0 = outside */
{
    return a < b ? 1 + 4 * a + b : 1 + 4 * b + a;
}

typedef struct layout {
    int nx, ny;
    double x[6], y[6];
    int cell[5][5]; /* region id 1..3 */
} layout;

static int cell_region(const layout *L, int i, int j)
{
    return i < 0 || j < 0 || i >= L->nx || j >= L->ny ? NOF_NONE : L->cell[i][j];
}

static nof_mesh *build(const layout *L)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_idx id[6][6];
    for (int i = 0; i <= L->nx; i++)
        for (int j = 0; j <= L->ny; j++)
            id[i][j] = NOF_NONE;
    /* edges between cells of different regions (or the outside) */
    for (int dir = 0; dir < 2; dir++)
        for (int i = 0; i <= L->nx; i++)
            for (int j = 0; j <= L->ny; j++) {
                /* dir 0: horizontal edge (i,j)-(i+1,j): below cell (i,j-1), above (i,j)
                 * dir 1: vertical edge (i,j)-(i,j+1): left cell (i-1,j), right (i,j) */
                if ((dir == 0 && i == L->nx) || (dir == 1 && j == L->ny))
                    continue;
                const int p = dir == 0 ? cell_region(L, i, j) : cell_region(L, i - 1, j);
                const int q = dir == 0 ? cell_region(L, i, j - 1) : cell_region(L, i, j);
                if (p == q)
                    continue;
                const int ia = i, ja = j, ib = dir == 0 ? i + 1 : i, jb = dir == 0 ? j : j + 1;
                nof_idx v[2];
                const int ij[2][2] = {{ia, ja}, {ib, jb}};
                for (int k = 0; k < 2; k++) {
                    nof_idx *slot = &id[ij[k][0]][ij[k][1]];
                    if (*slot == NOF_NONE) {
                        const double xy[2] = {L->x[ij[k][0]], L->y[ij[k][1]]};
                        assert_int_equal(nof_mesh_add_point(m, xy, NOF_LAYER_NONE, NOF_NONE,
                                                            NOF_PF_INPUT | NOF_PF_BOUNDARY, slot),
                                         0);
                    }
                    v[k] = *slot;
                }
                /* a -> b runs +x (dir 0: left side is above = p) or +y (dir 1: left side
                 * is x smaller = p) */
                assert_int_equal(nof_mesh_add_boundary(m, v, pair_marker(p == NOF_NONE ? 0 : p,
                                                                         q == NOF_NONE ? 0 : q),
                                                       p, q, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL),
                                 0);
            }
    char name[32];
    for (int r = 1; r <= 3; r++) {
        snprintf(name, sizeof name, "r%d", r);
        assert_int_equal(nof_mesh_add_region(m, r, name, r == 2 ? "Oxide" : "Silicon"), 0);
    }
    for (int a = 0; a <= 3; a++)
        for (int b = a + 1; b <= 3; b++) {
            snprintf(name, sizeof name, "b%d", pair_marker(a, b));
            assert_int_equal(nof_mesh_add_boundary_info(m, pair_marker(a, b), name,
                                                        a ? NOF_BK_INTERFACE : NOF_BK_ARTIFICIAL),
                             0);
        }
    return m;
}

static void random_layout(layout *L)
{
    L->nx = 1 + below(4);
    L->ny = 1 + below(4);
    L->x[0] = L->y[0] = 0;
    for (int i = 1; i <= L->nx; i++)
        L->x[i] = L->x[i - 1] + log_uniform(-3, 0);
    for (int j = 1; j <= L->ny; j++)
        L->y[j] = L->y[j - 1] + log_uniform(-3, 0);
    for (int i = 0; i < L->nx; i++)
        for (int j = 0; j < L->ny; j++)
            L->cell[i][j] = 1 + below(3);
}

static void random_sizing(char *buf, size_t cap)
{
    int n = snprintf(buf, cap, "{\"global\": {\"hglob\": %.17g}, \"interfaces\": [",
                     log_uniform(-2.5, 0));
    int first = 1;
    for (int a = 0; a <= 3; a++)
        for (int b = a + 1; b <= 3; b++)
            if (below(2))
                n += snprintf(buf + n, cap - (size_t)n, "%s{\"boundary\": \"b%d\", \"hglob\": %.17g}",
                              first ? "" : ", ", pair_marker(a, b), log_uniform(-3, 0)), first = 0;
    n += snprintf(buf + n, cap - (size_t)n, "], \"regions\": [{\"region\": \"r%d\", "
                                            "\"maxedgelength\": %.17g}]}",
                  1 + below(3), log_uniform(-2, 0));
}

static void test_random_layouts(void **state)
{
    (void)state;
    const int cases = getenv("NOF_TEST_QUICK") ? 40 : 300;
    const nof_host *h = nof_host_get();
    long edges = 0;
    for (int c = 0; c < cases; c++) {
        layout L;
        random_layout(&L);
        nof_mesh *m = build(&L);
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
