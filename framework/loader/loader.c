#include "loader/loader.h"

#include <dirent.h>
#include <ltdl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_DIRS 32
#define MAX_LOADED 256

static char *dirs[MAX_DIRS];
static int ndirs, nfixed; /* nfixed: the env/exe dirs appended at init, kept last */
static nof_loaded_plugin loaded[MAX_LOADED];
static int nloaded;
static int lt_ready;
static char search_buf[8192];

static int push_dir(const char *d, int at_front)
{
    if (!d || !*d || ndirs >= MAX_DIRS)
        return 0;
    for (int i = 0; i < ndirs; i++)
        if (strcmp(dirs[i], d) == 0)
            return 0;
    char *c = nof_strdup(d);
    if (!c)
        return NOF_ENOMEM;
    if (at_front) {
        /* user dirs go before the environment and the binary's own folders */
        int pos = ndirs - nfixed;
        memmove(dirs + pos + 1, dirs + pos, sizeof(char *) * (size_t)nfixed);
        dirs[pos] = c;
    } else {
        dirs[ndirs] = c;
    }
    ndirs++;
    return 1;
}

static void push_fixed_dir(const char *d)
{
    char *r = realpath(d, NULL);
    if (r && push_dir(r, 0) == 1)
        nfixed++;
    free(r);
}

int nof_loader_add_dir(const char *dir) { return push_dir(dir, 1) < 0 ? NOF_ENOMEM : 0; }

static void add_exe_dirs(void)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return;
    *slash = '\0'; /* .../bin */
    char buf[4200];
    snprintf(buf, sizeof buf, "%s/../plugins", exe);
    push_fixed_dir(buf);
    snprintf(buf, sizeof buf, "%s/../lib/noffset/plugins", exe);
    push_fixed_dir(buf);
}

int nof_loader_init(nof_error *err)
{
    if (!lt_ready) {
        if (lt_dlinit() != 0)
            return nof_error_set(err, NOF_EIO, "cannot initialise libltdl: %s", lt_dlerror());
        lt_ready = 1;
    }
    const char *env = getenv("NOFFSET_PLUGIN_PATH");
    if (env) {
        char *copy = nof_strdup(env), *save = NULL;
        if (!copy)
            return NOF_ENOMEM;
        for (char *tok = strtok_r(copy, ":", &save); tok; tok = strtok_r(NULL, ":", &save))
            push_fixed_dir(tok);
        free(copy);
    }
    add_exe_dirs();
    return 0;
}

void nof_loader_exit(void)
{
    for (int i = 0; i < nloaded; i++) {
        lt_dlclose((lt_dlhandle)loaded[i].handle);
        free(loaded[i].path);
    }
    nloaded = 0;
    for (int i = 0; i < ndirs; i++)
        free(dirs[i]);
    ndirs = nfixed = 0;
    if (lt_ready) {
        lt_dlexit();
        lt_ready = 0;
    }
}

const char *nof_loader_search_path(void)
{
    search_buf[0] = '\0';
    for (int i = 0; i < ndirs; i++) {
        if (i)
            strncat(search_buf, ":", sizeof search_buf - strlen(search_buf) - 1);
        strncat(search_buf, dirs[i], sizeof search_buf - strlen(search_buf) - 1);
    }
    return ndirs ? search_buf : "(empty)";
}

typedef const nof_plugin *(*entry_fn)(void);

/* Opens one file and validates its descriptor.  `want` is the expected plugin name or
 * NULL (for listing). */
static int open_file(const char *path, const char *want, const nof_loaded_plugin **out,
                     nof_error *err)
{
    for (int i = 0; i < nloaded; i++)
        if (strcmp(loaded[i].path, path) == 0) {
            *out = &loaded[i];
            return 0;
        }
    if (nloaded >= MAX_LOADED)
        return nof_error_set(err, NOF_EINVAL, "%s: too many plugins loaded", path);
    lt_dlhandle h = lt_dlopen(path);
    if (!h)
        return nof_error_set(err, NOF_EABI, "%s: cannot load: %s", path, lt_dlerror());
    entry_fn entry = (entry_fn)(uintptr_t)lt_dlsym(h, NOF_PLUGIN_ENTRY_SYMBOL);
    if (!entry) {
        lt_dlclose(h);
        return nof_error_set(err, NOF_EABI,
                             "%s: not a noffset plugin (no entry symbol %s)", path,
                             NOF_PLUGIN_ENTRY_SYMBOL);
    }
    const nof_plugin *d = entry();
    if (!d) {
        lt_dlclose(h);
        return nof_error_set(err, NOF_EABI, "%s: %s returned no descriptor", path,
                             NOF_PLUGIN_ENTRY_SYMBOL);
    }
    /* abi_version and struct_size are frozen fields: readable from any plugin */
    if (NOF_ABI_MAJOR_OF(d->abi_version) != NOF_ABI_MAJOR ||
        NOF_ABI_MINOR_OF(d->abi_version) > NOF_ABI_MINOR) {
        int rc = nof_error_set(err, NOF_EABI,
                               "%s: plugin built for noffset ABI %u.%u, this host has ABI %u.%u",
                               path, NOF_ABI_MAJOR_OF(d->abi_version),
                               NOF_ABI_MINOR_OF(d->abi_version), NOF_ABI_MAJOR, NOF_ABI_MINOR);
        lt_dlclose(h);
        return rc;
    }
    if (d->struct_size < sizeof(nof_plugin) || !d->name || !d->run || d->nparams < 0 ||
        (d->nparams > 0 && !d->params)) {
        lt_dlclose(h);
        return nof_error_set(err, NOF_EABI, "%s: malformed plugin descriptor", path);
    }
    if (want && strcmp(d->name, want) != 0) {
        int rc = nof_error_set(err, NOF_EABI, "%s: file is named '%s' but declares plugin '%s'",
                               path, want, d->name);
        lt_dlclose(h);
        return rc;
    }
    nof_loaded_plugin *lp = &loaded[nloaded];
    lp->path = nof_strdup(path);
    if (!lp->path) {
        lt_dlclose(h);
        return NOF_ENOMEM;
    }
    lp->desc = d;
    lp->handle = h;
    nloaded++;
    *out = lp;
    return 0;
}

static int is_path(const char *name) { return strchr(name, '/') != NULL; }

int nof_loader_load(const char *name, const nof_loaded_plugin **out, nof_error *err)
{
    if (is_path(name)) {
        char *r = realpath(name, NULL);
        if (!r)
            return nof_error_set(err, NOF_EIO, "plugin file %s: not found", name);
        int rc = open_file(r, NULL, out, err);
        free(r);
        return rc;
    }
    for (int i = 0; i < nloaded; i++)
        if (strcmp(loaded[i].desc->name, name) == 0) {
            *out = &loaded[i];
            return 0;
        }
    for (int i = 0; i < ndirs; i++) {
        char path[4400];
        snprintf(path, sizeof path, "%s/%s.so", dirs[i], name);
        if (access(path, R_OK) == 0)
            return open_file(path, name, out, err);
    }
    return nof_error_set(err, NOF_EINVAL, "unknown plugin '%s' (searched %s)", name,
                         nof_loader_search_path());
}

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

int nof_loader_each(void (*cb)(const nof_loaded_plugin *p, void *ud),
                    void (*bad)(const char *path, const char *msg, void *ud), void *ud)
{
    char *names[1024];
    int nn = 0;
    for (int i = 0; i < ndirs; i++) {
        DIR *d = opendir(dirs[i]);
        if (!d)
            continue;
        struct dirent *e;
        while ((e = readdir(d)) != NULL && nn < 1024) {
            size_t len = strlen(e->d_name);
            if (len < 4 || strcmp(e->d_name + len - 3, ".so") != 0)
                continue;
            char stem[256];
            snprintf(stem, sizeof stem, "%.*s", (int)(len - 3), e->d_name);
            int dup = 0;
            for (int k = 0; k < nn && !dup; k++)
                dup = strcmp(names[k], stem) == 0;
            if (!dup)
                names[nn++] = nof_strdup(stem);
        }
        closedir(d);
    }
    qsort(names, (size_t)nn, sizeof names[0], name_cmp);
    for (int k = 0; k < nn; k++) {
        nof_error err = {0};
        const nof_loaded_plugin *p;
        if (nof_loader_load(names[k], &p, &err) == 0)
            cb(p, ud);
        else if (bad)
            bad(names[k], err.msg, ud);
        free(names[k]);
    }
    return 0;
}
