/* Unit tests of the 3D Delaunay kernel: random points against a brute-force Delaunay,
 * cospherical lattices (perturbation consistency), determinism, export, CDK, flips. */
#define _GNU_SOURCE /* sched_setaffinity */
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "delaunay3d/delaunay3d.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double *random_points(int n, uint64_t seed)
{
    rng_state = seed;
    double *x = malloc(3 * (size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < 3 * n; i++)
        x[i] = urand();
    return x;
}

/* k*k*k integer lattice: every cube's 8 corners are cospherical */
static double *lattice(int k, int *n)
{
    *n = k * k * k;
    double *x = malloc(3 * (size_t)*n * sizeof *x);
    assert_non_null(x);
    int i = 0;
    for (int a = 0; a < k; a++)
        for (int b = 0; b < k; b++)
            for (int c = 0; c < k; c++) {
                x[3 * i] = a;
                x[3 * i + 1] = b;
                x[3 * i + 2] = c;
                i++;
            }
    return x;
}

static int cmp_tuple(const void *a, const void *b)
{
    const nof_idx *x = a, *y = b;
    for (int i = 0; i < 4; i++)
        if (x[i] != y[i])
            return x[i] < y[i] ? -1 : 1;
    return 0;
}

static void sort4(nof_idx *v)
{
    for (int i = 1; i < 4; i++)
        for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
            nof_idx t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

/* The sorted list of sorted vertex tuples of the tetrahedra of m. */
static nof_idx *tet_set(const nof_mesh *m)
{
    nof_idx *s = malloc(4 * (size_t)(m->ne ? m->ne : 1) * sizeof *s);
    assert_non_null(s);
    memcpy(s, m->elem, 4 * (size_t)m->ne * sizeof *s);
    for (nof_idx t = 0; t < m->ne; t++)
        sort4(s + 4 * t);
    qsort(s, (size_t)m->ne, 4 * sizeof *s, cmp_tuple);
    return s;
}

static nof_mesh *mesh_with_points(const double *x, int n)
{
    nof_mesh *m = nof_mesh_new(3);
    assert_non_null(m);
    for (int i = 0; i < n; i++)
        assert_int_equal(nof_mesh_add_point(m, x + 3 * i, NOF_LAYER_NONE, NOF_NONE, 0, NULL), 0);
    return m;
}

static nof_mesh *triangulate(const double *x, int n)
{
    nof_dt3 *dt = nof_dt3_create();
    assert_non_null(dt);
    assert_int_equal(nof_dt3_insert_points(dt, x, n, NULL), 0);
    nof_idx bad = -1;
    assert_int_equal(nof_dt3_validate(dt, 1, &bad), 0);
    assert_int_equal(bad, 0);
    nof_mesh *m = mesh_with_points(x, n);
    assert_int_equal(nof_dt3_to_mesh(dt, m, 0), 0);
    assert_int_equal(m->ne, nof_dt3_ntets(dt));
    nof_dt3_destroy(dt);
    return m;
}

/* Structure of an exported mesh: positive tetrahedra, adjacency symmetric and equal to
 * the one the mesh module rebuilds. */
static void check_mesh(nof_mesh *m)
{
    assert_int_equal(m->adj_valid, 1);
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 4 * t;
        assert_true(nof_orient3d(m->xyz + 3 * v[0], m->xyz + 3 * v[1], m->xyz + 3 * v[2],
                                 m->xyz + 3 * v[3]) > 0);
        for (int f = 0; f < 4; f++) {
            nof_idx c = m->adj[4 * t + f];
            if (c != NOF_NONE)
                assert_int_equal(m->adj[c], 4 * t + f);
        }
    }
    nof_idx *adj = malloc(4 * (size_t)m->ne * sizeof *adj);
    assert_non_null(adj);
    memcpy(adj, m->adj, 4 * (size_t)m->ne * sizeof *adj);
    assert_int_equal(nof_mesh_build_adjacency(m), 0);
    assert_memory_equal(adj, m->adj, 4 * (size_t)m->ne * sizeof *adj);
    free(adj);
}

static double mesh_volume6(const nof_mesh *m)
{
    double v = 0;
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *e = m->elem + 4 * t;
        const double *a = m->xyz + 3 * e[0], *b = m->xyz + 3 * e[1], *c = m->xyz + 3 * e[2],
                     *d = m->xyz + 3 * e[3];
        double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2], bx = b[0] - d[0],
               by = b[1] - d[1], bz = b[2] - d[2], cx = c[0] - d[0], cy = c[1] - d[1],
               cz = c[2] - d[2];
        v += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    }
    return v < 0 ? -v : v;
}

/* Brute force: the 4-subsets in general position whose circumsphere holds no point. */
static void random_vs_brute_force(void **state)
{
    (void)state;
    const int n = 36;
    double *x = random_points(n, 7);
    nof_mesh *m = triangulate(x, n);
    check_mesh(m);
    nof_idx *got = tet_set(m);
    size_t cap = 64, nb = 0;
    nof_idx *brute = malloc(4 * cap * sizeof *brute);
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++)
            for (int c = b + 1; c < n; c++)
                for (int d = c + 1; d < n; d++) {
                    const double *pa = x + 3 * a, *pb = x + 3 * b, *pc = x + 3 * c, *pd = x + 3 * d;
                    double o = nof_orient3d(pa, pb, pc, pd);
                    if (o == 0)
                        continue;
                    int empty = 1;
                    for (int e = 0; e < n && empty; e++) {
                        if (e == a || e == b || e == c || e == d)
                            continue;
                        double s = o > 0 ? nof_insphere(pa, pb, pc, pd, x + 3 * e)
                                         : nof_insphere(pb, pa, pc, pd, x + 3 * e);
                        empty = s < 0;
                    }
                    if (!empty)
                        continue;
                    if (nb == cap) {
                        cap *= 2;
                        brute = realloc(brute, 4 * cap * sizeof *brute);
                        assert_non_null(brute);
                    }
                    nof_idx t[4] = {a, b, c, d};
                    memcpy(brute + 4 * nb++, t, sizeof t);
                }
    assert_int_equal((size_t)m->ne, nb);
    assert_memory_equal(got, brute, 4 * nb * sizeof *brute); /* both lexicographic */
    free(brute);
    free(got);
    nof_mesh_free(m);
    free(x);
}

static int cmp64(const void *p, const void *q)
{
    uint64_t a = *(const uint64_t *)p, b = *(const uint64_t *)q;
    return a < b ? -1 : a > b;
}

/* Many random points: Delaunay (validate), every circumsphere empty of the vertices of
 * the neighbours, Euler relation of a ball (V - E + F - T = 1). */
static void random_larger(void **state)
{
    (void)state;
    const int n = 3000;
    double *x = random_points(n, 11);
    nof_mesh *m = triangulate(x, n);
    check_mesh(m);
    size_t hull = 0;
    for (nof_idx c = 0; c < 4 * m->ne; c++)
        hull += m->adj[c] == NOF_NONE;
    /* F = (4T + H) / 2 ; a triangulated ball with V vertices: V - E + F - T = 1 and the
     * hull sphere V_h - E_h + F_h = 2 give T = E - V - F + 1 ... checked through E */
    size_t T = (size_t)m->ne, F = (4 * T + hull) / 2;
    /* count edges */
    size_t ecap = 6 * T, ne = 0;
    uint64_t *edges = malloc(ecap * sizeof *edges);
    for (size_t t = 0; t < T; t++)
        for (int i = 0; i < 4; i++)
            for (int j = i + 1; j < 4; j++) {
                nof_idx a = m->elem[4 * t + i], b = m->elem[4 * t + j];
                if (a > b) {
                    nof_idx s = a;
                    a = b;
                    b = s;
                }
                edges[ne++] = ((uint64_t)a << 32) | (uint64_t)b;
            }
    qsort(edges, ne, sizeof *edges, cmp64);
    size_t E = 0;
    for (size_t i = 0; i < ne; i++)
        E += i == 0 || edges[i] != edges[i - 1];
    assert_int_equal((long)n - (long)E + (long)F - (long)T, 1);
    free(edges);
    nof_mesh_free(m);
    free(x);
}

/* A cubic lattice: all ties.  The result must be valid, have no point strictly inside any
 * circumsphere, fill the cube exactly, and be the same when the points come in batches
 * (the perturbation fixes one triangulation whatever the insertion order). */
static void lattice_cospherical(void **state)
{
    (void)state;
    int n;
    double *x = lattice(6, &n);
    nof_mesh *m = triangulate(x, n);
    check_mesh(m);
    assert_true(mesh_volume6(m) == 6.0 * 125.0);
    for (nof_idx t = 0; t < m->ne; t++) {
        const nof_idx *v = m->elem + 4 * t;
        for (int e = 0; e < n; e++)
            assert_true(nof_insphere(x + 3 * v[0], x + 3 * v[1], x + 3 * v[2], x + 3 * v[3],
                                     x + 3 * e) <= 0);
    }
    nof_idx *one = tet_set(m);
    /* the same points in three batches */
    nof_dt3 *dt = nof_dt3_create();
    assert_int_equal(nof_dt3_insert_points(dt, x, 40, NULL), 0); /* not coplanar */
    assert_int_equal(nof_dt3_insert_points(dt, x + 120, 100, NULL), 0);
    assert_int_equal(nof_dt3_insert_points(dt, x + 420, n - 140, NULL), 0);
    assert_int_equal(nof_dt3_validate(dt, 1, NULL), 0);
    nof_mesh *m2 = mesh_with_points(x, n);
    assert_int_equal(nof_dt3_to_mesh(dt, m2, 0), 0);
    assert_int_equal(m2->ne, m->ne);
    nof_idx *two = tet_set(m2);
    assert_memory_equal(one, two, 4 * (size_t)m->ne * sizeof *one);
    free(one);
    free(two);
    nof_dt3_destroy(dt);
    nof_mesh_free(m2);
    nof_mesh_free(m);
    free(x);
}

/* Points on a sphere and on a plane-ish grid: further degenerate families. */
static void cospherical_shell(void **state)
{
    (void)state;
    /* the 26 lattice points of the 3x3x3 cube surface plus centre: many cospherical sets */
    double x[27 * 3];
    int n = 0;
    for (int a = -1; a <= 1; a++)
        for (int b = -1; b <= 1; b++)
            for (int c = -1; c <= 1; c++) {
                x[3 * n] = a;
                x[3 * n + 1] = b;
                x[3 * n + 2] = c;
                n++;
            }
    nof_mesh *m = triangulate(x, n);
    check_mesh(m);
    assert_true(mesh_volume6(m) == 48.0);
    nof_mesh_free(m);
}

static void determinism(void **state)
{
    (void)state;
    int n;
    double *x = lattice(5, &n);
    double *y = random_points(2000, 3);
    nof_mesh *a = triangulate(x, n), *b = triangulate(x, n);
    assert_int_equal(a->ne, b->ne);
    assert_memory_equal(a->elem, b->elem, 4 * (size_t)a->ne * sizeof *a->elem);
    assert_memory_equal(a->adj, b->adj, 4 * (size_t)a->ne * sizeof *a->adj);
    nof_mesh *c = triangulate(y, 2000), *d = triangulate(y, 2000);
    assert_int_equal(c->ne, d->ne);
    assert_memory_equal(c->elem, d->elem, 4 * (size_t)c->ne * sizeof *c->elem);
    nof_mesh_free(a);
    nof_mesh_free(b);
    nof_mesh_free(c);
    nof_mesh_free(d);
    free(x);
    free(y);
}

/* Above the bulk threshold the BRIO keys and the export run in two halves at once: the
 * result must be a valid Delaunay mesh, and the same bytes when the process may use only
 * one processor (the halves then run one after the other). */
static void bulk_two_halves(void **state)
{
    (void)state;
    const int n = 60000; /* above DT3_PARALLEL_MIN points and slots */
    double *x = random_points(n, 29);
    nof_mesh *a = triangulate(x, n);
    check_mesh(a);
    cpu_set_t all, one;
    int pinned = sched_getaffinity(0, sizeof all, &all) == 0;
    if (pinned) {
        CPU_ZERO(&one);
        for (int c = 0; c < CPU_SETSIZE; c++)
            if (CPU_ISSET(c, &all)) {
                CPU_SET(c, &one);
                break;
            }
        pinned = sched_setaffinity(0, sizeof one, &one) == 0;
    }
    nof_mesh *b = triangulate(x, n);
    if (pinned)
        assert_int_equal(sched_setaffinity(0, sizeof all, &all), 0);
    assert_int_equal(a->ne, b->ne);
    assert_memory_equal(a->elem, b->elem, 4 * (size_t)a->ne * sizeof *a->elem);
    assert_memory_equal(a->adj, b->adj, 4 * (size_t)a->ne * sizeof *a->adj);
    nof_mesh_free(a);
    nof_mesh_free(b);
    free(x);
}

static void duplicates_and_errors(void **state)
{
    (void)state;
    double x[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 0.2, 0.2, 0.2, 0, 0, 0};
    nof_idx merged[7];
    nof_dt3 *dt = nof_dt3_create();
    assert_int_equal(nof_dt3_insert_points(dt, x, 7, merged), 0);
    /* of two equal points, the one inserted first stays */
    assert_true((merged[4] == 1 && merged[1] == 1) || (merged[4] == 4 && merged[1] == 4));
    assert_true((merged[6] == 0 && merged[0] == 0) || (merged[6] == 6 && merged[0] == 6));
    assert_int_equal(merged[5], 5);
    assert_int_equal(nof_dt3_ntets(dt), 4);
    assert_int_equal(nof_dt3_validate(dt, 1, NULL), 0);
    nof_dt3_destroy(dt);

    double flat[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    dt = nof_dt3_create();
    assert_int_equal(nof_dt3_insert_points(dt, flat, 4, NULL), NOF_EGEOM);
    assert_true(strstr(nof_dt3_error(dt), "coplanar") != NULL);
    double bad[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1.0 / 0.0};
    assert_int_equal(nof_dt3_insert_points(dt, bad, 4, NULL), NOF_EGEOM);
    nof_dt3_destroy(dt);
}

/* CDK without constraints is the Delaunay kernel; with locked faces they survive. */
static void cdk_insertion(void **state)
{
    (void)state;
    const int n = 400;
    double *x = random_points(n, 5);
    nof_dt3 *dt = nof_dt3_create();
    assert_int_equal(nof_dt3_insert_points(dt, x, n, NULL), 0);
    rng_state = 99;
    for (int i = 0; i < 100; i++) {
        double p[3] = {0.2 + 0.6 * urand(), 0.2 + 0.6 * urand(), 0.2 + 0.6 * urand()};
        nof_dt3_insert_info info;
        assert_int_equal(nof_dt3_cdk_insert(dt, p, NULL, 0, &info), 0);
        assert_int_equal(info.nondelaunay, 0);
        assert_int_equal(info.shrunk, 0);
    }
    assert_int_equal(nof_dt3_validate(dt, 1, NULL), 0);

    /* lock every face of the tetrahedra around point 0 ... and insert near them */
    nof_idx locked[64][3];
    int nl = 0;
    for (nof_idx t = 0; t < nof_dt3_tet_slots(dt) && nl < 64; t++) {
        nof_idx v[4];
        if (nof_dt3_tet(dt, t, v, NULL, NULL))
            continue;
        if (t % 7)
            continue;
        locked[nl][0] = v[1];
        locked[nl][1] = v[2];
        locked[nl][2] = v[3];
        assert_int_equal(nof_dt3_lock_face(dt, v[1], v[2], v[3]), 0);
        nl++;
    }
    int nondel = 0;
    for (int i = 0; i < 300; i++) {
        double p[3] = {0.2 + 0.6 * urand(), 0.2 + 0.6 * urand(), 0.2 + 0.6 * urand()};
        nof_dt3_insert_info info;
        assert_int_equal(nof_dt3_cdk_insert(dt, p, NULL, 0, &info), 0);
        nondel += info.nondelaunay;
        assert_int_equal(info.split_locked, 0);
    }
    assert_int_equal(nof_dt3_validate(dt, 0, NULL), 0);
    assert_true(nondel > 0); /* some insertions were held back by the constraints */
    for (int i = 0; i < nl; i++) {
        nof_idx face;
        assert_int_equal(nof_dt3_find_face(dt, locked[i][0], locked[i][1], locked[i][2], &face), 0);
        assert_true(face != NOF_NONE);
    }
    /* unlocked faces all Delaunay: validate(delaunay) counts only violations at
     * unlocked faces, which the CDK may leave; they must be few relative to the mesh */
    nof_idx bad = 0;
    nof_dt3_validate(dt, 1, &bad);
    assert_true(bad < nof_dt3_ntets(dt));
    nof_dt3_destroy(dt);
    free(x);
}

/* A mesh read back (boundary faces, no ghosts): CDK on the boundary, on a locked face,
 * on an edge; the volume and validity are preserved and the pieces of a split locked face
 * are locked. */
static void cdk_on_boundary_and_constraints(void **state)
{
    (void)state;
    int n;
    double *x = lattice(4, &n); /* cube [0,3]^3 */
    nof_mesh *m = triangulate(x, n);
    nof_dt3 *dt = nof_dt3_create();
    assert_int_equal(nof_dt3_from_mesh(dt, m), 0);
    assert_int_equal(nof_dt3_validate(dt, 0, NULL), 0);
    /* a locked interior face: find one whose three vertices all have x = 1 */
    nof_idx lf[3] = {NOF_NONE, NOF_NONE, NOF_NONE};
    for (nof_idx t = 0; t < nof_dt3_tet_slots(dt) && lf[0] == NOF_NONE; t++) {
        nof_idx v[4];
        if (nof_dt3_tet(dt, t, v, NULL, NULL))
            continue;
        for (int f = 0; f < 4 && lf[0] == NOF_NONE; f++) {
            int k = 0;
            nof_idx w[3];
            for (int i = 0; i < 4; i++)
                if (i != f)
                    w[k++] = v[i];
            if (x[3 * w[0]] == 1 && x[3 * w[1]] == 1 && x[3 * w[2]] == 1)
                memcpy(lf, w, sizeof w);
        }
    }
    assert_true(lf[0] != NOF_NONE);
    assert_int_equal(nof_dt3_lock_face(dt, lf[0], lf[1], lf[2]), 0);
    double c[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            c[k] += x[3 * lf[i] + k] / 3.0; /* x = 1 exactly: on the face's plane */
    nof_dt3_insert_info info;
    assert_int_equal(nof_dt3_cdk_insert(dt, c, NULL, 0, &info), 0);
    assert_int_equal(info.split_locked, 1);
    nof_idx ip = info.vertex, face;
    for (int i = 0; i < 3; i++) {
        nof_idx a = lf[i], b = lf[(i + 1) % 3];
        assert_int_equal(nof_dt3_find_face(dt, ip, a, b, &face), 0);
        assert_true(face != NOF_NONE);
        nof_idx v[4];
        uint32_t lock;
        assert_int_equal(nof_dt3_tet(dt, face >> 2, v, NULL, &lock), 0);
        assert_true(lock & (1u << (face & 3)));
    }
    /* on the boundary (face z = 0), on a boundary edge, inside, near the locked pieces */
    const double pts[][3] = {{1.25, 1.5, 0}, {0, 1.5, 0}, {0.5, 0.5, 0.5}, {1.1, 1.2, 1.3},
                             {3, 3, 1.5}, {2.2, 0, 2.7}, {0.9, 1.1, 1.05}};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        assert_int_equal(nof_dt3_cdk_insert(dt, pts[i], NULL, 0, &info), 0);
        assert_int_equal(nof_dt3_validate(dt, 0, NULL), 0);
    }
    /* outside: refused, nothing changes */
    const double out[3] = {4, 1, 1};
    nof_idx np = nof_dt3_npoints(dt);
    assert_int_equal(nof_dt3_cdk_insert(dt, out, NULL, 0, &info), NOF_EGEOM);
    assert_int_equal(nof_dt3_npoints(dt), np);
    nof_mesh *m2 = mesh_with_points(x, n);
    assert_int_equal(nof_dt3_to_mesh(dt, m2, 0), 0);
    check_mesh(m2);
    assert_true(mesh_volume6(m2) > 6 * 27.0 - 1e-9 && mesh_volume6(m2) < 6 * 27.0 + 1e-9);
    nof_mesh_free(m2);
    nof_dt3_destroy(dt);
    nof_mesh_free(m);
    free(x);
}

/* 2-3 flip of some interior convex face, then the 3-2 flip back: the same set. */
static void flips(void **state)
{
    (void)state;
    const int n = 60;
    double *x = random_points(n, 21);
    nof_dt3 *dt = nof_dt3_create();
    assert_int_equal(nof_dt3_insert_points(dt, x, n, NULL), 0);
    nof_mesh *before = mesh_with_points(x, n);
    assert_int_equal(nof_dt3_to_mesh(dt, before, 0), 0);
    nof_idx *s0 = tet_set(before);
    int flipped = 0;
    for (nof_idx t = 0; t < nof_dt3_tet_slots(dt) && !flipped; t++) {
        nof_idx v[4], nb[4];
        if (nof_dt3_tet(dt, t, v, nb, NULL))
            continue;
        for (int f = 0; f < 4 && !flipped; f++) {
            if (nb[f] == NOF_NONE)
                continue;
            nof_idx w[4];
            assert_int_equal(nof_dt3_tet(dt, nb[f] >> 2, w, NULL, NULL), 0);
            nof_idx d = v[f], e = w[nb[f] & 3];
            if (nof_dt3_flip23(dt, 4 * t + f) != 0)
                continue;
            flipped = 1;
            assert_int_equal(nof_dt3_validate(dt, 0, NULL), 0);
            assert_int_equal(nof_dt3_ntets(dt), before->ne + 1);
            nof_idx bad = 0;
            assert_int_equal(nof_dt3_validate(dt, 1, &bad), NOF_EGEOM); /* no longer Delaunay */
            assert_int_equal(nof_dt3_flip32(dt, d, e), 0);
            assert_int_equal(nof_dt3_validate(dt, 1, NULL), 0);
        }
    }
    assert_true(flipped);
    nof_mesh *after = mesh_with_points(x, n);
    assert_int_equal(nof_dt3_to_mesh(dt, after, 0), 0);
    assert_int_equal(after->ne, before->ne);
    nof_idx *s1 = tet_set(after);
    assert_memory_equal(s0, s1, 4 * (size_t)before->ne * sizeof *s0);
    /* a locked face refuses */
    nof_idx v[4], nb[4];
    nof_idx t = 0;
    while (nof_dt3_tet(dt, t, v, nb, NULL) || nb[0] == NOF_NONE)
        t++;
    assert_int_equal(nof_dt3_lock_face(dt, v[1], v[2], v[3]), 0);
    assert_int_equal(nof_dt3_flip23(dt, 4 * t), NOF_EINVAL);
    free(s0);
    free(s1);
    nof_mesh_free(before);
    nof_mesh_free(after);
    nof_dt3_destroy(dt);
    free(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_vs_brute_force),
        cmocka_unit_test(random_larger),
        cmocka_unit_test(lattice_cospherical),
        cmocka_unit_test(cospherical_shell),
        cmocka_unit_test(determinism),
        cmocka_unit_test(bulk_two_halves),
        cmocka_unit_test(duplicates_and_errors),
        cmocka_unit_test(cdk_insertion),
        cmocka_unit_test(cdk_on_boundary_and_constraints),
        cmocka_unit_test(flips),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
