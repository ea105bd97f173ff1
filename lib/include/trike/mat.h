/* trike/mat.h - dense column-major matrices with a leading dimension (the LAPACK layout).
 *
 * Element (i, j) of m (0-based) is m.data[i + j * m.ld]. A view shares the data of another
 * matrix and never owns it. Only trike_mat_alloc allocates; trike_mat_free(NULL-data) is a
 * no-op.
 */
#ifndef TRIKE_MAT_H
#define TRIKE_MAT_H

#include <stddef.h>

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef struct trike_mat {
    int rows;
    int cols;
    int ld;       /* leading dimension >= max(1, rows) */
    double *data; /* NULL for an empty matrix */
} trike_mat;

#define TRIKE_MAT_AT(m, i, j) ((m).data[(size_t)(i) + (size_t)(j) * (size_t)(m).ld])

/* Allocates a rows x cols zero matrix with ld = max(1, rows). Either dimension may be 0.
 * Returns TRIKE_OK, TRIKE_EINVAL (negative size) or TRIKE_ENOMEM (m is then empty). */
int trike_mat_alloc(trike_mat *m, int rows, int cols);

/* Frees the data of a matrix made by trike_mat_alloc and empties it; safe on an empty one. */
void trike_mat_free(trike_mat *m);

/* A view of rows x cols entries of m starting at (i0, j0). No bounds check beyond assert. */
trike_mat trike_mat_view(const trike_mat *m, int i0, int j0, int rows, int cols);

/* dst := src; dimensions must agree (TRIKE_EDIM otherwise). */
int trike_mat_copy(const trike_mat *src, trike_mat *dst);

/* m := 0; m := I (square or not: ones on the main diagonal). */
void trike_mat_set_zero(trike_mat *m);
void trike_mat_set_identity(trike_mat *m);

/* The largest absolute entry (0 for an empty matrix); inf or nan entries are returned as is. */
double trike_mat_max_abs(const trike_mat *m);

/* 1 when every entry is finite, 0 otherwise. */
int trike_mat_all_finite(const trike_mat *m);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
