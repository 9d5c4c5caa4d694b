/* 2d-quadtree (thesis 3.4, "Quadtree/Octree"): fills the isotropic void of the chosen
 * materials with the corners of a 2:1-balanced dyadic quadtree, whose Delaunay
 * triangulation has right and acute triangles only (quadtree2d.h), so that DEVSIM's Box
 * method sees no obtuse triangle there.
 *
 * It runs on the layered mesh of 2d-noffset, before the voids are triangulated: the void
 * of a region is what its layer elements and cells leave free.  A constrained Delaunay
 * triangulation of the mesh with every boundary entity and every layer edge locked is
 * labelled face by face (layer cells from their edges' inner side, voids from the region
 * a boundary entity or a layer cell names on its other side); that labelling answers,
 * by exact point location, whether a quadtree square lies in a chosen void.  Squares are
 * refined near the void's boundary to about the boundary's edge length, growing away from
 * it with a bounded gradient, and until their diagonal meets the region's maxedgelength;
 * a leaf is kept when, grown by `margin` leaf sizes, it touches no edge of the void's
 * boundary.  The kept corners are added as isotropic points and the mesh is left as the
 * constrained Delaunay triangulation of all points (as 2d-triangulation would leave it):
 * 2d-bmcdt and 2d-refine then fill the band between the quadtree and the fronts. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "../2d-bmcdt/bmcdt_engine.h"
#include "quadtree2d.h"

enum { P_MATERIALS, P_SIZE_FACTOR, P_GRADIENT, P_MARGIN, P_MAX_DEPTH, P_MAX_POINTS };

static const nof_param_decl params[] = {
    [P_MATERIALS] = {"materials", NOF_PT_STRING, "", .def_str = "Silicon",
                     .doc = "comma-separated materials whose isotropic void is filled; \"*\" = "
                            "every region, \"\" = none (the stage then only triangulates)"},
    [P_SIZE_FACTOR] = {"size_factor", NOF_PT_REAL, "", .def = 1.0, .min = 0.125, .max = 64,
                       .doc = "leaf size next to the void's boundary, relative to the length "
                              "of the boundary edges there"},
    [P_GRADIENT] = {"gradient", NOF_PT_REAL, "", .def = 0.5, .min = 0, .max = 4,
                    .doc = "growth of the leaf size per unit distance from the void's boundary"},
    [P_MARGIN] = {"margin", NOF_PT_REAL, "", .def = 0.5, .min = 0.25, .max = 8,
                  .doc = "a leaf is kept only when its square grown by this many leaf sizes "
                         "touches no edge of the void's boundary (fronts, interfaces, "
                         "boundaries); the band in between is left to 2d-bmcdt and 2d-refine"},
    [P_MAX_DEPTH] = {"max_depth", NOF_PT_INT, "", .def = 24, .min = 1, .max = QT2_MAX_LEVEL,
                     .doc = "deepest quadtree level below the root square (also limited so that "
                            "every corner is exact in double precision)"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 50000000, .min = 1, .max = 2000000000,
                      .doc = "budget: fail instead of keeping more leaves than this"},
};

/* side labels of the classification triangulation */
#define LAB_UNKNOWN 0
#define LAB_NOT (-1) /* layer cell, another material, outside */
/* a chosen region of index i: i + 1 */
enum { PRI_NONE = 0, PRI_CELL_OUTSIDE = 1, PRI_ENTITY = 2, PRI_LAYER = 3 };

typedef struct side_rec {
    nof_idx lo, hi;
    int32_t lab[2]; /* left and right of lo->hi */
    int8_t pri[2];
    uint8_t guard; /* a front edge or a layer cell's edge: keep its diametral circle free */
} side_rec;

typedef struct quadtree {
    const nof_host *h;
    nof_stage *st;
    const nof_mesh *m;
    const nof_dt2_api *k;
    nof_dt2 *dt;
    nof_idx hint;
    uint8_t *chosen;   /* per region index */
    double *cap;       /* per region index: longest leaf diagonal (maxedgelength) */
    side_rec *edge;    /* merged edges */
    size_t nedge;
} quadtree;

static int region_index(const nof_mesh *m, int32_t id)
{
    for (int32_t i = 0; i < m->nregions; i++)
        if (m->regions[i].id == id)
            return i;
    return -1;
}

static int32_t side_label(const quadtree *q, int32_t region_id)
{
    if (region_id == NOF_NONE)
        return LAB_NOT;
    int i = region_index(q->m, region_id);
    return i >= 0 && q->chosen[i] ? i + 1 : LAB_NOT;
}

/* Marks the regions whose material is in the list; 0 or h->fail's code. */
static int choose_regions(quadtree *q, const char *spec, int *nchosen)
{
    const nof_mesh *m = q->m;
    *nchosen = 0;
    if (strcmp(spec, "*") == 0) {
        for (int32_t i = 0; i < m->nregions; i++)
            q->chosen[i] = 1;
        *nchosen = m->nregions;
        return 0;
    }
    const char *p = spec;
    while (*p) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        while (len && (*p == ' ')) {
            p++;
            len--;
        }
        while (len && p[len - 1] == ' ')
            len--;
        if (len == 0)
            return q->h->fail(q->st, NOF_EINVAL,
                              "2d-quadtree: materials \"%s\" has an empty entry", spec);
        int found = 0;
        for (int32_t i = 0; i < m->nregions; i++) {
            const char *mat = m->regions[i].material;
            if (mat && strlen(mat) == len && strncmp(mat, p, len) == 0) {
                *nchosen += !q->chosen[i];
                q->chosen[i] = 1;
                found = 1;
            }
        }
        if (!found)
            q->h->log(q->st, NOF_LOG_INFO, "2d-quadtree: no region of material \"%.*s\"",
                      (int)len, p);
        if (!e)
            break;
        p = e + 1;
        if (!*p)
            return q->h->fail(q->st, NOF_EINVAL,
                              "2d-quadtree: materials \"%s\" has an empty entry", spec);
    }
    return 0;
}

static int cmp_side(const void *x, const void *y)
{
    const side_rec *a = x, *b = y;
    if (a->lo != b->lo)
        return a->lo < b->lo ? -1 : 1;
    return (a->hi > b->hi) - (a->hi < b->hi);
}

static void put_edge(side_rec *r, nof_idx a, nof_idx b, int32_t left, int8_t lpri, int32_t right,
                     int8_t rpri, int guard)
{
    if (a < b) {
        *r = (side_rec){a, b, {left, right}, {lpri, rpri}, (uint8_t)guard};
    } else {
        *r = (side_rec){b, a, {right, left}, {rpri, lpri}, (uint8_t)guard};
    }
}

/* Every boundary entity and every edge of a layer element or cell, once, with what lies on
 * each side: the layer (a cell's inner side), a region (a boundary entity's sides, and
 * weaker, the outer side of a cell's edge: its region's void or a neighbouring cell). */
static int collect_edges(quadtree *q)
{
    const nof_mesh *m = q->m;
    size_t n = (size_t)m->nb + 3 * (size_t)m->ne + (size_t)m->ncellv;
    side_rec *r = malloc((n + 1) * sizeof *r);
    if (!r)
        return q->h->fail(q->st, NOF_ENOMEM, "2d-quadtree: out of memory for %zu edges", n);
    size_t c = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        if (a != b)
            put_edge(&r[c++], a, b, side_label(q, m->bregion[2 * j]), PRI_ENTITY,
                     side_label(q, m->bregion[2 * j + 1]), PRI_ENTITY,
                     (m->bflags[j] & NOF_BF_FRONT) != 0);
    }
    for (nof_idx t = 0; t < m->ne; t++) {
        int32_t out = side_label(q, m->eregion[t]);
        for (int i = 0; i < 3; i++)
            put_edge(&r[c++], m->elem[3 * t + i], m->elem[3 * t + (i + 1) % 3], LAB_NOT,
                     PRI_LAYER, out, PRI_CELL_OUTSIDE, 1);
    }
    for (nof_idx k = 0; k < m->ncell; k++) {
        int32_t out = side_label(q, m->cell_region[k]);
        nof_idx o = m->cell_off[k], nv = m->cell_off[k + 1] - o;
        for (nof_idx i = 0; i < nv; i++)
            put_edge(&r[c++], m->cell_verts[o + i], m->cell_verts[o + (i + 1) % nv], LAB_NOT,
                     PRI_LAYER, out, PRI_CELL_OUTSIDE, 1);
    }
    qsort(r, c, sizeof *r, cmp_side);
    size_t u = 0;
    for (size_t i = 0; i < c; i++) {
        if (u && r[i].lo == r[u - 1].lo && r[i].hi == r[u - 1].hi) {
            r[u - 1].guard |= r[i].guard;
            for (int s = 0; s < 2; s++)
                if (r[i].pri[s] > r[u - 1].pri[s]) {
                    r[u - 1].pri[s] = r[i].pri[s];
                    r[u - 1].lab[s] = r[i].lab[s];
                }
        } else {
            r[u++] = r[i];
        }
    }
    q->edge = r;
    q->nedge = u;
    return 0;
}

/* The constrained Delaunay triangulation of the points with every collected edge locked,
 * each face labelled from its edges' sides: layer and foreign sides first, so that no
 * weaker label can claim a layer cell.  0, 1 when the edges cross (no fill), or
 * h->fail's code. */
static int classification_triangulation(quadtree *q)
{
    const nof_host *h = q->h;
    const nof_mesh *m = q->m;
    const nof_dt2_api *k = q->k;
    q->dt = k->create();
    nof_idx *vof = malloc(((size_t)m->np + 1) * sizeof *vof);
    if (!q->dt || !vof) {
        free(vof);
        return h->fail(q->st, NOF_ENOMEM, "2d-quadtree: out of memory for the triangulation");
    }
    int rc = k->insert_points(q->dt, m->xyz, m->np, vof);
    for (size_t i = 0; i < q->nedge && rc == 0; i++) {
        nof_idx a = vof[q->edge[i].lo], b = vof[q->edge[i].hi];
        if (a != b)
            rc = k->insert_segment(q->dt, a, b, (int32_t)i);
    }
    free(vof);
    if (rc == NOF_EGEOM) { /* crossing layer edges: no fill rather than no mesh */
        h->log(q->st, NOF_LOG_WARN, "2d-quadtree: the layer cells do not form a planar "
               "subdivision (%s): no quadtree fill", k->error(q->dt));
        return 1;
    }
    if (rc)
        return h->fail(q->st, rc, "2d-quadtree: triangulating the layered mesh: %s",
                       k->error(q->dt));
    const nof_idx nt = k->ntriangles(q->dt);
    for (int pass = 0; pass < 2; pass++)
        for (nof_idx t = 0; t < nt; t++) {
            if (k->is_infinite(q->dt, t) || k->tri_label(q->dt, t) != LAB_UNKNOWN)
                continue;
            for (int i = 0; i < 3; i++) {
                int32_t tag, fwd;
                if (!k->edge_locked(q->dt, 3 * t + i, &tag, &fwd) || tag < 0 ||
                    (size_t)tag >= q->nedge)
                    continue;
                const side_rec *e = &q->edge[tag];
                /* fwd: t lies on the left of the constraint lo -> hi */
                int32_t lab = e->lab[fwd ? 0 : 1];
                if (lab == LAB_UNKNOWN || (pass == 0) != (lab == LAB_NOT))
                    continue;
                k->flood_label(q->dt, t, lab);
                break;
            }
        }
    return 0;
}

static double classify(void *ctx, const double *xy)
{
    quadtree *q = ctx;
    int32_t where;
    nof_idx hh = q->k->locate(q->dt, xy, q->hint, &where);
    if (hh < 0 || where == NOF_DT2_ON_VERTEX || where == NOF_DT2_OUTSIDE)
        return 0;
    nof_idx t = hh / 3;
    q->hint = t;
    if (q->k->is_infinite(q->dt, t))
        return 0;
    int32_t lab = q->k->tri_label(q->dt, t);
    return lab >= 1 && lab <= q->m->nregions ? q->cap[lab - 1] : 0;
}

/* The chosen voids' boundary edges as the quadtree's segments; *box their bounds. */
static int void_segments(quadtree *q, qt2_segment **out, size_t *n, double *box)
{
    const double *xy = q->m->xyz;
    qt2_segment *s = malloc((q->nedge + 1) * sizeof *s);
    if (!s)
        return q->h->fail(q->st, NOF_ENOMEM, "2d-quadtree: out of memory");
    size_t c = 0;
    box[0] = box[1] = HUGE_VAL;
    box[2] = box[3] = -HUGE_VAL;
    for (size_t i = 0; i < q->nedge; i++) {
        const side_rec *e = &q->edge[i];
        if (e->lab[0] < 1 && e->lab[1] < 1)
            continue;
        qt2_segment *g = &s[c++];
        memcpy(g->a, xy + 2 * e->lo, sizeof g->a);
        memcpy(g->b, xy + 2 * e->hi, sizeof g->b);
        g->len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
        g->guard = e->guard;
        for (int d = 0; d < 2; d++) {
            box[d] = fmin(box[d], fmin(g->a[d], g->b[d]));
            box[2 + d] = fmax(box[2 + d], fmax(g->a[d], g->b[d]));
        }
    }
    *out = s;
    *n = c;
    return 0;
}

/* Appends the quadtree's corners as isotropic points. */
static int add_points(const nof_host *h, nof_stage *st, nof_mesh *m, const double *xy, size_t n)
{
    if ((size_t)m->np + n > (size_t)INT32_MAX - 8)
        return h->fail(st, NOF_EALGO, "2d-quadtree: %zu points do not fit the index type", n);
    int rc = h->mesh_reserve(m, m->np + (nof_idx)n, m->nb, m->ne, m->ncell, m->ncellv);
    for (size_t i = 0; i < n && rc == 0; i++)
        rc = h->mesh_add_point(m, xy + 2 * i, NOF_LAYER_NONE, NOF_NONE, NOF_PF_STEINER, NULL);
    return rc ? h->fail(st, rc, "2d-quadtree: out of memory adding %zu points", n) : 0;
}

static int quadtree_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-quadtree: the mesh is %dD, expected 2D", (int)m->dim);
    if (m->np < 3)
        return h->fail(st, NOF_EGEOM, "2d-quadtree: the mesh has %d points, needs at least 3",
                       (int)m->np);
    if (!h->dt2)
        return h->fail(st, NOF_EUNSUP, "2d-quadtree: the host has no 2D Delaunay kernel");
    const double t0 = h->wtime();
    quadtree q = {.h = h, .st = st, .m = m, .k = h->dt2, .hint = NOF_NONE};
    q.chosen = calloc((size_t)m->nregions + 1, 1);
    q.cap = calloc((size_t)m->nregions + 1, sizeof *q.cap);
    qt2_tree tree = {0};
    qt2_segment *seg = NULL;
    double *vxy = NULL;
    size_t nseg = 0, nv = 0;
    int nchosen = 0;
    int rc = q.chosen && q.cap ? 0 : h->fail(st, NOF_ENOMEM, "2d-quadtree: out of memory");
    if (rc == 0)
        rc = choose_regions(&q, h->param_str(st, P_MATERIALS), &nchosen);
    double mincap = HUGE_VAL;
    for (int32_t i = 0; i < m->nregions && rc == 0; i++) {
        nof_region_sizing rs;
        if ((rc = h->sizing_region(st, m->regions[i].id, &rs)))
            break;
        q.cap[i] = rs.maxedgelength > 0 ? rs.maxedgelength : HUGE_VAL;
        if (q.chosen[i])
            mincap = fmin(mincap, q.cap[i]);
    }
    int fill = rc == 0 && nchosen > 0;
    if (fill && (rc = collect_edges(&q)) == 0 && (rc = classification_triangulation(&q)) == 1) {
        rc = 0; /* crossing layer edges: no fill, logged */
        fill = 0;
    }
    if (fill && rc == 0) {
        double box[4];
        rc = void_segments(&q, &seg, &nseg, box);
        if (rc == 0 && nseg == 0)
            h->log(st, NOF_LOG_WARN, "2d-quadtree: no void in the chosen regions (it runs on "
                                     "the layered mesh, before 2d-triangulation)");
        if (rc == 0 && nseg > 0) {
            qt2_init(&tree, box, QT2_MAX_LEVEL);
            const int depth = (int)h->param_int(st, P_MAX_DEPTH), exact = qt2_exact_levels(&tree);
            tree.max_level = depth < exact ? depth : exact;
            const qt2_params p = {
                .size_factor = h->param_real(st, P_SIZE_FACTOR),
                .gradient = h->param_real(st, P_GRADIENT),
                .margin = h->param_real(st, P_MARGIN),
                .cap = mincap,
                .max_level = tree.max_level,
                .max_leaves = (size_t)h->param_int(st, P_MAX_POINTS),
                .pred = h->pred,
            };
            rc = qt2_build(&tree, seg, nseg, &p, classify, &q);
            if (rc == 0)
                rc = qt2_balance(&tree, p.max_leaves);
            if (rc == 0)
                rc = qt2_vertices(&tree, &vxy, &nv);
            if (rc == NOF_EALGO)
                rc = h->fail(st, rc, "2d-quadtree: more than max_points = %lld leaves",
                             (long long)p.max_leaves);
            else if (rc)
                rc = h->fail(st, rc, "2d-quadtree: out of memory building the quadtree");
        }
    }
    if (q.dt)
        q.k->destroy(q.dt);
    const double t1 = h->wtime();
    if (rc == 0)
        rc = add_points(h, st, m, vxy, nv);
    if (rc == 0) {
        bmcdt_engine e;
        rc = bmcdt_engine_init(&e, h, st, m, 0.25, INT32_MAX - 8);
        if (rc == 0)
            rc = bmcdt_engine_label(&e, m);
        if (rc == 0)
            rc = bmcdt_engine_export(&e, m);
        bmcdt_engine_free(&e);
    }
    if (rc == 0) {
        h->log(st, NOF_LOG_INFO,
               "2d-quadtree: %zu leaves (deepest level %d), %zu points added in %d regions; "
               "quadtree %.1f ms, triangulation %.1f ms", tree.nleaf, tree.max_level, nv, nchosen,
               1e3 * (t1 - t0), 1e3 * (h->wtime() - t1));
        h->report(st, "regions", nchosen);
        h->report(st, "void_edges", (double)nseg);
        h->report(st, "leaves", (double)tree.nleaf);
        h->report(st, "points_added", (double)nv);
        h->report(st, "triangles", m->ne);
    }
    qt2_free(&tree);
    free(vxy);
    free(seg);
    free(q.edge);
    free(q.chosen);
    free(q.cap);
    return rc;
}

static const nof_plugin quadtree_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-quadtree",
    .version = "1.0",
    .summary = "fills the isotropic void of chosen materials with a balanced dyadic quadtree "
               "(non-obtuse Delaunay triangles) and triangulates the mesh",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = quadtree_run,
};
NOF_PLUGIN_DEFINE(quadtree_plugin)
