/* Parsers for command-line values: speeds with units, speed lists and ranges (trike/io.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "trike/io.h"

int trike_parse_speed(const char *s, double *u)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(v))
        return TRIKE_EINVAL;
    while (isspace((unsigned char)*end))
        end++;
    double f;
    if (*end == '\0' || !strcasecmp(end, "m/s") || !strcasecmp(end, "mps"))
        f = 1.0;
    else if (!strcasecmp(end, "km/h") || !strcasecmp(end, "kph") || !strcasecmp(end, "kmh"))
        f = 1.0 / 3.6;
    else if (!strcasecmp(end, "mph"))
        f = 0.44704; /* exact: 1609.344 m / 3600 s */
    else
        return TRIKE_EINVAL;
    *u = v * f;
    return TRIKE_OK;
}

int trike_parse_speeds(const char *s, double **out, int *n)
{
    *out = NULL;
    *n = 0;
    size_t len = strlen(s);
    if (len == 0 || len > 4096)
        return TRIKE_EINVAL;
    char buf[4097];
    memcpy(buf, s, len + 1);
    char *c1 = strchr(buf, ':');
    if (c1) {
        char *c2 = strchr(c1 + 1, ':');
        if (!c2 || strchr(c2 + 1, ':'))
            return TRIKE_EINVAL;
        *c1 = *c2 = '\0';
        double a, b;
        char *end;
        errno = 0;
        long k = strtol(c2 + 1, &end, 10);
        if (trike_parse_speed(buf, &a) || trike_parse_speed(c1 + 1, &b) || *end || end == c2 + 1 ||
            errno || k < 1 || k > 100000000)
            return TRIKE_EINVAL;
        if (k == 1 && a != b)
            return TRIKE_EINVAL;
        double *u = malloc((size_t)k * sizeof(double));
        if (!u)
            return TRIKE_ENOMEM;
        for (long i = 0; i < k; i++)
            u[i] = k == 1 ? a : a + (b - a) * (double)i / (double)(k - 1);
        if (k > 1)
            u[k - 1] = b; /* exact end point */
        *out = u;
        *n = (int)k;
        return TRIKE_OK;
    }
    int count = 1;
    for (const char *p = buf; *p; p++)
        count += *p == ',';
    double *u = malloc((size_t)count * sizeof(double));
    if (!u)
        return TRIKE_ENOMEM;
    int k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (isspace((unsigned char)*tok))
            tok++;
        if (trike_parse_speed(tok, &u[k]) != TRIKE_OK) {
            free(u);
            return TRIKE_EINVAL;
        }
        k++;
    }
    if (k != count) { /* an empty item such as "1,,2" */
        free(u);
        return TRIKE_EINVAL;
    }
    *out = u;
    *n = k;
    return TRIKE_OK;
}

int trike_parse_freqs(const char *s, int rad, double **out, int *n)
{
    *out = NULL;
    *n = 0;
    size_t len = strlen(s);
    if (len == 0 || len > 4096)
        return TRIKE_EINVAL;
    const double f = rad ? 1.0 : 6.283185307179586476925286766559;
    char buf[4097];
    memcpy(buf, s, len + 1);
    char *c1 = strchr(buf, ':');
    if (c1) {
        char *c2 = strchr(c1 + 1, ':');
        if (!c2 || strchr(c2 + 1, ':'))
            return TRIKE_EINVAL;
        *c1 = *c2 = '\0';
        char *e1, *e2, *e3;
        errno = 0;
        double a = strtod(buf, &e1), b = strtod(c1 + 1, &e2);
        long k = strtol(c2 + 1, &e3, 10);
        if (*e1 || *e2 || *e3 || e1 == buf || e2 == c1 + 1 || e3 == c2 + 1 || errno ||
            !(a > 0.0) || !(b > 0.0) || !isfinite(a) || !isfinite(b) || k < 1 || k > 10000000 ||
            (k == 1 && a != b))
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
    int count = 1;
    for (const char *p = buf; *p; p++)
        count += *p == ',';
    double *w = malloc((size_t)count * sizeof(double));
    if (!w)
        return TRIKE_ENOMEM;
    int k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *end;
        errno = 0;
        double v = strtod(tok, &end);
        while (isspace((unsigned char)*end))
            end++;
        if (end == tok || *end || errno || !isfinite(v) || v < 0.0) {
            free(w);
            return TRIKE_EINVAL;
        }
        w[k++] = f * v;
    }
    if (k != count) {
        free(w);
        return TRIKE_EINVAL;
    }
    *out = w;
    *n = k;
    return TRIKE_OK;
}
