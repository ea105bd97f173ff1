/* The shortest round-trip formatter (trike/dtoa.h) against strtod and C's own %.Ne/%.Ng:
 * every text reads back to the same bits, no text with one digit less reads back, the digits
 * are the closest of their length, and the layout is the %g one trike printed before. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

static uint64_t rng = 0x9E3779B97F4A7C15ULL;
static uint64_t next(void) /* xorshift64 */
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double of_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

static uint64_t bits_of(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* significant digits of the text: from the first to the last non-zero mantissa digit */
static int sig_digits(const char *s)
{
    int n = 0, upto = 0;
    for (; *s && *s != 'e'; s++)
        if (*s >= '1' && *s <= '9')
            upto = ++n;
        else if (*s == '0' && n)
            n++;
    return upto ? upto : 1;
}

/* the text reads back exactly; with `shortest`, C's correctly rounded forms with one digit
 * less do not, and the one with as many digits is the same decimal where it reads back */
static void check(double v, int shortest)
{
    char buf[TRIKE_DTOA_SIZE], c[64];
    size_t n = trike_dtoa(v, buf);
    assert_int_equal(n, strlen(buf));
    assert_true(n < TRIKE_DTOA_SIZE);
    if (bits_of(strtod(buf, NULL)) != bits_of(v))
        fail_msg("%a printed as %s reads back as %a", v, buf, strtod(buf, NULL));
    if (!shortest || v == 0.0)
        return;
    const int d = sig_digits(buf);
    if (d > 1) {
        snprintf(c, sizeof c, "%.*e", d - 2, v);
        if (strtod(c, NULL) == v)
            fail_msg("%a printed as %s, but %s has fewer digits", v, buf, c);
    }
    snprintf(c, sizeof c, "%.*e", d - 1, v);
    if (strtod(c, NULL) == v && strtod(c, NULL) == strtod(buf, NULL)) {
        /* same digits: compare the decimals as C prints them */
        char mine[64];
        snprintf(mine, sizeof mine, "%.*e", d - 1, strtod(buf, NULL));
        if (strcmp(mine, c))
            fail_msg("%a printed as %s, but %s is closer", v, buf, c);
    }
}

static void test_random_bits(void **state)
{
    (void)state;
    long done = 0;
    for (long i = 0; i < 1000000; i++) {
        const double v = of_bits(next());
        if (isnan(v))
            continue;
        check(v, i % 10 == 0);
        done++;
    }
    assert_true(done > 990000);
}

static void test_special(void **state)
{
    (void)state;
    char buf[TRIKE_DTOA_SIZE];
    static const struct {
        double v;
        const char *s;
    } cases[] = {
        {0.0, "0"}, {-0.0, "-0"}, {1.0, "1"}, {-1.0, "-1"}, {0.1, "0.1"}, {0.3, "0.3"},
        {0.1 + 0.2, "0.30000000000000004"}, /* 17 digits */
        {2.0 / 3.0, "0.6666666666666666"},  /* 16 digits */
        {1e-5, "1e-05"}, {1e-4, "0.0001"}, {1e15, "1e+15"}, {1e14, "100000000000000"},
        {123456789012345.0, "123456789012345"}, {1234567890123456.0, "1234567890123456"},
        {12345678901234567.0, "12345678901234568"}, {1e22, "1e+22"}, {1e23, "1e+23"},
        {9007199254740993.0, "9007199254740992"}, {DBL_MAX, "1.7976931348623157e+308"},
        {DBL_MIN, "2.2250738585072014e-308"}, {DBL_TRUE_MIN, "5e-324"}, {2 * DBL_TRUE_MIN, "1e-323"},
        {3 * DBL_TRUE_MIN, "1.5e-323"}, {-DBL_MAX, "-1.7976931348623157e+308"}, {1e-300, "1e-300"},
        {5e-310, "5e-310"}, {INFINITY, "inf"}, {-INFINITY, "-inf"}, {NAN, "nan"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        trike_dtoa(cases[i].v, buf);
        if (strcmp(buf, cases[i].s))
            fail_msg("%a: %s, expected %s", cases[i].v, buf, cases[i].s);
    }
    /* every power of ten, every power of two (the binade bottoms, where the interval below
     * is half as wide), each binade's top, and the subnormals near 0 and near DBL_MIN */
    for (int e = -323; e <= 308; e++) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", e);
        check(strtod(s, NULL), 1);
    }
    for (int e = -1074; e <= 1023; e++) {
        check(ldexp(1.0, e), 1);
        check(nextafter(ldexp(1.0, e), 0.0), 1);
        check(nextafter(ldexp(1.0, e), INFINITY), 1);
    }
    for (uint64_t b = 1; b < 5000; b++) {
        check(of_bits(b), 1);
        check(of_bits(0x0010000000000000ULL - b), 1);
    }
}

/* the %g layout of the writers before this formatter: the shortest of %.15g, %.16g, %.17g
 * that reads back. The two agree for normal numbers; for subnormals %.15g can have more
 * digits than needed, and then trike_dtoa is shorter. */
static void test_layout_as_before(void **state)
{
    (void)state;
    char buf[TRIKE_DTOA_SIZE], old[40];
    for (long i = 0; i < 300000; i++) {
        /* values over the decades the writers see, and random bit patterns */
        double v = i % 2 ? of_bits(next()) : (double)(next() >> 11) * 0x1p-53 * pow(10.0, (int)(next() % 40) - 20);
        if (!isfinite(v))
            continue;
        trike_dtoa(v, buf);
        for (int d = 15; d <= 17; d++) {
            snprintf(old, sizeof old, "%.*g", d, v);
            if (strtod(old, NULL) == v)
                break;
        }
        if (fabs(v) >= DBL_MIN || v == 0.0) {
            if (strcmp(buf, old))
                fail_msg("%a: %s, before %s", v, buf, old);
        } else {
            assert_true(strlen(buf) <= strlen(old));
        }
    }
}

static void test_decimal(void **state)
{
    (void)state;
    unsigned long long f;
    int e, neg;
    assert_int_equal(trike_dtoa_decimal(-1250.0, &f, &e, &neg), 0);
    assert_true(f == 125 && e == 1 && neg == 1);
    assert_int_equal(trike_dtoa_decimal(0.0, &f, &e, &neg), 0);
    assert_true(f == 0 && e == 0 && neg == 0);
    assert_int_equal(trike_dtoa_decimal(INFINITY, &f, &e, &neg), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_bits),
        cmocka_unit_test(test_special),
        cmocka_unit_test(test_layout_as_before),
        cmocka_unit_test(test_decimal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
