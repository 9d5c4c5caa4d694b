/* The layer growth of 2d-reconnect (thesis 3.5): normal offsetting inside the constrained
 * Delaunay triangulation of the boundary grid, without a global intersection test.
 * Internal to the plugin. */
#ifndef RECONNECT2D_GROW_H
#define RECONNECT2D_GROW_H

#include <noffset/noffset.h>

typedef struct reconnect2d_options {
    double isotropy; /* a front edge stops when thickness >= isotropy * edge length */
    double proximity;/* reject a point closer than this fraction of its layer thickness
                      * to a vertex of its cavity or a locked edge on the cavity's rim */
    double slack;    /* a locked front edge counts as made non-Delaunay when the apex lies
                      * deeper than slack * thickness inside the new circle */
    int own_base_free; /* the Delaunay rule skips the front edges at the point's parent */
    int recover;     /* recover a new front edge by swapping when it is not an edge */
    int slide;       /* chain ends next to a wall move along the wall */
} reconnect2d_options;

/* Figures of one run (all reported through h->report). */
typedef struct reconnect2d_figures {
    int32_t inserted;          /* image points inserted */
    int32_t rej_region;        /* rejected: outside the region or behind a locked edge */
    int32_t rej_diametral;     /* rejected: in the diametral circle of a boundary edge */
    int32_t rej_delaunay;      /* rejected: a locked front edge would become non-Delaunay */
    int32_t rej_duplicate;     /* rejected: on an existing vertex or locked edge */
    int32_t rej_proximity;     /* rejected: too close to a vertex or locked edge (sliver) */
    int32_t locked_auto;       /* new front edges that were edges at once */
    int32_t locked_swapped;    /* new front edges recovered by swapping */
    int32_t lost;              /* both ends inserted, but the edge could not be recovered */
    int32_t isotropic;         /* front edges stopped as isotropic */
    int32_t collapses;         /* twisted (or about to twist) quadrilaterals collapsed */
    int32_t terminated;        /* mesh lines ended by 2D-Terminateline */
    int32_t split_edges;       /* new front edges cut for the maximum edge length */
    int32_t wall_slides;       /* chain-end points placed on a wall */
    int32_t max_layer;         /* deepest layer reached */
    int32_t front_edges0;      /* front edges on the geometry (layer 0) */
} reconnect2d_figures;

/* Builds the CDT of m's boundary grid, grows the layers of every region inside it and
 * publishes the triangulation (points with layer and parent, locked front edges as
 * NOF_BF_FRONT | NOF_BF_LOCKED boundary entities).  0 or the code returned by h->fail. */
int reconnect2d_grow(const nof_host *h, nof_stage *st, nof_mesh *m,
                     const reconnect2d_options *opt, reconnect2d_figures *fig);

#endif
