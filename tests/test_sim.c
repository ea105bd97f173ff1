/* Matrix exponential against closed forms, zero-order-hold exactness, and the step responses
 * of the 43 Octave systems (statespace-octave.json) to 1e-9 of each channel's peak. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "support.h"
#include "trike/tf.h"

#define EPS DBL_EPSILON

static double rel_err(const trike_mat *E, const double *ex, int n)
{
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double d = TRIKE_MAT_AT(*E, i, j) - ex[i * n + j];
            num += d * d;
            den += ex[i * n + j] * ex[i * n + j];
        }
    return sqrt(num / den);
}

static void expm_case(int n, const double *a, const double *ex, double tol, const char *what)
{
    trike_mat A, E;
    trike_expm_ws *ws;
    assert_int_equal(trike_mat_alloc(&A, n, n), TRIKE_OK);
    assert_int_equal(trike_mat_alloc(&E, n, n), TRIKE_OK);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            TRIKE_MAT_AT(A, i, j) = a[i * n + j];
    assert_int_equal(trike_expm_ws_alloc(&ws, n), TRIKE_OK);
    assert_int_equal(trike_expm(&A, &E, ws), TRIKE_OK);
    double e = rel_err(&E, ex, n);
    if (!(e <= tol))
        fail_msg("%s: relative error %.3g > %.3g", what, e, tol);
    trike_expm_ws_free(ws);
    trike_mat_free(&A);
    trike_mat_free(&E);
}

/* all to 1e-13 relative, normwise, as the issue asks; each case's conditioning is small */
static void test_expm_closed_forms(void **state)
{
    (void)state;
    const double scales[] = {1e-3, 0.7, 3.0, 40.0};
    for (int k = 0; k < 4; k++) {
        /* rotation with decay: exp([[a, b], [-b, a]]) = e^a [[cos b, sin b], [-sin b, cos b]] */
        double a = -0.3 * scales[k], b = 2.0 * scales[k];
        double A[4] = {a, b, -b, a};
        double ex[4] = {exp(a) * cos(b), exp(a) * sin(b), -exp(a) * sin(b), exp(a) * cos(b)};
        expm_case(2, A, ex, 1e-13, "rotation/decay");
    }
    /* nilpotent: exp(N) = I + N + N^2 / 2 */
    double N[9] = {0, 2, -3, 0, 0, 5, 0, 0, 0};
    double exn[9] = {1, 2, -3 + 5, 0, 1, 5, 0, 0, 1};
    expm_case(3, N, exn, 1e-13, "nilpotent");
    /* diagonalisable with known eigenvectors: A = V diag(-1, -4) V^-1, V = [[1, 1], [0, 1]] */
    double A2[4] = {-1, -3, 0, -4};
    double e1 = exp(-1.0), e4 = exp(-4.0);
    double ex2[4] = {e1, e4 - e1, 0, e4};
    expm_case(2, A2, ex2, 1e-13, "diagonalisable");
    /* badly scaled and non-normal: [[a, c], [0, d]] with c = 1e6 */
    double a = -1.0, d = -20.0, c = 1e6;
    double A3[4] = {a, c, 0, d};
    double ex3[4] = {exp(a), c * (exp(a) - exp(d)) / (a - d), 0, exp(d)};
    expm_case(2, A3, ex3, 1e-13, "badly scaled");
}

/* Stiff: exp(h [[-v, 1], [0, -1]]) = [[e^-vh, (e^-h - e^-vh) / (v - 1)], [0, e^-h]] for v =
 * 1e6 .. 1e150 (40 .. 500 squarings, where the plain squarings lost up to every digit of
 * e^-h: issue 14), entrywise to 8 eps; a 3 x 3 one behind an exact similarity; and the ZOH
 * step response of the stiff system through trike_sim against its closed form. (Behind an
 * orthogonal similarity the slow eigenvalues of the rounded matrix move by eps ||A|| = 1e-4,
 * so no method can do better than that there: conditioning, not the algorithm.) */
static void test_expm_stiff(void **state)
{
    (void)state;
    const double vs[] = {1e6, 1e12, 1e20, 1e150}, h = 0.5;
    trike_mat A, E;
    trike_expm_ws *ws;
    assert_int_equal(trike_mat_alloc(&A, 2, 2), TRIKE_OK);
    assert_int_equal(trike_mat_alloc(&E, 2, 2), TRIKE_OK);
    assert_int_equal(trike_expm_ws_alloc(&ws, 2), TRIKE_OK);
    for (int k = 0; k < 4; k++) {
        const double v = vs[k];
        TRIKE_MAT_AT(A, 0, 0) = -v * h;
        TRIKE_MAT_AT(A, 0, 1) = h;
        TRIKE_MAT_AT(A, 1, 0) = 0.0;
        TRIKE_MAT_AT(A, 1, 1) = -h;
        assert_int_equal(trike_expm(&A, &E, ws), TRIKE_OK);
        const double ex[4] = {exp(-v * h), (exp(-h) - exp(-v * h)) / (v - 1.0), 0.0, exp(-h)};
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                const double got = TRIKE_MAT_AT(E, i, j), want = ex[2 * i + j];
                if (!(fabs(got - want) <= 8.0 * DBL_EPSILON * fabs(want)))
                    fail_msg("v = %g: exp entry (%d, %d) = %.17g, exact %.17g", v, i, j, got, want);
            }
    }
    trike_expm_ws_free(ws);
    trike_mat_free(&A);
    trike_mat_free(&E);
    /* hidden: P D T D^-1 P^T with T = h [[-1e12, 1, 0], [0, -1, 2], [0, 0, -3]], D = diag(4, 1/8,
       2) and P the cycle (3 1 2): exact in floating point, so its exponential is exactly P D
       exp(T) D^-1 P^T, and the matrix is full below the diagonal (the Schur path reorders it).
       exp(T): diagonal e^{t_ii}, the superdiagonal by the 2 x 2 formula, the corner by the
       divided difference t12 t23 f[t11, t22, t33] (Higham, Functions of Matrices, 4.16).
       Normwise to 1e-14: the large entry's decay e^-5e11 = 0 and the slow block's few ulps */
    const double T[9] = {-1e12 * h, h, 0, 0, -h, 2 * h, 0, 0, -3 * h}, d[3] = {4.0, 0.125, 2.0};
    const int perm[3] = {2, 0, 1};
    const double l1 = T[0], l2 = T[4], l3 = T[8];
    const double f12 = (exp(l1) - exp(l2)) / (l1 - l2), f23 = (exp(l2) - exp(l3)) / (l2 - l3);
    const double et[9] = {exp(l1), T[1] * f12, T[1] * T[5] * (f12 - f23) / (l1 - l3), 0, exp(l2), T[5] * f23, 0, 0,
                          exp(l3)};
    double a[9], ex[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            a[3 * perm[i] + perm[j]] = d[i] * T[3 * i + j] / d[j];
            ex[3 * perm[i] + perm[j]] = d[i] * et[3 * i + j] / d[j];
        }
    expm_case(3, a, ex, 1e-14, "stiff, permuted and scaled");
    /* trike_sim of x1' = -v x1 + x2 + w, x2' = -x2 + w from rest, w = 1: x2 = 1 - e^-t and
       x1 = (1 + x2 - ...)/v to first order: checked as v x1 - 1 - x2 -> 0 within 1/v */
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 2, 1, 2, 0), TRIKE_OK);
    const double v = 1e12;
    TRIKE_MAT_AT(sys.A, 0, 0) = -v;
    TRIKE_MAT_AT(sys.A, 0, 1) = 1.0;
    TRIKE_MAT_AT(sys.A, 1, 1) = -1.0;
    TRIKE_MAT_AT(sys.B, 0, 0) = TRIKE_MAT_AT(sys.B, 1, 0) = 1.0;
    TRIKE_MAT_AT(sys.C, 0, 0) = TRIKE_MAT_AT(sys.C, 1, 1) = 1.0;
    trike_sim_ws *sw;
    assert_int_equal(trike_sim_ws_alloc(&sw, 2, 1, 2), TRIKE_OK);
    assert_int_equal(trike_sim_discretize(&sys, h, sw), TRIKE_OK);
    assert_int_equal(trike_sim_start(sw, NULL), TRIKE_OK);
    double y[2 * 5];
    assert_int_equal(trike_sim_advance_step(sw, 0, 5, y), TRIKE_OK);
    for (int k = 0; k < 5; k++) {
        const double t = k * h, x2 = 1.0 - exp(-t);
        if (!(fabs(y[2 * k + 1] - x2) <= 8.0 * DBL_EPSILON))
            fail_msg("stiff step: x2(%g) = %.17g, exact %.17g", t, y[2 * k + 1], x2);
        if (k > 0 && !(fabs(v * y[2 * k] - (1.0 + x2)) <= 1e-9))
            fail_msg("stiff step: v x1(%g) = %.17g, 1 + x2 = %.17g", t, v * y[2 * k], 1.0 + x2);
    }
    trike_sim_ws_free(sw);
    trike_ss_free(&sys);
}

/* m q'' + c q' + k q = w with w = 1 on [0, T1), 3 on [T1, ...): the superposition of two
 * closed-form step responses, sampled exactly by the ZOH recursion */
static void test_zoh_exact(void **state)
{
    (void)state;
    const double m = 2.0, c = 1.2, k = 50.0, h = 0.01;
    const int nt = 400, k1 = 137;
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 2, 1, 1, 0), TRIKE_OK);
    TRIKE_MAT_AT(sys.A, 0, 1) = 1.0;
    TRIKE_MAT_AT(sys.A, 1, 0) = -k / m;
    TRIKE_MAT_AT(sys.A, 1, 1) = -c / m;
    TRIKE_MAT_AT(sys.B, 1, 0) = 1.0 / m;
    TRIKE_MAT_AT(sys.C, 0, 0) = 1.0;
    trike_sim_ws *ws;
    assert_int_equal(trike_sim_ws_alloc(&ws, 2, 1, 1), TRIKE_OK);
    assert_int_equal(trike_sim_discretize(&sys, h, ws), TRIKE_OK);
    double w[400], y[400];
    for (int i = 0; i < nt; i++)
        w[i] = i < k1 ? 1.0 : 3.0;
    assert_int_equal(trike_sim_run(ws, NULL, w, nt, y), TRIKE_OK);
    const double wn = sqrt(k / m), z = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - z * z);
#define STEP(t) ((t) <= 0 ? 0.0 : (1.0 / k) * (1.0 - exp(-z * wn * (t)) * (cos(wd * (t)) + z / sqrt(1 - z * z) * sin(wd * (t)))))
    double peak = 0.0;
    for (int i = 0; i < nt; i++)
        peak = fmax(peak, fabs(y[i]));
    for (int i = 0; i < nt; i++) {
        double t = i * h, ex = STEP(t) + 2.0 * STEP(t - k1 * h);
        if (!(fabs(y[i] - ex) <= 1e-12 * peak))
            fail_msg("t = %g: %.17g vs %.17g", t, y[i], ex);
    }
#undef STEP
    trike_sim_ws_free(ws);
    trike_ss_free(&sys);
}

static void test_octave_steps(void **state)
{
    (void)state;
    struct fy_document *doc = ts_load("statespace-octave.json");
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    double worst = 0.0;
    int checked = 0;
    for (int c = 0; c < ts_count(cases); c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        size_t len;
        const char *nm = fy_node_get_scalar(ts_at(cs, "/name"), &len);
        if (len == 6 && !memcmp(nm, "loop_3", 6))
            continue; /* its stored C is zero (tests/data/README.md) */
        trike_mat M[4];
        const char *key[4] = {"/A", "/B", "/C", "/D"};
        for (int i = 0; i < 4; i++)
            ts_matrix(ts_at(cs, key[i]), &M[i]);
        trike_ss sys;
        assert_int_equal(trike_ss_alloc(&sys, M[0].rows, M[1].cols, M[2].rows, 0), TRIKE_OK);
        trike_mat_copy(&M[0], &sys.A);
        trike_mat_copy(&M[1], &sys.B);
        trike_mat_copy(&M[2], &sys.C);
        trike_mat_copy(&M[3], &sys.D);
        struct fy_node *tn = ts_at(cs, "/t");
        int nt = ts_count(tn);
        double h = ts_num(fy_node_sequence_get_by_index(tn, 1)) - ts_num(fy_node_sequence_get_by_index(tn, 0));
        trike_sim_ws *ws;
        assert_int_equal(trike_sim_ws_alloc(&ws, sys.n, sys.m, sys.p), TRIKE_OK);
        assert_int_equal(trike_sim_discretize(&sys, h, ws), TRIKE_OK);
        double *y = malloc((size_t)nt * sys.p * sizeof *y);
        struct fy_node *chs = ts_at(cs, "/channels");
        for (int q = 0; q < ts_count(chs); q++) {
            struct fy_node *ch = fy_node_sequence_get_by_index(chs, q);
            int out = (int)ts_num(ts_at(ch, "/output")), in = (int)ts_num(ts_at(ch, "/input"));
            struct fy_node *st = ts_at(ch, "/step");
            if (!st)
                continue; /* the loop cases (integrators) have no step response in the file */
            assert_int_equal(ts_count(st), nt);
            assert_int_equal(trike_sim_step(ws, in, nt, y), TRIKE_OK);
            double peak = 0.0;
            for (int k = 0; k < nt; k++)
                peak = fmax(peak, fabs(ts_num(fy_node_sequence_get_by_index(st, k))));
            for (int k = 0; k < nt; k++) {
                double ref = ts_num(fy_node_sequence_get_by_index(st, k));
                double e = fabs(y[(size_t)k * sys.p + out] - ref) / peak;
                worst = fmax(worst, e);
                checked += k == 0;
                if (!(e <= 1e-9))
                    fail_msg("%.*s %d->%d at t = %g: %.17g vs Octave %.17g", (int)len, nm, in, out, k * h,
                             y[(size_t)k * sys.p + out], ref);
            }
        }
        free(y);
        trike_sim_ws_free(ws);
        trike_ss_free(&sys);
        for (int i = 0; i < 4; i++)
            trike_mat_free(&M[i]);
    }
    print_message("%d step responses: worst difference from Octave %.3g of the channel's peak\n", checked, worst);
    assert_true(checked >= 50);
    fy_document_destroy(doc);
}

/* the one strict two-column CSV reader of signals and road profiles: /dev/zero stops at its
   first byte, "+0,0.9" is data (not a header), extra columns, trailing text, a line too long
   to hold and non-finite numbers are errors at their line and column; a header, comments,
   blank lines and CRLF ends are accepted */
static void test_csv_reader(void **state)
{
    (void)state;
    double *x, *y;
    int n;
    char msg[512];
    assert_int_equal(trike_csv_read_pairs("/dev/zero", &x, &y, &n, msg, sizeof msg), TRIKE_EINVAL);
    assert_non_null(strstr(msg, "/dev/zero:1:1: a NUL byte"));
    char path[] = "/tmp/trike-csv-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    static const struct {
        const char *text;
        int rc, n;
        const char *needle;
    } cases[] = {
        {"t,value\r\n# a comment\n\n+0,0.9\r\n0.1 ; 1\n", TRIKE_OK, 2, NULL},
        {"0,0\n0.1,1,2\n", TRIKE_EINVAL, 0, ":2:6: more than two columns"},
        {"0,0\n0.1,1 m\n", TRIKE_EINVAL, 0, ":2:7: unexpected text"},
        {"0,0\nx,1\n", TRIKE_EINVAL, 0, ":2:1: expected a number"},
        {"0,nan\n", TRIKE_EINVAL, 0, ":1:1: expected finite numbers"},
        {"0 1\n", TRIKE_EINVAL, 0, ":1:3: expected ','"},
        /* a UTF-8 byte-order mark before the first data row (issue 29 item 6: the row was taken
           for a header and lost) */
        {"\xEF\xBB\xBF" "0,0.9\n0.1,1\n", TRIKE_OK, 2, NULL},
        {"\xEF\xBB\xBF" "t,value\n0,0.9\n0.1,1\n", TRIKE_OK, 2, NULL},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        FILE *fp = fopen(path, "w");
        fputs(cases[c].text, fp);
        fclose(fp);
        int rc = trike_csv_read_pairs(path, &x, &y, &n, msg, sizeof msg);
        if (rc != cases[c].rc || (rc == TRIKE_OK && n != cases[c].n) ||
            (cases[c].needle && !strstr(msg, cases[c].needle)))
            fail_msg("case %zu: %d (%d rows): %s", c, rc, n, rc == TRIKE_OK ? "" : msg);
        if (rc == TRIKE_OK) {
            assert_true(x[0] == 0.0 && y[0] == 0.9 && x[1] == 0.1 && y[1] == 1.0);
            free(x);
            free(y);
        }
    }
    FILE *fp = fopen(path, "w");
    for (int i = 0; i < TRIKE_CSV_MAX_LINE + 10; i++)
        fputc('1', fp);
    fputs(",2\n", fp);
    fclose(fp);
    assert_int_equal(trike_csv_read_pairs(path, &x, &y, &n, msg, sizeof msg), TRIKE_EINVAL);
    assert_non_null(strstr(msg, "a line longer than"));
    unlink(path);
    /* a road profile from /dev/zero: the same clean error */
    trike_road r;
    assert_int_equal(trike_road_parse("file:/dev/zero", 8.0, &r, msg, sizeof msg), TRIKE_EINVAL);
    assert_non_null(strstr(msg, "a NUL byte"));
}

/* the analytic unit step of wn^2 / (s^2 + 2 zeta wn s + wn^2) */
static double step2(double zeta, double wn, double t)
{
    const double wd = wn * sqrt(1 - zeta * zeta);
    return 1.0 - exp(-zeta * wn * t) * (cos(wd * t) + zeta / sqrt(1 - zeta * zeta) * sin(wd * t));
}

/* the first time after a where step2 - level changes sign, by bisection on [a, b] */
static double bisect(double zeta, double wn, double level, double a, double b)
{
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (a + b);
        if ((step2(zeta, wn, a) - level) * (step2(zeta, wn, m) - level) <= 0)
            b = m;
        else
            a = m;
    }
    return 0.5 * (a + b);
}

/* Overflow (issue 29 item 8): with A = diag(10, -1) the state x1 overflows near t = 71 s; the
 * uncoupled x2 = 1 - e^-t stays itself (0 * inf made it NaN), and a step so long that
 * exp(A h) overflows (h = 75: e^750) is refused rather than run as NaN. */
static void test_overflow_keeps_independent_states(void **state)
{
    (void)state;
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 2, 1, 2, 0), TRIKE_OK);
    TRIKE_MAT_AT(sys.A, 0, 0) = 10.0;
    TRIKE_MAT_AT(sys.A, 1, 1) = -1.0;
    TRIKE_MAT_AT(sys.B, 0, 0) = TRIKE_MAT_AT(sys.B, 1, 0) = 1.0;
    TRIKE_MAT_AT(sys.C, 0, 0) = TRIKE_MAT_AT(sys.C, 1, 1) = 1.0;
    trike_sim_ws *ws;
    assert_int_equal(trike_sim_ws_alloc(&ws, 2, 1, 2), TRIKE_OK);
    assert_int_equal(trike_sim_discretize(&sys, 75.0, ws), TRIKE_EDOMAIN);
    assert_int_equal(trike_sim_discretize(&sys, 1.0, ws), TRIKE_OK);
    enum { NT = 100 };
    double y[NT * 2], w[NT];
    for (int k = 0; k < NT; k++)
        w[k] = 1.0;
    for (int pass = 0; pass < 2; pass++) { /* the block product and the step's own loop */
        assert_int_equal(trike_sim_start(ws, NULL), TRIKE_OK);
        assert_int_equal(pass ? trike_sim_advance_step(ws, 0, NT, y) : trike_sim_advance(ws, w, NT, NULL, y), TRIKE_OK);
        int over = 0;
        for (int k = 0; k < NT; k++) {
            over |= !isfinite(y[2 * k]);
            if (!(fabs(y[2 * k + 1] - (1.0 - exp(-(double)k))) <= 1e-14))
                fail_msg("pass %d, t = %d: x2 = %.17g, 1 - e^-t = %.17g", pass, k, y[2 * k + 1], 1.0 - exp(-(double)k));
        }
        assert_true(over);
    }
    trike_sim_ws_free(ws);
    trike_ss_free(&sys);
}

/* The kind of a step response from its channel's poles (issue 25: an unstable system printed
 * final value -0.0563, overshoot 9041 %, rise time 0.225 s; MATLAB's stepinfo and
 * python-control give NaN/Inf): stable, unstable, on the axis, an integrator, each from
 * poles written down, and what each leaves of the figures. */
static void test_step_kind(void **state)
{
    (void)state;
    static const struct {
        double complex p[3];
        int np, integrators, kind;
    } cases[] = {
        {{-1.0, -2.0 + 3.0 * I, -2.0 - 3.0 * I}, 3, 0, TRIKE_STEP_SETTLES},
        {{-1.0, 2.68 + 1.68 * I, 2.68 - 1.68 * I}, 3, 0, TRIKE_STEP_UNSTABLE},
        {{-1.0, 1e-3}, 2, 0, TRIKE_STEP_UNSTABLE},             /* a slow capsize */
        {{-1.0, 3.0 * I, -3.0 * I}, 3, 0, TRIKE_STEP_MARGINAL}, /* an undamped oscillator */
        {{-1.0, 0.0}, 2, 1, TRIKE_STEP_RAMPS},                  /* an integrator */
        {{-1.0, 1e-17}, 2, 1, TRIKE_STEP_RAMPS},                /* one rounded off 0: 1e-17 < 16 eps */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        trike_tf tf = {0};
        tf.npoles = cases[c].np;
        tf.poles = (double complex *)cases[c].p;
        tf.integrators = cases[c].integrators;
        double re, im;
        const int k = trike_step_kind(&tf, &re, &im);
        if (k != cases[c].kind)
            fail_msg("case %zu: kind %d, expected %d", c, k, cases[c].kind);
        trike_step_info si = {1, 2, 3, 4, 5, 6, 7, 0, 0, 0};
        trike_step_info_restrict(&si, k, re, im);
        char why[256];
        trike_step_kind_text(k, re, im, why, sizeof why);
        if (k == TRIKE_STEP_SETTLES) {
            assert_true(si.final_value == 1 && si.settling_time == 7 && why[0] == '\0');
            continue;
        }
        assert_true(isnan(si.final_value) && isnan(si.overshoot_pct) && isnan(si.undershoot_pct) &&
                    isnan(si.rise_time) && isnan(si.settling_time));
        assert_true(k == TRIKE_STEP_UNSTABLE ? isnan(si.peak) && isnan(si.peak_time) : si.peak == 2 && si.peak_time == 3);
        assert_non_null(strstr(why, k == TRIKE_STEP_UNSTABLE ? "unstable" : k == TRIKE_STEP_MARGINAL ? "marginal" : "integrator"));
    }
}

/* step figures (MATLAB's stepinfo definitions) of a simulated second-order system against
   closed forms: overshoot 100 exp(-zeta pi / sqrt(1 - zeta^2)) %, peak time pi / wd, and the
   rise (10 -> 90 %) and 2 % settling times from the analytic response by bisection */
static void test_step_info(void **state)
{
    (void)state;
    const double zetas[3] = {0.1, 0.4, 0.7}, wn = 3.0;
    for (int c = 0; c < 3; c++) {
        const double z = zetas[c], wd = wn * sqrt(1 - z * z);
        trike_ss sys;
        assert_int_equal(trike_ss_alloc(&sys, 2, 1, 1, 0), TRIKE_OK);
        TRIKE_MAT_AT(sys.A, 0, 1) = 1.0;
        TRIKE_MAT_AT(sys.A, 1, 0) = -wn * wn;
        TRIKE_MAT_AT(sys.A, 1, 1) = -2 * z * wn;
        TRIKE_MAT_AT(sys.B, 1, 0) = wn * wn;
        TRIKE_MAT_AT(sys.C, 0, 0) = 1.0;
        enum { NT = 100001 };
        const double T = 20.0, dt = T / (NT - 1);
        double *t = malloc(NT * sizeof *t), *y = malloc(NT * sizeof *y);
        for (int k = 0; k < NT; k++)
            t[k] = k * dt;
        trike_sim_ws *ws;
        assert_int_equal(trike_sim_ws_alloc(&ws, 2, 1, 1), TRIKE_OK);
        assert_int_equal(trike_sim_discretize(&sys, dt, ws), TRIKE_OK);
        assert_int_equal(trike_sim_step(ws, 0, NT, y), TRIKE_OK);
        trike_step_info si;
        assert_int_equal(trike_step_info_compute(t, y, NT, 1, 1.0, &si), TRIKE_OK);
        const double os = 100 * exp(-z * M_PI / sqrt(1 - z * z)), tp = M_PI / wd;
        const double tr = bisect(z, wn, 0.9, 0, tp) - bisect(z, wn, 0.1, 0, tp);
        /* settling: the last crossing of the 2 % band, searched backwards from the envelope */
        double ts = 0.0;
        for (double a = T; a > 0; a -= 1e-3)
            if (fabs(step2(z, wn, a) - 1.0) > 0.02) {
                double lvl = step2(z, wn, a) > 1 ? 1.02 : 0.98;
                ts = bisect(z, wn, lvl, a, a + 1e-3);
                break;
            }
        if (!(fabs(si.overshoot_pct - os) <= 1e-6 * os && fabs(si.peak_time - tp) <= dt &&
              fabs(si.rise_time - tr) <= 1e-6 * tr && fabs(si.settling_time - ts) <= 1e-6 * ts &&
              si.undershoot_pct == 0.0))
            fail_msg("zeta %g: overshoot %.10g (%.10g), peak time %.8g (%.8g), rise %.10g (%.10g), settling "
                     "%.10g (%.10g)", z, si.overshoot_pct, os, si.peak_time, tp, si.rise_time, tr, si.settling_time, ts);
        /* an integrator's final value is infinite: only the peak */
        assert_int_equal(trike_step_info_compute(t, y, NT, 1, INFINITY, &si), TRIKE_OK);
        assert_true(isnan(si.overshoot_pct) && isnan(si.settling_time) && si.peak > 0);
        trike_sim_ws_free(ws);
        trike_ss_free(&sys);
        free(t);
        free(y);
    }
}

/* A response in pieces (trike_sim_start/advance, the streaming writers' source) has the bits
 * of the one-call response: pieces of 4096 steps (a multiple of the 256-step blocks) for the
 * forced and free responses, any pieces for the step; the first-order hold with the next
 * piece's first sample. The step figures accumulated over pieces equal the one-call ones. */
static void test_pieces(void **state)
{
    (void)state;
    enum { N = 8, NT = 10000 + 123 };
    double D[N * N] = {0}, bd[N], cd[N];
    for (int i = 0; i < N; i += 2) { /* damped pairs -0.1 (i + 1) +- (i + 2) i, column-major */
        D[i * N + i] = D[(i + 1) * N + i + 1] = -0.1 * (i + 1);
        D[(i + 1) * N + i] = i + 2.0;
        D[i * N + i + 1] = -(i + 2.0);
    }
    for (int i = 0; i < N; i++)
        bd[i] = cd[i] = 1.0;
    trike_ss sys;
    ts_mixed_ss(N, 7, D, bd, cd, &sys);
    double *w = malloc(NT * sizeof *w), *y1 = malloc(NT * sizeof *y1), *y2 = malloc(NT * sizeof *y2);
    double *t = malloc(NT * sizeof *t), x0[N];
    for (int k = 0; k < NT; k++) {
        w[k] = sin(0.01 * k) + (k % 97 == 0);
        t[k] = 0.01 * k;
    }
    for (int i = 0; i < N; i++)
        x0[i] = 0.1 * (i + 1);
    trike_sim_ws *ws;
    assert_int_equal(trike_sim_ws_alloc(&ws, N, 1, 1), TRIKE_OK);
    for (int foh = 0; foh < 2; foh++) {
        assert_int_equal((foh ? trike_sim_discretize_foh : trike_sim_discretize)(&sys, 0.01, ws), TRIKE_OK);
        assert_int_equal(trike_sim_run(ws, x0, w, NT, y1), TRIKE_OK);
        assert_int_equal(trike_sim_start(ws, x0), TRIKE_OK);
        for (int k0 = 0; k0 < NT; k0 += 4096) {
            const int nk = NT - k0 < 4096 ? NT - k0 : 4096;
            assert_int_equal(trike_sim_advance(ws, w + k0, nk, k0 + nk < NT ? w + k0 + nk : NULL, y2 + k0), TRIKE_OK);
        }
        assert_memory_equal(y1, y2, NT * sizeof *y1);
        assert_int_equal(trike_sim_run(ws, x0, NULL, NT, y1), TRIKE_OK);
        assert_int_equal(trike_sim_start(ws, x0), TRIKE_OK);
        for (int k0 = 0; k0 < NT; k0 += 4096) {
            const int nk = NT - k0 < 4096 ? NT - k0 : 4096;
            assert_int_equal(trike_sim_advance(ws, NULL, nk, NULL, y2 + k0), TRIKE_OK);
        }
        assert_memory_equal(y1, y2, NT * sizeof *y1);
    }
    assert_int_equal(trike_sim_step(ws, 0, NT, y1), TRIKE_OK);
    assert_int_equal(trike_sim_start(ws, NULL), TRIKE_OK);
    for (int k0 = 0, nk = 1; k0 < NT; k0 += nk, nk = nk * 3 + 1)
        assert_int_equal(trike_sim_advance_step(ws, 0, NT - k0 < nk ? (nk = NT - k0) : nk, y2 + k0), TRIKE_OK);
    assert_memory_equal(y1, y2, NT * sizeof *y1);
    /* the figures: a final value the samples overshoot and settle to within the run, one they
     * do not reach, and none */
    const double yfs[3] = {0.9 * y1[NT - 1], 2.0 * y1[NT - 1], INFINITY};
    for (int c = 0; c < 3; c++) {
        trike_step_info a, b;
        assert_int_equal(trike_step_info_compute(t, y1, NT, 1, yfs[c], &a), TRIKE_OK);
        trike_step_acc acc;
        trike_step_acc_init(&acc, yfs[c]);
        for (int k0 = 0, nk = 1; k0 < NT; k0 += nk, nk = nk * 2 + 1)
            trike_step_acc_add(&acc, t + k0, y1 + k0, NT - k0 < nk ? NT - k0 : nk, 1);
        assert_int_equal(trike_step_acc_finish(&acc, &b), TRIKE_OK);
        const double *pa = &a.final_value, *pb = &b.final_value;
        for (int f = 0; f < 7; f++)
            if (!(pa[f] == pb[f] || (isnan(pa[f]) && isnan(pb[f]))))
                fail_msg("final value %g, figure %d: %.17g in one call, %.17g in pieces", yfs[c], f, pa[f], pb[f]);
    }
    trike_sim_ws_free(ws);
    trike_ss_free(&sys);
    free(w);
    free(t);
    free(y1);
    free(y2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_reader),
        cmocka_unit_test(test_expm_stiff),
        cmocka_unit_test(test_step_info),
        cmocka_unit_test(test_step_kind),
        cmocka_unit_test(test_overflow_keeps_independent_states),
        cmocka_unit_test(test_pieces),
        cmocka_unit_test(test_expm_closed_forms),
        cmocka_unit_test(test_zoh_exact),
        cmocka_unit_test(test_octave_steps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
