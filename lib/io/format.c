/* Number formatting shared by the writers (io/format.h). */
#include <math.h>
#include <stdio.h>
#include "io/format.h"

void trike_fmt_num(char *buf, size_t size, double v, int digits)
{
    if (isinf(v))
        snprintf(buf, size, "%s", v > 0 ? "inf" : "-inf");
    else if (isnan(v))
        snprintf(buf, size, "-");
    else
        snprintf(buf, size, "%.*g", digits, v == 0.0 ? 0.0 : v);
}
