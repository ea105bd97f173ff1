/* Stability boundaries and design tolerances (trike/design.h) against independent results:
 * closed forms of a two-oscillator model (tests/data/two-oscillators.yaml), bisection on
 * numpy/LAPACK eigenvalues for the benchmark bicycle (tests/data/bicycle-boundary.json,
 * generate/bicycle_boundary.py), and tune's ends checked by plain sweeps just inside and just
 * outside them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

static trike_model *load(const char *path)
{
    trike_model *m;
    trike_diag d;
    if (trike_model_read_file(path, NULL, 0, &m, &d) != TRIKE_OK)
        fail_msg("%s: %s", path, d.message);
    return m;
}

static void relclose(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol * fmax(fabs(want), 1.0)))
        fail_msg("%s: %.17g, expected %.17g (tolerance %g)", what, got, want, tol);
}

/* q1'' + (u^2 - 6u + P) q1' + 4 q1: critical speeds u = 3 -+ sqrt(9 - P), a fold at (9, 3);
   q2: u = 10 for every P; the two cross at P = -40 */
static void test_two_oscillators(void **state)
{
    (void)state;
    trike_model *m = load(TRIKE_TEST_DATA "/two-oscillators.yaml");
    trike_design_param p = {"C.0.1.1", -45.0, 10.0, 1};
    trike_boundary_opts o = {0.5, 12.0, 0, 0, 0, 0, 1};
    trike_boundary b;
    trike_diag d;
    assert_int_equal(trike_boundary_run(m, &p, 1, &o, &b, &d), TRIKE_OK);
    assert_int_equal(b.ncurves, 2);
    int seen[2] = {0, 0};
    for (int c = 0; c < b.ncurves; c++) {
        const trike_boundary_curve *cv = &b.curve[c];
        const int q2 = !strcmp(cv->mode, "q2");
        assert_true(q2 || !strcmp(cv->mode, "q1"));
        seen[q2] = 1;
        assert_true(cv->oscillatory);
        assert_true(cv->npts > 20);
        for (int i = 0; i < cv->npts; i++) {
            const double P = cv->pt[i][0], u = cv->pt[i][1];
            assert_true(P >= -45.0 && P <= 10.0 && u >= 0.5 && u <= 12.0);
            if (q2) {
                relclose(u, 10.0, 1e-10, "q2's critical speed");
            } else {
                assert_true(P <= 9.0 + 1e-9);
                const double r = sqrt(fmax(9.0 - P, 0.0)), want = fabs(u - (3 - r)) < fabs(u - (3 + r)) ? 3 - r : 3 + r;
                /* near the fold u is a square root of P: compare P there, which is smooth in u */
                if (r > 1e-3)
                    relclose(u, want, 1e-10, "q1's critical speed");
                else
                    relclose(P, 9.0 - (u - 3) * (u - 3), 1e-10, "q1 near its fold");
            }
        }
        assert_int_equal(cv->end[0], TRIKE_BEND_EDGE);
        assert_int_equal(cv->end[1], TRIKE_BEND_EDGE);
    }
    assert_true(seen[0] && seen[1]);
    assert_int_equal(b.nfolds, 1);
    assert_int_equal(b.fold[0].kind, TRIKE_FOLD);
    relclose(b.fold[0].p, 9.0, 1e-10, "the fold's P");
    relclose(b.fold[0].u, 3.0, 1e-7, "the fold's u"); /* u is a square root of P's error there */
    assert_int_equal(b.ncross, 1);
    relclose(b.cross[0].p, -40.0, 1e-10, "the crossing's P");
    relclose(b.cross[0].u, 10.0, 1e-10, "the crossing's u");
    assert_true(b.neig > 0);
    trike_boundary_free(&b);
    trike_model_free(m);
}

/* the bicycle with K2[1][2] varied: the weave and capsize speeds at the seed grid's values of
   p agree with bisection on numpy's eigenvalues; where they meet is found */
static void test_bicycle_boundary(void **state)
{
    (void)state;
    struct fy_document *ref = ts_load("bicycle-boundary.json");
    struct fy_node *root = fy_document_root(ref);
    trike_model *m = load(TRIKE_TEST_DATA "/bicycle-benchmark.yaml");
    trike_design_param p = {"K.2.1.2", 55.0, 110.0, 1};
    trike_boundary_opts o = {0.5, 12.0, 0, 11, 0, 0, 1};
    trike_boundary b;
    trike_diag d;
    assert_int_equal(trike_boundary_run(m, &p, 1, &o, &b, &d), TRIKE_OK);
    struct fy_node *pts = ts_at(root, "/points");
    int checked = 0;
    for (int j = 0; j < ts_count(pts); j++) {
        char path[64];
        snprintf(path, sizeof path, "/points/%d/p", j);
        const double pj = ts_num(ts_at(root, path));
        for (int kind = 0; kind < 2; kind++) {
            snprintf(path, sizeof path, "/points/%d/%s", j, kind ? "capsize" : "weave");
            struct fy_node *us = ts_at(root, path);
            for (int r = 0; r < ts_count(us); r++) {
                snprintf(path, sizeof path, "/points/%d/%s/%d", j, kind ? "capsize" : "weave", r);
                const double want = ts_num(ts_at(root, path));
                /* the point of a curve of this kind at exactly p_j */
                double best = INFINITY;
                for (int c = 0; c < b.ncurves; c++)
                    for (int i = 0; b.curve[c].oscillatory == !kind && i < b.curve[c].npts; i++)
                        if (b.curve[c].pt[i][0] == pj && fabs(b.curve[c].pt[i][1] - want) < fabs(best - want))
                            best = b.curve[c].pt[i][1];
                relclose(best, want, 1e-10, kind ? "capsize speed" : "weave speed");
                checked++;
            }
        }
    }
    assert_true(checked >= 10);
    /* the weave and capsize speeds meet: the stable window closes (a Bogdanov-Takens point) */
    int meetings = 0;
    for (int f = 0; f < b.nfolds; f++)
        if (b.fold[f].kind == TRIKE_FOLD_MEETING) {
            relclose(b.fold[f].p, ts_num(ts_at(root, "/bogdanov_takens/0")), 1e-8, "the meeting's p");
            relclose(b.fold[f].u, ts_num(ts_at(root, "/bogdanov_takens/1")), 1e-8, "the meeting's u");
            meetings++;
        }
    assert_int_equal(meetings, 1);
    trike_boundary_free(&b);
    trike_model_free(m);
    fy_document_destroy(ref);
}

/* two parameters: q1'' + (u^2 + Q u + P) q1' + 4 q1 is stable over u in [0.5, 8] (q2 is, below
   10 m/s) where min over the window of the damping is >= 0: P >= Q^2 / 4 while the vertex -Q/2
   is inside the window, P >= -64 - 8 Q beyond it (Q < -16): a parabola and a line meeting at a
   corner (Q, P) = (-16, 64) */
static void test_two_parameters(void **state)
{
    (void)state;
    trike_model *m = load(TRIKE_TEST_DATA "/two-oscillators.yaml");
    trike_design_param p[2] = {{"C.0.1.1", 0.0, 100.0, 1}, {"C.1.1.1", -20.0, -2.0, 1}};
    trike_boundary_opts o = {0.5, 8.0, 0, 7, 0, 0, 1};
    trike_boundary b;
    trike_diag d;
    assert_int_equal(trike_boundary_run(m, p, 2, &o, &b, &d), TRIKE_OK);
    assert_int_equal(b.ncurves, 1);
    const trike_boundary_curve *cv = &b.curve[0];
    assert_true(cv->npts > 10);
    int corner_side[2] = {0, 0};
    for (int i = 0; i < cv->npts; i++) {
        const double P = cv->pt[i][0], Q = cv->pt[i][1];
        const double want = Q >= -16.0 ? Q * Q / 4.0 : -64.0 - 8.0 * Q;
        relclose(P, want, 1e-9, "the boundary's P");
        corner_side[Q < -16.0] = 1;
    }
    assert_true(corner_side[0] && corner_side[1]);
    trike_boundary_free(&b);
    /* a boundary at constant p1 (found by review: seeds were looked for along p1 = const only,
       and a Newton step cut short where a real pair turns complex passed for a root at P = 5):
       with M.2.2 as the other parameter the boundary is P = 9 whatever M.2.2, in either order */
    for (int order = 0; order < 2; order++) {
        trike_design_param q[2] = {{"C.0.1.1", 0.0, 100.0, 1}, {"M.2.2", 1.0, 2.0, 1}};
        if (order) {
            const trike_design_param t = q[0];
            q[0] = q[1];
            q[1] = t;
        }
        assert_int_equal(trike_boundary_run(m, q, 2, &o, &b, &d), TRIKE_OK);
        assert_int_equal(b.ncurves, 1);
        for (int i = 0; i < b.curve[0].npts; i++)
            relclose(b.curve[0].pt[i][order ? 1 : 0], 9.0, 1e-9, "the boundary P = 9");
        trike_boundary_free(&b);
    }
    trike_model_free(m);
}

/* closed forms for tune: with q1's damping u^2 - 6u + P, stable over [0.5, 8] needs P >= 9 (the
   band of instability opens at the fold u = 3, inside the window); zeta(q1) >= Z needs
   c1 >= 4 Z: P >= 9 + 4 Z, limited at u = 3 */
static void test_tune_closed_form(void **state)
{
    (void)state;
    trike_model *m0 = load(TRIKE_TEST_DATA "/two-oscillators.yaml"), *m;
    trike_diag d;
    assert_int_equal(trike_model_with_param(m0, "C.0.1.1", 12.0, &m, &d), TRIKE_OK);
    trike_design_param p = {"C.0.1.1", 0, 0, 0};
    trike_tune_opts o = {0.5, 8.0, 0, 0, 0, -1};
    trike_tune t;
    const char *specs[3] = {"stable", "zeta(q1)>=0.05", "zeta>=0.01"};
    const double want[3] = {9.0, 9.2, 9.04};
    for (int s = 0; s < 3; s++) {
        trike_require req;
        char msg[200];
        assert_int_equal(trike_require_parse(specs[s], &req, msg, sizeof msg), TRIKE_OK);
        o.minimize = 0;
        assert_int_equal(trike_tune_run(m, &req, &p, 1, &o, &t, &d), TRIKE_OK);
        assert_true(t.nominal_margin < 0);
        const trike_tune_side *lo = &t.interval[0].side[0];
        assert_int_equal(lo->limit, TRIKE_TUNE_SPEC);
        relclose(lo->value, want[s], 1e-10, specs[s]);
        relclose(lo->speed, 3.0, 1e-10, "the limiting speed");
        assert_string_equal(lo->mode, "q1");
        assert_true(t.has_extreme && t.extreme.value == lo->value);
        /* above: nothing limits P within 1e4 of its value */
        assert_int_equal(t.interval[0].side[1].limit, TRIKE_TUNE_NONE);
        assert_true(isnan(t.interval[0].side[1].value));
    }
    /* the extreme's sensitivity to another parameter, closed form: with q1's damping
       u^2 + Q u + P the least P is Q^2/4 + 4Z (stable, zeta(q1) >= Z while |c| < 4), so
       d(least P)/dQ = Q/2 = -3 at Q = -6, for a named mode too (a review found it taken from q2) */
    trike_design_param pq[2] = {{"C.0.1.1", 0, 0, 0}, {"C.1.1.1", 0, 0, 0}};
    const char *sspecs[2] = {"stable", "zeta(q1)>=0.5"};
    const double sw[2] = {9.0, 11.0};
    for (int q = 0; q < 2; q++) {
        trike_require req;
        char msg[200];
        assert_int_equal(trike_require_parse(sspecs[q], &req, msg, sizeof msg), TRIKE_OK);
        o.minimize = 0;
        assert_int_equal(trike_tune_run(m, &req, pq, 2, &o, &t, &d), TRIKE_OK);
        relclose(t.extreme.value, sw[q], 1e-10, sspecs[q]);
        relclose(t.extreme_sens[1], -3.0, 1e-6, "d(extreme)/dQ");
    }
    trike_model_free(m);
    trike_model_free(m0);
}

/* the least zeta of the wobble branch over a fine grid of speeds, by a plain sweep */
static double wobble_zeta(const trike_model *base, const char *key, double v, double u0, double u1)
{
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_with_param(base, key, v, &m, &d), TRIKE_OK);
    enum { N = 1201 };
    static double us[N];
    for (int i = 0; i < N; i++)
        us[i] = i == N - 1 ? u1 : u0 + (u1 - u0) * i / (N - 1);
    trike_sweep sw;
    trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
    assert_int_equal(trike_sweep_run(m, us, N, &so, &sw, &d), TRIKE_OK);
    double zmin = INFINITY;
    for (int b = 0; b < sw.n; b++)
        for (int k = 0; !strcmp(sw.label[b], "wobble") && k < sw.npts; k++) {
            const double complex l = sw.eig[(size_t)k * sw.n + b];
            zmin = fmin(zmin, -creal(l) / cabs(l));
        }
    trike_sweep_free(&sw);
    trike_model_free(m);
    return zmin;
}

/* tune on the default vehicle: the least steering damping that keeps the wobble's zeta >= 0.1
   over 4..16 m/s, checked by plain sweeps just inside and just outside it; and the trail's
   interval for stability, checked the same way (any mode's Re lambda) */
static void test_tune_default(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    trike_require req;
    char msg[200];
    assert_int_equal(trike_require_parse("zeta(wobble)>=0.1", &req, msg, sizeof msg), TRIKE_OK);
    trike_design_param p[2] = {{"steering.damping", 0, 0, 0}, {"steering.trail", 0.03, 0.12, 1}};
    trike_tune_opts o = {4.0, 16.0, 0, 0, 0, -1};
    trike_tune t;
    assert_int_equal(trike_tune_run(m, &req, p, 2, &o, &t, &d), TRIKE_OK);
    const trike_tune_side *lo = &t.interval[0].side[0];
    assert_int_equal(lo->limit, TRIKE_TUNE_SPEC);
    assert_string_equal(lo->mode, "wobble");
    const double v = lo->value;
    assert_true(v > 0.0 && v < 3.0);
    if (!(wobble_zeta(m, "steering.damping", v * (1 + 1e-7), 4.0, 16.0) >= 0.1))
        fail_msg("just above the least damping %.17g the wobble's zeta falls below 0.1", v);
    if (!(wobble_zeta(m, "steering.damping", v * (1 - 1e-7), 4.0, 16.0) < 0.1))
        fail_msg("just below the least damping %.17g the wobble's zeta stays >= 0.1", v);
    assert_true(t.has_extreme && t.extreme_param == 0 && isfinite(t.extreme_sens[1]));
    /* the trail's range holds throughout: neither side is limited */
    assert_int_equal(t.interval[1].side[0].limit, TRIKE_TUNE_NONE);
    assert_int_equal(t.interval[1].side[1].limit, TRIKE_TUNE_NONE);
    /* a requirement the nominal model fails: no intervals, the margin positive */
    assert_int_equal(trike_require_parse("zeta(wobble)>=0.5", &req, msg, sizeof msg), TRIKE_OK);
    assert_int_equal(trike_tune_run(m, &req, p, 1, &o, &t, &d), TRIKE_OK);
    assert_true(t.nominal_margin > 0);
    /* refusals */
    assert_int_equal(trike_require_parse("zeta>=1.5", &req, msg, sizeof msg), TRIKE_EINVAL);
    assert_int_equal(trike_require_parse("damped", &req, msg, sizeof msg), TRIKE_EINVAL);
    assert_int_equal(trike_require_parse("zeta(wobble)>=0.1x", &req, msg, sizeof msg), TRIKE_EINVAL);
    assert_int_equal(trike_require_parse("zeta(nothing)>=0.1", &req, msg, sizeof msg), TRIKE_OK);
    assert_int_equal(trike_tune_run(m, &req, p, 1, &o, &t, &d), TRIKE_EINVAL);
    assert_non_null(strstr(d.message, "nothing"));
    trike_model_free(m);
}


/* at the edge of a model's domain (a steering damping of 0: -h is refused) the parameter
   derivative is one-sided; A is linear in the damping, so it equals the central difference at
   another value to rounding */
static void test_derivative_at_domain_edge(void **state)
{
    (void)state;
    trike_model *m, *m0, *m1;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    assert_int_equal(trike_model_with_param(m, "steering.damping", 0.0, &m0, &d), TRIKE_OK);
    assert_int_equal(trike_model_with_param(m, "steering.damping", 2.0, &m1, &d), TRIKE_OK);
    trike_param_deriv *p0, *p1;
    assert_int_equal(trike_param_deriv_alloc(m0, "steering.damping", &p0, &d), TRIKE_OK);
    assert_int_equal(trike_param_deriv_alloc(m1, "steering.damping", &p1, &d), TRIKE_OK);
    const trike_mat *a0, *a1;
    assert_int_equal(trike_param_deriv_at(p0, 7.0, &a0, &d), TRIKE_OK);
    assert_int_equal(trike_param_deriv_at(p1, 7.0, &a1, &d), TRIKE_OK);
    double big = 0.0, diff = 0.0;
    for (int j = 0; j < a0->cols; j++)
        for (int i = 0; i < a0->rows; i++) {
            big = fmax(big, fabs(TRIKE_MAT_AT(*a1, i, j)));
            diff = fmax(diff, fabs(TRIKE_MAT_AT(*a0, i, j) - TRIKE_MAT_AT(*a1, i, j)));
        }
    assert_true(big > 0.0);
    if (!(diff <= 1e-9 * big))
        fail_msg("one-sided dA/dp differs from the central one by %g of %g", diff, big);
    trike_param_deriv_free(p0);
    trike_param_deriv_free(p1);
    trike_model_free(m1);
    trike_model_free(m0);
    trike_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_oscillators),
        cmocka_unit_test(test_bicycle_boundary),
        cmocka_unit_test(test_two_parameters),
        cmocka_unit_test(test_tune_closed_form),
        cmocka_unit_test(test_tune_default),
        cmocka_unit_test(test_derivative_at_domain_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
