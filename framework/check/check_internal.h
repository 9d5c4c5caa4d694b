/* Internals shared by the files of the check module (not installed, not for other
 * modules: use check.h). */
#ifndef NOF_CHECK_CHECK_INTERNAL_H
#define NOF_CHECK_CHECK_INTERNAL_H

#include <stdint.h>

#include "check/check.h"

/* ---- exact sums of products of doubles (check_exact.c) ------------------------------
 * A fixed-point superaccumulator over the whole exponent range of products of up to
 * three doubles: every term is added without rounding, so the sum is exact as long as no
 * product underflows (terms below ~1e-300 in magnitude; see docs/check.md). */
#define CHK_ACC_BINS 80
#define CHK_ACC_BASE (-1152)
typedef struct chk_acc {
    int64_t bin[CHK_ACC_BINS]; /* bin k weighs 2^(32 k + CHK_ACC_BASE) */
    int64_t pending;           /* additions since the last carry propagation */
} chk_acc;

void chk_acc_init(chk_acc *a);
void chk_acc_add(chk_acc *a, double x);              /* += x, exactly */
void chk_acc_add_prod2(chk_acc *a, double x, double y, int sign);  /* += sign x y */
void chk_acc_add_prod3(chk_acc *a, double x, double y, double z, int sign);
void chk_acc_add_acc(chk_acc *a, const chk_acc *b, int sign);     /* += sign b */
int chk_acc_sign(chk_acc *a);                        /* exact sign of the sum */
double chk_acc_value(chk_acc *a);                    /* the sum rounded to a double */
/* Twice the signed area of (p, q, r) = cross(p,q) + cross(q,r) + cross(r,p), added exactly
 * (sign +1 or -1); six times the signed volume of the tetrahedron, likewise. */
void chk_acc_add_cross2(chk_acc *a, const double *p, const double *q, int sign);
void chk_acc_add_triple3(chk_acc *a, const double *p, const double *q, const double *r,
                         int sign);

/* ---- uniform grid of points for ball queries (check_grid.c) -------------------------- */
typedef struct x_rec {
    double x;
    nof_idx i;
} x_rec;

typedef struct chk_grid {
    int dim;
    const double *xyz;
    double lo[3], cell; /* cell edge length */
    int64_t n[3];       /* cells per axis */
    int64_t *start;     /* CSR over cells: points of cell c are pts[start[c]..start[c+1]) */
    nof_idx *pts;       /* each cell's by x */
    double *co;         /* their coordinates (dim each), so a query scans one array */
} chk_grid;

/* Grid over the points with use[i] != 0 (use NULL: all). */
int chk_grid_build(chk_grid *g, int dim, const double *xyz, nof_idx np, const uint8_t *use);
void chk_grid_free(chk_grid *g);
/* Calls visit(ctx, i) for every grid point i with |x_i - c| <= radius in floating point
 * (the caller makes radius conservative); stops early and returns the first nonzero
 * value of visit.  The order of the visits is unspecified. */
typedef int (*chk_visit_fn)(void *ctx, nof_idx i);
int chk_grid_ball(const chk_grid *g, const double *c, double radius, chk_visit_fn visit,
                  void *ctx);

/* ---- the checked triangulation (check.c) -------------------------------------------- */

/* A facet (edge in 2D, triangle in 3D) of the triangulation, vertices sorted. */
typedef struct chk_facet { /* 28 bytes */
    nof_idx v[3];     /* sorted; v[2] = NOF_NONE in 2D */
    int32_t t[2];     /* simplices on the two sides (t[1] = -1: hull facet) */
    int32_t marker;   /* marker of the explicit boundary entity, NOF_NONE otherwise */
    int8_t f[2];      /* local face index in each element */
    uint8_t kind;     /* CHK_FK_* bits */
    uint8_t on_geometry; /* lies on a geometry segment / facet (set by the conformity;
                          * a byte of its own: the other checks read kind meanwhile) */
} chk_facet;

#define CHK_FK_HULL 0x1u
#define CHK_FK_INTERFACE 0x2u
#define CHK_FK_EXPLICIT 0x4u
#define CHK_FK_NONMANIFOLD 0x8u
#define CHK_FK_BOUNDARY (CHK_FK_HULL | CHK_FK_INTERFACE | CHK_FK_EXPLICIT)

typedef struct chk_ctx {
    const nof_mesh *m;
    const nof_check_options *o;
    nof_check_report *r;
    nof_error *err;
    int dim, nv;        /* nv = dim + 1 */
    const double *X;
    nof_idx np;

    /* simplices: the mesh's, then the pieces of its cells */
    int64_t nt;
    const nof_idx *tv;  /* nt * nv */
    const int32_t *treg;
    int64_t *torig;     /* index into the flag array (simplex t, or ne + cell k); NULL:
                         * no cells, simplex t is element t (see chk_orig) */
    void *owned[3];     /* tv, treg, torig when they are copies (freed with the context) */
    int8_t *tsign;      /* exact orientation sign */
    int32_t *tface;     /* nt * nv: facet index of each local face */

    int64_t nf;
    chk_facet *fc;      /* sorted by vertices */

    uint8_t *used;      /* np: point is a vertex of some element */
    int64_t *vstart;    /* point -> incident simplices (CSR, np + 1) */
    int32_t *vinc;      /* (nt * nv < 2^31, see build_facets) */
    chk_grid grid;
    int32_t *flags;     /* r->flags or a scratch array */
    int max_off;
} chk_ctx;

const double *chk_point(const chk_ctx *c, nof_idx i);
/* The element (flag index) simplex t comes from. */
static inline int64_t chk_orig(const chk_ctx *c, int64_t t) { return c->torig ? c->torig[t] : t; }
/* Index of the facet with the sorted vertices key, or -1. */
int64_t chk_find_facet(const chk_ctx *c, const nof_idx *key);
void chk_flag(chk_ctx *c, int64_t t, uint32_t bit);
/* flags[e] |= bit for the flag index e (atomic: two checks may flag one element at once) */
void chk_flag_element(chk_ctx *c, int64_t e, uint32_t bit);
/* Keeps the max_off deepest offenders in *list (sorted by depth, descending). */
int chk_offender(chk_ctx *c, nof_check_offender **list, int32_t *n,
                 const nof_check_offender *o);

/* 1 when the point q strictly inside the circumsphere (centre, r) of simplex t is a
 * sliver deviation (check_sliver.c: opposite vertex across an interior facet, depth at
 * most NOF_CHECK_SLIVER_DEPTH of t's longest edge; 3D only); *depth its depth relative
 * to the longest edge when the first condition holds. */
int chk_sliver_deviation(const chk_ctx *c, int64_t t, nof_idx q, const double *centre,
                         double r, double *depth);

int chk_validity(chk_ctx *c);
int chk_delaunay(chk_ctx *c);
int chk_conformity(chk_ctx *c);
int chk_box(chk_ctx *c);
int chk_quality(chk_ctx *c);

/* The per-region table r->regions (ids present in the mesh, sorted; element counts and
 * measures), built once; chk_region_slot gives the index of a region id in it. */
int chk_regions(chk_ctx *c);
int chk_region_slot(chk_ctx *c, int32_t reg);

/* Circumcentre of n = 2 (diametral sphere), 3 (triangle; in 3D its equatorial sphere) or
 * 4 points, in floating point, as the offset off from p[0]; *L the longest edge; *det the
 * conditioning denominator: 2D triangle twice its signed area, 3D triangle twice its area,
 * tetrahedron (p1-p0).((p2-p0)x(p3-p0)) (six times the volume, sign of -orient3d); 1 for
 * n = 2. */
void chk_circumcentre(int dim, int n, const double *const *p, double *off, double *L,
                      double *det);

/* Blocks for the large per-simplex arrays (huge pages above 4 MB); free with
 * chk_big_free. */
void *chk_big_alloc(size_t n);
void chk_big_free(void *p);

/* Minimum, maximum and percentiles of v[0..n) (reordered in place). */
void chk_stats(double *v, int64_t n, nof_check_stats *s);

#endif
