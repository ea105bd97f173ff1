/* The frequency responses of one channel at several speeds on one grid, for trike bode and
 * the Nyquist plot of trike margins (cli.h: cli_responses). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

/* the channel's transfer function and frequency workspace at speed u: tf for the phase's
 * branches, the SISO system alone for the evaluation */
static int setup_at(trike_eval *ev, double u, int in, int out, const cli_opts *o, trike_tf_ws *ws, trike_tf *tf,
                    trike_ss *siso, trike_freq_ws *fw, const trike_ss **sysp, trike_diag *d)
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
    return rc;
}

/* the failure of a response as the command's exit code, after its message */
static int fail_code(const cli_opts *o, int rc, const trike_diag *d)
{
    int code = d->message[0] ? cli_fail_diag(rc, d) : cli_fail("%s: %s", o->cmd, trike_strerror(rc));
    return rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
}

void cli_freqrun_close(cli_freqrun *f)
{
    free(f->w);
    trike_freq_ws_free(f->fw);
    trike_ss_free(&f->siso);
    trike_tf_free(&f->tf);
    trike_tf_ws_free(f->ws);
    trike_eval_free(f->ev);
    free(f->ch);
    memset(f, 0, sizeof *f);
}

int cli_freqrun_open(cli_freqrun *f, const cli_opts *o, const trike_model *model, int in, int out,
                     const double *us, int nu)
{
    memset(f, 0, sizeof *f);
    f->o = o;
    f->in = in;
    f->out = out;
    f->us = us;
    f->nu = nu;
    f->at = -1;
    f->nw = 400;
    const trike_ss *sys;
    int code = -1;
    int rc = trike_eval_alloc(model, &f->ev);
    if (rc == TRIKE_OK) rc = cli_eval(f->ev, us[0], &sys, &f->d);
    if (rc != TRIKE_OK)
        return fail_code(o, rc, &f->d);
    if (o->freq) {
        int prc = cli_parse_freqs(o->freq, o->rad, &f->w, &f->nw);
        if (prc == TRIKE_ENOMEM)
            return cli_fail("out of memory");
        if (prc != TRIKE_OK)
            return cli_fail("--freq '%s': expected A:B:N (N log-spaced points, A, B > 0) or a list "
                            "F1,F2,... (%s)", o->freq, o->rad ? "rad/s" : "Hz");
    } else if (!(f->w = malloc((size_t)f->nw * sizeof *f->w))) {
        return cli_fail("out of memory");
    }
    f->ch = malloc((size_t)nu * sizeof *f->ch);
    rc = f->ch ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&f->ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&f->tf, sys->n);
    if (rc == TRIKE_OK) rc = trike_ss_alloc(&f->siso, sys->n, 1, 1, 0);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&f->fw, sys->n, 1, 1);
    /* the model's names: the evaluated system goes with this run's workspace */
    for (int r = 0; rc == TRIKE_OK && r < nu; r++)
        f->ch[r] = (trike_channel_info){us[r], cli_input_name(model, in), cli_output_name(model, out),
                                        trike_model_name(model), trike_model_unit(model, cli_input_name(model, in)),
                                        trike_model_unit(model, cli_output_name(model, out)), cli_loop_law()};
    /* the automatic grid: a decade beyond the poles and zeros of every speed's channel, and
     * half a decade beyond every margin crossing (a gain crossover at 2274 Hz lay past a grid
     * ending at 160 Hz, neither drawn nor marked: issue 25) */
    if (rc == TRIKE_OK && !o->freq) {
        double lo = INFINITY, hi = -INFINITY;
        trike_margins mg = {0};
        trike_margins_ws *mw = NULL;
        const int nw = f->nw;
        rc = trike_margins_ws_alloc(&mw, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_margins_alloc(&mg, sys->n);
        for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
            rc = setup_at(f->ev, us[r], in, out, o, f->ws, &f->tf, &f->siso, f->fw, &sys, &f->d);
            if (rc == TRIKE_OK) {
                trike_tf_auto_grid(&f->tf, f->w, nw);
                lo = fmin(lo, f->w[0]);
                hi = fmax(hi, f->w[nw - 1]);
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
                f->w[k] = pow(10.0, log10(lo) + (log10(hi) - log10(lo)) * k / (nw - 1));
    }
    if (rc != TRIKE_OK)
        code = fail_code(o, rc, &f->d);
    return code;
}

int cli_freqrun_fill(void *ctx, int r, int k0, int k1, trike_bode *blk)
{
    cli_freqrun *f = ctx;
    const trike_ss *sys;
    int rc = TRIKE_OK;
    if (f->at != r) {
        f->at = -1;
        rc = setup_at(f->ev, f->us[r], f->in, f->out, f->o, f->ws, &f->tf, &f->siso, f->fw, &sys, &f->d);
        if (rc == TRIKE_OK)
            f->at = r;
    }
    if (rc == TRIKE_OK && (rc = trike_bode_compute_range(&f->tf, f->fw, f->w, f->nw, k0, k1, blk)) == TRIKE_ESINGULAR) {
        f->singular = 1; /* |H| = inf at a point: written as such */
        rc = TRIKE_OK;
    }
    return rc;
}

int cli_freqrun_finish(cli_freqrun *f, int rc)
{
    if (f->singular && !f->o->quiet)
        fprintf(stderr, "trike: %s: the grid hits a pole on the imaginary axis (|H| = inf there)\n", f->o->cmd);
    return rc == TRIKE_OK ? -1 : fail_code(f->o, rc, &f->d);
}

int cli_responses(const cli_opts *o, const trike_model *model, int in, int out, const double *us, int nu,
                  trike_bode *bode, trike_channel_info *ch)
{
    cli_freqrun f;
    int code = cli_freqrun_open(&f, o, model, in, out, us, nu);
    int rc = TRIKE_OK;
    for (int r = 0; code < 0 && rc == TRIKE_OK && r < nu; r++) {
        rc = trike_bode_alloc(&bode[r], f.nw, 1, 1);
        if (rc == TRIKE_OK) rc = cli_freqrun_fill(&f, r, 0, f.nw, &bode[r]);
        ch[r] = f.ch[r];
    }
    if (code < 0)
        code = cli_freqrun_finish(&f, rc);
    cli_freqrun_close(&f);
    return code;
}
