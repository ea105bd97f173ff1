/* Private: balancing of a SISO system matrix [A b; c d] (lib/linalg/balance.c). */
#ifndef TRIKE_LINALG_BALANCE_H
#define TRIKE_LINALG_BALANCE_H

/* A diagonal similarity by powers of 2, applied in place (A := D^-1 A D, b := D^-1 b,
 * c := c D), that balances the rows and columns of the whole system matrix (SLICOT TB01ID's
 * idea). Allocates nothing. */
void trike_siso_balance(int n, double *a, int lda, double *b, double *c);

#endif
