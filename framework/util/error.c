#include "util/error.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int nof_error_vset(nof_error *e, int code, const char *fmt, va_list ap)
{
    if (!e || e->code != 0)
        return code; /* keep the first, most specific message */
    e->code = code;
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    /* one line: fold any newline a caller let slip in */
    for (char *c = e->msg; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    return code;
}

int nof_error_set(nof_error *e, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    nof_error_vset(e, code, fmt, ap);
    va_end(ap);
    return code;
}

void nof_error_clear(nof_error *e)
{
    if (e) {
        e->code = 0;
        e->msg[0] = '\0';
    }
}

void *nof_xrealloc_array(void *p, size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size)
        return NULL;
    if (n == 0 || size == 0)
        n = size = 1;
    return realloc(p, n * size);
}

char *nof_strdup(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}
