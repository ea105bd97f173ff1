/* --loop: bode, margins and sim of a feedback loop broken at one point (docs/cli.md#loops,
 * trike/loop.h). "camber" is the three-wheeler's own active camber loop; a list of terms
 * INPUT:OUTPUT:GAIN is a law w_INPUT = -GAIN y_OUTPUT of the (open) model. The loop's system
 * replaces the model's at every speed, with one channel, in and out named after the loop. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

#define LOOP_MAX_TERMS 64

/* one loop per process: set up with the model, freed at exit */
static struct {
    int on;
    trike_loop lp;
    trike_ss sys;
    char law[1024]; /* "T_steer = -300 steer, Mz = -5 yaw_rate" or "camber" */
} cli_lp;

static void loop_release(void)
{
    trike_ss_free(&cli_lp.sys);
    trike_loop_free(&cli_lp.lp);
    cli_lp.on = 0;
}

int cli_loop_setup(const cli_opts *o, const trike_model *model)
{
    if (!o->loop)
        return -1;
    if (o->input || o->output)
        return cli_fail("%s: --loop is the channel (in and out at the loop's break); drop --input/--output", o->cmd);
    char msg[512];
    int rc;
    cli_lp.law[0] = '\0';
    if (!strcmp(o->loop, "camber")) {
        rc = trike_loop_camber(model, &cli_lp.lp, msg, sizeof msg);
        snprintf(cli_lp.law, sizeof cli_lp.law, "camber (the active camber law)");
    } else {
        char buf[4096];
        if (strlen(o->loop) >= sizeof buf)
            return cli_fail("--loop: the list is longer than %zu characters", sizeof buf - 1);
        snprintf(buf, sizeof buf, "%s", o->loop);
        trike_loop_term t[LOOP_MAX_TERMS];
        const char *terms[LOOP_MAX_TERMS];
        const int nterms = cli_split_keys(buf, terms, LOOP_MAX_TERMS, o->cmd, "--loop");
        if (nterms < 0)
            return EXIT_USAGE;
        int nt = 0;
        for (int q = 0; q < nterms; q++) {
            char *tok = (char *)terms[q], *c1 = strchr(tok, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL, *end;
            if (!c1 || !c2)
                return cli_fail("--loop '%s': expected camber or INPUT:OUTPUT:GAIN[,...] (a law INPUT = -GAIN OUTPUT)",
                                o->loop);
            *c1 = *c2 = '\0';
            int code = cli_find_channel("loop input", tok, trike_model_inputs(model), &t[nt].input);
            if (code < 0) code = cli_find_channel("loop output", c1 + 1, trike_model_outputs(model), &t[nt].output);
            if (code >= 0)
                return code;
            t[nt].gain = strtod(c2 + 1, &end);
            if (end == c2 + 1 || *end || !isfinite(t[nt].gain))
                return cli_fail("--loop: the gain '%s' of %s:%s is not a finite number", c2 + 1, tok, c1 + 1);
            const size_t at = strlen(cli_lp.law);
            if (at + 1 < sizeof cli_lp.law)
                snprintf(cli_lp.law + at, sizeof cli_lp.law - at, "%s%s = %.6g %s", nt ? ", " : "",
                         trike_model_inputs(model)->name[t[nt].input], -t[nt].gain,
                         trike_model_outputs(model)->name[t[nt].output]);
            nt++;
        }
        rc = trike_loop_terms(trike_model_ninputs(model), trike_model_noutputs(model), t, nt, &cli_lp.lp, msg,
                              sizeof msg);
    }
    if (rc == TRIKE_OK)
        rc = trike_loop_ss_alloc(&cli_lp.lp, trike_model_nstates(model), trike_model_states(model), &cli_lp.sys);
    if (rc != TRIKE_OK) {
        trike_loop_free(&cli_lp.lp);
        return rc == TRIKE_ENOMEM ? cli_fail("out of memory"), EXIT_NUMERIC : cli_fail("--loop '%s': %s", o->loop, msg);
    }
    cli_lp.on = 1;
    atexit(loop_release);
    return -1;
}

int cli_eval(trike_eval *ev, double u, const trike_ss **sys, trike_diag *d)
{
    int rc = trike_eval_at(ev, u, sys, d);
    if (rc != TRIKE_OK || !cli_lp.on)
        return rc;
    rc = trike_loop_apply(&cli_lp.lp, *sys, &cli_lp.sys);
    *sys = &cli_lp.sys;
    return rc;
}

const char *cli_input_name(const trike_model *model, int in)
{
    return cli_lp.on ? cli_lp.lp.name : trike_model_inputs(model)->name[in];
}

const char *cli_output_name(const trike_model *model, int out)
{
    return cli_lp.on ? cli_lp.lp.name : trike_model_outputs(model)->name[out];
}

const char *cli_loop_law(void)
{
    return cli_lp.on ? cli_lp.law : NULL;
}
