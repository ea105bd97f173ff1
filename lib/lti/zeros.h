/* Private: finite zeros of SISO systems, shared by transfer functions and margins. */
#ifndef TRIKE_LTI_ZEROS_H
#define TRIKE_LTI_ZEROS_H

#include <complex.h>

typedef struct trike_zeros_ws {
    int n;
    double *a, *b, *c, *work;
    /* the final (k + 1)-pencil and LAPACK dggev storage */
    double *s, *t, *alphar, *alphai, *beta, *qzwork;
    int lqz;
    double complex *zq; /* n + 1: plain QZ's zeros */
} trike_zeros_ws;

int trike_zeros_ws_alloc(trike_zeros_ws *ws, int n);
void trike_zeros_ws_free(trike_zeros_ws *ws);

/* Finite zeros of H(s) = c (sI - A)^-1 b + d with k states (A: leading dimension lda; c with
 * stride ldc; inputs are not modified) into z[0..*nz-1]; *zero_tf = 1 when H is identically
 * zero. k <= ws->n. TRIKE_ENOCONV, TRIKE_EDOMAIN, TRIKE_ELAPACK. Allocates nothing. */
int trike_siso_zeros(trike_zeros_ws *ws, int k, const double *a, int lda, const double *b,
                     const double *c, int ldc, double d, double complex *z, int *nz,
                     int *zero_tf);

#endif
