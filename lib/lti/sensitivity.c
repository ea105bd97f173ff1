/* First-order eigenvalue sensitivities (trike/modal.h; theory.md 3.6).
 *
 * For a simple eigenvalue lambda of A with right and left eigenvectors x and y
 * (A x = lambda x, y^H A = lambda y^H), a perturbation A + t dA moves it by
 *     d lambda / dt = y^H dA x / (y^H x)
 * (Wilkinson 1965, ch. 2; Golub & Van Loan, 4th ed., section 7.2.2). The eigenvectors come
 * from LAPACK dgeevx with balancing, as in the modal analysis; a defective eigenvalue
 * (y^H x = 0) has no derivative and gets NaN + NaN i. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <lapacke.h>
#include "trike/modal.h"
#include "trike/status.h"

struct trike_sens_ws {
    int n;
    lapack_int lwork;
    double *a, *wr, *wi, *vl, *vr, *scale, *work, *rconde, *rcondv;
};

void trike_sens_ws_free(trike_sens_ws *ws)
{
    if (!ws)
        return;
    free(ws->a);
    free(ws->wr);
    free(ws->wi);
    free(ws->vl);
    free(ws->vr);
    free(ws->scale);
    free(ws->work);
    free(ws->rconde);
    free(ws->rcondv);
    free(ws);
}

int trike_sens_ws_alloc(trike_sens_ws **out, int n)
{
    *out = NULL;
    if (n <= 0)
        return TRIKE_EINVAL;
    trike_sens_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    const size_t N = (size_t)n;
    ws->n = n;
    ws->a = malloc(N * N * sizeof(double));
    ws->vl = malloc(N * N * sizeof(double));
    ws->vr = malloc(N * N * sizeof(double));
    ws->wr = malloc(N * sizeof(double));
    ws->wi = malloc(N * sizeof(double));
    ws->scale = malloc(N * sizeof(double));
    ws->rconde = malloc(N * sizeof(double));
    ws->rcondv = malloc(N * sizeof(double));
    double q = 0.0, abnrm;
    lapack_int ilo, ihi;
    int rc = ws->a && ws->vl && ws->vr && ws->wr && ws->wi && ws->scale && ws->rconde && ws->rcondv
                 ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK &&
        LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, 'B', 'V', 'V', 'N', n, ws->a, n, ws->wr, ws->wi, ws->vl, n, ws->vr, n,
                            &ilo, &ihi, ws->scale, &abnrm, ws->rconde, ws->rcondv, &q, -1, NULL) != 0)
        rc = TRIKE_ELAPACK;
    if (rc == TRIKE_OK) {
        ws->lwork = (lapack_int)q > 4 * n ? (lapack_int)q : 4 * n;
        ws->work = malloc((size_t)ws->lwork * sizeof(double));
        rc = ws->work ? TRIKE_OK : TRIKE_ENOMEM;
    }
    if (rc != TRIKE_OK) {
        trike_sens_ws_free(ws);
        return rc;
    }
    *out = ws;
    return TRIKE_OK;
}

static double complex entry(const double *v, int n, int j, int pair, int i, int conj_pair)
{
    double re = v[i + (size_t)j * n];
    if (!pair)
        return re;
    double im = v[i + (size_t)(j + 1) * n];
    return conj_pair ? re - I * im : re + I * im;
}

int trike_eig_sensitivity(const trike_mat *A, const trike_modes *modes, const trike_mat *const *dA, int nd,
                          double complex *out, trike_sens_ws *ws)
{
    const int n = ws->n;
    if (A->rows != n || A->cols != n)
        return TRIKE_EDIM;
    for (int k = 0; k < nd; k++)
        if (dA[k]->rows != n || dA[k]->cols != n)
            return TRIKE_EDIM;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double a = TRIKE_MAT_AT(*A, i, j);
            if (!isfinite(a))
                return TRIKE_EDOMAIN;
            ws->a[i + (size_t)j * n] = a;
        }
    double abnrm;
    lapack_int ilo, ihi;
    lapack_int info = LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, 'B', 'V', 'V', 'N', n, ws->a, n, ws->wr, ws->wi, ws->vl,
                                          n, ws->vr, n, &ilo, &ihi, ws->scale, &abnrm, ws->rconde, ws->rcondv,
                                          ws->work, ws->lwork, NULL);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ENOCONV;
    for (int m = 0; m < modes->count; m++) {
        /* the eigenvalue of this mode (its Im >= 0 member) */
        const double complex lam = modes->mode[m].eigenvalue;
        int best = -1, bpair = 0;
        double bd = INFINITY;
        for (int j = 0; j < n; j++) {
            const int pair = ws->wi[j] != 0.0;
            double d = cabs(ws->wr[j] + I * fabs(ws->wi[j]) - lam);
            if (d < bd) {
                bd = d;
                best = j;
                bpair = pair;
            }
            if (pair)
                j++;
        }
        /* dgeevx stores the pair's Im > 0 member first: x = v_j + i v_{j+1}; the left vector
           of the same eigenvalue is u_j + i u_{j+1} and y^H takes its conjugate */
        double complex yx = 0.0;
        for (int i = 0; i < n; i++)
            yx += conj(entry(ws->vl, n, best, bpair, i, 0)) * entry(ws->vr, n, best, bpair, i, 0);
        for (int k = 0; k < nd; k++) {
            double complex s = 0.0;
            for (int j = 0; j < n; j++) {
                const double complex xj = entry(ws->vr, n, best, bpair, j, 0);
                if (xj == 0.0)
                    continue;
                double complex col = 0.0;
                for (int i = 0; i < n; i++)
                    col += conj(entry(ws->vl, n, best, bpair, i, 0)) * TRIKE_MAT_AT(*dA[k], i, j);
                s += col * xj;
            }
            out[(size_t)k * modes->count + m] = yx != 0.0 ? s / yx : NAN + I * NAN;
        }
    }
    return TRIKE_OK;
}
