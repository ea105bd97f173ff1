/* Exact discretization and time responses (trike/sim.h; theory.md section 11). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cblas.h>
#include "linalg/eig.h"
#include "trike/sim.h"
#include "trike/status.h"

#define SIM_BLOCK 256 /* steps per block: the input and output terms go through BLAS-3 */

struct trike_sim_ws {
    int n, m, p, ready, foh;
    double *xb, *gb, *dw; /* n x SIM_BLOCK states and forcing, m x (SIM_BLOCK) input differences */
    trike_expm_ws *ex2;
    trike_mat M2, EM2, gamma2;
    trike_expm_ws *ex;
    trike_mat M, EM, phi, gamma, C, D, B;
    double *x, *xn, *b0;
    trike_eigv eig;
    double complex *lam;
};


void trike_sim_ws_free(trike_sim_ws *ws)
{
    if (!ws)
        return;
    trike_expm_ws_free(ws->ex);
    trike_expm_ws_free(ws->ex2);
    free(ws->xb);
    free(ws->gb);
    free(ws->dw);
    trike_mat_free(&ws->M2);
    trike_mat_free(&ws->EM2);
    trike_mat_free(&ws->gamma2);
    trike_mat_free(&ws->M);
    trike_mat_free(&ws->EM);
    trike_mat_free(&ws->phi);
    trike_mat_free(&ws->gamma);
    trike_mat_free(&ws->C);
    trike_mat_free(&ws->D);
    trike_mat_free(&ws->B);
    free(ws->b0);
    free(ws->x);
    free(ws->xn);
    trike_eigv_free(&ws->eig);
    free(ws->lam);
    free(ws);
}

int trike_sim_ws_alloc(trike_sim_ws **out, int n, int m, int p)
{
    *out = NULL;
    if (n <= 0 || m < 0 || p <= 0)
        return TRIKE_EINVAL;
    trike_sim_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    ws->n = n;
    ws->m = m;
    ws->p = p;
    int rc = trike_expm_ws_alloc(&ws->ex, n + m);
    if (rc == TRIKE_OK) rc = trike_expm_ws_alloc(&ws->ex2, n + 2 * m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->M2, n + 2 * m, n + 2 * m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->EM2, n + 2 * m, n + 2 * m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->gamma2, n, m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->M, n + m, n + m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->EM, n + m, n + m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->phi, n, n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->gamma, n, m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->C, p, n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->D, p, m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&ws->B, n, m);
    if (rc == TRIKE_OK) rc = trike_eigv_alloc(&ws->eig, n);
    if (rc == TRIKE_OK) {
        ws->x = calloc((size_t)n, sizeof(double));
        ws->xn = calloc((size_t)n, sizeof(double));
        ws->lam = calloc((size_t)n, sizeof(double complex));
        ws->b0 = calloc((size_t)n, sizeof(double));
        ws->xb = malloc((size_t)n * SIM_BLOCK * sizeof(double));
        ws->gb = malloc((size_t)n * SIM_BLOCK * sizeof(double));
        ws->dw = malloc((size_t)(m > 0 ? m : 1) * SIM_BLOCK * sizeof(double));
        if (!ws->x || !ws->xn || !ws->lam || !ws->b0 || !ws->xb || !ws->gb || !ws->dw)
            rc = TRIKE_ENOMEM;
    }
    if (rc != TRIKE_OK) {
        trike_sim_ws_free(ws);
        return rc;
    }
    *out = ws;
    return TRIKE_OK;
}

int trike_sim_discretize(const trike_ss *sys, double h, trike_sim_ws *ws)
{
    const int n = ws->n, m = ws->m;
    ws->ready = 0;
    if (sys->n != n || sys->m != m || sys->p != ws->p)
        return TRIKE_EDIM;
    if (sys->E.data)
        return TRIKE_ENOTSUP;
    if (!(h > 0.0) || !isfinite(h))
        return TRIKE_EDOMAIN;
    trike_mat_set_zero(&ws->M);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->M, i, j) = h * TRIKE_MAT_AT(sys->A, i, j);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->M, i, n + j) = h * TRIKE_MAT_AT(sys->B, i, j);
    int rc = trike_expm(&ws->M, &ws->EM, ws->ex);
    if (rc != TRIKE_OK)
        return rc;
    /* exp(A h) itself beyond the doubles (A = diag(10, -1) at h = 75: e^750): every sample
       would be NaN, the stable states too (issue 29 item 8); the step is too long */
    for (int j = 0; j < n + m; j++)
        for (int i = 0; i < n; i++)
            if (!isfinite(TRIKE_MAT_AT(ws->EM, i, j)))
                return TRIKE_EDOMAIN;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->phi, i, j) = TRIKE_MAT_AT(ws->EM, i, j);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->gamma, i, j) = TRIKE_MAT_AT(ws->EM, i, n + j);
    trike_mat_copy(&sys->C, &ws->C);
    trike_mat_copy(&sys->D, &ws->D);
    trike_mat_copy(&sys->B, &ws->B);
    ws->ready = 1;
    ws->foh = 0;
    return TRIKE_OK;
}

int trike_sim_discretize_foh(const trike_ss *sys, double h, trike_sim_ws *ws)
{
    int rc = trike_sim_discretize(sys, h, ws);
    if (rc != TRIKE_OK)
        return rc;
    const int n = ws->n, m = ws->m;
    trike_mat_set_zero(&ws->M2);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->M2, i, j) = h * TRIKE_MAT_AT(sys->A, i, j);
    for (int j = 0; j < m; j++) {
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(ws->M2, i, n + j) = h * TRIKE_MAT_AT(sys->B, i, j);
        TRIKE_MAT_AT(ws->M2, n + j, n + m + j) = 1.0;
    }
    rc = trike_expm(&ws->M2, &ws->EM2, ws->ex2);
    if (rc != TRIKE_OK) {
        ws->ready = 0;
        return rc;
    }
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++) {
            TRIKE_MAT_AT(ws->gamma, i, j) = TRIKE_MAT_AT(ws->EM2, i, n + j);
            TRIKE_MAT_AT(ws->gamma2, i, j) = TRIKE_MAT_AT(ws->EM2, i, n + m + j);
        }
    ws->foh = 1;
    return TRIKE_OK;
}

const trike_mat *trike_sim_phi(const trike_sim_ws *ws) { return &ws->phi; }
const trike_mat *trike_sim_gamma(const trike_sim_ws *ws) { return &ws->gamma; }

/* Blocks of SIM_BLOCK steps: G = Gamma W (+ Gamma2 dW) and Y = C X + D W are matrix products
 * over the whole block (the samples are already column-major m x B and p x B with leading
 * dimensions m and p); only x_{k+1} = Phi x_k + g_k is serial, n^2 per step. */
int trike_sim_start(trike_sim_ws *ws, const double *x0)
{
    if (!ws->ready)
        return TRIKE_EINVAL;
    for (int i = 0; i < ws->n; i++)
        ws->x[i] = x0 ? x0[i] : 0.0;
    return TRIKE_OK;
}

int trike_sim_run(trike_sim_ws *ws, const double *x0, const double *w, int nt, double *y)
{
    int rc = trike_sim_start(ws, x0);
    return rc == TRIKE_OK ? trike_sim_advance(ws, w, nt, NULL, y) : rc;
}

int trike_sim_advance(trike_sim_ws *ws, const double *w, int nt, const double *w_next, double *y)
{
    if (!ws->ready || nt < 0)
        return TRIKE_EINVAL;
    const int n = ws->n, m = ws->m, p = ws->p;
    double *x = ws->x;
    const double *phi = ws->phi.data;
    for (int k0 = 0; k0 < nt; k0 += SIM_BLOCK) {
        const int B = nt - k0 < SIM_BLOCK ? nt - k0 : SIM_BLOCK;
        const double *wb = w ? w + (size_t)k0 * m : NULL;
        if (wb && m > 0) {
            cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, B, m, 1.0, ws->gamma.data, ws->gamma.ld,
                        wb, m, 0.0, ws->gb, n);
            if (ws->foh) {
                for (int j = 0; j < B; j++)
                    for (int q = 0; q < m; q++)
                        ws->dw[(size_t)j * m + q] = k0 + j + 1 < nt ? wb[(size_t)(j + 1) * m + q] - wb[(size_t)j * m + q]
                                                    : w_next ? w_next[q] - wb[(size_t)j * m + q] : 0.0;
                cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, B, m, 1.0, ws->gamma2.data,
                            ws->gamma2.ld, ws->dw, m, 1.0, ws->gb, n);
            }
        } else {
            memset(ws->gb, 0, (size_t)n * B * sizeof(double));
        }
        for (int j = 0; j < B; j++) {
            double *xj = ws->xb + (size_t)j * n, *g = ws->gb + (size_t)j * n, *xn = ws->xn;
            memcpy(xj, x, (size_t)n * sizeof(double));
            memcpy(xn, g, (size_t)n * sizeof(double));
            for (int c = 0; c < n; c++) {
                const double xc = x[c], *pc = phi + (size_t)c * ws->phi.ld;
                if (isfinite(xc)) {
                    for (int i = 0; i < n; i++)
                        xn[i] += pc[i] * xc;
                } else { /* an overflowed state: 0 * inf is NaN, but an uncoupled state stays itself */
                    for (int i = 0; i < n; i++)
                        if (pc[i] != 0.0)
                            xn[i] += pc[i] * xc;
                }
            }
            memcpy(x, xn, (size_t)n * sizeof(double));
        }
        double *yb = y + (size_t)k0 * p;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, B, n, 1.0, ws->C.data, ws->C.ld, ws->xb, n, 0.0,
                    yb, p);
        for (int j = 0; j < B; j++) /* an output that does not see an overflowed state is not NaN */
            for (int c = 0; c < n; c++)
                if (!isfinite(ws->xb[(size_t)j * n + c])) {
                    for (int r = 0; r < p; r++) {
                        double acc = 0.0;
                        for (int i = 0; i < n; i++)
                            if (TRIKE_MAT_AT(ws->C, r, i) != 0.0)
                                acc += TRIKE_MAT_AT(ws->C, r, i) * ws->xb[(size_t)j * n + i];
                        yb[(size_t)j * p + r] = acc;
                    }
                    break;
                }
        if (wb && m > 0)
            cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, B, m, 1.0, ws->D.data, ws->D.ld, wb, m, 1.0,
                        yb, p);
    }
    return TRIKE_OK;
}

int trike_sim_step(trike_sim_ws *ws, int input, int nt, double *y)
{
    int rc = trike_sim_start(ws, NULL);
    return rc == TRIKE_OK ? trike_sim_advance_step(ws, input, nt, y) : rc;
}

int trike_sim_advance_step(trike_sim_ws *ws, int input, int nt, double *y)
{
    if (!ws->ready || input < 0 || input >= ws->m || nt < 0)
        return TRIKE_EINVAL;
    const int n = ws->n, p = ws->p;
    for (int k = 0; k < nt; k++) {
        int over = 0; /* an overflowed state reaches only what its coefficients couple it to */
        for (int i = 0; i < n; i++)
            over |= !isfinite(ws->x[i]);
        for (int r = 0; r < p; r++) {
            double acc = TRIKE_MAT_AT(ws->D, r, input);
            if (!over) /* the loops chosen once a step: a test inside cost 10 % */
                for (int i = 0; i < n; i++)
                    acc += TRIKE_MAT_AT(ws->C, r, i) * ws->x[i];
            else
                for (int i = 0; i < n; i++)
                    if (TRIKE_MAT_AT(ws->C, r, i) != 0.0)
                        acc += TRIKE_MAT_AT(ws->C, r, i) * ws->x[i];
            y[(size_t)k * p + r] = acc;
        }
        for (int i = 0; i < n; i++) {
            double acc = TRIKE_MAT_AT(ws->gamma, i, input);
            if (!over)
                for (int j = 0; j < n; j++)
                    acc += TRIKE_MAT_AT(ws->phi, i, j) * ws->x[j];
            else
                for (int j = 0; j < n; j++)
                    if (TRIKE_MAT_AT(ws->phi, i, j) != 0.0)
                        acc += TRIKE_MAT_AT(ws->phi, i, j) * ws->x[j];
            ws->xn[i] = acc;
        }
        double *t = ws->x;
        ws->x = ws->xn;
        ws->xn = t;
    }
    return TRIKE_OK;
}

int trike_sim_impulse(trike_sim_ws *ws, int input, int nt, double *y)
{
    if (!ws->ready || input < 0 || input >= ws->m)
        return TRIKE_EINVAL;
    const int n = ws->n;
    double *x0 = ws->b0; /* x(0+) = B e_j */
    for (int i = 0; i < n; i++)
        x0[i] = TRIKE_MAT_AT(ws->B, i, input);
    return trike_sim_run(ws, x0, NULL, nt, y);
}

int trike_sim_auto_grid(const trike_ss *sys, double *t_end, int *nt)
{
    trike_eigv e;
    const int n = sys->n;
    int rc = trike_eigv_alloc(&e, n);
    double complex *lam = rc == TRIKE_OK ? malloc((size_t)n * sizeof *lam) : NULL;
    if (rc == TRIKE_OK && !lam)
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_eigv_run(&e, n, sys->A.data, sys->A.ld, lam);
    double slow = INFINITY, fast = 0.0;
    for (int i = 0; rc == TRIKE_OK && i < n; i++) {
        double re = -creal(lam[i]), mag = cabs(lam[i]);
        if (re > 1e-9 * fmax(mag, 1.0))
            slow = fmin(slow, re);
        fast = fmax(fast, mag);
    }
    free(lam);
    trike_eigv_free(&e);
    if (rc != TRIKE_OK)
        return rc;
    double T = isfinite(slow) ? fmin(5.0 / slow, 1e4) : 10.0;
    double dt = fast > 0.0 ? 2.0 * M_PI / fast / 20.0 : T / 200.0;
    double N = ceil(T / dt) + 1.0;
    if (N < 201)
        N = 201;
    if (N > 100001)
        N = 100001;
    *t_end = T;
    *nt = (int)N;
    return TRIKE_OK;
}
