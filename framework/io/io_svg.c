/* SVG picture of a 2D mesh: elements filled by material, boundaries by kind, legend;
 * optional zoom window. */
#include "io/io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"

static const char *material_colour(const char *mat, int index)
{
    static const struct {
        const char *name, *colour;
    } known[] = {{"Silicon", "#a9c4eb"},   {"Oxide", "#f4e7a1"}, {"PolySilicon", "#e8a3a3"},
                 {"Nitride", "#b5e3b0"},   {"Metal", "#c9c9c9"}, {"Aluminum", "#c9c9c9"},
                 {"Germanium", "#d6b3e6"}, {"SiGe", "#c6a6e0"}};
    static const char *palette[] = {"#ffd59e", "#9ee6ff", "#ffb3de", "#d0f0a0",
                                    "#c0c0ff", "#ffc0a0", "#a0e0c0", "#e0e0a0"};
    for (size_t i = 0; mat && i < sizeof known / sizeof known[0]; i++)
        if (strcmp(mat, known[i].name) == 0)
            return known[i].colour;
    return palette[index % (int)(sizeof palette / sizeof palette[0])];
}

typedef struct view {
    double x0, y0, x1, y1, k;
} view;

/* "%.3f,%.3f" of every point in picture coordinates, formatted once (a point is a
 * vertex of about six triangles): point i is text[off[i] .. off[i + 1]). */
typedef struct pt_text {
    char *text;
    size_t *off;
} pt_text;

static int pt_text_build(pt_text *t, const nof_mesh *m, const view *v)
{
    size_t cap = ((size_t)m->np + 1) * 32 + 2 * IO_WBUF_ROOM, len = 0;
    t->text = malloc(cap);
    t->off = malloc(((size_t)m->np + 1) * sizeof *t->off);
    if (!t->text || !t->off)
        return NOF_ENOMEM;
    t->off[0] = 0;
    for (nof_idx i = 0; i < m->np; i++) {
        if (cap - len < 2 * IO_WBUF_ROOM) { /* far-away points: long numbers */
            char *g = realloc(t->text, 2 * cap);
            if (!g)
                return NOF_ENOMEM;
            t->text = g;
            cap *= 2;
        }
        const double *x = m->xyz + 2 * (size_t)i;
        char *p = io_fmt_f3(t->text + len, (x[0] - v->x0) * v->k);
        *p++ = ',';
        p = io_fmt_f3(p, (v->y1 - x[1]) * v->k);
        len = (size_t)(p - t->text);
        t->off[i + 1] = len;
    }
    return 0;
}

static void pt(io_wbuf *w, const pt_text *t, nof_idx i)
{
    size_t n = t->off[i + 1] - t->off[i];
    if (n > IO_WBUF_ROOM) { /* two numbers of hundreds of digits */
        io_wbuf_flush(w);
        fwrite(t->text + t->off[i], 1, n, w->f);
        return;
    }
    char *p = io_wbuf_room(w);
    memcpy(p, t->text + t->off[i], n);
    w->p = p + n;
}

static int visible(const nof_mesh *m, const view *v, const nof_idx *vs, int n)
{
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 2; k++) {
            double x = m->xyz[2 * (size_t)vs[i] + k];
            lo[k] = x < lo[k] ? x : lo[k];
            hi[k] = x > hi[k] ? x : hi[k];
        }
    return hi[0] >= v->x0 && lo[0] <= v->x1 && hi[1] >= v->y0 && lo[1] <= v->y1;
}

int io_write_svg(const nof_mesh *m, const char *path, const nof_write_options *o, nof_error *err)
{
    view v;
    if (o->svg_zoom) {
        v.x0 = o->svg_window[0], v.y0 = o->svg_window[1];
        v.x1 = o->svg_window[2], v.y1 = o->svg_window[3];
        if (!(v.x1 > v.x0) || !(v.y1 > v.y0))
            return nof_error_set(err, NOF_EINVAL, "%s: empty SVG zoom window", path);
    } else {
        v.x0 = v.y0 = HUGE_VAL;
        v.x1 = v.y1 = -HUGE_VAL;
        for (nof_idx i = 0; i < m->np; i++) {
            const double *x = m->xyz + 2 * (size_t)i;
            v.x0 = fmin(v.x0, x[0]), v.x1 = fmax(v.x1, x[0]);
            v.y0 = fmin(v.y0, x[1]), v.y1 = fmax(v.y1, x[1]);
        }
        if (m->np == 0)
            v.x0 = v.y0 = 0, v.x1 = v.y1 = 1;
        double w = fmax(v.x1 - v.x0, v.y1 - v.y0), pad = w > 0 ? 0.02 * w : 1;
        v.x0 -= pad, v.x1 += pad, v.y0 -= pad, v.y1 += pad;
    }
    v.k = o->svg_width / (v.x1 - v.x0);
    double height = ceil((v.y1 - v.y0) * v.k);
    if (height < 1)
        height = 1;
    io_cells c;
    io_names nm;
    io_out out;
    int rc = io_cells_build(m, 0, &c, path, err);
    if (rc)
        return rc;
    if ((rc = io_names_build(m, &nm, err))) {
        io_cells_free(&c);
        return rc;
    }
    io_wbuf *w = malloc(sizeof *w);
    pt_text txt = {NULL, NULL};
    if (!w || pt_text_build(&txt, m, &v) || (rc = io_out_open(&out, path, err))) {
        int oom = !w || !txt.text || !txt.off || rc == 0;
        free(w);
        free(txt.text);
        free(txt.off);
        io_names_free(&nm);
        io_cells_free(&c);
        return oom ? nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path) : rc;
    }
    FILE *f = out.f;
    io_wbuf_init(w, f);
    int legend_h = 16 * (nm.nreg + 1);
    fprintf(f,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
            "viewBox=\"0 0 %d %d\">\n",
            (int)o->svg_width, (int)height + legend_h, (int)o->svg_width, (int)height + legend_h);
    fprintf(f,
            "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
            "<svg x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" overflow=\"hidden\">\n",
            (int)o->svg_width, (int)height);
    for (int32_t r = 0; r < nm.nreg; r++) {
        const nof_region_info *ri = nof_mesh_region(m, nm.reg_id[r]);
        fprintf(f, "<g id=\"%s\" fill=\"%s\" stroke=\"#555555\" stroke-width=\"0.25\">\n",
                nm.reg_name[r], material_colour(ri ? ri->material : NULL, r));
        for (int32_t e = c.nbnd; e < c.n; e++) {
            if (c.tag[e] != nm.reg_id[r] ||
                !visible(m, &v, c.verts + c.off[e], (int)(c.off[e + 1] - c.off[e])))
                continue;
            io_wbuf_str(w, "<polygon points=\"");
            for (nof_idx k = c.off[e]; k < c.off[e + 1]; k++) {
                if (k > c.off[e])
                    io_wbuf_char(w, ' ');
                pt(w, &txt, c.verts[k]);
            }
            io_wbuf_str(w, "\"/>\n");
        }
        io_wbuf_flush(w);
        fprintf(f, "</g>\n");
    }
    for (int32_t b = 0; b < nm.nbnd; b++) {
        const nof_boundary_info *bi = nof_mesh_boundary(m, nm.bnd_marker[b]);
        int kind = bi ? bi->kind : NOF_BK_UNKNOWN;
        const char *col = kind == NOF_BK_CONTACT     ? "#cc0000"
                          : kind == NOF_BK_INTERFACE ? "#0033cc"
                                                     : "#000000";
        double wdt = kind == NOF_BK_CONTACT ? 2.5 : kind == NOF_BK_INTERFACE ? 1.5 : 1.0;
        fprintf(f, "<g id=\"%s\" stroke=\"%s\" stroke-width=\"%.1f\" fill=\"none\">\n",
                nm.bnd_name[b], col, wdt);
        for (int32_t e = 0; e < c.nbnd; e++) {
            if (c.tag[e] != nm.bnd_marker[b] || !visible(m, &v, c.verts + c.off[e], 2))
                continue;
            io_wbuf_str(w, "<polyline points=\"");
            pt(w, &txt, c.verts[c.off[e]]);
            io_wbuf_char(w, ' ');
            pt(w, &txt, c.verts[c.off[e] + 1]);
            io_wbuf_str(w, "\"/>\n");
        }
        io_wbuf_flush(w);
        fprintf(f, "</g>\n");
    }
    fprintf(f, "</svg>\n");
    for (int32_t r = 0; r < nm.nreg; r++) {
        const nof_region_info *ri = nof_mesh_region(m, nm.reg_id[r]);
        int y = (int)height + 4 + 16 * r;
        fprintf(f,
                "<rect x=\"4\" y=\"%d\" width=\"12\" height=\"12\" fill=\"%s\" "
                "stroke=\"#555555\"/>\n<text x=\"22\" y=\"%d\" font-family=\"sans-serif\" "
                "font-size=\"12\">%s%s%s%s</text>\n",
                y, material_colour(ri ? ri->material : NULL, r), y + 11, nm.reg_name[r],
                ri && ri->material[0] ? " (" : "", ri ? ri->material : "",
                ri && ri->material[0] ? ")" : "");
    }
    fprintf(f, "</svg>\n");
    free(w);
    free(txt.text);
    free(txt.off);
    io_names_free(&nm);
    io_cells_free(&c);
    return io_out_commit(&out, 1, err);
}
