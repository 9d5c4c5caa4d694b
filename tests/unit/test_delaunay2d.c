/* Unit tests of the 2D constrained Delaunay kernel: random point sets against a
 * brute-force empty-circle check, cocircular grids, thin layers, duplicates, point
 * insertion cases, constraints (through vertices, crossing, overlapping), locked-edge
 * flips and violations, the cavity query against brute force, labels, mesh exchange,
 * diametral search and determinism.  Every decision is checked with the exact predicates. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "delaunay2d/delaunay2d.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double *random_points(int n, uint64_t seed)
{
    rng_state = seed;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < 2 * n; i++)
        x[i] = urand();
    return x;
}

static double *grid_points(int k, double hx, double hy)
{
    double *x = malloc(2 * (size_t)k * (size_t)k * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < k * k; i++) {
        x[2 * i] = (i % k) * hx;
        x[2 * i + 1] = (i / k) * hy;
    }
    return x;
}

static nof_dt2 *build(const double *xy, int n)
{
    nof_dt2 *dt = dt2_create();
    assert_non_null(dt);
    assert_int_equal(dt2_insert_points(dt, xy, n, NULL), 0);
    return dt;
}

static void assert_consistent(const nof_dt2 *dt, int delaunay)
{
    int rc = dt2_check(dt, delaunay);
    if (rc)
        fail_msg("%s", dt2_error(dt));
}

/* Every finite triangle's circumcircle is empty of all vertices (strictly). */
static void assert_empty_circles(const nof_dt2 *dt)
{
    nof_idx nv = dt2_nvertices(dt);
    for (nof_idx t = 0; t < dt2_ntriangles(dt); t++) {
        if (dt2_is_infinite(dt, t))
            continue;
        const double *a = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 0));
        const double *b = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 1));
        const double *c = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 2));
        for (nof_idx v = 0; v < nv; v++)
            if (dt2_vertex_triangle(dt, v) >= 0 && nof_incircle(a, b, c, dt2_vertex_xy(dt, v)) > 0)
                fail_msg("vertex %d inside the circumcircle of triangle %d", (int)v, (int)t);
    }
}

static nof_idx count_finite(const nof_dt2 *dt)
{
    nof_idx n = 0;
    for (nof_idx t = 0; t < dt2_ntriangles(dt); t++)
        n += !dt2_is_infinite(dt, t);
    return n;
}

static void test_random_empty_circles(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 4; seed++) {
        int n = 1500;
        double *xy = random_points(n, seed);
        nof_dt2 *dt = build(xy, n);
        assert_int_equal(dt2_nvertices(dt), n);
        assert_int_equal(dt2_ntriangles(dt), 2 * n - 2);
        assert_consistent(dt, 1);
        assert_empty_circles(dt);
        dt2_destroy(dt);
        free(xy);
    }
}

static void test_cocircular_grid(void **state)
{
    (void)state;
    int k = 40;
    double *xy = grid_points(k, 1, 1);
    nof_dt2 *dt = build(xy, k * k);
    assert_consistent(dt, 1);
    assert_empty_circles(dt);
    /* a k x k grid has (k-1)^2 squares, two triangles each */
    assert_int_equal(count_finite(dt), 2 * (k - 1) * (k - 1));
    dt2_destroy(dt);
    free(xy);
}

static void test_thin_layers(void **state)
{
    (void)state;
    int k = 30;
    double *xy = grid_points(k, 1e-3, 1e-7); /* aspect ratio 1e4 */
    nof_dt2 *dt = build(xy, k * k);
    assert_consistent(dt, 1);
    assert_empty_circles(dt);
    assert_int_equal(count_finite(dt), 2 * (k - 1) * (k - 1));
    dt2_destroy(dt);
    free(xy);
}

static void test_duplicates_and_degenerate(void **state)
{
    (void)state;
    double xy[] = {0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 0, 0, 0.5, 0.5};
    nof_idx vof[7];
    nof_dt2 *dt = dt2_create();
    assert_int_equal(dt2_insert_points(dt, xy, 7, vof), 0);
    assert_int_equal(vof[0], 0);
    assert_int_equal(vof[3], 1);
    assert_int_equal(vof[5], 0);
    assert_int_equal(vof[6], 6);
    assert_int_equal(dt2_vertex_triangle(dt, 3), NOF_NONE);
    assert_int_equal(dt2_vertex_triangle(dt, 5), NOF_NONE);
    assert_consistent(dt, 1);
    assert_int_equal(count_finite(dt), 4);
    dt2_destroy(dt);

    double line[] = {0, 0, 1, 1, 2, 2, 3, 3};
    dt = dt2_create();
    assert_int_equal(dt2_insert_points(dt, line, 4, NULL), NOF_EGEOM);
    assert_true(strlen(dt2_error(dt)) > 0);
    nof_dt2_insert_info info;
    double p[2] = {0, 1};
    assert_int_equal(dt2_insert(dt, p, NOF_NONE, &info), NOF_EINVAL);
    dt2_destroy(dt);
}

static void test_insert_cases(void **state)
{
    (void)state;
    double sq[] = {0, 0, 4, 0, 4, 4, 0, 4};
    nof_dt2 *dt = build(sq, 4);
    nof_dt2_insert_info info;
    double inside[2] = {1, 1}, on_hull[2] = {2, 0}, outside[2] = {6, 2}, dup[2] = {4, 4};
    double collinear_out[2] = {8, 0}, on_edge[2] = {1.5, 1.5};
    assert_int_equal(dt2_insert(dt, inside, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_IN_TRIANGLE);
    assert_int_equal(info.vertex, 4);
    assert_int_equal(dt2_insert(dt, on_hull, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_ON_EDGE);
    assert_int_equal(dt2_insert(dt, outside, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_OUTSIDE);
    assert_int_equal(dt2_insert(dt, collinear_out, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_OUTSIDE);
    assert_int_equal(dt2_insert(dt, dup, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_ON_VERTEX);
    assert_int_equal(info.vertex, 2);
    assert_int_equal(dt2_nvertices(dt), 8);
    /* (1.5, 1.5) lies on the edge 4-(4,4)? only if that edge exists; locate says where */
    int32_t where;
    nof_idx h = dt2_locate(dt, on_edge, NOF_NONE, &where);
    assert_true(h >= 0);
    assert_int_equal(dt2_insert(dt, on_edge, NOF_NONE, &info), 0);
    assert_int_equal(info.where, where);
    assert_consistent(dt, 1);
    assert_empty_circles(dt);
    double bad[2] = {0.0 / 0.0, 1};
    assert_int_equal(dt2_insert(dt, bad, NOF_NONE, &info), NOF_EGEOM);
    dt2_destroy(dt);
}

/* Incremental insertion of random points one by one, into a grid (degenerate start). */
static void test_incremental(void **state)
{
    (void)state;
    int k = 10;
    double *g = grid_points(k, 0.1, 0.1);
    nof_dt2 *dt = build(g, k * k);
    double *xy = random_points(500, 7);
    for (int i = 0; i < 500; i++) {
        xy[2 * i] = xy[2 * i] * 1.4 - 0.2; /* some outside the hull */
        xy[2 * i + 1] = xy[2 * i + 1] * 1.4 - 0.2;
        assert_int_equal(dt2_insert(dt, xy + 2 * i, NOF_NONE, NULL), 0);
    }
    assert_consistent(dt, 1);
    assert_empty_circles(dt);
    dt2_destroy(dt);
    free(g);
    free(xy);
}

static int has_locked_edge(const nof_dt2 *dt, nof_idx a, nof_idx b, int32_t want_tag)
{
    nof_idx h = dt2_find_edge(dt, a, b);
    int32_t tag, fwd;
    return h >= 0 && dt2_edge_locked(dt, h, &tag, &fwd) && fwd == 1 && tag == want_tag;
}

static void test_segment_through_vertices(void **state)
{
    (void)state;
    int k = 9;
    double *g = grid_points(k, 1, 1);
    nof_dt2 *dt = build(g, k * k);
    /* the anti-diagonal from (0,8) to (8,0) passes through 7 grid vertices */
    nof_idx a = 8 * k, b = 8;
    assert_int_equal(dt2_insert_segment(dt, a, b, 42), 0);
    nof_idx n;
    const nof_idx *chain = dt2_segment_chain(dt, &n);
    assert_int_equal(n, 9);
    for (nof_idx i = 0; i < n; i++)
        assert_int_equal(chain[i], (8 - i) * k + i);
    for (nof_idx i = 0; i + 1 < n; i++)
        assert_true(has_locked_edge(dt, chain[i], chain[i + 1], 42));
    /* a segment from (0,0) to (8,3) crosses many edges and passes no vertex */
    assert_int_equal(dt2_insert_segment(dt, 0, 3 * k + 8, 7), NOF_EGEOM); /* crosses tag 42 */
    assert_consistent(dt, 1);
    dt2_destroy(dt);

    /* the same segment without the crossing one */
    dt = build(g, k * k);
    assert_int_equal(dt2_insert_segment(dt, 0, 3 * k + 8, 7), 0);
    assert_true(has_locked_edge(dt, 0, 3 * k + 8, 7));
    assert_false(has_locked_edge(dt, 3 * k + 8, 0, 7)); /* orientation kept */
    assert_consistent(dt, 1);
    nof_idx ab[4];
    int32_t tags[2];
    assert_int_equal(dt2_locked_edges(dt, ab, tags, 2), 1);
    assert_int_equal(ab[0], 0);
    assert_int_equal(ab[1], 3 * k + 8);
    assert_int_equal(tags[0], 7);
    /* overlapping constraint with another tag */
    assert_int_equal(dt2_insert_segment(dt, 3 * k + 8, 0, 9), NOF_EGEOM);
    assert_int_equal(dt2_insert_segment(dt, 0, 3 * k + 8, 7), 0); /* re-inserting is fine */
    dt2_destroy(dt);
    free(g);
}

/* Many random non-crossing segments (a random matching of a convex-position-free set is
 * hard to make non-crossing, so: random chords of a fine grid, skipping crossing ones). */
static void test_random_segments(void **state)
{
    (void)state;
    int n = 600;
    double *xy = random_points(n, 11);
    nof_dt2 *dt = build(xy, n);
    rng_state = 99;
    int inserted = 0, refused = 0;
    for (int s = 0; s < 120; s++) {
        nof_idx a = (nof_idx)(urand() * n), b = (nof_idx)(urand() * n);
        if (a == b)
            continue;
        int rc = dt2_insert_segment(dt, a, b, s);
        if (rc == 0)
            inserted++;
        else {
            assert_int_equal(rc, NOF_EGEOM);
            refused++;
        }
        assert_consistent(dt, 1);
    }
    assert_true(inserted > 10);
    assert_true(refused > 10);
    /* constrained Delaunay: every unlocked edge locally Delaunay was checked; now insert
     * points and keep it so */
    double *more = random_points(300, 12);
    for (int i = 0; i < 300; i++)
        assert_int_equal(dt2_insert(dt, more + 2 * i, NOF_NONE, NULL), 0);
    assert_consistent(dt, 1);
    dt2_destroy(dt);
    free(xy);
    free(more);
}

/* Random segments between lattice points: many pass through other lattice points (all
 * quadruples cocircular); every chain is collinear, every piece locked, the result CDT. */
static void test_random_lattice_segments(void **state)
{
    (void)state;
    int k = 15;
    double *g = grid_points(k, 1, 1);
    nof_dt2 *dt = build(g, k * k);
    rng_state = 123;
    int through = 0;
    for (int s = 0; s < 80; s++) {
        nof_idx a = (nof_idx)(urand() * k * k), b = (nof_idx)(urand() * k * k);
        if (a == b)
            continue;
        int rc = dt2_insert_segment(dt, a, b, s);
        assert_consistent(dt, 1);
        if (rc) {
            assert_int_equal(rc, NOF_EGEOM);
            continue;
        }
        nof_idx n;
        const nof_idx *c = dt2_segment_chain(dt, &n);
        assert_int_equal(c[0], a);
        assert_int_equal(c[n - 1], b);
        through += n > 2;
        for (nof_idx i = 0; i + 1 < n; i++) {
            assert_true(nof_orient2d(g + 2 * a, g + 2 * b, g + 2 * c[i + 1]) == 0);
            assert_true(has_locked_edge(dt, c[i], c[i + 1], s));
        }
    }
    assert_true(through > 3);
    dt2_destroy(dt);
    free(g);
}

static void test_locked_flips_and_violations(void **state)
{
    (void)state;
    /* a flat quadrilateral: diagonal 0-2 is far from Delaunay */
    double q[] = {0, 0, 2, -0.2, 4, 0, 2, 0.2};
    nof_dt2 *dt = build(q, 4);
    assert_true(dt2_find_edge(dt, 1, 3) >= 0);
    assert_int_equal(dt2_insert_segment(dt, 0, 2, 5), 0);
    assert_true(has_locked_edge(dt, 0, 2, 5));
    assert_consistent(dt, 1); /* constrained Delaunay */
    nof_idx nf = -1;
    assert_int_equal(dt2_make_delaunay(dt, &nf), 0);
    assert_int_equal(nf, 0);
    assert_true(has_locked_edge(dt, 0, 2, 5));
    nof_idx h = dt2_find_edge(dt, 0, 2);
    assert_false(dt2_edge_is_delaunay(dt, h));
    assert_int_equal(dt2_flip(dt, h), NOF_EINVAL); /* locked */
    nof_dt2_violation v[2];
    assert_int_equal(dt2_locked_violations(dt, v, 2), 1);
    assert_int_equal(v[0].a, 0);
    assert_int_equal(v[0].b, 2);
    assert_int_equal(v[0].tag, 5);
    assert_true(v[0].kind & NOF_DT2_V_NOT_DELAUNAY);
    assert_true(v[0].kind & NOF_DT2_V_LEFT_INTRUDES);
    assert_true(v[0].kind & NOF_DT2_V_RIGHT_INTRUDES);
    assert_int_equal(v[0].left, 3);
    assert_int_equal(v[0].right, 1);
    nof_idx in[4];
    assert_int_equal(dt2_diametral_intruders(dt, 0, 2, in, 4), 2);
    assert_int_equal(in[0], 1);
    assert_int_equal(in[1], 3);
    assert_int_equal(dt2_unlock_edge(dt, 0, 2), 0);
    assert_int_equal(dt2_make_delaunay(dt, &nf), 0);
    assert_int_equal(nf, 1);
    assert_true(dt2_find_edge(dt, 1, 3) >= 0);
    assert_int_equal(dt2_locked_violations(dt, v, 2), 0);
    /* manual flip back and forth */
    h = dt2_find_edge(dt, 1, 3);
    assert_int_equal(dt2_flip(dt, h), 0);
    assert_true(dt2_find_edge(dt, 0, 2) >= 0);
    assert_consistent(dt, 0);
    assert_int_equal(dt2_lock_edge(dt, 0, 2, 1), 0);
    assert_int_equal(dt2_lock_edge(dt, 1, 3, 1), NOF_EINVAL); /* no edge */
    dt2_destroy(dt);
}

static void test_point_on_locked_edge(void **state)
{
    (void)state;
    double q[] = {0, 0, 4, 0, 4, 4, 0, 4};
    nof_dt2 *dt = build(q, 4);
    assert_int_equal(dt2_insert_segment(dt, 2, 0, 3), 0); /* diagonal, oriented 2->0 */
    double p[2] = {1, 1};
    nof_dt2_cavity cav = {0};
    assert_int_equal(dt2_cavity(dt, p, NOF_NONE, &cav), 0);
    assert_int_equal(cav.where, NOF_DT2_ON_EDGE);
    assert_int_equal(cav.split_a, 2);
    assert_int_equal(cav.split_b, 0);
    assert_int_equal(cav.ntri, 2);
    assert_int_equal(cav.nedge, 4);
    nof_dt2_insert_info info;
    assert_int_equal(dt2_insert(dt, p, NOF_NONE, &info), 0);
    assert_int_equal(info.where, NOF_DT2_ON_EDGE);
    assert_int_equal(info.split_a, 2);
    assert_int_equal(info.split_b, 0);
    assert_int_equal(info.split_tag, 3);
    assert_true(has_locked_edge(dt, 2, 4, 3));
    assert_true(has_locked_edge(dt, 4, 0, 3));
    assert_consistent(dt, 1);
    /* a point near the constraint does not see across it: the cavity stops there */
    double r[2] = {1.2, 1.0};
    assert_int_equal(dt2_cavity(dt, r, NOF_NONE, &cav), 0);
    assert_int_equal(cav.where, NOF_DT2_IN_TRIANGLE);
    double o0[2] = {0, 0}, o2[2] = {4, 4};
    for (nof_idx k = 0; k < cav.ntri; k++)
        for (int i = 0; i < 3; i++) {
            nof_idx v = dt2_tri_vertex(dt, cav.tri[k], i);
            if (v >= 0) /* every cavity triangle lies on r's side of the constraint y = x */
                assert_true(nof_orient2d(o0, o2, dt2_vertex_xy(dt, v)) <= 0);
        }
    assert_int_equal(dt2_insert(dt, r, NOF_NONE, &info), 0);
    assert_true(has_locked_edge(dt, 4, 0, 3));
    assert_consistent(dt, 1);
    dt2_cavity_free(&cav);
    dt2_destroy(dt);
}

/* The cavity of a point equals the brute-force conflict set; inserting it creates one
 * triangle per boundary edge; the boundary is a closed counter-clockwise chain. */
static void test_cavity_query(void **state)
{
    (void)state;
    int n = 400;
    double *xy = random_points(n, 21);
    nof_dt2 *dt = build(xy, n);
    double *q = random_points(60, 22);
    nof_dt2_cavity cav = {0};
    for (int i = 0; i < 60; i++) {
        double p[2] = {q[2 * i] * 1.2 - 0.1, q[2 * i + 1] * 1.2 - 0.1};
        assert_int_equal(dt2_cavity(dt, p, NOF_NONE, &cav), 0);
        /* brute force conflict set (finite triangles) */
        nof_idx nb = 0;
        for (nof_idx t = 0; t < dt2_ntriangles(dt); t++) {
            if (dt2_is_infinite(dt, t))
                continue;
            const double *a = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 0));
            const double *b = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 1));
            const double *c = dt2_vertex_xy(dt, dt2_tri_vertex(dt, t, 2));
            if (nof_incircle(a, b, c, p) > 0) {
                nb++;
                int found = 0;
                for (nof_idx k = 0; k < cav.ntri; k++)
                    found |= cav.tri[k] == t;
                assert_true(found);
            }
        }
        nof_idx nfin = 0;
        for (nof_idx k = 0; k < cav.ntri; k++) {
            nfin += !dt2_is_infinite(dt, cav.tri[k]);
            if (k > 0)
                assert_true(cav.tri[k - 1] < cav.tri[k]);
        }
        assert_int_equal(nfin, nb);
        assert_int_equal(cav.nedge, cav.ntri + 2);
        for (nof_idx k = 0; k < cav.nedge; k++) {
            nof_idx e = cav.edge[k], f = cav.edge[(k + 1) % cav.nedge];
            nof_idx end = dt2_tri_vertex(dt, e / 3, (int)((e % 3 + 2) % 3));
            nof_idx start = dt2_tri_vertex(dt, f / 3, (int)((f % 3 + 1) % 3));
            assert_int_equal(end, start);
        }
        nof_idx before = dt2_ntriangles(dt), nedge = cav.nedge;
        nof_dt2_insert_info info;
        assert_int_equal(dt2_insert(dt, p, NOF_NONE, &info), 0);
        assert_int_equal(dt2_ntriangles(dt), before + 2);
        /* degree of the new vertex = number of cavity boundary edges */
        nof_idx t0 = dt2_vertex_triangle(dt, info.vertex), t = t0, deg = 0;
        do {
            int kk = dt2_tri_vertex(dt, t, 0) == info.vertex ? 0 : dt2_tri_vertex(dt, t, 1) == info.vertex ? 1 : 2;
            deg++;
            t = dt2_neighbor(dt, 3 * t + (kk + 1) % 3) / 3;
        } while (t != t0);
        assert_int_equal(deg, nedge);
    }
    assert_consistent(dt, 1);
    double dup[2] = {xy[10], xy[11]};
    assert_int_equal(dt2_cavity(dt, dup, NOF_NONE, &cav), 0);
    assert_int_equal(cav.where, NOF_DT2_ON_VERTEX);
    assert_int_equal(cav.vertex, 5);
    assert_int_equal(cav.ntri, 0);
    dt2_cavity_free(&cav);
    dt2_destroy(dt);
    free(xy);
    free(q);
}

/* A second batch into an existing triangulation keeps the first batch's ids and gives
 * the new points the next ids in input order; duplicates of old vertices map to them. */
static void test_second_batch(void **state)
{
    (void)state;
    double *a = random_points(500, 41), *b = random_points(700, 42);
    memcpy(b + 2 * 100, a + 2 * 7, 2 * sizeof(double)); /* point 100 of b duplicates a[7] */
    nof_dt2 *dt = build(a, 500);
    nof_idx *vof = malloc(sizeof *vof * 700);
    assert_int_equal(dt2_insert_points(dt, b, 700, vof), 0);
    assert_int_equal(dt2_nvertices(dt), 1200);
    assert_int_equal(vof[100], 7);
    assert_int_equal(dt2_vertex_triangle(dt, 600), NOF_NONE);
    for (nof_idx i = 0; i < 700; i++) {
        if (i == 100)
            continue;
        assert_int_equal(vof[i], 500 + i);
        const double *p = dt2_vertex_xy(dt, 500 + i);
        assert_true(p[0] == b[2 * i] && p[1] == b[2 * i + 1]);
    }
    for (nof_idx i = 0; i < 500; i++) {
        nof_idx t = dt2_vertex_triangle(dt, i);
        assert_true(dt2_tri_vertex(dt, t, 0) == i || dt2_tri_vertex(dt, t, 1) == i ||
                    dt2_tri_vertex(dt, t, 2) == i);
    }
    assert_consistent(dt, 1);
    assert_empty_circles(dt);
    free(vof);
    dt2_destroy(dt);
    free(a);
    free(b);
}

/* A random mix of every modifying operation keeps the structure consistent; after
 * make_delaunay every unlocked edge is locally Delaunay again. */
static void test_random_operations(void **state)
{
    (void)state;
    int n = 200;
    double *xy = random_points(n, 77);
    for (int i = 0; i < 2 * n; i++)
        xy[i] = floor(xy[i] * 64) / 64; /* a lattice: collinear and cocircular points */
    nof_dt2 *dt = dt2_create();
    assert_int_equal(dt2_insert_points(dt, xy, n, NULL), 0);
    rng_state = 5;
    for (int op = 0; op < 400; op++) {
        int kind = (int)(urand() * 6);
        nof_idx nv = dt2_nvertices(dt), nt = dt2_ntriangles(dt);
        nof_idx a = (nof_idx)(urand() * nv), b = (nof_idx)(urand() * nv);
        nof_idx h = (nof_idx)(urand() * 3 * nt);
        if (kind == 0) {
            double p[2] = {floor(urand() * 128) / 128, floor(urand() * 128) / 128};
            assert_int_equal(dt2_insert(dt, p, NOF_NONE, NULL), 0);
        } else if (kind == 1 && a != b && dt2_vertex_triangle(dt, a) >= 0 &&
                   dt2_vertex_triangle(dt, b) >= 0) {
            int rc = dt2_insert_segment(dt, a, b, op);
            assert_true(rc == 0 || rc == NOF_EGEOM);
        } else if (kind == 2) {
            int rc = dt2_flip(dt, h);
            assert_true(rc == 0 || rc == NOF_EINVAL);
        } else if (kind == 3 && !dt2_is_infinite(dt, h / 3)) {
            nof_idx u = dt2_tri_vertex(dt, h / 3, (int)(h % 3 + 1) % 3);
            nof_idx w = dt2_tri_vertex(dt, h / 3, (int)(h % 3 + 2) % 3);
            if (dt2_edge_locked(dt, h, NULL, NULL))
                assert_int_equal(dt2_unlock_edge(dt, u, w), 0);
            else
                assert_int_equal(dt2_lock_edge(dt, u, w, op), 0);
        } else if (kind == 4) {
            assert_int_equal(dt2_make_delaunay(dt, NULL), 0);
            assert_consistent(dt, 1);
        } else if (kind == 5 && !dt2_is_infinite(dt, h / 3)) {
            /* a point on the edge: its midpoint (exact on the lattice) */
            const double *u = dt2_vertex_xy(dt, dt2_tri_vertex(dt, h / 3, (int)(h % 3 + 1) % 3));
            const double *w = dt2_vertex_xy(dt, dt2_tri_vertex(dt, h / 3, (int)(h % 3 + 2) % 3));
            double p[2] = {0.5 * (u[0] + w[0]), 0.5 * (u[1] + w[1])};
            nof_dt2_insert_info info;
            assert_int_equal(dt2_insert(dt, p, h / 3, &info), 0);
            assert_true(info.where == NOF_DT2_ON_EDGE || info.where == NOF_DT2_ON_VERTEX);
        }
        assert_consistent(dt, 0);
    }
    assert_int_equal(dt2_make_delaunay(dt, NULL), 0);
    assert_consistent(dt, 1);
    dt2_destroy(dt);
    free(xy);
}

static void test_determinism(void **state)
{
    (void)state;
    int n = 3000;
    double *xy = random_points(n, 5);
    nof_dt2 *a = build(xy, n), *b = build(xy, n);
    assert_int_equal(dt2_ntriangles(a), dt2_ntriangles(b));
    for (nof_idx t = 0; t < dt2_ntriangles(a); t++)
        for (int i = 0; i < 3; i++) {
            assert_int_equal(dt2_tri_vertex(a, t, i), dt2_tri_vertex(b, t, i));
            assert_int_equal(dt2_neighbor(a, 3 * t + i), dt2_neighbor(b, 3 * t + i));
        }
    dt2_destroy(a);
    dt2_destroy(b);
    free(xy);
}

/* Square [0,4]^2 with a square hole [1,3]^2, region 5 in the ring. */
static nof_mesh *ring_mesh(void)
{
    nof_mesh *m = nof_mesh_new(2);
    assert_non_null(m);
    double p[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3, 2, 0.5};
    for (int i = 0; i < 9; i++)
        assert_int_equal(nof_mesh_add_point(m, p + 2 * i, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL), 0);
    for (int i = 0; i < 4; i++) {
        nof_idx s[2] = {i, (i + 1) % 4};
        assert_int_equal(nof_mesh_add_boundary(m, s, 10, 5, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    }
    for (int i = 0; i < 4; i++) {
        nof_idx s[2] = {4 + (i + 1) % 4, 4 + i}; /* clockwise: the ring on its left */
        assert_int_equal(nof_mesh_add_boundary(m, s, 20, 5, NOF_NONE, NOF_BF_GEOMETRY, NULL), 0);
    }
    double seed[2] = {0.5, 0.5}, hole[2] = {2, 2};
    assert_int_equal(nof_mesh_add_seed(m, seed, 5), 0);
    assert_int_equal(nof_mesh_add_seed(m, hole, NOF_NONE), 0);
    return m;
}

static void test_labels_and_export(void **state)
{
    (void)state;
    nof_mesh *m = ring_mesh();
    nof_dt2 *dt = NULL;
    char msg[256];
    assert_int_equal(dt2_import_mesh(m, 0, &dt, msg, sizeof msg), 0);
    assert_int_equal(dt2_locked_edges(dt, NULL, NULL, 0), 8);
    nof_idx unused = -1;
    assert_int_equal(dt2_label_regions(dt, 1, m->seed_xyz, m->seed_region, m->nseeds, -7, &unused), 0);
    assert_int_equal(unused, 0);
    /* split an outer segment and an inner one by inserting points on them */
    double on_outer[2] = {2, 0}, on_inner[2] = {3, 2};
    nof_dt2_insert_info info;
    assert_int_equal(dt2_insert(dt, on_outer, NOF_NONE, &info), 0);
    assert_int_equal(info.split_tag, 0);
    assert_int_equal(dt2_insert(dt, on_inner, NOF_NONE, &info), 0);
    assert_int_equal(info.split_tag, 5);
    assert_consistent(dt, 1);
    assert_int_equal(dt2_export_mesh(dt, m, NOF_DT2_EXPORT_BOUNDARY), 0);
    assert_int_equal(m->np, 11);
    assert_true(m->pflags[9] & NOF_PF_STEINER);
    assert_true(m->pflags[9] & NOF_PF_BOUNDARY);
    assert_int_equal(m->nb, 10);
    double area = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        assert_int_equal(m->eregion[t], 5);
        double s = nof_mesh_element_measure(m, t);
        assert_true(s > 0);
        area += s;
    }
    assert_true(area > 12 - 1e-12 && area < 12 + 1e-12);
    assert_int_equal(m->adj_valid, 1);
    /* adjacency equals the host's rebuild; lock bits sit on boundary faces */
    nof_mesh *c = nof_mesh_clone(m);
    assert_non_null(c);
    assert_int_equal(nof_mesh_build_adjacency(c), 0);
    for (nof_idx k = 0; k < 3 * m->ne; k++)
        assert_int_equal(m->adj[k], c->adj[k]);
    nof_idx nlocked = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        for (int f = 0; f < 3; f++)
            if (m->elock[t] & (1u << f)) {
                nlocked++;
                assert_int_equal(m->adj[3 * t + f], NOF_NONE); /* every constraint borders the exterior or hole */
            }
    assert_int_equal(nlocked, 10);
    /* sub-segments keep marker, regions and orientation */
    int n10 = 0, n20 = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        assert_int_equal(m->bregion[2 * j], 5);
        assert_int_equal(m->bregion[2 * j + 1], NOF_NONE);
        n10 += m->bmarker[j] == 10;
        n20 += m->bmarker[j] == 20;
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        /* the region lies on the left: the element containing a->b is counter-clockwise */
        int found = 0;
        for (nof_idx t = 0; t < m->ne && !found; t++)
            for (int f = 0; f < 3; f++)
                if (m->elem[3 * t + (f + 1) % 3] == a && m->elem[3 * t + (f + 2) % 3] == b)
                    found = 1;
        assert_true(found);
    }
    assert_int_equal(n10, 5);
    assert_int_equal(n20, 5);
    nof_mesh_free(c);
    dt2_destroy(dt);
    nof_mesh_free(m);
}

/* A point just inside a boundary segment: the box corner outside connects to it across
 * the segment, whose recovery must then flip an edge of a box corner. */
static void test_import_recovers_across_box(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    double p[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.01, 0.5, 1e-9, 0.25};
    for (int i = 0; i < 6; i++)
        assert_int_equal(nof_mesh_add_point(m, p + 2 * i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    for (int i = 0; i < 4; i++) {
        nof_idx s[2] = {i, (i + 1) % 4};
        assert_int_equal(nof_mesh_add_boundary(m, s, 1, 1, NOF_NONE, 0, NULL), 0);
    }
    nof_dt2 *dt = NULL;
    char msg[256];
    int rc = dt2_import_mesh(m, 0, &dt, msg, sizeof msg);
    if (rc)
        fail_msg("%s", msg);
    assert_true(has_locked_edge(dt, 3, 0, 3));
    assert_consistent(dt, 1);
    assert_int_equal(dt2_label_regions(dt, 1, NULL, NULL, 0, 1, NULL), 0);
    assert_int_equal(dt2_export_mesh(dt, m, 0), 0);
    double area = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        area += nof_mesh_element_measure(m, t);
    assert_true(fabs(area - 1) < 1e-12);
    dt2_destroy(dt);
    nof_mesh_free(m);
}

static void test_import_errors(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    double p[] = {0, 0, 2, 2, 2, 0, 0, 2};
    for (int i = 0; i < 4; i++)
        assert_int_equal(nof_mesh_add_point(m, p + 2 * i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    nof_idx s1[2] = {0, 1}, s2[2] = {2, 3};
    assert_int_equal(nof_mesh_add_boundary(m, s1, 1, 0, 0, 0, NULL), 0);
    assert_int_equal(nof_mesh_add_boundary(m, s2, 1, 0, 0, 0, NULL), 0);
    nof_dt2 *dt = (nof_dt2 *)1;
    char msg[256];
    assert_int_equal(dt2_import_mesh(m, 0, &dt, msg, sizeof msg), NOF_EGEOM);
    assert_null(dt);
    assert_non_null(strstr(msg, "crosses"));
    /* only locked entities: none, so no crossing */
    assert_int_equal(dt2_import_mesh(m, NOF_DT2_IMPORT_LOCKED_ONLY, &dt, msg, sizeof msg), 0);
    assert_int_equal(dt2_locked_edges(dt, NULL, NULL, 0), 0);
    dt2_destroy(dt);
    nof_mesh_free(m);
}

static void test_diametral_search(void **state)
{
    (void)state;
    int n = 800;
    double *xy = random_points(n, 31);
    nof_dt2 *dt = build(xy, n);
    nof_idx *out = malloc(sizeof *out * (size_t)n);
    rng_state = 3;
    for (int s = 0; s < 40; s++) {
        nof_idx a = (nof_idx)(urand() * n), b = (nof_idx)(urand() * n);
        if (a == b)
            continue;
        nof_idx k = dt2_diametral_intruders(dt, a, b, out, n);
        nof_idx want = 0;
        for (nof_idx v = 0; v < n; v++)
            if (v != a && v != b && nof_in_diametral(2, xy + 2 * a, xy + 2 * b, xy + 2 * v) > 0) {
                assert_true(want < k);
                assert_int_equal(out[want], v);
                want++;
            }
        assert_int_equal(k, want);
    }
    free(out);
    dt2_destroy(dt);
    free(xy);
}

/* Midpoints of a slanted constraint are rarely exactly on it: insert_on_edge splits the
 * edge topologically anyway; repeated splitting keeps a locked chain. */
static void test_insert_on_edge(void **state)
{
    (void)state;
    double q[] = {0, 0, 3, 1, 1, 3, 0.3, 2.9, 2.5, -1};
    nof_dt2 *dt = build(q, 5);
    int rc0 = dt2_insert_segment(dt, 0, 2, 4);
    if (rc0)
        fail_msg("%s", dt2_error(dt));
    nof_idx a = 0, b = 2;
    for (int k = 0; k < 30; k++) {
        const double *pa = dt2_vertex_xy(dt, a), *pb = dt2_vertex_xy(dt, b);
        double mid[2] = {pa[0] + (pb[0] - pa[0]) / 3, pa[1] + (pb[1] - pa[1]) / 3};
        nof_dt2_insert_info info;
        int rc = dt2_insert_on_edge(dt, a, b, mid, &info);
        if (rc) /* the segment became too short for a third of it to be representable */
            break;
        assert_int_equal(info.split_a, a);
        assert_int_equal(info.split_b, b);
        assert_int_equal(info.split_tag, 4);
        assert_true(has_locked_edge(dt, a, info.vertex, 4));
        assert_true(has_locked_edge(dt, info.vertex, b, 4));
        b = info.vertex;
        assert_consistent(dt, 1);
    }
    assert_int_equal(dt2_locked_edges(dt, NULL, NULL, 0) >= 20, 1);
    double far[2] = {2.5, 2.5};
    assert_int_equal(dt2_insert_on_edge(dt, 0, 2, far, NULL), NOF_EINVAL); /* no longer an edge */
    nof_idx h = dt2_find_edge(dt, 1, 2);
    assert_true(h >= 0);
    assert_int_equal(dt2_insert_on_edge(dt, 1, 2, q + 4, NULL), NOF_EGEOM); /* a vertex itself */
    /* hull edge 1-2: a point slightly outside still splits it (flips restore convexity) */
    assert_int_equal(dt2_insert_on_edge(dt, 1, 2, far, NULL), 0);
    assert_consistent(dt, 1);
    dt2_destroy(dt);
}

static void test_table(void **state)
{
    (void)state;
    const nof_dt2_api *k = &nof_dt2_table;
    assert_int_equal(k->struct_size, sizeof(nof_dt2_api));
    nof_dt2 *dt = k->create();
    double q[] = {0, 0, 1, 0, 0, 1};
    assert_int_equal(k->insert_points(dt, q, 3, NULL), 0);
    assert_int_equal(k->check(dt, 1), 0);
    assert_int_equal(k->ntriangles(dt), 4);
    k->destroy(dt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_empty_circles),
        cmocka_unit_test(test_cocircular_grid),
        cmocka_unit_test(test_thin_layers),
        cmocka_unit_test(test_duplicates_and_degenerate),
        cmocka_unit_test(test_insert_cases),
        cmocka_unit_test(test_incremental),
        cmocka_unit_test(test_segment_through_vertices),
        cmocka_unit_test(test_random_segments),
        cmocka_unit_test(test_random_lattice_segments),
        cmocka_unit_test(test_locked_flips_and_violations),
        cmocka_unit_test(test_point_on_locked_edge),
        cmocka_unit_test(test_cavity_query),
        cmocka_unit_test(test_second_batch),
        cmocka_unit_test(test_random_operations),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_labels_and_export),
        cmocka_unit_test(test_import_recovers_across_box),
        cmocka_unit_test(test_import_errors),
        cmocka_unit_test(test_diametral_search),
        cmocka_unit_test(test_insert_on_edge),
        cmocka_unit_test(test_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
