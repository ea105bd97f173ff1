/* An unlinked temporary file (lti/tmpfile.h). */
#define _GNU_SOURCE /* mkostemp */
#include "lti/tmpfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

const char *trike_tmpdir(void)
{
    const char *dir = getenv("TMPDIR");
    return dir && dir[0] ? dir : "/tmp";
}

int trike_tmpfile_fd(void)
{
    char path[4096];
    if ((size_t)snprintf(path, sizeof path, "%s/trike-XXXXXX", trike_tmpdir()) >= sizeof path) {
        errno = ENAMETOOLONG;
        return -1;
    }
    int fd = mkostemp(path, O_CLOEXEC);
    if (fd >= 0)
        unlink(path); /* gone when the descriptor is closed, or the process ends */
    return fd;
}
