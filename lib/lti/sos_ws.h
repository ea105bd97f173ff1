/* Private: the linear solver inside a second-order workspace (lib/lti/sos.c), which the model
 * evaluator shares rather than allocating its own. */
#ifndef TRIKE_LTI_SOS_WS_H
#define TRIKE_LTI_SOS_WS_H

#include "linalg/solve.h"
#include "trike/sos.h"

trike_lsolver *trike_sos_ws_solver(trike_sos_ws *ws);

#endif
