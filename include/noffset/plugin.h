/* The plugin descriptor.  A plugin exports ONE symbol, nof_plugin_entry(), returning a
 * pointer to a static const nof_plugin.  nof_plugin_entry MUST run no code besides
 * returning that pointer and MUST NOT allocate: the host calls it to list and describe
 * plugins without running them.
 *
 *   static const nof_param_decl params[] = {
 *       [P_HLOC] = {"hloc", NOF_PT_REAL, "um", .def = 0.1, .min = 0, .max = 1e30,
 *                   .doc = "thickness of the first layer"},
 *   };
 *   static const nof_plugin plugin = {
 *       NOF_PLUGIN_HEADER, .name = "my-plugin", .version = "1.0", .summary = "...",
 *       .dims = NOF_DIM_2D, .nparams = NOF_COUNT(params), .params = params, .run = my_run};
 *   NOF_PLUGIN_DEFINE(plugin)
 *
 * Parameters are read in run() by their index in the table (h->param_real(st, P_HLOC)),
 * never by a re-typed name, and their defaults live only in the table: the host validates
 * every pipeline key against it, and `noffset describe` and the docs are generated from it.
 */
#ifndef NOFFSET_PLUGIN_H
#define NOFFSET_PLUGIN_H

#include "abi.h"
#include "mesh.h"

struct nof_host;
typedef struct nof_stage nof_stage; /* opaque: one stage of one run */

enum nof_param_type {
    NOF_PT_BOOL = 1,   /* JSON true/false; def = 0 or 1 */
    NOF_PT_INT = 2,    /* JSON integer in [min, max] */
    NOF_PT_REAL = 3,   /* JSON number in [min, max]; finite */
    NOF_PT_STRING = 4, /* JSON string; def_str */
    NOF_PT_CHOICE = 5  /* JSON string, one of choices (NULL-terminated); def_str */
};

typedef struct nof_param_decl {
    const char *name;   /* JSON key, [a-z][a-z0-9_]* */
    int32_t type;       /* enum nof_param_type */
    const char *unit;   /* "um", "deg", "" ... */
    double def;         /* default for BOOL, INT, REAL */
    const char *def_str;/* default for STRING, CHOICE */
    double min, max;    /* inclusive range for INT and REAL */
    const char *const *choices; /* CHOICE: NULL-terminated list */
    const char *doc;    /* one line for `noffset describe` and the docs */
} nof_param_decl;

#define NOF_DIM_2D 0x4u
#define NOF_DIM_3D 0x8u

/* Runs the stage on the mesh in place.  Returns 0, or the negative code returned by
 * h->fail(st, ...), which has already recorded a one-line message. */
typedef int (*nof_run_fn)(const struct nof_host *h, nof_stage *st, nof_mesh *m);

typedef struct nof_plugin {
    uint32_t abi_version;  /* NOF_ABI_VERSION the plugin was built with: frozen field */
    uint32_t struct_size;  /* sizeof(nof_plugin) of that build: frozen field */
    const char *name;      /* e.g. "2d-noffset" */
    const char *version;   /* the plugin's own version */
    const char *summary;   /* one line */
    uint32_t dims;         /* NOF_DIM_2D | NOF_DIM_3D */
    int32_t nparams;
    const nof_param_decl *params;
    nof_run_fn run;
    /* optional: further interfaces by id, NULL when unknown */
    const void *(*extension)(const char *id);
} nof_plugin;

#define NOF_PLUGIN_HEADER NOF_ABI_VERSION, (uint32_t)sizeof(nof_plugin)
#define NOF_COUNT(a) ((int32_t)(sizeof(a) / sizeof((a)[0])))
#define NOF_PLUGIN_ENTRY_SYMBOL "nof_plugin_entry"

#define NOF_PLUGIN_DEFINE(desc)                                                         \
    NOF_EXPORT const nof_plugin *nof_plugin_entry(void);                               \
    NOF_EXPORT const nof_plugin *nof_plugin_entry(void) { return &(desc); }

#endif
