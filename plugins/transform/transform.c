/* transform: maps the geometry or mesh by x' = R(x * scale) + t, with R a rotation about the
 * z axis.  Useful to bring a structure into place or into other units before meshing; every
 * point, region point and hole moves, topology is untouched.  A mirroring map is refused
 * (scale > 0), so triangles stay counter-clockwise and tetrahedra positive. */
#include <math.h>

#include <noffset/noffset.h>

enum { P_SCALE, P_TX, P_TY, P_TZ, P_ROTATE };

static const nof_param_decl params[] = {
    [P_SCALE] = {"scale", NOF_PT_REAL, "", .def = 1.0, .min = 1e-12, .max = 1e12,
                 .doc = "factor applied to every coordinate first"},
    [P_TX] = {"translate_x", NOF_PT_REAL, "um", .def = 0, .min = -1e12, .max = 1e12,
              .doc = "shift along x, after scaling and rotation"},
    [P_TY] = {"translate_y", NOF_PT_REAL, "um", .def = 0, .min = -1e12, .max = 1e12,
              .doc = "shift along y"},
    [P_TZ] = {"translate_z", NOF_PT_REAL, "um", .def = 0, .min = -1e12, .max = 1e12,
              .doc = "shift along z (3D only)"},
    [P_ROTATE] = {"rotate", NOF_PT_REAL, "deg", .def = 0, .min = -360, .max = 360,
                  .doc = "counter-clockwise rotation about the z axis, after scaling"},
};

static void map_point(double *x, int dim, double s, double c, double sn, const double *t)
{
    double px = x[0] * s, py = x[1] * s;
    x[0] = c * px - sn * py + t[0];
    x[1] = sn * px + c * py + t[1];
    if (dim == 3)
        x[2] = x[2] * s + t[2];
}

static int transform_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    double s = h->param_real(st, P_SCALE);
    double a = h->param_real(st, P_ROTATE) * (M_PI / 180.0);
    double t[3] = {h->param_real(st, P_TX), h->param_real(st, P_TY), h->param_real(st, P_TZ)};
    if (m->dim == 2 && h->param_is_set(st, P_TZ) && t[2] != 0)
        return h->fail(st, NOF_EINVAL, "translate_z given for a 2D geometry");
    /* exact quarter turns keep axis-aligned geometry exactly axis-aligned */
    double c = cos(a), sn = sin(a);
    double q = h->param_real(st, P_ROTATE) / 90.0;
    if (q == floor(q)) {
        static const double cq[4] = {1, 0, -1, 0}, sq[4] = {0, 1, 0, -1};
        int k = (int)(((long)q % 4 + 4) % 4);
        c = cq[k];
        sn = sq[k];
    }
    for (nof_idx i = 0; i < m->np; i++) {
        double *x = m->xyz + (size_t)m->dim * i;
        map_point(x, m->dim, s, c, sn, t);
        for (int k = 0; k < m->dim; k++)
            if (!isfinite(x[k]))
                return h->fail(st, NOF_EGEOM, "point %d leaves the range of doubles", (int)i);
    }
    for (nof_idx i = 0; i < m->nseeds; i++)
        map_point(m->seed_xyz + (size_t)m->dim * i, m->dim, s, c, sn, t);
    h->log(st, NOF_LOG_INFO, "mapped %d points and %d region points", m->np, m->nseeds);
    h->report(st, "points_mapped", m->np);
    return 0;
}

static const nof_plugin plugin = {
    NOF_PLUGIN_HEADER,
    .name = "transform",
    .version = "1.0",
    .summary = "scale, rotate about z and translate the geometry or mesh",
    .dims = NOF_DIM_2D | NOF_DIM_3D,
    .nparams = NOF_COUNT(params),
    .params = params,
    .run = transform_run,
};

NOF_PLUGIN_DEFINE(plugin)
