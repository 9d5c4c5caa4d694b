/* The host side of the plugin ABI: the services table and stage contexts.
 * Framework code and unit tests use these; plugins see only <noffset/host.h>. */
#ifndef NOF_HOST_HOST_H
#define NOF_HOST_HOST_H

#include <noffset/host.h>

#include "util/error.h"

/* The table handed to every plugin (static storage, never NULL). */
const nof_host *nof_host_get(void);

/* A stage context outside a pipeline run, for unit tests and tools.
 *   params_json: the stage's "params" object as JSON text, or NULL (all defaults);
 *   sizing_json: a pipeline "sizing" object as JSON text, or NULL (thesis defaults);
 *   m: the mesh whose region / boundary names the sizing refers to.
 * Parameters and sizing are validated as in a pipeline; NULL with *err set on error. */
nof_stage *nof_stage_create(const nof_plugin *p, const char *params_json,
                            const char *sizing_json, const nof_mesh *m, nof_error *err);
void nof_stage_destroy(nof_stage *st);
/* The message recorded by h->fail, or "" */
const char *nof_stage_error(const nof_stage *st);
/* A figure recorded by h->report (NaN when absent). */
double nof_stage_figure(const nof_stage *st, const char *key);

#endif
