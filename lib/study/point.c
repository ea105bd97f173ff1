/* The modes of a model at a point of its parameter-speed space and their derivatives
 * (lib/study/point.h; theory.md 13.1).
 *
 * d lambda/du and d lambda/dp come from the eigenvector formula y^H dA x / (y^H x)
 * (trike_eig_sensitivity), with dA/du the Richardson-extrapolated central difference of A at
 * u +- h, u +- h/2 (h = 1e-3 max(|u|, 1); error O(h^4), as trike_param_deriv's in p). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/point.h"

int study_point_alloc(study_point *sp, const trike_model *base, const char *const *keys, int nkeys)
{
    memset(sp, 0, sizeof *sp);
    if (nkeys < 0 || nkeys > STUDY_MAX_KEYS)
        return TRIKE_EINVAL;
    sp->base = base;
    sp->nkeys = nkeys;
    for (int k = 0; k < nkeys; k++)
        sp->key[k] = keys[k];
    sp->n = trike_model_nstates(base);
    int rc = trike_modal_ws_alloc(&sp->ws, sp->n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&sp->md, sp->n, sp->n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sp->dAu, sp->n, sp->n);
    for (int k = 0; rc == TRIKE_OK && k < 4; k++)
        rc = trike_mat_alloc(&sp->Au[k], sp->n, sp->n);
    if (rc != TRIKE_OK)
        study_point_free(sp);
    return rc;
}

static void drop_model(study_point *sp)
{
    for (int k = 0; k < STUDY_MAX_KEYS; k++) {
        trike_param_deriv_free(sp->pd[k]);
        sp->pd[k] = NULL;
    }
    trike_eval_free(sp->ev);
    trike_model_free(sp->m);
    sp->ev = NULL;
    sp->m = NULL;
    sp->cur = NULL;
}

void study_point_free(study_point *sp)
{
    drop_model(sp);
    trike_modal_ws_free(sp->ws);
    trike_modes_free(&sp->md);
    trike_mat_free(&sp->dAu);
    for (int k = 0; k < 4; k++)
        trike_mat_free(&sp->Au[k]);
    memset(sp, 0, sizeof *sp);
}

/* the model at p, built when p differs from the last */
static int model_at(study_point *sp, const double *p, trike_diag *diag)
{
    if (sp->nkeys == 0) { /* the base model itself */
        sp->cur = sp->base;
        return sp->ev ? TRIKE_OK : trike_eval_alloc(sp->base, &sp->ev);
    }
    int same = sp->m != NULL;
    for (int k = 0; k < sp->nkeys; k++)
        same = same && memcmp(&p[k], &sp->p[k], sizeof p[k]) == 0;
    if (same)
        return TRIKE_OK;
    drop_model(sp);
    trike_model *m = NULL;
    int rc = trike_model_with_param(sp->base, sp->key[0], p[0], &m, diag);
    for (int k = 1; rc == TRIKE_OK && k < sp->nkeys; k++) {
        trike_model *next = NULL;
        rc = trike_model_with_param(m, sp->key[k], p[k], &next, diag);
        trike_model_free(m);
        m = next;
    }
    if (rc == TRIKE_OK && trike_model_nstates(m) != sp->n) { /* a lag or a column taken away, say */
        if (diag) {
            memset(diag, 0, sizeof *diag);
            snprintf(diag->file, sizeof diag->file, "%s", trike_model_source(sp->base));
            snprintf(diag->message, sizeof diag->message,
                     "parameter '%.100s' = %.17g changes the model's states (%d, not %d): a study keeps them "
                     "(a relaxation length or a column stiffness of 0 removes one)",
                     sp->key[sp->nkeys - 1], p[sp->nkeys - 1], trike_model_nstates(m), sp->n);
        }
        rc = TRIKE_EMODEL;
    }
    if (rc == TRIKE_OK) rc = trike_eval_alloc(m, &sp->ev);
    if (rc != TRIKE_OK) {
        trike_model_free(m);
        return rc;
    }
    sp->m = m;
    sp->cur = m;
    sp->nmodel += sp->nkeys;
    for (int k = 0; k < sp->nkeys; k++)
        sp->p[k] = p[k];
    return TRIKE_OK;
}

int study_point_modes(study_point *sp, const double *p, double u, trike_diag *diag)
{
    int rc = model_at(sp, p, diag);
    const trike_mat *A = NULL;
    if (rc == TRIKE_OK) rc = trike_eval_state_matrix(sp->ev, u, &A, diag);
    if (rc == TRIKE_OK) rc = trike_modal(A, TRIKE_MODAL_FULL, &sp->md, sp->ws);
    sp->neig++;
    sp->u = u;
    return rc;
}

int study_point_derivs(study_point *sp, int i, double complex *dldu, double complex *dldp, trike_diag *diag)
{
    const double u = sp->u, h = 1e-3 * fmax(fabs(u), 1.0), at[4] = {1.0, -1.0, 0.5, -0.5};
    int rc = TRIKE_OK;
    for (int k = 0; rc == TRIKE_OK && k < 4; k++) {
        const trike_mat *A;
        rc = trike_eval_state_matrix(sp->ev, u + at[k] * h, &A, diag);
        if (rc == TRIKE_OK) rc = trike_mat_copy(A, &sp->Au[k]);
    }
    if (rc != TRIKE_OK)
        return rc;
    for (int j = 0; j < sp->n; j++)
        for (int r = 0; r < sp->n; r++) {
            const double d1 = (TRIKE_MAT_AT(sp->Au[0], r, j) - TRIKE_MAT_AT(sp->Au[1], r, j)) / (2.0 * h);
            const double d2 = (TRIKE_MAT_AT(sp->Au[2], r, j) - TRIKE_MAT_AT(sp->Au[3], r, j)) / h;
            TRIKE_MAT_AT(sp->dAu, r, j) = (4.0 * d2 - d1) / 3.0;
        }
    const trike_mat *dd[1 + STUDY_MAX_KEYS] = {&sp->dAu};
    const int nk = dldp ? sp->nkeys : 0;
    for (int k = 0; rc == TRIKE_OK && k < nk; k++) {
        if (!sp->pd[k]) {
            rc = trike_param_deriv_alloc(sp->cur, sp->key[k], &sp->pd[k], diag);
            sp->nmodel += 4;
        }
        if (rc == TRIKE_OK) rc = trike_param_deriv_at(sp->pd[k], u, &dd[1 + k], diag);
    }
    if (rc != TRIKE_OK)
        return rc;
    double complex s[3 * 128];
    const int cnt = sp->md.count, nd = 1 + nk;
    double complex *sv = cnt <= 128 ? s : malloc((size_t)nd * cnt * sizeof *sv);
    if (!sv)
        return TRIKE_ENOMEM;
    rc = trike_eig_sensitivity(&sp->md, sp->ws, dd, nd, sv);
    if (rc == TRIKE_OK) {
        *dldu = sv[i];
        for (int k = 0; k < nk; k++)
            dldp[k] = sv[(size_t)(1 + k) * cnt + i];
    }
    if (sv != s)
        free(sv);
    return rc;
}

int study_point_nearest(const study_point *sp, double complex lam, double *gap)
{
    const double complex key = cimag(lam) < 0 ? conj(lam) : lam;
    int best = -1;
    double d1 = INFINITY, d2 = INFINITY;
    for (int m = 0; m < sp->md.count; m++) {
        const double d = cabs(sp->md.mode[m].eigenvalue - key);
        if (d < d1) {
            d2 = d1;
            d1 = d;
            best = m;
        } else if (d < d2) {
            d2 = d;
        }
    }
    if (gap)
        *gap = d2;
    return best;
}
