/* trike tf: the transfer function of one channel at one speed (docs/cli.md#tf). */
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike tf [MODEL.yaml] [--input NAME|K] [--output NAME|K] [--speed U]\n"
    "                [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE] [--full]\n"
    "                [--plot FILE.svg|png]\n"
    "Poles, zeros, gain, relative degree, minimum-phase flag, DC gain (+-inf with\n"
    "integrators) and numerator/denominator coefficients of H = output / input, from the\n"
    "channel's minimal realization; the modes it cannot see are listed apart. --full keeps\n"
    "every eigenvalue of A as a pole (cancelling pole-zero pairs then show). --plot draws the\n"
    "pole-zero map with guides of constant damping ratio and natural frequency (pzmap, sgrid).\n";

int cmd_tf(int argc, char **argv)
{
    /* --full is this command's own */
    char *args[256];
    int k = 1, full = 0;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--full")) {
            full = 1;
            continue;
        }
        if (k == 255)
            return cli_fail("tf: too many arguments");
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_CHANNEL | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    trike_tf_ws *ws = NULL;
    trike_tf tf = {0};
    const trike_ss *sys;
    double u;
    int in, out;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_channel(&o, model, &in, &out)) >= 0 ||
        (code = cli_system_at(&o, model, &ev, &sys, &u)) >= 0)
        goto done;
    int rc = trike_tf_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    if (rc == TRIKE_OK) trike_tf_ws_set_full(ws, full);
    if (rc == TRIKE_OK) rc = trike_tf_compute(sys, in, out, &tf, ws);
    if (rc != TRIKE_OK) {
        code = cli_fail("tf: %s", trike_strerror(rc));
        code = rc == TRIKE_ENOCONV ? EXIT_NUMERIC : code;
        goto done;
    }
    trike_channel_info ch = {u, sys->inputs.name[in], sys->outputs.name[out], trike_model_name(model),
                             trike_model_unit(model, sys->inputs.name[in]), trike_model_unit(model, sys->outputs.name[out]),
                             cli_loop_law()};
    if (o.plot) {
        trike_diag pd = {0};
        if ((rc = trike_plot_pzmap(&tf, &ch, o.plot, &pd)) != TRIKE_OK) {
            code = cli_fail_plot(rc, &pd);
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_io_write_tf(&tf, &ch, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "tf");
    }
done:
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
