/* The geometry sidecar <base>.json: region and boundary tables, "suggested" block. */
#include "io/io_internal.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"

/* line number of position pos in text (1-based) */
static int line_of(const char *text, const char *pos)
{
    int line = 1;
    for (const char *c = text; c < pos && *c; c++)
        line += *c == '\n';
    return line;
}

/* cJSON keeps no positions: the line of an unknown key is that of its first quoted
 * occurrence in the text, which is where an unknown key normally is. */
static int key_line(const char *text, const char *key)
{
    size_t n = strlen(key);
    for (const char *c = strchr(text, '"'); c; c = strchr(c + 1, '"'))
        if (strncmp(c + 1, key, n) == 0 && c[n + 1] == '"')
            return line_of(text, c);
    return 0;
}

static int only_keys(const char *path, const char *text, const cJSON *obj, const char *where,
                     const char *const *keys, nof_error *err)
{
    for (const cJSON *it = obj->child; it; it = it->next) {
        int ok = 0;
        for (int k = 0; keys[k]; k++)
            ok |= strcmp(it->string, keys[k]) == 0;
        int line = ok ? 0 : key_line(text, it->string);
        if (!ok && line)
            return nof_error_set(err, NOF_EPARSE, "%s:%d: %s%sunknown key '%s'", path, line, where,
                                 *where ? ": " : "", it->string);
        if (!ok)
            return nof_error_set(err, NOF_EPARSE, "%s: %s%sunknown key '%s'", path, where,
                                 *where ? ": " : "", it->string);
    }
    return 0;
}

static int parse_id(const char *s, int32_t *id)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*s || *end || errno || v < INT32_MIN || v > INT32_MAX)
        return -1;
    *id = (int32_t)v;
    return 0;
}

static int valid_name(const char *s)
{
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z')))
        return 0;
    for (s++; *s; s++)
        if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') ||
              *s == '_'))
            return 0;
    return 1;
}

static const char *string_member(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static int load_tables(const char *path, const char *text, const cJSON *root, nof_mesh *m,
                       nof_error *err)
{
    static const char *const top[] = {"units",     "dimension",   "regions", "boundaries",
                                      "suggested", "description", NULL};
    static const char *const rkeys[] = {"name", "material", NULL};
    static const char *const bkeys[] = {"name", "kind", NULL};
    static const char *const kinds[] = {"unknown", "interface", "contact", "artificial"};
    if (!cJSON_IsObject(root))
        return nof_error_set(err, NOF_EPARSE, "%s: the sidecar is not a JSON object", path);
    int rc = only_keys(path, text, root, "", top, err);
    if (rc)
        return rc;
    const cJSON *units = cJSON_GetObjectItemCaseSensitive(root, "units");
    if (units && (!cJSON_IsString(units) || strcmp(units->valuestring, "um") != 0))
        return nof_error_set(err, NOF_EUNSUP, "%s: units: only \"um\" is supported", path);
    const cJSON *dim = cJSON_GetObjectItemCaseSensitive(root, "dimension");
    if (dim && (!cJSON_IsNumber(dim) || dim->valuedouble != m->dim))
        return nof_error_set(err, NOF_EGEOM, "%s: dimension: the geometry is %dD", path, m->dim);
    const cJSON *regions = cJSON_GetObjectItemCaseSensitive(root, "regions");
    if (regions && !cJSON_IsObject(regions))
        return nof_error_set(err, NOF_EPARSE, "%s: regions: not an object", path);
    for (const cJSON *r = regions ? regions->child : NULL; r; r = r->next) {
        char where[96];
        snprintf(where, sizeof where, "regions.%s", r->string);
        int32_t id;
        if (parse_id(r->string, &id))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: the key is no integer id", path, where);
        if (!cJSON_IsObject(r))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: not an object", path, where);
        if ((rc = only_keys(path, text, r, where, rkeys, err)))
            return rc;
        const char *name = string_member(r, "name"), *mat = string_member(r, "material");
        if (!name || !valid_name(name))
            return nof_error_set(err, NOF_EPARSE,
                                 "%s: %s.name: missing or not [A-Za-z][A-Za-z0-9_]*", path, where);
        if (cJSON_GetObjectItemCaseSensitive(r, "material") && !mat)
            return nof_error_set(err, NOF_EPARSE, "%s: %s.material: not a string", path, where);
        if (nof_mesh_region(m, id))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: region id given twice", path, where);
        for (int32_t i = 0; i < m->nregions; i++)
            if (strcmp(m->regions[i].name, name) == 0)
                return nof_error_set(err, NOF_EPARSE, "%s: %s.name: '%s' is used twice", path,
                                     where, name);
        if (nof_mesh_add_region(m, id, name, mat ? mat : ""))
            return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    const cJSON *bnds = cJSON_GetObjectItemCaseSensitive(root, "boundaries");
    if (bnds && !cJSON_IsObject(bnds))
        return nof_error_set(err, NOF_EPARSE, "%s: boundaries: not an object", path);
    for (const cJSON *b = bnds ? bnds->child : NULL; b; b = b->next) {
        char where[96];
        snprintf(where, sizeof where, "boundaries.%s", b->string);
        int32_t marker;
        if (parse_id(b->string, &marker))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: the key is no integer marker", path,
                                 where);
        if (!cJSON_IsObject(b))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: not an object", path, where);
        if ((rc = only_keys(path, text, b, where, bkeys, err)))
            return rc;
        const char *name = string_member(b, "name"), *kind = string_member(b, "kind");
        if (!name || !valid_name(name))
            return nof_error_set(err, NOF_EPARSE,
                                 "%s: %s.name: missing or not [A-Za-z][A-Za-z0-9_]*", path, where);
        int32_t k = -1;
        for (int i = 1; kind && i < 4; i++)
            if (strcmp(kind, kinds[i]) == 0)
                k = i;
        if (k < 0)
            return nof_error_set(err, NOF_EPARSE,
                                 "%s: %s.kind: must be \"interface\", \"contact\" or "
                                 "\"artificial\"",
                                 path, where);
        if (nof_mesh_boundary(m, marker))
            return nof_error_set(err, NOF_EPARSE, "%s: %s: marker given twice", path, where);
        for (int32_t i = 0; i < m->nboundaries; i++)
            if (strcmp(m->boundaries[i].name, name) == 0)
                return nof_error_set(err, NOF_EPARSE, "%s: %s.name: '%s' is used twice", path,
                                     where, name);
        for (int32_t i = 0; i < m->nregions; i++)
            if (strcmp(m->regions[i].name, name) == 0)
                return nof_error_set(err, NOF_EPARSE, "%s: %s.name: '%s' is also a region name",
                                     path, where, name);
        if (nof_mesh_add_boundary_info(m, marker, name, k))
            return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    const cJSON *sugg = cJSON_GetObjectItemCaseSensitive(root, "suggested");
    if (sugg && !cJSON_IsObject(sugg))
        return nof_error_set(err, NOF_EPARSE, "%s: suggested: not an object", path);
    return 0;
}

int nof_read_sidecar(const char *json_path, nof_mesh *m, cJSON **suggested, nof_error *err)
{
    if (suggested)
        *suggested = NULL;
    io_lines L;
    int rc = io_lines_open(&L, json_path, err);
    if (rc)
        return rc;
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(L.buf, &end, 1);
    if (!root) {
        const char *at = end ? end : cJSON_GetErrorPtr();
        rc = nof_error_set(err, NOF_EPARSE, "%s:%d: malformed JSON", json_path,
                           at ? line_of(L.buf, at) : 1);
    } else {
        rc = load_tables(json_path, L.buf, root, m, err);
        if (rc == 0 && suggested)
            *suggested = cJSON_DetachItemFromObjectCaseSensitive(root, "suggested");
        cJSON_Delete(root);
    }
    io_lines_close(&L);
    return rc;
}
