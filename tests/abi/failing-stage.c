/* Fixture: a stage that grows the mesh and then fails, to prove that a failed run writes
 * nothing and reports the plugin's one-line message. */
#include <noffset/noffset.h>

static int failing_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    double x[3] = {0, 0, 0};
    if (h->mesh_add_point(m, x, NOF_LAYER_NONE, NOF_NONE, 0, NULL))
        return h->fail(st, NOF_ENOMEM, "out of memory");
    return h->fail(st, NOF_EALGO, "fixture failure after adding point %d", m->np - 1);
}

static const nof_plugin plugin = {NOF_PLUGIN_HEADER, .name = "failing-stage", .version = "1",
                                  .summary = "fixture: always fails", .dims = NOF_DIM_2D | NOF_DIM_3D,
                                  .run = failing_run};
NOF_PLUGIN_DEFINE(plugin)
