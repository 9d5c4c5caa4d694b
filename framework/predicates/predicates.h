/* Exact predicates (framework-internal names; plugins reach the same functions through
 * nof_host.pred, see <noffset/predicates.h> for the sign conventions). */
#ifndef NOF_PREDICATES_PREDICATES_H
#define NOF_PREDICATES_PREDICATES_H

#include <noffset/predicates.h>

double nof_orient2d(const double *a, const double *b, const double *c);
double nof_incircle(const double *a, const double *b, const double *c, const double *d);
double nof_orient3d(const double *a, const double *b, const double *c, const double *d);
double nof_insphere(const double *a, const double *b, const double *c, const double *d,
                    const double *e);
/* Static filters of a batch of orient3d / insphere calls whose points all lie in one
 * axis-parallel box, extent = the largest of its sides as computed in doubles
 * (hi - lo per axis): where the stage-A determinant (predicates_filter.h) exceeds the
 * bound in magnitude, its sign is exact.  INFINITY (never passes) for a non-finite extent. */
double nof_orient3d_box_bound(double extent);
double nof_insphere_box_bound(double extent);
double nof_in_diametral(int dim, const double *a, const double *b, const double *q);
double nof_in_equatorial(const double *a, const double *b, const double *c, const double *q);

/* The table handed to plugins. */
extern const nof_predicates nof_predicates_table;

#endif
