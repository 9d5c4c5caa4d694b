/* The 3D Delaunay kernel and the constrained Delaunay kernel (CDK, thesis Algorithm 4.3),
 * offered to plugins as nof_host.dt3.
 *
 * A nof_dt3 is a tetrahedralisation owned by the kernel.  Its points are numbered 0, 1, ...
 * in the order they were handed in (the kernel keeps its own copy of the coordinates), so
 * point ids can be the ids of the nof_mesh the points came from.  Tetrahedra are numbered
 * by slot; a slot can be reused after any insertion or flip, so keep point ids, not
 * tetrahedron ids, across calls that change the triangulation.
 *
 * Exactness and ties.  Every decision uses the exact predicates.  Cospherical (and, on
 * the convex hull, cocircular) ties are broken by a symbolic perturbation: point i is
 * lifted onto the paraboloid by an infinitesimal that grows with i (the "lifting"
 * perturbation of Edelsbrunner-Muecke / Devillers-Teillaud).  The perturbed triangulation
 * is unique, so the Delaunay tetrahedralisation does not depend on the insertion order
 * and the output is deterministic; with no ties it is the ordinary Delaunay triangulation.
 *
 * Face encoding.  Face f of tetrahedron t is the one opposite its vertex f, encoded as
 * 4*t + f.  Tetrahedra are positive (orient3d(v0, v1, v2, v3) > 0).
 *
 * Errors: functions return 0 or a negative enum nof_status; dt3->error(dt) gives the
 * one-line message of the last failure.  A failed call leaves the triangulation valid.
 */
#ifndef NOFFSET_DELAUNAY3D_H
#define NOFFSET_DELAUNAY3D_H

#include "abi.h"
#include "mesh.h"

typedef struct nof_dt3 nof_dt3; /* opaque */

/* What one CDK insertion did. */
typedef struct nof_dt3_insert_info {
    nof_idx vertex;          /* id of the inserted point (or of the point it coincides with) */
    int32_t duplicate;       /* 1 when the point coincided with an existing vertex */
    int32_t cavity;          /* tetrahedra removed */
    int32_t created;         /* tetrahedra created */
    int32_t shrunk;          /* tetrahedra taken out of the cavity to make it star-shaped */
    int32_t blocked;         /* cavity faces kept because they are locked or boundary while
                              * the tetrahedron behind them has P in its circumsphere */
    int32_t nondelaunay;     /* faces of the final cavity whose outer tetrahedron has P
                              * strictly inside its circumsphere: local non-Delaunay-ness */
    int32_t split_locked;    /* locked faces P lay on; their pieces are locked again */
} nof_dt3_insert_info;

typedef struct nof_dt3_api {
    uint32_t struct_size; /* sizeof(struct nof_dt3_api) of the host */

    /* ---- since 1.0 ---- */
    /* A new, empty triangulation.  NULL when out of memory. */
    nof_dt3 *(*create)(void);
    void (*destroy)(nof_dt3 *dt);
    /* The one-line message of the last failure ("" when none). Borrowed, valid until the
     * next call on dt. */
    const char *(*error)(const nof_dt3 *dt);

    /* Delaunay tetrahedralisation: appends the n points xyz[3*i..3*i+2] (copied; ids
     * npoints .. npoints+n-1) and inserts them in BRIO order with Hilbert-sorted rounds.
     * On an empty dt the first four non-coplanar points start the triangulation; NOF_EGEOM
     * when all points of an empty dt are coplanar, or when a point is NaN/infinite.  A
     * point equal to an existing vertex is not inserted: merged[i] (if merged != NULL)
     * receives the vertex it coincides with, else its own id. */
    int (*insert_points)(nof_dt3 *dt, const double *xyz, nof_idx n, nof_idx *merged);

    /* Counts: points handed in, and live tetrahedra (finite ones only). */
    nof_idx (*npoints)(const nof_dt3 *dt);
    nof_idx (*ntets)(const nof_dt3 *dt);
    /* Coordinates of point i (borrowed, valid until the next insertion). */
    const double *(*point)(const nof_dt3 *dt, nof_idx i);

    /* Writes the tetrahedra into m: m's elements are replaced by the live finite
     * tetrahedra (positive, numbered in slot order), adj[4t+f] = 4t'+f' or NOF_NONE on the
     * boundary, adj_valid = 1, eregion = region, elock = the lock bits.  Points of dt with
     * ids >= m->np are appended to m (flags NOF_PF_STEINER).  m->np must not exceed
     * npoints(dt). */
    int (*to_mesh)(nof_dt3 *dt, nof_mesh *m, int32_t region);

    /* Replaces dt by the tetrahedra of m (dim 3; positive tetrahedra; m's adjacency is
     * used when adj_valid, else rebuilt internally) with m's points; elock bits become
     * locked faces.  Faces without neighbour are boundary faces: no cavity crosses them.
     * Regions are kept per tetrahedron and written back by to_mesh when region < 0. */
    int (*from_mesh)(nof_dt3 *dt, const nof_mesh *m);

    /* Point location: a tetrahedron whose closure contains x (walk from the last
     * insertion, exact).  NOF_EGEOM when x is outside the triangulated domain. */
    int (*locate)(nof_dt3 *dt, const double *x, nof_idx *tet);

    /* CDK (Algorithm 4.3): inserts x with the tetrahedra seeds[0..nseeds-1] (each must
     * contain x in its closure; nseeds = 0: located by a walk).  The cavity grows by
     * circumsphere tests without crossing locked or boundary faces (a locked face is
     * crossed only when x lies on it: it is split and its pieces stay locked), then shrinks
     * until every face of it is strictly visible from x (George-Borouchaki), testing both
     * sides of constraints.  Never produces an invalid mesh; info (may be NULL) tells how
     * far from Delaunay it left the neighbourhood. */
    int (*cdk_insert)(nof_dt3 *dt, const double *x, const nof_idx *seeds, int32_t nseeds,
                      nof_dt3_insert_info *info);

    /* Faces.  find_face: the face (a, b, c) as 4*t+f (NOF_NONE when not in the
     * triangulation).  lock_face / unlock_face: mark both sides of face (a, b, c) as a
     * constraint (NOF_EINVAL when the face does not exist). */
    int (*find_face)(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, nof_idx *face);
    int (*lock_face)(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c);
    int (*unlock_face)(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c);
    /* Edge (a, b): some tetrahedron having it, or NOF_NONE. */
    int (*find_edge)(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx *tet);

    /* 2-3 flip of the interior face 4*t+f (the union of its two tetrahedra must be
     * strictly convex across that face, and the face not locked): NOF_EINVAL otherwise.
     * 3-2 flip of edge (a, b), which must be shared by exactly three tetrahedra whose
     * union is strictly convex across it and whose faces at the edge are not locked. */
    int (*flip23)(nof_dt3 *dt, nof_idx face);
    int (*flip32)(nof_dt3 *dt, nof_idx a, nof_idx b);

    /* Tetrahedron access by slot: 0 and v[4] / n[4] filled for a live finite tetrahedron,
     * NOF_EINVAL for a free slot or a hull tetrahedron (vertex at infinity). n[f] is the
     * face code 4*t'+f' of the neighbour or NOF_NONE (boundary or convex hull). */
    nof_idx (*tet_slots)(const nof_dt3 *dt);
    int (*tet)(const nof_dt3 *dt, nof_idx t, nof_idx v[4], nof_idx n[4], uint32_t *lockbits);

    /* Checks the structure (adjacency symmetric, tetrahedra positive) and, with delaunay
     * set, that no unlocked interior face is non-Delaunay (perturbed insphere).
     * *bad receives the number of violating faces.  Exact, for tests and checks. */
    int (*validate)(nof_dt3 *dt, int delaunay, nof_idx *bad);
    /* Region of the live finite tetrahedron in slot t: the region it had in the mesh
     * given to from_mesh (new tetrahedra take the region of the cavity tetrahedron they
     * replace), 0 for a triangulation built by insert_points; NOF_NONE for a bad slot. */
    int32_t (*tet_region)(const nof_dt3 *dt, nof_idx t);
} nof_dt3_api;

#endif
