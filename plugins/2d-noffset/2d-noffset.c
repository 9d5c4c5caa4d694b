/* 2d-noffset: layers of stretched quadrilaterals grown from the interfaces into each
 * region (thesis 3.2, 2D-Noffset with 2D-Terminateline).  The growth is in
 * 2d-noffset_front.c (its state in noffset2d_state.h), the subdivision in
 * 2d-noffset_subdivide.c, node creation in 2d-noffset_image.c, the exact conflict tests
 * in 2d-noffset_geom.c and the box index (quadtree of union boxes) in 2d-noffset_boxes.c. */
#include <math.h>

#include <noffset/noffset.h>

#include "noffset2d_front.h"

enum { P_PROXIMITY, P_ISOTROPY, P_FACING, P_TILT };

static const nof_param_decl params[] = {
    [P_PROXIMITY] = {"proximity", NOF_PT_REAL, "", .def = 0.5, .min = 0, .max = 10,
                     .doc = "a candidate closer than this fraction of its layer thickness to a "
                            "facing front or boundary stops the front (0: off)"},
    [P_ISOTROPY] = {"isotropy", NOF_PT_REAL, "", .def = 1.5, .min = 0.01, .max = 1e6,
                    .doc = "a front edge stops once the layer thickness reaches this multiple "
                           "of its length (the layer has become isotropic)"},
    [P_FACING] = {"facing_angle", NOF_PT_REAL, "deg", .def = 120, .min = 90, .max = 180,
                  .doc = "two fronts face each other (for the proximity test) when their "
                         "normals differ by more than this angle"},
    [P_TILT] = {"leg_tilt", NOF_PT_REAL, "", .def = 0, .min = 0, .max = 0.9,
                .doc = "a node between two front edges moves off the normal, forward along "
                       "the front, by this fraction of the layer's aspect angle "
                       "atan(thickness / longer edge): the quadrilaterals become "
                       "parallelograms whose Delaunay diagonal joins their obtuse corners, so "
                       "no layer triangle is obtuse where the front bends by less than the "
                       "aspect angle (0.5: the middle of that range; 0: normal offsetting)"},
};

static int noffset2d_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    noffset2d_options opt;
    opt.proximity = h->param_real(st, P_PROXIMITY);
    opt.isotropy = h->param_real(st, P_ISOTROPY);
    opt.facing = -cos(h->param_real(st, P_FACING) * M_PI / 180.0);
    opt.tilt = h->param_real(st, P_TILT);
    return noffset2d_grow(h, st, m, &opt);
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-noffset",
    .version = "1.0",
    .summary = "normal offsetting: layers of anisotropic quadrilaterals at the interfaces "
               "(thesis 3.2)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = noffset2d_run,
};

NOF_PLUGIN_DEFINE(plugin)
