/* Geometry input: Triangle .poly (2D PSLG), TetGen .poly (3D PLC), .node (+ .ele), and
 * the sidecar; see nof_read_geometry in io.h. */
#include "io/io_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "predicates/predicates.h"
#include "util/parallel.h"

int io_push_line(int **arr, int *cap, int at, int line)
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

int io_oom(const char *path, nof_error *err)
{
    return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
}

/* Skips blank and comment lines as io_next_line does; *lines counts them. */
static const char *skip_blank_lines(const char *p, int *lines)
{
    for (;;) {
        const char *q = p;
        while (*q == ' ' || *q == '\t' || *q == '\r')
            q++;
        if (*q == '#')
            while (*q && *q != '\n')
                q++;
        if (*q != '\n')
            return p;
        p = q + 1;
        (*lines)++;
    }
}

/* One vertex line "id x y [z] [attributes] [marker]" of plain numbers at p, straight from
 * the buffer: the position after its newline, with the coordinates in x; NULL for
 * anything else, which the general code then reads (and reports) as before.  Separators,
 * '\r' and a trailing comment are taken as io_next_line and io_real take them, and the
 * values are io_strtod's, so the result is the general code's.  Nothing is written to
 * the buffer (a mapped file stays shared with the page cache) or anywhere else, so
 * threads can read lines in parallel. */
static const char *vertex_line(const char *p, long want_id, int dim, long nextra, double *x)
{
    while (*p == ' ' || *p == '\t')
        p++;
    long id = 0;
    int nd = 0;
    for (; *p >= '0' && *p <= '9' && nd < 10; p++, nd++)
        id = 10 * id + (*p - '0');
    if (nd == 0 || id != want_id)
        return NULL;
    for (long k = 0; k < dim + nextra; k++) {
        if (*p != ' ' && *p != '\t' && *p != ',' && *p != '\r')
            return NULL;
        while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r')
            p++;
        /* a token strtod would read past whitespace from ('\v', '\f') is not plain */
        if (!((*p >= '0' && *p <= '9') || *p == '-' || *p == '+' || *p == '.'))
            return NULL;
        char *end;
        double v = io_strtod(p, &end);
        if (end == p || !isfinite(v))
            return NULL;
        p = end;
        if (k < dim)
            x[k] = v;
    }
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r')
        p++;
    if (*p == '#')
        while (*p && *p != '\n')
            p++;
    if (*p == '\n')
        return p + 1;
    return *p == '\0' ? p : NULL;
}

/* vertex_line at L's position after any blank lines; on success L is advanced exactly
 * as io_next_line would have, else untouched. */
static int node_line_fast(io_lines *L, long want_id, int dim, long nextra, double *x)
{
    int lines = 1;
    const char *p = skip_blank_lines(L->buf + L->pos, &lines);
    const char *q = vertex_line(p, want_id, dim, nextra, x);
    if (!q)
        return 0;
    L->pos = (size_t)(q - L->buf);
    L->lineno += lines;
    L->line = L->cur = NULL;
    return 1;
}

static void set_input_point(nof_mesh *m, nof_idx i, const double *x)
{
    memcpy(m->xyz + (size_t)m->dim * i, x, sizeof *x * (size_t)m->dim);
    m->layer[i] = NOF_LAYER_NONE;
    m->parent[i] = NOF_NONE;
    m->pflags[i] = NOF_PF_INPUT;
}

/* Vertices first .. first+count-1, one per line from p, no blank or comment line between
 * (the layout every writer produces).  Both halves of a large section run at once. */
typedef struct node_chunk {
    const char *p;  /* in: first line; out: after the last one, NULL when not plain */
    long first, count, base, nextra;
    int lineno;     /* line of vertex `first` */
    nof_mesh *m;    /* reserved for all vertices; np is set by the caller */
    int *vline;
} node_chunk;

static void *read_node_chunk(void *arg)
{
    node_chunk *c = arg;
    const char *p = c->p;
    for (long i = c->first; i < c->first + c->count && p; i++) {
        double x[3];
        p = vertex_line(p, c->base + i, c->m->dim, c->nextra, x);
        if (p) {
            set_input_point(c->m, (nof_idx)i, x);
            c->vline[i] = c->lineno + (int)(i - c->first);
        }
    }
    c->p = p;
    return NULL;
}

/* Vertices 1 .. n-1 (vertex 0 is current) in two threads, the file split at the line
 * nearest its middle.  1 when every line was a plain vertex line, with m->np = n and L
 * after the last one; 0 otherwise, with L untouched, for the line-by-line code (whose
 * results are the same: vertex_line is its fast path). */
static int read_nodes_parallel(io_lines *L, nof_mesh *m, long base, long n, long nextra, int *vline)
{
    const char *start = L->buf + L->pos, *end = L->buf + L->len;
    if (n < IO_PARALLEL_MIN || end - start < 2)
        return 0;
    const char *mid = memchr(start + (end - start) / 2, '\n', (size_t)(end - start) / 2);
    if (!mid)
        return 0;
    mid++;
    long before = 0; /* lines before mid: vertices 1 .. before if the layout is plain */
    for (const char *q = start; (q = memchr(q, '\n', (size_t)(mid - q))) != NULL; q++)
        before++;
    if (before >= n - 1)
        return 0; /* the middle is past the vertices (a .poly with long sections after) */
    node_chunk c[2] = {
        {start, 1, before, base, nextra, L->lineno + 1, m, vline},
        {mid, 1 + before, n - 1 - before, base, nextra, L->lineno + 1 + (int)before, m, vline},
    };
    nof_run_pair(read_node_chunk, &c[0], &c[1]);
    if (c[0].p != mid || !c[1].p)
        return 0;
    m->np = (nof_idx)n;
    L->pos = (size_t)(c[1].p - L->buf);
    L->lineno += (int)(n - 1);
    L->line = L->cur = NULL;
    return 1;
}

/* Node header "N dim nattr nmark" (header already current) and N node lines.  *base is the
 * first index (0 or 1); *dim_out the dimension.  The mesh is created here. */
static int read_nodes(io_lines *L, nof_mesh **mp, long *base, io_geom_lines *gl, nof_error *err,
                      long *count_out, int want_dim)
{
    long n, dim, nattr = 0, nmark = 0;
    int rc;
    if ((rc = io_int(L, &n, "number of vertices", err)) || (rc = io_int(L, &dim, "dimension", err)))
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
            return io_oom(L->path, err);
    }
    nof_mesh *m = *mp;
    gl->vert = nof_xrealloc_array(gl->vert, (size_t)n + 1, sizeof *gl->vert);
    if (!gl->vert)
        return io_oom(L->path, err);
    for (long i = 0; i < n; i++) {
        double x[3];
        if (i == 1 && m->np == 1 && m->np_cap >= n &&
            read_nodes_parallel(L, m, *base, n, nattr + nmark, gl->vert))
            break;
        if (i > 0 && node_line_fast(L, *base + i, (int)dim, nattr + nmark, x)) {
            if (nof_mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, NOF_PF_INPUT, NULL))
                return io_oom(L->path, err);
            gl->vert[i] = L->lineno;
            continue;
        }
        if ((rc = io_need_line(L, "a vertex line", err)))
            return rc;
        long id;
        if ((rc = io_int(L, &id, "vertex id", err)))
            return rc;
        if (i == 0) {
            if (id != 0 && id != 1)
                return io_fail(L, err, NOF_EPARSE, "vertex ids must start at 0 or 1, got %ld", id);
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
            return io_oom(L->path, err);
        gl->vert[i] = L->lineno;
    }
    return 0;
}

/* A 1-based (or base-based) vertex reference -> 0-based index, range-checked. */
int io_vertex_ref(io_lines *L, const nof_mesh *m, long base, nof_idx *v, const char *what,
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
static int read_seeds(io_lines *L, nof_mesh *m, io_geom_lines *gl, nof_error *err)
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
                io_push_line(&gl->seed, &gl->nseed_cap, m->nseeds - 1, L->lineno))
                return io_oom(L->path, err);
        }
    }
    if (io_next_line(L))
        return io_fail(L, err, NOF_EPARSE, "unexpected data after the regions section");
    return 0;
}

/* Triangle .poly segments section; the header line is current. */
static int read_segments(io_lines *L, nof_mesh *m, long base, io_geom_lines *gl, nof_error *err)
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
        return io_oom(L->path, err);
    for (long j = 0; j < n; j++) {
        if ((rc = io_need_line(L, "a segment line", err)))
            return rc;
        long id, marker = 0;
        nof_idx v[2];
        if ((rc = io_int(L, &id, "segment id", err)))
            return rc;
        if (id != base + j)
            return io_fail(L, err, NOF_EPARSE, "segment id %ld, expected %ld", id, base + j);
        if ((rc = io_vertex_ref(L, m, base, &v[0], "vertex", err)) ||
            (rc = io_vertex_ref(L, m, base, &v[1], "vertex", err)))
            return rc;
        if (nmark && (rc = io_int(L, &marker, "segment marker", err)))
            return rc;
        if ((rc = io_end_of_line(L, err)))
            return rc;
        if (v[0] == v[1])
            return io_fail(L, err, NOF_EGEOM, "segment %ld has zero length (vertex %ld twice)", id,
                           (long)v[0] + base);
        if (nof_mesh_add_boundary(m, v, (int32_t)marker, NOF_NONE, NOF_NONE,
                                  NOF_BF_GEOMETRY | NOF_BF_LOCKED, NULL) ||
            io_push_line(&gl->ent, &gl->nent_cap, (int)j, L->lineno))
            return io_oom(L->path, err);
        m->bfacet[m->nb - 1] = m->nb - 1; /* the input segment it is */
        m->pflags[v[0]] |= NOF_PF_BOUNDARY;
        m->pflags[v[1]] |= NOF_PF_BOUNDARY;
    }
    return 0;
}

/* A region or hole point exactly on a segment or vertex lies in no region (exact). */
static int check_seeds_2d(const char *path, const nof_mesh *m, long base, const io_geom_lines *gl,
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
        rc = io_fail(&L, err, NOF_EUNSUP,
                     "%ld vertices per element: only %d (linear %s) "
                     "are supported",
                     per, m->dim + 1, m->dim == 2 ? "triangles" : "tetrahedra");
        goto done;
    }
    if (nof_mesh_reserve(m, m->np, m->nb, (nof_idx)n, 0, 0)) {
        rc = io_oom(path, err);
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
            if ((rc = io_vertex_ref(&L, m, base, &v[k], "vertex", err)))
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
            rc = io_oom(path, err);
            goto done;
        }
    }
    if (io_next_line(&L))
        rc = io_fail(&L, err, NOF_EPARSE, "unexpected data after the last element");
done:
    io_lines_close(&L);
    return rc;
}

/* Hash of a point's coordinates; -0.0 is folded onto 0.0 so that equal values hash
 * equally.  Every bit of the coordinates reaches the low bits the table uses (a full
 * 64-bit mix per coordinate): lattice coordinates, whose low mantissa bits are all zero,
 * must not pile up in a few slots. */
static uint64_t point_hash(const double *x, int dim)
{
    uint64_t h = 0x9e3779b97f4a7c15u;
    for (int k = 0; k < dim; k++) {
        double v = x[k] == 0 ? 0.0 : x[k];
        uint64_t b;
        memcpy(&b, &v, sizeof b);
        h = (h ^ b) * 0xbf58476d1ce4e5b9u;
        h ^= h >> 31;
        h *= 0x94d049bb133111ebu;
        h ^= h >> 29;
    }
    return h;
}

/* Open addressing over the vertices of one half, shared by both halves: a slot is claimed
 * by compare-and-swap, so whichever half comes first, every pair of equal points meets in
 * the table and `found` is set.  Which pair that is depends on the timing, so a found
 * duplicate is then looked up again in file order. */
typedef struct dup_half {
    const nof_mesh *m;
    nof_idx *slot;
    size_t mask;
    nof_idx lo, hi;
    int found;
} dup_half;

static void *insert_half(void *arg)
{
    dup_half *d = arg;
    const int dim = d->m->dim;
    for (nof_idx i = d->lo; i < d->hi && !d->found; i++) {
        const double *x = d->m->xyz + (size_t)dim * i;
        for (size_t h = (size_t)point_hash(x, dim) & d->mask;; h = (h + 1) & d->mask) {
            nof_idx j = NOF_NONE;
            if (__atomic_compare_exchange_n(&d->slot[h], &j, i, 0, __ATOMIC_RELAXED,
                                            __ATOMIC_RELAXED))
                break; /* claimed an empty slot; else j is its vertex */
            const double *y = d->m->xyz + (size_t)dim * j;
            int same = 1;
            for (int k = 0; k < dim; k++)
                same &= x[k] == y[k];
            if (same) {
                d->found = 1;
                break;
            }
        }
    }
    return NULL;
}

/* Exactly equal coordinates, in O(n) by open addressing; the first duplicate in file
 * order is reported, naming the earlier vertex it repeats. */
int io_check_duplicates(const char *path, const nof_mesh *m, long base, const int *vline,
                        nof_error *err)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)m->np)
        cap *= 2;
    nof_idx *slot = nof_xrealloc_array(NULL, cap, sizeof *slot);
    if (!slot)
        return io_oom(path, err);
    memset(slot, 0xff, cap * sizeof *slot); /* NOF_NONE */
    const int d = m->dim;
    if (m->np >= IO_PARALLEL_MIN) {
        dup_half half[2] = {{m, slot, cap - 1, 0, m->np / 2, 0},
                            {m, slot, cap - 1, m->np / 2, m->np, 0}};
        nof_run_pair(insert_half, &half[0], &half[1]);
        if (!half[0].found && !half[1].found) {
            free(slot);
            return 0;
        }
        memset(slot, 0xff, cap * sizeof *slot);
    }
    int rc = 0;
    for (nof_idx i = 0; i < m->np && rc == 0; i++) {
        const double *x = m->xyz + (size_t)d * i;
        size_t h = (size_t)point_hash(x, d) & (cap - 1);
        for (;; h = (h + 1) & (cap - 1)) {
            nof_idx j = slot[h];
            if (j == NOF_NONE) {
                slot[h] = i;
                break;
            }
            const double *y = m->xyz + (size_t)d * j;
            int same = 1;
            for (int k = 0; k < d; k++)
                same &= x[k] == y[k];
            if (same) {
                rc = nof_error_set(err, NOF_EGEOM, "%s:%d: vertex %ld duplicates vertex %ld", path,
                                   vline[i], (long)i + base, (long)j + base);
                break;
            }
        }
    }
    free(slot);
    return rc;
}

/* Markers and region ids against the sidecar's tables. */
static int check_tables(const char *path, const char *json, const nof_mesh *m,
                        const io_geom_lines *gl, nof_error *err)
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
            return nof_error_set(err, NOF_EGEOM, "%s: element %ld: region id %d is not in %s", path,
                                 (long)t + 1, m->eregion[t], json);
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
    io_geom_lines gl = {0};
    nof_plc_facets *pf = calloc(1, sizeof *pf);
    char *node_path = NULL, *json = NULL, *ele = NULL;
    long base = 1, nv = 0;
    if (!pf || !(pf->poly_off = calloc(1, sizeof *pf->poly_off)) ||
        !(pf->facet_poly = calloc(1, sizeof *pf->facet_poly)) ||
        !(pf->hole_off = calloc(1, sizeof *pf->hole_off)) ||
        !(pf->tri_off = calloc(1, sizeof *pf->tri_off))) {
        rc = io_oom(path, err);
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
            rc = io_oom(path, err);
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
    if ((rc = io_check_duplicates(vpath, m, base, gl.vert, err)))
        goto done;
    if (is_poly) {
        if ((rc = io_need_line(&L, m->dim == 2 ? "the segment header" : "the facet header", err)))
            goto done;
        rc = m->dim == 2 ? read_segments(&L, m, base, &gl, err)
                         : io_read_facets(&L, m, base, pf, &gl, err);
        if (rc || (rc = read_seeds(&L, m, &gl, err)))
            goto done;
        if (m->dim == 2) {
            rc = io_validate_pslg(m, path, gl.vert, gl.ent, err);
            if (rc == 0)
                rc = check_seeds_2d(path, m, base, &gl, err);
        } else {
            rc = io_check_plc(path, m, pf, base, &gl, err);
        }
        if (rc)
            goto done;
        /* every vertex must be used by the PSLG / PLC */
        for (nof_idx i = 0; i < m->np; i++)
            if (!(m->pflags[i] & NOF_PF_BOUNDARY)) {
                rc = nof_error_set(err, NOF_EGEOM, "%s:%d: vertex %ld is used by no %s", vpath,
                                   gl.vert[i], (long)i + base, m->dim == 2 ? "segment" : "facet");
                goto done;
            }
    } else {
        if (io_next_line(&L)) {
            rc = io_fail(&L, err, NOF_EPARSE, "unexpected data after the vertices");
            goto done;
        }
        ele = io_sibling(path, ".ele");
        if (!ele) {
            rc = io_oom(path, err);
            goto done;
        }
        if (io_file_exists(ele) &&
            ((rc = read_ele(ele, m, base, err)) || (rc = io_orient_elements(m, ele, err))))
            goto done;
    }
    json = io_sibling(path, ".json");
    if (!json) {
        rc = io_oom(path, err);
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
        if ((rc = io_need_line(&L, "a boundary line", err)) || (rc = io_int(&L, &id, "id", err)))
            goto done;
        for (int k = 0; k < m->dim; k++)
            if ((rc = io_vertex_ref(&L, m, base, &v[k], "vertex", err)))
                goto done;
        if (nmark && (rc = io_int(&L, &marker, "marker", err)))
            goto done;
        if ((rc = io_end_of_line(&L, err)))
            goto done;
        if (nof_mesh_add_boundary(m, v, (int32_t)marker, NOF_NONE, NOF_NONE, NOF_BF_GEOMETRY,
                                  NULL)) {
            rc = io_oom(path, err);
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
    io_geom_lines gl = {0};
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
    io_geom_lines gl = {0};
    long base = 1, nv = 0;
    char *ele = io_sibling(path, ".ele");
    char *bnd = io_sibling(path, ".face"), *poly = io_sibling(path, ".poly"),
         *edge = io_sibling(path, ".edge");
    if (!ele || !bnd || !poly || !edge) {
        rc = io_oom(path, err);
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
            return io_oom(path, err);
        int rc = io_read_node_mesh(node, out, err);
        free(node);
        return rc;
    }
    return nof_error_set(err, NOF_EUNSUP,
                         "%s: unknown mesh format (expected .msh, .vtu, .node or .ele)", path);
}
