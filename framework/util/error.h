/* The framework's one error convention: int return, 0 success, negative nof_status code;
 * the one-line message goes into a caller-provided nof_error ("FILE:LINE: what"). */
#ifndef NOF_UTIL_ERROR_H
#define NOF_UTIL_ERROR_H

#include <stdarg.h>
#include <stddef.h>

#include <noffset/abi.h>

typedef struct nof_error {
    int code;        /* negative nof_status, 0 when no error was recorded */
    char msg[1024];  /* one line, no trailing newline */
} nof_error;

/* Records the message (first error wins unless overwrite) and returns code. */
int nof_error_set(nof_error *e, int code, const char *fmt, ...) NOF_PRINTF(3, 4);
int nof_error_vset(nof_error *e, int code, const char *fmt, va_list ap);
void nof_error_clear(nof_error *e);

/* Allocation helpers that return NULL on overflow of n*size too. */
void *nof_xrealloc_array(void *p, size_t n, size_t size);
char *nof_strdup(const char *s);

#endif
