/* The three-wheeler's active camber loop as a trike_loop (trike/vehicle.h, theory.md 8.4
 * and 6.2): tau gamma_c' + gamma_c = k_ay a_y + k_phi phi + k_r r is the actuator of the
 * loop, so the loop is broken at its command, the right-hand side. */
#include <stdio.h>
#include "trike/loop.h"
#include "trike/model.h"
#include "trike/status.h"
#include "trike/vehicle.h"

int trike_loop_camber(const trike_model *md, trike_loop *lp, char *msg, size_t size)
{
    const trike_three_wheeler *tw = trike_model_three_wheeler(md);
    const int s = trike_names_find(trike_model_states(md), "camber_actuator");
    if (!tw || !tw->camber_control.present || s < 0) {
        snprintf(msg, size, "the model has no active camber loop (a three_wheeler with camber_control)");
        return TRIKE_ENOTSUP;
    }
    return trike_loop_state(s, tw->camber_control.time_constant, "camber_loop", lp);
}
