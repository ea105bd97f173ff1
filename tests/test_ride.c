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

static void test_iso8608(void **state)
{
    (void)state;
    trike_road road;
    char msg[256];
    assert_int_equal(trike_road_parse("iso8608:C,seed=7", 10.0, &road, msg, sizeof msg), TRIKE_OK);
    /* the harmonics carry the class's variance over the band: Gd(n0) n0^2 (1/na - 1/nb) */
    double var = 0.0;
    for (int i = 0; i < TRIKE_ROAD_HARMONICS; i++)
        var += 0.5 * road.amp[i] * road.amp[i];
    double exact = 256e-6 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83); /* class C: 16e-6 x 4^2 */
    assert_true(fabs(var - exact) <= 1e-4 * exact);
    /* the profile's sample variance over 50 km matches it within the estimator's error: the
       variance is dominated by wavelengths up to 1/0.011 = 91 m, ~550 independent of them in
       50 km, so the relative standard error is ~ sqrt(2/550) = 6 %: 3 sigma = 18 % */
    double s2 = 0.0;
    int N = 0;
    for (double x = 0.0; x < 50000.0; x += 0.5, N++) {
        double z = trike_road_height(&road, x);
        s2 += z * z;
    }
    s2 /= N;
    assert_true(fabs(s2 - exact) <= 0.18 * exact);
    /* the estimated PSD: periodograms of 50 segments of 1024 m (dx = 0.25 m) averaged over the
       bins of a +-10 % band around n = 0.1 and n = 0.5 cycles/m, against Gd averaged over the
       same bins; with K segments and b bins the estimator's relative standard deviation is
       1/sqrt(K b) (chi-square with 2 K b degrees of freedom): 4 sigma */
    const int K = 50, L = 4096;
    const double dx = 0.25, len = L * dx;
    const double bands[2] = {0.1, 0.5};
    double *prof = malloc((size_t)K * L * sizeof *prof);
    assert_non_null(prof);
    for (int i = 0; i < K * L; i++)
        prof[i] = trike_road_height(&road, i * dx);
    for (int q = 0; q < 2; q++) {
        int j0 = (int)ceil(0.9 * bands[q] * len), j1 = (int)floor(1.1 * bands[q] * len), b = j1 - j0 + 1;
        double est = 0.0, ref = 0.0;
        for (int j = j0; j <= j1; j++)
            ref += trike_iso8608_psd(2, j / len) / b;
        for (int seg = 0; seg < K; seg++)
            for (int j = j0; j <= j1; j++) {
                double complex acc = 0.0, rot = cexp(-I * TWO_PI * j / (double)L), ph = 1.0;
                const double *z = prof + (size_t)seg * L;
                for (int i = 0; i < L; i++) {
                    acc += z[i] * ph;
                    ph *= rot;
                }
                /* one-sided PSD of a profile sampled at dx over length len */
                est += 2.0 * dx * dx / len * creal(acc * conj(acc)) / (K * b);
            }
        double sd = 1.0 / sqrt((double)K * b);
        if (!(fabs(est / ref - 1.0) <= 4.0 * sd))
            fail_msg("ISO 8608 PSD at n = %g: estimated %.4g, class C %.4g (%.1f sigma)", bands[q], est, ref,
                     fabs(est / ref - 1.0) / sd);
    }
    free(prof);
    /* class steps: each class 4x the previous */
    assert_true(fabs(trike_iso8608_psd(1, 0.1) / trike_iso8608_psd(0, 0.1) - 4.0) <= 1e-15);
    assert_true(fabs(trike_iso8608_psd(0, 0.1) - 16e-6) <= 1e-20);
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
    assert_int_equal(trike_road_parse("iso8608:C,seed=3", u, &road, msg, sizeof msg), TRIKE_OK);
    trike_ride ride;
    assert_int_equal(trike_ride_run(m, u, &road, 2e-3, 150001, &ride, &d), TRIKE_OK);
    double rel = fabs(ride.aw_rms - ride.aw_rms_freq) / ride.aw_rms_freq;
    print_message("class C at 40 km/h: a_w %.4g (time) vs %.4g (PSD) m/s^2\n", ride.aw_rms, ride.aw_rms_freq);
    assert_true(rel <= 0.06);
    trike_ride_free(&ride);
    trike_road_free(&road);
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
        {"haversine:0.05", "'0.05' is not KEY=VALUE"},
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
        cmocka_unit_test(test_wk),
        cmocka_unit_test(test_road_spec_errors),
        cmocka_unit_test(test_haversine_convolution),
        cmocka_unit_test(test_iso8608),
        cmocka_unit_test(test_random_road_rms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
