/* A 2:1-balanced quadtree on a dyadic grid (thesis 3.4, "Quadtree/Octree"; Bern, Eppstein
 * and Gilbert 1992): the Delaunay triangulation of the corners of its leaves (hanging
 * midpoints included) consists of right and acute triangles only.
 *
 * The root is a square of side 2^k whose corner is a multiple of 2^(k-8), so every corner
 * of a leaf at level l is x0 + i 2^(k-l) exactly (max_level is kept small enough for 53
 * bits, qt2_exact_levels): right angles are exactly 90 degrees.
 *
 * Building subdivides from the root, passing down only the segments that can still
 * matter: a square of size s is split while s > size_factor * len + gradient * dist for a
 * segment of length len at distance dist, or while s * sqrt(2) > cap.  A leaf is kept
 * when its square, grown by margin * s on every side, touches no segment (exact
 * predicates), no point of its 3 x 3 grid lies in or on the diametral circle of a guarded
 * segment, and `classify` says its centre lies in a wanted area (the cap there > 0).
 * Balancing then splits kept leaves until kept leaves sharing a side differ by at most a
 * factor 2 in size (corner neighbours cannot reach a leaf's circumcircle).
 *
 * A leaf is a key: level in bits 58..62, ix in bits 29..57, iy in bits 0..28. */
#ifndef NOFFSET_QUADTREE2D_H
#define NOFFSET_QUADTREE2D_H

#include <stddef.h>
#include <stdint.h>

#include <noffset/noffset.h>

#define QT2_MAX_LEVEL 28

typedef struct qt2_segment {
    double a[2], b[2];
    double len; /* local edge length the leaves near it follow */
    int guard;  /* 1: no leaf corner (nor child corner) in or on its diametral circle */
} qt2_segment;

/* The cap (longest leaf diagonal allowed, > 0) when xy lies in a wanted area, else 0. */
typedef double (*qt2_classify_fn)(void *ctx, const double *xy);

typedef struct qt2_params {
    double size_factor; /* leaf size at a segment, relative to its length */
    double gradient;    /* growth of the leaf size per unit distance */
    double margin;      /* clearance to every segment, in leaf sizes */
    double cap;         /* smallest cap of all wanted areas (for squares not classified) */
    int max_level;      /* deepest level, <= QT2_MAX_LEVEL */
    size_t max_leaves;  /* budget: fail beyond this many kept leaves */
    const nof_predicates *pred;
} qt2_params;

typedef struct qt2_tree {
    double x0, y0, side; /* root square [x0, x0 + side] x [y0, y0 + side], side = 2^k */
    int max_level;
    uint64_t *leaf;      /* kept leaves (after qt2_balance: alive ones, ascending) */
    size_t nleaf, leaf_cap;
    /* hash of leaf keys (state 1 = kept leaf, 2 = split) */
    uint64_t *hkey;
    uint8_t *hstate;
    size_t hcap, hcount;
} qt2_tree;

#define QT2_LEVEL(key) ((int)((key) >> 58))
#define QT2_IX(key) ((uint32_t)(((key) >> 29) & 0x1fffffffu))
#define QT2_IY(key) ((uint32_t)((key) & 0x1fffffffu))
#define QT2_KEY(l, ix, iy) (((uint64_t)(l) << 58) | ((uint64_t)(ix) << 29) | (uint64_t)(iy))

/* The dyadic root square around box[0..3] = xmin, ymin, xmax, ymax. */
void qt2_init(qt2_tree *t, const double *box, int max_level);
/* Largest max_level for which every corner is exact in double (<= QT2_MAX_LEVEL). */
int qt2_exact_levels(const qt2_tree *t);
void qt2_free(qt2_tree *t);

/* Subdivides and keeps leaves (see above).  0, NOF_ENOMEM, or NOF_EALGO past max_leaves. */
int qt2_build(qt2_tree *t, const qt2_segment *seg, size_t nseg, const qt2_params *p,
              qt2_classify_fn classify, void *ctx);
/* Adds a kept leaf (for tests and callers that choose leaves themselves). */
int qt2_add_leaf(qt2_tree *t, uint64_t key);
/* Splits kept leaves until kept side neighbours differ by at most a factor 2; leaves the
 * kept leaves in t->leaf in ascending key order.  0, NOF_ENOMEM or NOF_EALGO (past max_leaves). */
int qt2_balance(qt2_tree *t, size_t max_leaves);
/* 1 when a kept leaf's closed square holds xy (*key = the finest such leaf), else 0. */
int qt2_leaf_at(const qt2_tree *t, const double *xy, uint64_t *key);
/* Square of a leaf: box[0..3] = xmin, ymin, xmax, ymax (exact). */
void qt2_leaf_box(const qt2_tree *t, uint64_t key, double *box);
/* The distinct corners of the kept leaves, ascending by (x, y): *xy gets 2 * *n doubles
 * (malloc'd, the caller frees).  0 or NOF_ENOMEM. */
int qt2_vertices(const qt2_tree *t, double **xy, size_t *n);
/* 1 when the closed box touches the closed segment ab (exact). */
int qt2_box_touches_segment(const nof_predicates *pred, const double *box, const double *a,
                            const double *b);

#endif
