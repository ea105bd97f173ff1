/* trike/tf.h - transfer function of one input/output channel of a state-space system
 *
 *     H(s) = c (s I - A)^-1 b + d = k prod(s - z_i) / prod(s - p_i)
 *
 * Poles: eigenvalues of A (all n of them: pole/zero cancellations are kept, and shown as
 * such). Zeros: the finite transmission zeros of the pencil [[A - sI, b], [c, d]], after the
 * infinite zeros are deflated one at a time by orthogonal (Householder) transformations
 * (Emami-Naeini & Van Dooren 1982, SISO case): each deflation removes one infinite zero and
 * raises the relative degree by one; when the feed-through of the deflated system is no longer
 * negligible, the zeros are the eigenvalues of A_r - b_r c_r / d_r. Gain k from one
 * evaluation of H far from every pole and zero. Coefficients come last, from the factors.
 * theory.md section 5.
 */
#ifndef TRIKE_TF_H
#define TRIKE_TF_H

#include <complex.h>
#include "trike/ss.h"
#include "trike/freq.h"

#include "trike/export.h"

#ifdef __cplusplus
extern "C" {
#endif
TRIKE_API_BEGIN

/* Above this order the coefficients of num/den are too ill-conditioned to rebuild H: the
 * result says so (coeff_warning). */
#define TRIKE_TF_COEFF_MAX_ORDER 20

typedef struct trike_tf {
    int n;                  /* capacity: the system's states */
    int input, output;      /* 0-based channel */
    int npoles, nzeros;
    double complex *poles;  /* sorted by modulus, then real part; pairs (+im, -im) */
    double complex *zeros;
    double gain;            /* k */
    int reldeg;             /* npoles - nzeros */
    int identically_zero;   /* H(s) = 0 for all s (no zeros or gain are defined) */
    int minimum_phase;      /* every zero has Re < -t (1 when there are none), t below */
    int zeros_at_origin;    /* zeros snapped to exactly 0 (theory.md 5) */
    int zeros_on_axis;      /* zeros with |Re z| <= t = 16 eps S, S the largest pole modulus
                               (those at the origin included) */
    int zeros_rhp;          /* zeros with Re z > t */
    int integrators;        /* poles at s = 0 minus zeros at s = 0 (can be negative) */
    double dcgain;          /* H(0); +-INFINITY with integrators > 0, 0 when < 0 */
    double *num;            /* nzeros + 1 coefficients, highest power first */
    double *den;            /* npoles + 1, monic */
    int coeff_warning;      /* order > TRIKE_TF_COEFF_MAX_ORDER */
    int minimal;            /* poles and zeros are the channel's minimal realization's */
    int nremoved;           /* eigenvalues of A the channel cannot see (uncontrollable from the
                               input or unobservable at the output), removed from poles */
    double complex *removed;
    double fit;             /* how well k prod(s - z) / prod(s - p) reproduces H: the largest
                               gap at j|lambda| and a decade either side for every eigenvalue
                               of A, relative to the largest |H| there. Above 1e-6 a minimal
                               realization is not used (the whole one is); above 1e-6 still,
                               the zeros are not to be trusted (ill-conditioned) */
} trike_tf;

int trike_tf_alloc(trike_tf *tf, int n);
void trike_tf_free(trike_tf *tf);

typedef struct trike_tf_ws trike_tf_ws;
/* Workspace for systems of n states, m inputs, p outputs. */
int trike_tf_ws_alloc(trike_tf_ws **ws, int n, int m, int p);
void trike_tf_ws_free(trike_tf_ws *ws);

/* By default trike_tf_compute works on the channel's minimal realization (the orthogonal
 * controllability/observability staircase, theory.md 5.1) and lists the modes it removed;
 * full = 1 keeps all n eigenvalues of A as poles (the cancelling pole-zero pairs then show). */
void trike_tf_ws_set_full(trike_tf_ws *ws, int full);

/* The transfer function from input `input` to output `output` (0-based). TRIKE_EDIM,
 * TRIKE_EINVAL (channel out of range), TRIKE_EDOMAIN, TRIKE_ENOCONV, TRIKE_ENOTSUP
 * (descriptor systems). Allocates nothing. */
int trike_tf_compute(const trike_ss *sys, int input, int output, trike_tf *tf, trike_tf_ws *ws);

/* H(s) rebuilt from the coefficients (for checks): num(s) / den(s) by Horner. */
double complex trike_tf_eval_coeffs(const trike_tf *tf, double complex s);

/* Phase of H(j w) in degrees on the branch continuous in w, from the pole/zero factors:
 * arg k + sum arg(j w - z) - sum arg(j w - p), snapped to the accurate arg(h) (the measured
 * response at that w). Continuous however coarse the frequency grid. */
double trike_tf_phase_deg(const trike_tf *tf, double w, double complex h);

/* Jump-free automatic frequency grid (rad/s): nw log-spaced points from a decade below the
 * smallest non-zero pole/zero modulus to a decade above the largest. */
void trike_tf_auto_grid(const trike_tf *tf, double *w, int nw);

/* Bode data of one channel on a frequency grid. */
typedef struct trike_bode {
    int cap;            /* frequencies the storage holds */
    int nw;
    double *w;          /* rad/s */
    double complex *h;  /* H(j w) */
    double *mag;        /* |H| */
    double *mag_db;     /* 20 log10 |H| (-INFINITY where H = 0) */
    double *phase_deg;  /* continuous over the grid (trike_tf_phase_deg) */
    double complex *g;  /* scratch: p x m */
} trike_bode;

int trike_bode_alloc(trike_bode *b, int nw, int m, int p);
void trike_bode_free(trike_bode *b);

/* Bode data of the channel of tf at the nw frequencies w (rad/s, copied into b->w), with fw
 * set up (trike_freq_setup) on the same system, or on the channel alone (a 1 x 1 workspace
 * with A, that input's column of B, that output's row of C: one solve per point instead of
 * m, and the modal path judged on that channel only). TRIKE_EDIM, TRIKE_EDOMAIN. Points at a
 * pole on the imaginary axis get INFINITY magnitude (and the return TRIKE_ESINGULAR). */
int trike_bode_compute(const trike_tf *tf, trike_freq_ws *fw, const double *w, int nw,
                       trike_bode *b);

/* The points k0..k1-1 of the same grid w[0..nw) into b (at 0..k1-k0-1; b->nw = k1 - k0), k0 a
 * multiple of TRIKE_BODE_BLOCK, k1 one too or nw, and k1 - k0 at most b->cap: exactly trike_bode_compute's
 * numbers for those points, so that a long grid is computed, written and forgotten a block at
 * a time (trike bode: the memory of a block, not of speeds x frequencies). TRIKE_EDIM for a
 * bad range, else as trike_bode_compute. */
#define TRIKE_BODE_BLOCK 4096
int trike_bode_compute_range(const trike_tf *tf, trike_freq_ws *fw, const double *w, int nw, int k0, int k1,
                             trike_bode *b);

TRIKE_API_END
#ifdef __cplusplus
}
#endif
#endif
