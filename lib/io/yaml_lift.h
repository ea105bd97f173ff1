/* Private: large numeric matrices read straight from the text, before libfyaml sees it.
 *
 * libfyaml keeps a node, a token and an atom for every scalar: about 340 bytes a number, so a
 * 1000-state model (10^6 entries, 12 MB of text) took 350 MB. A matrix of numbers at least
 * TRIKE_YAML_LIFT_MIN bytes long is parsed here into doubles (8 bytes a number, each converted
 * once) and its bytes are replaced, in a copy of the text that libfyaml parses instead, by a
 * double-quoted string of the same length and line breaks (a block matrix: from its first
 * row's start, after the first "- "), so that every other node keeps its line and column. The
 * reader recognises the string by its position. */
#ifndef TRIKE_IO_YAML_LIFT_H
#define TRIKE_IO_YAML_LIFT_H

#include <stddef.h>

#ifndef TRIKE_YAML_LIFT_MIN /* a build may set it: -DTRIKE_YAML_LIFT_MIN=... (a huge value: the node reader alone) */
#ifdef TRIKE_FUZZ_BUILD
#define TRIKE_YAML_LIFT_MIN 8 /* nearly every matrix, so that the fuzzers reach the scanner */
#else
#define TRIKE_YAML_LIFT_MIN 1024
#endif
#endif

typedef struct trike_yaml_lift {
    size_t at, end; /* the placeholder's bytes [at, end): from the '[' to past the last ']'; a
                       block matrix's from its first row's start to past its last token */
    int block;      /* a block sequence of rows (the node is a one-item sequence of the string) */
    size_t first;   /* the first number (where a message about the matrix points) */
    int rows, cols;
    double *v; /* rows x cols, row-major */
} trike_yaml_lift;

/* Finds the liftable matrices of text: a flow sequence that is the value of a plain key at a
 * line's start or in a flow mapping ("A: [[", "{0: [[", "K:" then "[[" on the next line), or a
 * block sequence of rows below such a key ("A:" then "- [1, 2]" lines, or "- - 1" and "  - 2"
 * lines), made of one or more rows, each of the same number (>= 1) of finite numbers that
 * strtod reads whole, with blanks, line breaks and comments between; none at all in a text
 * with a block scalar (| or >), whose lines the scanner does not follow. Anything else (a
 * quoted number, an anchor, a ragged row) is left to libfyaml, whose errors name it. *mod is a copy of text with the
 * matrices replaced, or NULL when there are none (then *n = 0). TRIKE_OK, TRIKE_ENOMEM. */
int trike_yaml_lift_scan(const char *text, size_t len, char **mod, trike_yaml_lift **lifts, size_t *n);
void trike_yaml_lift_free(trike_yaml_lift *lifts, size_t n);

#endif
