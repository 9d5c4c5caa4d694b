/* Unit tests of 2d-reconnect: layers in a rectangle (thickness, growth lines, chain ends
 * sliding on the walls, locked front edges), facing fronts that must stop before they
 * meet, layers on both sides of an interface, running after 2d-cdt, recovery by
 * swapping, determinism, and the flow 2d-reconnect -> 2d-bmcdt (loaded from the build
 * tree) checked exactly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../2d-noffset/noffset2d_testutil.h"
#include "predicates/predicates.h"

const nof_plugin *nof_plugin_entry(void);

/* rectangle region "bulk" (id 1) [0, w] x [0, hgt]: bottom marker 1 ("base") in `pieces`
 * edges, top marker 3 ("lid") in top_pieces, sides marker 2 ("wall") */
static nof_mesh *rectangle(double w, double hgt, int pieces, int top_pieces)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "bulk", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "base", NOF_BK_CONTACT);
    nof_mesh_add_boundary_info(m, 2, "wall", NOF_BK_ARTIFICIAL);
    nof_mesh_add_boundary_info(m, 3, "lid", NOF_BK_CONTACT);
    nof_idx a = tu_point(m, 0, 0), b = tu_point(m, w, 0), c = tu_point(m, w, hgt),
            d = tu_point(m, 0, hgt);
    tu_segment(m, a, b, 1, 1, NOF_NONE, pieces);
    tu_segment(m, b, c, 2, 1, NOF_NONE, 4);
    tu_segment(m, c, d, 3, 1, NOF_NONE, top_pieces);
    tu_segment(m, d, a, 2, 1, NOF_NONE, 4);
    double s[2] = {w * 0.5123, hgt * 0.4567}; /* off every grid line */
    nof_mesh_add_seed(m, s, 1);
    return m;
}

/* Runs 2d-reconnect on m (figures into fig[] when given); 1 when it succeeded and the
 * triangulation it published is valid and conforms to the input. */
static int reconnect(nof_mesh *m, const char *params, const char *sizing,
                     const char *const *keys, double *fig)
{
    nof_mesh *g = nof_mesh_clone(m);
    int rc;
    nof_stage *st = tu_run(nof_plugin_entry(), m, params, sizing, &rc);
    if (st && keys)
        for (int k = 0; keys[k]; k++)
            fig[k] = nof_stage_figure(st, keys[k]);
    nof_stage_destroy(st);
    int ok = rc == 0 && tu_valid_conforming(m, g);
    nof_mesh_free(g);
    return ok;
}

/* the input point a front point grew from, following its growth line */
static nof_idx root_of(const nof_mesh *m, nof_idx v, nof_idx np0)
{
    while (v >= np0)
        v = m->parent[v];
    return v;
}

static void test_straight_front(void **state)
{
    (void)state;
    nof_mesh *m = rectangle(4, 2, 20, 8);
    const nof_idx np0 = m->np, nb0 = m->nb;
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.5, \"maxlevel\": 6,"
                         " \"terminateline\": 100, \"hglob\": 0.2},"
                         " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]}]}";
    const char *keys[] = {"points_inserted", "points_rejected", "wall_slides",
                          "front_edges_locked", "front_edges_lost", "max_layer", NULL};
    double fig[6];
    assert_true(reconnect(m, NULL, sizing, keys, fig));
    assert_true(fabs(tu_area(m, NOF_NONE) - 8.0) < 1e-12);
    int seen[7] = {0}, walls = 0;
    for (nof_idx i = np0; i < m->np; i++) {
        int k = m->layer[i];
        nof_idx p = m->parent[i];
        assert_true(k >= 1 && k <= 6);
        assert_true(p >= 0 && p < i);
        assert_int_equal(p < np0 ? 0 : m->layer[p], k - 1);
        const double *x = &m->xyz[2 * i], *px = &m->xyz[2 * p];
        double y = 0.01 * (pow(1.5, k) - 1) / 0.5; /* hloc (f^k - 1) / (f - 1) */
        if (x[0] == 0 || x[0] == 4) {
            walls++; /* a chain end slid up the wall, exactly on it */
            assert_int_equal(m->pflags[i], NOF_PF_FRONT | NOF_PF_BOUNDARY);
            assert_true(fabs(x[1] - y) <= 1e-9 * y);
            continue;
        }
        assert_int_equal(m->pflags[i], NOF_PF_FRONT);
        assert_true(fabs(x[1] - y) <= 1e-9 * y);
        assert_true(x[0] == px[0]); /* on the growth line of its parent */
        seen[k]++;
    }
    for (int k = 1; k <= 6; k++)
        assert_int_equal(seen[k], 19);
    assert_int_equal(walls, 12);
    /* the walls are split at the sliding ends; the layer edges are locked front edges */
    int locked = 0, wall_pieces = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        if (m->bmarker[j] == 2) {
            wall_pieces++;
            assert_int_equal(m->bflags[j], NOF_BF_GEOMETRY | NOF_BF_LOCKED);
            continue;
        }
        if (m->bmarker[j] != NOF_NONE)
            continue;
        assert_int_equal(m->bflags[j], NOF_BF_FRONT | NOF_BF_LOCKED);
        assert_int_equal(m->bregion[2 * j], 1);
        assert_int_equal(m->bregion[2 * j + 1], 1);
        /* a front edge joins two points of one layer */
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        assert_true(a >= np0 && b >= np0 && m->layer[a] == m->layer[b]);
        locked++;
    }
    assert_int_equal(locked, 6 * 20);
    assert_int_equal(wall_pieces, 8 + 12);
    assert_int_equal(m->nb, nb0 + 12 + 6 * 20);
    assert_true(fig[0] == 6 * 21 && fig[1] == 0 && fig[2] == 12 && fig[3] == 120);
    assert_true(fig[4] == 0 && fig[5] == 6);
    nof_mesh_free(m);
}

/* A channel 0.1 high with fronts growing from the bottom and the top: they must stop
 * before they meet (no point of one front beyond the other's layers), the rejections
 * are counted, and 2d-bmcdt makes a BMCDT of the result. */
static void test_facing_fronts_stop(void **state)
{
    (void)state;
    nof_mesh *m = rectangle(4, 0.1, 40, 40);
    const nof_idx np0 = m->np;
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.5, \"maxlevel\": 10,"
                         " \"terminateline\": 100, \"hglob\": 0.1},"
                         " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]},"
                         "                  {\"boundary\": \"lid\", \"sides\": [\"bulk\"]}]}";
    const char *keys[] = {"points_rejected", "max_layer", "front_edges_locked", NULL};
    double fig[3];
    nof_mesh *g = nof_mesh_clone(m);
    assert_true(reconnect(m, NULL, sizing, keys, fig));
    assert_true(fig[0] > 0);
    assert_true(fig[1] >= 2 && fig[1] < 10);
    double top_of_low = -1, bottom_of_high = 1;
    for (nof_idx i = np0; i < m->np; i++) {
        double y = m->xyz[2 * i + 1];
        assert_true(y > 0 && y < 0.1);
        if (m->xyz[2 * root_of(m, i, np0) + 1] == 0)
            top_of_low = fmax(top_of_low, y);
        else
            bottom_of_high = fmin(bottom_of_high, y);
    }
    assert_true(top_of_low > 0 && bottom_of_high < 0.1);
    assert_true(top_of_low < bottom_of_high);
    /* the Delaunisation of the layered triangulation */
    const nof_plugin *bmcdt = tu_load("2d-bmcdt");
    assert_non_null(bmcdt);
    int rc;
    nof_stage *st = tu_run(bmcdt, m, NULL, sizing, &rc);
    assert_int_equal(rc, 0);
    assert_true(nof_stage_figure(st, "front_edges") == fig[2]);
    nof_stage_destroy(st);
    nof_check_options o;
    memset(&o, 0, sizeof o);
    o.checks = NOF_CHECK_ALL;
    o.geometry = g;
    nof_check_report r;
    nof_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(nof_check_mesh(m, &o, &r, &err), 0);
    if (r.valid != 1 || r.bmcdt != 1)
        nof_check_report_print(&r, stderr);
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.conforming, 1);
    assert_int_equal(r.delaunay, 1);
    assert_int_equal(r.bmcdt, 1);
    nof_check_report_free(&r);
    nof_mesh_free(g);
    nof_mesh_free(m);
}

/* square [-2, 2]^2 (region 1 "outside") around a regular n-gon island (region 2), the
 * interface (marker 1) growing into the sides listed in `sides` */
static nof_mesh *island(int n, double radius, int pieces)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "outside", "Silicon");
    nof_mesh_add_region(m, 2, "island", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "box", NOF_BK_CONTACT);
    nof_idx sq[4] = {tu_point(m, -2, -2), tu_point(m, 2, -2), tu_point(m, 2, 2), tu_point(m, -2, 2)};
    tu_loop(m, sq, 4, 2, 1, NOF_NONE, 8);
    nof_idx ids[64];
    for (int i = 0; i < n; i++)
        ids[i] = tu_point(m, radius * cos(2 * M_PI * i / n + 0.1), radius * sin(2 * M_PI * i / n + 0.1));
    tu_loop(m, ids, n, 1, 2, 1, pieces); /* counter-clockwise: the island on the left */
    double s1[2] = {1.7, 1.6}, s2[2] = {0.013, 0.021};
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    return m;
}

static void test_interface_grows_both_sides(void **state)
{
    (void)state;
    nof_mesh *m = island(12, 1.0, 8);
    const nof_idx np0 = m->np;
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.4, \"maxlevel\": 8,"
                         " \"terminateline\": 3, \"hglob\": 0.3},"
                         " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"outside\", \"island\"]}]}";
    const char *keys[] = {"max_layer", "terminated_lines", NULL};
    double fig[2];
    assert_true(reconnect(m, NULL, sizing, keys, fig));
    assert_true(fabs(tu_area(m, NOF_NONE) - 16.0) < 1e-9);
    int in = 0, out = 0;
    for (nof_idx i = np0; i < m->np; i++) {
        /* which side it grew into: towards the centre or away from it */
        nof_idx r = root_of(m, i, np0);
        const double *x = &m->xyz[2 * i], *o = &m->xyz[2 * r];
        double d = (x[0] - o[0]) * o[0] + (x[1] - o[1]) * o[1];
        assert_true(d != 0);
        if (d < 0)
            in++;
        else
            out++;
    }
    assert_true(in > 4 * 96 && out > 4 * 96);
    assert_true(fig[0] == 8);
    nof_mesh_free(m);
}

/* 2d-cdt first (its triangles are replaced), or the PSLG alone: the same result */
static void test_after_cdt_same_result(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"hloc\": 0.02, \"factor\": 1.3, \"maxlevel\": 6,"
                         " \"hglob\": 0.3},"
                         " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"outside\"]}]}";
    nof_mesh *a = island(9, 0.8, 2), *b = island(9, 0.8, 2);
    const nof_plugin *cdt = tu_load("2d-cdt");
    assert_non_null(cdt);
    int rc;
    nof_stage *st = tu_run(cdt, b, NULL, sizing, &rc);
    assert_int_equal(rc, 0);
    nof_stage_destroy(st);
    assert_true(b->ne > 0);
    assert_true(reconnect(a, NULL, sizing, NULL, NULL));
    assert_true(reconnect(b, NULL, sizing, NULL, NULL));
    assert_int_equal(a->np, b->np);
    assert_int_equal(a->ne, b->ne);
    assert_memory_equal(a->xyz, b->xyz, sizeof(double) * 2 * (size_t)a->np);
    nof_mesh_free(a);
    nof_mesh_free(b);
}

/* the same input twice gives byte-identical meshes */
static void test_deterministic(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.5, \"maxlevel\": 10,"
                         " \"terminateline\": 2, \"hglob\": 0.1},"
                         " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]},"
                         "                  {\"boundary\": \"lid\", \"sides\": [\"bulk\"]}]}";
    nof_mesh *a = rectangle(3, 0.15, 37, 23), *b = rectangle(3, 0.15, 37, 23);
    assert_true(reconnect(a, NULL, sizing, NULL, NULL));
    assert_true(reconnect(b, NULL, sizing, NULL, NULL));
    assert_int_equal(a->np, b->np);
    assert_int_equal(a->ne, b->ne);
    assert_int_equal(a->nb, b->nb);
    assert_memory_equal(a->xyz, b->xyz, sizeof(double) * 2 * (size_t)a->np);
    assert_memory_equal(a->parent, b->parent, sizeof(nof_idx) * (size_t)a->np);
    assert_memory_equal(a->elem, b->elem, sizeof(nof_idx) * 3 * (size_t)a->ne);
    assert_memory_equal(a->bverts, b->bverts, sizeof(nof_idx) * 2 * (size_t)a->nb);
    nof_mesh_free(a);
    nof_mesh_free(b);
}

/* A front expanding around a triangle with sharp corners (thesis Fig. 3.9, right): one
 * new front edge is not made by the reconnection.  With `recover` it is recovered by
 * swapping and the front goes on; without, the front stops there (an edge lost). */
static nof_mesh *triangle_island(void)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "outside", "Silicon");
    nof_mesh_add_region(m, 2, "island", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "box", NOF_BK_CONTACT);
    nof_idx sq[4] = {tu_point(m, -2, -2), tu_point(m, 2, -2), tu_point(m, 2, 2), tu_point(m, -2, 2)};
    tu_loop(m, sq, 4, 2, 1, NOF_NONE, 4);
    nof_idx t[3] = {tu_point(m, 0.85452822951306795, -0.11967566738606381),
                    tu_point(m, -0.23569775963269088, 0.65798091619089405),
                    tu_point(m, -0.40120538692918584, -0.49582728799497605)};
    tu_loop(m, t, 3, 1, 2, 1, 2);
    double s1[2] = {1.9, 1.9}, s2[2] = {0.0725, 0.0142};
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    return m;
}

static void test_recovery_by_swapping(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"hloc\": 0.03, \"factor\": 2, \"maxlevel\": 8,"
                         " \"hglob\": 1},"
                         " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"outside\"]}]}";
    const char *keys[] = {"front_edges_recovered", "front_edges_lost", "front_edges_locked", NULL};
    double on[3], off[3];
    nof_mesh *a = triangle_island(), *b = triangle_island();
    assert_true(reconnect(a, NULL, sizing, keys, on));
    assert_true(reconnect(b, "{\"recover\": false}", sizing, keys, off));
    assert_true(on[0] >= 1);
    assert_true(off[0] == 0 && off[1] >= 1);
    /* every locked front edge is published as a front entity */
    for (int k = 0; k < 2; k++) {
        const nof_mesh *x = k ? b : a;
        nof_idx fronts = 0;
        for (nof_idx j = 0; j < x->nb; j++)
            if (x->bflags[j] & NOF_BF_FRONT)
                fronts++;
        assert_true(fronts == (k ? off : on)[2]);
    }
    nof_mesh_free(a);
    nof_mesh_free(b);
}

/* A block with right-angle corners inside a square, the front growing outwards: the
 * strict rule stops the layers where a corner's sheared cells would make their own base
 * edges non-Delaunay; own_base_exempt lets them grow on (2d-bmcdt splits those edges). */
static void test_own_base_exempt(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"hloc\": 0.005, \"factor\": 1.3, \"maxlevel\": 12,"
                         " \"hglob\": 1},"
                         " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"outside\"]}]}";
    const char *keys[] = {"front_edges_locked", "rejected_delaunay", NULL};
    double strict[2], exempt[2];
    nof_mesh *a = island(4, 1.0, 20), *b = island(4, 1.0, 20);
    assert_true(reconnect(a, NULL, sizing, keys, strict));
    assert_true(reconnect(b, "{\"own_base_exempt\": true}", sizing, keys, exempt));
    assert_true(strict[1] > 0);
    assert_true(exempt[1] < strict[1]);
    assert_true(exempt[0] > strict[0]);
    nof_mesh_free(a);
    nof_mesh_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_straight_front),
        cmocka_unit_test(test_facing_fronts_stop),
        cmocka_unit_test(test_interface_grows_both_sides),
        cmocka_unit_test(test_after_cdt_same_result),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_recovery_by_swapping),
        cmocka_unit_test(test_own_base_exempt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
