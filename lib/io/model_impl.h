/* Private: the model record shared by the reader (io/model.c) and the vehicle builders
 * (lib/vehicle/), which compile a vehicle description into state-space matrices. */
#ifndef TRIKE_IO_MODEL_IMPL_H
#define TRIKE_IO_MODEL_IMPL_H

#include "io/yaml.h"
#include "trike/model.h"
#include "trike/vehicle.h"

enum { MAXMAT = 5 };
enum { SS_A, SS_B, SS_C, SS_D, SS_E };
enum { SO_M, SO_C, SO_K, SO_F };

struct trike_model {
    trike_kind kind;
    char name[128];
    char source[256];
    unsigned long long hash; /* trike_model_hash */
    double speed;
    int has_speed;
    int n, m, p, nq, nw;
    int nmat;
    const char *matname[MAXMAT];
    trike_spmat mat[MAXMAT];
    int present[MAXMAT]; /* given in the file */
    int identity[MAXMAT]; /* defaulted to the identity (else zero) */
    int line[MAXMAT], col[MAXMAT];
    trike_names states, inputs, outputs, coords;
    trike_names labels;  /* mode label per coordinate (generic models: the coordinate names) */
    int nparams;                    /* vehicle kinds: the physical parameters, for info */
    const char *param_name[32];     /* static strings: "sprung_mass [kg]" */
    double params[32];
    /* vehicle kinds: mode labelling by weighted shapes (theory.md 8.4): weight of each
     * state's amplitude (0: not a coordinate), and 1 where the state is a rate whose angle is
     * amplitude / |lambda| (yaw rate) */
    int has_label_weights;
    double label_weight[64];
    int label_by_angle[64];
    int label_steer, label_handlebar; /* the fork's and handlebar's angle states, or -1 */
    /* label_by_angle 2 (lateral velocity): amplitude / max(label_uref, |lambda| label_len),
       the sideslip angle of a slow mode, the lateral displacement over label_len of a fast one */
    double label_uref, label_len;
    /* vehicle kinds: the typed parameters the model was built from, and derived geometry */
    trike_three_wheeler tw;
    trike_tw_geometry twg;
    trike_quarter_car qc;
    /* three_wheeler: the parameters whose mode labels this model inherits (lib/vehicle/labels.c):
       the file without its --set overrides, or a C caller's reference */
    int has_ref;
    trike_three_wheeler tw_ref;
    /* the parameter a builder's error or warning is about ("wheels.front.x"; "" the whole
       model), so that a file reader can point at its place */
    char err_key[96];
    int nwarn;
    char warn_key[TRIKE_MODEL_MAX_WARNINGS][96];
    trike_diag warn[TRIKE_MODEL_MAX_WARNINGS];
};


/* Vehicle builders (lib/vehicle/): validate the typed parameters and fill md's state-space
 * matrices (constant or speed-dependent terms), names and labels. On TRIKE_EMODEL
 * diag->message says why and md->err_key names the parameter. */
int trike_vehicle_build_quarter_car(const trike_quarter_car *p, trike_model *md, trike_diag *diag);
int trike_vehicle_build_three_wheeler(const trike_three_wheeler *p, trike_model *md, trike_diag *diag);

/* File readers of the vehicle kinds (lib/io/vehicle_yaml.c): the keys of y->root into the
 * typed parameters, then the builder; errors and warnings located at the key's node. */
int trike_vehicle_read_quarter_car(trike_yaml *y, trike_model *md);
int trike_vehicle_read_three_wheeler(trike_yaml *y, trike_model *md);

/* A new model from typed parameters (exactly one of tw, qc), with the post-processing that
 * a file's model gets. */
int trike_model_build(trike_model **out, trike_diag *diag, const trike_three_wheeler *tw,
                      const trike_quarter_car *qc, const trike_three_wheeler *ref);

/* The three_wheeler parameters of a document, read but not built (TRIKE_EMODEL etc. as the
 * reader). */
int trike_vehicle_read_three_wheeler_params(trike_yaml *y, trike_three_wheeler *p);

#endif
