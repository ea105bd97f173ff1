/* The Whipple benchmark bicycle (Meijaard, Papadopoulos, Ruina & Schwab, Proc. R. Soc. A 463,
 * 2007): every eigenvalue of Table 2 at 0..10 m/s, through the model file and through the C
 * API. Tolerance: 1e-12 relative (1e-12 absolute for |lambda| < 1), as the issue asks; the
 * eigenvalue condition numbers here are below 10, so 1e-12 is ~ 450 eps x cond. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include "support.h"

#define TOL 1e-12

static struct fy_document *ref_doc;

static int setup(void **state)
{
    (void)state;
    ref_doc = ts_load("meijaard-2007.json");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    fy_document_destroy(ref_doc);
    return 0;
}

static void reference(int speed, double complex ref[4])
{
    char path[64];
    snprintf(path, sizeof path, "/eigenvalues_by_speed/%d", speed);
    struct fy_node *n = ts_at(fy_document_root(ref_doc), path);
    assert_non_null(n);
    assert_int_equal(ts_count(n), 4);
    for (int i = 0; i < 4; i++)
        ref[i] = ts_complex(fy_node_sequence_get_by_index(n, i));
}

static void check_speed(const trike_mat *A, trike_modal_ws *ws, trike_modes *modes, int speed)
{
    assert_int_equal(trike_modal(A, TRIKE_MODAL_FULL, modes, ws), TRIKE_OK);
    double complex ref[4];
    reference(speed, ref);
    double err = ts_match_max_relerr(modes->eigenvalues, ref, 4, 1.0);
    if (!(err <= TOL))
        fail_msg("u = %d m/s: eigenvalue error %.3g > %.0e", speed, err, TOL);
    for (int k = 0; k < modes->count; k++)
        assert_true(modes->mode[k].cond < 10.0);
}

static void test_model_file(void **state)
{
    (void)state;
    trike_model *model;
    trike_diag d;
    int rc = trike_model_read_file(TRIKE_TEST_DATA "/bicycle-benchmark.yaml", NULL, 0, &model, &d);
    if (rc != TRIKE_OK)
        fail_msg("%s:%d:%d: %s", d.file, d.line, d.column, d.message);
    assert_int_equal(trike_model_nstates(model), 4);
    assert_int_equal(trike_model_ncoords(model), 2);
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
    assert_int_equal(trike_eval_alloc(model, &ev), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&ws, 4), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&modes, 4, 2), TRIKE_OK);
    for (int u = 0; u <= 10; u++) {
        const trike_ss *sys;
        assert_int_equal(trike_eval_at(ev, (double)u, &sys, NULL), TRIKE_OK);
        check_speed(&sys->A, ws, &modes, u);
    }
    /* weave (4.29 m/s) and capsize (6.02 m/s) speeds: a pair and a real eigenvalue cross 0 */
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 4.0, &sys, NULL), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, 0, &modes, ws), TRIKE_OK);
    int unstable = 0;
    for (int k = 0; k < modes.count; k++)
        unstable += modes.mode[k].zeta < 0;
    assert_int_equal(unstable, 1); /* weave */
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(model);
}

/* the same through trike_sos / trike_sos_to_ss with the matrices typed in (section 5 of the
 * paper: M, C1, K0, K2; g = 9.81 m/s^2) */
static void test_c_api(void **state)
{
    (void)state;
    static const double M[2][2] = {{80.81722, 2.31941332208709}, {2.31941332208709, 0.29784188199686}};
    static const double C1[2][2] = {{0.0, 33.86641391492494}, {-0.85035641456978, 1.68540397397560}};
    static const double K0[2][2] = {{-80.95, -2.59951685249872}, {-2.59951685249872, -0.80329488458618}};
    static const double K2[2][2] = {{0.0, 76.59734589573222}, {0.0, 2.65431523794604}};
    const double g = 9.81;
    trike_sos sos;
    trike_ss ss;
    trike_sos_ws *sws;
    trike_modal_ws *ws;
    trike_modes modes;
    assert_int_equal(trike_sos_alloc(&sos, 2, 2), TRIKE_OK);
    assert_int_equal(trike_sos_ws_alloc(&sws, 2, 2), TRIKE_OK);
    assert_int_equal(trike_sos_ss_alloc(&sos, &ss), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&ws, 4), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&modes, 4, 2), TRIKE_OK);
    assert_string_equal(ss.states.name[2], "d_q1");
    for (int u = 0; u <= 10; u++) {
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                TRIKE_MAT_AT(sos.M, i, j) = M[i][j];
                TRIKE_MAT_AT(sos.C, i, j) = u * C1[i][j];
                TRIKE_MAT_AT(sos.K, i, j) = g * K0[i][j] + (double)(u * u) * K2[i][j];
            }
        double rcond;
        assert_int_equal(trike_sos_to_ss(&sos, &ss, sws, &rcond), TRIKE_OK);
        assert_true(rcond > 0.01);
        check_speed(&ss.A, ws, &modes, u);
    }
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_ss_free(&ss);
    trike_sos_ws_free(sws);
    trike_sos_free(&sos);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_file),
        cmocka_unit_test(test_c_api),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
