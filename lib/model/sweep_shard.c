/* Shards of a sweep's grid and their merge into the single-run result (trike/sweep.h,
 * model/sweep_impl.h). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/assign.h"
#include "model/sweep_impl.h"

/* ---- the content's digest ------------------------------------------------------------------ */

static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

int trike_sweep_digest(const trike_sweep *sw, unsigned long long *digest)
{
    unsigned long long h = 14695981039346656037ULL;
    h = fnv(h, &sw->n, sizeof sw->n);
    h = fnv(h, &sw->npts, sizeof sw->npts);
    enum { BLOCK = 4096 };
    double u[BLOCK];
    double complex e[BLOCK];
    for (int k = 0; k < sw->npts; k += BLOCK) {
        const int m = sw->npts - k < BLOCK ? sw->npts - k : BLOCK;
        int rc = trike_sweep_points(sw, k, m, u, NULL);
        if (rc != TRIKE_OK)
            return rc;
        h = fnv(h, u, (size_t)m * sizeof *u);
    }
    for (int b = 0; b < sw->n; b++) {
        h = fnv(h, sw->label[b], strlen(sw->label[b]) + 1);
        for (int k = 0; k < sw->npts; k += BLOCK) {
            const int m = sw->npts - k < BLOCK ? sw->npts - k : BLOCK;
            int rc = trike_sweep_branch(sw, b, k, m, e);
            if (rc != TRIKE_OK)
                return rc;
            h = fnv(h, e, (size_t)m * sizeof *e);
        }
    }
    for (int i = 0; i < sw->ncrit; i++) {
        const trike_critical *c = &sw->crit[i];
        const int kind = (int)c->kind;
        h = fnv(h, &c->branch, sizeof c->branch);
        h = fnv(h, &kind, sizeof kind);
        h = fnv(h, &c->speed, sizeof c->speed);
        h = fnv(h, &c->eigenvalue, sizeof c->eigenvalue);
        h = fnv(h, c->label, strlen(c->label) + 1);
    }
    *digest = h;
    return TRIKE_OK;
}

/* ---- shards ------------------------------------------------------------------------------- */

void trike_sweep_shard_range(int ns, int k, int nshard, int *first, int *last)
{
    long a = (long)k * (ns - 1) / nshard, b = (long)(k + 1) * (ns - 1) / nshard;
    *first = (int)a;
    *last = (int)b;
}

enum { MERGE_BLOCK = 4096 };

int trike_sweep_merge(const trike_model *model, const trike_sweep *sh, int nshard, trike_sweep *out,
                      trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (nshard < 1)
        return TRIKE_EINVAL;
    const int n = sh[0].n;
    long total = 0;
    int ncrit = 0, spool = 0;
    double *ub = malloc(MERGE_BLOCK * sizeof *ub);
    double complex *eb = malloc((size_t)MERGE_BLOCK * (size_t)(n > 0 ? n : 1) * sizeof *eb),
                   *prev = malloc((size_t)(n > 0 ? n : 1) * sizeof *prev);
    int *perm = malloc((size_t)nshard * (size_t)(n > 0 ? n : 1) * sizeof *perm), *used = calloc((size_t)(n > 0 ? n : 1), sizeof *used);
    int rc = ub && eb && prev && perm && used ? TRIKE_OK : TRIKE_ENOMEM;
    /* perm[s * n + b]: the merged branch that shard s's branch b continues (equal eigenvalues at
       the speed it shares with shard s - 1) */
    double ulast = 0.0;
    for (int s = 0; rc == TRIKE_OK && s < nshard; s++) {
        const trike_sweep *w = &sh[s];
        if (w->n != n || n < 1 || w->npts < 1) {
            rc = TRIKE_EINVAL;
            break;
        }
        total += w->npts - (s > 0);
        ncrit += w->ncrit;
        spool |= w->store != NULL;
        double u0;
        rc = trike_sweep_points(w, 0, 1, &u0, eb);
        if (rc == TRIKE_OK && s > 0 && u0 != ulast)
            rc = TRIKE_EINVAL; /* shards must share their boundary speed */
        for (int b = 0; b < n; b++)
            used[b] = 0;
        for (int b = 0; rc == TRIKE_OK && b < n; b++) {
            int found = s == 0 ? b : -1;
            for (int q = 0; s > 0 && q < n; q++)
                if (!used[q] && prev[q] == eb[b]) {
                    found = q;
                    break;
                }
            if (found < 0)
                rc = TRIKE_EINVAL; /* not the same computation at the shared speed */
            else {
                used[found] = 1;
                perm[(size_t)s * n + b] = found;
            }
        }
        if (rc == TRIKE_OK) rc = trike_sweep_points(w, w->npts - 1, 1, &ulast, eb);
        for (int b = 0; rc == TRIKE_OK && b < n; b++)
            prev[perm[(size_t)s * n + b]] = eb[b];
    }
    if (rc == TRIKE_OK && total > INT32_MAX)
        rc = TRIKE_EINVAL;
    if (rc == TRIKE_OK) {
        out->n = n;
        out->npts = (int)total;
        out->label = calloc((size_t)n, sizeof *out->label);
        out->crit = calloc((size_t)ncrit + 1, sizeof *out->crit);
        if (!out->label || !out->crit)
            rc = TRIKE_ENOMEM;
    }
    if (rc == TRIKE_OK && !spool) { /* in memory, as the shards are */
        out->speeds = malloc((size_t)total * sizeof *out->speeds);
        out->eig = malloc((size_t)total * n * sizeof *out->eig);
        rc = out->speeds && out->eig ? TRIKE_OK : TRIKE_ENOMEM;
        long k = 0;
        for (int s = 0; rc == TRIKE_OK && s < nshard; s++)
            for (int p = s > 0; p < sh[s].npts; p++, k++) {
                out->speeds[k] = sh[s].speeds[p];
                for (int b = 0; b < n; b++)
                    out->eig[(size_t)k * n + perm[(size_t)s * n + b]] = sh[s].eig[(size_t)p * n + b];
            }
    } else if (rc == TRIKE_OK) { /* spooled: column by column, a block at a time */
        rc = trike_sweep_store_open(&out->store, n);
        for (int c = 0; rc == TRIKE_OK && c <= n; c++) {
            rc = trike_sweep_store_column_begin(out->store, c);
            for (int s = 0; rc == TRIKE_OK && s < nshard; s++) {
                int b = -1;
                for (int q = 0; c > 0 && q < n; q++)
                    if (perm[(size_t)s * n + q] == c - 1)
                        b = q;
                for (int p = s > 0; rc == TRIKE_OK && p < sh[s].npts; p += MERGE_BLOCK) {
                    const int m = sh[s].npts - p < MERGE_BLOCK ? sh[s].npts - p : MERGE_BLOCK;
                    if (c == 0) {
                        rc = trike_sweep_points(&sh[s], p, m, ub, NULL);
                        if (rc == TRIKE_OK) rc = trike_sweep_store_column_add_real(out->store, ub, m);
                    } else {
                        rc = trike_sweep_branch(&sh[s], b, p, m, eb);
                        if (rc == TRIKE_OK) rc = trike_sweep_store_column_add(out->store, eb, m);
                    }
                }
            }
            if (rc == TRIKE_OK)
                rc = trike_sweep_store_column_end(out->store);
        }
    }
    if (rc == TRIKE_OK && sh[0].prov.present) { /* the single run's provenance */
        out->prov = sh[0].prov;
        out->prov.shard = out->prov.nshard = 0;
    }
    for (int s = 0; rc == TRIKE_OK && s < nshard; s++)
        for (int i = 0; i < sh[s].ncrit; i++) {
            out->crit[out->ncrit] = sh[s].crit[i];
            out->crit[out->ncrit].branch = perm[(size_t)s * n + sh[s].crit[i].branch];
            out->ncrit++;
        }
    free(ub);
    free(eb);
    free(prev);
    free(perm);
    free(used);
    ctx c;
    if (rc == TRIKE_OK && (rc = trike_sweep_ctx_init(&c, model)) == TRIKE_OK) {
        rc = trike_sweep_label_branches(&c, model, out, diag);
        trike_sweep_ctx_free(&c);
    }
    if (rc == TRIKE_OK)
        trike_sweep_sort_criticals(out);
    else
        trike_sweep_free(out);
    return rc;
}

unsigned long long trike_sweep_grid_hash(const double *speeds, int ns)
{
    unsigned long long h = 14695981039346656037ULL;
    for (int k = 0; k < ns; k++) {
        unsigned char b[sizeof(double)];
        memcpy(b, &speeds[k], sizeof b);
        for (size_t i = 0; i < sizeof b; i++) {
            h ^= b[i];
            h *= 1099511628211ULL;
        }
    }
    return h;
}

