/* 3D Delaunay kernel and CDK (framework-internal names; plugins reach the same functions
 * through nof_host.dt3, see <noffset/delaunay3d.h> for the contracts). */
#ifndef NOF_DELAUNAY3D_DELAUNAY3D_H
#define NOF_DELAUNAY3D_DELAUNAY3D_H

#include <noffset/delaunay3d.h>

nof_dt3 *nof_dt3_create(void);
void nof_dt3_destroy(nof_dt3 *dt);
const char *nof_dt3_error(const nof_dt3 *dt);
int nof_dt3_insert_points(nof_dt3 *dt, const double *xyz, nof_idx n, nof_idx *merged);
nof_idx nof_dt3_npoints(const nof_dt3 *dt);
nof_idx nof_dt3_ntets(const nof_dt3 *dt);
const double *nof_dt3_point(const nof_dt3 *dt, nof_idx i);
int nof_dt3_to_mesh(nof_dt3 *dt, nof_mesh *m, int32_t region);
int nof_dt3_from_mesh(nof_dt3 *dt, const nof_mesh *m);
int nof_dt3_locate(nof_dt3 *dt, const double *x, nof_idx *tet);
int nof_dt3_cdk_insert(nof_dt3 *dt, const double *x, const nof_idx *seeds, int32_t nseeds,
                       nof_dt3_insert_info *info);
int nof_dt3_find_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, nof_idx *face);
int nof_dt3_lock_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c);
int nof_dt3_unlock_face(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c);
int nof_dt3_find_edge(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx *tet);
int nof_dt3_flip23(nof_dt3 *dt, nof_idx face);
int nof_dt3_flip32(nof_dt3 *dt, nof_idx a, nof_idx b);
nof_idx nof_dt3_tet_slots(const nof_dt3 *dt);
int nof_dt3_tet(const nof_dt3 *dt, nof_idx t, nof_idx v[4], nof_idx n[4], uint32_t *lockbits);
int nof_dt3_validate(nof_dt3 *dt, int delaunay, nof_idx *bad);
int32_t nof_dt3_tet_region(const nof_dt3 *dt, nof_idx t);

/* The table handed to plugins. */
extern const struct nof_dt3_api nof_dt3_table;

#endif
