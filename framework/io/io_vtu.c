/* VTK XML UnstructuredGrid (.vtu), ASCII: writer (meshio's conventions: "gmsh:physical"
 * cell data, FieldData name -> [tag, dim]) and a reader of the same subset. */
#include "io/io_internal.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "predicates/predicates.h"

enum {
    VTK_VERTEX = 1,
    VTK_LINE = 3,
    VTK_TRIANGLE = 5,
    VTK_POLYGON = 7,
    VTK_QUAD = 9,
    VTK_TETRA = 10,
    VTK_WEDGE = 13
};

static int vtk_type(int shape)
{
    static const int t[] = {0, VTK_LINE, VTK_TRIANGLE, VTK_QUAD, VTK_TETRA, VTK_WEDGE};
    return t[shape];
}

static void int_array(FILE *f, const char *name, const char *type, int32_t n, const int32_t *v)
{
    fprintf(f, "<DataArray type=\"%s\" Name=\"%s\" format=\"ascii\">\n", type, name);
    io_wbuf w;
    io_wbuf_init(&w, f);
    for (int32_t i = 0; i < n; i++) {
        char *p = io_fmt_int(io_wbuf_room(&w), v[i]);
        *p++ = (i % 16 == 15 || i == n - 1) ? '\n' : ' ';
        w.p = p;
    }
    io_wbuf_flush(&w);
    fprintf(f, "</DataArray>\n");
}

static void write_vtu(FILE *f, const nof_mesh *m, const io_cells *c, const io_names *nm,
                      const nof_write_options *o, int32_t *tmp)
{
    double s = o->scale;
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
               "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<FieldData>\n");
    /* meshio's field_data: physical name -> [tag, dimension] */
    for (int grp = 0; grp < 2; grp++)
        for (int32_t i = 0; i < (grp ? nm->nreg : nm->nbnd); i++)
            fprintf(f,
                    "<DataArray type=\"Int32\" Name=\"%s\" NumberOfTuples=\"2\" "
                    "format=\"ascii\">\n%d %d\n</DataArray>\n",
                    grp ? nm->reg_name[i] : nm->bnd_name[i],
                    (int)(grp ? nm->reg_id[i] : nm->bnd_marker[i]), grp ? m->dim : m->dim - 1);
    fprintf(f, "</FieldData>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n", (int)m->np,
            (int)c->n);
    fprintf(f, "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" "
               "NumberOfComponents=\"3\" format=\"ascii\">\n");
    io_wbuf w;
    io_wbuf_init(&w, f);
    for (nof_idx i = 0; i < m->np; i++) { /* "%.17g %.17g %.17g\n" */
        const double *x = m->xyz + (size_t)m->dim * i;
        for (int k = 0; k < 3; k++) {
            char *p = io_fmt_g17(io_wbuf_room(&w), k < m->dim ? x[k] * s : 0.0);
            *p++ = k < 2 ? ' ' : '\n';
            w.p = p;
        }
    }
    io_wbuf_flush(&w);
    fprintf(f, "</DataArray>\n</Points>\n<Cells>\n");
    int_array(f, "connectivity", "Int32", c->off[c->n], c->verts);
    int_array(f, "offsets", "Int32", c->n, c->off + 1);
    for (int32_t e = 0; e < c->n; e++)
        tmp[e] = vtk_type(c->shape[e]);
    int_array(f, "types", "UInt8", c->n, tmp);
    fprintf(f, "</Cells>\n<PointData>\n");
    int_array(f, "layer", "Int32", m->np, m->layer);
    fprintf(f, "</PointData>\n<CellData>\n");
    int_array(f, "gmsh:physical", "Int32", c->n, c->tag);
    int_array(f, "gmsh:geometrical", "Int32", c->n, c->tag);
    for (int32_t e = 0; e < c->n; e++) { /* layer of a cell: the largest of its points */
        int32_t l = NOF_LAYER_NONE;
        for (nof_idx k = c->off[e]; k < c->off[e + 1]; k++)
            if (m->layer[c->verts[k]] > l)
                l = m->layer[c->verts[k]];
        tmp[e] = l;
    }
    int_array(f, "layer", "Int32", c->n, tmp);
    for (int32_t a = 0; a < o->nflags; a++) {
        for (int32_t e = 0; e < c->n; e++)
            tmp[e] = c->src[e] >= 0 ? o->flags[a].values[c->src[e]] : 0;
        int_array(f, o->flags[a].name, "Int32", c->n, tmp);
    }
    fprintf(f, "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
}

int io_write_vtu(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err)
{
    io_cells c;
    io_names nm;
    io_out out;
    int rc = io_cells_build(m, o->keep_quads, &c, path, err);
    if (rc)
        return rc;
    if ((rc = io_names_build(m, &nm, err))) {
        io_cells_free(&c);
        return rc;
    }
    io_cells_orient(&c, m, IO_CONV_VTK);
    int32_t *tmp = nof_xrealloc_array(NULL, (size_t)c.n, sizeof *tmp);
    if (!tmp)
        rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    if (rc == 0 && (rc = io_out_open(&out, path, err)) == 0) {
        write_vtu(out.f, m, &c, &nm, o, tmp);
        rc = io_out_commit(&out, 1, err);
    }
    free(tmp);
    io_names_free(&nm);
    io_cells_free(&c);
    return rc;
}

/* ------------------------------------------------------------------ reader ---- */

typedef struct vtu_array {
    char name[128];
    double *v;
    size_t n;
} vtu_array;

typedef struct vtu_data {
    vtu_array points, conn, offs, types, phys, player;
    vtu_array *field;
    size_t nfield;
} vtu_data;

static int line_at(const char *buf, const char *p)
{
    int l = 1;
    for (const char *c = buf; c < p; c++)
        l += *c == '\n';
    return l;
}

/* value of attribute `key` inside the tag text [p, end) */
static int attr(const char *p, const char *end, const char *key, char *out, size_t size)
{
    size_t kl = strlen(key);
    for (const char *c = p; c + kl + 2 < end; c++)
        if ((c == p || c[-1] == ' ' || c[-1] == '\n' || c[-1] == '\t') &&
            strncmp(c, key, kl) == 0 && c[kl] == '=' && (c[kl + 1] == '"' || c[kl + 1] == '\'')) {
            char q = c[kl + 1];
            const char *s = c + kl + 2, *e = memchr(s, q, (size_t)(end - s));
            if (!e)
                return -1;
            size_t n = (size_t)(e - s) < size - 1 ? (size_t)(e - s) : size - 1;
            memcpy(out, s, n);
            out[n] = '\0';
            return 0;
        }
    return -1;
}

static int parse_numbers(const char *path, const char *buf, const char *s, const char *e,
                         vtu_array *a, nof_error *err)
{
    size_t cap = 0;
    a->n = 0;
    a->v = NULL;
    while (s < e) {
        while (s < e && (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r'))
            s++;
        if (s >= e)
            break;
        char *q;
        errno = 0;
        double x = strtod(s, &q);
        if (q == s || q > e)
            return nof_error_set(err, NOF_EPARSE, "%s:%d: DataArray %s: bad number", path,
                                 line_at(buf, s), a->name);
        if (a->n == cap) {
            cap = cap ? cap * 2 : 256;
            double *v = nof_xrealloc_array(a->v, cap, sizeof *v);
            if (!v)
                return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
            a->v = v;
        }
        a->v[a->n++] = x;
        s = q;
    }
    return 0;
}

static void vtu_data_free(vtu_data *d)
{
    free(d->points.v);
    free(d->conn.v);
    free(d->offs.v);
    free(d->types.v);
    free(d->phys.v);
    free(d->player.v);
    for (size_t i = 0; i < d->nfield; i++)
        free(d->field[i].v);
    free(d->field);
}

static int parse_vtu(const char *path, char *buf, vtu_data *d, nof_error *err)
{
    enum { S_NONE, S_FIELD, S_POINTS, S_CELLS, S_PDATA, S_CDATA } sec = S_NONE;
    const char *p = buf;
    if (!strstr(buf, "<VTKFile") || !strstr(buf, "UnstructuredGrid"))
        return nof_error_set(err, NOF_EPARSE, "%s:1: not a VTK UnstructuredGrid file", path);
    while ((p = strchr(p, '<'))) {
        const char *end = strchr(p, '>');
        if (!end)
            return nof_error_set(err, NOF_EPARSE, "%s:%d: unterminated tag", path, line_at(buf, p));
        static const struct {
            const char *tag;
            int sec;
        } secs[] = {{"FieldData", S_FIELD},
                    {"Points", S_POINTS},
                    {"Cells", S_CELLS},
                    {"PointData", S_PDATA},
                    {"CellData", S_CDATA}};
        int closing = p[1] == '/';
        const char *name = p + 1 + closing;
        int matched = 0;
        for (size_t i = 0; i < sizeof secs / sizeof secs[0]; i++) {
            size_t l = strlen(secs[i].tag);
            if (strncmp(name, secs[i].tag, l) == 0 && (name[l] == '>' || name[l] == ' ')) {
                sec = closing ? S_NONE : secs[i].sec;
                matched = 1;
            }
        }
        if (!matched && !closing && strncmp(name, "AppendedData", 12) == 0)
            return nof_error_set(err, NOF_EUNSUP, "%s:%d: appended VTU data is not supported", path,
                                 line_at(buf, p));
        if (!matched && !closing && strncmp(name, "DataArray", 9) == 0) {
            char aname[128] = "", fmt[32] = "ascii";
            attr(p, end, "Name", aname, sizeof aname);
            attr(p, end, "format", fmt, sizeof fmt);
            if (strcmp(fmt, "ascii") != 0)
                return nof_error_set(err, NOF_EUNSUP,
                                     "%s:%d: DataArray %s: only format=\"ascii\" is supported",
                                     path, line_at(buf, p), aname);
            const char *close = strstr(end, "</DataArray>");
            if (!close)
                return nof_error_set(err, NOF_EPARSE, "%s:%d: DataArray %s is not closed", path,
                                     line_at(buf, p), aname);
            vtu_array *a = NULL, scratch = {{0}, NULL, 0};
            if (sec == S_POINTS)
                a = &d->points;
            else if (sec == S_CELLS && strcmp(aname, "connectivity") == 0)
                a = &d->conn;
            else if (sec == S_CELLS && strcmp(aname, "offsets") == 0)
                a = &d->offs;
            else if (sec == S_CELLS && strcmp(aname, "types") == 0)
                a = &d->types;
            else if (sec == S_CDATA && strcmp(aname, "gmsh:physical") == 0)
                a = &d->phys;
            else if (sec == S_PDATA && strcmp(aname, "layer") == 0)
                a = &d->player;
            else if (sec == S_FIELD) {
                vtu_array *fa = nof_xrealloc_array(d->field, d->nfield + 1, sizeof *fa);
                if (!fa)
                    return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
                d->field = fa;
                a = &fa[d->nfield++];
                memset(a, 0, sizeof *a);
            } else
                a = &scratch; /* other arrays are parsed for syntax, then dropped */
            if (a->v) {
                return nof_error_set(err, NOF_EPARSE, "%s:%d: DataArray %s given twice", path,
                                     line_at(buf, p), aname);
            }
            snprintf(a->name, sizeof a->name, "%s", aname);
            int rc = parse_numbers(path, buf, end + 1, close, a, err);
            if (a == &scratch)
                free(scratch.v);
            if (rc)
                return rc;
            p = close + 1;
            continue;
        }
        p = end + 1;
    }
    return 0;
}

static int vtk_dim(int t)
{
    switch (t) {
    case VTK_VERTEX: return 0;
    case VTK_LINE: return 1;
    case VTK_TRIANGLE:
    case VTK_POLYGON:
    case VTK_QUAD: return 2;
    case VTK_TETRA:
    case VTK_WEDGE: return 3;
    default: return -1;
    }
}

static int as_index(double x, long lim, nof_idx *out)
{
    if (!(x >= 0 && x < (double)lim) || x != (double)(long)x)
        return -1;
    *out = (nof_idx)x;
    return 0;
}

int io_read_vtu(const char *path, nof_mesh **out, nof_error *err)
{
    io_lines L;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    vtu_data d;
    memset(&d, 0, sizeof d);
    nof_mesh *m = NULL;
    nof_idx *v = NULL;
    rc = parse_vtu(path, L.buf, &d, err);
    if (rc)
        goto done;
    size_t np = d.points.n / 3, nc = d.types.n;
    if (d.points.n % 3 || d.offs.n != nc || (d.phys.v && d.phys.n != nc) ||
        (d.player.v && d.player.n != np)) {
        rc = nof_error_set(err, NOF_EPARSE, "%s: inconsistent array sizes", path);
        goto done;
    }
    int dim = 2;
    for (size_t e = 0; e < nc; e++) {
        int t = (int)d.types.v[e];
        if (vtk_dim(t) < 0) {
            rc = nof_error_set(err, NOF_EUNSUP, "%s: VTK cell type %d is not supported", path, t);
            goto done;
        }
        if (vtk_dim(t) == 3)
            dim = 3;
    }
    for (size_t i = 0; dim == 2 && i < np; i++)
        if (d.points.v[3 * i + 2] != 0) {
            rc = nof_error_set(err, NOF_EUNSUP, "%s: a 2D mesh must have z = 0 (point %zu)", path,
                               i);
            goto done;
        }
    m = nof_mesh_new(dim);
    if (!m || nof_mesh_reserve(m, (nof_idx)np, 0, (nof_idx)nc, 0, 0)) {
        rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    for (size_t i = 0; i < np; i++) {
        double lay = d.player.v ? d.player.v[i] : NOF_LAYER_NONE;
        nof_mesh_add_point(m, d.points.v + 3 * i, (int32_t)lay, NOF_NONE, 0, NULL);
    }
    size_t start = 0;
    for (size_t e = 0; e < nc; e++) {
        nof_idx stop;
        if (as_index(d.offs.v[e], (long)d.conn.n + 1, &stop) || (size_t)stop < start) {
            rc = nof_error_set(err, NOF_EPARSE, "%s: bad offset of cell %zu", path, e);
            goto done;
        }
        int nv = (int)((size_t)stop - start), t = (int)d.types.v[e], cd = vtk_dim(t);
        int32_t tag = d.phys.v ? (int32_t)d.phys.v[e] : 0;
        nof_idx *vv = nof_xrealloc_array(v, (size_t)nv + 1, sizeof *v);
        if (!vv) {
            rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
            goto done;
        }
        v = vv;
        for (int k = 0; k < nv; k++)
            if (as_index(d.conn.v[start + k], (long)np, &v[k])) {
                rc = nof_error_set(err, NOF_EPARSE, "%s: cell %zu: bad point index", path, e);
                goto done;
            }
        start = (size_t)stop;
        static const int want[] = {
            [VTK_LINE] = 2, [VTK_TRIANGLE] = 3, [VTK_QUAD] = 4, [VTK_TETRA] = 4, [VTK_WEDGE] = 6};
        if (t != VTK_POLYGON && t != VTK_VERTEX && nv != want[t]) {
            rc = nof_error_set(err, NOF_EPARSE, "%s: cell %zu has %d points for VTK type %d", path,
                               e, nv, t);
            goto done;
        }
        if (cd == dim - 1 && (t == VTK_LINE || t == VTK_TRIANGLE))
            rc = nof_mesh_add_boundary(m, v, tag, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL);
        else if (cd == dim && (t == VTK_TRIANGLE || t == VTK_TETRA))
            rc = nof_mesh_add_element(m, v, tag, NULL);
        else if (cd == dim) {
            if (t == VTK_WEDGE)
                io_orient_prism(m, v);
            else if (nv >= 3 && nof_orient2d(m->xyz + 2 * (size_t)v[0], m->xyz + 2 * (size_t)v[1],
                                             m->xyz + 2 * (size_t)v[2]) < 0)
                for (int k = 0; k < nv / 2; k++) { /* polygons counter-clockwise */
                    nof_idx x = v[k];
                    v[k] = v[nv - 1 - k];
                    v[nv - 1 - k] = x;
                }
            rc = nof_mesh_add_cell(m, v, nv, tag,
                                   t == VTK_WEDGE ? NOF_CELL_PRISM : NOF_CELL_POLYGON, NULL);
        } else
            continue; /* vertices; lines of a 3D mesh */
        if (rc) {
            rc = nof_error_set(err, rc, "%s: cell %zu: cannot store it", path, e);
            goto done;
        }
    }
    for (size_t i = 0; i < (size_t)m->nb * (size_t)m->dim; i++)
        m->pflags[m->bverts[i]] |= NOF_PF_BOUNDARY;
    for (size_t i = 0; i < d.nfield; i++) {
        if (d.field[i].n != 2)
            continue;
        int32_t tag = (int32_t)d.field[i].v[0], fd = (int32_t)d.field[i].v[1];
        if (fd == dim)
            rc = nof_mesh_add_region(m, tag, d.field[i].name, "");
        else if (fd == dim - 1)
            rc = nof_mesh_add_boundary_info(m, tag, d.field[i].name, NOF_BK_UNKNOWN);
        if (rc) {
            rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
            goto done;
        }
    }
    rc = io_orient_elements(m, path, err);
done:
    free(v);
    vtu_data_free(&d);
    io_lines_close(&L);
    if (rc) {
        nof_mesh_free(m);
        return rc;
    }
    *out = m;
    return 0;
}
