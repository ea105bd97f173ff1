/* The sweep's continuation along the grid (model/sweep_impl.h; theory.md 10.1). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cblas.h>
#include <lapacke.h>
#include "linalg/gemm_small.h"
#include "model/sweep_impl.h"

/* ---- continuation along the grid ----------------------------------------------------------
 *
 * theory.md 10.1. The grid is cut into segments of SEG = 256 speeds at fixed grid indices. Each
 * segment starts with a full eigendecomposition (dgeev: A X = X L, real X with the 2 x 2
 * blocks of complex pairs, Y = X^-1 by LU) and continues speed by speed: X and Y are predicted
 * by quadratic extrapolation from the last three speeds, Y is made the inverse of the predicted
 * X by one Newton-Schulz step, M = Y A(u) X is formed (four n^3 products in all), and in the
 * complex eigenbasis M = L + O is near-diagonal. Its eigenvalues, which are A(u)'s exactly, are
 * the diagonal plus the second-order terms sum_j O_ij O_ji / (m_ii - m_jj), with an error of
 * third order in eta = max |O_ij / (m_jj - m_ii)|: accepted when eta <= 1e-6 (then below
 * n^2 1e-18 times the gaps), after up to four Newton steps of simultaneous diagonalisation
 * X <- X (I + E), E_ij = O_ij / (m_jj - m_ii), where the prediction was poor. Otherwise (two
 * eigenvalues too close: a crossing, a real pair about to turn complex) the speed starts a new
 * chain with a full decomposition, and the serial pass matches the chains by assignment.
 * Within a chain the continuation itself keeps each branch's identity. A segment's work
 * depends only on the grid from its first index, so the result is the same for any number of
 * threads and for shards cut anywhere (trike_sweep_run_range). */

void trike_sweep_cont_free(cont *c)
{
    free(c->kind);
    for (int q = 0; q < 3; q++) {
        free(c->hx[q]);
        free(c->hy[q]);
    }
    free(c->x);
    free(c->y);
    free(c->g);
    free(c->w);
    free(c->m);
    free(c->er);
    free(c->a);
    free(c->mc);
    free(c->ec);
    free(c->dr);
    free(c->di);
    free(c->q);
    free(c->wr);
    free(c->wi);
    free(c->work);
    free(c->ipiv);
    memset(c, 0, sizeof *c);
}

int trike_sweep_cont_init(cont *c, int n)
{
    memset(c, 0, sizeof *c);
    c->n = n;
    c->ld = (n + 3) / 4 * 4;
    const size_t NN = (size_t)n * (size_t)n, LN = (size_t)c->ld * (size_t)n;
    c->kind = malloc((size_t)n * sizeof *c->kind);
    int ok = c->kind != NULL;
    for (int q = 0; q < 3; q++) {
        c->hx[q] = calloc(LN, sizeof(double));
        c->hy[q] = calloc(LN, sizeof(double));
        ok = ok && c->hx[q] && c->hy[q];
    }
    double **mats[] = {&c->x, &c->y, &c->g, &c->w, &c->m, &c->er, &c->a};
    for (size_t q = 0; q < sizeof mats / sizeof mats[0]; q++) {
        *mats[q] = calloc(LN, sizeof(double));
        ok = ok && *mats[q];
    }
    c->mc = malloc(NN * sizeof(double complex));
    c->ec = malloc(NN * sizeof(double complex));
    c->dr = malloc((size_t)n * sizeof(double));
    c->di = malloc((size_t)n * sizeof(double));
    c->q = malloc((size_t)n * sizeof(double));
    c->wr = malloc((size_t)n * sizeof(double));
    c->wi = malloc((size_t)n * sizeof(double));
    c->ipiv = malloc((size_t)n * sizeof(lapack_int));
    ok = ok && c->mc && c->ec && c->dr && c->di && c->q && c->wr && c->wi && c->ipiv;
    double q1 = 0, q2 = 0;
    if (ok) {
        lapack_int i1 = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, c->a, c->ld, c->wr,
                                           c->wi, NULL, 1, c->x, c->ld, &q1, -1);
        lapack_int i2 = LAPACKE_dgetri_work(LAPACK_COL_MAJOR, n, c->y, c->ld, c->ipiv, &q2, -1);
        ok = !i1 && !i2;
    }
    c->lwork = (lapack_int)fmax(fmax(q1, q2), 4.0 * n);
    c->work = ok ? malloc((size_t)c->lwork * sizeof(double)) : NULL;
    if (!c->work) {
        trike_sweep_cont_free(c);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

/* out = X T (n x n complex, leading dimension n): T maps the real columns [p q] of a pair to
 * [p + iq, p - iq] and leaves real columns alone */
static void to_complex_columns(const cont *c, const double *x, double complex *out)
{
    const int n = c->n, ld = c->ld;
    for (int j = 0; j < n; j++) {
        const double *p = x + (size_t)j * ld;
        double complex *v = out + (size_t)j * n;
        if (c->kind[j] == 1) {
            const double *q = p + ld;
            double complex *w = v + n;
            for (int i = 0; i < n; i++) {
                v[i] = p[i] + I * q[i];
                w[i] = p[i] - I * q[i];
            }
            j++;
        } else {
            for (int i = 0; i < n; i++)
                v[i] = p[i];
        }
    }
}

/* the chain's unit eigenvectors (chain order) from the real basis X */
void trike_sweep_cont_vectors(const cont *c, const double *x, double complex *vec)
{
    const int n = c->n;
    to_complex_columns(c, x, vec);
    for (int j = 0; j < n; j++) {
        double complex *v = vec + (size_t)j * n;
        const double nr = trike_sweep_vnorm(v, n);
        for (int i = 0; i < n; i++)
            v[i] = nr > 0.0 ? v[i] / nr : 0.0;
    }
}

static void push_history(cont *c, double u, const double *x, const double *y)
{
    const size_t NN = (size_t)c->ld * (size_t)c->n;
    double *tx = c->hx[2], *ty = c->hy[2];
    c->hx[2] = c->hx[1];
    c->hy[2] = c->hy[1];
    c->hx[1] = c->hx[0];
    c->hy[1] = c->hy[0];
    c->hx[0] = tx;
    c->hy[0] = ty;
    c->hu[2] = c->hu[1];
    c->hu[1] = c->hu[0];
    c->hu[0] = u;
    memcpy(c->hx[0], x, NN * sizeof(double));
    memcpy(c->hy[0], y, NN * sizeof(double));
    c->nh = c->nh < 3 ? c->nh + 1 : 3;
}

/* A(u) into the padded c->a */
static int load_a(cont *c, ctx *cx, double u, trike_diag *diag)
{
    const trike_mat *A;
    int rc = trike_eval_state_matrix(cx->ev, u, &A, diag);
    if (rc != TRIKE_OK)
        return rc;
    for (int j = 0; j < c->n; j++)
        for (int i = 0; i < c->n; i++)
            c->a[i + (size_t)j * c->ld] = TRIKE_MAT_AT(*A, i, j);
    return TRIKE_OK;
}

/* a chain starts at u: the full decomposition. eig (and vec if not NULL) in chain order. */
int trike_sweep_cont_start(cont *c, ctx *cx, double u, double complex *eig, double complex *vec,
                      trike_diag *diag)
{
    const int n = c->n, ld = c->ld;
    c->nh = 0;
    int rc = load_a(c, cx, u, diag);
    if (rc != TRIKE_OK)
        return rc;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, c->a, ld, c->wr, c->wi, NULL, 1, c->x,
                           ld, c->work, c->lwork) != 0)
        return TRIKE_ENOCONV;
    for (int j = 0; j < n; j++) {
        if (c->wi[j] == 0.0) {
            c->kind[j] = 0;
            eig[j] = c->wr[j];
        } else if (j + 1 < n && c->wi[j] > 0.0) {
            c->kind[j] = 1;
            c->kind[j + 1] = 2;
            eig[j] = c->wr[j] + I * c->wi[j];
            eig[j + 1] = conj(eig[j]);
            j++;
        } else {
            return TRIKE_ENOCONV;
        }
    }
    if (vec)
        trike_sweep_cont_vectors(c, c->x, vec);
    /* Y = X^-1; a singular X (a defective eigenvalue) leaves the chain at this one point */
    memcpy(c->y, c->x, (size_t)ld * n * sizeof(double));
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, c->y, ld, c->ipiv) != 0 ||
        LAPACKE_dgetri_work(LAPACK_COL_MAJOR, n, c->y, ld, c->ipiv, c->work, c->lwork) != 0)
        return TRIKE_OK;
    push_history(c, u, c->x, c->y);
    return TRIKE_OK;
}

/* Mc = T^-1 M T for the pair structure: T maps the real basis [p q] to [p + iq, p - iq] */
static void complexify(const cont *c, const double *m, double complex *mc)
{
    const int n = c->n;
    to_complex_columns(c, m, mc);
    for (int i = 0; i < n; i++) {
        if (c->kind[i] != 1)
            continue;
        for (int j = 0; j < n; j++) {
            double complex a = mc[i + (size_t)j * n], b = mc[i + 1 + (size_t)j * n];
            mc[i + (size_t)j * n] = 0.5 * (a - I * b);
            mc[i + 1 + (size_t)j * n] = 0.5 * (a + I * b);
        }
        i++;
    }
}

/* er = Re(T ec T^-1) (real by the conjugate symmetry of ec) */
static void realify(const cont *c, double complex *ec, double *er)
{
    const int n = c->n;
    for (int i = 0; i < n; i++) {
        if (c->kind[i] != 1)
            continue;
        for (int j = 0; j < n; j++) {
            double complex a = ec[i + (size_t)j * n], b = ec[i + 1 + (size_t)j * n];
            ec[i + (size_t)j * n] = a + b;
            ec[i + 1 + (size_t)j * n] = I * (a - b);
        }
        i++;
    }
    for (int j = 0; j < n; j++) {
        const double complex *zj = ec + (size_t)j * n;
        double *rj = er + (size_t)j * c->ld;
        if (c->kind[j] == 1) {
            const double complex *zq = zj + n;
            double *rq = rj + c->ld;
            for (int i = 0; i < n; i++) {
                rj[i] = creal(0.5 * (zj[i] + zq[i]));
                rq[i] = creal(0.5 * I * (zq[i] - zj[i]));
            }
            j++;
        } else {
            for (int i = 0; i < n; i++)
                rj[i] = creal(zj[i]);
        }
    }
}

/* one speed by continuation; 0 when the chain cannot continue (state unchanged). Its O(n^2)
 * loops are vectorised: an AVX2 clone where the processor has it (static: GCC 12 exports a
 * target_clones function's resolver whatever its visibility, so the extern name is a wrapper). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static int cont_step(cont *c, ctx *cx, double u, double complex *eig, int *ok, trike_diag *diag)
{
    const int n = c->n, ld = c->ld;
    const size_t NN = (size_t)ld * (size_t)n; /* the real matrices, padding included */
    *ok = 0;
    if (c->nh == 0)
        return TRIKE_OK;
    int rc = load_a(c, cx, u, diag);
    if (rc != TRIKE_OK)
        return rc;
    /* prediction: Lagrange extrapolation through the history's speeds */
    double wgt[3] = {1.0, 0.0, 0.0};
    if (c->nh >= 2) {
        int q = c->nh;
        for (int i = 0; i < q; i++) {
            double l = 1.0;
            for (int k = 0; k < q; k++)
                if (k != i)
                    l *= (u - c->hu[k]) / (c->hu[i] - c->hu[k]);
            wgt[i] = l;
        }
    }
    {
        const double w0 = wgt[0], w1 = c->nh >= 2 ? wgt[1] : 0.0, w2 = c->nh >= 3 ? wgt[2] : 0.0;
        const double *restrict x0 = c->hx[0], *restrict x1 = c->hx[c->nh >= 2 ? 1 : 0],
                     *restrict x2 = c->hx[c->nh >= 3 ? 2 : 0];
        const double *restrict y0 = c->hy[0], *restrict y1 = c->hy[c->nh >= 2 ? 1 : 0],
                     *restrict y2 = c->hy[c->nh >= 3 ? 2 : 0];
        double *restrict x = c->x, *restrict y = c->y;
        for (size_t e = 0; e < NN; e++) {
            x[e] = w0 * x0[e] + w1 * x1[e] + w2 * x2[e];
            y[e] = w0 * y0[e] + w1 * y1[e] + w2 * y2[e];
        }
    }
    for (int it = 0; it < 5; it++) {
        /* Newton-Schulz, Y <- Y (2 I - X Y), until Y is X^-1 to 1e-14: the residual
         * r = ||X Y - I||_inf squares at each step, so one step suffices once r^2 <= 1e-14 */
        for (int sch = 0; (it > 0 || c->nh >= 2) && sch < 4; sch++) {
            trike_gemm_small(n, ld, 1.0, c->x, c->y, 0.0, c->g);
            double *restrict rows = c->q, r = 0.0;
            for (int i = 0; i < n; i++)
                rows[i] = 0.0;
            for (int j = 0; j < n; j++) {
                const double *restrict gj = c->g + (size_t)j * ld;
                for (int i = 0; i < n; i++)
                    rows[i] += fabs(gj[i] - (i == j ? 1.0 : 0.0));
            }
            for (int i = 0; i < n; i++)
                r = rows[i] > r || isnan(rows[i]) ? rows[i] : r;
            if (!(r < 0.5))
                return TRIKE_OK; /* the prediction is no inverse pair: a new chain */
            if (r <= 4.0 * n * DBL_EPSILON)
                break;
            trike_gemm_small(n, ld, -1.0, c->y, c->g, 0.0, c->w);
            for (size_t e = 0; e < NN; e++)
                c->y[e] = 2.0 * c->y[e] + c->w[e];
            if (r * r <= 1e-14) /* the new residual: at most r^2, 1e-14 relative on M */
                break;
        }
        trike_gemm_small(n, ld, 1.0, c->a, c->x, 0.0, c->w);
        trike_gemm_small(n, ld, 1.0, c->y, c->w, 0.0, c->m);
        complexify(c, c->m, c->mc);
        /* E_ij = m_ij / (m_jj - m_ii) and eta^2 = max |E_ij|^2, column by column in a loop the
         * compiler vectorises (the quotients written out; 0/0 where m_ij = 0 and the gap is 0
         * fixed up afterwards: nothing to correct there) */
        for (int i = 0; i < n; i++) {
            c->dr[i] = creal(c->mc[i + (size_t)i * n]);
            c->di[i] = cimag(c->mc[i + (size_t)i * n]);
        }
        double eta2 = 0.0;
        for (int j = 0; j < n; j++) {
            const double djr = c->dr[j], dji = c->di[j];
            const double complex *restrict mj = c->mc + (size_t)j * n;
            double complex *restrict ej = c->ec + (size_t)j * n;
            double *restrict q = c->q;
            const double *restrict dr = c->dr, *restrict di = c->di;
            for (int i = 0; i < n; i++) {
                const double ar = creal(mj[i]), ai = cimag(mj[i]);
                const double gr = djr - dr[i], gi = dji - di[i];
                const double inv = 1.0 / (gr * gr + gi * gi);
                ej[i] = (ar * gr + ai * gi) * inv + I * ((ai * gr - ar * gi) * inv);
                q[i] = (ar * ar + ai * ai) * inv;
            }
            ej[j] = 0.0;
            q[j] = 0.0;
            for (int i = 0; i < n; i++) {
                if (isnan(q[i]) && mj[i] == 0.0) { /* an exactly repeated, uncoupled pair */
                    ej[i] = 0.0;
                    q[i] = 0.0;
                }
                eta2 = q[i] > eta2 || isnan(q[i]) ? q[i] : eta2;
            }
        }
        if (!(eta2 <= 0.04))
            return TRIKE_OK; /* not close to diagonal (eta > 0.2): a new chain */
        const int accept = eta2 <= 1e-12; /* eta <= 1e-6 */
        if (accept) {
            for (int i = 0; i < n; i++) {
                if (c->kind[i] == 2) {
                    eig[i] = conj(eig[i - 1]);
                    continue;
                }
                double complex mii = c->mc[i + (size_t)i * n], s2 = 0.0;
                for (int j = 0; j < n; j++)
                    if (j != i)
                        s2 += c->mc[i + (size_t)j * n] * c->ec[j + (size_t)i * n];
                /* ec[j][i] = m_ji / (m_ii - m_jj): the second-order term m_ij m_ji / (m_ii - m_jj) */
                eig[i] = c->kind[i] == 0 ? creal(mii + s2) : mii + s2;
            }
        }
        /* X <- X (I + E), Y <- (I - E) Y (then X Y = I - X E^2 Y). When the step is accepted
         * with eta below 1e-9, Y is left the inverse of the X before the step: off by
         * about cond(X) eta, which the Newton-Schulz step at the next speed removes in one
         * step (each stored Y is within its own eta of the exact inverse, so nothing
         * accumulates), and the product (I - E) Y is saved. */
        realify(c, c->ec, c->er);
        trike_gemm_small(n, ld, 1.0, c->x, c->er, 0.0, c->w);
        const int keep_y = accept && eta2 <= 1e-18;
        if (!keep_y)
            trike_gemm_small(n, ld, 1.0, c->er, c->y, 0.0, c->g);
        for (size_t e = 0; e < NN; e++) {
            c->x[e] += c->w[e];
            if (!keep_y)
                c->y[e] -= c->g[e];
        }
        if (accept) {
            push_history(c, u, c->x, c->y);
            *ok = 1;
            return TRIKE_OK;
        }
    }
    return TRIKE_OK;
}

int trike_sweep_cont_step(cont *c, ctx *cx, double u, double complex *eig, int *ok, trike_diag *diag)
{
    return cont_step(c, cx, u, eig, ok, diag);
}
