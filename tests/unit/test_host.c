/* Unit tests of the host: parameter validation, sizing resolution, --set, suggestions,
 * mesh growth and adjacency, and the frozen layout of the public ABI structs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host/host.h"
#include "host/params.h"
#include "host/sizing.h"
#include "io/io.h"
#include "delaunay2d/delaunay2d.h"
#include "pipeline/prepare.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "util/suggest.h"

/* ---- a fixture plugin declaration (never run) ---- */
enum { P_HLOC, P_LEVELS, P_FLAG, P_MODE, P_TAG };
static const char *const modes[] = {"fast", "exact", NULL};
static const nof_param_decl decl[] = {
    [P_HLOC] = {"hloc", NOF_PT_REAL, "um", .def = 0.1, .min = 0, .max = 10, .doc = "h"},
    [P_LEVELS] = {"levels", NOF_PT_INT, "", .def = 3, .min = 0, .max = 100, .doc = "n"},
    [P_FLAG] = {"flag", NOF_PT_BOOL, "", .def = 1, .doc = "b"},
    [P_MODE] = {"mode", NOF_PT_CHOICE, "", .def_str = "fast", .choices = modes, .doc = "m"},
    [P_TAG] = {"tag", NOF_PT_STRING, "", .def_str = "x", .doc = "s"},
};
static int never_run(const nof_host *h, nof_stage *st, nof_mesh *m) { return 0; }
static const nof_plugin fixture = {NOF_PLUGIN_HEADER, .name = "fixture", .version = "1",
                                   .summary = "s", .dims = NOF_DIM_2D, .nparams = 5,
                                   .params = decl, .run = never_run};

static int parse_params(const char *json, nof_params *ps, nof_error *err)
{
    cJSON *j = json ? cJSON_Parse(json) : NULL;
    int rc = nof_params_parse(&fixture, j, "stages[1].params", ps, err);
    cJSON_Delete(j);
    return rc;
}

static void test_params_defaults_and_values(void **state)
{
    (void)state;
    nof_params ps;
    nof_error err = {0};
    assert_int_equal(parse_params(NULL, &ps, &err), 0);
    assert_true(ps.v[P_HLOC].num == 0.1 && !ps.v[P_HLOC].set);
    assert_string_equal(ps.v[P_MODE].str, "fast");
    nof_params_free(&ps);
    assert_int_equal(parse_params("{\"hloc\": 0.005, \"mode\": \"exact\", \"levels\": 7}", &ps, &err),
                     0);
    assert_true(ps.v[P_HLOC].num == 0.005 && ps.v[P_HLOC].set);
    assert_true(ps.v[P_LEVELS].num == 7);
    assert_string_equal(ps.v[P_MODE].str, "exact");
    nof_params_free(&ps);
}

static void expect_param_error(const char *json, const char *msg)
{
    nof_params ps;
    nof_error err = {0};
    assert_int_equal(parse_params(json, &ps, &err), NOF_EINVAL);
    if (!strstr(err.msg, msg))
        fail_msg("message '%s' lacks '%s'", err.msg, msg);
}

static void test_params_errors(void **state)
{
    (void)state;
    expect_param_error("{\"hlco\": 1}",
                       "stages[1].params.hlco: unknown parameter of fixture; did you mean hloc?");
    expect_param_error("{\"hloc\": \"big\"}", "stages[1].params.hloc: fixture expects a number");
    expect_param_error("{\"hloc\": 11}", "stages[1].params.hloc: 11 is out of range [0, 10] um");
    expect_param_error("{\"levels\": 2.5}", "expects an integer");
    expect_param_error("{\"flag\": 1}", "expects true or false");
    expect_param_error("{\"mode\": \"slow\"}", "'slow' is not one of: fast, exact");
    expect_param_error("[1]", "expected an object of parameters");
}

static nof_mesh *two_region_mesh(void)
{
    nof_mesh *m = nof_mesh_new(2);
    nof_mesh_add_region(m, 1, "substrate", "Silicon");
    nof_mesh_add_region(m, 2, "gate_oxide", "Oxide");
    nof_mesh_add_region(m, 3, "poly", "PolySilicon");
    nof_mesh_add_boundary_info(m, 1, "gate_oxide_interface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "poly_oxide_interface", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 3, "emitter", NOF_BK_CONTACT);
    return m;
}

static nof_sizing *sizing_from(const char *json, const nof_mesh *m, nof_error *err, int *rc)
{
    cJSON *j = cJSON_Parse(json);
    assert_non_null(j);
    nof_sizing *s = NULL;
    *rc = nof_sizing_parse(j, "sizing", m, &s, err);
    cJSON_Delete(j);
    return s;
}

static void test_sizing_resolution(void **state)
{
    (void)state;
    nof_mesh *m = two_region_mesh();
    nof_error err = {0};
    int rc;
    nof_sizing *s = sizing_from(
        "{\"global\": {\"hloc\": 0.1, \"factor\": 1.3, \"hglob\": 2.0, \"maxlevel\": 30},"
        " \"interfaces\": ["
        "   {\"materials\": [\"Silicon\", \"Oxide\"], \"hloc\": 0.01, \"hglob\": 0.5},"
        "   {\"boundary\": \"gate_oxide_interface\", \"hloc\": 0.005, \"sides\": [\"substrate\"]},"
        "   {\"regions\": [\"substrate\", \"gate_oxide\"], \"factor\": 1.5}],"
        " \"regions\": [{\"region\": \"gate_oxide\", \"maxedgelength\": 0.1},"
        "               {\"material\": \"Silicon\", \"maxlevel\": 12}]}",
        m, &err, &rc);
    assert_int_equal(rc, 0);
    nof_boundary_sizing b;
    /* the boundary entry beats the region pair, which beats the material pair, key by key */
    nof_sizing_boundary(s, m, 1, 1, 2, 1, &b);
    assert_true(b.hloc == 0.005);
    assert_true(b.factor == 1.5);
    /* hglob 0.5 from the material pair, capped by gate_oxide's maxedgelength */
    assert_true(b.hglob == 0.1);
    assert_int_equal(b.grows, 1);
    assert_int_equal(b.maxlevel, 12); /* region (Silicon) value: no interface value */
    nof_sizing_boundary(s, m, 1, 1, 2, 2, &b);
    assert_int_equal(b.grows, 0); /* sides names only the substrate */
    /* another Si|Ox boundary without its own entry: the material pair applies */
    nof_sizing_boundary(s, m, NOF_NONE, 2, 1, 1, &b);
    assert_true(b.hloc == 0.01);
    assert_int_equal(b.grows, 0);
    /* unrelated boundary: global values */
    nof_sizing_boundary(s, m, 3, 1, NOF_NONE, 1, &b);
    assert_true(b.hloc == 0.1 && b.hglob == 2.0 && b.factor == 1.3);
    nof_region_sizing r;
    nof_sizing_region(s, m, 3, &r);
    assert_true(isinf(r.maxedgelength));
    assert_int_equal(r.maxlevel, 30);
    assert_int_equal(r.terminateline, NOF_DEFAULT_TERMINATELINE);
    nof_global_sizing g;
    nof_sizing_global(s, &g);
    assert_int_equal(g.balance, 1);
    assert_true(g.maxangle == NOF_DEFAULT_MAXANGLE);
    nof_sizing_free(s);
    nof_mesh_free(m);
}

static void expect_sizing_error(const char *json, const char *msg)
{
    nof_mesh *m = two_region_mesh();
    nof_error err = {0};
    int rc;
    nof_sizing *s = sizing_from(json, m, &err, &rc);
    assert_int_equal(rc, NOF_EINVAL);
    assert_null(s);
    if (!strstr(err.msg, msg))
        fail_msg("message '%s' lacks '%s'", err.msg, msg);
    nof_mesh_free(m);
}

static void test_sizing_errors(void **state)
{
    (void)state;
    expect_sizing_error("{\"global\": {\"hlco\": 1}}",
                        "sizing.global.hlco: unknown sizing key; did you mean hloc?");
    expect_sizing_error("{\"interfaces\": [{\"boundary\": \"gate_oxide_interfce\"}]}",
                        "did you mean gate_oxide_interface?");
    expect_sizing_error("{\"regions\": [{\"region\": \"nowhere\", \"maxedgelength\": 1}]}",
                        "sizing.regions[0].region: unknown region 'nowhere'");
    expect_sizing_error("{\"global\": {\"factor\": 0.5}}", "factor: 0.5 is out of range");
    expect_sizing_error("{\"global\": {\"hloc\": -1}}", "must be positive");
    expect_sizing_error("{\"regions\": [{\"region\": \"poly\", \"hloc\": 1}]}",
                        "sizing.regions[0].hloc: not allowed in this block");
    expect_sizing_error("{\"thinlayer\": [{\"regions\": [\"substrate\", \"gate_oxide\", \"poly\"],"
                        " \"thickness\": 0.01}]}",
                        "missing \"deviationdist\" (no default)");
    expect_sizing_error("{\"interfaces\": [{\"hloc\": 1}]}",
                        "give exactly one of \"boundary\", \"regions\", \"materials\"");
    expect_sizing_error("{\"globl\": {}}", "sizing.globl: unknown key; did you mean global?");
}

static void test_json_set(void **state)
{
    (void)state;
    cJSON *j = cJSON_Parse("{\"stages\": [{\"plugin\": \"a\"}, {\"plugin\": \"b\", \"params\": {}}]}");
    nof_error err = {0};
    assert_int_equal(nof_json_set(j, "stages[1].params.hloc=0.25", &err), 0);
    assert_int_equal(nof_json_set(j, "sizing.global.factor=1.4", &err), 0);
    assert_int_equal(nof_json_set(j, "stages[0].plugin=2d-cdt", &err), 0);
    const cJSON *st = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "stages"), 1);
    assert_true(cJSON_GetObjectItem(cJSON_GetObjectItem(st, "params"), "hloc")->valuedouble == 0.25);
    assert_true(cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "sizing"), "global"),
                                    "factor")->valuedouble == 1.4);
    st = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "stages"), 0);
    assert_string_equal(cJSON_GetObjectItem(st, "plugin")->valuestring, "2d-cdt");
    assert_int_equal(nof_json_set(j, "stages[5].params.x=1", &err), NOF_EINVAL);
    assert_non_null(strstr(err.msg, "no such place"));
    nof_error_clear(&err);
    assert_int_equal(nof_json_set(j, "novalue", &err), NOF_EINVAL);
    cJSON_Delete(j);
}

static void test_suggest(void **state)
{
    (void)state;
    const char *c[] = {"hloc", "hglob", "factor", "maxedgelength"};
    assert_string_equal(nof_suggest("hlco", c, 4), "hloc");
    assert_string_equal(nof_suggest("maxedgelenght", c, 4), "maxedgelength");
    assert_null(nof_suggest("zzzzzz", c, 4));
}

static void test_mesh_growth_and_adjacency(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    /* a 3x3 grid of points, 8 triangles */
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) {
            double x[2] = {i, j};
            assert_int_equal(nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
        }
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            nof_idx a = 3 * j + i, t1[3] = {a, a + 1, a + 4}, t2[3] = {a, a + 4, a + 3};
            nof_mesh_add_element(m, t1, 1, NULL);
            nof_mesh_add_element(m, t2, 1, NULL);
        }
    assert_int_equal(m->adj_valid, 0);
    assert_int_equal(nof_mesh_build_adjacency(m), 0);
    assert_int_equal(m->adj_valid, 1);
    int interior = 0;
    for (nof_idx s = 0; s < 3 * m->ne; s++) {
        nof_idx o = m->adj[s];
        if (o == NOF_NONE)
            continue;
        interior++;
        assert_int_equal(m->adj[o], s); /* symmetric */
    }
    assert_int_equal(interior, 2 * 8); /* 8 interior edges seen from both sides */
    double area = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        area += nof_mesh_element_measure(m, t);
    assert_true(area == 4.0);
    nof_mesh *c = nof_mesh_clone(m);
    assert_int_equal(c->ne, m->ne);
    assert_memory_equal(c->elem, m->elem, sizeof(nof_idx) * 3 * (size_t)m->ne);
    nof_mesh_free(c);
    /* a face shared by three elements is reported */
    nof_idx bad[3] = {0, 1, 7};
    nof_mesh_add_element(m, bad, 1, NULL);
    nof_idx bad2[3] = {0, 4, 1};
    nof_mesh_add_element(m, bad2, 1, NULL);
    assert_int_equal(nof_mesh_build_adjacency(m), NOF_EGEOM);
    nof_mesh_free(m);
}

/* The frozen prefix of every public struct: a change here is an ABI break. */
static void test_abi_layout(void **state)
{
    (void)state;
    assert_int_equal(offsetof(nof_plugin, abi_version), 0);
    assert_int_equal(offsetof(nof_plugin, struct_size), 4);
    assert_int_equal(offsetof(nof_host, abi_version), 0);
    assert_int_equal(offsetof(nof_host, struct_size), 4);
    assert_int_equal(offsetof(nof_mesh, struct_size), 0);
    assert_int_equal(offsetof(nof_predicates, struct_size), 0);
    assert_int_equal(NOF_ABI_VERSION, (1u << 16) | 0u);
#if UINTPTR_MAX == 0xffffffffffffffffu
    /* LP64 layout of ABI 1.0 */
    assert_int_equal(sizeof(nof_param_decl), 72);
    assert_int_equal(offsetof(nof_param_decl, def), 24);
    assert_int_equal(sizeof(nof_plugin), 64);
    assert_int_equal(offsetof(nof_plugin, run), 48);
    assert_int_equal(offsetof(nof_plugin, extension), 56);
    assert_int_equal(offsetof(nof_host, log), 8);
    assert_int_equal(sizeof(nof_host), 8 + 8 * 26); /* 26 services in ABI 1.0 */
    assert_int_equal(offsetof(nof_host, pred), 8 + 8 * 23);
    assert_int_equal(offsetof(nof_mesh, np), 8);
    assert_int_equal(offsetof(nof_mesh, xyz), 16);
    assert_int_equal(sizeof(nof_mesh), 248);
    assert_int_equal(sizeof(nof_boundary_sizing), 40);
    assert_int_equal(sizeof(nof_region_sizing), 24);
#endif
}

static void test_host_table_complete(void **state)
{
    (void)state;
    const nof_host *h = nof_host_get();
    assert_int_equal(h->abi_version, NOF_ABI_VERSION);
    assert_int_equal(h->struct_size, sizeof(nof_host));
    /* every service pointer is set */
    const void *const *slot = (const void *const *)((const char *)h + offsetof(nof_host, log));
    size_t n = (sizeof(nof_host) - offsetof(nof_host, log)) / sizeof(void *);
    for (size_t i = 0; i < n; i++)
        if (!slot[i])
            fail_msg("host service %zu is NULL", i);
}

static void test_stage_create(void **state)
{
    (void)state;
    nof_mesh *m = two_region_mesh();
    nof_error err = {0};
    nof_stage *st = nof_stage_create(&fixture, "{\"levels\": 9}",
                                     "{\"global\": {\"hloc\": 0.02}}", m, &err);
    assert_non_null(st);
    const nof_host *h = nof_host_get();
    assert_int_equal(h->param_int(st, P_LEVELS), 9);
    assert_true(h->param_real(st, P_HLOC) == 0.1);
    assert_int_equal(h->param_is_set(st, P_HLOC), 0);
    assert_string_equal(h->param_str(st, P_MODE), "fast");
    nof_boundary_sizing b;
    h->sizing_boundary(st, 3, 1, NOF_NONE, 1, &b);
    assert_true(b.hloc == 0.02);
    h->report(st, "points_added", 12);
    assert_true(nof_stage_figure(st, "points_added") == 12);
    assert_int_equal((h->fail)(st, NOF_EGEOM, "segment %d crosses segment %d", 3, 4), NOF_EGEOM);
    assert_string_equal(nof_stage_error(st), "segment 3 crosses segment 4");
    nof_stage_destroy(st);
    st = nof_stage_create(&fixture, "{\"levls\": 9}", NULL, m, &err);
    assert_null(st);
    assert_non_null(strstr(err.msg, "did you mean levels?"));
    nof_mesh_free(m);
}

/* Every boundary entity names the input segment / facet it lies on. */
static void test_bfacet_from_readers(void **state)
{
    (void)state;
    nof_mesh *m = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry("pipelines/geometry/nmos.poly", &m, NULL, &err), 0);
    for (nof_idx j = 0; j < m->nb; j++)
        assert_int_equal(m->bfacet[j], j);
    nof_mesh *c = nof_mesh_clone(m);
    assert_memory_equal(c->bfacet, m->bfacet, sizeof(int32_t) * (size_t)m->nb);
    nof_mesh_free(c);
    nof_mesh_free(m);
    nof_plc_facets *f = NULL;
    const char *cube = getenv("NOF_GEOMETRY_DIR") ? NULL : "../shared/geometry/cube-corner.poly";
    if (!cube)
        return;
    if (nof_read_geometry_facets(cube, &m, NULL, &f, &err) != 0)
        skip(); /* the shared geometries are not beside this checkout */
    for (int32_t k = 0; k < f->nfacets; k++)
        for (nof_idx t = f->tri_off[k]; t < f->tri_off[k + 1]; t++) {
            assert_int_equal(m->bfacet[t], k);
            assert_int_equal(m->bmarker[t], f->marker[k]);
        }
    nof_plc_facets_free(f);
    nof_mesh_free(m);
}

/* The kernel's export keeps every sub-segment's bfacet (the input segment it lies on). */
static void test_bfacet_through_kernel_export(void **state)
{
    (void)state;
    nof_mesh *m = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry("pipelines/geometry/trench-igbt.poly", &m, NULL, &err), 0);
    assert_int_equal(nof_prepare_geometry(m, &err), 0);
    nof_mesh *input = nof_mesh_clone(m);
    const struct nof_dt2_api *k = &nof_dt2_table;
    nof_dt2 *dt = NULL;
    assert_int_equal(k->import_mesh(m, 0, &dt, NULL, 0), 0);
    assert_int_equal(k->label_regions(dt, 1, m->seed_xyz, m->seed_region, m->nseeds, -99, NULL), 0);
    /* split the first segment at its midpoint: both halves must keep bfacet 0 */
    const double *a = m->xyz + 2 * m->bverts[0], *b = m->xyz + 2 * m->bverts[1];
    double mid[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
    assert_int_equal(k->insert(dt, mid, NOF_NONE, NULL), 0);
    assert_int_equal(k->export_mesh(dt, m, NOF_DT2_EXPORT_BOUNDARY), 0);
    assert_int_equal(m->nb, input->nb + 1);
    int on_first = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        int32_t f = m->bfacet[j];
        assert_true(f >= 0 && f < input->nb);
        assert_int_equal(m->bmarker[j], input->bmarker[f]);
        on_first += f == 0;
    }
    assert_int_equal(on_first, 2);
    k->destroy(dt);
    nof_mesh_free(input);
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params_defaults_and_values),
        cmocka_unit_test(test_params_errors),
        cmocka_unit_test(test_sizing_resolution),
        cmocka_unit_test(test_sizing_errors),
        cmocka_unit_test(test_json_set),
        cmocka_unit_test(test_suggest),
        cmocka_unit_test(test_mesh_growth_and_adjacency),
        cmocka_unit_test(test_abi_layout),
        cmocka_unit_test(test_host_table_complete),
        cmocka_unit_test(test_stage_create),
        cmocka_unit_test(test_bfacet_from_readers),
        cmocka_unit_test(test_bfacet_through_kernel_export),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
