/* The signal and profile reader (two-column CSV): what it accepts is finite, and an error has
 * a one-line message naming file:line:column. */
#include <math.h>
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[32], msg[512] = "";
    int fd = fz_file(data, size, path);
    if (fd < 0)
        return 0;
    double *x = NULL, *y = NULL;
    int n = 0;
    int rc = trike_csv_read_pairs(path, &x, &y, &n, msg, sizeof msg);
    if (rc == TRIKE_OK) {
        for (int i = 0; i < n; i++)
            FZ_ASSERT(isfinite(x[i]) && isfinite(y[i]), "row %d read as %g, %g", i + 1, x[i], y[i]);
        free(x);
        free(y);
    } else {
        FZ_ONE_LINE(msg);
        FZ_ASSERT(strncmp(msg, path, strlen(path)) == 0, "'%s' does not name the file", msg);
    }
    close(fd);
    return 0;
}
