/* Exact geometry helpers of framework/io: polygon ear cutting, cell splitting, element
 * orientation. */
#include "io/io_internal.h"

#include <stdlib.h>
#include <string.h>

#include "predicates/predicates.h"

static int sgn(double x)
{
    return (x > 0) - (x < 0);
}

/* x in the closed triangle (a, b, c) of orientation s (+1 / -1)? */
static int in_closed_triangle(const double *a, const double *b, const double *c, const double *x,
                              int s)
{
    return s * sgn(nof_orient2d(a, b, x)) >= 0 && s * sgn(nof_orient2d(b, c, x)) >= 0 &&
           s * sgn(nof_orient2d(c, a, x)) >= 0;
}

/* An ear of a simple polygon is a strictly convex vertex whose closed triangle with its
 * neighbours holds no other vertex; then the chord between the neighbours is a proper
 * diagonal.  Every simple polygon with n >= 4 vertices has two ears even with collinear
 * (flat) vertices (the leaves of the dual tree of any triangulation), so the loop below
 * always finishes on valid input and detects invalid input.
 *
 * Only reflex and flat vertices need testing: if the triangle holds a vertex, the one
 * farthest from the chord has both its edges on the chord's side, with the polygon's
 * interior beyond, so it is reflex or flat.  Clipping v changes the ear status of its two
 * neighbours only (any other triangle still holds that reflex vertex), and convex
 * vertices never become reflex: O(n r) predicates for r reflex vertices. */
typedef struct earcut {
    const double *pts;
    int *next, *prev, *reflex, nreflex, s;
    char *convex, *alive;
} earcut;

static int ec_convex(const earcut *e, int v)
{
    return e->s *
               sgn(nof_orient2d(e->pts + 2 * e->prev[v], e->pts + 2 * v, e->pts + 2 * e->next[v])) >
           0;
}

static int ec_is_ear(const earcut *e, int v)
{
    if (!e->convex[v])
        return 0;
    int u = e->prev[v], w = e->next[v];
    const double *pu = e->pts + 2 * u, *pv = e->pts + 2 * v, *pw = e->pts + 2 * w;
    for (int k = 0; k < e->nreflex; k++) {
        int x = e->reflex[k];
        if (!e->alive[x] || e->convex[x] || x == u || x == w)
            continue;
        if (in_closed_triangle(pu, pv, pw, e->pts + 2 * x, e->s))
            return 0;
    }
    return 1;
}

int io_earcut(const double *pts, int nv, int *tri)
{
    if (nv < 3)
        return NOF_EGEOM;
    /* orientation of the polygon: at its lexicographically smallest vertex, which is
     * always strictly convex in a simple polygon */
    int lo = 0;
    for (int i = 1; i < nv; i++)
        if (pts[2 * i] < pts[2 * lo] ||
            (pts[2 * i] == pts[2 * lo] && pts[2 * i + 1] < pts[2 * lo + 1]))
            lo = i;
    earcut e = {pts, NULL, NULL, NULL, 0, 0, NULL, NULL};
    e.s =
        sgn(nof_orient2d(pts + 2 * ((lo + nv - 1) % nv), pts + 2 * lo, pts + 2 * ((lo + 1) % nv)));
    if (e.s == 0)
        return NOF_EGEOM;
    e.next = malloc(sizeof(int) * (size_t)nv * 3);
    e.convex = malloc((size_t)nv * 3);
    if (!e.next || !e.convex) {
        free(e.next);
        free(e.convex);
        return NOF_ENOMEM;
    }
    e.prev = e.next + nv;
    e.reflex = e.prev + nv;
    e.alive = e.convex + nv;
    char *ear = e.alive + nv;
    for (int i = 0; i < nv; i++) {
        e.next[i] = (i + 1) % nv;
        e.prev[i] = (i + nv - 1) % nv;
        e.alive[i] = 1;
    }
    for (int i = 0; i < nv; i++) {
        e.convex[i] = (char)ec_convex(&e, i);
        if (!e.convex[i])
            e.reflex[e.nreflex++] = i;
    }
    for (int i = 0; i < nv; i++)
        ear[i] = (char)ec_is_ear(&e, i);
    int left = nv, ntri = 0, v = 0, rc = 0;
    while (left > 3) {
        int steps = 0;
        while (!ear[v] && steps++ < left)
            v = e.next[v];
        if (!ear[v]) {
            rc = NOF_EGEOM; /* no ear: not a simple polygon */
            break;
        }
        int u = e.prev[v], w = e.next[v];
        tri[3 * ntri] = u;
        tri[3 * ntri + 1] = v;
        tri[3 * ntri + 2] = w;
        ntri++;
        e.next[u] = w;
        e.prev[w] = u;
        e.alive[v] = 0;
        left--;
        e.convex[u] = (char)ec_convex(&e, u);
        e.convex[w] = (char)ec_convex(&e, w);
        ear[u] = (char)ec_is_ear(&e, u);
        ear[w] = (char)ec_is_ear(&e, w);
        v = w;
    }
    if (rc == 0) {
        int u = e.prev[v], w = e.next[v];
        if (e.s * sgn(nof_orient2d(pts + 2 * u, pts + 2 * v, pts + 2 * w)) <= 0)
            rc = NOF_EGEOM;
        tri[3 * ntri] = u;
        tri[3 * ntri + 1] = v;
        tri[3 * ntri + 2] = w;
    }
    free(e.next);
    free(e.convex);
    return rc;
}

static int reserve_out(nof_idx **out, int *cap, int want)
{
    if (want <= *cap)
        return 0;
    nof_idx *p = nof_xrealloc_array(*out, (size_t)want, sizeof *p);
    if (!p)
        return NOF_ENOMEM;
    *out = p;
    *cap = want;
    return 0;
}

/* A prism (a0 a1 a2 / b0 b1 b2, ai-bi its vertical edges) is split into three tets with
 * each quad face cut along the diagonal from its smallest global vertex index: neighbours
 * then agree on the shared quad's diagonal, and that rule always yields a valid split. */
static int split_prism(const nof_mesh *m, const nof_idx *v, nof_idx *t)
{
    /* rotate/mirror so v[0] is the smallest index */
    static const int rot[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4},
                                  {3, 5, 4, 0, 2, 1}, {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};
    int lo = 0;
    for (int i = 1; i < 6; i++)
        if (v[i] < v[lo])
            lo = i;
    nof_idx p[6];
    for (int i = 0; i < 6; i++)
        p[i] = v[rot[lo][i]];
    /* p0 smallest; the quad p1 p2 p5 p4 opposite it decides the rest */
    nof_idx a[4], b[4], c[4];
    if ((p[1] < p[5] ? p[1] : p[5]) < (p[2] < p[4] ? p[2] : p[4])) {
        /* diagonal p1-p5 */
        nof_idx t1[4] = {p[0], p[1], p[2], p[5]}, t2[4] = {p[0], p[1], p[5], p[4]},
                t3[4] = {p[0], p[4], p[5], p[3]};
        memcpy(a, t1, sizeof a), memcpy(b, t2, sizeof b), memcpy(c, t3, sizeof c);
    } else {
        /* diagonal p2-p4 */
        nof_idx t1[4] = {p[0], p[1], p[2], p[4]}, t2[4] = {p[0], p[4], p[2], p[5]},
                t3[4] = {p[0], p[4], p[5], p[3]};
        memcpy(a, t1, sizeof a), memcpy(b, t2, sizeof b), memcpy(c, t3, sizeof c);
    }
    nof_idx *tets[3] = {a, b, c};
    for (int k = 0; k < 3; k++) {
        nof_idx *q = tets[k];
        double o = nof_orient3d(m->xyz + 3 * (size_t)q[0], m->xyz + 3 * (size_t)q[1],
                                m->xyz + 3 * (size_t)q[2], m->xyz + 3 * (size_t)q[3]);
        if (o == 0)
            return NOF_EGEOM;
        if (o < 0) {
            nof_idx x = q[0];
            q[0] = q[1];
            q[1] = x;
        }
        memcpy(t + 4 * k, q, sizeof(nof_idx) * 4);
    }
    return 0;
}

int io_split_cell(const nof_mesh *m, nof_idx k, nof_idx **out, int *cap, int *n)
{
    const nof_idx *v = m->cell_verts + m->cell_off[k];
    int nv = (int)(m->cell_off[k + 1] - m->cell_off[k]);
    if (m->dim == 3) {
        if (m->cell_kind[k] != NOF_CELL_PRISM || nv != 6)
            return NOF_EUNSUP;
        if (reserve_out(out, cap, 12))
            return NOF_ENOMEM;
        *n = 3;
        return split_prism(m, v, *out);
    }
    if (nv < 3)
        return NOF_EGEOM;
    double *pts = nof_xrealloc_array(NULL, (size_t)nv * 2, sizeof *pts);
    int *tri = nof_xrealloc_array(NULL, (size_t)(nv - 2) * 3, sizeof *tri);
    int rc = (!pts || !tri || reserve_out(out, cap, 3 * (nv - 2))) ? NOF_ENOMEM : 0;
    if (rc == 0) {
        for (int i = 0; i < nv; i++)
            memcpy(pts + 2 * i, m->xyz + 2 * (size_t)v[i], 2 * sizeof(double));
        rc = io_earcut(pts, nv, tri);
    }
    if (rc == 0) {
        for (int t = 0; t < nv - 2; t++) {
            nof_idx *o = *out + 3 * t;
            o[0] = v[tri[3 * t]];
            o[1] = v[tri[3 * t + 1]];
            o[2] = v[tri[3 * t + 2]];
            if (nof_orient2d(m->xyz + 2 * (size_t)o[0], m->xyz + 2 * (size_t)o[1],
                             m->xyz + 2 * (size_t)o[2]) < 0) {
                nof_idx x = o[1];
                o[1] = o[2];
                o[2] = x;
            }
        }
        *n = nv - 2;
    }
    free(pts);
    free(tri);
    return rc;
}

int io_orient_elements(nof_mesh *m, const char *path, nof_error *err)
{
    int k = m->dim + 1;
    for (nof_idx t = 0; t < m->ne; t++) {
        nof_idx *v = m->elem + (size_t)k * t;
        double o = m->dim == 2 ? nof_orient2d(m->xyz + 2 * (size_t)v[0], m->xyz + 2 * (size_t)v[1],
                                              m->xyz + 2 * (size_t)v[2])
                               : nof_orient3d(m->xyz + 3 * (size_t)v[0], m->xyz + 3 * (size_t)v[1],
                                              m->xyz + 3 * (size_t)v[2], m->xyz + 3 * (size_t)v[3]);
        if (o == 0)
            return nof_error_set(err, NOF_EGEOM, "%s: element %d is degenerate (zero %s)", path,
                                 (int)t + 1, m->dim == 2 ? "area" : "volume");
        if (o < 0) {
            nof_idx x = v[0];
            v[0] = v[1];
            v[1] = x;
        }
    }
    return 0;
}

void io_orient_prism(const nof_mesh *m, nof_idx *v)
{
    if (nof_orient3d(m->xyz + 3 * (size_t)v[0], m->xyz + 3 * (size_t)v[1],
                     m->xyz + 3 * (size_t)v[2], m->xyz + 3 * (size_t)v[3]) < 0) {
        nof_idx x = v[1];
        v[1] = v[2];
        v[2] = x;
        x = v[4];
        v[4] = v[5];
        v[5] = x;
    }
}
