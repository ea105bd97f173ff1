/* Roads and ride: ISO 2631-1 Wk against tests/data/iso2631-wk.csv (the Annex A filter) to 1e-4;
 * a haversine bump over a quarter car against the analytic convolution of its impulse
 * response; the ISO 8608 road's spectrum; time- and frequency-domain RMS of a random-road
 * response within the estimator's statistical error. */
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

#define TWO_PI 6.283185307179586476925286766559

static void test_wk(void **state)
{
    (void)state;
    FILE *fp = fopen(TRIKE_TEST_DATA "/iso2631-wk.csv", "r");
    assert_non_null(fp);
    char line[256];
    int rows = 0;
    while (fgets(line, sizeof line, fp)) {
        double f, wk;
        if (line[0] == '#' || sscanf(line, "%lf,%lf", &f, &wk) != 2)
            continue;
        double got = cabs(trike_wk(f));
        /* the file has 5 decimals: half a unit of the last, relative */
        if (!(fabs(got - wk) <= 1e-4 * wk + 0.5e-5))
            fail_msg("Wk(%g Hz) = %.6f, ISO %.5f", f, got, wk);
        rows++;
    }
    fclose(fp);
    assert_int_equal(rows, 31);
    /* the state-space form gives the same response */
    trike_ss wk;
    assert_int_equal(trike_wk_ss(&wk), TRIKE_OK);
    trike_freq_ws *fw;
    assert_int_equal(trike_freq_ws_alloc(&fw, 8, 1, 1), TRIKE_OK);
    assert_int_equal(trike_freq_setup(&wk, fw), TRIKE_OK);
    for (double f = 0.1; f < 200; f *= 1.7) {
        double complex g;
        assert_int_equal(trike_freq_eval(fw, I * TWO_PI * f, &g), TRIKE_OK);
        assert_true(cabs(g - trike_wk(f)) <= 1e-12 * cabs(g));
    }
    trike_freq_ws_free(fw);
    trike_ss_free(&wk);
    assert_string_equal(trike_comfort_category(0.2), "not uncomfortable");
    assert_string_equal(trike_comfort_category(0.7), "fairly uncomfortable");
}

/* y(t) = sum_i c_i int_0^S e^(lambda_i (tt - s)) a/2 (1 - cos(w s)) ds with tt = t - t0,
 * S = min(tt, T), c_i = (C v_i)(u_i^T B) from the eigendecomposition (V^-1 rows u_i) */
static void test_haversine_convolution(void **state)
{
    (void)state;
    const char *text = "format: trike/1\nkind: quarter_car\nsprung_mass: 180\nunsprung_mass: 22\n"
                       "spring_stiffness: 12000\ndamping: 900\ntyre_stiffness: 150000\n";
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_string(text, strlen(text), "qc.yaml", NULL, 0, &m, &d), TRIKE_OK);
    const double u = 40.0 / 3.6, a = 0.05, T = 0.25, t0 = 0.5, w = TWO_PI / T, h = 1e-4;
    trike_road road;
    char msg[256];
    assert_int_equal(trike_road_parse("haversine:height=0.05,duration=0.25,start_time=0.5", u, &road, msg, sizeof msg), TRIKE_OK);
    const int nt = 30001;
    trike_ride ride;
    assert_int_equal(trike_ride_run(m, u, &road, h, nt, &ride, &d), TRIKE_OK);
    /* the eigendecomposition of A for the closed form */
    trike_eval *ev;
    const trike_ss *sys;
    assert_int_equal(trike_eval_alloc(m, &ev), TRIKE_OK);
    assert_int_equal(trike_eval_at(ev, u, &sys, NULL), TRIKE_OK);
    double a_[16], wr[4], wi[4], vr[16], vl[1];
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++)
            a_[i + 4 * j] = TRIKE_MAT_AT(sys->A, i, j);
    assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', 4, a_, 4, wr, wi, vl, 1, vr, 4), 0);
    lapack_complex_double V[16], Vi[16];
    double complex lam[4];
    for (int j = 0; j < 4; j++) {
        lam[j] = wr[j] + I * wi[j];
        for (int i = 0; i < 4; i++) {
            double complex x = wi[j] == 0 ? vr[i + 4 * j]
                               : wi[j] > 0 ? vr[i + 4 * j] + I * vr[i + 4 * (j + 1)]
                                           : vr[i + 4 * (j - 1)] - I * vr[i + 4 * j];
            V[i + 4 * j] = x;
            Vi[i + 4 * j] = i == j;
        }
    }
    lapack_int piv[4];
    lapack_complex_double Vc[16];
    memcpy(Vc, V, sizeof V);
    assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, 4, 4, Vc, 4, piv, Vi, 4), 0);
    int ob = trike_names_find(&sys->outputs, "body");
    double complex c[4];
    for (int k = 0; k < 4; k++) {
        double complex cv = 0.0, ub = 0.0;
        for (int i = 0; i < 4; i++) {
            cv += TRIKE_MAT_AT(sys->C, ob, i) * V[i + 4 * k];
            ub += Vi[k + 4 * i] * TRIKE_MAT_AT(sys->B, i, 0);
        }
        c[k] = cv * ub;
    }
    double peak = 0.0, worst = 0.0;
    for (int k = 0; k < nt; k++)
        peak = fmax(peak, fabs(ride.body[k]));
    for (int k = 0; k < nt; k += 7) {
        double t = k * h, tt = t - t0;
        double complex y = 0.0;
        if (tt > 0) {
            double S = fmin(tt, T);
            for (int i = 0; i < 4; i++) {
                double complex L = lam[i];
                double complex i1 = (1.0 - cexp(-L * S)) / L;
                double complex ip = (cexp((-L + I * w) * S) - 1.0) / (-L + I * w);
                double complex im = (cexp((-L - I * w) * S) - 1.0) / (-L - I * w);
                y += c[i] * cexp(L * tt) * (a / 2.0) * (i1 - 0.5 * (ip + im));
            }
        }
        worst = fmax(worst, fabs(ride.body[k] - creal(y)) / peak);
    }
    /* first-order hold interpolates the bump with error <= h^2 / 8 max|r''| = h^2 w^2 a / 16,
       a relative (h w)^2 / 16 = 4e-7 of the input; 1e-6 of the peak bounds the comparison */
    if (!(worst <= 1e-6))
        fail_msg("haversine response differs from the convolution by %.3g of its peak", worst);
    print_message("haversine over a quarter car: %.2g of the peak from the analytic convolution\n", worst);
    trike_eval_free(ev);
    trike_ride_free(&ride);
    trike_road_free(&road);
    trike_model_free(m);
}

/* the DFT of one period of samples at bin i: (2 / N) sum_k z_k e^(-2 pi j i k / N), the
 * complex amplitude of the line at n = i / L */
static double complex line_of(const double *z, long N, long i)
{
    double complex acc = 0.0;
    for (long k = 0; k < N; k++)
        acc += z[k] * cexp(-I * TWO_PI * (double)((i * k) % N) / (double)N);
    return 2.0 * acc / (double)N;
}

/* The ISO 8608 road's lines, exactly: over one period the samples hold lines at n_i = i / L
 * whose amplitudes are sqrt(2 Gd(n_i) / L) / sinc^2(n_i dx) (Gd of class C from ISO 8608's
 * formula, the sinc^2 the gain of the linear interpolation between samples), to rounding of
 * the DFT (N eps); nothing outside the band 0.011 .. 2.83 cycles/m; Parseval; and the
 * estimated PSD of a long road within the estimator's statistical error. */
static void test_iso8608(void **state)
{
    (void)state;
    trike_road road;
    char msg[256];
    assert_int_equal(trike_road_parse("iso8608:C,seed=7", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    assert_true(road.period == TRIKE_ROAD_DEFAULT_LENGTH && road.nsamp == 16384L * 32);
    trike_road_free(&road);
    assert_int_equal(trike_road_parse("iso8608:C,seed=7,length=1000", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    const long N = road.nsamp;
    const double L = road.period, dx = 1.0 / TRIKE_ROAD_SAMPLES_PER_M;
    assert_true(N == 32768 && L == 1024.0);
    double *z = malloc((size_t)N * sizeof *z);
    assert_non_null(z);
    for (long k = 0; k < N; k++)
        z[k] = trike_road_height(&road, k * dx);
    const long bins[] = {5, 11, 12, 13, 102, 512, 2048, 2897, 2898, 4000};
    double worst = 0.0, var_lines = 0.0, var_samples = 0.0;
    for (size_t q = 0; q < sizeof bins / sizeof bins[0]; q++) {
        const double n = bins[q] / L;
        double want = 0.0;
        if (n >= 0.011 && n <= 2.83) {
            double s = sin(M_PI * n * dx) / (M_PI * n * dx);
            want = sqrt(2.0 * trike_iso8608_psd(2, n) / L) / (s * s);
        }
        double got = cabs(line_of(z, N, bins[q]));
        worst = fmax(worst, fabs(got - want) / sqrt(2.0 * trike_iso8608_psd(2, 0.1) / L));
    }
    print_message("ISO 8608 lines: worst amplitude error %.2g of the n0 line's\n", worst);
    assert_true(worst <= 64.0 * 32768 * 2.2e-16);
    for (long i = (long)ceil(0.011 * L); i <= (long)floor(2.83 * L); i++) {
        double n = i / L, s = sin(M_PI * n * dx) / (M_PI * n * dx);
        var_lines += trike_iso8608_psd(2, n) / L / pow(s, 4.0);
    }
    for (long k = 0; k < N; k++)
        var_samples += z[k] * z[k] / (double)N;
    assert_true(fabs(var_samples - var_lines) <= 1e-12 * var_lines);
    /* periodic, and linear between samples */
    assert_true(fabs(trike_road_height(&road, L + 3.0) - trike_road_height(&road, 3.0)) <= 1e-15);
    assert_true(fabs(trike_road_height(&road, 0.5 * dx) - 0.5 * (z[0] + z[1])) <= 1e-18);
    free(z);
    trike_road_free(&road);

    /* the estimated PSD over 50 km: periodograms of 50 segments of 1024 m (dx = 0.25 m)
       averaged over the bins of a +-10 % band around n = 0.1 and n = 0.5 cycles/m, against
       Gd over the same bins; with K segments and b bins the estimator's relative standard
       deviation is 1/sqrt(K b) (chi-square with 2 K b degrees of freedom): 4 sigma */
    assert_int_equal(trike_road_parse("iso8608:C,seed=7,length=51200", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    assert_true(road.period >= 51200.0);
    const int K = 50, M = 4096;
    const double dxs = 0.25, len = M * dxs;
    const double bands[2] = {0.1, 0.5};
    double *prof = malloc((size_t)K * M * sizeof *prof);
    assert_non_null(prof);
    for (int i = 0; i < K * M; i++)
        prof[i] = trike_road_height(&road, i * dxs);
    for (int q = 0; q < 2; q++) {
        int j0 = (int)ceil(0.9 * bands[q] * len), j1 = (int)floor(1.1 * bands[q] * len), b = j1 - j0 + 1;
        double est = 0.0, ref = 0.0;
        for (int j = j0; j <= j1; j++)
            ref += trike_iso8608_psd(2, j / len) / b;
        for (int seg = 0; seg < K; seg++)
            for (int j = j0; j <= j1; j++) {
                double complex acc = 0.0, rot = cexp(-I * TWO_PI * j / (double)M), ph = 1.0;
                const double *zz = prof + (size_t)seg * M;
                for (int i = 0; i < M; i++) {
                    acc += zz[i] * ph;
                    ph *= rot;
                }
                /* one-sided PSD of a profile sampled at dx over length len */
                est += 2.0 * dxs * dxs / len * creal(acc * conj(acc)) / (K * b);
            }
        double sd = 1.0 / sqrt((double)K * b);
        if (!(fabs(est / ref - 1.0) <= 4.0 * sd))
            fail_msg("ISO 8608 PSD at n = %g: estimated %.4g, class C %.4g (%.1f sigma)", bands[q], est, ref,
                     fabs(est / ref - 1.0) / sd);
    }
    free(prof);
    trike_road_free(&road);
    /* class steps: each class 4x the previous */
    assert_true(fabs(trike_iso8608_psd(1, 0.1) / trike_iso8608_psd(0, 0.1) - 4.0) <= 1e-15);
    assert_true(fabs(trike_iso8608_psd(0, 0.1) - 16e-6) <= 1e-20);
}

/* x K1(x): against scipy.special.k1 (tests/data/README.md) to 4 eps, and against the
 * isotropic road's defining integral, gamma(x) = int_0^inf cos(x t) (1 + t^2)^-3/2 dt
 * (Abramowitz and Stegun 9.6.25 with nu = 1; theory.md 12.1), by Simpson's rule to t = 4000:
 * the truncated tail is below 1 / (x T^3) and the rule's error below 1e-9 */
static void test_coherence_closed_form(void **state)
{
    (void)state;
    static const double ref[][2] = {{1e-6, 0.9999999999927843}, {0.01, 0.9997389411829624},
                                    {0.1, 0.9853844780870606},  {0.5, 0.8282205600016503},
                                    {1.0, 0.6019072301972346},  {2.0, 0.2797317636330449},
                                    {5.0, 0.020223067227260815}, {20.0, 1.1766115939114077e-08}};
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        double got = trike_xk1(ref[i][0]);
        if (!(fabs(got - ref[i][1]) <= 4.0 * 2.2e-16 * ref[i][1]))
            fail_msg("x K1(x) at %g: %.17g, scipy %.17g", ref[i][0], got, ref[i][1]);
    }
    assert_true(trike_xk1(0.0) == 1.0 && trike_xk1(800.0) == 0.0 && isnan(trike_xk1(-1.0)));
    const double xs[] = {0.3, 1.0, 2.5};
    for (size_t q = 0; q < 3; q++) {
        const double x = xs[q], T = 4000.0, h = 0.005;
        double s = 0.0;
        const long n = (long)(T / h);
        for (long k = 0; k <= n; k++) {
            double t = k * h, f = cos(x * t) / pow(1.0 + t * t, 1.5);
            s += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
        }
        s *= h / 3.0;
        if (!(fabs(s - trike_xk1(x)) <= 1e-9))
            fail_msg("isotropic coherence at x = %g: integral %.12g, x K1(x) %.12g", x, s, trike_xk1(x));
    }
    /* the road's coherence: the isotropic model, or 1 on one profile */
    trike_road road;
    char msg[256];
    assert_int_equal(trike_road_parse("iso8608:B,single=1", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    assert_true(trike_road_coherence(&road, 0.5, 1.15) == 1.0);
    trike_road_free(&road);
    assert_int_equal(trike_road_parse("iso8608:B", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    assert_true(trike_road_coherence(&road, 0.5, 1.15) == trike_xk1(TWO_PI * 0.5 * 1.15));
    trike_road_free(&road);
}

/* Two wheel paths 1.15 m apart: over one period each line's cross-spectrum over its
 * amplitude squared (ISO 8608's), averaged over the lines of a +-10 % band, is the band's mean
 * coherence within the estimator's error (Z0 = A e0, Z1 = A (g e0 + sqrt(1 - g^2) e1) with
 * uniform phases: the ratio's noise over b lines has standard deviation
 * sqrt((1 - g^2) / (2 b))), 4 sigma; the centre line's profile
 * does not depend on the other paths; single=1 puts both paths on it. */
static void test_two_paths(void **state)
{
    (void)state;
    trike_road road, two, one;
    char msg[256];
    assert_int_equal(trike_road_parse("iso8608:C,seed=11,length=8192", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    const double ys[] = {0.575, -0.575, 0.0, 0.575};
    assert_int_equal(trike_road_realize(&road, 4, ys, 100.0, &two, msg, sizeof msg), TRIKE_OK);
    assert_int_equal(two.npath, 3);
    assert_int_equal(trike_road_path(&two, 0.0), 0);
    assert_int_equal(trike_road_path(&two, 0.575), 1);
    assert_int_equal(trike_road_path(&two, -0.575), 2);
    assert_int_equal(trike_road_path(&two, 0.3), -1);
    const long N = two.nsamp;
    const double L = two.period, dx = 1.0 / TRIKE_ROAD_SAMPLES_PER_M;
    for (long k = 0; k < N; k += 997)
        assert_true(trike_road_height_on(&two, 0, k * dx) == trike_road_height(&road, k * dx));
    double *zl = malloc((size_t)N * sizeof *zl), *zr = malloc((size_t)N * sizeof *zr);
    assert_true(zl && zr);
    for (long k = 0; k < N; k++) {
        zl[k] = trike_road_height_on(&two, 1, k * dx);
        zr[k] = trike_road_height_on(&two, 2, k * dx);
    }
    const double bands[] = {0.05, 0.2};
    for (int q = 0; q < 2; q++) {
        long i0 = (long)ceil(0.9 * bands[q] * L), i1 = (long)floor(1.1 * bands[q] * L), b = i1 - i0 + 1;
        double ratio = 0.0, g = 0.0;
        for (long i = i0; i <= i1; i++) {
            /* the line's DFT by a rotating phasor (its rounding, N eps, is far below the noise) */
            double complex a = 0.0, c = 0.0, rot = cexp(-I * TWO_PI * (double)i / (double)N), ph = 1.0;
            for (long k = 0; k < N; k++) {
                a += zl[k] * ph;
                c += zr[k] * ph;
                ph *= rot;
            }
            a *= 2.0 / (double)N;
            c *= 2.0 / (double)N;
            const double n = i / L, s = sin(M_PI * n * dx) / (M_PI * n * dx);
            const double amp2 = 2.0 * trike_iso8608_psd(2, n) / L / pow(s, 4.0);
            ratio += creal(a * conj(c)) / amp2 / b;
            g += trike_xk1(TWO_PI * n * 1.15) / b;
        }
        double sd = sqrt((1.0 - g * g) / (2.0 * b));
        print_message("paths 1.15 m apart at n = %g: coherence %.4f, isotropic %.4f (%.1f sigma)\n", bands[q],
                      ratio, g, fabs(ratio - g) / sd);
        assert_true(fabs(ratio - g) <= 4.0 * sd);
    }
    free(zl);
    free(zr);
    trike_road_free(&two);
    /* a ride longer than the period is refused (no silent repeats), with the default one too */
    assert_int_equal(trike_road_realize(&road, 4, ys, 9000.0, &two, msg, sizeof msg), TRIKE_EINVAL);
    assert_non_null(strstr(msg, "length"));
    trike_road_free(&road);
    assert_int_equal(trike_road_parse("iso8608:C,single=1", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    assert_int_equal(trike_road_realize(&road, 4, ys, 20000.0, &one, msg, sizeof msg), TRIKE_EINVAL);
    assert_int_equal(trike_road_realize(&road, 4, ys, 3000.0, &one, msg, sizeof msg), TRIKE_OK);
    assert_true(one.npath == 1 && one.period == TRIKE_ROAD_DEFAULT_LENGTH);
    assert_true(trike_road_path(&one, 0.575) == 0 && trike_road_path(&one, 0.3) == 0);
    /* one seed, one road: the same heights whatever the ride's length */
    for (long k = 0; k < one.nsamp; k += 4099)
        assert_true(trike_road_height_on(&one, 0, k / 32.0) == trike_road_height(&road, k / 32.0));
    trike_road_free(&one);
    trike_road_free(&road);
}

/* the weighted RMS of the default vehicle on a class C road at 40 km/h: from 300 s of the
 * time response and from |Wk H|^2 times the road PSD; the time estimate of a variance from
 * T = 300 s of a response with ~2 Hz bandwidth has a relative standard error ~ 1/sqrt(2 x 2 x
 * 300) = 3 % (1.5 % in RMS); with the finite set of harmonics, 6 % (4 sigma) */
static void test_random_road_rms(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_file(TRIKE_TEST_DATA "/auto-rickshaw.yaml", NULL, 0, &m, &d), TRIKE_OK);
    trike_road road;
    char msg[256];
    const double u = 40.0 / 3.6;
    /* on two partly coherent paths (the rear wheels' tracks) and on one profile */
    const char *const specs[2] = {"iso8608:C,seed=3", "iso8608:C,seed=3,single=1"};
    double asym[2];
    for (int c = 0; c < 2; c++) {
        assert_int_equal(trike_road_parse(specs[c], u, &road, msg, sizeof msg), TRIKE_OK);
        trike_ride ride;
        assert_int_equal(trike_ride_run(m, u, &road, 2e-3, 150001, &ride, &d), TRIKE_OK);
        double rel = fabs(ride.aw_rms - ride.aw_rms_freq) / ride.aw_rms_freq;
        print_message("%s at 40 km/h: a_w %.4g (time) vs %.4g (PSD) m/s^2\n", specs[c], ride.aw_rms,
                      ride.aw_rms_freq);
        assert_true(rel <= 0.06);
        /* the rear wheels' travels: equal on one profile (the vehicle is symmetric), apart on two */
        int rl = -1, rr = -1;
        for (int q = 0; q < ride.ntravel; q++) {
            if (!strcmp(ride.travel_name[q], "rear_left")) rl = q;
            if (!strcmp(ride.travel_name[q], "rear_right")) rr = q;
        }
        assert_true(rl >= 0 && rr >= 0);
        double dd = 0.0, tt = 0.0;
        for (int k = 0; k < ride.nt; k++) {
            double a = ride.travel[(size_t)k * ride.ntravel + rl], b = ride.travel[(size_t)k * ride.ntravel + rr];
            dd = fmax(dd, fabs(a - b));
            tt = fmax(tt, fabs(a));
        }
        asym[c] = dd / tt;
        trike_ride_free(&ride);
        trike_road_free(&road);
    }
    print_message("rear travel left - right over its peak: %.3g on two paths, %.3g on one\n", asym[0], asym[1]);
    assert_true(asym[0] >= 0.1 && asym[1] <= 1e-9);
    trike_model_free(m);
}

/* road specs are strict: a unit suffix, text, NaN, an unknown or repeated key, a negative or
   fractional seed are errors naming the key, never silent defaults */
static void test_road_spec_errors(void **state)
{
    (void)state;
    static const struct {
        const char *spec, *needle;
    } cases[] = {
        {"haversine:height=0.1m", "height: '0.1m' is not a finite number"},
        {"haversine:height=abc", "height: 'abc'"},
        {"haversine:height=nan", "height: 'nan'"},
        {"haversine:height=0.1,height=0.2", "'height' is given twice"},
        {"haversine:lenght=2", "unknown key 'lenght'"},
        {"sine:amplitud=0.05", "unknown key 'amplitud' (amplitude, wavelength)"},
        {"iso8608:C,seed=abc", "seed: 'abc'"},
        {"iso8608:C,seed=-1", "seed must be a whole number"},
        {"iso8608:C,seed=1.5", "seed must be a whole number"},
        {"iso8608:C,single=2", "single must be 0 or 1"},
        {"iso8608:C,length=50", "length must be at least 100 m"},
        {"iso8608:C,length=1e9", "length: at most"},
        {"iso8608:C,lenght=500", "unknown key 'lenght' (seed, length, single)"},
        {"haversine:0.05", "'0.05' is not KEY=VALUE"},
        /* issue 29 item 5: once silent fallbacks */
        {"double-haversine:gap=0", "gap must be > 0 m"},
        {"double-haversine:gap=-100", "gap must be > 0 m"},
        {"haversine:gap=3", "gap goes with double-haversine"},
        {"haversine:length=1,duration=0.2", "give length (m) or duration (s), not both"},
        {"haversine:start=1,start_time=0.5", "give start (m) or start_time (s), not both"},
        {"haversine:height=0x10", "height: '0x10' is not a finite number"},
        {"sine:wavelength=0x1p3", "wavelength: '0x1p3'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        trike_road road;
        char msg[256] = "";
        int rc = trike_road_parse(cases[i].spec, 8.0, &road, msg, sizeof msg);
        if (rc != TRIKE_EINVAL || !strstr(msg, cases[i].needle))
            fail_msg("%s: %d: %s", cases[i].spec, rc, msg);
    }
}

/* The ride as a stream (trike_ride_stream_*): its metrics are trike_ride_run's, and its
 * blocks its histories, bit for bit, on the default three-wheeler over a bump (three road
 * inputs, first-order hold across the block boundaries) */
/* The start (issue 25 item 1, MODELS.md): on a road that rises steadily, w = w0 + s x, the
 * vehicle that has long been on it moves up at u s with no acceleration, no suspension travel
 * and no dynamic tyre load; a ride that starts in that state stays in it. From rest (the
 * previous start) the offset w0 = 0.03 m and the slope were a step and a ramp: the body's
 * acceleration jumped to metres per second squared. The quarter car and the default vehicle,
 * each on its own road file, with the closed form's zero to rounding. */
static void test_steady_start(void **state)
{
    (void)state;
    char path[] = "/tmp/trike-ramp-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    for (int i = 0; i <= 80; i++) /* -10 .. 70 m, 0.03 m high at x = 0, rising 1 % */
        fprintf(fp, "%d,%.17g\n", i - 10, 0.03 + 0.01 * (i - 10));
    fclose(fp);
    char spec[64], msg[256];
    snprintf(spec, sizeof spec, "file:%s", path);
    trike_quarter_car qc;
    trike_quarter_car_init(&qc);
    qc.sprung_mass = 250, qc.unsprung_mass = 35, qc.spring_stiffness = 16000, qc.damping = 1000;
    qc.tyre_stiffness = 160000, qc.tyre_damping = 0;
    trike_model *models[2];
    trike_diag d;
    assert_int_equal(trike_model_from_quarter_car(&qc, &models[0], &d), TRIKE_OK);
    assert_int_equal(trike_model_read_default(NULL, 0, &models[1], &d), TRIKE_OK);
    const double u = 8.0, h = 1e-3, s = 0.01;
    for (int c = 0; c < 2; c++) {
        trike_road road;
        assert_int_equal(trike_road_parse(spec, u, &road, msg, sizeof msg), TRIKE_OK);
        trike_ride r;
        assert_int_equal(trike_ride_run(models[c], u, &road, h, 4000, &r, &d), TRIKE_OK);
        assert_int_equal(r.start_rest, 0);
        /* rounding: the steady state is solved to eps cond(A); its acceleration is A x + B w */
        double amax = 0.0, fmax_ = 0.0, tmax = 0.0;
        for (int k = 0; k < r.nt; k++) {
            amax = fmax(amax, fabs(r.acc[k]));
            for (int q = 0; q < r.ntravel; q++) {
                fmax_ = fmax(fmax_, fabs(r.tyre[k * r.ntravel + q]));
                tmax = fmax(tmax, fabs(r.travel[k * r.ntravel + q]));
            }
        }
        if (!(amax <= 1e-9 && fmax_ <= 1e-6 && tmax <= 1e-11))
            fail_msg("model %d: on a steady ramp, |acc| %.3g m/s^2, |dFz| %.3g N, |travel| %.3g m (0 expected)", c,
                     amax, fmax_, tmax);
        /* the heave follows the road under the wheels: at t, w0 + s u t at the front for the quarter car */
        if (c == 0)
            for (int k = 0; k < r.nt; k += 997)
                if (!(fabs(r.body[k] - (0.03 + s * u * r.t[k])) <= 1e-12))
                    fail_msg("quarter car: body %.17g at t = %g, road %.17g", r.body[k], r.t[k], 0.03 + s * u * r.t[k]);
        for (int q = 0; q < r.ntravel; q++)
            assert_true(isnan(r.lift_time[q]) && r.static_tyre[q] > 0);
        trike_ride_free(&r);
        trike_road_free(&road);
    }
    trike_model_free(models[0]);
    trike_model_free(models[1]);
    unlink(path);
}

/* A time step the road cannot be seen at is refused (issue 29 item 4: the default bump on
 * 11 samples over 5 s gave a peak ratio of 0), as sim refuses a sine above Nyquist, and so is
 * a ride longer than its file profile (item 5: it held the last height). The limits, 8 steps
 * over a bump or a wavelength, pass just inside. */
static void test_ride_refuses_coarse_steps(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    const double u = 8.0;
    static const struct {
        const char *spec;
        double hmax; /* the largest step allowed */
    } cases[] = {{"haversine:height=0.05,length=2,start=4", 2.0 / (8 * 8.0)},
                 {"sine:amplitude=0.01,wavelength=1", 1.0 / (8 * 8.0)},
                 {"iso8608:C,length=1000", 1.0 / (2.83 * 8 * 8.0)}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        trike_road road;
        char msg[256];
        assert_int_equal(trike_road_parse(cases[c].spec, u, &road, msg, sizeof msg), TRIKE_OK);
        trike_ride_stream *rs = NULL;
        d.message[0] = '\0';
        assert_int_equal(trike_ride_stream_open(m, u, &road, 1.01 * cases[c].hmax, 100, &rs, &d), TRIKE_EDOMAIN);
        assert_non_null(strstr(d.message, "too coarse"));
        assert_int_equal(trike_ride_stream_open(m, u, &road, 0.99 * cases[c].hmax, 100, &rs, &d), TRIKE_OK);
        trike_ride_stream_free(rs);
        trike_road_free(&road);
    }
    char path[] = "/tmp/trike-short-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "0,0\n10,0.01\n20,0\n");
    fclose(fp);
    char spec[64], msg[256];
    snprintf(spec, sizeof spec, "file:%s", path);
    trike_road road;
    assert_int_equal(trike_road_parse(spec, u, &road, msg, sizeof msg), TRIKE_OK);
    trike_ride_stream *rs = NULL;
    assert_int_equal(trike_ride_stream_open(m, u, &road, 1e-3, 3001, &rs, &d), TRIKE_EDOMAIN); /* 24 m */
    assert_non_null(strstr(d.message, "past the road profile's end at 20 m"));
    assert_int_equal(trike_ride_stream_open(m, u, &road, 1e-3, 2001, &rs, &d), TRIKE_OK); /* 16 m */
    trike_ride_stream_free(rs);
    trike_road_free(&road);
    unlink(path);
    trike_model_free(m);
}

/* A wheel lifts (issue 25 item 1): a bump tall enough for the load to fall below zero is
 * reported at the first sample where -dFz exceeds the static load, m g for the quarter car. */
static void test_wheel_lift(void **state)
{
    (void)state;
    trike_quarter_car qc;
    trike_quarter_car_init(&qc);
    qc.sprung_mass = 250, qc.unsprung_mass = 35, qc.spring_stiffness = 16000, qc.damping = 1000;
    qc.tyre_stiffness = 160000, qc.tyre_damping = 0;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_from_quarter_car(&qc, &m, &d), TRIKE_OK);
    const double u = 10.0, h = 1e-3;
    for (int tall = 0; tall < 2; tall++) {
        trike_road road;
        char msg[256];
        assert_int_equal(trike_road_parse(tall ? "haversine:height=0.1,length=0.5,start=1"
                                               : "haversine:height=0.005,length=0.5,start=1",
                                          u, &road, msg, sizeof msg),
                         TRIKE_OK);
        trike_ride r;
        assert_int_equal(trike_ride_run(m, u, &road, h, 3000, &r, &d), TRIKE_OK);
        const double st = (qc.sprung_mass + qc.unsprung_mass) * 9.80665;
        assert_true(r.ntravel == 1 && fabs(r.static_tyre[0] - st) <= 1e-12 * st);
        int first = -1;
        for (int k = 0; k < r.nt && first < 0; k++)
            if (-r.tyre[k] > st)
                first = k;
        if (tall)
            assert_true(first >= 0 && r.lift_time[0] == first * h);
        else
            assert_true(first < 0 && isnan(r.lift_time[0]));
        trike_ride_free(&r);
        trike_road_free(&road);
    }
    trike_model_free(m);
}

static void test_ride_stream(void **state)
{
    (void)state;
    trike_model *m;
    trike_diag d;
    assert_int_equal(trike_model_read_default(NULL, 0, &m, &d), TRIKE_OK);
    trike_road road;
    char msg[256];
    const double u = 8.0, h = 1e-3;
    assert_int_equal(trike_road_parse("haversine:height=0.03,length=0.5,start=2", u, &road, msg, sizeof msg), TRIKE_OK);
    const int nt = 3 * TRIKE_RIDE_BLOCK + 77;
    trike_ride a, b;
    assert_int_equal(trike_ride_run(m, u, &road, h, nt, &a, &d), TRIKE_OK);
    trike_ride_stream *rs;
    assert_int_equal(trike_ride_stream_open(m, u, &road, h, nt, &rs, &d), TRIKE_OK);
    assert_int_equal(trike_ride_stream_metrics(rs, &b), TRIKE_OK);
    assert_null(b.t);
    const double pa[8] = {a.road_amplitude, a.peak_ratio, a.settling_time, a.peak_acc, a.rms_acc, a.aw_rms, a.vdv, a.aw_rms_freq};
    const double pb[8] = {b.road_amplitude, b.peak_ratio, b.settling_time, b.peak_acc, b.rms_acc, b.aw_rms, b.vdv, b.aw_rms_freq};
    for (int k = 0; k < 8; k++)
        if (!(pa[k] == pb[k] || (isnan(pa[k]) && isnan(pb[k]))))
            fail_msg("metric %d: %.17g in one run, %.17g streamed", k, pa[k], pb[k]);
    assert_true(isfinite(a.settling_time)); /* the bump's settling pass ran */
    assert_int_equal(a.ntravel, trike_ride_stream_ntravel(rs));
    for (int q = 0; q < a.ntravel; q++) {
        assert_true(a.max_travel[q] == b.max_travel[q] && a.max_tyre[q] == b.max_tyre[q]);
        assert_string_equal(a.travel_name[q], trike_ride_stream_travel_name(rs, q));
    }
    assert_string_equal(a.comfort, b.comfort);
    double body[TRIKE_RIDE_BLOCK], accw[TRIKE_RIDE_BLOCK], tyre[TRIKE_RIDE_BLOCK * 8];
    for (int pass = 0; pass < 2; pass++) /* and again from sample 0 */
        for (int k0 = 0; k0 < nt; k0 += TRIKE_RIDE_BLOCK) {
            const int nk = nt - k0 < TRIKE_RIDE_BLOCK ? nt - k0 : TRIKE_RIDE_BLOCK;
            assert_int_equal(trike_ride_stream_fill(rs, k0, nk, NULL, NULL, body, NULL, accw, NULL, tyre), TRIKE_OK);
            assert_memory_equal(body, a.body + k0, nk * sizeof(double));
            assert_memory_equal(accw, a.accw + k0, nk * sizeof(double));
            assert_memory_equal(tyre, a.tyre + (size_t)k0 * a.ntravel, (size_t)nk * a.ntravel * sizeof(double));
        }
    /* blocks out of order are refused */
    assert_int_equal(trike_ride_stream_fill(rs, TRIKE_RIDE_BLOCK, 10, NULL, NULL, body, NULL, NULL, NULL, NULL), TRIKE_EINVAL);
    trike_ride_stream_free(rs);
    trike_ride_free(&a);
    trike_ride_free(&b);
    trike_road_free(&road);
    trike_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ride_stream),
        cmocka_unit_test(test_steady_start),
        cmocka_unit_test(test_ride_refuses_coarse_steps),
        cmocka_unit_test(test_wheel_lift),
        cmocka_unit_test(test_wk),
        cmocka_unit_test(test_road_spec_errors),
        cmocka_unit_test(test_haversine_convolution),
        cmocka_unit_test(test_iso8608),
        cmocka_unit_test(test_coherence_closed_form),
        cmocka_unit_test(test_two_paths),
        cmocka_unit_test(test_random_road_rms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
