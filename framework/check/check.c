/* nof_check_mesh: builds the checked triangulation (simplices, split cells, facets,
 * incidences, point grid) and runs the checks of check_*.c on it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "check/check_internal.h"
#include "predicates/predicates.h"
#include "util/parallel.h"

const double *chk_point(const chk_ctx *c, nof_idx i) { return c->X + (size_t)c->dim * i; }

void chk_flag_element(chk_ctx *c, int64_t e, uint32_t bit)
{
    if (c->flags)
        __atomic_fetch_or(&c->flags[e], (int32_t)bit, __ATOMIC_RELAXED);
}

void chk_flag(chk_ctx *c, int64_t t, uint32_t bit)
{
    if (t >= 0)
        chk_flag_element(c, chk_orig(c, t), bit);
}

/* The facet and incidence arrays are the check's largest (tens of bytes a triangle) and
 * are touched once, in random order: on a virtual machine the first touch of a 4 KB
 * page costs about 25 us, so blocks above 4 MB are mapped with transparent huge pages
 * where the system offers them (madvise mode), a fault per 2 MB.  A 64-byte header
 * keeps the mapping's base and length (0: from malloc). */
#define BIG_HEADER 64
#define BIG_MIN ((size_t)4 << 20)

void *chk_big_alloc(size_t n)
{
    if (n > SIZE_MAX - 2 * BIG_HEADER - ((size_t)2 << 20))
        return NULL;
    unsigned char *base;
    size_t len = 0;
    if (n + BIG_HEADER < BIG_MIN) {
        base = malloc(n + BIG_HEADER);
        if (!base)
            return NULL;
    } else {
        len = n + BIG_HEADER;
        void *map = mmap(NULL, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (map == MAP_FAILED)
            return NULL;
#ifdef MADV_HUGEPAGE
        madvise(map, len, MADV_HUGEPAGE); /* a hint: without it, plain pages */
#endif
        base = map;
    }
    memcpy(base, &len, sizeof len);
    return base + BIG_HEADER;
}

void chk_big_free(void *p)
{
    if (!p)
        return;
    unsigned char *base = (unsigned char *)p - BIG_HEADER;
    size_t len;
    memcpy(&len, base, sizeof len);
    if (len)
        munmap(base, len);
    else
        free(base);
}

int chk_offender(chk_ctx *c, nof_check_offender **list, int32_t *n,
                 const nof_check_offender *o)
{
    if (!*list) {
        *list = calloc((size_t)c->max_off, sizeof **list);
        if (!*list)
            return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    }
    int32_t k = *n;
    if (k == c->max_off) {
        if (o->depth <= (*list)[k - 1].depth)
            return 0;
        k--;
    } else {
        (*n)++;
    }
    while (k > 0 && (*list)[k - 1].depth < o->depth) {
        (*list)[k] = (*list)[k - 1];
        k--;
    }
    (*list)[k] = *o;
    return 0;
}

/* The k-th smallest of v[lo..hi] moved to v[k] (v[lo..k) no larger, v(k..hi] no smaller):
 * quickselect with three-way partitions, so runs of equal values (common in the
 * anisotropy figures) cost nothing; the pivot is the median of three, and a range that
 * does not shrink in 64 rounds is sorted instead (linear time in practice, never
 * quadratic). */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void select_kth(double *v, int64_t lo, int64_t hi, int64_t k)
{
    for (int rounds = 0; lo < hi; rounds++) {
        if (rounds == 64) { /* pivots keep failing (adversarial order): sort the rest */
            qsort(v + lo, (size_t)(hi - lo + 1), sizeof *v, cmp_double);
            return;
        }
        double a = v[lo], b = v[lo + (hi - lo) / 2], c = v[hi];
        double p = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        int64_t lt = lo, i = lo, gt = hi; /* v[lo..lt) < p, v[lt..i) == p, v(gt..hi] > p */
        while (i <= gt) {
            double x = v[i];
            if (x < p) {
                v[i++] = v[lt];
                v[lt++] = x;
            } else if (x > p) {
                v[i] = v[gt];
                v[gt--] = x;
            } else {
                i++;
            }
        }
        if (k < lt)
            hi = lt - 1;
        else if (k > gt)
            lo = gt + 1;
        else
            return;
    }
}

void chk_stats(double *v, int64_t n, nof_check_stats *s)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    if (n == 0) {
        s->min = s->p10 = s->median = s->p90 = s->max = NAN;
        return;
    }
    int64_t i10 = (int64_t)floor(0.1 * (double)(n - 1) + 0.5);
    int64_t i50 = (int64_t)floor(0.5 * (double)(n - 1) + 0.5);
    int64_t i90 = (int64_t)floor(0.9 * (double)(n - 1) + 0.5);
    /* each selection splits the range the next one searches, which leaves out the
     * positions already placed */
    select_kth(v, 0, n - 1, i50);
    if (i10 < i50)
        select_kth(v, 0, i50 - 1, i10);
    if (i90 > i50)
        select_kth(v, i50 + 1, n - 1, i90);
    if (i10 > 0)
        select_kth(v, 0, i10 - 1, 0);
    if (i90 < n - 1)
        select_kth(v, i90 + 1, n - 1, n - 1);
    s->min = v[0];
    s->max = v[n - 1];
    s->p10 = v[i10];
    s->median = v[i50];
    s->p90 = v[i90];
}

/* ---- splitting cells ------------------------------------------------------------------ */

typedef struct tri_list {
    int64_t n, cap;
    nof_idx *v;
    int32_t *reg;
    int64_t *orig;
    int nv;
} tri_list;

static int tri_push(tri_list *l, const nof_idx *v, int32_t reg, int64_t orig)
{
    if (l->n == l->cap) {
        int64_t cap = l->cap ? 2 * l->cap : 1024;
        nof_idx *nvv = nof_xrealloc_array(l->v, (size_t)cap * (size_t)l->nv, sizeof *nvv);
        if (!nvv)
            return NOF_ENOMEM;
        l->v = nvv;
        int32_t *nr = nof_xrealloc_array(l->reg, (size_t)cap, sizeof *nr);
        if (!nr)
            return NOF_ENOMEM;
        l->reg = nr;
        int64_t *no = nof_xrealloc_array(l->orig, (size_t)cap, sizeof *no);
        if (!no)
            return NOF_ENOMEM;
        l->orig = no;
        l->cap = cap;
    }
    memcpy(l->v + (size_t)l->n * (size_t)l->nv, v, (size_t)l->nv * sizeof *v);
    l->reg[l->n] = reg;
    l->orig[l->n] = orig;
    l->n++;
    return 0;
}

/* Delaunay triangulation of the convex polygon chain p[i..j] closed by the chord (j, i):
 * the apex of the chord is the vertex whose circle through the chord holds no other
 * vertex on that side (circles through a fixed chord are nested on one side, so one
 * scan finds it).  Returns 1 when the chain is degenerate (no apex left of the chord). */
static int split_polygon(const nof_mesh *m, const nof_idx *p, int i, int j, int32_t reg,
                         int64_t orig, tri_list *out, int *rc)
{
    if (j - i < 2)
        return 0;
    const double *X = m->xyz;
    const double *a = X + 2 * (size_t)p[i], *b = X + 2 * (size_t)p[j];
    int k = -1;
    for (int q = i + 1; q < j; q++) {
        const double *x = X + 2 * (size_t)p[q];
        if (nof_orient2d(a, x, b) <= 0)
            continue;
        if (k < 0 || nof_incircle(a, X + 2 * (size_t)p[k], b, x) > 0)
            k = q;
    }
    if (k < 0)
        return 1;
    nof_idx tri[3] = {p[i], p[k], p[j]};
    if ((*rc = tri_push(out, tri, reg, orig)))
        return 0;
    int bad = split_polygon(m, p, i, k, reg, orig, out, rc);
    if (*rc)
        return 0;
    bad |= split_polygon(m, p, k, j, reg, orig, out, rc);
    return bad;
}

/* Three tetrahedra of a prism (a0 a1 a2 b0 b1 b2, ai-bi the lateral edges, positive as
 * the ABI orders it: orient3d(a0, a1, a2, b0) > 0), every quad face cut by the diagonal
 * through its smallest vertex index, so neighbouring cells cut their shared quad alike
 * (Dompierre et al.'s rule; it always yields three tetrahedra).  The pieces have the
 * prism's orientation: a left-handed prism gives inverted tetrahedra. */
static void split_prism(const nof_idx *v, nof_idx tets[3][4])
{
    nof_idx w[6];
    int p = 0;
    for (int k = 1; k < 6; k++)
        if (v[k] < v[p])
            p = k;
    int flip = p >= 3; /* exchanging the layers mirrors the prism */
    int rot = p % 3;
    for (int k = 0; k < 3; k++) {
        w[k] = v[(flip ? 3 : 0) + (k + rot) % 3];
        w[k + 3] = v[(flip ? 0 : 3) + (k + rot) % 3];
    }
    /* w0 is the smallest: diagonals w0-w4 and w0-w5; the face w1 w2 w5 w4 decides */
    nof_idx t[3][4];
    if ((w[1] < w[5] ? w[1] : w[5]) < (w[2] < w[4] ? w[2] : w[4])) {
        nof_idx a[3][4] = {{w[0], w[1], w[2], w[5]}, {w[0], w[1], w[5], w[4]},
                           {w[0], w[4], w[5], w[3]}};
        memcpy(t, a, sizeof t);
    } else {
        nof_idx a[3][4] = {{w[0], w[1], w[2], w[4]}, {w[0], w[2], w[5], w[4]},
                           {w[0], w[4], w[5], w[3]}};
        memcpy(t, a, sizeof t);
    }
    /* (w0 w1 w2 w5) has the orientation of (a0 a1 a2 b0) for the prism w: mirror the
     * pieces of a mirrored labelling back */
    for (int q = 0; q < 3; q++) {
        if (flip) {
            nof_idx s = t[q][2];
            t[q][2] = t[q][3];
            t[q][3] = s;
        }
        memcpy(tets[q], t[q], sizeof t[q]);
    }
}

static int build_simplices(chk_ctx *c)
{
    const nof_mesh *m = c->m;
    if (m->ncell == 0 && m->eregion) { /* the mesh's own arrays: no copy */
        c->nt = m->ne;
        c->tv = m->elem;
        c->treg = m->eregion;
        c->torig = NULL;
        c->r->bad_cells = 0;
        c->r->cell_simplices = 0;
        return 0;
    }
    tri_list l = {0};
    l.nv = c->nv;
    int rc = 0;
    for (nof_idx t = 0; t < m->ne && !rc; t++)
        rc = tri_push(&l, m->elem + (size_t)c->nv * t, m->eregion ? m->eregion[t] : 0, t);
    int64_t bad_cells = 0;
    nof_idx *poly = NULL;
    for (nof_idx k = 0; k < m->ncell && !rc; k++) {
        nof_idx off = m->cell_off[k], n = m->cell_off[k + 1] - off;
        const nof_idx *cv = m->cell_verts + off;
        int32_t reg = m->cell_region ? m->cell_region[k] : 0;
        int64_t orig = (int64_t)m->ne + k;
        int64_t before = l.n;
        if (c->dim == 2 && n >= 3) {
            nof_idx *np = nof_xrealloc_array(poly, (size_t)n, sizeof *np);
            if (!np) {
                rc = NOF_ENOMEM;
                break;
            }
            poly = np;
            memcpy(poly, cv, (size_t)n * sizeof *poly);
            if (split_polygon(m, poly, 0, n - 1, reg, orig, &l, &rc) || l.n - before != n - 2)
                bad_cells++;
        } else if (c->dim == 3 && n == 6 && m->cell_kind[k] == NOF_CELL_PRISM) {
            nof_idx tets[3][4];
            split_prism(cv, tets);
            for (int q = 0; q < 3 && !rc; q++)
                rc = tri_push(&l, tets[q], reg, orig);
        } else {
            bad_cells++;
        }
    }
    free(poly);
    if (rc) {
        free(l.v);
        free(l.reg);
        free(l.orig);
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    }
    c->nt = l.n;
    c->tv = c->owned[0] = l.v;
    c->treg = c->owned[1] = l.reg;
    c->torig = c->owned[2] = l.orig;
    c->r->bad_cells = bad_cells;
    c->r->cell_simplices = l.n - m->ne;
    return 0;
}

/* ---- facets ------------------------------------------------------------------------- */

typedef struct facet_rec {
    nof_idx v[3];
    int32_t tf; /* t * nv + f (16 bytes a record: the records are the check's peak) */
} facet_rec;

static int cmp_key(const nof_idx *a, const nof_idx *b)
{
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* (key, tf) order of the facet records */
static int rec_less(const facet_rec *x, const facet_rec *y)
{
    int k = cmp_key(x->v, y->v);
    return k ? k < 0 : x->tf < y->tf;
}

static int cmp_rec(const void *a, const void *b)
{
    return rec_less(a, b) ? -1 : rec_less(b, a);
}

static void sort_key(nof_idx *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            nof_idx s = v[j];
            v[j] = v[j - 1];
            v[j - 1] = s;
        }
}

int64_t chk_find_facet(const chk_ctx *c, const nof_idx *key)
{
    int64_t lo = 0, hi = c->nf;
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        int k = cmp_key(c->fc[mid].v, key);
        if (k == 0)
            return mid;
        if (k < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return -1;
}

static int build_facets(chk_ctx *c)
{
    int nv = c->nv, d = c->dim;
    size_t nrec = (size_t)c->nt * (size_t)nv;
    if (nrec > INT32_MAX) /* face and simplex indices are 32-bit */
        return nof_error_set(c->err, NOF_EUNSUP, "check: more than %d element faces",
                             (int)INT32_MAX);
    facet_rec *rec = chk_big_alloc((nrec + 1) * sizeof *rec);
    c->tface = chk_big_alloc((nrec + 1) * sizeof *c->tface);
    if (!rec || !c->tface) {
        chk_big_free(rec);
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    }
    /* sorted by (key, tf) in linear time: a counting sort on the smallest vertex (facets
     * placed in tf order, so each bucket is in tf order), then each bucket (the facets at
     * one vertex, a handful unless the vertex is a fan's centre) by insertion or qsort */
    int64_t *bucket = calloc((size_t)c->np + 2, sizeof *bucket);
    if (!bucket) {
        chk_big_free(rec);
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    }
    for (int64_t t = 0; t < c->nt; t++)
        for (int f = 0; f < nv; f++) {
            nof_idx lo = NOF_NONE;
            for (int k = 0; k < nv; k++)
                if (k != f && (lo == NOF_NONE || c->tv[t * nv + k] < lo))
                    lo = c->tv[t * nv + k];
            bucket[lo + 1]++;
        }
    for (nof_idx p = 0; p < c->np; p++)
        bucket[p + 1] += bucket[p];
    for (int64_t t = 0; t < c->nt; t++)
        for (int f = 0; f < nv; f++) {
            facet_rec r;
            int q = 0;
            for (int k = 0; k < nv; k++)
                if (k != f)
                    r.v[q++] = c->tv[t * nv + k];
            if (d == 2)
                r.v[2] = NOF_NONE;
            sort_key(r.v, d);
            r.tf = (int32_t)(t * nv + f);
            rec[bucket[r.v[0]]++] = r;
        }
    for (size_t lo = 0, p = 0; p < (size_t)c->np; p++) { /* bucket[p]: end of bucket p */
        size_t hi = (size_t)bucket[p];
        if (hi - lo > 32)
            qsort(rec + lo, hi - lo, sizeof *rec, cmp_rec);
        for (size_t i = lo + 1; i < hi && hi - lo <= 32; i++) {
            facet_rec x = rec[i];
            size_t j = i;
            for (; j > lo && rec_less(&x, &rec[j - 1]); j--)
                rec[j] = rec[j - 1];
            rec[j] = x;
        }
        lo = hi;
    }
    free(bucket);
    c->fc = chk_big_alloc((nrec + 1) * sizeof *c->fc);
    if (!c->fc) {
        chk_big_free(rec);
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    }
    int64_t nf = 0;
    for (size_t i = 0; i < nrec;) {
        size_t j = i + 1;
        while (j < nrec && cmp_key(rec[j].v, rec[i].v) == 0)
            j++;
        chk_facet *f = &c->fc[nf];
        memcpy(f->v, rec[i].v, sizeof f->v);
        f->t[0] = (int32_t)(rec[i].tf / nv);
        f->f[0] = (int8_t)(rec[i].tf % nv);
        f->t[1] = -1;
        f->f[1] = -1;
        f->marker = NOF_NONE;
        f->kind = 0;
        f->on_geometry = 0;
        if (j - i >= 2) {
            f->t[1] = (int32_t)(rec[i + 1].tf / nv);
            f->f[1] = (int8_t)(rec[i + 1].tf % nv);
        }
        if (j - i > 2) {
            f->kind |= CHK_FK_NONMANIFOLD;
            c->r->nonmanifold_facets++;
        }
        for (size_t q = i; q < j; q++) {
            c->tface[rec[q].tf] = (int32_t)nf;
            if (j - i > 2)
                chk_flag(c, rec[q].tf / nv, NOF_CHECK_F_NONMANIFOLD);
        }
        if (j - i == 1)
            f->kind |= CHK_FK_HULL;
        else if (c->treg[f->t[0]] != c->treg[f->t[1]])
            f->kind |= CHK_FK_INTERFACE;
        nf++;
        i = j;
    }
    chk_big_free(rec);
    c->nf = nf;
    /* explicit boundary entities of the mesh (those with a marker count as boundary) */
    const nof_mesh *m = c->m;
    for (nof_idx j = 0; j < m->nb; j++) {
        nof_idx key[3] = {m->bverts[(size_t)d * j], m->bverts[(size_t)d * j + 1],
                          d == 3 ? m->bverts[(size_t)d * j + 2] : NOF_NONE};
        sort_key(key, d);
        int64_t fi = chk_find_facet(c, key);
        if (fi < 0) {
            c->r->missing_boundary_entities++;
            continue;
        }
        int32_t mk = m->bmarker ? m->bmarker[j] : NOF_NONE;
        if (mk != NOF_NONE) {
            if (!(c->fc[fi].kind & CHK_FK_EXPLICIT) || mk < c->fc[fi].marker ||
                c->fc[fi].marker == NOF_NONE)
                c->fc[fi].marker = mk;
            c->fc[fi].kind |= CHK_FK_EXPLICIT;
        }
    }
    for (int64_t i = 0; i < nf; i++) {
        uint8_t k = c->fc[i].kind;
        if (k & CHK_FK_HULL)
            c->r->hull_facets++;
        if (k & CHK_FK_INTERFACE)
            c->r->interface_facets++;
        if (k & CHK_FK_EXPLICIT)
            c->r->explicit_facets++;
        if (k & CHK_FK_BOUNDARY)
            c->r->boundary_facets++;
    }
    return 0;
}

static int build_incidence(chk_ctx *c)
{
    int nv = c->nv;
    c->used = calloc((size_t)c->np + 1, 1);
    c->vstart = calloc((size_t)c->np + 2, sizeof *c->vstart);
    c->vinc = chk_big_alloc(((size_t)c->nt * nv + 1) * sizeof *c->vinc);
    if (!c->used || !c->vstart || !c->vinc)
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    for (int64_t i = 0; i < c->nt * nv; i++) {
        c->used[c->tv[i]] = 1;
        c->vstart[c->tv[i] + 1]++;
    }
    for (nof_idx p = 0; p < c->np; p++)
        c->vstart[p + 1] += c->vstart[p];
    int64_t *fill = malloc(((size_t)c->np + 1) * sizeof *fill);
    if (!fill)
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    memcpy(fill, c->vstart, ((size_t)c->np + 1) * sizeof *fill);
    for (int64_t i = 0; i < c->nt * nv; i++)
        c->vinc[fill[c->tv[i]]++] = (int32_t)(i / nv);
    free(fill);
    int64_t used = 0;
    for (nof_idx p = 0; p < c->np; p++)
        used += c->used[p];
    c->r->used_points = used;
    if (chk_grid_build(&c->grid, c->dim, c->X, c->np, c->used))
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    return 0;
}

/* Exact orientation of every simplex (every later check needs the signs). */
static int orient_simplices(chk_ctx *c)
{
    c->tsign = malloc((size_t)c->nt + 1);
    if (!c->tsign)
        return nof_error_set(c->err, NOF_ENOMEM, "check: out of memory");
    for (int64_t t = 0; t < c->nt; t++) {
        const nof_idx *v = c->tv + t * c->nv;
        double s = c->dim == 2
                       ? nof_orient2d(chk_point(c, v[0]), chk_point(c, v[1]), chk_point(c, v[2]))
                       : nof_orient3d(chk_point(c, v[0]), chk_point(c, v[1]), chk_point(c, v[2]),
                                      chk_point(c, v[3]));
        c->tsign[t] = (int8_t)((s > 0) - (s < 0));
    }
    return 0;
}

/* ---- entry ---------------------------------------------------------------------------- */

/* Checks that share no written state run two at a time (nof_run_pair): each half works on
 * its own copy of the context, so the fields a step sets and the error it records are
 * its own until the halves are joined; the arrays the copies point to are shared, and
 * what two halves write there is disjoint (report fields, facet bytes) or atomic (the
 * element flags).  Below CHK_PARALLEL_MIN simplices the halves run one after the other:
 * the thread and the fresh malloc arena it allocates from cost more than they save
 * (on thin-oxide's 2e4 triangles: no shorter, 7 ms more CPU time). */
#define CHK_PARALLEL_MIN 50000
typedef int (*chk_step)(chk_ctx *);
typedef struct chk_half {
    chk_ctx c;
    nof_error err;
    int rc;
    chk_step step[4]; /* run in order, up to the first error; NULL ends the list */
} chk_half;

static void *run_half(void *arg)
{
    chk_half *h = arg;
    for (int k = 0; k < 4 && h->step[k] && !h->rc; k++)
        h->rc = h->step[k](&h->c);
    return NULL;
}

static void run_halves(const chk_ctx *c, chk_half *a, chk_half *b)
{
    if (c->nt >= CHK_PARALLEL_MIN) {
        nof_run_pair(run_half, a, b);
    } else {
        run_half(a);
        run_half(b);
    }
}

static void half_init(chk_half *h, const chk_ctx *c)
{
    h->c = *c;
    nof_error_clear(&h->err);
    h->c.err = &h->err;
    h->rc = 0;
}

/* The error of the first failing half (a before b), as if they had run in that order. */
static int join_error(chk_ctx *c, const chk_half *a, const chk_half *b)
{
    const chk_half *h = a->rc ? a : (b->rc ? b : NULL);
    if (!h)
        return 0;
    return nof_error_set(c->err, h->rc, "%s", h->err.msg);
}

/* validity, conformity and the Box check on one half, Delaunay and quality on the other
 * (roughly equal times); the region table both the Box check and the quality fill is
 * built first */
static int checks_pair(chk_ctx *c)
{
    uint32_t want = c->r->checks;
    if ((want & (NOF_CHECK_BOX | NOF_CHECK_QUALITY))) {
        int rc = chk_regions(c);
        if (rc)
            return rc;
    }
    chk_half a, b;
    half_init(&a, c);
    half_init(&b, c);
    int na = 0, nb = 0;
    if (want & NOF_CHECK_VALIDITY)
        a.step[na++] = chk_validity;
    if (want & NOF_CHECK_CONFORMITY)
        a.step[na++] = chk_conformity;
    if (want & NOF_CHECK_BOX)
        a.step[na++] = chk_box;
    if (want & NOF_CHECK_DELAUNAY)
        b.step[nb++] = chk_delaunay;
    if (want & NOF_CHECK_QUALITY)
        b.step[nb++] = chk_quality;
    a.step[na] = b.step[nb] = NULL;
    run_halves(c, &a, &b);
    return join_error(c, &a, &b);
}

static void report_init(nof_check_report *r)
{
    memset(r, 0, sizeof *r);
    r->valid = r->conforming = r->delaunay = r->boundary_spheres = r->bmcdt = r->box_ok = -1;
    r->geometry_measure = NAN;
    r->measure_tolerance = NAN;
    r->min_angle = r->max_angle = NAN;
    r->box_min_coupling = NAN;
    r->measure_exact = -1;
    chk_stats(NULL, 0, &r->aspect);
}

static int validate_input(const nof_mesh *m, nof_error *err)
{
    if (m->dim != 2 && m->dim != 3)
        return nof_error_set(err, NOF_EUNSUP, "check: unsupported mesh dimension %d", m->dim);
    int nv = m->dim + 1;
    for (nof_idx i = 0; i < m->np * m->dim; i++)
        if (!isfinite(m->xyz[i]))
            return nof_error_set(err, NOF_EGEOM, "check: point %d has a non-finite coordinate",
                                 (int)(i / m->dim));
    for (nof_idx i = 0; i < m->ne * nv; i++)
        if (m->elem[i] < 0 || m->elem[i] >= m->np)
            return nof_error_set(err, NOF_EINVAL, "check: element %d has vertex %d out of range",
                                 (int)(i / nv), (int)m->elem[i]);
    for (nof_idx i = 0; i < m->nb * m->dim; i++)
        if (m->bverts[i] < 0 || m->bverts[i] >= m->np)
            return nof_error_set(err, NOF_EINVAL,
                                 "check: boundary entity %d has vertex %d out of range",
                                 (int)(i / m->dim), (int)m->bverts[i]);
    for (nof_idx k = 0; k < m->ncell; k++)
        for (nof_idx i = m->cell_off[k]; i < m->cell_off[k + 1]; i++)
            if (m->cell_verts[i] < 0 || m->cell_verts[i] >= m->np)
                return nof_error_set(err, NOF_EINVAL, "check: cell %d has vertex %d out of range",
                                     (int)k, (int)m->cell_verts[i]);
    return 0;
}

static void ctx_free(chk_ctx *c)
{
    for (int k = 0; k < 3; k++)
        free(c->owned[k]);
    free(c->tsign);
    chk_big_free(c->tface);
    chk_big_free(c->fc);
    free(c->used);
    free(c->vstart);
    chk_big_free(c->vinc);
    chk_grid_free(&c->grid);
    if (c->flags != c->r->flags)
        free(c->flags);
}

int nof_check_mesh(const nof_mesh *m, const nof_check_options *o, nof_check_report *r,
                   nof_error *err)
{
    report_init(r);
    nof_check_options defaults = {0};
    if (!o)
        o = &defaults;
    if (!m)
        return nof_error_set(err, NOF_EINVAL, "check: no mesh");
    int rc = validate_input(m, err);
    if (rc)
        return rc;
    if (o->geometry && o->geometry->dim != m->dim)
        return nof_error_set(err, NOF_EUNSUP, "check: %dD geometry for a %dD mesh",
                             o->geometry->dim, m->dim);
    chk_ctx c = {0};
    c.m = m;
    c.o = o;
    c.r = r;
    c.err = err;
    c.dim = m->dim;
    c.nv = m->dim + 1;
    c.X = m->xyz;
    c.np = m->np;
    c.max_off = o->max_offenders > 0 ? o->max_offenders : 10;
    r->dim = m->dim;
    r->checks = o->checks ? o->checks : NOF_CHECK_ALL;
    r->points = m->np;
    r->simplices = m->ne;
    r->cells = m->ncell;
    r->elements = (int64_t)m->ne + m->ncell;
    r->nflags = r->elements;
    c.flags = calloc((size_t)r->nflags + 1, sizeof *c.flags);
    if (!c.flags)
        return nof_error_set(err, NOF_ENOMEM, "check: out of memory");
    if (o->want_flags)
        r->flags = c.flags;

    /* the tables one after the other: at 1e6 triangles the facet records alone are 80 MB,
     * and building the incidences and the grid beside them raised the peak by 15% */
    if ((rc = build_simplices(&c)) || (rc = build_facets(&c)) || (rc = build_incidence(&c)) ||
        (rc = orient_simplices(&c)) || (rc = checks_pair(&c)))
        goto done;
    /* a check that did not run leaves the verdict open but does not fail it */
    {
        int32_t v[4] = {r->valid, r->conforming, r->delaunay, r->boundary_spheres};
        int any_fail = 0, all_run = 1;
        for (int k = 0; k < 4; k++) {
            if (v[k] == 0)
                any_fail = 1;
            if (v[k] < 0)
                all_run = 0;
        }
        r->bmcdt = any_fail ? 0 : (all_run ? 1 : -1);
    }
done:
    ctx_free(&c);
    if (rc) {
        nof_check_report_free(r);
        report_init(r);
    }
    return rc;
}
