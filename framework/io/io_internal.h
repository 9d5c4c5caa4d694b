/* Helpers shared by the readers and writers of framework/io (not exported further). */
#ifndef NOF_IO_INTERNAL_H
#define NOF_IO_INTERNAL_H

#include <stdio.h>

#include "io/io.h"

/* ---- line-oriented text input: '#' starts a comment, blank lines are skipped ---- */
typedef struct io_lines {
    const char *path;
    char *buf; /* whole file, NUL-terminated */
    size_t map_len; /* > 0: buf is a mapping of that many bytes (io_lines_open) */
    size_t len, pos;
    int lineno;    /* line number of `line` (1-based) */
    char *line;    /* current line, comment stripped */
    char *cur;     /* parse position inside `line` */
    int keep_hash; /* 1: '#' is no comment (Gmsh, XML) */
} io_lines;

/* Reads the whole file.  NOF_EIO with "FILE: cannot open: why" on failure. */
int io_lines_open(io_lines *L, const char *path, nof_error *err);
void io_lines_close(io_lines *L);
/* Next non-empty line into L->line / L->cur; 0 at end of file, 1 otherwise. */
int io_next_line(io_lines *L);
/* Like io_next_line, but end of file is an error "FILE:LINE: unexpected end of file,
 * expected WHAT". */
int io_need_line(io_lines *L, const char *what, nof_error *err);
/* Tokens of the current line.  Errors name the file, line and `what`. */
int io_int(io_lines *L, long *v, const char *what, nof_error *err);
int io_real(io_lines *L, double *v, const char *what, nof_error *err); /* finite only */
int io_has_token(io_lines *L);                   /* another token on the current line? */
/* strtod's result and end pointer for every input (C locale), fast for plain decimals
 * (io_number.c). */
double io_strtod(const char *s, char **end);
int io_end_of_line(io_lines *L, nof_error *err); /* error when tokens are left */
/* "FILE:LINE: ..." for the current line (returns code). */
int io_fail(io_lines *L, nof_error *err, int code, const char *fmt, ...) NOF_PRINTF(4, 5);

/* ---- number formatting for the writers (io_format.c) ---- */
/* Each writes the bytes snprintf would for "%lld", "%.17g" and "%.3f" at p (no NUL) and
 * returns the end; room for IO_WBUF_ROOM bytes is enough (%.3f of 1e308 has 313). */
char *io_fmt_int(char *p, long long v);
char *io_fmt_g17(char *p, double x);
char *io_fmt_f3(char *p, double x);
/* A writer's buffer in front of a FILE: io_wbuf_room() gives IO_WBUF_ROOM free bytes
 * (any one number of the formats above fits), the caller advances w->p.  Errors show up
 * in ferror(f) as with fprintf. */
enum { IO_WBUF_ROOM = 512 };
typedef struct io_wbuf {
    FILE *f;
    char *p;
    char buf[1 << 16];
} io_wbuf;
void io_wbuf_init(io_wbuf *w, FILE *f);
char *io_wbuf_flush(io_wbuf *w); /* writes the buffered bytes; returns w->p */
void io_wbuf_str(io_wbuf *w, const char *s);
static inline char *io_wbuf_room(io_wbuf *w)
{
    return w->p + IO_WBUF_ROOM <= w->buf + sizeof w->buf ? w->p : io_wbuf_flush(w);
}
static inline void io_wbuf_char(io_wbuf *w, char c) { *io_wbuf_room(w) = c, w->p++; }

/* ---- two threads for the large inputs (io_parallel.c) ---- */
/* Below this many vertices a second thread costs more than it saves. */
#define IO_PARALLEL_MIN 50000

/* ---- atomic output ---- */
typedef struct io_out {
    FILE *f;
    char *tmp;  /* temporary name in the target's directory */
    char *path; /* final name */
} io_out;

int io_out_open(io_out *o, const char *path, nof_error *err);
/* Closes every file and renames all of them when all were written; otherwise removes
 * every temporary.  Returns 0 or NOF_EIO. */
int io_out_commit(io_out *o, int n, nof_error *err);
void io_out_abort(io_out *o, int n);

/* ---- geometry helpers ---- */
/* Triangulates a simple polygon (nv >= 3 vertices pts[2*i], possibly non-convex, with
 * collinear vertices) by exact ear cutting into nv-2 triangles tri[3*k] (indices into
 * the polygon), oriented like the polygon.  NOF_EGEOM when it is not simple. */
int io_earcut(const double *pts, int nv, int *tri);
/* Reserves and fills the split of cell k of m into simplices (vertex indices in
 * out[(dim+1)*i]); *n is the number of simplices.  Triangles counter-clockwise, tets
 * positive.  *out is malloc'ed by the callee (caller frees; may be reused with realloc). */
int io_split_cell(const nof_mesh *m, nof_idx k, nof_idx **out, int *cap, int *n);

/* path with its extension replaced by ext (".ele"); malloc'ed, NULL on failure. */
char *io_sibling(const char *path, const char *ext);
/* Extension of path including the dot, or "" */
const char *io_extension(const char *path);
int io_file_exists(const char *path);

/* Unique sanitised physical names of the used regions and markers, in the order of
 * ids (regions) then markers: names[i] for the i-th entry of ids[] / markers[]. */
typedef struct io_names {
    int32_t nreg, nbnd;
    int32_t *reg_id;     /* sorted region ids used by elements and cells */
    int32_t *bnd_marker; /* sorted markers of written boundary entities */
    char **reg_name, **bnd_name;
} io_names;

int io_names_build(const nof_mesh *m, io_names *nm, nof_error *err);
void io_names_free(io_names *nm);
int io_names_reg_index(const io_names *nm, int32_t id);     /* -1 if absent */
int io_names_bnd_index(const io_names *nm, int32_t marker); /* -1 if absent */

/* The elements a writer emits, in this order: boundary entities with a marker (tag =
 * marker, src = -1 - j for entity j), simplices (tag = region, src = t), cells (split
 * into simplices, or kept whole when keep_quads and the format knows the shape;
 * src = ne + k). */
enum io_shape { IO_LINE = 1, IO_TRI = 2, IO_QUAD = 3, IO_TET = 4, IO_PRISM = 5 };
typedef struct io_cells {
    int32_t n, nbnd; /* all of them; the first nbnd are boundary entities */
    int32_t *shape;  /* enum io_shape */
    nof_idx *off;    /* n + 1 entries into verts */
    nof_idx *verts;
    int32_t *tag;
    int32_t *src;
} io_cells;

int io_cells_build(const nof_mesh *m, int keep_quads, io_cells *c, const char *path,
                   nof_error *err);
void io_cells_free(io_cells *c);
int io_shape_nverts(int shape);
/* Orients the 3D cells for Gmsh and VTK, whose positive tetrahedron has v3 on the side
 * the right-hand normal of (v0, v1, v2) points to (orient3d < 0, the opposite of the mesh
 * ABI).  Prisms (a0 a1 a2 b0 b1 b2, ai-bi the vertical edges) are kept like the ABI's
 * tetrahedra, orient3d(a0, a1, a2, b0) > 0, in VTK (its wedge convention) and get the
 * opposite in Gmsh.  Exact, per element, so any input orientation comes out right. */
enum { IO_CONV_GMSH = 0, IO_CONV_VTK = 1 };
void io_cells_orient(io_cells *c, const nof_mesh *m, int conv);
/* Checks that every tag is positive (Gmsh physical tags). */
int io_cells_positive_tags(const io_cells *c, const char *path, nof_error *err);

/* The writers, called by nof_write_mesh with the options resolved. */
int io_write_msh(const nof_mesh *m, const char *path, int version41, const nof_write_options *o,
                 nof_error *err);
int io_write_vtu(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err);
int io_write_node(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err);
int io_write_svg(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err);

/* The mesh readers, called by nof_read_mesh. */
int io_read_msh(const char *path, nof_mesh **out, nof_error *err);
int io_read_vtu(const char *path, nof_mesh **out, nof_error *err);
int io_read_node_mesh(const char *path, nof_mesh **out, nof_error *err);

/* Puts a prism read from a file into the mesh's convention, orient3d(a0, a1, a2, b0) > 0. */
void io_orient_prism(const nof_mesh *m, nof_idx *v);
/* Makes triangles counter-clockwise / tets positive (swapping two vertices); NOF_EGEOM
 * naming `what` and the element when one is degenerate. */
int io_orient_elements(nof_mesh *m, const char *path, nof_error *err);

/* ---- shared by the geometry readers (io_poly.c, io_facets.c) ---- */
/* What the readers remember for messages after parsing. */
typedef struct io_geom_lines {
    int *vert; /* input line of vertex i */
    int *ent;  /* input line of boundary entity j (segment / facet of triangle j) */
    int nent_cap;
    int *seed; /* input line of seed s */
    int nseed_cap;
} io_geom_lines;

int io_push_line(int **arr, int *cap, int at, int line);
int io_oom(const char *path, nof_error *err);
/* A vertex reference of the file (ids from base) -> 0-based index, range-checked. */
int io_vertex_ref(io_lines *L, const nof_mesh *m, long base, nof_idx *v, const char *what,
                  nof_error *err);
/* Exactly equal coordinates: "FILE:LINE: vertex b duplicates vertex a". */
int io_check_duplicates(const char *path, const nof_mesh *m, long base, const int *vline,
                        nof_error *err);
/* The TetGen facets section (its header line is current), triangulated into m. */
int io_read_facets(io_lines *L, nof_mesh *m, long base, nof_plc_facets *pf, io_geom_lines *gl,
                   nof_error *err);
/* Repeated facets and closedness of the PLC's surface. */
int io_check_plc(const char *path, const nof_mesh *m, const nof_plc_facets *pf, long base,
                 const io_geom_lines *gl, nof_error *err);

/* 2D PSLG checks of a geometry read from L->path: duplicates, crossings, closedness.
 * seg_line[j] is the input line of segment j, vert_line[i] of vertex i. */
int io_validate_pslg(const nof_mesh *m, const char *path, const int *vert_line, const int *seg_line,
                     nof_error *err);

#endif
