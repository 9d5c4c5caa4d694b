/* nof_write_mesh: options, format choice, physical names; the writers are in
 * io_gmsh.c, io_vtu.c, io_triangle.c and io_svg.c. */
#include "io/io_internal.h"

#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "predicates/predicates.h"

void nof_write_options_init(nof_write_options *o)
{
    memset(o, 0, sizeof *o);
    o->format = NOF_FMT_AUTO;
    o->scale = 1.0;
    o->svg_width = 1000;
}

static const struct {
    const char *name;
    int32_t fmt;
} format_names[] = {{"msh22", NOF_FMT_MSH22}, {"msh41", NOF_FMT_MSH41}, {"msh", NOF_FMT_MSH41},
                    {"vtu", NOF_FMT_VTU},     {"node", NOF_FMT_NODE},   {"svg", NOF_FMT_SVG}};

int nof_format_from_name(const char *name, int32_t *fmt, nof_error *err)
{
    for (size_t i = 0; i < sizeof format_names / sizeof format_names[0]; i++)
        if (strcmp(name, format_names[i].name) == 0) {
            *fmt = format_names[i].fmt;
            return 0;
        }
    return nof_error_set(err, NOF_EINVAL,
                         "unknown output format '%s' (msh22, msh41, msh, vtu, node, svg)", name);
}

int nof_format_from_path(const char *path, int32_t *fmt, nof_error *err)
{
    const char *ext = io_extension(path);
    if (*ext && strcmp(ext, ".msh22") != 0 && strcmp(ext, ".msh41") != 0 &&
        nof_format_from_name(ext + 1, fmt, NULL) == 0)
        return 0;
    return nof_error_set(err, NOF_EUNSUP,
                         "%s: unknown output extension (.msh, .vtu, .node, .svg; or give the "
                         "format: msh22, msh41, vtu, node, svg)",
                         path);
}

size_t nof_physical_name(const char *name, char *buf, size_t size)
{
    size_t n = 0;
    if (!name || !*name) {
        snprintf(buf, size, "unnamed");
        return strlen(buf);
    }
    int letter = (*name >= 'A' && *name <= 'Z') || (*name >= 'a' && *name <= 'z');
    if (!letter && size > 3) {
        buf[n++] = 'r';
        buf[n++] = '_';
    }
    for (const char *c = name; *c && n + 1 < size; c++) {
        int ok = (*c >= 'A' && *c <= 'Z') || (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') ||
                 *c == '_' || *c == ':' || *c == '@';
        buf[n++] = ok ? *c : '_';
    }
    buf[n] = '\0';
    return n;
}

static int int_cmp(const void *a, const void *b)
{
    int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return (x > y) - (x < y);
}

/* sorted distinct values of v[0..n-1] into a fresh array */
static int distinct(const int32_t *v, size_t n, int32_t **out, int32_t *count)
{
    int32_t *a = nof_xrealloc_array(NULL, n, sizeof *a);
    if (!a)
        return NOF_ENOMEM;
    if (n)
        memcpy(a, v, n * sizeof *a);
    qsort(a, n, sizeof *a, int_cmp);
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (k == 0 || a[k - 1] != a[i])
            a[k++] = a[i];
    *out = a;
    *count = (int32_t)k;
    return 0;
}

static int name_taken(char **names, int32_t n, const char *s)
{
    for (int32_t i = 0; i < n; i++)
        if (strcmp(names[i], s) == 0)
            return 1;
    return 0;
}

/* Sanitised, then made unique by a suffix _2, _3, ... in the order regions, boundaries. */
static char *unique_name(const char *raw, char **taken, int32_t ntaken)
{
    char base[200], buf[220];
    nof_physical_name(raw, base, sizeof base);
    snprintf(buf, sizeof buf, "%s", base);
    for (int k = 2; name_taken(taken, ntaken, buf); k++)
        snprintf(buf, sizeof buf, "%s_%d", base, k);
    return nof_strdup(buf);
}

int io_names_build(const nof_mesh *m, io_names *nm, nof_error *err)
{
    memset(nm, 0, sizeof *nm);
    size_t nr = (size_t)m->ne + (size_t)m->ncell, nbw = 0;
    int32_t *ids = nof_xrealloc_array(NULL, nr, sizeof *ids);
    int32_t *mk = nof_xrealloc_array(NULL, (size_t)m->nb, sizeof *mk);
    char **all = NULL;
    int rc = (!ids || !mk) ? NOF_ENOMEM : 0;
    if (rc == 0) {
        if (m->ne)
            memcpy(ids, m->eregion, (size_t)m->ne * sizeof *ids);
        if (m->ncell)
            memcpy(ids + m->ne, m->cell_region, (size_t)m->ncell * sizeof *ids);
        for (nof_idx j = 0; j < m->nb; j++)
            if (m->bmarker[j] != NOF_NONE)
                mk[nbw++] = m->bmarker[j];
        rc = distinct(ids, nr, &nm->reg_id, &nm->nreg);
    }
    if (rc == 0)
        rc = distinct(mk, nbw, &nm->bnd_marker, &nm->nbnd);
    if (rc == 0) {
        nm->reg_name = calloc((size_t)nm->nreg + 1, sizeof *nm->reg_name);
        nm->bnd_name = calloc((size_t)nm->nbnd + 1, sizeof *nm->bnd_name);
        all = calloc((size_t)nm->nreg + (size_t)nm->nbnd + 1, sizeof *all);
        if (!nm->reg_name || !nm->bnd_name || !all)
            rc = NOF_ENOMEM;
    }
    int32_t nall = 0;
    for (int32_t i = 0; rc == 0 && i < nm->nreg; i++) {
        const nof_region_info *r = nof_mesh_region(m, nm->reg_id[i]);
        char fallback[40];
        snprintf(fallback, sizeof fallback, "region_%d", nm->reg_id[i]);
        nm->reg_name[i] = unique_name(r && r->name[0] ? r->name : fallback, all, nall);
        if (!nm->reg_name[i])
            rc = NOF_ENOMEM;
        else
            all[nall++] = nm->reg_name[i];
    }
    for (int32_t i = 0; rc == 0 && i < nm->nbnd; i++) {
        const nof_boundary_info *b = nof_mesh_boundary(m, nm->bnd_marker[i]);
        char fallback[40];
        snprintf(fallback, sizeof fallback, "boundary_%d", nm->bnd_marker[i]);
        nm->bnd_name[i] = unique_name(b && b->name[0] ? b->name : fallback, all, nall);
        if (!nm->bnd_name[i])
            rc = NOF_ENOMEM;
        else
            all[nall++] = nm->bnd_name[i];
    }
    free(ids);
    free(mk);
    free(all);
    if (rc) {
        io_names_free(nm);
        return nof_error_set(err, rc, "out of memory");
    }
    return 0;
}

void io_names_free(io_names *nm)
{
    for (int32_t i = 0; nm->reg_name && i < nm->nreg; i++)
        free(nm->reg_name[i]);
    for (int32_t i = 0; nm->bnd_name && i < nm->nbnd; i++)
        free(nm->bnd_name[i]);
    free(nm->reg_name);
    free(nm->bnd_name);
    free(nm->reg_id);
    free(nm->bnd_marker);
    memset(nm, 0, sizeof *nm);
}

static int find_sorted(const int32_t *a, int32_t n, int32_t v)
{
    int32_t lo = 0, hi = n - 1;
    while (lo <= hi) {
        int32_t mid = lo + (hi - lo) / 2;
        if (a[mid] == v)
            return mid;
        if (a[mid] < v)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

int io_names_reg_index(const io_names *nm, int32_t id)
{
    return find_sorted(nm->reg_id, nm->nreg, id);
}

int io_names_bnd_index(const io_names *nm, int32_t marker)
{
    return find_sorted(nm->bnd_marker, nm->nbnd, marker);
}

int nof_write_mesh(const nof_mesh *m, const char *path, const nof_write_options *opt,
                   nof_error *err)
{
    nof_write_options o;
    if (opt)
        o = *opt;
    else
        nof_write_options_init(&o);
    if (o.scale == 0)
        o.scale = 1.0;
    if (!(o.scale > 0) || o.scale > 1e300)
        return nof_error_set(err, NOF_EINVAL, "%s: scale must be positive and finite", path);
    if (o.svg_width <= 0)
        o.svg_width = 1000;
    if (m->dim != 2 && m->dim != 3)
        return nof_error_set(err, NOF_EINVAL, "%s: mesh dimension %d", path, m->dim);
    int rc;
    if (o.format == NOF_FMT_AUTO && (rc = nof_format_from_path(path, &o.format, err)))
        return rc;
    for (int32_t i = 0; i < o.nflags; i++) {
        char buf[200];
        if (!o.flags[i].name || !o.flags[i].values ||
            nof_physical_name(o.flags[i].name, buf, sizeof buf) != strlen(o.flags[i].name) ||
            strcmp(buf, o.flags[i].name) != 0 || strchr(buf, ':') || strchr(buf, '@'))
            return nof_error_set(err, NOF_EINVAL, "%s: flag array %d has no valid name", path,
                                 (int)i);
    }
    switch (o.format) {
    case NOF_FMT_MSH22: return io_write_msh(m, path, 0, &o, err);
    case NOF_FMT_MSH41: return io_write_msh(m, path, 1, &o, err);
    case NOF_FMT_VTU: return io_write_vtu(m, path, &o, err);
    case NOF_FMT_NODE: return io_write_node(m, path, &o, err);
    case NOF_FMT_SVG:
        if (m->dim != 2)
            return nof_error_set(err, NOF_EUNSUP, "%s: SVG output is 2D only", path);
        return io_write_svg(m, path, &o, err);
    default: return nof_error_set(err, NOF_EINVAL, "%s: unknown format %d", path, (int)o.format);
    }
}

int io_shape_nverts(int shape)
{
    static const int nv[] = {0, 2, 3, 4, 4, 6};
    return nv[shape];
}

static int cells_push(io_cells *c, int *cap, int *vcap, int shape, const nof_idx *v, int32_t tag,
                      int32_t src)
{
    int nv = io_shape_nverts(shape);
    if (c->n + 1 >= *cap) {
        int n = *cap ? *cap * 2 : 256;
        int32_t *s = nof_xrealloc_array(c->shape, (size_t)n, sizeof *s);
        if (s)
            c->shape = s;
        int32_t *t = s ? nof_xrealloc_array(c->tag, (size_t)n, sizeof *t) : NULL;
        if (t)
            c->tag = t;
        int32_t *r = t ? nof_xrealloc_array(c->src, (size_t)n, sizeof *r) : NULL;
        if (r)
            c->src = r;
        nof_idx *o = r ? nof_xrealloc_array(c->off, (size_t)n + 1, sizeof *o) : NULL;
        if (!o)
            return NOF_ENOMEM;
        c->off = o;
        *cap = n;
    }
    nof_idx at = c->off[c->n];
    if (at + nv > *vcap) {
        int n = *vcap ? *vcap * 2 : 1024;
        while (n < at + nv)
            n *= 2;
        nof_idx *vv = nof_xrealloc_array(c->verts, (size_t)n, sizeof *vv);
        if (!vv)
            return NOF_ENOMEM;
        c->verts = vv;
        *vcap = n;
    }
    memcpy(c->verts + at, v, sizeof *v * (size_t)nv);
    c->shape[c->n] = shape;
    c->tag[c->n] = tag;
    c->src[c->n] = src;
    c->off[++c->n] = at + nv;
    return 0;
}

int io_cells_build(const nof_mesh *m, int keep_quads, io_cells *c, const char *path, nof_error *err)
{
    memset(c, 0, sizeof *c);
    int cap = 0, vcap = 0, rc = 0;
    c->off = calloc(1, sizeof *c->off);
    if (!c->off)
        return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    int d = m->dim;
    for (nof_idx j = 0; j < m->nb && rc == 0; j++)
        if (m->bmarker[j] != NOF_NONE)
            rc = cells_push(c, &cap, &vcap, d == 2 ? IO_LINE : IO_TRI, m->bverts + (size_t)d * j,
                            m->bmarker[j], -1 - j);
    c->nbnd = c->n;
    for (nof_idx t = 0; t < m->ne && rc == 0; t++)
        rc = cells_push(c, &cap, &vcap, d == 2 ? IO_TRI : IO_TET, m->elem + (size_t)(d + 1) * t,
                        m->eregion[t], t);
    nof_idx *split = NULL;
    int scap = 0;
    for (nof_idx k = 0; k < m->ncell && rc == 0; k++) {
        nof_idx nv = m->cell_off[k + 1] - m->cell_off[k];
        const nof_idx *v = m->cell_verts + m->cell_off[k];
        int32_t src = m->ne + k;
        if (keep_quads && d == 2 && nv == 4) {
            rc = cells_push(c, &cap, &vcap, IO_QUAD, v, m->cell_region[k], src);
            continue;
        }
        if (keep_quads && d == 3 && nv == 6 && m->cell_kind[k] == NOF_CELL_PRISM) {
            rc = cells_push(c, &cap, &vcap, IO_PRISM, v, m->cell_region[k], src);
            continue;
        }
        int ns = 0;
        rc = io_split_cell(m, k, &split, &scap, &ns);
        if (rc == NOF_ENOMEM)
            break;
        if (rc) {
            rc = nof_error_set(err, rc, "%s: cell %d cannot be split into simplices", path, (int)k);
            break;
        }
        for (int i = 0; i < ns && rc == 0; i++)
            rc = cells_push(c, &cap, &vcap, d == 2 ? IO_TRI : IO_TET, split + (d + 1) * i,
                            m->cell_region[k], src);
    }
    free(split);
    if (rc) {
        io_cells_free(c);
        return nof_error_set(err, rc, "%s: out of memory", path);
    }
    return 0;
}

void io_cells_free(io_cells *c)
{
    free(c->shape);
    free(c->off);
    free(c->verts);
    free(c->tag);
    free(c->src);
    memset(c, 0, sizeof *c);
}

int io_cells_positive_tags(const io_cells *c, const char *path, nof_error *err)
{
    for (int32_t i = 0; i < c->n; i++)
        if (c->tag[i] <= 0)
            return nof_error_set(err, NOF_EINVAL,
                                 "%s: %s %d has %s %d; Gmsh needs positive physical tags", path,
                                 i < c->nbnd ? "boundary entity" : "element",
                                 i < c->nbnd ? (int)(-1 - c->src[i]) : (int)c->src[i],
                                 i < c->nbnd ? "marker" : "region", (int)c->tag[i]);
    return 0;
}

void io_cells_orient(io_cells *c, const nof_mesh *m, int conv)
{
    if (m->dim != 3)
        return;
    for (int32_t e = 0; e < c->n; e++) {
        nof_idx *v = c->verts + c->off[e];
        if (c->shape[e] != IO_TET && c->shape[e] != IO_PRISM)
            continue;
        double o = nof_orient3d(m->xyz + 3 * (size_t)v[0], m->xyz + 3 * (size_t)v[1],
                                m->xyz + 3 * (size_t)v[2], m->xyz + 3 * (size_t)v[3]);
        int want_positive = c->shape[e] == IO_PRISM && conv == IO_CONV_VTK;
        if ((want_positive && o < 0) || (!want_positive && o > 0)) {
            nof_idx x = v[1];
            v[1] = v[2];
            v[2] = x;
            if (c->shape[e] == IO_PRISM) {
                x = v[4];
                v[4] = v[5];
                v[5] = x;
            }
        }
    }
}
