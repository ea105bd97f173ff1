/* Private: X := M^-1 B by an equilibrated LU solve with refinement and a condition estimate
 * (LAPACK dgesvx). Shared by the second-order conversion and descriptor state space. */
#ifndef TRIKE_LINALG_SOLVE_H
#define TRIKE_LINALG_SOLVE_H

#include <lapacke.h>
#include "trike/mat.h"

typedef struct trike_lsolver {
    int n, nrhs;
    double *a, *af, *r, *c, *b, *x, *ferr, *berr, *work;
    lapack_int *ipiv, *iwork;
} trike_lsolver;

/* Storage for n x n systems with nrhs right-hand sides. TRIKE_EINVAL, TRIKE_ENOMEM. */
int trike_lsolve_alloc(trike_lsolver *s, int n, int nrhs);
void trike_lsolve_free(trike_lsolver *s);

/* Solves M X = B where B is given as nb blocks (b[k], all n rows, total nrhs columns).
 * On TRIKE_OK, s->x (n x nrhs, ld n) holds X. *rcond: reciprocal condition number of the
 * equilibrated M (0 when M has an exactly zero pivot). TRIKE_ESINGULAR when rcond < rmin,
 * TRIKE_EDOMAIN on a non-finite entry, TRIKE_EDIM, TRIKE_ELAPACK. Allocates nothing. */
int trike_lsolve(trike_lsolver *s, const trike_mat *M, const trike_mat *const *b, int nb,
                 double rmin, double *rcond);

#endif
