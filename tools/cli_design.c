/* The design commands' shared options (tools/cli_design.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli_design.h"

int cli_parse_param(const char *s, int need_range, trike_design_param *p)
{
    memset(p, 0, sizeof *p);
    const char *eq = strchr(s, '=');
    const size_t klen = eq ? (size_t)(eq - s) : strlen(s);
    if (klen == 0 || klen >= sizeof p->key || (need_range && !eq))
        return cli_fail("--param '%s': expected KEY=LO:HI%s", s, need_range ? "" : " or KEY");
    memcpy(p->key, s, klen);
    p->key[klen] = '\0';
    if (!eq)
        return -1;
    char *end;
    p->lo = strtod(eq + 1, &end);
    if (end == eq + 1 || *end != ':' || !isfinite(p->lo))
        return cli_fail("--param '%s': expected KEY=LO:HI (two numbers)", s);
    const char *b = end + 1;
    p->hi = strtod(b, &end);
    if (end == b || *end || !isfinite(p->hi))
        return cli_fail("--param '%s': expected KEY=LO:HI (two numbers)", s);
    if (!(p->lo < p->hi))
        return cli_fail("--param '%s': LO must be below HI", s);
    if (!isfinite(p->hi - p->lo))
        return cli_fail("--param '%s': the range is wider than a double holds", s);
    p->has_range = 1;
    return -1;
}

/* one end of a window: a speed with its unit, or without one (then *unitless) */
static int window_end(const char *s, size_t n, double *u, int *unitless)
{
    char buf[128];
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end;
    strtod(buf, &end);
    *unitless = *end == '\0';
    return cli_parse_speed(buf, u) == TRIKE_OK ? 0 : -1;
}

int cli_window(const cli_opts *o, const trike_model *model, double *umin, double *umax, int *n)
{
    double unom = 0.0;
    const int has = trike_model_speed(model, &unom);
    *umin = has && unom > 0 ? 0.5 * unom : 1.0;
    *umax = has && unom > 0 ? 2.0 * unom : 20.0;
    if (o->speed) {
        /* A:B or A:B:N, each part non-empty; a unit on one end only is the window's (as for
           ranges: 10km/h:60 and 10:60km/h are both 10 to 60 km/h) */
        const char *s = o->speed, *c1 = strchr(s, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        const char *bad = "--speed '%s': expected a window A:B or A:B:N (8:20, 10km/h:60km/h:200)";
        double a, b;
        int ua, ub;
        if (!c1 || (c2 && strchr(c2 + 1, ':')) || window_end(s, (size_t)(c1 - s), &a, &ua) ||
            window_end(c1 + 1, c2 ? (size_t)(c2 - c1 - 1) : strlen(c1 + 1), &b, &ub))
            return cli_fail(bad, o->speed);
        if (ua != ub) { /* the unit written once, read on the other end too */
            char buf[160];
            const char *unit_end = ua ? c1 + 1 : s;
            const size_t ul = ua ? (c2 ? (size_t)(c2 - c1 - 1) : strlen(c1 + 1)) : (size_t)(c1 - s);
            char *e;
            char tmp[128];
            snprintf(tmp, sizeof tmp, "%.*s", (int)ul, unit_end);
            strtod(tmp, &e); /* e: the unit */
            const char *num = ua ? s : c1 + 1;
            const size_t nl = ua ? (size_t)(c1 - s) : (c2 ? (size_t)(c2 - c1 - 1) : strlen(c1 + 1));
            snprintf(buf, sizeof buf, "%.*s%s", (int)nl, num, e);
            if (cli_parse_speed(buf, ua ? &a : &b) != TRIKE_OK)
                return cli_fail(bad, o->speed);
        }
        if (c2) {
            char *end;
            const long k = strtol(c2 + 1, &end, 10);
            if (!c2[1] || *end || k < 2 || k > 2000)
                return cli_fail("--speed '%s': N (the speeds of each sweep of the window) must be 2..2000", o->speed);
            *n = (int)k;
        }
        if (!(a >= 0.0 && b > a) || !isfinite(b))
            return cli_fail("--speed '%s': the window needs 0 <= A < B", o->speed);
        if (b - a < 1e-9 * b)
            return cli_fail("--speed '%s': the window is narrower than 1e-9 of its speeds", o->speed);
        *umin = a;
        *umax = b;
    }
    if (*umin == 0.0 && trike_model_needs_speed(model))
        return cli_fail("--speed: the model has negative powers of speed: the window must start above 0 m/s");
    return -1;
}
