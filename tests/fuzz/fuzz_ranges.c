/* The range parsers: a speed ("8.33", "30km/h"), a speed list or range, frequencies in Hz and
 * in rad/s. What they accept is finite, and a frequency is not negative (0 is the static
 * gain, in a list). */
#include <math.h>
#include <string.h>
#include "fuzz.h"
#include "cli_parse.h"
#include "trike/trike.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 4096)
        return 0;
    char s[4097];
    memcpy(s, data, size);
    s[size] = '\0';
    double u;
    if (cli_parse_speed(s, &u) == TRIKE_OK)
        FZ_ASSERT(isfinite(u), "speed '%s' read as %g", s, u);
    double *v = NULL;
    int n = 0;
    if (cli_parse_speeds(s, &v, &n) == TRIKE_OK) {
        FZ_ASSERT(n >= 1, "speeds '%s': an empty list", s);
        for (int i = 0; i < n; i++)
            FZ_ASSERT(isfinite(v[i]), "speeds '%s': %g", s, v[i]);
        free(v);
    }
    for (int rad = 0; rad < 2; rad++) {
        double *w = NULL;
        if (cli_parse_freqs(s, rad, &w, &n) == TRIKE_OK) {
            FZ_ASSERT(n >= 1, "frequencies '%s': an empty list", s);
            for (int i = 0; i < n; i++)
                FZ_ASSERT(isfinite(w[i]) && w[i] >= 0.0, "frequencies '%s': %g", s, w[i]);
            free(w);
        }
    }
    return 0;
}
