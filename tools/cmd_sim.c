/* trike sim: time responses to a step, an impulse, a sine or a signal file (docs/cli.md#sim). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike sim [MODEL.yaml] [--input NAME|K] [--output NAME|K[,NAME...]] [--speed U]\n"
    "                 [--signal step|impulse|initial|sine:freq=F,amp=A|FILE.csv] [--x0 X1,X2,...]\n"
    "                 [--t 0:T:N] [--loop camber|IN:OUT:GAIN,...]\n"
    "                 [--plot FILE.svg|png] [--format table|csv|md|json] [-o FILE] [--set KEY=VALUE]\n"
    "Time response from rest to an input on one channel, by exact (zero-order-hold)\n"
    "discretization: a unit step, a unit impulse, a sine (F in Hz) or samples t,value from a CSV\n"
    "file (uniform t from 0); initial: the free response from the state --x0. Without --t: to\n"
    "5 time constants of the slowest mode with 20\n"
    "samples per period of the fastest. Without --output: every output. --loop: the response of\n"
    "the loop L broken at one point, from its command to its return (see trike margins --help).\n";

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

/* The response as trike_io_write_sim_stream asks for it, a block at a time: the simulation
 * starts again from rest when the writer asks for sample 0 again. */
typedef struct {
    trike_sim_ws *ws;
    const trike_ss *sys;
    int kind, in, nt; /* kind: 0 step, 1 impulse, 2 sine, 3 signal file, 4 initial */
    double tend, freq, amp;
    const double *tfile, *wfile, *x0; /* signal file samples; x0: impulse B e_j or --x0 */
    double *wbuf;                     /* a block of inputs, m per sample */
    int over_k, over_q;               /* the first sample and output that is not finite (-1: none) */
    double over_t;
    const int *sel;                   /* the outputs written: only theirs count */
    int nsel;
} sim_src;

/* the first output sample that overflowed, for the warning and exit status 3 (issue 29 item 8:
   inf and '-' were printed with exit 0) */
static void note_overflow(sim_src *s, int k0, int nk, const double *t, const double *y)
{
    const int p = s->sys->p;
    for (int k = 0; s->over_k < 0 && k < nk; k++)
        for (int j = 0; j < s->nsel; j++)
            if (!isfinite(y[(size_t)k * p + s->sel[j]])) {
                s->over_k = k0 + k;
                s->over_q = s->sel[j];
                s->over_t = t[k];
                break;
            }
}

static int sim_fill(void *ctx, int k0, int nk, double *t, double *y)
{
    sim_src *s = ctx;
    const int m = s->sys->m;
    int rc = k0 == 0 ? trike_sim_start(s->ws, s->kind == 1 || s->kind == 4 ? s->x0 : NULL) : TRIKE_OK;
    for (int k = 0; k < nk; k++) /* the grid as cli_parse_speeds and the automatic one give it */
        t[k] = s->kind == 3 ? s->tfile[k0 + k] : k0 + k == s->nt - 1 ? s->tend : s->tend * (k0 + k) / (s->nt - 1);
    if (rc != TRIKE_OK)
        return rc;
    if (s->kind == 0)
        rc = trike_sim_advance_step(s->ws, s->in, nk, y);
    else if (s->kind == 1 || s->kind == 4)
        rc = trike_sim_advance(s->ws, NULL, nk, NULL, y);
    else {
        memset(s->wbuf, 0, (size_t)nk * m * sizeof *s->wbuf);
        for (int k = 0; k < nk; k++)
            s->wbuf[(size_t)k * m + s->in] = s->kind == 2 ? s->amp * sin(2.0 * M_PI * s->freq * t[k]) : s->wfile[k0 + k];
        rc = trike_sim_advance(s->ws, s->wbuf, nk, NULL, y);
    }
    if (rc == TRIKE_OK)
        note_overflow(s, k0, nk, t, y);
    return rc;
}

/* the whole response, for a plot */
static int sim_all(sim_src *s, double *t, double *y)
{
    int rc = TRIKE_OK;
    for (int k0 = 0; rc == TRIKE_OK && k0 < s->nt; k0 += TRIKE_SIM_STREAM_BLOCK) {
        const int nk = s->nt - k0 < TRIKE_SIM_STREAM_BLOCK ? s->nt - k0 : TRIKE_SIM_STREAM_BLOCK;
        rc = sim_fill(s, k0, nk, t + k0, y + (size_t)k0 * s->sys->p);
    }
    return rc;
}

/* a step's figures, each output against its DC gain (the final value), in one pass */
static int step_figures(sim_src *s, const int *sel, int nsel, trike_step_info *si)
{
    const trike_ss *sys = s->sys;
    trike_tf_ws *tw = NULL;
    trike_tf tf = {0};
    trike_step_acc *acc = malloc((size_t)nsel * sizeof *acc);
    double *t = malloc(TRIKE_SIM_STREAM_BLOCK * sizeof *t), *y = malloc((size_t)TRIKE_SIM_STREAM_BLOCK * sys->p * sizeof *y);
    int rc = acc && t && y ? trike_tf_ws_alloc(&tw, sys->n, sys->m, sys->p) : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    int *kind = malloc((size_t)nsel * sizeof *kind);
    double *pole = malloc((size_t)nsel * 2 * sizeof *pole);
    if (rc == TRIKE_OK && (!kind || !pole))
        rc = TRIKE_ENOMEM;
    for (int q = 0; rc == TRIKE_OK && q < nsel; q++) {
        rc = trike_tf_compute(sys, s->in, sel[q], &tf, tw);
        trike_step_acc_init(&acc[q], tf.dcgain);
        /* an unstable channel's figures are not its response's (issue 25: overshoot 9041 %) */
        kind[q] = trike_step_kind(&tf, &pole[2 * q], &pole[2 * q + 1]);
    }
    for (int k0 = 0; rc == TRIKE_OK && k0 < s->nt; k0 += TRIKE_SIM_STREAM_BLOCK) {
        const int nk = s->nt - k0 < TRIKE_SIM_STREAM_BLOCK ? s->nt - k0 : TRIKE_SIM_STREAM_BLOCK;
        rc = sim_fill(s, k0, nk, t, y);
        for (int q = 0; rc == TRIKE_OK && q < nsel; q++)
            trike_step_acc_add(&acc[q], t, y + sel[q], nk, (size_t)sys->p);
    }
    for (int q = 0; rc == TRIKE_OK && q < nsel; q++) {
        rc = trike_step_acc_finish(&acc[q], &si[q]);
        trike_step_info_restrict(&si[q], kind[q], pole[2 * q], pole[2 * q + 1]);
    }
    free(kind);
    free(pole);
    trike_tf_free(&tf);
    trike_tf_ws_free(tw);
    free(acc);
    free(t);
    free(y);
    return rc;
}

/* the outputs to print: --output's list of names or indices, or all of them */
static int select_outputs(const cli_opts *o, const trike_model *model, const trike_ss *sys, int *sel, int *nsel)
{
    *nsel = 0;
    if (!o->output) {
        if (sys->p > TRIKE_SIM_MAX_OUTPUTS)
            return cli_fail("sim: the model has %d outputs; choose at most %d with --output", sys->p,
                            TRIKE_SIM_MAX_OUTPUTS);
        for (; *nsel < sys->p; ++*nsel)
            sel[*nsel] = *nsel;
        return -1;
    }
    char buf[1 << 15];
    if (strlen(o->output) >= sizeof buf) /* never a cut list whose last name means another */
        return cli_fail("sim: --output: the list is longer than %zu characters", sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", o->output);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (*nsel == TRIKE_SIM_MAX_OUTPUTS)
            return cli_fail("sim: --output: at most %d outputs", TRIKE_SIM_MAX_OUTPUTS);
        cli_opts oo = {0};
        oo.output = tok;
        int dummy, code;
        if ((code = cli_channel(&oo, model, &dummy, &sel[*nsel])) >= 0)
            return code;
        ++*nsel;
    }
    return -1;
}

/* --x0: the n initial states */
static int parse_x0(const char *x0s, int n, double *x0)
{
    int nx = 0;
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", x0s ? x0s : "");
    for (char *tok = strtok(buf, ","); tok && nx < 256; tok = strtok(NULL, ",")) {
        char *end;
        x0[nx] = strtod(tok, &end);
        if (*end || !isfinite(x0[nx]))
            return cli_fail("--x0: expected %d numbers", n);
        nx++;
    }
    if (nx != n)
        return cli_fail("--signal initial needs --x0 with %d numbers (the states: trike info), got %d", n, nx);
    return -1;
}

/* sine:freq=F,amp=A (either or both; freq 1 Hz and amp 1 by default) */
static int parse_sine(const char *signal, double *freq, double *amp)
{
    *freq = 1.0;
    *amp = 1.0;
    if (!signal[4])
        return -1;
    char buf[256];
    snprintf(buf, sizeof buf, "%s", signal + (signal[4] == ':' ? 5 : 4));
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        char *eq = strchr(tok, '='), *end;
        double v = eq ? strtod(eq + 1, &end) : NAN;
        if (!eq || *end || !isfinite(v))
            return cli_fail("--signal '%s': expected sine:freq=F,amp=A", signal);
        *eq = '\0';
        if (!strcmp(tok, "freq") && v > 0)
            *freq = v;
        else if (!strcmp(tok, "amp"))
            *amp = v;
        else
            return cli_fail("--signal '%s': expected sine:freq=F (> 0),amp=A", signal);
    }
    return -1;
}

/* --plot: the whole response drawn, each output a pane labelled with its unit */
static int plot_response(sim_src *src, const trike_model *model, const char *signal, int in, double u,
                         const int *sel, int nsel, const char *path)
{
    const trike_ss *sys = src->sys;
    const int nt = src->nt;
    /* a plot draws every sample: the one case that holds the whole response */
    double *ta = malloc((size_t)nt * sizeof *ta), *ya = malloc((size_t)nt * sys->p * sizeof *ya);
    int rc = ta && ya ? sim_all(src, ta, ya) : TRIKE_ENOMEM, code = -1;
    trike_diag d = {0};
    if (rc != TRIKE_OK) {
        free(ta);
        free(ya);
        return cli_fail("sim: %s", trike_strerror(rc));
    }
    {
        char title[320];
        const char *mn = trike_model_name(model);
        snprintf(title, sizeof title, "%s%s%s response to %s at u = %g m/s", mn, mn[0] ? ": " : "", signal,
                 sys->inputs.name[in], u);
        trike_names lab = {0};
        rc = trike_names_alloc(&lab, sys->p, "y");
        for (int q = 0; rc == TRIKE_OK && q < sys->p; q++) {
            const char *unit = trike_model_unit(model, sys->outputs.name[q]);
            char buf[160];
            snprintf(buf, sizeof buf, unit[0] ? "%s [%s]" : "%s", sys->outputs.name[q], unit);
            rc = trike_names_set(&lab, q, buf);
        }
        if (rc == TRIKE_OK)
            rc = trike_plot_time(ta, nt, ya, sys->p, sel, nsel, &lab, title, path, &d);
        trike_names_free(&lab);
    }
    if (rc != TRIKE_OK)
        code = cli_fail_plot(rc, &d);
    free(ta);
    free(ya);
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
    int code = cli_parse(k, args, &o, CLI_SPEED | CLI_CHANNEL | CLI_PLOT | CLI_LOOP, usage);
    if (code >= 0)
        return code;
    trike_model *model = NULL;
    trike_eval *ev = NULL;
    trike_sim_ws *ws = NULL;
    double *t = NULL, *w = NULL, u;
    sim_src src = {0};
    int nt = 0, in, sel[TRIKE_SIM_MAX_OUTPUTS], nsel = 0;
    const trike_ss *sys;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    cli_opts oi = o;
    oi.output = NULL; /* outputs are a list here: resolved below */
    if ((code = cli_channel(&oi, model, &in, &sel[0])) >= 0 || (code = cli_system_at(&o, model, &ev, &sys, &u)) >= 0)
        goto done;
    if ((code = select_outputs(&o, model, sys, sel, &nsel)) >= 0)
        goto done;
    int kind = !strcmp(signal, "step") ? 0 : !strcmp(signal, "impulse") ? 1 : !strncmp(signal, "sine", 4) ? 2
             : !strcmp(signal, "initial") ? 4 : 3;
    if (x0s && kind != 4) {
        code = cli_fail("sim: --x0 goes with --signal initial");
        goto done;
    }
    if (tgrid && kind == 3) {
        code = cli_fail("sim: a signal file gives its own times; drop --t");
        goto done;
    }
    double x0[256] = {0}, freq = 1.0, amp = 1.0;
    if ((kind == 4 && (code = parse_x0(x0s, sys->n, x0)) >= 0) || (kind == 2 && (code = parse_sine(signal, &freq, &amp)) >= 0))
        goto done;
    src = (sim_src){.sys = sys, .kind = kind, .in = in, .freq = freq, .amp = amp, .x0 = x0};
    if (kind == 3) {
        if (!strchr(signal, '.')) {
            code = cli_fail("--signal '%s': expected step, impulse, initial, sine:freq=F,amp=A or a CSV file", signal);
            goto done;
        }
        if ((code = read_signal(signal, &t, &w, &nt)) >= 0)
            goto done;
        src.tfile = t;
        src.wfile = w;
        src.tend = t[nt - 1];
    } else if (tgrid) {
        if (cli_parse_time_grid(tgrid, &src.tend, &nt) < 0) {
            code = cli_fail("--t '%s': expected 0:T:N (N uniform samples from 0 to T s)", tgrid);
            goto done;
        }
    } else {
        int rc = trike_sim_auto_grid(sys, &src.tend, &nt);
        if (rc != TRIKE_OK) {
            code = cli_fail("sim: %s", trike_strerror(rc));
            goto done;
        }
    }
    src.nt = nt;
    src.over_k = src.over_q = -1;
    src.sel = sel;
    src.nsel = nsel;
    if (kind == 1)
        for (int i = 0; i < sys->n; i++)
            x0[i] = TRIKE_MAT_AT(sys->B, i, in); /* x(0+) = B e_j */
    /* the step between samples: the file's, or T / (N - 1) as the grid's first step */
    const double h = kind == 3 ? t[1] - t[0] : src.tend * 1 / (nt - 1);
    if (kind == 2 && !(freq * h <= 0.5)) { /* sampled above Nyquist the sine is another (aliased) one */
        code = cli_fail("--signal sine: freq = %g Hz is above the grid's Nyquist frequency %g Hz (step %g s); give "
                        "more samples (--t 0:T:N)", freq, 0.5 / h, h);
        goto done;
    }
    src.wbuf = malloc((size_t)TRIKE_SIM_STREAM_BLOCK * (sys->m ? sys->m : 1) * sizeof *src.wbuf);
    int rc = src.wbuf ? trike_sim_ws_alloc(&ws, sys->n, sys->m, sys->p) : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_sim_discretize(sys, h, ws);
    src.ws = ws;
    if (rc == TRIKE_OK && o.plot && (code = plot_response(&src, model, signal, in, u, sel, nsel, o.plot)) >= 0)
        goto done;
    if (rc == TRIKE_EDOMAIN) { /* from the discretization: exp(A h) cannot be formed */
        code = cli_fail("sim: the step h = %g s is too long for this system: exp(A h) overflows (||A h|| beyond "
                        "2^1000, a growth rate times h beyond 709, or A not finite); give a grid with more samples "
                        "(--t 0:T:N)", h);
        goto done;
    }
    if (rc != TRIKE_OK) {
        code = cli_fail("sim: %s", trike_strerror(rc));
        goto done;
    }
    trike_step_info si[TRIKE_SIM_MAX_OUTPUTS];
    if (kind == 0 && o.fmt != TRIKE_FORMAT_CSV && (rc = step_figures(&src, sel, nsel, si)) != TRIKE_OK) {
        code = cli_fail("sim: step figures: %s", trike_strerror(rc));
        goto done;
    }
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_io_write_sim_stream(sim_fill, &src, nt, sys->p, sel, nsel, &sys->outputs,
                                       kind == 0 && o.fmt != TRIKE_FORMAT_CSV ? si : NULL, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "sim");
        if (code == EXIT_OK && src.over_k >= 0) { /* written as inf / '-', said, and not a success */
            fprintf(stderr,
                    "trike: sim: the response overflows: %s is not finite from t = %g s (sample %d) on; the states "
                    "it does not couple to are kept\n",
                    sys->outputs.name[src.over_q], src.over_t, src.over_k + 1);
            code = EXIT_NUMERIC;
        }
    }
done:
    free(t);
    free(w);
    free(src.wbuf);
    trike_sim_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
    return code;
}
