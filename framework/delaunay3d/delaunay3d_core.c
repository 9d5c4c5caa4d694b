/* The 3D Delaunay kernel's shared machinery: storage, the perturbed predicates, point
 * location, the cavity fill used by both the Bowyer-Watson and the constrained kernel. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "predicates/predicates.h"

int dt3_ghost_pos(const nof_dt3 *dt, nof_idx t)
{
    const nof_idx *v = dt->tv + 4 * (size_t)t;
    for (int i = 0; i < 4; i++)
        if (v[i] == DT3_INF)
            return i;
    return -1;
}

static int grow_array(void **p, size_t n, size_t size)
{
    void *q = nof_xrealloc_array(*p, n, size);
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
        grow_array((void **)&dt->tv, 4 * n, sizeof *dt->tv) ||
        grow_array((void **)&dt->tn, 4 * n, sizeof *dt->tn) ||
        grow_array((void **)&dt->stamp, n, sizeof *dt->stamp) ||
        grow_array((void **)&dt->tflags, n, sizeof *dt->tflags) ||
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
        grow_array((void **)&dt->vtet, n, sizeof *dt->vtet))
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
    *id = i;
    return 0;
}

nof_idx dt3_new_slot(nof_dt3 *dt)
{
    nof_idx t = dt->free_head;
    if (t != NOF_NONE)
        dt->free_head = dt->tn[4 * (size_t)t];
    else
        t = dt->nslots++;
    dt->tflags[t] = 0;
    dt->stamp[t] = 0;
    return t;
}

void dt3_free_slot(nof_dt3 *dt, nof_idx t)
{
    dt->tflags[t] = DT3_FREE;
    dt->tn[4 * (size_t)t] = dt->free_head;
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

double dt3_orient_sub(const nof_dt3 *dt, nof_idx t, int f, const double *p)
{
    const nof_idx *v = dt->tv + 4 * (size_t)t;
    const double *q[4];
    for (int i = 0; i < 4; i++)
        q[i] = i == f ? p : dt3_xyz(dt, v[i]);
    return nof_orient3d(q[0], q[1], q[2], q[3]);
}

/* Insphere of the positive finite tetrahedron v with the lifting perturbation: the point
 * with the largest id is lifted the most.  If that is p, p moves outside; if it is vertex
 * k, the sphere bulges towards v[k]'s side of the opposite face, so p is inside when it is
 * on that side (the sign of the orientation with p in place of v[k]); when p lies in that
 * face's plane the next largest id decides.  Returns +1 inside, -1 outside; 0 only for a
 * p equal to a vertex. */
static int insphere_perturbed(const nof_dt3 *dt, const nof_idx *v, nof_idx ip, const double *p)
{
    const double *a = dt3_xyz(dt, v[0]), *b = dt3_xyz(dt, v[1]), *c = dt3_xyz(dt, v[2]),
                 *d = dt3_xyz(dt, v[3]);
    double s = nof_insphere(a, b, c, d, p);
    if (s != 0)
        return s > 0 ? 1 : -1;
    nof_idx id[5] = {v[0], v[1], v[2], v[3], ip};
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
        double o = nof_orient3d(q[0], q[1], q[2], q[3]);
        q[k] = save;
        if (o != 0)
            return o > 0 ? 1 : -1;
    }
    return 0;
}

/* Is p (id ip) in conflict with slot t, i.e. inside its perturbed circumsphere?  For a
 * ghost the "sphere" is the open half-space beyond its hull face; a p in the plane of
 * that face conflicts exactly when it conflicts with the finite tetrahedron behind the
 * face (both are limits of the same lifted sphere), which keeps the cavity consistent. */
int dt3_conflict(const nof_dt3 *dt, nof_idx t, nof_idx ip, const double *p)
{
    int k = dt3_ghost_pos(dt, t);
    if (k < 0)
        return insphere_perturbed(dt, dt->tv + 4 * (size_t)t, ip, p) > 0;
    double o = dt3_orient_sub(dt, t, k, p);
    if (o != 0)
        return o > 0;
    nof_idx n = dt->tn[4 * (size_t)t + k] >> 2;
    return insphere_perturbed(dt, dt->tv + 4 * (size_t)n, ip, p) > 0;
}

/* p, coplanar with face f of finite t, lies in the closed triangle?  Decided in the
 * coordinate projection where the triangle is not degenerate (an affine bijection of the
 * plane, so sidedness is preserved). */
int dt3_point_in_face(const nof_dt3 *dt, nof_idx t, int f, const double *p)
{
    const nof_idx *v = dt->tv + 4 * (size_t)t;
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

static int push_bface(nof_dt3 *dt, const dt3_bface *b)
{
    if (dt->nbf == dt->bf_cap) {
        size_t n = dt->bf_cap ? 2 * dt->bf_cap : 64;
        if (grow_array((void **)&dt->bf, n, sizeof *dt->bf))
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (cavity)");
        dt->bf_cap = n;
    }
    dt->bf[dt->nbf++] = *b;
    return 0;
}

/* ---- the edge table matching the new faces around P (open addressing) ---- */

static int hash_reserve(nof_dt3 *dt, size_t nkeys)
{
    size_t want = 16;
    while (want < 2 * nkeys)
        want *= 2;
    if (want > dt->hcap) {
        uint64_t *k = calloc(want, sizeof *k);
        nof_idx *v = malloc(want * sizeof *v);
        if (!k || !v) {
            free(k);
            free(v);
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (edge table)");
        }
        free(dt->hkey);
        free(dt->hval);
        dt->hkey = k;
        dt->hval = v;
        dt->hcap = want;
    }
    if (dt->hused_cap < nkeys) {
        if (grow_array((void **)&dt->hused, nkeys, sizeof *dt->hused))
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory (edge table)");
        dt->hused_cap = nkeys;
    }
    return 0;
}

static inline uint64_t edge_key(nof_idx a, nof_idx b)
{
    if (a > b) {
        nof_idx t = a;
        a = b;
        b = t;
    }
    return ((uint64_t)(uint32_t)(a + 2) << 32) | (uint32_t)(b + 2);
}

/* Links face code `code` with the earlier face that has the same edge key, or files it. */
static void hash_match(nof_dt3 *dt, uint64_t key, nof_idx code)
{
    size_t mask = dt->hcap - 1;
    size_t h = (size_t)((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
    while (dt->hkey[h]) {
        if (dt->hkey[h] == key && dt->hval[h] != NOF_NONE) {
            nof_idx other = dt->hval[h];
            dt->tn[code] = other;
            dt->tn[other] = code;
            dt->hval[h] = NOF_NONE; /* matched: each edge borders exactly two new faces */
            return;
        }
        h = (h + 1) & mask;
    }
    dt->hkey[h] = key;
    dt->hval[h] = code;
    dt->hused[dt->nhused++] = h;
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

/* Replaces the cavity (dt->cav, all stamped stamp_cur) by the tetrahedra joining point ip
 * to its boundary faces.  Boundary faces without neighbour that contain ip (a split domain
 * boundary, CDK only) get no tetrahedron; the pieces become boundary faces.  The pieces of
 * locked faces listed in dt->split are locked.  Fails only for lack of memory, before any
 * change. */
int dt3_fill_cavity(nof_dt3 *dt, nof_idx ip, nof_idx *created)
{
    const uint32_t in = dt->stamp_cur;
    const double *p = dt3_xyz(dt, ip);
    dt->nbf = 0;
    for (size_t k = 0; k < dt->ncav; k++) {
        nof_idx c = dt->cav[k];
        for (int f = 0; f < 4; f++) {
            nof_idx code = dt->tn[4 * (size_t)c + f];
            if (code != NOF_NONE && dt->stamp[code >> 2] == in)
                continue;
            if (code == NOF_NONE && dt3_orient_sub(dt, c, f, p) == 0)
                continue; /* split boundary face */
            dt3_bface b;
            memcpy(b.v, dt->tv + 4 * (size_t)c, sizeof b.v);
            b.v[f] = ip;
            b.out = code;
            b.f = f;
            b.region = dt->treg ? dt->treg[c] : 0;
            b.lock = (dt->tflags[c] >> f) & 1u;
            int rc = push_bface(dt, &b);
            if (rc)
                return rc;
        }
    }
    size_t nb = dt->nbf;
    int rc = dt3_reserve_slots(dt, dt->nslots + (nof_idx)nb);
    if (!rc)
        rc = hash_reserve(dt, 3 * nb);
    if (rc)
        return rc;
    for (size_t k = 0; k < dt->ncav; k++) {
        if (dt3_is_ghost(dt, dt->cav[k]))
            dt->nghost--;
        else
            dt->nfinite--;
        if (k >= nb)
            dt3_free_slot(dt, dt->cav[k]);
    }
    dt->nhused = 0;
    nof_idx last_finite = NOF_NONE;
    for (size_t i = 0; i < nb; i++) {
        dt3_bface *b = &dt->bf[i];
        nof_idx t = i < dt->ncav ? dt->cav[i] : dt3_new_slot(dt);
        dt->bf[i].t = t;
        nof_idx *v = dt->tv + 4 * (size_t)t;
        memcpy(v, b->v, sizeof b->v);
        dt->tflags[t] = (uint8_t)(b->lock << b->f);
        dt->stamp[t] = 0;
        if (dt->treg)
            dt->treg[t] = b->region;
        nof_idx code = 4 * t + b->f;
        dt->tn[code] = b->out;
        if (b->out != NOF_NONE)
            dt->tn[b->out] = code;
        int ghost = 0;
        for (int j = 0; j < 4; j++) {
            if (v[j] == DT3_INF)
                ghost = 1;
            else
                dt->vtet[v[j]] = t;
        }
        if (ghost)
            dt->nghost++;
        else {
            dt->nfinite++;
            last_finite = t;
        }
        for (int j = 0; j < 4; j++) {
            if (j == b->f)
                continue;
            nof_idx e[2];
            int n = 0;
            for (int k = 0; k < 4; k++)
                if (k != j && k != b->f)
                    e[n++] = v[k];
            hash_match(dt, edge_key(e[0], e[1]), 4 * t + j);
        }
    }
    for (size_t i = 0; i < dt->nhused; i++) {
        size_t h = dt->hused[i];
        if (dt->hval[h] != NOF_NONE) /* a piece of a split boundary face */
            dt->tn[dt->hval[h]] = NOF_NONE;
        dt->hkey[h] = 0;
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
        t = dt->tn[4 * (size_t)t + k] >> 2;
    nof_idx prev = NOF_NONE;
    size_t limit = 1000 + 4 * (size_t)dt->nslots;
    for (size_t step = 0; step < limit; step++) {
        dt->rng = dt->rng * 6364136223846793005ull + 1442695040888963407ull;
        int r = (int)(dt->rng >> 62);
        int blocked = 0;
        nof_idx next = NOF_NONE;
        for (int i = 0; i < 4; i++) {
            int f = (r + i) & 3;
            nof_idx code = dt->tn[4 * (size_t)t + f];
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
    const nof_idx *v = dt->tv + 4 * (size_t)(code >> 2);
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
                        dt->tn[code] = 4 * newt[j] + g;
                        done = 1;
                        break;
                    }
                }
            }
            for (int o = 0; o < nout && !done; o++)
                if (s[0] == okey[o][0] && s[1] == okey[o][1] && s[2] == okey[o][2]) {
                    dt->tn[code] = oout[o];
                    if (oout[o] != NOF_NONE)
                        dt->tn[oout[o]] = code;
                    if (olock[o])
                        dt->tflags[newt[i]] |= (uint8_t)(1u << f);
                    done = 1;
                }
        }
}
