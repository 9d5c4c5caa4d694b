/* Insertion order of the 3D Delaunay kernel: biased randomised insertion order (BRIO,
 * Amenta-Choi-Rote) whose rounds are sorted along a Hilbert curve, so that consecutive
 * points are close (short walks, cache-friendly) while the randomness bounds the
 * expected work.  Deterministic: a fixed-seed generator does the shuffling. */
#include <stdlib.h>
#include <string.h>

#include "delaunay3d/delaunay3d_impl.h"
#include "util/parallel.h"

#define HILBERT_BITS 16 /* per axis: 48-bit keys, 65536 cells an axis (ample for ordering) */

typedef struct keyed {
    uint64_t key;
    nof_idx id;
} keyed;

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Spreads the 16 low bits of x to every third bit (bit b to bit 3b). */
static uint64_t spread3(uint64_t x)
{
    x &= 0xffffu;
    x = (x | (x << 16)) & 0x0000ff0000ffull;
    x = (x | (x << 8)) & 0x00f00f00f00full;
    x = (x | (x << 4)) & 0x0c30c30c30c3ull;
    x = (x | (x << 2)) & 0x249249249249ull;
    return x;
}

/* Hilbert index of the integer point x[3] (Skilling's transpose method: undo the
 * excess work of a Gray-code walk axis by axis, then interleave the bits).  Branch-free:
 * the bit tests are unpredictable, and this runs once per point. */
static uint64_t hilbert_key(uint32_t x[3])
{
    const uint32_t top = 1u << (HILBERT_BITS - 1);
    for (uint32_t q = top; q > 1; q >>= 1) {
        uint32_t low = q - 1;
        for (int i = 0; i < 3; i++) {
            /* bit q of x[i] set: invert the low bits of x[0]; else exchange them */
            uint32_t set = 0u - ((x[i] & q) != 0);
            uint32_t t = (x[0] ^ x[i]) & low & ~set;
            x[0] ^= (low & set) | t;
            x[i] ^= t;
        }
    }
    x[1] ^= x[0];
    x[2] ^= x[1];
    uint32_t t = 0;
    for (uint32_t q = top; q > 1; q >>= 1)
        t ^= (q - 1) & (0u - ((x[2] & q) != 0));
    for (int i = 0; i < 3; i++)
        x[i] ^= t;
    return (spread3(x[0]) << 2) | (spread3(x[1]) << 1) | spread3(x[2]);
}

/* LSD radix sort of keyed records by key (ties keep their order: stable); tmp holds n. */
static void radix_sort(keyed *a, keyed *tmp, size_t n)
{
    if (n < 2)
        return;
    size_t count[2048];
    keyed *src = a, *dst = tmp;
    for (int shift = 0; shift < 3 * HILBERT_BITS; shift += 11) {
        memset(count, 0, sizeof count);
        for (size_t i = 0; i < n; i++)
            count[(src[i].key >> shift) & 2047u]++;
        size_t sum = 0;
        for (int b = 0; b < 2048; b++) {
            size_t c = count[b];
            count[b] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; i++)
            dst[count[(src[i].key >> shift) & 2047u]++] = src[i];
        keyed *s = src;
        src = dst;
        dst = s;
    }
    if (src != a)
        memcpy(a, src, n * sizeof *a);
}

/* Hilbert keys of the points order[i0 .. i1-1], in one of two halves. */
typedef struct key_job {
    const double *xyz;
    const nof_idx *order;
    keyed *rec;
    size_t i0, i1;
    const double *lo;
    double scale;
} key_job;

static void *make_keys(void *arg)
{
    const key_job *j = arg;
    for (size_t i = j->i0; i < j->i1; i++) {
        /* the points come in random order: fetch ahead, the key's work hides the misses */
        if (i + 16 < j->i1) {
            const double *ahead = j->xyz + 3 * (size_t)j->order[i + 16];
            __builtin_prefetch(ahead);
            __builtin_prefetch(ahead + 2);
        }
        nof_idx id = j->order[i];
        uint32_t q[3];
        for (int k = 0; k < 3; k++) {
            double v = (j->xyz[3 * (size_t)id + k] - j->lo[k]) * j->scale;
            q[k] = v <= 0 ? 0u : (uint32_t)v;
        }
        j->rec[i].key = hilbert_key(q);
        j->rec[i].id = id;
    }
    return NULL;
}

int dt3_brio_order(const double *xyz, nof_idx n, nof_idx *order)
{
    if (n <= 0)
        return 0;
    double lo[3], hi[3];
    for (int k = 0; k < 3; k++)
        lo[k] = hi[k] = xyz[k];
    for (nof_idx i = 1; i < n; i++)
        for (int k = 0; k < 3; k++) {
            double v = xyz[3 * (size_t)i + k];
            if (v < lo[k])
                lo[k] = v;
            if (v > hi[k])
                hi[k] = v;
        }
    double ext = 0;
    for (int k = 0; k < 3; k++)
        if (hi[k] - lo[k] > ext)
            ext = hi[k] - lo[k];
    double scale = ext > 0 ? ((double)(1u << HILBERT_BITS) - 1) / ext : 0;

    /* shuffle (Fisher-Yates, fixed seed) */
    for (nof_idx i = 0; i < n; i++)
        order[i] = i;
    uint64_t seed = 0x6e6f6666736574ull;
    for (nof_idx i = n - 1; i > 0; i--) {
        nof_idx j = (nof_idx)(splitmix64(&seed) % (uint64_t)(i + 1));
        nof_idx t = order[i];
        order[i] = order[j];
        order[j] = t;
    }

    /* every point's key at once (each belongs to one round), in two halves */
    size_t total = (size_t)n, big = total > 128 ? total - total / 2 : total; /* largest round */
    keyed *rec = malloc(total * sizeof *rec), *tmp = malloc(big * sizeof *tmp);
    if (!rec || !tmp) {
        free(rec);
        free(tmp);
        return NOF_ENOMEM;
    }
    key_job half[2] = {{xyz, order, rec, 0, total / 2, lo, scale},
                       {xyz, order, rec, total / 2, total, lo, scale}};
    if (total >= DT3_PARALLEL_MIN)
        nof_run_pair(make_keys, &half[0], &half[1]);
    else {
        half[0].i1 = total;
        make_keys(&half[0]);
    }
    /* rounds [0, r0), [r0, 2 r0), ... doubling, the last one the second half */
    size_t end = total;
    while (end > 0) {
        size_t start = end > 128 ? end / 2 : 0;
        size_t m = end - start;
        radix_sort(rec + start, tmp, m);
        for (size_t i = 0; i < m; i++)
            order[start + i] = rec[start + i].id;
        end = start;
    }
    free(rec);
    free(tmp);
    return 0;
}
