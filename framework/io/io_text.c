/* Line-oriented input, atomic output and path helpers of framework/io. */
#include "io/io_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

/* Large regular files are mapped instead of read: the kernel maps its cached pages, no
 * copy and no fresh zeroed memory (for a 47 MB .node that was a tenth of the whole run).
 * The mapping is private and writable, so io_next_line can still terminate lines (a
 * written page becomes a private copy); one more page past the end keeps the text
 * NUL-terminated even when the size is a multiple of the page size.  (A file truncated by
 * someone else while it is being read faults, as with any mapped file.) */
#define IO_MAP_MIN ((size_t)1 << 20)

static char *map_file(int fd, size_t len, size_t *map_len)
{
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    size_t n = (len / page + 1) * page;
    char *base = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED)
        return NULL;
    /* read-only while populating, or every page would be copied right away */
    if (mmap(base, len, PROT_READ, MAP_PRIVATE | MAP_FIXED | MAP_POPULATE, fd, 0) == MAP_FAILED ||
        mprotect(base, len, PROT_READ | PROT_WRITE) != 0) {
        munmap(base, n);
        return NULL;
    }
    *map_len = n;
    return base;
}

int io_lines_open(io_lines *L, const char *path, nof_error *err)
{
    memset(L, 0, sizeof *L);
    L->path = path;
    FILE *f = fopen(path, "rb");
    if (!f)
        return nof_error_set(err, NOF_EIO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    char *buf = NULL;
    size_t n = 0;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && (uint64_t)st.st_size >= IO_MAP_MIN &&
        (uint64_t)st.st_size < SIZE_MAX / 2) {
        n = (size_t)st.st_size;
        buf = map_file(fileno(f), n, &L->map_len);
    }
    if (buf) {
        fclose(f);
    } else {
        size_t cap = 1 << 16;
        n = 0;
        buf = malloc(cap);
        while (buf) {
            size_t r = fread(buf + n, 1, cap - n - 1, f);
            n += r;
            if (n + 1 < cap)
                break;
            char *b = realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
        int bad = ferror(f);
        fclose(f);
        if (!buf)
            return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
        if (bad) {
            free(buf);
            return nof_error_set(err, NOF_EIO, "%s: read error", path);
        }
        buf[n] = '\0';
    }
    if (memchr(buf, '\0', n))
        n = strlen(buf); /* a binary file: parse up to the first NUL, then fail there */
    L->buf = buf;
    L->len = n;
    return 0;
}

void io_lines_close(io_lines *L)
{
    if (L->map_len)
        munmap(L->buf, L->map_len);
    else
        free(L->buf);
    L->buf = NULL;
    L->map_len = 0;
}

int io_next_line(io_lines *L)
{
    while (L->pos < L->len) {
        char *s = L->buf + L->pos;
        char *e = memchr(s, '\n', L->len - L->pos);
        size_t n = e ? (size_t)(e - s) : L->len - L->pos;
        L->pos += n + (e ? 1 : 0);
        s[n] = '\0';
        L->lineno++;
        if (!L->keep_hash) {
            char *h = strchr(s, '#');
            if (h)
                *h = '\0';
        }
        for (char *c = s; *c; c++)
            if (*c == '\r')
                *c = ' ';
        char *c = s;
        while (*c == ' ' || *c == '\t')
            c++;
        if (*c) {
            L->line = s;
            L->cur = c;
            return 1;
        }
    }
    L->line = L->cur = NULL;
    return 0;
}

int io_fail(io_lines *L, nof_error *err, int code, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return nof_error_set(err, code, "%s:%d: %s", L->path, L->lineno, msg);
}

int io_need_line(io_lines *L, const char *what, nof_error *err)
{
    if (io_next_line(L))
        return 0;
    return io_fail(L, err, NOF_EPARSE, "unexpected end of file, expected %s", what);
}

static void skip_space(io_lines *L)
{
    while (*L->cur == ' ' || *L->cur == '\t' || *L->cur == ',')
        L->cur++;
}

int io_has_token(io_lines *L)
{
    if (!L->cur)
        return 0;
    skip_space(L);
    return *L->cur != '\0';
}

/* The current token, for messages (copied, truncated). */
static const char *token_text(io_lines *L, char *buf, size_t size)
{
    size_t n = 0;
    const char *c = L->cur;
    while (c[n] && c[n] != ' ' && c[n] != '\t' && n + 1 < size)
        n++;
    memcpy(buf, c, n);
    buf[n] = '\0';
    return buf;
}

int io_int(io_lines *L, long *v, const char *what, nof_error *err)
{
    if (!io_has_token(L))
        return io_fail(L, err, NOF_EPARSE, "missing %s", what);
    char *end;
    errno = 0;
    long x = strtol(L->cur, &end, 10);
    if (end == L->cur || (*end && *end != ' ' && *end != '\t' && *end != ',') || errno ||
        x < INT32_MIN || x > INT32_MAX) {
        char t[40];
        return io_fail(L, err, NOF_EPARSE, "expected an integer %s, got '%s'", what,
                       token_text(L, t, sizeof t));
    }
    L->cur = end;
    *v = x;
    return 0;
}

int io_real(io_lines *L, double *v, const char *what, nof_error *err)
{
    if (!io_has_token(L))
        return io_fail(L, err, NOF_EPARSE, "missing %s", what);
    char *end;
    double x = io_strtod(L->cur, &end);
    char t[40];
    if (end == L->cur || (*end && *end != ' ' && *end != '\t' && *end != ','))
        return io_fail(L, err, NOF_EPARSE, "expected a number %s, got '%s'", what,
                       token_text(L, t, sizeof t));
    if (!isfinite(x))
        return io_fail(L, err, NOF_EGEOM, "%s is not finite ('%s')", what,
                       token_text(L, t, sizeof t));
    L->cur = end;
    *v = x;
    return 0;
}

int io_end_of_line(io_lines *L, nof_error *err)
{
    if (!io_has_token(L))
        return 0;
    char t[40];
    return io_fail(L, err, NOF_EPARSE, "unexpected '%s' at end of line",
                   token_text(L, t, sizeof t));
}

/* ---- atomic output ---- */

int io_out_open(io_out *o, const char *path, nof_error *err)
{
    memset(o, 0, sizeof *o);
    size_t n = strlen(path);
    o->path = nof_strdup(path);
    o->tmp = malloc(n + 16);
    if (!o->path || !o->tmp) {
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return nof_error_set(err, NOF_ENOMEM, "%s: out of memory", path);
    }
    /* same directory as the target, so rename() is atomic */
    const char *slash = strrchr(path, '/');
    size_t dir = slash ? (size_t)(slash - path) + 1 : 0;
    memcpy(o->tmp, path, dir);
    snprintf(o->tmp + dir, n + 16 - dir, ".%s.XXXXXX", path + dir);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return nof_error_set(err, NOF_EIO, "%s: cannot create: %s", path, strerror(e));
    }
    fchmod(fd, 0644);
    o->f = fdopen(fd, "w");
    if (!o->f) {
        close(fd);
        unlink(o->tmp);
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return nof_error_set(err, NOF_EIO, "%s: cannot create", path);
    }
    return 0;
}

void io_out_abort(io_out *o, int n)
{
    for (int i = 0; i < n; i++) {
        if (o[i].f)
            fclose(o[i].f);
        if (o[i].tmp)
            unlink(o[i].tmp);
        free(o[i].tmp);
        free(o[i].path);
        memset(&o[i], 0, sizeof o[i]);
    }
}

int io_out_commit(io_out *o, int n, nof_error *err)
{
    int rc = 0;
    for (int i = 0; i < n; i++) {
        int bad = ferror(o[i].f);
        if (fclose(o[i].f) != 0 || bad)
            rc = rc ? rc : nof_error_set(err, NOF_EIO, "%s: write error", o[i].path);
        o[i].f = NULL;
    }
    for (int i = 0; i < n && rc == 0; i++)
        if (rename(o[i].tmp, o[i].path) != 0) {
            rc = nof_error_set(err, NOF_EIO, "%s: cannot rename: %s", o[i].path, strerror(errno));
            for (int k = 0; k < i; k++) /* no partial set of files */
                unlink(o[k].path);
        } else {
            free(o[i].tmp);
            o[i].tmp = NULL;
        }
    io_out_abort(o, n);
    return rc;
}

/* ---- paths ---- */

const char *io_extension(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    if (!dot || (slash && dot < slash) || dot == (slash ? slash + 1 : path))
        return "";
    return dot;
}

char *io_sibling(const char *path, const char *ext)
{
    size_t base = strlen(path) - strlen(io_extension(path));
    char *s = malloc(base + strlen(ext) + 1);
    if (!s)
        return NULL;
    memcpy(s, path, base);
    strcpy(s + base, ext);
    return s;
}

int io_file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}
