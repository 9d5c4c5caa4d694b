/* Unit tests of 2d-triangulation: the reflex-cutting triangulator and the kernel's
 * constrained Delaunay path on random polygons with holes, collinear runs and invalid loops, and the plugin on PSLGs (nested regions, a region touching
 * itself, layer cells from 2d-noffset with and without keep_quads). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../2d-noffset/noffset2d_geom.h"
#include "../2d-noffset/noffset2d_testutil.h"
#include "delaunay2d/delaunay2d.h"
#include "predicates/predicates.h"
#include "triangulation2d_polygon.h"

const nof_plugin *nof_plugin_entry(void);

static const nof_predicates *P(void) { return &nof_predicates_table; }

static double urand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffffff) / (double)0x1000000;
}

static double loop_area(const double *xy, const nof_idx *v, int n)
{
    double a = 0;
    for (int i = 0; i < n; i++) {
        const double *p = &xy[2 * v[i]], *q = &xy[2 * v[(i + 1) % n]];
        a += p[0] * q[1] - p[1] * q[0];
    }
    return 0.5 * a;
}

/* every triangle counter-clockwise, no two overlapping, the right count and area */
static void check_triangulation(const double *xy, const triangulation2d_out *out, int nvert, int nholes,
                                double area)
{
    assert_int_equal(out->ntri, nvert + 2 * nholes - 2);
    double s = 0;
    for (int t = 0; t < out->ntri; t++) {
        const nof_idx *v = &out->tri[3 * t];
        const double *x[3] = {&xy[2 * v[0]], &xy[2 * v[1]], &xy[2 * v[2]]};
        assert_true(P()->orient2d(x[0], x[1], x[2]) > 0);
        s += 0.5 * ((x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) -
                    (x[1][1] - x[0][1]) * (x[2][0] - x[0][0]));
        for (int u = 0; u < t; u++) {
            const nof_idx *w = &out->tri[3 * u];
            const double *y[3] = {&xy[2 * w[0]], &xy[2 * w[1]], &xy[2 * w[2]]};
            assert_false(noffset2d_tri_tri_conflict(P(), x, v, y, w));
        }
    }
    assert_true(fabs(s - area) <= 1e-9 * fabs(area));
}

/* random star-shaped polygons with up to four square holes, cut (kernel NULL, 3 ... 42
 * vertices) or, with the kernel and 64 ... 363 vertices, as a constrained Delaunay
 * triangulation */
static void random_polygons_with_holes(const nof_dt2_api *kernel)
{
    unsigned seed = kernel ? 7 : 99;
    int cases = getenv("NOF_TEST_QUICK") ? 40 : 300;
    for (int k = 0; k < cases; k++) {
        double xy[2 * 400];
        nof_idx ids[400];
        int32_t off[8];
        int n = kernel ? TRIANGULATION2D_CDT_MIN + (int)(urand(&seed) * 300)
                       : 3 + (int)(urand(&seed) * 40), np = 0;
        off[0] = 0;
        /* outer: star-shaped around the origin (angular gaps below pi), radii in [0.5, 1] */
        double rmin = 1;
        for (int i = 0; i < n; i++) {
            double a = 2 * M_PI * (i + 0.3 + 0.4 * urand(&seed)) / n;
            double r = urand(&seed) < 0.2 ? 1 : 0.5 + 0.5 * urand(&seed);
            xy[2 * np] = r * cos(a);
            xy[2 * np + 1] = r * sin(a);
            ids[np] = np;
            np++;
        }
        for (int i = 0; i < n; i++) {
            double o[2] = {0, 0};
            double d = noffset2d_point_seg_dist(o, &xy[2 * i], &xy[2 * ((i + 1) % n)]);
            if (d < rmin)
                rmin = d;
        }
        off[1] = np;
        double area = loop_area(xy, ids, n);
        /* up to four clockwise square holes in the quadrants of the inner disc */
        int nh = (int)(urand(&seed) * 5);
        double c = 0.3 * rmin, half = 0.2 * rmin;
        for (int h = 0; h < nh; h++) {
            double cx = (h & 1 ? c : -c), cy = (h & 2 ? c : -c);
            double sq[4][2] = {{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}; /* clockwise */
            int first = np;
            for (int i = 0; i < 4; i++) {
                xy[2 * np] = cx + half * sq[i][0];
                xy[2 * np + 1] = cy + half * sq[i][1];
                ids[np] = np;
                np++;
            }
            area += loop_area(xy, ids + first, 4);
            off[2 + h] = np;
        }
        triangulation2d_out out = {0};
        assert_int_equal(triangulation2d_domain(P(), kernel, xy, ids, off, 1 + nh, &out), 0);
        check_triangulation(xy, &out, np, nh, area);
        free(out.tri);
    }
}

static void test_random_polygons_with_holes(void **state)
{
    (void)state;
    random_polygons_with_holes(NULL);
}

static void test_random_polygons_with_holes_by_the_kernel(void **state)
{
    (void)state;
    random_polygons_with_holes(&nof_dt2_table);
}

/* loops that bound no domain are refused by the kernel path: two crossing squares, a
 * clockwise outer loop, and a loop vertex twice at one place */
static void test_kernel_path_refuses_invalid_loops(void **state)
{
    (void)state;
    enum { N = 40 }; /* points per side: 4 N >= TRIANGULATION2D_CDT_MIN */
    double xy[2 * 8 * N];
    nof_idx ids[8 * N];
    int np = 0;
    for (int sq = 0; sq < 2; sq++) {
        const double o = sq ? 0.5 : 0.0; /* the second square overlaps the first */
        const double c[4][2] = {{o, o}, {o + 1, o}, {o + 1, o + 1}, {o, o + 1}};
        for (int e = 0; e < 4; e++)
            for (int i = 0; i < N; i++) {
                double t = (double)i / N;
                xy[2 * np] = c[e][0] + t * (c[(e + 1) % 4][0] - c[e][0]);
                xy[2 * np + 1] = c[e][1] + t * (c[(e + 1) % 4][1] - c[e][1]);
                ids[np] = np;
                np++;
            }
    }
    const nof_dt2_api *k = &nof_dt2_table;
    int32_t crossing[3] = {0, 4 * N, 8 * N};
    triangulation2d_out out = {0};
    assert_int_equal(triangulation2d_domain(P(), k, xy, ids, crossing, 2, &out), NOF_EALGO);
    assert_int_equal(out.ntri, 0);
    /* the first square alone, clockwise: the hull is on the left of its edges */
    nof_idx cw[4 * N];
    for (int i = 0; i < 4 * N; i++)
        cw[i] = ids[4 * N - 1 - i];
    int32_t one[2] = {0, 4 * N};
    assert_int_equal(triangulation2d_domain(P(), k, xy, cw, one, 1, &out), NOF_EALGO);
    /* counter-clockwise it is fine */
    assert_int_equal(triangulation2d_domain(P(), k, xy, ids, one, 1, &out), 0);
    check_triangulation(xy, &out, 4 * N, 0, 1.0);
    free(out.tri);
    /* a second id at the place of vertex 0 */
    xy[2 * (4 * N)] = xy[0];
    xy[2 * (4 * N) + 1] = xy[1];
    nof_idx dup[4 * N + 1];
    for (int i = 0; i < 4 * N; i++)
        dup[i] = ids[i];
    dup[4 * N] = 4 * N;
    int32_t dn[2] = {0, 4 * N + 1};
    triangulation2d_out o2 = {0};
    assert_int_equal(triangulation2d_domain(P(), k, xy, dup, dn, 1, &o2), NOF_EALGO);
    free(o2.tri);
}

static void test_collinear_runs_give_no_degenerate_triangles(void **state)
{
    (void)state;
    /* a rectangle with 12 points on each side (exactly collinear) and an L-shaped notch */
    double xy[2 * 200];
    nof_idx ids[200];
    int np = 0;
    const double corner[6][2] = {{0, 0}, {3, 0}, {3, 1}, {1.5, 1}, {1.5, 2}, {0, 2}};
    for (int c = 0; c < 6; c++) {
        const double *a = corner[c], *b = corner[(c + 1) % 6];
        for (int i = 0; i < 12; i++) {
            double t = i / 12.0;
            xy[2 * np] = a[0] + t * (b[0] - a[0]);
            xy[2 * np + 1] = a[1] + t * (b[1] - a[1]);
            ids[np] = np;
            np++;
        }
    }
    int32_t off[2] = {0, np};
    triangulation2d_out out = {0};
    assert_int_equal(triangulation2d_domain(P(), NULL, xy, ids, off, 1, &out), 0);
    check_triangulation(xy, &out, np, 0, 4.5);
    free(out.tri);
    /* a hole that is not inside any outer loop is an error, not a crash */
    double xy2[2 * 8] = {0, 0, 1, 0, 1, 1, 0, 1, 5, 5, 5, 6, 6, 6, 6, 5};
    nof_idx ids2[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    int32_t off2[3] = {0, 4, 8};
    triangulation2d_out o2 = {0};
    assert_int_equal(triangulation2d_domain(P(), NULL, xy2, ids2, off2, 2, &o2), NOF_EGEOM);
    free(o2.tri);
}

static nof_mesh *nested_squares(void)
{
    /* region 1 the frame [0, 3]^2 minus [1, 2]^2, region 2 the inner square */
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "frame", "Silicon");
    nof_mesh_add_region(m, 2, "core", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "rim", NOF_BK_ARTIFICIAL);
    nof_idx o[4] = {tu_point(m, 0, 0), tu_point(m, 3, 0), tu_point(m, 3, 3), tu_point(m, 0, 3)};
    nof_idx i[4] = {tu_point(m, 1, 1), tu_point(m, 2, 1), tu_point(m, 2, 2), tu_point(m, 1, 2)};
    tu_loop(m, o, 4, 2, 1, NOF_NONE, 6);
    tu_loop(m, i, 4, 1, 2, 1, 5);
    double s1[2] = {0.5, 0.5}, s2[2] = {1.5, 1.5};
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    return m;
}

static void test_plugin_on_nested_regions(void **state)
{
    (void)state;
    nof_mesh *m = nested_squares();
    nof_mesh *g = nof_mesh_clone(m);
    int rc;
    nof_stage *st = tu_run(nof_plugin_entry(), m, NULL, NULL, &rc);
    assert_int_equal(rc, 0);
    /* no new points, triangles in both regions with the right areas */
    assert_int_equal(m->np, g->np);
    assert_true(fabs(tu_area(m, 1) - 8) < 1e-12 && fabs(tu_area(m, 2) - 1) < 1e-12);
    assert_true(nof_stage_figure(st, "void_triangles") == (double)m->ne);
    nof_stage_destroy(st);
    assert_true(tu_valid_conforming(m, g));
    nof_mesh_free(m);
    nof_mesh_free(g);
}

static void test_region_touching_itself(void **state)
{
    (void)state;
    /* region 1: two squares meeting at the vertex (1, 1); region 2 fills the rest of
     * [0, 2]^2, so both regions touch themselves there */
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "a", "Silicon");
    nof_mesh_add_region(m, 2, "b", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "rim", NOF_BK_ARTIFICIAL);
    nof_idx p00 = tu_point(m, 0, 0), p10 = tu_point(m, 1, 0), p20 = tu_point(m, 2, 0),
            p01 = tu_point(m, 0, 1), p11 = tu_point(m, 1, 1), p21 = tu_point(m, 2, 1),
            p02 = tu_point(m, 0, 2), p12 = tu_point(m, 1, 2), p22 = tu_point(m, 2, 2);
    tu_segment(m, p00, p10, 2, 1, NOF_NONE, 3);
    tu_segment(m, p10, p20, 2, 2, NOF_NONE, 3);
    tu_segment(m, p20, p21, 2, 2, NOF_NONE, 3);
    tu_segment(m, p21, p22, 2, 1, NOF_NONE, 3);
    tu_segment(m, p22, p12, 2, 1, NOF_NONE, 3);
    tu_segment(m, p12, p02, 2, 2, NOF_NONE, 3);
    tu_segment(m, p02, p01, 2, 2, NOF_NONE, 3);
    tu_segment(m, p01, p00, 2, 1, NOF_NONE, 3);
    tu_segment(m, p10, p11, 1, 1, 2, 3);
    tu_segment(m, p11, p01, 1, 1, 2, 3);
    tu_segment(m, p11, p21, 1, 1, 2, 3);
    tu_segment(m, p12, p11, 1, 1, 2, 3);
    /* one seed per square: the squares of a region meet only at a vertex */
    double s1[2] = {0.5, 0.5}, s2[2] = {1.5, 0.5}, s3[2] = {1.5, 1.5}, s4[2] = {0.5, 1.5};
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    nof_mesh_add_seed(m, s3, 1);
    nof_mesh_add_seed(m, s4, 2);
    nof_mesh *g = nof_mesh_clone(m);
    int rc;
    nof_stage *st = tu_run(nof_plugin_entry(), m, NULL, NULL, &rc);
    nof_stage_destroy(st);
    assert_int_equal(rc, 0);
    assert_true(fabs(tu_area(m, 1) - 2) < 1e-12 && fabs(tu_area(m, 2) - 2) < 1e-12);
    assert_true(tu_valid_conforming(m, g));
    nof_mesh_free(m);
    nof_mesh_free(g);
}

static void test_layer_cells_split_or_kept(void **state)
{
    (void)state;
    const nof_plugin *noff = tu_load("2d-noffset");
    assert_non_null(noff);
    const char *sizing = "{\"global\": {\"hloc\": 0.05, \"factor\": 1.25, \"maxlevel\": 5},"
                         " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"frame\"]}]}";
    for (int keep = 0; keep < 2; keep++) {
        nof_mesh *m = nested_squares();
        nof_mesh *g = nof_mesh_clone(m);
        int rc;
        nof_stage *st = tu_run(noff, m, NULL, sizing, &rc);
        nof_stage_destroy(st);
        assert_int_equal(rc, 0);
        nof_idx cells = m->ncell;
        assert_true(cells > 20);
        st = tu_run(nof_plugin_entry(), m, keep ? "{\"keep_quads\": true}" : NULL, sizing, &rc);
        assert_int_equal(rc, 0);
        double kept = nof_stage_figure(st, "kept_quads");
        nof_stage_destroy(st);
        if (keep) {
            /* the straight layers of an axis-aligned square are rectangles */
            assert_true(kept > 20 && m->ncell == (nof_idx)kept);
            for (nof_idx c = 0; c < m->ncell; c++)
                assert_int_equal(m->cell_off[c + 1] - m->cell_off[c], 4);
        } else {
            assert_true(kept == 0 && m->ncell == 0);
        }
        assert_true(tu_valid_conforming(m, g));
        nof_mesh_free(m);
        nof_mesh_free(g);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_polygons_with_holes),
        cmocka_unit_test(test_random_polygons_with_holes_by_the_kernel),
        cmocka_unit_test(test_kernel_path_refuses_invalid_loops),
        cmocka_unit_test(test_collinear_runs_give_no_degenerate_triangles),
        cmocka_unit_test(test_plugin_on_nested_regions),
        cmocka_unit_test(test_region_touching_itself),
        cmocka_unit_test(test_layer_cells_split_or_kept),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    nof_loader_exit();
    return rc;
}
