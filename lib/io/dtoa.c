/* Shortest round-trip decimal of a double by Schubfach (trike/dtoa.h).
 *
 * R. Giulietti, "The Schubfach way to render doubles", 2020 (revised 2022); section numbers
 * below are the paper's. For v = c 2^q (c the integer significand, q the exponent) the
 * rounding interval R_v is [v - 2^(q-1), v + 2^(q-1)] (a quarter below at the bottom of a
 * binade), inclusive when c is even (round-half-even input). With k = floor(log10(2^q))
 * (floor(log10(3/4 2^q)) for the irregular binade bottom) the decimals s 10^k and (s + 1) 10^k,
 * s = floor(v 10^-k), bracket v, and at most one decimal of the next longer step 10^(k+1) lies
 * in R_v (its width 2^q < 10^(k+1)). The algorithm tries that one-digit-shorter candidate
 * first, then s or s + 1 (closest to v, ties even). The scaled values 4 v 10^-k and the
 * interval ends are computed as round-to-odd products of the 126-bit g ~ 10^-k 2^-r with
 * 4 c 2^h, which the paper proves exact enough to decide every comparison (section 9.9).
 * Trailing zeros of the chosen digits are then removed, which gives the shortest decimal
 * (section 8: if a shorter one exists, the shorter candidate found is a multiple of it). */
#include <string.h>
#include "trike/dtoa.h"
#include "io/dtoa_table.h"

#define P 53              /* precision of double */
#define Q_MIN (-1074)     /* exponent of the smallest subnormal */
#define C_MIN (1ULL << 52) /* smallest normal significand */

/* floor(log10(2^e)), floor(log10(3/4 2^e)), floor(log2(10^e)) for |e| <= 1700, by fixed-point
 * multiplication (paper section 9.4; arithmetic right shifts, as gcc and clang do). */
static int flog10pow2(int e) { return (int)(((long long)e * 661971961083LL) >> 41); }
static int flog10_3q_pow2(int e) { return (int)(((long long)e * 661971961083LL - 274743187321LL) >> 41); }
static int flog2pow10(int e) { return (int)(((long long)e * 913124641741LL) >> 38); }

static unsigned long long mulhi(unsigned long long a, unsigned long long b)
{
    return (unsigned long long)(((unsigned __int128)a * b) >> 64);
}

/* round-to-odd of cp g 2^-127, g = g1 2^63 + g0 (paper figure 8): the integer part, with its
 * lowest bit set when the discarded fraction is not zero */
static unsigned long long rop(unsigned long long g1, unsigned long long g0, unsigned long long cp)
{
    const unsigned long long x1 = mulhi(g0, cp);
    const unsigned __int128 y = (unsigned __int128)g1 * cp;
    const unsigned long long y0 = (unsigned long long)y, y1 = (unsigned long long)(y >> 64);
    const unsigned long long z = (y0 >> 1) + x1;
    const unsigned long long vbp = y1 + (z >> 63);
    return vbp | (((z & ((1ULL << 63) - 1)) + ((1ULL << 63) - 1)) >> 63);
}

/* v = c 2^q: the digits f and exponent e of v's shortest decimal f 10^e (trailing zeros in f
 * are removed by the caller); dk shifts the exponent for the scaled tiny subnormals */
static void schubfach(int q, unsigned long long c, int dk, unsigned long long *f, int *e)
{
    const unsigned long long out = c & 1; /* an even c: the interval's ends belong to it */
    const unsigned long long cb = c << 2, cbr = cb + 2;
    unsigned long long cbl;
    int k;
    if (c != C_MIN || q == Q_MIN) {
        cbl = cb - 2; /* regular spacing: neighbours 2^q away on both sides */
        k = flog10pow2(q);
    } else {
        cbl = cb - 1; /* at a binade's bottom the neighbour below is 2^(q-1) away */
        k = flog10_3q_pow2(q);
    }
    const int h = q + flog2pow10(-k) + 2; /* 1..4: aligns 4 c 2^q 10^-k with g's scale */
    const unsigned long long *g = trike_dtoa_g[k - TRIKE_DTOA_K_MIN];
    const unsigned long long vb = rop(g[0], g[1], cb << h);
    const unsigned long long vbl = rop(g[0], g[1], cbl << h), vbr = rop(g[0], g[1], cbr << h);
    const unsigned long long s = vb >> 2;
    if (s >= 10) {
        /* the one-digit-shorter candidates u' = 10 floor(s / 10) and w' = u' + 10. (The paper
         * asks s >= 100, for Java's rule of two digits at least; s >= 10 is where u' is a
         * decimal at all, and R_v, narrower than 10^(k+1), still holds one of them at most.) */
        const unsigned long long sp10 = 10 * (s / 10), tp10 = sp10 + 10;
        const int upin = vbl + out <= sp10 << 2, wpin = (tp10 << 2) + out <= vbr;
        if (upin != wpin) {
            *f = upin ? sp10 : tp10;
            *e = k;
            return;
        }
    }
    const unsigned long long t = s + 1;
    const int uin = vbl + out <= s << 2, win = (t << 2) + out <= vbr;
    *e = k + dk;
    if (uin != win) {
        *f = uin ? s : t;
        return;
    }
    /* both in R_v: the closer to v; a tie goes to the even one */
    const long long cmp = (long long)(vb - ((s + t) << 1));
    *f = cmp < 0 || (cmp == 0 && (s & 1) == 0) ? s : t;
}

int trike_dtoa_decimal(double v, unsigned long long *digits, int *exp10, int *neg)
{
    unsigned long long bits;
    memcpy(&bits, &v, sizeof bits);
    *neg = (int)(bits >> 63);
    *digits = 0;
    *exp10 = 0;
    const unsigned long long t = bits & (C_MIN - 1);
    const int bq = (int)(bits >> (P - 1)) & 0x7FF;
    if (bq == 0x7FF)
        return -1;
    unsigned long long f;
    int e;
    if (bq == 0 && t == 0)
        return 0;
    if (bq != 0) {
        const int mq = -Q_MIN + 1 - bq; /* -q */
        const unsigned long long c = C_MIN | t;
        if (mq > 0 && mq < P && ((c >> mq) << mq) == c) {
            f = c >> mq; /* an integer below 2^53: its own shortest decimal */
            e = 0;
        } else {
            schubfach(-mq, c, 0, &f, &e);
        }
    } else if (t < 3) {
        /* c = 1, 2: R_v is as wide as v, several one-digit decimals lie in it and the method's
         * premise fails (paper section 9.10 scales c by 10 and keeps two digits); the closest
         * one-digit decimals are 5e-324 (R_v = [2.47, 7.41] 1e-324) and 1e-323 ([7.41, 12.4]) */
        f = t == 1 ? 5 : 1;
        e = t == 1 ? -324 : -323;
    } else {
        schubfach(Q_MIN, t, 0, &f, &e);
    }
    while (f % 10 == 0) { /* f > 0 here */
        f /= 10;
        e++;
    }
    *digits = f;
    *exp10 = e;
    return 0;
}

static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                            "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                            "8081828384858687888990919293949596979899";

/* the number of decimal digits of f (0 < f < 10^19): t = floor(log10 2^bits) by 1233 / 4096
   ~ log10 2 is the count or one short of it */
static int ndigits(unsigned long long f)
{
    static const unsigned long long p10[] = {1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL,
                                             10000000ULL, 100000000ULL, 1000000000ULL, 10000000000ULL,
                                             100000000000ULL, 1000000000000ULL, 10000000000000ULL,
                                             100000000000000ULL, 1000000000000000ULL,
                                             10000000000000000ULL, 100000000000000000ULL,
                                             1000000000000000000ULL, 10000000000000000000ULL};
    const int t = ((64 - __builtin_clzll(f)) * 1233) >> 12; /* 19 for f >= 2^63 */
    return t + (f >= p10[t]);
}

/* the nd decimal digits of f into dst[0..nd), two at a time from the end */
static void put_digits(unsigned long long f, char *dst, int nd)
{
    char *p = dst + nd;
    while (f >= 100) {
        const unsigned r = (unsigned)(f % 100);
        f /= 100;
        p -= 2;
        memcpy(p, pairs + 2 * r, 2);
    }
    if (f >= 10) {
        p -= 2;
        memcpy(p, pairs + 2 * f, 2);
    } else {
        *--p = (char)('0' + f);
    }
}

size_t trike_dtoa(double v, char *buf)
{
    unsigned long long f;
    int e, neg;
    if (trike_dtoa_decimal(v, &f, &e, &neg) < 0) {
        const char *s = v != v ? "nan" : neg ? "-inf" : "inf";
        const size_t n = strlen(s);
        memcpy(buf, s, n + 1);
        return n;
    }
    char *p = buf;
    if (neg)
        *p++ = '-';
    if (f == 0) {
        memcpy(p, "0", 2);
        return (size_t)(p - buf) + 1;
    }
    const int nd = ndigits(f);
    const int x = e + nd - 1; /* decimal exponent of the first digit */
    const int prec = nd > 15 ? nd : 15;
    if (x < -4 || x >= prec) { /* d.ddde+XX: the digits one place on, the first moved before the point */
        put_digits(f, p + 1, nd);
        p[0] = p[1];
        if (nd > 1) {
            p[1] = '.';
            p += nd + 1;
        } else {
            p += 1;
        }
        *p++ = 'e';
        *p++ = x < 0 ? '-' : '+';
        const int ax = x < 0 ? -x : x;
        if (ax >= 100)
            *p++ = (char)('0' + ax / 100);
        memcpy(p, pairs + 2 * (ax % 100), 2);
        p += 2;
    } else if (x < 0) { /* 0.000ddd */
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -x - 1; i++)
            *p++ = '0';
        put_digits(f, p, nd);
        p += nd;
    } else if (nd <= x + 1) { /* an integer: ddd000 */
        put_digits(f, p, nd);
        p += nd;
        for (int i = nd; i <= x; i++)
            *p++ = '0';
    } else { /* ddd.ddd: the digits after the point moved one place on */
        put_digits(f, p, nd);
        for (int i = nd; i > x + 1; i--) /* at most 16 bytes: a loop, not a call */
            p[i] = p[i - 1];
        p[x + 1] = '.';
        p += nd + 1;
    }
    *p = '\0';
    return (size_t)(p - buf);
}
