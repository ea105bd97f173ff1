/* trike/freq.h - frequency response G(s) = C (s I - A)^-1 B + D of a state-space system
 *
 * Set-up (trike_freq_setup, O(n^3), once per system): A is diagonally scaled (LAPACK dgebal,
 * JOB = 'S'), reduced to upper Hessenberg form H = Q^T D^-1 A D Q (dgehrd) and B, C are
 * transformed alike (dormhr). Evaluation at each complex frequency s (trike_freq_eval,
 * O(n^2 m + p n m)): one LU factorisation of the Hessenberg matrix s I - H with partial
 * pivoting between adjacent rows, m triangular solves, G = C'' X + D (Laub 1981; SLICOT
 * TB05AD), then one step of mixed-precision iterative refinement against the original A.
 * Before that, each point is tried by partial fractions from an eigendecomposition with a
 * rigorous error bound (O(n m p); see trike_freq_set_tolerance). Never polynomial evaluation.
 * theory.md section 4.
 */
#ifndef TRIKE_FREQ_H
#define TRIKE_FREQ_H

#include <complex.h>
#include "trike/ss.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef struct trike_freq_ws trike_freq_ws;

/* Workspace for systems with n states, m inputs, p outputs. TRIKE_EINVAL, TRIKE_ENOMEM. */
int trike_freq_ws_alloc(trike_freq_ws **ws, int n, int m, int p);
void trike_freq_ws_free(trike_freq_ws *ws);

/* Balances and Hessenberg-reduces sys (E must be absent). TRIKE_EDIM, TRIKE_EDOMAIN
 * (non-finite entries), TRIKE_ENOTSUP (descriptor E), TRIKE_ELAPACK. Allocates nothing. */
int trike_freq_setup(const trike_ss *sys, trike_freq_ws *ws);

/* G(s), p x m, column-major with leading dimension p, for a complex s (rad/s). When s is an
 * eigenvalue of A to working precision (an exactly zero pivot) every entry of G is set to
 * INFINITY and TRIKE_ESINGULAR is returned. Allocates nothing; ws is modified. */
int trike_freq_eval(trike_freq_ws *ws, double complex s, double complex *G);

/* The modal fast path (theory.md 4.3): G(s) is first evaluated from an eigendecomposition of
 * A (made by the first evaluation after set-up that uses it, O(n^3); allocates nothing),
 * O(n m p) per point, together with an a-posteriori bound on its error; the
 * value is returned when the bound is at most rtol |G_ij| for every entry, and otherwise the
 * point is solved by the Hessenberg method below. rtol = 0 turns the fast path off (every point
 * solved). Default TRIKE_FREQ_DEFAULT_RTOL. */
#define TRIKE_FREQ_DEFAULT_RTOL 1e-13
void trike_freq_set_tolerance(trike_freq_ws *ws, double rtol);

/* How many points since the last set-up took the modal path and how many were solved. */
void trike_freq_counts(const trike_freq_ws *ws, unsigned long *modal, unsigned long *solved);

/* Iterative refinement of each solution against the original A with an extended-precision
 * residual (on by default; theory.md 4.2). Off: about 3x faster, error up to eps cond(sI-A). */
void trike_freq_set_refinement(trike_freq_ws *ws, int on);

/* G(j w_k) for nw angular frequencies w (rad/s): G + k p m holds the k-th p x m response.
 * Points at a pole give INFINITY entries; the return is TRIKE_ESINGULAR if any did. */
int trike_freq_response(trike_freq_ws *ws, const double *w, int nw, double complex *G);

/* The workspace's dimensions. */
int trike_freq_states(const trike_freq_ws *ws);
int trike_freq_inputs(const trike_freq_ws *ws);
int trike_freq_outputs(const trike_freq_ws *ws);

/* Flop count of one trike_freq_eval (the 8 n^2-per-column model of docs/performance.md). */
double trike_freq_flops(int n, int m, int p);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
