/* The frequency responses of one channel at several speeds on one grid, for trike bode and
 * the Nyquist plot of trike margins (cli.h: cli_responses). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"

/* the channel's response at speed u on the grid w: tf for the phase's branches, the SISO
 * system alone for the evaluation */
static int bode_at(trike_eval *ev, double u, int in, int out, const cli_opts *o, trike_tf_ws *ws, trike_tf *tf,
                   trike_ss *siso, trike_freq_ws *fw, const double *w, int nw, trike_bode *b, const trike_ss **sysp,
                   int *hits_pole, trike_diag *d)
{
    const trike_ss *sys;
    int rc = cli_eval(ev, u, &sys, d);
    if (rc != TRIKE_OK)
        return rc;
    *sysp = sys;
    rc = trike_tf_compute(sys, in, out, tf, ws);
    if (rc == TRIKE_OK) rc = trike_ss_channel(sys, in, out, siso);
    if (rc == TRIKE_OK) rc = trike_freq_setup(siso, fw);
    if (rc == TRIKE_OK) trike_freq_set_tolerance(fw, o->rtol);
    if (rc == TRIKE_OK && w && (rc = trike_bode_compute(tf, fw, w, nw, b)) == TRIKE_ESINGULAR) {
        *hits_pole = 1; /* |H| = inf at a point: written as such */
        rc = TRIKE_OK;
    }
    return rc;
}

int cli_responses(const cli_opts *o, const trike_model *model, int in, int out, const double *us, int nu,
                  trike_bode *bode, trike_channel_info *ch)
{
    trike_eval *ev = NULL;
    trike_tf_ws *ws = NULL;
    trike_freq_ws *fw = NULL;
    trike_ss siso = {0};
    trike_tf tf = {0};
    double *w = NULL;
    int nw = 400, singular = 0, code = -1;
    const trike_ss *sys;
    trike_diag d = {0};
    int rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = cli_eval(ev, us[0], &sys, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("%s: %s", o->cmd, trike_strerror(rc));
        goto done;
    }
    if (o->freq) {
        int prc = cli_parse_freqs(o->freq, o->rad, &w, &nw);
        if (prc != TRIKE_OK) {
            code = cli_fail("--freq '%s': expected A:B:N (N log-spaced points, A, B > 0) or a list "
                            "F1,F2,... (%s)", o->freq, o->rad ? "rad/s" : "Hz");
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
    /* the automatic grid: a decade beyond the poles and zeros of every speed's channel, and
     * half a decade beyond every margin crossing (a gain crossover at 2274 Hz lay past a grid
     * ending at 160 Hz, neither drawn nor marked: issue 25) */
    if (rc == TRIKE_OK && !o->freq) {
        double lo = INFINITY, hi = -INFINITY;
        trike_margins mg = {0};
        trike_margins_ws *mw = NULL;
        rc = trike_margins_ws_alloc(&mw, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_margins_alloc(&mg, sys->n);
        for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
            rc = bode_at(ev, us[r], in, out, o, ws, &tf, &siso, fw, NULL, nw, NULL, &sys, &singular, &d);
            if (rc == TRIKE_OK) {
                trike_tf_auto_grid(&tf, w, nw);
                lo = fmin(lo, w[0]);
                hi = fmax(hi, w[nw - 1]);
                if (trike_margins_compute(sys, in, out, &mg, mw) == TRIKE_OK) /* else: drawn without them */
                    for (int i = 0; i < mg.ncross; i++)
                        if (mg.cross[i].w > 0.0 && isfinite(mg.cross[i].w)) {
                            lo = fmin(lo, mg.cross[i].w / sqrt(10.0));
                            hi = fmax(hi, mg.cross[i].w * sqrt(10.0));
                        }
            }
        }
        trike_margins_free(&mg);
        trike_margins_ws_free(mw);
        if (rc == TRIKE_OK)
            for (int k = 0; k < nw; k++)
                w[k] = pow(10.0, log10(lo) + (log10(hi) - log10(lo)) * k / (nw - 1));
    }
    for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
        rc = bode_at(ev, us[r], in, out, o, ws, &tf, &siso, fw, w, nw, &bode[r], &sys, &singular, &d);
        /* the model's names: the evaluated system goes with this function's workspace */
        ch[r] = (trike_channel_info){us[r], cli_input_name(model, in), cli_output_name(model, out),
                                     trike_model_name(model), trike_model_unit(model, cli_input_name(model, in)),
                                     trike_model_unit(model, cli_output_name(model, out)), cli_loop_law()};
    }
    if (singular && !o->quiet)
        fprintf(stderr, "trike: %s: the grid hits a pole on the imaginary axis (|H| = inf there)\n", o->cmd);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("%s: %s", o->cmd, trike_strerror(rc));
        code = rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
    }
done:
    free(w);
    trike_freq_ws_free(fw);
    trike_ss_free(&siso);
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    return code;
}
