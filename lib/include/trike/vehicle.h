/* trike/vehicle.h - vehicle models from typed physical parameters (docs/theory.md 7 and 8).
 *
 * A vehicle is described by a parameter struct and turned into a trike_model by its
 * constructor, with no YAML involved; the model files' kinds quarter_car and three_wheeler are
 * read into exactly these structs (docs/file-format.md) and built by the same constructors, so
 * a file and a struct with the same numbers give the same model bit for bit.
 *
 * Units are SI throughout: m, kg, kg m^2, N/m, N s/m, N/rad, N m/rad, N m s/rad, rad, s.
 * Axes (ISO 8855): x forward, y left, z up, the origin at the vehicle's CG; roll phi positive
 * right side down; a wheel's inclination gamma positive when its top leans to +y.
 */
#ifndef TRIKE_VEHICLE_H
#define TRIKE_VEHICLE_H

#include "trike/modal.h"
#include "trike/model.h"

struct trike_loop;

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* ---- quarter car (theory.md 7) ------------------------------------------------------------ */

typedef struct trike_quarter_car {
    char name[128];
    double speed;            /* nominal speed, m/s; < 0: none */
    double sprung_mass;      /* kg, > 0 */
    double unsprung_mass;    /* kg, > 0 */
    double spring_stiffness; /* N/m, > 0 */
    double damping;          /* N s/m, >= 0 */
    double tyre_stiffness;   /* N/m, > 0 */
    double tyre_damping;     /* N s/m, >= 0 */
} trike_quarter_car;

/* ---- three-wheeler (theory.md 8) ---------------------------------------------------------- */

#define TRIKE_TW_WHEELS 3

typedef struct trike_tw_suspension {
    double stiffness;      /* N/m, > 0 */
    double damping;        /* N s/m, >= 0 */
    double unsprung_mass;  /* kg, > 0 */
    double tyre_stiffness; /* N/m, > 0 */
} trike_tw_suspension;

typedef struct trike_tw_wheel {
    char name[32];              /* used as written in state, input and output names */
    double x, y;                /* contact point, m ahead of / left of the CG */
    double cornering_stiffness; /* N/rad, > 0 */
    double camber_stiffness;    /* N/rad, >= 0 */
    double roll_camber;         /* rad of inclination per rad of body roll: -1 for a wheel that
                                   leans with the body (a fork on the body), 0 for a rigid axle */
    double radius;              /* m, >= 0: wheel centre height (the unsprung mass's CG) */
    int steered, cambered;      /* 0 or 1 */
    int has_suspension;         /* all wheels or none */
    trike_tw_suspension suspension;
} trike_tw_wheel;

/* Lateral bending of the front assembly (theory.md 8.7): the wheel body turns by beta about the
 * axis mu = (cos eps, 0, sin eps), fixed in the fork, perpendicular to the steering axis in the
 * plane of symmetry, through the point of the steering axis axis_height above the ground; the
 * bending acts before the steer. Needs a single steered wheel. present = 0: a rigid fork. */
typedef struct trike_tw_bending {
    int present;
    double stiffness;         /* N m/rad, > 0 */
    double damping;           /* N m s/rad, >= 0 */
    double axis_height;       /* m, > 0: where the bending axis meets the steering axis */
    double mass;              /* kg, >= 0; < 0: the front wheel's unsprung mass (the default) */
    double diametral_inertia; /* kg m^2, >= 0; < 0: half the wheel's spin inertia (the default) */
} trike_tw_bending;

/* The steering assembly of the steered wheel (theory.md 8.2). present = 0: the steered wheels'
 * angles are kinematic inputs. The steered wheel is a body of its own on the assembly: its
 * mass (its suspension's unsprung mass, or bending.mass) at the wheel centre, the perpendicular
 * distance d_W = |t cos(eps) - R sin(eps)| from the steering axis (R the wheel's radius), and its
 * diametral inertia (bending.diametral_inertia, default half the spin inertia). */
typedef struct trike_tw_steering {
    int present;
    double inertia;            /* kg m^2, > 0: the whole assembly about the steering axis, the
                                  wheel's diametral inertia + m_w d_W^2 included */
    double damping;            /* N m s/rad, >= 0: steering damper / bearing, to the body */
    double caster;             /* rad, [0, 1.2): the axis's tilt back from vertical */
    double trail;              /* m: ground trail, contact point behind the axis's ground point */
    double pneumatic_trail;    /* m, >= 0: the side force acts this far behind the contact */
    double relaxation_length;  /* m, >= 0: 0 = no lag of the side force */
    double column_stiffness;   /* N m/rad, >= 0: 0 = rigid column */
    double handlebar_inertia;  /* kg m^2, >= 0 (> 0 with a column stiffness) */
    double rider_stiffness;    /* N m/rad, >= 0: the grip, handlebar to body */
    double rider_damping;      /* N m s/rad, >= 0 */
    double wheel_spin_inertia; /* kg m^2, >= 0: the steered wheel about its axle */
    double wheel_radius;       /* m, > 0 where the spin inertia is > 0; 0: the wheel's radius */
    trike_tw_bending bending;
} trike_tw_steering;

/* Camber feedback: tau gamma_c' + gamma_c = k_ay a_y + k_phi phi + k_r r on the wheels with
 * cambered = 1 (theory.md 8.4). */
typedef struct trike_tw_camber_control {
    int present;
    double gain_lateral_acc; /* rad per m/s^2 */
    double gain_roll;        /* rad/rad */
    double gain_yaw_rate;    /* rad per rad/s */
    double time_constant;    /* s, > 0 */
} trike_tw_camber_control;

typedef struct trike_three_wheeler {
    char name[128];
    double speed;          /* nominal speed, m/s; < 0: none */
    double mass;           /* kg, whole vehicle */
    double sprung_mass;    /* kg; <= 0: mass less the unsprung masses */
    double yaw_inertia;    /* kg m^2, whole vehicle about the CG */
    double roll_inertia;   /* kg m^2, sprung mass about its own CG */
    double pitch_inertia;  /* kg m^2, sprung mass (needed with suspensions) */
    double cg_height;      /* m, whole vehicle's CG above the ground */
    double roll_arm;       /* m, sprung CG above the roll axis (< the sprung CG's height) */
    double roll_stiffness; /* N m/rad, besides the suspensions (required without them) */
    double roll_damping;   /* N m s/rad, besides the dampers */
    trike_tw_wheel wheel[TRIKE_TW_WHEELS];
    trike_tw_steering steering;
    trike_tw_camber_control camber_control;
} trike_three_wheeler;

/* Derived geometry of a three-wheeler, from its wheel positions (the CG at the origin). */
typedef struct trike_tw_geometry {
    int single;            /* index of the single wheel; the other two share an axle */
    double wheelbase;      /* m, single wheel to the pair's axle */
    double track;          /* m, of the pair */
    double cg_to_single;   /* m, horizontal CG distance from the single wheel's axle (l_s) */
    double static_load[TRIKE_TW_WHEELS]; /* N, from sum F = m g, sum x F = 0, sum y F = 0 */
    double sprung_mass;       /* kg: as given, or mass less the unsprung masses */
    double sprung_cg_height;  /* m: (m h - sum m_u,i radius_i) / m_s */
    double roll_axis_height;  /* m: sprung_cg_height - roll_arm */
    double sprung_cg_x;       /* m: -sum m_u,i x_i / m_s, the sprung CG ahead of the vehicle's */
} trike_tw_geometry;

/* Fills p with no wheels, no steering, no camber control, zeros, speed -1 (none). */
void trike_three_wheeler_init(trike_three_wheeler *p);
void trike_quarter_car_init(trike_quarter_car *p);

/* Builds the model of the parameters (validated: a negative mass, a CG outside the wheels'
 * triangle, a singular mass matrix, ... give TRIKE_EMODEL with diag->message naming the
 * parameter, e.g. "wheels.front.cornering_stiffness must be > 0 (N/rad), got -1"). *out is
 * NULL on error. TRIKE_OK, TRIKE_EMODEL, TRIKE_ENOMEM. Plausibility warnings (a trail above
 * 0.5 m: a unit slip?) are kept with the model (trike_model_warning). */
int trike_model_from_three_wheeler(const trike_three_wheeler *p, trike_model **out,
                                   trike_diag *diag);
int trike_model_from_quarter_car(const trike_quarter_car *p, trike_model **out,
                                 trike_diag *diag);
/* As trike_model_from_three_wheeler, for a variant of the vehicle reference (a parameter
 * study): its modes inherit the labels of the reference's (trike_model_label_modes). */
int trike_model_from_three_wheeler_ref(const trike_three_wheeler *p, const trike_three_wheeler *reference,
                                       trike_model **out, trike_diag *diag);

/* The parameters a three_wheeler model was built from, and its derived geometry; NULL for
 * other kinds. Valid while the model lives. */
const trike_three_wheeler *trike_model_three_wheeler(const trike_model *model);
const trike_tw_geometry *trike_model_tw_geometry(const trike_model *model);
const trike_quarter_car *trike_model_quarter_car(const trike_model *model);

/* The SI unit of a channel or state of a vehicle model ("rad/s" for yaw_rate, "N" for
 * tyre_force_front, "N m" for T_steer, ...); "" for generic models and unknown names. */
const char *trike_model_unit(const trike_model *model, const char *name);
/* The unit of a parameter key of a vehicle model ("m" for steering.trail, "N s/m" for
 * wheels.front.suspension.damping), as docs/file-format.md gives it; "" for generic models,
 * matrix entries and unknown keys (lib/vehicle/units.c). */
const char *trike_param_unit(const trike_model *model, const char *key);

/* The three-wheeler's active camber loop (theory.md 8.4), broken at the actuator's command:
 * the loop's state is camber_actuator and its time constant camber_control.time_constant
 * (trike/loop.h, kind TRIKE_LOOP_STATE, named "camber_loop"). TRIKE_ENOTSUP with msg filled
 * when the model has no camber_control. */
int trike_loop_camber(const trike_model *model, struct trike_loop *lp, char *msg, size_t msgsize);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
