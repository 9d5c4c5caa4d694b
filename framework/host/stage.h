/* A stage context: one plugin, its validated parameters, the run's sizing, and what the
 * stage recorded (error, figures).  Used by the pipeline runner and by unit tests. */
#ifndef NOF_HOST_STAGE_H
#define NOF_HOST_STAGE_H

#include <stdio.h>

#include <cjson/cJSON.h>

#include "host/host.h"
#include "host/params.h"
#include "host/sizing.h"

struct nof_stage {
    const nof_plugin *plugin;
    nof_params params;
    const nof_sizing *sizing; /* borrowed from the run, or owned (own_sizing) */
    int own_sizing;
    const nof_mesh *names;    /* mesh whose region/boundary tables sizing refers to */
    char label[128];          /* "stages[2] 2d-noffset", prefix of log lines */
    nof_error err;
    cJSON *figures;           /* h->report values */
    int verbosity;            /* enum nof_log_level: the highest level printed */
    FILE *log;                /* where log lines go (stderr) */
    int progress_tty;         /* show progress */
    double progress_shown;
};

/* Fills a stage for plugin p from already-validated params and a borrowed sizing. */
int nof_stage_init(nof_stage *st, const nof_plugin *p, nof_params *params,
                   const nof_sizing *sizing, const nof_mesh *names, const char *label,
                   int verbosity);
void nof_stage_fini(nof_stage *st);

#endif
