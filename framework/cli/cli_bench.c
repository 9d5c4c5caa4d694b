/* noffset bench: runs pipelines side by side on the same geometries, each several times in
 * its own process (so peak memory is per run), and prints their figures with ratios. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "cli/cli.h"
#include "pipeline/pipeline.h"

#define MAX_PIPES 8
#define MAX_GEOMS 64

typedef struct row {
    char key[160];
    double med[MAX_PIPES], lo[MAX_PIPES], hi[MAX_PIPES];
    int have[MAX_PIPES];
    int timing; /* show min..max */
} row;

typedef struct table {
    int nrows, cap;
    row *rows;
} table;

static row *table_row(table *t, const char *key)
{
    for (int i = 0; i < t->nrows; i++)
        if (strcmp(t->rows[i].key, key) == 0)
            return &t->rows[i];
    if (t->nrows == t->cap) {
        int cap = t->cap ? 2 * t->cap : 32;
        row *r = realloc(t->rows, sizeof *r * (size_t)cap);
        if (!r)
            return NULL;
        t->rows = r;
        t->cap = cap;
    }
    row *r = &t->rows[t->nrows++];
    memset(r, 0, sizeof *r);
    snprintf(r->key, sizeof r->key, "%s", key);
    return r;
}

static int dbl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void put(table *t, const char *key, int p, double *v, int n, int timing)
{
    row *r = table_row(t, key);
    if (!r || n == 0)
        return;
    qsort(v, (size_t)n, sizeof *v, dbl_cmp);
    r->med[p] = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    r->lo[p] = v[0];
    r->hi[p] = v[n - 1];
    r->have[p] = 1;
    r->timing |= timing;
}

/* Runs `noffset run` in a child; returns its report (NULL on failure, message in err). */
static cJSON *run_once(const char *pipe, const char *geom, char **sets, int nsets, const char *tmp,
                       nof_error *err)
{
    char *argv[64];
    int n = 0;
    argv[n++] = "noffset";
    argv[n++] = "run";
    argv[n++] = (char *)pipe;
    if (geom) {
        argv[n++] = "-i";
        argv[n++] = (char *)geom;
    }
    argv[n++] = "-o";
    argv[n++] = "none";
    argv[n++] = "-q";
    argv[n++] = "--report";
    argv[n++] = (char *)tmp;
    argv[n++] = "--set";
    argv[n++] = "check.require=none"; /* run the verifier, report its verdict, never fail */
    for (int i = 0; i < nsets && n < 60; i++) {
        argv[n++] = "--set";
        argv[n++] = sets[i];
    }
    argv[n] = NULL;
    char errfile[4200];
    snprintf(errfile, sizeof errfile, "%s.err", tmp);
    pid_t pid = fork();
    if (pid < 0) {
        nof_error_set(err, NOF_EIO, "fork: %s", strerror(errno));
        return NULL;
    }
    if (pid == 0) {
        FILE *e = freopen(errfile, "w", stderr);
        (void)e;
        execv("/proc/self/exe", argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char line[1024] = "";
        FILE *e = fopen(errfile, "r");
        if (e) {
            if (!fgets(line, sizeof line, e))
                line[0] = '\0';
            fclose(e);
        }
        line[strcspn(line, "\n")] = '\0';
        nof_error_set(err, NOF_EALGO, "%s on %s: %s", pipe, geom ? geom : "its input",
                      line[0] ? line : "failed");
        remove(errfile);
        return NULL;
    }
    remove(errfile);
    cJSON *r = NULL;
    nof_json_load(tmp, &r, err);
    remove(tmp);
    return r;
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : cJSON_IsBool(v) ? cJSON_IsTrue(v) : NAN;
}

/* Every number (and boolean) below o as a row "prefix.key.key"; arrays of objects are
 * indexed by their "name" (or position).  Timings of the verifier itself are skipped. */
static void collect_numbers(table *t, int p, const cJSON *o, const char *prefix)
{
    int i = 0;
    for (const cJSON *c = o->child; c; c = c->next, i++) {
        char key[160];
        const cJSON *nm = cJSON_IsObject(c) ? cJSON_GetObjectItemCaseSensitive(c, "name") : NULL;
        if (c->string)
            snprintf(key, sizeof key, "%s.%s", prefix, c->string);
        else if (cJSON_IsString(nm) && cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(c, "side")))
            snprintf(key, sizeof key, "%s[%s side %d]", prefix, nm->valuestring,
                     cJSON_GetObjectItemCaseSensitive(c, "side")->valueint);
        else if (cJSON_IsString(nm))
            snprintf(key, sizeof key, "%s[%s]", prefix, nm->valuestring);
        else
            snprintf(key, sizeof key, "%s[%d]", prefix, i);
        if (c->string && (strcmp(c->string, "wall_s") == 0 || strstr(c->string, "time")))
            continue;
        if (cJSON_IsNumber(c) || cJSON_IsBool(c)) {
            double x = cJSON_IsBool(c) ? cJSON_IsTrue(c) : c->valuedouble;
            put(t, key, p, &x, 1, 0);
        } else if ((cJSON_IsObject(c) || cJSON_IsArray(c)) && strlen(key) < 120) {
            collect_numbers(t, p, c, key);
        }
    }
}

/* Collects the figures of `runs` reports of pipeline p into the table. */
static void collect(table *t, int p, cJSON **runs, int nruns)
{
    double v[256];
    const cJSON *stages = cJSON_GetObjectItemCaseSensitive(runs[0], "stages");
    int ns = cJSON_GetArraySize(stages);
    for (int k = 0; k < ns; k++) {
        const cJSON *s0 = cJSON_GetArrayItem(stages, k);
        const cJSON *pl = cJSON_GetObjectItemCaseSensitive(s0, "plugin");
        char key[160];
        snprintf(key, sizeof key, "time %s [ms]", cJSON_IsString(pl) ? pl->valuestring : "?");
        int n = 0;
        for (int r = 0; r < nruns; r++)
            v[n++] = 1e3 * num(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(runs[r], "stages"), k),
                               "wall_s");
        put(t, key, p, v, n, 1);
        /* the plugin's own figures (deterministic: first run) */
        const cJSON *fig = cJSON_GetObjectItemCaseSensitive(s0, "figures");
        for (const cJSON *f = fig ? fig->child : NULL; f; f = f->next) {
            if (!cJSON_IsNumber(f))
                continue;
            snprintf(key, sizeof key, "%s: %s", cJSON_IsString(pl) ? pl->valuestring : "?",
                     f->string);
            double x = f->valuedouble;
            put(t, key, p, &x, 1, 0);
        }
    }
    int n = 0;
    for (int r = 0; r < nruns; r++) {
        double sum = 0;
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(runs[r], "stages");
        for (const cJSON *s = st ? st->child : NULL; s; s = s->next)
            sum += num(s, "wall_s");
        v[n++] = 1e3 * sum;
    }
    put(t, "time total, stages [ms]", p, v, n, 1);
    n = 0;
    for (int r = 0; r < nruns; r++)
        v[n++] = num(runs[r], "peak_rss_bytes") / 1e6;
    put(t, "peak memory [MB]", p, v, n, 1);
    static const char *const mesh_keys[] = {"points", "elements", "cells", "front_edges", "max_layer"};
    const cJSON *mesh = cJSON_GetObjectItemCaseSensitive(runs[0], "mesh");
    for (int i = 0; i < 5; i++) {
        double x = num(mesh, mesh_keys[i]);
        if (!isnan(x)) {
            char key[64];
            snprintf(key, sizeof key, "mesh %s", mesh_keys[i]);
            put(t, key, p, &x, 1, 0);
        }
    }
    /* the verifier's verdict and figures: every number of its report, nested objects
     * flattened to dotted keys (quality.aspect_ratio.median, ...) */
    const cJSON *chk = cJSON_GetObjectItemCaseSensitive(runs[0], "check");
    if (chk)
        collect_numbers(t, p, chk, "check");
}

static void print_table(const table *t, int np, char **pipes, const char *geom)
{
    printf("\n== %s\n%-52s", geom, "");
    for (int p = 0; p < np; p++) {
        const char *b = strrchr(pipes[p], '/');
        printf(" %c: %-20.20s", 'A' + p, b ? b + 1 : pipes[p]);
    }
    for (int p = 1; p < np; p++)
        printf(" %c/A   ", 'A' + p);
    printf("\n");
    for (int i = 0; i < t->nrows; i++) {
        const row *r = &t->rows[i];
        printf("%-52.52s", r->key);
        for (int p = 0; p < np; p++) {
            char cell[64];
            if (!r->have[p])
                snprintf(cell, sizeof cell, "-");
            else if (r->timing)
                snprintf(cell, sizeof cell, "%.3g [%.3g..%.3g]", r->med[p], r->lo[p], r->hi[p]);
            else
                snprintf(cell, sizeof cell, "%.6g", r->med[p]);
            printf(" %-23s", cell);
        }
        for (int p = 1; p < np; p++) {
            if (r->have[0] && r->have[p] && r->med[0] != 0)
                printf(" %-6.3g", r->med[p] / r->med[0]);
            else
                printf(" %-6s", "-");
        }
        printf("\n");
    }
}

static cJSON *table_json(const table *t, int np)
{
    cJSON *o = cJSON_CreateObject();
    for (int i = 0; i < t->nrows; i++) {
        const row *r = &t->rows[i];
        cJSON *a = cJSON_AddArrayToObject(o, r->key);
        for (int p = 0; p < np; p++) {
            if (!r->have[p]) {
                cJSON_AddItemToArray(a, cJSON_CreateNull());
                continue;
            }
            cJSON *c = cJSON_CreateObject();
            cJSON_AddNumberToObject(c, "median", r->med[p]);
            if (r->timing) {
                cJSON_AddNumberToObject(c, "min", r->lo[p]);
                cJSON_AddNumberToObject(c, "max", r->hi[p]);
            }
            if (p > 0 && r->have[0] && r->med[0] != 0)
                cJSON_AddNumberToObject(c, "ratio_to_A", r->med[p] / r->med[0]);
            cJSON_AddItemToArray(a, c);
        }
    }
    return o;
}

int nof_cli_bench(int argc, char **argv)
{
    char *pipes[MAX_PIPES], *geoms[MAX_GEOMS], *sets[16];
    int np = 0, ng = 0, ns = 0, runs = 5, json = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-i") == 0 && i + 1 < argc && ng < MAX_GEOMS)
            geoms[ng++] = argv[++i];
        else if (strcmp(argv[i], "-n") == 0 && i + 1 < argc) {
            runs = atoi(argv[++i]);
            if (runs < 1 || runs > 200) {
                fprintf(stderr, "noffset bench: -n takes 1 to 200 runs\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc && ns < 16)
            sets[ns++] = argv[++i];
        else if (argv[i][0] != '-' && np < MAX_PIPES)
            pipes[np++] = argv[i];
        else {
            fprintf(stderr, "noffset bench: unexpected argument %s (see noffset --help)\n", argv[i]);
            return 2;
        }
    }
    if (np < 1) {
        fprintf(stderr, "noffset bench: give at least one pipeline (see noffset --help)\n");
        return 2;
    }
    char tmpl[] = "/tmp/noffset-bench-XXXXXX";
    if (!mkdtemp(tmpl)) {
        fprintf(stderr, "noffset bench: cannot create a temporary folder\n");
        return 1;
    }
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s/report.json", tmpl);
    int ngeo = ng ? ng : 1;
    cJSON *out = json ? cJSON_CreateObject() : NULL;
    if (out) {
        cJSON *pl = cJSON_AddArrayToObject(out, "pipelines");
        for (int p = 0; p < np; p++)
            cJSON_AddItemToArray(pl, cJSON_CreateString(pipes[p]));
        cJSON_AddNumberToObject(out, "runs", runs);
    }
    cJSON *geo_out = out ? cJSON_AddObjectToObject(out, "geometries") : NULL;
    int rc = 0;
    for (int g = 0; g < ngeo && rc == 0; g++) {
        table t = {0};
        for (int p = 0; p < np && rc == 0; p++) {
            cJSON *reports[200] = {0};
            int nr = 0;
            for (int r = 0; r < runs; r++) {
                nof_error err = {0};
                cJSON *rep = run_once(pipes[p], ng ? geoms[g] : NULL, sets, ns, tmp, &err);
                if (!rep) {
                    fprintf(stderr, "noffset bench: %s\n", err.msg);
                    rc = 1;
                    break;
                }
                reports[nr++] = rep;
            }
            if (rc == 0)
                collect(&t, p, reports, nr);
            for (int r = 0; r < nr; r++)
                cJSON_Delete(reports[r]);
        }
        const char *gname = ng ? geoms[g] : "(each pipeline's input)";
        if (rc == 0) {
            if (out)
                cJSON_AddItemToObject(geo_out, gname, table_json(&t, np));
            else
                print_table(&t, np, pipes, gname);
        }
        free(t.rows);
    }
    rmdir(tmpl);
    if (out) {
        if (rc == 0) {
            char *text = cJSON_Print(out);
            if (text)
                puts(text);
            free(text);
        }
        cJSON_Delete(out);
    }
    return rc;
}
