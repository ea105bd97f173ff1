/* Test support (tests/support.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include "support.h"

struct fy_document *ts_load(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", TRIKE_TEST_DATA, name);
    struct fy_parse_cfg cfg = {0};
    cfg.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2;
    struct fy_document *d = fy_document_build_from_file(&cfg, path);
    if (!d)
        fail_msg("cannot parse %s", path);
    return d;
}

struct fy_node *ts_at(struct fy_node *n, const char *path)
{
    return fy_node_by_path(n, path, FY_NT, FYNWF_DONT_FOLLOW);
}

int ts_is_null(struct fy_node *n)
{
    size_t len;
    const char *s = n && fy_node_get_type(n) == FYNT_SCALAR ? fy_node_get_scalar(n, &len) : NULL;
    return !n || (s && len == 4 && !memcmp(s, "null", 4));
}

double ts_num(struct fy_node *n)
{
    if (!n || fy_node_get_type(n) != FYNT_SCALAR)
        fail_msg("expected a number node");
    size_t len;
    const char *s = fy_node_get_scalar(n, &len);
    char buf[64];
    if (len >= sizeof buf)
        fail_msg("number too long");
    memcpy(buf, s, len);
    buf[len] = '\0';
    char *end;
    double v = strtod(buf, &end);
    if (*end)
        fail_msg("not a number: %s", buf);
    return v;
}

int ts_count(struct fy_node *n)
{
    if (!n || fy_node_get_type(n) != FYNT_SEQUENCE)
        fail_msg("expected a sequence");
    return fy_node_sequence_item_count(n);
}

void ts_matrix(struct fy_node *n, trike_mat *m)
{
    int r = ts_count(n);
    int c = ts_count(fy_node_sequence_get_by_index(n, 0));
    assert_int_equal(trike_mat_alloc(m, r, c), TRIKE_OK);
    for (int i = 0; i < r; i++) {
        struct fy_node *row = fy_node_sequence_get_by_index(n, i);
        assert_int_equal(ts_count(row), c);
        for (int j = 0; j < c; j++)
            TRIKE_MAT_AT(*m, i, j) = ts_num(fy_node_sequence_get_by_index(row, j));
    }
}

double complex ts_complex(struct fy_node *n)
{
    assert_int_equal(ts_count(n), 2);
    return ts_num(fy_node_sequence_get_by_index(n, 0)) +
           I * ts_num(fy_node_sequence_get_by_index(n, 1));
}

double ts_match_max_relerr(const double complex *got, const double complex *ref, int n,
                           double floor)
{
    int *used = calloc((size_t)n, sizeof(int));
    assert_non_null(used);
    double worst = 0.0;
    /* for each reference value, the closest unused computed one */
    for (int i = 0; i < n; i++) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < n; j++)
            if (!used[j] && cabs(got[j] - ref[i]) < bd) {
                bd = cabs(got[j] - ref[i]);
                best = j;
            }
        assert_true(best >= 0);
        used[best] = 1;
        double scale = cabs(ref[i]) > floor ? cabs(ref[i]) : floor;
        double e = bd / scale;
        if (!(e <= worst))
            worst = e;
    }
    free(used);
    return worst;
}

static void drain(int fd, char *buf, size_t size)
{
    size_t k = 0;
    ssize_t r;
    char tmp[4096];
    while ((r = read(fd, tmp, sizeof tmp)) > 0) {
        size_t take = (size_t)r;
        if (k + take >= size)
            take = size - 1 - k;
        memcpy(buf + k, tmp, take);
        k += take;
    }
    buf[k] = '\0';
}

const trike_ss *ts_default_at(double u, trike_model **m, trike_eval **ev)
{
    trike_diag d;
    const trike_ss *sys;
    assert_int_equal(trike_model_read_default(NULL, 0, m, &d), TRIKE_OK);
    assert_int_equal(trike_eval_alloc(*m, ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(*ev, u, &sys, &d), TRIKE_OK);
    return sys;
}

static const char *cli_stdin; /* NULL: /dev/null */

void ts_cli_stdin(const char *path)
{
    cli_stdin = path;
}

static long cli_as_limit; /* the child's address space limit, bytes; 0: none */

void ts_cli_limit_as(long bytes) { cli_as_limit = bytes; }

int ts_run_cli_fd(const char *const *args, int fd_out, char *err, size_t errsz, long *maxrss_kb)
{
    char errpath[] = "/tmp/trike-test-err-XXXXXX";
    int fe = mkstemp(errpath);
    if (fe < 0)
        return -2;
    pid_t pid = fork();
    if (pid == 0) {
        /* the child's stdin is what the test says, never the runner's (a pipe with data there
         * would make trike note it: cli.c stdin_unread_note) */
        if (cli_as_limit > 0) {
            const struct rlimit lim = {(rlim_t)cli_as_limit, (rlim_t)cli_as_limit};
            if (setrlimit(RLIMIT_AS, &lim) != 0)
                _exit(126);
        }
        int fi = open(cli_stdin ? cli_stdin : "/dev/null", O_RDONLY);
        if (fi >= 0)
            dup2(fi, 0);
        dup2(fd_out, 1);
        dup2(fe, 2);
        int n = 0;
        while (args[n])
            n++;
        char **argv = calloc((size_t)n + 2, sizeof(char *));
        argv[0] = (char *)TRIKE_CLI_PATH;
        for (int i = 0; i < n; i++)
            argv[i + 1] = (char *)args[i];
        execv(TRIKE_CLI_PATH, argv);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    wait4(pid, &status, 0, &ru);
    if (maxrss_kb)
        *maxrss_kb = ru.ru_maxrss;
    lseek(fe, 0, SEEK_SET);
    drain(fe, err, errsz);
    close(fe);
    unlink(errpath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int ts_run_cli(const char *const *args, char *out, size_t outsz, char *err, size_t errsz)
{
    char outpath[] = "/tmp/trike-test-out-XXXXXX";
    int fo = mkstemp(outpath);
    if (fo < 0)
        return -1;
    const int rc = ts_run_cli_fd(args, fo, err, errsz, NULL);
    lseek(fo, 0, SEEK_SET);
    drain(fo, out, outsz);
    close(fo);
    unlink(outpath);
    return rc;
}

/* a random orthogonal Q (Householder products of a fixed LCG's vectors) */
void ts_orthogonal(int n, unsigned seed, double *Q)
{
    for (int i = 0; i < n * n; i++)
        Q[i] = (i % (n + 1)) == 0;
    double v[64];
    for (int k = 0; k < n; k++) {
        double nv = 0.0;
        for (int i = 0; i < n; i++) {
            seed = seed * 1103515245u + 12345u;
            v[i] = (double)(seed >> 8) / (1u << 24) - 0.5;
            nv += v[i] * v[i];
        }
        for (int j = 0; j < n; j++) { /* Q := Q (I - 2 v v^T / nv) */
            double d = 0.0;
            for (int i = 0; i < n; i++)
                d += Q[j + (size_t)i * n] * v[i];
            for (int i = 0; i < n; i++)
                Q[j + (size_t)i * n] -= 2.0 * d * v[i] / nv;
        }
    }
}


void ts_mixed_ss(int n, unsigned seed, const double *D, const double *bd, const double *cd, trike_ss *sys)
{
    double Q[64 * 64];
    ts_orthogonal(n, seed, Q);
    assert_int_equal(trike_ss_alloc(sys, n, 1, 1, 0), TRIKE_OK);
    for (int i = 0; i < n; i++) {
        double sb = 0.0, sc = 0.0;
        for (int k = 0; k < n; k++) {
            sb += Q[i + k * n] * bd[k];
            sc += cd[k] * Q[i + k * n]; /* (c Q^T)_i */
        }
        TRIKE_MAT_AT(sys->B, i, 0) = sb;
        TRIKE_MAT_AT(sys->C, 0, i) = sc;
        for (int j = 0; j < n; j++) {
            double v = 0.0;
            for (int k = 0; k < n; k++)
                for (int l = 0; l < n; l++)
                    v += Q[i + k * n] * D[k + l * n] * Q[j + l * n];
            TRIKE_MAT_AT(sys->A, i, j) = v;
        }
    }
}

double complex ts_nearest(const double complex *lam, int n, double complex z)
{
    int best = 0;
    for (int k = 1; k < n; k++)
        if (cabs(lam[k] - z) < cabs(lam[best] - z))
            best = k;
    return lam[best];
}
