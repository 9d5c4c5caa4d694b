/* Fixture: built against a newer minor ABI than the host's; it may use services the host
 * lacks, so the host must refuse it. */
#include <noffset/noffset.h>

static int newer_run(const nof_host *h, nof_stage *st, nof_mesh *m) { return 0; }

static const nof_plugin plugin = {
    NOF_ABI_VERSION + 1u, (uint32_t)sizeof(nof_plugin), .name = "newer-minor", .version = "1",
    .summary = "fixture: ABI 1.(minor+1)", .dims = NOF_DIM_2D, .run = newer_run};
NOF_PLUGIN_DEFINE(plugin)
