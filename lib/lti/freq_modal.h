/* Private: frequency response from an eigendecomposition with an a-posteriori error bound
 * (lti/freq_modal.c; theory.md 4.3). Used by trike_freq_eval before the Hessenberg solve. */
#ifndef TRIKE_LTI_FREQ_MODAL_H
#define TRIKE_LTI_FREQ_MODAL_H

#include <complex.h>

typedef struct freq_modal freq_modal;

/* Workspace for n states, m inputs, p outputs; NULL when out of memory. */
freq_modal *freq_modal_alloc(int n, int m, int p);
void freq_modal_free(freq_modal *fm);

/* Decomposes the balanced system (A by columns, B n x m, C p x n, D p x m, all column-major).
 * Never fails: when the decomposition is unusable (LAPACK failure, singular or
 * ill-conditioned eigenvector matrix, refinement that does not converge) the evaluation
 * simply declines every point. Allocates nothing. */
void freq_modal_setup(freq_modal *fm, const double *a, const double *b, const double *c,
                      const double *d);

/* G(s) (p x m, leading dimension p) when the bound on every entry's error is at most
 * rtol |G_ij|: returns 1. Otherwise returns 0 and G is unspecified. Allocates nothing;
 * fm's scratch is modified. */
int freq_modal_eval(freq_modal *fm, double complex s, double rtol, double complex *G);

/* Is the decomposition usable at all? */
int freq_modal_usable(const freq_modal *fm);

#endif
