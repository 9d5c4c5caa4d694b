#include "host/stage.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "mesh/mesh.h"
#include "delaunay2d/delaunay2d.h"
#include "delaunay3d/delaunay3d.h"
#include "predicates/predicates.h"

/* ---- messages ---- */

static const char *level_name(int level)
{
    switch (level) {
    case NOF_LOG_ERROR: return "error";
    case NOF_LOG_WARN: return "warning";
    case NOF_LOG_INFO: return "info";
    default: return "debug";
    }
}

static void host_log(nof_stage *st, int level, const char *fmt, ...)
{
    if (!st || level > st->verbosity)
        return;
    FILE *f = st->log ? st->log : stderr;
    if (st->progress_shown > 0) { /* end the progress line first */
        fputc('\n', f);
        st->progress_shown = 0;
    }
    fprintf(f, "%s: %s: ", st->label, level_name(level));
    va_list ap;
    va_start(ap, fmt);
    vfprintf(f, fmt, ap);
    va_end(ap);
    fputc('\n', f);
}

static int host_fail(nof_stage *st, int code, const char *fmt, ...)
{
    if (code >= 0)
        code = NOF_EALGO;
    va_list ap;
    va_start(ap, fmt);
    nof_error_vset(&st->err, code, fmt, ap);
    va_end(ap);
    return code;
}

static void host_progress(nof_stage *st, double fraction)
{
    if (!st || !st->progress_tty)
        return;
    if (fraction < st->progress_shown + 0.01 && fraction < 1.0)
        return;
    FILE *f = st->log ? st->log : stderr;
    fprintf(f, "\r%s: %3.0f%%", st->label, 100.0 * (fraction < 0 ? 0 : fraction > 1 ? 1 : fraction));
    fflush(f);
    st->progress_shown = fraction > 0 ? fraction : 1e-9;
}

static void host_report(nof_stage *st, const char *key, double value)
{
    if (!st || !key)
        return;
    if (!st->figures && !(st->figures = cJSON_CreateObject()))
        return;
    cJSON *old = cJSON_GetObjectItemCaseSensitive(st->figures, key);
    if (old)
        cJSON_SetNumberValue(old, value);
    else
        cJSON_AddNumberToObject(st->figures, key, value);
}

/* ---- parameters ---- */

static const nof_param_value *param(const nof_stage *st, int idx, int type1, int type2)
{
    /* an index outside the table or of the wrong type is a plugin bug */
    if (!st || idx < 0 || idx >= st->params.n)
        return NULL;
    int t = st->plugin->params[idx].type;
    return (t == type1 || t == type2) ? &st->params.v[idx] : NULL;
}

static int host_param_bool(const nof_stage *st, int idx)
{
    const nof_param_value *v = param(st, idx, NOF_PT_BOOL, NOF_PT_BOOL);
    return v ? v->num != 0 : 0;
}

static int64_t host_param_int(const nof_stage *st, int idx)
{
    const nof_param_value *v = param(st, idx, NOF_PT_INT, NOF_PT_INT);
    return v ? (int64_t)v->num : 0;
}

static double host_param_real(const nof_stage *st, int idx)
{
    const nof_param_value *v = param(st, idx, NOF_PT_REAL, NOF_PT_INT);
    return v ? v->num : NAN;
}

static const char *host_param_str(const nof_stage *st, int idx)
{
    const nof_param_value *v = param(st, idx, NOF_PT_STRING, NOF_PT_CHOICE);
    return v ? v->str : "";
}

static int host_param_is_set(const nof_stage *st, int idx)
{
    return st && idx >= 0 && idx < st->params.n && st->params.v[idx].set;
}

/* ---- sizing ---- */

static int host_sizing_boundary(const nof_stage *st, int32_t marker, int32_t left, int32_t right,
                                int32_t into, nof_boundary_sizing *out)
{
    return nof_sizing_boundary(st->sizing, st->names, marker, left, right, into, out);
}

static int host_sizing_region(const nof_stage *st, int32_t region, nof_region_sizing *out)
{
    return nof_sizing_region(st->sizing, st->names, region, out);
}

static int host_sizing_global(const nof_stage *st, nof_global_sizing *out)
{
    return nof_sizing_global(st->sizing, out);
}

static int host_sizing_thinlayer(const nof_stage *st, int32_t k, nof_thinlayer *out)
{
    return nof_sizing_thinlayer(st->sizing, k, out);
}

static double host_wtime(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}


static const nof_host host_table = {
    .abi_version = NOF_ABI_VERSION,
    .struct_size = sizeof(nof_host),
    .log = host_log,
    .fail = host_fail,
    .progress = host_progress,
    .report = host_report,
    .param_bool = host_param_bool,
    .param_int = host_param_int,
    .param_real = host_param_real,
    .param_str = host_param_str,
    .param_is_set = host_param_is_set,
    .sizing_boundary = host_sizing_boundary,
    .sizing_region = host_sizing_region,
    .sizing_global = host_sizing_global,
    .sizing_thinlayer = host_sizing_thinlayer,
    .wtime = host_wtime,
    .mesh_reserve = nof_mesh_reserve,
    .mesh_add_point = nof_mesh_add_point,
    .mesh_add_boundary = nof_mesh_add_boundary,
    .mesh_add_element = nof_mesh_add_element,
    .mesh_add_cell = nof_mesh_add_cell,
    .mesh_clear_elements = nof_mesh_clear_elements,
    .mesh_build_adjacency = nof_mesh_build_adjacency,
    .region_by_id = nof_mesh_region,
    .boundary_by_marker = nof_mesh_boundary,
    .pred = &nof_predicates_table,
    .dt2 = &nof_dt2_table,
    .dt3 = &nof_dt3_table,
};

const nof_host *nof_host_get(void) { return &host_table; }

/* ---- stage contexts ---- */

int nof_stage_init(nof_stage *st, const nof_plugin *p, nof_params *params,
                   const nof_sizing *sizing, const nof_mesh *names, const char *label,
                   int verbosity)
{
    memset(st, 0, sizeof *st);
    st->plugin = p;
    st->params = *params;
    memset(params, 0, sizeof *params); /* ownership moves to the stage */
    st->sizing = sizing;
    st->names = names;
    snprintf(st->label, sizeof st->label, "%s", label ? label : p->name);
    st->verbosity = verbosity;
    st->log = stderr;
    st->progress_tty = verbosity >= NOF_LOG_WARN && isatty(2);
    return 0;
}

void nof_stage_fini(nof_stage *st)
{
    nof_params_free(&st->params);
    if (st->own_sizing)
        nof_sizing_free((nof_sizing *)st->sizing);
    cJSON_Delete(st->figures);
    st->figures = NULL;
}

nof_stage *nof_stage_create(const nof_plugin *p, const char *params_json,
                            const char *sizing_json, const nof_mesh *m, nof_error *err)
{
    cJSON *pj = NULL, *sj = NULL;
    nof_sizing *sz = NULL;
    nof_params ps = {0};
    nof_stage *st = NULL;
    if (params_json && !(pj = cJSON_Parse(params_json))) {
        nof_error_set(err, NOF_EPARSE, "params: malformed JSON");
        goto fail;
    }
    if (sizing_json && !(sj = cJSON_Parse(sizing_json))) {
        nof_error_set(err, NOF_EPARSE, "sizing: malformed JSON");
        goto fail;
    }
    if (nof_params_parse(p, pj, "params", &ps, err) || nof_sizing_parse(sj, "sizing", m, &sz, err))
        goto fail;
    if (!(st = calloc(1, sizeof *st)))
        goto fail;
    nof_stage_init(st, p, &ps, sz, m, p->name, NOF_LOG_WARN);
    st->own_sizing = 1;
    st->progress_tty = 0;
    cJSON_Delete(pj);
    cJSON_Delete(sj);
    return st;
fail:
    nof_params_free(&ps);
    nof_sizing_free(sz);
    cJSON_Delete(pj);
    cJSON_Delete(sj);
    return NULL;
}

void nof_stage_destroy(nof_stage *st)
{
    if (!st)
        return;
    nof_stage_fini(st);
    free(st);
}

const char *nof_stage_error(const nof_stage *st) { return st ? st->err.msg : ""; }

double nof_stage_figure(const nof_stage *st, const char *key)
{
    const cJSON *v = st && st->figures ? cJSON_GetObjectItemCaseSensitive(st->figures, key) : NULL;
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}
