/* Finite transmission zeros of a single-input single-output system (lti/zeros.h).
 *
 * Zeros. The finite zeros of H(s) = c (sI - A)^-1 b + d are the finite generalized
 * eigenvalues of the pencil P(s) = [[A - sI, b], [c, d]]. Running QZ on P directly returns
 * its r + 1 infinite eigenvalues (r the relative degree) as huge finite numbers whose size
 * depends on eps^(1/(r+1)), so no fixed threshold separates them from genuine large zeros.
 * trike deflates the infinite zeros instead (Emami-Naeini & Van Dooren, Automatica 18 (1982)
 * 415-430, SISO case): while d is negligible, a Householder reflection Q with Q b = beta e1
 * gives A' = Q A Q, c' = c Q, and expanding det P along the b column,
 *     det P(s) = +-beta det [[A'22 - sI, a'21], [c'2, c'1]],
 * a system of one state less with input a'21, output c'2 and feed-through c'1 = c b / beta.
 * When the feed-through d_r is not negligible, the remaining pencil [[A_r - sI, b_r], [c_r, d_r]]
 * has exactly one infinite eigenvalue, which is simple: QZ (LAPACK dggev) on it gives k + 1
 * pairs (alpha, beta), and the one with the smallest |beta| / |alpha| is the infinite one,
 * dropped by count, not by a threshold. (Forming A_r - b_r c_r / d_r instead divides by a
 * small d_r and loses the accuracy of clustered zeros: a quadruple zero at -1e4 came back
 * 70 % off where QZ on the pencil gives 4 %.) Every step is orthogonal or QZ, so the zeros
 * are computed backward stably from (A, b, c, d).
 *
 * Negligible: |d_r| <= 100 (n + 1) eps ||c_r|| ||b_r|| / max(||A_r||_F, tiny), i.e. the
 * feed-through is below rounding compared with the next Markov term at |s| ~ ||A_r||. This is
 * a rank decision: zeros so far out that their Markov parameter is below rounding (|z| of
 * order ||A|| eps^(-1/m) for an m-fold cluster) are indistinguishable from infinite ones and
 * are reported as infinite. Inputs are balanced first (dgebal, scaling only).
 *
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <lapacke.h>
#include "lti/zeros.h"
#include "trike/status.h"

void trike_zeros_ws_free(trike_zeros_ws *ws)
{
    if (!ws)
        return;
    free(ws->a);
    free(ws->b);
    free(ws->c);
    free(ws->work);
    free(ws->s);
    free(ws->t);
    free(ws->alphar);
    free(ws->alphai);
    free(ws->beta);
    free(ws->qzwork);
    free(ws->zq);
    *ws = (trike_zeros_ws){0};
}

int trike_zeros_ws_alloc(trike_zeros_ws *ws, int n)
{
    *ws = (trike_zeros_ws){0};
    if (n <= 0)
        return TRIKE_EINVAL;
    size_t N = (size_t)n;
    ws->n = n;
    ws->a = malloc(N * N * sizeof(double));
    ws->b = malloc(N * sizeof(double));
    ws->c = malloc(N * sizeof(double));
    ws->work = malloc(N * sizeof(double));
    size_t K = N + 1;
    ws->s = malloc(K * K * sizeof(double));
    ws->t = malloc(K * K * sizeof(double));
    ws->alphar = malloc(K * sizeof(double));
    ws->alphai = malloc(K * sizeof(double));
    ws->beta = malloc(K * sizeof(double));
    ws->zq = malloc(K * sizeof(double complex));
    if (!ws->a || !ws->b || !ws->c || !ws->work || !ws->s || !ws->t || !ws->alphar ||
        !ws->alphai || !ws->beta || !ws->zq) {
        trike_zeros_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    double q = 0.0, dummy = 0.0;
    if (LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'N', n + 1, ws->s, n + 1, ws->t, n + 1,
                           ws->alphar, ws->alphai, ws->beta, &dummy, 1, &dummy, 1, &q, -1) != 0) {
        trike_zeros_ws_free(ws);
        return TRIKE_ELAPACK;
    }
    ws->lqz = (int)q > 8 * (n + 1) ? (int)q : 8 * (n + 1);
    ws->qzwork = malloc((size_t)ws->lqz * sizeof(double));
    if (!ws->qzwork) {
        trike_zeros_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

static double norm2(const double *x, int k)
{
    double s = 0.0;
    for (int i = 0; i < k; i++)
        s = hypot(s, x[i]);
    return s;
}

static int deflated_zeros(trike_zeros_ws *ws, int k, const double *a_in, int lda_in,
                          const double *b_in, const double *c_in, int ldc, double d,
                          double complex *z, int *nz, int *zero_tf)
{
    double *a = ws->a, *b = ws->b, *c = ws->c;
    const int lda = ws->n;
    if (k > ws->n || k < 0)
        return TRIKE_EDIM;
    for (int j = 0; j < k; j++) {
        for (int i = 0; i < k; i++)
            a[i + (size_t)j * lda] = a_in[i + (size_t)j * lda_in];
        b[j] = b_in[j];
        c[j] = c_in[(size_t)j * ldc];
    }
    /* diagonal similarity balancing A <- D^-1 A D, b <- D^-1 b, c <- c D (zeros unchanged) */
    if (k > 0) {
        lapack_int ilo, ihi;
        if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', k, a, lda, &ilo, &ihi, ws->work) != 0)
            return TRIKE_ELAPACK;
        for (int i = 0; i < k; i++) {
            b[i] /= ws->work[i];
            c[i] *= ws->work[i];
        }
    }
    *nz = 0;
    *zero_tf = 0;
    for (;;) {
        double nb = norm2(b, k), nc = norm2(c, k), na = LAPACKE_dlange_work(LAPACK_COL_MAJOR, 'F', k, k, a, lda, NULL);
        double scale = na > DBL_MIN ? na : DBL_MIN;
        double tol = 100.0 * (k + 1) * DBL_EPSILON * nc * nb / scale;
        if (k == 0 || fabs(d) > tol || nb == 0.0 || nc == 0.0) {
            if (k == 0 || nb == 0.0 || nc == 0.0) {
                /* no dynamics left between input and output: H = d (constant) */
                *zero_tf = d == 0.0;
                return TRIKE_OK;
            }
            /* QZ on [[A, b], [c, d]] - s diag(I, 0); drop its one infinite eigenvalue */
            const int K = k + 1;
            for (int j = 0; j < K; j++)
                for (int i = 0; i < K; i++) {
                    double v = i < k && j < k ? a[i + (size_t)j * lda]
                             : i < k         ? b[i]
                             : j < k         ? c[j]
                                             : d;
                    ws->s[i + (size_t)j * K] = v;
                    ws->t[i + (size_t)j * K] = (i == j && i < k) ? 1.0 : 0.0;
                }
            double dummy = 0.0;
            lapack_int info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'N', K, ws->s, K, ws->t, K,
                                                 ws->alphar, ws->alphai, ws->beta, &dummy, 1,
                                                 &dummy, 1, ws->qzwork, ws->lqz);
            if (info < 0)
                return TRIKE_ELAPACK;
            if (info > 0)
                return TRIKE_ENOCONV;
            int inf = 0;
            double worst = INFINITY;
            for (int i = 0; i < K; i++) {
                double r = fabs(ws->beta[i]) / hypot(ws->alphar[i], ws->alphai[i]);
                if (r < worst) {
                    worst = r;
                    inf = i;
                }
            }
            int q = 0;
            for (int i = 0; i < K; i++) {
                if (i == inf)
                    continue;
                /* the infinite eigenvalue is real (alphai = 0), so no complex pair is split; a
                   second exactly infinite one (beta = 0) is dropped too */
                if (ws->beta[i] == 0.0)
                    continue;
                z[q++] = (ws->alphar[i] + I * ws->alphai[i]) / ws->beta[i];
            }
            *nz = q;
            return TRIKE_OK;
        }
        /* Householder Q = I - tau v v^T with Q b = beta e1 */
        double alpha = b[0], tau = 0.0;
        lapack_int info = LAPACKE_dlarfg_work(k, &alpha, b + 1, 1, &tau);
        if (info)
            return TRIKE_ELAPACK;
        double *v = b; /* v = [1; b(1:k-1)] */
        v[0] = 1.0;
        if (tau != 0.0) {
            /* A := Q A Q, c := c Q (Q symmetric) */
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'L', k, k, v, tau, a, lda, ws->work);
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'R', k, k, v, tau, a, lda, ws->work);
            LAPACKE_dlarfx_work(LAPACK_COL_MAJOR, 'R', 1, k, v, tau, c, 1, ws->work);
        }
        /* deflate: new system (A'22, a'21, c'2, c'1) of order k - 1 */
        double dnew = c[0];
        for (int i = 0; i + 1 < k; i++) {
            b[i] = a[(i + 1) + 0 * (size_t)lda];
            c[i] = c[i + 1];
        }
        for (int j = 0; j + 1 < k; j++)
            for (int i = 0; i + 1 < k; i++)
                a[i + (size_t)j * lda] = a[(i + 1) + (size_t)(j + 1) * lda];
        d = dnew;
        k--;
    }
}


/* Plain QZ (dggev) on the whole pencil [[A, b], [c, d]] - s diag(I, 0) after balancing the
 * system matrix S = [[A, b], [c, d]] (dgebal, which leaves diag(I, 0) as it is): its infinite eigenvalues come out with beta at rounding level (dggev deflates
 * the zero diagonal of the triangular factor exactly where the structure allows), the finite
 * ones are the zeros. Infinite: |beta| <= sqrt(eps) ||T||_F |alpha| / ||S||_F, i.e. beyond
 * ||S|| / (||T|| sqrt(eps)): the infinite eigenvalues form Jordan blocks, and a block of two
 * moves by sqrt(eps) in the chordal metric (a zero that far out cannot be told from it). */
static int plain_zeros(trike_zeros_ws *ws, int k, const double *a_in, int lda_in, const double *b_in,
                       const double *c_in, int ldc, double d, double complex *z, int *nz)
{
    const int K = k + 1;
    double *S = ws->s, *T = ws->t;
    for (int j = 0; j < K; j++)
        for (int i = 0; i < K; i++) {
            S[i + (size_t)j * K] = i < k && j < k ? a_in[i + (size_t)j * lda_in]
                                 : i < k         ? b_in[i]
                                 : j < k         ? c_in[(size_t)j * ldc]
                                                 : d;
            T[i + (size_t)j * K] = (i == j && i < k) ? 1.0 : 0.0;
        }
    /* balance S by a diagonal similarity (dgebal, scaling only); diag(I, 0) is unchanged */
    lapack_int ilo, ihi;
    if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', K, S, K, &ilo, &ihi, ws->beta) != 0)
        return TRIKE_ELAPACK;
    double ns = 0.0;
    for (size_t i = 0; i < (size_t)K * K; i++)
        ns = hypot(ns, S[i]);
    const double nt = sqrt((double)k);
    double dummy = 0.0;
    lapack_int info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'N', K, S, K, T, K, ws->alphar, ws->alphai,
                                         ws->beta, &dummy, 1, &dummy, 1, ws->qzwork, ws->lqz);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ENOCONV;
    *nz = 0;
    for (int i = 0; i < K; i++) {
        double al = hypot(ws->alphar[i], ws->alphai[i]);
        if (!(fabs(ws->beta[i]) > sqrt(DBL_EPSILON) * nt * al / fmax(ns, DBL_MIN)))
            continue;
        z[(*nz)++] = (ws->alphar[i] + I * ws->alphai[i]) / ws->beta[i];
    }
    return TRIKE_OK;
}

int trike_siso_zeros(trike_zeros_ws *ws, int k, const double *a, int lda, const double *b, const double *c,
                     int ldc, double d, double complex *z, int *nz, int *zero_tf)
{
    if (k > ws->n || k < 0)
        return TRIKE_EDIM;
    int rc = deflated_zeros(ws, k, a, lda, b, c, ldc, d, z, nz, zero_tf);
    if (rc != TRIKE_OK || *zero_tf || k == 0)
        return rc;
    /* the deflation's rank decisions may call a cluster of far zeros infinite (a chain with
       proportional damping: 9 zeros at -k/c); plain QZ on the balanced pencil then finds more:
       it is taken whenever it finds at least as many (theory.md 5) */
    int nq = 0;
    rc = plain_zeros(ws, k, a, lda, b, c, ldc, d, ws->zq, &nq);
    if (rc == TRIKE_OK && nq >= *nz) {
        for (int i = 0; i < nq; i++)
            z[i] = ws->zq[i];
        *nz = nq;
    }
    return rc == TRIKE_ENOCONV ? TRIKE_OK : rc;
}
