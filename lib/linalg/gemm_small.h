/* Private: a small square matrix product, C = alpha A B + beta C, for the sweep's
 * continuation (lib/model/sweep_cont.c). Defined here, static, so that the caller's
 * constants (alpha 1, beta 0) specialise the kernel: as a call into another file it cost the
 * sweep 3 % (6.9 against 7.1 us per speed, bench_sweep, median of 4 runs). */
#ifndef TRIKE_LINALG_GEMM_SMALL_H
#define TRIKE_LINALG_GEMM_SMALL_H

#include <string.h>
#include <cblas.h>

/* C = alpha A B + beta C for n x n matrices with leading dimension ld, a multiple of 4 whose
 * padding rows are zero. For the small n of vehicle models a register-blocked kernel (8 x 4
 * blocks of C in AVX2 registers) beats a BLAS call, whose set-up and thread checks cost as
 * much as the 2 n^3 flops at n = 17 (0.65 against 1.05 us); without AVX2, or beyond n = 64,
 * BLAS. */
typedef double v4d __attribute__((vector_size(32)));
#define LD4(d, p) memcpy(&(d), (p), sizeof(v4d))
#define OUT4(cp, acc)                                                                             \
    do {                                                                                          \
        v4d o_ = alpha * (acc);                                                                   \
        if (beta != 0.0) {                                                                        \
            v4d c_;                                                                               \
            LD4(c_, (cp));                                                                        \
            o_ += beta * c_;                                                                      \
        }                                                                                         \
        memcpy((cp), &o_, sizeof(v4d));                                                           \
    } while (0)

#if defined(__GNUC__) && defined(__x86_64__)
#define TRIKE_GEMM_SMALL_KERNEL 1
__attribute__((target("arch=x86-64-v3"))) static void
gemm_kernel(int n, int ld, double alpha, const double *restrict A, const double *restrict B,
            double beta, double *restrict C)
{
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        const double *b0 = B + (size_t)j * ld, *b1 = b0 + ld, *b2 = b1 + ld, *b3 = b2 + ld;
        double *c0 = C + (size_t)j * ld, *c1 = c0 + ld, *c2 = c1 + ld, *c3 = c2 + ld;
        int i = 0;
        for (; i + 8 <= ld; i += 8) {
            v4d s00 = {0}, s01 = {0}, s10 = {0}, s11 = {0}, s20 = {0}, s21 = {0}, s30 = {0},
                s31 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0, a1;
                LD4(a0, A + (size_t)k * ld + i);
                LD4(a1, A + (size_t)k * ld + i + 4);
                const double x0 = b0[k], x1 = b1[k], x2 = b2[k], x3 = b3[k];
                s00 += a0 * x0;
                s01 += a1 * x0;
                s10 += a0 * x1;
                s11 += a1 * x1;
                s20 += a0 * x2;
                s21 += a1 * x2;
                s30 += a0 * x3;
                s31 += a1 * x3;
            }
            OUT4(c0 + i, s00);
            OUT4(c0 + i + 4, s01);
            OUT4(c1 + i, s10);
            OUT4(c1 + i + 4, s11);
            OUT4(c2 + i, s20);
            OUT4(c2 + i + 4, s21);
            OUT4(c3 + i, s30);
            OUT4(c3 + i + 4, s31);
        }
        for (; i < ld; i += 4) {
            v4d s0 = {0}, s1 = {0}, s2 = {0}, s3 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0;
                LD4(a0, A + (size_t)k * ld + i);
                s0 += a0 * b0[k];
                s1 += a0 * b1[k];
                s2 += a0 * b2[k];
                s3 += a0 * b3[k];
            }
            OUT4(c0 + i, s0);
            OUT4(c1 + i, s1);
            OUT4(c2 + i, s2);
            OUT4(c3 + i, s3);
        }
    }
    for (; j < n; j++) {
        const double *b0 = B + (size_t)j * ld;
        double *c0 = C + (size_t)j * ld;
        for (int i = 0; i < ld; i += 4) {
            v4d s0 = {0};
            for (int k = 0; k < n; k++) {
                v4d a0;
                LD4(a0, A + (size_t)k * ld + i);
                s0 += a0 * b0[k];
            }
            OUT4(c0 + i, s0);
        }
    }
}
#endif

static inline void trike_gemm_small(int n, int ld, double alpha, const double *A, const double *B,
                                    double beta, double *C)
{
#ifdef TRIKE_GEMM_SMALL_KERNEL
    if (n <= 64 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        gemm_kernel(n, ld, alpha, A, B, beta, C);
        return;
    }
#endif
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, alpha, A, ld, B, ld, beta, C,
                ld);
}

#undef LD4
#undef OUT4

#endif
