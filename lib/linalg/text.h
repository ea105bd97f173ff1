/* linalg/text.h - text from users (a spec, a key, a file name) made fit for a one-line error
 * message (docs/reliability.md: every error is one line). */
#ifndef TRIKE_LINALG_TEXT_H
#define TRIKE_LINALG_TEXT_H

#include <stddef.h>

/* s into out (cap > 0 bytes, NUL-terminated, cut at cap) with each control character written
 * as an escape: \n, \r, \t, or \xNN; returns out. */
char *trike_text_oneline(const char *s, char *out, size_t cap);

#endif
