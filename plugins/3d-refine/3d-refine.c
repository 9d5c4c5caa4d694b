/* 3d-refine (thesis 4.6, 3D-Refine): bisection of the edges longer than their region's
 * maxedgelength, each midpoint inserted with the constrained Delaunay kernel (CDK,
 * Algorithm 4.3) so that no locked (surface) face is crossed.
 *
 * Only edges inside a region are bisected: the surface's edges already have their length
 * from the surface stages (3d-surface, 3d-deltri with hglob, whose hglob the host caps by
 * the regions' maxedgelength), and a midpoint there would have to lie exactly on a locked
 * face, which a rounded midpoint of a sloped edge does not.  An edge inside a region has
 * its interior inside the region, so its midpoint is never on a constraint.
 *
 * Rounds: every round collects the long edges, longest first, and bisects those still
 * present; the tetrahedra around the edge that contain the rounded midpoint are the CDK's
 * seeds, so no point location walk is needed.  The CDK may leave faces locally
 * non-Delaunay (its cavity does not cross constraints and is shrunk to a star): they are
 * counted and reported; 3d-bmcdt restores the BMCDT afterwards.
 *
 * A midpoint inside the equatorial sphere of a surface triangle that is not axis-aligned
 * (the exact strips 3d-surface makes of sloped facets) is not inserted: 3d-bmcdt could
 * repair it only by a rounded point off that plane, after which every edge around it is a
 * fold.  Such edges may stay long (reported, with a warning when a round gets stuck).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/delaunay3d.h>
#include <noffset/noffset.h>

enum { P_MAXPOINTS, P_MAXROUNDS };

static const nof_param_decl params[] = {
    [P_MAXPOINTS] = {"maxpoints", NOF_PT_INT, "", .def = 5000000, .min = 0, .max = 1e9,
                     .doc = "budget of inserted points; when it is exhausted the stage warns "
                            "and stops with a valid mesh, reporting the edges left too long"},
    [P_MAXROUNDS] = {"maxrounds", NOF_PT_INT, "", .def = 60, .min = 1, .max = 10000,
                     .doc = "bound on the bisection rounds (each halves the longest edges)"},
};

typedef struct long_edge {
    nof_idx a, b;
    double len2;
    uint32_t surface; /* 1: on a locked or boundary face in some tetrahedron */
    int32_t region;
} long_edge;

typedef struct refine3d {
    const nof_host *h;
    nof_stage *st;
    nof_dt3 *dt;
    double *lmax;   /* maxedgelength per region id - rmin, HUGE_VAL for none */
    int32_t rmin, rmax;
    long_edge *e;
    size_t ne, cap;
} refine3d;

static const int tet_edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

static double region_lmax(const refine3d *r, int32_t region)
{
    if (region < r->rmin || region > r->rmax)
        return HUGE_VAL;
    return r->lmax[region - r->rmin];
}

static int cmp_edge_ids(const void *x, const void *y)
{
    const long_edge *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return p->b < q->b ? -1 : p->b > q->b;
}

static int cmp_edge_length(const void *x, const void *y)
{
    const long_edge *p = x, *q = y;
    if (p->len2 != q->len2)
        return p->len2 > q->len2 ? -1 : 1;
    return cmp_edge_ids(x, y); /* deterministic order among equal lengths */
}

static double dist2(const double *p, const double *q)
{
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
           (p[2] - q[2]) * (p[2] - q[2]);
}

/* The edges of the tetrahedralisation longer than their region's maxedgelength, each once
 * (an occurrence on a locked or boundary face marks it as a surface edge), longest first.
 * *nsurface counts the long surface edges, which are left alone. */
static int collect_long_edges(refine3d *r, size_t *nsurface)
{
    const nof_host *h = r->h;
    nof_idx nslots = h->dt3->tet_slots(r->dt);
    r->ne = 0;
    for (nof_idx t = 0; t < nslots; t++) {
        nof_idx v[4], n[4];
        uint32_t lock;
        if (h->dt3->tet(r->dt, t, v, n, &lock))
            continue;
        int32_t region = h->dt3->tet_region(r->dt, t);
        double l = region_lmax(r, region);
        if (l == HUGE_VAL)
            continue;
        for (int k = 0; k < 6; k++) {
            int i = tet_edges[k][0], j = tet_edges[k][1];
            double len2 = dist2(h->dt3->point(r->dt, v[i]), h->dt3->point(r->dt, v[j]));
            if (!(len2 > l * l))
                continue;
            /* the two faces at edge (i, j) are the ones opposite the other two vertices */
            uint32_t surface = 0;
            for (int f = 0; f < 4; f++)
                if (f != i && f != j && (((lock >> f) & 1u) || n[f] == NOF_NONE))
                    surface = 1;
            if (r->ne == r->cap) {
                size_t cap = r->cap ? 2 * r->cap : 1024;
                long_edge *q = realloc(r->e, cap * sizeof *q);
                if (!q)
                    return NOF_ENOMEM;
                r->e = q;
                r->cap = cap;
            }
            nof_idx a = v[i] < v[j] ? v[i] : v[j], b = v[i] < v[j] ? v[j] : v[i];
            r->e[r->ne++] = (long_edge){a, b, len2, surface, region};
        }
    }
    if (r->ne == 0) { /* (qsort must not see the NULL of an empty list) */
        *nsurface = 0;
        return 0;
    }
    qsort(r->e, r->ne, sizeof *r->e, cmp_edge_ids);
    size_t m = 0;
    for (size_t i = 0; i < r->ne; i++) {
        if (m && !cmp_edge_ids(&r->e[i], &r->e[m - 1]))
            r->e[m - 1].surface |= r->e[i].surface;
        else
            r->e[m++] = r->e[i];
    }
    *nsurface = 0;
    size_t k = 0;
    for (size_t i = 0; i < m; i++) {
        if (r->e[i].surface)
            ++*nsurface;
        else
            r->e[k++] = r->e[i];
    }
    r->ne = k;
    qsort(r->e, r->ne, sizeof *r->e, cmp_edge_length);
    return 0;
}

/* Does the closure of tetrahedron v contain x? */
static int tet_contains(const nof_host *h, const nof_dt3 *dt, const nof_idx v[4], const double *x)
{
    const double *p[4];
    for (int i = 0; i < 4; i++)
        p[i] = h->dt3->point(dt, v[i]);
    for (int f = 0; f < 4; f++) {
        const double *q[4] = {p[0], p[1], p[2], p[3]};
        q[f] = x;
        if (h->pred->orient3d(q[0], q[1], q[2], q[3]) < 0)
            return 0;
    }
    return 1;
}

/* The tetrahedra around the interior edge (a, b) whose closure contains x: the seeds of
 * the CDK for the edge's midpoint.  Returns their number (0 when the edge is gone). */
static int32_t edge_seeds(refine3d *r, nof_idx a, nof_idx b, const double *x, nof_idx *seeds,
                          int32_t maxseeds)
{
    const nof_host *h = r->h;
    nof_idx t0;
    if (h->dt3->find_edge(r->dt, a, b, &t0) || t0 == NOF_NONE)
        return 0;
    int32_t ns = 0;
    nof_idx t = t0, prev = NOF_NONE;
    for (int32_t guard = 0; guard < maxseeds; guard++) {
        nof_idx v[4], n[4];
        if (h->dt3->tet(r->dt, t, v, n, NULL))
            break;
        if (tet_contains(h, r->dt, v, x))
            seeds[ns++] = t;
        int next = -1;
        for (int i = 0; i < 4; i++)
            if (v[i] != a && v[i] != b && n[i] != NOF_NONE && (n[i] >> 2) != prev) {
                next = i;
                break;
            }
        if (next < 0)
            break;
        prev = t;
        t = n[next] >> 2;
        if (t == t0)
            break;
    }
    return ns;
}

/* Would x intrude the equatorial sphere of a surface triangle that is not axis-aligned, or
 * the diametral sphere of one of its edges?
 * Such a triangle (a sloped strip of 3d-surface) can be split again only off its exact
 * plane, which makes every edge near it a fold; so x is not inserted there.  The surface
 * triangles whose sphere holds x are faces of tetrahedra whose circumsphere holds x (a
 * sphere through a Delaunay face's circle holds that face's equatorial half-ball on its
 * centre's side), found by a bounded search from the seeds over such tetrahedra. */
static int encroaches_sloped_surface(refine3d *r, const double *x, const nof_idx *seeds,
                                     int32_t nseeds, nof_idx *stack, int32_t maxstack)
{
    const nof_host *h = r->h;
    int32_t top = 0, seen = 0;
    for (int32_t i = 0; i < nseeds && top < maxstack; i++)
        stack[top++] = seeds[i];
    while (top > 0 && seen < maxstack) {
        nof_idx t = stack[--top], v[4], n[4];
        uint32_t lock;
        seen++;
        if (h->dt3->tet(r->dt, t, v, n, &lock))
            continue;
        const double *p[4];
        for (int i = 0; i < 4; i++)
            p[i] = h->dt3->point(r->dt, v[i]);
        for (int f = 0; f < 4; f++) {
            const double *q[3];
            for (int i = 0, k = 0; i < 4; i++)
                if (i != f)
                    q[k++] = p[i];
            if (((lock >> f) & 1u) || n[f] == NOF_NONE) {
                int axis_aligned = 0;
                for (int k = 0; k < 3; k++)
                    axis_aligned |= q[0][k] == q[1][k] && q[0][k] == q[2][k];
                if (axis_aligned)
                    continue;
                if (h->pred->in_equatorial(q[0], q[1], q[2], x) > 0)
                    return 1;
                for (int k = 0; k < 3; k++) /* its edges are folds: their diametral spheres */
                    if (h->pred->in_diametral(3, q[k], q[(k + 1) % 3], x) > 0)
                        return 1;
                continue;
            }
            /* go on into neighbours whose circumsphere holds x (cheap bound on the walk) */
            nof_idx u = n[f] >> 2, w[4];
            if (top < maxstack && !h->dt3->tet(r->dt, u, w, NULL, NULL)) {
                const double *pw[4];
                for (int i = 0; i < 4; i++)
                    pw[i] = h->dt3->point(r->dt, w[i]);
                int back = 0;
                for (int i = 0; i < top; i++)
                    back |= stack[i] == u;
                if (!back && h->pred->insphere(pw[0], pw[1], pw[2], pw[3], x) > 0)
                    stack[top++] = u;
            }
        }
    }
    return 0;
}

static int refine_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 3)
        return h->fail(st, NOF_EUNSUP, "3d-refine needs a 3D mesh");
    if (m->ne == 0)
        return h->fail(st, NOF_EINVAL, "3d-refine needs tetrahedra: run 3d-deltri before it");
    double t0 = h->wtime();
    refine3d r = {.h = h, .st = st};
    int rc = 0;
    /* maxedgelength per region id */
    r.rmin = INT32_MAX;
    r.rmax = INT32_MIN;
    for (nof_idx e = 0; e < m->ne; e++) {
        if (m->eregion[e] < r.rmin)
            r.rmin = m->eregion[e];
        if (m->eregion[e] > r.rmax)
            r.rmax = m->eregion[e];
    }
    if ((int64_t)r.rmax - r.rmin > 1000000)
        return h->fail(st, NOF_EINVAL, "region ids span more than 10^6 (%d .. %d)", (int)r.rmin,
                       (int)r.rmax);
    r.lmax = malloc((size_t)(r.rmax - r.rmin + 1) * sizeof *r.lmax);
    if (!r.lmax)
        return h->fail(st, NOF_ENOMEM, "out of memory");
    for (int32_t id = r.rmin; id <= r.rmax; id++) {
        nof_region_sizing rs;
        double l = HUGE_VAL;
        if (!h->sizing_region(st, id, &rs) && rs.maxedgelength > 0)
            l = rs.maxedgelength;
        r.lmax[id - r.rmin] = l;
    }
    r.dt = h->dt3->create();
    if (!r.dt) {
        free(r.lmax);
        return h->fail(st, NOF_ENOMEM, "out of memory");
    }
    if ((rc = h->dt3->from_mesh(r.dt, m))) {
        rc = h->fail(st, rc, "%s", h->dt3->error(r.dt));
        goto out;
    }
    int64_t budget = h->param_int(st, P_MAXPOINTS), added = 0, nondelaunay = 0, shrunk = 0;
    int maxrounds = (int)h->param_int(st, P_MAXROUNDS), round = 0;
    size_t nsurface = 0, left = 0;
    enum { MAXSEEDS = 4096 };
    enum { MAXWALK = 256 };
    nof_idx *seeds = malloc(MAXSEEDS * sizeof *seeds), walk[MAXWALK];
    int64_t kept_off = 0;
    if (!seeds) {
        rc = h->fail(st, NOF_ENOMEM, "out of memory");
        goto out;
    }
    for (;; round++) {
        if ((rc = collect_long_edges(&r, &nsurface))) {
            rc = h->fail(st, NOF_ENOMEM, "out of memory");
            break;
        }
        left = r.ne;
        if (r.ne == 0)
            break;
        if (round == maxrounds || added >= budget) {
            h->log(st, NOF_LOG_WARN, "stopped after %d rounds and %lld points with %zu edges "
                   "longer than their region's maxedgelength (maxrounds %d, maxpoints %lld)",
                   round, (long long)added, r.ne, maxrounds, (long long)budget);
            break;
        }
        h->log(st, NOF_LOG_DEBUG, "round %d: %zu long edges", round, r.ne);
        int64_t added0 = added;
        for (size_t i = 0; i < r.ne && added < budget; i++) {
            const double *pa = h->dt3->point(r.dt, r.e[i].a), *pb = h->dt3->point(r.dt, r.e[i].b);
            double x[3];
            for (int k = 0; k < 3; k++)
                x[k] = pa[k] == pb[k] ? pa[k] : 0.5 * (pa[k] + pb[k]);
            int32_t ns = edge_seeds(&r, r.e[i].a, r.e[i].b, x, seeds, MAXSEEDS);
            if (ns == 0)
                continue; /* the edge went away with an earlier insertion of this round */
            if (encroaches_sloped_surface(&r, x, seeds, ns, walk, MAXWALK)) {
                kept_off++;
                continue;
            }
            nof_dt3_insert_info info;
            if ((rc = h->dt3->cdk_insert(r.dt, x, seeds, ns, &info))) {
                rc = h->fail(st, rc, "%s", h->dt3->error(r.dt));
                break;
            }
            if (info.duplicate)
                continue;
            added++;
            nondelaunay += info.nondelaunay;
            shrunk += info.shrunk;
        }
        if (rc)
            break;
        if (added == added0) { /* every midpoint left would intrude a sloped surface */
            h->log(st, NOF_LOG_WARN, "%zu edges stay longer than their region's maxedgelength: "
                   "their midpoints would intrude the equatorial sphere of a sloped surface "
                   "triangle", r.ne);
            break;
        }
    }
    free(seeds);
    if (rc)
        goto out;
    nof_idx np0 = m->np;
    if ((rc = h->dt3->to_mesh(r.dt, m, -1))) {
        rc = h->fail(st, rc, "%s", h->dt3->error(r.dt));
        goto out;
    }
    for (nof_idx i = np0; i < m->np; i++)
        m->pflags[i] |= NOF_PF_STEINER;
    if (nsurface)
        h->log(st, NOF_LOG_WARN, "%zu surface edges are longer than their region's "
               "maxedgelength; they are left to the surface stages (hglob)", nsurface);
    h->log(st, NOF_LOG_INFO, "%lld points in %d rounds: %d points, %d tetrahedra; %lld locally "
           "non-Delaunay faces left by the CDK (%.3f s)", (long long)added, round, (int)m->np,
           (int)m->ne, (long long)nondelaunay, h->wtime() - t0);
    h->report(st, "points_added", (double)added);
    h->report(st, "rounds", round);
    h->report(st, "cdk_nondelaunay_faces", (double)nondelaunay);
    h->report(st, "cdk_shrunk_tetrahedra", (double)shrunk);
    h->report(st, "long_edges_left", (double)left);
    h->report(st, "long_surface_edges", (double)nsurface);
    h->report(st, "midpoints_kept_off_sloped_surface", (double)kept_off);
out:
    h->dt3->destroy(r.dt);
    free(r.lmax);
    free(r.e);
    return rc;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "3d-refine",
    .version = "1.0",
    .summary = "bisects the edges inside regions longer than the region's maxedgelength, "
               "inserting the midpoints with the constrained Delaunay kernel",
    .dims = NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = refine_run,
};

NOF_PLUGIN_DEFINE(plugin)
