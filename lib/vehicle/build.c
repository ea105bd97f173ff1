/* Models from typed vehicle parameters (trike/vehicle.h): the builder of the kind into a new
 * model, with what every model gets after it (model/build.h), and the vehicle data a model
 * keeps. */
#include <stdio.h>
#include <string.h>
#include "vehicle/kind.h"

static int build(trike_model **out, trike_diag *diag, const trike_three_wheeler *tw, const trike_quarter_car *qc,
                 const trike_three_wheeler *ref)
{
    *out = NULL;
    if (diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->file, sizeof diag->file, "%s", "<parameters>");
    }
    trike_model *md = trike_model_new(tw ? TRIKE_KIND_THREE_WHEELER : TRIKE_KIND_QUARTER_CAR, "<parameters>");
    if (!md)
        return TRIKE_ENOMEM;
    int rc = tw ? trike_vehicle_build_three_wheeler(tw, md, diag) : trike_vehicle_build_quarter_car(qc, md, diag);
    if (rc == TRIKE_OK)
        rc = trike_model_finish(md);
    double u;
    if (rc == TRIKE_OK && trike_model_needs_speed(md) && trike_model_speed(md, &u) && u == 0.0) {
        rc = TRIKE_EMODEL;
        if (diag)
            snprintf(diag->message, sizeof diag->message, "%s",
                     "speed must be > 0: the model has negative powers of speed");
    }
    if (rc != TRIKE_OK) {
        trike_model_free(md);
        return rc;
    }
    const trike_diag *w;
    for (int i = 0; trike_model_warning(md, i, &w); i++)
        snprintf(trike_model_warning_mut(md, i)->file, sizeof w->file, "%s", "<parameters>");
    if (tw && ref)
        trike_vehicle_set_reference(md, ref);
    *out = md;
    return TRIKE_OK;
}

int trike_model_from_three_wheeler(const trike_three_wheeler *p, trike_model **out, trike_diag *diag)
{
    return build(out, diag, p, NULL, NULL);
}

int trike_model_from_three_wheeler_ref(const trike_three_wheeler *p, const trike_three_wheeler *reference,
                                       trike_model **out, trike_diag *diag)
{
    return build(out, diag, p, NULL, reference);
}

int trike_model_from_quarter_car(const trike_quarter_car *p, trike_model **out, trike_diag *diag)
{
    return build(out, diag, NULL, p, NULL);
}

const trike_vehicle_data *trike_vehicle_data_of(const trike_model *md)
{
    const trike_kind k = trike_model_kind(md);
    return k == TRIKE_KIND_THREE_WHEELER || k == TRIKE_KIND_QUARTER_CAR ? trike_model_kind_data(md) : NULL;
}

void trike_vehicle_set_reference(trike_model *md, const trike_three_wheeler *ref)
{
    trike_vehicle_data *vd = trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER ? trike_model_kind_data(md) : NULL;
    if (!vd)
        return;
    vd->tw_ref = *ref;
    vd->has_ref = 1;
}
