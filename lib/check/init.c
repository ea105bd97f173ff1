/* trike check --init: a new baseline of a model's modes and critical speeds (trike/check.h). */
#include <complex.h>
#include <stdlib.h>
#include <string.h>
#include "io/baseline.h"
#include "trike/check.h"
#include "trike/sweep.h"

int trike_check_init(const trike_model *model, const char *model_ref, const double *speeds, int ns, FILE *fp)
{
    return trike_check_init_set(model, model_ref, NULL, 0, speeds, ns, fp, NULL);
}

/* every mode at the speeds, each with its label and shape */
static int init_modes(const trike_model *model, const double *speeds, int ns, trike_baseline *b, trike_diag *diag)
{
    const int n = trike_model_nstates(model);
    trike_model_modes *mm = NULL;
    double complex *shape = calloc((size_t)trike_model_ncoords(model) + 1, sizeof *shape);
    b->m = calloc((size_t)n * (size_t)(ns > 0 ? ns : 0) + 1, sizeof *b->m);
    int rc = shape && b->m ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_model_modes_alloc(model, &mm);
    for (int i = 0; rc == TRIKE_OK && i < ns; i++) {
        trike_modes_report rep;
        rc = trike_model_modes_at(mm, speeds[i], &rep, diag);
        for (int k = 0; rc == TRIKE_OK && k < rep.modes->count; k++) {
            const trike_mode *md = &rep.modes->mode[k];
            trike_bl_mode *m = &b->m[b->nm++];
            m->speed = speeds[i];
            snprintf(m->label, sizeof m->label, "%s", rep.mode_labels[k]);
            m->f = md->wn_hz;
            m->z = md->zeta;
            trike_model_mode_shape(model, md, shape);
            trike_baseline_shape(shape, trike_model_coords(model), &m->shape);
        }
    }
    free(shape);
    trike_model_modes_free(mm);
    return rc;
}

/* the critical speeds of a 40-point sweep from the first speed to the last */
static int init_crits(const trike_model *model, const double *speeds, int ns, trike_baseline *b, trike_diag *diag)
{
    if (ns < 2)
        return TRIKE_OK;
    b->has_sweep = 1;
    b->from = speeds[0];
    b->to = speeds[ns - 1];
    b->points = 40;
    double u[40];
    for (int k = 0; k < 40; k++)
        u[k] = b->from + (b->to - b->from) * k / 39.0;
    trike_sweep sw = {0};
    int rc = trike_sweep_run(model, u, 40, NULL, &sw, diag);
    b->c = rc == TRIKE_OK ? calloc((size_t)sw.ncrit + 1, sizeof *b->c) : NULL;
    if (rc == TRIKE_OK && !b->c)
        rc = TRIKE_ENOMEM;
    for (int k = 0; rc == TRIKE_OK && k < sw.ncrit; k++) {
        trike_bl_crit *c = &b->c[b->nc++];
        snprintf(c->label, sizeof c->label, "%s", sw.crit[k].label);
        snprintf(c->kind, sizeof c->kind, "%s", trike_critical_kind_name(sw.crit[k].kind));
        c->speed = sw.crit[k].speed;
    }
    trike_sweep_free(&sw);
    return rc;
}

int trike_check_init_set(const trike_model *model, const char *model_ref, const trike_override *ov, size_t nov,
                         const double *speeds, int ns, FILE *fp, trike_diag *diag)
{
    trike_baseline b;
    memset(&b, 0, sizeof b);
    snprintf(b.model_ref, sizeof b.model_ref, "%s", model_ref);
    b.report_new = 1;
    for (int q = 0; q < TRIKE_BL_NQ; q++)
        b.def[q] = trike_bl_qdefault[q];
    int rc = TRIKE_OK;
    /* the model was read with these overrides: the baseline is of that model */
    for (size_t i = 0; rc == TRIKE_OK && i < nov; i++)
        rc = trike_baseline_add_set(&b, ov[i].key, ov[i].value);
    if (rc == TRIKE_OK) rc = init_modes(model, speeds, ns, &b, diag);
    if (rc == TRIKE_OK) rc = init_crits(model, speeds, ns, &b, diag);
    if (rc == TRIKE_OK) rc = trike_baseline_write(&b, fp);
    trike_baseline_free(&b);
    return rc;
}
