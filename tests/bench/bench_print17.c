/* bench_print17: the yardstick of tests/bench/output's `trike sim ... -f csv` case. Writes a
 * CSV of ROWS rows x 16 columns of doubles with fprintf("%.17g") to FILE: a header line, then
 * per row a time column k*1e-4 and 15 values spread over many decades (a deterministic
 * xorshift64: a mantissa in [-1, 1) times 10^e, e uniform in -34..2, about one value in 20
 * exactly 0, like the outputs of a simulation that starts from rest), CRLF line ends like
 * trike's RFC 4180 CSV. The whole process is timed from outside (wall time, peak RSS).
 *
 *   bench_print17 FILE [ROWS]        (ROWS default 1000001, the rows of --t 0:100:1000001)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static unsigned long long rng = 88172645463325252ULL;
static unsigned long long xorshift(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_print17 FILE [ROWS]\n");
        return 2;
    }
    const long rows = argc > 2 ? atol(argv[2]) : 1000001;
    const int cols = 16;
    FILE *fp = fopen(argv[1], "w");
    if (!fp) {
        perror(argv[1]);
        return 2;
    }
    fputs("t_s", fp);
    for (int j = 1; j < cols; j++)
        fprintf(fp, ",y%d", j);
    fputs("\r\n", fp);
    /* powers of ten for the exponents, so that pow() is not what is timed */
    double p10[37];
    for (int e = 0; e < 37; e++)
        p10[e] = pow(10.0, e - 34);
    for (long k = 0; k < rows; k++) {
        fprintf(fp, "%.17g", (double)k * 1e-4);
        for (int j = 1; j < cols; j++) {
            unsigned long long r = xorshift();
            double v = 0.0;
            if (r % 20 != 0) {
                double mant = (double)(r >> 11) / 4503599627370496.0 - 1.0; /* [-1, 1) */
                v = mant * p10[(r >> 3) % 37];
            }
            fprintf(fp, ",%.17g", v);
        }
        fputs("\r\n", fp);
    }
    if (fclose(fp) != 0) {
        perror(argv[1]);
        return 3;
    }
    return 0;
}
