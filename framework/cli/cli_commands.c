#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check.h"
#include "cli/cli.h"
#include "host/params.h"
#include "io/io.h"
#include "loader/loader.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "pipeline/prepare.h"

int nof_cli_exit_code(int status)
{
    switch (status) {
    case NOF_OK: return 0;
    case NOF_EALGO:
    case NOF_ECHECK:
    case NOF_ENOMEM: return 1;
    default: return 2;
    }
}

int nof_cli_fail(const nof_error *err, int status)
{
    fprintf(stderr, "noffset: %s\n", err->msg[0] ? err->msg : "failed");
    return nof_cli_exit_code(status);
}

static int usage_error(const char *cmd, const char *what)
{
    fprintf(stderr, "noffset %s: %s (see noffset --help)\n", cmd, what);
    return 2;
}

/* Takes "--plugin-path DIR" wherever it appears. */
static int plugin_path_arg(int *i, int argc, char **argv)
{
    if (strcmp(argv[*i], "--plugin-path") != 0)
        return 0;
    if (*i + 1 >= argc)
        return -1;
    char *r = realpath(argv[*i + 1], NULL);
    if (!r)
        return -2;
    nof_loader_add_dir(r);
    free(r);
    *i += 1;
    return 1;
}

int nof_cli_run(int argc, char **argv)
{
    nof_run_options o = {.verbosity = 1};
    char **sets = calloc((size_t)argc, sizeof *sets);
    if (!sets)
        return 1;
    o.sets = sets;
    int rc = 0;
    for (int i = 1; i < argc && rc == 0; i++) {
        const char *a = argv[i];
        int pp = plugin_path_arg(&i, argc, argv);
        if (pp == 1)
            continue;
        if (pp < 0) {
            rc = usage_error("run", pp == -1 ? "--plugin-path needs a folder"
                                             : "--plugin-path: no such folder");
            break;
        }
        int has_val = i + 1 < argc;
        if (strcmp(a, "-i") == 0 && has_val)
            o.input = argv[++i];
        else if (strcmp(a, "-o") == 0 && has_val)
            o.output = argv[++i];
        else if (strcmp(a, "--format") == 0 && has_val)
            o.format = argv[++i];
        else if (strcmp(a, "--set") == 0 && has_val)
            sets[o.nsets++] = argv[++i];
        else if (strcmp(a, "--report") == 0 && has_val)
            o.report_path = argv[++i];
        else if (strcmp(a, "-q") == 0)
            o.verbosity = 0;
        else if (strcmp(a, "-v") == 0)
            o.verbosity = o.verbosity < 2 ? 2 : 3;
        else if (strcmp(a, "-vv") == 0)
            o.verbosity = 3;
        else if (a[0] == '-' && a[1]) {
            char msg[256];
            snprintf(msg, sizeof msg, "unknown option or missing value: %s", a);
            rc = usage_error("run", msg);
        } else if (!o.pipeline_path)
            o.pipeline_path = a;
        else {
            char msg[256];
            snprintf(msg, sizeof msg, "unexpected argument: %s", a);
            rc = usage_error("run", msg);
        }
    }
    if (rc == 0 && !o.pipeline_path)
        rc = usage_error("run", "a pipeline file is required");
    if (rc == 0) {
        nof_error err = {0};
        int st = nof_pipeline_run(&o, NULL, &err);
        rc = st ? nof_cli_fail(&err, st) : 0;
    }
    free(sets);
    return rc;
}

static void dims_text(uint32_t dims, char *buf, size_t n)
{
    snprintf(buf, n, "%s%s%s", dims & NOF_DIM_2D ? "2D" : "", (dims & NOF_DIM_2D) && (dims & NOF_DIM_3D) ? "," : "",
             dims & NOF_DIM_3D ? "3D" : "");
}

static void print_plugin_line(const nof_loaded_plugin *p, void *ud)
{
    (void)ud;
    char dims[16];
    dims_text(p->desc->dims, dims, sizeof dims);
    printf("%-22s %-8s %-6s %s\n", p->desc->name, p->desc->version ? p->desc->version : "",
           dims, p->desc->summary ? p->desc->summary : "");
}

static void print_bad_plugin(const char *name, const char *msg, void *ud)
{
    int *nbad = ud;
    (*nbad)++;
    fprintf(stderr, "noffset: skipped %s: %s\n", name, msg);
}

int nof_cli_plugins(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        int pp = plugin_path_arg(&i, argc, argv);
        if (pp < 0)
            return usage_error("plugins", "--plugin-path needs an existing folder");
        if (pp == 0)
            return usage_error("plugins", "unexpected argument");
    }
    int nbad = 0;
    nof_loader_each(print_plugin_line, print_bad_plugin, &nbad);
    return 0;
}

static void range_text(const nof_param_decl *d, char *buf, size_t n)
{
    buf[0] = '\0';
    if (d->type == NOF_PT_INT || d->type == NOF_PT_REAL) {
        char lo[32] = "", hi[32] = "";
        if (d->min > -1e300)
            snprintf(lo, sizeof lo, "%g", d->min);
        else
            snprintf(lo, sizeof lo, "-inf");
        if (d->max < 1e300)
            snprintf(hi, sizeof hi, "%g", d->max);
        else
            snprintf(hi, sizeof hi, "inf");
        snprintf(buf, n, "[%s, %s]", lo, hi);
    } else if (d->type == NOF_PT_CHOICE) {
        for (const char *const *c = d->choices; c && *c; c++) {
            strncat(buf, c == d->choices ? "" : " | ", n - strlen(buf) - 1);
            strncat(buf, *c, n - strlen(buf) - 1);
        }
    }
}

int nof_cli_describe(int argc, char **argv)
{
    const char *name = NULL;
    int markdown = 0;
    for (int i = 1; i < argc; i++) {
        int pp = plugin_path_arg(&i, argc, argv);
        if (pp < 0)
            return usage_error("describe", "--plugin-path needs an existing folder");
        if (pp)
            continue;
        if (strcmp(argv[i], "--markdown") == 0)
            markdown = 1;
        else if (!name && argv[i][0] != '-')
            name = argv[i];
        else
            return usage_error("describe", "unexpected argument");
    }
    if (!name)
        return usage_error("describe", "a plugin name is required");
    nof_error err = {0};
    const nof_loaded_plugin *lp;
    int st = nof_loader_load(name, &lp, &err);
    if (st)
        return nof_cli_fail(&err, st);
    const nof_plugin *p = lp->desc;
    char dims[16];
    dims_text(p->dims, dims, sizeof dims);
    if (markdown) {
        printf("## `%s`\n\n%s\n\nVersion %s, dimensions %s.\n\n", p->name, p->summary ? p->summary : "",
               p->version ? p->version : "", dims);
        if (p->nparams == 0) {
            printf("No parameters.\n\n");
            return 0;
        }
        printf("| parameter | type | default | unit | range / choices | meaning |\n"
               "|---|---|---|---|---|---|\n");
    } else {
        printf("%s %s (%s): %s\n", p->name, p->version ? p->version : "", dims,
               p->summary ? p->summary : "");
        printf("file: %s\n", lp->path);
        if (p->nparams)
            printf("parameters:\n");
    }
    for (int i = 0; i < p->nparams; i++) {
        const nof_param_decl *d = &p->params[i];
        char def[128], range[512];
        nof_param_default_text(d, def, sizeof def);
        range_text(d, range, sizeof range);
        if (markdown)
            printf("| `%s` | %s | `%s` | %s | %s | %s |\n", d->name, nof_param_type_name(d->type),
                   def, d->unit && *d->unit ? d->unit : "", range, d->doc ? d->doc : "");
        else
            printf("  %-18s %-6s default %-10s %-5s %-18s %s\n", d->name,
                   nof_param_type_name(d->type), def, d->unit ? d->unit : "", range,
                   d->doc ? d->doc : "");
    }
    if (markdown)
        printf("\n");
    return 0;
}

int nof_cli_check(int argc, char **argv)
{
    const char *mesh_path = NULL, *geom_path = NULL, *require = "bmcdt";
    int json = 0;
    uint32_t allow = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--geometry") == 0 && i + 1 < argc)
            geom_path = argv[++i];
        else if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--require") == 0 && i + 1 < argc)
            require = argv[++i];
        else if (strcmp(argv[i], "--allow") == 0 && i + 1 < argc) {
            if (nof_check_allow_from_name(argv[++i], &allow))
                return usage_error("check", "--allow takes sliver-deviations");
        } else if (!mesh_path && argv[i][0] != '-')
            mesh_path = argv[i];
        else
            return usage_error("check", "unexpected argument or missing value");
    }
    if (!mesh_path)
        return usage_error("check", "a mesh file is required");
    if (strcmp(require, "valid") && strcmp(require, "conforming") && strcmp(require, "bmcdt"))
        return usage_error("check", "--require takes valid, conforming or bmcdt");
    nof_error err = {0};
    nof_mesh *m = NULL, *g = NULL;
    int st = nof_read_mesh(mesh_path, &m, &err);
    if (st == 0 && geom_path) {
        st = nof_read_geometry(geom_path, &g, NULL, &err);
        if (st == 0)
            st = nof_prepare_geometry_named(g, geom_path, &err);
    }
    if (st) {
        nof_mesh_free(m);
        nof_mesh_free(g);
        fprintf(stderr, "noffset: %s\n", err.msg);
        return 2;
    }
    nof_check_options co = {.checks = NOF_CHECK_ALL, .geometry = g, .allow = allow};
    nof_check_report r;
    st = nof_check_mesh(m, &co, &r, &err);
    int rc;
    if (st) {
        fprintf(stderr, "noffset: %s\n", err.msg);
        rc = 2;
    } else {
        if (json) {
            cJSON *j = nof_check_report_json(&r);
            char *text = j ? cJSON_Print(j) : NULL;
            if (text)
                puts(text);
            free(text);
            cJSON_Delete(j);
        } else {
            nof_check_report_print(&r, stdout);
        }
        int pass = strcmp(require, "valid") == 0        ? r.valid == 1
                   : strcmp(require, "conforming") == 0 ? r.valid == 1 && r.conforming == 1
                                                        : r.bmcdt == 1;
        rc = pass ? 0 : 1;
    }
    nof_check_report_free(&r);
    nof_mesh_free(m);
    nof_mesh_free(g);
    return rc;
}
