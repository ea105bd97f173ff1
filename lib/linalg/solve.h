/* Private: X := M^-1 B by an equilibrated LU solve with refinement and a condition estimate
 * (LAPACK dgesvx's method, with its refinement done for all right-hand sides at once and
 * without its forward error bounds). Shared by the second-order conversion, descriptor state
 * space and the vehicle builders. */
#ifndef TRIKE_LINALG_SOLVE_H
#define TRIKE_LINALG_SOLVE_H

#include <lapacke.h>
#include "trike/mat.h"

typedef struct trike_lsolver {
    int n, nrhs;
    double *a, *af, *absa, *r, *c, *b, *x, *res, *absx, *den, *lstres, *work;
    double *ferr, *berr; /* with bounds: dgesvx's forward and backward error bounds per column */
    int bounds;          /* set after alloc: solve by dgesvx itself, with its error bounds */
    lapack_int *ipiv, *iwork;
} trike_lsolver;

/* Storage for n x n systems with nrhs right-hand sides. TRIKE_EINVAL, TRIKE_ENOMEM. */
int trike_lsolve_alloc(trike_lsolver *s, int n, int nrhs);
void trike_lsolve_free(trike_lsolver *s);

/* Solves M X = B where B is given as nb blocks (b[k], all n rows, total nrhs columns).
 * On TRIKE_OK, s->x (n x nrhs, ld n) holds X. *rcond: reciprocal condition number of the
 * equilibrated M (0 when M has an exactly zero pivot). With s->bounds set, by dgesvx itself,
 * s->ferr and s->berr its error bounds per column (the steady states of trike limits). TRIKE_ESINGULAR when rcond < rmin,
 * TRIKE_EDOMAIN on a non-finite entry, TRIKE_EDIM, TRIKE_ELAPACK. Allocates nothing. */
int trike_lsolve(trike_lsolver *s, const trike_mat *M, const trike_mat *const *b, int nb,
                 double rmin, double *rcond);

#endif
