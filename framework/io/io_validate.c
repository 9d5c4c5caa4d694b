/* Exact validation of a 2D PSLG: repeated, crossing and overlapping segments, vertices on
 * segment interiors, and closedness (no segment is a bridge of the graph). */
#include "io/io_internal.h"

#include <stdlib.h>
#include <string.h>

#include "predicates/predicates.h"

typedef struct seg_ref {
    nof_idx a, b; /* sorted vertex ids (repeat check) or endpoints */
    nof_idx j;
} seg_ref;

static int pair_cmp(const void *x, const void *y)
{
    const seg_ref *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return (p->j > q->j) - (p->j < q->j);
}

static int sgn(double x)
{
    return (x > 0) - (x < 0);
}

/* c is collinear with a-b: does it lie strictly between them?  Coordinate comparisons
 * along an axis on which a and b differ are exact. */
static int strictly_between(const double *a, const double *b, const double *c)
{
    int k = a[0] != b[0] ? 0 : 1;
    double lo = a[k] < b[k] ? a[k] : b[k], hi = a[k] < b[k] ? b[k] : a[k];
    return c[k] > lo && c[k] < hi;
}

/* same side of p along the line: q and r collinear with p */
static int same_ray(const double *p, const double *q, const double *r)
{
    int k = p[0] != q[0] ? 0 : 1;
    return (q[k] > p[k]) == (r[k] > p[k]) && r[k] != p[k];
}

enum { SEG_OK = 0, SEG_CROSS, SEG_OVERLAP, SEG_VERTEX };

/* Classifies segments s = (a, b) and t = (c, d) (distinct vertex ids; no duplicate
 * positions).  *which gets the vertex on the other's interior for SEG_VERTEX. */
static int seg_pair(const double *xy, nof_idx a, nof_idx b, nof_idx c, nof_idx d, nof_idx *which,
                    int *on_first)
{
    const double *A = xy + 2 * (size_t)a, *B = xy + 2 * (size_t)b, *C = xy + 2 * (size_t)c,
                 *D = xy + 2 * (size_t)d;
    int shared = (a == c) + (a == d) + (b == c) + (b == d);
    if (shared == 2)
        return SEG_OVERLAP; /* same segment twice: caught before, kept for safety */
    if (shared == 1) {
        const double *p, *q, *r;
        p = (a == c || a == d) ? A : B;
        q = p == A ? B : A;
        r = (c == a || c == b) ? D : C;
        if (nof_orient2d(p, q, r) == 0 && same_ray(p, q, r))
            return SEG_OVERLAP;
        return SEG_OK;
    }
    int o1 = sgn(nof_orient2d(A, B, C)), o2 = sgn(nof_orient2d(A, B, D));
    int o3 = sgn(nof_orient2d(C, D, A)), o4 = sgn(nof_orient2d(C, D, B));
    if (o1 == 0 && strictly_between(A, B, C))
        return *which = c, *on_first = 1, SEG_VERTEX;
    if (o2 == 0 && strictly_between(A, B, D))
        return *which = d, *on_first = 1, SEG_VERTEX;
    if (o3 == 0 && strictly_between(C, D, A))
        return *which = a, *on_first = 0, SEG_VERTEX;
    if (o4 == 0 && strictly_between(C, D, B))
        return *which = b, *on_first = 0, SEG_VERTEX;
    if (o1 * o2 < 0 && o3 * o4 < 0)
        return SEG_CROSS;
    return SEG_OK;
}

typedef struct sweep_item {
    double lo[2], hi[2]; /* bounding box */
    double key;          /* lo[] along the sweep axis (qsort has no context argument) */
    nof_idx j;
} sweep_item;

static int dbl_cmp(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* Number of segment pairs whose ranges overlap along `axis` (O(n log n)): the sweep runs
 * along the axis with fewer of them, so a stack of long horizontal segments is swept in
 * y instead of costing n^2 box tests in x. */
static double overlap_pairs(const sweep_item *it, size_t n, int axis, double *buf)
{
    double *lo = buf, *hi = buf + n;
    for (size_t i = 0; i < n; i++)
        lo[i] = it[i].lo[axis], hi[i] = it[i].hi[axis];
    qsort(lo, n, sizeof *lo, dbl_cmp);
    qsort(hi, n, sizeof *hi, dbl_cmp);
    double pairs = 0;
    size_t ended = 0;
    for (size_t i = 0; i < n; i++) {
        while (ended < n && hi[ended] < lo[i])
            ended++;
        pairs += (double)(i - ended); /* earlier starts that have not ended */
    }
    return pairs;
}

static int sweep_cmp(const void *x, const void *y)
{
    const sweep_item *p = x, *q = y;
    if (p->key != q->key)
        return p->key < q->key ? -1 : 1;
    return (p->j > q->j) - (p->j < q->j);
}

/* Sweep along one axis with the segments whose ranges overlap the sweep position; exact
 * tests only for pairs whose bounding boxes overlap: O(n log n + pairs of overlapping
 * boxes). */
static int check_intersections(const nof_mesh *m, const char *path, const int *seg_line,
                               nof_error *err)
{
    size_t n = (size_t)m->nb;
    sweep_item *it = nof_xrealloc_array(NULL, n, sizeof *it);
    nof_idx *active = nof_xrealloc_array(NULL, n, sizeof *active);
    double *buf = nof_xrealloc_array(NULL, 2 * n, sizeof *buf);
    if (!it || !active || !buf) {
        free(it);
        free(active);
        free(buf);
        return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    for (size_t j = 0; j < n; j++) {
        const double *a = m->xyz + 2 * (size_t)m->bverts[2 * j],
                     *b = m->xyz + 2 * (size_t)m->bverts[2 * j + 1];
        for (int k = 0; k < 2; k++) {
            it[j].lo[k] = a[k] < b[k] ? a[k] : b[k];
            it[j].hi[k] = a[k] < b[k] ? b[k] : a[k];
        }
        it[j].j = (nof_idx)j;
    }
    int ax = overlap_pairs(it, n, 1, buf) < overlap_pairs(it, n, 0, buf) ? 1 : 0, o = 1 - ax;
    free(buf);
    for (size_t j = 0; j < n; j++)
        it[j].key = it[j].lo[ax];
    qsort(it, n, sizeof *it, sweep_cmp);
    size_t nact = 0;
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++) {
        size_t keep = 0;
        for (size_t k = 0; k < nact; k++) /* drop segments behind the sweep line */
            if (it[active[k]].hi[ax] >= it[i].lo[ax])
                active[keep++] = active[k];
        nact = keep;
        for (size_t k = 0; k < nact && rc == 0; k++) {
            const sweep_item *p = &it[active[k]], *q = &it[i];
            if (p->hi[o] < q->lo[o] || q->hi[o] < p->lo[o])
                continue;
            nof_idx s = p->j < q->j ? p->j : q->j, t = p->j < q->j ? q->j : p->j;
            const nof_idx *sv = m->bverts + 2 * (size_t)s, *tv = m->bverts + 2 * (size_t)t;
            nof_idx which = 0;
            int on_first = 0;
            int kind = seg_pair(m->xyz, sv[0], sv[1], tv[0], tv[1], &which, &on_first);
            if (kind == SEG_CROSS)
                rc = nof_error_set(err, NOF_EGEOM, "%s:%d: segment %d crosses segment %d", path,
                                   seg_line[t], (int)t + 1, (int)s + 1);
            else if (kind == SEG_OVERLAP)
                rc = nof_error_set(err, NOF_EGEOM, "%s:%d: segment %d overlaps segment %d", path,
                                   seg_line[t], (int)t + 1, (int)s + 1);
            else if (kind == SEG_VERTEX)
                rc = nof_error_set(err, NOF_EGEOM,
                                   "%s:%d: vertex %d lies on the interior of segment %d", path,
                                   on_first ? seg_line[s] : seg_line[t], (int)which + 1,
                                   on_first ? (int)s + 1 : (int)t + 1);
        }
        active[nact++] = (nof_idx)i;
    }
    free(it);
    free(active);
    return rc;
}

/* Bridges by an iterative depth-first search (Tarjan's low-link): a bridge separates
 * nothing, so the region on both of its sides is the same face: the boundary is not
 * closed there.  A vertex of degree 1 is reported as a dangling end. */
static int check_closed(const nof_mesh *m, const char *path, const int *vert_line,
                        const int *seg_line, nof_error *err)
{
    size_t np = (size_t)m->np, nb = (size_t)m->nb;
    nof_idx *deg = calloc(np + 1, sizeof *deg);
    nof_idx *adj = nof_xrealloc_array(NULL, 2 * nb, sizeof *adj); /* segment ids */
    nof_idx *disc = nof_xrealloc_array(NULL, np, sizeof *disc);
    nof_idx *low = nof_xrealloc_array(NULL, np, sizeof *low);
    nof_idx *stack_v = nof_xrealloc_array(NULL, np, sizeof *stack_v);
    nof_idx *stack_e = nof_xrealloc_array(NULL, np, sizeof *stack_e); /* edge into v */
    nof_idx *pos = nof_xrealloc_array(NULL, np, sizeof *pos);
    int rc = 0;
    if (!deg || !adj || !disc || !low || !stack_v || !stack_e || !pos) {
        rc = nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    for (size_t j = 0; j < nb; j++) {
        deg[m->bverts[2 * j] + 1]++;
        deg[m->bverts[2 * j + 1] + 1]++;
    }
    for (size_t i = 0; i < np; i++) {
        if (deg[i + 1] == 1) {
            nof_idx seg = 0;
            for (size_t j = 0; j < nb; j++)
                if (m->bverts[2 * j] == (nof_idx)i || m->bverts[2 * j + 1] == (nof_idx)i)
                    seg = (nof_idx)j;
            rc = nof_error_set(err, NOF_EGEOM,
                               "%s:%d: vertex %d is a dangling end of segment %d (the "
                               "boundary is not closed)",
                               path, vert_line[i], (int)i + 1, (int)seg + 1);
            goto done;
        }
        deg[i + 1] += deg[i];
    }
    for (size_t i = 0; i < np; i++)
        pos[i] = deg[i];
    for (size_t j = 0; j < nb; j++) {
        adj[pos[m->bverts[2 * j]]++] = (nof_idx)j;
        adj[pos[m->bverts[2 * j + 1]]++] = (nof_idx)j;
    }
    for (size_t i = 0; i < np; i++)
        disc[i] = -1;
    nof_idx time = 0;
    for (size_t r = 0; r < np && rc == 0; r++) {
        if (disc[r] >= 0)
            continue;
        size_t sp = 0;
        stack_v[sp] = (nof_idx)r;
        stack_e[sp] = NOF_NONE;
        pos[r] = deg[r];
        disc[r] = low[r] = time++;
        sp++;
        while (sp > 0 && rc == 0) {
            nof_idx v = stack_v[sp - 1];
            if (pos[v] < deg[v + 1]) {
                nof_idx e = adj[pos[v]++];
                if (e == stack_e[sp - 1])
                    continue; /* the tree edge back to the parent */
                nof_idx w = m->bverts[2 * (size_t)e] == v ? m->bverts[2 * (size_t)e + 1]
                                                          : m->bverts[2 * (size_t)e];
                if (disc[w] < 0) {
                    disc[w] = low[w] = time++;
                    pos[w] = deg[w];
                    stack_v[sp] = w;
                    stack_e[sp] = e;
                    sp++;
                } else if (disc[w] < low[v]) {
                    low[v] = disc[w];
                }
            } else {
                sp--;
                if (sp > 0) {
                    nof_idx u = stack_v[sp - 1], e = stack_e[sp];
                    if (low[v] < low[u])
                        low[u] = low[v];
                    if (low[v] > disc[u])
                        rc = nof_error_set(err, NOF_EGEOM,
                                           "%s:%d: segment %d separates no two regions (the "
                                           "boundary is not closed there)",
                                           path, seg_line[e], (int)e + 1);
                }
            }
        }
    }
done:
    free(deg);
    free(adj);
    free(disc);
    free(low);
    free(stack_v);
    free(stack_e);
    free(pos);
    return rc;
}

int io_validate_pslg(const nof_mesh *m, const char *path, const int *vert_line, const int *seg_line,
                     nof_error *err)
{
    size_t n = (size_t)m->nb;
    seg_ref *s = nof_xrealloc_array(NULL, n, sizeof *s);
    if (!s)
        return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    for (size_t j = 0; j < n; j++) {
        nof_idx a = m->bverts[2 * j], b = m->bverts[2 * j + 1];
        s[j] = (seg_ref){a < b ? a : b, a < b ? b : a, (nof_idx)j};
    }
    qsort(s, n, sizeof *s, pair_cmp);
    int rc = 0;
    for (size_t j = 1; j < n && rc == 0; j++)
        if (s[j].a == s[j - 1].a && s[j].b == s[j - 1].b)
            rc = nof_error_set(err, NOF_EGEOM, "%s:%d: segment %d repeats segment %d", path,
                               seg_line[s[j].j], (int)s[j].j + 1, (int)s[j - 1].j + 1);
    free(s);
    if (rc == 0)
        rc = check_intersections(m, path, seg_line, err);
    if (rc == 0)
        rc = check_closed(m, path, vert_line, seg_line, err);
    return rc;
}
