/* The 3D kernel's service table, handed to plugins as nof_host.dt3. */
#include "delaunay3d/delaunay3d.h"

const struct nof_dt3_api nof_dt3_table = {
    .struct_size = (uint32_t)sizeof(struct nof_dt3_api),
    .create = nof_dt3_create,
    .destroy = nof_dt3_destroy,
    .error = nof_dt3_error,
    .insert_points = nof_dt3_insert_points,
    .npoints = nof_dt3_npoints,
    .ntets = nof_dt3_ntets,
    .point = nof_dt3_point,
    .to_mesh = nof_dt3_to_mesh,
    .from_mesh = nof_dt3_from_mesh,
    .locate = nof_dt3_locate,
    .cdk_insert = nof_dt3_cdk_insert,
    .find_face = nof_dt3_find_face,
    .lock_face = nof_dt3_lock_face,
    .unlock_face = nof_dt3_unlock_face,
    .find_edge = nof_dt3_find_edge,
    .flip23 = nof_dt3_flip23,
    .flip32 = nof_dt3_flip32,
    .tet_slots = nof_dt3_tet_slots,
    .tet = nof_dt3_tet,
    .validate = nof_dt3_validate,
    .tet_region = nof_dt3_tet_region,
};
