/* Unit tests of 2d-conforming: the result is a BMCDT (every triangle Delaunay, every
 * boundary edge Gabriel, checked by brute force with exact predicates) on thin layers,
 * small input angles, nested regions and randomised star-shaped polygons; sub-segments
 * keep their parent's marker and regions; the point budget stops cleanly with a report. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../2d-cdt/cdt2d_test_support.h"

const nof_plugin *nof_plugin_entry(void);

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void assert_bmcdt(nof_mesh *m, const char *params)
{
    char msg[1100], why[200];
    double unresolved = -1;
    int rc = cdt_test_run(nof_plugin_entry(), params, m, msg, sizeof msg, "unresolved", &unresolved);
    if (rc)
        fail_msg("run failed: %s", msg);
    assert_true(unresolved == 0);
    const char *v = cdt_test_violation(m, 1, 1, why, sizeof why);
    if (v)
        fail_msg("%s: %s", v, why);
}

/* Every boundary entity lies on an input segment of the same marker and regions. */
static void assert_subsegments(const nof_mesh *m, const nof_mesh *input)
{
    const nof_predicates *pr = nof_host_get()->pred;
    for (nof_idx j = 0; j < m->nb; j++) {
        const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
        int found = 0;
        for (nof_idx i = 0; i < input->nb && !found; i++) {
            const double *p = input->xyz + 2 * input->bverts[2 * i];
            const double *q = input->xyz + 2 * input->bverts[2 * i + 1];
            double tol = 1e-12 * (fabs(q[0] - p[0]) + fabs(q[1] - p[1]));
            double da = fabs(pr->orient2d(p, q, a)) / hypot(q[0] - p[0], q[1] - p[1]);
            double db = fabs(pr->orient2d(p, q, b)) / hypot(q[0] - p[0], q[1] - p[1]);
            /* same direction, on the line (up to the rounding of computed points) */
            double dir = (b[0] - a[0]) * (q[0] - p[0]) + (b[1] - a[1]) * (q[1] - p[1]);
            if (da <= tol && db <= tol && dir > 0 && m->bmarker[j] == input->bmarker[i] &&
                m->bregion[2 * j] == input->bregion[2 * i] &&
                m->bregion[2 * j + 1] == input->bregion[2 * i + 1])
                found = 1;
        }
        if (!found)
            fail_msg("entity %d is on no input segment with its marker and regions", (int)j);
    }
}

/* A 10 x 1 silicon block under a thin oxide of thickness d and a poly block; an input
 * point just below the interface starts a cascade of splits along the thin layer. */
static nof_mesh *thin_stack(double d)
{
    nof_mesh *m = nof_mesh_new(2);
    double p[] = {0, 0, 10, 0, 10, 1, 10, 1 + d, 10, 2, 0, 2, 0, 1 + d, 0, 1, 3.7, 1 - d / 2};
    for (int i = 0; i < 9; i++)
        assert_int_equal(nof_mesh_add_point(m, p + 2 * i, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL), 0);
    /* a, b, marker, left, right */
    static const int seg[][5] = {{0, 1, 1, 1, -1}, {1, 2, 2, 1, -1}, {2, 3, 3, 2, -1},
                                 {3, 4, 4, 3, -1}, {4, 5, 5, 3, -1}, {5, 6, 6, 3, -1},
                                 {6, 7, 7, 2, -1}, {7, 0, 8, 1, -1}, {7, 2, 9, 2, 1},
                                 {3, 6, 10, 2, 3}};
    for (int j = 0; j < 10; j++) {
        nof_idx v[2] = {seg[j][0], seg[j][1]};
        assert_int_equal(nof_mesh_add_boundary(m, v, seg[j][2], seg[j][3], seg[j][4], NOF_BF_GEOMETRY, NULL), 0);
    }
    return m;
}

static void test_thin_layer(void **state)
{
    (void)state;
    for (double d = 0.3; d > 1e-3; d /= 7) {
        nof_mesh *m = thin_stack(d), *input = nof_mesh_clone(m);
        assert_bmcdt(m, NULL);
        assert_subsegments(m, input);
        assert_true(fabs(cdt_test_area(m, 2) - 10 * d) < 1e-9);
        assert_true(m->np > 9); /* the point below the interface encroaches it */
        for (nof_idx v = 9; v < m->np; v++)
            assert_true(m->pflags[v] & NOF_PF_STEINER);
        nof_mesh_free(m);
        nof_mesh_free(input);
    }
}

/* Two segments from one corner at a small angle (a wedge), closed far away. */
static void test_small_angles(void **state)
{
    (void)state;
    double angles[] = {30, 10, 3, 1};
    for (int k = 0; k < 4; k++) {
        double a = angles[k] * M_PI / 180;
        nof_mesh *m = nof_mesh_new(2);
        double poly[] = {0, 0, 5, 0, 5 * cos(a), 5 * sin(a)};
        assert_true(cdt_test_polygon(m, 3, poly, 1, 1, NOF_NONE) >= 0);
        /* a second wedge sharing the corner on the other side */
        double p4[2] = {5 * cos(a), -5 * sin(a) * 0.5};
        assert_int_equal(nof_mesh_add_point(m, p4, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL), 0);
        nof_idx s1[2] = {0, 3}, s2[2] = {3, 1};
        assert_int_equal(nof_mesh_add_boundary(m, s1, 2, 2, NOF_NONE, 0, NULL), 0);
        assert_int_equal(nof_mesh_add_boundary(m, s2, 2, 2, NOF_NONE, 0, NULL), 0);
        m->bregion[1] = 2; /* the segment 0-1 now separates region 1 (left) and 2 (right) */
        nof_mesh *input = nof_mesh_clone(m);
        assert_bmcdt(m, NULL);
        assert_subsegments(m, input);
        nof_mesh_free(m);
        nof_mesh_free(input);
    }
}

/* Random star-shaped polygons (sharp spikes likely) nested in a box. */
static void test_random_stars(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 12; seed++) {
        rng_state = seed;
        nof_mesh *m = nof_mesh_new(2);
        double box[] = {-3, -3, 3, -3, 3, 3, -3, 3};
        int n = 5 + (int)(urand() * 14);
        double *star = malloc(sizeof *star * 2 * (size_t)n);
        for (int i = 0; i < n; i++) {
            double ang = 2 * M_PI * (i + 0.8 * urand()) / n, r = 0.3 + 2 * urand();
            star[2 * i] = r * cos(ang);
            star[2 * i + 1] = r * sin(ang);
        }
        assert_true(cdt_test_polygon(m, 4, box, 1, 1, NOF_NONE) >= 0);
        assert_true(cdt_test_polygon(m, n, star, 2, 2, 1) >= 0);
        nof_mesh *input = nof_mesh_clone(m);
        assert_bmcdt(m, NULL);
        assert_subsegments(m, input);
        double area = cdt_test_area(m, 1) + cdt_test_area(m, 2);
        assert_true(fabs(area - 36) < 1e-9);
        nof_mesh_free(m);
        nof_mesh_free(input);
        free(star);
    }
}

static void test_budget(void **state)
{
    (void)state;
    nof_mesh *m = thin_stack(0.01);
    char msg[1100];
    double unresolved = -1;
    assert_int_equal(cdt_test_run(nof_plugin_entry(), "{\"max_points\": 3}", m, msg, sizeof msg,
                                  "unresolved", &unresolved), 0);
    assert_true(unresolved > 0);
    assert_int_equal(m->np, 9 + 3);
    char why[200];
    assert_null(cdt_test_violation(m, 0, 0, why, sizeof why)); /* still a valid CDT */
    nof_mesh_free(m);
}

static void test_deterministic(void **state)
{
    (void)state;
    nof_mesh *a = thin_stack(0.02), *b = thin_stack(0.02);
    assert_bmcdt(a, NULL);
    assert_bmcdt(b, NULL);
    assert_int_equal(a->np, b->np);
    assert_int_equal(a->ne, b->ne);
    assert_memory_equal(a->xyz, b->xyz, sizeof(double) * 2 * (size_t)a->np);
    assert_memory_equal(a->elem, b->elem, sizeof(nof_idx) * 3 * (size_t)a->ne);
    nof_mesh_free(a);
    nof_mesh_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thin_layer),
        cmocka_unit_test(test_small_angles),
        cmocka_unit_test(test_random_stars),
        cmocka_unit_test(test_budget),
        cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
