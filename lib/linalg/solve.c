/* X = M^-1 B with LAPACK dgesvx: row/column equilibration, LU with partial pivoting,
 * iterative refinement and a reciprocal condition estimate of the equilibrated matrix
 * (Anderson et al., LAPACK Users' Guide, 3rd ed., section 2.4.1; Higham, Accuracy and
 * Stability of Numerical Algorithms, 2nd ed., ch. 12). */
#include <math.h>
#include <stdlib.h>
#include "linalg/solve.h"
#include "trike/status.h"

void trike_lsolve_free(trike_lsolver *s)
{
    if (!s)
        return;
    free(s->a);
    free(s->af);
    free(s->r);
    free(s->c);
    free(s->b);
    free(s->x);
    free(s->ferr);
    free(s->berr);
    free(s->work);
    free(s->ipiv);
    free(s->iwork);
    *s = (trike_lsolver){0};
}

int trike_lsolve_alloc(trike_lsolver *s, int n, int nrhs)
{
    *s = (trike_lsolver){0};
    if (n <= 0 || nrhs < 0)
        return TRIKE_EINVAL;
    size_t nn = (size_t)n, nr = nrhs > 0 ? (size_t)nrhs : 1;
    s->n = n;
    s->nrhs = nrhs;
    s->a = malloc(nn * nn * sizeof(double));
    s->af = malloc(nn * nn * sizeof(double));
    s->r = malloc(nn * sizeof(double));
    s->c = malloc(nn * sizeof(double));
    s->b = malloc(nn * nr * sizeof(double));
    s->x = malloc(nn * nr * sizeof(double));
    s->ferr = malloc(nr * sizeof(double));
    s->berr = malloc(nr * sizeof(double));
    s->work = malloc(4 * nn * sizeof(double));
    s->ipiv = malloc(nn * sizeof(lapack_int));
    s->iwork = malloc(nn * sizeof(lapack_int));
    if (!s->a || !s->af || !s->r || !s->c || !s->b || !s->x || !s->ferr || !s->berr ||
        !s->work || !s->ipiv || !s->iwork) {
        trike_lsolve_free(s);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

int trike_lsolve(trike_lsolver *s, const trike_mat *M, const trike_mat *const *b, int nb,
                 double rmin, double *rcond)
{
    const int n = s->n;
    *rcond = 0.0;
    if (M->rows != n || M->cols != n)
        return TRIKE_EDIM;
    if (!trike_mat_all_finite(M))
        return TRIKE_EDOMAIN;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            s->a[i + (size_t)j * n] = TRIKE_MAT_AT(*M, i, j);
    int col = 0;
    for (int k = 0; k < nb; k++) {
        if (b[k]->rows != n || col + b[k]->cols > s->nrhs)
            return TRIKE_EDIM;
        if (!trike_mat_all_finite(b[k]))
            return TRIKE_EDOMAIN;
        for (int j = 0; j < b[k]->cols; j++, col++)
            for (int i = 0; i < n; i++)
                s->b[i + (size_t)col * n] = TRIKE_MAT_AT(*b[k], i, j);
    }
    if (col != s->nrhs)
        return TRIKE_EDIM;
    if (s->nrhs == 0)
        return TRIKE_OK;
    char equed = 'N';
    double rc = 0.0;
    lapack_int info = LAPACKE_dgesvx_work(LAPACK_COL_MAJOR, 'E', 'N', n, s->nrhs, s->a, n, s->af,
                                          n, s->ipiv, &equed, s->r, s->c, s->b, n, s->x, n, &rc,
                                          s->ferr, s->berr, s->work, s->iwork);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0 && info <= n)
        return TRIKE_ESINGULAR; /* exactly zero pivot: rcond reported as 0 */
    *rcond = rc;
    if (!(rc >= rmin))
        return TRIKE_ESINGULAR;
    return TRIKE_OK;
}
