/* Optional sliver suppression of 3d-bmcdt (thesis 4.7).
 *
 * A sliver is a flat tetrahedron whose four vertices are nearly cospherical: its
 * circumsphere is empty, so the Delaunay property keeps it, but its dihedral angles near 0
 * and 180 degrees spoil the Box method's couplings.  Normal offsetting and lattices make
 * such near-ties in masses.  Here every tetrahedron whose smallest dihedral angle is below
 * the criterion is removed, where possible, by a 2-3 flip of one of its faces or a 3-2
 * flip of one of its edges, accepting a local non-Delaunay face, when:
 *  - the flip is one of the kernel's (union strictly convex, exact orient3d: every new
 *    tetrahedron positive, the mesh stays valid), across no locked face (surface and
 *    interface triangles are locked and never flipped) and within one region;
 *  - the smallest dihedral angle of the new tetrahedra exceeds that of the old ones;
 *  - every new local deviation is small: for each face of a new tetrahedron, the opposite
 *    vertex of the neighbour is not strictly inside the new tetrahedron's circumsphere
 *    and vice versa (exact insphere) unless the face is unlocked and the depth
 *    (r - |q - centre|) is at most max_deviation times the tetrahedron's longest edge.
 *    A flip that fails this is undone by its inverse flip.
 * Points never move, so the equatorial spheres of the surface triangles and the diametral
 * spheres of the feature edges keep their (empty) contents.  Every remaining local
 * deviation is then counted and its largest depth reported; `noffset check` lists them as
 * sliver deviations (docs/check.md).
 */
#include <math.h>
#include <stdlib.h>

#include <noffset/delaunay3d.h>
#include <noffset/noffset.h>

#include "3d-bmcdt_sliver.h"

static void sub3(const double *a, const double *b, double *d)
{
    d[0] = a[0] - b[0];
    d[1] = a[1] - b[1];
    d[2] = a[2] - b[2];
}

static void cross3(const double *u, const double *v, double *w)
{
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

static double dot3(const double *u, const double *v)
{
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

double bmcdt_min_dihedral(const double *const p[4])
{
    static const int E[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
    double amin = M_PI;
    for (int e = 0; e < 6; e++) { /* the angle at edge ij between faces ijk and ijl */
        double ij[3], ik[3], il[3], n1[3], n2[3], x[3];
        sub3(p[E[e][1]], p[E[e][0]], ij);
        sub3(p[E[e][2]], p[E[e][0]], ik);
        sub3(p[E[e][3]], p[E[e][0]], il);
        cross3(ij, ik, n1);
        cross3(ij, il, n2);
        cross3(n1, n2, x);
        amin = fmin(amin, atan2(sqrt(dot3(x, x)), dot3(n1, n2)));
    }
    return amin * (180.0 / M_PI);
}

/* Circumcentre of p as the offset from p[0], floating point. */
static void circumcentre(const double *const p[4], double off[3])
{
    double u[3], v[3], w[3], vw[3], wu[3], uv[3];
    sub3(p[1], p[0], u);
    sub3(p[2], p[0], v);
    sub3(p[3], p[0], w);
    cross3(v, w, vw);
    cross3(w, u, wu);
    cross3(u, v, uv);
    double D = 2.0 * dot3(u, vw);
    for (int k = 0; k < 3; k++)
        off[k] = (dot3(u, u) * vw[k] + dot3(v, v) * wu[k] + dot3(w, w) * uv[k]) / D;
}

double bmcdt_sphere_depth(const double *const p[4], const double *q)
{
    double c[3], qc[3], l2 = 0.0;
    circumcentre(p, c);
    for (int i = 0; i < 4; i++)
        for (int j = i + 1; j < 4; j++) {
            double d[3];
            sub3(p[j], p[i], d);
            l2 = fmax(l2, dot3(d, d));
        }
    double r = sqrt(dot3(c, c));
    for (int k = 0; k < 3; k++)
        qc[k] = q[k] - (p[0][k] + c[k]);
    double depth = (r - sqrt(dot3(qc, qc))) / sqrt(l2);
    return isfinite(depth) ? depth : INFINITY;
}

typedef struct sliver_ctx {
    const nof_host *h;
    nof_dt3 *dt;
    double min_dihedral, max_deviation;
    const struct point_grid *grid;
} sliver_ctx;

static void tet_points(const sliver_ctx *s, const nof_idx v[4], const double *p[4])
{
    for (int i = 0; i < 4; i++)
        p[i] = s->h->dt3->point(s->dt, v[i]);
}

static double tet_quality(const sliver_ctx *s, nof_idx a, nof_idx b, nof_idx c, nof_idx d)
{
    const double *p[4];
    tet_points(s, (nof_idx[4]){a, b, c, d}, p);
    return bmcdt_min_dihedral(p);
}

/* Exact: q strictly inside the circumsphere of the positive tetrahedron v. */
static int in_sphere(const sliver_ctx *s, const nof_idx v[4], nof_idx q)
{
    const double *p[4];
    tet_points(s, v, p);
    return s->h->pred->insphere(p[0], p[1], p[2], p[3], s->h->dt3->point(s->dt, q)) > 0;
}

/* ---- the points near a sphere: a uniform grid (points never move here) ---------------- */

typedef struct point_grid {
    double lo[3], cell;
    int64_t n[3];
    int64_t *start; /* CSR: the points of cell k are pts[start[k] .. start[k+1]) */
    nof_idx *pts;
} point_grid;

static int64_t cell_coord(const point_grid *g, int k, double x)
{
    double c = floor((x - g->lo[k]) / g->cell);
    return c < 0 ? 0 : c >= (double)g->n[k] ? g->n[k] - 1 : (int64_t)c;
}

static int64_t cell_of(const point_grid *g, const double *x)
{
    return (cell_coord(g, 2, x[2]) * g->n[1] + cell_coord(g, 1, x[1])) * g->n[0] +
           cell_coord(g, 0, x[0]);
}

/* About two points per cell. */
static int grid_build(point_grid *g, const nof_host *h, nof_dt3 *dt)
{
    nof_idx np = h->dt3->npoints(dt);
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    g->lo[0] = g->lo[1] = g->lo[2] = INFINITY;
    for (nof_idx i = 0; i < np; i++)
        for (int k = 0; k < 3; k++) {
            g->lo[k] = fmin(g->lo[k], h->dt3->point(dt, i)[k]);
            hi[k] = fmax(hi[k], h->dt3->point(dt, i)[k]);
        }
    double ext = fmax(hi[0] - g->lo[0], fmax(hi[1] - g->lo[1], hi[2] - g->lo[2]));
    double vol = 1.0;
    for (int k = 0; k < 3; k++)
        vol *= fmax(hi[k] - g->lo[k], 1e-3 * ext);
    g->cell = fmax(cbrt(vol / (0.5 * (double)np + 1.0)), 1e-300);
    int64_t ncell = 1;
    for (int k = 0; k < 3; k++) {
        g->n[k] = (int64_t)fmin(floor((hi[k] - g->lo[k]) / g->cell) + 1.0, 1e6);
        ncell *= g->n[k];
    }
    g->start = calloc((size_t)ncell + 1, sizeof *g->start);
    g->pts = malloc(((size_t)np + 1) * sizeof *g->pts);
    if (!g->start || !g->pts)
        return NOF_ENOMEM;
    for (nof_idx i = 0; i < np; i++)
        g->start[cell_of(g, h->dt3->point(dt, i)) + 1]++;
    for (int64_t k = 0; k < ncell; k++)
        g->start[k + 1] += g->start[k];
    for (nof_idx i = 0; i < np; i++)
        g->pts[g->start[cell_of(g, h->dt3->point(dt, i))]++] = i;
    for (int64_t k = ncell; k > 0; k--) /* the fill advanced every start by one cell */
        g->start[k] = g->start[k - 1];
    g->start[0] = 0;
    return 0;
}

static void grid_free(point_grid *g)
{
    free(g->start);
    free(g->pts);
}

/* The points strictly inside the circumsphere of live tetrahedron t (exact insphere on
 * the candidates of a ball with a wide margin around the floating-point sphere): how
 * many (*count), their largest depth / longest edge (*worst), and *forbidden when one of
 * them is not the vertex opposite t across an unlocked face or deeper than the bound:
 * what `noffset check` would not count as a sliver deviation. */
static void tet_deviation(const sliver_ctx *s, nof_idx t, int64_t *count, double *worst,
                          int *forbidden)
{
    nof_idx v[4], n[4], apex[4];
    uint32_t lock;
    if (s->h->dt3->tet(s->dt, t, v, n, &lock))
        return;
    for (int f = 0; f < 4; f++) {
        nof_idx w[4], wn[4];
        uint32_t wl;
        apex[f] = NOF_NONE;
        if (n[f] != NOF_NONE && !((lock >> f) & 1u) &&
            !s->h->dt3->tet(s->dt, n[f] >> 2, w, wn, &wl))
            apex[f] = w[n[f] & 3];
    }
    const double *p[4];
    tet_points(s, v, p);
    double off[3], l2 = 0.0;
    circumcentre(p, off);
    for (int i = 0; i < 4; i++)
        for (int j = i + 1; j < 4; j++) {
            double d[3];
            sub3(p[j], p[i], d);
            l2 = fmax(l2, dot3(d, d));
        }
    double c[3] = {p[0][0] + off[0], p[0][1] + off[1], p[0][2] + off[2]};
    /* the centre's rounding error is far below 1e-6 of r + L for any tetrahedron the
     * suppression keeps (dihedral angles of 1e-6 degrees would be needed to reach it) */
    double R = sqrt(dot3(off, off)) * (1.0 + 1e-6) + 1e-6 * sqrt(l2);
    if (!isfinite(R)) {
        *forbidden = 1;
        return;
    }
    const point_grid *g = s->grid;
    int64_t lo[3], hi[3];
    for (int k = 0; k < 3; k++) {
        lo[k] = cell_coord(g, k, c[k] - R);
        hi[k] = cell_coord(g, k, c[k] + R);
    }
    for (int64_t z = lo[2]; z <= hi[2]; z++)
        for (int64_t y = lo[1]; y <= hi[1]; y++)
            for (int64_t x = lo[0]; x <= hi[0]; x++) {
                int64_t k = (z * g->n[1] + y) * g->n[0] + x;
                for (int64_t i = g->start[k]; i < g->start[k + 1]; i++) {
                    nof_idx q = g->pts[i];
                    if (q == v[0] || q == v[1] || q == v[2] || q == v[3] || !in_sphere(s, v, q))
                        continue;
                    ++*count;
                    double d = bmcdt_sphere_depth(p, s->h->dt3->point(s->dt, q));
                    *worst = fmax(*worst, d);
                    if (!(d <= s->max_deviation) ||
                        (q != apex[0] && q != apex[1] && q != apex[2] && q != apex[3]))
                        *forbidden = 1;
                }
            }
}

/* No forbidden deviation in the tetrahedra slots[0..ns) (the new ones of a flip) and in
 * their neighbours (whose neighbour apexes changed). */
static int new_tets_acceptable(const sliver_ctx *s, const nof_idx *slots, int ns)
{
    for (int i = 0; i < ns; i++) {
        nof_idx v[4], n[4];
        uint32_t lock;
        int64_t count = 0;
        double worst = 0.0;
        int forbidden = 0;
        tet_deviation(s, slots[i], &count, &worst, &forbidden);
        if (s->h->dt3->tet(s->dt, slots[i], v, n, &lock))
            return 0;
        for (int f = 0; f < 4 && !forbidden; f++)
            if (n[f] != NOF_NONE)
                tet_deviation(s, n[f] >> 2, &count, &worst, &forbidden);
        if (forbidden)
            return 0;
    }
    return 1;
}

/* The tetrahedra around edge a-b of t, turning through the faces at the edge, all in t's
 * region: their slots in tets and their vertices other than a, b in rv.  Returns the
 * degree, or 0 when the edge is on the boundary, has more than max tetrahedra or leaves
 * the region. */
static int edge_ring(const sliver_ctx *s, nof_idx t, nof_idx a, nof_idx b, nof_idx *tets,
                     nof_idx *rv, int max)
{
    nof_idx cur = t, v[4], n[4];
    uint32_t lock;
    if (s->h->dt3->tet(s->dt, cur, v, n, &lock))
        return 0;
    int32_t region = s->h->dt3->tet_region(s->dt, t);
    nof_idx prev = NOF_NONE; /* the apex whose face we leave through */
    for (int i = 0; i < 4 && prev == NOF_NONE; i++)
        if (v[i] != a && v[i] != b)
            prev = v[i];
    for (int k = 0; k < max; k++) {
        if (s->h->dt3->tet(s->dt, cur, v, n, &lock) ||
            s->h->dt3->tet_region(s->dt, cur) != region)
            return 0;
        int leave = -1;
        nof_idx other = NOF_NONE;
        for (int i = 0; i < 4; i++) {
            if (v[i] == prev)
                leave = i;
            else if (v[i] != a && v[i] != b)
                other = v[i];
        }
        if (leave < 0 || n[leave] == NOF_NONE)
            return 0;
        tets[k] = cur;
        rv[k] = other;
        cur = n[leave] >> 2;
        prev = other;
        if (cur == t)
            return k + 1;
    }
    return 0;
}

typedef struct flip_choice {
    int kind; /* 2: 2-3 flip of face w with apexes d, e; 3: 3-2 flip of edge a-b, ring w */
    nof_idx a, b, d, e, w[3];
    double quality;
} flip_choice;

/* Inserts c into the list cand[0..*n) sorted by decreasing quality (ties keep the order
 * of discovery: deterministic). */
static void add_candidate(flip_choice *cand, int *n, const flip_choice *c)
{
    int i = (*n)++;
    while (i > 0 && cand[i - 1].quality < c->quality) {
        cand[i] = cand[i - 1];
        i--;
    }
    cand[i] = *c;
}

/* The flips that would remove tetrahedron t (live, smallest dihedral q0) and raise the
 * smallest dihedral angle of the tetrahedra they replace, best first: at most 4 2-3
 * flips of its faces and 6 3-2 flips of its edges.  Whether a flip is possible (convex)
 * is the kernel's exact decision when it is tried. */
static int flip_candidates(const sliver_ctx *s, nof_idx t, double q0, flip_choice cand[10])
{
    int nc = 0;
    nof_idx v[4], n[4];
    uint32_t lock;
    if (s->h->dt3->tet(s->dt, t, v, n, &lock))
        return 0;
    int32_t region = s->h->dt3->tet_region(s->dt, t);
    for (int f = 0; f < 4; f++) { /* 2-3 flips of the unlocked interior faces */
        nof_idx u = n[f] >> 2, uv[4], un[4];
        uint32_t ul;
        if (n[f] == NOF_NONE || ((lock >> f) & 1u) || s->h->dt3->tet(s->dt, u, uv, un, &ul) ||
            s->h->dt3->tet_region(s->dt, u) != region)
            continue;
        nof_idx d = v[f], e = uv[n[f] & 3], w[3];
        for (int i = 0, k = 0; i < 4; i++)
            if (i != f)
                w[k++] = v[i];
        double old = fmin(q0, tet_quality(s, uv[0], uv[1], uv[2], uv[3])), q = INFINITY;
        for (int i = 0; i < 3; i++)
            q = fmin(q, tet_quality(s, w[i], w[(i + 1) % 3], d, e));
        if (q > old) {
            flip_choice c = {.kind = 2, .d = d, .e = e, .quality = q};
            for (int i = 0; i < 3; i++)
                c.w[i] = w[i];
            add_candidate(cand, &nc, &c);
        }
    }
    static const int E[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int k = 0; k < 6; k++) { /* 3-2 flips of the edges of degree three */
        nof_idx a = v[E[k][0]], b = v[E[k][1]], rv[3], ring[3];
        if (edge_ring(s, t, a, b, ring, rv, 3) != 3)
            continue;
        double old = q0, q;
        for (int i = 0; i < 3; i++)
            old = fmin(old, tet_quality(s, a, b, rv[i], rv[(i + 1) % 3]));
        q = fmin(tet_quality(s, rv[0], rv[1], rv[2], a), tet_quality(s, rv[0], rv[1], rv[2], b));
        if (q > old) {
            flip_choice c = {.kind = 3, .a = a, .b = b, .quality = q};
            for (int i = 0; i < 3; i++)
                c.w[i] = rv[i];
            add_candidate(cand, &nc, &c);
        }
    }
    return nc;
}

/* Applies the flip; keeps it when its deviations are acceptable, else undoes it by the
 * inverse flip.  1 when kept. */
static int apply_flip(const sliver_ctx *s, const flip_choice *c)
{
    const nof_dt3_api *K = s->h->dt3;
    nof_idx tets[3], rv[3], t;
    if (c->kind == 2) {
        /* slots move when an earlier candidate was tried and undone: find the face again */
        nof_idx face, v[4], n[4];
        uint32_t lock;
        if (K->find_face(s->dt, c->w[0], c->w[1], c->w[2], &face) || face == NOF_NONE ||
            K->tet(s->dt, face >> 2, v, n, &lock) || n[face & 3] == NOF_NONE)
            return 0;
        nof_idx apex = v[face & 3], other[4];
        if (K->tet(s->dt, n[face & 3] >> 2, other, v, &lock))
            return 0;
        nof_idx across = other[n[face & 3] & 3];
        if (!((apex == c->d && across == c->e) || (apex == c->e && across == c->d)) ||
            K->flip23(s->dt, face))
            return 0;
        /* the new tetrahedra are the three around the new edge d-e */
        if (!K->find_edge(s->dt, c->d, c->e, &t) && t != NOF_NONE &&
            edge_ring(s, t, c->d, c->e, tets, rv, 3) == 3 && new_tets_acceptable(s, tets, 3))
            return 1;
        K->flip32(s->dt, c->d, c->e);
        return 0;
    }
    if (K->flip32(s->dt, c->a, c->b))
        return 0;
    nof_idx face, n[4], v[4];
    uint32_t lock;
    if (K->find_face(s->dt, c->w[0], c->w[1], c->w[2], &face) || face == NOF_NONE)
        return 0; /* cannot happen: the flip made that face */
    K->tet(s->dt, face >> 2, v, n, &lock);
    tets[0] = face >> 2;
    tets[1] = n[face & 3] >> 2;
    if (new_tets_acceptable(s, tets, 2))
        return 1;
    K->flip23(s->dt, face);
    return 0;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

static int quality_figures(const sliver_ctx *ctx, bmcdt_quality *q)
{
    const nof_host *h = ctx->h;
    nof_dt3 *dt = ctx->dt;
    double min_dihedral = ctx->min_dihedral;
    sliver_ctx s = *ctx;
    *q = (bmcdt_quality){.min_dihedral = NAN, .p1_dihedral = NAN};
    nof_idx nslots = h->dt3->tet_slots(dt), n = 0;
    double *angle = malloc(((size_t)nslots + 1) * sizeof *angle);
    if (!angle)
        return NOF_ENOMEM;
    for (nof_idx t = 0; t < nslots; t++) {
        nof_idx v[4], nb[4];
        uint32_t lock;
        if (h->dt3->tet(dt, t, v, nb, &lock))
            continue;
        double a = tet_quality(&s, v[0], v[1], v[2], v[3]);
        angle[n++] = a;
        q->slivers += a < min_dihedral;
        int64_t count = 0;
        double worst = 0.0;
        int forbidden = 0;
        tet_deviation(&s, t, &count, &worst, &forbidden);
        if (count) {
            q->deviation_tets++;
            q->deviation_pairs += count;
            q->max_deviation = fmax(q->max_deviation, worst);
            q->forbidden_tets += forbidden;
        }
    }
    if (n) {
        qsort(angle, (size_t)n, sizeof *angle, cmp_double);
        q->min_dihedral = angle[0];
        q->p1_dihedral = angle[(size_t)((n - 1) / 100)];
    }
    free(angle);
    return 0;
}

int bmcdt_suppress_slivers(const nof_host *h, nof_stage *st, nof_mesh *m,
                           const bmcdt_sliver_options *opt, bmcdt_sliver_result *res)
{
    *res = (bmcdt_sliver_result){0};
    point_grid grid = {0};
    sliver_ctx s = {.h = h, .dt = h->dt3->create(), .min_dihedral = opt->min_dihedral,
                    .max_deviation = opt->max_deviation, .grid = &grid};
    if (!s.dt)
        return h->fail(st, NOF_ENOMEM, "out of memory");
    int rc = h->dt3->from_mesh(s.dt, m);
    if (!rc)
        rc = grid_build(&grid, h, s.dt);
    if (!rc)
        rc = quality_figures(&s, &res->before);
    /* passes over the slots: a flip reuses slots, so every slot is looked at afresh; a
     * kept flip strictly raises the smallest angle of the tetrahedra it replaces */
    for (int pass = 0; pass < opt->maxpasses && !rc; pass++) {
        int64_t kept = 0;
        for (nof_idx t = 0; t < h->dt3->tet_slots(s.dt); t++) {
            nof_idx v[4], n[4];
            uint32_t lock;
            if (h->dt3->tet(s.dt, t, v, n, &lock))
                continue;
            double q0 = tet_quality(&s, v[0], v[1], v[2], v[3]);
            if (!(q0 < opt->min_dihedral))
                continue;
            flip_choice cand[10];
            int nc = flip_candidates(&s, t, q0, cand);
            int i = 0;
            while (i < nc && !apply_flip(&s, &cand[i]))
                i++;
            if (i < nc) {
                kept++;
                if (cand[i].kind == 2)
                    res->flips23++;
                else
                    res->flips32++;
            }
        }
        res->passes = pass + 1;
        if (!kept)
            break;
    }
    if (!rc)
        rc = quality_figures(&s, &res->after);
    nof_idx bad = 0;
    if (!rc && !(rc = h->dt3->validate(s.dt, 0, &bad)) && bad)
        rc = NOF_EGEOM; /* cannot happen: every flip keeps positive tetrahedra */
    if (!rc)
        rc = h->dt3->to_mesh(s.dt, m, -1);
    if (rc)
        rc = h->fail(st, rc, "sliver suppression: %s",
                     rc == NOF_ENOMEM ? "out of memory" : h->dt3->error(s.dt));
    h->dt3->destroy(s.dt);
    grid_free(&grid);
    return rc;
}
