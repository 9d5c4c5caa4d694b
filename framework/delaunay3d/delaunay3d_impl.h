/* Private data structure of the 3D Delaunay kernel, shared by the delaunay3d_*.c files.
 *
 * Tetrahedra live in slots (37 bytes a slot).  tt[8t .. 8t+7] is one 32-byte record, so a
 * tetrahedron's vertices and neighbours share a cache line:
 *   DT3_V(dt, t)[i]     vertex i, or DT3_INF for the vertex at infinity;
 *   DT3_NF(dt, t, f)    the neighbour across face f (opposite vertex f) as 4t'+f', or
 *                       NOF_NONE on a boundary face (only triangulations read from a mesh
 *                       have those); DT3_N(dt, 4t+f) is the same by face code;
 *   stamp[t]            visit marks of the current operation (O(1) clearing by bumping
 *                       stamp_cur);
 *   tflags[t]           lock bits 0..3 of the faces, DT3_FREE for a slot on the free list.
 * Vertices are INTERNAL ids: the points are stored in insertion order (BRIO + Hilbert), so
 * that the points a cavity touches are close in memory.  ext[i] is the caller's id of
 * internal point i, intl[e] the internal id of the caller's point e; the perturbation and
 * every public function use caller ids.
 * A tetrahedron with DT3_INF is a "ghost": its finite face lies on the convex hull and it is
 * oriented so that putting any point strictly beyond that face in place of DT3_INF gives a
 * positive tetrahedron.  Every finite tetrahedron is positive.
 */
#ifndef NOF_DELAUNAY3D_IMPL_H
#define NOF_DELAUNAY3D_IMPL_H

#include <math.h>
#include <stdint.h>

#include "delaunay3d/delaunay3d.h"
#include "predicates/predicates.h"
#include "predicates/predicates_filter.h"
#include "util/error.h"

#define DT3_INF NOF_NONE
#define DT3_FREE 0x80u
#define DT3_LOCKS 0x0fu

typedef struct dt3_bface {
    nof_idx c;     /* the cavity tetrahedron and its face f on the cavity's outline */
    int32_t f;
    nof_idx out;   /* neighbour code across the face, NOF_NONE on a boundary */
    nof_idx v[4];  /* the new tetrahedron: c with P in place of v[f] */
    int32_t region;
    uint32_t lock; /* lock bit of the face */
    nof_idx t;     /* the slot the new tetrahedron goes to */
} dt3_bface;

/* One directed outline edge a->b waiting for its twin (delaunay3d_core.c). */
typedef struct dt3_edge_slot {
    uint32_t gen;  /* the slot is in use when it equals eh_gen */
    nof_idx a, b;
    nof_idx code;  /* the face of the new tetrahedron holding a->b */
} dt3_edge_slot;

struct nof_dt3 {
    /* points */
    double *xyz;         /* by internal id */
    nof_idx np, np_cap;
    nof_idx *ext, *intl; /* internal -> caller id, caller -> internal id */
    nof_idx *vtet;       /* a slot incident to each vertex (internal id), NOF_NONE when not a
                          * vertex; maintained only while vtet_valid (Bowyer-Watson skips it) */
    int32_t vtet_valid;
    /* a box holding every point (it only grows), and the static filter bounds of
     * orient3d / insphere calls inside it (INFINITY while there is no point) */
    double box_lo[3], box_hi[3];
    double o3d_bound, isp_bound;

    /* tetrahedra */
    nof_idx *tt;         /* 8 per slot: 4 vertices, 4 neighbour codes */
    uint32_t *stamp;
    uint8_t *tflags;
    int32_t *treg;       /* region per slot, or NULL (all regions 0) */
    nof_idx nslots, cap;
    nof_idx free_head;   /* free slots chained through tn[4t] */
    nof_idx nfinite, nghost;
    int32_t has_boundary;/* some face has no neighbour (read from a mesh) */
    int32_t maybe_locked;/* some face may be locked (cleared when a scan finds none) */
    uint32_t stamp_cur;  /* stamp_cur: in the current cavity; stamp_cur+1: tested, outside */
    nof_idx hint;        /* a live slot to start walks from */
    uint64_t rng;

    /* scratch of one insertion */
    nof_idx *cav;
    size_t ncav, cav_cap;
    dt3_bface *bf;
    size_t nbf, bf_cap;
    dt3_edge_slot *eh;   /* edge table of one cavity fill, eh_cap a power of two */
    size_t eh_cap;
    uint32_t eh_gen;
    nof_idx *split;      /* vertex triples of locked faces split by the point */
    size_t nsplit, split_cap;

    nof_error err;
};

#define DT3_V(dt, t) ((dt)->tt + 8 * (size_t)(t))
#define DT3_NF(dt, t, f) ((dt)->tt[8 * (size_t)(t) + 4 + (size_t)(f)])
#define DT3_N(dt, code) DT3_NF(dt, (code) >> 2, (code) & 3)
#define DT3_VC(dt, code) ((dt)->tt[8 * (size_t)((code) >> 2) + (size_t)((code) & 3)])

/* ---- delaunay3d_core.c: shared machinery ---- */
static inline const double *dt3_xyz(const nof_dt3 *dt, nof_idx v) { return dt->xyz + 3 * (size_t)v; }
static inline int dt3_is_ghost(const nof_dt3 *dt, nof_idx t)
{
    const nof_idx *v = DT3_V(dt, t);
    return v[0] == DT3_INF || v[1] == DT3_INF || v[2] == DT3_INF || v[3] == DT3_INF;
}
/* Position of DT3_INF in slot t, -1 for a finite tetrahedron (inline: every conflict
 * test asks). */
static inline int dt3_ghost_pos(const nof_dt3 *dt, nof_idx t)
{
    const nof_idx *v = DT3_V(dt, t);
    return v[0] == DT3_INF ? 0 : v[1] == DT3_INF ? 1 : v[2] == DT3_INF ? 2 : v[3] == DT3_INF ? 3 : -1;
}
int dt3_reserve_slots(nof_dt3 *dt, nof_idx want);
int dt3_reserve_points(nof_dt3 *dt, nof_idx want);
nof_idx dt3_new_slot(nof_dt3 *dt);             /* capacity must have been reserved */
void dt3_free_slot(nof_dt3 *dt, nof_idx t);
void dt3_bump_stamp(nof_dt3 *dt);
void dt3_extend_box(nof_dt3 *dt, nof_idx from, nof_idx to); /* over points [from, to) */
int dt3_point_in_face(const nof_dt3 *dt, nof_idx t, int f, const double *p);
int dt3_push_cav(nof_dt3 *dt, nof_idx t);
int dt3_push_bface(nof_dt3 *dt, nof_idx c, int f, nof_idx out);
int dt3_fill_cavity(nof_dt3 *dt, nof_idx ip, int have_outline, nof_idx *created);
int dt3_walk(nof_dt3 *dt, const double *p, nof_idx *tet);
void dt3_link_faces(nof_dt3 *dt, const nof_idx *newt, int nnew, const nof_idx (*okey)[3],
                    const nof_idx *oout, const uint32_t *olock, int nout);
int dt3_add_point(nof_dt3 *dt, const double *x, nof_idx *id);
int dt3_build_vtet(nof_dt3 *dt);
int dt3_find_edge(nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx *tet); /* internal ids */
void dt3_set_vtet(nof_dt3 *dt, nof_idx t);
/* Big arrays: 2 MB aligned and advised for transparent huge pages (fewer TLB misses and
 * page faults on the random accesses of the kernel). */
void *dt3_big_realloc(void *p, size_t old_bytes, size_t new_bytes);
void dt3_big_free(void *p);
/* Bulk work on large inputs (BRIO keys, export) runs in two halves at once; below this
 * many items a thread costs more than it saves. */
#define DT3_PARALLEL_MIN 50000

/* ---- the perturbed conflict test, inline: it is the inner loop of every insertion ---- */

static inline int dt3_in_box(const nof_dt3 *dt, const double *p)
{
    return p[0] >= dt->box_lo[0] && p[0] <= dt->box_hi[0] && p[1] >= dt->box_lo[1] &&
           p[1] <= dt->box_hi[1] && p[2] >= dt->box_lo[2] && p[2] <= dt->box_hi[2];
}

/* orient3d and insphere of points in the box: the static filter decides almost every
 * call on well-spread points; the rest go to the exact predicates unchanged. */
static inline double dt3_orient3d(const nof_dt3 *dt, const double *a, const double *b,
                                  const double *c, const double *d)
{
    double permanent, amp;
    double det = pred_orient3d_approx(a, b, c, d, &permanent, &amp);
    return fabs(det) > dt->o3d_bound ? det : nof_orient3d(a, b, c, d);
}

static inline double dt3_insphere(const nof_dt3 *dt, const double *a, const double *b,
                                  const double *c, const double *d, const double *e)
{
    double permanent, amp;
    double det = pred_insphere_approx(a, b, c, d, e, &permanent, &amp);
    return fabs(det) > dt->isp_bound ? det : nof_insphere(a, b, c, d, e);
}

/* Insphere of the positive finite tetrahedron v with the lifting perturbation: the point
 * with the largest caller id is lifted the most.  If that is p, p moves outside; if it is vertex
 * k, the sphere bulges towards v[k]'s side of the opposite face, so p is inside when it is
 * on that side (the sign of the orientation with p in place of v[k]); when p lies in that
 * face's plane the next largest id decides.  Returns +1 inside, -1 outside; 0 only for a
 * p equal to a vertex. */
static inline int insphere_perturbed(const nof_dt3 *dt, const nof_idx *v, nof_idx ip)
{
    const double *p = dt3_xyz(dt, ip); /* a point of dt: inside the box */
    const double *a = dt3_xyz(dt, v[0]), *b = dt3_xyz(dt, v[1]), *c = dt3_xyz(dt, v[2]),
                 *d = dt3_xyz(dt, v[3]);
    double s = dt3_insphere(dt, a, b, c, d, p);
    if (s != 0)
        return s > 0 ? 1 : -1;
    nof_idx id[5] = {dt->ext[v[0]], dt->ext[v[1]], dt->ext[v[2]], dt->ext[v[3]], dt->ext[ip]};
    int pos[5] = {0, 1, 2, 3, 4};
    for (int i = 1; i < 5; i++) /* insertion sort, largest id first */
        for (int j = i; j > 0 && id[pos[j]] > id[pos[j - 1]]; j--) {
            int tmp = pos[j];
            pos[j] = pos[j - 1];
            pos[j - 1] = tmp;
        }
    const double *q[4] = {a, b, c, d};
    for (int i = 0; i < 5; i++) {
        int k = pos[i];
        if (k == 4)
            return -1;
        const double *save = q[k];
        q[k] = p;
        double o = dt3_orient3d(dt, q[0], q[1], q[2], q[3]);
        q[k] = save;
        if (o != 0)
            return o > 0 ? 1 : -1;
    }
    return 0;
}

/* Orientation of slot t (finite, or a ghost with f its vertex at infinity) with p in place
 * of vertex f: > 0 when p is on the side of face f where v[f] is. */
static inline double dt3_orient_sub(const nof_dt3 *dt, nof_idx t, int f, const double *p)
{
    const nof_idx *v = DT3_V(dt, t);
    const double *q[4];
    for (int i = 0; i < 4; i++)
        q[i] = i == f ? p : dt3_xyz(dt, v[i]);
    return dt3_in_box(dt, p) ? dt3_orient3d(dt, q[0], q[1], q[2], q[3])
                             : nof_orient3d(q[0], q[1], q[2], q[3]);
}

/* Is point ip in conflict with slot t, i.e. inside its perturbed circumsphere?  For a
 * ghost the "sphere" is the open half-space beyond its hull face; a p in the plane of
 * that face conflicts exactly when it conflicts with the finite tetrahedron behind the
 * face (both are limits of the same lifted sphere), which keeps the cavity consistent. */
static inline int dt3_conflict(const nof_dt3 *dt, nof_idx t, nof_idx ip)
{
    int k = dt3_ghost_pos(dt, t);
    if (k < 0)
        return insphere_perturbed(dt, DT3_V(dt, t), ip) > 0;
    double o = dt3_orient_sub(dt, t, k, dt3_xyz(dt, ip));
    if (o != 0)
        return o > 0;
    nof_idx n = DT3_NF(dt, t, k) >> 2;
    return insphere_perturbed(dt, DT3_V(dt, n), ip) > 0;
}

/* ---- delaunay3d_order.c ---- */
/* BRIO order of n points: rounds of doubling size, each sorted along a Hilbert curve. */
int dt3_brio_order(const double *xyz, nof_idx n, nof_idx *order);

#endif
