/* The derivative of a model's state matrix with respect to one of its parameters
 * (trike/study.h; theory.md 3.6).
 *
 * Any number a --set key reaches is a parameter. The model is built four more times with the
 * parameter set to p +- h and p +- h/2 (trike_model_with_param), and
 *     D(h) = (A(p + h) - A(p - h)) / (2 h),   dA/dp = (4 D(h/2) - D(h)) / 3 + O(h^4)
 * (Richardson's extrapolation of the central difference). A is smooth in its parameters (the
 * builders are rational in them), so with h = 1e-3 |p| the truncation error is ~1e-12 of the
 * derivative and the rounding error eps ||A|| / h ~ 1e-13 of ||A|| / |p|. The models are built
 * once; evaluating them at a speed allocates nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/modal.h"
#include "trike/study.h"

struct trike_param_deriv {
    double p, h;
    int side; /* 0: central; +1 / -1: one-sided, at the edge of the model's domain (below) */
    trike_model *m[4]; /* p + h, p - h, p + h/2, p - h/2; one-sided: p + s h, p, p + s h/2 */
    trike_eval *ev[4];
    trike_mat dA;
};

void trike_param_deriv_free(trike_param_deriv *d)
{
    if (!d)
        return;
    for (int k = 0; k < 4; k++) {
        trike_eval_free(d->ev[k]);
        trike_model_free(d->m[k]);
    }
    trike_mat_free(&d->dA);
    free(d);
}

int trike_param_deriv_alloc(const trike_model *model, const char *key, trike_param_deriv **out, trike_diag *diag)
{
    *out = NULL;
    if (diag)
        memset(diag, 0, sizeof *diag);
    trike_param_deriv *d = calloc(1, sizeof *d);
    int rc = d ? trike_model_param_get(model, key, &d->p, diag) : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) {
        d->h = d->p != 0.0 ? 1e-3 * fabs(d->p) : 1e-3;
        /* central where the model accepts p +- h; at the edge of its domain (a damping of 0:
           p - h is refused) one-sided, from p, p + s h/2, p + s h (2 D(h/2) - D(h), O(h^2)) */
        static const double at[3][4] = {{1.0, -1.0, 0.5, -0.5}, {1.0, 0.0, 0.5, 0.0}, {-1.0, 0.0, -0.5, 0.0}};
        for (int side = 0; side < 3; side++) {
            rc = TRIKE_OK;
            for (int k = 0; rc == TRIKE_OK && k < (side ? 3 : 4); k++) {
                rc = trike_model_with_param(model, key, d->p + at[side][k] * d->h, &d->m[k], diag);
                if (rc == TRIKE_OK) rc = trike_eval_alloc(d->m[k], &d->ev[k]);
            }
            d->side = side == 2 ? -1 : side;
            if (rc != TRIKE_EMODEL)
                break;
            for (int k = 0; k < 4; k++) { /* refused: the other way */
                trike_eval_free(d->ev[k]);
                trike_model_free(d->m[k]);
                d->ev[k] = NULL;
                d->m[k] = NULL;
            }
        }
    }
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&d->dA, trike_model_nstates(d->m[0]), trike_model_nstates(d->m[0]));
    if (rc != TRIKE_OK) {
        trike_param_deriv_free(d);
        return rc;
    }
    *out = d;
    return TRIKE_OK;
}

double trike_param_deriv_value(const trike_param_deriv *d) { return d->p; }
double trike_param_deriv_step(const trike_param_deriv *d) { return d->h; }

/* (4 D(h/2) - D(h)) / 3 from A at x + h, x - h, x + h/2, x - h/2 (the file's comment) */
static void richardson(const trike_mat *const A[4], double h, trike_mat *out)
{
    for (int j = 0; j < out->cols; j++)
        for (int i = 0; i < out->rows; i++) {
            const double d1 = (TRIKE_MAT_AT(*A[0], i, j) - TRIKE_MAT_AT(*A[1], i, j)) / (2.0 * h);
            const double d2 = (TRIKE_MAT_AT(*A[2], i, j) - TRIKE_MAT_AT(*A[3], i, j)) / h;
            TRIKE_MAT_AT(*out, i, j) = (4.0 * d2 - d1) / 3.0;
        }
}

int trike_param_deriv_at(trike_param_deriv *d, double u, const trike_mat **dA, trike_diag *diag)
{
    const trike_mat *A[4];
    for (int k = 0; k < (d->side ? 3 : 4); k++) {
        int rc = trike_eval_state_matrix(d->ev[k], u, &A[k], diag);
        if (rc != TRIKE_OK)
            return rc;
        if (A[k]->rows != d->dA.rows)
            return TRIKE_EDIM; /* the parameter changed the model's structure */
    }
    if (d->side == 0) {
        richardson(A, d->h, &d->dA);
    } else {
        const double sh = d->side * d->h;
        for (int j = 0; j < d->dA.cols; j++)
            for (int i = 0; i < d->dA.rows; i++) {
                const double a0 = TRIKE_MAT_AT(*A[1], i, j);
                const double d1 = (TRIKE_MAT_AT(*A[0], i, j) - a0) / sh, d2 = (TRIKE_MAT_AT(*A[2], i, j) - a0) / (0.5 * sh);
                TRIKE_MAT_AT(d->dA, i, j) = 2.0 * d2 - d1;
            }
    }
    *dA = &d->dA;
    return TRIKE_OK;
}

int trike_param_deriv_critical(trike_param_deriv *d, const trike_model *model, double u_crit,
                               double complex lam, double *dudp, trike_diag *diag)
{
    *dudp = NAN;
    trike_eval *ev = NULL;
    trike_modal_ws *ws = NULL;
    trike_modes md = {0};
    trike_mat Au[4] = {{0}}, dAu = {0};
    const int n = trike_model_nstates(model);
    int rc = trike_eval_alloc(model, &ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&ws, n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&md, n, n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&dAu, n, n);
    for (int k = 0; rc == TRIKE_OK && k < 4; k++)
        rc = trike_mat_alloc(&Au[k], n, n);
    /* A at u* +- h and u* +- h/2, then at u* itself (the modes) */
    const double h = 1e-3 * fabs(u_crit), at[4] = {1.0, -1.0, 0.5, -0.5};
    for (int k = 0; rc == TRIKE_OK && k < 4; k++) {
        const trike_mat *A;
        rc = trike_eval_state_matrix(ev, u_crit + at[k] * h, &A, diag);
        if (rc == TRIKE_OK) rc = trike_mat_copy(A, &Au[k]);
    }
    if (rc == TRIKE_OK) {
        const trike_mat *Ap[4] = {&Au[0], &Au[1], &Au[2], &Au[3]};
        richardson(Ap, h, &dAu);
    }
    const trike_mat *A = NULL, *dAp = NULL;
    if (rc == TRIKE_OK) rc = trike_param_deriv_at(d, u_crit, &dAp, diag);
    if (rc == TRIKE_OK) rc = trike_eval_state_matrix(ev, u_crit, &A, diag);
    if (rc == TRIKE_OK) rc = trike_modal(A, TRIKE_MODAL_FULL, &md, ws);
    if (rc == TRIKE_OK) {
        double complex s[2 * 64], *sv = n <= 64 ? s : malloc(2 * (size_t)md.count * sizeof *sv);
        const trike_mat *dd[2] = {dAp, &dAu};
        rc = sv ? trike_eig_sensitivity(&md, ws, dd, 2, sv) : TRIKE_ENOMEM;
        if (rc == TRIKE_OK) {
            const double complex key = cimag(lam) < 0 ? conj(lam) : lam;
            int best = 0;
            for (int m = 1; m < md.count; m++)
                if (cabs(md.mode[m].eigenvalue - key) < cabs(md.mode[best].eigenvalue - key))
                    best = m;
            const double rp = creal(sv[best]), ru = creal(sv[md.count + best]);
            *dudp = ru != 0.0 ? -rp / ru : NAN;
        }
        if (sv != s)
            free(sv);
    }
    for (int k = 0; k < 4; k++)
        trike_mat_free(&Au[k]);
    trike_mat_free(&dAu);
    trike_modes_free(&md);
    trike_modal_ws_free(ws);
    trike_eval_free(ev);
    return rc;
}
