/* trike tune: the ranges of parameters in which a requirement holds over a speed window, and the
 * extreme value of one (docs/cli.md#tune). */
#include <stdlib.h>
#include <string.h>
#include "cli_design.h"

static const char usage[] =
    "usage: trike tune [MODEL.yaml] --require SPEC --param KEY[=LO:HI] [--param ...] [--speed A:B[:N]]\n"
    "                  [--minimize KEY | --maximize KEY] [--format table|csv|md|json] [-o FILE]\n"
    "                  [--set KEY=VALUE]\n"
    "SPEC: stable (every mode), zeta>=Z (every oscillatory mode; real ones stable) or\n"
    "zeta(MODE)>=Z (the modes labelled MODE, e.g. zeta(wobble)>=0.1), over the speed window (default\n"
    "half to twice the nominal speed). For each --param, with the others nominal: the interval\n"
    "around its nominal value in which SPEC holds (within LO..HI when given, else as far as the\n"
    "model allows), what limits each end, at what speed and in which mode, to 1e-12 relative.\n"
    "--minimize/--maximize KEY: that end as the extreme, with d(extreme)/d(other parameter).\n"
    "Exit status 1 when the nominal model fails SPEC.\n";

int cmd_tune(int argc, char **argv)
{
    trike_design_param par[TRIKE_DESIGN_MAX_PARAMS];
    int npar = 0, k = 1;
    const char *req_text = NULL, *mini = NULL, *maxi = NULL;
    char *args[256];
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--param") && i + 1 < argc) {
            if (npar == TRIKE_DESIGN_MAX_PARAMS)
                return cli_fail("tune: at most %d --param", TRIKE_DESIGN_MAX_PARAMS);
            int code = cli_parse_param(argv[++i], 0, &par[npar++]);
            if (code >= 0)
                return code;
            continue;
        }
        if ((!strcmp(argv[i], "--require") || !strcmp(argv[i], "--minimize") || !strcmp(argv[i], "--maximize")) &&
            i + 1 < argc) {
            const char **dst = argv[i][2] == 'r' ? &req_text : argv[i][3] == 'i' ? &mini : &maxi;
            if (*dst)
                return cli_fail("tune: give %s once", argv[i]);
            *dst = argv[++i];
            continue;
        }
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED, usage);
    if (code >= 0)
        return code;
    trike_require req;
    char msg[300];
    if (!req_text)
        return cli_fail("tune: give --require SPEC (stable, zeta>=Z or zeta(MODE)>=Z; see trike tune --help)");
    if (trike_require_parse(req_text, &req, msg, sizeof msg) != TRIKE_OK)
        return cli_fail("--require %s", msg);
    if (npar == 0)
        return cli_fail("tune: give --param KEY[=LO:HI] (see trike tune --help)");
    if (mini && maxi)
        return cli_fail("tune: --minimize and --maximize exclude each other");
    trike_tune_opts to = {0, 0, 0, 0, -1, -1};
    const char *ex = mini ? mini : maxi;
    for (int q = 0; q < npar; q++) {
        for (int r = 0; r < q; r++)
            if (!strcmp(par[q].key, par[r].key))
                return cli_fail("tune: --param %s given twice", par[q].key);
        if (ex && !strcmp(ex, par[q].key))
            *(mini ? &to.minimize : &to.maximize) = q;
    }
    if (ex && to.minimize < 0 && to.maximize < 0)
        return cli_fail("tune: %s %s is not one of the --param keys", mini ? "--minimize" : "--maximize", ex);
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    trike_tune t;
    trike_diag d = {0};
    if ((code = cli_window(&o, model, &to.umin, &to.umax, &to.nspeeds)) >= 0)
        goto done;
    for (int q = 0; q < npar; q++) { /* the keys, before any work */
        double v;
        if (trike_model_param_get(model, par[q].key, &v, &d) != TRIKE_OK) {
            code = cli_fail("--param %s: %s", par[q].key, d.message);
            goto done;
        }
    }
    int rc = trike_tune_run(model, &req, par, npar, &to, &t, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("tune: %s", trike_strerror(rc));
        goto done;
    }
    if ((code = cli_open_output(&o)) < 0) {
        code = cli_finish_output(&o, trike_io_write_tune(&t, o.fmt, o.out), "tune");
        if (code == EXIT_OK && !(t.nominal_margin < 0)) {
            fprintf(stderr, "trike: tune: the nominal model fails %s (at %g m/s, %s)\n", req_text, t.nominal_speed,
                    t.nominal_mode);
            code = EXIT_CHECK;
        }
    }
done:
    trike_model_free(model);
    return code;
}
