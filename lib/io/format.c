/* Number formatting shared by the writers (io/format.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "io/format.h"
#include "trike/dtoa.h"

void trike_fmt_num(char *buf, size_t size, double v, int digits)
{
    if (isinf(v))
        snprintf(buf, size, "%s", v > 0 ? "inf" : "-inf");
    else if (isnan(v))
        snprintf(buf, size, "-");
    else if (digits >= TRIKE_FMT_EXACT) {
        char d[TRIKE_DTOA_SIZE];
        size_t n = trike_dtoa(v == 0.0 ? 0.0 : v, d);
        if (size) {
            n = n < size - 1 ? n : size - 1;
            memcpy(buf, d, n);
            buf[n] = '\0';
        }
    } else
        snprintf(buf, size, "%.*g", digits, v == 0.0 ? 0.0 : v);
}

size_t trike_fmt_exact(char *buf, double v)
{
    if (isnan(v)) {
        memcpy(buf, "-", 2);
        return 1;
    }
    return trike_dtoa(v == 0.0 ? 0.0 : v, buf); /* "inf", "-inf" as trike_fmt_num */
}
