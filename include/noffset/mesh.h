/* The mesh ABI: one struct-of-arrays mesh for 2D and 3D, handed from stage to stage.
 *
 * OWNERSHIP.  The host owns every array and every string.  A plugin reads and writes the
 * arrays in place and changes the counts, but it grows them only through the host's
 * mesh services (nof_host.mesh_reserve ...).  ANY growth may move ANY array: never keep a
 * pointer into the mesh across a call that can grow it; keep indices instead.
 *
 * POINTS.  xyz[dim*i + k].  layer[i] is the normal-offsetting layer the point was
 * created in (0 = on the front it grew from, k = k-th layer, NOF_LAYER_NONE = not an
 * offsetting point).  parent[i] is the point it was offset from (its growth line), or
 * NOF_NONE.  pflags[i] holds NOF_PF_* bits.
 *
 * BOUNDARY ENTITIES (constraints).  2D segments (2 vertices) or 3D triangles (3
 * vertices) in bverts[dim*j + k].  bmarker[j] is the geometry's boundary marker (the
 * sidecar key) or NOF_NONE for a pure constraint (e.g. a locked front edge).
 * bregion[2*j + 0] is the region on the left of a->b (2D) / on the side the normal
 * (b-a)x(c-a) points to (3D); bregion[2*j + 1] the other side; NOF_NONE = outside.
 * bflags[j] holds NOF_BF_* bits.  bfacet[j] is the input entity the entity lies on: the
 * 0-based index of the input segment (2D) or facet polygon (3D, file order), NOF_NONE for
 * a pure constraint; a plugin that splits an entity gives the pieces the same bfacet.
 *
 * SIMPLICES.  elem[(dim+1)*t + k]: triangles counter-clockwise (orient2d > 0), tetrahedra
 * positive (nof_predicates.orient3d(v0,v1,v2,v3) > 0).  Face f of an element is the one
 * opposite its vertex f.  adj[(dim+1)*t + f] = (dim+1)*t' + f' (the same face seen from
 * the neighbour t') or NOF_NONE.  Adjacency is trusted only while adj_valid is set:
 * adding elements through the host clears it, nof_host.mesh_build_adjacency rebuilds it,
 * and a kernel that publishes a triangulation with its adjacency sets it.  eregion[t] is the region id, elock[t] has
 * bit f set when face f is a locked constraint.
 *
 * CELLS.  Non-simplicial elements (quadrilaterals and pentagons of the offsetting layers
 * in 2D, prisms in 3D) are kept as a CSR list: cell k has vertices
 * cell_verts[cell_off[k] .. cell_off[k+1]-1] (2D polygons counter-clockwise; prisms
 * a0 a1 a2 b0 b1 b2 with ai-bi the lateral edges and orient3d(a0, a1, a2, b0) > 0, like
 * tetrahedra), region cell_region[k], kind cell_kind[k].  Writers split them into simplices unless quads
 * are asked for.
 *
 * TABLES.  Regions (id, name, material) and boundaries (marker, name, kind) come from the
 * geometry's sidecar; seeds are the region points (and holes: region NOF_NONE) of the
 * input geometry.
 */
#ifndef NOFFSET_MESH_H
#define NOFFSET_MESH_H

#include "abi.h"

#define NOF_LAYER_NONE (-1)

/* point flags */
#define NOF_PF_INPUT 0x1u     /* vertex of the input geometry: never moved or dropped */
#define NOF_PF_BOUNDARY 0x2u  /* lies on a boundary entity */
#define NOF_PF_FRONT 0x4u     /* created by normal offsetting */
#define NOF_PF_STEINER 0x8u   /* inserted by Delaunay refinement / recovery */

/* boundary-entity flags */
#define NOF_BF_GEOMETRY 0x1u  /* part of the input geometry (segment / facet) */
#define NOF_BF_FRONT 0x2u     /* edge/face of a normal-offsetting front */
#define NOF_BF_LOCKED 0x4u    /* constraint: Delaunay flips must not remove it */

/* cell kinds */
enum nof_cell_kind { NOF_CELL_POLYGON = 1, NOF_CELL_PRISM = 2 };

/* boundary kinds (sidecar "kind") */
enum nof_boundary_kind {
    NOF_BK_UNKNOWN = 0,
    NOF_BK_INTERFACE = 1,
    NOF_BK_CONTACT = 2,
    NOF_BK_ARTIFICIAL = 3
};

typedef struct nof_region_info {
    int32_t id;           /* the geometry's region attribute */
    const char *name;     /* unique, [A-Za-z][A-Za-z0-9_]* */
    const char *material; /* e.g. "Silicon", "Oxide" */
} nof_region_info;

typedef struct nof_boundary_info {
    int32_t marker;       /* the geometry's segment / facet marker */
    const char *name;
    int32_t kind;         /* enum nof_boundary_kind */
} nof_boundary_info;

typedef struct nof_mesh {
    uint32_t struct_size; /* sizeof(nof_mesh) of the host that made it */
    int32_t dim;          /* 2 or 3 */

    /* points */
    nof_idx np, np_cap;
    double *xyz;
    int32_t *layer;
    nof_idx *parent;
    uint32_t *pflags;

    /* boundary entities */
    nof_idx nb, nb_cap;
    nof_idx *bverts;
    int32_t *bmarker;
    int32_t *bregion;
    uint32_t *bflags;
    int32_t *bfacet;

    /* simplices */
    nof_idx ne, ne_cap;
    nof_idx *elem;
    nof_idx *adj;         /* ne_cap * (dim+1); meaningful only while adj_valid != 0 */
    int32_t adj_valid;    /* cleared by every element change made through the host */
    int32_t *eregion;
    uint32_t *elock;

    /* non-simplicial cells (CSR) */
    nof_idx ncell, ncell_cap;
    nof_idx ncellv, ncellv_cap;
    nof_idx *cell_off;    /* ncell + 1 entries; cell_off[0] == 0 */
    nof_idx *cell_verts;
    int32_t *cell_region;
    int32_t *cell_kind;

    /* tables */
    int32_t nregions;
    nof_region_info *regions;
    int32_t nboundaries;
    nof_boundary_info *boundaries;

    /* seeds of the input geometry: region points (region id) and holes (NOF_NONE) */
    nof_idx nseeds;
    double *seed_xyz;     /* dim * nseeds */
    int32_t *seed_region;
} nof_mesh;

#endif
