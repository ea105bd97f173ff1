/* trike/sos.h - second-order systems and speed-dependent matrices
 *
 *     M q'' + C q' + K q = F w                                   (theory.md eq. 2.1)
 *
 * with nq coordinates q and nw inputs w, turned into the first-order form with state
 * x = [q; q'] (theory.md eq. 2.2):
 *
 *     A = [ 0        I       ]     B = [ 0     ]
 *         [ -M^-1 K  -M^-1 C ]         [ M^-1 F ]
 *
 * M^-1 [K C F] is computed by an equilibrated LU solve with iterative refinement (LAPACK
 * dgesvx), and the reciprocal condition number of the equilibrated M is checked: below
 * TRIKE_SOS_RCOND_MIN the conversion fails with TRIKE_ESINGULAR and reports rcond.
 *
 * Speed-dependent matrices are sums of powers of the forward speed u (m/s),
 *     X(u) = sum_{p=-2}^{2} u^p X_p                             (theory.md eq. 2.3)
 */
#ifndef TRIKE_SOS_H
#define TRIKE_SOS_H

#include "trike/ss.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* Below this reciprocal condition number of the (equilibrated) mass matrix, fewer than about
 * four significant digits of M^-1 K survive in double precision: the model is rejected. */
#define TRIKE_SOS_RCOND_MIN 1e-12

#define TRIKE_SPMAT_PMIN (-2)
#define TRIKE_SPMAT_PMAX 2
#define TRIKE_SPMAT_NTERMS 5

/* X(u) = sum_p u^p term[p - TRIKE_SPMAT_PMIN]; a term with data == NULL is absent. */
typedef struct trike_spmat {
    int rows, cols;
    trike_mat term[TRIKE_SPMAT_NTERMS];
} trike_spmat;

/* Allocates term for power p (TRIKE_SPMAT_PMIN..PMAX) as a rows x cols zero matrix (if it is
 * not there already) and returns it in *out; TRIKE_EINVAL, TRIKE_ENOMEM. */
int trike_spmat_term(trike_spmat *x, int p, trike_mat **out);
void trike_spmat_free(trike_spmat *x);
/* 1 when a term with power p < 0 is present (the matrix is undefined at u = 0). */
int trike_spmat_has_negative_powers(const trike_spmat *x);
/* out := X(u). TRIKE_EDIM when out is not rows x cols; TRIKE_EDOMAIN when u == 0 and a
 * negative power is present, or u is not finite. */
int trike_spmat_eval(const trike_spmat *x, double u, trike_mat *out);

typedef struct trike_sos {
    int nq, nw;
    trike_mat M, C, K; /* nq x nq */
    trike_mat F;       /* nq x nw */
    trike_names coordinates, inputs;
} trike_sos;

/* Allocates a zero system (M = I, F = I when nw == nq, else 0) with names q1.., w1... */
int trike_sos_alloc(trike_sos *sos, int nq, int nw);
void trike_sos_free(trike_sos *sos);

/* Workspace for trike_sos_to_ss on systems of nq coordinates and nw inputs. */
typedef struct trike_sos_ws trike_sos_ws;
int trike_sos_ws_alloc(trike_sos_ws **ws, int nq, int nw);
void trike_sos_ws_free(trike_sos_ws *ws);

/* Allocates ss for sos: n = 2 nq states [q; d_q], m = nw inputs, p = 2 nq outputs (C = I,
 * D = 0) and the names: coordinates, then "d_<coordinate>". */
int trike_sos_ss_alloc(const trike_sos *sos, trike_ss *ss);

/* Fills ss->A and ss->B from sos (ss made by trike_sos_ss_alloc; C, D, names untouched).
 * *rcond (may be NULL) receives the reciprocal condition number of the equilibrated M.
 * Returns TRIKE_OK, TRIKE_EDIM, TRIKE_ESINGULAR (rcond < TRIKE_SOS_RCOND_MIN or M exactly
 * singular; *rcond says which: 0 for exact), TRIKE_EDOMAIN (a non-finite entry).
 * Allocates nothing. */
int trike_sos_to_ss(const trike_sos *sos, trike_ss *ss, trike_sos_ws *ws, double *rcond);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
