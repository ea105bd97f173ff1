/* trike margins: gain, phase and delay margins of a loop at one speed or across speeds
 * (docs/cli.md#margins). */
#include <stdlib.h>
#include "cli.h"

static const char usage[] =
    "usage: trike margins [MODEL.yaml] [--input NAME|K] [--output NAME|K] [--loop camber|IN:OUT:GAIN,...]\n"
    "                     [--speed U | --speeds U1,U2,... | A:B:N]\n"
    "                     [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE] [--plot FILE.svg|png]\n"
    "Stability margins of the loop L = output / input in negative feedback: every gain and\n"
    "phase crossover, gain margin, phase margin, delay margin and closed-loop stability; with\n"
    "several speeds, one row per speed. --plot draws the Nyquist plot of L (up to 7 speeds).\n"
    "--loop camber: the model's active camber loop, broken at the actuator's command;\n"
    "--loop IN:OUT:GAIN,...: the law IN = -GAIN OUT (gains of rank one), broken at its signal.\n";

int cmd_margins(int argc, char **argv)
{
    cli_opts o = {0};
    int code = cli_parse(argc, argv, &o, CLI_SPEED | CLI_CHANNEL | CLI_PLOT | CLI_LOOP, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    trike_margins_ws *ws = NULL;
    trike_margins *mg = NULL;
    trike_channel_info *ch = NULL;
    double *u = NULL;
    int nu = 0, in, out;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_channel(&o, model, &in, &out)) >= 0 || (code = cli_speeds(&o, model, &u, &nu)) >= 0)
        goto done;
    const int n = trike_model_nstates(model);
    mg = calloc((size_t)nu, sizeof *mg);
    ch = calloc((size_t)nu, sizeof *ch);
    int rc = mg && ch ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_margins_ws_alloc(&ws, n, o.loop ? 1 : trike_model_ninputs(model),
                                                    o.loop ? 1 : trike_model_noutputs(model));
    for (int i = 0; rc == TRIKE_OK && i < nu; i++)
        rc = trike_margins_alloc(&mg[i], n);
    if (rc != TRIKE_OK) {
        code = cli_fail("margins: %s", trike_strerror(rc));
        goto done;
    }
    for (int i = 0; i < nu; i++) {
        const trike_ss *sys;
        trike_diag d = {0};
        rc = cli_eval(ev, u[i], &sys, &d);
        if (rc != TRIKE_OK) {
            code = cli_fail_diag(rc, &d);
            goto done;
        }
        rc = trike_margins_compute(sys, in, out, &mg[i], ws);
        if (rc != TRIKE_OK) {
            code = cli_fail("margins: at u = %g m/s: %s", u[i], trike_strerror(rc));
            code = rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
            goto done;
        }
        ch[i] = (trike_channel_info){u[i], sys->inputs.name[in], sys->outputs.name[out], trike_model_name(model),
                                     trike_model_unit(model, sys->inputs.name[in]),
                                     trike_model_unit(model, sys->outputs.name[out]), cli_loop_law()};
    }
    if (o.plot) {
        trike_bode bode[7] = {0};
        trike_channel_info bch[7];
        if (nu > 7)
            code = cli_fail("margins: --plot draws at most 7 speeds, got %d", nu);
        else if ((code = cli_responses(&o, model, in, out, u, nu, bode, bch)) < 0) {
            trike_diag pd = {0};
            if ((rc = trike_plot_nyquist(bode, bch, nu, o.plot, &pd)) != TRIKE_OK)
                code = cli_fail_plot(rc, &pd);
        }
        for (int r = 0; r < 7; r++)
            trike_bode_free(&bode[r]);
        if (code >= 0)
            goto done;
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_io_write_margins(mg, ch, nu, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "margins");
    }
done:
    for (int i = 0; mg && i < nu; i++)
        trike_margins_free(&mg[i]);
    free(mg);
    free(ch);
    free(u);
    trike_margins_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
