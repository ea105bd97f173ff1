/* The sweep's tracking: points into branches by optimal assignment, with refinement where a
 * step is unclear (model/sweep_impl.h; theory.md 10.2). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/assign.h"
#include "model/sweep_impl.h"

/* ---- tracking with refinement ------------------------------------------------------------- */

int trike_sweep_track_init(track *t, ctx *c, int n, int max_refine, double rtol, long cap, int spool, trike_diag *diag)
{
    memset(t, 0, sizeof *t);
    t->c = c;
    t->n = n;
    t->max_refine = max_refine;
    t->rtol = rtol;
    t->diag = diag;
    int rc = TRIKE_OK;
    if (spool)
        rc = trike_sweep_store_open(&t->store, n);
    else {
        t->cap = cap;
        t->u = malloc((size_t)cap * sizeof *t->u);
        t->eig = malloc((size_t)cap * n * sizeof *t->eig);
        if (!t->u || !t->eig)
            rc = TRIKE_ENOMEM;
    }
    t->last = malloc((size_t)n * sizeof *t->last);
    t->next = malloc((size_t)n * sizeof *t->next);
    t->lastvec = malloc((size_t)n * n * sizeof *t->lastvec);
    t->cost = malloc((size_t)n * n * sizeof *t->cost);
    t->wd = malloc(4 * ((size_t)n + 1) * sizeof *t->wd);
    t->perm = malloc((size_t)n * sizeof *t->perm);
    t->wi = malloc(3 * ((size_t)n + 1) * sizeof *t->wi);
    t->tmp_eig = malloc(((size_t)max_refine + 1) * n * sizeof *t->tmp_eig);
    t->tmp_vec = malloc(((size_t)max_refine + 1) * n * n * sizeof *t->tmp_vec);
    t->buf = malloc((size_t)n * sizeof *t->buf);
    t->hs = calloc((size_t)n, sizeof *t->hs);
    t->hu = malloc((size_t)n * sizeof *t->hu);
    t->hl = malloc((size_t)n * sizeof *t->hl);
    if (rc == TRIKE_OK && (!t->last || !t->next || !t->lastvec || !t->cost || !t->wd || !t->perm || !t->wi ||
                           !t->tmp_eig || !t->tmp_vec || !t->buf || !t->hs || !t->hu || !t->hl))
        rc = TRIKE_ENOMEM;
    return rc;
}

void trike_sweep_track_free(track *t)
{
    free(t->u);
    free(t->eig);
    trike_sweep_store_close(t->store);
    free(t->last);
    free(t->next);
    free(t->lastvec);
    free(t->cost);
    free(t->wd);
    free(t->perm);
    free(t->wi);
    free(t->tmp_eig);
    free(t->tmp_vec);
    free(t->buf);
    free(t->hs);
    free(t->hu);
    free(t->hl);
    free(t->crit);
    memset(t, 0, sizeof *t);
}

int trike_sweep_push(track *t, double u, const double complex *eig, const double complex *vec, const int *perm)
{
    const int n = t->n;
    for (int b = 0; b < n; b++) {
        int j = perm ? perm[b] : b;
        t->next[b] = eig[j];
        if (vec)
            memcpy(t->lastvec + (size_t)b * n, vec + (size_t)j * n, (size_t)n * sizeof *vec);
    }
    int rc = t->npts > 0 ? trike_sweep_criticals(t, t->last_u, t->last, u, t->next) : TRIKE_OK;
    if (rc != TRIKE_OK)
        return rc;
    if (t->store) {
        rc = trike_sweep_store_push(t->store, u, t->next);
        if (rc != TRIKE_OK)
            return rc;
    } else {
        if (t->npts == t->cap) {
            long cap = 2 * t->cap;
            double *u2 = realloc(t->u, (size_t)cap * sizeof *u2);
            if (!u2)
                return TRIKE_ENOMEM;
            t->u = u2;
            double complex *e2 = realloc(t->eig, (size_t)cap * n * sizeof *e2);
            if (!e2)
                return TRIKE_ENOMEM;
            t->eig = e2;
            t->cap = cap;
        }
        t->u[t->npts] = u;
        memcpy(t->eig + (size_t)t->npts * n, t->next, (size_t)n * sizeof *t->next);
    }
    double complex *sw = t->last;
    t->last = t->next;
    t->next = sw;
    t->last_u = u;
    t->npts++;
    return TRIKE_OK;
}

/* matches the last tracked point with the raw point (u, eig, vec), refining as needed */
int trike_sweep_match(track *t, double u, const double complex *eig, const double complex *vec, int depth)
{
    const int n = t->n;
    const double complex *pe = t->last, *pv = t->lastvec;
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, fmax(trike_sweep_abs(pe[i]), trike_sweep_abs(eig[i])));
    scale = fmax(scale, DBL_MIN);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double complex dot = 0.0;
            for (int q = 0; q < n; q++)
                dot += conj(pv[(size_t)i * n + q]) * vec[(size_t)j * n + q];
            double mac = creal(dot * conj(dot));
            t->cost[(size_t)i * n + j] = trike_sweep_abs(pe[i] - eig[j]) / scale + 0.05 * (1.0 - mac);
        }
    trike_assign(t->cost, n, t->perm, t->wd, t->wi);
    /* Two real branches that merge into a conjugate pair (or a pair that splits into two real
     * eigenvalues) are equally close to both members: the assignment is a tie, decided by
     * rounding. A convention makes it reproducible: the lower (more negative) real branch
     * continues as the member with Im > 0, which reports the transition (criticals), and
     * the member with Im > 0 continues as the lower real branch. */
    for (int b1 = 0; b1 < n; b1++)
        for (int b2 = b1 + 1; b2 < n; b2++) {
            double complex p1 = pe[b1], p2 = pe[b2], e1 = eig[t->perm[b1]], e2 = eig[t->perm[b2]];
            int swap = 0;
            if (cimag(p1) == 0.0 && cimag(p2) == 0.0 && cimag(e1) != 0.0 && e1 == conj(e2))
                swap = (creal(p1) < creal(p2)) != (cimag(e1) > 0.0) && creal(p1) != creal(p2);
            else if (cimag(e1) == 0.0 && cimag(e2) == 0.0 && cimag(p1) != 0.0 && p1 == conj(p2))
                swap = (cimag(p1) > 0.0) != (creal(e1) < creal(e2)) && creal(e1) != creal(e2);
            if (swap) {
                int q = t->perm[b1];
                t->perm[b1] = t->perm[b2];
                t->perm[b2] = q;
            }
        }
    int refine = 0;
    for (int i = 0; i < n && !refine; i++) {
        double c1 = t->cost[(size_t)i * n + t->perm[i]], c2 = INFINITY, gap = INFINITY;
        for (int j = 0; j < n; j++)
            if (j != t->perm[i])
                c2 = fmin(c2, t->cost[(size_t)i * n + j]);
        for (int j = 0; j < n; j++)
            if (j != i && pe[j] != conj(pe[i]))
                gap = fmin(gap, trike_sweep_abs(pe[i] - pe[j]));
        double move = trike_sweep_abs(pe[i] - eig[t->perm[i]]);
        if (c2 - c1 < 0.25 * c1 || move > 0.5 * gap)
            refine = 1;
    }
    double ulast = t->last_u;
    if (refine && depth < t->max_refine && (u - ulast) > 1e-9 * fmax(fabs(u), 1.0)) {
        double um = 0.5 * (ulast + u);
        double complex *me = t->tmp_eig + (size_t)depth * n, *mv = t->tmp_vec + (size_t)depth * n * n;
        int rc = trike_sweep_point(t->c, um, me, mv, t->diag);
        if (rc == TRIKE_OK) rc = trike_sweep_match(t, um, me, mv, depth + 1);
        if (rc == TRIKE_OK) rc = trike_sweep_match(t, u, eig, vec, depth + 1);
        return rc;
    }
    return trike_sweep_push(t, u, eig, vec, t->perm);
}

