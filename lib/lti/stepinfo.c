/* Step-response figures from samples (trike/sim.h; theory.md 11.1), with MATLAB's stepinfo
 * definitions for a response from rest (y(0) = 0) to the final value yf (the DC gain):
 *   peak           max |y| and its time;
 *   overshoot      100 max(0, max(y / yf) - 1) %, undershoot 100 max(0, -min(y / yf)) %;
 *   rise time      from y / yf first reaching 0.1 to first reaching 0.9;
 *   settling time  the last time |y / yf - 1| leaves the 2 % band (NaN when the samples end
 *                  outside it: not settled within the simulated time).
 * Crossing times are interpolated linearly between samples. */
#include <math.h>
#include <stddef.h>
#include "trike/sim.h"
#include "trike/status.h"

/* the time where g crosses level between samples k - 1 and k */
static double cross(const double *t, double g0, double g1, int k, double level)
{
    return g1 == g0 ? t[k] : t[k - 1] + (t[k] - t[k - 1]) * (level - g0) / (g1 - g0);
}

int trike_step_info_compute(const double *t, const double *y, int n, size_t stride, double yf, trike_step_info *out)
{
    out->final_value = yf;
    out->peak = out->peak_time = out->overshoot_pct = out->undershoot_pct = NAN;
    out->rise_time = out->settling_time = NAN;
    if (n < 2 || !t || !y)
        return TRIKE_EINVAL;
    int kp = 0;
    for (int k = 1; k < n; k++)
        if (fabs(y[(size_t)k * stride]) > fabs(y[(size_t)kp * stride]))
            kp = k;
    out->peak = fabs(y[(size_t)kp * stride]);
    out->peak_time = t[kp];
    if (!(isfinite(yf) && yf != 0.0))
        return TRIKE_OK; /* no final value: only the peak is defined */
    double gmax = -INFINITY, gmin = INFINITY, t10 = NAN, t90 = NAN;
    int last_out = -1;
    for (int k = 0; k < n; k++) {
        const double g = y[(size_t)k * stride] / yf;
        gmax = fmax(gmax, g);
        gmin = fmin(gmin, g);
        if (k > 0) {
            const double gp = y[(size_t)(k - 1) * stride] / yf;
            if (isnan(t10) && gp < 0.1 && g >= 0.1)
                t10 = cross(t, gp, g, k, 0.1);
            if (isnan(t90) && gp < 0.9 && g >= 0.9)
                t90 = cross(t, gp, g, k, 0.9);
        }
        if (fabs(g - 1.0) > 0.02)
            last_out = k;
    }
    out->overshoot_pct = 100.0 * fmax(0.0, gmax - 1.0);
    out->undershoot_pct = 100.0 * fmax(0.0, -gmin);
    out->rise_time = t90 - t10;
    if (last_out < 0) {
        out->settling_time = t[0];
    } else if (last_out + 1 < n) {
        const double g0 = y[(size_t)last_out * stride] / yf, g1 = y[(size_t)(last_out + 1) * stride] / yf;
        out->settling_time = cross(t, g0, g1, last_out + 1, g0 > 1.0 ? 1.02 : 0.98);
    }
    return TRIKE_OK;
}
