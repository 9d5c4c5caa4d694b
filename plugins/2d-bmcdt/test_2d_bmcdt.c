/* Unit tests of 2d-bmcdt: layered meshes of high aspect ratio become BMCDTs, with the
 * layers kept where they already are Delaunay and point propagation counted. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "bmcdt_test_support.h"

const nof_plugin *nof_plugin_entry(void);

static double figure(nof_mesh *m, const char *key, int *rc)
{
    double v = NAN;
    char msg[512];
    *rc = support_run(nof_plugin_entry(), NULL, NULL, m, msg, sizeof msg, &v, key);
    if (*rc)
        fprintf(stderr, "2d-bmcdt failed: %s\n", msg);
    return v;
}

/* Rectangular layers are cocircular quads: already Delaunay, nothing to split, for
 * aspect ratios 1e2 .. 1e4 of the first layer. */
static void test_rectangular_layers_untouched(void **state)
{
    (void)state;
    const double hs[] = {1e-3, 1e-4, 1e-5};
    for (int c = 0; c < 3; c++) {
        nof_mesh *m = support_layered_box(10, 12, 1.0, 1.0, hs[c], 1.5, 0.0, 1);
        assert_non_null(m);
        const nof_idx np = m->np;
        int rc;
        double added = figure(m, "points_added", &rc);
        assert_int_equal(rc, 0);
        assert_true(added == 0);
        assert_int_equal(m->np, np);
        assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
        /* every front edge survived as a locked, unmarked entity */
        nof_idx fronts = 0;
        for (nof_idx j = 0; j < m->nb; j++)
            fronts += (m->bflags[j] & NOF_BF_FRONT) && m->bmarker[j] == NOF_NONE;
        assert_int_equal(fronts, 12 * 10);
        nof_mesh_free(m);
    }
}

/* Jittered layers: trapezoids that are not Delaunay; the splits must yield a BMCDT and
 * keep the split front edges as front edges. */
static void test_jittered_layers_become_bmcdt(void **state)
{
    (void)state;
    for (unsigned seed = 1; seed <= 12; seed++) {
        const double h = seed % 3 == 0 ? 1e-4 : seed % 3 == 1 ? 1e-3 : 1e-2;
        nof_mesh *m = support_layered_box(8 + (int)seed % 5, 10, 1.0, 1.0, h, 1.4, 0.3, seed);
        assert_non_null(m);
        int rc;
        double added = figure(m, "points_added", &rc);
        assert_int_equal(rc, 0);
        assert_true(added >= 0);
        int64_t negative = -1;
        assert_true(support_is_bmcdt(m, NULL, NULL, &negative));
        assert_int_equal(negative, 0);
        for (nof_idx v = 0; v < m->np; v++)
            if (m->pflags[v] & NOF_PF_STEINER)
                assert_true(m->pflags[v] & NOF_PF_BOUNDARY); /* only locked edges split */
        nof_mesh_free(m);
    }
}

/* Fig. 3.10: two anisotropic stacks that meet with non-matching columns in a thin layer
 * propagate points through the layers; the result is still a BMCDT and the report says how
 * many layers were disturbed. */
static void test_point_propagation_counted(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(6, 8, 1.0, 0.06, 1e-3, 1.3, 0.0, 3);
    assert_non_null(m);
    /* an opposing front just above the last layer, with columns shifted by a third */
    nof_idx below = 8 * 7, base = m->np;
    double ytop = m->xyz[2 * (below + 1) + 1] + 2e-4;
    for (int i = 0; i < 6; i++) {
        double x[2] = {(i + 1.0 / 3) / 6.0, ytop};
        nof_mesh_add_point(m, x, 1, NOF_NONE, NOF_PF_FRONT, NULL);
    }
    for (int i = 0; i + 1 < 6; i++) {
        nof_idx v[2] = {base + i + 1, base + i};
        nof_mesh_add_boundary(m, v, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
    }
    int rc;
    double layers = figure(m, "layers_disturbed", &rc);
    assert_int_equal(rc, 0);
    assert_true(layers >= 1);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

/* A 15 degree wedge with dense points on one flank: the concentric shells stop the
 * ping-pong of splits between the flanks. */
static void test_small_angle_terminates(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "wedge", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "flank", NOF_BK_INTERFACE);
    const double ang = 15.0 * M_PI / 180;
    const double p0[2] = {0, 0}, p1[2] = {1, 0}, p2[2] = {cos(ang), sin(ang)};
    nof_mesh_add_point(m, p0, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL);
    nof_mesh_add_point(m, p1, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL);
    nof_mesh_add_point(m, p2, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL);
    nof_idx prev = 0;
    for (int i = 1; i <= 20; i++) { /* the lower flank cut geometrically towards the apex */
        double x[2] = {pow(0.7, 20 - i), 0};
        nof_idx v;
        if (i == 20) {
            v = 1;
        } else {
            nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_BOUNDARY, &v);
        }
        nof_idx s[2] = {prev, v};
        nof_mesh_add_boundary(m, s, 1, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
        prev = v;
    }
    nof_idx s1[2] = {1, 2}, s2[2] = {2, 0};
    nof_mesh_add_boundary(m, s1, 1, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    nof_mesh_add_boundary(m, s2, 1, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    double seed[2] = {0.8, 0.05};
    nof_mesh_add_seed(m, seed, 1);
    int rc;
    double added = figure(m, "points_added", &rc);
    assert_int_equal(rc, 0);
    assert_true(added > 0 && added < 2000);
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    nof_mesh_free(m);
}

/* Random points in a box with random disjoint horizontal front pieces. */
static void test_random_fronts(void **state)
{
    (void)state;
    for (unsigned seed = 100; seed < 130; seed++) {
        unsigned s = seed;
        nof_mesh *m = support_layered_box(4, 0, 1.0, 1.0, 0.1, 1.0, 0.0, seed);
        for (int i = 0; i < 40; i++) {
            double y = 0.05 + 0.9 * support_rand(&s), x0 = 0.05 + 0.8 * support_rand(&s);
            double len = 0.02 + 0.1 * support_rand(&s);
            double a[2] = {x0, y}, b[2] = {fmin(x0 + len, 0.95), y + 0.002 * support_rand(&s)};
            nof_idx va, vb;
            nof_mesh_add_point(m, a, 2, NOF_NONE, NOF_PF_FRONT, &va);
            nof_mesh_add_point(m, b, 2, NOF_NONE, NOF_PF_FRONT, &vb);
            int crosses = 0; /* keep the pieces apart (they are fronts of one mesh) */
            for (nof_idx j = 0; j < m->nb && !crosses; j++) {
                if (!(m->bflags[j] & NOF_BF_FRONT))
                    continue;
                const double *c = m->xyz + 2 * m->bverts[2 * j], *d = m->xyz + 2 * m->bverts[2 * j + 1];
                crosses = !(fmax(c[0], d[0]) < a[0] - 0.01 || fmin(c[0], d[0]) > b[0] + 0.01 ||
                            fmax(c[1], d[1]) < fmin(a[1], b[1]) - 0.01 ||
                            fmin(c[1], d[1]) > fmax(a[1], b[1]) + 0.01);
            }
            if (!crosses) {
                nof_idx v[2] = {va, vb};
                nof_mesh_add_boundary(m, v, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
            }
        }
        int rc;
        figure(m, "points_added", &rc);
        assert_int_equal(rc, 0);
        assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
        nof_mesh_free(m);
    }
}

/* Layers as 2D-Noffset grows them with leg_tilt: straight fronts turned off the axes, each
 * bent against the previous one by a quarter of its thickness (radians; the last one
 * straight), legs leaning by
 * half the layer's aspect angle, so that every layer quadrilateral is split by its Delaunay
 * diagonal into two acute triangles.  An opposing front just above the last layer forces
 * splits that travel down the stack (Fig. 3.10).  Perpendicular projections would leave 90
 * degrees plus the bend at every split column; splits that lean like the neighbouring
 * legs keep the stack free of obtuse triangles. */
static void test_split_columns_lean_like_the_legs(void **state)
{
    (void)state;
    const int nx = 7, K = 9;
    const double W = 1.0, h0 = 1e-3, f = 1.5, w = W / nx, turn = 0.3;
    const double u[2] = {cos(turn), sin(turn)}, n[2] = {-sin(turn), cos(turn)};
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "silicon", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "interface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "sides", NOF_BK_ARTIFICIAL);
    nof_mesh_add_boundary_info(m, 3, "top", NOF_BK_CONTACT);
    const int cols = nx + 1;
    double y = 0, h = h0, lean = 0, bent = 0;
    for (int k = 0; k <= K; k++) {
        for (int i = 0; i <= nx; i++) {
            const double s = W * i / nx - W / 2 + lean, a = y + bent * (W * i / nx - W / 2);
            const double x[2] = {s * u[0] + a * n[0], s * u[1] + a * n[1]};
            nof_mesh_add_point(m, x, k, k ? (k - 1) * cols + i : NOF_NONE,
                               k ? NOF_PF_FRONT : NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
        }
        y += h;
        lean += h * tan(0.5 * atan(h / w));
        bent = k + 1 == K ? 0 : (k % 2 ? 0.25 : -0.25) * h; /* the last front straight */
        h *= f;
    }
    const double ylast = y - h / f, H = y + 0.5;
    const nof_idx top0 = m->np;
    for (int i = 0; i <= nx; i++) {
        const double s = W * i / nx - W / 2 + lean;
        const double x[2] = {s * u[0] + H * n[0], s * u[1] + H * n[1]};
        nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
    }
    support_stack_entities(m, nx, K, top0);
    /* the opposing front, 1/20 of the last layer above it, columns shifted by a third */
    const double yo = ylast + 0.05 * h / f;
    const nof_idx base = m->np;
    for (int i = 0; i + 1 < nx; i++) {
        const double s = W * (i + 1.0 / 3) / nx - W / 2 + lean;
        const double x[2] = {s * u[0] + yo * n[0], s * u[1] + yo * n[1]};
        nof_mesh_add_point(m, x, 1, NOF_NONE, NOF_PF_FRONT, NULL);
    }
    for (int i = 0; i + 2 < nx; i++) {
        nof_idx v[2] = {base + i + 1, base + i};
        nof_mesh_add_boundary(m, v, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
    }
    const double seed[2] = {(H - 0.1) * n[0], (H - 0.1) * n[1]};
    nof_mesh_add_seed(m, seed, 1);
    int rc;
    const double added = figure(m, "points_added", &rc);
    assert_int_equal(rc, 0);
    assert_true(added >= 2 * K); /* the splits went down the stack */
    assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
    /* obtuse triangles among the stack's points below its last layer (where two splits by
     * the opposing front's points can fan to one point of the layer below) */
    const nof_predicates *pr = nof_host_get()->pred;
    int64_t stack = 0, obtuse = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 3 * t;
        int in_stack = 1, below_last = 0;
        for (int i = 0; i < 3; i++) {
            const double *x = m->xyz + 2 * v[i];
            in_stack &= m->layer[v[i]] != NOF_LAYER_NONE && x[0] * n[0] + x[1] * n[1] < ylast + 1e-9;
            below_last |= m->layer[v[i]] < K - 1;
        }
        if (!in_stack || !below_last)
            continue;
        stack++;
        for (int i = 0; i < 3; i++)
            obtuse += pr->in_diametral(2, m->xyz + 2 * v[(i + 1) % 3], m->xyz + 2 * v[(i + 2) % 3],
                                       m->xyz + 2 * v[i]) > 0;
    }
    assert_true(stack >= 2 * nx * (K - 1));
    assert_int_equal(obtuse, 0);
    nof_mesh_free(m);
}

static void test_budget_fails_cleanly(void **state)
{
    (void)state;
    nof_mesh *m = support_layered_box(9, 10, 1.0, 1.0, 1e-3, 1.4, 0.3, 5);
    char msg[512];
    char params[64];
    snprintf(params, sizeof params, "{\"max_points\": %d}", (int)m->np + 1);
    int rc = support_run(nof_plugin_entry(), params, NULL, m, msg, sizeof msg, NULL, NULL);
    assert_int_equal(rc, NOF_EALGO);
    assert_non_null(strstr(msg, "budget"));
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rectangular_layers_untouched),
        cmocka_unit_test(test_jittered_layers_become_bmcdt),
        cmocka_unit_test(test_point_propagation_counted),
        cmocka_unit_test(test_small_angle_terminates),
        cmocka_unit_test(test_random_fronts),
        cmocka_unit_test(test_split_columns_lean_like_the_legs),
        cmocka_unit_test(test_budget_fails_cleanly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
