/* A model evaluated at a speed (trike/model.h): the state space E x' = A(u) x + B(u) w,
 * y = C(u) x + D(u) w of a state_space model, or x = [q; q'] of a second_order one
 * (theory.md eq. 2.1-2.3). Evaluation at a speed is allocation-free: all storage is made by
 * trike_eval_alloc.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "lti/sos_ws.h"
#include "model/model_impl.h"

struct trike_eval {
    const trike_model *model;
    trike_ss ss;
    trike_sos sos;         /* second_order */
    trike_sos_ws *sws;     /* second_order */
    trike_lsolver esolve;   /* state_space with E */
    trike_mat a, b, e;     /* state_space with E: A(u), B(u), E(u) before the solve */
    int has_sos;
    /* When M (or E) does not depend on speed, its inverse is applied once, to every power
     * term, at set-up: X(u) = sum_p u^p (M^-1 X_p), so a speed costs a few axpys instead of
     * an LU solve. pre_status/pre_rcond keep the outcome of that one solve. */
    int pre, pre_status;
    double pre_rcond;
    trike_spmat pre_mat[3]; /* second_order: M^-1 K, M^-1 C, M^-1 F; state_space: E^-1 A, E^-1 B */
};

void trike_eval_free(trike_eval *ev)
{
    if (!ev)
        return;
    trike_ss_free(&ev->ss);
    trike_sos_free(&ev->sos);
    trike_sos_ws_free(ev->sws);
    trike_lsolve_free(&ev->esolve);
    trike_mat_free(&ev->a);
    trike_mat_free(&ev->b);
    trike_mat_free(&ev->e);
    for (int k = 0; k < 3; k++)
        trike_spmat_free(&ev->pre_mat[k]);
    free(ev);
}

static int spmat_constant(const trike_spmat *x)
{
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX; p++)
        if (p != 0 && x->term[p - TRIKE_SPMAT_PMIN].data)
            return 0;
    return 1;
}

/* pre_mat[k] := L^-1 src[k] term by term, with L the constant lead matrix (M or E) */
static int premultiply(trike_eval *ev, const trike_spmat *lead, const trike_spmat *const *src,
                       int nsrc, trike_lsolver *solver)
{
    const trike_mat *L = &lead->term[0 - TRIKE_SPMAT_PMIN];
    const int n = lead->rows;
    trike_mat zero[3] = {{0}};
    int rc = TRIKE_OK;
    for (int k = 0; k < nsrc && rc == TRIKE_OK; k++) {
        ev->pre_mat[k].rows = src[k]->rows;
        ev->pre_mat[k].cols = src[k]->cols;
        rc = trike_mat_alloc(&zero[k], src[k]->rows, src[k]->cols);
    }
    ev->pre = 1;
    ev->pre_status = TRIKE_OK;
    for (int p = TRIKE_SPMAT_PMIN; p <= TRIKE_SPMAT_PMAX && rc == TRIKE_OK; p++) {
        const trike_mat *rhs[3];
        int any = 0;
        for (int k = 0; k < nsrc; k++) {
            const trike_mat *t = &src[k]->term[p - TRIKE_SPMAT_PMIN];
            any |= t->data != NULL;
            rhs[k] = t->data ? t : &zero[k];
        }
        if (!any)
            continue;
        int st = trike_lsolve(solver, L, rhs, nsrc, TRIKE_SOS_RCOND_MIN, &ev->pre_rcond);
        if (st != TRIKE_OK) {
            ev->pre_status = st; /* reported by trike_eval_at, which has a diag to fill */
            break;
        }
        int col = 0;
        for (int k = 0; k < nsrc && rc == TRIKE_OK; k++) {
            const trike_mat *t = &src[k]->term[p - TRIKE_SPMAT_PMIN];
            if (t->data) {
                trike_mat *dst;
                rc = trike_spmat_term(&ev->pre_mat[k], p, &dst);
                for (int j = 0; rc == TRIKE_OK && j < t->cols; j++)
                    for (int i = 0; i < n; i++)
                        TRIKE_MAT_AT(*dst, i, j) = solver->x[i + (size_t)(col + j) * n];
            }
            col += src[k]->cols;
        }
    }
    for (int k = 0; k < nsrc; k++)
        trike_mat_free(&zero[k]);
    return rc;
}

static int copy_names_into(trike_names *dst, const trike_names *src)
{
    int rc = TRIKE_OK;
    for (int i = 0; rc == TRIKE_OK && i < src->count && i < dst->count; i++)
        rc = trike_names_set(dst, i, src->name[i]);
    return rc;
}

int trike_eval_alloc(const trike_model *md, trike_eval **out)
{
    *out = NULL;
    trike_eval *ev = calloc(1, sizeof *ev);
    if (!ev)
        return TRIKE_ENOMEM;
    ev->model = md;
    int rc;
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        rc = trike_sos_alloc(&ev->sos, md->nq, md->nw);
        ev->has_sos = 1;
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->sos.coordinates, &md->coords);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->sos.inputs, &md->inputs);
        if (rc == TRIKE_OK) rc = trike_sos_ws_alloc(&ev->sws, md->nq, md->nw);
        if (rc == TRIKE_OK) rc = trike_sos_ss_alloc(&ev->sos, &ev->ss);
        if (rc == TRIKE_OK && spmat_constant(&md->mat[SO_M])) {
            const trike_spmat *src[3] = {&md->mat[SO_K], &md->mat[SO_C], &md->mat[SO_F]};
            trike_lsolver *solver = trike_sos_ws_solver(ev->sws);
            rc = premultiply(ev, &md->mat[SO_M], src, 3, solver);
            /* the constant blocks of A = [0 I; . .] */
            for (int i = 0; rc == TRIKE_OK && i < md->nq; i++)
                TRIKE_MAT_AT(ev->ss.A, i, md->nq + i) = 1.0;
        }
    } else {
        rc = trike_ss_alloc(&ev->ss, md->n, md->m, md->p, 0);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.states, &md->states);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.inputs, &md->inputs);
        if (rc == TRIKE_OK) rc = copy_names_into(&ev->ss.outputs, &md->outputs);
        if (rc == TRIKE_OK && md->present[SS_E]) {
            rc = trike_lsolve_alloc(&ev->esolve, md->n, md->n + md->m);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->a, md->n, md->n);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->b, md->n, md->m);
            if (rc == TRIKE_OK) rc = trike_mat_alloc(&ev->e, md->n, md->n);
            if (rc == TRIKE_OK && spmat_constant(&md->mat[SS_E])) {
                const trike_spmat *src[2] = {&md->mat[SS_A], &md->mat[SS_B]};
                rc = premultiply(ev, &md->mat[SS_E], src, 2, &ev->esolve);
            }
        }
    }
    if (rc != TRIKE_OK) {
        trike_eval_free(ev);
        return rc;
    }
    *out = ev;
    return TRIKE_OK;
}

static int singular(const trike_eval *ev, int k, double u, double rcond, trike_diag *diag)
{
    const trike_model *md = ev->model;
    if (diag) {
        char at[64] = "";
        if (!spmat_constant(&md->mat[k]))
            snprintf(at, sizeof at, " at u = %g m/s", u);
        snprintf(diag->file, sizeof diag->file, "%s", md->source);
        diag->line = md->line[k];
        diag->column = md->col[k];
        const char *what = md->kind == TRIKE_KIND_SECOND_ORDER ? "mass" : "descriptor";
        if (rcond > 0.0)
            snprintf(diag->message, sizeof diag->message,
                     "%s matrix %s is near-singular%s (reciprocal condition number %.3g < %g)",
                     what, md->matname[k], at, rcond, TRIKE_SOS_RCOND_MIN);
        else
            snprintf(diag->message, sizeof diag->message,
                     "%s matrix %s is singular%s (reciprocal condition number 0)", what,
                     md->matname[k], at);
    }
    return TRIKE_ESINGULAR;
}

static int domain(const trike_eval *ev, double u, trike_diag *diag)
{
    if (diag) {
        snprintf(diag->file, sizeof diag->file, "%s", ev->model->source);
        diag->line = diag->column = 0;
        if (!isfinite(u))
            snprintf(diag->message, sizeof diag->message, "the speed must be a finite number");
        else
            snprintf(diag->message, sizeof diag->message,
                     "the model has negative powers of speed: it is undefined at u = %g m/s (give u > 0)", u);
    }
    return TRIKE_EDOMAIN;
}

/* A = [0 I; -(M^-1 K)(u) -(M^-1 C)(u)] of a second-order model whose M is constant (the first
 * block row was set at allocation) */
static int pre_second_order_a(trike_eval *ev, double u)
{
    const int nq = ev->model->nq;
    trike_mat ak = trike_mat_view(&ev->ss.A, nq, 0, nq, nq);
    trike_mat ac = trike_mat_view(&ev->ss.A, nq, nq, nq, nq);
    int rc = trike_spmat_eval(&ev->pre_mat[0], u, &ak);
    if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[1], u, &ac);
    if (rc != TRIKE_OK)
        return rc;
    for (int j = 0; j < 2 * nq; j++)
        for (int i = nq; i < 2 * nq; i++)
            TRIKE_MAT_AT(ev->ss.A, i, j) = -TRIKE_MAT_AT(ev->ss.A, i, j);
    return TRIKE_OK;
}

static int eval_at(trike_eval *ev, double u, const trike_ss **sys, trike_diag *diag)
{
    const trike_model *md = ev->model;
    *sys = NULL;
    if (!isfinite(u) || (u == 0.0 && trike_model_needs_speed(md)))
        return domain(ev, u, diag);
    int rc = TRIKE_OK;
    if (ev->pre && ev->pre_status != TRIKE_OK) {
        if (ev->pre_status == TRIKE_ESINGULAR)
            return singular(ev, md->kind == TRIKE_KIND_SECOND_ORDER ? SO_M : SS_E, u,
                            ev->pre_rcond, diag);
        return ev->pre_status;
    }
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        trike_mat *dst[4] = {&ev->sos.M, &ev->sos.C, &ev->sos.K, &ev->sos.F};
        for (int k = 0; k < 4 && rc == TRIKE_OK; k++)
            rc = trike_spmat_eval(&md->mat[k], u, dst[k]);
        if (rc != TRIKE_OK)
            return rc;
        if (ev->pre) {
            /* B = [0; (M^-1 F)(u)] */
            trike_mat bf = trike_mat_view(&ev->ss.B, md->nq, 0, md->nq, md->nw);
            rc = pre_second_order_a(ev, u);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[2], u, &bf);
            if (rc != TRIKE_OK)
                return rc;
            *sys = &ev->ss;
            return TRIKE_OK;
        }
        double rcond = 0.0;
        rc = trike_sos_to_ss(&ev->sos, &ev->ss, ev->sws, &rcond);
        if (rc == TRIKE_ESINGULAR)
            return singular(ev, SO_M, u, rcond, diag);
        if (rc != TRIKE_OK)
            return rc;
    } else {
        if (ev->pre) {
            rc = trike_spmat_eval(&ev->pre_mat[0], u, &ev->ss.A);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&ev->pre_mat[1], u, &ev->ss.B);
        } else if (md->present[SS_E]) {
            rc = trike_spmat_eval(&md->mat[SS_A], u, &ev->a);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_B], u, &ev->b);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_E], u, &ev->e);
            if (rc != TRIKE_OK)
                return rc;
            const trike_mat *rhs[2] = {&ev->a, &ev->b};
            double rcond = 0.0;
            rc = trike_lsolve(&ev->esolve, &ev->e, rhs, 2, TRIKE_SOS_RCOND_MIN, &rcond);
            if (rc == TRIKE_ESINGULAR)
                return singular(ev, SS_E, u, rcond, diag);
            if (rc != TRIKE_OK)
                return rc;
            const int n = md->n;
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    TRIKE_MAT_AT(ev->ss.A, i, j) = ev->esolve.x[i + (size_t)j * n];
            for (int j = 0; j < md->m; j++)
                for (int i = 0; i < n; i++)
                    TRIKE_MAT_AT(ev->ss.B, i, j) = ev->esolve.x[i + (size_t)(n + j) * n];
        } else {
            rc = trike_spmat_eval(&md->mat[SS_A], u, &ev->ss.A);
            if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_B], u, &ev->ss.B);
        }
        if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_C], u, &ev->ss.C);
        if (rc == TRIKE_OK) rc = trike_spmat_eval(&md->mat[SS_D], u, &ev->ss.D);
        if (rc != TRIKE_OK)
            return rc;
    }
    *sys = &ev->ss;
    return TRIKE_OK;
}

/* a speed-term that overflows (u^-1 of a subnormal speed, u^2 of 1e200) gives a non-finite
   entry: named, so that the message says what happened rather than "outside its domain" */
static int not_finite(const trike_eval *ev, double u, int rc, trike_diag *diag)
{
    if (rc == TRIKE_EDOMAIN && diag && !diag->message[0]) {
        snprintf(diag->file, sizeof diag->file, "%s", ev->model->source);
        diag->line = diag->column = 0;
        snprintf(diag->message, sizeof diag->message,
                 "the model's matrices are not finite at u = %g m/s (a term in a power of the speed overflows)", u);
    }
    return rc;
}

int trike_eval_at(trike_eval *ev, double u, const trike_ss **sys, trike_diag *diag)
{
    return not_finite(ev, u, eval_at(ev, u, sys, diag), diag);
}

int trike_eval_state_matrix(trike_eval *ev, double u, const trike_mat **A, trike_diag *diag)
{
    const trike_model *md = ev->model;
    *A = NULL;
    const int fast = ev->pre ? ev->pre_status == TRIKE_OK
                             : md->kind != TRIKE_KIND_SECOND_ORDER && !md->present[SS_E];
    if (!fast || !isfinite(u) || (u == 0.0 && trike_model_needs_speed(md))) {
        const trike_ss *sys;
        int rc = trike_eval_at(ev, u, &sys, diag);
        if (rc == TRIKE_OK)
            *A = &sys->A;
        return rc;
    }
    int rc;
    if (md->kind == TRIKE_KIND_SECOND_ORDER) {
        rc = pre_second_order_a(ev, u);
        if (rc != TRIKE_OK)
            return not_finite(ev, u, rc, diag);
    } else {
        rc = trike_spmat_eval(ev->pre ? &ev->pre_mat[0] : &md->mat[SS_A], u, &ev->ss.A);
        if (rc != TRIKE_OK)
            return not_finite(ev, u, rc, diag);
    }
    *A = &ev->ss.A;
    return TRIKE_OK;
}

const trike_sos *trike_eval_sos(const trike_eval *ev)
{
    return ev->has_sos ? &ev->sos : NULL;
}
