/* trike modes: eigenvalues, frequencies, damping and mode shapes at one or more speeds
 * (docs/cli.md#modes). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike modes [MODEL.yaml] [--speed U | U1,U2,... | A:B:N] [--format table|csv|md|json]\n"
    "                   [-o FILE] [--set KEY=VALUE] [--sensitivity KEY[,KEY...]] [--plot FILE.svg|png]\n"
    "Modal analysis at each speed (m/s; 30km/h and mph accepted): eigenvalue, natural and damped\n"
    "frequency (Hz), damping ratio, time constant, eigenvalue condition number, stability,\n"
    "label and dominant coordinates. Without --speed: the model's nominal speed (else 0).\n"
    "--sensitivity adds d(eigenvalue)/d(parameter) for each --set KEY (at most 8), from the\n"
    "left and right eigenvectors and dA/dp (theory.md 3.6). --plot draws the pole map: every\n"
    "eigenvalue in the complex plane, a colour per speed.\n";

/* --plot: the pole map of every speed's eigenvalues; -1, or the exit code */
static int plot_poles(cli_opts *o, const trike_model *model, const double complex *eigs, int n, const double *u, int nu)
{
    char title[320], what[64];
    snprintf(what, sizeof what, nu == 1 ? "eigenvalues at u = %g m/s" : "eigenvalues at %.0f speeds",
             nu == 1 ? u[0] : (double)nu);
    const char *mn = trike_model_name(model);
    snprintf(title, sizeof title, "%s%s%s", mn, mn[0] ? ": " : "", what);
    trike_diag pd = {0};
    int prc = trike_plot_pz(eigs, n, u, nu, title, o->plot, &pd);
    return prc == TRIKE_OK ? -1 : cli_close_output(o, cli_fail_plot(prc, &pd));
}

int cmd_modes(int argc, char **argv)
{
    /* --sensitivity is this command's own: taken out before the common parser */
    char sens_buf[512] = "", *args[256];
    const char *keys[TRIKE_MODES_MAX_SENS];
    int nkeys = 0, k = 1;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--sensitivity") && i + 1 < argc) {
            if (sens_buf[0] || strlen(argv[i + 1]) >= sizeof sens_buf)
                return cli_fail("modes: give --sensitivity once, a comma-separated list of keys");
            snprintf(sens_buf, sizeof sens_buf, "%s", argv[++i]);
            continue;
        }
        if (k == 255)
            return cli_fail("modes: too many arguments");
        args[k++] = argv[i];
    }
    args[k] = NULL;
    if ((nkeys = cli_split_keys(sens_buf, keys, TRIKE_MODES_MAX_SENS, "modes", "--sensitivity")) < 0)
        return EXIT_USAGE;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    double *u = NULL;
    int nu = 0;
    trike_model_modes *mm = NULL;
    trike_io_modes_writer *mw = NULL;
    double complex *eigs = NULL;
    trike_param_deriv *pd[TRIKE_MODES_MAX_SENS] = {0};
    double complex *sens = NULL;
    if ((code = cli_speeds(&o, model, &u, &nu)) >= 0)
        goto done;
    const int n = trike_model_nstates(model);
    /* one speed at a time: computed, written, and its memory used for the next */
    sens = nkeys ? calloc((size_t)n * nkeys, sizeof *sens) : NULL;
    /* --plot: the pole map needs every speed's eigenvalues (only they are kept) */
    eigs = o.plot ? malloc((size_t)nu * n * sizeof *eigs) : NULL;
    int rc = (sens || !nkeys) && (eigs || !o.plot) ? TRIKE_OK : TRIKE_ENOMEM;
    for (int q = 0; rc == TRIKE_OK && q < nkeys; q++) {
        trike_diag d = {0};
        rc = trike_param_deriv_alloc(model, keys[q], &pd[q], &d);
        if (rc != TRIKE_OK) {
            code = cli_fail_diag(rc, &d);
            goto done;
        }
    }
    if (rc == TRIKE_OK) rc = trike_model_modes_alloc(model, &mm);
    if (rc != TRIKE_OK) {
        code = cli_fail("modes: %s", trike_strerror(rc));
        goto done;
    }
    if ((code = cli_open_output(&o)) >= 0)
        goto done;
    rc = trike_io_write_modes_begin(&mw, nu, o.fmt, o.out);
    if (rc != TRIKE_OK) {
        code = cli_close_output(&o, cli_fail("modes: %s", trike_strerror(rc)));
        goto done;
    }
    for (int i = 0; rc == TRIKE_OK && i < nu; i++) {
        trike_diag d = {0};
        trike_modes_report rep;
        rc = trike_model_modes_at(mm, u[i], &rep, &d);
        if (rc != TRIKE_OK && (d.file[0] || !d.message[0])) { /* the evaluation, at its place */
            code = cli_fail_diag(rc, &d);
            break;
        }
        if (rc != TRIKE_OK) {
            code = cli_fail("modes: %s", d.message);
            if (rc == TRIKE_EDOMAIN)
                code = EXIT_NUMERIC; /* the model gave a non-finite state matrix */
            break;
        }
        const trike_modes *modes = rep.modes;
        if (nkeys) {
            const trike_mat *dA[TRIKE_MODES_MAX_SENS];
            for (int q = 0; rc == TRIKE_OK && q < nkeys; q++) {
                rc = trike_param_deriv_at(pd[q], u[i], &dA[q], &d);
                if (rc != TRIKE_OK)
                    code = rc == TRIKE_EDIM ? cli_fail("modes: --sensitivity %s changes the model's states", keys[q])
                                            : cli_fail_diag(rc, &d);
            }
            if (rc != TRIKE_OK)
                break;
            rc = trike_eig_sensitivity(modes, trike_model_modes_ws(mm), dA, nkeys, sens); /* this speed's modal */
            if (rc != TRIKE_OK) {
                code = cli_fail("modes: sensitivity at u = %g m/s: %s", u[i], trike_strerror(rc));
                break;
            }
            rep.nsens = nkeys;
            rep.sens_key = keys;
            rep.sens = sens;
        }
        for (int q = 0; eigs && q < n; q++)
            eigs[(size_t)i * n + q] = q < modes->count ? modes->mode[q].eigenvalue : NAN;
        rc = trike_io_write_modes_add(mw, &rep);
    }
    if (code < 0 && rc == TRIKE_OK) {
        rc = trike_io_write_modes_end(mw);
        mw = NULL;
    }
    if (code < 0 && rc == TRIKE_OK && o.plot)
        code = plot_poles(&o, model, eigs, n, u, nu);
    code = code >= 0 ? cli_close_output(&o, code) : cli_finish_output(&o, rc, "modes");
done:
    trike_io_write_modes_free(mw);
    trike_model_modes_free(mm);
    free(sens);
    free(eigs);
    for (int q = 0; q < nkeys; q++)
        trike_param_deriv_free(pd[q]);
    free(u);
    trike_model_free(model);
    return code;
}
