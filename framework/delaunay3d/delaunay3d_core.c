/* The 3D Delaunay kernel's shared machinery: storage, the perturbed predicates, point
 * location, the cavity fill used by both the Bowyer-Watson and the constrained kernel. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "predicates/predicates.h"
#include "util/memory.h"

static int grow_array(void **p, size_t n, size_t size)
{
    void *q = nof_xrealloc_array(*p, n, size);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    return 0;
}

#define DT3_HUGE (8u << 20)

void *dt3_big_realloc(void *p, size_t old_bytes, size_t new_bytes)
{
    if (new_bytes < DT3_HUGE)
        return realloc(p, new_bytes ? new_bytes : 1);
    void *q;
    if (posix_memalign(&q, 2u << 20, new_bytes))
        return NULL;
    nof_advise_huge(q, new_bytes);
    if (p)
        memcpy(q, p, old_bytes < new_bytes ? old_bytes : new_bytes);
    free(p);
    return q;
}

void dt3_big_free(void *p) { free(p); }

static int grow_big(void **p, size_t old_n, size_t n, size_t size)
{
    if (n > SIZE_MAX / size)
        return NOF_ENOMEM;
    void *q = dt3_big_realloc(*p, old_n * size, n * size);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    return 0;
}

int dt3_reserve_slots(nof_dt3 *dt, nof_idx want)
{
    if (want <= dt->cap)
        return 0;
    if (want < 0)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: too many tetrahedra");
    size_t n = (size_t)dt->cap + (size_t)dt->cap / 2;
    if (n < (size_t)want)
        n = (size_t)want;
    if (n < 64)
        n = 64;
    if (n > INT32_MAX / 4)
        n = INT32_MAX / 4;
    if ((size_t)want > n ||
        grow_big((void **)&dt->tt, 8 * (size_t)dt->cap, 8 * n, sizeof *dt->tt) ||
        grow_big((void **)&dt->stamp, (size_t)dt->cap, n, sizeof *dt->stamp) ||
        grow_big((void **)&dt->tflags, (size_t)dt->cap, n, sizeof *dt->tflags) ||
        (dt->treg && grow_array((void **)&dt->treg, n, sizeof *dt->treg)))
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory for %zu tetrahedra", n);
    memset(dt->stamp + dt->cap, 0, (n - (size_t)dt->cap) * sizeof *dt->stamp);
    dt->cap = (nof_idx)n;
    return 0;
}

int dt3_reserve_points(nof_dt3 *dt, nof_idx want)
{
    if (want <= dt->np_cap)
        return 0;
    if (want < 0)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: too many points");
    size_t n = (size_t)dt->np_cap * 2;
    if (n < (size_t)want)
        n = (size_t)want;
    if (n < 16)
        n = 16;
    if (n > INT32_MAX)
        n = INT32_MAX;
    if (grow_array((void **)&dt->xyz, 3 * n, sizeof *dt->xyz) ||
        grow_array((void **)&dt->vtet, n, sizeof *dt->vtet) ||
        grow_array((void **)&dt->ext, n, sizeof *dt->ext) ||
        grow_array((void **)&dt->intl, n, sizeof *dt->intl))
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory for %zu points", n);
    dt->np_cap = (nof_idx)n;
    return 0;
}

int dt3_add_point(nof_dt3 *dt, const double *x, nof_idx *id)
{
    if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
        return nof_error_set(&dt->err, NOF_EGEOM, "delaunay3d: point (%g, %g, %g) is not finite",
                             x[0], x[1], x[2]);
    if (dt->np == INT32_MAX)
        return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: too many points");
    int rc = dt3_reserve_points(dt, dt->np + 1);
    if (rc)
        return rc;
    nof_idx i = dt->np++;
    memcpy(dt->xyz + 3 * (size_t)i, x, 3 * sizeof *x);
    dt->vtet[i] = NOF_NONE;
    dt->ext[i] = i; /* points added one by one keep equal internal and caller ids */
    dt->intl[i] = i;
    dt3_extend_box(dt, i, i + 1);
    *id = i;
    return 0;
}

void dt3_set_vtet(nof_dt3 *dt, nof_idx t)
{
    const nof_idx *v = DT3_V(dt, t);
    for (int i = 0; i < 4; i++)
        if (v[i] != DT3_INF)
            dt->vtet[v[i]] = t;
}

int dt3_build_vtet(nof_dt3 *dt)
{
    if (dt->vtet_valid)
        return 0;
    for (nof_idx i = 0; i < dt->np; i++)
        dt->vtet[i] = NOF_NONE;
    for (nof_idx t = 0; t < dt->nslots; t++)
        if (!(dt->tflags[t] & DT3_FREE))
            dt3_set_vtet(dt, t);
    dt->vtet_valid = 1;
    return 0;
}

nof_idx dt3_new_slot(nof_dt3 *dt)
{
    nof_idx t = dt->free_head;
    if (t != NOF_NONE)
        dt->free_head = DT3_NF(dt, t, 0);
    else
        t = dt->nslots++;
    dt->tflags[t] = 0;
    dt->stamp[t] = 0;
    return t;
}

void dt3_free_slot(nof_dt3 *dt, nof_idx t)
{
    dt->tflags[t] = DT3_FREE;
    DT3_NF(dt, t, 0) = dt->free_head;
    dt->free_head = t;
}

void dt3_bump_stamp(nof_dt3 *dt)
{
    if (dt->stamp_cur >= UINT32_MAX - 4) {
        memset(dt->stamp, 0, (size_t)dt->cap * sizeof *dt->stamp);
        dt->stamp_cur = 2;
    }
    dt->stamp_cur += 2;
}

void dt3_extend_box(nof_dt3 *dt, nof_idx from, nof_idx to)
{
    if (from >= to)
        return;
    if (from == 0) /* the first points */
        for (int k = 0; k < 3; k++)
            dt->box_lo[k] = dt->box_hi[k] = dt->xyz[3 * (size_t)from + k];
    int grew = from == 0;
    for (nof_idx i = from; i < to; i++)
        for (int k = 0; k < 3; k++) {
            double x = dt->xyz[3 * (size_t)i + k];
            if (x < dt->box_lo[k]) {
                dt->box_lo[k] = x;
                grew = 1;
            }
            if (x > dt->box_hi[k]) {
                dt->box_hi[k] = x;
                grew = 1;
            }
        }
    if (!grew)
        return;
    double extent = 0;
    for (int k = 0; k < 3; k++) /* the largest |difference| of two coordinates, rounded */
        if (dt->box_hi[k] - dt->box_lo[k] > extent)
            extent = dt->box_hi[k] - dt->box_lo[k];
    dt->o3d_bound = nof_orient3d_box_bound(extent);
    dt->isp_bound = nof_insphere_box_bound(extent);
}

/* p, coplanar with face f of finite t, lies in the closed triangle?  Decided in the
 * coordinate projection where the triangle is not degenerate (an affine bijection of the
 * plane, so sidedness is preserved). */
int dt3_point_in_face(const nof_dt3 *dt, nof_idx t, int f, const double *p)
{
    const nof_idx *v = DT3_V(dt, t);
    const double *q[3];
    int n = 0;
    for (int i = 0; i < 4; i++)
        if (i != f)
            q[n++] = dt3_xyz(dt, v[i]);
    static const int axes[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    for (int a = 0; a < 3; a++) {
        int x = axes[a][0], y = axes[a][1];
        double A[2] = {q[0][x], q[0][y]}, B[2] = {q[1][x], q[1][y]}, C[2] = {q[2][x], q[2][y]},
               P[2] = {p[x], p[y]};
        double s = nof_orient2d(A, B, C);
        if (s == 0)
            continue;
        double o1 = nof_orient2d(A, B, P), o2 = nof_orient2d(B, C, P), o3 = nof_orient2d(C, A, P);
        if (s < 0) {
            o1 = -o1;
            o2 = -o2;
            o3 = -o3;
        }
        return o1 >= 0 && o2 >= 0 && o3 >= 0;
    }
    return 0; /* degenerate face: cannot happen for a positive tetrahedron */
}

int dt3_push_cav(nof_dt3 *dt, nof_idx t)
{
    if (dt->ncav == dt->cav_cap) {
        size_t n = dt->cav_cap ? 2 * dt->cav_cap : 64;
        if (grow_array((void **)&dt->cav, n, sizeof *dt->cav))
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (cavity)");
        dt->cav_cap = n;
    }
    dt->cav[dt->ncav++] = t;
    return 0;
}

static int split_has_edge(const nof_dt3 *dt, nof_idx a, nof_idx b)
{
    for (size_t i = 0; i < dt->nsplit; i++) {
        const nof_idx *s = dt->split + 3 * i;
        int ha = s[0] == a || s[1] == a || s[2] == a;
        int hb = s[0] == b || s[1] == b || s[2] == b;
        if (ha && hb)
            return 1;
    }
    return 0;
}

/* The new tetrahedra are linked to each other by the edges of the cavity's outline: the
 * new tetrahedron on outline face (a, b, c) has across its face (P, a, b) the one on the
 * other outline face with edge a-b.  The outline of a star-shaped cavity is an oriented
 * surface, so that face holds the edge as b->a: a small hash table of directed edges
 * (generation-stamped, so never cleared) pairs them in one pass.  Face j of a positive
 * tetrahedron, its vertices in this order, is oriented the same way for every j. */
static const int8_t face_order[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

static int reserve_edge_table(nof_dt3 *dt, size_t edges)
{
    size_t want = 256;
    while (want < 4 * edges)
        want *= 2;
    if (want > dt->eh_cap) {
        free(dt->eh);
        dt->eh = calloc(want, sizeof *dt->eh);
        if (!dt->eh) {
            dt->eh_cap = 0;
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (cavity)");
        }
        dt->eh_cap = want;
        dt->eh_gen = 0;
    }
    if (++dt->eh_gen == 0) {
        memset(dt->eh, 0, dt->eh_cap * sizeof *dt->eh);
        dt->eh_gen = 1;
    }
    return 0;
}

/* Face `code` of a new tetrahedron holds the outline edge x->y: link it to the face that
 * holds y->x if that one came already, else leave it for that one to find. */
static inline void link_by_edge(nof_dt3 *dt, nof_idx code, nof_idx x, nof_idx y)
{
    uint32_t lo = (uint32_t)(x < y ? x : y), hi = (uint32_t)(x < y ? y : x);
    uint32_t h = lo * 0x9E3779B1u ^ hi * 0x85EBCA77u;
    h ^= h >> 15;
    size_t mask = dt->eh_cap - 1;
    const uint32_t gen = dt->eh_gen;
    for (size_t k = h & mask;; k = (k + 1) & mask) {
        dt3_edge_slot *e = &dt->eh[k];
        if (e->gen != gen) {
            e->gen = gen;
            e->a = x;
            e->b = y;
            e->code = code;
            DT3_N(dt, code) = NOF_NONE; /* unless its twin comes */
            return;
        }
        if (e->a == y && e->b == x) {
            DT3_N(dt, code) = e->code;
            DT3_N(dt, e->code) = code;
            e->a = e->b = DT3_INF - 1; /* used: matches no edge again */
            return;
        }
    }
}

/* Replaces the cavity (dt->cav, all stamped stamp_cur) by the tetrahedra joining point ip
 * to its boundary faces (collected here, or already in dt->bf when have_outline).  Boundary faces without neighbour that contain ip (a split domain
 * boundary, CDK only) get no tetrahedron; the pieces become boundary faces.  The pieces of
 * locked faces listed in dt->split are locked.  Fails only for lack of memory, before any
 * change. */
int dt3_push_bface(nof_dt3 *dt, nof_idx c, int f, nof_idx out)
{
    if (dt->nbf == dt->bf_cap) {
        size_t n = dt->bf_cap ? 2 * dt->bf_cap : 64;
        if (grow_array((void **)&dt->bf, n, sizeof *dt->bf))
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (cavity)");
        dt->bf_cap = n;
    }
    dt3_bface *b = &dt->bf[dt->nbf++];
    b->c = c;
    b->f = f;
    b->out = out;
    return 0;
}

int dt3_fill_cavity(nof_dt3 *dt, nof_idx ip, int have_outline, nof_idx *created)
{
    const uint32_t in = dt->stamp_cur;
    const double *p = dt3_xyz(dt, ip);
    if (!have_outline)
        dt->nbf = 0;
    for (size_t k = 0; k < dt->ncav && !have_outline; k++) {
        nof_idx c = dt->cav[k];
        for (int f = 0; f < 4; f++) {
            nof_idx code = DT3_NF(dt, c, f);
            if (code != NOF_NONE && dt->stamp[code >> 2] == in)
                continue;
            if (code == NOF_NONE && dt3_orient_sub(dt, c, f, p) == 0)
                continue; /* split boundary face */
            int rc = dt3_push_bface(dt, c, f, code);
            if (rc)
                return rc;
        }
    }
    size_t nb = dt->nbf;
    int rc = dt3_reserve_slots(dt, dt->nslots + (nof_idx)nb);
    if (!rc)
        rc = reserve_edge_table(dt, 3 * nb / 2 + 1);
    if (rc)
        return rc;
    /* phase 1, on the intact cavity: what each new tetrahedron takes from its outline face */
    for (size_t i = 0; i < nb; i++) {
        dt3_bface *b = &dt->bf[i];
        memcpy(b->v, DT3_V(dt, b->c), sizeof b->v);
        b->v[b->f] = ip;
        b->region = dt->treg ? dt->treg[b->c] : 0;
        b->lock = (dt->tflags[b->c] >> b->f) & 1u;
    }
    /* phase 2: slots (the cavity's first, then free ones), the new tetrahedra, their links */
    for (size_t k = 0; k < dt->ncav; k++) {
        if (dt3_is_ghost(dt, dt->cav[k]))
            dt->nghost--;
        else
            dt->nfinite--;
        if (k >= nb)
            dt3_free_slot(dt, dt->cav[k]);
    }
    nof_idx last_finite = NOF_NONE;
    for (size_t i = 0; i < nb; i++) {
        dt3_bface *b = &dt->bf[i];
        nof_idx t = i < dt->ncav ? dt->cav[i] : dt3_new_slot(dt);
        b->t = t;
        nof_idx *v = DT3_V(dt, t);
        memcpy(v, b->v, sizeof b->v);
        dt->tflags[t] = (uint8_t)(b->lock << b->f);
        dt->stamp[t] = 0;
        if (dt->treg)
            dt->treg[t] = b->region;
        DT3_NF(dt, t, b->f) = b->out;
        if (b->out != NOF_NONE)
            DT3_N(dt, b->out) = 4 * t + b->f;
        for (int j = 0; j < 4; j++) {
            if (j == b->f)
                continue;
            /* face j in orientation order, turned to start at P: the edge is the rest */
            const int8_t *o = face_order[j];
            int r = o[0] == b->f ? 1 : o[1] == b->f ? 2 : 0;
            link_by_edge(dt, 4 * t + j, b->v[o[r]], b->v[o[(r + 1) % 3]]);
        }
        if (dt->vtet_valid)
            dt3_set_vtet(dt, t);
        if (v[0] == DT3_INF || v[1] == DT3_INF || v[2] == DT3_INF || v[3] == DT3_INF)
            dt->nghost++;
        else {
            dt->nfinite++;
            last_finite = t;
        }
    }
    for (size_t i = 0; i < nb && dt->nsplit; i++) {
        const dt3_bface *b = &dt->bf[i];
        for (int j = 0; j < 4; j++) {
            if (j == b->f)
                continue;
            nof_idx e[2];
            int n = 0;
            for (int k = 0; k < 4; k++)
                if (k != j && k != b->f)
                    e[n++] = b->v[k];
            if (split_has_edge(dt, e[0], e[1]))
                dt->tflags[b->t] |= (uint8_t)(1u << j);
        }
    }
    dt->ncav = 0;
    if (last_finite != NOF_NONE)
        dt->hint = last_finite;
    if (created)
        *created = (nof_idx)nb;
    return 0;
}

/* Visibility walk towards p (remembering, stochastic face order).  Returns 0 with a
 * finite slot whose closure contains p, or a ghost whose hull face has p strictly beyond;
 * NOF_EGEOM with the last slot when p lies beyond a face without neighbour. */
int dt3_walk(nof_dt3 *dt, const double *p, nof_idx *tet)
{
    nof_idx t = dt->hint;
    if (t < 0 || t >= dt->nslots || (dt->tflags[t] & DT3_FREE)) {
        for (t = 0; t < dt->nslots && (dt->tflags[t] & DT3_FREE); t++)
            ;
        if (t == dt->nslots)
            return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: empty triangulation");
    }
    int k = dt3_ghost_pos(dt, t);
    if (k >= 0)
        t = DT3_NF(dt, t, k) >> 2;
    nof_idx prev = NOF_NONE;
    size_t limit = 1000 + 4 * (size_t)dt->nslots;
    for (size_t step = 0; step < limit; step++) {
        dt->rng = dt->rng * 6364136223846793005ull + 1442695040888963407ull;
        int r = (int)(dt->rng >> 62);
        int blocked = 0;
        nof_idx next = NOF_NONE;
        for (int i = 0; i < 4; i++) {
            int f = (r + i) & 3;
            nof_idx code = DT3_NF(dt, t, f);
            if (code != NOF_NONE && (code >> 2) == prev)
                continue;
            if (dt3_orient_sub(dt, t, f, p) < 0) {
                if (code == NOF_NONE) {
                    blocked = 1;
                    continue;
                }
                next = code >> 2;
                break;
            }
        }
        if (next == NOF_NONE) {
            *tet = t;
            return blocked ? NOF_EGEOM : 0;
        }
        prev = t;
        t = next;
        if (dt3_is_ghost(dt, t)) {
            *tet = t;
            return 0;
        }
    }
    *tet = t;
    return nof_error_set(&dt->err, NOF_EALGO, "delaunay3d: point location did not terminate");
}

/* ---- generic relinking of a few new tetrahedra (flips) ---- */

static void sorted3(nof_idx a, nof_idx b, nof_idx c, nof_idx s[3])
{
    if (a > b) { nof_idx t = a; a = b; b = t; }
    if (b > c) { nof_idx t = b; b = c; c = t; }
    if (a > b) { nof_idx t = a; a = b; b = t; }
    s[0] = a;
    s[1] = b;
    s[2] = c;
}

static void face_key(const nof_dt3 *dt, nof_idx code, nof_idx s[3])
{
    const nof_idx *v = DT3_V(dt, code >> 2);
    int f = code & 3;
    nof_idx w[3];
    int n = 0;
    for (int i = 0; i < 4; i++)
        if (i != f)
            w[n++] = v[i];
    sorted3(w[0], w[1], w[2], s);
}

/* Links the nnew new tetrahedra newt[] (vertices written) to each other and to the nout
 * outer faces: okey[o] is the sorted vertex triple of outer face o, oout[o] the face code
 * of the tetrahedron behind it (NOF_NONE on a boundary), olock[o] its lock bit. */
void dt3_link_faces(nof_dt3 *dt, const nof_idx *newt, int nnew, const nof_idx (*okey)[3],
                    const nof_idx *oout, const uint32_t *olock, int nout)
{
    for (int i = 0; i < nnew; i++)
        for (int f = 0; f < 4; f++) {
            nof_idx code = 4 * newt[i] + f, s[3];
            face_key(dt, code, s);
            int done = 0;
            for (int j = 0; j < nnew && !done; j++) {
                if (j == i)
                    continue;
                for (int g = 0; g < 4; g++) {
                    nof_idx s2[3];
                    face_key(dt, 4 * newt[j] + g, s2);
                    if (s[0] == s2[0] && s[1] == s2[1] && s[2] == s2[2]) {
                        DT3_N(dt, code) = 4 * newt[j] + g;
                        done = 1;
                        break;
                    }
                }
            }
            for (int o = 0; o < nout && !done; o++)
                if (s[0] == okey[o][0] && s[1] == okey[o][1] && s[2] == okey[o][2]) {
                    DT3_N(dt, code) = oout[o];
                    if (oout[o] != NOF_NONE)
                        DT3_N(dt, oout[o]) = code;
                    if (olock[o])
                        dt->tflags[newt[i]] |= (uint8_t)(1u << f);
                    done = 1;
                }
        }
}
