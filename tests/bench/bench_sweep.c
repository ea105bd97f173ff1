/* bench_sweep: the default vehicle's modal sweep over N speeds (default 10^5, 1..20 m/s):
 * trike_sweep_run (continuation along the grid with a full eigendecomposition every 256
 * speeds and wherever continuation is not safe, tracking, refinement and critical speeds;
 * docs/theory.md 10) with 1 and 2 threads, median of R repeats. Writes OUTDIR/sweep_A.txt: the
 * coefficients of A(u) = A_m / u + A_0 + u A_1 (recovered from A(1), A(2), A(4)) so that the
 * Octave side times eig over the same matrices.
 *   bench_sweep OUTDIR [N] [R]
 */
#include <stdio.h>
#include <stdlib.h>
#include <trike/trike.h>
#include "bench.h"

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    int N = argc > 2 ? atoi(argv[2]) : 100000, R = argc > 3 ? atoi(argv[3]) : 3;
    trike_model *m;
    trike_diag d;
    if (trike_model_read_default(NULL, 0, &m, &d) != TRIKE_OK)
        return 3;
    const int n = trike_model_nstates(m);
    /* A(u) coefficients */
    trike_eval *ev;
    trike_eval_alloc(m, &ev);
    double *a[3];
    const double us[3] = {1.0, 2.0, 4.0};
    for (int q = 0; q < 3; q++) {
        const trike_ss *sys;
        a[q] = malloc((size_t)n * n * sizeof(double));
        trike_eval_at(ev, us[q], &sys, NULL);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                a[q][i + (size_t)j * n] = TRIKE_MAT_AT(sys->A, i, j);
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/sweep_A.txt", argv[1]);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return 2;
    fprintf(fp, "%d\n", n);
    /* [1 1 1; 1/2 1 2; 1/4 1 4] [am; a0; a1] = [A1; A2; A4], solved by hand */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double y1 = a[0][i + (size_t)j * n], y2 = a[1][i + (size_t)j * n], y4 = a[2][i + (size_t)j * n];
                /* Cramer's rule on the 3x3 system */
                double det = 1.0 * (1 * 4 - 2 * 1) - 1.0 * (0.5 * 4 - 2 * 0.25) + 1.0 * (0.5 * 1 - 1 * 0.25);
                double dm = y1 * (1 * 4 - 2 * 1) - 1.0 * (y2 * 4 - 2 * y4) + 1.0 * (y2 * 1 - 1 * y4);
                double d0 = 1.0 * (y2 * 4 - 2 * y4) - y1 * (0.5 * 4 - 2 * 0.25) + 1.0 * (0.5 * y4 - y2 * 0.25);
                double d1 = 1.0 * (1 * y4 - y2 * 1) - 1.0 * (0.5 * y4 - y2 * 0.25) + y1 * (0.5 * 1 - 1 * 0.25);
                double v = c == 0 ? dm / det : c == 1 ? d0 / det : d1 / det;
                fprintf(fp, "%.17g%c", v, j + 1 < n ? ' ' : '\n');
            }
    fclose(fp);
    double *u = malloc((size_t)N * sizeof *u), t1[16], t2[16];
    for (int k = 0; k < N; k++)
        u[k] = 1.0 + 19.0 * k / (N - 1);
    for (int th = 1; th <= 2; th++)
        for (int r = 0; r < R; r++) {
            trike_sweep sw;
            trike_sweep_opts o = {th, 10, 1e-12, 0, NULL, NULL};
            double t0 = now();
            if (trike_sweep_run(m, u, N, &o, &sw, NULL) != TRIKE_OK)
                return 3;
            (th == 1 ? t1 : t2)[r] = (now() - t0) / N * 1e6;
            if (r == 0 && th == 1)
                printf("trike sweep: %d states, %d speeds (%d after refinement), %d critical speeds\n", n, N,
                       sw.npts, sw.ncrit);
            trike_sweep_free(&sw);
        }
    sort_times(t1, R);
    sort_times(t2, R);
    printf("trike sweep, 1 thread:  median %.3f us/speed\n", t1[R / 2]);
    printf("trike sweep, 2 threads: median %.3f us/speed\n", t2[R / 2]);
    free(u);
    for (int q = 0; q < 3; q++)
        free(a[q]);
    trike_eval_free(ev);
    trike_model_free(m);
    return 0;
}
