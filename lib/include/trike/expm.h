/* trike/expm.h - the matrix exponential
 *
 * Scaling and squaring with Pade approximants of degree 3, 5, 7, 9 or 13, the degree and the
 * scaling chosen from ||A^k||^(1/k) of the powers the approximant needs anyway (Higham, SIAM
 * J. Matrix Anal. Appl. 26 (2005) 1179-1193; Al-Mohy & Higham, SIAM J. Matrix Anal. Appl. 31
 * (2009) 970-989, without its backward-error correction term); a stiff A by its Schur form
 * (theory.md section 11). lib/linalg/expm.c.
 */
#ifndef TRIKE_EXPM_H
#define TRIKE_EXPM_H

#include "trike/mat.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef struct trike_expm_ws trike_expm_ws;
int trike_expm_ws_alloc(trike_expm_ws **ws, int n);
void trike_expm_ws_free(trike_expm_ws *ws);
/* E := exp(A), both n x n (E may not alias A). TRIKE_EDIM, TRIKE_EDOMAIN (non-finite A or a
 * norm too large to scale), TRIKE_ESINGULAR (Pade denominator singular: cannot happen for a
 * scaled A in exact arithmetic), TRIKE_ELAPACK, TRIKE_ENOCONV. Allocates nothing, except for a
 * stiff A (more than 16 squarings), whose Schur path (lib/linalg/expm.c) allocates its complex
 * workspace for the call (TRIKE_ENOMEM). */
int trike_expm(const trike_mat *A, trike_mat *E, trike_expm_ws *ws);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
