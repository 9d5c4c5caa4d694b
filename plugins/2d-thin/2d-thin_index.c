/* Cell grid over boundary-entity bounding boxes (see 2d-thin_index.h). */
#include "2d-thin_index.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct pair {
    uint64_t key;
    nof_idx ent;
} pair;

static int cmp_pair(const void *x, const void *y)
{
    const pair *a = x, *b = y;
    if (a->key != b->key)
        return a->key < b->key ? -1 : 1;
    return (a->ent > b->ent) - (a->ent < b->ent);
}

static int cmp_idx(const void *x, const void *y)
{
    const nof_idx a = *(const nof_idx *)x, b = *(const nof_idx *)y;
    return (a > b) - (a < b);
}

static int64_t cell_of(double v, double origin, double inv)
{
    return (int64_t)floor((v - origin) * inv);
}

static uint64_t cell_key(int64_t i, int64_t j)
{
    return ((uint64_t)(uint32_t)i << 32) | (uint64_t)(uint32_t)j;
}

void thin_index_free(thin_edge_index *ix)
{
    free(ix->key);
    free(ix->ent);
    free(ix->mark);
    free(ix->found);
    memset(ix, 0, sizeof *ix);
}

int thin_index_build(thin_edge_index *ix, const nof_mesh *m, double cell)
{
    memset(ix, 0, sizeof *ix);
    double x0 = HUGE_VAL, y0 = HUGE_VAL;
    for (nof_idx i = 0; i < m->np; i++) {
        x0 = fmin(x0, m->xyz[2 * i]);
        y0 = fmin(y0, m->xyz[2 * i + 1]);
    }
    ix->x0 = m->np ? x0 : 0;
    ix->y0 = m->np ? y0 : 0;
    /* an entity goes into every cell its box meets: grow the cells until that stays
     * proportional to the number of entities (long diagonal edges) */
    size_t n = 0;
    for (;;) {
        ix->inv_cell = 1.0 / cell;
        double count = 0;
        for (nof_idx j = 0; j < m->nb; j++) {
            const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
            const double ni = (double)(cell_of(fmax(a[0], b[0]), ix->x0, ix->inv_cell) -
                                       cell_of(fmin(a[0], b[0]), ix->x0, ix->inv_cell) + 1);
            const double nj = (double)(cell_of(fmax(a[1], b[1]), ix->y0, ix->inv_cell) -
                                       cell_of(fmin(a[1], b[1]), ix->y0, ix->inv_cell) + 1);
            count += ni * nj;
        }
        if (count <= 16.0 * (double)m->nb + 4096) {
            n = (size_t)count;
            break;
        }
        cell *= 2;
    }
    {
        pair *pairs = malloc((n ? n : 1) * sizeof *pairs);
        if (!pairs)
            return NOF_ENOMEM;
        size_t k = 0;
        for (nof_idx j = 0; j < m->nb; j++) {
            const double *a = m->xyz + 2 * m->bverts[2 * j], *b = m->xyz + 2 * m->bverts[2 * j + 1];
            const int64_t i0 = cell_of(fmin(a[0], b[0]), ix->x0, ix->inv_cell),
                          i1 = cell_of(fmax(a[0], b[0]), ix->x0, ix->inv_cell),
                          j0 = cell_of(fmin(a[1], b[1]), ix->y0, ix->inv_cell),
                          j1 = cell_of(fmax(a[1], b[1]), ix->y0, ix->inv_cell);
            for (int64_t ci = i0; ci <= i1; ci++)
                for (int64_t cj = j0; cj <= j1; cj++)
                    pairs[k++] = (pair){cell_key(ci, cj), j};
        }
        qsort(pairs, n, sizeof *pairs, cmp_pair);
        ix->key = malloc((n ? n : 1) * sizeof *ix->key);
        ix->ent = malloc((n ? n : 1) * sizeof *ix->ent);
        ix->mark = calloc((size_t)m->nb + 1, sizeof *ix->mark);
        if (!ix->key || !ix->ent || !ix->mark) {
            free(pairs);
            thin_index_free(ix);
            return NOF_ENOMEM;
        }
        for (size_t i = 0; i < n; i++) {
            ix->key[i] = pairs[i].key;
            ix->ent[i] = pairs[i].ent;
        }
        ix->n = n;
        free(pairs);
    }
    return 0;
}

int thin_index_query(thin_edge_index *ix, const nof_mesh *m, const double lo[2],
                     const double hi[2])
{
    (void)m;
    ix->nfound = 0;
    if (++ix->stamp == 0) { /* wrapped: clear the marks */
        memset(ix->mark, 0, sizeof *ix->mark * (size_t)m->nb);
        ix->stamp = 1;
    }
    const int64_t i0 = cell_of(lo[0], ix->x0, ix->inv_cell), i1 = cell_of(hi[0], ix->x0, ix->inv_cell),
                  j0 = cell_of(lo[1], ix->y0, ix->inv_cell), j1 = cell_of(hi[1], ix->y0, ix->inv_cell);
    for (int64_t ci = i0; ci <= i1; ci++)
        for (int64_t cj = j0; cj <= j1; cj++) {
            const uint64_t key = cell_key(ci, cj);
            size_t a = 0, z = ix->n;
            while (a < z) {
                const size_t mid = a + (z - a) / 2;
                if (ix->key[mid] < key)
                    a = mid + 1;
                else
                    z = mid;
            }
            for (; a < ix->n && ix->key[a] == key; a++) {
                const nof_idx e = ix->ent[a];
                if (ix->mark[e] == ix->stamp)
                    continue;
                ix->mark[e] = ix->stamp;
                if (ix->nfound == ix->capfound) {
                    const size_t c = ix->capfound ? 2 * ix->capfound : 64;
                    nof_idx *p = realloc(ix->found, c * sizeof *p);
                    if (!p)
                        return NOF_ENOMEM;
                    ix->found = p;
                    ix->capfound = c;
                }
                ix->found[ix->nfound++] = e;
            }
        }
    qsort(ix->found, ix->nfound, sizeof *ix->found, cmp_idx);
    return 0;
}
