/* trike boundary: critical speeds traced as curves against one parameter by continuation, or
 * the boundary of the region stable over the speed window in the plane of two (docs/cli.md#boundary). */
#include <stdlib.h>
#include <string.h>
#include "cli_design.h"

static const char usage[] =
    "usage: trike boundary [MODEL.yaml] --param KEY=LO:HI [--param KEY2=LO:HI] [--speed A:B[:N]]\n"
    "                      [--seeds N] [--format table|csv|md|json] [-o FILE] [--plot FILE.svg|png]\n"
    "                      [--set KEY=VALUE]\n"
    "One --param: every critical speed (an eigenvalue's real part crossing zero) as a curve u_c(p)\n"
    "over LO..HI, traced by pseudo-arclength continuation with each point solved by Newton's\n"
    "method (exact to 1e-12 relative), the folds (a band of instability opens or closes) and the\n"
    "points where an oscillatory and a real critical speed meet, and crossings of two modes'\n"
    "curves. Two: the boundary of the region stable over the whole speed window, in the plane of\n"
    "the two. --speed: the window (default half to twice the nominal speed), N the speeds of each\n"
    "seeding sweep (100, at most 2000); --seeds N: values of each parameter seeded by a sweep (11;\n"
    "2..101, 31 with two parameters).\n";

int cmd_boundary(int argc, char **argv)
{
    trike_design_param par[2];
    int npar = 0, seeds = 0, k = 1;
    char *args[256];
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--param") && i + 1 < argc) {
            if (npar == 2)
                return cli_fail("boundary: at most two --param (a curve against one, a region's boundary in two)");
            int code = cli_parse_param(argv[++i], 1, &par[npar++]);
            if (code >= 0)
                return code;
            continue;
        }
        if (!strcmp(argv[i], "--seeds") && i + 1 < argc) {
            char *end;
            const long v = strtol(argv[++i], &end, 10);
            if (end == argv[i] || *end || v < 2 || v > 101)
                return cli_fail("--seeds '%s': expected 2..101", argv[i]);
            seeds = (int)v;
            continue;
        }
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    if (npar == 0)
        return cli_fail("boundary: give --param KEY=LO:HI (see trike boundary --help)");
    if (npar == 2 && !strcmp(par[0].key, par[1].key))
        return cli_fail("boundary: the two parameters are the same key '%s'", par[0].key);
    if (npar == 2 && seeds > 31) /* each seed of two parameters is a sweep of the window: seeds^2 */
        return cli_fail("--seeds %d: at most 31 with two parameters (a sweep at each of seeds^2 points)", seeds);
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    trike_boundary_opts bo = {0};
    bo.nseeds = seeds;
    trike_boundary b = {0};
    unsigned char *shade = NULL;
    if ((code = cli_window(&o, model, &bo.umin, &bo.umax, &bo.nspeeds)) >= 0)
        goto done;
    trike_diag d = {0};
    for (int q = 0; q < npar; q++) { /* the key, before any work */
        double v;
        if (trike_model_param_get(model, par[q].key, &v, &d) != TRIKE_OK) {
            code = cli_fail("--param %s: %s", par[q].key, d.message);
            goto done;
        }
    }
    int rc = trike_boundary_run(model, par, npar, &bo, &b, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("boundary: %s", trike_strerror(rc));
        goto done;
    }
    if (o.plot) {
        const int nx = npar == 2 ? 40 : 120, ny = npar == 2 ? 40 : 90;
        shade = malloc((size_t)nx * ny);
        rc = shade ? trike_boundary_shade(model, &b, nx, ny, shade, &d) : TRIKE_ENOMEM;
        trike_diag pd = {0};
        if (rc == TRIKE_OK) rc = trike_plot_boundary(&b, shade, nx, ny, o.plot, &pd);
        if (rc != TRIKE_OK) {
            code = pd.message[0] ? cli_fail_plot(rc, &pd) : cli_fail("boundary: %s", trike_strerror(rc));
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0)
        code = cli_finish_output(&o, trike_io_write_boundary(&b, o.fmt, o.out), "boundary");
done:
    free(shade);
    trike_boundary_free(&b);
    trike_model_free(model);
    return code;
}
