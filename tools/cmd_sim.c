/* trike sim: time responses to a step, an impulse, a sine or a signal file (docs/cli.md#sim). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike sim [MODEL.yaml] [--input NAME|K] [--output NAME|K[,NAME...]] [--speed U]\n"
    "                 [--signal step|impulse|initial|sine:freq=F,amp=A|FILE.csv] [--x0 X1,X2,...]\n"
    "                 [--t 0:T:N]\n"
    "                 [--plot FILE.svg|png] [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Time response from rest to an input on one channel, by exact (zero-order-hold)\n"
    "discretization: a unit step, a unit impulse, a sine (F in Hz) or samples t,value from a CSV\n"
    "file (uniform t from 0); initial: the free response from the state --x0. Without --t: to\n"
    "5 time constants of the slowest mode with 20\n"
    "samples per period of the fastest. Without --output: every output.\n";

static int read_signal(const char *path, double **t, double **w, int *n)
{
    char msg[600];
    int rc = trike_csv_read_pairs(path, t, w, n, msg, sizeof msg);
    if (rc != TRIKE_OK)
        return cli_fail("%s", msg);
    const int k = *n;
    int code = -1;
    if (code < 0 && k < 2)
        code = cli_fail("%s: a signal needs at least two samples", path);
    if (code < 0 && (*t)[0] != 0.0)
        code = cli_fail("%s: the signal must start at t = 0", path);
    for (int i = 1; code < 0 && i < k; i++)
        if (!(fabs(((*t)[i] - (*t)[i - 1]) - ((*t)[1] - (*t)[0])) <= 1e-9 * (*t)[k - 1]) || !((*t)[1] > (*t)[0]))
            code = cli_fail("%s: the samples must be uniform in t (row %d)", path, i + 1);
    *n = k;
    return code;
}

int cmd_sim(int argc, char **argv)
{
    const char *signal = "step", *tgrid = NULL, *x0s = NULL;
    char *args[256];
    int k = 1;
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--signal") && i + 1 < argc)
            signal = argv[++i];
        else if (!strcmp(argv[i], "--t") && i + 1 < argc)
            tgrid = argv[++i];
        else if (!strcmp(argv[i], "--x0") && i + 1 < argc)
            x0s = argv[++i];
        else
            args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_CHANNEL | CLI_PLOT, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    trike_sim_ws *ws = NULL;
    double *t = NULL, *w = NULL, *y = NULL, u;
    int nt = 0, in, sel[TRIKE_SIM_MAX_OUTPUTS], nsel = 0;
    const trike_ss *sys;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    cli_opts oi = o;
    oi.output = NULL; /* outputs are a list here: resolved below */
    if ((code = cli_channel(&oi, model, &in, &sel[0])) >= 0 || (code = cli_system_at(&o, model, &ev, &sys, &u)) >= 0)
        goto done;
    if (o.output) {
        char buf[1024];
        snprintf(buf, sizeof buf, "%s", o.output);
        for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
            if (nsel == TRIKE_SIM_MAX_OUTPUTS) {
                code = cli_fail("sim: --output: at most %d outputs", TRIKE_SIM_MAX_OUTPUTS);
                goto done;
            }
            cli_opts oo = {0};
            oo.output = tok;
            int dummy;
            if ((code = cli_channel(&oo, model, &dummy, &sel[nsel])) >= 0)
                goto done;
            nsel++;
        }
    } else {
        if (sys->p > TRIKE_SIM_MAX_OUTPUTS) {
            code = cli_fail("sim: the model has %d outputs; choose at most %d with --output", sys->p,
                            TRIKE_SIM_MAX_OUTPUTS);
            goto done;
        }
        for (nsel = 0; nsel < sys->p; nsel++)
            sel[nsel] = nsel;
    }
    int kind = !strcmp(signal, "step") ? 0 : !strcmp(signal, "impulse") ? 1 : !strncmp(signal, "sine", 4) ? 2
             : !strcmp(signal, "initial") ? 4 : 3;
    double x0[256] = {0};
    if (kind == 4) {
        int nx = 0;
        char buf[4096];
        snprintf(buf, sizeof buf, "%s", x0s ? x0s : "");
        for (char *tok = strtok(buf, ","); tok && nx < 256; tok = strtok(NULL, ",")) {
            char *end;
            x0[nx] = strtod(tok, &end);
            if (*end || !isfinite(x0[nx])) {
                code = cli_fail("--x0: expected %d numbers", sys->n);
                goto done;
            }
            nx++;
        }
        if (nx != sys->n) {
            code = cli_fail("--signal initial needs --x0 with %d numbers (the states: trike info), got %d", sys->n, nx);
            goto done;
        }
    }
    double freq = 1.0, amp = 1.0;
    if (kind == 2 && signal[4]) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", signal + (signal[4] == ':' ? 5 : 4));
        for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
            char *eq = strchr(tok, '='), *end;
            double v = eq ? strtod(eq + 1, &end) : NAN;
            if (!eq || *end || !isfinite(v)) {
                code = cli_fail("--signal '%s': expected sine:freq=F,amp=A", signal);
                goto done;
            }
            *eq = '\0';
            if (!strcmp(tok, "freq") && v > 0)
                freq = v;
            else if (!strcmp(tok, "amp"))
                amp = v;
            else {
                code = cli_fail("--signal '%s': expected sine:freq=F (> 0),amp=A", signal);
                goto done;
            }
        }
    }
    if (kind == 3) {
        if (!strchr(signal, '.')) {
            code = cli_fail("--signal '%s': expected step, impulse, initial, sine:freq=F,amp=A or a CSV file", signal);
            goto done;
        }
        if ((code = read_signal(signal, &t, &w, &nt)) >= 0)
            goto done;
    } else {
        double tend;
        if (tgrid) {
            double *tt;
            int n2;
            char buf[256];
            snprintf(buf, sizeof buf, "%s", tgrid);
            char *c1 = strchr(buf, ':');
            if (!c1 || strtod(buf, NULL) != 0.0 || trike_parse_speeds(tgrid, &tt, &n2) != TRIKE_OK || n2 < 2) {
                code = cli_fail("--t '%s': expected 0:T:N (N uniform samples from 0 to T s)", tgrid);
                goto done;
            }
            t = tt;
            nt = n2;
        } else {
            int rc = trike_sim_auto_grid(sys, &tend, &nt);
            if (rc != TRIKE_OK) {
                code = cli_fail("sim: %s", trike_strerror(rc));
                goto done;
            }
            t = malloc((size_t)nt * sizeof *t);
            for (int i = 0; t && i < nt; i++)
                t[i] = tend * i / (nt - 1);
        }
        if (kind == 2) {
            w = malloc((size_t)nt * sizeof *w);
            for (int i = 0; w && i < nt; i++)
                w[i] = amp * sin(2.0 * M_PI * freq * t[i]);
        }
    }
    y = malloc((size_t)nt * sys->p * sizeof *y);
    double *wall = kind == 2 || kind == 3 ? calloc((size_t)nt * sys->m, sizeof *wall) : NULL;
    int rc = y && t && (!(kind == 2 || kind == 3) || (w && wall)) ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_sim_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_sim_discretize(sys, t[1] - t[0], ws);
    if (rc == TRIKE_OK) {
        if (kind == 0)
            rc = trike_sim_step(ws, in, nt, y);
        else if (kind == 1)
            rc = trike_sim_impulse(ws, in, nt, y);
        else if (kind == 4)
            rc = trike_sim_run(ws, x0, NULL, nt, y);
        else {
            for (int i = 0; i < nt; i++)
                wall[(size_t)i * sys->m + in] = w[i];
            rc = trike_sim_run(ws, NULL, wall, nt, y);
        }
    }
    free(wall);
    if (rc != TRIKE_OK) {
        code = cli_fail("sim: %s", trike_strerror(rc));
        goto done;
    }
    if (o.plot) {
        char title[160];
        snprintf(title, sizeof title, "%s response to %s at u = %g m/s", signal, sys->inputs.name[in], u);
        trike_diag d = {0};
        rc = trike_plot_time(t, nt, y, sys->p, sel, nsel, &sys->outputs, title, o.plot, &d);
        if (rc != TRIKE_OK) {
            code = cli_fail_plot(rc, &d);
            goto done;
        }
    }
    /* a step: the figures of each output against its DC gain (the final value) */
    trike_step_info si[TRIKE_SIM_MAX_OUTPUTS];
    if (kind == 0) {
        trike_tf_ws *tw = NULL;
        trike_tf tf = {0};
        rc = trike_tf_ws_alloc(&tw, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
        for (int q = 0; rc == TRIKE_OK && q < nsel; q++) {
            rc = trike_tf_compute(sys, in, sel[q], &tf, tw);
            if (rc == TRIKE_OK)
                rc = trike_step_info_compute(t, y + sel[q], nt, (size_t)sys->p, tf.dcgain, &si[q]);
        }
        trike_tf_free(&tf);
        trike_tf_ws_free(tw);
        if (rc != TRIKE_OK) {
            code = cli_fail("sim: step figures: %s", trike_strerror(rc));
            goto done;
        }
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_sim_write_step(t, nt, y, sys->p, sel, nsel, &sys->outputs, kind == 0 ? si : NULL, o.fmt, o.out);
        code = cli_close_output(&o, rc == TRIKE_OK ? EXIT_OK : cli_fail("sim: %s", trike_strerror(rc)));
    }
done:
    free(t);
    free(w);
    free(y);
    trike_sim_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
