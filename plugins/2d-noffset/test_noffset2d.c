/* Unit tests of 2d-noffset: node creation, the ADT, the exact conflict tests, each growth
 * rule on a constructed case, and a randomized stress test of the flow
 * 2d-noffset -> 2d-triangulation (the latter loaded from the build tree). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "noffset2d_boxes.h"
#include "noffset2d_geom.h"
#include "noffset2d_image.h"
#include "noffset2d_testutil.h"
#include "predicates/predicates.h"

const nof_plugin *nof_plugin_entry(void);

static const nof_predicates *P(void) { return &nof_predicates_table; }

/* ---------------------------------------------------------------- node creation */

static void test_shift_straight_and_parallel_lines(void **state)
{
    (void)state;
    double n[2] = {0, 1}, s[2];
    noffset2d_shift(n, n[0] == 0 ? 0.25 : 0, n, 0.25, s);
    assert_true(fabs(s[0]) < 1e-15 && fabs(s[1] - 0.25) < 1e-15);
    /* 90 degree corner: the parallel-lines solution alone (w_av = 0 at |kappa| = 1) puts
     * the image at distance h1 from the first edge and h2 from the second */
    double n1[2] = {0, 1}, n2[2] = {-1, 0};
    noffset2d_shift(n1, 0.1, n2, 0.3, s);
    assert_true(fabs(s[0] * n1[0] + s[1] * n1[1] - 0.1) < 1e-14);
    assert_true(fabs(s[0] * n2[0] + s[1] * n2[1] - 0.3) < 1e-14);
    /* 30 degree turn, equal thickness: exact parallel lines */
    double a = M_PI / 6, m2[2] = {-sin(a), cos(a)};
    noffset2d_shift(n1, 0.2, m2, 0.2, s);
    assert_true(fabs(s[0] * n1[0] + s[1] * n1[1] - 0.2) < 1e-14);
    assert_true(fabs(s[0] * m2[0] + s[1] * m2[1] - 0.2) < 1e-14);
}

static void test_shift_continuous_as_normals_become_parallel(void **state)
{
    (void)state;
    /* h1 != h2: the parallel-lines solution diverges as the angle -> 0; the weighted
     * shift must tend to the normal average (h1 + h2) / 2 n and vary continuously */
    double n1[2] = {0, 1}, s[2], prev[2] = {0, 0};
    (void)prev;
    double sav = 0.5 * (0.1 + 0.2);
    for (int k = 0; k <= 40; k++) {
        double a = k == 40 ? 0 : ldexp(1.0, -k); /* 1 rad down to 1e-12 rad, then 0 */
        double n2[2] = {-sin(a), cos(a)};
        noffset2d_shift(n1, 0.1, n2, 0.2, s);
        assert_true(isfinite(s[0]) && isfinite(s[1]));
        assert_true(hypot(s[0], s[1]) < 1.0);
        /* below 1e-3 rad the shift is within 10 angle * |s_av| of the average */
        if (k >= 10)
            assert_true(hypot(s[0], s[1] - sav) <= 10 * (a > 0 ? a : 0) * sav + 1e-15);
        prev[0] = s[0];
        prev[1] = s[1];
    }
    assert_true(fabs(s[0]) < 1e-12 && fabs(s[1] - sav) < 1e-12);
    /* tiny angle: within 1e-6 of the average */
    double n2[2] = {-sin(1e-7), cos(1e-7)};
    noffset2d_shift(n1, 0.1, n2, 0.2, s);
    assert_true(hypot(s[0], s[1] - sav) < 1e-6);
}

static void test_corner_rule(void **state)
{
    (void)state;
    double o[2] = {-1, 0}, p[2] = {0, 0};
    /* region on the left of o->p->q; a right turn by t gives an interior angle pi + t */
    double q270[2] = {0, -1}, q300[2] = {-0.5, -0.8660254037844386}, q200[2] = {1, -0.36};
    assert_false(noffset2d_corner_exceeds_270(P(), o, p, q270)); /* exactly 3 pi / 2 */
    assert_true(noffset2d_corner_exceeds_270(P(), o, p, q300));
    assert_false(noffset2d_corner_exceeds_270(P(), o, p, q200));
    double img[3][2];
    assert_int_equal(noffset2d_node_images(P(), o, p, q300, 0.1, 0.1, 1, img), 2);
    /* one image per normal: (0, 0.1) for o->p and the normal of p->q */
    assert_true(fabs(img[0][0]) < 1e-15 && fabs(img[0][1] - 0.1) < 1e-15);
    assert_true(fabs(img[1][0] * 0.5 - img[1][1] * 0.8660254037844386 + 0) < 1 &&
                fabs(hypot(img[1][0], img[1][1]) - 0.1) < 1e-15);
    assert_int_equal(noffset2d_node_images(P(), o, p, q300, 0.1, 0.1, 0, img), 1);
    assert_int_equal(noffset2d_node_images(P(), o, p, q270, 0.1, 0.1, 1, img), 1);
    /* beyond 7 pi / 4 a third image on the outer bisector; a slit tip in any layer */
    double q330[2] = {-0.8660254037844386, -0.5}, back[2] = {-2, 0};
    assert_int_equal(noffset2d_node_images(P(), o, p, q330, 0.1, 0.1, 1, img), 3);
    assert_true(img[1][0] > 0.09 && fabs(img[1][1]) < 0.05); /* ahead, away from both edges */
    assert_true(noffset2d_corner_exceeds_270(P(), o, p, back));
    assert_int_equal(noffset2d_node_images(P(), o, p, back, 0.1, 0.1, 0, img), 3);
    assert_true(fabs(img[1][0] - 0.1) < 1e-15 && fabs(img[1][1]) < 1e-15);
    /* a chain end moves along its one normal */
    assert_int_equal(noffset2d_node_images(P(), o, p, NULL, 0.3, 0, 0, img), 1);
    assert_true(fabs(img[0][0]) < 1e-15 && fabs(img[0][1] - 0.3) < 1e-15);
}

/* ---------------------------------------------------------------- ADT */

typedef struct hits {
    int32_t n;
    int32_t v[4096];
} hits;

static int collect(void *ctx, int32_t item)
{
    hits *h = ctx;
    h->v[h->n++] = item;
    return 0;
}

static const double (*stored_box)[4]; /* the boxes of test_boxes_match_brute_force */

/* the boxed query: every item comes with the box it was stored with */
static int collect_boxed(void *ctx, int32_t item, const double *box)
{
    assert_memory_equal(box, stored_box[item], 4 * sizeof *box);
    return collect(ctx, item);
}

static int cmp_i32(const void *a, const void *b)
{
    int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return (x > y) - (x < y);
}

static void test_boxes_match_brute_force(void **state)
{
    (void)state;
    srand(7);
    double lo[2] = {0, 0}, hi[2] = {1, 1};
    noffset2d_boxes *t = noffset2d_boxes_new(lo, hi);
    assert_non_null(t);
    enum { N = 3000 };
    static double box[N][4];
    for (int i = 0; i < N; i++) {
        double x = rand() / (double)RAND_MAX, y = rand() / (double)RAND_MAX;
        double w = (i % 7 == 0 ? 0.3 : 0.02) * rand() / RAND_MAX, h = 0.02 * rand() / RAND_MAX;
        if (i % 3 == 0) /* thin layer elements, graded over four orders of magnitude */
            h = w * pow(10.0, -4.0 * rand() / RAND_MAX);
        if (i % 11 == 0) /* many boxes with one centre */
            x = y = 0.5;
        if (i % 97 == 0)
            x += 1.5; /* outside the root cell */
        if (i % 50 == 0)
            w = h = 0; /* points */
        box[i][0] = x;
        box[i][1] = y;
        box[i][2] = x + w;
        box[i][3] = y + h;
        assert_int_equal(noffset2d_boxes_insert(t, box[i], i), 0);
    }
    assert_int_equal(noffset2d_boxes_size(t), N);
    stored_box = (const double (*)[4])box;
    static hits a, b, c;
    for (int q = 0; q < 400; q++) {
        double x = rand() / (double)RAND_MAX * 1.2 - 0.1, y = rand() / (double)RAND_MAX;
        double qb[4] = {x, y, x + 0.05 * (q % 5), y + 0.05 * (q % 3)};
        if (q % 40 == 0) /* a query box touching a stored one exactly */
            memcpy(qb, box[q], sizeof qb);
        a.n = b.n = c.n = 0;
        assert_int_equal(noffset2d_boxes_query(t, qb, collect, &a), 0);
        assert_int_equal(noffset2d_boxes_query_boxed(t, qb, collect_boxed, &c), 0);
        assert_int_equal(a.n, c.n); /* the same items in the same order */
        assert_memory_equal(a.v, c.v, (size_t)a.n * sizeof *a.v);
        for (int i = 0; i < N; i++)
            if (box[i][0] <= qb[2] && box[i][1] <= qb[3] && box[i][2] >= qb[0] &&
                box[i][3] >= qb[1])
                b.v[b.n++] = i;
        qsort(a.v, (size_t)a.n, sizeof *a.v, cmp_i32);
        assert_int_equal(a.n, b.n);
        assert_memory_equal(a.v, b.v, (size_t)a.n * sizeof *a.v);
    }
    noffset2d_boxes_free(t);
}

/* ---------------------------------------------------------------- exact conflicts */

static void test_conflicts(void **state)
{
    (void)state;
    double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, 0}, d[2] = {0.5, 1}, e[2] = {2, 0};
    double f[2] = {1, 1};
    /* T-touch: c on a-b */
    assert_true(noffset2d_seg_seg_conflict(P(), a, 0, b, 1, c, 2, d, 3));
    /* shared endpoint, not collinear: fine */
    assert_false(noffset2d_seg_seg_conflict(P(), a, 0, b, 1, b, 1, f, 5));
    /* shared endpoint, collinear overlap */
    assert_true(noffset2d_seg_seg_conflict(P(), a, 0, b, 1, a, 0, c, 2));
    /* shared endpoint, collinear, opposite directions: fine */
    double g[2] = {-1, 0};
    assert_false(noffset2d_seg_seg_conflict(P(), a, 0, b, 1, a, 0, g, 6));
    /* disjoint collinear */
    assert_false(noffset2d_seg_seg_conflict(P(), a, 0, c, 2, b, 1, e, 4));
    /* the same coordinates under another id is a conflict */
    assert_true(noffset2d_seg_seg_conflict(P(), a, 0, c, 2, c, 9, d, 3));
    /* triangles: sharing an edge on opposite sides fine, on the same side not */
    const double *t1[3] = {a, b, f};
    nof_idx i1[3] = {0, 1, 5};
    double below[2] = {0.5, -1}, above[2] = {0.5, 2};
    const double *t2[3] = {b, a, below};
    nof_idx i2[3] = {1, 0, 7};
    assert_false(noffset2d_tri_tri_conflict(P(), t1, i1, t2, i2));
    const double *t3[3] = {a, b, above};
    nof_idx i3[3] = {0, 1, 8};
    assert_true(noffset2d_tri_tri_conflict(P(), t1, i1, t3, i3));
    /* a small triangle strictly inside another */
    double p1[2] = {0.6, 0.1}, p2[2] = {0.8, 0.1}, p3[2] = {0.8, 0.3};
    const double *t4[3] = {p1, p2, p3};
    nof_idx i4[3] = {10, 11, 12};
    assert_true(noffset2d_tri_tri_conflict(P(), t1, i1, t4, i4));
    /* a segment inside a triangle, and one along its edge */
    const double *s1[2] = {p1, p2};
    nof_idx j1[2] = {10, 11};
    assert_true(noffset2d_tri_seg_conflict(P(), t1, i1, s1, j1));
    const double *s2[2] = {a, b};
    nof_idx j2[2] = {0, 1};
    assert_false(noffset2d_tri_seg_conflict(P(), t1, i1, s2, j2));
    const double *s3[2] = {a, e};
    nof_idx j3[2] = {0, 4};
    assert_true(noffset2d_tri_seg_conflict(P(), t1, i1, s3, j3));
}

/* ---------------------------------------------------------------- growth rules */

/* one rectangle region "bulk" (id 1) [0, w] x [0, hgt], bottom marker 1 ("base") in
 * `pieces` edges, top marker 3 ("lid"), sides marker 2 ("wall") */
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

/* runs 2d-noffset (figures into fig[] when given) then 2d-triangulation, and checks the
 * result against the input geometry; returns 1 when valid and conforming with the
 * geometry's area */
static int flow(nof_mesh *m, const char *np, const char *sizing, double area,
                const char *const *keys, double *fig, int keep_layers_only)
{
    nof_mesh *g = nof_mesh_clone(m);
    int rc;
    nof_stage *st = tu_run(nof_plugin_entry(), m, np, sizing, &rc);
    if (st && keys)
        for (int k = 0; keys[k]; k++)
            fig[k] = nof_stage_figure(st, keys[k]);
    nof_stage_destroy(st);
    int ok = rc == 0;
    if (ok && !keep_layers_only) {
        const nof_plugin *tri = tu_load("2d-triangulation");
        ok = tri != NULL;
        if (ok) {
            st = tu_run(tri, m, NULL, sizing, &rc);
            nof_stage_destroy(st);
            ok = rc == 0 && tu_valid_conforming(m, g);
            if (ok && area > 0 && fabs(tu_area(m, NOF_NONE) - area) > 1e-9 * area) {
                fprintf(stderr, "area %.17g, expected %.17g\n", tu_area(m, NOF_NONE), area);
                ok = 0;
            }
        }
    }
    nof_mesh_free(g);
    return ok;
}

/* the full test (vertex in triangle, edge pairs), without the separating-line shortcut */
static int tri_tri_reference(const double *const t[3], const nof_idx it[3],
                             const double *const u[3], const nof_idx iu[3])
{
    for (int i = 0; i < 3; i++) {
        int t_in_u = it[i] == iu[0] || it[i] == iu[1] || it[i] == iu[2];
        int u_in_t = iu[i] == it[0] || iu[i] == it[1] || iu[i] == it[2];
        if (!t_in_u && noffset2d_point_in_closed_triangle(P(), u, t[i]))
            return 1;
        if (!u_in_t && noffset2d_point_in_closed_triangle(P(), t, u[i]))
            return 1;
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (noffset2d_seg_seg_conflict(P(), t[i], it[i], t[(i + 1) % 3], it[(i + 1) % 3],
                                           u[j], iu[j], u[(j + 1) % 3], iu[(j + 1) % 3]))
                return 1;
    return 0;
}

/* triangles on a small integer grid (many collinear and coincident points, shared
 * vertices and edges by id, both orientations): the shortcut never changes the answer */
static void test_tri_tri_shortcut_matches_full_test(void **state)
{
    (void)state;
    srand(11);
    double pts[25][2];
    for (int i = 0; i < 25; i++) {
        pts[i][0] = i % 5;
        pts[i][1] = i / 5;
    }
    int conflicts = 0;
    for (int n = 0; n < 20000; n++) {
        nof_idx it[3], iu[3];
        for (int k = 0; k < 3; k++) {
            it[k] = rand() % 25;
            iu[k] = rand() % 25;
        }
        if (rand() % 2) /* a shared edge */
            iu[0] = it[0], iu[1] = it[1];
        else if (rand() % 2) /* a shared vertex */
            iu[0] = it[0];
        if (it[0] == it[1] || it[1] == it[2] || it[0] == it[2] || iu[0] == iu[1] ||
            iu[1] == iu[2] || iu[0] == iu[2])
            continue;
        const double *t[3] = {pts[it[0]], pts[it[1]], pts[it[2]]};
        const double *u[3] = {pts[iu[0]], pts[iu[1]], pts[iu[2]]};
        int want = tri_tri_reference(t, it, u, iu);
        assert_int_equal(noffset2d_tri_tri_conflict(P(), t, it, u, iu), want);
        assert_int_equal(noffset2d_tri_tri_conflict(P(), u, iu, t, it), want);
        conflicts += want;
    }
    assert_true(conflicts > 1000); /* both answers were exercised */
}

static void test_straight_front_thickness(void **state)
{
    (void)state;
    nof_mesh *m = rectangle(4, 2, 20, 8);
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.5, \"maxlevel\": 6,"
                         " \"terminateline\": 100, \"hglob\": 0.2},"
                         " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]}]}";
    nof_mesh *layers = nof_mesh_clone(m);
    assert_true(flow(layers, NULL, sizing, 0, NULL, NULL, 1));
    int seen[7] = {0}, walls = 0;
    for (nof_idx i = m->np; i < layers->np; i++) {
        int k = layers->layer[i];
        nof_idx p = layers->parent[i];
        assert_true(k >= 1 && k <= 6);
        assert_true(p >= 0 && p < i);
        assert_true(layers->pflags[i] & NOF_PF_FRONT);
        const double *x = &layers->xyz[2 * i], *px = &layers->xyz[2 * p];
        if (x[0] == 0 || x[0] == 4) {
            walls++; /* the chain ends slid up the walls, exactly on them */
            assert_int_equal(layers->pflags[i], NOF_PF_FRONT | NOF_PF_BOUNDARY);
            continue;
        }
        /* layer k: total thickness hloc (f^k - 1) / (f - 1), on the growth line of p */
        double y = 0.01 * (pow(1.5, k) - 1) / 0.5;
        assert_true(fabs(x[1] - y) <= 1e-9 * y);
        assert_true(x[0] == px[0]);
        assert_int_equal(p < m->np ? 0 : layers->layer[p], k - 1);
        seen[k]++;
    }
    for (int k = 1; k <= 6; k++)
        assert_true(seen[k] == 19);
    assert_int_equal(walls, 12);
    /* the layer edges are locked constraints; the walls were split by the sliding ends */
    int locked = 0;
    for (nof_idx j = m->nb; j < layers->nb; j++) {
        if (layers->bmarker[j] == 2) {
            assert_int_equal(layers->bflags[j], NOF_BF_GEOMETRY);
            continue;
        }
        assert_int_equal(layers->bmarker[j], NOF_NONE);
        assert_int_equal(layers->bflags[j], NOF_BF_FRONT | NOF_BF_LOCKED);
        assert_int_equal(layers->bregion[2 * j], 1);
        locked++;
    }
    assert_int_equal(locked, 6 * 20);
    nof_mesh_free(layers);
    assert_true(flow(m, NULL, sizing, 8.0, NULL, NULL, 0));
    nof_mesh_free(m);
}

/* square domain [-2, 2]^2 (region 1 "outside") around an island (region 2 "island"),
 * the island's boundary (marker 1 "iface") growing outwards */
static nof_mesh *island(const double (*v)[2], int n, int pieces, nof_idx *corner)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "outside", "Silicon");
    nof_mesh_add_region(m, 2, "island", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "outer", NOF_BK_ARTIFICIAL);
    nof_idx sq[4] = {tu_point(m, -2, -2), tu_point(m, 2, -2), tu_point(m, 2, 2), tu_point(m, -2, 2)};
    tu_loop(m, sq, 4, 2, 1, NOF_NONE, 8);
    nof_idx iv[16];
    for (int i = 0; i < n; i++)
        corner[i] = iv[i] = tu_point(m, v[i][0], v[i][1]);
    tu_loop(m, iv, n, 1, 2, 1, pieces); /* counter-clockwise: island on the left */
    double s1[2] = {-1.9, 1.9}, s2[2] = {0, 0};
    for (int i = 0; i < n; i++) {
        s2[0] += v[i][0] / n;
        s2[1] += v[i][1] / n;
    }
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    return m;
}

static int images_of(const nof_mesh *m, nof_idx p, int layer)
{
    int n = 0;
    for (nof_idx i = 0; i < m->np; i++)
        if (m->parent[i] == p && m->layer[i] == layer)
            n++;
    return n;
}

static void test_corner_beyond_270_gets_two_images(void **state)
{
    (void)state;
    const char *sizing = "{\"global\": {\"hloc\": 0.02, \"factor\": 1.3, \"maxlevel\": 5,"
                         " \"hglob\": 0.2}, \"interfaces\": [{\"boundary\": \"iface\","
                         " \"sides\": [\"outside\"]}]}";
    /* equilateral triangle: the outside sees 300 degrees at each corner */
    const double tri[3][2] = {{-0.5, -0.4}, {0.5, -0.4}, {0, -0.4 + 0.8660254037844386}};
    nof_idx corner[4];
    nof_mesh *m = island(tri, 3, 5, corner);
    nof_mesh *g = nof_mesh_clone(m);
    static const char *const keys[] = {"corner_triangles", NULL};
    double fig[1];
    assert_true(flow(m, NULL, sizing, 16.0, keys, fig, 0));
    assert_true(fig[0] == 3);
    for (int k = 0; k < 3; k++)
        assert_int_equal(images_of(m, corner[k], 1), 2);
    nof_mesh_free(m);
    nof_mesh_free(g);
    /* a square island: exactly 270 degrees, one image each */
    const double sq[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
    m = island(sq, 4, 5, corner);
    assert_true(flow(m, NULL, sizing, 16.0, keys, fig, 0));
    assert_true(fig[0] == 0);
    for (int k = 0; k < 4; k++)
        assert_int_equal(images_of(m, corner[k], 1), 1);
    nof_mesh_free(m);
}

static void test_twist_collapses_into_triangles(void **state)
{
    (void)state;
    /* fronts grow into an equilateral triangle from all sides: the layers converge at the
     * 60 degree corners and their quadrilaterals twist */
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "wedge", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "side", NOF_BK_CONTACT);
    nof_idx v[3] = {tu_point(m, 0, 0), tu_point(m, 1, 0), tu_point(m, 0.5, 0.8660254037844386)};
    tu_loop(m, v, 3, 1, 1, NOF_NONE, 25);
    double s[2] = {0.5, 0.3};
    nof_mesh_add_seed(m, s, 1);
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.2, \"maxlevel\": 30,"
                         " \"hglob\": 0.04}, \"interfaces\": [{\"boundary\": \"side\","
                         " \"sides\": [\"wedge\"]}]}";
    static const char *const keys[] = {"collapses", "max_layer", NULL};
    double fig[2];
    assert_true(flow(m, NULL, sizing, 0.5 * 0.8660254037844386, keys, fig, 0));
    assert_true(fig[0] > 0);
    assert_true(fig[1] >= 5);
    nof_mesh_free(m);
}

/* Layer quadrilaterals (cells of 4 points, none on a wall or an input corner) whose
 * Delaunay diagonal leaves an obtuse triangle (a vertex strictly inside the diametral
 * circle of the opposite edge), decided exactly; a cocircular one counts when either
 * diagonal does. */
static int obtuse_quads(const nof_mesh *m, int *quads)
{
    int bad = 0;
    *quads = 0;
    for (nof_idx c = 0; c < m->ncell; c++) {
        nof_idx o = m->cell_off[c];
        if (m->cell_off[c + 1] - o != 4)
            continue;
        const double *v[4];
        int end = 0;
        for (int k = 0; k < 4; k++) {
            nof_idx p = m->cell_verts[o + k];
            v[k] = &m->xyz[2 * p];
            end |= (m->pflags[p] & NOF_PF_INPUT) ||
                   (m->layer[p] > 0 && (m->pflags[p] & NOF_PF_BOUNDARY));
        }
        if (end)
            continue;
        (*quads)++;
        /* the Delaunay diagonal: v0-v2 unless v3 is inside the circle of v0 v1 v2 */
        double in = P()->incircle(v[0], v[1], v[2], v[3]);
        if (P()->orient2d(v[0], v[1], v[2]) < 0)
            in = -in;
        int obtuse[2] = {0, 0};
        for (int d = 0; d < 2; d++) /* diagonal v[d]-v[d+2] */
            for (int t = 0; t < 2; t++) {
                const double *tri[3] = {v[d], v[(d + 1 + 2 * t) % 4], v[(d + 2) % 4]};
                for (int j = 0; j < 3; j++)
                    obtuse[d] |= P()->in_diametral(2, tri[(j + 1) % 3], tri[(j + 2) % 3], tri[j]) > 0;
            }
        bad += in > 0 ? obtuse[1] : in < 0 ? obtuse[0] : obtuse[0] || obtuse[1];
    }
    return bad;
}

/* leg_tilt: on a straight front off the axes (a rectangle turned by 0.4 rad) the
 * perpendicular legs of normal offsetting make right angles that rounding turns obtuse
 * about every second time, and on a bent front (a 16-gon island, 22.5 degrees at its
 * corners, layers of aspect angle 28 degrees) every trapezoid keeps one obtuse corner;
 * leaning the
 * legs by half the aspect angle leaves no layer quadrilateral (away from walls and input
 * corners) whose Delaunay diagonal makes an obtuse triangle, and the layers stay valid and
 * conforming. */
static void test_leg_tilt_no_obtuse_quads(void **state)
{
    (void)state;
    const char *strip = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.3, \"maxlevel\": 8,"
                        " \"terminateline\": 100, \"hglob\": 0.2},"
                        " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]}]}";
    const char *ring = "{\"global\": {\"hloc\": 0.05, \"factor\": 1.2, \"maxlevel\": 5,"
                       " \"terminateline\": 100, \"hglob\": 0.3},"
                       " \"interfaces\": [{\"boundary\": \"iface\", \"sides\": [\"outside\"]}]}";
    double v[16][2];
    for (int i = 0; i < 16; i++) {
        v[i][0] = 0.7 * cos(2 * M_PI * (i + 0.3) / 16);
        v[i][1] = 0.7 * sin(2 * M_PI * (i + 0.3) / 16);
    }
    for (int shape = 0; shape < 2; shape++) {
        int bad[2], quads[2];
        for (int t = 0; t < 2; t++) {
            nof_idx corner[16];
            nof_mesh *m = shape ? island((const double (*)[2])v, 16, 3, corner)
                                : rectangle(4, 2, 20, 8);
            if (!shape) { /* turned by 0.4 rad about the origin, seed included */
                const double c = cos(0.4), s = sin(0.4);
                for (nof_idx i = 0; i < m->np; i++) {
                    double *x = &m->xyz[2 * i], x0 = x[0];
                    x[0] = c * x0 - s * x[1];
                    x[1] = s * x0 + c * x[1];
                }
                double *x = m->seed_xyz, x0 = x[0];
                x[0] = c * x0 - s * x[1];
                x[1] = s * x0 + c * x[1];
            }
            const char *sizing = shape ? ring : strip;
            nof_mesh *g = nof_mesh_clone(m);
            int rc;
            nof_stage *st = tu_run(nof_plugin_entry(), m, t ? "{\"leg_tilt\": 0.5}" : NULL,
                                   sizing, &rc);
            nof_stage_destroy(st);
            assert_int_equal(rc, 0);
            bad[t] = obtuse_quads(m, &quads[t]);
            assert_true(quads[t] > 100);
            const nof_plugin *tri = tu_load("2d-triangulation");
            assert_non_null(tri);
            st = tu_run(tri, m, NULL, sizing, &rc);
            nof_stage_destroy(st);
            assert_int_equal(rc, 0);
            assert_true(tu_valid_conforming(m, g));
            nof_mesh_free(g);
            nof_mesh_free(m);
        }
        fprintf(stderr, "shape %d: obtuse quadrilaterals %d of %d upright, %d of %d leaning\n",
                shape, bad[0], quads[0], bad[1], quads[1]);
        assert_true(bad[0] > quads[0] / 10);
        assert_int_equal(bad[1], 0);
    }
}

static void test_terminateline_pentagons(void **state)
{
    (void)state;
    nof_mesh *m = rectangle(4, 3, 80, 8);
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.3, \"maxlevel\": 16,"
                         " \"terminateline\": 3, \"hglob\": 0.05},"
                         " \"interfaces\": [{\"boundary\": \"base\", \"sides\": [\"bulk\"]}]}";
    static const char *const keys[] = {"terminated_lines", NULL};
    double fig[1];
    nof_mesh *layers = nof_mesh_clone(m);
    assert_true(flow(layers, NULL, sizing, 0, keys, fig, 1));
    assert_true(fig[0] > 10);
    int pent = 0;
    for (nof_idx c = 0; c < layers->ncell; c++) {
        nof_idx o = layers->cell_off[c], n = layers->cell_off[c + 1] - o;
        if (n != 5)
            continue;
        const nof_idx *v = &layers->cell_verts[o];
        int on_wall = 0;
        for (int k = 0; k < 5; k++)
            on_wall |= layers->xyz[2 * v[k]] == 0 || layers->xyz[2 * v[k]] == 4;
        if (on_wall)
            continue; /* a chain end sliding up a wall past a wall vertex */
        /* L P R R' L': the base points lie on the previous layer, never in the rigid ones */
        int top_layer = layers->layer[v[3]];
        assert_true(top_layer > 3);
        assert_int_equal(layers->layer[v[4]], top_layer);
        /* the merge criteria: L'R' not longer than maxedgelength (none given: any), and
         * the angle L'PR' below pi / 2 */
        const double *P1 = &layers->xyz[2 * v[1]], *L1 = &layers->xyz[2 * v[4]],
                     *R1 = &layers->xyz[2 * v[3]];
        assert_true((L1[0] - P1[0]) * (R1[0] - P1[0]) + (L1[1] - P1[1]) * (R1[1] - P1[1]) > 0);
        pent++;
    }
    assert_true(pent > 10);
    nof_mesh_free(layers);
    assert_true(flow(m, NULL, sizing, 12.0, NULL, NULL, 0));
    nof_mesh_free(m);
}

static void test_head_on_collision_in_thin_channel(void **state)
{
    (void)state;
    /* both long sides of a 0.2 thick channel grow; unhindered, 30 layers would reach
     * 11.8: the fronts must stop where they meet */
    nof_mesh *m = rectangle(4, 0.2, 40, 40);
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.2, \"maxlevel\": 30,"
                         " \"hglob\": 0.1}, \"interfaces\": ["
                         "{\"boundary\": \"base\", \"sides\": [\"bulk\"]},"
                         "{\"boundary\": \"lid\", \"sides\": [\"bulk\"]}]}";
    static const char *const keys[] = {"max_layer", "stopped_edges", NULL};
    double fig[2];
    nof_idx np0 = m->np;
    nof_mesh *g = nof_mesh_clone(m);
    assert_true(flow(m, NULL, sizing, 0.8, keys, fig, 0));
    assert_true(fig[0] < 30 && fig[0] >= 3);
    assert_true(fig[1] > 0);
    /* the lower front stays below the upper one */
    double low_max = 0, up_min = 1;
    for (nof_idx i = np0; i < m->np; i++) {
        nof_idx r = i;
        while (m->parent[r] != NOF_NONE)
            r = m->parent[r];
        double y = m->xyz[2 * i + 1];
        assert_true(y > 0 && y < 0.2);
        if (m->xyz[2 * r + 1] == 0 && y > low_max)
            low_max = y;
        if (m->xyz[2 * r + 1] == 0.2 && y < up_min)
            up_min = y;
    }
    assert_true(low_max < up_min);
    nof_mesh_free(g);
    nof_mesh_free(m);
}

static void test_subdivide_transition(void **state)
{
    (void)state;
    /* the left half of the bottom subdivides twice, the right half not: the layers are
     * cut into 4 / 2 / 1 slices, neighbours one level apart */
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "bulk", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "fine", NOF_BK_CONTACT);
    nof_mesh_add_boundary_info(m, 2, "wall", NOF_BK_ARTIFICIAL);
    nof_mesh_add_boundary_info(m, 3, "coarse", NOF_BK_CONTACT);
    nof_idx a = tu_point(m, 0, 0), b = tu_point(m, 2, 0), c = tu_point(m, 4, 0),
            d = tu_point(m, 4, 2), e = tu_point(m, 0, 2);
    tu_segment(m, a, b, 1, 1, NOF_NONE, 10);
    tu_segment(m, b, c, 3, 1, NOF_NONE, 10);
    tu_segment(m, c, d, 2, 1, NOF_NONE, 4);
    tu_segment(m, d, e, 2, 1, NOF_NONE, 8);
    tu_segment(m, e, a, 2, 1, NOF_NONE, 4);
    double s[2] = {2, 1};
    nof_mesh_add_seed(m, s, 1);
    const char *sizing = "{\"global\": {\"hloc\": 0.02, \"factor\": 1.3, \"maxlevel\": 4,"
                         " \"hglob\": 0.2}, \"interfaces\": ["
                         "{\"boundary\": \"fine\", \"subdivide\": 2, \"sides\": [\"bulk\"]},"
                         "{\"boundary\": \"coarse\", \"sides\": [\"bulk\"]}]}";
    nof_mesh *layers = nof_mesh_clone(m);
    assert_true(flow(layers, NULL, sizing, 0, NULL, NULL, 1));
    /* points on the growth line of each bottom node in layer 1: 1 image + 2^level - 1 */
    int prev = -1, maxjump = 0, seen4 = 0, seen2 = 0, seen1 = 0;
    for (int i = 1; i < 20; i++) {
        double x = 0.2 * i;
        nof_idx p = NOF_NONE;
        for (nof_idx k = 0; k < m->np; k++)
            if (m->xyz[2 * k + 1] == 0 && fabs(m->xyz[2 * k] - x) < 1e-12)
                p = k;
        assert_true(p != NOF_NONE);
        int n = images_of(layers, p, 1);
        assert_true(n == 1 || n == 2 || n == 4);
        seen4 += n == 4;
        seen2 += n == 2;
        seen1 += n == 1;
        if (prev > 0) {
            int j = n > prev ? n / prev : prev / n;
            if (j > maxjump)
                maxjump = j;
        }
        prev = n;
    }
    assert_true(seen4 > 0 && seen2 > 0 && seen1 > 0);
    assert_true(maxjump <= 2);
    /* the first sub-layer on the fine side is hloc / 4 thick */
    int found = 0;
    for (nof_idx i = m->np; i < layers->np; i++)
        if (layers->xyz[2 * i] > 0.3 && layers->xyz[2 * i] < 1.5 &&
            fabs(layers->xyz[2 * i + 1] - 0.005) < 1e-12)
            found++;
    assert_true(found > 0);
    nof_mesh_free(layers);
    assert_true(flow(m, NULL, sizing, 8.0, NULL, NULL, 0));
    nof_mesh_free(m);
}

static void test_slit_grows_on_both_sides(void **state)
{
    (void)state;
    /* a crack from the middle of the bottom to the centre of a square: the region lies on
     * both sides of it, and its tip is a 360 degree corner */
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "bulk", "Silicon");
    nof_mesh_add_boundary_info(m, 1, "crack", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "rim", NOF_BK_ARTIFICIAL);
    nof_idx a = tu_point(m, 0, 0), b = tu_point(m, 1, 0), c = tu_point(m, 2, 0),
            d = tu_point(m, 2, 2), e = tu_point(m, 0, 2), tip = tu_point(m, 1, 1);
    tu_segment(m, a, b, 2, 1, NOF_NONE, 5);
    tu_segment(m, b, c, 2, 1, NOF_NONE, 5);
    tu_segment(m, c, d, 2, 1, NOF_NONE, 10);
    tu_segment(m, d, e, 2, 1, NOF_NONE, 10);
    tu_segment(m, e, a, 2, 1, NOF_NONE, 10);
    tu_segment(m, b, tip, 1, 1, 1, 10);
    double s[2] = {0.4321, 1.2345};
    nof_mesh_add_seed(m, s, 1);
    const char *sizing = "{\"global\": {\"hloc\": 0.01, \"factor\": 1.3, \"maxlevel\": 8},"
                         " \"interfaces\": [{\"boundary\": \"crack\", \"sides\": [\"bulk\"]}]}";
    static const char *const keys[] = {"corner_triangles", "cells", NULL};
    double fig[2];
    assert_true(flow(m, NULL, sizing, 4.0, keys, fig, 0));
    /* the tip (2 pi) gets three images: one per normal and one ahead on the bisector */
    assert_true(fig[0] == 1 && fig[1] > 100);
    assert_int_equal(images_of(m, tip, 1), 3);
    nof_mesh_free(m);
}

/* ---------------------------------------------------------------- stress */

static double urand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffffff) / (double)0x1000000;
}

/* polygon star-shaped around the origin (angular gaps below pi keep the origin inside):
 * simple by construction.  The stress domains are such a polygon (region "outer") with
 * none, one or two star-shaped islands (region "inner") inside its largest disc around
 * the origin. */
static int star(unsigned *s, int n, double rmin, double rmax, double (*v)[2])
{
    double ang[64];
    for (int i = 0; i < n; i++)
        ang[i] = 2 * M_PI * (i + 0.3 + 0.4 * urand(s)) / n;
    for (int i = 0; i < n; i++) {
        double r = rmin + (rmax - rmin) * urand(s);
        if (urand(s) < 0.15) /* axis-aligned or repeated radii: right angles and collinear runs */
            r = rmax;
        v[i][0] = r * cos(ang[i]);
        v[i][1] = r * sin(ang[i]);
    }
    return n;
}

static double shoelace(const double (*v)[2], int n)
{
    double a = 0;
    for (int i = 0; i < n; i++)
        a += v[i][0] * v[(i + 1) % n][1] - v[i][1] * v[(i + 1) % n][0];
    return 0.5 * a;
}

static void test_random_polygons_stress(void **state)
{
    (void)state;
    int cases = getenv("NOF_TEST_QUICK") ? 60 : 1000;
    unsigned seed = 12345;
    static const char *const sides[4] = {"[]", "[\"outer\"]", "[\"inner\"]", "[\"outer\", \"inner\"]"};
    static const char *const stress_keys[] = {"collapses", "terminated_lines", "corner_triangles",
                                              "split_edges", "near_misses", "stopped_edges",
                                              "cells", NULL};
    double total[7] = {0};
    for (int k = 0; k < cases; k++) {
        double ov[64][2], iv[64][2];
        int no = star(&seed, 3 + (int)(urand(&seed) * 28), 0.4, 1.0, ov);
        int nested = urand(&seed) < 0.7;
        /* the island must fit inside the outer polygon's largest disc around the origin */
        double dmin = 1;
        for (int i = 0; i < no; i++) {
            double o[2] = {0, 0};
            double dd = noffset2d_point_seg_dist(o, ov[i], ov[(i + 1) % no]);
            if (dd < dmin)
                dmin = dd;
        }
        /* one island around the origin, or two side by side, each star-shaped around
         * its centre inside the disc of radius dmin */
        int twin = nested && urand(&seed) < 0.3;
        nof_mesh *m = nof_mesh_new(2);
        nof_mesh_add_region(m, 1, "outer", "Silicon");
        nof_mesh_add_boundary_info(m, 1, "iface", NOF_BK_INTERFACE);
        nof_mesh_add_boundary_info(m, 2, "rim", NOF_BK_CONTACT);
        nof_idx ids[64];
        for (int i = 0; i < no; i++)
            ids[i] = tu_point(m, ov[i][0], ov[i][1]);
        tu_loop(m, ids, no, 2, 1, NOF_NONE, 1 + (int)(urand(&seed) * 5));
        /* a seed of the outer region on the ray to vertex 1 (a crack may run along the one
         * to vertex 0), beyond the islands' disc */
        double r1 = hypot(ov[1][0], ov[1][1]), f1 = 0.5 * (dmin + r1) / r1;
        double so[2] = {ov[1][0] * f1, ov[1][1] * f1};
        nof_mesh_add_seed(m, so, 1);
        /* or a crack from vertex 0 towards the origin, the region on both sides */
        int crack = !nested && urand(&seed) < 0.4;
        nof_mesh_add_boundary_info(m, 3, "crack", NOF_BK_INTERFACE);
        if (crack) {
            double t = 0.2 + 0.7 * urand(&seed);
            nof_idx tip = tu_point(m, ov[0][0] * (1 - t), ov[0][1] * (1 - t));
            tu_segment(m, 0, tip, 3, 1, 1, 1 + (int)(urand(&seed) * 6));
        }
        if (nested)
            nof_mesh_add_region(m, 2, "inner", "Oxide");
        for (int isl = 0; nested && isl < (twin ? 2 : 1); isl++) {
            double cx = twin ? (isl ? 0.5 : -0.5) * dmin : 0, rmax = twin ? 0.45 * dmin : 0.9 * dmin;
            int ni = star(&seed, 3 + (int)(urand(&seed) * 20), 0.2 * rmax, rmax, iv);
            for (int i = 0; i < ni; i++)
                ids[i] = tu_point(m, cx + iv[i][0], iv[i][1]);
            tu_loop(m, ids, ni, 1, 2, 1, 1 + (int)(urand(&seed) * 5));
            double si[2] = {cx, 0};
            nof_mesh_add_seed(m, si, 2);
        }
        double area = shoelace((const double (*)[2])ov, no);
        char sizing[1024];
        double hloc = 0.002 + 0.05 * urand(&seed), factor = 1.05 + 0.55 * urand(&seed);
        int maxlevel = 1 + (int)(urand(&seed) * 25), tl = (int)(urand(&seed) * 5);
        int sub = urand(&seed) < 0.3 ? (int)(urand(&seed) * 3) : 0;
        double mel = 0.05 + urand(&seed);
        snprintf(sizing, sizeof sizing,
                 "{\"global\": {\"hloc\": %.17g, \"factor\": %.17g, \"maxlevel\": %d,"
                 " \"terminateline\": %d, \"subdivide\": %d},"
                 " \"regions\": [{\"region\": \"outer\", \"maxedgelength\": %.17g}],"
                 " \"interfaces\": [{\"boundary\": \"crack\", \"sides\": %s},"
                 " {\"boundary\": \"rim\", \"sides\": %s}%s%s%s]}",
                 hloc, factor, maxlevel, tl, sub, mel, urand(&seed) < 0.7 ? "[\"outer\"]" : "[]",
                 urand(&seed) < 0.5 ? "[\"outer\"]" : "[]",
                 nested ? ", {\"boundary\": \"iface\", \"sides\": " : "",
                 nested ? sides[(int)(urand(&seed) * 4)] : "", nested ? "}" : "");
        double fig[7];
        int ok = flow(m, NULL, sizing, area, stress_keys, fig, 0);
        if (!ok)
            fprintf(stderr, "stress case %d failed: %s\n", k, sizing);
        for (int f = 0; f < 7; f++)
            total[f] += fig[f];
        assert_true(ok);
        nof_mesh_free(m);
    }
    /* the random cases exercise every rule */
    for (int f = 0; f < 7; f++)
        assert_true(total[f] > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shift_straight_and_parallel_lines),
        cmocka_unit_test(test_shift_continuous_as_normals_become_parallel),
        cmocka_unit_test(test_corner_rule),
        cmocka_unit_test(test_boxes_match_brute_force),
        cmocka_unit_test(test_conflicts),
        cmocka_unit_test(test_tri_tri_shortcut_matches_full_test),
        cmocka_unit_test(test_straight_front_thickness),
        cmocka_unit_test(test_corner_beyond_270_gets_two_images),
        cmocka_unit_test(test_twist_collapses_into_triangles),
        cmocka_unit_test(test_terminateline_pentagons),
        cmocka_unit_test(test_leg_tilt_no_obtuse_quads),
        cmocka_unit_test(test_head_on_collision_in_thin_channel),
        cmocka_unit_test(test_subdivide_transition),
        cmocka_unit_test(test_slit_grows_on_both_sides),
        cmocka_unit_test(test_random_polygons_stress),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    nof_loader_exit();
    return rc;
}
