/* The BMCD engine: restoring a Box-Method-Conforming Delaunay triangulation by splitting
 * locked edges (see bmcdt_engine.h for the rules and why). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bmcdt_engine.h"

/* ---- small helpers ---- */

static int push_pair(nof_idx **a, size_t *n, size_t *cap, nof_idx u, nof_idx v)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        nof_idx *p = realloc(*a, 2 * c * sizeof *p);
        if (!p)
            return NOF_ENOMEM;
        *a = p;
        *cap = c;
    }
    (*a)[2 * *n] = u;
    (*a)[2 * *n + 1] = v;
    (*n)++;
    return 0;
}

static int push_fresh(bmcdt_engine *e, nof_idx v)
{
    if (e->nfresh == e->frcap) {
        size_t c = e->frcap ? 2 * e->frcap : 64;
        nof_idx *p = realloc(e->fresh, c * sizeof *p);
        if (!p)
            return e->h->fail(e->st, NOF_ENOMEM, "out of memory");
        e->fresh = p;
        e->frcap = c;
    }
    e->fresh[e->nfresh++] = v;
    return 0;
}

const nof_idx *bmcdt_engine_take_fresh(bmcdt_engine *e, size_t *n)
{
    *n = e->nfresh;
    e->nfresh = 0;
    return e->fresh;
}

static const double *xy_of(const bmcdt_engine *e, nof_idx v) { return e->k->vertex_xy(e->dt, v); }

static int kernel_fail(bmcdt_engine *e, int rc, const char *what)
{
    return e->h->fail(e->st, rc, "%s: %s", what, e->k->error(e->dt));
}

/* Per-vertex arrays cover the kernel's vertices. */
static int grow_vertices(bmcdt_engine *e)
{
    nof_idx nv = e->k->nvertices(e->dt);
    if (nv <= e->vcap)
        return 0;
    nof_idx cap = e->vcap ? e->vcap : 64;
    while (cap < nv)
        cap *= 2;
    uint8_t *s = realloc(e->shell, (size_t)cap);
    if (s)
        e->shell = s;
    int32_t *l = realloc(e->layer, (size_t)cap * sizeof *l);
    if (l)
        e->layer = l;
    if (!s || !l)
        return e->h->fail(e->st, NOF_ENOMEM, "out of memory for %d points", (int)nv);
    for (nof_idx v = e->vcap; v < cap; v++) {
        e->shell[v] = 0;
        e->layer[v] = NOF_LAYER_NONE;
    }
    e->vcap = cap;
    return 0;
}

static int tag_is_geometry(const bmcdt_engine *e, int32_t tag)
{
    return tag >= 0 && tag < e->ntags && (e->tag_flags[tag] & NOF_BF_GEOMETRY);
}

int bmcdt_engine_is_geometry(const bmcdt_engine *e, nof_idx h)
{
    int32_t tag, fwd;
    return e->k->edge_locked(e->dt, h, &tag, &fwd) && tag_is_geometry(e, tag);
}

int32_t bmcdt_engine_vertex_layer(const bmcdt_engine *e, nof_idx v)
{
    return v >= 0 && v < e->vcap ? e->layer[v] : NOF_LAYER_NONE;
}

/* Index of vertex v in triangle t, or -1. */
static int index_in(const bmcdt_engine *e, nof_idx t, nof_idx v)
{
    for (int i = 0; i < 3; i++)
        if (e->k->tri_vertex(e->dt, t, i) == v)
            return i;
    return -1;
}

/* The triangle after t counter-clockwise around its vertex v (v at index i of t). */
static nof_idx star_next(const bmcdt_engine *e, nof_idx t, int i)
{
    return e->k->neighbor(e->dt, 3 * t + (i + 1) % 3) / 3;
}

/* ---- set-up ---- */

/* Vertices where two locked edges meet at less than 90 degrees get concentric shells. */
static int mark_shells(bmcdt_engine *e)
{
    const nof_predicates *pr = e->h->pred;
    nof_idx n = e->k->locked_edges(e->dt, NULL, NULL, 0);
    nof_idx nv = e->k->nvertices(e->dt);
    nof_idx *ab = malloc(2 * (size_t)(n + 1) * sizeof *ab);
    nof_idx *start = calloc((size_t)nv + 2, sizeof *start);
    nof_idx *other = malloc(2 * (size_t)(n + 1) * sizeof *other);
    int rc = ab && start && other ? 0 : NOF_ENOMEM;
    if (rc == 0) {
        e->k->locked_edges(e->dt, ab, NULL, n);
        for (nof_idx j = 0; j < 2 * n; j++)
            start[ab[j] + 2]++;
        for (nof_idx v = 0; v < nv; v++)
            start[v + 2] += start[v + 1];
        for (nof_idx j = 0; j < n; j++) {
            other[start[ab[2 * j] + 1]++] = ab[2 * j + 1];
            other[start[ab[2 * j + 1] + 1]++] = ab[2 * j];
        }
        for (nof_idx v = 0; v < nv; v++)
            for (nof_idx p = start[v]; p < start[v + 1] && !e->shell[v]; p++)
                for (nof_idx q = p + 1; q < start[v + 1]; q++)
                    /* v outside the diametral circle of its two neighbours: angle < 90 */
                    if (pr->in_diametral(2, xy_of(e, other[p]), xy_of(e, other[q]), xy_of(e, v)) < 0) {
                        e->shell[v] = 1;
                        break;
                    }
    }
    free(ab);
    free(start);
    free(other);
    return rc ? e->h->fail(e->st, rc, "out of memory marking small angles") : 0;
}

/* The constrained DT of the mesh's points and locked entities without the kernel's
 * bounding box.  A fallback: import_mesh's segment recovery fails (NOF_EALGO, "lost
 * crossing edge" at a box corner) on a few layered meshes; remove this once it does not. */
static int triangulate_without_box(bmcdt_engine *e, const nof_mesh *m)
{
    const nof_dt2_api *k = e->k;
    if (e->dt)
        k->destroy(e->dt);
    e->dt = k->create();
    nof_idx *vof = malloc((size_t)(m->np + 1) * sizeof *vof);
    if (!e->dt || !vof) {
        free(vof);
        return e->h->fail(e->st, NOF_ENOMEM, "out of memory triangulating %d points", (int)m->np);
    }
    int rc = k->insert_points(e->dt, m->xyz, m->np, vof);
    for (nof_idx j = 0; j < m->nb && rc == 0; j++)
        if (vof[m->bverts[2 * j]] != vof[m->bverts[2 * j + 1]])
            rc = k->insert_segment(e->dt, vof[m->bverts[2 * j]], vof[m->bverts[2 * j + 1]], (int32_t)j);
    free(vof);
    return rc ? kernel_fail(e, rc, "triangulating the layered mesh") : 0;
}

int bmcdt_engine_init(bmcdt_engine *e, const nof_host *h, nof_stage *st, const nof_mesh *m,
                      double margin, nof_idx max_points)
{
    memset(e, 0, sizeof *e);
    e->h = h;
    e->st = st;
    e->k = h->dt2;
    e->margin = margin;
    e->max_points = max_points;
    e->np0 = m->np;
    if (!e->k)
        return h->fail(st, NOF_EUNSUP, "the host has no 2D Delaunay kernel");
    char msg[512];
    /* every entity is a constraint: geometry read from a mesh file carries no lock bit,
     * and export replaces the entities by the locked edges */
    int rc = e->k->import_mesh(m, 0, &e->dt, msg, sizeof msg);
    if (rc == NOF_EALGO) {
        h->log(st, NOF_LOG_DEBUG, "import_mesh: %s; triangulating without its bounding box", msg);
        rc = triangulate_without_box(e, m);
        if (rc)
            return rc;
    } else if (rc) {
        return h->fail(st, rc, "triangulating the layered mesh: %s", msg);
    }
    nof_idx nflips = 0;
    if ((rc = e->k->make_delaunay(e->dt, &nflips)))
        return kernel_fail(e, rc, "edge flips");
    e->ntags = m->nb;
    e->tag_flags = malloc((size_t)(m->nb + 1) * sizeof *e->tag_flags);
    e->tag_layer = malloc((size_t)(m->nb + 1) * sizeof *e->tag_layer);
    if (!e->tag_flags || !e->tag_layer)
        return h->fail(st, NOF_ENOMEM, "out of memory for %d boundary entities", (int)m->nb);
    int32_t maxlayer = -1;
    for (nof_idx j = 0; j < m->nb; j++) {
        e->tag_flags[j] = m->bflags[j];
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        int32_t la = m->layer ? m->layer[a] : NOF_LAYER_NONE, lb = m->layer ? m->layer[b] : NOF_LAYER_NONE;
        e->tag_layer[j] = (m->bflags[j] & NOF_BF_GEOMETRY) ? NOF_LAYER_NONE
                          : la != NOF_LAYER_NONE ? la : lb;
        if (e->tag_layer[j] > maxlayer)
            maxlayer = e->tag_layer[j];
    }
    e->nlayer_slots = maxlayer + 1;
    e->layer_split = calloc((size_t)e->nlayer_slots + 1, 1);
    if (!e->layer_split || (rc = grow_vertices(e)))
        return rc ? rc : h->fail(st, NOF_ENOMEM, "out of memory");
    for (nof_idx v = 0; v < m->np; v++)
        e->layer[v] = m->layer ? m->layer[v] : NOF_LAYER_NONE;
    return mark_shells(e);
}

void bmcdt_engine_free(bmcdt_engine *e)
{
    if (e->dt) {
        e->k->cavity_free(&e->cav);
        e->k->destroy(e->dt);
    }
    free(e->tag_flags);
    free(e->tag_layer);
    free(e->shell);
    free(e->layer);
    free(e->layer_split);
    free(e->queue);
    free(e->fresh);
    free(e->given_up);
    memset(e, 0, sizeof *e);
}

int bmcdt_engine_label(bmcdt_engine *e, const nof_mesh *m)
{
    const nof_dt2_api *k = e->k;
    nof_idx n = k->locked_edges(e->dt, NULL, NULL, 0);
    nof_idx *ab = malloc(2 * (size_t)(n + 1) * sizeof *ab);
    int32_t *tags = malloc((size_t)(n + 1) * sizeof *tags);
    int rc = ab && tags ? 0 : e->h->fail(e->st, NOF_ENOMEM, "out of memory labelling regions");
    if (rc == 0)
        k->locked_edges(e->dt, ab, tags, n);
    /* front edges lie inside regions: they must not stop the flood */
    for (nof_idx j = 0; j < n && rc == 0; j++)
        if (!tag_is_geometry(e, tags[j]) && (rc = k->unlock_edge(e->dt, ab[2 * j], ab[2 * j + 1])))
            rc = kernel_fail(e, rc, "labelling regions");
    nof_idx unused = 0;
    if (rc == 0 && (rc = k->label_regions(e->dt, 1, m->seed_xyz, m->seed_region, m->nseeds,
                                          m->nseeds ? NOF_NONE : 0, &unused)))
        rc = kernel_fail(e, rc, "labelling regions");
    for (nof_idx j = 0; j < n && rc == 0; j++)
        if (!tag_is_geometry(e, tags[j]) &&
            (rc = k->lock_edge(e->dt, ab[2 * j], ab[2 * j + 1], tags[j])))
            rc = kernel_fail(e, rc, "labelling regions");
    free(ab);
    free(tags);
    if (rc == 0) {
        e->labelled = 1;
        if (unused)
            e->h->log(e->st, NOF_LOG_WARN, "%d region seeds labelled no triangle", (int)unused);
    }
    return rc;
}

/* ---- the work lists ---- */

static int queue_edge(bmcdt_engine *e, nof_idx a, nof_idx b)
{
    return push_pair(&e->queue, &e->nqueue, &e->qcap, a, b)
               ? e->h->fail(e->st, NOF_ENOMEM, "out of memory queueing edges") : 0;
}

/* Queues the locked edges of the triangles around v: every triangle an insertion or a
 * flip made has the new vertex, so these are the only edges whose apexes changed. */
static int queue_star(bmcdt_engine *e, nof_idx v)
{
    const nof_dt2_api *k = e->k;
    nof_idx t0 = k->vertex_triangle(e->dt, v), t = t0;
    if (t0 < 0)
        return 0;
    nof_idx guard = 0;
    do {
        int i = index_in(e, t, v);
        if (i < 0 || ++guard > 100000)
            return e->h->fail(e->st, NOF_EALGO, "broken vertex star at point %d", (int)v);
        for (int j = 0; j < 3; j++) {
            if (j == (i + 1) % 3) /* the edge shared with the next triangle: seen there */
                continue;
            int32_t tag, fwd;
            if (!k->edge_locked(e->dt, 3 * t + j, &tag, &fwd))
                continue;
            nof_idx a = k->tri_vertex(e->dt, t, (j + 1) % 3), b = k->tri_vertex(e->dt, t, (j + 2) % 3);
            if (a >= 0 && b >= 0) {
                int rc = queue_edge(e, a, b);
                if (rc)
                    return rc;
            }
        }
        t = star_next(e, t, i);
    } while (t != t0);
    return 0;
}

static int is_given_up(const bmcdt_engine *e, nof_idx a, nof_idx b)
{
    for (size_t i = 0; i < e->ngiven_up; i++)
        if ((e->given_up[2 * i] == a && e->given_up[2 * i + 1] == b) ||
            (e->given_up[2 * i] == b && e->given_up[2 * i + 1] == a))
            return 1;
    return 0;
}

/* ---- splitting ---- */

/* Bookkeeping of a new vertex v on the locked edge of `tag`. */
static int note_split(bmcdt_engine *e, nof_idx v, int32_t tag, int kinked)
{
    int rc = grow_vertices(e);
    if (rc || (rc = push_fresh(e, v)))
        return rc;
    e->counts.points++;
    e->counts.kinks += kinked;
    if (tag_is_geometry(e, tag)) {
        e->counts.on_geometry++;
    } else {
        e->counts.on_fronts++;
        int32_t l = tag >= 0 && tag < e->ntags ? e->tag_layer[tag] : NOF_LAYER_NONE;
        e->layer[v] = l;
        if (l >= 0 && l < e->nlayer_slots)
            e->layer_split[l] = 1;
    }
    return queue_star(e, v);
}

/* 1 when x splits a-b into counter-clockwise triangles on the side of apex c (the
 * kernel's condition for insert_on_edge; an infinite apex accepts anything). */
static int splits_side(const bmcdt_engine *e, nof_idx c, nof_idx a, nof_idx b, const double *x)
{
    if (c < 0)
        return 1;
    const double *pc = xy_of(e, c);
    return e->h->pred->orient2d(pc, xy_of(e, a), x) > 0 && e->h->pred->orient2d(pc, x, xy_of(e, b)) > 0;
}

/* Inserts x as the new vertex splitting locked edge a-b, topologically (the kernel's
 * insert_on_edge: a point rounded off the line still splits the edge, both pieces keep
 * the constraint).  When an apex is almost on the line of a-b (a sliver next to an
 * earlier kink) the rounded x can fall on its wrong side, and on the hull it must not
 * stick out: x is then pushed a few ulps away from that side.  *placed = 0 when no such x splits the edge. */
static int place_on_edge(bmcdt_engine *e, nof_idx a, nof_idx b, const double *x0, int *placed)
{
    const nof_dt2_api *k = e->k;
    *placed = 0;
    nof_idx h = k->find_edge(e->dt, a, b);
    int32_t tag, fwd;
    if (h < 0 || !k->edge_locked(e->dt, h, &tag, &fwd))
        return 0;
    nof_idx h2 = k->neighbor(e->dt, h);
    const nof_idx c = k->tri_vertex(e->dt, h / 3, (int)(h % 3)), d = k->tri_vertex(e->dt, h2 / 3, (int)(h2 % 3));
    const double *pa = xy_of(e, a), *pb = xy_of(e, b);
    /* the left normal of a->b: towards c */
    const double nx = -(pb[1] - pa[1]), ny = pb[0] - pa[0], nn = fmax(fabs(nx), fabs(ny));
    double x[2] = {x0[0], x0[1]};
    for (int nudge = 0; nudge <= 8; nudge++) {
        /* on the convex hull x must not leave it: the later pieces of the same straight
         * hull line would see it as an almost collinear apex outside */
        const double side = c < 0 || d < 0 ? e->h->pred->orient2d(pa, pb, x) : 0;
        const int ok_c = splits_side(e, c, a, b, x) && !(c < 0 && side > 0),
                  ok_d = splits_side(e, d, b, a, x) && !(d < 0 && side < 0);
        if (ok_c && ok_d)
            break;
        if ((!ok_c && !ok_d) || nudge == 8)
            return 0;
        const double sgn = ok_c ? 1 : -1; /* away from the failing apex */
        if (fabs(nx) >= 0.25 * nn)
            x[0] = nextafter(x[0], sgn * nx > 0 ? HUGE_VAL : -HUGE_VAL);
        if (fabs(ny) >= 0.25 * nn)
            x[1] = nextafter(x[1], sgn * ny > 0 ? HUGE_VAL : -HUGE_VAL);
    }
    const int kinked = e->h->pred->orient2d(pa, pb, x) != 0; /* pa, pb die with the insertion */
    nof_dt2_insert_info info;
    int rc = k->insert_on_edge(e->dt, a, b, x, &info);
    if (rc == NOF_EGEOM)
        return 0;
    if (rc)
        return kernel_fail(e, rc, "inserting a split point");
    *placed = 1;
    return note_split(e, info.vertex, tag, kinked);
}

/* The leg at layer point v towards the layer `layer`: the edge from v to a vertex of that
 * layer most nearly normal to the unit front direction u, if it is at least 30 degrees off
 * the front.  1 when found (*leg = that vertex minus v). */
static int leg_towards(const bmcdt_engine *e, nof_idx v, int32_t layer, const double u[2],
                       double leg[2])
{
    const nof_dt2_api *k = e->k;
    const nof_idx t0 = k->vertex_triangle(e->dt, v);
    if (t0 < 0)
        return 0;
    const double *pv = xy_of(e, v);
    double best = 0.5; /* sine of the angle to the front */
    int found = 0;
    nof_idx t = t0, guard = 0;
    do {
        const int i = index_in(e, t, v);
        if (i < 0 || ++guard > 1000)
            return 0;
        const nof_idx w = k->tri_vertex(e->dt, t, (i + 1) % 3);
        if (w >= 0 && bmcdt_engine_vertex_layer(e, w) == layer) {
            const double *pw = xy_of(e, w), d[2] = {pw[0] - pv[0], pw[1] - pv[1]};
            const double len = hypot(d[0], d[1]), sine = len > 0 ? fabs(u[0] * d[1] - u[1] * d[0]) / len : 0;
            if (sine > best) {
                best = sine;
                leg[0] = d[0];
                leg[1] = d[1];
                found = 1;
            }
        }
        t = star_next(e, t, i);
    } while (t != t0);
    return found;
}

/* Where on front edge a-b the leg to its intruder q (a point of the neighbouring layer, at
 * parameter t0 of its projection) lands when it leans like the legs at a and b towards q's
 * layer, interpolated: layer quadrilaterals stay parallelograms whose Delaunay diagonal
 * splits the obtuse corners, while the perpendicular projection leaves an angle of 90
 * degrees plus the bend between the two fronts (obtuse about every second time).  t0 when
 * neither end has such a leg. */
static double leaning_split(const bmcdt_engine *e, nof_idx a, nof_idx b, nof_idx q, double t0)
{
    const int32_t lq = bmcdt_engine_vertex_layer(e, q);
    if (lq == NOF_LAYER_NONE || lq == bmcdt_engine_vertex_layer(e, a) ||
        lq == bmcdt_engine_vertex_layer(e, b))
        return t0;
    const double *pa = xy_of(e, a), *pb = xy_of(e, b), *pq = xy_of(e, q);
    const double len = hypot(pb[0] - pa[0], pb[1] - pa[1]);
    const double u[2] = {(pb[0] - pa[0]) / len, (pb[1] - pa[1]) / len}, n[2] = {-u[1], u[0]};
    const double hq = (pq[0] - pa[0]) * n[0] + (pq[1] - pa[1]) * n[1];
    double tan_sum = 0, weight = 0, leg[2];
    const nof_idx end[2] = {a, b};
    for (int s = 0; s < 2; s++) {
        if (!leg_towards(e, end[s], lq, u, leg))
            continue;
        const double across = leg[0] * n[0] + leg[1] * n[1];
        if (across * hq <= 0) /* a leg to the other side */
            continue;
        const double w = s == 0 ? 1 - t0 : t0;
        tan_sum += w * (leg[0] * u[0] + leg[1] * u[1]) / across;
        weight += w;
    }
    if (!(weight > 0))
        return t0;
    const double lean = tan_sum / weight;
    if (!(fabs(lean) < 1)) /* steeper than 45 degrees: no leg of a layer */
        return t0;
    return t0 - hq * lean / len;
}

/* The point of a-b to split at: the projection of `toward` (NULL: midpoint), or for a front
 * edge intruded by the layer point `lean_from` the point where the leg from it leans like
 * its neighbours (leaning_split); the midpoint when that is within the margin of an end, on
 * a power-of-two shell next to a small angle.  The parameter t of a + t (b - a) stays in
 * [margin, 1 - margin]: one doubling or halving brings a power of two into that range since
 * margin <= 1/3. */
static void split_point(const bmcdt_engine *e, nof_idx a, nof_idx b, const double *toward,
                        nof_idx lean_from, double x[2])
{
    const double *pa = xy_of(e, a), *pb = xy_of(e, b);
    const double dx = pb[0] - pa[0], dy = pb[1] - pa[1], len2 = dx * dx + dy * dy;
    double t = 0.5;
    if (toward) {
        t = ((toward[0] - pa[0]) * dx + (toward[1] - pa[1]) * dy) / len2;
        if (lean_from != NOF_NONE) {
            const double tl = leaning_split(e, a, b, lean_from, t);
            if (tl >= e->margin && tl <= 1 - e->margin)
                t = tl;
        }
        if (!(t >= e->margin && t <= 1 - e->margin))
            t = 0.5;
    }
    const nof_idx near = t <= 0.5 ? a : b;
    if (e->shell[near]) {
        const double len = sqrt(len2), d = (near == a ? t : 1 - t) * len;
        double p2 = exp2(round(log2(d)));
        if (p2 < e->margin * len)
            p2 *= 2;
        if (p2 > (1 - e->margin) * len)
            p2 /= 2;
        t = near == a ? p2 / len : 1 - p2 / len;
    }
    x[0] = pa[0] + t * dx;
    x[1] = pa[1] + t * dy;
}

/* Splits locked edge a-b (split_point: towards `toward`, leaning from the intruding vertex
 * lean_from of a front edge, NOF_NONE for none); *split = 1 when it was split. */
static int split_locked(bmcdt_engine *e, nof_idx a, nof_idx b, const double *toward,
                        nof_idx lean_from, int *split)
{
    *split = 0;
    nof_idx h = e->k->find_edge(e->dt, a, b);
    int32_t tag = NOF_NONE;
    if (h < 0 || !e->k->edge_locked(e->dt, h, &tag, NULL))
        return 0;
    if (e->k->nvertices(e->dt) >= e->max_points)
        return e->h->fail(e->st, NOF_EALGO,
                          "point budget of %d exhausted while restoring the BMCD (%d points "
                          "added); raise max_points", (int)e->max_points, (int)e->counts.points);
    double x[2];
    split_point(e, a, b, toward, tag_is_geometry(e, tag) ? NOF_NONE : lean_from, x);
    int rc = place_on_edge(e, a, b, x, split);
    if (rc == 0 && !*split && toward) { /* the projection failed: the midpoint */
        split_point(e, a, b, NULL, NOF_NONE, x);
        rc = place_on_edge(e, a, b, x, split);
    }
    return rc;
}

/* Does the locked edge a-b violate the BMCD?  *intruder: the apex most inside its
 * diametral circle (NOF_NONE if none). */
static int edge_violates(const bmcdt_engine *e, nof_idx a, nof_idx b, nof_idx *intruder)
{
    const nof_dt2_api *k = e->k;
    *intruder = NOF_NONE;
    nof_idx h = k->find_edge(e->dt, a, b);
    int32_t tag, fwd;
    if (h < 0 || !k->edge_locked(e->dt, h, &tag, &fwd))
        return 0;
    const double *pa = xy_of(e, a), *pb = xy_of(e, b);
    nof_idx h2 = k->neighbor(e->dt, h);
    const nof_idx apex[2] = {k->tri_vertex(e->dt, h / 3, (int)(h % 3)),
                             k->tri_vertex(e->dt, h2 / 3, (int)(h2 % 3))};
    double best = HUGE_VAL;
    for (int s = 0; s < 2; s++) {
        if (apex[s] < 0)
            continue;
        const double *q = xy_of(e, apex[s]);
        if (e->h->pred->in_diametral(2, pa, pb, q) > 0) {
            double pw = (q[0] - pa[0]) * (q[0] - pb[0]) + (q[1] - pa[1]) * (q[1] - pb[1]);
            if (pw < best) {
                best = pw;
                *intruder = apex[s];
            }
        }
    }
    if (!k->edge_is_delaunay(e->dt, h))
        return 1;
    return tag_is_geometry(e, tag) && *intruder != NOF_NONE;
}

static int drain_queue(bmcdt_engine *e)
{
    while (e->nqueue > 0) {
        e->nqueue--;
        nof_idx a = e->queue[2 * e->nqueue], b = e->queue[2 * e->nqueue + 1], q;
        if (!edge_violates(e, a, b, &q) || is_given_up(e, a, b))
            continue;
        double toward[2];
        if (q != NOF_NONE)
            memcpy(toward, xy_of(e, q), sizeof toward);
        int split = 0, rc = split_locked(e, a, b, q != NOF_NONE ? toward : NULL, q, &split);
        if (rc)
            return rc;
        if (!split) {
            if (push_pair(&e->given_up, &e->ngiven_up, &e->gcap, a, b))
                return e->h->fail(e->st, NOF_ENOMEM, "out of memory");
            e->counts.unsplittable++;
        }
    }
    return 0;
}

/* Re-queues every locked edge that still violates; returns how many (or a failure). */
static nof_idx sweep(bmcdt_engine *e)
{
    nof_idx n = e->k->locked_violations(e->dt, NULL, 0);
    if (n == 0)
        return 0;
    nof_dt2_violation *v = malloc((size_t)n * sizeof *v);
    if (!v)
        return e->h->fail(e->st, NOF_ENOMEM, "out of memory checking locked edges");
    e->k->locked_violations(e->dt, v, n);
    nof_idx queued = 0;
    for (nof_idx i = 0; i < n; i++) {
        nof_idx q;
        if (is_given_up(e, v[i].a, v[i].b) || !edge_violates(e, v[i].a, v[i].b, &q))
            continue;
        if (queue_edge(e, v[i].a, v[i].b)) {
            free(v);
            return NOF_ENOMEM;
        }
        queued++;
    }
    free(v);
    return queued;
}

int bmcdt_engine_restore(bmcdt_engine *e)
{
    for (;;) {
        int rc = drain_queue(e);
        if (rc)
            return rc;
        nof_idx q = sweep(e);
        if (q < 0)
            return (int)q;
        if (q == 0)
            return 0;
    }
}

int bmcdt_engine_restore_all(bmcdt_engine *e)
{
    nof_idx n = e->k->locked_edges(e->dt, NULL, NULL, 0);
    nof_idx *ab = malloc(2 * (size_t)(n + 1) * sizeof *ab);
    if (!ab)
        return e->h->fail(e->st, NOF_ENOMEM, "out of memory listing locked edges");
    e->k->locked_edges(e->dt, ab, NULL, n);
    int rc = 0;
    /* queued in reverse, so the stack examines them in the kernel's order */
    for (nof_idx j = n - 1; j >= 0 && rc == 0; j--)
        rc = queue_edge(e, ab[2 * j], ab[2 * j + 1]);
    free(ab);
    return rc ? rc : bmcdt_engine_restore(e);
}

int bmcdt_engine_split_edge(bmcdt_engine *e, nof_idx a, nof_idx b, const double *toward,
                            int *split)
{
    int rc = split_locked(e, a, b, toward, NOF_NONE, split);
    return rc ? rc : drain_queue(e);
}

/* ---- placing a refinement point ---- */

/* Walks the straight line from the centroid of `from` to x.  Returns the first locked
 * half-edge it crosses (*crossed = 1), or the triangle containing x (*crossed = 0);
 * NOF_NONE when the walk leaves the triangulation or gets stuck in a degeneracy. */
static nof_idx walk_to(const bmcdt_engine *e, nof_idx from, const double *x, int *crossed)
{
    const nof_dt2_api *k = e->k;
    const nof_predicates *pr = e->h->pred;
    *crossed = 0;
    const double *p[3];
    for (int i = 0; i < 3; i++)
        p[i] = xy_of(e, k->tri_vertex(e->dt, from, i));
    const double c0[2] = {(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
    for (int i = 0; i < 3; i++)
        if (pr->orient2d(p[(i + 1) % 3], p[(i + 2) % 3], c0) <= 0)
            return from; /* a sliver whose centroid rounds out: treat x as visible */
    nof_idx t = from;
    for (nof_idx steps = 0; steps < 4 * k->ntriangles(e->dt) + 8; steps++) {
        if (k->is_infinite(e->dt, t))
            return NOF_NONE;
        int exit = -1;
        for (int j = 0; j < 3 && exit < 0; j++) {
            const double *u = xy_of(e, k->tri_vertex(e->dt, t, (j + 1) % 3)),
                         *w = xy_of(e, k->tri_vertex(e->dt, t, (j + 2) % 3));
            if (pr->orient2d(u, w, x) >= 0)
                continue; /* x is not beyond this edge */
            double ou = pr->orient2d(c0, x, u), ow = pr->orient2d(c0, x, w);
            if (ou <= 0 && ow >= 0 && !(ou == 0 && ow == 0))
                exit = j;
        }
        if (exit < 0) {
            for (int j = 0; j < 3; j++) {
                const double *u = xy_of(e, k->tri_vertex(e->dt, t, (j + 1) % 3)),
                             *w = xy_of(e, k->tri_vertex(e->dt, t, (j + 2) % 3));
                if (pr->orient2d(u, w, x) < 0)
                    return NOF_NONE; /* x is beyond, but the line misses: degenerate */
            }
            return t; /* x inside or on t */
        }
        if (k->edge_locked(e->dt, 3 * t + exit, NULL, NULL)) {
            *crossed = 1;
            return 3 * t + exit;
        }
        t = k->neighbor(e->dt, 3 * t + exit) / 3;
    }
    return NOF_NONE;
}

int bmcdt_engine_place(bmcdt_engine *e, const double *xy, nof_idx from, int *what,
                       nof_idx *vertex)
{
    const nof_dt2_api *k = e->k;
    *what = BMCDT_REJECTED;
    *vertex = NOF_NONE;
    int crossed, split = 0, rc;
    nof_idx r = walk_to(e, from, xy, &crossed);
    if (r < 0)
        return 0;
    if (crossed) {
        nof_idx a = k->tri_vertex(e->dt, r / 3, (int)(r % 3 + 1) % 3),
                b = k->tri_vertex(e->dt, r / 3, (int)(r % 3 + 2) % 3);
        if ((rc = bmcdt_engine_split_edge(e, a, b, xy, &split)))
            return rc;
        *what = split ? BMCDT_SPLIT : BMCDT_REJECTED;
        return 0;
    }
    if ((rc = k->cavity(e->dt, xy, r, &e->cav)))
        return kernel_fail(e, rc, "cavity of a refinement point");
    if (e->cav.where == NOF_DT2_ON_VERTEX || e->cav.where == NOF_DT2_OUTSIDE)
        return 0;
    nof_idx sa = e->cav.split_a, sb = e->cav.split_b;
    if (sa == NOF_NONE) { /* the locked cavity edge whose diametral circle holds xy most */
        double best = HUGE_VAL;
        for (nof_idx i = 0; i < e->cav.nedge; i++) {
            nof_idx g = e->cav.edge[i];
            if (!k->edge_locked(e->dt, g, NULL, NULL))
                continue;
            nof_idx a = k->tri_vertex(e->dt, g / 3, (int)(g % 3 + 1) % 3),
                    b = k->tri_vertex(e->dt, g / 3, (int)(g % 3 + 2) % 3);
            if (a < 0 || b < 0)
                continue;
            const double *pa = xy_of(e, a), *pb = xy_of(e, b);
            if (e->h->pred->in_diametral(2, pa, pb, xy) <= 0)
                continue;
            double pw = ((xy[0] - pa[0]) * (xy[0] - pb[0]) + (xy[1] - pa[1]) * (xy[1] - pb[1])) /
                        ((pb[0] - pa[0]) * (pb[0] - pa[0]) + (pb[1] - pa[1]) * (pb[1] - pa[1]));
            if (pw < best) {
                best = pw;
                sa = a;
                sb = b;
            }
        }
    }
    if (sa != NOF_NONE) {
        if ((rc = bmcdt_engine_split_edge(e, sa, sb, xy, &split)))
            return rc;
        *what = split ? BMCDT_SPLIT : BMCDT_REJECTED;
        return 0;
    }
    if (k->nvertices(e->dt) >= e->max_points)
        return 0;
    nof_dt2_insert_info info;
    if ((rc = k->insert(e->dt, xy, r, &info)))
        return kernel_fail(e, rc, "inserting a refinement point");
    if (info.where == NOF_DT2_ON_VERTEX)
        return 0;
    if ((rc = grow_vertices(e)) || (rc = push_fresh(e, info.vertex)) ||
        (rc = queue_star(e, info.vertex)) || (rc = drain_queue(e)))
        return rc;
    *what = BMCDT_INSERTED;
    *vertex = info.vertex;
    return 0;
}

/* ---- results ---- */

void bmcdt_engine_front_kept(const bmcdt_engine *e, const nof_mesh *m, nof_idx *fronts,
                             nof_idx *kept)
{
    *fronts = *kept = 0;
    for (nof_idx j = 0; j < m->nb && j < e->ntags; j++) {
        if (!(m->bflags[j] & NOF_BF_FRONT) || (m->bflags[j] & NOF_BF_GEOMETRY))
            continue;
        (*fronts)++;
        nof_idx h = e->k->find_edge(e->dt, m->bverts[2 * j], m->bverts[2 * j + 1]);
        *kept += h >= 0;
    }
}

int32_t bmcdt_engine_layers_disturbed(const bmcdt_engine *e)
{
    int32_t n = 0;
    for (int32_t l = 0; l < e->nlayer_slots; l++)
        n += e->layer_split[l];
    return n;
}

int bmcdt_engine_export(bmcdt_engine *e, nof_mesh *m)
{
    nof_idx np_old = m->np;
    int rc = e->k->export_mesh(e->dt, m, NOF_DT2_EXPORT_BOUNDARY);
    if (rc)
        return kernel_fail(e, rc, "writing the triangulation to the mesh");
    for (nof_idx v = np_old; v < m->np && v < e->vcap; v++)
        m->layer[v] = e->layer[v];
    return 0;
}
