/* Road profiles (trike/road.h, theory.md 12.1).
 *
 * Random roads (ISO 8608:2016) are sums of lines at n_i = i / L cycles/m over the ISO band
 * 0.011 <= n <= 2.83, L the period. Line i of path a has the complex amplitude
 *   Z_a(n_i) = A_i sum_b L_ab(n_i) e^(j phi_bi),   A_i = sqrt(2 Gd(n_i) / L) / sinc^2(n_i dx),
 * phi_bi independent uniform phases (one seeded stream per path b), and L(n) the lower
 * Cholesky factor of the paths' coherence matrix Gamma_ab(n) = gamma(n, |y_a - y_b|), so that
 * E[Z_a conj(Z_b)] = A_i^2 Gamma_ab: the cross-spectrum Gd(n) gamma. Path 0 (the centre line)
 * comes first, so L_00 = 1 and its profile depends only on its own phases. The profile is
 * z_a(x) = sum_i |..| cos(2 pi n_i x + arg ..), evaluated at x_k = k dx, dx = 1/32 m, by one
 * inverse real FFT of 2^k points (FFTW, O(N log N)), and read between samples by linear
 * interpolation, whose gain on a line at n is sinc^2(n dx) (hence the division above).
 *
 * The coherence of an isotropic surface (Robson, "Road surface description and vehicle
 * response", Int. J. Vehicle Design 1 (1979); the isotropic model of Kropac and Mucka, "Model
 * of coherence function of road unevenness in parallel tracks", Vehicle System Dynamics 2009):
 * the profile PSD Gd(n) ~ n^-2 comes from a 2-D spectrum S(k) ~ |k|^-3, and two tracks B apart
 * have the cross-spectrum int S(sqrt(k1^2 + k2^2)) cos(k2 B) dk2 = 2 (B / k1) K1(k1 B) against
 * the profile's 2 / k1^2, so gamma = x K1(x) with x = k1 B = 2 pi n B (theory.md 12.1). */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/road.h"
#include "trike/status.h"
#include "linalg/consts.h"
#include "vehicle/road_gen.h"

#define ISO_N_LO 0.011 /* cycles/m: the ISO 8608 band */
#define ISO_N_HI 2.83

/* FFTW's planner is not thread-safe (its execute is): plans are made and destroyed under
 * this lock */
static pthread_mutex_t fftw_lock = PTHREAD_MUTEX_INITIALIZER;

double trike_iso8608_psd(int k, double n)
{
    return 16e-6 * pow(4.0, k) * pow(n / 0.1, -2.0);
}

/* x K1(x) = int_0^inf x cosh(t) exp(-x cosh t) dt (Abramowitz and Stegun 9.6.24) by the
 * trapezoidal rule with step h = 1/16: the integrand is analytic in |Im t| < pi/2 and decays
 * doubly exponentially, so the rule's error is of the order exp(-pi^2 / h), far below
 * rounding; the sum stops where the terms fall below e^-40 of the first. */
double trike_xk1(double x)
{
    if (!(x >= 0.0))
        return NAN;
    if (x < 1e-9) /* x K1(x) = 1 + (x^2 / 2) (ln(x / 2) + 0.077) + O(x^4 ln x): 1 to rounding */
        return 1.0;
    if (x > 745.0)
        return 0.0;
    const double h = 1.0 / 16.0;
    double s = 0.5 * x * exp(-x);
    for (int k = 1;; k++) {
        double c = cosh(k * h);
        if (x * (c - 1.0) > 40.0) /* the rest is below e^-40 of the first term */
            break;
        s += x * c * exp(-x * c);
    }
    return h * s;
}

double trike_road_coherence(const trike_road *r, double n, double separation)
{
    if (r->kind != TRIKE_ROAD_ISO8608 || r->single)
        return 1.0;
    return trike_xk1(TRIKE_TWO_PI * fabs(n * separation));
}

void trike_road_free(trike_road *road)
{
    if (!road)
        return;
    free(road->px);
    free(road->ph);
    free(road->prof);
    road->px = road->ph = road->prof = NULL;
}

/* one stream of uniform phases per path (splitmix64, Steele, Lea and Flood, OOPSLA 2014) */
static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/* the lower Cholesky factor of the np x np coherence matrix g (column-major, unit diagonal,
 * positive semidefinite): a pivot below 1e-12 (paths whose lines are coherent to rounding)
 * is taken as zero, with its column */
static void chol_psd(int np, const double *g, double *l)
{
    for (int j = 0; j < np; j++) {
        double d = g[j + j * np];
        for (int k = 0; k < j; k++)
            d -= l[j + k * np] * l[j + k * np];
        const double ljj = d > 1e-12 ? sqrt(d) : 0.0;
        l[j + j * np] = ljj;
        for (int i = j + 1; i < np; i++) {
            double s = g[i + j * np];
            for (int k = 0; k < j; k++)
                s -= l[i + k * np] * l[j + k * np];
            l[i + j * np] = ljj > 0.0 ? s / ljj : 0.0;
        }
        for (int i = 0; i < j; i++)
            l[i + j * np] = 0.0;
    }
}

/* fills r->prof (npath x (nsamp + 1)) and r->rms from the class, seed, period and paths */
int trike_road_generate(trike_road *r)
{
    const long N = r->nsamp, H = N / 2 + 1;
    const int np = r->npath;
    const double L = r->period, dx = L / (double)N, dn = 1.0 / L;
    free(r->prof);
    r->prof = malloc((size_t)np * (size_t)(N + 1) * sizeof *r->prof);
    const long i0 = (long)ceil(ISO_N_LO * L), i1 = (long)floor(ISO_N_HI * L), nl = i1 - i0 + 1;
    /* per line: the paths' phasors and the coherence's Cholesky factor (the band is a small
       part of the spectrum: 2.8 L lines against N / 2 = 16 L) */
    double complex *ph = malloc((size_t)nl * (size_t)np * sizeof *ph);
    double *chol = malloc((size_t)nl * (size_t)(np * np) * sizeof *chol);
    double complex *buf = malloc((size_t)H * sizeof *buf);
    double *out = malloc((size_t)N * sizeof *out);
    fftw_plan plan = NULL;
    if (r->prof && ph && chol && buf && out) {
        pthread_mutex_lock(&fftw_lock);
        plan = fftw_plan_dft_c2r_1d((int)N, (fftw_complex *)buf, out, FFTW_ESTIMATE);
        pthread_mutex_unlock(&fftw_lock);
    }
    if (!plan) {
        free(ph);
        free(chol);
        free(buf);
        free(out);
        free(r->prof);
        r->prof = NULL;
        return TRIKE_ENOMEM;
    }
    uint64_t st[TRIKE_ROAD_MAX_PATHS];
    for (int b = 0; b < np; b++)
        st[b] = ((uint64_t)r->seed << 8) | (uint64_t)b;
    double g[TRIKE_ROAD_MAX_PATHS * TRIKE_ROAD_MAX_PATHS];
    double var = 0.0;
    for (long q = 0; q < nl; q++) {
        const double n = (double)(i0 + q) * dn;
        var += trike_iso8608_psd(r->iso_class, n) * dn;
        for (int b = 0; b < np; b++)
            ph[q * np + b] = cexp(I * TRIKE_TWO_PI * (double)(splitmix(&st[b]) >> 11) * 0x1p-53);
        for (int a = 0; a < np; a++)
            for (int b = 0; b < np; b++)
                g[a + b * np] = a == b ? 1.0 : trike_xk1(TRIKE_TWO_PI * n * fabs(r->path_y[a] - r->path_y[b]));
        chol_psd(np, g, chol + (size_t)q * (size_t)(np * np));
    }
    for (int a = 0; a < np; a++) {
        memset(buf, 0, (size_t)H * sizeof *buf);
        for (long q = 0; q < nl; q++) {
            const long i = i0 + q;
            const double n = (double)i * dn, s = sin(M_PI * n * dx) / (M_PI * n * dx);
            const double amp = sqrt(2.0 * trike_iso8608_psd(r->iso_class, n) * dn) / (s * s);
            const double *l = chol + (size_t)q * (size_t)(np * np);
            double complex z = 0.0;
            for (int b = 0; b <= a; b++)
                z += l[a + b * np] * ph[q * np + b];
            buf[i] = 0.5 * amp * z; /* the c2r sum counts each line twice */
        }
        fftw_execute(plan);
        double *p = r->prof + (size_t)a * (size_t)(N + 1);
        memcpy(p, out, (size_t)N * sizeof *p);
        p[N] = p[0];
    }
    pthread_mutex_lock(&fftw_lock);
    fftw_destroy_plan(plan);
    pthread_mutex_unlock(&fftw_lock);
    free(ph);
    free(chol);
    free(buf);
    free(out);
    r->rms = sqrt(var);
    return TRIKE_OK;
}

double trike_road_height(const trike_road *r, double x)
{
    switch (r->kind) {
    case TRIKE_ROAD_HAVERSINE: {
        double z = 0.0;
        for (int i = 0; i < r->nbumps; i++) {
            double s = (x - r->start[i]) / r->length[i];
            if (s >= 0.0 && s <= 1.0)
                z += r->height[i] * 0.5 * (1.0 - cos(TRIKE_TWO_PI * s));
        }
        return z;
    }
    case TRIKE_ROAD_SINE:
        return x >= 0.0 ? r->amplitude * sin(TRIKE_TWO_PI * x / r->wavelength) : 0.0;
    case TRIKE_ROAD_ISO8608:
        return trike_road_height_on(r, 0, x);
    case TRIKE_ROAD_PROFILE: {
        if (x <= r->px[0])
            return r->ph[0];
        if (x >= r->px[r->nprof - 1])
            return r->ph[r->nprof - 1];
        int lo = 0, hi = r->nprof - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (r->px[mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
        double t = (x - r->px[lo]) / (r->px[hi] - r->px[lo]);
        return r->ph[lo] + t * (r->ph[hi] - r->ph[lo]);
    }
    }
    return 0.0;
}

double trike_road_amplitude(const trike_road *r)
{
    double a = 0.0;
    switch (r->kind) {
    case TRIKE_ROAD_HAVERSINE:
        for (int i = 0; i < r->nbumps; i++)
            a = fmax(a, fabs(r->height[i]));
        return a;
    case TRIKE_ROAD_SINE:
        return fabs(r->amplitude);
    case TRIKE_ROAD_ISO8608:
        return r->rms;
    case TRIKE_ROAD_PROFILE:
        for (int i = 0; i < r->nprof; i++)
            a = fmax(a, fabs(r->ph[i]));
        return a;
    }
    return a;
}

double trike_road_height_on(const trike_road *r, int p, double x)
{
    if (r->kind != TRIKE_ROAD_ISO8608)
        return trike_road_height(r, x);
    if (p < 0 || p >= r->npath || !isfinite(x))
        return NAN;
    /* periodic: the sample index modulo nsamp, then linear interpolation */
    const double N = (double)r->nsamp;
    double t = fmod(x * TRIKE_ROAD_SAMPLES_PER_M, N);
    if (t < 0.0)
        t += N;
    long i = (long)t;
    if (i >= r->nsamp)
        i = r->nsamp - 1;
    const double f = t - (double)i, *z = r->prof + (size_t)p * (size_t)(r->nsamp + 1);
    return z[i] + f * (z[i + 1] - z[i]);
}

int trike_road_path(const trike_road *r, double y)
{
    if (r->kind != TRIKE_ROAD_ISO8608 || r->single)
        return 0;
    for (int p = 0; p < r->npath; p++)
        if (fabs(r->path_y[p] - y) <= 1e-9)
            return p;
    return -1;
}

int trike_road_realize(const trike_road *road, int ny, const double *y, double distance, trike_road *out,
                       char *msg, size_t size)
{
    *out = *road;
    out->px = out->ph = out->prof = NULL;
    if (road->kind == TRIKE_ROAD_PROFILE) {
        out->px = malloc((size_t)road->nprof * sizeof *out->px);
        out->ph = malloc((size_t)road->nprof * sizeof *out->ph);
        if (!out->px || !out->ph) {
            trike_road_free(out);
            return TRIKE_ENOMEM;
        }
        memcpy(out->px, road->px, (size_t)road->nprof * sizeof *out->px);
        memcpy(out->ph, road->ph, (size_t)road->nprof * sizeof *out->ph);
        return TRIKE_OK;
    }
    if (road->kind != TRIKE_ROAD_ISO8608)
        return TRIKE_OK;
    out->npath = 1;
    out->path_y[0] = 0.0;
    for (int i = 0; i < ny && !road->single; i++) {
        if (!isfinite(y[i])) {
            snprintf(msg, size, "a wheel path's lateral position is not finite");
            return TRIKE_EINVAL;
        }
        if (trike_road_path(out, y[i]) >= 0)
            continue;
        if (out->npath == TRIKE_ROAD_MAX_PATHS) {
            snprintf(msg, size, "the road has at most %d wheel paths", TRIKE_ROAD_MAX_PATHS);
            return TRIKE_EINVAL;
        }
        out->path_y[out->npath++] = y[i];
    }
    if (distance > out->period) { /* no silent repeats: the period covers the ride */
        snprintf(msg, size, "the random road's period (%.15g m) is shorter than the ride's %.15g m: give a longer "
                 "length= (at most 524288 m)", road->period, distance);
        return TRIKE_EINVAL;
    }
    if (out->npath == 1 && road->prof) { /* the centre line alone: the parsed profile */
        const size_t len = (size_t)(road->nsamp + 1);
        if (!(out->prof = malloc(len * sizeof *out->prof)))
            return TRIKE_ENOMEM;
        memcpy(out->prof, road->prof, len * sizeof *out->prof);
        return TRIKE_OK;
    }
    return trike_road_generate(out);
}

