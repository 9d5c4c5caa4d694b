/* Algorithm 3.2 for one thinlayer block: map the grid of face A|B across the medial axis
 * of B onto face B|C, remove the old points of B|C within the deviation limits, partner
 * the points that must stay. */
#ifndef NOFFSET_PLUGIN_THIN_MATCH_H
#define NOFFSET_PLUGIN_THIN_MATCH_H

#include <noffset/noffset.h>

typedef struct thin_block_result {
    long matched;        /* points of A|B whose mirror image is now a point of B|C */
    long removed;        /* old points of B|C removed */
    long removed_input;  /* ... of which input vertices (geometry change) */
    long partnered;      /* points of B|C that stayed and got a partner on A|B ... */
    long replaced;       /* ... by re-placing a non-input point of A|B onto its foot */
    long inserted;       /* ... by inserting its mirror image on A|B */
    long replaced_target;/* non-input points of B|C re-placed onto a close image */
    long approximate;    /* images accepted as partners of a close point that must stay */
    long refined;        /* A|B edges split so that their images respect B|C's hglob */
    double max_stretch;  /* largest |image length / source length - 1| of a matched edge */
    double max_deviation;/* um: largest distance of a removed point from the new face */
    double min_thickness;/* um: thinnest matched spot */
} thin_block_result;

typedef struct thin_totals {
    long matched, removed, partnered, approximate;
    double max_deviation, max_stretch;
} thin_totals;

void thin_totals_add(thin_totals *t, const thin_block_result *r);

/* Closest point q of p on segment ab (floating point; q = a or b exactly when the foot
 * falls outside).  Returns the parameter u in [0, 1] of q = a + u (b - a). */
double thin_closest_on_segment(const double *a, const double *b, const double *p, double q[2]);

/* Runs the block on m (boundary grid only, no elements).  balance: re-balance after the
 * A|B grid had to be refined for B|C's hglob. */
int thin_match_block(const nof_host *h, nof_stage *st, nof_mesh *m, const nof_thinlayer *tl,
                     int move_input, int balance, int64_t max_points, thin_block_result *res);

#endif
