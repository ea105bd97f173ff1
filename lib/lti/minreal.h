/* Private: the minimal realization of a SISO channel (lib/lti/minreal.c). */
#ifndef TRIKE_LTI_MINREAL_H
#define TRIKE_LTI_MINREAL_H

typedef struct trike_minreal_ws {
    int n, lwork;
    double *a, *b, *c, *tau, *work;
} trike_minreal_ws;

int trike_minreal_ws_alloc(trike_minreal_ws *ws, int n);
void trike_minreal_ws_free(trike_minreal_ws *ws);

/* The controllable and observable part of (A, b, c) (A n x n with leading dimension lda,
 * c with stride ldc): on TRIKE_OK its order *nr and, in ws->a (leading dimension ws->n),
 * ws->b, ws->c, an orthogonally similar realization of it. Allocates nothing. */
int trike_siso_minreal(trike_minreal_ws *ws, int n, const double *a, int lda, const double *b,
                       const double *c, int ldc, int *nr);

#endif
