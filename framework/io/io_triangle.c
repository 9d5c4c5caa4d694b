/* Triangle / TetGen output: .node, .ele (region as attribute), .poly (2D segments) or
 * .face (3D boundary triangles) with markers; 1-based. */
#include "io/io_internal.h"

#include <stdlib.h>
#include <string.h>

int io_write_node(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err)
{
    int d = m->dim;
    const char *ext[3] = {".node", ".ele", d == 2 ? ".poly" : ".face"};
    io_out out[3];
    io_cells c;
    int rc = io_cells_build(m, 0, &c, path, err), nopen = 0;
    if (rc)
        return rc;
    for (int i = 0; i < 3 && rc == 0; i++) {
        char *p = io_sibling(path, ext[i]);
        rc = p ? io_out_open(&out[i], p, err)
               : nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
        free(p);
        nopen += rc == 0;
    }
    if (rc) {
        io_out_abort(out, nopen);
        io_cells_free(&c);
        return rc;
    }
    double s = o->scale;
    FILE *f = out[0].f;
    fprintf(f, "%d %d 0 0\n", (int)m->np, d);
    for (nof_idx i = 0; i < m->np; i++) {
        const double *x = m->xyz + (size_t)d * i;
        if (d == 2)
            fprintf(f, "%d %.17g %.17g\n", (int)i + 1, x[0] * s, x[1] * s);
        else
            fprintf(f, "%d %.17g %.17g %.17g\n", (int)i + 1, x[0] * s, x[1] * s, x[2] * s);
    }
    f = out[1].f;
    fprintf(f, "%d %d 1\n", (int)(c.n - c.nbnd), d + 1);
    for (int32_t e = c.nbnd; e < c.n; e++) {
        fprintf(f, "%d", (int)(e - c.nbnd) + 1);
        for (nof_idx k = c.off[e]; k < c.off[e + 1]; k++)
            fprintf(f, " %d", (int)c.verts[k] + 1);
        fprintf(f, " %d\n", (int)c.tag[e]);
    }
    f = out[2].f;
    if (d == 2)
        fprintf(f, "0 2 0 0\n");
    fprintf(f, "%d 1\n", (int)c.nbnd);
    for (int32_t e = 0; e < c.nbnd; e++) {
        fprintf(f, "%d", (int)e + 1);
        for (nof_idx k = c.off[e]; k < c.off[e + 1]; k++)
            fprintf(f, " %d", (int)c.verts[k] + 1);
        fprintf(f, " %d\n", (int)c.tag[e]);
    }
    if (d == 2)
        fprintf(f, "0\n");
    io_cells_free(&c);
    return io_out_commit(out, 3, err);
}
