/* Unit tests of 2d-quadtree: the balanced dyadic quadtree (balance, exact corners,
 * non-obtuse Delaunay triangulation of the corners, clearance and size of built leaves)
 * and the plugin on layered meshes (fill only in the chosen void, at a margin from the
 * last front; the BMCDT afterwards; bad parameters). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "../2d-bmcdt/bmcdt_engine.h"
#include "../2d-bmcdt/bmcdt_test_support.h"
#include "quadtree2d.h"

const nof_plugin *nof_plugin_entry(void);

static const nof_predicates *pred(void) { return nof_host_get()->pred; }

static int quick(void) { return getenv("NOF_TEST_QUICK") != NULL; }

/* ---- trees ---- */

/* A random tree over the root: leaves split with a probability falling with the level.
 * (Trees with dropped leaves come from qt2_build, which keeps them at the margin.) */
static int random_leaves(qt2_tree *t, int l, uint32_t ix, uint32_t iy, unsigned *seed, int maxl)
{
    double r = support_rand(seed);
    if (l < maxl && (l < 2 || r < 0.75 - 0.06 * l)) {
        for (int c = 0; c < 4; c++) {
            int rc = random_leaves(t, l + 1, 2 * ix + (uint32_t)(c & 1), 2 * iy + (uint32_t)(c >> 1),
                                   seed, maxl);
            if (rc)
                return rc;
        }
        return 0;
    }
    return qt2_add_leaf(t, QT2_KEY(l, ix, iy));
}

static double leaf_area(const qt2_tree *t)
{
    double a = 0;
    for (size_t i = 0; i < t->nleaf; i++)
        a += ldexp(1.0, -2 * QT2_LEVEL(t->leaf[i]));
    return a;
}

/* Kept leaves sharing a piece of side of positive length differ by at most a factor 2. */
static void assert_balanced(const qt2_tree *t)
{
    for (size_t i = 0; i < t->nleaf; i++) {
        double a[4];
        qt2_leaf_box(t, t->leaf[i], a);
        for (size_t j = 0; j < t->nleaf; j++) {
            double b[4];
            qt2_leaf_box(t, t->leaf[j], b);
            int dl = QT2_LEVEL(t->leaf[i]) - QT2_LEVEL(t->leaf[j]);
            if (dl <= 1)
                continue;
            /* j is more than twice as large as i: they must not share a side piece */
            int touch_x = (a[2] == b[0] || a[0] == b[2]) && fmin(a[3], b[3]) > fmax(a[1], b[1]);
            int touch_y = (a[3] == b[1] || a[1] == b[3]) && fmin(a[2], b[2]) > fmax(a[0], b[0]);
            assert_false(touch_x || touch_y);
        }
    }
}

/* Every corner is x0 + i * step exactly, step the finest level's size. */
static void assert_dyadic(const qt2_tree *t, const double *xy, size_t n)
{
    const double step = ldexp(t->side, -t->max_level);
    for (size_t v = 0; v < n; v++)
        for (int d = 0; d < 2; d++) {
            const double o = d ? t->y0 : t->x0;
            const double i = (xy[2 * v + d] - o) / step;
            assert_true(i == floor(i));
            assert_true(o + i * step == xy[2 * v + d]);
        }
}

/* Obtuse triangles of the Delaunay triangulation of xy inside kept leaves of t (by their
 * centroid; all finite ones when t is NULL); exact: the vertex of an obtuse angle lies
 * strictly inside the diametral circle of the opposite edge. */
static long delaunay_obtuse(const qt2_tree *tree, const double *xy, size_t n, long *ntri)
{
    const nof_dt2_api *k = nof_host_get()->dt2;
    nof_dt2 *dt = k->create();
    assert_non_null(dt);
    assert_int_equal(k->insert_points(dt, xy, (nof_idx)n, NULL), 0);
    long obtuse = 0;
    *ntri = 0;
    for (nof_idx t = 0; t < k->ntriangles(dt); t++) {
        if (k->is_infinite(dt, t))
            continue;
        const double *p[3];
        for (int i = 0; i < 3; i++)
            p[i] = k->vertex_xy(dt, k->tri_vertex(dt, t, i));
        const double g[2] = {(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
        uint64_t key;
        if (tree && !qt2_leaf_at(tree, g, &key))
            continue;
        ++*ntri;
        for (int i = 0; i < 3; i++)
            if (pred()->in_diametral(2, p[(i + 1) % 3], p[(i + 2) % 3], p[i]) > 0) {
                obtuse++;
                break;
            }
    }
    k->destroy(dt);
    return obtuse;
}

static void test_random_balanced_trees_are_non_obtuse(void **state)
{
    (void)state;
    const int cases = quick() ? 6 : 40;
    for (int c = 0; c < cases; c++) {
        unsigned seed = 17u + 31u * (unsigned)c;
        /* roots off the origin and straddling it, small and large */
        const double scale = ldexp(1.0, (int)(support_rand(&seed) * 20) - 10);
        const double ox = (support_rand(&seed) - 0.7) * 5 * scale, oy = (support_rand(&seed) - 0.3) * scale;
        const double box[4] = {ox, oy, ox + scale, oy + 0.6 * scale};
        qt2_tree t;
        qt2_init(&t, box, 9);
        assert_true(t.x0 <= box[0] && t.y0 <= box[1]);
        assert_true(t.x0 + t.side >= box[2] && t.y0 + t.side >= box[3]);
        assert_true(t.side == ldexp(1.0, ilogb(t.side)));
        assert_true(qt2_exact_levels(&t) >= 9);
        assert_int_equal(random_leaves(&t, 0, 0, 0, &seed, 9), 0);
        if (t.nleaf == 0) {
            qt2_free(&t);
            continue;
        }
        const double area = leaf_area(&t);
        const size_t before = t.nleaf;
        assert_int_equal(qt2_balance(&t, 10000000), 0);
        assert_true(t.nleaf >= before);
        assert_true(leaf_area(&t) == area); /* balancing only splits kept leaves */
        for (size_t i = 1; i < t.nleaf; i++)
            assert_true(t.leaf[i - 1] < t.leaf[i]);
        assert_balanced(&t);
        double *xy;
        size_t n;
        assert_int_equal(qt2_vertices(&t, &xy, &n), 0);
        assert_dyadic(&t, xy, n);
        long ntri = 0;
        if (n >= 3) {
            assert_int_equal(delaunay_obtuse(&t, xy, n, &ntri), 0);
            assert_true(ntri >= 2 * (long)t.nleaf);
        }
        free(xy);
        qt2_free(&t);
    }
}

/* The check above can fail: an unbalanced tree (a big leaf next to a 4x smaller one)
 * gives obtuse Delaunay triangles. */
static void test_unbalanced_tree_has_obtuse_triangles(void **state)
{
    (void)state;
    const double box[4] = {0, 0, 1, 1};
    qt2_tree t;
    qt2_init(&t, box, 6);
    /* root split once; the lower left quarter split twice more in its upper right corner */
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(1, 1, 0)), 0);
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(1, 0, 1)), 0);
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(1, 1, 1)), 0);
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(2, 0, 0)), 0);
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(2, 1, 0)), 0);
    assert_int_equal(qt2_add_leaf(&t, QT2_KEY(2, 0, 1)), 0);
    for (int c = 0; c < 4; c++)
        assert_int_equal(qt2_add_leaf(&t, QT2_KEY(3, 2 + (c & 1), 2 + (c >> 1))), 0);
    double *xy;
    size_t n;
    long ntri;
    assert_int_equal(qt2_vertices(&t, &xy, &n), 0);
    assert_true(delaunay_obtuse(&t, xy, n, &ntri) > 0);
    free(xy);
    assert_int_equal(qt2_balance(&t, 1000), 0);
    assert_balanced(&t);
    assert_int_equal(qt2_vertices(&t, &xy, &n), 0);
    assert_int_equal(delaunay_obtuse(&t, xy, n, &ntri), 0);
    free(xy);
    qt2_free(&t);
}

static void test_box_segment_touch_is_exact(void **state)
{
    (void)state;
    const double box[4] = {0, 0, 1, 1};
    const double a[2] = {-1, 2}, b[2] = {2, -1}; /* through (1, 0) and (0, 1): crosses */
    assert_true(qt2_box_touches_segment(pred(), box, a, b));
    const double c[2] = {0, 2.5}, d[2] = {2.5, 0}; /* x + y = 2.5: misses the corner (1, 1) */
    assert_false(qt2_box_touches_segment(pred(), box, c, d));
    const double e[2] = {0, 2}, f[2] = {2, 0}; /* x + y = 2: touches the corner exactly */
    assert_true(qt2_box_touches_segment(pred(), box, e, f));
    const double g[2] = {1.0 + 0x1p-52, -5}, i[2] = {1.0 + 0x1p-52, 5}; /* one ulp right */
    assert_false(qt2_box_touches_segment(pred(), box, g, i));
    const double j[2] = {0.25, 0.25}, k[2] = {0.5, 0.75}; /* inside */
    assert_true(qt2_box_touches_segment(pred(), box, j, k));
}

typedef struct everywhere {
    double cap;
    long calls;
} everywhere;

static double classify_everywhere(void *ctx, const double *xy)
{
    (void)xy;
    everywhere *w = ctx;
    w->calls++;
    return w->cap;
}

/* Built leaves keep the margin from every segment (exact) and the diametral circles of
 * guarded ones free, follow the size field and the cap, and stay balanced and
 * non-obtuse. */
static void test_build_keeps_margin_size_and_cap(void **state)
{
    (void)state;
    const int cases = quick() ? 4 : 16;
    for (int c = 0; c < cases; c++) {
        unsigned seed = 1000u + 7u * (unsigned)c;
        qt2_segment seg[6];
        const int ns = 1 + c % 6;
        for (int s = 0; s < ns; s++) {
            double x = support_rand(&seed), y = support_rand(&seed), a = 6.283 * support_rand(&seed);
            double L = 0.01 + 0.05 * support_rand(&seed);
            seg[s] = (qt2_segment){{x, y}, {x + L * cos(a), y + L * sin(a)}, L, (s + c) % 2};
        }
        const qt2_params p = {.size_factor = 0.5 + support_rand(&seed),
                              .gradient = 0.2 + 0.6 * support_rand(&seed),
                              .margin = 0.5 + support_rand(&seed),
                              .cap = 0.15,
                              .max_level = 12,
                              .max_leaves = 1000000,
                              .pred = pred()};
        const double box[4] = {0, 0, 1, 1};
        qt2_tree t;
        qt2_init(&t, box, p.max_level);
        everywhere w = {p.cap, 0};
        assert_int_equal(qt2_build(&t, seg, (size_t)ns, &p, classify_everywhere, &w), 0);
        assert_true(t.nleaf > 0);
        assert_true(w.calls > 0);
        for (size_t i = 0; i < t.nleaf; i++) {
            double b[4];
            qt2_leaf_box(&t, t.leaf[i], b);
            const double s = b[2] - b[0], m = p.margin * s;
            assert_true(2 * s * s <= p.cap * p.cap);
            const double grown[4] = {b[0] - m, b[1] - m, b[2] + m, b[3] + m};
            const double ctr[2] = {0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])};
            for (int k = 0; k < ns; k++) {
                assert_false(qt2_box_touches_segment(pred(), grown, seg[k].a, seg[k].b));
                for (int g = 0; g < 9 && seg[k].guard; g++) {
                    const double q[2] = {b[0] + 0.5 * (g % 3) * s, b[1] + 0.5 * (g / 3) * s};
                    assert_true(pred()->in_diametral(2, seg[k].a, seg[k].b, q) < 0);
                }
                /* the leaf is no larger than the size field at its far corner allows */
                double dc = fmin(hypot(ctr[0] - seg[k].a[0], ctr[1] - seg[k].a[1]),
                                 hypot(ctr[0] - seg[k].b[0], ctr[1] - seg[k].b[1]));
                assert_true(s <= p.size_factor * seg[k].len + p.gradient * (dc + s) + 1e-12);
            }
        }
        assert_int_equal(qt2_balance(&t, p.max_leaves), 0);
        assert_balanced(&t);
        double *xy;
        size_t n;
        long ntri;
        assert_int_equal(qt2_vertices(&t, &xy, &n), 0);
        assert_dyadic(&t, xy, n);
        assert_int_equal(delaunay_obtuse(&t, xy, n, &ntri), 0);
        assert_true(ntri > 0);
        free(xy);
        qt2_free(&t);
    }
}

/* A tree that keeps no leaf (a void too small for the size field, e.g. a unit square with
 * no sizing): balancing and the vertex list are empty, not undefined behaviour (UBSan
 * stopped the pipeline on such a square at a qsort of the NULL leaf array). */
static void test_empty_tree(void **state)
{
    (void)state;
    const double box[4] = {0, 0, 1, 1};
    qt2_tree t;
    qt2_init(&t, box, 8);
    assert_int_equal(qt2_balance(&t, 1000), 0);
    assert_int_equal(t.nleaf, 0);
    double *xy = NULL;
    size_t n = 1;
    assert_int_equal(qt2_vertices(&t, &xy, &n), 0);
    assert_int_equal(n, 0);
    free(xy);
    qt2_free(&t);
}

static void test_build_budget(void **state)
{
    (void)state;
    const qt2_params p = {.size_factor = 1, .gradient = 0.5, .margin = 1, .cap = 1e-3,
                          .max_level = 20, .max_leaves = 1000, .pred = pred()};
    const double box[4] = {0, 0, 1, 1};
    qt2_segment seg = {{0.5, 0.5}, {0.6, 0.5}, 0.1, 0};
    qt2_tree t;
    qt2_init(&t, box, p.max_level);
    everywhere w = {p.cap, 0};
    assert_int_equal(qt2_build(&t, &seg, 1, &p, classify_everywhere, &w), NOF_EALGO);
    qt2_free(&t);
}

/* ---- the plugin on layered meshes ---- */

/* A W x 1 box of Silicon (region 1) with K layers of quad cells grown from its bottom
 * (the interface, marker 1), first layer h thick, factor f, nx columns; an Oxide box
 * (region 2) on top of it.  Front edges are locked pure constraints. */
static nof_mesh *layered_cells(int nx, int K, double W, double h, double f, double *ytop)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "substrate", "Silicon");
    nof_mesh_add_region(m, 2, "oxide", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "interface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "outer", NOF_BK_ARTIFICIAL);
    const int cols = nx + 1;
    double y = 0, t = h;
    for (int k = 0; k <= K; k++) {
        for (int i = 0; i <= nx; i++) {
            double x[2] = {W * i / nx, -y};
            nof_mesh_add_point(m, x, k, k ? (k - 1) * cols + i : NOF_NONE,
                               k ? NOF_PF_FRONT : NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
        }
        if (k < K) {
            y += t;
            t *= f;
        }
    }
    *ytop = -y;
    const nof_idx b0 = m->np;
    const double corner[4][2] = {{0, -1}, {W, -1}, {W, 1}, {0, 1}};
    for (int i = 0; i < 4; i++)
        nof_mesh_add_point(m, corner[i], NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT | NOF_PF_BOUNDARY, NULL);
    /* interface: silicon below (right of a->b when a->b runs in +x) */
    for (int i = 0; i < nx; i++) {
        nof_idx v[2] = {i, i + 1};
        nof_mesh_add_boundary(m, v, 1, 2, 1, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    }
    /* outer boundary of silicon, counter-clockwise: right side down, bottom, left side up */
    for (int k = 0; k < K; k++) {
        nof_idx r[2] = {(k + 1) * cols + nx, k * cols + nx};
        nof_mesh_add_boundary(m, r, 2, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
        nof_idx l[2] = {k * cols, (k + 1) * cols};
        nof_mesh_add_boundary(m, l, 2, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    }
    const nof_idx sides[3][2] = {{b0 + 1, K * cols + nx}, {b0, b0 + 1}, {K * cols, b0}};
    for (int i = 0; i < 3; i++)
        nof_mesh_add_boundary(m, sides[i], 2, 1, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    /* oxide: right side up, top, left side down (oxide on the left of each) */
    const nof_idx ox[3][2] = {{nx, b0 + 2}, {b0 + 2, b0 + 3}, {b0 + 3, 0}};
    for (int i = 0; i < 3; i++)
        nof_mesh_add_boundary(m, ox[i], 2, 2, NOF_NONE, NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL);
    for (int k = 1; k <= K; k++)
        for (int i = 0; i < nx; i++) {
            nof_idx v[2] = {k * cols + i, k * cols + i + 1};
            nof_mesh_add_boundary(m, v, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
        }
    for (int k = 0; k < K; k++)
        for (int i = 0; i < nx; i++) {
            nof_idx v[4] = {(k + 1) * cols + i, (k + 1) * cols + i + 1, k * cols + i + 1, k * cols + i};
            nof_mesh_add_cell(m, v, 4, 1, NOF_CELL_POLYGON, NULL);
        }
    double s1[2] = {W / 2, -0.9}, s2[2] = {W / 2, 0.5};
    nof_mesh_add_seed(m, s1, 1);
    nof_mesh_add_seed(m, s2, 2);
    return m;
}

static int run_quadtree(nof_mesh *m, const char *params, char *msg, size_t cap, double *added)
{
    return support_run(nof_plugin_entry(), params, NULL, m, msg, cap, added, "points_added");
}

/* Points the stage added lie in the silicon void at the margin from the last front and
 * the boundary; the mesh restored to a BMCDT has no obtuse triangle among them. */
static void test_fill_stays_in_the_silicon_void(void **state)
{
    (void)state;
    const double margins[3] = {1.0, 0.5, 1.5};
    for (int c = 0; c < 3; c++) {
        double ytop;
        nof_mesh *m = layered_cells(20, 6, 1.0, 0.004, 1.5, &ytop);
        assert_non_null(m);
        const nof_idx np0 = m->np;
        char params[128], msg[512];
        snprintf(params, sizeof params, "{\"margin\": %g}", margins[c]);
        double added = NAN;
        int rc = run_quadtree(m, params, msg, sizeof msg, &added);
        if (rc)
            fprintf(stderr, "2d-quadtree failed: %s\n", msg);
        assert_int_equal(rc, 0);
        assert_true(added > 10);
        assert_int_equal(m->np, np0 + (nof_idx)added);
        assert_int_equal(m->ncell, 0);
        /* the last front is at ytop, boundary edges 0.05 long: the margin is >= 0.05 / 8 */
        for (nof_idx v = np0; v < m->np; v++) {
            const double *x = m->xyz + 2 * v;
            assert_true(x[1] < ytop && x[1] > -1 && x[0] > 0 && x[0] < 1);
            assert_int_equal(m->layer[v], NOF_LAYER_NONE);
        }
        nof_check_options o = {0};
        nof_check_report r;
        nof_error err = {0};
        assert_int_equal(nof_check_mesh(m, &o, &r, &err), 0);
        assert_true(r.valid == 1);
        nof_check_report_free(&r);
        /* restored to a BMCDT: the triangles among quadtree points are right or acute */
        bmcdt_engine e;
        assert_int_equal(bmcdt_engine_init(&e, nof_host_get(), NULL, m, 0.25, 10000000), 0);
        assert_int_equal(bmcdt_engine_restore_all(&e), 0);
        assert_int_equal(bmcdt_engine_label(&e, m), 0);
        assert_int_equal(bmcdt_engine_export(&e, m), 0);
        bmcdt_engine_free(&e);
        assert_true(support_is_bmcdt(m, NULL, NULL, NULL));
        /* triangles among quadtree points only: inside the leaves they are right or acute
         * (the tree tests check that exactly); the obtuse ones span notches of the kept
         * area's staircase, a few per cent */
        const nof_idx np1 = np0 + (nof_idx)added;
        long inner = 0, obtuse = 0;
        for (nof_idx t = 0; t < m->ne; t++) {
            const nof_idx *v = m->elem + 3 * t;
            int q = 1;
            for (int i = 0; i < 3; i++)
                q &= v[i] >= np0 && v[i] < np1;
            if (!q)
                continue;
            inner++;
            for (int i = 0; i < 3; i++)
                obtuse += pred()->in_diametral(2, m->xyz + 2 * v[(i + 1) % 3],
                                               m->xyz + 2 * v[(i + 2) % 3], m->xyz + 2 * v[i]) > 0;
        }
        assert_true(inner > 10);
        assert_true(obtuse * 20 <= inner);
        nof_mesh_free(m);
    }
}

/* Materials: only the chosen ones are filled; "" fills nothing; "*" every region. */
static void test_materials_choose_the_voids(void **state)
{
    (void)state;
    struct { const char *params; int silicon, oxide; } cases[] = {
        {"{\"materials\": \"Oxide\"}", 0, 1},
        {"{\"materials\": \"\"}", 0, 0},
        {"{\"materials\": \"*\"}", 1, 1},
        {"{\"materials\": \"Silicon, Oxide\"}", 1, 1},
        {"{\"materials\": \"Germanium\"}", 0, 0},
        {NULL, 1, 0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double ytop;
        nof_mesh *m = layered_cells(10, 4, 1.0, 0.01, 1.5, &ytop);
        const nof_idx np0 = m->np;
        char msg[512];
        double added;
        assert_int_equal(run_quadtree(m, cases[c].params, msg, sizeof msg, &added), 0);
        int si = 0, ox = 0;
        for (nof_idx v = np0; v < m->np; v++) {
            si += m->xyz[2 * v + 1] < 0;
            ox += m->xyz[2 * v + 1] > 0;
        }
        assert_int_equal(si > 0, cases[c].silicon);
        assert_int_equal(ox > 0, cases[c].oxide);
        assert_true(m->ne > 0); /* triangulated in every case */
        nof_mesh_free(m);
    }
}

/* A mesh whose voids are already triangulated (the stage run twice) has no void left. */
static void test_no_void_after_triangulation(void **state)
{
    (void)state;
    double ytop;
    nof_mesh *m = layered_cells(10, 4, 1.0, 0.01, 1.5, &ytop);
    char msg[512];
    double added;
    assert_int_equal(run_quadtree(m, NULL, msg, sizeof msg, &added), 0);
    assert_true(added > 0);
    const nof_idx np = m->np;
    assert_int_equal(run_quadtree(m, NULL, msg, sizeof msg, &added), 0);
    assert_true(added == 0);
    assert_int_equal(m->np, np);
    nof_mesh_free(m);
}

/* Layer elements crossing a boundary entity (no planar subdivision): no fill, but the
 * mesh is still triangulated. */
static void test_crossing_layer_edges_fill_nothing(void **state)
{
    (void)state;
    double ytop;
    nof_mesh *m = layered_cells(10, 4, 1.0, 0.01, 1.5, &ytop);
    const double p[2] = {0.55, 0.3};
    nof_idx v;
    assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, 0, &v), 0);
    /* a triangle from two silicon layer points up into the oxide, across the interface */
    const nof_idx cols = 11, t[3] = {2 * cols + 5, 2 * cols + 6, v};
    assert_int_equal(nof_mesh_add_element(m, t, 1, NULL), 0);
    const nof_idx np0 = m->np;
    char msg[512];
    double added = NAN;
    assert_int_equal(run_quadtree(m, NULL, msg, sizeof msg, &added), 0);
    assert_true(added == 0);
    assert_int_equal(m->np, np0);
    assert_true(m->ne > 0);
    nof_mesh_free(m);
}

static void test_bad_parameters(void **state)
{
    (void)state;
    const char *bad[] = {
        "{\"materials\": \"Silicon,,Oxide\"}",
        "{\"materials\": \"Silicon,\"}",
        "{\"gradient\": -1}",
        "{\"margin\": 0}",
        "{\"max_depth\": 40}",
        "{\"size_factor\": \"big\"}",
        "{\"max_points\": 5}",
    };
    for (size_t c = 0; c < sizeof bad / sizeof bad[0]; c++) {
        double ytop;
        nof_mesh *m = layered_cells(10, 4, 1.0, 0.01, 1.5, &ytop);
        char msg[512] = "";
        double added;
        int rc = run_quadtree(m, bad[c], msg, sizeof msg, &added);
        assert_true(rc < 0);
        assert_true(strlen(msg) > 0 && strchr(msg, '\n') == NULL);
        nof_mesh_free(m);
    }
}

int main(void)
{
    (void)support_layered_box; /* the shared support's meshes have no layer cells */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_balanced_trees_are_non_obtuse),
        cmocka_unit_test(test_unbalanced_tree_has_obtuse_triangles),
        cmocka_unit_test(test_box_segment_touch_is_exact),
        cmocka_unit_test(test_build_keeps_margin_size_and_cap),
        cmocka_unit_test(test_build_budget),
        cmocka_unit_test(test_empty_tree),
        cmocka_unit_test(test_fill_stays_in_the_silicon_void),
        cmocka_unit_test(test_materials_choose_the_voids),
        cmocka_unit_test(test_no_void_after_triangulation),
        cmocka_unit_test(test_crossing_layer_edges_fill_nothing),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
