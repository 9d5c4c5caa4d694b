/* Plugin parameters: validated against the plugin's declaration table. */
#ifndef NOF_HOST_PARAMS_H
#define NOF_HOST_PARAMS_H

#include <cjson/cJSON.h>
#include <noffset/plugin.h>

#include "util/error.h"

typedef struct nof_param_value {
    int set;    /* given in the pipeline */
    double num; /* BOOL, INT, REAL */
    char *str;  /* STRING, CHOICE (owned) */
} nof_param_value;

typedef struct nof_params {
    const nof_plugin *plugin;
    int n;
    nof_param_value *v; /* n entries, defaults filled in */
} nof_params;

/* Validates `obj` (a JSON object or NULL) against p's declarations.  `jpath` names the
 * object in messages ("stages[2].params").  On error *out is left empty. */
int nof_params_parse(const nof_plugin *p, const cJSON *obj, const char *jpath, nof_params *out,
                     nof_error *err);
void nof_params_free(nof_params *ps);
/* The declared default as text ("0.1", "true", "\"auto\""), for describe and docs. */
void nof_param_default_text(const nof_param_decl *d, char *buf, size_t n);
const char *nof_param_type_name(int type);

#endif
