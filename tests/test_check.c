/* trike check end to end: a passing baseline, drift beyond a tolerance (exit 1, the row named),
 * a missing and a new mode, a malformed baseline (exit 2 with file:line:column), --update
 * keeping tolerances, --init, and JUnit XML that validates against tests/data/junit.xsd
 * (xmllint, from Debian's libxml2-utils; the test is skipped without it). The baselines are
 * regression baselines (tests/data/check/README.md). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#include "support.h"

#define CHK TRIKE_TEST_DATA "/check/"

static char out[1 << 16], err[1 << 14];

static int run(const char *const *args)
{
    return ts_run_cli(args, out, sizeof out, err, sizeof err);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static char *read_all(const char *path)
{
    static char buf[1 << 16];
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    size_t k = fread(buf, 1, sizeof buf - 1, fp);
    buf[k] = '\0';
    fclose(fp);
    return buf;
}

static void test_pass_and_drift(void **state)
{
    (void)state;
    const char *a1[] = {"check", CHK "golden-car.yaml", NULL};
    assert_int_equal(run(a1), 0);
    assert_non_null(strstr(out, "4 of 4 checks passed"));
    /* a softer spring moves the bounce frequency by ~5 %: beyond the 1 % tolerance */
    const char *a2[] = {"check", CHK "golden-car.yaml", "--set", "spring_stiffness=57", NULL};
    assert_int_equal(run(a2), 1);
    assert_non_null(strstr(out, "FAIL  bounce at 22.22 m/s: frequency [Hz]"));
    assert_non_null(strstr(out, "FAILED"));
    /* JSON */
    const char *a3[] = {"check", CHK "golden-car.yaml", "-f", "json", NULL};
    assert_int_equal(run(a3), 0);
    assert_non_null(strstr(out, "\"passed\": true"));
}

static void test_missing_and_new(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-check-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256], model[256];
    snprintf(model, sizeof model, "%s/golden-car.yaml", dir);
    write_file(model, read_all(TRIKE_TEST_DATA "/golden-car.yaml"));
    /* the baseline expects a wobble (missing) and lists only the bounce (wheel hop is new) */
    snprintf(path, sizeof path, "%s/b.yaml", dir);
    write_file(path, "format: trike-check/1\nmodel: golden-car.yaml\nmodes:\n"
                     "  - {speed: 22.22, label: bounce, frequency_hz: 1.2363033814832238, damping: 0.33343194906411966}\n"
                     "  - {speed: 22.22, label: wobble, frequency_hz: 5.5, damping: 0.05}\n");
    const char *a1[] = {"check", path, NULL};
    assert_int_equal(run(a1), 1);
    assert_non_null(strstr(out, "MISSING  wobble at 22.22 m/s: mode missing"));
    assert_non_null(strstr(out, "NEW      wheel hop at 22.22 m/s: new mode"));
    /* JUnit: one testcase per row; validates against the schema */
    char junit[300];
    snprintf(junit, sizeof junit, "%s/junit.xml", dir);
    const char *a2[] = {"check", path, "--junit", junit, NULL};
    assert_int_equal(run(a2), 1);
    char *x = read_all(junit);
    assert_non_null(strstr(x, "tests=\"4\" failures=\"2\""));
    assert_non_null(strstr(x, "<failure message=\"expected at 5.5, not found\" type=\"MISSING\"/>"));
    if (system("command -v xmllint >/dev/null 2>&1") == 0) {
        char cmd[900];
        snprintf(cmd, sizeof cmd, "xmllint --noout --schema %s/junit.xsd %s 2>/dev/null", TRIKE_TEST_DATA, junit);
        assert_int_equal(system(cmd), 0);
    } else {
        print_message("xmllint not installed: schema validation skipped\n");
    }
    /* --update rewrites the expected values and keeps a per-mode tolerance */
    write_file(path, "format: trike-check/1\nmodel: golden-car.yaml\nreport_new_modes: false\nmodes:\n"
                     "  - {speed: 22.22, label: bounce, frequency_hz: 1.1, damping: 0.3, tolerance: {frequency: {abs: 0.001}}}\n");
    const char *a3[] = {"check", path, NULL};
    assert_int_equal(run(a3), 1);
    const char *a4[] = {"check", path, "--update", NULL};
    assert_int_equal(run(a4), 0);
    assert_int_equal(run(a3), 0);
    x = read_all(path);
    assert_non_null(strstr(x, "abs: 0.001"));
    assert_non_null(strstr(x, "frequency_hz: 1.2363033814832238"));
    /* --update --prune drops the MISSING rows, in block and in flow layout, and keeps the
       comments and the other rows where they stand (issue 25: they could not be dropped, and
       --update kept failing on them) */
    static const char *const layouts[2] = {
        "format: trike-check/1  # ride modes\nmodel: golden-car.yaml\nreport_new_modes: false\nmodes:\n"
        "  # the body\n"
        "  - speed: 22.22\n    label: bounce   # keep\n    frequency_hz: 1.1\n    damping: 0.3\n"
        "  - speed: 22.22\n    label: wobble\n    frequency_hz: 5.5  # gone\n    damping: 0.05\n"
        "# the end\n",
        "format: trike-check/1  # ride modes\nmodel: golden-car.yaml\nreport_new_modes: false\nmodes:\n"
        "  # the body\n"
        "  - {speed: 22.22, label: wobble, frequency_hz: 5.5, damping: 0.05}\n"
        "  - {speed: 22.22, label: bounce, frequency_hz: 1.1, damping: 0.3}   # keep\n"
        "# the end\n"};
    for (int l = 0; l < 2; l++) {
        write_file(path, layouts[l]);
        const char *u1[] = {"check", path, "--update", NULL};
        assert_int_equal(run(u1), 1); /* MISSING stays: the baseline needs it gone */
        x = read_all(path);
        assert_non_null(strstr(x, "wobble"));
        const char *u2[] = {"check", path, "--prune", NULL};
        assert_int_equal(run(u2), 2);
        const char *u3[] = {"check", path, "--update", "--prune", NULL};
        assert_int_equal(run(u3), 0);
        x = read_all(path);
        if (strstr(x, "wobble") || !strstr(x, "# ride modes") || !strstr(x, "# the body") || !strstr(x, "# keep") ||
            !strstr(x, "# the end") || !strstr(x, "1.2363033814832238"))
            fail_msg("layout %d: pruned baseline:\n%s", l, x);
        assert_int_equal(run(a3), 0);
    }
    /* an apostrophe in a plain scalar does not hide the comment after it: refused, kept */
    static const char apos[] = "format: trike-check/1\nmodel: golden-car.yaml\nreport_new_modes: false\n"
                               "set: {name: rider's trike}  # tuned by hand\n"
                               "modes:\n  - {speed: 22.22, label: bounce, frequency_hz: 1.1, damping: 0.3, shape: {}}\n";
    write_file(path, apos);
    const char *ua[] = {"check", path, "--update", NULL};
    assert_int_equal(run(ua), 2);
    x = read_all(path);
    assert_string_equal(x, apos);
    /* every row of a section pruned: the section is [] and the comments stay */
    write_file(path, "format: trike-check/1  # ride modes\nmodel: golden-car.yaml\nreport_new_modes: false\nmodes:\n"
                     "  - {speed: 22.22, label: wobble, frequency_hz: 5.5, damping: 0.05}\n# the end\n");
    const char *u4[] = {"check", path, "--update", "--prune", NULL};
    assert_int_equal(run(u4), 0);
    x = read_all(path);
    if (!strstr(x, "modes: []") || !strstr(x, "# ride modes") || !strstr(x, "# the end") || strstr(x, "wobble"))
        fail_msg("the emptied baseline:\n%s", x);
    unlink(path);
    unlink(model);
    unlink(junit);
    rmdir(dir);
}

static void test_malformed_and_init(void **state)
{
    (void)state;
    const char *a1[] = {"check", CHK "malformed.yaml", NULL};
    assert_int_equal(run(a1), 2);
    assert_non_null(strstr(err, "malformed.yaml:4:66: damping must be a number, got 'oops'"));
    const char *a2[] = {"check", "/nonexistent.yaml", NULL};
    assert_int_equal(run(a2), 2);
    const char *a3[] = {"check", "--init", TRIKE_TEST_DATA "/golden-car.yaml", "--speed", "22.22", NULL};
    assert_int_equal(run(a3), 0);
    assert_non_null(strstr(out, "format: \"trike-check/1\""));
    assert_non_null(strstr(out, "label: \"wheel hop\""));
}

/* Round trips (issue 14): --init --set records the override, and check passes; --update keeps
 * an exact tolerance (abs: 0), a row's own tolerance and a margin with no crossing (none),
 * records --set, keeps the file's mode and its link, and then check passes; --update exits 1
 * while rows are NEW (it cannot carry them over); options that do not go together are refused */
static void test_round_trips(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-check-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char base[256], link[256];
    snprintf(base, sizeof base, "%s/base.yaml", dir);
    snprintf(link, sizeof link, "%s/link.yaml", dir);
    const char *init[] = {"check", "--init", "--set", "steering.damping=3.5", "-o", base, NULL};
    assert_int_equal(run(init), 0);
    assert_non_null(strstr(read_all(base), "set:\n  steering.damping: \"3.5\"\n"));
    const char *chk[] = {"check", base, NULL};
    assert_int_equal(run(chk), 0);
    write_file(base, "format: trike-check/1\nmodel: default\nreport_new_modes: false\n"
                     "tolerances:\n  frequency: {rel: 0.01}\n  damping: {abs: 0}\n  speed: {rel: 0.01}\n"
                     "  gm_db: {abs: 0.5}\n  pm_deg: {abs: 2}\n"
                     "modes:\n  - {speed: 8.33, label: yaw/sideslip, frequency_hz: 1.19, damping: 0.43,"
                     " tolerance: {damping: {abs: 0.001}}}\n"
                     "margins:\n  - {input: T_steer, output: yaw_rate, speed: 8.33, gm_db: 40, pm_deg: none}\n");
    assert_int_equal(chmod(base, 0600), 0);
    assert_int_equal(symlink("base.yaml", link), 0);
    const char *upd[] = {"check", link, "--update", "--set", "steering.trail=0.07", NULL};
    assert_int_equal(run(upd), 0);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_int_equal(stat(base, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    const char *text = read_all(base);
    /* edited in place: the file's own layout stays */
    assert_non_null(strstr(text, "  damping: {abs: 0}\n"));
    assert_non_null(strstr(text, " tolerance: {damping: {abs: 0.001}}, shape: {"));
    assert_non_null(strstr(text, " pm_deg: none}\n"));
    assert_non_null(strstr(text, "set: {steering.trail: \"0.07\"}\n"));
    const char *chk2[] = {"check", base, NULL};
    assert_int_equal(run(chk2), 0);
    /* a baseline that does not list every mode: --update leaves NEW rows, exit 1 */
    write_file(base, "format: trike-check/1\nmodel: default\nmodes:\n"
                     "  - {speed: 8.33, label: yaw/sideslip, frequency_hz: 1.19, damping: 0.43}\n");
    const char *upd2[] = {"check", base, "--update", NULL};
    assert_int_equal(run(upd2), 1);
    /* --update rewrites a file in place: standard input and a pipe are refused (one hung on
       its own write end, '-' became a file named '-'; issue 29 item 11) */
    const char *upd3[] = {"check", "-", "--update", NULL};
    assert_int_equal(run(upd3), 2);
    assert_non_null(strstr(err, "'-' is standard input"));
    const char *upd4[] = {"check", "/dev/null", "--update", NULL};
    assert_int_equal(run(upd4), 2);
    assert_non_null(strstr(err, "not a regular file"));
    const char *bad1[] = {"check", "--init", "--junit", "/dev/null", NULL};
    assert_int_equal(run(bad1), 2);
    const char *bad2[] = {"check", base, "--speeds", "1,2", NULL};
    assert_int_equal(run(bad2), 2);
    unlink(link);
    unlink(base);
    rmdir(dir);
}

/* the file with the first occurrence of `from` replaced by `to` */
static void replace_in(const char *path, const char *from, const char *to)
{
    static char buf[1 << 16], t[1 << 16];
    snprintf(buf, sizeof buf, "%s", read_all(path));
    char *at = strstr(buf, from);
    assert_non_null(at);
    snprintf(t, sizeof t, "%.*s%s%s", (int)(at - buf), buf, to, at + strlen(from));
    write_file(path, t);
}

/* Modes follow their shapes (issue 14 item 6): a baseline whose labels no longer name its
 * modes (here bounce and pitch swapped, as a relabelling would) is still compared mode for
 * mode, by shape (MAC) and eigenvalue, and each row says the label changed; --update writes
 * the labels back and nothing else. Without shapes (a baseline of an older trike) the labels
 * decide and the same swap fails, which is what the shapes are for. */
static void test_modes_follow_shapes(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-mac-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char base[256], orig[256];
    snprintf(base, sizeof base, "%s/base.yaml", dir);
    snprintf(orig, sizeof orig, "%s/orig.yaml", dir);
    const char *init[] = {"check", "--init", "--speed", "5", "-o", orig, NULL};
    assert_int_equal(run(init), 0);
    write_file(base, read_all(orig));
    replace_in(base, "label: \"bounce\"", "label: \"TMP\"");
    replace_in(base, "label: \"pitch\"", "label: \"bounce\"");
    replace_in(base, "label: \"TMP\"", "label: \"pitch\"");
    const char *chk[] = {"check", base, NULL};
    assert_int_equal(run(chk), 0);
    assert_non_null(strstr(out, "ok  pitch (now bounce) at 5 m/s: frequency [Hz]"));
    assert_non_null(strstr(out, "ok  bounce (now pitch) at 5 m/s: damping ratio"));
    assert_null(strstr(out, "MISSING"));
    const char *upd[] = {"check", base, "--update", NULL};
    assert_int_equal(run(upd), 0);
    assert_string_equal(read_all(base), read_all(orig));
    /* the same swap without shapes: matched by label, the frequencies fail */
    static char noshape[1 << 16];
    size_t k = 0;
    for (const char *line = read_all(orig); *line;) {
        const char *end = strchr(line, '\n');
        size_t n = end ? (size_t)(end - line) + 1 : strlen(line);
        if (!strstr(line, "  shape: ") || (end && strstr(line, "  shape: ") > end)) {
            memcpy(noshape + k, line, n);
            k += n;
        }
        line += n;
    }
    noshape[k] = '\0';
    write_file(base, noshape);
    replace_in(base, "label: \"bounce\"", "label: \"TMP\"");
    replace_in(base, "label: \"pitch\"", "label: \"bounce\"");
    replace_in(base, "label: \"TMP\"", "label: \"pitch\"");
    assert_int_equal(run(chk), 1);
    assert_non_null(strstr(out, "FAIL  bounce at 5 m/s: frequency [Hz]"));
    unlink(base);
    unlink(orig);
    rmdir(dir);
}

/* --update edits the values where they stand (issue 14 item 5): comments, blank lines, flow
 * and block layout, quoting and key order stay byte for byte; only the numbers that changed
 * and the added shape differ, and the result checks clean. A layout the editor does not know
 * (an empty shape) is written new, and also checks clean. */
static void test_update_keeps_comments(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-upd-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char base[256];
    snprintf(base, sizeof base, "%s/base.yaml", dir);
    static const char text[] =
        "# the design's modes: reviewed 2026-12\n"
        "format: trike-check/1\n"
        "model: default   # the embedded auto-rickshaw\n"
        "\n"
        "tolerances:\n"
        "  frequency: {rel: 0.01}   # 1 %\n"
        "report_new_modes: false\n"
        "modes:\n"
        "  # the steering's two modes\n"
        "  - speed: 5\n"
        "    label: 'yaw/sideslip'\n"
        "    frequency_hz: 1.4    # was 1.3 before the damper\n"
        "    damping: 0.3\n"
        "    tolerance:\n"
        "      frequency: {rel: 0.05}\n"
        "\n"
        "  - {speed: 5, label: wobble, frequency_hz: 5.8,\n"
        "     damping: 0.12}   # the one to watch\n"
        "# end\n";
    write_file(base, text);
    const char *upd[] = {"check", base, "--update", NULL};
    assert_int_equal(run(upd), 0);
    const char *t = read_all(base);
    /* every line without a changed value is the same line */
    static const char *const kept[] = {
        "# the design's modes: reviewed 2026-12\n", "model: default   # the embedded auto-rickshaw\n\ntolerances:\n",
        "  frequency: {rel: 0.01}   # 1 %\n", "  # the steering's two modes\n  - speed: 5\n    label: 'yaw/sideslip'\n",
        "    tolerance:\n      frequency: {rel: 0.05}\n    shape: {steer: [1, 0], ", "\n\n  - {speed: 5, label: wobble, ",
        "}}   # the one to watch\n# end\n"};
    for (size_t i = 0; i < sizeof kept / sizeof kept[0]; i++)
        assert_non_null(strstr(t, kept[i]));
    assert_non_null(strstr(t, "    # was 1.3 before the damper\n"));
    assert_null(strstr(t, "frequency_hz: 1.4 "));
    const char *chk[] = {"check", base, NULL};
    assert_int_equal(run(chk), 0);
    /* an empty shape: the editor gives up; with a comment in the file the update is refused
       and the file left as it was (issue 29 item 10: the comments went without a word),
       without one the file is written new and reads back */
    static const char gone[] = "format: trike-check/1\nmodel: default\nreport_new_modes: false\n"
                               "modes:\n  - {speed: 5, label: yaw/sideslip, frequency_hz: 1.4, damping: 0.3, shape: {}}  # gone\n";
    write_file(base, gone);
    assert_int_equal(run(upd), 2);
    assert_non_null(strstr(err, "would lose its comments"));
    t = read_all(base);
    assert_string_equal(t, gone);
    write_file(base, "format: trike-check/1\nmodel: default\nreport_new_modes: false\n"
                     "modes:\n  - {speed: 5, label: yaw/sideslip, frequency_hz: 1.4, damping: 0.3, shape: {}}\n");
    assert_int_equal(run(upd), 0);
    t = read_all(base);
    assert_non_null(strstr(t, "- speed: 5\n  label: \"yaw/sideslip\"\n"));
    assert_int_equal(run(chk), 0);
    unlink(base);
    rmdir(dir);
}


/* Found by review (issue 14): --update --set of a key that another key of set: also reaches
 * (wheels.1.x and wheels.front.x name one value) must keep the order the run applied them in;
 * a no-op --update of a baseline at three speeds is byte for byte the file; a neutral real mode
 * (damping 0, as trike_modal gives it) is paired with itself, not with a mode nearby. */
static void test_update_review_cases(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-rev-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char base[256], model[256], copy[1 << 16];
    snprintf(base, sizeof base, "%s/base.yaml", dir);
    snprintf(model, sizeof model, "%s/neutral.yaml", dir);
    const char *init[] = {"check", "--init", "--speed", "5", "--set", "wheels.1.x=1.4", "--set", "wheels.front.x=1.2",
                          "-o", base, NULL};
    assert_int_equal(run(init), 0);
    const char *upd[] = {"check", base, "--update", "--set", "wheels.1.x=1.0", NULL};
    assert_int_equal(run(upd), 0);
    assert_non_null(strstr(read_all(base), "set: {wheels.front.x: \"1.2\", wheels.1.x: \"1.0\"}\n"));
    const char *chk[] = {"check", base, NULL};
    assert_int_equal(run(chk), 0);
    /* nothing changed, three speeds, shapes spaced by hand: not a byte moves */
    const char *init3[] = {"check", "--init", "--speeds", "3,5,8", "-o", base, NULL};
    assert_int_equal(run(init3), 0);
    snprintf(copy, sizeof copy, "%s", read_all(base));
    for (char *p = copy; (p = strstr(p, "shape: {")) != NULL; p += 8) {
        memmove(p + 9, p + 8, strlen(p + 8) + 1);
        p[8] = ' ';
    }
    write_file(base, copy);
    const char *upd0[] = {"check", base, "--update", NULL};
    assert_int_equal(run(upd0), 0);
    assert_string_equal(read_all(base), copy);
    /* a neutral real mode (a pole at -1e-20) beside a stable one */
    write_file(model, "format: trike/1\nkind: state_space\nA: [[-1e-20, -2], [0, -1]]\nB: [[1], [1]]\n");
    write_file(base, "format: trike-check/1\nmodel: neutral.yaml\nreport_new_modes: false\nmodes:\n"
                     "  - {speed: 1, label: x1 (real), frequency_hz: 1.5915494309189533e-21, damping: 0, shape: {x1: [1, 0]}}\n");
    assert_int_equal(run(chk), 0);
    assert_non_null(strstr(out, "ok  x1 (real) at 1 m/s: frequency [Hz]"));
    /* speeds a baseline may not have: negative, or one whose square overflows (issue 29 item 9) */
    write_file(base, "format: trike-check/1\nmodel: default\nmodes:\n"
                     "  - {speed: -4, label: bounce, frequency_hz: 2.1, damping: 0.17}\n");
    assert_int_equal(run(chk), 2);
    assert_non_null(strstr(err, "base.yaml:4:13: modes[1]: speed must be a speed from 0 to 1e6 m/s, got -4"));
    write_file(base, "format: trike-check/1\nmodel: default\nsweep: {from: -4, to: 10, points: 3}\nmodes: []\n");
    assert_int_equal(run(chk), 2);
    assert_non_null(strstr(err, "base.yaml:3:15: sweep: from must be a speed"));
    write_file(base, "format: trike-check/1\nmodel: default\nsweep: {from: 1, to: 1e308, points: 3}\nmodes: []\n");
    assert_int_equal(run(chk), 2);
    assert_non_null(strstr(err, "base.yaml:3:22: sweep: to must be a speed"));
    /* a frequency that would overflow 2 pi f is refused where it stands */
    write_file(base, "format: trike-check/1\nmodel: default\nmodes:\n"
                     "  - {speed: 5, label: steer, frequency_hz: 1e308, damping: 0.5}\n");
    assert_int_equal(run(chk), 2);
    assert_non_null(strstr(err, "base.yaml:4:44: modes[1]: frequency_hz must be from 0 to 1e300"));
    unlink(model);
    unlink(base);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pass_and_drift),
        cmocka_unit_test(test_missing_and_new),
        cmocka_unit_test(test_malformed_and_init),
        cmocka_unit_test(test_round_trips),
        cmocka_unit_test(test_modes_follow_shapes),
        cmocka_unit_test(test_update_keeps_comments),
        cmocka_unit_test(test_update_review_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
