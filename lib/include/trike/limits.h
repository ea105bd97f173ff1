/* trike/limits.h - static limits and steady-state handling of a three_wheeler model
 * (theory.md section 9):
 *   skid:      a_y <= mu g (seed eq. 11), per surface (seed Table 1: dry 0.90, wet 0.60,
 *              snowy 0.20, icy 0.05) and any mu given;
 *   tip-over:  a_y,tip / g = T l_s / (2 L h)   (T track of the two-wheel axle, l_s horizontal
 *              CG distance from the single wheel's axle, L wheelbase, h CG height);
 *   which comes first, and at what speed on a radius R: u = sqrt(a_y R);
 *   understeer gradient of the lumped single-track model K = (m / L)(b / C_f - a / C_r),
 *   characteristic speed sqrt(L / K) (K > 0) or critical speed sqrt(-L / K) (K < 0);
 *   steady-state yaw-rate gain of every input (the DC gain of yaw_rate / input at u).
 */
#ifndef TRIKE_LIMITS_H
#define TRIKE_LIMITS_H

#include "trike/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TRIKE_LIMITS_MAX_SURFACES 8
#define TRIKE_LIMITS_MAX_INPUTS 16

typedef struct trike_limits {
    double speed, radius;           /* m/s, m (radius 0: no speeds) */
    int nsurf;
    char surface[TRIKE_LIMITS_MAX_SURFACES][24];
    double mu[TRIKE_LIMITS_MAX_SURFACES];
    double skid_ay[TRIKE_LIMITS_MAX_SURFACES];    /* m/s^2 */
    double skid_speed[TRIKE_LIMITS_MAX_SURFACES]; /* m/s on the radius */
    int tips_first[TRIKE_LIMITS_MAX_SURFACES];    /* 1: tip-over before skid */
    double tip_ay, tip_speed;                      /* m/s^2, m/s */
    double wheelbase, track, cg_to_single_axle, cg_height;
    double understeer;                             /* rad per m/s^2 */
    double char_speed;                             /* m/s: characteristic (K > 0) or critical (K < 0); inf if K = 0 */
    int oversteer;
    int ninputs;
    char input[TRIKE_LIMITS_MAX_INPUTS][48];
    double yaw_gain[TRIKE_LIMITS_MAX_INPUTS];      /* (rad/s) per input unit, at speed */
} trike_limits;

/* Limits of a three_wheeler model at speed u (m/s, > 0 for the yaw gains) on radius R (m, 0
 * for none), with the four surfaces of the seed's Table 1 followed by nmu extra friction
 * coefficients. TRIKE_ENOTSUP for other kinds, TRIKE_EDOMAIN, TRIKE_EINVAL, TRIKE_ENOMEM
 * (this call allocates and frees its own workspaces). */
int trike_limits_compute(const trike_model *model, double u, double radius, const double *mu,
                         int nmu, trike_limits *out);

#ifdef __cplusplus
}
#endif
#endif
