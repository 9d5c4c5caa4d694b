/* Host-side mesh management: creation, growth, copy, adjacency.  These are the
 * implementations behind the nof_host mesh services; framework code calls them directly. */
#ifndef NOF_MESH_MESH_H
#define NOF_MESH_MESH_H

#include <noffset/mesh.h>

nof_mesh *nof_mesh_new(int dim);            /* NULL on allocation failure */
void nof_mesh_free(nof_mesh *m);
/* Deep copy (arrays and tables); NULL on allocation failure. */
nof_mesh *nof_mesh_clone(const nof_mesh *m);

int nof_mesh_reserve(nof_mesh *m, nof_idx np, nof_idx nb, nof_idx ne, nof_idx ncell,
                     nof_idx ncellv);
int nof_mesh_add_point(nof_mesh *m, const double *x, int32_t layer, nof_idx parent,
                       uint32_t flags, nof_idx *out);
int nof_mesh_add_boundary(nof_mesh *m, const nof_idx *v, int32_t marker, int32_t left,
                          int32_t right, uint32_t flags, nof_idx *out);
int nof_mesh_add_element(nof_mesh *m, const nof_idx *v, int32_t region, nof_idx *out);
int nof_mesh_add_cell(nof_mesh *m, const nof_idx *v, int32_t nv, int32_t region, int32_t kind,
                      nof_idx *out);
void nof_mesh_clear_elements(nof_mesh *m);
/* Face-adjacency of the simplices (faces matched by their sorted vertices); a face shared
 * by more than two elements gets NOF_NONE on all of them and makes this return NOF_EGEOM. */
int nof_mesh_build_adjacency(nof_mesh *m);

/* Tables: the strings are copied. */
int nof_mesh_add_region(nof_mesh *m, int32_t id, const char *name, const char *material);
int nof_mesh_add_boundary_info(nof_mesh *m, int32_t marker, const char *name, int32_t kind);
int nof_mesh_add_seed(nof_mesh *m, const double *x, int32_t region);
const nof_region_info *nof_mesh_region(const nof_mesh *m, int32_t id);
const nof_boundary_info *nof_mesh_boundary(const nof_mesh *m, int32_t marker);

/* Signed area (2D) / volume (3D) of simplex t, in floating point (for reports). */
double nof_mesh_element_measure(const nof_mesh *m, nof_idx t);



/* Euclidean distance (floating point, for reports and tolerances) from q to boundary
 * entity j of m: a segment in 2D, a triangle in 3D. */
double nof_point_segment_distance2d(const nof_mesh *m, nof_idx j, const double *q);
double nof_point_triangle_distance3d(const nof_mesh *m, nof_idx j, const double *q);
#endif
