/* Matrix exponential by scaling and squaring with Pade approximants (trike/sim.h).
 * Higham (2005), Al-Mohy & Higham (2009): with d_k = ||A^k||_1^(1/k), degree m is the lowest
 * of 3, 5, 7, 9 whose theta_m bounds max(d_4, d_6) (m <= 5) or max(d_6, d_8) (m <= 9); else
 * m = 13 with A scaled by 2^-s, s = ceil(log2(eta / theta_13)), eta = min(max(d_6, d_8),
 * max(d_8, d_10)). The d_k of a non-normal A can be far smaller than ||A||, which is what
 * avoids the over-scaling of the 2005 method. R = (V - U)^-1 (V + U) by LU with pivoting,
 * then s squarings.
 *
 * Stiff A (s > EXPM_SCHUR_S squarings): each squaring doubles the relative error of the
 * entries near 1, so 40 squarings (A = [[-1e12, 1], [0, -1]], h = 0.5) lose 12 digits of
 * exp(-h). There A = Z T Z^H (complex Schur, zgees), and exp(T) is formed by the same Pade
 * approximant of 2^-s T with, after it and after every squaring j, the diagonal replaced by
 * exp(2^-j t_ii) and the superdiagonal by the exact exponential of each 2 x 2 block
 * [[a, t], [0, b]] of 2^-j T: t (e^a - e^b)/(a - b), evaluated as t e^((a+b)/2) sinhc((a-b)/2)
 * where |a - b| <= 1 (Al-Mohy & Higham 2009, section 6 and Code Fragment 2.1; Higham,
 * Functions of Matrices (2008), eq. 10.42). exp(A) = Re(Z exp(T) Z^H). */
#include <cblas.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "trike/expm.h"
#include "trike/status.h"

struct trike_expm_ws {
    int n;
    double *a, *a2, *a4, *a6, *a8, *u, *v, *t;
    lapack_int *ipiv;
};

void trike_expm_ws_free(trike_expm_ws *ws)
{
    if (!ws)
        return;
    free(ws->a);
    free(ws->a2);
    free(ws->a4);
    free(ws->a6);
    free(ws->a8);
    free(ws->u);
    free(ws->v);
    free(ws->t);
    free(ws->ipiv);
    free(ws);
}

int trike_expm_ws_alloc(trike_expm_ws **out, int n)
{
    *out = NULL;
    if (n <= 0)
        return TRIKE_EINVAL;
    trike_expm_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    size_t nn = (size_t)n * n;
    ws->n = n;
    double **m[8] = {&ws->a, &ws->a2, &ws->a4, &ws->a6, &ws->a8, &ws->u, &ws->v, &ws->t};
    int ok = 1;
    for (int i = 0; i < 8; i++)
        ok &= (*m[i] = malloc(nn * sizeof(double))) != NULL;
    ws->ipiv = malloc((size_t)n * sizeof(lapack_int));
    if (!ok || !ws->ipiv) {
        trike_expm_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    *out = ws;
    return TRIKE_OK;
}

static double norm1(const double *a, int n)
{
    double best = 0.0;
    for (int j = 0; j < n; j++) {
        double s = 0.0;
        for (int i = 0; i < n; i++)
            s += fabs(a[i + (size_t)j * n]);
        best = fmax(best, s);
    }
    return best;
}

static void mul(int n, const double *x, const double *y, double *z)
{
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, x, n, y, n, 0.0, z, n);
}

#define EXPM_SCHUR_S 16

typedef double complex cplx;

static void zmul(int n, const cplx *x, const cplx *y, cplx *z)
{
    const cplx one = 1.0, zero = 0.0;
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, &one, x, n, y, n, &zero, z, n);
}

/* sinh(z) / z, by its series near 0 */
static cplx sinhc(cplx z)
{
    if (cabs(z) < 1e-3)
        return 1.0 + z * z / 6.0 + z * z * z * z / 120.0;
    return csinh(z) / z;
}

/* the exact diagonal and superdiagonal of exp(f T) for upper triangular T into X */
static void exact_bands(int n, const cplx *T, double f, cplx *X)
{
    for (int i = 0; i < n; i++)
        X[i + (size_t)i * n] = cexp(f * T[i + (size_t)i * n]);
    for (int i = 0; i + 1 < n; i++) {
        const cplx a = f * T[i + (size_t)i * n], b = f * T[(i + 1) + (size_t)(i + 1) * n];
        const cplx t = f * T[i + (size_t)(i + 1) * n], d = a - b;
        X[i + (size_t)(i + 1) * n] =
            cabs(d) > 1.0 ? t * (cexp(a) - cexp(b)) / d : t * cexp(0.5 * (a + b)) * sinhc(0.5 * d);
    }
}

/* exp(a) of a stiff n x n a (column-major) into e, s squarings: the Schur path above.
 * Allocates its complex workspace for the call. */
static int expm_schur(int n, const double *a, int s, double *e)
{
    static const double b[] = {64764752532480000., 32382376266240000., 7771770303897600., 1187353796428800.,
                               129060195264000., 10559470521600., 670442572800., 33522128640., 1323241920.,
                               40840800., 960960., 16380., 182., 1.};
    const size_t nn = (size_t)n * n;
    cplx *buf = malloc(9 * nn * sizeof *buf), *w = malloc((size_t)n * sizeof *w);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (!buf || !w || !ipiv) {
        free(buf);
        free(w);
        free(ipiv);
        return TRIKE_ENOMEM;
    }
    cplx *T = buf, *Z = T + nn, *x = Z + nn, *x2 = x + nn, *x4 = x2 + nn, *x6 = x4 + nn, *u = x6 + nn,
         *v = u + nn, *t = v + nn;
    for (size_t i = 0; i < nn; i++)
        T[i] = a[i];
    lapack_int sdim = 0;
    lapack_int info = LAPACKE_zgees(LAPACK_COL_MAJOR, 'V', 'N', NULL, n, T, n, &sdim, w, Z, n);
    int rc = info < 0 ? TRIKE_ELAPACK : info > 0 ? TRIKE_ENOCONV : TRIKE_OK;
    if (rc == TRIKE_OK) {
        for (int j = 0; j < n; j++) /* zgees leaves T upper triangular; below it exactly 0 */
            for (int i = j + 1; i < n; i++)
                T[i + (size_t)j * n] = 0.0;
        const double f = ldexp(1.0, -s);
        for (size_t i = 0; i < nn; i++)
            x[i] = f * T[i];
        zmul(n, x, x, x2);
        zmul(n, x2, x2, x4);
        zmul(n, x2, x4, x6);
        for (size_t i = 0; i < nn; i++)
            t[i] = b[13] * x6[i] + b[11] * x4[i] + b[9] * x2[i];
        zmul(n, x6, t, u);
        for (size_t i = 0; i < nn; i++)
            u[i] += b[7] * x6[i] + b[5] * x4[i] + b[3] * x2[i];
        for (int i = 0; i < n; i++)
            u[i + (size_t)i * n] += b[1];
        memcpy(t, u, nn * sizeof *t);
        zmul(n, x, t, u);
        for (size_t i = 0; i < nn; i++)
            t[i] = b[12] * x6[i] + b[10] * x4[i] + b[8] * x2[i];
        zmul(n, x6, t, v);
        for (size_t i = 0; i < nn; i++)
            v[i] += b[6] * x6[i] + b[4] * x4[i] + b[2] * x2[i];
        for (int i = 0; i < n; i++)
            v[i + (size_t)i * n] += b[0];
        for (size_t i = 0; i < nn; i++) {
            const cplx p = v[i] + u[i], q = v[i] - u[i];
            t[i] = q;
            v[i] = p;
        }
        info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, n, n, t, n, ipiv, v, n);
        rc = info < 0 ? TRIKE_ELAPACK : info > 0 ? TRIKE_ESINGULAR : TRIKE_OK;
    }
    if (rc == TRIKE_OK) {
        exact_bands(n, T, ldexp(1.0, -s), v);
        for (int j = s - 1; j >= 0; j--) {
            zmul(n, v, v, t);
            memcpy(v, t, nn * sizeof *t);
            exact_bands(n, T, ldexp(1.0, -j), v);
        }
        /* Z exp(T) Z^H */
        const cplx one = 1.0, zero = 0.0;
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, &one, Z, n, v, n, &zero, t, n);
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasConjTrans, n, n, n, &one, t, n, Z, n, &zero, v, n);
        for (size_t i = 0; i < nn; i++)
            e[i] = creal(v[i]);
    }
    free(buf);
    free(w);
    free(ipiv);
    return rc;
}

int trike_expm(const trike_mat *A, trike_mat *E, trike_expm_ws *ws)
{
    const int n = ws->n;
    if (A->rows != n || A->cols != n || E->rows != n || E->cols != n)
        return TRIKE_EDIM;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double x = TRIKE_MAT_AT(*A, i, j);
            if (!isfinite(x))
                return TRIKE_EDOMAIN;
            ws->a[i + (size_t)j * n] = x;
        }
    static const double theta[5] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                                    2.097847961257068e0, 5.371920351148152e0};
    static const double b3[] = {120, 60, 12, 1}, b5[] = {30240, 15120, 3360, 420, 30, 1},
                        b7[] = {17297280, 8648640, 1995840, 277200, 25200, 1512, 56, 1},
                        b9[] = {17643225600., 8821612800., 2075673600., 302702400., 30270240., 2162160., 110880., 3960., 90., 1.},
                        b13[] = {64764752532480000., 32382376266240000., 7771770303897600., 1187353796428800.,
                                 129060195264000., 10559470521600., 670442572800., 33522128640., 1323241920.,
                                 40840800., 960960., 16380., 182., 1.};
    const size_t nn = (size_t)n * n;
    double *a = ws->a, *a2 = ws->a2, *a4 = ws->a4, *a6 = ws->a6, *u = ws->u, *v = ws->v, *t = ws->t;
    const double na = norm1(a, n);
    if (!isfinite(na))
        return TRIKE_EDOMAIN;
    if (na > 1e100) { /* the powers of A would overflow: the 2005 rule, s from ||A||_1 */
        const int s = (int)ceil(log2(na / theta[4]));
        if (s > 1000)
            return TRIKE_EDOMAIN;
        int rc = expm_schur(n, a, s, t);
        for (int j = 0; rc == TRIKE_OK && j < n; j++)
            for (int i = 0; i < n; i++)
                TRIKE_MAT_AT(*E, i, j) = t[i + (size_t)j * n];
        return rc;
    }
    mul(n, a, a, a2);
    mul(n, a2, a2, a4);
    mul(n, a2, a4, a6);
    double d4 = pow(norm1(a4, n), 0.25), d6 = pow(norm1(a6, n), 1.0 / 6.0);
    double eta1 = fmax(d4, d6);
    int m = 0, s = 0;
    const double *b = NULL;
    if (eta1 <= theta[0]) { m = 3; b = b3; }
    else if (eta1 <= theta[1]) { m = 5; b = b5; }
    else {
        mul(n, a4, a4, ws->a8);
        double d8 = pow(norm1(ws->a8, n), 0.125);
        double eta3 = fmax(d6, d8);
        if (eta3 <= theta[2]) { m = 7; b = b7; }
        else if (eta3 <= theta[3]) { m = 9; b = b9; }
        else {
            mul(n, a4, a6, t); /* A^10 */
            double d10 = pow(norm1(t, n), 0.1);
            double eta5 = fmin(eta3, fmax(d8, d10));
            s = eta5 > theta[4] ? (int)ceil(log2(eta5 / theta[4])) : 0;
            if (s > 1000 || !isfinite(eta5))
                return TRIKE_EDOMAIN;
            m = 13;
            b = b13;
        }
    }
    if (m == 13 && s > EXPM_SCHUR_S) {
        int rc = expm_schur(n, a, s, t);
        for (int j = 0; rc == TRIKE_OK && j < n; j++)
            for (int i = 0; i < n; i++)
                TRIKE_MAT_AT(*E, i, j) = t[i + (size_t)j * n];
        return rc;
    }
    if (m == 13) {
        /* scale A, A^2, A^4, A^6 by 2^-s, 2^-2s, 2^-4s, 2^-6s */
        double f = ldexp(1.0, -s);
        for (size_t i = 0; i < nn; i++) {
            a[i] *= f;
            a2[i] *= f * f;
            a4[i] *= f * f * f * f;
            a6[i] *= f * f * f * f * f * f;
        }
        /* U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I]
           V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
        for (size_t i = 0; i < nn; i++)
            t[i] = b[13] * a6[i] + b[11] * a4[i] + b[9] * a2[i];
        mul(n, a6, t, u);
        for (size_t i = 0; i < nn; i++)
            u[i] += b[7] * a6[i] + b[5] * a4[i] + b[3] * a2[i];
        for (int i = 0; i < n; i++)
            u[i + (size_t)i * n] += b[1];
        memcpy(t, u, nn * sizeof *t);
        mul(n, a, t, u);
        for (size_t i = 0; i < nn; i++)
            t[i] = b[12] * a6[i] + b[10] * a4[i] + b[8] * a2[i];
        mul(n, a6, t, v);
        for (size_t i = 0; i < nn; i++)
            v[i] += b[6] * a6[i] + b[4] * a4[i] + b[2] * a2[i];
        for (int i = 0; i < n; i++)
            v[i + (size_t)i * n] += b[0];
    } else {
        /* U = A sum_k b_{2k+1} A^{2k},  V = sum_k b_{2k} A^{2k}, k = 0 .. (m-1)/2 */
        const double *pw[5] = {NULL, a2, a4, a6, ws->a8};
        for (size_t i = 0; i < nn; i++) {
            t[i] = 0.0;
            v[i] = 0.0;
        }
        for (int i = 0; i < n; i++) {
            t[i + (size_t)i * n] = b[1];
            v[i + (size_t)i * n] = b[0];
        }
        for (int k = 1; 2 * k <= m - 1; k++)
            for (size_t i = 0; i < nn; i++) {
                t[i] += b[2 * k + 1] * pw[k][i];
                v[i] += b[2 * k] * pw[k][i];
            }
        mul(n, a, t, u);
    }
    /* (V - U) R = V + U */
    for (size_t i = 0; i < nn; i++) {
        double p = v[i] + u[i], q = v[i] - u[i];
        t[i] = q;
        v[i] = p;
    }
    lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, t, n, ws->ipiv, v, n);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ESINGULAR;
    for (int k = 0; k < s; k++) {
        mul(n, v, v, t);
        memcpy(v, t, nn * sizeof *t);
    }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            TRIKE_MAT_AT(*E, i, j) = v[i + (size_t)j * n];
    return TRIKE_OK;
}
