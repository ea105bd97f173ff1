/* trike bode: frequency response of one channel (docs/cli.md#bode). */
#include <math.h>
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
    "relative (default 1e-13), else solved (Hessenberg, refined); 0 solves every point.\n"
    "--speed U1,U2,... (or A:B:N, at most 64; 8 with --plot): one response per speed on one grid,\n"
    "overlaid in the plot; JSON a list of the single-speed objects, CSV a first column speed_m_s.\n";

#define BODE_MAX_SPEEDS 64

/* the channel's response at speed u on the grid w: tf for the phase's branches, the SISO
 * system alone for the evaluation */
static int bode_at(trike_eval *ev, double u, int in, int out, const cli_opts *o, trike_tf_ws *ws, trike_tf *tf,
                   trike_ss *siso, trike_freq_ws *fw, const double *w, int nw, trike_bode *b, const trike_ss **sysp,
                   int *hits_pole, trike_diag *d)
{
    const trike_ss *sys;
    int rc = trike_eval_at(ev, u, &sys, d);
    if (rc != TRIKE_OK)
        return rc;
    *sysp = sys;
    trike_mat_copy(&sys->A, &siso->A);
    for (int i = 0; i < sys->n; i++) {
        TRIKE_MAT_AT(siso->B, i, 0) = TRIKE_MAT_AT(sys->B, i, in);
        TRIKE_MAT_AT(siso->C, 0, i) = TRIKE_MAT_AT(sys->C, out, i);
    }
    TRIKE_MAT_AT(siso->D, 0, 0) = TRIKE_MAT_AT(sys->D, out, in);
    rc = trike_tf_compute(sys, in, out, tf, ws);
    if (rc == TRIKE_OK) rc = trike_freq_setup(siso, fw);
    if (rc == TRIKE_OK) trike_freq_set_tolerance(fw, o->rtol);
    if (rc == TRIKE_OK && w && (rc = trike_bode_compute(tf, fw, w, nw, b)) == TRIKE_ESINGULAR) {
        *hits_pole = 1; /* |H| = inf at a point: written as such */
        rc = TRIKE_OK;
    }
    return rc;
}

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
    trike_bode bode[BODE_MAX_SPEEDS] = {0};
    trike_channel_info ch[BODE_MAX_SPEEDS];
    double *w = NULL, *us = NULL;
    int nw = 400, nu = 0, in, out, singular = 0;
    const trike_ss *sys;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_channel(&o, model, &in, &out)) >= 0 || (code = cli_speeds(&o, model, &us, &nu)) >= 0)
        goto done;
    if (nu > BODE_MAX_SPEEDS || (o.plot && nu > 8)) {
        code = cli_fail("bode: at most %d speeds (%d with --plot), got %d", BODE_MAX_SPEEDS, 8, nu);
        goto done;
    }
    int rc = trike_eval_alloc(model, &ev);
    trike_diag d = {0};
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, us[0], &sys, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("bode: %s", trike_strerror(rc));
        goto done;
    }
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
    rc = trike_tf_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    if (rc == TRIKE_OK) rc = trike_ss_alloc(&siso, sys->n, 1, 1, 0);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&fw, sys->n, 1, 1);
    for (int r = 0; rc == TRIKE_OK && r < nu; r++)
        rc = trike_bode_alloc(&bode[r], nw, 1, 1);
    /* the automatic grid: a decade beyond the poles and zeros of every speed's channel */
    if (rc == TRIKE_OK && !o.freq) {
        double lo = INFINITY, hi = -INFINITY;
        for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
            rc = bode_at(ev, us[r], in, out, &o, ws, &tf, &siso, fw, NULL, nw, NULL, &sys, &singular, &d);
            if (rc == TRIKE_OK) {
                trike_tf_auto_grid(&tf, w, nw);
                lo = fmin(lo, w[0]);
                hi = fmax(hi, w[nw - 1]);
            }
        }
        if (rc == TRIKE_OK && nu > 1)
            for (int k = 0; k < nw; k++)
                w[k] = pow(10.0, log10(lo) + (log10(hi) - log10(lo)) * k / (nw - 1));
    }
    for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
        rc = bode_at(ev, us[r], in, out, &o, ws, &tf, &siso, fw, w, nw, &bode[r], &sys, &singular, &d);
        ch[r] = (trike_channel_info){us[r], sys->inputs.name[in], sys->outputs.name[out]};
    }
    if (singular && !o.quiet)
        fprintf(stderr, "trike: bode: the grid hits a pole on the imaginary axis (|H| = inf there)\n");
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("bode: %s", trike_strerror(rc));
        code = rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
        goto done;
    }
    if (o.plot) {
        trike_diag pd = {0};
        rc = trike_plot_bode_many(bode, ch, nu, o.plot, &pd);
        if (rc != TRIKE_OK) {
            code = cli_fail_plot(rc, &pd);
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_bode_write_many(bode, ch, nu, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "bode");
    }
done:
    free(w);
    free(us);
    for (int r = 0; r < BODE_MAX_SPEEDS; r++)
        trike_bode_free(&bode[r]);
    trike_freq_ws_free(fw);
    trike_ss_free(&siso);
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
