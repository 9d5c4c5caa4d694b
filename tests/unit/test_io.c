/* Unit tests of framework/io: every shared geometry loads, the bad-input catalogue in
 * tests/data/bad gives its one-line message, ear cutting, every writer round-trips
 * through its reader, output is deterministic and atomic, names are sanitised.
 *
 * Also a helper for tests/io/meshio.sh:
 *   test_io --samples DIR   writes sample meshes (2D, 3D) in every format into DIR
 *   test_io --read FILE     reads a mesh and prints "dim np ne nb ncell nregions nbnd"
 */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "io/io.h"
#include "io/io_internal.h"
#include "mesh/mesh.h"

/* the shared geometries, next to the repository (override: NOF_GEOMETRY_DIR) */
static const char *geometry_dir(void)
{
    const char *d = getenv("NOF_GEOMETRY_DIR");
    return d ? d : "../shared/geometry";
}
#define BAD_DIR "tests/data/bad"

static char tmpdir[256];

static int setup_tmp(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/nof_test_io_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown_tmp(void **state)
{
    (void)state;
    DIR *d = opendir(tmpdir);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d))) {
            if (e->d_name[0] == '.' && (!e->d_name[1] || (e->d_name[1] == '.' && !e->d_name[2])))
                continue;
            char p[600];
            snprintf(p, sizeof p, "%s/%s", tmpdir, e->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(tmpdir);
    return 0;
}

static const char *tmp_path(const char *name)
{
    static char buf[4][600];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, name);
    return buf[k];
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    if (fread(b, 1, (size_t)len, f) != (size_t)len) {
        free(b);
        fclose(f);
        return NULL;
    }
    b[len] = '\0';
    fclose(f);
    if (n)
        *n = (size_t)len;
    return b;
}

/* ---- test meshes ---- */

/* [0,2]x[0,1]: region 1 (two triangles) on the left, region 2 (one quad cell, or two
 * triangles) on the right; interface, a contact with a name that needs sanitising, an
 * outer boundary and one unmarked front edge that must not be written. */
static nof_mesh *mesh2d(int quad)
{
    nof_mesh *m = nof_mesh_new(2);
    static const double p[6][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
    static const int32_t layer[6] = {0, 0, 1, 2, 0, NOF_LAYER_NONE};
    for (int i = 0; i < 6; i++)
        assert_int_equal(nof_mesh_add_point(m, p[i], layer[i], NOF_NONE, NOF_PF_INPUT, NULL), 0);
    nof_idx t[2][3] = {{0, 1, 4}, {0, 4, 5}};
    for (int i = 0; i < 2; i++)
        nof_mesh_add_element(m, t[i], 1, NULL);
    if (quad) {
        nof_idx q[4] = {1, 2, 3, 4};
        nof_mesh_add_cell(m, q, 4, 2, NOF_CELL_POLYGON, NULL);
    } else {
        nof_idx u[2][3] = {{1, 2, 3}, {1, 3, 4}};
        for (int i = 0; i < 2; i++)
            nof_mesh_add_element(m, u[i], 2, NULL);
    }
    static const nof_idx b[7][2] = {{1, 4}, {0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}};
    static const int32_t mk[7] = {1, 2, 2, 3, 3, 3, 3};
    for (int i = 0; i < 7; i++)
        nof_mesh_add_boundary(m, b[i], mk[i], NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL);
    nof_idx front[2] = {0, 4};
    nof_mesh_add_boundary(m, front, NOF_NONE, 1, 1, NOF_BF_FRONT | NOF_BF_LOCKED, NULL);
    nof_mesh_add_region(m, 1, "silicon", "Silicon");
    nof_mesh_add_region(m, 2, "oxide", "Oxide");
    nof_mesh_add_boundary_info(m, 1, "si_ox", NOF_BK_INTERFACE);
    nof_mesh_add_boundary_info(m, 2, "sub contact", NOF_BK_CONTACT);
    nof_mesh_add_boundary_info(m, 3, "outer", NOF_BK_ARTIFICIAL);
    return m;
}

static double det3(const double *a, const double *b, const double *c, const double *d)
{
    double u[3], v[3], w[3];
    for (int k = 0; k < 3; k++)
        u[k] = a[k] - d[k], v[k] = b[k] - d[k], w[k] = c[k] - d[k];
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/* Unit cube in six Kuhn tetrahedra (region 1) with a prism cell on top (region 2);
 * bottom and interface faces marked. */
static nof_mesh *mesh3d(void)
{
    nof_mesh *m = nof_mesh_new(3);
    for (int i = 0; i < 8; i++) {
        double x[3] = {i & 1, (i >> 1) & 1, (i >> 2) & 1};
        nof_mesh_add_point(m, x, i < 4 ? 0 : 1, NOF_NONE, 0, NULL);
    }
    static const double top[3][3] = {{0, 0, 2}, {1, 0, 2}, {1, 1, 2}};
    for (int i = 0; i < 3; i++)
        nof_mesh_add_point(m, top[i], 2, NOF_NONE, 0, NULL);
    static const int perm[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4},
                                   {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
    for (int k = 0; k < 6; k++) {
        nof_idx t[4] = {0, perm[k][0], perm[k][0] + perm[k][1], 7};
        if (det3(m->xyz + 3 * t[0], m->xyz + 3 * t[1], m->xyz + 3 * t[2], m->xyz + 3 * t[3]) < 0) {
            nof_idx x = t[0];
            t[0] = t[1];
            t[1] = x;
        }
        nof_mesh_add_element(m, t, 1, NULL);
    }
    nof_idx prism[6] = {4, 7, 5, 8, 10, 9}; /* like the tets: orient3d(4, 7, 5, 8) > 0 */
    nof_mesh_add_cell(m, prism, 6, 2, NOF_CELL_PRISM, NULL);
    static const nof_idx f[4][3] = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}};
    static const int32_t mk[4] = {5, 5, 6, 6};
    for (int i = 0; i < 4; i++)
        nof_mesh_add_boundary(m, f[i], mk[i], NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL);
    nof_mesh_add_region(m, 1, "silicon", "Silicon");
    nof_mesh_add_region(m, 2, "oxide", "Oxide");
    nof_mesh_add_boundary_info(m, 5, "substrate", NOF_BK_CONTACT);
    nof_mesh_add_boundary_info(m, 6, "si_ox", NOF_BK_INTERFACE);
    return m;
}

/* ---- comparison ---- */

typedef struct canon {
    int32_t v[6];
    int32_t tag;
} canon;

static int canon_cmp(const void *a, const void *b)
{
    return memcmp(a, b, sizeof(canon));
}

static void sort_ints(int32_t *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            int32_t t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

/* sorted canonical lists of simplices (which = 0) or marked boundary entities (1) */
static canon *canon_list(const nof_mesh *m, int which, size_t *n)
{
    int k = which ? m->dim : m->dim + 1;
    size_t cnt = which ? (size_t)m->nb : (size_t)m->ne;
    canon *c = calloc(cnt + 1, sizeof *c);
    size_t j = 0;
    for (size_t i = 0; i < cnt; i++) {
        const nof_idx *v = which ? m->bverts + (size_t)k * i : m->elem + (size_t)k * i;
        int32_t tag = which ? m->bmarker[i] : m->eregion[i];
        if (which && tag == NOF_NONE)
            continue;
        memset(&c[j], 0, sizeof c[j]);
        for (int a = 0; a < k; a++)
            c[j].v[a] = v[a];
        sort_ints(c[j].v, k);
        c[j].tag = tag;
        j++;
    }
    qsort(c, j, sizeof *c, canon_cmp);
    *n = j;
    return c;
}

static void assert_same_list(const nof_mesh *a, const nof_mesh *b, int which)
{
    size_t na, nb;
    canon *ca = canon_list(a, which, &na), *cb = canon_list(b, which, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(ca, cb, na * sizeof *ca);
    free(ca);
    free(cb);
}

/* every element positively oriented (the readers promise it) */
static void assert_oriented(const nof_mesh *m)
{
    for (nof_idx t = 0; t < m->ne; t++)
        assert_true(nof_mesh_element_measure(m, t) > 0);
}

static double region_measure(const nof_mesh *m, int32_t region)
{
    double s = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        if (m->eregion[t] == region)
            s += nof_mesh_element_measure(m, t);
    return s;
}

/* b was read back from a file written from a: same points, boundary, names; when
 * cells were kept, the same simplices and cells; else the same measure per region. */
static void assert_roundtrip(const nof_mesh *a, const nof_mesh *b, int cells_kept, int layers_kept,
                             int names_kept, double scale)
{
    assert_int_equal(a->dim, b->dim);
    assert_int_equal(a->np, b->np);
    for (size_t i = 0; i < (size_t)a->np * (size_t)a->dim; i++)
        assert_true(a->xyz[i] * scale == b->xyz[i]);
    if (layers_kept)
        assert_memory_equal(a->layer, b->layer, sizeof(int32_t) * (size_t)a->np);
    assert_same_list(a, b, 1);
    assert_oriented(b);
    if (cells_kept) {
        assert_same_list(a, b, 0);
        assert_int_equal(a->ncell, b->ncell);
        assert_memory_equal(a->cell_off, b->cell_off, sizeof(nof_idx) * ((size_t)a->ncell + 1));
        assert_memory_equal(a->cell_verts, b->cell_verts, sizeof(nof_idx) * (size_t)a->ncellv);
        assert_memory_equal(a->cell_region, b->cell_region, sizeof(int32_t) * (size_t)a->ncell);
        assert_memory_equal(a->cell_kind, b->cell_kind, sizeof(int32_t) * (size_t)a->ncell);
    } else {
        assert_int_equal(b->ncell, 0);
        /* a quad splits into 2 triangles, a prism into 3 tetrahedra */
        assert_int_equal(b->ne, a->ne + a->ncell * (a->dim == 2 ? 2 : 3));
        double s = pow(scale, a->dim);
        for (int32_t r = 1; r <= 2; r++) {
            double want = region_measure(a, r);
            for (nof_idx k = 0; k < a->ncell; k++)
                if (a->cell_region[k] == r)
                    want += a->dim == 2 ? 1.0 : 0.5; /* the test quad / prism */
            assert_true(fabs(region_measure(b, r) - want * s) <= 1e-12 * want * s);
        }
    }
    /* names: sanitised, unique */
    for (int32_t i = 0; i < a->nregions; i++) {
        const nof_region_info *r = nof_mesh_region(b, a->regions[i].id);
        if (!names_kept) {
            assert_null(r);
            continue;
        }
        assert_non_null(r);
        char want[128];
        nof_physical_name(a->regions[i].name, want, sizeof want);
        assert_string_equal(r->name, want);
    }
    for (int32_t i = 0; i < a->nboundaries; i++) {
        const nof_boundary_info *bi = nof_mesh_boundary(b, a->boundaries[i].marker);
        if (!names_kept) {
            assert_null(bi);
            continue;
        }
        assert_non_null(bi);
        char want[128];
        nof_physical_name(a->boundaries[i].name, want, sizeof want);
        assert_string_equal(bi->name, want);
    }
}

static nof_mesh *write_read(const nof_mesh *m, const char *name, int32_t fmt, int keep,
                            double scale)
{
    nof_write_options o;
    nof_write_options_init(&o);
    o.format = fmt;
    o.keep_quads = keep;
    o.scale = scale;
    nof_error err = {0};
    const char *p = tmp_path(name);
    int rc = nof_write_mesh(m, p, &o, &err);
    if (rc)
        fail_msg("write %s: %s", p, err.msg);
    nof_mesh *b = NULL;
    rc = nof_read_mesh(p, &b, &err);
    if (rc)
        fail_msg("read %s: %s", p, err.msg);
    return b;
}

/* ---- tests ---- */

static void test_shared_geometries(void **state)
{
    (void)state;
    DIR *d = opendir(geometry_dir());
    assert_non_null(d);
    struct dirent *e;
    int loaded = 0;
    while ((e = readdir(d))) {
        size_t n = strlen(e->d_name);
        if (n < 6 || strcmp(e->d_name + n - 5, ".poly") != 0)
            continue;
        char path[600];
        snprintf(path, sizeof path, "%s/%s", geometry_dir(), e->d_name);
        nof_mesh *m = NULL;
        cJSON *sugg = NULL;
        nof_plc_facets *pf = NULL;
        nof_error err = {0};
        int rc = nof_read_geometry_facets(path, &m, &sugg, &pf, &err);
        if (rc)
            fail_msg("%s: %s", path, err.msg);
        assert_non_null(sugg);
        assert_non_null(cJSON_GetObjectItemCaseSensitive(sugg, "global"));
        assert_true(m->nregions >= 2);
        /* one region point per sidecar region, every one named */
        assert_int_equal(m->nseeds, m->nregions);
        for (nof_idx s = 0; s < m->nseeds; s++)
            assert_non_null(nof_mesh_region(m, m->seed_region[s]));
        for (nof_idx j = 0; j < m->nb; j++) {
            assert_non_null(nof_mesh_boundary(m, m->bmarker[j]));
            assert_int_equal(m->bflags[j], NOF_BF_GEOMETRY | NOF_BF_LOCKED);
            assert_int_equal(m->bregion[2 * j], NOF_NONE);
        }
        for (nof_idx i = 0; i < m->np; i++)
            assert_int_equal(m->pflags[i], NOF_PF_INPUT | NOF_PF_BOUNDARY);
        if (m->dim == 3) {
            assert_non_null(pf);
            /* the ear-cut triangles of each facet cover its polygon: n - 2 of them, and
             * their areas add up to the polygon's (Newell) area */
            for (int32_t f = 0; f < pf->nfacets; f++) {
                assert_int_equal(pf->facet_poly[f + 1] - pf->facet_poly[f], 1);
                assert_int_equal(pf->hole_off[f + 1], pf->hole_off[f]);
                nof_idx p = pf->facet_poly[f];
                nof_idx o = pf->poly_off[p], nv = pf->poly_off[p + 1] - o;
                assert_int_equal(pf->tri_off[f + 1] - pf->tri_off[f], nv - 2);
                double nrm[3] = {0, 0, 0}, tri = 0;
                for (nof_idx i = 0; i < nv; i++) {
                    const double *a = m->xyz + 3 * pf->poly_verts[o + i],
                                 *b = m->xyz + 3 * pf->poly_verts[o + (i + 1) % nv];
                    nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
                    nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
                    nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
                }
                for (nof_idx t = pf->tri_off[f]; t < pf->tri_off[f + 1]; t++) {
                    const nof_idx *v = m->bverts + 3 * t;
                    assert_int_equal(m->bmarker[t], pf->marker[f]);
                    double u[3], w[3], c[3];
                    for (int k = 0; k < 3; k++) {
                        u[k] = m->xyz[3 * v[1] + k] - m->xyz[3 * v[0] + k];
                        w[k] = m->xyz[3 * v[2] + k] - m->xyz[3 * v[0] + k];
                    }
                    c[0] = u[1] * w[2] - u[2] * w[1];
                    c[1] = u[2] * w[0] - u[0] * w[2];
                    c[2] = u[0] * w[1] - u[1] * w[0];
                    double a = 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
                    assert_true(a > 0);
                    /* same orientation as the polygon */
                    assert_true(c[0] * nrm[0] + c[1] * nrm[1] + c[2] * nrm[2] > 0);
                    tri += a;
                }
                double poly = 0.5 * sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
                assert_true(fabs(tri - poly) <= 1e-12 * poly);
            }
        } else {
            assert_null(pf);
        }
        if (strcmp(e->d_name, "nmos.poly") == 0) {
            assert_int_equal(m->np, 14);
            assert_int_equal(m->nb, 16);
            assert_string_equal(nof_mesh_region(m, 2)->name, "gate_oxide");
            assert_string_equal(nof_mesh_region(m, 3)->material, "PolySilicon");
            assert_int_equal(nof_mesh_boundary(m, 3)->kind, NOF_BK_CONTACT);
            assert_true(m->xyz[2 * 8] == 2.1 && m->xyz[2 * 8 + 1] == 0.025);
        }
        if (strcmp(e->d_name, "cube-corner.poly") == 0) {
            assert_int_equal(m->np, 15);
            assert_int_equal(pf->nfacets, 12);
            assert_int_equal(m->nb, 9 * 2 + 3 * 4); /* nine quads, three hexagons */
        }
        cJSON_Delete(sugg);
        nof_plc_facets_free(pf);
        nof_mesh_free(m);
        loaded++;
    }
    closedir(d);
    assert_true(loaded >= 9);
}

typedef struct bad_case {
    const char *file;
    int code;
    const char *msg; /* after "tests/data/bad/" */
} bad_case;

static const bad_case bad_cases[] = {
    {"count-short.poly", NOF_EPARSE, "count-short.poly:7: vertex id 4, expected 5"},
    {"nan.poly", NOF_EGEOM, "nan.poly:5: coordinate x of vertex 3 is not finite ('nan')"},
    {"inf.poly", NOF_EGEOM, "inf.poly:6: coordinate y of vertex 4 is not finite ('-inf')"},
    {"duplicate-vertex.poly", NOF_EGEOM, "duplicate-vertex.poly:7: vertex 5 duplicates vertex 2"},
    {"zero-length.poly", NOF_EGEOM,
     "zero-length.poly:12: segment 5 has zero length (vertex 3 twice)"},
    {"id-range.poly", NOF_EPARSE, "id-range.poly:10: vertex 9 out of range 1..4"},
    {"crossing.poly", NOF_EGEOM, "crossing.poly:13: segment 6 crosses segment 5"},
    {"overlap.poly", NOF_EGEOM, "overlap.poly:13: segment 5 overlaps segment 1"},
    {"vertex-on-segment.poly", NOF_EGEOM,
     "vertex-on-segment.poly:9: vertex 5 lies on the interior of segment 1"},
    {"dangling.poly", NOF_EGEOM,
     "dangling.poly:7: vertex 5 is a dangling end of segment 5 (the boundary is not closed)"},
    {"not-closed.poly", NOF_EGEOM,
     "not-closed.poly:20: segment 9 separates no two regions (the boundary is not closed "
     "there)"},
    {"unused-vertex.poly", NOF_EGEOM, "unused-vertex.poly:7: vertex 5 is used by no segment"},
    {"repeated-segment.poly", NOF_EGEOM, "repeated-segment.poly:12: segment 5 repeats segment 1"},
    {"bad-marker.poly", NOF_EGEOM,
     "bad-marker.poly:9: segment marker 7 is not in tests/data/bad/bad-marker.json"},
    {"bad-region.poly", NOF_EGEOM,
     "bad-region.poly:14: region id 9 is not in tests/data/bad/bad-region.json"},
    {"unknown-key.poly", NOF_EPARSE, "unknown-key.json:2: regions.1: unknown key 'colour'"},
    {"bad-kind.poly", NOF_EPARSE,
     "bad-kind.json: boundaries.1.kind: must be \"interface\", \"contact\" or \"artificial\""},
    {"malformed-json.poly", NOF_EPARSE, "malformed-json.json:3: malformed JSON"},
    {"wrong-dimension.poly", NOF_EGEOM, "wrong-dimension.json: dimension: the geometry is 2D"},
    {"bad-dimension.poly", NOF_EUNSUP, "bad-dimension.poly:2: dimension 4 is not 2 or 3"},
    {"garbage.poly", NOF_EPARSE, "garbage.poly:4: expected an integer vertex id, got 'x'"},
    {"trailing-token.poly", NOF_EPARSE, "trailing-token.poly:8: unexpected '6' at end of line"},
    {"fractional-region.poly", NOF_EPARSE,
     "fractional-region.poly:14: regional attribute 1.5 is not an integer region id"},
    {"ids-start-at-2.poly", NOF_EPARSE,
     "ids-start-at-2.poly:3: vertex ids must start at 0 or 1, got 2"},
    {"unknown-extension.xyz", NOF_EUNSUP,
     "unknown-extension.xyz: unknown geometry format (expected .poly or .node)"},
    {"missing.poly", NOF_EIO, "missing.poly: cannot open: No such file or directory"},
    {"seed-on-segment.poly", NOF_EGEOM,
     "seed-on-segment.poly:14: region point 1 lies on segment 1"},
    {"hole-on-vertex.poly", NOF_EGEOM, "hole-on-vertex.poly:13: hole 1 lies on segment 2"},
    {"repeated-facet-3d.poly", NOF_EGEOM, "repeated-facet-3d.poly:24: facet 7 repeats facet 1"},
    {"piercing-facet-3d.poly", NOF_EGEOM,
     "piercing-facet-3d.poly:27: facet 7 intersects facet 2 (facets may meet only in shared "
     "edges and vertices)"},
    {"overlapping-facets-3d.poly", NOF_EGEOM,
     "overlapping-facets-3d.poly:30: facet 7 intersects facet 2 (facets may meet only in "
     "shared edges and vertices)"},
    {"t-junction-3d.poly", NOF_EGEOM,
     "t-junction-3d.poly:26: facet 5 intersects facet 2 (facets may meet only in shared "
     "edges and vertices)"},
    {"open-surface-3d.poly", NOF_EGEOM,
     "open-surface-3d.poly:12: edge 1-4 of facet 1 belongs to no other facet (the surface is "
     "not closed)"},
    {"bowtie-facet-3d.poly", NOF_EGEOM,
     "bowtie-facet-3d.poly:12: facet 1: the polygon is not "
     "simple"},
    {"hole-empties-facet-3d.poly", NOF_EGEOM,
     "hole-empties-facet-3d.poly:12: facet 1: the facet is empty"},
    {"facet-two-vertices-3d.poly", NOF_EGEOM,
     "facet-two-vertices-3d.poly:13: facet 1: a polygon needs at least 3 vertices"},
};

static void test_bad_catalogue(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        char path[300], want[600];
        snprintf(path, sizeof path, "%s/%s", BAD_DIR, bad_cases[i].file);
        snprintf(want, sizeof want, "%s/%s", BAD_DIR, bad_cases[i].msg);
        nof_mesh *m = (nof_mesh *)1;
        cJSON *s = (cJSON *)1;
        nof_error err = {0};
        int rc = nof_read_geometry(path, &m, &s, &err);
        if (rc != bad_cases[i].code || strcmp(err.msg, want) != 0)
            fail_msg("%s: got %d '%s', want %d '%s'", path, rc, err.msg, bad_cases[i].code, want);
        assert_null(m);
        assert_null(s);
        assert_null(strchr(err.msg, '\n'));
    }
}

static double poly_area2(const double *p, int n)
{
    double a = 0;
    for (int i = 0; i < n; i++) {
        const double *u = p + 2 * i, *v = p + 2 * ((i + 1) % n);
        a += u[0] * v[1] - u[1] * v[0];
    }
    return a;
}

static void check_earcut(const double *p, int n, int want_rc)
{
    int tri[3 * 64];
    int rc = io_earcut(p, n, tri);
    assert_int_equal(rc, want_rc);
    if (rc)
        return;
    double total = 0, sign = poly_area2(p, n) > 0 ? 1 : -1;
    for (int t = 0; t < n - 2; t++) {
        double q[6];
        for (int k = 0; k < 3; k++)
            memcpy(q + 2 * k, p + 2 * tri[3 * t + k], 2 * sizeof(double));
        double a = poly_area2(q, 3);
        assert_true(a * sign > 0); /* non-degenerate, oriented like the polygon */
        total += a;
    }
    assert_true(total == poly_area2(p, n)); /* small integers: exact */
}

static void test_earcut(void **state)
{
    (void)state;
    /* L shape with collinear vertices on its long edges */
    static const double L[] = {0, 0, 1, 0, 2, 0, 3, 0, 3, 1, 1, 1, 1, 2, 1, 3, 0, 3, 0, 2, 0, 1};
    check_earcut(L, 11, 0);
    /* the same clockwise */
    double Lr[22];
    for (int i = 0; i < 11; i++)
        memcpy(Lr + 2 * i, L + 2 * (10 - i), 2 * sizeof(double));
    check_earcut(Lr, 11, 0);
    /* U shape */
    static const double U[] = {0, 0, 3, 0, 3, 3, 2, 3, 2, 1, 1, 1, 1, 3, 0, 3};
    check_earcut(U, 8, 0);
    /* triangle with many collinear points on one side: only a fan from the apex works */
    static const double fan[] = {0, 0, 1, 0, 2, 0, 3, 0, 4, 0, 5, 0, 2, 4};
    check_earcut(fan, 7, 0);
    /* comb with teeth whose tips line up with a base vertex */
    static const double comb[] = {0, 0, 6, 0, 6, 2, 5, 2, 5, 1, 4, 1, 4, 2,
                                  3, 2, 3, 1, 2, 1, 2, 2, 1, 2, 1, 1, 0, 1};
    check_earcut(comb, 14, 0);
    /* not simple: a bow tie, and a degenerate "polygon" */
    static const double bow[] = {0, 0, 1, 1, 1, 0, 0, 1};
    check_earcut(bow, 4, NOF_EGEOM);
    static const double line[] = {0, 0, 1, 0, 2, 0};
    check_earcut(line, 3, NOF_EGEOM);
}

/* Random star-shaped polygons on a small integer grid (many collinear vertices): n - 2
 * positive triangles whose areas add up exactly to the polygon's. */
static void test_earcut_random(void **state)
{
    (void)state;
    unsigned seed = 777;
    int rounds = getenv("NOF_TEST_QUICK") ? 100 : 1000, checked = 0;
    for (int round = 0; round < rounds; round++) {
        double p[2 * 60], ang[60];
        int n = 0, want = 3 + round % 50;
        while (n < want) {
            seed = seed * 1103515245u + 12345u;
            int x = (int)((seed >> 16) % 13) - 6;
            seed = seed * 1103515245u + 12345u;
            int y = (int)((seed >> 16) % 13) - 6;
            if (x == 0 && y == 0)
                continue;
            int clash = 0; /* one vertex per direction from the centre */
            for (int k = 0; k < n; k++)
                clash |=
                    p[2 * k] * y - p[2 * k + 1] * x == 0 && p[2 * k] * x + p[2 * k + 1] * y > 0;
            if (clash) {
                if (n > 0 && round % 7 == 0)
                    break; /* sometimes fewer vertices */
                continue;
            }
            p[2 * n] = x, p[2 * n + 1] = y, ang[n] = atan2(y, x);
            n++;
        }
        if (n < 3)
            continue;
        for (int i = 1; i < n; i++) /* sort by angle */
            for (int j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
                double t = ang[j];
                ang[j] = ang[j - 1], ang[j - 1] = t;
                for (int k = 0; k < 2; k++) {
                    t = p[2 * j + k];
                    p[2 * j + k] = p[2 * j - 2 + k], p[2 * j - 2 + k] = t;
                }
            }
        int star = 1; /* the centre sees every edge from inside: gaps below pi */
        for (int i = 0; i < n; i++) {
            double g = i + 1 < n ? ang[i + 1] - ang[i] : ang[0] + 2 * M_PI - ang[i];
            star &= g < M_PI - 1e-9;
        }
        if (!star)
            continue;
        check_earcut(p, n, 0);
        checked++;
    }
    assert_true(checked > rounds / 2);
}

static void test_roundtrip_2d(void **state)
{
    (void)state;
    nof_mesh *a = mesh2d(1), *b;
    b = write_read(a, "q.msh", NOF_FMT_AUTO, 1, 1);
    assert_roundtrip(a, b, 1, 0, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "q.vtu", NOF_FMT_AUTO, 1, 1);
    assert_roundtrip(a, b, 1, 1, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "s.vtu", NOF_FMT_VTU, 0, 1);
    assert_roundtrip(a, b, 0, 1, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "s22.msh", NOF_FMT_MSH22, 1, 1); /* msh22 always splits */
    assert_roundtrip(a, b, 0, 0, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "s41.msh", NOF_FMT_MSH41, 0, 1);
    assert_roundtrip(a, b, 0, 0, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "tri.node", NOF_FMT_AUTO, 0, 1);
    assert_roundtrip(a, b, 0, 0, 0, 1);
    assert_true(io_file_exists(tmp_path("tri.ele")) && io_file_exists(tmp_path("tri.poly")));
    nof_mesh_free(b);
    /* a simplicial mesh comes back identical from every format */
    nof_mesh *c = mesh2d(0);
    static const char *names[] = {"t.msh", "t22.msh", "t.vtu", "t.node"};
    static const int32_t fmts[] = {NOF_FMT_MSH41, NOF_FMT_MSH22, NOF_FMT_VTU, NOF_FMT_NODE};
    for (int i = 0; i < 4; i++) {
        b = write_read(c, names[i], fmts[i], 0, 1);
        assert_roundtrip(c, b, 1, fmts[i] == NOF_FMT_VTU, fmts[i] != NOF_FMT_NODE, 1);
        nof_mesh_free(b);
    }
    nof_mesh_free(c);
    nof_mesh_free(a);
}

static void test_roundtrip_3d(void **state)
{
    (void)state;
    nof_mesh *a = mesh3d(), *b;
    b = write_read(a, "p.msh", NOF_FMT_MSH41, 1, 1);
    assert_roundtrip(a, b, 1, 0, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "p.vtu", NOF_FMT_VTU, 1, 1);
    assert_roundtrip(a, b, 1, 1, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "p22.msh", NOF_FMT_MSH22, 0, 1);
    assert_roundtrip(a, b, 0, 0, 1, 1);
    nof_mesh_free(b);
    b = write_read(a, "p.node", NOF_FMT_NODE, 0, 1);
    assert_roundtrip(a, b, 0, 0, 0, 1);
    assert_true(io_file_exists(tmp_path("p.face")));
    nof_mesh_free(b);
    b = write_read(a, "scaled.msh", NOF_FMT_MSH22, 0, 1e-4);
    assert_roundtrip(a, b, 0, 0, 1, 1e-4);
    nof_mesh_free(b);
    nof_mesh_free(a);
}

/* The DEVSIM subset, byte for byte. */
static void test_msh22_exact(void **state)
{
    (void)state;
    nof_mesh *m = nof_mesh_new(2);
    static const double p[3][2] = {{0, 0}, {1, 0}, {0, 0.1}};
    for (int i = 0; i < 3; i++)
        nof_mesh_add_point(m, p[i], 0, NOF_NONE, 0, NULL);
    nof_idx t[3] = {0, 1, 2}, e0[2] = {0, 1}, e1[2] = {1, 2};
    nof_mesh_add_element(m, t, 4, NULL);
    nof_mesh_add_boundary(m, e0, 7, NOF_NONE, NOF_NONE, 0, NULL);
    nof_mesh_add_boundary(m, e1, NOF_NONE, NOF_NONE, NOF_NONE, 0, NULL);
    nof_mesh_add_region(m, 4, "gate oxide", "Oxide");
    nof_mesh_add_boundary_info(m, 7, "gate-oxide", NOF_BK_CONTACT);
    nof_write_options o;
    nof_write_options_init(&o);
    o.format = NOF_FMT_MSH22;
    o.scale = 1e-4;
    nof_error err = {0};
    assert_int_equal(nof_write_mesh(m, tmp_path("dev.msh"), &o, &err), 0);
    char *s = slurp(tmp_path("dev.msh"), NULL);
    char want[1024];
    snprintf(want, sizeof want,
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
             "$PhysicalNames\n2\n1 7 \"gate_oxide_2\"\n2 4 \"gate_oxide\"\n$EndPhysicalNames\n"
             "$Nodes\n3\n1 0 0 0\n2 %.17g 0 0\n3 0 %.17g 0\n$EndNodes\n"
             "$Elements\n2\n1 1 2 7 7 1 2\n2 2 2 4 4 1 2 3\n$EndElements\n",
             1.0 * 1e-4, 0.1 * 1e-4);
    assert_string_equal(s, want);
    free(s);
    nof_mesh_free(m);
}

static void test_deterministic(void **state)
{
    (void)state;
    nof_mesh *m = mesh2d(1);
    static const char *ext[] = {"msh", "vtu", "svg", "node"};
    for (int i = 0; i < 4; i++) {
        char n1[32], n2[32];
        snprintf(n1, sizeof n1, "det1.%s", ext[i]);
        snprintf(n2, sizeof n2, "det2.%s", ext[i]);
        nof_error err = {0};
        assert_int_equal(nof_write_mesh(m, tmp_path(n1), NULL, &err), 0);
        assert_int_equal(nof_write_mesh(m, tmp_path(n2), NULL, &err), 0);
        size_t l1, l2;
        char *a = slurp(tmp_path(n1), &l1), *b = slurp(tmp_path(n2), &l2);
        assert_non_null(a);
        assert_int_equal(l1, l2);
        assert_memory_equal(a, b, l1);
        free(a);
        free(b);
    }
    nof_mesh_free(m);
}

static int count_temporaries(void)
{
    DIR *d = opendir(tmpdir);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += e->d_name[0] == '.' && strchr(e->d_name, 'X') == NULL && strlen(e->d_name) > 2;
    closedir(d);
    return n;
}

static void test_atomic(void **state)
{
    (void)state;
    nof_mesh *m = mesh2d(0);
    nof_error err = {0};
    /* missing directory */
    assert_int_equal(nof_write_mesh(m, "/nonexistent-dir/x.msh", NULL, &err), NOF_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent-dir/x.msh: cannot create"));
    /* a region id Gmsh cannot take: the old file stays, no temporary is left */
    FILE *f = fopen(tmp_path("keep.msh"), "w");
    fputs("old\n", f);
    fclose(f);
    m->eregion[0] = 0;
    nof_error_clear(&err);
    assert_int_equal(nof_write_mesh(m, tmp_path("keep.msh"), NULL, &err), NOF_EINVAL);
    assert_non_null(strstr(err.msg, "Gmsh needs positive physical tags"));
    char *s = slurp(tmp_path("keep.msh"), NULL);
    assert_string_equal(s, "old\n");
    free(s);
    assert_int_equal(count_temporaries(), 0);
    /* a successful write replaces it */
    m->eregion[0] = 1;
    assert_int_equal(nof_write_mesh(m, tmp_path("keep.msh"), NULL, &err), 0);
    s = slurp(tmp_path("keep.msh"), NULL);
    assert_true(strncmp(s, "$MeshFormat\n4.1 0 8\n", 20) == 0);
    free(s);
    assert_int_equal(count_temporaries(), 0);
    /* bad options */
    nof_error_clear(&err);
    assert_int_equal(nof_write_mesh(m, tmp_path("x.unknown"), NULL, &err), NOF_EUNSUP);
    nof_write_options o;
    nof_write_options_init(&o);
    o.scale = -1;
    nof_error_clear(&err);
    assert_int_equal(nof_write_mesh(m, tmp_path("neg.msh"), &o, &err), NOF_EINVAL);
    assert_false(io_file_exists(tmp_path("neg.msh")));
    nof_mesh_free(m);
    m = mesh3d();
    nof_error_clear(&err);
    assert_int_equal(nof_write_mesh(m, tmp_path("x.svg"), NULL, &err), NOF_EUNSUP);
    assert_false(io_file_exists(tmp_path("x.svg")));
    nof_mesh_free(m);
}

static void test_names(void **state)
{
    (void)state;
    char b[64];
    nof_physical_name("gate oxide-1.2", b, sizeof b);
    assert_string_equal(b, "gate_oxide_1_2");
    nof_physical_name("1st", b, sizeof b);
    assert_string_equal(b, "r_1st");
    nof_physical_name("", b, sizeof b);
    assert_string_equal(b, "unnamed");
    nof_physical_name("Si:n@1", b, sizeof b);
    assert_string_equal(b, "Si:n@1");
    nof_physical_name("\xc2\xb5m", b, sizeof b); /* non-ASCII */
    assert_string_equal(b, "r___m");
    /* uniqueness across regions and boundaries, and fallbacks */
    nof_mesh *m = mesh2d(0);
    free((char *)m->boundaries[2].name);
    m->boundaries[2].name = nof_strdup("oxide"); /* clashes with the region name */
    m->eregion[0] = m->eregion[1] = 9;           /* a region without a table entry */
    io_names nm;
    nof_error err = {0};
    assert_int_equal(io_names_build(m, &nm, &err), 0);
    assert_int_equal(nm.nreg, 2);
    assert_string_equal(nm.reg_name[0], "oxide");
    assert_string_equal(nm.reg_name[1], "region_9");
    assert_int_equal(nm.nbnd, 3);
    assert_string_equal(nm.bnd_name[0], "si_ox");
    assert_string_equal(nm.bnd_name[1], "sub_contact");
    assert_string_equal(nm.bnd_name[2], "oxide_2");
    io_names_free(&nm);
    nof_mesh_free(m);
}

static void test_formats(void **state)
{
    (void)state;
    int32_t f = -1;
    nof_error err = {0};
    assert_int_equal(nof_format_from_name("msh22", &f, &err), 0);
    assert_int_equal(f, NOF_FMT_MSH22);
    assert_int_equal(nof_format_from_name("msh", &f, &err), 0);
    assert_int_equal(f, NOF_FMT_MSH41);
    assert_int_equal(nof_format_from_path("a/b.c/x.vtu", &f, &err), 0);
    assert_int_equal(f, NOF_FMT_VTU);
    assert_int_equal(nof_format_from_path("x.node", &f, &err), 0);
    assert_int_equal(f, NOF_FMT_NODE);
    assert_int_equal(nof_format_from_name("stl", &f, &err), NOF_EINVAL);
    nof_error_clear(&err);
    assert_int_equal(nof_format_from_path("dir.v/mesh", &f, &err), NOF_EUNSUP);
}

static void test_vtu_content(void **state)
{
    (void)state;
    nof_mesh *m = mesh2d(1);
    int32_t flags[3] = {0, 1, 1}; /* two triangles, one quad cell */
    nof_cell_flags cf = {"delaunay_violation", flags};
    nof_write_options o;
    nof_write_options_init(&o);
    o.nflags = 1;
    o.flags = &cf;
    nof_error err = {0};
    assert_int_equal(nof_write_mesh(m, tmp_path("f.vtu"), &o, &err), 0);
    char *s = slurp(tmp_path("f.vtu"), NULL);
    /* 6 marked boundary lines, 2 triangles, the quad split into 2 */
    /* 7 marked boundary lines (the front edge is not written), 2 triangles, the quad
     * split into 2; boundary cells carry flag 0, split cells repeat their cell's flag */
    assert_non_null(strstr(s, "NumberOfPoints=\"6\" NumberOfCells=\"11\""));
    assert_non_null(
        strstr(s, "Name=\"delaunay_violation\" format=\"ascii\">\n0 0 0 0 0 0 0 0 1 1 1\n"));
    assert_non_null(strstr(s, "Name=\"gmsh:physical\" format=\"ascii\">\n1 2 2 3 3 3 3 1 1 2 2\n"));
    assert_non_null(
        strstr(s, "Name=\"sub_contact\" NumberOfTuples=\"2\" format=\"ascii\">\n2 1\n"));
    /* cell layer = largest point layer: triangle (0 1 4) -> 0, (0 4 5) -> 0 */
    assert_non_null(strstr(s, "<CellData>"));
    free(s);
    /* a flag array with a bad name is refused */
    cf.name = "bad name";
    nof_error_clear(&err);
    assert_int_equal(nof_write_mesh(m, tmp_path("g.vtu"), &o, &err), NOF_EINVAL);
    assert_false(io_file_exists(tmp_path("g.vtu")));
    nof_mesh_free(m);
}

static int count_of(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = strstr(s, what); p; p = strstr(p + 1, what))
        n++;
    return n;
}

static void test_svg(void **state)
{
    (void)state;
    nof_mesh *m = mesh2d(0);
    nof_write_options o;
    nof_write_options_init(&o);
    nof_error err = {0};
    assert_int_equal(nof_write_mesh(m, tmp_path("a.svg"), &o, &err), 0);
    char *s = slurp(tmp_path("a.svg"), NULL);
    assert_int_equal(count_of(s, "<polygon"), 4);
    assert_int_equal(count_of(s, "<polyline"), 7);
    assert_non_null(strstr(s, "<g id=\"silicon\" fill=\"#a9c4eb\""));
    assert_non_null(strstr(s, "stroke=\"#cc0000\"")); /* the contact */
    free(s);
    o.svg_zoom = 1;
    o.svg_window[0] = 1.5, o.svg_window[1] = 0.2, o.svg_window[2] = 1.9, o.svg_window[3] = 0.4;
    o.svg_width = 400;
    assert_int_equal(nof_write_mesh(m, tmp_path("z.svg"), &o, &err), 0);
    s = slurp(tmp_path("z.svg"), NULL);
    assert_int_equal(count_of(s, "<polygon"), 2); /* only the right-hand triangles */
    assert_non_null(strstr(s, "width=\"400\""));
    free(s);
    nof_mesh_free(m);
}

/* General TetGen facets: the cube [0,2]^3 whose top facet is a square with a square hole
 * (two polygons and a hole point) filled by a second facet, whose bottom has a segment
 * inside, and whose front carries an inner polygon that is only a constraint. */
static void test_general_facets(void **state)
{
    (void)state;
    FILE *f = fopen(tmp_path("win.poly"), "w");
    fputs("16 3 0 0\n"
          "1 0 0 0\n2 2 0 0\n3 2 2 0\n4 0 2 0\n5 0 0 2\n6 2 0 2\n7 2 2 2\n8 0 2 2\n"
          "9 0.5 0.5 2\n10 1.5 0.5 2\n11 1.5 1.5 2\n12 0.5 1.5 2\n"
          "13 0.5 0 0.5\n14 1.5 0 0.5\n15 1.5 0 1.5\n16 0.5 0 1.5\n"
          "7 1\n"
          "2 0 1\n4 1 2 3 4\n2 1 3\n"                     /* bottom with a diagonal segment */
          "2 1 2\n4 5 6 7 8\n4 9 10 11 12\n1 1.0 1.0 2\n" /* top with a window */
          "1 0 3\n4 9 10 11 12\n"                         /* the window */
          "2 0 1\n4 1 2 6 5\n4 13 14 15 16\n"             /* front with a constraint square */
          "1 0 1\n4 2 3 7 6\n1 0 1\n4 3 4 8 7\n1 0 1\n4 4 1 5 8\n"
          "0\n1\n1 1 1 1 1 -1\n",
          f);
    fclose(f);
    nof_mesh *m = NULL;
    nof_plc_facets *pf = NULL;
    nof_error err = {0};
    if (nof_read_geometry_facets(tmp_path("win.poly"), &m, NULL, &pf, &err))
        fail_msg("%s", err.msg);
    assert_int_equal(pf->nfacets, 7);
    assert_int_equal(pf->facet_poly[pf->nfacets], 10);
    assert_int_equal(pf->hole_off[2] - pf->hole_off[1], 1);
    static const double area[7] = {4, 3, 1, 4, 4, 4, 4};
    for (int32_t k = 0; k < 7; k++) {
        double a = 0;
        int diagonal = 0;
        for (nof_idx t = pf->tri_off[k]; t < pf->tri_off[k + 1]; t++) {
            const nof_idx *v = m->bverts + 3 * t;
            double u[3], w[3], c[3];
            for (int i = 0; i < 3; i++) {
                u[i] = m->xyz[3 * v[1] + i] - m->xyz[3 * v[0] + i];
                w[i] = m->xyz[3 * v[2] + i] - m->xyz[3 * v[0] + i];
            }
            c[0] = u[1] * w[2] - u[2] * w[1];
            c[1] = u[2] * w[0] - u[0] * w[2];
            c[2] = u[0] * w[1] - u[1] * w[0];
            a += 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            for (int i = 0; i < 3; i++)
                diagonal |=
                    (v[i] == 0 && v[(i + 1) % 3] == 2) || (v[i] == 2 && v[(i + 1) % 3] == 0);
        }
        assert_true(fabs(a - area[k]) < 1e-12);
        if (k == 0)
            assert_true(diagonal); /* the segment inside the bottom is an edge */
    }
    /* the front's constraint square is triangulated on both sides: 8 + 2 triangles */
    assert_int_equal(pf->tri_off[4] - pf->tri_off[3], 10);
    nof_plc_facets_free(pf);
    nof_mesh_free(m);
    /* without the window facet the top's hole leaves the surface open */
    f = fopen(tmp_path("open.poly"), "w");
    fputs("12 3 0 0\n"
          "1 0 0 0\n2 2 0 0\n3 2 2 0\n4 0 2 0\n5 0 0 2\n6 2 0 2\n7 2 2 2\n8 0 2 2\n"
          "9 0.5 0.5 2\n10 1.5 0.5 2\n11 1.5 1.5 2\n12 0.5 1.5 2\n"
          "6 1\n1 0 1\n4 1 2 3 4\n2 1 2\n4 5 6 7 8\n4 9 10 11 12\n1 1.0 1.0 2\n"
          "1 0 1\n4 1 2 6 5\n1 0 1\n4 2 3 7 6\n1 0 1\n4 3 4 8 7\n1 0 1\n4 4 1 5 8\n"
          "0\n0\n",
          f);
    fclose(f);
    assert_int_equal(nof_read_geometry(tmp_path("open.poly"), &m, NULL, &err), NOF_EGEOM);
    assert_non_null(
        strstr(err.msg, "open.poly:17: edge 9-10 of facet 2 belongs to no other facet"));
}

/* Two stacked boxes sharing an interface facet load; two random cubes are refused exactly
 * when their surfaces meet (closed boxes intersect and neither is strictly inside). */
static void write_cubes(const char *name, const int *lo, const int *size, int ncubes)
{
    FILE *f = fopen(tmp_path(name), "w");
    fprintf(f, "%d 3 0 0\n", 8 * ncubes);
    for (int c = 0; c < ncubes; c++)
        for (int i = 0; i < 8; i++)
            fprintf(f, "%d %d %d %d\n", 8 * c + i + 1, lo[3 * c] + (i & 1) * size[c],
                    lo[3 * c + 1] + ((i >> 1) & 1) * size[c],
                    lo[3 * c + 2] + ((i >> 2) & 1) * size[c]);
    static const int face[6][4] = {{1, 2, 4, 3}, {5, 6, 8, 7}, {1, 2, 6, 5},
                                   {3, 4, 8, 7}, {1, 3, 7, 5}, {2, 4, 8, 6}};
    fprintf(f, "%d 1\n", 6 * ncubes);
    for (int c = 0; c < ncubes; c++)
        for (int k = 0; k < 6; k++)
            fprintf(f, "1 0 1\n4 %d %d %d %d\n", 8 * c + face[k][0], 8 * c + face[k][1],
                    8 * c + face[k][2], 8 * c + face[k][3]);
    fprintf(f, "0\n0\n");
    fclose(f);
}

static void test_facet_intersections(void **state)
{
    (void)state;
    FILE *f = fopen(tmp_path("boxes.poly"), "w");
    fputs("14 3 0 0\n1 0 0 0\n2 2 0 0\n3 2 1 0\n4 0 1 0\n5 0 0 1\n6 2 0 1\n7 2 1 1\n"
          "8 0 1 1\n9 1 0 1\n10 1 1 1\n11 0 0 2\n12 1 0 2\n13 1 1 2\n14 0 1 2\n12 1\n"
          "1 0 1\n4 1 2 3 4\n1 0 2\n4 5 9 10 8\n1 0 1\n4 9 6 7 10\n1 0 1\n5 1 2 6 9 5\n"
          "1 0 1\n4 2 3 7 6\n1 0 1\n5 3 4 8 10 7\n1 0 1\n4 4 1 5 8\n1 0 1\n4 11 12 13 14\n"
          "1 0 1\n4 5 9 12 11\n1 0 1\n4 9 10 13 12\n1 0 1\n4 10 8 14 13\n1 0 1\n"
          "4 8 5 11 14\n0\n0\n",
          f);
    fclose(f);
    nof_mesh *m = NULL;
    nof_error err = {0};
    if (nof_read_geometry(tmp_path("boxes.poly"), &m, NULL, &err))
        fail_msg("%s", err.msg);
    nof_mesh_free(m);
    unsigned seed = 4242;
    int rounds = getenv("NOF_TEST_QUICK") ? 60 : 400, clash = 0;
    for (int round = 0; round < rounds; round++) {
        int lo[6] = {0, 0, 0}, size[2] = {4, 1 + round % 3};
        for (int k = 0; k < 3; k++) {
            seed = seed * 1103515245u + 12345u;
            lo[3 + k] = (int)((seed >> 16) % 8) - 2;
        }
        int meet = 1, inside = 1; /* B is never larger than A */
        for (int k = 0; k < 3; k++) {
            int a0 = lo[k], a1 = lo[k] + size[0], b0 = lo[3 + k], b1 = lo[3 + k] + size[1];
            meet &= b0 <= a1 && a0 <= b1;
            inside &= a0 < b0 && b1 < a1;
        }
        int want_fail = meet && !inside;
        write_cubes("cubes.poly", lo, size, 2);
        nof_error_clear(&err);
        int rc = nof_read_geometry(tmp_path("cubes.poly"), &m, NULL, &err);
        if ((rc != 0) != want_fail)
            fail_msg("round %d: cube at %d %d %d size %d: rc %d '%s'", round, lo[3], lo[4], lo[5],
                     size[1], rc, err.msg);
        if (rc == 0)
            nof_mesh_free(m);
        clash += want_fail;
    }
    assert_true(clash > rounds / 10 && clash < rounds);
}

/* A .node/.ele pair as geometry input, with its sidecar. */
static void test_node_geometry(void **state)
{
    (void)state;
    nof_mesh *m = mesh2d(0);
    nof_error err = {0};
    assert_int_equal(nof_write_mesh(m, tmp_path("g.node"), NULL, &err), 0);
    FILE *f = fopen(tmp_path("g.json"), "w");
    fputs("{\"units\": \"um\", \"dimension\": 2, \"regions\": {\"1\": {\"name\": \"a\", "
          "\"material\": \"Silicon\"}, \"2\": {\"name\": \"b\", \"material\": \"Oxide\"}},"
          " \"suggested\": {\"global\": {\"hloc\": 0.1}}}\n",
          f);
    fclose(f);
    nof_mesh *g = NULL;
    cJSON *sugg = NULL;
    assert_int_equal(nof_read_geometry(tmp_path("g.node"), &g, &sugg, &err), 0);
    assert_int_equal(g->np, 6);
    assert_int_equal(g->ne, 4);
    assert_int_equal(g->nb, 0);
    assert_string_equal(nof_mesh_region(g, 2)->name, "b");
    assert_non_null(sugg);
    cJSON_Delete(sugg);
    nof_mesh_free(g);
    /* a region id missing from the sidecar is an error there too */
    f = fopen(tmp_path("g.json"), "w");
    fputs("{\"regions\": {\"1\": {\"name\": \"a\", \"material\": \"Silicon\"}}}\n", f);
    fclose(f);
    assert_int_equal(nof_read_geometry(tmp_path("g.node"), &g, NULL, &err), NOF_EGEOM);
    assert_non_null(strstr(err.msg, "region id 2 is not in"));
    assert_null(g);
    nof_mesh_free(m);
}

static void write_text(const char *name, const char *text)
{
    FILE *f = fopen(tmp_path(name), "w");
    fputs(text, f);
    fclose(f);
}

static void expect_mesh_error(const char *name, int code, const char *msg)
{
    nof_mesh *m = NULL;
    nof_error err = {0};
    int rc = nof_read_mesh(tmp_path(name), &m, &err);
    if (rc != code || !strstr(err.msg, msg))
        fail_msg("%s: got %d '%s', want %d '...%s'", name, rc, err.msg, code, msg);
    assert_null(m);
}

static void test_bad_meshes(void **state)
{
    (void)state;
    write_text("bin.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n");
    expect_mesh_error("bin.msh", NOF_EUNSUP, "bin.msh:2: binary .msh is not supported");
    write_text("v4.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n");
    expect_mesh_error("v4.msh", NOF_EUNSUP, "msh version 4: only 2.x and 4.1");
    write_text("node.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n"
                           "3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 1 1 1 2 4\n$EndElements\n");
    expect_mesh_error("node.msh", NOF_EPARSE, "element 1 uses unknown node 4");
    write_text("flat.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n"
                           "3 2 0 0\n$EndNodes\n$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n");
    expect_mesh_error("flat.msh", NOF_EGEOM, "element 1 is degenerate (zero area)");
    write_text("trunc.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n");
    expect_mesh_error("trunc.msh", NOF_EPARSE, "trunc.msh:6: unexpected end of file");
    write_text("b.vtu", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece>"
                        "<Points><DataArray type=\"Float64\" format=\"binary\">AAAA"
                        "</DataArray></Points></Piece></UnstructuredGrid></VTKFile>\n");
    expect_mesh_error("b.vtu", NOF_EUNSUP, "only format=\"ascii\" is supported");
    write_text("x.stl", "solid\n");
    expect_mesh_error("x.stl", NOF_EUNSUP, "unknown mesh format");
    write_text("lonely.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
    expect_mesh_error("lonely.node", NOF_EIO, "lonely.ele: missing");
}

/* A Gmsh file as Gmsh itself writes it (4.1, nodes on several entities, a point
 * element, physical names) reads with physical tags as region ids and markers. */
static void test_msh41_foreign(void **state)
{
    (void)state;
    write_text("g.msh",
               "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n1 5 \"edge\"\n"
               "2 3 \"plate\"\n$EndPhysicalNames\n$Entities\n1 1 1 0\n"
               "1 0 0 0 0\n7 0 0 0 1 0 0 1 5 2 1 -2\n9 0 0 0 1 1 0 1 3 1 7\n$EndEntities\n"
               "$Nodes\n2 4 1 40\n1 7 0 2\n10\n20\n0 0 0\n1 0 0\n2 9 0 2\n30\n40\n1 1 0\n0 1 0\n"
               "$EndNodes\n$Elements\n3 4 1 4\n0 1 15 1\n1 10\n1 7 1 1\n2 10 20\n"
               "2 9 2 2\n3 10 20 30\n4 10 30 40\n$EndElements\n");
    nof_mesh *m = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_mesh(tmp_path("g.msh"), &m, &err), 0);
    assert_int_equal(m->dim, 2);
    assert_int_equal(m->np, 4);
    assert_int_equal(m->ne, 2);
    assert_int_equal(m->nb, 1);
    assert_int_equal(m->bmarker[0], 5);
    assert_int_equal(m->eregion[0], 3);
    assert_string_equal(nof_mesh_region(m, 3)->name, "plate");
    assert_string_equal(nof_mesh_boundary(m, 5)->name, "edge");
    assert_oriented(m);
    nof_mesh_free(m);
}

/* Independent brute force on small integer coordinates (exact in int64): do two segments
 * with distinct endpoints intersect anywhere but in a shared endpoint? */
static long long cross(const long long *a, const long long *b, const long long *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static int on_segment(const long long *a, const long long *b, const long long *c)
{
    return cross(a, b, c) == 0 && c[0] >= (a[0] < b[0] ? a[0] : b[0]) &&
           c[0] <= (a[0] < b[0] ? b[0] : a[0]) && c[1] >= (a[1] < b[1] ? a[1] : b[1]) &&
           c[1] <= (a[1] < b[1] ? b[1] : a[1]);
}

static int brute_bad_pair(const long long (*p)[2], const int *s, const int *t)
{
    int shared = -1;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++)
            if (s[i] == t[k])
                shared = s[i];
    const long long *a = p[s[0]], *b = p[s[1]], *c = p[t[0]], *d = p[t[1]];
    if (shared >= 0) { /* only collinear overlap is bad: the other ends on the same side */
        const long long *o = p[shared], *q = p[s[0] == shared ? s[1] : s[0]],
                        *r = p[t[0] == shared ? t[1] : t[0]];
        return cross(o, q, r) == 0 &&
               (q[0] - o[0]) * (r[0] - o[0]) + (q[1] - o[1]) * (r[1] - o[1]) > 0;
    }
    long long d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return 1;
    return on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b);
}

/* The sweep finds exactly the inputs that have a crossing, overlap or vertex on a
 * segment interior, on random segments of a small grid (many collinear cases). */
static void test_random_intersections(void **state)
{
    (void)state;
    unsigned seed = 12345;
    int rounds = getenv("NOF_TEST_QUICK") ? 300 : 3000, found = 0;
    for (int round = 0; round < rounds; round++) {
        int np = 8, ns = 2 + round % 6;
        long long p[8][2];
        nof_mesh *m = nof_mesh_new(2);
        for (int i = 0; i < np; i++) {
            double x[2];
            do {
                seed = seed * 1103515245u + 12345u;
                p[i][0] = (seed >> 16) % 5;
                seed = seed * 1103515245u + 12345u;
                p[i][1] = (seed >> 16) % 5;
                int dup = 0;
                for (int k = 0; k < i; k++)
                    dup |= p[k][0] == p[i][0] && p[k][1] == p[i][1];
                if (!dup)
                    break;
            } while (1);
            x[0] = (double)p[i][0];
            x[1] = (double)p[i][1];
            nof_mesh_add_point(m, x, 0, NOF_NONE, 0, NULL);
        }
        int seg[8][2], n = 0;
        while (n < ns) {
            seed = seed * 1103515245u + 12345u;
            int a = (int)((seed >> 16) % (unsigned)np);
            seed = seed * 1103515245u + 12345u;
            int b = (int)((seed >> 16) % (unsigned)np);
            int rep = a == b;
            for (int k = 0; k < n; k++)
                rep |= (seg[k][0] == a && seg[k][1] == b) || (seg[k][0] == b && seg[k][1] == a);
            if (rep)
                continue;
            seg[n][0] = a, seg[n][1] = b;
            nof_idx v[2] = {a, b};
            nof_mesh_add_boundary(m, v, 1, NOF_NONE, NOF_NONE, 0, NULL);
            n++;
        }
        int bad = 0;
        for (int i = 0; i < n; i++)
            for (int k = i + 1; k < n; k++)
                bad |= brute_bad_pair((const long long(*)[2])p, seg[i], seg[k]);
        int lines[8] = {1, 2, 3, 4, 5, 6, 7, 8};
        nof_error err = {0};
        io_validate_pslg(m, "r", lines, lines, &err);
        int reported = strstr(err.msg, "crosses") || strstr(err.msg, "overlaps") ||
                       strstr(err.msg, "lies on the interior");
        if (bad != reported)
            fail_msg("round %d: brute force %d, validator '%s'", round, bad, err.msg);
        found += bad;
        nof_mesh_free(m);
    }
    assert_true(found > rounds / 10 && found < rounds); /* both outcomes were exercised */
}

/* Closedness = no bridge: random subgraphs of unit grid edges (planar, no crossings)
 * against a brute force that removes each edge and asks whether its ends stay connected. */
static int connected_without(int nv, int ne, const int (*e)[2], int skip, int from, int to)
{
    int seen[64] = {0}, stack[64], sp = 0;
    stack[sp++] = from;
    seen[from] = 1;
    while (sp) {
        int v = stack[--sp];
        if (v == to)
            return 1;
        for (int k = 0; k < ne; k++) {
            if (k == skip || (e[k][0] != v && e[k][1] != v))
                continue;
            int w = e[k][0] == v ? e[k][1] : e[k][0];
            if (!seen[w])
                seen[w] = 1, stack[sp++] = w;
        }
    }
    (void)nv;
    return 0;
}

static void test_random_closedness(void **state)
{
    (void)state;
    unsigned seed = 99;
    int rounds = getenv("NOF_TEST_QUICK") ? 300 : 3000, closed = 0, open = 0;
    for (int round = 0; round < rounds; round++) {
        /* 4x4 grid points, the 24 unit edges each dropped with probability 1/3 or 1/8 */
        int e[24][2], ne = 0;
        for (int y = 0; y < 4; y++)
            for (int x = 0; x < 4; x++)
                for (int dir = 0; dir < 2; dir++) {
                    int x2 = x + (dir == 0), y2 = y + (dir == 1);
                    if (x2 > 3 || y2 > 3)
                        continue;
                    seed = seed * 1103515245u + 12345u;
                    if ((seed >> 16) % (round % 2 ? 3u : 8u) == 0)
                        continue;
                    e[ne][0] = 4 * y + x, e[ne][1] = 4 * y2 + x2;
                    ne++;
                }
        if (ne == 0)
            continue;
        nof_mesh *m = nof_mesh_new(2);
        for (int i = 0; i < 16; i++) {
            double x[2] = {i % 4, i / 4};
            nof_mesh_add_point(m, x, 0, NOF_NONE, 0, NULL);
        }
        for (int k = 0; k < ne; k++) {
            nof_idx v[2] = {e[k][0], e[k][1]};
            nof_mesh_add_boundary(m, v, 1, NOF_NONE, NOF_NONE, 0, NULL);
        }
        int bridge = 0;
        for (int k = 0; k < ne; k++)
            bridge |= !connected_without(16, ne, (const int(*)[2])e, k, e[k][0], e[k][1]);
        int lines[24];
        for (int k = 0; k < 24; k++)
            lines[k] = k + 1;
        nof_error err = {0};
        int rc = io_validate_pslg(m, "g", lines, lines, &err);
        int reported = rc != 0 && (strstr(err.msg, "dangling") || strstr(err.msg, "separates"));
        if (bridge != reported || (rc != 0 && !reported))
            fail_msg("round %d: bridge %d, validator %d '%s'", round, bridge, rc, err.msg);
        closed += !bridge;
        open += bridge;
        nof_mesh_free(m);
    }
    assert_true(closed > rounds / 50 && open > rounds / 50); /* both outcomes exercised */
}

/* ---- helpers for tests/io/meshio.sh ---- */

static int write_samples(const char *dir)
{
    nof_mesh *m2 = mesh2d(1), *m3 = mesh3d();
    static const struct {
        const char *name;
        int32_t fmt;
        int keep, three;
    } out[] = {{"s2.msh", NOF_FMT_MSH41, 0, 0},    {"s2q.msh", NOF_FMT_MSH41, 1, 0},
               {"s2_22.msh", NOF_FMT_MSH22, 0, 0}, {"s2.vtu", NOF_FMT_VTU, 0, 0},
               {"s2q.vtu", NOF_FMT_VTU, 1, 0},     {"s3.msh", NOF_FMT_MSH41, 0, 1},
               {"s3_22.msh", NOF_FMT_MSH22, 0, 1}, {"s3.vtu", NOF_FMT_VTU, 0, 1},
               {"s3p.vtu", NOF_FMT_VTU, 1, 1}};
    int rc = 0;
    for (size_t i = 0; i < sizeof out / sizeof out[0] && rc == 0; i++) {
        char p[600];
        snprintf(p, sizeof p, "%s/%s", dir, out[i].name);
        nof_write_options o;
        nof_write_options_init(&o);
        o.format = out[i].fmt;
        o.keep_quads = out[i].keep;
        nof_error err = {0};
        rc = nof_write_mesh(out[i].three ? m3 : m2, p, &o, &err);
        if (rc)
            fprintf(stderr, "%s\n", err.msg);
    }
    nof_mesh_free(m2);
    nof_mesh_free(m3);
    return rc ? 1 : 0;
}

static int read_summary(const char *path)
{
    nof_mesh *m = NULL;
    nof_error err = {0};
    if (nof_read_mesh(path, &m, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    double measure = 0;
    for (nof_idx t = 0; t < m->ne; t++)
        measure += nof_mesh_element_measure(m, t);
    printf("%d %d %d %d %d %d %d %.12g\n", m->dim, (int)m->np, (int)m->ne, (int)m->nb,
           (int)m->ncell, (int)m->nregions, (int)m->nboundaries, measure);
    nof_mesh_free(m);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--samples") == 0)
        return write_samples(argv[2]);
    if (argc == 3 && strcmp(argv[1], "--read") == 0)
        return read_summary(argv[2]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shared_geometries),
        cmocka_unit_test(test_bad_catalogue),
        cmocka_unit_test(test_earcut),
        cmocka_unit_test(test_random_intersections),
        cmocka_unit_test(test_earcut_random),
        cmocka_unit_test(test_random_closedness),
        cmocka_unit_test(test_roundtrip_2d),
        cmocka_unit_test(test_roundtrip_3d),
        cmocka_unit_test(test_msh22_exact),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_atomic),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_formats),
        cmocka_unit_test(test_vtu_content),
        cmocka_unit_test(test_svg),
        cmocka_unit_test(test_general_facets),
        cmocka_unit_test(test_facet_intersections),
        cmocka_unit_test(test_node_geometry),
        cmocka_unit_test(test_bad_meshes),
        cmocka_unit_test(test_msh41_foreign),
    };
    return cmocka_run_group_tests(tests, setup_tmp, teardown_tmp);
}
