/* Pipelines: a JSON file naming the dimension, the input geometry, the sizing, an ordered
 * list of stages (plugins with parameters), an optional check and the outputs.
 * Everything is validated before the first stage runs (docs/pipelines.md). */
#ifndef NOF_PIPELINE_PIPELINE_H
#define NOF_PIPELINE_PIPELINE_H

#include <cjson/cJSON.h>

#include "util/error.h"

typedef struct nof_run_options {
    const char *pipeline_path;
    const char *input;        /* -i: overrides the pipeline's "input" */
    const char *output;       /* -o: replaces the pipeline's outputs; "none" writes nothing */
    const char *format;       /* --format: msh22, msh41, vtu, node, svg */
    int nsets;
    char **sets;              /* --set KEY=VALUE, applied to the pipeline JSON in order */
    int verbosity;            /* enum nof_log_level: -q ERROR, default WARN, -v INFO */
    const char *report_path;  /* --report FILE.json */
    int nplugin_dirs;
    char **plugin_dirs;       /* --plugin-path DIR */
} nof_run_options;

/* A finished run's figures (for `noffset bench`). */
typedef struct nof_run_result {
    cJSON *report;            /* the --report JSON (caller frees), NULL when not wanted */
} nof_run_result;

/* Loads, validates and runs a pipeline.  Returns 0 or a negative nof_status with the
 * one-line message in *err.  Writes nothing when any step fails.  With res != NULL the
 * run report is returned in res->report. */
int nof_pipeline_run(const nof_run_options *o, nof_run_result *res, nof_error *err);

/* Parses a JSON file, reporting "FILE:LINE:COL: malformed JSON" on error. */
int nof_json_load(const char *path, cJSON **out, nof_error *err);

/* Applies one "KEY=VALUE" assignment to a JSON document: KEY is a path such as
 * stages[2].params.hloc or sizing.global.hloc; VALUE is JSON (a bare word is a string). */
int nof_json_set(cJSON *root, const char *assignment, nof_error *err);

/* Writes text to path atomically (temporary file, then rename). */
int nof_write_text_atomic(const char *path, const char *text, nof_error *err);

/* The process's peak resident memory in bytes (for reports). */
long nof_peak_rss_bytes(void);

#endif
