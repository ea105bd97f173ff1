/* Static limits and steady-state handling of a three-wheeler (trike/limits.h; theory.md 9).
 *
 * Geometry comes from the model's typed parameters (trike_model_tw_geometry); everything
 * else from the model's own steady state at u: x_ss = -A^-1 B for every input at once
 * (LAPACK dgesvx, with its forward error bound), y_ss = C x_ss + D. The roll gradient and
 * the load changes per lateral acceleration depend on u only through the steady steer angle
 * (delta = L_k / R_turn + K a_y: the load it displaces, t_n delta, and the wheel mass it moves,
 * e delta, roll the body; the spin's H r = I_w a_y / R_w is proportional to a_y), so a model
 * without a speed is evaluated at TRIKE_LIMITS_REF_SPEED for them, and says so. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/solve.h"
#include "trike/limits.h"
#include "trike/vehicle.h"
#include "linalg/consts.h"

#define TRIKE_LIMITS_REF_SPEED 10.0 /* m/s */

typedef struct steady {
    int n, m, p;
    double *y;    /* p x m, column-major: y_ss per unit of each input */
    double *xerr; /* m: forward error bound of each column, times ||x||_inf */
} steady;

/* y_ss = D - C A^-1 B at u; TRIKE_ESINGULAR when A is (numerically) singular */
static int steady_state(const trike_model *md, double u, steady *st)
{
    trike_eval *ev = NULL;
    const trike_ss *sys;
    trike_lsolver ls = {0};
    int rc = trike_eval_alloc(md, &ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, u, &sys, NULL);
    if (rc == TRIKE_OK) {
        st->n = sys->n;
        st->m = sys->m;
        st->p = sys->p;
        st->y = calloc((size_t)sys->p * sys->m, sizeof *st->y);
        st->xerr = calloc((size_t)sys->m, sizeof *st->xerr);
        rc = st->y && st->xerr ? trike_lsolve_alloc(&ls, sys->n, sys->m) : TRIKE_ENOMEM;
        ls.bounds = 1; /* the steady state's error bound: dgesvx's ferr */
    }
    if (rc == TRIKE_OK) {
        const trike_mat *rhs[1] = {&sys->B};
        double rcond;
        rc = trike_lsolve(&ls, &sys->A, rhs, 1, 1e3 * DBL_EPSILON, &rcond);
    }
    if (rc == TRIKE_OK) {
        const int n = sys->n;
        for (int j = 0; j < sys->m; j++) {
            const double *x = ls.x + (size_t)j * n; /* A x = B: x_ss = -x */
            double xn = 0.0;
            for (int k = 0; k < n; k++)
                xn = fmax(xn, fabs(x[k]));
            st->xerr[j] = ls.ferr[j] * xn;
            for (int i = 0; i < sys->p; i++) {
                double s = TRIKE_MAT_AT(sys->D, i, j);
                for (int k = 0; k < n; k++)
                    s -= TRIKE_MAT_AT(sys->C, i, k) * x[k];
                st->y[i + (size_t)j * sys->p] = s;
            }
        }
    }
    trike_lsolve_free(&ls);
    trike_eval_free(ev);
    return rc;
}

/* the input that steers (T_steer, or the first kinematic steer angle) or, without, Mz */
static int reference_input(const trike_names *in)
{
    int j = trike_names_find(in, "T_steer");
    for (int k = 0; j < 0 && k < in->count; k++)
        if (!strncmp(in->name[k], "steer_", 6))
            j = k;
    return j >= 0 ? j : trike_names_find(in, "Mz");
}

/* The steady yaw gain per road-wheel steer angle G = r / delta_road at the steady state st,
 * and a bound on its relative error; 0 when the model has no steer input. */
static int yaw_gain_per_steer(const trike_model *md, const steady *st, double *G, double *relG, char *input,
                              size_t size)
{
    const trike_names *in = trike_model_inputs(md), *on = trike_model_outputs(md);
    const int o_r = trike_names_find(on, "yaw_rate"), o_dl = trike_names_find(on, "steer"), jT = trike_names_find(in, "T_steer");
    const int p = st->p;
    *G = 0.0;
    *relG = 0.0;
    if (jT >= 0 && o_dl >= 0) {
        /* a steering assembly: r / (cos(eps) delta) for a handlebar torque */
        const double ce = cos(trike_model_three_wheeler(md)->steering.caster);
        const double r = st->y[o_r + (size_t)jT * p], d = st->y[o_dl + (size_t)jT * p];
        *G = r / (ce * d);
        *relG = st->xerr[jT] / fabs(r) + st->xerr[jT] / fabs(d);
        snprintf(input, size, "%s", "T_steer");
        return 1;
    }
    int any = 0;
    double xerr = 0.0;
    for (int j = 0; j < in->count; j++)
        if (!strncmp(in->name[j], "steer_", 6)) {
            *G += st->y[o_r + (size_t)j * p];
            xerr += st->xerr[j];
            any = 1;
        }
    *relG = any ? xerr / fabs(*G) : 0.0;
    snprintf(input, size, "%s", "steer angles");
    return any;
}

/* u / G(u) and its rounding level from the steady state st at speed u; 0 where not defined */
static int curvature_of(const trike_model *md, const steady *st, double u, double *f, double *ferr, char *input,
                        size_t size)
{
    double G, relG;
    if (!(yaw_gain_per_steer(md, st, &G, &relG, input, size) && isfinite(G) && G != 0.0))
        return 0;
    *f = u / G;
    *ferr = (8.0 * st->n * DBL_EPSILON + relG) * fabs(*f);
    return 1;
}

/* the same at a speed of its own */
static int steer_per_curvature(const trike_model *md, double u, double *f, double *ferr, char *input, size_t size)
{
    steady st = {0};
    int ok = steady_state(md, u, &st) == TRIKE_OK && curvature_of(md, &st, u, f, ferr, input, size);
    free(st.y);
    free(st.xerr);
    return ok;
}

/* The constant-radius understeer gradient (SAE J266, MODELS.md): on a circle of radius R the
 * road-wheel steer angle is delta_road = f(u) / R with f = u / G (in steady state r = u / R),
 * and a_y = u^2 / R, so K = d(delta_road)/d(a_y) = f'(u) / (2 u). For this model class f is a
 * quadratic in u (every steady term is either geometric, a function of 1/R, or proportional to
 * a_y, except a yaw-rate camber gain, linear in u), so the central difference
 * f'(u) = (f(1.5 u) - f(0.5 u)) / u is exact but for rounding. The kinematic term
 * f(u) - K u^2 (the wheelbase L for a vehicle whose steer angle alone scales it; less with
 * steer camber's thrust) gives the characteristic speed sqrt((f - K u^2) / K) (K > 0, where
 * the yaw gain per steer angle peaks) or the critical speed sqrt((f - K u^2) / -K) (K < 0,
 * where it becomes infinite). */
static void understeer(const trike_model *md, const steady *st, double u, trike_limits *out)
{
    double f0, e0, fl, el, fh, eh;
    if (!curvature_of(md, st, u, &f0, &e0, out->steer_input, sizeof out->steer_input) ||
        !steer_per_curvature(md, 0.5 * u, &fl, &el, out->steer_input, sizeof out->steer_input) ||
        !steer_per_curvature(md, 1.5 * u, &fh, &eh, out->steer_input, sizeof out->steer_input))
        return;
    out->has_understeer = 1;
    out->understeer = (fh - fl) / (2.0 * u * u);
    out->understeer_tol = (el + eh) / (2.0 * u * u);
    out->kinematic_term = f0 - out->understeer * u * u;
    out->neutral = fabs(out->understeer) <= out->understeer_tol;
    out->oversteer = !out->neutral && out->understeer < 0.0;
    out->char_speed = out->neutral || !(out->kinematic_term > 0.0) ? INFINITY
                                                                   : sqrt(out->kinematic_term / fabs(out->understeer));
}

int trike_limits_compute(const trike_model *md, double u, double radius, const double *mu,
                         int nmu, trike_limits *out)
{
    memset(out, 0, sizeof *out);
    const trike_three_wheeler *tw = trike_model_three_wheeler(md);
    const trike_tw_geometry *g = trike_model_tw_geometry(md);
    if (!tw)
        return TRIKE_ENOTSUP;
    if (!(u >= 0.0) || !isfinite(u) || !(radius >= 0.0) || !isfinite(radius) || nmu < 0 ||
        nmu > TRIKE_LIMITS_MAX_SURFACES - 4)
        return TRIKE_EINVAL;
    static const char *const names[4] = {"dry", "wet", "snowy", "icy"};
    static const double table1[4] = {0.90, 0.60, 0.20, 0.05};
    out->speed = u;
    out->radius = radius;
    out->wheelbase = g->wheelbase;
    out->track = g->track;
    out->cg_to_single_axle = g->cg_to_single;
    out->cg_height = tw->cg_height;
    out->roll_arm = tw->roll_arm;
    out->mass = tw->mass;
    const trike_tw_wheel *w = tw->wheel;
    out->sprung_mass = g->sprung_mass;
    out->tip_ay = TRIKE_G_ACC * out->track * out->cg_to_single_axle / (2.0 * out->wheelbase * out->cg_height);
    for (int i = 0; i < 4 + nmu; i++) {
        double m = i < 4 ? table1[i] : mu[i - 4];
        if (!(m > 0.0) || !isfinite(m))
            return TRIKE_EINVAL;
        if (i < 4)
            snprintf(out->surface[i], sizeof out->surface[i], "%s", names[i]);
        else
            snprintf(out->surface[i], sizeof out->surface[i], "mu = %g", m);
        out->mu[i] = m;
        out->skid_ay[i] = m * TRIKE_G_ACC;
        out->nsurf++;
    }
    /* the steady state: roll gradient, load changes, yaw gains */
    steady st = {0};
    out->steady_speed = u > 0.0 ? u : TRIKE_LIMITS_REF_SPEED;
    int rc = steady_state(md, out->steady_speed, &st);
    if (rc == TRIKE_OK) {
        const trike_names *in = trike_model_inputs(md), *on = trike_model_outputs(md);
        const int jr = reference_input(in), o_ay = trike_names_find(on, "lateral_acc"), o_phi = trike_names_find(on, "roll");
        int o_fz[TRIKE_TW_WHEELS];
        for (int i = 0; i < TRIKE_TW_WHEELS; i++) {
            char nm[64];
            snprintf(nm, sizeof nm, "tyre_force_%s", w[i].name);
            o_fz[i] = trike_names_find(on, nm);
        }
        /* the builder's channels; a model without them is not a three-wheeler's */
        const int have = jr >= 0 && o_ay >= 0 && o_phi >= 0 && o_fz[0] >= 0 && o_fz[1] >= 0 && o_fz[2] >= 0;
        const double ay = have ? st.y[o_ay + (size_t)jr * st.p] : 0.0;
        if (!(ay != 0.0)) {
            free(st.y);
            free(st.xerr);
            return TRIKE_EMODEL;
        }
        out->roll_gradient = st.y[o_phi + (size_t)jr * st.p] / ay;
        out->tip_ay_roll = TRIKE_G_ACC * out->track * out->cg_to_single_axle /
                           (2.0 * out->wheelbase *
                            (out->cg_height + out->sprung_mass / out->mass * TRIKE_G_ACC * out->roll_arm * out->roll_gradient));
        /* the first wheel to lift in either turning direction; of a mirrored pair the one
           that unloads in a left turn (a_y > 0) */
        out->liftoff_ay = INFINITY;
        int first = -1;
        double c_first = 0.0;
        for (int i = 0; i < TRIKE_TW_WHEELS; i++) {
            const double c = st.y[o_fz[i] + (size_t)jr * st.p] / ay; /* N per m/s^2 */
            if (c == 0.0)
                continue;
            const double a = g->static_load[i] / fabs(c);
            const int mirror = first >= 0 && fabs(a - out->liftoff_ay) <= 8 * DBL_EPSILON * a;
            if (first < 0 || (mirror ? c < c_first : a < out->liftoff_ay)) {
                out->liftoff_ay = mirror ? fmin(a, out->liftoff_ay) : a;
                first = i;
                c_first = c;
            }
        }
        if (first >= 0)
            snprintf(out->liftoff_wheel, sizeof out->liftoff_wheel, "%s", w[first].name);
        /* at a crawl a steady turn at these lateral accelerations needs a steer angle of many
           radians (delta = L a_y / u^2): its displaced load then rolls the body the wrong way
           and the linear thresholds are no answer */
        if (!(out->roll_gradient > -INFINITY && out->roll_gradient < INFINITY) || !(out->tip_ay_roll > 0.0) ||
            !(out->liftoff_ay > 0.0)) {
            free(st.y);
            free(st.xerr);
            return TRIKE_EDOMAIN;
        }
        if (u > 0.0) {
            understeer(md, &st, u, out); /* the steady state at u is the one above */
            const int o_r = trike_names_find(on, "yaw_rate");
            for (int j = 0; o_r >= 0 && j < in->count && out->ninputs < TRIKE_LIMITS_MAX_INPUTS; j++) {
                if (!strncmp(in->name[j], "road_", 5))
                    continue;
                snprintf(out->input[out->ninputs], sizeof out->input[0], "%s", in->name[j]);
                out->yaw_gain[out->ninputs++] = st.y[o_r + (size_t)j * st.p];
            }
        }
    }
    free(st.y);
    free(st.xerr);
    if (rc != TRIKE_OK)
        return rc;
    const double s = radius > 0.0 ? radius : 0.0;
    out->tip_speed = sqrt(out->tip_ay * s);
    out->tip_speed_roll = sqrt(out->tip_ay_roll * s);
    out->liftoff_speed = isfinite(out->liftoff_ay) ? sqrt(out->liftoff_ay * s) : INFINITY;
    for (int i = 0; i < out->nsurf; i++) {
        out->skid_speed[i] = sqrt(out->skid_ay[i] * s);
        out->tips_first[i] = out->liftoff_ay < out->skid_ay[i];
    }
    return TRIKE_OK;
}
