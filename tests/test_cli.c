/* The trike CLI end to end: bad input of each class exits 2 with exactly one line on stderr
 * naming file:line:column; good runs print what docs/cli.md says. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <fcntl.h>
#include <dirent.h>
#include <sys/wait.h>
#include <signal.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>
#include "support.h"

#define BAD TRIKE_TEST_DATA "/bad/"

static char out[1 << 16], err[1 << 14];

static int run(const char *const *args)
{
    return ts_run_cli(args, out, sizeof out, err, sizeof err);
}

static int lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

struct bad_file {
    const char *file;
    const char *where;  /* expected "file:line:column" */
    const char *needle; /* part of the message */
};

static void test_bad_input_files(void **state)
{
    (void)state;
    static const struct bad_file cases[] = {
        {"syntax.yaml", "syntax.yaml:5:1", "flow sequence"},
        /* a directive after a lone CR: libfyaml spun in its scanner (fuzz_model) */
        {"directive-after-cr.yaml", "directive-after-cr.yaml:3:13", "YAML directives"},
        {"unknown-key.yaml", "unknown-key.yaml:5:1", "unknown key 'damping'"},
        {"missing-key.yaml", "missing-key.yaml:1:1", "missing key 'M'"},
        {"wrong-shape.yaml", "wrong-shape.yaml:4:6", "K must be 2x2, it is 2x3"},
        {"not-a-number.yaml", "not-a-number.yaml:4:17", "K[2][2] must be a number, got 'nine'"},
        {"nan.yaml", "nan.yaml:4:17", "K[2][2] must be finite"},
        {"inf.yaml", "inf.yaml:3:18", "A[2][2] must be finite"},
        {"singular-mass.yaml", "singular-mass.yaml:3:1", "mass matrix M is singular"},
        {"mismatched-names.yaml", "mismatched-names.yaml:5:15", "coordinates has 3 names but the model has 2"},
        {"mismatched-dims.yaml", "mismatched-dims.yaml:6:6", "D must be 1x1, it is 1x2"},
        {"second-document.yaml", "second-document.yaml:5:1", "a second YAML document"},
        {"second-document-syntax.yaml", "second-document-syntax.yaml:9:1", "flow sequence"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s%s", BAD, cases[i].file);
        const char *args[] = {"modes", path, NULL};
        int rc = run(args);
        char expect[600];
        snprintf(expect, sizeof expect, "trike: %s%s: ", BAD, cases[i].where);
        if (rc != 2 || lines(err) != 1 || strncmp(err, expect, strlen(expect)) != 0 ||
            !strstr(err, cases[i].needle) || out[0] != '\0')
            fail_msg("%s: exit %d, stderr '%s' (expected '%s...%s')", cases[i].file, rc, err,
                     expect, cases[i].needle);
    }
}

/* one YAML document per file (issue 29 item 1): a document end marker "..." is fine; a
   baseline with a second document is refused where it starts, as a model is */
static void test_one_document(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-doc-XXXXXX.yaml";
    int fd = mkstemps(path, 5);
    assert_true(fd >= 0);
    static const char model[] = "format: trike/1\nkind: second_order\nM: [[1]]\nC: [[4]]\nK: [[100]]\n...\n";
    assert_true(write(fd, model, sizeof model - 1) == (ssize_t)(sizeof model - 1));
    close(fd);
    const char *a[] = {"modes", path, "--speed", "1", "-f", "csv", NULL};
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "1,1,-2,9.79795897113271")); /* -2 +- i sqrt(96) */
    char base[] = "/tmp/trike-doc-XXXXXX.yaml";
    fd = mkstemps(base, 5);
    assert_true(fd >= 0);
    static const char bl[] = "format: trike-check/1\nmodel: default\nmodes:\n"
                             "  - {speed: 8.33, label: bounce, frequency_hz: 2.14, damping: 0.17}\n---\n"
                             "modes:\n  - {speed: 8.33, label: bounce, frequency_hz: 9, damping: 0.17}\n";
    assert_true(write(fd, bl, sizeof bl - 1) == (ssize_t)(sizeof bl - 1));
    close(fd);
    const char *c[] = {"check", base, NULL};
    assert_int_equal(run(c), 2);
    assert_non_null(strstr(err, ":5:1: a second YAML document"));
    /* -o - is standard output, not a file named '-' (issue 29 item 11) */
    const char *o[] = {"modes", path, "--speed", "1", "-f", "csv", "-o", "-", NULL};
    assert_int_equal(run(o), 0);
    assert_non_null(strstr(out, "1,1,-2,9.79795897113271"));
    assert_int_equal(access("-", F_OK), -1);
    unlink(path);
    unlink(base);
}

static int svg_texts(const char *path, char *out, size_t cap, int *outside, long *bytes);

/* names are escaped for where they go (issue 29 item 15): a model name with a newline cannot end
   the .m file's comment and run the next line; control characters in names reach neither a
   MATLAB string literal raw nor a terminal (tables and CSV write them as \xNN) */
static void test_names_escaped(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-inj-XXXXXX.yaml";
    int fd = mkstemps(path, 5);
    assert_true(fd >= 0);
    static const char model[] = "format: trike/1\nkind: state_space\nname: \"demo\\ndisp('pwned')%\\e[31m\"\n"
                                "A: [[-1]]\nB: [[1]]\n";
    assert_true(write(fd, model, sizeof model - 1) == (ssize_t)(sizeof model - 1));
    close(fd);
    const char *m[] = {"export", path, "-f", "m", NULL};
    assert_int_equal(run(m), 0);
    assert_non_null(strstr(out, "% demo\\x0adisp('pwned')%\\x1b[31m at u = 0 m/s"));
    assert_null(strstr(out, "\ndisp("));
    assert_null(strchr(out, 0x1b));
    const char *i[] = {"info", path, NULL};
    assert_int_equal(run(i), 0);
    assert_null(strchr(out, 0x1b));
    const char *e[] = {"export", TRIKE_TEST_DATA "/escaped-names.yaml", "-f", "m", NULL};
    assert_int_equal(run(e), 0);
    assert_non_null(strstr(out, "['a' char(1) 'b']"));
    const char *c[] = {"export", TRIKE_TEST_DATA "/escaped-names.yaml", "-f", "csv", NULL};
    assert_int_equal(run(c), 0);
    assert_non_null(strstr(out, ",a\\x01b,"));
    assert_null(strchr(out, 0x01));
    /* plots: a name's control bytes drawn as '?', PLplot's markup '#' kept literal (a "#u"
       was a superscript) */
    char svg[] = "/tmp/trike-esc-XXXXXX.svg";
    close(mkstemps(svg, 4));
    const char *p1[] = {"sim", TRIKE_TEST_DATA "/escaped-names.yaml", "--speed", "1", "--t", "0:1:11", "--plot", svg,
                        "--set", "name=x#u1\x1b[31m", "-o", "/dev/null", NULL};
    assert_int_equal(run(p1), 0);
    static char texts[1 << 14];
    int outside;
    long bytes;
    svg_texts(svg, texts, sizeof texts, &outside, &bytes);
    if (!strstr(texts, "x#u1?[31m") || !strstr(texts, "a?b") || strchr(texts, 0x1b) || strchr(texts, 0x01))
        fail_msg("plot texts:\n%s", texts);
    unlink(svg);
    unlink(path);
}

/* a signal while -o writes (issue 29 item 13): the temporary file beside the target is removed
   and trike dies of the signal, as it would have; the target is not created */
static void test_signal_removes_temporary(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-sig-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char target[128];
    snprintf(target, sizeof target, "%s/sim.csv", dir);
    char plot[128];
    snprintf(plot, sizeof plot, "%s/sim.png", dir);
    const int sigs[3] = {SIGTERM, SIGINT, SIGHUP};
    /* -o's file, then a plot's (the library's temporary file, told to the CLI by its hook) */
    for (int k = 0; k < 6; k++) {
        pid_t pid = fork();
        if (pid == 0) {
            int null = open("/dev/null", O_WRONLY);
            dup2(null, 2);
            if (k < 3)
                execl(TRIKE_CLI_PATH, TRIKE_CLI_PATH, "sim", "--input", "T_steer", "--output", "yaw_rate", "--t",
                      "0:10000:5000001", "-o", target, (char *)NULL);
            else
                execl(TRIKE_CLI_PATH, TRIKE_CLI_PATH, "sim", "--input", "T_steer", "--output", "yaw_rate", "--t",
                      "0:4000:2000001", "-o", "/dev/null", "--plot", plot, (char *)NULL);
            _exit(127);
        }
        /* until the temporary file is there (a hidden name beside the target) */
        int seen = 0;
        for (int i = 0; i < (k < 3 ? 1000 : 12000) && !seen; i++) { /* a plot's after the run: minutes under ASan */
            DIR *d = opendir(dir);
            for (struct dirent *e; d && (e = readdir(d));)
                seen |= !strncmp(e->d_name, k < 3 ? ".sim.csv." : ".sim.png.", 9);
            if (d)
                closedir(d);
            if (!seen)
                usleep(10000);
        }
        assert_true(seen);
        kill(pid, sigs[k % 3]);
        int status;
        waitpid(pid, &status, 0);
        assert_true(WIFSIGNALED(status) && WTERMSIG(status) == sigs[k % 3]);
        DIR *d = opendir(dir);
        for (struct dirent *e; d && (e = readdir(d));)
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
                fail_msg("left behind: %s", e->d_name);
        closedir(d);
    }
    rmdir(dir);
}

static void test_bad_usage(void **state)
{
    (void)state;
    const char *a1[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "fast", NULL};
    assert_int_equal(run(a1), 2);
    assert_int_equal(lines(err), 1);
    assert_non_null(strstr(err, "--speed 'fast'"));
    const char *a2[] = {"modes", "--bogus", NULL};
    assert_int_equal(run(a2), 2);
    assert_non_null(strstr(err, "unknown option '--bogus'"));
    const char *a3[] = {"frobnicate", NULL};
    assert_int_equal(run(a3), 2);
    const char *a4[] = {"modes", BAD "needs-speed.yaml", NULL};
    assert_int_equal(run(a4), 2);
    assert_non_null(strstr(err, "give --speed > 0"));
    const char *a5[] = {"modes", BAD "needs-speed.yaml", "--speed", "0", NULL};
    assert_int_equal(run(a5), 2);
    const char *a6[] = {"modes", "/nonexistent.yaml", NULL};
    assert_int_equal(run(a6), 2);
    assert_non_null(strstr(err, "trike: /nonexistent.yaml: cannot open model file"));
    const char *a7[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--set", "M.1.1=-nan", NULL};
    assert_int_equal(run(a7), 2);
    assert_non_null(strstr(err, "trike: --set M.1.1=-nan: M[1][1] must be finite"));
    const char *a8[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--format", "xml", NULL};
    assert_int_equal(run(a8), 2);
    const char *a9[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "-1", NULL};
    assert_int_equal(run(a9), 2);
    assert_int_equal(lines(err), 1);
    /* a mass matrix singular at one speed (M(u) = M0 + u M1): found by the evaluation, named
       at the matrix's file:line:column by modes, sweep, check --init (which writes nothing)
       and check (issue 14 item 12) */
    const char *sing = "mass-singular-at-2.yaml:7:1: mass matrix M is singular at u = 2 m/s";
    const char *s1[] = {"modes", BAD "mass-singular-at-2.yaml", "--speed", "2", NULL};
    const char *s2[] = {"sweep", BAD "mass-singular-at-2.yaml", "--speeds", "0:4:9", NULL};
    const char *s3[] = {"check", "--init", BAD "mass-singular-at-2.yaml", "--speeds", "1,2", "-o", "/tmp/trike-sing.yaml", NULL};
    const char *const *sv[] = {s1, s2, s3};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(run(sv[i]), 2);
        assert_int_equal(lines(err), 1);
        assert_non_null(strstr(err, sing));
    }
    assert_int_equal(access("/tmp/trike-sing.yaml", F_OK), -1);
    FILE *fp = fopen("/tmp/trike-sing-base.yaml", "w");
    assert_non_null(fp);
    fprintf(fp, "format: trike-check/1\nmodel: %s\nmodes:\n  - {speed: 2, label: a, frequency_hz: 1, damping: 0.1}\n",
            BAD "mass-singular-at-2.yaml");
    fclose(fp);
    const char *s4[] = {"check", "/tmp/trike-sing-base.yaml", NULL};
    assert_int_equal(run(s4), 2);
    assert_int_equal(lines(err), 1);
    assert_non_null(strstr(err, sing));
    remove("/tmp/trike-sing-base.yaml");
    /* a subnormal speed is a number; the model's 1/u then overflows, which is said */
    const char *d1[] = {"modes", "--speed", "4.9e-324", NULL};
    assert_int_equal(run(d1), 2);
    assert_int_equal(lines(err), 1);
    assert_non_null(strstr(err, "the model's matrices are not finite at u = 4.94066e-324 m/s"));
    const char *d2[] = {"sweep", "--speeds", "1e-310:1:5", NULL};
    assert_int_equal(run(d2), 2);
    assert_non_null(strstr(err, "not finite at u = 1e-310 m/s"));
}

static void test_modes_output(void **state)
{
    (void)state;
    /* Meijaard et al. 2007 Table 2 at 5 m/s: weave -0.77534188219585 +- 4.46486771378823i */
    const char *a1[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "18km/h", "-f", "csv", NULL};
    assert_int_equal(run(a1), 0);
    assert_string_equal(err, "");
    assert_non_null(strstr(out, "speed_m_s,mode,re,im,wn_hz,wd_hz,zeta"));
    assert_non_null(strstr(out, ",-0.775341882195"));
    assert_non_null(strstr(out, ",4.464867713788"));
    const char *a2[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "4", "-f", "json", NULL};
    assert_int_equal(run(a2), 0);
    assert_non_null(strstr(out, "\"speed\": 4"));
    assert_non_null(strstr(out, "\"stability\": \"UNSTABLE\""));
    assert_null(strstr(out, " nan"));
    assert_null(strstr(out, "NaN"));
    const char *a3[] = {"modes", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "1,2", "-f", "md", NULL};
    assert_int_equal(run(a3), 0);
    assert_true(out[0] == '|');
    const char *a4[] = {"--version", NULL};
    assert_int_equal(run(a4), 0);
    assert_true(strncmp(out, "trike " TRIKE_VERSION_STRING "\n", strlen("trike " TRIKE_VERSION_STRING) + 1) == 0);
    const char *a5[] = {"info", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "-f", "json", NULL};
    assert_int_equal(run(a5), 0);
    assert_non_null(strstr(out, "\"kind\": \"second_order\""));
    const char *a6[] = {"modes", NULL}; /* the embedded default */
    assert_int_equal(run(a6), 0);
    assert_non_null(strstr(out, "wn [Hz]"));
    const char *a7[] = {"modes", "--help", NULL};
    assert_int_equal(run(a7), 0);
    assert_non_null(strstr(out, "usage: trike modes"));
}

static double json_number(const char *text, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(text, pat);
    assert_non_null(p);
    return strtod(p + strlen(pat), NULL);
}

/* the file at path begins with magic (a plot replaces its file by a rename, so it is read
 * by its name, not through a descriptor opened before) */
static int file_starts(const char *path, const char *magic)
{
    char head[64] = {0};
    const size_t n = strlen(magic);
    assert_true(n <= sizeof head);
    FILE *fp = fopen(path, "rb");
    const int ok = fp && fread(head, 1, n, fp) == n && !memcmp(head, magic, n);
    if (fp)
        fclose(fp);
    return ok;
}

static void test_lti_commands(void **state)
{
    (void)state;
    /* tf: DC gain of T_steer -> steer at 5 m/s is [K(5)^-1]_22 with K = g K0 + 25 K2 (the
     * bicycle has no damping at s = 0): the 2x2 inverse written out */
    const char *a1[] = {"tf", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--input", "T_steer",
                        "--output", "steer", "--speed", "5", "-f", "json", NULL};
    assert_int_equal(run(a1), 0);
    double k11 = -794.1195, k12 = -25.501260323012443 + 25 * 76.59734589573222,
           k21 = -25.501260323012443, k22 = -7.8803228177904258 + 25 * 2.65431523794604;
    double dc = k11 / (k11 * k22 - k12 * k21);
    assert_true(fabs(json_number(out, "dcgain") - dc) <= 1e-13 * fabs(dc));
    assert_non_null(strstr(out, "\"poles\""));
    assert_non_null(strstr(out, "\"relative_degree\": 2"));
    /* margins of the MATLAB example loop */
    const char *a2[] = {"margins", TRIKE_TEST_DATA "/loop-golden.yaml", "-f", "json", NULL};
    assert_int_equal(run(a2), 0);
    assert_true(fabs(json_number(out, "gm") - 3.6) <= 0.05);
    assert_true(fabs(json_number(out, "pm_deg") - 29.1104) <= 0.00005);
    assert_true(fabs(json_number(out, "w_gc") - 1.7844) <= 0.00005);
    assert_true(fabs(json_number(out, "delay_margin") - 0.2847) <= 0.00005);
    assert_non_null(strstr(out, "\"stable\": true"));
    const char *a3[] = {"margins", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--input", "2",
                        "--output", "steer", "--speeds", "2:8:4", "-f", "csv", NULL};
    assert_int_equal(run(a3), 0);
    assert_int_equal(lines(out), 5);
    /* bode: table, and plots whose files are SVG and PNG */
    const char *a4[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--freq", "0.01:10:21", "-f", "csv", NULL};
    assert_int_equal(run(a4), 0);
    assert_int_equal(lines(out), 22);
    char svg[] = "/tmp/trike-test-XXXXXX.svg", png[] = "/tmp/trike-test-XXXXXX.png";
    int f1 = mkstemps(svg, 4), f2 = mkstemps(png, 4);
    assert_true(f1 >= 0 && f2 >= 0);
    const char *a5[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", svg, "-q", NULL};
    assert_int_equal(run(a5), 0);
    const char *a6[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", png, "--rad", "--freq", "0.1:100:50", NULL};
    assert_int_equal(run(a6), 0);
    close(f1);
    close(f2);
    assert_true(file_starts(svg, "<?xml"));
    assert_true(file_starts(png, "\x89PNG"));
    unlink(svg);
    unlink(png);
    /* bad channel, bad frequencies, bad plot file: exit 2, one line */
    const char *b1[] = {"tf", TRIKE_TEST_DATA "/loop-golden.yaml", "--input", "throttle", NULL};
    assert_int_equal(run(b1), 2);
    assert_int_equal(lines(err), 1);
    assert_non_null(strstr(err, "--input 'throttle': no such input (the model has e"));
    const char *b2[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--freq", "0:10:5", NULL};
    assert_int_equal(run(b2), 2);
    const char *b3[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", "/tmp/x.jpg", NULL};
    assert_int_equal(run(b3), 2);
    assert_non_null(strstr(err, ".svg or .png"));
    /* a plot that cannot be created is bad usage; one whose write fails (a full device) exits 3 */
    const char *b3a[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", "/nonexistent-dir/x.svg", NULL};
    assert_int_equal(run(b3a), 2);
    assert_non_null(strstr(err, "cannot create the plot file"));
    if (access("/dev/full", W_OK) == 0) {
        char full[] = "/tmp/trike-test-XXXXXX.svg";
        int ff = mkstemps(full, 4);
        assert_true(ff >= 0);
        close(ff);
        unlink(full);
        assert_int_equal(symlink("/dev/full", full), 0);
        const char *b3b[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", full, NULL};
        assert_int_equal(run(b3b), 3);
        assert_int_equal(lines(err), 1);
        assert_non_null(strstr(err, "writing the plot failed"));
        unlink(full);
    }
    const char *b4[] = {"tf", TRIKE_TEST_DATA "/loop-golden.yaml", "--speed", "1,2", NULL};
    assert_int_equal(run(b4), 2);
    const char *b5[] = {"modes", TRIKE_TEST_DATA "/loop-golden.yaml", "--freq", "1", NULL};
    assert_int_equal(run(b5), 2);
    /* --rtol: 0 (every point solved) and a tolerance run; out of range is a usage error */
    const char *r1[] = {"bode", "--freq", "0.1:10:30", "--rtol", "0", "-f", "csv", NULL};
    assert_int_equal(run(r1), 0);
    assert_int_equal(lines(out), 31);
    const char *r2[] = {"bode", "--freq", "0.1:10:30", "--rtol", "1e-10", "-f", "csv", NULL};
    assert_int_equal(run(r2), 0);
    assert_int_equal(lines(out), 31);
    const char *r3[] = {"bode", "--rtol", "-1", NULL};
    assert_int_equal(run(r3), 2);
    assert_int_equal(lines(err), 1);
    assert_non_null(strstr(err, "--rtol '-1'"));
    const char *r4[] = {"margins", "--rtol", "0", NULL};
    assert_int_equal(run(r4), 2);
    /* limits: three-wheelers only; the default vehicle's JSON */
    /* sweep: the bicycle's weave speed in the table; shards merged through files equal the
     * single run byte for byte; --vary; a sweep plot */
    const char *s1[] = {"sweep", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speeds", "0:10:21", NULL};
    assert_int_equal(run(s1), 0);
    assert_non_null(strstr(out, "4.292382536"));
    assert_non_null(strstr(out, "6.024262015"));
    char full[1 << 16];
    const char *s2[] = {"sweep", "--speeds", "1:20:20", "-f", "json", NULL};
    assert_int_equal(run(s2), 0);
    snprintf(full, sizeof full, "%s", out);
    /* per-process names: two suites running at once must not share files */
    char sf1[64], sf2[64], g1[64], g2[64], gsb[3][64];
    snprintf(sf1, sizeof sf1, "/tmp/trike-test-%d-shard1.json", (int)getpid());
    snprintf(sf2, sizeof sf2, "/tmp/trike-test-%d-shard2.json", (int)getpid());
    snprintf(g1, sizeof g1, "/tmp/trike-test-%d-full.json", (int)getpid());
    snprintf(g2, sizeof g2, "/tmp/trike-test-%d-merged.json", (int)getpid());
    for (int q = 0; q < 3; q++)
        snprintf(gsb[q], sizeof gsb[q], "/tmp/trike-test-%d-g%d.json", (int)getpid(), q + 1);
    const char *s3[] = {"sweep", "--speeds", "1:20:20", "--shard", "1/2", "-o", sf1, NULL};
    const char *s4[] = {"sweep", "--speeds", "1:20:20", "--shard", "2/2", "-o", sf2, NULL};
    assert_int_equal(run(s3), 0);
    assert_int_equal(run(s4), 0);
    const char *s5[] = {"merge", sf1, sf2, "-f", "json", NULL};
    assert_int_equal(run(s5), 0);
    assert_string_equal(out, full);
    /* in any order (sorted by the K each records); provenance checked (docs/cli.md#merge) */
    const char *s6[] = {"merge", sf2, sf1, "-f", "json", NULL};
    assert_int_equal(run(s6), 0);
    assert_string_equal(out, full);
    const char *pm1[] = {"merge", sf1, NULL};
    assert_int_equal(run(pm1), 2);
    assert_non_null(strstr(err, "shard 2/2 is missing"));
    const char *pm2[] = {"merge", sf1, sf1, sf2, NULL};
    assert_int_equal(run(pm2), 2);
    assert_non_null(strstr(err, "shard 1/2 is given twice"));
    const char *pm3[] = {"merge", sf1, sf2, "--set", "steering.damping=3", NULL};
    assert_int_equal(run(pm3), 2);
    assert_non_null(strstr(err, "another model or --set"));
    const char *ps7[] = {"sweep", "--speeds", "1:20:21", "--shard", "2/2", "-o", sf2, NULL};
    assert_int_equal(run(ps7), 0);
    const char *pm4[] = {"merge", sf1, sf2, NULL};
    assert_int_equal(run(pm4), 2);
    assert_non_null(strstr(err, "different speed grids"));
    const char *ps8[] = {"sweep", "--speeds", "1:20:20", "-f", "json", "-o", sf2, NULL};
    assert_int_equal(run(ps8), 0);
    assert_int_equal(run(pm4), 2);
    assert_non_null(strstr(err, "is not a shard"));
    unlink(sf1);
    unlink(sf2);
    /* a grid longer than a continuation segment (256 speeds), three shards cutting segments,
     * the merge written with -o NAME.json (a value, not a shard): the single run's bytes */
    const char *gs[3] = {gsb[0], gsb[1], gsb[2]};
    const char *w1[] = {"sweep", "--speeds", "1:20:700", "-o", g1, "-f", "json", NULL};
    assert_int_equal(run(w1), 0);
    for (int q = 0; q < 3; q++) {
        char sh[8];
        snprintf(sh, sizeof sh, "%d/3", q + 1);
        const char *mq[] = {"sweep", "--speeds", "1:20:700", "--shard", sh, "-o", gs[q], NULL};
        assert_int_equal(run(mq), 0);
    }
    const char *w2[] = {"merge", gs[0], gs[1], gs[2], "-f", "json", "-o", g2, NULL};
    assert_int_equal(run(w2), 0);
    FILE *fa = fopen(g1, "rb"), *fb = fopen(g2, "rb");
    assert_non_null(fa);
    assert_non_null(fb);
    long same = 0;
    for (int ca, cb;; same++) {
        ca = fgetc(fa);
        cb = fgetc(fb);
        if (ca != cb)
            fail_msg("merged shards differ from the single run at byte %ld", same);
        if (ca == EOF)
            break;
    }
    assert_true(same > 100000);
    fclose(fa);
    fclose(fb);
    unlink(g1);
    unlink(g2);
    for (int q = 0; q < 3; q++)
        unlink(gs[q]);
    const char *s7[] = {"sweep", "--vary", "steering.trail=0.06:0.08:2", "--speeds", "1:20:20", "-f", "csv", NULL};
    assert_int_equal(run(s7), 0);
    assert_non_null(strstr(out, "steering.trail,0.06,")); /* the shortest text that reads back as 0.06 */
    char svg2[] = "/tmp/trike-test-XXXXXX.svg";
    close(mkstemps(svg2, 4));
    const char *s8[] = {"sweep", "--speeds", "1:20:20", "--plot", svg2, NULL};
    assert_int_equal(run(s8), 0);
    assert_true(file_starts(svg2, "<?xml"));
    unlink(svg2);
    const char *s9[] = {"sweep", "--speeds", "5,3,1", NULL};
    assert_int_equal(run(s9), 2);
    /* sim: the golden loop's step response from rest; the DC gain is 25/10 = 2.5, so a long
     * horizon settles there; a signal file; bad signals */
    const char *m1[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--t", "0:200:401", "-f", "csv", NULL};
    assert_int_equal(run(m1), 0);
    assert_non_null(strstr(out, "t_s,y\r\n0,0\r\n"));
    const char *lastrow = strstr(out, "\r\n200,");
    assert_non_null(lastrow);
    assert_true(fabs(strtod(lastrow + 6, NULL) - 2.5) <= 1e-9);
    char sig[] = "/tmp/trike-test-sig-XXXXXX.csv";
    int fs = mkstemps(sig, 4);
    assert_true(fs >= 0);
    const char *text = "t,value\n0,1\n0.1,1\n0.2,1\n0.3,1\n";
    assert_true(write(fs, text, strlen(text)) == (ssize_t)strlen(text));
    close(fs);
    const char *m2[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--signal", sig, "-f", "json", NULL};
    assert_int_equal(run(m2), 0);
    assert_non_null(strstr(out, "\"t\": ["));
    unlink(sig);
    const char *m3[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--signal", "/nonexistent.csv", NULL};
    assert_int_equal(run(m3), 2);
    const char *m4[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--t", "1:2:10", NULL};
    assert_int_equal(run(m4), 2);
    const char *m5[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--signal", "sine:freq=-1", NULL};
    assert_int_equal(run(m5), 2);
    /* a sine above the grid's Nyquist frequency, a step too long for exp(A h): refused */
    const char *m5b[] = {"sim", "--signal", "sine:freq=1e308", "--t", "0:1:3", "--output", "yaw_rate", NULL};
    assert_int_equal(run(m5b), 2);
    assert_non_null(strstr(err, "Nyquist"));
    char sigf[] = "/tmp/trike-test-XXXXXX.csv";
    int sfd = mkstemps(sigf, 4);
    assert_true(sfd >= 0 && write(sfd, "t,w\n0,0\n1e300,1\n", 16) == 16);
    close(sfd);
    const char *m5c[] = {"sim", "--signal", sigf, "--output", "yaw_rate", NULL};
    assert_int_equal(run(m5c), 2);
    assert_non_null(strstr(err, "too long for this system"));
    unlink(sigf);
    /* the free response of x' = A x from x0 = e3: y = 25 x3, x3(0) = 1 */
    const char *m6[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--signal", "initial", "--x0", "0,0,1", "--t", "0:1:3", "-f", "csv", NULL};
    assert_int_equal(run(m6), 0);
    assert_non_null(strstr(out, "t_s,y\r\n0,25\r\n"));
    const char *m7[] = {"sim", TRIKE_TEST_DATA "/loop-golden.yaml", "--signal", "initial", "--x0", "1", NULL};
    assert_int_equal(run(m7), 2);
    const char *b6[] = {"limits", TRIKE_TEST_DATA "/loop-golden.yaml", NULL};
    assert_int_equal(run(b6), 2);
    assert_non_null(strstr(err, "limits need kind three_wheeler"));
    const char *a7[] = {"limits", TRIKE_TEST_DATA "/auto-rickshaw.yaml", "--radius", "20", "-f", "json", NULL};
    assert_int_equal(run(a7), 0);
    /* T l_s / (2 L h) g with T = 1.15, l_s = 1.3, L = 2.0, h = 0.62 */
    assert_true(fabs(json_number(out, "tip_ay") - 9.80665 * 1.15 * 1.3 / (2 * 2.0 * 0.62)) <= 1e-12);
    const char *b7[] = {"modes", TRIKE_TEST_DATA "/auto-rickshaw.yaml", "--speed", "0", NULL};
    assert_int_equal(run(b7), 2);
    assert_non_null(strstr(err, "give --speed > 0"));
    const char *b8[] = {"modes", TRIKE_TEST_DATA "/auto-rickshaw.yaml", "--set", "mass=-1", NULL};
    assert_int_equal(run(b8), 2);
    assert_non_null(strstr(err, "mass must be > 0 (kg), got -1"));
}

/* A plot of many points must not put its coordinates on the stack: 20000 frequencies (three
 * 160 kB coordinate arrays) are drawn from a thread with a 256 kB stack, which a stack-array
 * implementation overflows (it crashed `trike bode --freq 0.1:10:1000000 --plot`). */
enum { BIG_NW = 20000 };
static double big_w[BIG_NW], big_db[BIG_NW], big_ph[BIG_NW];

static void *plot_big(void *path)
{
    trike_bode b = {.cap = BIG_NW, .nw = BIG_NW, .w = big_w, .mag_db = big_db, .phase_deg = big_ph};
    for (int k = 0; k < BIG_NW; k++) {
        big_w[k] = pow(10.0, -1.0 + 3.0 * k / (BIG_NW - 1)); /* |1 / (jw + 1)| */
        big_db[k] = -10.0 * log10(1.0 + big_w[k] * big_w[k]);
        big_ph[k] = -atan(big_w[k]) * 57.29577951308232;
    }
    trike_channel_info ch = {1.0, "u", "y", NULL, NULL, NULL, NULL};
    static int rc;
    rc = trike_plot_bode(&b, &ch, path, NULL);
    return &rc;
}

static void test_plot_small_stack(void **state)
{
    (void)state;
    char png[] = "/tmp/trike-test-XXXXXX.png";
    int fd = mkstemps(png, 4);
    assert_true(fd >= 0);
    pthread_attr_t at;
    pthread_t th;
    void *res;
    assert_int_equal(pthread_attr_init(&at), 0);
    assert_int_equal(pthread_attr_setstacksize(&at, 256 * 1024), 0);
    assert_int_equal(pthread_create(&th, &at, plot_big, png), 0);
    assert_int_equal(pthread_join(th, &res), 0);
    pthread_attr_destroy(&at);
    assert_int_equal(*(int *)res, TRIKE_OK);
    close(fd);
    assert_true(file_starts(png, "\x89PNG"));
    unlink(png);
}

static long file_size(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return -1;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fclose(fp);
    return n;
}

/* -o writes through a temporary file: a command that fails leaves the old file as it was, a
   full disk exits 3 with a message, the file's mode is kept, a link keeps pointing at the
   file it names, and no temporary file is left behind */
static void test_atomic_output(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-out-XXXXXX", path[96], link[96];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/keep.yaml", dir);
    snprintf(link, sizeof link, "%s/link.yaml", dir);
    FILE *fp = fopen(path, "w");
    fputs("old\n", fp);
    fclose(fp);
    chmod(path, 0640);
    const char *bad_init[] = {"check", "--init", BAD "unknown-key.yaml", "-o", path, NULL};
    assert_int_equal(run(bad_init), 2);
    assert_int_equal(file_size(path), 4);
    const char *bad_sweep[] = {"sweep", "--speeds", "x", "-o", path, NULL};
    assert_int_equal(run(bad_sweep), 2);
    assert_int_equal(file_size(path), 4);
    assert_int_equal(symlink(path, link), 0);
    const char *good[] = {"modes", "-f", "json", "-o", link, NULL};
    assert_int_equal(run(good), 0);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0640);
    assert_true(file_size(path) > 100);
    const char *full[] = {"modes", "-o", "/dev/full", NULL};
    assert_int_equal(run(full), 3);
    assert_non_null(strstr(err, "writing '/dev/full' failed"));
    unlink(link);
    unlink(path);
    assert_int_equal(rmdir(dir), 0); /* nothing else left in it */
}

/* -o and links, owners, modes (issue 29 item 14): a symbolic link is written through, a
 * dangling one creates its target (the link was replaced by a file), a loop is refused; a
 * hard-linked file keeps its inode and its other names see the new content (the rename split
 * them); a read-only file is refused (it was overwritten); the owner and group stay where the
 * user may set them (root here: a file of another user keeps that user). */
static void test_output_links(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-links-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char a[300], b[300], t[300];
    snprintf(a, sizeof a, "%s/dangling", dir);
    snprintf(t, sizeof t, "%s/target.txt", dir);
    assert_int_equal(symlink("target.txt", a), 0);
    const char *o1[] = {"info", "-o", a, NULL};
    assert_int_equal(run(o1), 0);
    struct stat st;
    assert_true(lstat(a, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(stat(t, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0);
    snprintf(a, sizeof a, "%s/loop1", dir);
    snprintf(b, sizeof b, "%s/loop2", dir);
    assert_int_equal(symlink("loop2", a), 0);
    assert_int_equal(symlink("loop1", b), 0);
    const char *o2[] = {"info", "-o", a, NULL};
    assert_int_equal(run(o2), 2);
    assert_non_null(strstr(err, "a loop of symbolic links"));
    snprintf(a, sizeof a, "%s/h1", dir);
    snprintf(b, sizeof b, "%s/h2", dir);
    FILE *fp = fopen(a, "w");
    fputs("old\n", fp);
    fclose(fp);
    assert_int_equal(link(a, b), 0);
    struct stat s0;
    assert_int_equal(stat(a, &s0), 0);
    const char *o3[] = {"info", "-o", a, NULL};
    assert_int_equal(run(o3), 0);
    struct stat s1, s2;
    assert_true(stat(a, &s1) == 0 && stat(b, &s2) == 0);
    assert_true(s1.st_ino == s0.st_ino && s2.st_ino == s0.st_ino && s1.st_nlink == 2 && s1.st_size > 4);
    snprintf(a, sizeof a, "%s/ro", dir);
    fp = fopen(a, "w");
    fputs("keep\n", fp);
    fclose(fp);
    chmod(a, 0444);
    const char *o4[] = {"info", "-o", a, NULL};
    assert_int_equal(run(o4), 2);
    assert_non_null(strstr(err, "read-only (mode 0444)"));
    assert_true(stat(a, &st) == 0 && st.st_size == 5);
    if (geteuid() == 0) {
        snprintf(a, sizeof a, "%s/owned", dir);
        fp = fopen(a, "w");
        fclose(fp);
        assert_int_equal(chown(a, 1234, 4321), 0);
        const char *o5[] = {"info", "-o", a, NULL};
        assert_int_equal(run(o5), 0);
        assert_true(stat(a, &st) == 0 && st.st_uid == 1234 && st.st_gid == 4321 && st.st_size > 0);
        unlink(a);
    }
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* --plot by -o's rules: through a link, a dangling one creating its target, a loop and a
 * read-only file refused before the work, a hard link kept, the mode (and, as root, the owner
 * and group) kept (the plot's rename replaced the link, the file and its attributes) */
static void test_plot_links(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-plinks-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char a[300], b[300], t[300];
    struct stat st;
    snprintf(a, sizeof a, "%s/dangling.svg", dir);
    snprintf(t, sizeof t, "%s/target.svg", dir);
    assert_int_equal(symlink("target.svg", a), 0);
    const char *p1[] = {"modes", "--plot", a, "-o", "/dev/null", NULL};
    assert_int_equal(run(p1), 0);
    assert_true(lstat(a, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(stat(t, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0);
    chmod(t, 0640);
    assert_int_equal(run(p1), 0); /* written through the link again: its mode kept */
    assert_true(lstat(a, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(stat(t, &st) == 0 && (st.st_mode & 0777) == 0640);
    snprintf(a, sizeof a, "%s/loop1.svg", dir);
    snprintf(b, sizeof b, "%s/loop2.svg", dir);
    assert_int_equal(symlink("loop2.svg", a), 0);
    assert_int_equal(symlink("loop1.svg", b), 0);
    const char *p2[] = {"modes", "--plot", a, NULL};
    assert_int_equal(run(p2), 2);
    assert_non_null(strstr(err, "a loop of symbolic links"));
    assert_int_equal(strlen(out), 0); /* refused before the work */
    snprintf(a, sizeof a, "%s/h1.svg", dir);
    snprintf(b, sizeof b, "%s/h2.svg", dir);
    FILE *fp = fopen(a, "w");
    fputs("old\n", fp);
    fclose(fp);
    assert_int_equal(link(a, b), 0);
    struct stat s0, s1, s2;
    assert_int_equal(stat(a, &s0), 0);
    const char *p3[] = {"modes", "--plot", a, "-o", "/dev/null", NULL};
    assert_int_equal(run(p3), 0);
    assert_true(stat(a, &s1) == 0 && stat(b, &s2) == 0);
    assert_true(s1.st_ino == s0.st_ino && s2.st_ino == s0.st_ino && s1.st_nlink == 2 && s2.st_size > 4);
    snprintf(a, sizeof a, "%s/ro.svg", dir);
    fp = fopen(a, "w");
    fputs("keep\n", fp);
    fclose(fp);
    chmod(a, 0444);
    const char *p4[] = {"modes", "--plot", a, NULL};
    assert_int_equal(run(p4), 2);
    assert_non_null(strstr(err, "read-only (mode 0444)"));
    assert_true(stat(a, &st) == 0 && st.st_size == 5);
    if (geteuid() == 0) {
        snprintf(a, sizeof a, "%s/owned.svg", dir);
        fp = fopen(a, "w");
        fclose(fp);
        assert_int_equal(chown(a, 1234, 4321), 0);
        const char *p5[] = {"modes", "--plot", a, "-o", "/dev/null", NULL};
        assert_int_equal(run(p5), 0);
        assert_true(stat(a, &st) == 0 && st.st_uid == 1234 && st.st_gid == 4321 && st.st_size > 0);
    }
    /* a file whose mode denies its owner reading (0200): drawn at 0600 and given the mode at
       the rename (PLplot could not open a temporary file that took it first, exited 1 and left
       it: a review). Root reads anything, so as nobody where the test runs as root. */
    if (geteuid() == 0) {
        char nd[] = "/tmp/trike-pnobody-XXXXXX"; /* a folder of its own: dir is 0700 */
        assert_non_null(mkdtemp(nd));
        assert_int_equal(chown(nd, 65534, 65534), 0);
        for (int round = 0; round < 2; round++) {
            pid_t pid = fork();
            if (pid == 0) {
                int null = open("/dev/null", O_WRONLY);
                dup2(null, 1);
                dup2(null, 2);
                if (setgid(65534) != 0 || setuid(65534) != 0 || chdir(nd) != 0)
                    _exit(126);
                if (round == 1 && chmod("q.svg", 0200) != 0)
                    _exit(125);
                execl(TRIKE_CLI_PATH, TRIKE_CLI_PATH, "modes", "--speed", "3", "--plot", "q.svg", (char *)NULL);
                _exit(127);
            }
            int status;
            waitpid(pid, &status, 0);
            if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
                fail_msg("the plot as nobody, round %d: status %d", round, status);
        }
        snprintf(a, sizeof a, "%s/q.svg", nd);
        assert_true(stat(a, &st) == 0 && (st.st_mode & 0777) == 0200 && st.st_size > 1000);
        DIR *dn = opendir(nd);
        for (struct dirent *e; dn && (e = readdir(dn));)
            if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
                fail_msg("left behind as nobody: %s", e->d_name);
        closedir(dn);
        unlink(a);
        assert_int_equal(rmdir(nd), 0);
    }
    /* no temporary file left beside any of them */
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            fail_msg("left behind: %s", e->d_name);
    closedir(d);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* trike export: the JSON's A read back gives the model's eigenvalues bit for bit (every number
   shortest-exact), the CSV has one row per matrix entry, the script builds sys = ss(...) */
static void test_export(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-export-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    const char *args[] = {"export", "--speed", "8.33", "-o", path, NULL};
    assert_int_equal(run(args), 0);
    struct fy_document *doc = fy_document_build_from_file(NULL, path);
    assert_non_null(doc);
    struct fy_node *A = ts_at(fy_document_root(doc), "/A");
    const int n = ts_count(A);
    trike_mat Am;
    ts_matrix(A, &Am);
    trike_model *m;
    trike_eval *ev;
    const trike_ss *sys = ts_default_at(8.33, &m, &ev);
    assert_int_equal(n, sys->n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            assert_true(TRIKE_MAT_AT(Am, i, j) == TRIKE_MAT_AT(sys->A, i, j));
    assert_int_equal(ts_count(ts_at(fy_document_root(doc), "/states")), n);
    fy_document_destroy(doc);
    trike_mat_free(&Am);
    const char *csv[] = {"export", "--speed", "8.33", "-f", "csv", NULL};
    assert_int_equal(run(csv), 0);
    assert_int_equal(lines(out), 1 + n * n + n * sys->m + sys->p * n + sys->p * sys->m);
    const char *mf[] = {"export", "-f", "m", NULL};
    assert_int_equal(run(mf), 0);
    assert_non_null(strstr(out, "sys = ss(A, B, C, D, 'StateName', {'lateral_velocity'"));
    const char *bad[] = {"export", "-f", "xml", NULL};
    assert_int_equal(run(bad), 2);
    /* -o FILE.csv or .m picks the format (it wrote JSON), and --format=m is the same as -f m */
    char xf[] = "/tmp/trike-test-XXXXXX.csv";
    close(mkstemps(xf, 4));
    const char *oc[] = {"export", "-o", xf, NULL};
    assert_int_equal(run(oc), 0);
    assert_true(file_starts(xf, "matrix,row,column"));
    unlink(xf);
    const char *fm[] = {"export", "--format=m", NULL};
    assert_int_equal(run(fm), 0);
    assert_non_null(strstr(out, "sys = ss(A, B, C, D"));
    /* the script in Octave's control package, where it is installed (the suite does not need
       it): sys is an ss object whose A has trike's eigenvalues, to the rounding of two
       eigensolvers on this A (the modes' condition numbers reach 1.4e4 and ||A|| 7e5: 1e-6
       absolute, each Octave eigenvalue against the nearest of trike's) */
    if (access("/usr/bin/octave-cli", X_OK) == 0) {
        char mfile[] = "/tmp/trike-test-XXXXXX.m", ofile[] = "/tmp/trike-test-XXXXXX.txt";
        close(mkstemps(mfile, 2));
        close(mkstemps(ofile, 4));
        const char *mo[] = {"export", "--speed", "8.33", "-o", mfile, NULL};
        assert_int_equal(run(mo), 0);
        char cmd[1024];
        snprintf(cmd, sizeof cmd,
                 "/usr/bin/octave-cli --no-gui --eval \"pkg load control; run('%s'); assert(isa(sys, 'ss')); "
                 "e = eig(sys.A); printf('%%.17g %%.17g\\n', [real(e) imag(e)]');\" > %s 2>/dev/null",
                 mfile, ofile);
        assert_int_equal(system(cmd), 0);
        trike_modal_ws *mw;
        trike_modes md;
        assert_int_equal(trike_modal_ws_alloc(&mw, n), TRIKE_OK);
        assert_int_equal(trike_modes_alloc(&md, n, n), TRIKE_OK);
        assert_int_equal(trike_modal(&sys->A, 0, &md, mw), TRIKE_OK);
        double complex lam[64];
        int nl = 0;
        for (int k = 0; k < md.count; k++) {
            lam[nl++] = md.mode[k].eigenvalue;
            if (cimag(md.mode[k].eigenvalue) != 0.0)
                lam[nl++] = conj(md.mode[k].eigenvalue);
        }
        assert_int_equal(nl, n);
        FILE *f = fopen(ofile, "r");
        assert_non_null(f);
        double re, im, worst = 0.0;
        int got = 0;
        while (fscanf(f, "%lf %lf", &re, &im) == 2) {
            const double complex z = re + I * im;
            worst = fmax(worst, cabs(ts_nearest(lam, nl, z) - z));
            got++;
        }
        fclose(f);
        assert_int_equal(got, n);
        print_message("export in Octave: eig(sys.A) within %.2g of trike's\n", worst);
        assert_true(worst <= 1e-6);
        trike_modes_free(&md);
        trike_modal_ws_free(mw);
        unlink(mfile);
        unlink(ofile);
    } else {
        print_message("export in Octave: skipped (no /usr/bin/octave-cli)\n");
    }
    trike_eval_free(ev);
    trike_model_free(m);
    unlink(path);
}

/* help for mistakes: the nearest command, option, --set key (reported as the override, not
   as a place in the model file) and channel name */
static void test_suggestions(void **state)
{
    (void)state;
    static const struct {
        const char *args[6];
        const char *needle;
    } cases[] = {
        {{"mdoes", NULL}, "unknown command 'mdoes': did you mean 'modes'?"},
        {{"modes", "--speeed", "3", NULL}, "unknown option '--speeed': did you mean '--speed'?"},
        {{"modes", "--set", "steering.trial=0.08", NULL},
         "--set steering.trial=0.08: unknown key 'trial' in steering: did you mean 'trail'?"},
        {{"tf", "--input", "T_stere", "--output", "yaw_rate", NULL}, "did you mean 'T_steer'?"},
        /* issue 25: a command's own option is suggested too, an index out of range names the range */
        {{"sweep", "--thread", "2", NULL}, "unknown option '--thread': did you mean '--threads'?"},
        {{"tf", "--input", "99", "--output", "yaw_rate", NULL}, "or give an index 1..7)"},
        {{"modes", "--progress", NULL}, "option '--progress' belongs to trike sweep"},
        {{"ride", "--rod", "x", NULL}, "did you mean '--road'?"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(cases[i].args);
        if (rc != 2 || !strstr(err, cases[i].needle))
            fail_msg("case %zu: exit %d: %s", i, rc, err);
    }
    assert_null(trike_closest("zzzzzz", (const char *const[]){"modes", "sweep", NULL}, -1));
}

static int svg_texts(const char *path, char *out, size_t cap, int *outside, long *bytes);

/* Issue 25's small surprises, each as it was met: a bad --plot name refused before the table
 * is printed; -o m.yaml refused (it wrote a text table); --freq 5.57 echoed as 5.57, not
 * 5.570000000000001; a model on stdin named <stdin> in errors; a model piped to a command
 * given no MODEL is noted, not silently replaced by the default vehicle. */
static void test_face_value(void **state)
{
    (void)state;
    const char *p1[] = {"modes", "--plot", "/nonexistent-dir/x.svg", NULL};
    assert_int_equal(run(p1), 2);
    assert_string_equal(out, "");
    assert_non_null(strstr(err, "no such folder"));
    mkdir("/tmp/trike-face-dir.svg", 0700); /* a folder: it got past the check and failed late */
    const char *p3[] = {"modes", "--plot", "/tmp/trike-face-dir.svg", NULL};
    assert_int_equal(run(p3), 2);
    assert_string_equal(out, "");
    rmdir("/tmp/trike-face-dir.svg");
    const char *p2[] = {"modes", "--plot", "pz.pdf", NULL};
    assert_int_equal(run(p2), 2);
    assert_string_equal(out, "");
    assert_int_equal(lines(err), 1);
    const char *o1[] = {"modes", "-o", "/tmp/trike-face-value.yaml", NULL};
    assert_int_equal(run(o1), 2);
    assert_non_null(strstr(err, "give --format"));
    assert_int_equal(access("/tmp/trike-face-value.yaml", F_OK), -1);
    const char *f1[] = {"bode", "--input", "T_steer", "--output", "yaw_rate", "--freq", "5.57,0.3", "-f", "csv", NULL};
    assert_int_equal(run(f1), 0);
    assert_non_null(strstr(out, "\n5.57,"));
    assert_non_null(strstr(out, "\n0.3,"));
    /* an unstable channel's step has no figures, and says why (item 2) */
    const char *u1[] = {"sim", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speed", "2", "--input", "T_steer",
                        "--output", "roll", "--t", "0:5:6", "-f", "json", NULL};
    assert_int_equal(run(u1), 0);
    assert_non_null(strstr(out, "\"final_value\": null"));
    assert_non_null(strstr(out, "\"overshoot_pct\": null"));
    assert_non_null(strstr(out, "\"peak\": null"));
    assert_non_null(strstr(out, "\"reason\": \"unstable: poles at 2.68"));
    /* a channel like s^2 starts at +180 deg, as MATLAB's bode (it ran -180 -> -450: item 7) */
    const char *q1[] = {"bode", TRIKE_EXAMPLES "/quarter-car.yaml", "--input", "road", "--output", "body_acc",
                        "--freq", "0.01", "-f", "csv", NULL};
    assert_int_equal(run(q1), 0);
    const char *row = strchr(out, '\n') + 1, *ph = strrchr(row, ',') + 1;
    if (!(strtod(ph, NULL) > 179.0 && strtod(ph, NULL) <= 180.0))
        fail_msg("quarter car road -> body_acc at 0.01 Hz: phase %s", ph);
    /* tf --plot: the pole-zero map with its guides (deliverable) */
    const char *z1[] = {"tf", "--input", "T_steer", "--output", "yaw_rate", "--plot", "/tmp/trike-face-pz.svg", "-o",
                        "/dev/null", NULL};
    assert_int_equal(run(z1), 0);
    static char ztexts[1 << 14];
    int zout;
    long zbytes;
    svg_texts("/tmp/trike-face-pz.svg", ztexts, sizeof ztexts, &zout, &zbytes);
    assert_non_null(strstr(ztexts, "grey: constant zeta (rays) and w_n [rad/s] (circles)"));
    assert_non_null(strstr(ztexts, "\n0.5\n"));
    unlink("/tmp/trike-face-pz.svg");
    /* margins (item 3): the headline is MATLAB's, the phase margin closest to 0 deg; the automatic
     * Bode grid reaches past every crossing; a loop's header names its law, and a phase that
     * reaches -180 deg only at w = inf is said so */
    const char *m1[] = {"margins", "--input", "road_front", "--output", "body_acc", "-f", "json", NULL};
    assert_int_equal(run(m1), 0);
    const char *pm = strstr(out, "\"pm_deg\": ");
    assert_non_null(pm);
    const double pmv = strtod(pm + 10, NULL);
    if (!(fabs(pmv) < 1.0))
        fail_msg("road_front -> body_acc: pm headline %g deg, not the crossing near 0 deg", pmv);
    const char *b1[] = {"bode", "--input", "road_front", "--output", "body_acc", "-f", "csv", NULL};
    assert_int_equal(run(b1), 0);
    const char *lastline = out + strlen(out) - 2;
    while (lastline > out && *lastline != '\n')
        lastline--;
    const double wlast = strtod(strchr(lastline, ',') + 1, NULL);
    if (!(wlast > 3.0 * 25000.0)) /* the high gain crossover, half a decade beyond */
        fail_msg("the automatic grid ends at %g rad/s, before the gain crossover near 25000 rad/s", wlast);
    const char *l1[] = {"margins", "--loop", "T_steer:steer:300", NULL};
    assert_int_equal(run(l1), 0);
    assert_true(!strncmp(out, "loop T_steer = -300 steer,", 26));
    assert_non_null(strstr(out, "gain margin   inf: the phase reaches -180 deg only as w -> inf"));
    /* --vary's progress on stderr, and its line ended before an error at a point */
    const char *v1[] = {"sweep", "--vary", "mass=600:-200:5", "--speeds", "1:20:10", "--threads", "1", "--progress", NULL};
    assert_int_equal(run(v1), 2);
    const char *verr = strstr(err, "trike: <default>: mass must be > 0 (kg), got 0 (at mass=0)");
    assert_non_null(strstr(err, "trike: sweep --vary: 1/5 points"));
    assert_true(verr && verr > err && verr[-1] == '\n');
    /* issue 29: a weight that overflows (1 / 1e-320) printed -nan as a dominance; /dev/zero was
       read for 1 GiB before its NUL was refused */
    const char *n1[] = {"modes", "--set", "wheels.front.cornering_stiffness=1e-320", "-f", "csv", NULL};
    assert_int_equal(run(n1), 0);
    assert_null(strstr(out, "nan)"));
    assert_null(strstr(out, ",nan"));
    const char *dz[] = {"modes", "/dev/zero", NULL};
    assert_int_equal(run(dz), 2);
    assert_non_null(strstr(err, "/dev/zero:1:1: a NUL byte"));
    /* a --set value at the byte offset of a lifted (large) matrix is not that matrix (issue 29
       item 7: C='<blanks>"abc"' took K's values, exit 0) */
    {
        static char text[8192], val[4096];
        size_t k = (size_t)snprintf(text, sizeof text, "format: trike/1\nkind: second_order\nM: [");
        for (int i = 0; i < 20; i++) {
            k += (size_t)snprintf(text + k, sizeof text - k, "%s[", i ? ", " : "");
            for (int j = 0; j < 20; j++)
                k += (size_t)snprintf(text + k, sizeof text - k, "%s%d", j ? ", " : "", i == j);
            k += (size_t)snprintf(text + k, sizeof text - k, "]");
        }
        k += (size_t)snprintf(text + k, sizeof text - k, "]\nK: [");
        const size_t at = k - 1; /* the '[' of K's rows */
        for (int i = 0; i < 20; i++) {
            k += (size_t)snprintf(text + k, sizeof text - k, "%s[", i ? ", " : "");
            for (int j = 0; j < 20; j++)
                k += (size_t)snprintf(text + k, sizeof text - k, "%s%d", j ? ", " : "", i == j ? i + 1 : 0);
            k += (size_t)snprintf(text + k, sizeof text - k, "]");
        }
        snprintf(text + k, sizeof text - k, "]\n");
        char lp[] = "/tmp/trike-lift-XXXXXX";
        int lf = mkstemp(lp);
        assert_true(lf >= 0 && write(lf, text, strlen(text)) == (ssize_t)strlen(text));
        close(lf);
        memcpy(val, "C=", 2);
        memset(val + 2, ' ', at);
        snprintf(val + 2 + at, sizeof val - 2 - at, "\"abc\"");
        const char *l1[] = {"modes", lp, "--set", val, NULL};
        assert_int_equal(run(l1), 2);
        assert_non_null(strstr(err, "C must be a matrix"));
        unlink(lp);
    }
    /* a message that only quotes "out of memory" is bad usage, not the machine's limit */
    const char *om[] = {"modes", "-f", "out of memory", NULL};
    assert_int_equal(run(om), 2);
    /* an overflow only in outputs not asked for is no warning */
    const char *ov2[] = {"sim", TRIKE_TEST_DATA "/overflow.yaml", "--t", "0:100:11", "--output", "x2", "-f", "csv", NULL};
    assert_int_equal(run(ov2), 0);
    assert_string_equal(err, "");
    /* a ride on a file profile: the default time stops at the profile's end, and a grid that
       reaches it exactly is not past it */
    {
        char pp[] = "/tmp/trike-prof-XXXXXX";
        int pf = mkstemp(pp);
        const char prof[] = "0,0\n10,0.01\n50,0\n";
        assert_true(pf >= 0 && write(pf, prof, sizeof prof - 1) == (ssize_t)(sizeof prof - 1));
        close(pf);
        char spec[64];
        snprintf(spec, sizeof spec, "file:%s", pp);
        const char *r1[] = {"ride", "--road", spec, "--speed", "7", "-o", "/dev/null", NULL};
        assert_int_equal(run(r1), 0);
        const char *r2[] = {"ride", "--road", spec, "--speed", "7", "--t", "0:7.142857142857143:101", "-o", "/dev/null", NULL};
        assert_int_equal(run(r2), 0);
        const char *r3[] = {"ride", "--road", spec, "--speed", "7", "--t", "0:8:101", "-o", "/dev/null", NULL};
        assert_int_equal(run(r3), 2);
        unlink(pp);
    }
    /* a response that overflows is said so and exits 3 (it printed inf with exit 0) */
    const char *ov1[] = {"sim", TRIKE_TEST_DATA "/overflow.yaml", "--t", "0:80:81", "-f", "csv", NULL};
    assert_int_equal(run(ov1), 3);
    assert_non_null(strstr(err, "x1 is not finite from t = 72 s"));
    assert_non_null(strstr(out, "\n80,inf,1\r\n") ? out : strstr(out, "\n80,inf,1"));
    /* stdin: a model with an error names <stdin>; with no MODEL a waiting model is noted */
    char path[] = "/tmp/trike-face-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char bad[] = "model: three_wheeler\nmass: {total: -1}\n";
    assert_true(write(fd, bad, sizeof bad - 1) == (ssize_t)(sizeof bad - 1));
    close(fd);
    ts_cli_stdin(path);
    const char *s1[] = {"modes", "-", NULL};
    assert_int_equal(run(s1), 2);
    assert_true(!strncmp(err, "trike: <stdin>:", 15));
    const char *s2[] = {"modes", "-q", NULL};
    assert_int_equal(run(s2), 0);
    assert_non_null(strstr(err, "standard input is not read"));
    ts_cli_stdin(NULL);
    assert_int_equal(run(s2), 0);
    assert_string_equal(err, "");
    unlink(path);
}

/* -o FILE.json picks JSON when --format does not say; more arguments than a command takes
   are an error, not silently dropped */
static void test_output_extension(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-ext-XXXXXX.json";
    int fd = mkstemps(path, 5);
    assert_true(fd >= 0);
    close(fd);
    const char *args[] = {"modes", "-o", path, NULL};
    assert_int_equal(run(args), 0);
    FILE *fp = fopen(path, "r");
    assert_true(fp && fgetc(fp) == '{');
    fclose(fp);
    unlink(path);
    const char *many[300];
    many[0] = "limits";
    for (int i = 1; i < 299; i++)
        many[i] = "-q";
    many[299] = NULL;
    assert_int_equal(run(many), 2);
    assert_non_null(strstr(err, "too many arguments"));
}

/* trike bode at several speeds: one response per speed on one grid; CSV rows are the
 * single-speed rows with the speed in front, JSON the list of the single-speed objects */
static void test_bode_speeds(void **state)
{
    (void)state;
    static char one[2][1 << 12];
    for (int r = 0; r < 2; r++) {
        const char *a[] = {"bode", "--speed", r ? "8" : "4", "--freq", "0.5,1", "-f", "csv", NULL};
        assert_int_equal(run(a), 0);
        snprintf(one[r], sizeof one[r], "%s", strchr(out, '\n') + 1); /* the rows */
    }
    const char *m[] = {"bode", "--speed", "4,8", "--freq", "0.5,1", "-f", "csv", NULL};
    assert_int_equal(run(m), 0);
    assert_int_equal(lines(out), 5);
    assert_true(!strncmp(out, "speed_m_s,freq_hz,w_rad_s,", 26));
    for (int r = 0; r < 2; r++) /* each single-speed row, prefixed with its speed */
        for (char *row = one[r], *end; (end = strstr(row, "\r\n")); row = end + 2) {
            char want[512];
            snprintf(want, sizeof want, "\n%s,%.*s\r\n", r ? "8" : "4", (int)(end - row), row);
            if (!strstr(out, want))
                fail_msg("missing row %s", want);
        }
    static char single[1 << 16];
    const char *j1[] = {"bode", "--speed", "8", "--freq", "0.5,1", "-f", "json", NULL};
    assert_int_equal(run(j1), 0);
    snprintf(single, sizeof single, "%s", out);
    const char *jm[] = {"bode", "--speed", "4,8", "--freq", "0.5,1", "-f", "json", NULL};
    assert_int_equal(run(jm), 0);
    assert_true(!strncmp(out, "[\n  {\n    \"speed\": 4,\n", 22));
    /* the second object is the single-speed document indented by one level */
    static char ind[1 << 17];
    size_t k = 0;
    for (const char *p = single; *p && k + 4 < sizeof ind; p++) {
        if (p == single || p[-1] == '\n')
            if (*p) {
                ind[k++] = ' ';
                ind[k++] = ' ';
            }
        ind[k++] = *p;
    }
    ind[k] = '\0';
    ind[k - 1] = '\0'; /* its final line end: the list goes on with "]" */
    if (!strstr(out, ind + 2))
        fail_msg("the 8 m/s object differs from the single-speed output:\n%s\n---\n%s", out, ind);
    const char *big[] = {"bode", "--speed", "1:20:65", NULL};
    assert_int_equal(run(big), 2);
    assert_non_null(strstr(err, "at most 64 speeds"));
}

/* occurrences of needle in the file */
/* the whole file (at most 4 MiB) NUL-terminated, in a buffer of its own; its size in *n */
static const char *file_text(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    static char buf[1 << 22];
    *n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[*n] = '\0';
    return buf;
}

static int count_in_file(const char *path, const char *needle)
{
    size_t n;
    const char *buf = file_text(path, &n);
    int c = 0;
    for (const char *p = buf; (p = strstr(p, needle)); p++)
        c++;
    return c;
}

/* trike modes --plot: the pole map at one and at many speeds, PNG and SVG; its crosses are
 * line paths, not font glyphs (the SVG's text elements do not grow with the points); and
 * trike margins --plot, the Nyquist plot */
static void test_pole_map(void **state)
{
    (void)state;
    char png[] = "/tmp/trike-test-XXXXXX.png", svg[] = "/tmp/trike-test-XXXXXX.svg";
    close(mkstemps(png, 4));
    close(mkstemps(svg, 4));
    const char *a[] = {"modes", "--speeds", "2,5,8", "--plot", png, NULL};
    assert_int_equal(run(a), 0);
    assert_true(file_starts(png, "\x89PNG"));
    const char *b[] = {"modes", "--speeds", "1:20:40", "--plot", svg, "-f", "csv", NULL};
    assert_int_equal(run(b), 0);
    assert_true(file_starts(svg, "<?xml"));
    const int texts40 = count_in_file(svg, "<text");
    const char *c[] = {"modes", "--speeds", "1:20:4", "--plot", svg, NULL};
    assert_int_equal(run(c), 0);
    const int texts4 = count_in_file(svg, "<text");
    if (texts40 > texts4 + 4) /* 40 x 10 modes as glyphs would be 400 more */
        fail_msg("the SVG has %d text elements for 40 speeds, %d for 4", texts40, texts4);
    /* the Nyquist plot of margins, at one speed and at three; more than 7 is refused */
    const char *n1[] = {"margins", "--plot", png, NULL};
    assert_int_equal(run(n1), 0);
    assert_true(file_starts(png, "\x89PNG"));
    const char *n3[] = {"margins", "--speeds", "4,8,12", "--plot", svg, NULL};
    assert_int_equal(run(n3), 0);
    assert_true(file_starts(svg, "<?xml"));
    const char *n8[] = {"margins", "--speeds", "1:20:8", "--plot", svg, NULL};
    assert_int_equal(run(n8), 2);
    assert_non_null(strstr(err, "at most 7 speeds"));
    unlink(png);
    unlink(svg);
}

/* JSON strings as libfyaml's emitter writes them, from the streamed writers (bode) as from
 * the document ones (tf): raw unless a quote, backslash or control character forces escapes,
 * then also DEL, U+0085, U+00A0, U+2028, U+2029, U+FEFF and surrogate pairs, hex upper case */
static void test_json_escapes(void **state)
{
    (void)state;
    static const char *const want[] = {"\"a\\u0001b\"", "\"c\\u001Fd\"", "\"e\x7fz\"", "\"f\xc2\xa0g\"",
                                       "\"h\xf0\x9f\x98\x80\"", "\"plain\xc3\xa9\"", "\"q\\\"x\\u00A0\"",
                                       "\"r\\u0001\\b\\u2028\\u0085\\uFEFF\""};
    for (int k = 0; k < 8; k++) {
        char idx[8], line[256];
        snprintf(idx, sizeof idx, "%d", k + 1);
        snprintf(line, sizeof line, "\"output\": %s,", want[k]);
        const char *b[] = {"bode", TRIKE_TEST_DATA "/escaped-names.yaml", "--output", idx, "--freq", "1", "-f", "json", NULL};
        assert_int_equal(run(b), 0);
        if (!strstr(out, line))
            fail_msg("bode, output %d: no %s in\n%s", k + 1, line, out);
        const char *t[] = {"tf", TRIKE_TEST_DATA "/escaped-names.yaml", "--output", idx, "-f", "json", NULL};
        assert_int_equal(run(t), 0);
        if (!strstr(out, line))
            fail_msg("tf, output %d: no %s", k + 1, line);
    }
}

/* the texts of an SVG as PLplot writes them (characters as &#xNN; inside <tspan>), decoded
 * and joined with '\n'; the count of <text> elements whose anchor lies outside the page */
static int svg_texts(const char *path, char *out, size_t cap, int *outside, long *bytes)
{
    size_t n;
    const char *buf = file_text(path, &n);
    *bytes = (long)n;
    size_t o = 0;
    int count = 0;
    *outside = 0;
    for (const char *p = buf; (p = strstr(p, "<text")); p++) {
        const char *m = strstr(p, "transform=\"matrix(");
        double a, b, c, d, e, f;
        if (m && sscanf(m + 18, "%lf %lf %lf %lf %lf %lf", &a, &b, &c, &d, &e, &f) == 6 &&
            !(e >= 0.0 && e <= 960.0 && f >= 0.0 && f <= 720.0))
            (*outside)++;
        const char *t = strstr(p, "<tspan");
        t = t ? strchr(t, '>') : NULL;
        if (!t)
            continue;
        for (t++; *t && *t != '<' && o + 2 < cap; ) {
            unsigned v;
            int used;
            if (sscanf(t, "&#x%x;%n", &v, &used) == 1) {
                out[o++] = (char)v;
                t += used;
            } else {
                out[o++] = *t++;
            }
        }
        out[o++] = '\n';
        count++;
    }
    out[o] = '\0';
    return count;
}

/* the sweep plot's SVG: every axis label, pane title and branch label is written whole (the
 * first character of each too: renderers were reported to show "atural frequency"), every
 * text's anchor is on the page, and a 234-speed sweep stays small (the root locus marks at
 * most 64 speeds) */
static void test_sweep_svg(void **state)
{
    (void)state;
    char svg[] = "/tmp/trike-test-XXXXXX.svg";
    close(mkstemps(svg, 4));
    const char *a[] = {"sweep", "--speeds", "1:20:234", "--plot", svg, "-o", "/dev/null", NULL};
    assert_int_equal(run(a), 0);
    static char texts[1 << 16];
    int outside;
    long bytes;
    const int nt = svg_texts(svg, texts, sizeof texts, &outside, &bytes);
    print_message("sweep SVG: %d texts, %ld bytes\n", nt, bytes);
    static const char *const want[] = {"\nnatural frequency [Hz]\n", "\ndamping ratio [-]\n", "\nspeed [m/s]\n",
                                       "\nreal part [1/s]\n", "\nimaginary part [rad/s]\n", "\nwobble\n", "\nyaw/sideslip\n",
                                       "\nbounce\n", "\noscillatory modes against speed\n"};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++)
        if (!strstr(texts, want[i]))
            fail_msg("the sweep SVG lacks the text '%s'", want[i] + 1);
    assert_int_equal(outside, 0);
    assert_true(bytes < 500000);
    /* the bicycle's capsize, a real mode unstable above 6.02 m/s, is in the real-part pane and
       its legend (issue 25 item 5: only oscillatory branches were drawn) */
    const char *b[] = {"sweep", TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "--speeds", "0:10:101", "--plot", svg, "-o",
                       "/dev/null", NULL};
    assert_int_equal(run(b), 0);
    svg_texts(svg, texts, sizeof texts, &outside, &bytes);
    if (!strstr(texts, "\nreal parts (> 0: unstable), sign changes dashed\n") || !strstr(texts, "\nroll (real)\n"))
        fail_msg("the bicycle's sweep SVG lacks the real-part pane or its real modes:\n%s", texts);
    unlink(svg);
}

/* bode --plot marks the margins of the golden loop (gm 3.6 = 11.1 dB, pm 29.1 deg: MATLAB's
 * margin documentation, tests/data/margins-golden.json) and names the model in its title */
static void test_bode_margins_svg(void **state)
{
    (void)state;
    char svg[] = "/tmp/trike-test-XXXXXX.svg";
    close(mkstemps(svg, 4));
    const char *a[] = {"bode", TRIKE_TEST_DATA "/loop-golden.yaml", "--plot", svg, "-o", "/dev/null", NULL};
    assert_int_equal(run(a), 0);
    static char texts[1 << 16];
    int outside;
    long bytes;
    svg_texts(svg, texts, sizeof texts, &outside, &bytes);
    assert_non_null(strstr(texts, "\nGM 11.1 dB\n"));
    assert_non_null(strstr(texts, "\nPM 29.1 deg\n"));
    assert_non_null(strstr(texts, "golden loop 1: y / e at u = 0 m/s"));
    assert_int_equal(outside, 0);
    unlink(svg);
}

/* text tables fit 120 columns: the modes' labels wrap and their dominant coordinates go under
 * each row, info's long lists wrap; nothing is lost (the coordinates are those of the CSV: the
 * two strings are a regression baseline of trike's own output, the layout under test) */
static void test_table_width(void **state)
{
    (void)state;
    static const char *const cmds[][4] = {{"modes", NULL}, {"sweep", "--speeds", "1:20:5", NULL}, {"info", NULL},
                                         {"modes", "--speed", "3", NULL}};
    for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; c++) {
        assert_int_equal(run(cmds[c]), 0);
        int w = 0, worst = 0;
        for (const char *p = out; *p; p++) {
            if (*p == '\n') {
                worst = w > worst ? w : worst;
                w = 0;
            } else if (((unsigned char)*p & 0xC0) != 0x80) {
                w++;
            }
        }
        if (worst > 120)
            fail_msg("trike %s: a line of %d columns", cmds[c][0], worst);
    }
    const char *m[] = {"modes", NULL};
    assert_int_equal(run(m), 0);
    assert_non_null(strstr(out, "dominant coordinates: steer(1.00) yaw_rate(0.67) lateral_velocity(0.63)\n"));
    const char *mc[] = {"modes", "-f", "csv", NULL};
    assert_int_equal(run(mc), 0);
    assert_non_null(strstr(out, "wobble,steer(1.00);yaw_rate(0.67);lateral_velocity(0.63)"));
}

/* UTF-8 names in plots: legends wrapped and titles cut at character boundaries, never inside
 * a character (PLplot then drops the text with "UTF-8 string is malformed") */
static void test_utf8_plot_labels(void **state)
{
    (void)state;
    char svg[] = "/tmp/trike-test-XXXXXX.svg";
    close(mkstemps(svg, 4));
    const char *a[] = {"sweep", TRIKE_TEST_DATA "/utf8-names.yaml", "--speeds", "1:2:3", "--plot", svg, "-o", "/dev/null",
                       NULL};
    assert_int_equal(run(a), 0);
    assert_null(strstr(err, "malformed"));
    assert_true(count_in_file(svg, "&#x3a9;") > 0); /* the legend's Omega */
    const char *b[] = {"bode", TRIKE_TEST_DATA "/utf8-names.yaml", "--plot", svg, "-o", "/dev/null", NULL};
    assert_int_equal(run(b), 0);
    assert_null(strstr(err, "malformed"));
    assert_true(count_in_file(svg, "&#x3a9;") > 0); /* the title's */
    unlink(svg);
}


/* issue 27: trike boundary and trike tune give the library's numbers (bit for bit through JSON's
   shortest round-trip decimals), keep the exit-status contract and refuse bad input */
static void test_design_cli(void **state)
{
    (void)state;
    const char *b1[] = {"boundary", TRIKE_TEST_DATA "/two-oscillators.yaml", "--param", "C.0.1.1=-45:10", "--speed",
                        "0.5:12", "-f", "json", NULL};
    assert_int_equal(run(b1), 0);
    struct fy_document *doc = fy_document_build_from_string(NULL, out, strlen(out));
    assert_non_null(doc);
    struct fy_node *root = fy_document_root(doc);
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/two-oscillators.yaml", NULL, 0, &m, &d), TRIKE_OK);
    trike_design_param p = {"C.0.1.1", -45.0, 10.0, 1};
    trike_boundary_opts bo = {0.5, 12.0, 0, 0, 0, 0, 1};
    trike_boundary b;
    assert_int_equal(trike_boundary_run(m, &p, 1, &bo, &b, &d), TRIKE_OK);
    assert_int_equal(ts_count(ts_at(root, "/curves")), b.ncurves);
    for (int c = 0; c < b.ncurves; c++) {
        char path[96];
        snprintf(path, sizeof path, "/curves/%d/points", c);
        assert_int_equal(ts_count(ts_at(root, path)), b.curve[c].npts);
        for (int i = 0; i < b.curve[c].npts; i++)
            for (int q = 0; q < 2; q++) {
                snprintf(path, sizeof path, "/curves/%d/points/%d/%d", c, i, q);
                assert_true(ts_num(ts_at(root, path)) == b.curve[c].pt[i][q]);
            }
    }
    assert_int_equal(ts_count(ts_at(root, "/folds")), 1);
    assert_true(ts_num(ts_at(root, "/folds/0/0")) == b.fold[0].p);
    assert_int_equal(ts_count(ts_at(root, "/crossings")), 1);
    trike_boundary_free(&b);
    trike_model_free(m);
    fy_document_destroy(doc);
    /* the table names the fold and the crossing */
    b1[7] = "table";
    assert_int_equal(run(b1), 0);
    assert_non_null(strstr(out, "C.0.1.1 = 9, speed 3 m/s"));
    assert_non_null(strstr(out, "cross"));
    /* tune: the nominal model fails: exit 1, said on stderr; meets: intervals in JSON */
    const char *t1[] = {"tune", "--require", "zeta(wobble)>=0.1", "--param", "steering.damping", "--speed", "1:16",
                        NULL};
    assert_int_equal(run(t1), 1);
    assert_non_null(strstr(err, "the nominal model fails zeta(wobble)>=0.1"));
    const char *t2[] = {"tune", TRIKE_TEST_DATA "/two-oscillators.yaml", "--require", "stable", "--param",
                        "C.0.1.1", "--speed", "0.5:8", "--set", "C.0.1.1=12", "--minimize", "C.0.1.1", "-f", "json",
                        NULL};
    assert_int_equal(run(t2), 0);
    doc = fy_document_build_from_string(NULL, out, strlen(out));
    assert_non_null(doc);
    root = fy_document_root(doc);
    const double lo = ts_num(ts_at(root, "/intervals/C.0.1.1/0"));
    assert_true(fabs(lo - 9.0) <= 1e-10 * 9.0);
    assert_true(ts_is_null(ts_at(root, "/intervals/C.0.1.1/1")));
    assert_true(ts_num(ts_at(root, "/extreme/value")) == lo);
    fy_document_destroy(doc);
    assert_null(strstr(out, "nan"));
    /* bad input: exit 2 with one line naming what */
    static const struct {
        const char *args[14];
        const char *msg;
    } bad[] = {
        {{"boundary", NULL}, "give --param"},
        {{"boundary", "--param", "steering.trail", NULL}, "expected KEY=LO:HI"},
        {{"boundary", "--param", "steering.trail=0.1:0.05", NULL}, "LO must be below HI"},
        {{"boundary", "--param", "steering.trail=nan:1", NULL}, "two numbers"},
        {{"boundary", "--param", "steering.trial=0:1", NULL}, "no such key"},
        {{"boundary", "--param", "steering.bending.stiffness=1:2", NULL}, "no steering.bending"},
        {{"boundary", "--param", "mass=1:2", "--param", "mass=3:4", NULL}, "same key"},
        {{"boundary", "--param", "mass=500:600", "--speed", "5", NULL}, "expected a window"},
        {{"boundary", "--param", "mass=500:600", "--speed", "9:3", NULL}, "0 <= A < B"},
        {{"tune", "--param", "mass", NULL}, "give --require"},
        {{"tune", "--require", "zeta>=2", "--param", "mass", NULL}, "[0, 1)"},
        {{"tune", "--require", "damped", "--param", "mass", NULL}, "expected stable"},
        {{"tune", "--require", "stable", "--param", "mass", "--minimize", "trail", NULL}, "not one of the --param"},
        {{"tune", "--require", "stable", "--param", "mass", "--param", "mass", NULL}, "given twice"},
        {{"tune", "--require", "zeta(nothing)>=0.1", "--param", "mass", NULL}, "no mode is labelled 'nothing'"},
        /* found by the review of this batch: aliases of a key, windows and counts taken in part */
        {{"boundary", "--param", "steering..trail=0.03:0.1", NULL}, "no such key"},
        {{"boundary", "--param", "mass=500:600", "--speed", "1:12:3:abc", NULL}, "expected a window"},
        {{"boundary", "--param", "mass=500:600", "--speed", "1::12", NULL}, "expected a window"},
        {{"boundary", "--param", "mass=500:600", "--speed", "1:20:100000", NULL}, "2..2000"},
        {{"boundary", "--param", "mass=500:600", "--seeds", "4294967298", NULL}, "expected 2..101"},
        {{"boundary", "--param", "mass=-1e308:1e308", NULL}, "wider than a double"},
        {{"boundary", "--param", "mass=500:600", "--param", "steering.trail=0.03:0.1", "--seeds", "51", NULL},
         "at most 31"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const int rc = run(bad[i].args);
        if (rc != 2 || !strstr(err, bad[i].msg) || lines(err) != 1)
            fail_msg("trike %s ...: exit %d, stderr '%s' (expected 2 and '%s')", bad[i].args[0], rc, err, bad[i].msg);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_input_files),
        cmocka_unit_test(test_one_document),
        cmocka_unit_test(test_names_escaped),
        cmocka_unit_test(test_signal_removes_temporary),
        cmocka_unit_test(test_bad_usage),
        cmocka_unit_test(test_modes_output),
        cmocka_unit_test(test_lti_commands),
        cmocka_unit_test(test_plot_small_stack),
        cmocka_unit_test(test_atomic_output),
        cmocka_unit_test(test_export),
        cmocka_unit_test(test_bode_speeds),
        cmocka_unit_test(test_pole_map),
        cmocka_unit_test(test_json_escapes),
        cmocka_unit_test(test_suggestions),
        cmocka_unit_test(test_output_links),
        cmocka_unit_test(test_plot_links),
        cmocka_unit_test(test_face_value),
        cmocka_unit_test(test_design_cli),
        cmocka_unit_test(test_output_extension),
        cmocka_unit_test(test_sweep_svg),
        cmocka_unit_test(test_bode_margins_svg),
        cmocka_unit_test(test_table_width),
        cmocka_unit_test(test_utf8_plot_labels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
