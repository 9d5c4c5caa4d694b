/* The sizing specification (thesis Appendix B), localised by boundary name, region pair,
 * material pair, region or material, with global defaults.  Parsed once per run from the
 * pipeline's "sizing" object (or the geometry sidecar's "suggested" block) and validated
 * against the mesh's region and boundary names. */
#ifndef NOF_HOST_SIZING_H
#define NOF_HOST_SIZING_H

#include <cjson/cJSON.h>
#include <noffset/host.h>

#include "util/error.h"

typedef struct nof_sizing nof_sizing;

/* Thesis defaults. */
#define NOF_DEFAULT_HLOC 0.1
#define NOF_DEFAULT_FACTOR 1.3
#define NOF_DEFAULT_SUBDIVIDE 0
#define NOF_DEFAULT_MAXLEVEL 200
#define NOF_DEFAULT_TERMINATELINE 3
#define NOF_DEFAULT_HGLOB 1.0
#define NOF_DEFAULT_MAXANGLE 150.0

/* spec may be NULL (all defaults).  jpath names it in messages ("sizing", or
 * "geometry.json: suggested").  m gives the names to resolve. */
int nof_sizing_parse(const cJSON *spec, const char *jpath, const nof_mesh *m, nof_sizing **out,
                     nof_error *err);
void nof_sizing_free(nof_sizing *s);

int nof_sizing_boundary(const nof_sizing *s, const nof_mesh *m, int32_t marker, int32_t left,
                        int32_t right, int32_t into, nof_boundary_sizing *out);
int nof_sizing_region(const nof_sizing *s, const nof_mesh *m, int32_t region,
                      nof_region_sizing *out);
int nof_sizing_global(const nof_sizing *s, nof_global_sizing *out);
int nof_sizing_thinlayer(const nof_sizing *s, int32_t k, nof_thinlayer *out);

/* The sizing in force, as JSON (for the run report). */
cJSON *nof_sizing_json(const nof_sizing *s);

#endif
