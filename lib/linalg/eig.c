/* Eigenvalues of small dense matrices: LAPACK dgeev (balancing, Hessenberg QR; Anderson et
 * al., LAPACK Users' Guide, 3rd ed., 2.3.4), workspace sized once. */
#include <math.h>
#include <stdlib.h>
#include "linalg/eig.h"
#include "trike/status.h"

void trike_eigv_free(trike_eigv *e)
{
    if (!e)
        return;
    free(e->a);
    free(e->wr);
    free(e->wi);
    free(e->work);
    *e = (trike_eigv){0};
}

int trike_eigv_alloc(trike_eigv *e, int n)
{
    *e = (trike_eigv){0};
    if (n <= 0)
        return TRIKE_EINVAL;
    size_t N = (size_t)n;
    e->n = n;
    e->a = malloc(N * N * sizeof(double));
    e->wr = malloc(N * sizeof(double));
    e->wi = malloc(N * sizeof(double));
    if (!e->a || !e->wr || !e->wi) {
        trike_eigv_free(e);
        return TRIKE_ENOMEM;
    }
    double q = 0.0, dummy = 0.0;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, e->a, n, e->wr, e->wi, &dummy, 1,
                           &dummy, 1, &q, -1) != 0) {
        trike_eigv_free(e);
        return TRIKE_ELAPACK;
    }
    e->lwork = (lapack_int)q > 3 * n ? (lapack_int)q : 3 * n;
    e->work = malloc((size_t)e->lwork * sizeof(double));
    if (!e->work) {
        trike_eigv_free(e);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

int trike_eigv_run(trike_eigv *e, int k, const double *a, int lda, double complex *out)
{
    if (k < 0 || k > e->n)
        return TRIKE_EDIM;
    if (k == 0)
        return TRIKE_OK;
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) {
            double v = a[i + (size_t)j * lda];
            if (!isfinite(v))
                return TRIKE_EDOMAIN;
            e->a[i + (size_t)j * k] = v;
        }
    double dummy = 0.0;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', k, e->a, k, e->wr, e->wi,
                                         &dummy, 1, &dummy, 1, e->work, e->lwork);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ENOCONV;
    for (int i = 0; i < k; i++)
        out[i] = e->wr[i] + I * e->wi[i];
    return TRIKE_OK;
}

static int cmp_complex(const void *pa, const void *pb)
{
    double complex a = *(const double complex *)pa, b = *(const double complex *)pb;
    double ma = cabs(a), mb = cabs(b);
    if (ma != mb)
        return ma < mb ? -1 : 1;
    if (creal(a) != creal(b))
        return creal(a) < creal(b) ? -1 : 1;
    return (cimag(a) < cimag(b)) - (cimag(a) > cimag(b));
}

void trike_sort_complex(double complex *z, int k)
{
    qsort(z, (size_t)k, sizeof *z, cmp_complex);
}
