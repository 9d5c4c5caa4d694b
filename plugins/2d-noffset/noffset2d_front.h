/* The layer growth of 2d-noffset (thesis 3.2): fronts, candidates, local and global
 * tests, coarsening, subdivision.  Internal to the plugin. */
#ifndef NOFFSET2D_FRONT_H
#define NOFFSET2D_FRONT_H

#include <noffset/noffset.h>

typedef struct noffset2d_options {
    double proximity; /* near-miss distance, as a fraction of the layer thickness */
    double isotropy;  /* a front edge stops when thickness >= isotropy * edge length */
    double facing;    /* cosine below which two fronts count as facing each other */
    double tilt;      /* legs lean forward by this fraction of the aspect angle */
} noffset2d_options;

/* Grows the layers of every region of m and publishes points, cells, triangles and the
 * locked front edges.  0 or the code returned by h->fail. */
int noffset2d_grow(const nof_host *h, nof_stage *st, nof_mesh *m, const noffset2d_options *opt);

#endif
