/* The BMCD engine shared by 2d-bmcdt and 2d-refine (thesis 3.4, Definition 2.5).
 *
 * It keeps a constrained Delaunay triangulation (the host's 2D kernel, h->dt2) of a
 * layered mesh whose locked boundary entities are constraints: geometry segments
 * (interfaces, contacts, artificial boundaries: NOF_BF_GEOMETRY) and the normal-offsetting
 * front edges (NOF_BF_FRONT, pure constraints).  "Restoring the BMCD" splits locked edges
 * until
 *   - every locked edge is a Delaunay edge (so the constrained DT is a true DT), and
 *   - every geometry edge has an empty open diametral circle;
 * front edges need only be Delaunay: their diametral circles hold the neighbouring layer.
 * A violated edge is split at the perpendicular projection of the apex that intrudes its
 * diametral circle most (after the split that apex stands over an end point of a piece,
 * outside its diametral circle), at the midpoint when the projection falls within
 * `margin` (fraction of the length) of an end point, and, next to a vertex where two
 * locked edges meet at less than 90 degrees, on a concentric shell: at a power-of-two
 * distance from that vertex, so that pieces on both edges cannot encroach each other
 * (no ping-pong at small input angles).  A split front edge stays a locked front edge
 * (both pieces keep the entity as their tag).
 *
 * Every decision (Delaunay, encroachment, visibility, which side) is an exact predicate;
 * only the coordinates of new points are rounded.  A point rounded off its segment still
 * splits it topologically (the kernel's insert_on_edge): a one-ulp kink.
 *
 * Vertex ids: the kernel's ids equal the mesh's point ids (import), new points get the
 * following ids; bmcdt_engine_export appends them to the mesh in that order.
 */
#ifndef NOFFSET_BMCDT_ENGINE_H
#define NOFFSET_BMCDT_ENGINE_H

#include <noffset/noffset.h>
#include <noffset/delaunay2d.h>

typedef struct bmcdt_counts {
    nof_idx points;       /* points added by splitting locked edges */
    nof_idx on_geometry;  /* of those, on interface / boundary edges */
    nof_idx on_fronts;    /* of those, on front edges */
    nof_idx kinks;        /* split points that rounding put off their segment */
    nof_idx unsplittable; /* violated edges that could not be split (left as they are) */
} bmcdt_counts;

typedef struct bmcdt_engine {
    const nof_host *h;
    nof_stage *st;
    const nof_dt2_api *k;
    nof_dt2 *dt;
    double margin;          /* projections closer than margin*|ab| to an end: midpoint */
    nof_idx max_points;     /* hard bound on the kernel's vertices */
    nof_idx np0;            /* points of the imported mesh */

    /* per imported boundary entity (= tag) */
    nof_idx ntags;
    uint32_t *tag_flags;
    int32_t *tag_layer;     /* layer of a front edge, NOF_LAYER_NONE otherwise */

    /* per kernel vertex (grown with the triangulation) */
    nof_idx vcap;
    uint8_t *shell;         /* apex of an angle < 90 degrees between locked edges */
    int32_t *layer;         /* layer (imported, or of the front edge a point split) */

    /* layers whose front edges were split (point propagation, Fig. 3.10) */
    int32_t nlayer_slots;
    uint8_t *layer_split;

    /* work lists of vertex pairs */
    nof_idx *queue;         /* locked edges to examine */
    size_t nqueue, qcap;
    nof_idx *given_up;      /* violated locked edges that could not be split */
    size_t ngiven_up, gcap;

    nof_idx *fresh;         /* vertices added since the last bmcdt_engine_take_fresh */
    size_t nfresh, frcap;
    int labelled;           /* triangle labels are region ids */
    bmcdt_counts counts;
    nof_dt2_cavity cav;
} bmcdt_engine;

/* Imports the mesh's points and boundary entities (all of them constraints) into a
 * constrained Delaunay triangulation (existing elements and cells are ignored: the CDT of
 * the same points is what edge flips of them would give).  Splitting fails once the
 * triangulation has max_points vertices.  0 or h->fail's code. */
int bmcdt_engine_init(bmcdt_engine *e, const nof_host *h, nof_stage *st, const nof_mesh *m,
                      double margin, nof_idx max_points);
void bmcdt_engine_free(bmcdt_engine *e);

/* Labels every triangle with its region from the mesh's seeds (front edges do not stop
 * the flood, geometry edges do); exterior and holes become NOF_NONE. */
int bmcdt_engine_label(bmcdt_engine *e, const nof_mesh *m);

/* Queues every locked edge, then restores the BMCD (see above).  0, or h->fail's code
 * when the point bound is exhausted or the kernel fails. */
int bmcdt_engine_restore_all(bmcdt_engine *e);
/* Restores the BMCD after local changes: the queued edges, then global sweeps that
 * re-queue anything still violated (a safety net; normally they find nothing).  The
 * local operations below only work off their own queue: call this once at the end. */
int bmcdt_engine_restore(bmcdt_engine *e);

/* What bmcdt_engine_place did. */
enum bmcdt_place {
    BMCDT_INSERTED = 0,  /* the point is a new vertex */
    BMCDT_SPLIT = 1,     /* it encroached (or lay beyond) a locked edge, which was split */
    BMCDT_REJECTED = 2   /* neither was possible (duplicate, outside, degenerate) */
};
/* Inserts the point `xy`, found from triangle `from` (a triangle whose circumcentre it
 * is: the straight walk from its centroid must not cross a locked edge), unless it lies
 * beyond a locked edge or inside the diametral circle of a locked edge on its cavity: then
 * that edge is split instead, at the projection of xy.  The BMCD is restored locally
 * (the locked edges around the change).
 * *what = enum bmcdt_place, *vertex = the new vertex (NOF_NONE unless inserted). */
int bmcdt_engine_place(bmcdt_engine *e, const double *xy, nof_idx from, int *what,
                       nof_idx *vertex);
/* Splits the locked edge a-b (either orientation) towards the projection of `toward`
 * (NULL: midpoint), with the margin and shell rules, and restores the BMCD locally. *split = 1
 * when it was split. */
int bmcdt_engine_split_edge(bmcdt_engine *e, nof_idx a, nof_idx b, const double *toward,
                            int *split);

/* The vertices added (by any operation) since the last call, which empties the list:
 * every triangle changed since then has one of them.  Borrowed until the next change. */
const nof_idx *bmcdt_engine_take_fresh(bmcdt_engine *e, size_t *n);

/* 1 when half-edge h is locked and its entity is a geometry segment. */
int bmcdt_engine_is_geometry(const bmcdt_engine *e, nof_idx h);
/* Layer of kernel vertex v (NOF_LAYER_NONE for isotropic points). */
int32_t bmcdt_engine_vertex_layer(const bmcdt_engine *e, nof_idx v);

/* Front entities of the imported mesh and how many of them are still an edge. */
void bmcdt_engine_front_kept(const bmcdt_engine *e, const nof_mesh *m, nof_idx *fronts,
                             nof_idx *kept);
/* Number of layers with a split front edge. */
int32_t bmcdt_engine_layers_disturbed(const bmcdt_engine *e);

/* Replaces the mesh's elements and boundary entities by the triangulation (labels as
 * regions, exterior dropped); new points keep the layer of the front edge they split. */
int bmcdt_engine_export(bmcdt_engine *e, nof_mesh *m);

#endif
