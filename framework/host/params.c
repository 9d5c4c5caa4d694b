#include "host/params.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/suggest.h"

const char *nof_param_type_name(int type)
{
    switch (type) {
    case NOF_PT_BOOL: return "bool";
    case NOF_PT_INT: return "int";
    case NOF_PT_REAL: return "real";
    case NOF_PT_STRING: return "string";
    case NOF_PT_CHOICE: return "choice";
    default: return "?";
    }
}

void nof_param_default_text(const nof_param_decl *d, char *buf, size_t n)
{
    switch (d->type) {
    case NOF_PT_BOOL: snprintf(buf, n, "%s", d->def != 0 ? "true" : "false"); break;
    case NOF_PT_INT: snprintf(buf, n, "%.0f", d->def); break;
    case NOF_PT_REAL: snprintf(buf, n, "%g", d->def); break;
    default: snprintf(buf, n, "\"%s\"", d->def_str ? d->def_str : ""); break;
    }
}

static int choice_ok(const nof_param_decl *d, const char *s)
{
    for (const char *const *c = d->choices; c && *c; c++)
        if (strcmp(*c, s) == 0)
            return 1;
    return 0;
}

static void choices_text(const nof_param_decl *d, char *buf, size_t n)
{
    buf[0] = '\0';
    for (const char *const *c = d->choices; c && *c; c++) {
        if (c != d->choices)
            strncat(buf, ", ", n - strlen(buf) - 1);
        strncat(buf, *c, n - strlen(buf) - 1);
    }
}

static int set_value(const nof_param_decl *d, const cJSON *it, const char *jpath,
                     const char *pname, nof_param_value *v, nof_error *err)
{
    const char *key = d->name;
    switch (d->type) {
    case NOF_PT_BOOL:
        if (!cJSON_IsBool(it))
            return nof_error_set(err, NOF_EINVAL, "%s.%s: %s expects true or false", jpath, key,
                                 pname);
        v->num = cJSON_IsTrue(it);
        break;
    case NOF_PT_INT:
    case NOF_PT_REAL: {
        if (!cJSON_IsNumber(it))
            return nof_error_set(err, NOF_EINVAL, "%s.%s: %s expects a number", jpath, key, pname);
        double x = it->valuedouble;
        if (!isfinite(x))
            return nof_error_set(err, NOF_EINVAL, "%s.%s: not a finite number", jpath, key);
        if (d->type == NOF_PT_INT && x != floor(x))
            return nof_error_set(err, NOF_EINVAL, "%s.%s: %s expects an integer, got %g", jpath,
                                 key, pname, x);
        if (x < d->min || x > d->max)
            return nof_error_set(err, NOF_EINVAL, "%s.%s: %g is out of range [%g, %g]%s%s",
                                 jpath, key, x, d->min, d->max, d->unit && *d->unit ? " " : "",
                                 d->unit ? d->unit : "");
        v->num = x;
        break;
    }
    case NOF_PT_STRING:
    case NOF_PT_CHOICE:
        if (!cJSON_IsString(it))
            return nof_error_set(err, NOF_EINVAL, "%s.%s: %s expects a string", jpath, key, pname);
        if (d->type == NOF_PT_CHOICE && !choice_ok(d, it->valuestring)) {
            char buf[512];
            choices_text(d, buf, sizeof buf);
            return nof_error_set(err, NOF_EINVAL, "%s.%s: '%s' is not one of: %s", jpath, key,
                                 it->valuestring, buf);
        }
        free(v->str);
        v->str = strdup(it->valuestring);
        if (!v->str)
            return NOF_ENOMEM;
        break;
    default:
        return nof_error_set(err, NOF_EABI, "%s.%s: plugin declares an unknown type", jpath, key);
    }
    v->set = 1;
    return 0;
}

int nof_params_parse(const nof_plugin *p, const cJSON *obj, const char *jpath, nof_params *out,
                     nof_error *err)
{
    memset(out, 0, sizeof *out);
    out->plugin = p;
    out->n = p->nparams;
    out->v = calloc((size_t)(p->nparams > 0 ? p->nparams : 1), sizeof *out->v);
    if (!out->v)
        return NOF_ENOMEM;
    int rc = 0;
    for (int i = 0; i < p->nparams && rc == 0; i++) {
        const nof_param_decl *d = &p->params[i];
        if (!d->name)
            rc = nof_error_set(err, NOF_EABI, "plugin %s: parameter %d has no name", p->name, i);
        else if (d->type == NOF_PT_STRING || d->type == NOF_PT_CHOICE) {
            out->v[i].str = strdup(d->def_str ? d->def_str : "");
            if (!out->v[i].str)
                rc = NOF_ENOMEM;
        } else
            out->v[i].num = d->def;
    }
    if (rc == 0 && obj && !cJSON_IsNull(obj)) {
        if (!cJSON_IsObject(obj))
            rc = nof_error_set(err, NOF_EINVAL, "%s: expected an object of parameters", jpath);
        for (const cJSON *it = rc ? NULL : obj->child; it && rc == 0; it = it->next) {
            int idx = -1;
            for (int i = 0; i < p->nparams; i++)
                if (strcmp(p->params[i].name, it->string) == 0)
                    idx = i;
            if (idx < 0) {
                const char *names[256];
                int nn = p->nparams < 256 ? p->nparams : 256;
                for (int i = 0; i < nn; i++)
                    names[i] = p->params[i].name;
                const char *hint = nof_suggest(it->string, names, nn);
                rc = nof_error_set(err, NOF_EINVAL, "%s.%s: unknown parameter of %s%s%s%s", jpath,
                                   it->string, p->name, hint ? "; did you mean " : "",
                                   hint ? hint : "", hint ? "?" : "");
            } else if (out->v[idx].set) {
                rc = nof_error_set(err, NOF_EINVAL, "%s.%s: given twice", jpath, it->string);
            } else {
                rc = set_value(&p->params[idx], it, jpath, p->name, &out->v[idx], err);
            }
        }
    }
    if (rc)
        nof_params_free(out);
    return rc;
}

void nof_params_free(nof_params *ps)
{
    if (!ps || !ps->v)
        return;
    for (int i = 0; i < ps->n; i++)
        free(ps->v[i].str);
    free(ps->v);
    ps->v = NULL;
    ps->n = 0;
}
