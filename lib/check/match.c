/* Matching baseline modes to computed ones by eigenvalue, shape and label (check/match.h). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check/match.h"
#include "linalg/assign.h"

static double complex coef(const trike_bl_shape *s, int k)
{
    const double ph = s->phase[k] * (M_PI / 180.0);
    return s->mag[k] * (cos(ph) + I * sin(ph));
}

double trike_check_mac(const trike_bl_shape *a, const trike_bl_shape *b)
{
    /* each shape over its largest magnitude, so that no product overflows */
    double sa = 0.0, sb = 0.0;
    for (int i = 0; i < a->n; i++)
        sa = fmax(sa, a->mag[i]);
    for (int k = 0; k < b->n; k++)
        sb = fmax(sb, b->mag[k]);
    if (!(sa > 0.0 && sb > 0.0 && isfinite(sa) && isfinite(sb)))
        return -1.0;
    double aa = 0.0, bb = 0.0;
    double complex ab = 0.0;
    for (int i = 0; i < a->n; i++) {
        aa += (a->mag[i] / sa) * (a->mag[i] / sa);
        for (int k = 0; k < b->n; k++)
            if (!strcmp(a->coord[i], b->coord[k]))
                ab += conj(coef(a, i) / sa) * (coef(b, k) / sb);
    }
    for (int k = 0; k < b->n; k++)
        bb += (b->mag[k] / sb) * (b->mag[k] / sb);
    const double mac = creal(ab * conj(ab)) / (aa * bb);
    return mac >= 0.0 ? fmin(1.0, mac) : -1.0; /* NaN: no shape */
}

/* the relative distance of lambda from the eigenvalue of frequency f Hz and damping ratio z
   (Im >= 0): complex for |z| < 1, real otherwise (z = 1 stable, -1 unstable, as trike_modal
   gives them); z = 0 is also a neutral real mode (trike_modal gives those 0), so there the
   nearer of i w and +-w counts */
static double distance(double f, double z, double complex lambda)
{
    const double w = 2.0 * M_PI * f;
    if (!isfinite(w) || !isfinite(z))
        return 2.0;
    double complex lb[3];
    int n = 0;
    if (fabs(z) < 1.0)
        lb[n++] = w * (-z + I * sqrt(1.0 - z * z));
    else
        lb[n++] = -copysign(w, z);
    if (z == 0.0) {
        lb[n++] = w;
        lb[n++] = -w;
    }
    double best = 2.0;
    for (int k = 0; k < n; k++) {
        const double scale = fmax(cabs(lb[k]), cabs(lambda));
        best = fmin(best, scale > 0.0 ? cabs(lambda - lb[k]) / scale : 0.0);
    }
    return best;
}

int trike_check_match(const trike_bl_mode *const *bm, int nb, const trike_modes *modes, const trike_label *labels,
                      const trike_bl_shape *shapes, int *pair)
{
    /* square: the baseline's modes and one "unmatched" column each, the computed modes and
       one "unmatched" row each; unmatched costs more than any allowed pair, a pair not
       allowed more than leaving both unmatched */
    const int nc = modes->count, n = nb + nc;
    if (nb == 0)
        return TRIKE_OK;
    const double unmatched = 10.0, barred = 1e6;
    double *cost = malloc((size_t)n * (size_t)n * sizeof *cost + 4 * ((size_t)n + 1) * sizeof(double));
    int *p = malloc((size_t)n * sizeof *p + 3 * ((size_t)n + 1) * sizeof(int));
    if (!cost || !p) {
        free(cost);
        free(p);
        return TRIKE_ENOMEM;
    }
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++) {
            double c;
            if (i < nb && k < nc) {
                const trike_bl_mode *b = bm[i];
                const int same_label = !strcmp(b->label, labels[k]);
                const double mac = trike_check_mac(&b->shape, &shapes[k]);
                const double d = distance(b->f, b->z, modes->mode[k].eigenvalue);
                const int allowed = same_label || mac >= TRIKE_CHECK_MAC_MIN;
                c = allowed ? d + (mac >= 0.0 ? 1.0 - mac : 0.0) + (same_label ? 0.0 : TRIKE_CHECK_RENAME_COST) : barred;
            } else {
                c = i < nb || k < nc ? unmatched : 0.0;
            }
            cost[(size_t)i * n + k] = c;
        }
    trike_assign(cost, n, p, cost + (size_t)n * n, p + n);
    for (int i = 0; i < nb; i++)
        pair[i] = p[i] < nc && cost[(size_t)i * n + p[i]] < barred ? p[i] : -1;
    free(cost);
    free(p);
    return TRIKE_OK;
}
