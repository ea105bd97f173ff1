/* Stability margins of a SISO loop L(s) = c (sI - A)^-1 b + d in negative feedback
 * (trike/margin.h; theory.md section 6).
 *
 * Gain crossovers. |L(jw)| = 1 exactly when jw is an eigenvalue of the Hamiltonian matrix
 * (R = 1 - d^2, gamma = 1; Boyd, Balakrishnan & Kabamba, Math. Control Signals Systems 2
 * (1989) 207-219; Bruinsma & Steinbuch, Systems & Control Letters 14 (1990) 287-293)
 *     H = [ A + b d c / R      b b^T / R         ]
 *         [ -c^T c / R         -(A + b d c / R)^T ].
 * When |d| = 1 to working precision R vanishes and H does not exist; the crossings are then
 * found on a dense logarithmic grid instead (a documented fallback, not the rule).
 * Phase crossovers. Im L(jw) = 0 exactly when L(jw) = L(-jw), i.e. jw is a zero of
 *     L(s) - L(-s) = [c c] (sI - diag(A, -A))^-1 [b; b]       (d cancels),
 * found with the SISO zero routine (lti/zeros.c).
 * Each candidate w > 0 with a nearly imaginary eigenvalue/zero is refined by Brent's method
 * on f(w) = log|L(jw)| or f(w) = Im L(jw) / |L(jw)|, bracketed around the candidate, and kept
 * only if f vanishes there (|f| <= 1e-8 after refinement). The exact methods do not depend
 * on a frequency grid, so crossings between grid points, or close together, are found. A
 * 1000-point logarithmic scan from 1e-3 min|p| to 1e3 max|p| follows as a safety net: it
 * adds (refined) any sign change the eigenvalue methods missed through a rank decision,
 * e.g. a phase crossing of a lightly damped chain far above its resonances. Phase crossings
 * where |L| is below 1e-13 of the response's peak on the scan are rounding noise (the sign
 * of Im L there is not significant) and are dropped.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "linalg/eig.h"
#include "lti/minreal.h"
#include "trike/tf.h"
#include "lti/zeros.h"
#include "trike/freq.h"
#include "trike/margin.h"
#include "trike/status.h"

struct trike_margins_ws {
    int n, m, p;
    trike_ss siso;
    trike_freq_ws *freq;
    trike_eigv eig2;         /* 2n: Hamiltonian; also n: closed loop */
    trike_zeros_ws zeros2;   /* 2n: L(s) - L(-s) */
    double *h;               /* 2n x 2n */
    double *b2, *c2;         /* 2n */
    double complex *lam;     /* 2n */
    lapack_int *ipiv;        /* n: L(0) on the minimal realization */
    trike_minreal_ws minreal;
    trike_tf_ws *tfws;       /* the check of the reduction (trike_tf_compute's) */
    trike_tf tf;
};

void trike_margins_ws_free(trike_margins_ws *ws)
{
    if (!ws)
        return;
    trike_ss_free(&ws->siso);
    trike_freq_ws_free(ws->freq);
    trike_minreal_ws_free(&ws->minreal);
    trike_tf_ws_free(ws->tfws);
    trike_tf_free(&ws->tf);
    trike_eigv_free(&ws->eig2);
    trike_zeros_ws_free(&ws->zeros2);
    free(ws->h);
    free(ws->b2);
    free(ws->c2);
    free(ws->lam);
    free(ws->ipiv);
    free(ws);
}

int trike_margins_ws_alloc(trike_margins_ws **out, int n, int m, int p)
{
    *out = NULL;
    if (n <= 0 || m <= 0 || p <= 0)
        return TRIKE_EINVAL;
    trike_margins_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    ws->n = n;
    ws->m = m;
    ws->p = p;
    size_t N2 = 2 * (size_t)n;
    int rc = trike_ss_alloc(&ws->siso, n, 1, 1, 0);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&ws->freq, n, 1, 1);
    if (rc == TRIKE_OK) rc = trike_eigv_alloc(&ws->eig2, 2 * n);
    if (rc == TRIKE_OK) rc = trike_zeros_ws_alloc(&ws->zeros2, 2 * n);
    if (rc == TRIKE_OK) rc = trike_minreal_ws_alloc(&ws->minreal, n);
    if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&ws->tfws, n, m, p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&ws->tf, n);
    if (rc == TRIKE_OK) {
        ws->h = malloc(N2 * N2 * sizeof(double));
        ws->b2 = malloc(N2 * sizeof(double));
        ws->c2 = malloc(N2 * sizeof(double));
        ws->lam = malloc(N2 * sizeof(double complex));
        ws->ipiv = malloc((size_t)n * sizeof *ws->ipiv);
        if (!ws->h || !ws->b2 || !ws->c2 || !ws->lam || !ws->ipiv)
            rc = TRIKE_ENOMEM;
    }
    if (rc != TRIKE_OK) {
        trike_margins_ws_free(ws);
        return rc;
    }
    *out = ws;
    return TRIKE_OK;
}

int trike_margins_alloc(trike_margins *mg, int n)
{
    memset(mg, 0, sizeof *mg);
    if (n <= 0)
        return TRIKE_EINVAL;
    mg->cap = 2 * n + 2;
    mg->cross = calloc((size_t)mg->cap, sizeof *mg->cross);
    if (!mg->cross)
        return TRIKE_ENOMEM;
    return TRIKE_OK;
}

void trike_margins_free(trike_margins *mg)
{
    if (!mg)
        return;
    free(mg->cross);
    memset(mg, 0, sizeof *mg);
}

static double complex loop_at(trike_margins_ws *ws, double w)
{
    double complex h;
    if (trike_freq_eval(ws->freq, I * w, &h) != TRIKE_OK)
        return INFINITY;
    return h;
}

/* f for the two kinds of crossing */
static double fval(trike_margins_ws *ws, trike_crossing_kind kind, double w)
{
    double complex h = loop_at(ws, w);
    if (!isfinite(creal(h)) || !isfinite(cimag(h)) || h == 0.0)
        return NAN;
    return kind == TRIKE_CROSS_GAIN ? log(cabs(h)) : cimag(h) / cabs(h);
}

/* Brent's method (Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4) on
 * [a, b] with f(a) f(b) <= 0, to a relative tolerance of 2 eps in w. */
static double brent(trike_margins_ws *ws, trike_crossing_kind kind, double a, double b, double fa,
                    double fb)
{
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        double tol = 2.0 * DBL_EPSILON * fabs(b) + DBL_MIN, m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0)
            return b;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double s = fb / fa, p, q, r;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        fb = fval(ws, kind, b);
        if (isnan(fb))
            return NAN;
    }
    return b;
}

/* refines a candidate frequency w0; returns the crossing frequency or NAN if there is none */
static double polish(trike_margins_ws *ws, trike_crossing_kind kind, double w0)
{
    double f0 = fval(ws, kind, w0);
    if (isnan(f0))
        return NAN;
    if (f0 == 0.0)
        return w0;
    for (double delta = 1e-12; delta <= 1e-2; delta *= 10.0) {
        double lo = w0 * (1.0 - delta), hi = w0 * (1.0 + delta);
        double flo = fval(ws, kind, lo), fhi = fval(ws, kind, hi);
        if (isnan(flo) || isnan(fhi))
            return NAN;
        if ((flo <= 0 && f0 >= 0) || (flo >= 0 && f0 <= 0))
            return brent(ws, kind, lo, w0, flo, f0);
        if ((fhi <= 0 && f0 >= 0) || (fhi >= 0 && f0 <= 0))
            return brent(ws, kind, w0, hi, f0, fhi);
    }
    /* no sign change nearby: a tangency (double root) if f is already ~0 */
    return fabs(f0) <= 1e-8 ? w0 : NAN;
}

static void add_crossing(trike_margins *mg, trike_margins_ws *ws, trike_crossing_kind kind, double w)
{
    if (!(w > 0.0) || !isfinite(w))
        return;
    for (int i = 0; i < mg->ncross; i++)
        if (mg->cross[i].kind == kind && fabs(mg->cross[i].w - w) <= 1e-9 * w)
            return; /* the same crossing found twice */
    if (mg->ncross == mg->cap)
        return;
    double complex h = loop_at(ws, w);
    double mag = cabs(h), ph = carg(h) * 180.0 / M_PI;
    if (kind == TRIKE_CROSS_PHASE && !(creal(h) < 0.0))
        return; /* Im L = 0 at 0 deg, not -180 */
    /* the refined point must satisfy the crossing equation */
    if (kind == TRIKE_CROSS_GAIN ? !(fabs(mag - 1.0) <= 1e-8) : !(fabs(cimag(h)) <= 1e-8 * mag))
        return;
    trike_crossing *c = &mg->cross[mg->ncross++];
    c->kind = kind;
    c->w = w;
    c->mag = mag;
    c->phase_deg = ph;
    if (kind == TRIKE_CROSS_GAIN) {
        double pm = 180.0 + ph; /* in (0, 360] */
        if (pm > 180.0)
            pm -= 360.0;
        c->margin = pm;
        c->delay = (pm >= 0 ? pm : pm + 360.0) * M_PI / 180.0 / w;
    } else {
        c->margin = 1.0 / mag;
        c->delay = 0.0;
    }
}

/* candidates from the eigenvalues/zeros lam[0..k-1]: nearly imaginary, Im > 0 */
static void from_candidates(trike_margins *mg, trike_margins_ws *ws, trike_crossing_kind kind,
                            const double complex *lam, int k)
{
    for (int i = 0; i < k; i++) {
        double re = creal(lam[i]), im = cimag(lam[i]);
        if (!(im > 0.0) || fabs(re) > 1e-6 * cabs(lam[i]) + 1e-300)
            continue;
        add_crossing(mg, ws, kind, polish(ws, kind, im));
    }
}

/* sign changes of f on a logarithmic grid over [lo, hi], each refined; a crossing already
 * found is not added twice. With n_grid = 4000 this is the fallback for |d| = 1 (no
 * Hamiltonian); with 1000 it is the safety net after the exact methods. */
static double crossings_on_grid(trike_margins *mg, trike_margins_ws *ws, trike_crossing_kind kind,
                                double lo, double hi, int n_grid)
{
    double wprev = lo, fprev = fval(ws, kind, lo), big = 0.0;
    for (int i = 1; i < n_grid; i++) {
        double w = lo * pow(hi / lo, (double)i / (n_grid - 1)), f = fval(ws, kind, w);
        double complex h = loop_at(ws, w);
        if (isfinite(cabs(h)))
            big = fmax(big, cabs(h));
        if (!isnan(f) && !isnan(fprev) && ((f <= 0 && fprev > 0) || (f >= 0 && fprev < 0))) {
            int known = 0;
            for (int k = 0; k < mg->ncross; k++)
                known |= mg->cross[k].kind == kind && mg->cross[k].w >= wprev * (1 - 1e-9) &&
                         mg->cross[k].w <= w * (1 + 1e-9);
            if (!known)
                add_crossing(mg, ws, kind, brent(ws, kind, wprev, w, fprev, f));
        }
        wprev = w;
        fprev = f;
    }
    return big;
}

/* a phase crossing in a limit w = 0 or w = inf, where L is real */
static void add_limit(trike_margins *mg, double w, double mag, double phase_deg)
{
    if (mg->ncross == mg->cap)
        return;
    trike_crossing *c = &mg->cross[mg->ncross++];
    c->kind = TRIKE_CROSS_PHASE;
    c->w = w;
    c->mag = mag;
    c->phase_deg = phase_deg;
    c->margin = 1.0 / mag;
    c->delay = 0.0;
}

/* the phase of L tends to -180 deg (mod 360) */
static int at_minus_180(double phase_deg)
{
    return fabs(remainder(phase_deg + 180.0, 360.0)) < 1.0;
}

/* allmargin's crossings at w = 0 and w -> inf (margin.h): from L(0) and d where finite, from
   the phase far below and far above the dynamics (1e-6 lo and 1e6 hi, where it is within
   1e-4 deg of its limit) where L grows without bound or vanishes */
/* L(0) = d - c A^-1 b of the minimal realization (order n, leading dimension lda), for a
   channel whose full A is singular by a mode it cannot see; 0 when that fails too */
static int minimal_dc(trike_margins_ws *ws, int n, const double *a, int lda, const double *b, const double *c,
                      double d, double *L0)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            ws->h[i + (size_t)j * n] = a[i + (size_t)j * lda];
    memcpy(ws->b2, b, (size_t)n * sizeof *b);
    if (n > 0 && LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, ws->h, n, ws->ipiv, ws->b2, n) != 0)
        return 0;
    *L0 = d;
    for (int i = 0; i < n; i++)
        *L0 -= c[i] * ws->b2[i];
    return 1;
}

static void add_limits(trike_margins *mg, trike_margins_ws *ws, int n, const double *a, int lda, const double *b,
                       const double *c, double d, int integrators, double lo, double hi)
{
    if (integrators == 0) {
        double complex h0;
        double L0 = NAN;
        if (trike_freq_eval(ws->freq, 0.0, &h0) == TRIKE_OK)
            L0 = creal(h0);
        else if (!minimal_dc(ws, n, a, lda, b, c, d, &L0))
            L0 = NAN;
        if (isfinite(L0) && L0 < 0.0)
            add_limit(mg, 0.0, fabs(L0), -180.0);
    } else {
        double complex h = loop_at(ws, 1e-6 * lo);
        if (isfinite(creal(h)) && at_minus_180(carg(h) * 180.0 / M_PI))
            add_limit(mg, 0.0, INFINITY, -180.0);
    }
    if (d < 0.0) {
        add_limit(mg, INFINITY, -d, -180.0);
    } else if (d == 0.0) {
        double complex h = loop_at(ws, 1e6 * hi);
        if (h != 0.0 && isfinite(creal(h)) && at_minus_180(carg(h) * 180.0 / M_PI))
            add_limit(mg, INFINITY, 0.0, -180.0);
    }
}

static int by_frequency(const void *pa, const void *pb)
{
    const trike_crossing *a = pa, *b = pb;
    return (a->w > b->w) - (a->w < b->w);
}

/* The reported margins, from the crossings sorted by frequency, as MATLAB's `margin` picks
 * them (its minimum margins): the phase margin closest to 0 deg, the gain margin closest to
 * 0 dB (|log gm| least). Octave picks the smallest 180 + arg L in (0, 360], so a crossing at
 * -0.15 deg came out as 359.85 and the headline was a 90 deg crossing at 14286 rad/s
 * (issue 25). A gain margin of inf (|L| -> 0 at w -> inf) bounds nothing and is never the
 * headline; 0 (1 / s^2 at w = 0, MATLAB's answer) only when there is no other. */
static void choose_margins(trike_margins *mg)
{
    mg->has_gm = mg->has_pm = 0;
    mg->gm = mg->gm_db = mg->pm_deg = mg->delay_margin = INFINITY;
    mg->w_pc = mg->w_gc = 0.0;
    int best_in = -1, best_out = -1, best_pm = -1, best_gm = -1;
    double gkey = INFINITY;
    for (int i = 0; i < mg->ncross; i++) {
        const trike_crossing *x = &mg->cross[i];
        if (x->kind == TRIKE_CROSS_PHASE) {
            if (x->margin >= 1.0) {
                if (best_in < 0 || x->margin < mg->cross[best_in].margin)
                    best_in = i;
            } else if (best_out < 0 || x->margin > mg->cross[best_out].margin) {
                best_out = i;
            }
            if (isfinite(x->margin)) {
                const double key = x->margin > 0.0 ? fabs(log(x->margin)) : INFINITY;
                if (best_gm < 0 || key < gkey) {
                    best_gm = i;
                    gkey = key;
                }
            }
        } else {
            if (best_pm < 0 || fabs(x->margin) < fabs(mg->cross[best_pm].margin))
                best_pm = i;
            mg->delay_margin = fmin(mg->delay_margin, x->delay);
        }
    }
    /* the bounds on the stable gains, as MATLAB's allmargin lists them */
    mg->has_gm_lower = best_out >= 0;
    mg->gm_lower = best_out >= 0 ? mg->cross[best_out].margin : 0.0;
    mg->w_lower = best_out >= 0 ? mg->cross[best_out].w : 0.0;
    mg->has_gm_upper = best_in >= 0 && isfinite(mg->cross[best_in].margin);
    mg->gm_upper = mg->has_gm_upper ? mg->cross[best_in].margin : INFINITY;
    mg->w_upper = mg->has_gm_upper ? mg->cross[best_in].w : 0.0;
    if (best_gm >= 0) {
        mg->has_gm = 1;
        mg->gm = mg->cross[best_gm].margin;
        mg->gm_db = 20.0 * log10(mg->gm);
        mg->w_pc = mg->cross[best_gm].w;
    }
    if (best_pm >= 0) {
        mg->has_pm = 1;
        mg->pm_deg = mg->cross[best_pm].margin;
        mg->w_gc = mg->cross[best_pm].w;
    }
}

int trike_margins_compute(const trike_ss *sys, int input, int output, trike_margins *mg,
                          trike_margins_ws *ws)
{
    const int nf = sys->n;
    if (nf != ws->n || sys->m != ws->m || sys->p != ws->p || mg->cap < 2 * nf + 2)
        return TRIKE_EDIM;
    if (input < 0 || input >= sys->m || output < 0 || output >= sys->p)
        return TRIKE_EINVAL;
    if (sys->E.data)
        return TRIKE_ENOTSUP;
    int rc = trike_ss_channel(sys, input, output, &ws->siso);
    if (rc != TRIKE_OK)
        return rc;
    double *bf = ws->siso.B.data, *cf = ws->siso.C.data;
    const double d = TRIKE_MAT_AT(ws->siso.D, 0, 0);
    rc = trike_freq_setup(&ws->siso, ws->freq);
    if (rc != TRIKE_OK)
        return rc;
    mg->ncross = 0;
    const double *af = ws->siso.A.data;
    /* the crossings of L are those of the channel's minimal realization (theory.md 5.1): hidden
       modes add nothing to L(jw) but spurious imaginary eigenvalues of the Hamiltonian where
       they are undamped; the closed loop below keeps them */
    int nr = nf;
    rc = trike_siso_minreal(&ws->minreal, nf, af, nf, bf, cf, 1, &nr);
    if (rc != TRIKE_OK)
        return rc;
    /* a reduction that does not reproduce L is not used (trike_tf_compute's check: a mode the
       channel does see was taken for hidden) */
    if (nr < nf) {
        rc = trike_tf_compute(sys, input, output, &ws->tf, ws->tfws);
        if (rc != TRIKE_OK)
            return rc;
        if (!ws->tf.minimal)
            nr = nf;
    }
    const int n = nr, n2 = 2 * nr, lda = nr < nf ? ws->minreal.n : nf;
    const double *a = nr < nf ? ws->minreal.a : af, *b = nr < nf ? ws->minreal.b : bf,
                 *c = nr < nf ? ws->minreal.c : cf;

    /* the frequency range of the loop's dynamics, for the grid scans */
    double lo = INFINITY, hi = 0.0;
    rc = trike_eigv_run(&ws->eig2, n, a, lda, ws->lam);
    if (rc != TRIKE_OK)
        return rc;
    double amax = 0.0;
    for (int i = 0; i < n; i++)
        amax = fmax(amax, cabs(ws->lam[i]));
    int integrators = 0;
    for (int i = 0; i < n; i++) {
        double r = cabs(ws->lam[i]);
        if (r <= sqrt(DBL_EPSILON) * amax) {
            integrators++;
            continue;
        }
        lo = fmin(lo, r);
        hi = fmax(hi, r);
    }
    if (!(hi > 0)) {
        lo = 1.0;
        hi = 1.0;
    }
    lo *= 1e-3;
    hi *= 1e3;

    /* gain crossovers */
    double R = 1.0 - d * d;
    if (fabs(R) > 1e3 * DBL_EPSILON) {
        double *h = ws->h;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double f = a[i + (size_t)j * lda] + b[i] * d * c[j] / R;
                h[i + (size_t)j * n2] = f;                     /* H11 */
                h[(n + j) + (size_t)(n + i) * n2] = -f;        /* H22 = -H11^T */
                h[i + (size_t)(n + j) * n2] = b[i] * b[j] / R; /* H12 */
                h[(n + i) + (size_t)j * n2] = -c[i] * c[j] / R; /* H21 */
            }
        rc = trike_eigv_run(&ws->eig2, n2, h, n2, ws->lam);
        if (rc != TRIKE_OK)
            return rc;
        from_candidates(mg, ws, TRIKE_CROSS_GAIN, ws->lam, n2);
    } else {
        crossings_on_grid(mg, ws, TRIKE_CROSS_GAIN, lo, hi, 4000);
    }

    /* phase crossovers: zeros of L(s) - L(-s) */
    {
        double *h = ws->h;
        for (int j = 0; j < n2; j++)
            for (int i = 0; i < n2; i++)
                h[i + (size_t)j * n2] = 0.0;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                h[i + (size_t)j * n2] = a[i + (size_t)j * lda];
                h[(n + i) + (size_t)(n + j) * n2] = -a[i + (size_t)j * lda];
            }
        for (int i = 0; i < n; i++) {
            ws->b2[i] = ws->b2[n + i] = b[i];
            ws->c2[i] = ws->c2[n + i] = c[i];
        }
        int nz = 0, zero_tf = 0;
        rc = trike_siso_zeros(&ws->zeros2, n2, h, n2, ws->b2, ws->c2, 1, 0.0, ws->lam, &nz, &zero_tf);
        if (rc != TRIKE_OK)
            return rc;
        if (!zero_tf)
            from_candidates(mg, ws, TRIKE_CROSS_PHASE, ws->lam, nz);
    }
    /* safety net: crossings the eigenvalue methods missed through a rank decision (zeros of
       L(s) - L(-s) clustered far beyond ||A||, as in lightly damped chains) */
    crossings_on_grid(mg, ws, TRIKE_CROSS_GAIN, lo, hi, 1000);
    double big = crossings_on_grid(mg, ws, TRIKE_CROSS_PHASE, lo, hi, 1000);
    /* phase crossings where |L| is below the response's rounding level (1e-13 of its peak on
       the scan) are sign changes of noise, not crossings */
    int kept = 0;
    for (int i = 0; i < mg->ncross; i++)
        if (!(mg->cross[i].kind == TRIKE_CROSS_PHASE && mg->cross[i].mag < 1e-13 * big))
            mg->cross[kept++] = mg->cross[i];
    mg->ncross = kept;
    add_limits(mg, ws, n, a, lda, b, c, d, integrators, lo, hi);
    qsort(mg->cross, (size_t)mg->ncross, sizeof *mg->cross, by_frequency);

    choose_margins(mg);
    /* closed loop A - b c / (1 + d) */
    mg->well_posed = 1.0 + d != 0.0;
    mg->stable = 0;
    if (mg->well_posed) {
        double *h = ws->h;
        for (int j = 0; j < nf; j++)
            for (int i = 0; i < nf; i++)
                h[i + (size_t)j * nf] = af[i + (size_t)j * nf] - bf[i] * cf[j] / (1.0 + d);
        rc = trike_eigv_run(&ws->eig2, nf, h, nf, ws->lam);
        if (rc != TRIKE_OK)
            return rc;
        mg->stable = 1;
        for (int i = 0; i < nf; i++)
            if (!(creal(ws->lam[i]) < 0.0))
                mg->stable = 0;
    }
    return TRIKE_OK;
}
