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
    p->has_range = 1;
    return -1;
}

int cli_window(const cli_opts *o, const trike_model *model, double *umin, double *umax, int *n)
{
    double unom = 0.0;
    const int has = trike_model_speed(model, &unom);
    *umin = has && unom > 0 ? 0.5 * unom : 1.0;
    *umax = has && unom > 0 ? 2.0 * unom : 20.0;
    if (o->speed) {
        char buf[256], *parts[3];
        int np = 0;
        if (strlen(o->speed) >= sizeof buf)
            return cli_fail("--speed '%.40s...': too long", o->speed);
        snprintf(buf, sizeof buf, "%s", o->speed);
        char *save = NULL;
        for (char *t = strtok_r(buf, ":", &save); t && np < 3; t = strtok_r(NULL, ":", &save))
            parts[np++] = t;
        double a, b;
        if (np < 2 || strtok_r(NULL, ":", &save) || cli_parse_speed(parts[0], &a) || cli_parse_speed(parts[1], &b))
            return cli_fail("--speed '%s': expected a window A:B or A:B:N (8:20, 10km/h:60km/h:200)", o->speed);
        /* a unit on one end only is the window's (as for ranges) */
        const char *ua = parts[0] + strspn(parts[0], "0123456789.eE+- "),
                   *ub = parts[1] + strspn(parts[1], "0123456789.eE+- ");
        if (!*ua && *ub && cli_parse_speed(parts[0], &a) == 0) {
            char withu[128];
            snprintf(withu, sizeof withu, "%s%s", parts[0], ub);
            cli_parse_speed(withu, &a);
        }
        if (np == 3) {
            char *end;
            const long k = strtol(parts[2], &end, 10);
            if (*end || k < 2 || k > 100000)
                return cli_fail("--speed '%s': N must be 2..100000", o->speed);
            *n = (int)k;
        }
        if (!(a >= 0.0 && b > a) || !isfinite(b))
            return cli_fail("--speed '%s': the window needs 0 <= A < B", o->speed);
        *umin = a;
        *umax = b;
    }
    if (*umin == 0.0 && trike_model_needs_speed(model))
        return cli_fail("--speed: the model has negative powers of speed: the window must start above 0 m/s");
    return -1;
}
