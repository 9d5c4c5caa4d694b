/* The check report: JSON, human summary, release. */
#include <math.h>
#include <stdlib.h>

#include "check/check.h"

static const char *verdict(int32_t v) { return v > 0 ? "PASS" : (v == 0 ? "FAIL" : "not run"); }

static cJSON *num(double x)
{
    /* JSON has no NaN/inf: figures that do not exist are null */
    return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

static void add_num(cJSON *o, const char *k, double x) { cJSON_AddItemToObject(o, k, num(x)); }

static void add_verdict(cJSON *o, const char *k, int32_t v)
{
    if (v < 0)
        cJSON_AddNullToObject(o, k);
    else
        cJSON_AddBoolToObject(o, k, v);
}

static cJSON *stats_json(const nof_check_stats *s)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    add_num(o, "n", (double)s->n);
    add_num(o, "min", s->min);
    add_num(o, "p10", s->p10);
    add_num(o, "median", s->median);
    add_num(o, "p90", s->p90);
    add_num(o, "max", s->max);
    return o;
}

static cJSON *offenders_json(const nof_check_offender *o, int32_t n)
{
    cJSON *a = cJSON_CreateArray();
    for (int32_t i = 0; a && i < n; i++) {
        cJSON *e = cJSON_CreateObject();
        if (!e)
            break;
        add_num(e, "element", o[i].element);
        add_num(e, "point", o[i].point);
        cJSON *v = cJSON_CreateArray();
        nof_idx fv[3] = {o[i].a, o[i].b, o[i].c};
        for (int k = 0; v && k < 3; k++)
            if (fv[k] != NOF_NONE)
                cJSON_AddItemToArray(v, cJSON_CreateNumber(fv[k]));
        cJSON_AddItemToObject(e, "vertices", v);
        add_num(e, "depth", o[i].depth);
        cJSON_AddItemToArray(a, e);
    }
    return a;
}

cJSON *nof_check_report_json(const nof_check_report *r)
{
    cJSON *root = cJSON_CreateObject();
    if (!root)
        return NULL;
    cJSON_AddNumberToObject(root, "dimension", r->dim);
    cJSON *v = cJSON_AddObjectToObject(root, "verdict");
    add_verdict(v, "bmcdt", r->bmcdt);
    add_verdict(v, "valid", r->valid);
    add_verdict(v, "conforming", r->conforming);
    add_verdict(v, "delaunay", r->delaunay);
    add_verdict(v, "boundary_spheres", r->boundary_spheres);
    add_verdict(v, "box", r->box_ok);

    cJSON *s = cJSON_AddObjectToObject(root, "sizes");
    add_num(s, "points", (double)r->points);
    add_num(s, "used_points", (double)r->used_points);
    add_num(s, "elements", (double)r->elements);
    add_num(s, "simplices", (double)r->simplices);
    add_num(s, "cells", (double)r->cells);
    add_num(s, "cell_simplices", (double)r->cell_simplices);
    add_num(s, "boundary_facets", (double)r->boundary_facets);
    add_num(s, "hull_facets", (double)r->hull_facets);
    add_num(s, "interface_facets", (double)r->interface_facets);
    add_num(s, "explicit_facets", (double)r->explicit_facets);

    cJSON *va = cJSON_AddObjectToObject(root, "validity");
    add_num(va, "inverted_elements", (double)r->inverted);
    add_num(va, "degenerate_elements", (double)r->degenerate);
    add_num(va, "bad_cells", (double)r->bad_cells);
    add_num(va, "duplicate_points", (double)r->duplicate_points);
    add_num(va, "nonmanifold_facets", (double)r->nonmanifold_facets);
    add_num(va, "folded_facets", (double)r->folded_facets);
    add_num(va, "boundary_crossings", (double)r->boundary_crossings);
    add_num(va, "boundary_open_edges", (double)r->boundary_open_edges);
    add_num(va, "boundary_loops", (double)r->boundary_loops);
    add_num(va, "misnested_loops", (double)r->misnested_loops);
    add_num(va, "pinched_vertices", (double)r->pinched_vertices);
    add_verdict(va, "measure_exact", r->measure_exact);
    add_num(va, "measure", r->measure);
    add_num(va, "enclosed_measure", r->enclosed_measure);
    add_num(va, "geometry_measure", r->geometry_measure);
    add_num(va, "measure_tolerance", r->measure_tolerance);

    cJSON *co = cJSON_AddObjectToObject(root, "conformity");
    add_num(co, "geometry_facets", (double)r->geometry_facets);
    add_num(co, "missing_geometry_facets", (double)r->missing_geometry_facets);
    add_num(co, "missing_boundary_entities", (double)r->missing_boundary_entities);
    add_num(co, "boundary_off_geometry", (double)r->hull_off_geometry);
    add_num(co, "wrong_region_elements", (double)r->wrong_region_elements);
    add_num(co, "uncovered_seeds", (double)r->uncovered_seeds);
    add_num(co, "covered_holes", (double)r->covered_holes);

    cJSON *de = cJSON_AddObjectToObject(root, "delaunay");
    add_num(de, "violating_elements", (double)r->delaunay_elements);
    add_num(de, "violating_pairs", (double)r->delaunay_pairs);
    add_num(de, "cospherical_pairs", (double)r->cospherical_pairs);
    add_num(de, "boundary_facets_tested", (double)r->boundary_tested);
    add_num(de, "boundary_violations", (double)r->boundary_violations);
    add_num(de, "boundary_pairs", (double)r->boundary_pairs);
    add_num(de, "feature_edges", (double)r->feature_edges);
    add_num(de, "feature_violations", (double)r->feature_violations);
    add_num(de, "exact_decisions", (double)r->candidates);
    if (r->dim == 3) {
        cJSON *sl = cJSON_AddObjectToObject(de, "sliver_deviations");
        add_num(sl, "elements", (double)r->sliver_elements);
        add_num(sl, "pairs", (double)r->sliver_pairs);
        add_num(sl, "max_depth", r->sliver_max_depth);
        add_num(sl, "bound", NOF_CHECK_SLIVER_DEPTH);
        cJSON_AddBoolToObject(sl, "allowed", r->sliver_allowed != 0);
        add_num(de, "real_violating_elements", (double)(r->delaunay_elements - r->sliver_elements));
    }
    cJSON_AddItemToObject(de, "worst_elements", offenders_json(r->delaunay_off, r->n_delaunay_off));
    cJSON_AddItemToObject(de, "worst_boundary", offenders_json(r->boundary_off, r->n_boundary_off));
    cJSON_AddItemToObject(de, "worst_feature_edges",
                          offenders_json(r->feature_off, r->n_feature_off));

    cJSON *bx = cJSON_AddObjectToObject(root, "box");
    add_num(bx, "edges", (double)r->box_edges);
    add_num(bx, "negative_interior", (double)r->box_negative_interior);
    add_num(bx, "negative_halves", (double)r->box_negative_halves);
    add_num(bx, "min_coupling", r->box_min_coupling);
    cJSON_AddBoolToObject(bx, "exact_signs", r->box_exact);
    cJSON *regs = cJSON_AddArrayToObject(bx, "regions");
    for (int32_t i = 0; regs && i < r->nregions; i++) {
        const nof_check_region *g = &r->regions[i];
        cJSON *e = cJSON_CreateObject();
        if (!e)
            break;
        add_num(e, "region", g->region);
        if (g->name[0])
            cJSON_AddStringToObject(e, "name", g->name);
        if (g->material[0])
            cJSON_AddStringToObject(e, "material", g->material);
        add_num(e, "elements", (double)g->elements);
        add_num(e, "measure", g->measure);
        add_num(e, "geometry_measure", g->geometry_measure);
        add_num(e, "box_volume", g->box_volume);
        add_num(e, "relative_difference",
                g->measure != 0 ? (g->box_volume - g->measure) / g->measure : NAN);
        add_num(e, "negative", (double)g->negative_halves);
        add_num(e, "obtuse", (double)g->obtuse);
        cJSON_AddItemToArray(regs, e);
    }

    cJSON *q = cJSON_AddObjectToObject(root, "quality");
    add_num(q, r->dim == 2 ? "min_angle" : "min_dihedral", r->min_angle);
    add_num(q, r->dim == 2 ? "max_angle" : "max_dihedral", r->max_angle);
    cJSON_AddItemToObject(q, "aspect_ratio", stats_json(&r->aspect));
    add_num(q, "obtuse_elements", (double)r->obtuse);
    cJSON *an = cJSON_AddArrayToObject(q, "interface_anisotropy");
    for (int32_t i = 0; an && i < r->ninterfaces; i++) {
        const nof_check_interface *it = &r->interfaces[i];
        cJSON *e = cJSON_CreateObject();
        if (!e)
            break;
        if (it->marker != NOF_NONE)
            add_num(e, "marker", it->marker);
        else
            cJSON_AddNullToObject(e, "marker");
        if (it->name[0])
            cJSON_AddStringToObject(e, "name", it->name);
        add_num(e, "region_a", it->region_a);
        if (it->region_b != NOF_NONE)
            add_num(e, "region_b", it->region_b);
        else
            cJSON_AddNullToObject(e, "region_b");
        add_num(e, "side", it->side);
        cJSON_AddItemToObject(e, "anisotropy", stats_json(&it->aniso));
        cJSON_AddItemToArray(an, e);
    }
    return root;
}

/* the deepest few offenders of one kind, one line */
static void print_worst(FILE *f, const char *what, const nof_check_offender *o, int32_t n)
{
    if (n <= 0)
        return;
    fprintf(f, "\n             worst %s:", what);
    for (int32_t i = 0; i < n && i < 3; i++) {
        fprintf(f, "%s", i ? ";" : "");
        if (o[i].element != NOF_NONE)
            fprintf(f, " element %d", (int)o[i].element);
        if (o[i].a != NOF_NONE) {
            fprintf(f, " (%d %d", (int)o[i].a, (int)o[i].b);
            if (o[i].c != NOF_NONE)
                fprintf(f, " %d", (int)o[i].c);
            fprintf(f, ")");
        }
        fprintf(f, " holds point %d at depth %.3g", (int)o[i].point, o[i].depth);
    }
}

void nof_check_report_print(const nof_check_report *r, FILE *f)
{
    fprintf(f, "BMCDT:       %s (%dD, %lld points, %lld elements",
            verdict(r->bmcdt), (int)r->dim, (long long)r->used_points, (long long)r->elements);
    if (r->cells)
        fprintf(f, ", %lld cells split into %lld simplices", (long long)r->cells,
                (long long)r->cell_simplices);
    fprintf(f, ")\n");
    fprintf(f, "validity:    %s", verdict(r->valid));
    if (r->valid >= 0) {
        fprintf(f, "  inverted %lld, degenerate %lld, duplicate points %lld, non-manifold %lld, "
                   "folded %lld",
                (long long)r->inverted, (long long)r->degenerate, (long long)r->duplicate_points,
                (long long)r->nonmanifold_facets, (long long)r->folded_facets);
        if (r->bad_cells)
            fprintf(f, ", unsplittable cells %lld", (long long)r->bad_cells);
        fprintf(f, "\n             boundary: %lld %s, crossings %lld, open %lld, misnested %lld; "
                   "measure %.12g (%s the hull's), enclosed %.12g",
                (long long)r->boundary_loops, r->dim == 2 ? "loops" : "shells",
                (long long)r->boundary_crossings, (long long)r->boundary_open_edges,
                (long long)r->misnested_loops, r->measure,
                r->measure_exact > 0 ? "exactly" : "NOT", r->enclosed_measure);
        if (isfinite(r->geometry_measure))
            fprintf(f, ", geometry %.12g (tolerance %.3g)", r->geometry_measure,
                    r->measure_tolerance);
    }
    fprintf(f, "\nconformity:  %s", verdict(r->conforming));
    if (r->conforming >= 0)
        fprintf(f, "  geometry facets missing %lld/%lld, boundary off geometry %lld, "
                   "entities not in mesh %lld, wrong region %lld, uncovered seeds %lld, "
                   "meshed holes %lld",
                (long long)r->missing_geometry_facets, (long long)r->geometry_facets,
                (long long)r->hull_off_geometry, (long long)r->missing_boundary_entities,
                (long long)r->wrong_region_elements, (long long)r->uncovered_seeds,
                (long long)r->covered_holes);
    fprintf(f, "\ndelaunay:    %s", verdict(r->delaunay));
    if (r->delaunay >= 0) {
        fprintf(f, "  violating elements %lld (pairs %lld), cospherical pairs %lld",
                (long long)r->delaunay_elements, (long long)r->delaunay_pairs,
                (long long)r->cospherical_pairs);
        if (r->sliver_elements || r->sliver_allowed)
            fprintf(f, "; of them sliver deviations %lld (pairs %lld, deepest %.3g of the "
                       "longest edge, bound %g)%s, real violations %lld",
                    (long long)r->sliver_elements, (long long)r->sliver_pairs,
                    r->sliver_max_depth, NOF_CHECK_SLIVER_DEPTH,
                    r->sliver_allowed ? " allowed" : " not allowed",
                    (long long)(r->delaunay_elements - r->sliver_elements));
        print_worst(f, "elements", r->delaunay_off, r->n_delaunay_off);
    }
    fprintf(f, "\nboundary:    %s", verdict(r->boundary_spheres));
    if (r->boundary_spheres >= 0) {
        fprintf(f, "  %s violations %lld/%lld", r->dim == 2 ? "diametral" : "equatorial",
                (long long)r->boundary_violations, (long long)r->boundary_tested);
        if (r->dim == 3)
            fprintf(f, ", feature edges %lld/%lld", (long long)r->feature_violations,
                    (long long)r->feature_edges);
        print_worst(f, r->dim == 2 ? "edges" : "faces", r->boundary_off, r->n_boundary_off);
        print_worst(f, "feature edges", r->feature_off, r->n_feature_off);
    }
    fprintf(f, "\nbox method:  %s", verdict(r->box_ok));
    if (r->box_ok >= 0) {
        fprintf(f, "  negative couplings %lld interior, %lld boundary halves of %lld edges%s, "
                   "min %.6g",
                (long long)r->box_negative_interior, (long long)r->box_negative_halves,
                (long long)r->box_edges, r->box_exact ? "" : " (floating point)",
                r->box_min_coupling);
        for (int32_t i = 0; i < r->nregions; i++) {
            const nof_check_region *g = &r->regions[i];
            fprintf(f, "\n             region %d", (int)g->region);
            if (g->name[0])
                fprintf(f, " (%s%s%s)", g->name, g->material[0] ? ", " : "", g->material);
            fprintf(f, ": measure %.12g", g->measure);
            if (isfinite(g->geometry_measure))
                fprintf(f, " (geometry %.12g)", g->geometry_measure);
            fprintf(f, ", control volumes %.12g", g->box_volume);
        }
    }
    if (r->checks & NOF_CHECK_QUALITY) {
        fprintf(f, "\nquality:     %s %.4g .. %.4g deg; aspect l/rho min %.4g p10 %.4g median %.4g "
                   "p90 %.4g max %.4g",
                r->dim == 2 ? "angles" : "dihedral", r->min_angle, r->max_angle, r->aspect.min,
                r->aspect.p10, r->aspect.median, r->aspect.p90, r->aspect.max);
        if (r->dim == 2) {
            fprintf(f, "; obtuse %lld", (long long)r->obtuse);
            for (int32_t i = 0; i < r->nregions; i++)
                if (r->regions[i].obtuse)
                    fprintf(f, " (region %d%s%s: %lld)", (int)r->regions[i].region,
                            r->regions[i].name[0] ? " " : "",
                            r->regions[i].material[0] ? r->regions[i].material
                                                      : r->regions[i].name,
                            (long long)r->regions[i].obtuse);
        }
        for (int32_t i = 0; i < r->ninterfaces; i++) {
            const nof_check_interface *it = &r->interfaces[i];
            fprintf(f, "\n             anisotropy |e|/h at ");
            if (it->marker != NOF_NONE)
                fprintf(f, "marker %d%s%s, ", (int)it->marker, it->name[0] ? " " : "", it->name);
            if (it->region_b != NOF_NONE)
                fprintf(f, "regions %d|%d", (int)it->region_a, (int)it->region_b);
            else
                fprintf(f, "region %d|outside", (int)it->region_a);
            if (it->region_b != NOF_NONE)
                fprintf(f, ", side %d", (int)it->side);
            fprintf(f, ": median %.4g, max %.4g (%lld)", it->aniso.median, it->aniso.max,
                    (long long)it->aniso.n);
        }
    }
    fprintf(f, "\n");
}

void nof_check_report_free(nof_check_report *r)
{
    if (!r)
        return;
    free(r->regions);
    free(r->interfaces);
    free(r->delaunay_off);
    free(r->boundary_off);
    free(r->feature_off);
    free(r->flags);
    r->regions = NULL;
    r->interfaces = NULL;
    r->delaunay_off = r->boundary_off = r->feature_off = NULL;
    r->flags = NULL;
    r->nregions = r->ninterfaces = 0;
    r->n_delaunay_off = r->n_boundary_off = r->n_feature_off = 0;
}
