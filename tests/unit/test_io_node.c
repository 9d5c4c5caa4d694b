/* Unit tests of the .node vertex reader on large files (framework/io/io_poly.c): the file
 * is mapped, plain lines are parsed straight from it in two halves, anything else goes
 * line by line through the general code.  Every layout must give the general code's
 * coordinates (bit for bit) and every malformed line its message with file and line,
 * wherever in the file it is. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "io/io.h"
#include "io/io_internal.h"
#include "mesh/mesh.h"

#define NPTS 120000 /* above IO_PARALLEL_MIN, and over 1 MiB of text: the mapped path */

static char path[64];
/* valgrind runs set NOF_TEST_QUICK: the first and a middle position only */
static size_t positions(size_t n) { return getenv("NOF_TEST_QUICK") ? (n < 2 ? n : 2) : n; }
static double pts[2 * NPTS];

static int setup(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/nof_test_io_node_%d.node", (int)getpid());
    uint64_t r = 0x9e3779b97f4a7c15u;
    for (int i = 0; i < 2 * NPTS; i++) {
        r = r * 6364136223846793005u + 1442695040888963407u;
        pts[i] = (double)(r >> 11) / 9007199254740992.0 * 2000.0 - 1000.0;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(path);
    return 0;
}

/* How vertex lines are written: the variants a writer or a person might produce. */
typedef struct layout {
    int base;           /* first id, 0 or 1 */
    const char *sep;    /* between tokens */
    const char *eol;    /* line end */
    int attrs, marker;  /* extra columns */
    int blank_at;       /* a blank and a comment line before this vertex (-1: none) */
    int no_final_eol;   /* the last line has no newline */
    int pad_to_page;    /* a trailing comment makes the size a multiple of the page size */
    int odd_at;         /* this vertex's x as hex float, its y with 25 digits (-1: none) */
} layout;

/* Writes the file; line[i] gets the line number of vertex i. */
static void write_node(const layout *ly, int *line, const char *bad_line, int bad_at)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# points\n%d 2 %d %d\n", NPTS, ly->attrs, ly->marker);
    int ln = 3;
    for (int i = 0; i < NPTS; i++) {
        if (i == ly->blank_at) {
            fprintf(f, "%s# a comment between the vertices%s  \t%s", ly->eol, ly->eol, ly->eol);
            ln += 3;
        }
        if (line)
            line[i] = ln;
        ln++;
        if (i == bad_at) {
            fprintf(f, "%s%s", bad_line, ly->eol);
            continue;
        }
        if (i == ly->odd_at)
            fprintf(f, "%d%s%a%s%.24e", i + ly->base, ly->sep, pts[2 * i], ly->sep, pts[2 * i + 1]);
        else
            fprintf(f, "%d%s%.17g%s%.17g", i + ly->base, ly->sep, pts[2 * i], ly->sep,
                    pts[2 * i + 1]);
        for (int a = 0; a < ly->attrs; a++)
            fprintf(f, "%s%g", ly->sep, 0.5 * a);
        if (ly->marker)
            fprintf(f, "%s%d", ly->sep, i % 3);
        if (i + 1 < NPTS || !ly->no_final_eol)
            fputs(ly->eol, f);
    }
    if (ly->pad_to_page) {
        long size = ftell(f), page = sysconf(_SC_PAGESIZE);
        long pad = (page - (size + 3) % page) % page; /* "#" + pad + "\n" + ... */
        fputc('#', f);
        for (long k = 0; k < pad + 1; k++)
            fputc('-', f);
        fputc('\n', f);
        assert_int_equal(ftell(f) % page, 0);
    }
    assert_int_equal(fclose(f), 0);
}

static void check_layout(const layout *ly)
{
    write_node(ly, NULL, NULL, -1);
    nof_mesh *m = NULL;
    nof_error err = {0};
    int rc = nof_read_geometry(path, &m, NULL, &err);
    if (rc)
        fail_msg("%s", err.msg);
    assert_int_equal(m->np, NPTS);
    for (int i = 0; i < NPTS; i++) {
        double want[2] = {pts[2 * i], pts[2 * i + 1]};
        if (i == ly->odd_at) { /* %.24e rounds: what strtod makes of the text */
            char t[64];
            snprintf(t, sizeof t, "%.24e", pts[2 * i + 1]);
            want[1] = strtod(t, NULL);
        }
        if (memcmp(m->xyz + 2 * i, want, sizeof want) != 0)
            fail_msg("vertex %d: (%.17g, %.17g), want (%.17g, %.17g)", i, m->xyz[2 * i],
                     m->xyz[2 * i + 1], want[0], want[1]);
        assert_int_equal(m->pflags[i], NOF_PF_INPUT);
        assert_int_equal(m->layer[i], NOF_LAYER_NONE);
        assert_int_equal(m->parent[i], NOF_NONE);
    }
    nof_mesh_free(m);
}

static void test_layouts(void **state)
{
    (void)state;
    const layout plain = {1, " ", "\n", 0, 0, -1, 0, 0, -1};
    layout ly = plain;
    check_layout(&ly);
    ly.base = 0;
    check_layout(&ly);
    ly = plain;
    ly.sep = "\t, ";
    ly.eol = "  # trailing comment\r\n";
    ly.attrs = 2;
    ly.marker = 1;
    check_layout(&ly);
    int where[] = {1, NPTS / 2, 7, NPTS / 2 - 1, NPTS / 2 + 1, NPTS - 1};
    for (size_t k = 0; k < positions(sizeof where / sizeof *where); k++) {
        ly = plain;
        ly.blank_at = where[k];
        check_layout(&ly);
        ly = plain;
        ly.odd_at = where[k];
        check_layout(&ly);
    }
    ly = plain;
    ly.no_final_eol = 1;
    check_layout(&ly);
    ly = plain;
    ly.pad_to_page = 1;
    check_layout(&ly);
    ly.eol = "\r\n";
    ly.pad_to_page = 0;
    ly.no_final_eol = 1;
    check_layout(&ly);
}

/* A malformed vertex line anywhere gives the general code's message for its line. */
static void test_bad_lines(void **state)
{
    (void)state;
    static int line[NPTS];
    const layout plain = {1, " ", "\n", 0, 0, -1, 0, 0, -1};
    int where[] = {1, NPTS / 2, NPTS / 2 - 1, NPTS / 2 + 3, NPTS - 1};
    for (size_t k = 0; k < positions(sizeof where / sizeof *where); k++) {
        int i = where[k], id = i + 1;
        char bad[6][96], want[6][160];
        snprintf(bad[0], sizeof bad[0], "%d 0.25 1.5x", id);
        snprintf(want[0], sizeof want[0], "expected a number coordinate y of vertex %d, got '1.5x'", id);
        snprintf(bad[1], sizeof bad[1], "%d 0.25 inf", id);
        snprintf(want[1], sizeof want[1], "coordinate y of vertex %d is not finite ('inf')", id);
        snprintf(bad[2], sizeof bad[2], "%d 0.25", id);
        snprintf(want[2], sizeof want[2], "missing coordinate y of vertex %d", id);
        snprintf(bad[3], sizeof bad[3], "%d 0.25 0.5", id + 1);
        snprintf(want[3], sizeof want[3], "vertex id %d, expected %d", id + 1, id);
        snprintf(bad[4], sizeof bad[4], "%d 0.25 0.5 7", id);
        snprintf(want[4], sizeof want[4], "unexpected '7' at end of line");
        snprintf(bad[5], sizeof bad[5], "%d 0x1p-2 nan", id);
        snprintf(want[5], sizeof want[5], "coordinate y of vertex %d is not finite ('nan')", id);
        for (int b = 0; b < 6; b++) {
            write_node(&plain, line, bad[b], i);
            nof_mesh *m = NULL;
            nof_error err = {0};
            assert_int_not_equal(nof_read_geometry(path, &m, NULL, &err), 0);
            assert_null(m);
            char full[400];
            snprintf(full, sizeof full, "%s:%d: %s", path, line[i], want[b]);
            assert_string_equal(err.msg, full);
        }
    }
    /* fewer lines than the header says: the last vertex line is empty */
    write_node(&plain, line, "", NPTS - 1);
    nof_mesh *m = NULL;
    nof_error err = {0};
    assert_int_equal(nof_read_geometry(path, &m, NULL, &err), NOF_EPARSE);
    assert_non_null(strstr(err.msg, "unexpected end of file, expected a vertex line"));
}

/* Duplicates: the first in file order is named, in either half or across them. */
static void test_duplicates(void **state)
{
    (void)state;
    static int line[NPTS];
    const layout plain = {1, " ", "\n", 0, 0, -1, 0, 0, -1};
    int pairs[][2] = {{5, 100}, {NPTS / 2 + 5, NPTS - 2}, {3, NPTS - 1}, {NPTS / 2 - 1, NPTS / 2}};
    for (size_t k = 0; k < positions(sizeof pairs / sizeof *pairs); k++) {
        int a = pairs[k][0], b = pairs[k][1];
        double keep[2] = {pts[2 * b], pts[2 * b + 1]};
        pts[2 * b] = pts[2 * a];
        pts[2 * b + 1] = pts[2 * a + 1];
        /* a later duplicate pair that must not be the one named */
        double keep2[2] = {pts[2 * (NPTS - 3)], pts[2 * (NPTS - 3) + 1]};
        if (b < NPTS - 4) {
            pts[2 * (NPTS - 3)] = pts[2 * (NPTS - 4)];
            pts[2 * (NPTS - 3) + 1] = pts[2 * (NPTS - 4) + 1];
        }
        write_node(&plain, line, NULL, -1);
        nof_mesh *m = NULL;
        nof_error err = {0};
        assert_int_equal(nof_read_geometry(path, &m, NULL, &err), NOF_EGEOM);
        char full[400];
        snprintf(full, sizeof full, "%s:%d: vertex %d duplicates vertex %d", path, line[b], b + 1,
                 a + 1);
        assert_string_equal(err.msg, full);
        pts[2 * b] = keep[0];
        pts[2 * b + 1] = keep[1];
        pts[2 * (NPTS - 3)] = keep2[0];
        pts[2 * (NPTS - 3) + 1] = keep2[1];
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layouts),
        cmocka_unit_test(test_bad_lines),
        cmocka_unit_test(test_duplicates),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
