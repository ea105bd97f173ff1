/* First-order eigenvalue sensitivities (trike/modal.h; theory.md 3.6).
 *
 * For a simple eigenvalue lambda of A with right and left eigenvectors x and y
 * (A x = lambda x, y^H A = lambda y^H), a perturbation A + t dA moves it by
 *     d lambda / dt = y^H dA x / (y^H x)
 * (Wilkinson 1965, ch. 2; Golub & Van Loan, 4th ed., section 7.2.2). The eigenvectors are
 * those the modal analysis just computed (dgeevx with balancing, in its workspace), so no
 * second decomposition is made; a defective eigenvalue (y^H x = 0) has no derivative and gets
 * NaN + NaN i.
 *
 * Rounding: the computed vectors carry errors of eps ||A|| / gap, so the product carries at
 * least t = 16 eps ||dA||_F / |y^H x| (unit vectors, 1 / |y^H x| the eigenvalue's condition
 * number); a real or imaginary part at or below t is rounding and is given as exactly 0. A
 * mode the parameter does not touch (the bounce of a symmetric vehicle against the trail)
 * printed -2.06e-29 + 2.10e-29i (issue 25). */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include "lti/modal_ws.h"
#include "trike/modal.h"
#include "trike/status.h"

static double complex entry(const double *v, int n, int j, int pair, int i)
{
    double re = v[i + (size_t)j * n];
    return pair ? re + I * v[i + (size_t)(j + 1) * n] : re;
}

int trike_eig_sensitivity(const trike_modes *modes, const trike_modal_ws *ws, const trike_mat *const *dA, int nd,
                          double complex *out)
{
    const int n = ws->n;
    if (!ws->have_vectors)
        return TRIKE_EINVAL; /* the last trike_modal had no left eigenvectors */
    for (int k = 0; k < nd; k++)
        if (dA[k]->rows != n || dA[k]->cols != n)
            return TRIKE_EDIM;
    for (int m = 0; m < modes->count; m++) {
        /* the eigenvalue of this mode (its Im >= 0 member) in LAPACK's order */
        const double complex lam = modes->mode[m].eigenvalue;
        int best = 0, bpair = 0;
        double bd = INFINITY;
        for (int j = 0; j < n; j++) {
            const int pair = ws->wi[j] != 0.0;
            double d = cabs(ws->wr[j] + I * fabs(ws->wi[j]) - lam);
            if (d < bd) {
                bd = d;
                best = j;
                bpair = pair;
            }
            if (pair)
                j++;
        }
        /* dgeevx stores the pair's Im > 0 member first: x = v_j + i v_{j+1}; the left vector
           of the same eigenvalue is u_j + i u_{j+1} and y^H takes its conjugate */
        double complex yx = 0.0;
        for (int i = 0; i < n; i++)
            yx += conj(entry(ws->vl, n, best, bpair, i)) * entry(ws->vr, n, best, bpair, i);
        for (int k = 0; k < nd; k++) {
            double nf = 0.0, sc = 0.0; /* ||dA||_F, scaled against overflow */
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) {
                    const double a = fabs(TRIKE_MAT_AT(*dA[k], i, j));
                    if (a > sc) {
                        nf = nf * (sc / a) * (sc / a) + 1.0;
                        sc = a;
                    } else if (a > 0.0) {
                        nf += (a / sc) * (a / sc);
                    }
                }
            nf = sc * sqrt(nf);
            double complex s = 0.0;
            for (int j = 0; j < n; j++) {
                const double complex xj = entry(ws->vr, n, best, bpair, j);
                if (xj == 0.0)
                    continue;
                double complex col = 0.0;
                for (int i = 0; i < n; i++)
                    col += conj(entry(ws->vl, n, best, bpair, i)) * TRIKE_MAT_AT(*dA[k], i, j);
                s += col * xj;
            }
            double complex d = yx != 0.0 ? s / yx : NAN + I * NAN;
            if (yx != 0.0) {
                const double t = 16.0 * DBL_EPSILON * nf / cabs(yx);
                d = (fabs(creal(d)) <= t ? 0.0 : creal(d)) + I * (fabs(cimag(d)) <= t ? 0.0 : cimag(d));
            }
            out[(size_t)k * modes->count + m] = d;
        }
    }
    return TRIKE_OK;
}
