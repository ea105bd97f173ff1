/* Vehicle models against independent results.
 * quarter_car: the IRI Golden Car (Sayers 1986, ASTM E1926) against its hand-built state
 * space, and the frequency responses road -> body / body_acc / travel / tyre force, with tyre
 * damping, against the closed-form transfer functions of the two-mass system
 *     det(s) = (m_s s^2 + c s + k)(m_u s^2 + (c + c_t) s + k + k_t) - (c s + k)^2
 *     z_s / r = (c s + k)(c_t s + k_t) / det,   z_u / r = (m_s s^2 + c s + k)(c_t s + k_t) / det.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "support.h"

static trike_model *load(const char *text)
{
    trike_model *m;
    trike_diag d;
    int rc = trike_model_read_string(text, strlen(text), "qc.yaml", NULL, 0, &m, &d);
    if (rc != TRIKE_OK)
        fail_msg("%s:%d:%d: %s", d.file, d.line, d.column, d.message);
    return m;
}

static void test_golden_car(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/golden-car.yaml", NULL, 0, &m, &d), TRIKE_OK);
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 22.22, &sys, NULL), TRIKE_OK);
    /* hand-built: per unit sprung mass, x = [zs, zu, zs', zu'] */
    const double kt = 653.0, k = 63.3, c = 6.0, mu = 0.15;
    trike_mat A;
    assert_int_equal(trike_mat_alloc(&A, 4, 4), TRIKE_OK);
    double a[4][4] = {{0, 0, 1, 0}, {0, 0, 0, 1}, {-k, k, -c, c}, {k / mu, -(k + kt) / mu, c / mu, -c / mu}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            TRIKE_MAT_AT(A, i, j) = a[i][j];
    trike_modal_ws *ws;
    trike_modes m1, m2;
    assert_int_equal(trike_modal_ws_alloc(&ws, 4), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&m1, 4, 2), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&m2, 4, 2), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, 0, &m1, ws), TRIKE_OK);
    assert_int_equal(trike_modal(&A, 0, &m2, ws), TRIKE_OK);
    double e = ts_match_max_relerr(m1.eigenvalues, m2.eigenvalues, 4, 1.0);
    assert_true(e <= 16 * DBL_EPSILON * 40); /* cond <= 40 */
    /* the labels: bounce at ~1.2 Hz, wheel hop at ~10.8 Hz (IRI: 1.2 and 10 Hz class) */
    char l0[32], l1[32];
    trike_mode_label(&m1.mode[0], trike_model_labels(m), l0, sizeof l0);
    trike_mode_label(&m1.mode[1], trike_model_labels(m), l1, sizeof l1);
    assert_string_equal(l0, "bounce");
    assert_string_equal(l1, "wheel hop");
    assert_true(m1.mode[0].wn_hz > 1.1 && m1.mode[0].wn_hz < 1.4);
    assert_true(m1.mode[1].wn_hz > 10.0 && m1.mode[1].wn_hz < 11.5);
    trike_modes_free(&m1);
    trike_modes_free(&m2);
    trike_modal_ws_free(ws);
    trike_mat_free(&A);
    trike_eval_free(ev);
    trike_model_free(m);
}

static void test_quarter_car_responses(void **state)
{
    (void)state;
    const double ms = 180, mu = 22, k = 12000, c = 900, kt = 150000, ct = 300;
    trike_model *m = load("format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\n"
                          "spring_stiffness: 12000\ndamping: 900\ntyre_stiffness: 150000\n"
                          "tyre_damping: 300\n");
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 0.0, &sys, NULL), TRIKE_OK);
    assert_int_equal(sys->p, 6);
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, 4, 1, 6), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    const double w[] = {0.3, 3.0, 8.0, 30.0, 70.0, 300.0};
    for (int q = 0; q < 6; q++) {
        double complex s = I * w[q], G[6];
        assert_int_equal(trike_freq_eval(fw, s, G), TRIKE_OK);
        double complex det = (ms * s * s + c * s + k) * (mu * s * s + (c + ct) * s + k + kt) - (c * s + k) * (c * s + k);
        double complex zs = (c * s + k) * (ct * s + kt) / det;
        double complex zu = (ms * s * s + c * s + k) * (ct * s + kt) / det;
        double complex ex[6] = {zs, zu, s * s * zs, zs - zu, zu - 1.0, kt * (1.0 - zu)};
        for (int o = 0; o < 6; o++) {
            /* trike's side is accurate to ~1e-16 (test_freq); the closed form is evaluated in
             * double and its det(s) cancels at most 1e3-fold across these frequencies, so
             * 1e3 x 16 eps bounds the comparison */
            double tol = 1e3 * 16 * DBL_EPSILON * cabs(ex[o]);
            if (!(cabs(G[o] - ex[o]) <= tol))
                fail_msg("output %s at w = %g: %g%+gi vs %g%+gi", sys->outputs.name[o], w[q],
                         creal(G[o]), cimag(G[o]), creal(ex[o]), cimag(ex[o]));
        }
    }
    trike_freq_ws_free(fw);
    trike_eval_free(ev);
    trike_model_free(m);
}

static void test_quarter_car_bad_input(void **state)
{
    (void)state;
    static const struct {
        const char *text, *needle;
        int line, col;
    } cases[] = {
        {"format: trike/1\nkind: quarter_car\nsprung_mass: -180\nunsprung_mass: 22\nspring_stiffness: 1\ndamping: 1\ntyre_stiffness: 1\n",
         "sprung_mass must be > 0 (kg), got -180", 3, 14},
        {"format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\nspring_stiffness: 0\ndamping: 1\ntyre_stiffness: 1\n",
         "spring_stiffness must be > 0 (N/m)", 5, 19},
        {"format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\nspring_stiffness: 1\ndamping: -1\ntyre_stiffness: 1\n",
         "damping must be >= 0", 6, 10},
        {"format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\nspring_stiffness: 1\ndamping: 1\n",
         "missing key 'tyre_stiffness' (N/m", 1, 1},
        {"format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\nspring_stiffness: 1\ndamping: 1\ntyre_stiffness: 1\nmass: 3\n",
         "unknown key 'mass' in a quarter_car model", 8, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        trike_model *m;
        trike_diag d;
        int rc = trike_model_read_string(cases[i].text, strlen(cases[i].text), "qc.yaml", NULL, 0, &m, &d);
        if (rc != TRIKE_EMODEL || !strstr(d.message, cases[i].needle) || d.line != cases[i].line ||
            d.column != cases[i].col)
            fail_msg("case %zu: %d at %d:%d: %s", i, rc, d.line, d.column, d.message);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_car),
        cmocka_unit_test(test_quarter_car_responses),
        cmocka_unit_test(test_quarter_car_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
