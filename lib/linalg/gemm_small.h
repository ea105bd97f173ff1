/* Private: C = alpha A B + beta C for n x n matrices with leading dimension ld, a multiple of
 * 4 whose padding rows are zero (lib/linalg/gemm_small.c): a register-blocked AVX2 kernel for
 * n <= 64 where the processor has AVX2 and FMA, BLAS otherwise. */
#ifndef TRIKE_LINALG_GEMM_SMALL_H
#define TRIKE_LINALG_GEMM_SMALL_H

void trike_gemm_small(int n, int ld, double alpha, const double *A, const double *B, double beta,
                      double *C);

#endif
