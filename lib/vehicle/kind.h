/* Private to the library: what the vehicle builders keep with a model (its kind data,
 * model/build.h) and the builders themselves, for the file readers of lib/io/. */
#ifndef TRIKE_VEHICLE_KIND_H
#define TRIKE_VEHICLE_KIND_H

#include "model/build.h"
#include "trike/vehicle.h"

enum { TRIKE_VEHICLE_MAX_LABELLED = 64, TRIKE_VEHICLE_MAX_VEL = 16 };

/* what a mechanical velocity moves, for labels from kinetic energy (theory.md 8.4) */
enum trike_energy_group {
    TRIKE_EG_YAW,   /* lateral velocity and yaw rate: yaw/sideslip */
    TRIKE_EG_ROLL,  /* roll */
    TRIKE_EG_STEER, /* fork and handlebar about the steering axis */
    TRIKE_EG_BEND,  /* the front assembly's lateral bending */
    TRIKE_EG_BOUNCE,
    TRIKE_EG_PITCH,
    TRIKE_EG_HOP, /* + the wheel's index */
    TRIKE_EG_COUNT = TRIKE_EG_HOP + 3
};

typedef struct trike_vehicle_data {
    /* the typed parameters the model was built from, and derived geometry */
    trike_three_wheeler tw;
    trike_tw_geometry twg;
    trike_quarter_car qc;
    /* three_wheeler: the parameters whose mode labels this model inherits (labels.c): the
       file without its --set overrides, or a C caller's reference */
    int has_ref;
    trike_three_wheeler tw_ref;
    /* mode labelling by weighted shapes (theory.md 8.4): weight of each state's amplitude (0:
     * not a coordinate), and 1 where the state is a rate whose angle is amplitude / |lambda|
     * (yaw rate); has_label_weights 0: a model too large for them, named generically */
    int has_label_weights;
    double label_weight[TRIKE_VEHICLE_MAX_LABELLED];
    int label_by_angle[TRIKE_VEHICLE_MAX_LABELLED];
    int label_steer, label_handlebar; /* the fork's and handlebar's angle states, or -1 */
    /* label_by_angle 2 (lateral velocity): amplitude / max(label_uref, |lambda| label_len),
       the sideslip angle of a slow mode, the lateral displacement over label_len of a fast one */
    double label_uref, label_len;
    /* the mechanical velocities (states), the coordinate each is the rate of (itself for v
       and r), its energy group, and the constant mass matrix among them (row-major): a mode's
       kinetic-energy share of velocity k is Re(conj(w_k) (M w)_k) / (w^H M w) */
    int nvel;
    int vel_state[TRIKE_VEHICLE_MAX_VEL], vel_coord[TRIKE_VEHICLE_MAX_VEL], vel_group[TRIKE_VEHICLE_MAX_VEL];
    double vel_mass[TRIKE_VEHICLE_MAX_VEL * TRIKE_VEHICLE_MAX_VEL];
} trike_vehicle_data;

/* The naming of a vehicle's modes (lib/vehicle/labels.c): from its weighted shapes where
 * vd has label weights, inherited from its reference when it has one. */
const trike_model_ops *trike_vehicle_ops(const trike_vehicle_data *vd);

/* The vehicle data of a model of a vehicle kind, NULL for the generic kinds. */
const trike_vehicle_data *trike_vehicle_data_of(const trike_model *md);

/* Builders: validate the typed parameters and fill md (from trike_model_new) with its
 * state-space matrices (constant or speed-dependent terms), names, labels and kind data. On
 * TRIKE_EMODEL diag->message says why and trike_model_err_key(md) names the parameter. */
int trike_vehicle_build_quarter_car(const trike_quarter_car *p, trike_model *md, trike_diag *diag);
int trike_vehicle_build_three_wheeler(const trike_three_wheeler *p, trike_model *md, trike_diag *diag);

/* How a vehicle's parameters are set on its built model (lib/vehicle/params.c). */
const trike_model_param_ops *trike_vehicle_param_ops(void);

/* The parameters whose mode labels a three_wheeler model inherits (no-op for other kinds). */
void trike_vehicle_set_reference(trike_model *md, const trike_three_wheeler *ref);

#endif
