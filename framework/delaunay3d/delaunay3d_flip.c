/* The 2-3 and 3-2 flips (thesis Fig. 4.7), mutually inverse, applied only where the
 * union of the tetrahedra is strictly convex across the removed face / edge, so that
 * every new tetrahedron is positive. */
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "predicates/predicates.h"

static void sort3(nof_idx s[3])
{
    if (s[0] > s[1]) { nof_idx t = s[0]; s[0] = s[1]; s[1] = t; }
    if (s[1] > s[2]) { nof_idx t = s[1]; s[1] = s[2]; s[2] = t; }
    if (s[0] > s[1]) { nof_idx t = s[0]; s[0] = s[1]; s[1] = t; }
}

/* Records the outer face f of slot t (key, neighbour code, lock bit). */
static void outer_face(const nof_dt3 *dt, nof_idx t, int f, nof_idx key[3], nof_idx *out,
                       uint32_t *lock)
{
    int k = 0;
    for (int i = 0; i < 4; i++)
        if (i != f)
            key[k++] = DT3_V(dt, t)[i];
    sort3(key);
    *out = DT3_NF(dt, t, f);
    *lock = (dt->tflags[t] >> f) & 1u;
}

static double orient_ids(const nof_dt3 *dt, nof_idx a, nof_idx b, nof_idx c, nof_idx d)
{
    return nof_orient3d(dt3_xyz(dt, a), dt3_xyz(dt, b), dt3_xyz(dt, c), dt3_xyz(dt, d));
}

/* Writes tetrahedron v into slot t, swapping two vertices if needed to make it positive. */
static void write_tet(nof_dt3 *dt, nof_idx t, nof_idx a, nof_idx b, nof_idx c, nof_idx d,
                      int32_t region)
{
    if (orient_ids(dt, a, b, c, d) < 0) {
        nof_idx s = a;
        a = b;
        b = s;
    }
    nof_idx *v = DT3_V(dt, t);
    v[0] = a;
    v[1] = b;
    v[2] = c;
    v[3] = d;
    dt->tflags[t] = 0;
    dt->stamp[t] = 0;
    if (dt->treg)
        dt->treg[t] = region;
    if (dt->vtet_valid)
        dt3_set_vtet(dt, t);
}

static int live_finite(const nof_dt3 *dt, nof_idx t)
{
    return t >= 0 && t < dt->nslots && !(dt->tflags[t] & DT3_FREE) && !dt3_is_ghost(dt, t);
}

int nof_dt3_flip23(nof_dt3 *dt, nof_idx face)
{
    nof_error_clear(&dt->err);
    nof_idx t = face >> 2;
    int f = face & 3;
    if (face < 0 || !live_finite(dt, t) || DT3_N(dt, face) == NOF_NONE ||
        !live_finite(dt, DT3_N(dt, face) >> 2))
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip23 of a face that is not "
                             "interior");
    if ((dt->tflags[t] >> f) & 1u)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip23 of a locked face");
    nof_idx u = DT3_N(dt, face) >> 2;
    int g = DT3_N(dt, face) & 3;
    nof_idx d = DT3_VC(dt, face), e = DT3_VC(dt, DT3_N(dt, face));
    nof_idx w[3];
    int k = 0;
    for (int i = 0; i < 4; i++)
        if (i != f)
            w[k++] = DT3_V(dt, t)[i];
    /* de must cross the open triangle: the three tetrahedra around it equally oriented */
    double o0 = orient_ids(dt, w[0], w[1], d, e), o1 = orient_ids(dt, w[1], w[2], d, e),
           o2 = orient_ids(dt, w[2], w[0], d, e);
    if (!((o0 > 0 && o1 > 0 && o2 > 0) || (o0 < 0 && o1 < 0 && o2 < 0)))
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip23 of a non-convex pair");
    int rc = dt3_reserve_slots(dt, dt->nslots + 1);
    if (rc)
        return rc;
    nof_idx okey[6][3], oout[6];
    uint32_t olock[6];
    int n = 0;
    for (int i = 0; i < 4; i++) {
        if (i != f)
            outer_face(dt, t, i, okey[n], &oout[n], &olock[n]), n++;
        if (i != g)
            outer_face(dt, u, i, okey[n], &oout[n], &olock[n]), n++;
    }
    int32_t region = dt->treg ? dt->treg[t] : 0;
    nof_idx s = dt3_new_slot(dt);
    nof_idx slots[3] = {t, u, s};
    for (int i = 0; i < 3; i++)
        write_tet(dt, slots[i], w[i], w[(i + 1) % 3], d, e, region);
    dt3_link_faces(dt, slots, 3, (const nof_idx(*)[3])okey, oout, olock, 6);
    dt->nfinite++;
    dt->hint = t;
    return 0;
}

int nof_dt3_flip32(nof_dt3 *dt, nof_idx a, nof_idx b)
{
    nof_error_clear(&dt->err);
    if (a < 0 || a >= dt->np || b < 0 || b >= dt->np)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip32 of a bad edge");
    a = dt->intl[a];
    b = dt->intl[b];
    nof_idx t0;
    int rc = dt3_find_edge(dt, a, b, &t0);
    if (rc)
        return rc;
    if (t0 == NOF_NONE)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip32 of a missing edge");
    /* walk around the edge: ring[i] are the tetrahedra, rv[i] the vertices between them */
    nof_idx ring[3], rv[3];
    int n = 0;
    nof_idx t = t0, prev_apex = NOF_NONE;
    {
        const nof_idx *v = DT3_V(dt, t);
        for (int i = 0; i < 4; i++)
            if (v[i] != a && v[i] != b) {
                prev_apex = v[i]; /* the first non-edge vertex: we leave across its face */
                break;
            }
    }
    for (;;) {
        if (n == 3 || !live_finite(dt, t))
            return nof_error_set(&dt->err, NOF_EINVAL,
                                 "delaunay3d: flip32 needs an interior edge of degree 3");
        ring[n] = t;
        const nof_idx *v = DT3_V(dt, t);
        int leave = -1;
        nof_idx other = NOF_NONE;
        for (int i = 0; i < 4; i++) {
            if (v[i] == prev_apex)
                leave = i;
            else if (v[i] != a && v[i] != b)
                other = v[i];
        }
        if ((dt->tflags[t] >> leave) & 1u)
            return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip32 across a locked face");
        rv[n++] = other;
        nof_idx code = DT3_NF(dt, t, leave);
        if (code == NOF_NONE)
            return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip32 of a boundary edge");
        t = code >> 2;
        prev_apex = other;
        if (t == t0)
            break;
    }
    if (n != 3)
        return nof_error_set(&dt->err, NOF_EINVAL,
                             "delaunay3d: flip32 needs an interior edge of degree 3");
    /* ab must cross the open triangle rv */
    double o0 = orient_ids(dt, a, b, rv[0], rv[1]), o1 = orient_ids(dt, a, b, rv[1], rv[2]),
           o2 = orient_ids(dt, a, b, rv[2], rv[0]);
    double pa = orient_ids(dt, rv[0], rv[1], rv[2], a), pb = orient_ids(dt, rv[0], rv[1], rv[2], b);
    if (!((o0 > 0 && o1 > 0 && o2 > 0) || (o0 < 0 && o1 < 0 && o2 < 0)) ||
        !((pa > 0 && pb < 0) || (pa < 0 && pb > 0)))
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: flip32 of a non-convex edge");
    nof_idx okey[6][3], oout[6];
    uint32_t olock[6];
    int m = 0;
    for (int i = 0; i < 3; i++) {
        const nof_idx *v = DT3_V(dt, ring[i]);
        for (int f = 0; f < 4; f++)
            if (v[f] == a || v[f] == b)
                outer_face(dt, ring[i], f, okey[m], &oout[m], &olock[m]), m++;
    }
    int32_t region = dt->treg ? dt->treg[ring[0]] : 0;
    write_tet(dt, ring[0], rv[0], rv[1], rv[2], a, region);
    write_tet(dt, ring[1], rv[0], rv[1], rv[2], b, region);
    dt3_free_slot(dt, ring[2]);
    dt3_link_faces(dt, ring, 2, (const nof_idx(*)[3])okey, oout, olock, 6);
    dt->nfinite--;
    dt->hint = ring[0];
    return 0;
}
