/* Plugin loading with libltdl: search path, ABI check, descriptor access. */
#ifndef NOF_LOADER_LOADER_H
#define NOF_LOADER_LOADER_H

#include <noffset/plugin.h>

#include "util/error.h"

typedef struct nof_loaded_plugin {
    const nof_plugin *desc; /* borrowed from the shared object, valid until unload */
    char *path;             /* the file it came from */
    void *handle;           /* lt_dlhandle */
} nof_loaded_plugin;

/* Search path: dirs are tried in order: the ones added here (pipeline "plugin_path",
 * --plugin-path), $NOFFSET_PLUGIN_PATH (colon-separated), then next to the binary:
 * <exe>/../plugins (build tree) and <exe>/../lib/noffset/plugins (installed). */
int nof_loader_init(nof_error *err);
void nof_loader_exit(void);
int nof_loader_add_dir(const char *dir);
/* The current search path joined with ':' (static buffer, for messages). */
const char *nof_loader_search_path(void);

/* Loads plugin `name` (a plugin name such as "2d-cdt", or a path to a .so file).
 * Refuses a file without the entry symbol, an ABI of another major or newer minor
 * version, a descriptor name other than the file's name.  *out is owned by the loader
 * and lives until nof_loader_exit. */
int nof_loader_load(const char *name, const nof_loaded_plugin **out, nof_error *err);
/* Loads every plugin found in the search path (first one of each name wins), calling
 * cb on each in name order; files that fail to load are reported through bad(). */
int nof_loader_each(void (*cb)(const nof_loaded_plugin *p, void *ud),
                    void (*bad)(const char *path, const char *msg, void *ud), void *ud);

#endif
