/* Frequency response from an eigendecomposition, with an a-posteriori error bound
 * (lti/freq_modal.h; theory.md 4.3).
 *
 * dgeev gives A X = X L + R with L = diag(lambda_i) and a residual R of order eps ||A|| ||X||.
 * R is recomputed as accurately as if in quadruple precision (the compensated dot product Dot2
 * of T. Ogita, S. M. Rump and S. Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput.
 * 26 (2005) 1955-1988), so that it is the true residual of the computed pair, and then exactly
 *     M = X^-1 A X = L + F,   F = X^-1 R.
 * F is small but not small enough: at a frequency far below the smallest eigenvalues its
 * off-diagonal part costs ||F|| ||A^-1||^2 relative, 1e-11 for eigenvalues 0.05..50. So one
 * Newton step of simultaneous diagonalisation removes it: with E_ij = F_ij / (lambda_j -
 * lambda_i) (i != j), the basis X (I + E), kept implicitly, gives
 *     (I + E)^-1 M (I + E) = L + diag(F) + K,   ||K|| <= ||F|| ||E|| + ||E|| (||F|| + ||F|| ||E||) / (1 - ||E||),
 * second order in F. diag(F) is absorbed into the eigenvalues, L' = L + diag(F), kept as an
 * unevaluated sum of two doubles, and F_o = K plus the entries F_ij left uncorrected because
 * lambda_i and lambda_j are too close (|E_ij| would exceed 1e-4), which stay in the bound.
 * With c~ = C X (I + E) and b~ = (I + E)^-1 X^-1 B (each to about an ulp per component: C X
 * by Dot2, X^-1 B from a solve with two steps of iterative refinement on Dot2 residuals),
 *     G(s) = sum_i c~_i b~_i / (s - lambda'_i) + D + E(s),
 * and the Neumann series of (sI - L' - F_o)^-1 bounds the truncation E:
 *     |E| <= ||F_o||_F ||(u_i v_j)_{i != j}||_F + ||u|| ||v|| ||F_o|| f / (1 - f),
 * u_i = |c~_i| / |s - lambda'_i|, v_i = |b~_i| / |s - lambda'_i|, f = ||F_o|| max_i 1/|s - lambda'_i|,
 * where ||(u_i v_j)_{i != j}||_F^2 = ||u||^2 ||v||^2 - sum_i u_i^2 v_i^2 costs O(n): the diagonal,
 * which dominates near a resonance, carries no error but its rounding. The data's rounding
 * and the arithmetic add (11 + n/8) eps sum_i |t_i| (deterministic worst cases, t_i the
 * terms; Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., ch. 3-4), plus the
 * small absolute errors of c~ and b~ times ||v|| and ||u||. A point is accepted when the
 * whole bound is at most rtol |G_ij| for every entry; it costs O(n m p) per frequency, against
 * O(n^2 m) for the Hessenberg solve. Where only the rounding of a cancelling sum stands in the
 * way, the point is evaluated once more in extended precision (x87 long double), which leaves
 * 4 eps sum |t_i| of the data's rounding. The Hessenberg solve takes the points still declined:
 * near the poles of ill-conditioned eigenvalues, where the partial fractions cancel badly (far
 * above the poles of a system of relative degree two or more; near a transmission zero), and
 * every point of a system whose eigenvector matrix is ill-conditioned or defective.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cblas.h>
#include <lapacke.h>
#include "lti/freq_modal.h"

struct freq_modal {
    int n, m, p;
    int n4; /* n rounded up to a multiple of 4: the padded length of the per-eigenvalue arrays */
    int usable;
    double *a, *wr, *wi, *vr, *work; /* dgeev */
    lapack_int lwork, lzwork;
    lapack_int *ipiv;
    double complex *x, *xlu, *y, *r, *f, *zwork; /* n x n each (zwork: lzwork) */
    long double *acc;                            /* 2 n */
    double complex *bt, *rhs;                    /* n x m, n */
    double *lr, *li, *lor, *loi;                 /* lambda = (lr + lor) + i (li + loi) */
    double *resr, *resi, *rabs2;                 /* p m n residues c~_ri b~_ic, |.|^2 */
    double *cabs2, *babs2;                       /* p x n |c~|^2 (by rows), m x n |b~|^2 */
    double *d;                                   /* p x m */
    double *invr, *invi, *q2;                    /* n: 1 / (s - lambda'), 1 / |s - lambda'|^2 */
    double foff, fdiag, berr, cerr;
    double round, round2; /* rounding constants of the double and the extended pass */
    int extended;         /* long double really carries a 64-bit significand here */
};

void freq_modal_free(freq_modal *fm)
{
    if (!fm)
        return;
    void *ptrs[] = {fm->a, fm->wr, fm->wi, fm->vr, fm->work, fm->ipiv, fm->x, fm->xlu, fm->y,
                    fm->r, fm->f, fm->zwork, fm->acc, fm->bt, fm->rhs, fm->lr, fm->li, fm->lor,
                    fm->loi, fm->resr, fm->resi, fm->rabs2, fm->cabs2, fm->babs2, fm->d,
                    fm->invr, fm->invi, fm->q2};
    for (size_t k = 0; k < sizeof ptrs / sizeof ptrs[0]; k++)
        free(ptrs[k]);
    free(fm);
}

freq_modal *freq_modal_alloc(int n, int m, int p)
{
    freq_modal *fm = calloc(1, sizeof *fm);
    if (!fm)
        return NULL;
    const size_t N = (size_t)n, NN = N * N, N4 = (N + 3) / 4 * 4, PMN = (size_t)p * (size_t)m * N4;
    fm->n4 = (int)N4;
    fm->n = n;
    fm->m = m;
    fm->p = p;
    fm->a = malloc(NN * sizeof(double));
    fm->wr = malloc(N * sizeof(double));
    fm->wi = malloc(N * sizeof(double));
    fm->vr = malloc(NN * sizeof(double));
    fm->ipiv = malloc(N * sizeof(lapack_int));
    fm->x = malloc(NN * sizeof(double complex));
    fm->xlu = malloc(NN * sizeof(double complex));
    fm->y = malloc(NN * sizeof(double complex));
    fm->r = malloc(NN * sizeof(double complex)); /* R, then E */
    fm->f = malloc((N > (size_t)p ? N : (size_t)p) * N * sizeof(double complex)); /* F, then c~ */
    fm->acc = malloc(2 * N * sizeof(long double));
    fm->bt = malloc(N * (size_t)m * sizeof(double complex));
    fm->rhs = malloc(N * sizeof(double complex));
    fm->lr = calloc(N4, sizeof(double));
    fm->li = calloc(N4, sizeof(double));
    fm->lor = calloc(N4, sizeof(double));
    fm->loi = calloc(N4, sizeof(double));
    fm->resr = calloc(PMN, sizeof(double));
    fm->resi = calloc(PMN, sizeof(double));
    fm->rabs2 = calloc(PMN, sizeof(double));
    fm->cabs2 = calloc((size_t)p * N4, sizeof(double));
    fm->babs2 = calloc((size_t)m * N4, sizeof(double));
    fm->d = malloc((size_t)p * (size_t)m * sizeof(double));
    fm->invr = calloc(N4, sizeof(double));
    fm->invi = calloc(N4, sizeof(double));
    fm->q2 = calloc(N4, sizeof(double));
    /* workspace queries: dgeev (right vectors only), zgetri */
    double wq = 0;
    double complex zq = 0;
    lapack_int i1 = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, fm->a, n, fm->wr, fm->wi,
                                       NULL, 1, fm->vr, n, &wq, -1);
    lapack_int i2 = LAPACKE_zgetri_work(LAPACK_COL_MAJOR, n, fm->y, n, fm->ipiv, &zq, -1);
    fm->lwork = (lapack_int)wq > 4 * n ? (lapack_int)wq : 4 * n;
    fm->lzwork = (lapack_int)creal(zq) > n ? (lapack_int)creal(zq) : n;
    fm->work = malloc((size_t)fm->lwork * sizeof(double));
    fm->zwork = malloc((size_t)fm->lzwork * sizeof(double complex));
    if (i1 || i2 || !fm->a || !fm->wr || !fm->wi || !fm->vr || !fm->ipiv || !fm->x || !fm->xlu ||
        !fm->y || !fm->r || !fm->f || !fm->acc || !fm->bt || !fm->rhs || !fm->lr || !fm->li ||
        !fm->lor || !fm->loi || !fm->resr || !fm->resi || !fm->rabs2 || !fm->cabs2 ||
        !fm->babs2 || !fm->d || !fm->invr || !fm->invi || !fm->q2 || !fm->work || !fm->zwork) {
        freq_modal_free(fm);
        return NULL;
    }
    /* padding lanes: an eigenvalue so far away that 1/(s - lambda) is 0, zero residues */
    for (size_t i = N; i < N4; i++)
        fm->lr[i] = -1e300;
    /* per term: the data c~, b~ and the residue (4 eps), s - lambda, its squared modulus, the
     * reciprocal and the complex product (5 eps); the sum of n terms in four lanes (n / 8 +
     * 1.5 eps): all deterministic worst cases (u = eps / 2), relative to sum |t_i| */
    fm->round = (11.0 + n / 8.0) * DBL_EPSILON;
    /* the extended pass: the data alone, and n + 20 extended roundings. It is used only where
     * long double arithmetic is what it claims (an emulator such as valgrind rounds it to
     * double, and the pass would then promise more than it does). */
    fm->round2 = 4.0 * DBL_EPSILON + (n + 20.0) * LDBL_EPSILON;
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    fm->extended = LDBL_MANT_DIG > DBL_MANT_DIG && one + tiny != one;
    return fm;
}

int freq_modal_usable(const freq_modal *fm) { return fm->usable; }

static double fro(const double complex *z, size_t len)
{
    double s = 0;
    for (size_t k = 0; k < len; k++)
        s += creal(z[k]) * creal(z[k]) + cimag(z[k]) * cimag(z[k]);
    return sqrt(s);
}

/* Error-free transformations (Ogita, Rump and Oishi 2005): a + b = s + e and a b = h + l
 * exactly. The product uses the FMA instruction where the processor has one and Dekker's
 * splitting otherwise; both give the same result (the exact low part). This file is compiled
 * with -ffp-contract=off so that the compiler cannot fuse the operations these rely on. */
static inline void two_sum(double a, double b, double *s, double *e)
{
    double x = a + b, z = x - a;
    *s = x;
    *e = (a - (x - z)) + (b - z);
}

static inline void split(double a, double *hi, double *lo)
{
    double c = 134217729.0 * a; /* 2^27 + 1 */
    double h = c - (c - a);
    *hi = h;
    *lo = a - h;
}

/* one real residual entry: sum_k a_k x_k + sum of the two eigenvalue products, compensated */
#define DOT2_BODY(TWO_PROD)                                                                       \
    for (int j = 0; j < n; j++) {                                                                 \
        const double complex *xj = fm->x + (size_t)j * N;                                         \
        for (int i = 0; i < n; i++) {                                                             \
            const double *ai = fm->a + (size_t)i * N;                                             \
            double xr = creal(xj[i]), xi = cimag(xj[i]);                                          \
            double terms[2][2][2] = {{{-xr, fm->lr[j]}, {xi, fm->li[j]}},                          \
                                     {{-xr, fm->li[j]}, {-xi, fm->lr[j]}}};                        \
            double out[2];                                                                        \
            for (int part = 0; part < 2; part++) {                                                \
                double sh = 0.0, sl = 0.0, h, l, q;                                               \
                for (int k = 0; k < n; k++) {                                                     \
                    double xk = part ? cimag(xj[k]) : creal(xj[k]);                               \
                    TWO_PROD(ai[k], xk, h, l);                                                    \
                    two_sum(sh, h, &sh, &q);                                                      \
                    sl += q + l;                                                                  \
                }                                                                                 \
                for (int t = 0; t < 2; t++) {                                                     \
                    TWO_PROD(terms[part][t][0], terms[part][t][1], h, l);                         \
                    two_sum(sh, h, &sh, &q);                                                      \
                    sl += q + l;                                                                  \
                }                                                                                 \
                out[part] = sh + sl;                                                              \
            }                                                                                     \
            fm->r[i + (size_t)j * N] = out[0] + I * out[1];                                       \
        }                                                                                         \
    }

#define TWO_PROD_DEKKER(a, b, h, l)                                                               \
    do {                                                                                          \
        double ah_, al_, bh_, bl_;                                                                \
        h = (a) * (b);                                                                            \
        split((a), &ah_, &al_);                                                                   \
        split((b), &bh_, &bl_);                                                                   \
        l = al_ * bl_ - (((h - ah_ * bh_) - al_ * bh_) - ah_ * bl_);                              \
    } while (0)

#define TWO_PROD_FMA(a, b, h, l)                                                                  \
    do {                                                                                          \
        h = (a) * (b);                                                                            \
        l = __builtin_fma((a), (b), -h);                                                          \
    } while (0)

static void residual_dekker(freq_modal *fm)
{
    const int n = fm->n;
    const size_t N = (size_t)n;
    DOT2_BODY(TWO_PROD_DEKKER)
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("fma"))) static void residual_fma(freq_modal *fm)
{
    const int n = fm->n;
    const size_t N = (size_t)n;
    DOT2_BODY(TWO_PROD_FMA)
}
#endif

/* R = A X - X L (A by rows in fm->a) into fm->r, as if in quadruple precision */
static void residual(freq_modal *fm)
{
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    if (__builtin_cpu_supports("fma")) {
        residual_fma(fm);
        return;
    }
#endif
    residual_dekker(fm);
}

/* sh + sl += a b, compensated (Dot2's step, Dekker's product): setup only, O(n^2) uses */
static inline void dd_acc(double *sh, double *sl, double a, double b)
{
    double h, l, q;
    TWO_PROD_DEKKER(a, b, h, l);
    two_sum(*sh, h, sh, &q);
    *sl += q + l;
}

/* out = b - X v (X n x n complex, one column), as if in quadruple precision */
static void residual_x(const freq_modal *fm, const double *b, const double complex *v,
                       double complex *out)
{
    const int n = fm->n;
    for (int i = 0; i < n; i++) {
        double rh = b[i], rl = 0.0, ih = 0.0, il = 0.0;
        for (int k = 0; k < n; k++) {
            double complex xik = fm->x[i + (size_t)k * n];
            dd_acc(&rh, &rl, -creal(xik), creal(v[k]));
            dd_acc(&rh, &rl, cimag(xik), cimag(v[k]));
            dd_acc(&ih, &il, -creal(xik), cimag(v[k]));
            dd_acc(&ih, &il, -cimag(xik), creal(v[k]));
        }
        out[i] = (rh + rl) + I * (ih + il);
    }
}

/* c~ = (C X)(I + E), by rows in fm->f, with C X as if in quadruple precision (so correctly
   rounded but for a tiny absolute error); |c~|^2 in fm->cabs2 */
static void c_tilde(freq_modal *fm, const double *c)
{
    const int n = fm->n, p = fm->p;
    const size_t N = (size_t)n, N4 = (size_t)fm->n4;
    for (int r = 0; r < p; r++) {
        for (int j = 0; j < n; j++) {
            const double complex *xj = fm->x + (size_t)j * N;
            double rh = 0.0, rl = 0.0, ih = 0.0, il = 0.0;
            for (int k = 0; k < n; k++) {
                double ck = c[r + (size_t)k * p];
                dd_acc(&rh, &rl, ck, creal(xj[k]));
                dd_acc(&ih, &il, ck, cimag(xj[k]));
            }
            fm->rhs[j] = (rh + rl) + I * (ih + il);
        }
        for (int j = 0; j < n; j++) {
            double complex corr = 0.0;
            for (int i = 0; i < n; i++)
                corr += fm->rhs[i] * fm->r[i + (size_t)j * N];
            double complex ct = fm->rhs[j] + corr;
            fm->f[(size_t)r * N + j] = ct;
            fm->cabs2[(size_t)r * N4 + j] = creal(ct) * creal(ct) + cimag(ct) * cimag(ct);
        }
    }
}

/* b~ = (I + E)^-1 X^-1 B = (I - E + E^2) X^-1 B to ||E||^3, X^-1 B by a solve with two steps
   of iterative refinement; |b~|^2 in fm->babs2, the error bound in fm->berr. 0, or -1 when the
   refinement does not converge (X too ill-conditioned) */
static int b_tilde(freq_modal *fm, const double *b, double ny, double nx, double ne)
{
    const int n = fm->n, m = fm->m;
    const size_t N = (size_t)n, N4 = (size_t)fm->n4;
    double berr_max = 0;
    for (int col = 0; col < m; col++) {
        const double *bc = b + (size_t)col * N;
        double complex *v = fm->bt + (size_t)col * N;
        for (int i = 0; i < n; i++)
            v[i] = bc[i];
        if (LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, fm->xlu, n, fm->ipiv, v, n) != 0)
            return -1;
        double corr = 0;
        for (int it = 0; it < 2; it++) {
            residual_x(fm, bc, v, fm->rhs);
            if (LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, fm->xlu, n, fm->ipiv, fm->rhs,
                                    n) != 0)
                return -1;
            for (int i = 0; i < n; i++)
                v[i] += fm->rhs[i];
            corr = fro(fm->rhs, N);
        }
        const double nv = fro(v, N);
        if (!(corr <= 4.0 * DBL_EPSILON * nv))
            return -1; /* refinement did not converge: X too ill-conditioned */
        /* e1 = E v in rhs, e2 = E e1 in y (Y is no longer needed) */
        for (int i = 0; i < n; i++) {
            double complex e1 = 0.0;
            for (int k = 0; k < n; k++)
                e1 += fm->r[i + (size_t)k * N] * v[k];
            fm->rhs[i] = e1;
        }
        for (int i = 0; i < n; i++) {
            double complex e2 = 0.0;
            for (int k = 0; k < n; k++)
                e2 += fm->r[i + (size_t)k * N] * fm->rhs[k];
            fm->y[i] = e2;
        }
        for (int i = 0; i < n; i++) {
            v[i] = (v[i] - fm->rhs[i]) + fm->y[i];
            fm->babs2[(size_t)col * N4 + i] = creal(v[i]) * creal(v[i]) + cimag(v[i]) * cimag(v[i]);
        }
        /* error of b~: the last correction was X^-1 times an accurate residual, so it was the
         * error of v to a relative accuracy of about cond(X) eps; after adding it, v is wrong
         * by its own rounding (eps/2 per component, in the per-term constant) and by
         * cond(X) eps times the correction. Plus the truncated series and the rounding of the
         * small products. */
        double be = 4.0 * ny * nx * DBL_EPSILON * corr +
                    (ne * ne * ne / (1.0 - ne) + 2.0 * n * DBL_EPSILON * ne) * nv;
        berr_max = be > berr_max ? be : berr_max;
    }
    fm->berr = berr_max;
    return 0;
}

void freq_modal_setup(freq_modal *fm, const double *a, const double *b, const double *c,
                      const double *d)
{
    const int n = fm->n, m = fm->m, p = fm->p;
    const size_t N = (size_t)n, NN = N * N, N4 = (size_t)fm->n4;
    fm->usable = 0;
    memcpy(fm->a, a, NN * sizeof(double));
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, fm->a, n, fm->wr, fm->wi, NULL, 1,
                           fm->vr, n, fm->work, fm->lwork) != 0)
        return;
    /* complex eigenvectors of unit 2-norm */
    double lammax = 0;
    for (int j = 0; j < n; j++) {
        const double *v0 = fm->vr + (size_t)j * N;
        double complex *x0 = fm->x + (size_t)j * N;
        fm->lr[j] = fm->wr[j];
        fm->li[j] = fm->wi[j];
        if (fm->wi[j] != 0.0) {
            if (j + 1 >= n || !(fm->wi[j] > 0.0))
                return;
            const double *v1 = v0 + N;
            double complex *x1 = x0 + N;
            for (int i = 0; i < n; i++) {
                x0[i] = v0[i] + I * v1[i];
                x1[i] = v0[i] - I * v1[i];
            }
            fm->lr[j + 1] = fm->wr[j + 1];
            fm->li[j + 1] = fm->wi[j + 1];
        } else {
            for (int i = 0; i < n; i++)
                x0[i] = v0[i];
        }
        int last = fm->wi[j] != 0.0 ? j + 1 : j;
        for (int k = j; k <= last; k++) {
            double complex *xk = fm->x + (size_t)k * N;
            double nrm = fro(xk, N);
            if (!(nrm > 0.0))
                return;
            for (int i = 0; i < n; i++)
                xk[i] /= nrm;
            double mag = hypot(fm->lr[k], fm->li[k]);
            lammax = mag > lammax ? mag : lammax;
        }
        j = last;
    }
    /* Y = X^-1 */
    memcpy(fm->xlu, fm->x, NN * sizeof(double complex));
    if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, n, n, fm->xlu, n, fm->ipiv) != 0)
        return;
    memcpy(fm->y, fm->xlu, NN * sizeof(double complex));
    if (LAPACKE_zgetri_work(LAPACK_COL_MAJOR, n, fm->y, n, fm->ipiv, fm->zwork, fm->lzwork) != 0)
        return;
    const double ny = fro(fm->y, NN), nx = sqrt((double)n);
    if (!(ny * nx < 1e10))
        return;
    /* R = A X - X L to quadruple-like accuracy; A by rows in fm->a (dgeev is done with it) */
    double na = 0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++) {
            fm->a[(size_t)i * N + k] = a[i + (size_t)k * N];
            na += a[i + (size_t)k * N] * a[i + (size_t)k * N];
        }
    na = sqrt(na);
    residual(fm);
    /* F = Y R */
    const double complex one = 1.0, zero = 0.0;
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, &one, fm->y, n, fm->r, n,
                &zero, fm->f, n);
    /* E (in fm->r, free now) and what is left of F's off-diagonal part */
    double fs2 = 0, nf2 = 0, ne2 = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double complex fij = fm->f[i + (size_t)j * N], eij = 0.0;
            nf2 += creal(fij) * creal(fij) + cimag(fij) * cimag(fij);
            if (i == j) {
                fm->lor[i] = creal(fij);
                fm->loi[i] = cimag(fij);
            } else {
                double complex gap = (fm->lr[j] - fm->lr[i]) + I * (fm->li[j] - fm->li[i]);
                if (fij == 0.0) {
                    /* nothing to correct (an exactly repeated eigenvalue gives 0 / 0) */
                } else if (cabs(fij) <= 1e-4 * cabs(gap)) {
                    eij = fij / gap;
                    ne2 += creal(eij) * creal(eij) + cimag(eij) * cimag(eij);
                } else {
                    fs2 += creal(fij) * creal(fij) + cimag(fij) * cimag(fij);
                }
            }
            fm->r[i + (size_t)j * N] = eij;
        }
    const double nf = sqrt(nf2), ne = sqrt(ne2);
    if (!(ne < 0.01))
        return;
    /* what F's entries may be wrong by: R rounded to double (eps ||Y|| ||R||, R ~ X F), the
     * product Y R (n eps ||Y|| ||R||), and the inverse's error acting on R (||Y X - I|| ||F||,
     * bounded by n eps ||Y|| ||X|| ||F||); ||R|| <= ||X|| ||F|| */
    const double slack = (2.0 * n + 1.0) * DBL_EPSILON * ny * nx * nf;
    const double k2 = nf * ne + ne * (nf + nf * ne) / (1.0 - ne);
    fm->foff = sqrt(fs2) + k2 + slack;
    fm->fdiag = k2 + slack;
    if (!isfinite(fm->foff))
        return;
    (void)na;
    (void)lammax;
    c_tilde(fm, c);
    if (b_tilde(fm, b, ny, nx, ne) != 0)
        return;
    /* absolute error of c~: the compensated accumulation (2 (n eps)^2 ||C|| ||X||, Ogita, Rump
     * and Oishi 2005, Theorem 4.4) and the small product's rounding */
    double ncmax = 0;
    for (int r = 0; r < p; r++) {
        double nc = 0, ncx = 0;
        for (int k = 0; k < n; k++)
            nc += c[r + (size_t)k * p] * c[r + (size_t)k * p];
        for (int j = 0; j < n; j++)
            ncx += fm->cabs2[(size_t)r * N4 + j];
        double e = 2.0 * (n * DBL_EPSILON) * (n * DBL_EPSILON) * sqrt(nc) * nx +
                   2.0 * n * DBL_EPSILON * ne * sqrt(ncx);
        ncmax = e > ncmax ? e : ncmax;
    }
    fm->cerr = ncmax;
    /* residues c~_ri b~_ic, channel (r, col) at offset (r + col p) n */
    for (int col = 0; col < m; col++)
        for (int r = 0; r < p; r++) {
            size_t off0 = ((size_t)r + (size_t)col * p) * N4;
            for (int i = 0; i < n; i++) {
                /* the product in extended precision, rounded once */
                double complex cf = fm->f[(size_t)r * N + i], bf = fm->bt[i + (size_t)col * N];
                long double tr = (long double)creal(cf) * creal(bf) - (long double)cimag(cf) * cimag(bf);
                long double ti = (long double)creal(cf) * cimag(bf) + (long double)cimag(cf) * creal(bf);
                double complex t = (double)tr + I * (double)ti;
                fm->resr[off0 + i] = creal(t);
                fm->resi[off0 + i] = cimag(t);
                fm->rabs2[off0 + i] = creal(t) * creal(t) + cimag(t) * cimag(t);
            }
            fm->d[r + (size_t)col * p] = d[r + (size_t)col * p];
        }
    fm->usable = 1;
}

/* One entry again with the terms computed and summed in extended precision (x87 long double,
 * 64-bit significand): only the data's rounding remains (round2), for the points where the
 * double pass's bound is dominated by the rounding of a cancelling sum. */
static int extended_pass(const freq_modal *fm, double complex s, int r, int col, double small,
                         double rtol, double complex *g)
{
    const int n = fm->n, p = fm->p;
    const size_t off0 = ((size_t)r + (size_t)col * p) * (size_t)fm->n4;
    const double *rr = fm->resr + off0, *ri = fm->resi + off0;
    const long double sr = creal(s), si = cimag(s);
    long double hr = fm->d[r + (size_t)col * p], hi = 0.0L, s1 = 0.0L;
    for (int i = 0; i < n; i++) {
        long double dr = (sr - fm->lr[i]) - fm->lor[i];
        long double di = (si - fm->li[i]) - fm->loi[i];
        long double w = 1.0L / (dr * dr + di * di);
        long double xr = dr * w, xi = -di * w;
        long double tr = rr[i] * xr - ri[i] * xi;
        long double ti = rr[i] * xi + ri[i] * xr;
        hr += tr;
        hi += ti;
        s1 += fabsl(tr) + fabsl(ti);
    }
    const double bound = fm->round2 * (double)(s1 + fabsl((long double)fm->d[r + (size_t)col * p])) + small;
    const double gr = (double)hr, gi = (double)hi;
    /* the final rounding to double adds eps/2 |G| */
    if (!(bound * bound <= (rtol - 0.5 * DBL_EPSILON) * (rtol - 0.5 * DBL_EPSILON) * (gr * gr + gi * gi)))
        return 0;
    *g = gr + I * gi;
    return 1;
}

/* Four lanes at a time with GCC's vector extensions: plain SSE2 pairs on the baseline x86-64,
 * one AVX register where the processor has AVX2 (the clone is chosen when the library is
 * loaded). Any order of summation satisfies the same bound. */
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

/* (macros, not functions: a function returning an AVX vector changes the ABI) */
#define LD4(dst, ptr) memcpy(&(dst), (ptr), sizeof(v4d))
#define ST4(ptr, src) memcpy((ptr), &(src), sizeof(v4d))
#define ABS4(v) ((v4d)((v4i)(v) & absmask))
#define HSUM(v) (((v)[0] + (v)[1]) + ((v)[2] + (v)[3]))

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx2", "default")))
#endif
static int eval_clone(freq_modal *fm, double complex s, double rtol, double complex *G);

/* a static clone behind a plain function: GCC 12 gives a non-static target_clones function's
   ifunc default visibility whatever -fvisibility says, which exported it from libtrike.so */
int freq_modal_eval(freq_modal *fm, double complex s, double rtol, double complex *G)
{
    return eval_clone(fm, s, rtol, G);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx2", "default")))
#endif
static int eval_clone(freq_modal *fm, double complex s, double rtol, double complex *G)
{
    if (!fm->usable || !(rtol > 0.0))
        return 0;
    const int m = fm->m, p = fm->p, n4 = fm->n4;
    const size_t N4 = (size_t)n4;
    const v4d sr = {creal(s), creal(s), creal(s), creal(s)};
    const v4d si = {cimag(s), cimag(s), cimag(s), cimag(s)};
    const v4d one = {1.0, 1.0, 1.0, 1.0};
    const v4i absmask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL,
                         0x7fffffffffffffffLL};
    v4d qm = {0, 0, 0, 0};
    for (int i = 0; i < n4; i += 4) {
        v4d lr, li, lor, loi;
        LD4(lr, fm->lr + i);
        LD4(li, fm->li + i);
        LD4(lor, fm->lor + i);
        LD4(loi, fm->loi + i);
        v4d dr = (sr - lr) - lor;
        v4d di = (si - li) - loi;
        v4d w = one / (dr * dr + di * di);
        v4d xr = dr * w, xi = -di * w;
        ST4(fm->q2 + i, w);
        ST4(fm->invr + i, xr);
        ST4(fm->invi + i, xi);
        /* w is not NaN unless s - lambda is; a NaN lane makes qm NaN through the sum */
        qm = qm + w;
    }
    const double qsum = HSUM(qm);
    if (!(qsum <= DBL_MAX))
        return 0; /* at a pole, or overflow, or NaN */
    /* sum q2 >= max q2: f = ||F_o|| max 1/|s - lambda| is bounded by the sum */
    const double fq2 = fm->foff * fm->foff * qsum;
    if (!(fq2 < 0.0625))
        return 0;
    const double fq = sqrt(fq2);
    const double tail = fm->fdiag + fm->foff * fq / (1.0 - fq);
    const double ebc2 = fm->berr * fm->berr + fm->cerr * fm->cerr;
    for (int col = 0; col < m; col++) {
        const double *ba = fm->babs2 + (size_t)col * N4;
        for (int r = 0; r < p; r++) {
            const size_t off0 = ((size_t)r + (size_t)col * p) * N4;
            const double *rr = fm->resr + off0, *ri = fm->resi + off0, *ra = fm->rabs2 + off0;
            const double *ca = fm->cabs2 + (size_t)r * N4;
            const double dd = fm->d[r + (size_t)col * p];
            v4d ahr = {0, 0, 0, 0}, ahi = ahr, as1 = ahr, au2 = ahr, av2 = ahr, aw2 = ahr;
            for (int i = 0; i < n4; i += 4) {
                v4d xr, xi, q, cr, cim, c2, b2, r2;
                LD4(xr, fm->invr + i);
                LD4(xi, fm->invi + i);
                LD4(q, fm->q2 + i);
                LD4(cr, rr + i);
                LD4(cim, ri + i);
                LD4(c2, ca + i);
                LD4(b2, ba + i);
                LD4(r2, ra + i);
                v4d tr = cr * xr - cim * xi;
                v4d ti = cr * xi + cim * xr;
                ahr += tr;
                ahi += ti;
                as1 += ABS4(tr) + ABS4(ti);
                au2 += c2 * q;
                av2 += b2 * q;
                aw2 += r2 * q * q;
            }
            const double hr = dd + HSUM(ahr), hi = HSUM(ahi), s1 = HSUM(as1);
            const double u2 = HSUM(au2), v2 = HSUM(av2), w2 = HSUM(aw2);
            const double uv2 = u2 * v2;
            double cross = uv2 - w2 + 4.0 * DBL_EPSILON * uv2;
            cross = cross > 0.0 ? cross : 0.0;
            /* the three small terms foff sqrt(cross) + tail sqrt(uv2) + berr |u| + cerr |v|,
             * bounded with one square root by Cauchy-Schwarz: (a + b + c + d)^2 <=
             * 4 (a^2 + b^2 + c^2 + d^2) */
            const double small = sqrt(4.0 * (fm->foff * fm->foff * cross + tail * tail * uv2 +
                                             ebc2 * (u2 + v2)));
            const double bound = fm->round * (s1 + fabs(dd)) + small;
            const double mag2 = hr * hr + hi * hi;
            if (bound * bound <= rtol * rtol * mag2) {
                G[r + (size_t)col * p] = hr + I * hi;
                continue;
            }
            /* the extended pass can only remove the rounding part */
            const double bound2 = fm->round2 * (s1 + fabs(dd)) + small;
            if (!fm->extended || !(bound2 * bound2 <= 0.25 * rtol * rtol * mag2))
                return 0;
            if (!extended_pass(fm, s, r, col, small, rtol, G + r + (size_t)col * p))
                return 0;
        }
    }
    return 1;
}
