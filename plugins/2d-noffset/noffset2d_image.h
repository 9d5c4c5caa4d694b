/* Node creation of 2D normal offsetting (thesis 3.2.1): where a front node P goes in the
 * next layer.  Pure geometry, no host state, so 2d-reconnect computes its image points
 * with exactly these rules: link plugins/2d-noffset/2d-noffset_image.c and include this
 * header (see docs/plugins-2d-noffset.md, "Reusing node creation").
 *
 * Conventions: a front is a chain of directed edges with the region to grow into on
 * their LEFT; a node P sits between the incoming edge O->P and the outgoing edge P->Q.
 */
#ifndef NOFFSET2D_IMAGE_H
#define NOFFSET2D_IMAGE_H

#include <noffset/noffset.h>

/* Unit normal on the left of the directed edge a->b (a != b). */
void noffset2d_left_normal(const double *a, const double *b, double n[2]);

/* The shift of a node whose incoming / outgoing front edges have unit normals n1, n2 and
 * layer thicknesses h1, h2: the thesis' weighted combination of the parallel-lines
 * solution s_par ((s.n1 = h1, s.n2 = h2)) and the normal average s_av, with weights
 *   w_par = k^2 (h1 + h2)^2 / |s_par|^2,  w_av = (1 - k^2)(h1 - h2)^2 / |s_av|^2,
 * k = det(n1, n2).  Evaluated in a form that stays finite as k -> 0 (it tends to s_av
 * for h1 != h2 and to the parallel-lines solution h n for h1 = h2). */
void noffset2d_shift(const double n1[2], double h1, const double n2[2], double h2,
                     double s[2]);
/* The same shift, sound for nearly parallel normals: there Cramer's rule for s_par (what
 * noffset2d_shift and noffset2d_node_images use) divides rounding noise by rounding noise
 * and moves a node on a straight front off the axes sideways by up to the thickness; this
 * one takes s_par in the frame of the normals' bisector instead (its tangential part is
 * exactly 0 for h1 = h2) wherever the two disagree by more than 1e-9. */
void noffset2d_shift_sound(const double n1[2], double h1, const double n2[2], double h2,
                           double s[2]);

/* 1 when the interior angle at p of the front o->p->q (region on the left) exceeds
 * 3 pi / 2, decided exactly (exactly 3 pi / 2 gives 0; a front folding back, the tip of
 * a slit, is 2 pi). */
int noffset2d_corner_exceeds_270(const nof_predicates *pr, const double *o, const double *p,
                                 const double *q);

/* The image(s) of front node p.  o is the previous node (NULL: p starts a chain), q the
 * next one (NULL: p ends a chain); h1 is the thickness of the layer on o->p, h2 on p->q.
 * A node with one front edge moves along that edge's normal; with first_layer set and
 * an interior angle above 3 pi / 2 the node gets two images, one per normal (Fig. 3.3),
 * and so does the tip of a slit (the front folds back, 2 pi) in any layer.  Above
 * 7 pi / 4 a third image on the outer bisector keeps the corner elements from being flat.
 * img[0] belongs to the edge o->p, img[n-1] to p->q, img[1] of three is the middle one;
 * returns n (1, 2 or 3; with one image only img[0] is written).  o and q must not both be
 * NULL. */
int noffset2d_node_images(const nof_predicates *pr, const double *o, const double *p,
                          const double *q, double h1, double h2, int first_layer,
                          double img[3][2]);

/* The local twist test of 3.2.2 (Fig. 3.4) for the quadrilateral p, q (front edge) and
 * a, b (their images): NOFFSET2D_TWISTED when p, q, b, a is not strictly convex (exact
 * orientations), NOFFSET2D_TWIST_NEXT when it is but the next layer's images, extrapolated
 * along the growth lines with the thickness growth `factor`, would cross (predict != 0
 * asks for that test), else 0. */
enum { NOFFSET2D_TWISTED = 1, NOFFSET2D_TWIST_NEXT = 2 };
int noffset2d_quad_twist(const nof_predicates *pr, const double *p, const double *q,
                         const double *a, const double *b, double factor, int predict);

#endif
