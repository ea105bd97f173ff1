/* trike sweep: modes against speed, tracked branches and critical speeds (docs/cli.md#sweep). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"

static const char usage[] =
    "usage: trike sweep [MODEL.yaml] [--speeds A:B:N | U1,U2,...] [--threads T]\n"
    "                   [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Eigenvalues over speed tracked into branches (optimal assignment with an eigenvector\n"
    "tie-break and adaptive refinement), and the critical speeds: where a mode becomes\n"
    "unstable or stable, and where a real pair turns oscillatory. The table shows the modes at\n"
    "the nominal speed and the critical speeds; CSV and JSON give every branch.\n"
    "Default speeds: 0.5 .. 2 x nominal (or 1..20 m/s), 40 points.\n";

int cmd_sweep(int argc, char **argv)
{
    int threads = (int)sysconf(_SC_NPROCESSORS_ONLN);
    char *args[256];
    int k = 1;
    args[0] = argv[0];
    for (int i = 1; i < argc && k < 255; i++) {
        if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            char *end;
            threads = (int)strtol(argv[++i], &end, 10);
            if (*end || threads < 1 || threads > 64)
                return cli_fail("--threads '%s': expected 1..64", argv[i]);
            continue;
        }
        args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    double *u = NULL, unom = 0.0;
    int nu = 0, has_nom = trike_model_speed(model, &unom);
    trike_sweep sw = {0};
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes modes = {0};
    if (o.speed) {
        if ((code = cli_speeds(&o, model, &u, &nu)) >= 0)
            goto done;
    } else {
        double a = has_nom && unom > 0 ? 0.5 * unom : 1.0, b = has_nom && unom > 0 ? 2.0 * unom : 20.0;
        nu = 40;
        u = malloc((size_t)nu * sizeof *u);
        if (!u) {
            code = cli_fail("out of memory");
            goto done;
        }
        for (int i = 0; i < nu; i++)
            u[i] = a + (b - a) * i / (nu - 1);
    }
    trike_sweep_opts so = {threads, 10, 1e-12};
    trike_diag d = {0};
    int rc = trike_sweep_run(model, u, nu, &so, &sw, &d);
    if (rc != TRIKE_OK) {
        code = d.message[0] ? cli_fail_diag(rc, &d)
                            : cli_fail("sweep: %s%s", trike_strerror(rc),
                                       rc == TRIKE_EINVAL ? " (speeds must increase)" : "");
        goto done;
    }
    if ((code = cli_open_output(&o)) >= 0)
        goto done;
    if (o.fmt == TRIKE_FORMAT_TABLE || o.fmt == TRIKE_FORMAT_MD) {
        /* the modes at the nominal speed (or the middle of the sweep) first */
        double u0 = has_nom && unom > 0 ? unom : u[nu / 2];
        const trike_ss *sys;
        rc = trike_eval_alloc(model, &ev);
        if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, trike_model_nstates(model));
        if (rc == TRIKE_OK) rc = trike_modes_alloc(&modes, trike_model_nstates(model), trike_model_ncoords(model));
        if (rc == TRIKE_OK) rc = trike_eval_at(ev, u0, &sys, &d);
        if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &modes, ws);
        if (rc == TRIKE_OK) {
            trike_modes_report rep = {u0, &modes, trike_model_coords(model), trike_model_labels(model), model};
            fprintf(o.out, "modes at %g m/s (%g km/h)\n", u0, u0 * 3.6);
            rc = trike_modes_write(&rep, 1, o.fmt, o.out);
            fputc('\n', o.out);
        }
    }
    if (rc == TRIKE_OK)
        rc = trike_sweep_write(&sw, o.fmt, o.out);
    code = cli_close_output(&o, rc == TRIKE_OK ? EXIT_OK : cli_fail("sweep: %s", trike_strerror(rc)));
done:
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_sweep_free(&sw);
    free(u);
    trike_model_free(model);
    return code;
}
