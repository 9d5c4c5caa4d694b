/* 2d-refine (thesis 3.4, module 2D-Refine): isotropic refinement of a BMCDT.
 *
 * Edges are destroyed while one of the criteria holds:
 *   - the edge is longer than its region's maxedgelength,
 *   - it faces an angle larger than its region's maxangle (the largest angle of a
 *     triangle faces its longest edge),
 *   - it is the longest edge at a node with more than max_degree edges.
 * An unlocked edge is destroyed by inserting the Voronoi centre (circumcentre) of the
 * neighbouring triangle with the larger circumradius; a locked edge (interface, boundary,
 * front) by splitting it.  A Voronoi centre beyond a locked edge, or inside the diametral
 * circle of a locked edge of its cavity, splits that edge first (encroachment), and
 * after every insertion the BMCD is restored (bmcdt_engine.h), which is why a Voronoi
 * centre always lies in the region of its triangle.  The triangles a change made are
 * examined again, so an edge that survives one point gets another (Fig. 3.7).
 *
 * Termination: edge lengths only shrink; for maxangle >= 120 degrees the angle criterion
 * terminates [HR00]; below that the stage warns and stops cleanly after max_iterations
 * destroyed edges.  Node degrees above 10 are always reducible.  The point budget stops
 * the refinement too; whatever could not be refined is reported.
 *
 * The anisotropic layers of normal offsetting (triangles whose three points all carry a
 * layer and whose longest edge exceeds layer_anisotropy times the shortest) are held to
 * the global maxangle, capped per material by layer_maxangle, not to the region's sizing
 * or material_maxangle, and edges between layer points are exempt from the degree
 * criterion, unless refine_layers is set: their long thin triangles are what the layers
 * are for.  A layer triangle over its cap gets the Voronoi centre like any other; inside a
 * layer that centre encroaches the front edges around it, which are then split at its
 * projection (the new points stay on their layer lines and the split travels through the
 * stack, Fig. 3.10) instead of a point between the lines.  DEVSIM computes couplings from
 * unsigned circumcentre distances, so obtuse triangles hurt there: material_maxangle caps
 * maxangle per material (e.g. "Silicon=100"), and the report counts obtuse triangles per
 * region (in the layers, at input corners) and the first layer's anisotropy.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "../2d-bmcdt/bmcdt_engine.h"

enum { P_MAX_DEGREE, P_MATERIAL_MAXANGLE, P_LAYER_MAXANGLE, P_REFINE_LAYERS, P_LAYER_ANISOTROPY,
       P_MAX_ITERATIONS, P_MAX_POINTS, P_MARGIN };

static const nof_param_decl refine_params[] = {
    [P_MAX_DEGREE] = {"max_degree", NOF_PT_INT, "", .def = 10, .min = 6, .max = 1000,
                      .doc = "a node with more edges than this has its longest edge destroyed "
                             "(below 8 the layers' structure suffers; 10 always terminates)"},
    [P_MATERIAL_MAXANGLE] = {"material_maxangle", NOF_PT_STRING, "deg", .def_str = "",
                             .doc = "caps of maxangle per material, e.g. \"Silicon=90,"
                                    "PolySilicon=120\" (DEVSIM: no obtuse triangles in "
                                    "silicon); a region keeps its sizing maxangle when that "
                                    "is lower"},
    [P_LAYER_MAXANGLE] = {"layer_maxangle", NOF_PT_STRING, "deg", .def_str = "",
                          .doc = "caps of maxangle per material inside the anisotropic layers, "
                                 "e.g. \"Silicon=100\"; a material without one holds its "
                                 "layer triangles to the global maxangle only"},
    [P_REFINE_LAYERS] = {"refine_layers", NOF_PT_BOOL, "", .def = 0,
                         .doc = "apply the angle and degree criteria inside the anisotropic "
                                "layers too (destroys their anisotropy)"},
    [P_LAYER_ANISOTROPY] = {"layer_anisotropy", NOF_PT_REAL, "", .def = 4, .min = 1, .max = 1e12,
                            .doc = "a layer triangle counts as anisotropic (held to the global "
                                   "maxangle and layer_maxangle only, not the region's or "
                                   "material_maxangle) when its "
                                   "longest edge exceeds this multiple of its shortest; "
                                   "near-isotropic layer triangles (corner fans, the last "
                                   "layers) are refined like the rest"},
    [P_MAX_ITERATIONS] = {"max_iterations", NOF_PT_INT, "", .def = 0, .min = 0,
                          .max = 2000000000,
                          .doc = "when a region's maxangle is below 120 degrees (termination "
                                 "not guaranteed): stop after this many destroyed edges "
                                 "(0: 10 per input point + 10000, which grows with the mesh)"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 50000000, .min = 3, .max = 2000000000,
                      .doc = "point budget: refinement stops (with a warning) at this many "
                             "points in total"},
    [P_MARGIN] = {"endpoint_margin", NOF_PT_REAL, "", .def = 0.25, .min = 0.05, .max = 1.0 / 3,
                  .doc = "an encroached locked edge is split at the projection of the "
                         "encroaching point unless that is within this fraction of its "
                         "length from an end point: then at the midpoint"},
};

enum { WHY_LONG = 1, WHY_ANGLE = 2, WHY_DEGREE = 3 };

typedef struct region_limits {
    int32_t id;
    const char *name;
    double maxedge2;   /* um^2: squared maxedgelength (HUGE_VAL: none) */
    double maxangle;   /* degrees */
    double cos_max;    /* cos(maxangle) */
    double layer_maxangle, layer_cos_max; /* the same for its anisotropic layer triangles */
} region_limits;

typedef struct refine {
    const nof_host *h;
    nof_stage *st;
    const nof_dt2_api *k;
    bmcdt_engine e;
    const nof_mesh *m;
    region_limits *reg;
    int32_t nreg;
    region_limits fallback;  /* labels that are no region of the mesh */
    int refine_layers;
    double layer_aniso2;     /* squared layer_anisotropy */
    int64_t max_degree, max_iterations, max_points;
    int bounded;             /* some maxangle < 120: max_iterations applies */
    int stopped;             /* 1 budget, 2 iteration bound */
    nof_idx *tq;             /* triangle queue: (t, v0, v1, v2) */
    size_t tq_head, tq_n, tq_cap;
    int64_t iterations, voronoi, splits, rejected;
} refine;

/* ---- regions ---- */

static const region_limits *limits_of(const refine *r, int32_t label)
{
    for (int32_t i = 0; i < r->nreg; i++)
        if (r->reg[i].id == label)
            return &r->reg[i];
    return &r->fallback;
}

/* Caps from "Material=deg, ..." (parameter `param`): the cap for `material`, or HUGE_VAL. */
static int material_cap(refine *r, const char *param, const char *spec, const char *material,
                        double *cap)
{
    *cap = HUGE_VAL;
    const char *p = spec;
    while (*p) {
        while (*p == ' ' || *p == ',' || *p == ';')
            p++;
        if (!*p)
            break;
        const char *name = p;
        while (*p && *p != '=' && *p != ',' && *p != ';' && *p != ' ')
            p++;
        size_t len = (size_t)(p - name);
        while (*p == ' ')
            p++;
        if (*p != '=' || len == 0)
            return r->h->fail(r->st, NOF_EINVAL, "2d-refine: %s: expected "
                              "MATERIAL=DEGREES near \"%s\"", param, name);
        char *end;
        double v = strtod(p + 1, &end);
        if (end == p + 1 || !(v >= 60 && v < 180))
            return r->h->fail(r->st, NOF_EINVAL, "2d-refine: %s: the angle for "
                              "%.*s must be a number in [60, 180) degrees", param, (int)len, name);
        p = end;
        if (material && strlen(material) == len && strncmp(material, name, len) == 0 && v < *cap)
            *cap = v;
    }
    return 0;
}

static void set_angles(region_limits *l, double maxangle, double layer_maxangle)
{
    l->maxangle = maxangle;
    l->cos_max = cos(maxangle * M_PI / 180);
    l->layer_maxangle = layer_maxangle;
    l->layer_cos_max = cos(layer_maxangle * M_PI / 180);
}

static int load_limits(refine *r)
{
    const char *spec = r->h->param_str(r->st, P_MATERIAL_MAXANGLE),
               *layer_spec = r->h->param_str(r->st, P_LAYER_MAXANGLE);
    double cap, layer_cap;
    /* validates the syntax once */
    int rc = material_cap(r, "material_maxangle", spec, NULL, &cap);
    if (rc == 0)
        rc = material_cap(r, "layer_maxangle", layer_spec, NULL, &layer_cap);
    if (rc)
        return rc;
    nof_global_sizing gs;
    if ((rc = r->h->sizing_global(r->st, &gs)))
        return r->h->fail(r->st, rc, "2d-refine: no global sizing");
    r->fallback.id = NOF_NONE;
    r->fallback.name = "unnamed";
    r->fallback.maxedge2 = HUGE_VAL;
    set_angles(&r->fallback, gs.maxangle, gs.maxangle);
    r->nreg = r->m->nregions;
    r->reg = calloc((size_t)r->nreg + 1, sizeof *r->reg);
    if (!r->reg)
        return r->h->fail(r->st, NOF_ENOMEM, "2d-refine: out of memory");
    r->bounded = r->fallback.maxangle < 120;
    for (int32_t i = 0; i < r->nreg; i++) {
        const nof_region_info *ri = &r->m->regions[i];
        nof_region_sizing rs;
        if ((rc = r->h->sizing_region(r->st, ri->id, &rs)))
            return r->h->fail(r->st, rc, "2d-refine: no sizing for region %s", ri->name);
        if ((rc = material_cap(r, "material_maxangle", spec, ri->material, &cap)) ||
            (rc = material_cap(r, "layer_maxangle", layer_spec, ri->material, &layer_cap)))
            return rc;
        region_limits *l = &r->reg[i];
        l->id = ri->id;
        l->name = ri->name;
        l->maxedge2 = isfinite(rs.maxedgelength) ? rs.maxedgelength * rs.maxedgelength : HUGE_VAL;
        set_angles(l, fmin(rs.maxangle, cap), fmin(gs.maxangle, layer_cap));
        const double lowest = fmin(l->maxangle, l->layer_maxangle);
        if (lowest < 120) {
            r->bounded = 1;
            r->h->log(r->st, NOF_LOG_WARN,
                      "2d-refine: region %s: maxangle %g < 120 degrees is not guaranteed to "
                      "terminate; the refinement stops after max_iterations = %lld",
                      l->name, lowest, (long long)r->max_iterations);
        }
    }
    return 0;
}

/* ---- the criteria ---- */

static double dist2(const double *a, const double *b)
{
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
}

static int in_layers(const refine *r, nof_idx v)
{
    return bmcdt_engine_vertex_layer(&r->e, v) != NOF_LAYER_NONE;
}

/* 1 when triangle v (squared edge lengths l) is an anisotropic layer triangle, held to
 * the layer limits. */
static int anisotropic_layer(const refine *r, const nof_idx v[3], const double l[3])
{
    if (r->refine_layers || !in_layers(r, v[0]) || !in_layers(r, v[1]) || !in_layers(r, v[2]))
        return 0;
    const double lo = fmin(l[0], fmin(l[1], l[2])), hi = fmax(l[0], fmax(l[1], l[2]));
    return hi > r->layer_aniso2 * lo;
}

/* 1 when the angle at p[j] (opposite edge j, squared lengths l) exceeds the maxangle of
 * lim; anisotropic layer triangles are held to its layer_maxangle. */
static int angle_exceeds(const refine *r, const region_limits *lim, const nof_idx v[3],
                         const double *const p[3], const double l[3], int j)
{
    const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    const int layer = anisotropic_layer(r, v, l);
    const double maxangle = layer ? lim->layer_maxangle : lim->maxangle,
                 cos_max = layer ? lim->layer_cos_max : lim->cos_max;
    if (maxangle == 90) /* exact: p[j] strictly inside the diametral circle */
        return r->h->pred->in_diametral(2, p[j1], p[j2], p[j]) > 0;
    const double c = (l[j1] + l[j2] - l[j]) / (2 * sqrt(l[j1] * l[j2]));
    return c < cos_max - 1e-12;
}

/* The edge of triangle t to destroy (half-edge), or NOF_NONE; *why says which criterion. */
static nof_idx bad_edge(const refine *r, nof_idx t, int *why)
{
    const nof_dt2_api *k = r->k;
    if (k->is_infinite(r->e.dt, t))
        return NOF_NONE;
    const int32_t label = k->tri_label(r->e.dt, t);
    if (label == NOF_NONE)
        return NOF_NONE;
    const region_limits *lim = limits_of(r, label);
    nof_idx v[3];
    const double *p[3];
    for (int i = 0; i < 3; i++) {
        v[i] = k->tri_vertex(r->e.dt, t, i);
        p[i] = k->vertex_xy(r->e.dt, v[i]);
    }
    double l[3];
    int jmax = 0;
    for (int j = 0; j < 3; j++) {
        l[j] = dist2(p[(j + 1) % 3], p[(j + 2) % 3]);
        if (l[j] > l[jmax])
            jmax = j;
    }
    if (l[jmax] > lim->maxedge2) {
        *why = WHY_LONG;
        return 3 * t + jmax;
    }
    if (angle_exceeds(r, lim, v, p, l, jmax)) {
        *why = WHY_ANGLE;
        return 3 * t + jmax;
    }
    return NOF_NONE;
}

/* ---- the triangle queue ---- */

static int queue_triangle(refine *r, nof_idx t)
{
    if (r->k->is_infinite(r->e.dt, t))
        return 0;
    if (r->tq_head + r->tq_n == r->tq_cap) {
        if (r->tq_head > r->tq_cap / 2) { /* compact */
            memmove(r->tq, r->tq + 4 * r->tq_head, 4 * r->tq_n * sizeof *r->tq);
            r->tq_head = 0;
        } else {
            size_t c = r->tq_cap ? 2 * r->tq_cap : 1024;
            nof_idx *q = realloc(r->tq, 4 * c * sizeof *q);
            if (!q)
                return r->h->fail(r->st, NOF_ENOMEM, "2d-refine: out of memory");
            r->tq = q;
            r->tq_cap = c;
        }
    }
    nof_idx *slot = r->tq + 4 * (r->tq_head + r->tq_n++);
    slot[0] = t;
    for (int i = 0; i < 3; i++)
        slot[1 + i] = r->k->tri_vertex(r->e.dt, t, i);
    return 0;
}

/* Queues every triangle around the vertices the last changes added. */
static int queue_fresh(refine *r)
{
    size_t n;
    const nof_idx *fresh = bmcdt_engine_take_fresh(&r->e, &n);
    for (size_t i = 0; i < n; i++) {
        nof_idx v = fresh[i], t0 = r->k->vertex_triangle(r->e.dt, v), t = t0;
        if (t0 < 0)
            continue;
        nof_idx guard = 0;
        do {
            int iv = 0;
            while (iv < 3 && r->k->tri_vertex(r->e.dt, t, iv) != v)
                iv++;
            if (iv == 3 || ++guard > 100000)
                return r->h->fail(r->st, NOF_EALGO, "2d-refine: broken star at point %d", (int)v);
            int rc = queue_triangle(r, t);
            if (rc)
                return rc;
            t = r->k->neighbor(r->e.dt, 3 * t + (iv + 1) % 3) / 3;
        } while (t != t0);
    }
    return 0;
}

/* ---- destroying an edge ---- */

static double circumcentre(const double *a, const double *b, const double *c, double *o)
{
    const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    const double d = 2 * (bx * cy - by * cx), b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
    o[0] = a[0] + ux;
    o[1] = a[1] + uy;
    return ux * ux + uy * uy;
}

static int stop_now(refine *r)
{
    if (r->k->nvertices(r->e.dt) >= r->max_points) {
        r->stopped = 1;
        return 1;
    }
    if (r->bounded && r->iterations >= r->max_iterations) {
        r->stopped = 2;
        return 1;
    }
    return 0;
}

/* Destroys edge h (or tries to); *result = enum bmcdt_place. */
static int destroy(refine *r, nof_idx h, int *result)
{
    const nof_dt2_api *k = r->k;
    r->iterations++;
    int rc, what = BMCDT_REJECTED;
    nof_idx v;
    if (k->edge_locked(r->e.dt, h, NULL, NULL)) {
        nof_idx a = k->tri_vertex(r->e.dt, h / 3, (int)(h % 3 + 1) % 3),
                b = k->tri_vertex(r->e.dt, h / 3, (int)(h % 3 + 2) % 3);
        int split = 0;
        if ((rc = bmcdt_engine_split_edge(&r->e, a, b, NULL, &split)))
            return rc;
        what = split ? BMCDT_SPLIT : BMCDT_REJECTED;
    } else {
        nof_idx tc = h / 3, t2 = k->neighbor(r->e.dt, h) / 3;
        double o[2], o2[2];
        const double *p[3];
        for (int i = 0; i < 3; i++)
            p[i] = k->vertex_xy(r->e.dt, k->tri_vertex(r->e.dt, tc, i));
        double r1 = circumcentre(p[0], p[1], p[2], o);
        if (!k->is_infinite(r->e.dt, t2) && k->tri_label(r->e.dt, t2) != NOF_NONE) {
            for (int i = 0; i < 3; i++)
                p[i] = k->vertex_xy(r->e.dt, k->tri_vertex(r->e.dt, t2, i));
            if (circumcentre(p[0], p[1], p[2], o2) > r1) {
                tc = t2;
                o[0] = o2[0];
                o[1] = o2[1];
            }
        }
        if (!isfinite(o[0]) || !isfinite(o[1]))
            what = BMCDT_REJECTED;
        else if ((rc = bmcdt_engine_place(&r->e, o, tc, &what, &v)))
            return rc;
    }
    if (what == BMCDT_INSERTED)
        r->voronoi++;
    else if (what == BMCDT_SPLIT)
        r->splits++;
    else
        r->rejected++;
    *result = what;
    return queue_fresh(r);
}

static int run_queue(refine *r)
{
    while (r->tq_n > 0) {
        nof_idx s[4]; /* a copy: queueing may move the queue */
        memcpy(s, r->tq + 4 * r->tq_head, sizeof s);
        nof_idx t = s[0];
        int same = 1;
        for (int i = 0; i < 3; i++)
            same &= r->k->tri_vertex(r->e.dt, t, i) == s[1 + i];
        r->tq_head++;
        r->tq_n--;
        if (!same) /* the slot was reused: its new triangle was queued on its own */
            continue;
        int why = 0;
        nof_idx h = bad_edge(r, t, &why);
        if (h == NOF_NONE)
            continue;
        if (stop_now(r))
            return 0;
        int what, rc = destroy(r, h, &what);
        if (rc)
            return rc;
        /* an encroachment split may leave t as it was: it needs another point (Fig. 3.7) */
        int kept = what != BMCDT_REJECTED;
        for (int i = 0; i < 3 && kept; i++)
            kept = r->k->tri_vertex(r->e.dt, t, i) == s[1 + i];
        if (kept && (rc = queue_triangle(r, t)))
            return rc;
    }
    return 0;
}

/* Number of edges at v and its longest one (*far, the other end). */
static nof_idx degree(const refine *r, nof_idx v, nof_idx *far)
{
    const nof_dt2_api *k = r->k;
    nof_idx t0 = k->vertex_triangle(r->e.dt, v), t = t0, n = 0, guard = 0;
    *far = NOF_NONE;
    if (t0 < 0)
        return 0;
    double best = -1;
    const double *pv = k->vertex_xy(r->e.dt, v);
    do {
        int iv = 0;
        while (iv < 3 && k->tri_vertex(r->e.dt, t, iv) != v)
            iv++;
        if (iv == 3 || ++guard > 100000)
            return 0;
        nof_idx u = k->tri_vertex(r->e.dt, t, (iv + 1) % 3);
        if (u >= 0) {
            n++;
            double d = dist2(pv, k->vertex_xy(r->e.dt, u));
            if (d > best) {
                best = d;
                *far = u;
            }
        }
        t = k->neighbor(r->e.dt, 3 * t + (iv + 1) % 3) / 3;
    } while (t != t0);
    return n;
}

/* The vertex is inside the mesh (some triangle around it is labelled). */
static int vertex_inside(const refine *r, nof_idx v)
{
    nof_idx t0 = r->k->vertex_triangle(r->e.dt, v), t = t0, guard = 0;
    if (t0 < 0)
        return 0;
    do {
        int iv = 0;
        while (iv < 3 && r->k->tri_vertex(r->e.dt, t, iv) != v)
            iv++;
        if (iv == 3 || ++guard > 100000)
            return 0;
        if (!r->k->is_infinite(r->e.dt, t) && r->k->tri_label(r->e.dt, t) != NOF_NONE)
            return 1;
        t = r->k->neighbor(r->e.dt, 3 * t + (iv + 1) % 3) / 3;
    } while (t != t0);
    return 0;
}

/* Triangles (outside ones included) around every vertex: an upper bound of its degree,
 * from one pass over the triangles, so that only the few candidates walk their stars.
 * NULL when out of memory. */
static int32_t *star_sizes(const refine *r)
{
    const nof_idx nv = r->k->nvertices(r->e.dt), nt = r->k->ntriangles(r->e.dt);
    int32_t *n = calloc((size_t)nv + 1, sizeof *n);
    if (!n)
        return NULL;
    for (nof_idx t = 0; t < nt; t++)
        for (int i = 0; i < 3; i++) {
            nof_idx v = r->k->tri_vertex(r->e.dt, t, i);
            if (v >= 0)
                n[v]++;
        }
    return n;
}

/* One sweep over the nodes with too many edges; returns how many edges it destroyed. */
static int64_t degree_sweep(refine *r)
{
    int64_t destroyed = 0;
    const nof_idx nv = r->k->nvertices(r->e.dt);
    int32_t *bound = star_sizes(r);
    if (!bound)
        return r->h->fail(r->st, NOF_ENOMEM, "2d-refine: out of memory");
    for (nof_idx v = 0; v < nv && !r->stopped; v++) {
        nof_idx far;
        if (bound[v] <= r->max_degree || degree(r, v, &far) <= r->max_degree || far < 0 ||
            !vertex_inside(r, v))
            continue;
        if (!r->refine_layers && in_layers(r, v) && in_layers(r, far))
            continue;
        nof_idx h = r->k->find_edge(r->e.dt, v, far);
        if (h < 0 || stop_now(r))
            continue;
        if (r->k->is_infinite(r->e.dt, h / 3))
            h = r->k->neighbor(r->e.dt, h);
        int what, rc = destroy(r, h, &what);
        if (rc == 0)
            rc = run_queue(r);
        if (rc) {
            free(bound);
            return rc;
        }
        destroyed++;
    }
    free(bound);
    return destroyed;
}

/* ---- the report ---- */

typedef struct region_stats {
    int64_t triangles, obtuse, obtuse_layers, obtuse_at_corners, too_long, too_obtuse;
    double max_angle, max_angle_off_corners;
    double *first_layer_aspect; /* of the triangles on a layer-0 front edge */
    size_t n_first, cap_first;
} region_stats;

static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of v (n > 0), which it sorts. */
static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, compare_doubles);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Appends x to s's first-layer aspect ratios; 0 or NOF_ENOMEM. */
static int add_first_layer_aspect(region_stats *s, double x)
{
    if (s->n_first == s->cap_first) {
        size_t c = s->cap_first ? 2 * s->cap_first : 256;
        double *v = realloc(s->first_layer_aspect, c * sizeof *v);
        if (!v)
            return NOF_ENOMEM;
        s->first_layer_aspect = v;
        s->cap_first = c;
    }
    s->first_layer_aspect[s->n_first++] = x;
    return 0;
}

/* The angle (degrees) opposite edge j, the longest, of squared edge lengths l. */
static double largest_angle(const double l[3], int j)
{
    const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    const double c = (l[j1] + l[j2] - l[j]) / (2 * sqrt(l[j1] * l[j2]));
    return acos(fmax(-1.0, fmin(1.0, c))) * 180 / M_PI;
}

/* 1 when kernel vertex v is a point of the input geometry (a corner). */
static int is_input(const nof_mesh *m_in, nof_idx v)
{
    return v >= 0 && v < m_in->np && (m_in->pflags[v] & NOF_PF_INPUT);
}

static int report(refine *r, const nof_mesh *m_in, nof_idx np_before)
{
    const nof_dt2_api *k = r->k;
    region_stats *rs = calloc((size_t)r->nreg + 1, sizeof *rs);
    if (!rs)
        return r->h->fail(r->st, NOF_ENOMEM, "2d-refine: out of memory");
    for (nof_idx t = 0; t < k->ntriangles(r->e.dt); t++) {
        if (k->is_infinite(r->e.dt, t) || k->tri_label(r->e.dt, t) == NOF_NONE)
            continue;
        const region_limits *lim = limits_of(r, k->tri_label(r->e.dt, t));
        region_stats *s = &rs[lim == &r->fallback ? r->nreg : lim - r->reg];
        nof_idx v[3];
        const double *p[3];
        double l[3];
        int layered = 1, corner = 0, jmax = 0, first_layer = 0;
        for (int i = 0; i < 3; i++) {
            v[i] = k->tri_vertex(r->e.dt, t, i);
            p[i] = k->vertex_xy(r->e.dt, v[i]);
            layered &= in_layers(r, v[i]);
            corner |= is_input(m_in, v[i]);
        }
        /* a first-layer triangle joins layer 1 to the front it grew from (whose points
         * carry layer 0, or none when they are geometry points) */
        int on_layer1 = 0, below = 0;
        for (int i = 0; i < 3; i++) {
            const int32_t lv = bmcdt_engine_vertex_layer(&r->e, v[i]);
            on_layer1 += lv == 1;
            below += lv == 0 || lv == NOF_LAYER_NONE;
        }
        first_layer = on_layer1 && below && on_layer1 + below == 3;
        for (int j = 0; j < 3; j++) {
            l[j] = dist2(p[(j + 1) % 3], p[(j + 2) % 3]);
            if (l[j] > l[jmax])
                jmax = j;
        }
        s->triangles++;
        const int obtuse = r->h->pred->in_diametral(2, p[(jmax + 1) % 3], p[(jmax + 2) % 3], p[jmax]) > 0;
        s->obtuse += obtuse;
        s->obtuse_layers += obtuse && layered;
        s->obtuse_at_corners += obtuse && is_input(m_in, v[jmax]);
        if (first_layer) {
            /* aspect ratio: the longest edge over the height on it */
            const double cross = fabs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                                      (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
            if (cross > 0 && add_first_layer_aspect(s, l[jmax] / cross))
                goto out_of_memory;
        }
        const double a = largest_angle(l, jmax);
        s->max_angle = fmax(s->max_angle, a);
        if (!corner)
            s->max_angle_off_corners = fmax(s->max_angle_off_corners, a);
        s->too_long += l[jmax] > lim->maxedge2;
        s->too_obtuse += angle_exceeds(r, lim, v, p, l, jmax);
    }
    int64_t too_long = 0, too_obtuse = 0;
    char key[160];
    for (int32_t i = 0; i <= r->nreg; i++) {
        const region_stats *s = &rs[i];
        if (!s->triangles)
            continue;
        const char *name = i < r->nreg ? r->reg[i].name : r->fallback.name;
        too_long += s->too_long;
        too_obtuse += s->too_obtuse;
        snprintf(key, sizeof key, "obtuse.%s", name);
        r->h->report(r->st, key, (double)s->obtuse);
        snprintf(key, sizeof key, "obtuse_in_layers.%s", name);
        r->h->report(r->st, key, (double)s->obtuse_layers);
        snprintf(key, sizeof key, "obtuse_at_input_corners.%s", name);
        r->h->report(r->st, key, (double)s->obtuse_at_corners);
        const double aspect = s->n_first ? median(s->first_layer_aspect, s->n_first) : 0;
        if (s->n_first) {
            snprintf(key, sizeof key, "first_layer_aspect_median.%s", name);
            r->h->report(r->st, key, aspect);
        }
        snprintf(key, sizeof key, "max_angle.%s", name);
        r->h->report(r->st, key, s->max_angle);
        snprintf(key, sizeof key, "max_angle_off_input_corners.%s", name);
        r->h->report(r->st, key, s->max_angle_off_corners);
        const region_limits *lim = i < r->nreg ? &r->reg[i] : &r->fallback;
        r->h->log(r->st, NOF_LOG_INFO,
                  "2d-refine: region %s: %lld triangles, %lld obtuse (%lld in layers, %lld at "
                  "input corners), largest angle %.2f (%.2f away from input corners), maxangle "
                  "%g (%g in the layers), first-layer aspect ratio median %.3g (%zu triangles)",
                  name, (long long)s->triangles, (long long)s->obtuse, (long long)s->obtuse_layers,
                  (long long)s->obtuse_at_corners, s->max_angle, s->max_angle_off_corners,
                  lim->maxangle, lim->layer_maxangle, aspect, s->n_first);
    }
    int64_t high_degree = 0;
    int32_t *bound = star_sizes(r);
    for (nof_idx v = 0; bound && v < k->nvertices(r->e.dt); v++) {
        nof_idx far;
        if (bound[v] > r->max_degree && degree(r, v, &far) > r->max_degree && vertex_inside(r, v) &&
            !(!r->refine_layers && in_layers(r, v) && in_layers(r, far)))
            high_degree++;
    }
    free(bound);
    for (int32_t i = 0; i <= r->nreg; i++)
        free(rs[i].first_layer_aspect);
    free(rs);
    nof_idx fronts = 0, kept = 0;
    bmcdt_engine_front_kept(&r->e, m_in, &fronts, &kept);
    if (fronts) {
        r->h->report(r->st, "front_edges_kept_fraction", (double)kept / (double)fronts);
        r->h->log(r->st, NOF_LOG_INFO, "2d-refine: %d of %d front edges kept (%.3f)", (int)kept,
                  (int)fronts, (double)kept / (double)fronts);
    }
    const nof_idx added = k->nvertices(r->e.dt) - np_before;
    r->h->report(r->st, "points_added", added);
    r->h->report(r->st, "voronoi_points", (double)r->voronoi);
    r->h->report(r->st, "encroachment_splits", (double)r->splits);
    r->h->report(r->st, "bmcd_restoring_points", (double)(added - r->voronoi - r->splits));
    r->h->report(r->st, "rejected", (double)r->rejected);
    r->h->report(r->st, "iterations", (double)r->iterations);
    r->h->report(r->st, "unrefined_long_triangles", (double)too_long);
    r->h->report(r->st, "unrefined_obtuse_triangles", (double)too_obtuse);
    r->h->report(r->st, "unrefined_high_degree_nodes", (double)high_degree);
    r->h->report(r->st, "stopped_by_budget", r->stopped == 1);
    r->h->report(r->st, "stopped_by_iteration_bound", r->stopped == 2);
    if (r->stopped)
        r->h->log(r->st, NOF_LOG_WARN, "2d-refine: stopped by the %s after %lld destroyed edges",
                  r->stopped == 1 ? "point budget (max_points)" : "iteration bound (max_iterations)",
                  (long long)r->iterations);
    if (too_long || too_obtuse || high_degree)
        r->h->log(r->st, NOF_LOG_WARN,
                  "2d-refine: not refined: %lld triangles with a too long edge, %lld with a too "
                  "large angle, %lld nodes with more than %lld edges",
                  (long long)too_long, (long long)too_obtuse, (long long)high_degree,
                  (long long)r->max_degree);
    r->h->log(r->st, NOF_LOG_INFO,
              "2d-refine: %d points added (%lld Voronoi centres, %lld encroachment splits), "
              "%lld rejected", (int)added, (long long)r->voronoi, (long long)r->splits,
              (long long)r->rejected);
    return 0;

out_of_memory:
    for (int32_t i = 0; i <= r->nreg; i++)
        free(rs[i].first_layer_aspect);
    free(rs);
    return r->h->fail(r->st, NOF_ENOMEM, "2d-refine: out of memory");
}

static int refine_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-refine: the mesh is %dD, expected 2D", (int)m->dim);
    if (m->np < 3)
        return h->fail(st, NOF_EGEOM, "2d-refine: the mesh has %d points, needs at least 3",
                       (int)m->np);
    refine r;
    memset(&r, 0, sizeof r);
    r.h = h;
    r.st = st;
    r.k = h->dt2;
    r.m = m;
    r.refine_layers = h->param_bool(st, P_REFINE_LAYERS);
    r.layer_aniso2 = h->param_real(st, P_LAYER_ANISOTROPY) * h->param_real(st, P_LAYER_ANISOTROPY);
    r.max_degree = h->param_int(st, P_MAX_DEGREE);
    r.max_iterations = h->param_int(st, P_MAX_ITERATIONS);
    if (r.max_iterations == 0)
        r.max_iterations = 10 * (int64_t)m->np + 10000;
    r.max_points = h->param_int(st, P_MAX_POINTS);
    if (r.max_points < m->np)
        return h->fail(st, NOF_EINVAL, "2d-refine: max_points = %lld is below the %d points "
                       "of the input", (long long)r.max_points, (int)m->np);
    const nof_idx np_before = m->np;
    /* the BMCD restoration may exceed the budget a little: it is what makes the mesh valid */
    const nof_idx hard = (nof_idx)fmin(2e9, 2.0 * (double)r.max_points + 1000);
    double t[6];
    t[0] = h->wtime();
    int rc = load_limits(&r);
    if (rc == 0)
        rc = bmcdt_engine_init(&r.e, h, st, m, h->param_real(st, P_MARGIN), hard);
    if (rc == 0)
        rc = bmcdt_engine_label(&r.e, m);
    if (rc == 0)
        rc = bmcdt_engine_restore_all(&r.e);
    t[1] = h->wtime();
    if (rc == 0) {
        size_t n;
        bmcdt_engine_take_fresh(&r.e, &n);
        for (nof_idx tri = 0; tri < r.k->ntriangles(r.e.dt) && rc == 0; tri++)
            rc = queue_triangle(&r, tri);
    }
    /* triangles, then nodes, then the global BMCD sweep; again while anything changed */
    for (int round = 0; rc == 0 && round < 8; round++) {
        rc = run_queue(&r);
        int64_t d = 0;
        for (int s = 0; rc == 0 && s < 8 && !r.stopped; s++) {
            d = degree_sweep(&r);
            if (d <= 0) {
                rc = d < 0 ? (int)d : 0;
                break;
            }
        }
        const nof_idx before = r.k->nvertices(r.e.dt);
        if (rc == 0)
            rc = bmcdt_engine_restore(&r.e);
        if (rc == 0)
            rc = queue_fresh(&r);
        if (rc || r.stopped || (r.k->nvertices(r.e.dt) == before && r.tq_n == 0))
            break;
    }
    t[2] = h->wtime();
    if (rc == 0) {
        rc = report(&r, m, np_before);
        t[3] = h->wtime();
    }
    if (rc == 0) {
        const bmcdt_counts *c = &r.e.counts;
        if (c->unsplittable)
            h->log(st, NOF_LOG_WARN, "2d-refine: %d locked edges violate the BMCD but could not "
                   "be split", (int)c->unsplittable);
        h->report(st, "unsplittable_edges", c->unsplittable);
        rc = bmcdt_engine_export(&r.e, m);
        h->log(st, NOF_LOG_DEBUG, "2d-refine: set-up %.2f ms, refinement %.2f ms, report %.2f ms, "
               "export %.2f ms", 1e3 * (t[1] - t[0]), 1e3 * (t[2] - t[1]), 1e3 * (t[3] - t[2]),
               1e3 * (h->wtime() - t[3]));
    }
    if (rc == 0)
        h->report(st, "triangles", m->ne);
    bmcdt_engine_free(&r.e);
    free(r.reg);
    free(r.tq);
    return rc;
}

static const nof_plugin refine_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-refine",
    .version = "1.0",
    .summary = "isotropic refinement of a BMCDT by Voronoi centres: maxedgelength, maxangle "
               "(per region / material), node degree",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(refine_params),
    .params = refine_params,
    .run = refine_run,
};
NOF_PLUGIN_DEFINE(refine_plugin)
