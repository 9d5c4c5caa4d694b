/* noffset plugin ABI: versions, index type, error codes.
 *
 * The ABI version is packed as (major << 16) | minor.  A host accepts a plugin whose
 * major equals its own and whose minor is lower or equal: blocks are only ever appended
 * to the host table and the descriptor, never changed, so an older plugin sees a prefix
 * of what it knows.  Every public struct opens with {abi_version, struct_size} or
 * {struct_size}; those leading fields are frozen forever.
 */
#ifndef NOFFSET_ABI_H
#define NOFFSET_ABI_H

#include <stddef.h>
#include <stdint.h>

#define NOF_ABI_MAJOR 1
#define NOF_ABI_MINOR 0
#define NOF_ABI_VERSION ((uint32_t)((NOF_ABI_MAJOR << 16) | NOF_ABI_MINOR))
#define NOF_ABI_MAJOR_OF(v) ((unsigned)((v) >> 16))
#define NOF_ABI_MINOR_OF(v) ((unsigned)((v) & 0xffffu))

/* One index type for points, entities and elements; 0-based; NOF_NONE means "none". */
typedef int32_t nof_idx;
#define NOF_NONE ((nof_idx)-1)

/* Error convention: functions return int, 0 is success, a negative code is failure. */
enum nof_status {
    NOF_OK = 0,
    NOF_ENOMEM = -1,   /* allocation failed */
    NOF_EINVAL = -2,   /* bad argument or parameter */
    NOF_EIO = -3,      /* file could not be read or written */
    NOF_EPARSE = -4,   /* malformed input file */
    NOF_EGEOM = -5,    /* geometry is invalid (crossing segments, not closed, NaN...) */
    NOF_EABI = -6,     /* plugin ABI mismatch or missing entry symbol */
    NOF_EALGO = -7,    /* an algorithm could not complete (budget exhausted, ...) */
    NOF_ECHECK = -8,   /* the output failed the requested verification */
    NOF_EUNSUP = -9    /* unsupported dimension, format or feature */
};

#if defined(__GNUC__)
#define NOF_EXPORT __attribute__((visibility("default")))
#define NOF_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define NOF_EXPORT
#define NOF_PRINTF(f, a)
#endif

#endif
