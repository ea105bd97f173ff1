/* trike/sim.h - exact discretization and time responses (the matrix exponential they use is
 * trike/expm.h, included here).
 *
 * Discretization: zero-order hold, exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]], exact for
 * inputs constant over each step. Simulation: x_{k+1} = Phi x_k + Gamma w_k, y_k = C x_k + D w_k,
 * in blocks of 256 steps whose input and output terms are matrix products (BLAS-3); the serial
 * part is n^2 per step; nothing is allocated per step. theory.md section 11.
 */
#ifndef TRIKE_SIM_H
#define TRIKE_SIM_H

#include <stddef.h>
#include "trike/expm.h"
#include "trike/ss.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef struct trike_sim_ws trike_sim_ws;
/* Workspace for n states, m inputs, p outputs. */
int trike_sim_ws_alloc(trike_sim_ws **ws, int n, int m, int p);
void trike_sim_ws_free(trike_sim_ws *ws);

/* Zero-order-hold discretization of sys with step h > 0 (s). */
int trike_sim_discretize(const trike_ss *sys, double h, trike_sim_ws *ws);

/* First-order-hold discretization: exp([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) =
 * [[Phi, Gamma1, Gamma2], [0, I, I], [0, 0, I]], and trike_sim_run then uses
 * x_{k+1} = Phi x_k + Gamma1 w_k + Gamma2 (w_{k+1} - w_k): exact for inputs linear between
 * samples (the last sample is held). */
int trike_sim_discretize_foh(const trike_ss *sys, double h, trike_sim_ws *ws);

/* The discrete system's Phi (n x n) and Gamma (n x m), valid after trike_sim_discretize. */
const trike_mat *trike_sim_phi(const trike_sim_ws *ws);
const trike_mat *trike_sim_gamma(const trike_sim_ws *ws);

/* Response to the input samples w (nt rows of m, row-major: w[k * m + j] held over
 * [t_k, t_k+1)) from the state x0 (n entries, NULL for zero): y[k * p + i] at t_k = k h.
 * w may be NULL (free response). Allocates nothing. */
int trike_sim_run(trike_sim_ws *ws, const double *x0, const double *w, int nt, double *y);

/* The same response in pieces, for results longer than memory: trike_sim_start sets the state
 * (x0, NULL for zero); each trike_sim_advance runs nt more steps from the state the last call
 * left, with inputs w (as trike_sim_run), and leaves the state after them. w_next is the
 * input sample after this piece (m entries), which the first-order hold needs for the last
 * step; NULL holds the last sample (as trike_sim_run does at the end). Pieces of a multiple
 * of 256 steps give the same bits as one trike_sim_run. trike_sim_advance_step continues a
 * unit step on input j the same way (trike_sim_step is start + advance_step). Allocate
 * nothing. */
int trike_sim_start(trike_sim_ws *ws, const double *x0);
int trike_sim_advance(trike_sim_ws *ws, const double *w, int nt, const double *w_next, double *y);
int trike_sim_advance_step(trike_sim_ws *ws, int input, int nt, double *y);

/* Unit step (input j from t = 0) and unit impulse (x(0+) = B e_j; D's delta at t = 0 left out)
 * responses, nt samples. */
int trike_sim_step(trike_sim_ws *ws, int input, int nt, double *y);
int trike_sim_impulse(trike_sim_ws *ws, int input, int nt, double *y);

/* An automatic time grid from the system's modes: to 5 time constants of the slowest decaying
 * mode (10 s without one, at most 10^4 s) with 20 samples per period of the fastest (at
 * least 200 and at most 10^5 samples). */
int trike_sim_auto_grid(const trike_ss *sys, double *t_end, int *nt);

/* Step-response figures (lib/lti/stepinfo.c; MATLAB's stepinfo definitions, from rest):
 * final value (the DC gain yf, given), peak max |y| and its time, overshoot and undershoot in
 * % of yf, rise time 10 % -> 90 % of yf, settling time into the 2 % band (NaN when the
 * samples end outside it). y[k * stride] at t[k], k < n. Where yf is 0 or not finite (an
 * integrator) only the peak is defined, the rest NaN. TRIKE_EINVAL for n < 2. Allocates
 * nothing. */
typedef struct trike_step_info {
    double final_value, peak, peak_time, overshoot_pct, undershoot_pct, rise_time, settling_time;
    int kind;                /* trike_step_kind: whether the figures describe the response */
    double pole_re, pole_im; /* the pole that decides the kind (UNSTABLE, MARGINAL, RAMPS) */
} trike_step_info;
int trike_step_info_compute(const double *t, const double *y, int n, size_t stride, double yf, trike_step_info *out);

/* What a channel's step response does, from the poles of its transfer function (those it
 * can see: the minimal realization's, trike/tf.h), as MATLAB's stepinfo and python-control
 * tell it (NaN/Inf figures for an unstable system), with t = 16 eps max|p| the tolerance
 * of "on the axis" (theory.md 11.1):
 *   SETTLES   every pole has Re p < -t: the figures are the response's;
 *   UNSTABLE  a pole with Re p > t: the response grows without bound, the samples' peak is
 *             the simulation's last and no figure is defined (all NaN);
 *   MARGINAL  a pole on the imaginary axis away from 0: the response never settles, only
 *             the peak over the samples is given;
 *   RAMPS     a pole at 0 the channel keeps (an integrator, infinite DC gain): only the peak. */
enum { TRIKE_STEP_SETTLES = 0, TRIKE_STEP_UNSTABLE = 1, TRIKE_STEP_MARGINAL = 2, TRIKE_STEP_RAMPS = 3 };
struct trike_tf;
/* The kind (above) and its deciding pole (the rightmost one; 0 for SETTLES). */
int trike_step_kind(const struct trike_tf *tf, double *pole_re, double *pole_im);
/* Sets si's kind and pole, and NaN in every figure the kind leaves undefined. */
void trike_step_info_restrict(trike_step_info *si, int kind, double pole_re, double pole_im);
/* A one-line reason for a kind other than SETTLES ("" for it), e.g. "unstable: a pole at
 * 0.12 + 3.4i 1/s, the response grows without bound". */
void trike_step_kind_text(int kind, double pole_re, double pole_im, char *buf, size_t size);

/* The same figures from samples that arrive in pieces (a response longer than memory):
 * init with yf, add each piece in order, finish. The fields are the accumulator's state. */
typedef struct trike_step_acc {
    double yf, peak, peak_time, gmax, gmin, t10, t90, t0;
    double g_prev, t_prev;               /* the last sample seen */
    double out_g, out_t, next_g, next_t; /* the last sample outside the 2 % band, its successor */
    long n;
    int out_state; /* 0 never outside, 1 outside at the last sample, 2 back inside since */
} trike_step_acc;
void trike_step_acc_init(trike_step_acc *a, double yf);
void trike_step_acc_add(trike_step_acc *a, const double *t, const double *y, int n, size_t stride);
int trike_step_acc_finish(const trike_step_acc *a, trike_step_info *out); /* TRIKE_EINVAL: n < 2 */

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
