/* bench_freq: frequency response of random stable SISO systems with n = 4, 20, 50, 200
 * states at 10^4 log-spaced frequencies (1e-2..1e2 rad/s).
 *
 *   bench_freq OUTDIR [REPEATS]
 *
 * For each n it writes OUTDIR/sys_n<N>.txt (A, B, C, D, the frequencies) so that the Octave
 * and scipy sides of tests/bench/run time exactly the same systems, and OUTDIR/ref_n<N>.txt:
 * H at every 25th frequency (every 250th for n = 200) from an independent reference, a dense
 * LU in long double refined with __float128 residuals (accurate to ~1e-19 relative, far below
 * the errors measured). It prints the median time per frequency of trike's default (the modal
 * path where its error bound is at most 1e-13 relative, the refined Hessenberg solve
 * elsewhere), with the bound 1e-14, and of the Hessenberg solve alone with and without
 * refinement; the flop rate against the 8 n^2-per-frequency model; the accuracy (max relative
 * error over the sampled points) of each, and the share of points the modal path answered.
 */
#include <math.h>
#include <quadmath.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <trike/trike.h>
#include "bench.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void) /* xorshift64: deterministic systems for every run */
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* A = Q diag-block Q^T with stable eigenvalues (real and complex, |.| in 0.05..50), Q random
 * orthogonal-ish via Gram-Schmidt; B, C random; D = 0 */
static void make_system(int n, trike_ss *sys)
{
    trike_ss_alloc(sys, n, 1, 1, 0);
    double *T = calloc((size_t)n * n, sizeof(double)), *Q = malloc((size_t)n * n * sizeof(double));
    for (int k = 0; k < n;) {
        double mag = 0.05 * pow(1000.0, urand()), zeta = 0.02 + 0.9 * urand();
        if (k + 1 < n && urand() < 0.7) {
            double re = -zeta * mag, im = mag * sqrt(1 - zeta * zeta);
            T[k + (size_t)k * n] = re;
            T[k + 1 + (size_t)(k + 1) * n] = re;
            T[k + (size_t)(k + 1) * n] = im;
            T[k + 1 + (size_t)k * n] = -im;
            k += 2;
        } else {
            T[k + (size_t)k * n] = -mag;
            k++;
        }
    }
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            Q[i + (size_t)j * n] = urand() - 0.5;
        for (int q = 0; q < j; q++) {
            double dot = 0;
            for (int i = 0; i < n; i++)
                dot += Q[i + (size_t)q * n] * Q[i + (size_t)j * n];
            for (int i = 0; i < n; i++)
                Q[i + (size_t)j * n] -= dot * Q[i + (size_t)q * n];
        }
        double nr = 0;
        for (int i = 0; i < n; i++)
            nr += Q[i + (size_t)j * n] * Q[i + (size_t)j * n];
        nr = sqrt(nr);
        for (int i = 0; i < n; i++)
            Q[i + (size_t)j * n] /= nr;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double acc = 0;
            for (int k = 0; k < n; k++)
                for (int l = 0; l < n; l++)
                    acc += Q[i + (size_t)k * n] * T[k + (size_t)l * n] * Q[j + (size_t)l * n];
            TRIKE_MAT_AT(sys->A, i, j) = acc;
        }
    for (int i = 0; i < n; i++) {
        TRIKE_MAT_AT(sys->B, i, 0) = urand() - 0.5;
        TRIKE_MAT_AT(sys->C, 0, i) = urand() - 0.5;
    }
    free(T);
    free(Q);
}

/* reference H(jw): long double LU with partial pivoting, refined with __float128 residuals */
static long double complex reference(const trike_ss *s, double w)
{
    const int n = s->n;
    long double complex *M = malloc((size_t)n * n * sizeof *M), *x = malloc((size_t)n * sizeof *x),
                        *r = malloc((size_t)n * sizeof *r);
    int *piv = malloc((size_t)n * sizeof *piv);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            M[i + (size_t)j * n] = (i == j ? I * (long double)w : 0) - TRIKE_MAT_AT(s->A, i, j);
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (cabsl(M[i + (size_t)k * n]) > cabsl(M[p + (size_t)k * n]))
                p = i;
        piv[k] = p;
        for (int j = 0; j < n; j++) {
            long double complex t = M[k + (size_t)j * n];
            M[k + (size_t)j * n] = M[p + (size_t)j * n];
            M[p + (size_t)j * n] = t;
        }
        for (int i = k + 1; i < n; i++) {
            M[i + (size_t)k * n] /= M[k + (size_t)k * n];
            for (int j = k + 1; j < n; j++)
                M[i + (size_t)j * n] -= M[i + (size_t)k * n] * M[k + (size_t)j * n];
        }
    }
    for (int i = 0; i < n; i++)
        x[i] = 0;
    for (int it = 0; it < 3; it++) {
        for (int i = 0; i < n; i++) { /* r = b - (jw I - A) x in quad precision */
            __float128 re = TRIKE_MAT_AT(s->B, i, 0), im = 0;
            re -= -(__float128)w * cimagl(x[i]);
            im -= (__float128)w * creall(x[i]);
            for (int j = 0; j < n; j++) {
                re += (__float128)TRIKE_MAT_AT(s->A, i, j) * creall(x[j]);
                im += (__float128)TRIKE_MAT_AT(s->A, i, j) * cimagl(x[j]);
            }
            r[i] = (long double)re + I * (long double)im;
        }
        for (int k = 0; k < n; k++) {
            long double complex t = r[k];
            r[k] = r[piv[k]];
            r[piv[k]] = t;
        }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < i; j++)
                r[i] -= M[i + (size_t)j * n] * r[j];
        for (int i = n - 1; i >= 0; i--) {
            for (int j = i + 1; j < n; j++)
                r[i] -= M[i + (size_t)j * n] * r[j];
            r[i] /= M[i + (size_t)i * n];
        }
        for (int i = 0; i < n; i++)
            x[i] += r[i];
    }
    __float128 hr = 0, hi = 0;
    for (int i = 0; i < n; i++) {
        hr += (__float128)TRIKE_MAT_AT(s->C, 0, i) * creall(x[i]);
        hi += (__float128)TRIKE_MAT_AT(s->C, 0, i) * cimagl(x[i]);
    }
    free(M);
    free(x);
    free(r);
    free(piv);
    return (long double)hr + I * (long double)hi;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_freq OUTDIR [REPEATS]\n");
        return 2;
    }
    const int reps = argc > 2 ? atoi(argv[2]) : 5, NW = 10000;
    const int sizes[] = {4, 20, 50, 200};
    double *w = malloc(NW * sizeof *w);
    for (int k = 0; k < NW; k++)
        w[k] = pow(10.0, -2.0 + 4.0 * k / (NW - 1));
    printf("%-5s %-26s %12s %12s %14s %10s\n", "n", "method", "us/freq", "Gflop/s", "max rel error",
           "modal");
    for (size_t t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t];
        const int STEP = n <= 50 ? 25 : 250;
        trike_ss sys;
        make_system(n, &sys);
        char path[1024];
        snprintf(path, sizeof path, "%s/sys_n%d.txt", argv[1], n);
        FILE *fp = fopen(path, "w");
        if (!fp)
            return 2;
        fprintf(fp, "%d %d\n", n, NW);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                fprintf(fp, "%.17g%c", TRIKE_MAT_AT(sys.A, i, j), j + 1 < n ? ' ' : '\n');
        for (int i = 0; i < n; i++)
            fprintf(fp, "%.17g%c", TRIKE_MAT_AT(sys.B, i, 0), i + 1 < n ? ' ' : '\n');
        for (int i = 0; i < n; i++)
            fprintf(fp, "%.17g%c", TRIKE_MAT_AT(sys.C, 0, i), i + 1 < n ? ' ' : '\n');
        for (int k = 0; k < NW; k++)
            fprintf(fp, "%.17g%c", w[k], k + 1 < NW ? ' ' : '\n');
        fclose(fp);
        /* reference at every STEP-th frequency */
        int nref = NW / STEP;
        long double complex *ref = malloc((size_t)nref * sizeof *ref);
        snprintf(path, sizeof path, "%s/ref_n%d.txt", argv[1], n);
        fp = fopen(path, "w");
        for (int q = 0; q < nref; q++) {
            ref[q] = reference(&sys, w[q * STEP]);
            fprintf(fp, "%d %.21Lg %.21Lg\n", q * STEP + 1, creall(ref[q]), cimagl(ref[q]));
        }
        fclose(fp);
        trike_freq_ws *ws;
        trike_freq_ws_alloc(&ws, n, 1, 1);
        trike_freq_setup(&sys, ws);
        double complex *G = malloc(NW * sizeof *G);
        /* default (modal path, bound 1e-13, with the refined Hessenberg fallback), a tighter
         * bound, then the Hessenberg solve alone with and without refinement */
        static const struct { const char *name; double rtol; int refine; } variants[] = {
            {"trike", TRIKE_FREQ_DEFAULT_RTOL, 1},
            {"trike --rtol 1e-14", 1e-14, 1},
            {"trike --rtol 0", 0.0, 1},
            {"trike --rtol 0, unrefined", 0.0, 0}};
        for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
            trike_freq_set_tolerance(ws, variants[v].rtol);
            trike_freq_set_refinement(ws, variants[v].refine);
            double tm[64];
            unsigned long nmodal = 0, nsolved = 0;
            for (int r = 0; r < reps; r++) {
                double t0 = now();
                trike_freq_setup(&sys, ws); /* set-up counted: the whole job */
                trike_freq_response(ws, w, NW, G);
                tm[r] = (now() - t0) / NW * 1e6;
                trike_freq_counts(ws, &nmodal, &nsolved);
            }
            sort_times(tm, reps);
            double err = 0;
            for (int q = 0; q < nref; q++) {
                long double complex d = G[q * STEP] - ref[q];
                err = fmax(err, (double)(cabsl(d) / cabsl(ref[q])));
            }
            printf("%-5d %-26s %12.3f %12.3f %14.3g %9.1f%%\n", n, variants[v].name, tm[reps / 2],
                   8.0 * n * n / (tm[reps / 2] * 1e3), err, 100.0 * nmodal / (nmodal + nsolved));
        }
        free(G);
        free(ref);
        trike_freq_ws_free(ws);
        trike_ss_free(&sys);
    }
    free(w);
    return 0;
}
