/* The host services table, handed to every plugin call as `const nof_host *h`.
 *
 * Sectioned and APPEND-ONLY: a block added in ABI minor version N is marked "since 1.N"
 * and a plugin built against 1.M (M < N) simply never looks past what it knows.
 * Plugins never reach into host internals; everything they may use is here.
 */
#ifndef NOFFSET_HOST_H
#define NOFFSET_HOST_H

#include <stdarg.h>

#include "abi.h"
#include "mesh.h"
#include "plugin.h"
#include "predicates.h"

struct nof_dt2_api; /* 2D (constrained) Delaunay kernel, <noffset/delaunay2d.h> */
struct nof_dt3_api; /* 3D Delaunay kernel and CDK, <noffset/delaunay3d.h> */

enum nof_log_level { NOF_LOG_ERROR = 0, NOF_LOG_WARN = 1, NOF_LOG_INFO = 2, NOF_LOG_DEBUG = 3 };

/* Sizing at one boundary entity (thesis Appendix B), resolved by the host from the
 * pipeline's sizing block (or the geometry sidecar's "suggested" block): the most
 * specific matching entry wins (boundary name > region pair > material pair > global),
 * a later entry of the same specificity over an earlier one, key by key. */
typedef struct nof_boundary_sizing {
    double hloc;       /* um: thickness of the first offsetting layer */
    double factor;     /* growth factor of layer thickness from layer k to k+1 */
    int32_t subdivide; /* number of anisotropy-enhancing subdivisions (0 = none) */
    int32_t maxlevel;  /* maximum number of layers (interface value, else region, else global) */
    double hglob;      /* um: boundary-grid edge length, already capped by the maxedgelength
                        * of the regions on both sides */
    int32_t grows;     /* 1 when a front grows from this boundary into the queried region */
} nof_boundary_sizing;

typedef struct nof_region_sizing {
    double maxedgelength; /* um: longest edge allowed in the region (HUGE_VAL = none) */
    int32_t maxlevel;     /* maximum number of layers grown into the region */
    int32_t terminateline;/* number of rigid layers before 2D-Terminateline may act */
    double maxangle;      /* degrees: largest angle the refinement allows in the region */
} nof_region_sizing;

typedef struct nof_global_sizing {
    int32_t balance;      /* 1: neighbouring boundary edges differ by at most a factor 2 */
    int32_t refine;       /* 1: refine the boundary grid at bends (RefineCurvature) */
    double maxangle;      /* degrees, global default */
    int32_t nthinlayers;  /* number of thinlayer blocks */
} nof_global_sizing;

typedef struct nof_thinlayer {
    int32_t region[3];    /* A, B, C: B is the thin layer between A and C */
    double thickness;     /* um: B is treated where it is thinner than this */
    double deviationdist; /* um: largest allowed geometry change */
    double deviationportion; /* largest change relative to the layer thickness */
    double angle;         /* degrees: the faces must be parallel within this */
} nof_thinlayer;

typedef struct nof_host {
    uint32_t abi_version; /* frozen field */
    uint32_t struct_size; /* frozen field */

    /* ---- since 1.0: messages ---- */
    /* Log a line (no trailing newline needed).  Plugins never print themselves. */
    void (*log)(nof_stage *st, int level, const char *fmt, ...) NOF_PRINTF(3, 4);
    /* Record the stage's one-line error and return `code` (negative):
     *     return h->fail(st, NOF_EGEOM, "segment %d crosses segment %d", a, b); */
    int (*fail)(nof_stage *st, int code, const char *fmt, ...) NOF_PRINTF(3, 4);
    /* Progress of a long stage, fraction in [0, 1]; shown when stderr is a terminal. */
    void (*progress)(nof_stage *st, double fraction);
    /* A named figure of this stage for the run report (e.g. "points_added"). */
    void (*report)(nof_stage *st, const char *key, double value);

    /* ---- since 1.0: parameters, by index into the plugin's parameter table ---- */
    int (*param_bool)(const nof_stage *st, int idx);
    int64_t (*param_int)(const nof_stage *st, int idx);
    double (*param_real)(const nof_stage *st, int idx);
    const char *(*param_str)(const nof_stage *st, int idx); /* borrowed, valid for the run */
    int (*param_is_set)(const nof_stage *st, int idx);      /* given in the pipeline */

    /* ---- since 1.0: sizing (thesis Appendix B) ---- */
    /* Boundary entity with `marker` (NOF_NONE for a front edge that is no geometry
     * boundary) between regions `left` and `right` (NOF_NONE = outside); `into` is the
     * region the caller asks about for `grows`. */
    int (*sizing_boundary)(const nof_stage *st, int32_t marker, int32_t left, int32_t right,
                           int32_t into, nof_boundary_sizing *out);
    int (*sizing_region)(const nof_stage *st, int32_t region, nof_region_sizing *out);
    int (*sizing_global)(const nof_stage *st, nof_global_sizing *out);
    int (*sizing_thinlayer)(const nof_stage *st, int32_t k, nof_thinlayer *out);

    /* ---- since 1.0: timers ---- */
    double (*wtime)(void); /* seconds, monotonic */

    /* ---- since 1.0: mesh growth.  ANY of these may move ANY mesh array. ---- */
    int (*mesh_reserve)(nof_mesh *m, nof_idx np, nof_idx nb, nof_idx ne, nof_idx ncell,
                        nof_idx ncellv); /* capacities at least these (absolute counts) */
    int (*mesh_add_point)(nof_mesh *m, const double *x, int32_t layer, nof_idx parent,
                          uint32_t flags, nof_idx *out);
    int (*mesh_add_boundary)(nof_mesh *m, const nof_idx *v, int32_t marker, int32_t left,
                             int32_t right, uint32_t flags, nof_idx *out);
    int (*mesh_add_element)(nof_mesh *m, const nof_idx *v, int32_t region, nof_idx *out);
    int (*mesh_add_cell)(nof_mesh *m, const nof_idx *v, int32_t nv, int32_t region,
                         int32_t kind, nof_idx *out);
    void (*mesh_clear_elements)(nof_mesh *m); /* drops all simplices and cells */
    int (*mesh_build_adjacency)(nof_mesh *m); /* rebuilds adj, sets adj_valid */
    const nof_region_info *(*region_by_id)(const nof_mesh *m, int32_t id);      /* or NULL */
    const nof_boundary_info *(*boundary_by_marker)(const nof_mesh *m, int32_t marker);

    /* ---- since 1.0: geometric kernels ---- */
    const nof_predicates *pred;
    const struct nof_dt2_api *dt2;
    const struct nof_dt3_api *dt3;
} nof_host;

#endif
