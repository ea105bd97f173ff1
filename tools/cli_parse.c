/* Parsers for command-line values: speeds with units, speed lists and ranges (cli_parse.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "cli_parse.h"
#include "trike/status.h"

/* A speed's number and its unit's factor to m/s; *has_unit tells whether a unit was written
 * (a bare number is m/s unless the range or list it is in names a unit once, cli_parse_speeds). */
static int speed_parts(const char *s, double *v, double *f, int *has_unit)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || !isfinite(*v)) /* an overflow is inf; a subnormal (ERANGE too) is a number */
        return TRIKE_EINVAL;
    while (isspace((unsigned char)*end))
        end++;
    *has_unit = *end != '\0';
    if (*end == '\0' || !strcasecmp(end, "m/s") || !strcasecmp(end, "mps"))
        *f = 1.0;
    else if (!strcasecmp(end, "km/h") || !strcasecmp(end, "kph") || !strcasecmp(end, "kmh"))
        *f = 1.0 / 3.6;
    else if (!strcasecmp(end, "mph"))
        *f = 0.44704; /* exact: 1609.344 m / 3600 s */
    else
        return TRIKE_EINVAL;
    return TRIKE_OK;
}

int cli_parse_speed(const char *s, double *u)
{
    double v, f;
    int unit;
    if (speed_parts(s, &v, &f, &unit))
        return TRIKE_EINVAL;
    *u = v * f;
    return TRIKE_OK;
}

/* Copies s (1..4096 characters) into buf and splits "a:b:k" there; returns 1 for a range
 * (*mid and *last point at b and k), 0 for a list, -1 for an empty or too long text or a
 * malformed range such as "a:b" or "a:b:k:l". */
static int split_range(const char *s, char buf[4097], char **mid, char **last)
{
    size_t len = strlen(s);
    if (len == 0 || len > 4096)
        return -1;
    memcpy(buf, s, len + 1);
    char *c1 = strchr(buf, ':');
    if (!c1)
        return 0;
    char *c2 = strchr(c1 + 1, ':');
    if (!c2 || strchr(c2 + 1, ':'))
        return -1;
    *c1 = *c2 = '\0';
    *mid = c1 + 1;
    *last = c2 + 1;
    return 1;
}

/* The count of a range: a whole number in [1, max], with 1 only for a == b. */
static int parse_count(const char *s, long max, double a, double b, long *k)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < 1 || v > max || (v == 1 && a != b))
        return TRIKE_EINVAL;
    *k = v;
    return TRIKE_OK;
}

/* A comma-separated list, each item read by one() and multiplied by scale. An empty item
 * ("1,,2") is an error. */
static int parse_list(char *buf, int (*one)(const char *, double *), double scale, double **out,
                      int *n)
{
    int count = 1;
    for (const char *p = buf; *p; p++)
        count += *p == ',';
    double *v = malloc((size_t)count * sizeof(double));
    if (!v)
        return TRIKE_ENOMEM;
    int k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (one(tok, &v[k]) != TRIKE_OK) {
            free(v);
            return TRIKE_EINVAL;
        }
        v[k] *= scale;
        if (!isfinite(v[k])) { /* 1e308 Hz is no finite rad/s */
            free(v);
            return TRIKE_EINVAL;
        }
        k++;
    }
    if (k != count) {
        free(v);
        return TRIKE_EINVAL;
    }
    *out = v;
    *n = k;
    return TRIKE_OK;
}

/* A speed list "10,20,30km/h": a unit written on the last item only is the whole list's, as
 * on a range; an item with its own unit keeps it. */
static int parse_speed_list(char *buf, double **out, int *n)
{
    const char *lastc = strrchr(buf, ',');
    double v, f_last = 1.0;
    int unit = 0;
    if (!lastc || speed_parts(lastc + 1, &v, &f_last, &unit) != TRIKE_OK || !unit)
        return parse_list(buf, cli_parse_speed, 1.0, out, n);
    char copy[4097]; /* parse_list splits buf in place */
    memcpy(copy, buf, strlen(buf) + 1);
    int r = parse_list(buf, cli_parse_speed, 1.0, out, n);
    if (r)
        return r;
    char *save = NULL;
    int k = 0;
    for (char *tok = strtok_r(copy, ",", &save); tok && k < *n; tok = strtok_r(NULL, ",", &save), k++) {
        double f;
        if (speed_parts(tok, &v, &f, &unit) == TRIKE_OK && !unit)
            (*out)[k] = v * f_last; /* a bare item takes the last item's unit */
    }
    return TRIKE_OK;
}

/* A frequency list item: a finite number >= 0, surrounding blanks allowed. */
static int parse_freq(const char *s, double *f)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (isspace((unsigned char)*end))
        end++;
    if (end == s || *end || errno || !isfinite(v) || v < 0.0)
        return TRIKE_EINVAL;
    *f = v;
    return TRIKE_OK;
}

int cli_parse_speeds(const char *s, double **out, int *n)
{
    *out = NULL;
    *n = 0;
    char buf[4097], *mid, *last;
    int r = split_range(s, buf, &mid, &last);
    if (r < 0)
        return TRIKE_EINVAL;
    if (r == 0)
        return parse_speed_list(buf, out, n);
    double a, b, fa, fb;
    int ua, ub;
    long k;
    if (speed_parts(buf, &a, &fa, &ua) || speed_parts(mid, &b, &fb, &ub))
        return TRIKE_EINVAL;
    /* a unit written once is the range's: 10:50km/h:5 is 10 to 50 km/h (it was 10 m/s to 50 km/h) */
    if (ua != ub)
        fa = fb = ua ? fa : fb;
    a *= fa;
    b *= fb;
    if (!isfinite(a) || !isfinite(b) || parse_count(last, CLI_MAX_SPEEDS, a, b, &k))
        return TRIKE_EINVAL;
    double *u = malloc((size_t)k * sizeof(double));
    if (!u)
        return TRIKE_ENOMEM;
    /* a + (b - a) t, or where b - a overflows (-1e308:1e308) a (1 - t) + b t */
    const int wide = !isfinite(b - a);
    for (long i = 0; i < k; i++) {
        const double t = (double)i / (double)(k - 1);
        u[i] = k == 1 ? a : wide ? a * (1.0 - t) + b * t : a + (b - a) * t;
    }
    u[k - 1] = b; /* exact end point */
    *out = u;
    *n = (int)k;
    return TRIKE_OK;
}

int cli_parse_freqs(const char *s, int rad, double **out, int *n)
{
    *out = NULL;
    *n = 0;
    const double f = rad ? 1.0 : (2.0 * M_PI);
    char buf[4097], *mid, *last;
    int r = split_range(s, buf, &mid, &last);
    if (r < 0)
        return TRIKE_EINVAL;
    if (r == 0)
        return parse_list(buf, parse_freq, f, out, n);
    double a, b;
    long k;
    if (parse_freq(buf, &a) || parse_freq(mid, &b) || !(a > 0.0) || !(b > 0.0) || !isfinite(f * a) ||
        !isfinite(f * b) || parse_count(last, CLI_MAX_FREQS, a, b, &k))
        return TRIKE_EINVAL;
    double *w = malloc((size_t)k * sizeof(double));
    if (!w)
        return TRIKE_ENOMEM;
    double la = log10(a), lb = log10(b);
    for (long i = 0; i < k; i++)
        w[i] = f * (k == 1 ? a : pow(10.0, la + (lb - la) * (double)i / (double)(k - 1)));
    w[0] = f * a;
    w[k - 1] = f * b;
    *out = w;
    *n = (int)k;
    return TRIKE_OK;
}
