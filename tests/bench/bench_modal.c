/* bench_modal: modal analysis of the benchmark bicycle at N speeds (default 10^5) spread over
 * 0..10 m/s (1..20 m/s for models undefined at 0): build the state space at u (trike_eval_at) and find the eigenvalues with
 * eigenvectors, shapes and condition numbers (trike_modal, TRIKE_MODAL_FULL), or eigenvalues
 * only (--values). Prints the median over R repeats (default 7) of microseconds per speed.
 *
 *   bench_modal MODEL.yaml [N] [R] [--values]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <trike/trike.h>
#include "bench.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_modal MODEL.yaml [N] [R] [--values]\n");
        return 2;
    }
    long n = argc > 2 ? atol(argv[2]) : 100000;
    int reps = argc > 3 ? atoi(argv[3]) : 7;
    int flags = argc > 4 && !strcmp(argv[4], "--values") ? TRIKE_MODAL_VALUES_ONLY : TRIKE_MODAL_FULL;
    if (n < 2 || reps < 1 || reps > 101)
        return 2;
    trike_model *model;
    trike_diag d;
    if (trike_model_read_file(argv[1], NULL, 0, &model, &d) != TRIKE_OK) {
        fprintf(stderr, "%s:%d:%d: %s\n", d.file, d.line, d.column, d.message);
        return 2;
    }
    int ns = trike_model_nstates(model);
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
    if (trike_eval_alloc(model, &ev) || trike_modal_ws_alloc(&ws, ns) ||
        trike_modes_alloc(&modes, ns, trike_model_ncoords(model)))
        return 3;
    double t[101], check = 0.0;
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        for (long i = 0; i < n; i++) {
            double u = trike_model_needs_speed(model) ? 1.0 + 19.0 * (double)i / (double)(n - 1)
                                                      : 10.0 * (double)i / (double)(n - 1);
            const trike_ss *sys;
            if (trike_eval_at(ev, u, &sys, NULL) != TRIKE_OK ||
                trike_modal(&sys->A, flags, &modes, ws) != TRIKE_OK)
                return 3;
            check += creal(modes.eigenvalues[0]);
        }
        t[r] = (now() - t0) / (double)n * 1e6;
    }
    sort_times(t, reps);
    printf("trike %s: %ld speeds, %d states: median %.3f us/speed (min %.3f, max %.3f) [checksum %.6g]\n",
           flags ? "eigenvalues only" : "full modal analysis", n, ns, t[reps / 2], t[0],
           t[reps - 1], check);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return 0;
}
