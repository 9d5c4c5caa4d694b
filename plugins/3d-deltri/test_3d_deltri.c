/* Unit tests of 3d-deltri: stacked boxes (an interface, a thin layer, random proportions)
 * come out as a BMCDT, checked by brute force with exact predicates: every tetrahedron's
 * circumsphere and every surface triangle's equatorial sphere hold no point, the regions
 * have their volumes and the interface its two regions; a point set gives its Delaunay
 * tetrahedralisation; the Steiner budget stops cleanly. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host/host.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

const nof_plugin *nof_plugin_entry(void);

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static nof_idx add_point(nof_mesh *m, double x, double y, double z)
{
    double p[3] = {x, y, z};
    nof_idx i;
    assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, &i), 0);
    return i;
}

/* A quadrilateral facet as two triangles, the way the reader hands facets over. */
static void add_quad(nof_mesh *m, nof_idx a, nof_idx b, nof_idx c, nof_idx d, int32_t marker)
{
    nof_idx t0[3] = {a, b, c}, t1[3] = {a, c, d};
    assert_int_equal(nof_mesh_add_boundary(m, t0, marker, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    assert_int_equal(nof_mesh_add_boundary(m, t1, marker, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
}

/* Box [0,w]x[0,d]x[0,h1] (region 1) under box [0,w]x[0,d]x[h1,h1+h2] (region 2):
 * markers 1 interface, 2 top, 3 bottom, 4 sides. */
static nof_mesh *stacked_boxes(double w, double d, double h1, double h2)
{
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    double z[3] = {0, h1, h1 + h2};
    nof_idx v[3][4];
    for (int k = 0; k < 3; k++) {
        v[k][0] = add_point(m, 0, 0, z[k]);
        v[k][1] = add_point(m, w, 0, z[k]);
        v[k][2] = add_point(m, w, d, z[k]);
        v[k][3] = add_point(m, 0, d, z[k]);
    }
    add_quad(m, v[0][0], v[0][1], v[0][2], v[0][3], 3);
    add_quad(m, v[1][0], v[1][1], v[1][2], v[1][3], 1);
    add_quad(m, v[2][0], v[2][1], v[2][2], v[2][3], 2);
    for (int k = 0; k < 2; k++)
        for (int s = 0; s < 4; s++)
            add_quad(m, v[k][s], v[k][(s + 1) % 4], v[k + 1][(s + 1) % 4], v[k + 1][s], 4);
    double s1[3] = {0.5 * w, 0.5 * d, 0.5 * h1}, s2[3] = {0.5 * w, 0.5 * d, h1 + 0.5 * h2};
    assert_int_equal(nof_mesh_add_seed(m, s1, 1), 0);
    assert_int_equal(nof_mesh_add_seed(m, s2, 2), 0);
    return m;
}

static int run(nof_mesh *m, const char *params, char *msg, size_t n)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, NULL, m, &err);
    assert_non_null(st);
    int rc = nof_plugin_entry()->run(nof_host_get(), st, m);
    snprintf(msg, n, "%s", nof_stage_error(st));
    nof_stage_destroy(st);
    return rc;
}

static double volume6(const nof_mesh *m, nof_idx t)
{
    const nof_idx *e = m->elem + 4 * t;
    const double *a = m->xyz + 3 * e[0], *b = m->xyz + 3 * e[1], *c = m->xyz + 3 * e[2],
                 *d = m->xyz + 3 * e[3];
    double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2], bx = b[0] - d[0],
           by = b[1] - d[1], bz = b[2] - d[2], cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
    return fabs(ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx));
}

/* Brute-force BMCDT check of the output of stacked_boxes. */
static void assert_bmcdt(const nof_mesh *m, double w, double d, double h1, double h2)
{
    const double *x = m->xyz;
    double vol[3] = {0, 0, 0};
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *e = m->elem + 4 * t;
        assert_true(nof_orient3d(x + 3 * e[0], x + 3 * e[1], x + 3 * e[2], x + 3 * e[3]) > 0);
        for (nof_idx p = 0; p < m->np; p++)
            if (nof_insphere(x + 3 * e[0], x + 3 * e[1], x + 3 * e[2], x + 3 * e[3], x + 3 * p) > 0)
                fail_msg("point %d inside the circumsphere of tetrahedron %d", (int)p, (int)t);
        assert_true(m->eregion[t] == 1 || m->eregion[t] == 2);
        vol[m->eregion[t]] += volume6(m, t) / 6;
    }
    assert_true(fabs(vol[1] - w * d * h1) <= 1e-12 * w * d * h1);
    assert_true(fabs(vol[2] - w * d * h2) <= 1e-12 * w * d * h2);
    for (nof_idx j = 0; j < m->nb; j++) {
        const nof_idx *b = m->bverts + 3 * j;
        for (nof_idx p = 0; p < m->np; p++)
            if (nof_in_equatorial(x + 3 * b[0], x + 3 * b[1], x + 3 * b[2], x + 3 * p) > 0)
                fail_msg("point %d inside the equatorial sphere of surface triangle %d", (int)p,
                         (int)j);
        int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
        if (m->bmarker[j] == 1)
            assert_true((l == 1 && r == 2) || (l == 2 && r == 1));
        else
            assert_true((l == NOF_NONE) != (r == NOF_NONE));
    }
    assert_int_equal(m->adj_valid, 1);
}

static void interface_and_thin_layer(void **state)
{
    (void)state;
    const double cases[][4] = {{1, 1, 1, 0.2}, {2, 1, 0.5, 0.1}, {1, 1, 1, 1}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double *c = cases[i];
        nof_mesh *m = stacked_boxes(c[0], c[1], c[2], c[3]);
        char msg[1024];
        if (run(m, NULL, msg, sizeof msg))
            fail_msg("case %zu: %s", i, msg);
        assert_bmcdt(m, c[0], c[1], c[2], c[3]);
        nof_mesh_free(m);
    }
}

/* Random proportions (ratios up to 8), each a BMCDT, and the same input twice gives the
 * same mesh. */
static void random_boxes(void **state)
{
    (void)state;
    rng_state = 2026;
    for (int i = 0; i < 12; i++) {
        double w = 0.5 + 1.5 * urand(), d = 0.5 + 1.5 * urand(), h1 = 0.25 + urand(),
               h2 = 0.25 + 0.75 * urand();
        nof_mesh *m = stacked_boxes(w, d, h1, h2), *again = stacked_boxes(w, d, h1, h2);
        char msg[1024];
        if (run(m, NULL, msg, sizeof msg) || run(again, NULL, msg, sizeof msg))
            fail_msg("box %d (%g %g %g %g): %s", i, w, d, h1, h2, msg);
        assert_bmcdt(m, w, d, h1, h2);
        assert_int_equal(m->ne, again->ne);
        assert_memory_equal(m->elem, again->elem, 4 * (size_t)m->ne * sizeof *m->elem);
        nof_mesh_free(m);
        nof_mesh_free(again);
    }
}

static void points_only(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(3);
    rng_state = 5;
    for (int i = 0; i < 500; i++)
        add_point(m, urand(), urand(), urand());
    char msg[1024];
    assert_int_equal(run(m, NULL, msg, sizeof msg), 0);
    assert_true(m->ne > 500);
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *e = m->elem + 4 * t;
        for (nof_idx p = 0; p < m->np; p++)
            assert_true(nof_insphere(m->xyz + 3 * e[0], m->xyz + 3 * e[1], m->xyz + 3 * e[2],
                                     m->xyz + 3 * e[3], m->xyz + 3 * p) <= 0);
    }
    nof_mesh_free(m);
}

static void budget(void **state)
{
    (void)state;
    nof_mesh *m = stacked_boxes(1, 1, 1, 0.05);
    char msg[1024];
    assert_int_equal(run(m, "{\"maxsteiner\": 10}", msg, sizeof msg), NOF_EALGO);
    assert_non_null(strstr(msg, "maxsteiner"));
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(interface_and_thin_layer),
        cmocka_unit_test(random_boxes),
        cmocka_unit_test(points_only),
        cmocka_unit_test(budget),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
