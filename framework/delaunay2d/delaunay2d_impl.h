/* Private layout of the 2D kernel, shared by the framework/delaunay2d/ sources.
 *
 * Triangles are flat arrays: tv[3t+i] the vertices (counter-clockwise, DT2_INF for the
 * vertex at infinity), tn[3t+i] the half-edge 3t'+i' on the other side of edge i (the
 * one opposite vertex i, from vertex i+1 to vertex i+2), hf[3t+i] the half-edge's
 * constraint bits.  A locked edge has HF_LOCKED on both half-edges, HF_FORWARD on the
 * one running in the constraint's direction, and its tag on both (etag, allocated on the
 * first lock).  Slots are never freed: an insertion adds two triangles, a flip reuses two.
 */
#ifndef NOF_DELAUNAY2D_IMPL_H
#define NOF_DELAUNAY2D_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "delaunay2d/delaunay2d.h"

#define DT2_INF NOF_NONE
/* The auxiliary bounding-box corners import_mesh adds have ids -2 .. -5: real points for
 * every geometric test, but not vertices of the caller's point set. */
#define DT2_MAX_AUX 4
static inline nof_idx dt2_aux_id(int k) { return -2 - k; }
#define HF_LOCKED 0x1u
#define HF_FORWARD 0x2u

struct nof_dt2 {
    nof_idx nv, vcap;
    double *xy;       /* 2 * vcap */
    nof_idx *vtri;    /* a triangle with vertex v, NOF_NONE for duplicates */

    nof_idx nt, tcap;
    nof_idx *tv, *tn; /* 3 * tcap */
    uint8_t *hf;      /* 3 * tcap */
    int32_t *etag;    /* 3 * tcap once an edge was locked, else NULL */
    int32_t *tlabel;  /* tcap once labelled, else NULL (all 0) */

    double aux[2 * DT2_MAX_AUX]; /* coordinates of the bounding-box corners */
    int naux;

    nof_idx last;     /* triangle where the next walk starts */
    uint32_t rng;     /* walk randomisation: fixed seed, so runs are reproducible */

    /* scratch, kept between calls to avoid reallocation */
    nof_idx *stack;   /* half-edges to legalise */
    nof_idx nstack, stack_cap;
    nof_idx *chain;   /* vertices of the last insert_segment */
    nof_idx nchain, chain_cap;
    uint32_t *mark;   /* per-triangle stamps for searches (tcap), lazily */
    nof_idx mark_cap;
    uint32_t stamp;

    char msg[512];
};

static inline int dt2_next(int i) { return i == 2 ? 0 : i + 1; }
static inline int dt2_prev(int i) { return i == 0 ? 2 : i - 1; }

static inline const double *dt2_xy(const nof_dt2 *dt, nof_idx v)
{
    return v >= 0 ? dt->xy + 2 * (size_t)v : dt->aux + 2 * (size_t)(-2 - v);
}

/* has the vertex at infinity (the geometric meaning) */
static inline int dt2_tri_has_inf(const nof_dt2 *dt, nof_idx t)
{
    const nof_idx *v = dt->tv + 3 * (size_t)t;
    return v[0] == DT2_INF || v[1] == DT2_INF || v[2] == DT2_INF;
}

/* has the vertex at infinity or a box corner: never part of the caller's triangulation */
static inline int dt2_tri_is_outside(const nof_dt2 *dt, nof_idx t)
{
    const nof_idx *v = dt->tv + 3 * (size_t)t;
    return v[0] < 0 || v[1] < 0 || v[2] < 0;
}

/* Records the message of a failure and returns code (const dt: the message buffer is
 * the only part a query writes). */
int dt2_fail(const nof_dt2 *dt, int code, const char *fmt, ...) NOF_PRINTF(3, 4);

/* delaunay2d_core.c */
/* Bulk work on large inputs (the bulk insertion's ordering and renumbering, the export)
 * runs in two halves at once.  Below this many items a thread costs more than it saves. */
#define DT2_PARALLEL_MIN 50000
int dt2_reserve_vertices(nof_dt2 *dt, nof_idx nv);
int dt2_reserve_triangles(nof_dt2 *dt, nof_idx nt);
int dt2_stack_push(nof_dt2 *dt, nof_idx h);
/* First triangle from three non-collinear vertices (plus three infinite ones). */
void dt2_init_triangle(nof_dt2 *dt, nof_idx a, nof_idx b, nof_idx c);
/* Inserts vertex v (coordinates already stored) found by dt2_locate_vertex at h/where. */
int dt2_insert_located(nof_dt2 *dt, nof_idx v, nof_idx h, int32_t where, nof_dt2_insert_info *info);
/* Flips pending half-edges on dt->stack until all are locally Delaunay or locked. */
nof_idx dt2_legalize(nof_dt2 *dt);
/* The raw flip of half-edge h (no checks); returns nothing. */
void dt2_flip_raw(nof_dt2 *dt, nof_idx h);
/* 1 when the apex of triangle t2 is strictly in conflict with triangle t1 of edge h. */
int dt2_edge_illegal(const nof_dt2 *dt, nof_idx h);
/* Point q strictly inside circumcircle (or beyond the hull edge) of triangle t. */
int dt2_conflict(const nof_dt2 *dt, nof_idx t, const double *q);
int dt2_set_lock(nof_dt2 *dt, nof_idx h, int32_t tag);
/* Adds the four corners of a box around the vertices, far enough that the triangles
 * between the point set and the box are never flat slivers along the hull. */
int dt2_add_bounding_box(nof_dt2 *dt);
/* A fresh stamp for dt->mark (grown to tcap); 0 on allocation failure. */
uint32_t dt2_new_stamp(nof_dt2 *dt);

#endif
