/* Private: eigenvalues only of small dense real matrices (LAPACK dgeev, which balances). */
#ifndef TRIKE_LINALG_EIG_H
#define TRIKE_LINALG_EIG_H

#include <complex.h>
#include <lapacke.h>

typedef struct trike_eigv {
    int n;
    lapack_int lwork;
    double *a, *wr, *wi, *work;
} trike_eigv;

/* Storage for matrices of order up to n. TRIKE_EINVAL, TRIKE_ENOMEM, TRIKE_ELAPACK. */
int trike_eigv_alloc(trike_eigv *e, int n);
void trike_eigv_free(trike_eigv *e);
/* Eigenvalues of the k x k matrix a (leading dimension lda; not modified), k <= n, into
 * out[0..k-1] (pairs as +im, -im). TRIKE_ENOCONV, TRIKE_EDOMAIN (non-finite entry). */
int trike_eigv_run(trike_eigv *e, int k, const double *a, int lda, double complex *out);
/* Sorts z[0..k-1] by modulus, then real part, then imaginary part descending. */
void trike_sort_complex(double complex *z, int k);

#endif
