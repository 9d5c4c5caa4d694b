/* The constrained Delaunay kernel (CDK, thesis Algorithm 4.3): point insertion that grows
 * the Bowyer-Watson cavity from seed tetrahedra without crossing locked or boundary
 * faces, then shrinks it until it is star-shaped from the point (George-Borouchaki), so
 * the result is always a valid mesh, though maybe locally non-Delaunay. */
#include <stdlib.h>
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "predicates/predicates.h"

static int push_split(nof_dt3 *dt, nof_idx t, int f)
{
    if (dt->nsplit == dt->split_cap) {
        size_t n = dt->split_cap ? 2 * dt->split_cap : 8;
        nof_idx *s = nof_xrealloc_array(dt->split, 3 * n, sizeof *s);
        if (!s)
            return nof_error_set(&dt->err, NOF_ENOMEM, "delaunay3d: out of memory");
        dt->split = s;
        dt->split_cap = n;
    }
    nof_idx *s = dt->split + 3 * dt->nsplit++;
    int k = 0;
    for (int i = 0; i < 4; i++)
        if (i != f)
            s[k++] = DT3_V(dt, t)[i];
    return 0;
}

/* Does point x, coplanar with face f of t, split that face? */
static int on_face(const nof_dt3 *dt, nof_idx t, int f, const double *x, double o)
{
    return o == 0 && dt3_point_in_face(dt, t, f, x);
}

/* Grows the cavity from the stamped seeds by circumsphere tests, not across locked faces
 * (unless x lies on them) nor boundary faces. */
static int grow_cavity(nof_dt3 *dt, nof_idx ip, const double *x, nof_dt3_insert_info *info)
{
    const uint32_t in = dt->stamp_cur, out = in + 1;
    for (size_t k = 0; k < dt->ncav; k++) {
        nof_idx c = dt->cav[k];
        for (int f = 0; f < 4; f++) {
            nof_idx code = DT3_NF(dt, c, f);
            if (code == NOF_NONE)
                continue;
            nof_idx n = code >> 2;
            uint32_t s = dt->stamp[n];
            if (s == in || s == out)
                continue;
            if (dt3_is_ghost(dt, n)) {
                if (dt3_orient_sub(dt, c, f, x) == 0)
                    return nof_error_set(&dt->err, NOF_EUNSUP,
                                         "delaunay3d: CDK point (%g, %g, %g) lies on the convex "
                                         "hull", x[0], x[1], x[2]);
                dt->stamp[n] = out;
                continue;
            }
            if (((dt->tflags[c] >> f) & 1u) && !on_face(dt, c, f, x, dt3_orient_sub(dt, c, f, x))) {
                if (dt3_conflict(dt, n, ip))
                    info->blocked++;
                continue; /* n may still be reached through an unlocked face */
            }
            if (dt3_conflict(dt, n, ip)) {
                dt->stamp[n] = in;
                int rc = dt3_push_cav(dt, n);
                if (rc)
                    return rc;
            } else
                dt->stamp[n] = out;
        }
    }
    return 0;
}

static int contains(const nof_dt3 *dt, nof_idx t, const double *x)
{
    for (int f = 0; f < 4; f++)
        if (dt3_orient_sub(dt, t, f, x) < 0)
            return 0;
    return 1;
}

/* Is every tetrahedron around edge ab (t has it) in the cavity?  Then the edge would
 * vanish; *victim receives the first of them whose closure does not contain x. */
static int edge_swallowed(const nof_dt3 *dt, nof_idx t, nof_idx a, nof_idx b, const double *x,
                          nof_idx *victim)
{
    const uint32_t in = dt->stamp_cur;
    nof_idx t0 = t, apex = NOF_NONE;
    const nof_idx *v = DT3_V(dt, t);
    for (int i = 0; i < 4 && apex == NOF_NONE; i++)
        if (v[i] != a && v[i] != b)
            apex = v[i];
    *victim = NOF_NONE;
    for (size_t guard = 0; guard <= (size_t)dt->nslots; guard++) {
        if (dt->stamp[t] != in)
            return 0;
        if (*victim == NOF_NONE && !contains(dt, t, x))
            *victim = t;
        v = DT3_V(dt, t);
        int leave = 0;
        nof_idx other = NOF_NONE;
        for (int i = 0; i < 4; i++) {
            if (v[i] == apex)
                leave = i;
            else if (v[i] != a && v[i] != b)
                other = v[i];
        }
        nof_idx code = DT3_NF(dt, t, leave);
        if (code == NOF_NONE)
            return 0;
        t = code >> 2;
        apex = other;
        if (t == t0)
            return 1;
    }
    return 0;
}

/* Takes tetrahedra out of the cavity until every face of its outline is strictly visible
 * from x, or is a boundary face that x splits; a locked face inside the cavity that x does
 * not split is tested from both sides, so one side leaves and the face ends on the
 * outline.  The edges of a locked face that x splits must stay (its pieces join x to
 * them), so a cavity that would swallow one gives up a tetrahedron around it.
 * Tetrahedra whose closure contains x always stay. */
static void shrink_cavity(nof_dt3 *dt, const double *x, nof_dt3_insert_info *info)
{
    const uint32_t in = dt->stamp_cur, out = in + 1;
    for (;;) {
        int changed = 1;
        while (changed) {
            changed = 0;
            for (size_t k = 0; k < dt->ncav; k++) {
                nof_idx c = dt->cav[k];
                if (dt->stamp[c] != in)
                    continue;
                for (int f = 0; f < 4; f++) {
                    nof_idx code = DT3_NF(dt, c, f);
                    int inside = code != NOF_NONE && dt->stamp[code >> 2] == in;
                    int locked = (dt->tflags[c] >> f) & 1u;
                    if (inside && !locked)
                        continue;
                    double o = dt3_orient_sub(dt, c, f, x);
                    if (o > 0)
                        continue;
                    if (inside && on_face(dt, c, f, x, o))
                        continue; /* x splits the constraint: both sides stay */
                    if (!inside && code == NOF_NONE && on_face(dt, c, f, x, o))
                        continue; /* x splits a boundary face */
                    dt->stamp[c] = out;
                    info->shrunk++;
                    changed = 1;
                    break;
                }
            }
        }
        int removed = 0;
        for (size_t k = 0; k < dt->ncav && !removed; k++) {
            nof_idx c = dt->cav[k];
            if (dt->stamp[c] != in)
                continue;
            const nof_idx *v = DT3_V(dt, c);
            for (int f = 0; f < 4 && !removed; f++) {
                nof_idx code = DT3_NF(dt, c, f);
                if (!((dt->tflags[c] >> f) & 1u) || code == NOF_NONE || dt->stamp[code >> 2] != in)
                    continue;
                for (int i = 0; i < 4 && !removed; i++)
                    for (int j = i + 1; j < 4 && !removed; j++) {
                        nof_idx victim;
                        if (i == f || j == f || !edge_swallowed(dt, c, v[i], v[j], x, &victim) ||
                            victim == NOF_NONE)
                            continue;
                        dt->stamp[victim] = out;
                        info->shrunk++;
                        removed = 1;
                    }
            }
        }
        if (!removed)
            break;
    }
    size_t n = 0;
    for (size_t k = 0; k < dt->ncav; k++)
        if (dt->stamp[dt->cav[k]] == in)
            dt->cav[n++] = dt->cav[k];
    dt->ncav = n;
}

int nof_dt3_cdk_insert(nof_dt3 *dt, const double *x, const nof_idx *seeds, int32_t nseeds,
                       nof_dt3_insert_info *info)
{
    nof_dt3_insert_info local;
    if (!info)
        info = &local;
    memset(info, 0, sizeof *info);
    info->vertex = NOF_NONE;
    nof_error_clear(&dt->err);
    if (dt->nfinite == 0)
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: CDK on an empty triangulation");
    if (nseeds < 0 || (nseeds > 0 && !seeds))
        return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: bad seed list");
    nof_idx located;
    int rc;
    if (nseeds == 0) {
        if ((rc = nof_dt3_locate(dt, x, &located)))
            return rc;
        seeds = &located;
        nseeds = 1;
    }
    for (int32_t i = 0; i < nseeds; i++) {
        nof_idx t = seeds[i];
        if (t < 0 || t >= dt->nslots || (dt->tflags[t] & DT3_FREE) || dt3_is_ghost(dt, t))
            return nof_error_set(&dt->err, NOF_EINVAL, "delaunay3d: seed %d is not a tetrahedron",
                                 (int)t);
        for (int f = 0; f < 4; f++)
            if (dt3_orient_sub(dt, t, f, x) < 0)
                return nof_error_set(&dt->err, NOF_EINVAL,
                                     "delaunay3d: seed %d does not contain (%g, %g, %g)", (int)t,
                                     x[0], x[1], x[2]);
        const nof_idx *v = DT3_V(dt, t);
        for (int j = 0; j < 4; j++) {
            const double *q = dt3_xyz(dt, v[j]);
            if (q[0] == x[0] && q[1] == x[1] && q[2] == x[2]) {
                info->vertex = dt->ext[v[j]];
                info->duplicate = 1;
                return 0;
            }
        }
    }
    nof_idx ip;
    if ((rc = dt3_add_point(dt, x, &ip)))
        return rc;
    x = dt3_xyz(dt, ip);
    dt3_bump_stamp(dt);
    const uint32_t in = dt->stamp_cur;
    dt->ncav = 0;
    for (int32_t i = 0; i < nseeds && !rc; i++)
        if (dt->stamp[seeds[i]] != in) {
            dt->stamp[seeds[i]] = in;
            rc = dt3_push_cav(dt, seeds[i]);
        }
    if (!rc)
        rc = grow_cavity(dt, ip, x, info);
    if (rc) {
        dt->np--;
        dt->ncav = 0;
        return rc;
    }
    shrink_cavity(dt, x, info);
    /* the constraints x lies on, and how far from Delaunay the outline is */
    dt->nsplit = 0;
    for (size_t k = 0; k < dt->ncav && !rc; k++) {
        nof_idx c = dt->cav[k];
        for (int f = 0; f < 4 && !rc; f++) {
            nof_idx code = DT3_NF(dt, c, f);
            int locked = (dt->tflags[c] >> f) & 1u;
            if (code != NOF_NONE && dt->stamp[code >> 2] == in) {
                if (locked && c < (code >> 2)) {
                    rc = push_split(dt, c, f);
                    info->split_locked++;
                }
            } else if (code == NOF_NONE) {
                if (locked && dt3_orient_sub(dt, c, f, x) == 0) {
                    rc = push_split(dt, c, f);
                    info->split_locked++;
                }
            } else if (!dt3_is_ghost(dt, code >> 2) && dt3_conflict(dt, code >> 2, ip))
                info->nondelaunay++;
        }
    }
    info->cavity = (int32_t)dt->ncav;
    nof_idx created = 0;
    if (!rc)
        rc = dt3_fill_cavity(dt, ip, 0, &created);
    if (rc) {
        dt->np--;
        dt->ncav = 0;
        return rc;
    }
    info->created = (int32_t)created;
    info->vertex = dt->ext[ip];
    return 0;
}
