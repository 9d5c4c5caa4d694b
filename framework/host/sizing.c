#include "host/sizing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "util/suggest.h"

/* One localised value: NAN / INT_MIN means "not given here". */
enum { K_HLOC, K_FACTOR, K_SUBDIVIDE, K_MAXLEVEL, K_HGLOB, K_MAXEDGE, K_TERMLINE, K_MAXANGLE,
       K_BALANCE, K_REFINE, NKEYS };

static const char *const key_names[NKEYS] = {"hloc", "factor", "subdivide", "maxlevel", "hglob",
                                             "maxedgelength", "terminateline", "maxangle",
                                             "balance", "refine"};

/* Where each key may appear. */
#define IN_GLOBAL 1
#define IN_IFACE 2
#define IN_REGION 4
static const int key_scope[NKEYS] = {
    [K_HLOC] = IN_GLOBAL | IN_IFACE,       [K_FACTOR] = IN_GLOBAL | IN_IFACE,
    [K_SUBDIVIDE] = IN_GLOBAL | IN_IFACE,  [K_MAXLEVEL] = IN_GLOBAL | IN_IFACE | IN_REGION,
    [K_HGLOB] = IN_GLOBAL | IN_IFACE,      [K_MAXEDGE] = IN_GLOBAL | IN_REGION,
    [K_TERMLINE] = IN_GLOBAL | IN_REGION,  [K_MAXANGLE] = IN_GLOBAL | IN_REGION,
    [K_BALANCE] = IN_GLOBAL,               [K_REFINE] = IN_GLOBAL};
static const int key_is_int[NKEYS] = {[K_SUBDIVIDE] = 1, [K_MAXLEVEL] = 1, [K_TERMLINE] = 1};
static const int key_is_bool[NKEYS] = {[K_BALANCE] = 1, [K_REFINE] = 1};

enum { SEL_GLOBAL = 0, SEL_MATERIAL = 1, SEL_REGION = 2, SEL_BOUNDARY = 3 };

typedef struct entry {
    int sel;            /* SEL_*: specificity */
    int32_t a, b;       /* region ids (SEL_REGION, pair or single), marker (SEL_BOUNDARY) */
    char *mat_a, *mat_b;/* SEL_MATERIAL */
    double val[NKEYS];
    int has[NKEYS];
    int has_sides;
    int nsides;
    int32_t *side_region; /* region ids; for material names every region of that material */
} entry;

struct nof_sizing {
    entry global;
    int niface, nregion;
    entry *iface, *region;
    int nthin;
    nof_thinlayer *thin;
};

static void entry_free(entry *e)
{
    free(e->mat_a);
    free(e->mat_b);
    free(e->side_region);
}

void nof_sizing_free(nof_sizing *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->niface; i++)
        entry_free(&s->iface[i]);
    for (int i = 0; i < s->nregion; i++)
        entry_free(&s->region[i]);
    free(s->iface);
    free(s->region);
    free(s->thin);
    free(s);
}

static int unknown_name(nof_error *err, const char *path, const char *kind, const char *name,
                        const char *const *names, int n)
{
    const char *hint = nof_suggest(name, names, n);
    char known[600] = "";
    for (int i = 0; i < n; i++) {
        if (i)
            strncat(known, ", ", sizeof known - strlen(known) - 1);
        strncat(known, names[i], sizeof known - strlen(known) - 1);
    }
    if (hint)
        return nof_error_set(err, NOF_EINVAL, "%s: unknown %s '%s'; did you mean %s?", path, kind,
                             name, hint);
    return nof_error_set(err, NOF_EINVAL, "%s: unknown %s '%s' (known: %s)", path, kind, name,
                         known);
}

static int region_by_name(const nof_mesh *m, const char *name, const char *path, int32_t *id,
                          nof_error *err)
{
    const char *names[256];
    int n = 0;
    for (int32_t i = 0; i < m->nregions; i++) {
        if (strcmp(m->regions[i].name, name) == 0) {
            *id = m->regions[i].id;
            return 0;
        }
        if (n < 256)
            names[n++] = m->regions[i].name;
    }
    return unknown_name(err, path, "region", name, names, n);
}

static int material_known(const nof_mesh *m, const char *name, const char *path, nof_error *err)
{
    const char *names[256];
    int n = 0;
    for (int32_t i = 0; i < m->nregions; i++) {
        if (strcmp(m->regions[i].material, name) == 0)
            return 0;
        if (n < 256)
            names[n++] = m->regions[i].material;
    }
    return unknown_name(err, path, "material", name, names, n);
}

static int boundary_by_name(const nof_mesh *m, const char *name, const char *path, int32_t *id,
                            nof_error *err)
{
    const char *names[256];
    int n = 0;
    for (int32_t i = 0; i < m->nboundaries; i++) {
        if (strcmp(m->boundaries[i].name, name) == 0) {
            *id = m->boundaries[i].marker;
            return 0;
        }
        if (n < 256)
            names[n++] = m->boundaries[i].name;
    }
    return unknown_name(err, path, "boundary", name, names, n);
}

/* Reads the value keys of one block. */
static int parse_values(const cJSON *obj, const char *path, int scope, const char *const *extra,
                        entry *e, nof_error *err)
{
    for (int k = 0; k < NKEYS; k++)
        e->val[k] = NAN;
    for (const cJSON *it = obj->child; it; it = it->next) {
        int k = -1;
        for (int i = 0; i < NKEYS; i++)
            if (strcmp(key_names[i], it->string) == 0 && (key_scope[i] & scope))
                k = i;
        if (k < 0) {
            int is_extra = 0;
            for (const char *const *x = extra; x && *x; x++)
                is_extra |= strcmp(*x, it->string) == 0;
            if (is_extra)
                continue;
            const char *cands[NKEYS + 8];
            int nc = 0;
            for (int i = 0; i < NKEYS; i++)
                if (key_scope[i] & scope)
                    cands[nc++] = key_names[i];
            for (const char *const *x = extra; x && *x; x++)
                cands[nc++] = *x;
            const char *hint = nof_suggest(it->string, cands, nc);
            int misplaced = 0;
            for (int i = 0; i < NKEYS; i++)
                misplaced |= strcmp(key_names[i], it->string) == 0;
            if (misplaced)
                return nof_error_set(err, NOF_EINVAL, "%s.%s: not allowed in this block", path,
                                     it->string);
            return nof_error_set(err, NOF_EINVAL, "%s.%s: unknown sizing key%s%s%s", path,
                                 it->string, hint ? "; did you mean " : "", hint ? hint : "",
                                 hint ? "?" : "");
        }
        if (key_is_bool[k]) {
            if (!cJSON_IsBool(it))
                return nof_error_set(err, NOF_EINVAL, "%s.%s: expects true or false", path,
                                     it->string);
            e->val[k] = cJSON_IsTrue(it);
        } else {
            if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
                return nof_error_set(err, NOF_EINVAL, "%s.%s: expects a number", path, it->string);
            double x = it->valuedouble;
            if (key_is_int[k] && (x != floor(x) || x < 0 || x > 1e6))
                return nof_error_set(err, NOF_EINVAL,
                                     "%s.%s: expects a non-negative integer, got %g", path,
                                     it->string, x);
            if (k == K_FACTOR && !(x >= 1.0 && x <= 10.0))
                return nof_error_set(err, NOF_EINVAL, "%s.factor: %g is out of range [1, 10]",
                                     path, x);
            if (k == K_MAXANGLE && !(x >= 60.0 && x < 180.0))
                return nof_error_set(err, NOF_EINVAL,
                                     "%s.maxangle: %g is out of range [60, 180) deg", path, x);
            if ((k == K_HLOC || k == K_HGLOB || k == K_MAXEDGE) && !(x > 0))
                return nof_error_set(err, NOF_EINVAL, "%s.%s: must be positive (um), got %g", path,
                                     it->string, x);
            e->val[k] = x;
        }
        e->has[k] = 1;
    }
    return 0;
}

static int require_object(const cJSON *o, const char *path, nof_error *err)
{
    if (!cJSON_IsObject(o))
        return nof_error_set(err, NOF_EINVAL, "%s: expected an object", path);
    return 0;
}

/* "sides": region or material names -> region ids */
static int parse_sides(const cJSON *sides, const char *path, const nof_mesh *m, entry *e,
                       nof_error *err)
{
    if (!cJSON_IsArray(sides))
        return nof_error_set(err, NOF_EINVAL, "%s.sides: expected an array of region names", path);
    e->has_sides = 1;
    int n = cJSON_GetArraySize(sides);
    e->side_region = calloc((size_t)(n * (m->nregions + 1) + 1), sizeof(int32_t));
    if (!e->side_region)
        return NOF_ENOMEM;
    int k = 0;
    for (const cJSON *it = sides->child; it; it = it->next, k++) {
        char p[256];
        snprintf(p, sizeof p, "%s.sides[%d]", path, k);
        if (!cJSON_IsString(it))
            return nof_error_set(err, NOF_EINVAL, "%s: expected a region name", p);
        int found = 0;
        for (int32_t r = 0; r < m->nregions; r++)
            if (strcmp(m->regions[r].name, it->valuestring) == 0) {
                e->side_region[e->nsides++] = m->regions[r].id;
                found = 1;
            }
        if (!found)
            for (int32_t r = 0; r < m->nregions; r++)
                if (strcmp(m->regions[r].material, it->valuestring) == 0) {
                    e->side_region[e->nsides++] = m->regions[r].id;
                    found = 1;
                }
        if (!found) {
            int32_t dummy;
            return region_by_name(m, it->valuestring, p, &dummy, err);
        }
    }
    return 0;
}

static int parse_pair(const cJSON *arr, const char *path, const char *what, int *n)
{
    if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) < 1 || cJSON_GetArraySize(arr) > 2)
        return NOF_EINVAL;
    for (const cJSON *it = arr->child; it; it = it->next)
        if (!cJSON_IsString(it))
            return NOF_EINVAL;
    *n = cJSON_GetArraySize(arr);
    (void)path;
    (void)what;
    return 0;
}

static int parse_iface(const cJSON *o, const char *path, const nof_mesh *m, entry *e,
                       nof_error *err)
{
    static const char *const extra[] = {"boundary", "regions", "materials", "sides", NULL};
    int rc = require_object(o, path, err);
    if (rc)
        return rc;
    const cJSON *bnd = cJSON_GetObjectItemCaseSensitive(o, "boundary");
    const cJSON *reg = cJSON_GetObjectItemCaseSensitive(o, "regions");
    const cJSON *mat = cJSON_GetObjectItemCaseSensitive(o, "materials");
    int nsel = !!bnd + !!reg + !!mat;
    if (nsel != 1)
        return nof_error_set(err, NOF_EINVAL,
                             "%s: give exactly one of \"boundary\", \"regions\", \"materials\"",
                             path);
    char p[256];
    e->a = e->b = NOF_NONE;
    if (bnd) {
        snprintf(p, sizeof p, "%s.boundary", path);
        if (!cJSON_IsString(bnd))
            return nof_error_set(err, NOF_EINVAL, "%s: expected a boundary name", p);
        e->sel = SEL_BOUNDARY;
        rc = boundary_by_name(m, bnd->valuestring, p, &e->a, err);
    } else {
        const cJSON *arr = reg ? reg : mat;
        int n = 0;
        snprintf(p, sizeof p, "%s.%s", path, reg ? "regions" : "materials");
        if (parse_pair(arr, p, reg ? "region" : "material", &n))
            return nof_error_set(err, NOF_EINVAL, "%s: expected one or two names", p);
        const char *na = arr->child->valuestring;
        const char *nb = n == 2 ? arr->child->next->valuestring : NULL;
        if (reg) {
            e->sel = SEL_REGION;
            rc = region_by_name(m, na, p, &e->a, err);
            if (!rc && nb)
                rc = region_by_name(m, nb, p, &e->b, err);
        } else {
            e->sel = SEL_MATERIAL;
            rc = material_known(m, na, p, err);
            if (!rc && nb)
                rc = material_known(m, nb, p, err);
            e->mat_a = strdup(na);
            e->mat_b = nb ? strdup(nb) : NULL;
            if (!e->mat_a || (nb && !e->mat_b))
                return NOF_ENOMEM;
        }
    }
    if (rc)
        return rc;
    rc = parse_values(o, path, IN_IFACE, extra, e, err);
    const cJSON *sides = cJSON_GetObjectItemCaseSensitive(o, "sides");
    if (!rc && sides)
        rc = parse_sides(sides, path, m, e, err);
    return rc;
}

static int parse_region(const cJSON *o, const char *path, const nof_mesh *m, entry *e,
                        nof_error *err)
{
    static const char *const extra[] = {"region", "material", NULL};
    int rc = require_object(o, path, err);
    if (rc)
        return rc;
    const cJSON *reg = cJSON_GetObjectItemCaseSensitive(o, "region");
    const cJSON *mat = cJSON_GetObjectItemCaseSensitive(o, "material");
    if (!!reg + !!mat != 1)
        return nof_error_set(err, NOF_EINVAL, "%s: give exactly one of \"region\", \"material\"",
                             path);
    char p[256];
    snprintf(p, sizeof p, "%s.%s", path, reg ? "region" : "material");
    const cJSON *sel = reg ? reg : mat;
    if (!cJSON_IsString(sel))
        return nof_error_set(err, NOF_EINVAL, "%s: expected a name", p);
    e->a = e->b = NOF_NONE;
    if (reg) {
        e->sel = SEL_REGION;
        rc = region_by_name(m, sel->valuestring, p, &e->a, err);
    } else {
        e->sel = SEL_MATERIAL;
        rc = material_known(m, sel->valuestring, p, err);
        if (!rc && !(e->mat_a = strdup(sel->valuestring)))
            rc = NOF_ENOMEM;
    }
    return rc ? rc : parse_values(o, path, IN_REGION, extra, e, err);
}

static int parse_thin(const cJSON *o, const char *path, const nof_mesh *m, nof_thinlayer *t,
                      nof_error *err)
{
    static const char *const keys[] = {"regions", "thickness", "deviationdist",
                                       "deviationportion", "angle"};
    int rc = require_object(o, path, err);
    if (rc)
        return rc;
    for (const cJSON *it = o->child; it; it = it->next) {
        int ok = 0;
        for (int i = 0; i < 5; i++)
            ok |= strcmp(keys[i], it->string) == 0;
        if (!ok) {
            const char *hint = nof_suggest(it->string, keys, 5);
            return nof_error_set(err, NOF_EINVAL, "%s.%s: unknown thinlayer key%s%s%s", path,
                                 it->string, hint ? "; did you mean " : "", hint ? hint : "",
                                 hint ? "?" : "");
        }
    }
    const cJSON *reg = cJSON_GetObjectItemCaseSensitive(o, "regions");
    if (!cJSON_IsArray(reg) || cJSON_GetArraySize(reg) != 3)
        return nof_error_set(err, NOF_EINVAL, "%s.regions: expected three region names [A, B, C]",
                             path);
    int k = 0;
    for (const cJSON *it = reg->child; it; it = it->next, k++) {
        char p[256];
        snprintf(p, sizeof p, "%s.regions[%d]", path, k);
        if (!cJSON_IsString(it))
            return nof_error_set(err, NOF_EINVAL, "%s: expected a region name", p);
        if ((rc = region_by_name(m, it->valuestring, p, &t->region[k], err)))
            return rc;
    }
    double *dst[4] = {&t->thickness, &t->deviationdist, &t->deviationportion, &t->angle};
    for (int i = 1; i < 5; i++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, keys[i]);
        /* the thesis: "the parameters have no reasonable default" */
        if (!v)
            return nof_error_set(err, NOF_EINVAL, "%s: missing \"%s\" (no default)", path, keys[i]);
        if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble) || v->valuedouble < 0)
            return nof_error_set(err, NOF_EINVAL, "%s.%s: expects a non-negative number", path,
                                 keys[i]);
        *dst[i - 1] = v->valuedouble;
    }
    if (!(t->thickness > 0))
        return nof_error_set(err, NOF_EINVAL, "%s.thickness: must be positive", path);
    if (t->angle >= 90)
        return nof_error_set(err, NOF_EINVAL, "%s.angle: must be below 90 deg", path);
    return 0;
}

static int parse_list(const cJSON *arr, const char *path, const char *key, int *n, void **out,
                      size_t size, nof_error *err)
{
    *n = 0;
    *out = NULL;
    if (!arr)
        return 0;
    if (!cJSON_IsArray(arr))
        return nof_error_set(err, NOF_EINVAL, "%s.%s: expected an array", path, key);
    *n = cJSON_GetArraySize(arr);
    *out = calloc((size_t)(*n ? *n : 1), size);
    return *out ? 0 : NOF_ENOMEM;
}

int nof_sizing_parse(const cJSON *spec, const char *jpath, const nof_mesh *m, nof_sizing **out,
                     nof_error *err)
{
    *out = NULL;
    nof_sizing *s = calloc(1, sizeof *s);
    if (!s)
        return NOF_ENOMEM;
    for (int k = 0; k < NKEYS; k++)
        s->global.val[k] = NAN;
    int rc = 0;
    if (spec && !cJSON_IsNull(spec)) {
        static const char *const top[] = {"global", "interfaces", "regions", "thinlayer"};
        if ((rc = require_object(spec, jpath, err)))
            goto done;
        for (const cJSON *it = spec->child; it; it = it->next) {
            int ok = 0;
            for (int i = 0; i < 4; i++)
                ok |= strcmp(top[i], it->string) == 0;
            if (!ok) {
                const char *hint = nof_suggest(it->string, top, 4);
                rc = nof_error_set(err, NOF_EINVAL, "%s.%s: unknown key%s%s%s", jpath, it->string,
                                   hint ? "; did you mean " : "", hint ? hint : "",
                                   hint ? "?" : "");
                goto done;
            }
        }
        char p[256];
        const cJSON *g = cJSON_GetObjectItemCaseSensitive(spec, "global");
        if (g) {
            snprintf(p, sizeof p, "%s.global", jpath);
            if ((rc = require_object(g, p, err)) ||
                (rc = parse_values(g, p, IN_GLOBAL, NULL, &s->global, err)))
                goto done;
        }
        if ((rc = parse_list(cJSON_GetObjectItemCaseSensitive(spec, "interfaces"), jpath,
                             "interfaces", &s->niface, (void **)&s->iface, sizeof(entry), err)))
            goto done;
        int i = 0;
        for (const cJSON *it = s->niface ? cJSON_GetObjectItemCaseSensitive(spec, "interfaces")->child
                                         : NULL;
             it; it = it->next, i++) {
            snprintf(p, sizeof p, "%s.interfaces[%d]", jpath, i);
            if ((rc = parse_iface(it, p, m, &s->iface[i], err)))
                goto done;
        }
        if ((rc = parse_list(cJSON_GetObjectItemCaseSensitive(spec, "regions"), jpath, "regions",
                             &s->nregion, (void **)&s->region, sizeof(entry), err)))
            goto done;
        i = 0;
        for (const cJSON *it = s->nregion ? cJSON_GetObjectItemCaseSensitive(spec, "regions")->child
                                          : NULL;
             it; it = it->next, i++) {
            snprintf(p, sizeof p, "%s.regions[%d]", jpath, i);
            if ((rc = parse_region(it, p, m, &s->region[i], err)))
                goto done;
        }
        if ((rc = parse_list(cJSON_GetObjectItemCaseSensitive(spec, "thinlayer"), jpath,
                             "thinlayer", &s->nthin, (void **)&s->thin, sizeof(nof_thinlayer), err)))
            goto done;
        i = 0;
        for (const cJSON *it = s->nthin ? cJSON_GetObjectItemCaseSensitive(spec, "thinlayer")->child
                                        : NULL;
             it; it = it->next, i++) {
            snprintf(p, sizeof p, "%s.thinlayer[%d]", jpath, i);
            if ((rc = parse_thin(it, p, m, &s->thin[i], err)))
                goto done;
        }
    }
done:
    if (rc) {
        nof_sizing_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

static const char *material_of(const nof_mesh *m, int32_t region)
{
    const nof_region_info *r = region == NOF_NONE ? NULL : nof_mesh_region(m, region);
    return r ? r->material : NULL;
}

/* Does interface entry e apply to a boundary (marker) between regions l and r? */
static int iface_matches(const entry *e, const nof_mesh *m, int32_t marker, int32_t l, int32_t r)
{
    switch (e->sel) {
    case SEL_BOUNDARY: return marker != NOF_NONE && e->a == marker;
    case SEL_REGION:
        if (e->b == NOF_NONE) /* one region: its outer boundary */
            return (l == e->a && r == NOF_NONE) || (r == e->a && l == NOF_NONE);
        return (l == e->a && r == e->b) || (l == e->b && r == e->a);
    case SEL_MATERIAL: {
        const char *ml = material_of(m, l), *mr = material_of(m, r);
        if (!e->mat_b)
            return (ml && !mr && strcmp(ml, e->mat_a) == 0) ||
                   (mr && !ml && strcmp(mr, e->mat_a) == 0);
        return ml && mr &&
               ((strcmp(ml, e->mat_a) == 0 && strcmp(mr, e->mat_b) == 0) ||
                (strcmp(ml, e->mat_b) == 0 && strcmp(mr, e->mat_a) == 0));
    }
    default: return 0;
    }
}

static int region_matches(const entry *e, const nof_mesh *m, int32_t region)
{
    if (e->sel == SEL_REGION)
        return e->a == region;
    const char *mat = material_of(m, region);
    return mat && strcmp(mat, e->mat_a) == 0;
}

/* The most specific value of key k among matching entries (later entries win ties). */
static int lookup(const entry *list, int n, int k, const int *match, double *v)
{
    int best = -1;
    for (int i = 0; i < n; i++)
        if (match[i] && list[i].has[k] && (best < 0 || list[i].sel >= list[best].sel))
            best = i;
    if (best < 0)
        return 0;
    *v = list[best].val[k];
    return 1;
}

static double global_or(const nof_sizing *s, int k, double def)
{
    return s->global.has[k] ? s->global.val[k] : def;
}

static int region_value(const nof_sizing *s, const nof_mesh *m, int32_t region, int k, double *v)
{
    if (region == NOF_NONE || s->nregion == 0)
        return 0;
    int match[s->nregion];
    for (int i = 0; i < s->nregion; i++)
        match[i] = region_matches(&s->region[i], m, region);
    return lookup(s->region, s->nregion, k, match, v);
}

int nof_sizing_region(const nof_sizing *s, const nof_mesh *m, int32_t region,
                      nof_region_sizing *out)
{
    double v;
    out->maxedgelength = region_value(s, m, region, K_MAXEDGE, &v) ? v
                                                                    : global_or(s, K_MAXEDGE, HUGE_VAL);
    out->maxlevel = (int32_t)(region_value(s, m, region, K_MAXLEVEL, &v)
                                  ? v
                                  : global_or(s, K_MAXLEVEL, NOF_DEFAULT_MAXLEVEL));
    out->terminateline = (int32_t)(region_value(s, m, region, K_TERMLINE, &v)
                                       ? v
                                       : global_or(s, K_TERMLINE, NOF_DEFAULT_TERMINATELINE));
    out->maxangle = region_value(s, m, region, K_MAXANGLE, &v)
                        ? v
                        : global_or(s, K_MAXANGLE, NOF_DEFAULT_MAXANGLE);
    return 0;
}

int nof_sizing_boundary(const nof_sizing *s, const nof_mesh *m, int32_t marker, int32_t left,
                        int32_t right, int32_t into, nof_boundary_sizing *out)
{
    int n = s->niface;
    int match[n > 0 ? n : 1];
    for (int i = 0; i < n; i++)
        match[i] = iface_matches(&s->iface[i], m, marker, left, right);
    double v;
    out->hloc = lookup(s->iface, n, K_HLOC, match, &v) ? v : global_or(s, K_HLOC, NOF_DEFAULT_HLOC);
    out->factor =
        lookup(s->iface, n, K_FACTOR, match, &v) ? v : global_or(s, K_FACTOR, NOF_DEFAULT_FACTOR);
    out->subdivide = (int32_t)(lookup(s->iface, n, K_SUBDIVIDE, match, &v)
                                   ? v
                                   : global_or(s, K_SUBDIVIDE, NOF_DEFAULT_SUBDIVIDE));
    nof_region_sizing rs;
    nof_sizing_region(s, m, into != NOF_NONE ? into : left, &rs);
    out->maxlevel = (int32_t)(lookup(s->iface, n, K_MAXLEVEL, match, &v) ? v : rs.maxlevel);
    double h = lookup(s->iface, n, K_HGLOB, match, &v) ? v : global_or(s, K_HGLOB, NOF_DEFAULT_HGLOB);
    /* hglob applies only where it is below the maxedgelength of the regions on both sides */
    int32_t side[2] = {left, right};
    for (int i = 0; i < 2; i++)
        if (side[i] != NOF_NONE) {
            nof_region_sizing r;
            nof_sizing_region(s, m, side[i], &r);
            if (r.maxedgelength < h)
                h = r.maxedgelength;
        }
    out->hglob = h;
    /* grows: the most specific matching entry that says "sides" decides */
    out->grows = 0;
    int best = -1;
    for (int i = 0; i < n; i++)
        if (match[i] && s->iface[i].has_sides && (best < 0 || s->iface[i].sel >= s->iface[best].sel))
            best = i;
    if (best >= 0 && into != NOF_NONE && (into == left || into == right))
        for (int k = 0; k < s->iface[best].nsides; k++)
            if (s->iface[best].side_region[k] == into)
                out->grows = 1;
    return 0;
}

int nof_sizing_global(const nof_sizing *s, nof_global_sizing *out)
{
    out->balance = (int32_t)global_or(s, K_BALANCE, 1);
    out->refine = (int32_t)global_or(s, K_REFINE, 1);
    out->maxangle = global_or(s, K_MAXANGLE, NOF_DEFAULT_MAXANGLE);
    out->nthinlayers = s->nthin;
    return 0;
}

int nof_sizing_thinlayer(const nof_sizing *s, int32_t k, nof_thinlayer *out)
{
    if (k < 0 || k >= s->nthin)
        return NOF_EINVAL;
    *out = s->thin[k];
    return 0;
}

static void add_values(cJSON *o, const entry *e)
{
    for (int k = 0; k < NKEYS; k++)
        if (e->has[k]) {
            if (key_is_bool[k])
                cJSON_AddBoolToObject(o, key_names[k], e->val[k] != 0);
            else
                cJSON_AddNumberToObject(o, key_names[k], e->val[k]);
        }
}

cJSON *nof_sizing_json(const nof_sizing *s)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *g = cJSON_AddObjectToObject(o, "global");
    add_values(g, &s->global);
    cJSON *ifs = cJSON_AddArrayToObject(o, "interfaces");
    for (int i = 0; i < s->niface; i++) {
        cJSON *e = cJSON_CreateObject();
        add_values(e, &s->iface[i]);
        cJSON_AddNumberToObject(e, "selector_specificity", s->iface[i].sel);
        cJSON_AddItemToArray(ifs, e);
    }
    cJSON_AddNumberToObject(o, "regions", s->nregion);
    cJSON_AddNumberToObject(o, "thinlayer", s->nthin);
    return o;
}
