/* Private: the model record shared by the reader (io/model.c) and the vehicle builders
 * (lib/vehicle/), which compile a vehicle description into state-space matrices. */
#ifndef TRIKE_IO_MODEL_IMPL_H
#define TRIKE_IO_MODEL_IMPL_H

#include "io/yaml.h"
#include "trike/model.h"

enum { MAXMAT = 5 };
enum { SS_A, SS_B, SS_C, SS_D, SS_E };
enum { SO_M, SO_C, SO_K, SO_F };

struct trike_model {
    trike_kind kind;
    char name[128];
    char source[256];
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
    /* three_wheeler: the wheels' names and their distance behind the front-most wheel (m) */
    int nwheels;
    char wheel_name[8][32];
    double wheel_behind[8];
};


/* Vehicle builders: read the kind's keys from y->root and fill md's state-space matrices
 * (slots SS_A..SS_D as constant or speed-dependent terms), names and labels. */
int trike_vehicle_read_quarter_car(trike_yaml *y, trike_model *md);
int trike_vehicle_read_three_wheeler(trike_yaml *y, trike_model *md);
/* Wheelbase, track of the two-wheel axle and the CG's distance from the single wheel's axle
 * (the CG at the origin) of three wheel positions. */
void trike_three_wheeler_geometry(double x0, double y0, double x1, double y1, double x2, double y2,
                                  double *wheelbase, double *track, double *single_to_cg);

#endif
