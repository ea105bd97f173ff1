/* trike/margin.h - stability margins of a loop transfer function L(s) in negative feedback
 *
 * Every gain crossover (|L(jw)| = 1) and every phase crossover (Im L(jw) = 0, Re L < 0,
 * i.e. -180 deg modulo 360) for w > 0 is found exactly and polished on L(jw) (theory.md
 * section 6):
 *   gain crossovers  = the imaginary eigenvalues jw of the Hamiltonian matrix of L with
 *                      gamma = 1 (Boyd, Balakrishnan & Kabamba 1989; Bruinsma & Steinbuch
 *                      1990);
 *   phase crossovers = the imaginary zeros jw of L(s) - L(-s), whose realization is
 *                      (diag(A, -A), [b; b], [c, c], 0);
 * each then refined by Brent's method on log|L(jw)| or Im L(jw) to full precision.
 * Reported margins, as MATLAB's `margin` picks them (its minimum margins):
 *   gm       the gain margin 1/|L| at a phase crossover closest to 0 dB (|log gm| least);
 *            a margin of inf never, 0 (1 / s^2) only when there is no other; none (INFINITY)
 *            without crossings. (Octave's control package takes the smallest one >= 1,
 *            else the largest one < 1, and can differ where there are several.)
 *   pm_deg   180 + arg L at a gain crossover, in (-180, 180], the one closest to 0 deg; none
 *            (INFINITY) when |L| never crosses 1 (Octave says 180, MATLAB Inf). (Octave takes
 *            the smallest angle in (0, 360], which makes -0.15 deg 359.85.)
 *   gm_lower, gm_upper  every gain margin bounds the stable gains: the largest margin below 1
 *            (the closed loop needs more gain than that) and the smallest at or above 1, each
 *            none when absent, as MATLAB's allmargin lists them;
 *   phase crossings in the limits (allmargin's): at w = 0 when L(0) is real and negative
 *            (gm = 1 / |L(0)|) or when L has integrators whose low-frequency phase is -180
 *            deg (gm = 0), at w = inf when the feed-through d < 0 (gm = 1 / |d|) or when
 *            d = 0 and the high-frequency phase tends to -180 deg (gm = inf); w is 0 or
 *            INFINITY there
 *   delay_margin  min over gain crossovers of pm / w (pm + 360 deg when pm < 0), s
 *   stable   every eigenvalue of the closed loop A - b c / (1 + d) has Re < 0
 */
#ifndef TRIKE_MARGIN_H
#define TRIKE_MARGIN_H

#include "trike/ss.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

typedef enum trike_crossing_kind {
    TRIKE_CROSS_GAIN = 0,  /* |L| = 1: a phase margin */
    TRIKE_CROSS_PHASE = 1  /* arg L = -180 deg: a gain margin */
} trike_crossing_kind;

typedef struct trike_crossing {
    trike_crossing_kind kind;
    double w;          /* rad/s */
    double mag;        /* |L(jw)| */
    double phase_deg;  /* arg L(jw), (-180, 180] */
    double margin;     /* GAIN: pm in degrees; PHASE: gm = 1/|L| (absolute) */
    double delay;      /* GAIN: delay margin, s; PHASE: 0 */
} trike_crossing;

typedef struct trike_margins {
    int cap;                   /* capacity of cross */
    int ncross;
    trike_crossing *cross;     /* sorted by frequency */
    double gm, gm_db, w_pc;    /* INFINITY / NAN-free: w_pc = 0 when there is no gm */
    double gm_lower, w_lower;  /* the largest gm < 1 and its w (has_gm_lower) */
    double gm_upper, w_upper;  /* the smallest gm >= 1 and its w (has_gm_upper) */
    int has_gm_lower, has_gm_upper;
    double pm_deg, w_gc;       /* INFINITY and w_gc = 0 when there is no pm */
    double delay_margin;       /* INFINITY when there is no gain crossover */
    int has_gm, has_pm;
    int stable;                /* closed loop */
    int well_posed;            /* 1 + d != 0 */
} trike_margins;

int trike_margins_alloc(trike_margins *mg, int n);
void trike_margins_free(trike_margins *mg);

typedef struct trike_margins_ws trike_margins_ws;
int trike_margins_ws_alloc(trike_margins_ws **ws, int n, int m, int p);
void trike_margins_ws_free(trike_margins_ws *ws);

/* Margins of the loop from input `input` to output `output` (0-based). TRIKE_EDIM,
 * TRIKE_EINVAL, TRIKE_EDOMAIN, TRIKE_ENOCONV, TRIKE_ENOTSUP. Allocates nothing. */
int trike_margins_compute(const trike_ss *sys, int input, int output, trike_margins *mg,
                          trike_margins_ws *ws);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
