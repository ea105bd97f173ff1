/* trike bode: frequency response of one channel (docs/cli.md#bode). */
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"

static const char usage[] =
    "usage: trike bode [MODEL.yaml] [--input NAME|K] [--output NAME|K] [--speed U]\n"
    "                  [--freq A:B:N | F1,F2,...] [--rad] [--rtol R] [--plot FILE.svg|FILE.png]\n"
    "                  [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE] [--loop camber|IN:OUT:GAIN,...]\n"
    "Frequency response H(jw) = output / input: magnitude (absolute and dB) and phase, continuous\n"
    "over the grid. --freq in Hz (log-spaced A..B, N points) or rad/s with --rad; default: 400\n"
    "points from a decade below the slowest pole or zero to a decade above the fastest.\n"
    "--rtol R: a point is taken from the modal evaluation when its error bound is at most R\n"
    "relative (default 1e-13), else solved (Hessenberg, refined); 0 solves every point.\n"
    "--speed U1,U2,... (or A:B:N, at most 64; 8 with --plot): one response per speed on one grid,\n"
    "overlaid in the plot; JSON a list of the single-speed objects, CSV a first column speed_m_s.\n"
    "--loop: the loop transfer function L of a loop broken at one point (see trike margins --help).\n"
    "The plot marks the gain and phase margins of the response taken as a loop (trike margins).\n";

#define BODE_MAX_SPEEDS 64
/* a response of up to 128 blocks (524288 frequencies, 25 MB: sim's JSON budget) is computed
   once and held while it is written; a longer one is computed a block at a time, again for
   each pass of the writer (text twice, JSON five times) */
#define BODE_HOLD (128 * TRIKE_BODE_BLOCK)

/* the plot, with each speed's margins of the response taken as a loop marked */
static int plot(const cli_opts *o, const trike_model *model, int in, int out, const double *us, int nu,
                const trike_bode *bode, const trike_channel_info *ch)
{
    trike_margins mg[8] = {{0}};
    trike_margins_ws *ws = NULL;
    trike_eval *ev = NULL;
    const int n = trike_model_nstates(model);
    int rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_margins_ws_alloc(&ws, n, o->loop ? 1 : trike_model_ninputs(model),
                                                    o->loop ? 1 : trike_model_noutputs(model));
    for (int r = 0; rc == TRIKE_OK && r < nu; r++)
        rc = trike_margins_alloc(&mg[r], n);
    for (int r = 0; rc == TRIKE_OK && r < nu; r++) {
        const trike_ss *sys;
        trike_diag d = {0};
        if (cli_eval(ev, us[r], &sys, &d) != TRIKE_OK || trike_margins_compute(sys, in, out, &mg[r], ws) != TRIKE_OK) {
            mg[r].has_gm = mg[r].has_pm = 0; /* the response is drawn without its margins */
            if (!o->quiet)
                fprintf(stderr, "trike: bode: no margins at u = %g m/s\n", us[r]);
        }
    }
    int code = -1;
    if (rc != TRIKE_OK) {
        code = cli_fail("bode: %s", trike_strerror(rc));
    } else {
        trike_diag pd = {0};
        if ((rc = trike_plot_bode_margins(bode, ch, nu, mg, o->plot, &pd)) != TRIKE_OK)
            code = cli_fail_plot(rc, &pd);
    }
    for (int r = 0; r < 8; r++)
        trike_margins_free(&mg[r]);
    trike_margins_ws_free(ws);
    trike_eval_free(ev);
    return code;
}


int cmd_bode(int argc, char **argv)
{
    cli_opts o = {0};
    int code = cli_parse(argc, argv, &o, CLI_SPEED | CLI_CHANNEL | CLI_FREQ | CLI_PLOT | CLI_LOOP, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_bode bode[BODE_MAX_SPEEDS] = {0};
    trike_channel_info ch[BODE_MAX_SPEEDS];
    double *us = NULL;
    int nu = 0, in, out;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_channel(&o, model, &in, &out)) >= 0 || (code = cli_speeds(&o, model, &us, &nu)) >= 0)
        goto done;
    if (nu > BODE_MAX_SPEEDS || (o.plot && nu > 8)) {
        code = cli_fail("bode: at most %d speeds (%d with --plot), got %d", BODE_MAX_SPEEDS, 8, nu);
        goto done;
    }
    if (o.plot) { /* the plot draws every response whole: at most 8 of them are held */
        if ((code = cli_responses(&o, model, in, out, us, nu, bode, ch)) >= 0 ||
            (code = plot(&o, model, in, out, us, nu, bode, ch)) >= 0)
            goto done;
        if ((code = cli_open_output(&o)) < 0)
            code = cli_finish_output(&o, trike_io_write_bodes(bode, ch, nu, o.fmt, o.out), "bode");
        goto done;
    }
    /* otherwise computed as it is written, a response or a block at a time: the memory of
       the grid and at most BODE_HOLD points, whatever the speeds x frequencies (it was 48
       bytes a point held: 30 GB for 64 speeds x 10^7 frequencies, issue 29 item 17) */
    cli_freqrun f;
    trike_bode blk = {0};
    if ((code = cli_freqrun_open(&f, &o, model, in, out, us, nu)) < 0) {
        int rc = trike_bode_alloc(&blk, f.nw < BODE_HOLD ? f.nw : BODE_HOLD, 1, 1);
        if (rc != TRIKE_OK) {
            code = cli_fail("bode: %s", trike_strerror(rc));
        } else if ((code = cli_open_output(&o)) < 0) {
            const trike_bode_source src = {nu, f.nw, f.w, f.ch, &blk, cli_freqrun_fill, &f};
            rc = trike_io_write_bode_source(&src, o.fmt, o.out);
            /* a response that failed part-way is the model's or the numerics' failure, said as
               such (the speeds before it are written; with -o the old FILE is kept); a write
               error is the output's */
            if (rc != TRIKE_OK && rc != TRIKE_EIO)
                code = cli_close_output(&o, cli_freqrun_finish(&f, rc));
            else if ((code = cli_freqrun_finish(&f, TRIKE_OK)) < 0)
                code = cli_finish_output(&o, rc, "bode");
        }
    }
    trike_bode_free(&blk);
    cli_freqrun_close(&f);
done:
    free(us);
    for (int r = 0; r < BODE_MAX_SPEEDS; r++)
        trike_bode_free(&bode[r]);
    trike_model_free(model);
    return code;
}
