/* Modal analysis of x' = A x (trike/modal.h; theory.md section 3).
 *
 * LAPACK dgeevx with BALANC = 'B' (permute and scale, Parlett & Reinsch 1969) reduces the
 * balanced A to real Schur form by the Francis QR algorithm and back-transforms the right and
 * left eigenvectors to those of the original A (Anderson et al., LAPACK Users' Guide, 3rd ed.,
 * section 2.3.4). Each eigenvector comes back with unit 2-norm and largest component real,
 * so the condition number of a simple eigenvalue is 1 / |y^H x| (Wilkinson 1965; Golub &
 * Van Loan, 4th ed., section 7.2.2), computed here for the original, unbalanced matrix, as
 * MATLAB's condeig does.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "lti/modal_ws.h"
#include "trike/modal.h"
#include "trike/status.h"
#include "linalg/consts.h"



void trike_modal_ws_free(trike_modal_ws *ws)
{
    if (!ws)
        return;
    free(ws->a);
    free(ws->wr);
    free(ws->wi);
    free(ws->vl);
    free(ws->vr);
    free(ws->scale);
    free(ws->work);
    free(ws);
}

int trike_modal_ws_alloc(trike_modal_ws **out, int n)
{
    *out = NULL;
    if (n <= 0)
        return TRIKE_EINVAL;
    trike_modal_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    size_t nn = (size_t)n * (size_t)n;
    ws->n = n;
    ws->a = malloc(nn * sizeof(double));
    ws->wr = malloc((size_t)n * sizeof(double));
    ws->wi = malloc((size_t)n * sizeof(double));
    ws->vl = malloc(nn * sizeof(double));
    ws->vr = malloc(nn * sizeof(double));
    ws->scale = malloc((size_t)n * sizeof(double));
    if (!ws->a || !ws->wr || !ws->wi || !ws->vl || !ws->vr || !ws->scale) {
        trike_modal_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    /* One workspace query for the larger (eigenvector) case serves both modes. */
    double q = 0.0, abnrm, rcd;
    lapack_int ilo, ihi;
    lapack_int info = LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, 'B', 'V', 'V', 'N', n, ws->a, n,
                                          ws->wr, ws->wi, ws->vl, n, ws->vr, n, &ilo, &ihi,
                                          ws->scale, &abnrm, &rcd, &rcd, &q, -1, NULL);
    if (info != 0) {
        trike_modal_ws_free(ws);
        return TRIKE_ELAPACK;
    }
    ws->lwork = (lapack_int)q;
    if (ws->lwork < 3 * n)
        ws->lwork = 3 * n;
    ws->work = malloc((size_t)ws->lwork * sizeof(double));
    if (!ws->work) {
        trike_modal_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    *out = ws;
    return TRIKE_OK;
}

int trike_modes_alloc(trike_modes *out, int n, int ncoord)
{
    memset(out, 0, sizeof *out);
    if (n <= 0 || ncoord <= 0 || ncoord > n)
        return TRIKE_EINVAL;
    out->mode = calloc((size_t)n, sizeof *out->mode);
    out->eigenvalues = calloc((size_t)n, sizeof *out->eigenvalues);
    out->shape_store = calloc((size_t)n * (size_t)ncoord, sizeof *out->shape_store);
    if (!out->mode || !out->eigenvalues || !out->shape_store) {
        trike_modes_free(out);
        return TRIKE_ENOMEM;
    }
    out->n = n;
    out->ncoord = ncoord;
    return TRIKE_OK;
}

void trike_modes_free(trike_modes *out)
{
    if (!out)
        return;
    free(out->mode);
    free(out->eigenvalues);
    free(out->shape_store);
    memset(out, 0, sizeof *out);
}

static int mode_order(const void *pa, const void *pb)
{
    const trike_mode *a = pa, *b = pb;
    if (a->wn_hz != b->wn_hz)
        return a->wn_hz < b->wn_hz ? -1 : 1;
    double ra = creal(a->eigenvalue), rb = creal(b->eigenvalue);
    if (ra != rb)
        return ra < rb ? -1 : 1;
    double ia = cimag(a->eigenvalue), ib = cimag(b->eigenvalue);
    return (ia > ib) - (ia < ib);
}

/* Column j of v as a complex vector: real (wi[j] == 0) or the pair (j, j+1). */
static double complex vec_entry(const double *v, int n, int j, int pair, int i)
{
    double re = v[i + (size_t)j * n];
    return pair ? re + I * v[i + (size_t)(j + 1) * n] : re;
}

static void fill_shape(trike_mode *m, const double *vr, int n, int j, int pair, int ncoord)
{
    int k = 0;
    double big = -1.0;
    for (int i = 0; i < ncoord; i++) {
        double a = cabs(vec_entry(vr, n, j, pair, i));
        if (a > big) {
            big = a;
            k = i;
        }
    }
    double complex piv = vec_entry(vr, n, j, pair, k);
    /* piv == 0: the mode lives in states other than the coordinates; its shape is zero */
    for (int i = 0; i < ncoord; i++)
        m->shape[i] = piv == 0.0 ? 0.0 : i == k ? 1.0 : vec_entry(vr, n, j, pair, i) / piv;
    /* dominant coordinates: repeatedly the largest not yet chosen, down to the ratio */
    m->ndominant = 0;
    while (piv != 0.0 && m->ndominant < TRIKE_MODE_MAX_DOMINANT) {
        int best = -1;
        double best_a = TRIKE_MODE_DOMINANT_RATIO;
        for (int i = 0; i < ncoord; i++) {
            int taken = 0;
            for (int q = 0; q < m->ndominant; q++)
                taken |= m->dominant[q] == i;
            double a = cabs(m->shape[i]);
            if (!taken && a >= best_a) {
                best = i;
                best_a = a;
            }
        }
        if (best < 0)
            break;
        m->dominant[m->ndominant++] = best;
    }
}

static double eig_cond(const double *vl, const double *vr, int n, int j, int pair)
{
    double complex s = 0.0;
    double nl = 0.0, nr = 0.0;
    for (int i = 0; i < n; i++) {
        double complex y = vec_entry(vl, n, j, pair, i), x = vec_entry(vr, n, j, pair, i);
        s += conj(y) * x;
        nl += creal(y * conj(y));
        nr += creal(x * conj(x));
    }
    double d = cabs(s);
    double c = sqrt(nl) * sqrt(nr) / d;
    return (d > 0.0 && isfinite(c)) ? c : INFINITY;
}

/* The rounding level of an eigenvalue lambda in a cluster of m computed eigenvalues: a Jordan
   block of size m perturbed by eps ||A|| spreads its eigenvalues over a circle of radius
   (eps ||A||)^(1/m) ||A||^(1 - 1/m) = eps^(1/m) ||A|| (Wilkinson), however large the
   condition number LAPACK reports for them (4.5e15 for a critically damped pair). m is the
   largest size whose m eigenvalues (lambda's conjugate included) lie within
   r_m = 4 (16 eps)^(1/m) ||A|| of lambda; r_m itself is the level. An isolated eigenvalue
   (m = 1) gets no bound from here (INFINITY): its level is the condition number's. */
/* the radii r_2..r_8 for ||A|| = nrm, once a call (their powers at every eigenvalue, with n^2
   moduli, were a tenth of a --vary map's time) */
static void level_radii(double nrm, double *r)
{
    for (int m = 2; m <= 8; m++)
        r[m] = 4.0 * pow(16.0 * DBL_EPSILON, 1.0 / m) * nrm;
}

static double defective_level(const double *wr, const double *wi, int n, double complex lam, const double *r)
{
    int count[9] = {0};
    const int top = n < 8 ? n : 8;
    if (top < 2)
        return INFINITY;
    const double rmax = r[top]; /* the largest radius (they grow with m) */
    for (int j = 0; j < n; j++) {
        /* |z| >= max(|Re z|, |Im z|): an eigenvalue that far off counts for no radius, and
           the modulus is taken only near lambda */
        const double dx = fabs(wr[j] - creal(lam)), dy = fabs(wi[j] - cimag(lam));
        if (dx > rmax || dy > rmax)
            continue;
        const double d = cabs(wr[j] + I * wi[j] - lam);
        for (int m = 2; m <= top; m++)
            count[m] += d <= r[m];
    }
    double level = INFINITY;
    for (int m = 2; m <= top; m++)
        if (count[m] >= m)
            level = r[m];
    return level;
}

const char *trike_stability_name(trike_stability s)
{
    return s == TRIKE_STABLE ? "stable" : s == TRIKE_UNSTABLE ? "UNSTABLE" : "neutral";
}

int trike_modal(const trike_mat *A, int flags, trike_modes *out, trike_modal_ws *ws)
{
    const int n = ws->n;
    if (A->rows != n || A->cols != n || out->n != n)
        return TRIKE_EDIM;
    const int vectors = !(flags & TRIKE_MODAL_VALUES_ONLY);
    const int left = vectors && !(flags & TRIKE_MODAL_NO_COND);
    ws->have_vectors = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double a = TRIKE_MAT_AT(*A, i, j);
            if (!isfinite(a))
                return TRIKE_EDOMAIN;
            ws->a[i + (size_t)j * n] = a;
        }
    double abnrm, rcd;
    lapack_int ilo, ihi;
    char jv = vectors ? 'V' : 'N', jl = left ? 'V' : 'N';
    lapack_int info = LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, 'B', jl, jv, 'N', n, ws->a, n,
                                          ws->wr, ws->wi, ws->vl, n, ws->vr, n, &ilo, &ihi,
                                          ws->scale, &abnrm, &rcd, &rcd, ws->work, ws->lwork,
                                          NULL);
    if (info < 0)
        return TRIKE_ELAPACK;
    if (info > 0)
        return TRIKE_ENOCONV;
    ws->have_vectors = left;

    double radii[9];
    level_radii(abnrm, radii);
    int count = 0;
    for (int j = 0; j < n; j++) {
        int pair = ws->wi[j] != 0.0;
        trike_mode *m = &out->mode[count];
        double re = ws->wr[j], im = pair ? fabs(ws->wi[j]) : 0.0;
        double mag = hypot(re, im);
        m->eigenvalue = re + I * im;
        m->oscillatory = pair;
        m->wn_hz = mag / TRIKE_TWO_PI;
        m->wd_hz = im / TRIKE_TWO_PI;
        m->shape = out->shape_store + (size_t)count * (size_t)out->ncoord;
        m->ndominant = 0;
        if (vectors) {
            /* dgeevx stores the pair's Im > 0 member first: x = v_j + i v_{j+1} */
            fill_shape(m, ws->vr, n, j, pair, out->ncoord);
            m->cond = left ? eig_cond(ws->vl, ws->vr, n, j, pair) : 0.0;
        } else {
            m->shape = NULL;
            m->cond = 0.0;
        }
        /* the computed real part is known to eps ||A|| / s_i (s_i = 1 / cond, LAPACK's
           eigenvalue error bound, with ||A|| the balanced 1-norm; a defective eigenvalue,
           cond infinite, to about sqrt(eps) ||A||, and an m-fold defective one, whose computed
           values spread by (eps)^(1/m) ||A||, to that: defective_level); within it the mode is
           neutral: no sign, no damping, an infinite time constant (theory.md 3.2) */
        m->rounding_level = fmin(16.0 * DBL_EPSILON * fmax(1.0, isfinite(m->cond) ? m->cond : 1.0 / sqrt(DBL_EPSILON)) * abnrm,
                                 defective_level(ws->wr, ws->wi, n, re + I * im, radii));
        m->stability = re < -m->rounding_level ? TRIKE_STABLE : re > m->rounding_level ? TRIKE_UNSTABLE : TRIKE_NEUTRAL;
        if (m->stability == TRIKE_NEUTRAL) {
            m->zeta = 0.0;
            m->time_constant = INFINITY;
        } else {
            m->zeta = pair ? -re / mag : (re > 0.0 ? -1.0 : 1.0);
            m->time_constant = 1.0 / fabs(re);
        }
        count++;
        if (pair)
            j++;
    }
    qsort(out->mode, (size_t)count, sizeof *out->mode, mode_order);
    int k = 0;
    for (int i = 0; i < count; i++) {
        out->eigenvalues[k++] = out->mode[i].eigenvalue;
        if (out->mode[i].oscillatory)
            out->eigenvalues[k++] = conj(out->mode[i].eigenvalue);
    }
    out->count = count;
    return TRIKE_OK;
}
