/* TetGen facets: reading, triangulation in their plane (exact ear cutting, or the
 * constrained Delaunay kernel for general facets), and the PLC's surface checks. */
#include "io/io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

void nof_plc_facets_free(nof_plc_facets *f)
{
    if (!f)
        return;
    free(f->facet_poly);
    free(f->poly_off);
    free(f->poly_verts);
    free(f->marker);
    free(f->hole_off);
    free(f->hole_xyz);
    free(f->tri_off);
    free(f);
}

/* Is the projected polygon simple?  The PSLG checks (exact) on its n edges, plus equal
 * projected positions.  NOF_EGEOM when not. */
static int check_simple(const double *pts, int n)
{
    for (int i = 0; i < n; i++)
        for (int k = i + 1; k < n && n <= 64; k++)
            if (pts[2 * i] == pts[2 * k] && pts[2 * i + 1] == pts[2 * k + 1])
                return NOF_EGEOM;
    nof_mesh *m = nof_mesh_new(2);
    int *lines = calloc((size_t)n, sizeof *lines);
    int rc = (!m || !lines || nof_mesh_reserve(m, n, n, 0, 0, 0)) ? NOF_ENOMEM : 0;
    for (int i = 0; i < n && rc == 0; i++)
        nof_mesh_add_point(m, pts + 2 * i, 0, NOF_NONE, 0, NULL);
    for (int i = 0; i < n && rc == 0; i++) {
        nof_idx e[2] = {i, (i + 1) % n};
        nof_mesh_add_boundary(m, e, 0, NOF_NONE, NOF_NONE, 0, NULL);
    }
    if (rc == 0 && n > 64) { /* sorted duplicate test for long polygons */
        int *lineno = calloc((size_t)n, sizeof *lineno);
        nof_error e = {0};
        rc = !lineno ? NOF_ENOMEM : io_check_duplicates("", m, 0, lineno, &e);
        if (rc && rc != NOF_ENOMEM)
            rc = NOF_EGEOM;
        free(lineno);
    }
    if (rc == 0) {
        nof_error e = {0};
        rc = io_validate_pslg(m, "", lines, lines, &e);
        if (rc == NOF_ENOMEM || e.code == NOF_ENOMEM)
            rc = NOF_ENOMEM;
        else if (rc)
            rc = NOF_EGEOM;
    }
    free(lines);
    nof_mesh_free(m);
    return rc;
}

/* Projection of a facet: along the dominant axis of the Newell normal of polygon v[0..n-1]
 * (the planarity of the file, 1e-12 of its diameter, keeps it simple in projection). */
static int facet_axis(const nof_mesh *m, const nof_idx *v, int n)
{
    double nrm[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        const double *a = m->xyz + 3 * (size_t)v[i], *b = m->xyz + 3 * (size_t)v[(i + 1) % n];
        nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
        nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
        nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    int ax = 0;
    for (int k = 1; k < 3; k++)
        if (fabs(nrm[k]) > fabs(nrm[ax]))
            ax = k;
    return ax;
}

static void project(const double *x, int ax, double *out)
{
    out[0] = x[(ax + 1) % 3];
    out[1] = x[(ax + 2) % 3];
}

/* One facet as read: polygons (CSR) and hole points. */
typedef struct facet_in {
    int npoly, nholes;
    nof_idx *poly_off; /* npoly + 1 */
    nof_idx *verts;
    double *holes; /* 3 * nholes */
    int cap_poly, cap_verts, cap_holes;
} facet_in;

/* The triangles of a facet, appended to tri (3 mesh vertex ids each). */
typedef struct tri_out {
    nof_idx *v;
    int n, cap;
} tri_out;

static int tri_push(tri_out *t, nof_idx a, nof_idx b, nof_idx c)
{
    if (t->n == t->cap) {
        int cap = t->cap ? 2 * t->cap : 64;
        nof_idx *v = nof_xrealloc_array(t->v, (size_t)cap * 3, sizeof *v);
        if (!v)
            return NOF_ENOMEM;
        t->v = v;
        t->cap = cap;
    }
    t->v[3 * t->n] = a, t->v[3 * t->n + 1] = b, t->v[3 * t->n + 2] = c;
    t->n++;
    return 0;
}

/* A facet of one simple polygon: exact ear cutting (io_earcut). */
static int facet_earcut(const nof_mesh *m, const nof_idx *v, int n, tri_out *out)
{
    int ax = facet_axis(m, v, n);
    double *pts = nof_xrealloc_array(NULL, (size_t)n * 2, sizeof *pts);
    int *tri = nof_xrealloc_array(NULL, (size_t)(n - 2) * 3, sizeof *tri);
    int rc = (!pts || !tri) ? NOF_ENOMEM : 0;
    for (int i = 0; i < n && rc == 0; i++)
        project(m->xyz + 3 * (size_t)v[i], ax, pts + 2 * i);
    if (rc == 0)
        rc = check_simple(pts, n);
    if (rc == 0)
        rc = io_earcut(pts, n, tri);
    for (int t = 0; t < n - 2 && rc == 0; t++)
        rc = tri_push(out, v[tri[3 * t]], v[tri[3 * t + 1]], v[tri[3 * t + 2]]);
    free(pts);
    free(tri);
    return rc;
}

static int idx_cmp(const void *x, const void *y)
{
    nof_idx a = *(const nof_idx *)x, b = *(const nof_idx *)y;
    return (a > b) - (a < b);
}

/* A general TetGen facet (several polygons, segments, points, facet holes): constrained
 * Delaunay triangulation of its vertices in its plane with every polygon edge as a
 * constraint, minus what is outside the polygons or reachable from a hole point. */
static int facet_cdt(const nof_mesh *m, const facet_in *fi, tri_out *out, char *why,
                     size_t why_size)
{
    int first = -1;
    for (int p = 0; p < fi->npoly && first < 0; p++)
        if (fi->poly_off[p + 1] - fi->poly_off[p] >= 3)
            first = p;
    if (first < 0) {
        snprintf(why, why_size, "no polygon with 3 or more vertices");
        return NOF_EGEOM;
    }
    const nof_idx *fv = fi->verts + fi->poly_off[first];
    int fn = (int)(fi->poly_off[first + 1] - fi->poly_off[first]);
    int ax = facet_axis(m, fv, fn);
    size_t nall = (size_t)fi->poly_off[fi->npoly];
    nof_idx *uv = nof_xrealloc_array(NULL, nall, sizeof *uv);
    double *pts = nof_xrealloc_array(NULL, nall * 2 + 2 * (size_t)fi->nholes + 2, sizeof *pts);
    nof_idx *of = nof_xrealloc_array(NULL, nall, sizeof *of);
    int32_t *labels = nof_xrealloc_array(NULL, (size_t)fi->nholes + 1, sizeof *labels);
    nof_dt2 *dt = dt2_create();
    int rc = (!uv || !pts || !of || !labels || !dt) ? NOF_ENOMEM : 0;
    size_t nu = 0;
    if (rc == 0) {
        memcpy(uv, fi->verts, nall * sizeof *uv);
        qsort(uv, nall, sizeof *uv, idx_cmp);
        for (size_t i = 0; i < nall; i++)
            if (nu == 0 || uv[nu - 1] != uv[i])
                uv[nu++] = uv[i];
        for (size_t i = 0; i < nu; i++)
            project(m->xyz + 3 * (size_t)uv[i], ax, pts + 2 * i);
        rc = dt2_insert_points(dt, pts, (nof_idx)nu, of);
        for (size_t i = 0; i < nu && rc == 0; i++)
            if (of[i] != (nof_idx)i) {
                snprintf(why, why_size, "vertices %d and %d coincide in the facet's plane",
                         (int)uv[of[i]] + 1, (int)uv[i] + 1);
                rc = NOF_EGEOM;
            }
        if (rc && rc != NOF_ENOMEM && !why[0])
            snprintf(why, why_size, "%s", dt2_error(dt));
    }
    for (int p = 0; p < fi->npoly && rc == 0; p++) {
        nof_idx o = fi->poly_off[p], n = fi->poly_off[p + 1] - o;
        nof_idx nseg = n >= 3 ? n : n - 1;
        for (nof_idx i = 0; i < nseg && rc == 0; i++) {
            nof_idx key[2] = {fi->verts[o + i], fi->verts[o + (i + 1) % n]}, la, lb;
            la = (nof_idx)((nof_idx *)bsearch(&key[0], uv, nu, sizeof *uv, idx_cmp) - uv);
            lb = (nof_idx)((nof_idx *)bsearch(&key[1], uv, nu, sizeof *uv, idx_cmp) - uv);
            rc = dt2_insert_segment(dt, la, lb, p);
            if (rc && rc != NOF_ENOMEM)
                snprintf(why, why_size, "%s", dt2_error(dt));
        }
    }
    if (rc == 0 && dt2_nvertices(dt) != (nof_idx)nu) {
        snprintf(why, why_size, "polygon edges cross");
        rc = NOF_EGEOM;
    }
    if (rc == 0) {
        for (int h = 0; h < fi->nholes; h++) {
            project(fi->holes + 3 * h, ax, pts + 2 * h);
            labels[h] = NOF_NONE;
        }
        rc = dt2_label_regions(dt, 1, pts, labels, fi->nholes, 1, NULL);
        if (rc && rc != NOF_ENOMEM)
            snprintf(why, why_size, "%s", dt2_error(dt));
    }
    if (rc == 0) {
        /* keep the orientation of the first polygon (the kernel's are counter-clockwise) */
        double pa[2], pb[2], pc[2];
        int lo = 0;
        for (int i = 1; i < fn; i++) {
            project(m->xyz + 3 * (size_t)fv[i], ax, pa);
            project(m->xyz + 3 * (size_t)fv[lo], ax, pb);
            if (pa[0] < pb[0] || (pa[0] == pb[0] && pa[1] < pb[1]))
                lo = i;
        }
        project(m->xyz + 3 * (size_t)fv[(lo + fn - 1) % fn], ax, pa);
        project(m->xyz + 3 * (size_t)fv[lo], ax, pb);
        project(m->xyz + 3 * (size_t)fv[(lo + 1) % fn], ax, pc);
        int ccw = nof_orient2d(pa, pb, pc) > 0;
        int before = out->n;
        for (nof_idx t = 0; t < dt2_ntriangles(dt) && rc == 0; t++) {
            if (dt2_is_infinite(dt, t) || dt2_tri_label(dt, t) != 1)
                continue;
            nof_idx a = uv[dt2_tri_vertex(dt, t, 0)], b = uv[dt2_tri_vertex(dt, t, 1)],
                    c = uv[dt2_tri_vertex(dt, t, 2)];
            rc = ccw ? tri_push(out, a, b, c) : tri_push(out, a, c, b);
        }
        if (rc == 0 && out->n == before) {
            snprintf(why, why_size, "the facet is empty");
            rc = NOF_EGEOM;
        }
    }
    if (dt)
        dt2_destroy(dt);
    free(uv);
    free(pts);
    free(of);
    free(labels);
    return rc;
}

static int grow_idx(nof_idx **p, size_t want)
{
    nof_idx *q = nof_xrealloc_array(*p, want, sizeof *q);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    return 0;
}

/* Triangulates a facet, appends its triangles to m and the facet to pf. */
static int add_facet(io_lines *L, nof_mesh *m, nof_plc_facets *pf, const facet_in *fi,
                     int32_t marker, long fid, io_geom_lines *gl, int line, nof_error *err)
{
    tri_out t = {NULL, 0, 0};
    char why[300] = "";
    int rc;
    if (fi->npoly == 1 && fi->nholes == 0)
        rc = facet_earcut(m, fi->verts, (int)fi->poly_off[1], &t);
    else
        rc = facet_cdt(m, fi, &t, why, sizeof why);
    if (rc == NOF_ENOMEM) {
        free(t.v);
        return io_oom(L->path, err);
    }
    if (rc) {
        free(t.v);
        if (fi->npoly == 1 && fi->nholes == 0)
            return nof_error_set(err, NOF_EGEOM, "%s:%d: facet %ld: the polygon is not simple",
                                 L->path, line, fid);
        return nof_error_set(err, NOF_EGEOM, "%s:%d: facet %ld: %s", L->path, line, fid, why);
    }
    for (int k = 0; k < t.n && rc == 0; k++)
        if (nof_mesh_add_boundary(m, t.v + 3 * k, marker, NOF_NONE, NOF_NONE,
                                  NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL) ||
            io_push_line(&gl->ent, &gl->nent_cap, m->nb - 1, line))
            rc = NOF_ENOMEM;
        else
            m->bfacet[m->nb - 1] = pf->nfacets; /* the facet polygon it triangulates */
    free(t.v);
    int32_t f = pf->nfacets;
    size_t np = (size_t)pf->facet_poly[f], nv = (size_t)pf->poly_off[np],
           nh = (size_t)pf->hole_off[f];
    if (rc == 0 &&
        (grow_idx(&pf->facet_poly, (size_t)f + 2) || grow_idx(&pf->tri_off, (size_t)f + 2) ||
         grow_idx(&pf->hole_off, (size_t)f + 2) ||
         grow_idx(&pf->poly_off, np + (size_t)fi->npoly + 1) ||
         grow_idx(&pf->poly_verts, nv + (size_t)fi->poly_off[fi->npoly])))
        rc = NOF_ENOMEM;
    int32_t *mk = rc ? NULL : nof_xrealloc_array(pf->marker, (size_t)f + 1, sizeof *mk);
    double *hx =
        mk ? nof_xrealloc_array(pf->hole_xyz, 3 * (nh + (size_t)fi->nholes) + 3, sizeof *hx) : NULL;
    if (mk)
        pf->marker = mk;
    if (!hx)
        return io_oom(L->path, err);
    pf->hole_xyz = hx;
    for (int p = 0; p < fi->npoly; p++)
        pf->poly_off[np + (size_t)p + 1] = (nof_idx)nv + fi->poly_off[p + 1];
    memcpy(pf->poly_verts + nv, fi->verts, sizeof *fi->verts * (size_t)fi->poly_off[fi->npoly]);
    if (fi->nholes)
        memcpy(hx + 3 * nh, fi->holes, sizeof *hx * 3 * (size_t)fi->nholes);
    pf->facet_poly[f + 1] = (nof_idx)np + fi->npoly;
    pf->hole_off[f + 1] = (nof_idx)nh + fi->nholes;
    pf->tri_off[f + 1] = m->nb;
    mk[f] = marker;
    pf->nfacets = f + 1;
    for (nof_idx i = 0; i < fi->poly_off[fi->npoly]; i++)
        m->pflags[fi->verts[i]] |= NOF_PF_BOUNDARY;
    return 0;
}

/* TetGen .poly facets section; the header line is current.  A facet line is
 * "npolygons [nholes [marker]]", then one line "n v1 .. vn" per polygon (n = 1: a point,
 * 2: a segment inside the facet) and one line "k x y z" per facet hole. */
int io_read_facets(io_lines *L, nof_mesh *m, long base, nof_plc_facets *pf, io_geom_lines *gl,
                   nof_error *err)
{
    long n, nmark = 0;
    int rc;
    if ((rc = io_int(L, &n, "number of facets", err)))
        return rc;
    if (io_has_token(L) && (rc = io_int(L, &nmark, "number of facet markers", err)))
        return rc;
    if ((rc = io_end_of_line(L, err)))
        return rc;
    if (n < 0 || nmark < 0 || nmark > 1)
        return io_fail(L, err, NOF_EPARSE, "bad facet header");
    facet_in fi;
    memset(&fi, 0, sizeof fi);
    for (long j = 0; j < n && rc == 0; j++) {
        long npoly, nholes = 0, marker = 0;
        if ((rc = io_need_line(L, "a facet line", err)) ||
            (rc = io_int(L, &npoly, "number of polygons", err)))
            break;
        if (io_has_token(L) && (rc = io_int(L, &nholes, "number of facet holes", err)))
            break;
        if (nmark && io_has_token(L) && (rc = io_int(L, &marker, "facet marker", err)))
            break;
        if ((rc = io_end_of_line(L, err)))
            break;
        int line = L->lineno;
        /* every polygon and hole takes a line of its own: far fewer than 2^24 in any file
         * this reader can hold, and the capacities below stay int */
        if (npoly < 1 || nholes < 0 || npoly > (1L << 24) || nholes > (1L << 24)) {
            rc = io_fail(L, err, NOF_EPARSE, "facet %ld: bad polygon or hole count", base + j);
            break;
        }
        if (npoly + 1 > fi.cap_poly) {
            if (grow_idx(&fi.poly_off, (size_t)npoly + 1)) {
                rc = io_oom(L->path, err);
                break;
            }
            fi.cap_poly = (int)npoly + 1;
        }
        fi.npoly = (int)npoly;
        fi.poly_off[0] = 0;
        for (long p = 0; p < npoly && rc == 0; p++) {
            long nv;
            if ((rc = io_need_line(L, "a polygon line", err)) ||
                (rc = io_int(L, &nv, "number of polygon vertices", err)))
                break;
            if (nv < 1 || (npoly == 1 && nholes == 0 && nv < 3)) {
                rc = io_fail(L, err, NOF_EGEOM, "facet %ld: a polygon needs at least 3 vertices",
                             base + j);
                break;
            }
            nof_idx at = fi.poly_off[p];
            if (at + nv > fi.cap_verts) {
                if (grow_idx(&fi.verts, (size_t)(at + nv) * 2)) {
                    rc = io_oom(L->path, err);
                    break;
                }
                fi.cap_verts = (int)(at + nv) * 2;
            }
            for (long i = 0; i < nv && rc == 0; i++)
                rc = io_vertex_ref(L, m, base, &fi.verts[at + i], "vertex", err);
            if (rc || (rc = io_end_of_line(L, err)))
                break;
            for (long i = 0; i < nv && rc == 0; i++)
                for (long k = i + 1; k < nv && rc == 0; k++)
                    if (fi.verts[at + i] == fi.verts[at + k])
                        rc = io_fail(L, err, NOF_EGEOM, "facet %ld: vertex %ld appears twice",
                                     base + j, (long)fi.verts[at + i] + base);
            fi.poly_off[p + 1] = at + (nof_idx)nv;
        }
        if (rc)
            break;
        if (nholes > fi.cap_holes) {
            double *h = nof_xrealloc_array(fi.holes, (size_t)nholes * 3, sizeof *h);
            if (!h) {
                rc = io_oom(L->path, err);
                break;
            }
            fi.holes = h;
            fi.cap_holes = (int)nholes;
        }
        fi.nholes = (int)nholes;
        for (long h = 0; h < nholes && rc == 0; h++) {
            long id;
            if ((rc = io_need_line(L, "a facet hole line", err)) ||
                (rc = io_int(L, &id, "facet hole index", err)))
                break;
            for (int k = 0; k < 3 && rc == 0; k++)
                rc = io_real(L, &fi.holes[3 * h + k], "facet hole coordinate", err);
            if (rc == 0)
                rc = io_end_of_line(L, err);
        }
        if (rc == 0)
            rc = add_facet(L, m, pf, &fi, (int32_t)marker, base + j, gl, line, err);
    }
    free(fi.poly_off);
    free(fi.verts);
    free(fi.holes);
    return rc;
}

typedef struct edge_use {
    nof_idx a, b; /* a < b */
    int32_t facet;
} edge_use;

static int edge_cmp(const void *x, const void *y)
{
    const edge_use *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return (p->facet > q->facet) - (p->facet < q->facet);
}

/* A closed surface uses every edge of its triangles twice or more: an edge of only one
 * boundary triangle is a hole in the surface (or a T-junction). */
static int check_closed(const char *path, const nof_mesh *m, const nof_plc_facets *pf, long base,
                        const io_geom_lines *gl, nof_error *err)
{
    size_t ne = 3 * (size_t)m->nb;
    edge_use *e = nof_xrealloc_array(NULL, ne, sizeof *e);
    if (!e)
        return io_oom(path, err);
    size_t k = 0;
    for (int32_t f = 0; f < pf->nfacets; f++)
        for (nof_idx t = pf->tri_off[f]; t < pf->tri_off[f + 1]; t++)
            for (int i = 0; i < 3; i++) {
                nof_idx a = m->bverts[3 * (size_t)t + i],
                        b = m->bverts[3 * (size_t)t + (i + 1) % 3];
                e[k++] = (edge_use){a < b ? a : b, a < b ? b : a, f};
            }
    qsort(e, k, sizeof *e, edge_cmp);
    int rc = 0;
    for (size_t i = 0; i < k && rc == 0;) {
        size_t j = i + 1;
        while (j < k && e[j].a == e[i].a && e[j].b == e[i].b)
            j++;
        if (j - i == 1)
            rc = nof_error_set(err, NOF_EGEOM,
                               "%s:%d: edge %ld-%ld of facet %ld belongs to no other facet "
                               "(the surface is not closed)",
                               path, gl->ent[pf->tri_off[e[i].facet]], (long)e[i].a + base,
                               (long)e[i].b + base, (long)e[i].facet + base);
        i = j;
    }
    free(e);
    return rc;
}

typedef struct facet_key {
    const nof_idx *v; /* sorted vertex ids */
    nof_idx n;
    int32_t f;
} facet_key;

static int facet_key_cmp(const void *x, const void *y)
{
    const facet_key *p = x, *q = y;
    if (p->n != q->n)
        return p->n < q->n ? -1 : 1;
    for (nof_idx i = 0; i < p->n; i++)
        if (p->v[i] != q->v[i])
            return p->v[i] < q->v[i] ? -1 : 1;
    return (p->f > q->f) - (p->f < q->f);
}

/* The same polygon given twice (in any order or orientation). */
static int check_repeats(const char *path, const nof_plc_facets *pf, long base,
                         const io_geom_lines *gl, nof_error *err)
{
    size_t nv = (size_t)pf->poly_off[pf->facet_poly[pf->nfacets]];
    nof_idx *v = nof_xrealloc_array(NULL, nv, sizeof *v);
    facet_key *k = nof_xrealloc_array(NULL, (size_t)pf->nfacets, sizeof *k);
    int rc = 0;
    if (!v || !k) {
        free(v);
        free(k);
        return io_oom(path, err);
    }
    if (nv)
        memcpy(v, pf->poly_verts, nv * sizeof *v);
    for (int32_t f = 0; f < pf->nfacets; f++) {
        nof_idx o = pf->poly_off[pf->facet_poly[f]], n = pf->poly_off[pf->facet_poly[f + 1]] - o;
        qsort(v + o, (size_t)n, sizeof *v, idx_cmp);
        k[f] = (facet_key){v + o, n, f};
    }
    qsort(k, (size_t)pf->nfacets, sizeof *k, facet_key_cmp);
    for (int32_t i = 1; i < pf->nfacets && rc == 0; i++)
        if (k[i].n == k[i - 1].n && memcmp(k[i].v, k[i - 1].v, sizeof *v * (size_t)k[i].n) == 0)
            rc = nof_error_set(err, NOF_EGEOM, "%s:%d: facet %ld repeats facet %ld", path,
                               gl->ent[pf->tri_off[k[i].f]], (long)k[i].f + base,
                               (long)k[i - 1].f + base);
    free(v);
    free(k);
    return rc;
}

/* ---- facets that meet other than in shared edges and vertices (exact) ---- */

static int sgn(double x)
{
    return (x > 0) - (x < 0);
}

/* A coordinate plane on which triangle t0 t1 t2 projects to a proper triangle: coplanar
 * points keep their incidences there. */
static int proper_axis(const double *t0, const double *t1, const double *t2)
{
    for (int ax = 2; ax >= 0; ax--) {
        double a[2], b[2], c[2];
        project(t0, ax, a);
        project(t1, ax, b);
        project(t2, ax, c);
        if (nof_orient2d(a, b, c) != 0)
            return ax;
    }
    return -1;
}

/* closed 2D segments ab and cd meet? */
static int segs_meet_2d(const double *a, const double *b, const double *c, const double *d)
{
    int d1 = sgn(nof_orient2d(a, b, c)), d2 = sgn(nof_orient2d(a, b, d));
    int d3 = sgn(nof_orient2d(c, d, a)), d4 = sgn(nof_orient2d(c, d, b));
    if (d1 == 0 && d2 == 0) { /* collinear: overlapping ranges on an axis where they vary */
        int k = (a[0] != b[0] || c[0] != d[0]) ? 0 : 1;
        double lo1 = fmin(a[k], b[k]), hi1 = fmax(a[k], b[k]);
        double lo2 = fmin(c[k], d[k]), hi2 = fmax(c[k], d[k]);
        return lo1 <= hi2 && lo2 <= hi1;
    }
    return d1 * d2 <= 0 && d3 * d4 <= 0;
}

static int in_closed_tri_2d(const double *a, const double *b, const double *c, const double *x)
{
    int s = sgn(nof_orient2d(a, b, c));
    return s * sgn(nof_orient2d(a, b, x)) >= 0 && s * sgn(nof_orient2d(b, c, x)) >= 0 &&
           s * sgn(nof_orient2d(c, a, x)) >= 0;
}

/* closed segment q0 q1 meets closed triangle t0 t1 t2 (non-degenerate)? */
static int seg_meets_tri(const double *q0, const double *q1, const double *t0, const double *t1,
                         const double *t2)
{
    int o0 = sgn(nof_orient3d(t0, t1, t2, q0)), o1 = sgn(nof_orient3d(t0, t1, t2, q1));
    if (o0 * o1 > 0)
        return 0;
    if (o0 == 0 && o1 == 0) {
        int ax = proper_axis(t0, t1, t2);
        double a[2], b[2], c[2], p[2], q[2];
        project(t0, ax, a);
        project(t1, ax, b);
        project(t2, ax, c);
        project(q0, ax, p);
        project(q1, ax, q);
        return in_closed_tri_2d(a, b, c, p) || in_closed_tri_2d(a, b, c, q) ||
               segs_meet_2d(p, q, a, b) || segs_meet_2d(p, q, b, c) || segs_meet_2d(p, q, c, a);
    }
    /* the segment meets the plane in one point: inside the closed triangle? */
    int s0 = sgn(nof_orient3d(q0, q1, t0, t1)), s1 = sgn(nof_orient3d(q0, q1, t1, t2)),
        s2 = sgn(nof_orient3d(q0, q1, t2, t0));
    return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

/* Does the ray from p through x lie in the closed cone from p spanned by a and b (a, b not
 * collinear with p)?  The cone is the smaller angle apb. */
static int in_cone(const double *p, const double *a, const double *b, const double *x)
{
    int s = sgn(nof_orient2d(p, a, b));
    if (s * sgn(nof_orient2d(p, a, x)) < 0 || s * sgn(nof_orient2d(p, x, b)) < 0)
        return 0;
    /* on both sides' closed half-planes: x is in the cone or in the opposite one, which
     * the sign of a direction dot product (exact: coordinate comparisons) does not give;
     * x collinear with pa: same direction as a? */
    if (nof_orient2d(p, a, x) == 0 && nof_orient2d(p, x, b) == 0)
        return 0; /* x = p cannot happen: distinct vertices */
    if (nof_orient2d(p, a, x) == 0) {
        int k = p[0] != a[0] ? 0 : 1;
        return (a[k] > p[k]) == (x[k] > p[k]);
    }
    if (nof_orient2d(p, x, b) == 0) {
        int k = p[0] != b[0] ? 0 : 1;
        return (b[k] > p[k]) == (x[k] > p[k]);
    }
    return 1; /* strictly inside both half-planes of a convex (< pi) angle: in the cone */
}

/* Do triangles u and v (of different facets) meet other than in their shared vertices
 * (and the edge between two shared ones)? */
static int tris_clash(const nof_mesh *m, const nof_idx *u, const nof_idx *v)
{
    const double *x = m->xyz;
#define P(i) (x + 3 * (size_t)(i))
    int su[3], sv[3], ns = 0; /* shared positions in u and v */
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            if (u[i] == v[k])
                su[ns] = i, sv[ns] = k, ns++;
    if (ns == 3)
        return 1; /* the same triangle in two facets */
    if (ns == 2) {
        /* apexes c (of u) and d (of v) opposite the shared edge ab */
        nof_idx a = u[su[0]], b = u[su[1]], c = u[3 - su[0] - su[1]], d = v[3 - sv[0] - sv[1]];
        if (nof_orient3d(P(a), P(b), P(c), P(d)) != 0)
            return 0; /* two planes through ab: they meet in ab only */
        int ax = proper_axis(P(a), P(b), P(c));
        double pa[2], pb[2], pc[2], pd[2];
        project(P(a), ax, pa);
        project(P(b), ax, pb);
        project(P(c), ax, pc);
        project(P(d), ax, pd);
        return sgn(nof_orient2d(pa, pb, pc)) == sgn(nof_orient2d(pa, pb, pd));
    }
    if (ns == 1) {
        /* shared p: the far edges decide (near p both are cones, and where they overlap
         * beyond p the far edge of one meets the other triangle) */
        int i = su[0], k = sv[0];
        nof_idx p = u[i], a = u[(i + 1) % 3], b = u[(i + 2) % 3], c = v[(k + 1) % 3],
                d = v[(k + 2) % 3];
        if (nof_orient3d(P(p), P(a), P(b), P(c)) == 0 &&
            nof_orient3d(P(p), P(a), P(b), P(d)) == 0) {
            /* coplanar: the cones at p overlap beyond p iff a ray of one lies in the other */
            int ax = proper_axis(P(p), P(a), P(b));
            double q[5][2];
            const nof_idx ids[5] = {p, a, b, c, d};
            for (int j = 0; j < 5; j++)
                project(P(ids[j]), ax, q[j]);
            return in_cone(q[0], q[1], q[2], q[3]) || in_cone(q[0], q[1], q[2], q[4]) ||
                   in_cone(q[0], q[3], q[4], q[1]) || in_cone(q[0], q[3], q[4], q[2]);
        }
        return seg_meets_tri(P(a), P(b), P(v[0]), P(v[1]), P(v[2])) ||
               seg_meets_tri(P(c), P(d), P(u[0]), P(u[1]), P(u[2]));
    }
    for (int e = 0; e < 3; e++)
        if (seg_meets_tri(P(u[e]), P(u[(e + 1) % 3]), P(v[0]), P(v[1]), P(v[2])) ||
            seg_meets_tri(P(v[e]), P(v[(e + 1) % 3]), P(u[0]), P(u[1]), P(u[2])))
            return 1;
    return 0;
#undef P
}

typedef struct tri_box {
    double lo[3], hi[3];
    nof_idx t;
    int32_t f;
} tri_box;

static int tri_box_cmp(const void *x, const void *y)
{
    const tri_box *p = x, *q = y;
    if (p->lo[0] != q->lo[0])
        return p->lo[0] < q->lo[0] ? -1 : 1;
    return (p->t > q->t) - (p->t < q->t);
}

/* Sweep over x; exact tests for triangles of different facets whose boxes overlap. */
static int check_intersections(const char *path, const nof_mesh *m, const nof_plc_facets *pf,
                               long base, const io_geom_lines *gl, nof_error *err)
{
    size_t n = (size_t)m->nb;
    tri_box *b = nof_xrealloc_array(NULL, n, sizeof *b);
    size_t *act = nof_xrealloc_array(NULL, n, sizeof *act);
    if (!b || !act) {
        free(b);
        free(act);
        return io_oom(path, err);
    }
    for (int32_t f = 0; f < pf->nfacets; f++)
        for (nof_idx t = pf->tri_off[f]; t < pf->tri_off[f + 1]; t++) {
            tri_box *q = &b[t];
            q->t = t;
            q->f = f;
            for (int k = 0; k < 3; k++) {
                q->lo[k] = HUGE_VAL;
                q->hi[k] = -HUGE_VAL;
            }
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++) {
                    double c = m->xyz[3 * (size_t)m->bverts[3 * (size_t)t + i] + k];
                    q->lo[k] = fmin(q->lo[k], c);
                    q->hi[k] = fmax(q->hi[k], c);
                }
        }
    qsort(b, n, sizeof *b, tri_box_cmp);
    size_t nact = 0;
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++) {
        size_t keep = 0;
        for (size_t k = 0; k < nact; k++)
            if (b[act[k]].hi[0] >= b[i].lo[0])
                act[keep++] = act[k];
        nact = keep;
        for (size_t k = 0; k < nact && rc == 0; k++) {
            const tri_box *p = &b[act[k]], *q = &b[i];
            if (p->f == q->f || p->hi[1] < q->lo[1] || q->hi[1] < p->lo[1] ||
                p->hi[2] < q->lo[2] || q->hi[2] < p->lo[2])
                continue;
            if (tris_clash(m, m->bverts + 3 * (size_t)p->t, m->bverts + 3 * (size_t)q->t)) {
                int32_t f = p->f < q->f ? p->f : q->f, g = p->f < q->f ? q->f : p->f;
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s:%d: facet %ld intersects facet %ld (facets may meet "
                                   "only in shared edges and vertices)",
                                   path, gl->ent[pf->tri_off[g]], (long)g + base, (long)f + base);
            }
        }
        act[nact++] = i;
    }
    free(b);
    free(act);
    return rc;
}

int io_check_plc(const char *path, const nof_mesh *m, const nof_plc_facets *pf, long base,
                 const io_geom_lines *gl, nof_error *err)
{
    int rc = check_repeats(path, pf, base, gl, err);
    if (rc == 0)
        rc = check_intersections(path, m, pf, base, gl, err);
    return rc ? rc : check_closed(path, m, pf, base, gl, err);
}
