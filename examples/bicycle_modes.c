/* bicycle_modes: the benchmark bicycle's modes at 5 m/s through the C API.
 *
 *   build/examples/example_bicycle_modes [examples/bicycle-benchmark.yaml]
 *
 * Reads the model file, builds the state-space form at u = 5 m/s and prints each mode. The
 * weave mode should read -0.77534188219585 +- 4.46486771378823 (Meijaard et al. 2007,
 * Table 2); ctest checks that it does. */
#include <stdio.h>
#include <trike/trike.h>

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : TRIKE_EXAMPLE_DIR "/bicycle-benchmark.yaml";
    trike_model *model;
    trike_diag diag;
    int rc = trike_model_read_file(path, NULL, 0, &model, &diag);
    if (rc != TRIKE_OK) {
        char msg[1024];
        trike_diag_format(&diag, msg, sizeof msg);
        fprintf(stderr, "%s\n", msg);
        return 2;
    }
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    const trike_ss *sys = NULL;
    rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, trike_model_nstates(model));
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&modes, trike_model_nstates(model), trike_model_ncoords(model));
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, 5.0, &sys, &diag);
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws);
    if (rc == TRIKE_OK) {
        for (int k = 0; k < modes.count; k++) {
            const trike_mode *m = &modes.mode[k];
            /* the weave is the oscillatory mode; capsize and castor are real */
            printf("%-7s%.15f %s %.14f  (%.4f Hz, zeta %.4f)\n",
                   m->oscillatory ? "weave" : "real", creal(m->eigenvalue),
                   m->oscillatory ? "+-" : "  ", cimag(m->eigenvalue), m->wn_hz, m->zeta);
        }
    } else {
        fprintf(stderr, "bicycle_modes: %s\n", trike_strerror(rc));
    }
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return rc == TRIKE_OK ? 0 : 3;
}
