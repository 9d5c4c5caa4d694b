/* Exact, id-aware conflict tests (see noffset2d_geom.h). */
#include <math.h>

#include "noffset2d_geom.h"

static int sgn(double v) { return (v > 0) - (v < 0); }

/* q on the closed segment a-b, given that a, b, q are collinear */
static int on_closed_collinear(const nof_predicates *p, const double *a, const double *b,
                               const double *q)
{
    return p->in_diametral(2, a, b, q) >= 0;
}

int noffset2d_seg_seg_conflict(const nof_predicates *p, const double *a, nof_idx ia,
                               const double *b, nof_idx ib, const double *c, nof_idx ic,
                               const double *d, nof_idx id)
{
    int sa = (ia == ic || ia == id), sb = (ib == ic || ib == id);
    if (sa && sb)
        return 0; /* the same edge */
    if (sa || sb) {
        /* one shared endpoint s: a conflict only when the segments overlap along a line */
        const double *s = sa ? a : b, *u = sa ? b : a;
        const double *w = (sa ? ia : ib) == ic ? d : c;
        if (p->orient2d(s, u, w) != 0)
            return 0;
        /* collinear: they overlap unless s lies strictly between u and w */
        return p->in_diametral(2, u, w, s) <= 0;
    }
    int o1 = sgn(p->orient2d(a, b, c)), o2 = sgn(p->orient2d(a, b, d));
    int o3 = sgn(p->orient2d(c, d, a)), o4 = sgn(p->orient2d(c, d, b));
    if (o1 * o2 < 0 && o3 * o4 < 0)
        return 1;
    if (o1 == 0 && on_closed_collinear(p, a, b, c))
        return 1;
    if (o2 == 0 && on_closed_collinear(p, a, b, d))
        return 1;
    if (o3 == 0 && on_closed_collinear(p, c, d, a))
        return 1;
    if (o4 == 0 && on_closed_collinear(p, c, d, b))
        return 1;
    return 0;
}

int noffset2d_point_in_closed_triangle(const nof_predicates *p, const double *const t[3],
                                       const double *q)
{
    return p->orient2d(t[0], t[1], q) >= 0 && p->orient2d(t[1], t[2], q) >= 0 &&
           p->orient2d(t[2], t[0], q) >= 0;
}

static int has_id(const nof_idx *ids, int n, nof_idx v)
{
    for (int i = 0; i < n; i++)
        if (ids[i] == v)
            return 1;
    return 0;
}

/* An edge of t (orientation sign st) whose line has u on its outer side: every vertex of
 * u strictly outside, or on the line and one of the edge's own end points (by id).  Then
 * t and u share at most that vertex or edge, which the conflict test excuses. */
static int separated_by_edge(const nof_predicates *p, const double *const t[3],
                             const nof_idx it[3], double st, const double *const u[3],
                             const nof_idx iu[3])
{
    for (int i = 0; i < 3; i++) {
        int k = (i + 1) % 3, out = 1;
        for (int j = 0; j < 3 && out; j++) {
            if (iu[j] == it[i] || iu[j] == it[k])
                continue; /* the same point: exactly on the line (no exact fallback) */
            out = st * p->orient2d(t[i], t[k], u[j]) < 0;
        }
        if (out)
            return 1;
    }
    return 0;
}

int noffset2d_tri_tri_conflict(const nof_predicates *p, const double *const t[3],
                               const nof_idx it[3], const double *const u[3],
                               const nof_idx iu[3])
{
    /* most stored triangles near a candidate are its neighbours: a separating edge line
     * (a few exact signs) settles them before the full test */
    double st = p->orient2d(t[0], t[1], t[2]), su = p->orient2d(u[0], u[1], u[2]);
    if (st != 0 && su != 0 &&
        (separated_by_edge(p, t, it, st > 0 ? 1 : -1, u, iu) ||
         separated_by_edge(p, u, iu, su > 0 ? 1 : -1, t, it)))
        return 0;
    /* closed triangles meet iff an edge pair meets or a vertex of one lies in the other;
     * shared vertices and edges are excused by the id-aware tests */
    for (int i = 0; i < 3; i++) {
        if (!has_id(iu, 3, it[i]) && noffset2d_point_in_closed_triangle(p, u, t[i]))
            return 1;
        if (!has_id(it, 3, iu[i]) && noffset2d_point_in_closed_triangle(p, t, u[i]))
            return 1;
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (noffset2d_seg_seg_conflict(p, t[i], it[i], t[(i + 1) % 3], it[(i + 1) % 3],
                                           u[j], iu[j], u[(j + 1) % 3], iu[(j + 1) % 3]))
                return 1;
    return 0;
}

int noffset2d_tri_seg_conflict(const nof_predicates *p, const double *const t[3],
                               const nof_idx it[3], const double *const s[2],
                               const nof_idx is[2])
{
    for (int k = 0; k < 2; k++)
        if (!has_id(it, 3, is[k]) && noffset2d_point_in_closed_triangle(p, t, s[k]))
            return 1;
    if (has_id(it, 3, is[0]) && has_id(it, 3, is[1]))
        return 0; /* s is an edge of t */
    for (int i = 0; i < 3; i++)
        if (noffset2d_seg_seg_conflict(p, t[i], it[i], t[(i + 1) % 3], it[(i + 1) % 3], s[0],
                                       is[0], s[1], is[1]))
            return 1;
    return 0;
}

double noffset2d_point_seg_dist(const double *q, const double *a, const double *b)
{
    double dx = b[0] - a[0], dy = b[1] - a[1];
    double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2 : 0;
    if (t < 0)
        t = 0;
    if (t > 1)
        t = 1;
    return hypot(q[0] - a[0] - t * dx, q[1] - a[1] - t * dy);
}

double noffset2d_seg_seg_dist(const double *a, const double *b, const double *c,
                              const double *d)
{
    double r = noffset2d_point_seg_dist(a, c, d), s;
    if ((s = noffset2d_point_seg_dist(b, c, d)) < r)
        r = s;
    if ((s = noffset2d_point_seg_dist(c, a, b)) < r)
        r = s;
    if ((s = noffset2d_point_seg_dist(d, a, b)) < r)
        r = s;
    return r; /* 0 for crossing segments is not needed: those are exact conflicts */
}

/* 0: strictly clockwise of v->u within half a turn, 1: opposite to it, 2: the other half,
 * 3: along v->u (a full turn) */
static int cw_half(const nof_predicates *p, const double *v, const double *u, const double *w)
{
    double o = p->orient2d(v, u, w);
    if (o < 0)
        return 0;
    if (o > 0)
        return 2;
    return p->in_diametral(2, u, w, v) > 0 ? 1 : 3;
}

int noffset2d_cw_before(const nof_predicates *p, const double *v, const double *u,
                        const double *w1, const double *w2)
{
    int h1 = cw_half(p, v, u, w1), h2 = cw_half(p, v, u, w2);
    if (h1 != h2)
        return h1 < h2;
    if (h1 == 1 || h1 == 3)
        return 0;
    /* same open half turn: w1 first when w2 lies clockwise of v->w1 */
    return p->orient2d(v, w1, w2) < 0;
}
