/* Eigenvalue sensitivities d lambda / dp (theory.md 3.6) against differences of the
 * eigenvalues themselves: each mode followed (nearest eigenvalue) to models read with the
 * parameter at p +- h' and p +- h'/2, h' = 1e-3 |p|, with one
 * Richardson step. The library differentiates A and uses the eigenvectors; the test never
 * sees either. Bicycle benchmark (matrix entries as parameters), the default vehicle and the
 * tadpole, several keys and speeds (away from the roll transition of the default vehicle at
 * 8.35 m/s, where the eigenvalue's high derivatives make difference quotients converge slowly:
 * there the test's h must shrink to 6e-5 to agree), to 1e-6 relative. */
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
#include "support.h"
#include "trike/trike.h"

enum { MAXN = 40 };

static int eigs(const char *path, const trike_override *ov, size_t nov, double u, double complex *lam)
{
    trike_model *m;
    trike_diag d;
    if (trike_model_read_file(path, ov, nov, &m, &d) != TRIKE_OK)
        fail_msg("%s", d.message);
    trike_eval *ev;
    const trike_ss *sys;
    trike_modal_ws *ws;
    trike_modes md;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&ws, sys->n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&md, sys->n, sys->n), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, TRIKE_MODAL_VALUES_ONLY, &md, ws), TRIKE_OK);
    int n = md.count;
    assert_true(n <= MAXN);
    for (int k = 0; k < n; k++)
        lam[k] = md.mode[k].eigenvalue;
    trike_modes_free(&md);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
    return n;
}

static void check(const char *path, const char *key, double u)
{
    trike_param_deriv *pd;
    trike_diag d;
    trike_model *m;
    assert_int_equal(trike_model_read_file(path, NULL, 0, &m, &d), TRIKE_OK);
    if (trike_param_deriv_alloc(m, key, &pd, &d) != TRIKE_OK)
        fail_msg("%s: %s", key, d.message);
    const double p = trike_param_deriv_value(pd);
    trike_eval *ev;
    const trike_ss *sys;
    trike_modal_ws *ws;
    trike_modes md;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
    const int n = sys->n;
    assert_true(n <= MAXN);
    assert_int_equal(trike_modal_ws_alloc(&ws, n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&md, n, n), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, TRIKE_MODAL_FULL, &md, ws), TRIKE_OK);
    const trike_mat *dA;
    assert_int_equal(trike_param_deriv_at(pd, u, &dA, NULL), TRIKE_OK);
    double complex s[MAXN];
    assert_int_equal(trike_eig_sensitivity(&md, ws, &dA, 1, s), TRIKE_OK);
    /* the independent derivative of each eigenvalue */
    const double h = p != 0.0 ? 1e-3 * fabs(p) : 1e-3, at[4] = {1.0, -1.0, 0.5, -0.5};
    double complex l[4][MAXN];
    int nl[4];
    for (int k = 0; k < 4; k++) {
        char val[40];
        snprintf(val, sizeof val, "%.17g", p + at[k] * h);
        trike_override ov = {key, val};
        nl[k] = eigs(path, &ov, 1, u, l[k]);
    }
    for (int i = 0; i < md.count; i++) {
        const double complex z = md.mode[i].eigenvalue;
        double complex d1 = (ts_nearest(l[0], nl[0], z) - ts_nearest(l[1], nl[1], z)) / (2 * h);
        double complex d2 = (ts_nearest(l[2], nl[2], z) - ts_nearest(l[3], nl[3], z)) / h;
        double complex ref = (4.0 * d2 - d1) / 3.0;
        double floor = 1e-3 * cabs(z) / fmax(fabs(p), 1e-3);
        if (!(cabs(s[i] - ref) <= 1e-6 * fmax(cabs(ref), floor)))
            fail_msg("%s at %g m/s, mode %.6g%+.6gi: %.10g%+.10gi, differences %.10g%+.10gi", key, u, creal(z),
                     cimag(z), creal(s[i]), cimag(s[i]), creal(ref), cimag(ref));
    }
    trike_modes_free(&md);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
    trike_param_deriv_free(pd);
}

/* A mode the parameter does not touch has sensitivity 0, not rounding (issue 25: the bounce
 * against the trail printed -2.06e-29 + 2.10e-29i): A = Q blockdiag(A1, A2) Q^T with dA =
 * Q blockdiag(D1, 0) Q^T, Q orthogonal and dense, so every entry of the vectors is rounded;
 * A2's eigenvalues get exactly 0, A1's the closed form of a 2 x 2 block. */
static void test_untouched_mode(void **state)
{
    (void)state;
    enum { N = 6 };
    double Q[N * N];
    ts_orthogonal(N, 7, Q);
    /* A1 = [[-1, 2], [-2, -1]] (-1 +- 2i), D1 = [[1, 0], [0, 1]] (each eigenvalue moves by 1);
       A2: -3 +- 5i and -7, -11 */
    const double B[N][N] = {{-1, 2, 0, 0, 0, 0}, {-2, -1, 0, 0, 0, 0}, {0, 0, -3, 5, 0, 0},
                            {0, 0, -5, -3, 0, 0}, {0, 0, 0, 0, -7, 0}, {0, 0, 0, 0, 0, -11}};
    const double Db[N][N] = {{1, 0}, {0, 1}};
    trike_mat A, dA;
    assert_int_equal(trike_mat_alloc(&A, N, N), TRIKE_OK);
    assert_int_equal(trike_mat_alloc(&dA, N, N), TRIKE_OK);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double a = 0.0, d = 0.0;
            for (int k = 0; k < N; k++)
                for (int l = 0; l < N; l++) {
                    a += Q[i + k * N] * B[k][l] * Q[j + l * N];
                    d += Q[i + k * N] * Db[k][l] * Q[j + l * N];
                }
            TRIKE_MAT_AT(A, i, j) = a;
            TRIKE_MAT_AT(dA, i, j) = d;
        }
    trike_modal_ws *ws;
    trike_modes md;
    assert_int_equal(trike_modal_ws_alloc(&ws, N), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&md, N, N), TRIKE_OK);
    assert_int_equal(trike_modal(&A, TRIKE_MODAL_FULL, &md, ws), TRIKE_OK);
    double complex s[N];
    const trike_mat *dd = &dA;
    assert_int_equal(trike_eig_sensitivity(&md, ws, &dd, 1, s), TRIKE_OK);
    int touched = 0;
    for (int i = 0; i < md.count; i++) {
        const double complex z = md.mode[i].eigenvalue;
        if (fabs(creal(z) + 1.0) < 1e-6) { /* -1 + 2i: d lambda = 1 */
            touched++;
            if (!(cabs(s[i] - 1.0) <= 64 * DBL_EPSILON))
                fail_msg("-1+2i: %.17g%+.17gi, expected 1", creal(s[i]), cimag(s[i]));
        } else if (s[i] != 0.0) {
            fail_msg("mode %g%+gi: %.3g%+.3gi where the parameter does not reach it", creal(z), cimag(z), creal(s[i]),
                     cimag(s[i]));
        }
    }
    assert_int_equal(touched, 1);
    trike_modes_free(&md);
    trike_modal_ws_free(ws);
    trike_mat_free(&A);
    trike_mat_free(&dA);
}

static void test_bicycle(void **state)
{
    (void)state;
    check(TRIKE_EXAMPLES "/bicycle-benchmark.yaml", "M.1.1", 5.0);
    check(TRIKE_EXAMPLES "/bicycle-benchmark.yaml", "C.1.1.2", 3.0);
    check(TRIKE_EXAMPLES "/bicycle-benchmark.yaml", "K.2.2.2", 6.5);
}

static void test_default_vehicle(void **state)
{
    (void)state;
    static const char *const keys[] = {"steering.trail", "steering.damping", "roll_arm",
                                       "wheels.front.cornering_stiffness", "steering.relaxation_length"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        check(TRIKE_EXAMPLES "/auto-rickshaw.yaml", keys[k], 6.0);
        check(TRIKE_EXAMPLES "/auto-rickshaw.yaml", keys[k], 15.0);
    }
}

static void test_tadpole(void **state)
{
    (void)state;
    check(TRIKE_EXAMPLES "/tadpole.yaml", "camber_control.gain_lateral_acc", 12.0);
    check(TRIKE_EXAMPLES "/tadpole.yaml", "wheels.rear.cornering_stiffness", 8.0);
}

/* the critical speed of a branch of the given kind on [a, b], model read with an override */
static double crit_speed(const char *path, const trike_override *ov, size_t nov, trike_critical_kind kind,
                         double a, double b, double complex *lam)
{
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(path, ov, nov, &m, &d), TRIKE_OK);
    enum { NS = 60 };
    double u[NS];
    for (int k = 0; k < NS; k++)
        u[k] = a + (b - a) * k / (NS - 1);
    trike_sweep sw;
    trike_sweep_opts o = {1, 30, 1e-14, 0, NULL, NULL};
    assert_int_equal(trike_sweep_run(m, u, NS, &o, &sw, NULL), TRIKE_OK);
    double us = NAN;
    for (int i = 0; i < sw.ncrit; i++)
        if (sw.crit[i].kind == kind) {
            us = sw.crit[i].speed;
            if (lam)
                *lam = sw.crit[i].eigenvalue;
        }
    trike_sweep_free(&sw);
    trike_model_free(m);
    assert_true(isfinite(us));
    return us;
}

/* d(critical speed)/dp by the implicit function theorem against differences of refined
   critical speeds at p +- h, p +- h/2 (Richardson): the bicycle's weave speed (stabilising)
   and capsize speed (destabilising) for a stiffness and a mass entry; the capsize speed, where
   det(g K0 + v^2 K2) = 0, does not depend on M at all */
static void test_critical_speed(void **state)
{
    (void)state;
    const char *path = TRIKE_EXAMPLES "/bicycle-benchmark.yaml";
    static const char *const keys[] = {"K.2.2.2", "M.1.1", "C.1.1.2"};
    static const trike_critical_kind kinds[] = {TRIKE_CRIT_STABILISING, TRIKE_CRIT_DESTABILISING};
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(path, NULL, 0, &m, &d), TRIKE_OK);
    for (size_t k = 0; k < 3; k++) {
        trike_param_deriv *pd;
        assert_int_equal(trike_param_deriv_alloc(m, keys[k], &pd, &d), TRIKE_OK);
        const double p = trike_param_deriv_value(pd), h = 2e-3 * fabs(p), at[4] = {1, -1, 0.5, -0.5};
        for (int q = 0; q < 2; q++) {
            double complex lam = 0.0;
            const double u0 = crit_speed(path, NULL, 0, kinds[q], 3.0, 8.0, &lam);
            double dudp;
            assert_int_equal(trike_param_deriv_critical(pd, m, u0, lam, &dudp, &d), TRIKE_OK);
            double us[4];
            for (int e = 0; e < 4; e++) {
                char val[40];
                snprintf(val, sizeof val, "%.17g", p + at[e] * h);
                trike_override ov = {keys[k], val};
                us[e] = crit_speed(path, &ov, 1, kinds[q], 3.0, 8.0, NULL);
            }
            const double d1 = (us[0] - us[1]) / (2 * h), d2 = (us[2] - us[3]) / h, ref = (4 * d2 - d1) / 3;
            const double floor = 1e-4 * u0 / fabs(p);
            if (!(fabs(dudp - ref) <= 1e-6 * fmax(fabs(ref), floor)))
                fail_msg("%s, %s: du/dp %.12g, differences %.12g", keys[k], trike_critical_kind_name(kinds[q]), dudp, ref);
            if (k == 1 && q == 1)
                assert_true(fabs(dudp) <= 1e-10 * u0 / fabs(p));
        }
        trike_param_deriv_free(pd);
    }
    trike_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_untouched_mode),
        cmocka_unit_test(test_bicycle),
        cmocka_unit_test(test_default_vehicle),
        cmocka_unit_test(test_tadpole),
        cmocka_unit_test(test_critical_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
