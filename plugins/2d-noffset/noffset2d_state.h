/* The state of one 2d-noffset run, shared by the files of the plugin (internal). */
#ifndef NOFFSET2D_STATE_H
#define NOFFSET2D_STATE_H

#include <noffset/noffset.h>

#include "noffset2d_boxes.h"
#include "noffset2d_front.h"

#define MAXPOLY 24 /* vertices of a candidate polygon (a long top edge is cut in <= 16) */

/* grows *p (capacity *cap elements of el bytes) to hold need; 0 or NOF_ENOMEM */
int noffset2d_reserve(void **p, int32_t *cap, int64_t need, size_t el);
#define RESERVE(arr, cap, need) noffset2d_reserve((void **)&(arr), &(cap), (need), sizeof *(arr))

typedef struct nf_edge {
    nof_idx a, b;      /* front edge a->b, its region on the left */
    int32_t level;     /* layers grown below it (0: on the geometry) */
    int32_t region;
    double hloc, factor;
    int32_t subdivide, maxlevel;
    nof_idx prev, next; /* neighbouring front edges at a and b, NOF_NONE at a chain end */
    int active;         /* grows in the coming layer */
} nf_edge;

enum { IT_TRI, IT_SEG, IT_FRONT };
typedef struct nf_item {
    int32_t kind;
    nof_idx v[3];
    int32_t left, right; /* IT_SEG: regions */
    double n[2];         /* IT_FRONT: the direction it grows into */
    int32_t ent;         /* IT_SEG: the boundary entity it is (a piece of) */
    int32_t stamp;       /* IT_SEG: layer in which a chain end slid along it */
} nf_item;

typedef struct nf_near {
    int32_t item;
    double box[4]; /* its stored box */
} nf_near;

typedef struct nf_cell {
    int32_t off, nv, region, layer, subdiv;
    int quad; /* (P, Q, Q', P'): lateral edges v0-v3 and v1-v2, subdividable */
} nf_cell;

typedef struct nf_img {
    double x[2];   /* position (of the cluster, at a root) */
    double sum[2];
    int32_t count;
    int32_t uf;    /* union-find parent */
    nof_idx origin;/* the front node it was offset from */
    int32_t layer;
    int32_t wall;  /* IT_SEG item the image slides on (it splits it), -1 */
    nof_idx exist; /* the image is this existing wall vertex, else NOF_NONE */
    int32_t nabs;  /* wall vertices passed between the node and the image */
    nof_idx abs[4];
} nf_img;

enum { C_QUAD, C_TRI, C_PENT, C_CORNER };
typedef struct nf_cand {
    int32_t kind, edge, edge2;
    int32_t mid; /* C_CORNER: the middle image of a corner beyond 7 pi / 4, or -1 */
    int accepted;
    int32_t level;
    double h, n[2];
    int32_t np, ntop, ntri;
    nof_idx poly[MAXPOLY], top[MAXPOLY], tri[3 * (MAXPOLY - 2)];
    int32_t nwall, wall_item[2];
    nof_idx wall_pt[2], wall_from[2]; /* the images that split wall_item, their nodes */
} nf_cand;

typedef struct nf {
    const nof_host *h;
    nof_stage *st;
    nof_mesh *m;
    const nof_predicates *pr;
    const noffset2d_options *opt;
    double *xy;
    int32_t *layer;
    nof_idx *parent;
    uint32_t *pfl;
    nof_idx np, npcap, np0;
    int32_t nb0;          /* boundary entities of the input: the first IT_SEG items */
    int32_t *wall_in, *wall_out; /* per point: the wall (IT_SEG item) arriving / leaving */
    int32_t wallcap;
    int32_t stamp;        /* layer counter for nf_item.stamp */
    nf_edge *e;
    int32_t ne, necap;
    nf_item *it;
    int32_t nit, nitcap;
    noffset2d_boxes *boxes;
    nf_cell *c;
    int32_t nc, nccap;
    nof_idx *cv;
    int32_t ncv, ncvcap;
    nf_img *img;
    int32_t nimg, nimgcap;
    nf_cand *cand;
    int32_t ncand, ncandcap;
    int32_t *ia, *ib, *pent, *act;
    double *eh;
    int32_t scap;
    nf_near *near;        /* the stored items near the candidate under test */
    int32_t nnear, nearcap;
    /* the region being grown */
    int32_t region;
    double maxedge;
    int32_t terminateline;
    /* figures */
    int32_t nrejected, nnearmiss, ncollapse, nterminate, nsplit, ncorner, maxlayer;
} nf;

typedef struct slice_edge {
    nof_idx a, b;
    int32_t region;
} slice_edge;

/* appends a point to the run's private copy; 0 or NOF_ENOMEM */
int noffset2d_add_point(nf *g, const double *x, int32_t layer, nof_idx parent, nof_idx *out);

/* Anisotropy enhancement: cuts the subdividable quadrilaterals (2d-noffset_subdivide.c);
 * rebuilds g->c / g->cv and returns the new inner layer edges in *se (caller frees). */
int noffset2d_subdivide_cells(nf *g, slice_edge **se, int32_t *nse);

#endif
