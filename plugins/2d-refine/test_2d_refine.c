/* Unit tests of 2d-refine: the criteria are met afterwards, the mesh stays a BMCDT, the
 * layers survive, the bounds stop cleanly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "../2d-bmcdt/bmcdt_test_support.h"

const nof_plugin *nof_plugin_entry(void);

static int refine(nof_mesh *m, const char *params, const char *sizing, const char *key, double *v)
{
    char msg[512];
    int rc = support_run(nof_plugin_entry(), params, sizing, m, msg, sizeof msg, v, key);
    if (rc)
        fprintf(stderr, "2d-refine: %s\n", msg);
    return rc;
}

static double longest_edge(const nof_mesh *m)
{
    double l = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        for (int f = 0; f < 3; f++) {
            const double *a = m->xyz + 2 * m->elem[3 * t + f], *b = m->xyz + 2 * m->elem[3 * t + (f + 1) % 3];
            l = fmax(l, hypot(b[0] - a[0], b[1] - a[1]));
        }
    return l;
}

/* Largest angle over triangles with at least one point that is no layer point. */
static double largest_isotropic_angle(const nof_mesh *m)
{
    double best = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 3 * t;
        if (m->layer[v[0]] != NOF_LAYER_NONE && m->layer[v[1]] != NOF_LAYER_NONE &&
            m->layer[v[2]] != NOF_LAYER_NONE)
            continue;
        for (int i = 0; i < 3; i++) {
            const double *p = m->xyz + 2 * v[i], *q = m->xyz + 2 * v[(i + 1) % 3], *r = m->xyz + 2 * v[(i + 2) % 3];
            double ux = q[0] - p[0], uy = q[1] - p[1], wx = r[0] - p[0], wy = r[1] - p[1];
            double c = (ux * wx + uy * wy) / (hypot(ux, uy) * hypot(wx, wy));
            best = fmax(best, acos(fmax(-1.0, fmin(1.0, c))) * 180 / M_PI);
        }
    }
    return best;
}

/* A coarse box (no layers) refined to maxedgelength 0.1 with maxangle 120. */
static void test_edge_length_and_angle(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(2, 0, 1.0, 1.0, 0.1, 1.0, 0.0, 1);
    const char *sizing = "{\"global\": {\"maxangle\": 120}, "
                         "\"regions\": [{\"region\": \"silicon\", \"maxedgelength\": 0.1}]}";
    double added = 0;
    assert_int_equal(refine(m, NULL, sizing, "points_added", &added), 0);
    assert_true(added > 50);
    assert_true(longest_edge(m) <= 0.1);
    assert_true(largest_isotropic_angle(m) <= 120 + 1e-9);
    int64_t negative = -1;
    assert_true(support_is_bmcdt(m, NULL, NULL, &negative));
    assert_int_equal(negative, 0);
    nof_mesh_free(m);
}

/* Anisotropic layers (first layer aspect 1e3) under a coarse core: the core is refined
 * to 100 degrees, the layers' front edges all survive. */
static void test_layers_survive(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(10, 12, 1.0, 1.0, 1e-4, 1.5, 0.0, 2);
    const char *sizing = "{\"global\": {\"maxangle\": 150}, "
                         "\"regions\": [{\"region\": \"silicon\", \"maxedgelength\": 0.12}]}";
    double obtuse = -1;
    assert_int_equal(refine(m, "{\"material_maxangle\": \"Silicon=100\"}", sizing,
                            "unrefined_obtuse_triangles", &obtuse), 0);
    assert_true(obtuse == 0);
    assert_true(largest_isotropic_angle(m) <= 100 + 1e-9);
    assert_true(longest_edge(m) <= 0.12);
    /* Voronoi centres of the core next to the last front may split it, and a split
     * travels down the whole stack (point propagation): a few columns, never the layers */
    nof_idx per_layer[13] = {0};
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bflags[j] & NOF_BF_FRONT)
            per_layer[m->layer[m->bverts[2 * j]]]++;
    for (int k = 1; k <= 12; k++)
        assert_true(per_layer[k] >= 10 && per_layer[k] <= 14);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

/* Largest angle over the anisotropic layer triangles (three layer points, longest edge
 * over 4 times the shortest: 2d-refine's default layer_anisotropy). */
static double largest_layer_angle(const nof_mesh *m)
{
    double best = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 3 * t;
        if (m->layer[v[0]] == NOF_LAYER_NONE || m->layer[v[1]] == NOF_LAYER_NONE ||
            m->layer[v[2]] == NOF_LAYER_NONE)
            continue;
        double l[3], a = 0;
        for (int i = 0; i < 3; i++) {
            const double *p = m->xyz + 2 * v[(i + 1) % 3], *q = m->xyz + 2 * v[(i + 2) % 3];
            l[i] = hypot(q[0] - p[0], q[1] - p[1]);
        }
        if (fmax(l[0], fmax(l[1], l[2])) <= 4 * fmin(l[0], fmin(l[1], l[2])))
            continue;
        for (int i = 0; i < 3; i++) {
            const double b = l[(i + 1) % 3], c = l[(i + 2) % 3];
            a = fmax(a, acos(fmax(-1.0, fmin(1.0, (b * b + c * c - l[i] * l[i]) / (2 * b * c)))));
        }
        best = fmax(best, a * 180 / M_PI);
    }
    return best;
}

/* support_layered_box with layer k pulled towards x = 1/2 by the factor 1 - c k: the
 * layers fan like those on the inside of a bend, their quads are trapezoids whose legs
 * lean more the farther they are from the middle. */
static nof_mesh *fanned_box(int nx, int K, double h, double c)
{
    nof_mesh *m = support_layered_box(nx, K, 1.0, 0.4, h, 1.0, 0.0, 7);
    for (nof_idx i = 0; i < m->np; i++)
        if (m->layer[i] > 0)
            m->xyz[2 * i] = 0.5 + (m->xyz[2 * i] - 0.5) * (1 - c * m->layer[i]);
    return m;
}

/* Strongly fanned anisotropic layers (aspect 10, the outer legs leaning up to 63 degrees;
 * a mild fan is already fixed by 2d-bmcdt's leaning split columns): held to the global
 * maxangle their trapezoids keep angles above 105 degrees; with layer_maxangle Silicon=100 none is left above it and the
 * mesh stays a BMCDT.  The report has the first layer's aspect ratio and the front edges
 * kept. */
static void test_layer_maxangle(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"maxangle\": 150}}";
    nof_mesh *m = fanned_box(8, 4, 0.0125, 0.05);
    assert_int_equal(refine(m, "{\"material_maxangle\": \"Silicon=100\"}", sizing, NULL, NULL), 0);
    assert_true(largest_layer_angle(m) > 105);
    nof_mesh_free(m);

    m = fanned_box(8, 4, 0.0125, 0.05);
    double left = -1, aspect = 0, kept = 0;
    assert_int_equal(refine(m, "{\"material_maxangle\": \"Silicon=100\", "
                               "\"layer_maxangle\": \"Silicon=100\"}",
                            sizing, "unrefined_obtuse_triangles", &left), 0);
    assert_true(left == 0);
    assert_true(largest_layer_angle(m) <= 100 + 1e-9);
    assert_true(largest_isotropic_angle(m) <= 100 + 1e-9);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);

    m = support_layered_box(8, 5, 1.0, 0.4, 0.0125, 1.2, 0.0, 7);
    assert_int_equal(refine(m, NULL, sizing, "first_layer_aspect_median.silicon", &aspect), 0);
    assert_true(aspect > 9 && aspect < 11); /* 0.125 / 0.0125 */
    nof_mesh_free(m);
    m = support_layered_box(8, 5, 1.0, 0.4, 0.0125, 1.2, 0.0, 7);
    assert_int_equal(refine(m, NULL, sizing, "front_edges_kept_fraction", &kept), 0);
    assert_true(kept > 0.5 && kept <= 1);
    nof_mesh_free(m);
}

/* maxangle 90 in silicon, layers included, decided exactly (no point strictly inside the
 * diametral circle of its triangle's longest edge).  Where the Voronoi refinement gets
 * there (axis-aligned boxes with one interior point that makes obtuse triangles: at 100
 * degrees some survive) the independent checker counts no obtuse triangle; where it does
 * not (it need not terminate below 120 degrees) it stops at the iteration bound and
 * reports every obtuse triangle left as unrefined. */
static void test_no_obtuse_at_90(void **state)
{
    (void)state;
    const char *at90 = "{\"material_maxangle\": \"Silicon=90\", \"layer_maxangle\": \"Silicon=90\"}";
    const char *sizing = "{\"global\": {\"maxangle\": 150}}";
    const struct { int nx, K; double H, h, x, y; } box[] = {
        {4, 0, 1.0, 0.1, 0.3, 0.3}, {4, 2, 1.0, 0.125, 0.37, 0.61}, {2, 0, 1.0, 0.1, 0.5, 0.25},
    };
    for (size_t i = 0; i < sizeof box / sizeof *box; i++)
        for (int cap = 0; cap < 2; cap++) {
            nof_mesh *m = support_layered_box(box[i].nx, box[i].K, 1.0, box[i].H, box[i].h, 1.0,
                                              0.0, 11);
            double x[2] = {box[i].x, box[i].y};
            nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL);
            int64_t obtuse = -1;
            double left = -1;
            assert_int_equal(refine(m, cap ? at90 : "{\"material_maxangle\": \"Silicon=100\"}",
                                    sizing, "unrefined_obtuse_triangles", &left), 0);
            assert_true(left == 0);
            assert_true(support_is_bmcdt(m, &obtuse, NULL, NULL));
            if (cap)
                assert_int_equal(obtuse, 0);
            else if (i == 0)
                assert_true(obtuse > 0); /* the box needs 90 degrees */
            nof_mesh_free(m);
        }
    nof_mesh *m = support_layered_box(4, 3, 1.0, 0.6, 0.05, 1.5, 0.0, 11);
    double x[2] = {0.37, 0.5}, left = -1, stopped = 0;
    nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL);
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), "{\"material_maxangle\": \"Silicon=90\", "
                                     "\"layer_maxangle\": \"Silicon=90\", \"max_iterations\": 300}",
                                     sizing, m, &err);
    assert_non_null(st);
    assert_int_equal(nof_plugin_entry()->run(nof_host_get(), st, m), 0);
    left = nof_stage_figure(st, "unrefined_obtuse_triangles");
    stopped = nof_stage_figure(st, "stopped_by_iteration_bound");
    nof_stage_destroy(st);
    int64_t obtuse = -1;
    assert_true(support_is_bmcdt(m, &obtuse, NULL, NULL));
    assert_true(stopped == 1);
    assert_true(obtuse > 0 && left == (double)obtuse);
    nof_mesh_free(m);
}

/* A wheel: one centre joined to 40 rim points has 40 edges; max_degree brings it down. */
static void test_degree(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "disc", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "rim", NOF_BK_CONTACT);
    const int n = 40;
    for (int i = 0; i < n; i++) {
        double x[2] = {cos(2 * M_PI * i / n), sin(2 * M_PI * i / n)};
        nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL);
    }
    double c[2] = {0.01, 0.0};
    nof_mesh_add_point(m, c, NOF_LAYER_NONE, NOF_NONE, 0, NULL);
    for (int i = 0; i < n; i++) {
        nof_idx v[2] = {i, (i + 1) % n};
        nof_mesh_add_boundary(m, v, 1, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    }
    nof_mesh_add_seed(m, c, 1);
    double left = -1;
    assert_int_equal(refine(m, NULL, "{\"global\": {\"maxangle\": 179}}",
                            "unrefined_high_degree_nodes", &left), 0);
    assert_true(left == 0);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

/* maxangle below 120 with a tiny iteration bound: a warning, a clean stop, a BMCDT. */
static void test_iteration_bound(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(3, 0, 1.0, 1.0, 0.1, 1.0, 0.0, 3);
    double stopped = 0;
    assert_int_equal(refine(m, "{\"max_iterations\": 5}", "{\"global\": {\"maxangle\": 70}}",
                            "stopped_by_iteration_bound", &stopped), 0);
    assert_true(stopped == 1);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

static void test_point_budget(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(2, 0, 1.0, 1.0, 0.1, 1.0, 0.0, 4);
    double stopped = 0;
    char params[64];
    snprintf(params, sizeof params, "{\"max_points\": %d}", (int)m->np + 20);
    assert_int_equal(refine(m, params, "{\"global\": {\"maxedgelength\": 0.01}}",
                            "stopped_by_budget", &stopped), 0);
    assert_true(stopped == 1);
    assert_true(m->np < 200);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

static void test_bad_material_spec(void **state)
{
    (void)state;
    const char *bad[] = {"Silicon", "Silicon=", "Silicon=30", "=90", "Silicon=90,Oxide"};
    const char *param[] = {"material_maxangle", "layer_maxangle"};
    for (size_t i = 0; i < 2 * sizeof bad / sizeof *bad; i++) {
        nof_mesh *m = support_layered_box(2, 0, 1.0, 1.0, 0.1, 1.0, 0.0, 5);
        char params[128], msg[512];
        snprintf(params, sizeof params, "{\"%s\": \"%s\"}", param[i % 2], bad[i / 2]);
        int rc = support_run(nof_plugin_entry(), params, NULL, m, msg, sizeof msg, NULL, NULL);
        assert_int_equal(rc, NOF_EINVAL);
        assert_non_null(strstr(msg, param[i % 2]));
        nof_mesh_free(m);
    }
}

/* Random interior points and fronts: refined to 110 degrees, still a BMCDT. */
static void test_random(void **state)
{
    (void)state;
    int quick = getenv("NOF_TEST_QUICK") != NULL;
    for (unsigned seed = 1; seed <= (quick ? 3u : 15u); seed++) {
        unsigned s = seed;
        nof_mesh *m = support_layered_box(6, 6, 1.0, 1.0, 1e-3, 1.4, 0.2, seed);
        for (int i = 0; i < 30; i++) {
            double x[2] = {0.05 + 0.9 * support_rand(&s), 0.3 + 0.65 * support_rand(&s)};
            nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL);
        }
        double obtuse = -1;
        assert_int_equal(refine(m, "{\"material_maxangle\": \"Silicon=110\"}",
                                "{\"global\": {\"maxedgelength\": 0.2}}",
                                "unrefined_obtuse_triangles", &obtuse), 0);
        assert_true(obtuse == 0);
        assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
        nof_mesh_free(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_length_and_angle), cmocka_unit_test(test_layers_survive),
        cmocka_unit_test(test_degree),                cmocka_unit_test(test_iteration_bound),
        cmocka_unit_test(test_point_budget),          cmocka_unit_test(test_bad_material_spec),
        cmocka_unit_test(test_random),                cmocka_unit_test(test_layer_maxangle),
        cmocka_unit_test(test_no_obtuse_at_90),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
