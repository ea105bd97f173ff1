/* Eigenvalues over speed tracked into branches, and critical speeds (trike/sweep.h;
 * theory.md section 10). */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cblas.h>
#include <lapacke.h>
#include "linalg/assign.h"
#include "lti/sweep_store.h"
#include "lti/tmpfile.h"
#include "trike/io.h"
#include "trike/modal.h"
#include "trike/sweep.h"

const char *trike_critical_kind_name(trike_critical_kind kind)
{
    switch (kind) {
    case TRIKE_CRIT_DESTABILISING:
        return "destabilising";
    case TRIKE_CRIT_STABILISING:
        return "stabilising";
    case TRIKE_CRIT_REAL_TO_COMPLEX:
        return "real to complex";
    case TRIKE_CRIT_COMPLEX_TO_REAL:
        return "complex to real";
    }
    return "?";
}

/* one thread's workspace */
typedef struct ctx {
    const trike_model *model;
    int n;
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
} ctx;

static void ctx_free(ctx *c)
{
    trike_eval_free(c->ev);
    trike_modal_ws_free(c->ws);
    trike_modes_free(&c->modes);
}

static int ctx_init(ctx *c, const trike_model *md)
{
    memset(c, 0, sizeof *c);
    c->model = md;
    c->n = trike_model_nstates(md);
    int rc = trike_eval_alloc(md, &c->ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&c->ws, c->n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&c->modes, c->n, c->n);
    if (rc != TRIKE_OK)
        ctx_free(c);
    return rc;
}

/* the n eigenvalues at u (each member of a pair separately) with unit right eigenvectors */
static int point(ctx *c, double u, double complex *eig, double complex *vec, trike_diag *diag)
{
    const trike_mat *A;
    int rc = trike_eval_state_matrix(c->ev, u, &A, diag);
    if (rc == TRIKE_OK)
        rc = trike_modal(A, vec ? TRIKE_MODAL_NO_COND : TRIKE_MODAL_VALUES_ONLY, &c->modes, c->ws);
    if (rc != TRIKE_OK)
        return rc;
    const int n = c->n;
    int k = 0;
    for (int m = 0; m < c->modes.count && k < n; m++) {
        const trike_mode *md = &c->modes.mode[m];
        for (int member = 0; member < (md->oscillatory ? 2 : 1) && k < n; member++, k++) {
            eig[k] = member ? conj(md->eigenvalue) : md->eigenvalue;
            if (vec) {
                double nr = 0.0;
                for (int i = 0; i < n; i++)
                    nr = hypot(nr, cabs(md->shape[i]));
                for (int i = 0; i < n; i++) {
                    double complex x = nr > 0 ? md->shape[i] / nr : 0.0;
                    vec[(size_t)k * n + i] = member ? conj(x) : x;
                }
            }
        }
    }
    return TRIKE_OK;
}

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

enum { SEG = 256 };

typedef struct cont {
    int n, nh;               /* nh: speeds in the history (0: the next point starts a chain) */
    int ld;                  /* leading dimension of the real n x n matrices: n rounded up to
                                a multiple of 4, the padding rows kept zero (for the kernel) */
    int *kind;               /* per column of X: 0 real, 1 first (p) and 2 second (q) of a pair */
    double *hx[3], *hy[3];   /* history: X and Y at the last three speeds, newest first */
    double hu[3];
    double *x, *y, *g, *w, *m, *er, *a; /* n x n scratch */
    double complex *mc, *ec;
    double *dr, *di, *q;     /* n: the diagonal of mc, |E_ij|^2 of one column */
    double *wr, *wi, *work;
    lapack_int lwork, *ipiv;
} cont;

static void cont_free(cont *c)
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

static int cont_init(cont *c, int n)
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
        cont_free(c);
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
static void cont_vectors(const cont *c, const double *x, double complex *vec)
{
    const int n = c->n;
    to_complex_columns(c, x, vec);
    for (int j = 0; j < n; j++) {
        double complex *v = vec + (size_t)j * n;
        double nr = 0.0;
        for (int i = 0; i < n; i++)
            nr = hypot(nr, cabs(v[i]));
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
static int cont_start(cont *c, ctx *cx, double u, double complex *eig, double complex *vec,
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
        cont_vectors(c, c->x, vec);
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

/* C = alpha A B + beta C for n x n matrices with leading dimension ld, a multiple of 4 whose
 * padding rows are zero. For the small n of vehicle models a register-blocked kernel (8 x 4
 * blocks of C in AVX2 registers) beats a BLAS call, whose set-up and thread checks cost as
 * much as the 2 n^3 flops at n = 17 (0.65 against 1.05 us); without AVX2, or beyond n = 64,
 * BLAS. */
typedef double v4d __attribute__((vector_size(32)));
#define LD4(d, p) memcpy(&(d), (p), sizeof(v4d))
#define OUT4(cp, acc)                                                                             \
    do {                                                                                          \
        v4d o_ = alpha * (acc);                                                                   \
        if (beta != 0.0) {                                                                        \
            v4d c_;                                                                               \
            LD4(c_, (cp));                                                                        \
            o_ += beta * c_;                                                                      \
        }                                                                                         \
        memcpy((cp), &o_, sizeof(v4d));                                                           \
    } while (0)

#if defined(__GNUC__) && defined(__x86_64__)
#define HAVE_KERNEL 1
__attribute__((target("arch=x86-64-v3"))) static void
gemm_kernel(int n, int ld, double alpha, const double *restrict A, const double *restrict B,
            double beta, double *restrict C)
{
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        const double *b0 = B + (size_t)j * ld, *b1 = b0 + ld, *b2 = b1 + ld, *b3 = b2 + ld;
        double *c0 = C + (size_t)j * ld, *c1 = c0 + ld, *c2 = c1 + ld, *c3 = c2 + ld;
        int i = 0;
        for (; i + 8 <= ld; i += 8) {
            v4d s00 = {0}, s01 = {0}, s10 = {0}, s11 = {0}, s20 = {0}, s21 = {0}, s30 = {0},
                s31 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0, a1;
                LD4(a0, A + (size_t)k * ld + i);
                LD4(a1, A + (size_t)k * ld + i + 4);
                const double x0 = b0[k], x1 = b1[k], x2 = b2[k], x3 = b3[k];
                s00 += a0 * x0;
                s01 += a1 * x0;
                s10 += a0 * x1;
                s11 += a1 * x1;
                s20 += a0 * x2;
                s21 += a1 * x2;
                s30 += a0 * x3;
                s31 += a1 * x3;
            }
            OUT4(c0 + i, s00);
            OUT4(c0 + i + 4, s01);
            OUT4(c1 + i, s10);
            OUT4(c1 + i + 4, s11);
            OUT4(c2 + i, s20);
            OUT4(c2 + i + 4, s21);
            OUT4(c3 + i, s30);
            OUT4(c3 + i + 4, s31);
        }
        for (; i < ld; i += 4) {
            v4d s0 = {0}, s1 = {0}, s2 = {0}, s3 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0;
                LD4(a0, A + (size_t)k * ld + i);
                s0 += a0 * b0[k];
                s1 += a0 * b1[k];
                s2 += a0 * b2[k];
                s3 += a0 * b3[k];
            }
            OUT4(c0 + i, s0);
            OUT4(c1 + i, s1);
            OUT4(c2 + i, s2);
            OUT4(c3 + i, s3);
        }
    }
    for (; j < n; j++) {
        const double *b0 = B + (size_t)j * ld;
        double *c0 = C + (size_t)j * ld;
        for (int i = 0; i < ld; i += 4) {
            v4d s0 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0;
                LD4(a0, A + (size_t)k * ld + i);
                s0 += a0 * b0[k];
            }
            OUT4(c0 + i, s0);
        }
    }
}
#endif

static void gemm(int n, int ld, double alpha, const double *A, const double *B, double beta,
                 double *C)
{
#ifdef HAVE_KERNEL
    if (n <= 64 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        gemm_kernel(n, ld, alpha, A, B, beta, C);
        return;
    }
#endif
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, alpha, A, ld, B, ld, beta, C,
                ld);
}

/* one speed by continuation; 0 when the chain cannot continue (state unchanged). Its O(n^2)
 * loops are vectorised: an AVX2 clone where the processor has it. */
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
            gemm(n, ld, 1.0, c->x, c->y, 0.0, c->g);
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
            gemm(n, ld, -1.0, c->y, c->g, 0.0, c->w);
            for (size_t e = 0; e < NN; e++)
                c->y[e] = 2.0 * c->y[e] + c->w[e];
            if (r * r <= 1e-14) /* the new residual: at most r^2, 1e-14 relative on M */
                break;
        }
        gemm(n, ld, 1.0, c->a, c->x, 0.0, c->w);
        gemm(n, ld, 1.0, c->y, c->w, 0.0, c->m);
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
        gemm(n, ld, 1.0, c->x, c->er, 0.0, c->w);
        const int keep_y = accept && eta2 <= 1e-18;
        if (!keep_y)
            gemm(n, ld, 1.0, c->er, c->y, 0.0, c->g);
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

/* ---- the grid, in parallel ---------------------------------------------------------------- */

typedef struct job {
    ctx c;
    cont k;
    const double *u;
    int c0, last, nseg, id;
    atomic_int *next;      /* the next segment to take: dynamic, for balance; a segment's
                              result does not depend on which thread computes it */
    int *owner;            /* per segment: the job that computed it (whose pool holds its vectors) */
    double complex *eig;   /* per point, chain order */
    char *start;           /* 1 where a chain starts */
    long *vs, *ve;         /* per point: offset of the start/end eigenvectors in this job's pool */
    double complex *pool;
    long npool, cap;
    int rc;
    trike_diag diag;
} job;

static long pool_add(job *j)
{
    const size_t NN = (size_t)j->c.n * (size_t)j->c.n;
    if (j->npool == j->cap) {
        long cap = j->cap ? 2 * j->cap : 8;
        double complex *p = realloc(j->pool, (size_t)cap * NN * sizeof *p);
        if (!p)
            return -1;
        j->pool = p;
        j->cap = cap;
    }
    return j->npool++;
}

static int run_segment(job *j, int s0, int s1)
{
    const int n = j->c.n;
    const size_t NN = (size_t)n * (size_t)n;
    for (int k = s0; k <= s1; k++) {
        double complex *e = j->eig + (size_t)(k - j->c0) * n;
        int ok = 0, rc = TRIKE_OK;
        if (k > s0)
            rc = cont_step(&j->k, &j->c, j->u[k], e, &ok, &j->diag);
        if (rc != TRIKE_OK)
            return rc;
        if (!ok) {
            if (k > s0 && j->ve[k - 1 - j->c0] < 0) { /* the previous chain ends at k - 1 */
                long off = pool_add(j);
                if (off < 0)
                    return TRIKE_ENOMEM;
                cont_vectors(&j->k, j->k.hx[0], j->pool + (size_t)off * NN);
                j->ve[k - 1 - j->c0] = off;
            }
            long off = pool_add(j);
            if (off < 0)
                return TRIKE_ENOMEM;
            rc = cont_start(&j->k, &j->c, j->u[k], e, j->pool + (size_t)off * NN, &j->diag);
            if (rc != TRIKE_OK)
                return rc;
            j->start[k - j->c0] = 1;
            j->vs[k - j->c0] = off;
            if (j->k.nh == 0) /* no inverse: the chain is this point alone */
                j->ve[k - j->c0] = off;
        }
    }
    if (j->ve[s1 - j->c0] < 0) {
        long off = pool_add(j);
        if (off < 0)
            return TRIKE_ENOMEM;
        cont_vectors(&j->k, j->k.hx[0], j->pool + (size_t)off * NN);
        j->ve[s1 - j->c0] = off;
    }
    return TRIKE_OK;
}

static void *run_job(void *arg)
{
    job *j = arg;
    while (j->rc == TRIKE_OK) {
        int s = atomic_fetch_add(j->next, 1);
        if (s >= j->nseg)
            break;
        j->owner[s] = j->id;
        int s0 = j->c0 + s * SEG, s1 = s0 + SEG - 1;
        if (s1 > j->last)
            s1 = j->last;
        j->rc = run_segment(j, s0, s1);
    }
    return NULL;
}

/* ---- tracking with refinement ------------------------------------------------------------- */

typedef struct track {
    ctx *c;
    int n, max_refine;
    long npts, cap;              /* points tracked; room in u, eig (memory mode) */
    double *u;                   /* memory mode: every tracked point, branch-ordered */
    double complex *eig;
    trike_sweep_store *store;    /* or (spooled) the store */
    double last_u;               /* the last tracked point, branch-ordered */
    double complex *last, *next; /* n each: the last point and the one being pushed */
    double complex *lastvec;     /* the last point's eigenvectors, branch-ordered */
    double *cost, *wd;
    int *perm, *wi;
    double complex *tmp_eig, *tmp_vec; /* scratch for midpoints: (max_refine + 1) levels */
    double complex *buf;         /* n: the critical speeds' root finding */
    double rtol;
    int ncrit, critcap;
    trike_critical *crit;        /* found as the points are tracked, labelled at the end */
    trike_diag *diag;
} track;

static int track_init(track *t, ctx *c, int n, int max_refine, double rtol, long cap, int spool, trike_diag *diag)
{
    memset(t, 0, sizeof *t);
    t->c = c;
    t->n = n;
    t->max_refine = max_refine;
    t->rtol = rtol;
    t->diag = diag;
    int rc = TRIKE_OK;
    if (spool)
        rc = trike_sweep_store_open(&t->store, n);
    else {
        t->cap = cap;
        t->u = malloc((size_t)cap * sizeof *t->u);
        t->eig = malloc((size_t)cap * n * sizeof *t->eig);
        if (!t->u || !t->eig)
            rc = TRIKE_ENOMEM;
    }
    t->last = malloc((size_t)n * sizeof *t->last);
    t->next = malloc((size_t)n * sizeof *t->next);
    t->lastvec = malloc((size_t)n * n * sizeof *t->lastvec);
    t->cost = malloc((size_t)n * n * sizeof *t->cost);
    t->wd = malloc(4 * ((size_t)n + 1) * sizeof *t->wd);
    t->perm = malloc((size_t)n * sizeof *t->perm);
    t->wi = malloc(3 * ((size_t)n + 1) * sizeof *t->wi);
    t->tmp_eig = malloc(((size_t)max_refine + 1) * n * sizeof *t->tmp_eig);
    t->tmp_vec = malloc(((size_t)max_refine + 1) * n * n * sizeof *t->tmp_vec);
    t->buf = malloc((size_t)n * sizeof *t->buf);
    if (rc == TRIKE_OK && (!t->last || !t->next || !t->lastvec || !t->cost || !t->wd || !t->perm || !t->wi ||
                           !t->tmp_eig || !t->tmp_vec || !t->buf))
        rc = TRIKE_ENOMEM;
    return rc;
}

static void track_free(track *t)
{
    free(t->u);
    free(t->eig);
    trike_sweep_store_close(t->store);
    free(t->last);
    free(t->next);
    free(t->lastvec);
    free(t->cost);
    free(t->wd);
    free(t->perm);
    free(t->wi);
    free(t->tmp_eig);
    free(t->tmp_vec);
    free(t->buf);
    free(t->crit);
    memset(t, 0, sizeof *t);
}

static int criticals(track *t, double u0, const double complex *e0, double u1, const double complex *e1);

static int push(track *t, double u, const double complex *eig, const double complex *vec, const int *perm)
{
    const int n = t->n;
    for (int b = 0; b < n; b++) {
        int j = perm ? perm[b] : b;
        t->next[b] = eig[j];
        if (vec)
            memcpy(t->lastvec + (size_t)b * n, vec + (size_t)j * n, (size_t)n * sizeof *vec);
    }
    int rc = t->npts > 0 ? criticals(t, t->last_u, t->last, u, t->next) : TRIKE_OK;
    if (rc != TRIKE_OK)
        return rc;
    if (t->store) {
        rc = trike_sweep_store_push(t->store, u, t->next);
        if (rc != TRIKE_OK)
            return rc;
    } else {
        if (t->npts == t->cap) {
            long cap = 2 * t->cap;
            double *u2 = realloc(t->u, (size_t)cap * sizeof *u2);
            if (!u2)
                return TRIKE_ENOMEM;
            t->u = u2;
            double complex *e2 = realloc(t->eig, (size_t)cap * n * sizeof *e2);
            if (!e2)
                return TRIKE_ENOMEM;
            t->eig = e2;
            t->cap = cap;
        }
        t->u[t->npts] = u;
        memcpy(t->eig + (size_t)t->npts * n, t->next, (size_t)n * sizeof *t->next);
    }
    double complex *sw = t->last;
    t->last = t->next;
    t->next = sw;
    t->last_u = u;
    t->npts++;
    return TRIKE_OK;
}

/* matches the last tracked point with the raw point (u, eig, vec), refining as needed */
static int match(track *t, double u, const double complex *eig, const double complex *vec, int depth)
{
    const int n = t->n;
    const double complex *pe = t->last, *pv = t->lastvec;
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, fmax(cabs(pe[i]), cabs(eig[i])));
    scale = fmax(scale, DBL_MIN);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double complex dot = 0.0;
            for (int q = 0; q < n; q++)
                dot += conj(pv[(size_t)i * n + q]) * vec[(size_t)j * n + q];
            double mac = creal(dot * conj(dot));
            t->cost[(size_t)i * n + j] = cabs(pe[i] - eig[j]) / scale + 0.05 * (1.0 - mac);
        }
    trike_assign(t->cost, n, t->perm, t->wd, t->wi);
    /* Two real branches that merge into a conjugate pair (or a pair that splits into two real
     * eigenvalues) are equally close to both members: the assignment is a tie, decided by
     * rounding. A convention makes it reproducible: the lower (more negative) real branch
     * continues as the member with Im > 0, which reports the transition (criticals), and
     * the member with Im > 0 continues as the lower real branch. */
    for (int b1 = 0; b1 < n; b1++)
        for (int b2 = b1 + 1; b2 < n; b2++) {
            double complex p1 = pe[b1], p2 = pe[b2], e1 = eig[t->perm[b1]], e2 = eig[t->perm[b2]];
            int swap = 0;
            if (cimag(p1) == 0.0 && cimag(p2) == 0.0 && cimag(e1) != 0.0 && e1 == conj(e2))
                swap = (creal(p1) < creal(p2)) != (cimag(e1) > 0.0) && creal(p1) != creal(p2);
            else if (cimag(e1) == 0.0 && cimag(e2) == 0.0 && cimag(p1) != 0.0 && p1 == conj(p2))
                swap = (cimag(p1) > 0.0) != (creal(e1) < creal(e2)) && creal(e1) != creal(e2);
            if (swap) {
                int q = t->perm[b1];
                t->perm[b1] = t->perm[b2];
                t->perm[b2] = q;
            }
        }
    int refine = 0;
    for (int i = 0; i < n && !refine; i++) {
        double c1 = t->cost[(size_t)i * n + t->perm[i]], c2 = INFINITY, gap = INFINITY;
        for (int j = 0; j < n; j++)
            if (j != t->perm[i])
                c2 = fmin(c2, t->cost[(size_t)i * n + j]);
        for (int j = 0; j < n; j++)
            if (j != i && pe[j] != conj(pe[i]))
                gap = fmin(gap, cabs(pe[i] - pe[j]));
        double move = cabs(pe[i] - eig[t->perm[i]]);
        if (c2 - c1 < 0.25 * c1 || move > 0.5 * gap)
            refine = 1;
    }
    double ulast = t->last_u;
    if (refine && depth < t->max_refine && (u - ulast) > 1e-9 * fmax(fabs(u), 1.0)) {
        double um = 0.5 * (ulast + u);
        double complex *me = t->tmp_eig + (size_t)depth * n, *mv = t->tmp_vec + (size_t)depth * n * n;
        int rc = point(t->c, um, me, mv, t->diag);
        if (rc == TRIKE_OK) rc = match(t, um, me, mv, depth + 1);
        if (rc == TRIKE_OK) rc = match(t, u, eig, vec, depth + 1);
        return rc;
    }
    return push(t, u, eig, vec, t->perm);
}

/* ---- critical speeds ----------------------------------------------------------------------- */

/* the eigenvalue at u nearest to the guess g */
static int nearest(ctx *c, double u, double complex g, double complex *out, double complex *buf)
{
    int rc = point(c, u, buf, NULL, NULL);
    if (rc != TRIKE_OK)
        return rc;
    int best = 0;
    for (int i = 1; i < c->n; i++)
        if (cabs(buf[i] - g) < cabs(buf[best] - g))
            best = i;
    *out = buf[best];
    return TRIKE_OK;
}

static int add_crit(track *t, int b, trike_critical_kind kind, double u, double complex lam)
{
    if (t->ncrit == t->critcap) { /* as many as there are: no cap */
        int cap = t->critcap ? 2 * t->critcap : 16;
        trike_critical *c = realloc(t->crit, (size_t)cap * sizeof *c);
        if (!c)
            return TRIKE_ENOMEM;
        t->crit = c;
        t->critcap = cap;
    }
    trike_critical *c = &t->crit[t->ncrit++];
    memset(c, 0, sizeof *c);
    c->branch = b;
    c->kind = kind;
    c->speed = u;
    c->eigenvalue = lam;
    return TRIKE_OK;
}

/* the critical speeds between two consecutive tracked points (branch-ordered eigenvalues e0
   at u0, e1 at u1) */
static int criticals(track *t, double u0, const double complex *e0, double u1, const double complex *e1)
{
    ctx *c = t->c;
    const double rtol = t->rtol;
    double complex *buf = t->buf;
    for (int b = 0; b < t->n; b++) {
        double complex l0 = e0[b], l1 = e1[b];
        int rc = TRIKE_OK;
        /* real part through zero (one member of a pair reports) */
        if (creal(l0) * creal(l1) < 0.0 && !(cimag(l0) < 0.0 && cimag(l1) < 0.0)) {
            double a = u0, fa = creal(l0), bb = u1, fb = creal(l1);
            double complex la = l0, lb = l1, lm = l0;
            int side = 0;
            double um = a;
            for (int it = 0; it < 200; it++) { /* Illinois (regula falsi, Dowell & Jarratt 1971) */
                um = (a * fb - bb * fa) / (fb - fa);
                rc = nearest(c, um, la + (lb - la) * (um - a) / (bb - a + 1e-300), &lm, buf);
                if (rc != TRIKE_OK)
                    return rc;
                double fm = creal(lm);
                if (fm == 0.0 || fabs(bb - a) <= rtol * fabs(um))
                    break;
                if ((fm < 0.0) == (fa < 0.0)) {
                    a = um;
                    fa = fm;
                    la = lm;
                    if (side == -1)
                        fb *= 0.5;
                    side = -1;
                } else {
                    bb = um;
                    fb = fm;
                    lb = lm;
                    if (side == 1)
                        fa *= 0.5;
                    side = 1;
                }
                if (fabs(bb - a) <= rtol * fabs(um))
                    break;
            }
            rc = add_crit(t, b, creal(l0) < 0.0 ? TRIKE_CRIT_DESTABILISING : TRIKE_CRIT_STABILISING, um, lm);
        }
        /* real <-> complex: reported by the member with Im > 0 */
        int r0 = cimag(l0) == 0.0, r1 = cimag(l1) == 0.0;
        if (rc == TRIKE_OK && r0 != r1 && (r0 ? cimag(l1) > 0.0 : cimag(l0) > 0.0)) {
            double a = u0, bb = u1;
            double complex lr = r0 ? l0 : l1, lc = r0 ? l1 : l0, lm = lc;
            while (fabs(bb - a) > rtol * fmax(fabs(a), fabs(bb))) {
                double um = 0.5 * (a + bb);
                rc = nearest(c, um, 0.5 * (lr + lc), &lm, buf);
                if (rc != TRIKE_OK)
                    return rc;
                int real = cimag(lm) == 0.0;
                if (real == r0)
                    a = um;
                else
                    bb = um;
            }
            rc = add_crit(t, b, r0 ? TRIKE_CRIT_REAL_TO_COMPLEX : TRIKE_CRIT_COMPLEX_TO_REAL, 0.5 * (a + bb), lm);
        }
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

/* labels: each branch named as its mode at the tracked point nearest the nominal speed (the
   middle point without one); the speeds are read in blocks, so a spooled sweep is not loaded */
static int label_branches(ctx *c, const trike_model *model, trike_sweep *out, trike_diag *diag)
{
    const int n = out->n;
    double unom, ub = 0.0, blk[512];
    int has = trike_model_speed(model, &unom);
    int kb = 0, rc = TRIKE_OK;
    for (int k0 = 0; has && rc == TRIKE_OK && k0 < out->npts; k0 += 512) {
        const int m = out->npts - k0 < 512 ? out->npts - k0 : 512;
        rc = trike_sweep_points(out, k0, m, blk, NULL);
        if (k0 == 0 && rc == TRIKE_OK)
            ub = blk[0];
        for (int k = 0; rc == TRIKE_OK && k < m; k++)
            if (fabs(blk[k] - unom) < fabs(ub - unom)) {
                kb = k0 + k;
                ub = blk[k];
            }
    }
    if (!has)
        kb = out->npts / 2;
    double complex *at = malloc((size_t)n * sizeof *at);
    if (rc == TRIKE_OK) rc = at ? trike_sweep_points(out, kb, 1, &ub, at) : TRIKE_ENOMEM;
    const trike_ss *sys;
    if (rc == TRIKE_OK) rc = trike_eval_at(c->ev, ub, &sys, diag);
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &c->modes, c->ws);
    trike_label *labels = rc == TRIKE_OK ? calloc((size_t)c->modes.count + 1, sizeof *labels) : NULL;
    if (rc == TRIKE_OK) rc = labels ? trike_model_label_modes(model, ub, &c->modes, labels) : TRIKE_ENOMEM;
    for (int b = 0; rc == TRIKE_OK && b < n; b++) {
        double complex lam = at[b];
        double complex key = cimag(lam) < 0 ? conj(lam) : lam;
        int best = 0;
        for (int m = 1; m < c->modes.count; m++)
            if (cabs(c->modes.mode[m].eigenvalue - key) < cabs(c->modes.mode[best].eigenvalue - key))
                best = m;
        snprintf(out->label[b], sizeof out->label[b], "%s", labels[best]);
    }
    free(labels);
    free(at);
    for (int i = 0; i < out->ncrit; i++)
        snprintf(out->crit[i].label, sizeof out->crit[i].label, "%s", out->label[out->crit[i].branch]);
    return rc;
}

/* ---- the driver ---------------------------------------------------------------------------- */

static int crit_order(const void *pa, const void *pb)
{
    const trike_critical *a = pa, *b = pb;
    if (a->speed != b->speed)
        return a->speed < b->speed ? -1 : 1;
    return (a->branch > b->branch) - (a->branch < b->branch);
}

void trike_sweep_sort_criticals(trike_sweep *sw)
{
    qsort(sw->crit, (size_t)sw->ncrit, sizeof *sw->crit, crit_order);
}

void trike_sweep_free(trike_sweep *sw)
{
    if (!sw)
        return;
    free(sw->speeds);
    free(sw->eig);
    free(sw->label);
    free(sw->crit);
    trike_sweep_store_close(sw->store);
    memset(sw, 0, sizeof *sw);
}

/* Segments per window: the grid is computed a window at a time (its segments in parallel),
   tracked, and let go, so that memory does not grow with the number of speeds. A window holds
   about 4 MB of eigenvalues, and from 2 to 16 segments per thread: the threads wait for each
   other at a window's end, for up to a segment each. */
static int window_segments(int n, int T, int nseg)
{
    long w = (4L << 20) / ((long)SEG * n * (long)sizeof(double complex));
    if (w > 16L * T)
        w = 16L * T;
    if (w < 2L * T)
        w = 2L * T;
    return w < nseg ? (int)w : nseg;
}

/* runs the window's segments [w0, w1) (of the grid from c0) on the T jobs */
static int run_window(job *jobs, int T, int wbase, int last, int nseg, trike_diag *diag)
{
    atomic_int next;
    atomic_init(&next, 0);
    for (int t = 0; t < T; t++) {
        jobs[t].c0 = wbase;
        jobs[t].last = last;
        jobs[t].nseg = nseg;
        jobs[t].next = &next;
        jobs[t].npool = 0;
        jobs[t].rc = TRIKE_OK;
    }
    pthread_t th[64];
    int made = 0;
    for (int t = 1; t < T; t++)
        if (pthread_create(&th[t], NULL, run_job, &jobs[t]) == 0)
            made = t;
        else
            break;
    run_job(&jobs[0]);
    for (int t = 1; t <= made; t++)
        pthread_join(th[t], NULL);
    for (int t = made + 1; t < T; t++) /* threads that could not start: run here */
        run_job(&jobs[t]);
    for (int t = 0; t < T; t++)
        if (jobs[t].rc != TRIKE_OK) {
            if (diag)
                *diag = jobs[t].diag;
            return jobs[t].rc;
        }
    return TRIKE_OK;
}

int trike_sweep_run_range(const trike_model *model, const double *speeds, int ns, int first,
                          int last, const trike_sweep_opts *opts, trike_sweep *out,
                          trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_sweep_opts o = {1, 10, 1e-12, 0};
    if (opts) {
        o = *opts;
        if (o.threads < 1)
            o.threads = 1;
        if (o.max_refine < 0 || o.max_refine > 30)
            o.max_refine = 10;
        if (!(o.rtol > 0.0))
            o.rtol = 1e-12;
    }
    if (ns < 1 || first < 0 || last >= ns || first > last)
        return TRIKE_EINVAL;
    for (int k = 0; k < ns; k++)
        if (!isfinite(speeds[k]) || (k > 0 && !(speeds[k] > speeds[k - 1])))
            return TRIKE_EINVAL;
    const int n = trike_model_nstates(model);
    /* the segments that cover [first, last], from the segment boundary at or before first */
    const int c0 = first / SEG * SEG, np = last - c0 + 1, nseg = (np + SEG - 1) / SEG;
    int T = o.threads > nseg ? nseg : o.threads;
    if (T > 64)
        T = 64;
    const int wseg = window_segments(n, T, nseg), wpts = wseg * SEG;
    const size_t NN = (size_t)n * (size_t)n;
    job *jobs = calloc((size_t)T, sizeof *jobs);
    double complex *geig = malloc((size_t)wpts * n * sizeof *geig), *carry = malloc(NN * sizeof *carry);
    char *start = calloc((size_t)wpts, 1);
    long *vs = malloc((size_t)wpts * sizeof *vs), *ve = malloc((size_t)wpts * sizeof *ve);
    int *owner = malloc((size_t)wseg * sizeof *owner), *cur = malloc((size_t)n * sizeof *cur);
    int rc = jobs && geig && carry && start && vs && ve && owner && cur ? TRIKE_OK : TRIKE_ENOMEM;
    int started = 0;
    for (int t = 0; rc == TRIKE_OK && t < T; t++) {
        rc = ctx_init(&jobs[t].c, model);
        if (rc == TRIKE_OK) {
            rc = cont_init(&jobs[t].k, n);
            if (rc != TRIKE_OK)
                ctx_free(&jobs[t].c);
        }
        if (rc == TRIKE_OK)
            started++;
        jobs[t].u = speeds;
        jobs[t].id = t;
        jobs[t].owner = owner;
        jobs[t].eig = geig;
        jobs[t].start = start;
        jobs[t].vs = vs;
        jobs[t].ve = ve;
    }
    /* tracking (serial, deterministic): within a chain the continuation keeps the order; chains
     * are joined by assignment */
    track tr;
    memset(&tr, 0, sizeof tr);
    if (rc == TRIKE_OK) {
        const long cap = last - first + 1 + (last - first + 1) / 64 + 64; /* room for refinement */
        rc = track_init(&tr, &jobs[0].c, n, o.max_refine, o.rtol, cap, o.spool, diag);
    }
    for (int b = 0; rc == TRIKE_OK && b < n; b++)
        cur[b] = b;
    for (int wbase = c0; rc == TRIKE_OK && wbase <= last; wbase += wpts) {
        const int wlast = wbase + wpts - 1 < last ? wbase + wpts - 1 : last;
        memset(start, 0, (size_t)wpts);
        for (int k = 0; k < wpts; k++)
            vs[k] = ve[k] = -1;
        rc = run_window(jobs, T, wbase, last, (wlast - wbase) / SEG + 1, diag);
        for (int k = wbase > first ? wbase : first; rc == TRIKE_OK && k <= wlast; k++) {
            const int i = k - wbase;
            const double complex *e = geig + (size_t)i * n;
            if (k == first || !start[i]) {
                rc = push(&tr, speeds[k], e, NULL, cur);
                continue;
            }
            /* a new chain: the previous one's end vectors, in branch order, then assignment */
            const double complex *pv = i == 0 ? carry : jobs[owner[(i - 1) / SEG]].pool + (size_t)ve[i - 1] * NN;
            for (int b = 0; b < n; b++)
                memcpy(tr.lastvec + (size_t)b * n, pv + (size_t)cur[b] * n, (size_t)n * sizeof *pv);
            rc = match(&tr, speeds[k], e, jobs[owner[i / SEG]].pool + (size_t)vs[i] * NN, 0);
            if (rc == TRIKE_OK)
                memcpy(cur, tr.perm, (size_t)n * sizeof *cur);
        }
        if (rc == TRIKE_OK) /* the window's last chain end, for the next window's first point */
            memcpy(carry, jobs[owner[(wlast - wbase) / SEG]].pool + (size_t)ve[wlast - wbase] * NN, NN * sizeof *carry);
    }
    if (rc == TRIKE_OK) {
        out->n = n;
        out->npts = (int)tr.npts;
        out->speeds = tr.u;
        out->eig = tr.eig;
        out->store = tr.store;
        out->crit = tr.crit ? tr.crit : calloc(1, sizeof *out->crit);
        out->ncrit = tr.ncrit;
        tr.u = NULL;
        tr.eig = NULL;
        tr.store = NULL;
        tr.crit = NULL;
        out->label = calloc((size_t)n, sizeof *out->label);
        if (!out->label || !out->crit)
            rc = TRIKE_ENOMEM;
    }
    if (rc == TRIKE_OK)
        rc = label_branches(&jobs[0].c, model, out, diag);
    if (rc == TRIKE_OK)
        trike_sweep_sort_criticals(out);
    if (rc == TRIKE_EIO && diag && !diag->message[0])
        snprintf(diag->message, sizeof diag->message, "cannot write the sweep's points to a temporary file in %s",
                 trike_tmpdir());
    track_free(&tr);
    for (int t = 0; t < started; t++) {
        ctx_free(&jobs[t].c);
        cont_free(&jobs[t].k);
        free(jobs[t].pool);
    }
    free(jobs);
    free(geig);
    free(carry);
    free(start);
    free(vs);
    free(ve);
    free(owner);
    free(cur);
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}

int trike_sweep_run(const trike_model *model, const double *speeds, int ns,
                    const trike_sweep_opts *opts, trike_sweep *out, trike_diag *diag)
{
    if (ns < 1) {
        memset(out, 0, sizeof *out);
        return TRIKE_EINVAL;
    }
    return trike_sweep_run_range(model, speeds, ns, 0, ns - 1, opts, out, diag);
}

/* ---- shards ------------------------------------------------------------------------------- */

void trike_sweep_shard_range(int ns, int k, int nshard, int *first, int *last)
{
    long a = (long)k * (ns - 1) / nshard, b = (long)(k + 1) * (ns - 1) / nshard;
    *first = (int)a;
    *last = (int)b;
}

enum { MERGE_BLOCK = 4096 };

int trike_sweep_merge(const trike_model *model, const trike_sweep *sh, int nshard, trike_sweep *out,
                      trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (nshard < 1)
        return TRIKE_EINVAL;
    const int n = sh[0].n;
    long total = 0;
    int ncrit = 0, spool = 0;
    double *ub = malloc(MERGE_BLOCK * sizeof *ub);
    double complex *eb = malloc((size_t)MERGE_BLOCK * (size_t)(n > 0 ? n : 1) * sizeof *eb),
                   *prev = malloc((size_t)(n > 0 ? n : 1) * sizeof *prev);
    int *perm = malloc((size_t)nshard * (size_t)(n > 0 ? n : 1) * sizeof *perm), *used = calloc((size_t)(n > 0 ? n : 1), sizeof *used);
    int rc = ub && eb && prev && perm && used ? TRIKE_OK : TRIKE_ENOMEM;
    /* perm[s * n + b]: the merged branch that shard s's branch b continues (equal eigenvalues at
       the speed it shares with shard s - 1) */
    double ulast = 0.0;
    for (int s = 0; rc == TRIKE_OK && s < nshard; s++) {
        const trike_sweep *w = &sh[s];
        if (w->n != n || n < 1 || w->npts < 1) {
            rc = TRIKE_EINVAL;
            break;
        }
        total += w->npts - (s > 0);
        ncrit += w->ncrit;
        spool |= w->store != NULL;
        double u0;
        rc = trike_sweep_points(w, 0, 1, &u0, eb);
        if (rc == TRIKE_OK && s > 0 && u0 != ulast)
            rc = TRIKE_EINVAL; /* shards must share their boundary speed */
        for (int b = 0; b < n; b++)
            used[b] = 0;
        for (int b = 0; rc == TRIKE_OK && b < n; b++) {
            int found = s == 0 ? b : -1;
            for (int q = 0; s > 0 && q < n; q++)
                if (!used[q] && prev[q] == eb[b]) {
                    found = q;
                    break;
                }
            if (found < 0)
                rc = TRIKE_EINVAL; /* not the same computation at the shared speed */
            else {
                used[found] = 1;
                perm[(size_t)s * n + b] = found;
            }
        }
        if (rc == TRIKE_OK) rc = trike_sweep_points(w, w->npts - 1, 1, &ulast, eb);
        for (int b = 0; rc == TRIKE_OK && b < n; b++)
            prev[perm[(size_t)s * n + b]] = eb[b];
    }
    if (rc == TRIKE_OK && total > INT32_MAX)
        rc = TRIKE_EINVAL;
    if (rc == TRIKE_OK) {
        out->n = n;
        out->npts = (int)total;
        out->label = calloc((size_t)n, sizeof *out->label);
        out->crit = calloc((size_t)ncrit + 1, sizeof *out->crit);
        if (!out->label || !out->crit)
            rc = TRIKE_ENOMEM;
    }
    if (rc == TRIKE_OK && !spool) { /* in memory, as the shards are */
        out->speeds = malloc((size_t)total * sizeof *out->speeds);
        out->eig = malloc((size_t)total * n * sizeof *out->eig);
        rc = out->speeds && out->eig ? TRIKE_OK : TRIKE_ENOMEM;
        long k = 0;
        for (int s = 0; rc == TRIKE_OK && s < nshard; s++)
            for (int p = s > 0; p < sh[s].npts; p++, k++) {
                out->speeds[k] = sh[s].speeds[p];
                for (int b = 0; b < n; b++)
                    out->eig[(size_t)k * n + perm[(size_t)s * n + b]] = sh[s].eig[(size_t)p * n + b];
            }
    } else if (rc == TRIKE_OK) { /* spooled: column by column, a block at a time */
        rc = trike_sweep_store_open(&out->store, n);
        for (int c = 0; rc == TRIKE_OK && c <= n; c++) {
            rc = trike_sweep_store_column_begin(out->store, c);
            for (int s = 0; rc == TRIKE_OK && s < nshard; s++) {
                int b = -1;
                for (int q = 0; c > 0 && q < n; q++)
                    if (perm[(size_t)s * n + q] == c - 1)
                        b = q;
                for (int p = s > 0; rc == TRIKE_OK && p < sh[s].npts; p += MERGE_BLOCK) {
                    const int m = sh[s].npts - p < MERGE_BLOCK ? sh[s].npts - p : MERGE_BLOCK;
                    if (c == 0) {
                        rc = trike_sweep_points(&sh[s], p, m, ub, NULL);
                        if (rc == TRIKE_OK) rc = trike_sweep_store_column_add_real(out->store, ub, m);
                    } else {
                        rc = trike_sweep_branch(&sh[s], b, p, m, eb);
                        if (rc == TRIKE_OK) rc = trike_sweep_store_column_add(out->store, eb, m);
                    }
                }
            }
            if (rc == TRIKE_OK)
                rc = trike_sweep_store_column_end(out->store);
        }
    }
    if (rc == TRIKE_OK && sh[0].prov.present) { /* the single run's provenance */
        out->prov = sh[0].prov;
        out->prov.shard = out->prov.nshard = 0;
    }
    for (int s = 0; rc == TRIKE_OK && s < nshard; s++)
        for (int i = 0; i < sh[s].ncrit; i++) {
            out->crit[out->ncrit] = sh[s].crit[i];
            out->crit[out->ncrit].branch = perm[(size_t)s * n + sh[s].crit[i].branch];
            out->ncrit++;
        }
    free(ub);
    free(eb);
    free(prev);
    free(perm);
    free(used);
    ctx c;
    if (rc == TRIKE_OK && (rc = ctx_init(&c, model)) == TRIKE_OK) {
        rc = label_branches(&c, model, out, diag);
        ctx_free(&c);
    }
    if (rc == TRIKE_OK)
        trike_sweep_sort_criticals(out);
    else
        trike_sweep_free(out);
    return rc;
}

unsigned long long trike_sweep_grid_hash(const double *speeds, int ns)
{
    unsigned long long h = 14695981039346656037ULL;
    for (int k = 0; k < ns; k++) {
        unsigned char b[sizeof(double)];
        memcpy(b, &speeds[k], sizeof b);
        for (size_t i = 0; i < sizeof b; i++) {
            h ^= b[i];
            h *= 1099511628211ULL;
        }
    }
    return h;
}

/* ---- a sweep's points, in memory or spooled ----------------------------------------------- */

int trike_sweep_points(const trike_sweep *sw, int k0, int count, double *u, double complex *eig)
{
    if (k0 < 0 || count < 0 || k0 > sw->npts - count)
        return TRIKE_EINVAL;
    if (sw->store)
        return trike_sweep_store_points(sw->store, k0, count, u, eig);
    if (u)
        memcpy(u, sw->speeds + k0, (size_t)count * sizeof *u);
    if (eig)
        memcpy(eig, sw->eig + (size_t)k0 * sw->n, (size_t)count * sw->n * sizeof *eig);
    return TRIKE_OK;
}

int trike_sweep_branch(const trike_sweep *sw, int b, int k0, int count, double complex *eig)
{
    if (b < 0 || b >= sw->n || k0 < 0 || count < 0 || k0 > sw->npts - count)
        return TRIKE_EINVAL;
    if (sw->store)
        return trike_sweep_store_branch(sw->store, b, k0, count, eig);
    for (int k = 0; k < count; k++)
        eig[k] = sw->eig[(size_t)(k0 + k) * sw->n + b];
    return TRIKE_OK;
}
