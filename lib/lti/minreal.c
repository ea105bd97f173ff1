/* The minimal realization of a single-input single-output channel (lti/minreal.h;
 * theory.md 5.1), by the orthogonal controllability and observability staircases of
 * Varga (1981) and Van Dooren (1981), as SLICOT's TB01PD computes them for one input.
 *
 * Controllability: a Householder reflection H with H b = beta e1, then the Hessenberg
 * reduction of H A H (LAPACK dgehrd/dormhr, whose Q keeps e1): Q^T b = beta e1 and
 * Q^T A Q = Hs upper Hessenberg. Hs's leading k x k block is the controllable part when the
 * subdiagonal entry Hs(k+1, k) is negligible (an Arnoldi breakdown: the Krylov space of
 * (A, b) has dimension k); the trailing block is not reached by the input. Observability: the
 * same on the dual (A_k^T, c_k^T) of the controllable part. Every step is orthogonal, so the
 * result is the exact minimal realization of a system within the tolerance of (A, b, c).
 *
 * Negligible, after balancing [A b; c 0]: |Hs(k+1, k)| <= 100 n eps ||A||_F and |beta| <=
 * 100 n eps ||b||_2 (||c||_2 for the dual). A model's own entries carry rounding of about
 * n eps ||A|| (sums of n products: a builder's E^-1 A, a similarity), which the backward
 * stable Householder steps pass on to the subdiagonal; 100 is the margin over it. SLICOT's
 * default TOL = N^2 EPS (TB01PD) is below that for small n: a hidden block of a 6-state
 * system mixed by an orthogonal similarity comes out at 1.0e-13 where N^2 eps ||A|| is
 * 9.6e-14; the default vehicle's structural zero (heave decoupled from yaw) at 2.4e-12 after
 * nine steps, 0.02 of this tolerance.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "linalg/balance.h"
#include "lti/minreal.h"
#include "trike/status.h"

void trike_minreal_ws_free(trike_minreal_ws *ws)
{
    if (!ws)
        return;
    free(ws->a);
    free(ws->b);
    free(ws->c);
    free(ws->tau);
    free(ws->work);
    *ws = (trike_minreal_ws){0};
}

int trike_minreal_ws_alloc(trike_minreal_ws *ws, int n)
{
    *ws = (trike_minreal_ws){0};
    if (n <= 0)
        return TRIKE_EINVAL;
    const size_t N = (size_t)n;
    ws->n = n;
    ws->a = malloc(N * N * sizeof(double));
    ws->b = malloc(N * sizeof(double));
    ws->c = malloc(N * sizeof(double));
    ws->tau = malloc(N * sizeof(double));
    double q1 = 0.0, q2 = 0.0;
    int rc = ws->a && ws->b && ws->c && ws->tau ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK && (LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, n, 1, n, ws->a, n, ws->tau, &q1, -1) != 0 ||
                           LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'T', n, 1, 1, n, ws->a, n, ws->tau, ws->c, n,
                                               &q2, -1) != 0))
        rc = TRIKE_ELAPACK;
    if (rc == TRIKE_OK) {
        ws->lwork = (int)fmax(fmax(q1, q2), (double)n);
        ws->work = malloc((size_t)ws->lwork * sizeof(double));
        rc = ws->work ? TRIKE_OK : TRIKE_ENOMEM;
    }
    if (rc != TRIKE_OK)
        trike_minreal_ws_free(ws);
    return rc;
}

/* One staircase step on (a, b, c) of order k (leading dimension lda): an orthogonal
 * similarity after which b = beta e1 and a is upper Hessenberg; returns the order of the part
 * b reaches (the first negligible subdiagonal), with c transformed alike. */
static int reach(trike_minreal_ws *ws, int k, double *a, int lda, double *b, double *c, double tol_b, double tol)
{
    /* Householder H b = beta e1; a := H a H, c := c H */
    double alpha = b[0], tau = 0.0;
    if (k > 1) {
        if (LAPACKE_dlarfg_work(k, &alpha, b + 1, 1, &tau) != 0)
            return -1;
        double *v = ws->tau; /* scratch: v = [1; b(1:k-1)] */
        v[0] = 1.0;
        for (int i = 1; i < k; i++)
            v[i] = b[i];
        if (tau != 0.0) {
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'L', k, k, v, tau, a, lda, ws->work);
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'R', k, k, v, tau, a, lda, ws->work);
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'R', 1, k, v, tau, c, 1, ws->work);
        }
        b[0] = alpha;
        for (int i = 1; i < k; i++)
            b[i] = 0.0;
    }
    if (fabs(b[0]) <= tol_b)
        return 0;
    if (k <= 2) {
        if (k == 2 && fabs(a[1]) <= tol)
            return 1;
        return k;
    }
    /* Hessenberg reduction with Q e1 = e1: a := Q^T a Q, c := c Q */
    if (LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, k, 1, k, a, lda, ws->tau, ws->work, ws->lwork) != 0)
        return -1;
    /* c Q = (Q^T c^T)^T */
    if (LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'T', k, 1, 1, k, a, lda, ws->tau, c, k, ws->work, ws->lwork) != 0)
        return -1;
    int r = k;
    for (int j = 0; j + 1 < k; j++)
        if (fabs(a[(j + 1) + (size_t)j * lda]) <= tol) {
            r = j + 1;
            break;
        }
    for (int j = 0; j + 1 < k; j++) /* the reflectors' storage below the subdiagonal */
        for (int i = j + 2; i < k; i++)
            a[i + (size_t)j * lda] = 0.0;
    return r;
}

int trike_siso_minreal(trike_minreal_ws *ws, int n, const double *a_in, int lda_in, const double *b_in,
                       const double *c_in, int ldc, int *nr)
{
    if (n > ws->n || n < 0)
        return TRIKE_EDIM;
    const int lda = ws->n;
    double *a = ws->a, *b = ws->b, *c = ws->c;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            a[i + (size_t)j * lda] = a_in[i + (size_t)j * lda_in];
        b[j] = b_in[j];
        c[j] = c_in[(size_t)j * ldc];
    }
    *nr = 0;
    if (n == 0)
        return TRIKE_OK;
    trike_siso_balance(n, a, lda, b, c);
    double nb = 0.0, nc = 0.0;
    for (int i = 0; i < n; i++) {
        nb = hypot(nb, b[i]);
        nc = hypot(nc, c[i]);
    }
    const double na = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'F', n, n, a, lda, NULL);
    /* controllability on (A, b, c) */
    const double tol = 100.0 * n * DBL_EPSILON;
    int k = reach(ws, n, a, lda, b, c, tol * nb, tol * na);
    if (k < 0)
        return TRIKE_ELAPACK;
    /* observability: the dual (A_k^T, c_k^T, b_k^T) of the controllable part */
    for (int j = 0; j < k; j++)
        for (int i = j + 1; i < k; i++) {
            double t = a[i + (size_t)j * lda];
            a[i + (size_t)j * lda] = a[j + (size_t)i * lda];
            a[j + (size_t)i * lda] = t;
        }
    int r = k > 0 ? reach(ws, k, a, lda, c, b, tol * nc, tol * na) : 0;
    if (r < 0)
        return TRIKE_ELAPACK;
    /* back from the dual: the leading r x r block, transposed */
    for (int j = 0; j < r; j++)
        for (int i = j + 1; i < r; i++) {
            double t = a[i + (size_t)j * lda];
            a[i + (size_t)j * lda] = a[j + (size_t)i * lda];
            a[j + (size_t)i * lda] = t;
        }
    *nr = r;
    return TRIKE_OK;
}
