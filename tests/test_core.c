/* Status codes, matrices, names, argument parsers and table writers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli_parse.h"
#include "support.h"

static void test_strerror(void **state)
{
    (void)state;
    assert_string_equal(trike_strerror(TRIKE_OK), "success");
    assert_string_equal(trike_status_name(TRIKE_ESINGULAR), "TRIKE_ESINGULAR");
    assert_string_equal(trike_strerror(12345), "unknown status");
    /* published codes never move */
    assert_int_equal(TRIKE_ENOMEM, 1);
    assert_int_equal(TRIKE_ESINGULAR, 4);
    assert_int_equal(TRIKE_ENOTSUP, 11);
    trike_diag d = {"m.yaml", 3, 7, "bad"};
    char buf[128];
    trike_diag_format(&d, buf, sizeof buf);
    assert_string_equal(buf, "m.yaml:3:7: bad");
}

static void test_mat(void **state)
{
    (void)state;
    trike_mat m;
    assert_int_equal(trike_mat_alloc(&m, 3, 2), TRIKE_OK);
    assert_int_equal(m.ld, 3);
    trike_mat_set_identity(&m);
    assert_true(TRIKE_MAT_AT(m, 1, 1) == 1.0 && TRIKE_MAT_AT(m, 2, 1) == 0.0);
    trike_mat v = trike_mat_view(&m, 1, 0, 2, 2);
    assert_int_equal(v.ld, 3);
    TRIKE_MAT_AT(v, 1, 1) = -5.0;
    assert_true(TRIKE_MAT_AT(m, 2, 1) == -5.0);
    assert_true(trike_mat_max_abs(&m) == 5.0);
    TRIKE_MAT_AT(m, 0, 1) = NAN;
    assert_false(trike_mat_all_finite(&m));
    assert_true(isnan(trike_mat_max_abs(&m)));
    trike_mat w;
    assert_int_equal(trike_mat_alloc(&w, 2, 3), TRIKE_OK);
    assert_int_equal(trike_mat_copy(&m, &w), TRIKE_EDIM);
    trike_mat_free(&w);
    trike_mat_free(&m);
    trike_mat_free(&m); /* idempotent */
    assert_int_equal(trike_mat_alloc(&m, -1, 2), TRIKE_EINVAL);
}

static void test_names(void **state)
{
    (void)state;
    trike_names n, c;
    assert_int_equal(trike_names_alloc(&n, 3, "x"), TRIKE_OK);
    assert_string_equal(n.name[2], "x3");
    assert_int_equal(trike_names_set(&n, 1, "steer"), TRIKE_OK);
    assert_int_equal(trike_names_find(&n, "steer"), 1);
    assert_int_equal(trike_names_find(&n, "nope"), -1);
    assert_int_equal(trike_names_set(&n, 3, "out"), TRIKE_EINVAL);
    assert_int_equal(trike_names_copy(&n, &c), TRIKE_OK);
    assert_string_equal(c.name[1], "steer");
    trike_names_free(&c);
    trike_names_free(&n);
}

/* what the fuzz harness fuzz_ranges promises, for inputs it had not reached (issue 29 item
   18): a frequency that overflows in rad/s is refused, and a speed range whose span
   overflows gives finite speeds */
static void test_parse_overflow(void **state)
{
    (void)state;
    double *v = NULL;
    int n = 0;
    assert_int_equal(cli_parse_freqs("1e308", 0, &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_freqs("1e308:1.5e308:3", 0, &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_freqs("1e308", 1, &v, &n), TRIKE_OK); /* rad/s as given */
    free(v);
    assert_int_equal(cli_parse_speeds("-1e308:1e308:3", &v, &n), TRIKE_OK);
    assert_true(n == 3 && v[0] == -1e308 && v[1] == 0.0 && v[2] == 1e308);
    free(v);
}

static void test_parse_speed(void **state)
{
    (void)state;
    double u;
    assert_int_equal(cli_parse_speed("8.33", &u), TRIKE_OK);
    assert_true(u == 8.33);
    assert_int_equal(cli_parse_speed("36km/h", &u), TRIKE_OK);
    assert_true(fabs(u - 10.0) <= 2 * DBL_EPSILON * 10.0);
    assert_int_equal(cli_parse_speed("10 m/s", &u), TRIKE_OK);
    assert_true(u == 10.0);
    assert_int_equal(cli_parse_speed("1mph", &u), TRIKE_OK);
    assert_true(u == 0.44704);
    assert_int_equal(cli_parse_speed("fast", &u), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speed("3 furlongs", &u), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speed("nan", &u), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speed("inf", &u), TRIKE_EINVAL);

    double *v;
    int n;
    assert_int_equal(cli_parse_speeds("1:20:40", &v, &n), TRIKE_OK);
    assert_int_equal(n, 40);
    assert_true(v[0] == 1.0 && v[39] == 20.0);
    assert_true(fabs(v[1] - (1.0 + 19.0 / 39.0)) <= 4 * DBL_EPSILON * 2);
    free(v);
    /* a unit written once, on a list's last item or a range's one end, is the whole list's or
     * range's (10:50km/h:5 gave 10 m/s to 50 km/h, issue 25 item 4); an item's own unit stays */
    assert_int_equal(cli_parse_speeds("1,2,18km/h", &v, &n), TRIKE_OK);
    assert_int_equal(n, 3);
    assert_true(v[0] == 1.0 / 3.6 && v[1] == 2.0 / 3.6 && v[2] == 5.0);
    free(v);
    assert_int_equal(cli_parse_speeds("1m/s,2,18km/h", &v, &n), TRIKE_OK);
    assert_true(v[0] == 1.0 && v[1] == 2.0 / 3.6 && v[2] == 5.0);
    free(v);
    assert_int_equal(cli_parse_speeds("10:50km/h:5", &v, &n), TRIKE_OK);
    assert_true(n == 5 && v[0] == 10.0 / 3.6 && v[4] == 50.0 / 3.6);
    free(v);
    assert_int_equal(cli_parse_speeds("10mph:50:2", &v, &n), TRIKE_OK);
    assert_true(n == 2 && v[0] == 10 * 0.44704 && v[1] == 50 * 0.44704);
    free(v);
    assert_int_equal(cli_parse_speeds("10m/s:36km/h:1", &v, &n), TRIKE_OK); /* 36 km/h is 10 m/s */
    free(v);
    assert_int_equal(cli_parse_speeds("1,,2", &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speeds("1:2", &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speeds("1:2:0", &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speeds("", &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speeds("1:2:3:4", &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_speeds("1:2:1", &v, &n), TRIKE_EINVAL);

    /* Frequencies: Hz to rad/s, log spacing with exact end points (0.1, 1, 10 for three). */
    const double twopi = 6.283185307179586;
    assert_int_equal(cli_parse_freqs("0.1:10:3", 0, &v, &n), TRIKE_OK);
    assert_int_equal(n, 3);
    assert_true(v[0] == twopi * 0.1 && v[2] == twopi * 10.0);
    assert_true(fabs(v[1] - twopi) <= 4 * DBL_EPSILON * twopi);
    free(v);
    assert_int_equal(cli_parse_freqs("0, 2.5 ,4", 1, &v, &n), TRIKE_OK);
    assert_int_equal(n, 3);
    assert_true(v[0] == 0.0 && v[1] == 2.5 && v[2] == 4.0);
    free(v);
    assert_int_equal(cli_parse_freqs("0:10:5", 0, &v, &n), TRIKE_EINVAL); /* log range from 0 */
    assert_int_equal(cli_parse_freqs("1,-2", 0, &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_freqs("1,,2", 0, &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_freqs("1,nan", 0, &v, &n), TRIKE_EINVAL);
    assert_int_equal(cli_parse_freqs("1:10", 0, &v, &n), TRIKE_EINVAL);
}

static char *capture(void (*fn)(FILE *, void *), void *arg)
{
    static char buf[8192];
    FILE *fp = tmpfile();
    assert_non_null(fp);
    fn(fp, arg);
    rewind(fp);
    size_t k = fread(buf, 1, sizeof buf - 1, fp);
    buf[k] = '\0';
    fclose(fp);
    return buf;
}

static void write_table(FILE *fp, void *arg)
{
    const char *hdr[] = {"name", "value"};
    trike_table *t;
    assert_int_equal(trike_table_alloc(&t, 2, hdr), TRIKE_OK);
    trike_table_set_numeric(t, 1);
    const char *r1[] = {"a,b", "1.5"};
    const char *r2[] = {"say \"hi\"", "-20"};
    const char *r3[] = {"x|y", "3"};
    assert_int_equal(trike_table_add_row(t, r1), TRIKE_OK);
    assert_int_equal(trike_table_add_row(t, r2), TRIKE_OK);
    assert_int_equal(trike_table_add_row(t, r3), TRIKE_OK);
    assert_int_equal(trike_table_write(t, *(trike_format *)arg, fp), TRIKE_OK);
    trike_table_free(t);
}

static void test_table_formats(void **state)
{
    (void)state;
    trike_format f = TRIKE_FORMAT_CSV;
    assert_string_equal(capture(write_table, &f),
                        "name,value\r\n\"a,b\",1.5\r\n\"say \"\"hi\"\"\",-20\r\nx|y,3\r\n");
    f = TRIKE_FORMAT_MD;
    assert_string_equal(capture(write_table, &f), "| name     | value |\n"
                                                  "|:---------|------:|\n"
                                                  "| a,b      |   1.5 |\n"
                                                  "| say \"hi\" |   -20 |\n"
                                                  "| x\\|y     |     3 |\n");
    f = TRIKE_FORMAT_TABLE;
    assert_string_equal(capture(write_table, &f), "name      value\n"
                                                  "--------  -----\n"
                                                  "a,b         1.5\n"
                                                  "say \"hi\"    -20\n"
                                                  "x|y           3\n");
    trike_format g;
    assert_int_equal(trike_format_parse("markdown", &g), TRIKE_OK);
    assert_int_equal(g, TRIKE_FORMAT_MD);
    assert_int_equal(trike_format_parse("xml", &g), TRIKE_EINVAL);
}

/* A table of 10^4 rows keeps 4096 in memory and the rest in a temporary file: the rows come
 * back in order, every cell whole, and the widths count the rows in the file (the widest
 * name is row 9000's). */
static void write_long_table(FILE *fp, void *arg)
{
    const char *hdr[] = {"name", "value"};
    trike_table *t;
    assert_int_equal(trike_table_alloc(&t, 2, hdr), TRIKE_OK);
    trike_table_set_numeric(t, 1);
    for (int i = 0; i < 10000; i++) {
        char a[64], b[32];
        snprintf(a, sizeof a, i == 9000 ? "the widest name, row %d" : "r%d", i);
        snprintf(b, sizeof b, "%.6g", i * (double)i / 7.0);
        const char *row[] = {a, b};
        assert_int_equal(trike_table_add_row(t, row), TRIKE_OK);
    }
    assert_int_equal(trike_table_write(t, *(trike_format *)arg, fp), TRIKE_OK);
    trike_table_free(t);
}

/* what fn writes, whole (malloc'ed) */
static char *capture_all(void (*fn)(FILE *, void *), void *arg)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    fn(fp, arg);
    fclose(fp);
    return buf;
}

static void test_table_spill(void **state)
{
    (void)state;
    trike_format f = TRIKE_FORMAT_CSV;
    char *csv = capture_all(write_long_table, &f), *want = malloc(400000), *p = want;
    assert_non_null(want);
    p += sprintf(p, "name,value\r\n");
    for (int i = 0; i < 10000; i++) {
        char a[64];
        snprintf(a, sizeof a, i == 9000 ? "\"the widest name, row %d\"" : "r%d", i);
        p += sprintf(p, "%s,%.6g\r\n", a, i * (double)i / 7.0);
    }
    assert_string_equal(csv, want);
    f = TRIKE_FORMAT_TABLE;
    char *txt = capture_all(write_long_table, &f);
    const int wname = (int)strlen("the widest name, row 9000"), wval = (int)strlen("1.42843e+07");
    char *line = txt, *nl;
    for (int i = -2; i < 10000; i++, line = nl + 1) {
        nl = strchr(line, '\n');
        assert_non_null(nl);
        if (i < 0)
            continue;
        char a[64], b[32], got[128];
        snprintf(a, sizeof a, i == 9000 ? "the widest name, row %d" : "r%d", i);
        snprintf(b, sizeof b, "%.6g", i * (double)i / 7.0);
        snprintf(got, sizeof got, "%.*s", (int)(nl - line), line);
        char exp[128];
        snprintf(exp, sizeof exp, "%-*s  %*s", wname, a, wval, b);
        assert_string_equal(got, exp);
    }
    assert_string_equal(line, "");
    free(csv);
    free(want);
    free(txt);
}


/* trike_ss_channel: the channel 2 -> 1 of a 3-state, 2-input, 2-output system, entry by entry
 * against the matrices it came from, and its refusals */
static void test_channel(void **state)
{
    (void)state;
    trike_ss sys, siso, small;
    assert_int_equal(trike_ss_alloc(&sys, 3, 2, 2, 0), TRIKE_OK);
    assert_int_equal(trike_ss_alloc(&siso, 3, 1, 1, 0), TRIKE_OK);
    assert_int_equal(trike_ss_alloc(&small, 2, 1, 1, 0), TRIKE_OK);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            TRIKE_MAT_AT(sys.A, i, j) = 10 * i + j;
        for (int j = 0; j < 2; j++) {
            TRIKE_MAT_AT(sys.B, i, j) = 100 + 10 * i + j;
            TRIKE_MAT_AT(sys.C, j, i) = 200 + 10 * j + i;
        }
    }
    TRIKE_MAT_AT(sys.D, 0, 1) = 7.5;
    assert_int_equal(trike_ss_channel(&sys, 1, 0, &siso), TRIKE_OK);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            assert_true(TRIKE_MAT_AT(siso.A, i, j) == 10 * i + j);
        assert_true(TRIKE_MAT_AT(siso.B, i, 0) == 100 + 10 * i + 1);
        assert_true(TRIKE_MAT_AT(siso.C, 0, i) == 200 + i);
    }
    assert_true(TRIKE_MAT_AT(siso.D, 0, 0) == 7.5);
    assert_int_equal(trike_ss_channel(&sys, 2, 0, &siso), TRIKE_EINVAL);
    assert_int_equal(trike_ss_channel(&sys, 0, -1, &siso), TRIKE_EINVAL);
    assert_int_equal(trike_ss_channel(&sys, 0, 0, &small), TRIKE_EDIM);
    trike_ss desc;
    assert_int_equal(trike_ss_alloc(&desc, 3, 2, 2, 1), TRIKE_OK);
    assert_int_equal(trike_ss_channel(&desc, 0, 0, &siso), TRIKE_ENOTSUP);
    trike_ss_free(&desc);
    trike_ss_free(&small);
    trike_ss_free(&siso);
    trike_ss_free(&sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strerror),   cmocka_unit_test(test_table_spill),   cmocka_unit_test(test_mat),
        cmocka_unit_test(test_names),      cmocka_unit_test(test_parse_speed), cmocka_unit_test(test_parse_overflow),
        cmocka_unit_test(test_table_formats), cmocka_unit_test(test_channel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
