/* The conforming surface recovery of 3d-deltri (thesis 4.3.1), shared with 3d-bmcdt (which
 * re-runs the Delaunay construction with the constraints as input, thesis 4.3.4).
 *
 * The points of the mesh are tetrahedralised in a box `box` times their bounding box; the
 * surface triangles (the mesh's boundary entities) are recovered as Delaunay faces by
 * Steiner points ON them (conforming, Shewchuk's approach): a surface triangle that is
 * missing, or whose equatorial sphere holds one of the two apexes next to it, has its
 * longest edge bisected; a fold edge (its surface triangles not coplanar) that is missing
 * or whose diametral sphere holds a vertex around it is bisected.  A bisection splits every
 * surface triangle at that edge, so the surface stays conforming.  Then every triangle is a
 * Delaunay face with an empty equatorial sphere and every fold edge has an empty diametral
 * sphere.  Regions are labelled by flooding from the region points (or, for a mesh without
 * them, from its elements) without crossing the surface; the outside (and holes) is
 * removed.  The surface triangles are written back as boundary entities (marker, flags and
 * input facet kept) with their regions on both sides and locked faces on the elements. */
#include "deltri_recover.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/delaunay3d.h>

typedef struct surface {
    nof_idx *tri;     /* 3 per triangle, dt point ids */
    int32_t *marker;
    int32_t *facet;   /* the input facet (bfacet) it lies on */
    uint32_t *flags;  /* NOF_BF_* of the entity it came from */
    double *hmax;     /* longest edge allowed (hglob), HUGE_VAL for none */
    nof_idx n, cap;
} surface;

typedef struct split_rec {
    nof_idx a, b, mid; /* edge a < b and its split point */
    int strip_cross;   /* a cross edge of a strip: split at the midpoint, as all of them */
} split_rec;

typedef struct deltri {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    nof_dt3 *dt;
    nof_idx *dt2mesh; /* dt point id -> mesh point id, NOF_NONE for the box corners */
    nof_idx ndt, dt2mesh_cap;
    surface s;
    int64_t steiner, budget;
    nof_idx np0; /* input points; the box corners follow them in the triangulation */
    split_rec *sp; /* edges to bisect in this pass */
    nof_idx nsp, sp_cap;
    struct strip_key *strips; /* strips whose cross edges are all bisected in this pass */
    nof_idx nstrips, strips_cap;
    int use_hglob;
    /* points whose volume gets a region: the region points, or one point per element of a
     * mesh without them */
    const double *seed_xyz;
    const int32_t *seed_region;
    nof_idx nseeds;
    /* Passes after the first look only at what the last batch can have changed: a surface
     * triangle or edge whose neighbourhood a Bowyer-Watson cavity touched has all its
     * vertices on the cavity, hence next to a new point (near_new); all_dirty: look at all */
    uint8_t *near_new;
    nof_idx near_cap;
    int all_dirty;
} deltri;


static int surf_add(deltri *d, nof_idx a, nof_idx b, nof_idx c, int32_t marker, int32_t facet,
                    uint32_t flags, double hmax)
{
    surface *s = &d->s;
    if (s->n == s->cap) {
        nof_idx cap = s->cap;
        if (nof_array_reserve((void **)&s->tri, &cap, s->n + 1, 3 * sizeof *s->tri))
            return NOF_ENOMEM;
        cap = s->cap;
        if (nof_array_reserve((void **)&s->marker, &cap, s->n + 1, sizeof *s->marker))
            return NOF_ENOMEM;
        cap = s->cap;
        if (nof_array_reserve((void **)&s->facet, &cap, s->n + 1, sizeof *s->facet))
            return NOF_ENOMEM;
        cap = s->cap;
        if (nof_array_reserve((void **)&s->flags, &cap, s->n + 1, sizeof *s->flags))
            return NOF_ENOMEM;
        cap = s->cap;
        if (nof_array_reserve((void **)&s->hmax, &cap, s->n + 1, sizeof *s->hmax))
            return NOF_ENOMEM;
        s->cap = cap;
    }
    s->tri[3 * s->n] = a;
    s->tri[3 * s->n + 1] = b;
    s->tri[3 * s->n + 2] = c;
    s->hmax[s->n] = hmax;
    s->facet[s->n] = facet;
    s->flags[s->n] = flags;
    s->marker[s->n++] = marker;
    return 0;
}

static const double *P(const deltri *d, nof_idx i) { return d->h->dt3->point(d->dt, i); }

static double dist2(const double *p, const double *q)
{
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
           (p[2] - q[2]) * (p[2] - q[2]);
}


/* The apexes of the two tetrahedra at face code `face` (NOF_NONE for a hull side). */
static void face_apexes(const deltri *d, nof_idx face, nof_idx apex[2])
{
    nof_idx v[4], n[4];
    apex[0] = apex[1] = NOF_NONE;
    if (d->h->dt3->tet(d->dt, face >> 2, v, n, NULL))
        return;
    apex[0] = v[face & 3];
    nof_idx w[4];
    if (n[face & 3] != NOF_NONE && !d->h->dt3->tet(d->dt, n[face & 3] >> 2, w, NULL, NULL))
        apex[1] = w[n[face & 3] & 3];
}

/* Is the surface triangle i a Delaunay face with an empty equatorial sphere? */
static int triangle_ok(deltri *d, nof_idx i, int *rc)
{
    const nof_idx *t = d->s.tri + 3 * i;
    nof_idx face;
    *rc = d->h->dt3->find_face(d->dt, t[0], t[1], t[2], &face);
    if (*rc || face == NOF_NONE)
        return 0;
    nof_idx apex[2];
    face_apexes(d, face, apex);
    for (int k = 0; k < 2; k++)
        if (apex[k] != NOF_NONE &&
            d->h->pred->in_equatorial(P(d, t[0]), P(d, t[1]), P(d, t[2]), P(d, apex[k])) > 0)
            return 0;
    return 1;
}

/* Is edge ab a Delaunay edge with no vertex of the tetrahedra around it strictly inside
 * its diametral sphere? */
static int edge_ok(deltri *d, nof_idx a, nof_idx b, int *rc)
{
    nof_idx t0;
    *rc = d->h->dt3->find_edge(d->dt, a, b, &t0);
    if (*rc || t0 == NOF_NONE)
        return 0;
    /* turn around the edge */
    nof_idx t = t0, prev = NOF_NONE;
    for (int guard = 0; guard < 100000; guard++) {
        nof_idx v[4], n[4];
        if (d->h->dt3->tet(d->dt, t, v, n, NULL))
            return 1; /* a hull side: the box corners are far away */
        int next = -1;
        for (int i = 0; i < 4; i++) {
            if (v[i] == a || v[i] == b)
                continue;
            if (d->h->pred->in_diametral(3, P(d, a), P(d, b), P(d, v[i])) > 0)
                return 0;
            /* leave across the face opposite v[i] that does not lead back */
            if (n[i] != NOF_NONE && (n[i] >> 2) != prev && next < 0)
                next = i;
        }
        if (next < 0 || n[next] == NOF_NONE)
            return 1;
        prev = t;
        t = n[next] >> 2;
        if (t == t0)
            return 1;
    }
    return 1;
}

static int dirty(const deltri *d, nof_idx v) { return d->all_dirty || d->near_new[v]; }

/* near_new := the vertices of the tetrahedra that have a point with id >= id0. */
static int mark_near_new(deltri *d, nof_idx id0)
{
    const nof_host *h = d->h;
    nof_idx np = h->dt3->npoints(d->dt), nslots = h->dt3->tet_slots(d->dt);
    if (nof_array_reserve((void **)&d->near_new, &d->near_cap, np, 1))
        return h->fail(d->st, NOF_ENOMEM, "out of memory");
    memset(d->near_new, 0, (size_t)np);
    for (nof_idx t = 0; t < nslots; t++) {
        nof_idx v[4];
        if (h->dt3->tet(d->dt, t, v, NULL, NULL))
            continue;
        if (v[0] >= id0 || v[1] >= id0 || v[2] >= id0 || v[3] >= id0)
            for (int i = 0; i < 4; i++)
                d->near_new[v[i]] = 1;
    }
    d->all_dirty = 0;
    return 0;
}

static int queue_split(deltri *d, nof_idx a, nof_idx b, int strip_cross)
{
    if (nof_array_reserve((void **)&d->sp, &d->sp_cap, d->nsp + 1, sizeof *d->sp))
        return d->h->fail(d->st, NOF_ENOMEM, "out of memory");
    d->sp[d->nsp++] = (split_rec){a < b ? a : b, a < b ? b : a, NOF_NONE, strip_cross};
    return 0;
}


/* A strip of an extruded facet (3d-surface's exact strips): the two lines parallel to the
 * axis that its triangles' vertices lie on, by their other two coordinates.  Each strip is
 * exactly planar, neighbouring strips are not.  Bisecting one cross edge alone would put a
 * triangle across three lines, a fold on every side, and each repair of those makes more;
 * bisecting every cross edge of the strip instead puts all midpoints on one new line (the
 * same rounded midpoint of the two lines' coordinates), so the strip becomes two exact
 * strips. */
typedef struct strip_key {
    int axis;
    double l0[2], l1[2]; /* the lines' coordinates (axis+1, axis+2), l0 < l1 */
} strip_key;

static int cmp_strip(const void *x, const void *y)
{
    const strip_key *p = x, *q = y;
    if (p->axis != q->axis)
        return p->axis < q->axis ? -1 : 1;
    const double *u = p->l0, *v = q->l0;
    for (int k = 0; k < 4; k++) {
        double a = k < 2 ? u[k] : p->l1[k - 2], b = k < 2 ? v[k] : q->l1[k - 2];
        if (a != b)
            return a < b ? -1 : 1;
    }
    return 0;
}

/* Do points a and b have the same coordinates other than axis? */
static int same_line(const double *a, const double *b, int axis)
{
    return a[(axis + 1) % 3] == b[(axis + 1) % 3] && a[(axis + 2) % 3] == b[(axis + 2) % 3];
}

/* 1 when triangle t is a strip triangle (two vertices on one line parallel to an axis, the
 * third on another, the plane through them perpendicular to no axis), with its strip. */
static int strip_of(const deltri *d, const nof_idx *t, strip_key *key)
{
    const double *p[3] = {P(d, t[0]), P(d, t[1]), P(d, t[2])};
    for (int axis = 0; axis < 3; axis++)
        for (int k = 0; k < 3; k++) {
            const double *a = p[k], *b = p[(k + 1) % 3], *c = p[(k + 2) % 3];
            int u = (axis + 1) % 3, v = (axis + 2) % 3;
            if (!same_line(a, b, axis) || c[u] == a[u] || c[v] == a[v])
                continue;
            int lt = a[u] < c[u] || (a[u] == c[u] && a[v] < c[v]);
            const double *lo = lt ? a : c, *hi = lt ? c : a;
            *key = (strip_key){axis, {lo[u], lo[v]}, {hi[u], hi[v]}};
            return 1;
        }
    return 0;
}

typedef struct cross_rec {
    nof_idx a, b; /* a cross edge a < b of a strip triangle */
    strip_key key;
} cross_rec;

static int cmp_cross(const void *x, const void *y)
{
    const cross_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return p->b < q->b ? -1 : p->b > q->b;
}

/* The queued edges that are cross edges of a strip (whichever triangle at them failed)
 * take their whole strip with them: every cross edge of it is queued, all at their
 * midpoints. */
static int queue_strip_splits(deltri *d)
{
    size_t n = 0, cap = 0;
    cross_rec *ce = NULL;
    for (nof_idx i = 0; i < d->s.n; i++) {
        const nof_idx *t = d->s.tri + 3 * i;
        strip_key key;
        if (!strip_of(d, t, &key))
            continue;
        for (int k = 0; k < 3; k++) {
            nof_idx a = t[k], b = t[(k + 1) % 3];
            if (same_line(P(d, a), P(d, b), key.axis))
                continue;
            if (n == cap) {
                cross_rec *g = realloc(ce, (cap = cap ? 2 * cap : 1024) * sizeof *ce);
                if (!g) {
                    free(ce);
                    return NOF_ENOMEM;
                }
                ce = g;
            }
            ce[n++] = (cross_rec){a < b ? a : b, a < b ? b : a, key};
        }
    }
    if (!n)
        return 0;
    qsort(ce, n, sizeof *ce, cmp_cross);
    d->nstrips = 0;
    for (nof_idx i = 0; i < d->nsp; i++) {
        cross_rec k = {d->sp[i].a, d->sp[i].b, {0, {0, 0}, {0, 0}}};
        const cross_rec *r = bsearch(&k, ce, n, sizeof *ce, cmp_cross);
        if (!r)
            continue;
        d->sp[i].strip_cross = 1;
        if (nof_array_reserve((void **)&d->strips, &d->strips_cap, d->nstrips + 1,
                              sizeof *d->strips)) {
            free(ce);
            return NOF_ENOMEM;
        }
        d->strips[d->nstrips++] = r->key;
    }
    if (d->nstrips)
        qsort(d->strips, (size_t)d->nstrips, sizeof *d->strips, cmp_strip);
    for (size_t i = 0; i < n && d->nstrips; i++)
        if ((i == 0 || cmp_cross(ce + i, ce + i - 1)) &&
            bsearch(&ce[i].key, d->strips, (size_t)d->nstrips, sizeof *d->strips, cmp_strip) &&
            queue_split(d, ce[i].a, ce[i].b, 1)) {
            free(ce);
            return NOF_ENOMEM;
        }
    free(ce);
    return 0;
}

static int cmp_split(const void *x, const void *y)
{
    const split_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return p->b < q->b ? -1 : p->b > q->b;
}

static nof_idx split_mid(const deltri *d, nof_idx a, nof_idx b)
{
    split_rec k = {a < b ? a : b, a < b ? b : a, 0, 0};
    const split_rec *r = bsearch(&k, d->sp, (size_t)d->nsp, sizeof *d->sp, cmp_split);
    return r ? r->mid : NOF_NONE;
}

/* Is dt point v a vertex of the input geometry? */
static int input_vertex(const deltri *d, nof_idx v)
{
    nof_idx mv = d->dt2mesh[v];
    return mv != NOF_NONE && d->m->pflags && (d->m->pflags[mv] & NOF_PF_INPUT);
}

/* Where edge r is split: its midpoint, or, when exactly one end is an input vertex, the
 * point at the power of two distance from it nearest to half the length (concentric
 * shells, Ruppert/Shewchuk: edges meeting at a small angle are then split at the same
 * distances from their common vertex and stop encroaching each other; midpoints run into
 * the vertex).  Cross edges of strips keep their midpoints (one new line per strip).
 * Equal coordinates stay exact (axis-aligned facets, strip lines). */
static void split_point(const deltri *d, const split_rec *r, double *x)
{
    const double *pa = P(d, r->a), *pb = P(d, r->b);
    double t = 0.5;
    int ia = input_vertex(d, r->a), ib = input_vertex(d, r->b);
    if (!r->strip_cross && ia != ib) {
        double l = sqrt(dist2(pa, pb)), s = exp2(nearbyint(log2(0.5 * l)));
        if (ib) {
            const double *tmp = pa;
            pa = pb;
            pb = tmp;
        }
        if (s > 0 && s < l)
            t = s / l;
    }
    for (int k = 0; k < 3; k++)
        x[k] = pa[k] == pb[k] ? pa[k] : t == 0.5 ? 0.5 * (pa[k] + pb[k]) : pa[k] + t * (pb[k] - pa[k]);
}

/* Bisects the queued edges: their midpoints go into the triangulation (one batch) and the
 * mesh, and every surface triangle is split at its bisected edges, longest first, so that
 * triangles sharing an edge are split alike and the surface stays conforming. */
static int apply_splits(deltri *d)
{
    const nof_host *h = d->h;
    qsort(d->sp, (size_t)d->nsp, sizeof *d->sp, cmp_split);
    nof_idx n = 0;
    for (nof_idx i = 0; i < d->nsp; i++)
        if (n == 0 || cmp_split(&d->sp[i], &d->sp[n - 1]))
            d->sp[n++] = d->sp[i];
        else
            d->sp[n - 1].strip_cross |= d->sp[i].strip_cross;
    d->nsp = n;
    if (d->steiner + n > d->budget)
        return h->fail(d->st, NOF_EALGO, "boundary recovery needs more than maxsteiner = %lld "
                       "Steiner points", (long long)d->budget);
    double *x = malloc(3 * (size_t)n * sizeof *x);
    nof_idx *merged = malloc((size_t)n * sizeof *merged);
    int rc = x && merged ? 0 : NOF_ENOMEM;
    for (nof_idx i = 0; i < n && !rc; i++)
        split_point(d, d->sp + i, x + 3 * i);
    nof_idx id0 = h->dt3->npoints(d->dt);
    if (!rc && (rc = h->dt3->insert_points(d->dt, x, n, merged)))
        rc = h->fail(d->st, rc, "%s", h->dt3->error(d->dt));
    if (!rc && nof_array_reserve((void **)&d->dt2mesh, &d->dt2mesh_cap, id0 + n, sizeof *d->dt2mesh))
        rc = NOF_ENOMEM;
    for (nof_idx i = 0; i < n && !rc; i++) {
        if (merged[i] != id0 + i) {
            rc = h->fail(d->st, NOF_EGEOM, "the midpoint of edge (%d, %d) coincides with a point",
                         (int)d->sp[i].a, (int)d->sp[i].b);
            break;
        }
        nof_idx mid;
        if (h->mesh_add_point(d->m, x + 3 * i, NOF_LAYER_NONE, NOF_NONE,
                              NOF_PF_BOUNDARY | NOF_PF_STEINER, &mid))
            rc = NOF_ENOMEM;
        d->dt2mesh[id0 + i] = mid;
        d->sp[i].mid = id0 + i;
    }
    free(x);
    free(merged);
    if (rc == NOF_ENOMEM)
        return h->fail(d->st, NOF_ENOMEM, "out of memory");
    if (rc)
        return rc;
    d->steiner += n;
    nof_idx n0 = d->s.n;
    for (nof_idx i0 = 0; i0 < n0; i0++) {
        nof_idx stack[64], top = 0;
        stack[top++] = i0;
        while (top) {
            nof_idx i = stack[--top];
            nof_idx *t = d->s.tri + 3 * i;
            int best = -1;
            double bl = -1;
            for (int k = 0; k < 3; k++)
                if (split_mid(d, t[k], t[(k + 1) % 3]) != NOF_NONE) {
                    double l = dist2(P(d, t[k]), P(d, t[(k + 1) % 3]));
                    if (l > bl) {
                        bl = l;
                        best = k;
                    }
                }
            if (best < 0)
                continue;
            nof_idx u = t[best], w = t[(best + 1) % 3], o = t[(best + 2) % 3];
            nof_idx mid = split_mid(d, u, w);
            t[0] = u;
            t[1] = mid;
            t[2] = o;
            nof_idx j = d->s.n;
            if (surf_add(d, mid, w, o, d->s.marker[i], d->s.facet[i], d->s.flags[i], d->s.hmax[i]))
                return h->fail(d->st, NOF_ENOMEM, "out of memory");
            if (top + 2 > 64)
                return h->fail(d->st, NOF_EALGO, "surface subdivision too deep");
            stack[top++] = i;
            stack[top++] = j;
        }
    }
    d->nsp = 0;
    return 0;
}

/* Is the midpoint of ab exactly representable (a + b exact in every coordinate)?  Then it
 * lies exactly on ab, and on the plane of an exactly planar strip or facet. */
static int exact_midpoint(const double *a, const double *b)
{
    for (int k = 0; k < 3; k++) {
        double s = a[k] + b[k], bb = s - a[k];
        if ((a[k] - (s - bb)) + (b[k] - bb) != 0)
            return 0;
    }
    return 1;
}

/* The edge of triangle t to bisect when it fails: its longest edge, unless that one's
 * midpoint would be rounded while an edge at least half as long has an exact midpoint (a
 * rounded midpoint on a sloped facet is off its plane: every edge near it becomes a fold). */
static int split_edge_of(const deltri *d, const nof_idx *t, int longest)
{
    const double *p = P(d, t[longest]), *q = P(d, t[(longest + 1) % 3]);
    double l = dist2(p, q);
    strip_key key;
    if (strip_of(d, t, &key)) {
        /* the edge along a line keeps both strips (a cross edge splits the whole strip) */
        for (int k = 0; k < 3; k++) {
            const double *a = P(d, t[k]), *b = P(d, t[(k + 1) % 3]);
            if (same_line(a, b, key.axis) && dist2(a, b) >= 0.25 * l)
                return k;
        }
        return longest;
    }
    if (exact_midpoint(p, q))
        return longest;
    int best = longest;
    double bl = -1;
    for (int k = 0; k < 3; k++) {
        const double *a = P(d, t[k]), *b = P(d, t[(k + 1) % 3]);
        double lk = dist2(a, b);
        if (k != longest && lk >= 0.25 * l && lk > bl && exact_midpoint(a, b)) {
            best = k;
            bl = lk;
        }
    }
    return best;
}

static nof_idx longest_edge(const deltri *d, const nof_idx *t)
{
    int best = 0;
    double bl = -1;
    for (int k = 0; k < 3; k++) {
        const double *p = P(d, t[k]), *q = P(d, t[(k + 1) % 3]);
        double l = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]);
        if (l > bl) {
            bl = l;
            best = k;
        }
    }
    return best;
}

typedef struct edge_rec {
    nof_idx a, b, tri;
} edge_rec;

/* The surface's edges, each occurrence (a < b, triangle), in (a, b, tri) order: a counting
 * sort by a (ids are dense), then the few edges of each a by (b, tri). */
static edge_rec *surface_edges(deltri *d, size_t *ne)
{
    nof_idx n = d->s.n, np = d->h->dt3->npoints(d->dt);
    size_t m = 3 * (size_t)n;
    edge_rec *e = malloc((m ? m : 1) * sizeof *e);
    size_t *start = calloc((size_t)np + 1, sizeof *start);
    if (!e || !start) {
        free(e);
        free(start);
        return NULL;
    }
    for (size_t q = 0; q < m; q++) {
        nof_idx a = d->s.tri[q], b = d->s.tri[q % 3 == 2 ? q - 2 : q + 1];
        start[(a < b ? a : b) + 1]++;
    }
    for (nof_idx v = 0; v < np; v++)
        start[v + 1] += start[v];
    for (nof_idx i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            nof_idx a = d->s.tri[3 * i + k], b = d->s.tri[3 * i + (k + 1) % 3];
            e[start[a < b ? a : b]++] = (edge_rec){a < b ? a : b, a < b ? b : a, i};
        }
    /* start[v] is now the end of v's run: insertion sort each run by (b, tri) */
    for (nof_idx v = 0, lo = 0; v < np; lo = (nof_idx)start[v++]) {
        for (size_t q = (size_t)lo + 1; q < start[v]; q++) {
            edge_rec x = e[q];
            size_t r = q;
            while (r > (size_t)lo && (e[r - 1].b > x.b || (e[r - 1].b == x.b && e[r - 1].tri > x.tri))) {
                e[r] = e[r - 1];
                r--;
            }
            e[r] = x;
        }
    }
    free(start);
    *ne = m;
    return e;
}

static nof_idx third_vertex(const nof_idx *t, nof_idx a, nof_idx b)
{
    for (int k = 0; k < 3; k++)
        if (t[k] != a && t[k] != b)
            return t[k];
    return NOF_NONE;
}

/* Sides of c and e with respect to line ab, in the plane of the coplanar points a, b, c,
 * e: decided in the coordinate projection where abc is not degenerate. */
static int opposite_in_plane(const deltri *d, nof_idx a, nof_idx b, nof_idx c, nof_idx e)
{
    static const int axes[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    for (int k = 0; k < 3; k++) {
        int x = axes[k][0], y = axes[k][1];
        double A[2] = {P(d, a)[x], P(d, a)[y]}, B[2] = {P(d, b)[x], P(d, b)[y]},
               C[2] = {P(d, c)[x], P(d, c)[y]}, E[2] = {P(d, e)[x], P(d, e)[y]};
        double oc = d->h->pred->orient2d(A, B, C);
        if (oc == 0)
            continue;
        double oe = d->h->pred->orient2d(A, B, E);
        return (oc > 0 && oe < 0) || (oc < 0 && oe > 0);
    }
    return 0;
}

/* Coplanarity of the two triangles at edge ab (third vertices c and x): 2 exactly, 1 up to
 * the rounding of a facet written as planar (the file format only promises 1e-12 of the
 * facet's size; the boundary triangles do not say which facet they came from), 0 not. */
static int coplanar_pair(const deltri *d, nof_idx a, nof_idx b, nof_idx c, nof_idx x)
{
    /* axis-aligned facets, the common case: exactly flat without the exact predicate (four
     * coplanar points are its slowest input) */
    for (int k = 0; k < 3; k++)
        if (P(d, a)[k] == P(d, b)[k] && P(d, a)[k] == P(d, c)[k] && P(d, a)[k] == P(d, x)[k])
            return 2;
    double o = d->h->pred->orient3d(P(d, a), P(d, b), P(d, c), P(d, x));
    if (o == 0)
        return 2;
    double l = fmax(fmax(dist2(P(d, a), P(d, b)), dist2(P(d, a), P(d, c))),
                    fmax(dist2(P(d, a), P(d, x)), dist2(P(d, b), P(d, x))));
    return fabs(o) <= 1e-10 * l * sqrt(l) ? 1 : 0;
}

/* An edge between exactly two coplanar surface triangles of one marker is a diagonal of a
 * planar patch: it may be flipped.  Every other edge (fold, marker change, border, three
 * or more triangles) is a constraint of the surface.  Returns the coplanarity (2 exact,
 * 1 facet rounding) of a flippable edge, 0 for a constraint. */
static int flippable(const deltri *d, const edge_rec *e, size_t i, size_t j)
{
    if (j - i != 2 || d->s.marker[e[i].tri] != d->s.marker[e[i + 1].tri])
        return 0;
    const nof_idx *t0 = d->s.tri + 3 * e[i].tri, *t1 = d->s.tri + 3 * e[i + 1].tri;
    return coplanar_pair(d, e[i].a, e[i].b, third_vertex(t0, e[i].a, e[i].b),
                         third_vertex(t1, e[i].a, e[i].b));
}

/* For four exactly coplanar, cocircular points (a tie: either diagonal is Delaunay) the
 * tetrahedralisation's perturbation has chosen one; 1 when it chose the other diagonal cx,
 * so the surface follows it instead of splitting a triangle that is only missing by the
 * tie. */
static int tie_flip_matches(deltri *d, nof_idx a, nof_idx b, nof_idx c, nof_idx x)
{
    nof_idx f0, f1;
    if (d->h->dt3->find_face(d->dt, a, b, c, &f0) || f0 != NOF_NONE)
        return 0;
    if (d->h->dt3->find_face(d->dt, c, x, a, &f1) || f1 == NOF_NONE)
        return 0;
    return d->h->dt3->find_face(d->dt, x, b, c, &f1) == 0 && f1 != NOF_NONE;
}

/* Lawson flips in the planar patches until every diagonal is Delaunay in its plane (ties
 * follow the tetrahedralisation). */
static int flip_surface(deltri *d)
{
    for (int flipped = 1; flipped;) {
        flipped = 0;
        size_t ne;
        edge_rec *e = surface_edges(d, &ne);
        uint8_t *touched = calloc((size_t)(d->s.n ? d->s.n : 1), 1);
        if (!e || !touched) {
            free(e);
            free(touched);
            return d->h->fail(d->st, NOF_ENOMEM, "out of memory");
        }
        for (size_t i = 0; i < ne;) {
            size_t j = i + 1;
            while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b)
                j++;
            int flat = 0;
            if ((dirty(d, e[i].a) || dirty(d, e[i].b)) && !touched[e[i].tri] &&
                (flat = flippable(d, e, i, j)) && !touched[e[i + 1].tri]) {
                nof_idx *t0 = d->s.tri + 3 * e[i].tri, *t1 = d->s.tri + 3 * e[i + 1].tri;
                /* t0 = (a, b, c) with the shared edge running a -> b in it */
                int k = 0;
                while (!((t0[k] == e[i].a || t0[k] == e[i].b) &&
                         (t0[(k + 1) % 3] == e[i].a || t0[(k + 1) % 3] == e[i].b)))
                    k++;
                nof_idx a = t0[k], b = t0[(k + 1) % 3], c = t0[(k + 2) % 3];
                nof_idx x = third_vertex(t1, a, b);
                double in = d->h->pred->in_equatorial(P(d, a), P(d, b), P(d, c), P(d, x));
                if (in == 0 && flat == 2)
                    in = tie_flip_matches(d, a, b, c, x);
                if (in > 0 && opposite_in_plane(d, a, b, c, x) && opposite_in_plane(d, c, x, a, b)) {
                    t0[0] = c, t0[1] = a, t0[2] = x;
                    t1[0] = x, t1[1] = b, t1[2] = c;
                    if (!d->all_dirty)
                        d->near_new[a] = d->near_new[b] = d->near_new[c] = d->near_new[x] = 1;
                    touched[e[i].tri] = touched[e[i + 1].tri] = 1;
                    flipped = 1;
                }
            }
            i = j;
        }
        free(e);
        free(touched);
    }
    return 0;
}

/* One pass over the constraint edges of the surface: bisects those that are missing or
 * whose diametral sphere holds a vertex. */
static int fold_pass(deltri *d, int *changed)
{
    size_t ne;
    edge_rec *e = surface_edges(d, &ne);
    if (!e)
        return d->h->fail(d->st, NOF_ENOMEM, "out of memory");
    int rc = 0;
    for (size_t i = 0; i < ne && !rc;) {
        size_t j = i + 1;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b)
            j++;
        /* a constraint edge, or a diagonal that is not exactly flat (a feature edge of the
         * BMCDT all the same) */
        if ((dirty(d, e[i].a) || dirty(d, e[i].b)) && flippable(d, e, i, j) != 2 &&
            !edge_ok(d, e[i].a, e[i].b, &rc) && !rc) {
            rc = queue_split(d, e[i].a, e[i].b, 0);
            *changed = 1;
        }
        i = j;
    }
    free(e);
    return rc;
}

/* The boundary-grid edge length hglob at a marker between regions left and right (the
 * sizing of the pipeline or of the geometry's sidecar; capped by the regions'
 * maxedgelength when they are known); with use_hglob off, no limit. */
static double hglob(deltri *d, int32_t marker, int32_t left, int32_t right)
{
    if (!d->use_hglob)
        return HUGE_VAL;
    nof_boundary_sizing bs;
    if (d->h->sizing_boundary(d->st, marker, left, right, NOF_NONE, &bs) || !(bs.hglob > 0))
        return HUGE_VAL;
    return bs.hglob;
}

/* Repairs that grow by half again, pass after pass, do not converge (a facet whose rounded
 * points can never be made coplanar: sloped, but neither axis-aligned nor an exact strip):
 * the stage stops with the facet that needs most of them instead of running into the
 * Steiner budget. */
/* 8 passes: the repairs of a diverging recovery double about every pass (a z-rotated cube
 * corner: 228, 294, 473, ... 484128), so 12 passes of growth after one slower pass ran into
 * maxsteiner after 51 s; no case of the randomized suite (500) grows 8 passes in a row */
enum { DIVERGE_PASSES = 8, DIVERGE_STEINER = 20000 };

static int diverged(deltri *d, int64_t repairs, int pass)
{
    nof_idx nf = 0;
    for (nof_idx i = 0; i < d->s.n; i++)
        if (d->s.facet[i] >= 0 && (nof_idx)d->s.facet[i] + 1 > nf)
            nf = (nof_idx)d->s.facet[i] + 1;
    int64_t *count = calloc((size_t)(nf ? nf : 1), sizeof *count);
    if (!count)
        return d->h->fail(d->st, NOF_ENOMEM, "out of memory");
    /* the surface triangles at a queued split, by facet */
    qsort(d->sp, (size_t)d->nsp, sizeof *d->sp, cmp_split);
    for (nof_idx j = 0; j < d->s.n; j++)
        for (int k = 0; k < 3 && d->s.facet[j] >= 0; k++) {
            const nof_idx *t = d->s.tri + 3 * j;
            nof_idx a = t[k], b = t[(k + 1) % 3];
            split_rec key = {a < b ? a : b, a < b ? b : a, 0, 0};
            if (bsearch(&key, d->sp, (size_t)d->nsp, sizeof *d->sp, cmp_split)) {
                count[d->s.facet[j]]++;
                break;
            }
        }
    nof_idx worst = 0;
    for (nof_idx f = 1; f < nf; f++)
        if (count[f] > count[worst])
            worst = f;
    int32_t marker = 0;
    for (nof_idx i = 0; i < d->s.n; i++)
        if (d->s.facet[i] == (int32_t)worst) {
            marker = d->s.marker[i];
            break;
        }
    free(count);
    return d->h->fail(d->st, NOF_EALGO, "boundary recovery does not converge: %lld repairs in "
                      "pass %d after %d passes of growth, %lld Steiner points; most at input "
                      "facet %d (marker %d): a sloped facet that is neither axis-aligned nor an "
                      "extruded strip (docs/3d.md) cannot be made exactly planar", (long long)repairs,
                      pass, (int)DIVERGE_PASSES, (long long)d->steiner, (int)worst, (int)marker);
}

static int recover(deltri *d)
{
    d->all_dirty = 1;
    int64_t last_repairs = 0;
    int growing = 0;
    for (int changed = 1, pass = 0; changed; pass++) {
        changed = 0;
        d->h->log(d->st, NOF_LOG_DEBUG, "recovery pass %d: %d surface triangles, %lld Steiner "
                  "points", pass, (int)d->s.n, (long long)d->steiner);
        int rc = flip_surface(d);
        int64_t hglob_splits = 0;
        if (!rc)
            rc = fold_pass(d, &changed);
        for (nof_idx i = 0; i < d->s.n && !rc; i++) {
            const nof_idx *t = d->s.tri + 3 * i;
            if (!dirty(d, t[0]) && !dirty(d, t[1]) && !dirty(d, t[2]))
                continue;
            int k = (int)longest_edge(d, t);
            double h = d->s.hmax[i];
            int too_long = dist2(P(d, t[k]), P(d, t[(k + 1) % 3])) > h * h;
            if (!too_long && triangle_ok(d, i, &rc))
                continue;
            if (rc)
                return d->h->fail(d->st, rc, "%s", d->h->dt3->error(d->dt));
            if (!too_long)
                k = split_edge_of(d, t, k);
            rc = queue_split(d, t[k], t[(k + 1) % 3], 0);
            hglob_splits += too_long;
            changed = 1;
        }
        if (!rc && changed && queue_strip_splits(d))
            rc = d->h->fail(d->st, NOF_ENOMEM, "out of memory");
        int64_t repairs = (int64_t)d->nsp - hglob_splits; /* hglob refinement grows legitimately */
        growing = last_repairs > 0 && repairs > last_repairs + last_repairs / 2 ? growing + 1 : 0;
        last_repairs = repairs;
        if (!rc && growing >= DIVERGE_PASSES && d->steiner > DIVERGE_STEINER)
            return diverged(d, repairs, pass);
        nof_idx id0 = d->h->dt3->npoints(d->dt);
        if (!rc && changed)
            rc = apply_splits(d);
        if (!rc && changed)
            rc = mark_near_new(d, id0);
        if (rc)
            return rc;
    }
    return 0;
}

typedef struct face_key {
    nof_idx v[3];
    nof_idx tri;
} face_key;

static int cmp_face(const void *x, const void *y)
{
    const face_key *p = x, *q = y;
    for (int i = 0; i < 3; i++)
        if (p->v[i] != q->v[i])
            return p->v[i] < q->v[i] ? -1 : 1;
    return 0;
}

static void sort3(nof_idx *v)
{
    if (v[0] > v[1]) { nof_idx t = v[0]; v[0] = v[1]; v[1] = t; }
    if (v[1] > v[2]) { nof_idx t = v[1]; v[1] = v[2]; v[2] = t; }
    if (v[0] > v[1]) { nof_idx t = v[0]; v[0] = v[1]; v[1] = t; }
}

/* The surface triangle with vertices a, b, c (any order), or NOF_NONE. */
static nof_idx surface_lookup(const face_key *keys, nof_idx n, nof_idx a, nof_idx b, nof_idx c)
{
    face_key k = {{a, b, c}, 0};
    sort3(k.v);
    const face_key *f = bsearch(&k, keys, (size_t)n, sizeof *keys, cmp_face);
    return f ? f->tri : NOF_NONE;
}

#define UNSET_REGION INT32_MIN

/* Regions by flooding from the region points without crossing the surface: *reg_out
 * (per slot, UNSET_REGION outside) and *keys_out (the sorted surface triangles), both
 * allocated here. */
static int label(deltri *d, int32_t **reg_out, face_key **keys_out)
{
    const nof_host *h = d->h;
    nof_idx nslots = h->dt3->tet_slots(d->dt), ns = d->s.n;
    int32_t *reg = malloc((size_t)(nslots ? nslots : 1) * sizeof *reg);
    nof_idx *stack = malloc((size_t)(nslots ? nslots : 1) * sizeof *stack);
    face_key *keys = malloc((size_t)(ns ? ns : 1) * sizeof *keys);
    int rc = 0;
    *reg_out = NULL;
    *keys_out = NULL;
    if (!reg || !stack || !keys) {
        rc = h->fail(d->st, NOF_ENOMEM, "out of memory");
        goto done;
    }
    for (nof_idx i = 0; i < ns; i++) {
        memcpy(keys[i].v, d->s.tri + 3 * i, sizeof keys[i].v);
        sort3(keys[i].v);
        keys[i].tri = i;
    }
    qsort(keys, (size_t)ns, sizeof *keys, cmp_face);
    const int32_t unset = UNSET_REGION;
    for (nof_idx t = 0; t < nslots; t++)
        reg[t] = unset;
    for (nof_idx k = 0; k < d->nseeds && !rc; k++) {
        nof_idx t;
        int32_t r = d->seed_region[k];
        if (h->dt3->locate(d->dt, d->seed_xyz + 3 * k, &t)) {
            rc = h->fail(d->st, NOF_EGEOM, "region point %d: %s", (int)k, h->dt3->error(d->dt));
            break;
        }
        if (reg[t] == r)
            continue;
        if (reg[t] != unset) {
            rc = h->fail(d->st, NOF_EGEOM, "region points %d and another lie in one closed "
                         "volume (regions %d and %d)", (int)k, (int)reg[t], (int)r);
            break;
        }
        nof_idx top = 0;
        reg[t] = r;
        stack[top++] = t;
        while (top && !rc) {
            nof_idx u = stack[--top], v[4], n[4];
            h->dt3->tet(d->dt, u, v, n, NULL);
            for (int f = 0; f < 4; f++) {
                if (n[f] == NOF_NONE)
                    continue;
                nof_idx w[3], q = 0;
                for (int i = 0; i < 4; i++)
                    if (i != f)
                        w[q++] = v[i];
                if (surface_lookup(keys, ns, w[0], w[1], w[2]) != NOF_NONE)
                    continue;
                nof_idx nt = n[f] >> 2;
                if (reg[nt] == r)
                    continue;
                if (reg[nt] != unset) {
                    rc = h->fail(d->st, NOF_EGEOM, "regions %d and %d are not separated by the "
                                 "surface", (int)reg[nt], (int)r);
                    break;
                }
                reg[nt] = r;
                stack[top++] = nt;
            }
        }
    }
done:
    free(stack);
    if (rc) {
        free(reg);
        free(keys);
        return rc;
    }
    *reg_out = reg;
    *keys_out = keys;
    return 0;
}

/* Regions on the normal side and the other side of surface triangle i. */
static int triangle_sides(deltri *d, const int32_t *reg, nof_idx i, int32_t side[2])
{
    const nof_host *h = d->h;
    const nof_idx *t = d->s.tri + 3 * i;
    nof_idx face, apex[2];
    side[0] = side[1] = NOF_NONE;
    if (h->dt3->find_face(d->dt, t[0], t[1], t[2], &face) || face == NOF_NONE)
        return h->fail(d->st, NOF_EALGO, "surface triangle %d was lost", (int)i);
    face_apexes(d, face, apex);
    nof_idx slots[2] = {face >> 2, NOF_NONE};
    nof_idx v[4], n[4];
    h->dt3->tet(d->dt, face >> 2, v, n, NULL);
    slots[1] = n[face & 3] == NOF_NONE ? NOF_NONE : n[face & 3] >> 2;
    for (int k = 0; k < 2; k++) {
        if (apex[k] == NOF_NONE || slots[k] == NOF_NONE)
            continue;
        int32_t r = reg[slots[k]] == UNSET_REGION ? NOF_NONE : reg[slots[k]];
        double o = h->pred->orient3d(P(d, t[0]), P(d, t[1]), P(d, t[2]), P(d, apex[k]));
        side[o < 0 ? 0 : 1] = r;
    }
    return 0;
}

/* The labelled tetrahedra, the surface triangles with their regions and the locked
 * faces written into the mesh. */
static int write_mesh(deltri *d, const int32_t *reg, const face_key *keys)
{
    const nof_host *h = d->h;
    nof_mesh *m = d->m;
    nof_idx nslots = h->dt3->tet_slots(d->dt), ns = d->s.n;
    const int32_t unset = UNSET_REGION;
    int rc = 0;
    h->mesh_clear_elements(m);
    for (nof_idx t = 0; t < nslots && !rc; t++) {
        nof_idx v[4];
        if (h->dt3->tet(d->dt, t, v, NULL, NULL) || reg[t] == unset || reg[t] == NOF_NONE)
            continue;
        nof_idx e[4];
        for (int i = 0; i < 4; i++)
            e[i] = d->dt2mesh[v[i]];
        if (e[0] == NOF_NONE || e[1] == NOF_NONE || e[2] == NOF_NONE || e[3] == NOF_NONE) {
            rc = h->fail(d->st, NOF_EGEOM, "region %d reaches the enclosing box: the surface is "
                         "not closed", (int)reg[t]);
            break;
        }
        if (h->mesh_add_element(m, e, reg[t], NULL))
            rc = h->fail(d->st, NOF_ENOMEM, "out of memory");
    }
    if (rc)
        return rc;
    /* boundary entities: the surface triangles with the regions on both sides */
    m->nb = 0;
    for (nof_idx i = 0; i < ns && !rc; i++) {
        const nof_idx *t = d->s.tri + 3 * i;
        int32_t side[2];
        if ((rc = triangle_sides(d, reg, i, side)))
            break;
        nof_idx bv[3] = {d->dt2mesh[t[0]], d->dt2mesh[t[1]], d->dt2mesh[t[2]]};
        nof_idx j;
        if (h->mesh_add_boundary(m, bv, d->s.marker[i], side[0], side[1], d->s.flags[i], &j))
            rc = h->fail(d->st, NOF_ENOMEM, "out of memory");
        else
            m->bfacet[j] = d->s.facet[i];
    }
    if (rc)
        return rc;
    if ((rc = h->mesh_build_adjacency(m)))
        rc = h->fail(d->st, rc, "the tetrahedra do not form a valid mesh");
    /* the surface faces are constraints for the stages after this one (mesh ids below
     * np0 are triangulation ids, later ones are shifted by the 8 box corners) */
    for (nof_idx e = 0; e < m->ne && !rc; e++)
        for (int f = 0; f < 4; f++) {
            nof_idx w[3], q = 0;
            for (int i = 0; i < 4; i++)
                if (i != f) {
                    nof_idx id = m->elem[4 * e + i];
                    w[q++] = id < d->np0 ? id : id + 8;
                }
            if (surface_lookup(keys, ns, w[0], w[1], w[2]) != NOF_NONE)
                m->elock[e] |= 1u << f;
        }
    return rc;
}

/* Recovery, labelling, and again while the regions now known on both sides of surface
 * triangles lower their hglob (the maxedgelength caps) below their edges. */
static int recover_and_label(deltri *d, int32_t **reg, face_key **keys)
{
    for (int round = 0;; round++) {
        int rc = recover(d);
        if (!rc)
            rc = label(d, reg, keys);
        if (rc || !d->use_hglob || round == 8)
            return rc;
        int more = 0;
        for (nof_idx i = 0; i < d->s.n && !rc; i++) {
            int32_t side[2];
            if ((rc = triangle_sides(d, *reg, i, side)))
                break;
            double hm = hglob(d, d->s.marker[i], side[0], side[1]);
            if (hm < d->s.hmax[i])
                d->s.hmax[i] = hm;
            const nof_idx *t = d->s.tri + 3 * i;
            int k = (int)longest_edge(d, t);
            if (dist2(P(d, t[k]), P(d, t[(k + 1) % 3])) > d->s.hmax[i] * d->s.hmax[i])
                more = 1;
        }
        if (rc || !more)
            return rc;
        free(*reg);
        free(*keys);
        *reg = NULL;
        *keys = NULL;
    }
}


/* One point inside every element (its centroid) with the element's region: the seeds of a
 * mesh read without region points. */
static int element_seeds(const nof_mesh *m, double **xyz, int32_t **region)
{
    *xyz = malloc(3 * (size_t)(m->ne ? m->ne : 1) * sizeof **xyz);
    *region = malloc((size_t)(m->ne ? m->ne : 1) * sizeof **region);
    if (!*xyz || !*region)
        return NOF_ENOMEM;
    for (nof_idx e = 0; e < m->ne; e++) {
        for (int k = 0; k < 3; k++) {
            double s = 0;
            for (int i = 0; i < 4; i++)
                s += m->xyz[3 * m->elem[4 * e + i] + k];
            (*xyz)[3 * e + k] = 0.25 * s;
        }
        (*region)[e] = m->eregion[e];
    }
    return 0;
}

int nof3d_recover_surface(const nof_host *h, nof_stage *st, nof_mesh *m,
                          const nof3d_recover_options *opt, nof3d_recover_result *res)
{
    nof_dt3 *dt = h->dt3->create();
    if (!dt)
        return h->fail(st, NOF_ENOMEM, "out of memory");
    deltri d = {.h = h, .st = st, .m = m, .dt = dt, .budget = opt->maxsteiner, .np0 = m->np,
                .use_hglob = opt->use_hglob, .seed_xyz = m->seed_xyz,
                .seed_region = m->seed_region, .nseeds = m->nseeds};
    double *own_seed_xyz = NULL;
    int32_t *own_seed_region = NULL;
    nof_idx *merged = NULL;
    int rc = 0;
    if (m->nseeds == 0 && m->ne > 0) {
        if (element_seeds(m, &own_seed_xyz, &own_seed_region)) {
            rc = h->fail(st, NOF_ENOMEM, "out of memory");
            goto out;
        }
        d.seed_xyz = own_seed_xyz;
        d.seed_region = own_seed_region;
        d.nseeds = m->ne;
    }
    /* the points, then the corners of the enclosing box */
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (nof_idx i = 0; i < m->np; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], m->xyz[3 * i + k]);
            hi[k] = fmax(hi[k], m->xyz[3 * i + k]);
        }
    double corners[24];
    for (int c = 0; c < 8; c++)
        for (int k = 0; k < 3; k++) {
            double mid = 0.5 * (lo[k] + hi[k]), half = 0.5 * opt->box * (hi[k] - lo[k]);
            if (!(half > 0))
                half = 1;
            corners[3 * c + k] = (c >> k) & 1 ? mid + half : mid - half;
        }
    merged = malloc((size_t)(m->np ? m->np : 1) * sizeof *merged);
    rc = merged ? 0 : NOF_ENOMEM;
    if (!rc)
        rc = h->dt3->insert_points(dt, m->xyz, m->np, merged);
    if (!rc)
        rc = h->dt3->insert_points(dt, corners, 8, NULL);
    if (rc) {
        rc = h->fail(st, rc, "%s", rc == NOF_ENOMEM ? "out of memory" : h->dt3->error(dt));
        goto out;
    }
    for (nof_idx i = 0; i < m->np; i++)
        if (merged[i] != i) {
            rc = h->fail(st, NOF_EGEOM, "points %d and %d coincide", (int)merged[i], (int)i);
            goto out;
        }
    if (nof_array_reserve((void **)&d.dt2mesh, &d.dt2mesh_cap, m->np + 8, sizeof *d.dt2mesh)) {
        rc = h->fail(st, NOF_ENOMEM, "out of memory");
        goto out;
    }
    for (nof_idx i = 0; i < m->np; i++)
        d.dt2mesh[i] = i;
    for (int c = 0; c < 8; c++)
        d.dt2mesh[m->np + c] = NOF_NONE;
    for (nof_idx j = 0; j < m->nb && !rc; j++)
        rc = surf_add(&d, m->bverts[3 * j], m->bverts[3 * j + 1], m->bverts[3 * j + 2],
                      m->bmarker[j], m->bfacet[j], m->bflags[j],
                      hglob(&d, m->bmarker[j], NOF_NONE, NOF_NONE));
    if (rc) {
        rc = h->fail(st, NOF_ENOMEM, "out of memory");
        goto out;
    }
    int32_t *reg = NULL;
    face_key *keys = NULL;
    rc = recover_and_label(&d, &reg, &keys);
    if (!rc)
        rc = write_mesh(&d, reg, keys);
    free(reg);
    free(keys);
    if (!rc && res)
        res->steiner = d.steiner;
out:
    free(merged);
    free(own_seed_xyz);
    free(own_seed_region);
    free(d.dt2mesh);
    free(d.s.tri);
    free(d.s.marker);
    free(d.s.facet);
    free(d.s.flags);
    free(d.s.hmax);
    free(d.sp);
    free(d.strips);
    free(d.near_new);
    h->dt3->destroy(dt);
    return rc;
}
