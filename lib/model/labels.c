/* Mode names of a model (trike/model.h): the kind's own naming where its builder gave one
 * (model/build.h, trike_model_ops: the vehicle kinds, lib/vehicle/labels.c), else the generic
 * one, the name of the mode's dominant coordinate. */
#include <complex.h>
#include <stdio.h>
#include "model/model_impl.h"

void trike_mode_label(const trike_mode *mode, const trike_names *labels, char *buf, size_t size)
{
    /* a shape over [q; q'] (second-order models) names the coordinate of a rate entry */
    if (mode->ndominant > 0 && labels && labels->count > 0)
        snprintf(buf, size, "%s", labels->name[mode->dominant[0] % labels->count]);
    else
        snprintf(buf, size, "-");
}

void trike_model_mode_label(const trike_model *md, const trike_mode *mode, char *buf, size_t size)
{
    if (md->ops && md->ops->mode_label && mode->shape)
        md->ops->mode_label(md, mode, buf, size);
    else
        trike_mode_label(mode, &md->labels, buf, size);
}

void trike_model_mode_shape(const trike_model *md, const trike_mode *mode, double complex *out)
{
    const int n = md->nq;
    double big = 0.0;
    int k = 0;
    for (int i = 0; i < n; i++) {
        const double a = !mode->shape                      ? 0.0
                         : md->ops && md->ops->amplitude ? md->ops->amplitude(md, mode, i)
                                                          : cabs(mode->shape[i]);
        out[i] = mode->shape && a > 0.0 ? mode->shape[i] * (a / cabs(mode->shape[i])) : 0.0;
        if (a > big) {
            big = a;
            k = i;
        }
    }
    /* the largest 1, the others relative to it in magnitude and phase */
    const double complex piv = big > 0.0 ? out[k] : 1.0;
    for (int i = 0; i < n; i++)
        out[i] = i == k && big > 0.0 ? 1.0 : out[i] / piv;
}

int trike_model_mode_dominant(const trike_model *md, const trike_mode *mode, int *idx, double *amp,
                              int max)
{
    if (!mode->shape)
        return 0;
    if (md->ops && md->ops->mode_dominant)
        return md->ops->mode_dominant(md, mode, idx, amp, max);
    int k = 0;
    for (; k < mode->ndominant && k < max; k++) {
        idx[k] = mode->dominant[k];
        amp[k] = cabs(mode->shape[idx[k]]);
    }
    return k;
}

int trike_model_label_modes(const trike_model *md, double u, const trike_modes *modes, trike_label *labels)
{
    if (md->ops && md->ops->label_modes)
        return md->ops->label_modes(md, u, modes, labels);
    for (int k = 0; k < modes->count; k++)
        trike_model_mode_label(md, &modes->mode[k], labels[k], sizeof labels[k]);
    return TRIKE_OK;
}

void trike_model_modes_dominance(const trike_model *md, const trike_modes *modes, trike_mode_dominance *out)
{
    for (int k = 0; k < modes->count; k++)
        out[k].count = trike_model_mode_dominant(md, &modes->mode[k], out[k].idx, out[k].amp, TRIKE_MODE_MAX_DOMINANT);
}
