/* The debug consistency check and the service table handed to plugins. */
#include "delaunay2d/delaunay2d_impl.h"
#include "predicates/predicates.h"

int dt2_check(const nof_dt2 *dt, int check_delaunay)
{
    nof_idx nin = 0;
    for (nof_idx v = 0; v < dt->nv; v++) {
        nof_idx t = dt->vtri[v];
        if (t == NOF_NONE)
            continue;
        nin++;
        if (t < 0 || t >= dt->nt)
            return dt2_fail(dt, NOF_EALGO, "check: vertex %d links to bad triangle %d", (int)v, (int)t);
        const nof_idx *tv = dt->tv + 3 * (size_t)t;
        if (tv[0] != v && tv[1] != v && tv[2] != v)
            return dt2_fail(dt, NOF_EALGO, "check: vertex %d links to triangle %d without it",
                            (int)v, (int)t);
    }
    nin += dt->naux;
    if (dt->nt != 0 && dt->nt != 2 * nin - 2)
        return dt2_fail(dt, NOF_EALGO, "check: %d triangles for %d vertices (Euler wants %d)",
                        (int)dt->nt, (int)nin, (int)(2 * nin - 2));
    for (nof_idx t = 0; t < dt->nt; t++) {
        const nof_idx *v = dt->tv + 3 * (size_t)t;
        int ninf = (v[0] == DT2_INF) + (v[1] == DT2_INF) + (v[2] == DT2_INF);
        for (int i = 0; i < 3; i++)
            if (v[i] < dt2_aux_id(dt->naux - 1) || v[i] >= dt->nv || (v[i] >= 0 && dt->vtri[v[i]] < 0))
                return dt2_fail(dt, NOF_EALGO, "check: triangle %d has bad vertex %d", (int)t,
                                (int)v[i]);
        if (ninf > 1)
            return dt2_fail(dt, NOF_EALGO, "check: triangle %d has %d infinite vertices", (int)t, ninf);
        if (ninf == 0 && !(nof_orient2d(dt2_xy(dt, v[0]), dt2_xy(dt, v[1]), dt2_xy(dt, v[2])) > 0))
            return dt2_fail(dt, NOF_EALGO, "check: triangle %d (%d %d %d) is not counter-clockwise",
                            (int)t, (int)v[0], (int)v[1], (int)v[2]);
        for (int i = 0; i < 3; i++) {
            nof_idx h = 3 * t + i, n = dt->tn[h];
            if (n < 0 || n >= 3 * dt->nt || dt->tn[n] != h || n / 3 == t)
                return dt2_fail(dt, NOF_EALGO, "check: half-edge %d has bad neighbour %d", (int)h, (int)n);
            const nof_idx *w = dt->tv + 3 * (size_t)(n / 3);
            int j = (int)(n % 3);
            if (w[dt2_next(j)] != v[dt2_prev(i)] || w[dt2_prev(j)] != v[dt2_next(i)])
                return dt2_fail(dt, NOF_EALGO, "check: half-edges %d and %d join different vertices",
                                (int)h, (int)n);
            uint8_t f = dt->hf[h], g = dt->hf[n];
            if ((f & HF_LOCKED) != (g & HF_LOCKED) ||
                ((f & HF_LOCKED) && ((f ^ g) & HF_FORWARD) == 0) ||
                (!(f & HF_LOCKED) && (f | g)))
                return dt2_fail(dt, NOF_EALGO, "check: lock bits of edge %d-%d differ on its sides",
                                (int)v[dt2_next(i)], (int)v[dt2_prev(i)]);
            if ((f & HF_LOCKED) && dt->etag[h] != dt->etag[n])
                return dt2_fail(dt, NOF_EALGO, "check: tags of locked edge %d-%d differ",
                                (int)v[dt2_next(i)], (int)v[dt2_prev(i)]);
            if ((f & HF_LOCKED) && (v[dt2_next(i)] < 0 || v[dt2_prev(i)] < 0))
                return dt2_fail(dt, NOF_EALGO, "check: an edge to the infinite vertex is locked");
        }
        if (ninf == 1) {
            /* hull convexity: the next hull vertex is not beyond this hull edge */
            int k = v[0] == DT2_INF ? 0 : v[1] == DT2_INF ? 1 : 2;
            nof_idx u = v[dt2_next(k)], x = v[dt2_prev(k)];
            nof_idx n = dt->tn[3 * t + dt2_next(k)]; /* across x - infinity */
            nof_idx z = dt->tv[n];
            if (nof_orient2d(dt2_xy(dt, u), dt2_xy(dt, x), dt2_xy(dt, z)) > 0)
                return dt2_fail(dt, NOF_EALGO, "check: the hull is not convex at vertex %d", (int)x);
        }
        if (check_delaunay)
            for (int i = 0; i < 3; i++)
                if (!(dt->hf[3 * t + i] & HF_LOCKED) && dt2_edge_illegal(dt, 3 * t + i))
                    return dt2_fail(dt, NOF_EALGO, "check: edge %d-%d is not locally Delaunay",
                                    (int)v[dt2_next(i)], (int)v[dt2_prev(i)]);
    }
    dt2_fail(dt, 0, "%s", "");
    return 0;
}

const struct nof_dt2_api nof_dt2_table = {
    .struct_size = sizeof(struct nof_dt2_api),
    .create = dt2_create,
    .destroy = dt2_destroy,
    .error = dt2_error,
    .insert_points = dt2_insert_points,
    .insert = dt2_insert,
    .cavity = dt2_cavity,
    .cavity_free = dt2_cavity_free,
    .locate = dt2_locate,
    .insert_segment = dt2_insert_segment,
    .segment_chain = dt2_segment_chain,
    .lock_edge = dt2_lock_edge,
    .unlock_edge = dt2_unlock_edge,
    .edge_locked = dt2_edge_locked,
    .locked_edges = dt2_locked_edges,
    .make_delaunay = dt2_make_delaunay,
    .flip = dt2_flip,
    .edge_is_delaunay = dt2_edge_is_delaunay,
    .locked_violations = dt2_locked_violations,
    .diametral_intruders = dt2_diametral_intruders,
    .nvertices = dt2_nvertices,
    .ntriangles = dt2_ntriangles,
    .vertex_xy = dt2_vertex_xy,
    .tri_vertex = dt2_tri_vertex,
    .neighbor = dt2_neighbor,
    .is_infinite = dt2_is_infinite,
    .vertex_triangle = dt2_vertex_triangle,
    .find_edge = dt2_find_edge,
    .label_regions = dt2_label_regions,
    .flood_label = dt2_flood_label,
    .tri_label = dt2_tri_label,
    .import_mesh = dt2_import_mesh,
    .export_mesh = dt2_export_mesh,
    .check = dt2_check,
    .insert_on_edge = dt2_insert_on_edge,
};
