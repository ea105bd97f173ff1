/* bench_sim: the default vehicle's ride response (its state space at 40 km/h, every input
 * driven by a road-like signal) over N steps of 1 ms: trike_sim_discretize + trike_sim_run,
 * median of R repeats, in us per step. Writes OUTDIR/sim_sys.txt (A, B, C, D) for the Octave
 * (lsim) and scipy (signal.lsim) sides.
 *   bench_sim OUTDIR [N] [R]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <trike/trike.h>
#include "bench.h"

static void dump(FILE *fp, const trike_mat *m)
{
    fprintf(fp, "%d %d\n", m->rows, m->cols);
    for (int i = 0; i < m->rows; i++)
        for (int j = 0; j < m->cols; j++)
            fprintf(fp, "%.17g%c", TRIKE_MAT_AT(*m, i, j), j + 1 < m->cols ? ' ' : '\n');
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    long N = argc > 2 ? atol(argv[2]) : 1000000;
    int R = argc > 3 ? atoi(argv[3]) : 3;
    trike_model *m;
    trike_diag d;
    if (trike_model_read_default(NULL, 0, &m, &d) != TRIKE_OK)
        return 3;
    trike_eval *ev;
    const trike_ss *sys;
    trike_eval_alloc(m, &ev);
    trike_eval_at(ev, 40.0 / 3.6, &sys, NULL);
    char path[1024];
    snprintf(path, sizeof path, "%s/sim_sys.txt", argv[1]);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return 2;
    dump(fp, &sys->A);
    dump(fp, &sys->B);
    dump(fp, &sys->C);
    dump(fp, &sys->D);
    fclose(fp);
    const int n = sys->n, mi = sys->m, p = sys->p;
    double *w = malloc((size_t)N * mi * sizeof *w), *y = malloc((size_t)N * p * sizeof *y), t[32];
    if (!w || !y)
        return 3;
    for (long k = 0; k < N; k++)
        for (int j = 0; j < mi; j++)
            w[(size_t)k * mi + j] = 0.01 * sin(0.013 * (double)k + j) + 0.003 * sin(0.17 * (double)k);
    trike_sim_ws *ws;
    trike_sim_ws_alloc(&ws, n, mi, p);
    for (int r = 0; r < R && r < 32; r++) {
        double t0 = now();
        trike_sim_discretize(sys, 1e-3, ws);
        trike_sim_run(ws, NULL, w, (int)N, y);
        t[r] = (now() - t0) / (double)N * 1e6;
    }
    sort_times(t, R);
    printf("trike sim: %d states, %d inputs, %d outputs, %ld steps: median %.4f us/step [y %.6g]\n", n, mi, p, N,
           t[R / 2], y[(size_t)(N - 1) * p]);
    trike_sim_ws_free(ws);
    free(w);
    free(y);
    trike_eval_free(ev);
    trike_model_free(m);
    return 0;
}
