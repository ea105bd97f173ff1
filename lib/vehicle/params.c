/* A vehicle's parameters on its built model (model/build.h: trike_model_param_ops): a --set
 * key of the kind's file format (docs/file-format.md) names a field of its typed parameters
 * (trike/vehicle.h); setting it copies the parameters, changes the field and builds again,
 * with the labels inherited from the model's reference (its file without overrides). The
 * result equals the file read with `--set KEY=VALUE`: the builder gets the same numbers.
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vehicle/kind.h"

typedef struct {
    const char *name;
    size_t off;
} field;

#define F(type, member) {#member, offsetof(type, member)}
static const field qc_fields[] = {F(trike_quarter_car, speed),          F(trike_quarter_car, sprung_mass),
                                  F(trike_quarter_car, unsprung_mass),  F(trike_quarter_car, spring_stiffness),
                                  F(trike_quarter_car, damping),        F(trike_quarter_car, tyre_stiffness),
                                  F(trike_quarter_car, tyre_damping),   {NULL, 0}};
static const field tw_fields[] = {F(trike_three_wheeler, speed),         F(trike_three_wheeler, mass),
                                  F(trike_three_wheeler, sprung_mass),   F(trike_three_wheeler, yaw_inertia),
                                  F(trike_three_wheeler, roll_inertia),  F(trike_three_wheeler, pitch_inertia),
                                  F(trike_three_wheeler, cg_height),     F(trike_three_wheeler, roll_arm),
                                  F(trike_three_wheeler, roll_stiffness), F(trike_three_wheeler, roll_damping),
                                  {NULL, 0}};
static const field steer_fields[] = {
    F(trike_tw_steering, inertia),           F(trike_tw_steering, damping),
    F(trike_tw_steering, caster),            F(trike_tw_steering, trail),
    F(trike_tw_steering, pneumatic_trail),   F(trike_tw_steering, relaxation_length),
    F(trike_tw_steering, column_stiffness),  F(trike_tw_steering, handlebar_inertia),
    F(trike_tw_steering, rider_stiffness),   F(trike_tw_steering, rider_damping),
    F(trike_tw_steering, wheel_spin_inertia), F(trike_tw_steering, wheel_radius), {NULL, 0}};
static const field bend_fields[] = {F(trike_tw_bending, stiffness),   F(trike_tw_bending, damping),
                                    F(trike_tw_bending, axis_height), F(trike_tw_bending, mass),
                                    F(trike_tw_bending, diametral_inertia), {NULL, 0}};
static const field cc_fields[] = {F(trike_tw_camber_control, gain_lateral_acc), F(trike_tw_camber_control, gain_roll),
                                  F(trike_tw_camber_control, gain_yaw_rate), F(trike_tw_camber_control, time_constant),
                                  {NULL, 0}};
static const field wheel_fields[] = {F(trike_tw_wheel, x),      F(trike_tw_wheel, y),
                                     F(trike_tw_wheel, cornering_stiffness), F(trike_tw_wheel, camber_stiffness),
                                     F(trike_tw_wheel, roll_camber), F(trike_tw_wheel, radius), {NULL, 0}};
static const field susp_fields[] = {F(trike_tw_suspension, stiffness), F(trike_tw_suspension, damping),
                                    F(trike_tw_suspension, unsprung_mass), F(trike_tw_suspension, tyre_stiffness),
                                    {NULL, 0}};
#undef F

static double *in(void *base, const field *f, const char *name)
{
    for (; f->name; f++)
        if (!strcmp(f->name, name))
            return (double *)((char *)base + f->off);
    return NULL;
}

static int fail(trike_diag *diag, const char *why, const char *key)
{
    if (diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->message, sizeof diag->message, "parameter '%.100s': %s", key, why);
    }
    return TRIKE_EMODEL;
}

/* the field of a three_wheeler's parameters key names, or NULL with diag saying why */
static double *tw_field(trike_three_wheeler *p, const char *key, trike_diag *diag)
{
    char buf[128], *part[4];
    const int np = trike_key_split(key, buf, sizeof buf, part, 4);
    double *f = NULL;
    const char *why = "the model has no such key";
    if (np == 1) {
        f = in(p, tw_fields, part[0]);
    } else if (np == 2 && !strcmp(part[0], "steering")) {
        f = p->steering.present ? in(&p->steering, steer_fields, part[1]) : NULL;
        if (!p->steering.present) why = "the model has no steering section";
    } else if (np == 3 && !strcmp(part[0], "steering") && !strcmp(part[1], "bending")) {
        f = p->steering.bending.present ? in(&p->steering.bending, bend_fields, part[2]) : NULL;
        if (!p->steering.bending.present) why = "the model has no steering.bending section";
    } else if (np == 2 && !strcmp(part[0], "camber_control")) {
        f = p->camber_control.present ? in(&p->camber_control, cc_fields, part[1]) : NULL;
        if (!p->camber_control.present) why = "the model has no camber_control section";
    } else if ((np == 3 || np == 4) && !strcmp(part[0], "wheels")) {
        /* a wheel by its name or its 1-based place in the list */
        trike_tw_wheel *w = NULL;
        for (int i = 0; i < TRIKE_TW_WHEELS; i++) {
            char idx[16];
            snprintf(idx, sizeof idx, "%d", i + 1);
            if (!strcmp(part[1], p->wheel[i].name) || !strcmp(part[1], idx))
                w = &p->wheel[i];
        }
        if (w && np == 3)
            f = in(w, wheel_fields, part[2]);
        else if (w && !strcmp(part[2], "suspension")) {
            f = w->has_suspension ? in(&w->suspension, susp_fields, part[3]) : NULL;
            if (!w->has_suspension) why = "the wheel has no suspension";
        }
    }
    if (!f)
        fail(diag, why, key);
    return f;
}

static double *qc_field(trike_quarter_car *p, const char *key, trike_diag *diag)
{
    double *f = in(p, qc_fields, key);
    if (!f)
        fail(diag, "the model has no such key", key);
    return f;
}

static int get(const trike_model *md, const char *key, double *value, trike_diag *diag)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    trike_three_wheeler tw = vd->tw;
    trike_quarter_car qc = vd->qc;
    const double *f = trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER ? tw_field(&tw, key, diag)
                                                                       : qc_field(&qc, key, diag);
    if (!f)
        return TRIKE_EMODEL;
    if (!strcmp(key, "speed") && *f < 0.0)
        return fail(diag, "the model gives no speed", key);
    *value = *f;
    return TRIKE_OK;
}

static int with(const trike_model *md, const char *key, double value, trike_model **out, trike_diag *diag)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    const int three = trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER;
    trike_three_wheeler tw = vd->tw;
    trike_quarter_car qc = vd->qc;
    double *f = three ? tw_field(&tw, key, diag) : qc_field(&qc, key, diag);
    if (!f)
        return TRIKE_EMODEL;
    /* the file reader's own checks of the values whose negative the typed API reads as "none"
       or "the default" (lib/io/vehicle_yaml.c) */
    const char *last = strrchr(key, '.');
    last = last ? last + 1 : key;
    if (!strcmp(key, "speed") && !(value >= 0.0 && value <= 1e6))
        return fail(diag, "speed must be from 0 to 1e6 m/s", key);
    if (three && !strcmp(key, "sprung_mass") && !(value > 0.0))
        return fail(diag, "sprung_mass must be in (0, mass]", key);
    if (three && !strncmp(key, "steering.bending.", 17) && (!strcmp(last, "mass") || !strcmp(last, "diametral_inertia")) &&
        !(value >= 0.0))
        return fail(diag, "must be >= 0", key);
    *f = value;
    return three ? trike_model_from_three_wheeler_ref(&tw, vd->has_ref ? &vd->tw_ref : &vd->tw, out, diag)
                  : trike_model_from_quarter_car(&qc, out, diag);
}

static const trike_model_param_ops ops = {get, with};

const trike_model_param_ops *trike_vehicle_param_ops(void) { return &ops; }
