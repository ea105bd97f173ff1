/* Transfer function of one channel: poles, zeros, gain, coefficients, DC gain (trike/tf.h;
 * theory.md section 5).
 *
 * Zeros: lti/zeros.c (deflation of the infinite zeros, then one eigenvalue problem).
 *
 * Gain: k = H(s0) prod(s0 - p) / prod(s0 - z) at the real point s0 = 2 max(|p|, |z|) + 1,
 * where no factor is small. DC gain: poles and zeros with |.| <= sqrt(eps) max|p| are at the
 * origin (a defective double integrator is computed to about sqrt(eps) ||A||); with more of
 * them among the poles H(0) = +-inf, the sign of lim_{s->0+} s^q H(s); otherwise H(0) is one
 * Hessenberg solve at s = 0.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "linalg/eig.h"
#include "lti/minreal.h"
#include "lti/zeros.h"
#include "trike/freq.h"
#include "trike/tf.h"
#include "trike/status.h"

struct trike_tf_ws {
    int n, m, p;
    trike_ss siso;          /* the channel as an n x 1 x 1 system */
    trike_freq_ws *freq;
    trike_eigv eig;
    trike_zeros_ws zeros;
    trike_minreal_ws minreal;
    int full;                /* 1: keep the modes the channel cannot see */
    double complex *tmp;     /* n + 1 */
    double complex *all;     /* n: the eigenvalues of the whole A */
};

void trike_tf_ws_free(trike_tf_ws *ws)
{
    if (!ws)
        return;
    trike_ss_free(&ws->siso);
    trike_freq_ws_free(ws->freq);
    trike_eigv_free(&ws->eig);
    trike_zeros_ws_free(&ws->zeros);
    trike_minreal_ws_free(&ws->minreal);
    free(ws->tmp);
    free(ws->all);
    free(ws);
}

int trike_tf_ws_alloc(trike_tf_ws **out, int n, int m, int p)
{
    *out = NULL;
    if (n <= 0 || m <= 0 || p <= 0)
        return TRIKE_EINVAL;
    trike_tf_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    ws->n = n;
    ws->m = m;
    ws->p = p;
    size_t N = (size_t)n;
    int rc = trike_ss_alloc(&ws->siso, n, 1, 1, 0);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&ws->freq, n, 1, 1);
    if (rc == TRIKE_OK) rc = trike_eigv_alloc(&ws->eig, n);
    if (rc == TRIKE_OK) rc = trike_zeros_ws_alloc(&ws->zeros, n);
    if (rc == TRIKE_OK) rc = trike_minreal_ws_alloc(&ws->minreal, n);
    if (rc == TRIKE_OK && !(ws->tmp = malloc((N + 1) * sizeof(double complex))))
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK && !(ws->all = malloc(N * sizeof(double complex))))
        rc = TRIKE_ENOMEM;
    if (rc != TRIKE_OK) {
        trike_tf_ws_free(ws);
        return rc;
    }
    *out = ws;
    return TRIKE_OK;
}

int trike_tf_alloc(trike_tf *tf, int n)
{
    memset(tf, 0, sizeof *tf);
    if (n <= 0)
        return TRIKE_EINVAL;
    size_t N = (size_t)n;
    tf->poles = calloc(N, sizeof(double complex));
    tf->zeros = calloc(N, sizeof(double complex));
    tf->num = calloc(N + 1, sizeof(double));
    tf->den = calloc(N + 1, sizeof(double));
    tf->removed = calloc(N, sizeof(double complex));
    if (!tf->poles || !tf->zeros || !tf->num || !tf->den || !tf->removed) {
        trike_tf_free(tf);
        return TRIKE_ENOMEM;
    }
    tf->n = n;
    return TRIKE_OK;
}

void trike_tf_free(trike_tf *tf)
{
    if (!tf)
        return;
    free(tf->poles);
    free(tf->zeros);
    free(tf->num);
    free(tf->den);
    free(tf->removed);
    memset(tf, 0, sizeof *tf);
}

/* coefficients of prod (s - r_i), highest power first, into out[0..k] */
static void poly_from_roots(const double complex *r, int k, double scale, double complex *tmp,
                            double *out)
{
    tmp[0] = 1.0;
    for (int i = 1; i <= k; i++)
        tmp[i] = 0.0;
    for (int i = 0; i < k; i++)
        for (int j = i + 1; j >= 1; j--)
            tmp[j] -= r[i] * tmp[j - 1];
    for (int i = 0; i <= k; i++)
        out[i] = scale * creal(tmp[i]);
}

/* Zeros within the rounding level of the origin are at the origin. An m-fold zero at 0
 * computed backward stably spreads into a cluster of radius about (eps)^(1/m) S around it, S
 * the system's scale (the largest pole modulus), with its centroid at rounding size eps S. So
 * the m smallest computed zeros are set to exactly 0 when their radius is at most
 * (16 eps)^(1/m) S and their centroid within 64 eps S, for the largest such m (theory.md 5).
 * z sorted by modulus. Returns m. */
static int snap_origin(double complex *z, int nz, double S)
{
    int m = 0;
    double complex sum = 0.0;
    for (int k = 1; k <= nz; k++) {
        sum += z[k - 1];
        if (cabs(z[k - 1]) <= pow(16.0 * DBL_EPSILON, 1.0 / k) * S && cabs(sum) / k <= 64.0 * DBL_EPSILON * S)
            m = k;
    }
    for (int k = 0; k < m; k++)
        z[k] = 0.0;
    return m;
}

void trike_tf_ws_set_full(trike_tf_ws *ws, int full)
{
    ws->full = full != 0;
}

/* the transfer function, from the channel's minimal realization when reduce is set */
static int tf_compute_once(const trike_ss *sys, int input, int output, trike_tf *tf, trike_tf_ws *ws, int reduce)
{
    const int n = sys->n;
    if (n != ws->n || n != tf->n || sys->m != ws->m || sys->p != ws->p)
        return TRIKE_EDIM;
    if (input < 0 || input >= sys->m || output < 0 || output >= sys->p)
        return TRIKE_EINVAL;
    if (sys->E.data)
        return TRIKE_ENOTSUP;
    tf->input = input;
    tf->output = output;
    /* the channel */
    int rc = trike_ss_channel(sys, input, output, &ws->siso);
    if (rc != TRIKE_OK)
        return rc;
    double d = TRIKE_MAT_AT(ws->siso.D, 0, 0);
    rc = trike_freq_setup(&ws->siso, ws->freq);
    if (rc != TRIKE_OK)
        return rc;
    /* the channel's minimal realization (theory.md 5.1), unless every mode is wanted */
    const double *ar = ws->siso.A.data, *br = ws->siso.B.data, *cr = ws->siso.C.data;
    int nr = n, lda = ws->siso.A.ld;
    if (reduce) {
        rc = trike_siso_minreal(&ws->minreal, n, ws->siso.A.data, ws->siso.A.ld, ws->siso.B.data,
                                ws->siso.C.data, 1, &nr);
        if (rc != TRIKE_OK)
            return rc;
        if (nr < n) { /* else the channel itself is minimal: keep its own realization */
            ar = ws->minreal.a;
            br = ws->minreal.b;
            cr = ws->minreal.c;
            lda = ws->minreal.n;
        }
    }
    tf->minimal = reduce;
    /* poles: the reduced system's; the removed ones are the rest of A's eigenvalues */
    rc = nr > 0 ? trike_eigv_run(&ws->eig, nr, ar, lda, tf->poles) : TRIKE_OK;
    if (rc != TRIKE_OK)
        return rc;
    trike_sort_complex(tf->poles, nr);
    tf->npoles = nr;
    tf->nremoved = 0;
    if (nr < n) {
        rc = trike_eigv_run(&ws->eig, n, sys->A.data, sys->A.ld, ws->all);
        if (rc != TRIKE_OK)
            return rc;
        /* each kept pole claims its nearest eigenvalue of A; the unclaimed are removed */
        for (int i = 0; i < nr; i++) {
            int best = -1;
            for (int j = 0; j < n; j++)
                if (isfinite(creal(ws->all[j])) && (best < 0 || cabs(ws->all[j] - tf->poles[i]) <
                                                                  cabs(ws->all[best] - tf->poles[i])))
                    best = j;
            if (best >= 0)
                ws->all[best] = INFINITY;
        }
        for (int j = 0; j < n; j++)
            if (isfinite(creal(ws->all[j])))
                tf->removed[tf->nremoved++] = ws->all[j];
        trike_sort_complex(tf->removed, tf->nremoved);
    }
    /* zeros */
    int zero_tf = 0;
    rc = nr > 0 ? trike_siso_zeros(&ws->zeros, nr, ar, lda, br, cr, 1, d, tf->zeros, &tf->nzeros, &zero_tf)
                : TRIKE_OK;
    if (nr == 0) {
        tf->nzeros = 0;
        zero_tf = d == 0.0;
    }
    if (rc != TRIKE_OK)
        return rc;
    trike_sort_complex(tf->zeros, tf->nzeros);
    tf->identically_zero = zero_tf;
    tf->reldeg = tf->npoles - tf->nzeros;
    /* the poles' scale, for the origin and axis tests, the gain's point and the DC limit */
    double pmax = 0.0;
    for (int i = 0; i < tf->npoles; i++)
        pmax = fmax(pmax, cabs(tf->poles[i]));
    const double S = fmax(pmax, DBL_MIN);
    tf->zeros_at_origin = snap_origin(tf->zeros, tf->nzeros, S);
    if (tf->zeros_at_origin)
        trike_sort_complex(tf->zeros, tf->nzeros);
    const double t_axis = 16.0 * DBL_EPSILON * S;
    tf->zeros_on_axis = tf->zeros_rhp = 0;
    for (int i = 0; i < tf->nzeros; i++) {
        tf->zeros_on_axis += fabs(creal(tf->zeros[i])) <= t_axis;
        tf->zeros_rhp += creal(tf->zeros[i]) > t_axis;
    }
    tf->minimum_phase = tf->zeros_on_axis == 0 && tf->zeros_rhp == 0;
    /* gain */
    double big = pmax;
    for (int i = 0; i < tf->nzeros; i++)
        big = fmax(big, cabs(tf->zeros[i]));
    double complex s0 = 2.0 * big + 1.0, h0;
    rc = trike_freq_eval(ws->freq, s0, &h0);
    if (rc != TRIKE_OK)
        return rc == TRIKE_ESINGULAR ? TRIKE_ENOCONV : rc;
    double complex ratio = h0;
    for (int i = 0; i < tf->npoles || i < tf->nzeros; i++) {
        if (i < tf->npoles)
            ratio *= s0 - tf->poles[i];
        if (i < tf->nzeros)
            ratio /= s0 - tf->zeros[i];
    }
    tf->gain = zero_tf ? 0.0 : creal(ratio);
    /* coefficients */
    poly_from_roots(tf->poles, tf->npoles, 1.0, ws->tmp, tf->den);
    poly_from_roots(tf->zeros, tf->nzeros, tf->gain, ws->tmp, tf->num);
    tf->coeff_warning = tf->npoles > TRIKE_TF_COEFF_MAX_ORDER;
    /* DC gain */
    double at0 = sqrt(DBL_EPSILON) * S;
    int p0 = 0, z0 = 0;
    double complex lim = tf->gain;
    for (int i = 0; i < tf->npoles; i++) {
        if (cabs(tf->poles[i]) <= at0)
            p0++;
        else
            lim /= -tf->poles[i];
    }
    for (int i = 0; i < tf->nzeros; i++) {
        if (cabs(tf->zeros[i]) <= at0)
            z0++;
        else
            lim *= -tf->zeros[i];
    }
    tf->integrators = p0 - z0;
    if (zero_tf) {
        tf->dcgain = 0.0;
    } else if (tf->integrators > 0) {
        tf->dcgain = creal(lim) >= 0.0 ? INFINITY : -INFINITY;
    } else if (tf->integrators < 0) {
        tf->dcgain = 0.0;
    } else if (p0 > 0) {
        tf->dcgain = creal(lim); /* cancelling pole and zero at the origin */
    } else {
        double complex h;
        rc = trike_freq_eval(ws->freq, 0.0, &h);
        tf->dcgain = rc == TRIKE_OK ? creal(h) : creal(lim);
    }
    return TRIKE_OK;
}

/* The largest gap, relative to the largest |H|, between the factored form k prod(s - z) /
 * prod(s - p) and the channel's own H(s) (the refined Hessenberg solve on the whole A) at
 * s = j|lambda| and a decade either side for every eigenvalue of A: where a mode the
 * reduction removed was in fact seen by the channel, or a zero is spurious, H is wrong near
 * that mode's frequency. */
static double factored_gap(const trike_tf *tf, const trike_ss *sys, trike_tf_ws *ws)
{
    if (trike_eigv_run(&ws->eig, sys->n, sys->A.data, sys->A.ld, ws->all) != TRIKE_OK)
        return INFINITY;
    double gap = 0.0, scale = 0.0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < 3 * sys->n; i++) {
            const double complex s = I * fmax(cabs(ws->all[i / 3]), 1e-3) * (i % 3 == 0 ? 0.1 : i % 3 == 1 ? 1.0 : 10.0);
            double complex h;
            if (trike_freq_eval(ws->freq, s, &h) != TRIKE_OK || !isfinite(cabs(h)))
                continue; /* a pole on the axis: no value to compare */
            if (pass == 0) {
                scale = fmax(scale, cabs(h));
                continue;
            }
            double complex f = tf->gain;
            for (int k = 0; k < tf->nzeros; k++)
                f *= s - tf->zeros[k];
            for (int k = 0; k < tf->npoles; k++)
                f /= s - tf->poles[k];
            gap = fmax(gap, cabs(f - h));
        }
    return scale > 0.0 ? gap / scale : 0.0;
}

/* A check of the result against H itself: a reduction whose factored form misses H by more
 * than 1e-6 of its size (theory.md 5.1: the default vehicle's road_rear_left ->
 * tyre_force_front lost the wobble its steer-displaced load lets the output see, and was off
 * by a factor of 3 at 32 rad/s) is not used, and the channel's whole realization is. */
#define TF_GAP_MAX 1e-6

int trike_tf_compute(const trike_ss *sys, int input, int output, trike_tf *tf, trike_tf_ws *ws)
{
    int rc = tf_compute_once(sys, input, output, tf, ws, !ws->full);
    tf->fit = 0.0;
    if (rc != TRIKE_OK || tf->identically_zero)
        return rc;
    tf->fit = factored_gap(tf, sys, ws);
    if (tf->fit > TF_GAP_MAX && !ws->full && tf->nremoved > 0) {
        rc = tf_compute_once(sys, input, output, tf, ws, 0);
        if (rc == TRIKE_OK)
            tf->fit = factored_gap(tf, sys, ws);
    }
    return rc;
}

double complex trike_tf_eval_coeffs(const trike_tf *tf, double complex s)
{
    double complex nu = 0.0, de = 0.0;
    for (int i = 0; i <= tf->nzeros; i++)
        nu = nu * s + tf->num[i];
    for (int i = 0; i <= tf->npoles; i++)
        de = de * s + tf->den[i];
    return nu / de;
}

/* arg of jw - r on the branch continuous in w; at w -> 0+ a root at the origin gives +pi/2.
 * For a root in the right half-plane jw - r has a negative real part and turns clockwise
 * through -pi as w passes Im r: there the branch is (-3 pi/2, -pi/2], where atan2's jumps
 * from -pi to +pi. */
static double factor_arg(double w, double complex r)
{
    if (w == 0.0 && r == 0.0)
        return M_PI / 2.0;
    const double a = atan2(w - cimag(r), -creal(r));
    return creal(r) > 0.0 && a > 0.0 ? a - 2.0 * M_PI : a;
}

/* atan2(y, x) to 3e-8 rad, for choosing a branch only: atan on [0, 1] by Abramowitz & Stegun
 * 4.4.49 (|error| <= 2e-8), the octants by symmetry. 5x cheaper than libm's, and a phase
 * summed over a hundred roots stays within 1e-5 rad of the exact sum, far inside the half
 * turn the branch choice allows. */
static double atan2_branch(double y, double x)
{
    const double ax = fabs(x), ay = fabs(y);
    const double mx = fmax(ax, ay), mn = fmin(ax, ay);
    if (mx == 0.0)
        return atan2(y, x); /* the signed zeros' conventions */
    const double t = mn / mx, t2 = t * t;
    double a = t * (1.0 + t2 * (-0.3333314528 + t2 * (0.1999355085 + t2 * (-0.1420889944 + t2 * (0.1065626393 +
                      t2 * (-0.0752896400 + t2 * (0.0429096138 + t2 * (-0.0161657367 + t2 * 0.0028662257))))))));
    if (ay > ax)
        a = M_PI / 2.0 - a;
    if (x < 0.0)
        a = M_PI - a;
    a = y < 0.0 || (y == 0.0 && signbit(y)) ? -a : a;
    return x < 0.0 && a > 0.0 ? a - 2.0 * M_PI : a; /* factor_arg's branch for x = -Re r < 0 */
}

/* the sum of the factors' phases at w: exactly, or (fast) to pick a branch */
static double factor_phase(const trike_tf *tf, double w, int fast)
{
    double ph = tf->gain < 0.0 ? M_PI : 0.0;
    for (int i = 0; i < tf->nzeros; i++)
        ph += fast && !(w == 0.0 && tf->zeros[i] == 0.0) ? atan2_branch(w - cimag(tf->zeros[i]), -creal(tf->zeros[i]))
                                                         : factor_arg(w, tf->zeros[i]);
    for (int i = 0; i < tf->npoles; i++)
        ph -= fast && !(w == 0.0 && tf->poles[i] == 0.0) ? atan2_branch(w - cimag(tf->poles[i]), -creal(tf->poles[i]))
                                                         : factor_arg(w, tf->poles[i]);
    return ph;
}

/* the branch whose low-frequency limit (w -> 0+) lies in (-180, 180] deg, as the offset in
 * degrees to add to the factors' phase: a positive DC gain starts at 0 deg, not 360. A limit
 * of exactly 180 deg (s^2, two zeros at the origin) is 180 however it rounds: pi in degrees
 * is 180.00000000000003, which took the branch below, and a quarter car's road -> body_acc
 * ran -180 -> -450 deg where MATLAB shows +180 -> -90 (issue 25). */
static double branch_offset(const trike_tf *tf)
{
    return -360.0 * ceil((factor_phase(tf, 0.0, 0) * (180.0 / M_PI) - 180.0) / 360.0 - 1e-9);
}

/* arg h on the branch of the factors' continuous phase; that phase itself where h is 0 or
 * not finite */
static double phase_deg(const trike_tf *tf, double w, double complex h, double offset)
{
    const double deg = 180.0 / M_PI;
    if (h != 0.0 && isfinite(creal(h)) && isfinite(cimag(h))) {
        const double a = carg(h) * deg, phd = factor_phase(tf, w, 1) * deg + offset;
        return a + 360.0 * nearbyint((phd - a) / 360.0);
    }
    return factor_phase(tf, w, 0) * deg + offset;
}

double trike_tf_phase_deg(const trike_tf *tf, double w, double complex h)
{
    return phase_deg(tf, w, h, branch_offset(tf));
}

void trike_tf_auto_grid(const trike_tf *tf, double *w, int nw)
{
    double lo = INFINITY, hi = 0.0;
    for (int i = 0; i < tf->npoles + tf->nzeros; i++) {
        double r = cabs(i < tf->npoles ? tf->poles[i] : tf->zeros[i - tf->npoles]);
        if (r > 0.0 && isfinite(r)) {
            lo = fmin(lo, r);
            hi = fmax(hi, r);
        }
    }
    if (!(hi > 0.0)) {
        lo = 1.0;
        hi = 1.0;
    }
    double a = log10(lo) - 1.0, b = log10(hi) + 1.0;
    for (int i = 0; i < nw; i++)
        w[i] = nw > 1 ? pow(10.0, a + (b - a) * i / (nw - 1)) : pow(10.0, a);
}

int trike_bode_alloc(trike_bode *b, int nw, int m, int p)
{
    memset(b, 0, sizeof *b);
    if (nw <= 0 || m <= 0 || p <= 0)
        return TRIKE_EINVAL;
    size_t N = (size_t)nw;
    b->w = malloc(N * sizeof(double));
    b->h = malloc(N * sizeof(double complex));
    b->mag = malloc(N * sizeof(double));
    b->mag_db = malloc(N * sizeof(double));
    b->phase_deg = malloc(N * sizeof(double));
    b->g = malloc((size_t)m * (size_t)p * sizeof(double complex));
    if (!b->w || !b->h || !b->mag || !b->mag_db || !b->phase_deg || !b->g) {
        trike_bode_free(b);
        return TRIKE_ENOMEM;
    }
    b->cap = nw;
    return TRIKE_OK;
}

void trike_bode_free(trike_bode *b)
{
    if (!b)
        return;
    free(b->w);
    free(b->h);
    free(b->mag);
    free(b->mag_db);
    free(b->phase_deg);
    free(b->g);
    memset(b, 0, sizeof *b);
}

/* Unwrapping along the grid (theory.md 4.4): the factors' phase fixes the branch at every
 * point, but one point may instead take the branch nearest its predecessor's phase when no
 * factor can turn by a quarter turn over the step: |d arg(jw - r)/dw| = |Re r| / |jw - r|^2,
 * so over a segment [w_a, w_b] of increasing frequencies with largest step dw the turn of a
 * step is at most dw sum_r |Re r| / min_w |jw - r|^2. Where that bound is below pi/2 (and
 * the grid rises) the points follow each other, and the factors' phase is evaluated at the
 * segment's ends instead of at every point: O(n) per segment rather than per point. The
 * segment's last point is checked against the factors, and a segment that disagrees (the
 * computed roots do not match H: a channel of rounding noise, spurious roots) is placed point
 * by point. Channels with fewer than 8 roots are always placed point by point. */
#define PHASE_SEGMENT 32
_Static_assert(TRIKE_BODE_BLOCK % PHASE_SEGMENT == 0, "a block holds whole phase segments");
#define PHASE_MIN_ROOTS 8 /* fewer roots: the factors are cheap at every point */

static double turn_bound(const double complex *r, int n, double wa, double wb, double dw)
{
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        const double d = fabs(creal(r[i])), y = cimag(r[i]);
        const double gap = y < wa ? wa - y : y > wb ? y - wb : 0.0, m2 = d * d + gap * gap;
        if (m2 == 0.0)
            return INFINITY; /* a root on the axis inside the segment */
        sum += d / m2;
    }
    return dw * sum;
}

/* points w[0..n) may follow each other: increasing, and every step turns the phase less than
 * a quarter turn */
static int follows(const trike_tf *tf, const double *w, int n)
{
    double dw = 0.0;
    for (int k = 1; k < n; k++) {
        if (!(w[k] > w[k - 1]))
            return 0;
        dw = fmax(dw, w[k] - w[k - 1]);
    }
    const double b = turn_bound(tf->poles, tf->npoles, w[0], w[n - 1], dw) +
                     turn_bound(tf->zeros, tf->nzeros, w[0], w[n - 1], dw);
    return b < M_PI / 2.0;
}

int trike_bode_compute_range(const trike_tf *tf, trike_freq_ws *fw, const double *w, int nw, int k0, int k1,
                             trike_bode *b)
{
    /* whole blocks, or the grid's last part: a range ending inside a phase segment would not
       check that segment's end against the factors, as the whole grid does */
    if (nw < 0 || k0 < 0 || k1 < k0 || k1 > nw || k1 - k0 > b->cap || k0 % TRIKE_BODE_BLOCK != 0 ||
        (k1 != nw && k1 % TRIKE_BODE_BLOCK != 0))
        return TRIKE_EDIM;
    int status = TRIKE_OK;
    b->nw = k1 - k0;
    const double offset = branch_offset(tf), deg = 180.0 / M_PI;
    /* b holds the points k0..k1-1 of the grid at 0..; a phase segment never spans two ranges
       (TRIKE_BODE_BLOCK is a multiple of PHASE_SEGMENT), so a range's numbers are the whole
       grid's bit for bit */
    double *ph = b->phase_deg;
    int chained = 0, seg0 = 0; /* this segment's points follow their predecessors; its first */
    for (int k = k0; k < k1; k++) {
        if (!isfinite(w[k]))
            return TRIKE_EDOMAIN;
        const int i = k - k0;
        b->w[i] = w[k];
        int rc = trike_freq_eval(fw, I * w[k], b->g);
        if (rc == TRIKE_ESINGULAR) {
            status = rc;
        } else if (rc != TRIKE_OK) {
            return rc;
        }
        const int siso = trike_freq_inputs(fw) == 1 && trike_freq_outputs(fw) == 1;
        double complex h = siso ? b->g[0]
                                : b->g[tf->output + (size_t)tf->input * (size_t)trike_freq_outputs(fw)];
        b->h[i] = h;
        b->mag[i] = cabs(h);
        b->mag_db[i] = b->mag[i] > 0.0 ? 20.0 * log10(b->mag[i]) : -INFINITY;
        if (k % PHASE_SEGMENT == 0) { /* the segment from this point to the next segment's first */
            seg0 = k;
            chained = tf->npoles + tf->nzeros >= PHASE_MIN_ROOTS && nw - k > 1 &&
                      follows(tf, w + k, nw - k < PHASE_SEGMENT + 1 ? nw - k : PHASE_SEGMENT + 1);
        }
        const int usable = h != 0.0 && isfinite(creal(h)) && isfinite(cimag(h));
        if (chained && k % PHASE_SEGMENT != 0 && usable && isfinite(ph[i - 1])) {
            const double a = carg(h) * deg;
            ph[i] = a + 360.0 * nearbyint((ph[i - 1] - a) / 360.0);
        } else {
            ph[i] = phase_deg(tf, w[k], h, offset);
        }
        /* a chained segment's last point must be where the factors place it; where they do
         * not (a channel whose computed roots do not match H), every point of the segment is
         * placed by the factors, as without chaining */
        if (chained && k > seg0 && (k % PHASE_SEGMENT == PHASE_SEGMENT - 1 || k == nw - 1) &&
            phase_deg(tf, w[k], h, offset) != ph[i])
            for (int j = seg0 + 1; j <= k; j++)
                ph[j - k0] = phase_deg(tf, w[j], b->h[j - k0], offset);
    }
    return status;
}

int trike_bode_compute(const trike_tf *tf, trike_freq_ws *fw, const double *w, int nw,
                       trike_bode *b)
{
    if (nw > b->cap || nw < 0)
        return TRIKE_EDIM;
    return trike_bode_compute_range(tf, fw, w, nw, 0, nw, b);
}
