/* Pipeline runner: load JSON, apply --set, validate every key, plugin and parameter,
 * read the geometry, run the stages with per-stage figures, check, write atomically. */
#include "pipeline/pipeline.h"

#include <libgen.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check/check.h"
#include "host/stage.h"
#include "io/io.h"
#include "io/io_internal.h"
#include "loader/loader.h"
#include "mesh/mesh.h"
#include "pipeline/prepare.h"
#include "util/suggest.h"

enum { REQ_NONE, REQ_VALID, REQ_CONFORMING, REQ_BMCDT };
static const char *const require_names[] = {"none", "valid", "conforming", "bmcdt", NULL};

typedef struct output_spec {
    char *path;
    nof_write_options wo;
} output_spec;

typedef struct pipeline {
    cJSON *json;
    char *dir;               /* the pipeline file's folder: relative paths start there */
    char name[128];
    int dim;
    char *input;             /* resolved geometry path */
    int nstages;
    const nof_loaded_plugin **plugins;
    nof_params *params;
    int check_require;       /* REQ_* */
    uint32_t check_allow;    /* NOF_CHECK_ALLOW_* from check.allow */
    int check_given;
    int noutputs;
    output_spec *outputs;
} pipeline;

static void pipeline_free(pipeline *p)
{
    cJSON_Delete(p->json);
    free(p->dir);
    free(p->input);
    for (int i = 0; i < p->nstages; i++)
        if (p->params)
            nof_params_free(&p->params[i]);
    free(p->params);
    free(p->plugins);
    for (int i = 0; i < p->noutputs; i++)
        free(p->outputs[i].path);
    free(p->outputs);
}

static char *join_path(const char *dir, const char *rel)
{
    if (rel[0] == '/' || !dir)
        return strdup(rel);
    size_t n = strlen(dir) + strlen(rel) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", dir, rel);
    return s;
}

static int check_keys(const cJSON *o, const char *path, const char *const *allowed, int n,
                      nof_error *err)
{
    for (const cJSON *it = o->child; it; it = it->next) {
        int ok = 0;
        for (int i = 0; i < n; i++)
            ok |= strcmp(allowed[i], it->string) == 0;
        if (!ok) {
            const char *hint = nof_suggest(it->string, allowed, n);
            return nof_error_set(err, NOF_EINVAL, "%s%s%s: unknown key%s%s%s", path,
                                 *path ? "." : "", it->string, hint ? "; did you mean " : "",
                                 hint ? hint : "", hint ? "?" : "");
        }
    }
    return 0;
}

static int parse_output(const cJSON *o, const char *jp, const char *fmt_override, output_spec *out,
                        nof_error *err)
{
    static const char *const keys[] = {"path", "format", "scale", "keep_quads", "zoom", "width"};
    nof_write_options_init(&out->wo);
    if (!cJSON_IsObject(o))
        return nof_error_set(err, NOF_EINVAL, "%s: expected an object {\"path\": ...}", jp);
    int rc = check_keys(o, jp, keys, 6, err);
    if (rc)
        return rc;
    const cJSON *path = cJSON_GetObjectItemCaseSensitive(o, "path");
    if (!cJSON_IsString(path) || !*path->valuestring)
        return nof_error_set(err, NOF_EINVAL, "%s.path: expected a file name", jp);
    if (!(out->path = strdup(path->valuestring)))
        return NOF_ENOMEM;
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(o, "format");
    char p[256];
    if (fmt_override) {
        snprintf(p, sizeof p, "--format");
        rc = nof_format_from_name(fmt_override, &out->wo.format, err);
    } else if (fmt) {
        snprintf(p, sizeof p, "%s.format", jp);
        if (!cJSON_IsString(fmt))
            return nof_error_set(err, NOF_EINVAL, "%s: expected a format name", p);
        rc = nof_format_from_name(fmt->valuestring, &out->wo.format, err);
    } else {
        rc = nof_format_from_path(out->path, &out->wo.format, err);
    }
    if (rc)
        return rc;
    const cJSON *scale = cJSON_GetObjectItemCaseSensitive(o, "scale");
    if (scale) {
        if (!cJSON_IsNumber(scale) || !isfinite(scale->valuedouble) || !(scale->valuedouble > 0))
            return nof_error_set(err, NOF_EINVAL, "%s.scale: expected a positive number", jp);
        out->wo.scale = scale->valuedouble;
    }
    const cJSON *kq = cJSON_GetObjectItemCaseSensitive(o, "keep_quads");
    if (kq) {
        if (!cJSON_IsBool(kq))
            return nof_error_set(err, NOF_EINVAL, "%s.keep_quads: expects true or false", jp);
        out->wo.keep_quads = cJSON_IsTrue(kq);
    }
    const cJSON *zoom = cJSON_GetObjectItemCaseSensitive(o, "zoom");
    if (zoom) {
        if (!cJSON_IsArray(zoom) || cJSON_GetArraySize(zoom) != 4)
            return nof_error_set(err, NOF_EINVAL, "%s.zoom: expected [xmin, ymin, xmax, ymax]", jp);
        int k = 0;
        for (const cJSON *it = zoom->child; it; it = it->next, k++) {
            if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
                return nof_error_set(err, NOF_EINVAL, "%s.zoom[%d]: expected a number", jp, k);
            out->wo.svg_window[k] = it->valuedouble;
        }
        if (!(out->wo.svg_window[2] > out->wo.svg_window[0] &&
              out->wo.svg_window[3] > out->wo.svg_window[1]))
            return nof_error_set(err, NOF_EINVAL, "%s.zoom: empty window", jp);
        out->wo.svg_zoom = 1;
    }
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "width");
    if (w) {
        if (!cJSON_IsNumber(w) || w->valuedouble < 16 || w->valuedouble > 100000 ||
            w->valuedouble != floor(w->valuedouble))
            return nof_error_set(err, NOF_EINVAL, "%s.width: expected pixels in [16, 100000]", jp);
        out->wo.svg_width = (int32_t)w->valuedouble;
    }
    return 0;
}

/* Validates everything but the sizing (which needs the geometry's names). */
static int pipeline_load(const nof_run_options *o, pipeline *p, nof_error *err)
{
    static const char *const top[] = {"pipeline", "description", "dimension", "input", "sizing",
                                      "plugin_path", "stages", "check", "outputs"};
    const char *file = o->pipeline_path;
    int rc = nof_json_load(file, &p->json, err);
    if (rc)
        return rc;
    for (int i = 0; i < o->nsets; i++)
        if ((rc = nof_json_set(p->json, o->sets[i], err)))
            return rc;
    char *tmp = strdup(file);
    if (!tmp)
        return NOF_ENOMEM;
    p->dir = strdup(dirname(tmp));
    free(tmp);
    tmp = strdup(file);
    if (!tmp || !p->dir) {
        free(tmp);
        return NOF_ENOMEM;
    }
    snprintf(p->name, sizeof p->name, "%s", basename(tmp));
    free(tmp);
    char *dot = strrchr(p->name, '.');
    if (dot)
        *dot = '\0';
    const cJSON *j = p->json;
    if (!cJSON_IsObject(j))
        return nof_error_set(err, NOF_EINVAL, "%s: a pipeline is a JSON object", file);
    if ((rc = check_keys(j, "", top, 9, err))) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        nof_error_clear(err);
        return nof_error_set(err, rc, "%s: %s", file, msg);
    }
    const cJSON *dim = cJSON_GetObjectItemCaseSensitive(j, "dimension");
    if (!cJSON_IsNumber(dim) || (dim->valuedouble != 2 && dim->valuedouble != 3))
        return nof_error_set(err, NOF_EINVAL, "%s: dimension: expected 2 or 3", file);
    p->dim = (int)dim->valuedouble;
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(j, "pipeline");
    if (name && !cJSON_IsString(name))
        return nof_error_set(err, NOF_EINVAL, "%s: pipeline: expected a name", file);
    const cJSON *desc = cJSON_GetObjectItemCaseSensitive(j, "description");
    if (desc && !cJSON_IsString(desc))
        return nof_error_set(err, NOF_EINVAL, "%s: description: expected a string", file);
    /* input geometry: -i wins, else the pipeline's "input" (relative to the pipeline) */
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(j, "input");
    if (in && !cJSON_IsString(in))
        return nof_error_set(err, NOF_EINVAL, "%s: input: expected a file name", file);
    if (o->input)
        p->input = strdup(o->input);
    else if (in)
        p->input = join_path(p->dir, in->valuestring);
    else
        return nof_error_set(err, NOF_EINVAL,
                             "%s: no input geometry: give -i GEOMETRY or \"input\" in the pipeline",
                             file);
    if (!p->input)
        return NOF_ENOMEM;
    /* plugin search path */
    const cJSON *pp = cJSON_GetObjectItemCaseSensitive(j, "plugin_path");
    if (pp) {
        if (!cJSON_IsArray(pp))
            return nof_error_set(err, NOF_EINVAL, "%s: plugin_path: expected an array of folders",
                                 file);
        for (const cJSON *it = pp->child; it; it = it->next) {
            if (!cJSON_IsString(it))
                return nof_error_set(err, NOF_EINVAL, "%s: plugin_path: expected folder names", file);
            char *d = join_path(p->dir, it->valuestring);
            if (!d)
                return NOF_ENOMEM;
            char *r = realpath(d, NULL);
            free(d);
            if (!r)
                return nof_error_set(err, NOF_EIO, "%s: plugin_path: no folder '%s'", file,
                                     it->valuestring);
            nof_loader_add_dir(r);
            free(r);
        }
    }
    for (int i = 0; i < o->nplugin_dirs; i++)
        nof_loader_add_dir(o->plugin_dirs[i]);
    /* stages: every plugin loaded and every parameter validated now */
    const cJSON *stages = cJSON_GetObjectItemCaseSensitive(j, "stages");
    if (!cJSON_IsArray(stages) || cJSON_GetArraySize(stages) == 0)
        return nof_error_set(err, NOF_EINVAL, "%s: stages: expected a non-empty array", file);
    p->nstages = cJSON_GetArraySize(stages);
    p->plugins = calloc((size_t)p->nstages, sizeof *p->plugins);
    p->params = calloc((size_t)p->nstages, sizeof *p->params);
    if (!p->plugins || !p->params)
        return NOF_ENOMEM;
    int k = 0;
    for (const cJSON *s = stages->child; s; s = s->next, k++) {
        static const char *const skeys[] = {"plugin", "params", "comment"};
        char jp[64];
        snprintf(jp, sizeof jp, "stages[%d]", k);
        if (!cJSON_IsObject(s))
            return nof_error_set(err, NOF_EINVAL, "%s: %s: expected {\"plugin\": ..., \"params\": ...}",
                                 file, jp);
        if ((rc = check_keys(s, jp, skeys, 3, err))) {
            char msg[sizeof err->msg];
            snprintf(msg, sizeof msg, "%s", err->msg);
            nof_error_clear(err);
            return nof_error_set(err, rc, "%s: %s", file, msg);
        }
        const cJSON *pl = cJSON_GetObjectItemCaseSensitive(s, "plugin");
        if (!cJSON_IsString(pl))
            return nof_error_set(err, NOF_EINVAL, "%s: %s.plugin: expected a plugin name", file, jp);
        nof_error lerr = {0};
        if ((rc = nof_loader_load(pl->valuestring, &p->plugins[k], &lerr)))
            return nof_error_set(err, rc, "%s: %s.plugin: %s", file, jp, lerr.msg);
        const nof_plugin *d = p->plugins[k]->desc;
        uint32_t want = p->dim == 2 ? NOF_DIM_2D : NOF_DIM_3D;
        if (!(d->dims & want))
            return nof_error_set(err, NOF_EINVAL, "%s: %s.plugin: %s does not support %dD", file, jp,
                                 d->name, p->dim);
        char pjp[80];
        snprintf(pjp, sizeof pjp, "%s.params", jp);
        nof_error perr = {0};
        if ((rc = nof_params_parse(d, cJSON_GetObjectItemCaseSensitive(s, "params"), pjp,
                                   &p->params[k], &perr)))
            return nof_error_set(err, rc, "%s: %s", file, perr.msg);
    }
    /* check */
    const cJSON *chk = cJSON_GetObjectItemCaseSensitive(j, "check");
    p->check_require = REQ_NONE;
    if (chk) {
        static const char *const ckeys[] = {"require", "allow"};
        if (!cJSON_IsObject(chk))
            return nof_error_set(err, NOF_EINVAL, "%s: check: expected {\"require\": ...}", file);
        if ((rc = check_keys(chk, "check", ckeys, 2, err))) {
            char msg[sizeof err->msg];
            snprintf(msg, sizeof msg, "%s", err->msg);
            nof_error_clear(err);
            return nof_error_set(err, rc, "%s: %s", file, msg);
        }
        p->check_given = 1;
        p->check_require = REQ_BMCDT;
        const cJSON *req = cJSON_GetObjectItemCaseSensitive(chk, "require");
        if (req) {
            int found = -1;
            for (int i = 0; require_names[i]; i++)
                if (cJSON_IsString(req) && strcmp(req->valuestring, require_names[i]) == 0)
                    found = i;
            if (found < 0)
                return nof_error_set(err, NOF_EINVAL,
                                     "%s: check.require: expected none, valid, conforming or bmcdt",
                                     file);
            p->check_require = found;
        }
        /* "allow": a name or a list of names of deviations the verdict accepts */
        const cJSON *allow = cJSON_GetObjectItemCaseSensitive(chk, "allow");
        const cJSON *one = cJSON_IsArray(allow) ? allow->child : allow;
        for (; one; one = cJSON_IsArray(allow) ? one->next : NULL)
            if (!cJSON_IsString(one) ||
                nof_check_allow_from_name(one->valuestring, &p->check_allow))
                return nof_error_set(err, NOF_EINVAL,
                                     "%s: check.allow: expected \"sliver-deviations\" (or a "
                                     "list of it)", file);
    }
    /* outputs: -o replaces them */
    if (o->output) {
        if (strcmp(o->output, "none") == 0) {
            p->noutputs = 0;
        } else {
            p->noutputs = 1;
            if (!(p->outputs = calloc(1, sizeof *p->outputs)))
                return NOF_ENOMEM;
            cJSON *spec = cJSON_CreateObject();
            cJSON_AddStringToObject(spec, "path", o->output);
            rc = parse_output(spec, "-o", o->format, &p->outputs[0], err);
            cJSON_Delete(spec);
            if (rc)
                return rc;
        }
    } else {
        const cJSON *outs = cJSON_GetObjectItemCaseSensitive(j, "outputs");
        if (outs && !cJSON_IsArray(outs))
            return nof_error_set(err, NOF_EINVAL, "%s: outputs: expected an array", file);
        p->noutputs = outs ? cJSON_GetArraySize(outs) : 0;
        if (p->noutputs && !(p->outputs = calloc((size_t)p->noutputs, sizeof *p->outputs)))
            return NOF_ENOMEM;
        k = 0;
        for (const cJSON *it = outs ? outs->child : NULL; it; it = it->next, k++) {
            char jp[64];
            snprintf(jp, sizeof jp, "outputs[%d]", k);
            nof_error oerr = {0};
            if ((rc = parse_output(it, jp, o->format, &p->outputs[k], &oerr)))
                return nof_error_set(err, rc, "%s: %s", file, oerr.msg);
        }
    }
    return 0;
}

/* "{name}" in an output path is the geometry's base name, "{pipeline}" the pipeline's. */
static char *expand_output(const char *tmpl, const char *geom, const char *pipe)
{
    char base[256];
    const char *slash = strrchr(geom, '/');
    snprintf(base, sizeof base, "%s", slash ? slash + 1 : geom);
    char *dot = strrchr(base, '.');
    if (dot)
        *dot = '\0';
    size_t cap = strlen(tmpl) + 4 * (strlen(base) + strlen(pipe)) + 1;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    size_t n = 0;
    for (const char *c = tmpl; *c;) {
        if (strncmp(c, "{name}", 6) == 0 && n + strlen(base) < cap) {
            n += (size_t)snprintf(out + n, cap - n, "%s", base);
            c += 6;
        } else if (strncmp(c, "{pipeline}", 10) == 0 && n + strlen(pipe) < cap) {
            n += (size_t)snprintf(out + n, cap - n, "%s", pipe);
            c += 10;
        } else if (n + 1 < cap) {
            out[n++] = *c++;
        } else
            break;
    }
    out[n] = '\0';
    return out;
}

/* Removes a written output and the sibling files of the .node format. */
static void remove_output(const char *path)
{
    static const char *const siblings[] = {".ele", ".poly", ".face"};
    remove(path);
    if (strcmp(io_extension(path), ".node") != 0)
        return;
    for (int i = 0; i < 3; i++) {
        char *s = io_sibling(path, siblings[i]);
        if (s)
            remove(s);
        free(s);
    }
}

static cJSON *mesh_counts(cJSON *o, const nof_mesh *m)
{
    int32_t max_layer = NOF_LAYER_NONE;
    for (nof_idx i = 0; i < m->np; i++)
        if (m->layer[i] > max_layer)
            max_layer = m->layer[i];
    nof_idx front = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        front += (m->bflags[j] & NOF_BF_FRONT) != 0;
    cJSON_AddNumberToObject(o, "points", m->np);
    cJSON_AddNumberToObject(o, "boundary_entities", m->nb);
    cJSON_AddNumberToObject(o, "front_edges", front);
    cJSON_AddNumberToObject(o, "elements", m->ne);
    cJSON_AddNumberToObject(o, "cells", m->ncell);
    cJSON_AddNumberToObject(o, "max_layer", max_layer);
    return o;
}

static int check_passes(const nof_check_report *r, int require)
{
    switch (require) {
    case REQ_VALID: return r->valid == 1;
    case REQ_CONFORMING: return r->valid == 1 && r->conforming == 1;
    case REQ_BMCDT: return r->bmcdt == 1;
    default: return 1;
    }
}

/* Largest distance (float, for the report) of the vertices of the geometry entities of
 * `now` from the entities of `from` with the same marker (segments / facet triangles). */
static double one_sided_deviation(const nof_mesh *input, const nof_mesh *now)
{
    int d = now->dim;
    double worst = 0;
    for (nof_idx j = 0; j < now->nb; j++) {
        if (!(now->bflags[j] & NOF_BF_GEOMETRY))
            continue;
        for (int v = 0; v < d; v++) {
            const double *q = now->xyz + (size_t)d * now->bverts[(size_t)d * j + v];
            double best = HUGE_VAL;
            for (nof_idx i = 0; i < input->nb && best > 0; i++) {
                if (input->bmarker[i] != now->bmarker[j] || !(input->bflags[i] & NOF_BF_GEOMETRY))
                    continue;
                double dist = d == 2 ? nof_point_segment_distance2d(input, i, q)
                                     : nof_point_triangle_distance3d(input, i, q);
                if (dist < best)
                    best = dist;
            }
            if (best > worst && best < HUGE_VAL)
                worst = best;
        }
    }
    return worst;
}

/* Both ways: points moved off the input, and input corners cut off (a removed vertex). */
static double geometry_deviation(const nof_mesh *input, const nof_mesh *now)
{
    double a = one_sided_deviation(input, now), b = one_sided_deviation(now, input);
    return a > b ? a : b;
}

/* How far a boundary-grid stage may move the geometry: the largest thinlayer
 * deviationdist (2D-Thin's deliberate change), else rounding only. */
static double allowed_deviation(const nof_sizing *sz, const nof_mesh *m)
{
    nof_global_sizing g;
    nof_sizing_global(sz, &g);
    double lim = 0;
    for (int32_t k = 0; k < g.nthinlayers; k++) {
        nof_thinlayer t;
        if (nof_sizing_thinlayer(sz, k, &t) == 0 && t.deviationdist > lim)
            lim = t.deviationdist;
    }
    double ext = 0;
    for (nof_idx i = 0; i < m->np; i++)
        for (int k = 0; k < m->dim; k++)
            if (fabs(m->xyz[(size_t)m->dim * i + k]) > ext)
                ext = fabs(m->xyz[(size_t)m->dim * i + k]);
    return lim + 1e-12 * ext;
}

/* The geometry the final check proves conformity to: the input, or, when a stage of the
 * boundary-grid phase (the stages before any element exists) adapted it on purpose, the
 * PSLG/PLC as that phase left it -- provided it stays within allowed_deviation of the
 * input, which is checked and reported here. */
typedef struct reference_geometry {
    nof_mesh *input;     /* as read and prepared */
    nof_mesh *current;   /* NULL while it is the input */
    double deviation;    /* of current from input */
    int stage;           /* the last stage that changed it, or -1 */
} reference_geometry;

static int snapshot_geometry(reference_geometry *rg, const nof_mesh *m, const nof_sizing *sz,
                             int k, const char *label, cJSON *rs, nof_error *err)
{
    if (!rg->input || m->ne != 0 || m->ncell != 0)
        return 0;
    double dev = geometry_deviation(rg->input, m);
    double lim = allowed_deviation(sz, rg->input);
    cJSON_AddNumberToObject(rs, "geometry_deviation", dev);
    if (dev > lim)
        return nof_error_set(err, NOF_EALGO,
                             "%s: moved the geometry by %g, more than allowed (%g: the largest "
                             "thinlayer deviationdist)",
                             label, dev, lim);
    nof_mesh *c = nof_mesh_clone(m);
    if (!c)
        return NOF_ENOMEM;
    nof_mesh_free(rg->current);
    rg->current = c;
    rg->deviation = dev;
    rg->stage = k;
    return 0;
}

static int run_stages(const nof_run_options *o, pipeline *p, nof_mesh *m, const nof_sizing *sz,
                      reference_geometry *rg, cJSON *rstages, nof_error *err)
{
    const nof_host *h = nof_host_get();
    for (int k = 0; k < p->nstages; k++) {
        const nof_plugin *d = p->plugins[k]->desc;
        nof_stage st;
        char label[128];
        snprintf(label, sizeof label, "stages[%d] %s", k, d->name);
        nof_stage_init(&st, d, &p->params[k], sz, m, label, o->verbosity);
        double t0 = h->wtime();
        int rc = d->run(h, &st, m);
        double dt = h->wtime() - t0;
        if (st.progress_shown > 0)
            fputc('\n', stderr);
        if (rc == 0 && st.err.code)
            rc = st.err.code;
        if (rc) {
            nof_error_set(err, rc < 0 ? rc : NOF_EALGO, "%s: %s", label,
                          st.err.msg[0] ? st.err.msg : "failed without a message");
            nof_stage_fini(&st);
            return rc < 0 ? rc : NOF_EALGO;
        }
        cJSON *rs = cJSON_CreateObject();
        cJSON_AddStringToObject(rs, "plugin", d->name);
        cJSON_AddNumberToObject(rs, "wall_s", dt);
        mesh_counts(rs, m);
        if (st.figures) {
            cJSON_AddItemToObject(rs, "figures", st.figures);
            st.figures = NULL;
        }
        cJSON_AddItemToArray(rstages, rs);
        if ((rc = snapshot_geometry(rg, m, sz, k, label, rs, err))) {
            nof_stage_fini(&st);
            return rc;
        }
        if (o->verbosity >= NOF_LOG_WARN)
            fprintf(stderr, "%-28s %9.2f ms  points %-9d elements %-9d cells %d\n", label,
                    1e3 * dt, m->np, m->ne, m->ncell);
        nof_stage_fini(&st);
    }
    return 0;
}

/* The stages and the check allocate and free arrays of the mesh's size one after the
 * other, and a first touch of fresh memory is costly (25 us a page on a virtual
 * machine: a fifth of a small run).  glibc's adaptive threshold maps a block anew and
 * unmaps it on free, and trims the heap, so each stage page-faults the memory of the
 * last one again: keep blocks up to 4 MB in the heap and freed memory up to 128 MB in
 * the process.  Larger blocks stay mapped (realloc moves them by remapping; from the
 * heap, growing arrays fragment it: 35% more peak memory at 64 MB). */
static void keep_freed_memory(void)
{
#ifdef __GLIBC__
    static int done;
    if (!done) {
        mallopt(M_MMAP_THRESHOLD, 4 << 20);
        mallopt(M_TRIM_THRESHOLD, 128 << 20);
        done = 1;
    }
#endif
}

int nof_pipeline_run(const nof_run_options *o, nof_run_result *res, nof_error *err)
{
    keep_freed_memory();
    pipeline p = {0};
    nof_mesh *m = NULL;
    reference_geometry rg = {.stage = -1};
    cJSON *suggested = NULL, *report = NULL;
    nof_sizing *sz = NULL;
    nof_check_report cr;
    int have_cr = 0;
    const nof_host *h = nof_host_get();
    double t_start = h->wtime();
    int rc = pipeline_load(o, &p, err);
    if (rc)
        goto done;
    if ((rc = nof_read_geometry(p.input, &m, &suggested, err)))
        goto done;
    if (m->dim != p.dim) {
        rc = nof_error_set(err, NOF_EINVAL, "%s: a %dD geometry, but %s is a %dD pipeline", p.input,
                           m->dim, o->pipeline_path, p.dim);
        goto done;
    }
    /* sizing: the pipeline's, else the sidecar's suggestion */
    const cJSON *spec = cJSON_GetObjectItemCaseSensitive(p.json, "sizing");
    char where[600];
    if (spec)
        snprintf(where, sizeof where, "%s: sizing", o->pipeline_path);
    else
        snprintf(where, sizeof where, "%s sidecar: suggested", p.input);
    if ((rc = nof_sizing_parse(spec ? spec : suggested, where, m, &sz, err)))
        goto done;
    if ((rc = nof_prepare_geometry_named(m, p.input, err)))
        goto done;
    if (p.check_require != REQ_NONE || p.check_given)
        if (!(rg.input = nof_mesh_clone(m))) {
            rc = NOF_ENOMEM;
            goto done;
        }
    report = cJSON_CreateObject();
    cJSON_AddStringToObject(report, "pipeline", o->pipeline_path);
    cJSON_AddStringToObject(report, "input", p.input);
    cJSON_AddNumberToObject(report, "dimension", p.dim);
    cJSON *rstages = cJSON_AddArrayToObject(report, "stages");
    cJSON_AddItemToObject(report, "sizing", nof_sizing_json(sz));
    if ((rc = run_stages(o, &p, m, sz, &rg, rstages, err)))
        goto done;
    const nof_mesh *geometry = rg.current ? rg.current : rg.input;
    if (rg.current && o->verbosity >= NOF_LOG_INFO)
        fprintf(stderr, "check against the geometry as stages[%d] left it (moved by %g)\n",
                rg.stage, rg.deviation);
    int32_t *flags = NULL;
    if (p.check_given) {
        nof_check_options co = {.checks = NOF_CHECK_ALL, .want_flags = 1, .geometry = geometry,
                                .allow = p.check_allow};
        double t0 = h->wtime();
        if ((rc = nof_check_mesh(m, &co, &cr, err)))
            goto done;
        have_cr = 1;
        cJSON *cj = nof_check_report_json(&cr);
        if (cj) {
            cJSON_AddNumberToObject(cj, "geometry_deviation", rg.deviation);
            cJSON_AddNumberToObject(cj, "geometry_stage", rg.stage);
            cJSON_AddNumberToObject(cj, "wall_s", h->wtime() - t0);
            cJSON_AddItemToObject(report, "check", cj);
        }
        if (o->verbosity >= NOF_LOG_WARN) {
            fprintf(stderr, "%-28s %9.2f ms  %s\n", "check", 1e3 * (h->wtime() - t0),
                    cr.bmcdt == 1 ? "BMCDT" : cr.valid != 1 ? "INVALID" : cr.conforming != 1
                                                                          ? "not conforming"
                                                                          : "not BMCDT");
            if (o->verbosity >= NOF_LOG_INFO)
                nof_check_report_print(&cr, stderr);
        }
        if (!check_passes(&cr, p.check_require)) {
            rc = nof_error_set(err, NOF_ECHECK,
                               "check failed (require %s): valid %d, conforming %d, Delaunay "
                               "violations %lld, boundary-sphere violations %lld; nothing written",
                               require_names[p.check_require], cr.valid, cr.conforming,
                               (long long)cr.delaunay_elements, (long long)cr.boundary_violations);
            goto done;
        }
        flags = cr.flags;
    }
    cJSON *routs = cJSON_AddArrayToObject(report, "outputs");
    for (int i = 0; i < p.noutputs; i++) {
        char *path = expand_output(p.outputs[i].path, p.input, p.name);
        if (!path) {
            rc = NOF_ENOMEM;
            goto done;
        }
        nof_cell_flags cf = {"check_flags", flags};
        if (flags) {
            p.outputs[i].wo.nflags = 1;
            p.outputs[i].wo.flags = &cf;
        }
        rc = nof_write_mesh(m, path, &p.outputs[i].wo, err);
        if (rc == 0) {
            cJSON_AddItemToArray(routs, cJSON_CreateString(path));
            if (o->verbosity >= NOF_LOG_WARN)
                fprintf(stderr, "wrote %s\n", path);
        }
        free(path);
        if (rc) {
            /* a failed run leaves no output: take back what this run already wrote */
            for (const cJSON *w = routs->child; w; w = w->next)
                remove_output(w->valuestring);
            goto done;
        }
    }
    cJSON_AddItemToObject(report, "mesh", mesh_counts(cJSON_CreateObject(), m));
    cJSON_AddNumberToObject(report, "total_s", h->wtime() - t_start);
    cJSON_AddNumberToObject(report, "peak_rss_bytes", (double)nof_peak_rss_bytes());
    if (o->report_path) {
        char *text = cJSON_Print(report);
        nof_error werr = {0};
        rc = text ? nof_write_text_atomic(o->report_path, text, &werr) : NOF_ENOMEM;
        free(text);
        if (rc) {
            nof_error_set(err, rc, "%s", werr.msg);
            goto done;
        }
    }
    if (o->verbosity >= NOF_LOG_WARN)
        fprintf(stderr, "total %.2f ms, %d points, %d elements, peak memory %.1f MB\n",
                1e3 * (h->wtime() - t_start), m->np, m->ne + m->ncell,
                (double)nof_peak_rss_bytes() / 1e6);
    if (res) {
        res->report = report;
        report = NULL;
    }
done:
    if (have_cr)
        nof_check_report_free(&cr);
    cJSON_Delete(report);
    cJSON_Delete(suggested);
    nof_sizing_free(sz);
    nof_mesh_free(m);
    nof_mesh_free(rg.input);
    nof_mesh_free(rg.current);
    pipeline_free(&p);
    return rc;
}
