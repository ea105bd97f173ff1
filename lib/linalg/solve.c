/* X = M^-1 B by the method of LAPACK's dgesvx: row and column equilibration (dgeequ, dlaqge),
 * LU with partial pivoting (dgetrf), the reciprocal condition number of the equilibrated
 * matrix (dgecon), and iterative refinement in working precision as dgerfs does it: a column
 * is corrected while its componentwise backward error berr = max_i |r_i| / (|A| |x| + |b|)_i
 * is above eps and at most half what it was, at most 5 times (Anderson et al., LAPACK Users'
 * Guide, 3rd ed., section 2.4.1; Higham, Accuracy and Stability of Numerical Algorithms, 2nd
 * ed., ch. 12). The residuals of all columns are formed at once (dgemm), and dgerfs's forward
 * error bounds, which nothing here uses and which cost several more solves a column (dlacn2),
 * are not computed: the model builds of a --vary map spent 30 % of their time in dgerfs. */
#include <cblas.h>
#include <float.h>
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
    free(s->absa);
    free(s->r);
    free(s->c);
    free(s->b);
    free(s->x);
    free(s->res);
    free(s->absx);
    free(s->den);
    free(s->lstres);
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
    s->absa = malloc(nn * nn * sizeof(double));
    s->r = malloc(nn * sizeof(double));
    s->c = malloc(nn * sizeof(double));
    s->b = malloc(nn * nr * sizeof(double));
    s->x = malloc(nn * nr * sizeof(double));
    s->res = malloc(nn * nr * sizeof(double));
    s->absx = malloc(nn * nr * sizeof(double));
    s->den = malloc(nn * nr * sizeof(double));
    s->lstres = malloc(nr * sizeof(double));
    s->ferr = malloc(nr * sizeof(double));
    s->berr = malloc(nr * sizeof(double));
    s->work = malloc(4 * nn * sizeof(double));
    s->ipiv = malloc(nn * sizeof(lapack_int));
    s->iwork = malloc(nn * sizeof(lapack_int));
    if (!s->a || !s->af || !s->absa || !s->r || !s->c || !s->b || !s->x || !s->res || !s->absx || !s->den ||
        !s->lstres || !s->ferr || !s->berr || !s->work || !s->ipiv || !s->iwork) {
        trike_lsolve_free(s);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

/* dgerfs's iteration for s->a X = s->b (equilibrated), factored in s->af, from X = s->x: each
   column corrected while its backward error is above eps and halves (lstres < 0: done) */
static int refine(trike_lsolver *s)
{
    const int n = s->n, nr = s->nrhs;
    const size_t nn = (size_t)n, nx = nn * (size_t)nr;
    const double eps = 0.5 * DBL_EPSILON, safe1 = (double)(n + 1) * DBL_MIN, safe2 = safe1 / eps;
    for (size_t k = 0; k < nn * nn; k++)
        s->absa[k] = fabs(s->a[k]);
    for (int j = 0; j < nr; j++)
        s->lstres[j] = 3.0;
    for (int it = 0; it <= 5; it++) {
        /* res = b - A x and den = |A| |x| + |b|, for every column at once */
        for (size_t k = 0; k < nx; k++) {
            s->res[k] = s->b[k];
            s->absx[k] = fabs(s->x[k]);
            s->den[k] = fabs(s->b[k]);
        }
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, nr, n, -1.0, s->a, n, s->x, n, 1.0, s->res, n);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, nr, n, 1.0, s->absa, n, s->absx, n, 1.0, s->den, n);
        int active = 0;
        for (int j = 0; j < nr; j++) {
            if (s->lstres[j] < 0.0)
                continue;
            const double *r = s->res + (size_t)j * nn, *d = s->den + (size_t)j * nn;
            double berr = 0.0;
            for (int i = 0; i < n; i++)
                berr = fmax(berr, d[i] > safe2 ? fabs(r[i]) / d[i] : (fabs(r[i]) + safe1) / (d[i] + safe1));
            /* as dgerfs: on while berr > eps, it at least halved, and within ITMAX = 5 */
            if (berr > eps && 2.0 * berr <= s->lstres[j] && it < 5) {
                s->lstres[j] = berr;
                active++;
            } else {
                s->lstres[j] = -1.0;
            }
        }
        if (active == 0)
            break;
        if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, nr, s->af, n, s->ipiv, s->res, n) != 0)
            return TRIKE_ELAPACK;
        for (int j = 0; j < nr; j++)
            if (s->lstres[j] >= 0.0)
                for (int i = 0; i < n; i++)
                    s->x[(size_t)j * nn + i] += s->res[(size_t)j * nn + i];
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
    if (s->bounds) {
        char eq = 'N';
        double rc = 0.0;
        lapack_int info = LAPACKE_dgesvx_work(LAPACK_COL_MAJOR, 'E', 'N', n, s->nrhs, s->a, n, s->af, n, s->ipiv,
                                              &eq, s->r, s->c, s->b, n, s->x, n, &rc, s->ferr, s->berr, s->work,
                                              s->iwork);
        if (info < 0)
            return TRIKE_ELAPACK;
        if (info > 0 && info <= n)
            return TRIKE_ESINGULAR; /* exactly zero pivot: rcond reported as 0 */
        *rcond = rc;
        return rc >= rmin ? TRIKE_OK : TRIKE_ESINGULAR;
    }
    /* equilibration where it pays, by dgesvx's rule (dlaqge: scale the rows when their
       ratio rowcnd < 0.1 or the largest entry is near under- or overflow, the columns when
       colcnd < 0.1) */
    double rowcnd = 1.0, colcnd = 1.0, amax = 0.0;
    lapack_int info = LAPACKE_dgeequ_work(LAPACK_COL_MAJOR, n, n, s->a, n, s->r, s->c, &rowcnd, &colcnd, &amax);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ESINGULAR; /* a zero row or column: rcond reported as 0 */
    const double small = DBL_MIN / (0.5 * DBL_EPSILON * FLT_RADIX), large = 1.0 / small;
    const int by_rows = !(rowcnd >= 0.1 && amax >= small && amax <= large), by_cols = !(colcnd >= 0.1);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            s->a[i + (size_t)j * n] *= (by_rows ? s->r[i] : 1.0) * (by_cols ? s->c[j] : 1.0);
    const char equed = by_rows ? (by_cols ? 'B' : 'R') : (by_cols ? 'C' : 'N');
    if (equed == 'R' || equed == 'B')
        for (int j = 0; j < s->nrhs; j++)
            for (int i = 0; i < n; i++)
                s->b[i + (size_t)j * n] *= s->r[i];
    for (size_t k = 0; k < (size_t)n * n; k++)
        s->af[k] = s->a[k];
    info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, s->af, n, s->ipiv);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ESINGULAR; /* an exactly zero pivot: rcond reported as 0 */
    const double anorm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, '1', n, n, s->a, n, s->work);
    double rc = 0.0;
    if (LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, s->af, n, anorm, &rc, s->work, s->iwork) != 0)
        return TRIKE_ELAPACK;
    for (size_t k = 0; k < (size_t)n * s->nrhs; k++)
        s->x[k] = s->b[k];
    if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, s->nrhs, s->af, n, s->ipiv, s->x, n) != 0)
        return TRIKE_ELAPACK;
    const int st = refine(s);
    if (st != TRIKE_OK)
        return st;
    if (equed == 'C' || equed == 'B')
        for (int j = 0; j < s->nrhs; j++)
            for (int i = 0; i < n; i++)
                s->x[i + (size_t)j * n] *= s->c[i];
    *rcond = rc;
    if (!(rc >= rmin))
        return TRIKE_ESINGULAR;
    return TRIKE_OK;
}
