/* Fixture: a plugin built for a future major ABI (2.0); the host must refuse it, naming
 * both versions.  Its descriptor is read only through the frozen leading fields. */
#include <noffset/noffset.h>

static int future_run(const nof_host *h, nof_stage *st, nof_mesh *m) { return 0; }

static const nof_plugin plugin = {
    (2u << 16) | 0u, (uint32_t)sizeof(nof_plugin), .name = "future-abi", .version = "9",
    .summary = "fixture: ABI 2.0", .dims = NOF_DIM_2D | NOF_DIM_3D, .run = future_run};
NOF_PLUGIN_DEFINE(plugin)
