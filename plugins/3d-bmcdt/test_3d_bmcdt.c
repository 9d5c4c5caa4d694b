/* Unit tests of 3d-bmcdt: two blocks side by side (an interface facet between them) are
 * tetrahedralised conformingly, then random points are inserted with the constrained
 * Delaunay kernel, which leaves equatorial spheres of the surface intruded; 3d-bmcdt must
 * give back a mesh that noffset's exact checker certifies as a valid, conforming BMCDT with
 * the regions' volumes, and must say what the input lacked. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <noffset/delaunay3d.h>

#include "check/check.h"
#include "host/host.h"
#include "mesh/mesh.h"

#include "../3d-deltri/deltri_recover.h"

const nof_plugin *nof_plugin_entry(void);

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* Block [0,a]x[0,1]x[0,1] (region 1) beside [a,1]x[0,1]x[0,1] (region 2); markers: 1 the
 * interface x = a, 2 the outer faces.  Quadrilaterals as two triangles of one facet. */
static nof_mesh *side_by_side(double a)
{
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, 1, "left", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_region(m, 2, "right", "Oxide"), 0);
    double xs[3] = {0, a, 1};
    nof_idx v[3][4];
    for (int i = 0; i < 3; i++)
        for (int c = 0; c < 4; c++) {
            double p[3] = {xs[i], c == 1 || c == 2, c >= 2};
            assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT,
                                                &v[i][c]), 0);
        }
    int32_t facet = 0;
    /* quads: the three x-planes, and per block its four sides */
    nof_idx quads[11][5];
    int nq = 0;
    for (int i = 0; i < 3; i++)
        memcpy(quads[nq++], (nof_idx[5]){v[i][0], v[i][1], v[i][2], v[i][3], i == 1 ? 1 : 2},
               sizeof quads[0]);
    for (int i = 0; i < 2; i++)
        for (int c = 0; c < 4; c++)
            memcpy(quads[nq++], (nof_idx[5]){v[i][c], v[i][(c + 1) % 4], v[i + 1][(c + 1) % 4],
                                            v[i + 1][c], 2}, sizeof quads[0]);
    for (int q = 0; q < nq; q++, facet++) {
        nof_idx t0[3] = {quads[q][0], quads[q][1], quads[q][2]};
        nof_idx t1[3] = {quads[q][0], quads[q][2], quads[q][3]};
        nof_idx j;
        assert_int_equal(nof_mesh_add_boundary(m, t0, (int32_t)quads[q][4], NOF_NONE, NOF_NONE,
                                               NOF_BF_GEOMETRY, &j), 0);
        m->bfacet[j] = facet;
        assert_int_equal(nof_mesh_add_boundary(m, t1, (int32_t)quads[q][4], NOF_NONE, NOF_NONE,
                                               NOF_BF_GEOMETRY, &j), 0);
        m->bfacet[j] = facet;
    }
    double s1[3] = {0.5 * a, 0.5, 0.5}, s2[3] = {0.5 * (1 + a), 0.5, 0.5};
    assert_int_equal(nof_mesh_add_seed(m, s1, 1), 0);
    assert_int_equal(nof_mesh_add_seed(m, s2, 2), 0);
    return m;
}

static nof_stage *stage(const nof_mesh *m, const char *params)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, NULL, m, &err);
    assert_non_null(st);
    return st;
}

/* The exact checker's verdict on m against the geometry g. */
static int check_bmcdt(const nof_mesh *m, const nof_mesh *g, double *vol1, double *vol2)
{
    nof_check_options o = {.geometry = g};
    nof_check_report r;
    nof_error err = {0};
    assert_int_equal(nof_check_mesh(m, &o, &r, &err), 0);
    int ok = r.valid && r.conforming && r.bmcdt;
    *vol1 = *vol2 = 0;
    for (nof_idx e = 0; e < m->ne; e++) {
        const double *p[4];
        for (int i = 0; i < 4; i++)
            p[i] = m->xyz + 3 * m->elem[4 * e + i];
        double u[3], v[3], w[3];
        for (int k = 0; k < 3; k++) {
            u[k] = p[1][k] - p[0][k];
            v[k] = p[2][k] - p[0][k];
            w[k] = p[3][k] - p[0][k];
        }
        double vol = fabs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                          u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
        *(m->eregion[e] == 1 ? vol1 : vol2) += vol;
    }
    nof_check_report_free(&r);
    return ok;
}

static void test_restores_bmcdt_after_cdk_insertions(void **state)
{
    (void)state;
    const nof_host *h = nof_host_get();
    for (uint64_t seed = 1; seed <= 4; seed++) {
        double a = 0.2 + 0.15 * (double)seed;
        nof_mesh *m = side_by_side(a);
        nof_mesh *g = nof_mesh_clone(m);
        assert_non_null(g);
        nof_stage *st = stage(m, NULL);
        nof3d_recover_options opt = {.maxsteiner = 100000, .box = 3, .use_hglob = 0};
        assert_int_equal(nof3d_recover_surface(h, st, m, &opt, NULL), 0);
        nof_stage_destroy(st);
        double v1, v2;
        assert_true(check_bmcdt(m, g, &v1, &v2));
        /* CDK insertions of random points: valid, but the surface's spheres get intruded */
        nof_dt3 *dt = h->dt3->create();
        assert_int_equal(h->dt3->from_mesh(dt, m), 0);
        rng_state = seed;
        for (int k = 0; k < 300; k++) {
            double x[3] = {0.01 + 0.98 * urand(), 0.01 + 0.98 * urand(), 0.01 + 0.98 * urand()};
            if (fabs(x[0] - a) < 1e-3)
                continue;
            assert_int_equal(h->dt3->cdk_insert(dt, x, NULL, 0, NULL), 0);
        }
        assert_int_equal(h->dt3->to_mesh(dt, m, -1), 0);
        h->dt3->destroy(dt);
        assert_false(check_bmcdt(m, g, &v1, &v2));
        nof_idx np = m->np;
        st = stage(m, NULL);
        assert_int_equal(nof_plugin_entry()->run(h, st, m), 0);
        assert_true(nof_stage_figure(st, "input_equatorial_violations") > 0);
        assert_true(nof_stage_figure(st, "points_added") >= 0);
        nof_stage_destroy(st);
        assert_true(m->np >= np);
        assert_true(check_bmcdt(m, g, &v1, &v2));
        assert_true(fabs(v1 - a) < 1e-12 && fabs(v2 - (1 - a)) < 1e-12);
        nof_mesh_free(g);
        nof_mesh_free(m);
    }
}

static void test_refuses_meshes_without_surface(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(3);
    nof_stage *st = stage(m, NULL);
    assert_int_not_equal(nof_plugin_entry()->run(nof_host_get(), st, m), 0);
    assert_non_null(strstr(nof_stage_error(st), "surface"));
    nof_stage_destroy(st);
    nof_mesh_free(m);
    m = nof_mesh_new(2);
    st = stage(m, NULL);
    assert_int_not_equal(nof_plugin_entry()->run(nof_host_get(), st, m), 0);
    nof_stage_destroy(st);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_restores_bmcdt_after_cdk_insertions),
        cmocka_unit_test(test_refuses_meshes_without_surface),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
