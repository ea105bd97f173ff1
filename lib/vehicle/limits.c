/* Static limits and steady-state handling of a three-wheeler (trike/limits.h; theory.md 9). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "io/model_impl.h"
#include "trike/limits.h"
#include "trike/tf.h"

#define G_ACC 9.80665

static double param(const trike_model *md, const char *name)
{
    const char *n;
    double v;
    for (int i = 0; trike_model_param(md, i, &n, &v); i++)
        if (!strncmp(n, name, strlen(name)) && n[strlen(name)] == ' ')
            return v;
    return NAN;
}

int trike_limits_compute(const trike_model *md, double u, double radius, const double *mu,
                         int nmu, trike_limits *out)
{
    memset(out, 0, sizeof *out);
    if (trike_model_kind(md) != TRIKE_KIND_THREE_WHEELER)
        return TRIKE_ENOTSUP;
    if (!(u > 0.0) || !isfinite(u) || !(radius >= 0.0) || !isfinite(radius) || nmu < 0 ||
        nmu > TRIKE_LIMITS_MAX_SURFACES - 4)
        return u > 0.0 ? TRIKE_EINVAL : TRIKE_EDOMAIN;
    static const char *const names[4] = {"dry", "wet", "snowy", "icy"};
    static const double table1[4] = {0.90, 0.60, 0.20, 0.05};
    out->speed = u;
    out->radius = radius;
    out->wheelbase = param(md, "wheelbase");
    out->track = param(md, "track");
    out->cg_to_single_axle = param(md, "cg_from_single_axle");
    out->cg_height = param(md, "cg_height");
    out->tip_ay = G_ACC * out->track * out->cg_to_single_axle / (2.0 * out->wheelbase * out->cg_height);
    out->tip_speed = radius > 0 ? sqrt(out->tip_ay * radius) : 0.0;
    for (int i = 0; i < 4 + nmu; i++) {
        double m = i < 4 ? table1[i] : mu[i - 4];
        if (!(m > 0.0) || !isfinite(m))
            return TRIKE_EINVAL;
        snprintf(out->surface[i], sizeof out->surface[i], i < 4 ? "%s" : "mu = %s", i < 4 ? names[i] : "");
        if (i >= 4)
            snprintf(out->surface[i], sizeof out->surface[i], "mu = %g", m);
        out->mu[i] = m;
        out->skid_ay[i] = m * G_ACC;
        out->skid_speed[i] = radius > 0 ? sqrt(out->skid_ay[i] * radius) : 0.0;
        out->tips_first[i] = out->tip_ay < out->skid_ay[i];
        out->nsurf++;
    }
    /* lumped single-track understeer gradient */
    double m = param(md, "mass"), cf = param(md, "front_cornering_stiffness"),
           cr = param(md, "rear_cornering_stiffness"), a = param(md, "front_axle_x"),
           b = -param(md, "rear_axle_x");
    double L = a + b;
    out->understeer = (m / L) * (b / cf - a / cr);
    out->oversteer = out->understeer < 0.0;
    out->char_speed = out->understeer == 0.0 ? INFINITY : sqrt(L / fabs(out->understeer));
    /* steady-state yaw-rate gains: DC gains of yaw_rate / each input */
    trike_eval *ev = NULL;
    trike_tf_ws *ws = NULL;
    trike_tf tf = {0};
    const trike_ss *sys;
    int rc = trike_eval_alloc(md, &ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, u, &sys, NULL);
    if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
    int oyaw = rc == TRIKE_OK ? trike_names_find(&sys->outputs, "yaw_rate") : -1;
    for (int j = 0; rc == TRIKE_OK && j < sys->m && out->ninputs < TRIKE_LIMITS_MAX_INPUTS; j++) {
        if (!strncmp(sys->inputs.name[j], "road_", 5))
            continue;
        rc = trike_tf_compute(sys, j, oyaw, &tf, ws);
        if (rc == TRIKE_OK) {
            snprintf(out->input[out->ninputs], sizeof out->input[0], "%s", sys->inputs.name[j]);
            out->yaw_gain[out->ninputs++] = tf.dcgain;
        }
    }
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    return rc;
}
