/* Loops broken at one point (trike/loop.h): the three-wheeler's active camber loop against
 * the product, computed here, of the open-loop model's channels (the same vehicle without
 * camber_control), the actuator and the control law; closing the loop gives the model back;
 * a law of terms against L = sum gain G_out,in and 1 + L = 0 at the closed loop's poles; the
 * terms' errors; the CLI's --loop. */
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

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *buf = malloc(1 << 16);
    assert_non_null(buf);
    *len = fread(buf, 1, (1 << 16) - 1, f);
    buf[*len] = '\0';
    fclose(f);
    return buf;
}

/* H(jw) of every channel of sys at w (p x m, column-major, allocated) */
static double complex *response(const trike_ss *sys, double w)
{
    trike_freq_ws *fw = NULL;
    double complex *G = malloc((size_t)sys->p * sys->m * sizeof *G);
    assert_non_null(G);
    assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    assert_int_equal(trike_freq_eval(fw, I * w, G), TRIKE_OK);
    trike_freq_ws_free(fw);
    return G;
}

/* L(jw) = -(k_ay G_ay + k_phi G_phi + k_r G_r) / (tau jw + 1), G_y the sum over the cambered
 * wheels of the open-loop channel camber_<wheel> -> y: tau gamma' + gamma = k . (a_y, phi, r)
 * cut at the command. The two realizations differ (the closed-loop model solves its
 * accelerations with the actuator state in), so they agree to rounding times the channels'
 * conditioning: measured 9e-15 (40 eps), asserted 1e-13 (450 eps: condition numbers of the
 * channels' modes reach 10 and each side rounds through n = 5 states). */
static void test_camber_loop(void **state)
{
    (void)state;
    size_t len;
    char *text = slurp(TRIKE_EXAMPLES "/tadpole.yaml", &len);
    trike_model *closed, *open;
    trike_diag d;
    assert_int_equal(trike_model_read_string(text, len, "tadpole.yaml", NULL, 0, &closed, &d), TRIKE_OK);
    char *cc = strstr(text, "camber_control:");
    assert_non_null(cc);
    *cc = '\0'; /* the block is the file's last */
    assert_int_equal(trike_model_read_string(text, strlen(text), "open.yaml", NULL, 0, &open, &d), TRIKE_OK);
    const double kay = 0.02, kphi = 0.5, kr = 0.0, tau = 0.06; /* examples/tadpole.yaml */
    trike_loop lp;
    char msg[256];
    assert_int_equal(trike_loop_camber(closed, &lp, msg, sizeof msg), TRIKE_OK);
    assert_int_equal(lp.kind, TRIKE_LOOP_STATE);
    assert_true(lp.tau == tau);
    trike_ss L = {0};
    assert_int_equal(trike_loop_ss_alloc(&lp, trike_model_nstates(closed), trike_model_states(closed), &L), TRIKE_OK);
    assert_string_equal(L.inputs.name[0], "camber_loop");
    trike_eval *evc, *evo;
    assert_int_equal(trike_eval_alloc(closed, &evc), TRIKE_OK);
    assert_int_equal(trike_eval_alloc(open, &evo), TRIKE_OK);
    const double speeds[] = {4.0, 12.0, 25.0}, ws[] = {0.05, 1.0, 6.0, 30.0, 200.0};
    double worst = 0.0;
    for (int iu = 0; iu < 3; iu++) {
        const trike_ss *sc, *so;
        assert_int_equal(trike_eval_at(evc, speeds[iu], &sc, &d), TRIKE_OK);
        assert_int_equal(trike_eval_at(evo, speeds[iu], &so, &d), TRIKE_OK);
        assert_int_equal(trike_loop_apply(&lp, sc, &L), TRIKE_OK);
        /* closing the loop (negative feedback: A_L - b_L c_L) gives the model's A back */
        for (int i = 0; i < sc->n; i++)
            for (int j = 0; j < sc->n; j++) {
                double a = TRIKE_MAT_AT(L.A, i, j) - TRIKE_MAT_AT(L.B, i, 0) * TRIKE_MAT_AT(L.C, 0, j);
                assert_true(fabs(a - TRIKE_MAT_AT(sc->A, i, j)) <= 4.0 * DBL_EPSILON * (1.0 + fabs(TRIKE_MAT_AT(sc->A, i, j))));
            }
        const int iay = trike_names_find(&so->outputs, "lateral_acc"), iphi = trike_names_find(&so->outputs, "roll"),
                  ir = trike_names_find(&so->outputs, "yaw_rate");
        const int c1 = trike_names_find(&so->inputs, "camber_front_left"),
                  c2 = trike_names_find(&so->inputs, "camber_front_right");
        assert_true(iay >= 0 && iphi >= 0 && ir >= 0 && c1 >= 0 && c2 >= 0);
        for (int k = 0; k < 5; k++) {
            double complex *G = response(so, ws[k]), *H = response(&L, ws[k]);
            const int p = so->p;
            double complex gay = G[iay + c1 * p] + G[iay + c2 * p], gphi = G[iphi + c1 * p] + G[iphi + c2 * p],
                           gr = G[ir + c1 * p] + G[ir + c2 * p];
            double complex ref = -(kay * gay + kphi * gphi + kr * gr) / (tau * I * ws[k] + 1.0);
            double scale = (cabs(kay * gay) + cabs(kphi * gphi) + cabs(kr * gr)) / cabs(tau * I * ws[k] + 1.0);
            worst = fmax(worst, cabs(H[0] - ref) / scale);
            free(G);
            free(H);
        }
    }
    print_message("camber loop: |L - L_ref| <= %.2g of the terms' size over 3 speeds x 5 frequencies\n", worst);
    assert_true(worst <= 1e-13);
    trike_eval_free(evc);
    trike_eval_free(evo);
    trike_ss_free(&L);
    trike_loop_free(&lp);
    /* a model without the loop says so */
    assert_int_equal(trike_loop_camber(open, &lp, msg, sizeof msg), TRIKE_ENOTSUP);
    assert_non_null(strstr(msg, "camber_control"));
    trike_model_free(open);
    trike_model_free(closed);
    free(text);
}

/* A law w = -K y of rank one on a coupled 4-state system: L(jw) = sum_k gain_k G_out_k,in_k(jw)
 * (= trace(K G) = c^T G b), evaluated here from the system's own channels, to rounding; and at
 * each eigenvalue lambda of the closed loop A - B K (I + D K)^-1 C, 1 + L(lambda) = 0 to
 * rounding times |L|'s size there (det(I + K G) = 1 + c^T G b for K = b c^T). */
static void test_terms_loop(void **state)
{
    (void)state;
    const int n = 4;
    double Dg[16] = {-1.0, 2.0, 0, 0, -2.0, -1.0, 0, 0, 0, 0, -3.0, 0, 0, 0, 0, -0.5};
    double bd[4] = {1, 1, 1, 1}, cd[4] = {1, 1, 1, 1};
    trike_ss base, sys;
    ts_mixed_ss(n, 7, Dg, bd, cd, &base);
    /* two inputs and three outputs from the SISO one: B = [b, Q b], C = [c; c Q; c Q^2] */
    assert_int_equal(trike_ss_alloc(&sys, n, 2, 3, 0), TRIKE_OK);
    trike_mat_copy(&base.A, &sys.A);
    for (int i = 0; i < n; i++) {
        TRIKE_MAT_AT(sys.B, i, 0) = TRIKE_MAT_AT(base.B, i, 0);
        TRIKE_MAT_AT(sys.B, i, 1) = (i + 1) * 0.3 - TRIKE_MAT_AT(base.B, i, 0);
        TRIKE_MAT_AT(sys.C, 0, i) = TRIKE_MAT_AT(base.C, 0, i);
        TRIKE_MAT_AT(sys.C, 1, i) = 0.5 - 0.2 * i;
        TRIKE_MAT_AT(sys.C, 2, i) = TRIKE_MAT_AT(base.C, 0, i) * (i % 2 ? 1.0 : -1.0);
    }
    TRIKE_MAT_AT(sys.D, 1, 0) = 0.1;
    /* K = b c^T with b = (2, -1), c = (1, 0, 0.5): five of its six entries given */
    const trike_loop_term t[] = {{0, 0, 2.0}, {1, 0, -1.0}, {0, 2, 1.0}, {1, 2, -0.5}};
    trike_loop lp;
    char msg[256];
    assert_int_equal(trike_loop_terms(2, 3, t, 4, &lp, msg, sizeof msg), TRIKE_OK);
    trike_ss L = {0};
    assert_int_equal(trike_loop_ss_alloc(&lp, n, NULL, &L), TRIKE_OK);
    assert_int_equal(trike_loop_apply(&lp, &sys, &L), TRIKE_OK);
    const double ws[] = {0.01, 0.7, 2.0, 50.0};
    for (int k = 0; k < 4; k++) {
        double complex *G = response(&sys, ws[k]), *H = response(&L, ws[k]), ref = 0.0;
        double scale = 0.0;
        for (int q = 0; q < 4; q++) {
            ref += t[q].gain * G[t[q].output + 3 * t[q].input];
            scale += cabs(t[q].gain * G[t[q].output + 3 * t[q].input]);
        }
        assert_true(cabs(H[0] - ref) <= 64.0 * DBL_EPSILON * scale);
        free(G);
        free(H);
    }
    /* the closed loop's poles are the roots of 1 + L */
    double K[6] = {0}; /* 2 x 3 column-major */
    for (int q = 0; q < 4; q++)
        K[t[q].input + 2 * t[q].output] = t[q].gain;
    trike_mat Acl;
    assert_int_equal(trike_mat_alloc(&Acl, n, n), TRIKE_OK);
    /* (I + D K)^-1 for this D (only D[1][0]): 3 x 3 solved here by Gaussian elimination */
    double M[9], Minv[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = i == j ? 1.0 : 0.0;
            for (int r = 0; r < 2; r++)
                s += TRIKE_MAT_AT(sys.D, i, r) * K[r + 2 * j];
            M[i + 3 * j] = s;
        }
    for (int j = 0; j < 3; j++) /* columns of the identity solved */
        for (int i = 0; i < 3; i++)
            Minv[i + 3 * j] = i == j ? 1.0 : 0.0;
    for (int c = 0; c < 3; c++) {
        double pv = M[c + 3 * c];
        for (int j = 0; j < 3; j++) {
            M[c + 3 * j] /= pv;
            Minv[c + 3 * j] /= pv;
        }
        for (int r = 0; r < 3; r++)
            if (r != c) {
                double f = M[r + 3 * c];
                for (int j = 0; j < 3; j++) {
                    M[r + 3 * j] -= f * M[c + 3 * j];
                    Minv[r + 3 * j] -= f * Minv[c + 3 * j];
                }
            }
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = TRIKE_MAT_AT(sys.A, i, j);
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 3; b++)
                    for (int c = 0; c < 3; c++)
                        s -= TRIKE_MAT_AT(sys.B, i, a) * K[a + 2 * b] * Minv[b + 3 * c] * TRIKE_MAT_AT(sys.C, c, j);
            TRIKE_MAT_AT(Acl, i, j) = s;
        }
    trike_modal_ws *mw;
    trike_modes modes;
    assert_int_equal(trike_modal_ws_alloc(&mw, n), TRIKE_OK);
    assert_int_equal(trike_modes_alloc(&modes, n, n), TRIKE_OK);
    assert_int_equal(trike_modal(&Acl, 0, &modes, mw), TRIKE_OK);
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, n, 1, 1), TRIKE_OK);
    assert_int_equal(trike_freq_setup(&L, fw), TRIKE_OK);
    for (int i = 0; i < modes.count; i++) {
        double complex g;
        assert_int_equal(trike_freq_eval(fw, modes.mode[i].eigenvalue, &g), TRIKE_OK);
        assert_true(cabs(1.0 + g) <= 1e-12 * (1.0 + cabs(g)));
    }
    trike_freq_ws_free(fw);
    trike_modes_free(&modes);
    trike_modal_ws_free(mw);
    trike_mat_free(&Acl);
    trike_ss_free(&L);
    trike_loop_free(&lp);
    trike_ss_free(&sys);
    trike_ss_free(&base);
}

/* terms that are not one loop, or are wrong, are refused with a reason */
static void test_terms_errors(void **state)
{
    (void)state;
    static const struct {
        trike_loop_term t[3];
        int nt;
        const char *needle;
    } cases[] = {
        {{{0, 0, 1.0}, {1, 1, 1.0}}, 2, "rank one"},
        {{{0, 0, 1.0}, {0, 0, 2.0}}, 2, "same input and output"},
        {{{0, 0, 0.0}}, 1, "not 0"},
        {{{0, 0, NAN}}, 1, "finite"},
        {{{2, 0, 1.0}}, 1, "no such channel"},
        {{{0}}, 0, "at least one term"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        trike_loop lp;
        char msg[256] = "";
        assert_int_equal(trike_loop_terms(2, 2, cases[i].t, cases[i].nt, &lp, msg, sizeof msg), TRIKE_EINVAL);
        if (!strstr(msg, cases[i].needle))
            fail_msg("case %zu: '%s' lacks '%s'", i, msg, cases[i].needle);
    }
}

/* the CLI: margins, bode and sim take --loop; the loop's channel is named after it; the
 * mistakes get a message and exit 2 */
static void test_cli_loop(void **state)
{
    (void)state;
    static char out[1 << 16], err[4096];
    const char *m1[] = {"margins", TRIKE_EXAMPLES "/tadpole.yaml", "--loop", "camber", "--speed", "5,10", "-f", "json",
                        NULL};
    assert_int_equal(ts_run_cli(m1, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "\"input\": \"camber_loop\""));
    const char *b1[] = {"bode", TRIKE_EXAMPLES "/tadpole.yaml", "--loop", "camber", "--freq", "1", "-f", "json", NULL};
    assert_int_equal(ts_run_cli(b1, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "\"input\": \"camber_loop\""));
    const char *s1[] = {"sim", TRIKE_EXAMPLES "/tadpole.yaml", "--loop", "camber_front_left:roll:0.5,camber_front_right:roll:0.5",
                        "--t", "0:1:11", "-f", "csv", NULL};
    assert_int_equal(ts_run_cli(s1, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "loop"));
    static const struct {
        const char *args[8], *needle;
    } bad[] = {
        {{"margins", "--loop", "camber", NULL}, "no active camber loop"},
        {{"margins", "--loop", "camber_rear_lef:roll:1", NULL}, "did you mean 'camber_rear_left'"},
        {{"margins", "--loop", "T_steer:roll", NULL}, "INPUT:OUTPUT:GAIN"},
        {{"margins", "--loop", "T_steer:roll:abc", NULL}, "not a finite number"},
        {{"margins", "--loop", "T_steer:roll:1,Mz:yaw_rate:1", NULL}, "rank one"},
        {{"bode", "--loop", "T_steer:roll:1", "--input", "Mz", NULL}, "drop --input/--output"},
        {{"modes", "--loop", "camber", NULL}, "does not apply"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = ts_run_cli(bad[i].args, out, sizeof out, err, sizeof err);
        if (rc != 2 || !strstr(err, bad[i].needle))
            fail_msg("%s %s %s: exit %d, '%s' (wanted '%s')", bad[i].args[0], bad[i].args[1], bad[i].args[2], rc, err,
                     bad[i].needle);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_camber_loop),
        cmocka_unit_test(test_terms_loop),
        cmocka_unit_test(test_terms_errors),
        cmocka_unit_test(test_cli_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
