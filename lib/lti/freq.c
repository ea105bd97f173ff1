/* Frequency response by Hessenberg reduction (trike/freq.h; theory.md section 4).
 *
 * A. J. Laub, "Efficient multivariable frequency response computations", IEEE Trans. Autom.
 * Control 26 (1981) 407-408; SLICOT TB05AD. With T = D Q (D diagonal scaling from dgebal,
 * Q orthogonal from dgehrd), H = T^-1 A T is upper Hessenberg and
 *     G(s) = (C T) (s I - H)^-1 (T^-1 B) + D.
 * s I - H is factored by Gaussian elimination with partial pivoting restricted to the two
 * candidate rows of each column (a Hessenberg matrix has one subdiagonal): n^2 complex
 * multiply-adds, plus n^2/2 per right-hand side for each of the forward and back solves.
 * The growth factor of partial pivoting on a Hessenberg matrix is at most n (Wilkinson), so
 * the solve is backward stable for the *reduced* matrix; but the reduction itself perturbs A
 * by about eps ||A||, which costs up to eps cond(sI - A) in the result (4e-13 relative where a
 * dense solve of the original system happens to give 4e-14). So each solution is refined
 * once against the original matrix, with the residual r = b - (sI - A) x and the output
 * C x accumulated in extended precision (x87 long double, 64-bit mantissa): mixed-precision
 * iterative refinement (Wilkinson 1963; Higham, Accuracy and Stability of Numerical
 * Algorithms, 2nd ed., ch. 12), after which the error is a few eps relative to |G|
 * whatever cond(sI - A) is, short of a pole on the axis. trike_freq_set_refinement(ws, 0)
 * turns it off (about 3x faster).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "trike/freq.h"
#include "trike/status.h"
#include "lti/freq_modal.h"

/* the factored matrix is stored by rows, so that the row operations of the elimination and
 * the back substitution run over contiguous memory */
#define LU(i, j) lu[(size_t)(i) * (size_t)n + (size_t)(j)]

struct trike_freq_ws {
    int n, m, p;
    int refine;
    double rtol;           /* bound the modal evaluation must meet; 0: Hessenberg always */
    freq_modal *fm;
    double *ab, *bb, *cb;  /* balanced A, B, C (column-major) for the modal set-up */
    int modal_built;
    unsigned long n_modal, n_solved;
    double *h;             /* n x n Hessenberg (real) */
    double *q;             /* n x n orthogonal Q */
    double *a, *b, *c;     /* the original A (by rows), B, C */
    double *bt;            /* n x m: Q^T D^-1 B */
    double *ct;            /* p x n: C D Q */
    double *d;             /* p x m */
    double *scale, *tau, *work;
    lapack_int lwork;
    double complex *lu;    /* n x n by rows: s I - H, factored in place */
    double complex *x;     /* n x m right-hand sides / solutions */
    double complex *y, *r; /* n: refinement vectors */
    int *swap;             /* n: 1 where rows k and k+1 were exchanged */
    int ready;
};

void trike_freq_ws_free(trike_freq_ws *ws)
{
    if (!ws)
        return;
    free(ws->h);
    free(ws->q);
    free(ws->a);
    free(ws->b);
    free(ws->c);
    free(ws->y);
    free(ws->r);
    free(ws->bt);
    free(ws->ct);
    free(ws->d);
    free(ws->scale);
    free(ws->tau);
    free(ws->work);
    free(ws->lu);
    free(ws->x);
    free(ws->swap);
    free(ws->ab);
    free(ws->bb);
    free(ws->cb);
    freq_modal_free(ws->fm);
    free(ws);
}

int trike_freq_ws_alloc(trike_freq_ws **out, int n, int m, int p)
{
    *out = NULL;
    if (n <= 0 || m <= 0 || p <= 0)
        return TRIKE_EINVAL;
    trike_freq_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    size_t N = (size_t)n, M = (size_t)m, P = (size_t)p;
    ws->n = n;
    ws->m = m;
    ws->p = p;
    ws->refine = 1;
    ws->rtol = TRIKE_FREQ_DEFAULT_RTOL;
    ws->fm = freq_modal_alloc(n, m, p);
    ws->ab = malloc(N * N * sizeof(double));
    ws->bb = malloc(N * M * sizeof(double));
    ws->cb = malloc(P * N * sizeof(double));
    ws->h = malloc(N * N * sizeof(double));
    ws->q = malloc(N * N * sizeof(double));
    ws->a = malloc(N * N * sizeof(double));
    ws->b = malloc(N * M * sizeof(double));
    ws->c = malloc(P * N * sizeof(double));
    ws->y = malloc(N * sizeof(double complex));
    ws->r = malloc(N * sizeof(double complex));
    ws->bt = malloc(N * M * sizeof(double));
    ws->ct = malloc(P * N * sizeof(double));
    ws->d = malloc(P * M * sizeof(double));
    ws->scale = malloc(N * sizeof(double));
    ws->tau = malloc(N * sizeof(double));
    ws->lu = malloc(N * N * sizeof(double complex));
    ws->x = malloc(N * M * sizeof(double complex));
    ws->swap = malloc(N * sizeof(int));
    if (!ws->fm || !ws->ab || !ws->bb || !ws->cb || !ws->h || !ws->q || !ws->a || !ws->b || !ws->c || !ws->y || !ws->r || !ws->bt || !ws->ct || !ws->d || !ws->scale || !ws->tau || !ws->lu || !ws->x ||
        !ws->swap) {
        trike_freq_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    /* workspace queries: dgehrd, dorghr */
    double q1 = 0, q2 = 0, q3 = 0;
    lapack_int i1 = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, n, 1, n, ws->h, n, ws->tau, &q1, -1);
    lapack_int i2 = LAPACKE_dorghr_work(LAPACK_COL_MAJOR, n, 1, n, ws->q, n, ws->tau, &q2, -1);
    if (i1 || i2) {
        trike_freq_ws_free(ws);
        return TRIKE_ELAPACK;
    }
    double q = q1 > q2 ? q1 : q2;
    q = q > q3 ? q : q3;
    ws->lwork = (lapack_int)q > n ? (lapack_int)q : n;
    ws->work = malloc((size_t)ws->lwork * sizeof(double));
    if (!ws->work) {
        trike_freq_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    *out = ws;
    return TRIKE_OK;
}

int trike_freq_setup(const trike_ss *sys, trike_freq_ws *ws)
{
    const int n = ws->n, m = ws->m, p = ws->p;
    ws->ready = 0;
    if (sys->n != n || sys->m != m || sys->p != p)
        return TRIKE_EDIM;
    if (sys->E.data)
        return TRIKE_ENOTSUP;
    if (!trike_mat_all_finite(&sys->A) || !trike_mat_all_finite(&sys->B) ||
        !trike_mat_all_finite(&sys->C) || !trike_mat_all_finite(&sys->D))
        return TRIKE_EDOMAIN;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            ws->h[i + (size_t)j * n] = ws->a[(size_t)i * n + j] = TRIKE_MAT_AT(sys->A, i, j);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            ws->b[i + (size_t)j * n] = TRIKE_MAT_AT(sys->B, i, j);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < p; i++)
            ws->c[i + (size_t)j * p] = TRIKE_MAT_AT(sys->C, i, j);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++)
            ws->d[i + (size_t)j * p] = TRIKE_MAT_AT(sys->D, i, j);
    /* scaling only (no permutation): A <- D^-1 A D */
    lapack_int ilo, ihi;
    lapack_int info = LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', n, ws->h, n, &ilo, &ihi, ws->scale);
    if (info)
        return TRIKE_ELAPACK;
    info = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, n, 1, n, ws->h, n, ws->tau, ws->work, ws->lwork);
    if (info)
        return TRIKE_ELAPACK;
    memcpy(ws->q, ws->h, (size_t)n * (size_t)n * sizeof(double));
    info = LAPACKE_dorghr_work(LAPACK_COL_MAJOR, n, 1, n, ws->q, n, ws->tau, ws->work, ws->lwork);
    if (info)
        return TRIKE_ELAPACK;
    /* dgehrd leaves the reflectors below the subdiagonal: clear them */
    for (int j = 0; j < n; j++)
        for (int i = j + 2; i < n; i++)
            ws->h[i + (size_t)j * n] = 0.0;
    /* B'' = Q^T D^-1 B, C'' = C D Q */
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++) {
            double acc = 0.0;
            for (int k = 0; k < n; k++)
                acc += ws->q[k + (size_t)i * n] * ws->b[k + (size_t)j * n] / ws->scale[k];
            ws->bt[i + (size_t)j * n] = acc;
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < p; i++) {
            double acc = 0.0;
            for (int k = 0; k < n; k++)
                acc += ws->c[i + (size_t)k * p] * ws->scale[k] * ws->q[k + (size_t)j * n];
            ws->ct[i + (size_t)j * p] = acc;
        }
    /* the balanced system (dgebal's scaling is by powers of 2: exact) for the modal path */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            ws->ab[i + (size_t)j * n] = ws->a[(size_t)i * n + j] * (ws->scale[j] / ws->scale[i]);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            ws->bb[i + (size_t)j * n] = ws->b[i + (size_t)j * n] / ws->scale[i];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < p; i++)
            ws->cb[i + (size_t)j * p] = ws->c[i + (size_t)j * p] * ws->scale[j];
    ws->modal_built = 0; /* the decomposition is made by the first evaluation that wants it */
    ws->n_modal = ws->n_solved = 0;
    ws->ready = 1;
    return TRIKE_OK;
}

void trike_freq_set_tolerance(trike_freq_ws *ws, double rtol)
{
    ws->rtol = rtol > 0.0 && rtol < 1.0 ? rtol : 0.0;
}

void trike_freq_counts(const trike_freq_ws *ws, unsigned long *modal, unsigned long *solved)
{
    if (modal)
        *modal = ws->n_modal;
    if (solved)
        *solved = ws->n_solved;
}

void trike_freq_set_refinement(trike_freq_ws *ws, int on)
{
    ws->refine = on != 0;
}

/* solves (s I - H) v = v in place with the factors in ws->lu */
static void lu_solve(const trike_freq_ws *ws, double complex *v)
{
    const int n = ws->n;
    const double complex *lu = ws->lu;
    for (int k = 0; k < n - 1; k++) {
        if (ws->swap[k]) {
            double complex t = v[k];
            v[k] = v[k + 1];
            v[k + 1] = t;
        }
        v[k + 1] -= LU(k + 1, k) * v[k];
    }
    for (int i = n - 1; i >= 0; i--) {
        double complex acc = v[i];
        for (int j = i + 1; j < n; j++)
            acc -= LU(i, j) * v[j];
        v[i] = acc / LU(i, i);
    }
}

/* out = D Q v (from reduced to original coordinates) */
static void to_original(const trike_freq_ws *ws, const double complex *v, double complex *out)
{
    const int n = ws->n;
    for (int i = 0; i < n; i++)
        out[i] = 0.0;
    for (int j = 0; j < n; j++) {
        double complex vj = v[j];
        const double *qj = ws->q + (size_t)j * n;
        for (int i = 0; i < n; i++)
            out[i] += qj[i] * vj;
    }
    for (int i = 0; i < n; i++)
        out[i] *= ws->scale[i];
}

int trike_freq_eval(trike_freq_ws *ws, double complex s, double complex *G)
{
    const int n = ws->n, m = ws->m, p = ws->p;
    if (!ws->ready)
        return TRIKE_EINVAL;
    if (ws->rtol > 0.0 && !ws->modal_built) {
        freq_modal_setup(ws->fm, ws->ab, ws->bb, ws->cb, ws->d);
        ws->modal_built = 1;
    }
    if (ws->rtol > 0.0 && freq_modal_eval(ws->fm, s, ws->rtol, G)) {
        ws->n_modal++;
        return TRIKE_OK;
    }
    ws->n_solved++;
    double complex *lu = ws->lu, *x = ws->x;
    /* lu = s I - H (upper Hessenberg), x = B'' */
    for (int j = 0; j < n; j++) {
        int top = j + 2 < n ? j + 2 : n;
        for (int i = 0; i < top; i++)
            LU(i, j) = -ws->h[i + (size_t)j * n];
        LU(j, j) += s;
    }
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            x[i + (size_t)j * n] = ws->bt[i + (size_t)j * n];
    /* elimination of the subdiagonal, row k+1 against row k, with partial pivoting */
    int singular = 0;
    for (int k = 0; k < n - 1; k++) {
        double complex *a = lu + k + (size_t)k * n;       /* lu(k, k) */
        double complex sub = LU(k + 1, k);
        int sw = cabs(sub) > cabs(*a);
        ws->swap[k] = sw;
        if (sw)
            for (int j = k; j < n; j++) {
                double complex t = LU(k, j);
                LU(k, j) = LU(k + 1, j);
                LU(k + 1, j) = t;
            }
        double complex piv = LU(k, k);
        if (piv == 0.0) {
            singular = 1;
            break;
        }
        double complex l = LU(k + 1, k) / piv;
        LU(k + 1, k) = l;
        for (int j = k + 1; j < n; j++)
            LU(k + 1, j) -= l * LU(k, j);
    }
    if (!singular && LU((n - 1), (n - 1)) == 0.0)
        singular = 1;
    if (singular) {
        for (int i = 0; i < p * m; i++)
            G[i] = INFINITY;
        return TRIKE_ESINGULAR;
    }
    for (int c = 0; c < m; c++) {
        double complex *v = x + (size_t)c * n; /* B'' column -> solution in reduced coordinates */
        lu_solve(ws, v);
        if (!ws->refine) {
            for (int r = 0; r < p; r++) {
                double complex acc = ws->d[r + (size_t)c * p];
                for (int i = 0; i < n; i++)
                    acc += ws->ct[r + (size_t)i * p] * v[i];
                G[r + (size_t)c * p] = acc;
            }
            continue;
        }
        double complex *xo = ws->y, *res = ws->r;
        to_original(ws, v, xo);
        /* residual b - (s I - A) x in extended precision */
        for (int i = 0; i < n; i++) {
            long double re = (long double)ws->b[i + (size_t)c * n]
                             - ((long double)creal(s) * creal(xo[i]) - (long double)cimag(s) * cimag(xo[i]));
            long double im = -((long double)creal(s) * cimag(xo[i]) + (long double)cimag(s) * creal(xo[i]));
            /* two accumulators per part: the x87 add latency, not its throughput, bounds a
               single chain */
            long double re2 = 0.0L, im2 = 0.0L;
            const double *ai = ws->a + (size_t)i * n;
            int j = 0;
            for (; j + 1 < n; j += 2) {
                long double a0 = ai[j], a1 = ai[j + 1];
                re += a0 * creal(xo[j]);
                im += a0 * cimag(xo[j]);
                re2 += a1 * creal(xo[j + 1]);
                im2 += a1 * cimag(xo[j + 1]);
            }
            if (j < n) {
                long double a0 = ai[j];
                re += a0 * creal(xo[j]);
                im += a0 * cimag(xo[j]);
            }
            re += re2;
            im += im2;
            res[i] = (double)re + I * (double)im;
        }
        /* correction: v = Q^T D^-1 res, solve, back to original coordinates, add */
        for (int j = 0; j < n; j++) {
            double complex acc = 0.0;
            const double *qj = ws->q + (size_t)j * n;
            for (int i = 0; i < n; i++)
                acc += qj[i] * (res[i] / ws->scale[i]);
            v[j] = acc;
        }
        lu_solve(ws, v);
        /* G = C x + C'' dx + D: C x in extended precision, the small correction in double */
        for (int r = 0; r < p; r++) {
            double complex corr = 0.0;
            for (int i = 0; i < n; i++)
                corr += ws->ct[r + (size_t)i * p] * v[i];
            long double re = (long double)ws->d[r + (size_t)c * p] + creal(corr), im = cimag(corr);
            for (int i = 0; i < n; i++) {
                long double cri = ws->c[r + (size_t)i * p];
                re += cri * creal(xo[i]);
                im += cri * cimag(xo[i]);
            }
            G[r + (size_t)c * p] = (double)re + I * (double)im;
        }
    }
    return TRIKE_OK;
}

int trike_freq_response(trike_freq_ws *ws, const double *w, int nw, double complex *G)
{
    int status = TRIKE_OK;
    const size_t pm = (size_t)ws->p * (size_t)ws->m;
    for (int k = 0; k < nw; k++) {
        if (!isfinite(w[k]))
            return TRIKE_EDOMAIN;
        int rc = trike_freq_eval(ws, I * w[k], G + (size_t)k * pm);
        if (rc == TRIKE_ESINGULAR)
            status = rc;
        else if (rc != TRIKE_OK)
            return rc;
    }
    return status;
}

double trike_freq_flops(int n, int m, int p)
{
    /* complex multiply-add = 8 real flops: n^2/2 (elimination) + m n^2 (two triangular
     * solves of n^2/2 each) + p n m (output) */
    double N = n;
    return 8.0 * (0.5 * N * N + m * N * N + (double)p * N * m);
}

int trike_freq_states(const trike_freq_ws *ws) { return ws->n; }
int trike_freq_inputs(const trike_freq_ws *ws) { return ws->m; }
int trike_freq_outputs(const trike_freq_ws *ws) { return ws->p; }
