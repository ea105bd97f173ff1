/* trike export: the model's A, B, C, D at one speed for other tools (docs/cli.md#export). */
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike export [MODEL.yaml] [--speed U] [--format json|m|matlab|octave|csv] [-o FILE] [--set KEY=VALUE]\n"
    "The state-space system at the speed (the model's nominal one by default): A, B, C, D (and E\n"
    "for a descriptor model) with the names of states, inputs and outputs, every number exact.\n"
    "json (default): {model, speed, states, inputs, outputs, A, B, C, D}; m: a MATLAB/Octave script\n"
    "that builds sys = ss(A, B, C, D, ...) with the names; csv: matrix,row,column,... rows.\n";

int cmd_export(int argc, char **argv)
{
    /* --format m is this command's own (the common parser knows table|csv|md|json) */
    char *args[256];
    int k = 1;
    trike_export_format ef = TRIKE_EXPORT_JSON;
    int ef_given = 0;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        const int joined = !strncmp(argv[i], "--format=", 9);
        if (joined || ((!strcmp(argv[i], "--format") || !strcmp(argv[i], "-f")) && i + 1 < argc)) {
            const char *f = joined ? argv[i] + 9 : argv[++i];
            ef_given = 1;
            if (!strcmp(f, "json"))
                ef = TRIKE_EXPORT_JSON;
            else if (!strcmp(f, "m") || !strcmp(f, "matlab") || !strcmp(f, "octave"))
                ef = TRIKE_EXPORT_M;
            else if (!strcmp(f, "csv"))
                ef = TRIKE_EXPORT_CSV;
            else
                return cli_fail("export: --format '%s': expected json, m or csv", f);
            continue;
        }
        if (k == 255)
            return cli_fail("export: too many arguments");
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED, usage);
    if (code >= 0)
        return code;
    /* without --format, -o FILE.json|.m|.csv picks it, as in the other commands */
    const char *dot = o.out_path ? strrchr(o.out_path, '.') : NULL;
    if (!ef_given && dot)
        ef = !strcmp(dot, ".m") ? TRIKE_EXPORT_M : !strcmp(dot, ".csv") ? TRIKE_EXPORT_CSV : ef;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    const trike_ss *sys;
    double u;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_system_at(&o, model, &ev, &sys, &u)) >= 0)
        goto done;
    if ((code = cli_open_output(&o)) < 0) {
        int rc = trike_io_write_export(sys, u, trike_model_name(model), ef, o.out);
        code = cli_finish_output(&o, rc, "export");
    }
done:
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
