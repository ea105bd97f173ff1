/* Second-order systems M q'' + C q' + K q = F w and speed-dependent matrices (trike/sos.h).
 *
 * With x = [q; q'] the first-order form is (theory.md eq. 2.2)
 *     x' = [0, I; -M^-1 K, -M^-1 C] x + [0; M^-1 F] w.
 * X = M^-1 [K C F] comes from one LAPACK dgesvx call: row/column equilibration of M, LU with
 * partial pivoting, one step or more of iterative refinement and an estimate of the
 * reciprocal condition number of the equilibrated M (Anderson et al., LAPACK Users' Guide,
 * 3rd ed., section 2.4.1). Equilibration matters here: a vehicle's M mixes kg and kg m^2, and
 * only the equilibrated condition number says whether the model itself is degenerate.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lti/sos_ws.h"
#include "trike/sos.h"
#include "trike/status.h"

int trike_spmat_term(trike_spmat *x, int p, trike_mat **out)
{
    if (p < TRIKE_SPMAT_PMIN || p > TRIKE_SPMAT_PMAX)
        return TRIKE_EINVAL;
    trike_mat *t = &x->term[p - TRIKE_SPMAT_PMIN];
    if (!t->data && x->rows * x->cols > 0) {
        int rc = trike_mat_alloc(t, x->rows, x->cols);
        if (rc != TRIKE_OK)
            return rc;
    } else if (!t->data) {
        t->rows = x->rows;
        t->cols = x->cols;
    }
    *out = t;
    return TRIKE_OK;
}

void trike_spmat_free(trike_spmat *x)
{
    if (!x)
        return;
    for (int k = 0; k < TRIKE_SPMAT_NTERMS; k++)
        trike_mat_free(&x->term[k]);
}

int trike_spmat_has_negative_powers(const trike_spmat *x)
{
    for (int p = TRIKE_SPMAT_PMIN; p < 0; p++)
        if (x->term[p - TRIKE_SPMAT_PMIN].data)
            return 1;
    return 0;
}

int trike_spmat_eval(const trike_spmat *x, double u, trike_mat *out)
{
    if (out->rows != x->rows || out->cols != x->cols)
        return TRIKE_EDIM;
    if (!isfinite(u) || (u == 0.0 && trike_spmat_has_negative_powers(x)))
        return TRIKE_EDOMAIN;
    trike_mat_set_zero(out);
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++) {
        const trike_mat *t = &x->term[p - TRIKE_SPMAT_PMIN];
        if (!t->data)
            continue;
        double f = p == 0 ? 1.0 : p == 1 ? u : p == 2 ? u * u : p == -1 ? 1.0 / u : 1.0 / (u * u);
        for (int j = 0; j < x->cols; j++)
            for (int i = 0; i < x->rows; i++)
                TRIKE_MAT_AT(*out, i, j) += f * TRIKE_MAT_AT(*t, i, j);
    }
    /* a power of u that overflows (1/u of a subnormal u, u^2 of 1e200) makes no matrix */
    for (int j = 0; j < x->cols; j++)
        for (int i = 0; i < x->rows; i++)
            if (!isfinite(TRIKE_MAT_AT(*out, i, j)))
                return TRIKE_EDOMAIN;
    return TRIKE_OK;
}

int trike_sos_alloc(trike_sos *sos, int nq, int nw)
{
    memset(sos, 0, sizeof *sos);
    if (nq <= 0 || nw < 0)
        return TRIKE_EINVAL;
    int rc = TRIKE_OK;
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sos->M, nq, nq);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sos->C, nq, nq);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sos->K, nq, nq);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sos->F, nq, nw);
    if (rc == TRIKE_OK) rc = trike_names_alloc(&sos->coordinates, nq, "q");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&sos->inputs, nw, "w");
    if (rc != TRIKE_OK) {
        trike_sos_free(sos);
        return rc;
    }
    trike_mat_set_identity(&sos->M);
    if (nw == nq)
        trike_mat_set_identity(&sos->F);
    sos->nq = nq;
    sos->nw = nw;
    return TRIKE_OK;
}

void trike_sos_free(trike_sos *sos)
{
    if (!sos)
        return;
    trike_mat_free(&sos->M);
    trike_mat_free(&sos->C);
    trike_mat_free(&sos->K);
    trike_mat_free(&sos->F);
    trike_names_free(&sos->coordinates);
    trike_names_free(&sos->inputs);
    sos->nq = sos->nw = 0;
}

struct trike_sos_ws {
    int nq, nw;
    trike_lsolver solve;
};

void trike_sos_ws_free(trike_sos_ws *ws)
{
    if (!ws)
        return;
    trike_lsolve_free(&ws->solve);
    free(ws);
}

int trike_sos_ws_alloc(trike_sos_ws **out, int nq, int nw)
{
    *out = NULL;
    if (nq <= 0 || nw < 0)
        return TRIKE_EINVAL;
    trike_sos_ws *ws = calloc(1, sizeof *ws);
    if (!ws)
        return TRIKE_ENOMEM;
    ws->nq = nq;
    ws->nw = nw;
    int rc = trike_lsolve_alloc(&ws->solve, nq, 2 * nq + nw);
    if (rc != TRIKE_OK) {
        free(ws);
        return rc;
    }
    *out = ws;
    return TRIKE_OK;
}

trike_lsolver *trike_sos_ws_solver(trike_sos_ws *ws) { return &ws->solve; }

int trike_sos_ss_alloc(const trike_sos *sos, trike_ss *ss)
{
    int nq = sos->nq, rc = trike_ss_alloc(ss, 2 * nq, sos->nw, 2 * nq, 0);
    if (rc != TRIKE_OK)
        return rc;
    trike_mat_set_identity(&ss->C);
    for (int i = 0; rc == TRIKE_OK && i < nq; i++) {
        const char *q = sos->coordinates.name[i];
        size_t len = strlen(q) + 3;
        char *d = malloc(len);
        if (!d) {
            rc = TRIKE_ENOMEM;
            break;
        }
        memcpy(d, "d_", 2);
        memcpy(d + 2, q, len - 2);
        rc = trike_names_set(&ss->states, i, q);
        if (rc == TRIKE_OK) rc = trike_names_set(&ss->states, nq + i, d);
        if (rc == TRIKE_OK) rc = trike_names_set(&ss->outputs, i, q);
        if (rc == TRIKE_OK) rc = trike_names_set(&ss->outputs, nq + i, d);
        free(d);
    }
    for (int j = 0; rc == TRIKE_OK && j < sos->nw; j++)
        rc = trike_names_set(&ss->inputs, j, sos->inputs.name[j]);
    if (rc != TRIKE_OK)
        trike_ss_free(ss);
    return rc;
}

int trike_sos_to_ss(const trike_sos *sos, trike_ss *ss, trike_sos_ws *ws, double *rcond)
{
    const int nq = sos->nq, nw = sos->nw, n = 2 * nq;
    if (rcond)
        *rcond = 0.0;
    if (ws->nq != nq || ws->nw != nw || ss->n != n || ss->m != nw)
        return TRIKE_EDIM;
    const trike_mat *rhs[3] = {&sos->K, &sos->C, &sos->F};
    double rc_est = 0.0;
    int rc = trike_lsolve(&ws->solve, &sos->M, rhs, 3, TRIKE_SOS_RCOND_MIN, &rc_est);
    if (rcond)
        *rcond = rc_est;
    if (rc != TRIKE_OK)
        return rc;
    const double *x = ws->solve.x;

    /* A = [0 I; -X_K -X_C], B = [0; X_F] */
    trike_mat_set_zero(&ss->A);
    trike_mat_set_zero(&ss->B);
    for (int i = 0; i < nq; i++)
        TRIKE_MAT_AT(ss->A, i, nq + i) = 1.0;
    for (int j = 0; j < 2 * nq; j++)
        for (int i = 0; i < nq; i++)
            TRIKE_MAT_AT(ss->A, nq + i, j) = -x[i + (size_t)j * nq];
    for (int j = 0; j < nw; j++)
        for (int i = 0; i < nq; i++)
            TRIKE_MAT_AT(ss->B, nq + i, j) = x[i + (size_t)(2 * nq + j) * nq];
    return TRIKE_OK;
}
