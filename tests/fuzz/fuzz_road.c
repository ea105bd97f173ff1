/* Road specs and profiles: the first byte 'p' makes the rest a CSV profile read through
 * "file:"; otherwise the input is a spec ("haversine:height=0.05,length=2", "iso8608:C,...").
 * A road that parses has finite heights. */
#include <math.h>
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"
#include "trike/road.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 1 << 16)
        return 0;
    char spec[512], msg[512];
    int fd = -1;
    if (data[0] == 'p') {
        char path[32];
        if ((fd = fz_file(data + 1, size - 1, path)) < 0)
            return 0;
        snprintf(spec, sizeof spec, "file:%s", path);
    } else {
        if (size > sizeof spec - 1)
            return 0;
        memcpy(spec, data, size);
        spec[size] = '\0';
        /* the default random road is 16384 m (0.3 s to make): longer ones only by length= */
    }
    trike_road road;
    memset(&road, 0, sizeof road);
    msg[0] = '\0';
    int rc = trike_road_parse(spec, 8.33, &road, msg, sizeof msg);
    if (rc == TRIKE_OK) {
        for (int k = 0; k <= 64; k++) {
            const double h = trike_road_height(&road, 2.5 * k);
            FZ_ASSERT(isfinite(h), "road '%s': height %g at %g m", spec, h, 2.5 * k);
        }
        trike_road_free(&road);
    } else if (rc == TRIKE_EINVAL) {
        FZ_ONE_LINE(msg);
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
