/* Fixture: the file is wrong-name.so but the descriptor says another name. */
#include <noffset/noffset.h>

static int wrong_run(const nof_host *h, nof_stage *st, nof_mesh *m) { return 0; }

static const nof_plugin plugin = {NOF_PLUGIN_HEADER, .name = "other-name", .version = "1",
                                  .summary = "fixture: mismatched name", .dims = NOF_DIM_2D,
                                  .run = wrong_run};
NOF_PLUGIN_DEFINE(plugin)
