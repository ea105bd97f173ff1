/* A --vary map's cost against one long sweep (issue 28 item 1): the map of the default vehicle
 * over steering.trail 0.03..0.1 (11) x steering.damping 0..20 (11) at 20 speeds 1..20 m/s, one
 * thread, its speeds counted after refinement; then one sweep over that many speeds. The ratio
 * of their times is what item 1 asks to be at most 4. Median of REPEATS.
 *   bench_map [REPEATS (3)]
 */
#include <stdio.h>
#include <stdlib.h>
#include "bench.h"
#include "trike/trike.h"

int main(int argc, char **argv)
{
    const int reps = argc > 1 ? atoi(argv[1]) : 3;
    trike_model *m;
    trike_diag d;
    if (trike_model_read_default(NULL, 0, &m, &d) != TRIKE_OK)
        return 1;
    double us[20];
    for (int i = 0; i < 20; i++)
        us[i] = 1.0 + 19.0 * i / 19.0;
    trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
    trike_vary_axis ax[2] = {{"steering.trail", 0.03, 0.1, 11, TRIKE_VARY_GRID}, {"steering.damping", 0.0, 20.0, 11, TRIKE_VARY_GRID}};
    double tm[16], tl[16];
    long total = 0;
    for (int r = 0; r < reps && r < 16; r++) {
        double t0 = now();
        trike_vary v;
        if (trike_vary_run(m, ax, 2, us, 20, &so, &v, &d) != TRIKE_OK)
            return 1;
        tm[r] = now() - t0;
        trike_vary_free(&v);
        /* the speeds the map's points evaluate after refinement: each point's sweep again */
        if (r == 0) {
            for (int i = 0; i < 11; i++)
                for (int j = 0; j < 11; j++) {
                    trike_model *a, *b;
                    trike_model_with_param(m, "steering.trail", trike_vary_value(&ax[0], i), &a, &d);
                    trike_model_with_param(a, "steering.damping", trike_vary_value(&ax[1], j), &b, &d);
                    trike_sweep sw;
                    if (trike_sweep_run(b, us, 20, &so, &sw, &d) == TRIKE_OK)
                        total += sw.npts;
                    trike_sweep_free(&sw);
                    trike_model_free(b);
                    trike_model_free(a);
                }
        }
        double *u = malloc((size_t)total * sizeof *u);
        for (long k = 0; k < total; k++)
            u[k] = 1.0 + 19.0 * (double)k / (double)(total - 1);
        t0 = now();
        trike_sweep sw;
        if (trike_sweep_run(m, u, (int)total, &so, &sw, &d) != TRIKE_OK)
            return 1;
        tl[r] = now() - t0;
        trike_sweep_free(&sw);
        free(u);
    }
    sort_times(tm, reps);
    sort_times(tl, reps);
    printf("map 11 x 11 x 20 speeds on 1 thread: %.3f s (%ld speeds after refinement, %.1f us each); one sweep of %ld "
           "speeds: %.3f s (%.1f us each); ratio %.1fx (issue 28 asks for at most 4x)\n",
           tm[reps / 2], total, 1e6 * tm[reps / 2] / total, total, tl[reps / 2], 1e6 * tl[reps / 2] / total,
           tm[reps / 2] / tl[reps / 2]);
    trike_model_free(m);
    return 0;
}
