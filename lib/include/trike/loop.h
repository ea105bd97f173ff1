/* trike/loop.h - a feedback loop broken at one point, as a SISO system L(s) (theory.md 6.2)
 *
 * Convention: negative feedback. The loop is closed by v = -L v, so its closed-loop poles are
 * the roots of 1 + L(s) = 0 and trike_margins of L are the loop's margins.
 *
 * Two kinds of loop:
 *   terms   a feedback law w = -K y from the model's outputs to its inputs, given as terms
 *           (input, output, gain): K[input][output] = gain. The loop is broken at the law's
 *           one signal, which needs K of rank one, K = b c^T (terms that share an input, or
 *           an output, or whose gains factor): L(s) = c^T G(s) b, realized as
 *           (A, B b, c^T C, c^T D b). The model itself is open: the law is not in it.
 *   state   a loop that is in the model, broken at the command of a first-order actuator
 *           state x_i with tau x_i' = -x_i + c, c = m(x) the loop's measurement (the
 *           three-wheeler's active camber, theory.md 8.4). With the evaluated row
 *           x_i' = a_i x, the measurement is m = tau a_i + e_i^T, and
 *             A_L = A with row i = -e_i^T / tau,   b_L = e_i / tau,   c_L = -m,   d_L = 0:
 *           L(s) = -m (sI - A_L)^-1 b_L, and closing it (c = m) gives back the model's A.
 * trike_loop_terms and trike_loop_state set a loop up (they allocate); trike_loop_ss_alloc
 * allocates the loop's system for n states; trike_loop_apply fills it from the model's system
 * at a speed (no allocation; thread-safe on a shared loop).
 */
#ifndef TRIKE_LOOP_H
#define TRIKE_LOOP_H

#include "trike/ss.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_loop_kind { TRIKE_LOOP_TERMS = 0, TRIKE_LOOP_STATE = 1 } trike_loop_kind;

typedef struct trike_loop_term {
    int input, output; /* 0-based channel indices of the model */
    double gain;       /* K[input][output], in input units per output unit */
} trike_loop_term;

typedef struct trike_loop {
    trike_loop_kind kind;
    const char *name;  /* the loop's channel name: "loop", "camber_loop" (static) */
    int m, p;          /* the model's inputs and outputs */
    double *b, *c;     /* terms: K = b c^T (m and p entries; owned) */
    int state;         /* state: the actuator's state index */
    double tau;        /* state: its time constant (s, > 0) */
} trike_loop;

/* A law w = -K y of nt terms on a model with m inputs and p outputs. TRIKE_EINVAL with msg
 * filled: no terms, a channel out of range, a gain that is zero or not finite, a pair given
 * twice, or K not of rank one (to 16 eps of its largest entry). TRIKE_ENOMEM. */
int trike_loop_terms(int m, int p, const trike_loop_term *t, int nt, trike_loop *lp, char *msg, size_t msgsize);
/* The loop in the model through the actuator state `state` with time constant tau (s). */
int trike_loop_state(int state, double tau, const char *name, trike_loop *lp);
void trike_loop_free(trike_loop *lp);
/* Allocates the loop's SISO system for n states (state names copied from states, if not
 * NULL; the input and output are named lp->name). */
int trike_loop_ss_alloc(const trike_loop *lp, int n, const trike_names *states, trike_ss *out);
/* L at one speed from the model's system there (n states, no descriptor, m inputs and p
 * outputs as the loop was set up for). TRIKE_EINVAL on mismatched dimensions. */
int trike_loop_apply(const trike_loop *lp, const trike_ss *sys, trike_ss *out);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
