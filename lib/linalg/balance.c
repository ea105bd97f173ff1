/* Balancing a single-input single-output system (linalg/balance.h). */
#include <math.h>
#include <stddef.h>
#include "linalg/balance.h"

/* A diagonal similarity by powers of 2 that balances the rows and columns of the whole
 * system matrix [A b; c 0] (as SLICOT's TB01ID; Parlett & Reinsch 1969 for A alone): the
 * orthogonal steps then work on comparable numbers (vehicle states mix newtons and radians),
 * and b and c take part, so that no input or output is scaled out of proportion (balancing A
 * alone lets rounding-level entries of A blow b up). */
void trike_siso_balance(int n, double *a, int lda, double *b, double *c)
{
    for (int sweep = 0, changed = 1; changed && sweep < 64; sweep++) {
        changed = 0;
        for (int i = 0; i < n; i++) {
            double r = fabs(b[i]), col = fabs(c[i]);
            for (int j = 0; j < n; j++)
                if (j != i) {
                    r += fabs(a[i + (size_t)j * lda]);
                    col += fabs(a[j + (size_t)i * lda]);
                }
            if (r == 0.0 || col == 0.0)
                continue;
            /* EISPACK's BALANC: f = 2^k with r/2 <= c f^2 < 2 r, so that the scaled sums
               r / f and c f are within a factor 2; taken only if it shrinks r + c by 5 % */
            double f = 1.0, sum = r + col;
            while (col < r / 2.0 && f < 0x1p500) {
                f *= 2.0;
                col *= 4.0;
            }
            while (col >= r * 2.0 && f > 0x1p-500) {
                f /= 2.0;
                col /= 4.0;
            }
            if ((col + r) / f >= 0.95 * sum)
                continue;
            /* state i scaled by f: row i / f... column i * f; b_i / f, c_i * f */
            changed = 1;
            for (int j = 0; j < n; j++) {
                a[i + (size_t)j * lda] /= f;
                a[j + (size_t)i * lda] *= f;
            }
            b[i] /= f;
            c[i] *= f;
        }
    }
}

