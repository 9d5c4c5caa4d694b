/* Acceptance on ../shared/geometry/thin-oxide (NOF_GEOMETRY_DIR) with its suggested
 * sizing: 2d-boundary and 2d-refine-curvature (loaded from the build tree), then 2d-thin.
 * Every grid point of the silicon|oxide face where the faces are parallel has a partner
 * across the 5 nm oxide, the faces moved by no more than deviationdist, and the grid is
 * still a valid PSLG within hglob and balanced.  The same general checks run on every
 * shared 2D geometry whose sidecar has thinlayer blocks. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <cjson/cJSON.h>

#include "../2d-boundary/boundary_test_support.h"
#include "io/io.h"
#include "pipeline/prepare.h"

const nof_plugin *nof_plugin_entry(void);

static int marker_named(const nof_mesh *m, const char *name)
{
    for (int32_t i = 0; i < m->nboundaries; i++)
        if (strcmp(m->boundaries[i].name, name) == 0)
            return m->boundaries[i].marker;
    fail_msg("no boundary named %s", name);
    return -1;
}

static void run_thin_oxide(const char *params, int exact_geometry)
{
    const char *dir = getenv("NOF_GEOMETRY_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/thin-oxide.poly", dir && *dir ? dir : "../shared/geometry");
    nof_mesh *m = NULL;
    cJSON *suggested = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry(path, &m, &suggested, &err), 0);
    assert_int_equal(nof_prepare_geometry(m, &err), 0);
    char *sizing = cJSON_PrintUnformatted(suggested);
    const nof_plugin *boundary = support_load_plugin("2d-boundary");
    const nof_plugin *refine = support_load_plugin("2d-refine-curvature");
    assert_non_null(boundary);
    assert_non_null(refine);
    char msg[1024];
    assert_int_equal(support_run(boundary, NULL, sizing, m, msg, sizeof msg), 0);
    assert_int_equal(support_run(refine, NULL, sizing, m, msg, sizeof msg), 0);
    nof_mesh *grid = nof_mesh_clone(m);
    const int si_ox = marker_named(m, "si_oxide_interface"), ox_poly = marker_named(m, "poly_oxide_interface");
    long looked = 0;
    const double before = support_partner_offset(m, si_ox, ox_poly, 0.02, 1.98, 0.01, &looked);

    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, sizing, m, &err);
    assert_non_null(st);
    const nof_host *h = nof_host_get();
    int rc = nof_plugin_entry()->run(h, st, m);
    if (rc)
        fprintf(stderr, "2d-thin: %s\n", nof_stage_error(st));
    assert_int_equal(rc, 0);
    nof_thinlayer tl;
    assert_int_equal(h->sizing_thinlayer(st, 0, &tl), 0);
    const double matched = nof_stage_figure(st, "matched"), dev = nof_stage_figure(st, "max_deviation");

    long n = 0;
    const double after = support_partner_offset(m, si_ox, ox_poly, 0.02, 1.98, tl.thickness, &n);
    const double moved_target = fmax(support_face_distance(grid, m, ox_poly),
                                     support_face_distance(m, grid, ox_poly));
    const double moved_source = fmax(support_face_distance(grid, m, si_ox),
                                     support_face_distance(m, grid, si_ox));
    double over = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        const int32_t l = m->bregion[2 * j], r = m->bregion[2 * j + 1];
        nof_boundary_sizing s;
        h->sizing_boundary(st, m->bmarker[j], l, r, l != NOF_NONE ? l : r, &s);
        over = fmax(over, support_len(m, j) / s.hglob);
    }
    const double ratio = support_max_neighbour_ratio(m);
    printf("thin-oxide %s: %ld face points, partner offset %.3g -> %.3g um, %.0f matched, "
           "target moved %.3g um (reported %.3g), source moved %.3g um, edge/hglob %.6f, "
           "neighbour ratio %.4f\n",
           params ? params : "", n, before, after, matched, moved_target, dev, moved_source, over,
           ratio);
    if (exact_geometry)
        assert_true(moved_target < 1e-12);
    assert_true(looked > 100 && n >= looked);
    /* and the other way round: every point of the oxide|poly face has one across */
    const double back = support_partner_offset(m, ox_poly, si_ox, 0.02, 1.98, tl.thickness, NULL);
    printf("  oxide|poly -> silicon|oxide partner offset %.3g um\n", back);
    assert_true(back <= 0.1 * tl.deviationdist);
    assert_true(before > 1e-3);                   /* the faces did not match before */
    assert_true(after <= 0.1 * tl.deviationdist); /* and do now (the foot on the new face
                                                  * is a hair off the image) */
    assert_true(matched >= n);
    assert_true(moved_target <= tl.deviationdist);
    assert_true(dev <= tl.deviationdist);
    assert_true(moved_source < 1e-12);
    assert_true(over <= 1 + 1e-12);
    assert_true(ratio <= 2 * (1 + nof_stage_figure(st, "balance_slack")));
    assert_int_equal(support_pslg_conflicts(m), 0);
    /* input vertices off the target face are all kept */
    for (nof_idx i = 0; i < grid->np; i++) {
        if (!(grid->pflags[i] & NOF_PF_INPUT))
            continue;
        int on_target_only = 1, on_any = 0;
        for (nof_idx j = 0; j < grid->nb; j++)
            if (grid->bverts[2 * j] == i || grid->bverts[2 * j + 1] == i) {
                on_any = 1;
                on_target_only &= grid->bmarker[j] == ox_poly;
            }
        if (on_any && on_target_only)
            continue;
        int found = 0;
        for (nof_idx k = 0; k < m->np && !found; k++)
            found = m->xyz[2 * k] == grid->xyz[2 * i] && m->xyz[2 * k + 1] == grid->xyz[2 * i + 1] &&
                    (m->pflags[k] & NOF_PF_INPUT);
        assert_true(found);
    }
    nof_stage_destroy(st);
    cJSON_free(sizing);
    cJSON_Delete(suggested);
    nof_mesh_free(grid);
    nof_mesh_free(m);
}

/* the default keeps every input vertex: the geometry stays exactly, the points that stay
 * get partners */
static void test_thin_oxide(void **state)
{
    (void)state;
    run_thin_oxide(NULL, 1);
}

/* move_input on (the thesis' variant): input vertices of the oxide|poly arc go, within
 * deviationdist */
static void test_thin_oxide_move_inputs(void **state)
{
    (void)state;
    run_thin_oxide("{\"move_input\": true}", 0);
}

/* Marker of the interface between regions x and y (-1 when none). */
static int pair_marker(const nof_mesh *m, int32_t x, int32_t y)
{
    for (nof_idx j = 0; j < m->nb; j++)
        if ((m->bregion[2 * j] == x && m->bregion[2 * j + 1] == y) ||
            (m->bregion[2 * j] == y && m->bregion[2 * j + 1] == x))
            return m->bmarker[j];
    return -1;
}

static void check_geometry(const char *path)
{
    nof_mesh *m = NULL;
    cJSON *suggested = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry(path, &m, &suggested, &err), 0);
    if (m->dim != 2 || !suggested || !cJSON_GetObjectItem(suggested, "thinlayer")) {
        cJSON_Delete(suggested);
        nof_mesh_free(m);
        return;
    }
    assert_int_equal(nof_prepare_geometry(m, &err), 0);
    char *sizing = cJSON_PrintUnformatted(suggested);
    char msg[1024];
    assert_int_equal(support_run(support_load_plugin("2d-boundary"), NULL, sizing, m, msg, sizeof msg), 0);
    assert_int_equal(support_run(support_load_plugin("2d-refine-curvature"), NULL, sizing, m, msg, sizeof msg), 0);
    nof_mesh *grid = nof_mesh_clone(m);
    nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, sizing, m, &err);
    assert_non_null(st);
    const nof_host *h = nof_host_get();
    assert_int_equal(nof_plugin_entry()->run(h, st, m), 0);
    nof_global_sizing gs;
    h->sizing_global(st, &gs);
    double worst_move = 0, worst_limit = 0;
    for (int32_t k = 0; k < gs.nthinlayers; k++) {
        nof_thinlayer tl;
        assert_int_equal(h->sizing_thinlayer(st, k, &tl), 0);
        const int faces[2] = {pair_marker(grid, tl.region[0], tl.region[1]),
                              pair_marker(grid, tl.region[1], tl.region[2])};
        for (int f = 0; f < 2; f++) {
            assert_true(faces[f] >= 0);
            const double moved = fmax(support_face_distance(grid, m, faces[f]),
                                      support_face_distance(m, grid, faces[f]));
            assert_true(moved <= tl.deviationdist);
            worst_move = fmax(worst_move, moved);
        }
        worst_limit = fmax(worst_limit, tl.deviationdist);
    }
    const double ratio = support_max_neighbour_ratio(m);
    printf("%s: matched %.0f, faces moved %.3g um (limit %.3g), %.0f points for re-balancing, "
           "neighbour ratio %.4f\n",
           strrchr(path, '/') ? strrchr(path, '/') + 1 : path, nof_stage_figure(st, "matched"),
           worst_move, worst_limit, nof_stage_figure(st, "balance_points"), ratio);
    if (gs.balance)
        assert_true(ratio <= 2 * (1 + nof_stage_figure(st, "balance_slack")));
    assert_int_equal(support_pslg_conflicts(m), 0);
    nof_stage_destroy(st);
    cJSON_free(sizing);
    cJSON_Delete(suggested);
    nof_mesh_free(grid);
    nof_mesh_free(m);
}

static void test_every_thinlayer_geometry(void **state)
{
    (void)state;
    const char *dir = getenv("NOF_GEOMETRY_DIR");
    dir = dir && *dir ? dir : "../shared/geometry";
    struct dirent **names = NULL;
    const int n = scandir(dir, &names, NULL, alphasort);
    assert_true(n > 0);
    for (int i = 0; i < n; i++) {
        const size_t l = strlen(names[i]->d_name);
        if (l > 5 && strcmp(names[i]->d_name + l - 5, ".poly") == 0) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", dir, names[i]->d_name);
            check_geometry(path);
        }
        free(names[i]);
    }
    free(names);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thin_oxide),
        cmocka_unit_test(test_thin_oxide_move_inputs),
        cmocka_unit_test(test_every_thinlayer_geometry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
