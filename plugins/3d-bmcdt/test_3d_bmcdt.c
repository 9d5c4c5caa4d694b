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

static void sort3(nof_idx *t)
{
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2 - i; j++)
            if (t[j] > t[j + 1]) {
                nof_idx x = t[j];
                t[j] = t[j + 1];
                t[j + 1] = x;
            }
}

/* The locked faces of m (sorted vertex triples, each once), for comparisons. */
static int cmp_triple(const void *x, const void *y)
{
    const nof_idx *a = x, *b = y;
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

static nof_idx *locked_faces(const nof_mesh *m, nof_idx *n)
{
    nof_idx *f = malloc((4 * (size_t)m->ne + 1) * 3 * sizeof *f), k = 0;
    assert_non_null(f);
    for (nof_idx e = 0; e < m->ne; e++)
        for (int j = 0; j < 4; j++) {
            if (!((m->elock[e] >> j) & 1u))
                continue;
            nof_idx *t = f + 3 * k++;
            for (int i = 0, q = 0; i < 4; i++)
                if (i != j)
                    t[q++] = m->elem[4 * e + i];
            sort3(t);
        }
    qsort(f, (size_t)k, 3 * sizeof *f, cmp_triple);
    nof_idx u = 0;
    for (nof_idx i = 0; i < k; i++)
        if (u == 0 || cmp_triple(f + 3 * i, f + 3 * (u - 1)))
            memmove(f + 3 * u++, f + 3 * i, 3 * sizeof *f);
    *n = u;
    return f;
}

/* Points of a slightly jittered lattice make slivers in masses (near-cospherical
 * octets).  With sliver_suppression the output must be a valid, conforming mesh with the
 * same locked faces, the regions' exact volumes, fewer slivers, and Delaunay up to the
 * deviations the check lists as sliver deviations: exactly those the stage reports, all
 * of them accepted with --allow sliver-deviations, none without. */
static void test_sliver_suppression(void **state)
{
    (void)state;
    const nof_host *h = nof_host_get();
    double a = 0.45;
    nof_mesh *base = side_by_side(a);
    nof_mesh *g = nof_mesh_clone(base);
    assert_non_null(g);
    rng_state = 7;
    for (int i = 1; i < 10; i++)
        for (int j = 1; j < 10; j++)
            for (int k = 1; k < 10; k++) {
                double x[3] = {0.1 * i + 1e-4 * (urand() - 0.5), 0.1 * j + 1e-4 * (urand() - 0.5),
                               0.1 * k + 1e-4 * (urand() - 0.5)};
                if (fabs(x[0] - a) < 0.02)
                    continue;
                assert_int_equal(nof_mesh_add_point(base, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL),
                                 0);
            }
    nof_mesh *plain = nof_mesh_clone(base), *m = nof_mesh_clone(base);
    assert_non_null(plain);
    assert_non_null(m);
    nof_stage *st = stage(plain, NULL);
    assert_int_equal(nof_plugin_entry()->run(h, st, plain), 0);
    nof_stage_destroy(st);
    st = stage(m, "{\"sliver_suppression\": true, \"sliver_min_dihedral\": 15}");
    assert_int_equal(nof_plugin_entry()->run(h, st, m), 0);
    double before = nof_stage_figure(st, "slivers_before"), after = nof_stage_figure(st, "slivers_after");
    double flips = nof_stage_figure(st, "sliver_flips");
    double dev = nof_stage_figure(st, "deviation_tetrahedra");
    double maxdev = nof_stage_figure(st, "max_deviation");
    nof_stage_destroy(st);
    assert_true(before > 0 && flips > 0 && after < before);
    assert_true(dev > 0 && maxdev > 0 && maxdev <= 0.045);
    /* the same points and surface: suppression only flips, never touches a locked face */
    assert_int_equal(m->np, plain->np);
    assert_int_equal(m->nb, plain->nb);
    nof_idx nl0, nl1;
    nof_idx *l0 = locked_faces(plain, &nl0), *l1 = locked_faces(m, &nl1);
    assert_int_equal(nl0, nl1);
    assert_true(nl0 > 0);
    assert_memory_equal(l0, l1, 3 * (size_t)nl0 * sizeof *l0);
    free(l0);
    free(l1);
    double v1, v2;
    assert_true(check_bmcdt(plain, g, &v1, &v2));
    assert_false(check_bmcdt(m, g, &v1, &v2)); /* strict: the deviations fail it */
    assert_true(fabs(v1 - a) < 1e-12 && fabs(v2 - (1 - a)) < 1e-12);
    nof_check_options o = {.geometry = g, .allow = NOF_CHECK_ALLOW_SLIVER_DEVIATIONS};
    nof_check_report r;
    nof_error err = {0};
    assert_int_equal(nof_check_mesh(m, &o, &r, &err), 0);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.conforming, 1);
    assert_int_equal(r.boundary_spheres, 1);
    assert_int_equal(r.sliver_elements, (int64_t)dev);
    assert_int_equal(r.delaunay_elements, r.sliver_elements);
    assert_int_equal(r.bmcdt, 1);
    nof_check_report_free(&r);
    nof_mesh_free(plain);
    nof_mesh_free(m);
    nof_mesh_free(base);
    nof_mesh_free(g);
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
        cmocka_unit_test(test_sliver_suppression),
        cmocka_unit_test(test_refuses_meshes_without_surface),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
