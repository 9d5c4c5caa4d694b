#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "io/io_internal.h"
#include "pipeline/pipeline.h"

int nof_json_load(const char *path, cJSON **out, nof_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return nof_error_set(err, NOF_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + len, 1, cap - len - 1, f)) > 0) {
        len += got;
        if (len + 1 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    int rd_err = ferror(f);
    fclose(f);
    if (!buf)
        return NOF_ENOMEM;
    if (rd_err) {
        free(buf);
        return nof_error_set(err, NOF_EIO, "%s: read error", path);
    }
    buf[len] = '\0';
    if (strlen(buf) != len) {
        free(buf);
        return nof_error_set(err, NOF_EPARSE, "%s: not a text file (NUL byte)", path);
    }
    const char *end = NULL;
    cJSON *j = cJSON_ParseWithOpts(buf, &end, 1);
    if (!j) {
        const char *at = end ? end : cJSON_GetErrorPtr();
        if (!at || at < buf || at > buf + len)
            at = buf + len;
        int line = 1, col = 1;
        for (const char *c = buf; c < at; c++) {
            if (*c == '\n') {
                line++;
                col = 1;
            } else
                col++;
        }
        char near[24] = "";
        size_t k = 0;
        for (const char *c = at; *c && *c != '\n' && k + 1 < sizeof near; c++)
            near[k++] = *c;
        near[k] = '\0';
        nof_error_set(err, NOF_EPARSE, "%s:%d:%d: malformed JSON%s%s%s", path, line, col,
                      k ? " near '" : " (unexpected end of file)", near, k ? "'" : "");
        free(buf);
        return NOF_EPARSE;
    }
    free(buf);
    *out = j;
    return 0;
}

/* Splits "a.b[2].c" one step at a time. */
static const char *next_token(const char *p, char *name, size_t n, long *index)
{
    *index = -1;
    size_t k = 0;
    if (*p == '[') {
        char *end;
        *index = strtol(p + 1, &end, 10);
        if (end == p + 1 || *end != ']')
            return NULL;
        p = end + 1;
        name[0] = '\0';
    } else {
        while (*p && *p != '.' && *p != '[' && k + 1 < n)
            name[k++] = *p++;
        name[k] = '\0';
        if (k == 0)
            return NULL;
    }
    if (*p == '.')
        p++;
    return p;
}

typedef struct path_token {
    char name[128]; /* object key, or "" for an array index */
    long index;
} path_token;

int nof_json_set(cJSON *root, const char *assignment, nof_error *err)
{
    const char *eq = strchr(assignment, '=');
    if (!eq || eq == assignment)
        return nof_error_set(err, NOF_EINVAL, "--set %s: expected KEY=VALUE", assignment);
    char key[512];
    size_t kl = (size_t)(eq - assignment);
    if (kl >= sizeof key)
        return nof_error_set(err, NOF_EINVAL, "--set: key too long");
    memcpy(key, assignment, kl);
    key[kl] = '\0';
    path_token tok[32];
    int nt = 0;
    for (const char *p = key; *p;) {
        if (nt == 32 || !(p = next_token(p, tok[nt].name, sizeof tok[nt].name, &tok[nt].index)))
            return nof_error_set(err, NOF_EINVAL, "--set %s: malformed key", key);
        nt++;
    }
    /* walk to the container of the last token, creating missing objects */
    cJSON *cur = root;
    for (int i = 0; i + 1 < nt; i++) {
        cJSON *child = tok[i].index >= 0
                           ? (cJSON_IsArray(cur) ? cJSON_GetArrayItem(cur, (int)tok[i].index) : NULL)
                           : (cJSON_IsObject(cur) ? cJSON_GetObjectItemCaseSensitive(cur, tok[i].name)
                                                  : NULL);
        if (!child && tok[i].index < 0 && cJSON_IsObject(cur))
            child = cJSON_AddObjectToObject(cur, tok[i].name);
        if (!child)
            return nof_error_set(err, NOF_EINVAL, "--set %s: no such place in the pipeline", key);
        cur = child;
    }
    /* the whole value must be JSON: "2d-cdt" is a bare word, not the number 2 */
    cJSON *v = cJSON_ParseWithOpts(eq + 1, NULL, 1);
    if (!v)
        v = cJSON_CreateString(eq + 1); /* a bare word is a string */
    if (!v)
        return NOF_ENOMEM;
    const path_token *t = &tok[nt - 1];
    if (t->index >= 0) {
        if (!cJSON_IsArray(cur) || t->index >= cJSON_GetArraySize(cur)) {
            cJSON_Delete(v);
            return nof_error_set(err, NOF_EINVAL, "--set %s: no element [%ld]", key, t->index);
        }
        cJSON_ReplaceItemInArray(cur, (int)t->index, v);
    } else if (!cJSON_IsObject(cur)) {
        cJSON_Delete(v);
        return nof_error_set(err, NOF_EINVAL, "--set %s: not inside an object", key);
    } else if (cJSON_GetObjectItemCaseSensitive(cur, t->name)) {
        cJSON_ReplaceItemInObjectCaseSensitive(cur, t->name, v);
    } else {
        cJSON_AddItemToObject(cur, t->name, v);
    }
    return 0;
}

long nof_peak_rss_bytes(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        return -1;
    return ru.ru_maxrss * 1024L;
}

int nof_write_text_atomic(const char *path, const char *text, nof_error *err)
{
    io_out out;
    int rc = io_out_open(&out, path, err);
    if (rc)
        return rc;
    if (fputs(text, out.f) < 0) {
        io_out_abort(&out, 1);
        return nof_error_set(err, NOF_EIO, "%s: write error", path);
    }
    return io_out_commit(&out, 1, err);
}
