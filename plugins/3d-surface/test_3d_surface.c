/* Unit tests of 3d-surface on constructed PLCs (facets handed over as triangles with a
 * bfacet id, as the .poly reader does): a cube, an L-shaped prism whose facets have
 * collinear vertices, a ramp with a sloped facet, a block with a tunnel (facets with a
 * hole), a thin slab on a box (interface, 0.01 thick).  Checked: the surface is closed
 * and conforming (every edge has one or two triangles per facet and no edge borders only
 * one facet), facet areas are kept, axis-aligned facets stay exactly planar and sloped
 * ones planar to rounding, the input vertices are kept, no edge is longer than hglob, on
 * the thin slab the equatorial spheres hold no point of the opposite face, the result
 * does not depend on the orientation of the input triangles, and bad input is refused
 * with a message. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host/host.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

const nof_plugin *nof_plugin_entry(void);

static nof_idx add_point(nof_mesh *m, double x, double y, double z)
{
    double p[3] = {x, y, z};
    nof_idx i;
    assert_int_equal(nof_mesh_add_point(m, p, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, &i), 0);
    return i;
}

static int32_t next_facet;

/* A facet given as triangles (3 per) of one polygon; `reverse` flips the orientation of
 * every other triangle (the plugin must not care). */
static void add_facet(nof_mesh *m, const nof_idx *tri, int n, int32_t marker, int reverse)
{
    for (int k = 0; k < n; k++) {
        nof_idx t[3] = {tri[3 * k], tri[3 * k + 1], tri[3 * k + 2]};
        if (reverse && k % 2) {
            nof_idx x = t[1];
            t[1] = t[2];
            t[2] = x;
        }
        assert_int_equal(nof_mesh_add_boundary(m, t, marker, NOF_NONE, NOF_NONE,
                                               NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL), 0);
        m->bfacet[m->nb - 1] = next_facet;
    }
    next_facet++;
}

/* A convex polygon as a fan. */
static void add_poly(nof_mesh *m, const nof_idx *v, int n, int32_t marker, int reverse)
{
    nof_idx tri[3 * 16];
    assert_true(n <= 18);
    for (int k = 1; k + 1 < n; k++) {
        tri[3 * (k - 1)] = v[0];
        tri[3 * (k - 1) + 1] = v[k];
        tri[3 * (k - 1) + 2] = v[k + 1];
    }
    add_facet(m, tri, n - 2, marker, reverse);
}

static void add_quad(nof_mesh *m, nof_idx a, nof_idx b, nof_idx c, nof_idx d, int32_t marker,
                     int reverse)
{
    nof_idx v[4] = {a, b, c, d};
    add_poly(m, v, 4, marker, reverse);
}

/* Box [0,w]x[0,d]x[0,z1], and with z2 > z1 a layer [z1,z2] on it (marker 1 interface). */
static nof_mesh *boxes(double w, double d, double z1, double z2, int reverse)
{
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    next_facet = 0;
    int nl = z2 > z1 ? 3 : 2;
    double z[3] = {0, z1, z2};
    nof_idx v[3][4];
    for (int k = 0; k < nl; k++) {
        v[k][0] = add_point(m, 0, 0, z[k]);
        v[k][1] = add_point(m, w, 0, z[k]);
        v[k][2] = add_point(m, w, d, z[k]);
        v[k][3] = add_point(m, 0, d, z[k]);
    }
    add_quad(m, v[0][0], v[0][1], v[0][2], v[0][3], 3, reverse);
    for (int k = 1; k < nl; k++)
        add_quad(m, v[k][0], v[k][1], v[k][2], v[k][3], k == nl - 1 ? 2 : 1, reverse);
    for (int k = 0; k + 1 < nl; k++)
        for (int s = 0; s < 4; s++)
            add_quad(m, v[k][s], v[k][(s + 1) % 4], v[k + 1][(s + 1) % 4], v[k + 1][s], 4,
                     reverse);
    double s1[3] = {0.5 * w, 0.5 * d, 0.5 * z1};
    assert_int_equal(nof_mesh_add_seed(m, s1, 1), 0);
    if (nl == 3) {
        double s2[3] = {0.5 * w, 0.5 * d, 0.5 * (z1 + z2)};
        assert_int_equal(nof_mesh_add_seed(m, s2, 2), 0);
    }
    return m;
}

/* L-shaped prism of height 1: the L (0,0) (1,0) (2,0) (2,1) (1,1) (1,2) (0,2) (0,1) has
 * collinear vertices (1,0) and (0,1); each side of the prism is split at them, so the
 * side facets (1,0)-(2,0) and (0,0)-(1,0) meet the L at its collinear vertex. */
static nof_mesh *l_prism(int reverse)
{
    static const double xy[8][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 1}};
    nof_mesh *m = nof_mesh_new(3);
    next_facet = 0;
    nof_idx v[2][8];
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 8; i++)
            v[k][i] = add_point(m, xy[i][0], xy[i][1], k);
    for (int k = 0; k < 2; k++) {
        const nof_idx *p = v[k];
        /* three unit squares; the diagonals 1-4 and 4-7 are inside the facet */
        nof_idx tri[18] = {p[0], p[1], p[4], p[0], p[4], p[7], p[1], p[2], p[3],
                           p[1], p[3], p[4], p[7], p[4], p[5], p[7], p[5], p[6]};
        add_facet(m, tri, 6, 1 + k, reverse);
    }
    for (int i = 0; i < 8; i++)
        add_quad(m, v[0][i], v[0][(i + 1) % 8], v[1][(i + 1) % 8], v[1][i], 3, reverse);
    double s[3] = {0.5, 0.5, 0.5};
    assert_int_equal(nof_mesh_add_seed(m, s, 1), 0);
    return m;
}

/* Ramp: unit square base, height 0.3 at x = 0 and 1 at x = 1 (a sloped top facet). */
static nof_mesh *ramp(void)
{
    nof_mesh *m = nof_mesh_new(3);
    next_facet = 0;
    nof_idx b[4] = {add_point(m, 0, 0, 0), add_point(m, 1, 0, 0), add_point(m, 1, 1, 0),
                    add_point(m, 0, 1, 0)};
    nof_idx t[4] = {add_point(m, 0, 0, 0.3), add_point(m, 1, 0, 1), add_point(m, 1, 1, 1),
                    add_point(m, 0, 1, 0.3)};
    add_quad(m, b[0], b[1], b[2], b[3], 1, 0);
    add_quad(m, t[0], t[1], t[2], t[3], 2, 0);
    for (int s = 0; s < 4; s++)
        add_quad(m, b[s], b[(s + 1) % 4], t[(s + 1) % 4], t[s], 3, 0);
    double s[3] = {0.5, 0.5, 0.2};
    assert_int_equal(nof_mesh_add_seed(m, s, 1), 0);
    return m;
}

/* Block [0,3]^2 x [0,1] with a square tunnel [1,2]^2 along z: the top and bottom facets
 * are annuli (a facet with a hole), triangulated as 8 triangles each. */
static nof_mesh *tunnel_block(void)
{
    static const double sq[2][4][2] = {{{0, 0}, {3, 0}, {3, 3}, {0, 3}},
                                       {{1, 1}, {2, 1}, {2, 2}, {1, 2}}};
    nof_mesh *m = nof_mesh_new(3);
    next_facet = 0;
    nof_idx v[2][2][4]; /* [z][outer/inner][corner] */
    for (int z = 0; z < 2; z++)
        for (int r = 0; r < 2; r++)
            for (int i = 0; i < 4; i++)
                v[z][r][i] = add_point(m, sq[r][i][0], sq[r][i][1], z);
    for (int z = 0; z < 2; z++) {
        nof_idx tri[24];
        for (int i = 0; i < 4; i++) {
            nof_idx o0 = v[z][0][i], o1 = v[z][0][(i + 1) % 4], i0 = v[z][1][i],
                    i1 = v[z][1][(i + 1) % 4];
            nof_idx t[6] = {o0, o1, i1, o0, i1, i0};
            memcpy(tri + 6 * i, t, sizeof t);
        }
        add_facet(m, tri, 8, 1 + z, 0);
    }
    for (int r = 0; r < 2; r++)
        for (int i = 0; i < 4; i++)
            add_quad(m, v[0][r][i], v[0][r][(i + 1) % 4], v[1][r][(i + 1) % 4], v[1][r][i], 3 + r, 0);
    double s[3] = {0.5, 0.5, 0.5};
    assert_int_equal(nof_mesh_add_seed(m, s, 1), 0);
    return m;
}

static int run(nof_mesh *m, const char *params, const char *sizing, char *msg, size_t n)
{
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), params, sizing, m, &err);
    if (!st)
        fail_msg("stage: %s", err.msg);
    int rc = nof_plugin_entry()->run(nof_host_get(), st, m);
    snprintf(msg, n, "%s", nof_stage_error(st));
    nof_stage_destroy(st);
    return rc;
}

static const double *P(const nof_mesh *m, nof_idx i) { return m->xyz + 3 * (size_t)i; }

static double len(const nof_mesh *m, nof_idx a, nof_idx b)
{
    const double *p = P(m, a), *q = P(m, b);
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
}

static void normal(const nof_mesh *m, const nof_idx *t, double *n)
{
    const double *a = P(m, t[0]), *b = P(m, t[1]), *c = P(m, t[2]);
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

typedef struct edge_key {
    nof_idx a, b;
    int32_t facet;
} edge_key;

static int cmp_edge_key(const void *x, const void *y)
{
    const edge_key *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return p->facet < q->facet ? -1 : p->facet > q->facet;
}

/* The facet summary of the input: per bfacet its area, normal (of its first triangle),
 * and which input points are its vertices. */
typedef struct facet_ref {
    double area, n[3];
    int32_t marker;
} facet_ref;

static facet_ref *reference(const nof_mesh *m, int32_t nf)
{
    facet_ref *r = calloc((size_t)nf, sizeof *r);
    for (nof_idx j = 0; j < m->nb; j++) {
        facet_ref *f = r + m->bfacet[j];
        double n[3];
        normal(m, m->bverts + 3 * j, n);
        if (f->area == 0)
            memcpy(f->n, n, sizeof n);
        f->area += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        f->marker = m->bmarker[j];
    }
    return r;
}

/* The output checks shared by every case: closed and conforming, facet areas and markers,
 * orientation as the input, input points kept, every edge at most hmax, and points of
 * axis-aligned facets exactly on their plane. */
static void assert_surface(const nof_mesh *m, const facet_ref *ref, int32_t nf, nof_idx np0,
                           double hmax)
{
    assert_true(m->nb > 0);
    double *area = calloc((size_t)nf, sizeof *area);
    edge_key *e = malloc(3 * (size_t)m->nb * sizeof *e);
    uint8_t *used = calloc((size_t)m->np, 1);
    for (nof_idx j = 0; j < m->nb; j++) {
        const nof_idx *t = m->bverts + 3 * j;
        int32_t f = m->bfacet[j];
        assert_true(f >= 0 && f < nf);
        assert_int_equal(m->bmarker[j], ref[f].marker);
        assert_int_equal(m->bflags[j], NOF_BF_GEOMETRY | NOF_BF_LOCKED);
        double n[3];
        normal(m, t, n);
        area[f] += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        assert_true(n[0] * ref[f].n[0] + n[1] * ref[f].n[1] + n[2] * ref[f].n[2] > 0);
        for (int k = 0; k < 3; k++) {
            nof_idx a = t[k], b = t[(k + 1) % 3];
            used[a] = 1;
            if (len(m, a, b) > hmax * (1 + 1e-12))
                fail_msg("edge (%d, %d) of facet %d: length %g > %g", (int)a, (int)b, (int)f,
                         len(m, a, b), hmax);
            e[3 * j + k] = (edge_key){a < b ? a : b, a < b ? b : a, f};
        }
        /* axis-aligned facets: the constant coordinate copied exactly */
        for (int k = 0; k < 3; k++)
            if (ref[f].n[(k + 1) % 3] == 0 && ref[f].n[(k + 2) % 3] == 0)
                assert_true(P(m, t[0])[k] == P(m, t[1])[k] && P(m, t[0])[k] == P(m, t[2])[k]);
    }
    for (int32_t f = 0; f < nf; f++)
        if (fabs(area[f] - ref[f].area) > 1e-12 * ref[f].area)
            fail_msg("facet %d: area %.17g, input %.17g", (int)f, area[f], ref[f].area);
    for (nof_idx i = 0; i < np0; i++)
        assert_true(used[i]);
    size_t ne = 3 * (size_t)m->nb;
    qsort(e, ne, sizeof *e, cmp_edge_key);
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        int borders = 0; /* facets with exactly one triangle at the edge */
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) {
            size_t q = j;
            while (q < ne && e[q].a == e[j].a && e[q].b == e[j].b && e[q].facet == e[j].facet)
                q++;
            if (q - j > 2)
                fail_msg("edge (%d, %d): %d triangles of facet %d", (int)e[i].a, (int)e[i].b,
                         (int)(q - j), (int)e[j].facet);
            borders += q - j == 1;
            j = q;
        }
        if (borders == 1)
            fail_msg("edge (%d, %d) borders a single facet: the surface is open (a T-junction)",
                     (int)e[i].a, (int)e[i].b);
        i = j;
    }
    free(area);
    free(e);
    free(used);
}

static void cube(void **state)
{
    (void)state;
    nof_mesh *m = boxes(1, 1, 1, 0, 0);
    facet_ref *ref = reference(m, 6);
    nof_idx np0 = m->np;
    char msg[1024];
    if (run(m, NULL, "{\"global\": {\"hglob\": 0.2}}", msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 6, np0, 0.2);
    assert_true(m->nb >= 6 * 2 * 25); /* at least 5 x 5 squares a face */
    for (nof_idx i = np0; i < m->np; i++)
        assert_true(m->pflags[i] & NOF_PF_BOUNDARY);
    free(ref);
    nof_mesh_free(m);
}

/* The same triangles whatever the orientation of the input triangles, and the same
 * input twice gives the same surface. */
static int cmp_tri(const void *x, const void *y)
{
    const nof_idx *p = x, *q = y;
    for (int k = 0; k < 3; k++)
        if (p[k] != q[k])
            return p[k] < q[k] ? -1 : 1;
    return 0;
}

static nof_idx *sorted_triangles(const nof_mesh *m)
{
    nof_idx *t = malloc(3 * (size_t)m->nb * sizeof *t);
    memcpy(t, m->bverts, 3 * (size_t)m->nb * sizeof *t);
    for (nof_idx j = 0; j < m->nb; j++) {
        nof_idx *v = t + 3 * j;
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2 - a; b++)
                if (v[b] > v[b + 1]) {
                    nof_idx x = v[b];
                    v[b] = v[b + 1];
                    v[b + 1] = x;
                }
    }
    qsort(t, (size_t)m->nb, 3 * sizeof *t, cmp_tri);
    return t;
}

static void l_shape_collinear(void **state)
{
    (void)state;
    nof_mesh *m = l_prism(0), *flipped = l_prism(1), *again = l_prism(0);
    facet_ref *ref = reference(m, 10), *ref_flipped = reference(flipped, 10);
    nof_idx np0 = m->np;
    char msg[1024];
    const char *sizing = "{\"global\": {\"hglob\": 0.3}}";
    if (run(m, NULL, sizing, msg, sizeof msg) || run(flipped, NULL, sizing, msg, sizeof msg) ||
        run(again, NULL, sizing, msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 10, np0, 0.3);
    assert_surface(flipped, ref_flipped, 10, np0, 0.3);
    /* the collinear vertex (1,0,0) is a vertex of the L and of both side facets at it */
    int32_t seen[10] = {0};
    for (nof_idx j = 0; j < m->nb; j++)
        for (int k = 0; k < 3; k++)
            if (m->bverts[3 * j + k] == 1)
                seen[m->bfacet[j]] = 1;
    assert_true(seen[0] && seen[2] && seen[3]);
    assert_int_equal(m->nb, flipped->nb);
    assert_int_equal(m->np, flipped->np);
    nof_idx *a = sorted_triangles(m), *b = sorted_triangles(flipped);
    assert_memory_equal(a, b, 3 * (size_t)m->nb * sizeof *a);
    assert_memory_equal(m->xyz, flipped->xyz, 3 * (size_t)m->np * sizeof *m->xyz);
    assert_int_equal(m->nb, again->nb);
    assert_memory_equal(m->bverts, again->bverts, 3 * (size_t)m->nb * sizeof *m->bverts);
    free(a);
    free(b);
    free(ref);
    free(ref_flipped);
    nof_mesh_free(m);
    nof_mesh_free(flipped);
    nof_mesh_free(again);
}

static void sloped_facet(void **state)
{
    (void)state;
    nof_mesh *m = ramp();
    facet_ref *ref = reference(m, 6);
    nof_idx np0 = m->np;
    char msg[1024];
    if (run(m, NULL, "{\"global\": {\"hglob\": 0.15}}", msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 6, np0, 0.15);
    /* the points of the top facet lie on its plane z = 0.3 + 0.7 x up to rounding */
    int top = 0;
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bfacet[j] == 1)
            for (int k = 0; k < 3; k++, top++) {
                const double *p = P(m, m->bverts[3 * j + k]);
                assert_true(fabs(p[2] - (0.3 + 0.7 * p[0])) <= 1e-14);
            }
    assert_true(top > 100);
    free(ref);
    nof_mesh_free(m);
}

/* Facets with a hole: nothing is meshed inside the hole (the areas), the tunnel walls
 * join the annuli without T-junctions. */
static void facet_with_hole(void **state)
{
    (void)state;
    nof_mesh *m = tunnel_block();
    facet_ref *ref = reference(m, 10);
    nof_idx np0 = m->np;
    char msg[1024];
    if (run(m, NULL, "{\"global\": {\"hglob\": 0.25}}", msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 10, np0, 0.25);
    for (nof_idx j = 0; j < m->nb; j++)
        if (m->bfacet[j] < 2) { /* no triangle of an annulus has its centroid in the hole */
            double c[2] = {0, 0};
            for (int k = 0; k < 3; k++)
                for (int d = 0; d < 2; d++)
                    c[d] += P(m, m->bverts[3 * j + k])[d] / 3;
            assert_false(c[0] > 1 && c[0] < 2 && c[1] > 1 && c[1] < 2);
        }
    free(ref);
    nof_mesh_free(m);
}

/* A 0.01 thick layer on a box: the edges of its faces are at most 0.65 times the local
 * feature size (the distance to the opposite face), and no equatorial sphere of a triangle
 * on one face of the layer holds a point of the other face. */
static void thin_slab(void **state)
{
    (void)state;
    const double t = 0.01, z1 = 0.1, w = 0.15;
    nof_mesh *m = boxes(w, w, z1, z1 + t, 0);
    facet_ref *ref = reference(m, 11);
    nof_idx np0 = m->np;
    char msg[1024];
    if (run(m, NULL, "{\"global\": {\"hglob\": 0.05}}", msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 11, np0, 0.05);
    int checked = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        const nof_idx *b = m->bverts + 3 * j;
        double z = P(m, b[0])[2];
        if (z != z1 && z != z1 + t)
            continue;
        if (P(m, b[1])[2] != z || P(m, b[2])[2] != z)
            continue;
        double other = z == z1 ? z1 + t : z1;
        for (int k = 0; k < 3; k++)
            assert_true(len(m, b[k], b[(k + 1) % 3]) <= 0.65 * t * (1 + 1e-9));
        for (nof_idx p = 0; p < m->np; p++)
            if (P(m, p)[2] == other &&
                nof_in_equatorial(P(m, b[0]), P(m, b[1]), P(m, b[2]), P(m, p)) > 0)
                fail_msg("point %d of the opposite face inside the equatorial sphere of "
                         "triangle %d", (int)p, (int)j);
        checked++;
    }
    assert_true(checked > 1000);
    free(ref);
    nof_mesh_free(m);
}

/* The regions next to the facets are found from the region points, so a region's
 * maxedgelength caps hglob on the facets around it (and only there: the size grows away
 * from them by the grading). */
static void region_caps(void **state)
{
    (void)state;
    nof_mesh *m = boxes(1, 1, 0.5, 0.6, 0);
    assert_int_equal(nof_mesh_add_region(m, 1, "bulk", "Silicon"), 0);
    assert_int_equal(nof_mesh_add_region(m, 2, "layer", "Oxide"), 0);
    facet_ref *ref = reference(m, 11);
    nof_idx np0 = m->np;
    char msg[1024];
    if (run(m, NULL, "{\"global\": {\"hglob\": 0.5}, \"regions\": [{\"region\": \"layer\", "
            "\"maxedgelength\": 0.1}]}", msg, sizeof msg))
        fail_msg("%s", msg);
    assert_surface(m, ref, 11, np0, 0.5);
    double bottom = 0;
    for (nof_idx j = 0; j < m->nb; j++) {
        const nof_idx *b = m->bverts + 3 * j;
        double zmin = fmin(P(m, b[0])[2], fmin(P(m, b[1])[2], P(m, b[2])[2]));
        for (int k = 0; k < 3; k++) {
            double l = len(m, b[k], b[(k + 1) % 3]);
            if (zmin >= 0.5 && l > 0.1 * (1 + 1e-12))
                fail_msg("edge of length %g on a facet of the capped region", l);
            if (m->bfacet[j] == 0)
                bottom = fmax(bottom, l);
        }
    }
    /* at the bottom, 0.5 away from the layer: 0.1 + 0.4 * 0.5 */
    assert_true(bottom > 0.15 && bottom <= 0.3 * 1.1);
    free(ref);
    nof_mesh_free(m);
}

static void bad_input(void **state)
{
    (void)state;
    char msg[1024];
    /* a 2D mesh */
    nof_mesh *m2 = nof_mesh_new(2);
    double p[2] = {0, 0};
    assert_int_equal(nof_mesh_add_point(m2, p, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    nof_error err = {0};
    nof_stage *st = nof_stage_create(nof_plugin_entry(), NULL, NULL, m2, &err);
    assert_non_null(st);
    assert_int_equal(nof_plugin_entry()->run(nof_host_get(), st, m2), NOF_EUNSUP);
    assert_non_null(strstr(nof_stage_error(st), "3D"));
    nof_stage_destroy(st);
    nof_mesh_free(m2);
    /* triangles without facet ids */
    nof_mesh *m = boxes(1, 1, 1, 0, 0);
    for (nof_idx j = 0; j < m->nb; j++)
        m->bfacet[j] = NOF_NONE;
    assert_int_equal(run(m, NULL, NULL, msg, sizeof msg), NOF_EINVAL);
    assert_non_null(strstr(msg, "bfacet"));
    nof_mesh_free(m);
    /* the budget */
    m = boxes(1, 1, 1, 0, 0);
    assert_int_equal(run(m, "{\"maxpoints\": 10}", "{\"global\": {\"hglob\": 0.1}}", msg,
                         sizeof msg),
                     NOF_EALGO);
    assert_non_null(strstr(msg, "maxpoints"));
    nof_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cube),
        cmocka_unit_test(l_shape_collinear),
        cmocka_unit_test(sloped_facet),
        cmocka_unit_test(facet_with_hole),
        cmocka_unit_test(thin_slab),
        cmocka_unit_test(region_caps),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
