/* trike/ss.h - continuous-time state-space systems
 *
 *     E x' = A x + B w,    y = C x + D w
 *
 * with n states, m inputs and p outputs; E is optional (identity when absent) and, when
 * present, must be non-singular. States, inputs and outputs carry names.
 */
#ifndef TRIKE_SS_H
#define TRIKE_SS_H

#include "trike/mat.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* An owned list of names; name[i] are NUL-terminated strings owned by the list. */
typedef struct trike_names {
    int count;
    char **name;
} trike_names;

/* Allocates count names "<prefix><i>" (i 1-based), e.g. x1, x2, ...; TRIKE_ENOMEM. */
int trike_names_alloc(trike_names *names, int count, const char *prefix);
/* Replaces name i (0-based) with a copy of s; TRIKE_EINVAL for a bad index, TRIKE_ENOMEM. */
int trike_names_set(trike_names *names, int i, const char *s);
/* Index of s in names, or -1. */
int trike_names_find(const trike_names *names, const char *s);
/* dst := copy of src (dst must be empty); TRIKE_ENOMEM. */
int trike_names_copy(const trike_names *src, trike_names *dst);
void trike_names_free(trike_names *names);

typedef struct trike_ss {
    int n, m, p;
    trike_mat A; /* n x n */
    trike_mat B; /* n x m */
    trike_mat C; /* p x n */
    trike_mat D; /* p x m */
    trike_mat E; /* n x n, or empty (data == NULL) for the identity */
    trike_names states, inputs, outputs;
} trike_ss;

/* Allocates a zero system with default names x1.., w1.., y1..; with descriptor != 0 the E
 * matrix is allocated too (set to the identity). TRIKE_OK, TRIKE_EINVAL, TRIKE_ENOMEM (the
 * system is then empty and needs no free). */
int trike_ss_alloc(trike_ss *sys, int n, int m, int p, int descriptor);
void trike_ss_free(trike_ss *sys);

/* The single channel input -> output of sys (n states, no descriptor) into siso, an n x 1 x 1
 * system from trike_ss_alloc: A, the input's column of B, the output's row of C, and their D
 * entry (names are not copied). TRIKE_EDIM (siso's size), TRIKE_EINVAL (no such channel),
 * TRIKE_ENOTSUP (sys has a descriptor E). Allocates nothing. */
int trike_ss_channel(const trike_ss *sys, int input, int output, trike_ss *siso);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
