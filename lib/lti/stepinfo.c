/* Step-response figures from samples (trike/sim.h; theory.md 11.1), with MATLAB's stepinfo
 * definitions for a response from rest (y(0) = 0) to the final value yf (the DC gain):
 *   peak           max |y| and its time;
 *   overshoot      100 max(0, max(y / yf) - 1) %, undershoot 100 max(0, -min(y / yf)) %;
 *   rise time      from y / yf first reaching 0.1 to first reaching 0.9;
 *   settling time  the last time |y / yf - 1| leaves the 2 % band (NaN when the samples end
 *                  outside it: not settled within the simulated time).
 * Crossing times are interpolated linearly between samples. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include "trike/sim.h"
#include "trike/tf.h"
#include "trike/status.h"

/* the time where g crosses level between (t0, g0) and (t1, g1) */
static double cross(double t0, double t1, double g0, double g1, double level)
{
    return g1 == g0 ? t1 : t0 + (t1 - t0) * (level - g0) / (g1 - g0);
}

void trike_step_acc_init(trike_step_acc *a, double yf)
{
    *a = (trike_step_acc){0};
    a->yf = yf;
    a->peak = a->peak_time = a->t10 = a->t90 = a->t0 = NAN;
    a->gmax = -INFINITY;
    a->gmin = INFINITY;
}

void trike_step_acc_add(trike_step_acc *a, const double *t, const double *y, int n, size_t stride)
{
    const int has_final = isfinite(a->yf) && a->yf != 0.0;
    for (int k = 0; k < n; k++, a->n++) {
        const double yk = y[(size_t)k * stride], tk = t[k];
        if (a->n == 0) {
            a->t0 = tk;
            a->peak = fabs(yk);
            a->peak_time = tk;
        } else if (fabs(yk) > a->peak) { /* the first sample of the largest |y| */
            a->peak = fabs(yk);
            a->peak_time = tk;
        }
        if (!has_final)
            continue;
        const double g = yk / a->yf;
        a->gmax = fmax(a->gmax, g);
        a->gmin = fmin(a->gmin, g);
        if (a->n > 0) {
            const double gp = a->g_prev;
            if (isnan(a->t10) && gp < 0.1 && g >= 0.1)
                a->t10 = cross(a->t_prev, tk, gp, g, 0.1);
            if (isnan(a->t90) && gp < 0.9 && g >= 0.9)
                a->t90 = cross(a->t_prev, tk, gp, g, 0.9);
        }
        if (a->out_state == 1) { /* the sample after the last one outside the band so far */
            a->next_g = g;
            a->next_t = tk;
            a->out_state = 2;
        }
        if (fabs(g - 1.0) > 0.02) {
            a->out_g = g;
            a->out_t = tk;
            a->out_state = 1;
        }
        a->g_prev = g;
        a->t_prev = tk;
    }
}

int trike_step_acc_finish(const trike_step_acc *a, trike_step_info *out)
{
    out->kind = TRIKE_STEP_SETTLES;
    out->pole_re = out->pole_im = 0.0;
    out->final_value = a->yf;
    out->peak = out->peak_time = out->overshoot_pct = out->undershoot_pct = NAN;
    out->rise_time = out->settling_time = NAN;
    if (a->n < 2)
        return TRIKE_EINVAL;
    out->peak = a->peak;
    out->peak_time = a->peak_time;
    if (!(isfinite(a->yf) && a->yf != 0.0))
        return TRIKE_OK; /* no final value: only the peak is defined */
    out->overshoot_pct = 100.0 * fmax(0.0, a->gmax - 1.0);
    out->undershoot_pct = 100.0 * fmax(0.0, -a->gmin);
    out->rise_time = a->t90 - a->t10;
    if (a->out_state == 0)
        out->settling_time = a->t0;
    else if (a->out_state == 2)
        out->settling_time = cross(a->out_t, a->next_t, a->out_g, a->next_g, a->out_g > 1.0 ? 1.02 : 0.98);
    return TRIKE_OK;
}

int trike_step_info_compute(const double *t, const double *y, int n, size_t stride, double yf, trike_step_info *out)
{
    trike_step_acc a;
    trike_step_acc_init(&a, yf);
    if (n >= 2 && t && y)
        trike_step_acc_add(&a, t, y, n, stride);
    return trike_step_acc_finish(&a, out);
}

int trike_step_kind(const trike_tf *tf, double *pole_re, double *pole_im)
{
    *pole_re = *pole_im = 0.0;
    if (!tf || tf->npoles == 0 || tf->identically_zero)
        return TRIKE_STEP_SETTLES;
    double S = 0.0;
    int right = 0;
    for (int i = 0; i < tf->npoles; i++) {
        S = fmax(S, cabs(tf->poles[i]));
        if (creal(tf->poles[i]) > creal(tf->poles[right]) ||
            (creal(tf->poles[i]) == creal(tf->poles[right]) && cimag(tf->poles[i]) > cimag(tf->poles[right])))
            right = i;
    }
    const double t = 16.0 * DBL_EPSILON * S, re = creal(tf->poles[right]), im = cimag(tf->poles[right]);
    if (re < -t)
        return TRIKE_STEP_SETTLES;
    *pole_re = re;
    *pole_im = im;
    if (re > t)
        return TRIKE_STEP_UNSTABLE;
    /* on the axis: at 0 an integrator (unless a zero there cancels it: then the DC gain is
     * finite and the pole at 0 is not the channel's) */
    return fabs(im) <= t && tf->integrators > 0 ? TRIKE_STEP_RAMPS : TRIKE_STEP_MARGINAL;
}

void trike_step_info_restrict(trike_step_info *si, int kind, double pole_re, double pole_im)
{
    si->kind = kind;
    si->pole_re = pole_re;
    si->pole_im = pole_im;
    if (kind == TRIKE_STEP_SETTLES)
        return;
    si->final_value = si->overshoot_pct = si->undershoot_pct = si->rise_time = si->settling_time = NAN;
    if (kind == TRIKE_STEP_UNSTABLE)
        si->peak = si->peak_time = NAN;
}

void trike_step_kind_text(int kind, double pole_re, double pole_im, char *buf, size_t size)
{
    if (!buf || size == 0)
        return;
    const char *what = kind == TRIKE_STEP_UNSTABLE   ? "unstable"
                       : kind == TRIKE_STEP_MARGINAL ? "marginal"
                       : kind == TRIKE_STEP_RAMPS    ? "integrator"
                                                     : "";
    const char *then = kind == TRIKE_STEP_UNSTABLE   ? "the response grows without bound, no figure is defined"
                       : kind == TRIKE_STEP_MARGINAL ? "the response never settles, only the peak over the samples is given"
                                                     : "the response ramps, no final value: only the peak over the samples";
    if (kind == TRIKE_STEP_SETTLES)
        snprintf(buf, size, "%s", "");
    else if (pole_im != 0.0)
        snprintf(buf, size, "%s: poles at %.6g +- %.6gi 1/s, %s", what, pole_re, fabs(pole_im), then);
    else
        snprintf(buf, size, "%s: a pole at %.6g 1/s, %s", what, pole_re == 0.0 ? 0.0 : pole_re, then);
}
