/* The 2D constrained Delaunay kernel: framework-internal direct-call names.  Plugins reach
 * the same functions through nof_host.dt2 (see <noffset/delaunay2d.h> for the contracts). */
#ifndef NOF_DELAUNAY2D_DELAUNAY2D_H
#define NOF_DELAUNAY2D_DELAUNAY2D_H

#include <noffset/delaunay2d.h>

nof_dt2 *dt2_create(void);
void dt2_destroy(nof_dt2 *dt);
const char *dt2_error(const nof_dt2 *dt);

int dt2_insert_points(nof_dt2 *dt, const double *xy, nof_idx n, nof_idx *vertex_of);
int dt2_insert(nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_insert_info *info);
int dt2_cavity(const nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_cavity *cav);
void dt2_cavity_free(nof_dt2_cavity *cav);
nof_idx dt2_locate(const nof_dt2 *dt, const double *xy, nof_idx hint, int32_t *where);

int dt2_insert_segment(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag);
const nof_idx *dt2_segment_chain(const nof_dt2 *dt, nof_idx *n);
int dt2_lock_edge(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag);
int dt2_unlock_edge(nof_dt2 *dt, nof_idx a, nof_idx b);
int dt2_edge_locked(const nof_dt2 *dt, nof_idx h, int32_t *tag, int32_t *forward);
nof_idx dt2_locked_edges(const nof_dt2 *dt, nof_idx *ab, int32_t *tags, nof_idx cap);

int dt2_make_delaunay(nof_dt2 *dt, nof_idx *nflips);
int dt2_flip(nof_dt2 *dt, nof_idx h);
int dt2_edge_is_delaunay(const nof_dt2 *dt, nof_idx h);
nof_idx dt2_locked_violations(const nof_dt2 *dt, nof_dt2_violation *out, nof_idx cap);
nof_idx dt2_diametral_intruders(const nof_dt2 *dt, nof_idx a, nof_idx b, nof_idx *out,
                                nof_idx cap);

nof_idx dt2_nvertices(const nof_dt2 *dt);
nof_idx dt2_ntriangles(const nof_dt2 *dt);
const double *dt2_vertex_xy(const nof_dt2 *dt, nof_idx v);
nof_idx dt2_tri_vertex(const nof_dt2 *dt, nof_idx t, int i);
nof_idx dt2_neighbor(const nof_dt2 *dt, nof_idx h);
int dt2_is_infinite(const nof_dt2 *dt, nof_idx t);
nof_idx dt2_vertex_triangle(const nof_dt2 *dt, nof_idx v);
nof_idx dt2_find_edge(const nof_dt2 *dt, nof_idx a, nof_idx b);

int dt2_label_regions(nof_dt2 *dt, int remove_exterior, const double *seed_xy,
                      const int32_t *seed_label, nof_idx nseeds, int32_t unset, nof_idx *nunused);
nof_idx dt2_flood_label(nof_dt2 *dt, nof_idx t, int32_t label);
int32_t dt2_tri_label(const nof_dt2 *dt, nof_idx t);

int dt2_import_mesh(const nof_mesh *m, uint32_t flags, nof_dt2 **out, char *msg, size_t msg_cap);
int dt2_export_mesh(const nof_dt2 *dt, nof_mesh *m, uint32_t flags);

int dt2_check(const nof_dt2 *dt, int check_delaunay);
int dt2_insert_on_edge(nof_dt2 *dt, nof_idx a, nof_idx b, const double *xy,
                       nof_dt2_insert_info *info);

/* The table handed to plugins. */
extern const struct nof_dt2_api nof_dt2_table;

#endif
