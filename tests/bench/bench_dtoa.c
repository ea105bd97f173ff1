/* bench_dtoa: round trip and speed of trike_dtoa (lib/include/trike/dtoa.h), the shortest
 * decimal that reads back exactly, against snprintf("%.17g").
 *
 *   bench_dtoa [N] [SAMPLE] [REPEATS]      defaults 1e8, 1e6, 5
 *
 * Correctness: a fixed list of edge values (signed zeros, subnormals, powers of two, the
 * extremes, inf and nan), then N random 64-bit patterns (xorshift64, NaN patterns skipped).
 * For each: the returned length is strlen(buf) and below TRIKE_DTOA_SIZE, strtod consumes the
 * whole string and gives back exactly the same bits (the sign of zero included). On every
 * 1000th value (and every edge value) it also checks that the output is shortest: no
 * "%.{d-1}e" form with d smaller than the output's count of significant digits reads back
 * exactly (snprintf and strtod are correctly rounded in glibc). Timing: the median over
 * REPEATS of the time per call over SAMPLE values, for trike_dtoa, for snprintf "%.17g" and
 * for the printf way to the shortest form (%.15g, %.16g, %.17g until strtod reads it back),
 * on finite random patterns (mostly huge or tiny exponents, where glibc's printf is slowest)
 * and on values of a simulation's range (1e-34..1e2, as bench_print17 writes). Exit status 1 on any failure (the first few are printed).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <trike/dtoa.h>
#include "bench.h"

static uint64_t rng = 88172645463325252ULL;
static uint64_t xorshift(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double from_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

static uint64_t to_bits(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

static int is_nan_bits(uint64_t b)
{
    return (b & 0x7ff0000000000000ULL) == 0x7ff0000000000000ULL && (b & 0x000fffffffffffffULL) != 0;
}

/* significant digits of a decimal string: the mantissa's digits without leading or trailing
 * zeros ("0.00120" -> 2, "100" -> 1, "0" -> 1) */
static int sig_digits(const char *s)
{
    char dig[64];
    int nd = 0;
    for (; *s && *s != 'e' && *s != 'E'; s++)
        if (*s >= '0' && *s <= '9' && nd < (int)sizeof dig)
            dig[nd++] = *s;
    int a = 0, b = nd;
    while (a < b && dig[a] == '0')
        a++;
    while (b > a && dig[b - 1] == '0')
        b--;
    return b > a ? b - a : 1;
}

/* fewest significant digits d (1..17) for which "%.{d-1}e" reads back to v */
static int shortest_printf(double v)
{
    char buf[64];
    for (int d = 1; d < 17; d++) {
        snprintf(buf, sizeof buf, "%.*e", d - 1, v);
        if (to_bits(strtod(buf, NULL)) == to_bits(v))
            return d;
    }
    return 17;
}

static long nfail = 0;
static void fail(const char *what, double v, const char *buf)
{
    if (++nfail <= 10)
        fprintf(stderr, "bench_dtoa: FAIL %s: bits 0x%016llx (%.17g) -> \"%s\"\n", what,
                (unsigned long long)to_bits(v), v, buf);
}

/* every check of one value; shortness only when `shortest` */
static void check(double v, int shortest)
{
    char buf[TRIKE_DTOA_SIZE + 16];
    memset(buf, 'X', sizeof buf);
    size_t len = trike_dtoa(v, buf);
    if (len >= TRIKE_DTOA_SIZE || memchr(buf, '\0', TRIKE_DTOA_SIZE) == NULL) {
        buf[TRIKE_DTOA_SIZE - 1] = '\0';
        fail("not NUL-terminated within TRIKE_DTOA_SIZE", v, buf);
        return;
    }
    if (len != strlen(buf)) {
        fail("returned length is not strlen(buf)", v, buf);
        return;
    }
    if (isnan(v)) {
        if (strcmp(buf, "nan") != 0)
            fail("nan does not print as \"nan\"", v, buf);
        return;
    }
    if (isinf(v)) {
        if (strcmp(buf, v > 0 ? "inf" : "-inf") != 0)
            fail("infinity does not print as \"inf\"/\"-inf\"", v, buf);
        return;
    }
    if (!(buf[0] == '-' || (buf[0] >= '0' && buf[0] <= '9'))) {
        fail("does not start with '-' or a digit", v, buf);
        return;
    }
    char *end;
    double back = strtod(buf, &end);
    if (*end != '\0') {
        fail("strtod does not consume the whole string", v, buf);
        return;
    }
    if (to_bits(back) != to_bits(v)) {
        fail("does not read back exactly", v, buf);
        return;
    }
    /* shorter than the %.{d}e search is fine (a power of two's asymmetric interval can admit
     * a d-digit decimal that is not the nearest one); longer is a failure */
    if (shortest && sig_digits(buf) > shortest_printf(v))
        fail("not the shortest form that reads back", v, buf);
}

static double median_ns(double *t, int r)
{
    sort_times(t, r);
    return t[r / 2];
}

int main(int argc, char **argv)
{
    const long N = argc > 1 ? (long)atof(argv[1]) : 100000000L;
    const long M = argc > 2 ? (long)atof(argv[2]) : 1000000L;
    int R = argc > 3 ? atoi(argv[3]) : 5;
    if (N < 0 || M < 1 || R < 1) {
        fprintf(stderr, "usage: bench_dtoa [N] [SAMPLE] [REPEATS]\n");
        return 2;
    }
    if (R > 64)
        R = 64;

    /* edge values */
    const double edges[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0, 1e23, 5e-324,
                            -5e-324, 1e-323, DBL_MIN, -DBL_MIN, DBL_MAX, -DBL_MAX, DBL_EPSILON,
                            9007199254740992.0, 9007199254740993.0, 123456789012345680.0, 1e21, 1e22,
                            1e-7, 1e-5, 1e15, 1e16, 1e17, 2.2250738585072009e-308, 4.9406564584124654e-324,
                            1.7976931348623157e308, 0.30000000000000004, 100.0, 1e-4, 12345.678,
                            HUGE_VAL, -HUGE_VAL, NAN};
    long nchecked = 0;
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++, nchecked++)
        check(edges[i], 1);
    for (int e = -1074; e <= 1023; e++, nchecked += 2) { /* every power of two and its neighbours */
        double p = ldexp(1.0, e);
        check(p, 1);
        check(nextafter(p, 0.0), 1);
    }
    /* N random patterns */
    double t0 = now();
    long nskip = 0;
    for (long i = 0; i < N; i++) {
        uint64_t b = xorshift();
        if (is_nan_bits(b)) {
            nskip++;
            continue;
        }
        check(from_bits(b), i % 1000 == 0);
        nchecked++;
    }
    double tcheck = now() - t0;
    printf("bench_dtoa: %ld values checked (%ld random bit patterns, %ld NaN patterns skipped, "
           "shortness on every 1000th) in %.1f s: %ld failures\n",
           nchecked, N - nskip, nskip, tcheck, nfail);

    /* timing: finite random patterns, then values like a simulation's output (a mantissa in
     * [-1, 1) times 10^e, e in -34..2, as tests/bench/bench_print17 writes) */
    double *v = malloc((size_t)M * sizeof *v);
    if (!v)
        return 2;
    for (int sample = 0; sample < 2; sample++) {
        for (long i = 0; i < M;) {
            uint64_t b = xorshift();
            if (sample == 0) {
                if ((b & 0x7ff0000000000000ULL) != 0x7ff0000000000000ULL)
                    v[i++] = from_bits(b);
            } else
                v[i++] = ((double)(b >> 11) / 4503599627370496.0 - 1.0) * pow(10.0, (double)((b >> 3) % 37) - 34);
        }
        double tt[64], tp[64], ts[64];
        volatile size_t sink = 0;
        char buf[64];
        for (int r = 0; r < R; r++) {
            size_t acc = 0;
            t0 = now();
            for (long i = 0; i < M; i++)
                acc += trike_dtoa(v[i], buf) + (unsigned char)buf[1];
            tt[r] = (now() - t0) / (double)M * 1e9;
            t0 = now();
            for (long i = 0; i < M; i++)
                acc += (size_t)snprintf(buf, sizeof buf, "%.17g", v[i]) + (unsigned char)buf[1];
            tp[r] = (now() - t0) / (double)M * 1e9;
            t0 = now();
            for (long i = 0; i < M; i++) {
                int p = 15, n;
                do
                    n = snprintf(buf, sizeof buf, "%.*g", p, v[i]);
                while (p++ < 17 && to_bits(strtod(buf, NULL)) != to_bits(v[i]));
                acc += (size_t)n + (unsigned char)buf[1];
            }
            ts[r] = (now() - t0) / (double)M * 1e9;
            sink += acc;
        }
        (void)sink;
        double mt = median_ns(tt, R), mp = median_ns(tp, R), ms = median_ns(ts, R);
        printf("%s (%ld values, median of %d):\n", sample == 0 ? "random bit patterns" : "values 1e-34..1e2 (a simulation's range)", M, R);
        printf("  trike_dtoa:                       %8.1f ns/call\n", mt);
        printf("  snprintf %%.17g:                   %8.1f ns/call  (%.2fx trike_dtoa)\n", mp, mp / mt);
        printf("  snprintf %%.15g/16g/17g + strtod:  %8.1f ns/call  (%.2fx trike_dtoa)\n", ms, ms / mt);
    }
    printf("failures: %ld\n", nfail);
    free(v);
    return nfail ? 1 : 0;
}
