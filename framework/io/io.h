/* Readers and writers of every file format noffset knows (docs/formats.md).
 *
 * All functions return 0 or a negative nof_status and record a one-line message in *err
 * ("FILE:LINE: what" for input errors).  Nothing is printed.  A failed reader leaves
 * *out (and *suggested, *facets) NULL; a failed writer leaves no file behind.
 */
#ifndef NOF_IO_IO_H
#define NOF_IO_IO_H

#include <cjson/cJSON.h>

#include <noffset/mesh.h>

#include "util/error.h"

/* ---- geometry input ---------------------------------------------------------------
 *
 * nof_read_geometry reads
 *   - a Triangle .poly (2D PSLG: vertices, segments with markers, holes, regional
 *     attributes) or a TetGen .poly (3D PLC: facets, markers, holes, regions); the
 *     dimension comes from the node header line "N dim nattr nmark";
 *   - a .node (points only; with a sibling .ele also its elements, the first element
 *     attribute being the region id);
 * and the JSON sidecar <base>.json next to it when present (regions: id -> name,
 * material; boundaries: marker -> name, kind).  The sidecar's "suggested" object is
 * returned in *suggested (detached, the caller cJSON_Delete()s it; NULL when absent or
 * when suggested is NULL).
 *
 * Into the mesh go: input vertices (pflags NOF_PF_INPUT | NOF_PF_BOUNDARY for vertices on
 * a segment/facet, layer NOF_LAYER_NONE, parent NOF_NONE); segments as boundary entities
 * (bflags NOF_BF_GEOMETRY | NOF_BF_LOCKED, bmarker = the segment marker); region points
 * as seeds with their region id, hole points as seeds with region NOF_NONE.
 *
 * bregion: NOF_NONE on both sides of every entity; which regions lie left/right of a
 * segment is decided later (host / 2d-boundary) from the seeds.
 * 3D facets are triangulated in the plane of their dominant normal axis into boundary
 * triangles whose vertices are only the facet's vertices (bregion NOF_NONE on both sides,
 * orientation that of the facet's first polygon): a facet of one simple polygon (planar,
 * possibly non-convex, with collinear vertices) by exact ear cutting; a facet of several
 * polygons, segments or with facet holes by the constrained Delaunay kernel (polygon
 * edges locked, the outside and what a hole point reaches removed).  The facets
 * themselves are returned in *facets when facets != NULL, so a surface mesher can
 * re-triangulate each facet in its own plane.
 *
 * Validation (NOF_EPARSE for syntax, NOF_EGEOM for geometry), all geometric tests exact:
 * malformed lines, wrong counts, ids out of range, NaN/inf coordinates, duplicate vertices,
 * unused vertices, markers or region ids missing from the sidecar, unknown keys in it;
 * 2D: zero-length or repeated segments, crossing or overlapping segments, a vertex on a
 * segment interior (sweep), a region or hole point on a segment, and non-closed
 * boundaries: every segment must lie on a cycle of the PSLG (no bridge), so that it
 * separates two faces; a dangling end is the simplest bridge;
 * 3D: facet polygons that are not simple in their plane, repeated facets, facets meeting
 * other than in shared edges and vertices (piercing, coplanar overlap, T-junctions), and
 * a surface that is not closed (a triangle edge used once).
 */

/* The facets of a 3D PLC in the order of the file. */
typedef struct nof_plc_facets {
    int32_t nfacets;
    nof_idx *facet_poly; /* nfacets + 1: facet f has polygons facet_poly[f] .. [f+1]-1 */
    nof_idx *poly_off;   /* npolygons + 1: polygon p has the mesh vertices */
    nof_idx *poly_verts; /*   poly_verts[poly_off[p] .. poly_off[p+1]-1] (1 = a point,
                          *   2 = a segment inside the facet, >= 3 a closed polygon) */
    int32_t *marker;     /* facet marker */
    nof_idx *hole_off;   /* nfacets + 1: facet f has the hole points */
    double *hole_xyz;    /*   hole_xyz[3k .. 3k+2], k in hole_off[f] .. hole_off[f+1]-1 */
    nof_idx *tri_off;    /* nfacets + 1: boundary entities tri_off[f] .. tri_off[f+1]-1
                          * of the mesh are the triangles of facet f */
} nof_plc_facets;

void nof_plc_facets_free(nof_plc_facets *f);

int nof_read_geometry(const char *path, nof_mesh **out, cJSON **suggested, nof_error *err);
/* The same, also returning the 3D facet polygons (*facets NULL for 2D input). */
int nof_read_geometry_facets(const char *path, nof_mesh **out, cJSON **suggested,
                             nof_plc_facets **facets, nof_error *err);

/* Loads a sidecar JSON file into the mesh's region and boundary tables (for the mesh
 * readers; nof_read_geometry calls it itself).  *suggested as above, may be NULL. */
int nof_read_sidecar(const char *json_path, nof_mesh *m, cJSON **suggested, nof_error *err);

/* ---- mesh input -------------------------------------------------------------------
 *
 * nof_read_mesh reads a mesh by extension:
 *   .msh   Gmsh 2.2 or 4.1 ASCII (detected from $MeshFormat).  Elements of dimension d
 *          (triangles in 2D, tetrahedra in 3D; d is the highest element dimension) become
 *          simplices with region = physical tag; elements of dimension d-1 (lines /
 *          triangles) become boundary entities with marker = physical tag
 *          (NOF_BF_GEOMETRY); quads (2D) become NOF_CELL_POLYGON cells; physical names
 *          fill the region (dim d) and boundary (dim d-1) tables.  2D is recognised by
 *          all z == 0 and no 3D element.
 *   .vtu   VTK XML UnstructuredGrid, ASCII (as nof_write_mesh writes it): cell data
 *          "gmsh:physical" is the region / marker, FieldData arrays name -> [tag, dim]
 *          fill the tables, point data "layer" the layer index.
 *   .node  Triangle/TetGen nodes with the sibling .ele (region = first attribute) and,
 *          when present, .poly (2D segments) or .face (3D faces) as boundary entities.
 * A sibling <base>.json sidecar is not read here (use nof_read_sidecar).
 * Triangles are made counter-clockwise and tetrahedra positive (exact predicates) when
 * the file has them the other way round; degenerate elements are an error.  Prisms
 * (a0 a1 a2 b0 b1 b2, ai-bi the vertical edges) come back with orient3d(a0,a1,a2,b0) > 0,
 * like tetrahedra; writers turn 3D elements into each format's own convention.
 */
int nof_read_mesh(const char *path, nof_mesh **out, nof_error *err);

/* ---- mesh output ------------------------------------------------------------------ */

enum nof_mesh_format {
    NOF_FMT_AUTO = 0, /* from the extension: .msh = 4.1, .vtu, .node, .svg */
    NOF_FMT_MSH22 = 1,
    NOF_FMT_MSH41 = 2,
    NOF_FMT_VTU = 3,
    NOF_FMT_NODE = 4, /* .node + .ele, + .poly (2D) / .face (3D) when there are markers */
    NOF_FMT_SVG = 5
};

/* An int32 per element written as VTU cell data (other formats ignore it).  values has
 * m->ne + m->ncell entries: simplices first, then cells; split cells repeat their value. */
typedef struct nof_cell_flags {
    const char *name;      /* e.g. "delaunay_violation"; [A-Za-z][A-Za-z0-9_]* */
    const int32_t *values; /* borrowed for the call */
} nof_cell_flags;

typedef struct nof_write_options {
    int32_t format;     /* enum nof_mesh_format */
    double scale;       /* coordinates are multiplied by it (um -> cm: 1e-4); 0 = 1 */
    int32_t keep_quads; /* 1: 4-vertex NOF_CELL_POLYGON cells written as quads and
                         * NOF_CELL_PRISM cells as prisms (msh41, vtu), other polygons
                         * split; 0: all cells split into simplices (exact ear cutting,
                         * prisms into 3 tets by the smallest-index diagonal rule).
                         * msh22, node and svg always split. */
    int32_t nflags;
    const nof_cell_flags *flags;
    /* SVG only */
    int32_t svg_zoom;     /* 1: show only svg_window */
    double svg_window[4]; /* xmin, ymin, xmax, ymax in mesh units (before scale) */
    int32_t svg_width;    /* pixels; 0 = 1000 (height follows the aspect ratio) */
} nof_write_options;

/* Defaults: auto format, scale 1, split cells, no flags, no zoom, width 1000. */
void nof_write_options_init(nof_write_options *o);

/* "msh22", "msh41", "msh" (= msh41), "vtu", "node", "svg" -> *fmt; NOF_EINVAL otherwise. */
int nof_format_from_name(const char *name, int32_t *fmt, nof_error *err);
/* From the extension of path; NOF_EUNSUP for an unknown extension. */
int nof_format_from_path(const char *path, int32_t *fmt, nof_error *err);

/* Writes the mesh (o may be NULL for defaults).  Output is atomic (temporary file in the
 * same directory, then rename; several files of one format are all renamed only when all
 * were written) and byte-identical for the same mesh and options (%.17g coordinates).
 * Boundary entities without a marker (bmarker NOF_NONE, e.g. front edges) are not
 * written.  Gmsh physical names are the region / boundary names sanitised by
 * nof_physical_name; a region or marker without a table entry is named region_<id> /
 * boundary_<marker>. */
int nof_write_mesh(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err);

/* Sanitises name into [A-Za-z][A-Za-z0-9_:@]*: other characters become '_', a name not
 * starting with a letter gets the prefix "r_" (or is "unnamed" when empty).  Writes at most
 * size bytes (size >= 8) including the terminator; returns the length. */
size_t nof_physical_name(const char *name, char *buf, size_t size);

#endif
