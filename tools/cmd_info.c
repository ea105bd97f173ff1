/* trike info: what a model is made of (docs/cli.md#info). */
#include "cli.h"

static const char usage[] =
    "usage: trike info [MODEL.yaml] [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Shows the kind, nominal speed, states, inputs, outputs, coordinates and the matrices with\n"
    "their dependence on speed.\n";

int cmd_info(int argc, char **argv)
{
    cli_opts o = {0};
    int code = cli_parse(argc, argv, &o, 0, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if ((code = cli_open_output(&o)) < 0) {
        int rc = trike_io_write_info(model, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "info");
    }
    trike_model_free(model);
    return code;
}
