/* trike/modal.h - modal analysis of x' = A x
 *
 * Eigenvalues and right/left eigenvectors of the balanced A (LAPACK dgeevx, BALANC = 'B').
 * A complex-conjugate pair is one mode, represented by its member with Im > 0. For each mode
 * (theory.md section 3):
 *   wn_hz   = |lambda| / (2 pi)             natural frequency, Hz
 *   wd_hz   = |Im lambda| / (2 pi)          damped frequency, Hz (0 for a real mode)
 *   zeta    = -Re lambda / |lambda|         damping ratio; < 0 unstable, +-1 for real modes,
 *                                           0 for lambda = 0 exactly (neutral)
 *   time_constant = 1 / |Re lambda|         s; INFINITY when Re lambda == 0
 *   cond    = ||y|| ||x|| / |y^H x|         eigenvalue condition number (x right, y left
 *                                           eigenvector of the original A), >= 1
 *   shape   = the first ncoord entries of x scaled so that the entry of largest modulus is
 *             exactly 1 (phase 0)
 *   dominant = coordinates with |shape_i| >= TRIKE_MODE_DOMINANT_RATIO, largest first.
 * Modes are sorted by natural frequency, then by real part.
 */
#ifndef TRIKE_MODAL_H
#define TRIKE_MODAL_H

#include <complex.h>
#include "trike/mat.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

#define TRIKE_MODE_MAX_DOMINANT 4
#define TRIKE_MODE_DOMINANT_RATIO 0.3

/* A mode's stability, decided against the rounding level of its computed real part. */
typedef enum trike_stability {
    TRIKE_STABLE = 0,
    TRIKE_NEUTRAL = 1,  /* |Re lambda| <= rounding_level: zeta 0, time constant infinite */
    TRIKE_UNSTABLE = 2
} trike_stability;

/* "stable", "neutral", "UNSTABLE" */
const char *trike_stability_name(trike_stability s);

typedef struct trike_mode {
    double complex eigenvalue; /* 1/s; Im >= 0 */
    int oscillatory;           /* 1 for a complex pair, 0 for a real eigenvalue */
    double wn_hz, wd_hz, zeta, time_constant, cond;
    trike_stability stability;
    double rounding_level;     /* 1/s: 16 eps max(1, cond) ||A|| (cond 1 where not computed) */
    double complex *shape;     /* ncoord entries (NULL with TRIKE_MODAL_VALUES_ONLY) */
    int ndominant;
    int dominant[TRIKE_MODE_MAX_DOMINANT]; /* 0-based coordinate indices */
} trike_mode;

typedef struct trike_modes {
    int n;       /* eigenvalues the storage holds (states) */
    int ncoord;  /* entries of each shape */
    int count;   /* modes found by the last trike_modal call */
    trike_mode *mode;             /* capacity n */
    double complex *eigenvalues;  /* the n eigenvalues in mode order, pairs as (+im, -im) */
    double complex *shape_store;  /* n * ncoord */
} trike_modes;

/* Storage for the modes of an n-state system whose shapes have ncoord (<= n) entries.
 * TRIKE_EINVAL, TRIKE_ENOMEM (out is then empty). */
int trike_modes_alloc(trike_modes *out, int n, int ncoord);
void trike_modes_free(trike_modes *out);

typedef struct trike_modal_ws trike_modal_ws;
/* Workspace for n x n problems (one LAPACK workspace query, done here). */
int trike_modal_ws_alloc(trike_modal_ws **ws, int n);
void trike_modal_ws_free(trike_modal_ws *ws);

enum {
    TRIKE_MODAL_FULL = 0,
    TRIKE_MODAL_VALUES_ONLY = 1, /* no eigenvectors: no shapes, cond = 0 (not computed) */
    TRIKE_MODAL_NO_COND = 2      /* shapes but no left eigenvectors: cond = 0 (not computed) */
};

/* Modal analysis of A (n x n, n = out->n = the workspace's n; A is not modified).
 * Returns TRIKE_OK, TRIKE_EDIM, TRIKE_EDOMAIN (a non-finite entry in A), TRIKE_ENOCONV (the
 * QR algorithm failed; LAPACK info > 0), TRIKE_ELAPACK. Allocates nothing; thread-safe for
 * distinct out and ws. */
int trike_modal(const trike_mat *A, int flags, trike_modes *out, trike_modal_ws *ws);

/* ---- eigenvalue sensitivities (lib/lti/sensitivity.c; theory.md 3.6) ---------------- */

/* d lambda = y^H dA x / (y^H x) for every mode, from the eigenvectors the last
 * trike_modal(A, TRIKE_MODAL_FULL, modes, ws) left in ws, for each of the nd derivative
 * matrices dA[k] (n x n): out[k * modes->count + i] for mode i, NaN for a defective
 * eigenvalue; a real or imaginary part at or below its rounding level 16 eps ||dA||_F /
 * |y^H x| (unit vectors) is exactly 0. TRIKE_EINVAL when that call computed no left eigenvectors, TRIKE_EDIM.
 * Allocates nothing. */
int trike_eig_sensitivity(const trike_modes *modes, const trike_modal_ws *ws, const trike_mat *const *dA, int nd,
                          double complex *out);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
