/* Frequency response, transfer functions of the 43 systems of statespace-octave.json.
 *
 * Frequency response: the judge is H_exact (32-digit arithmetic). At each point the error is
 * |H - H_exact| / max(|H_exact|, 1e-12 max_channel |H_exact|); trike's must be at most
 * max(10 x Octave's error at that point, 1e-13).
 * Zeros against Octave's (SLICOT AB08ND) to 1e-8 relative, matched without regard to order;
 * DC gains to 1e-8 relative where Octave's is right (no integrators), +-inf where there are
 * integrators. Coefficients, for every case of order <= 12: num/den rebuilt into H(jw) must
 * agree with the factored form k prod(jw - z) / prod(jw - p) they were expanded from to
 * 8 (n + 1) eps (kappa_num + kappa_den), where kappa_p(s) = prod(|s| + |r_i|) /
 * |prod(s - r_i)| bounds the rounding of expanding a product into coefficients and evaluating
 * them (Higham, Accuracy and Stability, 2nd ed., 5.1); and with H_exact to 1e-6 relative
 * (the accuracy of the roots themselves is checked above), a sanity bound only.
 *
 * Two kinds of case are judged otherwise, because Octave's answer there is not a reference:
 * - loop_3: its stored C is all zeros (a defect of the reference file: H_exact, computed from
 *   the stored matrices, is identically 0, while Octave's H, zeros and margins are those of
 *   the original 100 (s + 1) / (s^2 (s + 10) (s + 20))). trike must find H = 0 exactly.
 * - the spring-mass chains: by construction (ss_cases.m: damping 1e-4 K plus a diagonal
 *   term) the force-to-last-position transfer function has the (n - 1)-fold zero
 *   s = -1e4 (each link contributes k (1e-4 s + 1)). An m-fold zero moves by
 *   |z| (eps cond)^(1/m) under rounding, so no double-precision method returns it exactly.
 *   chain_n2 (simple zero) is compared with Octave; chain_n5 (4-fold) against the exact
 *   value, with Octave as the bar: the mean of the cluster (better conditioned than any one
 *   root) and the farthest zero must both be at least as close to -1e4 as Octave's.
 *   For chain_n10 and chain_n20 the 9- and 19-fold zeros are so far beyond ||A|| that their
 *   Markov parameters are below rounding: Octave returns 5 and 6 zeros, trike 6 and 7; no
 *   count is right and none is checked.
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
#include <lapacke.h>
#include "support.h"

static struct fy_document *doc;

static int setup(void **state)
{
    (void)state;
    doc = ts_load("statespace-octave.json");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    fy_document_destroy(doc);
    return 0;
}

/* builds the system of case c */
static void load_case(struct fy_node *cs, trike_ss *sys)
{
    trike_mat A, B, C, D;
    ts_matrix(ts_at(cs, "/A"), &A);
    ts_matrix(ts_at(cs, "/B"), &B);
    ts_matrix(ts_at(cs, "/C"), &C);
    ts_matrix(ts_at(cs, "/D"), &D);
    assert_int_equal(trike_ss_alloc(sys, A.rows, B.cols, C.rows, 0), TRIKE_OK);
    trike_mat_copy(&A, &sys->A);
    trike_mat_copy(&B, &sys->B);
    trike_mat_copy(&C, &sys->C);
    trike_mat_copy(&D, &sys->D);
    trike_mat_free(&A);
    trike_mat_free(&B);
    trike_mat_free(&C);
    trike_mat_free(&D);
}

static const char *case_name(struct fy_node *cs, char *buf, size_t size)
{
    size_t len;
    const char *s = fy_node_get_scalar(ts_at(cs, "/name"), &len);
    snprintf(buf, size, "%.*s", (int)len, s);
    return buf;
}

/* rtol: the modal path's tolerance (0: every point by the Hessenberg solve). Every point is
 * judged against H_exact as above; a point the modal path returned must moreover be within
 * its advertised bound, |H - H_exact| <= rtol |H_exact| (to first order in rtol). */
static void check_frequency_response(double rtol)
{
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    int nc = ts_count(cases);
    double worst_ratio = 0.0, worst_err = 0.0;
    long points = 0, better = 0, n_modal = 0, n_points = 0;
    double worst_modal = 0.0;
    for (int c = 0; c < nc; c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        char name[64];
        case_name(cs, name, sizeof name);
        trike_ss sys;
        load_case(cs, &sys);
        struct fy_node *wn = ts_at(cs, "/freqs_rad_s");
        int nw = ts_count(wn);
        double *w = malloc((size_t)nw * sizeof(double));
        for (int k = 0; k < nw; k++)
            w[k] = ts_num(fy_node_sequence_get_by_index(wn, k));
        double complex *G = malloc((size_t)nw * sys.p * sys.m * sizeof(double complex));
        trike_freq_ws *ws;
        assert_int_equal(trike_freq_ws_alloc(&ws, sys.n, sys.m, sys.p), TRIKE_OK);
        assert_int_equal(trike_freq_setup(&sys, ws), TRIKE_OK);
        trike_freq_set_tolerance(ws, rtol);
        char *modal = malloc((size_t)nw);
        for (int k = 0; k < nw; k++) {
            unsigned long before, after;
            trike_freq_counts(ws, &before, NULL);
            assert_int_equal(trike_freq_eval(ws, I * w[k], G + (size_t)k * sys.p * sys.m), TRIKE_OK);
            trike_freq_counts(ws, &after, NULL);
            modal[k] = after > before;
            n_modal += modal[k];
        }
        n_points += nw;
        struct fy_node *chs = ts_at(cs, "/channels");
        for (int q = 0; q < ts_count(chs); q++) {
            struct fy_node *ch = fy_node_sequence_get_by_index(chs, q);
            int out = (int)ts_num(ts_at(ch, "/output")), in = (int)ts_num(ts_at(ch, "/input"));
            struct fy_node *hx = ts_at(ch, "/H_exact"), *ho = ts_at(ch, "/H_octave");
            double hmax = 0.0;
            for (int k = 0; k < nw; k++)
                hmax = fmax(hmax, cabs(ts_complex(fy_node_sequence_get_by_index(hx, k))));
            for (int k = 0; k < nw; k++) {
                double complex ex = ts_complex(fy_node_sequence_get_by_index(hx, k));
                double complex oc = ts_complex(fy_node_sequence_get_by_index(ho, k));
                double complex got = G[(size_t)k * sys.p * sys.m + out + (size_t)in * sys.p];
                double scale = fmax(cabs(ex), 1e-12 * hmax);
                if (hmax == 0.0) { /* identically zero (loop_3): exactly zero */
                    assert_true(got == 0.0);
                    continue;
                }
                double e = cabs(got - ex) / scale, eo = cabs(oc - ex) / scale;
                double tol = fmax(10.0 * eo, 1e-13);
                if (!(e <= tol))
                    fail_msg("%s channel %d->%d w = %g: error %.3g > tol %.3g (Octave %.3g)",
                             name, in, out, w[k], e, tol, eo);
                if (modal[k]) {
                    double em = cabs(got - ex) / cabs(ex);
                    if (!(em <= rtol * (1.0 + 1e-3)))
                        fail_msg("%s channel %d->%d w = %g: modal error %.3g above its bound %.3g",
                                 name, in, out, w[k], em, rtol);
                    worst_modal = fmax(worst_modal, em);
                }
                worst_err = fmax(worst_err, e);
                if (eo > 0)
                    worst_ratio = fmax(worst_ratio, e / eo);
                better += e <= eo;
                points++;
            }
        }
        trike_freq_ws_free(ws);
        free(modal);
        free(G);
        free(w);
        trike_ss_free(&sys);
    }
    print_message("rtol %g: %ld points: worst error %.3g; trike at least as accurate as Octave "
                  "at %ld (%.1f%%); %.1f%% of frequencies by the modal path, worst error there "
                  "%.3g\n", rtol, points, worst_err, better, 100.0 * better / points,
                  100.0 * n_modal / n_points, worst_modal);
}

static void test_frequency_response(void **state)
{
    (void)state;
    check_frequency_response(TRIKE_FREQ_DEFAULT_RTOL);
}

static void test_frequency_response_strict(void **state)
{
    (void)state;
    check_frequency_response(1e-14);
}

static void test_frequency_response_hessenberg(void **state)
{
    (void)state;
    check_frequency_response(0.0);
}



static void test_transfer_functions(void **state)
{
    (void)state;
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    int nc = ts_count(cases), nzeros = 0, ncoef = 0;
    double worst_zero = 0.0, worst_coef = 0.0;
    for (int c = 0; c < nc; c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        char name[64];
        case_name(cs, name, sizeof name);
        trike_ss sys;
        load_case(cs, &sys);
        trike_tf_ws *ws;
        trike_tf tf;
        assert_int_equal(trike_tf_ws_alloc(&ws, sys.n, sys.m, sys.p), TRIKE_OK);
        assert_int_equal(trike_tf_alloc(&tf, sys.n), TRIKE_OK);
        struct fy_node *chs = ts_at(cs, "/channels");
        struct fy_node *wn = ts_at(cs, "/freqs_rad_s");
        for (int q = 0; q < ts_count(chs); q++) {
            struct fy_node *ch = fy_node_sequence_get_by_index(chs, q);
            int out = (int)ts_num(ts_at(ch, "/output")), in = (int)ts_num(ts_at(ch, "/input"));
            assert_int_equal(trike_tf_compute(&sys, in, out, &tf, ws), TRIKE_OK);
            if (!strcmp(name, "loop_3")) {
                assert_true(tf.identically_zero);
                assert_true(tf.dcgain == 0.0 && tf.gain == 0.0);
                continue;
            }
            /* zeros */
            struct fy_node *zn = ts_at(ch, "/zeros");
            int nz = ts_count(zn);
            if (!strcmp(name, "chain_n10") || !strcmp(name, "chain_n20"))
                nz = -1; /* see the header: no meaningful reference */
            if (!strcmp(name, "chain_n5")) {
                assert_int_equal(tf.nzeros, 4);
                double complex mean = 0.0, mean_oct = 0.0;
                double dev = 0.0, dev_oct = 0.0;
                for (int i = 0; i < 4; i++) {
                    mean += tf.zeros[i] / 4.0;
                    mean_oct += ts_complex(fy_node_sequence_get_by_index(zn, i)) / 4.0;
                    dev = fmax(dev, cabs(tf.zeros[i] + 1e4));
                    dev_oct = fmax(dev_oct, cabs(ts_complex(fy_node_sequence_get_by_index(zn, i)) + 1e4));
                }
                if (!(cabs(mean + 1e4) <= cabs(mean_oct + 1e4)) || !(dev <= dev_oct))
                    fail_msg("chain_n5: zero cluster mean %.17g%+gi, spread %g (Octave %g)",
                             creal(mean), cimag(mean), dev, dev_oct);
                print_message("chain_n5: 4-fold zero at -1e4: mean off by %.2g (Octave %.2g), "
                              "farthest off by %.2g (Octave %.2g), relative\n",
                              cabs(mean + 1e4) / 1e4, cabs(mean_oct + 1e4) / 1e4, dev / 1e4,
                              dev_oct / 1e4);
                nz = -1;
            }
            if (nz >= 0 && nz != tf.nzeros)
                fail_msg("%s %d->%d: %d zeros, Octave %d", name, in, out, tf.nzeros, nz);
            if (nz > 0) {
                double complex *ref = malloc((size_t)nz * sizeof *ref);
                for (int i = 0; i < nz; i++)
                    ref[i] = ts_complex(fy_node_sequence_get_by_index(zn, i));
                double e = ts_match_max_relerr(tf.zeros, ref, nz, 1e-300);
                if (!(e <= 1e-8))
                    fail_msg("%s %d->%d: zeros differ from Octave's by %.3g", name, in, out, e);
                worst_zero = fmax(worst_zero, e);
                nzeros += nz;
                free(ref);
            }
            /* DC gain */
            struct fy_node *dn = ts_at(ch, "/dcgain");
            double dref = ts_num(dn);
            if (tf.integrators > 0) {
                assert_true(isinf(tf.dcgain));
            } else if (!(fabs(tf.dcgain - dref) <= 1e-8 * fabs(dref) + 1e-300)) {
                fail_msg("%s %d->%d: dcgain %.17g, Octave %.17g", name, in, out, tf.dcgain, dref);
            }
            /* coefficients rebuilt into H(jw) */
            if (sys.n <= 12) {
                struct fy_node *hx = ts_at(ch, "/H_exact");
                double hmax = 0.0;
                for (int k = 0; k < ts_count(hx); k++)
                    hmax = fmax(hmax, cabs(ts_complex(fy_node_sequence_get_by_index(hx, k))));
                for (int k = 0; k < ts_count(hx); k++) {
                    double w = ts_num(fy_node_sequence_get_by_index(wn, k));
                    double complex ex = ts_complex(fy_node_sequence_get_by_index(hx, k));
                    double complex got = trike_tf_eval_coeffs(&tf, I * w);
                    double complex fac = tf.gain;
                    double kn = 1.0, kd = 1.0;
                    for (int i = 0; i < tf.nzeros; i++) {
                        kn *= (w + cabs(tf.zeros[i])) / cabs(I * w - tf.zeros[i]);
                        fac *= I * w - tf.zeros[i];
                    }
                    for (int i = 0; i < tf.npoles; i++) {
                        kd *= (w + cabs(tf.poles[i])) / cabs(I * w - tf.poles[i]);
                        fac /= I * w - tf.poles[i];
                    }
                    if (!(cabs(got - ex) <= 1e-6 * fmax(cabs(ex), 1e-12 * hmax)))
                        fail_msg("%s %d->%d: coefficients give H(j%g) = %g%+gi, exact %g%+gi",
                                 name, in, out, w, creal(got), cimag(got), creal(ex), cimag(ex));
                    double e = cabs(got - fac) / cabs(fac);
                    double tol = 8.0 * (sys.n + 1) * DBL_EPSILON * (kn + kd);
                    worst_coef = fmax(worst_coef, e / tol);
                    if (!(e <= tol))
                        fail_msg("%s %d->%d: coefficients give H(j%g) with error %.3g > %.3g",
                                 name, in, out, w, e, tol);
                }
                ncoef++;
            }
        }
        trike_tf_free(&tf);
        trike_tf_ws_free(ws);
        trike_ss_free(&sys);
    }
    print_message("%d zeros: worst relative difference from Octave %.3g; coefficients of %d "
                  "channels rebuild H with worst error/bound %.3g\n", nzeros, worst_zero, ncoef,
                  worst_coef);
}

/* H(s) = 1 / ((s^2 + 0.02 s + 1)(s^2 + 0.04 s + 4)(s^2 + 0.06 s + 9)) sampled at 6 points:
 * the exact continuous phase is -sum of atan2 terms, falling from 0 to -540 deg; with arg(H)
 * alone it would wrap twice. Also the integrator DC gain and the automatic grid. */
/* The modal path on systems it must handle or decline: a Jordan block (defective: no
 * eigenvector basis), a repeated but diagonalisable eigenvalue, and a high-frequency
 * roll-off of relative degree 3 where partial fractions cancel. Analytic H, every point
 * within max(1e-13 |H|, the bound) whichever path answered. */
static void test_modal_path_cases(void **state)
{
    (void)state;
    enum { NW = 200 };
    double w[NW];
    for (int k = 0; k < NW; k++)
        w[k] = pow(10.0, -3.0 + 7.0 * k / (NW - 1));
    for (int kind = 0; kind < 3; kind++) {
        trike_ss sys;
        const int n = 3;
        assert_int_equal(trike_ss_alloc(&sys, n, 1, 1, 0), TRIKE_OK);
        trike_mat_set_zero(&sys.A);
        trike_mat_set_zero(&sys.B);
        trike_mat_set_zero(&sys.C);
        if (kind == 0) { /* A = -I + N: H = 1/(s+1)^3 */
            for (int i = 0; i < n; i++)
                TRIKE_MAT_AT(sys.A, i, i) = -1.0;
            TRIKE_MAT_AT(sys.A, 0, 1) = TRIKE_MAT_AT(sys.A, 1, 2) = 1.0;
            TRIKE_MAT_AT(sys.B, 2, 0) = 1.0;
            TRIKE_MAT_AT(sys.C, 0, 0) = 1.0;
        } else if (kind == 1) { /* diag(-1, -1, -2): H = 3/(s+1) + 3/(s+2) */
            TRIKE_MAT_AT(sys.A, 0, 0) = TRIKE_MAT_AT(sys.A, 1, 1) = -1.0;
            TRIKE_MAT_AT(sys.A, 2, 2) = -2.0;
            for (int i = 0; i < n; i++) {
                TRIKE_MAT_AT(sys.B, i, 0) = 1.0;
                TRIKE_MAT_AT(sys.C, 0, i) = i + 1.0;
            }
        } else { /* companion form of 6/((s+1)(s+2)(s+3)) = 6/(s^3 + 6 s^2 + 11 s + 6) */
            TRIKE_MAT_AT(sys.A, 0, 1) = TRIKE_MAT_AT(sys.A, 1, 2) = 1.0;
            TRIKE_MAT_AT(sys.A, 2, 0) = -6.0;
            TRIKE_MAT_AT(sys.A, 2, 1) = -11.0;
            TRIKE_MAT_AT(sys.A, 2, 2) = -6.0;
            TRIKE_MAT_AT(sys.B, 2, 0) = 6.0;
            TRIKE_MAT_AT(sys.C, 0, 0) = 1.0;
        }
        trike_freq_ws *ws;
        assert_int_equal(trike_freq_ws_alloc(&ws, n, 1, 1), TRIKE_OK);
        assert_int_equal(trike_freq_setup(&sys, ws), TRIKE_OK);
        double worst = 0;
        for (int k = 0; k < NW; k++) {
            long double complex s = I * (long double)w[k], ex;
            if (kind == 0)
                ex = 1.0L / ((s + 1) * (s + 1) * (s + 1));
            else if (kind == 1)
                ex = 3.0L / (s + 1) + 3.0L / (s + 2);
            else
                ex = 6.0L / ((s + 1) * (s + 2) * (s + 3));
            double complex g;
            assert_int_equal(trike_freq_eval(ws, I * w[k], &g), TRIKE_OK);
            double e = (double)(cabsl(g - ex) / cabsl(ex));
            worst = fmax(worst, e);
            if (!(e <= TRIKE_FREQ_DEFAULT_RTOL))
                fail_msg("case %d w = %g: error %.3g", kind, w[k], e);
        }
        unsigned long nm, ns;
        trike_freq_counts(ws, &nm, &ns);
        print_message("case %d: %lu points modal, %lu solved, worst error %.3g\n", kind, nm, ns, worst);
        if (kind == 0)
            assert_true(nm == 0); /* no eigenvector basis: never the modal path */
        if (kind == 1)
            assert_true(nm > NW / 2); /* an exactly repeated eigenvalue is no obstacle */
        trike_freq_ws_free(ws);
        trike_ss_free(&sys);
    }
}

/* Minimal realizations (theory.md 5.1): a block-diagonal system whose second block the input
   cannot reach (case 0), the output cannot see (1), or both (2: an uncontrollable and an
   unobservable block), mixed by a pseudo-random orthogonal similarity; the hidden blocks'
   eigenvalues are removed and listed, the visible block's are the poles, the zeros and the
   gain those of the visible block's transfer function, and --full gives back all poles */
static void test_minimal_realization(void **state)
{
    (void)state;
    /* the visible block: H1 = (s + 3) / ((s + 1)(s^2 + 0.4 s + 4)), companion form */
    const double a1[3][3] = {{-1.4, -4.4, -4.0}, {1, 0, 0}, {0, 1, 0}}, b1[3] = {1, 0, 0}, c1[3] = {0, 1, 3};
    const double complex p1[3] = {-1.0, -0.2 + 1.98997487421324i, -0.2 - 1.98997487421324i};
    /* hidden blocks: eigenvalues -7 +- 2i and -0.5 (a lightly damped one at 3i - 0.01) */
    const double a2[3][3] = {{-7, 2, 0}, {-2, -7, 0}, {0, 0, -0.5}};
    const double a3[2][2] = {{-0.01, 3}, {-3, -0.01}};
    for (int kind = 0; kind < 3; kind++) {
        const int n = kind == 2 ? 8 : 6;
        double D[64] = {0}, bd[8] = {0}, cd[8] = {0};
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                D[i + j * n] = a1[i][j];
                D[(3 + i) + (3 + j) * n] = a2[i][j];
            }
            bd[i] = b1[i];
            cd[i] = c1[i];
            bd[3 + i] = kind == 1 ? 1.0 + i : 0.0; /* kind 1: reachable but unseen */
            cd[3 + i] = kind == 0 ? 2.0 - i : 0.0; /* kind 0: seen but unreachable */
        }
        if (kind == 2) { /* an unobservable block too: reached, unseen */
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++)
                    D[(6 + i) + (6 + j) * n] = a3[i][j];
            bd[6] = 1.0;
            bd[7] = -1.0;
        }
        trike_ss sys;
        ts_mixed_ss(n, 11u + (unsigned)kind, D, bd, cd, &sys);
        trike_tf_ws *ws;
        trike_tf tf;
        assert_int_equal(trike_tf_ws_alloc(&ws, n, 1, 1), TRIKE_OK);
        assert_int_equal(trike_tf_alloc(&tf, n), TRIKE_OK);
        assert_int_equal(trike_tf_compute(&sys, 0, 0, &tf, ws), TRIKE_OK);
        assert_true(tf.minimal);
        if (tf.npoles != 3)
            fail_msg("kind %d: %d poles, %d removed", kind, tf.npoles, tf.nremoved);
        assert_int_equal(tf.nremoved, n - 3);
        double e = ts_match_max_relerr(tf.poles, p1, 3, 1.0);
        if (!(e <= 1e-13))
            fail_msg("kind %d: poles off by %.3g", kind, e);
        assert_int_equal(tf.nzeros, 1);
        assert_true(cabs(tf.zeros[0] + 3.0) <= 1e-13 * 3.0);
        assert_true(fabs(tf.gain - 1.0) <= 1e-13);
        double complex hidden[5] = {-7 + 2 * I, -7 - 2 * I, -0.5, -0.01 + 3 * I, -0.01 - 3 * I};
        e = ts_match_max_relerr(tf.removed, hidden, n - 3, 1.0);
        if (!(e <= 1e-12))
            fail_msg("kind %d: removed modes off by %.3g", kind, e);
        trike_tf_ws_set_full(ws, 1);
        assert_int_equal(trike_tf_compute(&sys, 0, 0, &tf, ws), TRIKE_OK);
        assert_int_equal(tf.npoles, n);
        assert_int_equal(tf.nremoved, 0);
        assert_false(tf.minimal);
        trike_tf_free(&tf);
        trike_tf_ws_free(ws);
        trike_ss_free(&sys);
    }
}

/* the N - 1 zeros of a chain at -k/c (N = 5, 10, 20): N masses of 1 kg, springs k = 1e4 N/m (the first to the
   ground), dampers c = 1e-4 k (proportional), force on the first mass, position of the last;
   its zeros are (c s + k)^(N - 1): an (N - 1)-fold cluster at -1e4. Against the exact value
   (within 1 %) and against plain QZ (dggev, no deflation) on the balanced pencil run here: as
   many zeros near -1e4 and none less accurate */
static void test_chain_zeros(void **state)
{
    (void)state;
    const int sizes[3] = {5, 10, 20};
    for (int q = 0; q < 3; q++) {
        const int N = sizes[q], n = 2 * N, K = n + 1;
        trike_ss sys;
        assert_int_equal(trike_ss_alloc(&sys, n, 1, 1, 0), TRIKE_OK);
        for (int i = 0; i < N; i++) {
            TRIKE_MAT_AT(sys.A, i, N + i) = 1.0;
            for (int j = 0; j < N; j++) {
                double kij = i == j ? (i < N - 1 ? 2e4 : 1e4) : (abs(i - j) == 1 ? -1e4 : 0.0);
                TRIKE_MAT_AT(sys.A, N + i, j) = -kij;
                TRIKE_MAT_AT(sys.A, N + i, N + j) = -1e-4 * kij;
            }
        }
        TRIKE_MAT_AT(sys.B, N, 0) = 1.0;
        TRIKE_MAT_AT(sys.C, 0, N - 1) = 1.0;
        trike_tf_ws *ws;
        trike_tf tf;
        assert_int_equal(trike_tf_ws_alloc(&ws, n, 1, 1), TRIKE_OK);
        assert_int_equal(trike_tf_alloc(&tf, n), TRIKE_OK);
        assert_int_equal(trike_tf_compute(&sys, 0, 0, &tf, ws), TRIKE_OK);
        int near = 0;
        double worst = 0.0;
        for (int i = 0; i < tf.nzeros; i++)
            if (cabs(tf.zeros[i] + 1e4) < 0.05e4) {
                near++;
                worst = fmax(worst, cabs(tf.zeros[i] + 1e4) / 1e4);
            }
        /* plain QZ on the pencil balanced by dgebal */
        double *S = calloc((size_t)K * K, sizeof *S), *T = calloc((size_t)K * K, sizeof *T);
        double *ar = malloc(K * sizeof *ar), *ai = malloc(K * sizeof *ai), *be = malloc(K * sizeof *be);
        double *sc = malloc(K * sizeof *sc), dummy = 0.0;
        for (int j = 0; j < n; j++) {
            for (int i = 0; i < n; i++)
                S[i + (size_t)j * K] = TRIKE_MAT_AT(sys.A, i, j);
            S[j + (size_t)n * K] = TRIKE_MAT_AT(sys.B, j, 0);
            S[n + (size_t)j * K] = TRIKE_MAT_AT(sys.C, 0, j);
            T[j + (size_t)j * K] = 1.0;
        }
        lapack_int ilo, ihi;
        assert_int_equal(LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', K, S, K, &ilo, &ihi, sc), 0);
        assert_int_equal(LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', K, S, K, T, K, ar, ai, be, &dummy, 1, &dummy, 1), 0);
        int near_qz = 0;
        double worst_qz = 0.0;
        for (int i = 0; i < K; i++) {
            if (be[i] == 0.0)
                continue;
            double complex zq = (ar[i] + I * ai[i]) / be[i];
            if (cabs(zq + 1e4) < 0.05e4) {
                near_qz++;
                worst_qz = fmax(worst_qz, cabs(zq + 1e4) / 1e4);
            }
        }
        print_message("chain of %d: %d zeros near -1e4, worst %.2g relative (plain QZ: %d, %.2g)\n", N, near, worst,
                      near_qz, worst_qz);
        if (near != N - 1 || near < near_qz || !(worst <= 1e-2) || !(worst <= worst_qz * (1 + 1e-6)))
            fail_msg("chain of %d: %d zeros near -1e4, worst %.3g (plain QZ %d, %.3g)", N, near, worst, near_qz,
                     worst_qz);
        free(S);
        free(T);
        free(ar);
        free(ai);
        free(be);
        free(sc);
        trike_tf_free(&tf);
        trike_tf_ws_free(ws);
        trike_ss_free(&sys);
    }
}

static void test_bode_phase(void **state)
{
    (void)state;
    const double wn[3] = {1.0, 2.0, 3.0}, z2[3] = {0.02, 0.04, 0.06};
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 6, 1, 1, 0), TRIKE_OK);
    /* three oscillators in series: x_{2k}' = x_{2k+1}, x_{2k+1}' = -wn^2 x_{2k} - 2 zeta wn x_{2k+1} + (input) */
    for (int k = 0; k < 3; k++) {
        TRIKE_MAT_AT(sys.A, 2 * k, 2 * k + 1) = 1.0;
        TRIKE_MAT_AT(sys.A, 2 * k + 1, 2 * k) = -wn[k] * wn[k];
        TRIKE_MAT_AT(sys.A, 2 * k + 1, 2 * k + 1) = -z2[k];
        if (k > 0)
            TRIKE_MAT_AT(sys.A, 2 * k + 1, 2 * (k - 1)) = 1.0; /* driven by the previous position */
    }
    TRIKE_MAT_AT(sys.B, 1, 0) = 1.0;
    TRIKE_MAT_AT(sys.C, 0, 4) = 1.0;
    trike_tf_ws *ws;
    trike_tf tf;
    trike_freq_ws *fw;
    trike_bode b;
    assert_int_equal(trike_tf_ws_alloc(&ws, 6, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf, 6), TRIKE_OK);
    assert_int_equal(trike_freq_ws_alloc(&fw, 6, 1, 1), TRIKE_OK);
    assert_int_equal(trike_bode_alloc(&b, 400, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_compute(&sys, 0, 0, &tf, ws), TRIKE_OK);
    assert_int_equal(tf.nzeros, 0);
    assert_true(fabs(tf.gain - 1.0) <= 64 * DBL_EPSILON);
    assert_true(fabs(tf.dcgain - 1.0 / 36.0) <= 64 * DBL_EPSILON / 36.0);
    assert_int_equal(trike_freq_setup(&sys, fw), TRIKE_OK);
    const double w[6] = {0.5, 1.5, 2.5, 3.5, 10.0, 100.0};
    assert_int_equal(trike_bode_compute(&tf, fw, w, 6, &b), TRIKE_OK);
    for (int k = 0; k < 6; k++) {
        double exact = 0.0;
        for (int q = 0; q < 3; q++)
            exact -= atan2(z2[q] * w[k], wn[q] * wn[q] - w[k] * w[k]);
        exact *= 180.0 / M_PI;
        assert_true(fabs(b.phase_deg[k] - exact) <= 1e-12 * 540.0);
        double mag = 1.0;
        for (int q = 0; q < 3; q++)
            mag /= cabs(wn[q] * wn[q] - w[k] * w[k] + I * z2[q] * w[k]);
        assert_true(fabs(b.mag[k] - mag) <= 1e-14 * mag * 10);
    }
    assert_true(b.phase_deg[5] < -530.0);
    /* automatic grid: a decade below the slowest pole to a decade above the fastest */
    double g[400];
    trike_tf_auto_grid(&tf, g, 400);
    assert_true(fabs(g[0] - 0.1) <= 1e-12 && fabs(g[399] - 30.0) <= 1e-10);
    /* an integrator: 1 / (s (s + 2)) has dcgain +inf; -1 / (s (s + 2)) has -inf */
    trike_ss in;
    assert_int_equal(trike_ss_alloc(&in, 2, 1, 1, 0), TRIKE_OK);
    TRIKE_MAT_AT(in.A, 0, 1) = 1.0;
    TRIKE_MAT_AT(in.A, 1, 1) = -2.0;
    TRIKE_MAT_AT(in.B, 1, 0) = 1.0;
    TRIKE_MAT_AT(in.C, 0, 0) = 1.0;
    trike_tf_ws *ws2;
    trike_tf tf2;
    assert_int_equal(trike_tf_ws_alloc(&ws2, 2, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf2, 2), TRIKE_OK);
    assert_int_equal(trike_tf_compute(&in, 0, 0, &tf2, ws2), TRIKE_OK);
    assert_int_equal(tf2.integrators, 1);
    assert_true(isinf(tf2.dcgain) && tf2.dcgain > 0);
    TRIKE_MAT_AT(in.C, 0, 0) = -1.0;
    assert_int_equal(trike_tf_compute(&in, 0, 0, &tf2, ws2), TRIKE_OK);
    assert_true(isinf(tf2.dcgain) && tf2.dcgain < 0);
    trike_tf_free(&tf2);
    trike_tf_ws_free(ws2);
    trike_ss_free(&in);
    trike_bode_free(&b);
    trike_freq_ws_free(fw);
    trike_tf_free(&tf);
    trike_tf_ws_free(ws);
    trike_ss_free(&sys);
}

/* Bode phase of H = (s^2 - 2 s + 101) / (s + 1)^3, whose zeros 1 +- 10i lie in the right
 * half-plane: the zero pair turns the phase continuously from 0 to -180 deg (its value at jw,
 * 101 - w^2 - 2jw, has a negative imaginary part for every w > 0), so the phase falls from 0
 * to -450 deg with no jump where w passes 10. Checked on a grid fine enough for the points to
 * chain and on one coarse enough that each is placed on its own. */
static void test_phase_rhp_zeros(void **state)
{
    (void)state;
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 3, 1, 1, 0), TRIKE_OK);
    TRIKE_MAT_AT(sys.A, 0, 1) = TRIKE_MAT_AT(sys.A, 1, 2) = 1.0; /* controllable canonical form */
    TRIKE_MAT_AT(sys.A, 2, 0) = -1.0;
    TRIKE_MAT_AT(sys.A, 2, 1) = TRIKE_MAT_AT(sys.A, 2, 2) = -3.0;
    TRIKE_MAT_AT(sys.B, 2, 0) = 1.0;
    TRIKE_MAT_AT(sys.C, 0, 0) = 101.0;
    TRIKE_MAT_AT(sys.C, 0, 1) = -2.0;
    TRIKE_MAT_AT(sys.C, 0, 2) = 1.0;
    trike_tf_ws *tw;
    trike_tf tf;
    trike_freq_ws *fw;
    assert_int_equal(trike_tf_ws_alloc(&tw, 3, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf, 3), TRIKE_OK);
    assert_int_equal(trike_tf_compute(&sys, 0, 0, &tf, tw), TRIKE_OK);
    assert_int_equal(trike_freq_ws_alloc(&fw, 3, 1, 1), TRIKE_OK);
    assert_int_equal(trike_freq_setup(&sys, fw), TRIKE_OK);
    for (int g = 0; g < 2; g++) {
        const int nw = g ? 7 : 3001;
        double *w = malloc(nw * sizeof *w);
        for (int k = 0; k < nw; k++)
            w[k] = pow(10.0, -1.0 + 4.0 * k / (nw - 1));
        trike_bode b;
        assert_int_equal(trike_bode_alloc(&b, nw, 1, 1), TRIKE_OK);
        assert_int_equal(trike_bode_compute(&tf, fw, w, nw, &b), TRIKE_OK);
        for (int k = 0; k < nw; k++) {
            /* the closed form: -arg of (jw + 1)^3 and the zero pair's continuous turn */
            const double zp = atan2(-2.0 * w[k], 101.0 - w[k] * w[k]); /* in (-pi, 0) */
            const double want = (zp - 3.0 * atan(w[k])) * 180.0 / M_PI;
            if (!(fabs(b.phase_deg[k] - want) <= 1e-9 * 450.0))
                fail_msg("%d points, w = %g: phase %.12g, expected %.12g", nw, w[k], b.phase_deg[k], want);
            assert_true(fabs(trike_tf_phase_deg(&tf, w[k], b.h[k]) - b.phase_deg[k]) <= 1e-9 * 450.0);
        }
        trike_bode_free(&b);
        free(w);
    }
    trike_freq_ws_free(fw);
    trike_tf_free(&tf);
    trike_tf_ws_free(tw);
    trike_ss_free(&sys);
}

/* The transfer function's factored form against the channel's frequency response on every
 * channel of the default vehicle (7 x 15), at j|lambda| for each eigenvalue of A and a decade
 * either side: a minimal realization that drops a mode the channel does see (the
 * steer-displaced load lets tyre_force_front see the wobble; road_rear_left -> tyre_force_front
 * was off by a factor of 3 at 32 rad/s) must not be used. */
static void test_tf_matches_response(void **state)
{
    (void)state;
    trike_model *m;
    trike_eval *ev;
    const trike_ss *sys = ts_default_at(8.33, &m, &ev);
    const int n = sys->n;
    trike_tf_ws *tw;
    trike_tf tf;
    trike_freq_ws *fw;
    assert_int_equal(trike_tf_ws_alloc(&tw, n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf, n), TRIKE_OK);
    assert_int_equal(trike_freq_ws_alloc(&fw, n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    trike_modes modes;
    trike_modal_ws *mw;
    assert_int_equal(trike_modes_alloc(&modes, n, n), TRIKE_OK);
    assert_int_equal(trike_modal_ws_alloc(&mw, n), TRIKE_OK);
    assert_int_equal(trike_modal(&sys->A, TRIKE_MODAL_VALUES_ONLY, &modes, mw), TRIKE_OK);
    double complex *G = malloc((size_t)sys->m * sys->p * sizeof *G);
    for (int in = 0; in < sys->m; in++)
        for (int out = 0; out < sys->p; out++) {
            assert_int_equal(trike_tf_compute(sys, in, out, &tf, tw), TRIKE_OK);
            if (tf.identically_zero)
                continue;
            double gap = 0.0, scale = 0.0;
            for (int pass = 0; pass < 2; pass++)
                for (int k = 0; k < modes.count; k++)
                    for (int dec = -1; dec <= 1; dec++) {
                        const double complex s = I * cabs(modes.mode[k].eigenvalue) * pow(10.0, dec);
                        assert_int_equal(trike_freq_eval(fw, s, G), TRIKE_OK);
                        const double complex h = G[out + (size_t)in * sys->p];
                        if (pass == 0) {
                            scale = fmax(scale, cabs(h));
                            continue;
                        }
                        double complex f = tf.gain;
                        for (int q = 0; q < tf.nzeros; q++)
                            f *= s - tf.zeros[q];
                        for (int q = 0; q < tf.npoles; q++)
                            f /= s - tf.poles[q];
                        gap = fmax(gap, cabs(f - h));
                    }
            /* either the form reproduces H, or the result says it does not (tf.fit measures
               the same gap); the channel whose reduction lost the wobble must reproduce it */
            if (!(gap <= 1e-6 * scale) && !(tf.fit > 1e-6))
                fail_msg("%s -> %s: the factored form misses H by %.3g of its size (%d poles), fit %.3g",
                         sys->inputs.name[in], sys->outputs.name[out], gap / scale, tf.npoles, tf.fit);
            assert_true(fabs(tf.fit - gap / scale) <= 1e-3 * gap / scale + 1e-15);
            if (in == trike_names_find(&sys->inputs, "road_rear_left") &&
                out == trike_names_find(&sys->outputs, "tyre_force_front"))
                assert_true(gap <= 1e-6 * scale && !tf.minimal);
        }
    free(G);
    trike_modal_ws_free(mw);
    trike_modes_free(&modes);
    trike_freq_ws_free(fw);
    trike_tf_free(&tf);
    trike_tf_ws_free(tw);
    trike_eval_free(ev);
    trike_model_free(m);
}

/* A long grid a block at a time (trike_bode_compute_range, trike_io_write_bode_source: issue
 * 29 item 17): the blocks' numbers are the whole grid's bit for bit, phase included (a channel
 * of the default vehicle with enough roots that the phase is chained within its segments),
 * and the writers give the same bytes from blocks as from the stored responses in every
 * format, asking for each block once per pass as documented. */
typedef struct {
    const trike_tf *tf;
    trike_freq_ws *fw;
    const double *w;
    int nw, fills;
} block_src;

static int fill_block(void *ctx, int r, int k0, int k1, trike_bode *blk)
{
    (void)r;
    block_src *b = ctx;
    b->fills++;
    return trike_bode_compute_range(b->tf, b->fw, b->w, b->nw, k0, k1, blk);
}

static void test_bode_blocks(void **state)
{
    (void)state;
    trike_model *m;
    trike_eval *ev;
    const trike_ss *sys = ts_default_at(8.33, &m, &ev);
    const int n = sys->n, nw = 2 * TRIKE_BODE_BLOCK + 1234;
    trike_tf_ws *tw;
    trike_tf tf;
    trike_freq_ws *fw;
    trike_ss siso;
    assert_int_equal(trike_tf_ws_alloc(&tw, n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_tf_alloc(&tf, n), TRIKE_OK);
    assert_int_equal(trike_ss_alloc(&siso, n, 1, 1, 0), TRIKE_OK);
    assert_int_equal(trike_freq_ws_alloc(&fw, n, 1, 1), TRIKE_OK);
    assert_int_equal(trike_tf_compute(sys, 0, 0, &tf, tw), TRIKE_OK);
    assert_true(tf.npoles + tf.nzeros >= 8);
    assert_int_equal(trike_ss_channel(sys, 0, 0, &siso), TRIKE_OK);
    assert_int_equal(trike_freq_setup(&siso, fw), TRIKE_OK);
    double *w = malloc(nw * sizeof *w);
    for (int k = 0; k < nw; k++)
        w[k] = pow(10.0, -2.0 + 5.0 * k / (nw - 1));
    trike_bode full[2], blk;
    for (int r = 0; r < 2; r++) {
        assert_int_equal(trike_bode_alloc(&full[r], nw, 1, 1), TRIKE_OK);
        assert_int_equal(trike_bode_compute(&tf, fw, w, nw, &full[r]), TRIKE_OK);
    }
    assert_int_equal(trike_bode_alloc(&blk, 2 * TRIKE_BODE_BLOCK + 7, 1, 1), TRIKE_OK);
    for (int k0 = 0; k0 < nw; k0 += TRIKE_BODE_BLOCK) {
        const int k1 = nw - k0 < TRIKE_BODE_BLOCK ? nw : k0 + TRIKE_BODE_BLOCK;
        assert_int_equal(trike_bode_compute_range(&tf, fw, w, nw, k0, k1, &blk), TRIKE_OK);
        assert_int_equal(blk.nw, k1 - k0);
        const size_t len = (size_t)(k1 - k0) * sizeof(double);
        assert_memory_equal(blk.w, full[0].w + k0, len);
        assert_memory_equal(blk.h, full[0].h + k0, 2 * len);
        assert_memory_equal(blk.mag_db, full[0].mag_db + k0, len);
        assert_memory_equal(blk.phase_deg, full[0].phase_deg + k0, len);
    }
    assert_int_equal(trike_bode_compute_range(&tf, fw, w, nw, 32, 64, &blk), TRIKE_EDIM);
    assert_int_equal(trike_bode_compute_range(&tf, fw, w, nw, 0, 100, &blk), TRIKE_EDIM); /* ends mid-block */
    assert_int_equal(trike_bode_compute_range(&tf, fw, w, nw, 0, nw, &blk), TRIKE_EDIM);

    const trike_channel_info ch[2] = {{4.0, "in", "out", "m", "", "", NULL}, {8.0, "in", "out", "m", "", "", NULL}};
    /* the fills per response: CSV one pass, text and Markdown two, JSON five; 3 blocks a pass */
    static const int passes[4] = {1, 2, 2, 5};
    static const trike_format fmts[4] = {TRIKE_FORMAT_CSV, TRIKE_FORMAT_TABLE, TRIKE_FORMAT_MD, TRIKE_FORMAT_JSON};
    for (int f = 0; f < 4; f++)
        for (int cap = 0; cap < 2; cap++) {
            char *a = NULL, *b = NULL;
            size_t na = 0, nb = 0;
            FILE *fa = open_memstream(&a, &na), *fb = open_memstream(&b, &nb);
            assert_int_equal(trike_io_write_bodes(full, ch, 2, fmts[f], fa), TRIKE_OK);
            block_src bs = {&tf, fw, w, nw, 0};
            trike_bode small;
            /* blocks of one TRIKE_BODE_BLOCK, and of a storage of 2 blocks and 7 points
               (rounded down to 2 blocks) */
            assert_int_equal(trike_bode_alloc(&small, cap ? 2 * TRIKE_BODE_BLOCK + 7 : TRIKE_BODE_BLOCK, 1, 1), TRIKE_OK);
            const trike_bode_source src = {2, nw, w, ch, &small, fill_block, &bs};
            assert_int_equal(trike_io_write_bode_source(&src, fmts[f], fb), TRIKE_OK);
            fclose(fa);
            fclose(fb);
            if (na != nb || memcmp(a, b, na))
                fail_msg("format %d, storage %d: the blocks' output differs from the stored responses'", f, small.cap);
            const int per_pass = cap ? 2 : 3;
            if (bs.fills != 2 * passes[f] * per_pass)
                fail_msg("format %d, storage %d: %d fills, expected %d", f, small.cap, bs.fills, 2 * passes[f] * per_pass);
            trike_bode_free(&small);
            free(a);
            free(b);
        }
    /* a storage holding the grid: one fill per response whatever the format */
    for (int f = 0; f < 4; f++) {
        char *a = NULL;
        size_t na = 0;
        FILE *fa = open_memstream(&a, &na);
        block_src bs = {&tf, fw, w, nw, 0};
        trike_bode big;
        assert_int_equal(trike_bode_alloc(&big, nw, 1, 1), TRIKE_OK);
        const trike_bode_source src = {2, nw, w, ch, &big, fill_block, &bs};
        assert_int_equal(trike_io_write_bode_source(&src, fmts[f], fa), TRIKE_OK);
        fclose(fa);
        assert_int_equal(bs.fills, 2);
        trike_bode_free(&big);
        free(a);
    }
    trike_bode_free(&blk);
    for (int r = 0; r < 2; r++)
        trike_bode_free(&full[r]);
    free(w);
    trike_freq_ws_free(fw);
    trike_ss_free(&siso);
    trike_tf_free(&tf);
    trike_tf_ws_free(tw);
    trike_eval_free(ev);
    trike_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phase_rhp_zeros),
        cmocka_unit_test(test_tf_matches_response),
        cmocka_unit_test(test_frequency_response),
        cmocka_unit_test(test_frequency_response_strict),
        cmocka_unit_test(test_frequency_response_hessenberg),
        cmocka_unit_test(test_modal_path_cases),
        cmocka_unit_test(test_transfer_functions),
        cmocka_unit_test(test_bode_phase),
        cmocka_unit_test(test_bode_blocks),
        cmocka_unit_test(test_minimal_realization),
        cmocka_unit_test(test_chain_zeros),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
