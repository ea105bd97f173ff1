/* trike bode: frequency response of one channel (docs/cli.md#bode). */
#include <stdlib.h>
#include "cli.h"

static const char usage[] =
    "usage: trike bode [MODEL.yaml] [--input NAME|K] [--output NAME|K] [--speed U]\n"
    "                  [--freq A:B:N | F1,F2,...] [--rad] [--rtol R] [--plot FILE.svg|FILE.png]\n"
    "                  [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Frequency response H(jw) = output / input: magnitude (absolute and dB) and phase, continuous\n"
    "over the grid. --freq in Hz (log-spaced A..B, N points) or rad/s with --rad; default: 400\n"
    "points from a decade below the slowest pole or zero to a decade above the fastest.\n"
    "--rtol R: a point is taken from the modal evaluation when its error bound is at most R\n"
    "relative (default 1e-13), else solved (Hessenberg, refined); 0 solves every point.\n";

int cmd_bode(int argc, char **argv)
{
    cli_opts o = {0};
    int code = cli_parse(argc, argv, &o, CLI_SPEED | CLI_CHANNEL | CLI_FREQ | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    trike_tf_ws *ws = NULL;
    trike_freq_ws *fw = NULL;
    trike_ss siso = {0};
    trike_tf tf = {0};
    trike_bode bode = {0};
    double *w = NULL;
    int nw = 400;
    const trike_ss *sys;
    double u;
    int in, out;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_channel(&o, model, &in, &out)) >= 0 ||
        (code = cli_system_at(&o, model, &ev, &sys, &u)) >= 0)
        goto done;
    if (o.freq) {
        int prc = trike_parse_freqs(o.freq, o.rad, &w, &nw);
        if (prc != TRIKE_OK) {
            code = cli_fail("--freq '%s': expected A:B:N (N log-spaced points, A, B > 0) or a list "
                            "F1,F2,... (%s)", o.freq, o.rad ? "rad/s" : "Hz");
            goto done;
        }
    } else if (!(w = malloc((size_t)nw * sizeof *w))) {
        code = cli_fail("out of memory");
        goto done;
    }
    int rc = trike_tf_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    /* the channel alone: one solve per point, and the modal path judged on it only */
    if (rc == TRIKE_OK) rc = trike_ss_alloc(&siso, sys->n, 1, 1, 0);
    if (rc == TRIKE_OK) {
        trike_mat_copy(&sys->A, &siso.A);
        for (int i = 0; i < sys->n; i++) {
            TRIKE_MAT_AT(siso.B, i, 0) = TRIKE_MAT_AT(sys->B, i, in);
            TRIKE_MAT_AT(siso.C, 0, i) = TRIKE_MAT_AT(sys->C, out, i);
        }
        TRIKE_MAT_AT(siso.D, 0, 0) = TRIKE_MAT_AT(sys->D, out, in);
    }
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&fw, sys->n, 1, 1);
    if (rc == TRIKE_OK) rc = trike_bode_alloc(&bode, nw, 1, 1);
    if (rc == TRIKE_OK) rc = trike_tf_compute(sys, in, out, &tf, ws);
    if (rc == TRIKE_OK) rc = trike_freq_setup(&siso, fw);
    if (rc == TRIKE_OK) trike_freq_set_tolerance(fw, o.rtol);
    if (rc == TRIKE_OK && !o.freq)
        trike_tf_auto_grid(&tf, w, nw);
    if (rc == TRIKE_OK) rc = trike_bode_compute(&tf, fw, w, nw, &bode);
    if (rc == TRIKE_ESINGULAR) {
        if (!o.quiet)
            fprintf(stderr, "trike: bode: the grid hits a pole on the imaginary axis (|H| = inf there)\n");
        rc = TRIKE_OK;
    }
    if (rc != TRIKE_OK) {
        code = cli_fail("bode: %s", trike_strerror(rc));
        code = rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
        goto done;
    }
    trike_channel_info ch = {u, sys->inputs.name[in], sys->outputs.name[out]};
    if (o.plot) {
        trike_diag d = {0};
        rc = trike_plot_bode(&bode, &ch, o.plot, &d);
        if (rc != TRIKE_OK) {
            code = cli_fail_plot(rc, &d);
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_bode_write(&bode, &ch, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "bode");
    }
done:
    free(w);
    trike_bode_free(&bode);
    trike_freq_ws_free(fw);
    trike_ss_free(&siso);
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
