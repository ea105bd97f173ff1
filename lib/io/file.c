/* Writing a file as `install -C` and `sed -i` users expect (trike/io.h; docs/cli.md, "-o"):
 * through its symbolic links, keeping its mode, owner and group, its other hard links seeing
 * the new content, a read-only file refused; and the temporary files the writing makes told to
 * a program that removes them when a signal ends it. Used by the CLI's -o and --update and by
 * the plot writers. */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "trike/io.h"
#include "trike/status.h"

int trike_file_target(const char *path, char *out, size_t cap)
{
    char cur[4096], buf[4096];
    if (snprintf(cur, sizeof cur, "%s", path) >= (int)sizeof cur)
        return errno = ENAMETOOLONG, -1;
    for (int hops = 0;; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            break; /* a file, a folder's entry not there yet, or something else: the answer */
        if (hops == 40)
            return errno = ELOOP, -1;
        const ssize_t n = readlink(cur, buf, sizeof buf - 1);
        if (n < 0)
            return -1;
        buf[n] = '\0';
        if (buf[0] == '/') {
            snprintf(cur, sizeof cur, "%s", buf);
        } else { /* relative to the link's folder */
            const char *slash = strrchr(cur, '/');
            char next[4096];
            if (snprintf(next, sizeof next, "%.*s%s", slash ? (int)(slash - cur) + 1 : 0, cur, buf) >= (int)sizeof next)
                return errno = ENAMETOOLONG, -1;
            snprintf(cur, sizeof cur, "%s", next);
        }
    }
    if (snprintf(out, cap, "%s", cur) >= (int)cap)
        return errno = ENAMETOOLONG, -1;
    return 0;
}

int trike_file_replaceable(const char *target, int *copy, unsigned *mode)
{
    struct stat st;
    *copy = 0;
    *mode = 0;
    if (stat(target, &st) != 0 || !S_ISREG(st.st_mode))
        return 0; /* not there yet: made */
    *mode = (unsigned)(st.st_mode & 07777);
    /* no write bit at all (root too), or none for this user (another user's 0644 file was
       replaced) */
    if (!(st.st_mode & 0222) || faccessat(AT_FDCWD, target, W_OK, AT_EACCESS) != 0)
        return errno = EACCES, -1;
    *copy = st.st_nlink > 1; /* its other names keep seeing the new content */
    return 0;
}

void trike_file_take_attrs(int fd, const char *target)
{
    struct stat st;
    mode_t um = umask(0);
    umask(um);
    const int had = stat(target, &st) == 0;
    if (fchmod(fd, had ? st.st_mode & 07777 : 0666 & ~um) != 0) {
        /* not fatal: the mode stays mkstemp's 0600 */
    }
    if (had && (st.st_uid != geteuid() || st.st_gid != getegid()) && fchown(fd, st.st_uid, st.st_gid) != 0 &&
        fchown(fd, (uid_t)-1, st.st_gid) != 0) {
        /* the owner and group are kept where this user may set them (root; a group the user
           is in, when only the group can be kept), else the new file is the user's */
    }
}

int trike_file_copy_into(const char *from, const char *to)
{
    FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "r+b") : NULL;
    int rc = in && out ? 0 : -1, e = errno;
    struct stat st;
    /* the room first: a disk that fills half-way would leave the file cut and lose both */
    if (rc == 0 && (fstat(fileno(in), &st) != 0 || (e = posix_fallocate(fileno(out), 0, st.st_size > 0 ? st.st_size : 1)) != 0)) {
        rc = -1;
        e = e ? e : errno;
        fclose(in);
        fclose(out);
        errno = e;
        return rc;
    }
    char buf[65536];
    size_t n;
    while (rc == 0 && (n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n)
            rc = -1, e = errno;
    if (rc == 0 && (ferror(in) || fflush(out) != 0 || ftruncate(fileno(out), ftell(out)) != 0))
        rc = -1, e = errno;
    if (in)
        fclose(in);
    if (out && fclose(out) != 0 && rc == 0)
        rc = -1, e = errno;
    errno = e;
    return rc;
}

/* the hook, set once before files are written (trike_file_set_temp_hook) */
static void (*temp_made)(const char *path);
static void (*temp_gone)(const char *path);

void trike_file_set_temp_hook(void (*made)(const char *path), void (*gone)(const char *path))
{
    temp_made = made;
    temp_gone = gone;
}

int trike_file_make_temp(char *tmpl, int suffix_len)
{
    /* the file made and its name told with the fatal signals held back, so that a signal
       cannot end the process between the two and leave the file (seen under load in CI) */
    sigset_t hold, prev;
    sigemptyset(&hold);
    sigaddset(&hold, SIGINT);
    sigaddset(&hold, SIGTERM);
    sigaddset(&hold, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &hold, &prev);
    int fd = mkstemps(tmpl, suffix_len);
    const int e = errno;
    if (fd >= 0 && temp_made)
        temp_made(tmpl);
    pthread_sigmask(SIG_SETMASK, &prev, NULL);
    errno = e;
    return fd;
}

void trike_file_temp_gone(const char *path)
{
    if (temp_gone)
        temp_gone(path);
}
