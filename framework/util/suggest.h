/* "did you mean ...?" for unknown keys and names. */
#ifndef NOF_UTIL_SUGGEST_H
#define NOF_UTIL_SUGGEST_H

/* The candidate closest to `word` by edit distance, or NULL when none is close enough
 * (distance at most 2, or a third of the word's length for long words). */
const char *nof_suggest(const char *word, const char *const *cands, int n);

#endif
