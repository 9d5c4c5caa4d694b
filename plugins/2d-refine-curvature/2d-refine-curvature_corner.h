/* The corner rule of thesis 3.6.2 (Fig. 3.13): how long may the boundary edges at a
 * convex corner of a front be, so that the first image point P' of the corner P does not
 * intrude the diametral circle of an edge PR? */
#ifndef NOFFSET_PLUGIN_REFINE_CURVATURE_CORNER_H
#define NOFFSET_PLUGIN_REFINE_CURVATURE_CORNER_H

/* The image point of a front node (thesis 3.2.1): the shift s from P for the two front
 * edges leaving P along the unit directions t1 and t2, the region of the front lying
 * counter-clockwise from t1 to t2, with first-layer thicknesses h1 (edge along t1) and h2.
 * s is the weighted combination of the parallel-lines solution (s.n1 = h1, s.n2 = h2) and
 * the normal average.  Returns 0, or -1 when t1 and t2 are parallel (no corner). */
int refine_curvature_image(const double t1[2], const double t2[2], double h1, double h2,
                           double s[2]);

/* Longest allowed lengths lim1, lim2 of the two edges at the corner: the edge PR along t
 * is limited to |s|^2 / (s.t) when s.t > 0 (then P' lies on the diametral circle of PR
 * at exactly that length), and unlimited (HUGE_VAL) otherwise.  For h1 = h2 = h and an
 * interior angle 2 phi < pi this is the thesis' 2 h / sin(2 phi), phi being the angle
 * between the edge and the growth line PP'.  Returns 0, or -1 as above. */
int refine_curvature_corner_limits(const double t1[2], const double t2[2], double h1,
                                   double h2, double *lim1, double *lim2);

#endif
