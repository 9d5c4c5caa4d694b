/* 2d-thin (thesis 3.6.1, Algorithm 3.2, module 2D-Thin): matching boundary grids on the
 * two faces of a thin layer.
 *
 * For every thinlayer block (A, B, C) of the sizing, the grid points of the source face
 * A|B are mapped across the medial axis of B onto the target face B|C - for faces that are
 * parallel within `angle` the mirror image of P at the medial axis is the foot Q of the
 * perpendicular from P on B|C - wherever B is thinner than `thickness` there.  The old
 * points of B|C between matched images are removed when that changes the geometry by no
 * more than deviationdist and deviationportion * (local thickness); a point that must stay
 * (a junction, an input vertex - unless move_input allows removing those that bend by no
 * more than `angle` -, or a point whose removal would move the face too far) gets a
 * partner on A|B instead: a close image is made to coincide with it (re-placing a
 * non-input point of either face), else its mirror image is inserted on A|B and matched
 * in the next round.  The growth lines started from both faces then meet in the middle of
 * the layer (Fig. 3.11).  Elsewhere the grid is left alone.  With balancing on, the grid
 * is re-balanced afterwards, tolerating the stretch of mirrored edges (unmatched points it
 * still adds are counted).  2d-thin_match.c has the details. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <noffset/noffset.h>

#include "../2d-boundary/2d-boundary_grid.h"
#include "2d-thin_match.h"

enum { P_MOVE_INPUT, P_BALANCE, P_MAX_POINTS };

/* The re-balancing after matching accepts neighbour ratios up to 2 (1 + slack), slack =
 * this + twice the largest stretch of a mirrored edge (capped): across a curved layer the
 * images of balanced edges differ by that much, and splitting them would unmatch them. */
#define THIN_BALANCE_SLACK 1e-3
#define THIN_BALANCE_SLACK_MAX 0.05

static const nof_param_decl thin_params[] = {
    [P_MOVE_INPUT] = {"move_input", NOF_PT_BOOL, "", .def = 0,
                      .doc = "allow removing input vertices of the target face B|C that bend "
                             "by no more than the block's angle, within the deviation limits "
                             "(the thesis' geometry change); off: they stay and get partners"},
    [P_BALANCE] = {"balance", NOF_PT_BOOL, "", .def = 1,
                   .doc = "when given, overrides the sizing's balance switch for the "
                          "re-balancing after matching"},
    [P_MAX_POINTS] = {"max_points", NOF_PT_INT, "", .def = 10000000, .min = 1,
                      .max = 2000000000,
                      .doc = "budget: fail instead of creating more points than this"},
};

static int region_name_ok(const nof_host *h, const nof_mesh *m, int32_t id)
{
    return h->region_by_id(m, id) != NULL;
}

static const char *region_name(const nof_host *h, const nof_mesh *m, int32_t id)
{
    const nof_region_info *r = h->region_by_id(m, id);
    return r && r->name ? r->name : "?";
}

/* Refuses blocks that contradict themselves or the geometry. */
static int check_block(const nof_host *h, nof_stage *st, const nof_mesh *m, int32_t k,
                       const nof_thinlayer *tl)
{
    for (int i = 0; i < 3; i++)
        if (!region_name_ok(h, m, tl->region[i]))
            return h->fail(st, NOF_EINVAL, "2d-thin: thinlayer %d names region id %d, which "
                                           "the geometry does not have",
                           (int)k, (int)tl->region[i]);
    if (tl->region[0] == tl->region[1] || tl->region[1] == tl->region[2])
        return h->fail(st, NOF_EINVAL,
                       "2d-thin: thinlayer %d: the thin region '%s' must differ from both "
                       "neighbours",
                       (int)k, region_name(h, m, tl->region[1]));
    if (tl->region[0] == tl->region[2])
        return h->fail(st, NOF_EUNSUP,
                       "2d-thin: thinlayer %d: '%s' on both sides of '%s' is not supported "
                       "(A and C must differ)",
                       (int)k, region_name(h, m, tl->region[0]), region_name(h, m, tl->region[1]));
    if (!(tl->thickness > 0) || !isfinite(tl->thickness))
        return h->fail(st, NOF_EINVAL, "2d-thin: thinlayer %d: thickness = %g must be positive",
                       (int)k, tl->thickness);
    if (!(tl->deviationdist >= 0) || !(tl->deviationportion >= 0))
        return h->fail(st, NOF_EINVAL,
                       "2d-thin: thinlayer %d: deviationdist = %g and deviationportion = %g "
                       "must not be negative",
                       (int)k, tl->deviationdist, tl->deviationportion);
    if (tl->deviationdist >= tl->thickness)
        return h->fail(st, NOF_EINVAL,
                       "2d-thin: thinlayer %d: deviationdist = %g is not smaller than thickness "
                       "= %g: the layer could be moved across itself",
                       (int)k, tl->deviationdist, tl->thickness);
    if (!(tl->angle > 0 && tl->angle < 90))
        return h->fail(st, NOF_EINVAL,
                       "2d-thin: thinlayer %d: angle = %g must lie in (0, 90) degrees", (int)k,
                       tl->angle);
    return 0;
}

static int thin_run(const nof_host *h, nof_stage *st, nof_mesh *m)
{
    if (m->dim != 2)
        return h->fail(st, NOF_EUNSUP, "2d-thin: the mesh is %dD, expected 2D", (int)m->dim);
    if (m->ne > 0 || m->ncell > 0)
        return h->fail(st, NOF_EUNSUP,
                       "2d-thin: the mesh already has elements; 2d-thin works on the boundary "
                       "grid, before normal offsetting");
    nof_global_sizing gs;
    int rc = h->sizing_global(st, &gs);
    if (rc)
        return h->fail(st, rc, "2d-thin: no global sizing");
    const int balance = h->param_is_set(st, P_BALANCE) ? h->param_bool(st, P_BALANCE)
                                                       : gs.balance != 0;
    const int move_input = h->param_bool(st, P_MOVE_INPUT);
    const int64_t max_points = h->param_int(st, P_MAX_POINTS);
    if (max_points < m->np)
        return h->fail(st, NOF_EINVAL,
                       "2d-thin: max_points = %lld is below the %d points of the input",
                       (long long)max_points, (int)m->np);
    if (gs.nthinlayers == 0) {
        h->log(st, NOF_LOG_INFO, "2d-thin: no thinlayer block in the sizing, grid left alone");
        h->report(st, "matched", 0);
        h->report(st, "max_deviation", 0);
        return 0;
    }
    nof_thinlayer *blocks = calloc((size_t)gs.nthinlayers, sizeof *blocks);
    if (!blocks)
        return h->fail(st, NOF_ENOMEM, "2d-thin: out of memory");
    for (int32_t k = 0; k < gs.nthinlayers && rc == 0; k++) {
        rc = h->sizing_thinlayer(st, k, &blocks[k]);
        if (rc)
            rc = h->fail(st, rc, "2d-thin: cannot read thinlayer block %d", (int)k);
        else
            rc = check_block(h, st, m, k, &blocks[k]);
    }
    const nof_idx edges_before = m->nb, points_before = m->np;
    thin_totals tot = {0};
    for (int32_t k = 0; k < gs.nthinlayers && rc == 0; k++) {
        thin_block_result res;
        rc = thin_match_block(h, st, m, &blocks[k], move_input, balance, max_points, &res);
        if (rc)
            break;
        h->log(st, NOF_LOG_INFO,
               "2d-thin: thinlayer %d (%s | %s | %s): %ld points of %s|%s matched onto "
               "%s|%s, %ld old points removed there (%ld input); %ld points that stay "
               "partnered (%ld by re-placing a source point, %ld by inserting one, %ld by "
               "re-placing the target point, %ld approximately); %ld source edges split "
               "for the target's hglob; largest geometry change %.3g um, thinnest %.3g um",
               (int)k, region_name(h, m, blocks[k].region[0]), region_name(h, m, blocks[k].region[1]),
               region_name(h, m, blocks[k].region[2]), res.matched,
               region_name(h, m, blocks[k].region[0]), region_name(h, m, blocks[k].region[1]),
               region_name(h, m, blocks[k].region[1]), region_name(h, m, blocks[k].region[2]),
               res.removed, res.removed_input, res.partnered, res.replaced, res.inserted,
               res.replaced_target, res.approximate, res.refined, res.max_deviation,
               res.matched ? res.min_thickness : 0.0);
        thin_totals_add(&tot, &res);
    }
    nof_idx balance_points = 0;
    double over = 0, ratio = 1;
    if (rc == 0) { /* re-balance, and measure the grid for the log either way */
        boundary_grid g;
        const nof_idx np0 = m->np;
        rc = boundary_grid_init(&g, h, st, m, max_points);
        if (rc == 0)
            rc = boundary_grid_load_hglob(&g, "2d-thin");
        /* mirrored across a curved layer, lengths stretch by up to about thickness /
         * radius: a ratio a hair above 2 there is the match, not an imbalance worth
         * unmatched points */
        g.balance_slack = fmin(THIN_BALANCE_SLACK + 2 * tot.max_stretch, THIN_BALANCE_SLACK_MAX);
        if (rc == 0 && balance)
            rc = boundary_grid_balance(&g);
        if (rc == 0)
            rc = boundary_grid_finish(&g);
        if (rc == 0)
            boundary_grid_stats(&g, &over, &ratio);
        balance_points = m->np - np0;
        boundary_grid_free(&g);
    }
    if (rc == 0) {
        h->log(st, NOF_LOG_INFO,
               "2d-thin: %d -> %d boundary edges, %d -> %d points; %ld matched, largest "
               "geometry change %.3g um; %d points added by re-balancing%s; longest edge / "
               "hglob %.4g, largest neighbour ratio %.4g",
               (int)edges_before, (int)m->nb, (int)points_before, (int)m->np, tot.matched,
               tot.max_deviation, (int)balance_points, balance ? "" : " (balance off)", over,
               ratio);
        h->report(st, "matched", (double)tot.matched);
        h->report(st, "removed", (double)tot.removed);
        h->report(st, "partnered", (double)tot.partnered);
        h->report(st, "approximate", (double)tot.approximate);
        h->report(st, "max_deviation", tot.max_deviation);
        h->report(st, "balance_points", (double)balance_points);
        h->report(st, "balance_slack", fmin(THIN_BALANCE_SLACK + 2 * tot.max_stretch, THIN_BALANCE_SLACK_MAX));
        h->report(st, "edges_before", edges_before);
        h->report(st, "edges_after", m->nb);
        h->report(st, "max_edge_over_hglob", over);
        h->report(st, "max_neighbour_ratio", ratio);
    }
    free(blocks);
    return rc;
}

static const nof_plugin thin_plugin = {
    NOF_PLUGIN_HEADER,
    .name = "2d-thin",
    .version = "1.0",
    .summary = "matches the boundary grids on both faces of thin layers (Algorithm 3.2)",
    .dims = NOF_DIM_2D,
    .nparams = NOF_COUNT(thin_params),
    .params = thin_params,
    .run = thin_run,
};

NOF_PLUGIN_DEFINE(thin_plugin)
