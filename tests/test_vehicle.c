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
#include <stdlib.h>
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

/* a three-wheeler reduced to the single-track model: roll_arm 0, no roll camber, no steering
 * section, no suspensions. Closed form (theory.md 8.5), with C0 = sum C_i, C1 = sum x_i C_i,
 * C2 = sum x_i^2 C_i:
 *   [m s + C0/u,  m u + C1/u] [v]   [sum C_i delta_i + sum Cg_i gamma_i        ]
 *   [C1/u,        Iz s + C2/u] [r] = [sum x_i C_i delta_i + x_i Cg_i gamma_i + Mz] */
static const char single_track[] =
    "format: trike/1\nkind: three_wheeler\nmass: 680\nyaw_inertia: 420\nroll_inertia: 95\n"
    "cg_height: 0.62\nroll_arm: 0\nroll_stiffness: 20000\nroll_damping: 500\n"
    "wheels:\n"
    "  - {name: front, x: 1.3, y: 0, cornering_stiffness: 14000, steered: true}\n"
    "  - {name: rear_left, x: -0.7, y: 0.575, cornering_stiffness: 26000, camber_stiffness: 1300, cambered: true}\n"
    "  - {name: rear_right, x: -0.7, y: -0.575, cornering_stiffness: 26000, camber_stiffness: 1300, cambered: true}\n";

static void test_single_track(void **state)
{
    (void)state;
    trike_model *m = load(single_track);
    const double mass = 680, iz = 420, x[3] = {1.3, -0.7, -0.7}, C[3] = {14000, 26000, 26000};
    const double Cg = 1300;
    double C0 = 0, C1 = 0, C2 = 0;
    for (int i = 0; i < 3; i++) {
        C0 += C[i];
        C1 += x[i] * C[i];
        C2 += x[i] * x[i] * C[i];
    }
    const trike_names *in = trike_model_inputs(m), *out = trike_model_outputs(m);
    int i_st = trike_names_find(in, "steer_front"), i_mz = trike_names_find(in, "Mz");
    int i_cl = trike_names_find(in, "camber_rear_left"), i_cr = trike_names_find(in, "camber_rear_right");
    int o_r = trike_names_find(out, "yaw_rate"), o_ay = trike_names_find(out, "lateral_acc");
    assert_true(i_st >= 0 && i_mz >= 0 && i_cl >= 0 && i_cr >= 0 && o_r >= 0 && o_ay >= 0);
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const double speeds[] = {2.0, 8.33, 20.0};
    for (int k = 0; k < 3; k++) {
        double u = speeds[k];
        const trike_ss *sys;
        assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
        trike_freq_ws *fw;
        assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
        assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
        double complex G[256];
        const double w[] = {0.0, 0.5, 3.0, 20.0};
        for (int q = 0; q < 4; q++) {
            double complex s = I * w[q];
            assert_int_equal(trike_freq_eval(fw, s, G), TRIKE_OK);
            double complex m11 = mass * s + C0 / u, m12 = mass * u + C1 / u, m21 = C1 / u, m22 = iz * s + C2 / u;
            double complex det = m11 * m22 - m12 * m21;
            /* r for a right-hand side [b1; b2] */
#define RR(b1, b2) ((m11 * (b2) - m21 * (b1)) / det)
            double complex r_st = RR(C[0], x[0] * C[0]), r_mz = RR(0.0, 1.0), r_cb = RR(Cg, x[1] * Cg);
            double complex got[3] = {G[o_r + (size_t)i_st * sys->p], G[o_r + (size_t)i_mz * sys->p],
                                     G[o_r + (size_t)i_cl * sys->p]};
            double complex ex[3] = {r_st, r_mz, r_cb};
            for (int c = 0; c < 3; c++)
                if (!(cabs(got[c] - ex[c]) <= 1e-12 * cabs(ex[c])))
                    fail_msg("u = %g, w = %g, channel %d: %.17g%+.17gi vs %.17g%+.17gi", u, w[q], c,
                             creal(got[c]), cimag(got[c]), creal(ex[c]), cimag(ex[c]));
            /* mirror symmetry: left and right camber act alike on yaw */
            assert_true(cabs(G[o_r + (size_t)i_cl * sys->p] - G[o_r + (size_t)i_cr * sys->p]) <=
                        1e-14 * cabs(r_cb));
#undef RR
        }
        trike_freq_ws_free(fw);
    }
    trike_eval_free(ev);
    trike_model_free(m);
}

/* steady-state roll gradient phi / a_y = m_s h / (K_phi - m_s g h) (theory.md 8.2), from the
 * DC gains of roll and lateral acceleration to a steer input */
static void test_roll_gradient(void **state)
{
    (void)state;
    const char *text =
        "format: trike/1\nkind: three_wheeler\nmass: 680\nyaw_inertia: 420\nroll_inertia: 95\n"
        "cg_height: 0.62\nroll_arm: 0.38\nroll_stiffness: 20000\nroll_damping: 500\n"
        "wheels:\n"
        "  - {name: front, x: 1.3, y: 0, cornering_stiffness: 14000, steered: true}\n"
        "  - {name: rl, x: -0.7, y: 0.575, cornering_stiffness: 26000}\n"
        "  - {name: rr, x: -0.7, y: -0.575, cornering_stiffness: 26000}\n";
    trike_model *m = load(text);
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, 8.33, &sys, NULL), TRIKE_OK);
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    double complex G[64];
    assert_int_equal(trike_freq_eval(fw, 0.0, G), TRIKE_OK);
    int o_phi = trike_names_find(&sys->outputs, "roll"), o_ay = trike_names_find(&sys->outputs, "lateral_acc");
    double grad = creal(G[o_phi]) / creal(G[o_ay]);
    double ms = 680, h = 0.38, g = 9.80665, exact = ms * h / (20000 - ms * g * h);
    assert_true(fabs(grad - exact) <= 1e-12 * exact);
    trike_freq_ws_free(fw);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* the default vehicle: wobble in the 5-6 Hz band at the nominal speed; road inputs on the left
 * and right rear wheels give mirrored roll and equal heave */
static void test_default_vehicle(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/auto-rickshaw.yaml", NULL, 0, &m, &d), TRIKE_OK);
    double u;
    assert_true(trike_model_speed(m, &u));
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
    trike_modal_ws *ws;
    trike_modes modes;
    assert_int_equal(trike_modal_ws_alloc(&ws, sys->n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&modes, sys->n, sys->n), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, 0, &modes, ws), TRIKE_OK);
    int wobble = 0;
    for (int k = 0; k < modes.count; k++) {
        char l[64];
        trike_model_mode_label(m, &modes.mode[k], l, sizeof l);
        if (!strcmp(l, "wobble")) {
            wobble++;
            assert_true(modes.mode[k].wd_hz >= 5.0 && modes.mode[k].wd_hz <= 6.0);
        }
    }
    assert_int_equal(wobble, 1);
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    int il = trike_names_find(&sys->inputs, "road_rear_left"), ir = trike_names_find(&sys->inputs, "road_rear_right");
    int ophi = trike_names_find(&sys->outputs, "roll"), oz = trike_names_find(&sys->outputs, "heave");
    double complex *G = malloc((size_t)sys->p * sys->m * sizeof *G);
    for (double w = 1.0; w < 200.0; w *= 3.0) {
        assert_int_equal(trike_freq_eval(fw, I * w, G), TRIKE_OK);
        double complex rl = G[ophi + (size_t)il * sys->p], rr = G[ophi + (size_t)ir * sys->p];
        double complex zl = G[oz + (size_t)il * sys->p], zr = G[oz + (size_t)ir * sys->p];
        assert_true(cabs(rl + rr) <= 1e-10 * cabs(rl));
        assert_true(cabs(zl - zr) <= 1e-10 * cabs(zl));
    }
    free(G);
    trike_freq_ws_free(fw);
    trike_modes_free(&modes);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
}

static void test_three_wheeler_bad_input(void **state)
{
    (void)state;
    char text[2048];
    static const struct {
        const char *from, *to, *needle;
    } cases[] = {
        {"mass: 680", "mass: -680", "mass must be > 0 (kg), got -680"},
        {"yaw_inertia: 420", "yaw_inertia: 0", "yaw_inertia must be > 0"},
        {"x: 1.3,", "x: -2.3,", "outside the triangle of the wheels"},
        {"cornering_stiffness: 14000", "cornering_stiffness: -1", "wheels.front.cornering_stiffness must be > 0"},
        {"  - {name: rear_right", "  - {name: rear_left", "two wheels are named 'rear_left'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *at = strstr(single_track, cases[i].from);
        assert_non_null(at);
        snprintf(text, sizeof text, "%.*s%s%s", (int)(at - single_track), single_track, cases[i].to,
                 at + strlen(cases[i].from));
        trike_model *m;
        trike_diag d;
        int rc = trike_model_read_string(text, strlen(text), "tw.yaml", NULL, 0, &m, &d);
        if (rc != TRIKE_EMODEL || !strstr(d.message, cases[i].needle) || d.line == 0)
            fail_msg("case %zu: %d at %d:%d: %s", i, rc, d.line, d.column, d.message);
    }
    /* a handling analysis at u = 0 is refused */
    trike_model *m = load(single_track);
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    const trike_ss *sys;
    trike_diag d;
    assert_int_equal(trike_eval_at(ev, 0.0, &sys, &d), TRIKE_EDOMAIN);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* tip-over threshold T l_s / (2 L h) on hand-computed delta and tadpole layouts; the critical
 * speed of an oversteering single-track vehicle against its eigenvalues */
static void test_limits(void **state)
{
    (void)state;
    trike_model *m = load(single_track);
    trike_limits lim;
    assert_int_equal(trike_limits_compute(m, 8.33, 20.0, NULL, 0, &lim), TRIKE_OK);
    double tip = 9.80665 * 1.15 * 1.3 / (2.0 * 2.0 * 0.62); /* delta: l_s = 1.3 m behind the front wheel */
    assert_true(fabs(lim.tip_ay - tip) <= 4 * DBL_EPSILON * tip);
    assert_true(fabs(lim.tip_speed - sqrt(tip * 20.0)) <= 8 * DBL_EPSILON * lim.tip_speed);
    assert_int_equal(lim.nsurf, 4);
    assert_true(lim.mu[0] == 0.90 && lim.mu[3] == 0.05);
    assert_int_equal(lim.tips_first[0], 1); /* dry: 8.83 > 5.91 m/s^2, it tips first */
    assert_int_equal(lim.tips_first[1], 0); /* wet: 5.88 < 5.91, it skids first */
    /* understeer: a = 1.3, b = 0.7, C_f = 14000, C_r = 52000 */
    double K = 680.0 / 2.0 * (0.7 / 14000.0 - 1.3 / 52000.0);
    assert_true(fabs(lim.understeer - K) <= 16 * DBL_EPSILON * fabs(K));
    trike_model_free(m);
    assert_int_equal(trike_limits_compute(m = load("format: trike/1\nkind: quarter_car\nsprung_mass: 1\n"
                                                   "unsprung_mass: 1\nspring_stiffness: 1\ndamping: 1\n"
                                                   "tyre_stiffness: 1\n"), 8.0, 0.0, NULL, 0, &lim),
                     TRIKE_ENOTSUP);
    trike_model_free(m);

    /* tadpole: two front wheels at x = 0.8, y = +-0.6; one rear wheel 1.2 m behind the CG */
    const char *tadpole =
        "format: trike/1\nkind: three_wheeler\nmass: 300\nyaw_inertia: 150\nroll_inertia: 30\n"
        "cg_height: 0.45\nroll_arm: 0\nroll_stiffness: 8000\n"
        "wheels:\n"
        "  - {name: fl, x: 0.8, y: 0.6, cornering_stiffness: 9000, steered: true}\n"
        "  - {name: fr, x: 0.8, y: -0.6, cornering_stiffness: 9000, steered: true}\n"
        "  - {name: rear, x: -1.2, y: 0, cornering_stiffness: 8000}\n";
    m = load(tadpole);
    assert_int_equal(trike_limits_compute(m, 8.0, 0.0, NULL, 0, &lim), TRIKE_OK);
    tip = 9.80665 * 1.2 * 1.2 / (2.0 * 2.0 * 0.45);
    assert_true(fabs(lim.tip_ay - tip) <= 4 * DBL_EPSILON * tip);
    /* oversteer: a = 0.8, b = 1.2, C_f = 18000, C_r = 8000: K < 0, u_crit^2 = -L / K */
    assert_true(lim.oversteer);
    double Kt = 300.0 / 2.0 * (1.2 / 18000.0 - 0.8 / 8000.0);
    assert_true(fabs(lim.understeer - Kt) <= 16 * DBL_EPSILON * fabs(Kt));
    double ucrit = lim.char_speed;
    assert_true(fabs(ucrit - sqrt(-2.0 / Kt)) <= 8 * DBL_EPSILON * ucrit);
    /* a real eigenvalue crosses zero at u_crit: stable just below, unstable just above */
    trike_eval *ev;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    trike_modal_ws *ws;
    trike_modes md;
    const trike_ss *sys;
    assert_int_equal(trike_eval_at(ev, ucrit, &sys, NULL), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&ws, sys->n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&md, sys->n, sys->n), TRIKE_OK);
    for (int side = -1; side <= 1; side += 2) {
        assert_int_equal(trike_eval_at(ev, ucrit * (1.0 + side * 1e-3), &sys, NULL), TRIKE_OK);
        assert_int_equal(trike_modal(&sys->A, TRIKE_MODAL_VALUES_ONLY, &md, ws), TRIKE_OK);
        int unstable = 0;
        for (int k = 0; k < md.count; k++)
            unstable += creal(md.mode[k].eigenvalue) > 0.0;
        assert_int_equal(unstable, side > 0 ? 1 : 0);
    }
    trike_modes_free(&md);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* zeros at the origin by structure (road displacement to body acceleration: two) are reported
   at exactly 0, counted, and the verdict says so instead of "right half-plane"; a genuine pair
   at +-1e-6 (poles of modulus 1) is not snapped; the automatic Bode grid starts from the
   slowest non-zero pole or zero */
static void test_origin_zeros(void **state)
{
    (void)state;
    static const struct {
        const char *file, *in, *out;
    } cases[] = {{TRIKE_EXAMPLES "/quarter-car.yaml", "road", "body_acc"},
                 {TRIKE_EXAMPLES "/auto-rickshaw.yaml", "road_front", "body_acc"},
                 {TRIKE_EXAMPLES "/auto-rickshaw.yaml", "road_rear_left", "body_acc"}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        trike_model *m;
        trike_diag d;
        assert_int_equal(trike_model_read_file(cases[c].file, NULL, 0, &m, &d), TRIKE_OK);
        trike_eval *ev;
        const trike_ss *sys;
        assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
        assert_int_equal(trike_eval_at(ev, 8.33, &sys, NULL), TRIKE_OK);
        trike_tf_ws *ws;
        trike_tf tf;
        assert_int_equal(trike_tf_ws_alloc(&ws, sys->n, sys->m, sys->p), TRIKE_OK);
        assert_int_equal(trike_tf_alloc(&tf, sys->n), TRIKE_OK);
        assert_int_equal(trike_tf_compute(sys, trike_names_find(&sys->inputs, cases[c].in),
                                          trike_names_find(&sys->outputs, cases[c].out), &tf, ws),
                         TRIKE_OK);
        assert_int_equal(tf.zeros_at_origin, 2);
        assert_int_equal(tf.zeros_rhp, 0);
        assert_int_equal(tf.integrators, -2);
        assert_false(tf.minimum_phase);
        int exact = 0;
        for (int i = 0; i < tf.nzeros; i++)
            exact += tf.zeros[i] == 0.0;
        assert_int_equal(exact, 2);
        double w[20], pmin = INFINITY;
        trike_tf_auto_grid(&tf, w, 20);
        for (int i = 0; i < tf.npoles; i++)
            pmin = fmin(pmin, cabs(tf.poles[i]));
        for (int i = 0; i < tf.nzeros; i++)
            if (tf.zeros[i] != 0.0)
                pmin = fmin(pmin, cabs(tf.zeros[i]));
        assert_true(fabs(w[0] - 0.1 * pmin) <= 1e-12 * pmin);
        trike_tf_free(&tf);
        trike_tf_ws_free(ws);
        trike_eval_free(ev);
        trike_model_free(m);
    }
    /* H = (s^2 - 1e-12) / (s + 1)^3: zeros at +-1e-6, one in the right half-plane */
    trike_model *m = load("format: trike/1\nkind: state_space\nA: [[0, 1, 0], [0, 0, 1], [-1, -3, -3]]\n"
                          "B: [[0], [0], [1]]\nC: [[-1e-12, 0, 1]]\n");
    trike_eval *ev;
    const trike_ss *sys;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(ev, 0.0, &sys, NULL), TRIKE_OK);
    trike_tf_ws *ws;
    trike_tf tf;
    assert_int_equal(trike_tf_ws_alloc(&ws, 3, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf, 3), TRIKE_OK);
    assert_int_equal(trike_tf_compute(sys, 0, 0, &tf, ws), TRIKE_OK);
    assert_int_equal(tf.nzeros, 2);
    assert_int_equal(tf.zeros_at_origin, 0);
    assert_int_equal(tf.zeros_rhp, 1);
    for (int i = 0; i < 2; i++)
        assert_true(fabs(cabs(tf.zeros[i]) - 1e-6) <= 1e-9);
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_eval_free(ev);
    trike_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_track),
        cmocka_unit_test(test_roll_gradient),
        cmocka_unit_test(test_default_vehicle),
        cmocka_unit_test(test_three_wheeler_bad_input),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_origin_zeros),
        cmocka_unit_test(test_golden_car),
        cmocka_unit_test(test_quarter_car_responses),
        cmocka_unit_test(test_quarter_car_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
