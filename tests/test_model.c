/* Model files: a speed-dependent second_order model against its hand-built state space, a
 * descriptor state_space model, defaults, overrides, the default model, and the errors of
 * trike_model_read_* with their file:line:column. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>
#include "support.h"

#define EPS DBL_EPSILON

static trike_model *read_ok(const char *text, const trike_override *ov, size_t nov)
{
    trike_model *m = NULL;
    trike_diag d;
    int rc = trike_model_read_string(text, strlen(text), "test.yaml", ov, nov, &m, &d);
    if (rc != TRIKE_OK)
        fail_msg("%s:%d:%d: %s", d.file, d.line, d.column, d.message);
    return m;
}

static int read_bad(const char *text, const trike_override *ov, size_t nov, trike_diag *d)
{
    trike_model *m = (trike_model *)1;
    int rc = trike_model_read_string(text, strlen(text), "bad.yaml", ov, nov, &m, d);
    assert_null(m);
    assert_int_not_equal(rc, TRIKE_OK);
    return rc;
}

static const char sos_text[] =
    "format: trike/1\n"
    "kind: second_order\n"
    "name: two masses\n"
    "speed: 3\n"
    "coordinates: [a, b]\n"
    "inputs: [f]\n"
    "M: [[2.0, 0.5], [0.5, 1.0]]\n"
    "C:\n"
    "  1: [[0.3, -0.1], [0.2, 0.4]]\n"
    "  -1: [[1.0, 0.0], [0.0, 2.0]]\n"
    "K:\n"
    "  0: [[50.0, -10.0], [-10.0, 30.0]]\n"
    "  2: [[0.0, 1.5], [0.0, 0.25]]\n"
    "F: [[1.0], [-2.0]]\n";

/* A = [0 I; -M^-1 K(u), -M^-1 C(u)], B = [0; M^-1 F] with the 2x2 inverse written out */
static void test_second_order_vs_hand_built(void **state)
{
    (void)state;
    trike_model *m = read_ok(sos_text, NULL, 0);
    assert_int_equal(trike_model_kind(m), TRIKE_KIND_SECOND_ORDER);
    assert_int_equal(trike_model_nstates(m), 4);
    assert_int_equal(trike_model_ninputs(m), 1);
    assert_true(trike_model_needs_speed(m));
    assert_true(trike_model_speed_dependent(m));
    assert_string_equal(trike_model_states(m)->name[3], "d_b");
    assert_string_equal(trike_model_outputs(m)->name[2], "d_a");
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const double us[] = {0.5, 3.0, 17.0};
    for (int t = 0; t < 3; t++) {
        double u = us[t];
        double Mm[2][2] = {{2.0, 0.5}, {0.5, 1.0}};
        double C[2][2] = {{0.3 * u + 1.0 / u, -0.1 * u}, {0.2 * u, 0.4 * u + 2.0 / u}};
        double K[2][2] = {{50.0, -10.0 + 1.5 * u * u}, {-10.0, 30.0 + 0.25 * u * u}};
        double F[2] = {1.0, -2.0};
        double det = Mm[0][0] * Mm[1][1] - Mm[0][1] * Mm[1][0];
        double Mi[2][2] = {{Mm[1][1] / det, -Mm[0][1] / det}, {-Mm[1][0] / det, Mm[0][0] / det}};
        double A[4][4] = {{0}}, B[4] = {0};
        A[0][2] = A[1][3] = 1.0;
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++)
                for (int k = 0; k < 2; k++) {
                    A[2 + i][j] -= Mi[i][k] * K[k][j];
                    A[2 + i][2 + j] -= Mi[i][k] * C[k][j];
                }
            for (int k = 0; k < 2; k++)
                B[2 + i] += Mi[i][k] * F[k];
        }
        const trike_ss *sys;
        assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
        /* cond(M) ~ 2.6: both sides are within a few eps of M^-1 K; 32 eps x max|A| */
        double scale = 0.0;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                scale = fmax(scale, fabs(A[i][j]));
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++)
                assert_true(fabs(TRIKE_MAT_AT(sys->A, i, j) - A[i][j]) <= 32 * EPS * scale);
            assert_true(fabs(TRIKE_MAT_AT(sys->B, i, 0) - B[i]) <= 32 * EPS * 4.0);
        }
        /* C = I, D = 0 */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                assert_true(TRIKE_MAT_AT(sys->C, i, j) == (i == j));
        assert_true(TRIKE_MAT_AT(sys->D, 3, 0) == 0.0);
    }
    const trike_ss *sys;
    trike_diag d;
    assert_int_equal(trike_eval_at(ev, 0.0, &sys, &d), TRIKE_EDOMAIN);
    assert_non_null(strstr(d.message, "negative powers of speed"));
    assert_int_equal(trike_eval_at(ev, NAN, &sys, NULL), TRIKE_EDOMAIN);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* trike_eval_state_matrix gives exactly trike_eval_at's A, for every kind of model: a
 * second-order one with constant M, state space with and without a (constant or
 * speed-dependent) E, the vehicle kinds; and the same errors */
static void test_state_matrix_alone(void **state)
{
    (void)state;
    const char *texts[] = {
        "format: trike/1\nkind: state_space\nA: {0: [[0, 1], [-4, -0.4]], 1: [[0, 0], [0, -1]]}\n"
        "B: [[0], [1]]\nE: [[1, 0], [0, 4]]\n",
        "format: trike/1\nkind: state_space\nA: {0: [[0, 1], [-4, -0.4]], -1: [[0, 0], [0, -1]]}\n"
        "B: [[0], [1]]\nE: {0: [[1, 0], [0, 4]], 1: [[0, 0], [0, 1]]}\n",
        "format: trike/1\nkind: state_space\nA: {0: [[0, 1], [-4, -0.4]], 2: [[0, 0], [1, -1]]}\n"
        "B: [[0], [1]]\n",
        "format: trike/1\nkind: second_order\nM: [[2, 0.1], [0.1, 1]]\nC: {1: [[0.3, 1], [0, 0.2]]}\n"
        "K: {0: [[5, 0], [0, 3]], 2: [[0, 1], [0, 0.5]]}\nF: [[1], [0]]\n",
        "format: trike/1\nkind: second_order\nM: {0: [[2, 0], [0, 1]], 1: [[0.1, 0], [0, 0]]}\n"
        "C: [[0.3, 0], [0, 0.2]]\nK: [[5, 0], [0, 3]]\nF: [[1], [0]]\n"};
    const char *files[] = {TRIKE_TEST_DATA "/auto-rickshaw.yaml", TRIKE_TEST_DATA "/bicycle-benchmark.yaml",
                           TRIKE_TEST_DATA "/golden-car.yaml"};
    const int nt = (int)(sizeof texts / sizeof texts[0]), nf = (int)(sizeof files / sizeof files[0]);
    for (int q = 0; q < nt + nf; q++) {
        trike_model *m;
        if (q < nt) {
            m = read_ok(texts[q], NULL, 0);
        } else {
            trike_diag d;
            assert_int_equal(trike_model_read_file(files[q - nt], NULL, 0, &m, &d), TRIKE_OK);
        }
        trike_eval *e1, *e2;
        assert_int_equal(trike_eval_alloc(m, &e1), TRIKE_OK);
        assert_int_equal(trike_eval_alloc(m, &e2), TRIKE_OK);
        const double us[] = {0.7, 3.0, 8.33, 19.5};
        for (int k = 0; k < 4; k++) {
            const trike_ss *sys;
            const trike_mat *A;
            assert_int_equal(trike_eval_at(e1, us[k], &sys, NULL), TRIKE_OK);
            assert_int_equal(trike_eval_state_matrix(e2, us[k], &A, NULL), TRIKE_OK);
            assert_int_equal(A->rows, sys->A.rows);
            for (int j = 0; j < A->cols; j++)
                for (int i = 0; i < A->rows; i++)
                    assert_true(TRIKE_MAT_AT(*A, i, j) == TRIKE_MAT_AT(sys->A, i, j));
        }
        /* u = 0 where the model has 1/u: the same domain error */
        const trike_mat *A;
        trike_diag d = {0};
        if (trike_model_needs_speed(m))
            assert_int_equal(trike_eval_state_matrix(e2, 0.0, &A, &d), TRIKE_EDOMAIN);
        assert_int_equal(trike_eval_state_matrix(e2, NAN, &A, &d), TRIKE_EDOMAIN);
        trike_eval_free(e1);
        trike_eval_free(e2);
        trike_model_free(m);
    }
}

static void test_descriptor_state_space(void **state)
{
    (void)state;
    const char *text = "format: trike/1\nkind: state_space\n"
                       "A: {0: [[0, 1], [-4, -0.4]], 1: [[0, 0], [0, -1]]}\n"
                       "B: [[0], [1]]\n"
                       "E: [[1, 0], [0, 4]]\n"
                       "states: [pos, vel]\ninputs: [force]\n";
    trike_model *m = read_ok(text, NULL, 0);
    assert_string_equal(trike_model_outputs(m)->name[1], "vel"); /* C = I: outputs = states */
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 2.0, &sys, NULL), TRIKE_OK);
    /* E^-1 A: second row divided by 4 (exact in binary) */
    assert_true(TRIKE_MAT_AT(sys->A, 1, 0) == -1.0);
    assert_true(TRIKE_MAT_AT(sys->A, 1, 1) == (-0.4 - 2.0) / 4.0);
    assert_true(TRIKE_MAT_AT(sys->A, 0, 1) == 1.0);
    assert_true(TRIKE_MAT_AT(sys->B, 1, 0) == 0.25);
    assert_true(TRIKE_MAT_AT(sys->C, 1, 1) == 1.0);
    trike_eval_free(ev);
    trike_model_free(m);

    /* a singular E is reported with its place in the file */
    const char *sing = "format: trike/1\nkind: state_space\nA: [[0, 1], [-4, -0.4]]\n"
                       "B: [[0], [1]]\nE: [[1, 2], [2, 4]]\n";
    m = read_ok(sing, NULL, 0);
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    trike_diag d;
    assert_int_equal(trike_eval_at(ev, 0.0, &sys, &d), TRIKE_ESINGULAR);
    assert_int_equal(d.line, 5);
    assert_int_equal(d.column, 1);
    assert_non_null(strstr(d.message, "reciprocal condition number"));
    trike_eval_free(ev);
    trike_model_free(m);
}

static void test_overrides(void **state)
{
    (void)state;
    trike_override ov[] = {{"speed", "7.5"}, {"M.1.2", "0.25"}, {"K.0", "[[40, 0], [0, 20]]"},
                           {"name", "changed"}};
    trike_model *m = read_ok(sos_text, ov, 4);
    double u;
    assert_true(trike_model_speed(m, &u) && u == 7.5);
    assert_string_equal(trike_model_name(m), "changed");
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 1.0, &sys, NULL), TRIKE_OK);
    const trike_sos *sos = trike_eval_sos(ev);
    assert_non_null(sos);
    assert_true(TRIKE_MAT_AT(sos->M, 0, 1) == 0.25);
    assert_true(TRIKE_MAT_AT(sos->M, 1, 0) == 0.5);
    assert_true(TRIKE_MAT_AT(sos->K, 0, 0) == 40.0);
    assert_true(TRIKE_MAT_AT(sos->K, 0, 1) == 1.5); /* 0 + 1.5 u^2 at u = 1 */
    trike_eval_free(ev);
    trike_model_free(m);

    trike_diag d;
    trike_override bad1[] = {{"nosuch.key", "1"}};
    assert_int_equal(read_bad(sos_text, bad1, 1, &d), TRIKE_EMODEL);
    assert_string_equal(d.file, "--set nosuch.key=1");
    trike_override bad2[] = {{"M", "[[1, 2]]"}};
    assert_int_equal(read_bad(sos_text, bad2, 1, &d), TRIKE_EMODEL);
    assert_string_equal(d.file, "--set M=[[1, 2]]");
    assert_non_null(strstr(d.message, "M must be square, it is 1x2"));
    trike_override bad3[] = {{"M.1.9", "1"}};
    assert_int_equal(read_bad(sos_text, bad3, 1, &d), TRIKE_EMODEL);
    trike_override bad4[] = {{"speed", "fast"}};
    assert_int_equal(read_bad(sos_text, bad4, 1, &d), TRIKE_EMODEL);
    assert_non_null(strstr(d.message, "speed must be a number"));
    trike_override bad5[] = {{"Mx", "1"}}; /* a new key is added, then rejected as unknown */
    assert_int_equal(read_bad(sos_text, bad5, 1, &d), TRIKE_EMODEL);
    assert_non_null(strstr(d.message, "unknown key 'Mx'"));
}

static void test_default_model(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    assert_string_equal(trike_model_source(m), "<default>");
    assert_true(strlen(trike_model_default_text()) > 100);
    trike_model_free(m);
}

struct bad_case {
    const char *text;
    int status, line, column;
    const char *needle;
};

static void test_errors(void **state)
{
    (void)state;
    static const struct bad_case cases[] = {
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, 1]\n", TRIKE_EPARSE, 4, 1, "flow sequence"},
        {"- 1\n- 2\n", TRIKE_EMODEL, 1, 1, "mapping"},
        {"kind: second_order\nM: [[1]]\n", TRIKE_EMODEL, 1, 1, "missing key 'format'"},
        {"format: trike/2\nkind: second_order\nM: [[1]]\n", TRIKE_EMODEL, 1, 9, "trike/1"},
        {"format: trike/1\nkind: bicycle\n", TRIKE_EMODEL, 2, 7, "unknown kind"},
        {"format: trike/1\nkind: second_order\nM: [[1]]\nmass: 3\n", TRIKE_EMODEL, 4, 1, "unknown key 'mass'"},
        {"format: trike/1\nkind: second_order\nK: [[1]]\n", TRIKE_EMODEL, 1, 1, "missing key 'M'"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0]]\n", TRIKE_EMODEL, 3, 14, "row 2 has 1"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, 1]]\nK: [[1, 0, 0], [0, 1, 0]]\n", TRIKE_EMODEL, 4, 6, "2x2"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, x]]\n", TRIKE_EMODEL, 3, 17, "M[2][2] must be a number"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, .nan]]\n", TRIKE_EMODEL, 3, 17, "finite"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, -.inf]]\n", TRIKE_EMODEL, 3, 17, "finite"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, 1e999]]\n", TRIKE_EMODEL, 3, 17, "range"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, 1]]\ncoordinates: [a]\n", TRIKE_EMODEL, 4, 15, "1 names but the model has 2"},
        {"format: trike/1\nkind: second_order\nM: [[1, 0], [0, 1]]\ncoordinates: [a, a]\n", TRIKE_EMODEL, 4, 18, "used twice"},
        {"format: trike/1\nkind: second_order\nM: {3: [[1]]}\n", TRIKE_EMODEL, 3, 5, "powers of speed"},
        {"format: trike/1\nkind: second_order\nM: [[1]]\nspeed: -2\n", TRIKE_EMODEL, 4, 8, "from 0 to 1e6 m/s"},
        /* a nominal speed a baseline cannot hold (fuzz_model: check --init wrote 8e87 it then refused) */
        {"format: trike/1\nkind: second_order\nM: [[1]]\nspeed: 8e87\n", TRIKE_EMODEL, 4, 8, "from 0 to 1e6 m/s"},
        {"format: trike/1\nkind: state_space\nA: [[1, 0]]\nB: [[1]]\n", TRIKE_EMODEL, 3, 6, "square"},
        {"format: trike/1\nkind: state_space\nA: [[1]]\nB: [[1], [2]]\n", TRIKE_EMODEL, 4, 6, "1x1"},
        {"format: trike/1\nkind: state_space\nA: [[1]]\n", TRIKE_EMODEL, 1, 1, "missing key 'B'"},
        {"format: trike/1\nkind: state_space\nA: [[1]]\nB: [[1]]\nD: [[0]]\n", TRIKE_EMODEL, 5, 6, "without C"},
        {"format: trike/1\nkind: state_space\nA: 5\nB: [[1]]\n", TRIKE_EMODEL, 3, 4, "list of rows"},
        {"format: trike/1\nkind: state_space\nA: [[1]]\nB: [[1]]\nA: [[2]]\n", TRIKE_EPARSE, 5, 1, "duplicate key"},
        /* trike's own duplicate check (issue 29 item 16): the first duplicate in the text, in a
           flow mapping too, and quoting and escapes do not make two keys different */
        {"format: trike/1\nkind: state_space\nx: {b: 1, a: 2, b: 3, a: 4}\n", TRIKE_EPARSE, 3, 17, "duplicate key"},
        {"format: trike/1\nkind: state_space\nx: {a: 1, \"a\": 2}\n", TRIKE_EPARSE, 3, 11, "duplicate key"},
        {"x: {q: 1, q: 2}\nformat: trike/1\nformat: trike/1\n", TRIKE_EPARSE, 1, 11, "duplicate key"},
        /* an alias key is its anchor's node: not a duplicate of a key with the anchor's name */
        {"format: trike/1\nkind: state_space\nA: [[1]]\nB: [[1]]\nname: &n2 foo\nx: {n2: 1, *n2 : 2}\n", TRIKE_EMODEL, 6, 1, "unknown key 'x'"},
        /* libfyaml 0.7.12 crashes showing an error in long lines with tabs: refused at the tab */
        {"format: trike/1\nname: x\t                                                                                                                                                                                                                                                                                   y\n", TRIKE_EPARSE, 2, 8, "a tab in a line wider than 256 columns"},
        /* libfyaml 0.7.12 leaks on adjacent escaped quotes: refused before it parses */
        {"format: trike/1\nname: 'it''''s'\n", TRIKE_EPARSE, 2, 10, "four single quotes"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        trike_diag d;
        int rc = read_bad(cases[i].text, NULL, 0, &d);
        if (getenv("TRIKE_TEST_VERBOSE"))
            printf("case %zu: %d %d:%d %s\n", i, rc, d.line, d.column, d.message);
        if (rc != cases[i].status || d.line != cases[i].line || d.column != cases[i].column ||
            !strstr(d.message, cases[i].needle) || strcmp(d.file, "bad.yaml") != 0)
            fail_msg("case %zu: got status %d at %s:%d:%d: %s", i, rc, d.file, d.line, d.column,
                     d.message);
    }
    /* a missing file */
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file("/nonexistent/x.yaml", NULL, 0, &m, &d), TRIKE_EIO);
    assert_null(m);
    assert_non_null(strstr(d.message, "cannot open"));
}

static void test_singular_mass(void **state)
{
    (void)state;
    const char *texts[] = {
        /* exactly singular */
        "format: trike/1\nkind: second_order\nM: [[1, 2], [2, 4]]\nK: [[1, 0], [0, 1]]\n",
        /* near-singular: rcond ~ 1e-16 after equilibration */
        "format: trike/1\nkind: second_order\nM: [[1, 1], [1, 1.0000000000000002]]\n",
        /* a zero mass */
        "format: trike/1\nkind: second_order\nM: [[1, 0], [0, 0]]\n",
    };
    for (int i = 0; i < 3; i++) {
        trike_model *m = read_ok(texts[i], NULL, 0);
        trike_eval *ev;
        assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
        const trike_ss *sys;
        trike_diag d;
        assert_int_equal(trike_eval_at(ev, 1.0, &sys, &d), TRIKE_ESINGULAR);
        assert_null(sys);
        assert_int_equal(d.line, 3);
        assert_int_equal(d.column, 1);
        assert_non_null(strstr(d.message, "mass matrix M"));
        assert_non_null(strstr(d.message, "reciprocal condition number"));
        trike_eval_free(ev);
        trike_model_free(m);
    }
    /* badly scaled but well-conditioned after equilibration: accepted (kg and kg m^2 mixed) */
    trike_model *m = read_ok("format: trike/1\nkind: second_order\nM: [[1e6, 0], [0, 1e-6]]\n", NULL, 0);
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 1.0, &sys, NULL), TRIKE_OK);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* a writer thread for the pipe test */
static void *feed(void *arg)
{
    const char *path = arg;
    FILE *fp = fopen(path, "w");
    if (fp) {
        fputs("format: trike/1\nkind: quarter_car\nsprung_mass: 250\nunsprung_mass: 30\n"
              "spring_stiffness: 16000\ndamping: 1000\ntyre_stiffness: 160000\n", fp);
        fclose(fp);
    }
    return NULL;
}

/* input paths (issue 14): a model from a pipe (libfyaml's file reader crashed on unseekable
   streams: files are now read into memory first); the 2-byte file that made libfyaml's
   directive scanner spin forever (tests/data/bad/directive-hang.yaml), also as a --set value;
   invalid UTF-8, a NUL byte, an empty file and a directory: each a clean error with its place */
static void test_input_paths(void **state)
{
    (void)state;
    char dir[] = "/tmp/trike-test-XXXXXX", fifo[64];
    assert_non_null(mkdtemp(dir));
    snprintf(fifo, sizeof fifo, "%s/model.yaml", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, feed, fifo), 0);
    trike_model *m;
    trike_diag d;
    int rc = trike_model_read_file(fifo, NULL, 0, &m, &d);
    pthread_join(th, NULL);
    if (rc != TRIKE_OK)
        fail_msg("pipe: %s", d.message);
    assert_int_equal(trike_model_kind(m), TRIKE_KIND_QUARTER_CAR);
    trike_model_free(m);
    unlink(fifo);
    static const struct {
        const char *bytes;
        size_t len;
        int rc, line, col;
        const char *needle;
    } cases[] = {
        {"%\x97", 2, TRIKE_EPARSE, 1, 1, "YAML directives"},
        {"format: trike/1\nname: \xff\n", 24, TRIKE_EPARSE, 2, 7, "not valid UTF-8"},
        {"format: trike/1\nkind\0: x\n", 24, TRIKE_EPARSE, 2, 5, "a NUL byte"},
        {"", 0, TRIKE_EMODEL, 1, 1, "the file is empty"}, /* file:1:1, as every input error */
    };
    char path[96];
    snprintf(path, sizeof path, "%s/bad.yaml", dir);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        FILE *fp = fopen(path, "wb");
        assert_non_null(fp);
        fwrite(cases[i].bytes, 1, cases[i].len, fp);
        fclose(fp);
        rc = trike_model_read_file(path, NULL, 0, &m, &d);
        if (rc != cases[i].rc || d.line != cases[i].line || d.column != cases[i].col || !strstr(d.message, cases[i].needle))
            fail_msg("case %zu: %d at %d:%d: %s", i, rc, d.line, d.column, d.message);
    }
    unlink(path);
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/bad/directive-hang.yaml", NULL, 0, &m, &d), TRIKE_EPARSE);
    assert_int_equal(trike_model_read_file(dir, NULL, 0, &m, &d), TRIKE_EIO);
    assert_non_null(strstr(d.message, "directory"));
    rmdir(dir);
    static const trike_override empty[] = {{".", "1"}, {"steering..trail", "1"}, {"mass.", "1"}};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(trike_model_read_default(&empty[i], 1, &m, &d), TRIKE_EMODEL);
        assert_non_null(strstr(d.message, "empty component"));
    }
    const trike_override ov = {"name", "%\x97"};
    assert_int_equal(trike_model_read_default(&ov, 1, &m, &d), TRIKE_EMODEL);
    assert_non_null(strstr(d.message, "YAML directives"));
}


/* ---- large matrices (read from the text, io/yaml_lift.h) ---------------------------------- */

/* the token of entry (i, j): exact binary fractions in the spellings strtod and YAML accept */
static void token(int i, int j, char *buf, size_t size)
{
    static const char *const forms[] = {"%.17g", "%+.17g", "%.6e", "%.3E"};
    const double v = i == j ? -(double)(i + 1) : (double)((i * 7 + j * 3) % 11 - 5) / 8.0;
    snprintf(buf, size, forms[(i + j) % 4], v);
    if (v > -1 && v < 1 && v != 0 && (i + j) % 4 == 0) { /* "-.5", ".125": no leading zero */
        char t[64];
        snprintf(t, sizeof t, "%s", buf);
        snprintf(buf, size, "%s%s", v < 0 ? "-" : "", t + (v < 0 ? 2 : 1));
    }
}

/* A (n x n) written with rows separated by sep, B all ones, C the first state */
static char *big_text(int n, const char *prefix, const char *sep, const char *suffix)
{
    size_t cap = (size_t)n * n * 32 + 4096, k = 0;
    char *t = malloc(cap);
    assert_non_null(t);
    k += (size_t)snprintf(t + k, cap - k, "format: trike/1\nkind: state_space\n%s[", prefix);
    for (int i = 0; i < n; i++) {
        k += (size_t)snprintf(t + k, cap - k, "%s[", i ? sep : "");
        for (int j = 0; j < n; j++) {
            char tok[64];
            token(i, j, tok, sizeof tok);
            k += (size_t)snprintf(t + k, cap - k, "%s%s", j ? ", " : "", tok);
        }
        k += (size_t)snprintf(t + k, cap - k, "]");
    }
    k += (size_t)snprintf(t + k, cap - k, "]\nB: [");
    for (int i = 0; i < n; i++)
        k += (size_t)snprintf(t + k, cap - k, "%s[1]", i ? ", " : "");
    k += (size_t)snprintf(t + k, cap - k, "]\nC: [[1");
    for (int j = 1; j < n; j++)
        k += (size_t)snprintf(t + k, cap - k, ", 0");
    k += (size_t)snprintf(t + k, cap - k, "]]\n%s", suffix);
    return t;
}

/* the 1-based line and column of the first occurrence of what in text */
static void line_col(const char *text, const char *what, int *line, int *col)
{
    const char *at = strstr(text, what);
    assert_non_null(at);
    *line = 1;
    *col = 1;
    for (const char *p = text; p < at; p++) {
        if (*p == '\n') {
            ++*line;
            *col = 1;
        } else {
            ++*col;
        }
    }
}

/* A 60-state model's matrices, in three layouts (one line; a row a line; the value on the
 * next line), read entry for entry as strtod reads their text; an override into one; errors
 * in and after them at the file:line:column of the node, as for small matrices; a file with a
 * block scalar (read without the text scanner) gives the same matrix. */
static void test_large_matrices(void **state)
{
    (void)state;
    const int n = 60;
    const char *layouts[][2] = {{"A: ", ", "}, {"A: ", ",\n   "}, {"A:\n  ", ",\n  "},
                                {"description: |\n  a model\nA: ", ", "}};
    for (size_t l = 0; l < sizeof layouts / sizeof layouts[0]; l++) {
        char *text = big_text(n, layouts[l][0], layouts[l][1], "");
        trike_override ov = {"A.2.3", "7"};
        for (int with_ov = 0; with_ov < 2; with_ov++) {
            trike_model *m = read_ok(text, &ov, (size_t)with_ov);
            trike_eval *ev = NULL;
            const trike_ss *sys;
            assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
            assert_int_equal(trike_eval_at(ev, 1.0, &sys, NULL), TRIKE_OK);
            assert_int_equal(sys->n, n);
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    char tok[64];
                    token(i, j, tok, sizeof tok);
                    const double want = with_ov && i == 1 && j == 2 ? 7.0 : strtod(tok, NULL);
                    if (TRIKE_MAT_AT(sys->A, i, j) != want)
                        fail_msg("layout %zu: A[%d][%d] = %.17g, the text says %s", l, i + 1, j + 1,
                                 TRIKE_MAT_AT(sys->A, i, j), tok);
                }
            assert_true(TRIKE_MAT_AT(sys->B, n - 1, 0) == 1.0);
            trike_eval_free(ev);
            trike_model_free(m);
        }
        free(text);
    }
    /* errors: an unknown key after the matrix, at its own line; A that is not square, at A's
       first number */
    trike_diag d;
    char *text = big_text(n, "A: ", ",\n   ", "bogus: 1\n");
    int line, col;
    read_bad(text, NULL, 0, &d);
    line_col(text, "bogus", &line, &col);
    assert_int_equal(d.line, line);
    assert_int_equal(d.column, 1);
    assert_non_null(strstr(d.message, "unknown key 'bogus'"));
    free(text);
    /* E of 60 x 59 (read from the text too): the message points at its first number */
    char e[60 * 59 * 8 + 64];
    size_t k = (size_t)snprintf(e, sizeof e, "E: [");
    for (int i = 0; i < n; i++) {
        k += (size_t)snprintf(e + k, sizeof e - k, "%s[", i ? ", " : "");
        for (int j = 0; j < n - 1; j++)
            k += (size_t)snprintf(e + k, sizeof e - k, "%s%d", j ? ", " : "", i == j ? 1 : 0);
        k += (size_t)snprintf(e + k, sizeof e - k, "]");
    }
    snprintf(e + k, sizeof e - k, "]\n");
    text = big_text(n, "A: ", ", ", e);
    read_bad(text, NULL, 0, &d);
    line_col(text, "E: ", &line, &col);
    assert_int_equal(d.line, line);
    assert_int_equal(d.column, 6); /* "E: [[" then the first number */
    assert_non_null(strstr(d.message, "E must be 60x60, it is 60x59"));
    free(text);
    /* what the scanner leaves to libfyaml (found by review): a matrix where no matrix belongs
       is still refused as the wrong type; rows at column 0 are still libfyaml's indentation
       error; a quoted string after an anchor keeps its text */
    char zeros[2048];
    size_t z = (size_t)snprintf(zeros, sizeof zeros, "[[0");
    for (int i = 0; i < 400; i++)
        z += (size_t)snprintf(zeros + z, sizeof zeros - z, ", 0");
    snprintf(zeros + z, sizeof zeros - z, "]]");
    char t2[8192];
    snprintf(t2, sizeof t2, "format: trike/1\nkind: state_space\ndescription: %s\nA: [[1]]\nB: [[1]]\n", zeros);
    read_bad(t2, NULL, 0, &d);
    assert_int_equal(d.line, 3);
    assert_int_equal(d.column, 16);
    assert_non_null(strstr(d.message, "description must be text"));
    zeros[strlen(zeros) - 1] = '\0'; /* one row: [0, 0, ...] */
    snprintf(t2, sizeof t2, "format: trike/1\nkind: state_space\nA: [%s,\n%s]\nB: [[1]]\n", zeros + 1, zeros + 1);
    assert_int_equal(read_bad(t2, NULL, 0, &d), TRIKE_EPARSE);
    assert_int_equal(d.line, 4);
    assert_int_equal(d.column, 1);
    snprintf(t2, sizeof t2, "format: trike/1\nkind: state_space\nname: &n 'x\n  A: %s'\nA: [[1]]\nB: [[1]]\n", zeros);
    read_bad(t2, NULL, 0, &d); /* the name, 2 KB long, is refused as too long: it was read as text */
    assert_non_null(strstr(d.message, "name is longer than"));
}

/* trike_model_modes_at against the closed form of two uncoupled oscillators, q_i'' + c u q_i'
 * + w_i^2 q_i = 0 (w = 2 pi [1, 2] rad/s): lambda = -zeta w +- i w sqrt(1 - zeta^2), zeta =
 * c u / (2 w); each mode is its own coordinate, named as it (a generic model), alone
 * dominant. Then the vehicle model: the report's labels and dominant coordinates are those of
 * trike_model_label_modes and trike_model_mode_dominant, and an evaluation error is placed
 * in the file. */
static void test_modes_at(void **state)
{
    (void)state;
    const double w1 = 2.0 * M_PI, w2 = 4.0 * M_PI, c = 0.1;
    char text[512];
    snprintf(text, sizeof text,
             "format: trike/1\nkind: second_order\ncoordinates: [a, b]\nM: [[1, 0], [0, 1]]\n"
             "C: {1: [[%.17g, 0], [0, %.17g]]}\nK: [[%.17g, 0], [0, %.17g]]\n",
             c, c, w1 * w1, w2 * w2);
    trike_model *m = read_ok(text, NULL, 0);
    trike_model_modes *mm;
    assert_int_equal(trike_model_modes_alloc(m, &mm), TRIKE_OK);
    for (double u = 1.0; u <= 4.0; u += 1.5) {
        trike_modes_report rep;
        trike_diag d;
        assert_int_equal(trike_model_modes_at(mm, u, &rep, &d), TRIKE_OK);
        assert_true(rep.speed == u);
        assert_int_equal(rep.modes->count, 2);
        assert_non_null(rep.mode_labels);
        assert_non_null(rep.dominance);
        for (int k = 0; k < 2; k++) {
            const trike_mode *md = &rep.modes->mode[k];
            const double w = k == 0 ? w1 : w2, zeta = c * u / (2.0 * w);
            const double complex exact = -zeta * w + I * w * sqrt(1.0 - zeta * zeta);
            if (!(cabs(md->eigenvalue - exact) <= 64 * DBL_EPSILON * w))
                fail_msg("u = %g, mode %d: %.17g%+.17gi, exact %.17g%+.17gi", u, k, creal(md->eigenvalue),
                         cimag(md->eigenvalue), creal(exact), cimag(exact));
            assert_string_equal(rep.mode_labels[k], k == 0 ? "a" : "b");
            assert_int_equal(rep.dominance[k].count, 1);
            assert_int_equal(rep.dominance[k].idx[0], k);
            assert_true(rep.dominance[k].amp[0] == 1.0);
        }
    }
    trike_model_modes_free(mm);
    trike_model_free(m);

    /* the vehicle: what the report says is what the naming calls say */
    trike_model *v;
    assert_int_equal(trike_model_read_default(NULL, 0, &v, NULL), TRIKE_OK);
    assert_int_equal(trike_model_modes_alloc(v, &mm), TRIKE_OK);
    trike_modes_report rep;
    assert_int_equal(trike_model_modes_at(mm, 6.0, &rep, NULL), TRIKE_OK);
    trike_label *lab = calloc((size_t)rep.modes->count, sizeof *lab);
    assert_non_null(lab);
    assert_int_equal(trike_model_label_modes(v, 6.0, rep.modes, lab), TRIKE_OK);
    for (int k = 0; k < rep.modes->count; k++) {
        int idx[TRIKE_MODE_MAX_DOMINANT];
        double amp[TRIKE_MODE_MAX_DOMINANT];
        const int nd = trike_model_mode_dominant(v, &rep.modes->mode[k], idx, amp, TRIKE_MODE_MAX_DOMINANT);
        assert_string_equal(rep.mode_labels[k], lab[k]);
        assert_int_equal(rep.dominance[k].count, nd);
        for (int q = 0; q < nd; q++) {
            assert_int_equal(rep.dominance[k].idx[q], idx[q]);
            assert_true(rep.dominance[k].amp[q] == amp[q]);
        }
    }
    free(lab);
    trike_model_modes_free(mm);
    trike_model_free(v);

    /* an evaluation error keeps the evaluator's place in the file */
    m = read_ok("format: trike/1\nkind: state_space\nA: {-1: [[-1]]}\nB: [[1]]\n", NULL, 0);
    assert_int_equal(trike_model_modes_alloc(m, &mm), TRIKE_OK);
    trike_diag d;
    assert_int_equal(trike_model_modes_at(mm, 0.0, &rep, &d), TRIKE_EDOMAIN);
    assert_string_equal(d.file, "test.yaml");
    assert_non_null(strstr(d.message, "negative powers of speed"));
    assert_null(rep.modes);
    trike_model_modes_free(mm);
    trike_model_free(m);
}


/* the parameter interface (issue 28 item 5): a model built from another with one parameter set
 * equals, bit for bit in every matrix at a speed, the file read with that --set override (the
 * reader is the independent path: it parses the text); and the value reads back */
static void same_system(const trike_model *a, const trike_model *b, double u, const char *what)
{
    trike_eval *ea, *eb;
    const trike_ss *sa, *sb;
    assert_int_equal(trike_eval_alloc(a, &ea), TRIKE_OK);
    assert_int_equal(trike_eval_alloc(b, &eb), TRIKE_OK);
    assert_int_equal(trike_eval_at(ea, u, &sa, NULL), TRIKE_OK);
    assert_int_equal(trike_eval_at(eb, u, &sb, NULL), TRIKE_OK);
    assert_true(sa->n == sb->n && sa->m == sb->m && sa->p == sb->p);
    const trike_mat *ma[4] = {&sa->A, &sa->B, &sa->C, &sa->D}, *mb[4] = {&sb->A, &sb->B, &sb->C, &sb->D};
    for (int k = 0; k < 4; k++)
        for (int j = 0; j < ma[k]->cols; j++)
            for (int i = 0; i < ma[k]->rows; i++)
                if (memcmp(&TRIKE_MAT_AT(*ma[k], i, j), &TRIKE_MAT_AT(*mb[k], i, j), sizeof(double)))
                    fail_msg("%s: matrix %d (%d,%d) %.17g vs %.17g", what, k, i, j, TRIKE_MAT_AT(*ma[k], i, j),
                             TRIKE_MAT_AT(*mb[k], i, j));
    trike_eval_free(ea);
    trike_eval_free(eb);
}

static void test_with_param(void **state)
{
    (void)state;
    static const struct {
        const char *file, *key, *value;
        double v;
    } cases[] = {
        {NULL, "steering.trail", "0.0731", 0.0731},
        {NULL, "steering.damping", "17.5", 17.5},
        {NULL, "mass", "512.25", 512.25},
        {NULL, "wheels.front.cornering_stiffness", "12345.5", 12345.5},
        {NULL, "wheels.2.x", "-0.91", -0.91},
        {NULL, "speed", "9.5", 9.5},
        {TRIKE_EXAMPLES "/auto-rickshaw-flexible.yaml", "steering.bending.stiffness", "4100", 4100},
        {TRIKE_EXAMPLES "/auto-rickshaw-flexible.yaml", "wheels.rear_left.suspension.damping", "1234.5", 1234.5},
        {TRIKE_EXAMPLES "/tadpole.yaml", "camber_control.gain_roll", "0.37", 0.37},
        {TRIKE_TEST_DATA "/golden-car.yaml", "tyre_stiffness", "190000.5", 190000.5},
        {TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "M.1.2", "2.5", 2.5},
        {TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "K.2.1.2", "75.25", 75.25},
        {TRIKE_TEST_DATA "/bicycle-benchmark.yaml", "C.1.2.1", "-0.75", -0.75},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        trike_model *base, *set, *ref;
        trike_diag d;
        const trike_override ov = {cases[c].key, cases[c].value};
        const char *f = cases[c].file;
        assert_int_equal(f ? trike_model_read_file(f, NULL, 0, &base, &d) : trike_model_read_default(NULL, 0, &base, &d),
                         TRIKE_OK);
        assert_int_equal(f ? trike_model_read_file(f, &ov, 1, &ref, &d) : trike_model_read_default(&ov, 1, &ref, &d),
                         TRIKE_OK);
        if (trike_model_with_param(base, cases[c].key, cases[c].v, &set, &d) != TRIKE_OK)
            fail_msg("%s: %s", cases[c].key, d.message);
        double got;
        assert_int_equal(trike_model_param_get(set, cases[c].key, &got, &d), TRIKE_OK);
        assert_true(got == cases[c].v);
        assert_true(trike_model_hash(set) != trike_model_hash(base));
        assert_string_equal(trike_model_source(set), trike_model_source(base));
        same_system(set, ref, 3.7, cases[c].key);
        /* and the labels: the same names at a speed, inherited from the same reference */
        trike_model_modes *ma, *mb;
        trike_modes_report ra, rb;
        assert_int_equal(trike_model_modes_alloc(set, &ma), TRIKE_OK);
        assert_int_equal(trike_model_modes_alloc(ref, &mb), TRIKE_OK);
        assert_int_equal(trike_model_modes_at(ma, 3.7, &ra, &d), TRIKE_OK);
        assert_int_equal(trike_model_modes_at(mb, 3.7, &rb, &d), TRIKE_OK);
        for (int i = 0; i < ra.modes->count; i++)
            assert_string_equal(ra.mode_labels[i], rb.mode_labels[i]);
        trike_model_modes_free(ma);
        trike_model_modes_free(mb);
        trike_model_free(set);
        trike_model_free(ref);
        trike_model_free(base);
    }
    /* refusals: no such key, a section the model lacks, a value the builder refuses, a speed
       term the matrix lacks, a dependent matrix addressed without its power, not finite */
    trike_model *m, *out;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    static const char *const bad[] = {"nokey", "steering.bending.stiffness", "camber_control.gain_roll",
                                      "wheels.middle.x", "mass", "steering..trail", "steering.trail.",
                                      "wheels.front.suspension.stiffness.junk", ".mass"};
    const double bv[] = {1, 1, 1, 1, -5, 1, 1, 1, 1};
    for (int i = 0; i < 9; i++) {
        assert_int_equal(trike_model_with_param(m, bad[i], bv[i], &out, &d), TRIKE_EMODEL);
        assert_null(out);
        assert_true(d.message[0] != '\0');
    }
    assert_int_equal(trike_model_with_param(m, "mass", NAN, &out, &d), TRIKE_EDOMAIN);
    trike_model_free(m);
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/bicycle-benchmark.yaml", NULL, 0, &m, &d), TRIKE_OK);
    static const char *const gbad[] = {"K.1.2", "K.1.1.2", "M.3.1", "X.1.1", "M.1.1.1.1", "K.9.1.1",
                                       /* other spellings of an entry are not keys (review) */
                                       "C..1.1.2", "C.1.01.2", "C.+1.1.2", "C.1.1.2."};
    for (int i = 0; i < 10; i++) {
        assert_int_equal(trike_model_with_param(m, gbad[i], 1.0, &out, &d), TRIKE_EMODEL);
        assert_non_null(strstr(d.message, gbad[i]));
    }
    trike_model_free(m);
}


/* issue 28 item 3: every layout a YAML writer produces is read straight from the text (block
 * rows of flow sequences, at the key's column or below it, block-in-block, flow with comments
 * and trailing commas, speed terms in block style), each entry equal to strtod of its token,
 * an override into one still applied, and a ragged row refused where libfyaml's path refuses
 * it; and the fast decimal path agrees with strtod bit for bit on tokens of every shape */
static char *layout_text(int n, int layout)
{
    size_t cap = (size_t)n * n * 40 + 4096, k = 0;
    char *t = malloc(cap);
    assert_non_null(t);
    k += (size_t)snprintf(t + k, cap - k, "format: trike/1\nkind: state_space\n%s",
                          layout == 4 ? "A:\n  0:\n" : layout == 3 ? "A: [\n" : "A:\n");
    for (int i = 0; i < n; i++) {
        char row[4096];
        size_t r = 0;
        for (int j = 0; j < n; j++) {
            char tok[64];
            token(i, j, tok, sizeof tok);
            r += (size_t)snprintf(row + r, sizeof row - r, layout == 2 ? "%s%s" : "%s%s",
                                  layout == 2 ? (j ? "\n    - " : "") : (j ? ", " : ""), tok);
        }
        if (layout == 0) /* block rows of flow rows, below the key, a comment on each */
            k += (size_t)snprintf(t + k, cap - k, "  - [%s]  # row %d\n", row, i + 1);
        else if (layout == 1) /* at the key's own column, a comment line between */
            k += (size_t)snprintf(t + k, cap - k, "- [%s]\n%s", row, i == 3 ? "# between\n" : "");
        else if (layout == 2) /* block in block */
            k += (size_t)snprintf(t + k, cap - k, "  - - %s\n", row);
        else if (layout == 3) /* flow, a comment after each row, a trailing comma */
            k += (size_t)snprintf(t + k, cap - k, "  [%s],  # row %d\n", row, i + 1);
        else /* a speed term, block rows */
            k += (size_t)snprintf(t + k, cap - k, "    - [%s]\n", row);
    }
    k += (size_t)snprintf(t + k, cap - k, "%sB: [", layout == 3 ? "  ]\n" : "");
    for (int i = 0; i < n; i++)
        k += (size_t)snprintf(t + k, cap - k, "%s[1]", i ? ", " : "");
    snprintf(t + k, cap - k, "]\n");
    return t;
}

static void test_matrix_layouts(void **state)
{
    (void)state;
    const int n = 60;
    for (int layout = 0; layout < 5; layout++) {
        char *text = layout_text(n, layout);
        trike_override ov = {layout == 4 ? "A.0.2.3" : "A.2.3", "7"};
        for (int with_ov = 0; with_ov < 2; with_ov++) {
            trike_model *m = read_ok(text, &ov, (size_t)with_ov);
            trike_eval *ev = NULL;
            const trike_ss *sys;
            assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
            assert_int_equal(trike_eval_at(ev, 1.0, &sys, NULL), TRIKE_OK);
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    char tok[64];
                    token(i, j, tok, sizeof tok);
                    const double want = with_ov && i == 1 && j == 2 ? 7.0 : strtod(tok, NULL);
                    if (memcmp(&TRIKE_MAT_AT(sys->A, i, j), &want, sizeof want))
                        fail_msg("layout %d: A[%d][%d] = %.17g, the text says %s", layout, i + 1, j + 1,
                                 TRIKE_MAT_AT(sys->A, i, j), tok);
                }
            trike_eval_free(ev);
            trike_model_free(m);
        }
        free(text);
    }
    /* a ragged block row: refused, naming the row, by the same path as a small matrix */
    char *text = layout_text(n, 0);
    char *row5 = strstr(text, "# row 5\n") + 8, *cut = strchr(row5, ']');
    char *comma = cut;
    while (*comma != ',')
        comma--;
    memmove(comma, cut, strlen(cut) + 1); /* row 6 loses its last entry */
    trike_diag d;
    read_bad(text, NULL, 0, &d);
    assert_non_null(strstr(d.message, "row 6 has 59 entries where row 1 has 60"));
    int line, col;
    line_col(text, "# row 6", &line, &col);
    assert_int_equal(d.line, line);
    free(text);
    /* decimals of every shape through the fast path and strtod: bit for bit */
    static const char *const forms[] = {"%.1f", "%.6f", "%.12g", "%.15g", "%.17g", "%.3e", "%.8E", "%+.5g", "%.0f", "%.9e"};
    unsigned long long x = 12345;
    enum { N = 40 };
    size_t cap = N * N * 40 + 256, k = 0;
    char *t = malloc(cap), (*tok)[40] = malloc(N * N * sizeof *tok);
    assert_true(t && tok);
    k += (size_t)snprintf(t + k, cap - k, "format: trike/1\nkind: state_space\nA: [");
    for (int i = 0; i < N * N; i++) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        const double mant = (double)(x >> 11) * 0x1.0p-53, ex = (double)((int)((x >> 3) % 45) - 22);
        double v = (x & 1 ? -1 : 1) * mant * pow(10.0, ex);
        if (i % 97 == 0) v = i % 2 ? -0.0 : 1e22;
        snprintf(tok[i], sizeof tok[i], forms[i % 10], v);
        k += (size_t)snprintf(t + k, cap - k, "%s%s%s%s", i % N ? ", " : (i ? "], [" : "["), tok[i], "",
                              i == N * N - 1 ? "]]\n" : "");
    }
    k += (size_t)snprintf(t + k, cap - k, "B: [");
    for (int i = 0; i < N; i++)
        k += (size_t)snprintf(t + k, cap - k, "%s[1]", i ? ", " : "");
    snprintf(t + k, cap - k, "]\n");
    trike_model *m = read_ok(t, NULL, 0);
    trike_eval *ev = NULL;
    const trike_ss *sys;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(ev, 1.0, &sys, NULL), TRIKE_OK);
    for (int i = 0; i < N * N; i++) {
        /* == and not the bits: A(u) = 0 + 1 * A_0 turns -0 into +0 in the evaluation */
        const double want = strtod(tok[i], NULL), got = TRIKE_MAT_AT(sys->A, i / N, i % N);
        if (!(got == want))
            fail_msg("'%s' read as %.17g, strtod gives %.17g", tok[i], got, want);
    }
    trike_eval_free(ev);
    trike_model_free(m);
    free(t);
    free(tok);
}


/* the differential review's cases (tests/data/lift/, each padded past the lift threshold): what
 * libfyaml's node reader gives, the scanner must give too; it now leaves them to libfyaml */
static void test_lift_differential_cases(void **state)
{
    (void)state;
    static const struct {
        const char *file, *where, *msg; /* where NULL: read, with the rows libfyaml sees */
        int noutputs;
    } cases[] = {
        {"cr_comment.yaml", NULL, NULL, 3},   /* a lone CR ends the comment's line: C has 3 rows */
        {"cr_block.yaml", NULL, NULL, 3},
        {"cr_flow_indent.yaml", ":5:1", "wrongly indented sequence start in flow mode", 0},
        {"span.yaml", ":5:1", "wrongly indented flow sequence", 0},
        {"tab_bib.yaml", ":4:4", "cannot use tab for indentation of block entry", 0},
        {"zeros.yaml", ":3:6", "must be a number", 0},
        {"json_adjacent_ok.yaml", ":1:63", "name is longer than 127 characters", 0},
        {"json_adjacent.yaml", ":1:64", "got ' A: [[1.25, 1.25", 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/lift/%s", TRIKE_TEST_DATA, cases[i].file);
        trike_model *m = NULL;
        trike_diag d;
        const int rc = trike_model_read_file(path, NULL, 0, &m, &d);
        if (!cases[i].where) {
            if (rc != TRIKE_OK)
                fail_msg("%s: %s", cases[i].file, d.message);
            assert_int_equal(trike_model_noutputs(m), cases[i].noutputs);
            trike_model_free(m);
            continue;
        }
        char where[64];
        snprintf(where, sizeof where, ":%d:%d", d.line, d.column);
        if (rc == TRIKE_OK || strcmp(where, cases[i].where) || !strstr(d.message, cases[i].msg))
            fail_msg("%s: status %d at %s: %s (expected %s: %s)", cases[i].file, rc, where, d.message, cases[i].where,
                     cases[i].msg);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_second_order_vs_hand_built),
        cmocka_unit_test(test_descriptor_state_space),
        cmocka_unit_test(test_state_matrix_alone),
        cmocka_unit_test(test_overrides),
        cmocka_unit_test(test_default_model),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_singular_mass),
        cmocka_unit_test(test_input_paths),
        cmocka_unit_test(test_large_matrices),
        cmocka_unit_test(test_matrix_layouts),
        cmocka_unit_test(test_lift_differential_cases),
        cmocka_unit_test(test_modes_at),
        cmocka_unit_test(test_with_param),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
