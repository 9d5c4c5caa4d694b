/* Acceptance on every 2D geometry of ../shared/geometry (NOF_GEOMETRY_DIR) with its
 * sidecar's suggested sizing: 2d-boundary (loaded from the build tree) then
 * 2d-refine-curvature.  Afterwards every boundary edge is within its hglob, neighbours
 * are balanced to a factor 2 when balancing, the corner rule holds at every convex front
 * corner, the input vertices are all there, no two edges cross, and a constrained
 * triangulation of the grid passes the validity and conformity checks of `noffset check`
 * against the input geometry.  The same checks run on random star-shaped polygons with
 * random fronts, hloc and hglob (fixed seed; NOF_TEST_QUICK runs fewer). */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <cjson/cJSON.h>

#include <noffset/delaunay2d.h>

#include "../2d-boundary/boundary_test_support.h"
#include "../2d-boundary/2d-boundary_grid.h"
#include "2d-refine-curvature_corner.h"
#include "check/check.h"
#include "io/io.h"
#include "pipeline/prepare.h"

const nof_plugin *nof_plugin_entry(void);

#define TOL 1e-12

static const char *geometry_dir(void)
{
    const char *d = getenv("NOF_GEOMETRY_DIR");
    return d && *d ? d : "../shared/geometry";
}

/* Longest edge / hglob, over all edges. */
static double worst_over_hglob(const nof_host *h, nof_stage *st, const nof_mesh *m)
{
    double worst = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        const int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
        nof_boundary_sizing s;
        assert_int_equal(h->sizing_boundary(st, m->bmarker[j], l, r, l != NOF_NONE ? l : r, &s), 0);
        worst = fmax(worst, support_len(m, j) / s.hglob);
    }
    return worst;
}

/* Largest edge length / corner limit over all convex front corners; *corners counts them. */
static double worst_corner(const nof_host *h, nof_stage *st, nof_mesh *m, long *corners)
{
    boundary_grid g;
    assert_int_equal(boundary_grid_init(&g, h, st, m, 1 << 30), 0);
    nof_idx sorted[64];
    double worst = 0;
    *corners = 0;
    for (nof_idx v = 0; v < m->np; v++) {
        const int32_t n = g.ninc[v];
        assert_true(n <= 64);
        if (n < 2)
            continue;
        boundary_grid_sorted_incidence(&g, v, sorted);
        for (int32_t i = 0; i < n; i++) {
            const nof_idx e = sorted[i], f = sorted[(i + 1) % n];
            const int32_t x = boundary_grid_ccw_region(m, e, v);
            const nof_idx pe = boundary_grid_other(m, e, v), pf = boundary_grid_other(m, f, v);
            if (x == NOF_NONE || !(h->pred->orient2d(m->xyz + 2 * v, m->xyz + 2 * pe, m->xyz + 2 * pf) > 0))
                continue;
            nof_boundary_sizing se, sf;
            h->sizing_boundary(st, m->bmarker[e], m->bregion[2 * e], m->bregion[2 * e + 1], x, &se);
            h->sizing_boundary(st, m->bmarker[f], m->bregion[2 * f], m->bregion[2 * f + 1], x, &sf);
            if (!se.grows || !sf.grows)
                continue;
            const double le_ = support_len(m, e), lf_ = support_len(m, f);
            const double te[2] = {(m->xyz[2 * pe] - m->xyz[2 * v]) / le_,
                                  (m->xyz[2 * pe + 1] - m->xyz[2 * v + 1]) / le_};
            const double tf[2] = {(m->xyz[2 * pf] - m->xyz[2 * v]) / lf_,
                                  (m->xyz[2 * pf + 1] - m->xyz[2 * v + 1]) / lf_};
            double lim_e, lim_f;
            if (refine_curvature_corner_limits(te, tf, se.hloc, sf.hloc, &lim_e, &lim_f))
                continue;
            (*corners)++;
            if (fmax(le_ / lim_e, lf_ / lim_f) > 1 + TOL) /* say where, for the failure */
                fprintf(stderr, "corner rule broken at point %d (%.9g, %.9g): %g > %g or %g > %g\n",
                        (int)v, m->xyz[2 * v], m->xyz[2 * v + 1], le_, lim_e, lf_, lim_f);
            worst = fmax(worst, fmax(le_ / lim_e, lf_ / lim_f));
        }
    }
    boundary_grid_free(&g);
    return worst;
}

/* Validity and conformity of a constrained Delaunay triangulation of the grid. */
static void assert_conforming(const nof_mesh *grid, const nof_mesh *geometry, const char *name)
{
    const nof_dt2_api *dt2 = nof_host_get()->dt2;
    assert_non_null(dt2);
    nof_mesh *tri = nof_mesh_clone(grid);
    nof_dt2 *dt = NULL;
    char msg[512] = "";
    assert_int_equal(dt2->import_mesh(tri, 0, &dt, msg, sizeof msg), 0);
    assert_int_equal(dt2->label_regions(dt, 1, tri->seed_xyz, tri->seed_region, tri->nseeds,
                                        NOF_NONE, NULL),
                     0);
    assert_int_equal(dt2->export_mesh(dt, tri, 0), 0);
    dt2->destroy(dt);
    nof_check_options o = {.checks = NOF_CHECK_VALIDITY | NOF_CHECK_CONFORMITY, .geometry = geometry};
    nof_check_report r;
    nof_error err = {0};
    assert_int_equal(nof_check_mesh(tri, &o, &r, &err), 0);
    if (!(r.valid == 1 && r.conforming == 1)) {
        fprintf(stderr, "%s: check fails\n", name);
        nof_check_report_print(&r, stderr);
    }
    assert_int_equal(r.valid, 1);
    assert_int_equal(r.conforming, 1);
    nof_check_report_free(&r);
    nof_mesh_free(tri);
}

static void run_geometry(const char *path, const nof_plugin *boundary)
{
    nof_mesh *m = NULL;
    cJSON *suggested = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry(path, &m, &suggested, &err), 0);
    if (m->dim != 2) {
        cJSON_Delete(suggested);
        nof_mesh_free(m);
        return;
    }
    assert_int_equal(nof_prepare_geometry(m, &err), 0);
    char *sizing = suggested ? cJSON_PrintUnformatted(suggested) : NULL;
    nof_mesh *geometry = nof_mesh_clone(m);
    char msg[1024];
    const nof_idx nb0 = m->nb;
    int rc = support_run(boundary, NULL, sizing, m, msg, sizeof msg);
    if (rc)
        fprintf(stderr, "%s: 2d-boundary: %s\n", path, msg);
    assert_int_equal(rc, 0);
    const nof_idx nb1 = m->nb;
    rc = support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg);
    if (rc)
        fprintf(stderr, "%s: 2d-refine-curvature: %s\n", path, msg);
    assert_int_equal(rc, 0);

    const nof_host *h = nof_host_get();
    nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, sizing, m, &err);
    assert_non_null(st);
    nof_global_sizing gs;
    h->sizing_global(st, &gs);
    long corners = 0;
    const double over = worst_over_hglob(h, st, m), ratio = support_max_neighbour_ratio(m);
    const double corner = worst_corner(h, st, m, &corners);
    printf("%-28s segments %5d -> boundary %6d -> refined %6d edges; edge/hglob %.6f, "
           "neighbour ratio %.4f, %ld front corners, edge/limit %.4f\n",
           strrchr(path, '/') ? strrchr(path, '/') + 1 : path, (int)nb0, (int)nb1, (int)m->nb,
           over, ratio, corners, corner);
    assert_true(over <= 1 + TOL);
    if (gs.balance)
        assert_true(ratio <= 2 * (1 + TOL));
    if (gs.refine)
        assert_true(corner <= 1 + TOL);
    assert_int_equal(support_inputs_kept(geometry, m), 0);
    assert_int_equal(support_grid_consistent(geometry, m), 0);
    assert_int_equal(support_pslg_conflicts(m), 0);
    assert_conforming(m, geometry, path);
    nof_stage_destroy(st);
    cJSON_free(sizing);
    cJSON_Delete(suggested);
    nof_mesh_free(geometry);
    nof_mesh_free(m);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void test_every_shared_geometry(void **state)
{
    (void)state;
    const nof_plugin *boundary = support_load_plugin("2d-boundary");
    assert_non_null(boundary);
    DIR *d = opendir(geometry_dir());
    assert_non_null(d);
    char *names[256];
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < 256;) {
        const size_t l = strlen(e->d_name);
        if (l > 5 && strcmp(e->d_name + l - 5, ".poly") == 0)
            names[n++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_str);
    assert_true(n >= 5);
    for (int i = 0; i < n; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", geometry_dir(), names[i]);
        run_geometry(path, boundary);
        free(names[i]);
    }
}

static uint64_t rng_state = 0xc0ffee2d5eedULL;

static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double log_uniform(double lo, double hi) { return pow(10, lo + (hi - lo) * uniform()); }

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void test_random_star_polygons(void **state)
{
    (void)state;
    const nof_plugin *boundary = support_load_plugin("2d-boundary");
    assert_non_null(boundary);
    const int cases = getenv("NOF_TEST_QUICK") ? 30 : 200;
    long total_corners = 0;
    int ran = 0;
    for (int c = 0; c < cases; c++) {
        const int n = 3 + (int)(uniform() * 10);
        double ang[16], xy[16][2];
        int seg[16][5];
        for (int i = 0; i < n; i++)
            ang[i] = 2 * M_PI * uniform();
        qsort(ang, (size_t)n, sizeof ang[0], cmp_double);
        for (int i = 0; i < n; i++) {
            const double r = log_uniform(-1, 0);
            xy[i][0] = r * cos(ang[i]);
            xy[i][1] = r * sin(ang[i]);
            seg[i][0] = i;
            seg[i][1] = (i + 1) % n;
            seg[i][2] = 1 + (int)(uniform() * 3);
            seg[i][3] = 1;
            seg[i][4] = NOF_NONE;
        }
        /* the origin must see every edge from inside: angular gaps below pi */
        int star = 1;
        for (int i = 0; i < n; i++)
            star &= (i + 1 < n ? ang[i + 1] - ang[i] : ang[0] + 2 * M_PI - ang[i]) < M_PI * 0.95;
        if (!star)
            continue;
        nof_mesh *m = support_pslg(n, (const double(*)[2])xy, n, (const int(*)[5])seg);
        assert_int_equal(nof_mesh_add_region(m, 1, "body", "Silicon"), 0);
        for (int k = 1; k <= 3; k++) {
            char name[8];
            snprintf(name, sizeof name, "s%d", k);
            assert_int_equal(nof_mesh_add_boundary_info(m, k, name, NOF_BK_INTERFACE), 0);
        }
        char sizing[1024];
        int len = snprintf(sizing, sizeof sizing, "{\"global\": {\"hglob\": %.17g}, \"interfaces\": [",
                           log_uniform(-2, 0));
        for (int k = 1; k <= 3; k++)
            len += snprintf(sizing + len, sizeof sizing - (size_t)len,
                            "%s{\"boundary\": \"s%d\", \"hloc\": %.17g, \"sides\": [%s]}",
                            k > 1 ? ", " : "", k, log_uniform(-3.5, -1.5),
                            uniform() < 0.7 ? "\"body\"" : "");
        snprintf(sizing + len, sizeof sizing - (size_t)len, "]}");
        nof_mesh *before = nof_mesh_clone(m);
        char msg[1024];
        assert_int_equal(support_run(boundary, NULL, sizing, m, msg, sizeof msg), 0);
        int rc = support_run(nof_plugin_entry(), NULL, sizing, m, msg, sizeof msg);
        if (rc)
            fprintf(stderr, "case %d: %s\n", c, msg);
        assert_int_equal(rc, 0);
        nof_error err = {0};
        nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, sizing, m, &err);
        assert_non_null(st);
        long corners = 0;
        const double corner = worst_corner(nof_host_get(), st, m, &corners);
        if (!(corner <= 1 + TOL))
            fail_msg("case %d: edge / corner limit %g (%s)", c, corner, sizing);
        assert_true(worst_over_hglob(nof_host_get(), st, m) <= 1 + TOL);
        assert_true(support_max_neighbour_ratio(m) <= 2 * (1 + TOL));
        assert_int_equal(support_inputs_kept(before, m), 0);
        if (m->nb < 3000)
            assert_int_equal(support_pslg_conflicts(m), 0);
        total_corners += corners;
        ran++;
        nof_stage_destroy(st);
        nof_mesh_free(before);
        nof_mesh_free(m);
    }
    printf("%d random star polygons, %ld convex front corners checked\n", ran, total_corners);
    assert_true(ran > cases / 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_shared_geometry),
        cmocka_unit_test(test_random_star_polygons),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
