/* A feedback loop broken at one point, as a SISO system (trike/loop.h, theory.md 6.2).
 *
 * Terms: a law w = -K y of rank one, K = b c^T, is one loop: the signal v = c^T y is fed back
 * through w = -b v, so, broken at v, L(s) = c^T G(s) b = c^T (C (sI - A)^-1 B + D) b: the
 * system (A, B b, c^T C, c^T D b). The factors: the largest |K_rs| as the pivot, b = K[:, s],
 * c = K[r, :] / K_rs; K is rank one iff b c^T reproduces every entry.
 *
 * State: tau x_i' = -x_i + m(x) is the actuator of a loop inside the model. Cutting the wire
 * from m to the actuator's command c leaves x_i' = (-x_i + c) / tau, and L = -m / c, so that
 * closing it in negative feedback, c = -(-m), restores the model. The measurement's
 * coefficients come from the evaluated row, m = tau a_i + e_i^T, so nothing about the model
 * but tau is needed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/loop.h"
#include "trike/status.h"

void trike_loop_free(trike_loop *lp)
{
    if (!lp)
        return;
    free(lp->b);
    free(lp->c);
    lp->b = lp->c = NULL;
}

int trike_loop_terms(int m, int p, const trike_loop_term *t, int nt, trike_loop *lp, char *msg, size_t size)
{
    memset(lp, 0, sizeof *lp);
    if (nt < 1 || m < 1 || p < 1) {
        snprintf(msg, size, "a loop needs at least one term INPUT:OUTPUT:GAIN");
        return TRIKE_EINVAL;
    }
    for (int k = 0; k < nt; k++) {
        if (t[k].input < 0 || t[k].input >= m || t[k].output < 0 || t[k].output >= p) {
            snprintf(msg, size, "loop term %d: no such channel", k + 1);
            return TRIKE_EINVAL;
        }
        if (!isfinite(t[k].gain) || t[k].gain == 0.0) {
            snprintf(msg, size, "loop term %d: the gain must be finite and not 0", k + 1);
            return TRIKE_EINVAL;
        }
        for (int j = 0; j < k; j++)
            if (t[j].input == t[k].input && t[j].output == t[k].output) {
                snprintf(msg, size, "loop terms %d and %d join the same input and output", j + 1, k + 1);
                return TRIKE_EINVAL;
            }
    }
    /* the pivot and the factors */
    int piv = 0;
    for (int k = 1; k < nt; k++)
        if (fabs(t[k].gain) > fabs(t[piv].gain))
            piv = k;
    const int r = t[piv].input, s = t[piv].output;
    const double kmax = fabs(t[piv].gain);
    lp->b = calloc((size_t)m, sizeof *lp->b);
    lp->c = calloc((size_t)p, sizeof *lp->c);
    if (!lp->b || !lp->c) {
        trike_loop_free(lp);
        return TRIKE_ENOMEM;
    }
    for (int k = 0; k < nt; k++) {
        if (t[k].output == s)
            lp->b[t[k].input] = t[k].gain;
        if (t[k].input == r)
            lp->c[t[k].output] = t[k].gain / t[piv].gain;
    }
    /* rank one: every K_ij = b_i c_j, the absent ones zero */
    for (int i = 0; i < m; i++)
        for (int j = 0; j < p; j++) {
            double kij = 0.0;
            for (int k = 0; k < nt; k++)
                if (t[k].input == i && t[k].output == j)
                    kij = t[k].gain;
            if (!(fabs(kij - lp->b[i] * lp->c[j]) <= 16.0 * 2.220446049250313e-16 * kmax)) {
                snprintf(msg, size, "the loop terms are not one loop: their gains K[input][output] must be of rank "
                         "one (terms that share an input or an output, or whose gains factor)");
                trike_loop_free(lp);
                return TRIKE_EINVAL;
            }
        }
    lp->kind = TRIKE_LOOP_TERMS;
    lp->name = "loop";
    lp->m = m;
    lp->p = p;
    lp->state = -1;
    return TRIKE_OK;
}

int trike_loop_state(int state, double tau, const char *name, trike_loop *lp)
{
    memset(lp, 0, sizeof *lp);
    if (state < 0 || !(tau > 0.0) || !isfinite(tau))
        return TRIKE_EINVAL;
    lp->kind = TRIKE_LOOP_STATE;
    lp->name = name ? name : "loop";
    lp->state = state;
    lp->tau = tau;
    lp->m = lp->p = -1;
    return TRIKE_OK;
}

int trike_loop_ss_alloc(const trike_loop *lp, int n, const trike_names *states, trike_ss *out)
{
    int rc = trike_ss_alloc(out, n, 1, 1, 0);
    if (rc == TRIKE_OK && states) {
        trike_names_free(&out->states);
        rc = trike_names_copy(states, &out->states);
    }
    if (rc == TRIKE_OK) rc = trike_names_set(&out->inputs, 0, lp->name);
    if (rc == TRIKE_OK) rc = trike_names_set(&out->outputs, 0, lp->name);
    if (rc != TRIKE_OK)
        trike_ss_free(out);
    return rc;
}

int trike_loop_apply(const trike_loop *lp, const trike_ss *sys, trike_ss *out)
{
    const int n = sys->n, m = sys->m, p = sys->p;
    if (out->n != n || out->m != 1 || out->p != 1 || sys->E.data ||
        (lp->kind == TRIKE_LOOP_TERMS && (m != lp->m || p != lp->p)) ||
        (lp->kind == TRIKE_LOOP_STATE && lp->state >= n))
        return TRIKE_EINVAL;
    trike_mat_copy(&sys->A, &out->A);
    if (lp->kind == TRIKE_LOOP_TERMS) {
        double d = 0.0;
        for (int i = 0; i < n; i++) {
            double bi = 0.0, ci = 0.0;
            for (int j = 0; j < m; j++)
                bi += TRIKE_MAT_AT(sys->B, i, j) * lp->b[j];
            for (int j = 0; j < p; j++)
                ci += lp->c[j] * TRIKE_MAT_AT(sys->C, j, i);
            TRIKE_MAT_AT(out->B, i, 0) = bi;
            TRIKE_MAT_AT(out->C, 0, i) = ci;
        }
        for (int r = 0; r < p; r++)
            for (int j = 0; j < m; j++)
                d += lp->c[r] * TRIKE_MAT_AT(sys->D, r, j) * lp->b[j];
        TRIKE_MAT_AT(out->D, 0, 0) = d;
        return TRIKE_OK;
    }
    const int s = lp->state;
    const double tau = lp->tau;
    for (int j = 0; j < n; j++) {
        const double mj = tau * TRIKE_MAT_AT(sys->A, s, j) + (j == s ? 1.0 : 0.0);
        TRIKE_MAT_AT(out->C, 0, j) = -mj;
        TRIKE_MAT_AT(out->A, s, j) = j == s ? -1.0 / tau : 0.0;
        TRIKE_MAT_AT(out->B, j, 0) = j == s ? 1.0 / tau : 0.0;
    }
    TRIKE_MAT_AT(out->D, 0, 0) = 0.0;
    return TRIKE_OK;
}
