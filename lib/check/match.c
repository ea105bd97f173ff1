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
    double aa = 0.0, bb = 0.0;
    double complex ab = 0.0;
    for (int i = 0; i < a->n; i++) {
        aa += a->mag[i] * a->mag[i];
        for (int k = 0; k < b->n; k++)
            if (!strcmp(a->coord[i], b->coord[k]))
                ab += conj(coef(a, i)) * coef(b, k);
    }
    for (int k = 0; k < b->n; k++)
        bb += b->mag[k] * b->mag[k];
    if (!(aa > 0.0 && bb > 0.0))
        return -1.0;
    return fmin(1.0, creal(ab * conj(ab)) / (aa * bb));
}

/* the eigenvalue (Im >= 0) of natural frequency f Hz and damping ratio z: complex for
   |z| < 1, real otherwise (z = 1 stable, -1 unstable, as trike_modal gives them) */
static double complex eigenvalue_of(double f, double z)
{
    const double w = 2.0 * M_PI * f;
    if (fabs(z) < 1.0)
        return w * (-z + I * sqrt(1.0 - z * z));
    return -copysign(w, z);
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
                const double complex lb = eigenvalue_of(b->f, b->z), lk = modes->mode[k].eigenvalue;
                const double scale = fmax(cabs(lb), cabs(lk));
                const double d = scale > 0.0 ? cabs(lk - lb) / scale : 0.0;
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
