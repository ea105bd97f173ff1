/* Results that stream (docs/performance.md, "Output"): the CLI's memory does not grow with the
 * length of a run, JSON taken in several passes holds the same numbers as CSV, and a failed
 * write (a full disk, a reader that went away) exits 3 with a message. The commands run as
 * child processes (their peak memory is the child's ru_maxrss). The pieces the streaming is
 * built from (trike_sim_advance, trike_step_acc) are checked against the one-call functions
 * in test_sim. */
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
#include <unistd.h>
#include "support.h"

static long peak_kb(const char *const *args)
{
    char err[512];
    long kb = 0;
    int fd = open("/dev/null", O_WRONLY);
    assert_true(fd >= 0);
    int rc = ts_run_cli_fd(args, fd, err, sizeof err, &kb);
    close(fd);
    if (rc != 0)
        fail_msg("exit %d: %s", rc, err);
    return kb;
}

/* the peak memory of the long run exceeds the short one's by at most slack MiB */
static void flat(const char *what, const char *const *small, const char *const *big, long slack_mib)
{
    const long a = peak_kb(small), b = peak_kb(big);
    if (b > a + slack_mib * 1024)
        fail_msg("%s: %ld KiB for the short run, %ld KiB for the long one", what, a, b);
}

/* runs a command into a new file made from the template path (XXXXXX, or XXXXXX.json) */
static FILE *run_to_file(const char *const *args, char *path)
{
    const size_t len = strlen(path);
    int fd = mkstemps(path, len > 5 && !strcmp(path + len - 5, ".json") ? 5 : 0);
    assert_true(fd >= 0);
    char err[512];
    int rc = ts_run_cli_fd(args, fd, err, sizeof err, NULL);
    if (rc != 0)
        fail_msg("exit %d: %s", rc, err);
    lseek(fd, 0, SEEK_SET);
    return fdopen(fd, "r");
}

/* 10^6 steps take the memory of 10^5 (before streaming: 760 MB for 10^6 x 16 columns) */
static void test_memory_flat(void **state)
{
    (void)state;
    const char *s5[] = {"sim", "--input", "T_steer", "--t", "0:10:100001", "-f", "csv", NULL};
    const char *s6[] = {"sim", "--input", "T_steer", "--t", "0:100:1000001", "-f", "csv", NULL};
    flat("sim CSV, 10^5 and 10^6 steps", s5, s6, 16);
    /* modes over many speeds: each speed computed, written and forgotten (before: 4.5 GB for
     * the JSON of 10^4 speeds) */
    const char *m3[] = {"modes", "--speeds", "1:20:1000", "-f", "json", NULL};
    const char *m4[] = {"modes", "--speeds", "1:20:10000", "-f", "json", NULL};
    flat("modes JSON, 10^3 and 10^4 speeds", m3, m4, 8);
    /* a text table's rows past 4096 wait in a temporary file for the widths (before: 47 MB
     * for 10^4 speeds) */
    const char *x3[] = {"modes", "--speeds", "1:20:400", NULL};
    const char *x4[] = {"modes", "--speeds", "1:20:4000", "-f", "md", NULL};
    flat("modes text and Markdown, 400 and 4000 speeds", x3, x4, 8);
    /* a ride's histories are produced again as they are written (before: 520 MB for 10^6) */
    const char *r5[] = {"ride", "--road", "sine:amplitude=0.01,wavelength=5", "--t", "0:100:100001", "-f", "csv", NULL};
    const char *r6[] = {"ride", "--road", "sine:amplitude=0.01,wavelength=5", "--t", "0:1000:1000001", "-f", "csv", NULL};
    flat("ride CSV, 10^5 and 10^6 steps", r5, r6, 16);
    const char *t5[] = {"sim", "--input", "T_steer", "--t", "0:10:100001", NULL};
    const char *t6[] = {"sim", "--input", "T_steer", "--t", "0:40:400001", NULL};
    flat("sim table, 10^5 and 4 10^5 steps", t5, t6, 16);
    /* a sweep's points go to a temporary file a block at a time (before: 67 MB for 10^5) */
    const char *w4[] = {"sweep", "--speeds", "1:20:10000", "-f", "json", NULL};
    const char *w5[] = {"sweep", "--speeds", "1:20:100000", "-f", "json", NULL};
    flat("sweep JSON, 10^4 and 10^5 speeds", w4, w5, 8);
    const char *c5[] = {"sweep", "--speeds", "1:20:100000", "-f", "csv", NULL};
    flat("sweep CSV, 10^4 and 10^5 speeds", w4, c5, 8);
    /* bode's responses are computed as they are written, a response (or a block) at a time
       (before: 48 bytes a point held, 77 MB more for 32 speeds than for one here) */
    const char *b1[] = {"bode", "--speed", "5", "--freq", "0.1:100:50000", "-f", "csv", NULL};
    const char *b32[] = {"bode", "--speed", "1:20:32", "--freq", "0.1:100:50000", "-f", "csv", NULL};
    flat("bode CSV, 1 and 32 speeds", b1, b32, 8);
    const char *j32[] = {"bode", "--speed", "1:20:32", "--freq", "0.1:100:50000", "-f", "json", NULL};
    flat("bode JSON, 1 and 32 speeds", b1, j32, 8);
    /* and a merge reads its shards through a buffer into the same kind of file */
    char sh[4][48];
    for (int q = 0; q < 4; q++) {
        snprintf(sh[q], sizeof sh[q], "/tmp/trike-test-shard-%d-XXXXXX.json", q);
        const char *a[] = {"sweep", "--speeds", q < 2 ? "1:20:10000" : "1:20:100000", "--shard", q % 2 ? "2/2" : "1/2", NULL};
        fclose(run_to_file(a, sh[q]));
    }
    const char *g4[] = {"merge", sh[0], sh[1], "-f", "json", NULL}, *g5[] = {"merge", sh[2], sh[3], "-f", "json", NULL};
    flat("merge JSON, 10^4 and 10^5 speeds", g4, g5, 8);
    for (int q = 0; q < 4; q++)
        unlink(sh[q]);
}


/* 2.5 million samples of t and yaw rate exceed JSON's budget of numbers held at a time
 * (TRIKE_SIM_STREAM_BUDGET): the writer takes a pass per column. Its numbers are CSV's. */
static void test_json_passes(void **state)
{
    (void)state;
    const int nt = 2500001;
    assert_true(2L * nt > TRIKE_SIM_STREAM_BUDGET);
    char pj[] = "/tmp/trike-test-stream-json-XXXXXX", pc[] = "/tmp/trike-test-stream-csv-XXXXXX";
    const char *aj[] = {"sim", "--input", "T_steer", "--output", "yaw_rate", "--t", "0:250:2500001", "-f", "json", NULL};
    const char *ac[] = {"sim", "--input", "T_steer", "--output", "yaw_rate", "--t", "0:250:2500001", "-f", "csv", NULL};
    FILE *fj = run_to_file(aj, pj), *fc = run_to_file(ac, pc);
    char lj[128], lc[256];
    assert_non_null(fgets(lc, sizeof lc, fc));
    assert_string_equal(lc, "t_s,yaw_rate\r\n");
    double *yaw = malloc((size_t)nt * sizeof *yaw);
    assert_non_null(yaw);
    for (int k = 0; k < nt; k++) {
        assert_non_null(fgets(lc, sizeof lc, fc));
        char *comma = strchr(lc, ',');
        assert_non_null(comma);
        yaw[k] = strtod(comma + 1, NULL);
    }
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "{\n");
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "  \"t\": [\n");
    for (int k = 0; k < nt; k++) {
        assert_non_null(fgets(lj, sizeof lj, fj));
        const double t = strtod(lj, NULL), want = k == nt - 1 ? 250.0 : 250.0 * k / (nt - 1);
        if (t != want)
            fail_msg("t[%d] = %.17g, expected %.17g", k, t, want);
    }
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "  ],\n");
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "  \"outputs\": {\n");
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "    \"yaw_rate\": [\n");
    for (int k = 0; k < nt; k++) {
        assert_non_null(fgets(lj, sizeof lj, fj));
        if (strtod(lj, NULL) != yaw[k])
            fail_msg("yaw_rate[%d]: JSON %s, CSV %.17g", k, lj, yaw[k]);
    }
    assert_non_null(fgets(lj, sizeof lj, fj));
    assert_string_equal(lj, "    ]\n");
    free(yaw);
    fclose(fj);
    fclose(fc);
    unlink(pj);
    unlink(pc);
}

/* a full disk and a closed pipe: exit 3 and the reason, never success with a truncated file */
static void test_write_errors(void **state)
{
    (void)state;
    const char *cmds[][12] = {
        {"sim", "--input", "T_steer", "--t", "0:10:100001", "-f", "csv", NULL},
        {"sim", "--input", "T_steer", "--t", "0:10:100001", "-f", "json", NULL},
        {"sim", "--input", "T_steer", "--t", "0:10:100001", NULL},
        {"sweep", "--speeds", "1:20:2000", "-f", "json", NULL},
        {"modes", "--speeds", "1:20:50", "-f", "csv", NULL},
        {"bode", "--freq", "0.1:10:20000", "-f", "csv", NULL},
        {"info", "-f", "md", NULL},
        {"ride", "--road", "sine:amplitude=0.01,wavelength=5", "--t", "0:100:100001", "-f", "json", NULL},
        {"--help", NULL},
        {"sim", "--help", NULL},
    };
    char err[512];
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        int fd = open("/dev/full", O_WRONLY);
        assert_true(fd >= 0);
        int rc = ts_run_cli_fd(cmds[i], fd, err, sizeof err, NULL);
        close(fd);
        if (rc != 3 || !strstr(err, "No space left on device"))
            fail_msg("%s to /dev/full: exit %d, '%s'", cmds[i][0], rc, err);
        int p[2];
        assert_int_equal(pipe(p), 0);
        close(p[0]); /* the reader has gone */
        rc = ts_run_cli_fd(cmds[i], p[1], err, sizeof err, NULL);
        close(p[1]);
        if (rc != 3 || !strstr(err, "Broken pipe"))
            fail_msg("%s to a closed pipe: exit %d, '%s'", cmds[i][0], rc, err);
    }
    /* -o onto a full disk: the same, through the temporary file */
    const char *o[] = {"sim", "--input", "T_steer", "--t", "0:10:1000", "-f", "csv", "-o", "/dev/full", NULL};
    int fd = open("/dev/null", O_WRONLY);
    int rc = ts_run_cli_fd(o, fd, err, sizeof err, NULL);
    close(fd);
    if (rc != 3 || !strstr(err, "/dev/full"))
        fail_msg("-o /dev/full: exit %d, '%s'", rc, err);
    /* a temporary directory that cannot be written: the commands that spill exit 3 and say
       where */
    const char *old = getenv("TMPDIR");
    char keep[4096] = "";
    if (old)
        snprintf(keep, sizeof keep, "%s", old);
    setenv("TMPDIR", "/nonexistent/trike-tmp", 1);
    const char *spill[][8] = {
        {"sweep", "--speeds", "1:20:5000", "-f", "json", NULL},
        {"modes", "--speeds", "1:20:500", NULL},
    };
    for (size_t i = 0; i < sizeof spill / sizeof spill[0]; i++) {
        fd = open("/dev/null", O_WRONLY);
        rc = ts_run_cli_fd(spill[i], fd, err, sizeof err, NULL);
        close(fd);
        if (rc != 3 || !strstr(err, "/nonexistent/trike-tmp"))
            fail_msg("%s without a temporary directory: exit %d, '%s'", spill[i][0], rc, err);
    }
    if (old)
        setenv("TMPDIR", keep, 1);
    else
        unsetenv("TMPDIR");
}


/* a state_space model of n states: A with short entries, B ones */
static void write_model(const char *path, int n)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("format: trike/1\nkind: state_space\nA: [", fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", [" : "[", fp);
        for (int j = 0; j < n; j++)
            fprintf(fp, "%s%g", j ? ", " : "", i == j ? -(double)(i + 1) : ((i * 7 + j * 3) % 11 - 5) / 8.0);
        fputs("]", fp);
    }
    fputs("]\nB: [", fp);
    for (int i = 0; i < n; i++)
        fputs(i ? ", [1]" : "[1]", fp);
    fputs("]\n", fp);
    assert_int_equal(fclose(fp), 0);
}

/* The model reader (issue 14 item 11): a 600-state model, 3.6 x 10^5 entries, costs at most
 * 64 bytes an entry more than a 60-state one (the text twice, the entries as read and as the
 * model keeps them); libfyaml's node per number made it 350. */
static void test_model_memory(void **state)
{
    (void)state;
    char small[64], big[64];
    snprintf(small, sizeof small, "/tmp/trike-mem-%ld-60.yaml", (long)getpid());
    snprintf(big, sizeof big, "/tmp/trike-mem-%ld-600.yaml", (long)getpid());
    write_model(small, 60);
    write_model(big, 600);
    const char *a[] = {"info", small, NULL}, *b[] = {"info", big, NULL};
    const long ka = peak_kb(a), kb = peak_kb(b), entries = 600L * 600 - 60L * 60;
    if ((kb - ka) * 1024 > 64 * entries)
        fail_msg("the 600-state model took %ld KiB, the 60-state one %ld KiB: %.0f bytes an entry", kb, ka,
                 (kb - ka) * 1024.0 / entries);
    print_message("model reader: %.1f bytes an entry\n", (kb - ka) * 1024.0 / entries);
    remove(small);
    remove(big);
}

/* Out of memory is exit 3 with a message, and leaves no file (issue 29 item 17: bode said so
 * with exit 2): a plot holds its 8 responses whole, 3.8 GB for 10^7 frequencies, under a
 * limit of 1 GB. Not under AddressSanitizer (its shadow memory alone exceeds the limit). */
static void test_out_of_memory(void **state)
{
    (void)state;
#if defined(__SANITIZE_ADDRESS__)
    skip();
#else
    char png[] = "/tmp/trike-test-oom-XXXXXX.png", err[512];
    int fd = mkstemps(png, 4);
    assert_true(fd >= 0);
    close(fd);
    unlink(png);
    const char *a[] = {"bode", "--speed", "1:20:8", "--freq", "0.1:100:10000000", "--plot", png, NULL};
    int out = open("/dev/null", O_WRONLY);
    ts_cli_limit_as(1L << 30);
    const int rc = ts_run_cli_fd(a, out, err, sizeof err, NULL);
    ts_cli_limit_as(0);
    close(out);
    if (rc != 3 || !strstr(err, "out of memory"))
        fail_msg("exit %d: %s", rc, err);
    assert_int_equal(access(png, F_OK), -1);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_flat),
        cmocka_unit_test(test_json_passes),
        cmocka_unit_test(test_write_errors),
        cmocka_unit_test(test_model_memory),
        cmocka_unit_test(test_out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
