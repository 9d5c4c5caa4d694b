/* 2d-conforming: makes every boundary and interface edge Gabriel (no point strictly
 * inside its diametral circle), which with the constrained Delaunay property of the rest
 * gives an isotropic BMCDT (thesis Definition 2.5): every triangle Delaunay, every
 * boundary edge with an empty diametral circle.
 *
 * An encroached sub-segment ab with intruding point p is split at the perpendicular
 * inter-sector of p (its projection onto ab): p then sees both halves at a right angle or
 * less, so that one point removes that encroachment.  A projection closer than
 * `endpoint_fraction` of the length to an end gives tiny pieces, so the midpoint is taken
 * instead.  Near an input corner whose segments meet at less than `acute_angle`, splits
 * of the pieces touching the corner go to concentric shells (distances 2^k from the
 * corner, the one nearest the middle): pieces of equal length on both sides of a corner
 * never encroach each other, which ends the ping-pong that small angles cause.  The
 * intruders found from the triangles beside each edge are handled first; when none is
 * left, each edge's diametral circle is searched for points hidden behind other
 * constraints.  At most `max_points` points are added; what is left is reported.
 */
#include <math.h>
#include <stdlib.h>

#include <noffset/noffset.h>

#include "../2d-cdt/cdt2d_build.h"

enum { P_MAX_POINTS, P_END_FRACTION, P_ACUTE_ANGLE };

static const nof_param_decl params[] = {
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 1000000, .min = 0, .max = 1e9,
                      .doc = "budget of points the stage may add"},
    [P_END_FRACTION] = {"endpoint_fraction", NOF_PT_REAL, "", .def = 0.2, .min = 0.01,
                        .max = 0.45,
                        .doc = "an inter-sector closer than this fraction of the edge length "
                               "to an end is replaced by the midpoint"},
    [P_ACUTE_ANGLE] = {"acute_angle", NOF_PT_REAL, "deg", .def = 90, .min = 1, .max = 179,
                       .doc = "input corners with segments meeting below this angle are "
                              "protected by concentric splitting shells"},
};

typedef struct conform {
    const nof_host *h;
    nof_stage *st;
    const nof_dt2_api *k;
    nof_dt2 *dt;
    nof_idx ninput;       /* kernel vertices of the input: only they can be corners */
    unsigned char *acute; /* per input vertex */
    double end_fraction;
    int64_t budget, added;
    int64_t nnoted;       /* spots already logged (the log names the first ten) */
    int dry;              /* count encroached edges only, split nothing */
    int64_t encroached;   /* counted in a dry pass */
} conform;

/* Marks the input vertices where two angularly consecutive constraints enclose an angle
 * below `angle` (floating point: this only chooses where shells are used). */
static int find_acute_corners(conform *c, double angle)
{
    const nof_dt2_api *k = c->k;
    double cos_lim = cos(angle * M_PI / 180.0);
    c->acute = calloc((size_t)(c->ninput > 0 ? c->ninput : 1), 1);
    if (!c->acute)
        return c->h->fail(c->st, NOF_ENOMEM, "out of memory");
    for (nof_idx v = 0; v < c->ninput; v++) {
        nof_idx t0 = k->vertex_triangle(c->dt, v);
        if (t0 < 0)
            continue;
        /* the constrained neighbours of v in counter-clockwise order */
        const double *pv = k->vertex_xy(c->dt, v);
        double first[2] = {0, 0}, prev[2] = {0, 0};
        int n = 0;
        nof_idx t = t0;
        do {
            int i = k->tri_vertex(c->dt, t, 0) == v ? 0 : k->tri_vertex(c->dt, t, 1) == v ? 1 : 2;
            nof_idx x = k->tri_vertex(c->dt, t, (i + 1) % 3);
            /* edge v -> x is edge (i + 2) % 3 of t */
            if (x >= 0 && k->edge_locked(c->dt, 3 * t + (i + 2) % 3, NULL, NULL)) {
                const double *px = k->vertex_xy(c->dt, x);
                double d[2] = {px[0] - pv[0], px[1] - pv[1]};
                double l = hypot(d[0], d[1]);
                d[0] /= l;
                d[1] /= l;
                if (n == 0) {
                    first[0] = d[0];
                    first[1] = d[1];
                } else if (prev[0] * d[1] - prev[1] * d[0] > 0 &&
                           prev[0] * d[0] + prev[1] * d[1] > cos_lim) {
                    c->acute[v] = 1;
                }
                prev[0] = d[0];
                prev[1] = d[1];
                n++;
            }
            t = k->neighbor(c->dt, 3 * t + (i + 1) % 3) / 3;
        } while (t != t0 && !c->acute[v]);
        if (n >= 2 && !c->acute[v] && prev[0] * first[1] - prev[1] * first[0] > 0 &&
            prev[0] * first[0] + prev[1] * first[1] > cos_lim)
            c->acute[v] = 1;
    }
    return 0;
}

static int is_acute(const conform *c, nof_idx v) { return v < c->ninput && c->acute[v]; }

/* Where to split ab encroached by p. */
static void split_point(const conform *c, nof_idx a, nof_idx b, const double *p, double *q)
{
    const double *pa = c->k->vertex_xy(c->dt, a), *pb = c->k->vertex_xy(c->dt, b);
    double dx = pb[0] - pa[0], dy = pb[1] - pa[1];
    double l2 = dx * dx + dy * dy;
    int aa = is_acute(c, a), ab = is_acute(c, b);
    double t;
    if (aa != ab) {
        /* a shell around the corner: the power of two nearest half the length */
        double l = sqrt(l2), s = exp2(round(log2(0.5 * l)));
        t = aa ? s / l : 1 - s / l;
    } else {
        t = ((p[0] - pa[0]) * dx + (p[1] - pa[1]) * dy) / l2;
        if (aa || t < c->end_fraction || t > 1 - c->end_fraction)
            t = 0.5;
    }
    q[0] = pa[0] + t * dx;
    q[1] = pa[1] + t * dy;
}

/* (q - a).(q - b): negative inside the diametral circle; ranks intruders (deepest first). */
static double depth(const double *a, const double *b, const double *q)
{
    return (q[0] - a[0]) * (q[0] - b[0]) + (q[1] - a[1]) * (q[1] - b[1]);
}

static void note_unresolved(conform *c, nof_idx a, nof_idx b, const char *why)
{
    const double *pa = c->k->vertex_xy(c->dt, a), *pb = c->k->vertex_xy(c->dt, b);
    if (c->nnoted++ < 10)
        c->h->log(c->st, NOF_LOG_WARN, "edge (%.17g, %.17g)-(%.17g, %.17g) stays encroached: %s",
                  pa[0], pa[1], pb[0], pb[1], why);
}

/* Splits a-b (still a locked edge) because of intruder p; 1 when a point was added. */
static int split_edge(conform *c, nof_idx a, nof_idx b, nof_idx p)
{
    if (c->dry || c->added >= c->budget) {
        c->encroached++;
        if (c->added >= c->budget)
            note_unresolved(c, a, b, "point budget exhausted");
        return 0;
    }
    double q[2];
    split_point(c, a, b, c->k->vertex_xy(c->dt, p), q);
    nof_dt2_insert_info info;
    int rc = c->k->insert_on_edge(c->dt, a, b, q, &info);
    if (rc == NOF_ENOMEM)
        return -1;
    if (rc) {
        note_unresolved(c, a, b, c->k->error(c->dt));
        return 0;
    }
    c->added++;
    return 1;
}

/* One pass over the edges whose neighbouring apexes intrude; returns points added. */
static int64_t pass_apex(conform *c, nof_dt2_violation **buf, nof_idx *cap)
{
    const nof_dt2_api *k = c->k;
    nof_idx n = k->locked_violations(c->dt, NULL, 0);
    if (n > *cap) {
        nof_dt2_violation *v = realloc(*buf, sizeof *v * (size_t)n);
        if (!v)
            return -1;
        *buf = v;
        *cap = n;
    }
    k->locked_violations(c->dt, *buf, n);
    int64_t before = c->added;
    for (nof_idx i = 0; i < n; i++) {
        nof_idx a = (*buf)[i].a, b = (*buf)[i].b;
        /* earlier splits of this pass may have changed the edge or its apexes */
        nof_idx h = k->find_edge(c->dt, a, b);
        if (h < 0 || !k->edge_locked(c->dt, h, NULL, NULL))
            continue;
        const double *pa = k->vertex_xy(c->dt, a), *pb = k->vertex_xy(c->dt, b);
        nof_idx best = NOF_NONE;
        double best_depth = 0;
        nof_idx apex[2] = {k->tri_vertex(c->dt, h / 3, (int)(h % 3)), NOF_NONE};
        nof_idx hn = k->neighbor(c->dt, h);
        apex[1] = k->tri_vertex(c->dt, hn / 3, (int)(hn % 3));
        for (int s = 0; s < 2; s++) {
            if (apex[s] < 0)
                continue;
            const double *q = k->vertex_xy(c->dt, apex[s]);
            if (c->h->pred->in_diametral(2, pa, pb, q) > 0 &&
                (best < 0 || depth(pa, pb, q) < best_depth)) {
                best = apex[s];
                best_depth = depth(pa, pb, q);
            }
        }
        if (best >= 0 && split_edge(c, a, b, best) < 0)
            return -1;
    }
    return c->added - before;
}

/* One pass searching every edge's diametral circle (points hidden behind constraints). */
static int64_t pass_hidden(conform *c)
{
    const nof_dt2_api *k = c->k;
    nof_idx n = k->locked_edges(c->dt, NULL, NULL, 0);
    nof_idx *ab = malloc(sizeof *ab * 2 * (size_t)(n + 1));
    nof_idx cap = 64, *in = malloc(sizeof *in * (size_t)cap);
    if (!ab || !in) {
        free(ab);
        free(in);
        return -1;
    }
    k->locked_edges(c->dt, ab, NULL, n);
    int64_t before = c->added;
    for (nof_idx e = 0; e < n; e++) {
        nof_idx a = ab[2 * e], b = ab[2 * e + 1];
        nof_idx h = k->find_edge(c->dt, a, b);
        if (h < 0 || !k->edge_locked(c->dt, h, NULL, NULL))
            continue;
        nof_idx m = k->diametral_intruders(c->dt, a, b, in, cap);
        if (m > cap) {
            nof_idx *g = realloc(in, sizeof *g * (size_t)m);
            if (!g) {
                free(ab);
                free(in);
                return -1;
            }
            in = g;
            cap = m;
            m = k->diametral_intruders(c->dt, a, b, in, cap);
        }
        if (m == 0)
            continue;
        const double *pa = k->vertex_xy(c->dt, a), *pb = k->vertex_xy(c->dt, b);
        nof_idx best = in[0];
        for (nof_idx j = 1; j < m; j++)
            if (depth(pa, pb, k->vertex_xy(c->dt, in[j])) < depth(pa, pb, k->vertex_xy(c->dt, best)))
                best = in[j];
        if (split_edge(c, a, b, best) < 0) {
            free(ab);
            free(in);
            return -1;
        }
    }
    free(ab);
    free(in);
    return c->added - before;
}

static int conforming_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    double t0 = h->wtime();
    conform c = {.h = h, .st = st, .k = h->dt2};
    c.budget = h->param_int(st, P_MAX_POINTS);
    c.end_fraction = h->param_real(st, P_END_FRACTION);
    int rc = cdt2d_build(h, st, m, &c.dt);
    if (rc)
        return rc;
    c.ninput = c.k->nvertices(c.dt);
    rc = find_acute_corners(&c, h->param_real(st, P_ACUTE_ANGLE));
    nof_dt2_violation *buf = NULL;
    nof_idx cap = 0;
    int64_t got = 0;
    for (int round = 0; rc == 0; round++) {
        got = pass_apex(&c, &buf, &cap);
        if (got == 0)
            got = pass_hidden(&c);
        if (got < 0)
            rc = h->fail(st, NOF_ENOMEM, "out of memory refining");
        if (got <= 0 || c.added >= c.budget)
            break;
        h->progress(st, c.budget > 0 ? (double)c.added / (double)c.budget : 1.0);
    }
    /* what is left: every edge whose diametral circle still holds a point */
    int64_t unresolved = 0;
    if (rc == 0) {
        c.dry = 1;
        c.encroached = 0;
        if (pass_hidden(&c) < 0)
            rc = h->fail(st, NOF_ENOMEM, "out of memory refining");
        unresolved = c.encroached;
        if (unresolved > 0)
            h->log(st, NOF_LOG_WARN, "%lld edge(s) are left encroached%s", (long long)unresolved,
                   c.added >= c.budget ? " (point budget reached)" : "");
    }
    free(buf);
    if (rc == 0) {
        rc = c.k->export_mesh(c.dt, m, NOF_DT2_EXPORT_BOUNDARY);
        if (rc)
            rc = h->fail(st, rc, "%s", c.k->error(c.dt));
    }
    if (rc == 0) {
        nof_idx nacute = 0;
        for (nof_idx v = 0; v < c.ninput; v++)
            nacute += c.acute[v];
        h->log(st, NOF_LOG_INFO, "%lld points added, %d triangles, %d acute corners protected, "
               "%lld spot(s) unresolved (%.3f s)", (long long)c.added, (int)m->ne, (int)nacute,
               (long long)unresolved, h->wtime() - t0);
        h->report(st, "points_added", (double)c.added);
        h->report(st, "unresolved", (double)unresolved);
        h->report(st, "acute_corners", nacute);
        h->report(st, "triangles", m->ne);
    }
    free(c.acute);
    c.k->destroy(c.dt);
    return rc;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-conforming",
    .version = "1.0",
    .summary = "conforming Delaunay refinement: boundary and interface edges split until "
               "Gabriel (isotropic BMCDT)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = conforming_run,
};

NOF_PLUGIN_DEFINE(plugin)
