/* Geometry input: Triangle .poly (2D PSLG), TetGen .poly (3D PLC), .node (+ .ele), and
 * the sidecar; see nof_read_geometry in io.h. */
#include "io/io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "delaunay2d/delaunay2d.h"
#include "mesh/mesh.h"
#include "predicates/predicates.h"

/* What the readers remember for messages after parsing. */
typedef struct geom_lines {
    int *vert;   /* input line of vertex i */
    int *ent;    /* input line of boundary entity j (segment / facet of triangle j) */
    int nent_cap;
    int *seed;   /* input line of seed s */
    int nseed_cap;
} geom_lines;

static int push_line(int **arr, int *cap, int at, int line)
{
    if (at >= *cap) {
        int n = *cap ? *cap * 2 : 64;
        while (n <= at)
            n *= 2;
        int *a = nof_xrealloc_array(*arr, (size_t)n, sizeof *a);
        if (!a)
            return NOF_ENOMEM;
        *arr = a;
        *cap = n;
    }
    (*arr)[at] = line;
    return 0;
}

static int oom(const char *path, nof_error *err)
{
    return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
}

/* Node header "N dim nattr nmark" (header already current) and N node lines.  *base is the
 * first index (0 or 1); *dim_out the dimension.  The mesh is created here. */
static int read_nodes(io_lines *L, nof_mesh **mp, long *base, geom_lines *gl, nof_error *err,
                      long *count_out, int want_dim)
{
    long n, dim, nattr = 0, nmark = 0;
    int rc;
    if ((rc = io_int(L, &n, "number of vertices", err)) ||
        (rc = io_int(L, &dim, "dimension", err)))
        return rc;
    if (io_has_token(L) && (rc = io_int(L, &nattr, "number of attributes", err)))
        return rc;
    if (io_has_token(L) && (rc = io_int(L, &nmark, "number of markers", err)))
        return rc;
    if ((rc = io_end_of_line(L, err)))
        return rc;
    if (n < 0 || nattr < 0 || nmark < 0 || nmark > 1)
        return io_fail(L, err, NOF_EPARSE, "bad vertex header");
    if (dim != 2 && dim != 3)
        return io_fail(L, err, NOF_EUNSUP, "dimension %ld is not 2 or 3", dim);
    if (want_dim && dim != want_dim)
        return io_fail(L, err, NOF_EPARSE, "dimension %ld, expected %d", dim, want_dim);
    *count_out = n;
    if (!*mp) {
        *mp = nof_mesh_new((int)dim);
        if (!*mp || nof_mesh_reserve(*mp, (nof_idx)n, 0, 0, 0, 0))
            return oom(L->path, err);
    }
    nof_mesh *m = *mp;
    gl->vert = nof_xrealloc_array(gl->vert, (size_t)n + 1, sizeof *gl->vert);
    if (!gl->vert)
        return oom(L->path, err);
    for (long i = 0; i < n; i++) {
        if ((rc = io_need_line(L, "a vertex line", err)))
            return rc;
        long id;
        double x[3];
        if ((rc = io_int(L, &id, "vertex id", err)))
            return rc;
        if (i == 0) {
            if (id != 0 && id != 1)
                return io_fail(L, err, NOF_EPARSE, "vertex ids must start at 0 or 1, got %ld",
                               id);
            *base = id;
        } else if (id != *base + i) {
            return io_fail(L, err, NOF_EPARSE, "vertex id %ld, expected %ld", id, *base + i);
        }
        for (int k = 0; k < dim; k++) {
            char what[64];
            snprintf(what, sizeof what, "coordinate %c of vertex %ld", "xyz"[k], id);
            if ((rc = io_real(L, &x[k], what, err)))
                return rc;
        }
        for (long a = 0; a < nattr + nmark; a++) {
            double ignored;
            if ((rc = io_real(L, &ignored, "vertex attribute or marker", err)))
                return rc;
        }
        if ((rc = io_end_of_line(L, err)))
            return rc;
        if (nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL))
            return oom(L->path, err);
        gl->vert[i] = L->lineno;
    }
    return 0;
}

/* A 1-based (or base-based) vertex reference -> 0-based index, range-checked. */
static int vertex_ref(io_lines *L, const nof_mesh *m, long base, nof_idx *v, const char *what,
                      nof_error *err)
{
    long id;
    int rc = io_int(L, &id, what, err);
    if (rc)
        return rc;
    if (id < base || id - base >= m->np)
        return io_fail(L, err, NOF_EPARSE, "%s %ld out of range %ld..%ld", what, id, base,
                       base + m->np - 1);
    *v = (nof_idx)(id - base);
    return 0;
}

/* Holes and regions sections (2D and 3D alike).  Both are optional at end of file. */
static int read_seeds(io_lines *L, nof_mesh *m, geom_lines *gl, nof_error *err)
{
    int rc;
    for (int section = 0; section < 2; section++) {
        if (!io_next_line(L)) {
            if (section == 0 && m->dim == 2)
                return 0; /* Triangle allows a file that stops after the segments */
            if (section == 0)
                return io_fail(L, err, NOF_EPARSE, "unexpected end of file, expected %s",
                               "the number of holes");
            return 0; /* no regions section */
        }
        long n;
        if ((rc = io_int(L, &n, section ? "number of regions" : "number of holes", err)) ||
            (rc = io_end_of_line(L, err)))
            return rc;
        if (n < 0)
            return io_fail(L, err, NOF_EPARSE, "negative count");
        for (long i = 0; i < n; i++) {
            if ((rc = io_need_line(L, section ? "a region line" : "a hole line", err)))
                return rc;
            long id;
            double x[3], attr = 0;
            if ((rc = io_int(L, &id, section ? "region index" : "hole index", err)))
                return rc;
            for (int k = 0; k < m->dim; k++) {
                char what[64];
                snprintf(what, sizeof what, "coordinate %c of %s %ld", "xyz"[k],
                         section ? "region point" : "hole", id);
                if ((rc = io_real(L, &x[k], what, err)))
                    return rc;
            }
            if (section) {
                if ((rc = io_real(L, &attr, "regional attribute", err)))
                    return rc;
                if (attr != floor(attr) || fabs(attr) > 2e9)
                    return io_fail(L, err, NOF_EPARSE,
                                   "regional attribute %g is not an integer region id", attr);
                double maxarea;
                if (io_has_token(L) && (rc = io_real(L, &maxarea, "area bound", err)))
                    return rc;
            }
            if ((rc = io_end_of_line(L, err)))
                return rc;
            if (nof_mesh_add_seed(m, x, section ? (int32_t)attr : NOF_NONE) ||
                push_line(&gl->seed, &gl->nseed_cap, m->nseeds - 1, L->lineno))
                return oom(L->path, err);
        }
    }
    if (io_next_line(L))
        return io_fail(L, err, NOF_EPARSE, "unexpected data after the regions section");
    return 0;
}

/* Triangle .poly segments section; the header line is current. */
static int read_segments(io_lines *L, nof_mesh *m, long base, geom_lines *gl, nof_error *err)
{
    long n, nmark = 0;
    int rc;
    if ((rc = io_int(L, &n, "number of segments", err)))
        return rc;
    if (io_has_token(L) && (rc = io_int(L, &nmark, "number of segment markers", err)))
        return rc;
    if ((rc = io_end_of_line(L, err)))
        return rc;
    if (n < 0 || nmark < 0 || nmark > 1)
        return io_fail(L, err, NOF_EPARSE, "bad segment header");
    if (nof_mesh_reserve(m, m->np, (nof_idx)n, 0, 0, 0))
        return oom(L->path, err);
    for (long j = 0; j < n; j++) {
        if ((rc = io_need_line(L, "a segment line", err)))
            return rc;
        long id, marker = 0;
        nof_idx v[2];
        if ((rc = io_int(L, &id, "segment id", err)))
            return rc;
        if (id != base + j)
            return io_fail(L, err, NOF_EPARSE, "segment id %ld, expected %ld", id, base + j);
        if ((rc = vertex_ref(L, m, base, &v[0], "vertex", err)) ||
            (rc = vertex_ref(L, m, base, &v[1], "vertex", err)))
            return rc;
        if (nmark && (rc = io_int(L, &marker, "segment marker", err)))
            return rc;
        if ((rc = io_end_of_line(L, err)))
            return rc;
        if (v[0] == v[1])
            return io_fail(L, err, NOF_EGEOM, "segment %ld has zero length (vertex %ld twice)",
                           id, (long)v[0] + base);
        if (nof_mesh_add_boundary(m, v, (int32_t)marker, NOF_NONE, NOF_NONE,
                                  NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL) ||
            push_line(&gl->ent, &gl->nent_cap, (int)j, L->lineno))
            return oom(L->path, err);
        m->pflags[v[0]] |= NOF_PF_BOUNDARY;
        m->pflags[v[1]] |= NOF_PF_BOUNDARY;
    }
    return 0;
}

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

static int check_duplicates(const char *path, const nof_mesh *m, long base, const int *vline,
                            nof_error *err);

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
        rc = !lineno ? NOF_ENOMEM : check_duplicates("", m, 0, lineno, &e);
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
    double *holes;     /* 3 * nholes */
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
                     int32_t marker, long fid, geom_lines *gl, int line, nof_error *err)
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
        return oom(L->path, err);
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
            push_line(&gl->ent, &gl->nent_cap, m->nb - 1, line))
            rc = NOF_ENOMEM;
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
    double *hx = mk ? nof_xrealloc_array(pf->hole_xyz, 3 * (nh + (size_t)fi->nholes) + 3,
                                         sizeof *hx)
                    : NULL;
    if (mk)
        pf->marker = mk;
    if (!hx)
        return oom(L->path, err);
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
static int read_facets(io_lines *L, nof_mesh *m, long base, nof_plc_facets *pf,
                       geom_lines *gl, nof_error *err)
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
        if (npoly < 1 || nholes < 0) {
            rc = io_fail(L, err, NOF_EPARSE, "facet %ld: bad polygon or hole count", base + j);
            break;
        }
        if (npoly + 1 > fi.cap_poly) {
            if (grow_idx(&fi.poly_off, (size_t)npoly + 1)) {
                rc = oom(L->path, err);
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
                rc = io_fail(L, err, NOF_EGEOM,
                             "facet %ld: a polygon needs at least 3 vertices", base + j);
                break;
            }
            nof_idx at = fi.poly_off[p];
            if (at + nv > fi.cap_verts) {
                if (grow_idx(&fi.verts, (size_t)(at + nv) * 2)) {
                    rc = oom(L->path, err);
                    break;
                }
                fi.cap_verts = (int)(at + nv) * 2;
            }
            for (long i = 0; i < nv && rc == 0; i++)
                rc = vertex_ref(L, m, base, &fi.verts[at + i], "vertex", err);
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
                rc = oom(L->path, err);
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
static int check_plc_closed(const char *path, const nof_mesh *m, const nof_plc_facets *pf,
                            long base, const geom_lines *gl, nof_error *err)
{
    size_t ne = 3 * (size_t)m->nb;
    edge_use *e = nof_xrealloc_array(NULL, ne, sizeof *e);
    if (!e)
        return oom(path, err);
    size_t k = 0;
    for (int32_t f = 0; f < pf->nfacets; f++)
        for (nof_idx t = pf->tri_off[f]; t < pf->tri_off[f + 1]; t++)
            for (int i = 0; i < 3; i++) {
                nof_idx a = m->bverts[3 * (size_t)t + i], b = m->bverts[3 * (size_t)t + (i + 1) % 3];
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

/* A region or hole point exactly on a segment or vertex lies in no region (exact). */
static int check_seeds_2d(const char *path, const nof_mesh *m, long base, const geom_lines *gl,
                          nof_error *err)
{
    long nholes = 0;
    for (nof_idx s = 0; s < m->nseeds; s++) {
        const double *p = m->seed_xyz + 2 * (size_t)s;
        int hole = m->seed_region[s] == NOF_NONE;
        const char *what = hole ? "hole" : "region point";
        long id = (hole ? nholes : s - nholes) + base; /* holes come first in the file */
        nholes += hole;
        for (nof_idx j = 0; j < m->nb; j++) {
            const double *a = m->xyz + 2 * (size_t)m->bverts[2 * j],
                         *b = m->xyz + 2 * (size_t)m->bverts[2 * j + 1];
            if (p[0] < fmin(a[0], b[0]) || p[0] > fmax(a[0], b[0]) || p[1] < fmin(a[1], b[1]) ||
                p[1] > fmax(a[1], b[1]) || nof_orient2d(a, b, p) != 0)
                continue; /* collinear and inside the box: on the closed segment */
            return nof_error_set(err, NOF_EGEOM, "%s:%d: %s %ld lies on segment %ld", path,
                                 gl->seed[s], what, id, (long)j + base);
        }
    }
    return 0;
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
static int check_plc_repeats(const char *path, const nof_plc_facets *pf, long base,
                             const geom_lines *gl, nof_error *err)
{
    size_t nv = (size_t)pf->poly_off[pf->facet_poly[pf->nfacets]];
    nof_idx *v = nof_xrealloc_array(NULL, nv, sizeof *v);
    facet_key *k = nof_xrealloc_array(NULL, (size_t)pf->nfacets, sizeof *k);
    int rc = 0;
    if (!v || !k) {
        free(v);
        free(k);
        return oom(path, err);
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

/* .ele next to a .node: elements with the first attribute as region. */
static int read_ele(const char *path, nof_mesh *m, long base, nof_error *err)
{
    io_lines L;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    long n, per, nattr = 0, ebase = 1;
    if ((rc = io_need_line(&L, "the element header", err)) ||
        (rc = io_int(&L, &n, "number of elements", err)) ||
        (rc = io_int(&L, &per, "vertices per element", err)))
        goto done;
    if (io_has_token(&L) && (rc = io_int(&L, &nattr, "number of attributes", err)))
        goto done;
    if ((rc = io_end_of_line(&L, err)))
        goto done;
    if (per != m->dim + 1 || n < 0 || nattr < 0) {
        rc = io_fail(&L, err, NOF_EUNSUP, "%ld vertices per element: only %d (linear %s) "
                     "are supported", per, m->dim + 1, m->dim == 2 ? "triangles" : "tetrahedra");
        goto done;
    }
    if (nof_mesh_reserve(m, m->np, m->nb, (nof_idx)n, 0, 0)) {
        rc = oom(path, err);
        goto done;
    }
    for (long t = 0; t < n; t++) {
        long id;
        nof_idx v[4];
        if ((rc = io_need_line(&L, "an element line", err)) ||
            (rc = io_int(&L, &id, "element id", err)))
            goto done;
        if (t == 0 && id != 0 && id != 1) {
            rc = io_fail(&L, err, NOF_EPARSE, "element ids must start at 0 or 1, got %ld", id);
            goto done;
        }
        if (t == 0)
            ebase = id;
        if (id != ebase + t) {
            rc = io_fail(&L, err, NOF_EPARSE, "element id %ld, expected %ld", id, ebase + t);
            goto done;
        }
        for (int k = 0; k <= m->dim; k++)
            if ((rc = vertex_ref(&L, m, base, &v[k], "vertex", err)))
                goto done;
        double region = NOF_NONE;
        for (long a = 0; a < nattr; a++) {
            double x;
            if ((rc = io_real(&L, &x, "element attribute", err)))
                goto done;
            if (a == 0)
                region = x;
        }
        if ((rc = io_end_of_line(&L, err)))
            goto done;
        if (region != floor(region) || fabs(region) > 2e9) {
            rc = io_fail(&L, err, NOF_EPARSE, "region attribute %g is not an integer", region);
            goto done;
        }
        for (int a = 0; a <= m->dim; a++)
            for (int b = a + 1; b <= m->dim; b++)
                if (v[a] == v[b]) {
                    rc = io_fail(&L, err, NOF_EGEOM, "element %ld repeats vertex %ld", id,
                                 (long)v[a] + base);
                    goto done;
                }
        if (nof_mesh_add_element(m, v, (int32_t)region, NULL)) {
            rc = oom(path, err);
            goto done;
        }
    }
    if (io_next_line(&L))
        rc = io_fail(&L, err, NOF_EPARSE, "unexpected data after the last element");
done:
    io_lines_close(&L);
    return rc;
}

typedef struct vkey {
    double x[3];
    nof_idx i;
} vkey;

static int vkey_cmp(const void *a, const void *b)
{
    const vkey *p = a, *q = b;
    for (int k = 0; k < 3; k++)
        if (p->x[k] != q->x[k])
            return p->x[k] < q->x[k] ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* Exactly equal coordinates (sorted, so O(n log n)). */
static int check_duplicates(const char *path, const nof_mesh *m, long base, const int *vline,
                            nof_error *err)
{
    vkey *k = nof_xrealloc_array(NULL, (size_t)m->np, sizeof *k);
    if (!k)
        return oom(path, err);
    for (nof_idx i = 0; i < m->np; i++) {
        memset(k[i].x, 0, sizeof k[i].x);
        memcpy(k[i].x, m->xyz + (size_t)m->dim * i, sizeof(double) * (size_t)m->dim);
        /* -0.0 == 0.0 compares equal already */
        k[i].i = i;
    }
    qsort(k, (size_t)m->np, sizeof *k, vkey_cmp);
    int rc = 0;
    for (nof_idx i = 1; i < m->np && rc == 0; i++)
        if (vkey_cmp(&(vkey){{k[i].x[0], k[i].x[1], k[i].x[2]}, 0},
                     &(vkey){{k[i - 1].x[0], k[i - 1].x[1], k[i - 1].x[2]}, 0}) == 0) {
            nof_idx a = k[i - 1].i, b = k[i].i; /* a < b */
            rc = nof_error_set(err, NOF_EGEOM, "%s:%d: vertex %ld duplicates vertex %ld",
                               path, vline[b], (long)b + base, (long)a + base);
        }
    free(k);
    return rc;
}

/* Markers and region ids against the sidecar's tables. */
static int check_tables(const char *path, const char *json, const nof_mesh *m,
                        const geom_lines *gl, nof_error *err)
{
    for (nof_idx j = 0; j < m->nb; j++)
        if (!nof_mesh_boundary(m, m->bmarker[j]))
            return nof_error_set(err, NOF_EGEOM, "%s:%d: %s marker %d is not in %s", path,
                                 gl->ent[j], m->dim == 2 ? "segment" : "facet", m->bmarker[j],
                                 json);
    for (nof_idx s = 0; s < m->nseeds; s++)
        if (m->seed_region[s] != NOF_NONE && !nof_mesh_region(m, m->seed_region[s]))
            return nof_error_set(err, NOF_EGEOM, "%s:%d: region id %d is not in %s", path,
                                 gl->seed[s], m->seed_region[s], json);
    for (nof_idx t = 0; t < m->ne; t++)
        if (!nof_mesh_region(m, m->eregion[t]))
            return nof_error_set(err, NOF_EGEOM, "%s: element %ld: region id %d is not in %s",
                                 path, (long)t + 1, m->eregion[t], json);
    return 0;
}

int nof_read_geometry_facets(const char *path, nof_mesh **out, cJSON **suggested,
                             nof_plc_facets **facets, nof_error *err)
{
    *out = NULL;
    if (suggested)
        *suggested = NULL;
    if (facets)
        *facets = NULL;
    const char *ext = io_extension(path);
    int is_poly = strcmp(ext, ".poly") == 0, is_node = strcmp(ext, ".node") == 0;
    if (!is_poly && !is_node)
        return nof_error_set(err, NOF_EUNSUP,
                             "%s: unknown geometry format (expected .poly or .node)", path);
    io_lines L, NL;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    memset(&NL, 0, sizeof NL);
    nof_mesh *m = NULL;
    geom_lines gl = {0};
    nof_plc_facets *pf = calloc(1, sizeof *pf);
    char *node_path = NULL, *json = NULL, *ele = NULL;
    long base = 1, nv = 0;
    if (!pf || !(pf->poly_off = calloc(1, sizeof *pf->poly_off)) ||
        !(pf->facet_poly = calloc(1, sizeof *pf->facet_poly)) ||
        !(pf->hole_off = calloc(1, sizeof *pf->hole_off)) ||
        !(pf->tri_off = calloc(1, sizeof *pf->tri_off))) {
        rc = oom(path, err);
        goto done;
    }
    if ((rc = io_need_line(&L, "the vertex header", err)) ||
        (rc = read_nodes(&L, &m, &base, &gl, err, &nv, 0)))
        goto done;
    if (nv == 0 && is_poly) {
        /* Triangle/TetGen: vertex count 0 means the vertices are in the sibling .node */
        int dim = m->dim;
        nof_mesh_free(m);
        m = NULL;
        node_path = io_sibling(path, ".node");
        if (!node_path) {
            rc = oom(path, err);
            goto done;
        }
        if ((rc = io_lines_open(&NL, node_path, err)) ||
            (rc = io_need_line(&NL, "the vertex header", err)) ||
            (rc = read_nodes(&NL, &m, &base, &gl, err, &nv, dim)))
            goto done;
        if (io_next_line(&NL)) {
            rc = io_fail(&NL, err, NOF_EPARSE, "unexpected data after the vertices");
            goto done;
        }
    }
    const char *vpath = node_path ? node_path : path;
    if ((rc = check_duplicates(vpath, m, base, gl.vert, err)))
        goto done;
    if (is_poly) {
        if ((rc = io_need_line(&L, m->dim == 2 ? "the segment header" : "the facet header",
                               err)))
            goto done;
        rc = m->dim == 2 ? read_segments(&L, m, base, &gl, err)
                         : read_facets(&L, m, base, pf, &gl, err);
        if (rc || (rc = read_seeds(&L, m, &gl, err)))
            goto done;
        if (m->dim == 2) {
            rc = io_validate_pslg(m, path, gl.vert, gl.ent, err);
            if (rc == 0)
                rc = check_seeds_2d(path, m, base, &gl, err);
        } else {
            rc = check_plc_repeats(path, pf, base, &gl, err);
            if (rc == 0)
                rc = check_plc_closed(path, m, pf, base, &gl, err);
        }
        if (rc)
            goto done;
        /* every vertex must be used by the PSLG / PLC */
        for (nof_idx i = 0; i < m->np; i++)
            if (!(m->pflags[i] & NOF_PF_BOUNDARY)) {
                rc = nof_error_set(err, NOF_EGEOM, "%s:%d: vertex %ld is used by no %s", vpath,
                                   gl.vert[i], (long)i + base,
                                   m->dim == 2 ? "segment" : "facet");
                goto done;
            }
    } else {
        if (io_next_line(&L)) {
            rc = io_fail(&L, err, NOF_EPARSE, "unexpected data after the vertices");
            goto done;
        }
        ele = io_sibling(path, ".ele");
        if (!ele) {
            rc = oom(path, err);
            goto done;
        }
        if (io_file_exists(ele) && ((rc = read_ele(ele, m, base, err)) ||
                                    (rc = io_orient_elements(m, ele, err))))
            goto done;
    }
    json = io_sibling(path, ".json");
    if (!json) {
        rc = oom(path, err);
        goto done;
    }
    if (io_file_exists(json) && ((rc = nof_read_sidecar(json, m, suggested, err)) ||
                                 (rc = check_tables(path, json, m, &gl, err))))
        goto done;
done:
    io_lines_close(&L);
    io_lines_close(&NL);
    free(gl.vert);
    free(gl.ent);
    free(gl.seed);
    free(node_path);
    free(json);
    free(ele);
    if (rc) {
        nof_mesh_free(m);
        nof_plc_facets_free(pf);
        if (suggested && *suggested) {
            cJSON_Delete(*suggested);
            *suggested = NULL;
        }
        return rc;
    }
    *out = m;
    if (facets && m->dim == 3)
        *facets = pf;
    else
        nof_plc_facets_free(pf);
    return 0;
}

int nof_read_geometry(const char *path, nof_mesh **out, cJSON **suggested, nof_error *err)
{
    return nof_read_geometry_facets(path, out, suggested, NULL, err);
}

/* .edge (2D) / .face (3D) next to a mesh: "n nmark" then "id v1 .. vdim [marker]". */
static int read_entity_file(const char *path, nof_mesh *m, long base, nof_error *err)
{
    io_lines L;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    long n, nmark = 0;
    if ((rc = io_need_line(&L, "the header", err)) || (rc = io_int(&L, &n, "count", err)))
        goto done;
    if (io_has_token(&L) && (rc = io_int(&L, &nmark, "number of markers", err)))
        goto done;
    if ((rc = io_end_of_line(&L, err)))
        goto done;
    for (long j = 0; j < n; j++) {
        long id, marker = 0;
        nof_idx v[3];
        if ((rc = io_need_line(&L, "a boundary line", err)) ||
            (rc = io_int(&L, &id, "id", err)))
            goto done;
        for (int k = 0; k < m->dim; k++)
            if ((rc = vertex_ref(&L, m, base, &v[k], "vertex", err)))
                goto done;
        if (nmark && (rc = io_int(&L, &marker, "marker", err)))
            goto done;
        if ((rc = io_end_of_line(&L, err)))
            goto done;
        if (nof_mesh_add_boundary(m, v, (int32_t)marker, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY,
                                  NULL)) {
            rc = oom(path, err);
            goto done;
        }
    }
done:
    io_lines_close(&L);
    return rc;
}

/* the segments of a mesh's .poly (which refers to the .node: 0 vertices) */
static int read_mesh_poly(const char *path, nof_mesh *m, long base, nof_error *err)
{
    io_lines L;
    geom_lines gl = {0};
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    long nv = 0;
    if ((rc = io_need_line(&L, "the vertex header", err)) ||
        (rc = io_int(&L, &nv, "number of vertices", err)))
        goto done;
    if (nv != 0) {
        rc = io_fail(&L, err, NOF_EUNSUP, "a mesh's .poly must refer to its .node (0 vertices)");
        goto done;
    }
    if ((rc = io_need_line(&L, "the segment header", err)) ||
        (rc = read_segments(&L, m, base, &gl, err)))
        goto done;
    for (nof_idx j = 0; j < m->nb; j++)
        m->bflags[j] = NOF_BF_GEOMETRY;
done:
    free(gl.ent);
    io_lines_close(&L);
    return rc;
}

int io_read_node_mesh(const char *path, nof_mesh **out, nof_error *err)
{
    *out = NULL;
    io_lines L;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    nof_mesh *m = NULL;
    geom_lines gl = {0};
    long base = 1, nv = 0;
    char *ele = io_sibling(path, ".ele");
    char *bnd = io_sibling(path, ".face"), *poly = io_sibling(path, ".poly"),
         *edge = io_sibling(path, ".edge");
    if (!ele || !bnd || !poly || !edge) {
        rc = oom(path, err);
        goto done;
    }
    if ((rc = io_need_line(&L, "the vertex header", err)) ||
        (rc = read_nodes(&L, &m, &base, &gl, err, &nv, 0)))
        goto done;
    if (io_next_line(&L)) {
        rc = io_fail(&L, err, NOF_EPARSE, "unexpected data after the vertices");
        goto done;
    }
    for (nof_idx i = 0; i < m->np; i++)
        m->pflags[i] = 0;
    if (!io_file_exists(ele)) {
        rc = nof_error_set(err, NOF_EIO, "%s: missing (a mesh needs the elements)", ele);
        goto done;
    }
    if ((rc = read_ele(ele, m, base, err)) || (rc = io_orient_elements(m, ele, err)))
        goto done;
    if (m->dim == 3 && io_file_exists(bnd))
        rc = read_entity_file(bnd, m, base, err);
    else if (m->dim == 2 && io_file_exists(poly))
        rc = read_mesh_poly(poly, m, base, err);
    else if (m->dim == 2 && io_file_exists(edge))
        rc = read_entity_file(edge, m, base, err);
    for (size_t i = 0; rc == 0 && i < (size_t)m->nb * (size_t)m->dim; i++)
        m->pflags[m->bverts[i]] |= NOF_PF_BOUNDARY;
done:
    io_lines_close(&L);
    free(gl.vert);
    free(gl.ent);
    free(gl.seed);
    free(ele);
    free(bnd);
    free(poly);
    free(edge);
    if (rc) {
        nof_mesh_free(m);
        return rc;
    }
    *out = m;
    return 0;
}

int nof_read_mesh(const char *path, nof_mesh **out, nof_error *err)
{
    *out = NULL;
    const char *ext = io_extension(path);
    if (strcmp(ext, ".msh") == 0)
        return io_read_msh(path, out, err);
    if (strcmp(ext, ".vtu") == 0)
        return io_read_vtu(path, out, err);
    if (strcmp(ext, ".node") == 0 || strcmp(ext, ".ele") == 0) {
        char *node = io_sibling(path, ".node");
        if (!node)
            return oom(path, err);
        int rc = io_read_node_mesh(node, out, err);
        free(node);
        return rc;
    }
    return nof_error_set(err, NOF_EUNSUP,
                         "%s: unknown mesh format (expected .msh, .vtu, .node or .ele)", path);
}
