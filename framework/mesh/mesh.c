#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>

#include "util/error.h"

nof_mesh *nof_mesh_new(int dim)
{
    nof_mesh *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->struct_size = (uint32_t)sizeof *m;
    m->dim = dim;
    m->cell_off = calloc(1, sizeof *m->cell_off);
    if (!m->cell_off) {
        free(m);
        return NULL;
    }
    return m;
}

void nof_mesh_free(nof_mesh *m)
{
    if (!m)
        return;
    free(m->xyz);
    free(m->layer);
    free(m->parent);
    free(m->pflags);
    free(m->bverts);
    free(m->bmarker);
    free(m->bregion);
    free(m->bflags);
    free(m->bfacet);
    free(m->elem);
    free(m->adj);
    free(m->eregion);
    free(m->elock);
    free(m->cell_off);
    free(m->cell_verts);
    free(m->cell_region);
    free(m->cell_kind);
    for (int32_t i = 0; i < m->nregions; i++) {
        free((char *)m->regions[i].name);
        free((char *)m->regions[i].material);
    }
    free(m->regions);
    for (int32_t i = 0; i < m->nboundaries; i++)
        free((char *)m->boundaries[i].name);
    free(m->boundaries);
    free(m->seed_xyz);
    free(m->seed_region);
    free(m);
}

/* Grows *p to hold `want` items of `size` bytes; geometric growth keeps appends O(1). */
static int grow(void **p, nof_idx *cap, nof_idx want, size_t size)
{
    if (want <= *cap)
        return 0;
    size_t n = (size_t)*cap * 2;
    if (n < (size_t)want)
        n = (size_t)want;
    if (n < 16)
        n = 16;
    if (n > INT32_MAX)
        n = INT32_MAX;
    void *q = nof_xrealloc_array(*p, n, size);
    if (!q)
        return NOF_ENOMEM;
    *p = q;
    *cap = (nof_idx)n;
    return 0;
}

/* Several arrays that share one capacity: grow each to the same new capacity. */
static int grow_group(nof_idx *cap, nof_idx want, int narr, void **arr[], const size_t sizes[])
{
    if (want <= *cap)
        return 0;
    if (want < 0)
        return NOF_ENOMEM;
    nof_idx newcap = *cap;
    for (int i = 0; i < narr; i++) {
        nof_idx c = *cap;
        if (grow(arr[i], &c, want, sizes[i]))
            return NOF_ENOMEM;
        newcap = c;
    }
    *cap = newcap;
    return 0;
}

static int reserve_points(nof_mesh *m, nof_idx np)
{
    void **arr[] = {(void **)&m->xyz, (void **)&m->layer, (void **)&m->parent, (void **)&m->pflags};
    const size_t sz[] = {sizeof(double) * (size_t)m->dim, sizeof(int32_t), sizeof(nof_idx),
                         sizeof(uint32_t)};
    return grow_group(&m->np_cap, np, 4, arr, sz);
}

static int reserve_boundary(nof_mesh *m, nof_idx nb)
{
    void **arr[] = {(void **)&m->bverts, (void **)&m->bmarker, (void **)&m->bregion,
                    (void **)&m->bflags, (void **)&m->bfacet};
    const size_t sz[] = {sizeof(nof_idx) * (size_t)m->dim, sizeof(int32_t), 2 * sizeof(int32_t),
                         sizeof(uint32_t), sizeof(int32_t)};
    return grow_group(&m->nb_cap, nb, 5, arr, sz);
}

static int reserve_elements(nof_mesh *m, nof_idx ne)
{
    void **arr[] = {(void **)&m->elem, (void **)&m->adj, (void **)&m->eregion, (void **)&m->elock};
    const size_t sz[] = {sizeof(nof_idx) * (size_t)(m->dim + 1),
                         sizeof(nof_idx) * (size_t)(m->dim + 1), sizeof(int32_t), sizeof(uint32_t)};
    return grow_group(&m->ne_cap, ne, 4, arr, sz);
}

static int reserve_cells(nof_mesh *m, nof_idx ncell, nof_idx ncellv)
{
    if (ncell > m->ncell_cap) {
        nof_idx cap = m->ncell_cap;
        void **arr[] = {(void **)&m->cell_region, (void **)&m->cell_kind};
        const size_t sz[] = {sizeof(int32_t), sizeof(int32_t)};
        if (grow_group(&cap, ncell, 2, arr, sz))
            return NOF_ENOMEM;
        nof_idx *off = nof_xrealloc_array(m->cell_off, (size_t)cap + 1, sizeof *off);
        if (!off)
            return NOF_ENOMEM;
        m->cell_off = off;
        m->ncell_cap = cap;
    }
    return grow((void **)&m->cell_verts, &m->ncellv_cap, ncellv, sizeof(nof_idx));
}

int nof_mesh_reserve(nof_mesh *m, nof_idx np, nof_idx nb, nof_idx ne, nof_idx ncell,
                     nof_idx ncellv)
{
    if (reserve_points(m, np) || reserve_boundary(m, nb) || reserve_elements(m, ne) ||
        reserve_cells(m, ncell, ncellv))
        return NOF_ENOMEM;
    return 0;
}

int nof_mesh_add_point(nof_mesh *m, const double *x, int32_t layer, nof_idx parent,
                       uint32_t flags, nof_idx *out)
{
    if (m->np == INT32_MAX || reserve_points(m, m->np + 1))
        return NOF_ENOMEM;
    nof_idx i = m->np++;
    memcpy(m->xyz + (size_t)m->dim * i, x, sizeof(double) * (size_t)m->dim);
    m->layer[i] = layer;
    m->parent[i] = parent;
    m->pflags[i] = flags;
    if (out)
        *out = i;
    return 0;
}

int nof_mesh_add_boundary(nof_mesh *m, const nof_idx *v, int32_t marker, int32_t left,
                          int32_t right, uint32_t flags, nof_idx *out)
{
    if (m->nb == INT32_MAX || reserve_boundary(m, m->nb + 1))
        return NOF_ENOMEM;
    nof_idx j = m->nb++;
    memcpy(m->bverts + (size_t)m->dim * j, v, sizeof(nof_idx) * (size_t)m->dim);
    m->bmarker[j] = marker;
    m->bregion[2 * j] = left;
    m->bregion[2 * j + 1] = right;
    m->bflags[j] = flags;
    m->bfacet[j] = NOF_NONE;
    if (out)
        *out = j;
    return 0;
}

int nof_mesh_add_element(nof_mesh *m, const nof_idx *v, int32_t region, nof_idx *out)
{
    if (m->ne == INT32_MAX || reserve_elements(m, m->ne + 1))
        return NOF_ENOMEM;
    nof_idx t = m->ne++;
    int k = m->dim + 1;
    memcpy(m->elem + (size_t)k * t, v, sizeof(nof_idx) * (size_t)k);
    for (int f = 0; f < k; f++)
        m->adj[(size_t)k * t + f] = NOF_NONE;
    m->eregion[t] = region;
    m->elock[t] = 0;
    m->adj_valid = 0;
    if (out)
        *out = t;
    return 0;
}

int nof_mesh_add_cell(nof_mesh *m, const nof_idx *v, int32_t nv, int32_t region, int32_t kind,
                      nof_idx *out)
{
    if (nv < 3 || m->ncell == INT32_MAX || m->ncellv > INT32_MAX - nv ||
        reserve_cells(m, m->ncell + 1, m->ncellv + nv))
        return nv < 3 ? NOF_EINVAL : NOF_ENOMEM;
    nof_idx k = m->ncell++;
    memcpy(m->cell_verts + m->ncellv, v, sizeof(nof_idx) * (size_t)nv);
    m->ncellv += nv;
    m->cell_off[k + 1] = m->ncellv;
    m->cell_region[k] = region;
    m->cell_kind[k] = kind;
    if (out)
        *out = k;
    return 0;
}

void nof_mesh_clear_elements(nof_mesh *m)
{
    m->ne = 0;
    m->ncell = 0;
    m->ncellv = 0;
    m->cell_off[0] = 0;
    m->adj_valid = 0;
}

typedef struct face_key {
    nof_idx v[3];   /* sorted vertices (2D: v[2] = -1) */
    nof_idx slot;   /* (dim+1)*t + f */
} face_key;

static int face_cmp(const void *a, const void *b)
{
    const face_key *x = a, *y = b;
    for (int i = 0; i < 3; i++)
        if (x->v[i] != y->v[i])
            return x->v[i] < y->v[i] ? -1 : 1;
    return (x->slot > y->slot) - (x->slot < y->slot);
}

static void sort3(nof_idx *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            nof_idx t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

int nof_mesh_build_adjacency(nof_mesh *m)
{
    int k = m->dim + 1;
    size_t nf = (size_t)m->ne * (size_t)k;
    if (m->ne == 0) {
        m->adj_valid = 1;
        return 0;
    }
    face_key *faces = nof_xrealloc_array(NULL, nf, sizeof *faces);
    if (!faces)
        return NOF_ENOMEM;
    for (nof_idx t = 0; t < m->ne; t++)
        for (int f = 0; f < k; f++) {
            face_key *fk = &faces[(size_t)k * t + f];
            int n = 0;
            for (int i = 0; i < k; i++)
                if (i != f)
                    fk->v[n++] = m->elem[(size_t)k * t + i];
            if (n == 2)
                fk->v[2] = -1;
            sort3(fk->v, n);
            fk->slot = (nof_idx)((size_t)k * t + f);
            m->adj[(size_t)k * t + f] = NOF_NONE;
        }
    qsort(faces, nf, sizeof *faces, face_cmp);
    int rc = 0;
    for (size_t i = 0; i < nf;) {
        size_t j = i + 1;
        while (j < nf && faces[j].v[0] == faces[i].v[0] && faces[j].v[1] == faces[i].v[1] &&
               faces[j].v[2] == faces[i].v[2])
            j++;
        if (j - i == 2) {
            m->adj[faces[i].slot] = faces[i + 1].slot;
            m->adj[faces[i + 1].slot] = faces[i].slot;
        } else if (j - i > 2) {
            rc = NOF_EGEOM; /* non-manifold: leave these faces unmatched */
        }
        i = j;
    }
    free(faces);
    m->adj_valid = rc == 0;
    return rc;
}

int nof_mesh_add_region(nof_mesh *m, int32_t id, const char *name, const char *material)
{
    nof_region_info *r = nof_xrealloc_array(m->regions, (size_t)m->nregions + 1, sizeof *r);
    if (!r)
        return NOF_ENOMEM;
    m->regions = r;
    char *n = nof_strdup(name ? name : ""), *mat = nof_strdup(material ? material : "");
    if (!n || !mat) {
        free(n);
        free(mat);
        return NOF_ENOMEM;
    }
    r[m->nregions++] = (nof_region_info){id, n, mat};
    return 0;
}

int nof_mesh_add_boundary_info(nof_mesh *m, int32_t marker, const char *name, int32_t kind)
{
    nof_boundary_info *b =
        nof_xrealloc_array(m->boundaries, (size_t)m->nboundaries + 1, sizeof *b);
    if (!b)
        return NOF_ENOMEM;
    m->boundaries = b;
    char *n = nof_strdup(name ? name : "");
    if (!n)
        return NOF_ENOMEM;
    b[m->nboundaries++] = (nof_boundary_info){marker, n, kind};
    return 0;
}

int nof_mesh_add_seed(nof_mesh *m, const double *x, int32_t region)
{
    double *s = nof_xrealloc_array(m->seed_xyz, ((size_t)m->nseeds + 1) * (size_t)m->dim,
                                   sizeof *s);
    if (!s)
        return NOF_ENOMEM;
    m->seed_xyz = s;
    int32_t *r = nof_xrealloc_array(m->seed_region, (size_t)m->nseeds + 1, sizeof *r);
    if (!r)
        return NOF_ENOMEM;
    m->seed_region = r;
    memcpy(s + (size_t)m->dim * m->nseeds, x, sizeof(double) * (size_t)m->dim);
    r[m->nseeds++] = region;
    return 0;
}

const nof_region_info *nof_mesh_region(const nof_mesh *m, int32_t id)
{
    for (int32_t i = 0; i < m->nregions; i++)
        if (m->regions[i].id == id)
            return &m->regions[i];
    return NULL;
}

const nof_boundary_info *nof_mesh_boundary(const nof_mesh *m, int32_t marker)
{
    for (int32_t i = 0; i < m->nboundaries; i++)
        if (m->boundaries[i].marker == marker)
            return &m->boundaries[i];
    return NULL;
}

static void *dup_array(const void *p, size_t n, size_t size, int *fail)
{
    if (!p || n == 0)
        return NULL;
    void *q = nof_xrealloc_array(NULL, n, size);
    if (!q) {
        *fail = 1;
        return NULL;
    }
    memcpy(q, p, n * size);
    return q;
}

nof_mesh *nof_mesh_clone(const nof_mesh *s)
{
    nof_mesh *m = nof_mesh_new(s->dim);
    if (!m)
        return NULL;
    int fail = 0;
    size_t d = (size_t)s->dim, k = d + 1;
    if (nof_mesh_reserve(m, s->np, s->nb, s->ne, s->ncell, s->ncellv)) {
        nof_mesh_free(m);
        return NULL;
    }
    m->np = s->np;
    m->nb = s->nb;
    m->ne = s->ne;
    m->ncell = s->ncell;
    m->ncellv = s->ncellv;
    if (s->np) {
        memcpy(m->xyz, s->xyz, (size_t)s->np * d * sizeof(double));
        memcpy(m->layer, s->layer, (size_t)s->np * sizeof(int32_t));
        memcpy(m->parent, s->parent, (size_t)s->np * sizeof(nof_idx));
        memcpy(m->pflags, s->pflags, (size_t)s->np * sizeof(uint32_t));
    }
    if (s->nb) {
        memcpy(m->bverts, s->bverts, (size_t)s->nb * d * sizeof(nof_idx));
        memcpy(m->bmarker, s->bmarker, (size_t)s->nb * sizeof(int32_t));
        memcpy(m->bregion, s->bregion, (size_t)s->nb * 2 * sizeof(int32_t));
        memcpy(m->bflags, s->bflags, (size_t)s->nb * sizeof(uint32_t));
        memcpy(m->bfacet, s->bfacet, (size_t)s->nb * sizeof(int32_t));
    }
    if (s->ne) {
        memcpy(m->elem, s->elem, (size_t)s->ne * k * sizeof(nof_idx));
        memcpy(m->adj, s->adj, (size_t)s->ne * k * sizeof(nof_idx));
        memcpy(m->eregion, s->eregion, (size_t)s->ne * sizeof(int32_t));
        memcpy(m->elock, s->elock, (size_t)s->ne * sizeof(uint32_t));
    }
    m->adj_valid = s->adj_valid;
    memcpy(m->cell_off, s->cell_off, ((size_t)s->ncell + 1) * sizeof(nof_idx));
    if (s->ncell) {
        memcpy(m->cell_verts, s->cell_verts, (size_t)s->ncellv * sizeof(nof_idx));
        memcpy(m->cell_region, s->cell_region, (size_t)s->ncell * sizeof(int32_t));
        memcpy(m->cell_kind, s->cell_kind, (size_t)s->ncell * sizeof(int32_t));
    }
    for (int32_t i = 0; i < s->nregions && !fail; i++)
        fail = nof_mesh_add_region(m, s->regions[i].id, s->regions[i].name,
                                   s->regions[i].material) != 0;
    for (int32_t i = 0; i < s->nboundaries && !fail; i++)
        fail = nof_mesh_add_boundary_info(m, s->boundaries[i].marker, s->boundaries[i].name,
                                          s->boundaries[i].kind) != 0;
    m->seed_xyz = dup_array(s->seed_xyz, (size_t)s->nseeds * d, sizeof(double), &fail);
    m->seed_region = dup_array(s->seed_region, (size_t)s->nseeds, sizeof(int32_t), &fail);
    m->nseeds = s->nseeds;
    if (fail) {
        nof_mesh_free(m);
        return NULL;
    }
    return m;
}

double nof_mesh_element_measure(const nof_mesh *m, nof_idx t)
{
    const nof_idx *v = m->elem + (size_t)(m->dim + 1) * t;
    if (m->dim == 2) {
        const double *a = m->xyz + 2 * v[0], *b = m->xyz + 2 * v[1], *c = m->xyz + 2 * v[2];
        return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    const double *a = m->xyz + 3 * v[0], *b = m->xyz + 3 * v[1], *c = m->xyz + 3 * v[2],
                 *d = m->xyz + 3 * v[3];
    double ad[3], bd[3], cd[3];
    for (int i = 0; i < 3; i++) {
        ad[i] = a[i] - d[i];
        bd[i] = b[i] - d[i];
        cd[i] = c[i] - d[i];
    }
    /* det[a-d; b-d; c-d] / 6: positive for positive tetrahedra (predicates.h convention) */
    return (ad[0] * (bd[1] * cd[2] - bd[2] * cd[1]) - ad[1] * (bd[0] * cd[2] - bd[2] * cd[0]) +
            ad[2] * (bd[0] * cd[1] - bd[1] * cd[0])) / 6.0;
}
