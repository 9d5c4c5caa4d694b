/* Gmsh .msh ASCII: writer of 2.2 (as DEVSIM's create_gmsh_mesh reads it) and 4.1 (with
 * $Entities, so Gmsh and meshio keep the physical groups); reader of both. */
#include "io/io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "predicates/predicates.h"

static int gmsh_type(int shape)
{
    static const int t[] = {0, 1, 2, 3, 4, 6};
    return t[shape];
}

/* "%.17g %.17g %.17g" of point i (z = 0 in 2D) */
static void write_xyz(io_wbuf *w, const nof_mesh *m, nof_idx i, double s)
{
    const double *x = m->xyz + (size_t)m->dim * i;
    char *p = io_fmt_g17(io_wbuf_room(w), x[0] * s);
    *p++ = ' ';
    w->p = p;
    p = io_fmt_g17(io_wbuf_room(w), x[1] * s);
    *p++ = ' ';
    w->p = p;
    w->p = io_fmt_g17(io_wbuf_room(w), m->dim == 3 ? x[2] * s : 0.0);
}

/* " %d" of each vertex of element e, 1-based, then the end of the line */
static void write_elem_verts(io_wbuf *w, const io_cells *c, int32_t e)
{
    for (nof_idx k = c->off[e]; k < c->off[e + 1]; k++) {
        char *p = io_wbuf_room(w);
        *p++ = ' ';
        w->p = io_fmt_int(p, (long long)c->verts[k] + 1);
    }
    io_wbuf_char(w, '\n');
}

static void write_physical_names(FILE *f, const nof_mesh *m, const io_names *nm)
{
    fprintf(f, "$PhysicalNames\n%d\n", (int)(nm->nreg + nm->nbnd));
    for (int32_t i = 0; i < nm->nbnd; i++)
        fprintf(f, "%d %d \"%s\"\n", m->dim - 1, (int)nm->bnd_marker[i], nm->bnd_name[i]);
    for (int32_t i = 0; i < nm->nreg; i++)
        fprintf(f, "%d %d \"%s\"\n", m->dim, (int)nm->reg_id[i], nm->reg_name[i]);
    fprintf(f, "$EndPhysicalNames\n");
}

static void write_msh22(FILE *f, const nof_mesh *m, const io_cells *c, const io_names *nm, double s)
{
    fprintf(f, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
    write_physical_names(f, m, nm);
    fprintf(f, "$Nodes\n%d\n", (int)m->np);
    io_wbuf w;
    io_wbuf_init(&w, f);
    for (nof_idx i = 0; i < m->np; i++) {
        char *p = io_fmt_int(io_wbuf_room(&w), (long long)i + 1);
        *p++ = ' ';
        w.p = p;
        write_xyz(&w, m, i, s);
        io_wbuf_char(&w, '\n');
    }
    io_wbuf_flush(&w);
    fprintf(f, "$EndNodes\n$Elements\n%d\n", (int)c->n);
    for (int32_t e = 0; e < c->n; e++) {
        /* "%d %d 2 %d %d": number, type, tags physical and elementary (the same group) */
        char *p = io_fmt_int(io_wbuf_room(&w), (long long)e + 1);
        *p++ = ' ';
        p = io_fmt_int(p, gmsh_type(c->shape[e]));
        memcpy(p, " 2 ", 3);
        p = io_fmt_int(p + 3, c->tag[e]);
        *p++ = ' ';
        w.p = io_fmt_int(p, c->tag[e]);
        write_elem_verts(&w, c, e);
    }
    io_wbuf_flush(&w);
    fprintf(f, "$EndElements\n");
}

typedef struct msh_order {
    int32_t group; /* boundary groups 0..nbnd-1, then region groups */
    int32_t shape;
    int32_t e;
} msh_order;

static int order_cmp(const void *a, const void *b)
{
    const msh_order *p = a, *q = b;
    if (p->group != q->group)
        return p->group < q->group ? -1 : 1;
    if (p->shape != q->shape)
        return p->shape < q->shape ? -1 : 1;
    return (p->e > q->e) - (p->e < q->e);
}

static int write_msh41(FILE *f, const nof_mesh *m, const io_cells *c, const io_names *nm, double s)
{
    int d = m->dim;
    int32_t ngroups = nm->nbnd + nm->nreg;
    /* elements in blocks of one (group, shape), each block in mesh order */
    msh_order *ord = nof_xrealloc_array(NULL, (size_t)c->n, sizeof *ord);
    double *box = nof_xrealloc_array(NULL, (size_t)ngroups * 6, sizeof *box);
    if (!ord || !box) {
        free(ord);
        free(box);
        return NOF_ENOMEM;
    }
    for (int32_t g = 0; g < ngroups; g++)
        for (int k = 0; k < 3; k++) {
            box[6 * g + k] = HUGE_VAL;
            box[6 * g + 3 + k] = -HUGE_VAL;
        }
    for (int32_t e = 0; e < c->n; e++) {
        int32_t g = e < c->nbnd ? io_names_bnd_index(nm, c->tag[e])
                                : nm->nbnd + io_names_reg_index(nm, c->tag[e]);
        ord[e] = (msh_order){g, c->shape[e], e};
        for (nof_idx k = c->off[e]; k < c->off[e + 1]; k++)
            for (int a = 0; a < 3; a++) {
                double x = a < d ? m->xyz[(size_t)d * c->verts[k] + a] * s : 0;
                box[6 * g + a] = fmin(box[6 * g + a], x);
                box[6 * g + 3 + a] = fmax(box[6 * g + 3 + a], x);
            }
    }
    qsort(ord, (size_t)c->n, sizeof *ord, order_cmp);

    fprintf(f, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    write_physical_names(f, m, nm);
    /* one model entity per physical group: entity tag = physical tag */
    int nreg_ent = nm->nreg ? nm->nreg : 1;
    fprintf(f, "$Entities\n0 %d %d %d\n", d == 2 ? (int)nm->nbnd : 0,
            d == 2 ? nreg_ent : (int)nm->nbnd, d == 3 ? nreg_ent : 0);
    for (int32_t g = 0; g < ngroups; g++) {
        const double *b = box + 6 * g;
        int32_t tag = g < nm->nbnd ? nm->bnd_marker[g] : nm->reg_id[g - nm->nbnd];
        fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g 1 %d 0\n", (int)tag, b[0], b[1], b[2],
                b[3], b[4], b[5], (int)tag);
    }
    if (nm->nreg == 0)
        fprintf(f, "1 0 0 0 0 0 0 0 0\n");
    fprintf(f, "$EndEntities\n");
    /* all nodes in one block, classified on the first region's entity */
    int node_ent = nm->nreg ? nm->reg_id[0] : 1;
    fprintf(f, "$Nodes\n%d %d %d %d\n", m->np ? 1 : 0, (int)m->np, m->np ? 1 : 0, (int)m->np);
    if (m->np) {
        fprintf(f, "%d %d 0 %d\n", d, node_ent, (int)m->np);
        io_wbuf w;
        io_wbuf_init(&w, f);
        for (nof_idx i = 0; i < m->np; i++) {
            char *p = io_fmt_int(io_wbuf_room(&w), (long long)i + 1);
            *p++ = '\n';
            w.p = p;
        }
        for (nof_idx i = 0; i < m->np; i++) {
            write_xyz(&w, m, i, s);
            io_wbuf_char(&w, '\n');
        }
        io_wbuf_flush(&w);
    }
    fprintf(f, "$EndNodes\n");
    int nblocks = 0;
    for (int32_t i = 0; i < c->n; i++)
        nblocks += i == 0 || ord[i].group != ord[i - 1].group || ord[i].shape != ord[i - 1].shape;
    fprintf(f, "$Elements\n%d %d %d %d\n", nblocks, (int)c->n, c->n ? 1 : 0, (int)c->n);
    for (int32_t i = 0; i < c->n;) {
        int32_t j = i;
        while (j < c->n && ord[j].group == ord[i].group && ord[j].shape == ord[i].shape)
            j++;
        int32_t g = ord[i].group;
        int32_t tag = g < nm->nbnd ? nm->bnd_marker[g] : nm->reg_id[g - nm->nbnd];
        fprintf(f, "%d %d %d %d\n", g < nm->nbnd ? d - 1 : d, (int)tag, gmsh_type(ord[i].shape),
                (int)(j - i));
        io_wbuf w;
        io_wbuf_init(&w, f);
        for (int32_t k = i; k < j; k++) {
            w.p = io_fmt_int(io_wbuf_room(&w), (long long)k + 1);
            write_elem_verts(&w, c, ord[k].e);
        }
        io_wbuf_flush(&w);
        i = j;
    }
    fprintf(f, "$EndElements\n");
    free(ord);
    free(box);
    return 0;
}

int io_write_msh(const nof_mesh *m, const char *path, int version41, const nof_write_options *o,
                 nof_error *err)
{
    io_cells c;
    io_names nm;
    io_out out;
    int rc = io_cells_build(m, version41 ? o->keep_quads : 0, &c, path, err);
    if (rc)
        return rc;
    if ((rc = io_cells_positive_tags(&c, path, err)) || (rc = io_names_build(m, &nm, err))) {
        io_cells_free(&c);
        return rc;
    }
    io_cells_orient(&c, m, IO_CONV_GMSH);
    rc = io_out_open(&out, path, err);
    if (rc == 0) {
        if (version41)
            rc = write_msh41(out.f, m, &c, &nm, o->scale);
        else
            write_msh22(out.f, m, &c, &nm, o->scale);
        if (rc) {
            io_out_abort(&out, 1);
            rc = nof_error_set(err, rc, "%s: out of memory", path);
        } else {
            rc = io_out_commit(&out, 1, err);
        }
    }
    io_names_free(&nm);
    io_cells_free(&c);
    return rc;
}

/* ------------------------------------------------------------------ reader ---- */

typedef struct msh_elem {
    int32_t type; /* Gmsh element type */
    int32_t phys;
    int32_t nv;
    long v[6]; /* node tags */
} msh_elem;

typedef struct msh_data {
    long *node_tag;
    double *node_xyz;
    size_t nnodes, node_cap;
    msh_elem *el;
    size_t nel, el_cap;
    struct {
        int dim;
        long tag;
        char *name;
    } * names;
    size_t nnames;
    struct {
        int dim;
        long tag;
        long phys;
    } * ent;
    size_t nent;
} msh_data;

static void msh_data_free(msh_data *d)
{
    free(d->node_tag);
    free(d->node_xyz);
    free(d->el);
    for (size_t i = 0; i < d->nnames; i++)
        free(d->names[i].name);
    free(d->names);
    free(d->ent);
}

static int type_nverts(long type)
{
    switch (type) {
    case 15: return 1;
    case 1: return 2;
    case 2: return 3;
    case 3: return 4;
    case 4: return 4;
    case 6: return 6;
    default: return -1;
    }
}

static int type_dim(long type)
{
    switch (type) {
    case 15: return 0;
    case 1: return 1;
    case 2:
    case 3: return 2;
    default: return 3;
    }
}

static int add_node(io_lines *L, msh_data *d, long tag, nof_error *err)
{
    if (d->nnodes == d->node_cap) {
        size_t n = d->node_cap ? d->node_cap * 2 : 1024;
        long *t = nof_xrealloc_array(d->node_tag, n, sizeof *t);
        if (t)
            d->node_tag = t;
        double *x = t ? nof_xrealloc_array(d->node_xyz, n * 3, sizeof *x) : NULL;
        if (!x)
            return io_fail(L, err, NOF_ENOMEM, "out of memory");
        d->node_xyz = x;
        d->node_cap = n;
    }
    int rc;
    for (int k = 0; k < 3; k++) {
        char what[48];
        snprintf(what, sizeof what, "coordinate %c of node %ld", "xyz"[k], tag);
        if ((rc = io_real(L, &d->node_xyz[3 * d->nnodes + k], what, err)))
            return rc;
    }
    d->node_tag[d->nnodes++] = tag;
    return 0;
}

static int add_elem(io_lines *L, msh_data *d, long type, long phys, nof_error *err)
{
    int nv = type_nverts(type);
    if (nv < 0)
        return io_fail(L, err, NOF_EUNSUP,
                       "element type %ld is not supported (only points, "
                       "lines, triangles, quadrangles, tetrahedra, prisms)",
                       type);
    if (d->nel == d->el_cap) {
        size_t n = d->el_cap ? d->el_cap * 2 : 1024;
        msh_elem *e = nof_xrealloc_array(d->el, n, sizeof *e);
        if (!e)
            return io_fail(L, err, NOF_ENOMEM, "out of memory");
        d->el = e;
        d->el_cap = n;
    }
    msh_elem *e = &d->el[d->nel];
    e->type = (int32_t)type;
    e->phys = (int32_t)phys;
    e->nv = nv;
    int rc;
    for (int k = 0; k < nv; k++)
        if ((rc = io_int(L, &e->v[k], "node tag", err)))
            return rc;
    if ((rc = io_end_of_line(L, err)))
        return rc;
    d->nel++;
    return 0;
}

static int read_names(io_lines *L, msh_data *d, nof_error *err)
{
    long n;
    int rc;
    if ((rc = io_need_line(L, "the number of physical names", err)) ||
        (rc = io_int(L, &n, "number of physical names", err)))
        return rc;
    if (n < 0)
        return io_fail(L, err, NOF_EPARSE, "negative count");
    d->names = calloc((size_t)n + 1, sizeof *d->names);
    if (!d->names)
        return io_fail(L, err, NOF_ENOMEM, "out of memory");
    for (long i = 0; i < n; i++) {
        long dim, tag;
        if ((rc = io_need_line(L, "a physical name", err)) ||
            (rc = io_int(L, &dim, "dimension", err)) || (rc = io_int(L, &tag, "tag", err)))
            return rc;
        io_has_token(L);
        char *q1 = strchr(L->cur, '"'), *q2 = q1 ? strchr(q1 + 1, '"') : NULL;
        if (!q1 || !q2)
            return io_fail(L, err, NOF_EPARSE, "physical name is not quoted");
        *q2 = '\0';
        d->names[i].dim = (int)dim;
        d->names[i].tag = tag;
        d->names[i].name = nof_strdup(q1 + 1);
        d->nnames++;
        if (!d->names[i].name)
            return io_fail(L, err, NOF_ENOMEM, "out of memory");
    }
    return 0;
}

static int read_entities(io_lines *L, msh_data *d, nof_error *err)
{
    long cnt[4];
    int rc;
    if ((rc = io_need_line(L, "the entity counts", err)))
        return rc;
    for (int k = 0; k < 4; k++)
        if ((rc = io_int(L, &cnt[k], "entity count", err)))
            return rc;
    long total = cnt[0] + cnt[1] + cnt[2] + cnt[3];
    if (cnt[0] < 0 || cnt[1] < 0 || cnt[2] < 0 || cnt[3] < 0)
        return io_fail(L, err, NOF_EPARSE, "negative count");
    d->ent = calloc((size_t)total + 1, sizeof *d->ent);
    if (!d->ent)
        return io_fail(L, err, NOF_ENOMEM, "out of memory");
    for (int dim = 0; dim < 4; dim++)
        for (long i = 0; i < cnt[dim]; i++) {
            long tag, nphys, phys = 0;
            double x;
            if ((rc = io_need_line(L, "an entity", err)) ||
                (rc = io_int(L, &tag, "entity tag", err)))
                return rc;
            for (int k = 0; k < (dim == 0 ? 3 : 6); k++)
                if ((rc = io_real(L, &x, "bounding box", err)))
                    return rc;
            if ((rc = io_int(L, &nphys, "number of physical tags", err)))
                return rc;
            for (long k = 0; k < nphys; k++) {
                long p;
                if ((rc = io_int(L, &p, "physical tag", err)))
                    return rc;
                if (k == 0)
                    phys = p;
            }
            d->ent[d->nent].dim = dim;
            d->ent[d->nent].tag = tag;
            d->ent[d->nent].phys = phys;
            d->nent++;
        }
    return 0;
}

static long entity_phys(const msh_data *d, int dim, long tag)
{
    for (size_t i = 0; i < d->nent; i++)
        if (d->ent[i].dim == dim && d->ent[i].tag == tag)
            return d->ent[i].phys;
    return 0;
}

static int read_nodes22(io_lines *L, msh_data *d, nof_error *err)
{
    long n;
    int rc;
    if ((rc = io_need_line(L, "the number of nodes", err)) ||
        (rc = io_int(L, &n, "number of nodes", err)))
        return rc;
    for (long i = 0; i < n; i++) {
        long tag;
        if ((rc = io_need_line(L, "a node", err)) || (rc = io_int(L, &tag, "node tag", err)) ||
            (rc = add_node(L, d, tag, err)) || (rc = io_end_of_line(L, err)))
            return rc;
    }
    return 0;
}

static int read_nodes41(io_lines *L, msh_data *d, nof_error *err)
{
    long nb, n, lo, hi;
    int rc;
    if ((rc = io_need_line(L, "the node header", err)) ||
        (rc = io_int(L, &nb, "number of node blocks", err)) ||
        (rc = io_int(L, &n, "number of nodes", err)) || (rc = io_int(L, &lo, "tag", err)) ||
        (rc = io_int(L, &hi, "tag", err)))
        return rc;
    long *tags = NULL;
    for (long b = 0; b < nb; b++) {
        long edim, etag, param, cnt;
        if ((rc = io_need_line(L, "a node block", err)) ||
            (rc = io_int(L, &edim, "entity dimension", err)) ||
            (rc = io_int(L, &etag, "entity tag", err)) ||
            (rc = io_int(L, &param, "parametric flag", err)) ||
            (rc = io_int(L, &cnt, "number of nodes", err)))
            break;
        if (param) {
            rc = io_fail(L, err, NOF_EUNSUP, "parametric nodes are not supported");
            break;
        }
        long *t = nof_xrealloc_array(tags, (size_t)cnt, sizeof *t);
        if (!t) {
            rc = io_fail(L, err, NOF_ENOMEM, "out of memory");
            break;
        }
        tags = t;
        for (long i = 0; i < cnt && rc == 0; i++)
            if (!(rc = io_need_line(L, "a node tag", err)))
                rc = io_int(L, &tags[i], "node tag", err);
        for (long i = 0; i < cnt && rc == 0; i++)
            if (!(rc = io_need_line(L, "node coordinates", err)) &&
                !(rc = add_node(L, d, tags[i], err)))
                rc = io_end_of_line(L, err);
        if (rc)
            break;
    }
    free(tags);
    return rc;
}

static int read_elements22(io_lines *L, msh_data *d, nof_error *err)
{
    long n;
    int rc;
    if ((rc = io_need_line(L, "the number of elements", err)) ||
        (rc = io_int(L, &n, "number of elements", err)))
        return rc;
    for (long i = 0; i < n; i++) {
        long id, type, ntags, phys = 0, t;
        if ((rc = io_need_line(L, "an element", err)) ||
            (rc = io_int(L, &id, "element tag", err)) ||
            (rc = io_int(L, &type, "element type", err)) ||
            (rc = io_int(L, &ntags, "number of tags", err)))
            return rc;
        for (long k = 0; k < ntags; k++) {
            if ((rc = io_int(L, &t, "tag", err)))
                return rc;
            if (k == 0)
                phys = t;
        }
        if ((rc = add_elem(L, d, type, phys, err)))
            return rc;
    }
    return 0;
}

static int read_elements41(io_lines *L, msh_data *d, nof_error *err)
{
    long nb, n, lo, hi;
    int rc;
    if ((rc = io_need_line(L, "the element header", err)) ||
        (rc = io_int(L, &nb, "number of element blocks", err)) ||
        (rc = io_int(L, &n, "number of elements", err)) || (rc = io_int(L, &lo, "tag", err)) ||
        (rc = io_int(L, &hi, "tag", err)))
        return rc;
    for (long b = 0; b < nb; b++) {
        long edim, etag, type, cnt;
        if ((rc = io_need_line(L, "an element block", err)) ||
            (rc = io_int(L, &edim, "entity dimension", err)) ||
            (rc = io_int(L, &etag, "entity tag", err)) ||
            (rc = io_int(L, &type, "element type", err)) ||
            (rc = io_int(L, &cnt, "number of elements", err)))
            return rc;
        long phys = entity_phys(d, (int)edim, etag);
        for (long i = 0; i < cnt; i++) {
            long id;
            if ((rc = io_need_line(L, "an element", err)) ||
                (rc = io_int(L, &id, "element tag", err)) || (rc = add_elem(L, d, type, phys, err)))
                return rc;
        }
    }
    return 0;
}

typedef struct tag_index {
    long tag;
    nof_idx i;
} tag_index;

static int tag_cmp(const void *a, const void *b)
{
    const tag_index *p = a, *q = b;
    return (p->tag > q->tag) - (p->tag < q->tag);
}

static int build_mesh(const char *path, msh_data *d, nof_mesh **out, nof_error *err)
{
    int maxdim = 0;
    for (size_t e = 0; e < d->nel; e++)
        if (type_dim(d->el[e].type) > maxdim)
            maxdim = type_dim(d->el[e].type);
    if (maxdim < 2)
        return nof_error_set(err, NOF_EUNSUP, "%s: no triangles or tetrahedra", path);
    if (maxdim == 2)
        for (size_t i = 0; i < d->nnodes; i++)
            if (d->node_xyz[3 * i + 2] != 0)
                return nof_error_set(err, NOF_EUNSUP, "%s: a 2D mesh must have z = 0 (node %ld)",
                                     path, d->node_tag[i]);
    tag_index *ti = nof_xrealloc_array(NULL, d->nnodes, sizeof *ti);
    nof_mesh *m = nof_mesh_new(maxdim);
    int rc = 0;
    if (!ti || !m || nof_mesh_reserve(m, (nof_idx)d->nnodes, 0, (nof_idx)d->nel, 0, 0)) {
        rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    for (size_t i = 0; i < d->nnodes; i++) {
        double x[3] = {d->node_xyz[3 * i], d->node_xyz[3 * i + 1], d->node_xyz[3 * i + 2]};
        nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL);
        ti[i] = (tag_index){d->node_tag[i], (nof_idx)i};
    }
    qsort(ti, d->nnodes, sizeof *ti, tag_cmp);
    for (size_t i = 1; i < d->nnodes; i++)
        if (ti[i].tag == ti[i - 1].tag) {
            rc = nof_error_set(err, NOF_EPARSE, "%s: node tag %ld appears twice", path, ti[i].tag);
            goto done;
        }
    for (size_t e = 0; e < d->nel && rc == 0; e++) {
        msh_elem *el = &d->el[e];
        int ed = type_dim(el->type);
        if (ed < maxdim - 1)
            continue; /* points, and lines in 3D */
        nof_idx v[6];
        for (int k = 0; k < el->nv; k++) {
            tag_index key = {el->v[k], 0}, *hit;
            hit = bsearch(&key, ti, d->nnodes, sizeof *ti, tag_cmp);
            if (!hit) {
                rc = nof_error_set(err, NOF_EPARSE, "%s: element %zu uses unknown node %ld", path,
                                   e + 1, el->v[k]);
                goto done;
            }
            v[k] = hit->i;
        }
        if (ed == maxdim - 1) {
            if (el->type == 3) {
                rc = nof_error_set(err, NOF_EUNSUP,
                                   "%s: quadrangle boundary faces are not "
                                   "supported",
                                   path);
                goto done;
            }
            rc = nof_mesh_add_boundary(m, v, el->phys, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY, NULL);
        } else if (el->type == 2 || el->type == 4) {
            rc = nof_mesh_add_element(m, v, el->phys, NULL);
        } else {
            if (el->type == 3 && nof_orient2d(m->xyz + 2 * (size_t)v[0], m->xyz + 2 * (size_t)v[1],
                                              m->xyz + 2 * (size_t)v[2]) < 0) {
                nof_idx x = v[1];
                v[1] = v[3];
                v[3] = x;
            }
            if (el->type == 6)
                io_orient_prism(m, v);
            rc = nof_mesh_add_cell(m, v, el->nv, el->phys,
                                   el->type == 3 ? NOF_CELL_POLYGON : NOF_CELL_PRISM, NULL);
        }
        if (rc)
            rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    if (rc == 0)
        for (size_t i = 0; i < (size_t)m->nb * (size_t)m->dim; i++)
            m->pflags[m->bverts[i]] |= NOF_PF_BOUNDARY;
    for (size_t i = 0; i < d->nnames && rc == 0; i++) {
        if (d->names[i].dim == maxdim)
            rc = nof_mesh_add_region(m, (int32_t)d->names[i].tag, d->names[i].name, "");
        else if (d->names[i].dim == maxdim - 1)
            rc = nof_mesh_add_boundary_info(m, (int32_t)d->names[i].tag, d->names[i].name,
                                            NOF_BK_UNKNOWN);
        if (rc)
            rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    if (rc == 0)
        rc = io_orient_elements(m, path, err);
done:
    free(ti);
    if (rc) {
        nof_mesh_free(m);
        return rc;
    }
    *out = m;
    return 0;
}

int io_read_msh(const char *path, nof_mesh **out, nof_error *err)
{
    io_lines L;
    int rc = io_lines_open(&L, path, err);
    if (rc)
        return rc;
    L.keep_hash = 1;
    msh_data d;
    memset(&d, 0, sizeof d);
    int v41 = -1, have_nodes = 0, have_elems = 0;
    while (rc == 0 && io_next_line(&L)) {
        char sec[64];
        if (sscanf(L.cur, "$%63s", sec) != 1) {
            rc = io_fail(&L, err, NOF_EPARSE, "expected a $Section");
            break;
        }
        if (strcmp(sec, "MeshFormat") == 0) {
            double ver;
            long ft, ds;
            if ((rc = io_need_line(&L, "the format line", err)) ||
                (rc = io_real(&L, &ver, "format version", err)) ||
                (rc = io_int(&L, &ft, "file type", err)) ||
                (rc = io_int(&L, &ds, "data size", err)))
                break;
            if (ft != 0) {
                rc = io_fail(&L, err, NOF_EUNSUP, "binary .msh is not supported");
                break;
            }
            if (ver >= 2 && ver < 3)
                v41 = 0;
            else if (ver == 4.1)
                v41 = 1;
            else {
                rc = io_fail(&L, err, NOF_EUNSUP, "msh version %g: only 2.x and 4.1", ver);
                break;
            }
        } else if (v41 < 0) {
            rc = io_fail(&L, err, NOF_EPARSE, "$MeshFormat must come first");
            break;
        } else if (strcmp(sec, "PhysicalNames") == 0) {
            rc = read_names(&L, &d, err);
        } else if (strcmp(sec, "Entities") == 0 && v41) {
            rc = read_entities(&L, &d, err);
        } else if (strcmp(sec, "Nodes") == 0) {
            rc = v41 ? read_nodes41(&L, &d, err) : read_nodes22(&L, &d, err);
            have_nodes = 1;
        } else if (strcmp(sec, "Elements") == 0) {
            rc = v41 ? read_elements41(&L, &d, err) : read_elements22(&L, &d, err);
            have_elems = 1;
        }
        /* skip to the end of the section (all of an unknown one) */
        char end[80];
        snprintf(end, sizeof end, "$End%s", sec);
        while (rc == 0) {
            if (!io_next_line(&L)) {
                rc = io_fail(&L, err, NOF_EPARSE, "missing %s", end);
                break;
            }
            if (strncmp(L.cur, end, strlen(end)) == 0)
                break;
            if (strcmp(sec, "MeshFormat") && strcmp(sec, "Nodes") && strcmp(sec, "Elements") &&
                strcmp(sec, "PhysicalNames") && strcmp(sec, "Entities"))
                continue;
            rc = io_fail(&L, err, NOF_EPARSE, "expected %s", end);
        }
    }
    if (rc == 0 && (!have_nodes || !have_elems))
        rc = nof_error_set(err, NOF_EPARSE, "%s: no $Nodes or $Elements section", path);
    if (rc == 0)
        rc = build_mesh(path, &d, out, err);
    msh_data_free(&d);
    io_lines_close(&L);
    return rc;
}
