/* Unit tests of 2d-thin: the medial-axis mapping on constructed thin layers (straight and
 * concentric faces sampled differently), partners for points that must stay, the
 * deviation limit, and refusals of contradictory blocks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "../2d-boundary/boundary_test_support.h"
#include "2d-thin_match.h"

const nof_plugin *nof_plugin_entry(void);

/* the smallest slack of the re-balancing after matching (2d-thin.c): ratios up to
 * 2 (1 + slack) are accepted, slack reported as the figure balance_slack */
#define THIN_SLACK 1e-3

enum { R_LOWER = 1, R_LAYER = 2, R_UPPER = 3 };
enum { M_SOURCE = 1, M_TARGET = 2, M_BOTTOM = 3, M_TOP = 4, M_SIDES = 5 };

/* A sandwich over x in [0, w]: lower block below the source face y = fs(x), a thin layer
 * up to the target face y = ft(x), an upper block above.  The faces are sampled at the
 * given x values (first 0, last w). */
typedef double (*face_fn)(double x, double param);

static nof_mesh *sandwich(double w, int ns, const double *xs, face_fn fs, int nt,
                          const double *xt, face_fn ft, double param)
{
    double xy[256][2];
    int seg[256][5], np = 0, nseg = 0;
    /* points: source face 0 .. ns-1, target face ns .. ns+nt-1, then four corners */
    for (int i = 0; i < ns; i++) {
        xy[np][0] = xs[i];
        xy[np++][1] = fs(xs[i], param);
    }
    for (int i = 0; i < nt; i++) {
        xy[np][0] = xt[i];
        xy[np++][1] = ft(xt[i], param);
    }
    const int bl = np, br = np + 1, tr = np + 2, tl = np + 3;
    xy[bl][0] = 0, xy[bl][1] = -0.5;
    xy[br][0] = w, xy[br][1] = -0.5;
    xy[tr][0] = w, xy[tr][1] = 0.4;
    xy[tl][0] = 0, xy[tl][1] = 0.4;
    np += 4;
#define SEG(a, b, mk, l, r) (seg[nseg][0] = (a), seg[nseg][1] = (b), seg[nseg][2] = (mk), \
                             seg[nseg][3] = (l), seg[nseg][4] = (r), nseg++)
    for (int i = 0; i + 1 < ns; i++) /* left to right: the layer is above (left) */
        SEG(i, i + 1, M_SOURCE, R_LAYER, R_LOWER);
    for (int i = 0; i + 1 < nt; i++)
        SEG(ns + i, ns + i + 1, M_TARGET, R_UPPER, R_LAYER);
    SEG(bl, br, M_BOTTOM, R_LOWER, NOF_NONE);
    SEG(br, ns - 1, M_SIDES, R_LOWER, NOF_NONE);
    SEG(ns - 1, ns + nt - 1, M_SIDES, R_LAYER, NOF_NONE);
    SEG(ns + nt - 1, tr, M_SIDES, R_UPPER, NOF_NONE);
    SEG(tr, tl, M_TOP, R_UPPER, NOF_NONE);
    SEG(tl, ns, M_SIDES, R_UPPER, NOF_NONE);
    SEG(ns, 0, M_SIDES, R_LAYER, NOF_NONE);
    SEG(0, bl, M_SIDES, R_LOWER, NOF_NONE);
#undef SEG
    nof_mesh *m = support_pslg(np, (const double(*)[2])xy, nseg, (const int(*)[5])seg);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, R_LOWER, "lower", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_region(m, R_LAYER, "layer", "Oxide"), 0);
    assert_int_equal(nof_mesh_add_region(m, R_UPPER, "upper", "PolySilicon"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_SOURCE, "source_face", NOF_BK_INTERFACE), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_TARGET, "target_face", NOF_BK_INTERFACE), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_BOTTOM, "bottom", NOF_BK_CONTACT), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_TOP, "top", NOF_BK_CONTACT), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_SIDES, "sides", NOF_BK_ARTIFICIAL), 0);
    return m;
}

static double flat_source(double x, double p) { (void)x, (void)p; return 0; }
static double flat_target(double x, double p) { (void)x; return p; }
/* concentric arcs around (1, -R): radius R (source) and R + 0.005 (target) */
#define ARC_R 5.0
static double arc_source(double x, double p) { (void)p; return sqrt(ARC_R * ARC_R - (x - 1) * (x - 1)) - ARC_R; }
static double arc_target(double x, double p)
{
    (void)p;
    const double r = ARC_R + 0.005;
    return sqrt(r * r - (x - 1) * (x - 1)) - ARC_R;
}

/* 2d-boundary's job, done with the shared engine: hglob caps and balance. */
static void discretise(nof_mesh *m, const char *sizing)
{
    assert_int_equal(support_discretise(nof_plugin_entry(), m, sizing), 0);
}

static const char *thin_sizing =
    "{\"global\": {\"hglob\": 0.05}, \"thinlayer\": [{\"regions\": [\"lower\", \"layer\", "
    "\"upper\"], \"thickness\": 0.01, \"deviationdist\": 0.001, \"deviationportion\": 0.2, "
    "\"angle\": 10}]}";

static int count_marker_points(const nof_mesh *m, int mk)
{
    char *on = calloc((size_t)m->np, 1);
    int n = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bmarker[j] == mk)
            on[m->bverts[2 * j]] = on[m->bverts[2 * j + 1]] = 1;
    for (nof_idx p = 0; p < m->np; p++)
        n += on[p];
    free(on);
    return n;
}

static void test_flat_layer_matches(void **state)
{
    (void)state;
    const double xs[] = {0, 0.3, 0.7, 1.1, 2}, xt[] = {0, 0.45, 0.9, 1.5, 2};
    nof_mesh *m = sandwich(2, 5, xs, flat_source, 5, xt, flat_target, 0.005);
    discretise(m, thin_sizing);
    nof_mesh *before = nof_mesh_clone(m);
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, 0.01, 1.99, 0.01, NULL) > 1e-3);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), "{\"move_input\": true}", thin_sizing, m, msg, sizeof msg), 0);
    assert_int_equal(support_pslg_conflicts(m), 0);
    assert_int_equal(support_grid_consistent(before, m), 0);
    /* every source point has its partner straight above it, and the faces did not move */
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, 0, 2, 0.01, NULL) < 1e-12);
    assert_true(support_partner_offset(m, M_TARGET, M_SOURCE, 0, 2, 0.01, NULL) < 1e-12);
    assert_int_equal(count_marker_points(m, M_SOURCE), count_marker_points(m, M_TARGET));
    assert_true(support_face_distance(m, before, M_TARGET) < 1e-15);
    assert_true(support_face_distance(before, m, M_TARGET) < 1e-15);
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + THIN_SLACK));
    /* the source face is untouched */
    assert_int_equal(count_marker_points(m, M_SOURCE), count_marker_points(before, M_SOURCE));
    nof_mesh_free(before);
    nof_mesh_free(m);
}

/* With move_input off (the default) the target's input vertices stay and get partners on
 * the source. */
static void test_flat_layer_keeps_inputs(void **state)
{
    (void)state;
    const double xs[] = {0, 0.3, 0.7, 1.1, 2}, xt[] = {0, 0.45, 0.9, 1.5, 2};
    nof_mesh *m = sandwich(2, 5, xs, flat_source, 5, xt, flat_target, 0.005);
    discretise(m, thin_sizing);
    nof_mesh *before = nof_mesh_clone(m);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), "{\"move_input\": false}", thin_sizing, m,
                                 msg, sizeof msg),
                     0);
    assert_int_equal(support_inputs_kept(before, m), 0);
    assert_int_equal(support_pslg_conflicts(m), 0);
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, 0, 2, 0.01, NULL) < 1e-12);
    assert_true(support_partner_offset(m, M_TARGET, M_SOURCE, 0, 2, 0.01, NULL) < 1e-12);
    nof_mesh_free(before);
    nof_mesh_free(m);
}

static void test_concentric_arcs(void **state)
{
    (void)state;
    double xs[41], xt[30];
    for (int i = 0; i <= 40; i++)
        xs[i] = 2.0 * i / 40;
    for (int i = 0; i <= 29; i++)
        xt[i] = 2.0 * i / 29;
    nof_mesh *m = sandwich(2, 41, xs, arc_source, 30, xt, arc_target, 0);
    const char *sizing =
        "{\"global\": {\"hglob\": 0.01}, \"thinlayer\": [{\"regions\": [\"lower\", \"layer\", "
        "\"upper\"], \"thickness\": 0.01, \"deviationdist\": 0.001, \"deviationportion\": 0.2, "
        "\"angle\": 10}]}";
    discretise(m, sizing);
    nof_mesh *before = nof_mesh_clone(m);
    char msg[1024];
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), "{\"move_input\": true}", sizing, m, &err);
    assert_non_null(st);
    assert_int_equal(nof_plugin_entry()->run(nof_host_get(), st, m), 0);
    const double matched = nof_stage_figure(st, "matched");
    const double dev = nof_stage_figure(st, "max_deviation");
    nof_stage_destroy(st);
    (void)msg;
    assert_true(matched >= count_marker_points(before, M_SOURCE) - 2);
    assert_true(dev > 0 && dev <= 0.001);
    assert_int_equal(support_pslg_conflicts(m), 0);
    /* partners within a small fraction of the spacing; geometry within deviationdist */
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, 0.02, 1.98, 0.01, NULL) < 1e-4);
    assert_true(support_face_distance(before, m, M_TARGET) <= 0.001);
    assert_true(support_face_distance(m, before, M_TARGET) <= 0.001);
    assert_true(support_face_distance(m, before, M_SOURCE) < 1e-12);
    nof_mesh_free(before);
    nof_mesh_free(m);
}

/* deviationdist 0 allows no geometry change: the arc's input vertices must stay. */
static void test_deviation_limit_keeps_bends(void **state)
{
    (void)state;
    double xs[21], xt[15];
    for (int i = 0; i <= 20; i++)
        xs[i] = 2.0 * i / 20;
    for (int i = 0; i <= 14; i++)
        xt[i] = 2.0 * i / 14;
    nof_mesh *m = sandwich(2, 21, xs, arc_source, 15, xt, arc_target, 0);
    const char *sizing =
        "{\"global\": {\"hglob\": 0.02}, \"thinlayer\": [{\"regions\": [\"lower\", \"layer\", "
        "\"upper\"], \"thickness\": 0.01, \"deviationdist\": 0, \"deviationportion\": 0.2, "
        "\"angle\": 10}]}";
    discretise(m, sizing);
    nof_mesh *before = nof_mesh_clone(m);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), "{\"move_input\": true}", sizing, m, msg, sizeof msg), 0);
    assert_int_equal(support_inputs_kept(before, m), 0);
    assert_true(support_face_distance(before, m, M_TARGET) < 1e-12);
    assert_int_equal(support_pslg_conflicts(m), 0);
    nof_mesh_free(before);
    nof_mesh_free(m);
}

/* A layer thicker than `thickness` is left alone. */
static void test_thick_layer_untouched(void **state)
{
    (void)state;
    const double xs[] = {0, 0.3, 0.7, 1.1, 2}, xt[] = {0, 0.45, 0.9, 1.5, 2};
    nof_mesh *m = sandwich(2, 5, xs, flat_source, 5, xt, flat_target, 0.05);
    discretise(m, thin_sizing);
    nof_mesh *before = nof_mesh_clone(m);
    char msg[1024];
    assert_int_equal(support_run(nof_plugin_entry(), NULL, thin_sizing, m, msg, sizeof msg), 0);
    assert_int_equal(m->np, before->np);
    assert_int_equal(m->nb, before->nb);
    assert_memory_equal(m->xyz, before->xyz, sizeof(double) * 2 * (size_t)m->np);
    nof_mesh_free(before);
    nof_mesh_free(m);
}

/* A closed thin layer: a ring of width w around a disc (regions: outside square "lower",
 * ring "layer", disc "upper"), its two circles sampled with n_out and n_in vertices. */
static nof_mesh *ring(double r_in, double w, int n_out, int n_in, double phase)
{
    double xy[300][2];
    int seg[300][5], np = 0, nseg = 0;
    const double sq[4][2] = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
    for (int i = 0; i < 4; i++) {
        xy[np][0] = sq[i][0];
        xy[np++][1] = sq[i][1];
    }
    for (int i = 0; i < 4; i++) {
        const int sg[5] = {i, (i + 1) % 4, M_BOTTOM, R_LOWER, NOF_NONE};
        memcpy(seg[nseg++], sg, sizeof sg);
    }
    const int o0 = np;
    for (int i = 0; i < n_out; i++) { /* counter-clockwise: the ring is on the left */
        const double a = 2 * M_PI * i / n_out;
        xy[np][0] = (r_in + w) * cos(a);
        xy[np++][1] = (r_in + w) * sin(a);
    }
    for (int i = 0; i < n_out; i++) {
        const int sg[5] = {o0 + i, o0 + (i + 1) % n_out, M_SOURCE, R_LAYER, R_LOWER};
        memcpy(seg[nseg++], sg, sizeof sg);
    }
    const int i0 = np;
    for (int i = 0; i < n_in; i++) {
        const double a = 2 * M_PI * (i + phase) / n_in;
        xy[np][0] = r_in * cos(a);
        xy[np++][1] = r_in * sin(a);
    }
    for (int i = 0; i < n_in; i++) {
        const int sg[5] = {i0 + i, i0 + (i + 1) % n_in, M_TARGET, R_UPPER, R_LAYER};
        memcpy(seg[nseg++], sg, sizeof sg);
    }
    nof_mesh *m = support_pslg(np, (const double(*)[2])xy, nseg, (const int(*)[5])seg);
    assert_non_null(m);
    assert_int_equal(nof_mesh_add_region(m, R_LOWER, "lower", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_region(m, R_LAYER, "layer", "Oxide"), 0);
    assert_int_equal(nof_mesh_add_region(m, R_UPPER, "upper", "PolySilicon"), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_SOURCE, "source_face", NOF_BK_INTERFACE), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_TARGET, "target_face", NOF_BK_INTERFACE), 0);
    assert_int_equal(nof_mesh_add_boundary_info(m, M_BOTTOM, "bottom", NOF_BK_ARTIFICIAL), 0);
    return m;
}

/* params: the stage's; hglob 0.02.  check_back: also every target point has a partner
 * (with the arc's input vertices kept, re-balancing around the points that stay can add a
 * few unmatched target points on this sharply curved ring, radius / width = 125) */
static void run_closed_ring(const char *params, int check_back)
{
    nof_mesh *m = ring(0.5, 0.004, 80, 57, 0.37);
    const char *sizing =
        "{\"global\": {\"hglob\": 0.02}, \"thinlayer\": [{\"regions\": [\"lower\", \"layer\", "
        "\"upper\"], \"thickness\": 0.01, \"deviationdist\": 0.001, \"deviationportion\": 0.2, "
        "\"angle\": 10}]}";
    discretise(m, sizing);
    nof_mesh *before = nof_mesh_clone(m);
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, -3, 3, 0.01, NULL) > 1e-3);
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, sizing, m, &err);
    assert_non_null(st);
    assert_int_equal(nof_plugin_entry()->run(nof_host_get(), st, m), 0);
    /* the foot of a point on the other face, curved at radius 0.5, is a fraction of the
     * width off its partner; points that must both stay and lie close are partners up to
     * 0.15 of the spacing */
    const double tol = 0.25 * 0.004 + (nof_stage_figure(st, "approximate") > 0 ? 0.15 * 0.02 : 0);
    const double slack = nof_stage_figure(st, "balance_slack");
    assert_true(slack >= THIN_SLACK && slack <= 0.05);
    nof_stage_destroy(st);
    assert_int_equal(support_pslg_conflicts(m), 0);
    assert_int_equal(support_grid_consistent(before, m), 0);
    /* all the way round, the seam included */
    long n = 0;
    assert_true(support_partner_offset(m, M_SOURCE, M_TARGET, -3, 3, 0.01, &n) <= tol);
    if (check_back)
        assert_true(support_partner_offset(m, M_TARGET, M_SOURCE, -3, 3, 0.01, NULL) <= tol);
    assert_int_equal(n, count_marker_points(m, M_SOURCE));
    assert_true(support_face_distance(before, m, M_TARGET) <= 0.001);
    assert_true(support_face_distance(m, before, M_TARGET) <= 0.001);
    assert_true(support_face_distance(m, before, M_SOURCE) < 1e-12);
    assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + slack));
    /* the target is still one closed loop: every target point has two target edges */
    int *deg = calloc((size_t)m->np, sizeof *deg);
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bmarker[j] == M_TARGET)
            deg[m->bverts[2 * j]]++, deg[m->bverts[2 * j + 1]]++;
    for (nof_idx p = 0; p < m->np; p++)
        assert_true(deg[p] == 0 || deg[p] == 2);
    free(deg);
    nof_mesh_free(before);
    nof_mesh_free(m);
}

static void test_closed_ring(void **state)
{
    (void)state;
    run_closed_ring("{\"move_input\": true}", 1); /* the arc's input vertices may go */
    run_closed_ring(NULL, 0);                       /* they stay, partnered */
}

static void test_refusals(void **state)
{
    (void)state;
    const double xs[] = {0, 1, 2}, xt[] = {0, 1, 2};
    nof_mesh *m = sandwich(2, 3, xs, flat_source, 3, xt, flat_target, 0.005);
    char msg[1024];
    /* deviationdist as large as the layer: contradictory */
    const char *big = "{\"thinlayer\": [{\"regions\": [\"lower\", \"layer\", \"upper\"], "
                      "\"thickness\": 0.01, \"deviationdist\": 0.02, \"deviationportion\": 0.2, "
                      "\"angle\": 10}]}";
    assert_int_equal(support_run(nof_plugin_entry(), NULL, big, m, msg, sizeof msg), NOF_EINVAL);
    assert_non_null(strstr(msg, "deviationdist"));
    /* lower and upper share no interface with the roles given */
    const char *wrong = "{\"thinlayer\": [{\"regions\": [\"lower\", \"upper\", \"layer\"], "
                        "\"thickness\": 0.01, \"deviationdist\": 0.001, \"deviationportion\": 0.2, "
                        "\"angle\": 10}]}";
    assert_int_equal(support_run(nof_plugin_entry(), NULL, wrong, m, msg, sizeof msg), NOF_EINVAL);
    assert_non_null(strstr(msg, "share no interface"));
    const char *same = "{\"thinlayer\": [{\"regions\": [\"lower\", \"layer\", \"lower\"], "
                       "\"thickness\": 0.01, \"deviationdist\": 0.001, \"deviationportion\": 0.2, "
                       "\"angle\": 10}]}";
    assert_int_not_equal(support_run(nof_plugin_entry(), NULL, same, m, msg, sizeof msg), 0);
    assert_int_equal(m->nb, 2 + 2 + 8); /* refused blocks change nothing */
    nof_mesh_free(m);
}

/* Random concentric layers: radius, bulge direction, thickness, hglob and the sampling of
 * both faces all vary (fixed seed; NOF_TEST_QUICK runs fewer). */
static double rnd_R, rnd_d, rnd_sign;
static uint64_t rng_state = 0x7411a7e4ULL;

static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* source: circle of radius R through (1, 0), centre below (sign +1) or above (-1);
 * target: the concentric circle d further out along the normal into the layer */
static double rnd_source(double x, double p)
{
    (void)p;
    return rnd_sign * (sqrt(rnd_R * rnd_R - (x - 1) * (x - 1)) - rnd_R);
}

static double rnd_target(double x, double p)
{
    (void)p;
    const double r = rnd_R + rnd_sign * rnd_d;
    return rnd_sign * (sqrt(r * r - (x - 1) * (x - 1)) - rnd_R);
}

static void jittered(double *x, int n)
{
    x[0] = 0;
    for (int i = 1; i < n; i++)
        x[i] = 2.0 * (i + 0.8 * (uniform() - 0.5)) / n;
    x[n] = 2;
}

static void test_random_layers(void **state)
{
    (void)state;
    const int cases = getenv("NOF_TEST_QUICK") ? 8 : 40;
    int mismatched = 0; /* cases whose faces did not match before */
    for (int c = 0; c < cases; c++) {
        rnd_R = 3 + 17 * uniform();
        rnd_sign = uniform() < 0.5 ? 1 : -1;
        rnd_d = pow(10, -2.7 + 1.4 * uniform());
        const int ns = 12 + (int)(uniform() * 60), nt = 12 + (int)(uniform() * 60);
        double xs[80], xt[80];
        jittered(xs, ns);
        jittered(xt, nt);
        nof_mesh *m = sandwich(2, ns + 1, xs, rnd_source, nt + 1, xt, rnd_target, 0);
        char sizing[512];
        const double hglob = rnd_d * pow(10, 1.5 * uniform());
        snprintf(sizing, sizeof sizing,
                 "{\"global\": {\"hglob\": %.17g}, \"thinlayer\": [{\"regions\": [\"lower\", "
                 "\"layer\", \"upper\"], \"thickness\": %.17g, \"deviationdist\": %.17g, "
                 "\"deviationportion\": 0.2, \"angle\": 10}]}",
                 hglob, 2 * rnd_d, rnd_d / 4);
        discretise(m, sizing);
        nof_mesh *before = nof_mesh_clone(m);
        mismatched += support_partner_offset(m, M_SOURCE, M_TARGET, 0.1, 1.9, 2 * rnd_d, NULL) > 0.25 * rnd_d;
        nof_error err = {0};
        nof_stage *st = nof_stage_create(nof_plugin_entry(), c % 2 ? "{\"move_input\": true}" : NULL,
                                         sizing, m, &err);
        assert_non_null(st);
        if (nof_plugin_entry()->run(nof_host_get(), st, m))
            fail_msg("case %d: %s", c, nof_stage_error(st));
        /* fixed points that lie close are partners up to 0.15 of the spacing */
        const double tol = 0.25 * rnd_d + (nof_stage_figure(st, "approximate") > 0 ? 0.15 * hglob : 0);
        nof_stage_destroy(st);
        assert_int_equal(support_pslg_conflicts(m), 0);
        const double moved = fmax(support_face_distance(before, m, M_TARGET),
                                  support_face_distance(m, before, M_TARGET));
        const double offset = support_partner_offset(m, M_SOURCE, M_TARGET, 0.1, 1.9, 2 * rnd_d, NULL);
        if (!(moved <= rnd_d / 4) || !(offset <= tol))
            fail_msg("case %d (R %g, sign %g, d %g, %d/%d samples): moved %g, partner offset %g; %s",
                     c, rnd_R, rnd_sign, rnd_d, ns, nt, moved, offset, sizing);
        assert_true(support_face_distance(m, before, M_SOURCE) < 1e-12);
        nof_mesh_free(before);
        nof_mesh_free(m);
    }
    assert_true(mismatched > cases / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_layer_matches),
        cmocka_unit_test(test_flat_layer_keeps_inputs),
        cmocka_unit_test(test_concentric_arcs),
        cmocka_unit_test(test_deviation_limit_keeps_bends),
        cmocka_unit_test(test_thick_layer_untouched),
        cmocka_unit_test(test_closed_ring),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_random_layers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
