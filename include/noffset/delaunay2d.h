/* The 2D (constrained) Delaunay kernel, offered to plugins through nof_host.dt2.
 *
 * A `nof_dt2` is an opaque triangulation of the plane owned by the kernel: it keeps its
 * own copy of the vertex coordinates, compact triangle arrays and a VERTEX AT INFINITY
 * (vertex id NOF_NONE), so that every triangle has three neighbours.  A triangle with
 * the infinite vertex is "infinite": its one finite edge is a convex-hull edge.  Infinite
 * triangles are never exported to a mesh.
 *
 * import_mesh also adds four AUXILIARY vertices, the corners of a box around the geometry
 * (ids -2 .. -5): the region between the geometry and the box is then triangulated by
 * Delaunay flips, so it never holds the flat slivers that rounded points along a slanted
 * hull edge would otherwise leave, and every boundary edge can be split.  Triangles with
 * the infinite vertex or a box corner are "outside": is_infinite() is true for them,
 * tri_vertex() returns a negative id, vertex_xy() NULL, and they are never exported.
 *
 * HANDLES.  Triangles are indices t in [0, ntriangles).  Triangle slots are never freed
 * (insertions only add triangles, flips reuse them), so t stays a valid slot for the
 * lifetime of the triangulation, but its vertices change with flips and insertions.
 * A half-edge is the handle h = 3*t + i: edge i of triangle t, the one OPPOSITE its
 * vertex i, running from vertex (i+1)%3 to vertex (i+2)%3 with t on its left (the mesh
 * ABI's face convention).  neighbor(h) is the same edge seen from the other side,
 * 3*t' + i'.  Vertices of a triangle are counter-clockwise (orient2d > 0 for finite ones).
 *
 * VERTICES.  Ids are assigned in insertion order, 0, 1, 2, ...: nof_dt2_api.insert_points
 * on an empty triangulation gives input point i the id i; every later new vertex gets the
 * next id.  A caller that adds each new kernel vertex to its nof_mesh in the same order
 * keeps kernel and mesh point ids equal (export_mesh relies on this).
 *
 * CONSTRAINTS.  An edge may be LOCKED with an int32 tag (e.g. the boundary-entity index
 * it came from, or -1) and an orientation (the direction of the constraint a->b).  Flips
 * never remove a locked edge; point insertion never crosses one (constrained Delaunay);
 * a point inserted on a locked edge, or a segment through an existing vertex, splits the
 * constraint and both pieces keep its tag and orientation.
 *
 * EXACTNESS.  Every decision is an exact predicate (nof_host.pred); only coordinates the
 * caller computes are rounded.  DETERMINISM: the same calls with the same input give the
 * same triangulation, handles and ids.
 *
 * ERRORS.  Functions returning int give 0 or a negative enum nof_status; the one-line
 * message is then available from error(dt) until the next failing call.
 *
 * LIFETIME.  Pointers returned by the kernel (vertex_xy, segment_chain, cavity arrays) are
 * borrowed: valid until the next call that modifies the triangulation (or the cavity).
 */
#ifndef NOFFSET_DELAUNAY2D_H
#define NOFFSET_DELAUNAY2D_H

#include "abi.h"
#include "mesh.h"

typedef struct nof_dt2 nof_dt2; /* opaque */

/* Where a point lies relative to the triangulation (result of locate / insert). */
enum nof_dt2_where {
    NOF_DT2_IN_TRIANGLE = 0, /* strictly inside a finite triangle */
    NOF_DT2_ON_EDGE = 1,     /* in the relative interior of an edge (finite or hull) */
    NOF_DT2_ON_VERTEX = 2,   /* coincides with an existing vertex (duplicate) */
    NOF_DT2_OUTSIDE = 3      /* strictly outside the convex hull */
};

/* What an insertion did. */
typedef struct nof_dt2_insert_info {
    int32_t where;      /* enum nof_dt2_where of the point before insertion */
    nof_idx vertex;     /* the new vertex, or the existing one when where == ON_VERTEX */
    nof_idx split_a, split_b; /* locked edge split by the point (a->b as the constraint's
                               * orientation), NOF_NONE when none was split */
    int32_t split_tag;  /* tag of that locked edge */
    nof_idx nflips;     /* Lawson flips done to restore the constrained Delaunay property */
} nof_dt2_insert_info;

/* The cavity a point would create (query, nothing is changed).  Zero-initialise it
 * before the first query; reuse it for later queries; release with cavity_free. */
typedef struct nof_dt2_cavity {
    int32_t where;      /* enum nof_dt2_where */
    nof_idx vertex;     /* the existing vertex when where == ON_VERTEX, else NOF_NONE */
    nof_idx split_a, split_b; /* locked edge the point lies on (constraint orientation), or NOF_NONE */
    int32_t split_tag;
    /* Triangles the insertion would replace: every triangle whose circumcircle strictly
     * contains the point (an infinite triangle: the point strictly beyond its hull edge)
     * and that is reachable from the triangle(s) containing the point without crossing a
     * locked edge.  Sorted by handle.  May contain infinite triangles. */
    nof_idx ntri;
    nof_idx *tri;
    /* The cavity boundary: half-edges h = 3*t + i of cavity triangles t whose neighbour
     * is not in the cavity, in counter-clockwise order around the point; the new
     * triangles would be (edge, point).  Edges with the infinite vertex may appear. */
    nof_idx nedge;
    nof_idx *edge;
    nof_idx tri_cap, edge_cap; /* internal */
} nof_dt2_cavity;

/* A locked edge found by locked_violations. */
typedef struct nof_dt2_violation {
    nof_idx a, b;       /* the edge, oriented as its constraint */
    int32_t tag;
    uint32_t kind;      /* NOF_DT2_V_* bits */
    nof_idx left, right;/* apex vertices of the triangles left and right of a->b
                         * (NOF_NONE for the infinite vertex) */
} nof_dt2_violation;

#define NOF_DT2_V_NOT_DELAUNAY 0x1u  /* right apex strictly inside the left triangle's circumcircle */
#define NOF_DT2_V_LEFT_INTRUDES 0x2u /* left apex strictly inside the diametral circle of ab */
#define NOF_DT2_V_RIGHT_INTRUDES 0x4u

/* flags of import_mesh */
#define NOF_DT2_IMPORT_LOCKED_ONLY 0x1u /* only entities with NOF_BF_LOCKED become constraints */

/* flags of export_mesh */
#define NOF_DT2_EXPORT_BOUNDARY 0x1u    /* replace the mesh's boundary entities by the locked
                                         * edges (see export_mesh) */

typedef struct nof_dt2_api {
    uint32_t struct_size; /* frozen field */

    /* ---- since 1.0: life cycle ---- */
    /* A new empty triangulation; NULL when out of memory. */
    nof_dt2 *(*create)(void);
    void (*destroy)(nof_dt2 *dt);
    /* Message of the last failure of a call on dt ("" when none). */
    const char *(*error)(const nof_dt2 *dt);

    /* ---- since 1.0: construction ---- */
    /* Inserts n points xy[2*i], xy[2*i+1] in a spatial order (BRIO rounds of Hilbert
     * order) with walking point location.  On an empty triangulation the points get ids
     * 0..n-1 and at least three of them must not be collinear (else NOF_EGEOM).
     * vertex_of (n entries, optional) receives the vertex of each point: its own new id,
     * or the earlier vertex it duplicates (a duplicate id then has no triangle).
     * Coordinates must be finite (NOF_EGEOM otherwise). */
    int (*insert_points)(nof_dt2 *dt, const double *xy, nof_idx n, nof_idx *vertex_of);
    /* Inserts one point, starting the walk at triangle `hint` (NOF_NONE: at the last
     * inserted vertex), and restores the constrained Delaunay property around it by
     * Lawson flips across unlocked edges.  info (optional) says what happened.  A
     * duplicate is not inserted (info->vertex is the existing vertex). */
    int (*insert)(nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_insert_info *info);
    /* The cavity insert() would create, without changing anything. */
    int (*cavity)(const nof_dt2 *dt, const double *xy, nof_idx hint, nof_dt2_cavity *cav);
    void (*cavity_free)(nof_dt2_cavity *cav);
    /* Locate the point: returns a half-edge handle h (>= 0), *where set:
     * IN_TRIANGLE: h/3 contains it; ON_EDGE: h is the edge; ON_VERTEX: vertex h%3 of h/3
     * is the point; OUTSIDE: h/3 is an infinite triangle whose hull edge has the point
     * strictly on its outer side.  Negative code on error (empty triangulation). */
    nof_idx (*locate)(const nof_dt2 *dt, const double *xy, nof_idx hint, int32_t *where);

    /* ---- since 1.0: constraints ---- */
    /* Makes the segment between existing vertices a and b an edge and locks it (tag and
     * orientation a->b), recovering it by flips of the unlocked edges it crosses, then
     * restores the constrained Delaunay property by Lawson flips.  A vertex exactly on the
     * segment splits it there: each piece is locked (segment_chain lists them).  A
     * locked edge crossing the segment is an error (NOF_EGEOM, message names it). */
    int (*insert_segment)(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag);
    /* Vertices a = v[0], v[1], ..., v[n-1] = b of the last insert_segment (borrowed). */
    const nof_idx *(*segment_chain)(const nof_dt2 *dt, nof_idx *n);
    /* Locks / unlocks the existing edge a-b (NOF_EINVAL when it is no edge).  Locking an
     * already locked edge overwrites its tag and orientation. */
    int (*lock_edge)(nof_dt2 *dt, nof_idx a, nof_idx b, int32_t tag);
    int (*unlock_edge)(nof_dt2 *dt, nof_idx a, nof_idx b);
    /* 1 when half-edge h is locked, with its tag and orientation (*forward = 1 when the
     * constraint runs in h's direction, i.e. h/3 lies on the constraint's left). */
    int (*edge_locked)(const nof_dt2 *dt, nof_idx h, int32_t *tag, int32_t *forward);
    /* Number of locked edges; writes up to cap of them (a, b oriented as the constraint,
     * tag) to ab[2k], ab[2k+1], tags[k] (either may be NULL) in a deterministic order. */
    nof_idx (*locked_edges)(const nof_dt2 *dt, nof_idx *ab, int32_t *tags, nof_idx cap);

    /* ---- since 1.0: flips (the thesis' 2D-Delaunay) ---- */
    /* Lawson flips of every unlocked edge that is not locally Delaunay, until none is
     * left: the result is the constrained Delaunay triangulation.  *nflips (optional)
     * receives the number of flips. */
    int (*make_delaunay)(nof_dt2 *dt, nof_idx *nflips);
    /* Flips the unlocked edge h in its (strictly convex) quadrilateral: NOF_EINVAL when h
     * is locked, a hull edge, or its quadrilateral is not strictly convex.  Does not
     * restore the Delaunay property. */
    int (*flip)(nof_dt2 *dt, nof_idx h);
    /* 1 when edge h is locally Delaunay (the opposite apex is not strictly inside the
     * circumcircle of h/3; hull edges always are). */
    int (*edge_is_delaunay)(const nof_dt2 *dt, nof_idx h);
    /* Locked edges that are not Delaunay or whose diametral circle holds an apex of an
     * adjacent triangle.  Returns their number; writes up to cap to out. */
    nof_idx (*locked_violations)(const nof_dt2 *dt, nof_dt2_violation *out, nof_idx cap);
    /* Every vertex strictly inside the diametral circle of segment a-b (existing
     * vertices a, b that need not form an edge), found by a local search from a; crossing
     * locked edges.  Returns their number; writes up to cap ids (ascending) to out. */
    nof_idx (*diametral_intruders)(const nof_dt2 *dt, nof_idx a, nof_idx b, nof_idx *out,
                                   nof_idx cap);

    /* ---- since 1.0: navigation ---- */
    nof_idx (*nvertices)(const nof_dt2 *dt);
    nof_idx (*ntriangles)(const nof_dt2 *dt); /* slots, infinite triangles included */
    const double *(*vertex_xy)(const nof_dt2 *dt, nof_idx v); /* borrowed; NULL for NOF_NONE */
    nof_idx (*tri_vertex)(const nof_dt2 *dt, nof_idx t, int i); /* < 0: infinite / box corner */
    nof_idx (*neighbor)(const nof_dt2 *dt, nof_idx h);          /* half-edge 3t'+i' */
    int (*is_infinite)(const nof_dt2 *dt, nof_idx t); /* outside: infinite vertex or box corner */
    /* A triangle having v as its vertex (NOF_NONE for a duplicate or unknown id). */
    nof_idx (*vertex_triangle)(const nof_dt2 *dt, nof_idx v);
    /* The half-edge running from a to b (its triangle on the left of a->b), or NOF_NONE. */
    nof_idx (*find_edge)(const nof_dt2 *dt, nof_idx a, nof_idx b);

    /* ---- since 1.0: regions ---- */
    /* Labels every finite triangle: first those reachable from the hull without crossing
     * a locked edge get NOF_NONE (exterior) when `remove_exterior`, then each seed in
     * order floods its label over the still unlabelled triangles reachable from the
     * triangle containing it without crossing a locked edge (a hole is a seed with label
     * NOF_NONE), finally the remaining ones get `unset`.  *nunused (optional) counts seeds
     * that labelled nothing (outside, or in an area labelled before). */
    int (*label_regions)(nof_dt2 *dt, int remove_exterior, const double *seed_xy,
                         const int32_t *seed_label, nof_idx nseeds, int32_t unset,
                         nof_idx *nunused);
    /* Sets `label` on t and every triangle reachable from it without crossing a locked
     * edge whose label equals t's old label; returns the number relabelled. */
    nof_idx (*flood_label)(nof_dt2 *dt, nof_idx t, int32_t label);
    int32_t (*tri_label)(const nof_dt2 *dt, nof_idx t); /* 0 before any labelling */

    /* ---- since 1.0: mesh exchange ---- */
    /* A triangulation of the mesh's points (ids equal, duplicates have no triangle) with
     * its 2D boundary entities inserted as locked segments, tag = entity index (only
     * those with NOF_BF_LOCKED with NOF_DT2_IMPORT_LOCKED_ONLY).  Regions are not
     * labelled yet.  *out = NULL on failure (message in *msg of msg_cap bytes if given). */
    int (*import_mesh)(const nof_mesh *m, uint32_t flags, nof_dt2 **out, char *msg,
                       size_t msg_cap);
    /* Replaces the mesh's simplices by the finite triangles whose label is not NOF_NONE,
     * counter-clockwise, in slot order, eregion = label, adjacency adj[3t+f] = 3t'+f'
     * (NOF_NONE across the hull and to dropped triangles) with adj_valid = 1, elock bit f
     * for locked faces.  Kernel vertices the mesh does not have yet (ids >= m->np) are
     * appended with NOF_PF_STEINER (| NOF_PF_BOUNDARY on a locked edge).
     * With NOF_DT2_EXPORT_BOUNDARY the boundary entities are replaced by the locked edges:
     * an edge with tag k in [0, old nb) copies marker, regions and flags of old entity k
     * (oriented as it); other locked edges become pure constraints (marker NOF_NONE,
     * regions from the labels of the triangles on their left and right, NOF_BF_LOCKED). */
    int (*export_mesh)(const nof_dt2 *dt, nof_mesh *m, uint32_t flags);

    /* ---- since 1.0: debugging ---- */
    /* Full consistency check: adjacency symmetric, vertices counter-clockwise, vertex ->
     * triangle links, lock bits equal on both sides, the hull convex; with
     * check_delaunay also every unlocked edge locally Delaunay.  0 or NOF_EALGO with the
     * first problem in error(dt). */
    int (*check)(const nof_dt2 *dt, int check_delaunay);

    /* ---- since 1.0: splitting an edge at a computed point ---- */
    /* Inserts a new vertex at xy and makes it split the existing edge a-b topologically
     * (a locked edge stays locked in both pieces, as in insert), then restores the
     * constrained Delaunay property.  For a point computed on the segment (a midpoint, a
     * projection) that rounding moved off the exact line.  NOF_EGEOM when the four new
     * triangles would not all be counter-clockwise (xy too far from the edge) or xy is a
     * vertex; NOF_EINVAL when a-b is no edge. */
    int (*insert_on_edge)(nof_dt2 *dt, nof_idx a, nof_idx b, const double *xy,
                          nof_dt2_insert_info *info);
} nof_dt2_api;

#endif
