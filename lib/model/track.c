/* Carrying eigenvalue labels along a path of systems (model/track.h; theory.md 8.4): the
 * eigenvalues at the ends of a step are matched by optimal assignment on their distance
 * (lib/linalg/assign.c), and a step is bisected until the match is unambiguous, every
 * eigenvalue having moved less than a third of its distance to any other candidate. Used for
 * the mode labels: along the parameters from a model's reference to its values (a --set, a
 * --vary point) and along the speed from its nominal speed to the one asked for. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/assign.h"
#include "model/track.h"
#include "trike/status.h"

#define MAX_DEPTH 12  /* bisections of one step */
#define TRACK_NOISE 64.0 /* the rounding level, in eps max |lambda| */

void trike_track_ws_free(trike_track_ws *ws)
{
    free(ws->e0);
    free(ws->e1);
    free(ws->em);
    free(ws->lab0);
    free(ws->lab1);
    free(ws->labm);
    free(ws->perm);
    free(ws->wi);
    free(ws->cost);
    free(ws->wd);
    memset(ws, 0, sizeof *ws);
}

int trike_track_ws_alloc(trike_track_ws *ws, int n)
{
    memset(ws, 0, sizeof *ws);
    ws->n = n;
    ws->e0 = malloc((size_t)n * sizeof *ws->e0);
    ws->e1 = malloc((size_t)n * sizeof *ws->e1);
    ws->lab0 = malloc((size_t)n * sizeof *ws->lab0);
    ws->lab1 = malloc((size_t)n * sizeof *ws->lab1);
    ws->em = malloc((size_t)n * (MAX_DEPTH + 1) * sizeof *ws->em);
    ws->labm = malloc((size_t)n * (MAX_DEPTH + 1) * sizeof *ws->labm);
    ws->perm = malloc((size_t)n * sizeof *ws->perm);
    ws->wi = malloc(3 * (size_t)(n + 1) * sizeof *ws->wi);
    ws->cost = malloc((size_t)n * n * sizeof *ws->cost);
    ws->wd = malloc(4 * (size_t)(n + 1) * sizeof *ws->wd);
    if (!(ws->e0 && ws->e1 && ws->em && ws->lab0 && ws->lab1 && ws->labm && ws->perm && ws->wi && ws->cost && ws->wd)) {
        trike_track_ws_free(ws);
        return TRIKE_ENOMEM;
    }
    return TRIKE_OK;
}

/* carries the labels from e0 at t0 to t1 (e1, lab1) */
static int follow(trike_track_fn f, void *ctx, trike_track_ws *ws, double t0, const double complex *e0,
                  const int *lab0, double t1, double complex *e1, int *lab1, int depth)
{
    const int n = ws->n;
    if (++ws->evals > TRIKE_TRACK_MAX_EVALS)
        return TRIKE_ENOCONV;
    int rc = f(ctx, t1, e1);
    if (rc != TRIKE_OK)
        return rc;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            ws->cost[(size_t)i * n + j] = cabs(e0[i] - e1[j]);
    trike_assign(ws->cost, n, ws->perm, ws->wd, ws->wi);
    /* the rounding level of the eigenvalues: moves and separations below it are noise, which
       no bisection resolves (a damping of 1e20 leaves the small eigenvalues' last digits and
       a zero pair's split to chance: every step bisected to its depth, issue 29 item 16) */
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, fmax(cabs(e0[i]), cabs(e1[i])));
    const double tol = TRACK_NOISE * DBL_EPSILON * big;
    int clear = 1;
    for (int i = 0; i < n && clear; i++) {
        const double d = ws->cost[(size_t)i * n + ws->perm[i]];
        if (d <= tol)
            continue;
        for (int j = 0; j < n && clear; j++)
            if (j != ws->perm[i] && !(cabs(e1[j] - e1[ws->perm[i]]) <= tol) && !(3.0 * d < cabs(e0[i] - e1[j])))
                clear = 0;
    }
    if (clear || depth >= MAX_DEPTH) {
        for (int i = 0; i < n; i++)
            lab1[ws->perm[i]] = lab0[i];
        return TRIKE_OK;
    }
    /* the midpoint's eigenvalues in the workspace's level for this depth */
    double complex *em = ws->em + (size_t)depth * n;
    int *labm = ws->labm + (size_t)depth * n;
    const double tm = 0.5 * (t0 + t1);
    rc = follow(f, ctx, ws, t0, e0, lab0, tm, em, labm, depth + 1);
    if (rc == TRIKE_OK) rc = follow(f, ctx, ws, tm, em, labm, t1, e1, lab1, depth + 1);
    return rc;
}

int trike_track(trike_track_fn f, void *ctx, trike_track_ws *ws, int steps, double complex *e, int *lab)
{
    const int n = ws->n;
    memcpy(ws->e0, e, (size_t)n * sizeof *e);
    memcpy(ws->lab0, lab, (size_t)n * sizeof *lab);
    ws->evals = 0;
    int rc = TRIKE_OK;
    for (int s = 0; rc == TRIKE_OK && s < steps; s++) {
        rc = follow(f, ctx, ws, (double)s / steps, ws->e0, ws->lab0, (double)(s + 1) / steps, ws->e1, ws->lab1, 0);
        memcpy(ws->e0, ws->e1, (size_t)n * sizeof *e);
        memcpy(ws->lab0, ws->lab1, (size_t)n * sizeof *lab);
    }
    if (rc == TRIKE_OK) {
        memcpy(e, ws->e0, (size_t)n * sizeof *e);
        memcpy(lab, ws->lab0, (size_t)n * sizeof *lab);
    }
    return rc;
}

static int nearest(const double complex *e, int n, double complex z)
{
    int best = 0;
    for (int j = 1; j < n; j++)
        if (cabs(e[j] - z) < cabs(e[best] - z))
            best = j;
    return best;
}

void trike_track_assign(const trike_modes *modes, const double complex *e, const int *lab, int n,
                        const trike_label *names, trike_label *out)
{
    /* first the modes with one candidate, then the merged pairs */
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < modes->count; k++) {
            const trike_mode *m = &modes->mode[k];
            const int up = lab[nearest(e, n, m->eigenvalue)];
            const int lo = m->oscillatory ? lab[nearest(e, n, conj(m->eigenvalue))] : up;
            if ((up == lo) != (pass == 0))
                continue;
            int pick = up;
            if (up != lo) {
                int used_up = 0, used_lo = 0;
                for (int q = 0; q < modes->count; q++) {
                    if (q == k || (q > k && pass == 1))
                        continue;
                    used_up |= !strcmp(out[q], names[up]);
                    used_lo |= !strcmp(out[q], names[lo]);
                }
                pick = used_up && !used_lo ? lo : up;
            }
            snprintf(out[k], sizeof out[k], "%s", names[pick]);
        }
}

void trike_labels_number(trike_label *labels, int count)
{
    for (int k = count - 1; k > 0; k--) {
        int same = 1;
        for (int q = 0; q < k; q++)
            same += !strcmp(labels[q], labels[k]);
        if (same > 1) {
            char num[8];
            snprintf(num, sizeof num, " %d", same % 1000);
            size_t len = strlen(labels[k]);
            if (len > TRIKE_LABEL_SIZE - 1 - strlen(num))
                len = TRIKE_LABEL_SIZE - 1 - strlen(num);
            memcpy(labels[k] + len, num, strlen(num) + 1);
        }
    }
}
