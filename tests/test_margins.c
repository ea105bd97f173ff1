/* Stability margins against Octave (statespace-octave.json: every channel whose system is
 * the one Octave analysed) and published values (margins-golden.json), a loop with several
 * gain crossovers, and a dense-grid cross-check that no crossing is missed.
 *
 * Octave's conventions are documented in trike/margin.h (its pm in (0, 360] is compared in
 * (-180, 180]); where Octave reports pm = 180 for
 * "no gain crossover" trike reports none (has_pm = 0, pm = inf), as MATLAB does. gm, pm and
 * the crossover frequencies must agree to 1e-8 relative: Octave finds crossings as roots of
 * polynomials built from transfer-function coefficients, which for large n (rss_n48) is off
 * by 1e-7. Where the two differ by more than 1e-8 the definition decides: the crossing
 * equation (|L(jw)| = 1, or Im L(jw) / |L(jw)| = 0) is evaluated at both frequencies with the
 * frequency response (itself checked against H_exact in test_freq), and trike's residual
 * must be below 1e-12 and ten times smaller than Octave's. (mpmath at 40 digits confirms
 * for rss_n48_p1_m1: Im L = 1e-15 at trike's w_pc, 3.8e-7 at Octave's.) Where Octave reports
 * a crossing that is none (chain_n20: "pm = 0.0234 at 30.96 rad/s", where |L| = 3.2e-4),
 * trike must report none, and the dense-grid cross-check confirms that nothing is missed.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

static void check_rel(const char *what, const char *name, double got, double ref, double tol)
{
    if (!(fabs(got - ref) <= tol * fabs(ref)))
        fail_msg("%s: %s = %.17g, reference %.17g (tolerance %.1e relative)", name, what, got,
                 ref, tol);
}

static double residual(const trike_ss *sys, int in, int out, int phase, double w)
{
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    double complex *G = malloc((size_t)sys->p * sys->m * sizeof *G);
    assert_int_equal(trike_freq_eval(fw, I * w, G), TRIKE_OK);
    double complex h = G[out + (size_t)in * sys->p];
    free(G);
    trike_freq_ws_free(fw);
    return phase ? fabs(cimag(h)) / cabs(h) : fabs(cabs(h) - 1.0);
}

static int outdone;

/* a gain margin in a limit (w = 0 or inf; Octave's margin does not look there): L(0), or the
   feed-through d, is real and negative and the margin is its inverse */
static void check_limit(const char *label, const trike_ss *sys, int in, int out, double gm, double w)
{
    double complex h0 = TRIKE_MAT_AT(sys->D, out, in);
    if (w == 0.0) {
        trike_freq_ws *fw;
        assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
        assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
        double complex *G = malloc((size_t)sys->p * sys->m * sizeof *G);
        assert_int_equal(trike_freq_eval(fw, 0.0, G), TRIKE_OK);
        h0 = G[out + (size_t)in * sys->p];
        free(G);
        trike_freq_ws_free(fw);
    }
    if (!(creal(h0) < 0.0 && fabs(gm * fabs(creal(h0)) - 1.0) <= 1e-12))
        fail_msg("%s: gm %.17g at w = %g, L there %.17g", label, gm, w, creal(h0));
}

/* got/ref at frequencies wg/wr: agree to 1e-8, or trike is exact where Octave is not */
static void check_crossing(const char *what, const char *label, const trike_ss *sys, int in,
                           int out, int phase, double got, double ref, double wg, double wr)
{
    if (fabs(got - ref) <= 1e-8 * fabs(ref) && fabs(wg - wr) <= 1e-8 * wr)
        return;
    double rg = residual(sys, in, out, phase, wg), rr = residual(sys, in, out, phase, wr);
    if (!(rg <= 1e-12 && rg * 10.0 <= rr))
        fail_msg("%s: %s = %.17g at w = %.17g, Octave %.17g at %.17g; residuals %.3g / %.3g",
                 label, what, got, wg, ref, wr, rg, rr);
    outdone++;
}

/* Octave's margin is one crossing of trike's list (every crossing is there); the headlines
 * are picked as MATLAB's margin picks (issue 25), which can differ from Octave's where there
 * are several: the listed crossing nearest Octave's frequency is checked against it, and the
 * headline against the rule on the whole list. */
static int picked_otherwise;

static void check_listed(const char *what, const char *label, const trike_ss *sys, int in, int out,
                         const trike_margins *mg, int phase, double ref, double wr)
{
    const trike_crossing_kind kind = phase ? TRIKE_CROSS_PHASE : TRIKE_CROSS_GAIN;
    int near = -1;
    for (int i = 0; i < mg->ncross; i++)
        if (mg->cross[i].kind == kind && isfinite(mg->cross[i].w) && mg->cross[i].w > 0 &&
            (near < 0 || fabs(mg->cross[i].w - wr) < fabs(mg->cross[near].w - wr)))
            near = i;
    if (near < 0)
        fail_msg("%s: no %s crossing where Octave has %.17g at %.17g", label, what, ref, wr);
    check_crossing(what, label, sys, in, out, phase, mg->cross[near].margin, ref, mg->cross[near].w, wr);
    if (mg->cross[near].w != (phase ? mg->w_pc : mg->w_gc))
        picked_otherwise++; /* MATLAB's headline is another crossing than Octave's */
    for (int i = 0; i < mg->ncross; i++) { /* MATLAB's minimum margins */
        const trike_crossing *x = &mg->cross[i];
        if (x->kind != kind || (phase && !(isfinite(x->margin) && x->margin > 0)))
            continue;
        const double head = phase ? fabs(log(mg->gm)) : fabs(mg->pm_deg), this = phase ? fabs(log(x->margin)) : fabs(x->margin);
        if (!(head <= this))
            fail_msg("%s: the %s headline %.17g is farther from the edge than the crossing %.17g at %g", label, what,
                     phase ? mg->gm : mg->pm_deg, x->margin, x->w);
    }
}

static void ss_from_json(struct fy_node *cs, trike_ss *sys)
{
    trike_mat M[4];
    const char *k[4] = {"/A", "/B", "/C", "/D"};
    for (int i = 0; i < 4; i++)
        ts_matrix(ts_at(cs, k[i]), &M[i]);
    assert_int_equal(trike_ss_alloc(sys, M[0].rows, M[1].cols, M[2].rows, 0), TRIKE_OK);
    trike_mat_copy(&M[0], &sys->A);
    trike_mat_copy(&M[1], &sys->B);
    trike_mat_copy(&M[2], &sys->C);
    trike_mat_copy(&M[3], &sys->D);
    for (int i = 0; i < 4; i++)
        trike_mat_free(&M[i]);
}

/* every crossing seen on a dense grid must be among those found */
static void grid_crosscheck(const trike_ss *sys, int in, int out, const trike_margins *mg,
                            const char *name)
{
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, sys->n, sys->m, sys->p), TRIKE_OK);
    assert_int_equal(trike_freq_setup(sys, fw), TRIKE_OK);
    trike_freq_set_refinement(fw, 0); /* sign changes only: the unrefined response suffices */
    const int N = 6000;
    double complex *G = malloc((size_t)sys->p * sys->m * sizeof *G);
    double complex *h = malloc((size_t)N * sizeof *h);
    double *w = malloc((size_t)N * sizeof *w);
    double big = 0.0; /* the response's peak: its rounding level is ~1e-13 of it */
    for (int k = 0; k < N; k++) {
        w[k] = pow(10.0, -3.0 + 7.0 * k / (N - 1));
        h[k] = trike_freq_eval(fw, I * w[k], G) == TRIKE_OK ? G[out + (size_t)in * sys->p] : NAN;
        if (isfinite(cabs(h[k])))
            big = fmax(big, cabs(h[k]));
    }
    for (int k = 1; k < N; k++) {
        if (!isfinite(cabs(h[k])) || !isfinite(cabs(h[k - 1])))
            continue;
        int gain = (cabs(h[k]) - 1.0) * (cabs(h[k - 1]) - 1.0) < 0;
        int phase = cimag(h[k]) * cimag(h[k - 1]) < 0 && creal(h[k]) < 0 && creal(h[k - 1]) < 0 &&
                    cabs(h[k]) > 1e-12 * big;
        for (int kind = 0; kind < 2; kind++) {
            if (!(kind == 0 ? gain : phase))
                continue;
            int found = 0;
            for (int i = 0; i < mg->ncross; i++)
                found |= (int)mg->cross[i].kind == kind && mg->cross[i].w >= w[k - 1] * (1 - 1e-9) &&
                         mg->cross[i].w <= w[k] * (1 + 1e-9);
            if (!found)
                fail_msg("%s: the grid sees a %s crossing in [%g, %g] that was not found", name,
                         kind ? "phase" : "gain", w[k - 1], w[k]);
        }
    }
    free(h);
    free(w);
    free(G);
    trike_freq_ws_free(fw);
}

static void test_octave_cases(void **state)
{
    (void)state;
    struct fy_document *doc = ts_load("statespace-octave.json");
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    int checked = 0;
    for (int c = 0; c < ts_count(cases); c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        size_t len;
        const char *nm = fy_node_get_scalar(ts_at(cs, "/name"), &len);
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)len, nm);
        if (!strcmp(name, "loop_3"))
            continue; /* its stored C is zero: not the system Octave analysed (tests/data/README.md) */
        trike_ss sys;
        ss_from_json(cs, &sys);
        trike_margins_ws *ws;
        trike_margins mg;
        assert_int_equal(trike_margins_ws_alloc(&ws, sys.n, sys.m, sys.p), TRIKE_OK);
        assert_int_equal(trike_margins_alloc(&mg, sys.n), TRIKE_OK);
        struct fy_node *chs = ts_at(cs, "/channels");
        for (int q = 0; q < ts_count(chs); q++) {
            struct fy_node *ch = fy_node_sequence_get_by_index(chs, q);
            int out = (int)ts_num(ts_at(ch, "/output")), in = (int)ts_num(ts_at(ch, "/input"));
            assert_int_equal(trike_margins_compute(&sys, in, out, &mg, ws), TRIKE_OK);
            char label[96];
            snprintf(label, sizeof label, "%s %d->%d", name, in, out);
            struct fy_node *gm = ts_at(ch, "/margins/gm"), *wcg = ts_at(ch, "/margins/wcg");
            struct fy_node *pm = ts_at(ch, "/margins/pm"), *wcp = ts_at(ch, "/margins/wcp");
            if (ts_is_null(wcg) || isinf(ts_num(gm))) {
                /* Octave's margin ignores the limits w = 0 and w -> inf, MATLAB's allmargin
                   reports them: there L(0) or d must be real, negative and 1 / gm */
                if (mg.has_gm && (mg.w_pc == 0.0 || isinf(mg.w_pc))) {
                    check_limit(label, &sys, in, out, mg.gm, mg.w_pc);
                } else if (mg.has_gm) {
                    fail_msg("%s: gm %.17g at %g where Octave has none", label, mg.gm, mg.w_pc);
                }
            } else {
                if (!mg.has_gm) {
                    double rr = residual(&sys, in, out, 1, ts_num(wcg));
                    if (!(rr > 1e-6))
                        fail_msg("%s: no gm where Octave has %.17g", label, ts_num(gm));
                    outdone++; /* Octave's crossing is none: L(jw) is not real there */
                    continue;
                }
                if (mg.w_pc == 0.0 || isinf(mg.w_pc)) {
                    /* the headline is a limit closer to 0 dB; Octave's crossing is in the list */
                    check_limit(label, &sys, in, out, mg.gm, mg.w_pc);
                    int near = -1;
                    for (int i = 0; i < mg.ncross; i++)
                        if (mg.cross[i].kind == TRIKE_CROSS_PHASE && isfinite(mg.cross[i].w) && mg.cross[i].w > 0 &&
                            (near < 0 || fabs(mg.cross[i].w - ts_num(wcg)) < fabs(mg.cross[near].w - ts_num(wcg))))
                            near = i;
                    assert_true(near >= 0);
                    check_crossing("gm", label, &sys, in, out, 1, mg.cross[near].margin, ts_num(gm),
                                   mg.cross[near].w, ts_num(wcg));
                } else {
                    check_listed("gm", label, &sys, in, out, &mg, 1, ts_num(gm), ts_num(wcg));
                }
            }
            if (ts_is_null(wcp)) {
                assert_true(ts_num(pm) == 180.0); /* Octave's "no crossing" */
                if (mg.has_pm)
                    fail_msg("%s: pm %.17g at %g where |L| never crosses 1 for Octave", label,
                             mg.pm_deg, mg.w_gc);
                assert_true(isinf(mg.pm_deg));
            } else {
                if (!mg.has_pm) {
                    double rr = residual(&sys, in, out, 0, ts_num(wcp));
                    if (!(rr > 1e-6))
                        fail_msg("%s: no pm where Octave has %.17g", label, ts_num(pm));
                    outdone++; /* Octave's crossing is none: |L(jw)| is not 1 there */
                    grid_crosscheck(&sys, in, out, &mg, label);
                    checked++;
                    continue;
                }
                double pref = ts_num(pm); /* Octave: (0, 360]; trike: (-180, 180] */
                if (pref > 180.0)
                    pref -= 360.0;
                check_listed("pm", label, &sys, in, out, &mg, 0, pref, ts_num(wcp));
            }
            grid_crosscheck(&sys, in, out, &mg, label);
            checked++;
        }
        trike_margins_free(&mg);
        trike_margins_ws_free(ws);
        trike_ss_free(&sys);
    }
    print_message("%d channels checked; %d margins where Octave's crossing is less exact than "
                  "trike's; %d headlines where MATLAB's choice is another crossing than Octave's\n", checked,
                  outdone, picked_otherwise);
    fy_document_destroy(doc);
}

/* controllable canonical realization of num/den (den monic after scaling) */
static void ss_from_tf(const double *num, int nn, const double *den, int nd, trike_ss *sys)
{
    int n = nd - 1;
    assert_int_equal(trike_ss_alloc(sys, n, 1, 1, 0), TRIKE_OK);
    double a0 = den[0];
    double nu[16] = {0};
    for (int i = 0; i < nn; i++)
        nu[nd - nn + i] = num[i] / a0; /* align to the denominator's powers */
    for (int j = 0; j < n; j++)
        TRIKE_MAT_AT(sys->A, 0, j) = -den[j + 1] / a0;
    for (int i = 1; i < n; i++)
        TRIKE_MAT_AT(sys->A, i, i - 1) = 1.0;
    TRIKE_MAT_AT(sys->B, 0, 0) = 1.0;
    double d = nu[0];
    for (int j = 0; j < n; j++)
        TRIKE_MAT_AT(sys->C, 0, j) = nu[j + 1] - d * den[j + 1] / a0;
    TRIKE_MAT_AT(sys->D, 0, 0) = d;
}

static void test_golden(void **state)
{
    (void)state;
    struct fy_document *doc = ts_load("margins-golden.json");
    struct fy_node *cases = ts_at(fy_document_root(doc), "/cases");
    for (int c = 0; c < ts_count(cases); c++) {
        struct fy_node *cs = fy_node_sequence_get_by_index(cases, c);
        double num[8], den[8];
        struct fy_node *nn = ts_at(cs, "/num"), *dn = ts_at(cs, "/den");
        for (int i = 0; i < ts_count(nn); i++)
            num[i] = ts_num(fy_node_sequence_get_by_index(nn, i));
        for (int i = 0; i < ts_count(dn); i++)
            den[i] = ts_num(fy_node_sequence_get_by_index(dn, i));
        trike_ss sys;
        ss_from_tf(num, ts_count(nn), den, ts_count(dn), &sys);
        trike_margins_ws *ws;
        trike_margins mg;
        assert_int_equal(trike_margins_ws_alloc(&ws, sys.n, 1, 1), TRIKE_OK);
        assert_int_equal(trike_margins_alloc(&mg, sys.n), TRIKE_OK);
        assert_int_equal(trike_margins_compute(&sys, 0, 0, &mg, ws), TRIKE_OK);
        char label[32];
        snprintf(label, sizeof label, "golden case %d", c + 1);
        /* the published values are rounded (3.6, 29.1104, 6.02 dB, 21.4 deg): half a unit of
         * their last digit */
        struct fy_node *x;
        if ((x = ts_at(cs, "/gm"))) check_rel("gm", label, mg.gm, ts_num(x), 0.05 / ts_num(x));
        if ((x = ts_at(cs, "/gm_db"))) assert_true(fabs(mg.gm_db - ts_num(x)) <= 0.005);
        if ((x = ts_at(cs, "/w_pc"))) check_rel("w_pc", label, mg.w_pc, ts_num(x), 0.5e-4 / ts_num(x));
        if ((x = ts_at(cs, "/pm_deg"))) assert_true(fabs(mg.pm_deg - ts_num(x)) <= (c == 1 ? 0.05 : 0.00005));
        /* case 3, 1/(s+1)^3: gm = 8 exactly at w = sqrt(3) */
        if (c == 2) {
            assert_true(fabs(mg.gm - 8.0) <= 64 * DBL_EPSILON * 8.0);
            assert_true(fabs(mg.w_pc - sqrt(3.0)) <= 8 * DBL_EPSILON * 2.0);
        }
        if ((x = ts_at(cs, "/w_gc"))) check_rel("w_gc", label, mg.w_gc, ts_num(x), 0.5e-4 / ts_num(x));
        if ((x = ts_at(cs, "/delay_margin"))) assert_true(fabs(mg.delay_margin - ts_num(x)) <= 0.00005);
        if ((x = ts_at(cs, "/stable"))) assert_int_equal(mg.stable, 1);
        trike_margins_free(&mg);
        trike_margins_ws_free(ws);
        trike_ss_free(&sys);
    }
    fy_document_destroy(doc);
}

/* L(s) = 0.5 (s^2 + 0.2 s + 1) ... a loop whose |L| crosses 1 three times: the lightly
 * damped resonance of k / (s (s^2 + 0.1 s + 1)) pokes above 1 between two crossings of the
 * integrator's slope. |L(jw)| = k / (w |1 - w^2 + 0.1 j w|). */
/* gain margins in the limits w = 0 and w -> inf (allmargin's), against closed forms:
   L = (s + 3)/((s - 1)(s + 2)): L(0) = -1.5, gm 2/3 (-3.52 dB) at 0 rad/s, the closed loop
   s^2 + (1 + k) s + 3k - 2 stable for gains above 2/3 (the MATLAB result);
   L = (1 - 2s)/(s + 1): d = -2, gm 1/2 at w = inf, the closed loop (1 - 2k) s + 1 + k stable
   for k < 1/2 only, so unstable at k = 1; L = (10 s + 1)/(s^2 (s + 10)) (MathWorks' answer
   748412): phase -180 deg at both ends, gm 0 at w = 0 (the headline, as MATLAB's margin) and
   inf at w = inf */
static void test_limit_margins(void **state)
{
    (void)state;
    static const struct {
        double num[4], den[4];
        int nn, nd;
        double gm, w;
        int lower, upper, stable;
    } cases[] = {{{1, 3}, {1, 1, -2}, 2, 3, 2.0 / 3.0, 0.0, 1, 0, 1},
                 {{-2, 1}, {1, 1}, 2, 2, 0.5, INFINITY, 1, 0, 0},
                 {{10, 1}, {1, 10, 0, 0}, 2, 4, 0.0, 0.0, 1, 0, 1}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        trike_ss sys;
        ss_from_tf(cases[c].num, cases[c].nn, cases[c].den, cases[c].nd, &sys);
        trike_margins_ws *ws;
        trike_margins mg;
        assert_int_equal(trike_margins_ws_alloc(&ws, sys.n, 1, 1), TRIKE_OK);
        assert_int_equal(trike_margins_alloc(&mg, sys.n), TRIKE_OK);
        assert_int_equal(trike_margins_compute(&sys, 0, 0, &mg, ws), TRIKE_OK);
        assert_true(mg.has_gm);
        if (!(fabs(mg.gm - cases[c].gm) <= 8 * DBL_EPSILON * fmax(cases[c].gm, 1.0) && mg.w_pc == cases[c].w))
            fail_msg("case %zu: gm %.17g at %g, expected %.17g at %g", c, mg.gm, mg.w_pc, cases[c].gm, cases[c].w);
        assert_int_equal(mg.has_gm_lower, cases[c].lower);
        assert_int_equal(mg.has_gm_upper, cases[c].upper);
        assert_true(mg.gm_lower == mg.gm);
        assert_int_equal(mg.stable, cases[c].stable);
        if (c == 0)
            assert_true(fabs(mg.gm_db - 20 * log10(2.0 / 3.0)) <= 1e-12);
        if (c == 2) { /* both ends listed */
            int at0 = 0, atinf = 0;
            for (int i = 0; i < mg.ncross; i++) {
                at0 += mg.cross[i].w == 0.0 && mg.cross[i].margin == 0.0;
                atinf += isinf(mg.cross[i].w) && isinf(mg.cross[i].margin);
            }
            assert_true(at0 == 1 && atinf == 1);
        }
        trike_margins_free(&mg);
        trike_margins_ws_free(ws);
        trike_ss_free(&sys);
    }
}

/* margins are a property of L alone: a hidden undamped block (unreachable, 0 +- 3i) mixed in
   by an orthogonal similarity changes no crossing (the minimal realization drops it; without
   it the Hamiltonian has an extra imaginary pair), but it does make the closed loop not
   asymptotically stable */
static void test_hidden_modes(void **state)
{
    (void)state;
    const double num[] = {25}, den[] = {1, 10, 10, 10};
    trike_ss vis;
    ss_from_tf(num, 1, den, 4, &vis);
    const int n = 5;
    double D[25] = {0}, bd[5] = {0}, cd[5] = {0};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            D[i + j * n] = TRIKE_MAT_AT(vis.A, i, j);
        bd[i] = TRIKE_MAT_AT(vis.B, i, 0);
        cd[i] = TRIKE_MAT_AT(vis.C, 0, i);
    }
    D[3 + 4 * n] = 3.0;
    D[4 + 3 * n] = -3.0;
    cd[3] = 1.0; /* seen, never reached */
    trike_ss sys;
    ts_mixed_ss(n, 5u, D, bd, cd, &sys);
    trike_margins_ws *w1, *w2;
    trike_margins m1, m2;
    assert_int_equal(trike_margins_ws_alloc(&w1, 3, 1, 1), TRIKE_OK);
    assert_int_equal(trike_margins_ws_alloc(&w2, n, 1, 1), TRIKE_OK);
    assert_int_equal(trike_margins_alloc(&m1, 3), TRIKE_OK);
    assert_int_equal(trike_margins_alloc(&m2, n), TRIKE_OK);
    assert_int_equal(trike_margins_compute(&vis, 0, 0, &m1, w1), TRIKE_OK);
    assert_int_equal(trike_margins_compute(&sys, 0, 0, &m2, w2), TRIKE_OK);
    assert_int_equal(m1.ncross, m2.ncross);
    for (int i = 0; i < m1.ncross; i++)
        assert_true(fabs(m1.cross[i].w - m2.cross[i].w) <= 1e-12 * m1.cross[i].w &&
                    fabs(m1.cross[i].margin - m2.cross[i].margin) <= 1e-10 * fabs(m1.cross[i].margin));
    assert_true(fabs(m2.gm - 3.6) <= 1e-12 * 3.6);
    assert_true(m1.stable && !m2.stable);
    trike_margins_free(&m1);
    trike_margins_free(&m2);
    trike_margins_ws_free(w1);
    trike_margins_ws_free(w2);
    trike_ss_free(&vis);
    trike_ss_free(&sys);
}

/* a hidden integrator (seen, never reached) makes the full A singular; the w = 0 limit of
   L = -0.5 / (s + 1) is still found, on the minimal realization: gain margin 2 at w = 0 */
static void test_hidden_integrator(void **state)
{
    (void)state;
    trike_ss sys;
    assert_int_equal(trike_ss_alloc(&sys, 2, 1, 1, 0), TRIKE_OK);
    TRIKE_MAT_AT(sys.A, 0, 0) = -1.0; /* A = diag(-1, 0) */
    TRIKE_MAT_AT(sys.B, 0, 0) = 1.0;
    TRIKE_MAT_AT(sys.C, 0, 0) = -0.5;
    TRIKE_MAT_AT(sys.C, 0, 1) = 1.0;
    trike_margins_ws *ws;
    trike_margins mg;
    assert_int_equal(trike_margins_ws_alloc(&ws, 2, 1, 1), TRIKE_OK);
    assert_int_equal(trike_margins_alloc(&mg, 2), TRIKE_OK);
    assert_int_equal(trike_margins_compute(&sys, 0, 0, &mg, ws), TRIKE_OK);
    int found = 0;
    for (int i = 0; i < mg.ncross; i++)
        found |= mg.cross[i].kind == TRIKE_CROSS_PHASE && mg.cross[i].w == 0.0 &&
                 fabs(mg.cross[i].margin - 2.0) <= 4 * DBL_EPSILON * 2.0;
    assert_true(found);
    trike_margins_free(&mg);
    trike_margins_ws_free(ws);
    trike_ss_free(&sys);
}

static void test_several_crossings(void **state)
{
    (void)state;
    const double k = 0.3;
    const double num[] = {k}, den[] = {1.0, 0.1, 1.0, 0.0};
    trike_ss sys;
    ss_from_tf(num, 1, den, 4, &sys);
    trike_margins_ws *ws;
    trike_margins mg;
    assert_int_equal(trike_margins_ws_alloc(&ws, 3, 1, 1), TRIKE_OK);
    assert_int_equal(trike_margins_alloc(&mg, 3), TRIKE_OK);
    assert_int_equal(trike_margins_compute(&sys, 0, 0, &mg, ws), TRIKE_OK);
    int ngain = 0;
    for (int i = 0; i < mg.ncross; i++) {
        const trike_crossing *x = &mg.cross[i];
        if (x->kind != TRIKE_CROSS_GAIN)
            continue;
        ngain++;
        /* each is a root of k^2 = w^2 ((1 - w^2)^2 + 0.01 w^2) */
        double w = x->w, r = w * w * ((1 - w * w) * (1 - w * w) + 0.01 * w * w) - k * k;
        assert_true(fabs(r) <= 64 * DBL_EPSILON * (1 + w * w * w * w * w * w));
        assert_true(fabs(x->mag - 1.0) <= 1e-14);
    }
    assert_int_equal(ngain, 3);
    /* phase crossover at w = 1 (the resonance), gm = 1 / |L(j1)| = 0.1 / 0.3 */
    int found = 0;
    for (int i = 0; i < mg.ncross; i++)
        if (mg.cross[i].kind == TRIKE_CROSS_PHASE) {
            found = 1;
            assert_true(fabs(mg.cross[i].w - 1.0) <= 4 * DBL_EPSILON);
            assert_true(fabs(mg.cross[i].margin - 0.1 / k) <= 16 * DBL_EPSILON);
        }
    assert_true(found);
    grid_crosscheck(&sys, 0, 0, &mg, "three gain crossovers");
    trike_margins_free(&mg);
    trike_margins_ws_free(ws);
    trike_ss_free(&sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_octave_cases),
        cmocka_unit_test(test_golden),
        cmocka_unit_test(test_limit_margins),
        cmocka_unit_test(test_hidden_modes),
        cmocka_unit_test(test_hidden_integrator),
        cmocka_unit_test(test_several_crossings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
